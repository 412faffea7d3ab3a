"""Tests of polytopes.polytope: exact H/V conversion, faces, projection, LP.

Reference values are textbook facts (Ziegler, Lectures on Polytopes, Lecture 0): the
d-cube has 2^d vertices and 2d facets, the d-cross-polytope 2d vertices and 2^d facets,
the d-simplex d+1 of each; the fractional stable-set polytope of a triangle
{x >= 0, x_i + x_j <= 1} has the vertex (1/2, 1/2, 1/2) (Nemhauser-Trotter half-integrality).
"""

from __future__ import annotations

import itertools
from collections.abc import Hashable
from fractions import Fraction as F  # noqa: N817
from typing import Any, cast

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from geometry.errors import CertificateRejected, InvalidConfiguration
from polytopes.polytope import (
    Constraint,
    Polytope,
    as_fraction,
    check_lp_certificate,
    exact_rank,
    exact_solve,
)

L3 = (1, 2, 3)
HALF = F(1, 2)


def le(labels, coeffs, rhs, name=None):
    return Constraint.from_dict(labels, coeffs, rhs, name=name)


def nonneg(labels):
    return [Constraint.from_dict(labels, {lab: 1}, 0, sense=">=") for lab in labels]


def cube_h(d=3):
    labels = tuple(range(1, d + 1))
    return Polytope.from_h(labels, nonneg(labels) + [le(labels, {i: 1}, 1) for i in labels])


def cube_v(d=3):
    return Polytope.from_v(tuple(range(1, d + 1)), itertools.product((0, 1), repeat=d))


def simplex_h():
    return Polytope.from_h(L3, [*nonneg(L3), le(L3, {1: 1, 2: 1, 3: 1}, 1)])


def cross_v():
    pts = [tuple(s * (i == j) for j in range(3)) for i in range(3) for s in (1, -1)]
    return Polytope.from_v(L3, pts)


def slab_with_equality():
    """x >= 0, x1+x2+x3 <= 1 and >= 1: the triangle, with its equation implicit."""
    rows = [*nonneg(L3), le(L3, {1: 1, 2: 1, 3: 1}, 1)]
    rows.append(Constraint.from_dict(L3, {1: 1, 2: 1, 3: 1}, 1, sense=">="))
    return Polytope.from_h(L3, rows)


def fstab_triangle():
    rows = nonneg(L3) + [le(L3, {i: 1, j: 1}, 1, name=f"edge{i}{j}") for i, j in ((1, 2), (1, 3), (2, 3))]
    return Polytope.from_h(L3, rows)


# (constructor, vertices, facet inequalities, equations, dimension): textbook values
REFERENCE = [
    ("cube-H", cube_h, 8, 6, 0, 3),
    ("cube-V", cube_v, 8, 6, 0, 3),
    ("4-cube-H", lambda: cube_h(4), 16, 8, 0, 4),
    ("simplex-H", simplex_h, 4, 4, 0, 3),
    ("cross-V", cross_v, 6, 8, 0, 3),
    ("triangle-implicit-eq", slab_with_equality, 3, 3, 1, 2),
    ("fstab-triangle", fstab_triangle, 5, 6, 0, 3),
]


@pytest.mark.parametrize(("name", "make", "nv", "nf", "ne", "dim"), REFERENCE, ids=[r[0] for r in REFERENCE])
def test_reference_counts(name, make, nv, nf, ne, dim):
    p = make()
    assert len(p.vertices) == nv
    assert len(p.facet_inequalities) == nf
    assert len(p.equations) == ne
    assert len(p.facets) == nf + ne
    assert p.dimension == dim
    assert p.is_bounded() and not p.is_empty()


@pytest.mark.parametrize(("name", "make", "nv", "nf", "ne", "dim"), REFERENCE, ids=[r[0] for r in REFERENCE])
def test_other_side_round_trip(name, make, nv, nf, ne, dim):
    """Recompute: build the other representation and come back; canonical forms agree."""
    p = make()
    q = Polytope.from_v(p.labels, p.vertices) if p.given == "H" else Polytope.from_h(p.labels, p.facets)
    assert q.vertices == p.vertices
    assert q.facets == p.facets
    assert q.dimension == p.dimension
    assert p.equals(q) and q.equals(p)


