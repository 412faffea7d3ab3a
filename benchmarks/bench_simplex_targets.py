"""The simplex-coordinate targets of issue #11 item 6 -> docs/polytopes_simplex.md.

Targets: P0 of ``pentagon-center``, P0 of the affinely regular hexagon (1,0), (1,1), (0,1),
(-1,0), (-1,-1), (0,-1), and the fine P2 of ``grid:3x4``.  Each runs in this process, one
after the other, and its result is cached in ``benchmarks/.simplex_cache/KEY.json`` so that
``--render`` rebuilds the page from the finished targets.  Run::

    .venv/bin/python benchmarks/bench_simplex_targets.py [--only KEY,...] [--workers 2]
    .venv/bin/python benchmarks/bench_simplex_targets.py --render

Engines (all exact):

* P0 is a *pair system* (bounds, ``x_s + x_t <= 1``, one volume equation):
  :mod:`polytopes.stable_section` counts its vertices combinatorially, and the orbits under
  the symmetry group of the H-system (nauty, :mod:`polytopes.symmetry`) by Burnside's lemma
  (vertices fixed by each group element), in ``--workers`` processes.  The vertices are
  far too many to list (millions), so the page gives counts; a sample of the vertices
  (the first ``--sample`` of the search) is re-checked independently: feasible, and a
  vertex by exact rank (:func:`polytopes.stable_section.check_vertices`).
* The fine P2 of grid:3x4 goes to Normaliz 3.9.4 with 2 threads
  (:func:`polytopes.normaliz.run_normaliz` on the given rows); the orbits are computed
  from the vertex list (canonical representative = lexicographic minimum), every vertex
  is re-checked the same way and the orbit sizes must add up to the vertex count.
"""

from __future__ import annotations

import argparse
import itertools
import json
import os
import platform
import resource
import sys
import time
from fractions import Fraction
from typing import Any

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from geometry.configuration import PointConfiguration
from geometry.named import by_name

HEXAGON = [(1, 0), (1, 1), (0, 1), (-1, 0), (-1, -1), (0, -1)]
CACHE = os.path.join(os.path.dirname(os.path.abspath(__file__)), ".simplex_cache")
OUT = os.path.join(
    os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "docs", "polytopes_simplex.md"
)
TARGETS = {
    "p0-pentagon": ("P0 of pentagon-center", "P0", "pentagon-center", False),
    "p0-hexagon": ("P0 of the affinely regular hexagon", "P0", "hexagon", False),
    "p2-grid34": ("fine P2 of grid:3x4", "P2", "grid:3x4", True),
}


def _config(name: str) -> PointConfiguration:
    if name == "hexagon":
        return PointConfiguration(HEXAGON, name="affinely regular hexagon")
    return by_name(name)


def _cpu() -> float:
    own = resource.getrusage(resource.RUSAGE_SELF)
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime


def run_pair(P: Any, workers: int, sample: int) -> dict[str, Any]:
    from polytopes.stable_section import _Search, check_vertices, orbit_counts, pair_system
    from polytopes.symmetry import h_symmetry_group

    S = pair_system(P)
    if S is None:
        raise SystemExit("not a pair system")
    G = h_symmetry_group(P.constraints, P.ambient_dimension)
    out: dict[str, Any] = {
        "group_order": G.order,
        "engine": f"stable_section (Burnside, {workers} processes)",
    }
    out.update(orbit_counts(S, G.elements(), workers=workers))
    pts = list(itertools.islice(_Search(S).run(), sample))
    out["checked"] = check_vertices(P.constraints, P.ambient_dimension, pts)
    out["rows"] = len(P.constraints)
    return out


def run_normaliz_target(P: Any, threads: int) -> dict[str, Any]:
    from polytopes.normaliz import run_normaliz
    from polytopes.stable_section import check_vertices
    from polytopes.symmetry import h_symmetry_group

    rows, lin = P.h_matrix_rows()
    got = run_normaliz("H", rows, lin, P.ambient_dimension, threads=threads)
    verts = [tuple(Fraction(x, r[-1]) for x in r[:-1]) for r in got["ext"] if r[-1] > 0]
    if len(verts) != len(got["ext"]):
        raise SystemExit("unbounded?")
    G = h_symmetry_group(P.constraints, P.ambient_dimension)
    orbits: dict[tuple[Fraction, ...], int] = {}
    for v in verts:
        c = G.canonical(v)
        orbits[c] = orbits.get(c, 0) + 1
    if sum(orbits.values()) != len(verts) or len(set(verts)) != len(verts):
        raise SystemExit("orbit sizes do not add up")
    for rep, size in orbits.items():
        if G.orbit_size(rep) != size:
            raise SystemExit("an orbit's size differs from its count")
    frac = [r for r in orbits if any(x.denominator != 1 for x in r)]
    return {
        "group_order": G.order,
        "engine": f"Normaliz 3.9.4, {threads} threads",
        "n_vertices": len(verts),
        "n_integral_vertices": sum(all(x.denominator == 1 for x in v) for v in verts),
        "n_orbits": len(orbits),
        "n_fractional_orbits": len(frac),
        "n_integral_orbits": len(orbits) - len(frac),
        "checked": check_vertices(P.constraints, P.ambient_dimension, verts),
        "rows": len(P.constraints),
    }


