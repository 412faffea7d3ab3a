"""The search engine: trials in-process, on a local Dask cluster, or on a remote one.

A trial is a pure function of ``(claim, generator, n, d, seed, i)``: it draws the
configuration of :func:`~geometry.generators.trial_seed` ``(seed, i)``, evaluates the
claim, and for a counterexample shrinks it and builds a certificate.  The driver writes each
finished trial to the :class:`~tripoly.search.store.Store` as it arrives, so a search can be
killed at any moment and resumed by running the same command.

Engines: ``workers=1`` (the default) runs in this process; ``workers=K`` starts a
``dask.distributed.LocalCluster`` of K single-threaded worker processes; ``scheduler=ADDRESS``
sends trials to a running Dask cluster (``dask scheduler`` / ``dask worker``).  The trial
function and the claim travel to the workers by (cloud)pickle, so a claim defined in a
user's module or notebook works too.

Nothing is stored that is not a counterexample: a claim's ``None`` is a skipped trial, a
shrunk configuration is re-checked (claim and certificate) before it is written, and
shrinking stays inside the scope (:meth:`SearchParams.scope`).

Examples
--------
>>> import tempfile, os
>>> from tripoly.search.claims import register
>>> _ = register("doc-five", lambda A: None if A.n < 5 else A.n > 5)
>>> with tempfile.TemporaryDirectory() as d:
...     rep = search(SearchParams("doc-five", points=5, trials=3, store=os.path.join(d, "s.sqlite")),
...                  progress=False)
>>> rep.trials, rep.counterexamples, rep.outcomes
(3, 3, {'counterexample': 3})
"""

from __future__ import annotations

import hashlib
import json
import time
import traceback
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any

from geometry.generators import generate, trial_seed
from tripoly.search.claims import ClaimError, Outcome, SearchClaim, get_claim
from tripoly.search.store import Store, TrialRecord


@dataclass(frozen=True)
class SearchParams:
    """A search, with the names of the command line's options.

    ``tripoly search CLAIM --points N --dimension D --generator G --seed S --trials T
    --store FILE --workers K --scheduler ADDR --no-shrink --shrink-seconds X
    --allow-degenerate`` is ``search(SearchParams(CLAIM, points=N, dimension=D,
    generator=G, seed=S, trials=T, store=FILE, workers=K, scheduler=ADDR, shrink=False,
    shrink_seconds=X, allow_degenerate=True))``.

    Attributes
    ----------
    claim : str
        A registered claim, ``path/to/file.py:function`` or ``module:function``.
    points, dimension : int
        Size and dimension of the drawn configurations.
    generator : str
        One of :data:`geometry.generators.GENERATORS`.
    seed : int
        Trial ``i`` draws from :func:`~geometry.generators.trial_seed` ``(seed, i)``.
    shrink : bool
        Shrink counterexamples (delete points, simplify coordinates) before storing them.
    shrink_seconds : float
        Time budget of one shrink.
    trials : int
        Trials ``0 .. trials-1`` are run (finished ones are read from the store).
    store : str
        The SQLite file.
    workers : int
        1 (default) runs in this process; K > 1 starts a local Dask cluster of K processes.
    scheduler : str, optional
        Address of a running Dask scheduler (``tcp://HOST:PORT``).
    allow_degenerate : bool
        Let shrinking leave the scope (the generator's guarantees and the claim's
        assumptions, e.g. general position); off by default.

    Only ``claim``, ``points``, ``dimension``, ``generator`` and ``seed`` decide which
    configurations are drawn; they form the run key of the store.

    Examples
    --------
    >>> p = SearchParams("p2-integral", points=6, trials=10, store="s.sqlite")
    >>> p.trials, p.workers, p.run_key() == SearchParams("p2-integral", 6).run_key()
    (10, 1, True)
    """

    claim: str
    points: int
    dimension: int = 2
    generator: str = "uniform"
    seed: int = 0
    shrink: bool = True
    shrink_seconds: float = 30.0
    trials: int = 100
    store: str = "tripoly-search.sqlite"
    workers: int = 1
    scheduler: str | None = None
    allow_degenerate: bool = False

    def run_key(self) -> str:
        """Identifies the search in the store (shrinking and engine options are not part of it)."""
        return hashlib.sha256(json.dumps(self.to_json(), sort_keys=True).encode()).hexdigest()[:16]

    def to_json(self) -> dict[str, Any]:
        """The parameters that decide which configurations are drawn, as a dict."""
        return {
            "claim": self.claim,
            "points": self.points,
            "dimension": self.dimension,
            "generator": self.generator,
            "seed": self.seed,
        }

    def scope(self, claim: SearchClaim) -> tuple[str, ...]:
        """The properties shrinking keeps: the generator's guarantees and the claim's assumptions."""
        from geometry.generators import GUARANTEES

        return tuple(dict.fromkeys([*GUARANTEES.get(self.generator, ()), *claim.assumes]))


