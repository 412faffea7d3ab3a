"""Verifier functions for the certificates of ``tripoly check integral-with-cuts`` and
``tripoly check facet`` (claim ids ``check:*``), on the independent exact path.

Only :mod:`proofs.exact`, :mod:`proofs.certificate` and the helpers of
:mod:`proofs.verify_ti` are used.  Registered when :mod:`proofs.verifier` loads its modules.
"""

from __future__ import annotations

import itertools
from fractions import Fraction
from typing import Any

from geometry.errors import MalformedCertificate
from proofs import exact as X  # noqa: N812 (the checker module, as in verify_search)
from proofs.certificate import points_of, simplex_key, vector_from
from proofs.strict import flag, indices
from proofs.verifier import Proved, proved, require, verifies
from proofs.verify_ti import (
    Rows,
    _orient_pt,
    _sstr,
    check_odd_cycle_cut,
    improper_pairs,
    p0_keyed,
    p2_keyed,
    polygon_M,
)


# ====================================================================== tripoly check: cuts and facets
def edge_coordinates(P: list[X.Point], o: Any) -> list[X.Simp]:
    """Spanning edge coordinates of KITT (plane): segments with no other point on them,
    minus the hull edges (those with all points on one closed side)."""
    n = len(P)
    out: list[X.Simp] = []
    for e in itertools.combinations(range(n), 2):
        if any(_on_segment(P, k, e) for k in range(n) if k not in e):
            continue
        if len({o((*e, k)) for k in range(n) if k not in e} - {0}) <= 1:
            continue
        out.append(e)
    return out


def _on_segment(P: list[X.Point], k: int, e: X.Simp) -> bool:
    (a, b), p = (P[e[0]], P[e[1]]), P[k]
    return _orient_pt(a, b, p) == 0 and all(min(a[c], b[c]) <= p[c] <= max(a[c], b[c]) for c in range(2))


def _boundary_points(o: Any, V: list[int]) -> set[int]:
    return {
        i for i in V if any(len({o((i, j, k)) for k in V if k not in (i, j)} - {0}) <= 1 for j in V if j != i)
    }


def _region(P: list[X.Point], o: Any, polygon: list[int]) -> list[int]:
    """V = A ∩ conv(polygon) after checking the polygon is in strictly convex position."""
    for v in polygon:
        rest = [u for u in polygon if u != v]
        require(
            not any(X.in_closed_simplex_o(o, v, t) for t in itertools.combinations(rest, 3) if o(t) != 0),
            f"polygon {polygon} is not in strictly convex position",
        )
    tris = [t for t in itertools.combinations(polygon, 3) if o(t) != 0]
    return sorted(
        p for p in range(len(P)) if p in polygon or any(X.in_closed_simplex_o(o, p, t) for t in tris)
    )


_POLYGON_FAMILIES = ("polygon-face", "convex-polygon", "triangle-convex-polygon")


