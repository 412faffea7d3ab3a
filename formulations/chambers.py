"""The chamber (set partitioning) form of Formulation 2 in the plane.

The *chambers* are the cells into which the segments between all pairs of points cut
conv(A) (TI §2.3).  A triangulation covers every chamber exactly once, so

.. math::  \\sum_{t \\supseteq c} x_t = 1 \\quad \\text{for every chamber } c, \\qquad x \\ge 0 .

Chambers are found exactly by a slab sweep, which needs neither face tracing nor general
position: sort the distinct x-coordinates of all arrangement vertices (the points of A and
the proper crossings of two segments); inside an open slab between two consecutive ones no
segment ends or crosses another, so on the vertical line through the middle of the slab the
segments meeting it are ordered by height, and the midpoint between two consecutive
distinct heights lies in the interior of a chamber.  Every chamber meets some slab in a band
between two consecutive segments, hence gets a sample point; chambers giving the same set of
triangles give the same equation and are merged.  A sample point lies on no segment, so it is
strictly inside or strictly outside every triangle.

Degenerate configurations (collinear points, overlapping segments, vertical segments) are
handled: overlapping segments have equal heights and bound no band; vertical segments do
not meet open slabs.  There, however, the chamber equations are weaker than the cocircuit
equations of :func:`formulations.formulation2.formulation2`: they also admit dissections
that are not face-to-face.  For the square ``(0,0), (2,0), (2,2), (0,2)`` with its center
4, ``{014, 124, 023}`` covers every chamber once although ``124`` meets ``023`` in the
segment ``24``, not a face of ``023``; the chamber polytope has 7 (integral) vertices, P2
3.  Always P2 ⊆ chamber polytope (the interior cocircuit equations make the coverage
constant across every wall), with equality in general position (tested).

References
----------
.. [TI] Tajima-Imai 1998, §2.3 (formula (4)).

Examples
--------
>>> from geometry.configuration import PointConfiguration
>>> sq = PointConfiguration([[0, 0], [1, 0], [1, 1], [0, 1]])
>>> len(chamber_points(sq)), len(chamber_sets(sq))
(6, 4)
>>> S = p2_chambers(sq)
>>> S.n_variables, S.n_equations
(4, 4)
"""

from __future__ import annotations

import itertools
from fractions import Fraction

from formulations.formulation0 import d_simplices
from formulations.system import ONE, ZERO, LinearSystem, Row
from geometry.configuration import PointConfiguration, Simplex
from geometry.errors import InvalidConfiguration

Point = tuple[Fraction, Fraction]


def _require_plane(A: PointConfiguration) -> None:
    if A.d != 2:
        raise InvalidConfiguration(
            f"the chamber form is implemented in the plane only; the configuration lies in R^{A.d}"
        )
    A.require_full_dimension("the chamber form")


def _crossing_x(P: tuple[tuple[int, ...], ...], e: tuple[int, int], f: tuple[int, int]) -> Fraction | None:
    """x-coordinate of the proper crossing of segments e, f (interiors meet in one point)."""
    (ax, ay), (bx, by) = P[e[0]], P[e[1]]
    (cx, cy), (dx, dy) = P[f[0]], P[f[1]]

    def orient(px: int, py: int, qx: int, qy: int, rx: int, ry: int) -> int:
        v = (qx - px) * (ry - py) - (qy - py) * (rx - px)
        return (v > 0) - (v < 0)

    o1 = orient(ax, ay, bx, by, cx, cy)
    o2 = orient(ax, ay, bx, by, dx, dy)
    o3 = orient(cx, cy, dx, dy, ax, ay)
    o4 = orient(cx, cy, dx, dy, bx, by)
    if o1 * o2 >= 0 or o3 * o4 >= 0:
        return None  # touching or overlapping configurations meet at points of A
    # a + s (b - a) with s = cross(c - a, d - c) / cross(b - a, d - c)
    den = (bx - ax) * (dy - cy) - (by - ay) * (dx - cx)
    num = (cx - ax) * (dy - cy) - (cy - ay) * (dx - cx)
    s = Fraction(num, den)
    return ax + s * (bx - ax)


