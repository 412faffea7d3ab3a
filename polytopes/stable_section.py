"""Vertices of a section of the fractional stable-set polytope, combinatorially and exactly.

The polytope :math:`P_0` of Tajima-Imai (TI §2.1, formula (1)) is a *pair system*

.. math::

    P = \\{x \\in \\mathbb{R}^n : 0 \\le x \\le 1,\\; x_s + x_t \\le 1 \\ (st \\in E),\\;
    w \\cdot x = V\\}

for the improper-intersection graph :math:`G = (N, E)` of the d-simplices, positive
normalized volumes :math:`w` and the volume :math:`V` of the configuration: the hyperplane
section ``w.x = V`` of the fractional stable-set polytope :math:`Q = \\mathrm{FSTAB}(G)`.
Its vertices are the vertices of :math:`Q` on the hyperplane and the points where the
hyperplane crosses an edge of :math:`Q`, and both have a combinatorial description, so
:func:`section_vertices` lists them without any double description.  P0 of
``pentagon-center`` has 10,359,233 vertices: Normaliz does not finish it in 10 minutes (its
intermediate cone passes a million hyperplanes) and lrs lists ~18,000 vertices a minute,
see docs/performance.md.

Which points are vertices
    Let ``x`` be a point of ``P``, ``T`` the tight pair rows (``x_s + x_t = 1``).  On a
    connected component of ``(N, T)`` the values alternate ``c, 1 - c``; the component is
    *fixed* (``c`` determined by the tight rows without the volume row) when it has an
    odd cycle (``c = 1/2``) or a node at 0 or 1, and *free* otherwise.  ``x`` is a vertex
    iff the tight rows have rank ``n``, i.e. iff at most one component is free and, if one
    is, the volume row is not constant along it (the weights of its two sides differ).
    Hence every vertex takes values in ``{0, 1/2, 1, a, 1 - a}`` for one ``a``, and with
    labels ``0, 1, H (= 1/2), A (= a < 1/2), B (= 1 - a > 1/2)`` feasibility says: the
    nodes labelled 1 or B form a stable set ``U``, 1-nodes have only 0-neighbours,
    B-nodes only 0- and A-neighbours, H-nodes only 0-, H- and A-neighbours.  So

    * **half-integral vertices**: a stable set ``O`` (the 1s), a set ``H`` outside the
      closed neighbourhood of ``O`` whose induced components are all non-bipartite, or
      all but one bipartite component with sides of different weight, and
      ``w(O) + w(H)/2 = V``;
    * **fractional vertices**: moreover a free component ``A u B`` (``B`` stable,
      ``U = O u B`` stable, ``A`` a subset of ``N(B) \\ N(O)``, connected through its
      A-B edges, or one A-node alone), ``H`` outside the closed neighbourhood of ``U``
      with only non-bipartite components, and ``a`` fixed by the volume row: with
      ``M = V - w(O) - w(H)/2`` the total ``w(B) + a (w(A) - w(B))`` runs from ``w(B)``
      (``a = 0``) to ``(w(A) + w(B))/2`` (``a = 1/2``), so a vertex exists iff ``M``
      lies strictly between the two.

    Because ``w > 0``, the bound ``w(O) + w(H)/2 + w(B)/2 < V`` prunes the search; the
    A-sets are found by a weight-window subset search.  Each labelling gives a
    different point, so no vertex is found twice.

Checks
    :func:`check_vertices` re-verifies any list of points independently of how it was
    found: every point satisfies every row exactly and its tight rows have rank ``n``
    (rank modulo the prime :math:`2^{61} - 1` via python-flint, which bounds the rational
    rank from below; an exact rational rank is the fallback).  Completeness is tested
    against plain cddlib on smaller pair systems (``tests/test_stable_section.py``).  For
    P0 of a configuration, :func:`vertex_arrays` hands every vertex to the independent
    checker :mod:`proofs.verify_p0_vertices`, which rebuilds P0 from the points and, with
    ``complete=True``, re-counts the vertices by its own labelling search.

Examples
--------
>>> from geometry.configuration import PointConfiguration
>>> from polytopes.builders import P0
>>> P = P0(PointConfiguration([[0, 0], [2, 0], [2, 2], [0, 2], [1, 1]]))
>>> S = pair_system(P)
>>> len(S.edges), S.volume
(20, Fraction(8, 1))
>>> sorted(section_vertices(S)) == sorted(P.vertices)
True
"""

