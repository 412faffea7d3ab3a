"""Vectorized exact orientation predicates.

All predicates work on :attr:`PointConfiguration.integer_points` (rational coordinates
scaled to a common denominator).  numpy ``int64`` is used only where
:meth:`PointConfiguration.int64_safe` proves that no intermediate value overflows;
otherwise the same code runs on numpy ``object`` arrays of Python integers, which is exact
for any size.

Examples
--------
>>> from geometry.configuration import PointConfiguration
>>> A = PointConfiguration([[0, 0], [2, 0], [0, 2], [1, 1]])
>>> orientations(A, np.array([[0, 1, 2], [1, 2, 3]])).tolist()
[1, 0]
>>> first_degenerate_subset(A)
(1, 2, 3)
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterator
from typing import TYPE_CHECKING, Any

import numpy as np

from geometry.linalg import det_int

if TYPE_CHECKING:
    from geometry.configuration import PointConfiguration


def _array(config: PointConfiguration) -> np.ndarray:
    return config.int_array


def determinants(config: PointConfiguration, index: np.ndarray) -> np.ndarray:
    """Exact ``det`` of the difference vectors of each row of ``index`` (shape ``(m, d+1)``).

    Returns an int64 or object array of the integer determinants (in scaled coordinates).
    """
    P = _array(config)
    index = np.asarray(index, dtype=np.intp)
    d = config.d
    if index.ndim != 2 or index.shape[1] != d + 1:
        raise ValueError(f"index must have shape (m, {d + 1})")
    if index.shape[0] == 0:
        return np.zeros(0, dtype=P.dtype)
    base = P[index[:, 0]]
    V = [P[index[:, k]] - base for k in range(1, d + 1)]
    if d == 1:
        return V[0][:, 0]
    if d == 2:
        return V[0][:, 0] * V[1][:, 1] - V[0][:, 1] * V[1][:, 0]
    if d == 3:
        a, b, c = V
        return (
            a[:, 0] * (b[:, 1] * c[:, 2] - b[:, 2] * c[:, 1])
            - a[:, 1] * (b[:, 0] * c[:, 2] - b[:, 2] * c[:, 0])
            + a[:, 2] * (b[:, 0] * c[:, 1] - b[:, 1] * c[:, 0])
        )
    if P.dtype == np.int64 and _bareiss_fits(V, d):
        M = np.stack(V, axis=1)
        if M.shape[0] >= 50_000:  # amortizes importing numba and loading the kernel
            from geometry.front_kernels import bareiss_determinants

            return bareiss_determinants(np.ascontiguousarray(M, dtype=np.int64))
        return _bareiss_int64(M)
    out = np.empty(index.shape[0], dtype=object)
    for r in range(index.shape[0]):
        out[r] = det_int([[int(x) for x in V[k][r]] for k in range(d)])
    return out


def _bareiss_fits(V: list[np.ndarray], d: int) -> bool:
    """Whether fraction-free elimination of these ``d x d`` matrices stays in int64.

    Every intermediate of Bareiss' algorithm is a minor, bounded by Hadamard's bound
    ``(d a^2)^(d/2)`` (``a`` the largest entry); the products of two stay below ``2^62``.
    """
    a = max(int(np.abs(v).max()) for v in V)
    return (d * a * a) ** d < 2**62


def _bareiss_int64(M: np.ndarray) -> np.ndarray:
    """Exact determinants of int64 matrices ``M`` (shape ``(m, d, d)``) by Bareiss'
    fraction-free elimination with row pivoting, vectorized over the matrices; the caller
    guarantees that no minor overflows (:func:`_bareiss_fits`)."""
    M = M.astype(np.int64, copy=True)
    m, d, _ = M.shape
    sign = np.ones(m, dtype=np.int64)
    zero = np.zeros(m, dtype=bool)
    prev = np.ones(m, dtype=np.int64)
    rows = np.arange(m)
    for k in range(d - 1):
        bad = M[:, k, k] == 0
        if bad.any():
            sub = np.flatnonzero(bad)
            col = M[sub, k:, k] != 0
            has = col.any(axis=1)
            zero[sub[~has]] = True
            M[sub[~has]] = np.eye(d, dtype=np.int64)
            sw = sub[has]
            r = k + np.argmax(col[has], axis=1)
            tmp = M[sw, k, :].copy()
            M[sw, k, :] = M[sw, r, :]
            M[sw, r, :] = tmp
            sign[sw] = -sign[sw]
            prev[sub[~has]] = 1
        piv = M[:, k, k]
        M[:, k + 1 :, k + 1 :] = (
            M[:, k + 1 :, k + 1 :] * piv[:, None, None] - M[:, k + 1 :, k, None] * M[:, k, None, k + 1 :]
        ) // prev[:, None, None]
        prev = piv.copy()
        prev[zero] = 1
    det = sign * M[rows, d - 1, d - 1]
    det[zero] = 0
    return det


def _det_batch(M: np.ndarray) -> np.ndarray:
    """Exact determinants of a stack of square integer matrices ``M`` (shape ``(m, k, k)``,
    int64 or object): closed forms up to ``k = 4``, vectorized Bareiss in int64 when every
    minor provably fits (:func:`_bareiss_fits`), Python integers otherwise."""
    m, k = M.shape[0], M.shape[1]
    if k == 0:
        return np.ones(m, dtype=M.dtype)
    if k == 1:
        return M[:, 0, 0]
    if k == 2:
        return M[:, 0, 0] * M[:, 1, 1] - M[:, 0, 1] * M[:, 1, 0]
    if k == 3:
        return (
            M[:, 0, 0] * (M[:, 1, 1] * M[:, 2, 2] - M[:, 1, 2] * M[:, 2, 1])
            - M[:, 0, 1] * (M[:, 1, 0] * M[:, 2, 2] - M[:, 1, 2] * M[:, 2, 0])
            + M[:, 0, 2] * (M[:, 1, 0] * M[:, 2, 1] - M[:, 1, 1] * M[:, 2, 0])
        )
    if k == 4 and (M.dtype == object or _bareiss_fits([M[:, r, :] for r in range(k)], k)):
        # Laplace by complementary minors: the 2x2 minors of rows 0-1 times those of 2-3
        total: Any = 0
        for i, j in itertools.combinations(range(4), 2):
            p, q = (c for c in range(4) if c not in (i, j))
            top = M[:, 0, i] * M[:, 1, j] - M[:, 0, j] * M[:, 1, i]
            low = M[:, 2, p] * M[:, 3, q] - M[:, 2, q] * M[:, 3, p]
            total = total + (top * low if (i + j + 1) % 2 == 0 else -(top * low))
        return np.asarray(total)
    if M.dtype == np.int64 and _bareiss_fits([M[:, r, :] for r in range(k)], k):
        return _bareiss_int64(M)
    out = np.empty(m, dtype=object)
    for r in range(m):
        out[r] = det_int([[int(x) for x in row] for row in M[r]])
    return out


def hyperplanes(config: PointConfiguration, index: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Exact affine functionals of the ``d``-subsets in the rows of ``index`` (shape ``(m, d)``).

    Returns ``(normal, offset)`` (shapes ``(m, d)`` and ``(m,)``, int64 when every value
    at a point of the configuration provably fits, else Python integers) with
    ``normal[r] @ x + offset[r]`` equal to :func:`determinants` of the row followed by the
    point ``x`` (integer coordinates): the cofactors of the last row, ``d`` minors of size
    ``d - 1`` per subset instead of one ``d x d`` determinant per point.  The normal is zero
    iff the subset is affinely dependent.

    Examples
    --------
    >>> from geometry.configuration import PointConfiguration
    >>> A = PointConfiguration([[0, 0], [2, 0], [0, 2], [1, 1]])
    >>> normal, offset = hyperplanes(A, np.array([[0, 1], [1, 2]]))
    >>> (A.int_array @ normal.T + offset).T.tolist()
    [[0, 0, 4, 2], [4, 0, 0, 0]]
    >>> determinants(A, np.array([[0, 1, 2], [0, 1, 3], [1, 2, 0]])).tolist()
    [4, 2, 4]
    """
    P: Any = config.int_array
    index = np.asarray(index, dtype=np.intp)
    d = config.d
    if index.ndim != 2 or index.shape[1] != d:
        raise ValueError(f"index must have shape (m, {d})")
    m = index.shape[0]
    a = int(np.abs(P).max(initial=0)) if P.size else 0
    # |minor| <= (d-1)! (2a)^(d-1); a value sums d products with |x - base| <= 2a
    wide = P.dtype != np.int64 or math.factorial(d) * (2 * a + 1) ** d >= 2**62
    W: Any = np.array(P.tolist(), dtype=object) if wide else P
    if m == 0:
        return np.zeros((0, d), dtype=W.dtype), np.zeros(0, dtype=W.dtype)
    base = W[index[:, 0]]
    D = np.stack([W[index[:, k]] - base for k in range(1, d)], axis=1) if d > 1 else None
    if D is None:
        normal = np.ones((m, 1), dtype=W.dtype)
    else:  # all d column deletions in one batch
        keep = [[j for j in range(d) if j != c] for c in range(d)]
        stack = D[:, :, keep].transpose(2, 0, 1, 3).reshape(d * m, d - 1, d - 1)
        minors = _det_batch(np.ascontiguousarray(stack)).reshape(d, m).T
        sign = np.array([1 if (d - 1 + c) % 2 == 0 else -1 for c in range(d)], dtype=W.dtype)
        normal = minors * sign[None, :]
    offset = -(normal * base).sum(axis=1)
    return normal, offset


