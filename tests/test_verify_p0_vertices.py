"""The independent every-vertex checker of P0 (proofs.verify_p0_vertices), checks 1-6.

The true lists come from plain cddlib (GMP) on small P0 instances (square + center: 129
vertices, H-symmetry group of order 192; an asymmetric 5-point set: 1,543 vertices) and
from the pair-system search (:func:`polytopes.stable_section.vertex_arrays`); the checker
must accept them with cdd's counts and orbits, and reject tampered lists.
"""

from __future__ import annotations

import math
from fractions import Fraction as F  # noqa: N817
from typing import Any

import numpy as np
import pytest

from geometry.configuration import PointConfiguration
from polytopes.builders import P0
from polytopes.stable_section import pair_system, vertex_arrays
from polytopes.symmetry import h_symmetry_group
from proofs.verify_p0_vertices import Failure, main, row_group, verify

SQC = [[0, 0], [2, 0], [2, 2], [0, 2], [1, 1]]
ASYM = [[0, 0], [4, 0], [0, 3], [1, 1], [2, 5]]


def _arrays(vertices: Any) -> tuple[Any, Any]:
    D = np.array([math.lcm(*(x.denominator for x in v)) for v in vertices], dtype=np.int64)
    X = np.array([[int(x * d) for x in v] for v, d in zip(vertices, D.tolist(), strict=True)], dtype=np.int64)
    return X, D


def _cdd(points: list[list[int]]) -> tuple[Any, list[tuple[int, ...]], Any, Any]:
    P = P0(PointConfiguration(points))
    X, D = _arrays(P.vertices)
    return P, [tuple(s) for s in P.labels], X, D  # type: ignore[arg-type]


def test_accepts_cdds_list_with_cdds_orbits() -> None:
    P, labels, X, D = _cdd(SQC)
    G = h_symmetry_group(P.constraints, P.ambient_dimension)
    orbits = {G.canonical(v) for v in P.vertices}
    integral = [v for v in P.vertices if all(x.denominator == 1 for x in v)]
    out = verify(SQC, labels, X, D, claims={"n_vertices": 129, "group_order": 192})
    assert out["n_vertices"] == len(P.vertices) == 129
    assert out["group_order"] == G.order == 192
    assert out["n_orbits"] == len(orbits) == 12
    assert out["n_integral_vertices"] == len(integral) == out["triangulations"]
    assert out["n_integral_orbits"] == len({G.canonical(v) for v in integral})
    assert out["exact_rank_fallbacks"] == 0


def test_trivial_group_and_the_search_list() -> None:
    """An asymmetric set: group 1, orbits = vertices; the search's arrays (columns in
    another order, not in lowest terms) give the same verdict as cdd's list."""
    P, labels, X, D = _cdd(ASYM)
    out = verify(ASYM, labels, X, D)
    assert (out["group_order"], out["n_vertices"], out["n_orbits"]) == (1, 1543, 1543)
    S = pair_system(P)
    assert S is not None
    Y, E = vertex_arrays(S)
    perm = np.random.default_rng(1).permutation(len(labels))
    got = verify(ASYM, [labels[j] for j in perm], Y[:, perm], E)
    assert {k: got[k] for k in ("n_vertices", "n_orbits", "n_integral_vertices")} == {
        k: out[k] for k in ("n_vertices", "n_orbits", "n_integral_vertices")
    }


def test_small_prime_uses_the_exact_rank() -> None:
    """Modulo 2 many tight systems lose rank; the exact rank over Q must then accept."""
    _, labels, X, D = _cdd(SQC)
    out = verify(SQC, labels, X, D, prime=2)
    assert out["n_vertices"] == 129 and out["exact_rank_fallbacks"] > 0


