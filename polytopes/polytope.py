"""Exact polytopes with labelled coordinates, backed by cddlib's GMP arithmetic.

The representation convention (labels, :class:`Constraint` rows, V-representation) is stated
once in the package docstring of :mod:`polytopes`.  Every number here is a
:class:`fractions.Fraction`; floats are refused at the boundary (:func:`as_fraction`).  The
only floating-point code is the optional HiGHS path of :meth:`Polytope.optimize`, whose
answer is re-derived and re-checked in exact arithmetic before it is reported.

References
----------
.. [Fukuda] K. Fukuda, cddlib reference manual, version 0.94 (double description method,
   exact LP by the criss-cross / dual simplex method over GMP rationals).
.. [Schrijver] A. Schrijver, Theory of Linear and Integer Programming, Wiley 1986,
   Section 8.3 (faces, facets, implicit equalities) and Section 7.8 (duality).
"""

from __future__ import annotations

import math
from collections.abc import Hashable, Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any, Literal

import cdd
import cdd.gmp

from geometry.errors import CertificateRejected, InvalidConfiguration, SolverFailed
from polytopes import lrs as _lrs
from polytopes.constraint import (
    _ONE,
    _ZERO,
    HIGHS_THRESHOLD,
    SMALL_ROWS,
    Constraint,
    LPMethod,
    ProjectMethod,
    Sense,
    Vector,
    VRep,
    _primitive,
    _vector,
    as_fraction,
    exact_rank,
    exact_rref,
    exact_solve,
)
from polytopes.lp import LPResult, _lp_highs, check_lp_certificate

__all__ = [
    "Constraint",
    "Face",
    "IntegralityResult",
    "LPResult",
    "NonContainment",
    "Polytope",
    "as_fraction",
    "check_lp_certificate",
    "exact_rank",
    "exact_rref",
    "exact_solve",
]


def _affine_dimension(points: Sequence[Vector], rays: Sequence[Vector], lines: Sequence[Vector]) -> int:
    """The dimension of ``conv(points) + cone(rays) + lin(lines)`` (-1 when there is no point):
    the exact rank of the point differences together with the rays and lines."""
    if not points:
        return -1
    p0 = points[0]
    diffs = [tuple(x - y for x, y in zip(p, p0, strict=True)) for p in points[1:]]
    return exact_rank(diffs + list(rays) + list(lines))


# -------------------------------------------------------------------------- result types
@dataclass(frozen=True)
class NonContainment:
    """A generator of the other polytope outside this one, and the constraint it violates.

    Unpacks as the pair ``point, constraint``; ``kind`` says whether ``point`` is a vertex,
    a ray or a line direction of the other polytope.
    """

    point: Vector
    constraint: Constraint
    kind: Literal["vertex", "ray", "line"] = "vertex"

    def __iter__(self) -> Iterator[Any]:
        return iter((self.point, self.constraint))


@dataclass(frozen=True)
class IntegralityResult:
    """Whether every vertex is integral; the fractional vertices are the certificate."""

    integral: bool
    fractional_vertices: tuple[Vector, ...]
    integral_vertices: tuple[Vector, ...]


@dataclass(frozen=True)
class Face:
    """The face cut out of P by a constraint ``a.x <= b`` (see :meth:`Polytope.face`).

    ``valid`` says whether ``a.x <= b`` holds on all of P; ``max_value`` is max a.x over P
    (None if unbounded); ``violated_by`` lists vertices with a.x > b.  When valid,
    ``vertices``/``rays`` generate the face, ``dimension`` is its dimension (-1 if empty) and
    ``is_facet`` is ``dimension == dim P - 1``.  ``tight_vertices`` are the vertices of P on the
    hyperplane a.x = b whether or not the constraint is valid.
    """

    constraint: Constraint
    valid: bool
    max_value: Fraction | None
    tight_vertices: tuple[Vector, ...]
    rays: tuple[Vector, ...]
    dimension: int | None
    is_facet: bool
    violated_by: tuple[Vector, ...]

    @property
    def vertices(self) -> tuple[Vector, ...]:
        """The vertices of the face (empty when the constraint is not valid)."""
        return self.tight_vertices if self.valid else ()


# ----------------------------------------------------------------------- cdd conversions
def _h_rows(constraints: Sequence[Constraint], n: int) -> tuple[list[list[Any]], set[int]]:
    """cdd rows ``[b, -a]`` (b - a.x >= 0) with ints where possible, and the lin_set."""
    rows: list[list[Any]] = []
    lin: set[int] = set()
    for i, c in enumerate(constraints):
        row: list[Any] = [c.rhs.numerator if c.rhs.denominator == 1 else c.rhs]
        row.extend(-a.numerator if a.denominator == 1 else -a for a in c.coeffs)
        rows.append(row)
        if c.equality:
            lin.add(i)
    if not rows:  # cdd needs a row to know the width: 0 <= 1
        rows.append([1] + [0] * n)
    return rows, lin


def _v_rows(
    points: Sequence[Vector], rays: Sequence[Vector], lines: Sequence[Vector]
) -> tuple[list[list[Any]], set[int]]:
    rows: list[list[Any]] = [[1, *p] for p in points]
    rows += [[0, *r] for r in rays]
    lin = set(range(len(rows), len(rows) + len(lines)))
    rows += [[0, *ln] for ln in lines]
    return rows, lin


