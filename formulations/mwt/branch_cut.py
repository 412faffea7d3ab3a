"""Branch and cut for the edge formulation of the MWT (Kyoda-Imai-Takeuchi-Tajima, KITT §3).

For a region ``R`` (a face of the skeleton, or the whole hull) with candidate diagonals
``D``: ``min sum |e| x_e`` subject to ``x_e + x_f <= 1`` for crossing ``e, f``,
``sum x_e = M`` (the number of diagonals of any triangulation of ``R``) and ``0 <= x <= 1``.
HiGHS has no cut callback, so the loop is explicit: solve the LP, separate violated cuts,
add them as rows (the :class:`highspy.Highs` object is kept, so re-solves start from the
previous basis), and branch (depth first, most fractional edge, the ``x_e = 1`` child
first) when no cut is found.  Cut families (separated locally, in floats, each cut valid
for every set of non-crossing edges):

* clique cuts ``x(K) <= 1`` for triangles and 4-cliques of the crossing graph on the
  fractional support (KITT "clique condition");
* odd-cycle cuts ``x(C) <= (|C| - 1)/2`` by the Grötschel-Lovász-Schrijver shortest path in
  the bipartite double cover with weights ``1 - x_e - x_f`` (KITT "odd-cycle condition");
* convex polygon cuts (KITT Thm. 1 / Prop. 2) for empty convex ``k``-gons, ``k = 5, 6``, on
  the endpoints of fractional edges: the diagonals sum to at most ``k - 3``.

Cut definitions are shared with :mod:`polytopes.cuts` (the exact families of the edge
polytope): :func:`cut_row` gives the edges and right-hand side of a clique, odd-cycle or
polygon-face cut exactly as :func:`polytopes.cuts.clique_cuts`,
:func:`polytopes.cuts.odd_cycle_cuts` and :func:`polytopes.cuts.convex_polygon_face`
define them (the polygon's diagonals come from the same helper).  Only the *search* is
local and in floats: :func:`polytopes.separation.separate` works in exact rationals on an
:class:`~polytopes.edge.EdgeGraph` of a :class:`~geometry.configuration.PointConfiguration`
(networkx cliques and cycles, every convex polygon for small ``n``); measured on the
regions of 10-12 uniform points where cuts are needed (78 separation rounds), it took
8.4 s against 1.8 s for this search -- 4.7x, not counting the graph construction per
face -- so the loop keeps the float search.  A cut found here is only a candidate row: it
is valid by its family's theorem whatever the float values were (checked exactly against
every triangulation in ``tests/test_mwt.py``), and the final answer is checked exactly.

``M`` follows from the angle sum: a region whose outer cycle has ``c_0`` corners and whose
holes have ``c_i`` corners (``0`` for an isolated point) has
``T = (c_0 - 2) + sum_i (c_i + 2)`` triangles in every triangulation and
``M = (3T - sum_i c_i - c_0) / 2`` diagonals.

Nemhauser-Trotter (KITT §6): with ``nemhauser_trotter=True`` the vertex packing LP
``max sum (U - c_e) x_e`` over ``x_e + x_f <= 1`` (``U = max c + 1``, so maximum-weight
stable sets are triangulations) is solved first; its basic optimum is half-integral and,
by Nemhauser and Trotter, some optimal integer solution agrees with its integral
coordinates, which are then fixed.
"""

from __future__ import annotations

import heapq
import itertools
import time
from collections.abc import Sequence
from dataclasses import dataclass

import highspy
import numpy as np

from formulations.mwt.exact import orient, sqdist
from formulations.mwt.faces import Faces
from formulations.mwt.walk import segments_cross_mask
from geometry.errors import SolverFailed
from polytopes.cuts import _diagonals

__all__ = ["EdgeSolution", "cut_row", "solve_edge_region", "solve_face_edges"]

_TOL = 1e-6


@dataclass
class EdgeSolution:
    """Result of the branch and cut (fields as :class:`formulations.mwt.lp.RegionSolution`)."""

    triangles: np.ndarray
    value: float
    lp_value: float
    lp_integral: bool
    mip_nodes: int
    columns: int
    rows: int
    cuts: int
    seconds: float
    fixed_by_nt: int = 0
    cut_rows: list[tuple[str, tuple[int, ...], list[tuple[int, int]], int]] | None = None
    """The cuts added: ``(family, support, edges as point pairs, rhs)`` (``x(edges) <= rhs``)."""


