r"""Facet orbits by duality and the Polytope-level entry points of the orbit method.

:func:`facet_orbits_from_points` finds the facet orbits of ``conv(V)`` as the vertex orbits
of its polar about the centroid, taken inside the affine hull (the adjacency decomposition
of :mod:`polytopes.orbits`); :func:`polytope_vertex_orbits` and
:func:`polytope_facet_orbits` serve :meth:`Polytope.vertex_orbits
<polytopes.polytope.Polytope.vertex_orbits>` and :meth:`Polytope.facet_orbits
<polytopes.polytope.Polytope.facet_orbits>`.  All names are also importable from
:mod:`polytopes.orbits`.

References
----------
.. [BDS] D. Bremner, M. Dutour Sikiric, A. Schuermann, Polyhedral representation conversion
   up to symmetries, CRM Proceedings 48 (2009), 45-71, §4.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from typing import TYPE_CHECKING, Any

from geometry.errors import InvalidConfiguration, SolverFailed
from polytopes.constraint import Constraint, Vector, _primitive, exact_rref, exact_solve
from polytopes.symmetry import SymmetryGroup, h_symmetry_group, v_symmetry_group

if TYPE_CHECKING:
    from polytopes.orbits import Engine, OrbitResult

__all__: list[str] = []
_ZERO = Fraction(0)


# ----------------------------------------------------------------------------- facets
def _nullspace(rows: Sequence[Sequence[Fraction]], n: int) -> list[Vector]:
    """A basis of ``{y : r.y = 0 for all rows}``."""
    basis, pivots = exact_rref(list(rows)) if rows else ([], [])
    free = [j for j in range(n) if j not in pivots]
    out = []
    for fj in free:
        y = [_ZERO] * n
        y[fj] = Fraction(1)
        for row, p in zip(basis, pivots, strict=True):
            y[p] = -row[fj]
        out.append(tuple(y))
    return out


def project_normal(a: Sequence[Fraction], equations: Sequence[Sequence[Fraction]]) -> Vector:
    """The orthogonal projection of ``a`` onto ``{d : e.d = 0 for every equation e}``:
    a normal form of an inequality modulo the equations that commutes with every coordinate
    permutation preserving the equations' span."""
    if not equations:
        return tuple(a)
    E = [tuple(e) for e in equations]
    gram = [[sum((x * y for x, y in zip(e, f, strict=True)), _ZERO) for f in E] for e in E]
    rhs = [sum((x * y for x, y in zip(e, a, strict=True)), _ZERO) for e in E]
    lam = exact_solve(gram, rhs)
    if lam is None:  # dependent equations: use an independent subset
        basis, _ = exact_rref(E)
        return project_normal(a, basis)
    return tuple(x - sum((lk * e[j] for lk, e in zip(lam, E, strict=True)), _ZERO) for j, x in enumerate(a))


def facet_orbits_from_points(
    points: Sequence[Sequence[Fraction]],
    group: SymmetryGroup | None = None,
    engine: str | Engine = "auto",
    **options: Any,
) -> tuple[OrbitResult, list[Vector], Vector]:
    """The facet orbits of ``conv(points)`` by the adjacency decomposition of its polar.

    With ``c`` the centroid and ``L`` the linear span of ``points - c``, the polar
    ``{y in L : (p - c).y <= 1}`` has one vertex ``y`` per facet ``y.x <= 1 + y.c``; ``y`` is
    the facet normal projected onto L, so the orbit of a facet is the orbit of ``y``.  Returns
    the orbits of the normals ``y``, the equations of the affine hull (a basis of L's
    orthogonal complement) and ``c``.  ``group`` defaults to the group of the point set.

    Examples
    --------
    >>> F = Fraction
    >>> R, eqs, c = facet_orbits_from_points([(F(0), F(0)), (F(1), F(0)), (F(0), F(1))])
    >>> R.group.order, R.n_total, [o.size for o in R.orbits], eqs
    (2, 3, [2, 1], [])
    """
    from polytopes.orbits import vertex_orbits

    pts = list(dict.fromkeys(tuple(Fraction(x) for x in p) for p in points))
    if not pts:
        raise InvalidConfiguration("no points: the empty polytope has no facets")
    n = len(pts[0])
    if group is None:
        group = v_symmetry_group(pts)
    m = len(pts)
    c = tuple(sum((p[j] for p in pts), _ZERO) / m for j in range(n))
    diffs = [tuple(x - y for x, y in zip(p, c, strict=True)) for p in pts]
    span, _ = exact_rref(diffs)
    equations = _nullspace(span, n)
    if not span:
        raise InvalidConfiguration("a single point has no facets")
    rows = [Constraint(d, Fraction(1)) for d in diffs if any(d)]
    rows += [Constraint(e, _ZERO, True) for e in equations]
    res = vertex_orbits(rows, n, group=group, engine=engine, **options)
    return res, equations, c


