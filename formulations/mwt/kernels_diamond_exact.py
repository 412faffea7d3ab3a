"""The compiled exact step of the diamond filter and its CSR helpers
(:func:`formulations.mwt.candidates.diamond_candidates`, step 2): the directed survivors of
the sector filter paired up (:func:`directed_csr`, :func:`mutual_pairs`), the undirected CSR of the edges and the
exact integer diamond test of every edge against the neighbours of its ends
(:func:`diamond_dead_csr`, :func:`diamond_dead_sorted`).  Re-exported by
:mod:`formulations.mwt.kernels_diamond` and :mod:`formulations.mwt.kernels`.

>>> import numpy as np
>>> ptr, nbr = undirected_csr(np.array([[0, 1], [0, 2]]), 3)
>>> ptr.tolist(), nbr.tolist()
([0, 2, 3, 4], [1, 2, 0, 0])
"""

from __future__ import annotations

import math

import numpy as np

from formulations.mwt.numba_support import _mul_cmp, csr_fill, njit, prange, sort_csr_row

__all__ = [
    "diamond_dead_csr",
    "diamond_dead_sorted",
    "directed_csr",
    "mutual_pairs",
    "undirected_csr",
]


# ------------------------------------------------------------------------------ exact test
@njit(cache=True, inline="always")
def _diamond_side(ux, uy, vx, vy, wx, wy, t_num, t_den):  # type: ignore[no-untyped-def]
    # +1 / -1: the point r strictly inside the left / right isosceles triangle on the base
    # p q with base angle atan(t_num / t_den); 0 otherwise.  u = q - p, v = r - p,
    # w = r - q (exact: every product below 2^62)
    d1 = ux * vx + uy * vy
    if d1 <= 0:
        return 0
    d2 = -ux * wx - uy * wy
    if d2 <= 0:
        return 0
    c = ux * vy - uy * vx
    a = c if c >= 0 else -c
    if c == 0 or _mul_cmp(a, t_den, d1, t_num) >= 0 or _mul_cmp(a, t_den, d2, t_num) >= 0:
        return 0
    return 1 if c > 0 else -1


@njit(cache=True, parallel=True)
def diamond_dead_csr(P, edges, ptr, nbr, t_num, t_den):  # type: ignore[no-untyped-def]
    """Exact diamond test of the edges ``edges[i] = (p, q)`` against the neighbours of
    ``p`` and ``q`` in the CSR graph ``(ptr, nbr)`` (the sector filter's survivors):
    ``True`` where some neighbour is strictly inside the left and some strictly inside
    the right triangle of base angle ``atan(t_num / t_den) < pi / 4.6`` (a proof that the
    edge is in no MWT).  The integer kernels' premise holds: coordinate differences below
    ``2^31``, so every product is below ``2^62`` and the limb comparison is exact."""
    m = edges.shape[0]
    dead = np.zeros(m, dtype=np.bool_)
    for i in prange(m):
        p = edges[i, 0]
        q = edges[i, 1]
        px, py, qx, qy = P[p, 0], P[p, 1], P[q, 0], P[q, 1]
        ux, uy = qx - px, qy - py
        left = False
        right = False
        for end in range(2):
            u = p if end == 0 else q
            for j in range(ptr[u], ptr[u + 1]):
                r = nbr[j]
                if r == p or r == q:  # noqa: SIM109 (numba: plain comparisons)
                    continue
                rx, ry = P[r, 0], P[r, 1]
                s = _diamond_side(ux, uy, rx - px, ry - py, rx - qx, ry - qy, t_num, t_den)
                if s > 0:
                    left = True
                elif s < 0:
                    right = True
                if left and right:
                    break
            if left and right:
                dead[i] = True
                break
    return dead


_WINDOW = 0.7
"""Radians around an edge's direction searched for killers by :func:`diamond_dead_sorted`:
more than ``atan(833/1024) = 0.68296``, the largest angle a point strictly inside a
diamond triangle can make with the base at either end (float angles err by ``~10^-15``)."""