def orientations(config: PointConfiguration, index: np.ndarray) -> np.ndarray:
    """Chirotope values (``-1, 0, +1`` as int8) for each row of ``index``."""
    det = determinants(config, index)
    return (np.sign(det)).astype(np.int8)


def combinations_array(n: int, k: int, chunk: int = 200_000) -> Iterator[np.ndarray]:
    """All ``k``-subsets of ``range(n)`` in lexicographic order, as int arrays in chunks."""
    it = itertools.combinations(range(n), k)
    while True:
        block = list(itertools.islice(it, chunk))
        if not block:
            return
        yield np.array(block, dtype=np.intp).reshape(len(block), k)


def all_orientations(config: PointConfiguration) -> np.ndarray:
    """Chirotope values of all ``(d+1)``-subsets, in lexicographic order of the subsets."""
    parts = [orientations(config, block) for block in combinations_array(config.n, config.d + 1)]
    return np.concatenate(parts) if parts else np.zeros(0, dtype=np.int8)


def first_degenerate_subset(config: PointConfiguration) -> tuple[int, ...] | None:
    """The lexicographically first ``d+1`` points on a common hyperplane, or ``None``."""
    n, d = config.n, config.d
    if n < d + 1:
        return None
    P: Any = config.int_array
    if d == 2 and P.dtype == np.int64 and int(np.abs(P).max()) < 2**61:
        # O(n^2 log n): points j > i collinear with i have parallel primitive directions
        for i in range(n - 2):
            Q = P[i + 1 :] - P[i]
            g = np.gcd(Q[:, 0], Q[:, 1])
            dx, dy = Q[:, 0] // g, Q[:, 1] // g
            flip = (dx < 0) | ((dx == 0) & (dy < 0))
            dx, dy = np.where(flip, -dx, dx), np.where(flip, -dy, dy)
            order = np.lexsort((np.arange(dx.size), dy, dx))  # groups, each in index order
            same = (dx[order][1:] == dx[order][:-1]) & (dy[order][1:] == dy[order][:-1])
            if not same.any():
                continue
            # the first (j, k) of each run of equal directions; the smallest j wins
            starts = np.flatnonzero(same & np.concatenate([[True], ~same[:-1]]))
            j, k = min((int(order[t]), int(order[t + 1])) for t in starts.tolist())
            return (i, i + 1 + j, i + 1 + k)
        return None
    if d == 2:
        for i in range(n - 2):
            Q = P[i + 1 :] - P[i]
            cross = np.outer(Q[:, 0], Q[:, 1]) - np.outer(Q[:, 1], Q[:, 0])
            zero = np.argwhere(np.triu(cross == 0, k=1))
            if zero.size:
                j, k = (int(x) for x in zero[0])
                return (i, i + 1 + j, i + 1 + k)
        return None
    for block in combinations_array(n, d + 1):
        det = determinants(config, block)
        hits = np.flatnonzero(det == 0)
        if hits.size:
            return tuple(int(x) for x in block[hits[0]])
    return None
