"""Planar figures: configurations, triangulations, edge sets, fractional points (TI §2.5,
KITT Fig. 4)."""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from fractions import Fraction
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.collections import PolyCollection
from matplotlib.colors import to_rgba
from matplotlib.figure import Figure
from matplotlib.patches import Polygon

from geometry.configuration import PointConfiguration
from geometry.errors import InvalidConfiguration
from tripoly.plotting._base import (
    _EDGE_COLOR,
    _SET_COLORS,
    _WEIGHT_COLOR,
    Edge,
    Number,
    _draw_hull,
    _edges_of,
    _finish,
    _grid,
    _is_integral,
    _line_collection,
    _new,
    _planar,
    _simplex,
    _span,
    auto_style,
    format_value,
    simplex_name,
)


# ------------------------------------------------------------------------- configurations
def plot_configuration(
    A: PointConfiguration, ax: Axes | None = None, labels: bool | None = None, title: str | None = None,
    hull: bool = False, highlight: Iterable[int] = (), point_size: float | None = None,
    line_width: float | None = None,
) -> Figure:  # fmt: skip
    """The points of a planar configuration with their indices.

    Parameters
    ----------
    A : PointConfiguration
        In the plane.
    ax : Axes, optional
        Draw here instead of a new figure.
    labels : bool, optional
        Write each point's index next to it; default (``None``): only up to 50 points.
    point_size, line_width : float, optional
        Marker area (pt^2) and line width (pt); default: automatic, smaller for many
        points (:func:`tripoly.plotting.auto_style`).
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
    labels, point_size, line_width = auto_style(A.n, labels, point_size, line_width)
    if hull:
        _draw_hull(ax, A, xy, line_width)
    hl = sorted({_simplex(A, [i], 1, "highlighted point")[0] for i in highlight})
    if hl:
        ring = ax.scatter(xy[hl, 0], xy[hl, 1], s=120, facecolors="none", edgecolors="red", lw=1.5, zorder=5)
        ring.set_gid("highlight")
    _finish(ax, A, xy, labels, title, marker=point_size)
    return fig


def plot_triangulation(
    A: PointConfiguration, simplices: Iterable[Sequence[int]], ax: Axes | None = None,
    title: str | None = None, labels: bool | None = None, color: str = _EDGE_COLOR, fill: bool = True,
    point_size: float | None = None, line_width: float | None = None,
) -> Figure:  # fmt: skip
    """A planar triangulation: each distinct edge drawn once, triangles filled lightly.

    Parameters
    ----------
    A : PointConfiguration
    simplices : iterable of triangles
        A :class:`~geometry.triangulation.Triangulation` or any iterable of index triples.
    ax, title, labels, point_size, line_width
        As in :func:`plot_configuration` (labels only up to 50 points by default).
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
    >>> from tripoly.plotting import artist
    >>> A = pentagon_center()
    >>> fig = plot_triangulation(A, [(0, 1, 2), (0, 2, 3), (0, 3, 4), (0, 4, 5), (0, 1, 5)])
    >>> len(artist(fig.axes[0], "edges").get_segments())
    10
    """
    fig, ax = _new(ax)
    xy = _planar(A, "plot_triangulation")
    labels, point_size, line_width = auto_style(A.n, labels, point_size, line_width)
    tris = [_simplex(A, s, 3, "triangle") for s in simplices]
    if fill and tris:
        pc = PolyCollection(
            [xy[list(t)] for t in tris], facecolors=to_rgba(color, 0.13), edgecolors="none", zorder=1
        )
        pc.set_gid("triangles")
        ax.add_collection(pc)
    _line_collection(ax, xy, _edges_of(tris), "edges", colors=color, lw=line_width, zorder=2)
    _finish(ax, A, xy, labels, title, marker=point_size)
    return fig


def plot_triangulations(
    A: PointConfiguration, triangulations: Iterable[Iterable[Sequence[int]]], ncols: int = 4,
    titles: Sequence[str] | None = None, size: float = 2.0, suptitle: str | None = None,
    labels: bool | None = None, color: str = _EDGE_COLOR, point_size: float | None = None,
    line_width: float | None = None,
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
        plot_triangulation(A, T, ax=ax, title=name, labels=labels, color=color, point_size=point_size,
                           line_width=line_width)  # fmt: skip
        for t in ax.texts:
            t.set_fontsize(6)
        ax.title.set_fontsize(8)
    if suptitle:
        fig.suptitle(suptitle)
    return fig


def plot_edge_sets(
    A: PointConfiguration, sets: Mapping[str, Iterable[Sequence[int]]], ax: Axes | None = None,
    title: str | None = None, labels: bool | None = None, styles: Mapping[str, Mapping[str, Any]] | None = None,
    point_size: float | None = None, line_width: float | None = None,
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
    labels, point_size, line_width = auto_style(A.n, labels, point_size, line_width)
    for k, (name, items) in enumerate(sets.items()):
        simp = [_simplex(A, s, None, f"member of {name!r}") for s in items]
        edges = _edges_of(simp)
        kw: dict[str, Any] = {"colors": _SET_COLORS[k % len(_SET_COLORS)],
                              "lw": line_width * max(0.6, 1.8 - 0.45 * k), "linestyles": "-" if k == 0 else "--",
                              "zorder": 3 + k}  # fmt: skip
        if styles and name in styles:
            kw.update(styles[name])
        _line_collection(ax, xy, edges, name, label=f"{name} ({len(edges)})", **kw)
    _finish(ax, A, xy, labels, title, marker=point_size)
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
    color: str = _WEIGHT_COLOR, labels: bool | None = None, hull: bool = False,
    point_size: float | None = None, line_width: float | None = None,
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
    labels, point_size, line_width
        As in :func:`plot_configuration`; an edge of weight ``w`` is drawn
        ``line_width * (0.55 + 2 w)`` wide.

    Returns
    -------
    Figure

    Examples
    --------
    >>> from fractions import Fraction
    >>> from geometry.named import convex_polygon
    >>> from tripoly.plotting import artists
    >>> A = convex_polygon(4)
    >>> fig = plot_fractional(A, {(0, 2): Fraction(1, 2), (1, 3): Fraction(1, 2)})
    >>> sorted(t.get_text() for t in artists(fig.axes[0], "value"))
    ['1/2', '1/2']
    """
    fig, ax = _new(ax)
    xy = _planar(A, "plot_fractional")
    labels, point_size, line_width = auto_style(A.n, labels, point_size, line_width)
    k, support, w = _weights(A, x)
    if hull:
        _draw_hull(ax, A, xy, line_width)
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
                         linewidths=[line_width * (0.55 + 2.0 * v) for v in ws],
                         colors=[to_rgba(color, 0.3 + 0.7 * v) for v in ws])  # fmt: skip
    if value_labels:
        shown = [e for e in edges if label_integral or not _is_integral(w[e])]
        for e, p in zip(shown, _label_positions(xy, shown, 0.06 * _span(xy)), strict=True):
            lab = ax.text(p[0], p[1], format_value(w[e]), fontsize=8, color="darkred", ha="center",
                          va="center", zorder=5,
                          bbox={"boxstyle": "round,pad=0.12", "fc": "white", "ec": "none", "alpha": 0.85})  # fmt: skip
            lab.set_gid("value")
    _finish(ax, A, xy, labels, title if title is not None else f"{A.name or 'x'}: fractional point",
            marker=point_size)  # fmt: skip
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
        _finish(ax, A, xy, False, f"{simplex_name(lab, 'x')} = {format_value(support[lab])}", fontsize=7,
                marker=min(8.0, auto_style(A.n)[1]))  # fmt: skip
    if suptitle:
        fig.suptitle(suptitle)
    return fig
