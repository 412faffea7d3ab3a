"""``tripoly search``: counterexample search, ``search gap`` and ``search show``."""

from __future__ import annotations

import argparse
import os
from typing import Any

from geometry.errors import InvalidConfiguration
from tripoly.commands._limits import bounded

DESCRIPTION = """\
Search random configurations for counterexamples to a claim.  Trial i of seed S draws a
reproducible configuration; every finished trial is committed to an SQLite store, so the
same command resumes a search.  A counterexample is shrunk (points deleted, coordinates
simplified) while it still fails, inside the scope: the properties the generator guarantees
(e.g. convex position, points on the circle) and those the claim assumes (e.g. general
position) are kept unless --allow-degenerate.  The shrunk configuration is re-checked, its
certificate by the independent verifier, before it is stored.

  tripoly search CLAIM [options]         CLAIM: a name of --list, path/to/file.py:function
                                         or module:function (importable from the working
                                         directory); function(A) returns True (holds),
                                         False (counterexample), None (skipped) or an
                                         Outcome (see docs/search.md)
  tripoly search --list                  the built-in claims
  tripoly search show [FILE.sqlite]      the runs of a store
  tripoly search gap [--k K,K2 --families F,F2 --m M,M2 --perturb EPS --restarts R
                     --steps N --grid G --workers W --certificate FILE --record FILE]
                                         large integrality gaps MWT / LP (YY §5):
                                         annealing chains, each best instance certified

exit codes: 0 done (counterexamples are reported, not an error); 2 bad input;
3 --max-seconds reached (finished trials stay in the store: rerun to resume)"""


