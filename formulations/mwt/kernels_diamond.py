"""The compiled kernels of the diamond filter (:func:`formulations.mwt.candidates.diamond_candidates`):
sector bounds and directed survivors, serial and in parallel over blocks of points.

The float operations, constants and margins are those of the numpy code, so the error
analysis of :mod:`formulations.mwt.candidates` applies; the parallel versions run the
same per-point operations and concatenate the blocks in order (identical results).
Re-exported by :mod:`formulations.mwt.kernels`.

>>> import math
>>> _angle(-1.0, 0.0, 2 * math.pi) == math.pi
True
"""

from __future__ import annotations

import math

import numpy as np

from formulations.mwt.numba_support import _grow2, _mul_cmp, csr_fill, njit, prange

__all__ = [
    "diamond_bounds",
    "diamond_bounds_parallel",
    "diamond_dead_csr",
    "diamond_dead_sorted",
    "diamond_scan",
    "diamond_scan_parallel",
    "diamond_survivors",
    "diamond_survivors_parallel",
    "mutual_pairs",
    "undirected_csr",
]


# ------------------------------------------------------------------------------ diamond
@njit(cache=True)
def _angle(dx, dy, two_pi):  # type: ignore[no-untyped-def]
    th = math.atan2(dy, dx)
    if th < 0:  # np.mod(th, 2 pi) for th in [-pi, pi]
        th += two_pi
    return th


@njit(cache=True)
def diamond_bounds(P, Pc, pts, m, cell_ptr, cell_pts, cx, cy, gx, gy, consts, left, right):  # type: ignore[no-untyped-def]
    """``(F, S)`` sector bounds of the points ``pts`` from the killers in their blocks.

    The float operations are those of the numpy code in
    :func:`formulations.mwt.candidates.diamond_candidates` (per-bin nearest killer at a
    margin from the bin boundaries, then ``_sector_bounds``); ``consts`` is
    ``(2 pi, w_bin, margin)``, ``left``/``right`` the ``(offset, factor)`` tables, ``Pc``
    the coordinates in cell order (``P[cell_pts]``, for memory locality).
    """
    two_pi, wb, marg = consts[0], consts[1], consts[2]
    nb = 256
    S = 64
    F = pts.shape[0]
    out = np.empty((F, S))
    dmin = np.empty(nb)
    for i in range(F):
        p = pts[i]
        px = P[p, 0]
        py = P[p, 1]
        dmin[:] = np.inf
        x0 = max(cx[p] - m, 0)
        x1 = min(cx[p] + m, gx - 1)
        y0 = max(cy[p] - m, 0)
        y1 = min(cy[p] + m, gy - 1)
        for col in range(x0, x1 + 1):
            for s in range(cell_ptr[col * gy + y0], cell_ptr[col * gy + y1 + 1]):
                if cell_pts[s] == p:
                    continue
                dx = float(Pc[s, 0] - px)
                dy = float(Pc[s, 1] - py)
                d = math.sqrt(dx * dx + dy * dy)
                fb = _angle(dx, dy, two_pi) / wb
                b = math.floor(fb)
                if (fb - b) * wb > marg and (b + 1 - fb) * wb > marg:
                    k = int(b) % nb
                    if d < dmin[k]:
                        dmin[k] = d
        for s in range(S):
            bl = np.inf
            for t in range(left.shape[0]):
                o = int(left[t, 0])
                v = dmin[(4 * s + o) % nb] * left[t, 1]
                if v < bl:
                    bl = v
            br = np.inf
            for t in range(right.shape[0]):
                o = int(right[t, 0])
                v = dmin[(4 * s - 1 - o) % nb] * right[t, 1]
                if v < br:
                    br = v
            out[i, s] = max(bl, br)
    return out


_BLOCK = 256
"""Points per task of the parallel diamond kernels."""


