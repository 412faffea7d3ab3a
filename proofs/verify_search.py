"""Verifier functions for counterexamples found by ``tripoly search``."""

from __future__ import annotations

from typing import Any

from proofs import exact as X  # noqa: N812
from proofs.certificate import points_of, vector_from
from proofs.verifier import require, verifies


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


verifies("search:p2-integral")(_fractional_vertex)
verifies("search:p2-fine-integral")(_fractional_vertex)
