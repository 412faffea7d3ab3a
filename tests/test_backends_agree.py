"""The external enumeration backends (lrs and Normaliz) agree exactly with cddlib.

Every test runs once per backend and compares its answer with cddlib's on the same
polytope, so either program being wrong fails it.  Reference values: pentagon+center P2
has 17 vertices, 16 integral (Tajima-Imai §2.5), its fine P2 12 vertices, 11 integral; the
convex hexagon's P_rel with clique, odd-cycle and convex-polygon cuts has 45 vertices, all
integral (Kyoda et al.: = P_ind); the d-cube has 2^d vertices and 2d facets.  The
backend-specific parts (file formats, errors, time limits, the auto rule) are in
tests/test_lrs.py and tests/test_normaliz.py.
"""

from __future__ import annotations

import itertools
from fractions import Fraction as F  # noqa: N817

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from geometry.named import convex_polygon, pentagon_center, random_3d, random_planar
from polytopes.builders import P2
from polytopes.constraint import Constraint
from polytopes.edge import P_ind, build
from polytopes.lrs import lrs_available
from polytopes.normaliz import normaliz_available
from polytopes.polytope import Polytope

BACKENDS = [
    pytest.param(
        "lrs", marks=pytest.mark.skipif(not lrs_available(), reason="lrs (lrslib) is not installed")
    ),
    pytest.param(
        "normaliz", marks=pytest.mark.skipif(not normaliz_available(), reason="normaliz is not installed")
    ),
]


@pytest.fixture(params=BACKENDS)
def backend(request: pytest.FixtureRequest) -> str:
    return str(request.param)


def assert_same_vertices(P: Polytope, backend: str) -> Polytope:
    c, other = P.with_backend("cdd"), P.with_backend(backend)
    assert other.backend == backend and c.backend == "cdd"
    assert other.vertices == c.vertices
    assert other.rays == c.rays and other.lines == c.lines
    return other


def assert_same_facets(P: Polytope, backend: str) -> Polytope:
    """Facets of the V-polytope through the backend equal cdd's, and also the H side's."""
    V = Polytope.from_v(P.labels, P.vertices, P.rays, P.lines)
    c, other = V.with_backend("cdd"), V.with_backend(backend)
    assert other.facets == c.facets
    assert [(f.coeffs, f.rhs, f.equality) for f in other.facets] == [
        (f.coeffs, f.rhs, f.equality) for f in P.facets
    ]
    return other


# ------------------------------------------------------------------ the paper's values
def test_pentagon_center_p2_17_vertices(backend: str) -> None:
    P = P2(pentagon_center())
    other = assert_same_vertices(P, backend)
    assert len(other.vertices) == 17 and len(other.integral_vertices) == 16
    integ = other.is_integral()
    assert integ.fractional_vertices and all(x in (0, F(1, 2), 1) for x in integ.fractional_vertices[0])
    assert_same_facets(P, backend)


def test_pentagon_center_fine_p2_12_vertices(backend: str) -> None:
    other = assert_same_vertices(P2(pentagon_center(), fine=True), backend)
    assert len(other.vertices) == 12 and len(other.integral_vertices) == 11


def test_hexagon_cut_polytopes(backend: str) -> None:
    A = convex_polygon(6)
    some = build("P_rel", A, cuts=["clique", "odd-cycle"])
    other = assert_same_vertices(some, backend)
    assert other.fractional_vertices  # clique + odd-cycle cuts are not enough
    assert_same_facets(some, backend)
    full = build("P_rel", A, cuts=["clique", "odd-cycle", "convex-polygon"])
    other = assert_same_vertices(full, backend)
    assert len(other.vertices) == 45 and other.is_integral().integral
    ind = P_ind(A).with_backend(backend)  # V-described: the backend computes its facets
    assert ind.facets == P_ind(A).facets
    assert Polytope.from_h(ind.labels, ind.facets).equals(full)


@pytest.mark.parametrize("d", [3, 5])
def test_cube(d: int, backend: str) -> None:
    labels = tuple(range(d))
    rows = [Constraint.from_dict(labels, {i: 1}, 0, sense=">=") for i in labels]
    rows += [Constraint.from_dict(labels, {i: 1}, 1) for i in labels]
    P = Polytope.from_h(labels, rows)
    other = assert_same_vertices(P, backend)
    assert set(other.vertices) == {tuple(map(F, v)) for v in itertools.product((0, 1), repeat=d)}
    assert len(assert_same_facets(P, backend).facet_inequalities) == 2 * d


@pytest.mark.parametrize("seed", range(3))
def test_random_configurations_p2(seed: int, backend: str) -> None:
    """Degenerate systems (lrs is slow on them, docs/performance.md): 6 points in the plane,
    7 in space."""
    other = assert_same_vertices(P2(random_planar(6, seed=seed)), backend)
    assert len(other.integral_vertices) >= 1
    if seed == 2:
        assert_same_vertices(P2(random_3d(7, seed=seed)), backend)