def cut_row(
    family: str, support: Sequence[int], E: np.ndarray, index: dict[tuple[int, int], int]
) -> tuple[list[int], int]:
    """The columns and right-hand side of a cut, by the definitions of :mod:`polytopes.cuts`.

    ``family`` is ``"clique"`` (``support``: pairwise crossing columns, ``x(K) <= 1``),
    ``"odd-cycle"`` (columns of an odd cycle of the crossing graph,
    ``x(C) <= (|C| - 1) / 2``) or ``"polygon-face"`` (``support``: point indices of a convex
    polygon in counter-clockwise order; KITT Prop. 2, the diagonals present among the
    columns sum to at most ``k - 3``).

    Examples
    --------
    >>> E = np.array([[0, 2], [1, 3], [0, 3]])
    >>> idx = {(0, 2): 0, (1, 3): 1, (0, 3): 2}
    >>> cut_row("polygon-face", (0, 1, 2, 3), E, idx)
    ([0, 1], 1)
    >>> cut_row("odd-cycle", (0, 1, 2), E, idx)
    ([0, 1, 2], 1)
    """
    if family == "clique":
        return sorted(int(j) for j in support), 1
    if family == "odd-cycle":
        if len(support) % 2 == 0:
            raise ValueError(f"an odd cycle needs an odd number of edges, got {len(support)}")
        return [int(j) for j in support], (len(support) - 1) // 2
    if family == "polygon-face":
        cols = [index[e] for e in _diagonals([int(v) for v in support]) if e in index]
        return sorted(cols), len(support) - 3
    raise ValueError(f"unknown cut family {family!r}")


def solve_face_edges(
    P: np.ndarray,
    F: Faces,
    f: int,
    tri: np.ndarray,
    boundary: np.ndarray,
    lp_only: bool = False,
    nemhauser_trotter: bool = False,
    families: tuple[str, ...] = ("clique", "odd-cycle", "convex-polygon"),
) -> EdgeSolution:
    """Branch and cut on face ``f`` of ``F`` with the empty triangles ``tri`` inside it."""
    cyc = [int(F.face_outer[f]), *F.face_holes.get(f, [])]
    corners = [F.cycle_halfedges(c).size for c in cyc]
    T = (corners[0] - 2) + sum(c + 2 for c in corners[1:]) + 2 * len(F.face_points.get(f, []))
    B = sum(corners)
    return solve_edge_region(
        P,
        tri,
        boundary,
        T,
        B,
        lp_only=lp_only,
        nemhauser_trotter=nemhauser_trotter,
        families=families,
    )


