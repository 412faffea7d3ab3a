"""Formulation 0 of Tajima-Imai: the stable set problem of d-simplices with a volume equation.

One 0/1 variable per d-simplex ``s``; ``x_s + x_t <= 1`` whenever ``s`` and ``t`` intersect
improperly (their intersection is not a common face); and the volume equation
``sum_s v_s x_s = vol(conv A)`` with normalized volumes (``d!`` times Euclidean), which rules
out maximal stable sets leaving holes such as Schönhardt's polytope.  The LP relaxation
(``0 <= x <= 1``) defines the polytope :math:`P_0`.

With ``fine=True`` only empty d-simplices (no other point of A in the closed simplex) are
variables: the spanning triangulations of Tajima-Imai §2.4.2.

References
----------
.. [TI] A. Tajima, H. Imai, Optimality and integer programming formulations of
   triangulations in general dimension, RIMS Kokyuroku 1068 (1998), §2.1 (formula (1)),
   §2.4.2 (spanning triangulations).

Examples
--------
>>> from geometry.configuration import PointConfiguration
>>> sq = PointConfiguration([[0, 0], [1, 0], [1, 1], [0, 1]])
>>> S = formulation0(sq)
>>> S.labels
((0, 1, 2), (0, 1, 3), (0, 2, 3), (1, 2, 3))
>>> S.n_variables, S.n_inequalities, S.n_equations
(4, 4, 1)
>>> sorted(r.name for r in S.rows)[-1]
'volume'
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np

from formulations.system import ONE, LinearSystem, Row
from geometry.configuration import PointConfiguration, Simplex
from geometry.hull import hull_volume
from geometry.predicates import determinants


def d_simplices(A: PointConfiguration, fine: bool = False) -> tuple[Simplex, ...]:
    """The variables of Formulations 0 and 2: all d-simplices, or the empty ones if ``fine``.

    Sorted tuples of point indices, in lexicographic order.
    """
    A.require_full_dimension("a triangulation formulation")
    if fine:
        from geometry.empty import empty_simplices

        return tuple(sorted(empty_simplices(A, A.d)))
    from geometry.simplices import simplices

    return simplices(A, A.d)


def normalized_volumes(A: PointConfiguration, simps: tuple[Simplex, ...]) -> list[Fraction]:
    """Normalized volumes ``d! vol(s)`` of d-simplices, exactly (one vectorized determinant
    per simplex)."""
    if not simps:
        return []
    det = determinants(A, np.array(simps, dtype=np.intp))
    den = A.scale**A.d
    return [Fraction(abs(int(v)), den) for v in det]


def volume_row(A: PointConfiguration, simps: tuple[Simplex, ...], offset: int = 0) -> Row:
    """The volume equation ``sum_s v_s x_s = vol(conv A)`` (normalized volumes).

    ``offset`` is the column of ``simps[0]`` (Formulation 1 puts lower simplices first).
    """
    vols = normalized_volumes(A, simps)
    return Row({offset + j: v for j, v in enumerate(vols)}, "==", hull_volume(A), "volume")


def formulation0(A: PointConfiguration, fine: bool = False) -> LinearSystem:
    """The exact LP relaxation of Formulation 0 (its polytope is :math:`P_0`).

    Parameters
    ----------
    A : PointConfiguration
        Full-dimensional, any dimension; degenerate configurations are allowed (improper
        intersection is decided exactly by :func:`geometry.intersection.incompatibility_masks`).
    fine : bool
        Only empty d-simplices as variables (spanning triangulations, TI §2.4.2).

    Returns
    -------
    LinearSystem
        Variables: d-simplices (sorted tuples); bounds ``0 <= x <= 1``; one row
        ``x_s + x_t <= 1`` named ``"intersect s t"`` per improperly intersecting pair; the
        volume equation named ``"volume"``.
    """
    from geometry.intersection import incompatibility_masks

    simps = d_simplices(A, fine)
    masks = incompatibility_masks(A, list(simps))
    rows: list[Row] = []
    text = [str(s) for s in simps]
    for i, m in enumerate(masks):
        m >>= i + 1  # each pair once: partners j > i
        head = "intersect " + text[i] + " "
        while m:
            low = m & -m
            j = i + low.bit_length()
            rows.append(Row({i: ONE, j: ONE}, "<=", ONE, head + text[j]))
            m ^= low
    rows.append(volume_row(A, simps))
    n = len(simps)
    return LinearSystem(
        simps,
        rows,
        lower=[Fraction(0)] * n,
        upper=[ONE] * n,
        name=f"Formulation 0{' (fine)' if fine else ''} of {A.name or 'A'}",
    )
