"""GKZ vectors, secondary polytopes and secondary cones (polytopes.secondary)."""

from __future__ import annotations

import json
import os
import subprocess
from fractions import Fraction
from pathlib import Path

import networkx as nx
import pytest

from geometry.enumeration import triangulations
from geometry.flips import flip_graph
from geometry.named import by_name, convex_polygon, mother
from geometry.regularity import RegularityTester, regularity
from geometry.triangulation import Triangulation
from polytopes.builders import universal
from polytopes.polytope import Polytope
from polytopes.secondary import f_vector, gkz_map, gkz_vector, secondary_cone, secondary_polytope
from tripoly.cli import main

SPECS = [
    "mother",
    "pentagon-center",
    "random:7:seed=5:bound=4:gp=0",
    "grid:2x3",
    "cube",
    pytest.param("random:8:d=3:seed=3:bound=4:gp=0", marks=pytest.mark.slow),
    "simplex-product:2:1",
]


def euler(f: tuple[int, ...]) -> int:
    return sum((-1) ** k * x for k, x in enumerate(f))


@pytest.mark.parametrize("spec", SPECS)
def test_vertices_are_the_regular_triangulations(spec: str) -> None:
    A = by_name(spec)
    tris = list(triangulations(A))
    S = secondary_polytope(A, tris)
    test = RegularityTester(A)
    regular = {gkz_vector(T) for T in tris if test(T).regular}
    assert set(S.vertices) == regular
    # distinct regular triangulations have distinct GKZ vectors
    assert len(regular) == sum(test(T).regular for T in tris)
    assert S.dimension == A.n - A.d - 1
    f = f_vector(S)
    assert f[0] == len(regular)
    assert euler(f) == 1 - (-1) ** S.dimension  # Euler-Poincare for the proper faces
    # the edges of the secondary polytope are the flips between regular triangulations
    G = flip_graph(A, regular=True)
    assert f[1] == G.number_of_edges()


def test_known_f_vectors() -> None:
    assert f_vector(secondary_polytope(convex_polygon(5))) == (5, 5)
    assert f_vector(secondary_polytope(convex_polygon(6))) == (14, 21, 9)  # associahedron
    assert f_vector(secondary_polytope(mother())) == (16, 24, 10)


def test_gkz_sums() -> None:
    # sum_v Phi_T(v) = (d+1) vol(conv A) for every triangulation
    A = by_name("random:7:seed=5:bound=4:gp=0")
    from geometry.hull import hull_volume

    for T in triangulations(A):
        assert sum(gkz_vector(T)) == (A.d + 1) * hull_volume(A)


def test_nonregular_gkz_is_not_a_vertex() -> None:
    A = mother()
    S = secondary_polytope(A)
    for T in triangulations(A):
        phi = gkz_vector(T)
        assert S.contains(phi)
        assert (phi in S.vertices) == regularity(T).regular


def test_universal_polytope_maps_onto_the_secondary_polytope() -> None:
    A = by_name("pentagon-center")
    U = universal(A)
    image = [gkz_map(A, U.labels, v) for v in U.vertices]
    S = secondary_polytope(A)
    assert Polytope.from_v(S.labels, image).equals(S)
    # vertex by vertex: the incidence vector of T maps to Phi_T
    for T in triangulations(A):
        labels: list[tuple[int, ...]] = [tuple(lab) for lab in U.labels]  # type: ignore[arg-type]
        assert gkz_map(A, U.labels, T.incidence_vector(labels)) == gkz_vector(T)


def test_secondary_cones() -> None:
    A = mother()
    G = flip_graph(A, regular=True)
    for k in G.nodes:
        T = G.nodes[k]["triangulation"]
        C = secondary_cone(T)
        assert C.dimension == A.n
        assert len(C.lines) == A.d + 1  # the affine functions
        assert len(C.facet_inequalities) == G.degree(k)
        h = regularity(T).heights
        assert h is not None
        hf = [Fraction(x) for x in h]
        assert all(c.value(hf) < c.rhs for c in C.facet_inequalities)  # strictly inside
    bad = Triangulation(A, [[0, 1, 4], [0, 2, 3], [0, 3, 4], [1, 2, 5], [1, 4, 5], [2, 3, 5], [3, 4, 5]])
    assert secondary_cone(bad).dimension < A.n
    assert nx.is_connected(G)


def test_cli_secondary(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["polytope", "secondary", "mother", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert (out["dimension"], out["n_vertices"], out["f_vector"]) == (3, 16, [16, 24, 10])
    assert main(["polytope", "secondary", "mother", "--cuts", "clique"]) == 2


# ---------------------------------------------------------------------- Sage (passagemath) as a reference
def sage_python() -> str | None:
    """The Python with passagemath: ``$TRIPOLY_SAGE_PYTHON`` or ``.venv-sage/bin/python``."""
    env = os.environ.get("TRIPOLY_SAGE_PYTHON")
    if env:
        return env
    local = Path(__file__).resolve().parent.parent / ".venv-sage" / "bin" / "python"
    return str(local) if local.exists() else None


requires_sage = pytest.mark.skipif(
    sage_python() is None, reason="no Sage: set TRIPOLY_SAGE_PYTHON or run `make sage-venv`"
)


def run_sage(A: object) -> dict:  # type: ignore[type-arg]
    script = Path(__file__).resolve().parent / "sage_reference.py"
    payload = json.dumps({"points": A.to_strings()})  # type: ignore[attr-defined]
    python = sage_python()
    assert python is not None
    out = subprocess.run(
        [python, str(script)], input=payload, capture_output=True, text=True, timeout=900, check=False
    )
    if out.returncode != 0:
        pytest.fail(f"Sage failed: {out.stderr[-800:]}")
    return json.loads(out.stdout)  # type: ignore[no-any-return]


SAGE_SPECS = [
    "mother",
    pytest.param("random:7:d=3:seed=4:bound=3:gp=0", marks=pytest.mark.slow),
    pytest.param("random:7:seed=5:bound=4:gp=0", marks=pytest.mark.slow),
    pytest.param("random:7:seed=1", marks=pytest.mark.slow),
    pytest.param("cube", marks=pytest.mark.slow),
    pytest.param("random:8:d=3:seed=3:bound=4:gp=0", marks=pytest.mark.slow),
]


@pytest.mark.sage
@requires_sage
@pytest.mark.parametrize("spec", SAGE_SPECS)
def test_against_sage(spec: str) -> None:
    A = by_name(spec)
    sage = run_sage(A)
    tris = list(triangulations(A))
    assert sorted(T.sorted_simplices() for T in tris) == sorted(sage["triangulations"])
    theirs = {
        json.dumps(t): (g, r)
        for t, g, r in zip(sage["triangulations"], sage["gkz"], sage["regular"], strict=True)
    }
    test = RegularityTester(A)
    for T in tris:
        g, r = theirs[json.dumps(T.sorted_simplices())]
        assert [Fraction(x) for x in g] == list(gkz_vector(T))
        assert test(T).regular == r
    S = secondary_polytope(A, tris)
    assert sorted([str(x) for x in v] for v in S.vertices) == sage["secondary"]["vertices"]
    assert S.dimension == sage["secondary"]["dimension"]
    assert list(f_vector(S)) == sage["secondary"]["f_vector"]
    assert sum(sage["regular"]) == len(S.vertices)
