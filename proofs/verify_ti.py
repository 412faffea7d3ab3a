"""Verifier functions for the Tajima-Imai claims (independent exact code path).

Only :mod:`proofs.exact` and :mod:`proofs.certificate` are used here.
"""

from __future__ import annotations

import itertools
from fractions import Fraction
from typing import Any

from geometry.errors import MalformedCertificate
from proofs import exact as X  # noqa: N812 (the checker module, as in verify_search)
from proofs.certificate import points_of, simplex_key, vector_from
from proofs.strict import integer, label_text
from proofs.verifier import Proved, note, note_all, proved, require, verifies


def check_odd_cycle_cut(P: list[X.Point], support: list[X.Simp], rhs: Fraction) -> None:
    """The support is an odd cycle of pairwise consecutive improperly intersecting
    d-simplices and ``rhs = (len - 1) / 2``: then the cut is valid for every triangulation
    (a triangulation is a stable set of the intersection graph)."""
    k = len(support)
    require(k % 2 == 1 and k >= 3, f"odd-cycle cut support has even length {k}")
    require(len(set(support)) == k, "odd-cycle cut support repeats a simplex")
    require(rhs == Fraction(k - 1, 2), f"odd-cycle cut of length {k} must have rhs {(k - 1) // 2}, got {rhs}")
    for a, b in zip(support, support[1:] + support[:1], strict=True):
        require(
            not X.properly_intersect(P, a, b),
            f"{list(a)} and {list(b)} do not intersect improperly: not a cycle of the intersection graph",
        )


def convex_polygon_cut_rhs(P: list[X.Point], V: list[int]) -> int:
    """``M`` of TI Definition 1 for ``V`` with ``A ∩ conv(V) = V`` (plane): the number of
    triangles of a spanning triangulation of V, ``2|V| - 2 - b`` with b the points of V on
    the boundary of conv(V); checks the hypothesis ``A ∩ conv(V) = V``."""
    sub = [P[i] for i in V]
    tris = [t for t in X.d_simplices(sub)]
    require(bool(tris), "V is lower-dimensional")
    # A ∩ conv(V) = V: no other point of A in a triangle of V
    for p in range(len(P)):
        if p in V:
            continue
        inside = any(X.in_closed_simplex([*sub, P[p]], len(sub), t) for t in tris)
        require(not inside, f"point {p} lies in conv(V): V violates A ∩ conv(V) = V")
    b = sum(
        1
        for i in range(len(sub))
        if any(X.boundary_side(sub, tuple(sorted((i, j)))) != 0 for j in range(len(sub)) if j != i)
    )
    return 2 * len(sub) - 2 - b


def p2_vertices(P: list[X.Point], S: list[X.Simp]) -> list[tuple[Fraction, ...]]:
    """Every vertex of P2 (general position) by :func:`proofs.verify_lp.vertices_dd`.

    The start simplex ``{x >= 0, sum x <= s}`` needs ``sum x <= s`` implied: the volume
    equation ``sum vol(t) x_t = vol(conv A)`` is checked to lie in the span of the
    cocircuit equations (equal ranks), so with ``x >= 0``, ``sum x <= vol(conv A) / min vol``.
    """
    from proofs.verify_lp import vertices_dd

    rows = [r for r in X.p2_rows(P, S) if r[1] == "=="]
    vol = [X.volume(P, s) for s in S]
    hull = X.hull_volume(P)
    eq = [[r[0].get(s, Fraction(0)) for s in S] + [r[2]] for r in rows]
    require(X.rank(eq) == X.rank([*eq, [*vol, hull]]), "the volume equation is not implied by P2's equations")
    ineqs: list[tuple[tuple[Fraction, ...], Fraction]] = []
    for coeffs, _, b in rows:
        a = tuple(coeffs.get(s, Fraction(0)) for s in S)
        ineqs += [(a, b), (tuple(-c for c in a), -b)]
    return vertices_dd(ineqs, len(S), hull / min(vol))


def pentagon_center_order_type(P: list[X.Point]) -> tuple[list[X.Simp], list[X.Simp]]:
    """Check that ``P`` has the order type of TI §2.5's pentagon + center: six planar points
    in general position, five of them in convex position and the sixth inside the inner
    pentagon of the diagonals (in no ear ``v_i v_{i+1} v_{i+2}``).  Returns the ears and the
    triangles of the center with a diagonal (sorted labels)."""
    require(len(P) == 6 and len(P[0]) == 2, "TI §2.5's instance is six points in the plane")
    require(X.general_position(P), "the pentagon + center is in general position")
    hull = X.plane_hull(P)
    require(len(hull) == 5, f"the pentagon + center has 5 hull vertices, these points have {len(hull)}")
    (c,) = (i for i in range(6) if i not in hull)
    ears = [tuple(sorted(hull[(k + j) % 5] for j in range(3))) for k in range(5)]
    require(
        not any(X.in_closed_simplex(P, c, e) for e in ears),
        "the center is not inside the inner pentagon of the diagonals (another order type)",
    )
    center_tris = [tuple(sorted((c, hull[k], hull[(k + 2) % 5]))) for k in range(5)]
    return ears, center_tris


