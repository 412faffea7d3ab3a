"""Regression tests of issue #15: the defects found by tampering with the certificates."""

from __future__ import annotations

import copy
import json
import time
from fractions import Fraction
from pathlib import Path

import pytest
from certs import moved, rejection, result, roundtrip

from geometry.configuration import to_fraction
from geometry.errors import InvalidConfiguration, MalformedCertificate
from proofs.certificate import parse_certificate
from proofs.verifier import check
from tripoly import cli


def test_a_relabelled_verdict_is_rejected_naming_both() -> None:
    pent = roundtrip(result("TI-pentagon").certificate)
    prop2 = roundtrip(result("TI-prop2").certificate)
    for cert, new in (
        (pent, "refuted"),
        (pent, "holds-on-instances"),
        (prop2, "verified"),
        (prop2, "refuted"),
    ):
        bad = {**cert, "verdict": new}
        why = rejection(bad)
        assert why is not None and repr(new) in why and repr(cert["verdict"]) in why


def test_negative_index_does_not_alias() -> None:
    """TI-lemma1 with T2 = T1 but point 0 written as -5 (6 points in the plane: -5 wraps to 1
    in Python) was accepted as two disjoint triangulations."""
    cert = roundtrip(result("TI-lemma1").certificate)
    bad = copy.deepcopy(cert)
    w = bad["witness"]["instances"][0]
    n = len(bad["configurations"][0]["points"])
    w["T2"] = [[i - n if i == 0 else i for i in s] for s in w["T1"]]
    why = rejection(bad)
    assert why is not None and "out of range" in why
    bad["witness"]["instances"][0]["T2"] = [sorted(s, reverse=True) for s in w["T1"]]
    assert "strictly increasing" in (rejection(bad) or "")


def test_pentagon_half_point_is_computed_not_read() -> None:
    cert = roundtrip(result("TI-pentagon").certificate)
    bad = copy.deepcopy(cert)
    hp = bad["witness"]["half_point"]
    hp[0][1], hp[1][1] = "1/4", "3/4"
    bad["witness"]["is_vertex"] = False
    assert "half point" in (rejection(bad) or "")
    bad = copy.deepcopy(cert)
    bad["witness"]["is_vertex"] = False
    assert rejection(bad)


def test_pentagon_checks_the_order_type() -> None:
    cert = roundtrip(result("TI-pentagon").certificate)
    # the center moved outside the inner pentagon, digest recomputed
    c = copy.deepcopy(cert)
    c["configuration"]["points"][0] = ["9", "0"]
    from proofs.certificate import config_entry

    c["configuration"] = config_entry(c["configuration"]["points"], "pentagon-center")
    assert rejection(c)
    assert rejection(moved(cert, point=0, near=(1, 2, 3)))


