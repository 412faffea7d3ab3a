"""Seeded random configurations for the search: trial ``i`` of seed ``S`` is reproducible.

Every generator takes ``(n, d, rng)`` with a :class:`random.Random` seeded from
:func:`trial_seed` and returns an exact :class:`~geometry.PointConfiguration`.

- ``uniform``: distinct integer points in ``[0, bound)^d``;
- ``circle``: rational points on the unit circle (``x = (1-t^2)/(1+t^2)``, ``y = 2t/(1+t^2)``,
  ``t`` a random rational), d = 2;
- ``circle-center``: the center ``(0, 0)`` (point 0) and ``n - 1`` points on the circle;
- ``ellipse``: as ``circle`` with ``y`` scaled by 3/4 (Kyoda et al. Fig. 4);
- ``convex``: points in convex position on the moment curve ``(t, t^2, ..., t^d)``;
- ``grid-perturbed``: points of an integer grid moved by small random rationals.

Each generator *guarantees* some properties (:data:`GUARANTEES`, checked by the predicates
of :data:`PROPERTIES`): points on a circle or an ellipse are in convex and general
position, points on the moment curve in convex and general position.  The search keeps
these properties, and the ones its claim assumes, while it shrinks a counterexample
(:func:`scope_violations`), so that a shrunk counterexample is still inside the search
space (issue #14: without this, shrinking moved points onto a common line).

Examples
--------
>>> A = generate("uniform", 6, 2, trial_seed(1, 0))
>>> A == generate("uniform", 6, 2, trial_seed(1, 0)), A.n
(True, 6)
>>> C = generate("circle", 5, 2, 7)
>>> scope_violations(C, GUARANTEES["circle"])
[]
>>> scope_violations(PointConfiguration([[0, 0], [1, 0], [2, 0], [0, 1]]), ["general-position"])
['general-position']
"""

from __future__ import annotations

import hashlib
import random
from collections.abc import Callable, Sequence
from fractions import Fraction

from geometry.configuration import PointConfiguration
from geometry.errors import InvalidConfiguration

Generator = Callable[[int, int, random.Random], PointConfiguration]


def trial_seed(seed: int, trial: int) -> int:
    """The seed of trial ``trial`` of a search with seed ``seed`` (stable across machines)."""
    h = hashlib.sha256(f"tripoly-search:{seed}:{trial}".encode()).digest()
    return int.from_bytes(h[:8], "big") & ((1 << 63) - 1)


def _uniform(n: int, d: int, rng: random.Random, bound: int = 1000) -> PointConfiguration:
    pts: set[tuple[int, ...]] = set()
    while len(pts) < n:
        pts.add(tuple(rng.randrange(bound) for _ in range(d)))
    order = list(pts)
    rng.shuffle(order)
    return PointConfiguration(sorted(order))


def _circle_params(m: int, rng: random.Random) -> list[Fraction]:
    ts: set[Fraction] = set()
    while len(ts) < m:
        ts.add(Fraction(rng.randrange(-4000, 4001), rng.randrange(1, 1001)))
    return sorted(ts)


def _on_conic(t: Fraction, ratio: Fraction) -> tuple[Fraction, Fraction]:
    return ((1 - t * t) / (1 + t * t), ratio * 2 * t / (1 + t * t))


def _circle(
    n: int, d: int, rng: random.Random, ratio: Fraction = Fraction(1), center: bool = False
) -> PointConfiguration:
    if d != 2:
        raise InvalidConfiguration(
            "the circle, ellipse and circle-center generators are planar (dimension 2)"
        )
    m = n - 1 if center else n
    pts = [_on_conic(t, ratio) for t in _circle_params(m, rng)]
    if center:
        pts = [(Fraction(0), Fraction(0)), *pts]
    return PointConfiguration(pts)


def _convex(n: int, d: int, rng: random.Random) -> PointConfiguration:
    ts = sorted(rng.sample(range(-10 * n, 10 * n + 1), n))
    return PointConfiguration([[t**k for k in range(1, d + 1)] for t in ts])


