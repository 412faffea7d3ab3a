"""``tripoly search``: counterexample search, ``search gap`` and ``search show``."""

from __future__ import annotations

import argparse
import json
import os
from typing import Any

from geometry.errors import InvalidConfiguration


def register(sub: Any) -> None:
    """Add ``search`` to the ``tripoly`` parser."""
    p = sub.add_parser(
        "search",
        help="search random configurations for counterexamples (resumable, SQLite store)",
        description="tripoly search CLAIM [options] | tripoly search gap [options] | tripoly search show FILE.sqlite",
    )
    p.add_argument(
        "claim", nargs="?", default=None, help="a claim name (see --list), module:function, 'gap' or 'show'"
    )
    p.add_argument("file", nargs="?", help="for 'show': the store to list")
    p.add_argument("--points", type=int, default=6)
    p.add_argument("--dimension", type=int, default=2)
    p.add_argument(
        "--generator", default="uniform", help="uniform|circle|circle-center|ellipse|convex|grid-perturbed"
    )
    p.add_argument("--trials", type=int, default=100)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--store", default=None, help="SQLite file (default: ./tripoly-search.sqlite)")
    p.add_argument(
        "--workers", type=int, default=None, help="processes (default: the machine's cores; 1 = in-process)"
    )
    p.add_argument("--scheduler", default=None, help="address of a running Dask scheduler, tcp://HOST:PORT")
    p.add_argument("--no-shrink", action="store_true", help="store counterexamples without shrinking")
    p.add_argument("--shrink-seconds", type=float, default=30.0)
    p.add_argument("--k", type=int, default=13, help="for 'gap': polygon size of the k-gon+center start")
    p.add_argument("--steps", type=int, default=200, help="for 'gap': local search steps")
    p.add_argument("--list", action="store_true", help="list the built-in claims")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=cmd_search)


def cmd_search(args: argparse.Namespace) -> int:
    from tripoly.cli import UsageError, print_json
    from tripoly.search.claims import claims, get_claim

    if args.list:
        if args.json:
            print_json(
                [
                    {"claim": name, "id": c.claim_id, "description": " ".join(c.description.split())}
                    for name, c in sorted(claims().items())
                ]
            )
            return 0
        for name, c in sorted(claims().items()):
            print(
                f"{name:32s} {c.claim_id or '':16s} {c.description.strip().splitlines()[0] if c.description else ''}"
            )
        return 0
    if args.claim is None:
        raise UsageError("a claim is required (tripoly search --list shows them)")
    store = args.store or os.path.join(os.getcwd(), "tripoly-search.sqlite")
    if args.claim == "show":
        return cmd_show(args.file or store, args.json)
    if args.claim == "gap":
        from tripoly.search.gap import gap_search

        res = gap_search(
            k=args.k, steps=args.steps, seed=args.seed, store=store, progress=None if not args.json else False
        )
        print(json.dumps(res, indent=1) if args.json else _fmt_gap(res))
        return 0
    if args.trials < 0 or args.points < 1 or args.dimension < 1:
        raise InvalidConfiguration("--trials, --points and --dimension must be positive")
    if args.workers is not None and args.workers < 1:
        raise InvalidConfiguration("--workers must be at least 1")
    from tripoly.search.engine import SearchParams, search

    claim = get_claim(args.claim)
    params = SearchParams(
        args.claim,
        args.points,
        args.dimension,
        args.generator,
        args.seed,
        not args.no_shrink,
        args.shrink_seconds,
    )
    from geometry.generators import GENERATORS

    if args.generator not in GENERATORS:
        raise InvalidConfiguration(
            f"unknown generator {args.generator!r}; choose one of {', '.join(GENERATORS)}"
        )
    rep = search(
        params,
        args.trials,
        store,
        workers=args.workers,
        scheduler=args.scheduler,
        claim=claim if ":" in args.claim else None,
        progress=None if not args.json else False,
    )
    if args.json:
        print(json.dumps(rep.to_json(), indent=1))
    else:
        print(
            f"{params.claim}: {rep.trials} trials in the store ({rep.new_trials} new), {rep.counterexamples} counterexample(s), {rep.seconds:.1f} s"
        )
        print("outcomes: " + ", ".join(f"{k} {v}" for k, v in sorted(rep.outcomes.items())))
        if rep.smallest:
            print(
                f"smallest counterexample (trial {rep.smallest['trial']}, {len(rep.smallest['points'])} points): {rep.smallest['points']}"
            )
    return 0


def cmd_show(path: str, as_json: bool) -> int:
    from tripoly.search.store import Store

    if not os.path.exists(path):
        raise InvalidConfiguration(f"no store at {path}")
    with Store(path) as st:
        runs = []
        for r in st.runs():
            s = st.summary(r["key"])
            cex = st.counterexamples(r["key"])
            runs.append(
                {**r, **s, "smallest": (cex[0]["shrunk_points"] or cex[0]["points"]) if cex else None}
            )
    if as_json:
        print(json.dumps(runs, indent=1))
        return 0
    for r in runs:
        p = r["params"]
        print(
            f"{r['key']}  {r['claim']:24s} n={p.get('points')} d={p.get('dimension')} {p.get('generator')} seed={p.get('seed')}: "
            f"{r['trials']} trials, {r['counterexamples']} counterexamples"
        )
        if r["smallest"]:
            print(f"    smallest: {r['smallest']}")
    return 0


def _fmt_gap(res: dict[str, Any]) -> str:
    return (
        f"best ratio {res['ratio']:.6f} (MWT {res['mwt']:.9f} / LP {res['lp']:.9f}) on {res['n']} points "
        f"after {res['steps']} steps, {res['seconds']:.1f} s; "
        + (
            "ratio proven (LP certified exactly, MWT " + res["mwt_guarantee"] + ")"
            if res.get("ratio_proven")
            else f"ratio NOT proven (LP certified: {res.get('lp_certified')}, MWT guarantee: {res.get('mwt_guarantee')})"
        )
    )
