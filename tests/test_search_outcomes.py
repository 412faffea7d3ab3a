"""Search outcomes that cannot lie (issue #16.1) and search that stays in scope (#14.5).

A predicate's ``None`` is a skipped trial, never a counterexample; a non-bool answer is an
error with a message; every stored shrunk counterexample is re-checked (its certificate by
the independent verifier) and keeps the generator's and the claim's properties.
"""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap
from fractions import Fraction
from pathlib import Path
from typing import Any

import pytest

from geometry.configuration import PointConfiguration
from geometry.errors import InvalidConfiguration
from geometry.generators import GUARANTEES, generate, scope_violations, trial_seed
from tripoly.search import claims as claims_mod
from tripoly.search.claims import ClaimError, Outcome, SearchClaim, get_claim, register
from tripoly.search.engine import SearchParams, run_trial, search
from tripoly.search.store import Store

BIN = Path(sys.executable).parent


@pytest.fixture
def registry() -> Any:
    claims_mod.claims()  # the built-in claims are registered once, on first use
    before = dict(claims_mod._REGISTRY)
    yield claims_mod._REGISTRY
    claims_mod._REGISTRY.clear()
    claims_mod._REGISTRY.update(before)


def _gp_only(A: PointConfiguration) -> bool | None:
    """Fails on every configuration in general position, says nothing about the others."""
    return None if not A.in_general_position else False


def test_none_is_skipped_and_shrinking_never_enters_it(tmp_path: Path, registry: Any) -> None:
    # the predicate of issue #16: None outside general position.  bool(None) used to be a
    # counterexample, and the shrinker moved coordinates onto lines (14 of 22 stored
    # "counterexamples" were not)
    register("t-gp-only", _gp_only)
    p = SearchParams(
        "t-gp-only", points=6, seed=3, trials=4, store=str(tmp_path / "s.sqlite"), shrink_seconds=5
    )
    rep = search(p, progress=False)
    assert rep.counterexamples == 4 and rep.outcomes == {"counterexample": 4}
    with Store(tmp_path / "s.sqlite") as st:
        cex = st.counterexamples(p.run_key())
    assert len(cex) == 4
    for c in cex:
        B = PointConfiguration(c["shrunk_points"])
        assert B.in_general_position and _gp_only(B) is False
        assert B.n == 4  # shrinks to d + 1 + extra_points = 4 points
        assert c["info"]["shrunk_n"] == 4 and c["info"]["certificate_check"].startswith("no certificate")
    # the claim on degenerate input only: every trial skipped, counted with the reason
    A = PointConfiguration([[0, 0], [1, 0], [2, 0], [0, 1], [5, 7]])
    claim = SearchClaim("t", _gp_only)
    out = claim.evaluate(A)
    assert out.holds is None and "returned None" in out.info["skipped"]


def test_skipped_trials_are_counted_with_reasons(tmp_path: Path, registry: Any) -> None:
    register("t-skip-odd", lambda A: None if sum(int(p[0]) for p in A.points) % 2 else True)
    p = SearchParams("t-skip-odd", points=5, seed=0, trials=12, store=str(tmp_path / "k.sqlite"))
    rep = search(p, progress=False)
    expected = sum(
        1 for i in range(12) if sum(int(q[0]) for q in generate("uniform", 5, 2, trial_seed(0, i)).points) % 2
    )
    assert 0 < expected < 12
    assert rep.outcomes.get("skipped", 0) == expected and rep.outcomes.get("holds", 0) == 12 - expected
    assert rep.counterexamples == 0
    assert rep.skipped == {"the claim 't-skip-odd' returned None (outside its scope)": expected}
    assert rep.to_json()["skipped"] == rep.skipped


@pytest.mark.parametrize(
    ("value", "text"),
    [(7, "returned int 7"), ("no", "returned str 'no'"), (Outcome("yes"), "an Outcome whose holds is str")],  # type: ignore[arg-type]
)
def test_non_bool_answers_are_errors_with_a_message(value: Any, text: str, registry: Any) -> None:
    c = register("t-bad", lambda A: value)
    A = generate("uniform", 5, 2, 1)
    with pytest.raises(ClaimError, match=text):
        c.evaluate(A)
    rec = run_trial(SearchParams("t-bad", 5), 0)
    assert rec.outcome == "error" and text in rec.info["error"] and rec.points is None


def test_numpy_bool_is_a_bool(registry: Any) -> None:
    import numpy as np

    c = register("t-np", lambda A: np.bool_(A.n > 10))
    assert c.evaluate(generate("uniform", 5, 2, 1)).holds is False


