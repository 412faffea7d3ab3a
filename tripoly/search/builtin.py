"""The built-in search claims (see :mod:`tripoly.search.claims`)."""

from __future__ import annotations

from fractions import Fraction
from typing import Any

from tripoly.search.claims import Outcome, register


def _sparse(labels: Any, vec: Any) -> list[list[Any]]:
    from proofs.certificate import q

    return [[list(lab), q(v)] for lab, v in zip(labels, vec, strict=True) if v != 0]


def _p2_integral(A: Any, fine: bool) -> Outcome:
    from polytopes.builders import P2
    from proofs.certificate import config_from, make_certificate

    P = P2(A, fine=fine)
    r = P.is_integral()
    info = {"vertices": len(P.vertices), "fractional": len(r.fractional_vertices)}
    if r.integral:
        return Outcome(True, info)
    v = r.fractional_vertices[0]
    cert = make_certificate(
        "search:p2-fine-integral" if fine else "search:p2-integral",
        "refuted",
        config_from(A),
        {"fine": fine, "vertex": _sparse(P.labels, v)},
    )
    return Outcome(False, info, cert)


def p2_integral(A: Any) -> Outcome:
    """P2 over all d-simplices has only integral vertices (false for some 6-point sets)."""
    return _p2_integral(A, False)


def p2_fine_integral(A: Any) -> Outcome:
    """P2 over the empty d-simplices has only integral vertices."""
    return _p2_integral(A, True)


def p0_equals_p1(A: Any) -> Outcome:
    """TI Prop. 2 on one configuration, proved combinatorially (both inclusions)."""
    from polytopes.compare import p0_lifts_into_p1prime, p1_within_p0

    a = p0_lifts_into_p1prime(A)
    b = p1_within_p0(A)
    return Outcome(
        a.holds and b.holds, {"p0_in_p1": a.holds, "p1_in_p0": b.holds, "rows": a.n_checked + b.n_checked}
    )


def p2_strictly_in_p0(A: Any) -> Outcome:
    """TI Prop. 3: P2 ⊆ P0, and P2 ≠ P0 once n >= d+3 (exact LPs)."""
    from polytopes.builders import P0, P2
    from polytopes.compare import contains_by_lp

    p0, p2 = P0(A), P2(A)
    inside = contains_by_lp(p0, p2).contained
    if A.n < A.d + 3:
        return Outcome(inside, {"p2_in_p0": inside, "n_lt_d_plus_3": True})
    back = contains_by_lp(p2, p0)
    return Outcome(inside and not back.contained, {"p2_in_p0": inside, "p0_in_p2": back.contained})


def conjecture_1(A: Any) -> Outcome:
    """TI Conj. 1: every convex polygon cut (TI Def. 1, every V with A ∩ conv(V) = V) is
    valid for P2, over all triangles and over empty triangles (exact LPs over P2)."""
    from polytopes.builders import P2
    from polytopes.cuts import triangle_convex_polygon_cuts
    from polytopes.edge import triangle_graph
    from proofs.certificate import config_from, make_certificate, q

    worst = None
    n_cuts = 0
    for fine in (False, True):
        P = P2(A, fine=fine)
        G = triangle_graph(A, fine=fine)
        for cut in triangle_convex_polygon_cuts(G):
            n_cuts += 1
            obj: dict[Any, Fraction] = dict(cut.terms)
            r = P.optimize(obj, sense="max")
            if r.status != "optimal" or r.value is None:
                continue
            excess = r.value - cut.rhs
            if worst is None or excess > worst:
                worst = excess
            if excess > 0:
                assert r.vertex is not None
                cert = make_certificate(
                    "search:conjecture-1",
                    "refuted",
                    config_from(A),
                    {"fine": fine, "V": sorted({i for lab, _ in cut.terms for i in lab}), "rhs": q(cut.rhs),
                     "point": _sparse(P.labels, r.vertex)},
                )  # fmt: skip
                return Outcome(False, {"cuts": n_cuts, "excess": str(excess), "fine": fine}, cert)
    return Outcome(True, {"cuts": n_cuts, "max_excess": str(worst) if worst is not None else None})


def _yy_lp(A: Any) -> Any:
    from formulations.solve import solve

    return solve(A, formulation=2, objective="weight", fine=True, lp_only=True)


def lp_integral_mwt(A: Any) -> Outcome:
    """The Dantzig-Hoffman-Hu LP (empty triangles, cocircuit rows, MWT cost) has an integral
    optimum (HiGHS, then the vertex checked exactly)."""
    r = _yy_lp(A)
    return Outcome(bool(r.lp_integral), {"lp_value": r.lp_value, "guarantee": r.guarantee})


def heuristics_imply_lp_integral(A: Any) -> Outcome:
    """YY Prop. 4.1: if the skeleton heuristics leave only empty (simple, point-free) faces,
    the LP optimum is integral.  Out of scope (skipped) when the heuristics do not solve A."""
    from formulations.mwt.solver import solve_mwt

    h = solve_mwt(A)
    st = h.get("statistics", h)
    faces_with_holes = st.get("faces_with_holes", st.get("faces_nonsimple", None))
    if faces_with_holes is None or faces_with_holes > 0:
        return Outcome(None, {"skipped": "heuristics leave non-simple faces"})
    r = _yy_lp(A)
    return Outcome(bool(r.lp_integral), {"lp_value": r.lp_value})


def edge_cuts_integral(A: Any) -> Outcome:
    """KITT §3: the relaxed MWT LP over P_rel ∩ {sum x = M} with clique, odd-cycle and convex
    polygon cuts (separated to exhaustion) has an integral optimum."""
    from formulations.mwt.solver import solve_mwt

    # no heuristics: the whole convex hull is one region, solved by the cutting-plane loop
    # of the edge formulation (clique, odd-cycle, convex polygon cuts) without branching
    r = solve_mwt(A, formulation="edge", lp_only=True, heuristics=())
    return Outcome(bool(r["lp_integral"]), {"lp_value": r["lp_value"], "cuts": r.get("cuts")})


register("conjecture-1", conjecture_1, "TI-conj1", description=conjecture_1.__doc__ or "", extra_points=2)
register(
    "lp-integral-mwt",
    lp_integral_mwt,
    "YY-polygon",
    general_position=True,
    description=lp_integral_mwt.__doc__ or "",
)
register("heuristics-imply-lp-integral", heuristics_imply_lp_integral, "YY-prop41", general_position=True,
         description=heuristics_imply_lp_integral.__doc__ or "")  # fmt: skip
register(
    "edge-cuts-integral",
    edge_cuts_integral,
    "KITT-ellipse",
    general_position=True,
    description=edge_cuts_integral.__doc__ or "",
)
register("p2-integral", p2_integral, "TI-pentagon", description=p2_integral.__doc__ or "", extra_points=2)
register(
    "p2-fine-integral",
    p2_fine_integral,
    "TI-pentagon",
    description=p2_fine_integral.__doc__ or "",
    extra_points=2,
)
register(
    "p0-equals-p1", p0_equals_p1, "TI-prop2", general_position=True, description=p0_equals_p1.__doc__ or ""
)
register(
    "p2-strictly-in-p0",
    p2_strictly_in_p0,
    "TI-prop3",
    general_position=True,
    description=p2_strictly_in_p0.__doc__ or "",
)

_ = Fraction  # exact values only
