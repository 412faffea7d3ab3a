"""Circuits and cocircuits of a point configuration, exactly.

A *circuit* of ``A`` is a minimal affinely dependent subset ``Z``; its affine dependence
``sum_z c_z (1, a_z) = 0`` is unique up to a scalar and has full support, so it splits
``Z`` into the signed pair ``(Z+, Z-)``, and ``conv Z+`` meets ``conv Z-`` in a single point
of both relative interiors (Radon partition).  A *cocircuit* is the sign vector of the
points off a hyperplane spanned by points of ``A`` (De Loera-Rambau-Santos,
*Triangulations*, §4.1; Tajima-Imai §2.3.1 uses cocircuits for the affine hull equations).
Both come in ``±`` pairs; these functions return one of each pair (as TOPCOM's
``points2ncircuits`` and ``points2ncocircuits`` count them), normalized so that the
smallest index of the support lies in ``plus``.

Circuits are found level by level: a ``k``-subset is a circuit iff it is affinely
dependent (every maximal minor of its difference vectors vanishes; for ``k = d+2``
always) and contains no dependent ``(k-1)``-subset.  The dependence comes from Cramer's
rule: with ``H`` the homogenized ``k x (k-1)`` matrix of the points restricted to a
coordinate projection that is injective on their affine hull,
``c_i = (-1)^i det H_{Z - z_i}`` -- in general position ``c_i = (-1)^i chi(Z - z_i)``
with ``chi`` the chirotope.  All arithmetic is on integers (numpy ``int64`` only where
:meth:`~geometry.configuration.PointConfiguration.int64_safe` proves it exact).

Examples
--------
>>> from geometry.configuration import PointConfiguration
>>> sq = PointConfiguration([[0, 0], [1, 0], [0, 1], [1, 1]])
>>> circuits(sq)
(SignedSet(plus=frozenset({0, 3}), minus=frozenset({1, 2})),)
>>> line = PointConfiguration([[0, 0], [2, 0], [1, 0], [0, 1]])
>>> [(sorted(z.plus), sorted(z.minus)) for z in circuits(line)]
[([0, 1], [2])]
>>> len(cocircuits(sq)), sorted(map(sorted, cocircuits(sq)[0]))
(6, [[], [2, 3]])
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterable, Sequence
from functools import lru_cache
from typing import Any, NamedTuple

import numpy as np

from geometry.configuration import PointConfiguration, Simplex
from geometry.errors import InvalidConfiguration
from geometry.predicates import combinations_array, determinants

__all__ = ["SignedSet", "circuit_signs", "circuits", "cocircuits", "det_stack"]


class SignedSet(NamedTuple):
    """A signed subset of the points: a circuit ``(Z+, Z-)`` or a cocircuit ``(C+, C-)``."""

    plus: frozenset[int]
    minus: frozenset[int]

    @property
    def support(self) -> frozenset[int]:
        """``plus | minus``."""
        return self.plus | self.minus

    def negated(self) -> SignedSet:
        """The opposite signed set ``(minus, plus)``."""
        return SignedSet(self.minus, self.plus)

    def zero(self, n: int) -> frozenset[int]:
        """The points of ``range(n)`` outside the support (for a cocircuit: on the hyperplane)."""
        return frozenset(range(n)) - self.plus - self.minus


# ---------------------------------------------------------------------- vectorized helpers
def det_stack(M: np.ndarray) -> np.ndarray:
    """Exact determinants of a stack of square integer matrices, shape ``(m, r, r)``.

    ``M`` is an int64 array (the caller proves that no intermediate value overflows,
    e.g. by :meth:`PointConfiguration.int64_safe`) or an object array of Python ints.
    Closed forms up to ``r = 3``, Laplace expansion along the first row above.

    Examples
    --------
    >>> det_stack(np.array([[[2, 1], [1, 3]], [[1, 2], [2, 4]]])).tolist()
    [5, 0]
    """
    m, r = M.shape[0], M.shape[1]
    if r == 0:
        return np.ones(m, dtype=M.dtype)
    if r == 1:
        return M[:, 0, 0]
    if r == 2:
        return M[:, 0, 0] * M[:, 1, 1] - M[:, 0, 1] * M[:, 1, 0]
    if r == 3:
        return (
            M[:, 0, 0] * (M[:, 1, 1] * M[:, 2, 2] - M[:, 1, 2] * M[:, 2, 1])
            - M[:, 0, 1] * (M[:, 1, 0] * M[:, 2, 2] - M[:, 1, 2] * M[:, 2, 0])
            + M[:, 0, 2] * (M[:, 1, 0] * M[:, 2, 1] - M[:, 1, 1] * M[:, 2, 0])
        )
    rest = M[:, 1:, :]
    total: Any = None
    for j in range(r):
        minor = det_stack(np.delete(rest, j, axis=2))
        term = M[:, 0, j] * minor
        total = term if total is None else (total + term if j % 2 == 0 else total - term)
    return np.asarray(total)


def _binomials(n: int, k: int) -> np.ndarray:
    table = np.zeros((n + 1, k + 1), dtype=np.int64)
    for x in range(n + 1):
        for t in range(k + 1):
            table[x, t] = math.comb(x, t)
    return table


def _colex(C: np.ndarray, binom: np.ndarray) -> np.ndarray:
    """Colexicographic ranks of the sorted rows of ``C``."""
    r = binom[C[:, 0], 1].copy()
    for t in range(1, C.shape[1]):
        r += binom[C[:, t], t + 1]
    return r


def _dependent(P: np.ndarray, Z: np.ndarray) -> np.ndarray:
    """Whether each row of ``Z`` (``m <= d+1`` point indices into ``P``) is affinely dependent."""
    m, d = Z.shape[1], P.shape[1]
    D = P[Z[:, 1:]] - P[Z[:, :1]]  # (c, m-1, d)
    dep = np.ones(Z.shape[0], dtype=bool)
    for J in itertools.combinations(range(d), m - 1):
        dep &= det_stack(D[:, :, list(J)]) == 0
        if not dep.any():
            break
    return dep


def _signs(P: np.ndarray, Z: np.ndarray) -> np.ndarray:
    """Dependence coefficients of circuits ``Z`` (rows of ``m`` indices into ``P``), exactly.

    ``c_i = (-1)^i det`` of the difference vectors of ``Z - z_i`` in the first coordinate
    projection ``J`` (``|J| = m-2``) where those determinants do not vanish.
    """
    k, m = Z.shape
    d = P.shape[1]
    C = np.zeros((k, m), dtype=P.dtype)
    todo = np.ones(k, dtype=bool)
    drops = [[c for c in range(m) if c != i] for i in range(m)]
    for J in itertools.combinations(range(d), m - 2):
        rows = np.flatnonzero(todo)
        if rows.size == 0:
            break
        Zr = Z[rows]
        cols = list(J)
        for i in range(m):
            sub = Zr[:, drops[i]]
            D = (P[sub[:, 1:]] - P[sub[:, :1]])[:, :, cols]
            det = det_stack(D)
            C[rows, i] = det if i % 2 == 0 else -det
        todo[rows[C[rows, 0] != 0]] = False
    if todo.any():  # pragma: no cover - impossible for circuits
        raise ArithmeticError("no injective coordinate projection found for a circuit")
    return C


def _raw_circuits(A: PointConfiguration, W: Sequence[int]) -> list[tuple[Simplex, Simplex]]:
    """Circuits supported in ``W`` as ``(plus, minus)`` sorted tuples, smallest index in plus."""
    W = sorted(W)
    w, d = len(W), A.d
    P = A.int_array[np.array(W, dtype=np.intp)] if W else A.int_array[:0]
    general = w == A.n and A.in_general_position  # small subsets: the levels are cheap
    out: list[tuple[Simplex, Simplex]] = []
    binom = _binomials(w, d + 2)
    prev: np.ndarray | None = None  # dependent (m-1)-subsets, by colex rank
    Wa = np.array(W, dtype=np.intp)
    for m in range(3, min(d + 2, w) + 1):
        if general and m < d + 2:
            continue
        Z = np.array(list(itertools.combinations(range(w), m)), dtype=np.intp).reshape(-1, m)
        dep = np.ones(Z.shape[0], dtype=bool) if m == d + 2 else _dependent(P, Z)
        circ = dep.copy()
        if prev is not None and not general:
            for i in range(m):
                face = np.delete(Z, i, axis=1)
                circ &= ~prev[_colex(face, binom)]
        if m < d + 2:
            table = np.zeros(math.comb(w, m), dtype=bool)
            table[_colex(Z, binom)] = dep
            prev = table
        Zc = Z[circ]
        if Zc.shape[0] == 0:
            continue
        C = _signs(P, Zc)
        C = np.where((C[:, :1] < 0), -C, C)
        G = Wa[Zc]
        pos, neg = C > 0, C < 0
        for r in range(G.shape[0]):
            g = G[r].tolist()
            out.append(
                (
                    tuple(x for x, p in zip(g, pos[r].tolist(), strict=True) if p),
                    tuple(x for x, q in zip(g, neg[r].tolist(), strict=True) if q),
                )
            )
    return out


@lru_cache(maxsize=64)
def _all_circuits(A: PointConfiguration) -> tuple[tuple[Simplex, Simplex], ...]:
    return tuple(_raw_circuits(A, range(A.n)))


def _check_indices(A: PointConfiguration, subset: Iterable[int], what: str) -> tuple[int, ...]:
    out = []
    for i in subset:
        if isinstance(i, bool) or not isinstance(i, int | np.integer) or not 0 <= int(i) < A.n:
            raise InvalidConfiguration(f"{what}: {i!r} is not a point index in 0..{A.n - 1}")
        out.append(int(i))
    return tuple(sorted(set(out)))


# ---------------------------------------------------------------------- public API
def circuits(A: PointConfiguration, subset: Iterable[int] | None = None) -> tuple[SignedSet, ...]:
    """The circuits of ``A`` (or of the points ``subset``), one of each ``±`` pair, exactly.

    Parameters
    ----------
    A : PointConfiguration
    subset : iterable of int, optional
        Only circuits whose support lies in these points.

    Returns
    -------
    tuple of SignedSet
        ``(Z+, Z-)`` with the smallest index of ``Z+ | Z-`` in ``Z+``; ordered by size of
        the support, then lexicographically.  In general position these are the
        ``C(n, d+2)`` Radon partitions of the ``(d+2)``-subsets.

    Raises
    ------
    InvalidConfiguration
        If ``subset`` holds something that is not a point index.

    Examples
    --------
    >>> from geometry.configuration import PointConfiguration
    >>> A = PointConfiguration([[0, 0], [3, 0], [0, 3], [1, 1]])
    >>> circuits(A)
    (SignedSet(plus=frozenset({0, 1, 2}), minus=frozenset({3})),)
    """
    if subset is None:
        raw: Sequence[tuple[Simplex, Simplex]] = _all_circuits(A)
    else:
        raw = _raw_circuits(A, _check_indices(A, subset, "circuits subset"))
    return tuple(SignedSet(frozenset(p), frozenset(q)) for p, q in raw)


def circuit_signs(A: PointConfiguration, Z: Sequence[int]) -> dict[int, int] | None:
    """The signs ``{z: ±1}`` of the circuit with support ``Z``, or ``None`` if ``Z`` is not one.

    Normalized so that the smallest index gets ``+1``.

    Examples
    --------
    >>> from geometry.configuration import PointConfiguration
    >>> A = PointConfiguration([[0, 0], [2, 0], [1, 0], [0, 1]])
    >>> circuit_signs(A, (0, 1, 2)), circuit_signs(A, (0, 1, 3))
    ({0: 1, 1: 1, 2: -1}, None)
    """
    Zs = _check_indices(A, Z, "circuit support")
    for plus, minus in _raw_circuits(A, Zs):
        if len(plus) + len(minus) == len(Zs):
            return {**dict.fromkeys(plus, 1), **dict.fromkeys(minus, -1)}
    return None


@lru_cache(maxsize=64)
def _all_cocircuits(A: PointConfiguration) -> tuple[tuple[Simplex, Simplex], ...]:
    A.require_full_dimension("cocircuits")
    n, d = A.n, A.d
    seen: dict[bytes, tuple[Simplex, Simplex]] = {}
    for block in combinations_array(n, d, chunk=max(1, 400_000 // max(n, 1))):
        m = block.shape[0]
        idx = np.empty((m * n, d + 1), dtype=np.intp)
        idx[:, :d] = np.repeat(block, n, axis=0)
        idx[:, d] = np.tile(np.arange(n), m)
        sgn = np.sign(determinants(A, idx)).astype(np.int8).reshape(m, n)
        for r in np.flatnonzero((sgn != 0).any(axis=1)):
            row = sgn[r]
            key = (row == 0).tobytes()
            if key in seen:
                continue
            first = int(np.flatnonzero(row)[0])
            if row[first] < 0:
                row = -row
            seen[key] = (
                tuple(int(i) for i in np.flatnonzero(row > 0)),
                tuple(int(i) for i in np.flatnonzero(row < 0)),
            )
    zero_sets = {k: tuple(i for i in range(n) if k[i]) for k in seen}
    return tuple(seen[k] for k in sorted(seen, key=lambda k: zero_sets[k]))


def cocircuits(A: PointConfiguration) -> tuple[SignedSet, ...]:
    """The cocircuits of ``A``: one ``(C+, C-)`` per hyperplane spanned by points, exactly.

    For each hyperplane ``H`` spanned by ``d`` affinely independent points, ``C+`` and
    ``C-`` are the points strictly on either side (the points on ``H`` are
    ``SignedSet.zero(n)``); one of each ``±`` pair, the smallest index off ``H`` in ``C+``.
    Hyperplanes through more than ``d`` points are listed once.  Ordered by the zero set.
    Requires full dimension.

    Examples
    --------
    >>> from geometry.configuration import PointConfiguration
    >>> A = PointConfiguration([[0, 0], [2, 0], [1, 0], [0, 1]])
    >>> [(sorted(c.zero(4)), sorted(c.plus), sorted(c.minus)) for c in cocircuits(A)]
    [([0, 1, 2], [3], []), ([0, 3], [1, 2], []), ([1, 3], [0, 2], []), ([2, 3], [0], [1])]
    """
    return tuple(SignedSet(frozenset(p), frozenset(q)) for p, q in _all_cocircuits(A))