def test_cube_vertices_and_facets_exact():
    p = cube_h()
    assert set(p.vertices) == {tuple(F(x) for x in v) for v in itertools.product((0, 1), repeat=3)}
    expected = {(tuple(F(s * (i == j)) for j in range(3)), F(max(s, 0))) for i in range(3) for s in (1, -1)}
    assert {(c.coeffs, c.rhs) for c in p.facets} == expected
    assert cube_v().facets == p.facets


def test_cross_polytope_facets_are_sign_vectors():
    facets = {(c.coeffs, c.rhs) for c in cross_v().facets}
    assert facets == {(tuple(F(s) for s in signs), F(1)) for signs in itertools.product((1, -1), repeat=3)}


def test_implicit_equality_is_reported():
    p = slab_with_equality()
    (eq,) = p.equations
    assert eq.equality and eq.coeffs == (F(1), F(1), F(1)) and eq.rhs == 1
    assert p.dimension == 2
    # inequalities are reduced modulo the equation: no coefficient in the pivot column
    assert all(c.coeffs[0] == 0 for c in p.facet_inequalities)
    assert set(p.vertices) == {(F(1), F(0), F(0)), (F(0), F(1), F(0)), (F(0), F(0), F(1))}


def test_half_integral_vertex():
    p = fstab_triangle()
    res = p.is_integral()
    assert res.integral is False
    assert res.fractional_vertices == ((HALF, HALF, HALF),)
    assert p.fractional_vertices == ((HALF, HALF, HALF),)
    assert len(res.integral_vertices) == 4
    assert cube_h().is_integral().integral is True


def test_facet_names_survive_canonicalization():
    names = {c.name for c in fstab_triangle().facets}
    assert {"edge12", "edge13", "edge23"} <= names


def test_containment_and_witness():
    frac = fstab_triangle()
    hull = Polytope.from_v(L3, frac.integral_vertices)
    assert frac.contains(hull)
    assert not hull.contains(frac)
    assert frac.non_containment_witness(hull) is None
    witness = hull.non_containment_witness(frac)
    assert witness is not None
    point, violated = witness
    assert point == (HALF, HALF, HALF) and witness.kind == "vertex"
    assert violated.coeffs == (F(1), F(1), F(1)) and violated.rhs == 1  # the clique inequality
    assert not violated.is_satisfied_by(point)
    assert frac.contains({1: HALF, 2: HALF, 3: HALF})
    assert not frac.contains((1, 1, 0))
    assert [c.name for c in frac.violated_constraints((1, 1, 0))] == ["edge12"]
    assert hull.contains(hull) and not hull.equals(frac)


def test_containment_with_permuted_labels():
    p = cube_h()
    q = Polytope.from_v((3, 1, 2), [(0, 0, 0), (1, 0, 0), (0, 1, 1)])
    assert p.contains(q)
    r = Polytope.from_v((3, 1, 2), [(2, 0, 0)])
    point, _ = p.non_containment_witness(r)
    assert point == (F(0), F(0), F(2))  # reported in p's coordinate order


def test_containment_of_unbounded():
    orthant = Polytope.from_h(L3, nonneg(L3))
    assert orthant.vertices == ((F(0), F(0), F(0)),) and len(orthant.rays) == 3
    assert orthant.contains(cube_h()) and not cube_h().contains(orthant)
    assert cube_h().non_containment_witness(orthant).kind == "ray"


def test_faces_of_cube():
    cube = cube_h()
    f = cube.face(le(L3, {1: 1, 2: 1}, 2))
    assert f.valid and f.dimension == 1 and not f.is_facet
    assert set(f.vertices) == {(F(1), F(1), F(0)), (F(1), F(1), F(1))}
    f = cube.face(le(L3, {1: 1}, 1))
    assert f.valid and f.is_facet and f.dimension == 2 and len(f.tight_vertices) == 4
    f = cube.face(le(L3, {1: 1}, HALF))
    assert not f.valid and f.dimension is None and not f.is_facet and f.max_value == 1
    assert len(f.violated_by) == 4 and f.vertices == ()
    f = cube.face(le(L3, {1: 1, 2: 1, 3: 1}, 5))
    assert f.valid and f.dimension == -1 and f.max_value == 3
    f = cube.face(le(L3, {1: 1, 2: 1, 3: 1}, 3))
    assert f.valid and f.dimension == 0