@verifies("TI-pentagon", proves="verified")
def verify_pentagon(cert: dict[str, Any]) -> str:
    """Witness: ``n_triangles``, ``n_triangulations``, ``n_fine_triangulations``,
    ``half_point`` (sparse vector), ``odd_cycle_cut`` {support, rhs},
    ``convex_polygon_cut`` {V, rhs}.  Everything is recomputed."""
    P = points_of(cert["configuration"])
    w = cert["witness"]
    ears, center_tris = pentagon_center_order_type(P)
    S = X.d_simplices(P)
    require(
        len(S) == w["n_triangles"],
        f"the configuration has {len(S)} triangles, the certificate says {w['n_triangles']}",
    )
    T = X.all_triangulations(P, S)
    require(
        len(T) == w["n_triangulations"],
        f"{len(T)} triangulations, the certificate says {w['n_triangulations']}",
    )
    E = [s for s in S if X.is_empty(P, s)]
    TF = X.all_triangulations(P, E)
    require(
        len(TF) == w["n_fine_triangulations"],
        f"{len(TF)} fine triangulations, the certificate says {w['n_fine_triangulations']}",
    )
    # the half point of TI §2.5 is computed: 1/2 on the five ears and on the five triangles
    # of the center with a diagonal
    x = dict.fromkeys([*ears, *center_tris], Fraction(1, 2))
    require(
        vector_from(w["half_point"], "half_point", len(P), 3) == x,
        "half_point is not the half point of TI §2.5 (1/2 on the ears and on center + diagonal)",
    )
    rows = X.p2_rows(P, S)
    bad = [r for r in rows if not X.satisfied(r, x)]
    require(not bad, f"the half point violates {len(bad)} rows of Formulation 2")
    vertex = X.is_vertex(rows, x, S)  # the rank of the tight rows
    require(vertex, "the half point is not a vertex of P2 (the tight rows have rank < 20)")
    require(w["is_vertex"] is True, f"the half point is a vertex, the certificate says {w['is_vertex']}")
    note_all("", {"triangles": len(S), "triangulations": len(T), "fine_triangulations": len(TF)})
    note_all("", {"half_point_in_p2": True, "half_point_is_vertex": vertex})
    verts = p2_vertices(P, S)
    note_all(
        "",
        {
            "p2_vertices": len(verts),
            "p2_integral_vertices": sum(all(c.denominator == 1 for c in v) for v in verts),
        },
    )
    cut = w["odd_cycle_cut"]
    support = [simplex_key(s, "odd_cycle_cut.support", len(P), 3) for s in cut["support"]]
    rhs = X.parse_rational(cut["rhs"], "odd_cycle_cut.rhs")
    check_odd_cycle_cut(P, support, rhs)
    lhs = sum((x.get(s, Fraction(0)) for s in support), Fraction(0))
    require(lhs > rhs, f"the odd-cycle cut is not violated: {lhs} <= {rhs}")
    cp = w["convex_polygon_cut"]
    V = list(simplex_key(cp["V"], "convex_polygon_cut.V", len(P)))
    require(list(range(len(P))) == V, "TI §2.5's convex polygon cut is the one of V = all six points")
    M = convex_polygon_cut_rhs(P, V)
    require(
        X.parse_rational(cp["rhs"], "convex_polygon_cut.rhs") == M, f"convex polygon cut rhs should be {M}"
    )
    lhs2 = sum((v for s, v in x.items() if set(s) <= set(V)), Fraction(0))
    require(lhs2 <= M, f"the convex polygon cut is violated: {lhs2} > {M}")
    note_all(
        "", {"odd_cycle_lhs": lhs, "odd_cycle_rhs": rhs, "convex_polygon_lhs": lhs2, "convex_polygon_M": M}
    )
    return (
        f"{len(S)} triangles, {len(T)} triangulations ({len(TF)} fine); half point in P2"
        f"{' and a vertex' if vertex else ''}; odd-cycle cut {lhs} > {rhs}; convex polygon cut {lhs2} <= {M}"
    )


# ====================================================================== shared helpers
Rows = dict[str, X.Row]


def _sstr(s: tuple[int, ...]) -> str:
    return ",".join(str(i) for i in s)


def _parse_simplex(text: str, where: str) -> X.Simp:
    return label_text(text, None, where)


