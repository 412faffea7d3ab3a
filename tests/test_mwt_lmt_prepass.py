"""The LMT pre-pass's kernels against brute force and the reference paths.

The compiled enumeration of the empty candidate triangles
(:func:`formulations.mwt.kernels_lmt.triangles_signed`, branch-free grid scan) must give
exactly the triangles a brute force over all points gives (closed emptiness, degenerate
inputs: small grids with many collinear points, points on edges), in the same order for 1
and 2 threads and serially; the pre-pass must keep the same edges and triangles as the
numpy twin.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from formulations.mwt import kernels
from formulations.mwt.grid import Grid
from formulations.mwt.kernels_lmt import unpack_signed
from formulations.mwt.lmt import _grid_triangles

pytestmark = pytest.mark.skipif(not kernels.HAVE_NUMBA, reason="numba is not installed")


def _brute(P: np.ndarray, E: np.ndarray) -> set[tuple[int, int, int]]:
    """The ccw triangles (rotated to start at their smallest vertex) with three edges in
    ``E`` and no other point in the closed triangle, by Python integers."""
    es = {(int(a), int(b)) for a, b in E}
    pts = [(int(x), int(y)) for x, y in P]

    def orient(a: int, b: int, c: int) -> int:
        (ax, ay), (bx, by), (cx, cy) = pts[a], pts[b], pts[c]
        v = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)
        return (v > 0) - (v < 0)

    out = set()
    for a, b, c in itertools.combinations(range(len(pts)), 3):
        if (a, b) not in es or (b, c) not in es or (a, c) not in es:
            continue
        o = orient(a, b, c)
        if o == 0:
            continue
        t = (a, b, c) if o > 0 else (a, c, b)
        if all(
            not (orient(t[0], t[1], z) >= 0 and orient(t[1], t[2], z) >= 0 and orient(t[2], t[0], z) >= 0)
            for z in range(len(pts))
            if z not in t
        ):
            out.add(t)
    return out


def _rot(tri: np.ndarray) -> set[tuple[int, int, int]]:
    out = set()
    for a, b, c in tri.tolist():
        k = [a, b, c].index(min(a, b, c))
        out.add(tuple([a, b, c][k:] + [a, b, c][:k]))
    return out


def _enumerate(P: np.ndarray, E: np.ndarray, parallel: bool) -> np.ndarray:
    G = Grid(P)
    return kernels.triangles_signed(
        P,
        P[G.cell_pts],
        E,
        np.ones(E.shape[0], dtype=bool),
        G.cell_ptr,
        G.cell_pts.astype(np.int64),
        G.cx,
        G.cy,
        G.gy,
        parallel,
    )


@st.composite
def _instances(draw: st.DrawFn) -> tuple[np.ndarray, np.ndarray]:
    side = draw(st.sampled_from([3, 5, 8, 2**20, 2**31 - 1]))
    n = draw(st.integers(3, 24 if side > 8 else min(24, side * side)))
    pts = draw(
        st.lists(
            st.tuples(st.integers(0, side - 1), st.integers(0, side - 1)), min_size=n, max_size=n, unique=True
        )
    )
    P = np.array(pts, dtype=np.int64)
    pairs = [(a, b) for a in range(n) for b in range(a + 1, n)]
    keep = draw(st.lists(st.booleans(), min_size=len(pairs), max_size=len(pairs)))
    dense = draw(st.booleans())
    E = np.array([p for p, k in zip(pairs, keep, strict=True) if k or dense], dtype=np.int64).reshape(-1, 2)
    return P, E


@settings(max_examples=150, deadline=None)
@given(_instances())
def test_property_empty_triangles_match_brute_force(inst: tuple[np.ndarray, np.ndarray]) -> None:
    P, E = inst
    want = _brute(P, E)
    ts = _enumerate(P, E, False)
    tri, _te = unpack_signed(E, ts)
    assert _rot(tri) == want and tri.shape[0] == len(want)
    assert np.array_equal(ts, _enumerate(P, E, True))


@pytest.mark.parametrize("threads", [1, 2])
def test_enumeration_is_the_same_for_every_thread_count(threads: int) -> None:
    from formulations.mwt.candidates import diamond_candidates, hull_polygon

    rng = np.random.default_rng(5)
    P = np.unique(rng.integers(0, 2**27, size=(20000, 2)), axis=0).astype(np.int64)
    G = Grid(P)
    E = diamond_candidates(P, P.astype(float), hull_polygon(P, P.astype(float)), G).edges
    E64 = np.ascontiguousarray(E, dtype=np.int64)
    serial = _enumerate(P, E64, False)
    try:
        kernels.set_threads(threads)
        par = _grid_triangles(kernels.triangles_signed, P, G, E64, np.ones(E.shape[0], dtype=bool))
    finally:
        kernels.set_threads(None)
    assert np.array_equal(serial, par)
    # every enumerated triangle is empty (checked by numpy over the grid's boxes)
    from formulations.mwt.lmt import _empty_mask

    tri, _te = unpack_signed(E64, par)
    assert _empty_mask(P, G, tri.astype(np.int64), 1 << 20).all()
