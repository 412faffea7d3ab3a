"""Cutting planes for the edge and triangle formulations of planar triangulations.

Every family is a generator of :class:`Cut` objects on the coordinates of an intersection
graph (:class:`~polytopes.graphs.EdgeGraph` for edges, :class:`~polytopes.graphs.TriangleGraph`
for triangles), usable both to build a polytope (:func:`polytopes.edge.build`) and for
separation (:func:`polytopes.separation.separate`).  A cut is ``sum coeffs . x <= rhs`` (``>=`` stored negated),
named ``"family:support"``.

Edge families (Kyoda-Imai-Takeuchi-Tajima, KITT §3.1 and §5):

``"clique"``
    maximal cliques ``K`` (``|K| >= 3``) of the edge intersection graph: ``x(K) <= 1``.
``"odd-cycle"``
    chordless odd cycles ``C`` (``|C| >= 5``): ``x(C) <= (|C| - 1) / 2``.
``"convex-polygon"``
    KITT Thm. 1: for ``P`` in strictly convex position and ``V = S ∩ conv(P)``, the edges
    with both ends in ``V`` not on the boundary of conv(V) sum to at most
    ``m = 3|V| - 3 - 2 b(V)`` (``b(V)`` = points of V on that boundary; ``3|V| - 3 - b(V)``
    edges in a triangulation of V, ``b(V)`` of them on its hull, so ``b(V) = |P|`` and
    ``m = 3|V| - 3 - 2|P|`` in general position).  Triangles ``P`` count when ``V`` has
    interior points; cuts with at most ``m`` terms (trivial) are skipped.
``"dominance"``
    ``x_e + sum_{f crossing e} x_f >= 1``: valid for triangulations (maximal independent
    sets), not for ``P_ind``.
``"polygon-face"``
    KITT Prop. 2: the diagonals of a convex ``k``-gon (``k >= 4``) sum to at most ``k - 3``.

Triangle families (Tajima-Imai, TI §2.5):

``"triangle-clique"``, ``"triangle-odd-cycle"``
    the same on the triangle intersection graph (TI: ``x123 + x234 + x345 + x145 + x125 <= 2``
    cuts off the half-integral point of pentagon+center).
``"triangle-convex-polygon"``
    TI Definition 1: for ``V ⊆ A`` with ``A ∩ conv(V) = V``, the triangles with vertices in
    ``V`` sum to at most ``M(V) = 2|V| - 2 - b(V)``.  The sets ``V`` with
    ``A ∩ conv(V) = V`` are exactly ``A ∩ conv(P)`` for ``P`` in strictly convex position
    (``P`` = the vertices of conv(V)), so one enumeration serves both KITT and TI; the option
    ``kind="convex-position"`` keeps only ``V = P`` (empty convex polygons).

Examples
--------
>>> from geometry.configuration import PointConfiguration
>>> from polytopes.edge import EdgeGraph
>>> hexagon = PointConfiguration([[2, 0], [1, 2], [-1, 2], [-2, 0], [-1, -2], [1, -2]])
>>> G = EdgeGraph(hexagon)
>>> [c.name for c in convex_polygon_cuts(G) if len(c.support) == 6]
['convex-polygon:0,1,2,3,4,5']
>>> c = convex_polygon_face(G, (0, 1, 2, 3, 4, 5)); c.constraint.rhs, len(c.terms)
(Fraction(3, 1), 9)
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from fractions import Fraction
from functools import cmp_to_key, lru_cache
from typing import Any, Literal

import networkx as nx
import numpy as np

from geometry.configuration import PointConfiguration
from geometry.errors import InvalidConfiguration, NotInGeneralPosition
from polytopes.graphs import (
    EdgeGraph,
    IntersectionGraph,
    TriangleGraph,
    edge_graph,
)
from polytopes.polytope import Constraint, as_fraction

Label = tuple[int, ...]
_ZERO = Fraction(0)
_ONE = Fraction(1)

EDGE_FAMILIES: tuple[str, ...] = ("clique", "odd-cycle", "convex-polygon", "dominance", "polygon-face")
TRIANGLE_FAMILIES: tuple[str, ...] = ("triangle-clique", "triangle-odd-cycle", "triangle-convex-polygon")
FAMILIES: tuple[str, ...] = EDGE_FAMILIES + TRIANGLE_FAMILIES

__all__ = [
    "EDGE_FAMILIES",
    "FAMILIES",
    "TRIANGLE_FAMILIES",
    "ConvexRegion",
    "Cut",
    "clique_cuts",
    "convex_polygon_cuts",
    "convex_polygon_face",
    "convex_regions",
    "dominance_cuts",
    "generate",
    "odd_cycle_cuts",
    "polygon_face_cuts",
    "polygon_triangulations",
    "prop2_facet_criterion",
    "triangle_convex_polygon_cuts",
]


# ------------------------------------------------------------------------------ the cut
@dataclass(frozen=True)
class Cut:
    """One cutting plane: its family, its support and the constraint.

    Attributes
    ----------
    family : str
        One of :data:`FAMILIES`.
    support : tuple
        What the cut is about: the clique or cycle (labels, cycle in order), the dominated
        coordinate, or the convex polygon (point indices, counter-clockwise).
    constraint : Constraint
        ``coeffs . x <= rhs`` on the coordinates of the graph it was made for; its ``name``
        is ``"family:support"``.
    terms : tuple of (label, Fraction)
        The nonzero coefficients by label (sparse form of the constraint).
    """

    family: str
    support: tuple[Any, ...]
    constraint: Constraint
    terms: tuple[tuple[Label, Fraction], ...]

    @property
    def name(self) -> str:
        """``"family:support"``."""
        return self.constraint.name or self.family

    @property
    def rhs(self) -> Fraction:
        """The right-hand side (``<=`` form)."""
        return self.constraint.rhs

    def lhs(self, x: Mapping[Label, Any]) -> Fraction:
        """``coeffs . x`` for a point given as ``{label: value}`` (missing labels are 0)."""
        total = _ZERO
        for lab, a in self.terms:
            v = x.get(lab)
            if v:
                total += a * as_fraction(v, f"x[{lab!r}]")
        return total

    def violation(self, x: Mapping[Label, Any]) -> Fraction:
        """``lhs - rhs``: positive exactly when ``x`` violates the cut."""
        return self.lhs(x) - self.constraint.rhs


def _fmt(item: object) -> str:
    if isinstance(item, tuple):
        return "(" + ",".join(str(v) for v in item) + ")"
    return str(item)


def _make(
    G: IntersectionGraph,
    family: str,
    support: Sequence[Any],
    coeffs: Mapping[Label, int | Fraction],
    rhs: int | Fraction,
) -> Cut:
    """A ``<=`` cut on G's coordinates (coefficients integral, so no conversion issues)."""
    support = tuple(support)
    name = f"{family}:{','.join(_fmt(s) for s in support)}"
    vec = [_ZERO] * len(G.labels)
    for lab, a in coeffs.items():
        vec[G.index[lab]] += Fraction(a)
    terms = tuple((G.labels[k], a) for k, a in enumerate(vec) if a)
    return Cut(family, support, Constraint(tuple(vec), Fraction(rhs), False, name), terms)


