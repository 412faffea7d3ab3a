"""Numba kernels of the front dynamic program (:mod:`geometry.counting`).

A front is a sorted row of *front bits* (``2 * facet + side``) padded with a sentinel
(the largest value of the row dtype, ``uint16`` or ``int32``).  Counts are exact
unsigned integers of ``K`` 64-bit limbs (little-endian); every addition checks for
overflow, and the caller retries with more limbs if one occurs, so no count is ever
reduced modulo anything.

A layer of fronts lives in :data:`SHARDS` hash tables, chosen by the top bits of the row
hash: dense entries (``keys``, ``counts``) and an open-addressing index over them (linear
probing; a slot holds the upper half of the hash, so a probe reads a key only when the
hash halves agree).  Hashes stop at the sentinel, so widening the rows (more sentinel
columns) keeps every hash.  The fronts of a layer are expanded in parallel blocks and the
children inserted in parallel, one thread per shard (``numba.prange``; the number of
threads is numba's, ``NUMBA_NUM_THREADS``).

Examples
--------
>>> import numpy as np
>>> dst = np.array([2**64 - 1, 0], dtype=np.uint64)
>>> add_limbs(dst, np.array([1, 0], dtype=np.uint64)), [int(x) for x in dst]
(False, [0, 1])
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numba import njit, prange

__all__ = [
    "SHARDS",
    "add_limbs",
    "bareiss_determinants",
    "expand",
    "hash_rows",
    "insert",
    "longest",
    "reindex",
    "row_hash",
]

_SHARD_BITS = 4
SHARDS = 1 << _SHARD_BITS
"""Hash tables per layer (by the top bits of the row hash): inserted in parallel, grown and
freed one at a time."""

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


@njit(cache=True, inline="always")
def _probe_add(
    slots: np.ndarray,
    keys: np.ndarray,
    counts: np.ndarray,
    size: int,
    row: np.ndarray,
    rcount: np.ndarray,
    h: np.uint64,
    sent: int,
) -> tuple[int, bool]:
    """Add one row to a shard (room guaranteed): ``(size, overflow)``."""
    mask = np.uint64(slots.shape[0] - 1)
    tag = h >> np.uint64(32)
    i = h & mask
    L = keys.shape[1]
    while True:
        e = slots[i]
        if e == np.uint64(0):
            slots[i] = (tag << np.uint64(32)) | np.uint64(size + 1)
            for t in range(L):
                keys[size, t] = row[t]
            for k in range(counts.shape[1]):
                counts[size, k] = rcount[k]
            return size + 1, False
        if (e >> np.uint64(32)) == tag:
            x = np.int64(e & np.uint64(0xFFFFFFFF)) - 1
            same = True
            for t in range(L):
                if keys[x, t] != row[t]:
                    same = False
                    break
                if row[t] == sent:
                    break
            if same:
                return size, add_limbs(counts[x], rcount)
        i = (i + np.uint64(1)) & mask


@njit(cache=True, parallel=True)
def insert(
    slots_l: Any,
    keys_l: Any,
    counts_l: Any,
    sizes: np.ndarray,
    rows: np.ndarray,
    rcounts: np.ndarray,
    rhash: np.ndarray,
    rvol: np.ndarray,
    n_rows: np.ndarray,
    vol: int,
    progress: np.ndarray,
    status: np.ndarray,
    sent: int,
) -> None:
    """Add rows to a layer of ``S`` shards (one thread per shard at a time).

    ``rows`` holds ``len(n_rows)`` blocks of ``len(rows) // len(n_rows)`` rows, block ``b``
    filled up to ``n_rows[b]``; only the rows of volume index ``vol`` are taken, each into
    the shard of the top bits of its hash ``rhash`` (the rows are first bucketed by shard).
    Shard ``s`` is dense (``keys_l[s]``, ``counts_l[s]``: ``sizes[s]`` entries in order of
    insertion) with an index ``slots_l[s]`` (a power of two, linear probing; a slot holds
    the upper 32 bits of the hash and entry + 1, ``0`` = empty).  On return ``status[s]``
    is ``0`` when all rows of shard ``s`` are in, ``1`` when it is full (grow it and call
    again: ``progress[s]`` counts the rows of the shard already in), ``-1`` when a count
    overflowed its limbs.
    """
    S = sizes.shape[0]
    stride = rows.shape[0] // n_rows.shape[0]
    shift = np.uint64(64 - _SHARD_BITS)
    ptr = np.zeros(S + 1, dtype=np.int64)
    for b in range(n_rows.shape[0]):
        for q in range(b * stride, b * stride + n_rows[b]):
            if rvol[q] == vol:
                ptr[np.int64(rhash[q] >> shift) + 1] += 1
    for s in range(S):
        ptr[s + 1] += ptr[s]
    order = np.empty(ptr[S], dtype=np.int64)
    fill = ptr[:S].copy()
    for b in range(n_rows.shape[0]):
        for q in range(b * stride, b * stride + n_rows[b]):
            if rvol[q] == vol:
                sh = np.int64(rhash[q] >> shift)
                order[fill[sh]] = q
                fill[sh] += 1
    for s in prange(S):
        if status[s] == 0:
            continue
        slots = slots_l[s]
        keys = keys_l[s]
        counts = counts_l[s]
        size = sizes[s]
        limit = min(keys.shape[0], (slots.shape[0] * 3) // 4)
        st = 0
        a = ptr[s] + progress[s]
        while a < ptr[s + 1]:
            if size >= limit:
                st = 1
                break
            q = order[a]
            size, over = _probe_add(slots, keys, counts, size, rows[q], rcounts[q], rhash[q], sent)
            if over:
                st = -1
                break
            a += 1
        sizes[s] = size
        progress[s] = a - ptr[s]
        status[s] = st


@njit(cache=True)
def reindex(slots: np.ndarray, keys: np.ndarray, size: int, sent: int) -> None:
    """Rebuild the index ``slots`` (all zero on entry) of the first ``size`` entries."""
    mask = np.uint64(slots.shape[0] - 1)
    for e in range(size):
        h = row_hash(keys[e], sent)
        i = h & mask
        while slots[i] != np.uint64(0):
            i = (i + np.uint64(1)) & mask
        slots[i] = ((h >> np.uint64(32)) << np.uint64(32)) | np.uint64(e + 1)


@njit(cache=True, parallel=True)
def hash_rows(rows: np.ndarray, n: int, sent: int, out: np.ndarray) -> None:
    """``out[r] = row_hash(rows[r])`` for the first ``n`` rows."""
    for r in prange(n):
        out[r] = row_hash(rows[r], sent)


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
def _expand_rows(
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
    out_hash: np.ndarray,
    base: int,
    done: np.ndarray,
    sent: int,
) -> tuple[int, int]:
    """The children of ``keys[start:stop]`` from ``out_*[base]`` on: ``(children, status)``."""
    L = keys.shape[1]
    K = counts.shape[1]
    words = bad.shape[1]
    n_out = base
    st = np.zeros(64, dtype=np.int8)
    fb = np.zeros(words, dtype=np.uint64)
    for r in range(start, stop):
        row = keys[r]
        ln = 0
        while ln < L and row[ln] != sent:
            ln += 1
        dense = words < ln  # test ``bad`` against the front as a bitset, else bit by bit
        if dense:
            for t in range(ln):
                f = row[t] >> 1
                fb[f >> 6] |= np.uint64(1) << np.uint64(f & 63)
        b0 = row[0]
        for c in range(cand_ptr[b0], cand_ptr[b0 + 1]):
            j = cand_idx[c]
            ok = True
            if dense:
                for w in range(words):
                    if bad[j, w] & fb[w]:
                        ok = False
                        break
            else:
                for t in range(ln):
                    f = row[t] >> 1
                    if (bad[j, f >> 6] >> np.uint64(f & 63)) & np.uint64(1):
                        ok = False
                        break
            if not ok:
                continue
            o0 = own_ptr[j]
            nown = own_ptr[j + 1] - o0
            for k in range(nown):
                st[k] = 0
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
                    return n_out, -2
                if k >= nown or (i < ln and row[i] < own_bits[o0 + k]):
                    out_keys[n_out, p] = row[i]
                    i += 1
                else:
                    out_keys[n_out, p] = own_bits[o0 + k]
                    k += 1
                p += 1
            if p == 0:
                if add_limbs(done, counts[r]):
                    return n_out, -1
                continue
            for t in range(p, L):
                out_keys[n_out, t] = sent
            for kk in range(K):
                out_counts[n_out, kk] = counts[r, kk]
            out_vol[n_out] = vol_idx[j]
            out_hash[n_out] = row_hash(out_keys[n_out], sent)
            n_out += 1
        if dense:
            for w in range(words):
                fb[w] = 0
    return n_out, 0


@njit(cache=True, parallel=True)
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
    out_hash: np.ndarray,
    n_out: np.ndarray,
    status: np.ndarray,
    done: np.ndarray,
    sent: int,
) -> None:
    """Children of the fronts ``keys[start:stop]``, split into ``B = len(n_out)`` blocks
    expanded in parallel.

    For each front, the candidates of its smallest bit are the simplices on the uncovered
    side of that facet; a candidate is kept if it crosses no front facet improperly
    (``bad``: per simplex, a bitset over facets, tested against the front's facets as a
    bitset) and covers no front facet from the covered side.  Its child front drops the
    facets it closes and adds its other interior facets.  Block ``b`` writes its children
    to ``out_*[b * stride ...]`` (``stride = len(out_vol) // B``, room for every child),
    ``n_out[b]`` of them, with their count, the index of the simplex's volume and the row
    hash; the counts of children with an empty front (complete triangulations) are summed
    in ``done[b]``.  ``status[b]``: ``0`` done, ``-1`` ``done[b]`` overflowed, ``-2`` a
    child is longer than the rows (the caller widens and redoes the whole call).
    """
    B = n_out.shape[0]
    stride = out_vol.shape[0] // B
    per = (stop - start + B - 1) // B
    for b in prange(B):
        lo = min(stop, start + b * per)
        hi = min(stop, lo + per)
        for k in range(done.shape[1]):
            done[b, k] = 0
        n, s = _expand_rows(
            keys, counts, lo, hi, cand_ptr, cand_idx, own_ptr, own_bits, bad, vol_idx,
            out_keys, out_counts, out_vol, out_hash, b * stride, done[b], sent,
        )  # fmt: skip
        n_out[b] = n - b * stride
        status[b] = s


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
