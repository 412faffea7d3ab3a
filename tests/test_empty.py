"""Empty simplices: cross-checks against exact point location, paper values, TOPCOM."""

from __future__ import annotations

import itertools
import math
import shutil
import subprocess
import time
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from geometry.configuration import PointConfiguration
from geometry.empty import (
    _empty_full_simplices,
    _planar_empty_triangles,
    _sorted_rows,
    containment,
    empty_simplices,
    empty_simplices_bruteforce,
    is_empty,
    points_in_simplex,
)
from geometry.errors import InvalidConfiguration
from geometry.named import (
    convex_polygon,
    cube,
    grid,
    grid3,
    pentagon_center,
    random_3d,
    random_planar,
)
from geometry.simplices import locate, simplices

# Tajima-Imai §4.1: number of columns (= empty d-simplices) for uniform random points.
TI_TABLE2 = {10: 71, 20: 482, 30: 1220, 40: 2328, 80: 11209, 160: 47837, 240: 109998, 320: 197883}
TI_TABLE3 = {10: 194, 20: 3771, 30: 19638, 40: 57735, 50: 139982}


def locate_reference(A: PointConfiguration, k: int) -> tuple[tuple[int, ...], ...]:
    """Empty k-simplices by exact Fraction point location, one point at a time."""
    out = []
    for s in itertools.combinations(range(A.n), k + 1):
        if not A.is_independent(s):
            continue
        if all(locate(A, p, s) == "outside" for p in range(A.n) if p not in s):
            out.append(s)
    return tuple(out)


def configs(d: int, top: int, min_n: int, max_n: int) -> st.SearchStrategy[PointConfiguration]:
    """Small integer configurations in {0..top}^d: collinear/coplanar points are common."""
    point = st.tuples(*[st.integers(0, top)] * d)
    return st.lists(point, min_size=min_n, max_size=max_n, unique=True).map(PointConfiguration)


# ---------------------------------------------------------------------- exactness
@settings(max_examples=60, deadline=None)
@given(configs(2, 4, 1, 10))
def test_plane_matches_point_location(A: PointConfiguration) -> None:
    for k in (0, 1, 2):
        assert empty_simplices(A, k) == locate_reference(A, k)


@settings(max_examples=30, deadline=None)
@given(configs(3, 2, 1, 8))
def test_space_matches_point_location(A: PointConfiguration) -> None:
    for k in (1, 2, 3):
        assert empty_simplices(A, k) == locate_reference(A, k)


@settings(max_examples=15, deadline=None)
@given(st.one_of(configs(1, 12, 1, 8), configs(4, 1, 5, 7)))
def test_line_and_4d_match_point_location(A: PointConfiguration) -> None:
    for k in range(A.d + 1):
        assert empty_simplices(A, k) == locate_reference(A, k)


@pytest.mark.parametrize(
    "A",
    [
        random_planar(60, seed=5),
        random_planar(45, seed=1, bound=9, general_position=False),
        grid(6, 5),
        pentagon_center(),
    ],
    ids=lambda A: A.name,
)
def test_planar_fast_path_agrees_with_general_algorithms(A: PointConfiguration) -> None:
    fast = _sorted_rows(_planar_empty_triangles(A), A.n)
    assert fast == _sorted_rows(_empty_full_simplices(A), A.n)
    assert fast == empty_simplices_bruteforce(A)


@settings(max_examples=25, deadline=None)
@given(
    configs(2, 5, 3, 9),
    st.tuples(*[st.integers(-3, 3)] * 4).filter(lambda m: m[0] * m[3] - m[1] * m[2] != 0),
    st.integers(1, 10**25),
    st.integers(1, 97),
)
def test_affine_invariance_and_big_integers(
    A: PointConfiguration, m: tuple[int, int, int, int], shift: int, den: int
) -> None:
    """An invertible affine image (with huge rational coordinates, so numpy object
    arithmetic) has the same empty simplices."""
    a, b, c, e = m
    B = PointConfiguration(
        [[Fraction(a * x + b * y + shift, den), Fraction(c * x + e * y - shift, den)] for x, y in A.points]
    )
    for k in (1, 2):
        assert empty_simplices(B, k) == empty_simplices(A, k)


def test_huge_coordinates_use_exact_object_arithmetic() -> None:
    A = random_3d(12, seed=4)
    big = PointConfiguration([[x * 10**20 + 7 for x in p] for p in A.points])
    assert big.int_array.dtype == object
    assert empty_simplices(big) == empty_simplices(A)
    assert empty_simplices(big, 2) == empty_simplices(A, 2)