def _prefix(G: IntersectionGraph) -> str:
    return "triangle-" if G.kind == "triangle" else ""


# ------------------------------------------------------------------------- graph families
def clique_cuts(G: IntersectionGraph, min_size: int = 3) -> Iterator[Cut]:
    """Clique cuts ``x(K) <= 1`` for the maximal cliques ``|K| >= min_size`` (KITT §3.1).

    Examples
    --------
    >>> from geometry.configuration import PointConfiguration
    >>> from polytopes.edge import EdgeGraph
    >>> hexagon = PointConfiguration([[2, 0], [1, 2], [-1, 2], [-2, 0], [-1, -2], [1, -2]])
    >>> [c.name for c in clique_cuts(EdgeGraph(hexagon))]
    ['clique:(0,3),(1,4),(2,5)']
    """
    fam = _prefix(G) + "clique"
    cliques = sorted(tuple(sorted(K)) for K in nx.find_cliques(G.graph) if len(K) >= min_size)
    for K in cliques:
        yield _make(G, fam, K, {v: 1 for v in K}, 1)


def _canonical_cycle(cycle: Sequence[Label]) -> tuple[Label, ...]:
    """Rotate a cycle to start at its least label, oriented towards the smaller neighbour."""
    c = list(cycle)
    k = c.index(min(c))
    c = c[k:] + c[:k]
    if len(c) > 2 and c[-1] < c[1]:  # type: ignore[operator]
        c = [c[0], *reversed(c[1:])]
    return tuple(c)


