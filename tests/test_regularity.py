"""Regularity with certificates (geometry.regularity, proofs.verify_regularity), against TOPCOM."""

from __future__ import annotations

import copy
import json
import subprocess

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from topcom import available, homogeneous, run

from geometry.configuration import PointConfiguration
from geometry.enumeration import triangulations
from geometry.errors import CertificateRejected, InvalidConfiguration, MalformedCertificate
from geometry.named import by_name, mother, random_uniform
from geometry.regularity import (
    RegularityTester,
    dependence,
    folding_rows,
    regular_triangulation,
    regularity,
)
from geometry.triangulation import Triangulation
from proofs.verifier import verify
from proofs.verify_regularity import regularity_certificate
from tripoly.cli import main

NONREGULAR_MOTHER = [[0, 1, 4], [0, 2, 3], [0, 3, 4], [1, 2, 5], [1, 4, 5], [2, 3, 5], [3, 4, 5]]


def topcom_regular_flags(A: PointConfiguration, tris: list[Triangulation]) -> list[bool]:
    """TOPCOM's ``checkregularity`` verdict for each triangulation, in order."""
    if not available("topcom-checkregularity"):
        pytest.skip("topcom-checkregularity is not installed")
    text = homogeneous(A) + "[]\n"
    for T in tris:
        text += "{" + ",".join("{" + ",".join(map(str, s)) + "}" for s in T.sorted_simplices()) + "}\n"
    out = subprocess.run(
        ["topcom-checkregularity"], input=text, capture_output=True, text=True, timeout=600, check=True
    ).stdout
    flags = [ln.endswith("is regular.") for ln in out.splitlines() if ln.endswith("regular.")]
    assert len(flags) == len(tris), out[-500:]
    return flags


def topcom_n_regular(A: PointConfiguration) -> int:
    if not available("topcom-points2ntriangs"):
        pytest.skip("topcom-points2ntriangs is not installed")
    out = subprocess.run(
        ["topcom-points2ntriangs", "--regular"],
        input=homogeneous(A),
        capture_output=True,
        text=True,
        timeout=600,
        check=True,
    ).stdout
    return int([ln for ln in out.split() if ln.strip().isdigit()][-1])


# ---------------------------------------------------------------------- the mother of all examples
def test_mother_18_triangulations_16_regular() -> None:
    A = mother()
    results = [regularity(T) for T in triangulations(A)]
    assert len(results) == 18
    assert sum(r.regular for r in results) == 16
    bad = [r for r in results if not r.regular]
    assert all(r.farkas and all(y > 0 for _, _, y in r.farkas) for r in bad)


def test_mother_nonregular_is_the_twisted_one() -> None:
    A = mother()
    T = Triangulation(A, NONREGULAR_MOTHER)
    r = regularity(T)
    assert not r.regular and r.heights is None
    # the Farkas combination sums to zero exactly
    total = [0] * A.n
    assert r.farkas is not None
    for s, x, y in r.farkas:
        for i, c in dependence(A, s, x).items():
            total[i] += y * c
    assert total == [0] * A.n


def test_mother_against_topcom() -> None:
    A = mother()
    tris = list(triangulations(A))
    test = RegularityTester(A)
    assert [test(T).regular for T in tris] == topcom_regular_flags(A, tris)
    assert topcom_n_regular(A) == 16


def test_heights_induce_the_triangulation() -> None:
    A = mother()
    for T in triangulations(A):
        r = regularity(T)
        if r.regular:
            assert r.heights is not None and min(r.heights) == 0
            assert regular_triangulation(A, r.heights) == T


def test_dependence_is_an_affine_dependence() -> None:
    A = by_name("cube")
    dep = dependence(A, (0, 1, 2, 4), 7)
    assert dep[7] > 0
    for c in range(A.d):
        assert sum(v * A.points[i][c] for i, v in dep.items()) == 0
    assert sum(dep.values()) == 0


def test_unused_points_get_rows() -> None:
    A = mother()
    T = Triangulation(A, [[0, 1, 2]])
    rows = folding_rows(T)
    assert sorted(r.point for r in rows) == [3, 4, 5]
    assert regularity(T).regular


def test_not_a_triangulation_is_refused() -> None:
    A = mother()
    with pytest.raises(InvalidConfiguration, match="not a triangulation"):
        regularity(Triangulation(A, [[0, 1, 2], [0, 1, 3]]))


