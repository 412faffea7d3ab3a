"""The fallback paths of :func:`formulations.mwt.solve_mwt`: points in convex position
with coordinates beyond 53 bits (the O(n^3) DP), the exact general solver (coordinates
beyond 53 bits, or a face with a fractional LP), and objectives other than the weight.

Examples
--------
>>> from geometry.configuration import PointConfiguration
>>> r = other_objective(PointConfiguration([[0, 0], [4, 0], [4, 3], [0, 3], [1, 1]]), "cardinality", None)
>>> r["value"], r["triangulation"][0]
(4, [0, 1, 4])
"""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np

from formulations.mwt.candidates import delaunay, hull_polygon
from formulations.mwt.exact import reduced_points
from geometry.configuration import PointConfiguration

__all__ = ["convex_position_dp", "exact_general", "other_objective"]


def convex_position_dp(A: PointConfiguration, t_start: float, c_start: float) -> dict[str, Any] | None:
    """The MWT of points in convex position with coordinates beyond 53 bits: the O(n^3)
    dynamic program over the polygon (:func:`formulations.mwt.dp.triangulate_polygons`) with
    lengths ``sqrt(float(q))`` of the exact squared lengths ``q`` (relative error <= 1.5u
    each, so the DP's error bound is doubled), checked exactly.  ``None`` if some point is
    not a hull vertex."""
    from formulations.solve import check_triangulation as check_exact
    from geometry.hull import hull_facets

    facets = hull_facets(A)
    if len(facets) != A.n or any(len(f) != 2 for f in facets):
        return None
    nxt: dict[int, list[int]] = {}
    for f in facets:
        a, b = sorted(f)
        nxt.setdefault(a, []).append(b)
        nxt.setdefault(b, []).append(a)
    cyc = [0, nxt[0][0]]
    while len(cyc) < A.n:
        u, v = nxt[cyc[-1]]
        cyc.append(u if u != cyc[-2] else v)
    pts = A.integer_points
    (x0, y0), (x1, y1), (x2, y2) = (pts[cyc[k]] for k in range(3))
    if (x1 - x0) * (y2 - y0) - (y1 - y0) * (x2 - x0) < 0:
        cyc = [cyc[0], *reversed(cyc[1:])]  # counter-clockwise
    n = A.n
    ii, jj = np.triu_indices(n, 2)
    keep = ~((ii == 0) & (jj == n - 1))
    ii, jj = ii[keep], jj[keep]

    def length(i: int, j: int) -> float:  # sqrt(float(q)) of the exact squared length q
        (a, b), (c, e) = pts[cyc[i]], pts[cyc[j]]
        return math.sqrt(float((a - c) ** 2 + (b - e) ** 2))

    L = np.array([length(i, j) for i, j in zip(ii.tolist(), jj.tolist(), strict=True)])
    from formulations.mwt.dp import triangulate_polygons

    tri, cost, err = triangulate_polygons([np.arange(n)], np.zeros(ii.size, dtype=int), ii, jj, L)
    simps = sorted(tuple(sorted(int(cyc[int(v)]) for v in t)) for t in tri.tolist())
    check_exact(A, simps, True)
    hull_len = sum(length(k, (k + 1) % n) for k in range(n))
    gap = math.nextafter(2 * float(err[0]) + 4 * n * 2.0**-53 * hull_len, math.inf)
    w = float(cost[0]) + hull_len
    s = float(A.scale)
    from formulations.mwt.conventions import GAP_RTOL

    proven = gap <= GAP_RTOL * w
    return {
        "objective": "weight",
        "n": n,
        "path": "convex position with coordinates beyond 53 bits: the O(n^3) DP",
        "weight": w / s,
        "weight_interval": [
            math.nextafter((w - gap) / s, -math.inf),
            math.nextafter((w + gap) / s, math.inf),
        ],
        "triangulation": [list(t) for t in simps],
        "optimal": proven,
        "gap_bound": gap / s,
        "guarantee_level": "certified-bound" if proven else "float",
        "guarantee": (
            "points in convex position: the DP over all diagonals is exact up to float rounding of "
            f"the lengths and sums, bounded rigorously ({gap / s:.3g}); the triangulation is checked exactly"
        ),
        "lp_value": w / s,
        "lp_integral": True,
        "lp_value_bounds": [
            math.nextafter((w - gap) / s, -math.inf),
            math.nextafter((w + gap) / s, math.inf),
        ],
        "lp_source": "implied",
        "lp_theorem": "the LP (1.1) of a simple polygon is integral (Yousefi-Young §4, proof of "
        "Prop. 4.1): for points in convex position the LP value is the MWT weight; no LP was solved",
        "faces_simple": 1,
        "faces_with_holes": 0,
        "columns": 0,
        "cuts": 0,
        "coordinate_scale": 1,
        "seconds": round(time.perf_counter() - t_start, 4),
        "cpu_seconds": round(time.process_time() - c_start, 4),
    }


