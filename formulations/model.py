"""Linear and integer programs over the formulations, handed to HiGHS.

An :class:`LPModel` is ``min c x`` subject to ``row_lower <= A x <= row_upper`` and
``col_lower <= x <= col_upper``, with the matrix kept twice: exactly (:class:`ExactMatrix`,
integer rows with a positive integer scale per row, for :mod:`formulations.certify`) and as
a float CSC matrix for HiGHS (``highspy.Highs.passModel`` with a column-wise ``HighsLp``).
Floats are what the solver sees; every answer is checked against the exact data.

Builders:

- :func:`from_system` -- any :class:`~formulations.system.LinearSystem` (Formulations 0, 1, 2,
  the edge formulation);
- :func:`cocircuit_model` -- Formulation 2 in cocircuit form built directly from the
  d-simplices with vectorized exact orientations (same rows as
  :func:`formulations.formulation2.formulation2`, cross-checked in the tests), for the large
  instances of TI Tables 2 and 3.

Solver options (:class:`SolverOptions`): a time limit, threads, HiGHS' algorithm, and
``mip_rel_gap = 0`` -- HiGHS' default relative gap ``1e-4`` would let it stop before
optimality, so tripoly sets 0 whenever it claims an optimum.

References
----------
.. [TI] Tajima-Imai 1998, §2.3.1 (cocircuit form), §4 (experiments).
.. [HiGHS] Q. Huangfu, J. A. J. Hall, Parallelizing the dual revised simplex method,
   Math. Prog. Comp. 10 (2018) 119-142.

Examples
--------
>>> from geometry.configuration import PointConfiguration
>>> sq = PointConfiguration([[0, 0], [1, 0], [1, 1], [0, 1]])
>>> m = cocircuit_model(sq, [(0, 1, 2), (0, 1, 3), (0, 2, 3), (1, 2, 3)])
>>> m.n_rows, m.n_cols, m.nnz
(6, 4, 12)
>>> sol = solve_lp(m, [1.0, 2.0, 1.0, 2.0])
>>> sol.status, round(sol.value, 9)
('optimal', 2.0)
"""

from __future__ import annotations

import math
import time
from collections.abc import Hashable, Iterator, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np
import scipy.sparse

from geometry.configuration import PointConfiguration, Simplex
from geometry.errors import InvalidConfiguration, SolverFailed

INF = math.inf


# ---------------------------------------------------------------------------- exact matrix
@dataclass
class ExactMatrix:
    """An exact sparse matrix in CSR form with integer entries after row scaling.

    Row ``i`` reads ``sum_j num[k] x_{indices[k]}`` (``k`` in ``indptr[i]:indptr[i+1]``)
    divided by ``row_den[i]``; the row bounds are ``lo[i] / row_den[i]`` and
    ``hi[i] / row_den[i]`` (``None``: infinite).  So ``row_den[i] * (row i)`` is an integer
    row with integer bounds.
    """

    n_cols: int
    indptr: np.ndarray
    indices: np.ndarray
    num: list[int]
    row_den: list[int]
    lo: list[int | None]
    hi: list[int | None]

    @property
    def n_rows(self) -> int:
        """Number of rows."""
        return len(self.row_den)

    def row(self, i: int) -> Iterator[tuple[int, int]]:
        """``(column, integer coefficient)`` of row ``i`` (scaled by ``row_den[i]``)."""
        for k in range(int(self.indptr[i]), int(self.indptr[i + 1])):
            yield int(self.indices[k]), self.num[k]

    def fraction_row(self, i: int) -> dict[int, Fraction]:
        """Row ``i`` with its true (unscaled) rational coefficients."""
        den = self.row_den[i]
        return {j: Fraction(a, den) for j, a in self.row(i)}

    def int64(self) -> np.ndarray | None:
        """The scaled integer entries as int64, or ``None`` if some entry is too large."""
        if all(-(2**62) < a < 2**62 for a in self.num):
            return np.array(self.num, dtype=np.int64)
        return None

    def float_csc(self) -> scipy.sparse.csc_matrix:
        """The true matrix in floats (solver boundary), column-wise."""
        vals = (
            np.array(
                [
                    a / self.row_den[i]
                    for i in range(self.n_rows)
                    for a in self.num[self.indptr[i] : self.indptr[i + 1]]
                ],
                dtype=np.float64,
            )
            if any(d != 1 for d in self.row_den)
            else np.array(self.num, dtype=np.float64)
        )
        csr = scipy.sparse.csr_matrix((vals, self.indices, self.indptr), shape=(self.n_rows, self.n_cols))
        return csr.tocsc()


