"""``tripoly search gap``: hunt for large integrality gaps of the MWT LP (YY §5).

The LP is the Dantzig-Hoffman-Hu LP over the empty triangles in Yousefi-Young's form
(1.2) with their cost (half the length for interior edges, the full length on the hull);
Yousefi-Young ask how large MWT / LP can be (Kirsanov's 13-gon + center: 1.0019).

The hunt runs *chains*: one chain starts from a family member
(:func:`tripoly.search.gap_families.start`: the regular k-gon + center, an off-center
point, a random convex k-gon + a point, the k-gon + an inner m-gon, the k-gon + center +
m - 1 more interior points, the k-gon on an ellipse, two symmetric centers, the center
nudged off the diameters of an even k-gon, two wheels sharing an edge; any of them
perturbed) on the integer grid ``R`` (every
coordinate is ``X / R``), and anneals.  A move is a step along the tie-aware ascent
direction (:func:`tripoly.search.gap_eval.tie_direction`: the max-min over the nearly
optimal triangulations met so far, from the LP sensitivity
``d LP / d p = sum_t x_t d c(t) / d p`` at the LP optimum and ``d w_T / d p`` of each
triangulation's edges), or along the gradient of the ratio for the current MWT alone,
rounded to the grid, or a random move of one point by a few grid units; a worse ratio is
accepted with the Metropolis probability at a temperature falling linearly to 0.  The
evaluation (:mod:`tripoly.search.gap_eval`) is HiGHS on the LP and the star DP (one
interior point) or the edge branch and bound (:mod:`tripoly.search.gap_bb`) for the MWT.
A chain's best configuration is certified exactly (:func:`certify`: the LP basis
re-solved exactly with exact duals; the MWT bounded below by the star DP or by a
branch-and-bound tree with rational leaf duals; the ratio as a rigorous lower bound) and
the certificate is re-checked by the independent verifier (:mod:`proofs.verify_gap`).

Chains run in this process or on a local Dask cluster (``workers > 1``); each finished
chain is committed to the SQLite store (table ``gap_chains``) in its own transaction, so
re-running the same command skips the chains already there (resume after a crash).

Examples
--------
>>> import tempfile, os
>>> with tempfile.TemporaryDirectory() as d:
...     r = gap_search(ks=[7], families=["polygon"], restarts=1, steps=3,
...                    store=os.path.join(d, "g.sqlite"), progress=False)
>>> r["chains"], r["best"]["certified"], r["best"]["ratio_lower"] >= 1
(1, True, True)
"""

from __future__ import annotations

import json
import math
import random
import sqlite3
import time
from collections.abc import Iterator, Sequence
from fractions import Fraction
from typing import Any

import numpy as np

from geometry.configuration import PointConfiguration
from tripoly.search.gap_families import FAMILIES, WITH_M, IntPoints, evaluate, start, valid

SCHEMA = """
CREATE TABLE IF NOT EXISTS gap_chains (
    run_key TEXT NOT NULL, chain TEXT NOT NULL, family TEXT NOT NULL, k INTEGER NOT NULL,
    ratio REAL NOT NULL, ratio_lower REAL, points TEXT NOT NULL, certificate TEXT,
    seconds REAL NOT NULL, PRIMARY KEY (run_key, chain)
);
"""


def configuration(P: IntPoints, grid: int, name: str = "gap") -> PointConfiguration:
    """The exact configuration ``(X / R, Y / R)``."""
    return PointConfiguration([(Fraction(x, grid), Fraction(y, grid)) for x, y in P], name=name)


def _scale_tree(node: Any, factor: Fraction) -> Any:
    """The tree with every dual and penalty multiplied by ``factor`` (grid units -> the
    configuration's units)."""
    if "edge" in node:
        return {
            "edge": node["edge"],
            "with": _scale_tree(node["with"], factor),
            "without": _scale_tree(node["without"], factor),
        }
    return {
        "penalty": _q(Fraction(node["penalty"]) * factor),
        "duals": [[k, _q(Fraction(v) * factor)] for k, v in node["duals"]],
    }


