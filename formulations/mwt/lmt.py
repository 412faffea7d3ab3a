"""The LMT-skeleton's machinery: the empty candidate triangles, the locally minimal pairs
and the LMT rule's fixpoint (numpy twins of :mod:`formulations.mwt.kernels_lmt`), and the
LMT pre-pass on all candidate edges (:func:`lmt_prepass`, the tiled parallel worklist of
:func:`formulations.mwt.kernels_par.lmt_tiles`).

The rule (Dickerson-Keil-Montague; Yousefi-Young §4): an edge is in no MWT when it is
locally minimal for no pair of empty triangles on its two sides whose edges are all still
possible; :func:`formulations.mwt.skeleton.closure` alternates it with the other rules.
The names are re-exported by :mod:`formulations.mwt.skeleton`.

>>> import numpy as np
>>> from formulations.mwt.grid import Grid
>>> P = np.array([[0, 0], [4, 0], [4, 4], [0, 4]])
>>> E = np.array([[0, 1], [0, 2], [0, 3], [1, 2], [1, 3], [2, 3]])
>>> K = E[:, 0] * 4 + E[:, 1]
>>> tri, te = candidate_triangles(P, Grid(P), E, K, np.ones(6, dtype=bool), use_kernels=False)
>>> tri.shape[0]
4
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from formulations.mwt import kernels
from formulations.mwt.exact import orient, sqdist
from formulations.mwt.grid import Grid, ragged_arange
from formulations.mwt.numba_support import trim_heap
from geometry.errors import SolverFailed

__all__ = ["LMT_TILES", "candidate_triangles", "lmt_prepass"]


# ------------------------------------------------------------------------------ triangles
def candidate_triangles(
    P: np.ndarray,
    grid: Grid,
    edges: np.ndarray,
    keys: np.ndarray,
    alive: np.ndarray,
    chunk: int = 1 << 21,
    use_kernels: bool | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Empty triangles whose three edges are alive candidates.

    Returns ``(tri, tri_edges)``: counter-clockwise vertex triples and the ids of the edges
    ``(t0 t1, t1 t2, t2 t0)``.  Emptiness is exact and closed (a point on an edge counts).
    With ``use_kernels`` (default: :func:`formulations.mwt.kernels.auto`) the compiled
    kernel enumerates the same triangles (in another order, as int32 arrays).
    """
    if kernels.choose(P, edges.shape[0], use_kernels):
        edges_ = np.ascontiguousarray(edges, dtype=np.int64)
        return _grid_triangles(kernels.triangles, P, grid, edges_, np.ascontiguousarray(alive, dtype=bool))
    n = P.shape[0]
    ids = np.flatnonzero(alive)
    A = edges[ids]
    ptr = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(np.bincount(A[:, 0], minlength=n), out=ptr[1:])
    deg = np.diff(ptr)
    # pairs (i < j) of forward neighbours of each p: entry i pairs with the deg-1-i after it
    pos_in_row = np.arange(ids.size) - np.repeat(ptr[:-1], deg)
    cnt = np.repeat(deg, deg) - 1 - pos_in_row
    csum = np.cumsum(cnt)
    out_t: list[np.ndarray] = []
    out_e: list[np.ndarray] = []
    lo = 0
    step = 1 << 22
    while lo < cnt.size:
        base = int(csum[lo - 1]) if lo else 0
        hi = max(int(np.searchsorted(csum, base + step, side="right")), lo + 1)
        xs, off = ragged_arange(cnt[lo:hi])
        x = xs + lo
        lo = hi
        row = A[x, 0].astype(np.int64)
        i = pos_in_row[x]
        j = i + 1 + off
        e1 = ids[ptr[row] + i]
        e2 = ids[ptr[row] + j]
        q, r = edges[e1, 1], edges[e2, 1]
        k = q.astype(np.int64) * n + r
        pos = np.searchsorted(keys, k)
        pos[pos >= keys.size] = 0
        ok = (keys[pos] == k) & alive[pos]
        p = row[ok]
        q, r = q[ok], r[ok]
        e_pq, e_pr, e_qr = e1[ok], e2[ok], pos[ok]
        o = orient(P, p, q, r)
        pos_o = o > 0
        neg_o = o < 0
        tri = np.concatenate(
            [
                np.stack([p[pos_o], q[pos_o], r[pos_o]], axis=1),
                np.stack([p[neg_o], r[neg_o], q[neg_o]], axis=1),
            ]
        )
        te = np.concatenate(
            [
                np.stack([e_pq[pos_o], e_qr[pos_o], e_pr[pos_o]], axis=1),
                np.stack([e_pr[neg_o], e_qr[neg_o], e_pq[neg_o]], axis=1),
            ]
        )
        empty = _empty_mask(P, grid, tri, chunk)
        out_t.append(tri[empty].astype(np.int32))
        out_e.append(te[empty].astype(np.int32))
    if not out_t:
        z = np.zeros((0, 3), dtype=np.intp)
        return z, z.copy()
    return np.concatenate(out_t), np.concatenate(out_e)


