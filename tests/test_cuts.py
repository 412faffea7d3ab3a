"""Cut families and separation (KITT §3.1, §5 Prop. 2, Cor. 3; TI §2.5).

Reference values: KITT Cor. 3 (consecutive k-gons are exactly the facets on a convex
n-gon), TI §2.5 (pentagon+center: 20 triangles, 16 triangulations, the odd-cycle cut
x123 + x234 + x345 + x145 + x125 <= 2 cuts off the half point, the convex polygon cut with
M = 5 does not), brute-force families (odd cycles from induced subgraphs), and validity of
every cut on every triangulation enumerated by geometry.enumeration.
"""

from __future__ import annotations

import itertools
import time
from collections.abc import Sequence
from fractions import Fraction

import networkx as nx
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from formulations.system import cut_row
from geometry.configuration import PointConfiguration
from geometry.enumeration import count_triangulations, triangulations
from geometry.errors import InvalidConfiguration, NotInGeneralPosition
from geometry.hull import placing_triangulation
from geometry.named import convex_polygon, pentagon_center, random_uniform
from polytopes.cuts import (
    EDGE_FAMILIES,
    TRIANGLE_FAMILIES,
    Cut,
    clique_cuts,
    convex_polygon_cuts,
    convex_polygon_face,
    convex_regions,
    generate,
    odd_cycle_cuts,
    polygon_triangulations,
    prop2_facet_criterion,
    triangle_convex_polygon_cuts,
)
from polytopes.edge import (
    EdgeGraph,
    IntersectionGraph,
    P_ind,
    P_rel,
    TriangleGraph,
    edge_graph,
    relaxed_mwt,
    triangle_graph,
)
from polytopes.polytope import Constraint, Polytope
from polytopes.separation import separate

F = Fraction
HALF = F(1, 2)
# TI §2.5: the half-integral point of Formulation 2 on pentagon+center (0 = center)
TI_HALF_POINT: dict[tuple[int, ...], Fraction] = {
    t: HALF
    for t in [
        (1, 2, 3),
        (2, 3, 4),
        (3, 4, 5),
        (1, 4, 5),
        (1, 2, 5),
        (0, 1, 3),
        (0, 2, 4),
        (0, 3, 5),
        (0, 1, 4),
        (0, 2, 5),
    ]
}


def brute_odd_cycles(G: nx.Graph) -> set[frozenset]:
    """Chordless odd cycles of length >= 5: node sets inducing a connected 2-regular graph."""
    out = set()
    nodes = sorted(G)
    for k in range(5, len(nodes) + 1, 2):
        for S in itertools.combinations(nodes, k):
            H = G.subgraph(S)
            if all(d == 2 for _, d in H.degree()) and nx.is_connected(H):
                out.add(frozenset(S))
    return out


def vectors(A: PointConfiguration, G: IntersectionGraph, fine: bool) -> list[dict]:
    """The triangulations of A as 0/1 points on G's coordinates."""
    out = []
    for T in triangulations(A, fine=fine):
        faces = T.edges() if G.kind == "edge" else frozenset(T)
        out.append({lab: 1 for lab in G.labels if lab in faces})
    return out


# ------------------------------------------------------------------------- families
def test_family_counts_convex_polygons() -> None:
    G6, G7 = EdgeGraph(convex_polygon(6)), EdgeGraph(convex_polygon(7))
    counts6 = [len(list(generate(f, G6))) for f in EDGE_FAMILIES]
    counts7 = [len(list(generate(f, G7))) for f in EDGE_FAMILIES]
    # convex-polygon/polygon-face: one per subset of >= 4 points (sum of C(n, k), k >= 4)
    assert counts6 == [1, 12, 22, 9, 22]
    assert counts7 == [7, 78, 64, 14, 64]
    for G in (G6, G7):
        listed = {frozenset(c.support) for c in odd_cycle_cuts(G)}
        assert listed == brute_odd_cycles(G.graph)
        for c in odd_cycle_cuts(G):
            assert c.rhs == (len(c.support) - 1) // 2
        cliques = {frozenset(K) for K in nx.find_cliques(G.graph) if len(K) >= 3}
        assert {frozenset(c.support) for c in clique_cuts(G)} == cliques