@njit(cache=True, parallel=True)
def diamond_bounds_parallel(P, Pc, pts, m, cell_ptr, cell_pts, cx, cy, gx, gy, consts, left, right):  # type: ignore[no-untyped-def]
    """:func:`diamond_bounds` with the points split into blocks run in parallel (numba
    ``prange``); every point's bounds are computed by the same operations, so the result
    is identical."""
    F = pts.shape[0]
    out = np.empty((F, 64))
    nblk = (F + _BLOCK - 1) // _BLOCK
    for bi in prange(nblk):
        lo = bi * _BLOCK
        hi = min(F, lo + _BLOCK)
        out[lo:hi] = diamond_bounds(
            P, Pc, pts[lo:hi], m, cell_ptr, cell_pts, cx, cy, gx, gy, consts, left, right
        )
    return out


@njit(cache=True, parallel=True)
def diamond_survivors_parallel(P, Pc, pts, B, m, cell_ptr, cell_pts, cx, cy, gx, gy, consts):  # type: ignore[no-untyped-def]
    """:func:`diamond_survivors` over blocks of points in parallel: each block's directed
    survivors (the same per-point operations) go to their own array, concatenated in
    block order, so the list equals the serial one."""
    F = pts.shape[0]
    nblk = (F + _BLOCK - 1) // _BLOCK
    counts = np.zeros(nblk + 1, dtype=np.int64)
    parts = [np.empty((0, 2), dtype=np.int64)] * nblk
    for bi in prange(nblk):
        lo = bi * _BLOCK
        hi = min(F, lo + _BLOCK)
        r = diamond_survivors(P, Pc, pts[lo:hi], B[lo:hi], m, cell_ptr, cell_pts, cx, cy, gx, gy, consts)
        parts[bi] = r
        counts[bi + 1] = r.shape[0]
    for i in range(nblk):
        counts[i + 1] += counts[i]
    out = np.empty((counts[nblk], 2), dtype=np.int64)
    for bi in prange(nblk):
        out[counts[bi] : counts[bi + 1]] = parts[bi]
    return out


@njit(cache=True)
def diamond_survivors(P, Pc, pts, B, m, cell_ptr, cell_pts, cx, cy, gx, gy, consts):  # type: ignore[no-untyped-def]
    """Directed survivors ``(p, r)``: ``r`` in the block of ``p``, ``d <= bound`` of the
    sectors of ``r`` (widened by the margin), as in the numpy code."""
    two_pi, marg, w, rel = consts[0], consts[2], consts[3], consts[4]
    S = 64
    cap = 16 * pts.shape[0] + 16
    out = np.empty((cap, 2), dtype=np.int64)
    k = 0
    h = consts[5]
    for i in range(pts.shape[0]):
        p = pts[i]
        px = P[p, 0]
        py = P[p, 1]
        bmax = 0.0
        for s in range(S):
            if B[i, s] > bmax:
                bmax = B[i, s]
        bmax *= 1 + rel
        # a point two or more rings beyond ceil(bmax / h) is farther than bmax (the cell
        # index is a monotone function of the coordinate), so it cannot survive
        mm = m
        if bmax / h + 2 < m:
            mm = math.ceil(bmax / h) + 1
        x0 = max(cx[p] - mm, 0)
        x1 = min(cx[p] + mm, gx - 1)
        y0 = max(cy[p] - mm, 0)
        y1 = min(cy[p] + mm, gy - 1)
        for col in range(x0, x1 + 1):
            for s in range(cell_ptr[col * gy + y0], cell_ptr[col * gy + y1 + 1]):
                r = cell_pts[s]
                if r == p:
                    continue
                dx = float(Pc[s, 0] - px)
                dy = float(Pc[s, 1] - py)
                d = math.sqrt(dx * dx + dy * dy)
                if d > bmax:
                    continue
                th = _angle(dx, dy, two_pi)
                sa = math.floor((th - marg) / w) % S
                sb = math.floor((th + marg) / w) % S
                bound = max(B[i, sa], B[i, sb]) * (1 + rel)
                if d <= bound:
                    if k >= out.shape[0]:
                        out = _grow2(out, k + 1)
                    out[k, 0] = p
                    out[k, 1] = r
                    k += 1
    return out[:k]


