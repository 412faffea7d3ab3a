"""Numba kernels of the front dynamic program (:mod:`geometry.counting`).

A front is a sorted row of *front bits* (``2 * facet + side``) padded with a sentinel
(the largest value of the row dtype, ``uint16`` or ``int32``).  Counts are exact
unsigned integers of ``K`` 64-bit limbs (little-endian); every addition checks for
overflow, and the caller retries with more limbs if one occurs, so no count is ever
reduced modulo anything.

Layers of fronts live in hash tables: dense entries (``hashes``, ``keys``, ``counts``)
and an open-addressing index over them (linear probing).  Hashes stop at the sentinel,
so widening the rows (more sentinel columns) keeps every hash.

Examples
--------
>>> import numpy as np
>>> dst = np.array([2**64 - 1, 0], dtype=np.uint64)
>>> add_limbs(dst, np.array([1, 0], dtype=np.uint64)), [int(x) for x in dst]
(False, [0, 1])
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["add_limbs", "bareiss_determinants", "expand", "insert", "longest", "reindex", "row_hash"]

_FNV_OFFSET = np.uint64(0xCBF29CE484222325)
_FNV_PRIME = np.uint64(0x100000001B3)


@njit(cache=True, inline="always")
def add_limbs(dst: np.ndarray, src: np.ndarray) -> bool:
    """``dst += src`` on little-endian uint64 limbs; ``True`` if the sum overflowed."""
    carry = np.uint64(0)
    one = np.uint64(1)
    zero = np.uint64(0)
    for k in range(dst.shape[0]):
        a = dst[k]
        s = a + src[k]
        c1 = one if s < a else zero
        s2 = s + carry
        c2 = one if s2 < s else zero
        dst[k] = s2
        carry = c1 | c2
    return carry != zero


@njit(cache=True, inline="always")
def row_hash(row: np.ndarray, sent: int) -> np.uint64:
    """A nonzero 64-bit hash of the elements of ``row`` before the sentinel."""
    h = _FNV_OFFSET
    for t in range(row.shape[0]):
        e = row[t]
        if e == sent:
            break
        h = (h ^ np.uint64(e)) * _FNV_PRIME
    h ^= h >> np.uint64(31)
    h *= np.uint64(0x9E3779B97F4A7C15)
    h ^= h >> np.uint64(29)
    if h == np.uint64(0):
        h = np.uint64(1)
    return h


@njit(cache=True)
def insert(
    slots: np.ndarray,
    hashes: np.ndarray,
    keys: np.ndarray,
    counts: np.ndarray,
    size: int,
    rows: np.ndarray,
    rcounts: np.ndarray,
    sel: np.ndarray,
    start: int,
    sent: int,
) -> tuple[int, int, int]:
    """Add the rows ``sel[start:]`` (with their counts) to a table of ``size`` entries.

    The table is dense (``hashes``, ``keys``, ``counts``: one entry per front, in order of
    insertion) with an index of ``slots`` (entry + 1, ``0`` = empty; a power of two, linear
    probing).  Returns ``(size, next, status)``: status ``0`` when all rows are in, ``1``
    when the entries or the index are full (``next`` is the first row not inserted: grow
    and call again), ``-1`` when a count overflowed its limbs.
    """
    cap = slots.shape[0]
    mask = np.uint64(cap - 1)
    limit = min(keys.shape[0], (cap * 3) // 4)
    L = rows.shape[1]
    for q in range(start, sel.shape[0]):
        if size >= limit:
            return size, q, 1
        r = sel[q]
        row = rows[r]
        h = row_hash(row, sent)
        i = h & mask
        while True:
            e = slots[i]
            if e == 0:
                slots[i] = size + 1
                hashes[size] = h
                for t in range(L):
                    keys[size, t] = row[t]
                for k in range(counts.shape[1]):
                    counts[size, k] = rcounts[r, k]
                size += 1
                break
            e -= 1
            if hashes[e] == h:
                same = True
                for t in range(L):
                    if keys[e, t] != row[t]:
                        same = False
                        break
                    if row[t] == sent:
                        break
                if same:
                    if add_limbs(counts[e], rcounts[r]):
                        return size, q, -1
                    break
            i = (i + np.uint64(1)) & mask
    return size, sel.shape[0], 0


@njit(cache=True)
def reindex(slots: np.ndarray, hashes: np.ndarray, size: int) -> None:
    """Rebuild the index ``slots`` (all zero on entry) of the first ``size`` entries."""
    mask = np.uint64(slots.shape[0] - 1)
    for e in range(size):
        i = hashes[e] & mask
        while slots[i] != 0:
            i = (i + np.uint64(1)) & mask
        slots[i] = e + 1


@njit(cache=True)
def longest(keys: np.ndarray, size: int, sent: int) -> int:
    """The largest number of elements before the sentinel among the first ``size`` rows."""
    best = 0
    L = keys.shape[1]
    for r in range(size):
        n = 0
        while n < L and keys[r, n] != sent:
            n += 1
        if n > best:
            best = n
    return best


@njit(cache=True)
def expand(
    keys: np.ndarray,
    counts: np.ndarray,
    start: int,
    stop: int,
    cand_ptr: np.ndarray,
    cand_idx: np.ndarray,
    own_ptr: np.ndarray,
    own_bits: np.ndarray,
    bad: np.ndarray,
    vol_idx: np.ndarray,
    out_keys: np.ndarray,
    out_counts: np.ndarray,
    out_vol: np.ndarray,
    done: np.ndarray,
    sent: int,
) -> tuple[int, int, int]:
    """Children of the fronts ``keys[start:stop]``: ``(children, next row, status)``.

    For each front, the candidates of its smallest bit are the simplices on the uncovered
    side of that facet; a candidate is kept if it crosses no front facet improperly
    (``bad``: per simplex, a bitset over facets) and covers no front facet from the
    covered side.  Its child front drops the facets it closes and adds its other interior
    facets.  Children with an empty front (complete triangulations) are added to
    ``done``; the others go to ``out_*`` with their count and the index of the simplex's
    volume.  Status ``0``: all rows done; ``-1``: ``done`` overflowed; ``-2``: a child is
    longer than the rows (``next row`` is the first row not expanded, its children are not
    in the output).
    """
    L = keys.shape[1]
    K = counts.shape[1]
    n_out = 0
    st = np.zeros(64, dtype=np.int8)
    acc = np.zeros(K, dtype=np.uint64)
    for r in range(start, stop):
        row = keys[r]
        ln = 0
        while ln < L and row[ln] != sent:
            ln += 1
        b0 = row[0]
        row_start = n_out
        for k in range(K):
            acc[k] = 0
        for c in range(cand_ptr[b0], cand_ptr[b0 + 1]):
            j = cand_idx[c]
            o0 = own_ptr[j]
            nown = own_ptr[j + 1] - o0
            for k in range(nown):
                st[k] = 0
            ok = True
            for t in range(ln):
                f = row[t] >> 1
                if (bad[j, f >> 6] >> np.uint64(f & 63)) & np.uint64(1):
                    ok = False
                    break
            if not ok:
                continue
            # own bits against the row, both sorted: a facet covered from the same side is
            # a conflict, from the other side it closes (st = 1)
            t = 0
            for k in range(nown):
                o = own_bits[o0 + k]
                lo = o & ~1
                while t < ln and row[t] < lo:
                    t += 1
                tt = t
                while tt < ln and row[tt] <= (lo | 1):
                    if row[tt] == o:
                        ok = False
                    else:
                        st[k] = 1
                    tt += 1
                if not ok:
                    break
            if not ok:
                continue
            # merge the row (minus the closed facets) with the simplex's open facets
            i = 0
            k = 0
            p = 0
            while True:
                while i < ln:
                    e = row[i]
                    closing = False
                    for kk in range(nown):
                        if st[kk] == 1 and own_bits[o0 + kk] == (e ^ 1):
                            closing = True
                            break
                    if not closing:
                        break
                    i += 1
                while k < nown and st[k] == 1:
                    k += 1
                if i >= ln and k >= nown:
                    break
                if p >= L:
                    return row_start, r, -2
                if k >= nown or (i < ln and row[i] < own_bits[o0 + k]):
                    out_keys[n_out, p] = row[i]
                    i += 1
                else:
                    out_keys[n_out, p] = own_bits[o0 + k]
                    k += 1
                p += 1
            if p == 0:
                if add_limbs(acc, counts[r]):
                    return n_out, r, -1
                continue
            for t in range(p, L):
                out_keys[n_out, t] = sent
            for kk in range(K):
                out_counts[n_out, kk] = counts[r, kk]
            out_vol[n_out] = vol_idx[j]
            n_out += 1
        if add_limbs(done, acc):
            return n_out, r + 1, -1
    return n_out, stop, 0


@njit(cache=True)
def bareiss_determinants(M: np.ndarray) -> np.ndarray:
    """Exact determinants of int64 matrices ``M`` (``(m, d, d)``) by Bareiss' fraction-free
    elimination with row pivoting; the caller guarantees that no minor overflows
    (:func:`geometry.predicates._bareiss_fits`).  Used by
    :func:`geometry.predicates.determinants` for large batches in ``d >= 4``."""
    m, d, _ = M.shape
    out = np.zeros(m, dtype=np.int64)
    A = np.empty((d, d), dtype=np.int64)
    for r in range(m):
        for i in range(d):
            for j in range(d):
                A[i, j] = M[r, i, j]
        sign = 1
        prev = 1
        singular = False
        for k in range(d - 1):
            if A[k, k] == 0:
                p = -1
                for i in range(k + 1, d):
                    if A[i, k] != 0:
                        p = i
                        break
                if p < 0:
                    singular = True
                    break
                for j in range(d):
                    tmp = A[k, j]
                    A[k, j] = A[p, j]
                    A[p, j] = tmp
                sign = -sign
            piv = A[k, k]
            for i in range(k + 1, d):
                for j in range(k + 1, d):
                    A[i, j] = (A[i, j] * piv - A[i, k] * A[k, j]) // prev
            prev = piv
        if not singular:
            out[r] = sign * A[d - 1, d - 1]
    return out
