"""The output conventions of the MWT solver, shared by :mod:`formulations.mwt.solver` and
its fallbacks: triangles as sorted index triples in lexicographic order (the convention of
:mod:`geometry.configuration`), and the relative gap up to which a result is called optimal.
"""

from __future__ import annotations

import numpy as np

#: Relative gap (rigorous, see ``gap_bound``) up to which a triangulation is called optimal.
GAP_RTOL = 1e-9


def sorted_triangle_array(tri: np.ndarray) -> np.ndarray:
    """The triangles with sorted rows in lexicographic order, as an ``int32`` array (the
    convention of :mod:`geometry.configuration`: a simplex is the sorted tuple of its
    vertices, a triangulation the sorted list of its simplices).

    >>> sorted_triangle_array(np.array([[4, 1, 0], [2, 0, 1]])).tolist()
    [[0, 1, 2], [0, 1, 4]]
    """
    t = np.asarray(tri).reshape(-1, 3)
    dtype = np.int32 if t.size and t.max() < 2**31 else np.int64
    b = int(t.max()) + 1 if t.size else 1
    if t.size and t.min() >= 0 and b < 2**21:
        # one int64 key per row (b^3 < 2^63), sorted as values and decoded: no argsort, no
        # gather of rows (3x faster at 2 x 10^6 rows); min, middle and max of each row
        # (exact: the entries are below 2^21)
        x, y, z = (t[:, j].astype(np.int64) for j in range(3))
        lo = np.minimum(np.minimum(x, y), z)
        hi = np.maximum(np.maximum(x, y), z)
        k = (lo * b + (x + y + z - lo - hi)) * b + hi
        del x, y, z, lo, hi
        k.sort()
        out = np.empty((k.size, 3), dtype=dtype)
        q, r = np.divmod(k, b * b)
        out[:, 0] = q
        out[:, 1], out[:, 2] = np.divmod(r, b)
        return out
    if t.size and t.min() >= 0 and b <= 2**31:
        got = _sorted_by_pairs(t, b)
        if got is not None:
            return got
    t = np.sort(t, axis=1).astype(dtype)
    return t[np.lexsort((t[:, 2], t[:, 1], t[:, 0]))]


def _sorted_by_pairs(t: np.ndarray, b: int) -> np.ndarray | None:
    """:func:`sorted_triangle_array` for entries in ``[0, b)``, ``b <= 2^31`` (10^7 points):
    one argsort of the int64 keys ``min * b + mid`` (``b^2 < 2^63``) instead of a lexsort of
    three columns (2.7x faster at 5 x 10^6 rows), the maxima of equal keys put in order
    afterwards.  Equal keys come in pairs at most in a triangulation (the two triangles on
    the edge ``(min, mid)``); with three or more (e.g. repeated rows) it returns ``None``
    and the caller sorts by the lexsort."""
    x, y, z = (t[:, j].astype(np.int64) for j in range(3))
    lo = np.minimum(np.minimum(x, y), z)
    hi = np.maximum(np.maximum(x, y), z)
    k = lo * b + (x + y + z - lo - hi)
    del x, y, z, lo
    o = np.argsort(k)
    k = k[o]
    hi = hi[o]
    del o
    eq = k[1:] == k[:-1]
    if (eq[1:] & eq[:-1]).any():
        return None
    sw = np.flatnonzero(eq & (hi[:-1] > hi[1:]))  # disjoint pairs (i, i + 1)
    hi[sw], hi[sw + 1] = hi[sw + 1], hi[sw].copy()
    out = np.empty((k.size, 3), dtype=np.int32)  # b <= 2^31
    q, r = np.divmod(k, b)
    out[:, 0] = q
    out[:, 1] = r
    out[:, 2] = hi
    return out


def sorted_triangles(tri: np.ndarray) -> list[list[int]]:
    """:func:`sorted_triangle_array` as a list of ``[i, j, k]`` lists.

    >>> sorted_triangles(np.array([[4, 1, 0], [2, 0, 1]]))
    [[0, 1, 2], [0, 1, 4]]
    """
    return sorted_triangle_array(tri).tolist()
