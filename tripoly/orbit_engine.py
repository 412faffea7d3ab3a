"""``tripoly polytope --symmetry``: vertex and facet orbits as JSON, and the facet families.

The computation is :meth:`polytopes.polytope.Polytope.vertex_orbits` /
:meth:`~polytopes.polytope.Polytope.facet_orbits` (:mod:`polytopes.orbits`); this module
turns the result into the one-line JSON of the CLI and names each facet orbit's family.

Facet families
    :func:`facet_classifier` names the family of a facet with the one classifier of tripoly,
    :func:`polytopes.classify.classify_facet`: ``bound`` (``x >= 0``, ``x <= 1``),
    ``crossing``, ``clique``, ``odd-cycle``, ``convex-polygon``, ``polygon-face``,
    ``dominance`` on edge coordinates (:func:`polytopes.classify.edge_context`, KITT
    §3-§5), the same and ``cocircuit`` on triangle coordinates
    (:func:`polytopes.classify.triangle_context`), the family prefix of the input row that
    defines it for other H-polytopes, or ``new`` when no known row defines it.  A facet is
    recognized by comparing canonical forms (reduced modulo the polytope's equations,
    coprime integers), so it is exact.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from functools import partial
from typing import Any

from geometry.configuration import PointConfiguration, format_fraction

__all__ = ["dask_mapper", "facet_classifier", "run_orbits", "symmetry_json"]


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


def _contexts(P: Any, A: PointConfiguration | None, equations: Sequence[Any]) -> list[Any]:
    """The :class:`polytopes.classify.FacetContext` s that apply to ``P``: the cut families
    on ``A``'s edge or triangle coordinates (when P's coordinates are those of
    :func:`~polytopes.classify.edge_context` / :func:`~polytopes.classify.triangle_context`
    for some choice of ``fine`` and ``hull_edges``), then P's own named input rows."""
    from polytopes.classify import FacetContext, edge_context, triangle_context

    labels = tuple(P.labels)
    eqs = tuple(equations)
    out = []
    if A is not None and A.d == 2 and labels and all(isinstance(lab, tuple) for lab in labels):
        sizes = {len(lab) for lab in labels}
        tries: list[Callable[[], Any]] = []
        if sizes == {2}:
            tries = [
                partial(edge_context, A, fine=fine, hull_edges=hull, equations=eqs)
                for fine in (True, False)
                for hull in (False, True)
            ]
        elif sizes == {3}:
            tries = [partial(triangle_context, A, fine=fine, equations=eqs) for fine in (False, True)]
        for make in tries:
            try:
                ctx = make()
            except Exception:  # a coordinate system this configuration does not have
                continue
            if tuple(ctx.labels) == labels:
                out.append(ctx)
                break
    if P.given == "H":
        named: dict[str, list[Any]] = {}
        for c in P.constraints:
            fam = _family_of_name(c.name)
            if fam is not None and not c.equality:
                named.setdefault(fam, []).append(c)
        if named:
            out.append(FacetContext.from_rows(labels, list(named.items()), eqs))
    return out


def facet_classifier(
    P: Any, A: PointConfiguration | None = None, equations: Sequence[Any] | None = None
) -> Callable[[Any], str]:
    """A function ``facet -> family`` for the facets of ``P`` (see the module docstring),
    by :func:`polytopes.classify.classify_facet`.

    For a polytope on the edge (or triangle) coordinates of a planar ``A``, the reference is
    :func:`polytopes.classify.edge_context` (or ``triangle_context``); for other
    H-polytopes, and for rows those contexts do not know, the named rows of P's own
    H-representation.  ``equations`` are P's implicit equations in canonical form (computed
    by an exact LP when not given, for an H-polytope).

    Examples
    --------
    >>> from geometry.named import convex_polygon
    >>> from polytopes.edge import P_rel
    >>> P = P_rel(convex_polygon(5))
    >>> classify = facet_classifier(P, convex_polygon(5))
    >>> sorted({classify(f) for f in P.facet_inequalities})
    ['bound', 'crossing']
    """
    from polytopes.classify import classify_facet as classify_row

    if equations is None:
        equations = _equations_of(P) if P.given == "H" else [c for c in P.facets if c.equality]
    contexts = _contexts(P, A, equations)

    def classify(facet: Any) -> str:
        for ctx in contexts:
            fam = classify_row(facet, ctx)
            if fam != "new":
                return str(fam)
        return "new"

    return classify


def _equations_of(P: Any) -> list[Any]:
    from polytopes.polytope import Constraint, _canonical_h

    implicit = P.implicit_equations()
    rows = [Constraint(P.constraints[i].coeffs, P.constraints[i].rhs, True) for i in sorted(implicit)]
    out = _canonical_h([(c.coeffs, c.rhs) for c in rows], [], P.ambient_dimension)
    return list(out or ())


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

    ``run`` goes to :func:`run_orbits` (``workers``, ``dask``, ``scheduler``, ``checkpoint``,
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
        Fo = _facet_orbits(P, R.group, engine, run)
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


def _facet_orbits(P: Any, group: Any, engine: Any, run: dict[str, Any]) -> Any:
    """The facet orbits of ``P``; for the walk on the polar of a down-closed 0/1 point set
    (:func:`polytopes.facet_orbits.antiblocking_facet_orbits`) with the run options: the
    ``checkpoint`` file (the same SQLite file as the vertex orbits'), ``workers > 1`` or a
    ``scheduler`` (a Dask LocalCluster of ``workers`` processes, or the running cluster), the
    time limit and the progress; a big run (any of the first three) starts from HiGHS
    proposals certified exactly instead of the exact first LPs."""
    from polytopes.facet_orbits import is_down_closed

    if P.given == "H" or engine != "auto" or P._rays or P._lines or not is_down_closed(P._points):
        return P.facet_orbits(group=group if P.given == "H" else None, engine=engine)
    from polytopes.orbit_store import OrbitStore

    workers = int(run.get("workers") or 1)
    scheduler, checkpoint = run.get("scheduler"), run.get("checkpoint")
    opts: dict[str, Any] = {k: run[k] for k in ("max_seconds", "progress") if run.get(k) is not None}
    if checkpoint or workers > 1 or scheduler:
        opts["seeds"] = "highs"
    store = OrbitStore(checkpoint) if checkpoint else None
    try:
        if workers > 1 or scheduler:
            from tripoly.search.engine import dask_client

            with dask_client(workers, scheduler) as client:
                ex = client.get_executor(pure=False)
                return P.facet_orbits(store=store, executor=ex, workers=workers, **opts)
        return P.facet_orbits(store=store, **opts)
    finally:
        if store is not None:
            store.close()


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