def test_face_in_lower_dimensional_polytope():
    p = slab_with_equality()
    f = p.face(Constraint.from_dict(L3, {1: 1}, 0, sense=">="))
    assert f.valid and f.is_facet and f.dimension == 1
    eq = p.face(Constraint.from_dict(L3, {1: 1, 2: 1, 3: 1}, 1, sense="=="))
    assert eq.valid and eq.dimension == 2 and not eq.is_facet


@pytest.mark.parametrize(
    ("make", "keep"),
    [
        (cube_h, (3, 1)),
        (simplex_h, (1, 2)),
        (slab_with_equality, (2, 3)),
        (fstab_triangle, (1, 2)),
        (cross_v, (1, 2)),
    ],
)
def test_projection_methods_agree(make, keep):
    a = make().project(keep, method="vertices")
    b = make().project(keep, method="elimination")
    assert a.origin == "project:vertices" and b.origin == "project:elimination"
    assert a.labels == b.labels == keep
    assert a.facets == b.facets  # canonical forms compared exactly
    assert a.vertices == b.vertices
    assert a.equals(b)


def test_projection_auto_and_values():
    p = slab_with_equality()
    proj = p.project((1, 2))
    assert proj.origin == "project:vertices"  # small: vertices
    assert set(proj.vertices) == {(F(1), F(0)), (F(0), F(1)), (F(0), F(0))}
    assert proj.dimension == 2
    assert cube_v().project((2,), "elimination").vertices == ((F(0),), (F(1),))


def test_lp_exact_values():
    p = fstab_triangle()
    res = p.optimize({1: 1, 2: 1, 3: 1}, sense="max")
    assert res.status == "optimal" and res.value == F(3, 2) and res.guarantee == "exact-cdd"
    assert res.vertex == (HALF, HALF, HALF)
    res.check()
    res = p.optimize((1, -2, 1), sense="min")
    assert res.value == -2 and res.vertex == (F(0), F(1), F(0))
    res.check()
    hull = Polytope.from_v(L3, p.integral_vertices)
    vres = hull.optimize({1: 1, 2: 1, 3: 1})
    assert vres.guarantee == "exact-vertices" and vres.value == 1


def test_lp_statuses():
    orthant = Polytope.from_h(L3, nonneg(L3))
    assert orthant.optimize({1: 1}).status == "unbounded"
    assert orthant.optimize({1: 1}, "min").value == 0
    empty = Polytope.from_h(L3, [le(L3, {1: 1}, -1), *nonneg(L3)])
    assert empty.is_empty() and empty.dimension == -1 and empty.vertices == ()
    assert empty.optimize({1: 1}).status == "infeasible"
    assert empty.facets == (Constraint((F(0), F(0), F(0)), F(-1)),)
    assert Polytope.from_h(L3, []).optimize({1: 0}).value == 0


def _random_packing(seed, n=6, m=10):
    import random

    rng = random.Random(seed)
    labels = tuple(range(n))
    rows = nonneg(labels) + [le(labels, {i: 1}, 1) for i in labels]
    for _ in range(m):
        support = rng.sample(labels, rng.randint(2, 4))
        rows.append(le(labels, {i: rng.randint(1, 3) for i in support}, rng.randint(1, 4)))
    objective = {i: F(rng.randint(-2, 5), rng.randint(1, 3)) for i in labels}
    return Polytope.from_h(labels, rows), objective


@pytest.mark.parametrize("seed", range(8))
@pytest.mark.parametrize("sense", ["max", "min"])
def test_highs_path_matches_cdd(seed, sense):
    p, obj = _random_packing(seed)
    exact = p.optimize(obj, sense, method="cdd")
    forced = p.optimize(obj, sense, method="highs")
    assert forced.value == exact.value
    assert forced.guarantee in ("highs+exact-check", "exact-cdd")
    if forced.guarantee == "highs+exact-check":
        assert forced.vertex in p.vertices
        forced.check()
    assert sum(a * x for a, x in zip(forced.objective, forced.vertex, strict=True)) == forced.value


