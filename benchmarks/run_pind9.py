"""P_ind of the convex 9-gon by facet orbit: a checkpointed run on a Dask LocalCluster (issue #11).

The walk of :func:`polytopes.facet_orbits.antiblocking_facet_orbits` on the 4,279 dissections
of the convex 9-gon in R^27 (group D9 of order 18), started from facets that are certified
exactly before use (:mod:`polytopes.facet_seeds`): the 1,294 nontrivial facet orbits of
P_ind(8) (``docs/pind_facets8.cert.json``) put on the diagonals of the first eight vertices
and lifted sequentially onto the seven diagonals at vertex 8 and the diagonal (0, 7), and a
few HiGHS proposals.  Every orbit found and every orbit expanded goes into the SQLite
checkpoint ``--store`` (:class:`polytopes.orbit_store.OrbitStore`) as it comes; rerunning the
same command after ``kill -9`` resumes.  ``--summary`` only reads the store and re-certifies
every orbit in it exactly (valid on all dissections, 27 affinely independent tight ones),
which gives exact lower bounds on the numbers of facets and orbits; ``--forecast`` applies
the reserve rule of :mod:`polytopes.facet_reserve` to the store as it stands.  Run::

    nice -n 10 .venv/bin/python benchmarks/run_pind9.py --store /work/pind9-run/pind9.sqlite \\
        --workers 2 --log /work/pind9-run/run.log [--max-seconds S] [--scheduler tcp://H:P]
    .venv/bin/python benchmarks/run_pind9.py --store /work/pind9-run/pind9.sqlite --summary
"""

from __future__ import annotations

import argparse
import json
import os
import random
import sys
import time
from fractions import Fraction
from typing import Any

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)

CERT8 = os.path.join(ROOT, "docs", "pind_facets8.cert.json")


def setup(n: int = 9) -> tuple[list[tuple[int, ...]], Any, list[tuple[int, int]]]:
    """The dissections (sorted 0/1 tuples), the group of the point set and the diagonals."""
    from geometry.named import convex_polygon
    from polytopes.edge import P_ind, edge_graph
    from polytopes.symmetry import v_symmetry_group

    A = convex_polygon(n)
    labels = [(int(e[0]), int(e[1])) for e in edge_graph(A).labels]
    X = sorted({tuple(int(x) for x in v) for v in P_ind(A).vertices})
    group = v_symmetry_group([tuple(map(Fraction, v)) for v in X])
    return X, group, labels


def lifted_seeds(X: list[tuple[int, ...]], labels: list[tuple[int, int]], tries: int = 2) -> set[Any]:
    """The 8-gon's facets on the diagonals of vertices 0..7, lifted onto the others in
    ``tries`` random orders each (valid rows; the walk certifies each before use)."""
    import numpy as np

    from polytopes.facet_seeds import certify_facet, lift

    idx = {e: i for i, e in enumerate(labels)}
    with open(CERT8) as f:
        inst = json.load(f)["witness"]["instances"][0]
    e8 = [tuple(e) for e in inst["edges"]]
    new = [j for j, e in enumerate(labels) if 8 in e or e == (0, 7)]
    M = np.array(X, dtype=np.int64)
    rng = random.Random(9)
    out = set()
    for o in inst["orbits"]:
        if o["rhs"] == "0":
            continue
        a = [0] * len(labels)
        for k, e in enumerate(e8):
            a[idx[e]] = int(o["coeffs"][k])
        for _ in range(tries):
            order = new[:]
            rng.shuffle(order)
            got = certify_facet(M, *lift(M, a, int(o["rhs"]), order))
            if got is not None:
                out.add(got)
    return out


