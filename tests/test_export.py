"""Exports (``tripoly polytope --write``), trusted re-imports and fast containment.

Reference values: P2 of the 3x3 grid has 1,459 vertices (cddlib; issue 16: reading them
back from an ``.ext`` and calling ``P.contains(Q)`` did not finish in 95 s); P2 of
pentagon+center has 17 vertices and 15 facets in dimension 10 (Tajima-Imai §2.5).
"""

from __future__ import annotations

import json
import shutil
import subprocess
import time
from fractions import Fraction as F  # noqa: N817

import pytest

import tripoly.cli as cli
from geometry.errors import InvalidConfiguration
from geometry.named import convex_polygon, grid, pentagon_center
from polytopes.builders import P2
from polytopes.constraint import Constraint
from polytopes.io import export_format, from_cdd, read_polytope, to_ext, write_polytope
from polytopes.normaliz import normaliz_available
from polytopes.polytope import Polytope


@pytest.mark.parametrize("ext", [".ine", ".ext", ".json"])
def test_round_trip_trusted_and_untrusted(tmp_path, ext):
    P = P2(pentagon_center())
    path = write_polytope(P, tmp_path / f"p{ext}")
    for trusted in (False, True):
        Q = read_polytope(path, trusted=trusted)
        assert Q.labels == P.labels
        assert Q.vertices == P.vertices and Q.facets == P.facets
        assert Q.dimension == 10 and len(Q.facet_inequalities) == 15
        assert Q.equals(P)


def test_trusted_skips_redundancy_removal(tmp_path):
    P = P2(pentagon_center())
    write_polytope(P, tmp_path / "p.ext")
    write_polytope(P, tmp_path / "p.ine")
    V = read_polytope(tmp_path / "p.ext", trusted=True)
    assert V.has_vrep and V._cache.get("trusted")  # vertices known without cdd
    H = read_polytope(tmp_path / "p.ine", trusted=True)
    assert "facets" in H._cache and H.facets == P.facets  # names kept, no LP
    both = read_polytope(write_polytope(P, tmp_path / "p.json"), trusted=True)
    assert both.has_vrep and "facets" in both._cache  # polymake file with both sides


def test_trusted_is_ignored_without_the_claim():
    sq = Polytope.from_v("xy", [(0, 0), (1, 0), (0, 1), (1, 1), ("1/2", "1/2")])
    text = to_ext(sq)  # the given points, one redundant: not marked irredundant
    assert "tripoly-irredundant" not in text
    Q = from_cdd(text, trusted=True)
    assert len(Q.vertices) == 4 and not Q._cache.get("trusted")
    assert "tripoly-irredundant" in to_ext(sq, vertices=True)


def test_json_has_polymake_irredundant_properties(tmp_path):
    P = P2(pentagon_center())
    data = json.loads(write_polytope(P, tmp_path / "p.json").read_text())
    assert len(data["FACETS"]) == 15 and len(data["AFFINE_HULL"]) == len(P.equations)
    assert len(data["VERTICES"]) == 17 and data["LINEALITY_SPACE"] == []
    assert data["_tripoly"]["irredundant"] is True


def test_lp_export(tmp_path):
    P = P2(pentagon_center())
    text = write_polytope(P, tmp_path / "p.lp").read_text()
    assert text.count(" c") >= len(P.facets) and "Subject To" in text
    assert sum(1 for ln in text.splitlines() if ln.startswith(" c") and " = " in ln) == len(P.equations)


def test_bad_extensions(tmp_path):
    with pytest.raises(InvalidConfiguration, match=r"cannot tell the format of 'p\.txt'"):
        export_format("p.txt")
    with pytest.raises(InvalidConfiguration, match="written, not read"):
        read_polytope(tmp_path / "p.lp")
    with pytest.raises(InvalidConfiguration, match="cannot read"):
        read_polytope(tmp_path / "missing.ext")
    with pytest.raises(InvalidConfiguration, match="cannot write"):
        write_polytope(P2(pentagon_center()), tmp_path / "no" / "dir" / "p.ine")


