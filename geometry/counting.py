"""Counting triangulations by a forward sweep over fronts (the dynamic program of
:mod:`geometry.enumeration`, run layer by layer).

The advancing-front search of :mod:`geometry.enumeration` extends a partial complex at
the smallest open facet of its front, and the number of completions depends on the
front only.  Here the same graph of fronts is walked *forwards*: every front carries the
number of partial complexes (built in the canonical order) that reach it, and a front
passes its number on to each child.  The covered volume grows strictly along every
step, so the fronts are processed in order of covered volume (normalized volumes are
integers): when a front is taken, all its predecessors are done, and it is dropped
right after.  Only the fronts whose covered volume lies within one simplex volume of the
sweep are alive at any time -- for the fine triangulations of a grid, two layers --
instead of every front ever met (Alvarez-Seidel, "A simple aggregative algorithm for
counting triangulations of planar point sets", 2013, count along a sweep in the same
way; here the sweep is over fronts of any dimension).

Compatibility is tested against the front alone: a simplex on the uncovered side of a
front facet is compatible with the partial complex iff it intersects every front facet
properly and covers none of them from the covered side (the covered region meets the
uncovered one only in the closed front facets).  So a front needs no representative
complex.

Two engines run the same sweep:

- Python, fronts as integer bitmasks in dictionaries (small instances: no start-up cost);
- numba (:mod:`geometry.front_kernels`), fronts as sorted rows of ``uint16`` front bits
  (``int32`` beyond 65,535 bits), each layer in 16 hash shards that are filled in
  parallel (one thread per shard) from fronts expanded in parallel blocks, and freed
  one by one as the layer is read; counts as exact multi-limb integers.  The Python
  engine hands over as soon as the live fronts exceed :data:`SWITCH_FRONTS`.

Counts are exact: Python ints, or limbs that are widened and recomputed on overflow.

Examples
--------
The unit square: facet 0 is the diagonal ``12``, facet 1 the diagonal ``03``; the triangles
``012`` and ``123`` cover facet 0 from either side and cross facet 1, the triangles
``013`` and ``023`` the other way round; the generic point lies in ``012`` and ``013``:

>>> square = FrontSystem(
...     n_facets=2, own=[(0,), (1,), (2,), (3,)], blocked=[0b10, 0b10, 0b01, 0b01],
...     volumes=[1, 1, 1, 1], starts=[0, 2])
>>> count_fronts(square)
2
"""

from __future__ import annotations

import heapq
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

__all__ = ["FrontSystem", "count_fronts"]

SWITCH_FRONTS = 10_000
"""Live fronts above which the Python engine hands over to the numba kernels."""

_CHUNK_ROWS = 1 << 18
"""Rows of children produced per block of a kernel call (bounds the output buffers)."""

LAST_SWEEP: dict[str, Any] = {}
"""Statistics of the last sweep: ``engine``, ``fronts`` (all fronts processed),
``max_layer`` (largest layer), ``width`` (numba row width), ``longest`` (longest front
seen by numba), ``limbs``."""


@dataclass
class FrontSystem:
    """The fronts' combinatorics, abstracted from the geometry.

    Attributes
    ----------
    n_facets : int
        Interior facets, numbered along the sweep; front bit ``2 k + s`` is facet ``k``
        covered from side ``s``.
    own : list of tuple of int
        Per simplex, the front bits of its interior facets (each from the side the simplex
        lies on), sorted.
    blocked : list of int
        Per simplex, the facets it intersects improperly, as a bitmask over facets.
    volumes : list of int
        Per simplex, its normalized volume (positive integers).
    starts : list of int
        The simplices containing the generic point (the first choice).
    """

    n_facets: int
    own: list[tuple[int, ...]]
    blocked: list[int]
    volumes: list[int]
    starts: list[int]
    cands: list[list[int]] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        cands: list[list[int]] = [[] for _ in range(2 * self.n_facets)]
        for j, bits in enumerate(self.own):
            for b in bits:
                cands[b ^ 1].append(j)
        self.cands = cands


class _Volume:
    """Progress in covered volume (``advance`` gets the increments)."""

    def __init__(self, advance: Callable[[int], Any] | None) -> None:
        self.advance = advance
        self.at = 0

    def to(self, v: int) -> None:
        if self.advance is not None and v > self.at:
            self.advance(v - self.at)
        self.at = max(self.at, v)