# ---------------------------------------------------------------------- known values
@pytest.mark.parametrize("n", range(3, 13))
def test_convex_polygon_every_simplex_is_empty(n: int) -> None:
    P = convex_polygon(n)
    assert len(empty_simplices(P)) == math.comb(n, 3)
    assert len(empty_simplices(P, 1)) == math.comb(n, 2)


def test_pentagon_center_by_hand() -> None:
    """20 triangles; the 5 outer triangles {i, i+2, i+3} contain the center, the 5 outer
    triangles {i, i+1, i+2} and the 10 triangles at the center do not: 15 empty."""
    A = pentagon_center()
    assert len(simplices(A, 2)) == 20
    T = empty_simplices(A)
    assert len(T) == 15
    center_triangles = {(1, 2, 4), (1, 3, 4), (1, 3, 5), (2, 3, 5), (2, 4, 5)}
    assert set(simplices(A, 2)) - set(T) == center_triangles
    for s in center_triangles:
        assert points_in_simplex(A, s) == (0,)
        assert locate(A, 0, s) == "interior"
    # the support of the half-integral point of TI §2.5 consists of empty triangles
    support = [(1, 2, 3), (2, 3, 4), (3, 4, 5), (1, 4, 5), (1, 2, 5)]
    support += [(0, 1, 3), (0, 2, 4), (0, 3, 5), (0, 1, 4), (0, 2, 5)]
    assert set(support) <= set(T)


@pytest.mark.parametrize("a, b", [(2, 2), (3, 3), (4, 3), (5, 5)])
def test_grid_empty_triangles_are_the_unimodular_ones(a: int, b: int) -> None:
    """Pick's theorem: a lattice triangle has no other lattice point iff its area is 1/2."""
    G = grid(a, b)
    unimodular = tuple(s for s in simplices(G, 2) if abs(G.signed_volume_int(s)) == 1)
    assert empty_simplices(G) == unimodular


def test_grid_3x3_counts() -> None:
    G = grid(3, 3)
    assert len(empty_simplices(G)) == 32
    # 36 pairs minus the 8 with a lattice midpoint (3 rows, 3 columns, 2 diagonals)
    assert len(empty_simplices(G, 1)) == 28
    assert not is_empty(G, (0, 8)) and points_in_simplex(G, (0, 8)) == (4,)
    assert points_in_simplex(G, (0, 2, 6)) == (1, 3, 4)


def test_cube_tetrahedra() -> None:
    """The 8 vertices of the 3-cube: 70 - 12 coplanar quadruples = 58 tetrahedra, all empty."""
    C = cube(3)
    assert len(simplices(C, 3)) == 58
    assert empty_simplices(C) == simplices(C, 3)
    G = grid3(3, 2, 2)
    assert empty_simplices(G) == empty_simplices_bruteforce(G)
    assert points_in_simplex(G, (0, 1, 2, 8)) == (4,)  # (1,0,0) on the edge (0,0,0)-(2,0,0)


def test_line() -> None:
    A = PointConfiguration([[5], [0], [2], [9], [7]])
    assert empty_simplices(A) == ((0, 2), (0, 4), (1, 2), (3, 4))  # consecutive on the line
    assert empty_simplices(A, 0) == tuple((i,) for i in range(5))


def test_lower_dimensional_faces_in_space() -> None:
    A = PointConfiguration([[0, 0, 0], [4, 0, 0], [0, 4, 0], [2, 0, 0], [1, 1, 0], [1, 1, 1], [0, 0, 4]])
    assert points_in_simplex(A, (0, 1)) == (3,)
    assert points_in_simplex(A, (0, 1, 2)) == (3, 4)
    assert points_in_simplex(A, (0, 1, 2, 6)) == (3, 4, 5)
    assert points_in_simplex(A, (1, 2, 6)) == ()
    assert is_empty(A, (2, 6))
    inside, degenerate = containment(A, np.array([[0, 1, 3], [0, 1, 2]]))
    assert degenerate.tolist() == [True, False]
    assert np.flatnonzero(inside[1]).tolist() == [0, 1, 2, 3, 4]


def test_results_are_cached() -> None:
    A = random_planar(30, seed=9)
    assert empty_simplices(A) is empty_simplices(PointConfiguration(A.points))


