"""Optimal triangulations by LP/IP (TI §3-4, KITT §6, YY §1), checked against exact references.

References: dynamic programs for convex polygons (and a convex polygon with its center),
brute force over all triangulations (:func:`geometry.enumeration.triangulations`), the
Delaunay triangulation (max-min angle in the plane), and the papers' numbers.
"""

from __future__ import annotations

import io
import json
from contextlib import redirect_stdout
from fractions import Fraction
from functools import cache
from typing import TypedDict

import pytest

from formulations.bottleneck import min_max_edge, solve_bottleneck
from formulations.experiments import packing_lp, rational_edge_costs, restricted_mwt
from formulations.model import cocircuit_model, edge_model, from_system
from formulations.objectives import SqrtSum, angle_badness, aspect_ratio, linear_cost, squared_volume
from formulations.solve import build_model, solve
from geometry.configuration import PointConfiguration
from geometry.enumeration import triangulations
from geometry.errors import InvalidConfiguration
from geometry.named import convex_polygon, cube, pentagon_center, polygon_center, random_uniform


class _PaperValues(TypedDict):
    kirsanov_gap: float
    cube_min_max: tuple[int, int]


#: Values from the papers, with their source.
PAPER: _PaperValues = {
    "kirsanov_gap": 1.0019,  # YY §1: the 13-gon with its center, integrality gap "just above 1"
    "cube_min_max": (5, 6),  # the 3-cube: 5 or 6 tetrahedra (TI §1, Fig. 1 bistellar flip)
}


def length(A: PointConfiguration, i: int, j: int) -> SqrtSum:
    return SqrtSum.sqrt(squared_volume(A, (i, j)))


def exact_min(values: list[SqrtSum]) -> SqrtSum:
    best = values[0]
    for v in values[1:]:
        if v.compare(best) < 0:
            best = v
    return best


def convex_dp(A: PointConfiguration, order: list[int]) -> SqrtSum:
    """Exact O(n^3) minimum weight triangulation of a convex polygon (vertices in order)."""
    n = len(order)

    @cache
    def T(a: int, b: int) -> SqrtSum:  # polygon order[a..b], chord (a, b) not counted
        if b - a < 2:
            return SqrtSum()
        cands = []
        for k in range(a + 1, b):
            c = T(a, k) + T(k, b)
            if k > a + 1:
                c = c + length(A, order[a], order[k])
            if b > k + 1:
                c = c + length(A, order[k], order[b])
            cands.append(c)
        return exact_min(cands)

    perimeter = sum((length(A, order[i], order[(i + 1) % n]) for i in range(n)), SqrtSum())
    return perimeter + T(0, n - 1)


def polygon_center_dp(A: PointConfiguration) -> SqrtSum:
    """Exact MWT of a convex polygon 1..k (counterclockwise) with one interior point 0.

    The neighbours of 0 split the polygon into convex pieces: over cyclic neighbour
    sequences s_0 < s_1 < ... (with 0 to the left of each chord s_i s_{i+1}), the weight
    is sum |0 s_i| + the convex DP of each piece s_i..s_{i+1} (chord included).
    """
    k = A.n - 1
    order = list(range(1, k + 1))

    @cache
    def piece(a: int, b: int) -> SqrtSum:  # the convex piece a..b (cyclic), all its edges counted
        idx = [order[(a + t) % k] for t in range((b - a) % k + 1)]
        return length(A, idx[0], idx[1]) if len(idx) == 2 else convex_dp(A, idx)

    best: SqrtSum | None = None
    for s0 in range(k):
        # shortest path over neighbour sequences from s0 around back to s0
        @cache
        def path(cur: int, s0: int = s0) -> SqrtSum | None:
            if (cur - s0) % k == 0 and cur != s0:
                return SqrtSum()
            opts = []
            for step in range(1, k):
                nxt = cur + step
                if nxt - s0 > k:
                    break
                a, b = order[cur % k], order[nxt % k]
                if A.orientation((0, a, b)) <= 0:
                    break  # the angle at the centre would reach pi
                rest = path(nxt)
                if rest is not None:
                    opts.append(piece(cur % k, nxt % k) + length(A, 0, b) + rest)
            return exact_min(opts) if opts else None

        v = path(s0)
        if v is not None and (best is None or v.compare(best) < 0):
            best = v
    assert best is not None
    return best


