"""Enumeration and counting of all triangulations (or all fine ones) of a configuration.

Every triangulation is generated exactly once, in any dimension and for any
full-dimensional configuration, degenerate ones included (points on hull facets, grids,
the cube) -- not only the regular ones and not only one flip component.

Algorithm (advancing front).  Fix a rational point ``q`` in the interior of ``conv(A)``
on no hyperplane spanned by points of ``A`` (found and verified exactly).  Every
triangulation has exactly one simplex containing ``q``, and it contains ``q`` in its
interior: the first choice branches over those.  A partial complex ``K`` (pairwise proper
simplices) has a *front*: the *open facets*, (d-1)-faces not on the boundary of
``conv(A)`` (:func:`geometry.hull.is_boundary_face`) that belong to exactly one simplex of
``K``, each with the side it is covered from.  In any triangulation extending ``K``, the
smallest open facet ``f`` has exactly one simplex on its uncovered side, so branching over
the candidates ``f ∪ {v}`` (``v`` beyond ``f``) compatible with ``K`` partitions the
extensions; a front with no open facet is a triangulation (every interior facet is
matched, so the union is closed and open in the interior of ``conv(A)``).

Counting memoizes on the front.  For a simplex ``σ`` on the uncovered side of a front
facet, "``σ`` is compatible with ``K``" is equivalent to "``σ`` intersects every front
facet properly": the part of ``conv(A)`` covered by ``K`` meets the uncovered part only
in the closed front facets, and a simplex entering the covered region would have to
cross a front facet through its interior.  Hence the completions of ``K`` depend only on
its (oriented) front -- a dynamic program over fronts instead of a search over
complexes.  Listing memoizes the number of completions per front and walks that memo
(the DAG of live fronts), so no dead end is ever entered twice.  Counting runs the same
program forwards, in order of covered volume, keeping only the fronts within one simplex
volume of the sweep (:mod:`geometry.counting`), with the facets numbered along the main
diagonal, which meets far fewer fronts.

Compatibility of simplices is precomputed as bitmasks from the circuits of ``A``
(:func:`geometry.intersection.incompatibility_masks`); fine triangulations are the
triangulations using only empty simplices (:func:`geometry.empty.empty_simplices`): a
point in a closed simplex of a triangulation that is not one of its vertices is a vertex
of no simplex.

Examples
--------
>>> from geometry.configuration import PointConfiguration
>>> hexagon = PointConfiguration([[2, 0], [1, 2], [-1, 2], [-2, 0], [-1, -2], [1, -2]])
>>> count_triangulations(hexagon)
14
>>> pc = PointConfiguration([[0, 0], [10, 0], [3, 9], [-8, 6], [-8, -6], [3, -9]])
>>> count_triangulations(pc), count_triangulations(pc, fine=True)
(16, 11)
>>> T = next(triangulations(pc, fine=True))
>>> T.is_fine(), T.is_valid()
(True, True)
"""

from __future__ import annotations

import math
import random
import sys
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from fractions import Fraction
from functools import lru_cache
from typing import Any

import numpy as np

from geometry.configuration import PointConfiguration, Simplex
from geometry.counting import FrontSystem, count_fronts
from geometry.empty import empty_simplices
from geometry.errors import InvalidConfiguration
from geometry.hull import placing_triangulation
from geometry.intersection import incompatibility_masks, incompatibility_rows
from geometry.predicates import combinations_array, determinants, hyperplanes
from geometry.simplices import simplices as all_simplices
from geometry.triangulation import Triangulation

__all__ = ["count_triangulations", "generic_interior_point", "triangulations"]

Progress = Callable[[int], Any] | Any
"""A callback ``f(k)`` or a tqdm-like object with ``update(k)`` (and optionally ``total``)."""


