"""The O(k^3) dynamic program for the minimum weight triangulation of simple polygons.

Klincsek (1980), Gilbert (1979); Yousefi-Young §1.  ``W[i, j]`` is the least total length
of the diagonals triangulating the sub-polygon ``v_i .. v_j``; ``W[i, j] = |v_i v_j| +
min_m (W[i, m] + W[m, j])`` over the allowed chords.  Only chords in the allowed set (the
candidate edges not proved out and lying inside the face) are used; a triangle whose three
sides are chords of a simple polygon lies inside it, and the faces handed to the DP contain
no points, so every triangle used is empty.

Faces of equal size are solved together: one vectorized DP over a ``(faces, k, k)`` array,
``k`` Python iterations (one per gap ``j - i``).

Float error: every ``W`` is a sum of at most ``k - 3`` lengths, each a correctly rounded
square root of an exact integer, so for every triangulation the computed cost is within
relative ``gamma = (k + 2) u`` (``u = 2^-53``) of its true cost; the DP answer is therefore
within ``2 gamma`` (relative) of the optimum.  :func:`triangulate_polygons` returns this
bound per face.

Examples
--------
>>> import numpy as np
>>> P = np.array([[0, 0], [10, 0], [12, 5], [5, 9], [-2, 5]])
>>> poly = np.arange(5)
>>> ii, jj = np.triu_indices(5, 2)
>>> keep = ~((ii == 0) & (jj == 4))
>>> ii, jj = ii[keep], jj[keep]
>>> L = np.sqrt(((P[ii] - P[jj]) ** 2).sum(1))
>>> tri, cost, err = triangulate_polygons([poly], np.zeros(ii.size, int), ii, jj, L)
>>> sorted(map(sorted, tri.tolist()))
[[0, 1, 3], [0, 3, 4], [1, 2, 3]]
>>> round(float(cost[0]), 6)
20.59126
"""

from __future__ import annotations

import numpy as np

from geometry.errors import SolverFailed

__all__ = ["triangulate_polygons", "triangulate_polygons_csr"]

_U = 2.0**-53