@njit(cache=True, parallel=True)
def diamond_dead_sorted(P, edges, n, t_num, t_den):  # type: ignore[no-untyped-def]
    """:func:`diamond_dead_csr` with the CSR of the edges themselves, each row searched in
    angular order: a neighbour ``r`` of ``p`` strictly inside a diamond triangle of ``pq``
    makes an angle below ``atan(t_num / t_den)`` with ``pq`` at ``p`` (and a neighbour of
    ``q`` with ``qp`` at ``q``), so only the neighbours within :data:`_WINDOW` of the edge's
    direction in the row sorted by angle and nearer to the row's point than the edge's
    other end (the closed triangle lies in the disk of radius ``|pq|`` around ``p`` and
    meets its circle only at ``q``) are tested, with the exact test of
    :func:`diamond_dead_csr` (the same orientation ``p -> q``, ``p < q``).  The same
    killers are found, so the same edges die; rows run in parallel and write the flags of
    their own end of each edge.  ``edges`` is C-contiguous with ``m < 2^30`` rows (the
    half-edge ids ``2 e + end`` of the rows' counting sort are int32)."""
    m = edges.shape[0]
    # the half-edges 2 e + end grouped by their point (the compiled counting sort, in
    # parallel; stable, so each row lists its edges in increasing e), then e itself
    ptr = np.zeros(n + 1, dtype=np.int64)
    eid = np.empty(2 * m, dtype=np.int32)  # the caller keeps m < 2^30
    csr_fill(edges.reshape(-1), np.empty(0, dtype=np.int32), ptr, eid)
    for i in prange(2 * m):
        eid[i] >>= 1
    # flags: bit 0 left, bit 1 right; at the end edges[e, 0] (fa) and edges[e, 1] (fb)
    fa = np.zeros(m, dtype=np.uint8)
    fb = np.zeros(m, dtype=np.uint8)
    nblk = (n + 255) // 256
    two_pi = 2 * math.pi
    for bi in prange(nblk):
        lo = bi * 256
        hi = min(n, lo + 256)
        dmax = 0
        for u in range(lo, hi):
            dmax = max(dmax, ptr[u + 1] - ptr[u])
        ang = np.empty(dmax)
        oth = np.empty(dmax, dtype=np.int64)
        ed = np.empty(dmax, dtype=np.int64)
        l2 = np.empty(dmax, dtype=np.int64)
        for u in range(lo, hi):
            a0 = ptr[u]
            k = ptr[u + 1] - a0
            ux0 = P[u, 0]
            uy0 = P[u, 1]
            for j in range(k):
                e = eid[a0 + j]
                v = edges[e, 1] if edges[e, 0] == u else edges[e, 0]
                ddx = P[v, 0] - ux0
                ddy = P[v, 1] - uy0
                th = math.atan2(float(ddy), float(ddx))
                if th < 0:
                    th += two_pi
                # insertion sort by angle
                x = j
                while x > 0 and ang[x - 1] > th:
                    ang[x] = ang[x - 1]
                    oth[x] = oth[x - 1]
                    ed[x] = ed[x - 1]
                    l2[x] = l2[x - 1]
                    x -= 1
                ang[x] = th
                oth[x] = v
                ed[x] = e
                l2[x] = ddx * ddx + ddy * ddy
            for j in range(k):
                e = ed[j]
                p = edges[e, 0]
                q = edges[e, 1]
                px, py, qx, qy = P[p, 0], P[p, 1], P[q, 0], P[q, 1]
                ux, uy = qx - px, qy - py
                flags = 0
                for sgn in range(2):  # counter-clockwise, then clockwise from the edge
                    for step in range(1, k):
                        x = (j + step) % k if sgn == 0 else (j - step) % k
                        dth = ang[x] - ang[j] if sgn == 0 else ang[j] - ang[x]
                        if dth < 0:
                            dth += two_pi
                        if dth >= _WINDOW:
                            break
                        if l2[x] >= l2[j]:
                            continue  # a killer inside a triangle is nearer than the base end
                        r = oth[x]
                        rx, ry = P[r, 0], P[r, 1]
                        sd = _diamond_side(ux, uy, rx - px, ry - py, rx - qx, ry - qy, t_num, t_den)
                        if sd > 0:
                            flags |= 1
                        elif sd < 0:
                            flags |= 2
                        if flags == 3:
                            break
                    if flags == 3:
                        break
                if u == p:
                    fa[e] = flags
                else:
                    fb[e] = flags
    dead = np.empty(m, dtype=np.bool_)
    for e in prange(m):
        dead[e] = (fa[e] | fb[e]) == 3
    return dead