from __future__ import annotations

import math
from array import array
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import TYPE_CHECKING, Any

from geometry.errors import InvalidConfiguration

if TYPE_CHECKING:
    from polytopes.constraint import Constraint
    from polytopes.polytope import Polytope

__all__ = [
    "PairSystem",
    "check_vertices",
    "count_vertices",
    "orbit_counts",
    "pair_system",
    "section_vertices",
    "vertex_arrays",
]

Vector = tuple[Fraction, ...]
_HALF = Fraction(1, 2)
_PRIME = 2**61 - 1


@dataclass(frozen=True)
class PairSystem:
    """``0 <= x <= 1``, ``x_s + x_t <= 1`` on ``edges``, ``weights . x = volume``."""

    n: int
    edges: tuple[tuple[int, int], ...]
    weights: tuple[Fraction, ...]
    volume: Fraction


def pair_system(P: Polytope) -> PairSystem | None:
    """The :class:`PairSystem` that ``P``'s H-rows spell, or None when they are not one.

    Recognized rows (up to positive scaling): ``-x_s <= 0`` and ``x_s <= 1`` for every
    coordinate, ``x_s + x_t <= 1``, and exactly one equation with positive coefficients.
    Every TI ``P0`` (fine or not) is one.
    """
    if P.given != "H":
        return None
    n = P.ambient_dimension
    lower, upper = set(), set()
    edges: set[tuple[int, int]] = set()
    eq: Constraint | None = None
    for c in P.constraints:
        if c.equality:
            if eq is not None:
                return None
            eq = c
            continue
        nz = c._sparse
        if len(nz) == 1:
            (i, a), b = nz[0], c.rhs
            if a < 0 and b == 0:
                lower.add(i)
            elif a > 0 and b == a:
                upper.add(i)
            elif (a > 0 and b > a) or (a < 0 and b > 0):
                continue  # implied by the bounds (x_s <= b/a with b/a > 1, x_s >= b/a < 0)
            else:
                return None
        elif len(nz) == 2 and nz[0][1] == nz[1][1] == c.rhs and c.rhs > 0:
            edges.add((nz[0][0], nz[1][0]))
        else:
            return None
    if eq is None or len(lower) != n or len(upper) != n:
        return None
    w = [Fraction(0)] * n
    for i, a in eq._sparse:
        w[i] = a
    if eq.rhs <= 0:
        if eq.rhs < 0:
            w, rhs = [-x for x in w], -eq.rhs
        else:
            return None
    else:
        rhs = eq.rhs
    if any(x <= 0 for x in w):
        return None
    return PairSystem(n, tuple(sorted(edges)), tuple(w), Fraction(rhs))


# ------------------------------------------------------------------------- enumeration
def _bits(mask: int) -> Iterator[int]:
    while mask:
        low = mask & -mask
        yield low.bit_length() - 1
        mask ^= low


