"""Plots that scale (issue #16.5): automatic labels, point sizes and line widths,
unambiguous simplex names, and the ``tripoly plot`` command."""

from __future__ import annotations

import json
from fractions import Fraction
from pathlib import Path

import pytest

from geometry.configuration import PointConfiguration
from geometry.named import pentagon_center
from tripoly import cli
from tripoly.plotting import (
    artist,
    artists,
    auto_style,
    plot_configuration,
    plot_fractional,
    plot_intersection_graph,
    plot_support,
    plot_triangulation,
    simplex_name,
)


def _grid(k: int) -> tuple[PointConfiguration, list[tuple[int, int, int]]]:
    """The k x k grid and a triangulation of it: 2 (k-1)^2 triangles."""
    A = PointConfiguration([[x, y] for y in range(k) for x in range(k)])
    tris = []
    for y in range(k - 1):
        for x in range(k - 1):
            a, b, c, d = y * k + x, y * k + x + 1, (y + 1) * k + x, (y + 1) * k + x + 1
            tris += [(a, b, d), (a, c, d)]
    return A, tris


def test_auto_style_thresholds() -> None:
    assert auto_style(50)[0] is True and auto_style(51)[0] is False
    sizes = [auto_style(n)[1] for n in (10, 50, 200, 2000, 20000)]
    widths = [auto_style(n)[2] for n in (10, 50, 200, 2000, 20000)]
    assert sizes[0] == sizes[1] == 22 and sizes == sorted(sizes, reverse=True) and sizes[-1] > 0
    assert widths[0] == widths[1] == 1.3 and widths == sorted(widths, reverse=True) and widths[-1] == 0.15


def test_many_points_are_not_a_black_blob() -> None:
    A, tris = _grid(45)  # 2,025 points, 3,872 triangles
    ax = plot_triangulation(A, tris).axes[0]
    assert artists(ax, "point-label") == []  # labels off beyond 50 points
    edges = artist(ax, "edges")
    assert len(edges.get_segments()) == 3 * 44 * 44 + 2 * 44  # grid edges + one diagonal per cell
    assert edges.get_linewidths()[0] < 0.3
    assert artist(ax, "points").get_sizes()[0] < 2
    # explicit options win
    ax = plot_triangulation(A, tris, labels=True, point_size=7, line_width=0.9).axes[0]
    assert len(artists(ax, "point-label")) == 2025
    assert artist(ax, "points").get_sizes()[0] == 7 and artist(ax, "edges").get_linewidths()[0] == 0.9
    small = plot_configuration(pentagon_center()).axes[0]
    assert len(artists(small, "point-label")) == 6 and artist(small, "points").get_sizes()[0] == 22
    assert artists(plot_configuration(pentagon_center(), labels=False).axes[0], "point-label") == []


def test_fractional_edge_widths_follow_line_width() -> None:
    A = PointConfiguration([[0, 0], [2, 0], [2, 2], [0, 2]])
    x = {(0, 2): Fraction(1, 2), (1, 3): Fraction(1, 2), (0, 1): Fraction(1)}
    ws = sorted(artist(plot_fractional(A, x, line_width=2).axes[0], "weighted-edges").get_linewidths())
    assert ws == pytest.approx([2 * (0.55 + 1.0), 2 * (0.55 + 1.0), 2 * (0.55 + 2.0)])


def test_simplex_names_are_unambiguous() -> None:
    assert (
        simplex_name((1, 11, 3)) != simplex_name((11, 1, 3)) and simplex_name((1, 11, 3), "x") == "x[1,11,3]"
    )
    A = PointConfiguration([[i, i * i] for i in range(12)])  # 12 points in convex position
    fig = plot_support(A, {(1, 3, 11): Fraction(1, 2), (0, 1, 2): Fraction(1, 2)})
    assert sorted(ax.get_title() for ax in fig.axes) == ["x[0,1,2] = 1/2", "x[1,3,11] = 1/2"]
    import networkx as nx

    G = nx.Graph([((0, 1, 11), (1, 2, 3))])
    names = sorted(t.get_text() for t in artists(plot_intersection_graph(G).axes[0], "node-label"))  # type: ignore[attr-defined]
    assert names == ["[0,1,11]", "[1,2,3]"]


# ---------------------------------------------------------------------------- tripoly plot
def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    rc = cli.main(list(argv))
    cap = capsys.readouterr()
    return rc, cap.out, cap.err


