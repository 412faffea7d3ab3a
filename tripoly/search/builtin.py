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
