"""Benchmark: counting and listing all / fine triangulations, tripoly against TOPCOM.

Run ``.venv/bin/python benchmarks/bench_triangulations.py [--repeat K]``.  For each
configuration the script times, cold (every cache of tripoly cleared before each run;
TOPCOM's time is the wall time of the subprocess, start-up included), the best of
``K`` runs of

- counting: ``count_triangulations(A)`` vs ``topcom-points2nalltriangs``, and the fine
  variants vs ``topcom-points2nallfinetriangs``;
- listing: ``list(triangulations(A))`` (``Triangulation`` objects) vs
  ``topcom-points2alltriangs`` (which prints every triangulation),

checks that the numbers agree, and prints the ratio tripoly / TOPCOM (goal: <= 3).
"""

from __future__ import annotations

import argparse
import gc
import random
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from topcom import available, count, run  # tests/topcom.py

import geometry.circuits
import geometry.empty
import geometry.enumeration
import geometry.hull
import geometry.simplices
from geometry.configuration import PointConfiguration
from geometry.enumeration import count_triangulations, triangulations


def configurations() -> list[tuple[str, PointConfiguration]]:
    rng = random.Random(1)
    planar12 = PointConfiguration([[rng.randint(0, 1000), rng.randint(0, 1000)] for _ in range(12)])
    rng = random.Random(1)
    spatial10 = PointConfiguration([[rng.randint(0, 1000) for _ in range(3)] for _ in range(10)])
    grid34 = PointConfiguration([[x, y] for x in range(3) for y in range(4)])
    grid44 = PointConfiguration([[x, y] for x in range(4) for y in range(4)])
    grid223 = PointConfiguration([[x, y, z] for x in range(3) for y in range(2) for z in range(2)])
    return [
        ("12 random planar points", planar12),
        ("3x4 grid", grid34),
        ("10 random points in R^3", spatial10),
        ("3x2x2 grid (R^3)", grid223),
        ("4x4 grid (count only)", grid44),
    ]


def clear_caches() -> None:
    """Forget every per-configuration cache of tripoly (lru caches in the geometry modules)."""
    for module in (
        geometry.circuits,
        geometry.empty,
        geometry.enumeration,
        geometry.hull,
        geometry.simplices,
    ):
        for obj in vars(module).values():
            clear = getattr(obj, "cache_clear", None)
            if callable(clear):
                clear()


def fresh(A: PointConfiguration) -> PointConfiguration:
    """An equal configuration without its cached properties."""
    return PointConfiguration(A.points, name=A.name)


def best(f: Callable[[], Any], repeat: int) -> tuple[float, Any]:
    times, value = [], None
    for _ in range(repeat):
        clear_caches()
        gc.collect()
        t0 = time.perf_counter()
        value = f()
        times.append(time.perf_counter() - t0)
    return min(times), value


def topcom_best(program: str, A: PointConfiguration, repeat: int, listing: bool = False) -> tuple[float, int]:
    times, value = [], 0
    for _ in range(repeat):
        if listing:
            out, t = run(program, A)
            value = sum(1 for line in out.splitlines() if ":=" in line)
        else:
            t0 = time.perf_counter()
            value = count(program, A)
            t = time.perf_counter() - t0
        times.append(t)
    return min(times), value


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--repeat", type=int, default=3, help="runs per measurement (best is kept)")
    args = parser.parse_args()
    if not available():
        raise SystemExit("TOPCOM (topcom-points2nalltriangs) is not installed")
    rows = []
    for name, A in configurations():
        tasks = [
            (
                "count all",
                lambda A=A: count_triangulations(fresh(A)),
                "topcom-points2nalltriangs",
                False,
            ),
            (
                "count fine",
                lambda A=A: count_triangulations(fresh(A), fine=True),
                "topcom-points2nallfinetriangs",
                False,
            ),
        ]
        if "count only" not in name:
            tasks.append(
                (
                    "list all",
                    lambda A=A: len(list(triangulations(fresh(A)))),
                    "topcom-points2alltriangs",
                    True,
                )
            )
        for task, ours, program, listing in tasks:
            t_ours, n_ours = best(ours, args.repeat)
            t_theirs, n_theirs = topcom_best(program, A, args.repeat, listing)
            if n_ours != n_theirs:
                raise SystemExit(f"{name}, {task}: tripoly {n_ours} != TOPCOM {n_theirs}")
            rows.append((name, task, n_ours, t_ours, t_theirs))
            print(
                f"{name:26s} {task:10s} {n_ours:>9d}   tripoly {t_ours:7.3f} s   "
                f"TOPCOM {t_theirs:7.3f} s   ratio {t_ours / t_theirs:5.2f}",
                flush=True,
            )
    worst = max(r[3] / r[4] for r in rows)
    print(f"\nworst ratio tripoly / TOPCOM: {worst:.2f} (goal <= 3)")


if __name__ == "__main__":
    main()