def weight_of(A: PointConfiguration, simplices: list[tuple[int, ...]]) -> SqrtSum:
    return linear_cost(A, simplices, "weight").total(range(len(simplices)))


# ---------------------------------------------------------------------------- convex polygons
@pytest.mark.parametrize("n", [5, 6, 7, 9, 12])
def test_convex_polygon_lp_integral_and_equal_to_dp(n: int) -> None:
    """YY §1 / Dantzig et al.: for a convex polygon the LP is integral and equals the DP."""
    A = convex_polygon(n)
    r = solve(A, objective="weight", lp_only=True)
    assert r.lp_integral and r.guarantee == "exact" and r.triangulation is not None
    assert r.value is not None and r.value.compare(convex_dp(A, list(range(n)))) == 0


def test_kirsanov_13gon_with_center() -> None:
    """YY §1 (YY-kirsanov): LP over empty triangles with interior edges at half length is
    strictly below the MWT of the 13-gon with its center; integrality gap just above 1."""
    A = polygon_center(13)
    lp = solve(A, objective="weight", lp_only=True)
    assert lp.lp_guarantee == "exact" and not lp.lp_integral
    lp_value = lp.lp_exact_value
    assert lp_value is not None
    mwt = polygon_center_dp(A)
    ip = solve(A, objective="weight")
    assert ip.value is not None and ip.value.compare(mwt) == 0  # HiGHS' B&B agrees with the exact DP
    assert lp_value.compare(mwt) < 0  # strictly below, exactly
    ratio = float(mwt) / float(lp_value)
    assert ratio == pytest.approx(PAPER["kirsanov_gap"], abs=2e-4)
    # the rigorous rounded-dual bound sits below the exact LP value
    assert lp.lp_lower_bound is not None and lp_value.compare(lp.lp_lower_bound) >= 0


@cache
def _center_dp(denominator: int) -> SqrtSum:
    return polygon_center_dp(polygon_center(13, denominator=denominator))


@pytest.mark.parametrize(
    "denominator, formulation",
    [
        (10**4, "2"),
        (10**4, "edge"),
        (10**5, "edge"),
        pytest.param(10**4, "1", marks=pytest.mark.slow),
        pytest.param(10**5, "2", marks=pytest.mark.slow),
    ],
)
def test_near_tie_13gon_center_proved_exactly(denominator: int, formulation: str) -> None:
    """The 13-gon + center on a fine rational grid has triangulations 4e-8 apart: HiGHS'
    floating-point branch and bound stopped at a non-optimal one (18.798885360 against
    18.798885319 at denominator 10^4) and called it optimal.  The exact branch and bound
    (:mod:`formulations.branch_bound`) must return the optimum of the exact DP."""
    A = polygon_center(13, denominator=denominator)
    r = solve(A, formulation=formulation, objective="weight")
    assert r.lp_integral is False
    assert r.value is not None and r.value.compare(_center_dp(denominator)) == 0
    assert r.guarantee == "exact" and r.optimal


def test_prove_optimal_rejects_a_wrong_incumbent() -> None:
    """Started from a non-optimal triangulation, the exact search finds the optimum."""
    from formulations.branch_bound import prove_optimal
    from formulations.solve import _scaled, model_cost

    A = polygon_center(13, denominator=10**4)
    m = build_model(A, 2, True)
    c = model_cost(A, m, "2", "weight")
    cvec, s = _scaled(c)
    fan = [m.column_index()[(0, i, i % 13 + 1) if i < 13 else (0, 1, 13)] for i in range(1, 14)]
    assert not m.check_integral_point(fan)
    pr = prove_optimal(m, c, cvec, s, incumbent=fan, top=range(m.n_cols))
    assert pr.guarantee == "exact" and pr.open_nodes == 0 and pr.value is not None
    assert pr.value.compare(_center_dp(10**4)) == 0 and pr.value.compare(c.total(fan)) < 0
    assert pr.gap == 0.0


# ---------------------------------------------------------------------------- brute force
@cache
def _all_fine(name: str, n: int, d: int, seed: int) -> tuple[PointConfiguration, list[list[tuple[int, ...]]]]:
    A = random_uniform(n, d, seed=seed, bound=1000)
    return A, [sorted(T.simplices) for T in triangulations(A, fine=True)]


