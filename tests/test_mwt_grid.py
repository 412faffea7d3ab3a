"""The bucket grid's sorts and the duplicate check of the at-scale MWT input
(:mod:`formulations.mwt.grid`, :func:`formulations.mwt.exact.reduced_array`): the compiled
counting sorts must give numpy's stable argsort exactly (the point numbering, hence the
output order, depends on them)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from formulations.mwt import grid as grid_mod
from formulations.mwt.exact import reduced_array
from formulations.mwt.grid import Grid, spatial_order, stable_argsort
from geometry.errors import InvalidConfiguration


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 10**6), n=st.integers(1, 3000), K=st.integers(1, 5000))
def test_stable_argsort_is_numpys(seed: int, n: int, K: int) -> None:
    keys = np.random.default_rng(seed).integers(0, K, size=n)
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(grid_mod, "_COUNTING_SORT_MIN", 1)  # the compiled path on small inputs
        got = stable_argsort(keys, K)
    assert np.array_equal(got, np.argsort(keys, kind="stable"))


def test_spatial_order_and_grid_match_the_numpy_paths(monkeypatch: pytest.MonkeyPatch) -> None:
    rng = np.random.default_rng(3)
    P = rng.integers(0, 2**27, size=(70_000, 2))
    P[:500] = P[:500] // 2**20  # a dense cluster: many equal Morton codes and cells
    o, G = spatial_order(P), Grid(P)
    monkeypatch.setattr(grid_mod, "_COUNTING_SORT_MIN", 1 << 62)  # numpy only
    o2, G2 = spatial_order(P), Grid(P)
    assert np.array_equal(o, o2)
    assert np.array_equal(G.cell_ptr, G2.cell_ptr) and np.array_equal(G.cell_pts, G2.cell_pts)
    assert G.max_count == G2.max_count


@pytest.mark.parametrize("scale", [1, 2**40])
def test_reduced_array_names_the_first_equal_pair(scale: int) -> None:
    rng = np.random.default_rng(5)
    X = rng.integers(0, 2**20, size=(50_000, 2)) * scale
    X[41_000] = X[17]
    X[30_000] = X[29_999]
    with pytest.raises(InvalidConfiguration, match=r"points (17 and 41000|29999 and 30000) are equal"):
        reduced_array(X)
    wide = np.array([[0, 0], [2**50, 1], [5, 2**45], [2**50, 1]])  # keys would overflow: lexsort path
    with pytest.raises(InvalidConfiguration, match=r"points 1 and 3 are equal"):
        reduced_array(wide)
