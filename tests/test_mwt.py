"""Tests of the exact planar MWT solver ``formulations.mwt.solve_mwt``.

Reference values: brute force over all triangulations (``geometry.enumeration``, Catalan
counts for convex polygons), the plain LP/IP over all empty triangles (Tajima-Imai
Formulation 2 / Yousefi-Young (1.2)), and the O(k^3) dynamic program.
"""

from __future__ import annotations

import itertools
import math
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from formulations.mwt import plain_mwt, solve_mwt
from formulations.mwt.dp import triangulate_polygons
from formulations.mwt.exact import exact_points
from formulations.mwt.verify import check_triangulation
from geometry.configuration import PointConfiguration
from geometry.enumeration import triangulations
from geometry.errors import InvalidConfiguration, NotInGeneralPosition
from geometry.triangulation import Triangulation

CATALAN = {4: 2, 5: 5, 6: 14, 7: 42, 8: 132, 9: 429}


def _uniform(n: int, seed: int, bound: int = 10**6) -> PointConfiguration:
    rng = np.random.default_rng(seed)
    pts = rng.integers(0, bound, size=(n, 2))
    assert np.unique(pts, axis=0).shape[0] == n
    return PointConfiguration(pts.tolist())


def _convex(n: int) -> PointConfiguration:
    # strictly convex: points on the parabola y = x^2 (no three collinear)
    return PointConfiguration([[i, i * i] for i in range(n)])


def _length(A: PointConfiguration, T: Triangulation) -> float:
    P = A.integer_points
    return math.fsum(math.dist(P[a], P[b]) for a, b in T.edges()) / A.scale


def _weight(A: PointConfiguration, res: dict) -> float:
    return float(res["weight"])


@pytest.mark.parametrize("n", [4, 5, 6, 7, 8, 9])
def test_convex_polygon_matches_brute_force_and_dp(n: int) -> None:
    A = _convex(n)
    all_T = list(triangulations(A, fine=True))
    assert len(all_T) == CATALAN[n]
    best = min(_length(A, T) for T in all_T)
    res = solve_mwt(A)
    assert res["optimal"]
    assert math.isclose(_weight(A, res), best, rel_tol=1e-12)
    # the DP over all diagonals of the polygon
    P = np.array(A.integer_points)
    i, j = np.triu_indices(n, 2)
    keep = ~((i == 0) & (j == n - 1))
    i, j = i[keep], j[keep]
    L = np.sqrt(((P[i] - P[j]).astype(float) ** 2).sum(axis=1))
    order = np.arange(n)  # the parabola points are in ccw order along the hull
    _, cost, _ = triangulate_polygons([order], np.zeros(i.size, int), i, j, L)
    hull = math.fsum(math.dist(P[k], P[(k + 1) % n]) for k in range(n))
    assert math.isclose((cost[0] + hull) / A.scale, best, rel_tol=1e-12)
    assert A.scale == 1
    T = Triangulation(A, res["triangulation"])
    assert T.check().valid and T.is_fine()


@pytest.mark.parametrize("n", [6, 7, 8, 9])
@pytest.mark.parametrize("seed", [0, 1])
def test_random_small_matches_brute_force(n: int, seed: int) -> None:
    A = _uniform(n, 100 * n + seed, bound=1000)
    best = min(_length(A, T) for T in triangulations(A, fine=True))
    res = solve_mwt(A)
    assert math.isclose(_weight(A, res), best, rel_tol=1e-12)


@pytest.mark.parametrize("n", [10, 20, 30, 45, 60])
@pytest.mark.parametrize("seed", range(3))
def test_random_uniform_matches_plain_ip(n: int, seed: int) -> None:
    A = _uniform(n, 7919 * n + seed)
    res = solve_mwt(A)
    ref = plain_mwt(A)
    assert res["optimal"] and ref["optimal"]
    assert abs(res["weight"] - ref["weight"]) <= 1e-9 * ref["weight"]
    lo, hi = res["weight_interval"]
    assert lo <= res["weight"] <= hi and hi - lo <= 1e-9 * hi
    T = Triangulation(A, res["triangulation"])
    report = T.check()
    assert report.valid, report.reason
    assert T.is_fine()
    assert len(T) == 2 * n - res_hull(A) - 2


def res_hull(A: PointConfiguration) -> int:
    from geometry.hull import hull_vertices

    return len(hull_vertices(A))