def test_highs_path_on_equality_and_fallback():
    p = slab_with_equality()
    res = p.optimize({1: 1, 2: 2, 3: 3}, "max", method="highs")
    assert res.value == 3 and res.guarantee == "highs+exact-check"
    res.check()
    orthant = Polytope.from_h(L3, nonneg(L3))
    res = orthant.optimize({1: 1}, method="highs")
    assert res.status == "unbounded" and res.guarantee == "exact-cdd" and "HiGHS" in res.note


def test_certificate_checker_rejects_bad_duals():
    p = fstab_triangle()
    res = p.optimize({1: 1, 2: 1, 3: 1})
    bad = tuple(y + 1 if i == 0 else y for i, y in enumerate(res.duals))
    with pytest.raises(CertificateRejected, match=r"objective|gap|negative"):
        check_lp_certificate(res.constraints, res.objective, "max", res.vertex, bad)
    with pytest.raises(CertificateRejected, match="violates constraint 3"):
        check_lp_certificate(res.constraints, res.objective, "max", (F(1), F(1), F(0)), res.duals)


def test_intersect_adds_cuts():
    cube = cube_h()
    cut = le(L3, {1: 1, 2: 1}, 1, name="cut")
    q = cube.intersect([cut])
    assert q.given == "H" and len(q.vertices) == 6
    assert "cut" in {c.name for c in q.facets}
    assert cube.contains(q) and not q.contains(cube)
    assert len(cube.vertices) == 8  # the original is unchanged


def test_immutable():
    p = cube_h()
    with pytest.raises(AttributeError, match="immutable"):
        p._h = ()
    with pytest.raises(AttributeError):
        p.facets[0].rhs = F(3)


def test_exact_linear_algebra():
    assert exact_rank([[F(1), F(2), F(3)], [F(2), F(4), F(6)], [F(0), F(1), F(0)]]) == 2
    assert exact_solve([[F(2), F(1)], [F(1), F(3)]], [F(3), F(5)]) == (F(4, 5), F(7, 5))
    assert exact_solve([[F(1), F(2)], [F(2), F(4)]], [F(1), F(1)]) is None


@pytest.mark.parametrize(
    ("build", "message"),
    [
        # deliberately ill-typed input: the runtime checks reject what the annotations forbid
        (lambda: Constraint(cast(Any, (0.5, 1)), F(1)), "float"),
        (lambda: Constraint((F(1), F(1)), cast(Any, float("nan"))), "float"),
        (lambda: Constraint(cast(Any, (True, 1)), F(1)), "bool"),
        (lambda: Constraint.from_dict("ab", {"c": 1}, 1), "unknown label 'c'"),
        (lambda: Polytope.from_h("ab", [Constraint((F(1), F(1), F(1)), F(1))]), "3 coefficients, expected 2"),
        (lambda: Polytope.from_h(("a", "a"), []), "duplicate coordinate label 'a'"),
        (lambda: Polytope.from_h((), []), "at least one coordinate"),
        (lambda: Polytope.from_v("ab", [(1, 2, 3)]), "vertex 0 has 3 coordinates"),
        (lambda: Polytope.from_v("ab", [], rays=[(1, 0)]), "needs a point"),
        (lambda: Polytope.from_v("ab", [{"z": 1}]), "unknown label 'z'"),
        (lambda: cube_h().project((9,)), "unknown label 9"),
        (lambda: cube_h().project((1, 1)), "distinct"),
        (lambda: cube_h().optimize({1: 1}, sense="maximize"), "sense"),
        (lambda: cube_h().contains(Polytope.from_v("xyz", [(0, 0, 0)])), "different coordinates"),
        (lambda: as_fraction("one"), "not a rational"),
    ],
)
def test_bad_inputs(build, message):
    with pytest.raises(InvalidConfiguration, match=message):
        build()