def solve_edge_region(
    P: np.ndarray,
    tri: np.ndarray,
    boundary: np.ndarray,
    n_triangles: int,
    n_boundary: int,
    lp_only: bool = False,
    nemhauser_trotter: bool = False,
    max_nodes: int = 100000,
    families: tuple[str, ...] = ("clique", "odd-cycle", "convex-polygon"),
) -> EdgeSolution:
    """Branch and cut over the diagonals used by the empty triangles ``tri`` of a region."""
    t0 = time.perf_counter()
    n = P.shape[0]
    u = np.concatenate([tri[:, 0], tri[:, 1], tri[:, 2]]).astype(np.int64)
    v = np.concatenate([tri[:, 1], tri[:, 2], tri[:, 0]]).astype(np.int64)
    keys = np.unique(np.minimum(u, v) * n + np.maximum(u, v))
    bkeys = np.unique(
        np.minimum(boundary[:, 0], boundary[:, 1]).astype(np.int64) * n
        + np.maximum(boundary[:, 0], boundary[:, 1])
    )
    dk = keys[~np.isin(keys, bkeys)]
    E = np.stack([dk // n, dk % n], axis=1).astype(np.intp)
    m = E.shape[0]
    M = (3 * n_triangles - n_boundary) // 2
    if (3 * n_triangles - n_boundary) % 2 or M < 0 or m < M:
        raise SolverFailed(f"inconsistent region: {n_triangles} triangles, {m} diagonals")
    c = np.sqrt(np.asarray(sqdist(P, E[:, 0], E[:, 1]), dtype=float))
    ii, jj = np.triu_indices(m, 1)
    X = segments_cross_mask(P, E[ii], E[jj]) if ii.size else np.zeros(0, dtype=bool)
    ci, cj = ii[X], jj[X]
    adj: list[set[int]] = [set() for _ in range(m)]
    for a, b in zip(ci.tolist(), cj.tolist(), strict=True):
        adj[a].add(b)
        adj[b].add(a)
    lower = np.zeros(m)
    upper = np.ones(m)
    nt_fixed = 0
    if nemhauser_trotter and m:
        xs = _packing_lp(c, ci, cj, m)
        zero = xs < _TOL
        one = xs > 1 - _TOL
        upper[zero] = 0.0
        lower[one] = 1.0
        nt_fixed = int(zero.sum() + one.sum())
    h = highspy.Highs()
    h.setOptionValue("output_flag", False)
    lp = highspy.HighsLp()
    lp.num_col_ = m
    lp.col_cost_ = c
    lp.col_lower_ = lower
    lp.col_upper_ = upper
    h.passModel(lp)
    rows = 0
    if ci.size:
        k = ci.size
        starts = np.arange(0, 2 * k, 2, dtype=np.int32)
        idx = np.stack([ci, cj], axis=1).ravel().astype(np.int32)
        h.addRows(k, np.full(k, -np.inf), np.ones(k), 2 * k, starts, idx, np.ones(2 * k))
        rows += k
    h.addRow(float(M), float(M), m, np.arange(m, dtype=np.int32), np.ones(m))
    rows += 1
    best_val = np.inf
    best_x: np.ndarray | None = None
    lp_value = np.nan
    lp_integral = False
    n_cuts = 0
    nodes = 0
    seen_cuts: set[tuple[int, ...]] = set()
    added: list[tuple[str, tuple[int, ...], list[tuple[int, int]], int]] = []
    index = {(int(a), int(b)): j for j, (a, b) in enumerate(E.tolist())}
    stack: list[list[tuple[int, float, float]]] = [[]]
    while stack:
        fix = stack.pop()
        nodes += 1
        if nodes > max_nodes:
            raise SolverFailed("branch and cut exceeded the node limit")
        lo, up = lower.copy(), upper.copy()
        for j, a, b in fix:
            lo[j], up[j] = a, b
        h.changeColsBounds(m, np.arange(m, dtype=np.int32), lo, up)
        while True:
            h.run()
            st = h.getModelStatus()
            if st == highspy.HighsModelStatus.kInfeasible:
                x = None
                break
            if st != highspy.HighsModelStatus.kOptimal:
                raise SolverFailed(f"HiGHS: {h.modelStatusToString(st)} in branch and cut")
            x = np.asarray(h.getSolution().col_value)
            obj = float(h.getInfo().objective_function_value)
            if nodes == 1 and np.isnan(lp_value):
                lp_value = obj
                lp_integral = bool(np.all((x < _TOL) | (x > 1 - _TOL)))
            if obj >= best_val - 1e-9 * max(1.0, abs(best_val)):
                x = None
                break
            if np.all((x < _TOL) | (x > 1 - _TOL)):
                best_val, best_x = obj, x.copy()
                x = None
                break
            found = _separate(P, E, x, adj, families) if families else []
            new = []
            for fam, sup in found:
                cols, r = cut_row(fam, sup, E, index)
                if tuple(cols) not in seen_cuts and len(cols) > r:
                    seen_cuts.add(tuple(cols))
                    new.append((fam, sup, cols, r))
            if not new:
                break
            for fam, sup, cols, r in new:
                h.addRow(-np.inf, float(r), len(cols), np.array(cols, dtype=np.int32), np.ones(len(cols)))
                added.append(
                    (fam, tuple(int(v) for v in sup), [(int(E[j, 0]), int(E[j, 1])) for j in cols], r)
                )
            n_cuts += len(new)
            rows += len(new)
        if x is None:
            continue
        if lp_only:
            break
        frac = np.abs(x - 0.5)
        j = int(np.argmin(frac))
        stack.append([*fix, (j, 0.0, 0.0)])
        stack.append([*fix, (j, 1.0, 1.0)])
    if best_x is None:
        if lp_only:
            return EdgeSolution(
                tri[:0],
                np.nan,
                float(lp_value),
                False,
                nodes,
                m,
                rows,
                n_cuts,
                time.perf_counter() - t0,
                nt_fixed,
                added,
            )
        raise SolverFailed("branch and cut found no triangulation")
    chosen = set(dk[best_x > 0.5].tolist()) | set(bkeys.tolist())
    kt = np.stack(
        [
            np.minimum(tri[:, 0], tri[:, 1]).astype(np.int64) * n + np.maximum(tri[:, 0], tri[:, 1]),
            np.minimum(tri[:, 1], tri[:, 2]).astype(np.int64) * n + np.maximum(tri[:, 1], tri[:, 2]),
            np.minimum(tri[:, 2], tri[:, 0]).astype(np.int64) * n + np.maximum(tri[:, 2], tri[:, 0]),
        ],
        axis=1,
    )
    sel = np.isin(kt, np.array(sorted(chosen), dtype=np.int64)).all(axis=1)
    out = tri[sel]
    if out.shape[0] != n_triangles:
        raise SolverFailed(f"edge solution gives {out.shape[0]} triangles, {n_triangles} expected")
    return EdgeSolution(
        out,
        float(best_val),
        float(lp_value),
        lp_integral,
        nodes,
        m,
        rows,
        n_cuts,
        time.perf_counter() - t0,
        nt_fixed,
        added,
    )


def _packing_lp(c: np.ndarray, ci: np.ndarray, cj: np.ndarray, m: int) -> np.ndarray:
    U = float(c.max()) + 1.0
    h = highspy.Highs()
    h.setOptionValue("output_flag", False)
    lp = highspy.HighsLp()
    lp.num_col_ = m
    lp.col_cost_ = -(U - c)  # maximize
    lp.col_lower_ = np.zeros(m)
    lp.col_upper_ = np.ones(m)
    h.passModel(lp)
    if ci.size:
        k = ci.size
        h.addRows(
            k,
            np.full(k, -np.inf),
            np.ones(k),
            2 * k,
            np.arange(0, 2 * k, 2, dtype=np.int32),
            np.stack([ci, cj], axis=1).ravel().astype(np.int32),
            np.ones(2 * k),
        )
    h.run()
    return np.asarray(h.getSolution().col_value)


def _separate(
    P: np.ndarray,
    E: np.ndarray,
    x: np.ndarray,
    adj: list[set[int]],
    families: tuple[str, ...] = ("clique", "odd-cycle", "convex-polygon"),
    max_cuts: int = 200,
) -> list[tuple[str, list[int]]]:
    """Violated clique, odd-cycle and convex polygon cuts, searched in floats.

    Returns ``(family, support)`` pairs, most violated first; :func:`cut_row` turns them
    into rows (columns for cliques and cycles, the polygon's points for ``"polygon-face"``).
    """
    frac = [j for j in range(x.size) if _TOL < x[j] < 1 - _TOL]
    fs = set(frac)
    cuts: list[tuple[float, str, list[int]]] = []
    # cliques: triangles and 4-cliques among fractional nodes
    for a in frac if "clique" in families else []:
        na = [b for b in adj[a] if b in fs and b > a]
        for b, cc in itertools.combinations(na, 2):
            if cc in adj[b]:
                viol = x[a] + x[b] + x[cc] - 1
                K = [a, b, cc]
                for d in adj[a] & adj[b] & adj[cc]:
                    if d in fs and d > cc:
                        K = [a, b, cc, d]
                        viol = x[K].sum() - 1
                        break
                if viol > 1e-6:
                    cuts.append((viol, "clique", K))
    # odd cycles (GLS): node u on side 0/1 of the double cover
    for s in frac if "odd-cycle" in families else []:
        dist: dict[tuple[int, int], float] = {(s, 0): 0.0}
        prev: dict[tuple[int, int], tuple[int, int]] = {}
        pq = [(0.0, s, 0)]
        while pq:
            dd, uu, side = heapq.heappop(pq)
            if dd > dist.get((uu, side), np.inf) or dd >= 1 - 1e-6:
                continue
            if uu == s and side == 1:
                break
            for w in adj[uu]:
                if w not in fs:
                    continue
                wt = max(0.0, 1 - x[uu] - x[w])
                key = (w, 1 - side)
                nd = dd + wt
                if nd < dist.get(key, np.inf):
                    dist[key] = nd
                    prev[key] = (uu, side)
                    heapq.heappush(pq, (nd, w, 1 - side))
        end = (s, 1)
        if dist.get(end, np.inf) < 1 - 1e-6:
            cyc = []
            cur = end
            while cur != (s, 0):
                cyc.append(cur[0])
                cur = prev[cur]
            if len(set(cyc)) == len(cyc) and len(cyc) % 2 == 1 and len(cyc) >= 3:
                viol = float(x[cyc].sum()) - (len(cyc) - 1) / 2
                if viol > 1e-6:
                    cuts.append((viol, "odd-cycle", cyc))
    # convex polygon cuts on endpoints of fractional edges (small supports only)
    verts = sorted({int(v) for j in frac for v in E[j]})
    if len(verts) <= 14 and "convex-polygon" in families:
        index = {(int(a), int(b)): j for j, (a, b) in enumerate(E.tolist())}
        for k in (5, 6):
            for S in itertools.combinations(verts, k):
                ring = _convex_ring(P, list(S))
                if ring is None:
                    continue
                diag, rhs = cut_row("polygon-face", ring, E, index)
                if len(diag) > rhs:
                    viol = float(x[diag].sum()) - rhs
                    if viol > 1e-6:
                        cuts.append((viol, "polygon-face", ring))
    cuts.sort(key=lambda t: -t[0])
    return [(fam, sup) for _, fam, sup in cuts[:max_cuts]]


def _convex_ring(P: np.ndarray, S: list[int]) -> list[int] | None:
    """The points ``S`` in counter-clockwise convex position order, or ``None``."""
    pts = np.array(S)
    c = P[pts].astype(float).mean(axis=0)
    ang = np.arctan2(P[pts, 1] - c[1], P[pts, 0] - c[0])
    ring = pts[np.argsort(ang)]
    o = orient(P, ring, np.roll(ring, -1), np.roll(ring, -2))
    if not (o > 0).all():
        return None
    return [int(r) for r in ring]
