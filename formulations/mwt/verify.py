"""Fast exact check that a set of triangles is a spanning triangulation of a planar point set.

For ``10^6`` points a pairwise intersection test is out of the question; instead
:func:`check_triangulation` checks, in vectorized exact integer arithmetic,

1. every triangle is positively oriented (counter-clockwise, non-degenerate);
2. every directed edge ``u -> v`` of a triangle occurs at most once;
3. every directed edge either has its reverse ``v -> u`` (an interior edge shared by two
   triangles on opposite sides) or is a counter-clockwise edge of the convex hull, and every
   hull edge occurs;
4. every point is a vertex of some triangle; the number of triangles is ``2n - h - 2``;
5. the sum of the doubled signed areas equals the doubled area of the hull.

Why this suffices: let ``N(x)`` count the triangles containing a generic point ``x``.  By
(1)-(3), crossing an edge at a generic point removes one triangle and adds one, except at
hull edges, where ``N`` drops from the inside to ``0`` outside.  So ``N = 1`` on the
interior of the hull: the triangles tile ``conv(A)``.  A point of ``A`` that is a vertex of
one triangle (4) cannot lie in the closure of another triangle other than as its vertex,
since the triangles incident to it would then overlap that one.  Hence the triangles form a
triangulation using every point.  (5) and the count in (4) are redundant consistency checks.

Examples
--------
>>> import numpy as np
>>> P = np.array([[0, 0], [2, 0], [2, 2], [0, 2], [1, 1]])
>>> T = np.array([[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]])
>>> check_triangulation(P, T, np.array([0, 1, 2, 3]))
(True, 'ok')
>>> check_triangulation(P, T[:3], np.array([0, 1, 2, 3]))[1]
'directed edge 3 -> 4 of a triangle is unmatched: 2n - h - 2 = 4 triangles expected'
"""

from __future__ import annotations

import numpy as np

from formulations.mwt.exact import cross

__all__ = ["check_triangulation"]


def _exact_sum_abs(det: np.ndarray) -> int:
    """Exact ``sum |det|`` as a Python int: int64 entries are split into 32-bit halves whose
    int64 sums cannot overflow (fewer than ``2^30`` terms), object entries summed directly.

    >>> _exact_sum_abs(np.array([2**62, -(2**62), 3], dtype=np.int64)) == 2**63 + 3
    True
    """
    if det.dtype != np.int64 or det.size >= 2**30 or (det.size and int(det.min()) == -(2**63)):
        return sum(abs(int(x)) for x in det.tolist())
    a = np.abs(det)
    lo = int((a & 0xFFFFFFFF).sum())
    hi = int((a >> 32).sum())
    return (hi << 32) + lo


