"""Commands ``tripoly regularity`` and ``tripoly flips``: triangulation theory.

``tripoly regularity CONFIG TRIANGULATION [--certificate FILE] [--json]``
    Decide exactly whether a triangulation of CONFIG is regular
    (:func:`geometry.regularity.regularity`).  TRIANGULATION is a JSON list of simplices
    (``'[[0,1,4],[1,2,4]]'``) or a file holding one (a list or ``{"simplices": [...]}``).
    JSON output: ``{"regular": true, "heights": [...]}`` or ``{"regular": false,
    "farkas": [[simplex, point, y], ...]}``, plus ``"guarantee": "exact"``; ``--certificate``
    writes the certificate that ``tripoly verify`` re-checks from the points alone.
``tripoly flips CONFIG [--fine] [--regular] [--json]``
    The flip graph of all (fine, regular) triangulations (:mod:`geometry.flips`):
    ``{"triangulations": N, "flips": E, "components": c}``.

``tripoly triangulate CONFIG --placing|--pulling [--order 3,0,1,...] [--json]``
    The placing or pulling triangulation for a point order (the given indices first, then
    the others in index order): ``{"method": ..., "order": [...], "simplices": [...]}``.
    A pulling triangulation is a star triangulation of its first point.

``tripoly symmetries CONFIG [--json]``
    The affine symmetry group (and in the plane the order-type group) by nauty:
    ``{"affine": {"order": g, "generators": [[...], ...]}, "order_type": {...} | null}``,
    permutations as lists ``p`` with ``p[i]`` the image of point ``i``.

A triangulation that is not one of CONFIG (an index out of range, overlapping or missing
simplices) exits with status 2 and one line saying why.

Examples
--------
>>> from tripoly.cli import main
>>> main(["flips", "mother", "--json"])
{"triangulations": 18, "flips": 30, "components": 1}
0
>>> main(["regularity", "mother", "[[0,1,2]]", "--json"])
{"regular": true, "heights": [0, 0, 0, 1, 1, 1], "guarantee": "exact"}
0
"""

from __future__ import annotations

import argparse
import json
import os
from typing import Any

from geometry.configuration import PointConfiguration
from geometry.errors import InvalidConfiguration
from geometry.triangulation import Triangulation


def triangulation_from_text(A: PointConfiguration, text: str) -> Triangulation:
    """A triangulation of ``A`` from a JSON list of simplices or a file holding one.

    Raises
    ------
    InvalidConfiguration
        If the text is neither a readable file nor JSON, or not a list of index lists, or
        an index is out of range (validity is checked by the caller).
    """
    src = text
    if os.path.isfile(text):
        try:
            with open(text) as fh:
                src = fh.read()
        except OSError as e:
            raise InvalidConfiguration(f"cannot read {text}: {e.strerror}") from None
    try:
        data: Any = json.loads(src)
    except json.JSONDecodeError:
        raise InvalidConfiguration(
            f"{text[:60]!r} is neither a file nor a JSON list of simplices such as [[0,1,2],[1,2,3]]"
        ) from None
    if isinstance(data, dict):
        data = data.get("simplices", data.get("triangulation"))
    if not isinstance(data, list) or not data:
        raise InvalidConfiguration("a triangulation is a non-empty JSON list of simplices (index lists)")
    return Triangulation(A, data)


def register(subparsers: Any) -> None:
    """Add ``tripoly regularity``, ``flips``, ``triangulate`` and ``symmetries``."""
    from tripoly.cli import add_config_argument
    from tripoly.timelimit import add_max_seconds_argument

    r = subparsers.add_parser(
        "regularity",
        help="decide whether a triangulation is regular, with heights or a Farkas certificate",
        description="Exact regularity test (cddlib GMP LP over the folding inequalities): "
        "integer heights whose lower hull induces the triangulation, or a nonnegative "
        "combination of folding inequalities summing to zero.",
    )
    add_config_argument(r)
    r.add_argument("triangulation", metavar="TRIANGULATION", help="JSON list of simplices, or a file")
    r.add_argument("--certificate", metavar="FILE", help="write the certificate (tripoly verify FILE)")
    r.add_argument("--json", action="store_true", help="print the result as one line of JSON")
    add_max_seconds_argument(r)
    r.set_defaults(func=cmd_regularity)

    f = subparsers.add_parser(
        "flips",
        help="the flip graph of all triangulations: size and connected components",
        description="Bistellar flips from the circuits, in any dimension (insertion and "
        "deletion flips included unless --fine).",
    )
    add_config_argument(f)
    f.add_argument("--fine", action="store_true", help="only fine triangulations and their flips")
    f.add_argument("--regular", action="store_true", help="only regular triangulations")
    f.add_argument(
        "--json", action="store_true", help='print {"triangulations": N, "flips": E, "components": c}'
    )
    add_max_seconds_argument(f)
    f.set_defaults(func=cmd_flips)

    t = subparsers.add_parser(
        "triangulate",
        help="the placing or pulling triangulation for a point order",
        description="Placing (points added one by one) or pulling (each point coned over the "
        "faces not containing it) triangulation, exactly, for any point order.",
    )
    add_config_argument(t)
    how = t.add_mutually_exclusive_group(required=True)
    how.add_argument("--placing", action="store_true", help="the placing triangulation")
    how.add_argument("--pulling", action="store_true", help="the pulling triangulation")
    t.add_argument("--order", default=None, help="comma-separated point indices (default: index order)")
    t.add_argument("--json", action="store_true", help="print the result as one line of JSON")
    t.set_defaults(func=cmd_triangulate)

    g = subparsers.add_parser(
        "symmetries",
        help="the affine (and planar order-type) symmetry group of a configuration",
        description="Symmetry groups by nauty: affine maps permuting the points, and in the "
        "plane the permutations preserving the order type; exact orders.",
    )
    add_config_argument(g)
    g.add_argument("--json", action="store_true", help="print the groups as one line of JSON")
    g.set_defaults(func=cmd_symmetries)