def test_deep_nesting_is_malformed_fast(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    f = tmp_path / "deep.json"
    f.write_text("[" * 100_000 + "]" * 100_000)
    t = time.perf_counter()
    assert cli.main(["verify", str(f)]) == 2
    assert time.perf_counter() - t < 5
    err = capsys.readouterr().err
    assert "nested deeper" in err and len(err.strip().splitlines()) == 1


def test_exponent_notation_is_refused_instantly() -> None:
    cert = roundtrip(result("TI-pentagon").certificate)
    cert["configuration"]["points"][0][0] = "1e100000"
    t = time.perf_counter()
    with pytest.raises(MalformedCertificate, match="not an integer or a rational"):
        check(parse_certificate(json.dumps(cert)))
    for bad in ("1e5", "0.5", "2/4", "1/1", "-0", " 1", "1_0", "٣", "+1", "1/-2", "9" * 1001):
        cert["configuration"]["points"][0][0] = bad
        with pytest.raises(MalformedCertificate):
            check(parse_certificate(json.dumps(cert)))
    assert time.perf_counter() - t < 2


def test_numbers_are_recomputed_or_listed_unchecked(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    cert = roundtrip(result("TI-pentagon").certificate)
    r = check(cert)
    assert {"triangles", "triangulations", "fine_triangulations", "half_point_is_vertex"} <= set(
        r.numbers_checked
    )
    assert {"p2_vertices", "p2_integral_vertices"} <= set(r.numbers_checked) and not r.numbers_unchecked
    bad = copy.deepcopy(cert)
    bad["numbers"]["triangulations"] = 17
    assert "numbers.triangulations" in (rejection(bad) or "")
    bad = copy.deepcopy(cert)
    bad["numbers"]["half_point_is_vertex"] = False
    assert rejection(bad)
    bad = copy.deepcopy(cert)
    bad["numbers"]["p2_vertices"] = 16  # 17 by the verifier's own vertex enumeration
    assert "numbers.p2_vertices" in (rejection(bad) or "")
    ycert = copy.deepcopy(cert)
    ycert["numbers"]["note"] = "made by hand"  # an entry nothing recomputes: listed as unchecked
    assert check(ycert).numbers_unchecked == ["note"]
    f = tmp_path / "p.json"
    f.write_text(json.dumps(cert))
    assert cli.main(["verify", str(f), "--json"]) == 0
    out = capsys.readouterr().out
    assert out.count("\n") == 1
    (got,) = json.loads(out)
    assert got["verdict"] == "verified" and got["numbers"]["unchecked"] == []
    assert "p2_vertices" in got["numbers"]["checked"]
    assert "witness.half_point" in got["witness"]["checked"]


def test_unread_witness_parts_are_refused() -> None:
    cert = roundtrip(result("TI-pentagon").certificate)
    cert["witness"]["extra"] = "1/2"
    with pytest.raises(MalformedCertificate, match=r"witness\.extra"):
        check(cert)


def test_configuration_numbers_do_not_hang() -> None:
    t = time.perf_counter()
    for bad in ("1e100000", "1/" + "7" * 20_000, "9" * 20_000 + ".5"):
        with pytest.raises(InvalidConfiguration):
            to_fraction(bad, "x")
    assert time.perf_counter() - t < 1
    assert to_fraction("0.25") == Fraction(1, 4) and to_fraction("1e-3") == Fraction(1, 1000)


def test_configuration_file_with_huge_integer(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    f = tmp_path / "c.json"
    f.write_text('{"points": [[' + "9" * 20_000 + ", 0], [1, 0], [0, 1]]}")
    assert cli.main(["info", str(f)]) == 2
    assert "digits" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("[" + ",".join(["0"] * 1_000_001) + "]", "entries"),
        ('["' + "a" * 100_001 + '"]', "characters"),
        ("[" + "9" * 1001 + "]", "digits"),
        ("[1e999999]", "overflows"),
        ("[0." + "1" * 50 + "]", "float literal"),
        ("[NaN]", "not a number"),
        ('{"a": [1, 2}', "not JSON"),
        (b"\xff\xfe", "UTF-8"),
    ],
)
def test_load_json_limits(text: str | bytes, message: str) -> None:
    from proofs.strict import load_json

    t = time.perf_counter()
    with pytest.raises(MalformedCertificate, match=message):
        load_json(text, "f")
    assert time.perf_counter() - t < 5


def test_file_size_limit(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import proofs.certificate as cmod

    f = tmp_path / "big.json"
    f.write_text(json.dumps(roundtrip(result("TI-pentagon").certificate)))
    monkeypatch.setattr(cmod, "MAX_BYTES", 100)
    with pytest.raises(MalformedCertificate, match="more than the limit"):
        cmod.read_certificate(f)


def test_a_named_instance_is_tied_to_its_name(tmp_path: Path) -> None:
    """A certificate about ``random:7:seed=2:bound=1000`` whose points were moved (digest
    recomputed) is rejected: the name is a reproducible spec and is regenerated (#15 item 3);
    the untouched certificate verifies."""
    from geometry.errors import CertificateRejected
    from proofs.verifier import verify

    cert_file = tmp_path / "c.json"
    rc = cli.main(["check", "p2-in-p0", "random:7:seed=2:bound=1000", "--certificate", str(cert_file)])
    assert rc == 0
    cert = json.loads(cert_file.read_text())
    assert cert["configurations"][0]["name"] == "random:7:seed=2:bound=1000"
    verify(cert)
    bad = moved(cert, point=0, near=(1, 2, 3))
    with pytest.raises(CertificateRejected, match="does not carry the points of that named configuration"):
        verify(bad)


def test_star_polygon_instances_are_tied_to_their_names() -> None:
    """YY-polygon's simple polygons are ``star-polygon:N:seed=S`` specs (geometry.named), so a
    certificate block with a moved or deleted point no longer passes as that instance."""
    from geometry.errors import CertificateRejected
    from geometry.named import by_name, star_polygon
    from proofs.certificate import config_from
    from proofs.verifier import _check_named_instances

    A = star_polygon(9, seed=4)
    assert by_name(A.name) == A
    block = config_from(A)
    _check_named_instances({"configuration": block}, "YY-polygon")
    moved_block = json.loads(json.dumps(block))
    moved_block["points"][3] = [str(int(moved_block["points"][3][0]) + 1), moved_block["points"][3][1]]
    with pytest.raises(CertificateRejected, match=r"point 3 differs"):
        _check_named_instances({"configuration": moved_block}, "YY-polygon")
    short = json.loads(json.dumps(block))
    del short["points"][-1]
    with pytest.raises(CertificateRejected, match="has 9 points"):
        _check_named_instances({"configuration": short}, "YY-polygon")
