"""Formulation 2 of Tajima-Imai: the set partitioning problem in cocircuit form.

One variable ``x_t >= 0`` per d-simplex ``t``.  For a (d-1)-simplex ``e`` the hyperplane
``H_e`` through it has two sides; ``e ∪ {a}`` is a d-simplex for every point ``a`` off
``H_e``.  The *cocircuit equation* of ``e`` (De Loera-Hosten-Santos-Sturmfels) is

.. math::  \\sum_{a \\in H_e^+} x_{e \\cup a} - \\sum_{a \\in H_e^-} x_{e \\cup a}
           = \\begin{cases} 1 & e \\text{ on the boundary of conv A} \\\\
                            0 & \\text{otherwise} \\end{cases}

where for a boundary ``e`` the side ``H_e^+`` is the one containing conv A, and for an
interior ``e`` the side ``+`` is where ``orientation(e, a) > 0`` (``e`` sorted).  The
polytope of the LP relaxation is :math:`P_2`.

Degenerate configurations.  A boundary (d-1)-simplex lying in a hull facet with more than
d points need not be a face of every triangulation, so its equation with right-hand side 1
is not valid.  Then the *interior+volume* form is used: the equations of the interior
(d-1)-simplices only (always valid: an interior ``e`` used by a triangulation has exactly one
simplex on each side) plus the volume equation, as in polymake's ``universal_polytope``.  In
general position both forms define the same polytope (tested in
``tests/test_formulations_systems.py``).

``form``:

- ``"cocircuit"``: all (d-1)-simplices, boundary ones with right-hand side 1.  Valid when
  every hull facet has exactly d points (in particular in general position); otherwise
  :class:`~tripoly.errors.NotInGeneralPosition` names a facet with more points.
- ``"interior+volume"``: interior (d-1)-simplices and the volume equation.
- ``"auto"`` (default): ``"cocircuit"`` when every hull facet has exactly d points, else
  ``"interior+volume"``.

References
----------
.. [TI] Tajima-Imai 1998, §2.3, §2.3.1 (formula (4), cocircuit form), Table 1.
.. [DHSS] J. A. De Loera, S. Hosten, F. Santos, B. Sturmfels, The polytope of all
   triangulations of a point configuration, Doc. Math. 1 (1996) 103-119.

Examples
--------
>>> from geometry.configuration import PointConfiguration
>>> sq = PointConfiguration([[0, 0], [1, 0], [1, 1], [0, 1]])
>>> S = formulation2(sq)
>>> S.n_variables, S.n_equations, S.n_inequalities
(4, 6, 0)
>>> [(r.name, sorted((S.labels[j], int(c)) for j, c in r.coeffs.items()), int(r.rhs))
...  for r in S.rows][1]
('cocircuit (0, 2)', [((0, 1, 2), -1), ((0, 2, 3), 1)], 0)
"""

from __future__ import annotations

from fractions import Fraction
from typing import Literal

import numpy as np

from formulations.formulation0 import d_simplices, volume_row
from formulations.system import MINUS_ONE, ONE, ZERO, LinearSystem, Row
from geometry.configuration import PointConfiguration, Simplex
from geometry.hull import hull_facets
from geometry.predicates import determinants
from tripoly.errors import InvalidConfiguration, NotInGeneralPosition

Form = Literal["auto", "cocircuit", "interior+volume"]
FORMS = ("auto", "cocircuit", "interior+volume")


def non_simplicial_facet(A: PointConfiguration) -> frozenset[int] | None:
    """A hull facet with more than d points of A, or ``None`` (then the cocircuit form is
    valid).  ``None`` at once in general position."""
    if A.in_general_position:
        return None
    for F in hull_facets(A):
        if len(F) > A.d:
            return F
    return None


def resolve_form(A: PointConfiguration, form: str) -> Literal["cocircuit", "interior+volume"]:
    """The form ``"auto"`` stands for on ``A``; checks that the requested form is valid."""
    if form not in FORMS:
        raise InvalidConfiguration(f"unknown form {form!r} of Formulation 2; use one of {', '.join(FORMS)}")
    bad = non_simplicial_facet(A)
    if form == "auto":
        return "cocircuit" if bad is None else "interior+volume"
    if form == "cocircuit" and bad is not None:
        pts = ", ".join(f"{i} {A.point_string(i)}" for i in sorted(bad))
        raise NotInGeneralPosition(
            f"the cocircuit form needs every hull facet to have exactly d = {A.d} points, but "
            f"points {pts} lie on one hull facet; use form='interior+volume'",
            witness=tuple(sorted(bad))[: A.d + 1],
        )
    return form  # type: ignore[return-value]