def _error(trial: int, seed: int, t0: float, message: str, where: str = "") -> TrialRecord:
    info = {"error": message}
    if where:
        info["where"] = where
    return TrialRecord(trial, seed, "error", time.perf_counter() - t0, info)


def check_counterexample(
    claim: SearchClaim, B: Any, check_assumptions: bool = True
) -> tuple[Outcome | None, str]:
    """Re-check that ``B`` is a counterexample: ``(outcome, certificate_check)``.

    The claim is evaluated again on ``B`` and must return ``holds=False``; a certificate
    must be of ``B`` itself and is re-verified by the independent verifier
    (:func:`proofs.verifier.verify`, :mod:`proofs.verify_search`).  Returns ``(None,
    reason)`` when ``B`` is not a counterexample or its certificate is rejected;
    otherwise the outcome and what the certificate check said.
    """
    from geometry.errors import CertificateRejected, MalformedCertificate

    try:
        o = claim.evaluate(B, check_assumptions=check_assumptions)
    except Exception as e:
        return None, f"re-evaluation failed: {type(e).__name__}: {e}"
    if o.holds is not False:
        return (
            None,
            f"re-evaluation gave holds={o.holds} ({o.info.get('skipped') or o.info.get('undecided') or ''})",
        )
    cert = o.certificate
    if cert is None:
        return o, "no certificate (the claim gives none)"
    conf = cert.get("configuration")
    if isinstance(conf, dict) and conf.get("points") != B.to_strings():
        return None, "the certificate is not of this configuration"
    from proofs.verifier import verify

    try:
        return o, "verified: " + verify(cert)
    except MalformedCertificate as e:
        if "no verifier" in str(e):
            return o, f"no independent verifier for {cert.get('claim')} (the claim's exact computation only)"
        return None, f"certificate malformed: {e}"
    except CertificateRejected as e:
        return None, f"certificate rejected: {e}"