def instances(cert: dict[str, Any]) -> list[tuple[list[X.Point], dict[str, Any]]]:
    """``(points, per-instance witness)`` pairs of a multi-instance certificate (digests
    checked)."""
    confs = cert.get("configurations")
    if confs is None and "configuration" in cert:
        confs = [cert["configuration"]]
    ws = cert["witness"].get("instances") if isinstance(cert.get("witness"), dict) else None
    if not isinstance(confs, list) or not isinstance(ws, list) or len(confs) != len(ws) or not ws:
        raise MalformedCertificate(
            "the certificate needs one witness per configuration ('witness.instances')"
        )
    return [(points_of(c), w) for c, w in zip(confs, ws, strict=True)]


def p2_keyed(P: list[X.Point], S: list[X.Simp]) -> Rows:
    """Formulation 2 over the d-simplices ``S`` keyed ``"co:e"`` (and ``"vol"`` off general
    position), canonically signed: boundary rows with right-hand side +1, interior rows
    with coefficient +1 on their first simplex.  A boundary (d-1)-simplex with another
    point on its hyperplane gives no row (its equation is not valid); ``x >= 0`` is
    implicit.  In general position this is exactly :func:`proofs.exact.p2_rows`."""
    d, n = len(P[0]), len(P)
    pool = set(S)
    gp = X.general_position(P)
    rows: Rows = {}
    for e in itertools.combinations(range(n), d):
        if not X.independent(P, e):
            continue
        side = X.boundary_side(P, e)
        if side != 0 and any(X.orient(P, (*e, a)) == 0 for a in range(n) if a not in e):
            continue
        coeffs: dict[X.Simp, Fraction] = {}
        for a in range(n):
            o = X.orient(P, (*e, a)) if a not in e else 0
            s = tuple(sorted((*e, a)))
            if o != 0 and s in pool:
                coeffs[s] = Fraction(o)
        sign = side if side != 0 else (int(coeffs[min(coeffs)]) if coeffs else 1)
        if not coeffs and side == 0:
            continue
        rows["co:" + _sstr(e)] = ({s: sign * c for s, c in coeffs.items()}, "==", Fraction(abs(side)))
    if not gp:
        rows["vol"] = ({s: X.volume(P, s) for s in S}, "==", X.hull_volume(P))
    return rows


def improper_pairs(P: list[X.Point], S: list[X.Simp], chi: dict[X.Simp, int]) -> set[tuple[X.Simp, X.Simp]]:
    """Pairs ``s < t`` of ``S`` that intersect improperly (circuit criterion)."""
    return {(s, t) for s, t in itertools.combinations(S, 2) if X.improper_gp(P, chi, s, t)}


def p0_keyed(P: list[X.Point], S: list[X.Simp], pairs: set[tuple[X.Simp, X.Simp]]) -> Rows:
    """Formulation 0 keyed ``"pair:s|t"``, ``"up:s"``, ``"vol"`` (``x >= 0`` implicit)."""
    one = Fraction(1)
    rows: Rows = {f"pair:{_sstr(s)}|{_sstr(t)}": ({s: one, t: one}, "<=", one) for s, t in pairs}
    rows.update({"up:" + _sstr(s): ({s: one}, "<=", one) for s in S})
    rows["vol"] = ({s: X.volume(P, s) for s in S}, "==", X.hull_volume(P))
    return rows


def check_le(rows: Rows, c: dict[X.Simp, Fraction], bound: Fraction, mult: Any, where: str) -> None:
    """Farkas: ``y >= 0`` on inequalities, ``sum y_k a_k >= c`` coordinatewise and
    ``sum y_k b_k <= bound`` prove ``c.x <= bound`` on ``{x >= 0 : rows}``."""
    if not isinstance(mult, list):
        raise MalformedCertificate(f"{where}: multipliers must be a list of [key, value] pairs")
    combo: dict[X.Simp, Fraction] = {}
    rhs = Fraction(0)
    used: set[str] = set()
    for entry in mult:
        if not isinstance(entry, list) or len(entry) != 2 or not isinstance(entry[0], str):
            raise MalformedCertificate(f"{where}: bad multiplier entry {str(entry)[:60]}")
        key, y = entry[0], X.parse_rational(entry[1], where)
        if key in used:
            raise MalformedCertificate(f"{where}: two multipliers on the row {key[:60]!r}")
        used.add(key)
        require(key in rows, f"{where}: multiplier on {key!r}, which is not a row of the system")
        coeffs, sense, b = rows[key]
        require(sense == "==" or y >= 0, f"{where}: negative multiplier {y} on the inequality {key}")
        for s, a in coeffs.items():
            combo[s] = combo.get(s, Fraction(0)) + y * a
        rhs += y * b
    for s in set(c) | set(combo):
        require(
            combo.get(s, Fraction(0)) >= c.get(s, Fraction(0)),
            f"{where}: the combination is below the objective at {list(s)}",
        )
    require(rhs <= bound, f"{where}: the multipliers prove only {rhs}, not {bound}")


def _neg(c: dict[X.Simp, Fraction]) -> dict[X.Simp, Fraction]:
    return {s: -v for s, v in c.items()}