@pytest.mark.parametrize("n, seed", [(7, 0), (8, 1), (9, 2)])
def test_planar_brute_force_weight_cardinality(n: int, seed: int) -> None:
    A, Ts = _all_fine("p", n, 2, seed)
    best = exact_min([weight_of(A, T) for T in Ts])
    r = solve(A, objective="weight")
    assert r.optimal and r.value is not None and r.value.compare(best) == 0
    card = solve(A, objective="cardinality")
    assert card.value is not None and card.value.rational_value() == len(Ts[0])
    assert len({len(T) for T in Ts}) == 1  # 2n - h - 2 in the plane


@pytest.mark.parametrize("n, seed", [(7, 3), (9, 4)])
def test_planar_brute_force_bottlenecks(n: int, seed: int) -> None:
    A, Ts = _all_fine("p", n, 2, seed)

    def worst(T: list[tuple[int, ...]], f) -> SqrtSum:  # type: ignore[no-untyped-def]
        vals = [f(s) for s in T]
        out = vals[0]
        for v in vals[1:]:
            if v.compare(out) > 0:
                out = v
        return out

    ar_of = cache(lambda s: aspect_ratio(A, s))
    bad_of = cache(lambda s: angle_badness(A, s))
    ar = solve(A, objective="max-aspect-ratio")
    best_ar = exact_min([worst(T, ar_of) for T in Ts])
    assert ar.value is not None and ar.value.compare(best_ar) == 0 and ar.guarantee in ("exact", "float")
    ang = solve(A, objective="min-angle")
    best_ang = exact_min([worst(T, bad_of) for T in Ts])
    assert ang.value is not None and ang.value.compare(best_ang) == 0


@pytest.mark.parametrize("seed", [0, 5])
def test_delaunay_maximizes_the_minimum_angle(seed: int) -> None:
    from geometry.delaunay import delaunay_triangulation

    A = random_uniform(25, 2, seed=seed)
    r = solve_bottleneck(A, "min-angle")
    D = sorted(delaunay_triangulation(A).simplices)
    dmax = max((angle_badness(A, s) for s in D), key=float)
    assert r.value is not None and r.value.compare(dmax) == 0 and r.guarantee == "exact"


@pytest.mark.parametrize("n, seed", [(6, 0), (7, 1)])
def test_3d_brute_force(n: int, seed: int) -> None:
    A, Ts = _all_fine("s", n, 3, seed)
    sizes = [len(T) for T in Ts]
    fewest = solve(A, objective="cardinality").value
    assert fewest is not None and fewest.rational_value() == min(sizes)
    most = solve(A, objective="max-cardinality").value
    assert most is not None and most.rational_value() == max(sizes)
    w = solve(A, objective="weight")
    assert w.value is not None and w.value.compare(exact_min([weight_of(A, T) for T in Ts])) == 0


@pytest.mark.parametrize("formulation", [0, 1, 2])
def test_cube_has_5_and_6_tetrahedra(formulation: int) -> None:
    lo, hi = PAPER["cube_min_max"]
    C = cube(3)
    fewest = solve(C, formulation=formulation, objective="cardinality").value
    assert fewest is not None and fewest.rational_value() == lo
    r = solve(C, formulation=formulation, objective="max-cardinality")
    assert r.value is not None and r.value.rational_value() == hi and r.optimal


def test_formulations_agree_on_weight() -> None:
    A = random_uniform(7, 2, seed=6, bound=1000)
    vals = [solve(A, formulation=f, objective="weight").value for f in (0, 1, 2, "edge")]
    first = vals[0]
    assert first is not None
    assert all(v is not None and v.compare(first) == 0 for v in vals)
    B = random_uniform(6, 3, seed=2, bound=1000)
    vals = [solve(B, formulation=f, objective="weight").value for f in (0, 1, 2)]
    first = vals[0]
    assert first is not None
    assert all(v is not None and v.compare(first) == 0 for v in vals)


# ---------------------------------------------------------------------------- TI §4.1
@pytest.mark.parametrize(
    "n, d, seed", [(20, 2, 0), (40, 2, 1), (80, 2, 2), (10, 3, 0), (15, 3, 1), (20, 3, 0)]
)
def test_weight_lp_is_integral_on_uniform_points(n: int, d: int, seed: int) -> None:
    """TI-integral-weights: the LP relaxation of Formulation 2 has integral optima for the
    minimum weight on uniform random points; certified bound within 1e-9 relative."""
    A = random_uniform(n, d, seed=seed)
    r = solve(A, objective="weight", exact=n <= 15)
    assert r.lp_integral and r.optimal and r.guarantee in ("exact", "certified-bound")
    assert r.value is not None and r.lp_lower_bound is not None
    assert r.value.compare(r.lp_lower_bound) >= 0
    assert r.value.compare(r.lp_lower_bound * (1 + Fraction(1, 10**9))) <= 0
    assert r.statistics["rows"] <= n * (n - 1) * (n - 2 if d == 3 else 1) // (6 if d == 3 else 2)


