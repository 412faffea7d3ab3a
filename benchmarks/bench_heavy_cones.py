"""The octagon's heavy tangent cones (issue #11): extreme rays by several programs, side by side.

A cone file (JSON, as written by ``--extract DIR``) holds the tight rows ``a`` of one vertex
of P_rel(convex:8) + clique + odd-cycle + convex-polygon cuts (after the redundancy removal
of :func:`polytopes.orbit_bulk.prepare`, 482 rows); the tangent cone is ``{d : a.d <= 0}``.
Each method runs in a child process (``--one``), so that its CPU time (the child's and its
own children's, ``RUSAGE_CHILDREN``) is measured alike for Normaliz, lrs, cddlib and the
recursion, and a run over ``--timeout`` seconds is killed.  The child prints the number of
rays and the SHA-256 of the sorted primitive rays (identical sets have identical hashes).

    .venv/bin/python benchmarks/bench_heavy_cones.py --extract /tmp/heavy
    .venv/bin/python benchmarks/bench_heavy_cones.py /tmp/heavy/c116_*.json --methods nmz,nmz:-x=2,rec

Methods: ``nmz[:OPT OPT]`` (Normaliz 3.9 ``--ext``; default options ``-x=1 --LongLong`` as
:func:`polytopes.heavy_cones._normaliz_rays_streamed`), ``nmzred[:OPT]`` (the same after
dropping the rows that are not facets of the cone, exact cddlib redundancy removal, its time
included), ``lrs`` (lrslib, ``.ine``), ``cdd`` (pycddlib, exact), ``rec`` (the recursion of
:func:`polytopes.cone_recursive.cone_rays_recursive`).
"""

from __future__ import annotations

import argparse
import hashlib
import itertools
import json
import math
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any