def summary(path: str) -> dict[str, Any]:
    """Exact lower bounds from the store: every orbit re-certified, sizes by the group."""
    import numpy as np

    from polytopes.facet_seeds import certify_facet
    from polytopes.orbit_store import OrbitStore

    X, group, _ = setup()
    M = np.array(X, dtype=np.int64)
    st = OrbitStore(path)
    found, todo = st.load()
    st.close()
    n = M.shape[1]
    trivial = {tuple(group.canonical(tuple(-(i == j) for i in range(n)))) for j in range(n)}
    facets = sum(group.orbit_size(t) for t in trivial)
    waiting = set(todo)
    tight_wait, bad = [], 0
    for b, a in found:
        if certify_facet(M, a, b) != (tuple(a), b) or tuple(group.canonical(a)) != tuple(a):
            bad += 1
            continue
        facets += group.orbit_size(a)
        if (b, a) in waiting:
            tight_wait.append(int(np.count_nonzero(M @ np.array(a) == b)))
    return {
        "orbits_found": len(found) + len(trivial),
        "nontrivial_orbits_found": len(found),
        "facets_found": facets,
        "orbits_expanded": len(found) - len(todo),
        "orbits_waiting": len(todo),
        "waiting_tight_min_median_max": [
            min(tight_wait),
            sorted(tight_wait)[len(tight_wait) // 2],
            max(tight_wait),
        ]
        if tight_wait
        else [],
        "not_certified": bad,
    }


def reserve_forecast(path: str, candidates: int = 40) -> dict[str, Any]:
    """The rule of :mod:`polytopes.facet_reserve` on the store as it stands, as a forecast:
    every found orbit counted as processed except the reserve, which is chosen greedily
    among the ``candidates`` most degenerate unexpanded orbits (as
    :func:`polytopes.facet_orbits._choose_reserve` does at the end of the walk, where the
    check is repeated with what was actually processed)."""
    import numpy as np

    from polytopes.facet_reserve import judge_bad_points
    from polytopes.orbit_store import OrbitStore

    X, group, _ = setup()
    M = np.array(X, dtype=np.int64)
    ones = M.sum(axis=1)
    st = OrbitStore(path)
    found, todo = st.load()
    st.close()
    total = np.zeros(len(M), dtype=np.int64)  # found facets tight at each point
    per: dict[Any, np.ndarray] = {}
    waiting = {(tuple(a), b) for b, a in todo}
    tight_of = {}
    keys: set[tuple[tuple[int, ...], int]] = set()
    for b, a in found:
        rows = np.array(sorted({tuple(g) for g in group.orbit(tuple(a))}), dtype=np.int64)
        keys.update((tuple(int(x) for x in r), b) for r in rows)
        T = np.equal(M @ rows.T, b).sum(axis=1)
        total += T
        tight_of[(tuple(a), b)] = int(np.count_nonzero(M @ np.array(a) == b))
        if (tuple(a), b) in waiting:
            per[(tuple(a), b)] = T
    cands = sorted(per, key=lambda k: (-tight_of[k], k))[:candidates]
    keep: list[Any] = []
    trials = []
    u = np.zeros(len(M), dtype=np.int64)
    for key in cands:
        u2 = u + per[key]
        covered = total - u2 > 0
        good = covered & ((u2 == 0) | (u2 <= ones - 2))
        bad = [i for i in range(len(M)) if ones[i] > 0 and not good[i]]
        res = [(tuple(int(x) for x in g), k[1]) for k in [*keep, key] for g in group.orbit(k[0])]
        ok, why = judge_bad_points(X, bad, res, lambda k: k in keys)
        trials.append({"tight": tight_of[key], "size": group.orbit_size(key[0]), "safe": ok, "why": why})
        if ok:
            keep.append(key)
            u = u2
    return {
        "reserve_tight": [tight_of[k] for k in keep],
        "reserve_orbits": len(keep),
        "reserve_facets": sum(group.orbit_size(k[0]) for k in keep),
        "trials": trials,
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--store", required=True)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--scheduler", default=None)
    ap.add_argument("--max-seconds", type=float, default=None)
    ap.add_argument("--log", default=None)
    ap.add_argument(
        "--reserve-excess",
        type=int,
        default=400,
        help="orbits with more than 27 + this many tight dissections wait to the end (Normaliz "
        "finishes the 9-gon's cones of 500 tight dissections in about 1 s, not those of 800 in 60 s)",
    )
    ap.add_argument("--summary", action="store_true", help="only read the store: exact lower bounds")
    ap.add_argument(
        "--forecast", action="store_true", help="only read the store: the reserve rule's forecast"
    )
    args = ap.parse_args()
    if args.summary:
        print(json.dumps(summary(args.store)))
        return 0
    if args.forecast:
        print(json.dumps(reserve_forecast(args.store)))
        return 0
    from polytopes.facet_orbits import antiblocking_facet_orbits
    from polytopes.orbit_store import OrbitStore
    from polytopes.orbits import OrbitTimeout
    from tripoly.search.engine import dask_client

    t0 = time.time()

    def say(msg: str) -> None:
        line = f"{time.strftime('%H:%M:%S')} +{time.time() - t0:.0f}s {msg}\n"
        if args.log:
            with open(args.log, "a") as log:
                log.write(line)
        else:
            sys.stderr.write(line)

    X, group, labels = setup()
    seeds = lifted_seeds(X, labels)
    say(f"start: {len(X)} dissections, group {group.order}, {len(seeds)} lifted seed facets")
    last = [0.0]

    def progress(done: int, found: int) -> None:
        if time.time() - last[0] > 30:
            last[0] = time.time()
            say(f"expanded {done}, found {found} nontrivial orbits")

    store = OrbitStore(args.store)
    try:
        with dask_client(args.workers, args.scheduler) as client:
            R = antiblocking_facet_orbits(
                X,
                group,
                seeds=seeds,
                store=store,
                executor=client.get_executor(pure=False),
                workers=args.workers,
                reserve_excess=args.reserve_excess,
                max_seconds=args.max_seconds,
                progress=progress,
            )
        say(f"finished: {R.n_total} facets in {len(R.orbits)} orbits; stats {json.dumps(R.stats)}")
    except OrbitTimeout:
        say("time limit: the store keeps every orbit found and done")
        return 3
    finally:
        store.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
