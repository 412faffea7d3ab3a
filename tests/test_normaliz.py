"""Normaliz as an enumeration backend: it must agree exactly with cdd.

Reference values: pentagon+center P2 has 17 vertices, 16 integral (Tajima-Imai §2.5); the
convex hexagon's P_rel with clique, odd-cycle and convex-polygon cuts has 45 vertices, all
integral (Kyoda et al.: = P_ind); P2 of the 3x3 grid has 1,459 vertices (cddlib, issue 16);
the d-cube has 2^d vertices and 2d facets.  Every test compares Normaliz's answer with
cddlib's on the same polytope, so either program being wrong fails it.
"""

from __future__ import annotations

import itertools
import os
import stat
from fractions import Fraction as F  # noqa: N817

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from geometry.errors import InvalidConfiguration, SolverFailed
from geometry.named import convex_polygon, grid, pentagon_center, random_planar
from polytopes.builders import P2
from polytopes.constraint import Constraint
from polytopes.edge import P_ind, build
from polytopes.lrs import EnumerationTimeout
from polytopes.normaliz import normaliz_available, normaliz_input, parse_matrices, run_normaliz
from polytopes.polytope import Polytope

needs_nmz = pytest.mark.skipif(not normaliz_available(), reason="normaliz is not installed")


def assert_same_vertices(P: Polytope) -> Polytope:
    c, nz = P.with_backend("cdd"), P.with_backend("normaliz")
    assert nz.backend == "normaliz" and c.backend == "cdd"
    assert nz.vertices == c.vertices
    assert nz.rays == c.rays and nz.lines == c.lines
    return nz


def assert_same_facets(P: Polytope) -> Polytope:
    """Facets of the V-polytope through Normaliz equal cdd's, and also the H side's."""
    V = Polytope.from_v(P.labels, P.vertices, P.rays, P.lines)
    c, nz = V.with_backend("cdd"), V.with_backend("normaliz")
    assert nz.facets == c.facets
    assert [(f.coeffs, f.rhs, f.equality) for f in nz.facets] == [
        (f.coeffs, f.rhs, f.equality) for f in P.facets
    ]
    return nz


# ------------------------------------------------------------------------ text formats
def test_input_text_scales_rows_to_integers():
    text = normaliz_input("H", [[F(1, 2), F(-1, 3), 0], [0, 1, 1]], {1}, 2)
    assert text.splitlines() == [
        "amb_space 2",
        "inhom_inequalities 2",
        "-2 0 3",
        "0 0 1",
        "inhom_equations 1",
        "1 1 0",
        "VerticesOfPolyhedron",
        "MaximalSubspace",
    ]
    v = normaliz_input("V", [[1, F(1, 2), F(1, 3)], [0, 2, 4], [0, 0, 1]], {2}, 2).splitlines()
    assert v[:6] == ["amb_space 2", "vertices 1", "3 2 6", "cone 1", "1 2", "subspace 1"]
    with pytest.raises(InvalidConfiguration, match="needs a point"):
        normaliz_input("V", [[0, 1, 0]], set(), 2)


def test_parse_matrices():
    text = "2\n3\n-1 -1 2 \n1 0 0 \ninequalities\n0\n3\nequations\n0\n4\ncongruences\n1\n3\n0 0 1\ndehomogenization\n"
    m = parse_matrices(text)
    assert m["inequalities"] == [[-1, -1, 2], [1, 0, 0]] and m["equations"] == []
    assert m["dehomogenization"] == [[0, 0, 1]]
    assert parse_matrices("1\n2\n3 4\n") == {"": [[3, 4]]}
    with pytest.raises(SolverFailed, match="ends inside"):
        parse_matrices("2\n3\n1 2 3\n")
    with pytest.raises(SolverFailed, match="unreadable"):
        parse_matrices("2\nx\n")


# ------------------------------------------------------------------ the paper's values
@needs_nmz
def test_pentagon_center_p2_17_vertices():
    P = P2(pentagon_center())
    nz = assert_same_vertices(P)
    assert len(nz.vertices) == 17 and len(nz.integral_vertices) == 16
    assert_same_facets(P)


