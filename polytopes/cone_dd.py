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


def cone_extreme_rays(rows: Sequence[Sequence[int]], n: int) -> list[tuple[int, ...]] | None:
    """The extreme rays of the pointed cone ``{d in R^n : a.d <= 0 for every row a}``.

    Parameters
    ----------
    rows : integer rows ``a`` (their rank must be ``n``: the cone is pointed)
    n : the dimension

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
    Z = np.zeros((n, m), dtype=bool)  # Z[r, j]: ray r makes (reordered) row j tight
    Z[:, :n] = ~np.eye(n, dtype=bool)
    amax = int(np.abs(A).sum(axis=1).max())
    for j in range(n, m):
        if not len(R):
            return []  # the cone is {0}
        if int(np.abs(R).max()) * amax >= _BOUND:
            return None
        s = R @ A[j]
        P = s > 0
        Z[:, j] = s == 0
        if not P.any():
            continue
        pi, ni = np.nonzero(P)[0], np.nonzero(s < 0)[0]
        Zj = Z[:, :j]
        common = Zj[pi][:, None, :] & Zj[ni][None, :, :]  # |P| x |N| x j
        cp, cn = np.nonzero(common.sum(axis=2) >= n - 2)
        keep = ~P
        if len(cp):
            C = common[cp, cn]
            # rays whose zero set contains the common one: exactly p and q when adjacent
            hits = (C.astype(np.int32) @ (~Zj).astype(np.int32).T == 0).sum(axis=1)
            ok = hits == 2
            pp, nn, C = pi[cp[ok]], ni[cn[ok]], C[ok]
            new = s[pp][:, None] * R[nn] - s[nn][:, None] * R[pp]
            new //= np.gcd.reduce(new, axis=1)[:, None]
            newZ = np.zeros((len(new), m), dtype=bool)
            newZ[:, :j] = C
            newZ[:, j] = True
            R = np.concatenate([R[keep], new])
            Z = np.concatenate([Z[keep], newZ])
        else:
            R, Z = R[keep], Z[keep]
    return [tuple(r) for r in R.tolist()]