def _q(f: Fraction) -> str:
    return str(f.numerator) if f.denominator == 1 else f"{f.numerator}/{f.denominator}"


def certify(A: PointConfiguration) -> dict[str, Any] | None:
    """A ``search:gap`` certificate of ``A``, checked by the verifier, or None when the LP
    basis could not be certified exactly.

    The LP: HiGHS' basis re-solved exactly with exact dual forms.  The MWT's lower bound:
    for a convex polygon with one interior point the verifier's star DP (the witness names
    the ``center``); otherwise a branch-and-bound ``tree``
    (:func:`tripoly.search.gap_bb.branch_and_bound`, leaves at ``>= (1 - 1e-9)`` times the
    float MWT).  ``ratio_at_least`` is the rigorous lower bound ``B / V_hi`` rounded down
    to 9 digits."""
    from proofs.certificate import config_from, make_certificate
    from proofs.lp_certificates import triangle_lp
    from proofs.verifier import check
    from proofs.verify_gap import gap_bounds
    from tripoly.search.gap_eval import hull
    from tripoly.search.gap_families import star_mwt

    T = triangle_lp(A)
    if not T.lp.optimal or T.lp.value is None:
        return None
    grid = math.lcm(*(c.denominator for p in A.points for c in p))
    P = [(int(p[0] * grid), int(p[1] * grid)) for p in A.points]
    H = hull(P)
    inner = sorted(set(range(len(P))) - set(H))
    w: dict[str, Any] = {"lp": T.witness()}
    if len(inner) == 1 and len(H) == len(P) - 1:
        _, tris = star_mwt(P, inner[0], H)
        w["center"] = inner[0]
    else:
        from tripoly.search.gap_bb import branch_and_bound
        from tripoly.search.gap_eval import lp_data

        D = lp_data(P)
        mwt, _, _ = branch_and_bound(D)
        _, tris, tree = branch_and_bound(D, target=mwt * (1 - 1e-9))
        w["tree"] = _scale_tree(tree, Fraction(1, grid))
    w["mwt"] = [list(t) for t in sorted(tuple(sorted(t)) for t in tris)]
    (vlo, vhi), lb, ub, counts = gap_bounds([tuple(p) for p in A.points], w)
    low = lb / vhi
    r = Fraction(math.floor(low * 10**9), 10**9)
    w["ratio_at_least"] = _q(r)
    numbers = {
        "lp_value": float((vlo + vhi) / 2),
        "mwt_weight": float(ub),
        "ratio_lower": float(low),
        **counts,
    }
    cert = make_certificate("search:gap", "verified", config_from(A), w, numbers)
    check(cert)
    return cert


