"""Exact LP results and their certificates, and the HiGHS path of :meth:`Polytope.optimize`.

Split out of :mod:`polytopes.polytope`, which re-exports every name.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any, Literal

from geometry.errors import CertificateRejected
from polytopes.constraint import _ZERO, Constraint, Sense, Vector, exact_solve


@dataclass(frozen=True)
class LPResult:
    """Outcome of :meth:`Polytope.optimize`.

    ``status`` is ``"optimal"``, ``"infeasible"`` or ``"unbounded"``.  ``guarantee`` says why
    the answer is exact: ``"exact-cdd"`` (cddlib's GMP LP), ``"highs+exact-check"`` (HiGHS's
    basis, re-solved and re-checked in rationals), or ``"exact-vertices"`` (the optimum over the
    exact vertex list).  ``duals`` (one per entry of ``constraints``, >= 0 on inequalities)
    satisfy ``sum duals[i] * a_i = s * c`` and ``sum duals[i] * b_i = s * value`` with
    ``s = +1`` for max and ``-1`` for min; :meth:`check` re-verifies this from scratch.
    """

    status: Literal["optimal", "infeasible", "unbounded"]
    value: Fraction | None
    vertex: Vector | None
    sense: Sense
    objective: Vector
    guarantee: str
    duals: Vector | None = None
    constraints: tuple[Constraint, ...] | None = field(default=None, repr=False)
    note: str = ""

    def check(self) -> None:
        """Re-verify feasibility and dual optimality exactly; raise CertificateRejected."""
        if self.status != "optimal" or self.vertex is None:
            raise CertificateRejected(f"no optimality certificate for status {self.status}")
        if self.constraints is None or self.duals is None:
            raise CertificateRejected(f"{self.guarantee} result carries no dual certificate")
        check_lp_certificate(self.constraints, self.objective, self.sense, self.vertex, self.duals)


def check_lp_certificate(
    constraints: Sequence[Constraint],
    objective: Sequence[Fraction],
    sense: Sense,
    vertex: Sequence[Fraction],
    duals: Sequence[Fraction],
) -> None:
    """Check exactly that ``vertex`` is optimal, using the dual multipliers ``duals``.

    Checks: the vertex satisfies every constraint; ``duals[i] >= 0`` for inequalities;
    ``sum duals[i] * a_i == s * objective`` and ``sum duals[i] * b_i == s * objective.vertex``
    (``s = 1`` for max, ``-1`` for min), so weak duality proves optimality.  Raises
    :class:`CertificateRejected` naming the failing constraint or coordinate.
    """
    s = 1 if sense == "max" else -1
    if len(duals) != len(constraints):
        raise CertificateRejected(f"{len(duals)} duals for {len(constraints)} constraints")
    n = len(objective)
    combo = [_ZERO] * n
    rhs = _ZERO
    for i, (c, y) in enumerate(zip(constraints, duals, strict=True)):
        if not c.is_satisfied_by(vertex):
            raise CertificateRejected(f"vertex violates constraint {i} ({c})")
        if y == 0:
            continue
        if y < 0 and not c.equality:
            raise CertificateRejected(f"negative multiplier {y} on inequality {i} ({c})")
        for j, a in c._sparse:
            combo[j] += y * a
        rhs += y * c.rhs
    for j in range(n):
        if combo[j] != s * objective[j]:
            raise CertificateRejected(f"dual combination differs from the objective at x{j}")
    value = sum((a * x for a, x in zip(objective, vertex, strict=True)), _ZERO)
    if rhs != s * value:
        raise CertificateRejected(f"duality gap: dual bound {s * rhs} != primal value {value}")


# ------------------------------------------------------------------------------- HiGHS
def _lp_highs(constraints: tuple[Constraint, ...], c: Vector, sense: Sense) -> LPResult | str:
    """Solve with HiGHS, then snap to an exact vertex and certify it; a reason on failure.

    The nonbasic columns sit at their (exact) bounds and the nonbasic rows are tight, so the
    basic columns solve a square rational system.  Duals solve the transposed system on the
    basic columns; reduced costs give the bound multipliers.  Everything is then re-checked
    by :func:`check_lp_certificate`.
    """
    import highspy

    if any(not con._sparse and con.rhs < 0 for con in constraints):
        return "a constraint 0 <= b with b < 0 is present"
    lp, row_src, lo_src, up_src = highs_lp(constraints, c, sense)
    from polytopes.highs import new_highs

    h = new_highs()
    h.setOptionValue("output_flag", False)
    h.passModel(lp)
    h.run()
    if h.getModelStatus() != highspy.HighsModelStatus.kOptimal:
        return f"HiGHS status {h.modelStatusToString(h.getModelStatus())}"
    basis = h.getBasis()
    if not basis.valid:
        return "HiGHS returned no valid basis"
    bs = highspy.HighsBasisStatus
    n = len(c)
    x: list[Fraction | None] = [None] * n
    at: dict[int, int] = {}  # nonbasic column -> constraint index of its active bound
    basic: list[int] = []
    for j, stat in enumerate(basis.col_status):
        src = lo_src[j] if stat == bs.kLower else up_src[j] if stat == bs.kUpper else None
        if stat == bs.kBasic:
            basic.append(j)
        elif src is None:
            return f"column {j} is nonbasic without a finite bound ({stat})"
        else:
            con = constraints[src]
            x[j] = con.rhs / con.coeffs[j]
            at[j] = src
    tight = [row_src[r] for r, stat in enumerate(basis.row_status) if stat in (bs.kLower, bs.kUpper)]
    if len(tight) != len(basic):
        return f"{len(tight)} tight rows for {len(basic)} basic columns"
    pos = {j: k for k, j in enumerate(basic)}
    mat = [[_ZERO] * len(basic) for _ in tight]
    rhs = []
    for r, i in enumerate(tight):
        b = constraints[i].rhs
        for j, a in constraints[i]._sparse:
            if j in pos:
                mat[r][pos[j]] = a
            else:
                b -= a * x[j]  # type: ignore[operator]
        rhs.append(b)
    xb = exact_solve(mat, rhs)
    if xb is None:
        return "the HiGHS basis matrix is singular in exact arithmetic"
    for j, v in zip(basic, xb, strict=True):
        x[j] = v
    vertex = tuple(v if v is not None else _ZERO for v in x)
    s = 1 if sense == "max" else -1
    yt = exact_solve([list(col) for col in zip(*mat, strict=True)] if mat else [], [s * c[j] for j in basic])
    if yt is None:  # pragma: no cover - same matrix as above
        return "singular dual system"
    duals = [_ZERO] * len(constraints)
    reduced = [s * cj for cj in c]
    for i, yi in zip(tight, yt, strict=True):
        duals[i] = yi
        for j, a in constraints[i]._sparse:
            reduced[j] -= yi * a
    for j, src in at.items():
        lo, up = lo_src[j], up_src[j]
        if (
            lo is not None
            and up is not None
            and x[j]
            == constraints[lo].rhs / constraints[lo].coeffs[j]
            == (constraints[up].rhs / constraints[up].coeffs[j])
        ):  # a fixed column: the bound whose multiplier has the right sign
            src = up if reduced[j] >= 0 else lo
        duals[src] += reduced[j] / constraints[src].coeffs[j]
    value = sum((a * v for a, v in zip(c, vertex, strict=True)), _ZERO)
    try:
        check_lp_certificate(constraints, c, sense, vertex, duals)
    except CertificateRejected as exc:
        return f"exact check failed: {exc}"
    return LPResult("optimal", value, vertex, sense, c, "highs+exact-check", tuple(duals), constraints)


def highs_lp(
    constraints: Sequence[Constraint],
    objective: Sequence[Fraction],
    sense: Sense,
    *,
    bounds: bool = True,
) -> tuple[Any, list[int], list[int | None], list[int | None]]:
    """A ``highspy.HighsLp`` for ``sense objective.x`` subject to ``constraints`` (doubles).

    With ``bounds=True`` single-variable constraints become column bounds (the tightest per
    side; the others are implied) and empty rows are dropped; with ``bounds=False`` every
    constraint is a row and columns are free.  Returns the model, the constraint index of
    each row, and per column the index of the constraint giving its lower / upper bound.
    """
    import highspy
    import numpy as np

    n = len(objective)
    inf = highspy.kHighsInf
    lo: list[Fraction | None] = [None] * n
    up: list[Fraction | None] = [None] * n
    lo_src: list[int | None] = [None] * n
    up_src: list[int | None] = [None] * n
    row_src: list[int] = []
    start: list[int] = [0]
    index: list[int] = []
    value: list[float] = []
    rlo: list[float] = []
    rup: list[float] = []
    for i, c in enumerate(constraints):
        sp = c._sparse
        if bounds and len(sp) == 1:
            j, a = sp[0]
            bnd = c.rhs / a
            u, low = up[j], lo[j]
            if (c.equality or a > 0) and (u is None or bnd < u):
                up[j], up_src[j] = bnd, i
            if (c.equality or a < 0) and (low is None or bnd > low):
                lo[j], lo_src[j] = bnd, i
            continue
        if bounds and not sp:
            continue  # 0 <= b: the caller checks it exactly
        row_src.append(i)
        index.extend(j for j, _ in sp)
        value.extend(float(a) for _, a in sp)
        start.append(len(index))
        rup.append(float(c.rhs))
        rlo.append(float(c.rhs) if c.equality else -inf)
    lp = highspy.HighsLp()
    lp.num_col_, lp.num_row_ = n, len(row_src)
    lp.col_cost_ = np.array([float(x) for x in objective], dtype=np.float64)
    lp.col_lower_ = np.array([-inf if v is None else float(v) for v in lo], dtype=np.float64)
    lp.col_upper_ = np.array([inf if v is None else float(v) for v in up], dtype=np.float64)
    lp.row_lower_ = np.array(rlo, dtype=np.float64)
    lp.row_upper_ = np.array(rup, dtype=np.float64)
    lp.a_matrix_.format_ = highspy.MatrixFormat.kRowwise
    lp.a_matrix_.num_col_, lp.a_matrix_.num_row_ = n, len(row_src)
    lp.a_matrix_.start_ = np.array(start, dtype=np.int32)
    lp.a_matrix_.index_ = np.array(index, dtype=np.int32)
    lp.a_matrix_.value_ = np.array(value, dtype=np.float64)
    lp.sense_ = highspy.ObjSense.kMaximize if sense == "max" else highspy.ObjSense.kMinimize
    return lp, row_src, lo_src, up_src
