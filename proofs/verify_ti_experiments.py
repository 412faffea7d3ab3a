"""Verifier functions for the computational claims of Tajima-Imai §4 (TI-tables,
TI-integral-weights, TI-figures), on the independent exact path.

Only :mod:`proofs.exact`, :mod:`proofs.certificate` and the helpers of
:mod:`proofs.verify_ti` are used.  Registered when :mod:`proofs.verifier` loads its modules.
"""

from __future__ import annotations

import itertools
from fractions import Fraction
from typing import Any

from proofs import exact as X  # noqa: N812 (the checker module, as in verify_search)
from proofs.certificate import simplex_key, vector_from
from proofs.verifier import Proved, proved, require, verifies
from proofs.verify_ti import _in_polytope, _neg, check_le, instances, p2_keyed

# ====================================================================== TI-tables
TABLES_RECOUNT = {2: 30, 3: 20}
"""The verifier re-counts empty simplices for n up to these sizes (pure Python)."""


def _empty_count(P: list[X.Point]) -> int | None:
    """Number of empty d-simplices, or None when some d+1 points are dependent (the
    configuration is not in general position)."""
    o = X.orienter(P)
    S = list(itertools.combinations(range(len(P)), len(P[0]) + 1))
    if any(o(s) == 0 for s in S):
        return None
    return sum(1 for s in S if not any(X.in_closed_simplex_o(o, p, s) for p in range(len(P)) if p not in s))


@verifies("TI-tables", proves="holds-on-instances")
def verify_tables(cert: dict[str, Any]) -> str:
    """Per instance: ``n``, ``d``, general position, ``rows`` (= C(n, d)), ``columns``
    (empty d-simplices).  General position is checked on every instance
    (:func:`proofs.exact.general_position`, in integers); the columns are re-counted for the
    small instances (:data:`TABLES_RECOUNT`, first instance of each size) -- counting the
    empty simplices of the larger ones needs the vectorized code the verifier does not use."""
    from math import comb

    checked, sizes = [], set()
    for i, (P, w) in enumerate(instances(cert)):
        n, d = len(P), len(P[0])
        require(
            n == w["n"] and d == w["d"],
            f"instance {i}: {n} points in R^{d}, the certificate says {w['n']} in R^{w['d']}",
        )
        require(
            w["rows"] == comb(n, d),
            f"instance {i}: Formulation 2 has C({n},{d}) = {comb(n, d)} rows in general position, the certificate says {w['rows']}",
        )
        # the C(n, d) rows need general position: checked on every instance (in integers)
        require(X.general_position(P), f"instance {i}: the points are not in general position")
        if n <= TABLES_RECOUNT.get(d, 0) and (n, d) not in sizes:
            sizes.add((n, d))
            c = _empty_count(P)
            require(c is not None, f"instance {i}: the points are not in general position")
            require(
                c == w["columns"], f"instance {i}: {c} empty d-simplices, the certificate says {w['columns']}"
            )
            checked.append(f"{d}D n={n}: {c}")
    return f"rows = C(n, d) on all {len(instances(cert))} instances; columns re-counted for " + ", ".join(
        checked
    )


# ====================================================================== TI §4 experiments
def empty_dsimplices(P: list[X.Point], o: Any) -> list[X.Simp]:
    """The empty d-simplices (lexicographic), with a cached orienter."""
    n = len(P)
    return [
        s
        for s in itertools.combinations(range(n), len(P[0]) + 1)
        if o(s) != 0 and not any(X.in_closed_simplex_o(o, p, s) for p in range(n) if p not in s)
    ]


def check_fine_triangulation(P: list[X.Point], T: list[X.Simp], o: Any, chi: Any) -> str | None:
    """Why ``T`` is not a spanning triangulation of ``P`` (None if it is): d-simplices,
    all empty, pairwise proper (circuit criterion; pairs with disjoint bounding boxes are
    disjoint), volumes summing to the hull's."""
    d, n = len(P[0]), len(P)
    for s in T:
        if len(s) != d + 1 or o(s) == 0:
            return f"{list(s)} is not a d-simplex"
        if any(X.in_closed_simplex_o(o, p, s) for p in range(n) if p not in s):
            return f"{list(s)} is not empty"
    box = {s: [(min(P[i][c] for i in s), max(P[i][c] for i in s)) for c in range(d)] for s in T}
    for s, t in itertools.combinations(T, 2):
        if any(box[s][c][1] < box[t][c][0] or box[t][c][1] < box[s][c][0] for c in range(d)):
            continue
        if X.improper_gp(P, chi, s, t):
            return f"{list(s)} and {list(t)} intersect improperly"
    vol = sum((X.volume(P, s) for s in T), Fraction(0))
    if vol != X.hull_volume(P):
        return f"volumes add up to {vol}, the hull has {X.hull_volume(P)}"
    return None


