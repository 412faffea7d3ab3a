"""Verifier functions for the Yousefi-Young claims (independent exact path).

Only :mod:`proofs.exact`, :mod:`proofs.certificate`, :mod:`proofs.verify_lp` (the (1.2) LP
recomputed from the points and the exact optimality check of its certificates),
:mod:`proofs.verify_kitt` and the standard library are used.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Sequence
from fractions import Fraction
from typing import Any

from geometry.errors import MalformedCertificate
from proofs import exact as X  # noqa: N812 (the checker module, as in verify_search)
from proofs.certificate import points_of
from proofs.strict import index, indices, integer, label
from proofs.verifier import note, note_all, require, verifies
from proofs.verify_kitt import _instances, _same
from proofs.verify_lp import (
    Lengths,
    TriangleLP,
    _tri_key,
    check_mwt,
    check_triangle_lp,
    edges_of,
    form_str,
    length_form,
)

Tri = tuple[int, ...]
Edge = tuple[int, ...]
_ZERO = Fraction(0)
_ONE = Fraction(1)
_HALF = Fraction(1, 2)


# ====================================================================== YY-forms
def _orient_pt(a: Sequence[Fraction], b: Sequence[Fraction], c: Sequence[Fraction]) -> int:
    v = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    return (v > 0) - (v < 0)


def _on_segment(a: Sequence[Fraction], b: Sequence[Fraction], p: Sequence[Fraction]) -> bool:
    return (
        _orient_pt(a, b, p) == 0
        and min(a[0], b[0]) <= p[0] <= max(a[0], b[0])
        and min(a[1], b[1]) <= p[1] <= max(a[1], b[1])
    )


def _meet(p: Sequence[Fraction], r: Sequence[Fraction], a: Sequence[Fraction], b: Sequence[Fraction]) -> bool:
    """Whether the closed segments ``pr`` and ``ab`` meet."""
    if _orient_pt(p, r, a) * _orient_pt(p, r, b) < 0 and _orient_pt(a, b, p) * _orient_pt(a, b, r) < 0:
        return True
    return _on_segment(p, r, a) or _on_segment(p, r, b) or _on_segment(a, b, p) or _on_segment(a, b, r)


def segment_faces(P: Sequence[X.Point]) -> int:
    """Bounded faces of the arrangement of all segments, by Euler's formula ``F = E - V
    + 1`` (a connected plane graph): ``V`` = points + distinct crossing points, ``E`` = the
    pieces of the segments between consecutive vertices on them."""
    segs = list(itertools.combinations(range(len(P)), 2))
    on: dict[Edge, set[tuple[Fraction, Fraction]]] = {e: set() for e in segs}  # type: ignore[misc]
    for e, f in itertools.combinations(segs, 2):
        if len(set(e) | set(f)) < 4 or not X.segments_cross(P, e, f):
            continue
        a, b, c, d = (P[v] for v in (*e, *f))
        den = (b[0] - a[0]) * (d[1] - c[1]) - (b[1] - a[1]) * (d[0] - c[0])
        t = ((c[0] - a[0]) * (d[1] - c[1]) - (c[1] - a[1]) * (d[0] - c[0])) / den
        pt = (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]))
        on[e].add(pt)  # type: ignore[index]
        on[f].add(pt)  # type: ignore[index]
    V = len(P) + len(set().union(*on.values()))
    E = sum(len(v) + 1 for v in on.values())
    return E - V + 1


def _cover(P: Sequence[X.Point], tris: Sequence[Tri], p: tuple[Fraction, Fraction]) -> frozenset[Tri]:
    """The triangles whose interior contains ``p``."""
    out = set()
    for t in tris:
        a, b, c = (P[v] for v in t)
        o = _orient_pt(a, b, c)
        if _orient_pt(a, b, p) == o and _orient_pt(b, c, p) == o and _orient_pt(c, a, p) == o:
            out.add(t)
    return frozenset(out)


def _finder(parent: list[int]) -> Any:
    """Union-find ``find`` with path halving on ``parent``."""

    def find(u: int) -> int:
        while parent[u] != u:
            parent[u] = parent[parent[u]]
            u = parent[u]
        return u

    return find


@verifies("YY-forms", proves="holds-on-instances")
def verify_forms(cert: dict[str, Any]) -> str:
    """Witness per instance: ``samples`` (one rational point per face of the segment
    arrangement), ``n_faces``, ``n_empty_triangles``, ``separations`` ``[i, k, edge]`` for
    samples with equal coverage, ``pairs`` ``[i, k, edge, s]``.

    (1.1) has one row per point of ``R`` (the region minus all segments); the row of ``p``
    depends only on its face and says ``sum_{t ∋ p} x_t = 1``.  Checked: every sample lies
    in ``R`` (inside the hull, on no segment); their number is the number of faces
    (Euler) and they lie in distinct faces (distinct coverage, or the segment between two
    of them meets a segment: faces are convex), so the samples' rows are exactly (1.1).
    Each pair says ``row(i) - row(k) = s * L_e`` (``L_e`` the (1.2) row of edge ``e``,
    recomputed), or ``row(i) = L_e`` for a hull edge (``k = -1``).  Every (1.2) row occurs
    in a pair, so (1.1) implies (1.2); every sample is joined by pairs to a hull pair, so
    (1.2) implies each row of (1.1), right-hand sides included.  Same affine space, same
    ``x >= 0``: the feasible sets are equal.
    """
    total = 0
    for k, (P, w) in enumerate(_instances(cert)):
        T = TriangleLP(P, f"instance {k}")
        tris = T.empty_triangles()
        _same(len(tris), w["n_empty_triangles"], f"instance {k}: empty triangles")
        rows = T.rows(tris, T.hull_edges)
        S = [(X.parse_rational(a, "sample"), X.parse_rational(b, "sample")) for a, b in w["samples"]]
        h = len(T.hull)
        segs = list(itertools.combinations(range(len(P)), 2))
        for p in S:
            inside = all(_orient_pt(P[T.hull[t]], P[T.hull[(t + 1) % h]], p) > 0 for t in range(h))
            require(inside, f"instance {k}: sample {[str(c) for c in p]} is not inside the hull")
            require(
                not any(_on_segment(P[a], P[b], p) for a, b in segs),
                f"instance {k}: a sample lies on a segment",
            )
        F = segment_faces(P)
        _same(F, w["n_faces"], f"instance {k}: faces of the arrangement")
        require(len(S) == F, f"instance {k}: {len(S)} samples for {F} faces")

        C = [_cover(P, tris, p) for p in S]
        seps = {label([a, b], len(S), "separations", 2): e for a, b, e in w["separations"]}
        for i, j in itertools.combinations(range(len(S)), 2):
            if C[i] == C[j]:
                e = seps.get((i, j))
                require(
                    e is not None, f"instance {k}: samples {i}, {j} have the same coverage and no separation"
                )
                a, b = label(e, len(P), "separation", 2)
                require(
                    _meet(S[i], S[j], P[a], P[b]),
                    f"instance {k}: segment {[a, b]} does not separate samples {i}, {j}",
                )
        paired: set[Any] = set()
        parent = list(range(len(S)))
        find = _finder(parent)
        roots = set()
        for i, j, e, sgn in w["pairs"]:
            i, j = index(i, len(S), "pairs"), integer(j, "pairs", -1, len(S) - 1)
            sgn = integer(sgn, "pairs", -1, 1)
            key = ("edge", *label(e, len(P), "pairs", 2))
            require(key in rows, f"instance {k}: {e} is not a (1.2) row")
            co, _, rhs = rows[key]
            if j < 0:
                require(
                    rhs == 1 and C[i] == frozenset(co),
                    f"instance {k}: sample {i}'s row is not the hull row of {e}",
                )
                roots.add(i)
            else:
                diff = {t: _ONE for t in C[i] - C[j]}
                diff.update({t: -_ONE for t in C[j] - C[i]})
                require(
                    rhs == 0 and diff == {t: sgn * c for t, c in co.items()},
                    f"instance {k}: rows of samples {i}, {j} do not differ by the row of {e}",
                )
                parent[find(i)] = find(j)
            paired.add(key)
        require(
            paired == set(rows),
            f"instance {k}: {len(set(rows) - paired)} (1.2) rows are not implied by (1.1)",
        )
        rset = {find(r) for r in roots}
        require(
            all(find(i) in rset for i in range(len(S))),
            f"instance {k}: some sample rows are not implied by (1.2)",
        )
        total += F
    return f"(1.1) over {total} faces and (1.2) span the same affine space on {len(cert['configurations'])} instances: equal feasible sets"


# ====================================================================== YY-polygon
def polygon_diagonals_inside(P: Sequence[X.Point], order: Sequence[int]) -> set[Edge]:
    """The polygon's sides and its diagonals: segments between vertices lying in the
    polygon's cone at both ends and crossing no side (O'Rourke's ``Diagonal``)."""
    n = len(order)
    pos = {v: k for k, v in enumerate(order)}

    def o(a: int, b: int, c: int) -> int:
        return X.orient2(P, a, b, c)

    def in_cone(a: int, b: int) -> bool:
        k = pos[a]
        a0, a1 = order[(k - 1) % n], order[(k + 1) % n]
        if o(a0, a, a1) >= 0:
            return o(a, b, a0) > 0 and o(b, a, a1) > 0
        return not (o(a, b, a1) >= 0 and o(b, a, a0) >= 0)

    sides = [(order[k], order[(k + 1) % n]) for k in range(n)]
    ok: set[Edge] = {tuple(sorted(e)) for e in sides}  # type: ignore[misc]
    for a, b in itertools.combinations(order, 2):
        e = tuple(sorted((a, b)))
        if e in ok or not (in_cone(a, b) and in_cone(b, a)):
            continue
        if any(len({a, b, u, v}) == 4 and X.segments_cross(P, (a, b), (u, v)) for u, v in sides):
            continue
        ok.add(e)  # type: ignore[arg-type]
    return ok


