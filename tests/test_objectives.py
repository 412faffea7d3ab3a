"""Objectives of Tajima-Imai §3 as exact data: SqrtSum arithmetic, measures, costs, keys."""

from __future__ import annotations

import itertools
import math
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from formulations.bottleneck import aspect_ratio_data, bottleneck_keys, levels_from_floats
from formulations.objectives import (
    SqrtSum,
    angle_badness,
    aspect_ratio,
    badness_to_angle,
    exact_sort,
    linear_cost,
    squared_circumradius,
    squared_volume,
)
from geometry.configuration import PointConfiguration
from geometry.empty import empty_simplices
from geometry.errors import InvalidConfiguration
from geometry.named import cube, random_uniform

# ---------------------------------------------------------------------------- SqrtSum


def test_sqrtsum_exact_zero_and_signs() -> None:
    assert (SqrtSum.sqrt(2) + SqrtSum.sqrt(8) - SqrtSum.sqrt(18)).sign() == 0
    assert (SqrtSum.sqrt(Fraction(1, 2)) - SqrtSum.sqrt(2) / 2).is_zero()
    # sqrt(10^12 + 1) - 10^6 = 5e-7 > 0: invisible to a float sum
    tiny = SqrtSum.sqrt(10**12 + 1) - 10**6
    assert tiny.sign() == 1
    assert (10**6 - SqrtSum.sqrt(10**12 + 1)).sign() == -1
    # sqrt(2)+sqrt(3) vs sqrt(5+2 sqrt 6) is an identity; vs sqrt(10) is smaller
    assert (SqrtSum.sqrt(2) + SqrtSum.sqrt(3)).compare(SqrtSum.sqrt(10)) == -1
    assert ((SqrtSum.sqrt(2) + SqrtSum.sqrt(3)) * (SqrtSum.sqrt(2) + SqrtSum.sqrt(3))).compare(
        5 + 2 * SqrtSum.sqrt(6)
    ) == 0


def test_sqrtsum_rational_value_and_reduction() -> None:
    s = SqrtSum.sqrt(12) - SqrtSum.sqrt(3)  # = sqrt 3
    assert s.rational_value() is None
    assert len(s.reduced().terms) == 1
    assert (SqrtSum.sqrt(Fraction(9, 4)) + 1).rational_value() == Fraction(5, 2)
    with pytest.raises(ValueError, match="negative radicand"):
        SqrtSum.sqrt(-1)


@settings(max_examples=60, deadline=None)
@given(
    st.lists(st.tuples(st.integers(0, 50), st.integers(-5, 5)), min_size=1, max_size=6),
    st.lists(st.tuples(st.integers(0, 50), st.integers(-5, 5)), min_size=1, max_size=6),
)
def test_sqrtsum_compare_is_antisymmetric_and_matches_floats(
    a: list[tuple[int, int]], b: list[tuple[int, int]]
) -> None:
    x, y = SqrtSum(a), SqrtSum(b)
    s = x.compare(y)
    assert s == -y.compare(x)
    diff = float(x) - float(y)
    if abs(diff) > 1e-9:
        assert s == (1 if diff > 0 else -1)
    lo, hi = (x - y).interval(80)
    assert lo <= hi
    if s == 0:
        assert lo <= 0 <= hi


def test_exact_sort_groups_equal_values() -> None:
    vals = [SqrtSum.sqrt(8), SqrtSum.sqrt(2) * 2, SqrtSum.rational(3), SqrtSum.sqrt(2) + 1]
    order, level = exact_sort(vals)
    assert level == [1, 1, 2, 0]
    assert order[0] == 3


# ---------------------------------------------------------------------------- measures


