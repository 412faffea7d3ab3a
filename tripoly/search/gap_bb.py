"""Branch and bound on edges over the (1.2) LP: the MWT of the gap hunt and its certificate.

With several interior points the star dynamic program no longer applies.  The MWT is then
found, and bounded below for the certificate, by a depth-first branch and bound whose
nodes are LPs over all empty triangles (YY (1.2), bounds ``0 <= x <= 1``, HiGHS with warm
starts).  A node fixes some edges *in* or *out*; the triangles no triangulation of the
node's class can use -- those with an edge crossing an edge that is in, those having an
edge that is out -- are not deleted but *penalized*: their cost is raised by ``M``.  Every
triangulation of the class keeps its length as its cost, so each node LP is a relaxation
of the class for any ``M >= 0`` and never infeasible.

A leaf of the certificate is a node whose LP bound reaches the target; it carries rational
row duals ``y`` (HiGHS' duals rounded to multiples of ``2^-32``) and ``M``, and the
verifier (:mod:`proofs.verify_gap`) re-derives the bound ``y.b + sum_t min(0, d_t)``
(``d_t = c_t - y.A_t`` with rigorous lower ends of the lengths; ``x <= 1``) from the points
alone, so rounding cannot make it wrong.

Branching: the edge whose LP value ``x_e`` is most fractional; the side ``x_e`` rounds to
first.

Examples
--------
>>> from tripoly.search.gap_eval import lp_data
>>> P = [(0, 0), (100, 0), (100, 100), (0, 100), (30, 40), (60, 55)]
>>> w, tris, nodes = branch_and_bound(lp_data(P))
>>> round(w, 6), len(tris)
(834.460962, 6)
"""

from __future__ import annotations

import math
from fractions import Fraction
from typing import Any

import highspy
import numpy as np

from tripoly.search.gap_eval import LPData

DUAL_DEN = 1 << 32
"""Denominator of the rounded duals of a certificate's leaves."""


