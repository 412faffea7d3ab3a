"""Search throughput: speed-up with 2 Dask workers against 1, and trials per second per claim.

Run: ``python benchmarks/bench_search.py [--trials N]``.  Goal: >= 1.7x with 2 workers on
this 2-core machine for a CPU-bound claim.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from tripoly.search.engine import SearchParams, search


def timed(params: SearchParams, trials: int, workers: int) -> float:
    with tempfile.TemporaryDirectory() as d:
        t0 = time.perf_counter()
        search(params, trials, str(Path(d) / "b.sqlite"), workers=workers, progress=False)
        return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--trials", type=int, default=60)
    args = ap.parse_args()
    p = SearchParams("p2-integral", 8, 2, "uniform", 42, shrink=False)
    t1 = timed(p, args.trials, 1)
    t2 = timed(p, args.trials, 2)
    print(
        f"p2-integral n=8, {args.trials} trials: 1 worker {t1:.2f} s, 2 workers (LocalCluster) {t2:.2f} s, "
        f"speed-up {t1 / t2:.2f}x (goal >= 1.7x)"
    )
    print("\ntrials per second (1 worker, in-process):")
    for claim, n, d in [("p2-integral", 6, 2), ("p2-fine-integral", 7, 2), ("p0-equals-p1", 6, 2),
                        ("p2-strictly-in-p0", 6, 2), ("conjecture-1", 7, 2), ("lp-integral-mwt", 20, 2),
                        ("heuristics-imply-lp-integral", 40, 2), ("edge-cuts-integral", 8, 2)]:  # fmt: skip
        try:
            q = SearchParams(claim, n, d, "uniform", 1, shrink=False)
            k = 10
            t = timed(q, k, 1)
            print(f"  {claim:30s} n={n:3d}: {k / t:8.2f} trials/s")
        except Exception as e:  # a claim whose module is missing
            print(f"  {claim:30s} unavailable: {e}")


if __name__ == "__main__":
    main()
