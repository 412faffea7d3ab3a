"""The figures of :mod:`tripoly.plotting`: rendered headless (Agg) to PNG, artists counted.

Reference values: a triangulation of ``k`` points with ``b`` on the hull has ``3k - 3 - b``
edges (Euler); a tetrahedralization with ``T`` tetrahedra satisfies ``V - E + F - T = 1``;
the convex ``n``-gon's diagonals cross in ``C(n, 4)`` pairs; pentagon+center's half point
has ten coordinates ``1/2`` (TI §2.5), its odd-cycle cut reads ``5/2 > 2`` and its convex
polygon cut ``5 = 5``; TI Table 2 has ``C(n, 2)`` rows.
"""

from __future__ import annotations

import itertools
import math
from fractions import Fraction

import matplotlib
import pytest

matplotlib.use("Agg")

import matplotlib.pyplot as plt
from matplotlib.figure import Figure
from matplotlib.text import Text

from geometry.configuration import PointConfiguration
from geometry.enumeration import triangulations
from geometry.errors import InvalidConfiguration
from geometry.intersection import intersect_properly
from geometry.named import convex_polygon, cube, pentagon_center
from polytopes.cuts import generate
from polytopes.edge import edge_graph, triangle_graph
from tripoly import plotting
from tripoly.plotting import (
    artist,
    artists,
    plot_configuration,
    plot_cut,
    plot_edge_sets,
    plot_experiment,
    plot_fractional,
    plot_intersection_graph,
    plot_support,
    plot_table,
    plot_tetrahedralization,
    plot_triangulation,
    plot_triangulations,
)

F = Fraction
HALF = F(1, 2)
EARS = [(1, 2, 3), (2, 3, 4), (3, 4, 5), (1, 4, 5), (1, 2, 5)]
SPOKES = [(0, 1, 3), (0, 2, 4), (0, 3, 5), (0, 1, 4), (0, 2, 5)]
HALF_POINT = {t: HALF for t in EARS + SPOKES}  # TI §2.5
FAN = [(0, 1, 2), (0, 2, 3), (0, 3, 4), (0, 4, 5), (0, 1, 5)]


@pytest.fixture
def A() -> PointConfiguration:
    return pentagon_center()


def png(fig: Figure, tmp_path, name: str = "fig.png") -> bytes:
    path = tmp_path / name
    fig.savefig(path, dpi=50)
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    return data


def segments(lc) -> set[frozenset[tuple[float, float]]]:
    return {frozenset(map(tuple, seg.tolist())) for seg in lc.get_segments()}


def xy(A: PointConfiguration, i: int) -> tuple[float, float]:
    return (float(A.points[i][0]), float(A.points[i][1]))


def texts(ax, gid: str) -> list[str]:
    out = []
    for t in artists(ax, gid):
        assert isinstance(t, Text)
        out.append(t.get_text())
    return out


# ------------------------------------------------------------------ configurations
def test_configuration_points_labels_hull(A, tmp_path):
    fig = plot_configuration(A, hull=True, highlight=[1, 3])
    png(fig, tmp_path)
    ax = fig.axes[0]
    assert len(artist(ax, "points").get_offsets()) == 6
    assert sorted(texts(ax, "point-label")) == ["0", "1", "2", "3", "4", "5"]
    hull = segments(artist(ax, "hull"))
    assert hull == {frozenset({xy(A, i), xy(A, i % 5 + 1)}) for i in range(1, 6)}
    assert len(artist(ax, "highlight").get_offsets()) == 2
    assert ax.get_title() == "pentagon-center"


def test_fan_draws_its_ten_distinct_edges(A, tmp_path):
    fig = plot_triangulation(A, FAN)
    png(fig, tmp_path)
    ax = fig.axes[0]
    segs = segments(artist(ax, "edges"))
    assert len(artist(ax, "edges").get_segments()) == 10  # shared edges drawn once
    expected = {frozenset({xy(A, i), xy(A, j)}) for t in FAN for i, j in itertools.combinations(t, 2)}
    assert segs == expected
    assert len(artist(ax, "triangles").get_paths()) == 5


def test_every_triangulation_of_pentagon_center_obeys_euler(A):
    counts: dict[int, int] = {}
    for T in triangulations(A):
        fig = plot_triangulation(A, T)
        k = len(T.used_points)
        n_edges = len(artist(fig.axes[0], "edges").get_segments())
        assert n_edges == len(T.edges()) == 3 * k - 3 - 5
        counts[n_edges] = counts.get(n_edges, 0) + 1
    assert counts == {10: 11, 7: 5}  # 11 fine triangulations, 5 without the center


