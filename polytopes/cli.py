"""The ``tripoly polytope`` command: build a polytope of a configuration and describe it.

``tripoly polytope NAME CONFIG [--fine | --no-fine] [--cuts FAMILIES] [--hull-edges]
[--facets] [--json]``

NAME is one of the simplex polytopes of :mod:`polytopes.builders` (``P0``, ``P1``,
``P1prime``, ``P2``, ``P2-chambers``, ``universal``; coordinates are d-simplices) or one of
the edge polytopes of :mod:`polytopes.edge` (``P_rel``, ``P_ind``, ``P_max``; coordinates
are edges, plane only).  The output gives the ambient dimension, the dimension, the number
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
     "n_facets": 20, "facets": [{"coeffs": [...], "rhs": "1", "equality": false,
     "name": "..."}, ...]}

(``n_facets`` and ``facets`` only with ``--facets``; ``n_facets`` counts the facet
inequalities, the equations of the affine hull are listed in ``facets`` with
``"equality": true``.)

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

SIMPLEX_POLYTOPES = ("P0", "P1", "P1prime", "P2", "P2-chambers", "universal")
EDGE_POLYTOPES = ("P_rel", "P_ind", "P_max")
ALL_POLYTOPES = SIMPLEX_POLYTOPES + EDGE_POLYTOPES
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
    p.set_defaults(func=run)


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
    tripoly.cli.UsageError: unknown cut family 'cliques'; choose from clique, odd-cycle, ...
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
    from polytopes.polytope import Constraint
    from tripoly.cli import UsageError
    from tripoly.errors import InvalidConfiguration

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


def _label(lab: Any) -> Any:
    return [int(i) for i in lab] if isinstance(lab, tuple) else lab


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
        fs = P.facets
        out["n_facets"] = sum(1 for c in fs if not c.equality)
        out["facets"] = [
            {"coeffs": _vec(c.coeffs), "rhs": format_fraction(c.rhs), "equality": c.equality, "name": c.name}
            for c in fs
        ]
    return out


def _sparse(P: Any, v: Sequence[Any]) -> str:
    return " ".join(f"x{list(_label(P.labels[i]))}={format_fraction(x)}" for i, x in enumerate(v) if x)


def run(args: argparse.Namespace) -> int:
    """Handler of ``tripoly polytope``."""
    from tripoly.cli import config_from_args, print_json

    cuts = parse_cuts(args.cuts)
    A = config_from_args(args)
    A.require_full_dimension(f"the polytope {args.name}")
    P = build_polytope(args.name, A, args.fine, cuts, args.hull_edges, args.form)
    info = describe(P, args.name, args.facets)
    if args.json:
        print_json(info)
        return 0
    label = A.name or args.config
    print(
        f"{args.name} of {label} ({A.n} points in R^{A.d}){' with cuts ' + ', '.join(cuts) if cuts else ''}"
    )
    print(f"ambient dimension: {info['ambient_dimension']}, dimension: {info['dimension']}")
    print(
        f"vertices: {info['n_vertices']} ({info['n_integral_vertices']} integral, "
        f"{len(info['fractional_vertices'])} fractional)"
    )
    for v in P.fractional_vertices:
        print("  fractional: " + _sparse(P, v))
    if args.facets:
        print(f"facets: {info['n_facets']} inequalities, {len(info['facets']) - info['n_facets']} equations")
        for c in P.facets:
            terms = (
                " + ".join(
                    f"{format_fraction(a)}*x{list(_label(P.labels[i]))}" for i, a in enumerate(c.coeffs) if a
                )
                or "0"
            )
            print(f"  {terms} {'==' if c.equality else '<='} {format_fraction(c.rhs)}")
    return 0