def exact_general(
    A: PointConfiguration,
    lp_only: bool,
    t_start: float,
    c_start: float,
    edge: bool = False,
    why: str = "big-coordinates",
) -> dict[str, Any]:
    """``solve_mwt`` for coordinates beyond 53 bits (after removing their gcd), or when a
    face's LP is fractional and the fast path cannot certify its IP (``why``): the
    general exact solver (:func:`formulations.solve.solve`, Formulation 2 over all empty
    triangles -- or the edge formulation when ``edge`` -- with predicates in Python
    integers, the LP certified exactly, a fractional LP closed by the exact branch and bound
    of :mod:`formulations.branch_bound`).  ``lp_value`` and ``lp_integral`` are that
    formulation's."""
    from formulations.solve import solve as general_solve

    form = "edge" if edge else "2"
    r = general_solve(A, formulation=form, objective="weight", lp_only=lp_only)
    name = "the edge formulation" if edge else "Formulation 2"
    out: dict[str, Any] = {
        "objective": "weight",
        "n": A.n,
        "formulation": form,
        "path": f"{why}: formulations.solve, {name} in exact arithmetic",
        "weight": r.value_float,
        "weight_exact": None if r.value is None else r.value.to_json()["terms"],
        "weight_interval": None,
        "triangulation": None if r.triangulation is None else [list(t) for t in r.triangulation],
        "optimal": r.optimal,
        "guarantee_level": r.guarantee,
        "lp_value": r.lp_value,
        "lp_integral": r.lp_integral,
        "lp_source": "solved",
        "lp": {
            "formulation": f"{name} over all {'edges' if edge else 'empty triangles'}",
            "columns": r.statistics.get("columns"),
            "rows": r.statistics.get("rows"),
            "certificate": r.lp_guarantee,
        },
        "lp_value_bounds": None
        if r.lp_lower_bound is None
        else [math.nextafter(float(r.lp_lower_bound), -math.inf), r.lp_value],
        "columns": r.statistics.get("columns"),
        "rows": r.statistics.get("rows"),
        "branch_nodes": r.statistics.get("proof_nodes", r.statistics.get("mip_nodes", 0)),
        "cuts": 0,
        "notes": r.notes,
        "coordinate_scale": 1,
    }
    if r.value is not None:
        lo, hi = r.value.interval(64)
        out["weight_interval"] = [math.nextafter(float(lo), -math.inf), math.nextafter(float(hi), math.inf)]
    out["guarantee"] = (
        f"{'coordinates beyond 53 bits' if why == 'big-coordinates' else 'a face with a fractional LP'}: "
        f"solved by {name} (all empty triangles / all edges) with exact "
        f"predicates; optimality {r.guarantee!r} ({'; '.join(r.notes[-1:])})"
        if r.triangulation is not None
        else "LP relaxation only: fractional"
    )
    out["seconds"] = round(time.perf_counter() - t_start, 4)
    out["cpu_seconds"] = round(time.process_time() - c_start, 4)
    return out


def other_objective(A: PointConfiguration, objective: str, formulation: str | None) -> dict[str, Any]:
    if objective == "cardinality":
        P, _ = reduced_points(A)
        Pf = P.astype(float)
        H = hull_polygon(P, Pf)
        D = delaunay(P, Pf, H)
        n = P.shape[0]
        return {
            "objective": "cardinality",
            "value": int(D.tri.shape[0]),
            "triangulation": _sorted(D.tri),
            "optimal": True,
            "guarantee": (
                f"every spanning triangulation of these {n} points (h = {H.size} on "
                f"the hull, general position) has 2n - h - 2 = {2 * n - H.size - 2} "
                "triangles; the Delaunay triangulation, checked exactly"
            ),
        }
    from formulations.solve import solve as general_solve

    form: int | str = 2 if formulation in (None, "faces", "triangle", "plain") else formulation
    result = general_solve(A, formulation=form, objective=objective)
    out: dict[str, Any] = result.to_json()
    out["delegated_to"] = "formulations.solve"
    return out


def _sorted(tri: np.ndarray) -> list[list[int]]:
    from formulations.mwt.conventions import sorted_triangles

    return sorted_triangles(tri)
