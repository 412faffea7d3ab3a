"""Exact convex hulls: facets, boundary simplices, the placing triangulation and the volume.

A *hull facet* is given by the set of all points of the configuration on a supporting
hyperplane whose intersection with conv(A) is (d-1)-dimensional; in a degenerate
configuration a facet may hold more than d points.  A (d-1)-simplex is *on the boundary*
when its vertex set lies in one hull facet.

Examples
--------
>>> from geometry.configuration import PointConfiguration
>>> sq = PointConfiguration([[0, 0], [2, 0], [2, 2], [0, 2], [1, 0], [1, 1]])
>>> sorted(sorted(f) for f in hull_facets(sq))
[[0, 1, 4], [0, 3], [1, 2], [2, 3]]
>>> is_boundary_face(sq, (0, 4)), is_boundary_face(sq, (0, 5))
(True, False)
>>> hull_volume(sq)
Fraction(8, 1)
>>> sorted(placing_triangulation(sq))
[(0, 1, 2), (0, 2, 3)]
"""

from __future__ import annotations

import itertools
from fractions import Fraction
from functools import lru_cache

import numpy as np

from geometry.configuration import PointConfiguration, Simplex
from geometry.predicates import combinations_array, determinants


def _hull_facets_2d(A: PointConfiguration) -> tuple[frozenset[int], ...]:
    P = A.integer_points
    order = sorted(range(A.n), key=lambda i: P[i])

    def cross(o: int, a: int, b: int) -> int:
        return (P[a][0] - P[o][0]) * (P[b][1] - P[o][1]) - (P[a][1] - P[o][1]) * (P[b][0] - P[o][0])

    def chain(idx: list[int]) -> list[int]:
        h: list[int] = []
        for i in idx:
            while len(h) >= 2 and cross(h[-2], h[-1], i) <= 0:
                h.pop()
            h.append(i)
        return h

    lower, upper = chain(order), chain(order[::-1])
    corners = lower[:-1] + upper[:-1]
    facets = []
    m = len(corners)
    for k in range(m):
        a, b = corners[k], corners[(k + 1) % m]
        on = frozenset(i for i in range(A.n) if cross(a, b, i) == 0)
        facets.append(on)
    return tuple(facets)


def _hull_facets_general(A: PointConfiguration) -> tuple[frozenset[int], ...]:
    n, d = A.n, A.d
    found: set[frozenset[int]] = set()
    for block in combinations_array(n, d, chunk=max(1, 400_000 // max(n, 1))):
        m = block.shape[0]
        idx = np.empty((m * n, d + 1), dtype=np.intp)
        idx[:, :d] = np.repeat(block, n, axis=0)
        idx[:, d] = np.tile(np.arange(n), m)
        det = determinants(A, idx).reshape(m, n)
        sgn = np.sign(det).astype(np.int8)
        nonzero = (sgn != 0).any(axis=1)
        supporting = nonzero & (((sgn >= 0).all(axis=1)) | ((sgn <= 0).all(axis=1)))
        for r in np.flatnonzero(supporting):
            found.add(frozenset(int(i) for i in np.flatnonzero(sgn[r] == 0)))
    return tuple(sorted(found, key=lambda f: sorted(f)))


@lru_cache(maxsize=256)
def hull_facets(A: PointConfiguration) -> tuple[frozenset[int], ...]:
    """The facets of conv(A), each as the set of all points of A on it.

    Requires a full-dimensional configuration.  Exact: d = 2 by Andrew's monotone chain,
    higher d by testing every hyperplane spanned by d points (vectorized, ``O(n^{d+1})``).
    """
    A.require_full_dimension("the convex hull")
    if A.d == 1:
        xs = [p[0] for p in A.points]
        return (frozenset([xs.index(min(xs))]), frozenset([xs.index(max(xs))]))
    if A.d == 2:
        return _hull_facets_2d(A)
    return _hull_facets_general(A)


def hull_vertices(A: PointConfiguration) -> frozenset[int]:
    """The vertices of conv(A) (points that are extreme)."""
    facets = hull_facets(A)
    if A.d == 1:
        return frozenset().union(*facets)
    verts = set()
    for i in range(A.n):
        containing = [f for f in facets if i in f]
        # i is a vertex iff the facets through it meet only in i, i.e. their hyperplanes
        # intersect in the point: check rank of the normals via the point sets
        pts = set.intersection(*(set(f) for f in containing)) if containing else set()
        if pts == {i} and len(containing) >= A.d:
            verts.add(i)
    return frozenset(verts)


def is_boundary_face(A: PointConfiguration, face: Simplex) -> bool:
    """Whether the points ``face`` lie together in one hull facet."""
    s = set(face)
    return any(s <= f for f in hull_facets(A))


def boundary_simplices(A: PointConfiguration) -> frozenset[Simplex]:
    """All (d-1)-simplices (affinely independent d-subsets) on the boundary of conv(A)."""
    out = set()
    for f in hull_facets(A):
        for sub in itertools.combinations(sorted(f), A.d):
            if A.is_independent(sub):
                out.add(sub)
    return frozenset(out)


def placing_triangulation(A: PointConfiguration, order: tuple[int, ...] | None = None) -> frozenset[Simplex]:
    """The placing triangulation for the given insertion order (default: index order).

    Points are placed one at a time; a point outside the current hull is joined to every
    boundary facet it sees (strictly beyond the facet's hyperplane); a point inside the
    current hull is not used (De Loera-Rambau-Santos, Lemma 4.3.2).  With the default order
    this is the lexicographic placing triangulation.
    """
    A.require_full_dimension("a triangulation")
    order = tuple(range(A.n)) if order is None else order
    d = A.d
    first: list[int] = []
    rest: list[int] = []
    for i in order:
        if len(first) < d + 1 and A.is_independent((*first, i)):
            first.append(i)
        else:
            rest.append(i)
    simplices: set[Simplex] = {tuple(sorted(first))}
    # boundary facets: facet -> opposite vertex of its unique simplex
    boundary: dict[Simplex, int] = {}
    s0 = tuple(sorted(first))
    for v in s0:
        boundary[tuple(x for x in s0 if x != v)] = v
    for p in rest:
        visible = []
        for facet, opp in boundary.items():
            o_in = A.orientation((*facet, opp))
            o_p = A.orientation((*facet, p))
            if o_p != 0 and o_p == -o_in:
                visible.append(facet)
        if not visible:
            continue
        for facet in visible:
            del boundary[facet]
            new = tuple(sorted((*facet, p)))
            simplices.add(new)
            for v in facet:
                sub = tuple(sorted(x for x in new if x != v))
                if sub in boundary:
                    del boundary[sub]
                else:
                    boundary[sub] = v
    return frozenset(simplices)


@lru_cache(maxsize=256)
def hull_volume(A: PointConfiguration) -> Fraction:
    """Normalized volume ``d! vol(conv A)``, exactly (sum over a placing triangulation)."""
    return sum((A.normalized_volume(s) for s in placing_triangulation(A)), Fraction(0))