# ---------------------------------------------------------------------- paper tables
@pytest.mark.parametrize("n", [10, 20, 30, 40, 80])
def test_planar_counts_close_to_table2(n: int) -> None:
    seeds = range(3) if n <= 40 else range(1)
    mean = sum(len(empty_simplices(random_planar(n, seed=s))) for s in seeds) / len(seeds)
    assert abs(mean - TI_TABLE2[n]) <= 0.35 * TI_TABLE2[n]


@pytest.mark.parametrize("n", [10, 20, 30])
def test_spatial_counts_close_to_table3(n: int) -> None:
    count = len(empty_simplices(random_3d(n, seed=1)))
    assert abs(count - TI_TABLE3[n]) <= 0.35 * TI_TABLE3[n]


@pytest.mark.slow
@pytest.mark.parametrize("n", [160, 240, 320])
def test_planar_large_counts_and_time(n: int) -> None:
    A = random_planar(n, seed=n)
    start = time.perf_counter()
    count = len(empty_simplices(A))
    elapsed = time.perf_counter() - start
    assert abs(count - TI_TABLE2[n]) <= 0.10 * TI_TABLE2[n]
    assert elapsed < 2.0


@pytest.mark.slow
@pytest.mark.parametrize("n", [40, 50])
def test_spatial_large_counts_and_time(n: int) -> None:
    A = random_3d(n, seed=n)
    start = time.perf_counter()
    count = len(empty_simplices(A))
    elapsed = time.perf_counter() - start
    assert abs(count - TI_TABLE3[n]) <= 0.35 * TI_TABLE3[n]
    assert elapsed < 2.0


# ---------------------------------------------------------------------- TOPCOM
def _fine_triangulation_triangles(A: PointConfiguration) -> set[tuple[int, ...]]:
    rows = ",".join("[" + ",".join(str(x) for x in p) + ",1]" for p in A.integer_points)
    out = subprocess.run(
        ["topcom-points2allfinetriangs"],
        input=f"[{rows}]",
        capture_output=True,
        text=True,
        timeout=120,
    ).stdout
    found: set[tuple[int, ...]] = set()
    for line in out.splitlines():
        if ":=" not in line:
            continue
        body = line.split(":=", 1)[1].strip().rstrip(";").strip()[1:-1]
        for simplex in body.split("},{"):
            found.add(tuple(sorted(int(x) for x in simplex.strip("{}").split(","))))
    return found


@pytest.mark.topcom
@pytest.mark.skipif(shutil.which("topcom-points2allfinetriangs") is None, reason="TOPCOM missing")
@pytest.mark.parametrize(
    "A",
    [
        pentagon_center(),
        grid(3, 3),
        random_planar(7, seed=2),
        random_planar(8, seed=3, bound=4, general_position=False),
    ],
    ids=lambda A: A.name,
)
def test_plane_empty_triangles_are_those_of_fine_triangulations(A: PointConfiguration) -> None:
    """In the plane a triangle lies in some fine triangulation iff it is empty."""
    assert set(empty_simplices(A)) == _fine_triangulation_triangles(A)


# ---------------------------------------------------------------------- errors
@pytest.mark.parametrize(
    "k, message",
    [(3, r"0 <= k <= d = 2, not k = 3"), (-1, r"not k = -1"), ("2", r"k must be an integer")],
)
def test_bad_k(k: object, message: str) -> None:
    with pytest.raises(InvalidConfiguration, match=message):
        empty_simplices(pentagon_center(), k)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    "simplex, message",
    [
        ((0, 1, 9), r"index 9 out of range 0\.\.5"),
        ((0, 1, 1), r"repeated vertex"),
        ((0, 1, 2, 3), r"1\.\.3 vertices"),
        ((), r"1\.\.3 vertices"),
        ((0, "a"), r"'a' is not a point index"),
        (5, r"sequence of point indices"),
    ],
)
def test_bad_simplex(simplex: object, message: str) -> None:
    with pytest.raises(InvalidConfiguration, match=message):
        is_empty(pentagon_center(), simplex)  # type: ignore[arg-type]


def test_degenerate_simplex_is_named() -> None:
    G = grid(3, 3)
    with pytest.raises(InvalidConfiguration, match=r"\(0, 4, 8\) is not a simplex: points 0 \(0, 0\)"):
        points_in_simplex(G, (8, 4, 0))