def odd_cycle_cuts(G: IntersectionGraph, max_length: int | None = None) -> Iterator[Cut]:
    """Odd-cycle cuts ``x(C) <= (|C| - 1)/2`` for chordless odd cycles ``|C| >= 5``.

    Triangles are clique cuts; an odd cycle with a chord is implied by a shorter odd cycle
    and the crossing constraints, so only chordless cycles are listed (KITT §3.1).
    ``max_length`` bounds the cycle length (KITT use 5).
    """
    fam = _prefix(G) + "odd-cycle"
    found = set()
    for cyc in nx.chordless_cycles(G.graph, length_bound=max_length):
        if len(cyc) >= 5 and len(cyc) % 2 == 1:
            found.add(_canonical_cycle(cyc))
    for C in sorted(found):
        yield _make(G, fam, C, {v: 1 for v in C}, (len(C) - 1) // 2)


def dominance_cuts(G: EdgeGraph) -> Iterator[Cut]:
    """Dominance cuts ``x_e + sum_{f crossing e} x_f >= 1`` (KITT §3.1), stored negated.

    Valid for every triangulation (a maximal non-crossing set meets every closed
    neighbourhood), but not for ``P_ind``.
    """
    _require_edges(G, "dominance")
    for e in G.labels:
        coeffs = {e: -1}
        coeffs.update({f: -1 for f in G.graph[e]})
        yield _make(G, "dominance", (e,), coeffs, -1)


def _require_edges(G: IntersectionGraph, family: str) -> None:
    if not isinstance(G, EdgeGraph):
        raise InvalidConfiguration(
            f"{family} cuts live on edge coordinates (an EdgeGraph), got {type(G).__name__}"
        )


def _require_triangles(G: IntersectionGraph, family: str) -> None:
    if not isinstance(G, TriangleGraph):
        raise InvalidConfiguration(
            f"{family} cuts live on triangle coordinates (a TriangleGraph), got {type(G).__name__}"
        )


# --------------------------------------------------------------------- convex polygons
@dataclass(frozen=True)
class ConvexRegion:
    """A convex polygon ``P`` of the configuration and the points ``V = A ∩ conv(P)``.

    Attributes
    ----------
    polygon : tuple of int
        The vertices of ``P`` counter-clockwise, starting at the least index.
    points : frozenset of int
        ``V``: every point of A in the closed polygon.
    sides : tuple of frozenset of int
        For each side ``polygon[t] -> polygon[t+1]``, the points of V on it.
    """

    polygon: tuple[int, ...]
    points: frozenset[int]
    sides: tuple[frozenset[int], ...]

    @property
    def boundary(self) -> frozenset[int]:
        """Points of V on the boundary of conv(V)."""
        return frozenset().union(*self.sides)

    @property
    def interior(self) -> frozenset[int]:
        """Points of V in the interior of conv(V)."""
        return self.points - self.boundary

    def on_boundary(self, i: int, j: int) -> bool:
        """Whether the segment ``ij`` lies on the boundary of conv(V)."""
        return any(i in s and j in s for s in self.sides)

    @property
    def edge_bound(self) -> int:
        """KITT Thm. 1's ``m``: interior edges of a triangulation of V, ``3|V|-3-2b(V)``."""
        return 3 * len(self.points) - 3 - 2 * len(self.boundary)

    @property
    def triangle_bound(self) -> int:
        """TI Def. 1's ``M``: triangles of a spanning triangulation of V, ``2|V|-2-b(V)``."""
        return 2 * len(self.points) - 2 - len(self.boundary)


@lru_cache(maxsize=32)
def _orientation_table(A: PointConfiguration) -> np.ndarray:
    """``O[i, j, k]`` = orientation of the triple ``(i, j, k)`` (int8, exact)."""
    P = A.int_array
    X, Y = P[:, 0], P[:, 1]
    dx = X[None, :] - X[:, None]  # dx[i, j] = x_j - x_i
    dy = Y[None, :] - Y[:, None]
    cross = dx[:, :, None] * dy[:, None, :] - dy[:, :, None] * dx[:, None, :]
    return np.sign(cross).astype(np.int8)


def convex_regions(
    A: PointConfiguration,
    min_size: int = 3,
    max_size: int | None = None,
    candidates: Iterable[int] | None = None,
    kind: Literal["closed", "convex-position"] = "closed",
) -> Iterator[ConvexRegion]:
    """Every convex polygon ``P ⊆ candidates`` in strictly convex position, with V.

    Depth-first over counter-clockwise chains from the lowest vertex in angular order, so
    each polygon is produced once and non-convex subsets are pruned early.

    Parameters
    ----------
    A : PointConfiguration
        Planar.
    min_size, max_size : int
        Bounds on ``|P|`` (``max_size=None``: no bound).
    candidates : iterable of int, optional
        Restrict the vertices of ``P`` (``V`` still takes every point of A in conv(P)).
    kind : ``"closed"`` or ``"convex-position"``
        ``"convex-position"`` keeps only the polygons with ``V = P``.

    Examples
    --------
    >>> from geometry.configuration import PointConfiguration
    >>> A = PointConfiguration([[0, 0], [4, 0], [4, 4], [0, 4], [1, 2]])
    >>> [(r.polygon, sorted(r.interior)) for r in convex_regions(A, min_size=4)]
    [((0, 1, 2, 4), []), ((0, 1, 2, 3), [4]), ((1, 2, 3, 4), [])]
    """
    if A.d != 2:
        raise InvalidConfiguration(f"convex polygons are planar; the configuration is in R^{A.d}")
    O = _orientation_table(A)
    P = A.integer_points
    cand = sorted(set(range(A.n) if candidates is None else candidates))
    top = len(cand) if max_size is None else max_size
    for p0 in cand:
        # p0 is the lowest (then leftmost) vertex; the others lie above or to the right.
        later = [q for q in cand if (P[q][1], P[q][0]) > (P[p0][1], P[p0][0])]

        def cmp(a: int, b: int, p0: int = p0) -> int:
            o = int(O[p0, a, b])
            if o:
                return -o
            da = abs(P[a][0] - P[p0][0]) + abs(P[a][1] - P[p0][1])
            db = abs(P[b][0] - P[p0][0]) + abs(P[b][1] - P[p0][1])
            return (da > db) - (da < db)

        order = sorted(later, key=cmp_to_key(cmp))
        yield from _chains(O, [p0], order, 0, min_size, top, kind)


def _chains(
    O: np.ndarray, chain: list[int], order: list[int], start: int, min_size: int, top: int, kind: str
) -> Iterator[ConvexRegion]:
    """Convex counter-clockwise chains from ``chain[0]`` extended by ``order[start:]``."""
    k, p0 = len(chain), chain[0]
    if k >= 3 and k >= min_size and O[chain[-1], p0, chain[1]] > 0 and O[chain[-2], chain[-1], p0] > 0:
        region = _region(O, tuple(chain))
        if kind == "closed" or len(region.points) == k:
            yield region
    if k >= top:
        return
    for t in range(start, len(order)):
        q = order[t]
        if k >= 2 and O[chain[-2], chain[-1], q] <= 0:
            continue
        chain.append(q)
        yield from _chains(O, chain, order, t + 1, min_size, top, kind)
        chain.pop()


def _region(O: np.ndarray, polygon: tuple[int, ...]) -> ConvexRegion:
    k = len(polygon)
    r = polygon.index(min(polygon))
    polygon = polygon[r:] + polygon[:r]
    rows = O[list(polygon), [polygon[(t + 1) % k] for t in range(k)], :]
    inside = rows.min(axis=0) >= 0
    pts = frozenset(int(q) for q in np.flatnonzero(inside))
    sides = tuple(frozenset(int(q) for q in np.flatnonzero(inside & (rows[t] == 0))) for t in range(k))
    return ConvexRegion(polygon, pts, sides)


def convex_polygon_cuts(
    G: EdgeGraph, min_size: int = 3, max_size: int | None = None, candidates: Iterable[int] | None = None
) -> Iterator[Cut]:
    """KITT Thm. 1 convex polygon cuts (edge form), one per convex polygon of the points.

    Skips the trivial ones (at most ``m`` terms).  The support is the polygon.
    """
    _require_edges(G, "convex-polygon")
    for R in convex_regions(G.A, min_size, max_size, candidates):
        cut = _polygon_cut(G, R, "convex-polygon")
        if cut is not None:
            yield cut


def _polygon_terms(G: IntersectionGraph, R: ConvexRegion, family: str) -> tuple[list[Label], int] | None:
    """The terms and right-hand side of a polygon family's cut for region R (None when
    the cut is trivial: at most rhs terms, each at most 1)."""
    if family == "polygon-face":
        return [e for e in _diagonals(R.polygon) if e in G.index], len(R.polygon) - 3
    V = sorted(R.points)
    terms: list[Label]
    if family == "convex-polygon":
        terms = [
            (i, j)
            for a, i in enumerate(V)
            for j in V[a + 1 :]
            if (i, j) in G.index and not R.on_boundary(i, j)
        ]
        rhs = R.edge_bound
    else:
        terms = [t for t in itertools.combinations(V, 3) if t in G.index]
        rhs = R.triangle_bound
    return (terms, rhs) if len(terms) > rhs else None


def _polygon_cut(G: IntersectionGraph, R: ConvexRegion, family: str) -> Cut | None:
    tr = _polygon_terms(G, R, family)
    return None if tr is None else _make(G, family, R.polygon, dict.fromkeys(tr[0], 1), tr[1])


def triangle_convex_polygon_cuts(
    G: TriangleGraph,
    min_size: int = 3,
    max_size: int | None = None,
    kind: Literal["closed", "convex-position"] = "closed",
    candidates: Iterable[int] | None = None,
) -> Iterator[Cut]:
    """TI Definition 1 convex polygon cuts (triangle form) for every ``V = A ∩ conv(V)``.

    ``sum_{t ⊆ V} x_t <= 2|V| - 2 - b(V)``; trivial ones (at most ``M`` terms) skipped.
    """
    _require_triangles(G, "triangle-convex-polygon")
    for R in convex_regions(G.A, min_size, max_size, candidates, kind):
        cut = _polygon_cut(G, R, "triangle-convex-polygon")
        if cut is not None:
            yield cut


# ----------------------------------------------------------------- KITT Prop. 2 faces
def _polygon_region(A: PointConfiguration, polygon: Iterable[int]) -> ConvexRegion:
    pts = sorted(set(polygon))
    if len(pts) < 3:
        raise InvalidConfiguration(f"a convex polygon needs at least 3 vertices, got {pts}")
    for R in convex_regions(A, len(pts), len(pts), pts):
        if set(R.polygon) == set(pts):
            return R
    raise InvalidConfiguration(f"points {pts} are not in strictly convex position")


def convex_polygon_face(G: EdgeGraph | PointConfiguration, polygon: Iterable[int]) -> Cut:
    """KITT Prop. 2: ``sum of x over the diagonals of the convex k-gon <= k - 3``.

    Valid for every non-crossing edge set; defines a face of ``P_ind``
    (:func:`prop2_facet_criterion` says when it is a facet).  In degenerate input a
    diagonal through another point is not a coordinate and is left out (still valid).
    """
    G = edge_graph(G) if isinstance(G, PointConfiguration) else G
    _require_edges(G, "polygon-face")
    order = _polygon_region(G.A, polygon).polygon
    diags = [e for e in _diagonals(order) if e in G.index]
    return _make(G, "polygon-face", order, dict.fromkeys(diags, 1), len(order) - 3)


def polygon_face_cuts(G: EdgeGraph, min_size: int = 4, max_size: int | None = None) -> Iterator[Cut]:
    """:func:`convex_polygon_face` for every convex polygon with ``k >= min_size``."""
    _require_edges(G, "polygon-face")
    for R in convex_regions(G.A, max(min_size, 4), max_size):
        cut = _polygon_cut(G, R, "polygon-face")
        if cut is not None:
            yield cut


def _diagonals(order: Sequence[int]) -> list[tuple[int, ...]]:
    k = len(order)
    return sorted(
        (min(order[s], order[t]), max(order[s], order[t]))
        for s in range(k)
        for t in range(s + 2, k)
        if not (s == 0 and t == k - 1)
    )


@lru_cache(maxsize=16)
def polygon_triangulations(k: int) -> tuple[frozenset[tuple[int, int]], ...]:
    """The triangulations of a convex k-gon with vertices ``0..k-1``, as diagonal sets.

    Examples
    --------
    >>> [len(polygon_triangulations(k)) for k in range(3, 9)]
    [1, 2, 5, 14, 42, 132]
    """

    def tri(i: int, j: int) -> list[frozenset[tuple[int, int]]]:
        if j - i < 2:
            return [frozenset()]
        out = []
        for m in range(i + 1, j):
            for left in tri(i, m):
                for right in tri(m, j):
                    extra = {(i, m)} if m - i >= 2 else set()
                    if j - m >= 2:
                        extra.add((m, j))
                    out.append(left | right | extra)
        return out

    return tuple(tri(0, k - 1))


def prop2_facet_criterion(G: EdgeGraph, polygon: Iterable[int]) -> tuple[bool, tuple[int, ...] | None]:
    """KITT Prop. 2's test: the k-gon face is a facet of ``P_ind`` iff no edge outside the
    diagonals crosses some diagonal of every triangulation of the k-gon.

    Returns ``(is_facet, witness)`` with ``witness`` such an edge (or None).

    Raises
    ------
    NotInGeneralPosition
        When a diagonal of the polygon passes through a point (Prop. 2 assumes general
        position).
    """
    _require_edges(G, "polygon-face")
    order = _polygon_region(G.A, polygon).polygon
    diag = _diagonals(order)
    for e in diag:
        if e not in G.index:
            raise NotInGeneralPosition(
                f"diagonal {e} of polygon {order} passes through a "
                "point; KITT Prop. 2 assumes general position"
            )
    k = len(order)
    tris = [[_edge_of(order, s, t) for s, t in T] for T in polygon_triangulations(k)]
    dset = set(diag)
    for e in G.labels:
        if e in dset:
            continue
        nb = G.graph[e]
        if all(any(d in nb for d in T) for T in tris):
            return False, e
    return True, None


def _edge_of(order: Sequence[int], s: int, t: int) -> tuple[int, int]:
    a, b = order[s], order[t]
    return (a, b) if a < b else (b, a)


# ---------------------------------------------------------------------- registry
def generate(family: str, G: IntersectionGraph, **options: Any) -> Iterator[Cut]:
    """All cuts of one family on G's coordinates (options go to the family's generator).

    Argument order as in :func:`~polytopes.separation.separate`: the family, then the
    graph (``separate(families, G, x)`` adds the point).

    Examples
    --------
    >>> from geometry.configuration import PointConfiguration
    >>> from polytopes.edge import EdgeGraph
    >>> G = EdgeGraph(PointConfiguration([[0, 0], [3, 0], [4, 2], [2, 4], [0, 3]]))
    >>> [len(list(generate(f, G))) for f in EDGE_FAMILIES]
    [0, 1, 6, 5, 6]
    """
    gens: dict[str, Callable[..., Iterator[Cut]]] = {
        "clique": clique_cuts,
        "odd-cycle": odd_cycle_cuts,
        "convex-polygon": convex_polygon_cuts,
        "dominance": dominance_cuts,
        "polygon-face": polygon_face_cuts,
        "triangle-clique": clique_cuts,
        "triangle-odd-cycle": odd_cycle_cuts,
        "triangle-convex-polygon": triangle_convex_polygon_cuts,
    }
    if family not in gens:
        raise InvalidConfiguration(f"unknown cut family {family!r}; choose from {FAMILIES}")
    if family in TRIANGLE_FAMILIES:
        _require_triangles(G, family)
    else:
        _require_edges(G, family)
    return gens[family](G, **options)