def _primitive(r: list[int]) -> tuple[int, ...]:
    g = 0
    for x in r:
        g = math.gcd(g, x)
    return tuple(x // g for x in r) if g > 1 else tuple(r)


def _digest(rays: list[tuple[int, ...]]) -> str:
    return hashlib.sha256(repr(sorted(rays)).encode()).hexdigest()[:16]


def extract(out: str) -> None:
    """Write the tight rows of every 3-, 4- and 5-dissection orbit with more than 100 tight
    rows, one JSON file each (``c<tight>_<diagonals>_<key>.json``)."""
    from geometry.named import by_name
    from polytopes.orbit_bulk import _text, pack, prepare
    from polytopes.orbit_cones import _tight
    from tripoly.commands.polytope import build_polytope

    P = build_polytope("P_rel", by_name("convex:8"), None, ["clique", "odd-cycle", "convex-polygon"])
    n = P.ambient_dimension
    S, G, _ = prepare(P.constraints, n)
    diags = [tuple(int(t) for t in str(lab).strip("()").split(",")) for lab in P.labels]

    def cross(e: tuple[int, ...], f: tuple[int, ...]) -> bool:
        return e[0] < f[0] < e[1] < f[1] or f[0] < e[0] < f[1] < e[1]

    reps = set()
    for k in (3, 4, 5):
        for T in itertools.combinations(range(n), k):
            if all(not cross(diags[i], diags[j]) for i, j in itertools.combinations(T, 2)):
                reps.add(G.canonical(tuple(int(i in T) for i in range(n))))
    os.makedirs(out, exist_ok=True)
    for v in sorted(reps):
        t = _tight(S, 1, v)[0]
        if len(t) <= 100:
            continue
        key = _text(pack(1, v))
        name = f"c{len(t)}_{sum(v)}_{''.join(map(str, v))}.json"
        rec = {"key": key, "vertex": list(v), "tight": t, "rows": [list(S.ineq[i][0]) for i in t], "n": n}
        Path(out, name).write_text(json.dumps(rec))
        print(name)


def _facets(rows: list[list[int]]) -> list[list[int]]:
    """The rows that are facets of ``{d : a.d <= 0}`` (exact cddlib redundancy removal)."""
    import cdd
    import cdd.gmp

    mat = cdd.gmp.matrix_from_array([[0, *(-a for a in r)] for r in rows], rep_type=cdd.RepType.INEQUALITY)
    keep = sorted(set(range(len(rows))) - set(cdd.gmp.redundant_rows(mat)))
    return [rows[i] for i in keep]


def _normaliz(rows: list[list[int]], n: int, opts: list[str]) -> list[tuple[int, ...]]:
    from polytopes.normaliz import normaliz_input

    with tempfile.TemporaryDirectory(prefix="heavy-nmz-") as tmp:
        Path(tmp, "p.in").write_text(normaliz_input("cone", [[0, *(-a for a in r)] for r in rows], set(), n))
        run = subprocess.run(["normaliz", *opts, "--ext", "p"], capture_output=True, text=True, cwd=tmp)
        if run.returncode != 0:
            raise SystemExit(f"normaliz {run.returncode}: {run.stdout[-300:]} {run.stderr[-300:]}")
        lines = Path(tmp, "p.ext").read_text().split("\n")
        m = int(lines[0])
        return [_primitive([int(t) for t in ln.split()]) for ln in lines[2 : 2 + m]]


def _lrs(rows: list[list[int]], n: int) -> list[tuple[int, ...]]:
    with tempfile.TemporaryDirectory(prefix="heavy-lrs-") as tmp:
        body = "\n".join(" ".join(map(str, [0, *(-a for a in r)])) for r in rows)
        Path(tmp, "p.ine").write_text(
            f"p\nH-representation\nbegin\n{len(rows)} {n + 1} integer\n{body}\nend\n"
        )
        run = subprocess.run(["lrs", "p.ine"], capture_output=True, text=True, cwd=tmp)
        out = []
        for ln in run.stdout.split("\n"):
            t = ln.split()
            if len(t) == n + 1 and t[0] == "0":
                out.append(_primitive([int(x) for x in t[1:]]))
        return out


def _cdd(rows: list[list[int]], n: int) -> list[tuple[int, ...]]:
    import cdd
    import cdd.gmp

    from polytopes.orbit_cones import _primitive_int

    mat = cdd.gmp.matrix_from_array([[0, *(-a for a in r)] for r in rows], rep_type=cdd.RepType.INEQUALITY)
    gen = cdd.gmp.copy_generators(cdd.gmp.polyhedron_from_matrix(mat))
    return [_primitive_int(g[1:]) for g in gen.array if g[0] == 0 and any(g[1:])]


def _rec(rows: list[list[int]], n: int) -> list[tuple[int, ...]]:
    from polytopes.cone_recursive import cone_rays_recursive

    stats: dict[str, Any] = {}
    R = cone_rays_recursive(rows, stats=stats)
    if R is None:
        raise SystemExit("recursion gave up")
    print(json.dumps({"rec_stats": stats}), file=sys.stderr)
    return [tuple(int(x) for x in r) for r in R]


def one(path: str, method: str) -> None:
    rec = json.loads(Path(path).read_text())
    rows, n = rec["rows"], rec["n"]
    name, _, opt = method.partition(":")
    opts = opt.split() if opt else ["-x=1", "--LongLong"]
    if name == "nmzred":
        rows = _facets(rows)
        name = "nmz"
    if name == "nmz":
        rays = _normaliz(rows, n, opts)
    elif name == "lrs":
        rays = _lrs(rows, n)
    elif name == "cdd":
        rays = _cdd(rows, n)
    elif name == "rec":
        rays = _rec(rows, n)
    else:
        raise SystemExit(f"unknown method {method}")
    print(json.dumps({"rows": len(rows), "rays": len(rays), "hash": _digest(rays)}))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("cones", nargs="*")
    ap.add_argument("--methods", default="nmz")
    ap.add_argument("--timeout", type=float, default=600.0)
    ap.add_argument("--extract", help="write the cone files into this directory")
    ap.add_argument("--one", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.extract:
        extract(args.extract)
        return 0
    if args.one:
        one(args.cones[0], args.one)
        return 0
    for path in args.cones:
        for method in args.methods.split(","):
            r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
            t0 = time.perf_counter()
            cmd = [sys.executable, __file__, path, "--one", method]
            proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            try:
                out, err = proc.communicate(timeout=args.timeout)
                res: dict[str, Any] = json.loads(out.strip().split("\n")[-1]) if proc.returncode == 0 else {}
                if proc.returncode:
                    res["error"] = err[-300:]
                elif err.strip():
                    res["stderr"] = err.strip()[-300:]
            except subprocess.TimeoutExpired:
                # the child and its Normaliz/lrs: its own process group is not needed, kill both
                subprocess.run(["pkill", "-KILL", "-P", str(proc.pid)], check=False)
                proc.kill()
                proc.communicate()
                res = {"timeout": args.timeout}
            r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
            res.update(
                cone=Path(path).name.split("_")[0],
                method=method,
                cpu=round(r1.ru_utime + r1.ru_stime - r0.ru_utime - r0.ru_stime, 2),
                wall=round(time.perf_counter() - t0, 1),
                maxrss_mb=r1.ru_maxrss // 1024,
                load=round(os.getloadavg()[0], 2),
                utc=time.strftime("%H:%M:%S", time.gmtime()),
            )
            print(json.dumps(res), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