def count_fronts(
    system: FrontSystem,
    advance: Callable[[int], Any] | None = None,
    engine: str = "auto",
    switch: int = SWITCH_FRONTS,
) -> int:
    """The number of front sequences from a start simplex to the empty front.

    Parameters
    ----------
    system : FrontSystem
    advance : callable, optional
        Called with the increments of the covered volume as the sweep proceeds.
    engine : {"auto", "python", "numba"}
        ``auto`` starts in Python and hands over to numba above ``switch`` live fronts.
    switch : int
        The hand-over threshold of ``auto``.

    Returns
    -------
    int
        The exact count.

    Examples
    --------
    >>> s = FrontSystem(1, [(0,), (1,)], [0, 0], [1, 1], [0])
    >>> count_fronts(s), count_fronts(s, engine="numba")
    (1, 1)
    """
    if engine not in ("auto", "python", "numba"):
        raise ValueError(f"unknown engine {engine!r}")
    prog = _Volume(advance)
    S = system
    own = [sum(1 << b for b in bits) for bits in S.own]
    opp = [sum(1 << (b ^ 1) for b in bits) for bits in S.own]
    bad = [_mask(fs, S.n_facets) for fs in S.blocked]
    even = int("01" * S.n_facets, 2) if S.n_facets else 0
    vol = S.volumes
    layers: dict[int, dict[int, int]] = {}
    heap: list[int] = []
    done = 0
    for j in S.starts:
        if own[j] == 0:
            done += 1
            continue
        layer = layers.get(vol[j])
        if layer is None:
            layer = layers[vol[j]] = {}
            heapq.heappush(heap, vol[j])
        layer[own[j]] = layer.get(own[j], 0) + 1
    live = sum(len(x) for x in layers.values())
    cands = S.cands
    LAST_SWEEP.clear()
    LAST_SWEEP.update(engine="python", fronts=0, max_layer=0)
    while heap:
        if engine == "numba" or (engine == "auto" and live > switch):
            return done + _numba_sweep(S, layers, prog)
        V = heapq.heappop(heap)
        layer = layers.pop(V)
        prog.to(V)
        live -= len(layer)
        LAST_SWEEP["fronts"] += len(layer)
        LAST_SWEEP["max_layer"] = max(LAST_SWEEP["max_layer"], len(layer))
        for front, c in layer.items():
            b = (front & -front).bit_length() - 1
            for j in cands[b]:
                if (own[j] | bad[j]) & front:
                    continue
                closing = front & opp[j]
                partner = ((closing & even) << 1) | ((closing >> 1) & even)
                nf = (front ^ closing) | (own[j] & ~partner)
                if nf == 0:
                    done += c
                    continue
                w = V + vol[j]
                target = layers.get(w)
                if target is None:
                    target = layers[w] = {}
                    heapq.heappush(heap, w)
                old = target.get(nf)
                if old is None:
                    target[nf] = c
                    live += 1
                else:
                    target[nf] = old + c
    return done


# ---------------------------------------------------------------------- numba engine
class _Layer:
    """One layer of fronts: :data:`front_kernels.SHARDS` hash tables (the shards' index,
    keys and counts, passed to :func:`front_kernels.insert` as tuples)."""

    def __init__(self, width: int, limbs: int, dtype: Any, sent: int, cap: int = 1 << 10) -> None:
        """Shards of room for ``cap`` fronts each (entries are allocated untouched, so
        room costs no memory until used)."""
        from geometry.front_kernels import SHARDS

        self.slots = [np.zeros(_pow2(cap), dtype=np.uint64) for _ in range(SHARDS)]
        self.keys = [np.empty((cap, width), dtype=dtype) for _ in range(SHARDS)]
        self.counts = [np.empty((cap, limbs), dtype=np.uint64) for _ in range(SHARDS)]
        self.sizes = np.zeros(SHARDS, dtype=np.int64)
        self.sent = sent

    def grow(self, s: int) -> None:
        """Make room in shard ``s``: more entries (x 1.5) and, when its index is 3/4 full,
        twice the index."""
        from geometry.front_kernels import reindex

        n = int(self.sizes[s])
        keys, counts = self.keys[s], self.counts[s]
        if n >= keys.shape[0]:
            cap = keys.shape[0] + keys.shape[0] // 2 + 1
            new = np.empty((cap, keys.shape[1]), dtype=keys.dtype)
            new[:n] = keys[:n]
            self.keys[s] = new
            del keys, new
            new = np.empty((cap, counts.shape[1]), dtype=np.uint64)
            new[:n] = counts[:n]
            self.counts[s] = new
            del counts, new
        if 4 * n >= 3 * self.slots[s].shape[0]:
            self.slots[s] = np.zeros(0, dtype=np.uint64)
            slots = np.zeros(2 * _pow2(max(n, 1)), dtype=np.uint64)
            reindex(slots, self.keys[s], n, self.sent)
            self.slots[s] = slots

    def add(
        self,
        rows: np.ndarray,
        counts: np.ndarray,
        hashes: np.ndarray,
        vols: np.ndarray,
        n_rows: np.ndarray,
        vol: int,
    ) -> None:
        """Insert the rows of volume index ``vol`` (blocks of ``len(rows) // len(n_rows)``
        rows, block ``b`` filled up to ``n_rows[b]``), growing shards as needed."""
        from geometry.front_kernels import insert

        S = self.sizes.shape[0]
        progress = np.zeros(S, dtype=np.int64)
        status = np.ones(S, dtype=np.int64)
        while True:
            insert(
                tuple(self.slots), tuple(self.keys), tuple(self.counts), self.sizes, rows, counts,
                hashes, vols, n_rows, vol, progress, status, self.sent,
            )  # fmt: skip
            if (status == -1).any():
                raise _Overflow
            full = np.flatnonzero(status == 1)
            if full.size == 0:
                return
            for s in full:
                self.grow(int(s))

    def widen(self, width: int) -> None:
        for s in range(len(self.keys)):
            keys = self.keys[s]
            pad = np.full((keys.shape[0], width - keys.shape[1]), self.sent, keys.dtype)
            self.keys[s] = np.concatenate([keys, pad], axis=1)

    def __len__(self) -> int:
        return int(self.sizes.sum())

    def release(self, s: int) -> tuple[np.ndarray, np.ndarray]:
        """The fronts and counts of shard ``s``; the shard is emptied (its memory is freed
        once the caller drops them)."""
        keys, counts = self.keys[s][: self.sizes[s]], self.counts[s][: self.sizes[s]]
        self.slots[s] = np.zeros(0, dtype=np.uint64)
        self.keys[s] = np.empty((0, keys.shape[1]), dtype=keys.dtype)
        self.counts[s] = np.empty((0, counts.shape[1]), dtype=np.uint64)
        return keys, counts


