"""Start families and the fast float evaluator of the integrality-gap hunt (YY §5).

A configuration of the hunt is a convex polygon with one interior point (the *center*),
on an integer grid: points ``(X / R, Y / R)`` with integers ``X, Y`` and the grid
``R`` (so every denominator divides ``R``).  For these the MWT is the star dynamic program
(the center's neighbours, pockets triangulated by the convex-polygon DP), and the
(1.2) LP over the empty triangles is solved by HiGHS in floats.  Both are *search*
values only; a record is certified exactly by :func:`tripoly.search.gap.certify`.

Families (:func:`start`):

* ``polygon``: the regular k-gon (radius ``R``, rounded to the grid) + its center;
* ``offset``: the same with the center moved by a fraction of the inradius;
* ``random``: a random convex k-gon near the circle (radial noise) + a point near the middle.

The sensitivities (:func:`evaluate`) are the envelope-theorem derivatives: with the
combinatorics fixed, ``d LP / d p = sum_t x_t d c(t) / d p`` over the LP optimum ``x``
and ``d MWT / d p = sum_{e in T} d |e| / d p`` over the optimal triangulation ``T``.

Examples
--------
>>> P = start("polygon", 13, 0, grid=1000)
>>> ev = evaluate(P, 0)
>>> round(ev.ratio, 4)
1.0018
"""

from __future__ import annotations

import itertools
import math
import random
from dataclasses import dataclass
from typing import Any

import numpy as np

FAMILIES = ("polygon", "offset", "random")
"""The start families of :func:`start`."""

IntPoints = list[tuple[int, int]]


def start(family: str, k: int, seed: int, grid: int = 1000) -> IntPoints:
    """Integer points (center first, then the polygon counter-clockwise) of a family."""
    if family not in FAMILIES:
        raise ValueError(f"unknown gap family {family!r} (one of {', '.join(FAMILIES)})")
    rng = random.Random(f"gap:{family}:{k}:{seed}")
    pts: IntPoints = []
    for i in range(k):
        a = 2 * math.pi * i / k + math.pi / 2
        r = grid * (1 + (0.03 * (rng.random() - 0.5) if family == "random" else 0.0))
        if family == "random":
            a += 0.3 * (rng.random() - 0.5) * 2 * math.pi / k
        pts.append((round(r * math.cos(a)), round(r * math.sin(a))))
    c = (0, 0)
    if family != "polygon":
        inr = grid * math.cos(math.pi / k)
        t = rng.random() * 2 * math.pi
        s = 0.15 * rng.random() * inr
        c = (round(s * math.cos(t)), round(s * math.sin(t)))
    return [c, *pts]


def valid(P: IntPoints) -> bool:
    """Points 1.. in strictly convex position counter-clockwise, point 0 strictly inside,
    no three points collinear (general position)."""
    Q = np.array(P, dtype=np.int64)
    n = len(P)
    if n < 4 or len(set(P)) != n:
        return False
    k = n - 1
    for i in range(1, n):
        a, b = Q[i], Q[1 + i % k]
        d = b - a
        o = d[0] * (Q[:, 1] - a[1]) - d[1] * (Q[:, 0] - a[0])
        o[i] = 1
        o[1 + i % k] = 1
        if (o <= 0).any():
            return False
    for i, j in itertools.combinations(range(n), 2):
        d = Q[j] - Q[i]
        o = d[0] * (Q[:, 1] - Q[i][1]) - d[1] * (Q[:, 0] - Q[i][0])
        o[[i, j]] = 1
        if (o == 0).any():
            return False
    return True


@dataclass
class Evaluation:
    """Float values of one configuration, with the ratio's gradient (per coordinate)."""

    ratio: float
    lp: float
    mwt: float
    grad: np.ndarray
    triangulation: list[tuple[int, int, int]]


def _orient(Q: Any, a: int, b: int, c: int) -> int:
    return int((Q[b][0] - Q[a][0]) * (Q[c][1] - Q[a][1]) - (Q[b][1] - Q[a][1]) * (Q[c][0] - Q[a][0]))


