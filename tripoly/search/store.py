"""The SQLite store of a counterexample search: nothing is lost, nothing is duplicated.

One row per finished trial, one row per counterexample, each trial committed in its own
transaction together with its counterexample (so a crash -- even ``kill -9`` -- leaves
either the whole trial or none of it).  A search is identified by its *run key*: the claim
and every parameter that changes which configurations are drawn; re-running the same
command finds the finished trials of that key and skips them.

Schema::

    runs(key PRIMARY KEY, claim, params JSON, created)
    trials(run_key, trial, seed, outcome, seconds, info JSON, PRIMARY KEY (run_key, trial))
    counterexamples(id PRIMARY KEY, run_key, trial, n, points JSON, shrunk_points JSON,
                    shrunk_n, certificate JSON, UNIQUE (run_key, trial))

Outcomes: ``holds`` (the claim holds on the configuration), ``counterexample``,
``skipped`` (the generator's configuration is outside the claim's scope, e.g. degenerate,
or the claim returned ``None`` or left the trial undecided),
``error`` (an unexpected failure, with the message in ``info``).
"""

from __future__ import annotations

import json
import sqlite3
import time
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

SCHEMA = """
CREATE TABLE IF NOT EXISTS runs (
    key TEXT PRIMARY KEY, claim TEXT NOT NULL, params TEXT NOT NULL, created REAL NOT NULL
);
CREATE TABLE IF NOT EXISTS trials (
    run_key TEXT NOT NULL, trial INTEGER NOT NULL, seed INTEGER NOT NULL,
    outcome TEXT NOT NULL, seconds REAL NOT NULL, info TEXT NOT NULL,
    PRIMARY KEY (run_key, trial)
);
CREATE TABLE IF NOT EXISTS counterexamples (
    id INTEGER PRIMARY KEY AUTOINCREMENT, run_key TEXT NOT NULL, trial INTEGER NOT NULL,
    n INTEGER NOT NULL, points TEXT NOT NULL, shrunk_points TEXT, shrunk_n INTEGER,
    certificate TEXT, UNIQUE (run_key, trial)
);
"""


@dataclass(frozen=True)
class TrialRecord:
    """The outcome of one trial, as written to the store."""

    trial: int
    seed: int
    outcome: str
    seconds: float
    info: dict[str, Any]
    points: list[list[str]] | None = None
    shrunk_points: list[list[str]] | None = None
    certificate: dict[str, Any] | None = None


