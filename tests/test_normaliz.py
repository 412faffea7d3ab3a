"""Normaliz as an enumeration backend: its file formats, errors, time limits and threads,
and P2 of the 3x3 grid (1,459 vertices, cddlib), where it must agree exactly with cdd.  Its
agreement with cddlib on the paper's smaller polytopes, random polytopes and degenerate,
unbounded and empty systems is tested, with lrs's, in tests/test_backends_agree.py.
"""

from __future__ import annotations

import os
import stat
from fractions import Fraction as F  # noqa: N817

import pytest

from geometry.errors import InvalidConfiguration, SolverFailed
from geometry.named import grid, pentagon_center
from polytopes.builders import P2
from polytopes.lrs import EnumerationTimeout
from polytopes.normaliz import normaliz_available, normaliz_input, parse_matrices, run_normaliz
from polytopes.polytope import Polytope

needs_nmz = pytest.mark.skipif(not normaliz_available(), reason="normaliz is not installed")


def assert_same_vertices(P: Polytope) -> Polytope:
    c, nz = P.with_backend("cdd"), P.with_backend("normaliz")
    assert nz.backend == "normaliz" and c.backend == "cdd"
    assert nz.vertices == c.vertices
    assert nz.rays == c.rays and nz.lines == c.lines
    return nz


def assert_same_facets(P: Polytope) -> Polytope:
    """Facets of the V-polytope through Normaliz equal cdd's, and also the H side's."""
    V = Polytope.from_v(P.labels, P.vertices, P.rays, P.lines)
    c, nz = V.with_backend("cdd"), V.with_backend("normaliz")
    assert nz.facets == c.facets
    assert [(f.coeffs, f.rhs, f.equality) for f in nz.facets] == [
        (f.coeffs, f.rhs, f.equality) for f in P.facets
    ]
    return nz


# ------------------------------------------------------------------------ text formats
def test_input_text_scales_rows_to_integers():
    text = normaliz_input("H", [[F(1, 2), F(-1, 3), 0], [0, 1, 1]], {1}, 2)
    assert text.splitlines() == [
        "amb_space 2",
        "inhom_inequalities 2",
        "-2 0 3",
        "0 0 1",
        "inhom_equations 1",
        "1 1 0",
        "VerticesOfPolyhedron",
        "MaximalSubspace",
    ]
    v = normaliz_input("V", [[1, F(1, 2), F(1, 3)], [0, 2, 4], [0, 0, 1]], {2}, 2).splitlines()
    assert v[:6] == ["amb_space 2", "vertices 1", "3 2 6", "cone 1", "1 2", "subspace 1"]
    with pytest.raises(InvalidConfiguration, match="needs a point"):
        normaliz_input("V", [[0, 1, 0]], set(), 2)


def test_parse_matrices():
    text = "2\n3\n-1 -1 2 \n1 0 0 \ninequalities\n0\n3\nequations\n0\n4\ncongruences\n1\n3\n0 0 1\ndehomogenization\n"
    m = parse_matrices(text)
    assert m["inequalities"] == [[-1, -1, 2], [1, 0, 0]] and m["equations"] == []
    assert m["dehomogenization"] == [[0, 0, 1]]
    assert parse_matrices("1\n2\n3 4\n") == {"": [[3, 4]]}
    with pytest.raises(SolverFailed, match="ends inside"):
        parse_matrices("2\n3\n1 2 3\n")
    with pytest.raises(SolverFailed, match="unreadable"):
        parse_matrices("2\nx\n")


# ------------------------------------------------------------------ the paper's values


@needs_nmz
def test_grid_3x3_p2_1459_vertices():
    nz = assert_same_vertices(P2(grid(3, 3)))
    assert len(nz.vertices) == 1459


@needs_nmz
@pytest.mark.slow
def test_grid_3x3_p2_facets():
    assert_same_facets(P2(grid(3, 3)))


# ------------------------------------------------------------------- errors, time limits
def test_missing_binary_is_a_clear_error(monkeypatch):
    monkeypatch.setenv("TRIPOLY_NORMALIZ", "normaliz-not-installed-anywhere")
    with pytest.raises(SolverFailed, match=r"not on PATH.*normaliz"):
        P2(pentagon_center()).with_backend("normaliz")
    with pytest.raises(SolverFailed, match="not on PATH"):
        run_normaliz("H", [[1, -1], [0, 1]], (), 1)


def test_failing_binary(monkeypatch, tmp_path):
    fake = tmp_path / "fake-normaliz"
    fake.write_text("#!/bin/sh\necho 'normaliz: broken input' >&2\nexit 1\n")
    fake.chmod(fake.stat().st_mode | stat.S_IEXEC)
    monkeypatch.setenv("TRIPOLY_NORMALIZ", str(fake))
    monkeypatch.setenv("PATH", f"{tmp_path}{os.pathsep}{os.environ['PATH']}")
    with pytest.raises(SolverFailed, match=r"exit status 1.*broken input"):
        _ = P2(pentagon_center()).with_backend("normaliz").vertices


@needs_nmz
def test_timeout_and_threads():
    from tripoly.commands.polytope import build_polytope

    P0 = build_polytope("P0", pentagon_center())  # tens of thousands of vertices
    with pytest.raises(EnumerationTimeout, match=r"Normaliz did not finish in 0\.3 s") as err:
        _ = P0.with_backend("normaliz", timeout=0.3).vertices
    assert err.value.seconds == 0.3
    two = P2(pentagon_center()).with_backend("normaliz", threads=2)
    assert len(two.vertices) == 17
    with pytest.raises(InvalidConfiguration, match="threads"):
        P0.with_backend("normaliz", threads=0)
