"""The point configuration: a finite list of distinct points with exact rational coordinates.

A :class:`PointConfiguration` is immutable and canonical: coordinates are reduced
:class:`fractions.Fraction` values, two configurations built from equal data compare and
hash equal, and derived data (integer coordinates, orientations, affine dimension) are
computed once and cached.  Points keep their input order; point ``i`` is ``points[i]`` and
simplices are sorted tuples of such indices.

Accepted coordinate values are ``int``, ``Fraction``, ``decimal.Decimal`` (finite) and
strings such as ``"3"``, ``"-2/7"`` or the exact decimal ``"0.25"``.  Floats are refused:
convert them explicitly with :meth:`PointConfiguration.from_floats`, which takes either the
exact binary value of each float or the nearest rational with a given denominator.

Examples
--------
>>> A = PointConfiguration([[0, 0], [1, 0], ["1/2", "0.5"]])
>>> A.n, A.d, A.affine_dimension
(3, 2, 2)
>>> A.points[2]
(Fraction(1, 2), Fraction(1, 2))
>>> A.orientation((0, 1, 2))
1
>>> A.normalized_volume((0, 1, 2))
Fraction(1, 2)
>>> PointConfiguration([[0, 0], [0, 0]])
Traceback (most recent call last):
...
geometry.errors.InvalidConfiguration: points 0 and 1 are equal: (0, 0)
"""

from __future__ import annotations

import math
import numbers
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from decimal import Decimal
from fractions import Fraction
from functools import cached_property
from typing import Any

import numpy as np

from geometry.errors import InvalidConfiguration, NotInGeneralPosition
from geometry.linalg import det_int, rank_frac

Simplex = tuple[int, ...]
"""A simplex: the sorted tuple of the indices of its vertices."""

Coordinate = int | Fraction | str | Decimal


def to_fraction(value: Any, where: str = "value") -> Fraction:
    """Convert one exact coordinate to a :class:`~fractions.Fraction`.

    Parameters
    ----------
    value : int, Fraction, Decimal or str
        ``"p/q"``, an integer string or an exact decimal string such as ``"0.25"``.
    where : str
        Where the value sits, for the error message (e.g. ``"point 3, coordinate 1"``).

    Raises
    ------
    InvalidConfiguration
        For floats (use :meth:`PointConfiguration.from_floats`), booleans, NaN,
        infinities, zero denominators and anything that is not a number.

    Examples
    --------
    >>> to_fraction("3/6"), to_fraction("-0.125"), to_fraction(4)
    (Fraction(1, 2), Fraction(-1, 8), Fraction(4, 1))
    >>> to_fraction("1/0", "point 2, coordinate 0")
    Traceback (most recent call last):
    ...
    geometry.errors.InvalidConfiguration: point 2, coordinate 0: zero denominator in '1/0'
    """
    if isinstance(value, bool):
        raise InvalidConfiguration(f"{where}: {value!r} is a boolean, not a number")
    if isinstance(value, Fraction):
        return value
    if isinstance(value, numbers.Integral):
        return Fraction(int(value))
    if isinstance(value, float | np.floating):
        if not math.isfinite(float(value)):
            raise InvalidConfiguration(f"{where}: {value!r} is not a finite number")
        raise InvalidConfiguration(
            f"{where}: float {value!r} refused (floats are inexact); give an int, 'p/q' or an "
            "exact decimal string, or convert with PointConfiguration.from_floats"
        )
    if isinstance(value, Decimal):
        if not value.is_finite():
            raise InvalidConfiguration(f"{where}: {value!r} is not a finite number")
        return Fraction(value)
    if isinstance(value, numbers.Rational):
        return Fraction(int(value.numerator), int(value.denominator))
    if isinstance(value, str):
        s = value.strip()
        if "/" in s:
            den = s.partition("/")[2].strip()
            if den.lstrip("+-").isdigit() and len(den) <= MAX_COORDINATE_DIGITS and int(den) == 0:
                raise InvalidConfiguration(f"{where}: zero denominator in {value!r}")
        low = s.lower()
        if low in {"nan", "+nan", "-nan", "inf", "+inf", "-inf", "infinity", "-infinity"}:
            raise InvalidConfiguration(f"{where}: {value!r} is not a finite number")
        m = _NUMBER.fullmatch(s) if len(s) <= 3 * MAX_COORDINATE_DIGITS else None
        if m is None:
            raise InvalidConfiguration(f"{where}: {_short(value)} is not a number")
        if sum(len(g or "") for g in m.group("int", "frac", "den")) > 2 * MAX_COORDINATE_DIGITS or any(
            len(g or "") > MAX_COORDINATE_DIGITS for g in m.group("int", "frac", "den")
        ):
            raise InvalidConfiguration(
                f"{where}: a number with more than {MAX_COORDINATE_DIGITS} digits refused"
            )
        if m.group("exp") is not None and abs(int(m.group("exp"))) > MAX_EXPONENT:
            raise InvalidConfiguration(
                f"{where}: exponent {m.group('exp')} refused (at most {MAX_EXPONENT} in absolute value)"
            )
        try:
            return Fraction(s)
        except (ValueError, ZeroDivisionError):
            raise InvalidConfiguration(f"{where}: {_short(value)} is not a number") from None
    raise InvalidConfiguration(f"{where}: {_short(value)} is not a number")