def facet_constraint(y: Sequence[Fraction], c: Sequence[Fraction]) -> Constraint:
    """The facet ``y.x <= 1 + y.c`` of a polar vertex ``y`` (centroid ``c``), coprime integers."""
    b = 1 + sum((a * x for a, x in zip(y, c, strict=True)), _ZERO)
    p = _primitive((*y, b))
    return Constraint(p[:-1], p[-1])


__all__ += ["facet_constraint", "facet_orbits_from_points", "project_normal"]


# ------------------------------------------------------------------ Polytope level
@dataclass(frozen=True)
class FacetOrbit:
    """One facet orbit: ``representative`` in the canonical form of :attr:`Polytope.facets`
    (its normal, projected onto the affine hull's direction, is the lexicographic minimum of
    the orbit), the orbit ``size`` and the ``name`` of an input row defining it (if any)."""

    representative: Constraint
    size: int
    name: str | None = None


@dataclass(frozen=True)
class FacetOrbitResult:
    """The facet orbits of a polytope; ``equations`` are its implicit equations (canonical)."""

    group: SymmetryGroup
    orbits: tuple[FacetOrbit, ...]
    equations: tuple[Constraint, ...]
    stats: dict[str, Any] = field(default_factory=dict, compare=False)

    @property
    def n_total(self) -> int:
        return sum(o.size for o in self.orbits)

    def expand(self) -> tuple[Constraint, ...]:
        """Every facet inequality, canonical and sorted as in :attr:`Polytope.facets`."""
        from polytopes.polytope import _canonical_h

        n = self.group.degree
        eqs = [(c.coeffs, c.rhs) for c in self.equations]
        ineqs: list[tuple[Vector, Fraction, str | None]] = []
        for o in self.orbits:
            r = o.representative
            for a, b in {(self.group.act(g, r.coeffs), r.rhs) for g in _elements(self.group, r.coeffs)}:
                ineqs.append((a, b, None))
        out = _canonical_h(eqs, ineqs, n)
        if out is None:  # pragma: no cover - the equations are those of a non-empty polytope
            raise SolverFailed("inconsistent equations")
        return tuple(c for c in out if not c.equality)


def _elements(group: SymmetryGroup, x: Sequence[Any]) -> list[tuple[int, ...]]:
    """Group elements whose images of ``x`` cover the orbit (all elements of a small group;
    for a large one, one transversal element per image)."""
    if group._small():
        return list(group.elements())
    x = tuple(x)
    seen = {x: tuple(range(group.degree))}
    todo = [x]
    while todo:
        y = todo.pop()
        for g in group.generators:
            z = group.act(g, y)
            if z not in seen:
                seen[z] = tuple(g[k] for k in seen[y])
                todo.append(z)
    return list(seen.values())


def _affine_normal(
    a: Sequence[Fraction], b: Fraction, equations: Sequence[Constraint]
) -> tuple[Vector, Fraction]:
    """``a.x <= b`` on ``{E x = c}`` rewritten with ``a`` projected orthogonally onto the
    direction space of the equations (a permutation-equivariant normal form), then scaled to
    coprime integers."""
    E = [e.coeffs for e in equations]
    aL = project_normal(a, E)
    # a - aL lies in span(E): a - aL = sum lam_k e_k, so (a - aL).x = sum lam_k c_k on the hull
    diff = [x - y for x, y in zip(a, aL, strict=True)]
    shift = _ZERO
    if any(diff):
        basis, pivots = exact_rref([(*e.coeffs, e.rhs) for e in equations])
        row = [*diff, _ZERO]
        for brow, p in zip(basis, pivots, strict=True):  # express diff in the RREF basis
            if row[p]:
                f = row[p]
                shift += f * brow[-1]
                row = [x - f * y for x, y in zip(row, brow, strict=True)]
    p_ = _primitive((*aL, b - shift))
    return p_[:-1], p_[-1]


def polytope_vertex_orbits(
    P: Any, group: SymmetryGroup | None = None, engine: str | Engine = "auto", **options: Any
) -> OrbitResult:
    """The vertex orbits of a :class:`~polytopes.polytope.Polytope` (see
    :meth:`Polytope.vertex_orbits`): the adjacency decomposition for an H-polytope, the
    split of the known vertices into orbits for a V-polytope."""
    from polytopes.orbits import Orbit, OrbitResult, get_engine, vertex_orbits

    n = P.ambient_dimension
    if P.given == "H":
        if group is None:
            group = h_symmetry_group(P.constraints, n)
        if group.is_trivial() and not options.pop("decompose_trivial", False):
            t0 = time.perf_counter()
            verts = P.vertices if engine in ("cdd", "auto") else get_engine(engine)(P.constraints, n)
            orbits = tuple(Orbit(tuple(v), 1, all(x.denominator == 1 for x in v)) for v in sorted(verts))
            return OrbitResult(group, orbits, {"plain": True, "seconds": round(time.perf_counter() - t0, 3)})
        options.pop("decompose_trivial", None)
        return vertex_orbits(P.constraints, n, group=group, engine=engine, **options)
    if group is None:
        group = v_symmetry_group(P._points, P._rays)
    seen: dict[Vector, int] = {}
    for v in P.vertices:
        c = tuple(group.canonical(v))
        if c not in seen:
            seen[c] = group.orbit_size(c)
    orbits = tuple(Orbit(c, s, all(x.denominator == 1 for x in c)) for c, s in sorted(seen.items()))
    return OrbitResult(group, orbits, {"from": "vertices"})


