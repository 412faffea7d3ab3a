"""A sparse exact linear system: the common currency of formulations, polytopes and solvers.

A :class:`LinearSystem` has labelled columns (one per variable, e.g. the simplices of a
configuration), sparse rows ``sum_j a_j x_j  (<= | >= | ==)  b`` with exact
:class:`~fractions.Fraction` coefficients, and per-variable bounds ``lower <= x <= upper``
(``upper = None`` means no upper bound).  Bounds are kept apart from the rows: a solver
takes them as column bounds, and :meth:`LinearSystem.to_polytope` turns them into explicit
inequality rows.

Floats appear only at the solver boundary (:meth:`LinearSystem.scipy_sparse` and
:meth:`LinearSystem.row_bounds_float`), and say so.

Examples
--------
>>> from fractions import Fraction
>>> row = Row({0: Fraction(1), 1: Fraction(1)}, "<=", Fraction(1), "ab")
>>> S = LinearSystem(("a", "b"), [row], upper=[Fraction(1), Fraction(1)])
>>> S.n_variables, S.n_equations, S.n_inequalities, S.nnz
(2, 0, 1, 2)
>>> S.check_point([Fraction(1, 2), Fraction(1, 2)])
[]
>>> [r.name for r in S.check_point([1, 1])]
['ab']
>>> [r.name for r in S.check_point([2, 0])]
['ab', 'upper bound of x[a]']
"""

from __future__ import annotations

from collections.abc import Hashable, Mapping, Sequence
from fractions import Fraction
from typing import TYPE_CHECKING, Any, Literal, NamedTuple

from geometry.errors import InvalidConfiguration

if TYPE_CHECKING:
    import scipy.sparse

    from polytopes.polytope import Polytope

Sense = Literal["<=", ">=", "=="]

ZERO = Fraction(0)
ONE = Fraction(1)
MINUS_ONE = Fraction(-1)


class Row(NamedTuple):
    """One sparse row ``sum_j coeffs[j] * x_j  sense  rhs`` (a named tuple: cheap to build).

    Parameters
    ----------
    coeffs : dict of int to Fraction
        Nonzero coefficients by column index.
    sense : {"<=", ">=", "=="}
    rhs : Fraction
    name : str
        What the row says, for messages (e.g. ``"cocircuit (0, 1)"``).
    """

    coeffs: dict[int, Fraction]
    sense: Sense
    rhs: Fraction
    name: str = ""

    def value(self, x: Sequence[Fraction]) -> Fraction:
        """The left-hand side at ``x`` (exact)."""
        return sum((c * x[j] for j, c in self.coeffs.items()), ZERO)

    def holds(self, x: Sequence[Fraction]) -> bool:
        """Whether ``x`` satisfies the row (exact)."""
        v = self.value(x)
        if self.sense == "<=":
            return v <= self.rhs
        if self.sense == ">=":
            return v >= self.rhs
        return v == self.rhs


def cut_row(cut: Any, index: Mapping[Any, int]) -> Row:
    """A cut of :mod:`polytopes.cuts` (``sum coeffs . x <= rhs``) as a ``<=`` :class:`Row`.

    ``index`` maps the cut's coordinate labels to column indices (e.g. ``EdgeGraph.index``).
    """
    return Row({index[lab]: a for lab, a in cut.terms}, "<=", cut.constraint.rhs, cut.name)


