"""``tripoly search gap``: hunt for large integrality gaps of the MWT LP (YY §5).

The LP is the Dantzig-Hoffman-Hu LP over the empty triangles with the Yousefi-Young cost
(half the length for interior edges, the full length on the hull); the MWT is its integer
optimum (both by :func:`formulations.solve.solve`, HiGHS with ``mip_rel_gap = 0``).  Local
search over point positions: start from the k-gon + center (rational points near the
regular k-gon), move one point by a small random rational step, keep the move when the
ratio MWT / LP grows.  Known values: 13-gon + center about 1.0019, 17-gon + center about
1.0066.  Each improvement is committed to the store (table ``gap``), and a re-run resumes
from the best instance found so far.
"""

from __future__ import annotations

import json
import random
import time
from fractions import Fraction
from typing import Any

from geometry.configuration import PointConfiguration
from geometry.errors import InvalidConfiguration

SCHEMA = """
CREATE TABLE IF NOT EXISTS gap (
    run_key TEXT NOT NULL, step INTEGER NOT NULL, ratio REAL NOT NULL, lp REAL NOT NULL,
    mwt REAL NOT NULL, points TEXT NOT NULL, PRIMARY KEY (run_key, step)
);
"""


def gap_of(A: PointConfiguration) -> tuple[float, float, float]:
    """``(ratio, lp, mwt)`` for a planar configuration."""
    from formulations.solve import solve

    lp = solve(A, formulation=2, objective="weight", fine=True, lp_only=True)
    ip = solve(A, formulation=2, objective="weight", fine=True)
    if lp.lp_value is None or ip.value_float is None:
        raise InvalidConfiguration("the LP or the IP did not solve")
    return ip.value_float / lp.lp_value, lp.lp_value, ip.value_float


def certify_gap(A: PointConfiguration) -> dict[str, Any]:
    """The guarantees behind a reported ratio: the LP re-solved and certified exactly
    (:func:`proofs.lp_certificates.triangle_lp`, value an exact sum of square roots) and the
    MWT's proof status from :func:`formulations.solve.solve` (``"exact"``,
    ``"certified-bound"`` or ``"float"``).  The ratio is proven when both are."""
    from formulations.solve import solve
    from proofs.lp_certificates import triangle_lp

    T = triangle_lp(A)
    ip = solve(A, formulation=2, objective="weight", fine=True)
    lp_ok = bool(T.lp.optimal and T.lp.value is not None)
    out: dict[str, Any] = {
        "lp_certified": lp_ok,
        "lp_exact": float(T.lp.value) if lp_ok and T.lp.value is not None else None,
        "mwt_guarantee": ip.guarantee,
        "mwt_optimal": bool(ip.optimal),
    }
    out["ratio_proven"] = bool(lp_ok and ip.optimal and ip.guarantee in ("exact", "certified-bound"))
    return out


def _move(A: PointConfiguration, rng: random.Random, scale: Fraction) -> PointConfiguration:
    pts = [list(p) for p in A.points]
    i = rng.randrange(len(pts))
    for j in range(2):
        pts[i][j] += scale * Fraction(rng.randrange(-100, 101), 100)
        pts[i][j] = pts[i][j].limit_denominator(10**4)
    return PointConfiguration(pts, name=A.name)


def gap_search(
    k: int = 13, steps: int = 200, seed: int = 0, store: str | None = None, progress: bool | None = None
) -> dict[str, Any]:
    """Local search for a large MWT / LP ratio from the k-gon + center."""
    import sqlite3

    from geometry.named import polygon_center
    from tripoly.progress import progress_bar

    t0 = time.perf_counter()
    key = f"gap-k{k}-seed{seed}"
    con = sqlite3.connect(store, isolation_level=None) if store else None
    A = polygon_center(k)
    start = 0
    if con is not None:
        con.executescript(SCHEMA)
        row = con.execute(
            "SELECT step, points FROM gap WHERE run_key = ? ORDER BY ratio DESC, step LIMIT 1", (key,)
        ).fetchone()
        last = con.execute("SELECT MAX(step) FROM gap WHERE run_key = ?", (key,)).fetchone()[0]
        if row:
            A = PointConfiguration(json.loads(row[1]), name=A.name)
            start = (last or 0) + 1
    best = gap_of(A)
    rng = random.Random(f"{seed}:{start}")
    scale = Fraction(1, 50)
    with progress_bar(total=max(steps - start, 0), desc=f"gap k={k}", enabled=progress) as bar:
        for step in range(start, steps):
            try:
                B = _move(A, rng, scale)
                if not B.in_general_position:
                    continue
                g = gap_of(B)
            except InvalidConfiguration:
                continue
            finally:
                bar.update(1)
            if g[0] > best[0]:
                A, best = B, g
                if con is not None:
                    con.execute(
                        "INSERT OR REPLACE INTO gap VALUES (?, ?, ?, ?, ?, ?)",
                        (key, step, g[0], g[1], g[2], json.dumps(B.to_strings())),
                    )
            if con is not None and step == steps - 1:
                con.execute(
                    "INSERT OR IGNORE INTO gap VALUES (?, ?, ?, ?, ?, ?)",
                    (key, step, best[0], best[1], best[2], json.dumps(A.to_strings())),
                )
    if con is not None:
        con.close()
    guarantees = certify_gap(A)
    return {
        **guarantees,
        "ratio": best[0],
        "lp": best[1],
        "mwt": best[2],
        "n": A.n,
        "points": A.to_strings(),
        "steps": steps,
        "k": k,
        "seconds": time.perf_counter() - t0,
    }