# --------------------------------------------------------------------------- containment
def test_contains_uses_given_points_and_returns_a_vertex_witness():
    sq = Polytope.from_h("xy", [Constraint((F(1), F(0)), F(1)), Constraint((F(0), F(1)), F(1))])
    Q = Polytope.from_v("xy", [(0, 0), ("1/2", "1/2"), (2, 0), (2, 0), (1, 0), ("3/2", 0)])
    w = sq.non_containment_witness(Q)
    assert w is not None and w.point == (2, 0) and w.kind == "vertex"  # a vertex, not 3/2
    inside = Polytope.from_v("xy", [(0, 0), ("1/2", "1/2"), (1, 1), (0, 1)])
    assert sq.contains(inside) and "vrep" not in inside._cache  # no redundancy removal ran
    eq = Polytope.from_h("xy", [Constraint((F(1), F(1)), F(1), True)])
    line = Polytope.from_v("xy", [(0, 1), ("1/4", "3/4"), (1, 0), (2, 0)])
    w = eq.non_containment_witness(line)
    assert w is not None and w.point == (2, 0)
    ray = Polytope.from_v("xy", [(0, 0)], rays=[(1, 1), (2, 2)])
    w = sq.non_containment_witness(ray)
    assert w is not None and w.kind == "ray" and w.point == (1, 1)


@pytest.mark.skipif(not normaliz_available(), reason="normaliz is not installed")
def test_grid_contains_in_seconds(tmp_path):
    P = P2(grid(3, 3))
    write_polytope(P.with_backend("normaliz"), tmp_path / "g.ext")
    t0 = time.perf_counter()
    Q = read_polytope(tmp_path / "g.ext", trusted=True)
    assert P.contains(Q) and len(Q.vertices) == 1459
    assert time.perf_counter() - t0 < 20  # 0.6 s measured; it did not finish in 95 s
    U = read_polytope(tmp_path / "g.ext")  # untrusted: contains still skips redundancy removal
    assert P.contains(U) and "vrep" not in U._cache
    cut = P.intersect([Constraint(tuple(F(1) for _ in P.labels), F(1))])
    w = cut.non_containment_witness(Q)
    assert w is not None and w.point in set(Q.vertices)


# ---------------------------------------------------------------------------------- CLI
def test_cli_write_and_backend_normaliz(capsys, tmp_path):
    out_file = tmp_path / "p2.ext"
    rc = cli.main(["polytope", "P2", "pentagon-center", "--json", "--write", str(out_file)])
    out, err = capsys.readouterr()
    info = json.loads(out)
    assert err == "" and out.count("\n") == 1
    assert rc == 0 and info["written"] == str(out_file) and info["n_vertices"] == 17
    assert read_polytope(out_file, trusted=True).vertices == P2(pentagon_center()).vertices
    if normaliz_available():
        rc = cli.main(
            ["polytope", "P2", "pentagon-center", "--json", "--backend", "normaliz", "--threads", "2"]
        )
        out, _ = capsys.readouterr()
        nz = json.loads(out)
        assert rc == 0 and nz["backend"] == "normaliz" and nz["vertices"] == info["vertices"]
    rc = cli.main(["polytope", "P2", "pentagon-center", "--no-vertices", "--write", str(tmp_path / "h.ine")])
    out, _ = capsys.readouterr()
    assert rc == 0 and "written:" in out
    assert read_polytope(tmp_path / "h.ine", trusted=True).facets == P2(pentagon_center()).facets


@pytest.mark.parametrize(
    ("argv", "pattern"),
    [
        (["--write", "p.txt"], r"cannot tell the format"),
        (["--threads", "2"], r"--threads applies to --backend normaliz"),
        (["--backend", "normaliz", "--threads", "0"], r"--threads must be at least 1"),
    ],
)
def test_cli_bad_options(capsys, argv, pattern):
    rc = cli.main(["polytope", "P2", "pentagon-center", *argv])
    _, err = capsys.readouterr()
    assert rc == 2 and "Traceback" not in err
    import re

    assert re.search(pattern, err), err


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("polymake") is None, reason="polymake is not installed")
def test_polymake_reads_the_irredundant_json(tmp_path):
    """polymake 4.6 loads FACETS/AFFINE_HULL/VERTICES as written and agrees on the counts."""
    from polytopes.edge import build

    P = build("P_rel", convex_polygon(6), cuts=["clique", "odd-cycle"])
    path = write_polytope(P, tmp_path / "h6.json")
    script = f'my $p = load_data("{path}"); print $p->N_VERTICES, " ", $p->N_FACETS, " ", $p->DIM, "\\n";'
    run = subprocess.run(["polymake", script], capture_output=True, text=True, timeout=300)
    assert run.stdout.split()[-3:] == ["65", "34", "9"]
    assert (len(P.vertices), len(P.facet_inequalities), P.dimension) == (65, 34, 9)