# ---------------------------------------------------------------------- TOPCOM on random configurations
CONFIGS_2D = [
    "random:7:seed=1",
    "random:7:seed=5:bound=4:gp=0",  # degenerate: small integer box
    "grid:2x4",
    "pentagon-center",
]
CONFIGS_3D = [
    "random:6:d=3:seed=2",
    "random:8:d=3:seed=1",
    "random:7:d=3:seed=4:bound=3:gp=0",
    "cube",
    "simplex-product:2:1",
]


@pytest.mark.parametrize("spec", CONFIGS_2D + CONFIGS_3D)
def test_against_topcom_checkregularity(spec: str) -> None:
    A = by_name(spec)
    tris = list(triangulations(A))
    test = RegularityTester(A)
    ours = [test(T).regular for T in tris]
    assert ours == topcom_regular_flags(A, tris)
    assert sum(ours) == topcom_n_regular(A)


@pytest.mark.slow
@pytest.mark.parametrize("seed", range(6))
def test_against_topcom_random_slow(seed: int) -> None:
    for A in (random_uniform(8, 2, seed, 6, False), random_uniform(7, 3, seed, 4, False)):
        if not A.is_full_dimensional:
            continue
        tris = list(triangulations(A))
        test = RegularityTester(A)
        assert [test(T).regular for T in tris] == topcom_regular_flags(A, tris)


def test_nonregular_in_3d_found_and_certified() -> None:
    # a degenerate 3D configuration (8 points in {0..3}^3) with one non-regular triangulation
    A = by_name("random:8:d=3:seed=3:bound=4:gp=0")
    tris = list(triangulations(A))
    test = RegularityTester(A)
    flags = [test(T).regular for T in tris]
    assert (len(tris), sum(flags)) == (124, 123)
    assert flags == topcom_regular_flags(A, tris)
    for T, ok in zip(tris, flags, strict=True):
        if not ok:
            assert verify(regularity_certificate(T)).startswith("non-regular")


NESTED: dict[str, list[tuple[int, ...]]] = {
    # an outer simplex with 3-4 interior points: non-regular triangulations in 2D and 3D
    "2d": [(0, 0), (30, 0), (0, 30), (10, 2), (8, 5), (1, 1), (3, 11)],
    "2d-6": [(0, 0), (30, 0), (0, 30), (11, 7), (7, 12), (2, 2)],
    "3d": [(0, 0, 0), (30, 0, 0), (0, 30, 0), (0, 0, 30), (6, 3, 7), (11, 1, 2), (9, 2, 6)],
    "3d-8": [(0, 0, 0), (30, 0, 0), (0, 30, 0), (0, 0, 30), (4, 10, 9), (3, 6, 10), (2, 10, 1), (8, 5, 9)],
}


@pytest.mark.parametrize(
    ("key", "expected"),
    [
        ("2d", (75, 6)),
        ("2d-6", (18, 1)),
        ("3d", (28, 1)),
        pytest.param("3d-8", (195, 6), marks=pytest.mark.slow),
    ],
)
def test_nested_simplices_against_topcom_with_certificates(key: str, expected: tuple[int, int]) -> None:
    A = PointConfiguration(NESTED[key])
    tris = list(triangulations(A))
    test = RegularityTester(A)
    flags = [test(T).regular for T in tris]
    assert (len(tris), flags.count(False)) == expected
    assert flags == topcom_regular_flags(A, tris)
    # every verdict is certified; the multipliers refer to primitive dependences (rows with
    # different gcds: a verifier using unnormalized Cramer vectors would reject these)
    for k, (T, ok) in enumerate(zip(tris, flags, strict=True)):
        if not ok or k < 3:
            verify(regularity_certificate(T, check=False))


# ---------------------------------------------------------------------- certificates
def _certs() -> tuple[dict, dict]:
    A = mother()
    fine_regular = next(T for T in triangulations(A, fine=True) if regularity(T).regular)
    good = regularity_certificate(fine_regular)
    bad = regularity_certificate(Triangulation(A, NONREGULAR_MOTHER))
    return good, bad


def test_certificates_verify() -> None:
    good, bad = _certs()
    assert good["verdict"] == "verified" and bad["verdict"] == "refuted"
    assert verify(good).startswith("regular triangulation")
    assert verify(bad).startswith("non-regular triangulation")


