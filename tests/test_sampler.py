"""The vertex sampler: every vertex it returns is certified, equal seeds give equal
samples, and it finds fractional vertices of the heptagon's cut polytope for every seed
(issue 16: random objectives alone found none in 300 LPs for two of four seeds)."""

from __future__ import annotations

from fractions import Fraction as F  # noqa: N817

import pytest

from geometry.errors import InvalidConfiguration
from geometry.named import convex_polygon, pentagon_center
from polytopes.builders import P2
from polytopes.constraint import Constraint, exact_rank
from polytopes.edge import build
from polytopes.polytope import Polytope
from polytopes.sampler import certify_vertex, sample_vertices


def independent_check(P: Polytope, x: tuple[F, ...]) -> bool:
    """x is a vertex: feasible, and the tight rows have rank n (without the sampler's code)."""
    cons = P.constraints
    if not all(c.is_satisfied_by(x) for c in cons):
        return False
    return exact_rank([list(c.coeffs) for c in cons if c.value(x) == c.rhs]) == len(x)


def test_sample_is_a_subset_of_the_vertices():
    P = build("P_rel", convex_polygon(6), cuts=["clique", "odd-cycle"])
    every = set(P.vertices)  # 65 vertices, 20 fractional (cdd)
    s = sample_vertices(P, lps=10, steps=10, seed=3)
    assert s.vertices and {v.point for v in s.vertices} <= every
    assert s.fractional and all(v.point in set(P.fractional_vertices) for v in s.fractional)
    assert sum(v.lp_hits for v in s.vertices) <= s.lps
    assert [v.point for v in s.vertices] == sorted(v.point for v in s.vertices)
    for v in s.vertices:
        assert v.lp_hits + v.walk_visits >= 1
        assert len(v.basis) == P.ambient_dimension and certify_vertex(P.constraints, v.point) == v.basis
        assert exact_rank([list(P.constraints[i].coeffs) for i in v.basis]) == P.ambient_dimension


def test_seeded_and_reproducible():
    P = P2(pentagon_center())
    a = sample_vertices(P, lps=8, steps=5, seed=7, prefer="new")
    b = sample_vertices(P, lps=8, steps=5, seed=7, prefer="new")
    assert a == b
    assert {v.point for v in a.vertices} <= set(P.vertices)


@pytest.mark.parametrize("seed", [0, 1])
def test_heptagon_fractional_vertices(seed):
    """P_rel + clique + odd-cycle + convex-polygon cuts of convex:7 (KITT §3.1)."""
    P = build("P_rel", convex_polygon(7), cuts=["clique", "odd-cycle", "convex-polygon"])
    s = sample_vertices(P, lps=20, steps=4, seed=seed)
    assert s.fractional
    for v in s.fractional:
        assert independent_check(P, v.point)


@pytest.mark.slow
@pytest.mark.parametrize("seed", range(2, 8))
def test_heptagon_fractional_vertices_every_seed(seed):
    P = build("P_rel", convex_polygon(7), cuts=["clique", "odd-cycle", "convex-polygon"])
    s = sample_vertices(P, seed=seed)
    assert s.fractional
    assert all(independent_check(P, v.point) for v in s.vertices)


def test_certify_vertex_rejects_non_vertices():
    sq = [
        Constraint((F(1), F(0)), F(1)),
        Constraint((F(0), F(1)), F(1)),
        Constraint((F(-1), F(0)), F(0)),
        Constraint((F(0), F(-1)), F(0)),
    ]
    assert certify_vertex(sq, (F(1), F(1))) == (0, 1)
    assert certify_vertex(sq, (F(1, 2), F(1))) is None  # on an edge
    assert certify_vertex(sq, (F(2), F(0))) is None  # outside
    eq = [*sq, Constraint((F(1), F(-1)), F(0), True)]
    assert certify_vertex(eq, (F(1), F(1))) == (4, 0)  # the equation comes first


def test_bad_arguments():
    P = P2(pentagon_center())
    with pytest.raises(InvalidConfiguration, match="H-polytope"):
        sample_vertices(Polytope.from_v("xy", [(0, 0), (1, 0)]))
    with pytest.raises(InvalidConfiguration, match="lps >= 0"):
        sample_vertices(P, lps=-1)
    with pytest.raises(InvalidConfiguration, match="objectives"):
        sample_vertices(P, objectives="gaussian")
    with pytest.raises(InvalidConfiguration, match="prefer"):
        sample_vertices(P, prefer="old")
