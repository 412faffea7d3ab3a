"""What every solver of :mod:`formulations.solve` and :mod:`formulations.bottleneck` shares.

The LP model of a formulation (:func:`build_model`), the exact cost of an objective on its
columns (:func:`model_cost`), the exact check that an answer is a (fine) triangulation
(:func:`check_triangulation`) and the result type :class:`SolveResult`.  Split out of
:mod:`formulations.solve`, which re-exports every name, so that the bottleneck solver and the
linear one both build on it (TI §3, KITT §2 for the edge formulation).

Examples
--------
>>> from geometry.configuration import PointConfiguration
>>> sq = PointConfiguration([[0, 0], [2, 0], [2, 2], [0, 2], [1, 0]])
>>> build_model(sq, 2).n_cols, normalize_formulation(None)
(7, '2')
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import numpy as np

from formulations.model import LPModel, cocircuit_model, edge_model, from_system
from formulations.objectives import LinearCost, SqrtSum, linear_cost
from geometry.configuration import PointConfiguration, Simplex
from geometry.errors import InvalidConfiguration, SolverFailed

__all__ = [
    "FORMULATIONS",
    "SolveResult",
    "build_model",
    "check_triangulation",
    "model_cost",
    "normalize_formulation",
    "triangles_of_edges",
]

FORMULATIONS = ("0", "1", "2", "edge")


@dataclass
class SolveResult:
    """The answer of :func:`solve` (and of the bottleneck solver).

    Attributes
    ----------
    objective, formulation : str
    fine : bool
    triangulation : list of Simplex or None
        The d-simplices (for the edge formulation: the triangles of the edge set).
    value : SqrtSum or None
        Exact objective value of :attr:`triangulation` (user's sense; bottleneck: the key).
    value_float : float or None
    optimal : bool
        Proven optimal, with the strength given by :attr:`guarantee`.
    guarantee : {"exact", "certified-bound", "float", "none"}
    lp_value : float or None
        HiGHS' LP relaxation value (user's sense).
    lp_integral : bool or None
    lp_lower_bound : Fraction or None
        Rigorous bound on the LP optimum (minimization sign: lower bound; for "max"
        objectives it bounds the negated value).
    lp_exact_value : SqrtSum or None
    gap : float or None
        Certified relative gap between the triangulation and the bound.
    status : str
    statistics : dict
    notes : list of str
    edges : list of (i, j) or None
        The edge formulation's optimal edge set.
    lp_guarantee : {"exact", "certified-bound", "float", "none"}
        What is proved about the LP relaxation's value.
    sense : {"min", "max"}
        The user's sense; JSON ``lp_bound`` is a lower bound for "min", an upper bound for
        "max" objectives.
    """

    objective: str
    formulation: str
    fine: bool
    triangulation: list[Simplex] | None
    value: SqrtSum | None
    value_float: float | None
    optimal: bool
    guarantee: str
    lp_value: float | None = None
    lp_integral: bool | None = None
    lp_lower_bound: Fraction | None = None
    lp_exact_value: SqrtSum | None = None
    gap: float | None = None
    status: str = ""
    statistics: dict[str, Any] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)
    edges: list[Simplex] | None = None
    lp_guarantee: str = "none"
    sense: str = "min"

    def to_json(self) -> dict[str, Any]:
        """The JSON form used by ``tripoly mwt --json``."""
        return {
            "objective": self.objective,
            "formulation": self.formulation,
            "fine": self.fine,
            "weight": self.value_float,
            "weight_exact": None if self.value is None else self.value.to_json()["terms"],
            "triangulation": None if self.triangulation is None else [list(s) for s in self.triangulation],
            "optimal": self.optimal,
            "guarantee": self.guarantee,
            "lp_value": self.lp_value,
            "lp_integral": self.lp_integral,
            "lp_bound": None
            if self.lp_lower_bound is None
            else float(self.lp_lower_bound) * (-1 if self.sense == "max" else 1),
            "lp_bound_kind": "upper" if self.sense == "max" else "lower",
            "lp_guarantee": self.lp_guarantee,
            "lp_value_exact": None if self.lp_exact_value is None else self.lp_exact_value.to_json()["terms"],
            "gap": self.gap,
            "status": self.status,
            "seconds": self.statistics.get("seconds"),
            "statistics": self.statistics,
            "notes": self.notes,
        }


# ---------------------------------------------------------------------------- building
def normalize_formulation(formulation: int | str | None) -> str:
    """``0, 1, 2, "edge"`` (or their strings) to the canonical string; ``None`` means 2."""
    f = "2" if formulation is None else str(formulation).strip().lower()
    if f not in FORMULATIONS:
        raise InvalidConfiguration(f"unknown formulation {formulation!r}; use 0, 1, 2 or edge")
    return f


def build_model(A: PointConfiguration, formulation: int | str = 2, fine: bool = True) -> LPModel:
    """The LP model of a formulation (columns labelled by simplices or edges).

    Formulation 2 uses the vectorized cocircuit builder when the cocircuit form is valid
    (every hull facet has d points) and the interior+volume form of
    :func:`formulations.formulation2.formulation2` otherwise.
    """
    f = normalize_formulation(formulation)
    A.require_full_dimension("a triangulation formulation")
    if f == "edge":
        if not fine:
            raise InvalidConfiguration("the edge formulation describes spanning (fine) triangulations only")
        return edge_model(A)[0]
    if f == "2":
        from formulations.formulation0 import d_simplices
        from formulations.formulation2 import formulation2, non_simplicial_facet

        if non_simplicial_facet(A) is None:
            simps = d_simplices(A, fine)
            return cocircuit_model(A, simps, name=f"Formulation 2{' (fine)' if fine else ''}, cocircuit form")
        return from_system(formulation2(A, fine=fine))
    if f == "1":
        from formulations.formulation1 import formulation1

        return from_system(formulation1(A, fine=fine))
    from formulations.formulation0 import formulation0

    return from_system(formulation0(A, fine=fine))


def _edge_cost(
    A: PointConfiguration, edges: Sequence[Simplex], objective: str | Mapping[Any, Any]
) -> LinearCost:
    from formulations.objectives import squared_volume

    if isinstance(objective, Mapping):
        return linear_cost(A, edges, objective)  # rational user costs on edges
    if objective != "weight":
        raise InvalidConfiguration(
            f"the edge formulation supports the weight objective only, not {objective!r}"
        )
    rad = tuple(squared_volume(A, e) for e in edges)
    values = np.sqrt(np.array([float(r) for r in rad], dtype=np.float64))
    return LinearCost(
        "weight", "min", values, rad, [{j: Fraction(1)} for j in range(len(edges))], "total edge length"
    )


def model_cost(
    A: PointConfiguration, model: LPModel, formulation: str, objective: str | Mapping[Any, Any]
) -> LinearCost:
    """The exact cost of ``objective`` on the columns of ``model`` (0 on lower simplices)."""
    if formulation == "edge":
        return _edge_cost(A, model.labels, objective)  # type: ignore[arg-type]
    d = A.d
    top = [j for j, s in enumerate(model.labels) if isinstance(s, tuple) and len(s) == d + 1]
    cost = linear_cost(A, [model.labels[j] for j in top], objective)  # type: ignore[misc]
    if len(top) == model.n_cols:
        return cost
    values = np.zeros(model.n_cols)
    terms: list[dict[int, Fraction]] = [{} for _ in range(model.n_cols)]
    for k, j in enumerate(top):
        values[j] = cost.values[k]
        terms[j] = cost.terms[k]
    return LinearCost(cost.name, cost.sense, values, cost.radicands, terms, cost.note)


def triangles_of_edges(A: PointConfiguration, edges: Sequence[Simplex]) -> list[Simplex]:
    """The triangles of a planar triangulation given by its edge set: the empty 3-cliques."""
    from geometry.empty import is_empty

    adj: dict[int, set[int]] = {}
    for i, j in edges:
        adj.setdefault(i, set()).add(j)
        adj.setdefault(j, set()).add(i)
    out = []
    for i, j in edges:
        for k in adj[i] & adj[j]:
            if k > j and A.orientation((i, j, k)) != 0 and is_empty(A, (i, j, k)):
                out.append((i, j, k))
    return sorted(out)


def check_triangulation(A: PointConfiguration, simplices: Sequence[Simplex], fine: bool) -> None:
    """Raise :class:`SolverFailed` unless ``simplices`` is a (fine) triangulation, exactly."""
    from geometry.triangulation import Triangulation

    T = Triangulation(A, simplices)
    rep = T.check()
    if not rep.valid:
        raise SolverFailed(f"the solver's answer is not a triangulation: {rep.reason}")
    if fine and not T.is_fine():
        missing = sorted(set(range(A.n)) - set(T.used_points))
        raise SolverFailed(f"the solver's triangulation is not fine: points {missing} are unused")