def polytope_facet_orbits(
    P: Any, group: SymmetryGroup | None = None, engine: str | Engine = "auto", **options: Any
) -> FacetOrbitResult:
    """The facet orbits of a :class:`~polytopes.polytope.Polytope` (see
    :meth:`Polytope.facet_orbits`).

    An H-polytope: its implicit equations by cddlib's exact LP, then one exact redundancy LP
    per row orbit (a row is a facet unless the rows outside its class of equal rows imply
    it).  A V-polytope: the adjacency decomposition of the polar
    (:func:`facet_orbits_from_points`).
    """
    from polytopes.polytope import _canonical_h

    n = P.ambient_dimension
    stats: dict[str, Any] = {}
    t0 = time.perf_counter()
    if P.given == "V":
        if P._rays or P._lines:
            raise InvalidConfiguration("facet orbits need a polytope (no rays or lines)")
        pts = P.vertices if options.pop("vertices_first", False) else P._points
        res, eqs_raw, c = facet_orbits_from_points(pts, group, engine, **options)
        group = res.group
        canon_eqs = (
            _canonical_h(
                [(e, _ZERO + sum((x * y for x, y in zip(e, c, strict=True)), _ZERO)) for e in eqs_raw], [], n
            )
            or ()
        )
        equations = tuple(canon_eqs)
        orbits = []
        for o in res.orbits:
            fc = facet_constraint(o.representative, c)
            rep = _canonical_h([(e.coeffs, e.rhs) for e in equations], [(fc.coeffs, fc.rhs, None)], n)
            orbits.append(FacetOrbit(next(r for r in rep or () if not r.equality), o.size))
        stats.update(res.stats)
        stats["seconds"] = round(time.perf_counter() - t0, 3)
        return FacetOrbitResult(group, tuple(orbits), equations, stats)
    if group is None:
        group = h_symmetry_group(P.constraints, n)
    if P.is_empty():
        raise InvalidConfiguration("the polytope is empty: it has no facets")
    implicit = P.implicit_equations()
    eq_rows = [P.constraints[i] for i in sorted(implicit)]
    eq_cons = [Constraint(c.coeffs, c.rhs, True) for c in eq_rows]
    canon_eqs = _canonical_h([(c.coeffs, c.rhs) for c in eq_cons], [], n) or ()
    equations = tuple(canon_eqs)
    # inequality rows in the equivariant normal form, merged when equal
    forms: dict[tuple[Vector, Fraction], str | None] = {}
    for i, c in enumerate(P.constraints):
        if i in implicit or c.equality:
            continue
        a, b = _affine_normal(c.coeffs, c.rhs, equations)
        if not any(a):
            continue  # 0 <= b with b >= 0 on a non-empty polytope
        if (a, b) not in forms or forms[(a, b)] is None:
            forms[(a, b)] = c.name
    keys = list(forms)
    index = {k: i for i, k in enumerate(keys)}
    done: set[int] = set()
    orbits = []
    for i, (a, b) in enumerate(keys):
        if i in done:
            continue
        orbit = {(y, b) for y in group.orbit(a)}
        members = {index[k] for k in orbit if k in index}
        if len(members) != len(orbit):
            raise InvalidConfiguration("the group does not map the rows onto themselves")
        done |= members
        rest = [Constraint(keys[j][0], keys[j][1]) for j in range(len(keys)) if j != i] + list(equations)
        from polytopes.polytope import Polytope

        lp = Polytope.from_h(P.labels, rest).optimize(a, "max", method="auto")
        stats["lps"] = stats.get("lps", 0) + 1
        if lp.status == "optimal" and lp.value is not None and lp.value <= b:
            continue  # implied by the other rows: not a facet
        rep_a = min(y for y, _ in orbit)
        rep = _canonical_h([(e.coeffs, e.rhs) for e in equations], [(rep_a, b, forms[(a, b)])], n)
        orbits.append(FacetOrbit(next(r for r in rep or () if not r.equality), len(orbit), forms[(a, b)]))
    stats["seconds"] = round(time.perf_counter() - t0, 3)
    orbits.sort(key=lambda o: (tuple(o.representative.coeffs), o.representative.rhs))
    return FacetOrbitResult(group, tuple(orbits), equations, stats)


__all__ += ["FacetOrbit", "FacetOrbitResult", "polytope_facet_orbits", "polytope_vertex_orbits"]