# ---------------------------------------------------------------------- progress adapter
class _Reporter:
    def __init__(self, progress: Progress | None) -> None:
        self._p = progress

    def total(self, n: int) -> None:
        p = self._p
        if p is not None and not callable(p) and hasattr(p, "total"):
            try:
                p.total = n
                if hasattr(p, "refresh"):
                    p.refresh()
            except (AttributeError, TypeError):  # pragma: no cover - read-only total
                pass

    def advance(self, k: int) -> None:
        p = self._p
        if p is None or k == 0:
            return
        if hasattr(p, "update"):
            p.update(k)
        elif callable(p):
            p(k)
        else:
            raise InvalidConfiguration(
                f"progress must be a callable or have update(), got {type(p).__name__}"
            )


# ---------------------------------------------------------------------- generic point
def generic_interior_point(A: PointConfiguration, seed: int = 0) -> tuple[Fraction, ...]:
    """A rational point in the interior of ``conv(A)`` on no hyperplane spanned by points.

    A positive random combination of the vertices of a full-dimensional simplex of ``A``
    (the first one in placing order), verified exactly against every hyperplane spanned by
    ``d`` affinely independent points; retried with new weights (seeded) if it fails.

    Examples
    --------
    >>> from geometry.configuration import PointConfiguration
    >>> sq = PointConfiguration([[0, 0], [2, 0], [2, 2], [0, 2]])
    >>> q = generic_interior_point(sq)
    >>> all(0 < x < 2 for x in q) and q[0] != q[1] and q[0] + q[1] != 2
    True
    """
    base, w = _generic_weights(A, seed)
    tot = sum(w)
    return tuple(
        sum((Fraction(wi) * A.points[b][c] for wi, b in zip(w, base, strict=True)), Fraction(0)) / tot
        for c in range(A.d)
    )


@lru_cache(maxsize=64)
def _generic_weights(A: PointConfiguration, seed: int = 0) -> tuple[tuple[int, ...], tuple[int, ...]]:
    """``(base, w)``: the generic point is ``sum_b w_b A[b] / sum_b w_b``."""
    A.require_full_dimension("a generic interior point")
    d, n = A.d, A.n
    base: list[int] = []
    for i in range(n):
        if len(base) < d + 1 and A.is_independent((*base, i)):
            base.append(i)
    rng = random.Random(seed)
    for _ in range(200):
        w = tuple(rng.randint(1, 10**6) for _ in base)
        if _is_generic(A, tuple(base), w):
            return tuple(base), w
    raise ArithmeticError("no generic interior point found")  # pragma: no cover


def _point_values(
    A: PointConfiguration, normal: np.ndarray, offset: np.ndarray, base: tuple[int, ...], w: tuple[int, ...]
) -> np.ndarray:
    """``sign(normal . Q + offset W)`` for the generic point ``q = Q / W`` (``Q = sum_b w_b
    A[b]``, ``W = sum_b w_b`` in integer coordinates): the sign of each hyperplane's
    functional at ``q``, exactly (int64 when provably in range, else Python integers)."""
    P: Any = A.int_array
    W = sum(w)
    Q = [sum(wi * int(P[b][c]) for wi, b in zip(w, base, strict=True)) for c in range(A.d)]
    if normal.shape[0] == 0:
        return np.zeros(0, dtype=np.int8)
    big = max(int(np.abs(normal).max()), int(np.abs(offset).max()), 1)
    if normal.dtype == np.int64 and big * (A.d + 1) * max(W, *map(abs, Q)) < 2**62:
        val = normal @ np.array(Q, dtype=np.int64) + offset * W
    else:
        val = normal.astype(object) @ np.array(Q, dtype=object) + offset.astype(object) * W
    return np.sign(val).astype(np.int8)


def _is_generic(A: PointConfiguration, base: tuple[int, ...], w: tuple[int, ...]) -> bool:
    """Whether ``q = sum_b w_b A[b] / W`` is no point of ``A`` and lies on no hyperplane
    spanned by ``d`` points of ``A`` (a ``d``-subset with nonzero normal), exactly."""
    n, d = A.n, A.d
    P: Any = A.int_array
    W = sum(w)
    Q = [sum(wi * int(P[b][c]) for wi, b in zip(w, base, strict=True)) for c in range(d)]
    if any(all(W * int(P[i][c]) == Q[c] for c in range(d)) for i in range(n)):
        return False
    for block in combinations_array(n, d):
        normal, offset = hyperplanes(A, block)
        zero = _point_values(A, normal, offset, base, w) == 0
        if (zero & (normal != 0).any(axis=1)).any():
            return False
    return True


