"""The computational claims of Tajima-Imai §4 (TI-tables, TI-integral-weights, TI-figures).

Checked with :mod:`formulations.experiments`, :mod:`formulations.solve` and
:mod:`formulations.certify`; their certificates are re-checked by
:mod:`proofs.verify_ti_experiments`.  Registered when :mod:`proofs.catalog` loads its claim modules.

References
----------
.. [TI] Tajima-Imai 1998, §4.1 (Tables 2, 3 and the integrality remark), §4.2 (Figs. 5-7).
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction
from typing import Any

from formulations.experiments import TABLE2 as PAPER_TABLE2
from formulations.experiments import TABLE3 as PAPER_TABLE3
from formulations.formulation2 import formulation2
from geometry.configuration import PointConfiguration, Simplex
from geometry.errors import SolverFailed
from geometry.named import random_uniform
from proofs.catalog import claim
from proofs.certificate import config_from, make_certificate, q, vector_to
from proofs.claims_ti import _holds
from proofs.instance import _row_key
from proofs.result import ClaimResult, Verdict
from proofs.verify_ti_experiments import TABLES_RECOUNT

# ---------------------------------------------------------------------- TI §4 (experiments)
TABLE2 = {n: (rows, cols) for n, (rows, cols, _, _) in PAPER_TABLE2.items()}
"""TI Table 2 (2D): n -> (rows, columns) of Formulation 2 for the spanning MWT (one source:
:data:`formulations.experiments.TABLE2`, which also has the paper's times)."""
TABLE3 = {n: (rows, cols) for n, (rows, cols, _, _) in PAPER_TABLE3.items()}
"""TI Table 3 (3D), from :data:`formulations.experiments.TABLE3`."""
TABLE_SEEDS = (0, 1, 2)
TABLE_TOLERANCE = Fraction(1, 10)
"""Mean column count within 10% of the paper's counts as "close"."""


TIMED_SIZES = {2: (10, 20, 30, 40, 80), 3: (10,)}
"""Sizes whose MWT is also solved (seed 0) for the CPU-time rows; larger ones take minutes."""


@claim(
    "TI-tables",
    "TI §4.1 Tables 2, 3",
    "Formulation 2 (spanning MWT) has C(n,d) rows and one column per empty d-simplex; counts close to Tables 2, 3",
    paper="tables",
)
def tables() -> ClaimResult:
    """Rows of the spanning Formulation 2 (:func:`formulations.model.cocircuit_model`) and
    empty d-simplices (:func:`geometry.empty.empty_simplices`) of the uniform instances of
    :func:`formulations.experiments.instance`, three seeds per size, side by side with the
    paper; the MWT solved by :func:`formulations.experiments.table_row` for the CPU times of
    the small sizes."""
    from math import comb

    from formulations.experiments import instance, table_row
    from formulations.model import cocircuit_model
    from geometry.empty import empty_simplices

    rows_out, configs, ws, ok = [], [], [], []
    for d, table in ((2, TABLE2), (3, TABLE3)):
        for n, (p_rows, p_cols) in table.items():
            cols: list[int] = []
            entry: dict[str, Any] = {"d": d, "n": n}
            for seed in TABLE_SEEDS:
                A = instance(n, d, seed)
                E = empty_simplices(A)
                cols.append(len(E))
                if seed == TABLE_SEEDS[0]:
                    if n in TIMED_SIZES[d]:
                        row = table_row(n, d, seed=seed)
                        entry.update(
                            {
                                "rows": row["rows_nonempty"],
                                "ip_seconds": row["ip_seconds"],
                                "paper_ip_seconds": row["ip_seconds_paper"],
                                "other_seconds": row["other_seconds"],
                                "paper_other_seconds": row["other_seconds_paper"],
                                "lp_integral": row["lp_integral"],
                                "guarantee": row["guarantee"],
                            }
                        )
                    else:
                        entry["rows"] = cocircuit_model(A, E).n_rows
                configs.append(config_from(A))
                inst: dict[str, Any] = {"n": n, "d": d, "rows": comb(n, d)}
                if seed == TABLE_SEEDS[0] and n <= TABLES_RECOUNT.get(d, 0):
                    inst["columns"] = len(E)  # re-counted by the verifier; the others are numbers
                ws.append(inst)
            mean = Fraction(sum(cols), len(cols))
            ratio = mean / p_cols
            ok.append(entry["rows"] == comb(n, d) == p_rows and abs(ratio - 1) <= TABLE_TOLERANCE)
            entry.update(
                {
                    "paper_rows": p_rows,
                    "columns": cols,
                    "mean_columns": float(round(mean, 1)),
                    "paper_columns": p_cols,
                    "ratio": float(round(ratio, 3)),
                }
            )
            rows_out.append(entry)
    deviation = max(abs(float(r["ratio"]) - 1) for r in rows_out)
    numbers: dict[str, Any] = {
        "max_deviation": round(deviation, 3),
        "timed": sum(1 for r in rows_out if "ip_seconds" in r),
        "table": rows_out,
    }
    reason = (
        "CPU times (HiGHS on this machine vs IBM OSL on an RS/6000 in 1998) for 2D n <= 80 and 3D n = 10 "
        "only; the larger MWTs take minutes (benchmarks/bench_tables.py runs them)"
    )
    verdict = _holds(ok)
    cert = make_certificate(
        "TI-tables", verdict, configs, {"instances": ws}, {"max_deviation": numbers["max_deviation"]}
    )
    return ClaimResult("TI-tables", "", verdict, numbers, [c["name"] for c in configs], cert, reason=reason)


WEIGHT_COUNTEREXAMPLE = (11, 19)
"""``formulations.experiments.instance(11, 3, seed=19)`` (unit cube): the min-weight LP of
fine Formulation 2 has a unique, fractional optimum (found by scanning seeds 0..59 of
n = 9..12: the only one)."""


def _weight_faces(labels: Sequence[Simplex], d: int) -> list[Simplex]:
    """The faces in the radicand order of :func:`formulations.objectives.linear_cost`."""
    seen: dict[Simplex, int] = {}
    for t in labels:
        for v in range(d + 1):
            seen.setdefault(t[:v] + t[v + 1 :], len(seen))
    return list(seen)


def fractional_weight_witness(A: PointConfiguration) -> tuple[dict[str, Any], dict[str, Any]]:
    """The exact optimum of the min-weight LP over fine P2 and its dual in ``Q(sqrt)``:
    ``y_e = sum_f Y[e][f] sqrt(q_f)`` (``q_f`` the squared area of face ``f``), from the
    optimal HiGHS basis re-solved exactly (as :func:`formulations.certify.verify_basis`:
    ``A[N, B]^T Y = E_B`` over the rationals, python-flint)."""
    import flint

    from formulations.certify import BASIC, verify_basis
    from formulations.model import from_system, solve_lp
    from formulations.objectives import linear_cost

    F = formulation2(A, fine=True)
    model = from_system(F)
    cost = linear_cost(A, F.labels, "weight")  # type: ignore[arg-type]
    scale = float(max(cost.values)) or 1.0
    sol = solve_lp(model, cost.values / scale)
    cert = verify_basis(model, cost, sol)
    if not cert.optimal:
        raise SolverFailed(f"the weight LP of {A.name} could not be certified: {cert.reason}")
    E = model.exact
    assert sol.col_status is not None and sol.row_status is not None
    B = [j for j in range(E.n_cols) if sol.col_status[j] == BASIC]
    N = [i for i in range(E.n_rows) if sol.row_status[i] != BASIC]
    bpos = {j: k for k, j in enumerate(B)}
    M = flint.fmpq_mat(len(B), len(B))
    for r, i in enumerate(N):
        for j, a in E.row(i):
            if j in bpos:
                M[r, bpos[j]] = flint.fmpq(a, E.row_den[i])
    rads = sorted({k for j in B for k in cost.terms[j]})
    R = flint.fmpq_mat(len(B), len(rads))
    for j in B:
        for k, c in cost.terms[j].items():
            R[bpos[j], rads.index(k)] = flint.fmpq(c.numerator, c.denominator)
    Y = M.transpose().solve(R)
    faces = _weight_faces(F.labels, A.d)  # type: ignore[arg-type]
    ydual: dict[str, list[list[Any]]] = {}
    for r, i in enumerate(N):
        key = _row_key(F, F.rows[i])
        assert key is not None
        entries = []
        for t, k in enumerate(rads):
            v = Y[r, t]
            if v != 0:
                entries.append([list(faces[k]), q(key[1] * Fraction(int(v.p), int(v.q)))])
        if entries:
            ydual[key[0]] = entries
    x = {F.labels[j]: v for j, v in cert.x.items()}
    witness = {
        "kind": "weight-fractional",
        "x": vector_to(x),  # type: ignore[arg-type]
        "radicands": [[list(faces[k]), q(cost.radicands[k])] for k in rads],
        "y": ydual,
    }
    nums = {
        "unique": cert.unique,
        "fractional_coordinates": sum(1 for v in x.values() if v.denominator != 1),
        "lp_value": float(cert.value) if cert.value is not None else None,
    }
    return witness, nums


WEIGHT_SIZES = ((2, 10), (2, 20), (2, 40), (2, 80), (3, 10), (3, 20))
"""Weight LPs run by the catalog (the paper goes to 320 / 30 points; see the reason)."""
CARDINALITY_INSTANCE = (13, 8)
"""``unit_cube_random(13, seed=8)``: its cardinality LP optimum is 43/2 (fractional)."""


def _cardinality_witness(A: PointConfiguration) -> tuple[dict[str, Any], Fraction, int]:
    """The exact LP minimum of the number of d-simplices over fine P2, its optimal vertex
    and dual multipliers (a bound certificate for ``-sum x <= -value``)."""
    from proofs.instance import _optimize, dual_multipliers

    F = formulation2(A, fine=True)
    res = _optimize(F.to_polytope(), {s: Fraction(1) for s in F.labels}, "min")  # type: ignore[misc]
    assert res.value is not None and res.vertex is not None
    x = vector_to({s: v for s, v in zip(F.labels, res.vertex, strict=True)})  # type: ignore[misc]
    frac = sum(1 for v in res.vertex if v.denominator != 1)
    return (
        {"kind": "cardinality", "value": q(res.value), "x": x, "y": dual_multipliers(F, res)},
        res.value,
        frac,
    )


@claim(
    "TI-integral-weights",
    "TI §4.1",
    "min-weight LP of spanning Formulation 2 has integral optima on uniform points; fractional optima appear for cardinality",
    paper="as stated",
)
def integral_weights() -> ClaimResult:
    """HiGHS LPs certified by :func:`formulations.solve.solve` (``lp_only``): exact basis
    re-solve with the irrational weights, or a rigorous rounded-dual bound; the fractional
    cardinality optimum is an exact LP vertex with exact duals."""
    from formulations.solve import solve
    from geometry.named import unit_cube_random

    configs, ws, per = [], [], []
    for d, n in WEIGHT_SIZES:
        A = random_uniform(n, 2, seed=1) if d == 2 else unit_cube_random(n, seed=1)
        r = solve(A, 2, "weight", fine=True, lp_only=True)
        per.append(
            {
                "d": d,
                "n": n,
                "objective": "weight",
                "lp_integral": r.lp_integral,
                "guarantee": r.guarantee,
                "lp_value": r.lp_value,
                "seconds": round(r.statistics.get("seconds", 0.0) or 0.0, 2),
            }
        )
        configs.append(config_from(A))
        ws.append(
            {
                "kind": "weight",
                "lp_integral": bool(r.lp_integral),
                "triangulation": [list(s) for s in r.triangulation] if r.triangulation else None,
            }
        )
    m, seed = CARDINALITY_INSTANCE
    B = unit_cube_random(m, seed=seed)
    w, value, frac = _cardinality_witness(B)
    configs.append(config_from(B))
    ws.append(w)
    per.append(
        {"d": 3, "n": m, "objective": "cardinality", "lp_value": q(value), "fractional_coordinates": frac}
    )
    from formulations.experiments import instance

    cn, cseed = WEIGHT_COUNTEREXAMPLE
    C = instance(cn, 3, cseed)
    wc, nc = fractional_weight_witness(C)
    counterexample = bool(nc["unique"]) and nc["fractional_coordinates"] > 0
    if counterexample:
        configs.append(config_from(C))
        ws.append(wc)
    per.append({"d": 3, "n": cn, "seed": cseed, "objective": "weight", "lp_integral": False, **nc})
    weights_ok = all(
        p["lp_integral"] and p["guarantee"] in ("exact", "certified-bound") for p in per[: len(WEIGHT_SIZES)]
    )
    verdict: Verdict = "refuted" if counterexample else _holds([weights_ok, value.denominator != 1])
    numbers: dict[str, Any] = {
        "weight_lps_integral": sum(1 for p in per[: len(WEIGHT_SIZES)] if p.get("lp_integral")),
        "weight_lps": len(WEIGHT_SIZES),
        "exact": sum(1 for p in per if p.get("guarantee") == "exact"),
        "fractional_weight_lp": f"unit cube n={cn} seed={cseed}" if counterexample else None,
        "cardinality_lp_min": q(value),
        "instances": per,
    }
    reason = (
        f"the min-weight LP is integral on all {len(WEIGHT_SIZES)} catalog instances (2D n <= 80, 3D n <= 20; "
        f"the paper: 320 and 30), but the unit-cube instance n={cn}, seed={cseed} has a unique fractional "
        "optimum (exact dual in Q(sqrt), re-checked by the verifier), and so has Table 3's 20-point instance "
        "(seed 0; formulations.certify): integral LP optima are typical, not universal. The paper's own "
        "instances are not contradicted. Fractional cardinality optima: LP minimum 43/2 < every triangulation"
    )
    cert = make_certificate("TI-integral-weights", verdict, configs, {"instances": ws}, numbers)
    return ClaimResult(
        "TI-integral-weights", "", verdict, numbers, [c["name"] for c in configs], cert, reason=reason
    )


FIGURE_SETS = ((10, 10), (15, 3))
"""(n, number of seeded sets) in the unit cube run by the catalog (paper: 10 sets of 10, 20, 30)."""
FIGURE_PAPER = {
    "cardinality": "D has more tetrahedra than the others",
    "weight": "D far from W",
    "aspect": "D above AR, a gap",
}


def figures_instance(A: PointConfiguration) -> tuple[dict[str, Any], dict[str, Any]]:
    """Delaunay (D), min weight (W), min cardinality (C), min max aspect ratio (AR) of one
    point set: counts, exact weights and max aspect ratios (compared exactly)."""
    from formulations.objectives import aspect_ratio, linear_cost
    from formulations.solve import solve
    from geometry.delaunay import delaunay_triangulation

    tri: dict[str, list[Simplex]] = {"D": sorted(delaunay_triangulation(A))}
    guar = {"D": "exact"}
    for key, obj in (("W", "weight"), ("C", "cardinality"), ("AR", "max-aspect-ratio")):
        r = solve(A, 2, obj, fine=True)
        if r.triangulation is None:
            raise SolverFailed(f"no {obj} triangulation of {A.name}: {r.status}")
        tri[key], guar[key] = sorted(r.triangulation), r.guarantee
    weight = {k: linear_cost(A, T, "weight").total(range(len(T))) for k, T in tri.items()}
    ar = {k: max((aspect_ratio(A, s) for s in T), key=cmp_key()) for k, T in tri.items()}
    nums = {
        "count": {k: len(T) for k, T in tri.items()},
        "weight": {k: round(float(v), 6) for k, v in weight.items()},
        "max_aspect_ratio": {k: round(float(v), 4) for k, v in ar.items()},
        "guarantee": guar,
        "D_more_than_C": len(tri["D"]) > len(tri["C"]),
        "D_weight_above_W": weight["D"].compare(weight["W"]) > 0,
        "D_aspect_above_AR": ar["D"].compare(ar["AR"]) > 0,
    }
    witness = {"triangulations": {k: [list(s) for s in T] for k, T in tri.items()}, "counts": nums["count"]}
    return witness, nums


def cmp_key() -> Any:
    """Sort key comparing :class:`~formulations.objectives.SqrtSum` values exactly."""
    from functools import cmp_to_key

    return cmp_to_key(lambda a, b: a.compare(b))


@claim(
    "TI-figures",
    "TI §4.2 Figs. 5-7",
    "R^3: Delaunay has more tetrahedra than min-cardinality, weight far from minimum, larger max aspect ratio",
    paper="figures",
)
def figures() -> ClaimResult:
    """:func:`formulations.solve.solve` for W, C, AR and :mod:`geometry.delaunay` for D on
    seeded point sets in the unit cube."""
    from geometry.named import unit_cube_random

    configs, ws, per = [], [], []
    for n, sets in FIGURE_SETS:
        for seed in range(sets):
            A = unit_cube_random(n, seed=seed)
            w, nums = figures_instance(A)
            configs.append(config_from(A))
            ws.append(w)
            per.append({"n": n, "seed": seed, **nums})

    def mean(key: str, k: str, n: int) -> float:
        vals = [p[key][k] for p in per if p["n"] == n]
        return round(sum(vals) / len(vals), 4)

    summary = {
        n: {
            f"{q_}:{k}": mean(q_, k, n)
            for q_ in ("count", "weight", "max_aspect_ratio")
            for k in ("D", "W", "C", "AR")
        }
        for n, _ in FIGURE_SETS
    }
    # D >= AR holds by optimality; the paper's "gap" is read as: strict on most sets
    gap = sum(p["D_aspect_above_AR"] for p in per)
    ok = [all(p["D_more_than_C"] and p["D_weight_above_W"] for p in per), 2 * gap > len(per)]
    verdict = _holds(ok)
    numbers: dict[str, Any] = {
        "sets": len(per),
        "D_more_than_C": sum(p["D_more_than_C"] for p in per),
        "D_weight_above_W": sum(p["D_weight_above_W"] for p in per),
        "D_aspect_above_AR": sum(p["D_aspect_above_AR"] for p in per),
        "means": summary,
        "paper": FIGURE_PAPER,
        "instances": per,
    }
    reason = (
        f"max aspect ratio: D above the optimum on {gap} of {len(per)} sets (Delaunay is optimal on the others); "
        "10 sets of 10 and 3 of 15 points (the paper: 10 sets of 10, 20, 30): one 20-point set takes ~20 s "
        "(the cardinality branch and bound), beyond the catalog's budget"
    )
    cert = make_certificate(
        "TI-figures",
        verdict,
        configs,
        {"instances": ws},
        {k: v for k, v in numbers.items() if k != "instances"},
    )
    return ClaimResult("TI-figures", "", verdict, numbers, [c["name"] for c in configs], cert, reason=reason)
