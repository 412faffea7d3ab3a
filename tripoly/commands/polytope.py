"""The ``tripoly polytope`` command: build a polytope of a configuration and describe it.

``tripoly polytope NAME CONFIG [--fine | --no-fine] [--cuts FAMILIES] [--hull-edges]
[--facets] [--json] [--backend cdd|lrs|normaliz|auto] [--threads T] [--no-vertices]
[--write FILE] [--max-seconds S]
[--symmetry [--output FILE] [--checkpoint FILE] [--workers K] [--scheduler ADDRESS]]``

NAME is one of the simplex polytopes of :mod:`polytopes.builders` (``P0``, ``P1``,
``P1prime``, ``P2``, ``P2-chambers``, ``universal``; coordinates are d-simplices) or one of
the edge polytopes of :mod:`polytopes.edge` (``P_rel``, ``P_ind``, ``P_max``; coordinates
are edges, plane only) or ``secondary`` (the secondary polytope of :mod:`polytopes.secondary`,
coordinates are points).  The output gives the ambient dimension, the dimension, the number
of vertices and of integral ones, the fractional vertices, and with ``--facets`` the
canonical facet description.

``--fine`` restricts to spanning triangulations (empty simplices / edges with no point in
their interior); without it the simplex polytopes use all simplices and the edge polytopes
keep the KITT default (spanning); ``--no-fine`` forces all edges.

``--cuts`` takes a comma-separated list of cut families from :mod:`polytopes.cuts`
(``clique``, ``odd-cycle``, ``convex-polygon``, ``dominance``, or any full family name such
as ``polygon-face``).  For the edge polytopes they are the KITT edge cuts; for the simplex
polytopes (plane only) ``clique``, ``odd-cycle`` and ``convex-polygon`` mean the
triangle-form cuts of Tajima-Imai §2.5 (clique and odd-cycle cuts of the triangle
intersection graph, the convex polygon cut of Definition 1); ``dominance`` has no triangle
form and is refused there.

JSON output (``--json``), one line::

    {"polytope": "P2", "ambient_dimension": 20, "dimension": 10,
     "coordinates": [[0, 1, 2], ...], "n_vertices": 17, "n_integral_vertices": 16,
     "vertices": [["0", "1/2", ...], ...], "fractional_vertices": [[...]],
     "n_facets": 15, "facets": [{"coeffs": [...], "rhs": "1", "equality": false,
     "name": "..."}, ...], "backend": "cdd"}

(``n_facets`` and ``facets`` only with ``--facets``; ``n_facets`` counts the facet
inequalities, the equations of the affine hull are listed in ``facets`` with
``"equality": true``; ``backend`` names the engine that ran, see below.)

Enumeration and its cost
------------------------
``--backend`` picks the enumeration engine: ``cdd`` (default, cddlib's double description
in GMP rationals), ``lrs`` (lrslib's reverse search, :mod:`polytopes.lrs`), ``normaliz``
(Normaliz's pyramid decomposition, :mod:`polytopes.normaliz`; ``--threads T`` lets it use
T threads, default 1) or ``auto`` (the measured rule of
:func:`polytopes.lrs.choose_backend`).  All are exact and give identical output;
docs/performance.md says which is faster when (Normaliz, by far, on the cut polytopes).

Export
------
``--write FILE`` also writes the polytope, in the format of FILE's extension
(:func:`polytopes.io.write_polytope`): ``.ine`` (cdd, the canonical irredundant
H-representation: implicit equations as linearities, then the facets), ``.ext`` (cdd, the
vertices, rays and lines), ``.json`` (polymake, the facets and affine hull, plus the
vertices unless ``--no-vertices``) or ``.lp`` (CPLEX LP of the canonical H-representation
with a zero objective).  The files say they are irredundant, so
``polytopes.io.read_polytope(FILE, trusted=True)`` reads them back without redundancy
removal.  The JSON output gains ``"written": FILE``.

Vertex enumeration can take very long (P0 of pentagon-center has tens of thousands of
vertices; the heptagon's cut polytope did not finish in 20 minutes).  Two options:

``--no-vertices``
    Describe the H-representation without enumerating: the given rows and equations, the
    implicit equations (cddlib's exact LP, ``implicit_linearity_rows``) and the dimension
    ``n - rank(equations)``.  V-described polytopes (``P_ind``, ``P_max``, ``universal``)
    report their generator count.  With ``--facets`` the canonical facets are added (for
    an H-polytope by exact redundancy LPs, which can also take a while).  JSON keys:
    ``polytope, given, ambient_dimension, dimension, coordinates, n_constraints,
    n_equations, n_implicit_equations`` (H) or ``n_points`` (V), and ``n_facets``,
    ``facets`` with ``--facets``.
``--max-seconds S``
    Build and describe the polytope in a child process and stop it after S seconds (wall
    clock; lrs, run by the child, is stopped too).  On timeout nothing is printed on
    stdout, one line goes to stderr and the exit code is **3**.

Up to symmetry
--------------
``--symmetry`` enumerates the vertices up to the group of coordinate permutations that map
the H-system (or the points) onto itself, by the adjacency decomposition of
:mod:`polytopes.orbits` (group by nauty, :mod:`polytopes.symmetry`); the tangent cones go
to cddlib, the very degenerate ones to Normaliz when it is installed (engine ``"auto"``), or
all to lrs with ``--backend lrs``.  JSON keys: ``group_order``, ``group_generators``, ``n_vertices``,
``n_integral_vertices``, ``n_orbits``, ``n_fractional_orbits``, ``orbits`` (a list of
``{"representative": [...], "size": k, "integral": bool}``, the representative being the
lexicographic minimum of its orbit) and ``orbit_stats``.  With ``--facets``: ``n_facets``,
``n_facet_orbits``, ``equations`` and ``facet_orbits`` (``{"representative": {"coeffs",
"rhs"}, "size", "family"}``; ``family`` is ``bound``, ``crossing``, ``clique``,
``odd-cycle``, ``convex-polygon``, ``dominance``, the input row's family, or ``new``, see
:mod:`tripoly.orbit_engine`).  The text output summarizes (``--limit N``); ``--output FILE``
writes the complete JSON.  ``--checkpoint FILE`` records orbits found and done in SQLite,
so a killed run resumes; ``--workers K`` runs the subproblems on K local processes (a fork
process pool), ``--scheduler tcp://HOST:PORT`` on a running Dask cluster.  ``--max-seconds S`` stops
with exit code 3 and keeps the checkpoint.

A *pair system* (``P0``: bounds, ``x_s + x_t <= 1``, one volume row) goes instead, when
neither ``--facets``, ``--checkpoint`` nor ``--scheduler`` is given, to the combinatorial
search of :mod:`polytopes.stable_section` (orbits counted by Burnside's lemma in
``--workers`` processes; ``"engine": "pair-system"``): P0 of pentagon+center has
10,359,233 vertices, beyond every enumeration engine.  Up to
:data:`PAIR_ORBIT_LIST_LIMIT` vertices the orbits are listed as above, beyond only counted
(``"orbits": []``, ``"orbits_listed": false``).

Exit codes: 0 success, 2 bad input or options, 3 the time limit of ``--max-seconds`` was
reached, 1 a solver failed (e.g. ``--backend lrs`` without lrs installed).

Examples
--------
>>> from tripoly.cli import main
>>> main(["polytope", "P2", "pentagon-center", "--json"])  # doctest: +ELLIPSIS
{"polytope": "P2", "ambient_dimension": 20, "dimension": 10, ...
0
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from typing import Any

from geometry.configuration import PointConfiguration, format_fraction
from tripoly.orbit_engine import _label
from tripoly.timelimit import run_limited

SIMPLEX_POLYTOPES = ("P0", "P1", "P1prime", "P2", "P2-chambers", "universal")
EDGE_POLYTOPES = ("P_rel", "P_ind", "P_max")
OTHER_POLYTOPES = ("secondary",)  # coordinates are points (polytopes.secondary)
ALL_POLYTOPES = SIMPLEX_POLYTOPES + EDGE_POLYTOPES + OTHER_POLYTOPES
CUT_FAMILIES = ("clique", "odd-cycle", "convex-polygon", "dominance")


def register(subparsers: Any) -> None:
    """Add ``tripoly polytope`` to the subcommands."""
    from tripoly.cli import add_config_argument

    p = subparsers.add_parser(
        "polytope",
        help="build a formulation polytope (P0, P1, P2, universal, P_rel, ...) and describe it",
        description="Build one of the polytopes of Tajima-Imai (simplex coordinates) or "
        "Kyoda-Imai-Takeuchi-Tajima (edge coordinates) exactly and print its dimension, "
        "vertices (integral and fractional) and optionally its facets.",
    )
    p.add_argument("name", metavar="NAME", choices=ALL_POLYTOPES, help=", ".join(ALL_POLYTOPES))
    add_config_argument(p)
    p.add_argument(
        "--fine",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="only spanning triangulations (empty simplices); default: off for simplex "
        "polytopes, on for the edge polytopes (KITT)",
    )
    p.add_argument(
        "--cuts",
        default="",
        help="comma-separated cut families to add: " + ", ".join(CUT_FAMILIES),
    )
    p.add_argument("--hull-edges", action="store_true", help="edge polytopes: keep the hull edges")
    p.add_argument("--form", default="auto", help="P2: auto, cocircuit or interior+volume")
    p.add_argument("--facets", action="store_true", help="also print the facets")
    p.add_argument("--json", action="store_true", help="print the result as one line of JSON")
    p.add_argument(
        "--backend",
        choices=("cdd", "lrs", "normaliz", "auto"),
        default="cdd",
        help="enumeration engine: cdd (default), lrs (lrslib), normaliz or auto (measured rule)",
    )
    p.add_argument(
        "--threads",
        type=_threads,
        default=None,
        metavar="T",
        help="threads for --backend normaliz (default 1)",
    )
    p.add_argument(
        "--write",
        default=None,
        metavar="FILE",
        help="also write the polytope to FILE: .ine, .ext, .json (polymake) or .lp, by extension",
    )
    p.add_argument(
        "--no-vertices",
        action="store_true",
        help="no enumeration: sizes, implicit equations and dimension of the H-representation",
    )
    p.add_argument(
        "--max-seconds",
        type=_seconds,
        default=None,
        metavar="S",
        help="stop after S seconds (exit code 3) instead of enumerating without limit",
    )
    p.add_argument(
        "--symmetry",
        action="store_true",
        help="vertices (and with --facets facets) up to the symmetry group of the system: orbit "
        "representatives, sizes and totals by the adjacency decomposition (polytopes.orbits)",
    )
    p.add_argument(
        "--output", metavar="FILE", default=None, help="--symmetry: write the complete JSON to FILE"
    )
    p.add_argument("--workers", type=int, default=1, metavar="K", help="--symmetry: K local worker processes")
    p.add_argument(
        "--scheduler", default=None, metavar="ADDRESS", help="--symmetry: a running Dask scheduler"
    )
    p.add_argument(
        "--checkpoint",
        default=None,
        metavar="FILE",
        help="--symmetry: SQLite checkpoint of the orbits found and done; a rerun resumes from it",
    )
    from tripoly.cli import add_limit_argument

    add_limit_argument(p)
    p.set_defaults(func=run)


def _seconds(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number of seconds: {text!r}") from None
    if not value > 0 or value == float("inf"):
        raise argparse.ArgumentTypeError(f"--max-seconds must be a positive number, got {text!r}")
    return value


def _threads(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number of threads: {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"--threads must be at least 1, got {text!r}")
    return value


def parse_cuts(text: str) -> list[str]:
    """Split ``--cuts`` and check the family names (short names or those of
    :data:`polytopes.cuts.FAMILIES`).

    Examples
    --------
    >>> parse_cuts("clique, odd-cycle")
    ['clique', 'odd-cycle']
    >>> parse_cuts("cliques")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    tripoly.errors.UsageError: unknown cut family 'cliques'; choose from clique, odd-cycle, ...
    """
    from tripoly.cli import UsageError

    known = list(CUT_FAMILIES)
    try:
        from polytopes.cuts import FAMILIES

        known += [f for f in FAMILIES if f not in known]
    except ImportError:  # pragma: no cover - polytopes.cuts is part of tripoly
        pass
    names = [c.strip() for c in text.split(",") if c.strip()]
    for c in names:
        if c not in known:
            raise UsageError(f"unknown cut family {c!r}; choose from {', '.join(known)}")
    return names


#: Short cut names on the simplex (triangle) coordinates -> families of polytopes.cuts.
TRIANGLE_CUTS = {
    "clique": "triangle-clique",
    "odd-cycle": "triangle-odd-cycle",
    "convex-polygon": "triangle-convex-polygon",
    "triangle-clique": "triangle-clique",
    "triangle-odd-cycle": "triangle-odd-cycle",
    "triangle-convex-polygon": "triangle-convex-polygon",
}


def _triangle_cuts(
    A: PointConfiguration, fine: bool, families: Sequence[str], labels: Sequence[Any]
) -> list[Any]:
    """Triangle-form cut constraints (TI §2.5) on the simplex coordinates ``labels``."""
    from geometry.errors import InvalidConfiguration
    from polytopes.polytope import Constraint
    from tripoly.cli import UsageError

    if A.d != 2:
        raise InvalidConfiguration(f"triangle-form cuts are planar; the configuration lies in R^{A.d}")
    from polytopes.cuts import generate
    from polytopes.edge import triangle_graph

    G = triangle_graph(A, fine=fine)
    if tuple(G.labels) != tuple(labels):
        raise InvalidConfiguration(
            "the triangle intersection graph and the polytope have different coordinates"
        )
    out: list[Constraint] = []
    for fam in families:
        if fam not in TRIANGLE_CUTS:
            raise UsageError(
                f"cut family {fam!r} is not defined on triangle coordinates; use "
                + ", ".join(sorted(set(TRIANGLE_CUTS)))
            )
        for cut in generate(TRIANGLE_CUTS[fam], G):
            out.append(cut.constraint)
    return out


def build_polytope(
    name: str,
    A: PointConfiguration,
    fine: bool | None = None,
    cuts: Sequence[str] = (),
    hull_edges: bool = False,
    form: str = "auto",
) -> Any:
    """The polytope ``name`` of ``A`` as the CLI builds it (see the module docstring)."""
    if name == "secondary":
        from geometry.errors import InvalidConfiguration
        from polytopes.secondary import secondary_polytope

        if fine or cuts:
            raise InvalidConfiguration("the secondary polytope takes no --fine and no --cuts")
        return secondary_polytope(A)
    if name in EDGE_POLYTOPES:
        from polytopes.edge import build as edge_build

        return edge_build(
            name, A, fine=True if fine is None else fine, cuts=list(cuts), hull_edges=hull_edges
        )
    from polytopes.builders import build

    fine_ = bool(fine)
    options: dict[str, Any] = {"form": form} if name == "P2" else {}
    P = build(name, A, fine=fine_, **options)
    if cuts:
        P = P.intersect(_triangle_cuts(A, fine_, cuts, P.labels), origin=f"{name}+cuts")
    return P


def _vec(v: Sequence[Any]) -> list[str]:
    return [format_fraction(x) for x in v]


def describe(P: Any, name: str, facets: bool = False) -> dict[str, Any]:
    """The JSON-able description printed by ``tripoly polytope --json``."""
    integ = P.is_integral()
    out: dict[str, Any] = {
        "polytope": name,
        "ambient_dimension": P.ambient_dimension,
        "dimension": P.dimension,
        "coordinates": [_label(lab) for lab in P.labels],
        "n_vertices": len(P.vertices),
        "n_integral_vertices": len(integ.integral_vertices),
        "vertices": [_vec(v) for v in P.vertices],
        "fractional_vertices": [_vec(v) for v in integ.fractional_vertices],
    }
    if facets:
        out.update(_facets_json(P))
    return out


def _sparse(P: Any, v: Sequence[Any]) -> str:
    return " ".join(f"x{list(_label(P.labels[i]))}={format_fraction(x)}" for i, x in enumerate(v) if x)


def _facets_json(P: Any) -> dict[str, Any]:
    """``n_facets`` (inequalities) and ``facets`` (the canonical H-representation, with its
    equations) for the JSON output."""
    fs = P.facets
    return {
        "n_facets": sum(1 for c in fs if not c.equality),
        "facets": [
            {"coeffs": _vec(c.coeffs), "rhs": format_fraction(c.rhs), "equality": c.equality, "name": c.name}
            for c in fs
        ],
    }


def h_summary(P: Any, name: str, facets: bool = False) -> dict[str, Any]:
    """The ``--no-vertices`` description: sizes and dimension without enumeration.

    The implicit equations of an H-polytope come from cddlib's exact LP
    (``implicit_linearity_rows``), the dimension is ``n - rank`` of all equations (-1 when
    an exact LP finds P empty).  Canonical facets only with ``facets=True``.

    Examples
    --------
    >>> from geometry.named import pentagon_center
    >>> s = h_summary(build_polytope("P0", pentagon_center()), "P0")
    >>> s["n_constraints"], s["n_equations"], s["n_implicit_equations"], s["dimension"]
    (156, 1, 0, 19)
    """

    out: dict[str, Any] = {
        "polytope": name,
        "given": P.given,
        "ambient_dimension": P.ambient_dimension,
        "dimension": None,
        "coordinates": [_label(lab) for lab in P.labels],
    }
    if P.given == "H":
        implicit: set[int] = set()
        if not P.is_empty():
            implicit = {i for i in P.implicit_equations() if not P.constraints[i].equality}
        out["dimension"] = P.dimension  # n - rank of the given and implicit equations, -1 if empty
        out["n_constraints"] = len(P.constraints)
        out["n_equations"] = sum(1 for c in P.constraints if c.equality)
        out["n_implicit_equations"] = len(implicit)
    else:
        out["dimension"] = P.dimension  # the rank of the given generators
        out["n_points"] = len(P._points or ())
    if facets:
        out.update(_facets_json(P))
    return out


def run(args: argparse.Namespace) -> int:
    """Handler of ``tripoly polytope``."""
    import sys

    from polytopes.io import export_format
    from polytopes.lrs import EnumerationTimeout
    from tripoly.cli import UsageError, config_from_args, print_json

    cuts = parse_cuts(args.cuts)
    A = config_from_args(args)
    A.require_full_dimension(f"the polytope {args.name}")
    if args.write is not None:
        export_format(args.write)  # a bad extension is a usage error before any work
    if args.threads is not None and args.backend not in ("normaliz", "auto"):
        from tripoly.cli import UsageError

        raise UsageError("--threads applies to --backend normaliz only")

    if args.symmetry:
        if args.no_vertices:
            raise UsageError("--symmetry enumerates orbits; it cannot be combined with --no-vertices")
        return _run_symmetry(args, A, cuts)

    def work() -> tuple[dict[str, Any], list[str]]:
        P = build_polytope(args.name, A, args.fine, cuts, args.hull_edges, args.form)
        if args.backend != "cdd" or args.threads is not None:
            P = P.with_backend(args.backend, threads=args.threads)
        if args.no_vertices:
            info, frac = h_summary(P, args.name, args.facets), []
        else:
            info = describe(P, args.name, args.facets)
            info["backend"] = P.backend
            if args.name == "secondary":
                from polytopes.secondary import f_vector

                info["f_vector"] = list(f_vector(P))
            frac = [_sparse(P, v) for v in P.fractional_vertices]
        if args.write is not None:
            from polytopes.io import write_polytope

            write_polytope(P, args.write, vertices=not args.no_vertices)
            info["written"] = str(args.write)
        return info, frac

    if args.max_seconds is None:
        info, fractional = work()
    else:
        try:
            info, fractional = run_limited(work, args.max_seconds)
        except EnumerationTimeout:
            what = "the H-summary" if args.no_vertices else f"the {args.backend} enumeration"
            print(
                f"tripoly: error: {what} of {args.name} of {A.name or args.config} did not finish in "
                f"{args.max_seconds:g} s (--max-seconds); try --no-vertices, --backend "
                f"{'cdd' if args.backend == 'normaliz' else 'normaliz'} or a larger --max-seconds",
                file=sys.stderr,
            )
            return 3
    if args.json:
        print_json(info)
        return 0
    label = A.name or args.config
    print(
        f"{args.name} of {label} ({A.n} points in R^{A.d}){' with cuts ' + ', '.join(cuts) if cuts else ''}"
    )
    print(f"ambient dimension: {info['ambient_dimension']}, dimension: {info['dimension']}")
    if args.no_vertices:
        if info["given"] == "H":
            print(
                f"constraints: {info['n_constraints']}, equations given: {info['n_equations']}, "
                f"implicit equations: {info['n_implicit_equations']}; vertices not enumerated"
            )
        else:
            print(f"given by {info['n_points']} points; facets only with --facets")
    else:
        print(
            f"vertices: {info['n_vertices']} ({info['n_integral_vertices']} integral, "
            f"{len(info['fractional_vertices'])} fractional)"
        )
        for line in fractional:
            print("  fractional: " + line)
    if args.facets:
        print(f"facets: {info['n_facets']} inequalities, {len(info['facets']) - info['n_facets']} equations")
        for c in info["facets"]:
            terms = (
                " + ".join(
                    f"{a}*x{_label(info_label)}"
                    for a, info_label in zip(c["coeffs"], info["coordinates"], strict=True)
                    if a != "0"
                )
                or "0"
            )
            print(f"  {terms} {'==' if c['equality'] else '<='} {c['rhs']}")
    if args.write is not None:
        print(f"written: {args.write}")
    return 0


#: ``--symmetry`` on a pair system lists the orbits up to this many vertices (counts only above)
PAIR_ORBIT_LIST_LIMIT = 200_000


def pair_symmetry_json(P: Any, name: str, workers: int = 1) -> dict[str, Any] | None:
    """The ``--symmetry`` JSON of a pair system (TI's P0: bounds, pair rows, one volume
    row) by :mod:`polytopes.stable_section`, or None when ``P`` is not one.

    The counts come from the combinatorial search and Burnside's lemma (``workers``
    processes); the orbit list (lexicographically least representatives) only when there
    are at most :data:`PAIR_ORBIT_LIST_LIMIT` vertices, else ``"orbits": []`` and
    ``"orbits_listed": false`` (P0 of pentagon+center has 10,359,233 vertices).
    """
    from polytopes.stable_section import orbit_counts, pair_system, section_vertices
    from polytopes.symmetry import h_symmetry_group

    S = pair_system(P)
    if S is None:
        return None
    G = h_symmetry_group(P.constraints, P.ambient_dimension)
    counts = orbit_counts(S, G.elements(), workers=workers)
    orbits: list[dict[str, Any]] = []
    listed = counts["n_vertices"] <= PAIR_ORBIT_LIST_LIMIT
    if listed:
        sizes: dict[Any, int] = {}
        for v in section_vertices(S):
            c = G.canonical(v)
            sizes[c] = sizes.get(c, 0) + 1
        if len(sizes) != counts["n_orbits"] or sum(sizes.values()) != counts["n_vertices"]:
            raise AssertionError("the orbit list disagrees with the Burnside counts")
        orbits = [
            {
                "representative": [format_fraction(x) for x in rep],
                "size": k,
                "integral": all(x.denominator == 1 for x in rep),
            }
            for rep, k in sorted(sizes.items())
        ]
    return {
        "polytope": name,
        "ambient_dimension": P.ambient_dimension,
        "coordinates": [_label(lab) for lab in P.labels],
        "dimension": P.dimension,
        "group_order": G.order,
        "group_generators": [list(g) for g in G.generators],
        "n_vertices": counts["n_vertices"],
        "n_integral_vertices": counts["n_integral_vertices"],
        "n_orbits": counts["n_orbits"],
        "n_fractional_orbits": counts["n_fractional_orbits"],
        "orbits": orbits,
        "orbits_listed": listed,
        "orbit_stats": {"method": "pair-system search (polytopes.stable_section), orbits by Burnside"},
        "engine": "pair-system",
    }


def _run_symmetry(args: argparse.Namespace, A: PointConfiguration, cuts: Sequence[str]) -> int:
    """``--symmetry``: orbits by :mod:`polytopes.orbits`, JSON by :mod:`tripoly.orbit_engine`."""
    import json
    import sys

    from polytopes.lrs import EnumerationTimeout
    from polytopes.orbits import OrbitTimeout
    from tripoly.cli import UsageError, print_items, print_json, progress_for
    from tripoly.orbit_engine import symmetry_json

    if args.workers < 1:
        raise UsageError(f"--workers must be at least 1, not {args.workers}")

    def work() -> dict[str, Any]:
        P = build_polytope(args.name, A, args.fine, cuts, args.hull_edges, args.form)
        bar = progress_for(args, desc="orbits done")
        shown = [0]

        def progress(done: int, found: int) -> None:
            bar.update(done - shown[0])
            shown[0] = done
            bar.set_postfix_str(f"{found} found")

        if not args.facets and args.checkpoint is None and args.scheduler is None:
            pair = pair_symmetry_json(P, args.name, args.workers)
            if pair is not None:
                bar.close()
                return pair
        try:
            return symmetry_json(
                P,
                args.name,
                A,
                args.facets,
                engine="lrs" if args.backend == "lrs" else "auto",
                workers=args.workers,
                scheduler=args.scheduler,
                checkpoint=args.checkpoint,
                max_seconds=args.max_seconds,
                progress=progress,
            )
        finally:
            bar.close()

    try:
        # the soft limit (checked between subproblems) stops cleanly; the child's hard limit
        # a little later catches one long subproblem
        info = work() if args.max_seconds is None else run_limited(work, args.max_seconds + 5)
    except (EnumerationTimeout, OrbitTimeout):
        print(
            f"tripoly: error: the orbit enumeration of {args.name} of {A.name or args.config} did not "
            f"finish in {args.max_seconds:g} s (--max-seconds)"
            + (f"; the checkpoint {args.checkpoint} keeps the orbits found" if args.checkpoint else ""),
            file=sys.stderr,
        )
        return 3
    if args.output:
        with open(args.output, "w") as fh:
            json.dump(info, fh, separators=(",", ":"))
            fh.write("\n")
    if args.json:
        print_json(info)
        return 0
    label = A.name or args.config
    print(
        f"{args.name} of {label} ({A.n} points in R^{A.d}){' with cuts ' + ', '.join(cuts) if cuts else ''}"
    )
    print(
        f"ambient dimension: {info['ambient_dimension']}, dimension: {info['dimension']}, "
        f"symmetry group of order {info['group_order']}"
    )
    print(
        f"vertices: {info['n_vertices']} ({info['n_integral_vertices']} integral) in {info['n_orbits']} "
        f"orbits ({info['n_fractional_orbits']} fractional)"
    )
    coords = info["coordinates"]

    def sparse(v: Sequence[str]) -> str:
        return " ".join(f"x{c}={x}" for c, x in zip(coords, v, strict=True) if x != "0") or "0"

    lines = [
        f"  {'integral' if o['integral'] else 'fractional'} orbit of {o['size']}: {sparse(o['representative'])}"
        for o in sorted(info["orbits"], key=lambda o: o["integral"])
    ]
    print_items(lines, args.limit, "orbits")
    if not info.get("orbits_listed", True):
        print(f"  (more than {PAIR_ORBIT_LIST_LIMIT:,} vertices: orbits counted, not listed)")
    if args.facets:
        print(
            f"facets: {info['n_facets']} in {info['n_facet_orbits']} orbits, {len(info['equations'])} equations"
        )
        flines = []
        for o in info["facet_orbits"]:
            r = o["representative"]
            flines.append(f"  {o['family']} orbit of {o['size']}: {sparse(r['coeffs'])} <= {r['rhs']}")
        print_items(flines, args.limit, "facet orbits")
    if args.output:
        print(f"complete list written to {args.output}")
    return 0
