"""lrs (lrslib) as a second enumeration backend: it must agree exactly with cdd.

Reference values: pentagon+center P2 has 17 vertices, 16 integral (Tajima-Imai §2.5), its
fine P2 12 vertices; the convex hexagon's diagonal polytope with clique, odd-cycle and
convex-polygon cuts has 45 vertices, all integral (Kyoda et al., = P_ind); the d-cube
2^d vertices and 2d facets.  Every test compares lrs's answer with cddlib's on the same
polytope, so either program being wrong fails it.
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
from geometry.named import convex_polygon, pentagon_center, random_3d, random_planar
from polytopes.builders import P2
from polytopes.constraint import Constraint
from polytopes.edge import P_ind, build
from polytopes.lrs import (
    EnumerationTimeout,
    choose_backend,
    lrs_available,
    lrs_text,
    parse_lrs,
    run_lrs,
)
from polytopes.polytope import Polytope

needs_lrs = pytest.mark.skipif(not lrs_available(), reason="lrs (lrslib) is not installed")


def both(P: Polytope) -> tuple[Polytope, Polytope]:
    return P.with_backend("cdd"), P.with_backend("lrs")


def assert_same_vertices(P: Polytope) -> Polytope:
    c, lr = both(P)
    assert lr.backend == "lrs" and c.backend == "cdd"
    assert lr.vertices == c.vertices
    assert lr.rays == c.rays and lr.lines == c.lines
    return lr


def assert_same_facets(P: Polytope) -> Polytope:
    """Facets of the V-polytope through lrs equal cdd's, and also the H side's."""
    V = Polytope.from_v(P.labels, P.vertices, P.rays, P.lines)
    c, lr = both(V)
    assert lr.facets == c.facets
    assert lr.facets == P.facets
    return lr


# ------------------------------------------------------------------------ the parser
def test_parse_real_lrs_output():
    text = (
        "*lrs:lrslib v.7.1 2021.6.2(64bit,lrslong.h,hybrid arithmetic)\ncone\nV-representation\n"
        "linearity 1  1\nbegin\n***** 4 rational\n 0  0  0  1 \n 1  1/2  0  0 \n 0  0  1  0 \nend\n"
        "*Totals: vertices=1 rays=1 bases=1 integer_vertices=1  linearities=1\n"
    )
    out = parse_lrs(text)
    assert out.representation == "V" and out.feasible
    assert out.linearity == frozenset({0})
    assert out.rows == ((0, 0, 0, 1), (1, F(1, 2), 0, 0), (0, 0, 1, 0))


def test_parse_infeasible_and_broken_output():
    out = parse_lrs("e\nV-representation\nbegin\n***** 2 rational\nend\n\nNo feasible solution\n")
    assert not out.feasible and out.rows == ()
    with pytest.raises(SolverFailed, match="no 'end'"):
        parse_lrs("V-representation\nbegin\n***** 3 rational\n 1 0 0\n")
    with pytest.raises(SolverFailed, match="no 'begin'"):
        parse_lrs("*lrs: nothing\n")
    with pytest.raises(SolverFailed, match="non-rational"):
        parse_lrs("V-representation\nbegin\n***** 2 rational\n 1 x/2\nend\n")
    with pytest.raises(SolverFailed, match="entries"):
        parse_lrs("V-representation\nbegin\n***** 3 rational\n 1 0\nend\n")


def test_lrs_text_round_trips_through_the_parser():
    rows: list[list[F | int]] = [[F(1, 3), -1, 0], [0, 1, F(-7, 2)]]
    text = lrs_text("H", rows, {1})
    out = parse_lrs(text)
    assert out.representation == "H" and out.linearity == frozenset({1})
    assert out.rows == tuple(tuple(F(x) for x in r) for r in rows)


# ------------------------------------------------------------------ the paper's values
@needs_lrs
def test_pentagon_center_p2_17_vertices():
    P = P2(pentagon_center())
    lr = assert_same_vertices(P)
    assert len(lr.vertices) == 17
    integ = lr.is_integral()
    assert len(integ.integral_vertices) == 16
    assert integ.fractional_vertices and all(x in (0, F(1, 2), 1) for x in integ.fractional_vertices[0])
    assert_same_facets(P)


@needs_lrs
def test_pentagon_center_fine_p2_12_vertices():
    lr = assert_same_vertices(P2(pentagon_center(), fine=True))
    assert len(lr.vertices) == 12 and len(lr.integral_vertices) == 11


@needs_lrs
def test_hexagon_edge_polytopes():
    A = convex_polygon(6)
    some = build("P_rel", A, cuts=["clique", "odd-cycle"])
    lr = assert_same_vertices(some)
    assert lr.fractional_vertices  # clique + odd-cycle cuts are not enough
    full = build("P_rel", A, cuts=["clique", "odd-cycle", "convex-polygon"])
    lr = assert_same_vertices(full)
    assert len(lr.vertices) == 45 and lr.is_integral().integral
    ind = P_ind(A).with_backend("lrs")  # V-described: lrs computes its facets
    assert ind.facets == P_ind(A).facets
    assert Polytope.from_h(ind.labels, ind.facets).equals(full)


@needs_lrs
@pytest.mark.parametrize("d", [3, 5])
def test_cube(d):
    labels = tuple(range(d))
    rows = [Constraint.from_dict(labels, {i: 1}, 0, sense=">=") for i in labels]
    rows += [Constraint.from_dict(labels, {i: 1}, 1) for i in labels]
    P = Polytope.from_h(labels, rows)
    lr = assert_same_vertices(P)
    assert set(lr.vertices) == {tuple(map(F, v)) for v in itertools.product((0, 1), repeat=d)}
    facets = assert_same_facets(P)
    assert len(facets.facet_inequalities) == 2 * d


@needs_lrs
@pytest.mark.parametrize("seed", range(3))
def test_random_configurations_p2(seed):
    """lrs is slow on these degenerate systems (docs/performance.md): 6 points in the plane,
    7 in space."""
    lr = assert_same_vertices(P2(random_planar(6, seed=seed)))
    assert len(lr.integral_vertices) >= 1
    if seed == 2:
        assert_same_vertices(P2(random_3d(7, seed=seed)))


# ---------------------------------------------------------------- hypothesis properties
points = st.integers(2, 4).flatmap(
    lambda d: st.lists(st.tuples(*[st.integers(-4, 4)] * d), min_size=1, max_size=10)
)


@needs_lrs
@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(points)
def test_random_polytopes_agree(pts):
    """V -> facets by lrs and by cdd; those facets as H -> vertices by lrs and by cdd."""
    labels = tuple(range(len(pts[0])))
    V = Polytope.from_v(labels, pts)
    c, lr = both(V)
    assert lr.facets == c.facets
    H = Polytope.from_h(labels, lr.facets)
    assert_same_vertices(H)
    assert H.vertices == V.vertices


@needs_lrs
@settings(max_examples=30, deadline=None)
@given(
    st.lists(
        st.tuples(st.integers(-3, 3), st.integers(-3, 3), st.integers(-3, 3), st.integers(-2, 4)),
        min_size=1,
        max_size=8,
    )
)
def test_random_h_systems_agree(rows):
    """Random H-systems in R^3: bounded, unbounded, with lines, lower-dimensional or empty."""
    labels = ("x", "y", "z")
    P = Polytope.from_h(labels, [Constraint(r[:3], r[3]) for r in rows])
    assert_same_vertices(P)


# ------------------------------------------------------------------- unbounded, degenerate
@needs_lrs
def test_cone_apex_and_rays():
    labels = ("x", "y")
    cone = Polytope.from_h(
        labels,
        [Constraint((F(-1), F(0)), F(0)), Constraint((F(-1), F(-1)), F(0)), Constraint((F(-2), F(-3)), F(0))],
    )
    lr = assert_same_vertices(cone)
    assert lr.vertices == ((0, 0),)  # lrs lists the apex, cdd omits it; both report it
    assert set(lr.rays) == {(F(0), F(1)), (F(3), F(-2))}


@needs_lrs
def test_lines_and_equations():
    """x1 = 1 (equation), x2 >= 0, x3 free: a vertex, a ray and a line."""
    labels = (1, 2, 3)
    P = Polytope.from_h(
        labels, [Constraint((F(1), F(0), F(0)), F(1), True), Constraint((F(0), F(-1), F(0)), F(0))]
    )
    lr = assert_same_vertices(P)
    assert lr.lines == ((0, 0, 1),) and lr.rays == ((0, 1, 0),)
    V = Polytope.from_v(labels, [(1, 0, 5)], rays=[(0, 2, 0)], lines=[(0, 0, -1)])
    assert V.with_backend("lrs").facets == V.facets == P.facets


@needs_lrs
def test_degenerate_and_lower_dimensional():
    """A square pyramid (4 facets through the apex), embedded in R^4 on a hyperplane."""
    labels = tuple("abcd")
    base = [(0, 0, 0), (2, 0, 0), (0, 2, 0), (2, 2, 0), (1, 1, 1), (1, 1, 0), (1, 0, 0)]
    pts = [(*p, 3 - p[0]) for p in base]  # d = 3 - a: one implicit equation
    V = Polytope.from_v(labels, pts)
    lr = V.with_backend("lrs")
    assert lr.facets == V.facets
    assert len(lr.equations) == 1 and len(lr.facet_inequalities) == 5
    assert_same_vertices(Polytope.from_h(labels, lr.facets))


@needs_lrs
def test_empty_polytope():
    labels = ("x", "y")
    P = Polytope.from_h(labels, [Constraint((F(1), F(0)), F(-1)), Constraint((F(-1), F(0)), F(0))])
    lr = assert_same_vertices(P)
    assert lr.vertices == () and lr.is_empty() and lr.dimension == -1
    V = Polytope.from_v(labels, [(0, 0), (1, 1)]).with_backend("lrs")
    assert V.dimension == 1 and len(V.equations) == 1


@needs_lrs
def test_whole_space():
    P = Polytope.from_h(("x", "y"), [])
    lr = assert_same_vertices(P)
    assert len(lr.lines) == 2


# ------------------------------------------------------------------- errors, time limits
def test_missing_binary_is_a_clear_error(monkeypatch):
    monkeypatch.setenv("TRIPOLY_LRS", "lrs-not-installed-anywhere")
    P = P2(pentagon_center())
    with pytest.raises(SolverFailed, match=r"not on PATH.*lrslib"):
        P.with_backend("lrs")
    assert choose_backend(P) == "cdd" and P.with_backend("auto").backend == "cdd"
    with pytest.raises(SolverFailed, match="not on PATH"):
        run_lrs("H", [[1, -1], [0, 1]])


@needs_lrs
def test_binary_removed_after_choice(monkeypatch):
    Q = P2(pentagon_center()).with_backend("lrs")
    monkeypatch.setenv("TRIPOLY_LRS", "lrs-not-installed-anywhere")
    with pytest.raises(SolverFailed, match="not on PATH"):
        _ = Q.vertices


def test_failing_binary(monkeypatch, tmp_path):
    fake = tmp_path / "fake-lrs"
    fake.write_text("#!/bin/sh\necho 'lrs: broken input' >&2\nexit 3\n")
    fake.chmod(fake.stat().st_mode | stat.S_IEXEC)
    monkeypatch.setenv("TRIPOLY_LRS", str(fake))
    monkeypatch.setenv("PATH", f"{tmp_path}{os.pathsep}{os.environ['PATH']}")
    with pytest.raises(SolverFailed, match=r"exit status 3.*broken input"):
        _ = P2(pentagon_center()).with_backend("lrs").vertices


@needs_lrs
def test_timeout():
    from tripoly.commands.polytope import build_polytope

    P0 = build_polytope("P0", pentagon_center())  # tens of thousands of vertices
    Q = P0.with_backend("lrs", timeout=0.5)
    with pytest.raises(EnumerationTimeout, match=r"did not finish in 0\.5 s") as err:
        _ = Q.vertices
    assert err.value.seconds == 0.5 and isinstance(err.value, SolverFailed)


@needs_lrs
def test_auto_rule():
    """The measured rule (docs/performance.md): lrs for P0 of 5 random points (48 rows in
    R^10, where lrs took 0.5-0.65x cdd's time), cdd for P2 (degenerate) and V-polytopes."""
    from polytopes.builders import P0
    from polytopes.normaliz import normaliz_available

    P = P0(random_planar(5, seed=0))
    assert (len(P.constraints), P.ambient_dimension) == (48, 10)
    big = "normaliz" if normaliz_available() else "lrs"  # rule 1 of choose_backend first
    assert P.with_backend("auto").backend == choose_backend(P) == big
    assert P2(random_planar(8, seed=0)).with_backend("auto").backend == (
        "normaliz" if normaliz_available() else "cdd"
    )
    assert P_ind(convex_polygon(6)).with_backend("auto").backend == "cdd"  # 45 points
    assert assert_same_vertices(P).vertices == P.with_backend("auto").vertices


def test_unknown_backend():
    with pytest.raises(InvalidConfiguration, match="unknown enumeration backend 'polymake'"):
        P2(pentagon_center()).with_backend("polymake")


@needs_lrs
def test_with_backend_copies_data_not_cache():
    P = P2(pentagon_center())
    assert P.vertices and P.backend == "cdd"
    Q = P.with_backend("lrs")
    assert not Q.has_vrep and Q.constraints == P.constraints and Q.labels == P.labels
    assert Q.vertices == P.vertices
