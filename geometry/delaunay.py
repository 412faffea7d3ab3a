"""The Delaunay triangulation, computed in floating point and certified exactly.

The Delaunay subdivision of ``A`` is the regular subdivision for the heights ``|a|^2``:
its cells are the point sets on spheres with no point of ``A`` strictly inside.  In
general position (no ``d+2`` points on a sphere) it is a triangulation.  The
combinatorics come from :class:`scipy.spatial.Delaunay` (qhull, floats); the answer is
then checked exactly: it must be a valid triangulation (:meth:`Triangulation.check`) and
every simplex must have an empty circumsphere (exact in-sphere predicate, integer
lifting determinants).  If qhull's answer fails the check, the Delaunay simplices are
recomputed by brute force, exactly.

Degenerate input (cospherical points) has non-simplicial Delaunay cells.  By default each
such cell is replaced by its placing triangulation in index order (the same order in every
cell, so shared faces agree): this is the regular triangulation for the heights
``|a|^2 + ε·ω`` with ``ω`` the placing heights, a *Delaunay refinement*; with
``degenerate="raise"`` a :class:`~geometry.errors.NotInGeneralPosition` naming ``d+2``
cospherical points is raised instead.  Tajima-Imai §4.2 (Figs. 5-7) compare Delaunay
triangulations of random points in the cube with optimal ones.

Examples
--------
>>> from geometry.configuration import PointConfiguration
>>> A = PointConfiguration([[0, 0], [4, 0], [0, 3], [5, 4], [2, 1]])
>>> delaunay_triangulation(A).sorted_simplices()
[[0, 1, 4], [0, 2, 4], [1, 3, 4], [2, 3, 4]]
>>> sq = PointConfiguration([[0, 0], [1, 0], [0, 1], [1, 1]])
>>> delaunay_triangulation(sq).sorted_simplices()
[[0, 1, 2], [1, 2, 3]]
>>> delaunay_triangulation(sq, degenerate="raise")  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
geometry.errors.NotInGeneralPosition: cospherical points 0 (0, 0), 1 (1, 0), 2 (0, 1), 3 (1, 1): ...
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from typing import Literal

import numpy as np

from geometry.circuits import det_stack
from geometry.configuration import PointConfiguration, Simplex
from geometry.errors import InvalidConfiguration, NotInGeneralPosition, SolverFailed
from geometry.hull import placing_triangulation
from geometry.predicates import combinations_array, orientations
from geometry.triangulation import Triangulation

__all__ = ["delaunay_cells", "delaunay_triangulation", "in_sphere"]

_BLOCK = 1_000_000


# ---------------------------------------------------------------------- exact in-sphere
def _lift_array(A: PointConfiguration) -> np.ndarray:
    """Integer coordinates, int64 when the in-sphere determinants provably fit."""
    d = A.d
    D = max(A.max_abs_coordinate, 1)
    bound = math.factorial(d + 1) * D**d * d * D * D
    dtype: type = np.int64 if bound < 2**62 else object
    return np.array(A.integer_points, dtype=dtype)


def _in_sphere_pairs(A: PointConfiguration, S: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """Signs (+1 inside, 0 on, -1 outside) of point ``pts[r]`` against the sphere of ``S[r]``.

    The point ``p`` is strictly inside the circumsphere of ``s`` iff
    ``(-1)^d chi(s) det[v_i - p, |v_i - p|^2] > 0`` (lifting map onto the paraboloid).
    """
    k, d = S.shape[0], A.d
    if k == 0:
        return np.zeros(0, dtype=np.int8)
    P = _lift_array(A)
    chi = orientations(A, S)
    diff = P[S] - P[pts][:, None, :]  # (k, d+1, d)
    sq = (diff * diff).sum(axis=2)  # (k, d+1)
    M = np.concatenate([diff, sq[..., None]], axis=2)
    sgn = np.sign(det_stack(M)).astype(np.int8) * chi
    return sgn if d % 2 == 0 else -sgn


def _sphere_table(A: PointConfiguration, simplices: Sequence[Simplex]) -> np.ndarray:
    """In-sphere signs of every point against every simplex, shape ``(m, n)``."""
    m, n = len(simplices), A.n
    S = np.array(simplices, dtype=np.intp).reshape(m, A.d + 1)
    out = np.empty((m, n), dtype=np.int8)
    step = max(1, _BLOCK // max(n * (A.d + 1) ** 2, 1))
    for r0 in range(0, m, step):
        block = S[r0 : r0 + step]
        rows = np.repeat(block, n, axis=0)
        pts = np.tile(np.arange(n, dtype=np.intp), block.shape[0])
        out[r0 : r0 + step] = _in_sphere_pairs(A, rows, pts).reshape(block.shape[0], n)
    return out


def in_sphere(A: PointConfiguration, simplex: Sequence[int], p: int) -> int:
    """Exact position of point ``p`` relative to the circumsphere of a d-simplex.

    Returns ``+1`` (strictly inside), ``0`` (on the sphere) or ``-1`` (strictly outside).

    Examples
    --------
    >>> from geometry.configuration import PointConfiguration
    >>> A = PointConfiguration([[0, 0], [2, 0], [0, 2], [2, 2], [1, 1], [3, 3]])
    >>> in_sphere(A, (0, 1, 2), 4), in_sphere(A, (0, 1, 2), 3), in_sphere(A, (0, 1, 2), 5)
    (1, 0, -1)
    """
    s = tuple(sorted(int(i) for i in simplex))
    if len(s) != A.d + 1 or len(set(s)) != len(s) or not all(0 <= i < A.n for i in s):
        raise InvalidConfiguration(f"{tuple(simplex)} is not a d-simplex of {A.n} points in R^{A.d}")
    if A.orientation(s) == 0:
        raise InvalidConfiguration(f"simplex {s} is degenerate: its points are affinely dependent")
    if isinstance(p, bool) or not 0 <= int(p) < A.n:
        raise InvalidConfiguration(f"point {p!r} is not a point index in 0..{A.n - 1}")
    return int(_in_sphere_pairs(A, np.array([s], dtype=np.intp), np.array([int(p)], dtype=np.intp))[0])


# ---------------------------------------------------------------------- local Delaunay
def _adjacent(T: Sequence[Simplex]) -> list[tuple[int, int, int]]:
    """``(i, j, v)``: simplices ``i, j`` share a facet and ``v`` is the vertex of ``j`` off it."""
    first: dict[Simplex, int] = {}
    out = []
    for j, s in enumerate(T):
        for k in range(len(s)):
            f = s[:k] + s[k + 1 :]
            i = first.pop(f, None)
            if i is None:
                first[f] = j
            else:
                out.append((i, j, s[k]))
    return out


def _local_signs(
    A: PointConfiguration, T: Sequence[Simplex]
) -> tuple[list[tuple[int, int, int]], np.ndarray]:
    """For each pair of adjacent simplices, the in-sphere sign of the far vertex."""
    adj = _adjacent(T)
    S = np.array([T[i] for i, _, _ in adj], dtype=np.intp).reshape(len(adj), A.d + 1)
    pts = np.array([v for _, _, v in adj], dtype=np.intp)
    return adj, _in_sphere_pairs(A, S, pts)


def _certify(A: PointConfiguration, T: Triangulation) -> set[frozenset[int]] | None:
    """The Delaunay cells if ``T`` is a Delaunay refinement, else ``None``.

    ``T`` must be valid, fine, and locally Delaunay at every interior facet (the far vertex
    not strictly inside the circumsphere).  By the Delaunay lemma (the lifted surface is
    locally convex over the convex domain ``conv(A)``, hence convex) every circumsphere is
    then empty of points of ``A``; the cells are the classes of simplices joined through
    facets whose far vertex lies on the sphere.
    """
    if not T.is_fine() or not T.check().valid:
        return None
    S = sorted(T.simplices)
    adj, sg = _local_signs(A, S)
    if (sg > 0).any():
        return None
    return _merge_cells(S, [(i, j) for (i, j, _), g in zip(adj, sg.tolist(), strict=True) if g == 0])


# ---------------------------------------------------------------------- cells
def _merge_cells(S: Sequence[Simplex], pairs: Sequence[tuple[int, int]]) -> set[frozenset[int]]:
    """Union of the vertex sets of simplices joined through cospherical adjacencies."""
    parent = list(range(len(S)))

    def find(x: int) -> int:
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    for i, j in pairs:
        ri, rj = find(i), find(j)
        if ri != rj:
            parent[ri] = rj
    groups: dict[int, set[int]] = {}
    for k, s in enumerate(S):
        groups.setdefault(find(k), set()).update(s)
    return {frozenset(g) for g in groups.values()}


def _refine(A: PointConfiguration, cells: set[frozenset[int]]) -> Triangulation:
    """Each cell with more than ``d+1`` points replaced by its placing triangulation."""
    simplices: set[Simplex] = set()
    for c in cells:
        pts = sorted(c)
        if len(pts) == A.d + 1:
            simplices.add(tuple(pts))
            continue
        sub = A.subconfiguration(pts)
        for s in placing_triangulation(sub):
            simplices.add(tuple(sorted(pts[i] for i in s)))
    return Triangulation._trusted(A, frozenset(simplices))


def _bruteforce_delaunay(A: PointConfiguration) -> list[Simplex]:
    """All d-simplices with no point strictly inside their circumsphere (exact, slow)."""
    out: list[Simplex] = []
    for block in combinations_array(A.n, A.d + 1, chunk=max(1, _BLOCK // max(A.n * 16, 1))):
        chi = orientations(A, block)
        live = block[chi != 0]
        if live.shape[0] == 0:
            continue
        table = _sphere_table(A, [tuple(int(x) for x in r) for r in live])
        ok = ~(table > 0).any(axis=1)
        out.extend(tuple(int(x) for x in r) for r in live[ok])
    return out


def _scipy_delaunay(A: PointConfiguration) -> list[Simplex] | None:
    try:
        from scipy.spatial import Delaunay, QhullError
    except ImportError:  # pragma: no cover
        return None
    X = np.array(A.integer_points, dtype=float)
    try:
        tri = Delaunay(X)
    except (QhullError, ValueError):
        return None
    return [tuple(sorted(int(v) for v in s)) for s in tri.simplices]


def _from_qhull(A: PointConfiguration) -> tuple[set[frozenset[int]], Triangulation] | None:
    """qhull's simplices, merged into cells and refined, then certified exactly."""
    cand = _scipy_delaunay(A)
    if not cand:
        return None
    S = sorted(set(cand))
    chi = orientations(A, np.array(S, dtype=np.intp))
    S = [s for s, c in zip(S, chi.tolist(), strict=True) if c != 0]
    if not S:
        return None
    # qhull triangulates cospherical cells facet by facet, not always consistently: merge
    # its simplices into cells first and triangulate each cell by placing
    adj, sg = _local_signs(A, S)
    groups = _merge_cells(S, [(i, j) for (i, j, _), g in zip(adj, sg.tolist(), strict=True) if g == 0])
    T = (
        Triangulation._trusted(A, frozenset(S))
        if all(len(c) == A.d + 1 for c in groups)
        else _refine(A, groups)
    )
    cells = _certify(A, T)
    if cells is None:
        return None
    if cells != groups:
        T = _refine(A, cells)
        if _certify(A, T) != cells:
            return None
    return cells, T