# ---------------------------------------------------------------- hypothesis properties
points_2d_3d = st.integers(2, 3).flatmap(
    lambda d: st.lists(st.tuples(*[st.integers(-3, 3)] * d), min_size=1, max_size=9)
)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(points_2d_3d)
def test_v_to_h_to_v(points):
    d = len(points[0])
    labels = tuple("xyz"[:d])
    p = Polytope.from_v(labels, points)
    q = Polytope.from_h(labels, p.facets)
    assert q.vertices == p.vertices
    assert set(p.vertices) <= {tuple(F(x) for x in pt) for pt in points}
    for v in p.vertices:
        assert all(c.is_satisfied_by(v) for c in p.facets)
    for c in p.facet_inequalities:  # every facet is tight at >= dim vertices, and is a facet
        assert p.face(c).is_facet
    assert q.facets == p.facets  # canonical, and cdd's V->H output was irredundant
    assert p.contains(p) and p.contains(q) and q.contains(p)
    assert (
        q.dimension
        == p.dimension
        == exact_rank([tuple(F(a - b) for a, b in zip(pt, points[0], strict=True)) for pt in points])
    )


@settings(max_examples=25, deadline=None)
@given(points_2d_3d, st.lists(st.integers(-3, 3), min_size=3, max_size=3))
def test_lp_over_vertices_matches_cdd(points, obj):
    d = len(points[0])
    labels = tuple("xyz"[:d])
    p = Polytope.from_v(labels, points)
    q = Polytope.from_h(labels, p.facets)
    for sense in ("max", "min"):
        a = p.optimize(obj[:d], sense)
        b = q.optimize(obj[:d], sense)
        assert a.value == b.value
        b.check()


def test_unbounded_v_input_with_rays_and_lines():
    """conv{(0,0,0),(1,0,0),(2,0,0)} + cone{(0,1,0),(0,2,0)} + span{(0,0,1)}: a half-strip
    times a line; redundant generators are removed and the H side agrees."""
    p = Polytope.from_v(L3, [(0, 0, 0), (1, 0, 0), (2, 0, 0)], rays=[(0, 1, 0), (0, 2, 0)], lines=[(0, 0, 1)])
    assert p.vertices == ((F(0), F(0), F(0)), (F(2), F(0), F(0)))
    assert p.rays == ((F(0), F(1), F(0)),) and p.lines == ((F(0), F(0), F(1)),)
    assert p.dimension == 3 and not p.is_bounded()
    assert {(c.coeffs, c.rhs) for c in p.facets} == {
        ((F(-1), F(0), F(0)), F(0)),
        ((F(1), F(0), F(0)), F(2)),
        ((F(0), F(-1), F(0)), F(0)),
    }
    q = Polytope.from_h(L3, p.facets)
    assert q.vertices == p.vertices and q.rays == p.rays and q.lines == p.lines
    assert q.equals(p)
    assert p.optimize({3: 1}).status == "unbounded" and p.optimize({1: 1}).value == 2
    with pytest.raises(InvalidConfiguration, match="lines"):
        p.is_integral()


def test_whole_space_and_halfspace():
    space = Polytope.from_h(L3, [])
    assert space.vertices == ((F(0), F(0), F(0)),) and len(space.lines) == 3
    assert space.dimension == 3 and space.facets == ()
    half = Polytope.from_h(L3, nonneg(L3)[:1])
    assert half.rays == ((F(1), F(0), F(0)),) and len(half.lines) == 2
    assert half.contains(cube_h()) and not cube_h().contains(half)


def test_v_input_redundant_non_01_points():
    pts = [(0, 0), (4, 0), (0, 4), (1, 1), (2, 2), (2, 0), (3, 1)]
    p = Polytope.from_v("xy", pts)
    assert p.vertices == ((F(0), F(0)), (F(0), F(4)), (F(4), F(0)))
    assert p.dimension == 2 and len(p.facets) == 3