class _Search:
    """Bitmask search; weights scaled to integers ``W`` with ``2 V`` as ``V2``."""

    def __init__(self, S: PairSystem, perm: Sequence[int] | None = None) -> None:
        self.n = S.n
        lcm = math.lcm(*(x.denominator for x in (*S.weights, S.volume)))
        self.W = [int(x * lcm) for x in S.weights]
        self.V2 = int(2 * S.volume * lcm)
        self.adj = [0] * S.n
        for s, t in S.edges:
            self.adj[s] |= 1 << t
            self.adj[t] |= 1 << s
        self.full = (1 << S.n) - 1
        self._kind: dict[int, int] = {}
        # with a symmetry ``perm`` only the labellings it fixes are searched (Burnside):
        # every set is a union of its cycles, free single nodes are its fixed points
        self.cycles: list[int] = []
        seen = 0
        for i in range(S.n):
            if not seen >> i & 1:
                c, j = 0, i
                while not c >> j & 1:
                    c |= 1 << j
                    j = perm[j] if perm is not None else j
                seen |= c
                self.cycles.append(c)
        self.fixed = sum(c for c in self.cycles if c & (c - 1) == 0)
        self.count_only = False
        self.labels = False  # yield (O, H, A, B, num(a), den(a)) instead of the point
        self.shard, self.shards = 0, 1

    def weight(self, mask: int) -> int:
        return sum(self.W[i] for i in _bits(mask))

    def nbhd(self, mask: int) -> int:
        out = 0
        for i in _bits(mask):
            out |= self.adj[i]
        return out

    # --- H: subsets of R by components ------------------------------------------------
    def kind(self, H: int) -> int:
        """0: every component of G[H] is non-bipartite; 1: exactly one is bipartite and its
        sides have different weights; 2: anything else (never part of a vertex).  Memoized."""
        got = self._kind.get(H)
        if got is not None:
            return got
        n_bip, unequal = 0, 0
        rest = H
        while rest:
            start = rest & -rest
            colour = {start.bit_length() - 1: 0}
            stack = [start.bit_length() - 1]
            comp = start
            bip = True
            while stack:
                v = stack.pop()
                for u in _bits(self.adj[v] & H):
                    if u not in colour:
                        colour[u] = 1 - colour[v]
                        comp |= 1 << u
                        stack.append(u)
                    elif colour[u] == colour[v]:
                        bip = False
            rest &= ~comp
            if bip:
                n_bip += 1
                side = [0, 0]
                for v, c in colour.items():
                    side[c] += self.W[v]
                unequal = int(side[0] != side[1])
        got = 0 if n_bip == 0 else 1 if n_bip == 1 and unequal else 2
        self._kind[H] = got
        return got

    # --- stable sets ------------------------------------------------------------------
    def stable_sets(self, bound2: int) -> Iterator[tuple[int, int]]:
        """Stable sets ``U`` (with ``w(U)``) of weight ``<= bound2 / 1`` (doubled units)."""
        order = sorted(self.cycles, key=lambda c: -self.weight(c))
        cw = [self.weight(c) for c in order]
        cn = [self.nbhd(c) for c in order]

        def rec(k: int, U: int, wU: int, banned: int) -> Iterator[tuple[int, int]]:
            if k == len(order):
                yield U, wU
                return
            c = order[k]
            if not banned & c and not cn[k] & c and wU + cw[k] <= bound2:
                yield from rec(k + 1, U | c, wU + cw[k], banned | cn[k])
            yield from rec(k + 1, U, wU, banned)

        yield from rec(0, 0, 0, 0)

    def windows(self, D: int, lo: int, hi: int | None) -> Iterator[tuple[int, int]]:
        """Subsets ``A`` of ``D`` with ``lo < w(A)`` and (``hi`` None or) ``w(A) < hi``."""
        units = sorted(((self.weight(c), c) for c in self.cycles if c & D == c), reverse=True)
        suffix = [0] * (len(units) + 1)
        for k in range(len(units) - 1, -1, -1):
            suffix[k] = suffix[k + 1] + units[k][0]

        def rec(k: int, A: int, wA: int) -> Iterator[tuple[int, int]]:
            if wA + suffix[k] <= lo or (hi is not None and wA >= hi):
                return
            if k == len(units):
                yield A, wA
                return
            wc, c = units[k]
            yield from rec(k + 1, A | c, wA + wc)
            yield from rec(k + 1, A, wA)

        yield from rec(0, 0, 0)

    def connected(self, A: int, B: int) -> bool:
        """Whether the A-B edges connect ``A u B`` (every A-node has a B-neighbour)."""
        start = B & -B
        seen_b, seen_a = start, 0
        frontier = start
        while frontier:
            new_a = self.nbhd(frontier) & A & ~seen_a
            seen_a |= new_a
            new_b = self.nbhd(new_a) & B & ~seen_b if new_a else 0
            seen_b |= new_b
            frontier = new_b
        return seen_a == A and seen_b == B

    def point(self, O: int, H: int, A: int, B: int, a: Fraction) -> Any:
        if self.count_only:
            return None if A | B | H else ()  # () marks an integral vertex
        if self.labels:
            return O, H, A, B, a.numerator, a.denominator
        one, zero, b = Fraction(1), Fraction(0), 1 - a
        return tuple(
            one if O >> i & 1 else _HALF if H >> i & 1 else a if A >> i & 1 else b if B >> i & 1 else zero
            for i in range(self.n)
        )

    def run(self) -> Iterator[Any]:
        V2 = self.V2
        for k, (U, wU) in enumerate(self.stable_sets(V2)):
            if k % self.shards != self.shard:
                continue
            R = self.full & ~(U | self.nbhd(U))
            members = [c for c in self.cycles if c & U]
            for code in range(1 << len(members)):  # every split of U into 1-nodes O and B-nodes
                B = sum(members[j] for j in range(len(members)) if code >> j & 1)
                wB = sum(self.W[i] for i in _bits(B))
                O, wO = U & ~B, wU - wB
                if 2 * wO + wB > V2 or (B and 2 * wO + wB == V2):
                    continue
                if B:
                    yield from self._with_b(O, wO, B, wB, R)
                else:
                    yield from self._no_b(O, wO, R)

    def _with_b(self, O: int, wO: int, B: int, wB: int, R: int) -> Iterator[Any]:
        """Vertices whose free component has B-nodes ``B`` (and 1-nodes ``O``)."""
        D = self.nbhd(B) & ~self.nbhd(O)
        wD = self.weight(D)
        top = self.V2 - 2 * wO  # M2 = top - w(H), twice the volume left for A u B
        # w(B) < M2 < w(B) + max(w(D), w(B)): the window of w(H)
        single = B & (B - 1) == 0
        for H, wH in self.windows(R, top - wB - max(wD, wB), top - wB):
            if self.kind(H):
                continue
            M2 = top - wH
            if 2 * wB < M2:  # a = 0 end below M: w(A) > M2 - w(B)
                found = self.windows(D, M2 - wB, None)
            elif 2 * wB > M2:
                found = self.windows(D, -1, M2 - wB)
            else:
                continue
            for A, wA in found:
                if not single and not self.connected(A, B):
                    continue
                yield self.point(O, H, A, B, Fraction(M2 - 2 * wB, 2 * (wA - wB)))

    def _no_b(self, O: int, wO: int, R: int) -> Iterator[Any]:
        """Half-integral vertices and those whose free component is one A-node."""
        top = self.V2 - 2 * wO
        wmax = max((self.W[i] for i in _bits(R)), default=0)
        for H, wH in self.windows(R, top - max(wmax, 1), top + 1):
            M2 = top - wH
            kind = self.kind(H)
            if M2 == 0:
                if kind < 2:
                    yield self.point(O, H, 0, 0, Fraction(0))
                continue
            if kind:
                continue
            for s in _bits(R & ~H & self.fixed):  # one free node at a = M/w(s) < 1/2
                if self.W[s] > M2:
                    yield self.point(O, H, 1 << s, 0, Fraction(M2, 2 * self.W[s]))