class LinearSystem:
    """A sparse exact linear system with labelled variables and column bounds.

    Parameters
    ----------
    labels : tuple of hashable
        One label per variable (column); column ``j`` is variable ``labels[j]``.
    rows : list of Row
    lower : sequence of (Fraction or None) or None, optional
        Lower bound per variable (``None`` entries: free); ``None`` (default) means 0 for
        every variable.
    upper : sequence of (Fraction or None) or None, optional
        Upper bound per variable (``None`` entries: unbounded); ``None`` (default) means no
        upper bounds.
    name : str
        What the system is (e.g. ``"Formulation 2 (cocircuit form)"``).

    Notes
    -----
    The system is treated as immutable once built; :attr:`rows` is a list only so that
    builders can append cheaply before handing it out.
    """

    __slots__ = ("_index", "labels", "lower", "name", "rows", "upper")

    def __init__(
        self,
        labels: Sequence[Hashable],
        rows: list[Row],
        lower: Sequence[Fraction | None] | None = None,
        upper: Sequence[Fraction | None] | None = None,
        name: str = "",
    ) -> None:
        self.labels: tuple[Hashable, ...] = tuple(labels)
        n = len(self.labels)
        self.rows = rows
        self.lower: tuple[Fraction | None, ...] = (ZERO,) * n if lower is None else tuple(lower)
        self.upper: tuple[Fraction | None, ...] = (None,) * n if upper is None else tuple(upper)
        if len(self.lower) != n or len(self.upper) != n:
            raise ValueError(f"bounds must have one entry per variable ({n})")
        self.name = name
        self._index: dict[Hashable, int] | None = None

    # ------------------------------------------------------------------ sizes
    @property
    def n_variables(self) -> int:
        """Number of variables (columns)."""
        return len(self.labels)

    @property
    def n_rows(self) -> int:
        """Number of rows (bounds not counted)."""
        return len(self.rows)

    @property
    def n_equations(self) -> int:
        """Number of ``==`` rows."""
        return sum(1 for r in self.rows if r.sense == "==")

    @property
    def n_inequalities(self) -> int:
        """Number of ``<=`` / ``>=`` rows (bounds not counted)."""
        return sum(1 for r in self.rows if r.sense != "==")

    @property
    def n_bounds(self) -> int:
        """Number of finite variable bounds (each becomes one row in :meth:`to_polytope`)."""
        return sum(1 for lo in self.lower if lo is not None) + sum(1 for u in self.upper if u is not None)

    @property
    def nnz(self) -> int:
        """Number of nonzero coefficients in the rows."""
        return sum(len(r.coeffs) for r in self.rows)

    def index(self, label: Hashable) -> int:
        """The column of a variable label."""
        if self._index is None:
            self._index = {lab: j for j, lab in enumerate(self.labels)}
        try:
            return self._index[label]
        except KeyError:
            raise KeyError(f"{label!r} is not a variable of {self.name or 'this system'}") from None

    def __repr__(self) -> str:
        return (
            f"<LinearSystem {self.name!r}: {self.n_variables} variables, {self.n_equations} equations, "
            f"{self.n_inequalities} inequalities, {self.nnz} nonzeros>"
        )

    # ------------------------------------------------------------------ points
    def _as_vector(self, x: Mapping[Hashable, Any] | Sequence[Any]) -> list[Fraction]:
        if isinstance(x, Mapping):
            vec = [ZERO] * self.n_variables
            for lab, val in x.items():
                vec[self.index(lab)] = Fraction(val)
            return vec
        if len(x) != self.n_variables:
            raise ValueError(f"point has {len(x)} coordinates, the system {self.n_variables} variables")
        out = []
        for v in x:
            if isinstance(v, float):
                raise InvalidConfiguration(f"float {v!r} refused in an exact check; give Fractions")
            out.append(Fraction(v))
        return out

    def check_point(self, x: Mapping[Hashable, Any] | Sequence[Any]) -> list[Row]:
        """The rows (and bounds, as rows) that ``x`` violates, computed exactly.

        Parameters
        ----------
        x : mapping label -> value (missing labels are 0) or sequence in column order
            Values must be exact (int, Fraction or ``"p/q"`` strings); floats are refused.

        Returns
        -------
        list of Row
            Empty iff ``x`` satisfies the system.  A violated bound is reported as a row
            named ``"lower bound of x[label]"`` / ``"upper bound of x[label]"``.
        """
        vec = self._as_vector(x)
        bad = [r for r in self.rows if not r.holds(vec)]
        for j, v in enumerate(vec):
            lo, up = self.lower[j], self.upper[j]
            if lo is not None and v < lo:
                bad.append(Row({j: ONE}, ">=", lo, f"lower bound of x[{self.labels[j]}]"))
            if up is not None and v > up:
                bad.append(Row({j: ONE}, "<=", up, f"upper bound of x[{self.labels[j]}]"))
        return bad

    # ------------------------------------------------------------------ conversions
    def bound_rows(self) -> list[Row]:
        """The finite variable bounds as explicit rows (``-x_j <= -lower``, ``x_j <= upper``)."""
        out: list[Row] = []
        for j, lo in enumerate(self.lower):
            if lo is not None:
                out.append(Row({j: MINUS_ONE}, "<=", -lo, f"lower bound of x[{self.labels[j]}]"))
        for j, up in enumerate(self.upper):
            if up is not None:
                out.append(Row({j: ONE}, "<=", up, f"upper bound of x[{self.labels[j]}]"))
        return out

    def to_dense(self, with_bounds: bool = False) -> tuple[list[list[Fraction]], list[Sense], list[Fraction]]:
        """Dense exact form ``(matrix, senses, rhs)``, one matrix row per row of the system.

        With ``with_bounds=True`` the finite bounds are appended as ``<=`` rows.
        """
        n = self.n_variables
        rows = self.rows + (self.bound_rows() if with_bounds else [])
        M: list[list[Fraction]] = []
        for r in rows:
            dense = [ZERO] * n
            for j, c in r.coeffs.items():
                dense[j] = c
            M.append(dense)
        return M, [r.sense for r in rows], [r.rhs for r in rows]

    def to_constraints(self) -> list[Any]:
        """The rows and bounds as :class:`polytopes.polytope.Constraint` objects.

        Each constraint reads ``coeffs . x <= rhs`` (``==`` for equations); ``>=`` rows are
        negated.
        """
        from polytopes.polytope import Constraint

        n = self.n_variables
        out = []
        for r in self.rows + self.bound_rows():
            dense = [ZERO] * n
            sign = MINUS_ONE if r.sense == ">=" else ONE
            for j, c in r.coeffs.items():
                dense[j] = sign * c
            out.append(Constraint(tuple(dense), sign * r.rhs, equality=r.sense == "==", name=r.name))
        return out

    def to_polytope(self, origin: str | None = None) -> Polytope:
        """The polyhedron of the system, exactly (:meth:`polytopes.polytope.Polytope.from_h`).

        Bounds become explicit inequality rows; ``origin`` (default: the system's name) is
        recorded on the polytope.
        """
        from polytopes.polytope import Polytope

        return Polytope.from_h(
            self.labels, self.to_constraints(), origin=self.name if origin is None else origin
        )

    def scipy_sparse(self) -> scipy.sparse.csr_matrix:
        """The row matrix as a float CSR matrix (solver boundary: floats on purpose).

        Bounds are not included; see :meth:`row_bounds_float` and :meth:`col_bounds_float`.
        """
        import numpy as np
        import scipy.sparse

        nnz = self.nnz
        data = np.empty(nnz, dtype=np.float64)
        indices = np.empty(nnz, dtype=np.int64)
        indptr = np.empty(self.n_rows + 1, dtype=np.int64)
        indptr[0] = 0
        k = 0
        for i, r in enumerate(self.rows):
            for j, c in r.coeffs.items():
                indices[k] = j
                data[k] = float(c)
                k += 1
            indptr[i + 1] = k
        return scipy.sparse.csr_matrix((data, indices, indptr), shape=(self.n_rows, self.n_variables))

    def row_bounds_float(self) -> tuple[Any, Any]:
        """Row activity bounds ``(lo, hi)`` as float arrays with ``+-inf`` (solver boundary)."""
        import numpy as np

        lo = np.full(self.n_rows, -np.inf)
        hi = np.full(self.n_rows, np.inf)
        for i, r in enumerate(self.rows):
            b = float(r.rhs)
            if r.sense in ("<=", "=="):
                hi[i] = b
            if r.sense in (">=", "=="):
                lo[i] = b
        return lo, hi

    def col_bounds_float(self) -> tuple[Any, Any]:
        """Column bounds ``(lo, hi)`` as float arrays with ``+-inf`` (solver boundary)."""
        import numpy as np

        lo = np.array([-np.inf if v is None else float(v) for v in self.lower])
        hi = np.array([np.inf if v is None else float(v) for v in self.upper])
        return lo, hi

    # ------------------------------------------------------------------ modifiers
    def with_rows(self, rows: Sequence[Row], name: str | None = None) -> LinearSystem:
        """A new system with extra rows (same variables and bounds)."""
        return LinearSystem(
            self.labels, [*self.rows, *rows], self.lower, self.upper, self.name if name is None else name
        )

    def restrict(self, keep: Sequence[Hashable], name: str | None = None) -> LinearSystem:
        """The system on the variables ``keep``, the others fixed to 0.

        Rows keep their coefficients on the kept variables (the others are dropped, as their
        value is 0); rows left with no coefficients are dropped when they hold at 0 and kept
        (empty, infeasible) otherwise.
        """
        cols = [self.index(lab) for lab in keep]
        new = {j: k for k, j in enumerate(cols)}
        rows = []
        for r in self.rows:
            c = {new[j]: v for j, v in r.coeffs.items() if j in new}
            if not c and Row({}, r.sense, r.rhs).holds([]):
                continue
            rows.append(Row(c, r.sense, r.rhs, r.name))
        return LinearSystem(
            tuple(self.labels[j] for j in cols),
            rows,
            [self.lower[j] for j in cols],
            [self.upper[j] for j in cols],
            self.name if name is None else name,
        )
