"""Regularity certificates: making them, and checking them from the points alone.

Claim id ``regularity``: "the triangulation ``T`` of ``A`` is regular" (verdict
``verified``) or "is a triangulation that is not regular" (verdict ``refuted``).  The
witness is one of::

    {"triangulation": [[i, j, k], ...], "heights": ["h_0", ..., "h_{n-1}"]}
    {"triangulation": [[i, j, k], ...], "farkas": [[[i, j, k], x, "y"], ...]}

The verifier decides the verdict from the witness kind and rejects a certificate whose
stated verdict differs.  It uses only :mod:`proofs.exact` (Fractions, its own
determinants) and recomputes every affine dependence from the coordinates:

heights
    For every simplex ``σ`` of ``T`` and every point ``x`` not in ``σ``, the lifted ``x``
    lies strictly above the hyperplane of the lifted ``σ``: ``sum_i λ_i h_i > 0`` for the
    affine dependence ``λ`` of ``σ ∪ {x}`` with ``λ_x > 0`` (primitive integers: the
    normalization that the multipliers of a Farkas certificate refer to).  So each ``σ`` is a lower
    facet of the lifted hull containing no other lifted point; the normalized volumes of
    the simplices add up to that of ``conv(A)``, so they are *all* the lower facets: ``T``
    is the regular triangulation of ``h`` (hence a triangulation).
farkas
    ``T`` is a triangulation (checked: full-dimensional simplices, pairwise proper
    intersection by circuits, volumes); every row ``(σ, x, y)`` has ``σ`` in ``T``, ``x``
    not in ``σ`` and ``y > 0``; and ``sum y λ(σ, x) = 0``.  Each ``λ(σ, x).h > 0`` is
    necessary for ``T`` to be induced by ``h`` (the lower facet ``σ`` has every other lifted
    point strictly above it), and a positive combination of them summing to the zero vector
    would give ``0 > 0``: no height vector induces ``T``.

Examples
--------
>>> from geometry.named import mother
>>> from geometry.enumeration import triangulations
>>> from proofs.verifier import verify
>>> A = mother()
>>> certs = [regularity_certificate(T) for T in triangulations(A)]
>>> sorted({c["verdict"] for c in certs}), sum(c["verdict"] == "refuted" for c in certs)
(['refuted', 'verified'], 2)
>>> verify(certs[0]).split(":")[0]
'regular triangulation'
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from fractions import Fraction
from typing import Any

from geometry.errors import MalformedCertificate
from proofs import exact as X  # noqa: N812
from proofs.certificate import make_certificate, points_of, q
from proofs.verifier import Proved, require, verifies

CLAIM = "regularity"
Point = X.Point


def regularity_certificate(T: Any, check: bool = True) -> dict[str, Any]:
    """The certificate of the regularity verdict of a :class:`geometry.triangulation.Triangulation`.

    Decided by :func:`geometry.regularity.regularity`; ``verdict`` is ``verified`` (with
    integer heights) or ``refuted`` (with a Farkas combination of folding inequalities).
    """
    from geometry.regularity import regularity
    from proofs.certificate import config_from

    r = regularity(T, check=check)
    A = T.configuration
    tri = T.sorted_simplices()
    witness: dict[str, Any] = {"triangulation": tri}
    if r.regular:
        assert r.heights is not None
        witness["heights"] = [q(h) for h in r.heights]
    else:
        assert r.farkas is not None
        witness["farkas"] = [[list(s), x, q(y)] for s, x, y in r.farkas]
    verdict = "verified" if r.regular else "refuted"
    numbers = {"n": A.n, "d": A.d, "n_simplices": len(tri), "regular": r.regular, "guarantee": r.guarantee}
    return make_certificate(CLAIM, verdict, config_from(A), witness, numbers)


# ---------------------------------------------------------------------- the checker
def _dependence(P: Sequence[Point], s: Sequence[int], x: int) -> dict[int, Fraction]:
    """The primitive integer affine dependence of ``s ∪ {x}`` (Cramer's rule), positive on ``x``.

    The dependence is unique up to scale; the multipliers ``y`` of a certificate refer to this
    normalization (coprime integers), which does not depend on the coordinates' scale.
    """
    idx = [*s, x]
    rows = [[Fraction(1), *P[i]] for i in idx]
    c = [(-1) ** j * X.det(rows[:j] + rows[j + 1 :]) for j in range(len(idx))]
    require(c[-1] != 0, f"simplex {list(s)} is not full-dimensional")
    L = math.lcm(*(v.denominator for v in c))
    ints = [int(v * L) for v in c]
    g = math.gcd(*ints)
    sign = 1 if c[-1] > 0 else -1
    return {i: Fraction(sign * v // g) for i, v in zip(idx, ints, strict=True)}


def _index(v: Any, n: int, where: str) -> int:
    if isinstance(v, bool) or not isinstance(v, int):
        raise MalformedCertificate(f"{where}: a point index is an integer, got {v!r}")
    if not 0 <= v < n:
        raise MalformedCertificate(f"{where}: point index {v} is not in 0..{n - 1}")
    return v


def _simplex(v: Any, n: int, d: int, where: str) -> tuple[int, ...]:
    if not isinstance(v, list) or len(v) != d + 1:
        raise MalformedCertificate(
            f"{where}: a d-simplex is a list of d+1 = {d + 1} point indices, got {v!r}"
        )
    s = tuple(sorted(_index(i, n, where) for i in v))
    if len(set(s)) != len(s):
        raise MalformedCertificate(f"{where}: repeated vertex in {v!r}")
    return s


def _triangulation(w: dict[str, Any], n: int, d: int) -> list[tuple[int, ...]]:
    tri = w.get("triangulation")
    if not isinstance(tri, list) or not tri:
        raise MalformedCertificate("regularity: witness.triangulation must be a non-empty list of simplices")
    S = [_simplex(s, n, d, f"triangulation[{k}]") for k, s in enumerate(tri)]
    if len(set(S)) != len(S):
        raise MalformedCertificate("regularity: a simplex is listed twice in the triangulation")
    return S


def verify_regularity(cert: dict[str, Any]) -> Proved:
    """Check a ``regularity`` certificate (see the module docstring); returns a summary."""
    P = points_of(cert["configuration"])
    n, d = len(P), len(P[0])
    w = cert["witness"]
    if not isinstance(w, dict):
        raise MalformedCertificate("regularity: the witness is an object")
    kinds = {"heights", "farkas"} & set(w)
    extra = set(w) - {"triangulation", "heights", "farkas"}
    if len(kinds) != 1 or extra:
        raise MalformedCertificate(
            "regularity: the witness has 'triangulation' and exactly one of 'heights', 'farkas'"
            + (f" (unknown keys {sorted(extra)})" if extra else "")
        )
    S = _triangulation(w, n, d)
    for s in S:
        require(X.orient(P, s) != 0, f"simplex {list(s)} is not full-dimensional")
    if "heights" in w:
        hs = w["heights"]
        if not isinstance(hs, list) or len(hs) != n:
            raise MalformedCertificate(f"regularity: heights must be a list of {n} rationals")
        h = [X.parse_rational(v, f"heights[{i}]") for i, v in enumerate(hs)]
        for s in S:
            for x in range(n):
                if x in s:
                    continue
                lam = _dependence(P, s, x)
                val = sum((c * h[i] for i, c in lam.items()), Fraction(0))
                require(
                    val > 0,
                    f"point {x} is not strictly above the lifted simplex {list(s)}: the heights do not "
                    "induce this triangulation",
                )
        vol = sum((X.volume(P, s) for s in S), Fraction(0))
        hull = X.hull_volume(P)
        require(vol == hull, f"the simplices cover volume {vol} of conv(A)'s {hull}: not all lower facets")
        return Proved(
            "verified", f"regular triangulation: {len(S)} simplices are the lower facets of the given heights"
        )
    rows = w["farkas"]
    if not isinstance(rows, list) or not rows:
        raise MalformedCertificate("regularity: farkas must be a non-empty list of [simplex, point, y]")
    Sset = set(S)
    total = [Fraction(0)] * n
    seen: set[tuple[tuple[int, ...], int]] = set()
    for k, r in enumerate(rows):
        if not isinstance(r, list) or len(r) != 3:
            raise MalformedCertificate(f"farkas[{k}]: a row is [simplex, point, y], got {r!r}")
        s = _simplex(r[0], n, d, f"farkas[{k}]")
        x = _index(r[1], n, f"farkas[{k}]")
        y = X.parse_rational(r[2], f"farkas[{k}]")
        require(s in Sset, f"farkas[{k}]: {list(s)} is not a simplex of the triangulation")
        require(x not in s, f"farkas[{k}]: point {x} is a vertex of {list(s)}")
        require(y > 0, f"farkas[{k}]: the multiplier {y} is not positive")
        require((s, x) not in seen, f"farkas[{k}]: the pair ({list(s)}, {x}) is repeated")
        seen.add((s, x))
        for i, c in _dependence(P, s, x).items():
            total[i] += y * c
    nonzero = [i for i, v in enumerate(total) if v != 0]
    require(not nonzero, f"the combination of folding inequalities is not zero (at points {nonzero[:5]})")
    ok, why = X.is_triangulation(P, S)
    require(ok, f"not a triangulation: {why}")
    return Proved("refuted", f"non-regular triangulation: {len(rows)} folding inequalities combine to 0 > 0")


verifies(CLAIM)(verify_regularity)