def section_vertices(S: PairSystem) -> list[Vector]:
    """All vertices of the pair system ``S``, exactly, in no particular order.

    Raises
    ------
    InvalidConfiguration
        When ``S`` has more than 62 coordinates (bitmask search) or non-positive weights.
    """
    if S.n > 62:
        raise InvalidConfiguration(f"the pair-system search handles at most 62 coordinates, got {S.n}")
    if any(w <= 0 for w in S.weights):
        raise InvalidConfiguration("the pair-system search needs positive weights")
    out = list(_Search(S).run())
    if len(set(out)) != len(out):  # cannot happen: each labelling is a different point
        raise AssertionError("the pair-system search found a vertex twice")
    return out


def _label_task(args: tuple[PairSystem, int, int]) -> tuple[bytes, ...]:
    S, shard, shards = args
    search = _Search(S)
    search.labels = True
    search.shard, search.shards = shard, shards
    cols = [array("q") for _ in range(6)]
    for t in search.run():
        for col, value in zip(cols, t, strict=True):
            col.append(value)
    return tuple(col.tobytes() for col in cols)


def vertex_arrays(S: PairSystem, workers: int = 1) -> tuple[Any, Any]:
    """All vertices of ``S`` as integer numpy arrays ``(X, D)``: vertex ``k`` is
    ``X[k] / D[k]`` (``X`` of shape ``(N, n)``, not reduced to lowest terms), in no
    particular order, computed in ``workers`` processes.

    The search yields labellings ``(O, H, A, B, a)`` (six integers a vertex, so
    10^7 vertices take about 0.5 GB); ``D = 2 den(a)`` and the entries of ``X`` are
    ``D, D/2, D a, D (1 - a), 0``.  ``X`` is int32 when its entries allow, else int64.
    This is the list that :mod:`proofs.verify_p0_vertices` checks independently.

    >>> S = PairSystem(2, ((0, 1),), (Fraction(1), Fraction(1)), Fraction(1))
    >>> X, D = vertex_arrays(S)
    >>> sorted(tuple(Fraction(int(x), int(d)) for x in r) for r, d in zip(X, D))
    [(Fraction(0, 1), Fraction(1, 1)), (Fraction(1, 1), Fraction(0, 1))]
    """
    import numpy as np

    if S.n > 62:
        raise InvalidConfiguration(f"the pair-system search handles at most 62 coordinates, got {S.n}")
    shards = max(1, 4 * workers) if workers > 1 else 1
    tasks = [(S, k, shards) for k in range(shards)]
    if workers > 1:
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(workers) as pool:
            parts = list(pool.map(_label_task, tasks))
    else:
        parts = [_label_task(t) for t in tasks]
    O, H, A, B, num, den = (
        np.concatenate([np.frombuffer(p[c], dtype=np.int64) for p in parts]) for c in range(6)
    )
    del parts
    D = 2 * den
    big = int(D.max(initial=2)) >= 2**31
    X = np.zeros((len(D), S.n), dtype=np.int64 if big else np.int32)
    for j in range(S.n):
        bit = np.int64(1 << j)
        X[:, j] = np.where(
            O & bit, D, np.where(H & bit, den, np.where(A & bit, 2 * num, np.where(B & bit, D - 2 * num, 0)))
        )
    return X, D


