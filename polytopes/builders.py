"""The polytopes of the Tajima-Imai formulations, exactly, with simplices as coordinates.

======================  ==================================================================
``P0(A)``               LP relaxation of Formulation 0 (stable set of d-simplices, volume)
``P1prime(A)``          LP relaxation of Formulation 1 (all i-simplices, lattice rows)
``P1(A)``               projection of ``P1prime`` onto the d-simplex coordinates
``P2(A)``               LP relaxation of Formulation 2 (cocircuit or interior+volume form)
``P2_chambers(A)``      Formulation 2 in chamber (set partitioning) form, plane only
``universal(A)``        convex hull of the incidence vectors of all triangulations
======================  ==================================================================

Every function takes ``fine=True`` for spanning triangulations (only empty simplices as
coordinates, TI §2.4.2).  Coordinates are labelled by simplices (sorted tuples of point
indices, lexicographic order; ``P1prime`` by dimension first).  H-polytopes come from
:class:`formulations.system.LinearSystem` with bounds as explicit rows.

Relations (TI §2.4.1): :math:`P_0 = P_1` (Prop. 2); :math:`P_2 \\subseteq P_0`, strictly
when ``n >= d + 3`` (Prop. 3); the integral vertices of :math:`P_2` are exactly the
triangulations (so :math:`\\text{universal} \\subseteq P_2`).  Compare them without vertex
enumeration with :mod:`polytopes.compare`.

Examples
--------
>>> from geometry.configuration import PointConfiguration
>>> A = PointConfiguration([[0, 0], [10, 0], [3, 9], [-8, 6], [-8, -6], [3, -9]])
>>> P = P2(A)
>>> len(P.vertices), len(P.integral_vertices), P.dimension
(17, 16, 10)
>>> len(universal(A).vertices)
16
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from formulations.chambers import p2_chambers
from formulations.formulation0 import d_simplices, formulation0
from formulations.formulation1 import formulation1
from formulations.formulation2 import formulation2
from geometry.configuration import PointConfiguration
from geometry.errors import InvalidConfiguration
from polytopes.polytope import Polytope

__all__ = [
    "NAMES",
    "P0",
    "P1",
    "P2",
    "P1prime",
    "P2_chambers",
    "build",
    "universal",
]


def _tag(fine: bool) -> str:
    return "fine " if fine else ""


def P0(A: PointConfiguration, fine: bool = False) -> Polytope:
    """:math:`P_0`: ``0 <= x <= 1``, ``x_s + x_t <= 1`` for improper pairs, volume (TI §2.1).

    Do not enumerate its vertices beyond tiny cases (a convex pentagon already gives 1,969);
    use :func:`polytopes.compare.contains_by_lp`.
    """
    return formulation0(A, fine).to_polytope(origin=f"{_tag(fine)}P0")


def P1prime(A: PointConfiguration, fine: bool = False) -> Polytope:
    """:math:`P_1'`: the LP relaxation of Formulation 1 on all i-simplices (TI §2.2.1)."""
    return formulation1(A, fine).to_polytope(origin=f"{_tag(fine)}P1'")


def P1(A: PointConfiguration, fine: bool = False, method: str = "auto") -> Polytope:
    """:math:`P_1`: the projection of :math:`P_1'` onto the d-simplex coordinates (TI §2.4.1).

    Parameters
    ----------
    method : {"auto", "elimination", "vertices"}
        ``"elimination"`` (what ``"auto"`` means) eliminates the lower-dimensional simplex
        coordinates from the H-representation of :math:`P_1'` (cddlib's
        ``block_elimination``, Fourier-Motzkin) and removes redundancy; ``"vertices"``
        enumerates the vertices of :math:`P_1'` and projects them.  :math:`P_1'` has far
        more vertices than :math:`P_1` (5 points in R^3: vertex enumeration does not finish
        in 5 minutes, elimination takes 15 s), hence the default.  Measured: convex pentagon
        3.4 s (41 facets), pentagon+center 147 s (136 facets).  The method is recorded in
        the result's :attr:`~Polytope.origin` (``"project:elimination"`` /
        ``"project:vertices"``).  By TI Prop. 2 the result equals :func:`P0`, which is
        far cheaper; :func:`polytopes.compare.p0_lifts_into_p1prime` and
        :func:`polytopes.compare.p1_within_p0` prove the equality on an instance without
        projecting.
    """
    if method == "auto":
        method = "elimination"
    Pp = P1prime(A, fine)
    return Pp.project(d_simplices(A, fine), method=method)  # type: ignore[arg-type]


def P2(A: PointConfiguration, fine: bool = False, form: str = "auto") -> Polytope:
    """:math:`P_2`: cocircuit equations and ``x >= 0`` (TI §2.3.1).

    ``form`` is ``"auto"``, ``"cocircuit"`` or ``"interior+volume"``, see
    :func:`formulations.formulation2.formulation2`.
    """
    return formulation2(A, fine, form).to_polytope(origin=f"{_tag(fine)}P2")


def P2_chambers(A: PointConfiguration, fine: bool = False) -> Polytope:
    """:math:`P_2` from the chamber set-partitioning equations (TI §2.3), plane only."""
    return p2_chambers(A, fine).to_polytope(origin=f"{_tag(fine)}P2 (chambers)")


def universal(A: PointConfiguration, fine: bool = False) -> Polytope:
    """The universal polytope: conv of the incidence vectors of all (fine) triangulations.

    Built by enumeration (:func:`geometry.enumeration.triangulations`), so its vertices are
    known exactly; its H-representation is computed by cddlib on demand.
    """
    from geometry.enumeration import triangulations

    labels = d_simplices(A, fine)
    verts = [t.incidence_vector(labels) for t in triangulations(A, fine=fine)]
    if not verts:
        raise InvalidConfiguration(
            f"{A.name or 'the configuration'} has no {'fine ' if fine else ''}triangulation"
        )
    return Polytope.from_v(labels, verts, origin=f"{_tag(fine)}universal polytope")


_BUILDERS: dict[str, Callable[..., Polytope]] = {
    "P0": P0,
    "P1": P1,
    "P1prime": P1prime,
    "P2": P2,
    "P2-chambers": P2_chambers,
    "universal": universal,
}

NAMES: tuple[str, ...] = tuple(_BUILDERS)
"""The names understood by :func:`build`."""


def build(name: str, A: PointConfiguration, fine: bool = False, **options: Any) -> Polytope:
    """Build the polytope ``name`` (one of :data:`NAMES`) of ``A``.

    ``options`` go to the builder (``method`` for P1, ``form`` for P2).

    Examples
    --------
    >>> from geometry.configuration import PointConfiguration
    >>> sq = PointConfiguration([[0, 0], [1, 0], [1, 1], [0, 1]])
    >>> build("P2", sq).vertices
    ((Fraction(0, 1), Fraction(1, 1), Fraction(0, 1), Fraction(1, 1)), (Fraction(1, 1), Fraction(0, 1), Fraction(1, 1), Fraction(0, 1)))
    >>> build("P3", sq)
    Traceback (most recent call last):
    ...
    geometry.errors.InvalidConfiguration: unknown polytope 'P3'; known: P0, P1, P1prime, P2, P2-chambers, universal
    """
    try:
        builder = _BUILDERS[name]
    except KeyError:
        raise InvalidConfiguration(f"unknown polytope {name!r}; known: {', '.join(NAMES)}") from None
    return builder(A, fine=fine, **options)
