"""KITT-pind-facets: the facet orbits of P_ind of the convex 6- and 7-gon (issue #11), their
certificate and its independent verifier; tampering is rejected."""

from __future__ import annotations

import copy

import pytest
from certs import result, roundtrip

from geometry.errors import CertificateRejected, MalformedCertificate
from proofs.verifier import check


def test_claim_numbers() -> None:
    r = result("KITT-pind-facets")
    assert r.verdict == "verified"
    n6, n7 = r.numbers["n6"], r.numbers["n7"]
    assert (n6["facets"], n6["orbits"], n6["group_order"]) == (35, 8, 12)
    assert (n7["facets"], n7["orbits"], n7["group_order"]) == (283, 34, 14)
    assert n6["families"] == {"bound": 9, "clique": 1, "convex-polygon": 1, "crossing": 12, "odd-cycle": 12}
    # the 7-gon: 176 facets in 19 orbits come from no cut family of KITT (the missing cuts)
    assert (n7["families"]["new"], n7["new_orbits"]) == (176, 19)
    assert n6["equals_cddlib"] and n7["equals_cddlib"]


def test_certificate_verifies_and_every_number_is_checked() -> None:
    rep = check(roundtrip(result("KITT-pind-facets").certificate))
    assert rep.verdict == "verified"
    assert "35 facets in 8 orbits (complete)" in rep.summary
    assert rep.witness_unchecked == []
    assert [p for p in rep.numbers_unchecked if "equals_cddlib" not in p] == []


def _tampered(change: str) -> dict:
    c = copy.deepcopy(roundtrip(result("KITT-pind-facets").certificate))
    inst6, inst7 = c["witness"]["instances"]
    if change == "family":
        o = next(o for o in inst7["orbits"] if o["family"] == "new")
        o["family"] = "clique"
    elif change == "size":
        inst7["orbits"][-1]["size"] += 1
    elif change == "drop":
        del inst6["orbits"][-1]
    elif change == "duplicate":
        inst7["orbits"].append(inst7["orbits"][-1])
    elif change == "invalid":
        o = next(o for o in inst7["orbits"] if o["rhs"] != "0")
        o["rhs"] = str(int(o["rhs"]) - 1)
    elif change == "not-facet":  # x_e <= 1 is valid but no facet
        inst7["orbits"].append({"coeffs": ["1"] + ["0"] * 13, "rhs": "1", "size": 7, "family": "bound"})
    return c


@pytest.mark.parametrize("change", ["family", "size", "drop", "duplicate", "invalid", "not-facet"])
def test_tampering_is_rejected(change: str) -> None:
    with pytest.raises((CertificateRejected, MalformedCertificate)):
        check(_tampered(change))