def _empty_mask(P: np.ndarray, grid: Grid, tri: np.ndarray, chunk: int) -> np.ndarray:
    T = tri.shape[0]
    empty = np.ones(T, dtype=bool)
    if T == 0:
        return empty
    Pf = P.astype(float)
    step = max(1, chunk // 16)
    for s in range(0, T, step):
        t = tri[s : s + step]
        X = Pf[t, 0]
        Y = Pf[t, 1]
        qi, z = grid.box_points(X.min(1), Y.min(1), X.max(1), Y.max(1))
        Xi = P[t, 0]
        Yi = P[t, 1]
        zx, zy = P[z, 0], P[z, 1]
        inbox = (zx >= Xi.min(1)[qi]) & (zx <= Xi.max(1)[qi]) & (zy >= Yi.min(1)[qi]) & (zy <= Yi.max(1)[qi])
        qi, z = qi[inbox], z[inbox]
        a, b, c = t[qi, 0], t[qi, 1], t[qi, 2]
        keep = (z != a) & (z != b) & (z != c)
        qi, z, a, b, c = qi[keep], z[keep], a[keep], b[keep], c[keep]
        ins = (orient(P, a, b, z) >= 0) & (orient(P, b, c, z) >= 0) & (orient(P, c, a, z) >= 0)
        empty[s + qi[ins]] = False
    return empty


# ------------------------------------------------------------------------------ closure
def _side_lists(edges: np.ndarray, tri: np.ndarray, te: np.ndarray, m: int):
    """For each triangle-edge incidence: the edge, the triangle, the side (0 left, 1 right)."""
    T = tri.shape[0]
    e = te.ravel().astype(np.int32)
    t = np.repeat(np.arange(T, dtype=np.int32), 3)
    slot = np.tile(np.arange(3, dtype=np.int8), T)
    u = tri.ravel()
    side = (u != edges[e, 0]).astype(np.int8)  # directed u -> v along the ccw triangle
    return e, t, slot, side


def _lm_pairs(P: np.ndarray, edges: np.ndarray, tri: np.ndarray, te: np.ndarray, m: int):
    e, t, slot, side = _side_lists(edges, tri, te, m)
    key = e.astype(np.int64) * 2 + side
    o = np.argsort(key, kind="stable")
    del e
    key = key[o]
    t, slot = t[o], slot[o]
    del o
    cntk = np.bincount(key, minlength=2 * m)
    nL = cntk[0::2]
    nR = cntk[1::2]
    startk = np.zeros(2 * m + 1, dtype=np.int64)
    np.cumsum(cntk, out=startk[1:])
    edges_all = np.arange(m)
    cnt = nL * nR
    csum = np.cumsum(cnt)
    total = int(csum[-1]) if m else 0
    out_e = np.empty(total, dtype=np.int32)
    out_l = np.empty(total, dtype=np.int32)
    out_r = np.empty(total, dtype=np.int32)
    out_sl = np.empty(total, dtype=np.int8)
    out_sr = np.empty(total, dtype=np.int8)
    fill = 0
    step = 1 << 22
    lo = 0
    while lo < m:
        hi = int(np.searchsorted(csum, (csum[lo - 1] if lo else 0) + step, side="right"))
        hi = max(hi, lo + 1)
        sel = edges_all[lo:hi]
        row, off = ragged_arange(cnt[sel])
        row = sel[row]
        a, b, c, d, f = _lm_chunk(P, edges, tri, t, slot, startk, nR, row, off)
        k = a.size
        out_e[fill : fill + k], out_l[fill : fill + k], out_r[fill : fill + k] = a, b, c
        out_sl[fill : fill + k], out_sr[fill : fill + k] = d, f
        fill += k
        lo = hi
    return out_e[:fill], out_l[:fill], out_r[:fill], out_sl[:fill], out_sr[:fill]


def _lm_chunk(P, edges, tri, t, slot, startk, nR, row, off):
    iL = startk[2 * row] + off // nR[row]
    iR = startk[2 * row + 1] + off % nR[row]
    pe, pL, pR = row, t[iL], t[iR]
    sL, sR = slot[iL], slot[iR]
    p, q = edges[pe, 0], edges[pe, 1]
    rL = tri[pL, (sL + 2) % 3]
    rR = tri[pR, (sR + 2) % 3]
    o1 = orient(P, rL, rR, p).astype(np.int64)
    o2 = orient(P, rL, rR, q).astype(np.int64)
    convex = o1 * o2 < 0
    shorter = np.zeros(pe.size, dtype=bool)
    if convex.any():
        c = np.flatnonzero(convex)
        Lpq = sqdist(P, p[c], q[c])
        Lr = sqdist(P, rL[c], rR[c])
        shorter[c] = np.asarray(Lr < Lpq, dtype=bool)
    lm = ~(convex & shorter)
    return (
        pe[lm].astype(np.int32),
        pL[lm].astype(np.int32),
        pR[lm].astype(np.int32),
        sL[lm].astype(np.int8),
        sR[lm].astype(np.int8),
    )


def _grid_triangles(
    kernel: Callable[..., Any], P: np.ndarray, grid: Grid, edges64: np.ndarray, alive: np.ndarray
) -> Any:
    """The empty candidate triangles over the ``alive`` edges by ``kernel``
    (:func:`formulations.mwt.kernels_lmt.triangles` as vertex triples and edge ids, or
    :func:`~formulations.mwt.kernels_lmt.triangles_signed` as signed edge ids), compiled,
    in parallel, on the points' grid."""
    return kernel(
        P,
        P[grid.cell_pts],
        edges64,
        alive,
        grid.cell_ptr,
        grid.cell_pts.astype(np.int64),
        grid.cx,
        grid.cy,
        grid.gy,
        True,
    )


LMT_TILES = 64
"""Edge ranges of the parallel LMT pre-pass (:func:`formulations.mwt.kernels_par.lmt_tiles`;
the result does not depend on it)."""


def lmt_prepass(
    P: np.ndarray, grid: Grid, edges: np.ndarray, hull: np.ndarray, keep_triangles: bool = False
) -> Any:
    """The edge-level LMT fixpoint on *all* candidate edges, before anything else: the mask
    of the survivors (``None`` without edges; the compiled kernels where they may run,
    else the numpy twin, so both paths close the same edges with the same counts).

    The LMT rule is monotone (fewer possible edges only remove locally minimal pairs), so
    every edge it kills here is also killed by the closure of :func:`closure`, and the
    closure's greatest fixpoint is the same with the killed edges left out; the pipeline
    then walks and closes only the survivors (at 10^6 uniform points about 40% of the
    diamond candidates) and needs neither the walk records nor the Delaunay structure
    while the ~2.7 * 10^7 candidate triangles exist.  An edge through a point has no
    empty triangle (emptiness is closed), so it dies here unless it is a hull edge (the
    walk of the survivors still checks every edge).

    With ``keep_triangles`` the result is ``(keep, ts)``: ``ts`` the signed triangles
    (:mod:`formulations.mwt.kernels_lmt`) whose three edges survive, renumbered to the
    surviving edges ``edges[keep]`` -- every empty candidate triangle of the survivors,
    in the order of a new enumeration (``None`` on the numpy path), for
    :func:`closure`'s ``triangles``.
    """
    n, m = P.shape[0], edges.shape[0]
    if m == 0:
        return None
    edges64 = np.ascontiguousarray(edges, dtype=np.int64)
    hk = np.minimum(hull, np.roll(hull, -1)).astype(np.int64) * n + np.maximum(hull, np.roll(hull, -1))
    keys = edges64[:, 0] * n + edges64[:, 1]
    hpos = np.searchsorted(keys, hk)
    if (hpos >= m).any() or (keys[np.minimum(hpos, m - 1)] != hk).any():
        raise SolverFailed("a hull edge is missing from the diamond candidates")
    is_hull = np.zeros(m, dtype=bool)
    is_hull[hpos] = True
    if not kernels.choose(P, m, None) or 2 * m + 1 >= 2**31:
        # the numpy twin (small or wide inputs): the same fixpoint, so the same closure
        ones = np.ones(m, dtype=bool)
        tri, te = candidate_triangles(P, grid, edges, keys, ones, use_kernels=False)
        pairs = _lm_pairs(P, edges, tri, te, m)
        tri_alive = np.ones(tri.shape[0], dtype=bool)
        kept = ~_lmt_fixpoint(edges, tri, te, tri_alive, pairs, ones, is_hull, m, "edge")
        return (kept, None) if keep_triangles else kept
    del keys
    ts = _grid_triangles(kernels.triangles_signed, P, grid, edges64, np.ones(m, dtype=bool))
    trim_heap()  # the freed block outputs (as many bytes as ``ts``) stay resident otherwise
    start, inc = _signed_side_lists(ts, m)
    al = np.ones(m, dtype=bool)
    tri_alive = np.ones(ts.shape[0], dtype=bool)
    # the worklist in spatial tiles on all threads, then serially across their borders
    # (kernels_par.lmt_tiles: the same fixpoint as lmt_fixpoint for any thread count)
    kernels.lmt_tiles(P, edges64, ts, tri_alive, start, inc, al, is_hull, LMT_TILES)
    if not keep_triangles:
        return al
    del start, inc
    new_id = np.cumsum(al, dtype=np.int64) - 1  # survivor ids (the caller keeps edges[al])
    return al, kernels.renumber_signed(ts, tri_alive, new_id)


def _signed_side_lists(ts: np.ndarray, m: int) -> tuple[np.ndarray, np.ndarray]:
    """The CSR side lists of the signed triangles ``ts`` (:func:`kernels.side_lists`)."""
    idt = np.int32 if 3 * ts.shape[0] < 2**31 else np.int64
    pairs = (np.zeros(2 * m + 1, dtype=idt), np.empty(3 * ts.shape[0], dtype=idt))
    kernels.side_lists(ts, *pairs)
    return pairs


def _lmt_fixpoint(edges, tri, te, tri_alive, pairs, alive, is_hull, m, lmt):
    """Run the LMT rule to a fixpoint; updates ``tri_alive`` in place, returns the kills."""
    pe, pL, pR, sL, sR = pairs
    killed = np.zeros(m, dtype=bool)
    al = alive.copy()
    T = tri.shape[0]
    tri_alive &= al[te].all(axis=1) if T else tri_alive
    while True:
        pa = tri_alive[pL] & tri_alive[pR]
        if lmt == "triangle" and T:
            sup = np.zeros((T, 3), dtype=bool)
            sup[pL[pa], sL[pa]] = True
            sup[pR[pa], sR[pa]] = True
            sup |= is_hull[te]
            new_ta = tri_alive & sup.all(axis=1)
            tri_changed = bool((new_ta != tri_alive).any())
            tri_alive[:] = new_ta
            pa = tri_alive[pL] & tri_alive[pR]
        else:
            tri_changed = False
        support = np.bincount(pe[pa], minlength=m) > 0
        if T:
            # hull edges need one live triangle on their inner side
            inc = np.zeros(m, dtype=np.int64)
            np.add.at(inc, te[tri_alive].ravel(), 1)
            support |= is_hull & (inc > 0)
        kill = al & ~support & ~is_hull
        if not kill.any() and not tri_changed:
            break
        al &= ~kill
        killed |= kill
        if T:
            tri_alive &= al[te].all(axis=1)
    return killed