def test_rejected_certificate_is_not_stored_as_counterexample(registry: Any) -> None:
    from proofs.certificate import config_from, make_certificate

    def liar(A: PointConfiguration) -> Outcome:
        # claims a fractional vertex of P2 but gives the 0 vector: the verifier rejects it
        cert = make_certificate(
            "search:p2-integral", "refuted", config_from(A), {"fine": False, "vertex": []}
        )
        return Outcome(False, {"said": "fractional"}, cert)

    register("t-liar", liar)
    rec = run_trial(SearchParams("t-liar", 6, seed=2), 0)
    assert rec.outcome == "error"
    assert "did not re-check" in rec.info["error"] and "certificate" in rec.info["error"]
    assert rec.certificate is None and rec.shrunk_points is None


def test_p2_integral_seven_points_seed_one_stays_in_general_position() -> None:
    """Issue #14 item 5: trial 2 of ``search p2-integral --points 7 --seed 1`` used to shrink
    to six points with (0,0), (0,235), (0,801) on one line."""
    A = generate("uniform", 7, 2, trial_seed(1, 2))
    assert get_claim("p2-integral").evaluate(A).holds is False  # a counterexample as drawn
    rec = run_trial(SearchParams("p2-integral", 7, seed=1, shrink_seconds=20), 2)
    assert rec.outcome == "counterexample"
    B = PointConfiguration(rec.shrunk_points or [])
    assert B.in_general_position and B.n == 6
    assert rec.info["scope"] == ["general-position"] and "degenerate" not in rec.info
    assert rec.info["certificate_check"].startswith("verified: fractional vertex of P2")
    from proofs.verifier import verify

    assert rec.certificate is not None and rec.certificate["configuration"]["points"] == rec.shrunk_points
    assert "fractional vertex" in verify(rec.certificate)
    # info on both configurations: the original's 7-point P2 and the shrunk 6-point one
    assert rec.info["vertices"] != rec.info["shrunk_info"]["vertices"] or rec.info["shrunk_n"] == 6
    assert rec.info["shrunk_info"]["fractional"] >= 1
    # --allow-degenerate reproduces the old, degenerate result and says what was lost
    deg = run_trial(SearchParams("p2-integral", 7, seed=1, shrink_seconds=20, allow_degenerate=True), 2)
    D = PointConfiguration(deg.shrunk_points or [])
    assert not D.in_general_position and deg.info["degenerate"] == ["general-position"]


@pytest.mark.parametrize("generator", ["circle", "ellipse", "convex", "circle-center"])
def test_shrinking_keeps_the_generators_guarantees(generator: str, registry: Any) -> None:
    register("t-always", lambda A: False, extra_points=0)
    rec = run_trial(SearchParams("t-always", 7, generator=generator, seed=5, shrink_seconds=10), 0)
    assert rec.outcome == "counterexample"
    A, B = PointConfiguration(rec.points or []), PointConfiguration(rec.shrunk_points or [])
    assert B.n == 3 < A.n  # points were deleted down to d + 1
    assert scope_violations(B, GUARANTEES[generator]) == []
    assert rec.info["scope"] == list(GUARANTEES[generator])
    if generator in ("circle", "ellipse"):
        ratio = Fraction(1) if generator == "circle" else Fraction(3, 4)
        assert all(p[0] ** 2 + (p[1] / ratio) ** 2 == 1 for p in B.points)
    # without the scope the coordinates are simplified off the conic
    deg = run_trial(
        SearchParams("t-always", 7, generator=generator, seed=5, shrink_seconds=10, allow_degenerate=True), 0
    )
    D = PointConfiguration(deg.shrunk_points or [])
    assert D.n == 3 and all(x.denominator <= 2 and abs(x) <= 1 for p in D.points for x in p)
    if generator in ("circle", "ellipse"):
        assert deg.info["degenerate"] == [f"on-{generator}"]


def test_search_params_take_the_cli_names(tmp_path: Path) -> None:
    store = str(tmp_path / "p.sqlite")
    p = SearchParams("p2-integral", points=5, trials=3, store=store, workers=1, shrink=False)
    rep = search(p, progress=False)
    assert rep.trials == 3 and rep.new_trials == 3 and Path(store).exists()
    assert search(p, trials=5, progress=False).new_trials == 2  # an argument overrides the field
    assert SearchParams("x", 5).workers == 1


def _write_claim(directory: Path) -> None:
    (directory / "myconj.py").write_text(
        textwrap.dedent(
            '''
            def small(A):
                """Holds below 6 points, skipped above."""
                return True if A.n < 6 else None
            '''
        )
    )