def test_cut_objects() -> None:
    G = EdgeGraph(convex_polygon(6))
    (big,) = [c for c in convex_polygon_cuts(G) if len(c.support) == 6]
    assert isinstance(big, Cut) and big.family == "convex-polygon"
    assert big.name == "convex-polygon:0,1,2,3,4,5" == big.constraint.name
    assert big.rhs == 3 and len(big.terms) == 9
    x = {e: F(1, 3) for e in G.labels}
    assert big.lhs(x) == 3 and big.violation(x) == 0
    assert big.violation({e: HALF for e in G.labels}) == F(3, 2)
    row = cut_row(big, G.index)
    assert row.sense == "<=" and row.rhs == 3 and len(row.coeffs) == 9
    (K,) = clique_cuts(G)
    assert K.name == "clique:(0,3),(1,4),(2,5)"
    dom = next(iter(generate("dominance", G)))
    assert dom.constraint.rhs == -1 and all(a == -1 for _, a in dom.terms)
    assert dom.violation({}) == 1  # the empty set is dominated by nothing
    face = convex_polygon_face(convex_polygon(6), (2, 0, 4, 3))  # any order
    assert face.support == (0, 2, 3, 4) and face.name == "polygon-face:0,2,3,4"
    assert [lab for lab, _ in face.terms] == [(0, 3), (2, 4)] and face.rhs == 1


def test_convex_regions_are_the_closed_sets() -> None:
    """{A ∩ conv(P) : P convex position} = {V : A ∩ conv(V) = V, V spans the plane}."""
    A = PointConfiguration([[0, 0], [6, 0], [7, 5], [2, 7], [-1, 4], [3, 3], [2, 1]])
    regions = {R.points for R in convex_regions(A)}
    closed = set()
    for k in range(3, A.n + 1):
        for V in itertools.combinations(range(A.n), k):
            sub = A.subconfiguration(V)
            if not sub.is_full_dimensional:
                continue
            hull = convex_regions(A, candidates=V)
            inside = set().union(*(R.points for R in hull))
            if inside == set(V):
                closed.add(frozenset(V))
    assert regions == closed
    empty = {R.points for R in convex_regions(A, kind="convex-position")}
    assert empty == {R.points for R in convex_regions(A) if R.points == frozenset(R.polygon)}
    assert len(list(convex_regions(A, 3, 3))) == 35  # in general position every triple


def test_triangle_form_kinds() -> None:
    A = pentagon_center()
    T = TriangleGraph(A)
    assert len(T.labels) == 20
    closed = list(triangle_convex_polygon_cuts(T))
    empty = list(triangle_convex_polygon_cuts(T, kind="convex-position"))
    assert {c.support for c in empty} <= {c.support for c in closed}
    (whole,) = [c for c in closed if len(c.support) == 5]
    assert whole.rhs == 5 and len(whole.terms) == 20  # M = 2*6 - 2 - 5


# ----------------------------------------------------------------------- TI §2.5
def test_ti_pentagon_center() -> None:
    A = pentagon_center()
    assert count_triangulations(A) == 16
    T = TriangleGraph(A)
    ears = ((1, 2, 3), (1, 2, 5), (1, 4, 5), (3, 4, 5), (2, 3, 4))
    cut = next(c for c in generate("triangle-odd-cycle", T) if c.support == ears)
    assert cut.name == "triangle-odd-cycle:(1,2,3),(1,2,5),(1,4,5),(3,4,5),(2,3,4)"
    assert cut.rhs == 2 and cut.lhs(TI_HALF_POINT) == F(5, 2)
    polygon = next(c for c in generate("triangle-convex-polygon", T) if len(c.support) == 5)
    assert polygon.rhs == 5 and polygon.lhs(TI_HALF_POINT) == 5  # satisfied, tight
    found = separate(["triangle-odd-cycle", "triangle-convex-polygon"], A, TI_HALF_POINT)
    assert cut.name in {c.name for c in found}
    assert all(c.family == "triangle-odd-cycle" for c in found)
    assert found[0].violation(TI_HALF_POINT) == HALF
    # the same on the empty triangles only (spanning triangulations, TI §2.4.2)
    found_fine = separate(["triangle-odd-cycle"], A, TI_HALF_POINT, fine=True)
    assert cut.name in {c.name for c in found_fine}


