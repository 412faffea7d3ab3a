"""Charts of experiments: Tajima-Imai Figs. 5-7 and Tables 2, 3 next to the paper's numbers.

The data come from :mod:`formulations.experiments` (``figures_data``, ``table_rows``; the
paper's tables are its ``TABLE2`` and ``TABLE3``); any mappings with the same keys work.
"""

from __future__ import annotations

import statistics
from collections.abc import Mapping, Sequence
from typing import Any

from matplotlib.axes import Axes
from matplotlib.figure import Figure

from geometry.errors import InvalidConfiguration
from tripoly.plotting._base import (
    _SET_COLORS,
    _new,
)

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


def _by_size(data: Any) -> dict[Any, list[Mapping[str, Any]]]:
    """``{n: [records]}`` from the accepted forms of :func:`plot_experiment`'s data."""
    if isinstance(data, Mapping) and "instances" in data:
        data = data["instances"]
    if isinstance(data, Mapping):
        return {n: list(recs) for n, recs in data.items()}
    out: dict[Any, list[Mapping[str, Any]]] = {}
    for rec in data:
        if not isinstance(rec, Mapping) or "n" not in rec:
            raise InvalidConfiguration(f"an experiment record needs its point count 'n': {rec!r}")
        out.setdefault(rec["n"], []).append(rec)
    return out


def plot_experiment(
    data: Any, quantity: str, title: str | None = None, ax: Axes | None = None,
    kinds: Sequence[str] = ("D", "W", "C", "AR"), ylabel: str | None = None, logy: bool = False,
    center: str = "mean",
) -> Figure:  # fmt: skip
    """Tajima-Imai Figs. 5-7: one quantity of the triangulations D (Delaunay), W (min
    weight), C (min cardinality), AR (min max aspect ratio), one marker per random set,
    grouped by point count, with each kind's mean joined across the counts.

    Parameters
    ----------
    data : figures data, list of records, or mapping n -> list of records
        The output of :func:`formulations.experiments.figures_data` (its ``"instances"``),
        a list of per-set records each with its ``"n"``, or ``{n: [records]}``.  A record
        maps a kind (``"D"``, ``"W"``...) to a dict of quantities (``{"cardinality": 31,
        "weight": 12.5, ...}``) or directly to the number; missing kinds or quantities are
        skipped.  Point counts may be ints or strings.
    quantity : str
        E.g. ``"cardinality"`` (Fig. 5), ``"weight"`` (Fig. 6), ``"max_aspect_ratio"``
        (Fig. 7).
    kinds : sequence of str
        Which triangulations to show, in this order.
    logy : bool
        Logarithmic vertical axis (aspect ratios of slivers span orders of magnitude).
    center : {"mean", "median"}
        The statistic joined across the point counts (the median resists outliers).

    Returns
    -------
    Figure
        One scatter per kind (gid ``"experiment:KIND"``, one point per set), one line of
        means (or medians) per kind (gid ``"mean:KIND"`` or ``"median:KIND"``).
    """
    if center not in ("mean", "median"):
        raise InvalidConfiguration(f"center must be 'mean' or 'median', got {center!r}")
    fig, ax = _new(ax, (6, 4))
    data = _by_size(data)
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
                my.append(sum(vals) / len(vals) if center == "mean" else statistics.median(vals))
        name = f"{kind} ({_KINDS.get(kind, kind)})"
        sc = ax.scatter(xs, ys, marker=_MARKERS.get(kind, "o"), label=name, alpha=0.65, s=22,
                        color=_SET_COLORS[k_i % len(_SET_COLORS)])  # fmt: skip
        sc.set_gid(f"experiment:{kind}")
        (line,) = ax.plot(mx, my, color=_SET_COLORS[k_i % len(_SET_COLORS)], lw=1, alpha=0.8)
        line.set_gid(f"{center}:{kind}")
    ax.set_xticks(range(len(ns)))
    ax.set_xticklabels([f"n = {n}" for n in ns])
    ax.set_ylabel(ylabel or quantity.replace("_", " "))
    if logy:
        ax.set_yscale("log")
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
    paper: Sequence[Mapping[str, Any]] | Mapping[str, Sequence[float]] | str | None = None,
    title: str = "", logy: bool = True, ax: Axes | None = None, ylabel: str | None = None,
    names: Mapping[str, str] | None = None,
) -> Figure:  # fmt: skip
    """A table as curves against ``x``: tripoly's values (solid) next to the paper's (dashed).

    For Tajima-Imai Tables 2 and 3: ``rows`` from :func:`formulations.experiments.table_rows`
    and ``paper="_paper"`` (its ``rows_paper``, ``columns_paper``... columns), or the whole
    paper table as rows built from :data:`formulations.experiments.TABLE2`.

    Parameters
    ----------
    rows : sequence of mappings
        tripoly's measurements, one per ``x`` value.
    x : str
        The column on the horizontal axis (``"n"``).
    ys : sequence of str
        The columns drawn (e.g. ``("rows", "columns")`` or ``("ip_seconds",)``).
    paper : sequence of mappings, mapping column -> values, or str, optional
        The paper's rows (with their own ``x`` column); per column a list aligned with
        ``rows``; or a suffix: the paper's value of column ``y`` is ``row[y + suffix]`` in
        ``rows`` itself (rows without it are skipped).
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
        if isinstance(paper, str):
            pr = [r for r in rows if r.get(y + paper) is not None]
            px, py = _column(pr, x), _column(pr, y + paper)
        elif isinstance(paper, Mapping):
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
