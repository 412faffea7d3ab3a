"""``tripoly polytope --symmetry``: vertex and facet orbits as JSON, and the facet families.

The computation is :meth:`polytopes.polytope.Polytope.vertex_orbits` /
:meth:`~polytopes.polytope.Polytope.facet_orbits` (:mod:`polytopes.orbits`); this module
turns the result into the one-line JSON of the CLI and names each facet orbit's family.

Facet families
    :func:`classify_facet` names the family of a facet: ``bound`` (``x >= 0``, ``x <= 1``),
    ``crossing``, ``clique``, ``odd-cycle``, ``convex-polygon``, ``dominance``,
    ``polygon-face`` for the edge polytopes (KITT §3-§5), the family prefix of the input row
    that defines it for other H-polytopes (e.g. ``cocircuit``), or ``new`` when no known
    row defines it.  A facet is recognized by comparing canonical forms (reduced modulo
    the polytope's equations, coprime integers), so it is exact.  This is a small local
    classifier behind one function; it is meant to be replaced by
    ``polytopes.classify.classify_facet`` once that module is merged.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from typing import Any

from geometry.configuration import PointConfiguration, format_fraction

__all__ = ["classify_facet", "dask_mapper", "facet_classifier", "run_orbits", "symmetry_json"]


def _label(lab: Any) -> Any:
    """A coordinate label as JSON (a simplex or edge tuple becomes a list of ints)."""
    return [int(i) for i in lab] if isinstance(lab, tuple) else lab


#: input-row name prefixes that mean a bound
_BOUND_PREFIXES = ("nonneg", "upper", "lower bound", "upper bound", "bound")


def _family_of_name(name: str | None) -> str | None:
    if not name:
        return None
    head = name.split(":", 1)[0].strip()
    if head.startswith(_BOUND_PREFIXES):
        return "bound"
    return head or None


def facet_classifier(
    P: Any, A: PointConfiguration | None = None, equations: Sequence[Any] | None = None
) -> Callable[[Any], str]:
    """A function ``facet -> family`` for the facets of ``P`` (see the module docstring).

    For a polytope on edge coordinates of a planar ``A``, the rows of P_rel with every cut
    family of :data:`polytopes.cuts.EDGE_FAMILIES` are the reference; otherwise the named
    rows of P's own H-representation.  ``equations`` are P's implicit equations in canonical
    form (computed by an exact LP when not given, for an H-polytope).
    """
    from polytopes.polytope import _canonical_h

    n = P.ambient_dimension
    if equations is None:
        equations = _equations_of(P) if P.given == "H" else [c for c in P.facets if c.equality]
    eqs = [(c.coeffs, c.rhs) for c in equations]
    known: dict[tuple[Any, ...], str] = {}

    def learn(rows: Sequence[Any]) -> None:
        for c in rows:
            fam = _family_of_name(c.name)
            if fam is None or c.equality:
                continue
            canon = _canonical_h(eqs, [(c.coeffs, c.rhs, None)], n)
            for r in canon or ():
                if not r.equality:
                    known.setdefault((r.coeffs, r.rhs), fam)

    edge_coords = bool(P.labels) and all(isinstance(lab, tuple) and len(lab) == 2 for lab in P.labels)
    if A is not None and A.d == 2 and edge_coords:
        from polytopes.cuts import EDGE_FAMILIES
        from polytopes.edge import P_rel

        for fine in (True, False):
            for hull in (False, True):
                try:
                    R = P_rel(A, list(EDGE_FAMILIES), hull_edges=hull, fine=fine)
                except Exception:
                    continue
                if tuple(R.labels) == tuple(P.labels):
                    learn(R.constraints)
                    break
    if P.given == "H":
        learn(P.constraints)

    def classify(facet: Any) -> str:
        return known.get((facet.coeffs, facet.rhs), "new")

    return classify


def _equations_of(P: Any) -> list[Any]:
    from polytopes.polytope import Constraint, _canonical_h

    implicit = P.implicit_equations()
    rows = [Constraint(P.constraints[i].coeffs, P.constraints[i].rhs, True) for i in sorted(implicit)]
    out = _canonical_h([(c.coeffs, c.rhs) for c in rows], [], P.ambient_dimension)
    return list(out or ())


def classify_facet(facet: Any, P: Any, A: PointConfiguration | None = None) -> str:
    """The family of one facet of ``P`` (``new`` when no known cut family gives it).

    Examples
    --------
    >>> from geometry.named import convex_polygon
    >>> from polytopes.edge import P_rel
    >>> P = P_rel(convex_polygon(5))
    >>> sorted({classify_facet(f, P, convex_polygon(5)) for f in P.facet_inequalities})
    ['bound', 'crossing']
    """
    return facet_classifier(P, A)(facet)


def _vec(v: Sequence[Any]) -> list[str]:
    return [format_fraction(x) for x in v]


def symmetry_json(
    P: Any,
    name: str,
    A: PointConfiguration | None = None,
    facets: bool = False,
    engine: Any = "auto",
    **run: Any,
) -> dict[str, Any]:
    """The ``--symmetry`` description: group, vertex orbits (and facet orbits) with totals.

    ``run`` goes to :func:`run_orbits` (``workers``, ``scheduler``, ``checkpoint``,
    ``max_seconds``, ``progress``)."""
    out: dict[str, Any] = {
        "polytope": name,
        "ambient_dimension": P.ambient_dimension,
        "coordinates": [_label(lab) for lab in P.labels],
    }
    R = run_orbits(P, engine=engine, **run)
    out["dimension"] = P.dimension
    out["group_order"] = R.group.order
    out["group_generators"] = [list(g) for g in R.group.generators]
    out["n_vertices"] = R.n_total
    out["n_integral_vertices"] = sum(o.size for o in R.orbits if o.integral)
    out["n_orbits"] = len(R.orbits)
    out["n_fractional_orbits"] = sum(1 for o in R.orbits if not o.integral)
    out["orbits"] = [
        {"representative": _vec(o.representative), "size": o.size, "integral": o.integral} for o in R.orbits
    ]
    out["orbit_stats"] = R.stats
    if facets:
        Fo = P.facet_orbits(group=R.group if P.given == "H" else None, engine=engine)
        classify = facet_classifier(P, A, Fo.equations)
        out["n_facets"] = Fo.n_total
        out["n_facet_orbits"] = len(Fo.orbits)
        out["equations"] = [{"coeffs": _vec(c.coeffs), "rhs": format_fraction(c.rhs)} for c in Fo.equations]
        out["facet_orbits"] = [
            {
                "representative": {
                    "coeffs": _vec(o.representative.coeffs),
                    "rhs": format_fraction(o.representative.rhs),
                },
                "size": o.size,
                "family": classify(o.representative),
            }
            for o in Fo.orbits
        ]
    out["engine"] = engine if isinstance(engine, str) else getattr(engine, "__name__", "callable")
    return out


# ------------------------------------------------------------------ Dask and checkpoint
@contextmanager
def dask_mapper(workers: int = 1, scheduler: str | None = None) -> Iterator[Callable[..., list[Any]]]:
    """A ``mapper(function, items)`` running on Dask, for :func:`polytopes.orbits.vertex_orbits`.

    A :class:`dask.distributed.LocalCluster` of ``workers`` single-threaded processes (as
    ``tripoly search`` uses), or the running cluster at ``scheduler`` (``tcp://HOST:PORT``).
    The system is scattered once; each call maps over one batch of orbit representatives.
    """
    from tripoly.search.engine import dask_client

    with dask_client(workers, scheduler) as client:

        def mapper(function: Callable[..., Any], items: Sequence[Any]) -> list[Any]:
            return list(client.gather(client.map(function, list(items), pure=False)))

        yield mapper


def run_orbits(
    P: Any,
    workers: int = 1,
    scheduler: str | None = None,
    checkpoint: str | None = None,
    max_seconds: float | None = None,
    progress: Any = None,
    engine: Any = "auto",
    dask: bool = False,
) -> Any:
    """Vertex orbits of ``P`` with a checkpoint (``checkpoint`` path).

    ``workers > 1`` without a ``scheduler`` runs the subproblems on a local fork-based
    process pool (:func:`polytopes.orbits.vertex_orbits` ``workers``; no Dask start-up, so it
    pays even on small polytopes), or with ``dask=True`` on a Dask LocalCluster of
    ``workers`` processes; a ``scheduler`` (``tcp://HOST:PORT``) always means Dask.
    ``workers=1`` without a scheduler runs in-process.  Raises
    :class:`polytopes.orbits.OrbitTimeout` after ``max_seconds`` (the checkpoint keeps what
    was done)."""
    from polytopes.orbit_store import OrbitStore

    store = OrbitStore(checkpoint) if checkpoint else None
    options: dict[str, Any] = {"store": store, "max_seconds": max_seconds}
    if progress is not None:
        options["progress"] = progress
    try:
        if scheduler or (dask and workers > 1):
            with dask_mapper(workers, scheduler) as mapper:
                return P.vertex_orbits(engine=engine, mapper=mapper, decompose_trivial=True, **options)
        if workers > 1:
            return P.vertex_orbits(engine=engine, workers=workers, decompose_trivial=True, **options)
        return P.vertex_orbits(engine=engine, decompose_trivial=store is not None, **options)
    finally:
        if store is not None:
            store.close()
