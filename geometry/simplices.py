"""Simplices of a configuration, their face lattice, and point location.

A k-simplex is the sorted tuple of the indices of ``k+1`` affinely independent points.
The face lattice used by Formulation 1 (Tajima-Imai §2.2.1, Fig. 3) is given by
:func:`facets_of` (the ``(k-1)``-faces of a k-simplex) and :func:`faces_of`.

Examples
--------
>>> from geometry.configuration import PointConfiguration
>>> A = PointConfiguration([[0, 0], [2, 0], [0, 2], [1, 1], [1, 0]])
>>> len(simplices(A, 2)), len(simplices(A, 1))
(8, 10)
>>> facets_of((0, 1, 2))
((1, 2), (0, 2), (0, 1))
>>> locate(A, 3, (0, 1, 2)), locate(A, 4, (0, 1)), locate(A, 4, (0, 2, 3))
('boundary', 'interior', 'outside')
"""

from __future__ import annotations

import itertools
from collections.abc import Iterator, Sequence
from fractions import Fraction
from functools import lru_cache
from typing import Literal

import numpy as np

from geometry.configuration import PointConfiguration, Simplex
from geometry.errors import InvalidConfiguration
from geometry.linalg import solve_frac
from geometry.predicates import combinations_array, determinants

Location = Literal["interior", "boundary", "vertex", "outside"]


def facets_of(simplex: Simplex) -> tuple[Simplex, ...]:
    """The ``(k-1)``-faces of a k-simplex: drop vertex ``i`` for ``i`` = 0..k."""
    return tuple(simplex[:i] + simplex[i + 1 :] for i in range(len(simplex)))


def faces_of(simplex: Simplex, k: int) -> tuple[Simplex, ...]:
    """All k-faces (``k+1``-subsets) of a simplex, lexicographically."""
    return tuple(itertools.combinations(simplex, k + 1))


@lru_cache(maxsize=64)
def simplices(A: PointConfiguration, k: int) -> tuple[Simplex, ...]:
    """All k-simplices of A (affinely independent ``(k+1)``-subsets), lexicographically.

    For ``k = d`` this is vectorized (exact orientations); for lower k it uses exact ranks.
    """
    if k < 0 or k > A.d:
        raise InvalidConfiguration(f"k-simplices exist for 0 <= k <= d = {A.d}, not k = {k}")
    if k == 0:
        return tuple((i,) for i in range(A.n))
    if k == A.d:
        out: list[Simplex] = []
        for block in combinations_array(A.n, k + 1):
            det = determinants(A, block)
            for r in np.flatnonzero(det != 0):
                out.append(tuple(int(x) for x in block[r]))
        return tuple(out)
    if k == 1:
        return tuple(itertools.combinations(range(A.n), 2))
    return tuple(s for s in itertools.combinations(range(A.n), k + 1) if A.is_independent(s))


def iter_all_simplices(A: PointConfiguration) -> Iterator[Simplex]:
    """Every i-simplex for i = 0..d, by dimension then lexicographically."""
    for k in range(A.d + 1):
        yield from simplices(A, k)


def barycentric(A: PointConfiguration, point: Sequence[Fraction], simplex: Simplex) -> list[Fraction] | None:
    """Barycentric coordinates of ``point`` w.r.t. ``simplex``; ``None`` if off its affine hull."""
    verts = [A.points[i] for i in simplex]
    rows = [[v[j] for v in verts] for j in range(A.d)] + [[Fraction(1)] * len(verts)]
    rhs = [*point, Fraction(1)]
    lam = solve_frac(rows, rhs)
    if lam is None:
        return None
    # check (the system may be overdetermined)
    for j in range(A.d):
        if sum(l * v[j] for l, v in zip(lam, verts, strict=True)) != point[j]:
            return None
    return lam


def locate(A: PointConfiguration, point: int | Sequence[Fraction], simplex: Simplex) -> Location:
    """Where a point lies relative to a simplex of any dimension, exactly.

    Returns ``"vertex"`` (it is one of the vertices), ``"interior"`` (relative interior),
    ``"boundary"`` (relative boundary, not a vertex) or ``"outside"``.
    """
    if isinstance(point, int | np.integer):
        if int(point) in simplex:
            return "vertex"
        coords = A.points[int(point)]
    else:
        coords = tuple(Fraction(x) for x in point)
        if any(coords == A.points[i] for i in simplex):
            return "vertex"
    lam = barycentric(A, coords, simplex)
    if lam is None or any(x < 0 for x in lam):
        return "outside"
    if all(x > 0 for x in lam):
        return "interior"
    return "boundary"


def contains_point(A: PointConfiguration, simplex: Simplex, i: int) -> bool:
    """Whether point ``i`` (not a vertex) lies in the closed simplex."""
    return locate(A, i, simplex) in ("interior", "boundary")
