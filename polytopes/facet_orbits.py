r"""Facets of down-monotone 0/1 polytopes up to symmetry: the walk on the polar about 0.

``P = conv(X)`` for a *down-closed* set ``X`` of 0/1 vectors (an independence system: every
subset of a member is a member, every unit vector is one) is full-dimensional and
anti-blocking.  The stable-set polytope of a graph is one, and so is ``P_ind`` of KITT §5
(the dissections of a convex polygon: non-crossing diagonal sets).  Its facets are

- the *trivial* facets ``x_e >= 0``, one per coordinate: exactly the facets through the
  vertex 0;
- the *nontrivial* facets ``a.x <= b`` with ``a >= 0`` and ``b > 0``.

The nontrivial facets are exactly the vertices ``y = a/b`` of the polar about 0,
``Q = {y : y.x <= 1 for every x in X}`` -- a pointed, unbounded polyhedron (its recession
cone is the negative orthant).  Unlike the anti-blocker ``Q ∩ {y >= 0}``, whose vertices
include every full-support facet of every restriction ``P ∩ {x_F = 0}`` (on the 8-gon
more than 4,900 orbits, against the facets' few hundred), ``Q`` has no other vertex, so no
filter is needed.  The walk:

1. a first vertex of ``Q`` by exact LP (a random positive objective is bounded, ``y_e <= 1``);
2. for each new orbit representative ``y``: the extreme rays of the tangent cone
   ``{d : d.x <= 0 for the x in X tight at y}`` (cddlib, Normaliz for degenerate cones);
   a ray ``d <= 0`` is an unbounded edge (it meets the trivial facets: the ridges
   ``F_y ∩ {x_e = 0}``) and is skipped; every other ray is followed exactly to the next
   vertex, brought to its canonical form (the lexicographic minimum of its orbit);
3. done when no orbit is left.

Completeness: the graph of vertices and bounded edges of a pointed polyhedron is connected
(an objective maximized uniquely at ``v`` is bounded on Q, and the simplex method reaches
``v`` from any vertex along bounded edges), and the neighbours of ``g y`` are the images
under g of those of y, so every orbit is reached.  Equivalently, in the polar ``P°`` about
an interior point, the trivial facets are the vertices of the facet of ``P°`` dual to the
vertex 0 of P, and the graph of a polytope minus the vertices of one face stays connected
(follow a linear function decreasing away from that face).  This is the adjacency
decomposition of [BDS]_ §4 with the most degenerate vertices of the centroid polar (the
``x_e >= 0``, tight at most of X) never expanded.

References
----------
.. [BDS] D. Bremner, M. Dutour Sikiric, A. Schuermann, Polyhedral representation conversion
   up to symmetries, CRM Proceedings 48 (2009), 45-71.
.. [KITT] Y. Kyoda, K. Imai, F. Takeuchi, A. Tajima, A branch-and-cut approach for minimum
   weight triangulation, ISAAC 1997, §5 (P_ind).

Examples
--------
The independent sets of a path on three vertices (0 - 1 - 2):

>>> X = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1)]
>>> R = antiblocking_facet_orbits(X)
>>> R.group.order, R.n_total, [(o.representative.coeffs, o.representative.rhs, o.size) for o in R.orbits]
... # doctest: +NORMALIZE_WHITESPACE
(2, 5, [((Fraction(-1, 1), Fraction(0, 1), Fraction(0, 1)), Fraction(0, 1), 2),
        ((Fraction(0, 1), Fraction(-1, 1), Fraction(0, 1)), Fraction(0, 1), 1),
        ((Fraction(0, 1), Fraction(1, 1), Fraction(1, 1)), Fraction(1, 1), 2)])
"""

from __future__ import annotations

import heapq
import time
from collections.abc import Callable, Sequence
from fractions import Fraction
from typing import Any

from geometry.errors import InvalidConfiguration, SolverFailed
from polytopes.constraint import Constraint
from polytopes.orbits import (
    FacetOrbit,
    FacetOrbitResult,
    OrbitTimeout,
    _cdd_cone_rays,
    _first_vertex,
    _simplicial_rays,
    _System,
    normaliz_available,
)
from polytopes.symmetry import SymmetryGroup, v_symmetry_group

__all__ = ["NORMALIZ_EXCESS", "antiblocking_facet_orbits", "down_closed_points", "is_down_closed"]

#: Tangent cones with more than ``dim + NORMALIZ_EXCESS`` tight points go to Normaliz when it
#: is installed (its primal algorithm beats cddlib's double description on them).
NORMALIZ_EXCESS = 30

_ZERO = Fraction(0)
_ONE = Fraction(1)


def down_closed_points(points: Sequence[Sequence[Any]]) -> list[tuple[int, ...]] | None:
    """The distinct points as 0/1 integer tuples when they form a down-closed set containing
    every unit vector (an independence system on the coordinates), else None."""
    out: set[tuple[int, ...]] = set()
    n = None
    for p in points:
        if n is None:
            n = len(p)
        if len(p) != n or any(x not in (0, 1) for x in p):
            return None
        out.add(tuple(int(x) for x in p))
    if not out or n == 0:
        return None
    assert n is not None
    for p in out:
        for j in range(n):
            if p[j] and (*p[:j], 0, *p[j + 1 :]) not in out:
                return None
    if any(tuple(int(i == j) for i in range(n)) not in out for j in range(n)):
        return None
    return sorted(out)


def is_down_closed(points: Sequence[Sequence[Any]]) -> bool:
    """Whether :func:`antiblocking_facet_orbits` applies to ``points``.

    >>> is_down_closed([(0, 0), (1, 0), (0, 1)]), is_down_closed([(0, 0), (1, 1)])
    (True, False)
    """
    return down_closed_points(points) is not None


