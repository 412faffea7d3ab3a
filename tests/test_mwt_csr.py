"""The shared CSR counting sort of the MWT kernels (:func:`formulations.mwt.numba_support.csr_fill`)
is the stable sort by key for every number of threads and every key distribution."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from formulations.mwt import kernels
from formulations.mwt.numba_support import csr_fill

pytestmark = pytest.mark.skipif(not kernels.HAVE_NUMBA, reason="numba is not installed")


def _reference(keys: np.ndarray, K: int, values: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
    ptr = np.zeros(K + 1, dtype=np.int64)
    np.cumsum(np.bincount(keys, minlength=K), out=ptr[1:])
    order = np.argsort(keys, kind="stable")
    return ptr, order if values is None else values[order]


def _threads(k: int) -> int:
    import numba

    old = int(numba.get_num_threads())
    kernels.set_threads(k)
    return old


@settings(max_examples=60, deadline=None)
@given(
    keys=st.lists(st.integers(0, 40), min_size=0, max_size=300),
    extra=st.integers(0, 5),
    threads=st.sampled_from([1, 2]),
    with_values=st.booleans(),
)
def test_csr_fill_is_the_stable_sort(keys: list[int], extra: int, threads: int, with_values: bool) -> None:
    import numba

    k = np.array(keys, dtype=np.int64)
    K = (max(keys) + 1 if keys else 1) + extra
    values = (np.arange(k.size, dtype=np.int64) * 7 + 3) if with_values else None
    old = _threads(threads)
    try:
        for dt in (np.int32, np.int64):
            ptr = np.full(K + 1, 99, dtype=dt)  # overwritten
            out = np.empty(k.size, dtype=dt)
            vals = values.astype(dt) if values is not None else np.empty(0, dtype=dt)
            csr_fill(k.astype(dt), vals, ptr, out, 0)  # parallel_min 0: the parallel path
            rp, ro = _reference(k, K, values)
            assert ptr.tolist() == rp.tolist()
            assert out.tolist() == ro.tolist()
    finally:
        numba.set_num_threads(old)


@pytest.mark.parametrize("threads", [1, 2])
def test_csr_fill_large_skewed(threads: int) -> None:
    import numba

    rng = np.random.default_rng(5)
    # skewed: most items on few keys, many empty keys (unbalanced key ranges)
    keys = np.concatenate([rng.integers(0, 10, 200_000), rng.integers(0, 5_000_000, 100_000)])
    rng.shuffle(keys)
    old = _threads(threads)
    try:
        ptr = np.zeros(5_000_001, dtype=np.int32)
        out = np.empty(keys.size, dtype=np.int32)
        csr_fill(keys, np.empty(0, dtype=np.int32), ptr, out)
        rp, ro = _reference(keys, 5_000_000, None)
        assert np.array_equal(ptr, rp) and np.array_equal(out, ro)
    finally:
        numba.set_num_threads(old)


@pytest.mark.parametrize("threads", [1, 2])
def test_unique_edges_are_the_sorted_distinct_keys(threads: int) -> None:
    from formulations.mwt.grid import unique_ints
    from formulations.mwt.kernels_par import unique_edges

    rng = np.random.default_rng(threads)
    n = 5000
    tri = rng.integers(0, n, size=(40_000, 3))  # repeated edges and vertices on purpose
    u = tri.ravel()
    v = tri[:, [1, 2, 0]].ravel()
    keys = unique_ints(np.minimum(u, v) * n + np.maximum(u, v))
    old = _threads(threads)
    try:
        a, b = unique_edges(tri, n)
    finally:
        kernels.set_threads(old)
    assert np.array_equal(a * n + b, keys)


def test_weight_interval_same_with_kernels(monkeypatch: pytest.MonkeyPatch) -> None:
    from formulations.mwt.candidates import hull_polygon
    from formulations.mwt.delaunay import delaunay
    from formulations.mwt.solver import weight_interval

    rng = np.random.default_rng(4)
    P = np.unique(rng.integers(0, 2**27, size=(20_000, 2)), axis=0).astype(np.int64)
    D = delaunay(P, P.astype(float), hull_polygon(P, P.astype(float)))
    got = weight_interval(P, D.tri)
    monkeypatch.setenv("TRIPOLY_MWT_KERNELS", "0")
    want = weight_interval(P, D.tri)
    assert got == want and want[2] == 3 * P.shape[0] - 3 - (2 * P.shape[0] - 2 - D.tri.shape[0])


@settings(max_examples=40, deadline=None)
@given(
    recs=st.lists(st.tuples(st.integers(0, 30), st.integers(0, 20)), min_size=1, max_size=400),
    dt=st.lists(st.booleans(), min_size=31, max_size=31),
    threads=st.sampled_from([1, 2]),
)
def test_records_by_triangle_is_the_filtered_stable_sort(
    recs: list[tuple[int, int]], dt: list[bool], threads: int
) -> None:
    import numba

    seg = np.array([s for s, _ in recs], dtype=np.int64)
    tri = np.array([t for _, t in recs], dtype=np.int64)
    is_dt = np.array(dt, dtype=bool)
    keep = ~is_dt[seg]
    T = int(tri.max()) + 1
    want_ptr = np.zeros(T + 1, dtype=np.int64)
    np.cumsum(np.bincount(tri[keep], minlength=T), out=want_ptr[1:])
    want = seg[keep][np.argsort(tri[keep], kind="stable")]
    old = _threads(threads)
    try:
        ptr, out = kernels.records_by_triangle(seg, tri, is_dt)
    finally:
        numba.set_num_threads(old)
    assert ptr.tolist() == want_ptr.tolist() and out.tolist() == want.tolist()
    assert out.dtype == np.int32