@pytest.mark.slow
def test_fractional_weight_optimum_in_3d() -> None:
    """Not every uniform instance has an integral weight LP (cf. TI §4.1, "integer solutions
    ... in all the cases"): for ``random_uniform(20, 3, seed=2)`` the LP optimum of
    Formulation 2 is unique (every nonbasic reduced cost is nonzero, decided exactly) and
    fractional, 0.29% below the minimum weight triangulation."""
    A = random_uniform(20, 3, seed=2)
    r = solve(A, objective="weight", exact=True)
    assert r.lp_guarantee == "exact" and not r.lp_integral and r.statistics["lp_unique_optimum"]
    assert r.value is not None and r.lp_exact_value is not None
    assert r.lp_exact_value.compare(r.value) < 0
    assert float(r.value) / float(r.lp_exact_value) == pytest.approx(1.00293, abs=1e-5)


def test_fractional_cardinality_optimum() -> None:
    """TI §4.1: fractional optima appear for the unweighted objective.  A seeded search over
    ``random_uniform(12, 3, seed)``, seeds 0..7, finds seed 5 (LP 47/3 < 16 tetrahedra)."""
    A = random_uniform(12, 3, seed=5)
    r = solve(A, objective="cardinality")
    assert r.lp_integral is False and r.lp_guarantee == "exact"
    assert r.lp_exact_value is not None and r.lp_exact_value.rational_value() == Fraction(47, 3)
    assert r.value is not None and r.value.rational_value() == 16


# ---------------------------------------------------------------------------- models
@pytest.mark.parametrize("n, d, fine", [(7, 2, True), (7, 2, False), (6, 3, True), (7, 3, False)])
def test_cocircuit_model_equals_formulation2(n: int, d: int, fine: bool) -> None:
    from formulations.formulation0 import d_simplices
    from formulations.formulation2 import formulation2

    A = random_uniform(n, d, seed=n + d, bound=100)
    fast = cocircuit_model(A, d_simplices(A, fine))
    ref = from_system(formulation2(A, fine=fine, form="cocircuit"))

    def rows(m):  # type: ignore[no-untyped-def]
        return {
            (
                m.row_names[i],
                frozenset((m.labels[j], a) for j, a in m.exact.row(i)),
                m.exact.lo[i],
                m.exact.hi[i],
            )
            for i in range(m.n_rows)
        }

    assert fast.labels == ref.labels and rows(fast) == rows(ref)


def test_edge_model_matches_edge_graph() -> None:
    from polytopes.edge import EdgeGraph

    A = random_uniform(9, 2, seed=4, bound=1000)
    m, M = edge_model(A)
    G = EdgeGraph(A, hull_edges=True)
    assert m.labels == G.labels and M == G.M
    assert m.n_rows - 1 == G.graph.number_of_edges()


# ---------------------------------------------------------------------------- KITT §6
@pytest.mark.parametrize("n, seed", [(8, 0), (10, 1), (12, 2)])
def test_nemhauser_trotter(n: int, seed: int) -> None:
    """KITT-nt: half-integral LP optimum (verified exactly, rational costs = lengths rounded
    down to 2^-30) whose integral coordinates agree with an optimal integer solution."""
    A = random_uniform(n, 2, seed=seed)
    r = packing_lp(A)
    assert r.lp_certified and r.half_integral and r.fixing_agrees
    assert r.is_triangulation  # U = max c + eps: every coefficient positive
    mwt, _ = restricted_mwt(A, r.costs, max(r.costs.values()) + 1)
    assert mwt is not None and r.M * r.U - mwt == r.ip_value  # the packing optimum is the MWT