@pytest.mark.parametrize(
    ("tamper", "match"),
    [
        ("midpoint", "not a vertex"),
        ("infeasible", "violates a row"),
        ("duplicate", "same vertex"),
        ("drop", "not closed under the symmetries"),
        ("count", "claimed n_vertices"),
        ("orbits", "claimed n_orbits"),
        ("column", "not a d-simplex"),
    ],
)
def test_rejects_tampered_lists(tamper: str, match: str) -> None:
    P, labels, X, D = _cdd(SQC)
    claims = {"n_vertices": 129, "n_orbits": 12}
    V = list(P.vertices)
    if tamper == "midpoint":  # feasible, not a vertex
        V[5] = tuple((x + y) / 2 for x, y in zip(V[0], V[1], strict=True))
    elif tamper == "infeasible":
        V[5] = tuple(F(1) for _ in V[5])
    elif tamper == "count":
        claims["n_vertices"] = 130
    elif tamper == "orbits":
        claims["n_orbits"] = 13
    elif tamper == "column":
        labels = [*labels[:-1], (0, 1, 9)]
    if tamper != "duplicate":
        X, D = _arrays(V)
    if tamper == "duplicate":  # the same point written as 3x/3d
        X = np.vstack([X, 3 * X[7:8]])
        D = np.concatenate([D, 3 * D[7:8]])
    elif tamper == "drop":
        X, D = X[1:], D[1:]
    with pytest.raises(Failure, match=match):
        verify(SQC, labels, X, D, claims=claims)


def test_missing_whole_orbit_is_caught_by_the_count_only() -> None:
    """Dropping a whole fractional orbit keeps the list closed and valid: only the claimed
    count exposes it (what the checker does not re-prove is completeness)."""
    P, labels, X, D = _cdd(SQC)
    G = h_symmetry_group(P.constraints, P.ambient_dimension)
    frac = next(v for v in P.vertices if any(x.denominator != 1 for x in v))
    orbit = G.orbit(frac)
    keep = [v for v in P.vertices if v not in orbit]
    X, D = _arrays(keep)
    out = verify(SQC, labels, X, D)
    assert out["n_vertices"] == 129 - len(orbit) and out["n_orbits"] == 11
    with pytest.raises(Failure, match="claimed n_vertices"):
        verify(SQC, labels, X, D, claims={"n_vertices": 129})
    with pytest.raises(Failure, match="labelling count gives 129 vertices"):  # check 6 sees it
        verify(SQC, labels, X, D, complete=True)


def test_complete_list_is_re_proved_complete() -> None:
    for pts in (SQC, ASYM):
        _, labels, X, D = _cdd(pts)
        out = verify(pts, labels, X, D, complete=True)
        assert out["complete"].startswith(
            f"re-proved: the labelling count (proofs/verify_p0_count.py) gives {len(D)}"
        )


def test_missing_triangulation_is_caught() -> None:
    """Dropping the orbit of an integral vertex: the integral part is not the set of
    triangulations."""
    P, labels, X, D = _cdd(SQC)
    G = h_symmetry_group(P.constraints, P.ambient_dimension)
    tri = next(v for v in P.vertices if all(x.denominator == 1 for x in v))
    orbit = G.orbit(tri)
    X, D = _arrays([v for v in P.vertices if v not in orbit])
    with pytest.raises(Failure, match="triangulations"):
        verify(SQC, labels, X, D)


def test_row_group_equals_nauty() -> None:
    """The checker's backtracking group has nauty's order on both instances."""
    from proofs.verify_p0_vertices import p0_system

    for pts in (SQC, ASYM):
        P = P0(PointConfiguration(pts))
        simps, rows = p0_system(pts)
        assert len(row_group(rows, len(simps))) == h_symmetry_group(P.constraints, P.ambient_dimension).order


def test_cli_reads_an_npz(tmp_path: Any, capsys: pytest.CaptureFixture[str]) -> None:
    import json

    _, labels, X, D = _cdd(SQC)
    path = tmp_path / "v.npz"
    np.savez(path, points=np.array([[str(x) for x in p] for p in SQC]), labels=np.array(labels), X=X, D=D)
    assert main([str(path), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["verified"] is True and out["n_vertices"] == 129
    bad = tmp_path / "bad.npz"
    np.savez(
        bad, points=np.array([[str(x) for x in p] for p in SQC]), labels=np.array(labels), X=X[1:], D=D[1:]
    )
    assert main([str(bad), "--json"]) == 1
    assert json.loads(capsys.readouterr().out)["verified"] is False
    assert main([str(tmp_path / "none.npz")]) == 2
