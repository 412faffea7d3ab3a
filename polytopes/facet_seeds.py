r"""Facets of a down-closed 0/1 polytope proposed by HiGHS and certified exactly.

For ``P = conv(X)`` with ``X`` down-closed (:mod:`polytopes.facet_orbits`) the nontrivial
facets are the vertices of the polar ``Q = {y : y.x <= 1 for x in X}``.  A positive
objective ``c`` is bounded on Q, and ``max c.y`` over Q is the facet of P that the ray from 0
through ``c`` leaves P by (LP duality: the optimum is the gauge of ``c``).  HiGHS (floating
point) solves the LP; its tight set only *proposes* a facet.  :func:`certify_facet` then
proves it exactly: the hyperplane through the proposed tight points is computed over the
integers (python-flint), the row must be valid on every point of X, and its tight points,
recomputed exactly, must have affine rank ``n`` (n affinely independent points on a valid
hyperplane of a full-dimensional polytope: a facet).  A float answer that fails is dropped.

The walk of :mod:`polytopes.facet_orbits` starts from these facets (``seeds``): on the
9-gon its exact first LP and the exact LPs that leave a degenerate first vertex take
minutes, the HiGHS proposals milliseconds each.

Examples
--------
The independent sets of the path 0 - 1 - 2; the two nontrivial facets are the edges:

>>> X = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1)]
>>> certify_facet(X, (1, 1, 0), 1), certify_facet(X, (1, 1, 1), 2)
(((1, 1, 0), 1), None)
>>> sorted(highs_facets(X, 20, seed=1))
[((0, 1, 1), 1), ((1, 1, 0), 1)]
"""

from __future__ import annotations

import math
import random
from collections.abc import Sequence

import numpy as np

__all__ = ["certify_facet", "clique_facets", "highs_facets", "lift"]

Facet = tuple[tuple[int, ...], int]