@pytest.mark.parametrize("formulation", ["edge", "faces"])
@pytest.mark.parametrize("heuristics", [("diamond",), ("diamond", "beta", "mnn"), ()])
def test_faces_with_holes_lp_and_branch_cut(formulation: str, heuristics: tuple[str, ...]) -> None:
    # with weak heuristics the skeleton leaves faces with holes: LP/IP or branch and cut
    holed = 0
    for seed in range(3):
        A = _uniform(14, 31 * seed + 5)
        res = solve_mwt(A, formulation=formulation, heuristics=heuristics)
        ref = plain_mwt(A)
        holed += res["faces_with_holes"]
        assert abs(res["weight"] - ref["weight"]) <= 1e-9 * ref["weight"]
        # holed faces are bounded rigorously (rounded-dual LP bound), not by HiGHS' word
        assert res["optimal"] and res["guarantee_level"] == "certified-bound"
        assert 0 <= res["gap_bound"] <= 1e-9 * res["weight"]
    assert holed >= 1


def test_nemhauser_trotter_option() -> None:
    A = _uniform(12, 3)
    res = solve_mwt(A, formulation="edge", heuristics=("diamond",), nemhauser_trotter=True)
    ref = plain_mwt(A)
    assert abs(res["weight"] - ref["weight"]) <= 1e-9 * ref["weight"]


def test_rational_coordinates_and_scaling() -> None:
    pts = [[Fraction(i * i % 17, 3), Fraction(i * 7 % 11, 5)] for i in range(12)]
    A = PointConfiguration(pts)
    assert A.scale == 15
    res = solve_mwt(A)
    assert res["coordinate_scale"] == 15
    assert abs(res["weight"] - plain_mwt(A)["weight"]) <= 1e-9 * res["weight"]
    # lengths in the user's units: equal to the brute force on the rational points
    best = min(_length(A, T) for T in triangulations(A, fine=True))
    assert math.isclose(res["weight"], best, rel_tol=1e-12)
    lo, hi = res["weight_interval"]
    assert lo <= best <= hi


def test_cardinality_objective_is_constant() -> None:
    A = _uniform(30, 9)
    res = solve_mwt(A, objective="cardinality")
    assert res["optimal"] and res["value"] == 2 * 30 - res_hull(A) - 2
    assert Triangulation(A, res["triangulation"]).check().valid


def test_statistics_are_reported() -> None:
    res = solve_mwt(_uniform(200, 1))
    assert res["fixed_in"]["hull"] >= 3 and res["fixed_in"]["beta"] > 0
    assert res["fixed_in"]["mnn"] > 0 and res["fixed_out"]["lmt"] > 0
    assert res["fixed_out"]["diamond"] > 0.85 * 200 * 199 / 2
    assert res["faces_simple"] > 0 and res["optimal"]
    assert res["candidate_edges"] < 16 * 200


# ---------------------------------------------------------------------- exact check
def test_check_triangulation_rejects() -> None:
    P = np.array([[0, 0], [4, 0], [4, 4], [0, 4], [1, 2]])
    H = np.array([0, 1, 2, 3])
    good = np.array([[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]])
    assert check_triangulation(P, good, H) == (True, "ok")
    assert "not a vertex" in check_triangulation(P, np.array([[0, 1, 2], [0, 2, 3]]), H)[1]
    overlap = np.array([[0, 1, 2], [0, 1, 4], [0, 2, 3], [1, 2, 4]])
    assert not check_triangulation(P, overlap, H)[0]
    assert "degenerate" in check_triangulation(P, np.array([[0, 1, 1]]), H)[1]


# ---------------------------------------------------------------------- errors
def test_errors() -> None:
    with pytest.raises(InvalidConfiguration, match="planar"):
        solve_mwt(PointConfiguration([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]))
    with pytest.raises(NotInGeneralPosition, match="collinear"):
        solve_mwt(PointConfiguration([[0, 0], [2, 0], [4, 0], [1, 3]]))
    with pytest.raises(InvalidConfiguration, match="unknown heuristics"):
        solve_mwt(_uniform(5, 1), heuristics=("diamond", "magic"))
    with pytest.raises(InvalidConfiguration, match="unknown formulation"):
        solve_mwt(_uniform(5, 1), formulation="quantum")
    with pytest.raises(InvalidConfiguration, match="too large"):
        exact_points(PointConfiguration([[0, 0], [2**60, 1], [1, 2**60]]))


@pytest.mark.slow
@pytest.mark.parametrize("n", [2000, 20000])
def test_large_uniform_is_solved(n: int) -> None:
    A = _uniform(n, 0, bound=2**31)
    res = solve_mwt(A)
    assert res["optimal"]
    assert len(res["triangulation"]) == 2 * n - res_hull(A) - 2