def cmd_regularity(args: argparse.Namespace) -> int:
    """Handler of ``tripoly regularity``."""
    from geometry.regularity import regularity
    from tripoly.cli import config_from_args, print_json

    A = config_from_args(args)
    A.require_full_dimension("a triangulation")
    from tripoly.commands._limits import bounded

    T = triangulation_from_text(A, args.triangulation)
    r = bounded(lambda: regularity(T, check=True), args.max_seconds, "the regularity test")
    out: dict[str, Any] = {"regular": r.regular}
    if r.regular:
        out["heights"] = list(r.heights or ())
    else:
        out["farkas"] = [[list(s), x, y] for s, x, y in r.farkas or ()]
    out["guarantee"] = r.guarantee
    if args.certificate:
        from proofs.certificate import write_certificate
        from proofs.verify_regularity import regularity_certificate

        write_certificate(regularity_certificate(T, check=False), args.certificate)
    if args.json:
        print_json(out)
        return 0
    label = A.name or args.config
    if r.regular:
        print(f"regular triangulation of {label} ({len(T)} simplices), exact")
        print("heights: " + " ".join(str(h) for h in out["heights"]))
    else:
        print(f"NOT regular: triangulation of {label} ({len(T)} simplices), exact")
        print(f"Farkas certificate: {len(out['farkas'])} folding inequalities (simplex, point, multiplier):")
        for s, x, y in out["farkas"]:
            print(f"  {s} beyond point {x}: {y}")
    if args.certificate:
        print(f"certificate written to {args.certificate}")
    return 0


def cmd_flips(args: argparse.Namespace) -> int:
    """Handler of ``tripoly flips``."""
    from geometry.flips import flip_graph
    from tripoly.cli import config_from_args, print_json, progress_for, require_holdable
    from tripoly.commands._limits import bounded

    A = config_from_args(args)
    A.require_full_dimension("a triangulation")

    def work() -> dict[str, int]:
        import networkx as nx

        require_holdable(A, "tripoly flips", args.fine)
        with progress_for(args, desc="flips") as bar:
            G = flip_graph(A, fine=args.fine, regular=args.regular, progress=bar)
        return {
            "triangulations": G.number_of_nodes(),
            "flips": G.number_of_edges(),
            "components": nx.number_connected_components(G) if G.number_of_nodes() else 0,
        }

    out = bounded(work, args.max_seconds, "the flip graph")
    if args.json:
        print_json(out)
        return 0
    kind = ("fine " if args.fine else "") + ("regular " if args.regular else "")
    print(f"{A.name or args.config}: {A.n} points in R^{A.d}")
    print(
        f"{out['triangulations']} {kind}triangulations, {out['flips']} flips, {out['components']} connected component(s)"
    )
    return 0


def parse_order(text: str | None) -> list[int] | None:
    """``"3,0,1"`` -> ``[3, 0, 1]`` (``None`` stays ``None``); bad entries exit 2."""
    if text is None:
        return None
    try:
        return [int(x) for x in text.replace(" ", "").split(",") if x]
    except ValueError:
        raise InvalidConfiguration(
            f"--order: {text!r} is not a comma-separated list of point indices"
        ) from None


def cmd_triangulate(args: argparse.Namespace) -> int:
    """Handler of ``tripoly triangulate``."""
    from geometry.regularity import full_order, placing, pulling
    from tripoly.cli import config_from_args, print_json

    A = config_from_args(args)
    A.require_full_dimension("a triangulation")
    order = full_order(A, parse_order(args.order))
    method = "placing" if args.placing else "pulling"
    T = placing(A, order) if args.placing else pulling(A, order)
    simplices = T.sorted_simplices()
    out: dict[str, Any] = {"method": method, "order": order, "simplices": simplices}
    if args.json:
        print_json(out)
        return 0
    print(f"{method} triangulation of {A.name or args.config} for the order {','.join(map(str, order))}:")
    print(f"{len(T)} simplices: " + " ".join("[" + ",".join(map(str, s)) + "]" for s in simplices))
    return 0


def cmd_symmetries(args: argparse.Namespace) -> int:
    """Handler of ``tripoly symmetries``."""
    from geometry.symmetry import affine_symmetries, order_type_symmetries
    from tripoly.cli import config_from_args, print_json

    A = config_from_args(args)
    groups = {"affine": affine_symmetries(A), "order_type": order_type_symmetries(A) if A.d == 2 else None}
    out: dict[str, Any] = {
        k: None if G is None else {"order": G.order, "generators": [list(p) for p in G.generators]}
        for k, G in groups.items()
    }
    if args.json:
        print_json(out)
        return 0
    print(f"{A.name or args.config}: {A.n} points in R^{A.d}")
    for k, G in groups.items():
        if G is None:
            continue
        what = "affine symmetries" if k == "affine" else "order-type symmetries"
        print(f"{what}: group of order {G.order}, {len(G.generators)} generators")
        for p in G.generators:
            print("  " + " ".join(str(i) for i in p))
    return 0