# ---------------------------------------------------------------- hypothesis properties
points = st.integers(2, 4).flatmap(
    lambda d: st.lists(st.tuples(*[st.integers(-4, 4)] * d), min_size=1, max_size=10)
)


@settings(
    max_examples=25,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)
@given(pts=points)
def test_random_polytopes_agree(pts: list[tuple[int, ...]], backend: str) -> None:
    """V -> facets by the backend and by cdd; those facets as H -> vertices by both."""
    labels = tuple(range(len(pts[0])))
    V = Polytope.from_v(labels, pts)
    other = V.with_backend(backend)
    assert other.facets == V.with_backend("cdd").facets
    H = Polytope.from_h(labels, other.facets)
    assert_same_vertices(H, backend)
    assert H.vertices == V.vertices


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    rows=st.lists(
        st.tuples(st.integers(-3, 3), st.integers(-3, 3), st.integers(-3, 3), st.integers(-2, 4)),
        min_size=1,
        max_size=8,
    )
)
def test_random_h_systems_agree(rows: list[tuple[int, int, int, int]], backend: str) -> None:
    """Random H-systems in R^3: bounded, unbounded, with lines, lower-dimensional or empty."""
    P = Polytope.from_h(("x", "y", "z"), [Constraint(tuple(map(F, r[:3])), F(r[3])) for r in rows])
    assert_same_vertices(P, backend)


# ------------------------------------------------------------------- unbounded, degenerate
def test_cone_apex_and_rays(backend: str) -> None:
    cone = Polytope.from_h(
        ("x", "y"),
        [Constraint((F(-1), F(0)), F(0)), Constraint((F(-1), F(-1)), F(0)), Constraint((F(-2), F(-3)), F(0))],
    )
    other = assert_same_vertices(cone, backend)
    assert other.vertices == ((0, 0),)  # lrs lists the apex, cdd omits it; both report it
    assert set(other.rays) == {(F(0), F(1)), (F(3), F(-2))}


def test_lines_and_equations(backend: str) -> None:
    """x1 = 1 (equation), x2 >= 0, x3 free: a vertex, a ray and a line."""
    labels = (1, 2, 3)
    P = Polytope.from_h(
        labels, [Constraint((F(1), F(0), F(0)), F(1), True), Constraint((F(0), F(-1), F(0)), F(0))]
    )
    other = assert_same_vertices(P, backend)
    assert other.lines == ((0, 0, 1),) and other.rays == ((0, 1, 0),)
    V = Polytope.from_v(labels, [(1, 0, 5)], rays=[(0, 2, 0)], lines=[(0, 0, -1)])
    assert V.with_backend(backend).facets == V.facets == P.facets


@pytest.mark.parametrize("scale", [F(1), F(1, 3)])
def test_degenerate_and_lower_dimensional(scale: F, backend: str) -> None:
    """A square pyramid (4 facets through the apex) embedded in R^4 on the hyperplane
    d = 3 - a, also scaled by 1/3."""
    labels = tuple("abcd")
    base = [(0, 0, 0), (2, 0, 0), (0, 2, 0), (2, 2, 0), (1, 1, 1), (1, 1, 0), (1, 0, 0)]
    pts = [tuple(scale * x for x in (*p, 3 - p[0])) for p in base]
    V = Polytope.from_v(labels, pts)
    other = V.with_backend(backend)
    assert other.facets == V.facets
    assert len(other.equations) == 1 and len(other.facet_inequalities) == 5
    assert_same_vertices(Polytope.from_h(labels, other.facets), backend)


def test_points_and_affine_subspaces(backend: str) -> None:
    """Systems of equations alone (Normaliz needs the row 1 >= 0 for them)."""
    labels = ("x", "y")
    point = Polytope.from_h(
        labels, [Constraint((F(1), F(0)), F(0), True), Constraint((F(0), F(1)), F(-1), True)]
    )
    assert assert_same_vertices(point, backend).vertices == ((0, -1),)
    line = assert_same_vertices(Polytope.from_h(labels, [Constraint((F(1), F(0)), F(0), True)]), backend)
    assert line.lines == ((0, 1),) and line.rays == ()
    assert Polytope.from_v(labels, [(0, -1)]).with_backend(backend).facets == point.facets


def test_empty_and_whole_space(backend: str) -> None:
    labels = ("x", "y")
    P = Polytope.from_h(labels, [Constraint((F(1), F(0)), F(-1)), Constraint((F(-1), F(0)), F(0))])
    other = assert_same_vertices(P, backend)
    assert other.vertices == () and other.is_empty() and other.dimension == -1
    assert len(assert_same_vertices(Polytope.from_h(labels, []), backend).lines) == 2
    V = Polytope.from_v(labels, [(0, 0), (1, 1)]).with_backend(backend)
    assert V.dimension == 1 and len(V.equations) == 1
