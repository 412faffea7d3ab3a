"""Verifier functions for counterexamples found by ``tripoly search``."""

from __future__ import annotations

from typing import Any

from proofs import exact as X  # noqa: N812
from proofs.certificate import points_of, vector_from
from proofs.verifier import note_all, require, verifies
from proofs.verify_lp import Lengths


def _fractional_vertex(cert: dict[str, Any]) -> str:
    P = points_of(cert["configuration"])
    w = cert["witness"]
    S = X.d_simplices(P)
    if w.get("fine"):
        S = [s for s in S if X.is_empty(P, s)]
    x = vector_from(w["vertex"], "vertex")
    require(set(x) <= set(S), "the vertex uses a simplex that is not a variable of P2")
    rows = X.p2_rows(P, S)
    require(all(X.satisfied(r, x) for r in rows), "the point violates Formulation 2")
    require(X.is_vertex(rows, x, S), "the point is not a vertex of P2 (tight rows have rank < #variables)")
    frac = [s for s, v in x.items() if v.denominator != 1]
    require(bool(frac), "the vertex is integral")
    return f"fractional vertex of P2{' (fine)' if w.get('fine') else ''}: {len(frac)} fractional coordinates, rank checked"


verifies("search:p2-integral", proves="refuted")(_fractional_vertex)
verifies("search:p2-fine-integral", proves="refuted")(_fractional_vertex)


def verify_lp_fractional(cert: dict[str, Any]) -> str:
    """Witness: ``lp`` {``x``, ``duals``} of the (1.2) LP over all empty triangles.

    The LP is recomputed from the points (:class:`proofs.verify_lp.TriangleLP`: empty
    triangles, edge rows, YY costs); :func:`proofs.verify_lp.check_triangle_lp` checks ``x``
    against every row, optimality by the duals and, with strictly positive reduced costs off
    the support and independent support columns, that ``x`` is the *only* optimum.  A
    fractional unique optimum means the LP has no integral optimum.
    """
    from proofs.verify_lp import TriangleLP, check_triangle_lp, form_str

    P = points_of(cert["configuration"])
    T = TriangleLP(P)
    value, support = check_triangle_lp(
        T, T.empty_triangles(), T.hull_edges, T.hull, cert["witness"]["lp"], True, "lp"
    )
    frac = sorted(
        {str(v) for _, v in cert["witness"]["lp"]["x"] if X.parse_rational(v, "x").denominator != 1}
    )
    require(bool(frac), "the LP optimum is integral")
    lo, hi = Lengths(P).form_interval(value)
    note_all("", {"lp_value": float((lo + hi) / 2), "lp_values": frac, "lp_support": len(support)})
    return (
        f"unique fractional optimum of the (1.2) LP (values {', '.join(frac)}, support {len(support)}), "
        f"value {form_str(value, Lengths(P))}: no integral optimum"
    )


def verify_edge_cuts(cert: dict[str, Any]) -> str:
    """Witness: ``edges``, ``lp`` {``x``, ``duals``}, ``n_triangulations``.

    As for ``KITT-ellipse`` (:func:`proofs.verify_kitt_lp.verify_ellipse`) without the
    ellipse: ``x`` lies in ``P_rel ∩ {sum x = M}`` with *every* clique, odd-cycle and convex
    polygon cut; each dual row is a valid member of its family and the duals prove ``x``
    optimal for the lengths; ``x`` is fractional and its value lies strictly below the
    weight of every triangulation (recomputed), so no integral optimum exists.
    """
    from proofs.verify_kitt_lp import check_cut_lp_below_triangulations
    from proofs.verify_lp import form_str

    P = points_of(cert["configuration"])
    value, frac, n_tris, L = check_cut_lp_below_triangulations(P, cert["witness"])
    lo, hi = L.form_interval(value)
    note_all("", {"lp_value": float((lo + hi) / 2), "fractional_values": list(frac)})
    return (
        f"fractional optimum (values {', '.join(frac)}) of the LP with all cuts, value {form_str(value, L)}, "
        f"strictly below all {n_tris} triangulations"
    )


verifies("search:lp-integral-mwt", proves="refuted")(verify_lp_fractional)
verifies("search:heuristics-imply-lp-integral", proves="refuted")(verify_lp_fractional)
verifies("search:edge-cuts-integral", proves="refuted")(verify_edge_cuts)


@verifies("search:p2-strictly-in-p0", proves="refuted")
def verify_p2_outside_p0(cert: dict[str, Any]) -> str:
    """Witness: ``point``, a point claimed to lie in P2 but not in P0 (TI Prop. 3 says
    ``P2 ⊆ P0``).  Both row sets are recomputed from the points (:func:`proofs.exact.p2_rows`,
    :func:`proofs.exact.p0_rows`): the point satisfies every row of P2 and violates one of P0."""
    P = points_of(cert["configuration"])
    S = X.d_simplices(P)
    x = vector_from(cert["witness"]["point"], "point")
    require(set(x) <= set(S), "the point uses a simplex that is not a variable")
    require(all(X.satisfied(r, x) for r in X.p2_rows(P, S)), "the point violates Formulation 2")
    bad = [r for r in X.p0_rows(P, S) if not X.satisfied(r, x)]
    require(bool(bad), "the point satisfies every row of Formulation 0")
    return f"a point of P2 violating {len(bad)} rows of P0"
