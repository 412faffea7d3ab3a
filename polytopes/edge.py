"""The edge formulation of planar triangulations: intersection graphs and P_rel, P_ind, P_max.

Kyoda-Imai-Takeuchi-Tajima (KITT, ISAAC 1997, §2 and §5) view a triangulation of a planar
point set ``S`` as a maximum independent set of the *edge intersection graph*: its nodes are
the segments ``e_ij`` (``i < j``), two nodes adjacent when the segments cross.  On it they
define

- ``P_rel = {0 <= x <= 1, x_e + x_f <= 1 for crossing e, f}`` (the LP relaxation),
- ``P_ind`` = conv of the incidence vectors of independent (non-crossing) edge sets,
- ``P_max`` = conv of the incidence vectors of the maximal ones = the triangulations,

and ``sum x <= M`` is valid on ``P_ind`` with ``P_ind ∩ {sum x = M} = P_max`` (§5), where
``M`` is the number of edges of a spanning triangulation.  The *relaxed MWT* polytope is
``P_rel ∩ {sum x = M}`` (§2).  :class:`TriangleGraph` is the analogous intersection graph
of triangles used by the triangle-form cuts of Tajima-Imai §2.5 (:mod:`polytopes.cuts`).

Conventions
-----------
- Coordinates are labelled by edges, sorted tuples ``(i, j)`` with ``i < j``, in
  lexicographic order.  By default the *hull edges* (segments between consecutive points
  on the boundary of conv(S)) are left out: they cross nothing and lie in every spanning
  triangulation.  ``hull_edges=True`` keeps them.
- ``fine=True`` (the default, KITT's setting) describes *spanning* triangulations.  A
  segment with a point of ``S`` in its relative interior is in no spanning triangulation,
  so in degenerate (non-general-position) input such segments are **dropped** from the
  coordinates rather than refused; their number is :attr:`EdgeGraph.dropped`.  On the
  remaining segments "cross" means the relative interiors meet, and every maximal
  non-crossing set is a spanning triangulation with ``M = 3n - 3 - b`` edges (``b`` = number
  of points on the boundary of conv(S)).
- ``fine=False`` keeps every segment; two segments are adjacent when they intersect
  improperly (not in a common face), and ``P_max`` is the hull of the edge sets of all
  triangulations, spanning or not (enumerated by :mod:`geometry.enumeration`).  Only the
  boundary segments of two-point hull facets are then "hull edges".
- Only the plane (``d = 2``) is supported.

Examples
--------
>>> from geometry.configuration import PointConfiguration
>>> sq = PointConfiguration([[0, 0], [2, 0], [2, 2], [0, 2]])
>>> G = EdgeGraph(sq)
>>> G.labels, G.M, sorted(G.graph.edges())
(((0, 2), (1, 3)), 1, [((0, 2), (1, 3))])
>>> len(P_ind(sq).vertices), len(P_max(sq).vertices), len(P_rel(sq).vertices)
(3, 2, 3)
>>> relaxed_mwt(sq).vertices
((Fraction(0, 1), Fraction(1, 1)), (Fraction(1, 1), Fraction(0, 1)))
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable, Sequence
from fractions import Fraction
from functools import cached_property, lru_cache
from typing import TYPE_CHECKING, Literal

import networkx as nx

from geometry.configuration import PointConfiguration, Simplex
from geometry.empty import empty_simplices
from geometry.errors import InvalidConfiguration
from geometry.hull import hull_facets
from geometry.simplices import simplices
from polytopes.polytope import Constraint, Polytope

if TYPE_CHECKING:
    from polytopes.cuts import Cut

Edge = tuple[int, ...]
"""An edge: the sorted pair ``(i, j)``, ``i < j`` (a 1-simplex)."""

#: Default bound on the number of vertices :func:`P_ind` / :func:`P_max` enumerate.
MAX_ENUMERATED = 200_000

_ZERO = Fraction(0)
_ONE = Fraction(1)

__all__ = [
    "MAX_ENUMERATED",
    "POLYTOPES",
    "EdgeGraph",
    "IntersectionGraph",
    "P_ind",
    "P_max",
    "P_rel",
    "TriangleGraph",
    "build",
    "edge_graph",
    "independent_sets",
    "relaxed_mwt",
    "triangle_graph",
]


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


# --------------------------------------------------------------------------- enumeration
def independent_sets(G: IntersectionGraph, size: int | None = None, limit: int = MAX_ENUMERATED) -> list[int]:
    """All independent sets of the intersection graph, as bit masks over the coordinates.

    Parameters
    ----------
    G : IntersectionGraph
    size : int, optional
        Only the independent sets of exactly this size (pruned search).
    limit : int
        Raise :class:`~geometry.errors.InvalidConfiguration` when more sets exist.  The
        default :data:`MAX_ENUMERATED` (2 * 10^5) covers the convex 8-gon (903 dissections)
        and random 7-point sets; beyond it use P_rel with cuts instead.

    Examples
    --------
    >>> from geometry.configuration import PointConfiguration
    >>> from geometry.named import convex_polygon
    >>> len(independent_sets(EdgeGraph(convex_polygon(6))))
    45
    """
    N = len(G.labels)
    adj = [sum(1 << j for j in nb) for nb in G.adjacency]
    out: list[int] = []
    full = (1 << N) - 1

    def rec(start: int, cur: int, count: int, allowed: int) -> None:
        if size is None or count == size:
            out.append(cur)
            if len(out) > limit:
                raise InvalidConfiguration(
                    f"more than {limit} independent sets on {N} coordinates of {G.A!r}; "
                    "P_ind/P_max are enumerated only for small configurations (use P_rel with "
                    "cuts, or raise the limit)"
                )
            if size is not None:
                return
        rest = allowed >> start << start
        if size is not None and count + rest.bit_count() < size:
            return
        for i in _bits(rest):
            rec(i + 1, cur | (1 << i), count + 1, allowed & ~adj[i] & ~((1 << (i + 1)) - 1))
            if size is not None:
                rest &= ~(1 << i)
                if count + rest.bit_count() < size:
                    return

    rec(0, 0, 0, full)
    return out


def _mask_vector(mask: int, N: int) -> tuple[Fraction, ...]:
    return tuple(_ONE if mask >> k & 1 else _ZERO for k in range(N))


# --------------------------------------------------------------------------- polytopes
def _cut_constraints(G: EdgeGraph, cuts: Iterable[object]) -> list[Constraint]:
    from polytopes.cuts import Cut, generate

    out: list[Constraint] = []
    for c in cuts:
        if isinstance(c, Cut):
            if len(c.constraint.coeffs) != len(G.labels):
                raise InvalidConfiguration(f"cut {c.name} lives on other coordinates")
            out.append(c.constraint)
        elif isinstance(c, Constraint):
            out.append(c)
        elif isinstance(c, str):
            out.extend(cut.constraint for cut in generate(c, G))
        else:
            raise InvalidConfiguration(f"cuts must be family names or Cut objects, got {c!r}")
    return out


def P_rel(
    A: PointConfiguration,
    cuts: Iterable[str | Cut] = (),
    *,
    hull_edges: bool = False,
    fine: bool = True,
) -> Polytope:
    """``P_rel = {0 <= x <= 1, x_e + x_f <= 1 for crossing e, f}`` (KITT §5), plus cuts.

    Parameters
    ----------
    A : PointConfiguration
    cuts : iterable of family names (see :data:`polytopes.cuts.FAMILIES`) or Cut objects
    hull_edges, fine : bool
        See :class:`EdgeGraph`.

    Returns
    -------
    Polytope
        H-described, coordinates labelled by edges ``(i, j)``.
    """
    G = _coordinates(A, hull_edges, fine)
    return _p_rel(G, cuts, equality=False)


def _p_rel(G: EdgeGraph, cuts: Iterable[str | Cut], equality: bool) -> Polytope:
    cons: list[Constraint] = []
    for e in G.labels:
        cons.append(G.constraint({e: 1}, 0, sense=">=", name=f"nonneg:{_fmt(e)}"))
        cons.append(G.constraint({e: 1}, 1, name=f"upper:{_fmt(e)}"))
    for e, f in sorted(tuple(sorted(p)) for p in G.graph.edges()):
        cons.append(G.constraint({e: 1, f: 1}, 1, name=f"crossing:{_fmt(e)},{_fmt(f)}"))
    if equality:
        cons.append(G.sum_constraint(True))
    cons.extend(_cut_constraints(G, cuts))
    return Polytope.from_h(G.labels, cons, origin="relaxed_mwt" if equality else "P_rel")


def relaxed_mwt(
    A: PointConfiguration,
    cuts: Iterable[str | Cut] = (),
    *,
    hull_edges: bool = False,
    fine: bool = True,
) -> Polytope:
    """The relaxed MWT polytope ``P_rel ∩ {sum x = M}`` (KITT §2, §5), plus cuts.

    Its lattice points are exactly the spanning triangulations.
    """
    G = _coordinates(A, hull_edges, fine)
    return _p_rel(G, cuts, equality=True)


def P_ind(
    A: PointConfiguration,
    *,
    hull_edges: bool = False,
    fine: bool = True,
    limit: int = MAX_ENUMERATED,
) -> Polytope:
    """The independent set polytope of the edge intersection graph (KITT §5).

    V-described by the incidence vectors of all non-crossing edge sets (enumerated; raises
    :class:`~geometry.errors.InvalidConfiguration` beyond ``limit`` sets).
    """
    G = _coordinates(A, hull_edges, fine)
    N = len(G.labels)
    return Polytope.from_v(
        G.labels, [_mask_vector(m, N) for m in independent_sets(G, None, limit)], origin="P_ind"
    )


def P_max(
    A: PointConfiguration,
    *,
    hull_edges: bool = False,
    fine: bool = True,
    limit: int = MAX_ENUMERATED,
) -> Polytope:
    """The convex hull of the triangulations as edge sets (KITT §5).

    With ``fine=True`` these are the maximum independent sets (size ``M``) of the edge
    intersection graph, enumerated directly; with ``fine=False`` the edge sets of all
    triangulations from :func:`geometry.enumeration.triangulations`.
    """
    G = _coordinates(A, hull_edges, fine)
    N = len(G.labels)
    if fine:
        masks = independent_sets(G, G.M, limit)
        return Polytope.from_v(G.labels, [_mask_vector(m, N) for m in masks], origin="P_max")
    from geometry.enumeration import triangulations

    verts = []
    for T in triangulations(A, fine=False):
        edges = set(T.edges())
        verts.append(tuple(_ONE if e in edges else _ZERO for e in G.labels))
        if len(verts) > limit:
            raise InvalidConfiguration(f"more than {limit} triangulations of {A!r}")
    return Polytope.from_v(G.labels, verts, origin="P_max")


def _fmt(item: object) -> str:
    if isinstance(item, tuple):
        return "(" + ",".join(str(v) for v in item) + ")"
    return str(item)


POLYTOPES: tuple[str, ...] = ("P_rel", "P_ind", "P_max", "relaxed_mwt")


def build(
    name: str,
    A: PointConfiguration,
    fine: bool = True,
    cuts: Sequence[str | Cut] = (),
    hull_edges: bool = False,
) -> Polytope:
    """Build one of :data:`POLYTOPES` by name (the ``tripoly polytope`` CLI calls this).

    ``cuts`` (family names or Cut objects) are intersected with the polytope; for the
    V-described ``P_ind`` and ``P_max`` this switches to their facet description.

    Examples
    --------
    >>> from geometry.named import convex_polygon
    >>> len(build("P_rel", convex_polygon(6), cuts=["clique", "odd-cycle",
    ...                                           "convex-polygon"]).vertices)
    45
    """
    if name not in POLYTOPES:
        raise InvalidConfiguration(f"unknown edge polytope {name!r}; choose from {POLYTOPES}")
    if name == "P_rel":
        return P_rel(A, cuts, hull_edges=hull_edges, fine=fine)
    if name == "relaxed_mwt":
        return relaxed_mwt(A, cuts, hull_edges=hull_edges, fine=fine)
    P = (
        P_ind(A, hull_edges=hull_edges, fine=fine)
        if name == "P_ind"
        else P_max(A, hull_edges=hull_edges, fine=fine)
    )
    cuts = list(cuts)
    if not cuts:
        return P
    return Polytope.from_h(
        P.labels,
        [*P.facets, *_cut_constraints(edge_graph(A, hull_edges, fine), cuts)],
        origin=f"{name}+cuts",
    )