def _in_polytope(rows: Rows, x: dict[X.Simp, Fraction], S: list[X.Simp]) -> str | None:
    """The first violated row key (``x >= 0`` and support in S included), or None."""
    pool = set(S)
    for s, v in x.items():
        if s not in pool:
            return f"coordinate {list(s)} is not a variable"
        if v < 0:
            return f"x{list(s)} < 0"
    for key, row in rows.items():
        if not X.satisfied(row, x):
            return key
    return None


def _require_gp(P: list[X.Point], i: int) -> None:
    require(X.general_position(P), f"instance {i}: the points are not in general position")


# ====================================================================== TI-prop1
@verifies("TI-prop1", proves="holds-on-instances")
def verify_prop1(cert: dict[str, Any]) -> str:
    """Per instance: ``n_dsimplices``, ``n_pairs``, ``n_improper``.  Recomputes every pair
    with the circuit criterion (:func:`proofs.exact.improper_gp`) and with the face-pair
    test (:func:`proofs.exact.prop1_face_pair`) and requires them to agree."""
    out = []
    total_pairs = 0
    for i, (P, w) in enumerate(instances(cert)):
        _require_gp(P, i)
        S = X.d_simplices(P)
        chi = X.chirotope(P)
        require(
            len(S) == w["n_dsimplices"],
            f"instance {i}: {len(S)} d-simplices, the certificate says {w['n_dsimplices']}",
        )
        improper = 0
        pairs = 0
        for s, t in itertools.combinations(S, 2):
            pairs += 1
            a = X.improper_gp(P, chi, s, t)
            b = X.prop1_face_pair(P, s, t) is not None
            require(
                a == b,
                f"instance {i}: {list(s)}, {list(t)}: circuit criterion says {'improper' if a else 'proper'}, face pairs say {'improper' if b else 'proper'}",
            )
            improper += a
        note_all(f"instances.{i}", {"n": len(P), "d": len(P[0]), "pairs": pairs, "improper": improper})
        note(f"instances.{i}.disagreements", 0)
        total_pairs += pairs
        require(
            pairs == w["n_pairs"] and improper == w["n_improper"],
            f"instance {i}: {improper} improper of {pairs} pairs, the certificate says {w['n_improper']} of {w['n_pairs']}",
        )
        out.append(f"d={len(P[0])}: {improper}/{pairs}")
    note_all("", {"pairs": total_pairs, "disagreements": 0})
    return "Prop. 1 face-pair test = circuit criterion on every pair (" + "; ".join(out) + ")"


