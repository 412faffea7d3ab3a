"""Exact hyperplane functionals and batched determinants (geometry.predicates)."""

from __future__ import annotations

import itertools
from fractions import Fraction

import numpy as np
import pytest

from geometry.configuration import PointConfiguration
from geometry.linalg import det_int
from geometry.named import by_name
from geometry.predicates import _det_batch, determinants, hyperplanes


def _all_side_determinants(A: PointConfiguration) -> tuple[np.ndarray, np.ndarray]:
    """(hyperplane values, determinants) of every d-subset against every point."""
    n, d = A.n, A.d
    idx = np.array(list(itertools.combinations(range(n), d)), dtype=np.intp)
    normal, offset = hyperplanes(A, idx)
    X = A.int_array if normal.dtype == A.int_array.dtype else A.int_array.astype(object)
    values = normal @ X.T + offset[:, None]
    rows = np.concatenate([np.repeat(idx, n, axis=0), np.tile(np.arange(n), len(idx))[:, None]], axis=1)
    return values, determinants(A, rows).reshape(len(idx), n)


@pytest.mark.parametrize("name", ["simplex-product:2:2", "simplex-product:3:2", "cube:4", "grid:3x4"])
def test_hyperplanes_equal_determinants(name: str) -> None:
    values, dets = _all_side_determinants(by_name(name))
    assert (values == dets).all()


def test_hyperplanes_big_coordinates_exact() -> None:
    # coordinates far beyond int64 products: the object path, checked against det_int
    A = PointConfiguration([[Fraction(x, 7) * 10**15, y * 10**12 + x] for x in range(3) for y in range(3)])
    values, dets = _all_side_determinants(A)
    assert values.dtype == object
    assert values.tolist() == dets.tolist()
    assert (values == 0).sum() > 0  # the grid's collinear triples


def test_hyperplanes_zero_normal_iff_dependent() -> None:
    A = by_name("grid:3x3")
    idx = np.array([[0, 1], [0, 4], [0, 8], [2, 4]], dtype=np.intp)
    normal, _ = hyperplanes(A, idx)
    assert (normal != 0).any(axis=1).tolist() == [True, True, True, True]
    B = PointConfiguration([[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0], [0, 0, 1]])
    normal, _ = hyperplanes(B, np.array([[0, 1, 2], [0, 1, 3]], dtype=np.intp))
    assert (normal != 0).any(axis=1).tolist() == [False, True]


@pytest.mark.parametrize("k", [4, 5])
def test_det_batch_matches_det_int(k: int) -> None:
    rng = np.random.default_rng(k)
    M = rng.integers(-60, 60, size=(300, k, k))
    M[::5, -1] = M[::5, 0] - M[::5, 1]  # singular ones
    expected = [det_int(m.tolist()) for m in M]
    assert _det_batch(M).tolist() == expected
    assert [int(x) for x in _det_batch(M.astype(object) * 10**20)] == [e * 10 ** (20 * k) for e in expected]
