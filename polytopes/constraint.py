"""Exact numbers, small exact linear algebra and the :class:`Constraint` row of a polytope.

Split out of :mod:`polytopes.polytope`, which re-exports every name; the representation
convention is stated once in the package docstring of :mod:`polytopes`.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Hashable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any, Literal

from geometry.errors import InvalidConfiguration

try:  # python-flint is an optional extra; it is ~5x faster than sympy for exact ranks.
    import flint
except ImportError:  # pragma: no cover - exercised only without python-flint
    flint = None  # type: ignore[assignment]

Vector = tuple[Fraction, ...]
VRep = tuple[tuple[Vector, ...], tuple[Vector, ...], tuple[Vector, ...]]
Sense = Literal["min", "max"]
ProjectMethod = Literal["auto", "vertices", "elimination"]
LPMethod = Literal["auto", "cdd", "highs", "vertices"]

#: Above this many constraints or coordinates, ``optimize(method="auto")`` uses HiGHS.
HIGHS_THRESHOLD = 2000
#: ``project(method="auto")`` enumerates vertices when rows <= this and coordinates <= 40.
SMALL_ROWS = 200
_ZERO = Fraction(0)
_ONE = Fraction(1)


# ----------------------------------------------------------------------------- numbers
def as_fraction(value: object, what: str = "value") -> Fraction:
    """Convert an exact number to a :class:`~fractions.Fraction`, refusing floats.

    Parameters
    ----------
    value : int, Fraction, numbers.Rational or str
        Strings are parsed by :class:`~fractions.Fraction` (``"1/2"``, ``"0.25"`` exactly).
    what : str
        Names the value in the error message.

    Raises
    ------
    InvalidConfiguration
        For floats, bools, NaN and anything that is not an exact rational.

    Examples
    --------
    >>> as_fraction("3/6")
    Fraction(1, 2)
    >>> as_fraction(0.5)
    Traceback (most recent call last):
    ...
    geometry.errors.InvalidConfiguration: value: 0.5 is a float; exact code takes int, \