def certify_facet(X: Sequence[Sequence[int]] | np.ndarray, a: Sequence[int], b: int) -> Facet | None:
    """``(a, b)`` as coprime integers when ``a.x <= b`` is exactly a facet of ``conv(X)``
    (valid on every point, ``n`` affinely independent tight points; X full-dimensional),
    else None.  Integer arithmetic throughout (int64 products of small integers, flint rank).
    """
    import flint

    M = np.asarray(X, dtype=np.int64)
    n = M.shape[1]
    g = math.gcd(*map(int, a), int(b))
    if g == 0:
        return None
    a, b = tuple(int(x) // g for x in a), int(b) // g
    vals = M @ np.array(a, dtype=np.int64)
    if int(vals.max()) > b:
        return None
    tight = M[vals == b]
    if len(tight) < n:
        return None
    H = flint.fmpz_mat([[*map(int, r), 1] for r in tight.tolist()])
    return (a, b) if H.rank() == n else None


def _hyperplane(T: np.ndarray) -> Facet | None:
    """The integer hyperplane ``a.x = b`` through the points T when it is unique."""
    import flint

    n = T.shape[1]
    K, nullity = flint.fmpz_mat([[*map(int, r), -1] for r in T.tolist()]).nullspace()
    if nullity != 1:
        return None
    v = [int(K[i, 0]) for i in range(n + 1)]
    g = math.gcd(*v)
    v = [x // g for x in v]
    if v[n] < 0 or (v[n] == 0 and min(v[:n]) < 0):
        v = [-x for x in v]
    return tuple(v[:n]), v[n]


def highs_facets(
    X: Sequence[Sequence[int]] | np.ndarray,
    count: int,
    seed: int = 0,
    spread: int = 3,
    tol: float = 1e-7,
) -> set[Facet]:
    """Nontrivial facets of ``conv(X)``, each exactly certified (:func:`certify_facet`), from
    ``count`` HiGHS LPs ``max c.y`` over the polar Q: ``c`` is a random positive combination
    of ``spread`` random points of X plus a small positive noise (a ray from 0 through the
    inside of P near a few of its vertices, which tends to leave P by a facet with few tight
    points).  Proposals that HiGHS gets wrong (degenerate optimum, round-off) are dropped.
    """
    import highspy

    from polytopes.highs import new_highs

    M = np.asarray(X, dtype=np.int64)
    rows = M[M.any(axis=1)]
    m, n = rows.shape
    h = new_highs()
    inf = highspy.kHighsInf
    lp = highspy.HighsLp()
    lp.num_col_, lp.num_row_ = n, m
    lp.col_cost_ = np.zeros(n)
    lp.col_lower_ = np.full(n, -inf)
    lp.col_upper_ = np.full(n, inf)
    lp.row_lower_ = np.full(m, -inf)
    lp.row_upper_ = np.ones(m)
    A = rows.T  # column-wise
    starts, index, value = [0], [], []
    for j in range(n):
        nz = np.nonzero(A[j])[0]
        index.extend(nz.tolist())
        value.extend([1.0] * len(nz))
        starts.append(len(index))
    lp.a_matrix_.format_ = highspy.MatrixFormat.kColwise
    lp.a_matrix_.start_ = np.array(starts, dtype=np.int32)
    lp.a_matrix_.index_ = np.array(index, dtype=np.int32)
    lp.a_matrix_.value_ = np.array(value)
    lp.sense_ = highspy.ObjSense.kMaximize
    h.passModel(lp)
    rng = random.Random(seed)
    out: set[Facet] = set()
    for _ in range(count):
        c = np.zeros(n)
        for _ in range(spread):
            c += rng.random() * rows[rng.randrange(m)]
        c += np.array([rng.random() * 1e-2 for _ in range(n)]) + 1e-3
        h.changeColsCost(n, np.arange(n, dtype=np.int32), c)
        h.run()
        if h.getModelStatus() != highspy.HighsModelStatus.kOptimal:
            continue
        y = np.array(h.getSolution().col_value)
        T = rows[np.abs(rows @ y - 1.0) < tol]
        if len(T) < n:
            continue
        hyp = _hyperplane(T)
        if hyp is None:
            continue
        got = certify_facet(M, *hyp)
        if got is not None and got[1] > 0:
            out.add(got)
    return out


def clique_facets(cross: Sequence[int], n: int) -> set[Facet]:
    """The maximal clique rows ``sum_{e in K} x_e <= 1`` (``|K| >= 2``) of the graph with
    neighbour bitmasks ``cross``: facets of its stable-set polytope (Padberg 1973, On the
    facial structure of set packing polyhedra, Math. Programming 5, Thm. 1), returned
    uncertified (pass each through :func:`certify_facet`).  Bron-Kerbosch with pivoting.

    >>> sorted(clique_facets([0b010, 0b101, 0b010], 3))  # the path 0 - 1 - 2
    [((0, 1, 1), 1), ((1, 1, 0), 1)]
    """
    out: set[Facet] = set()

    def bk(r: int, p: int, x: int) -> None:
        if not p and not x:
            if r.bit_count() >= 2:
                out.add((tuple(r >> j & 1 for j in range(n)), 1))
            return
        u = max(((p | x) >> j & 1) * (p & cross[j]).bit_count() for j in range(n))
        piv = next(j for j in range(n) if (p | x) >> j & 1 and (p & cross[j]).bit_count() == u)
        cand = p & ~cross[piv]
        for v in range(n):
            if cand >> v & 1:
                bk(r | 1 << v, p & cross[v], x & cross[v])
                p &= ~(1 << v)
                x |= 1 << v

    bk(0, (1 << n) - 1, 0)
    return out


def lift(X: Sequence[Sequence[int]] | np.ndarray, a: Sequence[int], b: int, order: Sequence[int]) -> Facet:
    """Sequential maximal lifting of ``a.x <= b`` (valid on X, zero on the coordinates
    ``order``) in that order: ``a_j = b - max{a.x : x in X, x_j = 1}`` (exact, by enumeration).
    For an independence system X this turns a facet of ``conv(X) ∩ {x_J = 0}`` into one of
    ``conv(X)`` (Padberg 1973; Nemhauser-Wolsey II.2.1, Prop. 1.1); the result is certified by
    :func:`certify_facet` anyway.

    >>> X = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1)]
    >>> lift(X, (1, 0, 0), 1, [1])  # x0 <= 1 on {x1 = 0} lifts to the edge x0 + x1 <= 1
    ((1, 1, 0), 1)
    """
    M = np.asarray(X, dtype=np.int64)
    row = np.array(a, dtype=np.int64)
    for j in order:
        if row[j]:
            raise ValueError("lift: a lifted coordinate has a nonzero coefficient")
        with_j = M[M[:, j] == 1]
        row[j] = b - int((with_j @ row).max()) if len(with_j) else 0
    return tuple(int(x) for x in row), int(b)
