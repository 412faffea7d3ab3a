"""Intersection graphs (KITT §2, TI §2.5) and cuts drawn on a configuration."""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.collections import LineCollection, PolyCollection
from matplotlib.colors import to_rgba
from matplotlib.figure import Figure
from matplotlib.patches import Polygon

from geometry.configuration import PointConfiguration
from geometry.errors import InvalidConfiguration
from tripoly.plotting._base import (
    _CUT_COLOR,
    Number,
    _draw_hull,
    _finish,
    _line_collection,
    _new,
    _node_name,
    _planar,
    _simplex,
    _span,
    auto_style,
    format_value,
)
from tripoly.plotting.planar import plot_fractional


# ------------------------------------------------------------------------- graphs and cuts
def _layout(G: Any, layout: str, A: PointConfiguration | None) -> dict[Any, tuple[float, float]]:
    import networkx as nx

    if layout == "spring":
        return {v: (float(p[0]), float(p[1])) for v, p in nx.spring_layout(G, seed=1).items()}
    if layout == "circular":
        return {v: (float(p[0]), float(p[1])) for v, p in nx.circular_layout(G).items()}
    if layout == "geometric":
        if A is None or A.d != 2:
            raise InvalidConfiguration(
                "layout='geometric' needs an intersection graph of a planar configuration"
            )
        xy = _planar(A, "layout='geometric'")
        groups: dict[tuple[float, float], list[Any]] = {}
        for v in sorted(G.nodes):
            c = xy[list(v)].mean(axis=0)
            groups.setdefault((round(float(c[0]), 9), round(float(c[1]), 9)), []).append(v)
        pos: dict[Any, tuple[float, float]] = {}
        r = 0.1 * _span(xy)
        for (cx, cy), members in groups.items():
            m = len(members)  # coincident centres (e.g. crossing diagonals) go on a small circle
            for k, v in enumerate(members):
                ang = 2 * math.pi * k / m + math.pi / 2
                pos[v] = (cx + r * math.cos(ang), cy + r * math.sin(ang)) if m > 1 else (cx, cy)
        return pos
    raise InvalidConfiguration(f"unknown layout {layout!r}; use 'spring', 'circular' or 'geometric'")


def plot_intersection_graph(
    graph: Any, ax: Axes | None = None, title: str = "intersection graph", highlight: Iterable[Any] = (),
    layout: str = "spring", nodes: Iterable[Any] | None = None, weights: Mapping[Any, Number] | None = None,
    highlight_edges: Iterable[tuple[Any, Any]] = (),
) -> Figure:  # fmt: skip
    """An intersection graph: nodes are simplices, edges join simplices that intersect
    improperly (KITT §2 for edges, TI §2.5 for triangles).

    Parameters
    ----------
    graph : IntersectionGraph or networkx.Graph
        An :class:`~polytopes.edge.EdgeGraph` / :class:`~polytopes.edge.TriangleGraph`
        (its ``.graph`` is drawn) or a graph whose nodes are tuples.
    highlight : iterable of nodes
        Drawn in red (e.g. an odd cycle).
    layout : {"spring", "circular", "geometric"}
        ``"geometric"`` puts each node at the centroid of its simplex in the plane.
    nodes : iterable of nodes, optional
        Draw only the subgraph these induce (e.g. the support of a fractional point).
    weights : mapping node -> value, optional
        Written under each node's name (a fractional point on the nodes).
    highlight_edges : iterable of node pairs
        Drawn thick red (gid ``"highlight-edges"``).

    Returns
    -------
    Figure
        Nodes are one scatter (gid ``"nodes"``), graph edges one line collection (gid
        ``"graph-edges"``), names gid ``"node-label"``.
    """
    import networkx as nx

    # an IntersectionGraph holds its networkx graph in .graph (a networkx graph's .graph is
    # its attribute dict)
    G = graph if isinstance(graph, nx.Graph) else getattr(graph, "graph", graph)
    A = getattr(graph, "A", None)
    if nodes is not None:
        keep = [tuple(v) if isinstance(v, list) else v for v in nodes]
        missing = [v for v in keep if v not in G]
        if missing:
            raise InvalidConfiguration(f"nodes {missing[:3]} are not in the graph")
        G = G.subgraph(keep)
    fig, ax = _new(ax, (5, 5))
    order = sorted(G.nodes)
    pos = _layout(G, layout, A)
    hl = set(map(lambda v: tuple(v) if isinstance(v, list) else v, highlight))
    hle = {frozenset(e) for e in highlight_edges}
    plain = [e for e in G.edges if frozenset(e) not in hle]
    lc = LineCollection([[pos[u], pos[v]] for u, v in plain], colors="0.55", lw=0.9, zorder=1)
    lc.set_gid("graph-edges")
    ax.add_collection(lc)
    strong = [e for e in G.edges if frozenset(e) in hle]
    if strong:
        hc = LineCollection([[pos[u], pos[v]] for u, v in strong], colors="red", lw=2.4, zorder=2)
        hc.set_gid("highlight-edges")
        ax.add_collection(hc)
    face = [to_rgba("#f6a5a0") if v in hl else to_rgba("#dcdcdc") for v in order]
    edge = ["tab:red" if v in hl else "0.45" for v in order]
    P = np.array([pos[v] for v in order], dtype=float).reshape(-1, 2)
    sc = ax.scatter(P[:, 0], P[:, 1], s=520, c=face, edgecolors=edge, linewidths=1.2, zorder=3)
    sc.set_gid("nodes")
    for v, (px, py) in zip(order, P, strict=True):
        text = _node_name(v)
        if weights is not None and weights.get(v, 0):
            text += "\n" + format_value(weights[v])
        t = ax.text(px, py, text, fontsize=7, ha="center", va="center", zorder=4)
        t.set_gid("node-label")
    ax.set_title(f"{title} ({len(order)} nodes, {G.number_of_edges()} edges)", fontsize=10)
    ax.set_aspect("equal", adjustable="datalim")
    ax.margins(0.12)
    ax.set_axis_off()
    return fig


