"""Named point configurations, all exact, and the spec strings that name them.

Every function returns a :class:`~geometry.configuration.PointConfiguration` whose ``name``
is its canonical spec, so ``by_name(A.name) == A``.  The specs let users of the command
line type a name instead of a file:

=========================  ==========================================================
spec                       configuration
=========================  ==========================================================
``pentagon-center``        the regular pentagon with its center, point 0 = center
``convex:N``               convex N-gon, rational points on the unit circle
``polygon-center:K``       center (point 0) and a convex K-gon (points 1..K)
``ellipse:N``              N points on the ellipse ``x^2 + (y/r)^2 = 1``, ``r = 3/4``
``grid:AxB``               the A x B integer grid (``grid:AxBxC`` in R^3)
``cube[:D]``               vertices of the D-cube (default 3)
``simplex[:D]``            vertices of the standard D-simplex (default 2)
``cyclic:N[:D]``           N points on the moment curve in R^D (default 2)
``random:N``               N seeded random integer points in general position in R^2
``random3d:N``             the same in R^3
``unit-cube:N``            N random rational points in [0, 1]^3 (Tajima-Imai §4.2)
``star-polygon:N``         N seeded random points sorted by angle around their centroid (a
                           star-shaped simple polygon; Yousefi-Young §4.1 experiments)
``mother``                 the mother of all examples: 6 points, 18 triangulations, 16 regular
``simplex-product:K:L``    the vertices of the product of simplices Δ_K × Δ_L
=========================  ==========================================================

Options follow as ``key=value`` fields: ``seed=`` (default 0), ``bound=``, ``d=``,
``gp=0`` (drop the general-position requirement; needed above 10,000 planar points or
about 260 in R^3, where the exact rejection test would take too long) for the random families,
``denominator=`` for the circle and the unit cube, ``ratio=p/q`` for the ellipse.

Examples
--------
>>> by_name("convex:7").n, by_name("grid:3x3").n, by_name("cube").n
(7, 9, 8)
>>> A = by_name("random:12:seed=3")
>>> A.name, A.in_general_position, by_name(A.name) == A
('random:12:seed=3', True, True)
>>> by_name("pentagon-centre")  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
geometry.errors.InvalidConfiguration: unknown configuration 'pentagon-centre'; valid names: ...
"""

from __future__ import annotations

import itertools
import math
import random
from collections.abc import Callable, Sequence
from fractions import Fraction

import numpy as np

from geometry.configuration import PointConfiguration
from geometry.empty import _cofactor_columns
from geometry.errors import InvalidConfiguration, TripolyError
from geometry.linalg import rank_frac

__all__ = [
    "NAMED",
    "USAGE",
    "by_name",
    "convex_polygon",
    "cube",
    "cyclic",
    "default_bound",
    "ellipse",
    "ellipse_points",
    "grid",
    "grid3",
    "mother",
    "pentagon_center",
    "polygon_center",
    "random_3d",
    "random_planar",
    "random_uniform",
    "simplex",
    "simplex_product",
    "star_polygon",
    "unit_cube_random",
]

DEFAULT_BOUND = 10**6
"""Largest default coordinate range ``[0, bound)`` of the random integer families."""


#: Largest work for which :func:`random_uniform` enforces general position exactly (a few
#: seconds): ``n^2`` in the plane (10,000 points), ``C(n, d)`` above (263 points in R^3).
GP_MAX_WORK_PLANE = 10**8
GP_MAX_WORK = 3 * 10**6


def default_bound(d: int) -> int:
    """The default ``bound`` in R^d: the largest ``10^k <= 10^6`` keeping ``d x d``
    determinants of differences provably inside int64 (fast vectorized predicates).

    Examples
    --------
    >>> [default_bound(d) for d in (1, 2, 3, 4, 5)]
    [1000000, 1000000, 100000, 10000, 1000]
    """
    bound = DEFAULT_BOUND
    while bound > 10 and math.factorial(d) * bound**d >= 2**62:
        bound //= 10
    return bound


def _require_int(value: object, what: str, minimum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer):
        raise InvalidConfiguration(f"{what} must be an integer, got {value!r}")
    if int(value) < minimum:
        raise InvalidConfiguration(f"{what} must be >= {minimum}, got {int(value)}")
    return int(value)


