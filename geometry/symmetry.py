"""Symmetry groups of point configurations (nauty), and triangulations up to symmetry.

Affine symmetries
    The permutations ``π`` of the points induced by an affine map of ``R^d`` that maps
    ``A`` onto itself.  With ``v_i = (1, a_i)`` and ``Q = sum_i v_i v_i^T`` (invertible for a
    full-dimensional ``A``), a permutation is induced by a linear map permuting the ``v_i``
    iff it preserves the matrix ``W_ij = v_i^T Q^{-1} v_j`` (Bremner-Dutour Sikirić-Schürmann,
    *Polyhedral representation conversion up to symmetries*, 2009), and a linear map
    permuting vectors whose first coordinate is 1 fixes that coordinate, so it is affine.
    The group is computed by nauty (``pynauty``) as the automorphism group of the complete
    graph on the points with vertex colours ``W_ii`` and edge colours ``W_ij`` (each edge
    subdivided by a vertex of its colour); every generator is then re-checked exactly by
    solving for its affine map.
Order-type symmetries (plane only)
    Permutations preserving the chirotope up to one global sign: ``χ(π i, π j, π k) = ε
    χ(i, j, k)`` for all triples.  Computed by nauty on a digraph encoding the positively
    oriented triples as coloured arc gadgets; the orientation-reversing ones come from an
    isomorphism to the reversed encoding (nauty's canonical labelling).

Groups are stored as generating permutations (tuples ``p`` with ``p[i]`` the image of
point ``i``); orders are exact (Schreier-Sims in :mod:`sympy.combinatorics`).  Triangulation
classes are orbits under the generators (:func:`triangulation_classes`).

Examples
--------
>>> from geometry.named import by_name
>>> affine_symmetries(by_name("cube")).order
48
>>> affine_symmetries(by_name("mother")).order
6
>>> order_type_symmetries(by_name("mother")).order
6
>>> count_up_to_symmetry(by_name("cube"))
(6, 74, 48)
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from fractions import Fraction
from functools import cached_property, lru_cache

from geometry.configuration import PointConfiguration, Simplex
from geometry.errors import InvalidConfiguration
from geometry.linalg import solve_frac
from geometry.triangulation import Triangulation

__all__ = [
    "SymmetryGroup",
    "affine_symmetries",
    "apply",
    "count_up_to_symmetry",
    "order_type_symmetries",
    "triangulation_classes",
]

Perm = tuple[int, ...]


@dataclass(frozen=True)
class SymmetryGroup:
    """A permutation group of the points, by generators.

    Attributes
    ----------
    n : int
        Number of points.
    generators : tuple of Perm
        Generating permutations (``p[i]`` is the image of point ``i``); empty for the
        trivial group.
    kind : str
        ``"affine"`` or ``"order-type"``.
    """

    n: int
    generators: tuple[Perm, ...]
    kind: str

    @cached_property
    def order(self) -> int:
        """The exact group order (sympy's Schreier-Sims)."""
        if not self.generators:
            return 1
        from sympy.combinatorics import Permutation, PermutationGroup

        return int(PermutationGroup([Permutation(list(g)) for g in self.generators]).order())

    def stabilizer(self, point: int) -> SymmetryGroup:
        """The subgroup fixing ``point`` (generators by sympy's Schreier-Sims).

        Examples
        --------
        >>> from geometry.named import cube
        >>> affine_symmetries(cube(3)).stabilizer(0).order
        6
        """
        if not 0 <= point < self.n:
            raise InvalidConfiguration(f"{point!r} is not a point index in 0..{self.n - 1}")
        if not self.generators:
            return self
        from sympy.combinatorics import Permutation, PermutationGroup

        H = PermutationGroup([Permutation(list(g)) for g in self.generators]).stabilizer(point)
        gens = _restrict((tuple(int(x) for x in h.array_form) for h in H.generators), self.n)
        return SymmetryGroup(self.n, gens, self.kind)

    def elements(self, limit: int = 1_000_000) -> list[Perm]:
        """All elements (closure of the generators); refused above ``limit`` elements."""
        if self.order > limit:
            raise InvalidConfiguration(f"the group has {self.order} elements, more than {limit} to list")
        ident = tuple(range(self.n))
        seen = {ident}
        frontier = [ident]
        while frontier:
            new = []
            for p in frontier:
                for g in self.generators:
                    q = tuple(g[p[i]] for i in range(self.n))
                    if q not in seen:
                        seen.add(q)
                        new.append(q)
            frontier = new
        return sorted(seen)


# ---------------------------------------------------------------------- nauty helpers
def _nauty_automorphisms(
    n_vertices: int, adjacency: dict[int, list[int]], colours: list[set[int]], directed: bool
) -> list[Perm]:
    import pynauty

    g = pynauty.Graph(n_vertices, directed=directed, adjacency_dict=adjacency, vertex_coloring=colours)
    gens, _, _, _, _ = pynauty.autgrp(g)
    return [tuple(int(x) for x in p) for p in gens]


def _colour_classes(keys: Sequence[object]) -> list[set[int]]:
    """The partition of ``range(len(keys))`` by equal keys, in a canonical order."""
    groups: dict[object, set[int]] = {}
    for i, k in enumerate(keys):
        groups.setdefault(k, set()).add(i)
    return [groups[k] for k in sorted(groups, key=repr)]


def _restrict(perms: Iterable[Perm], n: int) -> tuple[Perm, ...]:
    out = {p[:n] for p in perms}
    out.discard(tuple(range(n)))
    return tuple(sorted(out))


# ---------------------------------------------------------------------- affine group
def _gram(A: PointConfiguration) -> list[list[Fraction]]:
    V = [[Fraction(1), *p] for p in A.points]
    m = A.d + 1
    Q = [[sum((v[a] * v[b] for v in V), Fraction(0)) for b in range(m)] for a in range(m)]
    # Q^{-1} v_j for every j, by solving Q x = v_j
    X = []
    for v in V:
        x = solve_frac(Q, v)
        assert x is not None
        X.append(x)
    return [[sum((V[i][a] * X[j][a] for a in range(m)), Fraction(0)) for j in range(A.n)] for i in range(A.n)]


def is_affine_symmetry(A: PointConfiguration, p: Perm) -> bool:
    """Whether the permutation ``p`` is induced by an affine map (exact check).

    The map is solved on ``d+1`` affinely independent points and checked on all.
    """
    if sorted(p) != list(range(A.n)):
        return False
    base: list[int] = []
    for i in range(A.n):
        if len(base) < A.d + 1 and A.is_independent((*base, i)):
            base.append(i)
    # affine map x -> M x + t from the base: for each output coordinate c, solve
    # [a_b, 1] . (M_c, t_c) = image_b[c]
    rows = [[*A.points[b], Fraction(1)] for b in base]
    coef = []
    for c in range(A.d):
        sol = solve_frac(rows, [A.points[p[b]][c] for b in base])
        if sol is None:
            return False
        coef.append(sol)
    for i in range(A.n):
        x = [*A.points[i], Fraction(1)]
        img = tuple(sum((a * b for a, b in zip(coef[c], x, strict=True)), Fraction(0)) for c in range(A.d))
        if img != A.points[p[i]]:
            return False
    return True


@lru_cache(maxsize=32)
def affine_symmetries(A: PointConfiguration) -> SymmetryGroup:
    """The group of affine maps permuting the points of a full-dimensional ``A``.

    Raises
    ------
    InvalidConfiguration
        If ``A`` is not full-dimensional (``Q`` would be singular).
    """
    A.require_full_dimension("the affine symmetry group")
    n = A.n
    W = _gram(A)
    keys: list[object] = [("point", W[i][i]) for i in range(n)]
    adjacency: dict[int, list[int]] = {i: [] for i in range(n)}
    k = n
    for i in range(n):
        for j in range(i + 1, n):
            keys.append(("edge", W[i][j]))
            adjacency[k] = [i, j]
            k += 1
    gens = _restrict(_nauty_automorphisms(k, adjacency, _colour_classes(keys), False), n)
    for p in gens:
        if not is_affine_symmetry(A, p):  # pragma: no cover - the theorem says it cannot happen
            raise ArithmeticError(f"nauty generator {p} is not an affine symmetry")
    return SymmetryGroup(n, gens, "affine")


# ---------------------------------------------------------------------- order type (plane)
def _triple_graph(
    chi: dict[tuple[int, int, int], int], n: int, reverse: bool
) -> tuple[int, dict[int, list[int]], list[set[int]]]:
    """An undirected coloured graph whose automorphisms preserve the oriented triples.

    A positively oriented triple ``(i, j, k)`` becomes a triple vertex and three arcs
    ``i -> j -> k -> i``, each arc a path ``x - tail - head - y`` whose tail vertex is joined
    to the triple vertex; a collinear triple is a vertex joined to its three points.  With
    ``reverse`` the arcs run the other way round (the reversed order type).
    """
    adjacency: dict[int, list[int]] = {}
    keys: list[object] = ["point"] * n
    k = n

    def edge(a: int, b: int) -> None:
        adjacency.setdefault(min(a, b), []).append(max(a, b))

    for (i, j, l), c in sorted(chi.items()):
        t = k
        k += 1
        if c == 0:
            keys.append("collinear")
            for x in (i, j, l):
                edge(t, x)
            continue
        keys.append("triple")
        cyc = (i, j, l) if (c > 0) != reverse else (i, l, j)
        for a, b in ((cyc[0], cyc[1]), (cyc[1], cyc[2]), (cyc[2], cyc[0])):
            tail, head = k, k + 1
            keys.extend(["tail", "head"])
            k += 2
            edge(a, tail)
            edge(tail, head)
            edge(head, b)
            edge(t, tail)
    return k, adjacency, _colour_classes(keys)


def _chirotope(A: PointConfiguration) -> dict[tuple[int, int, int], int]:
    from itertools import combinations

    return {t: A.orientation(t) for t in combinations(range(A.n), 3)}


def _preserves(chi: dict[tuple[int, int, int], int], p: Perm) -> int:
    """``+1``/``-1`` if ``p`` preserves / reverses the chirotope, else 0."""
    eps = 0
    for (i, j, l), c in chi.items():
        a, b, e = p[i], p[j], p[l]
        key = tuple(sorted((a, b, e)))
        # sign of the permutation sorting (a, b, e)
        inv = (a > b) + (a > e) + (b > e)
        img = chi[key] * (-1 if inv % 2 else 1)  # type: ignore[index]
        if c == 0 or img == 0:
            if c != img:
                return 0
            continue
        s = 1 if img == c else -1
        if eps == 0:
            eps = s
        elif s != eps:
            return 0
    return eps or 1


@lru_cache(maxsize=32)
def order_type_symmetries(A: PointConfiguration) -> SymmetryGroup:
    """The permutations preserving the order type of a planar ``A`` (chirotope up to sign).

    Raises
    ------
    InvalidConfiguration
        If ``A`` is not planar.
    """
    if A.d != 2:
        raise InvalidConfiguration(f"order-type symmetries are computed in the plane only, not R^{A.d}")
    import pynauty

    n = A.n
    chi = _chirotope(A)
    k, adj, col = _triple_graph(chi, n, False)
    perms = _nauty_automorphisms(k, adj, col, False)
    g1 = pynauty.Graph(k, directed=False, adjacency_dict=adj, vertex_coloring=col)
    k2, adj2, col2 = _triple_graph(chi, n, True)
    g2 = pynauty.Graph(k2, directed=False, adjacency_dict=adj2, vertex_coloring=col2)
    if pynauty.certificate(g1) == pynauty.certificate(g2):
        lab1, lab2 = pynauty.canon_label(g1), pynauty.canon_label(g2)
        pos1 = {v: i for i, v in enumerate(lab1)}
        perms.append(tuple(int(lab2[pos1[v]]) for v in range(k)))
    gens = _restrict(perms, n)
    for p in gens:
        if _preserves(chi, p) == 0:  # pragma: no cover - nauty is exact
            raise ArithmeticError(f"nauty generator {p} does not preserve the order type")
    return SymmetryGroup(n, gens, "order-type")


# ---------------------------------------------------------------------- triangulations up to symmetry
def apply(p: Perm, simplices: Iterable[Simplex]) -> frozenset[Simplex]:
    """The image of a set of simplices under the point permutation ``p``."""
    return frozenset(tuple(sorted(p[v] for v in s)) for s in simplices)


def triangulation_classes(
    tris: Iterable[Triangulation], group: SymmetryGroup
) -> list[tuple[Triangulation, int]]:
    """The orbits of ``tris`` under ``group``: ``(representative, orbit size)`` per class.

    The representative is the first triangulation of its orbit met in ``tris``; orbits are
    closed under the generators (breadth first), so only members of ``tris`` are visited
    when ``tris`` is closed under the group (e.g. all, all fine or all regular ones).
    """
    seen: set[frozenset[Simplex]] = set()
    out: list[tuple[Triangulation, int]] = []
    for T in tris:
        if T.simplices in seen:
            continue
        orbit = {T.simplices}
        frontier = [T.simplices]
        while frontier:
            new = []
            for S in frontier:
                for g in group.generators:
                    img = apply(g, S)
                    if img not in orbit:
                        orbit.add(img)
                        new.append(img)
            frontier = new
        seen |= orbit
        out.append((T, len(orbit)))
    return out


def count_up_to_symmetry(
    A: PointConfiguration, fine: bool = False, group: SymmetryGroup | None = None
) -> tuple[int, int, int]:
    """``(classes, total, group order)`` of the (fine) triangulations of ``A``.

    Under the full affine symmetry group unless ``group`` is given.
    """
    from geometry.enumeration import triangulations

    G = affine_symmetries(A) if group is None else group
    classes = triangulation_classes(triangulations(A, fine=fine), G)
    return len(classes), sum(size for _, size in classes), G.order
