"""Benchmark of :func:`geometry.empty.empty_simplices` against Tajima-Imai Tables 2 and 3.

For uniform random points (:func:`geometry.named.random_planar` in ``[0, 10^6)^2``,
:func:`geometry.named.random_3d` in ``[0, 10^5)^3``) it prints the number of empty
d-simplices next to the column count of Formulation 2 in Tajima-Imai §4.1 (Tables 2, 3;
their random instances differ from ours, so the counts are close, not equal), the time of
the fast exact algorithm, and -- on the smaller sizes -- the time of the brute-force
vectorized baseline (:func:`geometry.empty.empty_simplices_bruteforce`, every point against
every simplex) and the speed-up.  Both are exact and their outputs are compared.

Run as ``python benchmarks/bench_empty.py`` (``--quick`` for the small sizes only).
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable
from functools import partial

from geometry.configuration import PointConfiguration
from geometry.empty import _empty_cached, empty_simplices, empty_simplices_bruteforce
from geometry.named import random_3d, random_planar

TABLE2 = {10: 71, 20: 482, 30: 1220, 40: 2328, 80: 11209, 160: 47837, 240: 109998, 320: 197883}
TABLE3 = {10: 194, 20: 3771, 30: 19638, 40: 57735, 50: 139982}


def _timed(f: Callable[[], tuple[tuple[int, ...], ...]], repeat: int) -> tuple[float, int]:
    best, size = float("inf"), 0
    for _ in range(repeat):
        _empty_cached.cache_clear()
        start = time.perf_counter()
        size = len(f())
        best = min(best, time.perf_counter() - start)
    return best, size


def run(
    title: str,
    sizes: list[int],
    table: dict[int, int],
    make: Callable[[int], PointConfiguration],
    baseline_max: int,
    repeat: int,
) -> None:
    print(title)
    head = f"{'n':>5} {'empty':>9} {'TI table':>9} {'ratio':>6} {'fast (s)':>9}"
    print(f"{head} {'brute (s)':>10} {'speed-up':>9}")
    for n in sizes:
        A = make(n)
        t_fast, count = _timed(partial(empty_simplices, A), repeat)
        ref = table.get(n)
        ratio = f"{count / ref:6.2f}" if ref else f"{'':6}"
        if n <= baseline_max:
            t_brute, _ = _timed(partial(empty_simplices_bruteforce, A), 1)
            if empty_simplices_bruteforce(A) != empty_simplices(A):
                raise SystemExit(f"MISMATCH between the fast and the brute-force algorithm, n = {n}")
            brute, speed = f"{t_brute:10.3f}", f"{t_brute / max(t_fast, 1e-9):8.1f}x"
        else:
            brute, speed = f"{'-':>10}", f"{'-':>9}"
        print(f"{n:>5} {count:>9} {ref or '-':>9} {ratio} {t_fast:9.3f} {brute} {speed}")
    print()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="small sizes only")
    parser.add_argument("--repeat", type=int, default=3, help="timing repetitions (best is shown)")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    planar = [10, 20, 40, 80] if args.quick else [10, 20, 40, 80, 160, 240, 320]
    spatial = [10, 20, 30] if args.quick else [10, 20, 30, 40, 50]
    run(
        "2D: empty triangles of uniform random points (Tajima-Imai Table 2, columns)",
        planar,
        TABLE2,
        lambda n: random_planar(n, seed=args.seed),
        baseline_max=80,
        repeat=args.repeat,
    )
    run(
        "3D: empty tetrahedra of uniform random points (Tajima-Imai Table 3, columns)",
        spatial,
        TABLE3,
        lambda n: random_3d(n, seed=args.seed),
        baseline_max=30,
        repeat=args.repeat,
    )


if __name__ == "__main__":
    main()