def plot_cut(
    A: PointConfiguration, cut: Any, ax: Axes | None = None, title: str | None = None,
    x: Mapping[Any, Number] | None = None, hull: bool = False,
) -> Figure:  # fmt: skip
    """A cut drawn on the configuration, and optionally where a point lies against it.

    Parameters
    ----------
    A : PointConfiguration
    cut : Cut or iterable of simplices
        A :class:`polytopes.cuts.Cut`: its terms (edges drawn green, triangles outlined
        green: gid ``"cut-terms"``); for the convex-polygon and polygon-face families the
        polygon of its support is shaded (gid ``"cut-region"``).  A plain iterable of edges or
        triangles is drawn the same way.
    x : mapping label -> value, optional
        A point (a fractional triangulation or edge vector), drawn underneath with
        :func:`plot_fractional`; with a Cut, the title then reads ``"lhs = ... <= rhs"``
        with "satisfied" / "violated", decided exactly.
    hull : bool
        Draw the boundary of conv(A) dashed (gid ``"hull"``).

    Returns
    -------
    Figure
    """
    fig, ax = _new(ax)
    xy = _planar(A, "plot_cut")
    if hull:
        _draw_hull(ax, A, xy)
    is_cut = hasattr(cut, "terms") and hasattr(cut, "rhs")
    terms = [lab for lab, _ in cut.terms] if is_cut else [tuple(s) for s in cut]
    family = str(getattr(cut, "family", ""))
    if x is not None:
        plot_fractional(A, x, ax=ax, labels=False, color="0.35", title="")
    region = family.endswith("convex-polygon") or family == "polygon-face"
    if region:
        poly = Polygon(xy[[int(i) for i in cut.support]], closed=True, fc=to_rgba(_CUT_COLOR, 0.12),
                       ec=_CUT_COLOR, lw=2, ls="--", zorder=1)  # fmt: skip
        poly.set_gid("cut-region")
        ax.add_patch(poly)
    simp = [_simplex(A, s, None, "cut term") for s in terms]
    edges = [s for s in simp if len(s) == 2]
    tris = [s for s in simp if len(s) == 3]
    if edges:
        _line_collection(ax, xy, edges, "cut-terms", colors=to_rgba(_CUT_COLOR, 0.45 if region else 0.9),
                         lw=1.2 if region else 2.6, zorder=3)  # fmt: skip
    if tris:
        pc = PolyCollection([xy[list(t)] for t in tris], facecolors=to_rgba(_CUT_COLOR, 0.04 if region else 0.1),
                            edgecolors=to_rgba(_CUT_COLOR, 0.35 if region else 0.9), lw=0.8 if region else 2.0,
                            zorder=3)  # fmt: skip
        pc.set_gid("cut-terms")
        ax.add_collection(pc)
    if title is None:
        title = getattr(cut, "name", "cut") if is_cut else "cut support"
    _finish(ax, A, xy, auto_style(A.n)[0], title, marker=auto_style(A.n)[1])
    if is_cut and x is not None:
        lhs, rhs = cut.lhs(x), cut.rhs
        status = "violated" if lhs > rhs else ("satisfied, tight" if lhs == rhs else "satisfied")
        rel = ">" if lhs > rhs else ("=" if lhs == rhs else "<")
        ax.set_title(
            f"{title}\nlhs = {format_value(lhs)} {rel} {format_value(rhs)} = rhs: {status}", fontsize=9
        )
    return fig