def test_small_multiples_one_panel_per_triangulation(A, tmp_path):
    Ts = list(triangulations(A))
    fig = plot_triangulations(A, Ts, ncols=4, suptitle="16 triangulations")
    png(fig, tmp_path)
    assert len(fig.axes) == 16
    assert [ax.get_title() for ax in fig.axes] == [f"T{k}" for k in range(1, 17)]
    assert sum(len(artist(ax, "edges").get_segments()) for ax in fig.axes) == 11 * 10 + 5 * 7
    with pytest.raises(InvalidConfiguration, match="2 titles for 16"):
        plot_triangulations(A, Ts, titles=["a", "b"])
    with pytest.raises(InvalidConfiguration, match="empty"):
        plot_triangulations(A, [])


def test_edge_sets_two_disjoint_triangulations(tmp_path):
    Q = convex_polygon(4)
    fig = plot_edge_sets(
        Q, {"T1": [(0, 1, 2), (0, 2, 3)], "T2": [(0, 1, 3), (1, 2, 3)], "skeleton": [(0, 1)]}
    )
    png(fig, tmp_path)
    ax = fig.axes[0]
    assert len(artist(ax, "T1").get_segments()) == len(artist(ax, "T2").get_segments()) == 5
    assert len(artist(ax, "skeleton").get_segments()) == 1
    legend = ax.get_legend()
    assert legend is not None
    assert [t.get_text() for t in legend.get_texts()] == ["T1 (5)", "T2 (5)", "skeleton (1)"]


# ------------------------------------------------------------------ fractional points
def test_half_point_of_pentagon_center(A, tmp_path):
    fig = plot_fractional(A, HALF_POINT)
    png(fig, tmp_path)
    ax = fig.axes[0]
    # 5 hull edges carry weight 1, the 5 diagonals and the 5 spokes weight 1/2
    lc = artist(ax, "weighted-edges")
    assert len(lc.get_segments()) == 15
    widths = sorted(lc.get_linewidths())
    assert widths[:10] == [widths[0]] * 10 and widths[10:] == [widths[-1]] * 5 and widths[0] < widths[-1]
    assert texts(ax, "value") == ["1/2"] * 10
    assert len(artist(ax, "weighted-triangles").get_paths()) == 10
    full = plot_fractional(A, HALF_POINT, label_integral=True, triangle_labels=True).axes[0]
    assert sorted(texts(full, "value")) == ["1"] * 5 + ["1/2"] * 10
    assert texts(full, "triangle-value") == ["1/2"] * 10


def test_fractional_edge_vector_labels_exact_and_float(tmp_path):
    Q = convex_polygon(5)
    x: dict[tuple[int, int], Fraction | int] = {(0, 2): F(2, 3), (0, 3): F(1, 3), (1, 3): F(1, 3), (1, 4): 0}
    fig = plot_fractional(Q, x)
    png(fig, tmp_path)
    ax = fig.axes[0]
    assert len(artist(ax, "weighted-edges").get_segments()) == 3  # the zero is not drawn
    assert sorted(texts(ax, "value")) == ["1/3", "1/3", "2/3"]
    assert sorted(texts(plot_fractional(Q, {(0, 2): 1 / 3, (1, 3): 1.0}).axes[0], "value")) == ["0.333"]
    with_hull = plot_fractional(Q, x, hull=True).axes[0]
    assert len(artist(with_hull, "hull").get_segments()) == 5


@pytest.mark.parametrize(
    ("x", "message"),
    [
        ({(0, 1): HALF, (0, 1, 2): HALF}, "edges .pairs. or by triangles"),
        ({(0, 1): F(-1, 2)}, "negative"),
        ({(0, 9): HALF}, "uses point 9"),
        ({(0, 0): HALF}, "repeats a vertex"),
        ({(0, 1): "1/2"}, "not a number"),
        ({(0, 1, 2, 3): HALF}, "sizes \\[4\\]"),
    ],
)
def test_fractional_bad_input(A, x, message):
    with pytest.raises(InvalidConfiguration, match=message):
        plot_fractional(A, x)


def test_planar_figures_refuse_3d():
    with pytest.raises(InvalidConfiguration, match="R\\^3; use plot_tetrahedralization"):
        plot_triangulation(cube(), [(0, 1, 2)])
    with pytest.raises(InvalidConfiguration, match="R\\^2"):
        plot_tetrahedralization(pentagon_center(), [(0, 1, 2)])


def test_support_small_multiples(A, tmp_path):
    fig = plot_support(A, HALF_POINT)
    png(fig, tmp_path)
    assert len(fig.axes) == 10
    assert all(ax.get_title().endswith("= 1/2") for ax in fig.axes)
    assert fig.axes[0].get_title() == "x[0,1,3] = 1/2"


