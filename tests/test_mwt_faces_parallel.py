"""The parallel kernels of the faces, the DP's diagonal positions and the closure's rules
(``kernels_faces``, ``kernels_skel``, issue #13 session 8) against the serial/numpy paths,
for 1 and 2 threads, on random uniform inputs and hypothesis-generated plane graphs."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from formulations.mwt import kernels, kernels_faces, kernels_skel
from formulations.mwt.candidates import diamond_candidates, hull_polygon
from formulations.mwt.delaunay import delaunay
from formulations.mwt.faces import Faces, build_faces
from formulations.mwt.grid import Grid
from formulations.mwt.skeleton import closure, mutual_nearest_neighbours
from formulations.mwt.walk import walk_segments

pytestmark = pytest.mark.skipif(not kernels.HAVE_NUMBA, reason="numba is not installed")


def _uniform(n: int, seed: int, bound: int = 2**27) -> np.ndarray:
    rng = np.random.default_rng(seed)
    P = np.unique(rng.integers(0, bound, size=(n, 2)), axis=0)
    rng.shuffle(P)
    return P.astype(np.int64)


class _Threads:
    def __init__(self, k: int) -> None:
        self.k = k

    def __enter__(self) -> None:
        import numba

        self.old = int(numba.get_num_threads())
        kernels.set_threads(self.k)

    def __exit__(self, *exc: object) -> None:
        kernels.set_threads(self.old)


def _faces_both(P: np.ndarray, E: np.ndarray, monkeypatch: pytest.MonkeyPatch) -> tuple[Faces, Faces]:
    with monkeypatch.context() as m:
        m.setattr(kernels, "AUTO_MIN_WORK", 0)
        Fk = build_faces(P, E)
    with monkeypatch.context() as m:
        m.setenv("TRIPOLY_MWT_KERNELS", "0")
        Fn = build_faces(P, E)
    assert Fk.compiled and not Fn.compiled
    return Fk, Fn


def _compare_faces(
    P: np.ndarray, E: np.ndarray, monkeypatch: pytest.MonkeyPatch, rng: np.random.Generator
) -> None:
    Fk, Fn = _faces_both(P, E, monkeypatch)
    for name in (
        "out_ptr",
        "out_he",
        "nxt",
        "cycle",
        "cycle_sign",
        "cyc_ptr",
        "cyc_he",
        "face_outer",
        "face_of_cycle",
        "isolated_face",
    ):
        assert np.array_equal(getattr(Fk, name), getattr(Fn, name)), name
    assert Fk.face_holes == Fn.face_holes and Fk.face_points == Fn.face_points
    for rep in (False, True):
        assert np.array_equal(Fk.simple_mask(rep), Fn.simple_mask(rep))
    n = P.shape[0]
    u = rng.integers(0, n, 400)
    w = rng.integers(0, n, 400)
    keep = u != w
    u, w = u[keep], w[keep]
    assert np.array_equal(Fk.locate(u, w), Fn.locate(u, w))
    # the directions of the graph's own edges (a query on a fan entry) too
    assert np.array_equal(Fk.locate(E[:, 0], E[:, 1]), Fn.locate(E[:, 0], E[:, 1]))


@pytest.mark.parametrize("threads", [1, 2])
def test_faces_of_a_skeleton_match_numpy(threads: int, monkeypatch: pytest.MonkeyPatch) -> None:
    P = _uniform(3000, 11)
    Pf = P.astype(float)
    H = hull_polygon(P, Pf)
    D = delaunay(P, Pf, H)
    G = Grid(P)
    C = diamond_candidates(P, Pf, H, G)
    S = closure(P, D, G, C.edges, C.keys, walk_segments(P, D, C.edges), H, lmt="edge")
    with _Threads(threads):
        _compare_faces(P, C.edges[S.fixed_in], monkeypatch, np.random.default_rng(threads))


@settings(max_examples=40, deadline=None)
@given(
    seed=st.integers(0, 10**6),
    n=st.integers(6, 90),
    keep=st.floats(0.2, 1.0),
    bound=st.sampled_from([50, 2**20, 2**30]),
    threads=st.sampled_from([1, 2]),
)
def test_property_faces_of_plane_graphs_match_numpy(
    seed: int, n: int, keep: float, bound: int, threads: int
) -> None:
    rng = np.random.default_rng(seed)
    P = np.unique(rng.integers(0, bound, size=(n, 2)), axis=0).astype(np.int64)
    assume(P.shape[0] >= 4)
    Pf = P.astype(float)
    try:
        H = hull_polygon(P, Pf)
        D = delaunay(P, Pf, H)
    except Exception:  # collinear inputs (small bounds): not a plane graph to test
        assume(False)
        return
    E = np.unique(
        np.sort(np.concatenate([D.tri[:, [0, 1]], D.tri[:, [1, 2]], D.tri[:, [2, 0]]]), axis=1), axis=0
    )
    hk = set(zip(np.minimum(H, np.roll(H, -1)).tolist(), np.maximum(H, np.roll(H, -1)).tolist(), strict=True))
    on_hull = np.array([(a, b) in hk for a, b in E.tolist()])
    E = E[on_hull | (rng.random(E.shape[0]) < keep)]  # a plane graph with the hull: holes, points
    with pytest.MonkeyPatch.context() as mp, _Threads(threads):
        _compare_faces(P, E, mp, rng)


def test_diagonal_positions_match_a_scan() -> None:
    rng = np.random.default_rng(3)
    sizes = rng.integers(3, 40, 300)
    pptr = np.zeros(301, dtype=np.int64)
    np.cumsum(sizes, out=pptr[1:])
    vert = rng.integers(0, 60, int(pptr[-1])).astype(np.int64)  # repeats on purpose
    rows = rng.integers(0, 300, 5000).astype(np.int64)
    v = rng.integers(0, 60, 5000).astype(np.int64)
    for threads in (1, 2):
        with _Threads(threads):
            got = kernels_faces.diagonal_positions(pptr, vert, rows, v)
        for x in range(rows.size):
            occ = np.flatnonzero(vert[pptr[rows[x]] : pptr[rows[x] + 1]] == v[x])
            want = -1 if occ.size == 0 else (int(occ[0]) if occ.size == 1 else -2)
            assert got[x] == want


@pytest.mark.parametrize("threads", [1, 2])
def test_parallel_rules_match_serial(threads: int) -> None:
    P = _uniform(4000, 5)
    Pf = P.astype(float)
    H = hull_polygon(P, Pf)
    D = delaunay(P, Pf, H)
    G = Grid(P)
    C = diamond_candidates(P, Pf, H, G)
    E = np.ascontiguousarray(C.edges, dtype=np.int64)
    W = walk_segments(P, D, E)
    dt = np.ascontiguousarray(E[np.flatnonzero(W.is_dt)])
    grid_args = (np.asarray(G.lo, dtype=float), G.h, G.gx, G.gy, G.cell_ptr, G.cell_pts)
    Pc = P[G.cell_pts]
    with _Threads(threads):
        beta_par = kernels_skel.beta_skeleton_par(P, Pc, dt, *grid_args, 636, 1024, 1.1769)
        mnn_k = mutual_nearest_neighbours(P, D.edges, G)
    beta_ser = kernels.beta_skeleton(P, Pc, dt, *grid_args, 636, 1024, 1.1769)
    assert np.array_equal(beta_par, beta_ser) and 0 < beta_ser.sum() < beta_ser.size
    # the numpy mutual-nearest-neighbour rule (small-input path) gives the same mask
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("TRIPOLY_MWT_KERNELS", "0")
        mnn_n = mutual_nearest_neighbours(P, D.edges, G)
    assert np.array_equal(mnn_k, mnn_n) and mnn_n.sum() > 0
    sqlen = ((P[E[:, 1]] - P[E[:, 0]]) ** 2).sum(axis=1)
    cand_of_dt = np.full(D.edges.shape[0], -1, dtype=np.int64)  # as in the closure
    dti = np.flatnonzero(W.is_dt)
    cand_of_dt[W.dt_edge[dti]] = dti
    cg = cand_of_dt[W.cross_dte]
    cseg, cg = W.cross_seg[cg >= 0].astype(np.int64), cg[cg >= 0]
    assert cseg.size > 0
    with _Threads(threads):
        y_par = kernels_skel.yxy_records_par(P, E, sqlen, cseg, cg)
    assert np.array_equal(y_par, kernels.yxy_records(P, E, sqlen, cseg, cg))
    tt = kernels.records_by_triangle(W.trav_seg, W.trav_tri, W.is_dt)
    alive = np.random.default_rng(threads).random(E.shape[0]) < 0.7
    c_ser = np.zeros(E.shape[0], dtype=bool)
    kernels.crossed_in_triangles(P, E, alive, W.is_dt, tt[0], tt[1], c_ser)
    c_par = np.zeros(E.shape[0], dtype=bool)
    with _Threads(threads):
        kernels_skel.crossed_in_triangles_par(P, E, alive, W.is_dt, tt[0], tt[1], c_par)
    assert np.array_equal(c_par, c_ser) and c_ser.sum() > 0


@pytest.mark.parametrize("threads", [1, 2])
def test_records_mark_matches_numpy(threads: int) -> None:
    rng = np.random.default_rng(threads + 20)
    m, k = 5000, 60_000
    cseg = rng.integers(0, m, k)
    cg = rng.integers(0, m, k)
    alive = rng.random(m) < 0.6
    fixed = rng.random(m) < 0.2
    ok = rng.random(k) < 0.5
    want = [np.zeros(m, dtype=bool) for _ in range(3)]
    want[0][cseg[fixed[cg] & alive[cseg]]] = True
    want[1][cg[alive[cseg] & ~ok]] = True
    both = alive[cseg] & alive[cg]
    want[2][cseg[both]] = True
    want[2][cg[both]] = True
    for mode in range(3):
        got = np.zeros(m, dtype=bool)
        with _Threads(threads):
            kernels_skel.records_mark(mode, cseg, cg, alive, fixed, ok, got)
        assert np.array_equal(got, want[mode]) and 0 < got.sum() < m


@pytest.mark.parametrize("threads", [1, 2])
def test_renumber_and_unpack_match_numpy(threads: int) -> None:
    from formulations.mwt.kernels_lmt import unpack_signed
    from formulations.mwt.kernels_par import renumber_signed

    rng = np.random.default_rng(threads + 40)
    m, T = 3000, 20_000
    E = np.sort(rng.integers(0, 1000, size=(m, 2)), axis=1).astype(np.int64)
    ts = rng.integers(0, 2 * m, size=(T, 3)).astype(np.int32)
    keep = rng.random(T) < 0.4
    new_id = rng.permutation(m).astype(np.int64)
    with _Threads(threads):
        got = renumber_signed(ts, keep, new_id)
        tri, te = unpack_signed(E, ts)
    sel = ts[keep].astype(np.int64)
    assert np.array_equal(got, 2 * new_id[sel >> 1] + (sel & 1))
    assert np.array_equal(te, ts >> 1) and np.array_equal(tri, E[ts >> 1, ts & 1])
