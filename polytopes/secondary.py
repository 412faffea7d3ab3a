"""GKZ vectors, the secondary polytope and secondary cones, exactly.

The *GKZ vector* of a triangulation ``T`` of ``A`` (Gelfand-Kapranov-Zelevinsky) is

.. math:: \\Phi_T(v) = \\sum_{\\sigma \\in T,\\ v \\in \\sigma} \\operatorname{vol}(\\sigma),

normalized volumes (:meth:`~geometry.configuration.PointConfiguration.normalized_volume`,
the unit simplex has volume 1).  The *secondary polytope* ``Σ(A)`` is the convex hull of
the GKZ vectors of all triangulations; its vertices are exactly the GKZ vectors of the
regular triangulations, its dimension is ``n - d - 1``, and its edges are the flips
between regular triangulations (De Loera-Rambau-Santos, *Triangulations*, §5.1-5.3).  It
is the image of the universal polytope (``polytopes.builders.universal``) under the linear
map ``x -> sum_σ x_σ vol(σ) sum_{v in σ} e_v`` (:func:`gkz_map`), which ties it to the
``P2`` work of Tajima-Imai.

The *secondary cone* of a regular triangulation ``T`` is the closed cone of heights whose
regular subdivision is ``T`` or coarser: ``{h : λ(σ, x).h >= 0}`` over the folding
inequalities of :mod:`geometry.regularity`.  It contains the ``(d+1)``-dimensional space of
affine functions as its lineality space; its facets correspond to the regular flips of
``T`` (the edges of the secondary polytope at ``Φ_T``).

All polytopes here are :class:`polytopes.Polytope` objects on cddlib's GMP arithmetic;
coordinates are labelled by point index ``0..n-1``.

Examples
--------
>>> from geometry.named import mother, convex_polygon
>>> S = secondary_polytope(mother())
>>> S.dimension, len(S.vertices), f_vector(S)
(3, 16, (16, 24, 10))
>>> f_vector(secondary_polytope(convex_polygon(6)))  # the 3-dimensional associahedron
(14, 21, 9)
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable, Sequence
from fractions import Fraction

from geometry.configuration import PointConfiguration
from geometry.errors import InvalidConfiguration
from geometry.linalg import rank_frac
from geometry.triangulation import Triangulation
from polytopes.polytope import Constraint, Polytope

__all__ = ["f_vector", "gkz_map", "gkz_vector", "secondary_cone", "secondary_polytope"]


def gkz_vector(T: Triangulation) -> tuple[Fraction, ...]:
    """The GKZ vector ``Φ_T`` (one exact entry per point; 0 on unused points).

    Examples
    --------
    >>> from geometry.configuration import PointConfiguration
    >>> sq = PointConfiguration([[0, 0], [1, 0], [0, 1], [1, 1]])
    >>> [int(x) for x in gkz_vector(Triangulation(sq, [[0, 1, 2], [1, 2, 3]]))]
    [1, 2, 2, 1]
    """
    A = T.configuration
    phi = [Fraction(0)] * A.n
    for s in T.simplices:
        vol = A.normalized_volume(s)
        for v in s:
            phi[v] += vol
    return tuple(phi)


def gkz_map(
    A: PointConfiguration, labels: Sequence[Hashable], x: Sequence[Fraction | int]
) -> tuple[Fraction, ...]:
    """The image of a point ``x`` of simplex space (coordinates ``labels``, d-simplices)
    under ``x -> sum_σ x_σ vol(σ) sum_{v in σ} e_v``; on an incidence vector it is ``Φ_T``."""
    out = [Fraction(0)] * A.n
    for lab, xs in zip(labels, x, strict=True):
        if xs:
            s: tuple[int, ...] = tuple(lab)  # type: ignore[arg-type]
            w = xs * A.normalized_volume(s)
            for v in s:
                out[v] += w
    return tuple(out)


def secondary_polytope(
    A: PointConfiguration, triangulations: Iterable[Triangulation] | None = None
) -> Polytope:
    """The secondary polytope of ``A``: ``conv`` of the GKZ vectors of all triangulations.

    Parameters
    ----------
    A : PointConfiguration
        Full-dimensional.
    triangulations : iterable of Triangulation, optional
        Default: all of them (:func:`geometry.enumeration.triangulations`).

    Returns
    -------
    Polytope
        V-given, coordinates ``0..n-1``; facets, dimension (``n - d - 1``) and the
        vertex set (the regular triangulations) by cddlib exactly.
    """
    A.require_full_dimension("the secondary polytope")
    if triangulations is None:
        from geometry.enumeration import triangulations as all_triangulations

        triangulations = all_triangulations(A)
    pts = [gkz_vector(T) for T in triangulations]
    if not pts:
        raise InvalidConfiguration("no triangulations given")
    return Polytope.from_v(tuple(range(A.n)), pts, origin="secondary polytope")


def secondary_cone(T: Triangulation) -> Polytope:
    """The closed secondary cone of a triangulation: heights inducing ``T`` or a coarsening.

    ``{h : λ(σ, x).h >= 0}`` over the folding inequalities
    (:func:`geometry.regularity.folding_rows`); full-dimensional iff ``T`` is regular.
    """
    from geometry.regularity import folding_rows

    A = T.configuration
    labels = tuple(range(A.n))
    rows = [
        Constraint.from_dict(
            labels, dict(r.coeffs.items()), 0, sense=">=", name=f"{list(r.simplex)}|{r.point}"
        )
        for r in folding_rows(T)
    ]
    return Polytope.from_h(labels, rows, origin="secondary cone")


def f_vector(P: Polytope) -> tuple[int, ...]:
    """``(f_0, ..., f_{dim-1})``: the number of faces of each dimension of a polytope.

    Faces are the intersections of facets, as sets of vertices (vertex-facet incidences
    from cddlib's exact vertices and facets); the dimension of a face is the affine rank of
    its vertices.
    """
    verts = P.vertices
    if P.rays or P.lines:
        raise InvalidConfiguration("f_vector needs a bounded polytope")
    dim = P.dimension
    if dim <= 0:
        return (len(verts),) if dim == 0 else ()
    ineqs = P.facet_inequalities
    facets = [frozenset(i for i, v in enumerate(verts) if c.value(v) == c.rhs) for c in ineqs]
    faces: set[frozenset[int]] = set(facets)
    frontier = list(facets)
    while frontier:
        new: list[frozenset[int]] = []
        for F in frontier:
            for G in facets:
                H = F & G
                if H and H != F and H not in faces:
                    faces.add(H)
                    new.append(H)
        frontier = new
    counts = [0] * dim
    counts[0] = len(verts)
    for F in faces:
        if len(F) == 1:
            continue
        vs = [verts[i] for i in sorted(F)]
        k = rank_frac([[a - b for a, b in zip(v, vs[0], strict=True)] for v in vs[1:]])
        if 0 < k < dim:
            counts[k] += 1
    return tuple(counts)