# ------------------------------------------------------------------ graphs and cuts
def test_triangle_intersection_graph_counts(A, tmp_path):
    G = triangle_graph(A)
    fig = plot_intersection_graph(G)
    png(fig, tmp_path)
    ax = fig.axes[0]
    improper = sum(not intersect_properly(A, s, t) for s, t in itertools.combinations(G.labels, 2))
    assert len(artist(ax, "nodes").get_offsets()) == 20
    assert len(artist(ax, "graph-edges").get_segments()) == improper == G.graph.number_of_edges()
    assert len(texts(ax, "node-label")) == 20


def test_odd_cycle_of_the_half_point(A, tmp_path):
    cycle = [(EARS[i], EARS[(i + 1) % 5]) for i in range(5)]
    fig = plot_intersection_graph(triangle_graph(A), nodes=HALF_POINT, weights=HALF_POINT,
                                  highlight=EARS, highlight_edges=cycle, layout="circular")  # fmt: skip
    png(fig, tmp_path)
    ax = fig.axes[0]
    assert len(artist(ax, "nodes").get_offsets()) == 10
    assert len(artist(ax, "highlight-edges").get_segments()) == 5  # the 5-cycle of TI §2.5
    assert all(t.endswith("\n1/2") for t in texts(ax, "node-label"))
    with pytest.raises(InvalidConfiguration, match="not in the graph"):
        plot_intersection_graph(triangle_graph(A), nodes=[(0, 1, 9)])


@pytest.mark.parametrize("n", [5, 6, 7])
def test_diagonal_crossing_graph_geometric_layout(n, tmp_path):
    G = edge_graph(convex_polygon(n))
    fig = plot_intersection_graph(G, layout="geometric")
    png(fig, tmp_path)
    ax = fig.axes[0]
    assert len(artist(ax, "nodes").get_offsets()) == n * (n - 3) // 2
    assert len(artist(ax, "graph-edges").get_segments()) == math.comb(n, 4)
    offsets = {tuple(p) for p in artist(ax, "nodes").get_offsets().tolist()}
    assert len(offsets) == n * (n - 3) // 2  # coincident midpoints were spread apart
    with pytest.raises(InvalidConfiguration, match="unknown layout"):
        plot_intersection_graph(G, layout="tree")


def test_odd_cycle_cut_violated_convex_polygon_cut_tight(A, tmp_path):
    G = triangle_graph(A)
    odd = next(c for c in generate("triangle-odd-cycle", G) if {lab for lab, _ in c.terms} == set(EARS))
    fig = plot_cut(A, odd, x=HALF_POINT)
    png(fig, tmp_path, "odd.png")
    ax = fig.axes[0]
    assert len(artist(ax, "cut-terms").get_paths()) == 5
    assert ax.get_title().endswith("lhs = 5/2 > 2 = rhs: violated")
    whole = next(c for c in generate("triangle-convex-polygon", G) if len(c.terms) == 20)
    ax2 = plot_cut(A, whole, x=HALF_POINT).axes[0]
    assert ax2.get_title().endswith("lhs = 5 = 5 = rhs: satisfied, tight")
    assert len(artist(ax2, "cut-region").get_xy()) == 6  # closed pentagon 1..5
    assert len(artist(ax2, "cut-terms").get_paths()) == 20


def test_edge_cut_and_plain_support():
    H = convex_polygon(6)
    G = edge_graph(H)
    clique = next(iter(generate("clique", G)))
    ax = plot_cut(H, clique).axes[0]
    assert len(artist(ax, "cut-terms").get_segments()) == len(clique.terms) >= 3
    assert ax.get_title() == clique.name
    ax2 = plot_cut(H, [(0, 3), (1, 4)]).axes[0]
    assert len(artist(ax2, "cut-terms").get_segments()) == 2


# ------------------------------------------------------------------ 3D
def test_cube_tetrahedralizations_obey_euler(tmp_path):
    C = cube()
    Ts = list(triangulations(C))
    assert sorted({len(T) for T in Ts}) == [5, 6]
    seen = set()
    for size in (5, 6):  # one triangulation of each size (3D artists are projected at draw)
        T = next(T for T in Ts if len(T) == size)
        fig = plot_tetrahedralization(C, T)
        png(fig, tmp_path, f"cube{size}.png")
        ax = fig.axes[0]
        F_, E = len(artist(ax, "faces").get_paths()), len(artist(ax, "edges").get_segments())
        assert 8 - E + F_ - len(T) == 1
        seen.add((len(T), F_, E))
    assert seen == {(5, 16, 18), (6, 18, 19)}
    T5 = next(T for T in Ts if len(T) == 5)
    fig = plot_tetrahedralization(C, T5, explode=0.4, title="cube")
    png(fig, tmp_path)
    assert len(artist(fig.axes[0], "faces").get_paths()) == 20
    assert fig.axes[0].get_title() == "cube"


