"""Empty simplices: simplices with no other point of the configuration in them, exactly.

A k-simplex ``s`` of a configuration ``A`` is *empty* when no point of ``A`` other than
its vertices lies in the closed simplex ``conv(s)`` -- neither in its relative interior nor
on its relative boundary.  A point on an edge therefore makes a triangle non-empty.
The empty d-simplices are the columns of Tajima-Imai's Formulation 2 for spanning
triangulations (TI §2.4, §4.1, Tables 2 and 3: one column per empty d-simplex) and the
variables of the Dantzig-Hoffman-Hu LP (Yousefi-Young §1, (1.1)).

Three exact algorithms, all on the integer coordinates
:attr:`~geometry.configuration.PointConfiguration.integer_points` (numpy ``int64`` only
where a Hadamard-type bound proves that no intermediate value overflows, numpy ``object``
arrays of Python integers otherwise):

- **plane, d-simplices** (:func:`empty_simplices` with ``d = 2``): sort the points
  lexicographically; for each pair ``i < j`` count the points strictly between them in the
  order that lie strictly below the line ``ij`` (``B``) and on the open segment ``ij``
  (``E``).  The number of points of ``A`` in the closed triangle ``i < j < k`` other than
  its vertices is then ``B(i,j) + E(i,j) + B(j,k) + E(j,k) - B(i,k)`` if ``j`` lies above
  ``ik``, and ``B(i,k) + E(i,k) - 1 - B(i,j) - B(j,k)`` if below.  The argument is the
  vertical-slab decomposition after the affine shear ``x' = x + eps*y`` that makes the
  lexicographic order the order of ``x'``; it is valid for every configuration, collinear
  points included.  ``O(n^3)`` work, vectorized per smallest vertex.
- **any d, d-simplices**: tabulate the orientation ``chi(f, p)`` of every d-subset ``f``
  (a potential facet) with every point ``p``, via the normal vector of ``f`` (one linear
  form per facet).  Point ``p`` lies in the closed simplex ``s`` iff every barycentric
  coordinate is ``>= 0``, i.e. ``(-1)^(d-v) chi(s - s_v, p) * chi(s) >= 0`` for each
  vertex position ``v`` (Cramer's rule); the vertices themselves always pass, so ``s`` is
  empty iff exactly ``d+1`` points pass.
- **k < d** (and the brute-force reference :func:`empty_simplices_bruteforce`): the closed
  containment test :func:`containment` of every point in every k-simplex -- affine-hull
  membership by bordered minors, barycentric coordinates by Cramer's rule in a coordinate
  projection where the simplex is non-degenerate.

Results are cached per configuration (configurations are immutable and hashable).

Examples
--------
>>> from geometry.configuration import PointConfiguration
>>> A = PointConfiguration([[0, 0], [10, 0], [3, 9], [-8, 6], [-8, -6], [3, -9]])
>>> T = empty_simplices(A)
>>> len(T), (1, 2, 4) in T, (0, 1, 2) in T
(15, False, True)
>>> points_in_simplex(A, (1, 2, 4))
(0,)
>>> sq = PointConfiguration([[0, 0], [2, 0], [0, 2], [1, 1]])
>>> empty_simplices(sq)
((0, 1, 3), (0, 2, 3))
>>> is_empty(sq, (1, 2)), empty_simplices(sq, 1)
(False, ((0, 1), (0, 2), (0, 3), (1, 3), (2, 3)))
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterator, Sequence
from functools import lru_cache
from typing import Any

import numpy as np

from geometry.configuration import PointConfiguration, Simplex
from geometry.errors import InvalidConfiguration

__all__ = [
    "containment",
    "empty_simplices",
    "empty_simplices_bruteforce",
    "is_empty",
    "points_in_simplex",
]

_CHUNK_ENTRIES = 2_000_000
"""Target number of (simplex, point) pairs handled per vectorized block."""


# ---------------------------------------------------------------------- exact helpers
def _work_array(A: PointConfiguration, bound_ok: bool) -> np.ndarray:
    """Integer coordinates as int64 when ``bound_ok`` (proved no overflow) else object."""
    if bound_ok and A.int_array.dtype == np.int64:
        return A.int_array
    if bound_ok:
        return np.array(A.integer_points, dtype=np.int64)
    return np.array(A.integer_points, dtype=object)


def _fits_int64(A: PointConfiguration, size: int) -> bool:
    """Whether ``size! * D^size < 2^63`` (D = largest integer coordinate).

    ``size! * D^size`` bounds the sum of the absolute values of the Leibniz terms of a
    ``size x size`` determinant of coordinate differences, hence every partial sum formed
    while expanding it (see :func:`_batch_det`).
    """
    D = max(A.max_abs_coordinate, 1)
    return math.factorial(size) * D**size < 2**63


def _batch_det(M: np.ndarray) -> np.ndarray:
    """Exact determinants of a batch ``M`` of shape ``(m, r, r)`` (int64 or object).

    Laplace expansion with memoized minors of the bottom rows (``sum_t C(r,t) t`` products
    per matrix).  Every partial sum is bounded by the sum of the absolute values of the
    Leibniz terms, so int64 is exact whenever ``r! * max|entry|^r < 2^63``.
    """
    m, r = M.shape[0], M.shape[-1]
    if r == 0:
        return np.ones(m, dtype=M.dtype)
    minors: dict[tuple[int, ...], Any] = {(c,): M[:, r - 1, c] for c in range(r)}
    for t in range(2, r + 1):
        row = r - t
        new: dict[tuple[int, ...], Any] = {}
        for cols in itertools.combinations(range(r), t):
            acc: Any = None
            for pos, c in enumerate(cols):
                term = M[:, row, c] * minors[cols[:pos] + cols[pos + 1 :]]
                if acc is None:
                    acc = term
                elif pos % 2:
                    acc = acc - term
                else:
                    acc = acc + term
            new[cols] = acc
        minors = new
    return np.asarray(minors[tuple(range(r))])


def _cofactor_columns(R: np.ndarray) -> np.ndarray:
    """For ``R`` of shape ``(m, r-1, r)``, the vectors ``N`` with ``det [R; x] = N . x``."""
    m, rows, r = R.shape
    N = np.empty((m, r), dtype=R.dtype)
    for t in range(r):
        cols = [c for c in range(r) if c != t]
        det = _batch_det(R[:, :, cols])
        N[:, t] = det if (rows + t) % 2 == 0 else -det
    return N


@lru_cache(maxsize=256)
def _subsets(m: int, k: int) -> np.ndarray:
    """All k-subsets of ``range(m)`` in lexicographic order, shape ``(C(m, k), k)``."""
    if k == 0:
        out = np.zeros((1, 0), dtype=np.intp)
    elif k > m:
        out = np.zeros((0, k), dtype=np.intp)
    elif k == 1:
        out = np.arange(m, dtype=np.intp)[:, None]
    else:
        parts = []
        for a in range(m - k + 1):
            rest = a + 1 + _subsets(m - a - 1, k - 1)
            parts.append(np.concatenate([np.full((rest.shape[0], 1), a, dtype=np.intp), rest], 1))
        out = np.concatenate(parts)
    out.flags.writeable = False
    return out


def _combinations(n: int, k: int, chunk: int) -> Iterator[np.ndarray]:
    """All k-subsets of ``range(n)`` in lexicographic order, in blocks of about ``chunk``
    rows (grouped by their smallest element)."""
    if k == 0 or k > n:
        return
    block: list[np.ndarray] = []
    size = 0
    for a in range(n - k + 1):
        rest = a + 1 + _subsets(n - a - 1, k - 1)
        block.append(np.concatenate([np.full((rest.shape[0], 1), a, dtype=np.intp), rest], 1))
        size += rest.shape[0]
        if size >= chunk:
            yield np.concatenate(block)
            block, size = [], 0
    if block:
        yield np.concatenate(block)


def _sorted_rows(S: np.ndarray, n: int) -> tuple[Simplex, ...]:
    """Rows of an index array (entries in ``range(n)``) as sorted tuples, lexicographically."""
    if S.shape[0] == 0:
        return ()
    S = np.sort(S, axis=1)
    k1 = S.shape[1]
    if n ** max(k1, 1) < 2**62:  # sort by one integer key per row
        key = S[:, 0].astype(np.int64)
        for t in range(1, k1):
            key = key * n + S[:, t]
        key.sort()
        cols = []
        for _ in range(k1):
            cols.append(key % n)
            key = key // n
        cols.reverse()
    else:
        S = S[np.lexsort(S.T[::-1])]
        cols = [S[:, t] for t in range(k1)]
    return tuple(zip(*(c.tolist() for c in cols), strict=True))


# ---------------------------------------------------------------------- containment
def containment(A: PointConfiguration, S: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Closed containment of every point of ``A`` in each k-simplex of ``S``, exactly.

    Parameters
    ----------
    A : PointConfiguration
    S : array of shape ``(m, k+1)``
        Point indices, one k-simplex per row, ``0 <= k <= d``.

    Returns
    -------
    inside : bool array of shape ``(m, n)``
        ``inside[r, p]`` says whether point ``p`` lies in the closed simplex ``conv(S[r])``
        (vertices included).  Rows of degenerate simplices are all ``False``.
    degenerate : bool array of shape ``(m,)``
        Rows whose points are affinely dependent.

    Notes
    -----
    ``p`` lies in the affine hull of ``s`` iff every ``(k+1)``-minor of the matrix of
    differences ``[s_1 - s_0; ...; s_k - s_0; p - s_0]`` vanishes (bordered minors, each
    a linear form in ``p``).  In a coordinate projection ``J`` where ``s`` is
    non-degenerate, the barycentric coordinates of ``p`` are ratios of ``k x k``
    determinants (Cramer's rule) and ``p`` is in the closed simplex iff all have the sign of
    the denominator or vanish.

    Examples
    --------
    >>> from geometry.configuration import PointConfiguration
    >>> A = PointConfiguration([[0, 0, 0], [2, 0, 0], [0, 2, 0], [1, 1, 0], [1, 1, 1]])
    >>> inside, deg = containment(A, np.array([[0, 1, 2], [1, 2, 3]]))
    >>> inside.astype(int).tolist(), deg.tolist()
    ([[1, 1, 1, 1, 0], [0, 0, 0, 0, 0]], [False, True])
    """
    S = np.asarray(S, dtype=np.intp)
    m, k1 = S.shape
    k, d, n = k1 - 1, A.d, A.n
    if k < 0 or k > d:
        raise InvalidConfiguration(f"k-simplices exist for 0 <= k <= d = {d}, got rows of {k1} points")
    P = _work_array(A, _fits_int64(A, k + 1))
    inside = np.zeros((m, n), dtype=bool)
    degenerate = np.zeros(m, dtype=bool)
    if m == 0:
        return inside, degenerate
    step = max(1, _CHUNK_ENTRIES // max(n, 1))
    J_sets = list(itertools.combinations(range(d), k))
    bordered = list(itertools.combinations(range(d), k + 1)) if k < d else []
    for lo in range(0, m, step):
        Sc = S[lo : lo + step]
        base = P[Sc[:, 0]]
        M = P[Sc[:, 1:]] - base[:, None, :]  # (c, k, d)
        Q = P[None, :, :] - base[:, None, :]  # (c, n, d)
        in_aff = np.ones((Sc.shape[0], n), dtype=bool)
        for Jb in bordered:
            N = _cofactor_columns(M[:, :, list(Jb)])  # (c, k+1)
            Z = Q[:, :, Jb[0]] * N[:, 0, None]
            for t in range(1, k + 1):
                Z = Z + Q[:, :, Jb[t]] * N[:, t, None]
            in_aff &= Z == 0
        dets = np.stack([_batch_det(M[:, :, list(J)]) for J in J_sets], axis=1)  # (c, nJ)
        nonzero = dets != 0
        deg = ~nonzero.any(axis=1)
        degenerate[lo : lo + Sc.shape[0]] = deg
        pick = np.argmax(nonzero, axis=1)
        for g, J in enumerate(J_sets):
            rows = np.flatnonzero((pick == g) & ~deg)
            if rows.size == 0:
                continue
            MJ = M[rows][:, :, list(J)]  # (r, k, k)
            QJ = Q[rows][:, :, list(J)]  # (r, n, k)
            delta = dets[rows, g]
            positive = (delta > 0)[:, None]
            ok = in_aff[rows]
            total: Any = 0
            for row in range(k):
                # det of MJ with row `row` replaced by q: expansion along that row
                others = [x for x in range(k) if x != row]
                num: Any = 0
                for c in range(k):
                    minor = _batch_det(MJ[:, others][:, :, [y for y in range(k) if y != c]])
                    cof = minor if (row + c) % 2 == 0 else -minor
                    num = num + QJ[:, :, c] * cof[:, None]
                total = total + num
                ok &= np.where(positive, num >= 0, num <= 0)
            lam0 = delta[:, None] - total
            ok &= np.where(positive, lam0 >= 0, lam0 <= 0)
            inside[lo + rows] = ok
    return inside, degenerate


# ---------------------------------------------------------------------- fast paths
def _lex_order(A: PointConfiguration) -> np.ndarray:
    pts = A.integer_points
    return np.array(sorted(range(A.n), key=pts.__getitem__), dtype=np.intp)


def _planar_empty_triangles(A: PointConfiguration) -> np.ndarray:
    """Empty triangles of a planar configuration, ``(m, 3)`` array of original indices."""
    n = A.n
    P = _work_array(A, A.int64_safe(2))
    order = _lex_order(A)
    Q = P[order]
    lower = np.tri(n, n, -1, dtype=bool)  # strict lower triangle
    upper = lower.T.copy()
    B = np.zeros((n, n), dtype=np.int32)  # B[i, j]: strictly below ij, between in order
    BE = np.zeros((n, n), dtype=np.int32)  # B + E, E[i, j]: on the open segment ij
    found: list[np.ndarray] = []
    for i in range(n - 2, -1, -1):
        m = n - 1 - i
        R = Q[i + 1 :] - Q[i]
        C = np.multiply.outer(R[:, 0], R[:, 1])
        C -= np.multiply.outer(R[:, 1], R[:, 0])  # C[a, b] = orientation (i, i+1+a, i+1+b)
        neg = C < 0
        zero = C == 0
        low = lower[:m, :m]
        Bi = np.count_nonzero(neg & low, axis=1).astype(np.int32)
        BEi = Bi + np.count_nonzero(zero & low, axis=1).astype(np.int32)
        B[i, i + 1 :] = Bi
        BE[i, i + 1 :] = BEi
        if m < 2:
            continue
        # triangle (i, j, k), j = i+1+a < k = i+1+b: if j is above ik (C < 0) the count of
        # other points in it is BE[i,j] + BE[j,k] - B[i,k]; if below, BE[i,k] - 1 - B[i,j] - B[j,k]
        above = BE[i + 1 :, i + 1 :] == Bi[None, :] - BEi[:, None]
        below = B[i + 1 :, i + 1 :] == (BEi - 1)[None, :] - Bi[:, None]
        empty = np.where(neg, above, below)
        if zero.any():
            empty &= ~zero
        empty &= upper[:m, :m]
        a, b = np.nonzero(empty)
        if a.size:
            found.append(np.stack([np.full(a.size, i), i + 1 + a, i + 1 + b], axis=1))
    if not found:
        return np.zeros((0, 3), dtype=np.intp)
    return order[np.concatenate(found)]


def _planar_empty_edges(A: PointConfiguration) -> np.ndarray:
    """Edges of a planar configuration with no point on the closed segment but the ends."""
    n = A.n
    P = _work_array(A, A.int64_safe(2))
    order = _lex_order(A)
    Q = P[order]
    found: list[np.ndarray] = []
    for i in range(n - 1):
        R = Q[i + 1 :] - Q[i]
        C = np.multiply.outer(R[:, 0], R[:, 1]) - np.multiply.outer(R[:, 1], R[:, 0])
        E = np.tril(C == 0, -1).sum(axis=1)  # points on the open segment (i, i+1+a)
        a = np.flatnonzero(E == 0)
        found.append(np.stack([np.full(a.size, i), i + 1 + a], axis=1))
    return order[np.concatenate(found)] if found else np.zeros((0, 2), dtype=np.intp)


def _colex_rank(C: np.ndarray, binom: np.ndarray) -> np.ndarray:
    """Colexicographic rank of each sorted row of ``C``: ``sum_t binom(c_t, t+1)``."""
    r = binom[C[:, 0], 1]
    for t in range(1, C.shape[1]):
        r = r + binom[C[:, t], t + 1]
    return r


def _facet_table(A: PointConfiguration) -> tuple[np.ndarray, np.ndarray]:
    """Orientations ``chi(f, p)`` for all d-subsets ``f`` (colex rank) and points ``p``."""
    n, d = A.n, A.d
    P = _work_array(A, _fits_int64(A, d))
    binom = np.zeros((n + 1, d + 2), dtype=np.int64)
    for x in range(n + 1):
        for t in range(d + 2):
            binom[x, t] = math.comb(x, t)
    nf = math.comb(n, d)
    F = np.zeros((nf, n), dtype=np.int8)
    step = max(1, _CHUNK_ENTRIES // n)
    for facets in _combinations(n, d, step):
        base = P[facets[:, 0]]
        R = P[facets[:, 1:]] - base[:, None, :]  # (c, d-1, d)
        N = _cofactor_columns(R)  # det [R; p - base] = N . (p - base)
        val = N[:, 0, None] * (P[None, :, 0] - base[:, 0, None])
        for t in range(1, d):
            val = val + N[:, t, None] * (P[None, :, t] - base[:, t, None])
        F[_colex_rank(facets, binom)] = (val > 0).astype(np.int8) - (val < 0).astype(np.int8)
    return F, binom


def _empty_full_simplices(A: PointConfiguration) -> np.ndarray:
    """Empty d-simplices in any dimension from the facet orientation table."""
    n, d = A.n, A.d
    F, binom = _facet_table(A)
    found: list[np.ndarray] = []
    step = max(1, _CHUNK_ENTRIES // n)
    drop = [[c for c in range(d + 1) if c != v] for v in range(d + 1)]
    for S in _combinations(n, d + 1, step):
        sigma = F[_colex_rank(S[:, :d], binom), S[:, d]]
        live = np.flatnonzero(sigma != 0)
        if live.size == 0:
            continue
        S, sigma = S[live], sigma[live]
        ok: np.ndarray | None = None
        for v in range(d + 1):
            s_v = sigma if (d - v) % 2 == 0 else -sigma
            test = F[_colex_rank(S[:, drop[v]], binom)] * s_v[:, None] >= 0
            ok = test if ok is None else ok & test
        assert ok is not None
        found.append(S[ok.sum(axis=1) == d + 1])
    return np.concatenate(found) if found else np.zeros((0, d + 1), dtype=np.intp)


def _empty_by_containment(A: PointConfiguration, k: int) -> np.ndarray:
    """Empty k-simplices by the closed-containment test (any k <= d)."""
    found: list[np.ndarray] = []
    step = max(1, _CHUNK_ENTRIES // A.n)
    for S in _combinations(A.n, k + 1, step):
        inside, degenerate = containment(A, S)
        found.append(S[~degenerate & (inside.sum(axis=1) == k + 1)])
    return np.concatenate(found) if found else np.zeros((0, k + 1), dtype=np.intp)


# ---------------------------------------------------------------------- public API
def _check_k(A: PointConfiguration, k: int | None) -> int:
    k = A.d if k is None else k
    if isinstance(k, bool) or not isinstance(k, int | np.integer):
        raise InvalidConfiguration(f"k must be an integer, got {k!r}")
    k = int(k)
    if not 0 <= k <= A.d:
        raise InvalidConfiguration(f"k-simplices exist for 0 <= k <= d = {A.d}, not k = {k}")
    return k


@lru_cache(maxsize=32)
def _empty_cached(A: PointConfiguration, k: int) -> tuple[Simplex, ...]:
    if k == 0:
        return tuple((i,) for i in range(A.n))
    if A.n < k + 1:
        return ()
    if A.d == 2 and k == 2:
        return _sorted_rows(_planar_empty_triangles(A), A.n)
    if A.d == 2 and k == 1:
        return _sorted_rows(_planar_empty_edges(A), A.n)
    if k == A.d:
        return _sorted_rows(_empty_full_simplices(A), A.n)
    return _sorted_rows(_empty_by_containment(A, k), A.n)


def empty_simplices(A: PointConfiguration, k: int | None = None) -> tuple[Simplex, ...]:
    """All empty k-simplices of ``A`` in lexicographic order (default ``k = d``).

    A k-simplex (``k+1`` affinely independent points) is empty when no other point of
    ``A`` lies in the closed simplex -- interior or boundary.  Correct for every
    configuration (collinear and coplanar points included) and every ``d >= 1``.

    Parameters
    ----------
    A : PointConfiguration
    k : int, optional
        Dimension of the simplices, ``0 <= k <= d``; default ``d``.

    Returns
    -------
    tuple of Simplex
        Sorted vertex tuples, lexicographically ordered.  Cached per ``(A, k)``.

    Raises
    ------
    InvalidConfiguration
        If ``k`` is out of range.

    Notes
    -----
    The empty d-simplices index the columns of Formulation 2 for the spanning minimum
    weight triangulation (Tajima-Imai §4.1, Tables 2 and 3).  For uniform random points
    there are about ``2 n^2`` empty triangles (Tajima-Imai Table 2: 197,883 for n = 320).
    See the module docstring for the algorithms.

    Examples
    --------
    >>> from geometry.configuration import PointConfiguration
    >>> grid = PointConfiguration([[x, y] for x in range(3) for y in range(3)])
    >>> len(empty_simplices(grid)), len(empty_simplices(grid, 1))  # unimodular triangles
    (32, 28)
    """
    return _empty_cached(A, _check_k(A, k))


def empty_simplices_bruteforce(A: PointConfiguration, k: int | None = None) -> tuple[Simplex, ...]:
    """Reference implementation: test every point against every k-simplex (uncached).

    Uses :func:`containment` on all ``(k+1)``-subsets, ``O(C(n, k+1) n)`` work; the
    baseline of ``benchmarks/bench_empty.py`` and a cross-check of :func:`empty_simplices`.

    Examples
    --------
    >>> from geometry.configuration import PointConfiguration
    >>> sq = PointConfiguration([[0, 0], [2, 0], [0, 2], [1, 1]])
    >>> empty_simplices_bruteforce(sq)
    ((0, 1, 3), (0, 2, 3))
    """
    k = _check_k(A, k)
    if A.n < k + 1:
        return ()
    return _sorted_rows(_empty_by_containment(A, k), A.n)


def _check_simplex(A: PointConfiguration, simplex: Sequence[int]) -> Simplex:
    try:
        raw = tuple(simplex)
    except TypeError:
        raise InvalidConfiguration(f"a simplex is a sequence of point indices, got {simplex!r}") from None
    for i in raw:
        if isinstance(i, bool) or not isinstance(i, int | np.integer):
            raise InvalidConfiguration(f"simplex {raw}: {i!r} is not a point index")
        if not 0 <= int(i) < A.n:
            raise InvalidConfiguration(f"simplex {raw}: index {int(i)} out of range 0..{A.n - 1}")
    s = tuple(sorted(int(i) for i in raw))
    if len(set(s)) != len(s):
        raise InvalidConfiguration(f"simplex {raw}: repeated vertex")
    if not 1 <= len(s) <= A.d + 1:
        raise InvalidConfiguration(f"simplex {raw}: a simplex in R^{A.d} has 1..{A.d + 1} vertices")
    return s


def points_in_simplex(A: PointConfiguration, simplex: Sequence[int]) -> tuple[int, ...]:
    """The points of ``A`` other than the vertices lying in the closed simplex, sorted.

    Raises
    ------
    InvalidConfiguration
        If ``simplex`` is not a valid simplex of ``A`` (bad index, repeated vertex, too many
        vertices, affinely dependent vertices).

    Examples
    --------
    >>> from geometry.configuration import PointConfiguration
    >>> A = PointConfiguration([[0, 0], [4, 0], [0, 4], [2, 0], [1, 1], [3, 3]])
    >>> points_in_simplex(A, (0, 1, 2)), points_in_simplex(A, (0, 1))
    ((3, 4), (3,))
    >>> points_in_simplex(A, (0, 1, 3))  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    geometry.errors.InvalidConfiguration: (0, 1, 3) is not a simplex: points 0 (0, 0), ... dependent
    """
    s = _check_simplex(A, simplex)
    inside, degenerate = containment(A, np.array([s], dtype=np.intp))
    if degenerate[0]:
        pts = ", ".join(f"{i} {A.point_string(i)}" for i in s)
        raise InvalidConfiguration(f"{s} is not a simplex: points {pts} are affinely dependent")
    return tuple(int(p) for p in np.flatnonzero(inside[0]) if int(p) not in s)


def is_empty(A: PointConfiguration, simplex: Sequence[int]) -> bool:
    """Whether no point of ``A`` other than the vertices lies in the closed simplex.

    Examples
    --------
    >>> from geometry.configuration import PointConfiguration
    >>> A = PointConfiguration([[0, 0], [4, 0], [0, 4], [2, 0]])
    >>> is_empty(A, (0, 1, 2)), is_empty(A, (0, 2, 3))
    (False, True)
    """
    return not points_in_simplex(A, simplex)
