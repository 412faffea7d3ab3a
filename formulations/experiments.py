"""The computational experiments of Tajima-Imai §4: Tables 2-3 and Figures 5-7.

:func:`table_rows` regenerates TI Tables 2 and 3 (size and time of the minimum weight
spanning triangulation by Formulation 2 over empty d-simplices, uniform random points),
next to the paper's numbers (:data:`TABLE2`, :data:`TABLE3`); :func:`markdown_table`
formats them.  :func:`figures_data` computes the data of TI Figs. 5-7 (cardinality, weight
and maximum aspect ratio of the Delaunay (D), minimum weight (W), minimum cardinality (C)
and min-max aspect ratio (AR) triangulations of random point sets in the unit cube).
:func:`plain_mwt_lp` is the plain planar baseline for :mod:`formulations.mwt`.

:func:`packing_lp` is the vertex-packing form of the MWT of Kyoda et al. §6
(Nemhauser-Trotter half-integrality and fixing), :func:`restricted_mwt` the MWT among
triangulations with short edges (KITT Prop. 4).

The paper ran IBM OSL on an RS/6000 990 (1998); tripoly runs HiGHS.  "IP seconds" are the
solver's seconds (LP, plus branch and bound when the LP is fractional); "others" is the
rest (empty simplices, model, costs, certificate, exact check).

References
----------
.. [TI] Tajima-Imai 1998, §4.1 Tables 2-3, §4.2 Figs. 5-7.

Examples
--------
>>> row = table_row(10, 2, seed=0)
>>> row["rows"], row["rows_paper"], row["columns_paper"], row["lp_integral"]
(45, 45, 71, True)
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np

from formulations.model import LPModel, SolverOptions, edge_model, solve_lp, solve_mip
from formulations.solve import check_triangulation, plain_mwt_lp, solve, triangles_of_edges
from geometry.configuration import PointConfiguration, Simplex
from geometry.errors import InvalidConfiguration, SolverFailed

__all__ = [
    "TABLE2",
    "TABLE3",
    "PackingResult",
    "figures_data",
    "markdown_table",
    "packing_lp",
    "plain_mwt_lp",
    "rational_edge_costs",
    "restricted_mwt",
    "table_row",
    "table_rows",
]

#: TI Table 2 (2D): n -> (rows, columns, IP seconds, other seconds).
TABLE2: dict[int, tuple[int, int, float, float]] = {
    10: (45, 71, 0.24, 0.31),
    20: (190, 482, 0.72, 1.89),
    30: (435, 1220, 1.78, 6.21),
    40: (780, 2328, 4.25, 14.24),
    80: (3160, 11209, 45.91, 131.35),
    160: (12720, 47837, 727.99, 1345.19),
    240: (28680, 109998, 3956.20, 5283.15),
    320: (51040, 197883, 13801.49, 13770.27),
}

#: TI Table 3 (3D): n -> (rows, columns, IP seconds, other seconds).
TABLE3: dict[int, tuple[int, int, float, float]] = {
    10: (120, 194, 0.42, 0.69),
    20: (1140, 3771, 9.08, 10.29),
    30: (4060, 19638, 148.27, 48.67),
    40: (9880, 57735, 6374.83, 145.28),
    50: (19600, 139982, 66798.32, 372.84),
}


#: The solver stages counted as "IP seconds" (LP relaxation, and for a fractional one the
#: dive, the restricted 0/1 program, HiGHS' branch and bound and the exact branch and bound).
IP_STAGES = (
    "seconds_lp",
    "seconds_dive",
    "seconds_restricted_mip",
    "seconds_mip",
    "quick_proof_seconds",
    "quick_proof_formulation2_seconds",
    "proof_seconds",
    "proof_formulation2_seconds",
)


def instance(n: int, d: int, seed: int = 0) -> PointConfiguration:
    """The random instance of the tables: ``n`` uniform points, the unit square (scaled
    integer grid ``[0, 10^6)^2``) or the unit cube (``k/10^6``)."""
    from geometry.named import random_uniform, unit_cube_random

    return random_uniform(n, 2, seed=seed) if d == 2 else unit_cube_random(n, seed=seed, d=d)


def table_row(
    n: int,
    d: int,
    seed: int = 0,
    lp_only: bool = False,
    time_limit: float | None = None,
    solver: str | None = None,
) -> dict[str, Any]:
    """One column of TI Table 2 (``d = 2``) or Table 3 (``d = 3``), measured.

    Returns a dict with ``rows`` (``C(n, d)``, the cocircuit rows of TI), ``rows_nonempty``
    (rows with an empty d-simplex in them), ``columns`` (empty d-simplices), the paper's
    numbers (``*_paper``), ``ip_seconds``, ``other_seconds``, ``lp_integral``,
    ``guarantee`` and the weight.
    """
    from geometry.empty import empty_simplices

    A = instance(n, d, seed)
    paper = (TABLE2 if d == 2 else TABLE3).get(n)
    t0 = time.perf_counter()
    c0 = time.process_time()
    cols = len(empty_simplices(A))
    t_empty = time.perf_counter() - t0
    r = solve(A, objective="weight", lp_only=lp_only, exact=False, time_limit=time_limit, solver=solver)
    cpu = time.process_time() - c0
    st = r.statistics
    ip = sum(float(st.get(k, 0.0)) for k in IP_STAGES)
    total = st.get("seconds", 0.0) + t_empty
    return {
        "n": n,
        "d": d,
        "seed": seed,
        "rows": math.comb(n, d),
        "rows_nonempty": st["rows"],
        "columns": cols,
        "rows_paper": paper[0] if paper else None,
        "columns_paper": paper[1] if paper else None,
        "ip_seconds": round(ip, 3),
        "other_seconds": round(total - ip, 3),
        "cpu_seconds": round(cpu, 3),
        "ip_seconds_paper": paper[2] if paper else None,
        "other_seconds_paper": paper[3] if paper else None,
        "lp_integral": r.lp_integral,
        "optimal": r.optimal,
        "guarantee": r.guarantee,
        "lp_algorithm": st.get("lp_algorithm"),
        "weight": r.value_float,
        "gap": r.gap,
    }


def table_rows(
    ns2: Iterable[int] = (10, 20, 30, 40, 80, 160),
    ns3: Iterable[int] = (10, 20, 30, 40, 50),
    seed: int = 0,
    progress: Callable[[dict[str, Any]], None] | None = None,
    **kwargs: Any,
) -> list[dict[str, Any]]:
    """All measured columns of Tables 2 and 3 (``progress`` gets each row as it is done)."""
    out = []
    for d, ns in ((2, ns2), (3, ns3)):
        for n in ns:
            row = table_row(n, d, seed=seed, **kwargs)
            out.append(row)
            if progress is not None:
                progress(row)
    return out


def markdown_table(rows: Sequence[dict[str, Any]]) -> str:
    """TI Tables 2 and 3 with the measured values next to the paper's, as markdown."""

    def fmt(v: Any, digits: int = 2) -> str:
        if v is None:
            return "-"
        if isinstance(v, float):
            return f"{v:.{digits}f}"
        return str(v)

    lines = []
    for d in (2, 3):
        sel = [r for r in rows if r["d"] == d]
        if not sel:
            continue
        lines.append(
            f"**Table {d} ({d}D)**: minimum weight spanning triangulation, Formulation 2 over empty {'triangles' if d == 2 else 'tetrahedra'}."
        )
        lines.append("")
        lines.append(
            "| n | rows C(n,d) | rows (paper) | columns | columns (paper) | IP s | IP s (paper) | others s | others s (paper) | CPU s (all) | LP integral | guarantee |"
        )
        lines.append("|---|---|---|---|---|---|---|---|---|---|---|---|")
        for r in sel:
            lines.append(
                f"| {r['n']} | {r['rows']} | {fmt(r['rows_paper'])} | {r['columns']} | {fmt(r['columns_paper'])} | "
                f"{fmt(r['ip_seconds'])} | {fmt(r['ip_seconds_paper'])} | {fmt(r['other_seconds'])} | "
                f"{fmt(r['other_seconds_paper'])} | {fmt(r.get('cpu_seconds'))} | {r['lp_integral']} | {r['guarantee']} |"
            )
        lines.append("")
    lines.append(
        "IP s: wall seconds of the solver stages (LP relaxation; for a fractional one also the dive, the "
        "restricted 0/1 program and the exact branch and bound); others: empty simplices, model, costs, "
        "certificate, exact check; CPU s: process CPU time of the whole row (all threads).  Paper: IBM OSL "
        "on an RS/6000 990 (1998)."
    )
    return "\n".join(lines) + "\n"


