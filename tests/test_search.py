"""The counterexample search: reproducibility, resumption after kill -9, Dask engines."""

from __future__ import annotations

import json
import os
import signal
import socket
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import pytest

from geometry.configuration import PointConfiguration
from geometry.generators import GENERATORS, generate, trial_seed
from tripoly.search import claims as claims_mod
from tripoly.search.claims import Outcome, register
from tripoly.search.engine import SearchParams, run_trial, search
from tripoly.search.shrink import shrink
from tripoly.search.store import Store

BIN = Path(sys.executable).parent


def _outcomes(path: Path, key: str) -> list[tuple[int, int, str]]:
    with Store(path) as st:
        return [(t, s, o) for t, s, o, _ in st.trials(key)]


def test_trial_seeds_are_stable_and_distinct() -> None:
    assert trial_seed(0, 0) == trial_seed(0, 0)
    seeds = {trial_seed(s, i) for s in range(3) for i in range(100)}
    assert len(seeds) == 300
    assert all(0 <= x < 2**63 for x in seeds)


@pytest.mark.parametrize("name", sorted(GENERATORS))
def test_generators_are_reproducible(name: str) -> None:
    A = generate(name, 7, 2, 12345)
    B = generate(name, 7, 2, 12345)
    assert A == B and A.n == 7 and A.d == 2
    assert A.is_full_dimensional


def test_p2_integral_search_finds_six_point_counterexample(tmp_path: Path) -> None:
    # P2 over all triangles is not integral for some 6-point planar sets (TI §2.5)
    p = SearchParams("p2-integral", 6, 2, "uniform", 1, shrink=False)
    rep = search(p, 20, str(tmp_path / "s.sqlite"), workers=1, progress=False)
    assert rep.trials == 20 and rep.new_trials == 20
    assert rep.counterexamples >= 1
    assert rep.smallest is not None
    cert = rep.smallest["certificate"]
    from proofs.verifier import verify

    assert "fractional vertex" in verify(cert)
    # re-running resumes: nothing new, nothing duplicated
    rep2 = search(p, 20, str(tmp_path / "s.sqlite"), workers=1, progress=False)
    assert rep2.new_trials == 0 and rep2.trials == 20 and rep2.counterexamples == rep.counterexamples


def test_convex_positions_satisfy_p2_integrality(tmp_path: Path) -> None:
    # points in convex position: P2 is integral (the polygon case, YY §1)
    p = SearchParams("p2-integral", 6, 2, "convex", 3, shrink=False)
    rep = search(p, 5, str(tmp_path / "c.sqlite"), workers=1, progress=False)
    assert rep.counterexamples == 0 and rep.outcomes == {"holds": 5}


def test_shrinking_keeps_failure_and_minimizes() -> None:
    A = PointConfiguration([[0, 0], [7, 1], [3, 9], [5, 5], [1, 8], [9, 9]])

    def fails(B: PointConfiguration) -> bool:
        return B.n >= 4 and any(p[0] > 4 for p in B.points)

    B = shrink(A, fails, min_points=3)
    assert fails(B) and B.n == 4
    assert all(x.denominator == 1 for p in B.points for x in p)


def test_custom_claim_and_error_outcome(tmp_path: Path) -> None:
    def few(A: PointConfiguration) -> bool:
        return A.n < 5

    register("test-few-points", few)
    p = SearchParams("test-few-points", 5, 2, "uniform", 0, shrink=True, shrink_seconds=5)
    rep = search(p, 3, str(tmp_path / "f.sqlite"), workers=1, progress=False)
    assert rep.counterexamples == 3
    assert rep.smallest is not None
    assert len(rep.smallest["points"]) == 5  # cannot shrink below 5 and still fail

    def boom(A: PointConfiguration) -> Outcome:
        raise RuntimeError("kaput")

    register("test-boom", boom)
    rec = run_trial(SearchParams("test-boom", 5, 2, "uniform", 0), 0)
    assert rec.outcome == "error" and "kaput" in rec.info["error"]
    claims_mod._REGISTRY.pop("test-few-points")
    claims_mod._REGISTRY.pop("test-boom")


