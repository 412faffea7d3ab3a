"""Separation: the cuts of given families violated by a point, most violated first.

Split out of :mod:`polytopes.cuts` (which re-exports :func:`separate`); used by the
branch-and-cut loop of the edge formulation and by the claim checks.
"""

from __future__ import annotations

import heapq
import itertools
from collections.abc import Iterable, Iterator, Mapping, Sequence
from fractions import Fraction
from typing import Any

import networkx as nx

from geometry.configuration import PointConfiguration
from geometry.errors import InvalidConfiguration
from polytopes.cuts import (
    FAMILIES,
    TRIANGLE_FAMILIES,
    ConvexRegion,
    Cut,
    _canonical_cycle,
    _make,
    _polygon_terms,
    _prefix,
    convex_regions,
)
from polytopes.graphs import (
    EdgeGraph,
    IntersectionGraph,
    edge_graph,
    triangle_graph,
)
from polytopes.polytope import as_fraction

Label = tuple[int, ...]
_ZERO = Fraction(0)
_ONE = Fraction(1)


# ---------------------------------------------------------------------- separation
def _point(x: Mapping[Label, Any] | Sequence[Any], G: IntersectionGraph) -> dict[int, Fraction]:
    """Nonzero coordinates of x by position; hull edges not among G's labels are ignored."""
    out: dict[int, Fraction] = {}
    if isinstance(x, Mapping):
        hull = set(getattr(G, "hull", ()))
        for lab, v in x.items():
            k = G.index.get(lab)
            if k is None:
                if lab in hull:
                    continue
                raise InvalidConfiguration(f"x has a value for {lab!r}, which is not a coordinate of {G!r}")
            f = as_fraction(v, f"x[{lab!r}]")
            if f:
                out[k] = f
        return out
    vals = list(x)
    if len(vals) != len(G.labels):
        raise InvalidConfiguration(f"x has {len(vals)} coordinates, {G!r} has {len(G.labels)}")
    for k, v in enumerate(vals):
        f = as_fraction(v, f"x[{G.labels[k]!r}]")
        if f:
            out[k] = f
    return out


def _induced(G: IntersectionGraph, nodes: Iterable[int]) -> nx.Graph:
    """The subgraph of G induced by some coordinates (as positions)."""
    S = set(nodes)
    sub = nx.Graph()
    sub.add_nodes_from(S)
    sub.add_edges_from((u, v) for u in S for v in G.adjacency[u] if v in S and u < v)
    return sub


def _sep_cliques(G: IntersectionGraph, xv: dict[int, Fraction]) -> Iterator[Cut]:
    """Violated maximal cliques: each maximal clique Q of the support graph with x(Q) > 1,
    extended to a maximal clique of G by zero-valued nodes (lowest label first)."""
    fam = _prefix(G) + "clique"
    adj = G.adjacency
    Sset = set(xv)
    for Q in nx.find_cliques(_induced(G, xv)):
        if sum((xv[k] for k in Q), _ZERO) <= 1:
            continue
        common = set.intersection(*(set(adj[k]) for k in Q)) - Sset
        K = list(Q)
        for c in sorted(common):
            if all(c in adj[k] for k in K[len(Q) :]):
                K.append(c)
        if len(K) >= 3:
            labs = tuple(sorted(G.labels[k] for k in K))
            yield _make(G, fam, labs, {v: 1 for v in labs}, 1)


