"""Compiled, parallel kernels of the faces of the fixed edges and of the DP's input: the
face links ``next`` of the half-edges (:func:`next_halfedges`), the exact sign of every
cycle's area (:func:`cycle_signs`), the exact location of directions in the vertex fans
(:func:`locate_directions`), the faces whose boundary repeats a vertex
(:func:`repeated_boundary`) and the positions of the diagonals on their faces
(:func:`diagonal_positions`).

The numpy twins are in :mod:`formulations.mwt.faces` and :mod:`formulations.mwt.solver`;
every kernel is a loop over independent items (points, cycles, queries, faces,
diagonals) under numba ``prange``, so the result is the serial one for every number of
threads (tested in ``tests/test_mwt_faces_parallel.py``).  Exactness: int64 orientations
under the premise of :mod:`formulations.mwt.kernels` (coordinate differences below
``2^31``); the sums of the cycles' cross products in two 32-bit limbs, exact for up to
``2^31`` half-edges per cycle.

>>> import numpy as np
>>> P = np.array([[0, 0], [4, 0], [0, 4]], dtype=np.int64)
>>> he = np.array([0, 2, 4], dtype=np.int64)  # 0->1, 1->2, 2->0
>>> hu, hv = np.array([0, 1, 1, 2, 2, 0]), np.array([1, 0, 2, 1, 0, 2])
>>> cycle_signs(P, hu, hv, np.array([0, 3]), he).tolist()
[1]
"""

from __future__ import annotations

import numpy as np

from formulations.mwt.numba_support import njit, prange

__all__ = [
    "cycle_signs",
    "diagonal_positions",
    "locate_directions",
    "next_halfedges",
    "repeated_boundary",
]


@njit(cache=True, parallel=True)
def next_halfedges(out_ptr, out_he, hv):  # type: ignore[no-untyped-def]
    """``next(u -> v)``: the half-edge leaving ``v`` just clockwise of ``v -> u`` in the
    counter-clockwise fans ``out_he[out_ptr[u]:out_ptr[u + 1]]`` (half-edge ``x`` has the
    twin ``x ^ 1``) -- the face on the left of ``u -> v`` continues along it."""
    h2 = out_he.shape[0]
    n = out_ptr.shape[0] - 1
    pos = np.empty(h2, dtype=np.int64)
    for u in prange(n):
        for i in range(out_ptr[u], out_ptr[u + 1]):
            pos[out_he[i]] = i
    nxt = np.empty(h2, dtype=np.int64)
    for x in prange(h2):
        v = hv[x]
        tp = pos[x ^ 1]
        prev = out_ptr[v + 1] - 1 if tp == out_ptr[v] else tp - 1
        nxt[x] = out_he[prev]
    return nxt


@njit(cache=True, parallel=True)
def cycle_signs(P, hu, hv, cyc_ptr, cyc_he):  # type: ignore[no-untyped-def]
    """The exact sign of the area of every cycle (``+1`` counter-clockwise, ``-1``
    clockwise, ``0`` flat): the shoelace sum about the cycle's first vertex, each cross
    product exact in int64, the sum in two 32-bit limbs."""
    C = cyc_ptr.shape[0] - 1
    out = np.zeros(C, dtype=np.int64)
    mask = 0xFFFFFFFF
    for c in prange(C):
        a = cyc_ptr[c]
        b = cyc_ptr[c + 1]
        if b == a:
            continue
        r = hu[cyc_he[a]]
        rx = P[r, 0]
        ry = P[r, 1]
        lo = 0
        hi = 0
        for i in range(a, b):
            x = cyc_he[i]
            u = hu[x]
            v = hv[x]
            d = (P[u, 0] - rx) * (P[v, 1] - ry) - (P[u, 1] - ry) * (P[v, 0] - rx)
            lo += d & mask
            hi += d >> 32
        hi += lo >> 32
        lo &= mask
        if hi > 0 or (hi == 0 and lo > 0):
            out[c] = 1
        elif hi < 0:
            out[c] = -1
    return out


@njit(cache=True, inline="always")
def _after(P, u, a, bx, by):  # type: ignore[no-untyped-def]
    # the direction u -> a strictly after (bx, by) counter-clockwise from the +x axis
    ax = P[a, 0] - P[u, 0]
    ay = P[a, 1] - P[u, 1]
    ha = 0 if (ay > 0 or (ay == 0 and ax > 0)) else 1
    hb = 0 if (by > 0 or (by == 0 and bx > 0)) else 1
    if ha != hb:
        return ha > hb
    return bx * ay - by * ax > 0


@njit(cache=True, parallel=True)
def locate_directions(P, out_ptr, out_he, hv, cycle, face_of_cycle, isolated_face, u, w):  # type: ignore[no-untyped-def]
    """:meth:`formulations.mwt.faces.Faces.locate`, exact: for each query the face on the
    left of the last half-edge leaving ``u`` at or clockwise-before the direction
    ``u -> w`` (cyclically; a bisection in the exact counter-clockwise fan), or the face
    of an isolated ``u``."""
    Q = u.shape[0]
    res = np.empty(Q, dtype=np.int64)
    for q in prange(Q):
        p = u[q]
        a = out_ptr[p]
        b = out_ptr[p + 1]
        if a == b:
            res[q] = isolated_face[p]
            continue
        wx = P[w[q], 0] - P[p, 0]
        wy = P[w[q], 1] - P[p, 1]
        lo = a
        hi = b
        while lo < hi:  # first fan entry strictly after u -> w
            mid = (lo + hi) // 2
            if _after(P, p, hv[out_he[mid]], wx, wy):
                hi = mid
            else:
                lo = mid + 1
        k = b - 1 if lo == a else lo - 1
        res[q] = face_of_cycle[cycle[out_he[k]]]
    return res


@njit(cache=True, parallel=True)
def repeated_boundary(hu, cyc_ptr, cyc_he, face_outer):  # type: ignore[no-untyped-def]
    """Whether the outer cycle of each face visits some vertex twice."""
    F = face_outer.shape[0]
    rep = np.zeros(F, dtype=np.bool_)
    for f in prange(F):
        c = face_outer[f]
        a = cyc_ptr[c]
        b = cyc_ptr[c + 1]
        k = b - a
        if k <= 64:
            for i in range(a + 1, b):
                v = hu[cyc_he[i]]
                for j in range(a, i):
                    if hu[cyc_he[j]] == v:
                        rep[f] = True
                        break
                if rep[f]:
                    break
        else:
            vs = np.empty(k, dtype=np.int64)
            for i in range(k):
                vs[i] = hu[cyc_he[a + i]]
            vs.sort()
            for i in range(1, k):
                if vs[i] == vs[i - 1]:
                    rep[f] = True
                    break
    return rep


@njit(cache=True, parallel=True)
def diagonal_positions(pptr, vert, rows, v):  # type: ignore[no-untyped-def]
    """The position of the vertex ``v[x]`` on polygon ``rows[x]`` (``vert[pptr[r]:pptr[r
    + 1]]``): ``-1`` if it is not on it, ``-2`` if it occurs more than once (the caller
    picks the occurrence)."""
    D = rows.shape[0]
    out = np.empty(D, dtype=np.int64)
    for x in prange(D):
        r = rows[x]
        a = pptr[r]
        got = -1
        for i in range(a, pptr[r + 1]):
            if vert[i] == v[x]:
                if got >= 0:
                    got = -2
                    break
                got = i - a
        out[x] = got
    return out