def _convex_structure(T: TriangleLP) -> None:
    """The DP structure of a convex polygon's (1.2) rows (see :func:`verify_polygon`)."""
    h = T.hull
    n = len(h)
    pos = {v: k for k, v in enumerate(h)}
    tris = T.empty_triangles()
    require(len(tris) == n * (n - 1) * (n - 2) // 6, "not every triangle of the convex polygon is empty")
    root = tuple(sorted((h[0], h[-1])))
    for key, (co, _, rhs) in T.rows(tris, T.hull_edges).items():
        e = key[1:]
        lo, hi = sorted((pos[e[0]], pos[e[1]]))
        if e in T.hull_edges and e != root:
            continue
        tau = 1 if e == root else X.orient2(T.P, e[0], e[1], h[lo + 1])
        require(tau * rhs == (1 if e == root else 0), f"row {list(e)} has the wrong right-hand side")
        for t, c in co.items():
            i, _, k = sorted(pos[v] for v in t)
            expect = 1 if (lo, hi) == (i, k) else -1
            require(tau * c == expect, f"row {list(e)}, triangle {list(t)}: not the DP structure")


def _polygon_dp(
    P: Sequence[X.Point], order: Sequence[int], ok: set[Edge], L: Lengths
) -> tuple[Fraction, Fraction]:
    """Interval enclosure of the minimum total length of a triangulation of the polygon
    (perimeter + diagonals), by the O(n^3) DP over the allowed chords."""
    n = len(order)
    INF = None
    lo: dict[tuple[int, int], Fraction] = {}
    hi: dict[tuple[int, int], Fraction] = {}
    for a in range(n - 1):
        lo[(a, a + 1)] = hi[(a, a + 1)] = _ZERO
    for gap in range(2, n):
        for a in range(n - gap):
            b = a + gap
            if tuple(sorted((order[a], order[b]))) not in ok:
                continue
            best_lo = best_hi = INF
            for j in range(a + 1, b):
                if (a, j) in lo and (j, b) in lo:
                    cl, ch = lo[(a, j)] + lo[(j, b)], hi[(a, j)] + hi[(j, b)]
                    for u, v in ((a, j), (j, b)):
                        if v - u >= 2:
                            x, y = L.interval(tuple(sorted((order[u], order[v]))))
                            cl, ch = cl + x, ch + y
                    best_lo = cl if best_lo is None or cl < best_lo else best_lo
                    best_hi = ch if best_hi is None or ch < best_hi else best_hi
            if best_lo is not None and best_hi is not None:
                lo[(a, b)], hi[(a, b)] = best_lo, best_hi
    require((0, n - 1) in lo, "the polygon has no triangulation")
    per_lo = per_hi = _ZERO
    for k in range(n):
        x, y = L.interval(tuple(sorted((order[k], order[(k + 1) % n]))))
        per_lo, per_hi = per_lo + x, per_hi + y
    return per_lo + lo[(0, n - 1)], per_hi + hi[(0, n - 1)]


@verifies("YY-polygon", proves="holds-on-instances")
def verify_polygon(cert: dict[str, Any]) -> str:
    """Witness per instance: ``{"kind": "convex"}`` or ``{"kind": "simple", "polygon",
    "lp", "n_triangles"}``.

    Convex n-gons: the (1.2) rows over all triangles are recomputed and shown to have the
    DP structure: numbering the vertices along the hull ``h_0, ..., h_{n-1}``, ``tau_e = 1``
    for the root edge ``(h_0, h_{n-1})`` and ``tau_e = orientation(a, b, h_{lo+1})`` for a
    diagonal ``e = (a, b) = {h_lo, h_hi}`` (the row's own orientation), every
    triangle ``(i < j < k)`` has ``tau * coefficient`` +1 in row ``ik`` and -1 in its other
    non-hull rows, the root's right-hand side is 1 and the diagonals' 0.  For any cost the
    DP values ``V`` (min over ``j`` of ``c_ijk + V(ij) + V(jk)``) then give the feasible dual
    ``y_e = tau_e V(e)`` (0 on hull edges) of value ``V(root)``, the cost of a
    triangulation: for every cost the LP attains its optimum at an integral point, so all
    its vertices are integral.  Simple polygons: the polygon is simple and
    counter-clockwise, the triangles inside are recomputed (all sides diagonals or sides),
    the certificate proves the integral optimum (a triangulation of the polygon) optimal
    for the lengths, and its value lies in the verifier's own interval DP enclosure.
    """
    n_convex = n_simple = 0
    for k, (P, w) in enumerate(_instances(cert)):
        T = TriangleLP(P, f"instance {k}")
        if w["kind"] == "convex":
            require(len(T.hull) == len(P), f"instance {k} is not in convex position")
            _convex_structure(T)
            n_convex += 1
            continue
        order = list(indices(w["polygon"], len(P), f"instance {k}: polygon"))
        n = len(order)
        require(
            sorted(order) == list(range(len(P))), f"instance {k}: the polygon does not use every point once"
        )
        sides = [(order[i], order[(i + 1) % n]) for i in range(n)]
        for (a, b), (c, d) in itertools.combinations(sides, 2):
            require(
                len({a, b, c, d}) < 4 or not X.segments_cross(P, (a, b), (c, d)),
                f"instance {k}: the polygon is not simple",
            )
        area = sum(P[a][0] * P[b][1] - P[b][0] * P[a][1] for a, b in sides)
        require(area > 0, f"instance {k}: the polygon is not counter-clockwise")
        ok = polygon_diagonals_inside(P, order)
        tris = [
            t
            for t in itertools.combinations(range(len(P)), 3)
            if all(e in ok for e in itertools.combinations(t, 2))
        ]
        _same(len(tris), w["n_triangles"], f"instance {k}: triangles inside the polygon")
        bnd = {tuple(sorted(e)) for e in sides}
        value, support = check_triangle_lp(T, tris, bnd, order, w["lp"], False, f"instance {k}")  # type: ignore[arg-type]
        require(
            {X.parse_rational(v, "x") for _, v in w["lp"]["x"]} == {_ONE},
            f"instance {k}: the LP optimum is not integral",
        )
        require(
            T.is_triangulation_of(support, order),
            f"instance {k}: the LP optimum does not triangulate the polygon",
        )
        L = Lengths(P)
        dlo, dhi = _polygon_dp(P, order, ok, L)
        vlo, vhi = L.form_interval(value)
        require(
            vlo <= dhi and dlo <= vhi,
            f"instance {k}: LP value {form_str(value, L)} outside the DP's [{float(dlo)}, {float(dhi)}]",
        )
        n_simple += 1
    return (
        f"{n_convex} convex polygons: (1.2) has the DP structure, so every vertex is integral; {n_simple} simple "
        "polygons: the certified LP optimum is a triangulation with the DP's value"
    )


# ====================================================================== YY-kirsanov
def star_lower_bound(T: TriangleLP, center: int, L: Lengths) -> Fraction:
    """A rigorous lower bound on the MWT of a convex polygon with one interior point.

    In a triangulation the center's neighbours ``s_1, ..., s_m`` (counter-clockwise, each
    turn < pi) give the triangles ``(center, s_i, s_{i+1})``; the pockets ``s_i .. s_{i+1}``
    along the hull are convex polygons triangulated separately.  So the weight is the
    hull, plus the spokes, plus per pocket its chord and diagonals; minimized by a polygon
    DP ``W`` for the pockets and a shortest cyclic path over the star.  Evaluated with the
    lower ends of rigorous length intervals (a minimum of lower bounds is a lower bound).
    """
    h = T.hull
    k = len(h)
    P = T.P

    def ln(a: int, b: int) -> Fraction:
        return L.interval(tuple(sorted((a, b))))[0]

    W: dict[tuple[int, int], Fraction] = {}
    for a in range(2 * k):
        if a + 1 < 2 * k:
            W[(a, a + 1)] = _ZERO
    for gap in range(2, k):
        for a in range(2 * k - gap):
            b = a + gap
            W[(a, b)] = ln(h[a % k], h[b % k]) + min(W[(a, j)] + W[(j, b)] for j in range(a + 1, b))
    hull = sum((ln(h[i], h[(i + 1) % k]) for i in range(k)), _ZERO)
    best: Fraction | None = None
    for s0 in range(k):
        dist: dict[int, Fraction] = {s0: _ZERO}
        for v in range(s0 + 1, s0 + k + 1):
            for u in range(s0, v):
                if u in dist and v - u < k and X.orient2(P, center, h[u % k], h[v % k]) > 0:
                    val = dist[u] + ln(center, h[v % k]) + W[(u, v)]
                    if v not in dist or val < dist[v]:
                        dist[v] = val
        if s0 + k in dist and (best is None or dist[s0 + k] < best):
            best = dist[s0 + k]
    require(best is not None, "no star of the center")
    return hull + best  # type: ignore[operator]


@verifies("YY-kirsanov", proves="verified")
def verify_kirsanov(cert: dict[str, Any]) -> str:
    """Witness: ``center``, ``lp`` (a (1.2) certificate over all empty triangles), ``mwt``
    (a triangulation).  Checks: the other points are in convex position around the center;
    the LP certificate (its value ``V_LP`` exactly, as a form); the MWT triangulation is one
    (upper bound ``U``); the star DP lower bound ``B <= MWT`` (:func:`star_lower_bound`);
    ``V_LP < B`` strictly (rigorous intervals)."""
    P = points_of(cert["configuration"])
    w = cert["witness"]
    c = index(w["center"], len(P), "center")
    T = TriangleLP(P)
    require(len(P) == 14, f"Kirsanov's instance is a 13-gon and its center, not {len(P)} points")
    require(
        len(T.hull) == len(P) - 1 and c not in T.hull,
        "the other points are not in convex position around the center",
    )
    tris = T.empty_triangles()
    value, support = check_triangle_lp(T, tris, T.hull_edges, T.hull, w["lp"], False, "LP")
    L = Lengths(P)
    mwt = [_tri_key(t, "mwt") for t in w["mwt"]]
    require(T.is_triangulation_of(mwt, T.hull), "the MWT given is not a triangulation")
    ub = L.form_interval(length_form(edges_of(mwt)))[1]
    lb = star_lower_bound(T, c, L)
    require(lb <= ub, "inconsistent: the star lower bound exceeds the triangulation's weight")
    vlo, vhi = L.form_interval(value)
    require(vhi < lb, f"the LP value {float(vhi)} is not below the MWT lower bound {float(lb)}")
    frac = sorted({str(X.parse_rational(v, "x")) for _, v in w["lp"]["x"]})
    fractional = sorted({X.parse_rational(v, "x") for _, v in w["lp"]["x"]} - {Fraction(0), Fraction(1)})
    note_all(
        "",
        {
            "empty_triangles": len(tris),
            "lp_support": len(support),
            "lp_fractional": bool(fractional),
            "lp_values": [str(v) for v in fractional],
            "lp_value": float((vlo + vhi) / 2),
            "mwt_weight": float(ub),
            "ratio": float(ub / vhi),
        },
    )
    return (
        f"LP = {float(vlo):.12g} (values {', '.join(frac)}) < MWT in [{float(lb):.12g}, {float(ub):.12g}]; "
        f"ratio >= {float(lb / vhi):.6f}"
    )


# ====================================================================== YY-forced / prop41 / circle
BETA_S = Fraction(2542, 4096)
"""``s >= sqrt(beta*^2 - 1)`` with ``beta* = 1.17682`` (Cheng-Xu): ``beta*^2 - 1 = 2 sqrt(3)/9``,
so the condition is ``(9 s^2 / 2)^2 >= 3``, checked exactly below."""
BETA_S_LOW = Fraction(2541, 4096)
"""``s <= sqrt(beta*^2 - 1)``: ``(9 s^2 / 2)^2 <= 3`` (for proving an edge *not* in the skeleton)."""


def _seen_within(P: Sequence[X.Point], a: int, b: int, s: Fraction) -> bool:
    """Whether some other point ``z`` has ``(z - a).(z - b) <= s |cross(b - a, z - a)|``, i.e.
    sees ``ab`` under an angle with cotangent at most ``s``: ``z`` lies in the union of the
    two disks of diameter ``beta |ab|`` through ``a`` and ``b``, ``s = sqrt(beta^2 - 1)``."""
    (ax, ay), (bx, by) = P[a], P[b]
    for z in range(len(P)):
        if z in (a, b):
            continue
        zx, zy = P[z]
        dot = (zx - ax) * (zx - bx) + (zy - ay) * (zy - by)
        cr = abs((bx - ax) * (zy - ay) - (by - ay) * (zx - ax))
        if dot <= s * cr:
            return True
    return False


def in_beta_skeleton(P: Sequence[X.Point], a: int, b: int) -> bool:
    """``ab`` is in the beta*-skeleton: the disks for ``s = BETA_S >= sqrt(beta*^2 - 1)``
    (a superset of the beta*-disks) hold no other point."""
    require((9 * BETA_S**2 / 2) ** 2 >= 3, "s is below sqrt(beta*^2 - 1)")
    return not _seen_within(P, a, b, BETA_S)


def not_in_beta_skeleton(P: Sequence[X.Point], a: int, b: int) -> bool:
    """``ab`` is not in the beta*-skeleton: the disks for ``s = BETA_S_LOW <= sqrt(beta*^2 -
    1)`` (inside the beta*-disks) hold another point."""
    require((9 * BETA_S_LOW**2 / 2) ** 2 <= 3, "s is above sqrt(beta*^2 - 1)")
    return _seen_within(P, a, b, BETA_S_LOW)


def _edge_list(v: Any, where: str, n: int) -> list[Edge]:
    """Canonical edges ``[a, b]`` (``0 <= a < b < n``), none repeated."""
    if not isinstance(v, list):
        raise MalformedCertificate(f"{where}: expected a list of edges")
    out: list[Edge] = [label(e, n, where, 2) for e in v]  # type: ignore[misc]
    if len(set(out)) != len(out):
        raise MalformedCertificate(f"{where}: an edge is listed twice")
    return out


@verifies("YY-forced", proves="holds-on-instances")
def verify_forced(cert: dict[str, Any]) -> str:
    """Witness per instance: ``lp`` (a (1.2) certificate with strictly complementary
    duals), ``rule_in`` {rule: edges proved in}, ``out`` (edges proved out).

    :func:`check_mwt` with ``unique``: the LP has exactly one optimal solution and it is a
    triangulation ``T``, so every optimal solution gives each edge weight 1 (in ``T``) or 0.
    Checked: every edge proved in is in ``T``, no edge proved out is; the edges of rule
    ``beta`` are moreover confirmed in the beta*-skeleton (:func:`in_beta_skeleton`)."""
    n_in = n_out = n_beta = 0
    for k, (P, w) in enumerate(_instances(cert)):
        T = TriangleLP(P, f"instance {k}")
        value, support = check_mwt(T, w["lp"], f"instance {k}", unique=True)
        E = edges_of(support)
        n_out0 = n_out
        rules = w["rule_in"]
        for rule, es in rules.items():
            note(f"instances.{k}.fixed_in.{rule}", len(es))
            for e in _edge_list(es, f"instance {k} {rule}", len(P)):
                require(e in E, f"instance {k}: edge {list(e)} proved in by {rule} has weight 0")
                if rule == "beta":
                    require(in_beta_skeleton(P, *e), f"instance {k}: {list(e)} is not in the beta-skeleton")
                    n_beta += 1
                n_in += 1
        for e in _edge_list(w["out"], f"instance {k} out", len(P)):
            require(e not in E, f"instance {k}: edge {list(e)} proved out has weight 1")
            n_out += 1
        lp_value = float(form_str(value, Lengths(P), 17))
        note_all(
            f"instances.{k}",
            {"n": len(P), "unique_optimum": True, "integral": True, "fixed_out": n_out - n_out0},
        )
        note_all(f"instances.{k}", {"in_weight_1": True, "out_weight_0": True, "lp_value": lp_value})
    return (
        f"unique integral LP optima: {n_in} edges proved in have weight 1 ({n_beta} beta-skeleton edges confirmed), "
        f"{n_out} proved out weight 0"
    )


def _connected(n: int, edges: Iterable[Edge]) -> bool:
    parent = list(range(n))
    find = _finder(parent)
    for a, b in edges:
        parent[find(a)] = find(b)
    return len({find(v) for v in range(n)}) == 1


@verifies("YY-prop41", proves="holds-on-instances")
def verify_prop41(cert: dict[str, Any]) -> str:
    """Witness per instance: ``lp``, ``skeleton`` (edges the heuristics proved in),
    ``applicable``.  For applicable instances: the skeleton edges are non-crossing, contain
    the hull and connect all points (so every face is a simple polygon with no point
    inside: the hypothesis), and the LP's optimum is unique and a triangulation
    (:func:`check_mwt`); it contains the skeleton."""
    n_app = 0
    for k, (P, w) in enumerate(_instances(cert)):
        if not w["applicable"]:
            continue
        T = TriangleLP(P, f"instance {k}")
        S = _edge_list(w["skeleton"], f"instance {k}", len(P))
        require(T.hull_edges <= set(S), f"instance {k}: the skeleton misses a hull edge")
        require(_connected(len(P), S), f"instance {k}: the skeleton does not connect all points")
        _, support = check_mwt(T, w["lp"], f"instance {k}", unique=True)
        require(set(S) <= edges_of(support), f"instance {k}: the LP optimum misses a skeleton edge")
        n_app += 1
    require(n_app > 0, "no applicable instance")
    return f"{n_app} instances solved by the heuristics: the unique LP optimum is a triangulation"


@verifies("YY-circle", proves="verified")
def verify_circle(cert: dict[str, Any]) -> str:
    """Witness: ``center``, ``lp`` (unique-optimum certificate), ``skeleton`` (edges the
    heuristics proved in).  Checks: the other points lie on a circle around the center;
    the LP's unique optimum is a triangulation (solved by the LP); the skeleton lies in it
    but has no edge at the center, so the face containing the center is not empty (the
    heuristics do not solve the instance).  Independently: no edge at the center is in the
    beta*-skeleton, and none passes the YXY test (each is crossed by an edge ``pq`` with an
    endpoint closer than its length to one of its ends).  The LMT closure itself is the
    main code's (it is not re-run here)."""
    P = points_of(cert["configuration"])
    w = cert["witness"]
    c = index(w["center"], len(P), "center")
    r2 = {X.sq_dist(P, c, i) for i in range(len(P)) if i != c}
    require(len(r2) == 1, "the points are not on a circle around the center")
    T = TriangleLP(P)
    _, support = check_mwt(T, w["lp"], "LP", unique=True)
    S = _edge_list(w["skeleton"], "skeleton", len(P))
    E = edges_of(support)
    require(set(S) <= E, "the skeleton is not in the LP's triangulation")
    require(not any(c in e for e in S), "the skeleton has an edge at the center")
    n = len(P)
    pairs = list(itertools.combinations(range(n), 2))
    for i in range(n):
        if i == c:
            continue
        e = tuple(sorted((c, i)))
        require(not_in_beta_skeleton(P, *e), f"{list(e)} may be in the beta-skeleton")
        L2 = X.sq_dist(P, *e)
        yxy = all(
            not (len(set(e) | set(f)) == 4 and X.segments_cross(P, e, f))
            or all(X.sq_dist(P, u, v) >= L2 for u in f for v in e)
            for f in pairs
        )
        require(not yxy, f"{list(e)} passes the YXY test")
    deg = sum(1 for e in E if c in e)
    return f"solved by the LP (unique optimum, a triangulation; center degree {deg}), not by the heuristics (no skeleton edge at the center)"