def test_interactive_needs_plotly():
    try:
        import plotly  # noqa: F401
    except ImportError:
        with pytest.raises(ImportError, match="pip install plotly"):
            plot_tetrahedralization(cube(), [(0, 1, 2, 4)], interactive=True)
    else:  # pragma: no cover - plotly is not a dependency
        fig = plot_tetrahedralization(cube(), [(0, 1, 2, 4)], interactive=True)
        assert len(fig.data) == 3


# ------------------------------------------------------------------ charts
def test_experiment_chart(tmp_path):
    data = {
        "10": [
            {"D": {"cardinality": 30}, "C": {"cardinality": 27}, "W": {"cardinality": 28}} for _ in range(3)
        ],
        20: [{"D": {"cardinality": 70, "weight": 1.5}, "C": 61, "AR": None} for _ in range(2)],
    }
    fig = plot_experiment(data, "cardinality")
    png(fig, tmp_path)
    ax = fig.axes[0]
    assert len(artist(ax, "experiment:D").get_offsets()) == 5
    assert len(artist(ax, "experiment:C").get_offsets()) == 5
    assert len(artist(ax, "experiment:W").get_offsets()) == 3
    assert len(artist(ax, "experiment:AR").get_offsets()) == 0
    assert list(artist(ax, "mean:D").get_ydata()) == [30.0, 70.0]
    assert [t.get_text() for t in ax.get_xticklabels()] == ["n = 10", "n = 20"]


def test_experiment_chart_takes_figures_data():
    """The shape of formulations.experiments.figures_data: {"instances": [{"n": ..., "D": ...}]}."""
    inst = [{"n": n, "seed": s, "D": {"max_aspect_ratio": 10.0 * n + s}, "AR": {"max_aspect_ratio": 2.0}}
            for n in (10, 12) for s in range(3)]  # fmt: skip
    ax = plot_experiment({"instances": inst, "summary": {}}, "max_aspect_ratio", logy=True).axes[0]
    assert list(artist(ax, "mean:D").get_ydata()) == [101.0, 121.0]
    assert len(artist(ax, "experiment:AR").get_offsets()) == 6
    assert ax.get_yscale() == "log"
    assert list(artist(plot_experiment(inst, "max_aspect_ratio").axes[0], "mean:AR").get_ydata()) == [
        2.0,
        2.0,
    ]
    with pytest.raises(InvalidConfiguration, match="point count 'n'"):
        plot_experiment([{"D": 1}], "cardinality")


# TI §4.1 Tables 2/3 (paper values, a few columns): n -> (rows, columns)
PAPER = [
    {"n": 10, "rows": 45, "columns": 71},
    {"n": 20, "rows": 190, "columns": 482},
    {"n": 40, "rows": 780, "columns": 2328},
]


def test_table_against_paper(tmp_path):
    ours = [{"n": 10, "rows": 45, "columns": 70, "columns_paper": 71}, {"n": 20, "rows": 190, "columns": 470}]
    fig = plot_table(ours, "n", ["rows", "columns"], paper=PAPER, title="Table 2")
    png(fig, tmp_path)
    ax = fig.axes[0]
    assert list(artist(ax, "tripoly:columns").get_ydata()) == [70.0, 470.0]
    assert list(artist(ax, "paper:columns").get_xdata()) == [10.0, 20.0, 40.0]
    assert list(artist(ax, "paper:rows").get_ydata()) == [math.comb(r["n"], 2) for r in PAPER]
    assert ax.get_yscale() == "log"
    old = plot_table(ours, "n", ["rows"], paper={"rows": [45, 190]}, logy=False).axes[0]
    assert list(artist(old, "paper:rows").get_ydata()) == [45.0, 190.0]
    suffix = plot_table(ours, "n", ["columns"], paper="_paper").axes[0]
    assert list(artist(suffix, "paper:columns").get_data()[1]) == [71.0]
    with pytest.raises(InvalidConfiguration, match="no column 'seconds'"):
        plot_table(ours, "n", ["seconds"])


def test_no_pyplot_state(A):
    """Figures are built without pyplot: nothing is registered, nothing shown."""
    plt.close("all")
    plot_fractional(A, HALF_POINT)
    plot_triangulations(A, list(triangulations(A))[:3])
    plot_tetrahedralization(cube(), [(0, 1, 2, 4)])
    assert plt.get_fignums() == []
    assert "show" not in plotting.__dict__
