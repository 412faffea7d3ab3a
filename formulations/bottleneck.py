"""Bottleneck objectives by binary search over exact thresholds (Tajima-Imai §3).

"If we try to solve such problems solely by using IP, the branch-and-bound procedure just
goes progressively deeper and the lower bound never improves ... Binary search is one way
to avoid this numerical instability" (TI §3).  To minimize the maximum key of a simplex
(aspect ratio; badness of the smallest angle, :mod:`formulations.objectives`):

1. the distinct key values are sorted exactly (levels ``0 < 1 < ... < K-1``);
2. a level ``tau`` is *feasible* if some triangulation uses only simplices of level
   ``<= tau``: the columns above ``tau`` get the upper bound 0 in one persistent HiGHS model
   (warm-started dual simplex), whose LP -- with the weight as objective, which TI §4.1 found
   to give integral optima -- usually returns a triangulation at once; a fractional LP is
   settled by a 0/1 feasibility program;
3. infeasibility is certified exactly by a Farkas ray when the LP is infeasible
   (:func:`formulations.certify.certify_infeasible`), and is HiGHS' word when only the 0/1
   program is;
4. bounds: a witness at level ``tau`` lowers the upper end to its own maximum level; each
   boundary (d-1)-simplex must lie in some simplex, which bounds the optimum from below.

The answer's guarantee is ``"exact"`` when the step proving level ``opt - 1`` infeasible is
exact (Farkas certificate or the boundary bound), ``"float"`` otherwise.

Examples
--------
>>> from geometry.configuration import PointConfiguration
>>> sq = PointConfiguration([[0, 0], [4, 0], [4, 3], [0, 3], [2, 1]])
>>> r = solve_bottleneck(sq, "min-angle")
>>> r.triangulation, r.guarantee, round(r.value_float, 4)
([(0, 1, 4), (0, 3, 4), (1, 2, 4), (2, 3, 4)], 'exact', 26.5651)
"""

from __future__ import annotations

import itertools
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from functools import cmp_to_key
from typing import Any

import numpy as np

from formulations.certify import certify_infeasible
from formulations.model import LPModel, SolverOptions, collect, highs_model
from formulations.objectives import (
    BOTTLENECK_OBJECTIVES,
    AngleKind,
    SqrtSum,
    angle_badness,
    aspect_ratio,
    badness_to_angle,
    exact_sort,
)
from geometry.configuration import PointConfiguration, Simplex
from geometry.errors import InvalidConfiguration, SolverFailed


# ---------------------------------------------------------------------------- exact keys
@dataclass
class BottleneckKeys:
    """Exact per-simplex keys of a bottleneck objective: minimize the maximum key.

    Attributes
    ----------
    name : str
    level : list of int
        Dense exact rank of each column's key (equal keys, equal level).
    display : list of float
        What the user sees per column (aspect ratio; minimum angle in degrees, solid
        angles in steradians).
    key : callable
        ``key(j)`` is the exact key of column ``j`` (:class:`SqrtSum`).
    """

    name: str
    level: list[int]
    display: list[float]
    key: Callable[[int], SqrtSum]
    note: str = ""

    @property
    def n_levels(self) -> int:
        """Number of distinct key values."""
        return max(self.level) + 1 if self.level else 0


#: Relative error bound of the float keys computed from exact integer data (a handful of
#: correctly rounded operations on positive numbers: about 10 * 2^-53; 1e-12 is a margin).
FLOAT_REL_ERROR = 1e-12


def _obj(a: np.ndarray) -> np.ndarray:
    return a.astype(object)


def _cross3(u: np.ndarray, w: np.ndarray) -> np.ndarray:
    return np.stack(
        [
            u[:, 1] * w[:, 2] - u[:, 2] * w[:, 1],
            u[:, 2] * w[:, 0] - u[:, 0] * w[:, 2],
            u[:, 0] * w[:, 1] - u[:, 1] * w[:, 0],
        ],
        axis=1,
    )


def _dot(u: np.ndarray, w: np.ndarray) -> np.ndarray:
    return (u * w).sum(axis=1)