# ------------------------------------------------------------ KITT Prop. 2 / Cor. 3
def _gap_sides_pairwise_adjacent(S: tuple[int, ...], n: int) -> bool:
    """The sides of the k-gon S (cyclic order) that are not sides of the n-gon share
    pairwise a vertex, i.e. the other points lie beyond at most two adjacent sides."""
    k = len(S)
    gaps = [(S[t], S[(t + 1) % k]) for t in range(k) if (S[t] + 1) % n != S[(t + 1) % k]]
    return all(set(a) & set(b) for a, b in itertools.combinations(gaps, 2))


@pytest.mark.parametrize(
    ("n", "nonconsecutive_facets"),
    [(6, {4: 6}), (7, {4: 14, 5: 7}), pytest.param(8, {4: 24, 5: 16, 6: 8}, marks=pytest.mark.slow)],
)
def test_kitt_cor3_convex_ngon(n: int, nonconsecutive_facets: dict[int, int]) -> None:
    """KITT §5 Cor. 3 on a convex n-gon: every consecutive k-gon face is a facet of P_ind,
    but the converse fails: (0, 1, 2, 4) on the hexagon is a facet (x02 + x14 <= 1, a
    maximal 2-clique, Padberg).  What holds (and agrees with Prop. 2 everywhere): a facet
    iff the k-gon's sides that are not sides of the n-gon pairwise share a vertex."""
    A = convex_polygon(n)
    G = edge_graph(A)
    Pi = P_ind(A)
    facets: dict[int, int] = {}
    for k in range(4, n + 1):
        for S in itertools.combinations(range(n), k):
            consecutive = any(set(S) == {(s + t) % n for t in range(k)} for s in range(n))
            face = Pi.face(convex_polygon_face(G, S).constraint)
            assert face.valid and face.max_value == k - 3
            assert prop2_facet_criterion(G, S)[0] == face.is_facet, S
            assert face.is_facet == _gap_sides_pairwise_adjacent(S, n), S
            if consecutive:
                assert face.is_facet, S
            elif face.is_facet:
                facets[k] = facets.get(k, 0) + 1
    assert facets == nonconsecutive_facets
    assert Pi.face(convex_polygon_face(G, (0, 1, 2, 4)).constraint).is_facet  # Cor. 3 fails


def test_kitt_prop2_random_seven_points() -> None:
    """KITT §5 Prop. 2 on a random 7-point set: the criterion decides facethood, both ways."""
    A = random_uniform(7, 2, seed=4, bound=100)
    G = edge_graph(A)
    Pi = P_ind(A)
    assert len(Pi.vertices) == 704 and Pi.dimension == len(G.labels) == 15
    outcome = []
    for R in convex_regions(A, 4):
        face = Pi.face(convex_polygon_face(G, R.polygon).constraint)
        facet, witness = prop2_facet_criterion(G, R.polygon)
        assert face.valid and face.is_facet == facet
        if witness is not None:  # the witness is 0 on the whole face
            k = G.index[witness]
            assert all(v[k] == 0 for v in face.vertices)
        outcome.append(facet)
    assert (len(outcome), outcome.count(True)) == (37, 34)


def test_prop2_errors() -> None:
    sq = PointConfiguration([[0, 0], [2, 0], [2, 2], [0, 2], [1, 1]])
    G = edge_graph(sq)
    with pytest.raises(NotInGeneralPosition, match=r"diagonal \(0, 2\) of polygon"):
        prop2_facet_criterion(G, (0, 1, 2, 3))
    assert convex_polygon_face(G, (0, 1, 2, 3)).terms == ()  # both diagonals dropped
    with pytest.raises(InvalidConfiguration, match="not in strictly convex position"):
        convex_polygon_face(G, (0, 1, 2, 4))
    assert [len(polygon_triangulations(k)) for k in range(3, 10)] == [1, 2, 5, 14, 42, 132, 429]


