"""The edge polytopes P_rel, P_ind, P_max of Kyoda-Imai-Takeuchi-Tajima (KITT §2, §5).

Reference values: dissections of the convex n-gon (little Schröder numbers 3, 11, 45, 197
for n = 4..7) are the independent sets of the diagonal crossing graph; triangulations are
Catalan numbers; KITT-hexagon / KITT-heptagon / KITT-pmax-face of docs/claims.md.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Hashable
from fractions import Fraction

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from geometry.configuration import PointConfiguration
from geometry.enumeration import count_triangulations, triangulations
from geometry.errors import InvalidConfiguration
from geometry.named import convex_polygon, pentagon_center, random_uniform
from polytopes.edge import (
    EdgeGraph,
    P_ind,
    P_max,
    P_rel,
    TriangleGraph,
    build,
    edge_graph,
    independent_sets,
    relaxed_mwt,
)
from polytopes.polytope import Constraint, Polytope, exact_rank

F = Fraction
DISSECTIONS = {4: 3, 5: 11, 6: 45, 7: 197}  # non-crossing diagonal sets, empty set included


def catalan(k: int) -> int:
    return math.comb(2 * k, k) // (k + 1)


def edge_sets(A: PointConfiguration, G: EdgeGraph, fine: bool = True) -> set[tuple[int, ...]]:
    """Incidence vectors (on G's coordinates) of the triangulations, via geometry.enumeration."""
    out = set()
    for T in triangulations(A, fine=fine):
        E = T.edges()
        out.add(tuple(1 if e in E else 0 for e in G.labels))
    return out


# ---------------------------------------------------------------- the intersection graph
@pytest.mark.parametrize("n", [4, 5, 6, 7])
def test_convex_polygon_counts(n: int) -> None:
    A = convex_polygon(n)
    G = EdgeGraph(A)
    assert len(G.labels) == n * (n - 3) // 2  # the diagonals
    assert n - 3 == G.M
    assert len(independent_sets(G)) == DISSECTIONS[n]
    assert len(independent_sets(G, G.M)) == catalan(n - 2)
    assert len(P_max(A).vertices) == catalan(n - 2)


def test_hull_edges_and_M() -> None:
    A = pentagon_center()
    G, H = EdgeGraph(A), EdgeGraph(A, hull_edges=True)
    assert len(G.labels) == 10 and len(H.labels) == 15 and len(G.hull) == 5
    assert (G.M, H.M) == (5, 10)  # 3n - 3 - b = 18 - 3 - 5 = 10 edges in all
    assert all(H.graph.degree(e) == 0 for e in G.hull)
    assert H.sum_constraint().rhs == 10


def test_degenerate_edges_are_dropped() -> None:
    # square with its center: the diagonals contain the center (no spanning triangulation
    # uses them); midpoint of a side: the side is split into two hull edges
    sq = PointConfiguration([[0, 0], [2, 0], [2, 2], [0, 2], [1, 1]])
    G = EdgeGraph(sq)
    assert G.dropped == ((0, 2), (1, 3))
    assert G.labels == ((0, 4), (1, 4), (2, 4), (3, 4)) and G.M == 4
    assert len(P_max(sq).vertices) == 1 == count_triangulations(sq, fine=True)
    side = PointConfiguration([[0, 0], [2, 0], [2, 2], [0, 2], [1, 0]])
    S = EdgeGraph(side)
    assert (0, 1) in S.dropped and S.hull == ((0, 3), (0, 4), (1, 2), (1, 4), (2, 3))
    assert S.M == 3 * 5 - 3 - 5 - 5
    assert len(P_max(side).vertices) == count_triangulations(side, fine=True) == 3


def test_non_fine_keeps_segments_through_points() -> None:
    sq = PointConfiguration([[0, 0], [2, 0], [2, 2], [0, 2], [1, 1]])
    G = EdgeGraph(sq, fine=False)
    assert (0, 2) in G.labels and G.graph.has_edge((0, 2), (0, 4))  # overlapping segments
    assert G.graph.has_edge((0, 2), (1, 4))  # (1,4) ends inside (0,2)
    P = P_max(sq, fine=False)
    assert len(P.vertices) == count_triangulations(sq) == 3
    assert {tuple(v) for v in P.vertices} == edge_sets(sq, G, fine=False)


@pytest.mark.parametrize(
    ("points", "message"),
    [
        ([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], "plane only"),
        ([[0, 0], [1, 1], [2, 2]], "lower-dimensional"),
    ],
)
def test_bad_configurations(points: list[list[int]], message: str) -> None:
    with pytest.raises(InvalidConfiguration, match=message):
        EdgeGraph(PointConfiguration(points))
    with pytest.raises(InvalidConfiguration, match=message):
        TriangleGraph(PointConfiguration(points))


def test_not_a_configuration() -> None:
    with pytest.raises(InvalidConfiguration, match="needs a PointConfiguration, got list"):
        EdgeGraph([[0, 0], [1, 0], [0, 1]])  # type: ignore[arg-type]


def test_no_coordinates_and_limits() -> None:
    tri = PointConfiguration([[0, 0], [1, 0], [0, 1]])
    with pytest.raises(InvalidConfiguration, match="no edge coordinates besides the 3 hull"):
        P_rel(tri)
    assert len(P_rel(tri, hull_edges=True).vertices) == 8  # the unit cube: nothing crosses
    assert P_max(tri, hull_edges=True).vertices == ((F(1), F(1), F(1)),)
    with pytest.raises(InvalidConfiguration, match="more than 100 independent sets"):
        P_ind(convex_polygon(7), limit=100)
    with pytest.raises(InvalidConfiguration, match="unknown edge polytope 'P_foo'"):
        build("P_foo", tri)


# ---------------------------------------------------------------------- KITT-hexagon
def test_kitt_hexagon() -> None:
    """KITT §3.1: clique + odd-cycle cuts leave fractional vertices on the convex hexagon;
    adding the convex polygon cuts gives an integral polytope equal to P_ind (45 vertices)."""
    A = convex_polygon(6)
    basic = P_rel(A, ["clique", "odd-cycle"])
    assert len(basic.vertices) == 65
    frac = basic.fractional_vertices
    assert len(frac) == 20
    # the fractional vertices: values in thirds, quarters and fifths, e.g. this one
    x = {
        (0, 3): F(1, 3),
        (0, 4): F(1, 3),
        (1, 3): F(2, 3),
        (1, 4): F(1, 3),
        (1, 5): F(2, 3),
        (2, 4): F(1, 3),
        (2, 5): F(1, 3),
        (3, 5): F(1, 3),
    }
    assert any(basic.point_dict(v) == x for v in frac)
    assert Counter(sum(f) for f in frac) == {F(10, 3): 9, F(17, 5): 6, F(7, 2): 5}
    assert (len(P_rel(A).vertices), len(P_rel(A).fractional_vertices)) == (175, 130)
    full = P_rel(A, ["clique", "odd-cycle", "convex-polygon"])
    assert len(full.vertices) == 45 and full.is_integral().integral
    assert full.equals(P_ind(A))
    assert build("P_rel", A, cuts=["clique", "odd-cycle", "convex-polygon"]).equals(full)
    assert not basic.equals(P_ind(A))


# ---------------------------------------------------------------------- KITT-heptagon
def test_kitt_heptagon_fractional_vertex() -> None:
    """KITT §3.1: on the convex 7-gon, P_rel with clique, odd-cycle and all convex polygon
    cuts is still not integral.  Certificate: max of the sum of the 7 long diagonals
    (i, i+3) is 2 on P_ind but 7/3 on the cut polytope, attained at a fractional vertex."""
    A = convex_polygon(7)
    P = P_rel(A, ["clique", "odd-cycle", "convex-polygon"])
    long: dict[Hashable, object] = {tuple(sorted((i, (i + 3) % 7))): 1 for i in range(7)}
    assert P_ind(A).optimize(long).value == 2
    res = P.optimize(long, method="cdd")
    assert res.value == F(7, 3)
    res.check()
    x = res.vertex
    assert x is not None and any(v.denominator == 3 for v in x)
    tight = [c.coeffs for c in P.constraints if c.value(x) == c.rhs]
    assert exact_rank(tight) == 14  # a vertex of the 14-dimensional polytope
    assert sorted(Counter(x).items()) == [(F(0), 3), (F(1, 3), 10), (F(2, 3), 1)]


# -------------------------------------------------------------------- KITT-pmax-face
@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(n=st.integers(4, 7), seed=st.integers(0, 10**6))
def test_pmax_is_the_cardinality_face(n: int, seed: int) -> None:
    """KITT §5: sum x <= M is valid on P_ind and its face is P_max (the triangulations)."""
    A = random_uniform(n, 2, seed=seed, bound=60)
    G = edge_graph(A)
    if not G.labels:
        return
    sets = independent_sets(G)
    sizes = [m.bit_count() for m in sets]
    assert max(sizes) == G.M
    maxi = {
        tuple((m >> k) & 1 for k in range(len(G.labels)))
        for m, s in zip(sets, sizes, strict=True)
        if s == G.M
    }
    assert maxi == edge_sets(A, G)
    assert {tuple(int(c) for c in v) for v in P_max(A).vertices} == maxi


def test_pmax_face_on_random_7() -> None:
    A = random_uniform(7, 2, seed=4, bound=100)
    G = edge_graph(A)
    face = P_ind(A).face(G.sum_constraint(equality=False))
    assert face.valid and face.max_value == G.M
    Pm = P_max(A)
    assert set(face.vertices) == set(Pm.vertices)
    assert len(Pm.vertices) == count_triangulations(A, fine=True)
    assert face.dimension == Pm.dimension


def test_relaxed_mwt_lattice_points_are_triangulations() -> None:
    A = convex_polygon(6)
    R = relaxed_mwt(A)
    integral = set(R.is_integral().integral_vertices)
    assert integral == set(P_max(A).vertices) and len(integral) == 14
    assert R.fractional_vertices  # the relaxed MWT is not integral on the hexagon
    assert all(sum(v) == 3 for v in R.vertices)
    assert build("relaxed_mwt", A).equals(R)


def test_build_with_cuts_on_vrep() -> None:
    A = convex_polygon(5)
    Pi = build("P_ind", A, cuts=["clique", "odd-cycle"])
    assert Pi.given == "H" and Pi.equals(P_ind(A))
    Pm = build("P_max", A, cuts=["dominance"])
    assert Pm.equals(P_max(A))
    # the dominance cuts are not valid for P_ind: the empty set violates them
    assert not build("P_ind", A, cuts=["dominance"]).contains({})
    assert isinstance(Pm, Polytope)
    with pytest.raises(InvalidConfiguration, match="family names or Cut objects"):
        P_rel(A, [3])  # type: ignore[list-item]


def test_cut_constraints_accepted() -> None:
    A = convex_polygon(5)
    G = edge_graph(A)
    c = Constraint.from_dict(G.labels, {G.labels[0]: 1}, 0)
    P = P_rel(A, [c])  # type: ignore[list-item]
    assert all(v[0] == 0 for v in P.vertices)
