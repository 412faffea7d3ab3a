"""The combinatorial vertex enumeration of pair systems (polytopes/stable_section.py).

Every test compares with plain cddlib (GMP) on the same polytope: P0 of the square with its
center (129 vertices) and its fine P0, of the convex pentagon ``convex:5`` (2,156, slow),
and random pair systems (random graph, positive weights, volume) drawn by
hypothesis; and the independent checker must reject non-vertices and infeasible points.
"""

from __future__ import annotations

from fractions import Fraction as F  # noqa: N817

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from geometry.configuration import PointConfiguration
from geometry.named import by_name
from polytopes.builders import P0, P2
from polytopes.constraint import Constraint
from polytopes.polytope import Polytope
from polytopes.stable_section import PairSystem, check_vertices, pair_system, section_vertices


def _same_as_cdd(P: Polytope) -> int:
    S = pair_system(P)
    assert S is not None
    ours = section_vertices(S)
    assert len(set(ours)) == len(ours)
    assert tuple(sorted(ours)) == P.vertices  # cdd's canonical, sorted vertex tuple
    check_vertices(P.constraints, P.ambient_dimension, ours)
    return len(ours)


def test_square_center_p0_equals_cdd() -> None:
    A = PointConfiguration([[0, 0], [2, 0], [2, 2], [0, 2], [1, 1]])
    assert _same_as_cdd(P0(A)) == 129


def test_fine_square_center_p0_equals_cdd() -> None:
    A = PointConfiguration([[0, 0], [2, 0], [2, 2], [0, 2], [1, 1]])
    P = P0(A, fine=True)
    assert _same_as_cdd(P) == len(P.vertices) > 0


@pytest.mark.slow
def test_convex_pentagon_p0_equals_cdd() -> None:
    assert _same_as_cdd(P0(by_name("convex:5"))) == 2156


def _system(n: int, edges: set[tuple[int, int]], w: list[int], V: F) -> Polytope:
    I = [[F(int(i == j)) for j in range(n)] for i in range(n)]
    rows = [Constraint(tuple(-x for x in I[i]), F(0)) for i in range(n)]
    rows += [Constraint(tuple(I[i]), F(1)) for i in range(n)]
    rows += [Constraint(tuple(I[s][k] + I[t][k] for k in range(n)), F(1)) for s, t in sorted(edges)]
    rows.append(Constraint(tuple(F(x) for x in w), V, True))
    return Polytope.from_h(range(n), rows)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    n=st.integers(2, 7),
    data=st.data(),
)
def test_random_pair_systems_equal_cdd(n: int, data: st.DataObject) -> None:
    pairs = [(s, t) for s in range(n) for t in range(s + 1, n)]
    edges = set(data.draw(st.lists(st.sampled_from(pairs), max_size=len(pairs), unique=True)))
    w = data.draw(st.lists(st.integers(1, 6), min_size=n, max_size=n))
    V = F(data.draw(st.integers(1, 2 * sum(w))), 2)
    P = _system(n, edges, w, V)
    S = pair_system(P)
    assert PairSystem(n, tuple(sorted(edges)), tuple(F(x) for x in w), V) == S
    ours = section_vertices(S)
    assert tuple(sorted(ours)) == P.vertices
    check_vertices(P.constraints, n, ours)


def test_not_a_pair_system() -> None:
    assert pair_system(P2(by_name("pentagon-center"))) is None


def test_checker_rejects_non_vertices() -> None:
    P = P0(PointConfiguration([[0, 0], [2, 0], [2, 2], [0, 2], [1, 1]]))
    v = P.vertices
    mid = tuple((x + y) / 2 for x, y in zip(v[0], v[1], strict=True))
    with pytest.raises(AssertionError, match=r"not a vertex|tight rows"):
        check_vertices(P.constraints, P.ambient_dimension, [mid])
    with pytest.raises(AssertionError, match="violates"):
        check_vertices(P.constraints, P.ambient_dimension, [tuple(F(1) for _ in v[0])])


def test_burnside_counts_equal_explicit_orbits() -> None:
    """Orbit counts by Burnside (fixed labellings per group element) equal the orbits of
    cdd's vertex set under the H-system symmetry group (square+center P0: order 192)."""
    from polytopes.stable_section import count_vertices, orbit_counts
    from polytopes.symmetry import h_symmetry_group

    A = PointConfiguration([[0, 0], [2, 0], [2, 2], [0, 2], [1, 1]])
    P = P0(A)
    S = pair_system(P)
    assert S is not None
    G = h_symmetry_group(P.constraints, P.ambient_dimension)
    assert G.order == 192  # the H-system has more symmetries than the square
    got = orbit_counts(S, G.elements())
    verts = P.vertices
    orbits = {G.canonical(v) for v in verts}
    integral = [v for v in verts if all(x.denominator == 1 for x in v)]
    assert got["n_vertices"] == len(verts) == sum(count_vertices(S, None, k, 3)[0] for k in range(3))
    assert got["n_integral_vertices"] == len(integral)
    assert got["n_orbits"] == len(orbits)
    assert got["n_integral_orbits"] == len({G.canonical(v) for v in integral})


def test_cli_symmetry_on_p0_uses_the_pair_search(
    tmp_path: pytest.TempPathFactory, capsys: pytest.CaptureFixture[str]
) -> None:
    """``tripoly polytope P0 FILE --symmetry --json``: the pair-system path; its counts and
    orbit list equal cdd's vertex set grouped by the same symmetry group."""
    import json

    from polytopes.symmetry import h_symmetry_group
    from tripoly.cli import main

    path = tmp_path / "sqc.txt"  # type: ignore[operator]
    path.write_text("0 0\n2 0\n2 2\n0 2\n1 1\n")
    assert main(["polytope", "P0", str(path), "--symmetry", "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["engine"] == "pair-system" and info["orbits_listed"] is True
    P = P0(PointConfiguration([[0, 0], [2, 0], [2, 2], [0, 2], [1, 1]]))
    G = h_symmetry_group(P.constraints, P.ambient_dimension)
    orbits = {G.canonical(v) for v in P.vertices}
    assert info["n_vertices"] == len(P.vertices) == sum(o["size"] for o in info["orbits"])
    assert info["n_orbits"] == len(orbits) == len(info["orbits"])
    assert {tuple(F(x) for x in o["representative"]) for o in info["orbits"]} == orbits
