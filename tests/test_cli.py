"""The tripoly command line: exit codes, the bad-input corpus, triangulations, info, convert.

Triangulation counts: convex pentagon plus one point in its inner pentagon, 16
triangulations of which 11 are fine (TOPCOM ``points2nalltriangs`` /
``points2nallfinetriangs`` on tests/data/pentagon_center.topcom); convex hexagon 14 (the
Catalan number C_4); the 3-cube 74 (De Loera-Rambau-Santos, Triangulations, §6.3).
"""

from __future__ import annotations

import argparse
import copy
import io
import json
import re
import shutil
import subprocess
import sys
import textwrap
from collections.abc import Callable
from fractions import Fraction
from pathlib import Path
from typing import Any

import pytest

import tripoly
import tripoly.cli as cli
from geometry.configuration import PointConfiguration
from geometry.errors import CertificateRejected, MalformedCertificate, SolverFailed
from tripoly.io import read_configuration
from tripoly.progress import NoProgress, progress_bar

DATA = Path(__file__).parent / "data"
BAD = DATA / "bad"
EXE = Path(sys.executable).parent / "tripoly"


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    """Run ``main`` in-process; returns (exit code, stdout, stderr)."""
    rc = cli.main(list(argv))
    out, err = capsys.readouterr()
    return rc, out, err


def run_exe(*argv: str, stdin: str | None = None) -> subprocess.CompletedProcess[str]:
    """Run the installed ``.venv/bin/tripoly`` script."""
    return subprocess.run([str(EXE), *argv], input=stdin, capture_output=True, text=True, timeout=120)


def assert_one_line_error(err: str, message: str) -> None:
    import re

    assert "Traceback" not in err
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("tripoly: error: "), err
    assert re.search(message, lines[0]), (message, err)


# ---------------------------------------------------------------------------- the corpus
# (id, arguments after the command -- a callable gets tmp_path --, message regex)
Args = list[str] | Callable[[Path], list[str]]
CORPUS: list[tuple[str, Args, str]] = [
    ("unreadable-directory", lambda tmp: [str(tmp)], r"cannot read, it is a directory"),
    ("unreadable-binary", [str(BAD / "binary.dat")], r"not a UTF-8 text file \(byte 0x89"),
    ("missing-file", lambda tmp: [str(tmp / "missing.json")], r"missing\.json: no such file$"),
    ("missing-file-no-extension", lambda tmp: [str(tmp / "x" / "y")], r"no such file"),
    ("unknown-name", ["no-such-configuration-xyz"], r"no-such-configuration-xyz: no such file"),
    (
        "malformed-json",
        [str(BAD / "malformed.json")],
        r"malformed\.json: malformed JSON: Expecting ',' delimiter at line 3, column 3",
    ),
    ("missing-points", [str(BAD / "missing_points.json")], r'missing "points".*found keys'),
    (
        "ragged-rows",
        [str(BAD / "ragged.txt")],
        r"ragged\.txt, line 4: ragged rows: point 2 has 3 coordinates, point 0 \(line 1\) has 2",
    ),
    (
        "non-number",
        [str(BAD / "nonnumber.txt")],
        r"line 2: point 1, coordinate 1: 'abc' is not a number",
    ),
    ("nan", [str(BAD / "nan.json")], r"point 2, coordinate 0: NaN is not a finite number"),
    ("inf", [str(BAD / "inf.txt")], r"line 3: point 2, coordinate 0: 'inf' is not a finite"),
    ("zero-denominator", [str(BAD / "zero_denominator.txt")], r"zero denominator in '1/0'"),
    (
        "duplicate-points",
        [str(BAD / "duplicate.txt")],
        r"line 5: duplicate point \(0, 0\): point 3 equals point 0 \(line 1\)",
    ),
    ("single-point", [str(BAD / "single_point.txt")], r"too few points: .* got 1$"),
    (
        "too-few-for-d",
        [str(BAD / "too_few.txt")],
        r"too few points: a triangulation needs at least d\+1 = 3 points in R\^2, got 2",
    ),
    (
        "collinear-in-the-plane",
        [str(BAD / "collinear.txt")],
        r"lower-dimensional configuration: the 4 points span an affine subspace of dimension "
        r"1 < d = 2",
    ),
    (
        "json-floats",
        [str(BAD / "floats.json")],
        r"point 2, coordinate 0: JSON float 0\.5 refused .*--floats",
    ),
    (
        "topcom-homogenizing-zero",
        [str(BAD / "bad_homogenizing.topcom")],
        r"point 2 \[0, 1, 0\] has homogenizing \(last\) coordinate 0",
    ),
    ("empty-file", [str(BAD / "empty.txt")], r"empty\.txt: no points"),
    ("wrong-format-option", [str(DATA / "hexagon.json"), "--from", "topcom"], r"TOPCOM format"),
]


