"""Symmetry groups (geometry.symmetry, nauty) and triangulations up to symmetry; star triangulations."""

from __future__ import annotations

import itertools
import json

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from geometry.enumeration import count_triangulations, triangulations
from geometry.named import by_name, random_uniform
from geometry.regularity import placing, pulling, regularity
from geometry.symmetry import (
    _chirotope,
    _preserves,
    affine_symmetries,
    count_up_to_symmetry,
    is_affine_symmetry,
    order_type_symmetries,
    triangulation_classes,
)
from geometry.triangulation import Triangulation
from tripoly.cli import main


def _untimed(capsys: pytest.CaptureFixture[str]) -> dict[str, object]:
    """The one-line JSON of a command, without its measured ``seconds``."""
    out = json.loads(capsys.readouterr().out)
    assert isinstance(out.pop("seconds"), float)
    return out


# ---------------------------------------------------------------------- the reference values
@pytest.mark.parametrize(
    ("spec", "classes", "total", "order"),
    [
        ("cube", 6, 74, 48),
        ("simplex-product:2:2", 5, 108, 72),
        ("simplex-product:3:2", 35, 4488, 144),
    ],
)
def test_classes_reference_values(spec: str, classes: int, total: int, order: int) -> None:
    assert count_up_to_symmetry(by_name(spec)) == (classes, total, order)


def test_group_orders() -> None:
    assert affine_symmetries(by_name("cube:4")).order == 384
    assert affine_symmetries(by_name("grid:3x3")).order == 8
    assert affine_symmetries(by_name("simplex:3")).order == 24  # every permutation is affine
    assert affine_symmetries(by_name("random:9:seed=2")).order == 1
    assert order_type_symmetries(by_name("convex:7")).order == 14  # dihedral
    assert order_type_symmetries(by_name("pentagon-center")).order == 10
    assert affine_symmetries(by_name("pentagon-center")).order == 2  # the coordinates are not regular


def _brute_affine(spec: str) -> set[tuple[int, ...]]:
    A = by_name(spec)
    return {p for p in itertools.permutations(range(A.n)) if is_affine_symmetry(A, p)}


@pytest.mark.parametrize(
    "spec", ["mother", "grid:2x3", "random:6:seed=3:bound=3:gp=0", "simplex-product:2:1"]
)
def test_affine_group_equals_brute_force(spec: str) -> None:
    A = by_name(spec)
    assert set(affine_symmetries(A).elements()) == _brute_affine(spec)


@pytest.mark.parametrize("spec", ["mother", "pentagon-center", "convex:6", "random:7:seed=1", "grid:2x3"])
def test_order_type_group_equals_brute_force(spec: str) -> None:
    A = by_name(spec)
    chi = _chirotope(A)
    brute = {p for p in itertools.permutations(range(A.n)) if _preserves(chi, p)}
    G = order_type_symmetries(A)
    assert set(G.elements()) == brute
    assert set(affine_symmetries(A).elements()) <= brute


def test_classes_are_orbits() -> None:
    A = by_name("grid:3x3")
    G = affine_symmetries(A)
    elements = G.elements()
    tris = list(triangulations(A))
    classes = triangulation_classes(tris, G)
    # Burnside: the number of orbits is the average number of fixed triangulations
    from geometry.symmetry import apply

    fixed = sum(sum(apply(g, T.simplices) == T.simplices for T in tris) for g in elements)
    assert fixed % len(elements) == 0 and fixed // len(elements) == len(classes)
    assert sum(size for _, size in classes) == len(tris) == 387


def test_regularity_is_invariant() -> None:
    A = by_name("mother")
    G = affine_symmetries(A)
    for T in triangulations(A):
        for g in G.generators:
            from geometry.symmetry import apply

            image = Triangulation(A, apply(g, T.simplices))
            assert regularity(image).regular == regularity(T).regular