# ---------------------------------------------------------------------- small fixed ones
def pentagon_center() -> PointConfiguration:
    """The order type of the regular pentagon 1..5 with its center 0 (Tajima-Imai §2.5).

    Exactly ``(0,0), (10,0), (3,9), (-8,6), (-8,-6), (3,-9)``, point 0 the center and
    points 1..5 counterclockwise (the instance of ``docs/claims.md``).  It has 20 triangles and 16
    triangulations.

    Examples
    --------
    >>> A = pentagon_center()
    >>> A.n, A.name, A.in_general_position
    (6, 'pentagon-center', True)
    """
    pts = [(0, 0), (10, 0), (3, 9), (-8, 6), (-8, -6), (3, -9)]
    return PointConfiguration(pts, name="pentagon-center")


def mother() -> PointConfiguration:
    """The "mother of all examples": two nested triangles, 18 triangulations, 16 regular.

    Outer triangle ``(0,0), (4,0), (0,4)`` (points 0, 1, 2) and inner triangle
    ``(1,1), (2,1), (1,2)`` (points 3, 4, 5, each inner point near one outer vertex), the
    smallest configuration with non-regular triangulations (De Loera-Rambau-Santos,
    *Triangulations*, §2.2): the two "twisted" fine triangulations are not regular.

    Examples
    --------
    >>> A = mother()
    >>> A.n, A.name, A.in_general_position
    (6, 'mother', True)
    """
    pts = [(0, 0), (4, 0), (0, 4), (1, 1), (2, 1), (1, 2)]
    return PointConfiguration(pts, name="mother")


def simplex_product(k: int, l: int) -> PointConfiguration:
    """The vertices ``(u_i, v_j)`` of the product of simplices ``Δ_k × Δ_l`` in ``R^(k+l)``.

    ``u_0..u_k`` are ``0, e_1, ..., e_k`` of :func:`simplex` ``(k)``, likewise ``v_j``;
    point ``i*(l+1) + j`` is ``(u_i, v_j)``.  ``Δ2×Δ2`` has 108 triangulations, ``Δ3×Δ2``
    4,488 (TOPCOM; ``topcom-Dnxk`` encodes the same products as vector configurations).

    Examples
    --------
    >>> P = simplex_product(2, 1)
    >>> P.n, P.d, P.name
    (6, 3, 'simplex-product:2:1')
    """
    k = _require_int(k, "simplex-product k", 1)
    l = _require_int(l, "simplex-product l", 1)
    u = simplex(k).points
    v = simplex(l).points
    return PointConfiguration([(*a, *b) for a in u for b in v], name=f"simplex-product:{k}:{l}")


def grid(a: int, b: int) -> PointConfiguration:
    """The ``a x b`` integer grid ``{0..a-1} x {0..b-1}``; point ``x*b + y`` is ``(x, y)``.

    The 3 x 3 grid has 387 triangulations, 64 of them fine (TOPCOM).

    Examples
    --------
    >>> grid(2, 3).to_strings()
    [['0', '0'], ['0', '1'], ['0', '2'], ['1', '0'], ['1', '1'], ['1', '2']]
    """
    a = _require_int(a, "grid width a", 1)
    b = _require_int(b, "grid height b", 1)
    return PointConfiguration(list(itertools.product(range(a), range(b))), name=f"grid:{a}x{b}")


def grid3(a: int, b: int, c: int) -> PointConfiguration:
    """The ``a x b x c`` integer grid in R^3, points in lexicographic order.

    Examples
    --------
    >>> grid3(2, 2, 2).n
    8
    """
    a = _require_int(a, "grid size a", 1)
    b = _require_int(b, "grid size b", 1)
    c = _require_int(c, "grid size c", 1)
    pts = list(itertools.product(range(a), range(b), range(c)))
    return PointConfiguration(pts, name=f"grid:{a}x{b}x{c}")


def cube(d: int = 3) -> PointConfiguration:
    """The ``2^d`` vertices of the unit d-cube (0/1 coordinates, lexicographic order).

    The 3-cube has 74 triangulations.

    Examples
    --------
    >>> cube(2).to_strings()
    [['0', '0'], ['0', '1'], ['1', '0'], ['1', '1']]
    """
    d = _require_int(d, "cube dimension d", 1)
    return PointConfiguration(list(itertools.product((0, 1), repeat=d)), name=f"cube:{d}")