def _canonical(group: SymmetryGroup, a: tuple[int, ...], b: int) -> tuple[tuple[int, ...], int]:
    return tuple(group.canonical(a)), b


def _normaliz_rays(S: _System, tight: list[int]) -> list[tuple[int, ...]]:
    from polytopes.orbits import _normaliz_cone_rays

    return _normaliz_cone_rays(S, tight)


def antiblocking_facet_orbits(
    points: Sequence[Sequence[Any]],
    group: SymmetryGroup | None = None,
    *,
    normaliz_excess: int | None = NORMALIZ_EXCESS,
    max_seconds: float | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> FacetOrbitResult:
    """The facet orbits of ``conv(points)`` for a down-closed 0/1 point set (module docstring).

    Parameters
    ----------
    points : 0/1 vectors, closed under taking subsets, containing every unit vector (e.g. the
        vertices of :func:`polytopes.edge.P_ind`); duplicates are ignored
    group : coordinate permutations mapping the set onto itself (trusted); by default the
        group of the point set (:func:`polytopes.symmetry.v_symmetry_group`, nauty)
    normaliz_excess : cones with more than ``n + normaliz_excess`` tight points go to
        Normaliz when installed (None: always cddlib)
    max_seconds : raise :class:`~polytopes.orbits.OrbitTimeout` after this many seconds
    progress : called as ``progress(done, found)`` after each orbit

    Returns
    -------
    FacetOrbitResult
        The orbits (representatives in the canonical form of :attr:`Polytope.facets`:
        coprime integers, ``x_e >= 0`` as ``-x_e <= 0``, the coefficient vector the
        lexicographic minimum of its orbit; sorted), no equations (P is full-dimensional),
        ``stats`` with the counts of cones by engine and the seconds.

    Raises
    ------
    InvalidConfiguration
        When the points are not a down-closed 0/1 set containing the unit vectors.
    """
    X = down_closed_points(points)
    if X is None:
        raise InvalidConfiguration(
            "the points are not a down-closed 0/1 set with every unit vector (an independence system)"
        )
    import numpy as np

    n = len(X[0])
    t0 = time.perf_counter()
    deadline = None if max_seconds is None else time.monotonic() + max_seconds
    if group is None:
        group = v_symmetry_group([tuple(map(Fraction, p)) for p in X])
    from polytopes.orbits import _step, _tight

    # the polar about 0: one row x.y <= 1 per nonzero point
    SQ = _System([Constraint(tuple(map(Fraction, p)), _ONE) for p in X if any(p)], n)
    M = np.array(X, dtype=np.int64)
    stats: dict[str, Any] = {"points": len(X), "cdd": 0, "normaliz": 0, "simplicial": 0, "lps": 0}
    use_nmz = normaliz_excess is not None and normaliz_available()

    q, V = _first_vertex(SQ, stats)  # a vertex y = V/q of Q: the facet V.x <= q
    found: dict[tuple[tuple[int, ...], int], int] = {}
    todo: list[tuple[int, tuple[int, ...], int]] = []

    def push(key: tuple[tuple[int, ...], int]) -> None:
        k = int(np.count_nonzero(M @ np.array(key[0], dtype=np.int64) == key[1]))
        found[key] = k
        heapq.heappush(todo, (k, key[0], key[1]))  # least degenerate first

    push(_canonical(group, V, q))
    done = 0
    while todo:
        if deadline is not None and time.monotonic() > deadline:
            raise OrbitTimeout("the facet enumeration reached its time limit")
        _, a, b = heapq.heappop(todo)
        tight, slack = _tight(SQ, b, a)
        rays = _simplicial_rays(SQ, tight) if len(tight) == n else None
        if rays is not None:
            stats["simplicial"] += 1
        elif use_nmz and normaliz_excess is not None and len(tight) > n + normaliz_excess:
            stats["normaliz"] += 1
            rays = _normaliz_rays(SQ, tight)
        else:
            stats["cdd"] += 1
            rays = _cdd_cone_rays(SQ, tight)
        # a ray d <= 0 is an unbounded edge of Q (the ridge of F_y with a trivial facet); any
        # other has d_e > 0 for some e, and the row of the point e_e bounds the step
        bounded = [D for D in rays if max(D) > 0]
        for den, W in _step(SQ, b, a, slack, bounded):
            key = _canonical(group, W, den)
            if key not in found:
                push(key)
        done += 1
        if progress is not None:
            progress(done, len(found))
    orbits: list[FacetOrbit] = []
    for j in range(n):
        e = tuple(-_ONE if i == j else _ZERO for i in range(n))
        rep = tuple(group.canonical(e))
        if rep == e:
            orbits.append(FacetOrbit(Constraint(rep, _ZERO), group.orbit_size(rep)))
    for (a, b), _ in found.items():
        if min(a) < 0:  # pragma: no cover - a vertex of Q is a nontrivial facet, a >= 0
            raise SolverFailed("a vertex of the polar has a negative coordinate")
        orbits.append(FacetOrbit(Constraint(tuple(map(Fraction, a)), Fraction(b)), group.orbit_size(a)))
    orbits.sort(key=lambda o: (tuple(o.representative.coeffs), o.representative.rhs))
    stats["nontrivial_orbits"] = len(found)
    stats["max_tight"] = max(found.values())
    stats["seconds"] = round(time.perf_counter() - t0, 3)
    return FacetOrbitResult(group, tuple(orbits), (), stats)
