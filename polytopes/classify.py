"""Facet classes and exact separation against a complete H-description.

Two questions come up once a polytope's facets are known (P_ind of a convex polygon, the
universal polytope, P_rel with cuts): *which known cut family is this facet?* and, for a
point such as a fractional vertex of a relaxation, *which facets does it violate, and are
they known cuts or new ones?*  (KITT §3.1: for the 7-gon the cut families of the paper do
not describe P_ind; the facets they miss are the "missing cuts".)

:func:`classify_facet` answers the first question against a :class:`FacetContext` -- the
canonical rows of every known family on the polytope's coordinates -- and
:func:`separate_exact` the second.  Both are exact: rows are compared in canonical form
(reduced modulo the affine hull's equations, scaled to coprime integers, the form of
:attr:`Polytope.facets <polytopes.polytope.Polytope.facets>`), so a facet is in a family
exactly when it defines the same half-space on the affine hull as one of the family's cuts.

Families (names as in issue 11; generators in :mod:`polytopes.cuts`)
    ``bound`` (``x_e >= 0``, ``x_e <= 1``), ``crossing`` (``x_e + x_f <= 1`` for crossing
    edges, or intersecting triangles), ``clique`` (maximal cliques of at least 3),
    ``odd-cycle`` (chordless odd cycles of at least 5), ``convex-polygon`` (KITT Thm. 1 /
    TI Definition 1), ``polygon-face`` (KITT Prop. 2), ``dominance`` (edges only) and
    ``cocircuit`` (simplex coordinates: either side of a cocircuit equation of TI §2.3,
    as an inequality).  A row in several families gets the first of this order (a
    polygon-face cut of a convex polygon is also its convex-polygon cut: ``convex-polygon``).

Examples
--------
>>> from geometry.named import convex_polygon
>>> from polytopes.edge import P_ind
>>> A = convex_polygon(6)
>>> P = P_ind(A)
>>> ctx = edge_context(A, equations=P.equations)
>>> sorted({classify_facet(f, ctx) for f in P.facet_inequalities})
['bound', 'clique', 'convex-polygon', 'crossing', 'odd-cycle']
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from typing import TYPE_CHECKING, Any

from geometry.errors import InvalidConfiguration
from polytopes.constraint import Constraint, Vector, _primitive, _vector, exact_rref

if TYPE_CHECKING:
    from geometry.configuration import PointConfiguration
    from polytopes.edge import IntersectionGraph

__all__ = [
    "FAMILY_ORDER",
    "FacetContext",
    "Violation",
    "classify_facet",
    "edge_context",
    "separate_exact",
    "triangle_context",
]

#: The families :func:`classify_facet` names, in order of precedence.
FAMILY_ORDER: tuple[str, ...] = (
    "bound",
    "crossing",
    "clique",
    "odd-cycle",
    "convex-polygon",
    "polygon-face",
    "dominance",
    "cocircuit",
)
_ZERO = Fraction(0)


@dataclass(frozen=True)
class FacetContext:
    """The known cut families on a polytope's coordinates, in canonical form.

    Build it with :func:`edge_context` or :func:`triangle_context`, or with
    :meth:`from_rows` for any rows.  ``labels`` are the coordinates; ``equations`` the
    affine hull of the polytope (its :attr:`~polytopes.polytope.Polytope.equations`;
    empty when full-dimensional): rows are compared modulo them.  ``known`` maps each
    canonical row ``(a..., b)`` to its family; ``counts`` the number of distinct rows per
    family.
    """

    labels: tuple[Hashable, ...]
    equations: tuple[Constraint, ...]
    known: Mapping[Vector, str]
    counts: Mapping[str, int]
    _basis: tuple[tuple[Vector, ...], tuple[int, ...]] = field(repr=False, compare=False, default=((), ()))

    @classmethod
    def from_rows(
        cls,
        labels: Sequence[Hashable],
        families: Iterable[tuple[str, Iterable[Constraint]]],
        equations: Sequence[Constraint] = (),
    ) -> FacetContext:
        """A context from ``(family, rows)`` pairs (earlier families take precedence)."""
        labels = tuple(labels)
        n = len(labels)
        for c in equations:
            if len(c.coeffs) != n:
                raise InvalidConfiguration(f"an equation has {len(c.coeffs)} coefficients, expected {n}")
        basis, pivots = exact_rref([(*c.coeffs, c.rhs) for c in equations])
        ctx = cls(labels, tuple(equations), {}, {}, (tuple(basis), tuple(pivots)))
        known: dict[Vector, str] = {}
        counts: dict[str, int] = {}
        for family, rows in families:
            for row in rows:
                key = canonical_row(row, ctx)
                if key is not None and key not in known:
                    known[key] = family
                    counts[family] = counts.get(family, 0) + 1
        object.__setattr__(ctx, "known", known)
        object.__setattr__(ctx, "counts", counts)
        return ctx


def canonical_row(row: Constraint, context: FacetContext) -> Vector | None:
    """The canonical form ``(a..., b)`` of the inequality ``row`` on the context's affine
    hull: reduced modulo the equations (zero in their pivot columns) and scaled to coprime
    integers, as in :attr:`Polytope.facets`; None for a row that is constant there."""
    n = len(context.labels)
    if len(row.coeffs) != n:
        raise InvalidConfiguration(
            f"the row {row.name or row} has {len(row.coeffs)} coefficients, expected {n}"
        )
    vec = [*row.coeffs, row.rhs]
    for brow, p in zip(*context._basis, strict=True):
        f = vec[p]
        if f:
            vec = [x - f * y for x, y in zip(vec, brow, strict=True)]
    if not any(vec[:n]):
        return None
    return _primitive(vec)


def classify_facet(row: Constraint, context: FacetContext) -> str:
    """The cut family of the inequality ``row``, or ``"new"``.

    Parameters
    ----------
    row : Constraint
        An inequality ``a.x <= b`` on ``context.labels`` (an equation is refused), typically
        a facet from :attr:`Polytope.facet_inequalities` or an orbit representative.  It
        need not be canonical: it is compared after reduction modulo
        ``context.equations`` and scaling (:func:`canonical_row`).
    context : FacetContext
        The known families on the same coordinates (:func:`edge_context`,
        :func:`triangle_context` or :meth:`FacetContext.from_rows`).

    Returns
    -------
    str
        One of :data:`FAMILY_ORDER` (``"bound"``, ``"crossing"``, ``"clique"``,
        ``"odd-cycle"``, ``"convex-polygon"``, ``"polygon-face"``, ``"dominance"``,
        ``"cocircuit"``) when ``row`` defines the same half-space on the affine hull as a
        cut of that family (the first family in that order when several do), else
        ``"new"``.  Pure and exact; cheap (one reduction and a dict lookup), so it can be
        called once per facet or per facet orbit.

    Raises
    ------
    InvalidConfiguration
        For an equation or a row of the wrong length.
    """
    if row.equality:
        raise InvalidConfiguration("classify_facet takes inequalities; equations span the affine hull")
    key = canonical_row(row, context)
    if key is None:
        return "new"
    return context.known.get(key, "new")


# ---------------------------------------------------------------------------- contexts
def _bounds(G: IntersectionGraph) -> list[Constraint]:
    out = []
    for lab in G.labels:
        out.append(G.constraint({lab: 1}, 0, sense=">="))
        out.append(G.constraint({lab: 1}, 1))
    return out


def _crossing(G: IntersectionGraph) -> list[Constraint]:
    return [G.constraint({e: 1, f: 1}, 1) for e, f in G.graph.edges()]


def _cuts(family: str, G: IntersectionGraph) -> list[Constraint]:
    from polytopes.cuts import generate

    return [c.constraint for c in generate(family, G)]


def edge_context(
    A: PointConfiguration,
    *,
    fine: bool = True,
    hull_edges: bool = False,
    equations: Sequence[Constraint] = (),
) -> FacetContext:
    """The families on the edge coordinates of ``A`` (those of :func:`polytopes.edge.build`
    with the same ``fine`` and ``hull_edges``): bound, crossing, clique, odd-cycle,
    convex-polygon, polygon-face and dominance."""
    from polytopes.edge import edge_graph

    G = edge_graph(A, hull_edges, fine)
    fams: list[tuple[str, Iterable[Constraint]]] = [("bound", _bounds(G)), ("crossing", _crossing(G))]
    for fam in ("clique", "odd-cycle", "convex-polygon", "polygon-face", "dominance"):
        fams.append((fam, _cuts(fam, G)))
    return FacetContext.from_rows(G.labels, fams, equations)


def triangle_context(
    A: PointConfiguration, *, fine: bool = False, equations: Sequence[Constraint] = ()
) -> FacetContext:
    """The families on the triangle coordinates of a planar ``A`` (those of P0, P2 and the
    universal polytope with the same ``fine``): bound, crossing (intersecting
    triangles), clique, odd-cycle, convex-polygon (TI §2.5) and cocircuit (TI §2.3)."""
    from formulations.formulation2 import formulation2
    from polytopes.edge import triangle_graph

    G = triangle_graph(A, fine=fine)
    fams: list[tuple[str, Iterable[Constraint]]] = [("bound", _bounds(G)), ("crossing", _crossing(G))]
    for fam, name in (
        ("triangle-clique", "clique"),
        ("triangle-odd-cycle", "odd-cycle"),
        ("triangle-convex-polygon", "convex-polygon"),
    ):
        fams.append((name, _cuts(fam, G)))
    S = formulation2(A, fine=fine)
    index: dict[Hashable, int] = {lab: k for k, lab in enumerate(G.labels)}
    coc: list[Constraint] = []
    for r in S.rows:
        vec = [_ZERO] * len(G.labels)
        ok = True
        for j, a in r.coeffs.items():
            k = index.get(S.labels[j])
            if k is None:
                ok = False
                break
            vec[k] = a
        if ok:
            coc.append(Constraint(tuple(vec), r.rhs))
            coc.append(Constraint(tuple(-a for a in vec), -r.rhs))
    fams.append(("cocircuit", coc))
    return FacetContext.from_rows(G.labels, fams, equations)


# -------------------------------------------------------------------------- separation
@dataclass(frozen=True)
class Violation:
    """A facet ``constraint`` (index ``index`` in the given H-description) violated by the
    point: ``amount = a.x - b > 0`` (for an equation ``|a.x - b|``) and its ``family``
    (:func:`classify_facet`; ``"equation"`` for a violated equation, ``None`` without a
    context)."""

    index: int
    constraint: Constraint
    amount: Fraction
    family: str | None


def separate_exact(
    point: Mapping[Hashable, Any] | Sequence[Any],
    facets: Sequence[Constraint],
    labels: Sequence[Hashable],
    context: FacetContext | None = None,
) -> list[Violation]:
    """Every row of the H-description ``facets`` that ``point`` violates, most violated
    first (ties by index), each classified when a ``context`` is given.

    ``facets`` should be the *complete* H-description of the polytope (e.g.
    :attr:`Polytope.facets` of P_ind or of the universal polytope): then the point lies in
    the polytope exactly when the list is empty, and each entry is a facet that separates
    it -- a known cut or, with family ``"new"``, one that no known family gives.  Exact
    rational arithmetic throughout.

    Examples
    --------
    >>> from geometry.named import convex_polygon
    >>> from polytopes.edge import P_ind, P_rel
    >>> A = convex_polygon(6)
    >>> P = P_ind(A)
    >>> x = P_rel(A, ["clique"]).fractional_vertices[0]
    >>> [v.family for v in separate_exact(x, P.facets, P.labels, edge_context(A))][:1]
    ['odd-cycle']
    """
    labels = tuple(labels)
    x = _vector(point, labels, "point")
    out: list[Violation] = []
    for i, c in enumerate(facets):
        if len(c.coeffs) != len(labels):
            raise InvalidConfiguration(f"facet {i} has {len(c.coeffs)} coefficients, expected {len(labels)}")
        s = c.value(x) - c.rhs
        if c.equality and s != 0:
            out.append(Violation(i, c, abs(s), "equation" if context is not None else None))
        elif not c.equality and s > 0:
            out.append(Violation(i, c, s, classify_facet(c, context) if context is not None else None))
    out.sort(key=lambda v: (-v.amount, v.index))
    return out
