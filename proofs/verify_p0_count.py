"""An independent count of the vertices of P0 (TI §2.1) by labellings: the completeness half
of the every-vertex check of :mod:`proofs.verify_p0_vertices`.

P0 is ``0 <= x <= 1``, ``x_s + x_t <= 1`` on the improper pairs ``E``, ``w.x = V`` with
``w > 0``.  **Lemma** (the structural lemma of :mod:`polytopes.stable_section`, proved here
again).  Let ``x`` be a vertex and ``T`` its tight pair rows.  On a connected component of
``(N, T)`` the values alternate ``c, 1 - c``.  It is *fixed* by the tight rows without the
volume row iff it has a node at 0 or 1 (then all its values are 0 or 1) or an odd cycle
(then ``c = 1/2``); otherwise it is *free*: moving ``c`` keeps every row of the component
tight, a one-dimensional direction.  The tight rows have rank ``n`` iff at most one
component is free and, if one is, the volume row is not constant along it (its two sides
have different weights).  Hence every value of a vertex lies in ``{0, 1, 1/2, a, 1 - a}``
with ``0 < a < 1/2``, and labelling each coordinate ``0, 1, H (= 1/2), A (= a), B
(= 1 - a)`` is a bijection between the vertices and the labellings with

* feasibility on every pair ``st``: labels ``1`` meet only ``0``; ``B`` only ``0``, ``A``;
  ``H`` only ``0``, ``H``, ``A``; ``A`` anything but ``1``;
* the free components: the components of ``A u B`` under the tight ``A-B`` edges
  (an ``A`` or ``B`` node alone is one) and the bipartite components of ``H`` under the
  tight ``H-H`` edges (a free component sitting at ``c = 1/2``).  At most one of them;
* the volume: with no ``A u B``: ``2 w(O) + w(H) = 2 V`` (``O`` the 1-labels) and a
  bipartite ``H`` component, if any, has sides of different weights; with one
  ``A u B`` component: ``w(A) != w(B)`` and ``a = (2V - 2w(O) - w(H) - 2w(B)) /
  (2 (w(A) - w(B)))`` lies strictly between 0 and 1/2.

(Two labellings give two points, since the labels are read off the values.)

:func:`count_vertices` enumerates these labellings by a depth-first search over the
coordinates (weights in decreasing order), its own code: the five labels per coordinate,
the pair feasibility against the labelled neighbours, the volume window (the 1s, the
halves and more than half of each ``B`` must fit under ``V``; everything still open at
weight 1 must reach it) and, once ``A u B`` has two nodes, a neighbour of the other label
(labelled or still open) for each of them, as the only pruning; the component conditions
at the leaves.  It
shares with :mod:`polytopes.stable_section` the lemma, not the algorithm (that one
enumerates stable sets, splits them into 1s and Bs and searches weight windows).  If the
count equals the number of distinct vertices that :mod:`proofs.verify_p0_vertices` has
checked, the list is complete.

>>> count_vertices(2, [(0, 1)], [1, 1], 1)  # x_0 + x_1 <= 1, x_0 + x_1 = 1: a segment
(2, 2)
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numba import njit

__all__ = ["count_vertices"]


@njit(cache=True)
def _low_index(mask):  # type: ignore[no-untyped-def]  # pragma: no cover - compiled
    j = 0
    while not (mask >> j) & 1:
        j += 1
    return j


@njit(cache=True)
def _leaf(O, H, A, B, wO, wH, wA, wB, V2, adj, W):  # type: ignore[no-untyped-def]  # pragma: no cover - compiled
    """1 when the complete labelling is a vertex, else 0 (the conditions of the module
    docstring)."""
    n = len(W)
    # free components among A u B (tight edges A-B only)
    free = 0
    rest = A | B
    while rest:
        if free:
            return 0
        comp = rest & -rest
        frontier = comp
        while frontier:
            nb = 0
            f = frontier
            while f:
                low = f & -f
                v = _low_index(low)
                nb |= adj[v] & (B if (A >> v) & 1 else A)
                f ^= low
            frontier = nb & ~comp
            comp |= nb
        rest &= ~comp
        free += 1
    # components of H under H-H edges: bipartite ones are free
    side = np.zeros(2, np.int64)
    rest = H
    unequal = False
    colour = np.zeros(n, np.int8)
    while rest:
        start = _low_index(rest)
        comp = np.int64(1) << start
        colour[start] = 0
        stack = [start]
        bip = True
        side[0] = W[start]
        side[1] = 0
        while stack:
            v = stack.pop()
            nb = adj[v] & H
            while nb:
                low = nb & -nb
                u = _low_index(low)
                nb ^= low
                if not (comp >> u) & 1:
                    comp |= low
                    colour[u] = 1 - colour[v]
                    side[colour[u]] += W[u]
                    stack.append(u)
                elif colour[u] == colour[v]:
                    bip = False
        rest &= ~comp
        if bip:
            free += 1
            if free > 1:
                return 0
            unequal = side[0] != side[1]
    if A | B:
        if wA == wB:
            return 0
        R = V2 - 2 * wO - wH - 2 * wB  # a * 2 (wA - wB) = R
        den = 2 * (wA - wB)
        if den > 0:
            return 1 if 0 < R < wA - wB else 0
        return 1 if wA - wB < R < 0 else 0
    if 2 * wO + wH != V2:
        return 0
    if free == 1 and not unequal:
        return 0
    return 1


@njit(cache=True)
def _count(adj, W, V2):  # type: ignore[no-untyped-def]  # pragma: no cover - compiled
    n = len(W)
    suffix = np.zeros(n + 1, np.int64)
    for k in range(n - 1, -1, -1):
        suffix[k] = suffix[k + 1] + W[k]
    lab = np.full(n + 1, -1, np.int64)
    M = np.zeros((n + 1, 4), np.int64)  # masks O, H, A, B at each depth
    S = np.zeros((n + 1, 4), np.int64)  # their weights
    total = 0
    integral = 0
    full = (np.int64(1) << n) - 1
    depth = 0
    while depth >= 0:
        lab[depth] += 1
        if lab[depth] == 5:
            lab[depth] = -1
            depth -= 1
            continue
        v = depth
        O, H, A, B = M[depth, 0], M[depth, 1], M[depth, 2], M[depth, 3]
        wO, wH, wA, wB = S[depth, 0], S[depth, 1], S[depth, 2], S[depth, 3]
        L = lab[depth]
        nb = adj[v]
        bit = np.int64(1) << v
        if L == 1:  # x_v = 1
            if nb & (O | H | A | B):
                continue
            O |= bit
            wO += W[v]
        elif L == 2:  # 1/2
            if nb & (O | B):
                continue
            H |= bit
            wH += W[v]
        elif L == 3:  # a
            if nb & O:
                continue
            A |= bit
            wA += W[v]
        elif L == 4:  # 1 - a
            if nb & (O | H | B):
                continue
            B |= bit
            wB += W[v]
        # the volume window in doubled units: 1 -> 2w, H -> w, B -> (w, 2w), A -> (0, w)
        if 2 * wO + wH + wB > V2:
            continue
        if 2 * wO + wH + wA + 2 * wB + 2 * suffix[depth + 1] < V2:
            continue
        # A u B must end as one component under the A-B edges: with two or more of them,
        # each needs a neighbour of the other label, already there or still unlabelled
        AB = A | B
        if AB & (AB - 1):
            open_ = full & ~((bit << 1) - 1)
            f = AB
            stranded = False
            while f:
                low = f & -f
                u = _low_index(low)
                f ^= low
                if not adj[u] & ((B if (A >> u) & 1 else A) | open_):
                    stranded = True
                    break
            if stranded:
                continue
        if depth + 1 == n:
            got = _leaf(O, H, A, B, wO, wH, wA, wB, V2, adj, W)
            total += got
            if got and not (H | A | B):
                integral += 1
            continue
        M[depth + 1, 0], M[depth + 1, 1], M[depth + 1, 2], M[depth + 1, 3] = O, H, A, B
        S[depth + 1, 0], S[depth + 1, 1], S[depth + 1, 2], S[depth + 1, 3] = wO, wH, wA, wB
        lab[depth + 1] = -1
        depth += 1
    return total, integral


def count_vertices(
    n: int, edges: Sequence[tuple[int, int]], weights: Sequence[int], volume: int
) -> tuple[int, int]:
    """``(vertices, integral vertices)`` of ``{0 <= x <= 1, x_s + x_t <= 1 (st in edges),
    weights.x = volume}`` with positive integer ``weights``, by the labelling search of the
    module docstring (at most 62 coordinates)."""
    if n > 62:
        raise ValueError("the labelling search handles at most 62 coordinates")
    if any(w <= 0 for w in weights):
        raise ValueError("the labelling search needs positive weights")
    order = sorted(range(n), key=lambda j: -weights[j])  # heavy coordinates first
    where = {j: k for k, j in enumerate(order)}
    adj = np.zeros(n, dtype=np.int64)
    for s, t in edges:
        a, b = where[s], where[t]
        adj[a] |= np.int64(1) << b
        adj[b] |= np.int64(1) << a
    W = np.array([weights[j] for j in order], dtype=np.int64)
    total, integral = _count(adj, W, np.int64(2 * volume))
    return int(total), int(integral)