def chamber_points(A: PointConfiguration) -> list[Point]:
    """One exact interior point of every chamber (in the integer coordinates of
    :attr:`PointConfiguration.integer_points`), possibly several per chamber.

    Examples
    --------
    >>> from geometry.configuration import PointConfiguration
    >>> tri = PointConfiguration([[0, 0], [4, 0], [0, 4], [1, 1]])
    >>> len(chamber_points(tri)), len(chamber_sets(tri))
    (5, 3)
    """
    _require_plane(A)
    P = A.integer_points
    segs = list(itertools.combinations(range(A.n), 2))
    xs: set[Fraction] = {Fraction(p[0]) for p in P}
    for e, f in itertools.combinations(segs, 2):
        if len({*e, *f}) < 4:
            continue
        x = _crossing_x(P, e, f)
        if x is not None:
            xs.add(x)
    xs_sorted = sorted(xs)
    samples: list[Point] = []
    for x0, x1 in itertools.pairwise(xs_sorted):
        xm = (x0 + x1) / 2
        heights: set[Fraction] = set()
        for i, j in segs:
            (ax, ay), (bx, by) = P[i], P[j]
            if ax == bx or not (min(ax, bx) < xm < max(ax, bx)):
                continue
            heights.add(ay + (by - ay) * (xm - ax) / (bx - ax))
        hs = sorted(heights)
        for y0, y1 in itertools.pairwise(hs):
            samples.append((xm, (y0 + y1) / 2))
    return samples


def chamber_sets(A: PointConfiguration, simps: tuple[Simplex, ...] | None = None) -> list[frozenset[int]]:
    """The distinct sets ``{j : simps[j] contains the chamber}`` over all chambers, sorted.

    ``simps`` defaults to all triangles of A.  Each sample point is classified once against
    the ``C(n, 2)`` lines through pairs of points (exact integer signs); a triangle contains
    it iff it lies strictly on the inner side of the triangle's three edge lines.
    """
    _require_plane(A)
    if simps is None:
        simps = d_simplices(A)
    P = A.integer_points
    pairs = list(itertools.combinations(range(A.n), 2))
    bit = {e: 1 << k for k, e in enumerate(pairs)}
    # L_ij(x, y) = cross(b - a, p - a) = ux*y - uy*x + (uy*ax - ux*ay), a = P[i], b = P[j]
    lines = []
    for i, j in pairs:
        (ax, ay), (bx, by) = P[i], P[j]
        ux, uy = bx - ax, by - ay
        lines.append((ux, -uy, uy * ax - ux * ay))
    need: list[tuple[int, int]] = []  # per triangle: (bits that must be > 0, bits that must be < 0)
    for t in simps:
        a, b, c = t
        (ax, ay), (bx, by), (cx, cy) = P[a], P[b], P[c]
        o = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)
        ccw = (a, b, c) if o > 0 else (a, c, b)
        pos = neg = 0
        for u, v in ((ccw[0], ccw[1]), (ccw[1], ccw[2]), (ccw[2], ccw[0])):
            if u < v:
                pos |= bit[(u, v)]
            else:
                neg |= bit[(v, u)]
        need.append((pos, neg))
    found: set[frozenset[int]] = set()
    seen: set[tuple[int, int]] = set()
    for px, py in chamber_points(A):
        # p = (X/Q, Y/S): sign(L) = sign(A*Y*Q + B*X*S + C*Q*S)
        X, Q, Y, S = px.numerator, px.denominator, py.numerator, py.denominator
        YQ, XS, QS = Y * Q, X * S, Q * S
        pos = neg = 0
        for k, (la, lb, lc) in enumerate(lines):
            v = la * YQ + lb * XS + lc * QS
            if v > 0:
                pos |= 1 << k
            elif v < 0:
                neg |= 1 << k
        if (pos, neg) in seen:
            continue
        seen.add((pos, neg))
        found.add(frozenset(j for j, (rp, rn) in enumerate(need) if pos & rp == rp and neg & rn == rn))
    return sorted(found, key=lambda s: sorted(s))


def p2_chambers(A: PointConfiguration, fine: bool = False) -> LinearSystem:
    """Formulation 2 in chamber (set partitioning) form, exactly; planar configurations.

    Parameters
    ----------
    A : PointConfiguration
        Full-dimensional in ``R^2``; degenerate configurations are allowed.
    fine : bool
        Only empty triangles as variables (the chambers are those of all segments).

    Returns
    -------
    LinearSystem
        Variables: triangles (sorted tuples), ``x >= 0``; one row
        ``sum_{t ⊇ c} x_t == 1`` named ``"chamber k"`` per distinct chamber.

    Raises
    ------
    InvalidConfiguration
        If ``A`` is not planar or not full-dimensional.
    """
    _require_plane(A)
    simps = d_simplices(A, fine)
    rows = [
        Row({j: ONE for j in sorted(s)}, "==", ONE, f"chamber {k}")
        for k, s in enumerate(chamber_sets(A, simps))
    ]
    return LinearSystem(
        simps,
        rows,
        lower=[ZERO] * len(simps),
        upper=None,
        name=f"Formulation 2{' (fine)' if fine else ''}, chamber form, of {A.name or 'A'}",
    )