# ------------------------------------------------------------------------- validity
def _random_configuration(n: int, seed: int, gp: bool) -> PointConfiguration:
    return random_uniform(n, 2, seed=seed, bound=40 if gp else 5, general_position=gp)


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(n=st.integers(4, 7), seed=st.integers(0, 10**6), gp=st.booleans())
def test_every_cut_is_valid_for_every_triangulation(n: int, seed: int, gp: bool) -> None:
    A = _random_configuration(n, seed, gp)
    if not A.is_full_dimensional:
        return
    cases: list[tuple[IntersectionGraph, bool, tuple[str, ...]]] = [
        (edge_graph(A, fine=True), True, EDGE_FAMILIES),
        (edge_graph(A, fine=False), False, tuple(f for f in EDGE_FAMILIES if f != "dominance")),
        (triangle_graph(A, fine=True), True, TRIANGLE_FAMILIES),
        (triangle_graph(A, fine=False), False, TRIANGLE_FAMILIES),
    ]
    for G, fine, families in cases:
        if not G.labels:
            continue
        points = vectors(A, G, fine)
        assert points
        for f in families:
            opts = {"max_length": 7} if f.endswith("odd-cycle") else {}
            for c in generate(f, G, **opts):
                for x in points:
                    assert c.violation(x) <= 0, (c.name, x)


def test_dominance_is_not_valid_for_non_fine_triangulations() -> None:
    # triangle with an interior point: the non-fine triangulation uses no coordinate edge
    A = PointConfiguration([[0, 0], [4, 0], [0, 4], [1, 1]])
    G = edge_graph(A, fine=False)
    dom = list(generate("dominance", G))
    assert dom and all(c.violation({}) == 1 for c in dom)


# ----------------------------------------------------------------------- separation
def _lp_points(P: Polytope, seeds: range) -> list[dict]:
    """Vertices of P maximizing pseudo-random objectives (exact cdd LPs)."""
    import random

    out = []
    for s in seeds:
        rng = random.Random(s)
        res = P.optimize([rng.randint(1, 10) for _ in P.labels], method="cdd")
        if res.vertex is not None and any(v.denominator > 1 for v in res.vertex):
            out.append(P.point_dict(res.vertex))
    return out


def _edge_point(P: Polytope, v: Sequence[Fraction]) -> dict[tuple[int, ...], Fraction]:
    """``P.point_dict(v)`` with its labels narrowed to the edge/triangle tuples they are."""
    x: dict[tuple[int, ...], Fraction] = {}
    for lab, a in P.point_dict(v).items():
        assert isinstance(lab, tuple)
        x[lab] = a
    return x


_FAMILY_CACHE: dict[tuple[IntersectionGraph, str], list[Cut]] = {}


def _family(G: IntersectionGraph, f: str) -> list[Cut]:
    key = (G, f)  # graphs hash by identity; the key keeps G alive
    if key not in _FAMILY_CACHE:
        _FAMILY_CACHE[key] = list(generate(f, G))
    return _FAMILY_CACHE[key]


def _assert_separation_exact(x: dict, G: IntersectionGraph, families: tuple[str, ...]) -> int:
    """separate() returns exactly the violated members of each family (brute force)."""
    supp = {lab for lab, v in x.items() if v}
    found = 0
    for f in families:
        got = separate([f], G, x, odd_cycle_method="enumerate")
        assert all(c.violation(x) > 0 and c.family == f for c in got)
        viol = [c.violation(x) for c in got]
        assert viol == sorted(viol, reverse=True)
        brute = [c for c in _family(G, f) if c.violation(x) > 0]
        if f.endswith("clique"):
            # one cut per maximal clique of the support graph: the projections agree
            proj = {frozenset(c.support) & supp for c in brute}
            maximal = {p for p in proj if not any(p < q for q in proj)}
            assert {frozenset(c.support) & supp for c in got} == maximal
            assert {c.name for c in got} <= {c.name for c in _family(G, f)}
        else:
            assert sorted(c.name for c in got) == sorted(c.name for c in brute), f
        found += len(got)
    return found


def test_separation_matches_brute_force_hexagon() -> None:
    A = convex_polygon(6)
    G = edge_graph(A)
    total = 0
    for v in P_rel(A).fractional_vertices:
        x = {lab: val for lab, val in zip(G.labels, v, strict=True) if val}
        total += _assert_separation_exact(x, G, EDGE_FAMILIES)
    assert total > 0


@settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(n=st.integers(6, 8), seed=st.integers(0, 10**6))
def test_separation_matches_brute_force_random(n: int, seed: int) -> None:
    A = random_uniform(n, 2, seed=seed, bound=100)
    G = edge_graph(A)
    for P in (P_rel(A), relaxed_mwt(A)):
        for x in _lp_points(P, range(2)):
            _assert_separation_exact(x, G, EDGE_FAMILIES)


def test_triangle_separation_matches_brute_force() -> None:
    A = pentagon_center()
    T = triangle_graph(A)
    cons = [Constraint.from_dict(T.labels, {t: 1}, 0, sense=">=") for t in T.labels]
    cons += [Constraint.from_dict(T.labels, {s: 1, t: 1}, 1) for s, t in T.graph.edges()]
    P = Polytope.from_h(T.labels, cons)
    points = [TI_HALF_POINT, *_lp_points(P, range(6))]
    assert sum(_assert_separation_exact(x, T, TRIANGLE_FAMILIES) for x in points) > 0


def test_shortest_path_odd_cycles() -> None:
    """The GLS search returns violated chordless odd cycles, the most violated among them
    whenever x satisfies the triangle (3-clique) inequalities."""
    hexagon = convex_polygon(6)
    P = P_rel(hexagon, ["clique"])
    points = [(hexagon, _edge_point(P, v)) for v in P.fractional_vertices]
    A8 = random_uniform(8, 2, seed=4, bound=100)
    points += [(A8, x) for x in _lp_points(P_rel(A8, ["clique"]), range(4))]
    checked = 0
    for A, x in points:
        G = edge_graph(A)
        exact = separate(["odd-cycle"], G, x, odd_cycle_method="enumerate")
        gls = separate(["odd-cycle"], G, x, odd_cycle_method="shortest-path")
        names = {c.name for c in exact}
        assert {c.name for c in gls} <= names
        if exact:
            assert gls and gls[0].violation(x) == exact[0].violation(x)
            checked += 1
    assert checked > 0


def test_separation_errors() -> None:
    A = convex_polygon(6)
    with pytest.raises(InvalidConfiguration, match="unknown cut family 'cliques'"):
        separate(["cliques"], A, {})
    with pytest.raises(InvalidConfiguration, match="separate edge and triangle families"):
        separate(["clique", "triangle-clique"], A, {})
    with pytest.raises(InvalidConfiguration, match=r"\(0, 1, 2\), which is not a coordinate"):
        separate(["clique"], A, {(0, 1, 2): 1})
    with pytest.raises(InvalidConfiguration, match="float"):
        separate(["clique"], A, {(0, 2): 0.5})
    with pytest.raises(InvalidConfiguration, match="need a triangle graph"):
        separate(["triangle-clique"], edge_graph(A), {})
    with pytest.raises(InvalidConfiguration, match="live on triangle coordinates"):
        list(generate("triangle-clique", edge_graph(A)))
    with pytest.raises(InvalidConfiguration, match="unknown cut family"):
        list(generate("nope", edge_graph(A)))
    # hull edges given in x are ignored (they are in every triangulation)
    assert separate(["dominance"], A, {(0, 1): 1}) != []


def test_separation_speed_thousand_edges() -> None:
    """Separation scans ~10^3 edges quickly; a point of P_max violates no valid cut."""
    A = random_uniform(46, 2, seed=7)
    t0 = time.perf_counter()
    G = edge_graph(A)
    build_time = time.perf_counter() - t0
    assert len(G.labels) > 900
    # placing in lexicographic order (and its reverse) uses every point: spanning
    order = sorted(range(A.n), key=lambda i: A.points[i])
    T1 = placing_triangulation(A, tuple(order))
    T2 = placing_triangulation(A, tuple(reversed(order)))
    x: dict = {}
    for T in (T1, T2):
        for e in {e for t in T for e in itertools.combinations(t, 2) if e in G.index}:
            x[e] = x.get(e, 0) + HALF
    assert sum(x.values()) == G.M
    t0 = time.perf_counter()
    cuts = separate(["clique", "odd-cycle", "dominance", "convex-polygon", "polygon-face"], G, x)
    elapsed = time.perf_counter() - t0
    assert cuts == []
    assert elapsed < 20 and build_time < 20, (build_time, elapsed)
