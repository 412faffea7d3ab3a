"""Objective functions of Tajima-Imai §3 as exact data on the d-simplices.

Two kinds of objective (TI §3):

- *simple summation* (a linear cost per d-simplex, :class:`LinearCost`): minimum weight,
  minimum / maximum number of simplices, or any user-given ``{simplex: value}``;
- *bottleneck* (:class:`BottleneckKeys`, solved by :mod:`formulations.bottleneck`): minimize
  the maximum aspect ratio, maximize the minimum angle.

Weight.  In the plane the weight of a triangulation is its total edge length; in ``R^3`` the
total area of its triangles (TI §3); in general the total ``(d-1)``-volume of its
``(d-1)``-faces.  As a linear cost on d-simplices every face ``f`` of a simplex is charged
``vol(f)`` if ``f`` lies on the boundary of conv A and ``vol(f)/2`` otherwise (the
convention of Yousefi-Young §1: an interior face lies in exactly two simplices of a
triangulation, a boundary face in one), so the cost of a triangulation is its weight.

Numbers.  Lengths, areas and aspect ratios are irrational, but each is a sum of rational
multiples of square roots of rationals (:class:`SqrtSum`): squared volumes are exact
rationals (Gram determinants).  :class:`SqrtSum` decides signs and equality *exactly*
(interval refinement with integer square roots; a zero test by linear independence of
square roots of distinct square-free integers, done without factoring), so every
comparison of costs, aspect ratios and angles in tripoly is exact; floats are only what is
handed to HiGHS.

References
----------
.. [TI] Tajima-Imai 1998, §3 (objective functions), §4.2 (aspect ratio, Figs. 5-7).
.. [YY] Yousefi-Young 2012, §1 (the cost ``c(t)`` with interior edges at half length).

Examples
--------
>>> s = SqrtSum.sqrt(2) + SqrtSum.sqrt(8) - SqrtSum.sqrt(18)
>>> s.sign(), s.is_zero()
(0, True)
>>> (SqrtSum.sqrt(2) + SqrtSum.sqrt(3)).compare(SqrtSum.sqrt(10))
-1
>>> round(float(SqrtSum.sqrt(Fraction(1, 4), 6)), 12)
3.0
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from functools import cmp_to_key
from typing import Any, Literal

import numpy as np

from geometry.configuration import PointConfiguration, Simplex
from geometry.errors import InvalidConfiguration
from geometry.linalg import det_int

Number = int | Fraction

LINEAR_OBJECTIVES = ("weight", "cardinality", "max-cardinality")
BOTTLENECK_OBJECTIVES = ("max-aspect-ratio", "min-angle")
OBJECTIVES = LINEAR_OBJECTIVES + BOTTLENECK_OBJECTIVES
AngleKind = Literal["plane", "dihedral", "solid"]


# ---------------------------------------------------------------------------- SqrtSum
def _sqrt_floor_scaled(r: Fraction, bits: int) -> int:
    """``floor(2^bits * sqrt(r))`` exactly, for a rational ``r >= 0``."""
    return math.isqrt((r.numerator << (2 * bits)) // r.denominator)


class SqrtSum:
    """An exact real number ``sum_i c_i sqrt(r_i)`` with rationals ``c_i`` and ``r_i >= 0``.

    Parameters
    ----------
    terms : mapping or iterable of (radicand, coefficient)
        Equal radicands are merged, zero terms dropped.

    Notes
    -----
    :meth:`sign` is exact: intervals from integer square roots at increasing precision
    decide a nonzero sum; a sum whose interval keeps containing 0 is reduced over the
    classes of radicands modulo rational squares (``sqrt(a)/sqrt(b)`` is rational iff
    ``a*b`` is the square of a rational, tested with :func:`math.isqrt`); square roots of
    pairwise inequivalent square-free integers are linearly independent over Q, so the
    reduced sum is 0 iff all its coefficients are.
    """

    __slots__ = ("terms",)
    __hash__ = None  # type: ignore[assignment]

    def __init__(self, terms: Mapping[Fraction, Fraction] | Iterable[tuple[Any, Any]] = ()) -> None:
        acc: dict[Fraction, Fraction] = {}
        items = terms.items() if isinstance(terms, Mapping) else terms
        for r, c in items:
            r, c = Fraction(r), Fraction(c)
            if r < 0:
                raise ValueError(f"negative radicand {r} in a SqrtSum")
            if r == 0 or c == 0:
                continue
            acc[r] = acc.get(r, Fraction(0)) + c
        self.terms: tuple[tuple[Fraction, Fraction], ...] = tuple(
            sorted((r, c) for r, c in acc.items() if c != 0)
        )

    # -------------------------------------------------------------- construction
    @classmethod
    def rational(cls, q: Number) -> SqrtSum:
        """The rational number ``q``."""
        return cls({Fraction(1): Fraction(q)})

    @classmethod
    def sqrt(cls, r: Number, coef: Number = 1) -> SqrtSum:
        """``coef * sqrt(r)``."""
        return cls({Fraction(r): Fraction(coef)})

    @staticmethod
    def _lift(x: SqrtSum | Number) -> SqrtSum:
        return x if isinstance(x, SqrtSum) else SqrtSum.rational(x)

    # -------------------------------------------------------------- arithmetic
    def __add__(self, other: SqrtSum | Number) -> SqrtSum:
        o = self._lift(other)
        return SqrtSum([*self.terms, *o.terms])

    __radd__ = __add__

    def __neg__(self) -> SqrtSum:
        return SqrtSum((r, -c) for r, c in self.terms)

    def __sub__(self, other: SqrtSum | Number) -> SqrtSum:
        return self + (-self._lift(other))

    def __rsub__(self, other: Number) -> SqrtSum:
        return self._lift(other) - self

    def __mul__(self, other: SqrtSum | Number) -> SqrtSum:
        if not isinstance(other, SqrtSum):
            q = Fraction(other)
            return SqrtSum((r, c * q) for r, c in self.terms)
        return SqrtSum((r1 * r2, c1 * c2) for r1, c1 in self.terms for r2, c2 in other.terms)

    __rmul__ = __mul__

    def __truediv__(self, q: Number) -> SqrtSum:
        q = Fraction(q)
        return SqrtSum((r, c / q) for r, c in self.terms)

    # -------------------------------------------------------------- evaluation
    def __float__(self) -> float:
        return float(sum(float(c) * math.sqrt(float(r)) for r, c in self.terms))

    def interval(self, bits: int = 64) -> tuple[Fraction, Fraction]:
        """Rational ``lo <= self <= hi`` with ``hi - lo <= (number of terms) * |c| 2^-bits``."""
        lo = Fraction(0)
        hi = Fraction(0)
        scale = 1 << bits
        for r, c in self.terms:
            s = _sqrt_floor_scaled(r, bits)
            exact = s * s * r.denominator == r.numerator << (2 * bits)
            a, b = Fraction(s, scale), Fraction(s if exact else s + 1, scale)
            if c > 0:
                lo += c * a
                hi += c * b
            else:
                lo += c * b
                hi += c * a
        return lo, hi

    def rational_value(self) -> Fraction | None:
        """The value if it is rational (after reduction), else ``None``."""
        red = self.reduced()
        if not red.terms:
            return Fraction(0)
        if len(red.terms) == 1:
            r, c = red.terms[0]
            s = math.isqrt(r.numerator * r.denominator)
            if s * s == r.numerator * r.denominator:
                return c * Fraction(s, r.denominator)
        return None

    def reduced(self) -> SqrtSum:
        """An equal sum whose radicands are pairwise inequivalent modulo rational squares."""
        classes: list[list[Any]] = []  # [N, coefficient of sqrt(N)]
        for r, c in self.terms:
            N = r.numerator * r.denominator  # sqrt(r) = sqrt(N) / den
            a = c / r.denominator
            for cl in classes:
                prod = N * cl[0]
                s = math.isqrt(prod)
                if s * s == prod:
                    cl[1] += a * Fraction(s, cl[0])  # sqrt(N) = (s / N_c) sqrt(N_c)
                    break
            else:
                classes.append([N, a])
        return SqrtSum((Fraction(N), c) for N, c in classes)

    def is_zero(self) -> bool:
        """Whether the number is exactly 0."""
        return self.sign() == 0

    def sign(self) -> int:
        """The exact sign, ``-1``, ``0`` or ``+1``."""
        if not self.terms:
            return 0
        if len(self.terms) == 1:
            return 1 if self.terms[0][1] > 0 else -1
        if all(c > 0 for _, c in self.terms):
            return 1
        if all(c < 0 for _, c in self.terms):
            return -1
        for bits in (64, 160):
            lo, hi = self.interval(bits)
            if lo > 0:
                return 1
            if hi < 0:
                return -1
        red = self.reduced()
        if not red.terms:
            return 0
        bits = 320
        while True:  # nonzero, so the intervals eventually exclude 0
            lo, hi = red.interval(bits)
            if lo > 0:
                return 1
            if hi < 0:
                return -1
            bits *= 2

    def compare(self, other: SqrtSum | Number) -> int:
        """The sign of ``self - other``, exactly."""
        return (self - other).sign()

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, SqrtSum | int | Fraction):
            return NotImplemented
        return self.compare(other) == 0

    def __lt__(self, other: SqrtSum | Number) -> bool:
        return self.compare(other) < 0

    def __le__(self, other: SqrtSum | Number) -> bool:
        return self.compare(other) <= 0

    def __gt__(self, other: SqrtSum | Number) -> bool:
        return self.compare(other) > 0

    def __ge__(self, other: SqrtSum | Number) -> bool:
        return self.compare(other) >= 0

    def __repr__(self) -> str:
        if not self.terms:
            return "SqrtSum(0)"
        parts = []
        for r, c in self.terms:
            parts.append(f"{c}" if r == 1 else f"{c}*sqrt({r})")
        return "SqrtSum(" + " + ".join(parts) + ")"

    def to_json(self) -> dict[str, Any]:
        """``{"float": ..., "terms": [["coef", "radicand"], ...]}`` with ``"p/q"`` strings."""
        return {"float": float(self), "terms": [[str(c), str(r)] for r, c in self.terms]}


def exact_sort(values: Sequence[SqrtSum], bits: int = 64) -> tuple[list[int], list[int]]:
    """Sort exact values: ``(order, level)`` with ``level[j]`` the dense rank of value ``j``.

    Equal values get the same level.  Intervals at ``bits`` bits of precision order all
    values whose intervals are disjoint; values in a cluster of overlapping intervals are
    ordered by exact comparisons.
    """
    m = len(values)
    if m == 0:
        return [], []
    iv = [v.interval(bits) for v in values]
    order = sorted(range(m), key=lambda j: iv[j][0])
    clusters: list[list[int]] = []
    reach: Fraction | None = None
    for j in order:
        if reach is not None and iv[j][0] <= reach:
            clusters[-1].append(j)
            reach = max(reach, iv[j][1])
        else:
            clusters.append([j])
            reach = iv[j][1]
    final: list[int] = []
    level = [0] * m
    lev = -1

    def cmp(a: int, b: int) -> int:
        return values[a].compare(values[b])

    for cl in clusters:
        if len(cl) > 1:
            cl.sort(key=cmp_to_key(cmp))
        prev: int | None = None
        for j in cl:
            if prev is None or values[j].compare(values[prev]) != 0:
                lev += 1
            level[j] = lev
            prev = j
            final.append(j)
    return final, level


# ---------------------------------------------------------------------------- measures
def _diffs(A: PointConfiguration, s: Sequence[int]) -> list[list[int]]:
    P = A.integer_points
    p0 = P[s[0]]
    return [[a - b for a, b in zip(P[i], p0, strict=True)] for i in s[1:]]


def _gram(V: list[list[int]]) -> list[list[int]]:
    return [[sum(a * b for a, b in zip(u, w, strict=True)) for w in V] for u in V]


def squared_volume(A: PointConfiguration, face: Sequence[int]) -> Fraction:
    """The squared Euclidean ``k``-volume of the k-simplex ``face``, exactly.

    ``vol^2 = det(V V^T) / (k!)^2`` with ``V`` the difference vectors (Gram determinant).

    Examples
    --------
    >>> A = PointConfiguration([[0, 0, 0], [3, 0, 0], [0, 4, 0]])
    >>> squared_volume(A, (0, 1)), squared_volume(A, (1, 2)), squared_volume(A, (0, 1, 2))
    (Fraction(9, 1), Fraction(25, 1), Fraction(36, 1))
    """
    k = len(face) - 1
    if k == 0:
        return Fraction(0)
    G = det_int(_gram(_diffs(A, face)))
    return Fraction(G, math.factorial(k) ** 2 * A.scale ** (2 * k))


def squared_circumradius(A: PointConfiguration, simplex: Sequence[int]) -> Fraction:
    """The squared circumradius of a d-simplex, exactly (Cramer's rule on integers).

    The circumcenter ``p0 + c`` solves ``2 V c = (|v_i|^2)_i``.

    Examples
    --------
    >>> squared_circumradius(PointConfiguration([[0, 0], [2, 0], [0, 2]]), (0, 1, 2))
    Fraction(2, 1)
    """
    V = _diffs(A, simplex)
    d = len(V)
    h = [sum(a * a for a in v) for v in V]
    M = [[2 * a for a in v] for v in V]
    D = det_int(M)
    if D == 0:
        raise InvalidConfiguration(f"the simplex {tuple(simplex)} is degenerate (no circumsphere)")
    c = []
    for col in range(d):
        Mc = [[*row[:col], h[i], *row[col + 1 :]] for i, row in enumerate(M)]
        c.append(det_int(Mc))
    return Fraction(sum(x * x for x in c), D * D * A.scale**2)


def aspect_ratio(A: PointConfiguration, simplex: Sequence[int]) -> SqrtSum:
    """The aspect ratio ``R / r`` (circumradius over inradius) of a d-simplex, exactly.

    ``r = d vol / S`` with ``S`` the total facet volume, so ``R / r = sum_f sqrt(R^2 vol(f)^2)
    / (d vol)``: a sum of ``d+1`` square roots of rationals (TI §3).  It is ``d`` for the
    regular simplex and grows without bound for flat ones.

    Examples
    --------
    >>> from geometry.configuration import PointConfiguration
    >>> eq = PointConfiguration([[0, 0], [2, 0], [1, "1.7320508075688772"]])
    >>> round(float(aspect_ratio(eq, (0, 1, 2))), 8)
    2.0
    >>> round(float(aspect_ratio(PointConfiguration([[0, 0], [1, 0], [0, 1]]), (0, 1, 2))), 6)
    2.414214
    """
    d = len(simplex) - 1
    R2 = squared_circumradius(A, simplex)
    vol2 = squared_volume(A, simplex)
    out = SqrtSum()
    for v in range(d + 1):
        f = tuple(simplex[:v]) + tuple(simplex[v + 1 :])
        out = out + SqrtSum.sqrt(R2 * squared_volume(A, f) / (d * d * vol2))
    return out


def _signed_cos2(u: Sequence[int], w: Sequence[int]) -> Fraction:
    """``sign(u.w) (u.w)^2 / (|u|^2 |w|^2)``: increasing in the cosine of the angle (u, w)."""
    dot = sum(a * b for a, b in zip(u, w, strict=True))
    q = Fraction(dot * dot, sum(a * a for a in u) * sum(b * b for b in w))
    return q if dot >= 0 else -q


def _cross(u: Sequence[int], w: Sequence[int]) -> list[int]:
    return [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]]


def angle_badness(A: PointConfiguration, simplex: Sequence[int], kind: AngleKind = "plane") -> SqrtSum:
    """How small the smallest angle of a simplex is, as an exact increasing key.

    - ``"plane"`` (d = 2): the largest signed squared cosine of the three angles;
    - ``"dihedral"`` (d = 3): the largest signed squared cosine of the six dihedral angles
      (the angle at edge ``ab`` is the angle between the normals ``ab x ac`` and ``ab x ad``);
    - ``"solid"`` (d = 3): the largest ``cot(Omega/2)`` of the four solid angles, with
      ``tan(Omega/2) = |det(u,v,w)| / (|u||v||w| + (u.v)|w| + (u.w)|v| + (v.w)|u|)``
      (Van Oosterom-Strackee): a sum of square roots.

    A larger badness means a smaller minimum angle, so maximizing the minimum angle (TI §3)
    is minimizing the maximum badness.  See :func:`badness_to_angle`.
    """
    P = A.integer_points
    s = tuple(simplex)
    d = len(s) - 1
    if kind == "plane":
        if d != 2:
            raise InvalidConfiguration(f"plane angles are for triangles; got the {d}-simplex {s}")
        best: Fraction | None = None
        for v in range(3):
            a = P[s[v]]
            u = [x - y for x, y in zip(P[s[(v + 1) % 3]], a, strict=True)]
            w = [x - y for x, y in zip(P[s[(v + 2) % 3]], a, strict=True)]
            c = _signed_cos2(u, w)
            best = c if best is None or c > best else best
        return SqrtSum.rational(best if best is not None else 0)
    if d != 3:
        raise InvalidConfiguration(f"{kind} angles are for tetrahedra; got the {d}-simplex {s}")
    if kind == "dihedral":
        worst: Fraction | None = None
        for i in range(4):
            for j in range(i + 1, 4):
                k, l = (x for x in range(4) if x not in (i, j))
                pa, pb, pc, pe = P[s[i]], P[s[j]], P[s[k]], P[s[l]]
                ab = [x - y for x, y in zip(pb, pa, strict=True)]
                n1 = _cross(ab, [x - y for x, y in zip(pc, pa, strict=True)])
                n2 = _cross(ab, [x - y for x, y in zip(pe, pa, strict=True)])
                q = _signed_cos2(n1, n2)
                worst = q if worst is None or q > worst else worst
        return SqrtSum.rational(worst if worst is not None else 0)
    if kind == "solid":
        bad: SqrtSum | None = None
        for i in range(4):
            apex = P[s[i]]
            e1, e2, e3 = ([x - y for x, y in zip(P[s[j]], apex, strict=True)] for j in range(4) if j != i)
            det = abs(det_int([e1, e2, e3]))
            nu, nv, nw = (sum(x * x for x in z) for z in (e1, e2, e3))
            uv = sum(x * y for x, y in zip(e1, e2, strict=True))
            uw = sum(x * y for x, y in zip(e1, e3, strict=True))
            vw = sum(x * y for x, y in zip(e2, e3, strict=True))
            cot = SqrtSum(
                [
                    (nu * nv * nw, Fraction(1, det)),
                    (nw, Fraction(uv, det)),
                    (nv, Fraction(uw, det)),
                    (nu, Fraction(vw, det)),
                ]
            )
            if bad is None or cot > bad:
                bad = cot
        assert bad is not None
        return bad
    raise InvalidConfiguration(f"unknown angle kind {kind!r}; use 'plane', 'dihedral' or 'solid'")


def badness_to_angle(badness: float, kind: AngleKind) -> float:
    """The minimum angle from :func:`angle_badness` (float, for display).

    Degrees for plane and dihedral angles; steradians for solid angles
    (``Omega = 2 atan2(1, cot(Omega/2))``).

    Examples
    --------
    >>> round(badness_to_angle(0.25, "plane"), 9)
    60.0
    """
    if kind == "solid":
        return 2 * math.atan2(1.0, badness)
    c = math.copysign(math.sqrt(abs(badness)), badness)
    return math.degrees(math.acos(max(-1.0, min(1.0, c))))


# ---------------------------------------------------------------------------- linear costs
@dataclass
class LinearCost:
    """A linear cost ``c_j = sum_k E[j,k] sqrt(radicands[k])`` on the columns, kept exact.

    Attributes
    ----------
    name : str
        The objective (``"weight"``, ``"cardinality"``, ...).
    sense : {"min", "max"}
        What the user asked; the solver always minimizes ``values`` (``"max"`` objectives
        carry negated costs, and :meth:`report` flips the sign back).
    values : numpy.ndarray
        Float costs for the solver.
    radicands : tuple of Fraction
        The square roots involved (``(1,)`` for rational costs).
    terms : list of dict
        ``terms[j] = {k: E[j,k]}`` (exact rationals).
    """

    name: str
    sense: Literal["min", "max"]
    values: np.ndarray
    radicands: tuple[Fraction, ...]
    terms: list[dict[int, Fraction]]
    note: str = ""
    _bounds_cache: dict[int, tuple[list[int], list[int], int]] = field(default_factory=dict, repr=False)

    @property
    def n(self) -> int:
        """Number of columns."""
        return len(self.terms)

    @property
    def is_rational(self) -> bool:
        """Whether every cost is rational (a single radicand 1)."""
        return all(r == 1 for r in self.radicands)

    def exact(self, j: int) -> SqrtSum:
        """The exact cost of column ``j``."""
        return SqrtSum((self.radicands[k], c) for k, c in self.terms[j].items())

    def rational(self, j: int) -> Fraction:
        """The cost of column ``j`` when rational (raises otherwise)."""
        v = self.exact(j).rational_value()
        if v is None:
            raise ValueError(f"the cost of column {j} is irrational")
        return v

    def total(self, columns: Iterable[int]) -> SqrtSum:
        """The exact cost ``sum_{j in columns} c_j`` (minimization sign)."""
        acc: dict[int, Fraction] = {}
        for j in columns:
            for k, c in self.terms[j].items():
                acc[k] = acc.get(k, Fraction(0)) + c
        return SqrtSum((self.radicands[k], c) for k, c in acc.items())

    def report(self, value: SqrtSum) -> SqrtSum:
        """A minimized value in the user's sense (negated back for ``"max"`` objectives)."""
        return -value if self.sense == "max" else value

    def bounds(self, bits: int = 52) -> tuple[list[int], list[int], int]:
        """Integers ``lo[j] <= D c_j <= hi[j]`` with ``D`` the returned denominator, rigorous.

        Each square root is bracketed by integer square roots at ``bits`` bits; every cost's
        coefficients are brought to one common denominator.
        """
        if bits in self._bounds_cache:
            return self._bounds_cache[bits]
        den = 1
        for t in self.terms:
            for c in t.values():
                den = math.lcm(den, c.denominator)
        s_lo = [_sqrt_floor_scaled(r, bits) for r in self.radicands]
        s_hi = [
            s + (0 if s * s * r.denominator == r.numerator << (2 * bits) else 1)
            for s, r in zip(s_lo, self.radicands, strict=True)
        ]
        lo: list[int] = []
        hi: list[int] = []
        for t in self.terms:
            a = b = 0
            for k, c in t.items():
                num = c.numerator * (den // c.denominator)
                if num > 0:
                    a += num * s_lo[k]
                    b += num * s_hi[k]
                else:
                    a += num * s_hi[k]
                    b += num * s_lo[k]
            lo.append(a)
            hi.append(b)
        out = (lo, hi, den << bits)
        self._bounds_cache[bits] = out
        return out

    def restricted(self, columns: Sequence[int]) -> LinearCost:
        """The cost on a subset of columns (in that order)."""
        return LinearCost(
            self.name,
            self.sense,
            self.values[list(columns)],
            self.radicands,
            [self.terms[j] for j in columns],
            self.note,
        )


def _weight_cost(A: PointConfiguration, simps: Sequence[Simplex]) -> LinearCost:
    from geometry.hull import boundary_simplices

    d = A.d
    boundary = boundary_simplices(A)
    face_index: dict[Simplex, int] = {}
    radicands: list[Fraction] = []
    half, one = Fraction(1, 2), Fraction(1)
    terms: list[dict[int, Fraction]] = []
    for t in simps:
        row: dict[int, Fraction] = {}
        for v in range(d + 1):
            f = t[:v] + t[v + 1 :]
            k = face_index.get(f)
            if k is None:
                k = face_index[f] = len(radicands)
                radicands.append(squared_volume(A, f))
            row[k] = one if f in boundary else half
        terms.append(row)
    sq = np.sqrt(np.array([float(r) for r in radicands], dtype=np.float64))
    values = np.array([sum(float(c) * sq[k] for k, c in row.items()) for row in terms], dtype=np.float64)
    what = "edge length" if d == 2 else ("triangle area" if d == 3 else f"{d - 1}-face volume")
    return LinearCost(
        "weight",
        "min",
        values,
        tuple(radicands),
        terms,
        note=f"total {what}; each simplex pays its boundary faces fully and interior faces half (YY §1)",
    )


def _rational_cost(
    name: str, sense: Literal["min", "max"], vals: Sequence[Fraction], note: str
) -> LinearCost:
    return LinearCost(
        name,
        sense,
        np.array([float(v) for v in vals], dtype=np.float64),
        (Fraction(1),),
        [{0: v} if v != 0 else {} for v in vals],
        note=note,
    )


def linear_cost(
    A: PointConfiguration,
    simps: Sequence[Simplex],
    objective: str | Mapping[Simplex, Any] = "weight",
) -> LinearCost:
    """The exact linear cost of a summation objective on the d-simplices ``simps``.

    Parameters
    ----------
    A : PointConfiguration
    simps : sequence of sorted tuples
        The columns (d-simplices).
    objective : {"weight", "cardinality", "max-cardinality"} or mapping
        A mapping ``{simplex: value}`` gives a user cost (int, Fraction, ``"p/q"`` or float,
        a float taken at its exact binary value); simplices not in the mapping cost 0.

    Examples
    --------
    >>> sq = PointConfiguration([[0, 0], [1, 0], [1, 1], [0, 1]])
    >>> c = linear_cost(sq, [(0, 1, 2), (0, 2, 3)], "weight")
    >>> c.total([0, 1]).compare(4 + SqrtSum.sqrt(2))
    0
    >>> linear_cost(sq, [(0, 1, 2)], "max-cardinality").values.tolist()
    [-1.0]
    """
    if isinstance(objective, Mapping):
        col = {tuple(s): j for j, s in enumerate(simps)}
        vals = [Fraction(0)] * len(simps)
        for s, v in objective.items():
            key = tuple(sorted(int(i) for i in s))
            if key not in col:
                raise InvalidConfiguration(
                    f"the cost names {tuple(s)}, which is not a variable (d-simplex) of the model"
                )
            if isinstance(v, float):
                if not math.isfinite(v):
                    raise InvalidConfiguration(f"the cost of {key} is not finite: {v!r}")
                vals[col[key]] = Fraction(v)
            else:
                try:
                    vals[col[key]] = Fraction(v)
                except (TypeError, ValueError, ZeroDivisionError):
                    raise InvalidConfiguration(f"the cost of {key} is not a number: {v!r}") from None
        return _rational_cost("custom", "min", vals, "user-given linear cost (exact rationals)")
    if objective == "weight":
        return _weight_cost(A, simps)
    if objective == "cardinality":
        return _rational_cost("cardinality", "min", [Fraction(1)] * len(simps), "number of simplices")
    if objective == "max-cardinality":
        return _rational_cost(
            "max-cardinality", "max", [Fraction(-1)] * len(simps), "number of simplices, maximized"
        )
    if objective in BOTTLENECK_OBJECTIVES:
        raise InvalidConfiguration(
            f"{objective!r} is a bottleneck objective, not a linear cost; see formulations.bottleneck"
        )
    raise InvalidConfiguration(
        f"unknown objective {objective!r}; use one of {', '.join(OBJECTIVES)} or a {{simplex: cost}} mapping"
    )
