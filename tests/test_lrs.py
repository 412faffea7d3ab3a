"""lrs (lrslib) as a second enumeration backend: its file format, errors, time limits and
the measured ``auto`` rule.  Its agreement with cddlib on the paper's polytopes, random
polytopes and degenerate, unbounded and empty systems is tested, with Normaliz's, in
tests/test_backends_agree.py.
"""

from __future__ import annotations

import os
import stat
from fractions import Fraction as F  # noqa: N817

import pytest

from geometry.errors import InvalidConfiguration, SolverFailed
from geometry.named import convex_polygon, pentagon_center, random_planar
from polytopes.builders import P2
from polytopes.edge import P_ind
from polytopes.lrs import (
    EnumerationTimeout,
    choose_backend,
    lrs_available,
    lrs_text,
    parse_lrs,
    run_lrs,
)
from polytopes.polytope import Polytope

needs_lrs = pytest.mark.skipif(not lrs_available(), reason="lrs (lrslib) is not installed")


def assert_same_vertices(P: Polytope) -> Polytope:
    c, lr = P.with_backend("cdd"), P.with_backend("lrs")
    assert lr.backend == "lrs" and c.backend == "cdd"
    assert lr.vertices == c.vertices
    assert lr.rays == c.rays and lr.lines == c.lines
    return lr


# ------------------------------------------------------------------------ the parser
def test_parse_real_lrs_output():
    text = (
        "*lrs:lrslib v.7.1 2021.6.2(64bit,lrslong.h,hybrid arithmetic)\ncone\nV-representation\n"
        "linearity 1  1\nbegin\n***** 4 rational\n 0  0  0  1 \n 1  1/2  0  0 \n 0  0  1  0 \nend\n"
        "*Totals: vertices=1 rays=1 bases=1 integer_vertices=1  linearities=1\n"
    )
    out = parse_lrs(text)
    assert out.representation == "V" and out.feasible
    assert out.linearity == frozenset({0})
    assert out.rows == ((0, 0, 0, 1), (1, F(1, 2), 0, 0), (0, 0, 1, 0))


def test_parse_infeasible_and_broken_output():
    out = parse_lrs("e\nV-representation\nbegin\n***** 2 rational\nend\n\nNo feasible solution\n")
    assert not out.feasible and out.rows == ()
    with pytest.raises(SolverFailed, match="no 'end'"):
        parse_lrs("V-representation\nbegin\n***** 3 rational\n 1 0 0\n")
    with pytest.raises(SolverFailed, match="no 'begin'"):
        parse_lrs("*lrs: nothing\n")
    with pytest.raises(SolverFailed, match="non-rational"):
        parse_lrs("V-representation\nbegin\n***** 2 rational\n 1 x/2\nend\n")
    with pytest.raises(SolverFailed, match="entries"):
        parse_lrs("V-representation\nbegin\n***** 3 rational\n 1 0\nend\n")


def test_lrs_text_round_trips_through_the_parser():
    rows: list[list[F | int]] = [[F(1, 3), -1, 0], [0, 1, F(-7, 2)]]
    text = lrs_text("H", rows, {1})
    out = parse_lrs(text)
    assert out.representation == "H" and out.linearity == frozenset({1})
    assert out.rows == tuple(tuple(F(x) for x in r) for r in rows)


# ------------------------------------------------------------------- errors, time limits
def test_missing_binary_is_a_clear_error(monkeypatch):
    monkeypatch.setenv("TRIPOLY_LRS", "lrs-not-installed-anywhere")
    P = P2(pentagon_center())
    with pytest.raises(SolverFailed, match=r"not on PATH.*lrslib"):
        P.with_backend("lrs")
    assert choose_backend(P) == "cdd" and P.with_backend("auto").backend == "cdd"
    with pytest.raises(SolverFailed, match="not on PATH"):
        run_lrs("H", [[1, -1], [0, 1]])


@needs_lrs
def test_binary_removed_after_choice(monkeypatch):
    Q = P2(pentagon_center()).with_backend("lrs")
    monkeypatch.setenv("TRIPOLY_LRS", "lrs-not-installed-anywhere")
    with pytest.raises(SolverFailed, match="not on PATH"):
        _ = Q.vertices


def test_failing_binary(monkeypatch, tmp_path):
    fake = tmp_path / "fake-lrs"
    fake.write_text("#!/bin/sh\necho 'lrs: broken input' >&2\nexit 3\n")
    fake.chmod(fake.stat().st_mode | stat.S_IEXEC)
    monkeypatch.setenv("TRIPOLY_LRS", str(fake))
    monkeypatch.setenv("PATH", f"{tmp_path}{os.pathsep}{os.environ['PATH']}")
    with pytest.raises(SolverFailed, match=r"exit status 3.*broken input"):
        _ = P2(pentagon_center()).with_backend("lrs").vertices


@needs_lrs
def test_timeout():
    from tripoly.commands.polytope import build_polytope

    P0 = build_polytope("P0", pentagon_center())  # tens of thousands of vertices
    Q = P0.with_backend("lrs", timeout=0.5)
    with pytest.raises(EnumerationTimeout, match=r"did not finish in 0\.5 s") as err:
        _ = Q.vertices
    assert err.value.seconds == 0.5 and isinstance(err.value, SolverFailed)


@needs_lrs
def test_auto_rule():
    """The measured rule (docs/performance.md): lrs for P0 of 5 random points (48 rows in
    R^10, where lrs took 0.5-0.65x cdd's time), cdd for P2 (degenerate) and V-polytopes."""
    from polytopes.builders import P0
    from polytopes.normaliz import normaliz_available

    P = P0(random_planar(5, seed=0))
    assert (len(P.constraints), P.ambient_dimension) == (48, 10)
    big = "normaliz" if normaliz_available() else "lrs"  # rule 1 of choose_backend first
    assert P.with_backend("auto").backend == choose_backend(P) == big
    assert P2(random_planar(8, seed=0)).with_backend("auto").backend == (
        "normaliz" if normaliz_available() else "cdd"
    )
    assert P_ind(convex_polygon(6)).with_backend("auto").backend == "cdd"  # 45 points
    assert assert_same_vertices(P).vertices == P.with_backend("auto").vertices


def test_unknown_backend():
    with pytest.raises(InvalidConfiguration, match="unknown enumeration backend 'polymake'"):
        P2(pentagon_center()).with_backend("polymake")


@needs_lrs
def test_with_backend_copies_data_not_cache():
    P = P2(pentagon_center())
    assert P.vertices and P.backend == "cdd"
    Q = P.with_backend("lrs")
    assert not Q.has_vrep and Q.constraints == P.constraints and Q.labels == P.labels
    assert Q.vertices == P.vertices
