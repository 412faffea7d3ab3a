"""Counterexamples of the optimization claims carry exact certificates that the independent
checker (:mod:`proofs.verify_search`) re-verifies from the points alone."""

from __future__ import annotations

import copy

import pytest
from certs import moved, rejection, roundtrip
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

import tripoly.search.builtin as builtin
from geometry.configuration import PointConfiguration
from geometry.generators import generate
from geometry.named import ellipse_points, polygon_center
from proofs.claims_kitt_lp import ELLIPSE_RATIO, ELLIPSE_T
from proofs.verifier import verify
from tripoly.search.claims import get_claim


def test_lp_integral_mwt_counterexample_13gon_center() -> None:
    """Kirsanov's 13-gon + center (YY §5): the (1.2) LP's only optimum is half-integral."""
    out = get_claim("lp-integral-mwt").evaluate(polygon_center(13))
    assert out.holds is False
    assert out.info["fractional_values"] == ["1/2"]
    cert = roundtrip(out.certificate)
    assert cert["claim"] == "search:lp-integral-mwt" and cert["verdict"] == "refuted"
    assert cert["numbers"]["lp_support"] == 26
    assert 18.7636 < cert["numbers"]["lp_value"] < 18.7637
    assert "unique fractional optimum" in verify(cert)
    # a moved point changes the empty triangles and the rows: rejected
    assert rejection(moved(cert, point=1, near=(0, 4, 9)))
    # an integral x is not what the certificate claims
    bad = copy.deepcopy(cert)
    bad["witness"]["lp"]["x"][0][1] = "1"
    assert rejection(bad)


def test_heuristics_claim_shares_the_lp_certificate() -> None:
    out = builtin._lp_counterexample(polygon_center(13), "heuristics-imply-lp-integral", {})
    assert out.holds is False
    cert = roundtrip(out.certificate)
    assert cert["claim"] == "search:heuristics-imply-lp-integral"
    assert "no integral optimum" in verify(cert)


def test_edge_cuts_counterexample_kitt_ellipse() -> None:
    """KITT Fig. 4's ellipse instance: the LP with every clique, odd-cycle and convex polygon
    cut has a fractional optimum (1/3, 2/3) strictly below all 132 triangulations."""
    A = ellipse_points(list(ELLIPSE_T), ELLIPSE_RATIO)
    out = get_claim("edge-cuts-integral").evaluate(A)
    assert out.holds is False
    assert out.info["fractional_values"] == ["1/3", "2/3"]
    cert = roundtrip(out.certificate)
    assert cert["witness"]["n_triangulations"] == 132
    assert cert["numbers"]["lp_value"] < cert["numbers"]["min_triangulation_weight"]
    assert "strictly below all 132 triangulations" in verify(cert)
    assert rejection(moved(cert, point=2, near=(0, 4, 6)))
    bad = copy.deepcopy(cert)
    bad["witness"]["n_triangulations"] = 131
    assert rejection(bad)


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_optimization_claims_hold_on_random_sets(seed: int) -> None:
    """Uniform random sets: the LPs are integral (the common case the papers report)."""
    A = generate("uniform", 8, 2, seed)
    assert get_claim("edge-cuts-integral").evaluate(A).holds is True
    B = generate("uniform", 14, 2, seed)
    assert get_claim("lp-integral-mwt").evaluate(B).holds is True


def test_exact_edge_path_agrees_with_the_cutting_plane_loop() -> None:
    """The exact decision (every cut, certified) agrees with the float loop's verdict."""
    for seed in range(4):
        A = generate("uniform", 7, 2, seed)
        loop = get_claim("edge-cuts-integral").evaluate(A)
        exact = builtin._edge_counterexample(A, {})
        assert exact.holds is loop.holds is True


def test_p2_outside_p0_verifier_rejects_points_of_p0() -> None:
    """TI Prop. 3 has no counterexample; a forged one (a vertex of P2, which lies in P0) is
    rejected by the checker, which recomputes both row sets."""
    from polytopes.builders import P2
    from proofs.certificate import config_from, make_certificate

    A = PointConfiguration([[0, 0], [4, 0], [4, 4], [0, 4], [1, 2], [3, 2]])
    assert get_claim("p2-strictly-in-p0").evaluate(A).holds is True
    P = P2(A)
    v = P.vertices[0]
    cert = make_certificate(
        "search:p2-strictly-in-p0", "refuted", config_from(A), {"point": builtin._sparse(P.labels, v)}
    )
    why = rejection(roundtrip(cert))
    assert why is not None and "satisfies every row of Formulation 0" in why


def test_p0_equals_p1_falls_back_to_exact_lps(monkeypatch: pytest.MonkeyPatch) -> None:
    """When the combinatorial proof does not close, exact LPs decide (and find P0 = P1)."""
    import polytopes.compare as compare

    real = compare.p0_lifts_into_p1prime

    def failing(A: PointConfiguration, fine: bool = False) -> compare.Prop2Check:
        r = real(A, fine)
        return compare.Prop2Check(False, ("forced failure",), r.n_checked, r.how)

    monkeypatch.setattr(compare, "p0_lifts_into_p1prime", failing)
    A = PointConfiguration([[0, 0], [3, 0], [0, 3], [1, 1], [3, 2]])
    out = get_claim("p0-equals-p1").evaluate(A)
    assert out.holds is True and out.info["how"] == "exact LPs"
    assert out.info["p0_in_p1"] and out.info["p1_in_p0"]


def test_p0_within_p1_by_lp_solves_every_pair() -> None:
    """The LP route to P0 ⊆ P1 (max-lift checked by LPs over P0), with an LP for every
    pair of d-simplices over a Formulation 1 intersection row, agrees with TI Prop. 2."""
    from polytopes.compare import p0_within_p1_by_lp

    A = PointConfiguration([[0, 0], [3, 0], [0, 3], [1, 1], [3, 2]])
    r = p0_within_p1_by_lp(A, use_rows=False)
    assert r.contained and r.n_lps > 10 and r.n_linear == 0
    r2 = p0_within_p1_by_lp(A)
    assert r2.contained and r2.n_lps == 0 and r2.n_linear == r.n_lps


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    st.integers(2, 3).flatmap(
        lambda d: st.lists(st.tuples(*[st.integers(0, 30)] * d), min_size=d + 2, max_size=d + 3, unique=True)
    ),
    st.booleans(),
)
def test_p0_within_p1_by_lp_on_random_configurations(pts: list[tuple[int, ...]], fine: bool) -> None:
    """TI Prop. 2 (P0 ⊆ P1) by the LP route with an LP for every pair, d = 2 and 3."""
    from polytopes.compare import p0_within_p1_by_lp

    A = PointConfiguration(pts)
    assume(A.is_full_dimensional and A.in_general_position)
    r = p0_within_p1_by_lp(A, fine, use_rows=False)
    assert r.contained and r.n_linear == 0  # n_lps may be 0: no intersecting pairs
