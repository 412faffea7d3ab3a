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
  :class:`~geometry.errors.NotInGeneralPosition` names a facet with more points.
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
from geometry.errors import InvalidConfiguration, NotInGeneralPosition
from geometry.hull import hull_facets
from geometry.predicates import determinants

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
) -> dict[Simplex, tuple[dict[int, Fraction], int]]:
    """For every (d-1)-simplex ``e`` that is a facet of some ``simps[j]``: the row
    ``{j: ±1}``, the sign being ``orientation(e, a)`` for ``simps[j] = e ∪ {a}`` (``e``
    sorted), and a side mask (1: some ``a`` on the + side, 2: on the - side, 3: both).

    Vectorized, one determinant per d-simplex: moving vertex ``v`` of the sorted simplex to
    the end takes ``d - v`` transpositions, so ``orientation(e, a) = sign(t) (-1)^(d-v)``;
    the facets are grouped by a lexicographic integer key.  Keys are sorted, so the result's
    order is lexicographic in ``e``.
    """
    d, n = A.d, A.n
    out: dict[Simplex, tuple[dict[int, Fraction], int]] = {}
    m = len(simps)
    if not m:
        return out
    S = np.array(simps, dtype=np.int64)
    sign = np.sign(determinants(A, S.astype(np.intp))).astype(np.int64)
    base = np.int64(n) if n**d < 2**62 else None
    keys, cols, sgns = [], [], []
    jj = np.arange(m, dtype=np.int64)
    for v in range(d + 1):
        E = np.delete(S, v, axis=1)
        if base is not None:
            key = np.zeros(m, dtype=np.int64)
            for k in range(d):
                key = key * base + E[:, k]
        else:  # pragma: no cover - n^d >= 2^62
            key = np.array([sum(int(x) * n ** (d - 1 - k) for k, x in enumerate(r)) for r in E], dtype=object)
        keys.append(key)
        cols.append(jj)
        sgns.append(sign * (-1) ** (d - v))
    K = np.concatenate(keys)
    J = np.concatenate(cols)
    C = np.concatenate(sgns)
    V = np.concatenate([np.full(m, v, dtype=np.int64) for v in range(d + 1)])
    order = np.argsort(K, kind="stable")
    K, J, C, V = K[order], J[order], C[order], V[order]
    starts = np.flatnonzero(np.r_[True, K[1:] != K[:-1]])
    ends = np.r_[starts[1:], len(K)]
    pos = np.maximum.reduceat(C, starts) > 0
    neg = np.minimum.reduceat(C, starts) < 0
    Jl, Cl = J.tolist(), C.tolist()
    for g, (a, b) in enumerate(zip(starts.tolist(), ends.tolist(), strict=True)):
        t = simps[Jl[a]]
        v = int(V[a])
        e = t[:v] + t[v + 1 :]
        row = {Jl[k]: (ONE if Cl[k] > 0 else MINUS_ONE) for k in range(a, b)}
        out[e] = (row, int(pos[g]) | (2 * int(neg[g])))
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
        boundary = {e for e, (_, sides) in coeffs.items() if sides != 3}
    else:
        from geometry.hull import boundary_simplices

        boundary = set(boundary_simplices(A))
    rows: list[Row] = []
    extra = boundary.difference(coeffs)
    for e in sorted(set(coeffs) | extra) if extra else coeffs:
        row = coeffs[e][0] if e in coeffs else {}
        if e in boundary:
            if chosen != "cocircuit":
                continue
            # all points on one side: the row's signs, or a point's side if the row is empty
            sigma = next(iter(row.values())) if row else _outer_side(A, e)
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