def _cut_terms(
    P: list[X.Point], o: Any, fam: str, sup: list[X.Simp] | list[int], labels: list[X.Simp], crossing: Any
) -> tuple[dict[X.Simp, Fraction], Fraction]:
    """The coefficients and right-hand side a cut of family ``fam`` with this support must
    have (KITT §3.1, §5; TI §2.5)."""
    one = Fraction(1)
    if fam in ("clique", "triangle-clique"):
        S = [tuple(s) for s in sup]  # type: ignore[arg-type]
        require(
            all(crossing(a, b) for a, b in itertools.combinations(S, 2)),
            f"clique cut {S}: two members do not intersect",
        )
        return dict.fromkeys(S, one), one  # type: ignore[arg-type]
    if fam in ("odd-cycle", "triangle-odd-cycle"):
        S = [tuple(s) for s in sup]  # type: ignore[arg-type]
        check_odd_cycle_cut(P, S, Fraction(len(S) - 1, 2))  # type: ignore[arg-type]
        return dict.fromkeys(S, one), Fraction(len(S) - 1, 2)  # type: ignore[arg-type]
    if fam == "dominance":
        (e,) = (tuple(s) for s in sup)  # type: ignore[arg-type]
        terms = {f: -one for f in labels if f != e and crossing(e, f)}
        terms[e] = -one  # type: ignore[index]
        return terms, -one
    polygon: list[int] = [int(v) for v in sup]  # type: ignore[arg-type]  # validated by indices()
    if fam == "polygon-face":
        _region(P, o, polygon)
        k = len(polygon)
        diag = {
            tuple(sorted((polygon[a], polygon[b])))
            for a in range(k)
            for b in range(a + 2, k)
            if not (a == 0 and b == k - 1)
        }
        return {e: one for e in labels if e in diag}, Fraction(k - 3)
    V = _region(P, o, polygon)
    if fam == "convex-polygon":
        b = len(_boundary_points(o, V))
        inner = {
            e for e in labels if set(e) <= set(V) and len({o((*e, k)) for k in V if k not in e} - {0}) > 1
        }
        return dict.fromkeys(inner, one), Fraction(3 * len(V) - 3 - 2 * b)
    if fam == "triangle-convex-polygon":
        return {t: one for t in labels if set(t) <= set(V)}, Fraction(polygon_M(o, V))
    raise MalformedCertificate(f"unknown cut family {fam!r}")


def _base_system(P: list[X.Point], w: dict[str, Any]) -> tuple[list[X.Simp], Rows, Any]:
    """Coordinates, keyed rows (``x >= 0`` implicit) and the crossing test of the base polytope."""
    name = w["polytope"]
    o = X.orienter(P)
    chi = X.chirotope(P)
    one = Fraction(1)
    if name in ("P_rel", "relaxed_mwt"):
        labels = edge_coordinates(P, o)
        cross = lambda a, b: X.improper_gp(P, chi, a, b)  # noqa: E731
        rows: Rows = {"up:" + _sstr(e): ({e: one}, "<=", one) for e in labels}
        for e, f in itertools.combinations(labels, 2):
            if cross(e, f):
                rows[f"cross:{_sstr(e)}|{_sstr(f)}"] = ({e: one, f: one}, "<=", one)
        if name == "relaxed_mwt":
            n, b = len(P), len(_boundary_points(o, list(range(len(P)))))
            hull = sum(
                1
                for e in itertools.combinations(range(n), 2)
                if not any(_on_segment(P, k, e) for k in range(n) if k not in e)
                and len({o((*e, k)) for k in range(n) if k not in e} - {0}) <= 1
            )
            rows["card"] = (dict.fromkeys(labels, one), "==", Fraction(3 * n - 3 - b - hull))
        flag(w.get("fine", False), "fine")  # no fine variant of the edge polytopes
        return labels, rows, cross
    S = X.d_simplices(P)
    if flag(w.get("fine", False), "fine"):
        S = [s for s in S if X.is_empty(P, s)]
    cross = lambda a, b: X.improper_gp(P, chi, a, b)  # noqa: E731
    if name == "P2":
        return S, p2_keyed(P, S), cross
    if name == "P0":
        return S, p0_keyed(P, S, improper_pairs(P, S, chi)), cross
    raise MalformedCertificate(f"the verifier does not rebuild the polytope {name!r}")


