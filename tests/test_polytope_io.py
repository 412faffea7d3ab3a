"""Tests of polytopes.io: cdd files (checked against cddlib's own scdd_gmp), polymake JSON,
CPLEX LP and MPS (checked by reading them back into HiGHS)."""

from __future__ import annotations

import itertools
import json
import shutil
import subprocess
from collections.abc import Hashable
from fractions import Fraction as F  # noqa: N817

import pytest

from geometry.errors import InvalidConfiguration
from polytopes.io import (
    from_cdd,
    from_polymake_json,
    parse_cdd,
    read_cdd,
    read_polymake_json,
    to_ext,
    to_ine,
    to_lp,
    to_polymake_json,
    write_ext,
    write_ine,
    write_lp,
    write_mps,
    write_polymake_json,
)
from polytopes.polytope import Constraint, Polytope

SCDD = shutil.which("scdd_gmp")
needs_scdd = pytest.mark.skipif(SCDD is None, reason="scdd_gmp (libcdd-tools) not on PATH")

EDGES = ((0, 1), (0, 2), (1, 2))  # tuple labels, as the edge formulations use


def fstab():
    rows = [Constraint.from_dict(EDGES, {e: 1}, 0, sense=">=") for e in EDGES]
    rows += [
        Constraint.from_dict(EDGES, {e: 1, f: 1}, 1, name=f"clique:{e},{f}")
        for e, f in itertools.combinations(EDGES, 2)
    ]
    return Polytope.from_h(EDGES, rows)


def simplex_eq():
    labels = ("a", "b", "c")
    rows = [Constraint.from_dict(labels, {x: 1}, 0, sense=">=") for x in labels]
    rows.append(Constraint.from_dict(labels, {"a": 1, "b": 1, "c": 1}, "3/2", sense="=="))
    rows.append(Constraint.from_dict(labels, {"a": 1}, 1))
    return Polytope.from_h(labels, rows)


POLYTOPES = {"fstab": fstab, "simplex-eq": simplex_eq}


@pytest.mark.parametrize("make", POLYTOPES.values(), ids=POLYTOPES.keys())
def test_ine_round_trip(make, tmp_path):
    p = make()
    path = write_ine(p, tmp_path / "p.ine")
    q = read_cdd(path)
    assert q.labels == p.labels
    assert q.constraints == p.constraints
    assert [c.name for c in q.constraints] == [c.name for c in p.constraints]
    assert q.vertices == p.vertices


def test_ine_text_layout():
    text = to_ine(simplex_eq())
    lines = [ln for ln in text.splitlines() if not ln.startswith("*")]
    assert lines[:4] == ["H-representation", "linearity 1 4", "begin", " 5 4 rational"]
    assert lines[4] == " 0 1 0 0" and lines[7] == " 3/2 -1 -1 -1" and lines[-1] == "end"


@pytest.mark.parametrize("make", POLYTOPES.values(), ids=POLYTOPES.keys())
def test_ext_round_trip(make, tmp_path):
    p = make()
    q = read_cdd(write_ext(p, tmp_path / "p.ext"))
    assert q.given == "V" and q.labels == p.labels
    assert q.vertices == p.vertices and q.equals(p)


@pytest.mark.parametrize("make", POLYTOPES.values(), ids=POLYTOPES.keys())
def test_facets_export(make):
    p = make()
    q = from_cdd(to_ine(p, facets=True))
    assert q.constraints == p.facets


@needs_scdd
@pytest.mark.parametrize(
    "make",
    [*POLYTOPES.values(), lambda: Polytope.from_v("xyzw", itertools.product((0, 1), repeat=4))],
    ids=[*POLYTOPES.keys(), "4-cube"],
)
def test_scdd_gmp_agrees(make, tmp_path):
    """cddlib's own command-line tool reads our .ine and finds the same vertices."""
    assert SCDD is not None  # needs_scdd skips otherwise
    p = make()
    ine = write_ine(p, tmp_path / "p.ine")
    subprocess.run([SCDD, str(ine)], cwd=tmp_path, check=True, capture_output=True)
    out = parse_cdd((tmp_path / "p.ext").read_text())
    assert out.representation == "V"
    theirs = {tuple(x / r[0] for x in r[1:]) for r in out.rows if r[0] != 0}
    assert theirs == set(p.vertices)
    assert not [r for r in out.rows if r[0] == 0]  # no rays
    assert read_cdd(tmp_path / "p.ext", labels=p.labels).equals(p)