@needs_nmz
def test_hexagon_cut_polytopes():
    A = convex_polygon(6)
    some = build("P_rel", A, cuts=["clique", "odd-cycle"])
    nz = assert_same_vertices(some)
    assert nz.fractional_vertices  # clique + odd-cycle cuts are not enough
    assert_same_facets(some)
    full = build("P_rel", A, cuts=["clique", "odd-cycle", "convex-polygon"])
    nz = assert_same_vertices(full)
    assert len(nz.vertices) == 45 and nz.is_integral().integral
    ind = P_ind(A).with_backend("normaliz")  # V-described: Normaliz computes its facets
    assert ind.facets == P_ind(A).facets
    assert Polytope.from_h(ind.labels, ind.facets).equals(full)


@needs_nmz
def test_grid_3x3_p2_1459_vertices():
    nz = assert_same_vertices(P2(grid(3, 3)))
    assert len(nz.vertices) == 1459


@needs_nmz
@pytest.mark.slow
def test_grid_3x3_p2_facets():
    assert_same_facets(P2(grid(3, 3)))


@needs_nmz
@pytest.mark.parametrize("d", [3, 5])
def test_cube(d):
    labels = tuple(range(d))
    rows = [Constraint.from_dict(labels, {i: 1}, 0, sense=">=") for i in labels]
    rows += [Constraint.from_dict(labels, {i: 1}, 1) for i in labels]
    P = Polytope.from_h(labels, rows)
    nz = assert_same_vertices(P)
    assert set(nz.vertices) == {tuple(map(F, v)) for v in itertools.product((0, 1), repeat=d)}
    assert len(assert_same_facets(P).facet_inequalities) == 2 * d


@needs_nmz
@pytest.mark.parametrize("seed", range(3))
def test_random_configurations_p2(seed):
    nz = assert_same_vertices(P2(random_planar(6, seed=seed)))
    assert len(nz.integral_vertices) >= 1


# ---------------------------------------------------------------- hypothesis properties
points = st.integers(2, 4).flatmap(
    lambda d: st.lists(st.tuples(*[st.integers(-4, 4)] * d), min_size=1, max_size=10)
)


@needs_nmz
@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(points)
def test_random_polytopes_agree(pts):
    """V -> facets by Normaliz and by cdd; those facets as H -> vertices by both."""
    labels = tuple(range(len(pts[0])))
    V = Polytope.from_v(labels, pts)
    nz = V.with_backend("normaliz")
    assert nz.facets == V.with_backend("cdd").facets
    H = Polytope.from_h(labels, nz.facets)
    assert_same_vertices(H)
    assert H.vertices == V.vertices


@needs_nmz
@settings(max_examples=15, deadline=None)
@given(
    st.lists(
        st.tuples(st.integers(-3, 3), st.integers(-3, 3), st.integers(-3, 3), st.integers(-2, 4)),
        min_size=1,
        max_size=8,
    )
)
def test_random_h_systems_agree(rows):
    """Random H-systems in R^3: bounded, unbounded, with lines, lower-dimensional or empty."""
    P = Polytope.from_h(("x", "y", "z"), [Constraint(r[:3], r[3]) for r in rows])
    assert_same_vertices(P)


# ------------------------------------------------------------------- unbounded, degenerate
@needs_nmz
def test_cone_apex_and_rays():
    cone = Polytope.from_h(
        ("x", "y"),
        [Constraint((F(-1), F(0)), F(0)), Constraint((F(-1), F(-1)), F(0)), Constraint((F(-2), F(-3)), F(0))],
    )
    nz = assert_same_vertices(cone)
    assert nz.vertices == ((0, 0),)
    assert set(nz.rays) == {(F(0), F(1)), (F(3), F(-2))}