@dataclass
class LPModel:
    """A linear program over labelled columns, exact and float.

    Attributes
    ----------
    labels : tuple
        One label per column (a d-simplex, or an edge).
    exact : ExactMatrix
    col_lower, col_upper : list of int or None
        Integer column bounds (``None`` for no upper bound).
    row_names : list of str
    name : str
    cost_columns : list of int
        The columns that carry a cost (Formulation 1 has lower-dimensional simplices too).
    """

    labels: tuple[Simplex, ...]
    exact: ExactMatrix
    col_lower: list[int]
    col_upper: list[int | None]
    row_names: list[str]
    name: str = ""
    _csc: scipy.sparse.csc_matrix | None = field(default=None, repr=False)
    _row_scale: np.ndarray | None = field(default=None, repr=False)

    @property
    def n_rows(self) -> int:
        """Number of rows."""
        return self.exact.n_rows

    @property
    def n_cols(self) -> int:
        """Number of columns."""
        return len(self.labels)

    @property
    def nnz(self) -> int:
        """Number of nonzero matrix entries."""
        return len(self.exact.num)

    @property
    def row_scale(self) -> np.ndarray:
        """Powers of two ``s_i``: HiGHS sees row ``i`` divided by ``s_i`` (largest entry in
        ``[1, 2)``), so that e.g. the volume row of Formulations 0/1 is not badly scaled.
        Duals of the scaled rows are divided by ``s_i`` to get duals of the true rows
        (:meth:`true_row_duals`)."""
        if self._row_scale is None:
            E = self.exact
            sc = np.ones(E.n_rows)
            for i in range(E.n_rows):
                seg = E.num[int(E.indptr[i]) : int(E.indptr[i + 1])]
                if seg:
                    big = max(abs(a) for a in seg) / E.row_den[i]
                    if big > 16 or big < 1 / 16:
                        sc[i] = 2.0 ** math.floor(math.log2(big))
            self._row_scale = sc
        return self._row_scale

    def true_row_duals(self, y: np.ndarray) -> np.ndarray:
        """Duals (or a Farkas ray) of the rows HiGHS saw, as multipliers of the true rows."""
        return np.asarray(y, dtype=np.float64) / self.row_scale

    @property
    def csc(self) -> scipy.sparse.csc_matrix:
        """The float matrix, rows divided by :attr:`row_scale` (cached)."""
        if self._csc is None:
            csr = self.exact.float_csc().tocsr()
            sc = self.row_scale
            if np.any(sc != 1):
                csr = scipy.sparse.diags(1.0 / sc) @ csr
            self._csc = csr.tocsc()
        return self._csc

    def row_bounds_float(self) -> tuple[np.ndarray, np.ndarray]:
        """Float row bounds with ``+-inf`` (of the rows HiGHS sees: divided by :attr:`row_scale`)."""
        E = self.exact
        sc = self.row_scale
        lo = np.array(
            [-INF if v is None else v / E.row_den[i] / sc[i] for i, v in enumerate(E.lo)], dtype=np.float64
        )
        hi = np.array(
            [INF if v is None else v / E.row_den[i] / sc[i] for i, v in enumerate(E.hi)], dtype=np.float64
        )
        return lo, hi

    def col_bounds_float(self) -> tuple[np.ndarray, np.ndarray]:
        """Float column bounds with ``+inf``."""
        return (
            np.array(self.col_lower, dtype=np.float64),
            np.array([INF if u is None else u for u in self.col_upper], dtype=np.float64),
        )

    def equations(self) -> int:
        """Number of equality rows."""
        return sum(1 for a, b in zip(self.exact.lo, self.exact.hi, strict=True) if a is not None and a == b)

    def sizes(self) -> dict[str, int]:
        """``{"variables", "equations", "inequalities", "nonzeros"}``."""
        eq = self.equations()
        return {
            "variables": self.n_cols,
            "equations": eq,
            "inequalities": self.n_rows - eq,
            "nonzeros": self.nnz,
        }

    def column_index(self) -> dict[Simplex, int]:
        """``{label: column}``."""
        return {lab: j for j, lab in enumerate(self.labels)}

    def check_integral_point(self, cols: Sequence[int]) -> list[str]:
        """Names of the rows and bounds violated by the 0/1 vector with ones at ``cols``, exactly."""
        ones = set(cols)
        bad = []
        E = self.exact
        for i in range(E.n_rows):
            v = sum(a for j, a in E.row(i) if j in ones)
            lo, hi = E.lo[i], E.hi[i]
            if (lo is not None and v < lo) or (hi is not None and v > hi):
                bad.append(self.row_names[i])
        for j in ones:
            u = self.col_upper[j]
            if u is not None and u < 1:
                bad.append(f"upper bound of {self.labels[j]}")
        return bad

    def restricted(self, keep: Sequence[int], name: str | None = None) -> LPModel:
        """The model on the columns ``keep`` (the others fixed at 0, i.e. deleted)."""
        keep = list(keep)
        new = {j: k for k, j in enumerate(keep)}
        E = self.exact
        indptr = [0]
        indices: list[int] = []
        num: list[int] = []
        for i in range(E.n_rows):
            for j, a in E.row(i):
                k = new.get(j)
                if k is not None:
                    indices.append(k)
                    num.append(a)
            indptr.append(len(indices))
        X = ExactMatrix(
            len(keep),
            np.array(indptr, dtype=np.int64),
            np.array(indices, dtype=np.int64),
            num,
            list(E.row_den),
            list(E.lo),
            list(E.hi),
        )
        return LPModel(
            tuple(self.labels[j] for j in keep),
            X,
            [self.col_lower[j] for j in keep],
            [self.col_upper[j] for j in keep],
            list(self.row_names),
            self.name if name is None else name,
        )