@njit(cache=True, parallel=True)
def directed_csr(src, dst, n):  # type: ignore[no-untyped-def]
    """``(ptr, col, ok)``: the directed pairs ``(src, dst)`` as a CSR by source (int64
    starts, int32 targets), each row sorted (in parallel), and ``True``; ``False`` when some
    directed pair occurs twice (the caller then counts occurrences by sorting keys).  The
    input arrays are no longer needed afterwards, so the caller can release them before
    :func:`mutual_pairs` allocates its output."""
    N = src.shape[0]
    ptr = np.zeros(n + 1, dtype=np.int64)
    col = np.empty(N, dtype=np.int32)
    csr_fill(src, dst, ptr, col)
    nblk = (n + 1023) // 1024
    dup = np.zeros(nblk, dtype=np.bool_)
    for bi in prange(nblk):
        lo = bi * 1024
        hi = min(n, lo + 1024)
        for u in range(lo, hi):
            a0 = ptr[u]
            a1 = ptr[u + 1]
            sort_csr_row(col, a0, a1)
            for j in range(a0 + 1, a1):
                if col[j] == col[j - 1]:
                    dup[bi] = True
    ok = True
    for bi in range(nblk):
        if dup[bi]:
            ok = False
    return ptr, col, ok


@njit(cache=True, parallel=True)
def mutual_pairs(ptr, col, n):  # type: ignore[no-untyped-def]
    """The pairs ``p < r`` with both ``p -> r`` and ``r -> p`` in the sorted directed CSR
    ``(ptr, col)`` of :func:`directed_csr` (the edges that survive the sector filter from
    both ends), as ``(m, 2)`` int32 rows in lexicographic order.  ``p`` is looked up in the
    row of ``r`` by bisection; the output is counted, then filled, per block of rows, so it
    does not depend on the number of threads."""
    nblk = (n + 1023) // 1024
    cnt = np.zeros(nblk + 1, dtype=np.int64)
    for bi in prange(nblk):
        lo = bi * 1024
        hi = min(n, lo + 1024)
        c = 0
        for u in range(lo, hi):
            for j in range(ptr[u], ptr[u + 1]):
                r = col[j]
                if r > u and _row_has(col, ptr[r], ptr[r + 1], u):
                    c += 1
        cnt[bi + 1] = c
    for bi in range(nblk):
        cnt[bi + 1] += cnt[bi]
    out = np.empty((cnt[nblk], 2), dtype=np.int32)
    for bi in prange(nblk):
        lo = bi * 1024
        hi = min(n, lo + 1024)
        c = cnt[bi]
        for u in range(lo, hi):
            for j in range(ptr[u], ptr[u + 1]):
                r = col[j]
                if r > u and _row_has(col, ptr[r], ptr[r + 1], u):
                    out[c, 0] = u
                    out[c, 1] = r
                    c += 1
    return out


@njit(cache=True, inline="always")
def _row_has(col, a, b, v):  # type: ignore[no-untyped-def]
    # whether the sorted col[a:b] holds v (bisection)
    e = b
    while a < b:
        mid = (a + b) >> 1
        if col[mid] < v:
            a = mid + 1
        else:
            b = mid
    return a < e and col[a] == v


@njit(cache=True)
def undirected_csr(edges, n):  # type: ignore[no-untyped-def]
    """``(ptr, nbr)``: the undirected CSR of the edges (int64 starts, int32 neighbours; for
    each point its larger neighbours in edge order, then its smaller ones)."""
    m = edges.shape[0]
    ptr = np.zeros(n + 1, dtype=np.int64)
    for e in range(m):
        ptr[edges[e, 0] + 1] += 1
        ptr[edges[e, 1] + 1] += 1
    for i in range(n):
        ptr[i + 1] += ptr[i]
    nbr = np.empty(2 * m, dtype=np.int32)
    fill = ptr[:-1].copy()
    for e in range(m):
        a = edges[e, 0]
        b = edges[e, 1]
        nbr[fill[a]] = b
        fill[a] += 1
    for e in range(m):
        a = edges[e, 0]
        b = edges[e, 1]
        nbr[fill[b]] = a
        fill[b] += 1
    return ptr, nbr
