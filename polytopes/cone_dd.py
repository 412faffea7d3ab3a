r"""Extreme rays of small pointed cones by an exact integer double description (numpy).

The adjacency decomposition (:mod:`polytopes.orbits`) needs the extreme rays of about a
thousand small tangent cones ``C = {d : a_i.d <= 0}`` (15 to 45 rows in R^14 for the
heptagon cut polytope).  cddlib's GMP double description spends most of its time on
arbitrary-precision bookkeeping there; this module runs the same algorithm in int64 numpy
arithmetic with overflow guards, which is about four times faster on those cones.

Algorithm (Motzkin's double description with the combinatorial adjacency test, Fukuda and
Prodon [FP]_):

1. choose ``n`` linearly independent rows (exact rref, python-flint); the cone they define
   is simplicial, its rays are the columns of ``-B^{-1}`` (exact), scaled to coprime
   integers; the zero set of a ray is the set of processed rows it makes tight;
2. add the other rows one by one: rays with ``a.r <= 0`` stay, rays with ``a.r > 0`` go,
   and every *adjacent* pair ``(p, q)`` with ``a.p > 0 > a.q`` gives the new ray
   ``(a.p) q - (a.q) p`` (exact integers, divided by their gcd).  ``p`` and ``q`` are
   adjacent iff their common zero set has at least ``n - 2`` rows and no third ray's zero
   set contains it (the combinatorial test, valid because every intermediate cone is
   pointed: it lies inside the simplicial cone of step 1).

Exactness: all arithmetic is on integers; before each row the largest possible product is
bounded, and when it could leave int64 the function returns ``None`` (the caller then uses
cddlib), so no overflow can go unnoticed.

References
----------
.. [FP] K. Fukuda, A. Prodon, Double description method revisited, Combinatorics and
   Computer Science, LNCS 1120 (1996), 91-111, Proposition 7 (combinatorial adjacency).

Examples
--------
>>> sorted(cone_extreme_rays([(-1, 0, 0), (0, -1, 0), (0, 0, -1), (-1, -1, 1)], 3))
[(0, 1, 0), (0, 1, 1), (1, 0, 0), (1, 0, 1)]
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

__all__ = ["cone_extreme_rays", "cone_extreme_rays_in"]

#: a row is added only while ``max |ray entry| * max row 1-norm`` stays below this bound, so
#: every product of the step (at most twice that, squared terms excluded) fits in int64
_BOUND = 2**30


def cone_extreme_rays_in(
    rows: Sequence[Sequence[int]], equations: Sequence[Sequence[int]], n: int
) -> list[tuple[int, ...]] | None:
    """The extreme rays of ``{d : a.d <= 0 (rows), e.d = 0 (equations)}``: the cone is
    written in an integer basis ``N`` of the equations' null space (``d = N y``, exact,
    python-flint), enumerated there by :func:`cone_extreme_rays`, and mapped back.  The
    map ``y -> N y`` is injective, so extreme rays correspond one to one.

    >>> sorted(cone_extreme_rays_in([(-1, 0, 0), (0, -1, 0)], [(1, 1, -1)], 3))
    [(0, 1, 1), (1, 0, 1)]
    """
    if not equations:
        return cone_extreme_rays(rows, n)
    import flint

    X, k = flint.fmpz_mat([list(map(int, e)) for e in equations]).nullspace()
    cols = [[int(X[i, j]) for i in range(n)] for j in range(k)]  # a basis of the null space
    if k == 0:
        return []
    N = [[c[i] for c in cols] for i in range(n)]  # n x k
    sub = [tuple(sum(a[i] * N[i][j] for i in range(n)) for j in range(k)) for a in rows]
    got = cone_extreme_rays(sub, k)
    if got is None:
        return None
    out = []
    for y in got:
        d = [sum(N[i][j] * y[j] for j in range(k)) for i in range(n)]
        g = math.gcd(*d)
        out.append(tuple(x // g for x in d))
    return out


def cone_extreme_rays(
    rows: Sequence[Sequence[int]], n: int, kernel: bool = True
) -> list[tuple[int, ...]] | None:
    """The extreme rays of the pointed cone ``{d in R^n : a.d <= 0 for every row a}``.

    Parameters
    ----------
    rows : integer rows ``a`` (their rank must be ``n``: the cone is pointed)
    n : the dimension
    kernel : add the rows by the numba kernel :func:`polytopes.orbit_kernels.dd_rows` when
        numba is installed (False: the numpy loop below, its reference)

    Returns
    -------
    list of tuple of int or None
        The extreme rays as coprime integer vectors (in no particular order), or None when
        the rows do not have rank ``n`` or the numbers would leave int64 (use cddlib then).
    """
    import flint
    import numpy as np

    m = len(rows)
    if m < n or n == 0:
        return None
    A = np.array(rows, dtype=np.int64)
    if kernel:
        from polytopes.orbit_kernels import HAVE_NUMBA, dd_rows, simplicial_start

        if HAVE_NUMBA and int(np.abs(A).max()) < 2**30:
            # the basis and its rays by certified int64 elimination, then the rows
            # (polytopes.orbit_kernels): the same basis, rays and order as below
            b, R, status = simplicial_start(A, n)
            if status == 1:
                return None
            if status == 0:
                chosen = set(b.tolist())
                A = A[b.tolist() + [i for i in range(m) if i not in chosen]]
                amax = int(np.abs(A).sum(axis=1).max())
                R, status = dd_rows(R, np.ascontiguousarray(A), n, amax, _BOUND)
                return None if status else [tuple(r) for r in R.tolist()]
    Rt, _, rank = flint.fmpz_mat(A.T.tolist()).rref()
    if rank != n:
        return None
    basis: list[int] = []
    for row in Rt.tolist()[:n]:  # the pivot columns of rref(A^T) are independent rows of A
        basis.append(next(j for j, x in enumerate(row) if x != 0))
    inv = flint.fmpq_mat(flint.fmpz_mat([list(rows[i]) for i in basis])).inv()
    R0 = []
    for k in range(n):
        col = [-inv[r, k] for r in range(n)]
        q = math.lcm(*(int(x.q) for x in col))
        W = [int(x.p) * (q // int(x.q)) for x in col]
        g = math.gcd(*W)
        R0.append([w // g for w in W])
    R = np.array(R0, dtype=np.int64)
    chosen = set(basis)
    A = A[basis + [i for i in range(m) if i not in chosen]]
    amax = int(np.abs(A).sum(axis=1).max())
    if kernel:
        from polytopes.orbit_kernels import HAVE_NUMBA, dd_rows

        if HAVE_NUMBA:  # the same loop compiled (polytopes.orbit_kernels): the same rays, same order
            R, status = dd_rows(R, np.ascontiguousarray(A), n, amax, _BOUND)
            return None if status else [tuple(r) for r in R.tolist()]
    words = (m + 63) // 64
    # Z[r]: the zero set of ray r among the rows processed so far, as bits of uint64 words
    Z = np.zeros((n, words), dtype=np.uint64)
    for r in range(n):
        for i in range(n):
            if i != r:
                Z[r, i >> 6] |= np.uint64(1 << (i & 63))
    for j in range(n, m):
        if not len(R):
            return []  # the cone is {0}
        if int(np.abs(R).max()) * amax >= _BOUND:
            return None
        s = R @ A[j]
        P = s > 0
        bit = np.uint64(1 << (j & 63))
        Z[s == 0, j >> 6] |= bit
        if not P.any():
            continue
        R, Z = _dd_step(R, Z, s, P, n, j)
    return [tuple(r) for r in R.tolist()]


def _dd_step(R: Any, Z: Any, s: Any, P: Any, n: int, j: int) -> tuple[Any, Any]:
    """One row of the double description on bitset zero sets: the rays with ``s > 0`` go,
    and each adjacent pair ``(p, q)``, ``s_p > 0 > s_q``, gives ``s_p q - s_q p``.  Adjacent:
    the common zero set has at least ``n - 2`` rows and lies in the zero set of no third ray
    (the rays are distinct extreme rays, so only p and q contain it then)."""
    import numpy as np

    pi, ni = np.nonzero(P)[0], np.nonzero(s < 0)[0]
    keep = ~P
    new_R, new_Z = [], []
    notZ = ~Z
    step = max(1, 2_000_000 // max(1, len(ni) * Z.shape[1]))
    for a in range(0, len(pi), step):
        pa = pi[a : a + step]
        common = Z[pa][:, None, :] & Z[ni][None, :, :]  # |pa| x |N| x words
        cnt = np.bitwise_count(common).sum(axis=2, dtype=np.int64)
        cp, cn = np.nonzero(cnt >= n - 2)
        if not len(cp):
            continue
        C = common[cp, cn]  # candidates x words
        ok = np.zeros(len(C), dtype=bool)
        sub = max(1, 4_000_000 // max(1, len(Z) * Z.shape[1]))
        for b in range(0, len(C), sub):
            Cb = C[b : b + sub]
            # rays whose zero set contains the common one: exactly p and q when adjacent
            inside = ~((Cb[:, None, :] & notZ[None, :, :]).any(axis=2))
            ok[b : b + sub] = inside.sum(axis=1) == 2
        pp, nn, C = pa[cp[ok]], ni[cn[ok]], C[ok]
        if not len(pp):
            continue
        new = s[pp][:, None] * R[nn] - s[nn][:, None] * R[pp]
        new //= np.gcd.reduce(new, axis=1)[:, None]
        C = C.copy()
        C[:, j >> 6] |= np.uint64(1 << (j & 63))  # the new rays make row j tight
        new_R.append(new)
        new_Z.append(C)
    R2 = np.concatenate([R[keep], *new_R]) if new_R else R[keep]
    Z2 = np.concatenate([Z[keep], *new_Z]) if new_Z else Z[keep]
    return R2, Z2