def register(sub: Any) -> None:
    """Add ``search`` to the ``tripoly`` parser."""
    from tripoly.cli import add_limit_argument
    from tripoly.timelimit import add_max_seconds_argument

    p = sub.add_parser(
        "search",
        help="search random configurations for counterexamples (resumable, SQLite store)",
        description=DESCRIPTION,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument(
        "claim",
        nargs="?",
        default=None,
        help="a claim name (see --list), path/to/file.py:function, module:function, 'gap' or 'show'",
    )
    p.add_argument("file", nargs="?", help="for 'show': the store to list")
    p.add_argument("--points", type=int, default=6, help="points per configuration (default 6)")
    p.add_argument("--dimension", type=int, default=2, help="dimension (default 2)")
    p.add_argument(
        "--generator",
        default="uniform",
        help="uniform|circle|circle-center|ellipse|convex|grid-perturbed (default uniform)",
    )
    p.add_argument("--trials", type=int, default=100, help="number of trials (default 100)")
    p.add_argument("--seed", type=int, default=0, help="seed of the search (default 0)")
    p.add_argument("--store", default=None, help="SQLite file (default: ./tripoly-search.sqlite)")
    p.add_argument(
        "--workers",
        type=int,
        default=1,
        help="default 1: trials run one after the other in this process; K > 1 starts a local "
        f"Dask cluster of K processes (the machine has {os.cpu_count() or 1} cores)",
    )
    p.add_argument("--scheduler", default=None, help="address of a running Dask scheduler, tcp://HOST:PORT")
    p.add_argument("--no-shrink", action="store_true", help="store counterexamples without shrinking")
    p.add_argument(
        "--shrink-seconds", type=float, default=30.0, help="time budget of one shrink (default 30)"
    )
    p.add_argument(
        "--allow-degenerate",
        action="store_true",
        help="let shrinking leave the scope (general position, convex position, points on the "
        "circle/ellipse ...); the stored info then lists the properties lost under 'degenerate'",
    )
    p.add_argument("--k", default="17", help="for 'gap': polygon sizes, K or K1,K2,... (default 17)")
    p.add_argument(
        "--families",
        default="polygon",
        help="for 'gap': start families polygon,offset,random,inner,centers,ellipse,twin,nudged,pair "
        "(default polygon)",
    )
    p.add_argument(
        "--m",
        default="1",
        help="for 'gap': inner polygon sizes (inner) or numbers of interior points (centers), "
        "M or M1,M2,... (default 1)",
    )
    p.add_argument(
        "--perturb",
        type=float,
        default=0.0,
        help="for 'gap': move every start point by up to EPS * GRID per coordinate (default 0)",
    )
    p.add_argument("--restarts", type=int, default=1, help="for 'gap': chains per family and k (default 1)")
    p.add_argument("--steps", type=int, default=60, help="for 'gap': annealing steps per chain (default 60)")
    p.add_argument("--grid", type=int, default=1000, help="for 'gap': coordinates X/GRID (default 1000)")
    p.add_argument("--certificate", default=None, help="for 'gap': write the best record's certificate here")
    p.add_argument(
        "--record", default=None, help="for 'gap': write the best instance as a configuration file"
    )
    p.add_argument("--list", action="store_true", help="list the built-in claims")
    add_limit_argument(p)
    add_max_seconds_argument(p)
    p.add_argument("--json", action="store_true", help="print the report as one line of JSON")
    p.set_defaults(func=cmd_search)


def _list_claims(as_json: bool) -> int:
    import textwrap

    from tripoly.cli import print_json
    from tripoly.search.claims import claims

    rows: list[dict[str, Any]] = [
        {
            "claim": name,
            "id": c.claim_id,
            "assumes": list(c.assumes),
            "description": " ".join(c.description.split()),
        }
        for name, c in sorted(claims().items())
    ]
    if as_json:
        print_json(rows)
        return 0
    for r in rows:
        head = r["claim"] + (f"  ({r['id']})" if r["id"] else "")
        if r["assumes"]:
            head += "  assumes " + ", ".join(r["assumes"])
        print(head)
        if r["description"]:
            print(textwrap.fill(r["description"], width=92, initial_indent="    ", subsequent_indent="    "))
    return 0


def cmd_search(args: argparse.Namespace) -> int:
    from tripoly.cli import UsageError, print_json
    from tripoly.search.claims import get_claim

    if args.list:
        return _list_claims(args.json)
    if args.claim is None:
        raise UsageError("a claim is required (tripoly search --list shows them)")
    store = args.store or os.path.join(os.getcwd(), "tripoly-search.sqlite")
    if args.claim == "show":
        return cmd_show(args.file or store, args.json, args.limit)
    if args.claim == "gap":
        from tripoly.search.gap import gap_search

        try:
            ks = [int(v) for v in args.k.split(",")]
        except ValueError:
            raise InvalidConfiguration(f"--k: a list of integers, not {args.k!r}") from None
        try:
            ms = [int(v) for v in args.m.split(",")]
        except ValueError:
            raise InvalidConfiguration(f"--m: a list of integers, not {args.m!r}") from None
        families = [f.strip() for f in args.families.split(",") if f.strip()]

        def gap_work(max_seconds: float | None = None) -> dict[str, Any]:
            return gap_search(
                ks=ks,
                families=families,
                restarts=args.restarts,
                steps=args.steps,
                grid=args.grid,
                seed=args.seed,
                store=store,
                ms=ms,
                perturb=args.perturb,
                workers=args.workers,
                progress=None if not args.json else False,
                max_seconds=max_seconds,
            )

        hint = "finished chains are in the store: rerun to resume"
        if args.workers > 1:
            # Dask workers cannot start inside the time-limit child process: the driver watches the clock
            from tripoly.timelimit import TimeLimitReached

            if args.max_seconds is not None and not args.max_seconds > 0:
                raise UsageError(f"--max-seconds must be positive, not {args.max_seconds:g}")
            try:
                res = gap_work(args.max_seconds)
            except TimeLimitReached as e:
                msg = f"search gap did not finish in {e.seconds:g} s (--max-seconds); {hint}"
                raise TimeLimitReached(msg, e.seconds) from None
        else:
            res = bounded(gap_work, args.max_seconds, "search gap", hint)
        best = res["best"]
        if best is not None and args.certificate and best["certificate"]:
            from proofs.certificate import write_certificate

            write_certificate(best["certificate"], args.certificate)
        if best is not None and args.record:
            import json

            with open(args.record, "w") as fh:
                json.dump({"name": best["chain"], "points": best["points"]}, fh)
                fh.write("\n")
        if args.json:
            if best is not None:
                best = {k: v for k, v in best.items() if k != "certificate"}
            print_json({**res, "best": best})
        else:
            print(_fmt_gap(res))
        return 0
    if args.max_seconds is not None and not args.max_seconds > 0:
        raise UsageError(f"--max-seconds must be positive, not {args.max_seconds:g}")
    if args.trials < 0 or args.points < 1 or args.dimension < 1:
        raise InvalidConfiguration("--trials, --points and --dimension must be positive")
    if args.workers < 1:
        raise InvalidConfiguration("--workers must be at least 1")
    from geometry.generators import GENERATORS
    from tripoly.search.engine import SearchParams, search

    if args.generator not in GENERATORS:
        raise InvalidConfiguration(
            f"unknown generator {args.generator!r}; choose one of {', '.join(GENERATORS)}"
        )
    claim = get_claim(args.claim)
    params = SearchParams(
        args.claim,
        points=args.points,
        dimension=args.dimension,
        generator=args.generator,
        seed=args.seed,
        shrink=not args.no_shrink,
        shrink_seconds=args.shrink_seconds,
        trials=args.trials,
        store=store,
        workers=args.workers,
        scheduler=args.scheduler,
        allow_degenerate=args.allow_degenerate,
    )

    hint = "finished trials are in the store: rerun to resume"
    custom = claim if ":" in args.claim else None
    quiet = None if not args.json else False
    if args.workers > 1 or args.scheduler:
        # Dask workers cannot start inside the time-limit child process: the driver watches the clock
        from tripoly.timelimit import TimeLimitReached

        try:
            rep = search(params, claim=custom, progress=quiet, max_seconds=args.max_seconds)
        except TimeLimitReached as e:
            msg = f"search {args.claim} did not finish in {e.seconds:g} s (--max-seconds); {hint}"
            raise TimeLimitReached(msg, e.seconds) from None
    else:
        rep = bounded(
            lambda: search(params, claim=custom, progress=quiet),
            args.max_seconds,
            f"search {args.claim}",
            hint,
        )
    if args.json:
        print_json(rep.to_json())
        return 0
    _print_report(rep, args.limit)
    return 0


def _print_report(rep: Any, limit: int) -> None:
    from tripoly.cli import print_items

    print(
        f"{rep.params.claim}: {rep.trials} trials in the store ({rep.new_trials} new), "
        f"{rep.counterexamples} counterexample(s), {rep.seconds:.1f} s"
    )
    print("outcomes: " + ", ".join(f"{k} {v}" for k, v in sorted(rep.outcomes.items())))
    for title, reasons in (("skipped", rep.skipped), ("errors", rep.errors)):
        if reasons:
            print(f"{title}:")
            print_items([f"  {v:>5}  {k}" for k, v in reasons.items()], limit, "reasons")
    sm = rep.smallest
    if sm:
        n0 = len(sm["original_points"])
        print(
            f"smallest counterexample: trial {sm['trial']}, {len(sm['points'])} points"
            + (f" (shrunk from {n0})" if n0 != len(sm["points"]) else "")
        )
        print_items(["  (" + ", ".join(p) + ")" for p in sm["points"]], limit, "points")
        check = sm["info"].get("certificate_check")
        if check:
            print(f"certificate: {check}")
        print("(--json gives the certificate and the info of both configurations)")


def cmd_show(path: str, as_json: bool, limit: int | None = None) -> int:
    from tripoly.cli import print_items, print_json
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
        print_json(runs)
        return 0
    lines = []
    for r in runs:
        p = r["params"]
        line = (
            f"{r['key']}  {r['claim']:24s} n={p.get('points')} d={p.get('dimension')} {p.get('generator')} "
            f"seed={p.get('seed')}: {r['trials']} trials, {r['counterexamples']} counterexamples"
        )
        if r["smallest"]:
            line += "\n    smallest: " + " ".join("(" + ", ".join(q) + ")" for q in r["smallest"])
        lines.append(line)
    print_items(lines, limit, "runs")
    return 0


def _fmt_gap(res: dict[str, Any]) -> str:
    b = res["best"]
    head = f"{res['chains']} chains ({res['new']} new) in {res['seconds']:.1f} s"
    if b is None:
        return head + "; no chain finished"
    cert = (
        f"certified MWT / LP >= {b['ratio_lower']:.9f} (tripoly verify accepts the certificate)"
        if b["certified"]
        else "NOT certified (the LP basis could not be certified exactly)"
    )
    return f"{head}; best {b['chain']}: ratio {b['ratio']:.6f} on {len(b['points'])} points, {cert}"
