"""The LP/IP over the empty triangles of a region (Dantzig-Hoffman-Hu; Yousefi-Young (1.2)).

For a region ``R`` (a face of the skeleton, possibly with holes, or the whole hull) and a
list of empty triangles inside it, one column per triangle and one row per edge ``e``
used by a triangle:

* ``e`` a diagonal of ``R``: ``sum_{t in left(e)} x_t - sum_{t in right(e)} x_t = 0``;
* ``e`` on the boundary of ``R`` with ``R`` on the left of the half-edge ``a -> b``:
  ``sum`` of the triangles on that side ``= 1`` (both sides for a dangling edge).

This is Yousefi-Young's form (1.2) of LP (1.1).  The cost of a triangle is the sum of
``|e|/2`` over its diagonals (boundary edges are fixed).  HiGHS solves the LP; when its
optimum is not integral, the IP (``mip_rel_gap = 0``).  A 0/1 solution of these rows is a
triangulation of ``R`` using all its points (the covering number is constant across every
diagonal and 1 along the boundary; the triangles are empty, so every point is a vertex).

Examples
--------
>>> import numpy as np
>>> P = np.array([[0, 0], [4, 0], [4, 4], [0, 4], [2, 1]])
>>> T = np.array([[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4], [0, 2, 3]])
>>> r = solve_region(P, T, np.array([[0, 1], [1, 2], [2, 3], [3, 0]]))
>>> sorted(map(sorted, r.triangles.tolist())), r.lp_integral
([[0, 1, 4], [0, 3, 4], [1, 2, 4], [2, 3, 4]], True)
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from fractions import Fraction

import highspy
import numpy as np
from scipy.sparse import csc_matrix

from formulations.mwt.exact import sqdist
from geometry.errors import SolverFailed

__all__ = ["RegionSolution", "certify_region", "region_model", "solve_region"]

_TOL = 1e-6


@dataclass
class RegionSolution:
    """Solution of :func:`solve_region`.

    Attributes
    ----------
    triangles : (k, 3) chosen triangles
    value : float objective (sum of the diagonal lengths)
    lp_value : float LP relaxation optimum
    lp_integral : the LP optimum was integral (no branching)
    mip_nodes : branch-and-bound nodes used by HiGHS (0 when the LP was integral)
    columns, rows : model size
    seconds : wall time
    """

    triangles: np.ndarray
    value: float
    lp_value: float
    lp_integral: bool
    mip_nodes: int
    columns: int
    rows: int
    seconds: float
    lp_x: np.ndarray
    row_dual: np.ndarray | None = None


def region_model(
    P: np.ndarray, tri: np.ndarray, boundary: np.ndarray, lengths: dict[int, float] | None = None
) -> tuple[np.ndarray, csc_matrix, np.ndarray]:
    """Cost vector, constraint matrix (rows = edges) and right-hand sides of the region LP.

    Parameters
    ----------
    P : integer coordinates
    tri : (T, 3) counter-clockwise empty triangles inside the region
    boundary : (b, 2) boundary half-edges ``a -> b`` with the region on their left
    """
    n = P.shape[0]
    T = tri.shape[0]
    u = np.concatenate([tri[:, 0], tri[:, 1], tri[:, 2]]).astype(np.int64)
    v = np.concatenate([tri[:, 1], tri[:, 2], tri[:, 0]]).astype(np.int64)
    col = np.tile(np.arange(T), 3)
    lo, hi = np.minimum(u, v), np.maximum(u, v)
    ukeys, inv = np.unique(lo * n + hi, return_inverse=True)
    sign = np.where(u < v, 1.0, -1.0)  # +1: triangle on the left of min -> max
    bkeys = boundary[:, 0].astype(np.int64) * n + boundary[:, 1]
    bset_dir = np.sort(bkeys)
    # boundary rows: one per boundary half-edge (a -> b, region on the left)
    uv = u * n + v
    pos = np.searchsorted(bset_dir, uv)
    pos[pos >= bset_dir.size] = 0
    on_b = bset_dir[pos] == uv
    und_b = np.unique(
        np.minimum(boundary[:, 0], boundary[:, 1]).astype(np.int64) * n
        + np.maximum(boundary[:, 0], boundary[:, 1])
    )
    e_is_b = np.isin(ukeys, und_b)
    # diagonal rows
    m = ukeys.size
    diag = ~e_is_b[inv]
    r1 = inv[diag]
    c1 = col[diag]
    s1 = sign[diag]
    # boundary rows: index them after the diagonal rows
    rows_b = np.searchsorted(bset_dir, uv[on_b])
    r2 = m + rows_b
    c2 = col[on_b]
    s2 = np.ones(r2.size)
    nrows = m + bset_dir.size
    A = csc_matrix(
        (np.concatenate([s1, s2]), (np.concatenate([r1, r2]), np.concatenate([c1, c2]))), shape=(nrows, T)
    )
    rhs = np.zeros(nrows)
    rhs[m:] = 1.0
    # drop empty diagonal rows of boundary edges
    used = np.zeros(nrows, dtype=bool)
    used[np.concatenate([r1, r2])] = True
    used[m:] = True
    keep = np.flatnonzero(used)
    A = A[keep]
    rhs = rhs[keep]
    # costs: |e|/2 for diagonals
    L = np.sqrt(np.asarray(sqdist(P, (ukeys // n).astype(np.intp), (ukeys % n).astype(np.intp)), dtype=float))
    cost = np.zeros(T)
    np.add.at(cost, col[diag], L[inv[diag]] / 2)
    return cost, A.tocsc(), rhs


def _highs(
    cost: np.ndarray, A: csc_matrix, rhs: np.ndarray, integer: bool, time_limit: float | None = None
) -> tuple[highspy.Highs, np.ndarray]:
    h = highspy.Highs()
    h.setOptionValue("output_flag", False)
    if integer:
        h.setOptionValue("mip_rel_gap", 0.0)
        h.setOptionValue("mip_abs_gap", 0.0)
    if time_limit is not None:
        h.setOptionValue("time_limit", float(time_limit))
    lp = highspy.HighsLp()
    lp.num_col_ = A.shape[1]
    lp.num_row_ = A.shape[0]
    lp.col_cost_ = cost
    lp.col_lower_ = np.zeros(A.shape[1])
    lp.col_upper_ = np.ones(A.shape[1])
    lp.row_lower_ = rhs
    lp.row_upper_ = rhs
    lp.a_matrix_.format_ = highspy.MatrixFormat.kColwise
    lp.a_matrix_.start_ = A.indptr
    lp.a_matrix_.index_ = A.indices
    lp.a_matrix_.value_ = A.data
    if integer:
        lp.integrality_ = [highspy.HighsVarType.kInteger] * A.shape[1]
    h.passModel(lp)
    h.run()
    st = h.getModelStatus()
    if st != highspy.HighsModelStatus.kOptimal:
        raise SolverFailed(f"HiGHS returned {h.modelStatusToString(st)} on a region model")
    x = np.asarray(h.getSolution().col_value, dtype=float)
    return h, x


def solve_region(
    P: np.ndarray,
    tri: np.ndarray,
    boundary: np.ndarray,
    lp_only: bool = False,
    time_limit: float | None = None,
) -> RegionSolution:
    """Minimum weight triangulation of a region over the given empty triangles (LP, then IP)."""
    t0 = time.perf_counter()
    cost, A, rhs = region_model(P, tri, boundary)
    h, x = _highs(cost, A, rhs, integer=False, time_limit=time_limit)
    lp_value = float(h.getInfo().objective_function_value)
    y = np.asarray(h.getSolution().row_dual, dtype=float)
    integral = bool(np.all((x < _TOL) | (x > 1 - _TOL)))
    nodes = 0
    xs = x
    if not integral and not lp_only:
        h2, xs = _highs(cost, A, rhs, integer=True, time_limit=time_limit)
        nodes = int(h2.getInfo().mip_node_count)
    chosen = xs > 0.5
    value = float(cost[chosen].sum())
    return RegionSolution(
        triangles=tri[chosen] if (integral or not lp_only) else tri[:0],
        value=value,
        lp_value=lp_value,
        lp_integral=integral,
        mip_nodes=nodes,
        columns=A.shape[1],
        rows=A.shape[0],
        seconds=time.perf_counter() - t0,
        lp_x=x,
        row_dual=y,
    )


_BITS = 40


def _diagonal_sums(P: np.ndarray, tri: np.ndarray, boundary: np.ndarray) -> tuple[list[int], list[int]]:
    """Per triangle, ``sum isqrt(q_e 4^BITS)`` over its diagonals ``e`` (squared length
    ``q_e``, exact integers) and the same sum rounded up: ``2^BITS`` times a lower and an
    upper bound of twice its cost in :func:`region_model`."""
    bnd = {(min(int(a), int(b)), max(int(a), int(b))) for a, b in boundary.tolist()}
    lo: list[int] = []
    hi: list[int] = []
    cache: dict[tuple[int, int], tuple[int, int]] = {}
    for t in tri.tolist():
        sl = sh = 0
        for a, b in ((t[0], t[1]), (t[1], t[2]), (t[2], t[0])):
            e = (min(a, b), max(a, b))
            if e in bnd:
                continue
            got = cache.get(e)
            if got is None:
                dx = int(P[e[0], 0]) - int(P[e[1], 0])
                dy = int(P[e[0], 1]) - int(P[e[1], 1])
                q = (dx * dx + dy * dy) << (2 * _BITS)
                r = math.isqrt(q)
                got = cache[e] = (r, r if r * r == q else r + 1)
            sl += got[0]
            sh += got[1]
        lo.append(sl)
        hi.append(sh)
    return lo, hi


def certify_region(
    P: np.ndarray,
    tri: np.ndarray,
    boundary: np.ndarray,
    chosen: np.ndarray,
    row_dual: np.ndarray | None = None,
) -> tuple[Fraction, Fraction]:
    """Rigorous bounds ``(lb, ub)``: ``lb <=`` the minimum weight of a triangulation of the
    region with the triangles ``tri`` (the optimum of its LP, hence of its IP), ``ub >=``
    the weight of the triangles ``chosen`` (diagonals only, as in :func:`region_model`).

    For any row multipliers ``y`` and ``0 <= x <= 1`` with ``A x = b``:
    ``c x >= y b + sum_j min(0, c_j - a_j y)``; ``y`` are HiGHS' duals rounded to
    multiples of ``2^-40`` (any ``y`` gives a valid bound, good duals a tight one) and ``c_j``
    is replaced by a lower bound from integer square roots of the exact squared lengths.
    All arithmetic is in integers.  ``row_dual`` are the duals of the LP of
    :func:`region_model` on the same arguments (solved here if not given).

    Examples
    --------
    >>> P = np.array([[0, 0], [4, 0], [4, 4], [0, 4], [2, 1]])
    >>> T = np.array([[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4], [0, 2, 3]])
    >>> B = np.array([[0, 1], [1, 2], [2, 3], [3, 0]])
    >>> r = solve_region(P, T, B)
    >>> lb, ub = certify_region(P, T, B, r.triangles)
    >>> lb <= ub and float(ub - lb) < 1e-9
    True
    """
    cost, A, rhs = region_model(P, tri, boundary)
    if row_dual is None:
        h, _ = _highs(cost, A, rhs, integer=False)
        row_dual = np.asarray(h.getSolution().row_dual, dtype=float)
    y = np.nan_to_num(np.asarray(row_dual, dtype=float), nan=0.0, posinf=0.0, neginf=0.0)
    if y.shape != (A.shape[0],):
        raise ValueError(f"{y.size} duals for {A.shape[0]} rows")
    q = [round(float(v) * 2.0**_BITS) for v in y]  # multipliers q / 2^BITS
    lo, _ = _diagonal_sums(P, tri, boundary)
    # 2^(BITS+1) lb = 2 sum q_i b_i + sum_j min(0, lo_j - 2 (A^T q)_j), with 2 c_j >= lo_j / 2^BITS
    total = 2 * sum(qi * round(b) for qi, b in zip(q, rhs.tolist(), strict=True) if qi)
    indptr, indices, data = A.indptr, A.indices, A.data
    for j in range(A.shape[1]):
        aty = 0
        for k in range(indptr[j], indptr[j + 1]):
            aty += q[indices[k]] * int(data[k])
        r = lo[j] - 2 * aty
        if r < 0:
            total += r
    _, hi = _diagonal_sums(P, np.asarray(chosen).reshape(-1, 3), boundary)
    return Fraction(total, 2 ** (_BITS + 1)), Fraction(sum(hi), 2 ** (_BITS + 1))
