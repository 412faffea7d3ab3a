"""Reading and writing configurations (tripoly.io): round trips, detection, stdin, errors."""

from __future__ import annotations

import io
import json
from fractions import Fraction
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from geometry.configuration import PointConfiguration
from geometry.errors import InvalidConfiguration
from tripoly.io import (
    FORMATS,
    detect_format,
    format_configuration,
    load_configuration,
    looks_like_name,
    parse_configuration,
    read_configuration,
    write_configuration,
)

DATA = Path(__file__).parent / "data"

PENTAGON_CENTER = PointConfiguration(
    [[0, 0], [4, 0], [5, 3], [2, 5], [-1, 3], [2, 2]], name="pentagon-center"
)
RATIONAL = PointConfiguration([[0, 0], ["1/3", 0], [0, "2/7"], ["1/8", "-1/9"]], name="rational")


# ---------------------------------------------------------------------------- reading files
@pytest.mark.parametrize(
    ("filename", "fmt"),
    [
        ("pentagon_center.json", "json"),
        ("pentagon_center.txt", "text"),
        ("pentagon_center.topcom", "topcom"),
    ],
)
def test_the_three_files_give_the_same_configuration(filename: str, fmt: str) -> None:
    A = read_configuration(DATA / filename)
    assert A == PENTAGON_CENTER
    assert A.points[2] == (Fraction(5), Fraction(3))
    assert detect_format((DATA / filename).read_text(), DATA / filename) == fmt
    # the name: stored in JSON and in the text header, the file stem for TOPCOM
    assert A.name == ("pentagon_center" if fmt == "topcom" else "pentagon-center")


def test_rational_json_is_exact() -> None:
    A = read_configuration(DATA / "rational.json")
    assert A == RATIONAL
    assert A.points[3] == (Fraction(1, 8), Fraction(-1, 9))


def test_topcom_rows_are_dehomogenized_exactly_and_symmetries_ignored() -> None:
    # TOPCOM's own 6gon.dat: vectors on the plane x + y + z = 6, followed by symmetries
    A = read_configuration(DATA / "hexagon_homogeneous.dat")
    assert A.n == 6
    assert A.points == (
        (Fraction(3), Fraction(2)),
        (Fraction(2), Fraction(3)),
        (Fraction(1, 2), Fraction(3, 2)),
        (Fraction(1, 3), Fraction(2, 3)),
        (Fraction(2, 3), Fraction(1, 3)),
        (Fraction(3, 2), Fraction(1, 2)),
    )


def test_topcom_rationals_and_a_seed_triangulation() -> None:
    text = "[[0,0,1],\n [1/2,0,1],\n [0,3,3]]\n[[1,0,2]]\n{{0,1,2}}\n"
    A = parse_configuration(text)
    assert A.points == ((0, 0), (Fraction(1, 2), 0), (0, 1))


def test_text_accepts_commas_comments_and_decimals() -> None:
    A = parse_configuration("# header\n 0, 0 \n1,0.5\n\n  -2   1/3 # comment\n1e-2 7\n")
    assert A.points == (
        (0, 0),
        (1, Fraction(1, 2)),
        (-2, Fraction(1, 3)),
        (Fraction(1, 100), 7),
    )
    assert A.name == ""


def test_json_bare_list_and_name_override(tmp_path: Path) -> None:
    f = tmp_path / "bare.json"
    f.write_text('[[0, 0], [1, "1/2"]]')
    A = read_configuration(f)
    assert A.points == ((0, 0), (1, Fraction(1, 2)))
    assert A.name == "bare"
    assert read_configuration(f, name="other").name == "other"


def test_json_floats_need_allow_floats_and_are_then_exact_binary_values() -> None:
    text = '{"points": [[0, 0], [1, 0], [0.1, 1]]}'
    with pytest.raises(InvalidConfiguration, match=r"point 2, coordinate 0: JSON float 0\.1"):
        parse_configuration(text)
    A = parse_configuration(text, allow_floats=True)
    assert A.points[2][0] == Fraction(0.1) == Fraction(3602879701896397, 36028797018963968)
    assert A.points[2][0] != Fraction(1, 10)
    with pytest.raises(InvalidConfiguration, match="ragged rows: point 1 has 3 coordinates"):
        parse_configuration('{"points": [[0, 0], [0, 1.5, 2]]}', allow_floats=True)
    with pytest.raises(InvalidConfiguration, match="point 1, coordinate 0: 'a' is not a number"):
        parse_configuration('{"points": [[0, 0.5], ["a", 1.5]]}', allow_floats=True)
    with pytest.raises(InvalidConfiguration, match="NaN is not a finite number"):
        parse_configuration('{"points": [[0, 0.5], [NaN, 1.5]]}', allow_floats=True)
    # the string "0.1" is the exact decimal
    assert parse_configuration('{"points": [["0.1", 0]]}').points[0][0] == Fraction(1, 10)