# ------------------------------------------------------------------------------ ring scan
@njit(cache=True, inline="always")
def _fast_bin(dx, dy, ftab):  # type: ignore[no-untyped-def]
    # the angular bin (of 256) of the direction (dx, dy) != 0 without atan2, or -1 when
    # the direction is within 2e-9 radians of a bin boundary (then the caller takes the
    # atan2 formula).  The angle phi = atan2(|dy|, |dx|) in [0, pi/2] has the bin k of
    # t = min / max in its octant (k or 63 - k), and the reflections pi - phi, 2 pi - phi
    # map bin b to 127 - b, 255 - b.  ftab rows: 0 the bin of t = idx / 1024 (boundaries
    # tan(i w_b), i = 1..31, at most t), 1 tan(i w_b), 2 tan(k w_b + 2e-9), 3 tan((k + 1)
    # w_b - 2e-9): a ratio t strictly between rows 2 and 3 of bin k is certainly inside
    # bin k of its octant with that margin (tan and the division err by an ulp)
    ax = abs(dx)
    ay = abs(dy)
    t = min(ax, ay) / max(ax, ay)
    k = int(ftab[0, int(t * 1024.0)])
    if t >= ftab[1, k + 1]:
        k += 1
    if k > 31 or not (ftab[2, k] < t < ftab[3, k]):
        return -1
    if ay > ax:
        k = 63 - k
    if dx < 0:
        k = 127 - k
    if dy < 0:
        k = 255 - k
    return k


@njit(cache=True, inline="always")
def _scan_cells(Pc, p, px, py, a, b, cell_pts, consts, ftab, dmin, br, bd, bs, nb):  # type: ignore[no-untyped-def]
    # the points of cell_pts[a:b] into the per-bin nearest killers (the float operations
    # of diamond_bounds) and the scan buffer (r, d, 64 sa + sb: the sectors of the
    # survivor test of diamond_survivors); returns the buffer length
    two_pi, wb, marg, w = consts[0], consts[1], consts[2], consts[3]
    for s in range(a, b):
        r = cell_pts[s]
        if r == p:
            continue
        dx = float(Pc[s, 0] - px)
        dy = float(Pc[s, 1] - py)
        d = math.sqrt(dx * dx + dy * dy)
        k = _fast_bin(dx, dy, ftab)
        if k >= 0:
            sa = k >> 2
            sb = sa
        else:  # near a bin boundary: the atan2 formulas themselves
            th = _angle(dx, dy, two_pi)
            fb = th / wb
            bb = math.floor(fb)
            if (fb - bb) * wb > marg and (bb + 1 - fb) * wb > marg:
                k = int(bb) % 256
            sa = math.floor((th - marg) / w) % 64
            sb = math.floor((th + marg) / w) % 64
        if k >= 0 and d < dmin[k]:
            dmin[k] = d
        br[nb] = r
        bd[nb] = d
        bs[nb] = sa * 64 + sb
        nb += 1
    return nb


@njit(cache=True, inline="always")
def _scan_annulus(
    Pc, p, px, py, cxp, cyp, mp, rho, cell_ptr, cell_pts, gx, gy, consts, ftab, dmin, br, bd, bs, nb
):  # type: ignore[no-untyped-def]
    # the cells of the rings mp + 1 .. rho around the cell (cxp, cyp), clipped to the grid
    # (mp = -1: the whole block), through _scan_cells: per column one run of cells, or the
    # two runs below and above the inner block's rows; returns nb
    ya = max(cyp - rho, 0)
    yb = min(cyp + rho, gy - 1)
    ia = max(cyp - mp, 0)
    ib = min(cyp + mp, gy - 1)
    for col in range(max(cxp - rho, 0), min(cxp + rho, gx - 1) + 1):
        split = mp >= 0 and abs(col - cxp) <= mp
        base = col * gy
        for part in range(2 if split else 1):
            if not split:
                a, b = ya, yb + 1
            elif part == 0:
                a, b = ya, ia
            else:
                a, b = ib + 1, yb + 1
            nb = _scan_cells(
                Pc,
                p,
                px,
                py,
                cell_ptr[base + a],
                cell_ptr[base + b],
                cell_pts,
                consts,
                ftab,
                dmin,
                br,
                bd,
                bs,
                nb,
            )
    return nb


