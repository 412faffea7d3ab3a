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

from formulations.formulation0 import volume_row
from formulations.system import MINUS_ONE, ONE, LinearSystem, Row
from geometry.configuration import PointConfiguration, Simplex
from geometry.errors import TripolyError


def all_simplices(A: PointConfiguration, fine: bool = False) -> tuple[tuple[Simplex, ...], ...]:
    """``result[k]`` = the k-simplices (all, or only the empty ones if ``fine``), k = 0..d."""
    A.require_full_dimension("Formulation 1")
    if fine:
        from geometry.empty import empty_simplices

        return tuple(tuple(sorted(empty_simplices(A, k))) for k in range(A.d + 1))
    from geometry.simplices import simplices

    return tuple(simplices(A, k) for k in range(A.d + 1))


def cross_improper_pairs(
    A: PointConfiguration, left: tuple[Simplex, ...], right: tuple[Simplex, ...]
) -> list[tuple[int, int]]:
    """Index pairs ``(i, j)`` with ``left[i]`` and ``right[j]`` intersecting improperly.

    When ``left is right`` only pairs ``i < j`` are reported.  Exact, any configuration,
    via :func:`geometry.intersection.incompatibility_masks` (circuit criterion).
    """
    from geometry.intersection import incompatibility_masks

    same = left is right
    items = list(left) if same else [*left, *right]
    masks = incompatibility_masks(A, items)
    m = len(left)
    out: list[tuple[int, int]] = []
    for i in range(m):
        mask = masks[i] >> (i + 1 if same else m)
        base = i + 1 if same else 0
        while mask:
            low = mask & -mask
            out.append((i, base + low.bit_length() - 1))
            mask ^= low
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
    # intersection constraints x^k_i + x^{d-k}_j <= 1, 0 <= k <= d/2 (k = 0: a point in a
    # closed d-simplex of which it is not a vertex)
    for k in range(d // 2 + 1):
        left, right = layers[k], layers[d - k]
        for i, j in cross_improper_pairs(A, left, right):
            rows.append(
                Row(
                    {offset[k] + i: ONE, offset[d - k] + j: ONE}, "<=", ONE, f"intersect {left[i]} {right[j]}"
                )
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
