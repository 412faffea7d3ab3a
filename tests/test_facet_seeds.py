"""Facets proposed by HiGHS, lifted or given by cliques, certified exactly
(:mod:`polytopes.facet_seeds`), and the walk of :mod:`polytopes.facet_orbits` started from
them, checkpointed (resumed after a stop) and run on a process pool: the same facets as
cddlib's complete list for P_ind of the convex 6- and 7-gon (35 and 283 facets)."""

from __future__ import annotations

import concurrent.futures as cf
import multiprocessing
import random

import numpy as np
import pytest

from geometry.errors import InvalidConfiguration
from geometry.named import convex_polygon
from polytopes.edge import P_ind, edge_graph
from polytopes.facet_orbits import antiblocking_facet_orbits
from polytopes.facet_seeds import certify_facet, clique_facets, highs_facets, lift
from polytopes.orbit_store import OrbitStore
from polytopes.orbits import OrbitTimeout


def dissections(n: int) -> list[tuple[int, ...]]:
    return sorted({tuple(int(x) for x in v) for v in P_ind(convex_polygon(n)).vertices})


def cdd_nontrivial(n: int) -> set[tuple[tuple[int, ...], int]]:
    out = set()
    for c in P_ind(convex_polygon(n)).facet_inequalities:
        if c.rhs > 0:
            out.add((tuple(int(x) for x in c.coeffs), int(c.rhs)))
    return out


@pytest.fixture(scope="module")
def seven() -> tuple[list[tuple[int, ...]], set[tuple[tuple[int, ...], int]]]:
    return dissections(7), cdd_nontrivial(7)


def test_highs_proposals_are_exact_facets(seven) -> None:
    X, facets = seven
    got = highs_facets(X, 40, seed=3)
    assert got and got <= facets  # every certified proposal is one of cddlib's facets


def test_certify_refuses_what_is_no_facet(seven) -> None:
    X, facets = seven
    a, b = min(facets)
    assert certify_facet(X, a, b) == (a, b)
    assert certify_facet(X, [2 * x for x in a], 2 * b) == (a, b)  # scaled: the same row
    assert certify_facet(X, a, b - 1) is None  # violated
    assert certify_facet(X, a, b + 1) is None  # valid, no tight point
    assert certify_facet(X, [1] + [0] * 13, 1) is None  # x_e <= 1: valid, a face of lower dimension


def test_cliques_are_the_clique_and_crossing_facets(seven) -> None:
    X, facets = seven
    M = np.array(X)
    N = M.shape[1]
    both = M.T @ M  # 0 exactly where two diagonals are never in one dissection: they cross
    cross = [sum(1 << j for j in range(N) if j != i and both[i, j] == 0) for i in range(N)]
    K = clique_facets(cross, len(cross))
    # Padberg: each maximal clique row is a facet; on the 7-gon 7 cliques and 21 crossing pairs
    assert all(certify_facet(X, a, b) == (a, b) for a, b in K) and facets >= K
    assert len(K) == 7 + 21


def test_lifted_hexagon_facets_are_heptagon_facets(seven) -> None:
    X7, facets7 = seven
    lab6 = [tuple(e) for e in edge_graph(convex_polygon(6)).labels]
    lab7 = [tuple(e) for e in edge_graph(convex_polygon(7)).labels]
    idx = {e: i for i, e in enumerate(lab7)}
    new = [j for j, e in enumerate(lab7) if 6 in e or e == (0, 5)]
    rng = random.Random(1)
    for a6, b in sorted(cdd_nontrivial(6)):
        a = [0] * len(lab7)
        for k, e in enumerate(lab6):
            a[idx[e]] = a6[k]
        order = new[:]
        rng.shuffle(order)
        row = lift(X7, a, b, order)
        assert row in facets7  # sequential lifting of a facet of a face is a facet


def test_walk_from_seeds_on_a_pool_resumes_after_a_stop(tmp_path, seven) -> None:
    X, facets = seven
    seeds = sorted(highs_facets(X, 5, seed=2))
    path = str(tmp_path / "p7.sqlite")
    st = OrbitStore(path)
    with pytest.raises(OrbitTimeout):  # stopped at once: the seeds are in the store, not done
        antiblocking_facet_orbits(X, seeds=seeds, store=st, max_seconds=0.0)
    found, todo = st.load()
    assert found and len(found) == len(todo)
    st.close()
    st = OrbitStore(path)
    ctx = multiprocessing.get_context("fork")
    with cf.ProcessPoolExecutor(2, mp_context=ctx) as ex:
        R = antiblocking_facet_orbits(X, seeds=seeds, store=st, executor=ex, workers=2)
    assert R.stats["resumed_orbits"] == len(found)
    assert (R.n_total, len(R.orbits)) == (283, 34)
    got = {(tuple(int(x) for x in c.coeffs), int(c.rhs)) for c in R.expand() if c.rhs > 0}
    assert got == facets
    found2, todo2 = st.load()
    assert len(found2) == 34 - 2 and todo2 == []  # every nontrivial orbit recorded and done (2 bound orbits)
    st.close()
    # the same store for another point set is refused
    with pytest.raises(InvalidConfiguration):
        antiblocking_facet_orbits(dissections(6), seeds=[], store=OrbitStore(path))


def test_a_seed_that_is_no_facet_is_refused(seven) -> None:
    X, _ = seven
    with pytest.raises(InvalidConfiguration, match="not a nontrivial facet"):
        antiblocking_facet_orbits(X, seeds=[((1,) + (0,) * 13, 1)])


def test_seeds_give_cddlib_on_the_hexagon() -> None:
    X = dissections(6)
    R = antiblocking_facet_orbits(X, seeds=highs_facets(X, 3, seed=5))
    assert (R.n_total, len(R.orbits)) == (35, 8)
    assert R.expand() == P_ind(convex_polygon(6)).facet_inequalities
    assert R.stats["seeds"] >= 1 and R.stats["expanded_orbits"] == 6


def test_cli_facets_on_a_local_cluster_with_a_checkpoint(tmp_path, capsys) -> None:
    """``tripoly polytope P_ind convex:6 --facets --symmetry --workers 2 --checkpoint F``: the walk
    from HiGHS seeds on a Dask LocalCluster, recorded in F; a rerun resumes from F alone."""
    import json

    import tripoly.cli as cli

    path = str(tmp_path / "c6.sqlite")
    argv = ["polytope", "P_ind", "convex:6", "--facets", "--symmetry", "--json", "--checkpoint", path]
    for extra in (["--workers", "2"], []):
        assert cli.main([*argv, *extra]) == 0
        out = json.loads(capsys.readouterr().out)
        assert (out["n_facets"], out["n_facet_orbits"]) == (35, 8)
    found, todo = OrbitStore(path).load()
    assert len(found) == 8 - 2 and todo == []  # the 6 nontrivial orbits, all expanded