@pytest.mark.parametrize(("args", "message"), [c[1:] for c in CORPUS], ids=[c[0] for c in CORPUS])
def test_bad_input_corpus(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, args: Args, message: str
) -> None:
    argv = args(tmp_path) if callable(args) else args
    rc, out, err = run(capsys, "triangulations", *argv)
    assert rc == 2
    assert out == ""
    assert_one_line_error(err, message)


FILE_LEVEL = [c for c in CORPUS if not c[0].startswith(("single", "too-few", "collinear"))]


@pytest.mark.parametrize("command", ["info", "convert"])
@pytest.mark.parametrize(("args", "message"), [c[1:] for c in FILE_LEVEL], ids=[c[0] for c in FILE_LEVEL])
def test_bad_input_corpus_other_commands(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, command: str, args: Args, message: str
) -> None:
    argv = args(tmp_path) if callable(args) else args
    extra = ["--to", "json"] if command == "convert" else []
    rc, _, err = run(capsys, command, *argv, *extra)
    assert rc == 2
    assert_one_line_error(err, message)


def test_bad_stdin(capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(sys, "stdin", io.StringIO("0 0\n1 0\n0 one\n"))
    rc, _, err = run(capsys, "info", "-")
    assert rc == 2
    assert_one_line_error(err, r"<stdin>, line 3: point 2, coordinate 1: 'one' is not a number")


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        ([], r"the following arguments are required: COMMAND"),
        (["frobnicate"], r"invalid choice: 'frobnicate'"),
        (["triangulations"], r"the following arguments are required: CONFIG"),
        (["triangulations", "x.json", "--bogus"], r"unrecognized arguments: --bogus"),
        (["convert", str(DATA / "hexagon.json"), "--to", "xml"], r"invalid choice: 'xml'"),
        (["convert", str(DATA / "hexagon.json")], r"convert needs --to"),
        (["info", str(DATA / "hexagon.json"), "--from", "csv"], r"argument --from: invalid"),
    ],
)
def test_usage_errors_are_one_line_exit_2(
    capsys: pytest.CaptureFixture[str], argv: list[str], message: str
) -> None:
    rc, out, err = run(capsys, *argv)
    assert rc == 2
    assert out == ""
    assert_one_line_error(err, message)


# ---------------------------------------------------------------------------- exit codes
def _replace_info(monkeypatch: pytest.MonkeyPatch, exc: BaseException) -> None:
    def handler(args: argparse.Namespace) -> int:
        raise exc

    monkeypatch.setattr(cli, "_cmd_info", handler)