def _generators(
    array: Sequence[Sequence[Fraction]], lin: Iterable[int]
) -> tuple[list[Vector], list[Vector], list[Vector]]:
    """Split cdd generator rows into points, rays and lines."""
    lin = set(lin)
    points: list[Vector] = []
    rays: list[Vector] = []
    lines: list[Vector] = []
    for i, row in enumerate(array):
        r0 = row[0]
        if i in lin:
            if r0 != 0:
                raise SolverFailed(f"cdd returned a linearity generator with x0 = {r0}")
            lines.append(tuple(row[1:]))
        elif r0 == 0:
            rays.append(_primitive(row[1:]))
        elif r0 == 1:
            points.append(tuple(row[1:]))
        else:
            points.append(tuple(x / r0 for x in row[1:]))
    return points, rays, lines


def _canonical_vrep(points: list[Vector], rays: list[Vector], lines: list[Vector]) -> VRep:
    """Sorted, deduplicated generators; with lines, reduced modulo the lineality space."""
    if lines:
        basis, pivots = exact_rref(lines)

        def reduce(v: Vector) -> Vector:
            out = list(v)
            for row, p in zip(basis, pivots, strict=True):
                if out[p]:
                    f = out[p]
                    out = [x - f * y for x, y in zip(out, row, strict=True)]
            return tuple(out)

        points = [reduce(p) for p in points]
        rays = [_primitive(reduce(r)) for r in rays]
        lines = [_primitive(b) for b in basis]
    rays = [r for r in rays if any(r)]
    return _sorted_unique(points), _sorted_unique(rays), tuple(lines)


