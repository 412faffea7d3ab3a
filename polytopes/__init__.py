r"""Exact polytopes of triangulation formulations: the H/V convention, stated once.

Coordinates
    A polytope lives in :math:`\mathbb{Q}^d` with *labelled* coordinates
    ``labels: tuple[Hashable, ...]``; coordinate ``i`` is ``labels[i]``.  tripoly labels a
    d-simplex coordinate by the sorted tuple of its point indices (``(0, 2, 5)``) and an
    edge coordinate by a sorted pair (``(1, 3)``).  Points, objectives and constraints may
    be given as mappings ``{label: value}`` (missing labels mean 0).

Numbers
    Every coordinate, coefficient and right-hand side is a :class:`fractions.Fraction`.
    Inputs may be ``int``, ``Fraction`` or rational strings (``"1/2"``); floats are refused
    (:class:`geometry.errors.InvalidConfiguration`).

H-representation
    A :class:`Constraint` ``(coeffs, rhs, equality=False, name=None)`` means

    .. math:: \sum_i \mathrm{coeffs}_i\, x_i \le \mathrm{rhs}
              \qquad (= \text{ when } \mathrm{equality}),

    and ``name`` is a free label (``"clique:(0,2),(1,3)"``) carried through to facets.  A
    ``>=`` constraint is stored negated (:meth:`Constraint.from_dict` with ``sense=">="``).
    In cddlib (and polymake) a row is ``[rhs, -coeffs...]`` meaning
    ``rhs - coeffs.x >= 0``; equations are the rows in ``lin_set`` (cdd) or ``EQUATIONS``
    (polymake).  :attr:`Polytope.facets` is canonical: implicit equations first in primitive
    integer reduced row echelon form, then one inequality per facet, reduced modulo the
    equations and scaled to coprime integers, sorted; the empty set is ``0 <= -1``.

V-representation
    ``P = conv(vertices) + cone(rays) + span(lines)``; vertices are tuples of Fractions in
    label order, rays primitive integer directions, lines a basis of the lineality space
    (lines do not occur for our polytopes but are computed and reported).  cdd rows are
    ``[1, v]`` for points and ``[0, r]`` for rays, with lines in ``lin_set``.

Either representation may be given (:meth:`Polytope.from_h`, :meth:`Polytope.from_v`); the
other is computed exactly by cddlib's GMP module ``cdd.gmp`` on demand and cached, or by
lrslib's ``lrs`` for a copy made with ``P.with_backend("lrs")`` (:mod:`polytopes.lrs`).

Examples
--------
>>> from polytopes import Constraint, Polytope
>>> labels = ((0, 1), (1, 2), (0, 2))  # edges of a triangle
>>> rows = [Constraint.from_dict(labels, {e: 1}, 0, sense=">=") for e in labels]
>>> rows += [Constraint.from_dict(labels, {e: 1, f: 1}, 1, name=f"{e}|{f}")
...          for e, f in ((labels[0], labels[1]), (labels[0], labels[2]), (labels[1], labels[2]))]
>>> P = Polytope.from_h(labels, rows)
>>> P.dimension, len(P.vertices), P.is_integral().integral
(3, 5, False)
"""

from polytopes.polytope import (
    Constraint,
    Face,
    IntegralityResult,
    LPResult,
    NonContainment,
    Polytope,
    as_fraction,
    check_lp_certificate,
    exact_rank,
    exact_rref,
    exact_solve,
)

__all__ = [
    "Constraint",
    "Face",
    "IntegralityResult",
    "LPResult",
    "NonContainment",
    "Polytope",
    "as_fraction",
    "check_lp_certificate",
    "exact_rank",
    "exact_rref",
    "exact_solve",
]