def _side_signs(normal: np.ndarray, offset: np.ndarray, X: np.ndarray) -> np.ndarray:
    """``sign det(f, p)`` for every hyperplane functional ``(normal, offset)`` of a facet
    ``f`` (:func:`geometry.predicates.hyperplanes`) and every row ``p`` of ``X`` (the
    integer points, of the functionals' dtype), in blocks."""
    out = np.empty((normal.shape[0], X.shape[0]), dtype=np.int8)
    step = max(1, 2_000_000 // max(X.shape[0], 1))
    for a in range(0, normal.shape[0], step):
        b = slice(a, a + step)
        out[b] = np.sign(normal[b] @ X.T + offset[b, None]).astype(np.int8)
    return out


# ---------------------------------------------------------------------- the search problem
@dataclass
class _Problem:
    """Precomputed data of the advancing-front search."""

    configuration: PointConfiguration
    simplices: list[Simplex]
    incompat: list[int]  # bitmask over simplices
    own: list[int]  # per simplex: bits (facet, side covered by the simplex) of its interior facets
    opp: list[int]  # per simplex: the partner bits (the same facets covered from the other side)
    cands: dict[int, list[int]]  # front bit b -> simplices whose own bits contain b ^ 1
    starts: list[int]  # simplices containing the generic point
    even: int  # mask of the even bit positions (for swapping partner bits)


def _sweep_key(A: PointConfiguration) -> list[Fraction]:
    """A generic linear functional of the points (lexicographic sweep direction)."""
    d = A.d
    eps = [Fraction(1, 1000 ** (c + 1) * 7 ** (c + 1)) for c in range(d)]
    return [p[0] + sum(eps[c - 1] * p[c] for c in range(1, d)) for p in A.points]


@dataclass
class _Fronts:
    """The front structure of the search (everything but pairwise compatibility)."""

    simplices: list[Simplex]
    facets: list[Simplex]  # interior facets of the candidates, numbered along the sweep
    own: list[int]
    opp: list[int]
    cands: dict[int, list[int]]
    starts: list[int]
    even: int
    volumes: list[int]  # volumes of the simplices, in units of their gcd
    unit: int  # that gcd (a determinant in the configuration's integer coordinates)


def _diagonal_key(A: PointConfiguration) -> Callable[[Simplex], tuple[Any, ...]]:
    """Facets by the sum of all coordinates of their vertices, then (in the plane) by the
    distance of their coordinate sums from the main diagonal, ``|sum x - sum y|``, then
    by the sums of the last, second-last, ... coordinate (a sweep along the main diagonal,
    each antidiagonal from its middle outwards).

    Measured on grids, the diagonal order reaches about 10x fewer fronts than the
    lexicographic one (grid:6x6, fine: 2.05 M against 19.9 M), and taking each antidiagonal
    from the middle 19% fewer again (1.66 M); in higher dimensions the middle-out step
    costs fronts (4-cube +29%, Δ3×Δ3 +9%), so it is planar only (docs/performance.md).
    """
    P = A.int_array  # the points scaled by a positive integer: the same order
    W = [P.sum(axis=1).tolist(), *(P[:, c].tolist() for c in range(A.d - 1, 0, -1))]
    if A.d == 2:
        X, Y = P[:, 0].tolist(), P[:, 1].tolist()

        def key2(f: Simplex) -> tuple[Any, ...]:
            sx, sy = sum(X[v] for v in f), sum(Y[v] for v in f)
            return (sx + sy, abs(sx - sy), sy, f)

        return key2

    def key(f: Simplex) -> tuple[Any, ...]:
        return (*(sum(col[v] for v in f) for col in W), f)

    return key


@lru_cache(maxsize=64)
def _fronts(A: PointConfiguration, fine: bool, order: str = "lex", star: int | None = None) -> _Fronts:
    """The front structure; ``order`` numbers the facets: ``lex`` (listing) or
    ``diagonal`` (counting, :func:`_diagonal_key`); ``star`` keeps only the simplices with
    that point as a vertex (star triangulations)."""
    A.require_full_dimension("a triangulation")
    d = A.d
    S = list(empty_simplices(A) if fine else all_simplices(A, d))
    if star is not None:  # star triangulations: only simplices with the star point as a vertex
        S = [s for s in S if star in s]
    m = len(S)
    # the facets of the candidates, each with its hyperplane functional computed once
    # (geometry.predicates.hyperplanes): the points' sides, the simplices' determinants
    # (from their first facet) and the generic point's sides all come from it
    cid: dict[Simplex, int] = {}
    fidx = np.empty((m, d + 1), dtype=np.intp)
    for j, s in enumerate(S):
        for i in range(d + 1):
            fidx[j, i] = cid.setdefault(s[:i] + s[i + 1 :], len(cid))
    candidates = list(cid)
    normal, offset = hyperplanes(A, np.array(candidates, dtype=np.intp).reshape(len(candidates), d))
    P: Any = A.int_array
    X = P if normal.dtype == P.dtype else P.astype(object)
    if m:  # det(s) = (-1)^d det(s_1..s_d, s_0)
        first = fidx[:, 0]
        dets = (normal[first] * X[[s[0] for s in S]]).sum(axis=1) + offset[first]
        dets = dets if d % 2 == 0 else -dets
    else:
        dets = np.zeros(0, dtype=np.int64)
    chi = np.sign(dets).astype(np.int8).tolist()
    interior: list[Simplex] = []
    if candidates:
        sg = _side_signs(normal, offset, X)
        inner = (sg > 0).any(axis=1) & (sg < 0).any(axis=1)  # points on both sides
        interior = [candidates[int(k)] for k in np.flatnonzero(inner)]
    if order == "diagonal":
        interior.sort(key=_diagonal_key(A))
    else:
        h = _sweep_key(A)
        interior.sort(key=lambda f: (sorted(h[v] for v in f), f))
    fid = {f: k for k, f in enumerate(interior)}
    own = [0] * m
    opp = [0] * m
    by_own: dict[int, list[int]] = {}
    for j, s in enumerate(S):
        for i in range(d + 1):
            f = s[:i] + s[i + 1 :]
            k = fid.get(f)
            if k is None:
                continue
            side = chi[j] if (d - i) % 2 == 0 else -chi[j]  # orientation of (f, s_i)
            bit = 2 * k + (0 if side > 0 else 1)
            own[j] |= 1 << bit
            opp[j] |= 1 << (bit ^ 1)
            by_own.setdefault(bit, []).append(j)
    cands = {b ^ 1: js for b, js in by_own.items()}
    base, w = _generic_weights(A)
    starts = []
    volumes: list[int] = []
    g = 1
    if m:
        # q in the interior of s: on the side of s_i of every facet, i.e. with
        # det(s, s_i := q) = (-1)^(d-i) det(facet_i, q) of the sign of det(s)
        qs = _point_values(A, normal, offset, base, w)[fidx]
        flip = np.array([(d - i) % 2 for i in range(d + 1)], dtype=bool)
        qs[:, flip] = -qs[:, flip]
        inside = (qs == np.array(chi, dtype=np.int8)[:, None]).all(axis=1)
        starts = [int(j) for j in np.flatnonzero(inside)]
        volumes = [abs(int(v)) for v in dets]
        g = math.gcd(*volumes)
        volumes = [v // g for v in volumes]
    even = int("01" * len(interior), 2) if interior else 0
    return _Fronts(S, interior, own, opp, cands, starts, even, volumes, g)


@lru_cache(maxsize=32)
def _problem(A: PointConfiguration, fine: bool, star: int | None = None) -> _Problem:
    F = _fronts(A, fine, "lex", star)
    incompat = incompatibility_masks(A, F.simplices)
    return _Problem(A, F.simplices, incompat, F.own, F.opp, F.cands, F.starts, F.even)


@lru_cache(maxsize=32)
def _front_system(
    A: PointConfiguration, fine: bool, order: str = "diagonal", star: int | None = None
) -> FrontSystem:
    """The data of the forward sweep of :func:`geometry.counting.count_fronts`.

    Besides the front bits, each simplex gets the interior facets it intersects
    improperly, from one vectorized pass over the circuits
    (:func:`geometry.intersection.incompatibility_rows`).
    """
    F = _fronts(A, fine, order, star)
    S = F.simplices
    blocked = incompatibility_rows(A, S, F.facets)
    own = [tuple(_bit_positions(x)) for x in F.own]
    return FrontSystem(len(F.facets), own, blocked, F.volumes, F.starts)


def _bit_positions(x: int) -> list[int]:
    """The positions of the set bits of ``x >= 0``, ascending."""
    if not x:
        return []
    raw = np.frombuffer(x.to_bytes((x.bit_length() + 7) // 8, "little"), dtype=np.uint8)
    out: list[int] = np.flatnonzero(np.unpackbits(raw, bitorder="little")).tolist()
    return out


class _Memo:
    """Number of completions per front, and the live children of each front."""

    def __init__(self, P: _Problem) -> None:
        self.P = P
        self.count: dict[int, int] = {0: 1}
        self.kids: dict[int, list[tuple[int, int]]] = {0: []}

    def solve(self, front: int, cmask: int) -> int:
        """Completions of any partial complex with this front (``cmask``: one such complex)."""
        count = self.count
        r = count.get(front)
        if r is not None:
            return r
        P = self.P
        incompat, own, opp, even = P.incompat, P.own, P.opp, P.even
        b = (front & -front).bit_length() - 1
        total = 0
        kids: list[tuple[int, int]] = []
        for j in P.cands.get(b, ()):
            if incompat[j] & cmask:
                continue
            closing = front & opp[j]
            partner = ((closing & even) << 1) | ((closing >> 1) & even)
            nf = (front ^ closing) | (own[j] & ~partner)
            c = count.get(nf)
            if c is None:
                c = self.solve(nf, cmask | (1 << j))
            if c:
                total += c
                kids.append((j, nf))
        count[front] = total
        self.kids[front] = kids
        return total


def _check_star(A: PointConfiguration, star: int | None) -> int | None:
    if star is None:
        return None
    if isinstance(star, bool) or not isinstance(star, int | np.integer) or not 0 <= int(star) < A.n:
        raise InvalidConfiguration(f"star point {star!r} is not a point index in 0..{A.n - 1}")
    return int(star)


def _solved(
    A: PointConfiguration, fine: bool, progress: _Reporter, star: int | None = None
) -> tuple[_Problem, _Memo, int]:
    P = _problem(A, fine, _check_star(A, star))
    memo = _Memo(P)
    progress.total(len(P.starts))
    total = 0
    limit = sys.getrecursionlimit()
    need = 4 * len(P.simplices) + 1000
    if need > limit:
        sys.setrecursionlimit(need)
    try:
        for j in P.starts:
            total += memo.solve(P.own[j], 1 << j)
            progress.advance(1)
    finally:
        if need > limit:
            sys.setrecursionlimit(limit)
    return P, memo, total


# ---------------------------------------------------------------------- public API
def count_triangulations(
    A: PointConfiguration, fine: bool = False, progress: Progress | None = None, star: int | None = None
) -> int:
    """The number of triangulations of ``A`` (all, or fine ones with ``fine=True``).

    Parameters
    ----------
    A : PointConfiguration
        Full-dimensional, any ``d``, degenerate allowed.
    fine : bool
        Count only fine (spanning) triangulations, which use every point.
    progress : callable or tqdm-like, optional
        Follows the sweep: its ``total`` is set to the volume of ``conv(A)`` (in units
        of the gcd of the candidate simplices' volumes) and it receives ``update(k)``
        (or ``progress(k)``) as the covered volume grows by ``k``.
    star : int, optional
        Count only star triangulations with respect to this point: every simplex has it as
        a vertex (the restriction CYTools uses for reflexive polytopes).

    Returns
    -------
    int
        Exact count, equal to TOPCOM's ``points2nalltriangs`` (``points2nallfinetriangs``).

    Raises
    ------
    InvalidConfiguration
        If ``A`` is not full-dimensional.

    Notes
    -----
    The fronts are swept forwards in order of covered volume
    (:func:`geometry.counting.count_fronts`): each front carries the number of partial
    triangulations reaching it and is dropped once passed on, so only about one simplex
    volume's worth of fronts is alive at a time; large sweeps run in numba kernels.

    Examples
    --------
    >>> from geometry.configuration import PointConfiguration
    >>> grid = PointConfiguration([[x, y] for x in range(3) for y in range(3)])
    >>> count_triangulations(grid), count_triangulations(grid, fine=True)
    (387, 64)
    """
    star = _check_star(A, star)
    system = _front_system(A, bool(fine), "diagonal", star)
    rep = _Reporter(progress)
    if progress is None:
        return count_fronts(system)
    total = sum(
        abs(int(v)) for v in determinants(A, np.array(sorted(placing_triangulation(A)), dtype=np.intp))
    )
    unit = _fronts(A, bool(fine), "diagonal", star).unit
    rep.total(total // unit)
    seen = [0]

    def advance(k: int) -> None:
        seen[0] += k
        rep.advance(k)

    result = count_fronts(system, advance)
    rep.advance(total // unit - seen[0])
    return result


def triangulations(
    A: PointConfiguration, fine: bool = False, progress: Progress | None = None, star: int | None = None
) -> Iterator[Triangulation]:
    """All triangulations of ``A`` (or all fine ones), each exactly once.

    The memo of :func:`count_triangulations` is built first (so the total is known and no
    dead end is walked), then the DAG of live fronts is walked depth first.

    Parameters
    ----------
    A : PointConfiguration
        Full-dimensional, any ``d``, degenerate allowed.
    fine : bool
        Only fine (spanning) triangulations.
    progress : callable or tqdm-like, optional
        Its ``total`` is set to the number of triangulations; receives ``update(k)`` as
        they are produced (in batches of 1000).
    star : int, optional
        Only star triangulations with respect to this point (a vertex of every simplex).

    Yields
    ------
    Triangulation

    Examples
    --------
    >>> from geometry.configuration import PointConfiguration
    >>> sq = PointConfiguration([[0, 0], [1, 0], [0, 1], [1, 1]])
    >>> sorted(T.sorted_simplices() for T in triangulations(sq))
    [[[0, 1, 2], [1, 2, 3]], [[0, 1, 3], [0, 2, 3]]]
    """
    rep = _Reporter(progress)
    P, memo, total = _solved(A, bool(fine), _Reporter(None), star)
    rep.total(total)
    return _walk(P, memo, rep)


def _walk(P: _Problem, memo: _Memo, rep: _Reporter) -> Iterator[Triangulation]:
    A, S, kids = P.configuration, P.simplices, memo.kids
    make = Triangulation._trusted
    pending = 0
    for s in P.starts:
        f0 = P.own[s]
        if f0 == 0:
            yield make(A, frozenset((S[s],)))
            pending += 1
            continue
        if not memo.count.get(f0):
            continue
        path = [S[s]]
        stack = [kids[f0]]
        pos = [0]
        while stack:
            k = pos[-1]
            lst = stack[-1]
            if k == len(lst):
                stack.pop()
                pos.pop()
                path.pop()
                continue
            pos[-1] = k + 1
            j, nf = lst[k]
            if nf == 0:
                path.append(S[j])
                yield make(A, frozenset(path))
                path.pop()
                pending += 1
                if pending >= 1000:
                    rep.advance(pending)
                    pending = 0
            else:
                path.append(S[j])
                stack.append(kids[nf])
                pos.append(0)
    rep.advance(pending)