def simplex(d: int) -> PointConfiguration:
    """The ``d+1`` vertices ``0, e_1, ..., e_d`` of the standard d-simplex.

    Examples
    --------
    >>> simplex(2).n, simplex(2).normalized_volume((0, 1, 2))
    (3, Fraction(1, 1))
    """
    d = _require_int(d, "simplex dimension d", 1)
    pts = [[0] * d] + [[int(i == j) for j in range(d)] for i in range(d)]
    return PointConfiguration(pts, name=f"simplex:{d}")


def cyclic(n: int, d: int = 2) -> PointConfiguration:
    """``n`` points ``(t, t^2, ..., t^d)``, ``t = 0..n-1``, on the moment curve.

    Their convex hull is the cyclic polytope ``C(n, d)``; any ``d+1`` of them are affinely
    independent (Vandermonde), so the configuration is in general position.

    Examples
    --------
    >>> cyclic(4, 3).points[3]
    (Fraction(3, 1), Fraction(9, 1), Fraction(27, 1))
    """
    n = _require_int(n, "number of points n", 1)
    d = _require_int(d, "dimension d", 1)
    return PointConfiguration([[t**e for e in range(1, d + 1)] for t in range(n)], name=f"cyclic:{n}:{d}")


# ---------------------------------------------------------------------- circle and ellipse
def _conic_point(t: Fraction | None, ratio: Fraction) -> tuple[Fraction, Fraction]:
    """``((1-t^2)/(1+t^2), ratio * 2t/(1+t^2))``; ``t = None`` (infinity) gives ``(-1, 0)``."""
    if t is None:
        return (Fraction(-1), Fraction(0))
    s = 1 + t * t
    return ((1 - t * t) / s, ratio * 2 * t / s)


