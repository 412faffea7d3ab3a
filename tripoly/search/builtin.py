"""The built-in search claims (see :mod:`tripoly.search.claims`)."""

from __future__ import annotations

from fractions import Fraction
from typing import Any

from geometry.errors import InvalidConfiguration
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
    """TI Prop. 2 on one configuration, proved combinatorially (both inclusions); when the
    combinatorial argument does not close, decided by exact LPs (over P0 for the max-lift,
    :func:`polytopes.compare.p0_within_p1_by_lp`; over P1' for P1 ⊆ P0),
    and a counterexample carries the point of one polytope outside the other."""
    from geometry.errors import SolverFailed
    from polytopes.builders import P0, P1prime
    from polytopes.compare import contains_by_lp, p0_lifts_into_p1prime, p0_within_p1_by_lp, p1_within_p0
    from proofs.certificate import config_from, make_certificate, q

    a = p0_lifts_into_p1prime(A)
    b = p1_within_p0(A)
    info: dict[str, Any] = {"p0_in_p1": a.holds, "p1_in_p0": b.holds, "rows": a.n_checked + b.n_checked}
    if a.holds and b.holds:
        return Outcome(True, info)
    try:
        # P0 ⊆ P1: LPs over P0 for the max-lift, never a projection of P1' (too slow)
        lp_a = p0_within_p1_by_lp(A) if not a.holds else None
    except SolverFailed as err:
        return Outcome(None, {**info, "undecided": str(err)})
    p0 = P0(A)
    lp_b = contains_by_lp(p0, P1prime(A)) if not b.holds else None  # P1 ⊆ P0: LPs over P1'
    info.update(
        how="exact LPs",
        p0_in_p1=a.holds or bool(lp_a and lp_a.contained),
        p1_in_p0=b.holds or bool(lp_b and lp_b.contained),
    )
    if info["p0_in_p1"] and info["p1_in_p0"]:
        return Outcome(True, info)
    if lp_a is not None and not lp_a.contained:
        assert lp_a.witness is not None
        witness = {
            "direction": "P0 in P1",
            "point": _sparse(p0.labels, lp_a.witness),
            "violated": "no lift into P1' (exact feasibility LP)",
            "value": q(lp_a.value) if lp_a.value is not None else None,
        }
    else:
        assert lp_b is not None and lp_b.witness is not None and lp_b.violated is not None
        witness = {
            "direction": "P1 in P0",
            "point": _sparse(P1prime(A).labels, lp_b.witness),
            "violated": str(lp_b.violated),
            "value": q(lp_b.value) if lp_b.value is not None else None,
        }
    cert = make_certificate("search:p0-equals-p1", "refuted", config_from(A), witness)
    return Outcome(False, info, cert)


def p2_strictly_in_p0(A: Any) -> Outcome:
    """TI Prop. 3: P2 ⊆ P0, and P2 ≠ P0 once n >= d+3 (exact LPs).  A point of P2 outside
    P0 is certified (:func:`proofs.verify_search.verify_p2_outside_p0`); ``P0 ⊆ P2`` is
    reported with the exact LP verdict only."""
    from polytopes.builders import P0, P2
    from polytopes.compare import contains_by_lp
    from proofs.certificate import config_from, make_certificate, q

    p0, p2 = P0(A), P2(A)
    inc = contains_by_lp(p0, p2)
    inside = inc.contained
    if not inside:
        assert inc.witness is not None and inc.violated is not None
        witness = {"point": _sparse(p2.labels, inc.witness), "violated": str(inc.violated),
                   "value": q(inc.value) if inc.value is not None else None}  # fmt: skip
        cert = make_certificate("search:p2-strictly-in-p0", "refuted", config_from(A), witness)
        return Outcome(False, {"p2_in_p0": False}, cert)
    if A.n < A.d + 3:
        return Outcome(inside, {"p2_in_p0": inside, "n_lt_d_plus_3": True})
    back = contains_by_lp(p2, p0)
    return Outcome(not back.contained, {"p2_in_p0": inside, "p0_in_p2": back.contained})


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