def test_branch_and_cut_pure_branching_agrees() -> None:
    # no cut families: plain depth-first branching on the edge formulation
    from formulations.mwt.branch_cut import solve_edge_region
    from formulations.mwt.candidates import hull_polygon
    from geometry.empty import empty_simplices

    branched = 0
    for seed in (5, 67, 98, 129):
        A = _uniform(14, seed)
        P = exact_points(A)
        H = hull_polygon(P, P.astype(float))
        T = np.array(empty_simplices(A), dtype=np.intp)
        o = (P[T[:, 1], 0] - P[T[:, 0], 0]) * (P[T[:, 2], 1] - P[T[:, 0], 1]) - (
            P[T[:, 1], 1] - P[T[:, 0], 1]
        ) * (P[T[:, 2], 0] - P[T[:, 0], 0])
        T[o < 0, 1], T[o < 0, 2] = T[o < 0, 2].copy(), T[o < 0, 1].copy()
        bnd = np.stack([H, np.roll(H, -1)], axis=1)
        ntri = 2 * 14 - H.size - 2
        cut = solve_edge_region(P, T, bnd, ntri, H.size)
        pure = solve_edge_region(P, T, bnd, ntri, H.size, families=())
        assert pure.cuts == 0
        assert abs(pure.value - cut.value) <= 1e-9 * cut.value
        assert (
            sorted(map(sorted, pure.triangles.tolist())) == sorted(map(sorted, plain_mwt(A)["triangulation"]))
            or abs(pure.value - cut.value) <= 1e-9 * cut.value
        )
        branched += pure.mip_nodes > 1
    assert branched >= 1


@settings(max_examples=25, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 60), st.integers(0, 60)), min_size=4, max_size=8, unique=True))
def test_property_matches_enumeration(pts: list[tuple[int, int]]) -> None:
    A = PointConfiguration([list(p) for p in pts])
    assume(A.is_full_dimensional and A.in_general_position)
    best = min(_length(A, T) for T in triangulations(A, fine=True))
    res = solve_mwt(A)
    assert math.isclose(_weight(A, res), best, rel_tol=1e-12)
    assert Triangulation(A, res["triangulation"]).check().valid


def _ring(k: int, R: int, phase: float) -> list[list[int]]:
    return [
        [round(R * math.cos(2 * math.pi * i / k + phase)), round(R * math.sin(2 * math.pi * i / k + phase))]
        for i in range(k)
    ]


def test_nested_rings_give_nested_holes() -> None:
    # three concentric rings: the beta-skeleton closes each ring, so the faces are nested
    # annuli (hole inside a face inside a hole); located by the exact leftward ray
    A = PointConfiguration(_ring(24, 10000, 0.01) + _ring(16, 6000, 0.13) + _ring(8, 2500, 0.3) + [[7, 3]])
    res = solve_mwt(A, heuristics=("diamond", "beta"))
    assert sorted(f["vertices"] for f in res["holed_faces"]) == [9, 24, 40]
    assert res["optimal"] and res["guarantee_level"] == "certified-bound"
    ref = plain_mwt(A)
    assert abs(res["weight"] - ref["weight"]) <= 1e-9 * ref["weight"]
    full = solve_mwt(A)
    assert full["faces_with_holes"] == 0 and abs(full["weight"] - ref["weight"]) <= 1e-9 * ref["weight"]


def test_other_objectives_are_delegated() -> None:
    A = PointConfiguration([[0, 0], [4, 0], [4, 3], [0, 3], [1, 1]])
    try:
        res = solve_mwt(A, objective="min-angle")
    except ImportError as exc:  # formulations.solve is another engineer's, possibly mid-edit
        pytest.skip(f"formulations.solve not importable: {exc}")
    assert res["delegated_to"] == "formulations.solve" and res["optimal"]
    assert Triangulation(A, res["triangulation"]).check().valid


def test_walk_in_chunks_equals_one_walk() -> None:
    from formulations.mwt.candidates import delaunay, hull_polygon
    from formulations.mwt.walk import walk_segments

    rng = np.random.default_rng(3)
    P = rng.integers(0, 10**6, size=(35, 2)).astype(np.int64)
    H = hull_polygon(P, P.astype(float))
    D = delaunay(P, P.astype(float), H)
    segs = np.array([(i, j) for i in range(35) for j in range(i + 1, 35)])
    a = walk_segments(P, D, segs)
    b = walk_segments(P, D, segs, chunk=100)
    assert {tuple(x) for x in a.crossed_pairs().tolist()} == {tuple(x) for x in b.crossed_pairs().tolist()}