def _sorted_unique(vectors: list[Vector]) -> tuple[Vector, ...]:
    """Deduplicate and sort lexicographically by value, using integer keys (all entries
    scaled by the lcm of all denominators): ~10x faster than comparing Fractions."""
    dens = {x.denominator for v in vectors for x in v}
    lcm = math.lcm(*dens) if dens else 1
    keyed = {tuple(x.numerator * (lcm // x.denominator) for x in v): v for v in vectors}
    return tuple(keyed[k] for k in sorted(keyed))


def _canonical_h(
    eqs: Sequence[tuple[Vector, Fraction]],
    ineqs: Sequence[tuple[Vector, Fraction, str | None]],
    n: int,
) -> tuple[Constraint, ...] | None:
    """Canonical irredundant H-rep: equations in primitive RREF; each inequality reduced
    modulo the equations (zero in the pivot columns), scaled to coprime integers, sorted.
    Returns None when the equations are inconsistent (empty polytope)."""
    basis, pivots = exact_rref([(*a, b) for a, b in eqs])
    if n in pivots:
        return None
    equalities = [Constraint(p[:n], p[n], True) for p in map(_primitive, basis)]
    seen: dict[Vector, str | None] = {}
    for a, b, name in ineqs:
        row = [*a, b]
        for brow, p in zip(basis, pivots, strict=True):
            f = row[p]
            if f:
                row = [x - f * y for x, y in zip(row, brow, strict=True)]
        if not any(row[:n]):
            if row[n] < 0:
                return None
            continue
        key = _primitive(row)
        if key not in seen or seen[key] is None:
            seen[key] = name
    order = sorted(seen, key=lambda k: tuple(x.numerator for x in k))  # integer entries
    inequalities = [Constraint(k[:n], k[n], False, seen[k]) for k in order]
    return (*equalities, *inequalities)


def _first_violation(
    constraints: Sequence[Constraint], points: Sequence[Vector]
) -> tuple[Vector, Constraint] | None:
    """The first point (in order) outside a constraint, with the first constraint it
    violates, or None.  Exact, in integers: each constraint is scaled to an integer row
    ``(a', b')`` and each point to ``X / D`` with integer ``X`` -- ~20x faster than Fraction
    arithmetic on the 1,459 x 101 checks of P2 of the 3x3 grid."""
    rows: list[tuple[tuple[tuple[int, int], ...], int, bool]] = []
    for c in constraints:
        ints = _primitive((*c.coeffs, c.rhs))
        sp = tuple((i, int(ints[i])) for i, _ in c._sparse)
        rows.append((sp, int(ints[-1]), c.equality))
    for v in points:
        dens = {x.denominator for x in v if x.denominator != 1}
        d = math.lcm(*dens) if dens else 1
        big = [x.numerator * (d // x.denominator) for x in v] if d != 1 else [x.numerator for x in v]
        for k, (sp, b, eq) in enumerate(rows):
            val = sum(a * big[i] for i, a in sp)
            if val > b * d or (eq and val != b * d):
                return v, constraints[k]
    return None


def _empty_h(n: int) -> tuple[Constraint, ...]:
    return (Constraint((_ZERO,) * n, Fraction(-1)),)


# -------------------------------------------------------------------------------- polytope
class Polytope:
    """An exact polyhedron in R^labels, given by an H- or a V-representation.

    Build with :meth:`from_h` or :meth:`from_v`; the other representation is computed by
    cddlib (GMP rationals) on demand and cached.  Instances are immutable: modifiers
    (:meth:`intersect`, :meth:`project`) return new objects.  Equality of polytopes is
    geometric, via :meth:`equals`; ``==`` is identity.

    Examples
    --------
    >>> cube = Polytope.from_v(("x", "y"), [(0, 0), (1, 0), (0, 1), (1, 1), ("1/2", "1/2")])
    >>> len(cube.vertices), len(cube.facets), cube.dimension
    (4, 4, 2)
    >>> tri = Polytope.from_h((1, 2, 3), [Constraint.from_dict((1, 2, 3), {i: 1}, 0, sense=">=")
    ...                                   for i in (1, 2, 3)]
    ...                                  + [Constraint.from_dict((1, 2, 3), {i: 1, j: 1}, 1)
    ...                                     for i, j in ((1, 2), (1, 3), (2, 3))])
    >>> tri.is_integral().fractional_vertices
    ((Fraction(1, 2), Fraction(1, 2), Fraction(1, 2)),)
    >>> tri.optimize({1: 1, 2: 1, 3: 1}, sense="max").value
    Fraction(3, 2)
    """

    __slots__ = ("_cache", "_h", "_index", "_labels", "_lines", "_origin", "_points", "_rays")
    _labels: tuple[Hashable, ...]
    _index: dict[Hashable, int]
    _h: tuple[Constraint, ...] | None
    _points: tuple[Vector, ...] | None
    _rays: tuple[Vector, ...]
    _lines: tuple[Vector, ...]
    _origin: str
    _cache: dict[str, Any]

    def __init__(
        self,
        labels: Sequence[Hashable],
        constraints: Sequence[Constraint] | None = None,
        points: Sequence[Vector] | None = None,
        rays: Sequence[Vector] = (),
        lines: Sequence[Vector] = (),
        origin: str = "",
    ) -> None:
        labels = tuple(labels)
        if not labels:
            raise InvalidConfiguration("a polytope needs at least one coordinate label")
        index: dict[Hashable, int] = {}
        for i, lab in enumerate(labels):
            try:
                if lab in index:
                    raise InvalidConfiguration(f"duplicate coordinate label {lab!r}")
            except TypeError:
                raise InvalidConfiguration(f"coordinate label {lab!r} is not hashable") from None
            index[lab] = i
        if (constraints is None) == (points is None):
            raise InvalidConfiguration("give exactly one of constraints (H) or points (V)")
        s = object.__setattr__
        s(self, "_labels", labels)
        s(self, "_index", index)
        s(self, "_h", None if constraints is None else tuple(constraints))
        s(self, "_points", None if points is None else tuple(points))
        s(self, "_rays", tuple(rays))
        s(self, "_lines", tuple(lines))
        s(self, "_origin", origin)
        s(self, "_cache", {})

    def __setattr__(self, name: str, value: object) -> None:
        raise AttributeError("Polytope is immutable; modifiers return new polytopes")

    # ------------------------------------------------------------------ constructors
    @classmethod
    def from_h(
        cls,
        labels: Sequence[Hashable],
        constraints: Iterable[Constraint],
        origin: str = "",
        *,
        trusted: bool = False,
    ) -> Polytope:
        """The polyhedron ``{x : every constraint holds}`` on coordinates ``labels``.

        ``trusted=True`` means the caller vouches that the constraints are irredundant
        (every inequality defines a facet, the equations span the affine hull, P is not
        empty), e.g. a file written from :attr:`facets`: then :attr:`facets` is their
        canonical form, computed without cddlib's redundancy LPs.  Nothing is checked, so
        any verdict built on a false claim is wrong; without ``trusted`` every result is
        exact.
        """
        labels = tuple(labels)
        cons = tuple(constraints)
        for i, c in enumerate(cons):
            if not isinstance(c, Constraint):
                raise InvalidConfiguration(f"constraint {i} is a {type(c).__name__}, not a Constraint")
            if len(c.coeffs) != len(labels):
                raise InvalidConfiguration(
                    f"constraint {i} ({c.name or c}) has {len(c.coeffs)} coefficients, expected {len(labels)}"
                )
        P = cls(labels, constraints=cons, origin=origin)
        if trusted:
            eqs = [(c.coeffs, c.rhs) for c in cons if c.equality]
            ineqs = [(c.coeffs, c.rhs, c.name) for c in cons if not c.equality]
            facets = _canonical_h(eqs, ineqs, len(labels))
            P._cache["facets"] = facets if facets is not None else _empty_h(len(labels))
            P._cache["trusted"] = True
        return P

    @classmethod
    def from_v(
        cls,
        labels: Sequence[Hashable],
        vertices: Iterable[object],
        rays: Iterable[object] = (),
        lines: Iterable[object] = (),
        origin: str = "",
        *,
        trusted: bool = False,
    ) -> Polytope:
        """``conv(vertices) + cone(rays) + span(lines)``; redundant points are allowed.

        Each generator is a sequence of exact numbers or a mapping ``{label: value}``.
        ``trusted=True`` means the caller vouches that the points are the vertices and the
        rays the extreme rays (e.g. a file written from :attr:`vertices`): they are then
        sorted and deduplicated but not passed through cddlib's redundancy LPs.  Nothing is
        checked; without ``trusted`` every result is exact.

        Examples
        --------
        >>> sq = Polytope.from_v("xy", [(1, 1), (0, 0), (1, 0), (0, 1)], trusted=True)
        >>> sq.vertices[0], len(sq.vertices)
        ((Fraction(0, 1), Fraction(0, 1)), 4)
        """
        labels = tuple(labels)
        pts = tuple(_vector(v, labels, f"vertex {i}") for i, v in enumerate(vertices))
        rs = tuple(_vector(v, labels, f"ray {i}") for i, v in enumerate(rays))
        ls = tuple(_vector(v, labels, f"line {i}") for i, v in enumerate(lines))
        if not pts and (rs or ls):
            raise InvalidConfiguration("a V-representation with rays or lines needs a point")
        P = cls(labels, points=pts, rays=rs, lines=ls, origin=origin)
        if trusted:
            P._cache["vrep"] = _canonical_vrep(list(pts), [_primitive(r) for r in rs], list(ls))
            P._cache["trusted"] = True
        return P

    # ------------------------------------------------------------------ basic data
    @property
    def labels(self) -> tuple[Hashable, ...]:
        """Coordinate labels; coordinate i is ``labels[i]``."""
        return self._labels

    @property
    def ambient_dimension(self) -> int:
        """The number of coordinates."""
        return len(self._labels)

    @property
    def origin(self) -> str:
        """Free-text provenance, e.g. ``"project:vertices"`` for a projection."""
        return self._origin

    @property
    def given(self) -> Literal["H", "V"]:
        """Which representation this polytope was built from."""
        return "H" if self._h is not None else "V"

    @property
    def constraints(self) -> tuple[Constraint, ...]:
        """The H-representation as given (possibly redundant), or :attr:`facets` if built
        from V."""
        return self._h if self._h is not None else self.facets

    @property
    def has_vrep(self) -> bool:
        """Whether a V-representation is known without running cdd."""
        return self._points is not None or "vrep" in self._cache

    @property
    def backend(self) -> str:
        """The enumeration engine: ``"cdd"`` (default), ``"lrs"`` (:mod:`polytopes.lrs`) or
        ``"normaliz"`` (:mod:`polytopes.normaliz`)."""
        return str(self._cache.get("backend", "cdd"))

    def with_backend(
        self, backend: str, timeout: float | None = None, threads: int | None = None
    ) -> Polytope:
        """A fresh copy enumerating with "cdd", "lrs", "normaliz" or "auto"; ``timeout``
        limits each external run, ``threads`` is Normaliz's thread count (default 1); see
        :func:`polytopes.lrs.with_backend`."""
        return _lrs.with_backend(self, backend, timeout, threads)

    def _cached(self, key: str) -> Any:
        return self._cache.get(key)

    def _store(self, key: str, value: Any) -> Any:
        self._cache[key] = value
        return value

    def point_dict(self, point: Sequence[Fraction]) -> dict[Hashable, Fraction]:
        """A point as ``{label: value}`` over its nonzero coordinates."""
        return {self._labels[i]: x for i, x in enumerate(point) if x}

    def __repr__(self) -> str:
        size = f"{len(self._h)} constraints" if self._h is not None else f"{len(self._points or ())} points"
        tail = f" ({self._origin})" if self._origin else ""
        return f"<Polytope in R^{len(self._labels)} given by {size}{tail}>"

    # ------------------------------------------------------------------ cdd plumbing
    def h_matrix_rows(self) -> tuple[list[list[Any]], set[int]]:
        """The cdd rows ``[b, -a]`` (meaning b - a.x >= 0) of :attr:`constraints`, lin_set."""
        got = self._cached("h_rows")
        return got if got is not None else self._store("h_rows", _h_rows(self.constraints, len(self._labels)))

    def _vrep(self) -> VRep:
        got = self._cached("vrep")
        if got is not None:
            return got
        n = len(self._labels)
        if self._points is not None:
            pts, rays, lines = list(self._points), list(self._rays), list(self._lines)
            zero_one = all(x == 0 or x == 1 for p in pts for x in p)
            if pts and not (zero_one and not rays and not lines):  # distinct 0/1 points: extreme
                rows, lin = _v_rows(pts, rays, lines)
                mat = cdd.gmp.matrix_from_array(rows, lin_set=lin, rep_type=cdd.RepType.GENERATOR)
                cdd.gmp.matrix_canonicalize(mat)
                pts, rays, lines = _generators(mat.array, mat.lin_set)
        elif self._cache.get("backend") == "lrs":  # reverse search, see polytopes.lrs
            pts, rays, lines = _lrs.enumerate_h(self)
        elif self._cache.get("backend") == "normaliz":  # see polytopes.normaliz
            from polytopes import normaliz as _nmz

            pts, rays, lines = _nmz.enumerate_h(self)
        else:
            rows, lin = self.h_matrix_rows()
            mat = cdd.gmp.matrix_from_array(rows, lin_set=lin, rep_type=cdd.RepType.INEQUALITY)
            gen = cdd.gmp.copy_generators(cdd.gmp.polyhedron_from_matrix(mat))
            pts, rays, lines = _generators(gen.array, gen.lin_set)
            if all(c.rhs == 0 for c in self.constraints):  # a cone: cdd omits its apex 0
                pts = [(_ZERO,) * n]
        return self._store("vrep", _canonical_vrep(pts, rays, lines))

    # ------------------------------------------------------------------ V side
    @property
    def vertices(self) -> tuple[Vector, ...]:
        """The vertices (extreme points), sorted; with lines, minimal-face representatives."""
        return self._vrep()[0]

    @property
    def rays(self) -> tuple[Vector, ...]:
        """Extreme rays as primitive integer directions (empty for a polytope)."""
        return self._vrep()[1]

    @property
    def lines(self) -> tuple[Vector, ...]:
        """A basis of the lineality space (empty for polytopes, which is the expected case)."""
        return self._vrep()[2]

    def is_empty(self) -> bool:
        """Whether the polyhedron has no point (exact cdd LP if only H is known)."""
        if self.has_vrep:
            return not self._vrep()[0]
        facets = self._cached("facets")
        if facets is not None:
            return facets == _empty_h(len(self._labels))
        return self._lp_cdd((_ZERO,) * len(self._labels), "max").status == "infeasible"

    def is_bounded(self) -> bool:
        """Whether there are no rays and no lines."""
        return not self.rays and not self.lines

    @property
    def dimension(self) -> int:
        """Dimension of the affine hull (-1 when empty).

        From the V-representation's rank when it is known, else ``n - rank`` of the given
        and the implicit equations (cddlib's exact LP ``implicit_linearity_rows``, no
        redundancy removal: 0.07 s against 18 s for the canonical form on P2 of the 3x3
        grid).
        """
        got = self._cached("dim")
        if got is not None:
            return int(got)
        if self.has_vrep:
            pts = self._points if self._points is not None else self.vertices
            rays, lines = (self._rays, self._lines) if self._points is not None else (self.rays, self.lines)
            dim = _affine_dimension(pts, rays, lines)
        elif self._cached("facets") is not None:
            facets = self.facets
            dim = (
                -1
                if facets == _empty_h(len(self._labels))
                else (len(self._labels) - sum(1 for c in facets if c.equality))
            )
        elif self.is_empty():
            dim = -1
        else:
            # the implicit equations by cddlib's exact LP, without removing redundancy:
            # 0.07 s against 18 s for matrix_canonicalize on P2 of the 3x3 grid
            eqs = [self.constraints[i].coeffs for i in sorted(self.implicit_equations())]
            dim = len(self._labels) - (exact_rank(eqs) if eqs else 0)
        return int(self._store("dim", dim))

    def implicit_equations(self) -> frozenset[int]:
        """Indices of the :attr:`constraints` that hold with equality on all of P: the
        given equations and the inequalities that are implicit equations (cddlib's exact
        LP ``implicit_linearity_rows``; no redundancy removal).  Meaningful for a
        non-empty P given by H."""
        got = self._cached("implicit_eqs")
        if got is not None:
            return got  # type: ignore[no-any-return]
        rows, lin = self.h_matrix_rows()
        mat = cdd.gmp.matrix_from_array(rows, lin_set=lin, rep_type=cdd.RepType.INEQUALITY)
        found = frozenset(cdd.gmp.implicit_linearity_rows(mat)) | frozenset(lin)
        return self._store("implicit_eqs", frozenset(i for i in found if i < len(self.constraints)))

    def is_integral(self) -> IntegralityResult:
        """Whether every vertex has integer coordinates; lists the fractional ones."""
        if self.lines:
            raise InvalidConfiguration(
                "integrality of a polyhedron with lines is not defined by its vertices; it has no vertices"
            )
        frac = tuple(v for v in self.vertices if any(x.denominator != 1 for x in v))
        fs = set(frac)
        return IntegralityResult(not frac, frac, tuple(v for v in self.vertices if v not in fs))

    @property
    def integral_vertices(self) -> tuple[Vector, ...]:
        """Vertices with integer coordinates."""
        return self.is_integral().integral_vertices

    @property
    def fractional_vertices(self) -> tuple[Vector, ...]:
        """Vertices with a non-integer coordinate."""
        return self.is_integral().fractional_vertices

    def vertex_orbits(self, group: Any = None, engine: Any = "auto", **options: Any) -> Any:
        """The vertices up to symmetry: an :class:`polytopes.orbits.OrbitResult` (group, one
        canonical representative per orbit with its size and integrality, ``expand()``).

        ``group`` defaults to the coordinate permutations preserving the H-system (or the
        points); H-polytopes are enumerated by the adjacency decomposition with the inner
        ``engine`` (see :func:`polytopes.orbits.vertex_orbits` for ``options``).
        """
        from polytopes.orbits import polytope_vertex_orbits

        return polytope_vertex_orbits(self, group, engine, **options)

    def facet_orbits(self, group: Any = None, engine: Any = "auto", **options: Any) -> Any:
        """The facets up to symmetry: a :class:`polytopes.orbits.FacetOrbitResult`
        (:func:`polytopes.orbits.polytope_facet_orbits`).  A V-polytope whose points are a
        down-closed 0/1 set (a stable-set polytope such as ``P_ind``) goes, with engine
        ``"auto"``, to :func:`polytopes.facet_orbits.antiblocking_facet_orbits` (the walk on
        the polar about 0)."""
        from polytopes.orbits import polytope_facet_orbits

        pts = self._points
        if pts is not None and self.given == "V" and engine == "auto" and not self._rays and not self._lines:
            from polytopes.facet_orbits import antiblocking_facet_orbits, is_down_closed

            if is_down_closed(pts):
                names = ("max_seconds", "progress", "seeds", "store", "executor", "workers")
                keep = {k: options[k] for k in names if k in options}
                return antiblocking_facet_orbits(pts, group, **keep)
        return polytope_facet_orbits(self, group, engine, **options)

    # ------------------------------------------------------------------ H side
    @property
    def facets(self) -> tuple[Constraint, ...]:
        """The canonical irredundant H-representation: implicit equations first (primitive
        integer reduced row echelon form), then one inequality per facet, reduced modulo the
        equations, scaled to coprime integers and sorted.  Equal polyhedra have equal facet
        tuples.  The empty polyhedron has the single facet ``0 <= -1``.  Names of input
        constraints are kept on the facets they define.
        """
        got = self._cached("facets")
        if got is not None:
            return got
        n = len(self._labels)
        if self._h is None:
            if not self._points:
                return self._store("facets", _empty_h(n))
            rows, lin = _v_rows(self._points, self._rays, self._lines)
            if self._cache.get("backend") == "lrs":  # reverse search, see polytopes.lrs
                array, lin_out = _lrs.enumerate_v(rows, lin, self._cache.get("lrs_timeout"))
            elif self._cache.get("backend") == "normaliz":  # see polytopes.normaliz
                from polytopes import normaliz as _nmz

                array, lin_out = _nmz.enumerate_v(
                    rows, lin, n, self._cache.get("lrs_timeout"), int(self._cache.get("threads", 1))
                )
            else:
                mat = cdd.gmp.matrix_from_array(rows, lin_set=lin, rep_type=cdd.RepType.GENERATOR)
                out = cdd.gmp.copy_inequalities(cdd.gmp.polyhedron_from_matrix(mat))
                array, lin_out = out.array, set(out.lin_set)
            names: list[str | None] = [None] * len(array)
        else:
            if self.is_empty():
                return self._store("facets", _empty_h(n))
            rows, lin = self.h_matrix_rows()
            mat = cdd.gmp.matrix_from_array(rows, lin_set=lin, rep_type=cdd.RepType.INEQUALITY)
            _, _, positions = cdd.gmp.matrix_canonicalize(mat)
            array, lin_out = mat.array, set(mat.lin_set)
            names = [None] * len(array)
            for old, new in enumerate(positions):
                if new is not None and old < len(self._h) and names[new] is None:
                    names[new] = self._h[old].name
        eqs, ineqs = [], []
        for i, row in enumerate(array):
            a = tuple(-x for x in row[1:])
            if i in lin_out:
                eqs.append((a, row[0]))
            else:
                ineqs.append((a, row[0], names[i]))
        facets = _canonical_h(eqs, ineqs, n)
        return self._store("facets", facets if facets is not None else _empty_h(n))

    @property
    def equations(self) -> tuple[Constraint, ...]:
        """The implicit equations of the canonical H-representation."""
        return tuple(c for c in self.facets if c.equality)

    @property
    def facet_inequalities(self) -> tuple[Constraint, ...]:
        """The facet-defining inequalities of the canonical H-representation."""
        return tuple(c for c in self.facets if not c.equality)

    # ------------------------------------------------------------------ containment
    def _aligned(self, other: Polytope) -> list[int] | None:
        """Index map from self's coordinates into other's (None when identical order)."""
        if other._labels == self._labels:
            return None
        if set(other._labels) != set(self._labels):
            extra = set(other._labels) ^ set(self._labels)
            raise InvalidConfiguration(f"polytopes live on different coordinates: {extra!r}")
        return [other._index[lab] for lab in self._labels]

    def violated_constraints(self, point: object) -> list[Constraint]:
        """The constraints of :attr:`constraints` that ``point`` violates."""
        x = _vector(point, self._labels, "point")
        return [c for c in self.constraints if not c.is_satisfied_by(x)]

    def contains(self, item: object) -> bool:
        """Whether a point (sequence or ``{label: value}``) or a whole polytope lies in self.

        For a polytope, every vertex, ray and line of ``item`` is tested against
        :attr:`constraints` (see :meth:`non_containment_witness`).
        """
        if isinstance(item, Polytope):
            return self.non_containment_witness(item) is None
        x = _vector(item, self._labels, "point")
        return all(c.is_satisfied_by(x) for c in self.constraints)

    def non_containment_witness(self, other: Polytope) -> NonContainment | None:
        """A vertex (or ray, line) of ``other`` outside self with the violated constraint,
        or None when ``other`` is contained in self.  ``point`` is in self's coordinate order.

        ``other`` is contained in self exactly when each of its *generators* satisfies
        :attr:`constraints` (a half-space contains a convex hull when it contains the
        points), so a V-given ``other`` is tested on its given points, rays and lines:
        no redundancy removal (cddlib's LP per point, minutes for the 1,459 vertices of P2
        of the 3x3 grid) is needed.  When a given point violates ``a.x <= b``, the witness
        is the lexicographically largest of the given points maximizing ``a.x``: a vertex
        of ``other`` (the lex-maximum of a finite set is extreme in its hull, and so within
        the face ``argmax a.x``) that violates the constraint too.
        """
        perm = self._aligned(other)
        cons = self.constraints

        def order(v: Vector) -> Vector:
            return v if perm is None else tuple(v[j] for j in perm)

        given = other._points is not None and "vrep" not in other._cache
        points = other._points if given and other._points is not None else other.vertices
        hit = _first_violation(cons, [order(v) for v in points])
        if hit is not None:
            w, c = hit
            if given:
                w = self._extreme_witness(c, [order(p) for p in points])
            return NonContainment(w, c, "vertex")
        rays = other._rays if given else other.rays
        for r in rays:
            w = order(r)
            for c in cons:
                if not c.direction_ok(w):
                    if given:  # a given ray is not always extreme: ask for the extreme rays
                        return self._ray_witness(other, order)
                    return NonContainment(w, c, "ray")
        for r in other._lines if given else other.lines:
            w = order(r)  # every given line direction lies in the lineality space
            for c in cons:
                if not c.direction_ok(w, line=True):
                    return NonContainment(w, c, "line")
        return None

    @staticmethod
    def _extreme_witness(c: Constraint, points: Sequence[Vector]) -> Vector:
        """The lex-largest point maximizing the violation of ``c`` (``a.x``, or ``|a.x - b|``
        on the violated side of an equation): a vertex of ``conv(points)`` outside ``c``."""
        top = max(c.value(p) for p in points)
        sign = 1
        if c.equality and top <= c.rhs:
            sign = -1
        best = max(sign * c.value(p) for p in points)
        return max(p for p in points if sign * c.value(p) == best)

    def _ray_witness(self, other: Polytope, order: Any) -> NonContainment:
        for kind, gens in (("ray", other.rays), ("line", other.lines)):
            for r in gens:
                w = order(r)
                for c in self.constraints:
                    if not c.direction_ok(w, line=kind == "line"):
                        return NonContainment(w, c, kind)  # type: ignore[arg-type]
        raise SolverFailed("a given ray left self but no extreme ray does")  # pragma: no cover

    def equals(self, other: Polytope) -> bool:
        """Geometric equality (mutual containment), exactly."""
        return self.contains(other) and other.contains(self)

    # ------------------------------------------------------------------ faces
    def face(self, constraint: Constraint) -> Face:
        """The face of P defined by ``constraint`` (see :class:`Face`).

        An equation ``a.x == b`` is valid when it holds on all of P (the face is then P).

        Examples
        --------
        >>> sq = Polytope.from_v("xy", [(0, 0), (1, 0), (0, 1), (1, 1)])
        >>> f = sq.face(Constraint.from_dict("xy", {"x": 1, "y": 1}, 2))
        >>> f.valid, f.dimension, f.is_facet, f.vertices
        (True, 0, False, ((Fraction(1, 1), Fraction(1, 1)),))
        """
        if len(constraint.coeffs) != len(self._labels):
            raise InvalidConfiguration(
                f"constraint {constraint.name or constraint} has "
                f"{len(constraint.coeffs)} coefficients, expected "
                f"{len(self._labels)}"
            )
        verts, rays, lines = self._vrep()
        values = [constraint.value(v) for v in verts]
        b = constraint.rhs
        ray_vals = [constraint.value(r) for r in rays]
        unbounded = any(constraint.value(ln) != 0 for ln in lines) or any(
            rv > 0 if not constraint.equality else rv != 0 for rv in ray_vals
        )
        tight = tuple(v for v, val in zip(verts, values, strict=True) if val == b)
        if constraint.equality:
            violated = tuple(v for v, val in zip(verts, values, strict=True) if val != b)
        else:
            violated = tuple(v for v, val in zip(verts, values, strict=True) if val > b)
        valid = not unbounded and not violated
        max_value = None if unbounded or not verts else max(values)
        face_rays = tuple(r for r, rv in zip(rays, ray_vals, strict=True) if rv == 0)
        dim: int | None = None
        if valid:
            dim = _affine_dimension(tight, face_rays, lines)
        is_facet = valid and dim is not None and dim == self.dimension - 1 and dim >= 0
        return Face(constraint, valid, max_value, tight, face_rays if valid else (), dim, is_facet, violated)

    # ------------------------------------------------------------------ modifiers
    def intersect(self, constraints: Iterable[Constraint], origin: str = "") -> Polytope:
        """A new H-polytope: :attr:`constraints` plus the given ones (e.g. cuts)."""
        return Polytope.from_h(self._labels, (*self.constraints, *constraints), origin=origin or "intersect")

    def project(self, labels_subset: Sequence[Hashable], method: ProjectMethod = "auto") -> Polytope:
        """The image of P under the coordinate projection onto ``labels_subset`` (in that
        order).  ``method="vertices"`` projects the generators (result given by V);
        ``"elimination"`` runs ``cdd.gmp.block_elimination`` and canonicalizes (result given
        by H).  ``"auto"`` picks vertices when the V-representation is known or P is small
        (at most :data:`SMALL_ROWS` constraints and 40 coordinates).  The choice is recorded
        in the result's :attr:`origin` as ``"project:<method>"``.

        Examples
        --------
        >>> sq = Polytope.from_v("xyz", [(0, 0, 0), (1, 0, 1), (0, 1, 1), (1, 1, 2)])
        >>> a, b = sq.project("xz", "vertices"), sq.project("xz", "elimination")
        >>> a.origin, b.origin, a.equals(b), len(a.vertices)
        ('project:vertices', 'project:elimination', True, 4)
        """
        keep = tuple(labels_subset)
        if not keep or len(set(keep)) != len(keep):
            raise InvalidConfiguration(f"projection labels must be distinct, got {keep!r}")
        for lab in keep:
            if lab not in self._index:
                raise InvalidConfiguration(f"cannot project onto unknown label {lab!r}")
        if method == "auto":
            small = len(self._h or ()) <= SMALL_ROWS
            method = "vertices" if self.has_vrep or (small and len(self._labels) <= 40) else "elimination"
        idx = [self._index[lab] for lab in keep]
        if method == "vertices":
            verts, rays, lines = self._vrep()
            return Polytope.from_v(
                keep,
                [tuple(v[i] for i in idx) for v in verts],
                [r for r in (tuple(r[i] for i in idx) for r in rays) if any(r)],
                [ln for ln in (tuple(ln[i] for i in idx) for ln in lines) if any(ln)],
                origin="project:vertices",
            )
        if method != "elimination":
            raise InvalidConfiguration(f"unknown projection method {method!r}")
        n = len(self._labels)
        if self.is_empty():
            return Polytope.from_h(keep, _empty_h(len(keep)), origin="project:elimination")
        rows, lin = self.h_matrix_rows()
        drop = {j + 1 for j in range(n) if j not in set(idx)}
        mat = cdd.gmp.matrix_from_array(rows, lin_set=lin, rep_type=cdd.RepType.INEQUALITY)
        if drop:
            mat = cdd.gmp.block_elimination(mat, drop)
        cdd.gmp.matrix_canonicalize(mat)
        kept_sorted = sorted(idx)  # block_elimination keeps the remaining columns in order
        col = [1 + kept_sorted.index(i) for i in idx]
        cons = [
            Constraint(tuple(-row[j] for j in col), row[0], i in mat.lin_set)
            for i, row in enumerate(mat.array)
        ]
        return Polytope.from_h(keep, cons, origin="project:elimination")

    # ------------------------------------------------------------------ linear programming
    def optimize(
        self,
        objective: Mapping[Hashable, object] | Sequence[object],
        sense: Sense = "max",
        method: LPMethod = "auto",
    ) -> LPResult:
        """Exact optimum of a linear objective over P.

        Parameters
        ----------
        objective : mapping {label: coefficient} or sequence of coefficients
        sense : "max" or "min"
        method : "auto", "cdd", "highs" or "vertices"
            ``"cdd"``: cddlib's exact GMP LP on :attr:`constraints`.  ``"highs"``: HiGHS
            (floating point), then the basis is re-solved in rationals and primal feasibility
            and dual optimality are checked exactly; if that fails the answer comes from cdd.
            ``"vertices"``: the best vertex.  ``"auto"``: vertices when P was given by V,
            HiGHS when there are more than :data:`HIGHS_THRESHOLD` constraints or
            coordinates, else cdd.
        """
        if sense not in ("max", "min"):
            raise InvalidConfiguration(f"sense must be 'max' or 'min', got {sense!r}")
        c = _vector(objective, self._labels, "objective")
        if method == "auto":
            if self._h is None:
                method = "vertices"
            else:
                big = max(len(self._h), len(self._labels)) > HIGHS_THRESHOLD
                method = "highs" if big else "cdd"
        if method == "vertices":
            return self._lp_vertices(c, sense)
        if method == "cdd":
            return self._lp_cdd(c, sense)
        if method == "highs":
            res = _lp_highs(self.constraints, c, sense)
            if isinstance(res, LPResult):
                return res
            fallback = self._lp_cdd(c, sense)
            return LPResult(
                fallback.status,
                fallback.value,
                fallback.vertex,
                sense,
                c,
                fallback.guarantee,
                fallback.duals,
                fallback.constraints,
                f"HiGHS answer not certified ({res}); solved by cdd",
            )
        raise InvalidConfiguration(f"unknown LP method {method!r}")

    def _lp_vertices(self, c: Vector, sense: Sense) -> LPResult:
        verts, rays, lines = self._vrep()
        s = 1 if sense == "max" else -1
        if not verts:
            return LPResult("infeasible", None, None, sense, c, "exact-vertices")

        def val(v: Vector) -> Fraction:
            return sum((a * x for a, x in zip(c, v, strict=True) if a), _ZERO)

        if any(val(ln) != 0 for ln in lines) or any(s * val(r) > 0 for r in rays):
            return LPResult("unbounded", None, None, sense, c, "exact-vertices")
        best = max(verts, key=lambda v: s * val(v))
        return LPResult("optimal", val(best), best, sense, c, "exact-vertices")

    def _lp_cdd(self, c: Vector, sense: Sense) -> LPResult:
        cons = self.constraints
        n = len(self._labels)
        rows: list[list[Any]] = []
        owner: list[tuple[int, int]] = []
        for i, con in enumerate(cons):
            b, a = con.rhs, con.coeffs
            rows.append([b, *(-x for x in a)])
            owner.append((i, 1))
            if con.equality:
                rows.append([-b, *a])
                owner.append((i, -1))
        if not rows:
            rows.append([_ONE] + [_ZERO] * n)
            owner.append((-1, 0))
        obj = cdd.LPObjType.MAX if sense == "max" else cdd.LPObjType.MIN
        lp = cdd.gmp.linprog_from_array([*rows, [_ZERO, *c]], obj)
        cdd.gmp.linprog_solve(lp)
        st = cdd.LPStatusType
        status = lp.status
        if status in (st.INCONSISTENT, st.STRUC_INCONSISTENT, st.DUAL_UNBOUNDED):
            return LPResult("infeasible", None, None, sense, c, "exact-cdd", constraints=cons)
        if status in (st.UNBOUNDED, st.DUAL_INCONSISTENT, st.STRUC_DUAL_INCONSISTENT):
            if status != st.UNBOUNDED and self.is_empty():
                return LPResult("infeasible", None, None, sense, c, "exact-cdd", constraints=cons)
            return LPResult("unbounded", None, None, sense, c, "exact-cdd", constraints=cons)
        if status != st.OPTIMAL:
            raise SolverFailed(f"cdd LP ended with status {status.name}")
        x = tuple(lp.primal_solution)
        sign = 1 if sense == "max" else -1
        y = [_ZERO] * len(cons)
        for r, v in lp.dual_solution:
            i, o = owner[r]
            if i >= 0:
                y[i] += sign * o * v
        value = sum((a * xi for a, xi in zip(c, x, strict=True)), _ZERO)
        duals: Vector | None = tuple(y)
        note = ""
        try:
            check_lp_certificate(cons, c, sense, x, tuple(y))
        except CertificateRejected as exc:  # pragma: no cover - cdd is exact
            duals, note = None, f"cdd dual certificate rejected: {exc}"
        return LPResult("optimal", value, x, sense, c, "exact-cdd", duals, cons, note)
