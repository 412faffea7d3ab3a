"""The exact geometric core of tripoly.

Modules are named after the objects they handle:

- :mod:`geometry.configuration` -- :class:`PointConfiguration`, exact coordinates;
- :mod:`geometry.predicates` -- vectorized exact orientations (chirotope);
- :mod:`geometry.linalg` -- small exact linear algebra (Bareiss, Fraction Gauss-Jordan);
- :mod:`geometry.simplices` -- simplices of every dimension, face lattice, point location;
- :mod:`geometry.hull` -- convex hull facets, boundary simplices, placing triangulation,
  hull volume;
- :mod:`geometry.empty` -- empty simplices (vectorized exact integer arithmetic);
- :mod:`geometry.circuits` -- circuits and cocircuits;
- :mod:`geometry.intersection` -- proper intersection of simplices (circuit criterion, fast
  planar paths) and the face-pair test of Tajima-Imai Prop. 1;
- :mod:`geometry.triangulation` -- the :class:`Triangulation` value and its exact check;
- :mod:`geometry.enumeration` -- all / fine triangulations, counted and listed;
- :mod:`geometry.delaunay` -- Delaunay triangulations (qhull, then an exact certificate);
- :mod:`geometry.named` -- the named configurations (pentagon+center, polygons, grids...).

Conventions: point ``i`` is ``A.points[i]``; a simplex is the sorted tuple of its vertex
indices; a set of simplices is a ``frozenset``; volumes are normalized (``d!`` times the
Euclidean volume) and exact.
"""

from geometry.configuration import PointConfiguration, Simplex, format_fraction, to_fraction
from geometry.empty import empty_simplices
from geometry.enumeration import count_triangulations, triangulations
from geometry.intersection import intersect_properly
from geometry.named import by_name
from geometry.triangulation import Triangulation

__all__ = [
    "PointConfiguration",
    "Simplex",
    "Triangulation",
    "by_name",
    "count_triangulations",
    "empty_simplices",
    "format_fraction",
    "intersect_properly",
    "to_fraction",
    "triangulations",
]