def _sep_odd_cycles(
    G: IntersectionGraph, xv: dict[int, Fraction], max_length: int | None, method: str
) -> Iterator[Cut]:
    """Violated chordless odd cycles (length >= 5) in the support graph, per component."""
    fam = _prefix(G) + "odd-cycle"
    sub = _induced(G, (k for k, v in xv.items() if v < 1))
    found: set[tuple[Label, ...]] = set()
    for comp in nx.connected_components(sub):
        if len(comp) < 5:
            continue
        H = sub.subgraph(comp)
        use_enum = method == "enumerate" or (method == "auto" and len(comp) <= 30)
        cycles = (
            nx.chordless_cycles(H, length_bound=max_length) if use_enum else _gls_cycles(H, xv, max_length)
        )
        for cyc in cycles:
            if len(cyc) >= 5 and len(cyc) % 2 == 1 and 2 * sum((xv[k] for k in cyc), _ZERO) > len(cyc) - 1:
                found.add(_canonical_cycle([G.labels[k] for k in cyc]))
    for C in sorted(found):
        yield _make(G, fam, C, dict.fromkeys(C, 1), (len(C) - 1) // 2)


#: Walks of float weight at least this are not followed (weight 1 means violation 0; the
#: margin keeps float rounding from losing a barely violated cycle).
_GLS_CUTOFF = 1.0 + 1e-9


def _gls_cycles(H: nx.Graph, xv: dict[int, Fraction], max_length: int | None) -> Iterator[list[int]]:
    """Grötschel-Lovász-Schrijver odd-cycle separation on the bipartite double cover.

    Edge weights ``1 - x_u - x_v``; a cycle of weight ``w`` has violation ``(1 - w)/2``.
    The search runs in floats; the caller checks every candidate exactly.  For each start node, the shortest odd closed walk is reduced to
    a simple odd cycle and then, along chords, to a chordless one (neither step lowers the
    violation when ``x`` satisfies the crossing constraints).
    """
    xf = {k: float(xv[k]) for k in H}
    for s in sorted(H):
        dist = {(s, 0): 0.0}
        prev: dict[tuple[int, int], tuple[int, int]] = {}
        heap = [(0.0, s, 0)]
        while heap:
            d, u, p = heapq.heappop(heap)
            if d > dist.get((u, p), float("inf")) or d >= _GLS_CUTOFF:
                continue
            if (u, p) == (s, 1):
                break
            for v in H[u]:
                nd = d + max(0.0, 1.0 - xf[u] - xf[v])
                key = (v, 1 - p)
                if nd < dist.get(key, float("inf")):
                    dist[key] = nd
                    prev[key] = (u, p)
                    heapq.heappush(heap, (nd, v, 1 - p))
        if (s, 1) not in prev:
            continue
        walk = [s]
        node = (s, 1)
        while node != (s, 0):
            node = prev[node]
            walk.append(node[0])
        cyc = _odd_simple_cycle(walk[:-1])
        if cyc is not None:
            cyc = _chordless_odd(H, cyc)
            if max_length is None or len(cyc) <= max_length:
                yield cyc


def _odd_simple_cycle(walk: list[int]) -> list[int] | None:
    """An odd simple cycle inside an odd closed walk (vertex list, last joins first)."""
    while True:
        pos: dict[int, int] = {}
        for i, v in enumerate(walk):
            if v in pos:
                j = pos[v]
                inner, outer = walk[j:i], walk[:j] + walk[i:]
                walk = inner if len(inner) % 2 == 1 else outer
                break
            pos[v] = i
        else:
            return walk if len(walk) % 2 == 1 and len(walk) >= 3 else None


def _chordless_odd(H: nx.Graph, cyc: list[int]) -> list[int]:
    while True:
        k = len(cyc)
        chord = next(
            (
                (a, b)
                for a in range(k)
                for b in range(a + 2, k)
                if not (a == 0 and b == k - 1) and H.has_edge(cyc[a], cyc[b])
            ),
            None,
        )
        if chord is None:
            return cyc
        a, b = chord
        inner = cyc[a : b + 1]
        cyc = inner if len(inner) % 2 == 1 else cyc[: a + 1] + cyc[b:]


def _sep_dominance(G: EdgeGraph, xv: dict[int, Fraction]) -> Iterator[Cut]:
    total = [_ZERO] * len(G.labels)
    adj = G.adjacency
    for k, v in xv.items():
        total[k] += v
        for j in adj[k]:
            total[j] += v
    for k, t in enumerate(total):
        if t < 1:
            e = G.labels[k]
            coeffs = {e: -1}
            coeffs.update({G.labels[j]: -1 for j in adj[k]})
            yield _make(G, "dominance", (e,), coeffs, -1)


def _polygon_candidates(
    G: IntersectionGraph, xv: dict[int, Fraction], all_points_up_to: int
) -> list[list[int]]:
    """Vertex candidates for polygon separation: every point for small n, else the
    endpoints of the fractional coordinates of each connected fractional component."""
    if G.A.n <= all_points_up_to:
        return [list(range(G.A.n))]
    sub = _induced(G, (k for k, v in xv.items() if v < 1))
    comps = [sorted({p for k in comp for p in G.labels[k]}) for comp in nx.connected_components(sub)]
    return sorted(comps, key=len)


def _sep_polygons(
    G: IntersectionGraph,
    xv: dict[int, Fraction],
    family: str,
    max_size: int | None,
    all_points_up_to: int,
    budget: int,
) -> Iterator[Cut]:
    """Violated polygon cuts; small polygons first, at most ``budget`` polygons looked at
    on configurations with more than ``all_points_up_to`` points."""
    x = {G.labels[k]: v for k, v in xv.items()}
    exact = G.A.n <= all_points_up_to
    seen: set[tuple[int, ...]] = set()
    low = 4 if family == "polygon-face" else 3
    for cand in _polygon_candidates(G, xv, all_points_up_to):
        if exact:
            regions: Iterable[ConvexRegion] = convex_regions(G.A, low, max_size, cand)
        else:
            top = min(len(cand), 6 if max_size is None else max_size)
            regions = itertools.chain.from_iterable(
                convex_regions(G.A, k, k, cand) for k in range(low, top + 1)
            )
        for R in regions:
            if R.polygon in seen:
                continue
            if not exact and len(seen) >= budget:
                return
            seen.add(R.polygon)
            tr = _polygon_terms(G, R, family)
            if tr is not None and sum((x.get(t, _ZERO) for t in tr[0]), _ZERO) > tr[1]:
                yield _make(G, family, R.polygon, dict.fromkeys(tr[0], 1), tr[1])


def separate(
    families: Iterable[str],
    A: PointConfiguration | IntersectionGraph,
    x: Mapping[Label, Any] | Sequence[Any],
    *,
    hull_edges: bool = False,
    fine: bool | None = None,
    max_cuts: int | None = None,
    odd_cycle_max_length: int | None = None,
    odd_cycle_method: str = "auto",
    polygon_max_size: int | None = None,
    polygon_all_points_up_to: int = 12,
    polygon_budget: int = 20_000,
) -> list[Cut]:
    """The cuts of the given families violated by ``x``, most violated first (exact).

    The arguments come in the order of :func:`polytopes.cuts.generate` (``generate(family,
    G)``): the families, then the configuration or graph, then the point.

    Parameters
    ----------
    families : iterable of str
        From :data:`EDGE_FAMILIES` or from :data:`TRIANGLE_FAMILIES` (not both).
    A : PointConfiguration or IntersectionGraph
        The configuration (the graph is then built and cached with ``hull_edges``/``fine``;
        ``fine`` defaults to True for edges, False for triangles) or the graph itself.
    x : mapping ``{label: value}`` or sequence in the graph's label order
        A point, normally of ``P_rel`` (or of P2 for triangle families).  Values are exact
        (int, Fraction, rational string).  With an :class:`EdgeGraph` without hull edges,
        values given for hull edges are ignored.
    max_cuts : int, optional
        Keep only the most violated ones.
    odd_cycle_max_length : int, optional
        Longest cycle searched (None: any).
    odd_cycle_method : ``"auto"``, ``"enumerate"`` or ``"shortest-path"``
        ``"enumerate"`` lists every violated chordless odd cycle of the support graph
        (exact); ``"shortest-path"`` is the Grötschel-Lovász-Schrijver search (a most
        violated cycle through each node).  ``"auto"`` enumerates on components with at
        most 30 fractional nodes.
    polygon_max_size : int, optional
        Largest polygon searched.  Polygons are searched over all points when
        ``n <= polygon_all_points_up_to`` (then exact for the family), else over the
        endpoints of each connected component of fractional coordinates, smallest polygons
        first, with at most 6 vertices unless ``polygon_max_size`` says otherwise and at
        most ``polygon_budget`` polygons in all (a heuristic for large instances).

    Returns
    -------
    list of Cut
        Violated cuts (``violation > 0``), sorted by decreasing violation, then name.

    Notes
    -----
    For clique cuts, a violated maximal clique of the graph meets the support in a clique
    of the support graph; one violated cut is returned per maximal clique of the support
    graph (extended by zero-valued nodes).  Odd cycles: when ``x`` satisfies the crossing
    constraints a violated odd cycle has no zero nor one node, so only fractional nodes are
    searched.
    """
    fams = list(dict.fromkeys(families))
    for f in fams:
        if f not in FAMILIES:
            raise InvalidConfiguration(f"unknown cut family {f!r}; choose from {FAMILIES}")
    tri = [f for f in fams if f in TRIANGLE_FAMILIES]
    if tri and len(tri) != len(fams):
        raise InvalidConfiguration(
            "separate edge and triangle families separately: x lives on one kind of coordinates"
        )
    if isinstance(A, IntersectionGraph):
        G = A
        want = "triangle" if tri else "edge"
        if fams and G.kind != want:
            raise InvalidConfiguration(f"families {fams} need a {want} graph, got {G!r}")
    elif tri:
        G = triangle_graph(A, False if fine is None else fine)
    else:
        G = edge_graph(A, hull_edges, True if fine is None else fine)
    xv = _point(x, G)
    out: list[Cut] = []
    for f in fams:
        base = f.removeprefix("triangle-")
        if base == "clique":
            out.extend(_sep_cliques(G, xv))
        elif base == "odd-cycle":
            out.extend(_sep_odd_cycles(G, xv, odd_cycle_max_length, odd_cycle_method))
        elif f == "dominance":
            out.extend(_sep_dominance(G, xv))  # type: ignore[arg-type]
        else:
            out.extend(_sep_polygons(G, xv, f, polygon_max_size, polygon_all_points_up_to, polygon_budget))
    xl = {G.labels[k]: v for k, v in xv.items()}
    scored = [(c.violation(xl), c) for c in out]
    scored = [(v, c) for v, c in scored if v > 0]
    scored.sort(key=lambda vc: (-vc[0], vc[1].name))
    cuts = [c for _, c in scored]
    return cuts if max_cuts is None else cuts[:max_cuts]