Fraction or a rational string
    """
    if type(value) is Fraction:
        return value
    if isinstance(value, bool):
        raise InvalidConfiguration(f"{what}: {value!r} is a bool, not a number")
    if isinstance(value, int):
        return Fraction(value)
    if isinstance(value, numbers.Rational):
        return Fraction(int(value.numerator), int(value.denominator))
    if isinstance(value, str):
        try:
            return Fraction(value.strip())
        except (ValueError, ZeroDivisionError):
            raise InvalidConfiguration(f"{what}: {value!r} is not a rational number") from None
    raise InvalidConfiguration(
        f"{what}: {value!r} is a {type(value).__name__}; exact code takes int, Fraction or a rational string"
    )


def _vector(values: object, labels: tuple[Hashable, ...], what: str) -> Vector:
    """A coordinate vector from a sequence, or from a mapping ``{label: value}`` (0 if absent)."""
    n = len(labels)
    if isinstance(values, Mapping):
        index = {lab: i for i, lab in enumerate(labels)}
        out = [_ZERO] * n
        for lab, val in values.items():
            if lab not in index:
                raise InvalidConfiguration(f"{what}: unknown label {lab!r}")
            out[index[lab]] = as_fraction(val, f"{what}[{lab!r}]")
        return tuple(out)
    if not isinstance(values, Iterable) or isinstance(values, str):
        raise InvalidConfiguration(f"{what}: expected a sequence or mapping, got {values!r}")
    vec = tuple(as_fraction(v, what) for v in values)
    if len(vec) != n:
        raise InvalidConfiguration(f"{what} has {len(vec)} coordinates, expected {n}")
    return vec


def _primitive(vec: Sequence[Fraction]) -> Vector:
    """The positive multiple of ``vec`` with coprime integer entries (zero stays zero)."""
    lcm = 1
    for x in vec:
        if x.denominator != 1:
            lcm = lcm * x.denominator // math.gcd(lcm, x.denominator)
    ints = [x.numerator * (lcm // x.denominator) for x in vec]
    g = math.gcd(*ints)
    if g > 1:
        ints = [v // g for v in ints]
    return tuple(Fraction(v) for v in ints)


def _dot(sparse: tuple[tuple[int, Fraction], ...], x: Sequence[Fraction]) -> Fraction:
    return sum((a * x[i] for i, a in sparse), _ZERO)


# ------------------------------------------------------------------ exact linear algebra
def _fmpq_mat(rows: Sequence[Sequence[Fraction]], ncols: int) -> Any:
    entries = [flint.fmpq(x.numerator, x.denominator) for r in rows for x in r]
    return flint.fmpq_mat(len(rows), ncols, entries)


def exact_rank(rows: Sequence[Sequence[Fraction]]) -> int:
    """Rank over Q of a list of rational rows (python-flint if present, else sympy).

    Measured on 2000x100 sparse rationals: flint ``fmpq_mat.rank`` 94 ms, sympy
    ``DomainMatrix`` over QQ 520 ms, so flint is used when installed.

    Examples
    --------
    >>> from fractions import Fraction as F
    >>> exact_rank([[F(1), F(2)], [F(2), F(4)], [F(0), F(0)]])
    1
    >>> exact_rank([])
    0
    """
    rows = [r for r in rows if any(r)]
    if not rows:
        return 0
    if flint is not None:
        return int(_fmpq_mat(rows, len(rows[0])).rank())
    from sympy import QQ  # pragma: no cover
    from sympy.polys.matrices import DomainMatrix  # pragma: no cover

    dm = DomainMatrix(
        [[QQ(x.numerator, x.denominator) for x in r] for r in rows], (len(rows), len(rows[0])), QQ
    )  # pragma: no cover
    return int(dm.rank())  # pragma: no cover


def exact_rref(rows: Sequence[Sequence[Fraction]]) -> tuple[list[Vector], list[int]]:
    """Reduced row echelon form over Q: the nonzero rows and their pivot columns."""
    rows = [r for r in rows if any(r)]
    if not rows:
        return [], []
    n = len(rows[0])
    if flint is not None:
        mat, rank = _fmpq_mat(rows, n).rref()
        table = [[Fraction(int(x.p), int(x.q)) for x in r] for r in mat.table()[: int(rank)]]
    else:  # pragma: no cover
        import sympy

        red, _ = sympy.Matrix(rows).rref()
        table = [[Fraction(str(x)) for x in red.row(i)] for i in range(red.rows)]
        table = [r for r in table if any(r)]
    pivots = [next(j for j, x in enumerate(r) if x) for r in table]
    return [tuple(r) for r in table], pivots


def exact_solve(matrix: Sequence[Sequence[Fraction]], rhs: Sequence[Fraction]) -> Vector | None:
    """The unique solution of the square system ``matrix @ x = rhs``, or None if singular."""
    k = len(rhs)
    if k == 0:
        return ()
    if flint is not None:
        try:
            sol = _fmpq_mat(matrix, k).solve(_fmpq_mat([[b] for b in rhs], 1))
        except ZeroDivisionError:
            return None
        return tuple(Fraction(int(x.p), int(x.q)) for x in sol.entries())
    import sympy  # pragma: no cover

    m = sympy.Matrix(matrix)  # pragma: no cover
    if m.det() == 0:  # pragma: no cover
        return None
    return tuple(Fraction(str(x)) for x in m.LUsolve(sympy.Matrix(rhs)))  # pragma: no cover


# ---------------------------------------------------------------------------- constraints
@dataclass(frozen=True, slots=True)
class Constraint:
    """The linear constraint ``sum(coeffs[i] * x[i]) <= rhs`` (``==`` when ``equality``).

    Parameters
    ----------
    coeffs : tuple of Fraction
        One coefficient per coordinate, in the order of the polytope's labels.
    rhs : Fraction
        The right-hand side.
    equality : bool
        ``True`` for an equation.
    name : str, optional
        A free label, e.g. ``"clique:(0,2),(1,3)"``; not part of equality of constraints.

    Examples
    --------
    >>> c = Constraint.from_dict(("a", "b"), {"a": 1, "b": 1}, 1, name="edge")
    >>> c.coeffs, c.rhs, c.value((Fraction(1, 2), Fraction(1, 2)))
    ((Fraction(1, 1), Fraction(1, 1)), Fraction(1, 1), Fraction(1, 1))
    >>> Constraint.from_dict(("a", "b"), {"a": 1}, 0, sense=">=").coeffs
    (Fraction(-1, 1), Fraction(0, 1))
    """

    coeffs: tuple[Fraction, ...]
    rhs: Fraction
    equality: bool = False
    name: str | None = field(default=None, compare=False)
    _sparse: tuple[tuple[int, Fraction], ...] = field(default=(), init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        what = f"constraint {self.name!r}" if self.name else "constraint"
        if not isinstance(self.coeffs, tuple) or any(type(a) is not Fraction for a in self.coeffs):
            if isinstance(self.coeffs, str | Mapping) or not isinstance(self.coeffs, Iterable):
                raise InvalidConfiguration(f"{what}: coeffs must be a sequence of numbers")
            object.__setattr__(
                self, "coeffs", tuple(as_fraction(a, f"{what} coefficient") for a in self.coeffs)
            )
        if type(self.rhs) is not Fraction:
            object.__setattr__(self, "rhs", as_fraction(self.rhs, f"{what} rhs"))
        object.__setattr__(self, "_sparse", tuple((i, a) for i, a in enumerate(self.coeffs) if a))

    @classmethod
    def from_dict(
        cls,
        labels: Sequence[Hashable],
        coeffs: Mapping[Hashable, object],
        rhs: object,
        *,
        sense: Literal["<=", ">=", "=="] = "<=",
        name: str | None = None,
    ) -> Constraint:
        """Build ``sum coeffs[label] * x[label]  sense  rhs``; ``>=`` is stored negated."""
        index = {lab: i for i, lab in enumerate(labels)}
        vec = [_ZERO] * len(index)
        for lab, a in coeffs.items():
            if lab not in index:
                raise InvalidConfiguration(f"constraint {name!r}: unknown label {lab!r}")
            vec[index[lab]] += as_fraction(a, f"constraint {name!r} coefficient of {lab!r}")
        b = as_fraction(rhs, f"constraint {name!r} rhs")
        if sense not in ("<=", ">=", "=="):
            raise InvalidConfiguration(f"constraint {name!r}: sense must be <=, >= or ==")
        if sense == ">=":
            return cls(tuple(-a for a in vec), -b, False, name)
        return cls(tuple(vec), b, sense == "==", name)

    def as_dict(self, labels: Sequence[Hashable]) -> dict[Hashable, Fraction]:
        """The nonzero coefficients keyed by label."""
        return {labels[i]: a for i, a in self._sparse}

    def value(self, point: Sequence[Fraction]) -> Fraction:
        """``sum coeffs[i] * point[i]`` exactly."""
        return _dot(self._sparse, point)

    def slack(self, point: Sequence[Fraction]) -> Fraction:
        """``rhs - coeffs . point`` (negative when an inequality is violated)."""
        return self.rhs - _dot(self._sparse, point)

    def is_satisfied_by(self, point: Sequence[Fraction]) -> bool:
        """Whether ``point`` satisfies the constraint, exactly."""
        s = self.rhs - _dot(self._sparse, point)
        return s == 0 if self.equality else s >= 0

    def direction_ok(self, direction: Sequence[Fraction], line: bool = False) -> bool:
        """Whether the recession direction (ray, or line if ``line``) respects the constraint."""
        v = _dot(self._sparse, direction)
        return v == 0 if (self.equality or line) else v <= 0

    def __str__(self) -> str:
        terms = " + ".join(f"{a}*x{i}" for i, a in self._sparse) or "0"
        return f"{terms} {'==' if self.equality else '<='} {self.rhs}" + (
            f"  [{self.name}]" if self.name else ""
        )
