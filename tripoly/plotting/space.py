"""Tetrahedralizations in R^3: matplotlib 3D, or plotly when asked and installed."""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.colors import to_rgba
from matplotlib.figure import Figure

from geometry.configuration import PointConfiguration
from geometry.errors import InvalidConfiguration
from tripoly.plotting._base import (
    _EDGE_COLOR,
    _SET_COLORS,
    _edges_of,
    _figure_of,
    _node_name,
    _simplex,
    auto_style,
)


# ------------------------------------------------------------------------- 3D
def plot_tetrahedralization(
    A: PointConfiguration, simplices: Iterable[Sequence[int]], interactive: bool = False,
    title: str | None = None, explode: float = 0.0, ax: Axes | None = None, labels: bool | None = None,
    axes: bool = False, point_size: float | None = None, line_width: float | None = None,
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
    labels : bool, optional
        Point indices (or, exploded, the tetrahedra's vertex lists); default: up to 50 points.
    point_size, line_width : float, optional
        Marker area and edge width; default: automatic (:func:`tripoly.plotting.auto_style`).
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
    labels, point_size, line_width = auto_style(A.n, labels, point_size, line_width)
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
        lc = Line3DCollection([[P[i], P[j]] for i, j in edges], colors=_EDGE_COLOR, lw=0.7 * line_width)
        lc.set_gid("edges")
        ax3.add_collection3d(lc)
        pts = ax3.scatter(P[:, 0], P[:, 1], P[:, 2], color="black", s=0.55 * point_size)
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