def triangulate_polygons(
    polys: list[np.ndarray],
    diag_face: np.ndarray,
    diag_i: np.ndarray,
    diag_j: np.ndarray,
    diag_len: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Minimum weight triangulations of simple polygons with allowed diagonals.

    Parameters
    ----------
    polys : list of int arrays
        Vertex ids of each polygon, counter-clockwise.
    diag_face, diag_i, diag_j, diag_len : arrays
        Allowed diagonals: polygon index, positions ``i < j`` in that polygon (not
        adjacent), float length.

    Returns
    -------
    tri : (T, 3) counter-clockwise triangles (vertex ids)
    cost : (F,) float total diagonal length per polygon
    err : (F,) float bound on ``|cost - optimum|``

    Raises
    ------
    SolverFailed
        If a polygon has no triangulation with the allowed diagonals.
    """
    sizes = np.array([p.size for p in polys], dtype=np.int64)
    ptr = np.zeros(len(polys) + 1, dtype=np.int64)
    np.cumsum(sizes, out=ptr[1:])
    verts = np.concatenate(polys) if polys else np.zeros(0, dtype=np.int64)
    return triangulate_polygons_csr(ptr, verts, diag_face, diag_i, diag_j, diag_len)


def triangulate_polygons_csr(
    ptr: np.ndarray,
    verts: np.ndarray,
    diag_face: np.ndarray,
    diag_i: np.ndarray,
    diag_j: np.ndarray,
    diag_len: np.ndarray,
    use_kernels: bool | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`triangulate_polygons` with the polygons in CSR form ``verts[ptr[f]:ptr[f+1]]``.

    With ``use_kernels`` (default: :func:`formulations.mwt.kernels.auto` on the number of
    polygons) the DP runs compiled, in parallel over the polygons
    (:func:`formulations.mwt.kernels_par.polygon_dp`): the same float operations, so the
    same costs and the same triangles (in another order).
    """
    from formulations.mwt import kernels

    F = ptr.size - 1
    cost = np.zeros(F)
    err = np.zeros(F)
    sizes = np.diff(ptr)
    out: list[np.ndarray] = []
    di = np.asarray(diag_i, dtype=np.int64)
    dj = np.asarray(diag_j, dtype=np.int64)
    df = np.asarray(diag_face, dtype=np.int64)
    dl = np.asarray(diag_len, dtype=float)
    order = np.argsort(df, kind="stable")
    df, di, dj, dl = df[order], di[order], dj[order], dl[order]
    if F and (sizes >= 3).all() and kernels.choose(np.zeros((0, 2)), F, use_kernels, integer=False):
        dptr = np.zeros(F + 1, dtype=np.int64)
        np.cumsum(np.bincount(df, minlength=F), out=dptr[1:])
        tri, cost, ok = kernels.polygon_dp(
            np.asarray(ptr, dtype=np.int64), np.asarray(verts, dtype=np.int64), dptr, di, dj, dl
        )
        if not ok.all():
            f = int(np.flatnonzero(~ok)[0])
            raise SolverFailed(
                f"polygon {verts[ptr[f] : ptr[f + 1]].tolist()} has no triangulation by allowed chords"
            )
        big = sizes > 3
        err[big] = 2 * (sizes[big] + 2) * _U * cost[big] / (1 - 2 * (sizes[big] + 2) * _U)
        return tri, cost, err
    for k in np.unique(sizes).tolist():
        faces = np.flatnonzero(sizes == k)
        V = verts[ptr[faces][:, None] + np.arange(k)[None, :]]
        if k == 3:
            out.append(V)
            continue
        row_of = np.full(F, -1)
        row_of[faces] = np.arange(faces.size)
        sel = row_of[df] >= 0
        r = row_of[df[sel]]
        W, choice = _dp(faces.size, k, r, di[sel], dj[sel], dl[sel])
        tot = W[:, 0, k - 1]
        if not np.isfinite(tot).all():
            f = int(faces[np.flatnonzero(~np.isfinite(tot))[0]])
            raise SolverFailed(
                f"polygon {verts[ptr[f] : ptr[f + 1]].tolist()} has no triangulation by allowed chords"
            )
        cost[faces] = tot
        err[faces] = 2 * (k + 2) * _U * tot / (1 - 2 * (k + 2) * _U)
        out.append(_reconstruct(V, choice, k))
    tri = np.concatenate(out) if out else np.zeros((0, 3), dtype=np.int64)
    return tri, cost, err


def _dp(
    F: int, k: int, r: np.ndarray, i: np.ndarray, j: np.ndarray, L: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    A = np.zeros((F, k, k), dtype=bool)
    Lm = np.zeros((F, k, k))
    A[r, i, j] = True
    Lm[r, i, j] = L
    A[:, 0, k - 1] = True  # the closing boundary edge, length not counted
    W = np.full((F, k, k), np.inf)
    idx = np.arange(k - 1)
    W[:, idx, idx + 1] = 0.0
    choice = np.zeros((F, k, k), dtype=np.int32)
    for g in range(2, k):
        I = np.arange(k - g)
        J = I + g
        M = I[:, None] + np.arange(1, g)[None, :]  # (ni, g-1)
        s = W[:, I[:, None], M] + W[:, M, J[:, None]]  # (F, ni, g-1)
        mi = np.argmin(s, axis=2)
        best = np.take_along_axis(s, mi[..., None], axis=2)[..., 0]
        valid = A[:, I, J]
        W[:, I, J] = np.where(valid, best + Lm[:, I, J], np.inf)
        choice[:, I, J] = (I[None, :] + 1 + mi).astype(np.int32)
    return W, choice


def _reconstruct(V: np.ndarray, choice: np.ndarray, k: int) -> np.ndarray:
    F = V.shape[0]
    rows = np.arange(F)
    ii = np.zeros(F, dtype=np.int64)
    jj = np.full(F, k - 1, dtype=np.int64)
    out = []
    while rows.size:
        m = choice[rows, ii, jj].astype(np.int64)
        out.append(np.stack([V[rows, ii], V[rows, m], V[rows, jj]], axis=1))
        left = m - ii >= 2
        right = jj - m >= 2
        rows = np.concatenate([rows[left], rows[right]])
        ii, jj = np.concatenate([ii[left], m[right]]), np.concatenate([m[left], jj[right]])
    return np.concatenate(out)