class _Model:
    """The node LPs: one HiGHS model, costs changed in place (warm starts)."""

    def __init__(self, D: LPData) -> None:
        self.D = D
        A = D.A.tocsc()
        h = highspy.Highs()
        h.setOptionValue("output_flag", False)
        lp = highspy.HighsLp()
        lp.num_col_, lp.num_row_ = A.shape[1], A.shape[0]
        lp.col_cost_ = D.cost
        lp.col_lower_ = np.zeros(A.shape[1])
        lp.col_upper_ = np.ones(A.shape[1])
        lp.row_lower_ = D.rhs
        lp.row_upper_ = D.rhs
        lp.a_matrix_.format_ = highspy.MatrixFormat.kColwise
        lp.a_matrix_.start_ = A.indptr
        lp.a_matrix_.index_ = A.indices
        lp.a_matrix_.value_ = A.data
        h.passModel(lp)
        self.h = h
        self.absA = abs(D.A).tocsr()
        self.count = np.where(D.hull_row, 1.0, 2.0)
        self.M = float(D.length[D.hull_row].sum())  # the perimeter: larger than any triangle
        self.idx = np.arange(len(D.cost), dtype=np.int32)
        E = D.edges
        Q = D.points
        # cross[r, s]: the segments of rows r and s cross (four distinct endpoints)
        a, b = E[:, 0], E[:, 1]

        def o(p: np.ndarray, q: np.ndarray, r: np.ndarray) -> np.ndarray:
            return np.sign(
                (Q[q, 0] - Q[p, 0]) * (Q[r, 1] - Q[p, 1]) - (Q[q, 1] - Q[p, 1]) * (Q[r, 0] - Q[p, 0])
            )

        A1, B1 = a[:, None], b[:, None]
        A2, B2 = a[None, :], b[None, :]
        cr = (o(A1, B1, A2) * o(A1, B1, B2) < 0) & (o(A2, B2, A1) * o(A2, B2, B1) < 0)
        self.crossing = cr[:, D.tri_edges].any(axis=2)  # rows x triangles
        self.contains = np.zeros((len(E), len(D.cost)), dtype=bool)
        for k in range(3):
            self.contains[D.tri_edges[:, k], np.arange(len(D.cost))] = True

    def solve(self, removed: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
        c = self.D.cost + self.M * removed
        self.h.changeColsCost(len(c), self.idx, c)
        self.h.run()
        st = self.h.getModelStatus()
        if st != highspy.HighsModelStatus.kOptimal:
            raise ValueError(f"node LP: HiGHS returned {self.h.modelStatusToString(st)}")
        sol = self.h.getSolution()
        x = np.asarray(sol.col_value)
        y = np.asarray(sol.row_dual)
        return float(self.h.getInfo().objective_function_value), x, y

    def edge_values(self, x: np.ndarray) -> np.ndarray:
        return np.asarray(self.absA @ x) / self.count


def _leaf(m: _Model, removed: np.ndarray, y: np.ndarray) -> tuple[float, dict[str, Any]]:
    """The rounded duals of a leaf and the (float, conservative) bound they give."""
    yr = np.rint(y * DUAL_DEN)
    yq = yr / DUAL_DEN
    c = m.D.cost + m.M * removed
    d = c - m.D.A.T @ yq
    bound = float(yq @ m.D.rhs + np.minimum(d, 0).sum())
    bound -= 1e-6 + 1e-12 * abs(bound)  # float slack (rounding of y, sums); the verifier decides exactly
    duals = [
        [["edge", int(m.D.edges[r, 0]), int(m.D.edges[r, 1])], _q(int(yr[r]))] for r in np.flatnonzero(yr)
    ]
    M = Fraction(math.ceil(m.M))
    return bound, {"penalty": str(M), "duals": duals}


def _q(num: int) -> str:
    f = Fraction(num, DUAL_DEN)
    return str(f.numerator) if f.denominator == 1 else f"{f.numerator}/{f.denominator}"


def branch_and_bound(
    D: LPData,
    target: float | None = None,
    node_limit: int = 20000,
    rtol: float = 1e-10,
) -> tuple[float, list[tuple[int, int, int]], Any]:
    """The MWT by branch and bound over edges.

    Without ``target``: the minimum weight (float), its triangles and the node count.
    With ``target``: a certificate tree whose every leaf bound is ``>= target`` (the
    weight and triangles of the best triangulation met, and the tree as the third value);
    raises ValueError if a node's LP is integral below the target or ``node_limit`` is hit.
    """
    m = _Model(D)
    m.M = float(math.ceil(m.M))
    best: list[Any] = [math.inf, None]
    nodes = [0]

    def node(removed: np.ndarray, fixed: np.ndarray) -> Any:
        nodes[0] += 1
        if nodes[0] > node_limit:
            raise ValueError(f"branch and bound: more than {node_limit} nodes")
        val, x, y = m.solve(removed)
        xr = np.rint(x)
        integral = bool(np.abs(x - xr).max(initial=0) < 1e-9) and not (removed & (xr > 0)).any()
        if integral and val < best[0]:
            best[0], best[1] = val, np.flatnonzero(xr > 0.5)
        if target is not None:
            bound, leaf = _leaf(m, removed, y)
            if bound >= target:
                return leaf
            if integral:
                raise ValueError(f"a triangulation of weight {val} is below the target {target}")
        elif val >= best[0] - rtol * abs(best[0]) or integral:
            return None
        xe = m.edge_values(x)
        frac = np.minimum(xe, 1 - xe)
        frac[fixed] = -1.0
        r = int(np.argmax(frac))
        if frac[r] < 1e-9:
            raise ValueError("branch and bound: a fractional LP optimum with integral edges")
        with_first = xe[r] >= 0.5
        out: dict[str, Any] = {"edge": [int(D.edges[r, 0]), int(D.edges[r, 1])]}
        sides = [("with", m.crossing[r]), ("without", m.contains[r])]
        if not with_first:
            sides.reverse()
        fix = fixed.copy()
        fix[r] = True
        for name, kill in sides:
            out[name] = node(removed | kill, fix)
        return out

    tree = node(np.zeros(len(D.cost), dtype=bool), np.zeros(len(D.edges), dtype=bool))
    if best[1] is None:
        raise ValueError("branch and bound: no triangulation found")
    tris = [tuple(int(v) for v in D.tris[j]) for j in best[1]]
    return best[0], tris, (tree if target is not None else nodes[0])  # type: ignore[return-value]