def test_squared_volumes_and_circumradius() -> None:
    A = PointConfiguration([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
    assert squared_volume(A, (0, 1)) == 1
    assert squared_volume(A, (1, 2, 3)) == Fraction(3, 4)  # area sqrt(3)/2
    assert squared_volume(A, (0, 1, 2, 3)) == Fraction(1, 36)
    assert squared_circumradius(A, (0, 1, 2, 3)) == Fraction(3, 4)


def test_aspect_ratio_known_values() -> None:
    # the regular tetrahedron has rational coordinates: R/r = 3 exactly
    reg = PointConfiguration([[0, 0, 0], [1, 1, 0], [1, 0, 1], [0, 1, 1]])
    assert aspect_ratio(reg, (0, 1, 2, 3)).rational_value() == 3
    # right isosceles triangle: R/r = 1 + sqrt 2
    tri = PointConfiguration([[0, 0], [1, 0], [0, 1]])
    assert aspect_ratio(tri, (0, 1, 2)).compare(1 + SqrtSum.sqrt(2)) == 0
    # scale and translation invariance
    big = PointConfiguration([[3, 5], [3 + 7, 5], [3, 5 + 7]])
    assert aspect_ratio(big, (0, 1, 2)).compare(aspect_ratio(tri, (0, 1, 2))) == 0


@pytest.mark.parametrize("d, n", [(2, 12), (3, 9)])
def test_vectorized_aspect_ratio_equals_exact(d: int, n: int) -> None:
    A = random_uniform(n, d, seed=3, bound=1000)
    simps = list(empty_simplices(A))[:60]
    N, G, D = aspect_ratio_data(A, np.array(simps))
    for j, s in enumerate(simps):
        vec = SqrtSum((Fraction(int(N[j]) * int(g), 4 * int(D[j]) ** 4), 1) for g in G[j])
        assert vec.compare(aspect_ratio(A, s)) == 0, s


def test_angle_badness() -> None:
    tri = PointConfiguration([[0, 0], [4, 0], [0, 3]])  # 3-4-5 triangle, smallest angle opposite 3
    b = angle_badness(tri, (0, 1, 2), "plane")
    assert b.rational_value() == Fraction(16, 25)  # cos^2 = (4/5)^2
    assert badness_to_angle(float(b), "plane") == pytest.approx(math.degrees(math.atan2(3, 4)))
    reg = PointConfiguration([[0, 0, 0], [1, 1, 0], [1, 0, 1], [0, 1, 1]])
    assert angle_badness(reg, (0, 1, 2, 3), "dihedral").rational_value() == Fraction(1, 9)  # cos = 1/3
    omega = badness_to_angle(float(angle_badness(reg, (0, 1, 2, 3), "solid")), "solid")
    assert omega == pytest.approx(math.acos(23 / 27))  # solid angle of the regular tetrahedron
    with pytest.raises(InvalidConfiguration, match="plane angles are for triangles"):
        angle_badness(reg, (0, 1, 2, 3), "plane")


def test_bottleneck_keys_ties_and_levels() -> None:
    grid = PointConfiguration([[x, y] for x in range(3) for y in range(3)])
    simps = list(empty_simplices(grid))  # 32 unimodular triangles of two shapes, many ties
    assert len(simps) == 32
    for objective in ("max-aspect-ratio", "min-angle"):
        keys = bottleneck_keys(grid, simps, objective)
        assert keys.n_levels == 2  # right isosceles (1, 1, sqrt 2) and obtuse (1, sqrt 2, sqrt 5)
        for a, b in itertools.combinations(range(len(simps)), 2):
            c = keys.key(a).compare(keys.key(b))
            assert (keys.level[a] > keys.level[b]) == (c > 0) and (keys.level[a] == keys.level[b]) == (c == 0)
    keys = bottleneck_keys(grid, simps, "min-angle")
    assert sorted({round(v, 9) for v in keys.display}) == [round(math.degrees(math.atan2(1, 3)), 9), 45.0]
    vals = np.array([1.0, 1.0 + 1e-15, 2.0])
    lev = levels_from_floats(
        vals, 1e-12, lambda j: [SqrtSum.rational(1), SqrtSum.rational(1), SqrtSum.rational(2)][j]
    )
    assert lev == [0, 0, 1]
    with pytest.raises(InvalidConfiguration, match="not a bottleneck objective"):
        bottleneck_keys(grid, simps, "weight")


# ---------------------------------------------------------------------------- linear costs


def test_weight_cost_is_total_edge_length() -> None:
    sq = PointConfiguration([[0, 0], [1, 0], [1, 1], [0, 1], ["1/2", "1/3"]])
    simps = [(0, 1, 4), (1, 2, 4), (2, 3, 4), (0, 3, 4)]
    c = linear_cost(sq, simps, "weight")
    expected = 4 + sum((SqrtSum.sqrt(squared_volume(sq, (i, 4))) for i in range(4)), SqrtSum())
    assert c.total(range(4)).compare(expected) == 0


def test_weight_cost_in_3d_is_total_triangle_area() -> None:
    C = cube(3)
    from geometry.triangulation import Triangulation

    T = Triangulation.placing(C)
    simps = sorted(T.simplices)
    c = linear_cost(C, simps, "weight")
    faces = {f for s in simps for f in itertools.combinations(s, 3)}
    expected = sum((SqrtSum.sqrt(squared_volume(C, f)) for f in faces), SqrtSum())
    assert c.total(range(len(simps))).compare(expected) == 0


def test_cost_bounds_are_rigorous() -> None:
    A = random_uniform(14, 2, seed=5)
    simps = list(empty_simplices(A))
    c = linear_cost(A, simps, "weight")
    lo, hi, D = c.bounds(40)
    for j in range(0, len(simps), 7):
        v = c.exact(j)
        assert v.compare(Fraction(lo[j], D)) >= 0 and v.compare(Fraction(hi[j], D)) <= 0
        assert Fraction(hi[j] - lo[j], D) < Fraction(1, 2**35)


def test_rational_and_user_costs() -> None:
    sq = PointConfiguration([[0, 0], [1, 0], [1, 1], [0, 1]])
    simps = [(0, 1, 2), (0, 2, 3), (0, 1, 3), (1, 2, 3)]
    assert linear_cost(sq, simps, "cardinality").is_rational
    mx = linear_cost(sq, simps, "max-cardinality")
    assert mx.sense == "max" and mx.report(mx.total([0, 1])).rational_value() == 2
    u = linear_cost(sq, simps, {(0, 2, 1): "1/3", (1, 2, 3): 0.5})
    assert u.rational(0) == Fraction(1, 3) and u.rational(3) == Fraction(1, 2) and u.rational(1) == 0


@pytest.mark.parametrize(
    "objective, message",
    [
        ({(0, 1, 9): 1}, r"names \(0, 1, 9\), which is not a variable"),
        ({(0, 1, 2): "x"}, r"cost of \(0, 1, 2\) is not a number"),
        ({(0, 1, 2): float("nan")}, "not finite"),
        ("volume", "unknown objective 'volume'"),
        ("min-angle", "is a bottleneck objective"),
    ],
)
def test_bad_objectives(objective: object, message: str) -> None:
    sq = PointConfiguration([[0, 0], [1, 0], [1, 1], [0, 1]])
    with pytest.raises(InvalidConfiguration, match=message):
        linear_cost(sq, [(0, 1, 2), (0, 2, 3)], objective)  # type: ignore[arg-type]


def test_aspect_ratio_levels_with_huge_coordinates() -> None:
    """Coordinates beyond the float range take the exact path and give the same levels."""
    A = random_uniform(9, 2, seed=8, bound=1000)
    big = PointConfiguration([[x * 10**160 + 1 for x in p] for p in A.points])
    simps = list(empty_simplices(A))
    small = bottleneck_keys(A, simps, "max-aspect-ratio").level
    huge = bottleneck_keys(big, simps, "max-aspect-ratio")
    assert huge.level == small and all(math.isfinite(v) for v in huge.display)