# ---------------------------------------------------------------------------- builders
def _int_bound(b: Fraction | None, scale: int) -> int | None:
    return None if b is None else int(b * scale)


def from_system(system: Any, upper_one: bool = True) -> LPModel:
    """An :class:`LPModel` from a :class:`~formulations.system.LinearSystem`, exactly.

    Parameters
    ----------
    system : LinearSystem
    upper_one : bool
        Give every column without an upper bound the bound 1 (valid for all the
        triangulation formulations: Formulation 2 implies ``x <= 1``, TI §2.3).
    """
    indptr = [0]
    indices: list[int] = []
    num: list[int] = []
    row_den: list[int] = []
    lo: list[int | None] = []
    hi: list[int | None] = []
    names: list[str] = []
    for r in system.rows:
        dens = [c.denominator for c in r.coeffs.values()] + [Fraction(r.rhs).denominator]
        s = math.lcm(*dens) if dens else 1
        for j in sorted(r.coeffs):
            c = r.coeffs[j]
            if c != 0:
                indices.append(j)
                num.append(int(c * s))
        indptr.append(len(indices))
        row_den.append(s)
        rhs = Fraction(r.rhs)
        lo.append(_int_bound(rhs, s) if r.sense in (">=", "==") else None)
        hi.append(_int_bound(rhs, s) if r.sense in ("<=", "==") else None)
        names.append(r.name)
    col_lower = []
    col_upper: list[int | None] = []
    for j in range(system.n_variables):
        lw = system.lower[j]
        up = system.upper[j]
        if lw is None or Fraction(lw).denominator != 1 or (up is not None and Fraction(up).denominator != 1):
            raise InvalidConfiguration(
                f"column {system.labels[j]}: tripoly's models need integer bounds, got [{lw}, {up}]"
            )
        col_lower.append(int(lw))
        col_upper.append(int(up) if up is not None else (1 if upper_one else None))
    E = ExactMatrix(
        system.n_variables,
        np.array(indptr, dtype=np.int64),
        np.array(indices, dtype=np.int64),
        num,
        row_den,
        lo,
        hi,
    )
    return LPModel(tuple(system.labels), E, col_lower, col_upper, names, system.name)  # labels: simplices