def count_vertices(
    S: PairSystem, perm: Sequence[int] | None = None, shard: int = 0, shards: int = 1
) -> tuple[int, int]:
    """``(vertices, integral vertices)`` of ``S`` fixed by the coordinate permutation
    ``perm`` (all of them when None), without building the points.  ``shard`` of
    ``shards`` counts only the stable sets ``U`` with that index modulo ``shards``, so
    independent processes can share the work; the shards' counts add up.

    ``perm`` must map the pair system onto itself (checked).
    """
    if perm is not None:
        edges = set(S.edges)
        for s_, t in S.edges:
            if tuple(sorted((perm[s_], perm[t]))) not in edges:
                raise InvalidConfiguration("the permutation does not preserve the pair rows")
        if any(S.weights[perm[i]] != S.weights[i] for i in range(S.n)):
            raise InvalidConfiguration("the permutation does not preserve the equation")
    search = _Search(S, perm)
    search.count_only = True
    search.shard, search.shards = shard, shards
    total = integral = 0
    for v in search.run():
        total += 1
        integral += v is not None
    return total, integral


def _count_task(args: tuple[PairSystem, tuple[int, ...] | None, int, int]) -> tuple[int, int]:
    return count_vertices(*args)


def orbit_counts(S: PairSystem, elements: Sequence[Sequence[int]], workers: int = 1) -> dict[str, int]:
    """Vertex and orbit counts of ``S`` under the group listed by ``elements`` (Burnside's
    lemma: orbits = average number of fixed vertices), with ``workers`` processes.

    Returns ``n_vertices, n_integral_vertices, n_orbits, n_integral_orbits,
    n_fractional_orbits``.  Raises AssertionError when a Burnside sum is not divisible by
    the group order (impossible for a group).
    """
    order = len(elements)
    ident = tuple(range(S.n))
    tasks: list[tuple[PairSystem, tuple[int, ...] | None, int, int]] = []
    shards = max(1, 4 * workers)
    tasks += [(S, None, k, shards) for k in range(shards)]
    tasks += [(S, tuple(g), 0, 1) for g in elements if tuple(g) != ident]
    if workers > 1:
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(workers) as pool:
            results = list(pool.map(_count_task, tasks))
    else:
        results = [_count_task(t) for t in tasks]
    total = sum(r[0] for r in results[:shards])
    integral = sum(r[1] for r in results[:shards])
    fix_all = total + sum(r[0] for r in results[shards:])
    fix_int = integral + sum(r[1] for r in results[shards:])
    if fix_all % order or fix_int % order:
        raise AssertionError("Burnside sums not divisible by the group order")
    return {
        "n_vertices": total,
        "n_integral_vertices": integral,
        "n_orbits": fix_all // order,
        "n_integral_orbits": fix_int // order,
        "n_fractional_orbits": (fix_all - fix_int) // order,
    }


