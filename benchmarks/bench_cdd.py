"""tripoly's vertex enumeration against cddlib's command-line ``scdd_gmp``.

The project target is ``tripoly <= 1.3 x scdd_gmp`` on the same H-representation.
:func:`compare_with_scdd` times

- ``scdd_gmp p.ine`` as a subprocess (wall time, process start and file I/O included; note
  that scdd_gmp also writes the adjacency/incidence files .ead/.iad/.ecd/.icd), and
- tripoly's full pipeline on a fresh :class:`~polytopes.polytope.Polytope` with the same
  constraints: Fractions -> cdd GMP matrix, double description, generators -> Fractions,
  canonical sort,

checks that both find the same vertices and rays, and reports the best-of-``repeat`` ratio.
When gcc and libcdd-dev are present it also times :func:`ddcore_binary`, cddlib's double
description alone (parse + enumerate + copy, timed inside the process), as ``ratio_dd``.

Run ``python benchmarks/bench_cdd.py`` for the built-in instances.
"""

from __future__ import annotations

import itertools
import shutil
import statistics
import subprocess
import tempfile
import time
from fractions import Fraction
from pathlib import Path
from typing import Any

from polytopes.io import parse_cdd, write_ine
from polytopes.polytope import Constraint, Polytope, _primitive


def _scdd_generators(ext: Path) -> tuple[set[tuple[Fraction, ...]], set[tuple[Fraction, ...]]]:
    out = parse_cdd(ext.read_text())
    pts = {tuple(x / r[0] for x in r[1:]) for r in out.rows if r[0] != 0}
    rays = {_primitive(r[1:]) for r in out.rows if r[0] == 0}
    return pts, rays


_DDCORE_C = r"""
#include <stdio.h>
#include <time.h>
#include "setoper.h"
#include "cdd.h"
/* cddlib's double description alone: read .ine, enumerate, copy generators, write .ext */
int main(int argc, char **argv) {
  dd_ErrorType err = dd_NoError;
  struct timespec t0, t1;
  dd_set_global_constants();
  FILE *in = fopen(argv[1], "r"), *out = fopen(argv[2], "w");
  if (!in || !out) return 2;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  dd_MatrixPtr M = dd_PolyFile2Matrix(in, &err);
  if (err != dd_NoError) return 3;
  dd_PolyhedraPtr P = dd_DDMatrix2Poly(M, &err);
  if (err != dd_NoError) return 4;
  dd_MatrixPtr G = dd_CopyGenerators(P);
  clock_gettime(CLOCK_MONOTONIC, &t1);
  dd_WriteMatrix(out, G);
  fclose(out);
  fprintf(stderr, "%.9f\n", (t1.tv_sec - t0.tv_sec) + 1e-9 * (t1.tv_nsec - t0.tv_nsec));
  return 0;
}
"""


def ddcore_binary(cache: Path | None = None) -> Path | None:
    """Compile (once) a C driver running only cddlib's GMP double description; None if gcc
    or the libcdd-dev headers are missing.  It is a fairer baseline than scdd_gmp, which
    also computes and writes adjacency and incidence files."""
    gcc = shutil.which("gcc") or shutil.which("cc")
    if gcc is None or not Path("/usr/include/cdd/cdd.h").exists():
        return None
    cache = cache or Path(tempfile.gettempdir()) / "tripoly-bench"
    cache.mkdir(parents=True, exist_ok=True)
    exe = cache / "ddcore_gmp"
    if not exe.exists():
        src = cache / "ddcore.c"
        src.write_text(_DDCORE_C)
        cmd = [
            gcc,
            "-O2",
            "-DGMPRATIONAL",
            "-I/usr/include/cdd",
            str(src),
            "-o",
            str(exe),
            "-lcddgmp",
            "-lgmp",
        ]
        if subprocess.run(cmd, capture_output=True).returncode != 0:
            return None
    return exe


