r"""When the walk of :mod:`polytopes.facet_orbits` may leave found facets unexpanded.

The walk runs on the polar about 0, ``Q = {y : y.x <= 1 for x in X}`` of a down-closed 0/1
set ``X`` in R^n; the vertices of Q are the nontrivial facets of ``P = conv(X)``, and
*processing* a vertex finds all its neighbours along the bounded edges of Q.  Q is
unbounded, so Balinski's theorem does not apply to its graph (the trivial facets
``x_e >= 0``, which the walk never expands, are n vertices of the bounded polar: a whole
facet of it).  It applies instead to the *vertex figures* of P:

**Lemma.**  At the end of the walk let W be the processed vertices and U the *reserved* ones
(found, never processed), both unions of orbits, so every neighbour of a vertex of W lies in
W or U.  Call a point ``x`` of X *good* when some vertex of W is tight at x and either

(a) no vertex of U is tight at x, or
(b) ``u(x) <= |x| - 2``, where ``u(x)`` counts the vertices of U tight at x and ``|x|`` is the
    number of ones of x.

Then every nontrivial facet with a good tight point belongs to W or U.

*Proof.*  (a) The facets of P through x are the vertices of the face
``Q_x = Q ∩ {y.x = 1}``, a pointed polyhedron, whose vertices and bounded edges form a
connected graph (an objective maximized only at one vertex is bounded on Q_x, and the simplex
method reaches that vertex along bounded edges).  Q_x meets W and misses U, so along a path in
Q_x from a vertex of W every next vertex is a neighbour of a processed one, hence found, hence
in W.  (b) The facets of P through the vertex x are the vertices of the polar of the vertex
figure ``P/x``, a polytope of dimension ``n - 1``, whose graph is ``(n - 1)``-connected
(Balinski; [BDS]_ §4.2); its edges between nontrivial facets are edges of Q.  Its vertices not
in W are at most the ``n - |x|`` trivial facets ``x_e >= 0`` through x (``x_e = 0``) and the
``u(x)`` reserved ones, together at most ``n - 2`` when (b) holds, so the rest stays connected
and, containing a vertex of W, lies in W as in (a).  ∎

**Rule.**  Let B be the nonzero points that are not good.  A facet not in ``W ∪ U`` would have
all its tight points in B, so nothing is missing when no facet can: when the affine hull of B
has dimension at most ``n - 2``, or is a hyperplane that is not a facet of P or is one of the
found facets, or B lies inside the tight set of one reserved vertex (a facet whose tight
points lie on a facet F is F).  :func:`reserve_is_safe` checks this exactly.

For the 8-gon the reserve is the clique of the four long diagonals (invariant under D8,
484 tight dissections, 4,862 ridges: 19 minutes in Normaliz) and ``sum x <= 5`` (the 132
triangulations, 14,476 ridges): the bad points are the 44 dissections of at most two
diagonals through a long one, all on the clique facet (a triangulation has u(x) <= 2 <= 3).

References
----------
.. [BDS] D. Bremner, M. Dutour Sikiric, A. Schuermann, Polyhedral representation conversion
   up to symmetries, CRM Proceedings 48 (2009), 45-71, §4.2 (Balinski's theorem).

Examples
--------
The path 0 - 1 - 2: its only nontrivial facets are the two edges ``x0 + x1 <= 1`` and
``x1 + x2 <= 1``; with the first processed and the second reserved, the bad points are the
unit vectors tight at the reserved facet (``|x| = 1``), on that facet, so the reserve is safe.

>>> X = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1)]
>>> reserve_is_safe(X, [((1, 1, 0), 1)], [((0, 1, 1), 1)])
(True, 'the bad points lie on one reserved facet')
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

__all__ = ["bad_points", "judge_bad_points", "reserve_is_safe"]

Facet = tuple[tuple[int, ...], int]  # a.x <= b, integers

#: Facets per block of the tight-point matrix (points x block, bool: a few MB).
_BLOCK = 2048


def _tight_matrix(M: np.ndarray, facets: Sequence[Facet]) -> np.ndarray:
    """``T[i, j]``: facet j is tight at point i."""
    if not facets:
        return np.zeros((len(M), 0), dtype=bool)
    A = np.array([a for a, _ in facets], dtype=np.int64)
    b = np.array([b for _, b in facets], dtype=np.int64)
    return np.equal(M @ A.T, b[None, :])


def bad_points(
    X: Sequence[Sequence[int]], processed: Sequence[Facet], reserved: Sequence[Facet]
) -> list[int]:
    """Indices of the nonzero points of ``X`` that are not good (module docstring) for the
    processed and reserved facets (every facet listed, not one per orbit)."""
    M = np.array(X, dtype=np.int64)
    ones = M.sum(axis=1)
    covered = np.zeros(len(M), dtype=bool)
    u = np.zeros(len(M), dtype=np.int64)
    # in blocks of facets: the 9-gon has hundreds of thousands of facets on 4,279 points
    for k in range(0, len(processed), _BLOCK):
        covered |= _tight_matrix(M, processed[k : k + _BLOCK]).any(axis=1)
    for k in range(0, len(reserved), _BLOCK):
        u += _tight_matrix(M, reserved[k : k + _BLOCK]).sum(axis=1)
    good = covered & ((u == 0) | (u <= ones - 2))
    return [i for i in range(len(M)) if ones[i] > 0 and not good[i]]


def reserve_is_safe(
    X: Sequence[Sequence[int]], processed: Sequence[Facet], reserved: Sequence[Facet]
) -> tuple[bool, str]:
    """Whether leaving the ``reserved`` facets unexpanded loses nothing (the rule of the
    module docstring), and why.  ``processed`` and ``reserved`` list every facet of the
    processed and reserved orbits, nontrivial, as integer rows ``(a, b)``, ``a.x <= b``."""
    if not reserved:
        return True, "nothing reserved"
    bad = bad_points(X, processed, reserved)
    return judge_bad_points(X, bad, reserved, lambda key: key in set(processed) | set(reserved))


def judge_bad_points(
    X: Sequence[Sequence[int]], bad: Sequence[int], reserved: Sequence[Facet], known: Callable[[Facet], bool]
) -> tuple[bool, str]:
    """The second half of :func:`reserve_is_safe`: whether the bad points ``bad`` (indices
    into X) can carry no facet outside the found ones (``known(key)``: the primitive row is
    a found facet), and why."""
    import flint

    n = len(X[0])
    if not bad:
        return True, "every nonzero point is good"
    M = np.array(X, dtype=np.int64)
    Bm = M[bad]
    for a, b in reserved:
        if bool(((Bm @ np.array(a, dtype=np.int64)) == b).all()):
            return True, "the bad points lie on one reserved facet"
    H = flint.fmpz_mat([[*map(int, row), 1] for row in Bm.tolist()])
    rank = H.rank()  # affine rank: dimension + 1
    if rank <= n - 1:
        return True, f"the bad points span an affine space of dimension {rank - 1} <= n - 2"
    if rank > n:
        return False, f"the {len(bad)} bad points are affinely spanning"
    # a hyperplane c.x = d through B: is c.x <= d (or >=) valid, and then a found facet?
    K, _ = flint.fmpz_mat([[*map(int, row), -1] for row in Bm.tolist()]).nullspace()
    cd = [int(K[i, 0]) for i in range(n + 1)]
    c, d = cd[:n], cd[n]
    vals = M @ np.array(c, dtype=np.int64)
    if (vals <= d).all() or (vals >= d).all():
        if (vals >= d).all():
            c, d = [-x for x in c], -d
        import math

        g = math.gcd(*c, d)
        key = (tuple(x // g for x in c), d // g)
        if known(key):
            return True, "the bad points span the hyperplane of a found facet"
        return False, "the bad points span the hyperplane of a facet not found"
    return True, "the bad points span a hyperplane that is not a facet"