# ---------------------------------------------------------------------- star triangulations
@pytest.mark.parametrize("spec", ["mother", "cube", "grid:3x3", "random:8:d=3:seed=3:bound=4:gp=0"])
def test_star_counts_equal_filtered_enumeration(spec: str) -> None:
    A = by_name(spec)
    tris = list(triangulations(A))
    for p in range(A.n):
        expected = sum(all(p in s for s in T.simplices) for T in tris)
        assert count_triangulations(A, star=p) == expected
        listed = list(triangulations(A, star=p))
        assert len(listed) == expected and all(all(p in s for s in T.simplices) for T in listed)


def test_star_known_values() -> None:
    assert count_triangulations(by_name("pentagon-center"), star=0) == 1  # the fan from the center
    assert count_triangulations(by_name("cube"), star=0) == 8  # 2^3 for the far facets
    with pytest.raises(Exception, match="not a point index"):
        count_triangulations(by_name("cube"), star=8)


@settings(max_examples=20, deadline=None)
@given(st.integers(0, 10_000), st.integers(0, 6))
def test_pulling_is_star_and_regular_placing_agrees(seed: int, first: int) -> None:
    A = random_uniform(7, 2, seed, 5, False)
    if not A.is_full_dimensional:
        return
    import random

    order = list(range(A.n))
    random.Random(seed).shuffle(order)
    order.remove(first)
    order.insert(0, first)
    T = pulling(A, order)
    assert T.is_valid() and all(first in s for s in T.simplices)
    assert T in set(triangulations(A, star=first))
    assert regularity(T).regular
    assert placing(A, order) == Triangulation.placing(A, order)


# ---------------------------------------------------------------------- command line
def test_cli_up_to_symmetry(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["triangulations", "cube", "--up-to-symmetry", "--count", "--json"]) == 0
    assert _untimed(capsys) == {"count": 6, "total": 74, "group_order": 48}
    assert main(["triangulations", "simplex-product:2:2", "--up-to-symmetry", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert (out["count"], out["total"], out["group_order"], len(out["triangulations"])) == (5, 108, 72, 5)
    assert main(["triangulations", "cube", "--star", "0", "--up-to-symmetry", "--count", "--json"]) == 0
    assert _untimed(capsys) == {"count": 4, "total": 8, "group_order": 6}


def test_cli_star(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["triangulations", "cube", "--star", "0", "--count", "--json"]) == 0
    assert _untimed(capsys) == {"count": 8}
    assert main(["triangulations", "mother", "--star", "2,1", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["triangulations"] == [[[0, 1, 4], [0, 2, 4], [1, 2, 4]]]
    for bad in ("3,3", "9", "x", "1,2,3"):
        assert main(["triangulations", "mother", "--star", bad, "--count"]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and "error" in err


def test_cli_triangulate(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["triangulate", "mother", "--pulling", "--order", "3", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["simplices"] == [[0, 1, 3], [0, 2, 3], [1, 2, 3]]
    assert main(["triangulate", "mother", "--placing", "--order", "1,1"]) == 2
    assert main(["triangulate", "mother", "--placing", "--order", "7"]) == 2


def test_cli_refuses_to_hold_too_many(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    from tripoly import cli

    monkeypatch.setattr(cli, "MAX_HELD_TRIANGULATIONS", 10)
    assert main(["triangulations", "mother", "--up-to-symmetry", "--count"]) == 2
    assert "holds every triangulation" in capsys.readouterr().err
    assert main(["flips", "mother"]) == 2
    assert main(["triangulations", "mother", "--count", "--json"]) == 0
    assert _untimed(capsys) == {"count": 18}


def test_cli_symmetries(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["symmetries", "cube", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["affine"]["order"] == 48 and out["order_type"] is None
    A = by_name("cube")
    assert all(is_affine_symmetry(A, tuple(p)) for p in out["affine"]["generators"])
    assert main(["symmetries", "pentagon-center", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert (out["affine"]["order"], out["order_type"]["order"]) == (2, 10)
    assert main(["symmetries", "grid:1x3"]) == 2  # collinear: not full-dimensional