def test_read_scdd_style_file():
    text = """* cddlib: a double description library:Version 0.94m
* roworder: lexmin
ext_file: Generators
V-representation
begin
 3 3 rational
 1 0 0
 1 1/2 0
 0 0 1
end
* Computation started at ...
"""
    p = from_cdd(text)
    assert p.labels == (0, 1)
    assert p.vertices == ((F(0), F(0)), (F(1, 2), F(0)))
    assert p.rays == ((F(0), F(1)),)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("H-representation\n 1 2 rational\n 1 1\nend\n", "no 'begin'"),
        ("H-representation\nbegin\n 1 2 rational\n 1 1\n", "no 'end'"),
        ("H-representation\nbegin\n 1 2 real\n 1.5 1\nend\n", "only exact"),
        ("H-representation\nbegin\n 2 2 rational\n 1 1\nend\n", "declares 2x2 but has 2"),
        ("H-representation\nbegin\n 1 2 rational\n 1 x\nend\n", "not a rational"),
        (
            '* tripoly-labels ["a","b"]\nH-representation\nbegin\n 1 2 integer\n 1 1\nend\n',
            "2 tripoly labels for 1",
        ),
    ],
)
def test_bad_cdd_files(text, message):
    with pytest.raises(InvalidConfiguration, match=message):
        from_cdd(text)


def test_polymake_json_h(tmp_path):
    p = simplex_eq()
    data = to_polymake_json(p)
    assert data["_type"] == "polytope::Polytope<Rational>"
    assert data["EQUATIONS"] == [["3/2", "-1", "-1", "-1"]]
    assert ["0", "1", "0", "0"] in data["INEQUALITIES"]
    assert data["_tripoly"]["labels"] == ["a", "b", "c"]
    q = read_polymake_json(write_polymake_json(p, tmp_path / "p.json"))
    assert q.labels == p.labels and q.equals(p) and q.facets == p.facets


def test_polymake_json_v_and_tuple_labels():
    p = fstab()
    data = json.loads(json.dumps(to_polymake_json(p, rep="V")))
    assert ["1", "1/2", "1/2", "1/2"] in data["POINTS"]
    assert data["COORDINATE_LABELS"] == ["inhomog_var", "(0, 1)", "(0, 2)", "(1, 2)"]
    q = from_polymake_json(data)
    assert q.given == "V" and q.labels == EDGES and q.vertices == p.vertices
    names = {c.name for c in from_polymake_json(to_polymake_json(p)).constraints}
    assert "clique:(0, 1),(0, 2)" in names


def test_polymake_json_without_tripoly_extension():
    data = {"INEQUALITIES": [["1", "-1"], [0, 1]], "COORDINATE_LABELS": ["t"]}
    p = from_polymake_json(data)
    assert p.labels == ("t",) and p.vertices == ((F(0),), (F(1),))


