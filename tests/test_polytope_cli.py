"""``tripoly polytope``: --backend, --no-vertices, --max-seconds (exit code 3).

Reference values: pentagon+center P2 has 17 vertices, 16 integral, dimension 10 and 15
facets (Tajima-Imai §2.5; polymake 4.6 agrees, tests/test_polymake.py); the convex hexagon's
diagonal polytope with clique, odd-cycle and convex-polygon cuts has 45 integral vertices
(Kyoda et al.); P0 of pentagon-center is 156 rows (40 bounds, 115 crossing pairs, the volume
equation) in R^20 and has tens of thousands of vertices, far more than a 1 s budget allows.
"""

from __future__ import annotations

import json
import os
import re
import time
from fractions import Fraction as F  # noqa: N817

import pytest

import tripoly.cli as cli
from geometry.errors import InvalidConfiguration, NotInGeneralPosition, SolverFailed
from geometry.named import convex_polygon, pentagon_center
from polytopes.constraint import Constraint
from polytopes.lrs import EnumerationTimeout, choose_backend, lrs_available
from polytopes.polytope import Polytope
from tripoly.commands.polytope import build_polytope, h_summary
from tripoly.timelimit import run_limited

needs_lrs = pytest.mark.skipif(not lrs_available(), reason="lrs (lrslib) is not installed")


def run(capsys, *argv):
    rc = cli.main(list(argv))
    out, err = capsys.readouterr()
    return rc, out, err


def one_line_error(err: str, pattern: str) -> None:
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("tripoly: error: "), err
    assert "Traceback" not in err and re.search(pattern, lines[0]), err


# ------------------------------------------------------------------------------ backend
@needs_lrs
@pytest.mark.parametrize(
    ("args", "n_vertices", "n_integral"),
    [
        (["P2", "pentagon-center", "--facets"], 17, 16),
        (["P2", "pentagon-center", "--fine"], 12, 11),
        (["P_rel", "convex:6", "--cuts", "clique,odd-cycle,convex-polygon"], 45, 45),
        (["P_ind", "convex:6", "--facets"], 45, 45),
    ],
)
def test_lrs_backend_prints_what_cdd_prints(capsys, args, n_vertices, n_integral):
    rc, out_cdd, _ = run(capsys, "polytope", *args, "--json")
    assert rc == 0
    rc, out_lrs, err = run(capsys, "polytope", *args, "--json", "--backend", "lrs")
    assert rc == 0 and err == ""
    a, b = json.loads(out_cdd), json.loads(out_lrs)
    assert (a.pop("backend"), b.pop("backend")) == ("cdd", "lrs")
    assert a == b
    assert a["n_vertices"] == n_vertices and a["n_integral_vertices"] == n_integral


def test_auto_backend_follows_the_measured_rule(capsys):
    rc, out, _ = run(capsys, "polytope", "P2", "pentagon-center", "--json", "--backend", "auto")
    assert rc == 0
    assert json.loads(out)["backend"] == choose_backend(build_polytope("P2", pentagon_center()))


def test_lrs_missing_is_one_line_exit_1(capsys, monkeypatch):
    monkeypatch.setenv("TRIPOLY_LRS", "no-lrs-here")
    rc, out, err = run(capsys, "polytope", "P2", "pentagon-center", "--backend", "lrs")
    assert rc == 1 and out == ""
    assert err.startswith("tripoly: error: solver failed:") and "not on PATH" in err
    assert len(err.splitlines()) == 1


def test_unknown_backend_is_usage_error(capsys):
    rc, _, err = run(capsys, "polytope", "P2", "pentagon-center", "--backend", "polymake")
    assert rc == 2
    one_line_error(err, "invalid choice: 'polymake'")


# ---------------------------------------------------------------------------- --no-vertices
def test_no_vertices_on_p0_pentagon_center_is_fast(capsys):
    t0 = time.perf_counter()
    rc, out, _ = run(capsys, "polytope", "P0", "pentagon-center", "--no-vertices", "--json")
    assert rc == 0 and time.perf_counter() - t0 < 10
    info = json.loads(out)
    assert info["n_constraints"] == 156 and info["ambient_dimension"] == 20
    assert info["n_equations"] == 1 and info["n_implicit_equations"] == 0
    assert info["dimension"] == 19 and info["given"] == "H"
    assert "vertices" not in info and "n_vertices" not in info
    rc, out, _ = run(capsys, "polytope", "P0", "pentagon-center", "--no-vertices")
    assert rc == 0
    assert "dimension: 19" in out and "constraints: 156" in out and "not enumerated" in out


@pytest.mark.parametrize(
    ("name", "spec", "cuts"),
    [
        ("P2", "pentagon-center", []),
        ("P2", "grid:2x3", []),
        ("P0", "convex:5", []),
        ("P1prime", "convex:4", []),
        ("P_rel", "convex:6", ["clique", "odd-cycle"]),
    ],
)
def test_no_vertices_dimension_matches_enumeration(name, spec, cuts):
    from tripoly.io import load_configuration

    P = build_polytope(name, load_configuration(spec), None, cuts)
    s = h_summary(P, name)
    V = Polytope.from_v(P.labels, P.vertices, P.rays, P.lines)  # dimension from the vertices
    assert s["dimension"] == V.dimension == P.dimension
    assert s["n_implicit_equations"] + s["n_equations"] >= len(P.equations)