# ====================================================================== TI-prop2
@verifies("TI-prop2", proves="holds-on-instances")
def verify_prop2(cert: dict[str, Any]) -> str:
    """Per instance: ``n_dsimplices``, ``n_p0_rows``, ``n_p1_rows``, ``face_pairs``
    ``[[s, t, F, G], ...]``.  Recomputes the improper pairs of d-simplices (Formulation 0)
    and of k- and (d-k)-simplices (Formulation 1); checks the max-lift condition for every
    Formulation 1 row and a Formulation 1 face pair inside every Formulation 0 row.  With
    the common bounds, lattice rows and volume row this proves ``P0 = P1``."""
    out = []
    tot0 = tot1 = 0
    for i, (P, w) in enumerate(instances(cert)):
        _require_gp(P, i)
        d, n = len(P[0]), len(P)
        S = X.d_simplices(P)
        chi = X.chirotope(P)
        require(
            len(S) == w["n_dsimplices"],
            f"instance {i}: {len(S)} d-simplices, the certificate says {w['n_dsimplices']}",
        )
        pairs0 = improper_pairs(P, S, chi)
        require(
            len(pairs0) == w["n_p0_rows"],
            f"instance {i}: Formulation 0 has {len(pairs0)} intersection rows, the certificate says {w['n_p0_rows']}",
        )
        rows1: set[frozenset[X.Simp]] = set()
        for k in range(d // 2 + 1):
            for a in itertools.combinations(range(n), k + 1):
                for b in itertools.combinations(range(n), d - k + 1):
                    if (k == d - k and a >= b) or not X.improper_gp(P, chi, a, b):
                        continue
                    rows1.add(frozenset((a, b)))
        require(
            len(rows1) == w["n_p1_rows"],
            f"instance {i}: Formulation 1 has {len(rows1)} intersection rows, the certificate says {w['n_p1_rows']}",
        )
        # P0 ⊆ P1: the max-lift satisfies every intersection row of Formulation 1
        for row in rows1:
            a, b = tuple(row)
            for s in (s for s in S if set(a) <= set(s)):
                for t in (t for t in S if set(b) <= set(t)):
                    require(
                        s != t and (min(s, t), max(s, t)) in pairs0,
                        f"instance {i}: max-lift fails for the Formulation 1 row {list(a)}, {list(b)}: {list(s)}, {list(t)} is no row of Formulation 0",
                    )
        # P1 ⊆ P0: a Formulation 1 face pair inside each Formulation 0 row
        seen: set[tuple[X.Simp, X.Simp]] = set()
        for fp in w["face_pairs"]:
            s, t, F, G = (simplex_key(v, "face_pairs") for v in fp)
            require(
                (s, t) in pairs0,
                f"instance {i}: {list(s)}, {list(t)} is not an intersection row of Formulation 0",
            )
            require(
                set(F) <= set(s) and set(G) <= set(t) and len(F) + len(G) == d + 2,
                f"instance {i}: {list(F)}, {list(G)} is not a face pair of {list(s)}, {list(t)} with dimensions summing to {d}",
            )
            require(
                frozenset((F, G)) in rows1,
                f"instance {i}: faces {list(F)}, {list(G)} do not intersect improperly",
            )
            seen.add((s, t))
        require(seen == pairs0, f"instance {i}: {len(pairs0 - seen)} rows of Formulation 0 lack a face pair")
        note_all(
            f"instances.{i}",
            {
                "d": d,
                "n": n,
                "dsimplices": len(S),
                "p0_rows": len(pairs0),
                "p1_rows": len(rows1),
                "holds": True,
            },
        )
        tot0, tot1 = tot0 + len(pairs0), tot1 + len(rows1)
        out.append(f"n={n}, d={d}: {len(pairs0)} P0 rows, {len(rows1)} P1' rows")
    note_all("", {"p0_rows": tot0, "p1_rows": tot1})
    return "P0 = P1 (max-lift and Prop. 1 face pairs) on every instance: " + "; ".join(out)


# ====================================================================== TI-prop3
@verifies("TI-prop3", proves="holds-on-instances")
def verify_prop3(cert: dict[str, Any]) -> str:
    """Per instance: ``n_dsimplices``, ``n_p0_pairs``, ``p2_implies_p0`` {key: multipliers}
    (one per row of Formulation 0; ``vol:max``/``vol:min`` for the volume equation), and
    ``outside`` {point, violates} (a point of P0 violating a row of P2) or
    ``p0_implies_p2`` {``co:e:max``/``co:e:min``: multipliers on Formulation 0}."""
    out = []
    for i, (P, w) in enumerate(instances(cert)):
        _require_gp(P, i)
        d, n = len(P[0]), len(P)
        S = X.d_simplices(P)
        require(
            len(S) == w["n_dsimplices"],
            f"instance {i}: {len(S)} d-simplices, the certificate says {w['n_dsimplices']}",
        )
        pairs = improper_pairs(P, S, X.chirotope(P))
        require(
            len(pairs) == w["n_p0_pairs"],
            f"instance {i}: {len(pairs)} improper pairs, the certificate says {w['n_p0_pairs']}",
        )
        r2, r0 = p2_keyed(P, S), p0_keyed(P, S, pairs)
        der = w["p2_implies_p0"]
        for key, (coeffs, sense, b) in r0.items():
            if sense == "==":
                check_le(r2, coeffs, b, der.get(key + ":max"), f"instance {i}, {key}:max")
                check_le(r2, _neg(coeffs), -b, der.get(key + ":min"), f"instance {i}, {key}:min")
            else:
                check_le(r2, coeffs, b, der.get(key), f"instance {i}, {key}")
        if "outside" in w:
            x = vector_from(w["outside"]["point"], "outside.point")
            bad = _in_polytope(r0, x, S)
            require(bad is None, f"instance {i}: the point outside P2 violates {bad} of Formulation 0")
            key = w["outside"]["violates"]
            require(
                key in r2 and not X.satisfied(r2[key], x), f"instance {i}: the point satisfies {key!r} of P2"
            )
            out.append(f"n={n}, d={d}: P2 ⊊ P0 ({key} violated)")
        else:
            require(n < d + 3, f"instance {i}: n = {n} >= d+3 needs a point of P0 outside P2")
            inv = w["p0_implies_p2"]
            for key, (coeffs, _, b) in r2.items():
                check_le(r0, coeffs, b, inv.get(key + ":max"), f"instance {i}, {key}:max")
                check_le(r0, _neg(coeffs), -b, inv.get(key + ":min"), f"instance {i}, {key}:min")
            out.append(f"n={n}, d={d}: P2 = P0")
    return "P2 ⊆ P0 by Farkas multipliers on every instance: " + "; ".join(out)


# ====================================================================== TI-lemma1
@verifies("TI-lemma1", proves="holds-on-instances")
def verify_lemma1(cert: dict[str, Any]) -> str:
    """Per instance (d+3 points): ``n_triangulations``, ``T1``, ``T2``, ``third``."""
    out = []
    for i, (P, w) in enumerate(instances(cert)):
        _require_gp(P, i)
        d, n = len(P[0]), len(P)
        require(n == d + 3, f"instance {i}: {n} points in R^{d}, Lemma 1 is about d+3 = {d + 3}")
        T1 = {simplex_key(s, "T1", n, d + 1) for s in w["T1"]}
        T2 = {simplex_key(s, "T2", n, d + 1) for s in w["T2"]}
        for name, T in (("T1", T1), ("T2", T2)):
            ok, why = X.is_triangulation(P, sorted(T))
            require(ok, f"instance {i}: {name} is not a triangulation: {why}")
        require(not T1 & T2, f"instance {i}: T1 and T2 share {sorted(T1 & T2)}")
        u = simplex_key(w["third"], "third", n, d + 1)
        require(
            len(u) == d + 1 and all(0 <= v < n for v in u) and X.orient(P, u) != 0,
            f"instance {i}: {list(u)} is not a d-simplex",
        )
        require(u not in T1 | T2, f"instance {i}: {list(u)} belongs to T1 or T2")
        nt = len(X.all_triangulations_gp(P))
        require(
            nt == w["n_triangulations"],
            f"instance {i}: {nt} triangulations, the certificate says {w['n_triangulations']}",
        )
        note_all(f"instances.{i}", {"d": d, "n": n, "triangulations": nt, "sizes": [len(T1), len(T2)]})
        out.append(f"d={d}: {len(T1)}+{len(T2)} simplices, {nt} triangulations")
    return "two disjoint triangulations and a third simplex on every instance: " + "; ".join(out)


# ====================================================================== TI-conj1
def admissible_sets(P: list[X.Point], o: Any) -> set[frozenset[int]]:
    """Every ``V`` with ``|V| >= 3``, not collinear, and ``A ∩ conv(V) = V`` (plane);
    ``o`` is an :func:`proofs.exact.orienter` of ``P``."""
    n = len(P)
    tris = [t for t in itertools.combinations(range(n), 3) if o(t) != 0]
    holds = {t: frozenset(p for p in range(n) if p not in t and X.in_closed_simplex_o(o, p, t)) for t in tris}
    out: set[frozenset[int]] = set()
    for k in range(3, n + 1):
        for V in itertools.combinations(range(n), k):
            Vs = frozenset(V)
            own = [t for t in itertools.combinations(V, 3) if t in holds]
            if own and all(holds[t] <= Vs for t in own):
                out.add(Vs)
    return out


def polygon_M(o: Any, V: list[int]) -> int:
    """TI Def. 1's ``M = 2|V| - 2 - b`` for a planar ``V``, ``b`` = points of V on the
    boundary of conv(V): those ``i`` with some ``j`` such that V lies on one closed side
    of the line ``ij``."""

    def on_boundary(i: int) -> bool:
        for j in V:
            if j == i:
                continue
            signs = {o((i, j, k)) for k in V if k not in (i, j)} - {0}
            if len(signs) <= 1:
                return True
        return False

    return 2 * len(V) - 2 - sum(1 for i in V if on_boundary(i))


@verifies("TI-conj1")
def verify_conj1(cert: dict[str, Any]) -> Proved:
    """Per instance: ``fine``, ``n_variables``, ``sets`` [{V, M, value, x, y}] for every
    admissible V.  Recomputes the admissible sets and M(V); checks that x is in P2 with
    ``sum_{t ⊆ V} x_t = value`` and that the multipliers y prove ``sum <= value``; a
    holding certificate needs ``value <= M`` everywhere, a refuting one some x beyond M."""
    total = 0
    worst: Fraction | None = None
    for i, (P, w) in enumerate(instances(cert)):
        require(len(P[0]) == 2, f"instance {i}: convex polygon cuts are planar")
        S = X.d_simplices(P)
        if w["fine"]:
            S = [s for s in S if X.is_empty(P, s)]
        require(
            len(S) == w["n_variables"],
            f"instance {i}: {len(S)} variables, the certificate says {w['n_variables']}",
        )
        rows = p2_keyed(P, S)
        o = X.orienter(P)
        want = admissible_sets(P, o)
        got = {frozenset(simplex_key(e["V"], "V", len(P))) for e in w["sets"]}
        require(
            got == want and len(w["sets"]) == len(want) == w["n_sets"],
            f"instance {i}: {len(want)} admissible sets V, the certificate lists {len(w['sets'])} (missing {sorted(map(sorted, want - got))[:3]})",
        )
        for e in w["sets"]:
            V = list(simplex_key(e["V"], "V", len(P)))
            M = polygon_M(o, V)
            require(integer(e["M"], "M") == M, f"instance {i}, V={V}: M = {M}, the certificate says {e['M']}")
            c = {s: Fraction(1) for s in S if set(s) <= set(V)}
            value = X.parse_rational(e["value"], "value")
            x = vector_from(e["x"], "x")
            if c:
                bad = _in_polytope(rows, x, S)
                require(bad is None, f"instance {i}, V={V}: the optimal point violates {bad}")
                require(
                    sum((x.get(s, Fraction(0)) for s in c), Fraction(0)) == value,
                    f"instance {i}, V={V}: the point does not attain {value}",
                )
                check_le(rows, c, value, e["y"], f"instance {i}, V={V}")
            else:
                require(value == 0, f"instance {i}, V={V}: no variable lies in V, the value is 0")
            worst = value - M if worst is None or value - M > worst else worst
            total += 1
    if worst is not None and worst > 0:
        return proved(
            "refuted", f"Conj. 1 REFUTED: some convex polygon cut is exceeded by {worst} at a point of P2"
        )
    return proved(
        "holds-on-instances",
        f"{total} convex polygon cuts valid for P2 on every instance (exact maxima and duals; max - M <= {worst})",
    )


# ====================================================================== TI-affine
@verifies("TI-affine", proves="holds-on-instances")
def verify_affine(cert: dict[str, Any]) -> str:
    """Per instance: ``n_dsimplices``, ``n_triangulations``, ``rank_equations``,
    ``dim_aff``, ``basis`` (dim+1 triangulations).  Enumerates all triangulations
    (:func:`proofs.exact.all_triangulations_gp`), checks they satisfy the cocircuit
    equations, the rank of the equations, and that the basis is affinely independent of
    size ``#variables - rank + 1``: so the affine hull is the solution space."""
    out = []
    n_tri = 0
    for i, (P, w) in enumerate(instances(cert)):
        _require_gp(P, i)
        S = X.d_simplices(P)
        require(
            len(S) == w["n_dsimplices"],
            f"instance {i}: {len(S)} d-simplices, the certificate says {w['n_dsimplices']}",
        )
        rows = p2_keyed(P, S)
        mat = [[r[0].get(s, Fraction(0)) for s in S] for r in rows.values()]
        rk = X.rank(mat)
        require(
            rk == w["rank_equations"],
            f"instance {i}: the cocircuit equations have rank {rk}, the certificate says {w['rank_equations']}",
        )
        Ts = X.all_triangulations_gp(P, S)
        require(
            len(Ts) == w["n_triangulations"],
            f"instance {i}: {len(Ts)} triangulations, the certificate says {w['n_triangulations']}",
        )
        for T in Ts:
            x = {s: Fraction(1) for s in T}
            require(
                all(X.satisfied(r, x) for r in rows.values()),
                f"instance {i}: triangulation {sorted(T)} violates a cocircuit equation",
            )
        basis = [frozenset(simplex_key(s, "basis") for s in B) for B in w["basis"]]
        require(all(B in set(Ts) for B in basis), f"instance {i}: a basis element is not a triangulation")
        v0 = basis[0]
        diffs = [[Fraction(int(s in B) - int(s in v0)) for s in S] for B in basis[1:]]
        dim = X.rank(diffs) if diffs else 0
        require(
            dim == len(basis) - 1 == len(S) - rk == w["dim_aff"],
            f"instance {i}: affine basis of dimension {dim}, equations leave {len(S) - rk}, the certificate says {w['dim_aff']}",
        )
        note_all(
            f"instances.{i}",
            {
                "n": len(P),
                "d": len(P[0]),
                "variables": len(S),
                "triangulations": len(Ts),
                "rank": rk,
                "dim_aff": dim,
                "codim_matches": True,
                "all_satisfy": True,
            },
        )
        n_tri += len(Ts)
        out.append(f"n={len(P)}, d={len(P[0])}: {len(Ts)} triangulations, dim {dim} = {len(S)} - {rk}")
    note("triangulations", n_tri)
    return "cocircuit equations = affine hull of the triangulations: " + "; ".join(out)


# ====================================================================== TI-chambers
def _orient_pt(a: X.Point, b: X.Point, c: tuple[Fraction, ...]) -> int:
    v = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    return (v > 0) - (v < 0)


def chamber_count(P: list[X.Point]) -> int:
    """Bounded faces of the arrangement of all segments (general position), by Euler's
    formula ``F = E - V + 1``: vertices are the points and the distinct crossings, each
    segment is cut into one more piece than the crossings on it."""
    segs = list(itertools.combinations(range(len(P)), 2))
    on: dict[tuple[int, int], set[tuple[Fraction, Fraction]]] = {e: set() for e in segs}
    crossings: set[tuple[Fraction, Fraction]] = set()
    for e, f in itertools.combinations(segs, 2):
        if set(e) & set(f):
            continue
        a, b, c, d = P[e[0]], P[e[1]], P[f[0]], P[f[1]]
        if _orient_pt(a, b, c) * _orient_pt(a, b, d) < 0 and _orient_pt(c, d, a) * _orient_pt(c, d, b) < 0:
            den = (b[0] - a[0]) * (d[1] - c[1]) - (b[1] - a[1]) * (d[0] - c[0])
            s = ((c[0] - a[0]) * (d[1] - c[1]) - (c[1] - a[1]) * (d[0] - c[0])) / den
            pt = (a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1]))
            crossings.add(pt)
            on[e].add(pt)
            on[f].add(pt)
    V = len(P) + len(crossings)
    E = sum(1 + len(v) for v in on.values())
    return E - V + 1