def cocircuit_model(A: PointConfiguration, simps: Sequence[Simplex], name: str = "") -> LPModel:
    """Formulation 2 in cocircuit form, built with vectorized exact orientations.

    The rows are those of :func:`formulations.formulation2.formulation2` with
    ``form="cocircuit"``: one per boundary (d-1)-simplex (coefficients +1 on the simplices
    containing it, right-hand side 1) and one per interior (d-1)-simplex in some column
    (coefficient ``orientation(e, a)`` for the column ``e ∪ {a}``, right-hand side 0).
    Valid when every hull facet has exactly d points; columns get ``0 <= x <= 1``.

    Raises
    ------
    NotInGeneralPosition
        If a hull facet holds more than d points (use :func:`from_system` with the
        interior+volume form of :func:`~formulations.formulation2.formulation2`).
    """
    from formulations.formulation2 import resolve_form
    from geometry.hull import boundary_simplices
    from geometry.predicates import determinants

    resolve_form(A, "cocircuit")
    d, n = A.d, A.n
    S = np.asarray(simps, dtype=np.int64).reshape(len(simps), d + 1)
    m = S.shape[0]
    if m:
        sgn = np.sign(np.asarray(determinants(A, S.astype(np.intp)))).astype(np.int64)
        if np.any(sgn == 0):
            bad = tuple(int(v) for v in S[int(np.flatnonzero(sgn == 0)[0])])
            raise InvalidConfiguration(
                f"the column {bad} is not a d-simplex (its points are affinely dependent)"
            )
    else:
        sgn = np.zeros(0, dtype=np.int64)
    # keys of the facets: mixed radix in base n, lexicographic like the tuples
    keys = []
    signs = []
    for v in range(d + 1):
        f = np.delete(S, v, axis=1)
        key = np.zeros(m, dtype=object if n**d >= 2**62 else np.int64)
        for c in range(d):
            key = key * n + f[:, c]
        keys.append(key)
        signs.append(sgn * (-1) ** (d - v))
    boundary = sorted(boundary_simplices(A))

    def enc(f: Sequence[int]) -> int:
        k = 0
        for c in f:
            k = k * n + int(c)
        return k

    bkeys = np.array([enc(f) for f in boundary], dtype=keys[0].dtype if keys else np.int64)
    all_keys = np.concatenate([*keys, bkeys]) if m else bkeys
    uk, inv = np.unique(all_keys, return_inverse=True)
    n_entries = m * (d + 1)
    row_of_entry = inv[:n_entries]
    col_of_entry = np.tile(np.arange(m, dtype=np.int64), d + 1)
    val_of_entry = np.concatenate(signs) if m else np.zeros(0, dtype=np.int64)
    is_boundary = np.zeros(len(uk), dtype=bool)
    is_boundary[inv[n_entries:]] = True
    # boundary rows: all entries of one sign; flip to +1
    val_of_entry = np.where(is_boundary[row_of_entry], 1, val_of_entry)
    order = np.lexsort((col_of_entry, row_of_entry))
    rows_sorted = row_of_entry[order]
    counts = np.bincount(rows_sorted, minlength=len(uk))
    keep = is_boundary | (counts > 0)
    new_index = np.cumsum(keep) - 1
    kept_rows = np.flatnonzero(keep)
    indptr = np.zeros(len(kept_rows) + 1, dtype=np.int64)
    indptr[1:] = np.cumsum(counts[kept_rows])
    indices = col_of_entry[order]
    num = [int(v) for v in val_of_entry[order]]
    del new_index

    def dec(k: int) -> Simplex:
        out = []
        for _ in range(d):
            out.append(k % n)
            k //= n
        return tuple(reversed(out))

    names = [f"cocircuit {dec(int(uk[r]))}" for r in kept_rows]
    lo: list[int | None] = [1 if is_boundary[r] else 0 for r in kept_rows]
    E = ExactMatrix(m, indptr, indices.astype(np.int64), num, [1] * len(kept_rows), lo, list(lo))
    return LPModel(
        tuple(tuple(int(v) for v in s) for s in S),
        E,
        [0] * m,
        [1] * m,
        names,
        name or "Formulation 2 (cocircuit form)",
    )