@njit(cache=True, inline="always")
def _ring_gap(px, py, cxp, cyp, rho, gx, gy, lox, loy, h):  # type: ignore[no-untyped-def]
    # a lower bound on the float distance (as _scan_cells computes it) from (px, py) to
    # every point in a cell outside the block of rho rings: the nearest of the four lines
    # bounding the block (a side at the grid's border has no cells beyond; inf when the
    # block is the whole grid).  A point of column c has (x - lo) / h >= c up to the
    # rounding of the grid's floor division (relative ~10^-16), far inside the slack
    # 10^-9 (|c h| + |p - lo|) and the relative 10^-7 (which also covers the distance's
    # own rounding)
    ux = float(px) - lox
    uy = float(py) - loy
    g = np.inf
    if cxp + rho + 1 <= gx - 1:
        c = (cxp + rho + 1) * h
        g = min(g, (c - ux) - 1e-9 * (abs(c) + abs(ux)))
    if cxp - rho - 1 >= 0:
        c = (cxp - rho) * h
        g = min(g, (ux - c) - 1e-9 * (abs(c) + abs(ux)))
    if cyp + rho + 1 <= gy - 1:
        c = (cyp + rho + 1) * h
        g = min(g, (c - uy) - 1e-9 * (abs(c) + abs(uy)))
    if cyp - rho - 1 >= 0:
        c = (cyp - rho) * h
        g = min(g, (uy - c) - 1e-9 * (abs(c) + abs(uy)))
    return g * (1 - 1e-7)


@njit(cache=True, inline="always")
def _open_sector(dmin, lo_, lf, ro_, rf, thr, s0):  # type: ignore[no-untyped-def]
    # a sector whose bound (as _bounds_row computes it) is >= thr, searched from s0 on
    # (the one that was open at the previous test, usually still open), or -1 when every
    # bound is below thr; each side stops at its first product below thr
    for j in range(64):
        s = (s0 + j) & 63
        ok = False
        for q in range(lo_.shape[0]):
            if dmin[(4 * s + lo_[q]) & 255] * lf[q] < thr:
                ok = True
                break
        if not ok:
            return s
        ok = False
        for q in range(ro_.shape[0]):
            if dmin[(4 * s - 1 - ro_[q]) & 255] * rf[q] < thr:
                ok = True
                break
        if not ok:
            return s
    return -1


@njit(cache=True, inline="always")
def _bounds_row(Bi, dmin, lo_, lf, ro_, rf):  # type: ignore[no-untyped-def]
    # the sector bounds of diamond_bounds (the same products, mins and max) into Bi;
    # returns their maximum (the bins mod 256 by a mask: a modulo by the array's length
    # made the 64 x 46 products four times slower)
    bmax = 0.0
    for s in range(64):
        bl = np.inf
        for q in range(lo_.shape[0]):
            bl = min(bl, dmin[(4 * s + lo_[q]) & 255] * lf[q])
        bw = np.inf
        for q in range(ro_.shape[0]):
            bw = min(bw, dmin[(4 * s - 1 - ro_[q]) & 255] * rf[q])
        v = max(bl, bw)
        Bi[s] = v
        bmax = max(bmax, v)
    return bmax


@njit(cache=True)
def _hull_dist(px, py, hxy, hn):  # type: ignore[no-untyped-def]
    # candidates._hull_distance for one point (the same float formula)
    out = np.inf
    for i in range(hxy.shape[1]):
        num = hn[0, i] * float(hxy[0, i] - px) + hn[1, i] * float(hxy[1, i] - py)
        v = max(num, 0.0) / hn[2, i]
        if v < out:
            out = v
    return out