def _cli(*args: str, **kw: object) -> subprocess.CompletedProcess[str]:
    return subprocess.run([str(BIN / "tripoly"), *args], capture_output=True, text=True, timeout=600, **kw)  # type: ignore[call-overload]


def test_kill_minus_nine_then_resume(tmp_path: Path) -> None:
    store = tmp_path / "k.sqlite"
    cmd = [str(BIN / "tripoly"), "search", "p2-integral", "--points", "6", "--trials", "80", "--seed", "5",
           "--workers", "1", "--store", str(store), "--json", "--no-shrink"]  # fmt: skip
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    n = 0
    while time.time() < deadline:
        time.sleep(0.3)
        if store.exists():
            try:
                n = sqlite3.connect(str(store)).execute("SELECT COUNT(*) FROM trials").fetchone()[0]
            except sqlite3.OperationalError:
                continue
            if n >= 5:
                break
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert 5 <= n < 80, "the search should have been killed in the middle"
    r = _cli("search", "p2-integral", "--points", "6", "--trials", "80", "--seed", "5", "--workers", "1",
             "--store", str(store), "--json", "--no-shrink")  # fmt: skip
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert out["trials"] == 80 and out["new_trials"] <= 80 - 5
    con = sqlite3.connect(str(store))
    rows = con.execute("SELECT trial, COUNT(*) FROM trials GROUP BY run_key, trial").fetchall()
    assert sorted(t for t, _ in rows) == list(range(80)) and all(c == 1 for _, c in rows)
    ncex = con.execute("SELECT COUNT(*) FROM counterexamples").fetchone()[0]
    nbad = con.execute("SELECT COUNT(*) FROM trials WHERE outcome = 'counterexample'").fetchone()[0]
    assert ncex == nbad == out["counterexamples"]
    # identical to an uninterrupted in-process run
    p = SearchParams("p2-integral", 6, 2, "uniform", 5, shrink=False)
    fresh = tmp_path / "fresh.sqlite"
    search(p, 80, str(fresh), workers=1, progress=False)
    assert _outcomes(store, p.run_key()) == _outcomes(fresh, p.run_key())


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.mark.cluster
def test_real_dask_cluster_matches_in_process(tmp_path: Path) -> None:
    port = _free_port()
    env = dict(os.environ, DASK_DISTRIBUTED__WORKER__DAEMON="False")
    sched = subprocess.Popen([str(BIN / "dask"), "scheduler", "--host", "127.0.0.1", "--port", str(port),
                              "--no-dashboard"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)  # fmt: skip
    workers = []
    try:
        addr = f"tcp://127.0.0.1:{port}"
        for _ in range(2):
            workers.append(subprocess.Popen([str(BIN / "dask"), "worker", addr, "--nthreads", "1", "--no-dashboard",
                                             "--host", "127.0.0.1"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env))  # fmt: skip
        from dask.distributed import Client

        deadline = time.time() + 60
        while True:
            try:
                with Client(addr, timeout="5s") as c:
                    if len(c.scheduler_info()["workers"]) == 2:
                        break
            except OSError:
                pass
            if time.time() > deadline:
                pytest.fail("the Dask cluster did not come up")
            time.sleep(0.5)
        r = _cli("search", "p2-integral", "--points", "6", "--trials", "16", "--seed", "9", "--scheduler", addr,
                 "--store", str(tmp_path / "d.sqlite"), "--json", "--no-shrink")  # fmt: skip
        assert r.returncode == 0, r.stderr
        p = SearchParams("p2-integral", 6, 2, "uniform", 9, shrink=False)
        search(p, 16, str(tmp_path / "i.sqlite"), workers=1, progress=False)
        assert _outcomes(tmp_path / "d.sqlite", p.run_key()) == _outcomes(tmp_path / "i.sqlite", p.run_key())
        assert json.loads(r.stdout)["trials"] == 16
    finally:
        for w in workers:
            w.kill()
        sched.kill()


@pytest.mark.cluster
def test_local_cluster_two_workers_matches_in_process(tmp_path: Path) -> None:
    p = SearchParams("p2-integral", 6, 2, "uniform", 11, shrink=False)
    search(p, 12, str(tmp_path / "a.sqlite"), workers=2, progress=False)
    search(p, 12, str(tmp_path / "b.sqlite"), workers=1, progress=False)
    assert _outcomes(tmp_path / "a.sqlite", p.run_key()) == _outcomes(tmp_path / "b.sqlite", p.run_key())


def test_cli_show_and_bad_input(tmp_path: Path) -> None:
    store = tmp_path / "s.sqlite"
    r = _cli(
        "search",
        "p2-integral",
        "--points",
        "5",
        "--trials",
        "3",
        "--workers",
        "1",
        "--store",
        str(store),
        "--json",
    )
    assert r.returncode == 0, r.stderr
    r = _cli("search", "show", str(store), "--json")
    assert r.returncode == 0 and json.loads(r.stdout)[0]["trials"] == 3
    r = _cli("search", "no-such-claim", "--store", str(store))
    assert r.returncode == 2 and "unknown claim" in r.stderr and "Traceback" not in r.stderr
    r = _cli("search", "p2-integral", "--generator", "nope", "--store", str(store))
    assert r.returncode == 2 and "unknown generator" in r.stderr


def test_builtin_claims_on_known_instances() -> None:
    from geometry.named import pentagon_center
    from tripoly.search.claims import claims, get_claim

    names = set(claims())
    assert {"p2-integral", "p2-fine-integral", "p0-equals-p1", "p2-strictly-in-p0", "conjecture-1",
            "lp-integral-mwt", "heuristics-imply-lp-integral", "edge-cuts-integral"} <= names  # fmt: skip
    A = pentagon_center()
    # TI §2.5: P2 of pentagon+center has the half-integral vertex; fine P2 too (12 vertices, 11 integral)
    assert get_claim("p2-integral").evaluate(A).holds is False
    assert get_claim("p2-fine-integral").evaluate(A).holds is False
    assert get_claim("p0-equals-p1").evaluate(A).holds is True
    assert get_claim("p2-strictly-in-p0").evaluate(A).holds is True
    out = get_claim("conjecture-1").evaluate(A)
    assert out.holds is True and out.info["max_excess"] == "0"
    H = PointConfiguration([[t, t * t] for t in range(7)])  # a convex heptagon, small integers
    assert get_claim("lp-integral-mwt").evaluate(H).holds is True  # YY §1: polygons are integral
    # KITT §3.1: the convex heptagon has fractional vertices with all cuts, but its MWT LP
    # optimum is integral (the polygon case)
    assert get_claim("edge-cuts-integral").evaluate(H).holds is True


def test_bad_search_parameters_and_stores_are_input_errors(tmp_path: Path) -> None:
    """Too few points, a planar generator in R^3, a directory or a non-database as the store,
    an unreachable scheduler: exit 2 with one line, and no store is created or filled."""
    from tripoly import cli

    store = tmp_path / "s.sqlite"
    base = ["search", "p2-integral", "--trials", "2", "--workers", "1", "--store"]
    assert cli.main([*base, str(store), "--points", "2"]) == 2
    assert cli.main([*base, str(store), "--points", "6", "--generator", "circle", "--dimension", "3"]) == 2
    assert not store.exists()
    assert cli.main([*base, str(tmp_path), "--points", "6"]) == 2
    text = tmp_path / "t.txt"
    text.write_text("not a database\n")
    assert cli.main([*base, str(text), "--points", "6"]) == 2


def test_search_list_stands_alone(capsys: pytest.CaptureFixture[str]) -> None:
    from tripoly import cli

    assert cli.main(["search", "--list", "--json"]) == 0
    listed = json.loads(capsys.readouterr().out)
    assert {"p2-integral", "edge-cuts-integral", "p0-equals-p1"} <= {c["claim"] for c in listed}
    assert cli.main(["search"]) == 2 and "a claim is required" in capsys.readouterr().err
