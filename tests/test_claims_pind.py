"""KITT-pind-facets: the facet orbits of P_ind of the convex 6-, 7- and 8-gon (issue #11),
their certificate and its independent verifier; tampering is rejected."""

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
    # the 8-gon from the stored enumeration: 19,349 facets in 1,297 orbits, 1,268 of them new
    n8 = r.numbers["n8"]
    assert (n8["facets"], n8["orbits"], n8["group_order"], n8["new_orbits"]) == (19349, 1297, 16, 1268)
    assert n8["families"]["bound"] == 20 and n8["families"]["new"] == 19079
    assert n8["reserve_safe"] == "the bad points lie on one reserved facet"
    assert r.numbers["sizes"] == [6, 7, 8]


def test_certificate_verifies_and_every_number_is_checked() -> None:
    rep = check(roundtrip(result("KITT-pind-facets").certificate))
    assert rep.verdict == "verified"
    assert "35 facets in 8 orbits (complete)" in rep.summary
    assert "8-gon 19349 facets in 1297 orbits" in rep.summary
    assert rep.witness_unchecked == []
    # only the main path's completeness evidence (cddlib, the reserve rule) is not recomputed
    assert sorted(rep.numbers_unchecked) == ["n6.equals_cddlib", "n7.equals_cddlib", "n8.reserve_safe"]


def _tampered(change: str) -> dict:
    c = copy.deepcopy(roundtrip(result("KITT-pind-facets").certificate))
    inst6, inst7, inst8 = c["witness"]["instances"]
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
    elif change.startswith("8-"):
        o = next(o for o in inst8["orbits"] if o["family"] == "new")
        k = next(j for j, x in enumerate(o["coeffs"]) if x != "0")
        if change == "8-coefficient":  # raised: some dissection violates the row
            o["coeffs"][k] = str(int(o["coeffs"][k]) + 1)
        elif change == "8-size":
            o["size"] -= 1
        elif change == "8-tight":  # lowered: still valid, but the dissections through k drop out
            o["coeffs"][k] = str(int(o["coeffs"][k]) - 1)
    return c


@pytest.mark.parametrize("change", ["family", "size", "drop", "duplicate", "invalid", "not-facet"])
def test_tampering_is_rejected(change: str) -> None:
    with pytest.raises((CertificateRejected, MalformedCertificate)):
        check(_tampered(change))


@pytest.mark.parametrize(
    ("change", "why"),
    [
        ("8-coefficient", "violated by a dissection"),
        ("8-size", "facets, not"),
        ("8-tight", "affinely independent tight dissections"),
    ],
)
def test_tampering_with_the_8gon_is_rejected(change: str, why: str) -> None:
    with pytest.raises(CertificateRejected, match=why):
        check(_tampered(change))


def test_the_stored_8gon_must_be_the_8gon(tmp_path, monkeypatch) -> None:
    """The claim re-checks the stored enumeration on the main path: a changed family is refused."""
    import json

    import proofs.claims_pind as cp

    cert = json.loads(cp.STORED[8].read_text())
    o = next(o for o in cert["witness"]["instances"][0]["orbits"] if o["family"] == "new")
    o["family"] = "odd-cycle"
    bad = tmp_path / "pind8.json"
    bad.write_text(json.dumps(cert))
    monkeypatch.setitem(cp.STORED, 8, bad)
    with pytest.raises(MalformedCertificate, match="orbit"):
        cp.stored_pind_facet_orbits(8)