# ---------------------------------------------------------------------------- HiGHS
def new_highs() -> Any:
    """A silent ``highspy.Highs`` object (banner swallowed, ``output_flag`` off)."""
    from polytopes.highs import new_highs as _new

    return _new()


@dataclass(frozen=True)
class SolverOptions:
    """Options passed to HiGHS.

    Attributes
    ----------
    time_limit : float or None
        Seconds.
    threads : int or None
    solver : str
        HiGHS' LP algorithm: ``"choose"``, ``"simplex"``, ``"ipm"``, ``"hipo"``, ``"pdlp"``.
    crossover : bool
        Run crossover after an interior point method (needed for a basis).
    mip_rel_gap : float
        0 when an optimum is claimed (HiGHS' default is 1e-4).
    mip_abs_gap : float
        0 as well: HiGHS' default ``1e-6`` stops branch and bound when the incumbent is
        within ``1e-6`` of the bound, and near-ties (the 13-gon + center on a fine grid has
        triangulations ``4e-8`` apart) then end at a non-optimal triangulation.
    presolve : bool
    output : bool
        HiGHS' log on stdout.
    random_seed : int
    tolerance : float or None
        Primal and dual feasibility tolerances (HiGHS default 1e-7); tripoly retries with
        1e-10 when an exact basis check finds a reduced cost of the wrong sign.
    """

    time_limit: float | None = None
    threads: int | None = None
    solver: str = "choose"
    crossover: bool = True
    mip_rel_gap: float = 0.0
    mip_abs_gap: float = 0.0
    presolve: bool = True
    output: bool = False
    random_seed: int = 0
    tolerance: float | None = None

    def apply(self, h: Any) -> None:
        """Set the options on a ``highspy.Highs`` object."""
        h.setOptionValue("output_flag", bool(self.output))
        if self.time_limit is not None:
            h.setOptionValue("time_limit", float(self.time_limit))
        if self.threads is not None:
            h.setOptionValue("threads", int(self.threads))
        h.setOptionValue("solver", self.solver)
        h.setOptionValue("run_crossover", "on" if self.crossover else "off")
        h.setOptionValue("mip_rel_gap", float(self.mip_rel_gap))
        h.setOptionValue("mip_abs_gap", float(self.mip_abs_gap))
        h.setOptionValue("presolve", "on" if self.presolve else "off")
        h.setOptionValue("random_seed", int(self.random_seed))
        if self.tolerance is not None:
            h.setOptionValue("primal_feasibility_tolerance", float(self.tolerance))
            h.setOptionValue("dual_feasibility_tolerance", float(self.tolerance))


def highs_model(
    model: LPModel,
    cost: Sequence[float] | np.ndarray,
    integer: bool = False,
    options: SolverOptions | None = None,
) -> Any:
    """A ``highspy.Highs`` object holding ``model`` with float costs (``integer``: 0/1 MIP)."""
    import highspy

    c = np.asarray(cost, dtype=np.float64)
    if c.shape != (model.n_cols,):
        raise ValueError(f"cost has shape {c.shape}, the model {model.n_cols} columns")
    h = new_highs()
    (options or SolverOptions()).apply(h)
    lp = highspy.HighsLp()
    lp.num_col_ = model.n_cols
    lp.num_row_ = model.n_rows
    lp.col_cost_ = c
    lo, hi = model.col_bounds_float()
    lp.col_lower_ = lo
    lp.col_upper_ = hi
    rlo, rhi = model.row_bounds_float()
    lp.row_lower_ = rlo
    lp.row_upper_ = rhi
    M = model.csc
    lp.a_matrix_.format_ = highspy.MatrixFormat.kColwise
    lp.a_matrix_.start_ = M.indptr.astype(np.int32)
    lp.a_matrix_.index_ = M.indices.astype(np.int32)
    lp.a_matrix_.value_ = M.data.astype(np.float64)
    if integer:
        lp.integrality_ = [highspy.HighsVarType.kInteger] * model.n_cols
    status = h.passModel(lp)
    if status == highspy.HighsStatus.kError:
        raise SolverFailed(f"HiGHS refused the model {model.name!r}")
    return h