@verifies("TI-integral-weights")
def verify_integral_weights(cert: dict[str, Any]) -> Proved:
    """Per instance: ``kind`` "weight" {lp_integral, guarantee, triangulation} or
    "cardinality" {value, x, y}.  Weight: the LP's integral optimum is a spanning
    triangulation (re-checked; its optimality for the irrational weights is the
    certificate of :mod:`formulations.certify`, which this verifier does not redo).
    Cardinality: x is in fine P2 with ``sum x = value``, the multipliers prove
    ``sum x >= value`` on fine P2, and ``value`` is not an integer, so no triangulation
    attains the LP minimum."""
    checked, card, refuting = 0, "", ""
    for i, (P, w) in enumerate(instances(cert)):
        o, chi = X.orienter(P), X.LazyChirotope(P)
        if w["kind"] == "weight-fractional":
            refuting = "; REFUTED (as a universal statement): " + _fractional_weight(P, w, i)
            continue
        if w["kind"] == "weight":
            require(
                bool(w["lp_integral"]) and w["triangulation"],
                f"instance {i}: the weight LP optimum is not integral",
            )
            T = [simplex_key(s, "triangulation") for s in w["triangulation"]]
            bad = check_fine_triangulation(P, T, o, chi)
            require(bad is None, f"instance {i}: the LP optimum is not a spanning triangulation: {bad}")
            checked += 1
            continue
        S = empty_dsimplices(P, o)
        rows = p2_keyed(P, S)
        x = vector_from(w["x"], "x")
        value = X.parse_rational(w["value"], "value")
        c = {s: Fraction(1) for s in S}
        bad = _in_polytope(rows, x, S)
        require(bad is None, f"instance {i}: the cardinality optimum violates {bad}")
        require(sum(x.values(), Fraction(0)) == value, f"instance {i}: the point does not have sum {value}")
        check_le(rows, _neg(c), -value, w["y"], f"instance {i}, cardinality")
        require(value.denominator != 1, f"instance {i}: the cardinality LP minimum {value} is an integer")
        card = f"; cardinality LP minimum {value} (fractional, n={len(P)}, d={len(P[0])})"
    summary = f"{checked} weight LP optima are spanning triangulations" + card + refuting
    # only a checked fractional unique optimum settles the claim (the integral weight LPs
    # are not re-proved optimal here): without one the witness proves nothing
    require(bool(refuting), "the witness holds no fractional min-weight LP optimum: it proves no verdict")
    return proved("refuted", summary)


def _fractional_weight(P: list[X.Point], w: dict[str, Any], i: int) -> str:
    """A unique fractional optimum of the min-weight LP over fine P2, proved exactly.

    The weight of column ``j`` is ``c_j = sum_f w_f sqrt(q_f)`` over its facets ``f``
    (``q_f`` the squared (d-1)-volume, ``w_f = 1`` on the hull boundary, 1/2 inside).  The
    dual ``y_e = sum_f Y[e][f] sqrt(q_f)`` gives reduced costs ``r_j = c_j - a_j.y``, a sum
    of square roots with rational coefficients: zero coefficientwise on a set Z, and of a
    rigorous sign (``math.isqrt`` intervals) elsewhere, positive where ``x_j = 0`` and
    negative where ``x_j = 1``.  Then ``c.x - c.x* = sum_j r_j (x_j - x*_j) >= 0`` on P2
    (``0 <= x <= 1`` there), with equality only for points supported on Z agreeing with
    ``x*`` elsewhere; Z's columns are independent (rank mod a prime), so ``x*`` is the
    unique optimum.  It is fractional, hence no triangulation is optimal."""
    d = len(P[0])
    S = empty_dsimplices(P, X.orienter(P))
    rows = p2_keyed(P, S)
    x = vector_from(w["x"], "x")
    bad = _in_polytope(rows, x, S)
    require(bad is None, f"instance {i}: the LP optimum violates {bad}")
    require(
        any(v.denominator != 1 for v in x.values()) and all(v <= 1 for v in x.values()),
        f"instance {i}: the optimum is not a fractional point of [0, 1]",
    )
    q: dict[X.Simp, Fraction] = {}

    def sq(f: X.Simp) -> Fraction:
        if f not in q:
            q[f] = X.squared_volume(P, f)
        return q[f]

    for f, r in w["radicands"]:
        require(
            sq(simplex_key(f, "radicands")) == X.parse_rational(r, "radicand"),
            f"instance {i}: the squared area of {f} is {sq(simplex_key(f, 'radicands'))}",
        )
    Y: dict[str, dict[X.Simp, Fraction]] = {}
    for key, entries in w["y"].items():
        require(key in rows, f"instance {i}: dual on {key!r}, which is not a row")
        Y[key] = {simplex_key(f, "y"): X.parse_rational(v, "y") for f, v in entries}
    col_rows: dict[X.Simp, list[tuple[Fraction, dict[X.Simp, Fraction]]]] = {s: [] for s in S}
    for key, yk in Y.items():
        for s, a in rows[key][0].items():
            col_rows[s].append((a, yk))
    zero: list[X.Simp] = []
    side: dict[X.Simp, Fraction] = {}
    for s in S:
        rho: dict[X.Simp, Fraction] = {}
        for v in range(d + 1):
            f = s[:v] + s[v + 1 :]
            if f not in side:
                side[f] = Fraction(1) if X.boundary_side(P, f) != 0 else Fraction(1, 2)
            rho[f] = rho.get(f, Fraction(0)) + side[f]
        for a, yk in col_rows[s]:
            for f, yv in yk.items():
                rho[f] = rho.get(f, Fraction(0)) - a * yv
        rho = {f: c for f, c in rho.items() if c}
        xv = x.get(s, Fraction(0))
        if not rho:
            zero.append(s)
            continue
        sign = _sqrt_sum_sign(rho, sq)
        require(sign != 0, f"instance {i}: the reduced cost of {list(s)} is not decided at 1024 bits")
        require(
            (sign > 0 and xv == 0) or (sign < 0 and xv == 1),
            f"instance {i}: the reduced cost of {list(s)} has the wrong sign for x = {xv}",
        )
    keys = list(rows)
    mat = [[int(rows[k][0].get(s, 0)) for s in zero] for k in keys]
    require(all(c.denominator == 1 for k in keys for c in rows[k][0].values()), "non-integer cocircuit row")
    require(
        X.rank_mod_p(mat) == len(zero),
        f"instance {i}: the {len(zero)} zero-reduced-cost columns are dependent",
    )
    frac = sum(1 for v in x.values() if v.denominator != 1)
    return f"min-weight LP has a unique fractional optimum ({frac} fractional coordinates, n={len(P)}, d={d})"


