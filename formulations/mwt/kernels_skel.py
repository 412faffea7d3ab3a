"""The closure's rules on both cores: the serial kernels of :mod:`formulations.mwt.kernels`
(beta-skeleton, static YXY records, crossings of the edges through a common triangle)
applied to contiguous blocks of their items in parallel, and the exact re-check of the
mutual nearest neighbours.

Each block runs the unchanged serial kernel on its slice of the items and writes only
its slice of the result (the crossing marks are monotone: a mark is only ever set to
``True``, and a pair is skipped only when both marks are set already, so the marked set
is the serial one in every interleaving); hence every result is the serial one for every
number of threads (tested in ``tests/test_mwt_faces_parallel.py``).  Exactness as in
:mod:`formulations.mwt.kernels`.

>>> import numpy as np
>>> blocks(10, 4).tolist()
[0, 2, 5, 7, 10]
"""

from __future__ import annotations

import math

import numpy as np

from formulations.mwt.kernels import beta_skeleton, crossed_in_triangles, yxy_records
from formulations.mwt.numba_support import _sqd, njit, prange

__all__ = [
    "INDEPENDENCE",
    "LIVE_CROSSINGS",
    "YXY_BLOCKED",
    "beta_skeleton_par",
    "blocks",
    "crossed_in_triangles_par",
    "mnn_confirm",
    "records_mark",
    "yxy_records_par",
]

INDEPENDENCE, YXY_BLOCKED, LIVE_CROSSINGS = 0, 1, 2
"""The modes of :func:`records_mark`."""

BLOCKS = 64
"""Blocks of items per parallel call (the result does not depend on it)."""


@njit(cache=True)
def blocks(m, nb):  # type: ignore[no-untyped-def]
    """The ``nb + 1`` bounds of ``nb`` contiguous blocks of ``range(m)``."""
    b = np.empty(nb + 1, dtype=np.int64)
    for i in range(nb + 1):
        b[i] = i * m // nb
    return b


@njit(cache=True, parallel=True)
def beta_skeleton_par(P, Pc, E, lo, h, gx, gy, cell_ptr, cell_pts, s_num, s_den, beta):  # type: ignore[no-untyped-def]
    """:func:`formulations.mwt.kernels.beta_skeleton` on blocks of the edges in parallel."""
    m = E.shape[0]
    res = np.ones(m, dtype=np.bool_)
    bd = blocks(m, BLOCKS)
    for b in prange(BLOCKS):
        a0, a1 = bd[b], bd[b + 1]
        if a1 > a0:
            res[a0:a1] = beta_skeleton(P, Pc, E[a0:a1], lo, h, gx, gy, cell_ptr, cell_pts, s_num, s_den, beta)
    return res


@njit(cache=True, parallel=True)
def yxy_records_par(P, edges, sqlen, cseg, cg):  # type: ignore[no-untyped-def]
    """:func:`formulations.mwt.kernels.yxy_records` on blocks of the records in parallel."""
    k = cseg.shape[0]
    ok = np.empty(k, dtype=np.bool_)
    bd = blocks(k, BLOCKS)
    for b in prange(BLOCKS):
        a0, a1 = bd[b], bd[b + 1]
        if a1 > a0:
            ok[a0:a1] = yxy_records(P, edges, sqlen, cseg[a0:a1], cg[a0:a1])
    return ok


@njit(cache=True, parallel=True)
def crossed_in_triangles_par(P, edges, alive, is_dt, tt_ptr, tt_seg, crossed):  # type: ignore[no-untyped-def]
    """:func:`formulations.mwt.kernels.crossed_in_triangles` on blocks of the triangles in
    parallel (the same marks: see the module docstring)."""
    T = tt_ptr.shape[0] - 1
    bd = blocks(T, BLOCKS)
    for b in prange(BLOCKS):
        a0, a1 = bd[b], bd[b + 1]
        if a1 > a0:
            crossed_in_triangles(P, edges, alive, is_dt, tt_ptr[a0 : a1 + 1], tt_seg, crossed)


@njit(cache=True, parallel=True)
def records_mark(mode, cseg, cg, alive, fixed_in, yxy_ok, mark):  # type: ignore[no-untyped-def]
    """One pass over the crossing records ``(cseg[i], cg[i])`` (a candidate edge and the
    Delaunay candidate it crosses), in parallel, setting marks (only to ``True``, so the
    marks do not depend on the interleaving):

    - ``INDEPENDENCE``: ``mark[cseg[i]]`` if ``cseg[i]`` is alive and ``cg[i]`` fixed in;
    - ``YXY_BLOCKED``: ``mark[cg[i]]`` if ``cseg[i]`` is alive and the record fails the
      static YXY test (``not yxy_ok[i]``);
    - ``LIVE_CROSSINGS``: both ``mark[cseg[i]]`` and ``mark[cg[i]]`` if both are alive.
    """
    for i in prange(cseg.shape[0]):
        a = cseg[i]
        if not alive[a]:
            continue
        g = cg[i]
        if mode == INDEPENDENCE:
            if fixed_in[g]:
                mark[a] = True
        elif mode == YXY_BLOCKED:
            if not yxy_ok[i]:
                mark[g] = True
        elif alive[g]:
            mark[a] = True
            mark[g] = True


@njit(cache=True, parallel=True)
def mnn_confirm(P, Pc, pairs, lo, h, gx, gy, cell_ptr, cell_pts):  # type: ignore[no-untyped-def]
    """For each proposed pair ``(p, q)`` of mutual nearest neighbours: ``True`` iff no
    third point ``z`` has ``|p z|^2 <= |p q|^2`` or ``|q z|^2 <= |p q|^2`` (exact int64),
    the candidates ``z`` from the grid cells of the box of radius ``|pq| (1 + 10^-9) + 1``
    around each end (the boxes of :func:`formulations.mwt.skeleton.mutual_nearest_neighbours`)."""
    k = pairs.shape[0]
    ok = np.ones(k, dtype=np.bool_)
    e = h * 1e-9
    for i in prange(k):
        p = pairs[i, 0]
        q = pairs[i, 1]
        L = _sqd(P, p, q)
        r = math.sqrt(float(L)) * (1 + 1e-9) + 1.0
        for end in range(2):
            a = p if end == 0 else q
            ax = float(P[a, 0])
            ay = float(P[a, 1])
            x0 = min(max(int((ax - r - e - lo[0]) // h), 0), gx - 1)
            x1 = min(max(int((ax + r + e - lo[0]) // h), 0), gx - 1)
            y0 = min(max(int((ay - r - e - lo[1]) // h), 0), gy - 1)
            y1 = min(max(int((ay + r + e - lo[1]) // h), 0), gy - 1)
            for col in range(x0, x1 + 1):
                for s in range(cell_ptr[col * gy + y0], cell_ptr[col * gy + y1 + 1]):
                    z = cell_pts[s]
                    if z == p or z == q:  # noqa: SIM109
                        continue
                    dx = Pc[s, 0] - P[a, 0]
                    dy = Pc[s, 1] - P[a, 1]
                    if dx * dx + dy * dy <= L:
                        ok[i] = False
                        break
                if not ok[i]:
                    break
            if not ok[i]:
                break
    return ok
