"""The search engine: trials in-process, on a local Dask cluster, or on a remote one.

A trial is a pure function of ``(claim, generator, n, d, seed, i)``: it draws the
configuration of :func:`~geometry.generators.trial_seed` ``(seed, i)``, evaluates the
claim, and for a counterexample shrinks it and builds a certificate.  The driver writes each
finished trial to the :class:`~tripoly.search.store.Store` as it arrives, so a search can be
killed at any moment and resumed by running the same command.

Engines: ``workers=1`` runs in this process; ``workers=K`` starts a
``dask.distributed.LocalCluster`` of K single-threaded worker processes; ``scheduler=ADDRESS``
sends trials to a running Dask cluster (``dask scheduler`` / ``dask worker``).  The trial
function and the claim travel to the workers by (cloud)pickle, so a claim defined in a
user's module or notebook works too.
"""

from __future__ import annotations

import hashlib
import json
import os
import time
import traceback
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import Any

from geometry.generators import generate, trial_seed
from tripoly.search.claims import Outcome, SearchClaim, get_claim
from tripoly.search.store import Store, TrialRecord


@dataclass(frozen=True)
class SearchParams:
    """Everything that determines which configurations a search draws."""

    claim: str
    points: int
    dimension: int = 2
    generator: str = "uniform"
    seed: int = 0
    shrink: bool = True
    shrink_seconds: float = 30.0

    def run_key(self) -> str:
        """Identifies the search in the store (shrinking options are not part of it)."""
        core = {
            "claim": self.claim,
            "points": self.points,
            "dimension": self.dimension,
            "generator": self.generator,
            "seed": self.seed,
        }
        return hashlib.sha256(json.dumps(core, sort_keys=True).encode()).hexdigest()[:16]

    def to_json(self) -> dict[str, Any]:
        """Parameters as a dict."""
        return {
            "claim": self.claim,
            "points": self.points,
            "dimension": self.dimension,
            "generator": self.generator,
            "seed": self.seed,
        }


def run_trial(params: SearchParams, trial: int, claim: SearchClaim | None = None) -> TrialRecord:
    """Run one trial (executed on a worker)."""
    c = claim or get_claim(params.claim)
    seed = trial_seed(params.seed, trial)
    t0 = time.perf_counter()
    try:
        A = generate(params.generator, params.points, params.dimension, seed)
        out: Outcome = c.evaluate(A)
    except Exception as e:  # recorded, not lost: the store keeps the message
        return TrialRecord(
            trial,
            seed,
            "error",
            time.perf_counter() - t0,
            {"error": f"{type(e).__name__}: {e}", "where": traceback.format_exc(limit=3)[-500:]},
        )
    if out.holds is None:
        return TrialRecord(trial, seed, "skipped", time.perf_counter() - t0, out.info)
    if out.holds:
        return TrialRecord(trial, seed, "holds", time.perf_counter() - t0, out.info)
    shrunk = A
    cert = out.certificate
    if params.shrink:
        from tripoly.search.shrink import shrink

        def still_fails(B: Any) -> bool:
            o = c.evaluate(B)
            return o.holds is False

        shrunk = shrink(A, still_fails, min_points=c.min_points(A.d), seconds=params.shrink_seconds)
        if shrunk != A:
            o2 = c.evaluate(shrunk)
            cert = o2.certificate or cert
    info = dict(out.info)
    info["shrunk_n"] = shrunk.n
    return TrialRecord(
        trial, seed, "counterexample", time.perf_counter() - t0, info,
        points=A.to_strings(), shrunk_points=shrunk.to_strings(), certificate=cert,
    )  # fmt: skip


@dataclass
class SearchReport:
    """What a search (or a resumed search) did."""

    params: SearchParams
    run_key: str
    new_trials: int
    trials: int
    counterexamples: int
    smallest: dict[str, Any] | None
    seconds: float
    outcomes: dict[str, int] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        """The ``--json`` summary."""
        return {
            "claim": self.params.claim,
            "trials": self.trials,
            "new_trials": self.new_trials,
            "counterexamples": self.counterexamples,
            "smallest": self.smallest,
            "seconds": round(self.seconds, 3),
            "outcomes": self.outcomes,
            "run_key": self.run_key,
        }