@verifies("TI-chambers", proves="holds-on-instances")
def verify_chambers(cert: dict[str, Any]) -> str:
    """Per instance (plane, general position): ``n_chambers``, ``chambers`` (one interior
    point each), ``chamber_from_cocircuits`` (per chamber: multipliers on the cocircuit
    rows), ``cocircuit_from_chambers`` (per cocircuit row: multipliers on the chambers).
    Checks every point lies on no segment and inside conv(A), the chamber rows are
    distinct and as many as the faces of the segment arrangement (Euler), and both
    families of exact linear combinations: the two equation systems have the same
    solutions, so with ``x >= 0`` the same polytope."""
    out = []
    for i, (P, w) in enumerate(instances(cert)):
        _require_gp(P, i)
        require(len(P[0]) == 2, f"instance {i}: the chamber form is planar")
        S = X.d_simplices(P)
        co = p2_keyed(P, S)
        segs = list(itertools.combinations(range(len(P)), 2))
        ch_rows: list[X.Row] = []
        for k, pt in enumerate(w["chambers"]):
            p = tuple(X.parse_rational(v, f"chamber {k}") for v in pt)
            for a, b in segs:
                A_, B_ = P[a], P[b]
                between = min(A_[0], B_[0]) <= p[0] <= max(A_[0], B_[0]) and min(A_[1], B_[1]) <= p[1] <= max(
                    A_[1], B_[1]
                )
                require(
                    not (_orient_pt(A_, B_, p) == 0 and between),
                    f"instance {i}: chamber point {k} lies on the segment {a}{b}",
                )
            inside = {
                t
                for t in S
                if len(
                    {
                        _orient_pt(P[t[0]], P[t[1]], p),
                        _orient_pt(P[t[1]], P[t[2]], p),
                        _orient_pt(P[t[2]], P[t[0]], p),
                    }
                )
                == 1
            }
            require(bool(inside), f"instance {i}: chamber point {k} is outside conv(A)")
            ch_rows.append(({t: Fraction(1) for t in inside}, "==", Fraction(1)))
        distinct = {frozenset(r[0]) for r in ch_rows}
        F = chamber_count(P)
        require(
            len(distinct) == len(ch_rows) == F == w["n_chambers"],
            f"instance {i}: {len(distinct)} distinct chamber rows, the arrangement has {F} chambers, the certificate says {w['n_chambers']}",
        )
        for k, mult in enumerate(w["chamber_from_cocircuits"]):
            _combination_equals(co, mult, ch_rows[k], f"instance {i}, chamber {k}")
        require(
            set(w["cocircuit_from_chambers"]) == set(co),
            f"instance {i}: the cocircuit rows are {len(co)}, the certificate gives {len(w['cocircuit_from_chambers'])}",
        )
        chk = {str(k): r for k, r in enumerate(ch_rows)}
        for key, mult in w["cocircuit_from_chambers"].items():
            m2 = [[str(e[0]), e[1]] for e in mult] if isinstance(mult, list) else mult
            _combination_equals(chk, m2, co[key], f"instance {i}, {key}")
        out.append(f"n={len(P)}: {F} chambers, {len(co)} cocircuit rows")
    return "chamber form = cocircuit form (same equations, exact combinations both ways): " + "; ".join(out)