def check_triangulation(
    P: np.ndarray, tri: np.ndarray, hull: np.ndarray, use_kernels: bool | None = None
) -> tuple[bool, str]:
    """Decide exactly whether ``tri`` is a spanning triangulation of the points ``P``.

    Parameters
    ----------
    P : (n, 2) integer coordinates
    tri : (T, 3) point indices (any vertex order)
    hull : counter-clockwise convex hull vertex indices (verified exactly by the caller)
    use_kernels : bool, optional
        Conditions (1)-(4) by the parallel compiled kernel
        (:func:`formulations.mwt.kernels_par.triangulation_check`: per point, the directed
        edges leaving it and their reverses, no sort) where it is exact; default
        :func:`formulations.mwt.kernels.auto` on the number of triangles.  The verdict is
        the same; a failure may name another offending edge.

    Returns
    -------
    (bool, str)
        ``(True, "ok")`` or ``(False, reason)`` naming the offending triangle, edge or point.
    """
    n = P.shape[0]
    tri = np.asarray(tri, dtype=np.int64).reshape(-1, 3)
    h = hull.size
    T = tri.shape[0]
    if T == 0:
        return False, "no triangles"
    if tri.min() < 0 or tri.max() >= n:
        return False, "a triangle has a vertex index out of range"
    from formulations.mwt import kernels

    if kernels.choose(P, T, use_kernels) and h >= 3:
        return _check_kernel(P, tri, hull)
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    det = cross(P[b, 0] - P[a, 0], P[b, 1] - P[a, 1], P[c, 0] - P[a, 0], P[c, 1] - P[a, 1])
    if (det == 0).any():
        t = tri[int(np.flatnonzero(det == 0)[0])].tolist()
        return False, f"triangle {t} is degenerate (collinear vertices)"
    neg = det < 0
    tri = tri.copy()
    tri[neg, 1], tri[neg, 2] = tri[neg, 2].copy(), tri[neg, 1].copy()
    u = np.concatenate([tri[:, 0], tri[:, 1], tri[:, 2]])
    v = np.concatenate([tri[:, 1], tri[:, 2], tri[:, 0]])
    keys = u * n + v
    sk = np.sort(keys)
    dup = np.flatnonzero(sk[1:] == sk[:-1])
    if dup.size:
        k = int(sk[dup[0]])
        return False, f"directed edge {k // n} -> {k % n} occurs in two triangles (overlap)"
    rev = v * n + u
    pos = np.searchsorted(sk, rev)
    pos[pos >= sk.size] = 0
    has_rev = sk[pos] == rev
    hk = hull.astype(np.int64) * n + np.roll(hull, -1).astype(np.int64)
    hs = np.sort(hk)
    hp = np.searchsorted(hs, keys)
    hp[hp >= hs.size] = 0
    is_hull = hs[hp] == keys
    bad = ~(has_rev | is_hull)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        return False, (
            f"directed edge {int(u[i])} -> {int(v[i])} of a triangle is unmatched: "
            f"2n - h - 2 = {2 * n - h - 2} triangles expected"
        )
    if int(is_hull.sum()) != h:
        return False, f"only {int(is_hull.sum())} of the {h} hull edges are triangle edges"
    used = np.zeros(n, dtype=bool)
    used[tri.ravel()] = True
    if not used.all():
        i = int(np.flatnonzero(~used)[0])
        return False, f"point {i} is not a vertex of any triangle (not spanning)"
    return _count_and_area(P, T, hull, _exact_sum_abs(det))


def _count_and_area(P: np.ndarray, T: int, hull: np.ndarray, area: int) -> tuple[bool, str]:
    """Conditions (4, the count) and (5) of :func:`check_triangulation`."""
    n, h = P.shape[0], hull.size
    if 2 * n - h - 2 != T:
        return False, f"{T} triangles, but a spanning triangulation has 2n - h - 2 = {2 * n - h - 2}"
    H = P[hull]
    x0, y0 = int(H[0, 0]), int(H[0, 1])
    hull_area = 0
    for k in range(1, h - 1):
        hull_area += (int(H[k, 0]) - x0) * (int(H[k + 1, 1]) - y0) - (int(H[k, 1]) - y0) * (
            int(H[k + 1, 0]) - x0
        )
    if area != hull_area:
        return False, f"total doubled area {area} differs from the hull's {hull_area}"
    return True, "ok"


def _check_kernel(P: np.ndarray, tri: np.ndarray, hull: np.ndarray) -> tuple[bool, str]:
    """:func:`check_triangulation` with conditions (1)-(4) compiled (same verdict)."""
    from formulations.mwt import kernels_par as kp

    n, h = P.shape[0], hull.size
    nxt = np.full(n, -1, dtype=np.int64)
    nxt[hull] = np.roll(hull, -1)
    code, a, b, nhull, lo, hi = (int(x) for x in kp.triangulation_check(P, tri, nxt))
    if code == kp.DEGENERATE:
        return False, f"triangle {tri[a].tolist()} is degenerate (collinear vertices)"
    if code == kp.DUPLICATE:
        return False, f"directed edge {a} -> {b} occurs in two triangles (overlap)"
    if code == kp.UNMATCHED:
        return False, (
            f"directed edge {a} -> {b} of a triangle is unmatched: "
            f"2n - h - 2 = {2 * n - h - 2} triangles expected"
        )
    if nhull != h:
        return False, f"only {nhull} of the {h} hull edges are triangle edges"
    if code == kp.UNUSED:
        return False, f"point {a} is not a vertex of any triangle (not spanning)"
    return _count_and_area(P, tri.shape[0], hull, (hi << 32) + lo)