def _subdivision(A: PointConfiguration) -> tuple[set[frozenset[int]], Triangulation]:
    """The Delaunay cells and their placing refinement, exactly checked."""
    A.require_full_dimension("the Delaunay triangulation")
    if A.d == 1:
        order = sorted(range(A.n), key=lambda i: A.points[i])
        cells = {frozenset(p) for p in itertools.pairwise(order)}
        return cells, _refine(A, cells)
    found = _from_qhull(A)
    if found is not None:
        return found
    S = _bruteforce_delaunay(A)
    table = _sphere_table(A, S)
    cells = {frozenset(int(i) for i in np.flatnonzero(table[r] == 0)) | frozenset(s) for r, s in enumerate(S)}
    T = _refine(A, cells)
    if _certify(A, T) != cells:  # pragma: no cover - the exact construction is a triangulation
        raise SolverFailed(f"the exact Delaunay refinement failed its check: {T.check().reason}")
    return cells, T


# ---------------------------------------------------------------------- public API
def delaunay_cells(A: PointConfiguration) -> frozenset[frozenset[int]]:
    """The cells of the Delaunay subdivision (point sets on empty spheres), exactly.

    Examples
    --------
    >>> from geometry.configuration import PointConfiguration
    >>> A = PointConfiguration([[0, 0], [1, 0], [0, 1], [1, 1], [3, 0]])
    >>> sorted(sorted(c) for c in delaunay_cells(A))
    [[0, 1, 2, 3], [1, 3, 4]]
    """
    return frozenset(_subdivision(A)[0])