def test_internal_error_is_one_line_with_a_debug_hint(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    _replace_info(monkeypatch, ZeroDivisionError("boom"))
    rc, _, err = run(capsys, "info", str(DATA / "hexagon.json"))
    assert rc == 1
    assert err.splitlines() == [
        "tripoly: internal error: ZeroDivisionError: boom (rerun with --debug for the traceback)"
    ]


@pytest.mark.parametrize("position", ["before", "after"])
def test_debug_shows_the_traceback(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch, position: str
) -> None:
    _replace_info(monkeypatch, ZeroDivisionError("boom"))
    argv = ["info", str(DATA / "hexagon.json")]
    argv = ["--debug", *argv] if position == "before" else [*argv, "--debug"]
    rc, _, err = run(capsys, *argv)
    assert rc == 1
    assert "Traceback (most recent call last)" in err
    assert err.splitlines()[-1] == "tripoly: internal error: ZeroDivisionError: boom"


@pytest.mark.parametrize(
    ("exc", "code", "line"),
    [
        (KeyboardInterrupt(), 130, "tripoly: interrupted"),
        (
            CertificateRejected("facet 3 is not tight"),
            1,
            "tripoly: certificate rejected: facet 3 is not tight",
        ),
        (MalformedCertificate('missing "claim"'), 2, 'tripoly: error: missing "claim"'),
        (SolverFailed("HiGHS: infeasible"), 1, "tripoly: error: solver failed: HiGHS: infeasible"),
    ],
)
def test_exception_exit_codes(
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
    exc: BaseException,
    code: int,
    line: str,
) -> None:
    _replace_info(monkeypatch, exc)
    rc, _, err = run(capsys, "info", str(DATA / "hexagon.json"))
    assert rc == code
    assert err.splitlines() == [line]


def test_version_and_help(capsys: pytest.CaptureFixture[str]) -> None:
    rc, out, _ = run(capsys, "--version")
    assert rc == 0
    assert out.strip() == f"tripoly {tripoly.__version__}"
    assert tripoly.__version__ == "0.1.0"
    rc, out, _ = run(capsys, "--help")
    assert rc == 0
    for command in ("triangulations", "info", "convert"):
        assert command in out


# ---------------------------------------------------------------------------- the registry
def test_command_modules_register_and_missing_ones_are_skipped(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    (tmp_path / "fake_tripoly_commands.py").write_text(
        textwrap.dedent(
            """
            from tripoly.cli import add_config_argument, config_from_args, print_json

            def register(subparsers):
                p = subparsers.add_parser("npoints", help="print n")
                add_config_argument(p)
                p.set_defaults(func=run)

            def run(args):
                print_json({"n": config_from_args(args).n})
                return 3
            """
        )
    )
    monkeypatch.syspath_prepend(str(tmp_path))
    modules = ("fake_tripoly_commands", "no_such_package_xyz.cli", "tripoly.no_such_cli")
    monkeypatch.setattr(cli, "COMMAND_MODULES", modules)
    rc, out, _ = run(capsys, "npoints", str(DATA / "pentagon_center.txt"))
    assert rc == 3
    assert json.loads(out) == {"n": 6}
    parser = cli.build_parser(modules)
    assert parser.parse_args(["npoints", "x"]).config == "x"


def test_the_planned_command_modules_are_listed() -> None:
    assert cli.COMMAND_MODULES == (
        "tripoly.commands.polytope",
        "tripoly.commands.proofs",
        "tripoly.commands.formulation",
        "tripoly.commands.search",
        "tripoly.commands.triangulation_theory",
        "tripoly.commands.plot",
    )


# ---------------------------------------------------------------------------- triangulations
def _tri_json(capsys: pytest.CaptureFixture[str], *argv: str) -> dict[str, object]:
    rc, out, err = run(capsys, "triangulations", *argv, "--json")
    assert rc == 0, err
    assert err == ""  # quiet under --json
    assert out.count("\n") == 1  # one line
    data = json.loads(out)
    assert isinstance(data, dict)
    seconds = data.pop("seconds")  # measured, not part of the answer
    assert isinstance(seconds, float) and 0 <= seconds < 600
    return data


@pytest.mark.parametrize(
    ("config", "fine", "expected"),
    [
        (DATA / "pentagon_center.json", False, 16),
        (DATA / "pentagon_center.json", True, 11),
        (DATA / "pentagon_center.txt", False, 16),
        (DATA / "pentagon_center.topcom", True, 11),
        (DATA / "hexagon.json", False, 14),
        (DATA / "hexagon.json", True, 14),
        (DATA / "hexagon_homogeneous.dat", False, 14),
    ],
)
def test_triangulation_counts(
    capsys: pytest.CaptureFixture[str], config: Path, fine: bool, expected: int
) -> None:
    flags = ["--fine"] if fine else []
    counted = _tri_json(capsys, str(config), *flags, "--count")
    assert counted == {"count": expected}
    listed = _tri_json(capsys, str(config), *flags)
    assert set(listed) == {"count", "triangulations"}
    assert listed["count"] == expected
    assert isinstance(listed["triangulations"], list)
    assert len(listed["triangulations"]) == expected


def test_triangulation_count_of_a_named_configuration(capsys: pytest.CaptureFixture[str]) -> None:
    # needs geometry/named.py (another engineer's module)
    assert _tri_json(capsys, "pentagon-center", "--count") == {"count": 16}
    assert _tri_json(capsys, "pentagon-center", "--count", "--fine") == {"count": 11}
    assert _tri_json(capsys, "convex:6", "--count") == {"count": 14}


@pytest.mark.parametrize("fine", [False, True])
def test_triangulations_json_structure(capsys: pytest.CaptureFixture[str], fine: bool) -> None:
    path = DATA / "pentagon_center.json"
    A = read_configuration(path)
    data = _tri_json(capsys, str(path), *(["--fine"] if fine else []))
    tris = data["triangulations"]
    assert isinstance(tris, list)
    assert tris == sorted(tris)
    assert len({json.dumps(t) for t in tris}) == len(tris)  # distinct
    hull_volume = Fraction(42)  # 2 * area of the pentagon (0,0),(4,0),(5,3),(2,5),(-1,3)
    uses_center = 0
    for t in tris:
        assert t == sorted(t)
        for s in t:
            assert len(s) == 3 and s == sorted(s)
            assert all(isinstance(i, int) and 0 <= i < A.n for i in s)
        # the simplices tile the hull: normalized volumes add up exactly
        assert sum(A.normalized_volume(tuple(s)) for s in t) == hull_volume
        used = {i for s in t for i in s}
        # Euler: a triangulation of a planar set with h boundary points has 2u - h - 2 triangles
        assert len(t) == 2 * len(used) - 5 - 2
        uses_center += 5 in used
    assert uses_center == 11  # the 5 others are the triangulations of the pentagon (C_3)
    assert len(tris) == (11 if fine else 16)


def test_triangulation_indices_follow_the_input_order(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    A = read_configuration(DATA / "pentagon_center.json")
    perm = [5, 2, 0, 4, 1, 3]  # new point k is old point perm[k]
    f = tmp_path / "permuted.txt"
    f.write_text("\n".join(" ".join(str(x) for x in A.points[i]) for i in perm) + "\n")
    old = _tri_json(capsys, str(DATA / "pentagon_center.json"))["triangulations"]
    new = _tri_json(capsys, str(f))["triangulations"]
    assert isinstance(old, list) and isinstance(new, list)
    relabelled = sorted(sorted(sorted(perm[i] for i in s) for s in t) for t in new)
    assert relabelled == old


def test_triangulations_readable_output(capsys: pytest.CaptureFixture[str]) -> None:
    rc, out, _ = run(capsys, "triangulations", str(DATA / "pentagon_center.txt"), "--fine")
    assert rc == 0
    lines = out.splitlines()
    assert lines[0] == "pentagon-center: 6 points in R^2"
    assert re.fullmatch(r"11 fine triangulations \(using every point\) in \d+\.\d\d s", lines[1])
    assert len(lines) == 2 + 11
    assert lines[2].startswith(" 1: [")
    rc, out, _ = run(capsys, "triangulations", str(DATA / "hexagon.json"), "--count")
    assert out.splitlines()[0] == "hexagon: 6 points in R^2"
    assert out.splitlines()[1].startswith("14 triangulations in ")


def test_triangulations_of_the_3_cube(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    f = tmp_path / "cube.txt"
    f.write_text("".join(f"{x} {y} {z}\n" for x in (0, 1) for y in (0, 1) for z in (0, 1)))
    assert _tri_json(capsys, str(f), "--count") == {"count": 74}


# ---------------------------------------------------------------------------- info
def _info(capsys: pytest.CaptureFixture[str], path: Path | str) -> dict[str, object]:
    rc, out, err = run(capsys, "info", str(path), "--json")
    assert rc == 0, err
    assert out.count("\n") == 1
    data = json.loads(out)
    assert isinstance(data, dict)
    seconds = data.pop("seconds")  # measured, not part of the answer
    assert isinstance(seconds, float) and 0 <= seconds < 600
    return data


def test_info_pentagon_center(capsys: pytest.CaptureFixture[str]) -> None:
    info = _info(capsys, DATA / "pentagon_center.json")
    assert info == {
        "name": "pentagon-center",
        "n": 6,
        "d": 2,
        "affine_dimension": 2,
        "full_dimensional": True,
        "general_position": True,
        "general_position_witness": None,
        "hull_facets": [[0, 1], [0, 4], [1, 2], [2, 3], [3, 4]],
        "hull_vertices": [0, 1, 2, 3, 4],
        "hull_volume": "42",
        "d_simplices": 20,  # C(6, 3), no three points collinear
        "empty_d_simplices": 15,  # the 5 triangles (i, i+1, i+3) contain the center
    }


def test_info_degenerate_square_and_readable_output(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    f = tmp_path / "square.txt"
    f.write_text("0 0\n2 0\n2 2\n0 2\n1 1\n1 0\n")
    info = _info(capsys, f)
    assert info["general_position"] is False
    assert info["general_position_witness"] == [0, 1, 5]
    assert info["hull_facets"] == [[0, 1, 5], [0, 3], [1, 2], [2, 3]]
    assert info["hull_vertices"] == [0, 1, 2, 3]
    assert info["hull_volume"] == "8"
    # C(6,3) = 20 minus the collinear triples {0,2,4}, {1,3,4}, {0,1,5}
    assert info["d_simplices"] == 17
    rc, out, _ = run(capsys, "info", str(f))
    assert rc == 0
    assert "general position:   no (points 0 (0, 0), 1 (2, 0), 5 (1, 0) lie on a common" in out
    assert "hull volume:        8 (normalized, d! vol)" in out


def test_info_of_the_3_cube(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    f = tmp_path / "cube.json"
    pts = [[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)]
    f.write_text(json.dumps({"name": "cube", "points": pts}))
    info = _info(capsys, f)
    assert info["hull_volume"] == "6"  # 3! * 1
    assert isinstance(info["hull_facets"], list) and len(info["hull_facets"]) == 6
    assert all(len(facet) == 4 for facet in info["hull_facets"])
    assert info["d_simplices"] == 58  # 70 4-subsets minus 12 coplanar ones
    assert info["empty_d_simplices"] == 58
    assert info["general_position"] is False


def test_info_of_a_lower_dimensional_configuration(capsys: pytest.CaptureFixture[str]) -> None:
    info = _info(capsys, BAD / "collinear.txt")
    assert info["affine_dimension"] == 1
    assert info["full_dimensional"] is False
    assert info["hull_facets"] is None and info["hull_volume"] is None
    assert info["d_simplices"] == 0 and info["empty_d_simplices"] == 0


# ---------------------------------------------------------------------------- convert
@pytest.mark.parametrize("to", ["json", "text", "topcom"])
@pytest.mark.parametrize(
    "source",
    ["pentagon_center.json", "pentagon_center.txt", "hexagon_homogeneous.dat", "rational.json"],
)
def test_convert_round_trip(capsys: pytest.CaptureFixture[str], tmp_path: Path, source: str, to: str) -> None:
    A = read_configuration(DATA / source)
    rc, out, _ = run(capsys, "convert", str(DATA / source), "--to", to)
    assert rc == 0
    f = tmp_path / {"json": "a.json", "text": "a.txt", "topcom": "a.topcom"}[to]
    f.write_text(out)
    assert read_configuration(f).points == A.points
    # and through an output file whose extension gives the format
    g = tmp_path / f"b{f.suffix}"
    assert run(capsys, "convert", str(DATA / source), "-o", str(g))[0] == 0
    assert g.read_text() == out


def test_convert_json_floats_with_the_floats_option(capsys: pytest.CaptureFixture[str]) -> None:
    rc, out, _ = run(capsys, "convert", str(BAD / "floats.json"), "--floats", "--to", "json")
    assert rc == 0
    assert json.loads(out)["points"] == [["0", "0"], ["1", "0"], ["1/2", "1"]]


# ---------------------------------------------------------------------------- progress
def test_progress_bar_is_silent_when_disabled_or_not_a_tty(
    capsys: pytest.CaptureFixture[str],
) -> None:
    with progress_bar(total=4, desc="x", enabled=False) as bar:
        bar.update(3)
        bar.update()
        bar.set_postfix(found=1)
        bar.set_description("y")
        bar.set_postfix_str("claim TI-1")
    assert isinstance(bar, NoProgress)
    assert bar.n == 4 and bar.postfix == {"found": 1} and bar.desc == "y"
    assert bar.postfix_str == "claim TI-1"
    assert isinstance(progress_bar(total=4), NoProgress)  # stderr is captured: not a TTY
    assert capsys.readouterr().err == ""
    args = argparse.Namespace(json=True)
    assert isinstance(cli.progress_for(args), NoProgress)


def test_progress_bar_enabled_is_a_tqdm_bar(capsys: pytest.CaptureFixture[str]) -> None:
    from tqdm import tqdm

    with progress_bar(total=2, desc="counting", enabled=True) as bar:
        bar.update(2)
        bar.set_postfix(k=1)
        bar.set_postfix_str("s")
    assert isinstance(bar, tqdm)
    assert "counting" in capsys.readouterr().err


# ---------------------------------------------------------------------------- subprocesses
def test_exe_version() -> None:
    p = run_exe("--version")
    assert p.returncode == 0
    assert p.stdout.strip() == f"tripoly {tripoly.__version__}"


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["triangulations", str(BAD / "ragged.txt")], "ragged rows"),
        (["info", str(BAD / "floats.json")], "JSON float 0.5 refused"),
        (["triangulations", str(BAD / "collinear.txt")], "lower-dimensional configuration"),
        (["info", str(DATA / "hexagon.json"), "--nope"], "unrecognized arguments: --nope"),
    ],
)
def test_exe_bad_input(argv: list[str], message: str) -> None:
    p = run_exe(*argv)
    assert p.returncode == 2
    assert p.stdout == ""
    assert_one_line_error(p.stderr, message)


def test_exe_stdin_convert() -> None:
    p = run_exe("convert", "-", "--to", "json", stdin="[[0,0,1],[2,0,2],[0,1/2,1]]\n")
    assert p.returncode == 0, p.stderr
    assert json.loads(p.stdout)["points"] == [["0", "0"], ["1", "0"], ["0", "1/2"]]


def test_python_dash_m() -> None:
    p = subprocess.run(
        [sys.executable, "-m", "tripoly", "info", str(DATA / "hexagon.json"), "--json"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert p.returncode == 0, p.stderr
    assert json.loads(p.stdout)["hull_volume"] == "6"


def test_exe_triangulations() -> None:
    p = run_exe("triangulations", str(DATA / "pentagon_center.json"), "--json")
    assert p.returncode == 0, p.stderr
    assert p.stderr == ""
    data = json.loads(p.stdout)
    assert data["count"] == 16 and len(data["triangulations"]) == 16
    p = run_exe(
        "triangulations",
        "-",
        "--fine",
        "--count",
        stdin=(DATA / "pentagon_center.topcom").read_text(),
    )
    assert p.returncode == 0, p.stderr
    assert p.stdout.splitlines()[-1].startswith("11 fine triangulations (using every point) in ")


# ---------------------------------------------------------------------------- TOPCOM
TOPCOM_CASES: dict[str, list[list[Any]]] = {
    "pentagon-center": [[0, 0], [4, 0], [5, 3], [2, 5], [-1, 3], [2, 2]],
    "hexagon": [[0, 0], [1, 0], [2, 1], [2, 2], [1, 2], [0, 1]],
    "square-center-edge": [[0, 0], [2, 0], [2, 2], [0, 2], [1, 1], [1, 0]],
    "grid-3x3": [[x, y] for x in range(3) for y in range(3)],
    "rational-heptagon": [
        [0, 0],
        ["1/2", 0],
        [1, "1/3"],
        [1, 1],
        ["1/2", "3/2"],
        [0, 1],
        ["1/3", "1/2"],
    ],
}


@pytest.mark.topcom
@pytest.mark.parametrize("fine", [False, True])
@pytest.mark.parametrize("name", list(TOPCOM_CASES))
def test_counts_agree_with_topcom(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, name: str, fine: bool
) -> None:
    program = "topcom-points2nallfinetriangs" if fine else "topcom-points2nalltriangs"
    if shutil.which(program) is None:
        pytest.skip(f"{program} (TOPCOM) is not installed")
    A = PointConfiguration(TOPCOM_CASES[name], name=name)
    f = tmp_path / f"{name}.json"
    f.write_text(json.dumps(A.to_json_dict()))
    rc, homogeneous, _ = run(capsys, "convert", str(f), "--to", "topcom")
    assert rc == 0
    p = subprocess.run([program], input=homogeneous, capture_output=True, text=True, timeout=120)
    expected = int(p.stdout.split()[-1])
    flags = ["--fine"] if fine else []
    assert _tri_json(capsys, str(f), "--count", *flags) == {"count": expected}


@pytest.mark.parametrize(
    "opts, message",
    [
        (("--time-limit", "-5"), "positive number of seconds"),
        (("--time-limit", "0"), "positive number of seconds"),
        (("--threads", "0"), "positive integer"),
    ],
)
def test_mwt_rejects_bad_limits(
    capsys: pytest.CaptureFixture[str], opts: tuple[str, ...], message: str
) -> None:
    code, _, err = run(capsys, "mwt", "pentagon-center", *opts)
    assert code == 2 and message in err


def test_verify_rejects_malformed_fields_and_formats(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    """A field of the wrong type is malformed (exit 2, one line), not an internal error;
    so is an unknown format or verdict."""
    from proofs.verifier import verify

    code, _, _ = run(capsys, "reproduce", "--only", "TI-pentagon", "--certificates", str(tmp_path))
    assert code == 0
    cert = json.loads((tmp_path / "TI-pentagon.json").read_text())
    assert verify(cert).startswith("20 triangles")
    for change in ("format", "verdict"):
        bad = copy.deepcopy(cert)
        bad[change] = "tripoly-certificate/9" if change == "format" else "maybe"
        with pytest.raises(MalformedCertificate):
            verify(bad)
    p = tmp_path / "bad.json"
    text = json.dumps(cert)
    bad_text, k = re.subn(r'"rhs": "?\d+"?', '"rhs": "abc"', text, count=1)
    assert k == 1
    p.write_text(bad_text)
    code, _, err = run(capsys, "verify", str(p))
    assert code == 2 and "abc" in err and "internal error" not in err


def test_overflowing_float_and_missing_write_directory(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    big = tmp_path / "big.json"
    big.write_text('{"points": [[1e400, 0], [1, 0], [0, 1]]}')
    code, _, err = run(capsys, "info", str(big), "--floats")
    assert code == 2 and "not a finite double" in err
    code, _, err = run(
        capsys, "formulation", "2", "pentagon-center", "--write", str(tmp_path / "no" / "x.lp")
    )
    assert code == 2 and "does not exist" in err