def anneal(
    P: IntPoints, steps: int, seed: str, temperature: float = 2e-4, max_move: int = 6
) -> tuple[IntPoints, float]:
    """Simulated annealing of the ratio from ``P``; the best configuration and its ratio.

    Moves: a third along the tie-aware ascent direction
    (:func:`tripoly.search.gap_eval.tie_direction` over the triangulations met so far), a
    third along the gradient of the ratio (the current MWT only), a third one point moved
    at random by up to ``max_move`` grid units (times the grid's scale)."""
    from tripoly.search.gap_eval import edge_array, tie_direction

    rng = random.Random(seed)
    unit = max(1, max(abs(c) for p in P for c in p) // 1000)  # moves scale with the grid
    cur = evaluate(P)
    best, best_r = list(P), cur.ratio
    pool: dict[bytes, np.ndarray] = {}

    def remember(ev: Any) -> None:
        E = edge_array(ev.triangulation)
        pool.setdefault(E.tobytes(), E)
        while len(pool) > 64:
            pool.pop(next(iter(pool)))

    remember(cur)
    for s in range(steps):
        T = temperature * (1 - s / max(steps, 1))
        u = rng.random()
        if u < 2 / 3:
            g = tie_direction(P, cur, list(pool.values())) if u < 1 / 3 else cur.grad
            if g is None:
                g = cur.grad
            gmax = float(np.abs(g).max())
            if gmax == 0:
                continue
            t = unit * rng.choice((1, 2, 4, 8, 16))
            step = np.rint(g / gmax * t).astype(int)
            Q = [(x + int(dx), y + int(dy)) for (x, y), (dx, dy) in zip(P, step, strict=True)]
        else:
            i = rng.randrange(len(P))
            Q = list(P)
            m = unit * max_move
            Q[i] = (P[i][0] + rng.randint(-m, m), P[i][1] + rng.randint(-m, m))
        if Q == P or not valid(Q):
            continue
        try:
            ev = evaluate(Q)
        except ValueError:
            continue
        remember(ev)
        d = ev.ratio - cur.ratio
        if d >= 0 or (T > 0 and rng.random() < math.exp(d / T)):
            P, cur = Q, ev
            if ev.ratio > best_r:
                best, best_r = list(Q), ev.ratio
    return best, best_r


def chain_name(family: str, k: int, m: int, restart: int) -> str:
    """The chain's key in the store: ``family:k:restart``, with ``m=M`` for the families
    that have a second size."""
    return f"{family}:{k}:m={m}:{restart}" if family in WITH_M else f"{family}:{k}:{restart}"


def run_chain(
    family: str, k: int, restart: int, steps: int, grid: int, seed: int, m: int = 1, perturb: float = 0.0
) -> dict[str, Any]:
    """One chain: start, anneal, certify the best configuration."""
    t0 = time.perf_counter()
    P = start(family, k, restart, grid, m, perturb)
    if not valid(P):
        P = start("random", k, restart, grid)
    name = chain_name(family, k, m, restart)
    best, ratio = anneal(P, steps, f"{seed}:{name}")
    A = configuration(best, grid, f"gap:{name}")
    cert = certify(A)
    return {
        "chain": name,
        "family": family,
        "k": k,
        "ratio": ratio,
        "ratio_lower": cert["numbers"]["ratio_lower"] if cert else None,
        "points": A.to_strings(),
        "certificate": cert,
        "seconds": time.perf_counter() - t0,
    }


def _time_up(deadline: float | None, seconds: float | None) -> None:
    if deadline is not None and time.monotonic() >= deadline:
        from tripoly.timelimit import TimeLimitReached

        raise TimeLimitReached(f"search gap did not finish in {seconds:g} s", seconds or 0.0)


def _chains_inprocess(
    jobs: list[tuple[Any, ...]], deadline: float | None, seconds: float | None
) -> Iterator[dict[str, Any]]:
    for j in jobs:
        _time_up(deadline, seconds)
        yield run_chain(*j)


def _chains_dask(
    jobs: list[tuple[Any, ...]], workers: int, deadline: float | None = None, seconds: float | None = None
) -> Iterator[dict[str, Any]]:
    from tripoly.search.engine import dask_client, wait_first

    with dask_client(workers) as client:
        pending = {client.submit(run_chain, *j, pure=False) for j in jobs}
        while pending:
            done, pending = wait_first(client, pending, deadline, lambda: _time_up(deadline, seconds))
            for f in done:
                yield f.result()


def gap_search(
    ks: Sequence[int] = (17,),
    families: Sequence[str] = ("polygon",),
    restarts: int = 1,
    steps: int = 60,
    grid: int = 1000,
    seed: int = 0,
    store: str | None = None,
    ms: Sequence[int] = (1,),
    perturb: float = 0.0,
    workers: int = 1,
    progress: bool | None = None,
    max_seconds: float | None = None,
) -> dict[str, Any]:
    """Run (or resume) the chains ``families x ks x ms x restarts``; the best certified
    record.  ``ms`` (inner polygon sizes, numbers of interior points) applies to the
    families ``inner`` and ``centers`` only; ``perturb`` moves every start point by up to
    ``perturb * grid`` (part of the run key).

    With ``max_seconds``, :class:`tripoly.timelimit.TimeLimitReached` is raised once that
    much wall time has passed (checked between chains in this process, while waiting for
    the Dask workers otherwise); finished chains stay in the store.  Returns ``{"chains", "new", "best", "run_key", "seconds"}`` with ``best`` the chain of
    the largest certified ratio lower bound (its certificate included)."""
    from geometry.errors import InvalidConfiguration
    from tripoly.progress import progress_bar

    for f in families:
        if f not in FAMILIES:
            raise InvalidConfiguration(f"unknown gap family {f!r} (one of {', '.join(FAMILIES)})")
    if any(k < 3 for k in ks) or steps < 0 or restarts < 1 or grid < 10:
        raise InvalidConfiguration("gap search: need k >= 3, steps >= 0, restarts >= 1, grid >= 10")
    if any(m < 1 for m in ms) or not 0 <= perturb < 0.2:
        raise InvalidConfiguration("gap search: need m >= 1 and 0 <= perturb < 0.2")
    if grid > 10**6:
        raise InvalidConfiguration("gap search: grid at most 10^6 (the float predicates are int64)")
    t0 = time.perf_counter()
    key = f"gap:grid={grid}:steps={steps}:seed={seed}" + (f":perturb={perturb:g}" if perturb else "")
    con = sqlite3.connect(store or ":memory:", timeout=60, isolation_level=None)
    con.executescript(SCHEMA)
    done = {r[0] for r in con.execute("SELECT chain FROM gap_chains WHERE run_key = ?", (key,))}
    jobs = [
        (f, k, r, steps, grid, seed, m, perturb)
        for f in families
        for k in ks
        for m in (ms if f in WITH_M else (1,))
        for r in range(restarts)
        if chain_name(f, k, m, r) not in done
    ]
    deadline = None if max_seconds is None else time.monotonic() + max_seconds
    source = (
        _chains_inprocess(jobs, deadline, max_seconds)
        if workers <= 1
        else _chains_dask(jobs, workers, deadline, max_seconds)
    )
    new = 0
    with progress_bar(total=len(jobs), desc="gap chains", enabled=progress, unit="chain") as bar:
        for rec in source:
            cur = con.cursor()
            cur.execute("BEGIN IMMEDIATE")
            cur.execute(
                "INSERT OR IGNORE INTO gap_chains VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)",
                (
                    key,
                    rec["chain"],
                    rec["family"],
                    rec["k"],
                    rec["ratio"],
                    rec["ratio_lower"],
                    json.dumps(rec["points"]),
                    json.dumps(rec["certificate"]) if rec["certificate"] else None,
                    rec["seconds"],
                ),
            )
            cur.execute("COMMIT")
            new += 1
            bar.update(1)
    rows = con.execute(
        "SELECT chain, family, k, ratio, ratio_lower, points, certificate FROM gap_chains WHERE run_key = ? "
        "ORDER BY ratio_lower IS NULL, ratio_lower DESC, chain",
        (key,),
    ).fetchall()
    total = con.execute("SELECT COUNT(*) FROM gap_chains WHERE run_key = ?", (key,)).fetchone()[0]
    con.close()
    best = None
    if rows:
        c, f, k, r, rl, pts, cert = rows[0]
        best = {
            "chain": c,
            "family": f,
            "k": k,
            "ratio": r,
            "ratio_lower": rl,
            "certified": cert is not None,
            "points": json.loads(pts),
            "certificate": json.loads(cert) if cert else None,
        }
    return {"run_key": key, "chains": total, "new": new, "best": best, "seconds": time.perf_counter() - t0}
