"""The intersection graphs of planar configurations: segments (KITT §2) and triangles (TI §2.5).

:class:`EdgeGraph` has the segments ``e_ij`` as nodes, adjacent when they cross; its maximum
independent sets are the triangulations (Kyoda-Imai-Takeuchi-Tajima, ISAAC 1997, §2).
:class:`TriangleGraph` is the analogous graph of triangles used by the triangle-form cuts of
Tajima-Imai §2.5.  The conventions (hull edges, ``fine``) are those of :mod:`polytopes.edge`,
which builds the polytopes P_rel, P_ind and P_max on these graphs; the cut families of
:mod:`polytopes.cuts` live on them too.

Examples
--------
>>> from geometry.configuration import PointConfiguration
>>> G = edge_graph(PointConfiguration([[0, 0], [2, 0], [2, 2], [0, 2]]))
>>> G.labels, G.M
(((0, 2), (1, 3)), 1)
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable
from functools import cached_property, lru_cache
from typing import Literal

import networkx as nx

from geometry.configuration import PointConfiguration, Simplex
from geometry.empty import empty_simplices
from geometry.errors import InvalidConfiguration
from geometry.hull import hull_facets
from geometry.simplices import simplices
from polytopes.polytope import Constraint

Edge = tuple[int, ...]
"""An edge: the sorted pair ``(i, j)``, ``i < j`` (a 1-simplex)."""

__all__ = ["Edge", "EdgeGraph", "IntersectionGraph", "TriangleGraph", "edge_graph", "triangle_graph"]


def _require_plane(A: PointConfiguration, what: str) -> None:
    if not isinstance(A, PointConfiguration):
        raise InvalidConfiguration(f"{what} needs a PointConfiguration, got {type(A).__name__}")
    if A.d != 2:
        raise InvalidConfiguration(
            f"{what} is defined in the plane only (KITT §2); the configuration lives in R^{A.d}"
        )
    A.require_full_dimension(what)


class IntersectionGraph:
    """An intersection graph of simplices of a planar configuration (base class).

    Attributes
    ----------
    A : PointConfiguration
    labels : tuple
        The coordinates (nodes), sorted; coordinate ``k`` is ``labels[k]``.
    index : dict
        ``label -> position in labels``.
    graph : networkx.Graph
        Nodes are the labels; an edge joins two simplices that intersect improperly.
    kind : str
        ``"edge"`` or ``"triangle"``.
    fine : bool
        Whether the coordinates are restricted to simplices of spanning triangulations.
    """

    kind: Literal["edge", "triangle"]
    A: PointConfiguration
    labels: tuple[Simplex, ...]
    index: dict[Simplex, int]
    graph: nx.Graph
    fine: bool

    def _set_nodes(self, labels: Iterable[Simplex], pairs: Iterable[tuple[int, int]]) -> None:
        self.labels = tuple(labels)
        self.index = {lab: k for k, lab in enumerate(self.labels)}
        G = nx.Graph()
        G.add_nodes_from(self.labels)
        G.add_edges_from((self.labels[a], self.labels[b]) for a, b in pairs)
        self.graph = G

    @cached_property
    def adjacency(self) -> tuple[frozenset[int], ...]:
        """Neighbours of each coordinate, as positions into :attr:`labels`."""
        idx = self.index
        return tuple(frozenset(idx[v] for v in self.graph[lab]) for lab in self.labels)

    def constraint(
        self,
        coeffs: dict[Hashable, object],
        rhs: object,
        *,
        sense: Literal["<=", ">=", "=="] = "<=",
        name: str | None = None,
    ) -> Constraint:
        """A :class:`~polytopes.polytope.Constraint` on these coordinates."""
        return Constraint.from_dict(self.labels, coeffs, rhs, sense=sense, name=name)

    def __repr__(self) -> str:
        return (
            f"<{type(self).__name__} of {self.A!r}: {len(self.labels)} nodes, "
            f"{self.graph.number_of_edges()} intersecting pairs>"
        )


class EdgeGraph(IntersectionGraph):
    """The edge intersection graph of a planar configuration (KITT §2, §5).

    Parameters
    ----------
    A : PointConfiguration
        A full-dimensional configuration in the plane.
    hull_edges : bool
        Whether the hull edges (in every triangulation, crossing nothing) are coordinates.
    fine : bool
        ``True``: drop segments with a point of A in their relative interior (they are in
        no spanning triangulation); ``False``: keep all segments (see the module docstring).

    Attributes
    ----------
    labels : tuple of (i, j)
        The coordinate edges, lexicographically sorted.
    hull : tuple of (i, j)
        The hull edges (coordinates only when ``hull_edges``).
    dropped : tuple of (i, j)
        Segments left out because they contain a point (``fine`` only).
    boundary_points : frozenset of int
        Points on the boundary of conv(A).
    M : int
        Edges of a spanning triangulation among the coordinates:
        ``3n - 3 - b`` minus the excluded hull edges.

    Examples
    --------
    >>> from geometry.configuration import PointConfiguration
    >>> G = EdgeGraph(PointConfiguration([[0, 0], [4, 0], [0, 4], [1, 1]]))
    >>> G.labels, G.M, G.graph.number_of_edges()
    (((0, 3), (1, 3), (2, 3)), 3, 0)
    >>> EdgeGraph(PointConfiguration([[0, 0], [2, 0], [2, 2], [0, 2], [1, 1]])).dropped
    ((0, 2), (1, 3))
    """

    kind = "edge"

    def __init__(self, A: PointConfiguration, hull_edges: bool = False, fine: bool = True) -> None:
        _require_plane(A, "the edge intersection graph")
        from geometry.intersection import crossing_pairs

        self.A = A
        self.fine = bool(fine)
        self.hull_edges_included = bool(hull_edges)
        facets = hull_facets(A)
        self.boundary_points = frozenset().union(*facets)
        all_pairs = simplices(A, 1)
        empty = set(empty_simplices(A, 1))
        # hull edges: boundary segments that are in every triangulation of the given kind
        hull: set[Edge] = set()
        for f in facets:
            if self.fine:
                hull.update(e for e in _pairs(f) if e in empty)
            elif len(f) == 2:
                hull.add(_edge(*f))
        self.hull: tuple[Edge, ...] = tuple(sorted(hull))
        candidates = [e for e in all_pairs if e in empty] if self.fine else list(all_pairs)
        self.dropped: tuple[Edge, ...] = tuple(e for e in all_pairs if e not in empty) if self.fine else ()
        labels = [e for e in candidates if hull_edges or e not in hull]
        pairs = crossing_pairs(A, labels) if len(labels) > 1 else []
        self._set_nodes(labels, pairs)
        b = len(self.boundary_points)
        excluded = 0 if hull_edges else len(hull)
        self.M = 3 * A.n - 3 - b - excluded

    def sum_constraint(self, equality: bool = True) -> Constraint:
        """``sum x == M`` (or ``<= M``) over the coordinates (KITT §5)."""
        return self.constraint(
            {e: 1 for e in self.labels},
            self.M,
            sense="==" if equality else "<=",
            name="cardinality:M" if equality else "cardinality:<=M",
        )


class TriangleGraph(IntersectionGraph):
    """The intersection graph of the triangles of a planar configuration (TI §2.5).

    Parameters
    ----------
    A : PointConfiguration
    fine : bool
        ``False`` (default): all (non-degenerate) triangles, the columns of P2 over all
        triangles; ``True``: only the empty triangles (spanning triangulations, TI §2.4.2).

    Examples
    --------
    >>> from geometry.configuration import PointConfiguration
    >>> A = PointConfiguration([[0, 0], [10, 0], [3, 9], [-8, 6], [-8, -6], [3, -9]])
    >>> T = TriangleGraph(A)
    >>> len(T.labels), T.graph.has_edge((1, 2, 3), (2, 3, 4))
    (20, True)
    >>> T.graph.has_edge((1, 2, 3), (3, 4, 5))
    False
    """

    kind = "triangle"

    def __init__(self, A: PointConfiguration, fine: bool = False) -> None:
        _require_plane(A, "the triangle intersection graph")
        from geometry.intersection import incompatibility_masks

        self.A = A
        self.fine = bool(fine)
        labels = empty_simplices(A) if self.fine else simplices(A, 2)
        labels = tuple(sorted(labels))
        masks = incompatibility_masks(A, labels)
        pairs = [(a, b) for a in range(len(labels)) for b in _bits(int(masks[a])) if a < b]
        self._set_nodes(labels, pairs)


def _edge(i: int, j: int) -> Edge:
    return (i, j) if i < j else (j, i)


def _pairs(points: Iterable[int]) -> Iterable[Edge]:
    s = sorted(points)
    return ((s[a], s[b]) for a in range(len(s)) for b in range(a + 1, len(s)))


def _bits(mask: int) -> Iterable[int]:
    while mask:
        low = mask & -mask
        yield low.bit_length() - 1
        mask ^= low


@lru_cache(maxsize=64)
def _edge_graph(A: PointConfiguration, hull_edges: bool, fine: bool) -> EdgeGraph:
    return EdgeGraph(A, hull_edges=hull_edges, fine=fine)


@lru_cache(maxsize=64)
def _triangle_graph(A: PointConfiguration, fine: bool) -> TriangleGraph:
    return TriangleGraph(A, fine=fine)


def edge_graph(A: PointConfiguration, hull_edges: bool = False, fine: bool = True) -> EdgeGraph:
    """A cached :class:`EdgeGraph` (configurations are immutable and hashable)."""
    return _edge_graph(A, bool(hull_edges), bool(fine))


def _coordinates(A: PointConfiguration, hull_edges: bool, fine: bool) -> EdgeGraph:
    """The edge graph of a polytope; refuses configurations without edge coordinates."""
    G = edge_graph(A, hull_edges, fine)
    if not G.labels:
        raise InvalidConfiguration(
            f"{A!r} has no edge coordinates besides the {len(G.hull)} hull edges (it has a "
            "single triangulation); pass hull_edges=True to get a polytope"
        )
    return G


def triangle_graph(A: PointConfiguration, fine: bool = False) -> TriangleGraph:
    """A cached :class:`TriangleGraph`."""
    return _triangle_graph(A, bool(fine))
