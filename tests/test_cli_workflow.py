"""The command line end to end (issue #16): bounded checks, output that scales, ``check``.

``--max-seconds`` exits 3 with one line, text output summarizes beyond ``--limit``,
``--json`` is one line with a measured ``seconds``, and ``tripoly check`` takes the input
options of the other commands, documents its exit codes and refuses degenerate input.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import pytest

from tripoly import cli


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    rc = cli.main(list(argv))
    cap = capsys.readouterr()
    return rc, cap.out, cap.err


def _parser_of(command: str) -> object:
    parser = cli.build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    return sub.choices[command]  # type: ignore[index]


# ---------------------------------------------------------------------------- check
def test_check_help_documents_every_option_and_the_exit_codes(capsys: pytest.CaptureFixture[str]) -> None:
    p = _parser_of("check")
    for action in p._actions:  # type: ignore[attr-defined]
        assert action.help, f"check option {action.option_strings or action.dest} has no help"
    rc, out, _ = run(capsys, "check", "--help")
    text = " ".join(out.split())
    assert rc == 0
    assert "--from" in text and "--floats" in text and "--max-seconds" in text and "--limit" in text
    assert "1 refuted" in text and "2 bad input" in text and "3 --max-seconds reached" in text
    readme = (Path(__file__).parents[1] / "README.md").read_text()
    assert "tripoly check" in readme and "1 refuted" in readme


def test_check_json_is_one_line_with_measured_seconds(capsys: pytest.CaptureFixture[str]) -> None:
    t0 = time.perf_counter()
    rc, out, err = run(capsys, "check", "p2-in-p0", "pentagon-center", "--json")
    wall = time.perf_counter() - t0
    assert rc == 0 and err == ""
    assert out.count("\n") == 1
    r = json.loads(out)
    assert (
        r["claim"] == "TI-prop3" and r["verdict"] == "holds-on-instances"
    )  # TI Prop. 3 on one instance (#15)
    assert r["numbers"]["dsimplices"] == 20 and r["numbers"]["p0_pairs"] == 115  # C(6,3); TI Prop. 3
    assert 0.01 < r["seconds"] <= wall + 0.01  # measured: 138 exact LPs are not free


def test_check_refuted_exits_1(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    # KITT §3.1: without cuts P_rel of the convex hexagon has fractional vertices
    cert = tmp_path / "c.json"
    rc, out, _ = run(
        capsys,
        "check",
        "integral-with-cuts",
        "convex:6",
        "--polytope",
        "P_rel",
        "--json",
        "--certificate",
        str(cert),
    )
    r = json.loads(out)
    assert rc == 1 and r["verdict"] == "refuted" and r["certificate_file"] == str(cert)
    assert r["numbers"]["fractional_vertices"] > 0 and r["numbers"]["integral"] is False
    rc, out, _ = run(capsys, "verify", str(cert))
    assert rc == 0 and "VALID" in out  # the independent verifier confirms the fractional vertex
    # with the clique, odd-cycle and convex polygon cuts it is integral (KITT-hexagon): exit 0
    rc, out, _ = run(capsys, "check", "integral-with-cuts", "convex:6", "--polytope", "P_rel",
                     "--cuts", "clique,odd-cycle,convex-polygon", "--json")  # fmt: skip
    assert rc == 0 and json.loads(out)["verdict"] == "verified"


def test_check_input_options_and_degenerate_input(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    f = tmp_path / "floats.json"
    f.write_text(json.dumps({"points": [[0.0, 0.0], [4.0, 0.0], [0.5, 3.0], [1.25, 1.0]]}))
    rc, _, err = run(capsys, "check", "p2-in-p0", str(f))
    assert rc == 2 and "--floats" in err
    rc, out, _ = run(capsys, "check", "p2-in-p0", str(f), "--floats", "--json")
    assert rc == 0 and json.loads(out)["numbers"]["dsimplices"] == 4  # C(4,3)
    txt = tmp_path / "pts.dat"
    txt.write_text("0 0\n4 0\n0 4\n1 1\n")
    rc, out, _ = run(capsys, "check", "p2-in-p0", str(txt), "--from", "text", "--json")
    assert rc == 0 and json.loads(out)["numbers"]["n"] == 4
    for points in ([[0, 0], [1, 1], [2, 2]], [[0, 0]]):
        g = tmp_path / "bad.json"
        g.write_text(json.dumps({"points": points}))
        rc, out, err = run(capsys, "check", "p2-in-p0", str(g))
        assert rc == 2 and err.startswith("tripoly: error:") and err.count("\n") == 1 and out == ""


def test_check_certificate_when_inconclusive_says_so(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    sq = tmp_path / "sq.json"
    sq.write_text(json.dumps({"points": [[0, 0], [2, 0], [2, 2], [0, 2], [1, 1]]}))
    cert = tmp_path / "c.json"
    rc, out, err = run(capsys, "check", "p2-in-p0", str(sq), "--certificate", str(cert))
    assert rc == 0 and "inconclusive" in out and not cert.exists()
    assert f"no certificate written to {cert}" in err and "general position" in err
    rc, out, err = run(capsys, "check", "p2-in-p0", "pentagon-center", "--certificate", str(cert))
    assert rc == 0 and cert.exists() and f"certificate written to {cert}" in out


def test_check_max_seconds_exits_3(capsys: pytest.CaptureFixture[str]) -> None:
    t0 = time.perf_counter()
    rc, out, err = run(
        capsys, "check", "integral-with-cuts", "convex:7", "--polytope", "P_rel", "--max-seconds", "1"
    )
    assert rc == 3 and out == "" and err.count("\n") == 1
    assert "time limit reached: check integral-with-cuts did not finish in 1 s" in err
    assert time.perf_counter() - t0 < 30
    rc, _, err = run(capsys, "check", "p2-in-p0", "pentagon-center", "--max-seconds", "0")
    assert rc == 2 and "--max-seconds must be positive" in err


def test_check_text_output_summarizes_numbers(capsys: pytest.CaptureFixture[str]) -> None:
    rc, out, _ = run(capsys, "check", "p2-in-p0", "pentagon-center", "--limit", "3")
    lines = out.splitlines()
    assert rc == 0 and lines[0].startswith("TI-prop3: holds-on-instances (")
    assert lines[1:4] == ["  d: 2", "  n: 6", "  dsimplices: 20"]
    assert lines[4] == "... 5 more numbers not shown (--limit 0 lists all, --json gives everything)"


# ---------------------------------------------------------------------------- other commands
def test_triangulations_limit_and_max_seconds(capsys: pytest.CaptureFixture[str]) -> None:
    rc, out, _ = run(capsys, "triangulations", "convex:8")  # Catalan C6 = 132
    lines = out.splitlines()
    assert rc == 0 and lines[1].startswith("132 triangulations in ")
    assert len(lines) == 2 + 20 + 1
    assert lines[-1] == "... 112 more triangulations not shown (--limit 0 lists all, --json gives everything)"
    rc, out, _ = run(capsys, "triangulations", "convex:8", "--limit", "0")
    assert len(out.splitlines()) == 2 + 132
    rc, out, err = run(capsys, "triangulations", "convex:14", "--max-seconds", "1")  # C12 = 208012
    assert rc == 3 and out == "" and "did not finish in 1 s (--max-seconds); try --count" in err
    rc, out, _ = run(capsys, "triangulations", "convex:14", "--count", "--json", "--max-seconds", "60")
    assert rc == 0 and json.loads(out)["count"] == 208012


def test_info_limit(capsys: pytest.CaptureFixture[str]) -> None:
    rc, out, _ = run(capsys, "info", "convex:30", "--limit", "4")
    hull = next(line for line in out.splitlines() if line.startswith("hull vertices:"))
    assert rc == 0 and hull.split() == ["hull", "vertices:", "30:", "0", "1", "2", "3", "...", "(26", "more;", "--limit", "0", "lists", "all)"]  # fmt: skip
    rc, out, _ = run(capsys, "info", "convex:30", "--limit", "0")
    hull = next(line for line in out.splitlines() if line.startswith("hull vertices:"))
    assert hull.split()[2:] == ["30:", *map(str, range(30))]
    rc, out, _ = run(capsys, "info", "convex:30", "--json")
    assert out.count("\n") == 1 and len(json.loads(out)["hull_vertices"]) == 30


def test_formulation_json_seconds_and_max_seconds(capsys: pytest.CaptureFixture[str]) -> None:
    rc, out, _ = run(capsys, "formulation", "2", "convex:8", "--json", "--max-seconds", "60")
    r = json.loads(out)
    assert rc == 0 and out.count("\n") == 1
    assert r["variables"] == 56 and r["equations"] == 28  # C(8,3) triangles, C(8,2) edges
    assert isinstance(r["seconds"], float) and r["seconds"] >= 0


def test_reproduce_json_is_one_line(capsys: pytest.CaptureFixture[str]) -> None:
    rc, out, _ = run(capsys, "reproduce", "--only", "TI-prop1", "--json")
    assert rc == 0 and out.count("\n") == 1
    (r,) = json.loads(out)
    assert r["claim"] == "TI-prop1" and r["verdict"] == "holds-on-instances"
    assert r["numbers"]["disagreements"] == 0 and r["numbers"]["pairs"] > 0
