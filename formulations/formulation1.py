"""Formulation 1 of Tajima-Imai: the stable set problem of i-simplices, 0 <= i <= d.

One 0/1 variable ``x^k_i`` per k-simplex ``i`` for every ``0 <= k <= d``, with

- *intersection constraints* ``x^k_i + x^{d-k}_j <= 1`` for every k-simplex ``i`` and
  (d-k)-simplex ``j`` that intersect improperly (for ``k = 0``: a point lying in a closed
  d-simplex of which it is not a vertex);
- *lattice constraints* ``x_f - x_g >= 0`` for every facet ``f`` of a (k+1)-simplex ``g``
  (a simplex needs its faces, TI Fig. 3);
- the volume equation over the d-simplices.

Its LP relaxation is the polytope :math:`P_1'`; the projection onto the d-simplex
coordinates is :math:`P_1`, equal to :math:`P_0` (TI Prop. 2).  By TI Prop. 1 (general
position) two d-simplices intersect improperly iff they have a k-face and a (d-k)-face that
do, so Formulation 1 carries the information of Formulation 0 in ``O(n^{d+2})`` rows instead of
``O(n^{2(d+1)})``.  With ``fine=True`` only empty simplices of each dimension are variables.

References
----------
.. [TI] Tajima-Imai 1998, §2.2.1 (formula (3), Prop. 1), §2.4.1 (Prop. 2).

Examples
--------
>>> from geometry.configuration import PointConfiguration
>>> sq = PointConfiguration([[0, 0], [1, 0], [1, 1], [0, 1]])
>>> S = formulation1(sq)
>>> S.n_variables, S.n_inequalities, S.n_equations
(14, 25, 1)
>>> [r.name for r in S.rows if r.name.startswith("intersect")]
['intersect (0, 2) (1, 3)']
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np

from formulations.formulation0 import volume_row
from formulations.system import MINUS_ONE, ONE, LinearSystem, Row
from geometry.configuration import PointConfiguration, Simplex
from geometry.predicates import determinants
from tripoly.errors import TripolyError


def all_simplices(A: PointConfiguration, fine: bool = False) -> tuple[tuple[Simplex, ...], ...]:
    """``result[k]`` = the k-simplices (all, or only the empty ones if ``fine``), k = 0..d."""
    A.require_full_dimension("Formulation 1")
    if fine:
        from geometry.empty import empty_simplices

        return tuple(tuple(sorted(empty_simplices(A, k))) for k in range(A.d + 1))
    from geometry.simplices import simplices

    return tuple(simplices(A, k) for k in range(A.d + 1))


def points_in_simplices(A: PointConfiguration, simps: tuple[Simplex, ...]) -> list[list[int]]:
    """For each d-simplex, the points of A (not its vertices) in the closed simplex.

    Exact and vectorized: point ``p`` lies in ``s`` iff replacing any vertex of ``s`` by ``p``
    never flips the orientation's sign.
    """
    n, d = A.n, A.d
    if not simps:
        return []
    S = np.array(simps, dtype=np.intp)
    m = S.shape[0]
    base = np.sign(determinants(A, S)).astype(np.int8)
    inside = np.ones((m, n), dtype=bool)
    pts = np.arange(n, dtype=np.intp)
    for v in range(d + 1):
        idx = np.repeat(S, n, axis=0)
        idx[:, v] = np.tile(pts, m)
        sg = np.sign(determinants(A, idx)).astype(np.int8).reshape(m, n)
        inside &= (sg == 0) | (sg == base[:, None])
    for v in range(d + 1):
        inside[np.arange(m), S[:, v]] = False
    return [[int(p) for p in np.flatnonzero(row)] for row in inside]


def _bbox(A: PointConfiguration, simps: tuple[Simplex, ...]) -> tuple[np.ndarray, np.ndarray]:
    P = np.array(A.integer_points, dtype=object)
    S = np.array(simps, dtype=np.intp)
    coords = P[S]  # (m, k+1, d)
    return coords.min(axis=1), coords.max(axis=1)


def improper_pairs(
    A: PointConfiguration, left: tuple[Simplex, ...], right: tuple[Simplex, ...], same: bool
) -> list[tuple[int, int]]:
    """Index pairs ``(i, j)`` with ``left[i]``, ``right[j]`` intersecting improperly.

    ``same`` means ``left is right`` and only pairs ``i < j`` are reported.  Pairs with
    disjoint bounding boxes are skipped (they are disjoint); in general position, pairs
    sharing a vertex are skipped too (a k- and a (d-k)-simplex sharing vertices meet only
    in their common face).  The rest are decided by
    :func:`geometry.intersection.intersect_properly`.
    """
    from geometry.intersection import intersect_properly

    if not left or not right:
        return []
    lo_l, hi_l = _bbox(A, left)
    lo_r, hi_r = _bbox(A, right)
    general = A.in_general_position
    out: list[tuple[int, int]] = []
    right_sets = [frozenset(s) for s in right]
    for i, s in enumerate(left):
        overlap = np.all((lo_r <= hi_l[i]) & (hi_r >= lo_l[i]), axis=1)
        cand = np.flatnonzero(overlap)
        ss = frozenset(s)
        for j in cand:
            j = int(j)
            if same and j <= i:
                continue
            if general and not ss.isdisjoint(right_sets[j]):
                continue
            if not intersect_properly(A, s, right[j]):
                out.append((i, j))
    return out


def formulation1(A: PointConfiguration, fine: bool = False) -> LinearSystem:
    """The exact LP relaxation of Formulation 1 (its polytope is :math:`P_1'`).

    Parameters
    ----------
    A : PointConfiguration
        Full-dimensional, any dimension, degenerate allowed.
    fine : bool
        Only empty simplices of each dimension (TI §2.4.2).

    Returns
    -------
    LinearSystem
        Variables: all i-simplices, ``0 <= i <= d``, by dimension then lexicographically
        (labels: sorted tuples of length ``i+1``); bounds ``0 <= x <= 1``; rows named
        ``"intersect i j"``, ``"lattice f g"`` (``x_f - x_g >= 0``) and ``"volume"``.
    """
    layers = all_simplices(A, fine)
    d = A.d
    labels: list[Simplex] = [s for layer in layers for s in layer]
    offset = [0]
    for layer in layers:
        offset.append(offset[-1] + len(layer))
    col = {s: j for j, s in enumerate(labels)}
    rows: list[Row] = []
    # intersection constraints, k = 0: points inside d-simplices
    for j, inner in enumerate(points_in_simplices(A, layers[d])):
        s = layers[d][j]
        for p in inner:
            if (p,) in col:
                rows.append(Row({col[(p,)]: ONE, offset[d] + j: ONE}, "<=", ONE, f"intersect ({p},) {s}"))
    # intersection constraints, 1 <= k <= d/2
    for k in range(1, d // 2 + 1):
        left, right = layers[k], layers[d - k]
        for i, j in improper_pairs(A, left, right, same=k == d - k):
            rows.append(
                Row({offset[k] + i: ONE, offset[d - k] + j: ONE}, "<=", ONE, f"intersect {left[i]} {right[j]}")
            )
    # lattice constraints x_f - x_g >= 0
    for k in range(1, d + 1):
        for g in layers[k]:
            jg = col[g]
            for v in range(len(g)):
                f = g[:v] + g[v + 1 :]
                jf = col.get(f)
                if jf is None:  # cannot happen: faces of empty simplices are empty
                    raise TripolyError(f"face {f} of the simplex {g} is not a variable")
                rows.append(Row({jf: ONE, jg: MINUS_ONE}, ">=", Fraction(0), f"lattice {f} {g}"))
    rows.append(volume_row(A, layers[d], offset=offset[d]))
    n = len(labels)
    return LinearSystem(
        tuple(labels),
        rows,
        lower=[Fraction(0)] * n,
        upper=[ONE] * n,
        name=f"Formulation 1{' (fine)' if fine else ''} of {A.name or 'A'}",
    )
