"""Shrinking a counterexample while it still fails.

First delete points (one at a time, greedily, restarting after each success), then move
coordinates toward small integers and simpler rationals: for each coordinate try ``0``,
the nearest integer, halving toward zero, and ``limit_denominator`` of decreasing size.
Every candidate must still be a valid configuration (distinct points, full dimension) and
still fail the claim.

Examples
--------
>>> from geometry.configuration import PointConfiguration
>>> A = PointConfiguration([[0, 0], [7, 1], [3, 9], [5, 5], [1, 8]])
>>> fails = lambda B: B.n >= 3 and any(p[0] > 4 for p in B.points)
>>> B = shrink(A, fails, min_points=3)
>>> B.n, fails(B)
(3, True)
"""

from __future__ import annotations

import time
from collections.abc import Callable
from fractions import Fraction

from geometry.configuration import PointConfiguration
from geometry.errors import InvalidConfiguration


def _simpler(x: Fraction) -> list[Fraction]:
    cands = [Fraction(0), Fraction(round(x)), Fraction(int(x / 2)) if abs(x) >= 2 else x]
    for den in (1, 2, 4, 10, 100):
        cands.append(x.limit_denominator(den))
    seen: list[Fraction] = []
    for c in cands:
        if (
            c != x
            and c not in seen
            and (abs(c.numerator) + c.denominator) < (abs(x.numerator) + x.denominator)
        ):
            seen.append(c)
    return seen


def shrink(
    A: PointConfiguration,
    fails: Callable[[PointConfiguration], bool],
    min_points: int | None = None,
    seconds: float = 60.0,
) -> PointConfiguration:
    """A smaller configuration that still fails (``fails(B)`` is True), within a time budget."""
    deadline = time.monotonic() + seconds
    min_points = A.d + 1 if min_points is None else min_points
    best = A

    def ok(B: PointConfiguration) -> bool:
        if not B.is_full_dimensional:
            return False
        try:
            return bool(fails(B))
        except InvalidConfiguration:
            return False

    changed = True
    while changed and time.monotonic() < deadline:
        changed = False
        for i in range(best.n):
            if best.n <= min_points or time.monotonic() > deadline:
                break
            B = best.delete(i)
            if ok(B):
                best, changed = B, True
                break
    changed = True
    while changed and time.monotonic() < deadline:
        changed = False
        for i in range(best.n):
            for j in range(best.d):
                for c in _simpler(best.points[i][j]):
                    pts = [list(p) for p in best.points]
                    pts[i][j] = c
                    try:
                        B = PointConfiguration(pts, name=best.name)
                    except InvalidConfiguration:
                        continue
                    if ok(B):
                        best, changed = B, True
                        break
                if time.monotonic() > deadline:
                    return best
    return best