MAX_COORDINATE_DIGITS = 4000
"""Most digits of one integer part, fraction part or denominator of a coordinate string."""
MAX_EXPONENT = 1000
"""Largest exponent magnitude of a coordinate like ``"1e-3"`` (``"1e100000"`` would hang)."""
_NUMBER = re.compile(
    r"[+-]?(?P<int>[0-9]*)(?:\.(?P<frac>[0-9]*))?(?:[eE](?P<exp>[+-]?[0-9]{1,6}))?"
    r"(?:\s*/\s*[+-]?(?P<den>[0-9]+))?"
)


def _short(v: Any) -> str:
    r = repr(v)
    return r if len(r) <= 60 else r[:57] + "..."


def format_fraction(x: Fraction) -> str:
    """Format an exact rational as ``"p/q"`` (or ``"p"`` when integral)."""
    return str(x.numerator) if x.denominator == 1 else f"{x.numerator}/{x.denominator}"


def _format_point(p: Sequence[Fraction]) -> str:
    return "(" + ", ".join(format_fraction(x) for x in p) + ")"


@dataclass(frozen=True)
class PointConfiguration:
    """An immutable configuration of ``n`` distinct points in ``R^d``, exact rationals.

    Parameters
    ----------
    points : iterable of sequences
        The points; every row must have the same length ``d >= 1``.
    name : str, optional
        A label (not part of equality).

    Attributes
    ----------
    points : tuple of tuple of Fraction
        The coordinates.
    n, d : int
        Number of points and ambient dimension.
    """

    points: tuple[tuple[Fraction, ...], ...]
    name: str = field(default="", compare=False)

    def __init__(self, points: Iterable[Sequence[Any]], name: str = "") -> None:
        if isinstance(points, str | bytes):
            raise InvalidConfiguration("points must be a list of coordinate rows, not a string")
        try:
            rows = list(points)
        except TypeError:
            raise InvalidConfiguration(
                f"points must be a list of rows, got {type(points).__name__}"
            ) from None
        if not rows:
            raise InvalidConfiguration("the configuration has no points")
        conv: list[tuple[Fraction, ...]] = []
        d: int | None = None
        for i, row in enumerate(rows):
            if isinstance(row, str | bytes) or not isinstance(row, Sequence | np.ndarray):
                raise InvalidConfiguration(f"point {i}: {row!r} is not a list of coordinates")
            if d is None:
                d = len(row)
                if d == 0:
                    raise InvalidConfiguration("point 0 has no coordinates")
            elif len(row) != d:
                raise InvalidConfiguration(
                    f"ragged rows: point {i} has {len(row)} coordinates, point 0 has {d}"
                )
            conv.append(tuple(to_fraction(x, f"point {i}, coordinate {j}") for j, x in enumerate(row)))
        seen: dict[tuple[Fraction, ...], int] = {}
        for i, p in enumerate(conv):
            if p in seen:
                raise InvalidConfiguration(f"points {seen[p]} and {i} are equal: {_format_point(p)}")
            seen[p] = i
        object.__setattr__(self, "points", tuple(conv))
        object.__setattr__(self, "name", name)

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_floats(
        cls, points: Iterable[Sequence[float]], denominator: int | None = None, name: str = ""
    ) -> PointConfiguration:
        """Convert float coordinates explicitly.

        Parameters
        ----------
        points : iterable of sequences of float
        denominator : int, optional
            If given, round each coordinate to the nearest multiple of ``1/denominator``;
            otherwise take the exact binary value of each float.

        Examples
        --------
        >>> PointConfiguration.from_floats([[0.1, 0], [1, 0], [0, 1]], denominator=10).points[0]
        (Fraction(1, 10), Fraction(0, 1))
        """
        rows: list[list[Fraction]] = []
        for i, row in enumerate(points):
            r: list[Fraction] = []
            for j, x in enumerate(row):
                if isinstance(x, bool) or not isinstance(x, numbers.Real):
                    raise InvalidConfiguration(f"point {i}, coordinate {j}: {x!r} is not a number")
                fx = float(x)
                if not math.isfinite(fx):
                    raise InvalidConfiguration(f"point {i}, coordinate {j}: {x!r} is not a finite number")
                f = Fraction(fx)
                if denominator is not None:
                    f = Fraction(round(f * denominator), denominator)
                r.append(f)
            rows.append(r)
        return cls(rows, name=name)

    def with_name(self, name: str) -> PointConfiguration:
        """A copy with another name."""
        return PointConfiguration(self.points, name=name)

    def subconfiguration(self, indices: Sequence[int]) -> PointConfiguration:
        """The configuration of the points ``indices`` (in that order)."""
        return PointConfiguration([self.points[i] for i in indices], name=self.name)

    def delete(self, i: int) -> PointConfiguration:
        """The configuration without point ``i`` (indices above ``i`` shift down)."""
        return self.subconfiguration([j for j in range(self.n) if j != i])

    # ------------------------------------------------------------------ basic data
    @property
    def n(self) -> int:
        """Number of points."""
        return len(self.points)

    @property
    def d(self) -> int:
        """Ambient dimension."""
        return len(self.points[0])

    def __len__(self) -> int:
        return len(self.points)

    def __repr__(self) -> str:
        label = f" {self.name!r}" if self.name else ""
        return f"<PointConfiguration{label}: {self.n} points in R^{self.d}>"

    @cached_property
    def scale(self) -> int:
        """The common denominator ``L`` of all coordinates."""
        return math.lcm(*(x.denominator for p in self.points for x in p))

    @cached_property
    def integer_points(self) -> tuple[tuple[int, ...], ...]:
        """Coordinates times :attr:`scale`, translated so that every coordinate is >= 0.

        Orientations, emptiness and every other affine predicate are unchanged by this
        positive scaling and translation, so the predicates run on integers.
        """
        L = self.scale
        ints = [[int(x * L) for x in p] for p in self.points]
        mins = [min(p[j] for p in ints) for j in range(self.d)]
        return tuple(tuple(p[j] - mins[j] for j in range(self.d)) for p in ints)

    @cached_property
    def max_abs_coordinate(self) -> int:
        """The largest entry of :attr:`integer_points` (bounds predicate magnitudes)."""
        return max((x for p in self.integer_points for x in p), default=0)

    def int64_safe(self, k: int | None = None) -> bool:
        """Whether ``k x k`` determinants of coordinate differences fit in int64.

        Hadamard-type bound: ``|det| <= k! * D^k`` with ``D`` the largest coordinate
        difference; int64 arithmetic is used only when this is below ``2^62``.
        """
        k = self.d if k is None else k
        D = max(self.max_abs_coordinate, 1)
        return math.factorial(k) * D**k < 2**62

    @cached_property
    def int_array(self) -> np.ndarray:
        """:attr:`integer_points` as an ``(n, d)`` numpy array (int64 if safe, else object)."""
        dtype: Any = np.int64 if self.int64_safe() else object
        return np.array(self.integer_points, dtype=dtype)

    @cached_property
    def affine_dimension(self) -> int:
        """Dimension of the affine span of the points."""
        p0 = self.integer_points[0]
        diffs = [[a - b for a, b in zip(p, p0, strict=True)] for p in self.integer_points[1:]]
        return rank_frac(diffs) if diffs else 0

    @property
    def is_full_dimensional(self) -> bool:
        """Whether the points affinely span ``R^d``."""
        return self.affine_dimension == self.d

    def require_full_dimension(self, what: str = "this formulation") -> None:
        """Raise :class:`InvalidConfiguration` unless the points span ``R^d``."""
        if self.n < self.d + 1:
            raise InvalidConfiguration(
                f"too few points: {what} needs at least d+1 = {self.d + 1} points in R^{self.d}, got {self.n}"
            )
        if not self.is_full_dimensional:
            raise InvalidConfiguration(
                f"lower-dimensional configuration: the {self.n} points span an affine subspace of "
                f"dimension {self.affine_dimension} < d = {self.d}; {what} needs full dimension"
            )

    # ------------------------------------------------------------------ predicates
    def _diff_rows(self, simplex: Sequence[int]) -> list[list[int]]:
        P = self.integer_points
        p0 = P[simplex[0]]
        return [[a - b for a, b in zip(P[i], p0, strict=True)] for i in simplex[1:]]

    def orientation(self, simplex: Sequence[int]) -> int:
        """Chirotope value: the sign of ``det [[1, a_i]]`` over ``d+1`` points, in order.

        Parameters
        ----------
        simplex : sequence of d+1 point indices (order matters)

        Returns
        -------
        int
            ``+1``, ``-1`` or ``0`` (affinely dependent).
        """
        if len(simplex) != self.d + 1:
            raise InvalidConfiguration(
                f"orientation needs d+1 = {self.d + 1} points, got {len(simplex)}: {tuple(simplex)}"
            )
        det = det_int(self._diff_rows(simplex))
        return (det > 0) - (det < 0)

    chirotope = orientation

    def signed_volume_int(self, simplex: Sequence[int]) -> int:
        """``det`` of the difference vectors in integer coordinates (``scale^d`` times the
        normalized signed volume)."""
        return det_int(self._diff_rows(simplex))

    def normalized_volume(self, simplex: Sequence[int]) -> Fraction:
        """Normalized volume ``d! vol(conv s)`` of a d-simplex, exactly.

        The normalized volume of the unit simplex is 1.
        """
        if len(simplex) != self.d + 1:
            raise InvalidConfiguration(f"a d-simplex has d+1 = {self.d + 1} vertices, got {tuple(simplex)}")
        return Fraction(abs(self.signed_volume_int(simplex)), self.scale**self.d)

    def is_independent(self, subset: Sequence[int]) -> bool:
        """Whether the points ``subset`` are affinely independent."""
        if len(subset) > self.d + 1:
            return False
        if len(subset) <= 1:
            return True
        return rank_frac(self._diff_rows(subset)) == len(subset) - 1

    @cached_property
    def general_position_witness(self) -> Simplex | None:
        """``None`` in general position, else ``d+1`` indices of points on a hyperplane.

        General position means: no ``d+1`` points lie on a common hyperplane (Tajima-Imai
        §1).  Checked with exact vectorized orientations.
        """
        from geometry.predicates import first_degenerate_subset

        if not self.is_full_dimensional:
            return tuple(range(min(self.n, self.d + 1)))
        return first_degenerate_subset(self)

    @property
    def in_general_position(self) -> bool:
        """Whether no ``d+1`` points lie on a common hyperplane."""
        return self.general_position_witness is None

    def require_general_position(self, what: str = "this formulation") -> None:
        """Raise :class:`NotInGeneralPosition` naming ``d+1`` points on one hyperplane."""
        w = self.general_position_witness
        if w is not None:
            pts = ", ".join(f"{i} {_format_point(self.points[i])}" for i in w)
            raise NotInGeneralPosition(
                f"not in general position: points {pts} lie on a common hyperplane; "
                f"{what} needs general position",
                witness=w,
            )

    # ------------------------------------------------------------------ output
    def to_strings(self) -> list[list[str]]:
        """Coordinates as ``"p/q"`` strings (the JSON convention of tripoly)."""
        return [[format_fraction(x) for x in p] for p in self.points]

    def to_json_dict(self) -> dict[str, Any]:
        """``{"name": ..., "points": [["p/q", ...], ...]}``."""
        return {"name": self.name, "points": self.to_strings()}

    def point_string(self, i: int) -> str:
        """Point ``i`` formatted for messages."""
        return _format_point(self.points[i])