@njit(cache=True)
def diamond_scan(P, Pc, pts, levels, cell_ptr, cell_pts, cx, cy, gx, gy, consts, ftab, left, right, hxy, hn):  # type: ignore[no-untyped-def]
    """Sector bounds and directed survivors in one pass over the block, ring by ring.

    For each point the cells around its cell are scanned block by block, then ring by ring
    (Chebyshev rings of cells, nearest first, a coarse form of the distance-ordered search
    of the C++ solver of Haas):
    per-bin nearest killers as in :func:`diamond_bounds` (the bins found without
    ``atan2`` by :func:`_fast_bin`, which returns a bin only when the direction is ``2 *
    10^-9`` inside it, so the ``atan2`` formula gives the same bin; nearer a boundary that
    formula itself runs), and every point with its distance and survivor sectors in a
    buffer.

    *Early stop.*  The first level's block is scanned at once (for uniform points its
    bounds close at ring 5 or 6, and a test after ring 4 or 5 cost more than it saved);
    after each ring ``rho`` of a later level (inside the block of ``m = levels[t]``,
    ``t >= 1``) let ``R`` be a lower bound on the distance of every unscanned point
    (:func:`_ring_gap`).  When every sector bound is below ``R`` and the largest, widened by
    the survivor test's ``(1 + rel)``, is too, the point stops: an unscanned point can only
    lower a bin's nearest killer to a distance ``>= R``, and its products with the factors
    ``>= 1`` of the tables (``g >= 1`` on ``[0, alpha]``) are ``>= R`` too, so no minimum,
    hence no bound, changes -- the bounds are bit for bit those of the whole level-``m``
    block -- and every survivor (distance at most the widened largest bound ``< R``) has
    been scanned.  If moreover the largest bound is below ``m h (1 - 10^-7)`` the point is
    *done* exactly as the block scan would have decided.

    At the level's block (``rho = m``): when all sector bounds are below the block radius
    ``m h (1 - 10^-7)`` the point is *done*: its directed survivors (the test of
    :func:`diamond_survivors`; all of them lie within the bound, so in the block) come
    from the buffer.  Otherwise, when the point is at least ``m h (1 + 10^-5)`` from the
    hull boundary (the caller needs ``(1 + 10^-6)`` to send it to the next level), the
    rings go on to the next level's block and the tests repeat; else the point stops with
    the bounds of its block for the caller's hull-extent step.  Returns ``(B, lev, done,
    survivors, rings)``: the bounds of the block of level ``lev`` (an index into
    ``levels``) where each point stopped, the done mask, the ``(K, 2)`` directed
    survivors of the done points in point order and the rings scanned per point (the
    survivors' order within a point differs from the column order of
    :func:`diamond_survivors`; the set is the same).  ``consts`` is ``(2 pi, w_bin,
    margin, w_sector, rel, h, lo_x, lo_y)`` (``lo`` the grid's origin), ``left``/``right``
    the factor tables of :func:`diamond_bounds`, ``hxy`` the ``(2, h)`` hull vertices and
    ``hn`` the rows ``(nx, ny, |n|)`` of the outward edge normals
    (:func:`formulations.mwt.candidates._hull_distance`).
    """
    rel, h, lox, loy = consts[4], consts[5], consts[6], consts[7]
    S = 64
    nbins = 256
    F = pts.shape[0]
    B = np.empty((F, S))
    lev = np.zeros(F, dtype=np.int64)
    done = np.zeros(F, dtype=np.bool_)
    rings = np.zeros(F, dtype=np.int32)
    cap = 16 * F + 16
    out = np.empty((cap, 2), dtype=np.int64)
    k = 0
    dmin = np.empty(nbins)
    nl = left.shape[0]
    nr = right.shape[0]
    lo_ = np.empty(nl, dtype=np.int64)
    lf = np.empty(nl)
    ro_ = np.empty(nr, dtype=np.int64)
    rf = np.empty(nr)
    for q in range(nl):
        lo_[q] = int(left[q, 0])
        lf[q] = left[q, 1]
    for q in range(nr):
        ro_[q] = int(right[q, 0])
        rf[q] = right[q, 1]
    bcap = 512
    br = np.empty(bcap, dtype=np.int64)
    bd = np.empty(bcap)
    bs = np.empty(bcap, dtype=np.int64)
    for i in range(F):
        p = pts[i]
        px = P[p, 0]
        py = P[p, 1]
        cxp = cx[p]
        cyp = cy[p]
        dmin[:] = np.inf
        nb = 0
        t = 0
        rho = -1  # rings already scanned
        sopen = 0  # the sector found open at the last early-stop test
        fin = False
        bmax = 0.0
        while True:
            m = levels[t]
            radius = (m * h) * (1 - 1e-7)
            # room in the buffer for the whole block of this level
            need = nb
            ya = max(cyp - m, 0)
            yb = min(cyp + m, gy - 1)
            for col in range(max(cxp - m, 0), min(cxp + m, gx - 1) + 1):
                need += cell_ptr[col * gy + yb + 1] - cell_ptr[col * gy + ya]
            if need > bcap:
                bcap = max(need, 2 * bcap)
                br2 = np.empty(bcap, dtype=np.int64)
                bd2 = np.empty(bcap)
                bs2 = np.empty(bcap, dtype=np.int64)
                br2[:nb] = br[:nb]
                bd2[:nb] = bd[:nb]
                bs2[:nb] = bs[:nb]
                br, bd, bs = br2, bd2, bs2
            while rho < m:
                # the first level's block at once, then ring by ring
                nxt = m if t == 0 else rho + 1
                nb = _scan_annulus(
                    Pc,
                    p,
                    px,
                    py,
                    cxp,
                    cyp,
                    rho,
                    nxt,
                    cell_ptr,
                    cell_pts,
                    gx,
                    gy,
                    consts,
                    ftab,
                    dmin,
                    br,
                    bd,
                    bs,
                    nb,
                )
                rho = nxt
                if rho < m:
                    R = _ring_gap(px, py, cxp, cyp, rho, gx, gy, lox, loy, h)
                    sopen = _open_sector(dmin, lo_, lf, ro_, rf, min(R * (1 - 1e-12), radius), sopen)
                    if sopen < 0:
                        sopen = 0
                        bmax = _bounds_row(B[i], dmin, lo_, lf, ro_, rf)
                        if bmax * (1 + rel) < R and bmax < radius:
                            fin = True
                            break
            if fin:
                break
            bmax = _bounds_row(B[i], dmin, lo_, lf, ro_, rf)
            if bmax < radius:
                fin = True
                break
            if t + 1 < levels.shape[0] and _hull_dist(px, py, hxy, hn) >= (m * h) * (1 + 1e-5):
                t += 1
            else:
                break
        lev[i] = t
        rings[i] = rho
        if not fin:
            continue
        done[i] = True
        bmax *= 1 + rel
        for e in range(nb):
            d = bd[e]
            if d > bmax:
                continue
            sa = bs[e] >> 6
            sb = bs[e] & 63
            if d <= max(B[i, sa], B[i, sb]) * (1 + rel):
                if k >= out.shape[0]:
                    out = _grow2(out, k + 1)
                out[k, 0] = p
                out[k, 1] = br[e]
                k += 1
    return B, lev, done, out[:k], rings