def _lp_counterexample(A: Any, claim: str, info: dict[str, Any]) -> Outcome:
    """Certify a fractional answer of HiGHS for the (1.2) LP exactly.

    The LP over the empty triangles with the YY costs is re-solved and certified
    (:func:`proofs.lp_certificates.triangle_lp`: exact primal, duals as forms in the
    lengths); then :func:`proofs.lp_certificates.make_unique` tries to prove the optimum the
    only one.  A unique fractional optimum is a counterexample (no integral optimum exists),
    with a certificate for :func:`proofs.verify_search.verify_lp_fractional`.  An integral
    exact optimum means HiGHS' vertex was one of several optima: the claim holds.  A
    fractional optimum that is not provably unique leaves the trial undecided
    (``holds=None``): another optimal vertex might be integral.
    """
    from proofs.certificate import config_from, make_certificate, q
    from proofs.lp_certificates import make_unique, triangle_lp

    T = triangle_lp(A)
    if not T.lp.optimal or T.lp.value is None:
        return Outcome(None, {**info, "undecided": f"exact LP certification failed: {T.lp.basis.reason}"})
    if T.integral:
        return Outcome(True, {**info, "note": "HiGHS' vertex was fractional, an exact optimum is integral"})
    if not make_unique(A, T):
        return Outcome(None, {**info, "undecided": "fractional optimum, not provably the only one"})
    values = sorted({q(v) for v in T.lp.x.values()})
    numbers = {"lp_value": float(T.lp.value), "lp_values": values, "lp_support": len(T.lp.x)}
    cert = make_certificate(f"search:{claim}", "refuted", config_from(A), {"lp": T.witness()}, numbers)
    return Outcome(False, {**info, "fractional_values": values}, cert)


def lp_integral_mwt(A: Any) -> Outcome:
    """The Dantzig-Hoffman-Hu LP (empty triangles, cocircuit rows, MWT cost) has an integral
    optimum.  HiGHS solves it; an integral vertex is checked exactly (a triangulation, its
    optimality certified by :mod:`formulations.certify`); a fractional one is re-solved and
    certified exactly (:func:`_lp_counterexample`)."""
    r = _yy_lp(A)
    info = {"lp_value": r.lp_value, "guarantee": r.guarantee}
    if r.lp_integral:
        return Outcome(True, info)
    return _lp_counterexample(A, "lp-integral-mwt", info)


def heuristics_imply_lp_integral(A: Any) -> Outcome:
    """YY Prop. 4.1: if the skeleton heuristics leave only empty (simple, point-free) faces,
    the LP optimum is integral.  Out of scope (skipped) when the heuristics do not solve A.
    A counterexample's certificate proves the LP optimum fractional and unique; the premise
    (no face with holes) is the MWT solver's report, recorded in the numbers."""
    from formulations.mwt.solver import solve_mwt

    h = solve_mwt(A)
    st = h.get("statistics", h)
    faces_with_holes = st.get("faces_with_holes", st.get("faces_nonsimple", None))
    if faces_with_holes is None or faces_with_holes > 0:
        return Outcome(None, {"skipped": "heuristics leave non-simple faces"})
    r = _yy_lp(A)
    info = {"lp_value": r.lp_value, "faces_with_holes": 0}
    if r.lp_integral:
        return Outcome(True, info)
    return _lp_counterexample(A, "heuristics-imply-lp-integral", info)


EDGE_CERTIFICATE_MAX_TRIANGULATIONS = 200_000
"""The edge-cut counterexample certificate compares the LP value with every triangulation."""
EDGE_EXACT_MAX_POINTS = 12
"""Beyond the float pipeline's coordinate range, the exact LP decides up to this size."""


