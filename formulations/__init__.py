"""Integer-programming formulations of triangulations, as exact sparse linear systems.

- :mod:`formulations.system` -- :class:`LinearSystem` and :class:`Row`, the exact sparse
  system shared by the polytope builders and the solvers;
- :mod:`formulations.formulation0` -- Tajima-Imai Formulation 0 (stable set of d-simplices
  plus the volume equation, TI §2.1);
- :mod:`formulations.formulation1` -- Formulation 1 (all i-simplices with lattice and
  intersection constraints, TI §2.2.1);
- :mod:`formulations.formulation2` -- Formulation 2 in cocircuit form (or, for degenerate
  hulls, interior cocircuits plus the volume equation, TI §2.3.1);
- :mod:`formulations.chambers` -- Formulation 2 in chamber (set partitioning) form, plane.

Variables are simplices: sorted tuples of point indices.  ``fine=True`` keeps only empty
simplices (spanning triangulations, TI §2.4.2).  Every coefficient is a
:class:`fractions.Fraction`; floats appear only in :meth:`LinearSystem.scipy_sparse` and the
``*_float`` bound arrays handed to solvers.
"""

from formulations.chambers import p2_chambers
from formulations.formulation0 import formulation0
from formulations.formulation1 import formulation1
from formulations.formulation2 import formulation2
from formulations.system import LinearSystem, Row

__all__ = ["LinearSystem", "Row", "formulation0", "formulation1", "formulation2", "p2_chambers"]