def compare_with_scdd(
    polytope: Polytope, repeat: int = 3, name: str = "", core: bool = True
) -> dict[str, Any]:
    """Time ``scdd_gmp`` and tripoly on ``polytope``'s H-representation; check they agree.

    Returns a dict with ``scdd_s`` and ``tripoly_s`` (best of ``repeat`` wall times, seconds),
    their medians, ``ratio = tripoly_s / scdd_s``, ``n_vertices``, ``n_rays`` and ``agree``.
    Raises RuntimeError if ``scdd_gmp`` is missing and AssertionError if the vertex sets
    differ.
    """
    scdd = shutil.which("scdd_gmp")
    if scdd is None:
        raise RuntimeError("scdd_gmp (Debian package libcdd-tools) is not on PATH")
    labels, cons = polytope.labels, polytope.constraints
    scdd_times: list[float] = []
    ours: list[float] = []
    with tempfile.TemporaryDirectory() as tmp:
        ine = write_ine(polytope, Path(tmp) / "p.ine")
        for _ in range(repeat):
            t0 = time.perf_counter()
            subprocess.run([scdd, str(ine)], cwd=tmp, check=True, capture_output=True)
            scdd_times.append(time.perf_counter() - t0)
        theirs = _scdd_generators(Path(tmp) / "p.ext")
        exe = ddcore_binary() if core else None
        core_times: list[float] = []
        for _ in range(repeat if exe else 0):
            run = subprocess.run(
                [str(exe), str(ine), str(Path(tmp) / "core.ext")],
                check=True,
                capture_output=True,
                text=True,
            )
            core_times.append(float(run.stderr.split()[-1]))
        if exe and _scdd_generators(Path(tmp) / "core.ext") != theirs:
            raise AssertionError(f"{name}: scdd_gmp and the cddlib driver disagree")
    for _ in range(repeat):
        fresh = Polytope.from_h(labels, cons)  # no cached matrix: the whole pipeline runs
        t0 = time.perf_counter()
        verts, rays = fresh.vertices, fresh.rays
        ours.append(time.perf_counter() - t0)
    agree = (set(verts), set(rays)) == theirs
    if not agree:
        raise AssertionError(f"{name}: scdd_gmp and tripoly disagree on the vertex set")
    res: dict[str, Any] = {
        "name": name,
        "rows": len(cons),
        "dim": len(labels),
        "n_vertices": len(verts),
        "n_rays": len(rays),
        "scdd_s": min(scdd_times),
        "tripoly_s": min(ours),
        "scdd_median_s": statistics.median(scdd_times),
        "tripoly_median_s": statistics.median(ours),
        "agree": agree,
    }
    res["ratio"] = res["tripoly_s"] / res["scdd_s"]
    res["cddlib_dd_s"] = min(core_times) if core_times else None
    res["ratio_dd"] = res["tripoly_s"] / min(core_times) if core_times else None
    dd = f"  cddlib-DD {res['cddlib_dd_s']:8.4f}s ratio {res['ratio_dd']:5.2f}" if core_times else ""
    print(
        f"{name:22s} {res['rows']:5d}x{res['dim']:<3d} V={res['n_vertices']:6d} "
        f"scdd_gmp {res['scdd_s']:8.4f}s  tripoly {res['tripoly_s']:8.4f}s  "
        f"ratio {res['ratio']:5.2f}{dd}"
    )
    return res


# ------------------------------------------------------------------- simple instances
def cube(d: int) -> Polytope:
    """[0, 1]^d: 2d rows, 2^d vertices."""
    labels = tuple(range(d))
    rows = [Constraint.from_dict(labels, {i: 1}, 0, sense=">=") for i in labels]
    rows += [Constraint.from_dict(labels, {i: 1}, 1) for i in labels]
    return Polytope.from_h(labels, rows)


def cross_polytope(d: int) -> Polytope:
    """{x : sum |x_i| <= 1} as 2^d rows, 2d vertices."""
    labels = tuple(range(d))
    rows = [
        Constraint(tuple(Fraction(s) for s in signs), Fraction(1))
        for signs in itertools.product((1, -1), repeat=d)
    ]
    return Polytope.from_h(labels, rows)


def fractional_stable_set(n: int, seed: int = 0, p: float = 0.4) -> Polytope:
    """{x >= 0, x_u + x_v <= 1 on edges} of a G(n, p) random graph: half-integral vertices."""
    import random

    rng = random.Random(seed)
    labels = tuple(range(n))
    rows = [Constraint.from_dict(labels, {i: 1}, 0, sense=">=") for i in labels]
    rows += [
        Constraint.from_dict(labels, {u: 1, v: 1}, 1)
        for u, v in itertools.combinations(labels, 2)
        if rng.random() < p
    ]
    return Polytope.from_h(labels, rows)


def main() -> None:
    instances = [
        ("cube-10", cube(10)),
        ("cross-polytope-9", cross_polytope(9)),
        ("fstab-G(12,0.4)", fractional_stable_set(12)),
        ("fstab-G(14,0.4)", fractional_stable_set(14)),
    ]
    ratios = [compare_with_scdd(p, repeat=3, name=name)["ratio"] for name, p in instances]
    print(f"worst ratio {max(ratios):.2f} (target <= 1.3)")


if __name__ == "__main__":
    main()