# ---------------------------------------------------------------------------- detection
@pytest.mark.parametrize(
    ("text", "path", "fmt"),
    [
        ('{"points": [[0, 0]]}', None, "json"),
        ("  \n# c\n{ }", None, "json"),
        ("[[0,0,1]]", None, "topcom"),
        ("[[0,0,1]]", "x.dat", "topcom"),  # TOPCOM's examples use .dat
        ("[[0,0,1]]", "x.txt", "topcom"),
        ("0 0\n1 1\n", None, "text"),
        ("0 0\n1 1\n", "x.pts", "text"),
        ("[[0, 0], [1, 0]]", "x.json", "json"),
        ("0 0", "x.json", "json"),  # the extension wins: a JSON error, not silent text
        ("{}", "x.topcom", "topcom"),
    ],
)
def test_detect_format(text: str, path: str | None, fmt: str) -> None:
    assert detect_format(text, path) == fmt


def test_explicit_format_overrides_detection() -> None:
    with pytest.raises(InvalidConfiguration, match="TOPCOM format: expected '\\['"):
        parse_configuration("0 0\n1 0\n", "topcom")
    A = parse_configuration("[[0,0,1],[1,0,1]]", "json")  # a JSON list of 3-vectors
    assert A.d == 3


def test_json_extension_refuses_text_content(tmp_path: Path) -> None:
    f = tmp_path / "pts.json"
    f.write_text("0 0\n1 0\n")
    with pytest.raises(InvalidConfiguration, match="malformed JSON"):
        read_configuration(f)


# ---------------------------------------------------------------------------- round trips
@pytest.mark.parametrize("fmt", FORMATS)
@pytest.mark.parametrize("A", [PENTAGON_CENTER, RATIONAL], ids=["pentagon", "rational"])
def test_round_trip_string(A: PointConfiguration, fmt: str) -> None:
    text = format_configuration(A, fmt)  # type: ignore[arg-type]
    B = parse_configuration(text)
    assert B == A
    assert B.points == A.points
    assert B.name == ("" if fmt == "topcom" else A.name)
    assert detect_format(text) == fmt


@pytest.mark.parametrize(("fmt", "ext"), [("json", ".json"), ("text", ".txt"), ("topcom", ".topcom")])
def test_round_trip_file(tmp_path: Path, fmt: str, ext: str) -> None:
    f = tmp_path / f"conf{ext}"
    write_configuration(RATIONAL, f)  # format from the extension
    assert detect_format(f.read_text(), f) == fmt
    B = read_configuration(f)
    assert B.points == RATIONAL.points
    assert B.name == ("conf" if fmt == "topcom" else "rational")


def test_json_output_is_strings() -> None:
    data = json.loads(format_configuration(RATIONAL, "json"))
    assert data == {
        "name": "rational",
        "points": [["0", "0"], ["1/3", "0"], ["0", "2/7"], ["1/8", "-1/9"]],
    }


def test_topcom_output_is_homogeneous() -> None:
    assert format_configuration(RATIONAL, "topcom") == "[[0,0,1],[1/3,0,1],[0,2/7,1],[1/8,-1/9,1]]\n"


coordinate = st.fractions(max_denominator=50).filter(lambda x: abs(x) < 10**6) | st.integers(
    -(10**30), 10**30
).map(Fraction)


@settings(max_examples=60, deadline=None)
@given(
    st.integers(1, 4).flatmap(
        lambda d: st.lists(st.tuples(*[coordinate] * d), min_size=1, max_size=8, unique=True)
    ),
    st.sampled_from(FORMATS),
)
def test_round_trip_property(rows: list[tuple[Fraction, ...]], fmt: str) -> None:
    A = PointConfiguration(rows, name="prop")
    B = parse_configuration(format_configuration(A, fmt))  # type: ignore[arg-type]
    assert B.points == A.points


# ---------------------------------------------------------------------------- stdin
@pytest.mark.parametrize("fmt", FORMATS)
def test_stdin(fmt: str) -> None:
    text = format_configuration(RATIONAL, fmt)  # type: ignore[arg-type]
    A = read_configuration("-", stdin=io.StringIO(text))
    assert A.points == RATIONAL.points
    assert load_configuration("-", stdin=io.StringIO(text)) == RATIONAL


def test_stdin_errors_name_stdin() -> None:
    with pytest.raises(InvalidConfiguration, match=r"^<stdin>, line 2: .*'x' is not a number"):
        read_configuration("-", stdin=io.StringIO("0 0\n0 x\n"))


# ---------------------------------------------------------------------------- names
@pytest.mark.parametrize(
    ("spec", "expected"),
    [
        ("pentagon-center", True),
        ("convex:7", True),
        ("grid:3x3", True),
        ("random:10:seed=3", True),
        ("points.json", False),
        ("dir/points", False),
        ("./pentagon", False),
        ("-", False),
        ("", False),
    ],
)
def test_looks_like_name(spec: str, expected: bool) -> None:
    assert looks_like_name(spec) is expected


