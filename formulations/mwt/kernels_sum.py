"""Exact sums of float64 arrays, compiled: the certified weight enclosure of the MWT.

:func:`formulations.mwt.solver.weight_interval` encloses the total length of a
triangulation's edges by ``fsum`` of the lower and of the upper ends of the edges' length
intervals (each end the correctly rounded ``sqrt`` moved two units in the last place
outward), each sum correctly rounded and then moved one unit outward.  At 10^6 points
that is 3 * 10^6 edges: ``math.fsum`` over a Python list of each array cost about 0.4 s
of CPU per end.  :func:`exact_sums` computes both exact sums in one parallel pass: a
double is ``m 2^(s - 1074)`` with an integer ``|m| < 2^53`` and ``0 <= s < 2046``, so
``m 2^(s mod 32)`` is split into three 32-bit digits added to int64 bins of weight
``2^(32 q - 1074)``, ``q = s // 32``; each term adds less than ``2^33`` to a bin, so
fewer than ``2^29`` terms cannot overflow it.  The caller turns the bins into the exact sum (a Python integer
over ``2^1074``) and rounds it correctly (:func:`rounded_sum`), which is what ``math.fsum``
returns: the enclosure is the same to the bit.

>>> import math
>>> import numpy as np
>>> x = np.array([0.1, 1e16, 0.3, -1e16, 2.5e-300])
>>> rounded_sum(*exact_sums(x, 0)) == math.fsum(x.tolist())
True
"""

from __future__ import annotations

import math

import numpy as np

from formulations.mwt.numba_support import njit, prange

__all__ = ["exact_sums", "interval_sums", "rounded_sum"]

_BINS = 2046 // 32 + 3
_BLOCK = 1 << 16
_SHIFT = 1074
_MAX_TERMS = 1 << 29


@njit(cache=True, inline="always")
def _add(bins, x, buf, ibuf):  # type: ignore[no-untyped-def]
    if x == 0.0:
        return
    buf[0] = x
    bits = ibuf[0]  # the IEEE bits of x (buf and ibuf share their memory)
    neg = bits < 0
    e = (bits >> 52) & 0x7FF
    m = bits & 0xFFFFFFFFFFFFF
    if e > 0:
        m |= 1 << 52
    s = max(e, 1) - 1
    q = s >> 5
    t = s & 31
    d0 = (m & 0xFFFFFFFF) << t  # < 2^63
    d1 = (m >> 32) << t  # < 2^52
    lo = d0 & 0xFFFFFFFF
    mid = (d0 >> 32) + (d1 & 0xFFFFFFFF)
    hi = d1 >> 32
    if neg:
        bins[q] -= lo
        bins[q + 1] -= mid
        bins[q + 2] -= hi
    else:
        bins[q] += lo
        bins[q + 1] += mid
        bins[q + 2] += hi


@njit(cache=True, parallel=True)
def exact_sums(x, mode):  # type: ignore[no-untyped-def]
    """Bins (see the module) of the exact sum of the finite doubles ``x``: one row for
    ``mode = 0``; for ``mode = 2`` two rows, the sums of ``x`` moved two units in the last
    place toward 0 and toward +inf (the length intervals of
    :func:`formulations.mwt.solver.weight_interval`), elementwise as ``np.nextafter``."""
    n = x.shape[0]
    rows = 1 if mode == 0 else 2
    nblk = (n + _BLOCK - 1) // _BLOCK
    part = np.zeros((nblk, rows, _BINS), dtype=np.int64)
    for b in prange(nblk):
        buf = np.empty(1, dtype=np.float64)
        ibuf = buf.view(np.int64)
        for i in range(b * _BLOCK, min(n, (b + 1) * _BLOCK)):
            v = x[i]
            if mode == 0:
                _add(part[b, 0], v, buf, ibuf)
            else:
                _add(part[b, 0], np.nextafter(np.nextafter(v, 0.0), 0.0), buf, ibuf)
                _add(part[b, 1], np.nextafter(np.nextafter(v, np.inf), np.inf), buf, ibuf)
    out = np.zeros((rows, _BINS), dtype=np.int64)
    for b in range(nblk):  # block order: the same bins for every number of threads
        out += part[b]
    return out, n


def rounded_sum(bins: np.ndarray, n: int) -> float:
    """The exact sum held by one row of bins (or the first row), correctly rounded to the
    nearest double, ties to even (as ``math.fsum``); ``n`` is the number of terms."""
    if n >= _MAX_TERMS:
        raise ValueError("exact_sums supports fewer than 2^29 terms")
    row = np.asarray(bins)
    if row.ndim == 2:
        row = row[0]
    total = 0
    for q in range(row.shape[0] - 1, -1, -1):
        total = (total << 32) + int(row[q])
    return total / (1 << _SHIFT)  # int / int is correctly rounded in Python


def interval_sums(r: np.ndarray) -> tuple[float, float]:
    """``(fsum(lo), fsum(hi))`` for ``lo``, ``hi`` the values of ``r`` moved two units in
    the last place toward 0 and toward +inf, without Python lists (compiled, parallel).

    >>> import math
    >>> r = np.sqrt(np.arange(1, 1000, dtype=float))
    >>> lo = np.nextafter(np.nextafter(r, 0), 0)
    >>> interval_sums(r) == (math.fsum(lo.tolist()), math.fsum(np.nextafter(np.nextafter(r, np.inf), np.inf).tolist()))
    True
    """
    r = np.ascontiguousarray(r, dtype=np.float64)
    if r.size >= _MAX_TERMS or not np.isfinite(r).all() or float(np.abs(r).max(initial=0.0)) > 1e300:
        # outside the bins' guarantee (an upper end could round to inf)
        lo = np.nextafter(np.nextafter(r, 0), 0)
        hi = np.nextafter(np.nextafter(r, np.inf), np.inf)
        return math.fsum(lo.tolist()), math.fsum(hi.tolist())
    bins, n = exact_sums(r, 2)
    return rounded_sum(bins[0], n), rounded_sum(bins[1], n)