@verifies("check:integral-with-cuts")
def verify_integral_with_cuts(cert: dict[str, Any]) -> Proved:
    """Witness: ``polytope``, ``fine``, ``labels``, ``cuts`` [{family, support, coeffs,
    rhs}], ``n_vertices``, and ``fractional_vertex`` or ``vertices``.  Rebuilds the base
    rows, re-derives every cut from its family's rule, and checks the point(s) exactly."""
    P = points_of(cert["configuration"])
    w = cert["witness"]
    labels, rows, cross = _base_system(P, w)
    want_kind = "edge" if w["polytope"] in ("P_rel", "relaxed_mwt") else "triangle"
    require(
        w["kind"] == want_kind,
        f"{w['polytope']} is a {want_kind} polytope, the certificate says {w['kind']!r}",
    )
    require(
        [list(s) for s in labels] == w["labels"],
        f"the coordinates of {w['polytope']} are {len(labels)} simplices, the certificate lists {len(w['labels'])}",
    )
    o = X.orienter(P)
    for k, c in enumerate(w["cuts"]):
        if not isinstance(c["support"], list):
            raise MalformedCertificate(f"cut {k}: the support is a list")
        if c["family"] in _POLYGON_FAMILIES:
            sup: list[Any] = list(indices(c["support"], len(P), f"cut {k} support"))
        else:
            sup = [
                simplex_key(s, f"cut {k} support", len(P), len(labels[0]) if labels else None)
                for s in c["support"]
            ]
        terms, rhs = _cut_terms(P, o, c["family"], sup, labels, cross)  # type: ignore[arg-type]
        given = vector_from(c["coeffs"], f"cut {k}")
        require(
            given == {s: v for s, v in terms.items() if v} and X.parse_rational(c["rhs"], "rhs") == rhs,
            f"cut {k} ({c['family']} {c['support']}) is not the family's inequality",
        )
        rows[f"cut:{k}"] = (given, "<=", rhs)
    full = [*rows.values(), *(({s: Fraction(1)}, ">=", Fraction(0)) for s in labels)]
    if "fractional_vertex" in w:
        x = vector_from(w["fractional_vertex"], "fractional_vertex")
        require(any(v.denominator != 1 for v in x.values()), "the vertex is integral")
        require(
            X.is_vertex(full, x, labels), "the fractional point is not a vertex of the polytope with the cuts"
        )
        return proved(
            "refuted",
            f"{w['polytope']} with {len(w['cuts'])} valid cuts has the fractional vertex "
            + ", ".join(f"x{list(s)}={v}" for s, v in sorted(x.items())),
        )
    V = [vector_from(v, "vertex", n=len(P)) for v in w.get("vertices", [])]
    for x in V:
        require(
            all(v.denominator == 1 for v in x.values()) and X.is_vertex(full, x, labels),
            f"{sorted(x)} is not an integral vertex",
        )
    # that these are *all* the vertices: the verifier's own double description enumeration
    own = _all_vertices(full, labels, w["polytope"])
    listed = {tuple(x.get(s, Fraction(0)) for s in labels) for x in V}
    require(
        all(c.denominator == 1 for v in own for c in v)
        and (own == listed or "vertices" not in w)
        and len(own) == w["n_vertices"],
        f"the polytope has {len(own)} vertices ({sum(1 for v in own if any(c.denominator != 1 for c in v))} "
        f"fractional), the certificate lists {len(V)} and says {w['n_vertices']}",
    )
    return proved(
        "verified",
        f"{w['polytope']} with {len(w['cuts'])} valid cuts: all {len(V)} vertices (enumerated again) are integral",
    )


def _all_vertices(full: list[X.Row], labels: list[X.Simp], polytope: str) -> set[tuple[Fraction, ...]]:
    """Every vertex of ``{x : full}`` by :func:`proofs.verify_lp.vertices_dd`, with the
    bounds ``0 <= x <= 1`` (rows of P0 and P_rel; valid for P2 by TI Prop. 3, ``P2 ⊆ P0``,
    whose certificate is TI-prop3's), equations as two inequalities."""
    from proofs.verify_lp import vertices_dd

    one = Fraction(1)
    ineqs: list[tuple[tuple[Fraction, ...], Fraction]] = []
    for coeffs, sense, b in [*full, *(({s: one}, "<=", one) for s in labels)]:
        a = tuple(coeffs.get(s, Fraction(0)) for s in labels)
        if sense in ("<=", "=="):
            ineqs.append((a, b))
        if sense in (">=", "=="):
            ineqs.append((tuple(-c for c in a), -b))
    return set(vertices_dd(ineqs, len(labels), Fraction(len(labels))))