def _sqrt_sum_sign(coeffs: dict[X.Simp, Fraction], sq: Any) -> int:
    """The sign of ``sum_f coeffs[f] sqrt(sq(f))`` by rigorous intervals (0: undecided)."""
    for bits in (64, 256, 1024):
        lo = hi = Fraction(0)
        for f, c in coeffs.items():
            a, b = X.sqrt_bounds(sq(f), bits)
            lo += c * (a if c > 0 else b)
            hi += c * (b if c > 0 else a)
        if lo > 0:
            return 1
        if hi < 0:
            return -1
    return 0


def _circumcenter(P: list[X.Point], s: X.Simp) -> tuple[Fraction, ...]:
    a = P[s[0]]
    rows: list[list[Fraction]] = [
        [2 * (P[v][c] - a[c]) for c in range(len(a))]
        + [sum((P[v][c] ** 2 - a[c] ** 2 for c in range(len(a))), Fraction(0))]
        for v in s[1:]
    ]
    m, piv = X.rref(rows)
    require(len(piv) == len(a) and len(a) not in piv, f"{list(s)} has no circumsphere")
    return tuple(m[k][len(a)] for k in range(len(a)))


def is_delaunay(P: list[X.Point], T: list[X.Simp]) -> bool:
    """No point strictly inside the circumsphere of a simplex of ``T``."""
    for s in T:
        cen = _circumcenter(P, s)
        r2 = sum((P[s[0]][c] - cen[c]) ** 2 for c in range(len(cen)))
        if any(
            sum((P[p][c] - cen[c]) ** 2 for c in range(len(cen))) < r2 for p in range(len(P)) if p not in s
        ):
            return False
    return True


@verifies("TI-figures")
def verify_figures(cert: dict[str, Any]) -> Proved:
    """Per instance: ``triangulations`` {D, W, C, AR} and ``counts``.  Checks the four are
    spanning triangulations, D is Delaunay (empty circumspheres), the counts, and that D
    has more tetrahedra than C (and C no more than the others).  Weights and aspect ratios
    are irrational; their exact comparisons are the main code's and are not redone."""
    more = 0
    k = 0
    for i, (P, w) in enumerate(instances(cert)):
        o, chi = X.orienter(P), X.LazyChirotope(P)
        T = {key: [simplex_key(s, key) for s in v] for key, v in w["triangulations"].items()}
        require(set(T) == {"D", "W", "C", "AR"}, f"instance {i}: need the triangulations D, W, C, AR")
        for key, tri in T.items():
            bad = check_fine_triangulation(P, tri, o, chi)
            require(bad is None, f"instance {i}: {key} is not a spanning triangulation: {bad}")
            require(
                len(tri) == w["counts"][key],
                f"instance {i}: {key} has {len(tri)} simplices, the certificate says {w['counts'][key]}",
            )
        require(is_delaunay(P, T["D"]), f"instance {i}: D is not the Delaunay triangulation")
        require(
            all(len(T["C"]) <= len(t) for t in T.values()), f"instance {i}: C is not the smallest of the four"
        )
        more += len(T["D"]) > len(T["C"])
        k += 1
    verdict = "holds-on-instances" if more == k else "refuted"
    return proved(
        verdict,
        f"{k} point sets: D, W, C, AR are spanning triangulations, D is Delaunay, |D| > |C| on {more}",
    )
