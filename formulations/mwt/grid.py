"""A uniform bucket grid over the points, with vectorized box queries.

The grid replaces k-nearest-neighbour queries (a KD-tree with ``k = 100`` is far too slow
for ``10^6`` points in Python) by cell blocks: all points in the cells meeting a box.  A
block of ``m`` rings of cells around the cell of ``p`` contains every point at distance
``< m h`` from ``p`` (``h`` the cell side), which is what the completeness arguments of
:mod:`formulations.mwt.candidates` and :mod:`formulations.mwt.skeleton` need.

Examples
--------
>>> import numpy as np
>>> P = np.array([[0, 0], [10, 0], [10, 10], [0, 10], [5, 5]])
>>> G = Grid(P, per_cell=1.0)
>>> q, pts = G.box_points(np.array([4]), np.array([4]), np.array([6]), np.array([6]))
>>> 4 in pts.tolist(), q.tolist() == [0] * len(pts)
(True, True)
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["Grid", "ragged_arange", "spatial_order", "stable_argsort", "unique_ints"]


def ragged_arange(counts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(row, offset)`` for rows ``i`` repeated ``counts[i]`` times with offsets ``0..counts[i]-1``."""
    counts = np.asarray(counts, dtype=np.int64)
    total = int(counts.sum())
    row = np.repeat(np.arange(counts.size), counts)
    if total == 0:
        return row, np.zeros(0, dtype=np.int64)
    start = np.cumsum(counts) - counts
    off = np.arange(total, dtype=np.int64) - np.repeat(start, counts)
    return row, off


def unique_ints(keys: np.ndarray) -> np.ndarray:
    """The sorted distinct values of an integer array, by one sort (``np.unique`` of
    numpy 2 hashes integers first: about 10x slower on the edge keys ``i * n + j`` of
    10^6 points, 8.6 s against 0.8 s for 6 * 10^6 keys).

    >>> unique_ints(np.array([5, 1, 5, 3, 1])).tolist()
    [1, 3, 5]
    """
    s = np.sort(np.asarray(keys).ravel())
    if s.size < 2:
        return s
    keep = np.empty(s.size, dtype=bool)
    keep[0] = True
    np.not_equal(s[1:], s[:-1], out=keep[1:])
    return s[keep]


def spatial_order(P: np.ndarray) -> np.ndarray:
    """A permutation listing the points along a Z-order (Morton) curve of ~1-point cells.

    Renumbering the points by it makes nearby points have nearby indices, so the ragged
    per-point and per-edge loops of the MWT pipeline touch memory locally (at ``10^6``
    points the arrays are far larger than the caches).  Any order gives the same MWT.

    >>> spatial_order(np.array([[9, 9], [0, 0], [9, 0], [0, 9]])).tolist()
    [1, 3, 2, 0]
    """
    Pf = np.asarray(P, dtype=float)
    n = Pf.shape[0]
    if n < 2:
        return np.arange(n)
    lo = Pf.min(axis=0)
    span = np.maximum(Pf.max(axis=0) - lo, 1.0)
    k = max(1, min(20, math.ceil(math.log2(max(n, 2)) / 2)))
    c = np.clip(((Pf - lo) / span * (2**k)).astype(np.int64), 0, 2**k - 1)
    code = (_spread_bits(c[:, 0]) << 1) | _spread_bits(c[:, 1])
    return stable_argsort(code, 4**k)


def _spread_bits(v: np.ndarray) -> np.ndarray:
    """Bit ``b`` of each entry (``< 2^20``) moved to bit ``2 b`` (the Morton interleave).

    >>> _spread_bits(np.array([0b1011])).tolist() == [0b1000101]
    True
    """
    v = v & 0xFFFFF
    v = (v | (v << 16)) & 0x0000FFFF0000FFFF
    v = (v | (v << 8)) & 0x00FF00FF00FF00FF
    v = (v | (v << 4)) & 0x0F0F0F0F0F0F0F0F
    v = (v | (v << 2)) & 0x3333333333333333
    return (v | (v << 1)) & 0x5555555555555555


_COUNTING_SORT_MIN = 1 << 15
"""From this many keys on, :func:`stable_argsort` is the compiled counting sort."""


def stable_argsort(keys: np.ndarray, K: int) -> np.ndarray:
    """``np.argsort(keys, kind="stable")`` for int64 keys in ``[0, K)``: the compiled
    counting sort :func:`formulations.mwt.numba_support.csr_fill` when numba runs and
    ``K`` is at most a few times the number of keys, else numpy's sort.

    >>> stable_argsort(np.array([2, 0, 2, 1, 0]), 3).tolist()
    [1, 4, 3, 0, 2]
    """
    ptr = _counting_sort(keys, K)
    if ptr is None:
        return np.argsort(keys, kind="stable")
    return ptr[1]


