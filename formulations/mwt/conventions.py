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
    t = np.sort(np.asarray(tri).reshape(-1, 3), axis=1).astype(
        np.int32 if tri.size and tri.max() < 2**31 else np.int64
    )
    b = int(t.max()) + 1 if t.size else 1
    if b < 2**21:  # one int64 key per row (b^3 < 2^63): a single sort instead of a lexsort
        k = (t[:, 0].astype(np.int64) * b + t[:, 1].astype(np.int64)) * b + t[:, 2].astype(np.int64)
        return t[np.argsort(k)]
    return t[np.lexsort((t[:, 2], t[:, 1], t[:, 0]))]


def sorted_triangles(tri: np.ndarray) -> list[list[int]]:
    """:func:`sorted_triangle_array` as a list of ``[i, j, k]`` lists.

    >>> sorted_triangles(np.array([[4, 1, 0], [2, 0, 1]]))
    [[0, 1, 2], [0, 1, 4]]
    """
    return sorted_triangle_array(tri).tolist()