def test_tampered_certificates_are_rejected() -> None:
    good, bad = _certs()
    c = copy.deepcopy(good)
    c["witness"]["heights"][3] = "-5"
    with pytest.raises(CertificateRejected, match="not strictly above"):
        verify(c)
    c = copy.deepcopy(good)
    c["verdict"] = "refuted"
    with pytest.raises(
        CertificateRejected, match="states the verdict 'refuted', but its witness proves 'verified'"
    ):
        verify(c)
    c = copy.deepcopy(good)
    c["witness"]["triangulation"] = c["witness"]["triangulation"][:-1]
    with pytest.raises(CertificateRejected):
        verify(c)
    c = copy.deepcopy(bad)
    c["witness"]["farkas"][0][2] = "2"
    with pytest.raises(CertificateRejected, match="not zero"):
        verify(c)
    c = copy.deepcopy(bad)
    c["witness"]["farkas"][0][2] = "-1"
    with pytest.raises(CertificateRejected, match="not positive"):
        verify(c)
    c = copy.deepcopy(bad)
    c["witness"]["farkas"][0][1] = c["witness"]["farkas"][0][0][0]
    with pytest.raises(CertificateRejected, match="is a vertex"):
        verify(c)
    c = copy.deepcopy(bad)
    c["verdict"] = "verified"
    with pytest.raises(
        CertificateRejected, match="states the verdict 'verified', but its witness proves 'refuted'"
    ):
        verify(c)


def test_malformed_certificates() -> None:
    good, bad = _certs()
    c = copy.deepcopy(good)
    c["witness"]["triangulation"][0] = [0, 1, 99]
    with pytest.raises(MalformedCertificate, match=r"not in 0\.\.5"):
        verify(c)
    c = copy.deepcopy(good)
    c["witness"]["heights"] = c["witness"]["heights"][:-1]
    with pytest.raises(MalformedCertificate, match="6 rationals"):
        verify(c)
    c = copy.deepcopy(good)
    c["witness"]["farkas"] = bad["witness"]["farkas"]
    with pytest.raises(MalformedCertificate, match="exactly one"):
        verify(c)
    c = copy.deepcopy(bad)
    c["witness"]["farkas"][0] = [[0, 1], 3, "1"]
    with pytest.raises(MalformedCertificate, match="d\\+1"):
        verify(c)
    c = copy.deepcopy(bad)
    c["witness"]["farkas"][0][2] = "x"
    with pytest.raises(MalformedCertificate):
        verify(c)


# ---------------------------------------------------------------------- property: lifted heights
@settings(max_examples=25, deadline=None)
@given(st.lists(st.integers(0, 40), min_size=7, max_size=7), st.integers(0, 30))
def test_random_heights_roundtrip(heights: list[int], seed: int) -> None:
    A = random_uniform(7, 2, seed, 8, False)
    if not A.is_full_dimensional:
        return
    try:
        T = regular_triangulation(A, heights)
    except InvalidConfiguration:  # not generic
        return
    r = regularity(T)
    assert r.regular and r.heights is not None
    assert regular_triangulation(A, r.heights) == T
    verify(regularity_certificate(T))


# ---------------------------------------------------------------------- command line
def test_cli_regular_count(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["triangulations", "mother", "--regular", "--count", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["count"] == 16 and set(out) <= {"count", "seconds"}
    assert main(["triangulations", "mother", "--regular", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["count"] == 16 and len(out["triangulations"]) == 16
    assert NONREGULAR_MOTHER not in out["triangulations"]


def test_cli_regularity_command(tmp_path, capsys: pytest.CaptureFixture[str]) -> None:  # type: ignore[no-untyped-def]
    cert = tmp_path / "c.json"
    tri = json.dumps(NONREGULAR_MOTHER)
    assert main(["regularity", "mother", tri, "--json", "--certificate", str(cert)]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["regular"] is False and out["farkas"]
    assert main(["verify", str(cert)]) == 0
    assert "VALID" in capsys.readouterr().out
    assert main(["regularity", "mother", "[[0,1,2],[0,1,3]]"]) == 2
    assert "not a triangulation" in capsys.readouterr().err
    assert main(["regularity", "mother", "[[0,1,9]]"]) == 2
    assert main(["regularity", "mother", "nonsense"]) == 2


def test_topcom_helper_runs() -> None:
    if not available("topcom-points2nalltriangs"):
        pytest.skip("no TOPCOM")
    out, _ = run("topcom-points2nalltriangs", mother())
    assert out.split()[-1] == "18"
