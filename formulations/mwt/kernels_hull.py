"""The compiled exact check of the convex hull (:func:`formulations.mwt.candidates.hull_polygon`).

Qhull proposes the hull; accepting it needs every point to lie on the inner side of every
hull edge, ``n h`` exact orientations (at 10^7 uniform points about 6 * 10^8: the numpy
check spent most of the 45 s CPU of the hull stage in them).  The kernel counts, per hull
edge, the points strictly outside it and finds the first point other than the edge's ends
on its line, in ``int64`` (exact when the coordinate differences are below ``2^31``,
:func:`formulations.mwt.kernels.usable`), in parallel over blocks of points.

>>> import numpy as np
>>> P = np.array([[0, 0], [4, 0], [4, 4], [0, 4], [2, 2], [2, 0]], dtype=np.int64)
>>> neg, wit = hull_edge_check(P, np.array([0, 1, 2, 3]))
>>> neg.tolist(), wit.tolist()  # point 5 = (2, 0) lies on the edge 0 -> 1
([0, 0, 0, 0], [5, -1, -1, -1])
"""

from __future__ import annotations

import numpy as np

from formulations.mwt.numba_support import _orient, njit, prange

__all__ = ["hull_edge_check"]

_BLOCK = 1 << 16


@njit(cache=True, parallel=True)
def hull_edge_check(P, H):  # type: ignore[no-untyped-def]
    """``(neg, wit)`` for the closed polygon ``H``: ``neg[k]`` the number of points strictly
    to the right of the edge ``H[k] -> H[k + 1]``, ``wit[k]`` the smallest point index other
    than its ends on the edge's line (``-1``: none).  Blocks of points run in parallel and
    are reduced in block order, so the result does not depend on the number of threads."""
    n = P.shape[0]
    h = H.shape[0]
    nblk = (n + _BLOCK - 1) // _BLOCK
    negb = np.zeros((nblk, h), dtype=np.int64)
    witb = np.full((nblk, h), -1, dtype=np.int64)
    for bi in prange(nblk):
        lo = bi * _BLOCK
        hi = min(n, lo + _BLOCK)
        for k in range(h):
            i = H[k]
            j = H[(k + 1) % h]
            ix = P[i, 0]
            iy = P[i, 1]
            ux = P[j, 0] - ix
            uy = P[j, 1] - iy
            c = 0
            z = 0
            for x in range(lo, hi):
                # the orientation of (i, j, x), as numba_support._orient forms it
                v = ux * (P[x, 1] - iy) - uy * (P[x, 0] - ix)
                c += v < 0
                z += v == 0
            w = -1
            if z > (i >= lo and i < hi) + (j >= lo and j < hi):
                for x in range(lo, hi):
                    if x != i and x != j and _orient(P, i, j, x) == 0:
                        w = x
                        break
            negb[bi, k] = c
            witb[bi, k] = w
    neg = np.zeros(h, dtype=np.int64)
    wit = np.full(h, -1, dtype=np.int64)
    for bi in range(nblk):
        for k in range(h):
            neg[k] += negb[bi, k]
            if wit[k] < 0:
                wit[k] = witb[bi, k]
    return neg, wit