def test_equality_of_differently_written_systems():
    """Scaled, duplicated and equation-shifted rows give the same canonical facets."""
    a = slab_with_equality()
    rows = [
        Constraint((F(2), F(2), F(2)), F(2), equality=True),
        Constraint((F(-3), F(0), F(0)), F(0)),
        Constraint((F(1), F(0), F(1)), F(1)),  # x2 >= 0 written modulo the equation
        Constraint((F(1), F(1), F(0)), F(1)),  # x3 >= 0 written modulo the equation
        Constraint((F(-1), F(0), F(0)), F(5)),  # redundant
    ]
    b = Polytope.from_h(L3, rows)
    assert b.facets == a.facets and b.equals(a)


@settings(max_examples=30, deadline=None)
@given(
    st.lists(st.tuples(*[st.integers(-3, 3)] * 3), min_size=1, max_size=8), st.sampled_from(["xy", "zx", "y"])
)
def test_projection_methods_agree_on_random_polytopes(points, keep):
    p = Polytope.from_v("xyz", points)
    by_vertices = p.project(tuple(keep), method="vertices")
    by_elimination = Polytope.from_h("xyz", p.facets).project(tuple(keep), method="elimination")
    assert by_vertices.facets == by_elimination.facets
    assert by_vertices.vertices == by_elimination.vertices


def test_auto_uses_highs_for_large_systems():
    import random

    rng = random.Random(7)
    labels = tuple(range(30))
    rows = nonneg(labels) + [le(labels, {i: 1}, 1) for i in labels]
    while len(rows) <= 2000:
        support = rng.sample(labels, 3)
        rows.append(le(labels, {i: rng.randint(1, 3) for i in support}, rng.randint(2, 5)))
    p = Polytope.from_h(labels, rows)
    res = p.optimize({i: F(rng.randint(1, 5), rng.randint(1, 3)) for i in labels})
    assert res.status == "optimal" and res.guarantee == "highs+exact-check"
    res.check()  # exact: feasibility of all 2001 rows and the dual certificate


def test_highs_fallback_when_exact_snap_fails(monkeypatch):
    import polytopes.lp as mod

    monkeypatch.setattr(mod, "exact_solve", lambda matrix, rhs: None)
    res = fstab_triangle().optimize({1: 1, 2: 1, 3: 1}, method="highs")
    assert res.guarantee == "exact-cdd" and res.value == F(3, 2)
    assert "singular" in res.note


@settings(max_examples=40, deadline=None)
@given(
    st.lists(
        st.tuples(st.integers(-3, 3), st.integers(-3, 3), st.integers(-3, 3), st.integers(-4, 6)),
        max_size=6,
    )
)
def test_h_input_vertices_are_certified(rows):
    """Random (redundant, possibly degenerate or empty) H-systems inside a box: every vertex
    satisfies all rows and is tight at 3 linearly independent ones; H->V->H agrees."""
    box = [le(L3, {i: 1}, 2) for i in L3] + [Constraint.from_dict(L3, {i: 1}, -2, sense=">=") for i in L3]
    cons = [Constraint((a, b, c), r) for a, b, c, r in rows] + box
    p = Polytope.from_h(L3, cons)
    for v in p.vertices:
        assert all(c.is_satisfied_by(v) for c in cons)
        assert exact_rank([c.coeffs for c in cons if c.value(v) == c.rhs]) == 3
    if p.vertices:
        q = Polytope.from_v(L3, p.vertices)
        assert q.facets == p.facets and q.dimension == p.dimension
    else:
        assert p.is_empty() and p.dimension == -1


@pytest.mark.parametrize("sense", ["max", "min"])
def test_highs_fixed_column_from_two_inequalities(sense):
    """x1 <= 1 and x1 >= 1 fix x1; the certificate must use the bound with the right sign."""
    rows = [*nonneg(L3), le(L3, {1: 1}, 1), Constraint.from_dict(L3, {1: 1}, 1, sense=">=")]
    rows += [le(L3, {2: 1, 3: 1}, 1)]
    p = Polytope.from_h(L3, rows)
    objectives: tuple[dict[Hashable, object], ...] = ({1: 3, 2: 1}, {1: -3, 3: 1})
    for obj in objectives:
        res = p.optimize(obj, sense, method="highs")
        assert res.value == p.optimize(obj, sense, method="cdd").value
        assert res.guarantee == "highs+exact-check"
        res.check()