@pytest.mark.parametrize("n, seed", [(8, 3), (9, 4), (12, 5)])
def test_kitt_prop4(n: int, seed: int) -> None:
    """KITT-prop4: with U_l < U < max c a triangulation returned by the packing problem is
    the MWT among triangulations with edges shorter than U (brute force for n <= 9)."""
    A = random_uniform(n, 2, seed=seed, bound=1000 if n <= 9 else None)
    c = rational_edge_costs(A, [(i, j) for i in range(n) for j in range(i + 1, n)], "squared")
    Ul, _ = min_max_edge(A, c)
    cmax = max(c.values())
    U = Ul + (cmax - Ul) / 7
    assert U not in c.values() and Ul < U < cmax
    r = packing_lp(A, U=U, costs=c)
    best, _ = restricted_mwt(A, r.costs, U)
    assert best is not None  # U > U_l: some triangulation uses only short edges
    if r.is_triangulation:
        assert sum(c[e] for e in r.ip_edges) == best
    if n <= 9:
        Ts = [sorted(T.edges()) for T in triangulations(A, fine=True)]
        short = [sum(c[e] for e in T) for T in Ts if all(c[e] < U for e in T)]
        assert min(short) == best


# ---------------------------------------------------------------------------- errors, CLI
@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"formulation": 3}, "unknown formulation 3"),
        (
            {"formulation": "edge", "objective": "cardinality"},
            "edge formulation supports the weight objective only",
        ),
        ({"formulation": "edge", "objective": "min-angle"}, "bottleneck over simplices"),
        ({"objective": "area"}, "unknown objective 'area'"),
    ],
)
def test_bad_requests(kwargs: dict, message: str) -> None:  # type: ignore[type-arg]
    with pytest.raises(InvalidConfiguration, match=message):
        solve(pentagon_center(), **kwargs)


def test_bad_inputs() -> None:
    with pytest.raises(InvalidConfiguration, match="needs a PointConfiguration"):
        solve([[0, 0], [1, 0], [0, 1]])  # type: ignore[arg-type]
    with pytest.raises(InvalidConfiguration, match="planar"):
        build_model(cube(3), "edge")
    with pytest.raises(InvalidConfiguration, match="lower-dimensional"):
        solve(PointConfiguration([[0, 0], [1, 1], [2, 2]]))


def _cli(argv: list[str]) -> tuple[int, str]:
    from tripoly.cli import main

    buf = io.StringIO()
    with redirect_stdout(buf):
        rc = main(argv)
    return rc, buf.getvalue()


def test_cli_formulation_sizes_and_write(tmp_path) -> None:  # type: ignore[no-untyped-def]
    rc, out = _cli(["formulation", "2", "pentagon-center", "--fine", "--json"])
    d = json.loads(out)
    assert rc == 0 and (d["variables"], d["equations"], d["inequalities"]) == (15, 15, 0)
    rc, out = _cli(["formulation", "0", "pentagon-center", "--json"])
    d = json.loads(out)
    assert (d["variables"], d["equations"]) == (20, 1)  # TI §2.5: 20 triangles
    for suffix in (".lp", ".mps"):
        path = tmp_path / f"p2{suffix}"
        rc, _ = _cli(["formulation", "2", "pentagon-center", "--fine", "--write", str(path), "--json"])
        from polytopes.highs import new_highs

        h = new_highs()
        h.readModel(str(path))
        assert rc == 0 and (h.getNumCol(), h.getNumRow()) == (15, 15)


def test_cli_mwt_json() -> None:
    rc, out = _cli(["mwt", "convex:8", "--json"])
    d = json.loads(out)
    keys = {
        "objective",
        "weight",
        "triangulation",
        "optimal",
        "lp_value",
        "lp_integral",
        "seconds",
        "guarantee",
        "statistics",
    }
    assert (
        rc == 0
        and keys <= d.keys()
        and d["optimal"]
        and d["guarantee"] == "exact"
        and len(d["triangulation"]) == 6
    )
    rc, out = _cli(["mwt", "cube:3", "--objective", "max-cardinality", "--json"])
    assert rc == 0 and json.loads(out)["weight"] == 6.0


def test_cli_mwt_usage_errors(capsys) -> None:  # type: ignore[no-untyped-def]
    from tripoly.cli import main

    assert main(["mwt", "convex:6", "--formulation", "edge", "--objective", "cardinality"]) == 2
    assert "supports --objective weight only" in capsys.readouterr().err
    assert main(["mwt", "convex:6", "--angle", "solid"]) == 2
    assert "--angle goes with --objective min-angle" in capsys.readouterr().err