def _pow2(n: int) -> int:
    """The smallest power of two ``>= 4 n / 3``."""
    return 1 << max(1, (4 * n + 2) // 3 - 1).bit_length()


class _Overflow(Exception):
    """A count outgrew its limbs (the sweep is redone with more)."""


def _limbs_to_int(limbs: np.ndarray) -> int:
    return sum(int(x) << (64 * k) for k, x in enumerate(limbs))


def _int_to_limbs(x: int, limbs: int) -> list[int]:
    if x >> (64 * limbs):
        raise _Overflow
    return [(x >> (64 * k)) & ((1 << 64) - 1) for k in range(limbs)]


def _mask(facets: int, n_facets: int) -> int:
    """Both sides of the facets in the bitmask ``facets``: bits ``2 f`` and ``2 f + 1``."""
    if not facets:
        return 0
    raw = np.frombuffer(facets.to_bytes((n_facets + 7) // 8, "little"), dtype=np.uint8)
    flags = np.repeat(np.unpackbits(raw, bitorder="little"), 2)
    return int.from_bytes(np.packbits(flags, bitorder="little").tobytes(), "little")


def _words(mask: int, words: int) -> np.ndarray:
    """A bitmask as ``words`` little-endian uint64 words."""
    return np.frombuffer(mask.to_bytes(8 * words, "little"), dtype="<u8").astype(np.uint64)


def _bits(x: int) -> list[int]:
    out = []
    while x:
        low = x & -x
        out.append(low.bit_length() - 1)
        x ^= low
    return out


def _numba_sweep(S: FrontSystem, layers: dict[int, dict[int, int]], prog: _Volume) -> int:
    """Finish the sweep from the Python layers with the numba kernels."""
    limbs = 2
    while True:
        try:
            return _numba_run(S, layers, prog, limbs)
        except _Overflow:
            limbs *= 2


class _Buffers:
    """The children of one call of :func:`front_kernels.expand`: ``blocks`` blocks of
    ``stride`` rows."""

    def __init__(self, blocks: int, stride: int, width: int, limbs: int, dtype: Any) -> None:
        self.keys = np.empty((blocks * stride, width), dtype=dtype)
        self.counts = np.empty((blocks * stride, limbs), dtype=np.uint64)
        self.vols = np.zeros(blocks * stride, dtype=np.int64)
        self.hashes = np.empty(blocks * stride, dtype=np.uint64)
        self.n = np.zeros(blocks, dtype=np.int64)
        self.status = np.zeros(blocks, dtype=np.int64)
        self.done = np.zeros((blocks, limbs), dtype=np.uint64)


def _numba_run(S: FrontSystem, py_layers: dict[int, dict[int, int]], prog: _Volume, limbs: int) -> int:
    import numba

    from geometry.front_kernels import expand, hash_rows, longest

    nbits = 2 * S.n_facets
    dtype: Any = np.uint16 if nbits < 0xFFFF else np.int32
    sent = int(np.iinfo(dtype).max)
    m = len(S.own)
    own_ptr = np.zeros(m + 1, dtype=np.int64)
    own_ptr[1:] = np.cumsum([len(b) for b in S.own])
    own_bits = np.array([b for bits in S.own for b in bits], dtype=np.int64)
    cand_ptr = np.zeros(nbits + 1, dtype=np.int64)
    cand_ptr[1:] = np.cumsum([len(c) for c in S.cands])
    cand_idx = np.array([j for c in S.cands for j in c], dtype=np.int64)
    words = max(1, (S.n_facets + 63) // 64)
    bad = np.zeros((m, words), dtype=np.uint64)
    for j, fs in enumerate(S.blocked):
        if fs:
            bad[j] = _words(fs, words)
    vols = sorted(set(S.volumes))
    vol_of = {v: i for i, v in enumerate(vols)}
    vol_idx = np.array([vol_of[v] for v in S.volumes], dtype=np.int64)
    max_cands = max((len(c) for c in S.cands), default=1) or 1
    blocks = numba.get_num_threads()

    width = 8
    for py_layer in py_layers.values():
        for front in py_layer:
            width = max(width, front.bit_count())
    width = 4 * ((width + 3) // 4)
    tables: dict[int, _Layer] = {}
    heap: list[int] = []
    for V, py_layer in py_layers.items():
        n = len(py_layer)
        rows = np.full((n, width), sent, dtype=dtype)
        cnts = np.zeros((n, limbs), dtype=np.uint64)
        for r, (front, c) in enumerate(py_layer.items()):
            bits = _bits(front)
            rows[r, : len(bits)] = bits
            cnts[r] = _int_to_limbs(c, limbs)
        hashes = np.empty(n, dtype=np.uint64)
        hash_rows(rows, n, sent, hashes)
        T = tables[V] = _Layer(width, limbs, dtype, sent)
        T.add(rows, cnts, hashes, np.zeros(n, dtype=np.int64), np.array([n], dtype=np.int64), 0)
        heapq.heappush(heap, V)
    done = 0
    per_block = max(1, _CHUNK_ROWS // max_cands)
    buf = _Buffers(blocks, per_block * max_cands, width, limbs, dtype)
    while heap:
        V = heapq.heappop(heap)
        prog.to(V)
        layer = tables.pop(V)
        hint = max(1 << 10, (5 * len(layer)) // (4 * len(layer.keys)))  # room per new shard
        LAST_SWEEP["fronts"] += len(layer)
        LAST_SWEEP["max_layer"] = max(LAST_SWEEP["max_layer"], len(layer))
        for s in range(len(layer.keys)):
            keys, counts = layer.release(s)
            LAST_SWEEP["longest"] = max(LAST_SWEEP.get("longest", 0), longest(keys, keys.shape[0], sent))
            if keys.shape[1] < width:
                pad = np.full((keys.shape[0], width - keys.shape[1]), sent, dtype)
                keys = np.concatenate([keys, pad], axis=1)
            r, n = 0, keys.shape[0]
            while r < n:
                stop = min(n, r + blocks * per_block)
                expand(
                    keys, counts, r, stop, cand_ptr, cand_idx, own_ptr, own_bits, bad, vol_idx,
                    buf.keys, buf.counts, buf.vols, buf.hashes, buf.n, buf.status, buf.done, sent,
                )  # fmt: skip
                if (buf.status == -1).any():
                    raise _Overflow
                if (buf.status == -2).any():  # a child is longer than the rows: widen, redo
                    width += 8
                    for T in tables.values():
                        T.widen(width)
                    keys = np.concatenate([keys, np.full((n, 8), sent, dtype)], axis=1)
                    buf = _Buffers(blocks, per_block * max_cands, width, limbs, dtype)
                    continue
                done += sum(_limbs_to_int(x) for x in buf.done)
                _distribute(tables, heap, V, vols, buf, width, limbs, dtype, sent, hint)
                r = stop
            del keys, counts
    LAST_SWEEP.update(engine="numba", width=width, limbs=limbs, threads=blocks)
    return done


def _distribute(
    tables: dict[int, _Layer],
    heap: list[int],
    V: int,
    vols: Sequence[int],
    buf: _Buffers,
    width: int,
    limbs: int,
    dtype: Any,
    sent: int,
    hint: int,
) -> None:
    """Insert the children in ``buf`` into the layers of their covered volumes (a new
    layer gets room for ``hint`` fronts per shard)."""
    if not buf.n.any():
        return
    if len(vols) == 1:
        present = [0]
    else:
        used = np.zeros(len(vols), dtype=bool)
        stride = buf.vols.shape[0] // buf.n.shape[0]
        for b, k in enumerate(buf.n):
            used[buf.vols[b * stride : b * stride + k]] = True
        present = [int(i) for i in np.flatnonzero(used)]
    for i in present:
        w = V + vols[i]
        T = tables.get(w)
        if T is None:
            T = tables[w] = _Layer(width, limbs, dtype, sent, hint)
            heapq.heappush(heap, w)
        T.add(buf.keys, buf.counts, buf.hashes, buf.vols, buf.n, i)