@needs_nmz
def test_lines_and_equations():
    """x1 = 1 (equation), x2 >= 0, x3 free: a vertex, a ray and a line."""
    labels = (1, 2, 3)
    P = Polytope.from_h(
        labels, [Constraint((F(1), F(0), F(0)), F(1), True), Constraint((F(0), F(-1), F(0)), F(0))]
    )
    nz = assert_same_vertices(P)
    assert nz.lines == ((0, 0, 1),) and nz.rays == ((0, 1, 0),)
    V = Polytope.from_v(labels, [(1, 0, 5)], rays=[(0, 2, 0)], lines=[(0, 0, -1)])
    assert V.with_backend("normaliz").facets == V.facets == P.facets


@needs_nmz
def test_lower_dimensional_with_fractions():
    """A square pyramid embedded in R^4 on the hyperplane d = 3 - a, scaled by 1/3."""
    labels = tuple("abcd")
    base = [(0, 0, 0), (2, 0, 0), (0, 2, 0), (2, 2, 0), (1, 1, 1), (1, 1, 0), (1, 0, 0)]
    pts = [tuple(F(x, 3) for x in (*p, 3 - p[0])) for p in base]
    V = Polytope.from_v(labels, pts)
    nz = V.with_backend("normaliz")
    assert nz.facets == V.facets
    assert len(nz.equations) == 1 and len(nz.facet_inequalities) == 5
    assert_same_vertices(Polytope.from_h(labels, nz.facets))


@needs_nmz
def test_points_and_affine_subspaces():
    """Systems of equations alone (Normaliz needs the row 1 >= 0 for them)."""
    labels = ("x", "y")
    point = Polytope.from_h(
        labels, [Constraint((F(1), F(0)), F(0), True), Constraint((F(0), F(1)), F(-1), True)]
    )
    assert assert_same_vertices(point).vertices == ((0, -1),)
    line = assert_same_vertices(Polytope.from_h(labels, [Constraint((F(1), F(0)), F(0), True)]))
    assert line.lines == ((0, 1),) and line.rays == ()
    assert Polytope.from_v(labels, [(0, -1)]).with_backend("normaliz").facets == point.facets


@needs_nmz
def test_empty_and_whole_space():
    labels = ("x", "y")
    P = Polytope.from_h(labels, [Constraint((F(1), F(0)), F(-1)), Constraint((F(-1), F(0)), F(0))])
    nz = assert_same_vertices(P)
    assert nz.vertices == () and nz.is_empty() and nz.dimension == -1
    assert len(assert_same_vertices(Polytope.from_h(labels, [])).lines) == 2


# ------------------------------------------------------------------- errors, time limits
def test_missing_binary_is_a_clear_error(monkeypatch):
    monkeypatch.setenv("TRIPOLY_NORMALIZ", "normaliz-not-installed-anywhere")
    with pytest.raises(SolverFailed, match=r"not on PATH.*normaliz"):
        P2(pentagon_center()).with_backend("normaliz")
    with pytest.raises(SolverFailed, match="not on PATH"):
        run_normaliz("H", [[1, -1], [0, 1]], (), 1)


def test_failing_binary(monkeypatch, tmp_path):
    fake = tmp_path / "fake-normaliz"
    fake.write_text("#!/bin/sh\necho 'normaliz: broken input' >&2\nexit 1\n")
    fake.chmod(fake.stat().st_mode | stat.S_IEXEC)
    monkeypatch.setenv("TRIPOLY_NORMALIZ", str(fake))
    monkeypatch.setenv("PATH", f"{tmp_path}{os.pathsep}{os.environ['PATH']}")
    with pytest.raises(SolverFailed, match=r"exit status 1.*broken input"):
        _ = P2(pentagon_center()).with_backend("normaliz").vertices


@needs_nmz
def test_timeout_and_threads():
    from tripoly.commands.polytope import build_polytope

    P0 = build_polytope("P0", pentagon_center())  # tens of thousands of vertices
    with pytest.raises(EnumerationTimeout, match=r"Normaliz did not finish in 0\.3 s") as err:
        _ = P0.with_backend("normaliz", timeout=0.3).vertices
    assert err.value.seconds == 0.3
    two = P2(pentagon_center()).with_backend("normaliz", threads=2)
    assert len(two.vertices) == 17
    with pytest.raises(InvalidConfiguration, match="threads"):
        P0.with_backend("normaliz", threads=0)