def _regular_parameters(n: int, denominator: int) -> list[Fraction | None]:
    """Rational ``t_k ~ tan(pi k / n)`` for ``theta_k = 2 pi k / n`` (``None`` = infinity).

    Symmetric by construction: ``t_{n-k} = -t_k`` (mirror in the x-axis) and, for even
    ``n``, ``t_{k+n/2} = -1/t_k`` (antipodes exact), so the points have the symmetries of the
    regular n-gon that fix the x-axis and the center; only the first quarter is rounded.
    """
    ts: list[Fraction | None] = [None] * n
    for k in range(n):
        if 2 * k == n:
            ts[k] = None
        elif k == 0:
            ts[k] = Fraction(0)
        elif 2 * k > n:
            prev = ts[n - k]
            ts[k] = None if prev is None else -prev
        elif 4 * k == n:
            ts[k] = Fraction(1)
        elif n % 2 == 0 and 4 * k > n:
            prev = ts[n // 2 - k]
            ts[k] = None if not prev else 1 / prev
        else:
            ts[k] = Fraction(math.tan(math.pi * k / n)).limit_denominator(denominator)
    return ts


def _strictly_convex_ccw(A: PointConfiguration) -> bool:
    """Exact check: every point lies strictly left of every edge ``(i, i+1)`` (cyclically)."""
    n = A.n
    if n < 3:
        return False
    P = np.array(A.integer_points, dtype=object)
    for i in range(n):
        a, b = P[i], P[(i + 1) % n]
        rest = np.array([j for j in range(n) if j not in (i, (i + 1) % n)])
        v = P[rest] - a
        cross = (b[0] - a[0]) * v[:, 1] - (b[1] - a[1]) * v[:, 0]
        if not bool(np.all(cross > 0)):
            return False
    return True


def _circle_polygon(n: int, ratio: Fraction, denominator: int) -> list[tuple[Fraction, Fraction]]:
    """Points of a near-regular convex n-gon on the conic, raising the denominator if needed."""
    den = denominator
    for _ in range(8):
        pts = [_conic_point(t, ratio) for t in _regular_parameters(n, den)]
        if len(set(pts)) == n and _strictly_convex_ccw(PointConfiguration(pts)):
            return pts
        den *= 10
    raise TripolyError(f"could not place a convex {n}-gon with parameter denominators <= {den}")


def convex_polygon(n: int, denominator: int = 1000) -> PointConfiguration:
    """A convex n-gon of rational points on the unit circle near the regular n-gon.

    Point ``k`` is ``((1-t^2)/(1+t^2), 2t/(1+t^2))`` with ``t`` a rational approximation
    (``limit_denominator(denominator)``) of ``tan(theta/2)``, ``theta = 2 pi k/n``, and
    ``(-1, 0)`` for ``theta = pi``; points are counterclockwise from ``(1, 0)``, mirror
    symmetric in the x-axis and (for even n) centrally symmetric.  Convex position (every
    point strictly left of every edge) is checked exactly; the denominator is raised if
    the rounding ever made two points equal.

    Examples
    --------
    >>> P = convex_polygon(6)
    >>> P.name, P.to_strings()[1], P.to_strings()[3]
    ('convex:6', ['326040/652081', '564719/652081'], ['-1', '0'])
    >>> all(P.orientation((i, j, k)) == 1 for i, j, k in [(0, 1, 2), (0, 2, 4), (1, 3, 5)])
    True
    """
    n = _require_int(n, "convex_polygon: number of vertices n", 3)
    den = _require_int(denominator, "denominator", 1)
    name = f"convex:{n}" if den == 1000 else f"convex:{n}:denominator={den}"
    return PointConfiguration(_circle_polygon(n, Fraction(1), den), name=name)


def polygon_center(k: int, denominator: int = 1000) -> PointConfiguration:
    """The center ``(0, 0)`` as point 0 and :func:`convex_polygon` ``(k)`` as points 1..k.

    Index 0 is the center, as in :func:`pentagon_center` (which has the same order type as
    ``polygon_center(5)``).  For even ``k`` antipodal vertices are exact, so the center lies
    on the ``k/2`` long diagonals, as in the regular polygon; odd ``k`` gives general
    position.  Yousefi-Young §1 use the 13-gon with its center.

    Examples
    --------
    >>> A = polygon_center(13)
    >>> A.n, A.points[0], A.in_general_position
    (14, (Fraction(0, 1), Fraction(0, 1)), True)
    >>> polygon_center(6).in_general_position
    False
    """
    k = _require_int(k, "polygon_center: number of vertices k", 3)
    den = _require_int(denominator, "denominator", 1)
    name = f"polygon-center:{k}" if den == 1000 else f"polygon-center:{k}:denominator={den}"
    pts = [(Fraction(0), Fraction(0)), *_circle_polygon(k, Fraction(1), den)]
    return PointConfiguration(pts, name=name)


def ellipse_points(
    params: Sequence[Fraction | int | None], ratio: Fraction = Fraction(3, 4), name: str = ""
) -> PointConfiguration:
    """Points ``((1-t^2)/(1+t^2), ratio * 2t/(1+t^2))`` on an ellipse, one per parameter.

    ``t = None`` stands for ``t = infinity``, the point ``(-1, 0)``.  The ellipse has axes
    1 and ``ratio`` (Kyoda-Imai-Takeuchi-Tajima §3.1, Fig. 4 use the axis ratio 3/4).

    Raises
    ------
    InvalidConfiguration
        For a non-positive or non-rational ratio, a float parameter or repeated parameters.

    Examples
    --------
    >>> ellipse_points([0, 1, None, -1]).to_strings()
    [['1', '0'], ['0', '3/4'], ['-1', '0'], ['0', '-3/4']]
    """
    if isinstance(ratio, float) or not isinstance(ratio, Fraction | int) or isinstance(ratio, bool):
        raise InvalidConfiguration(f"ellipse ratio must be an exact rational (Fraction), got {ratio!r}")
    r = Fraction(ratio)
    if r <= 0:
        raise InvalidConfiguration(f"ellipse ratio must be positive, got {r}")
    ts: list[Fraction | None] = []
    for i, t in enumerate(params):
        if t is None:
            ts.append(None)
        elif isinstance(t, Fraction | int) and not isinstance(t, bool):
            ts.append(Fraction(t))
        else:
            raise InvalidConfiguration(f"ellipse parameter {i}: {t!r} is not an exact rational or None")
    return PointConfiguration([_conic_point(t, r) for t in ts], name=name)


def ellipse(
    n: int, ratio: Fraction = Fraction(3, 4), seed: int | None = None, denominator: int = 1000
) -> PointConfiguration:
    """``n`` rational points on the ellipse of axis ratio ``ratio``, counterclockwise.

    Without a seed the parameters are those of :func:`convex_polygon` (the affine image of
    the near-regular n-gon, evenly spread eccentric angles); with a seed the angles are
    uniform random, each ``t = tan(theta/2)`` rounded with ``limit_denominator``.

    Examples
    --------
    >>> E = ellipse(8)
    >>> E.name, E.points[2]
    ('ellipse:8', (Fraction(0, 1), Fraction(3, 4)))
    >>> ellipse(8, seed=1).name
    'ellipse:8:seed=1'
    """
    n = _require_int(n, "ellipse: number of points n", 1)
    den = _require_int(denominator, "denominator", 1)
    r = Fraction(ratio)
    fields = [f"ellipse:{n}"]
    if r != Fraction(3, 4):
        fields.append(f"ratio={r}")
    if den != 1000:
        fields.append(f"denominator={den}")
    if seed is None:
        if n >= 3:
            return PointConfiguration(_circle_polygon(n, r, den), name=":".join(fields))
        params: list[Fraction | None] = _regular_parameters(n, den)
    else:
        fields.append(f"seed={seed}")
        rng = random.Random(seed)
        chosen: set[Fraction] = set()
        while len(chosen) < n:
            theta = rng.uniform(0.0, 2 * math.pi)
            chosen.add(Fraction(math.tan(theta / 2)).limit_denominator(den))
        ordered = sorted(chosen, key=lambda t: (t < 0, t))  # by increasing angle from 0
        params = list(ordered)
    return ellipse_points(params, r, name=":".join(fields))


# ---------------------------------------------------------------------- random families
def random_uniform(
    n: int, d: int, seed: int = 0, bound: int | None = None, general_position: bool = True
) -> PointConfiguration:
    """``n`` seeded uniform random integer points in ``[0, bound)^d``.

    The default ``bound`` is :func:`default_bound` ``(d)``: ``10^6`` in the plane, ``10^5``
    in R^3, so that orientations stay in int64.

    With ``general_position`` (default) a drawn point is rejected and redrawn when it lies
    on a hyperplane through ``d`` earlier points (or, among the first ``d``, in the affine
    span of the earlier ones); the test is exact and vectorized over all hyperplanes.
    Reproducible: the same ``(n, d, seed, bound)`` always give the same points
    (:class:`random.Random`).

    Raises
    ------
    InvalidConfiguration
        If the points cannot be drawn (too many points for the range).

    Examples
    --------
    >>> A = random_uniform(7, 4, seed=1, bound=100)
    >>> A.name, A.in_general_position, A == random_uniform(7, 4, seed=1, bound=100)
    ('random:7:d=4:seed=1:bound=100', True, True)
    """
    n = _require_int(n, "number of points n", 1)
    d = _require_int(d, "dimension d", 1)
    bound = default_bound(d) if bound is None else _require_int(bound, "bound", 1)
    if bound**d < n:
        raise InvalidConfiguration(f"cannot draw {n} distinct points in [0, {bound})^{d}")
    rng = random.Random(seed)
    dtype: type = np.int64 if math.factorial(d) * bound**d < 2**63 else object
    planar_fast = d == 2 and dtype is np.int64 and bound < 2**30
    if general_position:
        # the exact test costs O(m) per draw in the plane (directions to the m earlier
        # points) and O(C(m, d-1)) above: refuse sizes that would take minutes
        work, cap = (n * n, GP_MAX_WORK_PLANE) if planar_fast else (math.comb(n, d), GP_MAX_WORK)
        if work > cap:
            raise InvalidConfiguration(
                f"{n} random points in general position in R^{d}: the exact rejection test would "
                f"take too long (work {work:.2g} > {cap:.0e}); add ':gp=0' to draw them "
                "without it (collinear/coplanar tuples are then merely unlikely)"
            )
    pts: list[tuple[int, ...]] = []
    seen: set[tuple[int, ...]] = set()
    # hyperplanes N . (x - base) = 0 through d earlier points, in a buffer grown by doubling
    normals: np.ndarray = np.zeros((16, d), dtype=dtype)
    bases: np.ndarray = np.zeros((16, d), dtype=dtype)
    nh = 0
    P2: np.ndarray = np.zeros((n, 2), dtype=np.int64)
    K = 2 * bound + 1
    attempts, limit = 0, 1000 + 100 * n
    while len(pts) < n:
        attempts += 1
        if attempts > limit:
            raise InvalidConfiguration(
                f"could not draw {n} points in general position in [0, {bound})^{d} "
                f"(stuck at {len(pts)} after {limit} draws); increase bound"
            )
        q = tuple(rng.randrange(bound) for _ in range(d))
        if q in seen:
            continue
        m = len(pts)
        if general_position and planar_fast:
            if m >= 2:  # q on a line through two earlier points: two parallel directions
                D = P2[:m] - np.array(q, dtype=np.int64)
                g = np.gcd(D[:, 0], D[:, 1])
                dx, dy = D[:, 0] // g, D[:, 1] // g
                flip = (dx < 0) | ((dx == 0) & (dy < 0))
                key = np.where(flip, -dx, dx) * K + np.where(flip, -dy, dy)
                if np.unique(key).size < m:
                    continue
        elif general_position:
            if m < d:
                if m >= 1 and rank_frac([[a - b for a, b in zip(p, q, strict=True)] for p in pts]) < m:
                    continue
            else:
                qa: np.ndarray = np.array(q, dtype=dtype)
                vals = ((qa[None, :] - bases[:nh]) * normals[:nh]).sum(axis=1)
                if bool(np.any(vals == 0)):
                    continue
            if m >= d - 1:  # new hyperplanes: q with every (d-1)-subset of earlier points
                P: np.ndarray = np.array(pts, dtype=dtype).reshape(m, d)
                qa = np.array(q, dtype=dtype)
                subsets = list(itertools.combinations(range(m), d - 1))
                idx = np.array(subsets, dtype=np.intp).reshape(len(subsets), d - 1)
                R = P[idx] - qa[None, None, :]  # (h, d-1, d)
                new = _cofactor_columns(R)
                if nh + len(new) > normals.shape[0]:
                    size = max(2 * normals.shape[0], nh + len(new))
                    normals = np.concatenate([normals[:nh], np.zeros((size - nh, d), dtype=dtype)])
                    bases = np.concatenate([bases[:nh], np.zeros((size - nh, d), dtype=dtype)])
                normals[nh : nh + len(new)] = new
                bases[nh : nh + len(new)] = qa
                nh += len(new)
        if d == 2 and planar_fast:
            P2[m] = q
        pts.append(q)
        seen.add(q)
    fields = [f"random:{n}"] if d == 2 else [f"random3d:{n}"] if d == 3 else [f"random:{n}:d={d}"]
    fields.append(f"seed={seed}")
    if bound != default_bound(d):
        fields.append(f"bound={bound}")
    if not general_position:
        fields.append("gp=0")
    return PointConfiguration(pts, name=":".join(fields))


def random_planar(
    n: int, seed: int = 0, bound: int | None = None, general_position: bool = True
) -> PointConfiguration:
    """``n`` seeded random integer points in ``[0, bound)^2``, by default no three collinear.

    See :func:`random_uniform`.

    Examples
    --------
    >>> A = random_planar(10, seed=2)
    >>> A.name, A.in_general_position
    ('random:10:seed=2', True)
    """
    return random_uniform(n, 2, seed, bound, general_position)


def random_3d(
    n: int, seed: int = 0, bound: int | None = None, general_position: bool = True
) -> PointConfiguration:
    """``n`` seeded random integer points in ``[0, bound)^3``, by default no four coplanar.

    Examples
    --------
    >>> random_3d(8, seed=2).name
    'random3d:8:seed=2'
    """
    return random_uniform(n, 3, seed, bound, general_position)


def unit_cube_random(
    n: int, seed: int = 0, denominator: int = DEFAULT_BOUND, d: int = 3
) -> PointConfiguration:
    """``n`` random rational points ``k/denominator`` in ``[0, 1]^d``, general position.

    The instances of Tajima-Imai §4.2 (Figs. 5-7: point sets in a unit cube); the integer
    points are those of :func:`random_uniform` with ``bound = denominator + 1``.

    Examples
    --------
    >>> A = unit_cube_random(5, seed=1, denominator=10)
    >>> A.name, all(0 <= x <= 1 for p in A.points for x in p)
    ('unit-cube:5:seed=1:denominator=10', True)
    """
    den = _require_int(denominator, "denominator", 1)
    base = random_uniform(n, d, seed, bound=den + 1)
    fields = [f"unit-cube:{n}", f"seed={seed}"]
    if den != DEFAULT_BOUND:
        fields.append(f"denominator={den}")
    if d != 3:
        fields.append(f"d={d}")
    pts = [[x / den for x in p] for p in base.points]
    return PointConfiguration(pts, name=":".join(fields))


def _angular_order(vec: Sequence[tuple[Fraction, Fraction]]) -> list[int]:
    """Indices of the nonzero vectors ``vec`` by exact angle in ``(-pi, pi]`` (the order of
    ``atan2``): lower half-plane, positive x-axis, upper half-plane, negative x-axis, and
    counter-clockwise by cross product within each."""
    import functools

    def part(v: tuple[Fraction, Fraction]) -> int:
        dx, dy = v
        if dy < 0:
            return 0
        if dy == 0:
            return 1 if dx > 0 else 3
        return 2

    def cmp(i: int, j: int) -> int:
        gi, gj = part(vec[i]), part(vec[j])
        if gi != gj:
            return -1 if gi < gj else 1
        cross = vec[i][0] * vec[j][1] - vec[i][1] * vec[j][0]
        return -1 if cross > 0 else (1 if cross < 0 else 0)

    return sorted(range(len(vec)), key=functools.cmp_to_key(cmp))


def star_polygon(n: int, seed: int = 0, bound: int = 1000) -> PointConfiguration:
    """``n`` seeded random integer points in ``[0, bound)^2`` (general position) in the
    counter-clockwise order of their angle around the centroid: the vertices of a simple,
    star-shaped polygon, as in the simple-polygon experiments of Yousefi-Young §4.1.

    The order is exact (half-plane and cross-product comparisons, the same order as
    ``atan2`` from the angle just above -pi); the polygon is accepted when every turn
    around the centroid is counter-clockwise and less than pi, otherwise the seed advances
    by 1000.  The name carries the seed that was accepted, so ``by_name(A.name) == A``.

    Examples
    --------
    >>> A = star_polygon(8, seed=1)
    >>> A.n, by_name(A.name) == A, A.name.startswith("star-polygon:8:seed=")
    (8, True, True)
    """
    if n < 3:
        raise InvalidConfiguration(f"star-polygon: needs at least 3 points, got {n}")
    while True:
        A = random_uniform(n, 2, seed, bound, True)
        cx = sum((p[0] for p in A.points), Fraction(0)) / n
        cy = sum((p[1] for p in A.points), Fraction(0)) / n
        vec = [(p[0] - cx, p[1] - cy) for p in A.points]

        order = _angular_order(vec)
        ring = [vec[i] for i in order]
        if all(ring[i][0] * ring[(i + 1) % n][1] - ring[i][1] * ring[(i + 1) % n][0] > 0 for i in range(n)):
            name = f"star-polygon:{n}:seed={seed}" + ("" if bound == 1000 else f":bound={bound}")
            return PointConfiguration([A.points[i] for i in order], name=name)
        seed += 1000


# ---------------------------------------------------------------------- registry
NAMED: dict[str, Callable[..., PointConfiguration]] = {
    "pentagon-center": pentagon_center,
    "convex": convex_polygon,
    "polygon-center": polygon_center,
    "ellipse": ellipse,
    "grid": grid,
    "cube": cube,
    "simplex": simplex,
    "cyclic": cyclic,
    "random": random_uniform,
    "random3d": random_3d,
    "unit-cube": unit_cube_random,
    "mother": mother,
    "star-polygon": star_polygon,
    "simplex-product": simplex_product,
}
"""The configuration families by spec name (``grid`` also covers ``grid:AxBxC``)."""

USAGE: dict[str, str] = {
    "pentagon-center": "pentagon-center",
    "convex": "convex:N",
    "polygon-center": "polygon-center:K",
    "ellipse": "ellipse:N[:ratio=p/q][:seed=S]",
    "grid": "grid:AxB or grid:AxBxC",
    "cube": "cube[:D]",
    "simplex": "simplex[:D]",
    "cyclic": "cyclic:N[:D]",
    "random": "random:N[:seed=S][:bound=B][:d=D][:gp=0]",
    "random3d": "random3d:N[:seed=S][:bound=B][:gp=0]",
    "unit-cube": "unit-cube:N[:seed=S][:denominator=Q]",
    "mother": "mother",
    "star-polygon": "star-polygon:N[:seed=S][:bound=B]",
    "simplex-product": "simplex-product:K:L",
}
"""How to write each spec (shown in error messages and by the CLI)."""

_OPTIONS: dict[str, set[str]] = {
    "convex": {"denominator"},
    "polygon-center": {"denominator"},
    "ellipse": {"ratio", "seed", "denominator"},
    "random": {"seed", "bound", "d", "gp"},
    "random3d": {"seed", "bound", "gp"},
    "unit-cube": {"seed", "denominator", "d"},
    "star-polygon": {"seed", "bound"},
}
_POSITIONAL: dict[str, tuple[int, int]] = {
    "pentagon-center": (0, 0),
    "convex": (1, 1),
    "polygon-center": (1, 1),
    "ellipse": (1, 1),
    "grid": (1, 1),
    "cube": (0, 1),
    "simplex": (0, 1),
    "cyclic": (1, 2),
    "random": (1, 1),
    "random3d": (1, 1),
    "unit-cube": (1, 1),
    "mother": (0, 0),
    "star-polygon": (1, 1),
    "simplex-product": (2, 2),
}


def _valid_names() -> str:
    return ", ".join(USAGE.values())


def by_name(spec: str) -> PointConfiguration:
    """The configuration named by a spec such as ``"convex:7"`` or ``"random:12:seed=3"``.

    Parameters
    ----------
    spec : str
        ``name[:positional...][:key=value...]``; see the module docstring and
        :data:`USAGE`.

    Raises
    ------
    InvalidConfiguration
        For an unknown name (the message lists the valid ones), a wrong number of fields, a
        non-integer where an integer is needed or an unknown option.

    Examples
    --------
    >>> by_name("cyclic:8:3").name, by_name("polygon-center:13").n, by_name("ellipse:8").n
    ('cyclic:8:3', 14, 8)
    >>> by_name("grid:3x3x2").d
    3
    >>> by_name("convex:x")
    Traceback (most recent call last):
    ...
    geometry.errors.InvalidConfiguration: convex: 'x' is not an integer (usage: convex:N)
    """
    if not isinstance(spec, str):
        raise InvalidConfiguration(f"a configuration spec is a string, got {spec!r}")
    fields = [f.strip() for f in spec.strip().split(":")]
    name = fields[0].lower()
    if name not in NAMED:
        raise InvalidConfiguration(f"unknown configuration {spec.strip()!r}; valid names: {_valid_names()}")
    usage = USAGE[name]
    positional = [f for f in fields[1:] if "=" not in f]
    options: dict[str, str] = {}
    for f in fields[1:]:
        if "=" in f:
            key, _, value = f.partition("=")
            key = key.strip().lower()
            if key not in _OPTIONS.get(name, set()):
                allowed = ", ".join(sorted(_OPTIONS.get(name, set()))) or "none"
                raise InvalidConfiguration(
                    f"{name}: unknown option {key!r} (options: {allowed}; usage: {usage})"
                )
            options[key] = value.strip()
    lo, hi = _POSITIONAL[name]
    if not lo <= len(positional) <= hi:
        raise InvalidConfiguration(f"{name}: wrong number of fields in {spec.strip()!r} (usage: {usage})")

    def integer(text: str) -> int:
        try:
            return int(text)
        except ValueError:
            raise InvalidConfiguration(f"{name}: {text!r} is not an integer (usage: {usage})") from None

    opts_int = {k: integer(v) for k, v in options.items() if k != "ratio"}
    if name == "pentagon-center":
        return pentagon_center()
    if name == "mother":
        return mother()
    if name == "grid":
        sizes = [integer(x) for x in positional[0].lower().split("x")]
        if len(sizes) == 2:
            return grid(*sizes)
        if len(sizes) == 3:
            return grid3(*sizes)
        raise InvalidConfiguration(f"grid: expected AxB or AxBxC, got {positional[0]!r}")
    args = [integer(x) for x in positional]
    if name == "ellipse":
        ratio = Fraction(3, 4)
        if "ratio" in options:
            try:
                ratio = Fraction(options["ratio"])
            except (ValueError, ZeroDivisionError):
                raise InvalidConfiguration(
                    f"ellipse: bad ratio {options['ratio']!r} (usage: {usage})"
                ) from None
        return ellipse(args[0], ratio, opts_int.get("seed"), opts_int.get("denominator", 1000))
    if name == "random":
        return random_uniform(
            args[0],
            opts_int.get("d", 2),
            opts_int.get("seed", 0),
            opts_int.get("bound"),
            bool(opts_int.get("gp", 1)),
        )
    if name == "random3d":
        return random_3d(
            args[0],
            opts_int.get("seed", 0),
            opts_int.get("bound"),
            bool(opts_int.get("gp", 1)),
        )
    if name == "unit-cube":
        return unit_cube_random(
            args[0],
            opts_int.get("seed", 0),
            opts_int.get("denominator", DEFAULT_BOUND),
            opts_int.get("d", 3),
        )
    if name == "cube":
        return cube(*args) if args else cube()
    if name == "simplex":
        return simplex(*args) if args else simplex(2)
    return NAMED[name](*args, **opts_int)
