"""The LP relaxation of the MWT, honestly labelled: solved, or implied by a theorem.

Two things live here.

* :func:`lp_relaxation` really *solves* the relaxation: Yousefi-Young's LP (1.1) in the
  form (1.2) (Tajima-Imai Formulation 2, cocircuit rows) over the empty triangles whose
  three edges pass the diamond test.  By YY Lemma 4.2 the diamond condition forces an edge
  to 0 in every optimal fractional triangulation, so this LP has the optimum of the LP over
  *all* empty triangles (the test of ``tests/test_mwt.py`` compares the two).  HiGHS solves
  it; its value is bounded from below rigorously by the rounded duals
  (:func:`formulations.mwt.lp.certify_region`, integer arithmetic), and from above by the
  exact weight enclosure of the triangulation when the optimum is integral.
* :func:`lp_fields` labels the ``lp_value`` of a full solve: ``"implied"`` when the
  skeleton and the dynamic program decide everything (YY Prop. 4.1: no LP is solved, the
  LP optimum *is* the MWT weight), ``"solved"`` when faces with holes were solved as LPs
  (YY Lemmas 4.1-4.2 and the argument of Prop. 4.1: the LP decomposes over the faces of
  the skeleton; the simple faces' LPs are integral), ``"not-computed"`` when a rule outside
  YY's list (the triangle-level LMT) was used.

Examples
--------
>>> from geometry.configuration import PointConfiguration
>>> r = lp_relaxation(PointConfiguration([[0, 0], [4, 0], [4, 3], [0, 3], [1, 1]]))
>>> r["lp_source"], r["lp_integral"], r["triangulation"], round(r["lp_value"], 9)
('solved', True, None, 24.418110476)
>>> lo, hi = r["lp_value_bounds"]; lo <= r["lp_value"] <= hi
True
"""

from __future__ import annotations

import math
import time
from fractions import Fraction
from typing import Any

import numpy as np

from formulations.mwt.candidates import diamond_candidates, hull_polygon
from formulations.mwt.exact import reduced_array, reduced_points, sqdist
from formulations.mwt.grid import Grid
from formulations.mwt.lp import certify_region, solve_region
from formulations.mwt.skeleton import candidate_triangles
from formulations.mwt.verify import check_triangulation
from geometry.configuration import PointConfiguration
from geometry.errors import CertificateRejected

__all__ = ["PROP_41", "length_bounds", "lp_fields", "lp_relaxation"]

PROP_41 = (
    "Yousefi-Young Prop. 4.1: the logical closure of their rules (diamond, beta-skeleton, YXY -- "
    "mutual nearest neighbours satisfy the YXY condition --, maximality, independence, LMT) "
    "leaves only simple faces, so every optimal extreme point of LP (1.1) over all empty "
    "triangles is a minimum weight triangulation: the LP value is the MWT weight; no LP was solved"
)

DECOMPOSITION = (
    "LP (1.1) over all empty triangles: by Yousefi-Young Lemmas 4.1-4.2 every edge the skeleton "
    "fixes is forced to 1 (or 0) in every optimal fractional triangulation, so the LP decomposes "
    "over the faces of the skeleton; the simple faces' LPs are integral (the DP's values, as in the "
    "proof of Prop. 4.1) and the faces with holes were solved as LPs"
)


def length_bounds(P: np.ndarray, a: np.ndarray, b: np.ndarray) -> tuple[float, float]:
    """Rigorous ``(lo, hi)`` of the total length of the segments ``P[a] P[b]``.

    Squared lengths are exact integers; each square root is widened by two units in the
    last place and the correctly rounded sum (``math.fsum``) by one.

    >>> length_bounds(np.array([[0, 0], [3, 4]]), np.array([0]), np.array([1]))[0] < 5.0
    True
    """
    r = np.sqrt(np.asarray(sqdist(P, a, b), dtype=float))
    lo = np.nextafter(np.nextafter(r, 0), 0)
    hi = np.nextafter(np.nextafter(r, np.inf), np.inf)
    return (
        math.nextafter(math.fsum(lo.tolist()), -math.inf),
        math.nextafter(math.fsum(hi.tolist()), math.inf),
    )


def _scaled(x: float | Fraction, scale: Fraction, down: bool) -> float:
    if scale == 1:
        return float(x)
    return math.nextafter(float(Fraction(x) / scale), -math.inf if down else math.inf)