# ---------------------------------------------------------------------------- TI §4.2
def triangulation_measures(A: PointConfiguration, simplices: Sequence[tuple[int, ...]]) -> dict[str, Any]:
    """Cardinality, weight (total triangle area in R^3) and maximum aspect ratio (floats of
    exact values)."""
    import numpy as np

    from formulations.bottleneck import aspect_ratio_data
    from formulations.objectives import linear_cost

    simps = sorted(simplices)
    w = linear_cost(A, simps, "weight").total(range(len(simps)))
    N, G, D = aspect_ratio_data(A, np.array(simps))
    ar = max(
        sum(math.sqrt(float(N[j]) * float(g)) for g in G[j]) / (2 * float(D[j]) ** 2)
        for j in range(len(simps))
    )
    return {"cardinality": len(simps), "weight": float(w), "max_aspect_ratio": ar}


def figure_instance(n: int, seed: int, time_limit: float | None = None) -> dict[str, Any]:
    """D, W, C and AR for one random point set in the unit cube (TI Figs. 5-7)."""
    from geometry.delaunay import delaunay_triangulation

    A = instance(n, 3, seed)
    out: dict[str, Any] = {"n": n, "seed": seed, "name": A.name}
    t = time.perf_counter()
    D = sorted(delaunay_triangulation(A).simplices)
    out["D"] = {**triangulation_measures(A, D), "seconds": round(time.perf_counter() - t, 3), "optimal": None}
    for key, objective in (("W", "weight"), ("C", "cardinality"), ("AR", "max-aspect-ratio")):
        t = time.perf_counter()
        r = solve(A, objective=objective, exact=False, time_limit=time_limit)
        if r.triangulation is None:
            out[key] = {"seconds": round(time.perf_counter() - t, 3), "optimal": False, "status": r.status}
            continue
        out[key] = {
            **triangulation_measures(A, r.triangulation),
            "seconds": round(time.perf_counter() - t, 3),
            "optimal": r.optimal,
            "guarantee": r.guarantee,
            "lp_integral": r.lp_integral,
        }
    return out