def test_plot_command_triangulation_vertex_and_configuration(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    tri = tmp_path / "t.json"
    assert cli.main(["triangulations", "pentagon-center", "--json"]) == 0
    tri.write_text(capsys.readouterr().out)
    out = tmp_path / "t.png"
    rc, text, _ = run(capsys, "plot", "pentagon-center", "--triangulation", str(tri), "--index", "16", "-o", str(out), "--json")  # fmt: skip
    r = json.loads(text)
    assert rc == 0 and text.count("\n") == 1
    assert r["kind"] == "triangulation" and r["labels"] is True and r["points"] == 6
    listed = json.loads(tri.read_text())["triangulations"][15]
    assert r["simplices"] == len(listed)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # a fractional vertex from `tripoly polytope --json`: the TI §2.5 half-integral point
    assert cli.main(["polytope", "P2", "pentagon-center", "--json"]) == 0
    poly = tmp_path / "p.json"
    poly.write_text(capsys.readouterr().out)
    svg = tmp_path / "v.svg"
    rc, text, _ = run(capsys, "plot", "pentagon-center", "--vertex", str(poly), "-o", str(svg))
    assert rc == 0 and text.startswith(f"wrote {svg}: a point with 10 nonzero coordinates on 6 points")
    assert svg.read_text().lstrip().startswith("<?xml") and "<svg" in svg.read_text()
    # a sparse vector, keys as "i,j,k"
    vec = tmp_path / "x.json"
    vec.write_text(json.dumps({"0,1,2": "1/2", "[0, 2, 3]": "1/2"}))
    rc, text, _ = run(
        capsys, "plot", "pentagon-center", "--vertex", str(vec), "-o", str(tmp_path / "x.pdf"), "--json"
    )
    assert rc == 0 and json.loads(text)["support"] == 2 and (tmp_path / "x.pdf").read_bytes()[:4] == b"%PDF"
    # the points alone, many of them: labels off, and the text says how to force them
    rc, text, _ = run(capsys, "plot", "random:300:seed=2", "-o", str(tmp_path / "c.png"))
    assert rc == 0 and "labels off above 50 points: --labels" in text
    rc, text, _ = run(capsys, "plot", "random:300:seed=2", "--labels", "--point-size", "3", "-o", str(tmp_path / "c.png"), "--json")  # fmt: skip
    r = json.loads(text)
    assert r["labels"] is True and r["point_size"] == 3 and r["kind"] == "configuration"


def test_plot_command_bad_input(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    tri = tmp_path / "t.json"
    tri.write_text(json.dumps([[0, 1, 9]]))
    cases = [
        (["plot", "pentagon-center", "-o", str(tmp_path / "x.gif")], ".png, .svg or .pdf"),
        (["plot", "pentagon-center", "-o", str(tmp_path / "no" / "x.png")], "no directory"),
        (
            ["plot", "pentagon-center", "--triangulation", str(tri), "-o", str(tmp_path / "a.png")],
            "uses point 9",
        ),
        (
            [
                "plot",
                "pentagon-center",
                "--triangulation",
                str(tmp_path / "missing.json"),
                "-o",
                str(tmp_path / "a.png"),
            ],
            "No such file",
        ),
        (
            ["plot", "pentagon-center", "--vertex", str(tri), "--triangulation", str(tri), "-o", "a.png"],
            "not allowed with",
        ),
        (["plot", "pentagon-center", "--point-size", "-1", "-o", str(tmp_path / "a.png")], "must be >= 0"),
    ]
    for argv, msg in cases:
        rc, _out, err = run(capsys, *argv)
        assert rc == 2 and msg in err and err.count("\n") == 1 and "Traceback" not in err, (argv, err)


def test_plot_command_3d_and_certificates(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    assert cli.main(["triangulations", "cube", "--json"]) == 0
    tri = tmp_path / "cube.json"
    tri.write_text(capsys.readouterr().out)
    listed = json.loads(tri.read_text())
    assert listed["count"] == 74  # the 3-cube has 74 triangulations (De Loera et al.)
    rc, out, _ = run(capsys, "plot", "cube", "--triangulation", str(tri), "--index", "74", "-o", str(tmp_path / "c.png"), "--json")  # fmt: skip
    assert rc == 0 and json.loads(out)["simplices"] == len(listed["triangulations"][73])
    rc, _, err = run(
        capsys, "plot", "cube", "--triangulation", str(tri), "--index", "75", "-o", str(tmp_path / "c.png")
    )
    assert rc == 2 and "the file holds 74 triangulations (1..74)" in err
    cert = tmp_path / "cert.json"
    assert (
        cli.main(
            ["check", "integral-with-cuts", "convex:6", "--polytope", "P_rel", "--certificate", str(cert)]
        )
        == 1
    )
    capsys.readouterr()
    frac = json.loads(cert.read_text())["witness"]["fractional_vertex"]
    rc, out, _ = run(
        capsys, "plot", "convex:6", "--vertex", str(cert), "-o", str(tmp_path / "v.png"), "--json"
    )
    assert rc == 0 and json.loads(out)["support"] == len([v for _, v in frac if v != "0"])