def test_no_vertices_implicit_equations_and_empty():
    labels = ("x", "y", "z")
    rows = [
        Constraint((F(-1), F(0), F(0)), F(0)),
        Constraint((F(1), F(0), F(0)), F(0)),
        Constraint((F(0), F(1), F(1)), F(1)),
    ]
    s = h_summary(Polytope.from_h(labels, rows), "flat")
    assert s["n_implicit_equations"] == 2 and s["dimension"] == 2  # x = 0 from two rows
    empty = Polytope.from_h(
        labels, [Constraint((F(1), F(0), F(0)), F(-1)), Constraint((F(-1), F(0), F(0)), F(0))]
    )
    assert h_summary(empty, "empty")["dimension"] == -1 == empty.dimension


def test_no_vertices_with_facets_and_v_polytopes(capsys):
    rc, out, _ = run(capsys, "polytope", "P2", "pentagon-center", "--no-vertices", "--facets", "--json")
    info = json.loads(out)
    assert rc == 0 and info["dimension"] == 10 and info["n_facets"] == 15
    rc, out, _ = run(capsys, "polytope", "P_ind", "convex:6", "--no-vertices", "--json")
    info = json.loads(out)
    assert rc == 0 and info["given"] == "V" and info["n_points"] == 45 and info["dimension"] == 9
    rc, out, _ = run(capsys, "polytope", "P_ind", "convex:6", "--no-vertices")
    assert rc == 0 and "given by 45 points" in out


# ---------------------------------------------------------------------------- --max-seconds
@pytest.mark.parametrize("backend", ["cdd", pytest.param("lrs", marks=needs_lrs)])
def test_max_seconds_stops_p0_pentagon_center(capsys, backend):
    t0 = time.perf_counter()
    rc, out, err = run(
        capsys, "polytope", "P0", "pentagon-center", "--max-seconds", "1", "--json", "--backend", backend
    )
    assert rc == 3 and out == ""
    assert time.perf_counter() - t0 < 15
    one_line_error(err, rf"the {backend} enumeration of P0 of pentagon-center did not finish in 1 s")
    assert "--no-vertices" in err


@needs_lrs
def test_max_seconds_leaves_no_lrs_behind(capsys, tmp_path, monkeypatch):
    """SIGTERM reaches lrs (same process group) and the child removes lrs's temporary files."""
    monkeypatch.setenv("TMPDIR", str(tmp_path))
    import tempfile

    monkeypatch.setattr(tempfile, "tempdir", None)
    rc, _, _ = run(capsys, "polytope", "P0", "pentagon-center", "--max-seconds", "1", "--backend", "lrs")
    assert rc == 3
    deadline = time.time() + 5
    while any(tmp_path.iterdir()) and time.time() < deadline:
        time.sleep(0.1)
    assert not list(tmp_path.iterdir())
    with os.popen("ps -eo args") as ps:
        assert not [ln for ln in ps if str(tmp_path) in ln]


def test_max_seconds_finishing_gives_the_same_output(capsys):
    rc, plain, _ = run(capsys, "polytope", "P2", "pentagon-center", "--json", "--facets")
    rc2, limited, err = run(
        capsys, "polytope", "P2", "pentagon-center", "--json", "--facets", "--max-seconds", "60"
    )
    assert rc == rc2 == 0 and err == "" and json.loads(plain) == json.loads(limited)
    rc, out, _ = run(
        capsys, "polytope", "P_rel", "convex:6", "--cuts", "clique,odd-cycle", "--max-seconds", "60"
    )
    assert rc == 0 and "fractional:" in out


def test_max_seconds_child_errors_keep_their_exit_code(capsys):
    rc, _, err = run(
        capsys, "polytope", "P2", "pentagon-center", "--cuts", "dominance", "--max-seconds", "30"
    )
    assert rc == 2
    one_line_error(err, "not defined on triangle coordinates")


@pytest.mark.parametrize("value", ["0", "-1", "abc", "inf", "nan"])
def test_max_seconds_must_be_positive(capsys, value):
    rc, _, err = run(capsys, "polytope", "P2", "pentagon-center", "--max-seconds", value)
    assert rc == 2
    one_line_error(err, "--max-seconds|number of seconds")


def test_run_limited_transports_errors_and_results():
    assert run_limited(lambda: sorted(convex_polygon(5).points), 30) == sorted(convex_polygon(5).points)

    def bad():
        raise NotInGeneralPosition("three collinear points", (0, 1, 2))

    with pytest.raises(NotInGeneralPosition, match="three collinear"):
        run_limited(bad, 30)

    def boom():
        raise KeyError("x")

    with pytest.raises(SolverFailed, match="KeyError"):
        run_limited(boom, 30)

    def invalid():
        raise InvalidConfiguration("bad input")

    with pytest.raises(InvalidConfiguration, match="bad input"):
        run_limited(invalid, 30)
    with pytest.raises(EnumerationTimeout, match=r"did not finish in 0\.2 s"):
        run_limited(lambda: time.sleep(30), 0.2)