def run_trial(params: SearchParams, trial: int, claim: SearchClaim | None = None) -> TrialRecord:
    """Run one trial (executed on a worker).

    A counterexample is shrunk inside the scope (:meth:`SearchParams.scope`): every
    candidate keeps each property of the scope that the drawn configuration has (unless
    ``allow_degenerate``) and must still fail the claim.  The shrunk configuration is then
    re-checked -- the claim again and its certificate by the independent verifier
    (:func:`check_counterexample`) -- and replaced by the original when that fails.  The
    original counterexample is re-checked the same way; one whose certificate is rejected
    is recorded as ``error``, never as a counterexample.  ``info`` holds the claim's
    numbers on the original configuration and, under ``shrunk_info``, on the stored one.
    """
    from geometry.generators import scope_violations

    c = claim or get_claim(params.claim)
    seed = trial_seed(params.seed, trial)
    t0 = time.perf_counter()
    try:
        A = generate(params.generator, params.points, params.dimension, seed)
        out: Outcome = c.evaluate(A)
    except ClaimError as e:
        return _error(trial, seed, t0, str(e))
    except Exception as e:  # recorded, not lost: the store keeps the message
        return _error(trial, seed, t0, f"{type(e).__name__}: {e}", traceback.format_exc(limit=3)[-500:])
    if out.holds is None:
        return TrialRecord(trial, seed, "skipped", time.perf_counter() - t0, out.info)
    if out.holds:
        return TrialRecord(trial, seed, "holds", time.perf_counter() - t0, out.info)
    scope = params.scope(c)
    kept = [p for p in scope if p not in scope_violations(A, scope)]
    first, first_check = check_counterexample(c, A)
    if first is None:
        return _error(trial, seed, t0, f"the counterexample did not re-check: {first_check}")
    shrunk, result, cert_check = A, first, first_check
    info: dict[str, Any] = dict(out.info)
    if params.shrink:
        from tripoly.search.shrink import shrink

        strict = not params.allow_degenerate

        def still_fails(B: Any) -> bool:
            if strict and scope_violations(B, kept):
                return False
            try:
                return c.evaluate(B, check_assumptions=strict).holds is False
            except Exception:  # a predicate crashing on B does not make B a counterexample
                return False

        B = shrink(A, still_fails, min_points=c.min_points(A.d), seconds=params.shrink_seconds)
        if B != A:
            o2, check2 = check_counterexample(c, B, check_assumptions=strict)
            if o2 is None:
                info["shrink_rejected"] = check2
            else:
                shrunk, result, cert_check = B, o2, check2
    info["shrunk_n"] = shrunk.n
    info["shrunk_info"] = result.info
    info["scope"] = kept
    info["certificate_check"] = cert_check
    if params.allow_degenerate:
        info["degenerate"] = scope_violations(shrunk, kept)
    return TrialRecord(
        trial, seed, "counterexample", time.perf_counter() - t0, info,
        points=A.to_strings(), shrunk_points=shrunk.to_strings(), certificate=result.certificate,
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
    skipped: dict[str, int] = field(default_factory=dict)
    errors: dict[str, int] = field(default_factory=dict)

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
            "skipped": self.skipped,
            "errors": self.errors,
            "run_key": self.run_key,
        }


def _time_up(deadline: float | None, seconds: float | None) -> None:
    if deadline is not None and time.monotonic() >= deadline:
        from tripoly.timelimit import TimeLimitReached

        raise TimeLimitReached(f"the search did not finish in {seconds:g} s", seconds or 0.0)


def _results_inprocess(
    params: SearchParams, todo: list[int], claim: SearchClaim | None, deadline: float | None = None,
    seconds: float | None = None,
) -> Iterator[TrialRecord]:  # fmt: skip
    for i in todo:
        _time_up(deadline, seconds)
        yield run_trial(params, i, claim)


def run_batch(params: SearchParams, trials: list[int], claim: SearchClaim | None = None) -> list[TrialRecord]:
    """Run several trials in one task (amortizes the per-task overhead of Dask)."""
    return [run_trial(params, i, claim) for i in trials]


@contextmanager
def dask_client(workers: int = 1, scheduler: str | None = None) -> Iterator[Any]:
    """A :class:`dask.distributed.Client`: of the running cluster at ``scheduler``
    (``tcp://HOST:PORT``, exit 2 when it cannot be reached), or of a LocalCluster of
    ``workers`` single-threaded processes; both are closed on exit.  Shared by the search,
    the gap hunt and the orbit engine."""
    from dask.distributed import Client, LocalCluster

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
        yield client
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def wait_first(
    client: Any, pending: set[Any], deadline: float | None, time_up: Callable[[], None]
) -> tuple[set[Any], set[Any]]:
    """``(done, pending)`` once a future of ``pending`` finishes; past ``deadline`` the pending
    futures are cancelled and ``time_up()`` raises the caller's time-limit error."""
    from dask.distributed import wait

    timeout = None if deadline is None else max(0.01, deadline - time.monotonic())
    try:
        done, rest = wait(pending, timeout=timeout, return_when="FIRST_COMPLETED")
    except TimeoutError:
        done, rest = set(), pending
    if not done:
        client.cancel(list(rest))
        time_up()
    return set(done), set(rest)


