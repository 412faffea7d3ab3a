"""Figures: configurations, (fractional) triangulations, intersection graphs, cuts, charts.

Every function builds a :class:`matplotlib.figure.Figure` directly (no ``pyplot``: no global
figure registry, no backend switch, nothing shown), draws into it -- or into the ``ax``
given -- and returns the Figure.  It works headless; save with ``fig.savefig(path)``, or
let a notebook display the returned Figure.  Coordinates are converted to floats only
here, for drawing; values (weights, cut sides) stay exact and are printed as ``"p/q"``.

Artists carry a ``gid`` naming what they draw (``"edges"``, ``"triangles"``,
``"weighted-edges"``, ``"value"``, ``"nodes"``, ``"graph-edges"``, ``"cut-terms"``,
``"faces"``...), one segment or polygon per distinct object, so a figure can be inspected
(see ``tests/test_plotting.py``) and restyled afterwards.

==================================  ======================================================
:func:`plot_configuration`          points with their indices (optionally the hull)
:func:`plot_triangulation`          one planar triangulation
:func:`plot_triangulations`         small multiples of several triangulations
:func:`plot_fractional`             a fractional triangulation or fractional edge vector
                                    (TI §2.5, KITT Fig. 4): width and opacity by weight
:func:`plot_support`                small multiples of the support of a fractional point
:func:`plot_edge_sets`              named edge sets overlaid (skeletons, two triangulations)
:func:`plot_intersection_graph`     an intersection graph of edges or triangles
:func:`plot_cut`                    a cut on the configuration, with a point's two sides
:func:`plot_tetrahedralization`     a 3D triangulation (matplotlib 3D, or plotly)
:func:`plot_experiment`             TI Figs. 5-7: cardinality, weight, aspect ratio
:func:`plot_table`                  TI Tables 2/3 as curves against n, with the paper's
==================================  ======================================================

Examples
--------
>>> from geometry.configuration import PointConfiguration
>>> A = PointConfiguration([[0, 0], [2, 0], [1, 2], [1, 1]])
>>> fig = plot_triangulation(A, [(0, 1, 3), (1, 2, 3), (0, 2, 3)])
>>> len(fig.axes), len(artist(fig.axes[0], "edges").get_segments())
(1, 6)
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from fractions import Fraction
from typing import Any

import numpy as np
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.collections import LineCollection, PolyCollection
from matplotlib.colors import to_rgba
from matplotlib.figure import Figure
from matplotlib.patches import Polygon

from geometry.configuration import PointConfiguration, format_fraction
from tripoly.errors import InvalidConfiguration

__all__ = [
    "TI_TABLE2",
    "TI_TABLE3",
    "artist",
    "artists",
    "format_value",
    "plot_configuration",
    "plot_cut",
    "plot_edge_sets",
    "plot_experiment",
    "plot_fractional",
    "plot_intersection_graph",
    "plot_support",
    "plot_table",
    "plot_tetrahedralization",
    "plot_triangulation",
    "plot_triangulations",
]

Edge = tuple[int, int]
Number = int | Fraction | float

#: Tajima-Imai §4.1 Table 2 (2D spanning MWT by Formulation 2, uniform points; IBM RS/6000
#: 990 with OSL): rows = C(n, 2), columns = empty triangles, seconds for the IP and the rest.
TI_TABLE2: tuple[dict[str, float], ...] = tuple(
    {"n": n, "rows": r, "columns": c, "ip_seconds": ip, "other_seconds": o}
    for n, r, c, ip, o in [
        (10, 45, 71, 0.24, 0.31),
        (20, 190, 482, 0.72, 1.89),
        (30, 435, 1220, 1.78, 6.21),
        (40, 780, 2328, 4.25, 14.24),
        (80, 3160, 11209, 45.91, 131.35),
        (160, 12720, 47837, 727.99, 1345.19),
        (240, 28680, 109998, 3956.20, 5283.15),
        (320, 51040, 197883, 13801.49, 13770.27),
    ]
)
#: Tajima-Imai §4.1 Table 3 (3D): rows = C(n, 3), columns = empty tetrahedra.
TI_TABLE3: tuple[dict[str, float], ...] = tuple(
    {"n": n, "rows": r, "columns": c, "ip_seconds": ip, "other_seconds": o}
    for n, r, c, ip, o in [
        (10, 120, 194, 0.42, 0.69),
        (20, 1140, 3771, 9.08, 10.29),
        (30, 4060, 19638, 148.27, 48.67),
        (40, 9880, 57735, 6374.83, 145.28),
        (50, 19600, 139982, 66798.32, 372.84),
    ]
)

_EDGE_COLOR = "tab:blue"
_WEIGHT_COLOR = "tab:red"
_CUT_COLOR = "tab:green"
_SET_COLORS = ("tab:blue", "tab:red", "tab:green", "tab:orange", "tab:purple", "tab:brown",
               "tab:pink", "tab:gray", "tab:olive", "tab:cyan")  # fmt: skip


# ------------------------------------------------------------------------- inspection
def artists(ax: Axes, gid: str) -> list[Artist]:
    """Every artist of ``ax`` (collections, patches, lines, texts) with this ``gid``."""
    pools: list[Iterable[Artist]] = [ax.collections, ax.patches, ax.lines, ax.texts]
    return [a for pool in pools for a in pool if a.get_gid() == gid]


def artist(ax: Axes, gid: str) -> Any:
    """The single artist of ``ax`` with this ``gid`` (:class:`LookupError` otherwise)."""
    found = artists(ax, gid)
    if len(found) != 1:
        raise LookupError(f"expected one artist with gid {gid!r}, found {len(found)}")
    return found[0]


# ------------------------------------------------------------------------- helpers
def _new(ax: Axes | None, size: tuple[float, float] = (4.5, 4.5)) -> tuple[Figure, Axes]:
    if ax is None:
        fig = Figure(figsize=size, layout="constrained")
        return fig, fig.add_subplot()
    return _figure_of(ax), ax


def _figure_of(ax: Axes) -> Figure:
    fig = ax.get_figure(root=True)
    if not isinstance(fig, Figure):  # pragma: no cover - an Axes always has a figure
        raise InvalidConfiguration("the axes belong to no figure")
    return fig


def _grid(count: int, ncols: int, size: float) -> tuple[Figure, list[Axes]]:
    if count < 1:
        raise InvalidConfiguration("nothing to draw: the list is empty")
    ncols = max(1, min(ncols, count))
    nrows = math.ceil(count / ncols)
    fig = Figure(figsize=(size * ncols, size * nrows + 0.3), layout="constrained")
    axes = [fig.add_subplot(nrows, ncols, k + 1) for k in range(count)]
    return fig, axes


def _planar(A: PointConfiguration, what: str) -> np.ndarray:
    if not isinstance(A, PointConfiguration):
        raise InvalidConfiguration(f"{what} needs a PointConfiguration, got {type(A).__name__}")
    if A.d != 2:
        hint = "; use plot_tetrahedralization" if A.d == 3 else ""
        raise InvalidConfiguration(f"{what} is planar; the configuration lives in R^{A.d}{hint}")
    return np.array([[float(c) for c in p] for p in A.points], dtype=float).reshape(A.n, 2)


def _span(xy: np.ndarray) -> float:
    return float(max(np.ptp(xy[:, 0]), np.ptp(xy[:, 1]), 1e-9))


def _simplex(A: PointConfiguration, s: Iterable[int], k: int | None, what: str) -> tuple[int, ...]:
    try:
        t = tuple(sorted(int(i) for i in s))
    except (TypeError, ValueError):
        raise InvalidConfiguration(f"{what} {s!r} is not a tuple of point indices") from None
    if k is not None and len(t) != k:
        raise InvalidConfiguration(f"{what} {t} should have {k} vertices")
    for i in t:
        if not 0 <= i < A.n:
            raise InvalidConfiguration(f"{what} {t} uses point {i}; the configuration has {A.n}")
    if len(set(t)) != len(t):
        raise InvalidConfiguration(f"{what} {t} repeats a vertex")
    return t


def _edges_of(simplices: Iterable[Sequence[int]]) -> list[Edge]:
    out: set[Edge] = set()
    for s in simplices:
        for a in range(len(s)):
            for b in range(a + 1, len(s)):
                out.add((min(s[a], s[b]), max(s[a], s[b])))
    return sorted(out)


def format_value(value: Number) -> str:
    """A weight for a label: ``"p/q"`` for exact values, 3 digits for floats.

    Examples
    --------
    >>> format_value(Fraction(2, 3)), format_value(1), format_value(0.123456)
    ('2/3', '1', '0.123')
    """
    if isinstance(value, bool):
        return str(int(value))
    if isinstance(value, int | Fraction):
        return format_fraction(Fraction(value))
    return f"{float(value):.3g}"


def _is_integral(value: Number) -> bool:
    if isinstance(value, int | Fraction):
        return Fraction(value).denominator == 1
    return abs(float(value) - round(float(value))) < 1e-9


def _finish(ax: Axes, A: PointConfiguration, xy: np.ndarray, labels: bool, title: str | None,
            fontsize: float = 9, marker: float = 22) -> None:  # fmt: skip
    """Points on top, their indices, equal aspect, no ticks, a title."""
    pts = ax.scatter(xy[:, 0], xy[:, 1], s=marker, color="black", zorder=6)
    pts.set_gid("points")
    if labels:
        off = 0.025 * _span(xy)
        for i, (x, y) in enumerate(xy):
            t = ax.text(x + off, y + off, str(i), fontsize=fontsize, zorder=7)
            t.set_gid("point-label")
    ax.set_aspect("equal")
    pad = 0.07 * _span(xy)
    ax.set_xlim(xy[:, 0].min() - pad, xy[:, 0].max() + 2 * pad)
    ax.set_ylim(xy[:, 1].min() - pad, xy[:, 1].max() + 2 * pad)
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_title(title if title is not None else (A.name or f"{A.n} points"), fontsize=fontsize + 1)


def _hull_segments(A: PointConfiguration, xy: np.ndarray) -> list[list[tuple[float, float]]]:
    from geometry.hull import hull_facets

    segs = []
    for f in hull_facets(A):
        pts = sorted(f, key=lambda i: (A.points[i][0], A.points[i][1]))
        segs.append([tuple(xy[pts[0]]), tuple(xy[pts[-1]])])
    return segs


def _draw_hull(ax: Axes, A: PointConfiguration, xy: np.ndarray) -> None:
    lc = LineCollection(_hull_segments(A, xy), colors="0.5", linestyles="--", lw=1, zorder=1)
    lc.set_gid("hull")
    ax.add_collection(lc)


def _line_collection(ax: Axes, xy: np.ndarray, edges: Sequence[Edge], gid: str, **kw: Any) -> LineCollection:
    lc = LineCollection([[tuple(xy[i]), tuple(xy[j])] for i, j in edges], **kw)
    lc.set_gid(gid)
    ax.add_collection(lc)
    return lc


# ------------------------------------------------------------------------- configurations
def plot_configuration(
    A: PointConfiguration, ax: Axes | None = None, labels: bool = True, title: str | None = None,
    hull: bool = False, highlight: Iterable[int] = (),
) -> Figure:  # fmt: skip
    """The points of a planar configuration with their indices.

    Parameters
    ----------
    A : PointConfiguration
        In the plane.
    ax : Axes, optional
        Draw here instead of a new figure.
    labels : bool
        Write each point's index next to it.
    title : str, optional
        Default: the configuration's name.
    hull : bool
        Also draw the boundary of conv(A), dashed (gid ``"hull"``, one segment per facet).
    highlight : iterable of int
        Points ringed in red (gid ``"highlight"``), e.g. a convex polygon ``V``.

    Returns
    -------
    Figure
    """
    fig, ax = _new(ax)
    xy = _planar(A, "plot_configuration")
    if hull:
        _draw_hull(ax, A, xy)
    hl = sorted({_simplex(A, [i], 1, "highlighted point")[0] for i in highlight})
    if hl:
        ring = ax.scatter(xy[hl, 0], xy[hl, 1], s=120, facecolors="none", edgecolors="red", lw=1.5, zorder=5)
        ring.set_gid("highlight")
    _finish(ax, A, xy, labels, title)
    return fig


def plot_triangulation(
    A: PointConfiguration, simplices: Iterable[Sequence[int]], ax: Axes | None = None,
    title: str | None = None, labels: bool = True, color: str = _EDGE_COLOR, fill: bool = True,
) -> Figure:  # fmt: skip
    """A planar triangulation: each distinct edge drawn once, triangles filled lightly.

    Parameters
    ----------
    A : PointConfiguration
    simplices : iterable of triangles
        A :class:`~geometry.triangulation.Triangulation` or any iterable of index triples.
    ax, title, labels
        As in :func:`plot_configuration`.
    color : str
        Edge and fill colour.
    fill : bool
        Fill the triangles (gid ``"triangles"``); the edges are gid ``"edges"``.

    Returns
    -------
    Figure

    Examples
    --------
    >>> from geometry.named import pentagon_center
    >>> A = pentagon_center()
    >>> fig = plot_triangulation(A, [(0, 1, 2), (0, 2, 3), (0, 3, 4), (0, 4, 5), (0, 1, 5)])
    >>> len(artist(fig.axes[0], "edges").get_segments())
    10
    """
    fig, ax = _new(ax)
    xy = _planar(A, "plot_triangulation")
    tris = [_simplex(A, s, 3, "triangle") for s in simplices]
    if fill and tris:
        pc = PolyCollection(
            [xy[list(t)] for t in tris], facecolors=to_rgba(color, 0.13), edgecolors="none", zorder=1
        )
        pc.set_gid("triangles")
        ax.add_collection(pc)
    _line_collection(ax, xy, _edges_of(tris), "edges", colors=color, lw=1.3, zorder=2)
    _finish(ax, A, xy, labels, title)
    return fig


def plot_triangulations(
    A: PointConfiguration, triangulations: Iterable[Iterable[Sequence[int]]], ncols: int = 4,
    titles: Sequence[str] | None = None, size: float = 2.0, suptitle: str | None = None,
    labels: bool = True, color: str = _EDGE_COLOR,
) -> Figure:  # fmt: skip
    """Small multiples: one panel per triangulation (e.g. the 16 of pentagon+center).

    Parameters
    ----------
    A : PointConfiguration
    triangulations : iterable of triangulations
    ncols : int
        Panels per row.
    titles : sequence of str, optional
        One per panel (default ``"T1"``, ``"T2"``...).
    size : float
        Panel size in inches.
    suptitle : str, optional
        Title of the whole figure.

    Returns
    -------
    Figure
        One Axes per triangulation.
    """
    Ts = [list(T) for T in triangulations]
    if titles is not None and len(titles) != len(Ts):
        raise InvalidConfiguration(f"{len(titles)} titles for {len(Ts)} triangulations")
    fig, axes = _grid(len(Ts), ncols, size)
    for k, (T, ax) in enumerate(zip(Ts, axes, strict=True)):
        name = titles[k] if titles is not None else f"T{k + 1}"
        plot_triangulation(A, T, ax=ax, title=name, labels=labels, color=color)
        for t in ax.texts:
            t.set_fontsize(6)
        ax.title.set_fontsize(8)
    if suptitle:
        fig.suptitle(suptitle)
    return fig


def plot_edge_sets(
    A: PointConfiguration, sets: Mapping[str, Iterable[Sequence[int]]], ax: Axes | None = None,
    title: str | None = None, labels: bool = True, styles: Mapping[str, Mapping[str, Any]] | None = None,
) -> Figure:  # fmt: skip
    """Several named edge sets drawn on one configuration, with a legend.

    Each set is drawn as one line collection whose gid is its name; a set may also be
    given by triangles (their edges are drawn).  Use it for skeleton heuristics (edges in
    every MWT, undecided edges, Yousefi-Young §4) or to overlay two triangulations
    (Tajima-Imai Lemma 1).

    Parameters
    ----------
    A : PointConfiguration
    sets : mapping name -> edges (or triangles)
    styles : mapping name -> keyword arguments for :class:`LineCollection`, optional
        Default: a colour per set, later sets drawn thinner and dashed.

    Returns
    -------
    Figure
    """
    fig, ax = _new(ax)
    xy = _planar(A, "plot_edge_sets")
    for k, (name, items) in enumerate(sets.items()):
        simp = [_simplex(A, s, None, f"member of {name!r}") for s in items]
        edges = _edges_of(simp)
        kw: dict[str, Any] = {"colors": _SET_COLORS[k % len(_SET_COLORS)],
                              "lw": max(0.8, 2.4 - 0.6 * k), "linestyles": "-" if k == 0 else "--",
                              "zorder": 3 + k}  # fmt: skip
        if styles and name in styles:
            kw.update(styles[name])
        _line_collection(ax, xy, edges, name, label=f"{name} ({len(edges)})", **kw)
    _finish(ax, A, xy, labels, title)
    if sets:
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(0, -0.01), frameon=False)
    return fig


# ------------------------------------------------------------------------- fractional points
def _weights(
    A: PointConfiguration, x: Mapping[Any, Number]
) -> tuple[int, dict[tuple[int, ...], Number], dict[Edge, Number]]:
    """``(k, support, edge weights)``: the nonzero coordinates (k-vertex labels) and the
    weight of every edge -- the value itself for edge vectors; for triangle vectors the
    larger of the sums of ``x`` over the triangles on the two sides of the edge (equal for
    interior edges of a point of P2: the cocircuit equations, TI §2.3.1)."""
    support: dict[tuple[int, ...], Number] = {}
    sizes = set()
    for lab, v in x.items():
        if isinstance(v, bool) or not isinstance(v, int | Fraction | float | np.integer | np.floating):
            raise InvalidConfiguration(f"x[{lab!r}] = {v!r} is not a number")
        val: Number = v if isinstance(v, int | Fraction | float) else v.item()
        if val < 0:
            raise InvalidConfiguration(f"x[{lab!r}] = {format_value(val)} is negative; weights must be >= 0")
        s = _simplex(A, lab, None, "coordinate")
        sizes.add(len(s))
        if val != 0:
            support[s] = support.get(s, 0) + val
    if len(sizes) > 1 or (sizes and not sizes <= {2, 3}):
        raise InvalidConfiguration(
            f"x must be labelled by edges (pairs) or by triangles (triples), got sizes {sorted(sizes)}"
        )
    k = sizes.pop() if sizes else 2
    if k == 2:
        return 2, support, {(s[0], s[1]): v for s, v in support.items()}
    sides: dict[Edge, list[Number]] = {}
    for t, v in support.items():
        for a, b, c in ((t[0], t[1], t[2]), (t[0], t[2], t[1]), (t[1], t[2], t[0])):
            side = sides.setdefault((a, b), [0, 0])
            side[0 if A.orientation((a, b, c)) > 0 else 1] += v
    return 3, support, {e: max(s) for e, s in sides.items()}


def _label_positions(xy: np.ndarray, edges: Sequence[Edge], sep: float) -> list[tuple[float, float]]:
    """A point on each edge for its label, moved along the edge away from earlier labels."""
    placed: list[tuple[float, float]] = []
    for i, j in edges:
        cands = [(xy[i][0] + t * (xy[j][0] - xy[i][0]), xy[i][1] + t * (xy[j][1] - xy[i][1]))
                 for t in (0.5, 0.36, 0.64, 0.26, 0.74)]  # fmt: skip
        gaps = [min((math.dist(p, q) for q in placed), default=math.inf) for p in cands]
        ok = [k for k, g in enumerate(gaps) if g >= sep]
        placed.append(cands[ok[0]] if ok else cands[int(np.argmax(gaps))])
    return placed


def plot_fractional(
    A: PointConfiguration, x: Mapping[Any, Number], ax: Axes | None = None, title: str | None = None,
    value_labels: bool = True, triangle_labels: bool = False, label_integral: bool = False,
    color: str = _WEIGHT_COLOR, labels: bool = True, hull: bool = False,
) -> Figure:  # fmt: skip
    """A fractional triangulation or fractional edge vector, as in the papers' figures.

    Every edge of positive weight is drawn with width and opacity growing with its weight;
    fractional weights are written on the edges ("1/2", "2/3"), as in TI §2.5 and KITT
    Fig. 4.  For a vector on triangles the triangles are also shaded by their value, and an
    edge's weight is the larger of the sums of ``x`` over the triangles on its two sides.

    Parameters
    ----------
    A : PointConfiguration
    x : mapping label -> value
        Labels are edges ``(i, j)`` or triangles ``(i, j, k)``; values ``int``/``Fraction``
        (exact, printed ``"p/q"``) or floats.  Zero entries are ignored.  From a polytope
        vertex: ``P.point_dict(v)``.
    value_labels : bool
        Write the fractional edge weights (gid ``"value"``).
    triangle_labels : bool
        Write each triangle's value at its centroid (gid ``"triangle-value"``).
    label_integral : bool
        Also write the weights equal to 1.
    color : str
        Colour of the weighted edges (gid ``"weighted-edges"``) and triangles
        (gid ``"weighted-triangles"``).
    hull : bool
        Draw the boundary of conv(A) dashed (gid ``"hull"``) -- for edge vectors without
        the hull edges as coordinates (they are 1 in every triangulation).

    Returns
    -------
    Figure

    Examples
    --------
    >>> from fractions import Fraction
    >>> from geometry.named import convex_polygon
    >>> A = convex_polygon(4)
    >>> fig = plot_fractional(A, {(0, 2): Fraction(1, 2), (1, 3): Fraction(1, 2)})
    >>> sorted(t.get_text() for t in artists(fig.axes[0], "value"))
    ['1/2', '1/2']
    """
    fig, ax = _new(ax)
    xy = _planar(A, "plot_fractional")
    k, support, w = _weights(A, x)
    if hull:
        _draw_hull(ax, A, xy)
    if k == 3 and support:
        tris = sorted(support)
        pc = PolyCollection([xy[list(t)] for t in tris], zorder=1,
                            facecolors=[to_rgba("tab:orange", 0.04 + 0.18 * min(float(support[t]), 1.0)) for t in tris],
                            edgecolors="none")  # fmt: skip
        pc.set_gid("weighted-triangles")
        ax.add_collection(pc)
        if triangle_labels:
            for t in tris:
                c = xy[list(t)].mean(axis=0)
                txt = ax.text(c[0], c[1], format_value(support[t]), fontsize=7, color="saddlebrown", ha="center",
                              va="center", zorder=4)  # fmt: skip
                txt.set_gid("triangle-value")
    edges = sorted(e for e, v in w.items() if v > 0)
    if edges:
        ws = [min(float(w[e]), 1.0) for e in edges]
        _line_collection(ax, xy, edges, "weighted-edges", zorder=2,
                         linewidths=[0.7 + 2.6 * v for v in ws],
                         colors=[to_rgba(color, 0.3 + 0.7 * v) for v in ws])  # fmt: skip
    if value_labels:
        shown = [e for e in edges if label_integral or not _is_integral(w[e])]
        for e, p in zip(shown, _label_positions(xy, shown, 0.06 * _span(xy)), strict=True):
            lab = ax.text(p[0], p[1], format_value(w[e]), fontsize=8, color="darkred", ha="center",
                          va="center", zorder=5,
                          bbox={"boxstyle": "round,pad=0.12", "fc": "white", "ec": "none", "alpha": 0.85})  # fmt: skip
            lab.set_gid("value")
    _finish(ax, A, xy, labels, title if title is not None else f"{A.name or 'x'}: fractional point")
    return fig


def plot_support(
    A: PointConfiguration, x: Mapping[Any, Number], ncols: int = 5, size: float = 1.7,
    suptitle: str | None = None, color: str = "tab:orange",
) -> Figure:  # fmt: skip
    """Small multiples of the support of a fractional point: one panel per nonzero
    coordinate (a triangle or an edge), titled with its label and value.

    Returns
    -------
    Figure
        One Axes per nonzero coordinate, in label order.
    """
    xy = _planar(A, "plot_support")
    k, support, _ = _weights(A, x)
    labs = sorted(support)
    fig, axes = _grid(len(labs), ncols, size)
    for lab, ax in zip(labs, axes, strict=True):
        _line_collection(ax, xy, _edges_of([lab]), "edges", colors=color, lw=1.6, zorder=2)
        if k == 3:
            poly = Polygon(xy[list(lab)], closed=True, fc=to_rgba(color, 0.3), ec="none", zorder=1)
            poly.set_gid("triangles")
            ax.add_patch(poly)
        _finish(ax, A, xy, False, f"x{''.join(map(str, lab)) if A.n <= 10 else lab} = {format_value(support[lab])}",
                fontsize=7, marker=8)  # fmt: skip
    if suptitle:
        fig.suptitle(suptitle)
    return fig


# ------------------------------------------------------------------------- graphs and cuts
def _node_name(v: Any) -> str:
    if isinstance(v, tuple) and all(isinstance(i, int) for i in v):
        return "".join(map(str, v)) if all(0 <= i < 10 for i in v) else ",".join(map(str, v))
    return str(v)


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
        pos: dict[Any, tuple[float, float]] = {}
        seen: dict[tuple[float, float], int] = {}
        r = 0.035 * _span(xy)
        for v in sorted(G.nodes):
            c = xy[list(v)].mean(axis=0)
            key = (round(float(c[0]), 9), round(float(c[1]), 9))
            m = seen.get(key, 0)
            seen[key] = m + 1
            ang = 2.4 * m  # coincident centres (e.g. crossing diagonals) fan out
            pos[v] = (
                float(c[0]) + (r * math.cos(ang) if m else 0.0),
                float(c[1]) + (r * math.sin(ang) if m else 0.0),
            )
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
    G = getattr(graph, "graph", graph)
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
    _finish(ax, A, xy, True, title)
    if is_cut and x is not None:
        lhs, rhs = cut.lhs(x), cut.rhs
        status = "violated" if lhs > rhs else ("satisfied, tight" if lhs == rhs else "satisfied")
        rel = ">" if lhs > rhs else ("=" if lhs == rhs else "<")
        ax.set_title(
            f"{title}\nlhs = {format_value(lhs)} {rel} {format_value(rhs)} = rhs: {status}", fontsize=9
        )
    return fig


# ------------------------------------------------------------------------- 3D
def plot_tetrahedralization(
    A: PointConfiguration, simplices: Iterable[Sequence[int]], interactive: bool = False,
    title: str | None = None, explode: float = 0.0, ax: Axes | None = None, labels: bool = True,
    axes: bool = False,
) -> Any:  # fmt: skip
    """A 3D triangulation, drawn with matplotlib 3D or (``interactive=True``) plotly.

    Parameters
    ----------
    A : PointConfiguration
        In R^3.
    simplices : iterable of tetrahedra
    interactive : bool
        Return a ``plotly.graph_objects.Figure`` (rotatable in a notebook); needs plotly
        (``ImportError`` with the install hint otherwise).
    explode : float
        ``0``: each distinct triangle and edge once (gids ``"faces"``, ``"edges"``).  ``> 0``:
        every tetrahedron moved away from the centre by ``explode`` times its offset, each
        drawn with its own four faces in its own colour and labelled by its vertices (gid
        ``"tetra-label"``) -- the tetrahedra become visible one by one.
    ax : 3D Axes, optional
        Draw here (``fig.add_subplot(projection="3d")``).
    labels : bool
        Point indices (or, exploded, the tetrahedra's vertex lists).
    axes : bool
        Show the 3D axes, ticks and panes (off by default: the shape reads better).

    Returns
    -------
    Figure (matplotlib) or plotly Figure
    """
    if not isinstance(A, PointConfiguration) or A.d != 3:
        d = A.d if isinstance(A, PointConfiguration) else "?"
        raise InvalidConfiguration(f"tetrahedralizations live in R^3; the configuration lives in R^{d}")
    P = np.array([[float(c) for c in p] for p in A.points], dtype=float)
    tets = [_simplex(A, s, 4, "tetrahedron") for s in simplices]
    center = P.mean(axis=0)
    if explode > 0:
        faces = []
        for t in tets:
            shift = explode * (P[list(t)].mean(axis=0) - center)
            faces += [[P[v] + shift for v in t if v != u] for u in t]
    else:
        tri = sorted({tuple(v for v in t if v != u) for t in tets for u in t})
        faces = [[P[v] for v in f] for f in tri]
    edges = _edges_of(tets)
    if interactive:
        try:
            import plotly.graph_objects as go
        except ImportError as e:
            raise ImportError("interactive 3D figures need plotly: pip install plotly") from e
        tri_ix = sorted({tuple(v for v in t if v != u) for t in tets for u in t})
        ex, ey, ez = [], [], []
        for i, j in edges:
            ex += [P[i, 0], P[j, 0], None]
            ey += [P[i, 1], P[j, 1], None]
            ez += [P[i, 2], P[j, 2], None]
        return go.Figure(data=[
            go.Mesh3d(x=P[:, 0], y=P[:, 1], z=P[:, 2], i=[f[0] for f in tri_ix], j=[f[1] for f in tri_ix],
                      k=[f[2] for f in tri_ix], opacity=0.15, name="faces"),
            go.Scatter3d(x=ex, y=ey, z=ez, mode="lines", name="edges"),
            go.Scatter3d(x=P[:, 0], y=P[:, 1], z=P[:, 2], mode="markers+text", name="points",
                         text=[str(n) for n in range(A.n)]),
        ], layout={"title": title or A.name or "tetrahedralization"})  # fmt: skip
    from mpl_toolkits.mplot3d.art3d import Line3DCollection, Poly3DCollection

    if ax is None:
        fig = Figure(figsize=(5, 5), layout="constrained")
        ax3: Any = fig.add_subplot(projection="3d")
    else:
        fig, ax3 = _figure_of(ax), ax
    if explode > 0:  # one colour per tetrahedron, labelled at its (moved) centroid
        cols = [to_rgba(_SET_COLORS[k % len(_SET_COLORS)], 0.22) for k in range(len(tets)) for _ in range(4)]
        pc = Poly3DCollection(faces, facecolors=cols, edgecolors=(0, 0, 0, 0.45), lw=0.5)
    else:
        pc = Poly3DCollection(faces, facecolors=to_rgba(_EDGE_COLOR, 0.07), edgecolors=to_rgba(_EDGE_COLOR, 0.5),
                              lw=0.5)  # fmt: skip
    pc.set_gid("faces")
    ax3.add_collection3d(pc)
    if explode <= 0:
        lc = Line3DCollection([[P[i], P[j]] for i, j in edges], colors=_EDGE_COLOR, lw=0.9)
        lc.set_gid("edges")
        ax3.add_collection3d(lc)
        pts = ax3.scatter(P[:, 0], P[:, 1], P[:, 2], color="black", s=12)
        pts.set_gid("points")
        if labels:
            for n, p in enumerate(P):
                ax3.text(p[0], p[1], p[2], str(n), fontsize=8, gid="point-label")
    elif labels:
        for t in tets:
            c = P[list(t)].mean(axis=0) * (1 + explode) - explode * center
            ax3.text(c[0], c[1], c[2], _node_name(t), fontsize=7, ha="center", gid="tetra-label")
    lo, hi = P.min(axis=0), P.max(axis=0)
    if explode > 0:
        lo, hi = lo - explode * (hi - lo) / 2, hi + explode * (hi - lo) / 2
    ax3.set_xlim(lo[0], hi[0])
    ax3.set_ylim(lo[1], hi[1])
    ax3.set_zlim(lo[2], hi[2])
    if not axes:
        ax3.set_axis_off()
    ax3.set_title(title or A.name or f"{len(tets)} tetrahedra", fontsize=10)
    return fig


# ------------------------------------------------------------------------- experiments
_KINDS = {"D": "Delaunay", "W": "min weight", "C": "min cardinality", "AR": "min max aspect ratio"}
_MARKERS = {"D": "o", "W": "s", "C": "^", "AR": "D"}


def _quantity(record: Any, quantity: str) -> float | None:
    if record is None:
        return None
    if isinstance(record, Mapping):
        v = record.get(quantity)
        return None if v is None else float(v)
    return float(record)


def plot_experiment(
    data: Mapping[Any, Sequence[Mapping[str, Any]]], quantity: str, title: str | None = None,
    ax: Axes | None = None, kinds: Sequence[str] = ("D", "W", "C", "AR"), ylabel: str | None = None,
) -> Figure:  # fmt: skip
    """Tajima-Imai Figs. 5-7: one quantity of the triangulations D (Delaunay), W (min
    weight), C (min cardinality), AR (min max aspect ratio), one marker per random set,
    grouped by point count, with each kind's mean joined across the counts.

    Parameters
    ----------
    data : mapping n -> list of per-set records
        Each record maps a kind (``"D"``, ``"W"``...) to a dict of quantities
        (``{"cardinality": 31, "weight": 12.5, ...}``) or directly to the number; missing
        kinds or quantities are skipped.  Keys ``n`` may be ints or strings.
    quantity : str
        E.g. ``"cardinality"`` (Fig. 5), ``"weight"`` (Fig. 6), ``"max_aspect_ratio"``
        (Fig. 7).
    kinds : sequence of str
        Which triangulations to show, in this order.

    Returns
    -------
    Figure
        One scatter per kind (gid ``"experiment:KIND"``, one point per set), one line of
        means per kind (gid ``"mean:KIND"``).
    """
    fig, ax = _new(ax, (6, 4))
    ns = sorted(data, key=lambda s: int(s))
    width = 0.6 / max(len(kinds), 1)
    for k_i, kind in enumerate(kinds):
        xs, ys, mx, my = [], [], [], []
        for n_i, n in enumerate(ns):
            vals = [v for v in (_quantity(rec.get(kind), quantity) for rec in data[n]) if v is not None]
            off = n_i + (k_i - (len(kinds) - 1) / 2) * width
            xs += [off] * len(vals)
            ys += vals
            if vals:
                mx.append(off)
                my.append(sum(vals) / len(vals))
        name = f"{kind} ({_KINDS.get(kind, kind)})"
        sc = ax.scatter(xs, ys, marker=_MARKERS.get(kind, "o"), label=name, alpha=0.65, s=22,
                        color=_SET_COLORS[k_i % len(_SET_COLORS)])  # fmt: skip
        sc.set_gid(f"experiment:{kind}")
        (line,) = ax.plot(mx, my, color=_SET_COLORS[k_i % len(_SET_COLORS)], lw=1, alpha=0.8)
        line.set_gid(f"mean:{kind}")
    ax.set_xticks(range(len(ns)))
    ax.set_xticklabels([f"n = {n}" for n in ns])
    ax.set_ylabel(ylabel or quantity.replace("_", " "))
    ax.legend(fontsize=7)
    ax.set_title(title or f"{quantity.replace('_', ' ')} of triangulations (TI Figs. 5-7)", fontsize=10)
    return fig


def _column(rows: Sequence[Mapping[str, Any]], key: str) -> list[float]:
    out = []
    for r in rows:
        if key not in r:
            raise InvalidConfiguration(f"row {dict(r)} has no column {key!r}")
        out.append(float(r[key]))
    return out


def plot_table(
    rows: Sequence[Mapping[str, Any]], x: str, ys: Sequence[str],
    paper: Sequence[Mapping[str, Any]] | Mapping[str, Sequence[float]] | None = None,
    title: str = "", logy: bool = True, ax: Axes | None = None, ylabel: str | None = None,
    names: Mapping[str, str] | None = None,
) -> Figure:  # fmt: skip
    """A table as curves against ``x``: tripoly's values (solid) next to the paper's (dashed).

    For Tajima-Imai Tables 2 and 3 pass ``paper=TI_TABLE2`` (or :data:`TI_TABLE3`), whose
    columns are ``n, rows, columns, ip_seconds, other_seconds``.

    Parameters
    ----------
    rows : sequence of mappings
        tripoly's measurements, one per ``x`` value.
    x : str
        The column on the horizontal axis (``"n"``).
    ys : sequence of str
        The columns drawn (e.g. ``("rows", "columns")`` or ``("ip_seconds",)``).
    paper : sequence of mappings, or mapping column -> values, optional
        The paper's rows (matched by their own ``x`` column), or -- the older form -- per
        column a list aligned with ``rows``.
    logy : bool
        Logarithmic vertical axis (the tables span four orders of magnitude).
    names : mapping column -> legend name, optional

    Returns
    -------
    Figure
        Lines with gid ``"tripoly:COLUMN"`` and ``"paper:COLUMN"``.
    """
    fig, ax = _new(ax, (6, 4))
    xs = _column(rows, x)
    for k, y in enumerate(ys):
        c = _SET_COLORS[k % len(_SET_COLORS)]
        label = (names or {}).get(y, y.replace("_", " "))
        (line,) = ax.plot(xs, _column(rows, y), marker="o", color=c, label=f"tripoly: {label}")
        line.set_gid(f"tripoly:{y}")
        if paper is None:
            continue
        if isinstance(paper, Mapping):
            if y not in paper:
                continue
            px, py = xs[: len(paper[y])], [float(v) for v in paper[y]][: len(xs)]
        else:
            pr = [r for r in paper if y in r]
            px, py = _column(pr, x), _column(pr, y)
        (pl,) = ax.plot(px, py, ls="--", marker="x", color=c, alpha=0.75, label=f"paper: {label}")
        pl.set_gid(f"paper:{y}")
    if logy:
        ax.set_yscale("log")
    ax.set_xlabel(x)
    if ylabel:
        ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    ax.set_title(title, fontsize=10)
    return fig