def _counting_sort(keys: np.ndarray, K: int) -> tuple[np.ndarray, np.ndarray] | None:
    """``(ptr, order)`` of the stable counting sort of ``keys`` in ``[0, K)`` (the CSR of
    the items by key), or ``None`` where numpy is the better (or the only) choice."""
    from formulations.mwt import kernels

    n = keys.shape[0]
    if n < _COUNTING_SORT_MIN or 4 * n + 1024 < K or not kernels.enabled():
        return None
    from formulations.mwt.numba_support import csr_fill

    ptr = np.zeros(K + 1, dtype=np.int64)
    out = np.empty(n, dtype=np.int64)
    csr_fill(np.ascontiguousarray(keys, dtype=np.int64), np.empty(0, dtype=np.int64), ptr, out)
    return ptr, out


class Grid:
    """Bucket grid with about ``per_cell`` points per cell (for uniform inputs).

    Parameters
    ----------
    P : (n, 2) integer (or float) coordinates
    per_cell : float
        Target mean number of points per cell.
    """

    def __init__(self, P: np.ndarray, per_cell: float = 1.0) -> None:
        Pf = np.asarray(P, dtype=float)
        n = Pf.shape[0]
        self.lo = Pf.min(axis=0)
        span = np.maximum(Pf.max(axis=0) - self.lo, 1.0)
        h = math.sqrt(float(span[0]) * float(span[1]) * per_cell / max(n, 1))
        h = max(h, float(span.max()) / 4096.0, 1e-300)
        self.h = h
        self.gx = int(span[0] // h) + 1
        self.gy = int(span[1] // h) + 1
        cx, cy = self.cell_xy(Pf)
        cell = cx * self.gy + cy
        got = _counting_sort(cell, self.gx * self.gy)
        if got is None:
            self.cell_pts = np.argsort(cell, kind="stable").astype(np.intp)
            counts = np.bincount(cell, minlength=self.gx * self.gy)
            self.cell_ptr = np.zeros(self.gx * self.gy + 1, dtype=np.int64)
            np.cumsum(counts, out=self.cell_ptr[1:])
        else:
            self.cell_ptr, self.cell_pts = got
            counts = np.diff(self.cell_ptr)
        self.cx, self.cy = cx, cy
        self.max_count = int(counts.max()) if counts.size else 0

    def cell_xy(self, X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Cell coordinates (clipped to the grid) of the float points ``X``."""
        cx = np.clip(((X[:, 0] - self.lo[0]) // self.h).astype(np.int64), 0, self.gx - 1)
        cy = np.clip(((X[:, 1] - self.lo[1]) // self.h).astype(np.int64), 0, self.gy - 1)
        return cx, cy

    def block_points(self, pts: np.ndarray, m: int | np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Points in the ``(2m+1)^2`` cells around each point's cell: ``(query, point)`` pairs.

        Every point at Euclidean distance ``< m h`` from ``P[pts[i]]`` is reported for ``i``.
        """
        mm = np.broadcast_to(np.asarray(m, dtype=np.int64), pts.shape)
        x0 = np.maximum(self.cx[pts] - mm, 0)
        x1 = np.minimum(self.cx[pts] + mm, self.gx - 1)
        y0 = np.maximum(self.cy[pts] - mm, 0)
        y1 = np.minimum(self.cy[pts] + mm, self.gy - 1)
        return self._cells(x0, x1, y0, y1)

    def box_points(
        self, xmin: np.ndarray, ymin: np.ndarray, xmax: np.ndarray, ymax: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """Points in the cells meeting each float box ``[xmin, xmax] x [ymin, ymax]``.

        Every point inside a box is reported for it (the boxes are widened by a relative
        ``10^-9`` of the cell size against rounding).
        """
        e = self.h * 1e-9
        lo = np.stack([xmin - e, ymin - e], axis=1)
        hi = np.stack([xmax + e, ymax + e], axis=1)
        x0, y0 = self.cell_xy(lo)
        x1, y1 = self.cell_xy(hi)
        return self._cells(x0, x1, y0, y1)

    def _cells(
        self, x0: np.ndarray, x1: np.ndarray, y0: np.ndarray, y1: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        wx = x1 - x0 + 1
        q, off = ragged_arange(wx)  # one contiguous run of cells per grid column
        col = x0[q] + off
        a = self.cell_ptr[col * self.gy + y0[q]]
        b = self.cell_ptr[col * self.gy + y1[q] + 1]
        r, o2 = ragged_arange(b - a)
        return q[r], self.cell_pts[a[r] + o2]