# -------------------------------------------------------------------------------- checks
def _int_rows(constraints: Sequence[Constraint]) -> list[tuple[list[int], int, bool]]:
    rows = []
    for c in constraints:
        vals = [*c.coeffs, c.rhs]
        lcm = math.lcm(*(Fraction(x).denominator for x in vals))
        ints = [int(Fraction(x) * lcm) for x in vals]
        rows.append((ints[:-1], ints[-1], c.equality))
    return rows


def check_vertices(constraints: Sequence[Constraint], n: int, points: Sequence[Vector]) -> int:
    """Verify that every point satisfies every constraint and is a vertex (its tight rows
    have rank ``n``), exactly; returns the number of points checked.

    Raises
    ------
    AssertionError
        Naming the first point that is infeasible or not a vertex.
    """
    import flint

    rows = _int_rows(constraints)
    sparse = [([(i, a) for i, a in enumerate(r) if a], b, eq) for r, b, eq in rows]
    for k, v in enumerate(points):
        d = math.lcm(*(x.denominator for x in v))
        X = [int(x * d) for x in v]
        tight: list[list[int]] = []
        for (r, b, eq), (full, _, _) in zip(sparse, rows, strict=True):
            val = sum(a * X[i] for i, a in r)
            if val > b * d or (eq and val != b * d):
                raise AssertionError(f"point {k} violates a constraint")
            if val == b * d:
                tight.append(full)
        if len(tight) < n:
            raise AssertionError(f"point {k} has {len(tight)} < {n} tight rows: not a vertex")
        rank = flint.nmod_mat(len(tight), n, [x % _PRIME for row in tight for x in row], _PRIME).rank()
        if rank < n:  # modular rank can only be lower than the rational one: decide exactly
            rank = flint.fmpq_mat(len(tight), n, [x for row in tight for x in row]).rank()
            if rank < n:
                raise AssertionError(f"point {k} is not a vertex (tight rank {rank} < {n})")
    return len(points)