def lp_relaxation(A: PointConfiguration | np.ndarray) -> dict[str, Any]:
    """Solve the LP relaxation (1.2) of the MWT over the empty diamond-candidate triangles.

    Returns a dict with ``lp_value`` (HiGHS), ``lp_value_bounds`` ``[lo, hi]`` (``lo``
    rigorous by rounded duals; ``hi`` rigorous -- the exact weight of the triangulation --
    when the optimum is integral, else HiGHS' value), ``lp_integral``, ``lp_source =
    "solved"``, ``lp`` (formulation, columns, rows, certificate level), and no
    triangulation.  Coordinates beyond 53 bits raise
    :class:`~geometry.errors.InvalidConfiguration` (the caller falls back to the exact
    general solver).
    """
    t0 = time.perf_counter()
    c0 = time.process_time()
    if isinstance(A, np.ndarray):
        P, g = reduced_array(A)
        scale = Fraction(1, g)
    else:
        P, g = reduced_points(A)
        scale = Fraction(A.scale, g)
    Pf = P.astype(float)
    H = hull_polygon(P, Pf)
    grid = Grid(P)
    C = diamond_candidates(P, Pf, H, grid)
    tri, _te = candidate_triangles(P, grid, C.edges, C.keys, np.ones(C.edges.shape[0], dtype=bool))
    tri = np.asarray(tri, dtype=np.int64)
    bnd = np.stack([H, np.roll(H, -1)], axis=1)
    sol = solve_region(P, tri, bnd, lp_only=True)
    chosen = sol.triangles if sol.lp_integral else tri[:0]
    flb, fub = certify_region(P, tri, bnd, chosen, sol.row_dual)
    hlo, hhi = length_bounds(P, bnd[:, 0], bnd[:, 1])
    lo = math.nextafter(float(flb) + hlo, -math.inf)
    lp_value = sol.lp_value + (hlo + hhi) / 2
    if sol.lp_integral:
        ok, why = check_triangulation(P, sol.triangles, H)
        if not ok:
            raise CertificateRejected(f"the integral LP optimum is not a triangulation: {why}")
        hi = math.nextafter(float(fub) + hhi, math.inf)
        upper = "rigorous: the exact weight of the LP's integral optimum (a triangulation, checked exactly)"
    else:
        hi = lp_value
        upper = "HiGHS' value (the LP optimum is fractional)"
    return {
        "objective": "weight",
        "n": int(P.shape[0]),
        "mode": "lp-relaxation",
        "lp_value": float(Fraction(lp_value) / scale),
        "lp_value_bounds": [_scaled(lo, scale, True), _scaled(hi, scale, False)],
        "lp_integral": bool(sol.lp_integral),
        "lp_source": "solved",
        "lp": {
            "formulation": "Yousefi-Young (1.2) = Tajima-Imai Formulation 2 (cocircuit rows) over the "
            "empty triangles with diamond-candidate edges (YY Lemma 4.2: same optimum as over all)",
            "columns": int(sol.columns),
            "rows": int(sol.rows),
            "candidate_edges": int(C.edges.shape[0]),
            "certificate": "certified-bound",
            "lower_bound": "rigorous: HiGHS' duals rounded to multiples of 2^-40, bound in integers",
            "upper_bound": upper,
        },
        "weight": None,
        "weight_interval": None,
        "triangulation": None,
        "optimal": None,
        "guarantee_level": "certified-bound",
        "guarantee": "LP relaxation only (no triangulation is reported): its value lies in lp_value_bounds",
        "coordinate_scale": int(scale) if scale.denominator == 1 else str(scale),
        "seconds": round(time.perf_counter() - t0, 4),
        "cpu_seconds": round(time.process_time() - c0, 4),
    }


def lp_fields(
    holed_faces: int,
    lp_value: float,
    lp_integral: bool,
    columns: int,
    rows: int,
    bounds: tuple[float, float],
    lmt: str,
    edge_stage_simple: bool | None = None,
) -> dict[str, Any]:
    """The ``lp_*`` fields of a full :func:`formulations.mwt.solve_mwt` run (see the module).

    ``bounds`` encloses the LP optimum rigorously (``weight_lo - gap_bound`` and
    ``weight_hi``: by the decomposition, LP >= the certified face bounds plus the rest).
    ``edge_stage_simple`` (``lmt="advanced"``): whether the edge-level stage alone left
    only simple faces.

    >>> lp_fields(0, 5.0, True, 0, 0, (4.9, 5.1), "edge")["lp_source"]
    'implied'
    >>> lp_fields(0, 5.0, True, 0, 0, (4.9, 5.1), "triangle")["lp_value"] is None
    True
    """
    if lmt == "advanced" and edge_stage_simple:
        # the edge-level closure (YY's rules) already left only simple faces: Prop. 4.1
        return {
            "lp_value": lp_value,
            "lp_integral": True,
            "lp_value_bounds": list(bounds),
            "lp_source": "implied",
            "lp_theorem": PROP_41 + " (checked on the skeleton before the triangle-level LMT rule)",
        }
    if lmt == "advanced" and edge_stage_simple is not None:
        return {
            "lp_value": None,
            "lp_integral": None,
            "lp_value_bounds": None,
            "lp_source": "not-computed",
            "lp_note": "Yousefi-Young's edge-level rules leave faces with holes, which the triangle-level "
            "LMT rule (not among their rules) resolved, so no LP was solved; use --lp-only to solve it",
            "restricted_lp_value": lp_value,
        }
    if lmt != "edge":
        return {
            "lp_value": None,
            "lp_integral": None,
            "lp_value_bounds": None,
            "lp_source": "not-computed",
            "lp_note": "the triangle-level LMT rule is not among Yousefi-Young's rules, so the faces' "
            "LPs do not determine LP (1.1); use --lp-only to solve it",
            "restricted_lp_value": lp_value,
        }
    out: dict[str, Any] = {"lp_value": lp_value, "lp_integral": lp_integral, "lp_value_bounds": list(bounds)}
    if holed_faces == 0:
        out.update(lp_source="implied", lp_theorem=PROP_41, lp_integral=True)
    else:
        out.update(
            lp_source="solved",
            lp={
                "formulation": DECOMPOSITION,
                "faces_solved": holed_faces,
                "columns": columns,
                "rows": rows,
                "certificate": "certified-bound",
            },
        )
    return out