def cocircuit_coefficients(
    A: PointConfiguration, simps: tuple[Simplex, ...]
) -> dict[Simplex, dict[int, Fraction]]:
    """For every (d-1)-simplex ``e`` that is a facet of some ``simps[j]``: ``{j: ±1}``, the
    sign being ``orientation(e, a)`` for ``simps[j] = e ∪ {a}`` (``e`` sorted).

    One vectorized determinant per d-simplex: moving vertex ``v`` of the sorted simplex to
    the end takes ``d - v`` transpositions, so ``orientation(e, a) = sign(t) (-1)^(d-v)``.
    """
    d = A.d
    out: dict[Simplex, dict[int, Fraction]] = {}
    if not simps:
        return out
    sign = np.sign(determinants(A, np.array(simps, dtype=np.intp)))
    for j, t in enumerate(simps):
        s = int(sign[j])
        for v in range(d + 1):
            e = t[:v] + t[v + 1 :]
            c = ONE if s * (-1) ** (d - v) > 0 else MINUS_ONE
            row = out.get(e)
            if row is None:
                out[e] = {j: c}
            else:
                row[j] = c
    return out


def _outer_side(A: PointConfiguration, e: Simplex) -> int:
    """The sign of ``orientation(e, a)`` for the points ``a`` off the boundary hyperplane of ``e``."""
    for a in range(A.n):
        if a not in e:
            o = A.orientation((*e, a))
            if o:
                return o
    raise InvalidConfiguration(f"all points lie on the hyperplane of {e}")  # not full-dimensional


def formulation2(A: PointConfiguration, fine: bool = False, form: Form | str = "auto") -> LinearSystem:
    """The exact LP relaxation of Formulation 2 (its polytope is :math:`P_2`).

    Parameters
    ----------
    A : PointConfiguration
        Full-dimensional, any dimension.
    fine : bool
        Only empty d-simplices as variables (spanning triangulations, TI §2.4.2).  The rows
        are still one per (d-1)-simplex: ``C(n, d)`` in general position (TI Tables 2, 3).
    form : {"auto", "cocircuit", "interior+volume"}
        See the module docstring.

    Returns
    -------
    LinearSystem
        Variables: d-simplices (sorted tuples), ``x >= 0`` (no upper bounds: implied).
        Rows ``"cocircuit e"`` (equations) and, in the interior+volume form, ``"volume"``.
        A (d-1)-simplex in no d-simplex variable gives an empty row; it is dropped when its
        right-hand side is 0.
    """
    chosen = resolve_form(A, form)
    simps = d_simplices(A, fine)
    coeffs = cocircuit_coefficients(A, simps)
    if A.in_general_position:
        # e is on the boundary iff all points lie on one side of it; each nonempty side
        # holds an empty simplex e ∪ {a} (take a nearest to the hyperplane of e), so the
        # signs of e's row decide, also when fine=True.
        boundary = {e for e, row in coeffs.items() if len(set(row.values())) == 1}
    else:
        from geometry.hull import boundary_simplices

        boundary = set(boundary_simplices(A))
    rows: list[Row] = []
    for e in sorted(set(coeffs) | boundary):
        row = coeffs.get(e, {})
        if e in boundary:
            if chosen != "cocircuit":
                continue
            if row:
                sigma = next(iter(row.values()))
            else:
                sigma = ONE if _outer_side(A, e) > 0 else MINUS_ONE
            if sigma < 0:
                row = {j: -c for j, c in row.items()}
            rows.append(Row(row, "==", ONE, f"cocircuit {e}"))
        elif row:
            rows.append(Row(row, "==", ZERO, f"cocircuit {e}"))
    if chosen == "interior+volume":
        rows.append(volume_row(A, simps))
    return LinearSystem(
        simps,
        rows,
        lower=[ZERO] * len(simps),
        upper=None,
        name=f"Formulation 2{' (fine)' if fine else ''}, {chosen} form, of {A.name or 'A'}",
    )
