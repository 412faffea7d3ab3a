"""Regularity of triangulations, exactly, in any dimension, with certificates both ways.

A triangulation ``T`` of ``A`` is *regular* when some height vector ``h`` (one height per
point) lifts the points to ``(a_i, h_i)`` so that the lower facets of the lifted hull
project exactly onto the simplices of ``T`` (De Loera-Rambau-Santos, *Triangulations*,
§2.2 and §5.1; Gelfand-Kapranov-Zelevinsky).  For a d-simplex ``σ`` of ``T`` and a point
``x`` not in ``σ``, the affine dependence ``λ`` of ``σ ∪ {x}`` (unique up to scale because
``σ`` is full-dimensional, normalized with ``λ_x > 0``) gives the condition

.. math:: \\sum_i \\lambda_i h_i > 0 ,

"the lifted ``x`` lies strictly above the hyperplane of the lifted ``σ``".  ``T`` is the
regular triangulation of ``h`` iff this holds for *every* pair ``(σ, x)``.  Local convexity
is enough (a piecewise-linear function on a convex domain that is convex across every
interior ridge is convex): the *folding inequalities* are the pairs ``(σ, x)`` with ``x``
the vertex opposite an interior ridge of ``σ``, plus, for every point ``x`` that ``T`` does
not use, one simplex ``σ`` containing ``x``.  Writing them as ``M h >= 1`` (they are
homogeneous), Farkas' lemma gives the dichotomy that this module decides exactly:

- ``T`` is regular and an integer ``h`` with ``M h >= 1`` exists (heights 0 on the vertices
  of one simplex, hence ``h >= 0`` by convexity); or
- ``T`` is not regular and ``y >= 0``, ``y != 0``, ``y^T M = 0`` exists: a nonnegative
  integer combination of folding inequalities that sums to the zero vector, which no
  regular ``T`` could satisfy since each inequality is necessary for regularity.

Both are found by cddlib's exact LP in GMP rationals (``cdd.gmp``), scaled to integers and
re-checked here exactly; :mod:`proofs.verify_regularity` checks both certificate kinds from
the points alone.

Examples
--------
>>> from geometry.named import mother
>>> from geometry.enumeration import triangulations
>>> A = mother()
>>> results = [regularity(T) for T in triangulations(A)]
>>> len(results), sum(r.regular for r in results)
(18, 16)
>>> r = next(r for r in results if not r.regular)
>>> r.regular, len(r.farkas) > 0, r.guarantee
(False, True, 'exact')
>>> sq = PointConfiguration([[0, 0], [1, 0], [0, 1], [1, 1]])
>>> regular_triangulation(sq, [0, 0, 0, 1]).sorted_simplices()
[[0, 1, 2], [1, 2, 3]]
>>> regularity(regular_triangulation(sq, [0, 0, 0, 1])).heights
(0, 0, 0, 1)
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from fractions import Fraction

from geometry.configuration import PointConfiguration, Simplex
from geometry.errors import InvalidConfiguration, SolverFailed
from geometry.hull import hull_volume
from geometry.simplices import simplices as all_simplices
from geometry.triangulation import Triangulation

__all__ = [
    "FoldingRow",
    "RegularityResult",
    "RegularityTester",
    "dependence",
    "folding_rows",
    "full_order",
    "is_regular",
    "placing",
    "pulling",
    "regular_triangulation",
    "regularity",
]


@dataclass(frozen=True)
class FoldingRow:
    """One folding inequality ``sum_i coeffs[i] h_i > 0`` of a pair ``(simplex, point)``.

    Attributes
    ----------
    simplex : Simplex
        A simplex of the triangulation.
    point : int
        A point not in ``simplex``: the vertex beyond an interior ridge, or an unused point
        lying in ``simplex``.
    coeffs : dict of int to int
        The primitive integer affine dependence of ``simplex ∪ {point}`` with
        ``coeffs[point] > 0`` (zero entries omitted).
    """

    simplex: Simplex
    point: int
    coeffs: dict[int, int]


@dataclass(frozen=True)
class RegularityResult:
    """The verdict of :func:`regularity` with its certificate.

    Attributes
    ----------
    regular : bool
    heights : tuple of int or None
        When regular: integer heights whose lower hull induces the triangulation (0 on the
        vertices of one simplex, all ``>= 0``).
    farkas : tuple of (Simplex, int, int) or None
        When not regular: ``(simplex, point, y)`` with positive integers ``y`` such that
        ``sum y * dependence(simplex, point) = 0``.
    guarantee : str
        ``"exact"``: cddlib's GMP LP, re-checked here in integers.
    """

    regular: bool
    heights: tuple[int, ...] | None = None
    farkas: tuple[tuple[Simplex, int, int], ...] | None = None
    guarantee: str = "exact"


def dependence(A: PointConfiguration, simplex: Sequence[int], x: int) -> dict[int, int]:
    """The primitive integer affine dependence of ``simplex ∪ {x}``, positive on ``x``.

    ``sum_i c_i (1, a_i) = 0`` by Cramer's rule on the homogenized integer points
    (``c_j = (-1)^j det`` of the other ``d+1`` points), divided by the gcd.  Zero entries
    are omitted.

    Raises
    ------
    InvalidConfiguration
        If ``simplex`` is not a full-dimensional d-simplex or contains ``x``.

    Examples
    --------
    >>> sq = PointConfiguration([[0, 0], [1, 0], [0, 1], [1, 1]])
    >>> dependence(sq, (0, 1, 2), 3)
    {0: 1, 1: -1, 2: -1, 3: 1}
    """
    s = tuple(int(i) for i in simplex)
    if len(s) != A.d + 1 or x in s:
        raise InvalidConfiguration(f"dependence needs a d-simplex and a point outside it, got {s}, {x}")
    idx = (*s, int(x))
    c = [(-1) ** j * A.signed_volume_int(idx[:j] + idx[j + 1 :]) for j in range(len(idx))]
    if c[-1] == 0:
        raise InvalidConfiguration(f"simplex {s} is not full-dimensional")
    g = math.gcd(*c)
    sign = 1 if c[-1] > 0 else -1
    return {i: sign * v // g for i, v in zip(idx, c, strict=True) if v != 0}


def _contains(dep: dict[int, int], x: int) -> bool:
    """Whether ``x`` lies in the closed simplex, read from the dependence of ``(σ, x)``."""
    return all(v <= 0 for i, v in dep.items() if i != x)


class _Deps:
    """A cache of :func:`dependence` for one configuration (shared across triangulations)."""

    def __init__(self, A: PointConfiguration) -> None:
        self.A = A
        self.cache: dict[tuple[Simplex, int], dict[int, int]] = {}

    def __call__(self, s: Simplex, x: int) -> dict[int, int]:
        key = (s, x)
        dep = self.cache.get(key)
        if dep is None:
            dep = self.cache[key] = dependence(self.A, s, x)
        return dep


def folding_rows(T: Triangulation, deps: _Deps | None = None) -> list[FoldingRow]:
    """The folding inequalities of ``T`` (see the module docstring), in a canonical order.

    One row per interior ridge (the simplex with the smaller vertex tuple and the vertex of
    its neighbour opposite the ridge) and one per unused point (the first simplex, in sorted
    order, containing it).

    Raises
    ------
    InvalidConfiguration
        If an unused point lies in no simplex, or a ridge lies in more than two simplices
        (then ``T`` is no triangulation).
    """
    A = T.configuration
    dep_of = _Deps(A) if deps is None else deps
    S = sorted(T.simplices)
    ridges: dict[Simplex, list[tuple[Simplex, int]]] = {}
    for s in S:
        for j, v in enumerate(s):
            ridges.setdefault(s[:j] + s[j + 1 :], []).append((s, v))
    rows: list[FoldingRow] = []
    for f in sorted(ridges):
        pair = ridges[f]
        if len(pair) > 2:
            raise InvalidConfiguration(f"ridge {f} lies in {len(pair)} simplices: not a triangulation")
        if len(pair) == 2:
            (s, _), (_, v) = pair
            rows.append(FoldingRow(s, v, dep_of(s, v)))
    used = T.used_points
    for x in range(A.n):
        if x in used:
            continue
        for s in S:
            dep = dep_of(s, x)
            if _contains(dep, x):
                rows.append(FoldingRow(s, x, dep))
                break
        else:
            raise InvalidConfiguration(f"point {x} lies in no simplex of the triangulation")
    return rows


# ---------------------------------------------------------------------- exact LPs (cddlib GMP)
def _lp(rows: list[list[Fraction]], objective: list[Fraction]) -> tuple[str, list[Fraction]]:
    """``min objective.x`` s.t. ``b + a.x >= 0`` for rows ``[b, *a]``, exactly (cdd GMP)."""
    import cdd
    import cdd.gmp

    lp = cdd.gmp.linprog_from_array([*rows, [Fraction(0), *objective]], cdd.LPObjType.MIN)
    cdd.gmp.linprog_solve(lp)
    st = cdd.LPStatusType
    if lp.status == st.OPTIMAL:
        return "optimal", [Fraction(v) for v in lp.primal_solution]
    if lp.status in (st.INCONSISTENT, st.STRUC_INCONSISTENT):
        return "infeasible", []
    raise SolverFailed(f"cdd LP ended with status {lp.status.name}")  # pragma: no cover


def _scale(values: Sequence[Fraction]) -> list[int]:
    """Multiply by the lcm of the denominators and divide by the gcd: primitive integers."""
    L = math.lcm(*(v.denominator for v in values))
    ints = [int(v * L) for v in values]
    g = math.gcd(*ints) or 1
    return [v // g for v in ints]


def _heights(A: PointConfiguration, rows: list[FoldingRow], base: Simplex) -> list[int] | None:
    free = [i for i in range(A.n) if i not in base]
    col = {p: k for k, p in enumerate(free)}
    one, zero = Fraction(1), Fraction(0)
    lp_rows: list[list[Fraction]] = []
    for r in rows:
        a = [zero] * len(free)
        for i, v in r.coeffs.items():
            if i in col:
                a[col[i]] = Fraction(v)
        lp_rows.append([-one, *a])
    for k in range(len(free)):
        lp_rows.append([zero, *(one if j == k else zero for j in range(len(free)))])
    if not free:
        return [0] * A.n
    status, x = _lp(lp_rows, [one] * len(free))
    if status == "infeasible":
        return None
    h = [Fraction(0)] * A.n
    for p, k in col.items():
        h[p] = x[k]
    return _scale(h) if any(h) else [0] * A.n


def _farkas(A: PointConfiguration, rows: list[FoldingRow]) -> list[int]:
    m = len(rows)
    one, zero = Fraction(1), Fraction(0)
    lp_rows: list[list[Fraction]] = []
    for k in range(m):  # y_k >= 0
        lp_rows.append([zero, *(one if j == k else zero for j in range(m))])
    for i in range(A.n):  # sum_k y_k M[k][i] = 0, as two inequalities
        col = [Fraction(r.coeffs.get(i, 0)) for r in rows]
        if any(col):
            lp_rows.append([zero, *col])
            lp_rows.append([zero, *(-c for c in col)])
    lp_rows.append([-one, *([one] * m)])  # sum y >= 1
    status, y = _lp(lp_rows, [one] * m)
    if status != "optimal":
        raise SolverFailed("the folding inequalities are infeasible but cdd found no Farkas vector")
    return _scale(y)


def _check_heights(rows: Iterable[FoldingRow], h: Sequence[int]) -> bool:
    return all(sum(v * h[i] for i, v in r.coeffs.items()) > 0 for r in rows)


class RegularityTester:
    """:func:`regularity` for many triangulations of one configuration (caches dependences).

    Examples
    --------
    >>> from geometry.named import mother
    >>> from geometry.enumeration import triangulations
    >>> test = RegularityTester(mother())
    >>> sum(test(T).regular for T in triangulations(mother()))
    16
    """

    def __init__(self, A: PointConfiguration) -> None:
        self.configuration = A
        self._deps = _Deps(A)

    def __call__(self, T: Triangulation, check: bool = False) -> RegularityResult:
        if T.configuration is not self.configuration and T.configuration != self.configuration:
            raise InvalidConfiguration("the triangulation is not one of this tester's configuration")
        return regularity(T, check=check, _deps=self._deps)


def regularity(T: Triangulation, check: bool = True, _deps: _Deps | None = None) -> RegularityResult:
    """Decide whether ``T`` is regular, with an integer height vector or a Farkas certificate.

    Parameters
    ----------
    T : Triangulation
    check : bool
        First decide that ``T`` is a triangulation (:meth:`Triangulation.check`); turn off
        only for triangulations produced by the enumerators.

    Returns
    -------
    RegularityResult
        ``heights`` (integers, 0 on the vertices of the first simplex) when regular, else
        ``farkas``; both re-checked exactly before they are returned.

    Raises
    ------
    InvalidConfiguration
        If ``check`` and ``T`` is not a triangulation of its configuration (the message
        says why).
    """
    A = T.configuration
    if check:
        rep = T.check()
        if not rep.valid:
            raise InvalidConfiguration(f"not a triangulation of the configuration: {rep.reason}")
    rows = folding_rows(T, _deps)
    base = min(T.simplices)
    h = _heights(A, rows, base)
    if h is not None:
        if not _check_heights(rows, h):  # pragma: no cover - cdd is exact
            raise SolverFailed("cdd's heights violate a folding inequality")
        return RegularityResult(True, heights=tuple(h))
    y = _farkas(A, rows)
    total = [0] * A.n
    for r, yk in zip(rows, y, strict=True):
        for i, v in r.coeffs.items():
            total[i] += yk * v
    if any(total) or not any(y) or min(y) < 0:  # pragma: no cover - cdd is exact
        raise SolverFailed("cdd's Farkas vector does not sum to zero")
    cert = tuple((r.simplex, r.point, yk) for r, yk in zip(rows, y, strict=True) if yk)
    return RegularityResult(False, farkas=cert)


def is_regular(T: Triangulation, check: bool = False) -> bool:
    """``regularity(T, check).regular`` (no validity check by default: for enumerators)."""
    return regularity(T, check=check).regular


def regular_triangulation(A: PointConfiguration, heights: Sequence[int | Fraction]) -> Triangulation:
    """The regular triangulation induced by ``heights`` (the lower hull of the lifted points).

    A d-simplex is a lower facet with no other lifted point on it iff every other point is
    strictly above its lifted hyperplane; those simplices form the triangulation when their
    volumes fill ``conv(A)``.  Brute force over all d-simplices (small configurations).

    Raises
    ------
    InvalidConfiguration
        If the number of heights is not ``n``, or the heights are not generic (the regular
        subdivision has a cell that is not a simplex).
    """
    A.require_full_dimension("a regular triangulation")
    if len(heights) != A.n:
        raise InvalidConfiguration(f"{len(heights)} heights for {A.n} points")
    h = [Fraction(v) for v in heights]
    lower = []
    for s in all_simplices(A, A.d):
        if all(sum(v * h[i] for i, v in dependence(A, s, x).items()) > 0 for x in range(A.n) if x not in s):
            lower.append(s)
    if sum((A.normalized_volume(s) for s in lower), Fraction(0)) != hull_volume(A):
        raise InvalidConfiguration(
            "the heights are not generic: the regular subdivision is not a triangulation"
        )
    return Triangulation._trusted(A, frozenset(lower))


# ---------------------------------------------------------------------- placing and pulling
def full_order(A: PointConfiguration, order: Sequence[int] | None) -> list[int]:
    """``order`` (a sequence of distinct indices) followed by the other points in index order."""
    given = [] if order is None else list(order)
    for i in given:
        if isinstance(i, bool) or not isinstance(i, int) or not 0 <= i < A.n:
            raise InvalidConfiguration(f"order: {i!r} is not a point index in 0..{A.n - 1}")
    if len(set(given)) != len(given):
        raise InvalidConfiguration(f"order: a point is repeated in {given}")
    return given + [i for i in range(A.n) if i not in set(given)]


def _lexicographic(A: PointConfiguration, order: Sequence[int] | None, pull: bool) -> Triangulation:
    """The regular triangulation of the heights ``∓M^k`` for ``M`` large, decided exactly.

    Pulling: point ``order[k]`` gets height ``-M^(n-1-k)``; the sign of ``λ(σ, x).h`` is that
    of ``-λ_i`` for the earliest point ``i`` of the support.  Placing: height ``M^k``; the
    sign is that of ``λ_i`` for the latest point.  No ``M`` is ever formed.
    """
    A.require_full_dimension("a placing or pulling triangulation")
    rank = {p: k for k, p in enumerate(full_order(A, order))}
    deps = _Deps(A)
    cells = []
    for s in all_simplices(A, A.d):
        ok = True
        for x in range(A.n):
            if x in s:
                continue
            lam = deps(s, x)
            if pull:
                i = min(lam, key=rank.__getitem__)
                ok = lam[i] < 0
            else:
                i = max(lam, key=rank.__getitem__)
                ok = lam[i] > 0
            if not ok:
                break
        if ok:
            cells.append(s)
    T = Triangulation._trusted(A, frozenset(cells))
    if sum((A.normalized_volume(s) for s in cells), Fraction(0)) != hull_volume(A):  # pragma: no cover
        raise ArithmeticError("lexicographic heights gave no triangulation")
    return T


def pulling(A: PointConfiguration, order: Sequence[int] | None = None) -> Triangulation:
    """The pulling triangulation for a point order (default index order).

    Pulling the points one after the other (De Loera-Rambau-Santos §4.3): the first point
    is a vertex of every simplex (a star triangulation), the cone from it over the pulling
    triangulations of the facets of ``conv(A)`` not containing it; points in none of those
    facets are not used.  Regular by construction; ``order`` may list only some points, the others follow in
    index order.

    Examples
    --------
    >>> sq = PointConfiguration([[0, 0], [2, 0], [0, 2], [2, 2], [1, 1]])
    >>> pulling(sq, [3]).sorted_simplices()
    [[0, 1, 3], [0, 2, 3]]
    >>> pulling(sq, [4]).sorted_simplices()
    [[0, 1, 4], [0, 2, 4], [1, 3, 4], [2, 3, 4]]
    """
    return _lexicographic(A, order, pull=True)


def placing(A: PointConfiguration, order: Sequence[int] | None = None) -> Triangulation:
    """The placing triangulation for a point order, by lexicographic heights.

    Equal to :meth:`geometry.triangulation.Triangulation.placing` (which places the points
    one by one); points inside the hull of the earlier ones are not used.

    Examples
    --------
    >>> sq = PointConfiguration([[0, 0], [2, 0], [0, 2], [2, 2], [1, 1]])
    >>> placing(sq, [0, 1, 2, 3, 4]).sorted_simplices()
    [[0, 1, 2], [1, 2, 3]]
    """
    return _lexicographic(A, order, pull=False)