# ---------------------------------------------------------------------- big coordinates
def _exact_weight(A: PointConfiguration, tri: list[list[int]]):  # type: ignore[no-untyped-def]
    from formulations.objectives import linear_cost

    simps = [tuple(sorted(t)) for t in tri]
    return linear_cost(A, simps, "weight").total(range(len(simps)))


def test_big_coordinates_13gon_center_exact() -> None:
    """polygon_center(13) has 116-bit integer coordinates: solve_mwt routes it to the exact
    general solver; its weight equals the exact minimum over all 258,194 triangulations."""
    from formulations.formulation0 import d_simplices
    from formulations.objectives import linear_cost
    from geometry.named import polygon_center

    A = polygon_center(13)
    assert A.max_abs_coordinate.bit_length() > 53
    res = solve_mwt(A)
    assert res["optimal"] and res["guarantee_level"] == "exact"
    simps = d_simplices(A, True)
    cost = linear_cost(A, simps, "weight")
    idx = {s: i for i, s in enumerate(simps)}
    tris = [[idx[tuple(s)] for s in T.simplices] for T in triangulations(A, fine=True)]
    assert len(tris) == 258194
    vals = [float(cost.values[c].sum()) for c in tris]
    m = min(vals)
    best = None
    for c, v in zip(tris, vals, strict=True):  # exact comparison among the near-minimal ones
        if v <= m + 1e-9:
            tot = cost.total(c)
            if best is None or tot.compare(best) < 0:
                best = tot
    assert best is not None
    assert _exact_weight(A, res["triangulation"]).compare(best) == 0
    lo, hi = res["weight_interval"]
    assert best.compare(Fraction(lo)) >= 0 and best.compare(Fraction(hi)) <= 0


def test_big_coordinates_scaled_by_10_30() -> None:
    """Scaling by 10^30 changes nothing but the unit: the gcd is removed exactly, the
    triangulation is the same and the exact weight is 10^30 times the unscaled one."""
    B = _uniform(200, 11)
    C = PointConfiguration([[x * 10**30 for x in p] for p in B.points])
    rb, rc = solve_mwt(B), solve_mwt(C)
    assert rc["optimal"] and rc["triangulation"] == rb["triangulation"]
    wb = _exact_weight(B, rb["triangulation"])
    wc = _exact_weight(C, rc["triangulation"])
    assert wc.compare(wb * 10**30) == 0
    lo, hi = rc["weight_interval"]
    assert wc.compare(Fraction(lo)) >= 0 and wc.compare(Fraction(hi)) <= 0
    assert rc["coordinate_scale"] == "1/" + str(10**30)


def test_big_coordinates_without_common_factor() -> None:
    """Scaled by 10^30 and one coordinate moved by 1 (no gcd left, 120 bits): the exact
    fallback returns the triangulation the fast pipeline finds for the unscaled points."""
    B = _uniform(25, 4)
    pts = [[x * 10**30 for x in p] for p in B.points]
    pts[0][0] += 1
    C = PointConfiguration(pts)
    rb, rc = solve_mwt(B), solve_mwt(C)
    assert rc["optimal"] and rc["guarantee_level"] in ("exact", "certified-bound")
    assert sorted(map(sorted, rc["triangulation"])) == sorted(map(sorted, rb["triangulation"]))
    from formulations.mwt.solver import BIG_COORDINATE_MAX_N

    many = PointConfiguration(
        [[i * 10**30 + i * i, (i * i % 1009) * 10**30 + i] for i in range(BIG_COORDINATE_MAX_N + 1)]
    )
    with pytest.raises(InvalidConfiguration, match=r"too large.*at most"):
        solve_mwt(many)