def _results_inprocess(
    params: SearchParams, todo: list[int], claim: SearchClaim | None
) -> Iterator[TrialRecord]:
    for i in todo:
        yield run_trial(params, i, claim)


def run_batch(params: SearchParams, trials: list[int], claim: SearchClaim | None = None) -> list[TrialRecord]:
    """Run several trials in one task (amortizes the per-task overhead of Dask)."""
    return [run_trial(params, i, claim) for i in trials]


def _results_dask(
    params: SearchParams, todo: list[int], claim: SearchClaim | None, workers: int, scheduler: str | None
) -> Iterator[TrialRecord]:
    from dask.distributed import Client, LocalCluster, as_completed

    cluster = None
    if scheduler:
        try:
            client = Client(scheduler, timeout="30s")
        except (OSError, TimeoutError, ValueError) as e:
            from geometry.errors import InvalidConfiguration

            raise InvalidConfiguration(f"--scheduler {scheduler}: cannot connect ({e})") from None
    else:
        cluster = LocalCluster(
            n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None, silence_logs=40
        )
        client = Client(cluster)
    try:
        nworkers = max(len(client.scheduler_info().get("workers", {})), workers if not scheduler else 1, 1)
        # small batches: few enough tasks to amortize overhead, enough to balance the load
        size = max(1, min(20, len(todo) // (6 * nworkers)))
        batches = [todo[k : k + size] for k in range(0, len(todo), size)]
        window = 3 * nworkers  # bounded number of tasks in flight keeps memory flat
        it = iter(batches)
        futures = as_completed()
        for b in it:
            futures.add(client.submit(run_batch, params, b, claim, pure=False))
            if futures.count() >= window:
                break
        for fut in futures:
            recs = fut.result()
            nxt = next(it, None)
            if nxt is not None:
                futures.add(client.submit(run_batch, params, nxt, claim, pure=False))
            yield from recs
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def search(
    params: SearchParams,
    trials: int,
    store_path: str,
    workers: int | None = None,
    scheduler: str | None = None,
    claim: SearchClaim | None = None,
    progress: bool | None = None,
    on_record: Callable[[TrialRecord], None] | None = None,
) -> SearchReport:
    """Run (or resume) a search; every trial is committed to the store as it arrives."""
    from tripoly.progress import progress_bar

    t0 = time.perf_counter()
    c = claim or get_claim(params.claim)
    key = params.run_key()
    workers = workers if workers is not None else (os.cpu_count() or 1)
    # bad parameters (too few points for the generator, a planar generator in R^3, ...) are
    # input errors, not trials to record: the first configuration must be drawable
    if trials > 0:
        generate(params.generator, params.points, params.dimension, trial_seed(params.seed, 0))
    with Store(store_path) as store:
        store.ensure_run(key, params.claim, params.to_json())
        done = store.finished(key)
        todo = [i for i in range(trials) if i not in done]
        new = 0
        if todo:
            source = (
                _results_inprocess(params, todo, claim)
                if workers <= 1 and not scheduler
                else _results_dask(params, todo, claim, workers, scheduler)
            )
            with progress_bar(total=len(todo), desc=f"search {c.name}", enabled=progress) as bar:
                for rec in source:
                    if store.record(key, rec):
                        new += 1
                    if on_record:
                        on_record(rec)
                    bar.update(1)
        summ = store.summary(key)
        cex = store.counterexamples(key)
    smallest = None
    if cex:
        best = cex[0]
        smallest = {
            "points": best["shrunk_points"] or best["points"],
            "trial": best["trial"],
            "certificate": best["certificate"],
        }
    return SearchReport(
        params,
        key,
        new,
        summ["trials"],
        summ["counterexamples"],
        smallest,
        time.perf_counter() - t0,
        summ["outcomes"],
    )
