"""Shared helpers of :mod:`tripoly.plotting`: new figures, planar coordinates, checked
simplices, labels, artist lookup by ``gid``."""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from fractions import Fraction
from typing import Any

import numpy as np
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure

from geometry.configuration import PointConfiguration, format_fraction
from geometry.errors import InvalidConfiguration

Edge = tuple[int, int]
Number = int | Fraction | float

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


LABELS_MAX_POINTS = 50
"""Point indices are written by default up to this many points (beyond: unreadable)."""


def auto_style(
    n: int, labels: bool | None = None, point_size: float | None = None, line_width: float | None = None
) -> tuple[bool, float, float]:
    """``(labels, point_size, line_width)`` for ``n`` points: given values win, ``None`` is automatic.

    Automatic: labels up to :data:`LABELS_MAX_POINTS` points; marker area 22 pt^2 and line
    width 1.3 pt up to 50 points, shrinking beyond so that 2,000 points stay a readable
    mesh (marker area about 1.4 pt^2, lines about 0.2 pt).

    Examples
    --------
    >>> auto_style(6)
    (True, 22.0, 1.3)
    >>> labels, size, width = auto_style(2000)
    >>> labels, round(size, 2), round(width, 2)
    (False, 1.38, 0.21)
    >>> auto_style(2000, labels=True, point_size=5, line_width=0.5)
    (True, 5.0, 0.5)
    """
    ratio = min(1.0, LABELS_MAX_POINTS / max(n, 1))
    lab = n <= LABELS_MAX_POINTS if labels is None else bool(labels)
    size = 22.0 * ratio**0.75 if point_size is None else float(point_size)
    width = max(0.15, 1.3 * ratio**0.5) if line_width is None else float(line_width)
    if size < 0 or width < 0:
        raise InvalidConfiguration(f"point size and line width must be >= 0, got {size:g} and {width:g}")
    return lab, size, width


def _finish(ax: Axes, A: PointConfiguration, xy: np.ndarray, labels: bool, title: str | None,
            fontsize: float = 9, marker: float = 22) -> None:  # fmt: skip
    """Points on top, their indices, equal aspect, no ticks, a title."""
    pts = ax.scatter(xy[:, 0], xy[:, 1], s=marker, color="black", zorder=6, linewidths=0)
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


def _draw_hull(ax: Axes, A: PointConfiguration, xy: np.ndarray, lw: float = 1.0) -> None:
    lc = LineCollection(_hull_segments(A, xy), colors="0.5", linestyles="--", lw=lw, zorder=1)
    lc.set_gid("hull")
    ax.add_collection(lc)


def _line_collection(ax: Axes, xy: np.ndarray, edges: Sequence[Edge], gid: str, **kw: Any) -> LineCollection:
    lc = LineCollection([[tuple(xy[i]), tuple(xy[j])] for i, j in edges], **kw)
    lc.set_gid(gid)
    ax.add_collection(lc)
    return lc


def simplex_name(s: Sequence[int], prefix: str = "") -> str:
    """The unambiguous name of a simplex or coordinate: ``[0,1,4]``, ``x[0,1,4]``, ``x[2,11,13]``.

    (Names like ``x014`` are ambiguous from 11 points on: ``x1113`` is ``[1,11,3]`` or
    ``[11,1,3]``.)

    Examples
    --------
    >>> simplex_name((0, 1, 4), "x"), simplex_name([2, 11, 13])
    ('x[0,1,4]', '[2,11,13]')
    """
    return prefix + "[" + ",".join(str(int(i)) for i in s) + "]"


def _node_name(v: Any) -> str:
    if isinstance(v, tuple) and all(isinstance(i, int | np.integer) for i in v):
        return simplex_name(v)
    return str(v)