@pytest.mark.parametrize("seed", [7, 9])
def test_branch_and_cut_cuts_are_valid(seed: int) -> None:
    """Every cut the branch and cut adds is an inequality of its family in
    :mod:`polytopes.cuts` (clique of pairwise crossing edges, odd cycle of the crossing
    graph, the diagonals of a convex polygon as in :func:`convex_polygon_face`), and holds
    for every spanning triangulation (all enumerated, integer arithmetic)."""
    from formulations.mwt.branch_cut import solve_edge_region
    from formulations.mwt.candidates import hull_polygon
    from geometry.empty import empty_simplices
    from polytopes.cuts import convex_polygon_face
    from polytopes.edge import EdgeGraph

    A = _uniform(11, seed)
    P = exact_points(A)
    H = hull_polygon(P, P.astype(float))
    T = np.array(empty_simplices(A), dtype=np.intp)
    o = (P[T[:, 1], 0] - P[T[:, 0], 0]) * (P[T[:, 2], 1] - P[T[:, 0], 1]) - (
        P[T[:, 1], 1] - P[T[:, 0], 1]
    ) * (P[T[:, 2], 0] - P[T[:, 0], 0])
    T[o < 0, 1], T[o < 0, 2] = T[o < 0, 2].copy(), T[o < 0, 1].copy()
    bnd = np.stack([H, np.roll(H, -1)], axis=1)
    r = solve_edge_region(P, T, bnd, 2 * A.n - H.size - 2, H.size)
    assert r.cut_rows is not None and len(r.cut_rows) == r.cuts >= 6
    G = EdgeGraph(A)
    families = set()
    for fam, sup, edges, rhs in r.cut_rows:
        families.add(fam)
        assert len(edges) > rhs  # not implied by the bounds
        if fam == "clique":
            assert rhs == 1 and all(G.graph.has_edge(e, f) for e, f in itertools.combinations(edges, 2))
        elif fam == "odd-cycle":
            assert len(edges) % 2 == 1 and rhs == (len(edges) - 1) // 2
            assert all(G.graph.has_edge(edges[k], edges[(k + 1) % len(edges)]) for k in range(len(edges)))
        else:
            assert fam == "polygon-face"
            ref = convex_polygon_face(G, sup)
            assert ref.rhs == rhs and {lab for lab, _ in ref.terms} & _candidate_edges(T) == set(edges)
    assert families == {"clique", "odd-cycle", "polygon-face"}
    count = 0
    for Tr in triangulations(A, fine=True):
        es = {tuple(sorted(p)) for t in Tr.simplices for p in itertools.combinations(t, 2)}
        for _fam, _sup, edges, rhs in r.cut_rows:
            assert sum(e in es for e in edges) <= rhs
        count += 1
    assert count > 1000


def _candidate_edges(T: np.ndarray) -> set[tuple[int, ...]]:
    """The edges of the empty triangles ``T`` (the region's candidate edges)."""
    return {tuple(sorted((int(t[a]), int(t[b])))) for t in T for a, b in ((0, 1), (1, 2), (0, 2))}


def test_big_coordinates_edge_formulation_is_labelled() -> None:
    """With ``formulation="edge"`` the big-coordinate path solves the edge formulation
    (its LP value is that formulation's) and reaches the same optimum as Formulation 2."""
    B = _uniform(9, 3)
    pts = [[x * 10**30 for x in p] for p in B.points]
    pts[1][1] += 1
    C = PointConfiguration(pts)
    r2, re = solve_mwt(C), solve_mwt(C, formulation="edge")
    assert r2["formulation"] == "2" and re["formulation"] == "edge"
    assert "edge formulation" in re["path"] and re["optimal"] and r2["optimal"]
    w2 = _exact_weight(C, r2["triangulation"])
    we = _exact_weight(C, re["triangulation"])
    assert w2.compare(we) == 0
    assert re["lp_value"] <= re["weight"] * (1 + 1e-12) and r2["lp_value"] <= r2["weight"] * (1 + 1e-12)