def star_mwt(P: IntPoints, center: int = 0) -> tuple[float, list[tuple[int, int, int]]]:
    """MWT weight and triangles of a convex polygon with one interior point (floats): the
    best star of the center, pockets by the convex-polygon DP (as
    :func:`proofs.verify_yy.star_lower_bound`)."""
    Q = P  # exact Python integers (any size)
    h = [i for i in range(len(P)) if i != center]
    k = len(h)

    def ln(a: int, b: int) -> float:
        return math.dist(P[a], P[b])

    W: dict[tuple[int, int], float] = {(a, a + 1): 0.0 for a in range(2 * k - 1)}
    arg: dict[tuple[int, int], int] = {}
    for gap in range(2, k):
        for a in range(2 * k - gap):
            b = a + gap
            j = min(range(a + 1, b), key=lambda j: W[(a, j)] + W[(j, b)])
            arg[(a, b)] = j
            W[(a, b)] = ln(h[a % k], h[b % k]) + W[(a, j)] + W[(j, b)]
    hull = sum(ln(h[i], h[(i + 1) % k]) for i in range(k))
    best, best_path = math.inf, []
    for s0 in range(k):
        dist: dict[int, float] = {s0: 0.0}
        prev: dict[int, int] = {}
        for v in range(s0 + 1, s0 + k + 1):
            for u in range(s0, v):
                if u in dist and v - u < k and _orient(Q, center, h[u % k], h[v % k]) > 0:
                    val = dist[u] + ln(center, h[v % k]) + W[(u, v)]
                    if val < dist.get(v, math.inf):
                        dist[v], prev[v] = val, u
        if s0 + k in dist and dist[s0 + k] < best:
            best = dist[s0 + k]
            path, v = [s0 + k], s0 + k
            while v != s0:
                v = prev[v]
                path.append(v)
            best_path = path[::-1]
    tris: list[tuple[int, int, int]] = []

    def pocket(a: int, b: int) -> None:
        if b - a < 2:
            return
        j = arg[(a, b)]
        tris.append(tuple(sorted((h[a % k], h[j % k], h[b % k]))))  # type: ignore[arg-type]
        pocket(a, j)
        pocket(j, b)

    for u, v in itertools.pairwise(best_path):
        tris.append(tuple(sorted((center, h[u % k], h[v % k]))))  # type: ignore[arg-type]
        pocket(u, v)
    return hull + best, sorted(set(tris))


def empty_triangles(P: IntPoints) -> list[tuple[int, int, int]]:
    """All empty triangles (exact integer orientations, vectorized)."""
    Q = np.array(P, dtype=np.int64)
    n = len(P)
    d = Q[None, :, :] - Q[:, None, :]  # d[a, b] = Q[b] - Q[a]
    # O[a, b, m] = orient(a, b, m) > 0
    O = (d[:, :, None, 0] * d[:, None, :, 1] - d[:, :, None, 1] * d[:, None, :, 0]) > 0
    T = np.array(list(itertools.combinations(range(n), 3)), dtype=np.int64)
    a, b, c = T[:, 0], T[:, 1], T[:, 2]
    ccw = O[a, b, c]
    b2, c2 = np.where(ccw, b, c), np.where(ccw, c, b)
    inside = (O[a, b2] & O[b2, c2] & O[c2, a]).any(axis=1)
    return [tuple(int(v) for v in t) for t in T[~inside]]  # type: ignore[misc]


def lp_float(P: IntPoints) -> tuple[float, dict[tuple[int, int, int], float]]:
    """The (1.2) LP with YY costs over all empty triangles, by HiGHS: value and ``x``."""
    from scipy.optimize import linprog
    from scipy.sparse import coo_matrix

    Q = np.array(P, dtype=np.int64)
    k = len(P) - 1
    hull = {tuple(sorted((1 + i, 1 + (i + 1) % k))) for i in range(k)}
    tris = empty_triangles(P)
    rows: dict[tuple[int, int], int] = {}
    I, J, V = [], [], []
    cost = np.zeros(len(tris))
    for j, t in enumerate(tris):
        for a, b in itertools.combinations(t, 2):
            c = next(v for v in t if v not in (a, b))
            e = (a, b)
            r = rows.setdefault(e, len(rows))
            I.append(r)
            J.append(j)
            V.append(1.0 if e in hull else float(np.sign(_orient(Q, a, b, c))))
            cost[j] += math.dist(P[a], P[b]) * (1.0 if e in hull else 0.5)
    rhs = np.array([1.0 if e in hull else 0.0 for e in sorted(rows, key=rows.__getitem__)])
    A = coo_matrix((V, (I, J)), shape=(len(rows), len(tris))).tocsr()
    res = linprog(cost, A_eq=A, b_eq=rhs, bounds=(0, None), method="highs")
    if res.status != 0:
        raise ValueError(f"the LP did not solve: {res.message}")
    return float(res.fun), {t: float(v) for t, v in zip(tris, res.x, strict=True) if v > 1e-9}


def _edge_grad(P: IntPoints, g: np.ndarray, a: int, b: int, w: float) -> None:
    d = np.subtract(P[a], P[b], dtype=float)
    L = float(np.hypot(*d))
    g[a] += w * d / L
    g[b] -= w * d / L


def evaluate(P: IntPoints, center: int = 0) -> Evaluation:
    """Ratio MWT / LP (floats) and its gradient with respect to the coordinates."""
    lp, x = lp_float(P)
    mwt, tris = star_mwt(P, center)
    k = len(P) - 1
    hull = {tuple(sorted((1 + i, 1 + (i + 1) % k))) for i in range(k)}
    gl = np.zeros((len(P), 2))
    for t, v in x.items():
        for a, b in itertools.combinations(t, 2):
            _edge_grad(P, gl, a, b, v * (1.0 if (a, b) in hull else 0.5))
    gm = np.zeros((len(P), 2))
    for a, b in {e for t in tris for e in itertools.combinations(t, 2)}:
        _edge_grad(P, gm, a, b, 1.0)
    grad = (gm * lp - mwt * gl) / lp**2
    return Evaluation(mwt / lp, lp, mwt, grad, tris)