def run_target(key: str, workers: int, sample: int) -> dict[str, Any]:
    from polytopes.builders import build

    _title, name, config, fine = TARGETS[key]
    P = build(name, _config(config), fine=fine)
    t0, c0 = time.perf_counter(), _cpu()
    info = run_pair(P, workers, sample) if name == "P0" else run_normaliz_target(P, threads=workers)
    info["wall_seconds"] = round(time.perf_counter() - t0, 1)
    info["cpu_seconds"] = round(_cpu() - c0, 1)
    info["load"] = round(os.getloadavg()[0], 1)
    info["dimension"] = P.ambient_dimension
    info["when"] = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    return info


def markdown(results: dict[str, dict[str, Any]]) -> str:
    lines = [
        "# Frontier polytopes in simplex coordinates: P0 of pentagon+center and of the hexagon, "
        "fine P2 of the 3x4 grid",
        "",
        f"Generated by `benchmarks/bench_simplex_targets.py` (issue #11 item 6), {platform.machine()}, "
        f"{os.cpu_count()} cores; the machine is shared, the load average at the end of each run is given.  "
        "Exact throughout.  P0 is counted by the combinatorial pair-system search of "
        "`polytopes/stable_section.py` (vertices of the section `vol.x = V` of the fractional stable-set "
        "polytope; orbits under the symmetry group of the H-system by Burnside's lemma); the fine P2 of "
        "grid:3x4 by Normaliz.  'checked' vertices were re-verified independently (feasible, tight rows of "
        "rank n); for P0 that is a sample, the search itself is tested against plain cddlib "
        "(`tests/test_stable_section.py`).",
        "",
        "| target | rows, R^n | group | vertices | integral | orbits | fractional orbits "
        "| checked | wall s (CPU s) | engine | load |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for key, (title, *_rest) in TARGETS.items():
        r = results.get(key)
        if r is None:
            lines.append(f"| {title} | | | | | | | | | not run | |")
            continue
        lines.append(
            f"| {title} | {r['rows']}, R^{r['dimension']} | {r['group_order']} | {r['n_vertices']:,} "
            f"| {r['n_integral_vertices']:,} | {r['n_orbits']:,} | {r['n_fractional_orbits']:,} "
            f"| {r['checked']:,} | {r['wall_seconds']} ({r['cpu_seconds']}) | {r['engine']} | {r['load']} |"
        )
    lines += [
        "",
        "Notes.  The group is that of the H-system (coordinate permutations mapping the rows onto "
        "themselves, nauty); only volume-preserving symmetries of the points can give one.  For "
        "`pentagon-center` it has order 2: its points (0,0), (10,0), (3,9), (-8,6), (-8,-6), (3,-9) "
        "are symmetric under the reflection y -> -y, which preserves (unsigned) volumes.  For the "
        "hexagon it is the dihedral group of order 12.  The integral vertices are the "
        "triangulations: 16 for pentagon+center, 14 = Catalan(4) for the hexagon (3 orbits), "
        "852 fine triangulations of the 3x4 grid (231 orbits).  P0 has millions of vertex orbits, "
        "so no representatives are listed; `polytopes.stable_section.section_vertices` yields the "
        "vertices (e.g. to stream them to a file).  cdd, lrs, Normaliz and the orbit method do "
        "not finish P0 in 10 minutes (docs/performance.md).",
        "",
        "Regenerate: `.venv/bin/python benchmarks/bench_simplex_targets.py --workers 2` (all three, "
        "about 5 minutes at load 10), or `--only p0-pentagon,p0-hexagon,p2-grid34`, then `--render`.",
    ]
    return "\n".join(lines) + "\n"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", default="", help="comma-separated keys: " + ", ".join(TARGETS))
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--sample", type=int, default=20000, help="P0 vertices re-checked")
    ap.add_argument("--render", action="store_true", help="only rebuild the page from the cache")
    ap.add_argument("--out", default=OUT)
    args = ap.parse_args()
    os.makedirs(CACHE, exist_ok=True)
    if not args.render:
        for key in [k for k in TARGETS if not args.only or k in args.only.split(",")]:
            info = run_target(key, args.workers, args.sample)
            print(key, json.dumps(info), flush=True)
            with open(os.path.join(CACHE, key + ".json"), "w") as fh:
                fh.write(json.dumps(info) + "\n")
    results = {}
    for key in TARGETS:
        path = os.path.join(CACHE, key + ".json")
        if os.path.exists(path):
            with open(path) as fh:
                results[key] = json.load(fh)
    with open(args.out, "w") as fh:
        fh.write(markdown(results))
    print("wrote", args.out)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