def _grid_perturbed(n: int, d: int, rng: random.Random) -> PointConfiguration:
    side = 2
    while side**d < n:
        side += 1
    cells = [tuple((k // side**j) % side for j in range(d)) for k in range(side**d)]
    chosen = rng.sample(cells, n)
    pts = [
        [Fraction(10 * c) + Fraction(rng.randrange(-3, 4), rng.randrange(1, 8)) for c in p] for p in chosen
    ]
    return PointConfiguration(pts)


def _convex_position(A: PointConfiguration) -> bool:
    from geometry.hull import hull_vertices

    return A.is_full_dimensional and len(hull_vertices(A)) == A.n


def _all_on_conic(A: PointConfiguration, ratio: Fraction, skip: int = 0) -> bool:
    """Every point from index ``skip`` on satisfies ``x^2 + (y / ratio)^2 = 1``."""
    return A.d == 2 and all(p[0] ** 2 + (p[1] / ratio) ** 2 == 1 for p in A.points[skip:])


def _circle_center(A: PointConfiguration) -> bool:
    return A.n >= 1 and A.d == 2 and all(c == 0 for c in A.points[0]) and _all_on_conic(A, Fraction(1), 1)


PROPERTIES: dict[str, Callable[[PointConfiguration], bool]] = {
    "general-position": lambda A: A.in_general_position,
    "convex-position": _convex_position,
    "on-circle": lambda A: _all_on_conic(A, Fraction(1)),
    "on-ellipse": lambda A: _all_on_conic(A, Fraction(3, 4)),
    "circle-center": _circle_center,
}
"""Named properties of a configuration that a generator guarantees or a claim assumes:
``general-position`` (no d+1 points on a hyperplane), ``convex-position`` (every point a
vertex of the convex hull), ``on-circle`` (every point on the unit circle), ``on-ellipse``
(on ``x^2 + (4y/3)^2 = 1``, the ``ellipse`` generator), ``circle-center`` (point 0 the
origin, the others on the unit circle)."""

GUARANTEES: dict[str, tuple[str, ...]] = {
    "uniform": (),
    "circle": ("on-circle", "convex-position", "general-position"),
    "circle-center": ("circle-center",),
    "ellipse": ("on-ellipse", "convex-position", "general-position"),
    "convex": ("convex-position", "general-position"),
    "grid-perturbed": (),
}
"""The properties of :data:`PROPERTIES` that every configuration of a generator has
(``uniform`` draws distinct integer points, which may be degenerate)."""


def scope_violations(A: PointConfiguration, properties: Sequence[str]) -> list[str]:
    """The names among ``properties`` that ``A`` does not have (``[]``: all hold).

    Raises
    ------
    InvalidConfiguration
        For a name that is not in :data:`PROPERTIES`.
    """
    bad = [p for p in properties if p not in PROPERTIES]
    if bad:
        raise InvalidConfiguration(
            f"unknown configuration propert{'ies' if len(bad) > 1 else 'y'} {', '.join(bad)}; "
            f"known: {', '.join(PROPERTIES)}"
        )
    return [p for p in properties if not PROPERTIES[p](A)]


GENERATORS: dict[str, Generator] = {
    "uniform": _uniform,
    "circle": lambda n, d, rng: _circle(n, d, rng),
    "circle-center": lambda n, d, rng: _circle(n, d, rng, center=True),
    "ellipse": lambda n, d, rng: _circle(n, d, rng, ratio=Fraction(3, 4)),
    "convex": _convex,
    "grid-perturbed": _grid_perturbed,
}


def generate(name: str, n: int, d: int, seed: int) -> PointConfiguration:
    """The configuration of one trial."""
    if name not in GENERATORS:
        raise InvalidConfiguration(f"unknown generator {name!r}; choose one of {', '.join(GENERATORS)}")
    if n < d + 1:
        raise InvalidConfiguration(f"--points {n} is too few for dimension {d} (need at least {d + 1})")
    A = GENERATORS[name](n, d, random.Random(seed))
    return A.with_name(f"{name}-n{n}-d{d}-seed{seed}")
