"""cdd (double description, in process) against lrs (reverse search, subprocess) on the papers'
polytopes, side by side, each run under a time limit.

For every instance a fresh :class:`~polytopes.polytope.Polytope` is enumerated once with
``backend="cdd"`` and once with ``backend="lrs"`` (vertices of an H-polytope, facets of a
V-polytope), each in a forked child process that is killed after ``--limit`` seconds.  A
child reports its wall time, its CPU time (its own ``process_time`` plus the CPU time of
its children, i.e. of the lrs process) and a SHA-256 of the canonical answer; the script
checks that both backends return identical vertex (or facet) tuples.  ``ratio`` is
lrs / cdd wall time (< 1: lrs is faster).

Run ``.venv/bin/python benchmarks/bench_lrs.py [--limit S] [--only SUBSTRING] [--json FILE]``.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import multiprocessing as mp
import os
import random
import resource
import signal
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_cdd import cross_polytope, cube, fractional_stable_set

from geometry.configuration import PointConfiguration
from polytopes.polytope import Polytope


def random_planar(n: int, seed: int, bound: int = 1000) -> PointConfiguration:
    """n uniform random integer points in general position (as bench_polytopes)."""
    rng = random.Random(seed)
    while True:
        pts = {(rng.randint(0, bound), rng.randint(0, bound)) for _ in range(n)}
        if len(pts) < n:
            continue
        A = PointConfiguration(sorted(pts), name=f"random{n}-{seed}")
        if A.in_general_position:
            return A


def _cli(name: str, spec: str, cuts: tuple[str, ...] = (), fine: bool | None = None) -> Polytope:
    from tripoly.commands.polytope import build_polytope
    from tripoly.io import load_configuration

    return build_polytope(name, load_configuration(spec), fine, list(cuts))


def instances() -> list[tuple[str, Callable[[], Polytope]]]:
    """(name, builder) of every benchmark instance; builders run in the child process."""
    from geometry.named import grid
    from polytopes.builders import P0, P2, universal

    out: list[tuple[str, Callable[[], Polytope]]] = [
        ("P2 grid 3x3", lambda: P2(grid(3, 3))),
        ("P2 fine grid 3x3", lambda: P2(grid(3, 3), fine=True)),
    ]
    for seed in range(4):
        out.append((f"P2 random8-{seed}", lambda s=seed: P2(random_planar(8, s))))  # type: ignore[misc]
        out.append((f"P2 fine random8-{seed}", lambda s=seed: P2(random_planar(8, s), fine=True)))  # type: ignore[misc]
    out += [
        ("P2 pentagon-center", lambda: _cli("P2", "pentagon-center")),
        ("P0 convex:5", lambda: _cli("P0", "convex:5")),
        ("P0 random5-0", lambda: P0(random_planar(5, 0))),
        ("P0 convex:6", lambda: _cli("P0", "convex:6")),
        ("P0 pentagon-center", lambda: _cli("P0", "pentagon-center")),
        ("P_rel hexagon", lambda: _cli("P_rel", "convex:6")),
        ("P_rel hexagon clique+odd", lambda: _cli("P_rel", "convex:6", ("clique", "odd-cycle"))),
        (
            "P_rel hexagon all cuts",
            lambda: _cli("P_rel", "convex:6", ("clique", "odd-cycle", "convex-polygon")),
        ),
        ("P_rel heptagon", lambda: _cli("P_rel", "convex:7")),
        ("P_rel heptagon clique+odd", lambda: _cli("P_rel", "convex:7", ("clique", "odd-cycle"))),
        (
            "P_rel heptagon all cuts",
            lambda: _cli("P_rel", "convex:7", ("clique", "odd-cycle", "convex-polygon")),
        ),
        ("facets P_ind hexagon (V)", lambda: _cli("P_ind", "convex:6")),
        ("facets P_ind heptagon (V)", lambda: _cli("P_ind", "convex:7")),
        ("facets universal pentagon-center (V)", lambda: _cli("universal", "pentagon-center")),
        ("facets universal grid 3x3 (V)", lambda: universal(grid(3, 3))),
        ("cube-10", lambda: cube(10)),
        ("cross-polytope-9", lambda: cross_polytope(9)),
        ("fstab-G(12,0.4)", lambda: fractional_stable_set(12)),
        ("fstab-G(14,0.4)", lambda: fractional_stable_set(14)),
    ]
    return out


def extra_instances() -> list[tuple[str, Callable[[], Polytope]]]:
    """More of the kinds where lrs came out ahead in the main set (P0 of 5 points, fine P2
    of grids), to test whether the rule behind ``backend="auto"`` generalizes."""
    from geometry.named import grid, random_3d
    from polytopes.builders import P0, P2

    out: list[tuple[str, Callable[[], Polytope]]] = []
    for seed in range(1, 6):
        out.append((f"P0 random5-{seed}", lambda s=seed: P0(random_planar(5, s))))  # type: ignore[misc]
    for seed in range(3):
        out.append((f"P0 random3d-5-{seed}", lambda s=seed: P0(random_3d(5, seed=s))))  # type: ignore[misc]
        out.append((f"P2 fine random7-{seed}", lambda s=seed: P2(random_planar(7, s), fine=True)))  # type: ignore[misc]
    out += [
        ("P2 fine grid 2x4", lambda: P2(grid(2, 4), fine=True)),
        ("P2 fine grid 3x4", lambda: P2(grid(3, 4), fine=True)),
        ("P2 grid 2x3", lambda: P2(grid(2, 3))),
        ("P2 fine pentagon-center", lambda: _cli("P2", "pentagon-center", fine=True)),
        ("P_rel random7-0", lambda: _cli("P_rel", "random:7:seed=0")),
        ("P_rel convex:7 hull edges", lambda: _cli_hull("P_rel", "convex:7")),
    ]
    return out


def _cli_hull(name: str, spec: str) -> Polytope:
    from tripoly.commands.polytope import build_polytope
    from tripoly.io import load_configuration

    return build_polytope(name, load_configuration(spec), None, [], hull_edges=True)


def _child(build: Callable[[], Polytope], backend: str, conn: Any) -> None:
    os.setpgrp()  # lrs runs in this process group, so a timeout kills it too
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))  # unwinds: lrs's temp files go
    P = build()
    Q = P.with_backend(backend)
    side = "vertices" if P.given == "H" else "facets"
    t0, c0 = time.perf_counter(), time.process_time()
    answer = Q.vertices if side == "vertices" else Q.facets
    wall = time.perf_counter() - t0
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = time.process_time() - c0 + kids.ru_utime + kids.ru_stime
    digest = hashlib.sha256(repr([getattr(x, "coeffs", x) for x in answer]).encode()).hexdigest()
    extra = len(Q.rays) if side == "vertices" else len(Q.equations)
    conn.send(
        {
            "wall_s": wall,
            "cpu_s": cpu,
            "side": side,
            "count": len(answer) if side == "vertices" else len(Q.facet_inequalities),
            "extra": extra,
            "rows": len(P.constraints) if P.given == "H" else len(P._points or ()),
            "dim": P.ambient_dimension,
            "digest": digest,
        }
    )


def timed(build: Callable[[], Polytope], backend: str, limit: float) -> dict[str, Any]:
    """Run one enumeration in a forked child; ``{"timeout": True}`` after ``limit`` s."""
    ctx = mp.get_context("fork")
    recv, send = ctx.Pipe(duplex=False)
    proc = ctx.Process(target=_child, args=(build, backend, send))
    t0 = time.perf_counter()
    proc.start()
    assert proc.pid is not None  # set by start()
    send.close()
    got = recv.poll(limit)
    res: dict[str, Any] = recv.recv() if got else {"timeout": True, "wall_s": time.perf_counter() - t0}
    for sig in (signal.SIGTERM, signal.SIGKILL) if not got else ():
        if proc.is_alive():
            try:
                os.killpg(proc.pid, sig)
            except ProcessLookupError:
                proc.kill()
            proc.join(2.0)
    proc.join()
    return res


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--limit", type=float, default=180.0, help="seconds per enumeration")
    ap.add_argument("--only", default="", help="run instances whose name contains this")
    ap.add_argument("--json", default="", help="append results as JSON lines to this file")
    ap.add_argument("--extra", action="store_true", help="run extra_instances() instead")
    args = ap.parse_args(argv)
    for name, build in extra_instances() if args.extra else instances():
        if args.only and args.only not in name:
            continue
        row: dict[str, Any] = {"name": name, "limit_s": args.limit}
        for backend in ("cdd", "lrs"):
            row[backend] = timed(build, backend, args.limit)
        c, lr = row["cdd"], row["lrs"]
        if not c.get("timeout") and not lr.get("timeout"):
            if c["digest"] != lr["digest"]:
                raise AssertionError(f"{name}: cdd and lrs disagree")
            row["ratio"] = lr["wall_s"] / c["wall_s"]
        info = c if not c.get("timeout") else lr
        if "rows" not in info:  # both timed out: the sizes from a build in this process
            P = build()
            info = {
                "rows": len(P.constraints) if P.given == "H" else len(P._points or ()),
                "dim": P.ambient_dimension,
            }
            row["cdd"].update(info)
        size = (
            f"{info.get('rows', '?')}x{info.get('dim', '?')} {info.get('side', '')}={info.get('count', '?')}"
        )

        def fmt(r: dict[str, Any]) -> str:
            if r.get("timeout"):
                return f"did not finish in {args.limit:g} s"
            return f"{r['wall_s']:9.3f} s (cpu {r['cpu_s']:8.3f})"

        ratio = f"ratio {row['ratio']:7.2f}" if "ratio" in row else ""
        print(f"{name:38s} {size:26s} cdd {fmt(c)}  lrs {fmt(lr)}  {ratio}", flush=True)
        if args.json:
            with open(args.json, "a") as f:
                f.write(json.dumps(row) + "\n")


if __name__ == "__main__":
    main()