class Store:
    """A search store in one SQLite file (WAL mode, one transaction per trial)."""

    def __init__(self, path: str | Path) -> None:
        from geometry.errors import InvalidConfiguration

        self.path = Path(path)
        if self.path.is_dir():
            raise InvalidConfiguration(f"store {self.path}: is a directory, not an SQLite file")
        try:
            self.con = sqlite3.connect(str(self.path), timeout=60, isolation_level=None)
            self.con.execute("PRAGMA journal_mode=WAL")
            self.con.execute("PRAGMA synchronous=FULL")
            self.con.executescript(SCHEMA)
        except sqlite3.DatabaseError as e:  # OperationalError included: unreadable, not a database
            raise InvalidConfiguration(f"store {self.path}: cannot be used as a search store ({e})") from None

    def close(self) -> None:
        """Close the connection."""
        self.con.close()

    def __enter__(self) -> Store:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -------------------------------------------------------------- runs
    def ensure_run(self, key: str, claim: str, params: dict[str, Any]) -> None:
        """Record a run key (idempotent)."""
        self.con.execute(
            "INSERT OR IGNORE INTO runs(key, claim, params, created) VALUES (?, ?, ?, ?)",
            (key, claim, json.dumps(params, sort_keys=True), time.time()),
        )

    def finished(self, key: str) -> set[int]:
        """Trial numbers already in the store for this run."""
        return {r[0] for r in self.con.execute("SELECT trial FROM trials WHERE run_key = ?", (key,))}

    # -------------------------------------------------------------- trials
    def record(self, key: str, rec: TrialRecord) -> bool:
        """Write one trial (and its counterexample) atomically; False if already there."""
        cur = self.con.cursor()
        cur.execute("BEGIN IMMEDIATE")
        try:
            cur.execute(
                "INSERT OR IGNORE INTO trials(run_key, trial, seed, outcome, seconds, info) VALUES (?, ?, ?, ?, ?, ?)",
                (key, rec.trial, rec.seed, rec.outcome, rec.seconds, json.dumps(rec.info, sort_keys=True)),
            )
            inserted = cur.rowcount == 1
            if inserted and rec.outcome == "counterexample" and rec.points is not None:
                shrunk = rec.shrunk_points
                cur.execute(
                    "INSERT OR IGNORE INTO counterexamples(run_key, trial, n, points, shrunk_points, shrunk_n, certificate) VALUES (?, ?, ?, ?, ?, ?, ?)",
                    (
                        key,
                        rec.trial,
                        len(rec.points),
                        json.dumps(rec.points),
                        json.dumps(shrunk) if shrunk is not None else None,
                        len(shrunk) if shrunk is not None else None,
                        json.dumps(rec.certificate) if rec.certificate is not None else None,
                    ),
                )
            cur.execute("COMMIT")
        except BaseException:
            cur.execute("ROLLBACK")
            raise
        return inserted

    # -------------------------------------------------------------- queries
    def summary(self, key: str | None = None) -> dict[str, Any]:
        """Counts of trials by outcome, and the counterexamples (per run or overall)."""
        where, args = ("WHERE run_key = ?", (key,)) if key else ("", ())
        outcomes = dict(
            self.con.execute(
                f"SELECT outcome, COUNT(*) FROM trials {where} GROUP BY outcome", args
            ).fetchall()
        )
        n_trials = sum(outcomes.values())
        cex = self.counterexamples(key)
        return {"trials": n_trials, "outcomes": outcomes, "counterexamples": len(cex)}

    def counterexamples(self, key: str | None = None) -> list[dict[str, Any]]:
        """Every counterexample (optionally of one run), smallest shrunk first.

        Each entry holds the trial's ``info`` too: the claim's numbers on the original
        configuration, and under ``shrunk_info`` those on the shrunk one.
        """
        where, args = ("WHERE c.run_key = ?", (key,)) if key else ("", ())
        rows = self.con.execute(
            "SELECT c.run_key, c.trial, c.n, c.points, c.shrunk_points, c.shrunk_n, c.certificate, t.info "
            "FROM counterexamples c LEFT JOIN trials t ON t.run_key = c.run_key AND t.trial = c.trial "
            f"{where} ORDER BY COALESCE(c.shrunk_n, c.n), c.trial",
            args,
        ).fetchall()
        out = []
        for run_key, trial, n, pts, spts, sn, cert, info in rows:
            out.append(
                {
                    "run_key": run_key,
                    "trial": trial,
                    "n": n,
                    "points": json.loads(pts),
                    "shrunk_points": json.loads(spts) if spts else None,
                    "shrunk_n": sn,
                    "certificate": json.loads(cert) if cert else None,
                    "info": json.loads(info) if info else {},
                }
            )
        return out

    def reasons(self, key: str, outcome: str = "skipped") -> dict[str, int]:
        """How many trials of a run with this outcome give each reason (``info["skipped"]``,
        ``info["undecided"]`` or ``info["error"]``), most frequent first."""
        counts: dict[str, int] = {}
        for (info,) in self.con.execute(
            "SELECT info FROM trials WHERE run_key = ? AND outcome = ?", (key, outcome)
        ):
            d = json.loads(info) if info else {}
            why = str(d.get("skipped") or d.get("undecided") or d.get("error") or "no reason given")
            counts[why] = counts.get(why, 0) + 1
        return dict(sorted(counts.items(), key=lambda kv: (-kv[1], kv[0])))

    def runs(self) -> list[dict[str, Any]]:
        """Every run key with its claim and parameters."""
        rows = self.con.execute("SELECT key, claim, params, created FROM runs ORDER BY created").fetchall()
        return [{"key": k, "claim": c, "params": json.loads(p), "created": t} for k, c, p, t in rows]

    def trials(self, key: str) -> Iterable[tuple[int, int, str, float]]:
        """``(trial, seed, outcome, seconds)`` rows of a run, by trial."""
        return self.con.execute(
            "SELECT trial, seed, outcome, seconds FROM trials WHERE run_key = ? ORDER BY trial", (key,)
        ).fetchall()