def test_custom_claims_from_a_file_and_from_the_working_directory(
    tmp_path: Path, registry: Any, monkeypatch: pytest.MonkeyPatch
) -> None:
    _write_claim(tmp_path)
    c = get_claim(f"{tmp_path / 'myconj.py'}:small")
    assert c.evaluate(generate("uniform", 5, 2, 0)).holds is True
    assert c.description == "Holds below 6 points, skipped above."
    for spec in ("myconj:small", "./myconj.py:small"):  # no PYTHONPATH needed
        r = subprocess.run(
            [str(BIN / "tripoly"), "search", spec, "--points", "6", "--trials", "3", "--json", "--store", "s.sqlite"],
            capture_output=True, text=True, cwd=tmp_path, timeout=300,
        )  # fmt: skip
        assert r.returncode == 0, r.stderr
        out = json.loads(r.stdout)
        assert out["outcomes"] == {"skipped": 3} and out["counterexamples"] == 0
        assert "\n" not in r.stdout.strip() and r.stderr == ""
    monkeypatch.chdir(tmp_path)
    assert get_claim("myconj.py:small").evaluate(generate("uniform", 7, 2, 0)).holds is None
    from tripoly import cli

    for spec, msg in (
        ("nofile.py:small", "no file nofile.py"),
        ("myconj:missing", "has no function 'missing'"),
        ("nomodule:f", "No module named 'nomodule'"),
    ):
        with pytest.raises(InvalidConfiguration, match=msg):
            get_claim(spec)
        assert cli.main(["search", spec, "--trials", "1", "--store", "s.sqlite"]) == 2


def test_progress_bar_on_a_terminal_quiet_under_json(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], registry: Any
) -> None:
    register("t-holds", lambda A: True)
    search(SearchParams("t-holds", 5, trials=4, store=str(tmp_path / "a.sqlite")), progress=True)
    err = capsys.readouterr().err
    assert "search t-holds" in err and "4/4" in err and "holds=4" in err
    from tripoly import cli

    assert cli.main(["search", "p2-integral", "--points", "5", "--trials", "2", "--store", str(tmp_path / "b.sqlite"), "--json"]) == 0  # fmt: skip
    cap = capsys.readouterr()
    assert cap.err == "" and json.loads(cap.out)["trials"] == 2 and cap.out.count("\n") == 1


def test_search_help_list_and_max_seconds(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from tripoly import cli

    assert cli.main(["search", "--help"]) == 0
    text = " ".join(capsys.readouterr().out.split())
    assert "default 1: trials run one after the other in this process" in text
    assert "--allow-degenerate" in text and "3 --max-seconds reached" in text
    assert cli.main(["search", "--list"]) == 0
    listing = capsys.readouterr().out
    desc = get_claim("edge-cuts-integral").description
    assert " ".join(desc.split())[-60:] in " ".join(listing.split())  # nothing cut off
    assert max(len(line) for line in listing.splitlines()) <= 100
    store = tmp_path / "m.sqlite"
    rc = cli.main(["search", "conjecture-1", "--points", "8", "--trials", "50", "--store", str(store), "--max-seconds", "1.5"])  # fmt: skip
    err = capsys.readouterr().err
    assert rc == 3 and "time limit reached" in err and "rerun to resume" in err and err.count("\n") == 1


@pytest.mark.slow
def test_claim_from_a_file_runs_on_a_local_dask_cluster(tmp_path: Path) -> None:
    # a function loaded from a file is not importable on the workers: it travels by value
    _write_claim(tmp_path)
    r = subprocess.run(
        [str(BIN / "tripoly"), "search", "./myconj.py:small", "--points", "5", "--trials", "6",
         "--workers", "2", "--json", "--store", "d.sqlite"],
        capture_output=True, text=True, cwd=tmp_path, timeout=600,
    )  # fmt: skip
    assert r.returncode == 0, r.stderr[-2000:]
    assert json.loads(r.stdout)["outcomes"] == {"holds": 6}


def test_search_text_output_summarizes(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], registry: Any
) -> None:
    from tripoly import cli

    register("t-never", lambda A: False)
    store = str(tmp_path / "t.sqlite")
    assert cli.main(["search", "t-never", "--points", "60", "--trials", "2", "--no-shrink", "--store", store, "--limit", "5"]) == 0  # fmt: skip
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith("t-never: 2 trials in the store (2 new), 2 counterexample(s), ")
    assert lines[1] == "outcomes: counterexample 2"
    assert lines[2] == "smallest counterexample: trial 0, 60 points"
    assert len([ln for ln in lines if ln.startswith("  (")]) == 5
    assert "... 55 more points not shown (--limit 0 lists all, --json gives everything)" in lines
    assert cli.main(["search", "show", store, "--json"]) == 0
    out = capsys.readouterr().out
    assert out.count("\n") == 1 and json.loads(out)[0]["counterexamples"] == 2


@pytest.mark.slow
def test_max_seconds_with_dask_workers(tmp_path: Path) -> None:
    # Dask cannot start in the time-limit child: the driver stops the workers at the limit
    t0 = __import__("time").monotonic()
    r = subprocess.run(
        [str(BIN / "tripoly"), "search", "conjecture-1", "--points", "8", "--trials", "40", "--workers", "2",
         "--store", str(tmp_path / "e.sqlite"), "--max-seconds", "15"],
        capture_output=True, text=True, timeout=600,
    )  # fmt: skip
    assert r.returncode == 3, r.stderr[-2000:]
    assert "did not finish in 15 s (--max-seconds); finished trials are in the store" in r.stderr
    assert __import__("time").monotonic() - t0 < 120
