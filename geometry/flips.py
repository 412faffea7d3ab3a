"""Bistellar flips in any dimension, from the circuits, and the flip graph.

A circuit ``Z = (Z+, Z-)`` of ``A`` has exactly two triangulations of ``conv(Z)``:
``T+ = {Z \\ {z} : z in Z+}`` and ``T- = {Z \\ {z} : z in Z-}``.  A triangulation ``T``
*contains a flip supported on Z* when every cell of ``T+`` is a face of ``T`` and all of
them have the same link ``L`` in ``T``; the flip replaces the simplices ``T+ * L`` by
``T- * L`` (De Loera-Rambau-Santos, *Triangulations*, §4.4).  Circuits of every size give
the flips, so degenerate configurations are covered (circuits of fewer than ``d+2``
points, with non-trivial links), and ``|Z+| = 1`` gives the insertion / deletion flips that
add or remove the point ``Z+`` -- those connect triangulations that use different points.

The flip graph of all triangulations (:func:`flip_graph`) has the triangulations of
:func:`geometry.enumeration.triangulations` as nodes and one edge per flip; every flip's
result is looked up in that list, so a flip that produced anything else would be a bug
and raises.  The flip graph of a configuration can be disconnected (Santos 2000); its
regular triangulations always form one connected subgraph (the graph of the secondary
polytope).

Examples
--------
>>> from geometry.named import mother
>>> G = flip_graph(mother())
>>> G.number_of_nodes(), G.number_of_edges()
(18, 30)
>>> from geometry.configuration import PointConfiguration
>>> from geometry.triangulation import Triangulation
>>> sq = PointConfiguration([[0, 0], [1, 0], [0, 1], [1, 1]])
>>> [f.result.sorted_simplices() for f in flips(Triangulation(sq, [[0, 1, 2], [1, 2, 3]]))]
[[[0, 1, 3], [0, 2, 3]]]
"""

from __future__ import annotations

import itertools
from collections.abc import Iterator
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import networkx as nx

from geometry.circuits import SignedSet, circuits
from geometry.configuration import PointConfiguration, Simplex
from geometry.triangulation import Triangulation

__all__ = ["Flip", "flip_graph", "flips"]


@dataclass(frozen=True)
class Flip:
    """One flip of a triangulation.

    Attributes
    ----------
    circuit : SignedSet
        The supporting circuit, oriented so that the flip replaces ``T+`` (cells
        ``Z \\ {z}``, ``z`` in ``plus``) by ``T-``.
    link : frozenset of Simplex
        The common link ``L`` of the cells of ``T+`` (``{()}`` for a full circuit).
    result : Triangulation
        The flipped triangulation.
    """

    circuit: SignedSet
    link: frozenset[Simplex]
    result: Triangulation


@dataclass(frozen=True)
class _Oriented:
    circuit: SignedSet
    plus_cells: tuple[Simplex, ...]
    minus_cells: tuple[Simplex, ...]


@lru_cache(maxsize=16)
def _oriented_circuits(A: PointConfiguration) -> tuple[dict[Simplex, list[_Oriented]], tuple[int, ...]]:
    """Both orientations of every circuit, indexed by the smallest cell of ``T+``."""
    index: dict[Simplex, list[_Oriented]] = {}
    sizes: set[int] = set()
    for z in circuits(A):
        for c in (z, z.negated()):
            Z = sorted(c.support)
            plus = tuple(tuple(v for v in Z if v != p) for p in sorted(c.plus))
            minus = tuple(tuple(v for v in Z if v != m) for m in sorted(c.minus))
            o = _Oriented(c, plus, minus)
            index.setdefault(min(plus), []).append(o)
            sizes.add(len(Z) - 1)
    return index, tuple(sorted(sizes))


def _flips(T: Triangulation, index: dict[Simplex, list[_Oriented]], sizes: tuple[int, ...]) -> Iterator[Flip]:
    A = T.configuration
    star: dict[Simplex, list[Simplex]] = {}
    for s in T.simplices:
        for k in sizes:
            for f in itertools.combinations(s, k):
                star.setdefault(f, []).append(s)
    for first in [f for f in star if f in index]:
        for o in index[first]:
            link: frozenset[Simplex] | None = None
            ok = True
            for cell in o.plus_cells:
                around = star.get(cell)
                if around is None:
                    ok = False
                    break
                cs = set(cell)
                lk = frozenset(tuple(v for v in s if v not in cs) for s in around)
                if link is None:
                    link = lk
                elif lk != link:
                    ok = False
                    break
            if not ok or link is None:
                continue
            old = {tuple(sorted((*c, *lnk))) for c in o.plus_cells for lnk in link}
            new = {tuple(sorted((*c, *lnk))) for c in o.minus_cells for lnk in link}
            result = Triangulation._trusted(A, frozenset((T.simplices - old) | new))
            yield Flip(o.circuit, link, result)


def flips(T: Triangulation) -> list[Flip]:
    """All flips of ``T`` (see the module docstring), insertion and deletion flips included.

    Parameters
    ----------
    T : Triangulation
        A triangulation of a full-dimensional configuration (not re-checked).

    Returns
    -------
    list of Flip
        One per oriented circuit ``Z`` on which ``T`` is flippable.
    """
    index, sizes = _oriented_circuits(T.configuration)
    return list(_flips(T, index, sizes))


def flip_graph(
    A: PointConfiguration, fine: bool = False, regular: bool = False, progress: Any = None
) -> nx.Graph:
    """The flip graph of all triangulations of ``A`` as a :class:`networkx.Graph`.

    Parameters
    ----------
    A : PointConfiguration
        Full-dimensional, any dimension, degenerate allowed.
    fine : bool
        Only fine triangulations (and the flips between them).
    regular : bool
        Only regular triangulations (:mod:`geometry.regularity`); the result is the graph
        of the secondary polytope.
    progress : tqdm-like, optional
        ``update(1)`` per triangulation whose flips are done.

    Returns
    -------
    networkx.Graph
        Nodes ``0..N-1`` with attribute ``triangulation``; each edge has the attribute
        ``circuit`` (the :class:`~geometry.circuits.SignedSet` of the flip, oriented from
        the smaller node).

    Raises
    ------
    RuntimeError
        If a flip produced a set of simplices that is not a triangulation of ``A`` (a bug).
    """
    from geometry.enumeration import triangulations

    tris = list(triangulations(A, fine=fine))
    if regular:
        from geometry.regularity import RegularityTester

        test = RegularityTester(A)
        tris = [T for T in tris if test(T).regular]
    node = {T.simplices: k for k, T in enumerate(tris)}
    G = nx.Graph()
    for k, T in enumerate(tris):
        G.add_node(k, triangulation=T)
    if progress is not None and hasattr(progress, "total"):
        progress.total = len(tris)
    index, sizes = _oriented_circuits(A)
    for k, T in enumerate(tris):
        for f in _flips(T, index, sizes):
            j = node.get(f.result.simplices)
            if j is None:
                if (fine and not f.result.is_fine()) or regular:
                    continue
                raise RuntimeError(f"flip on {f.circuit} of {T} gave {f.result}, not a triangulation")
            if k < j:
                G.add_edge(k, j, circuit=f.circuit)
        if progress is not None:
            progress.update(1)
    return G