def test_polymake_rewritten_files():
    """What polymake 4.6 writes back after ``load_data`` (shapes copied from real files):
    no ``_tripoly`` key, sparse rows with a final ``{"cols": n}``, an appended ``1 >= 0`` row,
    computed AFFINE_HULL next to the input POINTS, INEQUALITY_LABELS for the names."""
    p = fstab()
    h = to_polymake_json(p)
    del h["_tripoly"]
    assert h["INEQUALITIES"][0] == ["0", "1", "0", "0"]
    h["INEQUALITIES"][0] = {"1": "1"}  # the same row, sparse
    h["INEQUALITIES"] += [["1", "0", "0", "0"], {"cols": 4}]
    h["LINEALITY_SPACE"] = [{"cols": 4}]
    h["N_VERTICES"] = 5
    q = from_polymake_json(json.loads(json.dumps(h)))
    assert q.labels == EDGES and q.given == "H" and q.equals(p) and q.facets == p.facets
    named = {c.name for c in q.constraints if c.name}
    assert named == {c.name for c in p.constraints if c.name} and named
    v = to_polymake_json(p, rep="V")
    del v["_tripoly"]
    v["AFFINE_HULL"] = [{"cols": 4}]
    v["INPUT_LINEALITY"] = [{"cols": 0}]
    v["FACETS"] = [["0", "1", "0", "0"]]  # computed side ignored: the input side is POINTS
    q = from_polymake_json(v)
    assert q.given == "V" and q.labels == EDGES and q.vertices == p.vertices
    only_computed = {"VERTICES": [["1", "0"], ["1", "2"]], "LINEALITY_SPACE": [{"cols": 2}]}
    assert from_polymake_json(only_computed).vertices == ((F(0),), (F(2),))
    with pytest.raises(InvalidConfiguration, match="sparse row without a width"):
        from_polymake_json({"INEQUALITIES": [{"0": "1"}]})
    with pytest.raises(InvalidConfiguration, match="bad sparse entry"):
        from_polymake_json({"INEQUALITIES": [{"7": "1"}, {"cols": 2}]})
    labels = from_polymake_json(
        {"EQUATIONS": [["0", "1", "-1"]], "COORDINATE_LABELS": ["inhomog_var", "3", "x y"]}
    )
    assert labels.labels == (3, "x y")


def _highs_value(path):
    import highspy

    h = highspy.Highs()
    h.setOptionValue("output_flag", False)
    h.readModel(str(path))
    h.run()
    assert h.modelStatusToString(h.getModelStatus()) == "Optimal"
    return h.getInfo().objective_function_value


@pytest.mark.parametrize("sense", ["max", "min"])
def test_lp_and_mps_read_back_by_highs(tmp_path, sense):
    p = fstab()
    obj: dict[Hashable, object] = (
        {(0, 1): 1, (0, 2): 1, (1, 2): 1} if sense == "max" else {(0, 1): -1, (0, 2): "-1/3"}
    )
    exact = p.optimize(obj, sense).value
    lp = write_lp(p, obj, tmp_path / "p.lp", sense)
    mps = write_mps(p, obj, tmp_path / "p.mps", sense)
    assert _highs_value(lp) == pytest.approx(float(exact), abs=1e-9)
    assert _highs_value(mps) == pytest.approx(float(exact), abs=1e-9)


def test_lp_text_says_what_is_exact():
    p = fstab()
    text = to_lp(p, {(0, 1): 1}, "max")
    assert "all coefficients are integers, written exactly" in text
    assert "c3 = clique:(0, 1),(0, 2)" in text
    assert " c3: x0 + x1 <= 1" in text
    text = to_lp(p, {(0, 1): F(1, 3)}, "min", digits=5)
    assert "rounded to 5 significant digits" in text and "0.33333 x0" in text


def test_bad_label_for_json():
    p = Polytope.from_v((frozenset({1}),), [(0,)])
    with pytest.raises(InvalidConfiguration, match="cannot be written"):
        to_ext(p)


@needs_scdd
def test_scdd_gmp_on_empty_polytope(tmp_path):
    assert SCDD is not None  # needs_scdd skips otherwise
    labels = ("a", "b")
    rows = [Constraint((F(1), F(0)), F(-1)), Constraint((F(-1), F(0)), F(0)), Constraint((F(0), F(1)), F(1))]
    p = Polytope.from_h(labels, rows)
    assert p.is_empty()
    ine = write_ine(p, tmp_path / "e.ine")
    subprocess.run([SCDD, str(ine)], cwd=tmp_path, check=True, capture_output=True)
    q = read_cdd(tmp_path / "e.ext", labels=labels)
    assert q.given == "V" and q.is_empty() and q.dimension == -1


def test_wrong_number_of_labels():
    with pytest.raises(InvalidConfiguration, match="2 labels for a cdd file with 3 coordinates"):
        from_cdd(to_ine(simplex_eq()).replace("tripoly-labels", "x"), labels="ab")