def aspect_ratio_data(A: PointConfiguration, S: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Exact integers ``(N, G, D)`` with ``R/r = sum_f sqrt(N G_f) / (2 D^2)`` (d = 2, 3).

    ``D = det V`` (``V`` the edge vectors from vertex 0, integer coordinates),
    ``N = |adj(V) h|^2`` with ``h_i = |v_i|^2`` (so the circumcenter is ``adj(V) h / 2D``),
    ``G_f`` the Gram determinants of the ``d+1`` facets; the scale cancels.
    """
    P = _obj(np.array(A.integer_points, dtype=object))
    V = [P[S[:, i]] - P[S[:, 0]] for i in range(1, S.shape[1])]
    if A.d == 2:
        a, b = V
        D = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
        ha, hb = _dot(a, a), _dot(b, b)
        c0 = ha * b[:, 1] - hb * a[:, 1]
        c1 = -ha * b[:, 0] + hb * a[:, 0]
        N = c0 * c0 + c1 * c1
        e = b - a
        G = np.stack([_dot(e, e), hb, ha], axis=1)  # facets opposite vertices 0, 1, 2
        return N, G, D
    if A.d == 3:
        a, b, c = V
        bc, ca, ab = _cross3(b, c), _cross3(c, a), _cross3(a, b)
        D = _dot(a, bc)
        ha, hb, hc = _dot(a, a), _dot(b, b), _dot(c, c)
        adj = bc * ha[:, None] + ca * hb[:, None] + ab * hc[:, None]
        N = _dot(adj, adj)
        f0 = _cross3(b - a, c - a)  # facet (1, 2, 3)
        G = np.stack([_dot(f0, f0), _dot(ca, ca), _dot(ab, ab), _dot(bc, bc)], axis=1)
        return N, G, D
    raise InvalidConfiguration(f"vectorized aspect ratios are for d = 2, 3 (got d = {A.d})")


def _float(a: np.ndarray) -> np.ndarray:
    return np.array([float(v) for v in a], dtype=np.float64)


def levels_from_floats(values: np.ndarray, rel: float, exact: Callable[[int], SqrtSum]) -> list[int]:
    """Exact dense ranks from floats with a rigorous relative error bound ``rel``.

    Values whose intervals ``[v - rel|v|, v + rel|v|]`` are disjoint are ordered by the
    floats; clusters of overlapping intervals are ordered and split into levels by exact
    comparisons (:meth:`SqrtSum.compare`).
    """
    m = len(values)
    if m == 0:
        return []
    order = np.argsort(values, kind="stable")
    v = values[order]
    lo = v - rel * np.abs(v)
    hi = v + rel * np.abs(v)
    reach = np.maximum.accumulate(hi)
    new_cluster = np.ones(m, dtype=bool)
    new_cluster[1:] = lo[1:] > reach[:-1]
    level = [0] * m
    lev = -1
    starts = [*np.flatnonzero(new_cluster).tolist(), m]
    for a, b in itertools.pairwise(starts):
        idx = [int(j) for j in order[a:b]]
        if len(idx) == 1:
            lev += 1
            level[idx[0]] = lev
            continue
        keys = {j: exact(j) for j in idx}

        def cmp(x: int, y: int, keys: dict[int, SqrtSum] = keys) -> int:
            return keys[x].compare(keys[y])

        idx.sort(key=cmp_to_key(cmp))
        prev: int | None = None
        for j in idx:
            if prev is None or keys[j].compare(keys[prev]) != 0:
                lev += 1
            level[j] = lev
            prev = j
    return level


def bottleneck_keys(
    A: PointConfiguration, simps: Sequence[Simplex], objective: str, angle: str | None = None
) -> BottleneckKeys:
    """The exact keys of ``"max-aspect-ratio"`` or ``"min-angle"`` on the columns.

    ``angle`` (for ``"min-angle"``): ``"plane"`` (default in the plane), ``"dihedral"``
    (default in ``R^3``) or ``"solid"``.  In the plane and ``R^3`` the keys are computed in
    floats from exact integer data (relative error below :data:`FLOAT_REL_ERROR`) and only
    near-ties are compared exactly; otherwise every key is built exactly.

    Examples
    --------
    >>> from geometry.configuration import PointConfiguration
    >>> sq = PointConfiguration([[0, 0], [2, 0], [2, 2], [0, 2], [1, 1]])
    >>> k = bottleneck_keys(sq, [(0, 1, 4), (0, 1, 2)], "min-angle")
    >>> [round(x, 6) for x in k.display], k.level
    ([45.0, 45.0], [0, 0])
    >>> k = bottleneck_keys(sq, [(0, 1, 4), (0, 1, 2)], "max-aspect-ratio")
    >>> k.level, round(k.display[0], 6)
    ([0, 0], 2.414214)
    """
    S = np.asarray(simps, dtype=np.intp).reshape(len(simps), A.d + 1)
    m = S.shape[0]
    if objective == "max-aspect-ratio":
        note = "circumradius / inradius (d for the regular simplex)"
        if A.d in (2, 3) and m:
            N, G, D = aspect_ratio_data(A, S)

            def exact(j: int) -> SqrtSum:
                den = Fraction(4 * int(D[j]) ** 4)
                return SqrtSum((Fraction(int(N[j]) * int(g)) / den, 1) for g in G[j])

            try:
                Nf, Gf, Df = _float(N), np.array([[float(x) for x in row] for row in G]), _float(D)
                with np.errstate(over="raise", invalid="raise"):
                    vals = np.sqrt(Nf[:, None] * Gf).sum(axis=1) / (2 * Df * Df)
                ok = bool(np.all(np.isfinite(vals)) and np.all(Df != 0))
            except (OverflowError, FloatingPointError):
                ok = False  # coordinates too large for the float error analysis
            if ok:
                level = levels_from_floats(vals, FLOAT_REL_ERROR, exact)
                return BottleneckKeys(objective, level, vals.tolist(), exact, note)
        ex = [aspect_ratio(A, s) for s in simps]
        _, level = exact_sort(ex)
        return BottleneckKeys(objective, level, [float(v) for v in ex], ex.__getitem__, note)
    if objective == "min-angle":
        kind: AngleKind = angle or ("plane" if A.d == 2 else "dihedral")  # type: ignore[assignment]
        if kind not in ("plane", "dihedral", "solid"):
            raise InvalidConfiguration(f"unknown angle kind {kind!r}; use 'plane', 'dihedral' or 'solid'")
        note = f"minimum {kind} angle ({'steradians' if kind == 'solid' else 'degrees'})"
        ex = [angle_badness(A, s, kind) for s in simps]
        if kind == "solid":
            _, level = exact_sort(ex)
        else:  # rational keys: floats of exact fractions, ties decided exactly
            vals = np.array([float(v) for v in ex], dtype=np.float64)
            level = levels_from_floats(vals, FLOAT_REL_ERROR, ex.__getitem__)
        return BottleneckKeys(
            objective, level, [badness_to_angle(float(v), kind) for v in ex], ex.__getitem__, note
        )
    raise InvalidConfiguration(
        f"{objective!r} is not a bottleneck objective; use one of {', '.join(BOTTLENECK_OBJECTIVES)}"
    )


@dataclass
class BottleneckRun:
    """Trace of the binary search.

    Attributes
    ----------
    level : int
        The optimal level (index into the sorted distinct keys).
    witness : list of int
        Columns of an optimal triangulation.
    proof : str
        How level ``level - 1`` was shown infeasible: ``"farkas"``, ``"boundary"``,
        ``"mip"`` (HiGHS) or ``"none"`` (level 0).
    steps : list of dict
        One entry per feasibility test.
    """

    level: int
    witness: list[int]
    proof: str
    steps: list[dict[str, Any]] = field(default_factory=list)


def _boundary_lower_bound(model: LPModel, levels: np.ndarray) -> int:
    """Every boundary (d-1)-simplex (row with right-hand side 1 and only +1 entries) lies in
    some simplex of every triangulation: the optimum is at least the largest, over such rows,
    of the smallest level in the row."""
    E = model.exact
    lb = 0
    for i in range(E.n_rows):
        if (
            E.lo[i] != 1
            or E.hi[i] != 1
            or E.row_den[i] != 1
            or not model.row_names[i].startswith("cocircuit")
        ):
            continue
        entries = list(E.row(i))
        if not entries or any(a != 1 for _, a in entries):
            continue
        cand = [int(levels[j]) for j, _ in entries if levels[j] >= 0]
        if cand:
            lb = max(lb, min(cand))
    return lb


def minimize_max_level(
    model: LPModel,
    levels: Sequence[int] | np.ndarray,
    lp_cost: np.ndarray,
    start: Sequence[int] | None = None,
    time_limit: float | None = None,
    threads: int | None = None,
    integral: bool = False,
) -> BottleneckRun:
    """The least level ``tau`` such that the columns of level ``<= tau`` hold a 0/1 solution.

    Parameters
    ----------
    model : LPModel
    levels : array of int
        Level of each column; ``-1`` for columns without a key (always allowed).
    lp_cost : array
        Float objective of the feasibility LPs (e.g. the weight).
    start : list of int, optional
        Columns of a known 0/1 solution (an initial upper bound, e.g. Delaunay).
    integral : bool
        Whether the LP relaxation's vertices are known to be 0/1 solutions (skip the MIP).
    """
    import highspy

    lev = np.asarray(levels, dtype=np.int64)
    top = int(lev.max()) if lev.size else 0
    h = highs_model(
        model, lp_cost, integer=False, options=SolverOptions(time_limit=time_limit, threads=threads)
    )
    base_hi = np.array([np.inf if u is None else float(u) for u in model.col_upper])
    base_lo = np.array(model.col_lower, dtype=np.float64)
    cols = np.arange(model.n_cols, dtype=np.int32)
    steps: list[dict[str, Any]] = []
    mip: Any = None

    def max_level(w: Sequence[int]) -> int:
        return max((int(lev[j]) for j in w), default=0)

    def test(tau: int) -> tuple[bool, list[int] | None, str]:
        nonlocal mip
        hi = np.where(lev > tau, 0.0, base_hi)
        t0 = time.perf_counter()
        h.changeColsBounds(model.n_cols, cols, base_lo, hi)
        h.run()
        sol = collect(h, time.perf_counter() - t0)
        step: dict[str, Any] = {"level": tau, "lp": sol.status, "seconds": round(sol.seconds, 4)}
        steps.append(step)
        if sol.status == "infeasible":
            ok, ray = h.getDualRay()[1:]
            if ok and certify_infeasible(
                model,
                model.true_row_duals(np.asarray(ray, dtype=np.float64)),
                col_upper=[0 if lev[j] > tau else model.col_upper[j] for j in range(model.n_cols)],
            ):
                step["proof"] = "farkas"
                return False, None, "farkas"
            step["proof"] = "lp (uncertified ray)"
            return False, None, "mip"
        if sol.status != "optimal":
            raise SolverFailed(f"HiGHS: feasibility LP at level {tau} ended with status {sol.status}")
        x = sol.x
        if bool(np.all((x < 1e-9) | (x > 1 - 1e-9))):
            w = [int(j) for j in np.flatnonzero(x > 0.5)]
            step["witness"] = "lp"
            return True, w, ""
        if integral:
            raise SolverFailed(f"fractional LP vertex at level {tau} although the LP was declared integral")
        if mip is None:
            mip = highs_model(
                model,
                np.zeros(model.n_cols),
                integer=True,
                options=SolverOptions(time_limit=time_limit, threads=threads),
            )
        mip.changeColsBounds(model.n_cols, cols, base_lo, hi)
        t1 = time.perf_counter()
        mip.run()
        ms = collect(mip, time.perf_counter() - t1, mip=True)
        step.update(mip=ms.status, mip_seconds=round(ms.seconds, 4))
        if ms.status == "optimal" and ms.x.size:
            return True, [int(j) for j in np.flatnonzero(ms.x > 0.5)], ""
        if ms.status == "infeasible":
            return False, None, "mip"
        raise SolverFailed(f"HiGHS: 0/1 feasibility program at level {tau} ended with status {ms.status}")

    del highspy
    hi_level = top
    witness: list[int] | None = None
    if start is not None:
        witness = list(start)
        hi_level = max_level(witness)
    else:
        ok, w, _ = test(top)
        if not ok or w is None:
            raise SolverFailed("no triangulation at all: the formulation is infeasible")
        witness, hi_level = w, max_level(w)
    lo_level = min(_boundary_lower_bound(model, lev), hi_level)
    proof = "boundary" if lo_level > 0 else "none"
    while lo_level < hi_level:
        mid = (lo_level + hi_level) // 2
        ok, w, how = test(mid)
        if ok and w is not None:
            witness, hi_level = w, max_level(w)
        else:
            lo_level, proof = mid + 1, how
    if hi_level == 0:
        proof = "none"
    return BottleneckRun(hi_level, witness, proof, steps)


def solve_bottleneck(
    A: PointConfiguration,
    objective: str,
    formulation: int | str = 2,
    fine: bool = True,
    time_limit: float | None = None,
    threads: int | None = None,
    angle: str | None = None,
    use_delaunay: bool = True,
) -> Any:
    """Minimize the maximum aspect ratio / maximize the minimum angle (TI §3).

    Parameters
    ----------
    A : PointConfiguration
    objective : {"max-aspect-ratio", "min-angle"}
    formulation : {0, 1, 2}
    fine : bool
    angle : {"plane", "dihedral", "solid"}, optional
        For ``"min-angle"`` (default: plane angles in the plane, dihedral angles in R^3).
    use_delaunay : bool
        Start from the Delaunay triangulation's level (fine triangulations, when its
        simplices are columns).

    Returns
    -------
    formulations.solve.SolveResult
        ``value`` is the exact optimal key (aspect ratio, or the angle badness of
        :func:`~formulations.objectives.angle_badness`); ``value_float`` the aspect ratio or
        the minimum angle (degrees; steradians for solid angles).
    """
    from formulations.problem import (
        SolveResult,
        build_model,
        check_triangulation,
        model_cost,
        normalize_formulation,
    )

    f = normalize_formulation(formulation)
    if f == "edge":
        raise InvalidConfiguration(f"{objective!r} is a bottleneck over simplices; use formulation 0, 1 or 2")
    t_start = time.perf_counter()
    model = build_model(A, f, fine)
    top = [j for j, s in enumerate(model.labels) if isinstance(s, tuple) and len(s) == A.d + 1]
    keys: BottleneckKeys = bottleneck_keys(A, [model.labels[j] for j in top], objective, angle)  # type: ignore[arg-type]
    levels = np.full(model.n_cols, -1, dtype=np.int64)
    levels[top] = keys.level
    weight = model_cost(A, model, f, "weight").values
    scale = float(np.median(weight[weight > 0])) if np.any(weight > 0) else 1.0
    t_build = time.perf_counter() - t_start
    start = None
    if use_delaunay and fine and A.d >= 2:
        start = _delaunay_columns(A, model)
    run = minimize_max_level(
        model, levels, weight / scale, start=start, time_limit=time_limit, threads=threads
    )
    simps: list[Simplex] = sorted(model.labels[j] for j in run.witness if levels[j] >= 0)  # type: ignore[misc]
    check_triangulation(A, simps, fine)
    pos = {j: k for k, j in enumerate(top)}
    worst = max((j for j in run.witness if levels[j] >= 0), key=lambda j: levels[j])
    value = keys.key(pos[worst])
    guarantee = "exact" if run.proof in ("farkas", "boundary", "none") else "float"
    stats = {
        "rows": model.n_rows,
        "columns": model.n_cols,
        "nonzeros": model.nnz,
        "levels": keys.n_levels,
        "optimal_level": run.level,
        "feasibility_tests": len(run.steps),
        "proof": run.proof,
        "seconds_build": round(t_build, 4),
        "seconds": round(time.perf_counter() - t_start, 4),
        "steps": run.steps,
    }
    note = f"binary search over {keys.n_levels} exact levels of {keys.note}; infeasibility of level {run.level - 1}: {run.proof}"
    return SolveResult(
        objective,
        f,
        fine,
        simps,
        value,
        keys.display[pos[worst]],
        True,
        guarantee,
        status="optimal",
        statistics=stats,
        notes=[note],
    )


def _delaunay_columns(A: PointConfiguration, model: LPModel) -> list[int] | None:
    """The columns of the Delaunay triangulation, if it is fine and all its simplices are columns."""
    try:
        from geometry.delaunay import delaunay_triangulation

        T = delaunay_triangulation(A)
    except Exception:  # Delaunay is only a starting point; any failure just skips it
        return None
    if not T.is_fine():
        return None
    index = model.column_index()
    cols = [index.get(s) for s in T.simplices]
    if any(c is None for c in cols):
        return None
    return [int(c) for c in cols if c is not None]


def min_max_edge(A: PointConfiguration, costs: Any) -> tuple[Fraction, list[Simplex]]:
    """The least possible longest edge of a spanning triangulation (KITT §6's ``U_l``).

    Edelsbrunner and Tan solve this in polynomial time; here it is the bottleneck search
    of this module over Formulation 2 with the key of a triangle the largest cost of its
    edges (``costs``: ``{edge: rational}``, e.g. from
    :func:`formulations.experiments.rational_edge_costs`).

    Examples
    --------
    >>> from geometry.configuration import PointConfiguration
    >>> from formulations.experiments import rational_edge_costs
    >>> sq = PointConfiguration([[0, 0], [4, 0], [4, 4], [0, 4], [1, 2]])
    >>> c = rational_edge_costs(sq, [(i, j) for i in range(5) for j in range(i + 1, 5)], "squared")
    >>> min_max_edge(sq, c)[0]
    Fraction(16, 1)
    """
    from formulations.problem import build_model, check_triangulation, model_cost

    model = build_model(A, 2, True)
    keyv = [max(Fraction(costs[e]) for e in ((s[0], s[1]), (s[0], s[2]), (s[1], s[2]))) for s in model.labels]  # type: ignore[index]
    distinct = sorted(set(keyv))
    rank = {v: k for k, v in enumerate(distinct)}
    levels = np.array([rank[v] for v in keyv], dtype=np.int64)
    weight = model_cost(A, model, "2", "weight").values
    run = minimize_max_level(model, levels, weight / float(np.median(weight)))
    simps: list[Simplex] = sorted(model.labels[j] for j in run.witness)  # type: ignore[misc]
    check_triangulation(A, simps, True)
    return distinct[run.level], simps
