"""Bistellar flips and the flip graph (geometry.flips) against TOPCOM's flip enumeration."""

from __future__ import annotations

import json
import subprocess

import networkx as nx
import pytest
from topcom import available, homogeneous

from geometry.configuration import PointConfiguration
from geometry.enumeration import count_triangulations, triangulations
from geometry.flips import flip_graph, flips
from geometry.named import by_name, random_uniform
from geometry.triangulation import Triangulation
from tripoly.cli import main


def topcom_flip_graph(A: PointConfiguration, fine: bool = False, regular: bool = False) -> tuple[int, int]:
    """``(triangulations, flips)`` printed by ``points2[fine]triangs --flips [--regular]``.

    TOPCOM explores the flip component of its seed; for these configurations the flip
    graph is connected, so this is the whole graph.
    """
    prog = "topcom-points2finetriangs" if fine else "topcom-points2triangs"
    if not available(prog):
        pytest.skip(f"{prog} is not installed")
    cmd = [prog, "--flips"] + (["--regular"] if regular else [])
    out = subprocess.run(cmd, input=homogeneous(A), capture_output=True, text=True, timeout=600, check=True)
    lines = out.stdout.splitlines()
    return sum(ln.startswith("T[") for ln in lines), sum(ln.startswith("flip[") for ln in lines)


SPECS = [
    "mother",
    "cube",
    "grid:3x3",
    "random:7:seed=5:bound=4:gp=0",
    "random:8:d=3:seed=3:bound=4:gp=0",
    "simplex-product:2:2",
]


@pytest.mark.parametrize("spec", SPECS)
@pytest.mark.parametrize(("fine", "regular"), [(False, False), (True, False), (False, True)])
def test_flip_graph_against_topcom(spec: str, fine: bool, regular: bool) -> None:
    A = by_name(spec)
    G = flip_graph(A, fine=fine, regular=regular)
    assert (G.number_of_nodes(), G.number_of_edges()) == topcom_flip_graph(A, fine, regular)
    assert nx.is_connected(G)
    if not regular:
        assert G.number_of_nodes() == count_triangulations(A, fine=fine)


def test_square_has_one_flip() -> None:
    sq = PointConfiguration([[0, 0], [1, 0], [0, 1], [1, 1]])
    (f,) = flips(Triangulation(sq, [[0, 1, 2], [1, 2, 3]]))
    assert f.result.sorted_simplices() == [[0, 1, 3], [0, 2, 3]]
    assert f.link == frozenset({()})


def test_every_flip_is_a_valid_triangulation_and_reversible() -> None:
    A = random_uniform(7, 3, 4, 3, False)  # degenerate 3D: coplanar and collinear points
    for T in triangulations(A):
        for f in flips(T):
            assert f.result.is_valid()
            back = [g.result for g in flips(f.result) if g.circuit == f.circuit.negated()]
            assert T in back


def test_insertion_flip_in_the_mother() -> None:
    A = by_name("mother")
    T = Triangulation(A, [[0, 1, 2]])
    results = sorted(len(f.result) for f in flips(T))
    assert results == [3, 3, 3]  # insert one of the three inner points


@pytest.mark.slow
def test_flip_graph_delta3_delta2() -> None:
    A = by_name("simplex-product:3:2")
    G = flip_graph(A)
    assert (G.number_of_nodes(), G.number_of_edges()) == topcom_flip_graph(A)


def test_cli_flips(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["flips", "mother", "--json"]) == 0
    assert json.loads(capsys.readouterr().out) == {"triangulations": 18, "flips": 30, "components": 1}
    assert main(["flips", "mother", "--regular", "--json"]) == 0
    assert json.loads(capsys.readouterr().out) == {"triangulations": 16, "flips": 24, "components": 1}
    assert main(["flips", "mother"]) == 0
    assert "30 flips" in capsys.readouterr().out
    assert main(["flips", "random:4:d=3:seed=1:gp=0:bound=1"]) == 2


def test_cli_flips_and_regularity_time_limits(capsys: pytest.CaptureFixture[str]) -> None:
    """--max-seconds: a finished run answers as without it; a run past the limit exits 3."""
    from tripoly.cli import main

    assert main(["flips", "mother", "--json", "--max-seconds", "60"]) == 0
    assert json.loads(capsys.readouterr().out) == {"triangulations": 18, "flips": 30, "components": 1}
    assert main(["flips", "grid:3x4", "--max-seconds", "0.5"]) == 3
    assert "--max-seconds" in capsys.readouterr().err
    from geometry.enumeration import triangulations
    from geometry.named import mother
    from geometry.regularity import regularity

    T = next(iter(triangulations(mother())))
    rc = main(["regularity", "mother", json.dumps(T.sorted_simplices()), "--json", "--max-seconds", "60"])
    assert rc == 0
    assert json.loads(capsys.readouterr().out)["regular"] == regularity(T).regular