def figures_summary(inst: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """Per size: the means of the measures, how often D has more tetrahedra than C, more
    weight than W and a larger maximum aspect ratio than AR, and the mean seconds (the
    ``"summary"`` of :func:`figures_data`; recompute it after replacing instances)."""
    summary: dict[str, Any] = {}
    for n in sorted({r["n"] for r in inst}):
        sel = [r for r in inst if r["n"] == n and all("cardinality" in r[k] for k in ("D", "W", "C", "AR"))]
        if not sel:
            continue

        def mean(key: str, meas: str, sel: list[dict[str, Any]] = sel) -> float:
            return sum(r[key][meas] for r in sel) / len(sel)

        summary[str(n)] = {
            "instances": len(sel),
            "mean": {
                k: {m: mean(k, m) for m in ("cardinality", "weight", "max_aspect_ratio")}
                for k in ("D", "W", "C", "AR")
            },
            "D_more_tetrahedra_than_C": sum(r["D"]["cardinality"] > r["C"]["cardinality"] for r in sel),
            "D_heavier_than_W": sum(r["D"]["weight"] > r["W"]["weight"] for r in sel),
            "D_worse_aspect_ratio_than_AR": sum(
                r["D"]["max_aspect_ratio"] > r["AR"]["max_aspect_ratio"] for r in sel
            ),
            "mean_seconds": {k: sum(r[k]["seconds"] for r in sel) / len(sel) for k in ("D", "W", "C", "AR")},
        }
    return summary


def figures_data(
    sizes: Iterable[int] = (10, 20, 30),
    seeds: Iterable[int] = range(10),
    time_limit: float | None = None,
    progress: Callable[[dict[str, Any]], None] | None = None,
) -> dict[str, Any]:
    """The data of TI Figs. 5 (cardinality), 6 (weight), 7 (max aspect ratio), JSON-able.

    Returns ``{"instances": [...], "summary": {...}, "source": ...}``: per instance the
    measures of D, W, C, AR; per size the means and how often D has more tetrahedra than
    C, larger weight than W and larger maximum aspect ratio than AR (TI-figures).
    """
    inst = []
    seeds = list(seeds)
    for n in sizes:
        for s in seeds:
            row = figure_instance(n, s, time_limit=time_limit)
            inst.append(row)
            if progress is not None:
                progress(row)
    summary = figures_summary(inst)
    return {
        "source": "Tajima-Imai 1998, §4.2, Figs. 5-7; random points k/10^6 in the unit cube",
        "instances": inst,
        "summary": summary,
    }


# ---------------------------------------------------------------------------- KITT §6 (Nemhauser-Trotter)
@dataclass
class PackingResult:
    """The vertex-packing form of the MWT (Kyoda et al. §6) on one instance.

    Attributes
    ----------
    U : Fraction
    costs : dict of edge to Fraction
        The rational edge costs used.
    lp_x : dict of edge to Fraction
        An exact optimal vertex of the LP over P_rel (nonzero coordinates).
    lp_value : Fraction
        ``max sum (U - c_e) x_e`` over P_rel, exactly.
    lp_certified : bool
        Whether the LP optimum was verified exactly (basis re-solved in rationals).
    half_integral : bool
        All coordinates in {0, 1/2, 1} (Nemhauser-Trotter).
    fixed_one, fixed_zero : list of edges
        The integral coordinates of the LP optimum.
    ip_value, ip_value_fixed : Fraction or None
        The 0/1 optimum without and with the integral coordinates fixed (HiGHS, values
        recomputed exactly); equal when the fixing keeps an optimal integer solution.
    ip_edges : list of edges
        An optimal 0/1 solution.
    is_triangulation : bool
        Whether ``ip_edges`` has ``M`` edges (then it is a triangulation, checked exactly).
    """

    U: Fraction
    costs: dict[Simplex, Fraction]
    lp_x: dict[Simplex, Fraction]
    lp_value: Fraction
    lp_certified: bool
    half_integral: bool
    fixed_one: list[Simplex]
    fixed_zero: list[Simplex]
    ip_value: Fraction | None
    ip_value_fixed: Fraction | None
    ip_edges: list[Simplex]
    is_triangulation: bool
    M: int

    @property
    def fixing_agrees(self) -> bool:
        """KITT-nt: the integral LP coordinates agree with some optimal integer solution."""
        return self.ip_value is not None and self.ip_value == self.ip_value_fixed


def rational_edge_costs(
    A: PointConfiguration,
    edges: Sequence[Simplex],
    costs: str | Mapping[Simplex, Any] = "length",
    bits: int = 30,
) -> dict[Simplex, Fraction]:
    """Rational edge costs: ``"squared"`` (exact squared lengths), ``"length"`` (lengths
    rounded down to multiples of ``2^-bits``, a stated approximation) or a mapping."""
    from formulations.objectives import squared_volume

    if isinstance(costs, Mapping):
        return {e: Fraction(costs[e]) for e in edges}
    if costs == "squared":
        return {e: squared_volume(A, e) for e in edges}
    if costs == "length":
        out = {}
        for e in edges:
            q = squared_volume(A, e)
            out[e] = Fraction(math.isqrt((q.numerator << (2 * bits)) // q.denominator), 1 << bits)
        return out
    raise InvalidConfiguration(f"unknown edge costs {costs!r}; use 'length', 'squared' or a mapping")


def _packing_model(A: PointConfiguration) -> tuple[LPModel, int]:
    from formulations.model import ExactMatrix

    full, M = edge_model(A)
    E = full.exact
    k = E.n_rows - 1  # drop "sum x = M": the packing problem has crossing rows only
    end = int(E.indptr[k])
    X = ExactMatrix(
        E.n_cols, E.indptr[: k + 1], E.indices[:end], E.num[:end], E.row_den[:k], E.lo[:k], E.hi[:k]
    )
    return LPModel(
        full.labels,
        X,
        list(full.col_lower),
        list(full.col_upper),
        full.row_names[:k],
        "vertex packing over P_rel (KITT §6)",
    ), M


def packing_lp(
    A: PointConfiguration,
    U: Any = None,
    costs: str | Mapping[Simplex, Any] = "length",
    time_limit: float | None = None,
) -> PackingResult:
    """KITT §6: ``max sum (U - c_e) x_e`` over ``P_rel``, its half-integral LP optimum, the
    Nemhauser-Trotter fixing and the integer optimum.

    Parameters
    ----------
    A : PointConfiguration
        Planar.
    U : rational, optional
        Default ``max c + max c / 1000`` (all coefficients positive, KITT's ``max c + eps``).
    costs : {"length", "squared"} or mapping
        See :func:`rational_edge_costs`; the exact checks use these rational costs.

    Examples
    --------
    >>> from geometry.configuration import PointConfiguration
    >>> r = packing_lp(PointConfiguration([[0, 0], [4, 0], [4, 4], [0, 4], [1, 2]]), costs="squared")
    >>> r.half_integral, r.lp_certified, r.fixing_agrees, r.is_triangulation, r.M
    (True, True, True, True, 8)
    """
    from formulations.certify import verify_basis

    model, M = _packing_model(A)
    edges = list(model.labels)
    c = rational_edge_costs(A, edges, costs)  # type: ignore[arg-type]
    cmax = max(c.values())
    Uq = cmax + cmax / 1000 if U is None else Fraction(U)
    w = [Uq - c[e] for e in edges]  # maximize w x  ==  minimize -w x
    from formulations.objectives import _rational_cost

    cost = _rational_cost("packing", "max", [-v for v in w], f"U - c_e with U = {Uq}")
    sol = solve_lp(model, cost.values, SolverOptions(time_limit=time_limit))
    if sol.status != "optimal":
        raise SolverFailed(f"HiGHS: the packing LP is {sol.status}")
    cert = verify_basis(model, cost, sol)
    if cert.optimal:
        xs = cert.x
    else:
        xs = {j: Fraction(round(2 * float(v)), 2) for j, v in enumerate(sol.x) if round(2 * float(v))}
    lp_x = {edges[j]: v for j, v in xs.items()}
    lp_value = sum((w[j] * v for j, v in xs.items()), Fraction(0))
    half = all(v in (Fraction(1, 2), Fraction(1)) for v in xs.values())
    one = sorted(edges[j] for j, v in xs.items() if v == 1)
    zero = sorted(e for j, e in enumerate(edges) if j not in xs)

    def ip(lower: list[int], upper: list[int | None]) -> tuple[Fraction | None, list[Simplex]]:
        m2 = LPModel(model.labels, model.exact, lower, upper, model.row_names, model.name)
        ms = solve_mip(m2, cost.values, SolverOptions(time_limit=time_limit))
        if ms.status != "optimal" or not ms.x.size:
            return None, []
        chosen = [j for j in range(len(edges)) if ms.x[j] > 0.5]
        if m2.check_integral_point(chosen):
            raise SolverFailed("HiGHS' packing solution violates a crossing constraint")
        return sum((w[j] for j in chosen), Fraction(0)), [edges[j] for j in chosen]

    ip_value, ip_edges = ip(list(model.col_lower), list(model.col_upper))
    fixed_lo = [1 if edges[j] in set(one) else 0 for j in range(len(edges))]
    zset = set(zero)
    fixed_hi: list[int | None] = [0 if edges[j] in zset else 1 for j in range(len(edges))]
    ip_fixed, _ = ip(fixed_lo, fixed_hi)
    is_tri = len(ip_edges) == M
    if is_tri:
        check_triangulation(A, triangles_of_edges(A, ip_edges), True)
    return PackingResult(
        Uq, c, lp_x, lp_value, cert.optimal, half, one, zero, ip_value, ip_fixed, sorted(ip_edges), is_tri, M
    )


def restricted_mwt(
    A: PointConfiguration, costs: Mapping[Simplex, Fraction], U: Fraction, time_limit: float | None = None
) -> tuple[Fraction | None, list[Simplex]]:
    """The minimum of ``sum c_e`` over triangulations using only edges with ``c_e < U``
    (edge formulation, HiGHS; value recomputed exactly).  ``(None, [])`` if there is none."""
    full, _ = edge_model(A)
    keep = [j for j, e in enumerate(full.labels) if costs[e] < U]  # type: ignore[index]
    model = full.restricted(keep)
    vals = [Fraction(costs[e]) for e in model.labels]  # type: ignore[index]
    sol = solve_mip(model, np.array([float(v) for v in vals]), SolverOptions(time_limit=time_limit))
    if sol.status != "optimal" or not sol.x.size:
        return None, []
    chosen = [j for j in range(model.n_cols) if sol.x[j] > 0.5]
    edges = [model.labels[j] for j in chosen]
    check_triangulation(A, triangles_of_edges(A, edges), True)  # type: ignore[arg-type]
    return sum((vals[j] for j in chosen), Fraction(0)), sorted(edges)  # type: ignore[arg-type]