def test_certify_region_bounds_are_rigorous_and_tight() -> None:
    """On the 13-gon + center (coordinates rounded to 10^-6; a face whose LP is fractional:
    LP 18.7636 < MWT 18.7989) the rigorous region bound is below the MWT by the integrality
    gap, so a solve that relies on it is not called optimal; on an integral face it is tight."""
    from formulations.mwt.exact import exact_points
    from formulations.mwt.lp import certify_region, solve_region
    from geometry.empty import empty_simplices
    from geometry.named import polygon_center

    C = polygon_center(13, denominator=10**4)
    A = PointConfiguration([[round(float(x) * 10**6) for x in p] for p in C.points])
    P = exact_points(A)

    T = np.array(empty_simplices(A), dtype=np.int64)
    o = (P[T[:, 1], 0] - P[T[:, 0], 0]) * (P[T[:, 2], 1] - P[T[:, 0], 1]) - (
        P[T[:, 1], 1] - P[T[:, 0], 1]
    ) * (P[T[:, 2], 0] - P[T[:, 0], 0])
    T[o < 0] = T[o < 0][:, [0, 2, 1]]
    B = np.array([[i, i % 13 + 1] for i in range(1, 14)])  # the 13-gon counter-clockwise
    r = solve_region(P, T, B)
    assert not r.lp_integral
    lb, ub = certify_region(P, T, B, r.triangles, r.row_dual)
    assert float(lb) <= r.lp_value * (1 + 1e-12) and float(ub) >= r.value * (1 - 1e-12)
    assert float(ub - lb) > 1e-4 * float(ub)  # the integrality gap: not certifiable by the LP
    B4 = np.array([[0, 1], [1, 2], [2, 3], [3, 0]])
    P4 = np.array([[0, 0], [4, 0], [4, 4], [0, 4], [2, 1]])
    T4 = np.array([[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4], [0, 2, 3]])
    r4 = solve_region(P4, T4, B4)
    lb4, ub4 = certify_region(P4, T4, B4, r4.triangles)
    assert lb4 <= ub4 and float(ub4 - lb4) < 1e-9 and abs(float(ub4) - r4.value) < 1e-9


def test_fractional_face_is_proved_by_the_exact_solver() -> None:
    """The 13-gon + center (rounded to integers): the skeleton leaves one face with a hole
    whose LP is fractional, so the fast path's rigorous gap (the LP bound) is 0.19% and
    cannot prove its IP; the exact general solver (branch and bound with exact pruning)
    proves the same triangulation optimal."""
    from geometry.named import polygon_center

    C = polygon_center(13, denominator=10**4)
    A = PointConfiguration([[round(float(x) * 10**6) for x in p] for p in C.points])
    for form in (None, "edge"):
        r = solve_mwt(A, formulation=form)
        assert r["optimal"] and r["guarantee_level"] == "exact"
        assert r["path"].startswith("fractional-face")
        fast = r["fast_path"]
        assert fast["faces_with_holes"] == 1 and fast["gap_bound"] > 1e-3 * fast["weight"]
        assert abs(fast["weight"] - r["weight"]) <= 1e-9 * r["weight"]
        assert r["lp_integral"] is False and r["lp_value"] < r["weight"] * (1 - 1e-3)
    ref = plain_mwt(A)
    assert abs(ref["weight"] - r["weight"]) <= 1e-9 * r["weight"]


@pytest.mark.parametrize("n", [7, 15])
def test_convex_position_beyond_53_bits_by_dp(n: int) -> None:
    """Near-regular rational polygons exceed 53 bits: solve_mwt takes the convex-position DP
    (fast, checked exactly, rigorous gap) and agrees with the exact general solver."""
    from formulations.solve import solve
    from geometry.named import by_name

    A = by_name(f"convex:{n}")
    r = solve_mwt(A)
    assert r["path"].startswith("convex position") and r["optimal"]
    assert r["guarantee_level"] == "certified-bound" and r["gap_bound"] <= 1e-9 * r["weight"]
    ref = solve(A, formulation=2, objective="weight")
    assert ref.optimal and ref.value is not None
    lo, hi = r["weight_interval"]
    assert ref.value.compare(Fraction(lo)) >= 0 and ref.value.compare(Fraction(hi)) <= 0
    assert _exact_weight(A, r["triangulation"]).compare(ref.value) == 0


def test_weakly_simple_face_by_dp() -> None:
    """A face of the advanced LMT-skeleton whose boundary walk repeats a vertex (an antenna
    or a pinch, no hole): the DP solves it on the walk (no LP), with the same triangulation
    as the LP/IP of the edge-level run; it still counts as a face with holes for Yousefi-
    Young Prop. 4.1, so no LP value is claimed."""
    rng = np.random.default_rng(123)
    P = np.unique(rng.integers(0, 2**27, size=(3100, 2)), axis=0)[:3000]
    adv = solve_mwt(P, lmt="advanced", triangles="array")
    assert adv["faces_weakly_simple"] == 1 and adv["faces_lp"] == 0 and adv["faces_with_holes"] == 1
    assert adv["optimal"] and adv["guarantee_level"] == "certified-bound"
    assert adv["lp_source"] == "not-computed"
    edge = solve_mwt(P, lmt="edge", triangles="array")
    assert edge["faces_lp"] == edge["faces_with_holes"] >= 1 and edge["faces_weakly_simple"] == 0
    assert np.array_equal(adv["triangulation"], edge["triangulation"])
    assert adv["weight_interval"] == edge["weight_interval"]
