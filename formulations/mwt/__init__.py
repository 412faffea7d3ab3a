"""Exact minimum weight triangulation (MWT) of planar point sets, at scale.

Main entry point: :func:`solve_mwt`.  Modules:

- :mod:`~formulations.mwt.exact` -- exact vectorized integer predicates;
- :mod:`~formulations.mwt.grid` -- bucket grid with box queries;
- :mod:`~formulations.mwt.candidates` -- exact hull, verified Delaunay, diamond test;
- :mod:`~formulations.mwt.walk` -- walking segments through a triangulation (crossings);
- :mod:`~formulations.mwt.skeleton` -- beta-skeleton, YXY, mutual nearest neighbours,
  LMT-skeleton with logical closure (Yousefi-Young §4);
- :mod:`~formulations.mwt.faces` -- faces of the skeleton, simple or with holes;
- :mod:`~formulations.mwt.dp` -- the O(k^3) dynamic program for simple polygons;
- :mod:`~formulations.mwt.lp` -- LP/IP over the empty triangles of a face (HiGHS);
- :mod:`~formulations.mwt.relax` -- the LP relaxation, solved (``lp_only``) or labelled as
  implied by Yousefi-Young Prop. 4.1;
- :mod:`~formulations.mwt.branch_cut` -- branch and cut for the edge formulation
  (Kyoda-Imai-Takeuchi-Tajima §3, Nemhauser-Trotter §6);
- :mod:`~formulations.mwt.verify` -- fast exact triangulation check;
- :mod:`~formulations.mwt.kernels` (with :mod:`~formulations.mwt.kernels_diamond` and
  :mod:`~formulations.mwt.numba_support`) -- the compiled numba kernels;
- :mod:`~formulations.mwt.points_io` -- fast exact readers of integer point files;
- :mod:`~formulations.mwt.fallbacks` -- big coordinates, fractional faces, other objectives;
- :mod:`~formulations.mwt.solver` -- the pipeline.

Examples
--------
>>> from geometry.configuration import PointConfiguration
>>> A = PointConfiguration([[0, 0], [10, 0], [10, 10], [0, 10], [3, 4]])
>>> r = solve_mwt(A)
>>> r["optimal"], len(r["triangulation"]), round(r["weight"], 6)
(True, 4, 68.990006)
"""

from formulations.mwt.solver import HEURISTICS, mwt_skeleton, plain_mwt, solve_mwt, weight_interval

__all__ = ["HEURISTICS", "mwt_skeleton", "plain_mwt", "solve_mwt", "weight_interval"]
