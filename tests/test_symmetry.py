"""Symmetry groups of H- and V-systems (polytopes/symmetry.py), computed by nauty.

Reference orders: the dihedral group of a convex n-gon acting on its diagonals has order 2n;
the automorphism group of the Petersen graph is S5 (order 120); the cube [0,1]^d has the
coordinate permutations S_d as permutation symmetries (d!); the 3x3 grid has the 8
symmetries of the square.
"""

from __future__ import annotations

import itertools
import math
import random
from fractions import Fraction

import networkx as nx
import pytest

from geometry.errors import InvalidConfiguration
from geometry.named import by_name
from polytopes import Constraint
from polytopes.constraint import _primitive
from polytopes.symmetry import SymmetryGroup, h_symmetry_group, v_symmetry_group
from tripoly.commands.polytope import build_polytope

F = Fraction


def stable_set_relaxation(G: nx.Graph) -> tuple[list[Constraint], list[int]]:
    """x >= 0 and x_u + x_v <= 1 for every edge: the edge relaxation of the stable sets."""
    nodes = sorted(G.nodes)
    n = len(nodes)
    pos = {v: i for i, v in enumerate(nodes)}
    rows = [Constraint(tuple(F(-(i == j)) for j in range(n)), F(0)) for i in range(n)]
    for u, v in G.edges:
        rows.append(Constraint(tuple(F(j in (pos[u], pos[v])) for j in range(n)), F(1)))
    return rows, nodes


@pytest.mark.parametrize("k", [5, 7, 9])
def test_odd_cycle_group_is_dihedral(k: int) -> None:
    rows, _ = stable_set_relaxation(nx.cycle_graph(k))
    assert h_symmetry_group(rows, k).order == 2 * k


def test_petersen_group_is_s5() -> None:
    rows, _ = stable_set_relaxation(nx.petersen_graph())
    G = h_symmetry_group(rows, 10)
    assert G.order == 120
    assert G.orbits_of_indices() == [list(range(10))]  # vertex-transitive


@pytest.mark.parametrize("d", [2, 3, 4])
def test_cube_points_have_symmetric_group(d: int) -> None:
    pts = [tuple(F(x) for x in p) for p in itertools.product((0, 1), repeat=d)]
    assert v_symmetry_group(pts).order == math.factorial(d)


@pytest.mark.parametrize(
    ("name", "config", "cuts", "order"),
    [
        ("P_rel", "convex:6", [], 12),
        ("P_rel", "convex:7", ["clique", "odd-cycle", "convex-polygon"], 14),
        ("P_rel", "convex:8", ["clique", "odd-cycle", "convex-polygon"], 16),
        ("P_ind", "convex:7", [], 14),
        ("P2", "grid:3x3", [], 8),
    ],
)
def test_polytope_groups(name: str, config: str, cuts: list[str], order: int) -> None:
    P = build_polytope(name, by_name(config), None, cuts)
    G = (
        h_symmetry_group(P.constraints, P.ambient_dimension)
        if P.given == "H"
        else v_symmetry_group(P._points)
    )
    assert G.order == order
    # every generator maps the rows, scaled to coprime integers, onto themselves
    if P.given == "H":
        rows = {(_primitive((*c.coeffs, c.rhs)), c.equality) for c in P.constraints}
        images = {
            (_primitive((*G.act(g, c.coeffs), c.rhs)), c.equality)
            for g in G.generators
            for c in P.constraints
        }
        eq_neg = {(tuple(-x for x in r), True) for r, e in rows if e}
        assert images <= rows | eq_neg


def test_scaled_and_duplicate_rows_count_once() -> None:
    rows = [Constraint((F(2), F(2)), F(2)), Constraint((F(1), F(1)), F(1))]
    rows += [Constraint((F(-1), F(0)), F(0)), Constraint((F(0), F(-3)), F(0))]
    assert h_symmetry_group(rows, 2).order == 2


def test_equations_in_either_sign() -> None:
    # x + y = 1 written once as -x - y = -1: still symmetric under the swap
    rows = [
        Constraint((F(-1), F(-1)), F(-1), True),
        Constraint((F(-1), F(0)), F(0)),
        Constraint((F(0), F(-1)), F(0)),
    ]
    assert h_symmetry_group(rows, 2).order == 2


def test_coefficient_values_are_respected() -> None:
    # x + 2y <= 2 is not symmetric under swapping x and y
    rows = [Constraint((F(1), F(2)), F(2)), Constraint((F(-1), F(0)), F(0)), Constraint((F(0), F(-1)), F(0))]
    assert h_symmetry_group(rows, 2).is_trivial()


def test_random_system_without_symmetry_is_trivial() -> None:
    rng = random.Random(7)
    n = 6
    rows = [
        Constraint(tuple(F(rng.randint(-9, 9)) for _ in range(n)), F(rng.randint(1, 9))) for _ in range(20)
    ]
    assert h_symmetry_group(rows, n).order == 1


def test_planted_symmetry_is_found() -> None:
    rng = random.Random(3)
    n = 6
    shift = (1, 2, 0, 4, 5, 3)  # two 3-cycles
    swap = (3, 4, 5, 0, 1, 2)  # exchange the blocks
    planted = SymmetryGroup(n, (shift, swap))
    rows = set()
    for _ in range(4):
        a = tuple(F(rng.randint(-5, 5)) for _ in range(n))
        for g in planted.elements():
            rows.add(SymmetryGroup.act(g, a))
    G = h_symmetry_group([Constraint(a, F(3)) for a in sorted(rows)], n)
    assert planted.order == 6 and G.order % 6 == 0
    assert all(
        G.act(g, (F(0), F(1), F(2), F(3), F(4), F(5))) in G.orbit(range(6)) for g in planted.generators
    )


def test_orbit_and_canonical_form() -> None:
    G = SymmetryGroup(3, ((1, 2, 0),))
    x = (F(2), F(0), F(1))
    assert G.order == 3
    assert G.orbit(x) == {(F(2), F(0), F(1)), (F(1), F(2), F(0)), (F(0), F(1), F(2))}
    assert G.canonical(x) == (F(0), F(1), F(2))
    assert all(G.canonical(y) == G.canonical(x) for y in G.orbit(x))
    assert G.stabilizer(x).order == 1 and G.stabilizer((F(1),) * 3).order == 3


def test_large_group_orbits_without_listing() -> None:
    n = 9  # S_9 has 362880 > ELEMENT_LIMIT elements: orbits by closure
    gens = ((1, 0, *range(2, n)), (*range(1, n), 0))
    G = SymmetryGroup(n, gens)
    assert G.order == math.factorial(n)
    x = (F(1), F(1), *(F(0),) * (n - 2))
    assert G.orbit_size(x) == math.comb(n, 2)
    assert G.canonical(x) == (*(F(0),) * (n - 2), F(1), F(1))


@pytest.mark.parametrize(
    ("gens", "message"),
    [(((0, 0),), "is not a permutation"), (((0, 1, 2),), "is not a permutation")],
)
def test_bad_permutations(gens: tuple[tuple[int, ...], ...], message: str) -> None:
    with pytest.raises(InvalidConfiguration, match=message):
        SymmetryGroup(2, gens)


def test_wrong_row_length() -> None:
    with pytest.raises(InvalidConfiguration, match="constraint 0 has 1 coefficients, expected 2"):
        h_symmetry_group([Constraint((F(1),), F(1))], 2)
