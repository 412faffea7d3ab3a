"""Named configurations: exact properties, reproducibility, spec parsing."""

from __future__ import annotations

import itertools
import shutil
import subprocess
from fractions import Fraction

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from geometry.configuration import PointConfiguration
from geometry.errors import InvalidConfiguration
from geometry.named import (
    NAMED,
    USAGE,
    by_name,
    convex_polygon,
    cube,
    cyclic,
    default_bound,
    ellipse,
    ellipse_points,
    grid,
    grid3,
    pentagon_center,
    polygon_center,
    random_3d,
    random_planar,
    random_uniform,
    simplex,
    unit_cube_random,
)
from geometry.predicates import all_orientations


def ccw_convex(A: PointConfiguration, order: list[int]) -> bool:
    """Every triple of ``order`` taken in cyclic order is counterclockwise."""
    return all(A.orientation(t) == 1 for t in itertools.combinations(order, 3))


@pytest.mark.parametrize("n", range(3, 21))
def test_convex_polygon(n: int) -> None:
    P = convex_polygon(n)
    assert P.n == n and P.name == f"convex:{n}"
    assert ccw_convex(P, list(range(n)))
    assert all(x * x + y * y == 1 for x, y in P.points)  # on the unit circle, exactly
    assert P.points[0] == (1, 0)
    for k in range(1, n):  # mirror symmetric in the x-axis
        assert P.points[n - k] == (P.points[k][0], -P.points[k][1])
    if n % 2 == 0:  # antipodes exact
        for k in range(n // 2):
            assert P.points[k + n // 2] == (-P.points[k][0], -P.points[k][1])


def test_convex_polygon_is_near_regular() -> None:
    import math

    P = convex_polygon(13)
    for k, (x, y) in enumerate(P.points):
        assert abs(float(x) - math.cos(2 * math.pi * k / 13)) < 1e-4
        assert abs(float(y) - math.sin(2 * math.pi * k / 13)) < 1e-4


def test_pentagon_center_order_type() -> None:
    A = pentagon_center()
    assert A.points == tuple(
        (Fraction(x), Fraction(y)) for x, y in [(0, 0), (10, 0), (3, 9), (-8, 6), (-8, -6), (3, -9)]
    )
    assert ccw_convex(A, [1, 2, 3, 4, 5])
    for i in range(1, 6):  # the center is strictly inside: left of every edge
        assert A.orientation((i, i % 5 + 1, 0)) == 1
    assert A.in_general_position
    # the same chirotope as the near-regular pentagon with its center
    assert all_orientations(A).tolist() == all_orientations(polygon_center(5)).tolist()


@pytest.mark.parametrize("k", [3, 5, 7, 13])
def test_polygon_center_odd(k: int) -> None:
    A = polygon_center(k)
    assert A.points[0] == (0, 0) and A.n == k + 1
    assert ccw_convex(A, list(range(1, k + 1)))
    assert all(A.orientation((i, i % k + 1, 0)) == 1 for i in range(1, k + 1))
    assert A.in_general_position


@pytest.mark.parametrize("k", [4, 6, 8])
def test_polygon_center_even_has_center_on_long_diagonals(k: int) -> None:
    A = polygon_center(k)
    for i in range(1, k // 2 + 1):
        assert A.orientation((0, i, i + k // 2)) == 0
    assert A.orientation((0, 1, 2)) == 1


def test_ellipse_points_lie_on_the_ellipse() -> None:
    r = Fraction(3, 4)
    for E in [
        ellipse(8),
        ellipse(8, seed=1),
        ellipse(11, seed=7),
        ellipse(5, ratio=Fraction(1, 2)),
    ]:
        ratio = Fraction(1, 2) if "ratio" in E.name else r
        assert all(x * x + (y / ratio) ** 2 == 1 for x, y in E.points)
        assert ccw_convex(E, list(range(E.n)))
    assert ellipse(8, seed=1) == ellipse(8, seed=1) != ellipse(8, seed=2)
    assert ellipse_points([Fraction(1, 2), None], Fraction(3, 4)).points == (
        (Fraction(3, 5), Fraction(3, 5)),
        (Fraction(-1), Fraction(0)),
    )


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: ellipse_points([0, 1], ratio=0.75), r"exact rational"),  # type: ignore[arg-type]
        (lambda: ellipse_points([0, 1], ratio=Fraction(-1)), r"must be positive"),
        (lambda: ellipse_points([0, 0.5]), r"parameter 1: 0\.5"),  # type: ignore[list-item]
        (lambda: ellipse_points([1, 1]), r"points 0 and 1 are equal"),
        (lambda: convex_polygon(2), r"n must be >= 3, got 2"),
        (lambda: grid(0, 3), r"grid width a must be >= 1"),
        (lambda: cube(True), r"must be an integer"),  # type: ignore[arg-type]
        (lambda: random_planar(7, seed=0, bound=3), r"could not draw 7 points in general position"),
        (
            lambda: random_planar(10, seed=0, bound=3, general_position=False),
            r"cannot draw 10 distinct",
        ),
    ],
)
def test_bad_arguments(call, message: str) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(InvalidConfiguration, match=message):
        call()


@pytest.mark.parametrize("n", [5, 40, 120])
def test_random_planar_general_position_and_reproducible(n: int) -> None:
    A = random_planar(n, seed=3)
    assert A.n == n and A.in_general_position
    assert random_planar(n, seed=3) == A and random_planar(n, seed=4) != A
    assert all(0 <= x < 10**6 and x.denominator == 1 for p in A.points for x in p)


def test_random_planar_general_position_at_scale() -> None:
    """The planar rejection test is O(m) per draw (parallel primitive directions): 5,000
    points in a few seconds, exactly in general position (first_degenerate_subset's own
    O(n^2 log n) search agrees); too many points are refused with a hint, gp=0 is instant."""
    A = random_planar(5000, seed=1)
    assert A.n == 5000 and A.in_general_position
    B = random_planar(3000, seed=1, bound=2000, general_position=False)
    assert not B.in_general_position  # 3000 points in a 2000^2 box have collinear triples
    with pytest.raises(InvalidConfiguration, match="gp=0"):
        by_name("random:20000")
    assert by_name("random:20000:gp=0").n == 20000


def test_random_planar_without_general_position_keeps_collinear_points() -> None:
    A = random_planar(9, seed=0, bound=3, general_position=False)
    assert set(A.points) == set(grid(3, 3).points)
    assert not A.in_general_position


@pytest.mark.parametrize("d, n", [(1, 6), (3, 25), (4, 9)])
def test_random_uniform_general_position(d: int, n: int) -> None:
    A = random_uniform(n, d, seed=1)
    assert A.d == d and A.n == n and A.in_general_position
    assert all(0 <= x < default_bound(d) for p in A.points for x in p)
    assert A.int64_safe()


def test_random_3d_and_unit_cube() -> None:
    A = random_3d(20, seed=2)
    assert A.d == 3 and A.in_general_position and A.name == "random3d:20:seed=2"
    U = unit_cube_random(20, seed=2)
    assert U.in_general_position
    assert all(0 <= x <= 1 and 10**6 % x.denominator == 0 for p in U.points for x in p)
    assert U == unit_cube_random(20, seed=2) != unit_cube_random(20, seed=3)


def test_cube_simplex_grid_cyclic() -> None:
    assert cube().n == 8 and cube(4).n == 16 and cube(1).n == 2
    assert set(cube(3).points) == set(itertools.product((Fraction(0), Fraction(1)), repeat=3))
    for d in (1, 2, 3, 5):
        S = simplex(d)
        assert S.n == d + 1 and S.normalized_volume(tuple(range(d + 1))) == 1
    assert grid(3, 4).n == 12 and grid(3, 4).points[4] == (1, 0)
    assert grid3(2, 3, 4).n == 24 and grid3(2, 3, 4).d == 3
    for n, d in [(8, 2), (9, 3), (7, 4)]:
        C = cyclic(n, d)
        assert C.in_general_position and C.n == n and C.d == d


SPECS = [
    ("pentagon-center", "pentagon-center", 6, 2),
    ("convex:7", "convex:7", 7, 2),
    ("polygon-center:13", "polygon-center:13", 14, 2),
    ("grid:3x3", "grid:3x3", 9, 2),
    ("grid:2x3x2", "grid:2x3x2", 12, 3),
    ("cube", "cube:3", 8, 3),
    ("cube:4", "cube:4", 16, 4),
    ("simplex:3", "simplex:3", 4, 3),
    ("cyclic:8:3", "cyclic:8:3", 8, 3),
    ("cyclic:6", "cyclic:6:2", 6, 2),
    ("random:12:seed=3", "random:12:seed=3", 12, 2),
    ("random:12", "random:12:seed=0", 12, 2),
    ("random:9:seed=1:bound=50", "random:9:seed=1:bound=50", 9, 2),
    ("random:7:d=4:seed=2", "random:7:d=4:seed=2", 7, 4),
    ("random:9:seed=0:bound=3:gp=0", "random:9:seed=0:bound=3:gp=0", 9, 2),
    ("random3d:10:seed=2", "random3d:10:seed=2", 10, 3),
    ("unit-cube:10:seed=4", "unit-cube:10:seed=4", 10, 3),
    ("ellipse:8", "ellipse:8", 8, 2),
    ("ellipse:8:ratio=1/2:seed=5", "ellipse:8:ratio=1/2:seed=5", 8, 2),
    ("Convex:5", "convex:5", 5, 2),
    ("mother", "mother", 6, 2),
    ("simplex-product:3:2", "simplex-product:3:2", 12, 5),
    ("star-polygon:8", "star-polygon:8:seed=0", 8, 2),
    ("star-polygon:9:seed=1:bound=50", "star-polygon:9:seed=1:bound=50", 9, 2),
]


@pytest.mark.parametrize("spec, name, n, d", SPECS)
def test_every_spec_parses(spec: str, name: str, n: int, d: int) -> None:
    A = by_name(spec)
    assert (A.name, A.n, A.d) == (name, n, d)
    assert by_name(A.name) == A


def test_every_family_has_a_spec_example() -> None:
    assert set(NAMED) == set(USAGE)
    covered = {spec.split(":")[0].lower() for spec, *_ in SPECS}
    assert covered == set(NAMED)


@pytest.mark.parametrize(
    "spec, message",
    [
        ("foo", r"unknown configuration 'foo'; valid names: pentagon-center, convex:N"),
        ("", r"unknown configuration ''"),
        ("convex", r"convex: wrong number of fields .* \(usage: convex:N\)"),
        ("convex:x", r"'x' is not an integer"),
        ("convex:2", r"n must be >= 3"),
        ("convex:7:seed=1", r"unknown option 'seed' \(options: denominator"),
        ("pentagon-center:5", r"wrong number of fields"),
        ("grid:3", r"grid: expected AxB or AxBxC, got '3'"),
        ("grid:3x3x3x3", r"expected AxB or AxBxC"),
        ("random:5:seed=a", r"'a' is not an integer"),
        ("ellipse:8:ratio=1/0", r"bad ratio"),
        ("cube:0", r"cube dimension d must be >= 1"),
    ],
)
def test_bad_specs(spec: str, message: str) -> None:
    with pytest.raises(InvalidConfiguration, match=message):
        by_name(spec)


def test_non_string_spec() -> None:
    with pytest.raises(InvalidConfiguration, match="is a string"):
        by_name(7)  # type: ignore[arg-type]


def _topcom_count(program: str, A: PointConfiguration) -> int:
    rows = ",".join("[" + ",".join(str(x) for x in p) + ",1]" for p in A.integer_points)
    out = subprocess.run([program], input=f"[{rows}]", capture_output=True, text=True, timeout=120)
    return int(out.stdout.strip().splitlines()[-1])


@pytest.mark.topcom
@pytest.mark.skipif(shutil.which("topcom-points2nalltriangs") is None, reason="TOPCOM missing")
def test_triangulation_counts_of_named_configurations() -> None:
    """TOPCOM: the 3x3 grid has 387 triangulations (64 fine), the 3-cube 74, the
    pentagon+center 16 (Tajima-Imai §2.5), the convex 8-gon Catalan(6) = 132."""
    assert _topcom_count("topcom-points2nalltriangs", grid(3, 3)) == 387
    assert _topcom_count("topcom-points2nallfinetriangs", grid(3, 3)) == 64
    assert _topcom_count("topcom-points2nalltriangs", cube(3)) == 74
    assert _topcom_count("topcom-points2nalltriangs", pentagon_center()) == 16
    assert _topcom_count("topcom-points2nalltriangs", convex_polygon(8)) == 132


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.integers(-4, 4), st.integers(-4, 4)), min_size=3, max_size=14, unique=True))
def test_first_degenerate_subset_is_the_first_collinear_triple(pts: list[tuple[int, int]]) -> None:
    """The planar O(n^2 log n) search returns the lexicographically first collinear triple."""
    from geometry.predicates import first_degenerate_subset

    A = PointConfiguration(pts)
    P = [tuple(int(x) for x in p) for p in A.int_array.tolist()]

    def collinear(t: tuple[int, ...]) -> bool:
        (a, b), (c, e), (f, g) = (P[i] for i in t)
        return (c - a) * (g - b) - (e - b) * (f - a) == 0

    first = next((t for t in itertools.combinations(range(A.n), 3) if collinear(t)), None)
    assert first_degenerate_subset(A) == first