def test_an_existing_file_wins_over_a_name(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    Path("convex:7").write_text("0 0\n1 0\n0 1\n")
    assert load_configuration("convex:7").n == 3


def test_unknown_name_is_an_input_error() -> None:
    with pytest.raises(InvalidConfiguration, match=r"^no-such-configuration-xyz: no such file"):
        load_configuration("no-such-configuration-xyz")


def test_named_configuration_is_loaded_through_geometry_named() -> None:
    # geometry/named.py is written by another engineer; this test needs it
    A = load_configuration("pentagon-center")
    assert A.n == 6 and A.d == 2
    assert A.affine_dimension == 2


# ---------------------------------------------------------------------------- errors
BAD_TEXTS = [
    ("json", '{"points": "abc"}', r'"points" must be a list'),
    ("json", '{"points": [[0, 0], 5]}', r"point 1: 5 is not a list"),
    ("json", '{"points": [[0, true]]}', r"point 0, coordinate 1: True is a boolean"),
    ("json", '{"points": [[0, null]]}', r"point 0, coordinate 1: None is not a number"),
    ("json", '{"points": [[0, Infinity]]}', r"point 0, coordinate 1: Infinity is not a finite"),
    ("json", '{"points": [[0, "nan"]]}', r"'nan' is not a finite number"),
    ("json", '{"name": 3, "points": [[0, 0]]}', r'"name" must be a string'),
    ("json", '"just a string"', r"expected a JSON object"),
    ("json", '{"points": []}', r"no points"),
    ("json", '{"points": [[0, 0], [0, 1, 2]]}', r"ragged rows: point 1 has 3 coordinates"),
    ("json", '{"points": [[]]}', r"point 0 has no coordinates"),
    (
        "json",
        '{"points": [[0, 0], ["1/3", "2/6"], ["1/3", "1/3"]]}',
        r"duplicate point \(1/3, 1/3\)",
    ),
    ("text", "0 0\n1,,0\n", r"line 2: point 1: empty coordinate \(stray comma\)"),
    ("text", "", r"no points \(empty file\)"),
    ("text", "0 0\n3 4/0\n", r"line 2: point 1, coordinate 1: zero denominator"),
    ("text", "0 0\n-inf 4\n", r"line 2: point 1, coordinate 0: '-inf' is not a finite"),
    ("text", "0 0\nNaN 4\n", r"line 2: .*'NaN' is not a finite"),
    ("topcom", "[[0,0,1],[1,0,1]", r"expected ',' or ']' closing the point matrix"),
    ("topcom", "[[0,0,1],[1,0]]", r"line 1: ragged rows: point 1 has 2 entries"),
    ("topcom", "[[0,0,1],\n[1,x,1]]", r"line 2: point 1, coordinate 1: 'x' is not a number"),
    (
        "topcom",
        "[[0,0,1],\n[2,0,2],\n[1,0,1]]",
        r"line 3: duplicate point \(1, 0\): point 2 equals point 1 \(line 2\)",
    ),
    ("topcom", "[[0,0,1],[1,0,0]]", r"point 1 \[1, 0, 0\] has homogenizing \(last\) coordinate 0"),
    ("topcom", "[[0,0,1],[1,0,1],[0,-1,-1]]", r"point 2 \[0, -1, -1\] has a negative homogenizing"),
    ("topcom", "[[1],[1]]", r"point 0 has 1 entry"),
    ("topcom", "[]", r"no points \(empty TOPCOM matrix\)"),
    ("topcom", "[[0,0,1]] junk", r"unexpected 'junk' after the point matrix"),
    ("topcom", "[[0,[0],1]]", r"expected a number in row 0"),
]


@pytest.mark.parametrize(("fmt", "text", "message"), BAD_TEXTS)
def test_bad_content_raises_a_one_line_message(fmt: str, text: str, message: str) -> None:
    with pytest.raises(InvalidConfiguration, match=message) as info:
        parse_configuration(text, fmt, source="input")  # type: ignore[arg-type]
    assert "\n" not in str(info.value)
    assert str(info.value).startswith("input")


def test_min_points() -> None:
    with pytest.raises(InvalidConfiguration, match="too few points: 2 given, at least 3 needed"):
        parse_configuration("0 0\n1 1\n", min_points=3)


def test_file_errors(tmp_path: Path) -> None:
    with pytest.raises(InvalidConfiguration, match="no such file"):
        read_configuration(tmp_path / "missing.txt")
    with pytest.raises(InvalidConfiguration, match="it is a directory"):
        read_configuration(tmp_path)
    with pytest.raises(InvalidConfiguration, match="not a UTF-8 text file"):
        read_configuration(DATA / "bad" / "binary.dat")
    with pytest.raises(InvalidConfiguration, match="cannot write"):
        write_configuration(RATIONAL, tmp_path / "no" / "such" / "dir.json")


def test_byte_order_mark_and_crlf_line_ends(tmp_path: Path) -> None:
    f = tmp_path / "windows.txt"
    f.write_bytes(b"\xef\xbb\xbf# name: w\r\n0 0\r\n1 0\r\n0 1/2\r\n")
    A = read_configuration(f)
    assert A.name == "w"
    assert A.points == ((0, 0), (1, 0), (0, Fraction(1, 2)))