def _names(model: LPModel) -> tuple[list[str], list[str]]:
    def lab(x: Hashable) -> str:
        if isinstance(x, tuple):
            return "x_" + "_".join(str(v) for v in x)
        return "x_" + str(x).replace(" ", "")

    rows = []
    for i, r in enumerate(model.row_names):
        s = "".join(ch if ch.isalnum() else "_" for ch in r).strip("_")
        rows.append(f"r{i}_{s}"[:200])
    return [lab(x) for x in model.labels], rows


def write_model(
    model: LPModel, path: str | Path, cost: Sequence[float] | np.ndarray | None = None, integer: bool = True
) -> Path:
    """Write the model as ``.lp`` or ``.mps`` (HiGHS ``writeModel``; format from the suffix).

    Column names are ``x_i_j_k`` for the simplex ``(i, j, k)``; rows ``r<i>_<name>``.
    """
    path = Path(path)
    if path.suffix.lower() not in (".lp", ".mps"):
        raise InvalidConfiguration(f"cannot write {path}: use a .lp or .mps file name")
    c = np.zeros(model.n_cols) if cost is None else np.asarray(cost, dtype=np.float64)
    h = highs_model(model, c, integer=integer)
    cols, rows = _names(model)
    for j, s in enumerate(cols):
        h.passColName(j, s)
    for i, s in enumerate(rows):
        h.passRowName(i, s)
    import highspy

    parent = Path(path).resolve().parent
    if not parent.is_dir():
        raise InvalidConfiguration(f"cannot write {path}: directory {parent} does not exist")
    if h.writeModel(str(path)) == highspy.HighsStatus.kError:
        raise SolverFailed(f"HiGHS could not write {path}")
    return path


# ---------------------------------------------------------------------------- solutions
@dataclass
class LPSolution:
    """What HiGHS returned (floats), plus timing.

    ``status`` is one of ``"optimal"``, ``"infeasible"``, ``"unbounded"``,
    ``"time-limit"``, ``"other: <HiGHS status>"``.
    """

    status: str
    value: float
    x: np.ndarray
    row_dual: np.ndarray
    col_dual: np.ndarray
    col_status: list[int] | None
    row_status: list[int] | None
    seconds: float
    iterations: int
    mip_gap: float | None = None
    mip_dual_bound: float | None = None
    nodes: int | None = None
    dual_valid: bool = False
    has_solution: bool = True


def _status(h: Any) -> str:
    import highspy

    st = h.getModelStatus()
    M = highspy.HighsModelStatus
    if st == M.kOptimal:
        return "optimal"
    if st == M.kInfeasible:
        return "infeasible"
    if st in (M.kUnbounded, M.kUnboundedOrInfeasible):
        return "unbounded" if st == M.kUnbounded else "infeasible-or-unbounded"
    if st == M.kTimeLimit:
        return "time-limit"
    return "other: " + h.modelStatusToString(st)


def collect(h: Any, seconds: float, mip: bool = False) -> LPSolution:
    """Read solution, duals, basis and statistics from a solved ``Highs`` object."""
    status = _status(h)
    sol = h.getSolution()
    info = h.getInfo()
    x = np.array(sol.col_value, dtype=np.float64)
    rd = np.array(sol.row_dual, dtype=np.float64)
    cd = np.array(sol.col_dual, dtype=np.float64)
    cs = rs = None
    if not mip:
        b = h.getBasis()
        if b.valid:
            cs = [int(v) for v in b.col_status]
            rs = [int(v) for v in b.row_status]
    value = float(info.objective_function_value) if x.size or status == "optimal" else math.nan
    return LPSolution(
        status,
        value,
        x,
        rd,
        cd,
        cs,
        rs,
        seconds,
        int(info.simplex_iteration_count) + int(info.ipm_iteration_count),
        float(info.mip_gap) if mip else None,
        float(info.mip_dual_bound) if mip else None,
        int(info.mip_node_count) if mip else None,
        bool(sol.dual_valid),
        int(info.primal_solution_status) == 2 and x.size > 0,
    )