@njit(cache=True, parallel=True)
def diamond_scan_parallel(
    P, Pc, pts, levels, cell_ptr, cell_pts, cx, cy, gx, gy, consts, ftab, left, right, hxy, hn
):  # type: ignore[no-untyped-def]
    """:func:`diamond_scan` over blocks of points in parallel (numba ``prange``): the same
    per-point operations, the blocks' survivors concatenated in block order, so the
    result equals the serial one for every number of threads."""
    F = pts.shape[0]
    nblk = (F + _BLOCK - 1) // _BLOCK
    B = np.empty((F, 64))
    lev = np.zeros(F, dtype=np.int64)
    done = np.zeros(F, dtype=np.bool_)
    rings = np.zeros(F, dtype=np.int32)
    counts = np.zeros(nblk + 1, dtype=np.int64)
    parts = [np.empty((0, 2), dtype=np.int64)] * nblk
    for bi in prange(nblk):
        lo = bi * _BLOCK
        hi = min(F, lo + _BLOCK)
        b, lv, dn, r, rg = diamond_scan(
            P, Pc, pts[lo:hi], levels, cell_ptr, cell_pts, cx, cy, gx, gy, consts, ftab, left, right, hxy, hn
        )
        B[lo:hi] = b
        lev[lo:hi] = lv
        done[lo:hi] = dn
        rings[lo:hi] = rg
        parts[bi] = r
        counts[bi + 1] = r.shape[0]
    for i in range(nblk):
        counts[i + 1] += counts[i]
    out = np.empty((counts[nblk], 2), dtype=np.int64)
    for bi in prange(nblk):
        out[counts[bi] : counts[bi + 1]] = parts[bi]
    return B, lev, done, out, rings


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
    their own end of each edge."""
    m = edges.shape[0]
    ptr = np.zeros(n + 1, dtype=np.int64)
    for e in range(m):
        ptr[edges[e, 0] + 1] += 1
        ptr[edges[e, 1] + 1] += 1
    for i in range(n):
        ptr[i + 1] += ptr[i]
    eid = np.empty(2 * m, dtype=np.int32)  # the caller keeps m < 2^31
    fill = ptr[:-1].copy()
    for e in range(m):
        a = edges[e, 0]
        b = edges[e, 1]
        eid[fill[a]] = e
        fill[a] += 1
        eid[fill[b]] = e
        fill[b] += 1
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
def mutual_pairs(src, dst, n):  # type: ignore[no-untyped-def]
    """The pairs ``p < r`` with both ``p -> r`` and ``r -> p`` among the directed pairs
    ``(src, dst)``, as ``(m, 2)`` rows in lexicographic order (the edges that survive the
    sector filter from both ends) with their keys ``p n + r``, and ``True``; or empty
    arrays and ``False`` when some directed pair occurs twice (the caller then counts occurrences by sorting keys).  The
    directed pairs go into a CSR by source, each row sorted (in parallel), and ``p`` is
    looked up in the row of ``r`` by bisection; the output is counted, then filled, per
    block of rows, so it does not depend on the number of threads."""
    N = src.shape[0]
    ptr = np.zeros(n + 1, dtype=np.int64)
    col = np.empty(N, dtype=np.int32)
    csr_fill(src, dst, ptr, col)
    nblk = (n + 1023) // 1024
    dup = np.zeros(nblk, dtype=np.bool_)
    cnt = np.zeros(nblk + 1, dtype=np.int64)
    for bi in prange(nblk):
        lo = bi * 1024
        hi = min(n, lo + 1024)
        for u in range(lo, hi):
            a0 = ptr[u]
            a1 = ptr[u + 1]
            for j in range(a0 + 1, a1):  # insertion sort of the row
                v = col[j]
                x = j
                while x > a0 and col[x - 1] > v:
                    col[x] = col[x - 1]
                    x -= 1
                col[x] = v
            for j in range(a0 + 1, a1):
                if col[j] == col[j - 1]:
                    dup[bi] = True
    for bi in range(nblk):
        if dup[bi]:
            return np.empty((0, 2), dtype=np.int64), np.empty(0, dtype=np.int64), False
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
    out = np.empty((cnt[nblk], 2), dtype=np.int64)
    keys = np.empty(cnt[nblk], dtype=np.int64)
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
                    keys[c] = u * n + r
                    c += 1
    return out, keys, True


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
