r"""Symmetry groups of linear systems: coordinate permutations that map the rows onto themselves.

A permutation ``p`` of the coordinates (a tuple, ``p[i]`` the image of coordinate ``i``) acts
on a vector by moving entry ``i`` to position ``p[i]``: :math:`(p\cdot x)_{p(i)} = x_i`.  It
is a symmetry of an H-system when it maps the set of rows ``a.x <= b`` (each scaled to
coprime integers) onto itself; then ``a.(p x) = (p^{-1} a).x`` shows that the polyhedron is
mapped onto itself, so vertices go to vertices and facets to facets.  It is a symmetry of a
V-system when it maps the set of points (and the set of rays) onto itself.

The group is computed with nauty (through pynauty) on the standard coloured bipartite graph
of the system [BDS]_ §3: one vertex per column and one per row, rows coloured by their
right-hand side and kind, an edge ``row - column`` for each nonzero coefficient, coloured by
its value.  Edge colours are encoded with layers (the nauty user's guide, §14): the graph is
copied ``L = bitlength(#values)`` times, the copies of one vertex joined in a path, and an
edge of colour ``c`` is present in layer ``l`` when bit ``l`` of ``c`` is set.  The
automorphisms of this vertex-coloured graph restricted to the column vertices of layer 0 are
exactly the permutation symmetries of the system.  Every generator nauty returns is checked
exactly against the rows before it is accepted.  The group order comes from the
Schreier-Sims algorithm (:class:`sympy.combinatorics.PermutationGroup`).

Orbits are computed by closing under the generators (or, for small groups, by applying every
element); the canonical representative of an orbit is its lexicographic minimum.

P0 of Tajima-Imai has a volume row, so only the volume-preserving symmetries of the
configuration act on it; the group of its H-system contains exactly those (pentagon+center
with rational coordinates has none).

References
----------
.. [BDS] D. Bremner, M. Dutour Sikiric, A. Schuermann, Polyhedral representation conversion
   up to symmetries, CRM Proceedings 48 (2009), 45-71.
.. [nauty] B. D. McKay, A. Piperno, Practical graph isomorphism II, J. Symbolic Comput. 60
   (2014), 94-112; nauty and Traces user's guide, section 14 (edge colours by layers).

Examples
--------
>>> from polytopes import Constraint
>>> labels = ("x", "y")
>>> square = [Constraint.from_dict(labels, {v: 1}, 1) for v in labels]
>>> square += [Constraint.from_dict(labels, {v: 1}, 0, sense=">=") for v in labels]
>>> G = h_symmetry_group(square, 2)
>>> G.order, G.generators
(2, ((1, 0),))
>>> G.canonical((Fraction(1), Fraction(0))), sorted(G.orbit((Fraction(1), Fraction(0))))
((Fraction(0, 1), Fraction(1, 1)), [(Fraction(0, 1), Fraction(1, 1)), (Fraction(1, 1), Fraction(0, 1))])
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

from geometry.errors import InvalidConfiguration, SolverFailed
from polytopes.constraint import Constraint, Vector, _primitive

__all__ = [
    "ELEMENT_LIMIT",
    "Perm",
    "SymmetryGroup",
    "h_symmetry_group",
    "permutation_group_of_rows",
    "v_symmetry_group",
]

#: A coordinate permutation: ``p[i]`` is the image of coordinate ``i``.
Perm = tuple[int, ...]

#: Groups up to this order are listed element by element (orbits by applying every element).
ELEMENT_LIMIT = 20_000


def _compose(p: Perm, q: Perm) -> Perm:
    """``p after q``: ``i -> p[q[i]]``."""
    return tuple(p[j] for j in q)


def _inverse(p: Perm) -> Perm:
    inv = [0] * len(p)
    for i, j in enumerate(p):
        inv[j] = i
    return tuple(inv)


@dataclass(frozen=True)
class SymmetryGroup:
    """A group of coordinate permutations given by generators (see the module docstring).

    ``order`` is computed by Schreier-Sims; ``elements()`` lists the group when its order is
    at most :data:`ELEMENT_LIMIT`.
    """

    degree: int
    generators: tuple[Perm, ...]
    _inverses: tuple[Perm, ...] = field(default=(), init=False, repr=False, compare=False)
    _cache: dict[str, Any] = field(default_factory=dict, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        for g in self.generators:
            if sorted(g) != list(range(self.degree)):
                raise InvalidConfiguration(f"{g!r} is not a permutation of {self.degree} coordinates")
        object.__setattr__(self, "_inverses", tuple(_inverse(g) for g in self.generators))

    @classmethod
    def trivial(cls, degree: int) -> SymmetryGroup:
        """The group with only the identity."""
        return cls(degree, ())

    @property
    def order(self) -> int:
        """The number of elements (Schreier-Sims, exact)."""
        got = self._cache.get("order")
        if got is None:
            if self._close(ELEMENT_LIMIT):
                got = len(self._cache["elements"])
            else:
                from sympy.combinatorics import Permutation, PermutationGroup

                got = int(PermutationGroup([Permutation(list(g)) for g in self.generators]).order())
            self._cache["order"] = got
        return int(got)

    def _close(self, limit: int) -> bool:
        """List the elements by breadth-first closure if there are at most ``limit``."""
        if "elements" in self._cache:
            return True
        ident = tuple(range(self.degree))
        seen = {ident}
        out = [ident]
        for p in out:  # grows while iterating: breadth-first closure
            for g in self.generators:
                q = _compose(g, p)
                if q not in seen:
                    if len(out) >= limit:
                        return False
                    seen.add(q)
                    out.append(q)
        self._cache["elements"] = tuple(out)
        self._cache["element_inverses"] = tuple(_inverse(p) for p in out)
        return True

    def is_trivial(self) -> bool:
        """Whether the group has only the identity."""
        return not self.generators

    def elements(self) -> tuple[Perm, ...]:
        """All elements (identity first); refused above :data:`ELEMENT_LIMIT`."""
        if not self._close(ELEMENT_LIMIT):
            raise InvalidConfiguration(
                f"the group has {self.order} elements, more than {ELEMENT_LIMIT} to list"
            )
        return tuple(self._cache["elements"])

    @staticmethod
    def act(p: Perm, x: Sequence[Any]) -> tuple[Any, ...]:
        """The image of the vector ``x`` under ``p``: entry ``i`` moves to position ``p[i]``."""
        out: list[Any] = [None] * len(p)
        for i, j in enumerate(p):
            out[j] = x[i]
        return tuple(out)

    def _small(self) -> bool:
        return self._close(ELEMENT_LIMIT)

    def orbit(self, x: Sequence[Any]) -> frozenset[tuple[Any, ...]]:
        """The orbit of the vector ``x`` (a set of tuples)."""
        x = tuple(x)
        if self._small():
            self.elements()
            return frozenset(tuple(x[k] for k in inv) for inv in self._cache["element_inverses"])
        seen = {x}
        todo = [x]
        while todo:
            y = todo.pop()
            for inv in self._inverses:
                z = tuple(y[k] for k in inv)
                if z not in seen:
                    seen.add(z)
                    todo.append(z)
        return frozenset(seen)

    def canonical(self, x: Sequence[Any]) -> tuple[Any, ...]:
        """The lexicographic minimum of the orbit of ``x`` (its canonical representative)."""
        if not self.generators:
            return tuple(x)
        if self._small():
            self.elements()
            x = tuple(x)
            return min(tuple(x[k] for k in inv) for inv in self._cache["element_inverses"])
        return min(self.orbit(x))

    def canonical_batch(self, X: Any) -> tuple[Any, Any]:
        """The canonical forms of the rows of an integer matrix at once (numpy, small groups).

        ``X`` is a ``k x degree`` int64 array; returns ``(C, sizes)``: row ``i`` of ``C`` is
        the lexicographic minimum of the orbit of row ``i`` of ``X`` (as :meth:`canonical`)
        and ``sizes[i]`` its orbit size (group order over stabilizer order).  Every element
        is applied to every row (a ``k x |G| x degree`` array); the minimum is found column by
        column, keeping the elements that tie.  Exact: integers only.

        Examples
        --------
        >>> import numpy as np
        >>> G = SymmetryGroup(3, ((1, 2, 0),))
        >>> C, sizes = G.canonical_batch(np.array([[3, 1, 2], [5, 5, 5]]))
        >>> C.tolist(), sizes.tolist()
        ([[1, 2, 3], [5, 5, 5]], [3, 1])
        """
        import numpy as np

        X = np.asarray(X, dtype=np.int64)
        if not self.generators or len(X) == 0:
            return X.copy(), np.ones(len(X), dtype=np.int64)
        if not self._small():
            rows = [self.canonical(tuple(int(v) for v in x)) for x in X]
            return np.array(rows, dtype=np.int64), np.array(
                [self.orbit_size(r) for r in rows], dtype=np.int64
            )
        inv = self._cache.get("inverse_array")
        if inv is None:
            inv = self._cache["inverse_array"] = np.array(self._cache["element_inverses"], dtype=np.intp)
        Y = X[:, inv]  # Y[i, g] = the image of row i under element g
        alive = np.ones(Y.shape[:2], dtype=bool)
        top = np.iinfo(np.int64).max
        for j in range(self.degree):
            col = np.where(alive, Y[:, :, j], top)
            alive &= col == col.min(axis=1, keepdims=True)
        C = Y[np.arange(len(X)), alive.argmax(axis=1)]
        stab = (X[:, None, :] == Y).all(axis=2).sum(axis=1)
        return C, len(inv) // stab

    def stabilizer_elements(self, x: Sequence[Any]) -> list[Perm]:
        """The elements fixing the vector ``x`` (identity included; small groups only)."""
        x = tuple(x)
        return [
            p
            for p, inv in zip(self.elements(), self._cache["element_inverses"], strict=True)
            if tuple(x[k] for k in inv) == x
        ]

    def orbit_size(self, x: Sequence[Any]) -> int:
        """The number of vectors in the orbit of ``x``."""
        return len(self.orbit(x)) if self.generators else 1

    def stabilizer(self, x: Sequence[Any]) -> SymmetryGroup:
        """The subgroup fixing the vector ``x`` (small groups only: filters the elements)."""
        x = tuple(x)
        self.elements()
        keep = [
            p
            for p, inv in zip(self.elements(), self._cache["element_inverses"], strict=True)
            if tuple(x[k] for k in inv) == x and any(i != j for i, j in enumerate(p))
        ]
        return SymmetryGroup(self.degree, tuple(keep))

    def orbits_of_indices(self) -> list[list[int]]:
        """The orbits of the group on the coordinates ``0..degree-1``, each sorted."""
        parent = list(range(self.degree))

        def find(i: int) -> int:
            while parent[i] != i:
                parent[i] = parent[parent[i]]
                i = parent[i]
            return i

        for g in self.generators:
            for i, j in enumerate(g):
                a, b = find(i), find(j)
                if a != b:
                    parent[max(a, b)] = min(a, b)
        groups: dict[int, list[int]] = {}
        for i in range(self.degree):
            groups.setdefault(find(i), []).append(i)
        return sorted(groups.values())

    def restrict_check(self, rows: Iterable[Sequence[Any]]) -> bool:
        """Whether every generator maps the set of vectors ``rows`` onto itself."""
        rs = {tuple(r) for r in rows}
        return all(self.act(g, r) in rs for g in self.generators for r in rs)


# ------------------------------------------------------------------------------- nauty
def permutation_group_of_rows(
    rows: Sequence[Sequence[Fraction]],
    row_colours: Sequence[Any],
    n: int,
    column_colours: Sequence[Any] | None = None,
) -> SymmetryGroup:
    """The group of column permutations mapping the coloured rows onto themselves.

    ``rows`` are distinct coefficient vectors of length ``n`` with a hashable colour each
    (a permutation must map a row to a row of the same colour, entry by entry);
    ``column_colours`` optionally restricts columns to their colour class.  Computed by nauty
    on the layered coloured graph of the module docstring; each generator is verified.

    Examples
    --------
    >>> F = Fraction
    >>> rows = [(F(1), F(1), F(0)), (F(0), F(1), F(1)), (F(1), F(0), F(1))]
    >>> permutation_group_of_rows(rows, [0, 0, 0], 3).order
    6
    """
    import pynauty

    m = len(rows)
    keyed = {(tuple(r), c) for r, c in zip(rows, row_colours, strict=True)}
    if len(keyed) != m:
        raise InvalidConfiguration("rows must be distinct (with their colours) to compute their symmetries")
    if n == 0:
        return SymmetryGroup.trivial(0)
    values = sorted({x for r in rows for x in r if x != 0})
    code = {v: k + 1 for k, v in enumerate(values)}
    layers = max(1, len(values).bit_length())
    base = n + m
    total = base * layers
    adj: dict[int, list[int]] = {v: [] for v in range(total)}
    for lay in range(layers - 1):
        for v in range(base):
            adj[lay * base + v].append((lay + 1) * base + v)
    for r, row in enumerate(rows):
        rv = n + r
        for j, x in enumerate(row):
            if x != 0:
                c = code[x]
                for lay in range(layers):
                    if c >> lay & 1:
                        adj[lay * base + rv].append(lay * base + j)
    cols = list(column_colours) if column_colours is not None else [None] * n
    if len(cols) != n:
        raise InvalidConfiguration(f"{len(cols)} column colours for {n} columns")
    classes: dict[tuple[Any, ...], set[int]] = {}
    for j in range(n):
        classes.setdefault(("col", repr(cols[j])), set()).add(j)
    for r, c in enumerate(row_colours):
        classes.setdefault(("row", repr(c)), set()).add(n + r)
    partition = []
    for lay in range(layers):
        for key in sorted(classes):
            partition.append({lay * base + v for v in classes[key]})
    g = pynauty.Graph(total, directed=False, adjacency_dict=adj, vertex_coloring=partition)
    gens, _, _, _, _ = pynauty.autgrp(g)
    out: list[Perm] = []
    rowset = keyed
    for gen in gens:
        p = tuple(int(gen[j]) for j in range(n))
        if sorted(p) != list(range(n)):  # pragma: no cover - nauty respects the colours
            raise SolverFailed("nauty returned an automorphism that does not fix the columns")
        if p == tuple(range(n)):
            continue  # acts trivially on the columns (swaps equal rows only: impossible here)
        for row, colour in zip(rows, row_colours, strict=True):
            if (SymmetryGroup.act(p, row), colour) not in rowset:  # pragma: no cover
                raise SolverFailed(f"nauty generator {p} does not map the rows onto themselves")
        out.append(p)
    return SymmetryGroup(n, tuple(out))


def _h_rows(constraints: Iterable[Constraint]) -> tuple[list[Vector], list[Any]]:
    """Distinct normalized rows and colours of an H-system: an inequality scaled to coprime
    integers (coloured by its right-hand side), an equation in both signs (coloured as one)."""
    seen: dict[tuple[Vector, Any], None] = {}
    for c in constraints:
        prim = _primitive((*c.coeffs, c.rhs))
        if not any(prim[:-1]):
            continue  # 0 <= b: either trivial or makes the system empty; permutation-invariant
        if c.equality:
            neg = tuple(-x for x in prim)
            seen[(prim[:-1], ("=", prim[-1]))] = None
            seen[(neg[:-1], ("=", neg[-1]))] = None
        else:
            seen[(prim[:-1], ("<=", prim[-1]))] = None
    return [r for r, _ in seen], [c for _, c in seen]


def h_symmetry_group(
    constraints: Sequence[Constraint], n: int, column_colours: Sequence[Any] | None = None
) -> SymmetryGroup:
    """The coordinate permutations mapping the H-system onto itself.

    Each inequality is scaled to coprime integers, so positive multiples of a row count as
    the same row; duplicates are merged.  ``column_colours`` restricts the group to
    permutations preserving a colouring of the coordinates.

    Examples
    --------
    >>> from polytopes import Constraint
    >>> F = Fraction
    >>> tri = [Constraint((F(1), F(1), F(1)), F(1))]
    >>> tri += [Constraint(tuple(F(-(i == j)) for j in range(3)), F(0)) for i in range(3)]
    >>> h_symmetry_group(tri, 3).order, h_symmetry_group(tri, 3, ["a", "a", "b"]).order
    (6, 2)
    """
    for i, c in enumerate(constraints):
        if len(c.coeffs) != n:
            raise InvalidConfiguration(f"constraint {i} has {len(c.coeffs)} coefficients, expected {n}")
    rows, colours = _h_rows(constraints)
    return permutation_group_of_rows(rows, colours, n, column_colours)


def v_symmetry_group(
    points: Sequence[Sequence[Fraction]],
    rays: Sequence[Sequence[Fraction]] = (),
    column_colours: Sequence[Any] | None = None,
) -> SymmetryGroup:
    """The coordinate permutations mapping the set of points (and of rays) onto itself.

    Examples
    --------
    >>> F = Fraction
    >>> pts = [(F(0), F(0)), (F(1), F(0)), (F(0), F(1))]
    >>> v_symmetry_group(pts).order
    2
    """
    pts = list(dict.fromkeys(tuple(p) for p in points))
    rs = list(dict.fromkeys(_primitive(r) for r in rays if any(r)))
    n = len(pts[0]) if pts else (len(rs[0]) if rs else 0)
    for p in (*pts, *rs):
        if len(p) != n:
            raise InvalidConfiguration(f"generator {p!r} has {len(p)} coordinates, expected {n}")
    rows = pts + rs
    colours: list[Any] = ["point"] * len(pts) + ["ray"] * len(rs)
    # a zero row has no edges; the colour keeps it apart and it is fixed by every permutation
    return permutation_group_of_rows(rows, colours, n, column_colours)


def iter_orbit_representatives(
    group: SymmetryGroup, vectors: Iterable[Sequence[Any]]
) -> Iterator[tuple[tuple[Any, ...], int]]:
    """Split ``vectors`` (a union of orbits) into orbits: yields ``(canonical, size)`` once
    per orbit, in order of first appearance."""
    seen: set[tuple[Any, ...]] = set()
    for v in vectors:
        c = group.canonical(v)
        if c not in seen:
            seen.add(c)
            yield c, group.orbit_size(c)