def _results_dask(
    params: SearchParams, todo: list[int], claim: SearchClaim | None, workers: int, scheduler: str | None,
    deadline: float | None = None, seconds: float | None = None,
) -> Iterator[TrialRecord]:  # fmt: skip
    with dask_client(workers, scheduler) as client:
        nworkers = max(len(client.scheduler_info().get("workers", {})), workers if not scheduler else 1, 1)
        # small batches: few enough tasks to amortize overhead, enough to balance the load
        size = max(1, min(20, len(todo) // (6 * nworkers)))
        batches = [todo[k : k + size] for k in range(0, len(todo), size)]
        window = 3 * nworkers  # bounded number of tasks in flight keeps memory flat
        it = iter(batches)
        pending = set()
        for b in it:
            pending.add(client.submit(run_batch, params, b, claim, pure=False))
            if len(pending) >= window:
                break
        while pending:
            done, pending = wait_first(client, pending, deadline, lambda: _time_up(deadline, seconds))
            for fut in done:
                recs = fut.result()
                nxt = next(it, None)
                if nxt is not None:
                    pending.add(client.submit(run_batch, params, nxt, claim, pure=False))
                yield from recs


def search(
    params: SearchParams,
    trials: int | None = None,
    store: str | None = None,
    workers: int | None = None,
    scheduler: str | None = None,
    claim: SearchClaim | None = None,
    progress: bool | None = None,
    on_record: Callable[[TrialRecord], None] | None = None,
    max_seconds: float | None = None,
) -> SearchReport:
    """Run (or resume) a search; every trial is committed to the store as it arrives.

    Parameters
    ----------
    params : SearchParams
        The search; ``trials``, ``store``, ``workers`` and ``scheduler`` given here
        override the fields of the same name.
    claim : SearchClaim, optional
        The claim object (default: ``get_claim(params.claim)``).
    progress : bool, optional
        ``None`` (default) shows a bar on an interactive stderr, ``False`` never.
    on_record : callable, optional
        Called with each new :class:`~tripoly.search.store.TrialRecord`.
    max_seconds : float, optional
        Stop with :class:`tripoly.timelimit.TimeLimitReached` once this much wall time has
        passed: checked between trials in this process (a running trial finishes), and
        while waiting for the Dask workers (pending trials are cancelled).  Finished
        trials stay in the store.  ``tripoly search --max-seconds`` with one worker runs
        the whole search in a child process instead, stopped exactly at the limit.

    Returns
    -------
    SearchReport
    """
    from tripoly.progress import progress_bar

    t0 = time.perf_counter()
    trials = params.trials if trials is None else trials
    store = params.store if store is None else store
    workers = params.workers if workers is None else workers
    scheduler = params.scheduler if scheduler is None else scheduler
    c = claim or get_claim(params.claim)
    key = params.run_key()
    # bad parameters (too few points for the generator, a planar generator in R^3, ...) are
    # input errors, not trials to record: the first configuration must be drawable
    if trials > 0:
        generate(params.generator, params.points, params.dimension, trial_seed(params.seed, 0))
    counts: dict[str, int] = {}
    with Store(store) as st:
        st.ensure_run(key, params.claim, params.to_json())
        done = st.finished(key)
        todo = [i for i in range(trials) if i not in done]
        new = 0
        if todo:
            deadline = None if max_seconds is None else time.monotonic() + max_seconds
            source = (
                _results_inprocess(params, todo, claim, deadline, max_seconds)
                if workers <= 1 and not scheduler
                else _results_dask(params, todo, claim, workers, scheduler, deadline, max_seconds)
            )
            with progress_bar(
                total=len(todo), desc=f"search {c.name}", enabled=progress, unit="trial"
            ) as bar:
                for rec in source:
                    if st.record(key, rec):
                        new += 1
                    counts[rec.outcome] = counts.get(rec.outcome, 0) + 1
                    if on_record:
                        on_record(rec)
                    bar.update(1)
                    bar.set_postfix(counts)
        summ = st.summary(key)
        cex = st.counterexamples(key)
        skipped = st.reasons(key, "skipped")
        errors = st.reasons(key, "error")
    smallest = None
    if cex:
        best = cex[0]
        smallest = {
            "points": best["shrunk_points"] or best["points"],
            "original_points": best["points"],
            "trial": best["trial"],
            "certificate": best["certificate"],
            "info": {k: v for k, v in best["info"].items() if k != "shrunk_info"},
            "shrunk_info": best["info"].get("shrunk_info"),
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
        skipped,
        errors,
    )