def _max_independent(
    labels: list[X.Simp], c: dict[X.Simp, Fraction], cross: Any, target: Fraction | None = None
) -> tuple[Fraction, list[frozenset[X.Simp]]]:
    """Max of ``c.x`` over the non-crossing edge sets by branch and bound; with ``target``
    also every set attaining it."""
    order = sorted(labels, key=lambda e: -abs(c.get(e, Fraction(0))))
    pos = [max(c.get(e, Fraction(0)), Fraction(0)) for e in order]
    rest = [sum(pos[k:], Fraction(0)) for k in range(len(order) + 1)]
    best = [Fraction(0)]
    found: list[frozenset[X.Simp]] = []

    def dfs(k: int, chosen: list[X.Simp], v: Fraction) -> None:
        if v + rest[k] < (best[0] if target is None else target):
            return
        if k == len(order):
            best[0] = max(best[0], v)
            if target is not None and v == target:
                found.append(frozenset(chosen))
            return
        e = order[k]
        if all(not cross(e, f) for f in chosen):
            chosen.append(e)
            dfs(k + 1, chosen, v + c.get(e, Fraction(0)))
            chosen.pop()
        dfs(k + 1, chosen, v)

    dfs(0, [], Fraction(0))
    return best[0], found


@verifies("check:facet")
def verify_facet(cert: dict[str, Any]) -> Proved:
    """Witness (P_ind): ``coeffs``, ``rhs``, ``n_coordinates``, ``valid``, ``facet``, and
    ``violated_by`` or ``tight_sets`` (+ ``face_dimension``).  Validity by the verifier's own
    maximum over all non-crossing edge sets; P_ind is full-dimensional (it holds 0 and every
    unit vector), so a facet needs ``#coordinates`` affinely independent tight sets."""
    P = points_of(cert["configuration"])
    w = cert["witness"]
    labels, _, cross = _base_system(P, {"polytope": "P_rel"})
    require(
        len(labels) == w["n_coordinates"],
        f"P_ind has {len(labels)} coordinates, the certificate says {w['n_coordinates']}",
    )
    c = vector_from(w["coeffs"], "coeffs")
    b = X.parse_rational(w["rhs"], "rhs")
    require(set(c) <= set(labels), "the inequality uses a non-coordinate")
    best, _ = _max_independent(labels, c, cross)
    require(
        (best <= b) == bool(w["valid"]),
        f"max over the independent sets is {best}, so the inequality is {'valid' if best <= b else 'invalid'}",
    )
    if not w["valid"]:
        require(w["facet"] is False, "an invalid inequality defines no facet")
        S = [simplex_key(e, "violated_by", len(P), 2) for e in w["violated_by"]]
        require(
            all(not cross(e, f) for e, f in itertools.combinations(S, 2))
            and sum((c.get(e, Fraction(0)) for e in S), Fraction(0)) > b,
            "violated_by is not a violating non-crossing set",
        )
        return proved("refuted", f"not valid for P_ind: max {best} > {b}")
    sets = [frozenset(simplex_key(e, "tight_sets") for e in T) for T in w["tight_sets"]]
    for T in sets:
        require(
            all(not cross(e, f) for e, f in itertools.combinations(sorted(T), 2)),
            "a tight set has crossing edges",
        )
        require(sum((c.get(e, Fraction(0)) for e in T), Fraction(0)) == b, "a listed set is not tight")
    if w["facet"]:
        diffs = [[Fraction(int(e in T) - int(e in sets[0])) for e in labels] for T in sets[1:]]
        r = X.rank(diffs) if diffs else 0
        require(
            r == len(labels) - 1 == w.get("face_dimension", r),
            f"the tight sets span a face of dimension {r}, a facet needs {len(labels) - 1}",
        )
        return proved(
            "verified", f"facet of P_ind: valid (max {best}) with {len(sets)} affinely independent tight sets"
        )
    _, tight = _max_independent(labels, c, cross, target=b)
    diffs = [[Fraction(int(e in T) - int(e in tight[0])) for e in labels] for T in tight[1:]] if tight else []
    r = X.rank(diffs) if tight else -1
    require(
        r == w["face_dimension"] and r < len(labels) - 1,
        f"the tight sets span dimension {r}, the certificate says {w['face_dimension']}",
    )
    return proved("refuted", f"valid for P_ind but not a facet: face of dimension {r} < {len(labels) - 1}")
