"""cdd, lrs and Normaliz side by side on the same systems (issue 11, item 3).

Every instance is enumerated once per engine (vertices of an H-polytope, facets of a
V-polytope), each in a forked child process killed after ``--limit`` seconds (the machinery
of ``bench_lrs.py``: wall time, CPU time including the lrs / Normaliz process, and a SHA-256
of the canonical answer).  The script checks that every pair of engines that finished gives
*identical* canonical answers and prints the times and the ratios ``lrs / cdd`` and
``normaliz / cdd`` (< 1: faster than cdd; for a cdd time-out, ``<`` the limit's ratio).
Normaliz runs with one thread (``threads=1``, the tripoly default).

Run ``.venv/bin/python benchmarks/bench_engines.py [--limit S] [--only SUBSTRING]
[--engines cdd,lrs,normaliz] [--json FILE]``.  Results: docs/performance.md, section
"cdd, lrs and Normaliz".
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_cdd import cross_polytope, cube, fractional_stable_set
from bench_lrs import _cli, random_planar, timed

from polytopes.polytope import Polytope

ENGINES = ("cdd", "lrs", "normaliz")


def instances() -> list[tuple[str, Callable[[], Polytope]]]:
    """(name, builder): the issue's table first, then smaller and V-side instances."""
    from geometry.named import grid
    from polytopes.builders import P0, P2, universal

    clique_odd = ("clique", "odd-cycle")
    every = ("clique", "odd-cycle", "convex-polygon")
    return [
        ("P_rel convex:7 + clique + odd-cycle", lambda: _cli("P_rel", "convex:7", clique_odd)),
        ("P_rel convex:7 + all three cut families", lambda: _cli("P_rel", "convex:7", every)),
        ("P2 grid 3x3", lambda: P2(grid(3, 3))),
        ("P_rel convex:7", lambda: _cli("P_rel", "convex:7")),
        ("P_rel random7-0", lambda: _cli("P_rel", "random:7:seed=0")),
        ("P_rel convex:6 + clique + odd-cycle", lambda: _cli("P_rel", "convex:6", clique_odd)),
        ("P_rel convex:6 + all three cut families", lambda: _cli("P_rel", "convex:6", every)),
        ("P2 pentagon-center", lambda: _cli("P2", "pentagon-center")),
        ("P2 random8-0", lambda: P2(random_planar(8, 0))),
        ("P2 fine grid 3x3", lambda: P2(grid(3, 3), fine=True)),
        ("P0 random5-0", lambda: P0(random_planar(5, 0))),
        ("P0 convex:5", lambda: _cli("P0", "convex:5")),
        ("stable set G(14,0.4)", lambda: fractional_stable_set(14)),
        ("cube-10", lambda: cube(10)),
        ("cross-polytope-9", lambda: cross_polytope(9)),
        ("facets P_ind convex:6 (V)", lambda: _cli("P_ind", "convex:6")),
        ("facets P_ind convex:7 (V)", lambda: _cli("P_ind", "convex:7")),
        ("facets universal grid 3x3 (V)", lambda: universal(grid(3, 3))),
    ]


def _fmt(r: dict[str, Any]) -> str:
    if r.get("timeout"):
        return "dnf"
    if "error" in r:
        return "error"
    return f"{r['wall_s']:.3g} s ({r['cpu_s']:.3g})"


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--limit", type=float, default=180.0, help="seconds per enumeration")
    ap.add_argument("--only", default="", help="run instances whose name contains this")
    ap.add_argument("--engines", default=",".join(ENGINES), help="comma-separated engines")
    ap.add_argument("--json", default="", help="append results as JSON lines to this file")
    args = ap.parse_args(argv)
    engines = [e for e in args.engines.split(",") if e]
    print(f"load average {os.getloadavg()[0]:.1f}; limit {args.limit:g} s; wall (CPU) per engine")
    for name, build in instances():
        if args.only and args.only not in name:
            continue
        row: dict[str, Any] = {"name": name, "limit_s": args.limit, "load": os.getloadavg()[0]}
        for e in engines:
            row[e] = timed(build, e, args.limit)
        done = [e for e in engines if not row[e].get("timeout")]
        digests = {row[e]["digest"] for e in done}
        if len(digests) > 1:
            raise AssertionError(f"{name}: the engines disagree: {[(e, row[e]['digest'][:8]) for e in done]}")
        info = row[done[0]] if done else {}
        ref = row.get("cdd", {})
        for e in engines:
            if e == "cdd" or e not in done:
                continue
            if "cdd" in done:
                row[f"{e}/cdd"] = row[e]["wall_s"] / ref["wall_s"]
            elif ref.get("timeout"):
                row[f"{e}/cdd<"] = row[e]["wall_s"] / args.limit
        size = f"{info.get('rows', '?')} x {info.get('dim', '?')} -> {info.get('count', '?')} {info.get('side', '')}"
        ratios = "  ".join(
            f"{k}={v:.3g}" for k, v in row.items() if k.endswith("/cdd") or k.endswith("/cdd<")
        )
        cells = "  ".join(f"{e}: {_fmt(row[e])}" for e in engines)
        print(f"{name:42s} {size:32s} {cells}  {ratios}", flush=True)
        if args.json:
            with open(args.json, "a") as fh:
                fh.write(json.dumps(row) + "\n")


if __name__ == "__main__":
    main()