def _combination_equals(rows: Rows, mult: Any, target: X.Row, where: str) -> None:
    """``sum y_k row_k == target`` exactly (coefficients and right-hand side)."""
    if not isinstance(mult, list):
        raise MalformedCertificate(f"{where}: no linear combination given")
    combo: dict[X.Simp, Fraction] = {}
    rhs = Fraction(0)
    used: set[str] = set()
    for entry in mult:
        if not isinstance(entry, list) or len(entry) != 2 or not isinstance(entry[0], str | int):
            raise MalformedCertificate(f"{where}: bad multiplier entry {str(entry)[:60]}")
        key, y = str(entry[0]), X.parse_rational(entry[1], where)
        if key in used:
            raise MalformedCertificate(f"{where}: two multipliers on the row {key[:60]!r}")
        used.add(key)
        require(key in rows, f"{where}: {key!r} is not a row")
        for s, a in rows[key][0].items():
            combo[s] = combo.get(s, Fraction(0)) + y * a
        rhs += y * rows[key][2]
    want = target[0]
    for s in set(combo) | set(want):
        require(
            combo.get(s, Fraction(0)) == want.get(s, Fraction(0)),
            f"{where}: the combination differs at {list(s)}",
        )
    require(rhs == target[2], f"{where}: the combination has right-hand side {rhs}, not {target[2]}")
