"""Figures: configurations, (fractional) triangulations, intersection graphs, cuts, charts.

Every function builds a :class:`matplotlib.figure.Figure` directly (no ``pyplot``: no global
figure registry, no backend switch, nothing shown), draws into it -- or into the ``ax``
given -- and returns the Figure.  It works headless; save with ``fig.savefig(path)``, or
let a notebook display the returned Figure.  Coordinates are converted to floats only
here, for drawing; values (weights, cut sides) stay exact and are printed as ``"p/q"``.

Figures scale: point indices are written up to 50 points (``labels=None``, the
default), marker size and line width shrink with the number of points unless
``point_size`` / ``line_width`` are given (:func:`auto_style`), and simplices are named
``[0,1,4]`` / coordinates ``x[0,1,4]`` (:func:`simplex_name`), never ``x014``.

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

from tripoly.plotting._base import LABELS_MAX_POINTS, artist, artists, auto_style, format_value, simplex_name
from tripoly.plotting.charts import plot_experiment, plot_table
from tripoly.plotting.graphs import plot_cut, plot_intersection_graph
from tripoly.plotting.planar import (
    plot_configuration,
    plot_edge_sets,
    plot_fractional,
    plot_support,
    plot_triangulation,
    plot_triangulations,
)
from tripoly.plotting.space import plot_tetrahedralization

__all__ = [
    "LABELS_MAX_POINTS",
    "artist",
    "artists",
    "auto_style",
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
    "simplex_name",
]