def edge_cuts_integral(A: Any) -> Outcome:
    """KITT §3: the relaxed MWT LP over P_rel ∩ {sum x = M} with clique, odd-cycle and convex
    polygon cuts (separated to exhaustion) has an integral optimum.

    A fractional answer of the cutting-plane loop is re-solved exactly with *every* cut of
    the three families (:func:`proofs.claims_kitt_lp.edge_lp_rows`) and certified (exact
    primal, duals as forms in the lengths); it is a counterexample when the exact optimum
    lies strictly below the weight of every triangulation (all enumerated), so that no
    integral optimum exists -- the test of ``KITT-ellipse``, checked by
    :func:`proofs.verify_search.verify_edge_cuts`."""
    from formulations.mwt.solver import solve_mwt

    # no heuristics: the whole convex hull is one region, solved by the cutting-plane loop
    # of the edge formulation (clique, odd-cycle, convex polygon cuts) without branching
    try:
        r = solve_mwt(A, formulation="edge", lp_only=True, heuristics=())
    except InvalidConfiguration:
        r = {"path": "refused"}
    if str(r.get("path", "")).startswith(("refused", "big-coordinates")):
        # coordinates beyond the float pipeline (which then does not run the edge LP): the
        # exact LP with every cut decides alone
        if A.n > EDGE_EXACT_MAX_POINTS:
            return Outcome(None, {"skipped": f"coordinates too large for the edge LP loop at n = {A.n}"})
        return _edge_counterexample(A, {"route": "exact LP with all cuts (large coordinates)"})
    info = {"lp_value": r["lp_value"], "cuts": r.get("cuts")}
    if r["lp_integral"]:
        return Outcome(True, info)
    return _edge_counterexample(A, info)


def _edge_counterexample(A: Any, info: dict[str, Any]) -> Outcome:
    import proofs.claims_kitt  # noqa: F401  (loads claims_kitt_lp without an import cycle)
    from polytopes.edge import edge_graph, independent_sets
    from proofs.certificate import config_from, make_certificate, q
    from proofs.claims_kitt_lp import _FAMILIES, _edge_lp
    from proofs.lp_certificates import form_value

    G = edge_graph(A)
    lp, keys = _edge_lp(A, G, _FAMILIES, [{e: Fraction(1)} for e in G.labels])
    if not lp.optimal or lp.value is None:
        return Outcome(None, {**info, "undecided": f"exact LP certification failed: {lp.basis.reason}"})
    frac = sorted({q(v) for v in lp.x.values() if v.denominator != 1})
    info = {**info, "lp_value_exact": float(lp.value)}
    if not frac:
        return Outcome(True, {**info, "note": "the exact optimum with all cuts is integral"})
    try:
        tris = independent_sets(G, G.M, limit=EDGE_CERTIFICATE_MAX_TRIANGULATIONS)
    except InvalidConfiguration:
        return Outcome(None, {**info, "undecided": "too many triangulations to compare with"})
    weights = [
        form_value({G.labels[j]: Fraction(1) for j in range(len(G.labels)) if m >> j & 1}, A) for m in tris
    ]
    if not all((lp.value - w).sign() < 0 for w in weights):
        return Outcome(
            None, {**info, "undecided": "fractional optimum, but a triangulation attains the LP value"}
        )
    witness = {
        "edges": [list(e) for e in G.labels],
        "lp": lp.witness(lambda i: keys[i], lambda j: list(G.labels[j])),
        "n_triangulations": len(tris),
    }
    numbers = {
        "lp_value": float(lp.value),
        "min_triangulation_weight": min(float(w) for w in weights),
        "fractional_values": frac,
    }
    cert = make_certificate("search:edge-cuts-integral", "refuted", config_from(A), witness, numbers)
    return Outcome(False, {**info, "fractional_values": frac}, cert)


# TI §2: "We assume that A is a configuration in general position (no d + 1 points lie on the
# same hyperplane)" -- the claims on TI's formulations assume it, so a degenerate
# configuration is skipped and shrinking never produces one (issue #14: p2-integral shrank
# to three collinear points)
register(
    "conjecture-1",
    conjecture_1,
    "TI-conj1",
    general_position=True,
    description=conjecture_1.__doc__ or "",
    extra_points=2,
)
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
register(
    "p2-integral",
    p2_integral,
    "TI-pentagon",
    general_position=True,
    description=p2_integral.__doc__ or "",
    extra_points=2,
)
register(
    "p2-fine-integral",
    p2_fine_integral,
    "TI-pentagon",
    general_position=True,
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
