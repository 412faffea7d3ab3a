"""The edge list of :func:`formulations.mwt.delaunay.delaunay_data` (session 8).

With the compiled kernels the sorted unique edges come from the triangles at each vertex
(:func:`formulations.mwt.delaunay._edges_by_vertex`, no sort of the ``3 n`` keys); they
must equal the numpy path's sorted keys for every number of threads, on Triangle's and on
Qhull's triangulations, uniform and clustered.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from formulations.mwt import delaunay as dl
from formulations.mwt import kernels
from formulations.mwt.candidates import delaunay as qhull_delaunay
from formulations.mwt.candidates import hull_polygon
from geometry.errors import NotInGeneralPosition

pytestmark = pytest.mark.skipif(not kernels.HAVE_NUMBA, reason="numba is not installed")


def _points(seed: int, n: int, spread: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    P = rng.integers(0, 2**27, size=(n, 2))
    c = rng.integers(0, 2**27 - spread, size=(3, 2))
    P = np.concatenate([P] + [ci + rng.integers(0, spread, size=(n // 3, 2)) for ci in c])
    P = np.unique(P, axis=0)
    rng.shuffle(P)
    return P.astype(np.int64)


def _reference_edges(tri: np.ndarray, n: int) -> np.ndarray:
    E = np.sort(np.concatenate([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]]), axis=1)
    return np.unique(E[:, 0].astype(np.int64) * n + E[:, 1])


@settings(max_examples=10, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(20, 600), st.sampled_from([2**6, 2**16, 2**26]))
def test_property_vertex_edges_equal_the_sorted_keys(seed: int, n: int, spread: int) -> None:
    P = _points(seed, n, spread)
    Pf = P.astype(float)
    try:  # dense clusters may put three collinear points on the hull or in a triangle
        H = hull_polygon(P, Pf)
        D = dl.delaunay(P, Pf, H)
    except NotInGeneralPosition:
        assume(False)
        return
    m = P.shape[0]
    ref = _reference_edges(D.tri, m)
    # Euler: a triangulation with h hull vertices has 3 m - 3 - h edges
    assert ref.size == 3 * m - 3 - H.size
    for th in (1, 2):
        kernels.set_threads(th)
        E, K = dl._edges_by_vertex(D.tri, D.vt_ptr, D.vt_tri, m)
        assert np.array_equal(K, ref) and np.array_equal(E[:, 0] * m + E[:, 1], K)
    kernels.set_threads(None)
    assert np.array_equal(D.edge_keys, ref) and np.array_equal(D.edges[:, 0] * m + D.edges[:, 1], ref)


def test_numpy_path_gives_the_same_structure(monkeypatch: pytest.MonkeyPatch) -> None:
    P = _points(5, 3000, 2**12)
    Pf = P.astype(float)
    H = hull_polygon(P, Pf)
    for build in (dl.delaunay, qhull_delaunay):
        Dk = build(P, Pf, H)
        with monkeypatch.context() as mp:
            mp.setattr(kernels, "usable", lambda _P: False)
            Dn = build(P, Pf, H)
        for f in ("tri", "nbr", "edges", "edge_keys", "vt_ptr", "vt_tri"):
            assert np.array_equal(getattr(Dk, f), getattr(Dn, f)), f
        assert Dk.edges.dtype == Dn.edges.dtype == np.intp