def run(h: Any, mip: bool = False) -> LPSolution:
    """Run HiGHS and collect the answer."""
    import highspy

    t0 = time.perf_counter()
    st = h.run()
    dt = time.perf_counter() - t0
    if st == highspy.HighsStatus.kError:
        raise SolverFailed("HiGHS returned an error status")
    return collect(h, dt, mip=mip)


def solve_lp(
    model: LPModel, cost: Sequence[float] | np.ndarray, options: SolverOptions | None = None
) -> LPSolution:
    """Solve the LP relaxation with HiGHS; row duals are those of the true rows."""
    sol = run(highs_model(model, cost, integer=False, options=options))
    sol.row_dual = model.true_row_duals(sol.row_dual)
    return sol


def solve_mip(
    model: LPModel, cost: Sequence[float] | np.ndarray, options: SolverOptions | None = None
) -> LPSolution:
    """Solve the 0/1 program with HiGHS (``mip_rel_gap`` from the options, default 0)."""
    sol = run(highs_model(model, cost, integer=True, options=options), mip=True)
    if sol.row_dual.size == model.n_rows:
        sol.row_dual = model.true_row_duals(sol.row_dual)
    return sol


# ---------------------------------------------------------------------------- edge formulation
def edge_model(A: PointConfiguration) -> tuple[LPModel, int]:
    """The edge formulation of Kyoda et al. (KITT §2) for spanning triangulations.

    Columns: the segments with no point of A in them (:func:`geometry.empty.empty_simplices`
    with ``k = 1``), hull edges included -- the coordinates of
    :class:`polytopes.edge.EdgeGraph` with ``hull_edges=True``.  Rows: ``x_e + x_f <= 1``
    for every crossing pair (:func:`geometry.intersection.crossing_pairs`) and
    ``sum x = M`` with ``M = 3n - 3 - b`` (``b`` points on the hull boundary).  Returns the
    model and ``M``.

    Examples
    --------
    >>> from geometry.configuration import PointConfiguration
    >>> m, M = edge_model(PointConfiguration([[0, 0], [2, 0], [2, 2], [0, 2]]))
    >>> m.labels, M, m.row_names
    (((0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)), 5, ['cross (0, 2) (1, 3)', 'cardinality M'])
    """
    from geometry.empty import empty_simplices
    from geometry.hull import hull_facets
    from geometry.intersection import crossing_pairs

    if A.d != 2:
        raise InvalidConfiguration(f"the edge formulation is planar; the configuration lies in R^{A.d}")
    A.require_full_dimension("the edge formulation")
    edges = tuple(empty_simplices(A, 1))
    pairs = np.asarray(crossing_pairs(A, edges, as_array=True), dtype=np.int64).reshape(-1, 2)
    pairs = pairs[np.lexsort((pairs[:, 1], pairs[:, 0]))] if len(pairs) else pairs
    b = len(frozenset().union(*hull_facets(A)))
    M = 3 * A.n - 3 - b
    k = len(pairs)
    m = len(edges)
    indptr = np.concatenate([np.arange(0, 2 * k + 1, 2, dtype=np.int64), [2 * k + m]])
    indices = np.concatenate([pairs.reshape(-1), np.arange(m, dtype=np.int64)])
    num = [1] * (2 * k + m)
    names = [f"cross {edges[int(a)]} {edges[int(c)]}" for a, c in pairs] + ["cardinality M"]
    lo: list[int | None] = [None for _ in range(k)]
    hi: list[int | None] = [1 for _ in range(k)]
    lo.append(M)
    hi.append(M)
    E = ExactMatrix(m, indptr, indices, num, [1] * (k + 1), lo, hi)
    upper: list[int | None] = [1] * m
    return LPModel(edges, E, [0] * m, upper, names, "edge formulation (KITT)"), M
