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

from collections.abc import Iterable, Sequence
from fractions import Fraction

from geometry.configuration import PointConfiguration
from geometry.errors import InvalidConfiguration
from polytopes.cuts import Cut, generate
from polytopes.graphs import (
    EdgeGraph,
    IntersectionGraph,
    TriangleGraph,
    _bits,
    _coordinates,
    edge_graph,
    triangle_graph,
)
from polytopes.polytope import Constraint, Polytope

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