def delaunay_triangulation(
    A: PointConfiguration, degenerate: Literal["refine", "raise"] = "refine"
) -> Triangulation:
    """The Delaunay triangulation of ``A``, certified exactly.

    Parameters
    ----------
    A : PointConfiguration
        Full-dimensional, any ``d`` (qhull for ``d >= 2``).
    degenerate : {"refine", "raise"}
        With cospherical points: return the placing refinement of the Delaunay subdivision
        (a regular triangulation whose simplices all have empty circumspheres), or raise.

    Returns
    -------
    Triangulation
        Valid (exact check), fine, and locally Delaunay at every interior facet, so that
        no point of ``A`` lies strictly inside any circumsphere.

    Raises
    ------
    NotInGeneralPosition
        With ``degenerate="raise"`` when some ``d+2`` points lie on an empty sphere.
    SolverFailed
        If no exactly verified answer could be produced (not expected).
    """
    if degenerate not in ("refine", "raise"):
        raise InvalidConfiguration(f"degenerate must be 'refine' or 'raise', got {degenerate!r}")
    cells, T = _subdivision(A)
    big = sorted((c for c in cells if len(c) > A.d + 1), key=sorted)
    if big and degenerate == "raise":
        c = sorted(big[0])
        pts = ", ".join(f"{i} {A.point_string(i)}" for i in c)
        raise NotInGeneralPosition(
            f"cospherical points {pts}: the Delaunay subdivision has a cell with {len(c)} > d+1 = "
            f"{A.d + 1} points, so it is not a triangulation",
            witness=tuple(c[: A.d + 2]),
        )
    return T
