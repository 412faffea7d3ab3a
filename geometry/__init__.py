"""The exact geometric core of tripoly.

Modules are named after the objects they handle:

- :mod:`geometry.configuration` -- :class:`PointConfiguration`, exact coordinates;
- :mod:`geometry.predicates` -- vectorized exact orientations (chirotope);
- :mod:`geometry.linalg` -- small exact linear algebra (Bareiss, Fraction Gauss-Jordan);
- :mod:`geometry.simplices` -- simplices of every dimension, face lattice, point location;
- :mod:`geometry.hull` -- convex hull facets, boundary simplices, placing triangulation,
  hull volume.

Conventions: point ``i`` is ``A.points[i]``; a simplex is the sorted tuple of its vertex
indices; a set of simplices is a ``frozenset``; volumes are normalized (``d!`` times the
Euclidean volume) and exact.
"""

from geometry.configuration import PointConfiguration, Simplex, format_fraction, to_fraction

__all__ = ["PointConfiguration", "Simplex", "format_fraction", "to_fraction"]
