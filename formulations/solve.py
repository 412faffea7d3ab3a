"""Optimal triangulations by linear and integer programming (Tajima-Imai §3-4).

:func:`solve` builds a formulation (0, 1, 2 or the planar edge formulation of Kyoda et
al.), puts an objective of TI §3 on it, solves the LP relaxation with HiGHS, certifies it
(:mod:`formulations.certify`), runs branch and bound only if the relaxation is fractional,
and checks the triangulation it returns exactly (:meth:`geometry.triangulation.Triangulation.check`).
Bottleneck objectives go to :mod:`formulations.bottleneck`.

LP algorithms (:func:`default_lp_options`): HiGHS' dual simplex for small models, IPX with
crossover for large planar ones, and the dual-box method
(:func:`formulations.certify.solve_lp_dual_box`) for large models in ``R^3``, where the
simplex method stalls.  A fractional relaxation is followed by LP diving, a 0/1 program on
the columns of small reduced cost, and only then HiGHS' branch and bound on the full model.

Guarantees (``SolveResult.guarantee``):

- ``"exact"``: the LP optimum was re-solved exactly with the true (irrational) costs and is
  the returned triangulation; or the triangulation attains the exact LP optimum; or the
  costs are integers (cardinality) and the value is the ceiling of the rigorous LP bound;
  or the branch and bound with exact pruning (:mod:`formulations.branch_bound`) closed
  every node.  Optimal, no tolerance involved.
- ``"certified-bound"``: a rigorous lower bound (rounded duals, rational cost intervals)
  is within ``rtol`` (default ``1e-9``) of the triangulation's exact value.
- ``"float"``: HiGHS' word only (a time limit ended the exact search): ``optimal`` is
  False.
- ``"none"``: no triangulation was found (time limit), nothing is claimed.

References
----------
.. [TI] Tajima-Imai 1998, §3, §4.1 ("we obtained integer solutions by means of the linear
   programming relaxations in all the cases"), Tables 2-3.
.. [KITT] Kyoda-Imai-Takeuchi-Tajima 1997, §2 (edge formulation).

Examples
--------
>>> from geometry.configuration import PointConfiguration
>>> sq = PointConfiguration([[0, 0], [2, 0], [2, 2], [0, 2], [1, 0]])
>>> r = solve(sq, objective="weight")
>>> r.triangulation, r.guarantee, r.lp_integral
([(0, 3, 4), (1, 2, 4), (2, 3, 4)], 'exact', True)
>>> r.value.compare(8 + 2 * SqrtSum.sqrt(5)), r.optimal
(0, True)
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Mapping
from fractions import Fraction
from typing import Any

import numpy as np

from formulations.certify import LPCertificate, certify_lp
from formulations.model import (
    LPModel,
    LPSolution,
    SolverOptions,
    collect,
    highs_model,
    run,
    solve_lp,
)
from formulations.objectives import BOTTLENECK_OBJECTIVES, LinearCost, SqrtSum
from formulations.problem import (
    SolveResult,
    build_model,
    check_triangulation,
    model_cost,
    normalize_formulation,
    triangles_of_edges,
)
from geometry.configuration import PointConfiguration, Simplex
from geometry.errors import InvalidConfiguration, SolverFailed

INTEGRALITY_TOL = 1e-9


# ---------------------------------------------------------------------------- solving
def _scaled(cost: LinearCost) -> tuple[np.ndarray, float]:
    """Float costs scaled to a median absolute value of 1 (HiGHS converges better)."""
    nz = np.abs(cost.values[cost.values != 0])
    s = float(np.median(nz)) if nz.size else 1.0
    if not math.isfinite(s) or s <= 0:
        s = 1.0
    return cost.values / s, s


def _unscale(sol: LPSolution, s: float) -> LPSolution:
    sol.value *= s
    sol.row_dual = sol.row_dual * s
    sol.col_dual = sol.col_dual * s
    if sol.mip_dual_bound is not None:
        sol.mip_dual_bound *= s
    return sol


def default_lp_options(
    model: LPModel, d: int, time_limit: float | None, threads: int | None, solver: str | None
) -> SolverOptions:
    """Simplex for planar and small models; :func:`formulations.certify.solve_lp_dual_box`
    (``solver="ipm-box"``) for large equality-form models in ``R^3``.

    HiGHS' dual simplex stalls on the degenerate Formulation 2 LPs in R^3 beyond ~40 points
    (measured: > 5 min at n = 40, where a full-accuracy IPX takes ~20 s and the dual-box
    method ~7 s; for the cardinality objective already at n = 30: 150 s against 1.7 s).
    Large planar models use IPX with crossover.
    """
    if solver is None or solver == "auto":
        equalities = model.equations() == model.n_rows
        if d >= 3 and model.n_cols > 10_000 and equalities:
            return SolverOptions(time_limit=time_limit, threads=threads, solver="ipm-box")
        # planar: interior point + crossover beats the dual simplex on large models
        # (n = 320: 26 s against 106 s; n = 160: 2.3 s against 5.1 s)
        solver = "ipm" if model.n_cols > 20_000 else "choose"
    return SolverOptions(time_limit=time_limit, threads=threads, solver=solver)


def _run_lp(model: LPModel, cvec: np.ndarray, opts: SolverOptions) -> LPSolution:
    if opts.solver == "ipm-box":
        from formulations.certify import solve_lp_dual_box

        return solve_lp_dual_box(model, cvec, SolverOptions(time_limit=opts.time_limit, threads=opts.threads))
    return solve_lp(model, cvec, opts)


def _integral(x: np.ndarray) -> bool:
    return bool(np.all((np.abs(x) < INTEGRALITY_TOL) | (np.abs(x - 1) < INTEGRALITY_TOL)))


def _decide(cost: LinearCost, total: SqrtSum, lb: Fraction | None, rtol: float) -> tuple[bool, float | None]:
    """Whether ``total - lb <= rtol * |total|`` (exactly), and the relative gap."""
    if lb is None:
        return False, None
    lo, hi = total.interval(64)
    gap_abs = hi - lb
    scale = max(abs(lo), abs(hi), Fraction(1, 10**30))
    rel = float(gap_abs / scale) if gap_abs > 0 else 0.0
    return gap_abs <= Fraction(rtol) * scale, rel


def solve(
    A: PointConfiguration,
    formulation: int | str = 2,
    objective: str | Mapping[Simplex, Any] = "weight",
    fine: bool = True,
    lp_only: bool = False,
    time_limit: float | None = None,
    threads: int | None = None,
    exact: bool | None = None,
    solver: str | None = None,
    rtol: float = 1e-9,
    angle: str | None = None,
    check: bool = True,
    proof_time_limit: float = 120.0,
) -> SolveResult:
    """An optimal triangulation of ``A`` for a TI §3 objective, with a certificate.

    Parameters
    ----------
    A : PointConfiguration
        Full-dimensional, any dimension.
    formulation : {0, 1, 2, "edge"}
        Formulation of TI §2 (``"edge"``: KITT's edge formulation, plane only).
    objective : str or mapping
        ``"weight"``, ``"cardinality"``, ``"max-cardinality"``, ``"max-aspect-ratio"``,
        ``"min-angle"`` or a ``{simplex: cost}`` mapping.
    fine : bool
        Spanning triangulations only (empty simplices as columns, TI §2.4.2).
    lp_only : bool
        Stop after the LP relaxation (a triangulation is returned only if it is integral).
    time_limit, threads : optional
        Passed to HiGHS.
    exact : bool or None
        Exact basis verification: ``None`` decides by size, ``False`` never, ``True`` always.
    solver : str or None
        HiGHS' LP algorithm (``None``: :func:`default_lp_options`).
    rtol : float
        Relative tolerance of the ``"certified-bound"`` guarantee.
    angle : str, optional
        ``"plane"``, ``"dihedral"`` or ``"solid"`` for ``"min-angle"``.
    check : bool
        Check the returned triangulation exactly (default; raises SolverFailed if invalid).
    proof_time_limit : float
        Seconds for the exact branch and bound (:mod:`formulations.branch_bound`) that
        proves a fractional relaxation's 0/1 optimum; when it does not finish the result
        is ``"certified-bound"`` or ``"float"`` with ``optimal = False``.

    Returns
    -------
    SolveResult
    """
    if not isinstance(A, PointConfiguration):
        raise InvalidConfiguration(f"solve needs a PointConfiguration, got {type(A).__name__}")
    f = normalize_formulation(formulation)
    if isinstance(objective, str) and objective in BOTTLENECK_OBJECTIVES:
        from formulations.bottleneck import solve_bottleneck

        return solve_bottleneck(
            A, objective, formulation=f, fine=fine, time_limit=time_limit, threads=threads, angle=angle
        )
    t_start = time.perf_counter()
    model = build_model(A, f, fine)
    cost = model_cost(A, model, f, objective)
    t_build = time.perf_counter() - t_start
    stats: dict[str, Any] = {
        "rows": model.n_rows,
        "columns": model.n_cols,
        "nonzeros": model.nnz,
        **{k: v for k, v in model.sizes().items() if k in ("equations", "inequalities")},
        "seconds_build": round(t_build, 4),
    }
    name = cost.name if isinstance(objective, Mapping) else str(objective)
    result = SolveResult(name, f, fine, None, None, None, False, "none", statistics=stats, sense=cost.sense)
    if model.n_cols == 0:
        raise SolverFailed(f"the {model.name} of {A.name or 'A'} has no columns")
    cvec, s = _scaled(cost)
    opts = default_lp_options(model, A.d, time_limit, threads, solver)
    sol = _unscale(_run_lp(model, cvec, opts), s)
    stats.update(seconds_lp=round(sol.seconds, 4), lp_iterations=sol.iterations, lp_algorithm=opts.solver)
    result.status = "lp " + sol.status
    if sol.status != "optimal":
        if sol.status == "time-limit":
            result.notes.append("time limit reached in the LP relaxation")
            stats["seconds"] = round(time.perf_counter() - t_start, 4)
            return result
        raise SolverFailed(f"HiGHS: the LP relaxation of the {model.name} is {sol.status}")
    sign = -1.0 if cost.sense == "max" else 1.0
    result.lp_value = sign * sol.value
    result.lp_integral = _integral(sol.x)
    cert: LPCertificate = certify_lp(model, cost, sol, exact=exact)
    if (
        cert.guarantee != "exact"
        and "wrong sign" in cert.note
        and opts.crossover
        and opts.solver != "ipm-box"
    ):
        # HiGHS' basis is optimal within its tolerance 1e-7 only: re-solve tighter, re-check
        tight = SolverOptions(
            time_limit=time_limit, threads=threads, solver=opts.solver, tolerance=1e-10, presolve=False
        )
        sol2 = _unscale(solve_lp(model, cvec, tight), s)
        cert2 = certify_lp(model, cost, sol2, exact=exact)
        stats["lp_retry_tight_tolerance"] = cert2.guarantee
        if cert2.guarantee == "exact":
            sol, cert = sol2, cert2
            result.lp_value = sign * sol.value
            result.lp_integral = _integral(sol.x)
    stats["seconds_certify"] = round(cert.seconds, 4)
    result.lp_lower_bound = cert.lower_bound
    result.lp_exact_value = cert.exact_value
    result.lp_guarantee = cert.guarantee
    stats["lp_unique_optimum"] = cert.unique
    if cert.note:
        result.notes.append(cert.note)
    chosen: list[int] | None = None
    if cert.guarantee == "exact" and cert.exact_x is not None:
        result.lp_integral = all(v == 1 for v in cert.exact_x.values())
        if result.lp_integral:
            chosen = sorted(cert.exact_x)
            result.guarantee, result.optimal = "exact", True
            result.gap = 0.0
    rounded = chosen is None and bool(result.lp_integral)
    if rounded:
        chosen = [int(j) for j in np.flatnonzero(sol.x > 0.5)]
        bad = model.check_integral_point(chosen)
        if bad:  # integral only within HiGHS' tolerances
            result.lp_integral = False
            result.notes.append(
                f"the rounded LP solution violates {len(bad)} rows exactly (e.g. {bad[0]}); treated as fractional"
            )
            chosen, rounded = None, False
    if rounded:
        assert chosen is not None
        total = cost.total(chosen)
        ok, rel = _decide(cost, total, cert.lower_bound, rtol)
        result.gap = rel
        if ok:
            result.guarantee, result.optimal = "certified-bound", True
        else:
            result.guarantee, result.optimal = "float", False
            result.notes.append("LP integral but the certified bound is not within rtol; HiGHS' word only")
            if not lp_only:
                chosen = None  # prove it by the exact branch and bound
    if chosen is None and not lp_only:
        chosen = _integer_stage(
            A,
            f,
            fine,
            model,
            cost,
            cvec,
            s,
            sol,
            cert,
            result,
            stats,
            rtol,
            time_limit,
            threads,
            proof_time_limit,
        )
    if chosen is None and not lp_only:
        result.guarantee, result.optimal = "none", False  # no triangulation: nothing is claimed
    if chosen is not None:
        labels = [model.labels[j] for j in chosen]
        if f == "edge":
            result.edges = labels  # type: ignore[assignment]
            simps = triangles_of_edges(A, labels)  # type: ignore[arg-type]
        else:
            simps = [s for s in labels if isinstance(s, tuple) and len(s) == A.d + 1]  # type: ignore[misc]
        t0 = time.perf_counter()
        if check:
            check_triangulation(A, simps, fine)
        stats["seconds_check"] = round(time.perf_counter() - t0, 4)
        result.triangulation = sorted(simps)
        top = [j for j in chosen if f == "edge" or len(model.labels[j]) == A.d + 1]  # type: ignore[arg-type]
        result.value = cost.report(cost.total(top))
        result.value_float = float(result.value)
    stats["seconds"] = round(time.perf_counter() - t_start, 4)
    return result


def _integer_bound(cost: LinearCost, lb: Fraction | None) -> int | None:
    """``ceil(lb)`` when every cost is an integer (then every 0/1 value is an integer)."""
    if lb is None or not cost.is_rational:
        return None
    if any(c.denominator != 1 for t in cost.terms for c in t.values()):
        return None
    return math.ceil(lb)


def _small_reduced_cost(
    model: LPModel, cvec: np.ndarray, sol: LPSolution, s: float, delta: float
) -> np.ndarray:
    """Columns with reduced cost ``< delta`` (scaled units) or in the LP solution's support."""
    y = sol.row_dual * model.row_scale / s
    red = cvec - model.csc.T @ y
    return np.flatnonzero((red < delta) | (sol.x > INTEGRALITY_TOL))


def _dive(
    model: LPModel, cvec: np.ndarray, sol: LPSolution, s: float, delta: float = 0.5, seconds: float = 30.0
) -> list[int] | None:
    """LP diving: fix the largest fractional variable to 1 and re-solve (warm-started dual
    simplex) until the LP solution is integral; a fixing that makes the LP infeasible is
    undone and the variable fixed to 0 instead.  Runs on the columns of small reduced cost
    (``< delta`` in scaled units) plus the support of the LP solution."""
    keep = _small_reduced_cost(model, cvec, sol, s, delta)
    sub = model.restricted([int(j) for j in keep])
    h = highs_model(sub, cvec[keep], options=SolverOptions())
    h.run()
    cur = collect(h, 0.0)
    if cur.status != "optimal":
        return None
    banned: set[int] = set()
    deadline = time.perf_counter() + seconds
    for _ in range(2 * sub.n_cols):
        if time.perf_counter() > deadline:
            return None
        x = cur.x
        frac = [
            j
            for j in np.flatnonzero((x > INTEGRALITY_TOL) & (x < 1 - INTEGRALITY_TOL))
            if int(j) not in banned
        ]
        if not frac:
            if np.all((x < INTEGRALITY_TOL) | (x > 1 - INTEGRALITY_TOL)):
                return [int(keep[j]) for j in np.flatnonzero(x > 0.5)]
            return None
        j = int(max(frac, key=lambda k: x[k]))
        h.changeColBounds(j, 1.0, 1.0)
        h.run()
        nxt = collect(h, 0.0)
        if nxt.status != "optimal":
            h.changeColBounds(j, 0.0, 0.0)
            banned.add(j)
            h.run()
            nxt = collect(h, 0.0)
            if nxt.status != "optimal":
                return None
        cur = nxt
    return None


def _integer_stage(
    A: PointConfiguration,
    formulation: str,
    fine: bool,
    model: LPModel,
    cost: LinearCost,
    cvec: np.ndarray,
    s: float,
    sol: LPSolution,
    cert: LPCertificate,
    result: SolveResult,
    stats: dict[str, Any],
    rtol: float,
    time_limit: float | None,
    threads: int | None,
    proof_time_limit: float = 120.0,
) -> list[int] | None:
    """The LP relaxation is fractional: diving heuristic, then branch and bound if needed.

    Proofs, strongest first: the 0/1 value equals the exact LP optimum ("exact"); integer
    costs and value ``= ceil(certified LP bound)`` ("exact"); HiGHS' branch and bound
    (``mip_rel_gap = mip_abs_gap = 0``) re-run with exact pruning by
    :func:`formulations.branch_bound.prove_optimal` -- on Formulation 2 as well for
    Formulations 0/1, whose LPs are weak -- closing every node ("exact") or leaving open
    nodes within ``rtol`` of the certified bound ("certified-bound"); otherwise "float",
    with ``optimal = False``: HiGHS' word only, not proven.
    """
    import highspy

    t0 = time.perf_counter()
    lp_exact = cert.exact_value if cert.guarantee == "exact" else None
    ceil_lb = _integer_bound(cost, cert.lower_bound)
    # one deadline for all stages when the caller gave a time limit
    deadline = t0 + time_limit if time_limit is not None else math.inf

    def left(cap: float) -> float:
        return max(1.0, min(cap, deadline - time.perf_counter()))

    dive = _dive(model, cvec, sol, s, seconds=left(30.0))
    stats["seconds_dive"] = round(time.perf_counter() - t0, 4)

    def proved(cols: list[int]) -> str | None:
        total = cost.total(cols)
        if lp_exact is not None and lp_exact.compare(total) == 0:
            return "the 0/1 solution attains the exact LP optimum (fractional optima exist too)"
        if ceil_lb is not None and total.compare(ceil_lb) == 0:
            return f"integer objective: the value {ceil_lb} is the ceiling of the certified LP bound {float(cert.lower_bound or 0):.6g}"
        return None

    if dive is not None and not model.check_integral_point(dive):
        why = proved(dive)
        stats["dive_value"] = float(cost.report(cost.total(dive)))
        if why is not None:
            result.guarantee, result.optimal, result.gap = "exact", True, 0.0
            result.notes.append(why + " (solution by LP diving)")
            result.status = "dive optimal"
            return dive
    else:
        dive = None
    if dive is not None and ceil_lb is not None:
        # a 0/1 program on the columns of small reduced cost may reach ceil(LB): then done
        t1 = time.perf_counter()
        keep = [int(j) for j in _small_reduced_cost(model, cvec, sol, s, 0.5)]
        keep = sorted(set(keep) | set(dive))
        sub = model.restricted(keep)
        pos = {j: k for k, j in enumerate(keep)}
        limit = left(30.0)
        hs = highs_model(
            sub, cvec[keep], integer=True, options=SolverOptions(time_limit=limit, threads=threads)
        )
        st = highspy.HighsSolution()
        xs = np.zeros(sub.n_cols)
        xs[[pos[j] for j in dive]] = 1.0
        st.col_value = list(xs)
        hs.setSolution(st)
        rs = run(hs, mip=True)
        stats.update(seconds_restricted_mip=round(time.perf_counter() - t1, 4), restricted_columns=len(keep))
        if rs.has_solution:
            cand = [keep[k] for k in np.flatnonzero(rs.x > 0.5)]
            if not model.check_integral_point(cand):
                why = proved(cand)
                if why is not None:
                    result.guarantee, result.optimal, result.gap = "exact", True, 0.0
                    result.notes.append(why + f" (0/1 program on {len(keep)} columns of small reduced cost)")
                    result.status = "restricted mip optimal"
                    return cand
                if cost.total(cand).compare(cost.total(dive)) < 0:
                    dive = cand
    # the LP is nearly integral in these problems: the exact branch and bound from the
    # dive usually closes in a few nodes, faster than HiGHS' root cut loop
    quick_budget = left(min(30.0, proof_time_limit))
    pr = _exact_search(
        A,
        formulation,
        fine,
        model,
        cost,
        cvec,
        s,
        dive,
        quick_budget,
        rtol,
        stats,
        result,
        300,
        "quick_proof",
    )
    if pr.guarantee == "exact" and pr.columns is not None:
        result.guarantee, result.optimal, result.gap = "exact", True, 0.0
        result.status = "exact branch and bound optimal"
        result.notes.append(
            f"optimal: branch and bound with exact pruning (before HiGHS' MIP) closed all {pr.nodes} nodes"
        )
        return list(pr.columns)
    if (
        pr.columns is not None
        and pr.value is not None
        and (dive is None or pr.value.compare(cost.total(dive)) < 0)
    ):
        dive = list(pr.columns)
    opts = SolverOptions(
        time_limit=left(math.inf) if time_limit is not None else None, threads=threads, mip_rel_gap=0.0
    )
    h = highs_model(model, cvec, integer=True, options=opts)
    if dive is not None:
        start = highspy.HighsSolution()
        x0 = np.zeros(model.n_cols)
        x0[dive] = 1.0
        start.col_value = list(x0)
        h.setSolution(start)
    msol = _unscale(run(h, mip=True), s)
    if msol.row_dual.size == model.n_rows:
        msol.row_dual = model.true_row_duals(msol.row_dual)
    sign = -1.0 if cost.sense == "max" else 1.0
    stats.update(seconds_mip=round(msol.seconds, 4), mip_nodes=msol.nodes, mip_gap=msol.mip_gap)
    if msol.mip_dual_bound is not None and math.isfinite(msol.mip_dual_bound):
        stats["mip_dual_bound"] = sign * msol.mip_dual_bound
    result.status = "mip " + msol.status
    if msol.status == "infeasible":
        raise SolverFailed(f"HiGHS: the 0/1 program of the {model.name} is infeasible")
    if not (msol.has_solution and msol.status in ("optimal", "time-limit")):
        result.notes.append(f"branch and bound ended ({msol.status}) without a triangulation")
        return None
    chosen = [int(j) for j in np.flatnonzero(msol.x > 0.5)]
    if model.check_integral_point(chosen):
        result.notes.append("HiGHS' 0/1 solution violates a row exactly; searching again")
        chosen = dive if dive is not None else []
    why = proved(chosen) if chosen else None
    if why is not None:
        ok, rel = _decide(cost, cost.total(chosen), cert.lower_bound, rtol)
        result.guarantee, result.optimal, result.gap = "exact", True, 0.0
        result.notes.append(why)
        return chosen
    # HiGHS prunes with tolerances (feasibility 1e-7, gaps): re-run the search exactly
    budget = left(proof_time_limit)
    pr = _exact_search(A, formulation, fine, model, cost, cvec, s, chosen, budget, rtol, stats, result)
    if pr.columns is None:
        result.notes.append(f"branch and bound ended ({msol.status}) without a triangulation")
        return None
    if chosen and pr.value is not None and pr.value.compare(cost.total(chosen)) < 0:
        result.notes.append(
            f"HiGHS' branch and bound answer {float(cost.report(cost.total(chosen))):.12g} is not optimal "
            "(floating-point pruning); the exact search found a better one"
        )
    chosen = pr.columns
    result.status = "mip " + msol.status + "; exact branch and bound " + pr.guarantee
    result.gap = pr.gap
    if pr.guarantee == "exact":
        result.guarantee, result.optimal, result.gap = "exact", True, 0.0
        result.notes.append(f"optimal: branch and bound with exact pruning closed all {pr.nodes} nodes")
        return chosen
    ok, rel = _decide(
        cost, cost.total(chosen), pr.lower_bound if pr.lower_bound is not None else cert.lower_bound, rtol
    )
    if pr.guarantee == "certified-bound" or ok:
        result.guarantee, result.optimal, result.gap = "certified-bound", True, rel
        result.notes.append(
            f"exact branch and bound stopped with {pr.open_nodes} open nodes; certified bound within rtol"
        )
        return chosen
    result.guarantee, result.optimal, result.gap = "float", False, rel
    result.notes.append(
        f"NOT proven optimal: HiGHS' branch and bound (floating point) ended {msol.status}; the exact "
        f"re-search stopped after {pr.nodes} nodes with {pr.open_nodes} open (certified gap {rel})"
    )
    return chosen


def _exact_search(
    A: PointConfiguration,
    formulation: str,
    fine: bool,
    model: LPModel,
    cost: LinearCost,
    cvec: np.ndarray,
    s: float,
    start: list[int] | None,
    budget: float,
    rtol: float,
    stats: dict[str, Any],
    result: SolveResult,
    node_limit: int = 20_000,
    key: str = "proof",
) -> Any:
    """:func:`formulations.branch_bound.prove_optimal` on ``model`` -- or, for
    Formulations 0/1, whose LPs are weak (thousands of nodes without cuts) while the
    optimum does not depend on the formulation, on Formulation 2 -- from ``start``."""
    from formulations.branch_bound import prove_optimal

    if formulation in ("0", "1") and start:
        pr2, cols2 = _prove_on_formulation2(A, model, cost, start, fine, budget, rtol, node_limit)
        stats.update(
            {f"{key}_formulation2_nodes": pr2.nodes, f"{key}_formulation2_seconds": round(pr2.seconds, 4)}
        )
        if pr2.guarantee == "exact" and cols2 is not None:
            result.notes.append("optimality proved on Formulation 2 (same triangulations)")
            return dataclasses.replace(pr2, columns=cols2, value=cost.total(cols2))
    top = [j for j, lab in enumerate(model.labels) if formulation == "edge" or len(lab) == A.d + 1]
    pr = prove_optimal(
        model,
        cost,
        cvec,
        s,
        incumbent=start or None,
        time_limit=budget,
        rtol=rtol,
        top=top,
        node_limit=node_limit,
        root_solver="ipm" if A.d >= 3 and model.n_cols > 10_000 else "simplex",
    )
    stats.update(
        {f"{key}_nodes": pr.nodes, f"{key}_seconds": round(pr.seconds, 4), f"{key}_open_nodes": pr.open_nodes}
    )
    return pr


def _prove_on_formulation2(
    A: PointConfiguration,
    model: LPModel,
    cost: LinearCost,
    columns: list[int],
    fine: bool,
    time_limit: float,
    rtol: float,
    node_limit: int = 20_000,
) -> tuple[Any, list[int] | None]:
    """:func:`formulations.branch_bound.prove_optimal` on Formulation 2 (a stronger LP, the
    same triangulations), started from the triangulation of ``columns``; returns the proof
    and its optimum as columns of ``model`` (every column of ``model`` that is a face of
    the triangulation), or ``None`` if that point is not feasible in ``model``."""
    from formulations.branch_bound import prove_optimal

    d = A.d
    m2 = build_model(A, 2, fine)
    idx2 = m2.column_index()
    objective: str | dict[Simplex, Fraction] = cost.name
    if cost.name not in ("weight", "cardinality", "max-cardinality"):
        objective = {
            lab: cost.rational(j)  # type: ignore[misc]
            for j, lab in enumerate(model.labels)
            if len(lab) == d + 1 and lab in idx2  # type: ignore[arg-type]
        }
    c2 = model_cost(A, m2, "2", objective)
    start = [
        idx2[model.labels[j]] for j in columns if len(model.labels[j]) == d + 1 and model.labels[j] in idx2
    ]
    cv2, s2 = _scaled(c2)
    pr = prove_optimal(
        m2,
        c2,
        cv2,
        s2,
        incumbent=start,
        time_limit=time_limit,
        rtol=rtol,
        top=range(m2.n_cols),
        node_limit=node_limit,
    )
    if pr.columns is None:
        return pr, None
    from itertools import combinations

    simps = [m2.labels[j] for j in pr.columns]
    faces = {f for t in simps for k in range(1, d + 2) for f in combinations(t, k)}
    cols = [j for j, lab in enumerate(model.labels) if tuple(lab) in faces]
    if model.check_integral_point(cols):
        return dataclasses.replace(pr, guarantee="none"), None
    return pr, cols


def plain_mwt_lp(A: PointConfiguration, solver: str | None = None) -> dict[str, Any]:
    """The plain planar approach: every empty triangle a column, Formulation 2 rows, HiGHS.

    The baseline for :mod:`formulations.mwt` (the at-scale MWT).  Returns
    ``{"value", "seconds", "seconds_build", "seconds_lp", "rows", "columns", "integral",
    "lower_bound"}`` (``lower_bound``: the certified rounded-dual bound, float).
    """
    t0 = time.perf_counter()
    model = build_model(A, 2, True)
    cost = model_cost(A, model, "2", "weight")
    t1 = time.perf_counter()
    cvec, s = _scaled(cost)
    sol = _unscale(_run_lp(model, cvec, default_lp_options(model, A.d, None, None, solver)), s)
    from formulations.certify import certified_lower_bound

    lb = certified_lower_bound(model, cost, sol.row_dual)
    return {
        "value": sol.value,
        "seconds": time.perf_counter() - t0,
        "seconds_build": t1 - t0,
        "seconds_lp": sol.seconds,
        "rows": model.n_rows,
        "columns": model.n_cols,
        "integral": _integral(sol.x),
        "lower_bound": float(lb),
        "status": sol.status,
    }
