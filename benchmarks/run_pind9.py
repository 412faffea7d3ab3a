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
which gives exact lower bounds on the numbers of facets and orbits, and applies the reserve
rule of :mod:`polytopes.facet_reserve` to the store as it stands (a forecast).  Run::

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


def _stored(path: str) -> tuple[Any, Any, set[tuple[tuple[int, ...], int]]]:
    """The stored orbit representatives as an int64 matrix, their right-hand sides and the
    keys of those not expanded yet."""
    import numpy as np

    from polytopes.orbit_store import OrbitStore

    st = OrbitStore(path)
    found, todo = st.load()
    st.close()
    A = np.array([a for _, a in found], dtype=np.int64).reshape(len(found), -1)
    b = np.array([q for q, _ in found], dtype=np.int64)
    return A, b, {(tuple(a), q) for q, a in todo}


def summary(path: str, candidates: int = 40, block: int = 1024) -> dict[str, Any]:
    """Exact lower bounds from the store and the reserve rule's forecast.

    Every stored orbit representative ``a.x <= b`` is re-certified: valid on every dissection
    and tight at 27 affinely independent ones (int64 products of small integers in blocks,
    python-flint rank), the lexicographic minimum of its orbit (its size from the group).

    The forecast applies the rule of :mod:`polytopes.facet_reserve` to the store as it
    stands: every found orbit counted as processed except the reserve, chosen greedily among
    the ``candidates`` most degenerate unexpanded orbits (as the walk's end does, where the
    check is repeated with what was actually processed).  A point x is covered by a found
    facet ``g a`` exactly when ``g^-1 x`` is tight at the representative ``a``, so coverage
    needs only the representatives and the group's action on the points."""
    import flint
    import numpy as np

    from polytopes.facet_reserve import judge_bad_points

    X, group, _ = setup()
    M = np.array(X, dtype=np.int64)
    n = M.shape[1]
    A, b, waiting = _stored(path)
    C, sizes = group.canonical_batch(A)
    canonical = (C == A).all(axis=1)
    ok = np.zeros(len(A), dtype=bool)
    ntight = np.zeros(len(A), dtype=np.int64)
    per_point = np.zeros(len(M), dtype=np.int64)  # representatives tight at each point
    ones = np.ones((len(M), 1), dtype=np.int64)
    for j0 in range(0, len(A), block):
        V = M @ A[j0 : j0 + block].T
        bb = b[j0 : j0 + block]
        T = np.equal(V, bb[None, :])
        per_point += T.sum(axis=1)
        valid = np.less_equal(V, bb[None, :]).all(axis=0)
        for k in range(T.shape[1]):
            H = np.hstack([M[T[:, k]], ones[: int(T[:, k].sum())]])
            ntight[j0 + k] = len(H)
            ok[j0 + k] = bool(valid[k]) and len(H) >= n and flint.fmpz_mat(H.tolist()).rank() == n
    ok &= canonical & (b > 0)
    trivial = {tuple(group.canonical(tuple(-(i == j) for i in range(n)))) for j in range(n)}
    is_wait = np.array(
        [(tuple(int(x) for x in a), int(q)) in waiting for a, q in zip(A, b, strict=True)], dtype=bool
    )
    tw = np.sort(ntight[is_wait])
    out: dict[str, Any] = {
        "orbits_found": int(ok.sum()) + len(trivial),
        "nontrivial_orbits_found": int(ok.sum()),
        "facets_found": int(sizes[ok].sum()) + sum(group.orbit_size(t) for t in trivial),
        "orbits_expanded": int((~is_wait).sum()),
        "orbits_waiting": int(is_wait.sum()),
        "waiting_tight_min_median_max": [int(tw[0]), int(tw[len(tw) // 2]), int(tw[-1])] if len(tw) else [],
        "waiting_above_427_tight": int((tw > 427).sum()),
        "not_certified": int((~ok).sum()),
    }
    # the forecast
    index = {p: i for i, p in enumerate(X)}
    perms = [[index[tuple(p[k] for k in inv)] for p in X] for inv in group._cache["element_inverses"]]
    cand = [int(j) for j in np.argsort(-np.where(is_wait, ntight, -1), kind="stable")[:candidates]]
    cand_tight = {j: M @ A[j] == b[j] for j in cand}
    found_keys = {(tuple(int(x) for x in a), int(q)) for a, q in zip(C, b, strict=True)}

    def known(key: tuple[tuple[int, ...], int]) -> bool:
        return (tuple(group.canonical(key[0])), key[1]) in found_keys

    keep: list[int] = []
    trials = []
    for j in cand:
        trial = [*keep, j]
        c0 = per_point - sum(cand_tight[t].astype(np.int64) for t in trial)
        covered = np.zeros(len(M), dtype=bool)
        for perm in perms:
            covered |= c0[perm] > 0
        res = [(tuple(int(x) for x in g), int(b[t])) for t in trial for g in group.orbit(tuple(A[t]))]
        Rm = np.array([r for r, _ in res], dtype=np.int64)
        u = np.equal(M @ Rm.T, np.array([q for _, q in res])[None, :]).sum(axis=1)
        k = M.sum(axis=1)
        good = covered & ((u == 0) | (u <= k - 2))
        bad = [i for i in range(len(M)) if k[i] > 0 and not good[i]]
        safe, why = judge_bad_points(X, bad, res, known)
        trials.append({"tight": int(ntight[j]), "size": int(sizes[j]), "safe": safe, "why": why})
        if safe:
            keep.append(j)
    out["forecast_reserve_tight"] = [int(ntight[j]) for j in keep]
    out["forecast_trials"] = trials
    return out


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
