"""The Yousefi-Young claims (ids ``YY-*``, stated in ``docs/claims.md``).

Each check settles its claim with the main code -- :mod:`formulations.formulation2` (the
cocircuit rows are YY's (1.2)), :mod:`formulations.chambers` (the covering form (1.1)),
:mod:`formulations.model` / :mod:`formulations.certify` (HiGHS, exact basis
re-solution), :mod:`formulations.mwt` (heuristics, skeleton, DP, pipeline) -- through
:mod:`proofs.lp_certificates`, and returns a certificate that :mod:`proofs.verify_yy`
re-checks from the points alone.

References
----------
.. [YY] A. Yousefi, N. E. Young, On a linear program for minimum-weight triangulation,
   SODA 2012 (full version, arXiv v1).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np

from formulations.model import from_system
from formulations.system import LinearSystem
from geometry.configuration import PointConfiguration
from proofs.catalog import claim
from proofs.certificate import config_from, make_certificate, q
from proofs.lp_certificates import (
    Edge,
    Tri,
    TriangleLP,
    form_value,
    hull_edges,
    make_unique,
    sq_length,
    triangle_lp,
    yy_costs,
)
from proofs.result import ClaimResult, Verdict

# ====================================================================== common instances
BOUND = 1000


def rnd(n: int, seed: int = 0) -> PointConfiguration:
    """Seeded random planar instance in ``[0, BOUND)^2``, general position."""
    from geometry.named import random_planar

    return random_planar(n, seed=seed, bound=BOUND)


def _edges3(t: Sequence[int]) -> list[Edge]:
    return [(t[0], t[1]), (t[0], t[2]), (t[1], t[2])]


def _tri_edges(tris: Sequence[Sequence[int]]) -> set[Edge]:
    return {tuple(sorted(e)) for t in tris for e in _edges3(sorted(t))}  # type: ignore[misc]


# ====================================================================== YY-forms
FORMS_INSTANCES = ((6, 0), (7, 0), (7, 1), (8, 0))


def _orient_pt(a: Sequence[Fraction], b: Sequence[Fraction], c: Sequence[Fraction]) -> int:
    v = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    return (v > 0) - (v < 0)


def _segments_meet(
    p: Sequence[Fraction], r: Sequence[Fraction], a: Sequence[Fraction], b: Sequence[Fraction]
) -> bool:
    """Whether the closed segments ``pr`` and ``ab`` meet (exact)."""
    o1, o2 = _orient_pt(p, r, a), _orient_pt(p, r, b)
    o3, o4 = _orient_pt(a, b, p), _orient_pt(a, b, r)
    if o1 != o2 and o3 != o4:
        return True

    def on(u: Sequence[Fraction], v: Sequence[Fraction], w: Sequence[Fraction]) -> bool:
        return (
            _orient_pt(u, v, w) == 0
            and min(u[0], v[0]) <= w[0] <= max(u[0], v[0])
            and min(u[1], v[1]) <= w[1] <= max(u[1], v[1])
        )

    return on(p, r, a) or on(p, r, b) or on(a, b, p) or on(a, b, r)


def arrangement_faces(A: PointConfiguration) -> int:
    """Number of bounded faces of the arrangement of all segments (Euler: ``E - V + 1``
    for the connected plane graph whose vertices are the points and the distinct
    crossings, each segment cut at the crossings on it)."""
    import itertools

    P = A.points
    segs = list(itertools.combinations(range(A.n), 2))
    on_seg: dict[Edge, set[tuple[Fraction, Fraction]]] = {e: set() for e in segs}
    for e, f in itertools.combinations(segs, 2):
        if len(set(e) | set(f)) < 4:
            continue
        a, b, c, d = (P[v] for v in (*e, *f))
        if _orient_pt(a, b, c) * _orient_pt(a, b, d) < 0 and _orient_pt(c, d, a) * _orient_pt(c, d, b) < 0:
            den = (b[0] - a[0]) * (d[1] - c[1]) - (b[1] - a[1]) * (d[0] - c[0])
            s = ((c[0] - a[0]) * (d[1] - c[1]) - (c[1] - a[1]) * (d[0] - c[0])) / den
            pt = (a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1]))
            on_seg[e].add(pt)  # type: ignore[arg-type]
            on_seg[f].add(pt)  # type: ignore[arg-type]
    V = A.n + len(set().union(*on_seg.values()))
    E = sum(len(s) + 1 for s in on_seg.values())
    return E - V + 1


def forms_witness(A: PointConfiguration) -> tuple[dict[str, Any], dict[str, Any]]:
    """Settle YY (1.1) vs (1.2) on one instance.

    Main path: the chamber system :func:`formulations.chambers.p2_chambers` (``fine``) and
    :func:`formulations.formulation2.formulation2` (``fine``) span the same affine space
    (exact ranks of each, of both stacked, with right-hand sides).  Witness: one sample
    point per face of the segment arrangement (from :func:`formulations.chambers.
    chamber_points`, deduplicated by face: two samples with equal coverage are merged when
    the segment between them meets no segment), separations for distinct faces with equal
    coverage, and for every (1.2) row a pair of samples whose coverage rows differ by it
    (or one sample, for a hull edge) plus a spanning forest of such pairs.
    """
    import itertools

    from formulations.chambers import chamber_points, p2_chambers
    from formulations.formulation2 import formulation2
    from polytopes.polytope import exact_rank

    F2 = formulation2(A, fine=True, form="cocircuit")
    CH = p2_chambers(A, fine=True)
    assert tuple(F2.labels) == tuple(CH.labels)
    m = len(F2.labels)

    def mat(S: LinearSystem) -> list[list[Fraction]]:
        return [[r.coeffs.get(j, Fraction(0)) for j in range(m)] + [Fraction(r.rhs)] for r in S.rows]

    a, b = mat(F2), mat(CH)
    ra, rb, rab = exact_rank(a), exact_rank(b), exact_rank(a + b)
    ra0, rb0 = exact_rank([r[:-1] for r in a]), exact_rank([r[:-1] for r in b])
    same = ra == rb == rab and ra0 == ra and rb0 == rb  # equal affine spaces, both consistent
    # coverage of each sample, in the integer coordinates of chamber_points (exact ints)
    Pi = A.integer_points
    tris = [tuple(int(v) for v in t) for t in F2.labels]  # type: ignore[attr-defined]
    lines = {}
    for i, j in itertools.combinations(range(A.n), 2):
        (ax, ay), (bx, by) = Pi[i], Pi[j]
        lines[(i, j)] = (bx - ax, -(by - ay), (by - ay) * ax - (bx - ax) * ay)  # sign of cross(b-a, p-a)

    def side(i: int, j: int, X: int, Q: int, Y: int, S: int) -> int:
        la, lb, lc = lines[(i, j)] if i < j else tuple(-v for v in lines[(j, i)])
        v = la * Y * Q + lb * X * S + lc * Q * S
        return (v > 0) - (v < 0)

    need = []
    for u, v, w in tris:
        o = side(u, v, Pi[w][0], 1, Pi[w][1], 1)
        need.append(((u, v, o), (v, w, o), (w, u, o)))
    groups: dict[frozenset[int], list[tuple[Fraction, Fraction]]] = {}
    for px, py in chamber_points(A):
        X, Q, Y, S = px.numerator, px.denominator, py.numerator, py.denominator
        cp = frozenset(j for j, req in enumerate(need) if all(side(a, b, X, Q, Y, S) == o for a, b, o in req))
        groups.setdefault(cp, []).append((px, py))
    n_faces = arrangement_faces(A)
    P = A.points
    L = A.scale
    ints = [[int(x * L) for x in p] for p in A.points]
    mins = [min(p[j] for p in ints) for j in range(2)]

    def orig(p: tuple[Fraction, Fraction]) -> tuple[Fraction, Fraction]:
        return ((p[0] + mins[0]) / L, (p[1] + mins[1]) / L)

    segs = list(itertools.combinations(range(A.n), 2))

    def separating(p: tuple[Fraction, Fraction], r: tuple[Fraction, Fraction]) -> Edge | None:
        return next((e for e in segs if _segments_meet(p, r, P[e[0]], P[e[1]])), None)

    faces: list[tuple[tuple[Fraction, Fraction], frozenset[int]]] = []
    for cp, ps in sorted(groups.items(), key=lambda kv: sorted(kv[0])):
        if len(groups) == n_faces:  # distinct faces have distinct coverage: one sample each
            faces.append((orig(ps[0]), cp))
            continue
        mine: list[tuple[Fraction, Fraction]] = []
        for p in map(orig, ps):  # pragma: no cover - equal coverage of distinct faces
            if all(separating(p, r) is not None for r in mine):
                mine.append(p)
        faces.extend((p, cp) for p in mine)
    seps = [
        [i, k, list(separating(faces[i][0], faces[k][0]))]  # type: ignore[arg-type]
        for i, k in itertools.combinations(range(len(faces)), 2)
        if faces[i][1] == faces[k][1]
    ]
    rows = [(r, ast_key(r.name)) for r in F2.rows]
    index = {cp: i for i, (_, cp) in enumerate(faces)}  # first face with that coverage
    pairs: list[list[Any]] = []
    parent = list(range(len(faces)))

    def find(u: int) -> int:
        while parent[u] != u:
            parent[u] = parent[parent[u]]
            u = parent[u]
        return u

    covered = True
    for r, e in rows:
        pos = frozenset(j for j, c in r.coeffs.items() if c > 0)
        neg = frozenset(j for j, c in r.coeffs.items() if c < 0)
        found: list[Any] | None = None
        if r.rhs == 1:
            i0 = index.get(pos)
            if i0 is not None and not neg:
                found = [i0, -1, list(e), 1]
        else:
            for i, (_, cp) in enumerate(faces):
                for s, add, rem in ((1, pos, neg), (-1, neg, pos)):
                    if rem <= cp and not (add & cp):
                        k = index.get((cp - rem) | add)
                        if k is not None:
                            found = [k, i, list(e), s]
                            break
                if found:
                    break
        if found is None:
            covered = False
            continue
        pairs.append(found)
        if found[1] >= 0:
            parent[find(found[0])] = find(found[1])
    # spanning forest: link every face to a neighbour across one segment
    for i, (_, cp) in enumerate(faces):
        for r, e in rows:
            if r.rhs == 1:
                continue
            pos = frozenset(j for j, c in r.coeffs.items() if c > 0)
            neg = frozenset(j for j, c in r.coeffs.items() if c < 0)
            for s, add, rem in ((1, pos, neg), (-1, neg, pos)):
                if rem <= cp and not (add & cp):
                    k = index.get((cp - rem) | add)
                    if k is not None and find(k) != find(i):
                        pairs.append([k, i, list(e), s])
                        parent[find(k)] = find(i)
    witness = {
        "samples": [[q(x), q(y)] for (x, y), _ in faces],
        "n_faces": n_faces,
        "n_empty_triangles": m,
        "separations": seps,
        "pairs": pairs,
    }
    numbers = {
        "n": A.n,
        "empty_triangles": m,
        "rows_1_2": len(F2.rows),
        "chamber_rows": len(CH.rows),
        "rank": ra0,
        "faces": n_faces,
        "samples": len(faces),
        "same_affine_space": same,
        "all_rows_paired": covered,
    }
    return witness, numbers


def ast_key(name: str) -> tuple[int, int]:
    """The edge of a ``"cocircuit (i, j)"`` row name."""
    import ast

    return tuple(ast.literal_eval(name.removeprefix("cocircuit ")))  # type: ignore[return-value]


@claim(
    "YY-forms",
    "YY §1 (1.1), (1.2)",
    "the point-covering LP (1.1) and the edge form (1.2) have the same feasible set",
)
def forms() -> ClaimResult:
    """Chamber form of (1.1) against Formulation 2 (fine) on random 6-8 point sets."""
    configs, ws, per = [], [], []
    for n, seed in FORMS_INSTANCES:
        A = rnd(n, seed)
        w, nums = forms_witness(A)
        configs.append(config_from(A))
        ws.append(w)
        per.append(nums)
    ok = [p["same_affine_space"] and p["all_rows_paired"] and p["faces"] == p["samples"] for p in per]
    verdict: Verdict = "holds-on-instances" if all(ok) else "refuted"
    numbers: dict[str, Any] = {"instances": per, "faces": sum(p["faces"] for p in per)}
    cert = make_certificate("YY-forms", verdict, configs, {"instances": ws}, numbers)
    return ClaimResult("YY-forms", "", verdict, numbers, [c["name"] for c in configs], cert)


# ====================================================================== YY-polygon
CONVEX_SIZES = tuple(range(4, 13))
CONVEX_VERTEX_CHECK = 8
"""Convex n-gons up to this size also get a full exact vertex enumeration (cdd)."""
SIMPLE_INSTANCES = ((20, 0), (30, 0), (40, 0))


def convex_dp_structure(A: PointConfiguration) -> bool:
    """Whether the (1.2) rows of a convex polygon have the dynamic-programming structure
    behind integrality: with the vertices numbered ``0..n-1`` counter-clockwise and
    ``sigma_e = orientation(a, a+1, ...)``, i.e. ``+1`` when the points strictly between the
    ends of a diagonal ``e = (a, b)`` are on its left, every triangle ``(i < j < k)`` has
    ``sigma * coefficient`` ``+1`` in row ``ik`` and ``-1`` in rows ``ij``, ``jk`` (unless
    they are hull edges); the root ``(0, n-1)`` (``sigma = 1``) has coefficients +1 and
    right-hand side 1, the other diagonal rows right-hand side 0.
    Then for every cost the DP values ``V`` give the dual ``y_e = sigma_e V(e)`` (0 on hull
    edges) of value ``V(0, n-1)``, the cost of a triangulation: the LP has an integral
    optimum for every cost, so all its vertices are integral."""
    from formulations.formulation2 import formulation2

    S = formulation2(A, fine=True, form="cocircuit")
    n = A.n
    lab = [tuple(int(v) for v in t) for t in S.labels]  # type: ignore[attr-defined]
    H = hull_edges(A)

    def sigma(a: int, b: int) -> int:
        return A.orientation((a, b, a + 1)) if b - a >= 2 else 0

    for r in S.rows:
        a, b = ast_key(r.name)
        if (a, b) in H and (a, b) != (0, n - 1):
            continue
        # the root row is normalized (+1, right-hand side 1); a diagonal's coefficient is
        # orientation(a, b, c) = sigma for the triangles on the side of a+1..b-1
        sg = 1 if (a, b) == (0, n - 1) else sigma(a, b)
        want_rhs = 1 if (a, b) == (0, n - 1) else 0
        if sg * r.rhs != want_rhs:
            return False
        for j, c in r.coeffs.items():
            i1, _, k1 = lab[j]
            expect = 1 if (a, b) == (i1, k1) else -1
            if sg * c != expect:
                return False
    return True


def _star_polygon(n: int, seed: int) -> tuple[PointConfiguration, list[int]]:
    """The star-shaped polygon ``star-polygon:n:seed=S`` of :func:`geometry.named.star_polygon`
    (a reproducible spec, so the verifier ties the certificate's points to the name) and its
    vertex order."""
    from geometry.named import star_polygon

    return star_polygon(n, seed=seed, bound=BOUND), list(range(n))


def polygon_triangles(A: PointConfiguration, order: Sequence[int]) -> list[Tri]:
    """The triangles inside a simple polygon (vertices counter-clockwise): all three sides
    are polygon edges or diagonals (in the polygon's cone at both ends, crossing no
    polygon edge).  Such a triangle lies inside and is empty (general position)."""
    import itertools

    n = len(order)
    pos = {v: k for k, v in enumerate(order)}
    P = A.points

    def o(a: int, b: int, c: int) -> int:
        return _orient_pt(P[a], P[b], P[c])

    def in_cone(a: int, b: int) -> bool:
        k = pos[a]
        a0, a1 = order[(k - 1) % n], order[(k + 1) % n]
        if o(a0, a, a1) >= 0:  # convex vertex
            return o(a, b, a0) > 0 and o(b, a, a1) > 0
        return not (o(a, b, a1) >= 0 and o(b, a, a0) >= 0)

    sides = [(order[k], order[(k + 1) % n]) for k in range(n)]
    ok: set[Edge] = {tuple(sorted(e)) for e in sides}  # type: ignore[misc]
    for a, b in itertools.combinations(order, 2):
        if tuple(sorted((a, b))) in ok:
            continue
        if not (in_cone(a, b) and in_cone(b, a)):
            continue
        if any(
            len({a, b, u, v}) == 4 and o(a, b, u) * o(a, b, v) < 0 and o(u, v, a) * o(u, v, b) < 0
            for u, v in sides
        ):
            continue
        ok.add(tuple(sorted((a, b))))  # type: ignore[arg-type]
    return [t for t in itertools.combinations(sorted(order), 3) if all(e in ok for e in _edges3(t))]


@claim(
    "YY-polygon",
    "YY §1",
    "for convex and simple polygons the LP has integral extreme points and its optimum equals the O(n^3) DP",
)
def polygon() -> ClaimResult:
    """Convex n-gons, n = 4..12: the DP structure of the (1.2) rows
    (:func:`convex_dp_structure`), and for n <= 8 exact vertex enumeration (Catalan many,
    all integral).  Simple (star-shaped random) polygons with 20, 30, 40 vertices: the LP
    over the triangles inside, with the lengths as costs (YY §1: polygon edges full,
    diagonals half), certified exactly; its optimum is integral and has the weight of the
    triangulation of :func:`formulations.mwt.dp.triangulate_polygons`, exactly."""
    from math import comb

    from formulations.formulation2 import formulation2
    from formulations.mwt.dp import triangulate_polygons
    from geometry.named import convex_polygon

    convex, convex_ok = [], []
    for n in CONVEX_SIZES:
        A = convex_polygon(n)
        st = convex_dp_structure(A)
        row: dict[str, Any] = {"n": n, "dp_structure": st, "catalan": comb(2 * n - 4, n - 2) // (n - 1)}
        if n <= CONVEX_VERTEX_CHECK:
            Pt = formulation2(A, fine=True).to_polytope()
            integ = Pt.is_integral()
            row.update(vertices=len(Pt.vertices), integral=integ.integral)
            st = st and integ.integral and len(Pt.vertices) == row["catalan"]
        convex.append(row)
        convex_ok.append(st)
    configs, ws, simple = [], [], []
    for n, seed in SIMPLE_INSTANCES:
        A, order = _star_polygon(n, seed)
        tris = polygon_triangles(A, order)
        bnd = {tuple(sorted((order[i], order[(i + 1) % n]))) for i in range(n)}
        T = triangle_lp(A, tris, bnd)  # type: ignore[arg-type]
        # the DP (floats) on the allowed diagonals
        diag = sorted(_tri_edges(tris) - bnd)
        di = np.array([min(a, b) for a, b in diag])
        dj = np.array([max(a, b) for a, b in diag])
        dl = np.array([math.sqrt(float(sq_length(A, e))) for e in diag])
        dtri, _, _ = triangulate_polygons([np.array(order)], np.zeros(len(diag), dtype=int), di, dj, dl)
        dp_tris = [tuple(sorted(int(v) for v in t)) for t in dtri.tolist()]
        dp_weight = form_value({e: Fraction(1) for e in _tri_edges(dp_tris)}, A)
        lp_ok = T.lp.optimal and T.integral and T.lp.value is not None
        equal = bool(lp_ok and (T.lp.value - dp_weight).sign() == 0)  # type: ignore[operator]
        configs.append(config_from(A))
        ws.append({"kind": "simple", "polygon": order, "lp": T.witness(), "n_triangles": len(tris)})
        simple.append(
            {
                "n": n,
                "triangles": len(tris),
                "lp_integral": lp_ok,
                "lp_value": float(T.lp.value or 0),
                "dp_value": float(dp_weight),
                "equal": equal,
                "same_triangulation": sorted(T.support) == sorted(dp_tris),
            }
        )
    ok = all(convex_ok) and all(s["equal"] for s in simple)
    verdict: Verdict = "holds-on-instances" if ok else "refuted"
    numbers: dict[str, Any] = {
        "convex_sizes": f"{CONVEX_SIZES[0]}..{CONVEX_SIZES[-1]}",
        "convex_dp_structure": all(c["dp_structure"] for c in convex),
        "convex_vertices_enumerated": sum(c.get("vertices", 0) for c in convex),
        "simple_lp_equals_dp": sum(s["equal"] for s in simple),
        "convex": convex,
        "simple": simple,
        "cost": "convex: any linear cost (DP duality); simple: the lengths (YY §1)",
    }
    for n in CONVEX_SIZES:
        configs.append(config_from(convex_polygon(n)))
        ws.append({"kind": "convex"})
    cert = make_certificate("YY-polygon", verdict, configs, {"instances": ws}, numbers)
    return ClaimResult("YY-polygon", "", verdict, numbers, [c["name"] for c in configs], cert)


# ====================================================================== YY-kirsanov
def star_dp_mwt(A: PointConfiguration, center: int = 0) -> float:
    """MWT weight (floats) of a convex polygon with one interior point ``center``: the
    minimum over the center's stars of the spokes plus the pockets' polygon DPs plus the
    hull (a cross-check of :func:`formulations.mwt.solve_mwt`)."""
    import itertools

    poly = [i for i in range(A.n) if i != center]
    k = len(poly)
    P = [tuple(map(float, A.points[i])) for i in poly]
    c = tuple(map(float, A.points[center]))

    def d(p: Sequence[float], r: Sequence[float]) -> float:
        return math.dist(p, r)

    W = [[0.0] * (2 * k) for _ in range(2 * k)]
    for gap in range(2, k):
        for a in range(2 * k - gap):
            b = a + gap
            W[a][b] = d(P[a % k], P[b % k]) + min(W[a][j] + W[j][b] for j in range(a + 1, b))
    hull = sum(d(P[i], P[(i + 1) % k]) for i in range(k))
    best = math.inf
    for s0 in range(k):
        dist = {s0: 0.0}
        for v in range(s0 + 1, s0 + k + 1):
            for u in range(s0, v):
                if (
                    u in dist
                    and _orient_pt(A.points[center], A.points[poly[u % k]], A.points[poly[v % k]]) > 0
                ):
                    val = dist[u] + d(c, P[v % k]) + (W[u][v] if v - u >= 2 else 0.0)
                    if val < dist.get(v, math.inf):
                        dist[v] = val
        best = min(best, dist.get(s0 + k, math.inf))
    del itertools
    return hull + best


@claim("YY-kirsanov", "YY §1", "13-gon + center: LP optimum strictly below the MWT weight (gap just above 1)")
def kirsanov() -> ClaimResult:
    """The (1.2) LP over the empty triangles of :func:`geometry.named.polygon_center`
    ``(13)``, certified exactly (its value is an exact sum of square roots), against the MWT
    from HiGHS' integer program over the same model (``mip_rel_gap = 0``) and the star DP
    cross-check (:func:`star_dp_mwt`).  (:func:`formulations.mwt.solve_mwt` refuses these
    rational coordinates: their common denominator needs 116 bits.)"""
    from formulations.formulation2 import formulation2
    from formulations.model import solve_mip
    from geometry.named import polygon_center

    A = polygon_center(13)
    T = triangle_lp(A)
    S = formulation2(A, fine=True, form="cocircuit")
    model = from_system(S)
    cost, _ = yy_costs(A, [tuple(int(v) for v in t) for t in S.labels], hull_edges(A))  # type: ignore[attr-defined]
    sol = solve_mip(model, cost.values)
    mwt_tris = [tuple(int(v) for v in S.labels[j]) for j in range(len(S.labels)) if sol.x[j] > 0.5]  # type: ignore[attr-defined]
    mwt = form_value({e: Fraction(1) for e in _tri_edges(mwt_tris)}, A)
    star = star_dp_mwt(A)
    lp = T.lp.value
    below = bool(T.lp.optimal and lp is not None and (lp - mwt).sign() < 0)
    verdict: Verdict = "verified" if below else "refuted"
    vals = sorted({q(v) for v in T.lp.x.values()})
    numbers: dict[str, Any] = {
        "lp_value": float(lp) if lp is not None else None,
        "mwt_weight": float(mwt),
        "star_dp_weight": star,
        "ratio": float(mwt) / float(lp) if lp else None,
        "lp_fractional": not T.integral,
        "lp_values": vals,
        "lp_support": len(T.lp.x),
        "empty_triangles": len(T.tris),
        "lp_exact": str(lp) if lp is not None else None,
    }
    witness = {"center": 0, "lp": T.witness(), "mwt": [list(t) for t in mwt_tris]}
    cert = make_certificate("YY-kirsanov", verdict, config_from(A), witness, numbers)
    return ClaimResult("YY-kirsanov", "", verdict, numbers, [A.name], cert)


# ====================================================================== YY-forced / YY-prop41
FORCED_INSTANCES = ((20, 1), (30, 2), (40, 3))
"""Random uniform instances certified exactly (the exact basis re-solution of the LP over
all empty triangles grows with ``C(n, 2)`` rows; n = 40 takes seconds)."""


@dataclass
class ForcedData:
    """Skeleton, certified LP and solver output of one instance (cached)."""

    A: PointConfiguration
    T: TriangleLP
    unique: bool
    rule_in: dict[str, list[Edge]]
    out: list[Edge]
    faces_with_holes: int
    solver_weight: float


_FORCED_CACHE: dict[tuple[int, int, str], ForcedData] = {}


def forced_data(A: PointConfiguration) -> ForcedData:
    """Run the heuristics (:func:`formulations.mwt.mwt_skeleton`), the pipeline
    (:func:`formulations.mwt.solve_mwt`) and the certified LP with uniqueness."""
    from formulations.mwt import mwt_skeleton, solve_mwt

    key = (A.n, hash(A.points), A.name)
    got = _FORCED_CACHE.get(key)
    if got is not None:
        return got
    _, _, S = mwt_skeleton(A)
    edges = [tuple(sorted(int(v) for v in e)) for e in S.edges.tolist()]
    rule_in = {r: sorted(edges[i] for i in np.flatnonzero(m)) for r, m in S.rule_in.items() if np.any(m)}
    alive = {edges[i] for i in np.flatnonzero(S.alive)}
    out = sorted(e for e in ((i, j) for i in range(A.n) for j in range(i + 1, A.n)) if e not in alive)
    res = solve_mwt(A)
    T = triangle_lp(A)
    unique = bool(T.lp.optimal and make_unique(A, T))
    data = ForcedData(A, T, unique, rule_in, out, int(res["faces_with_holes"]), float(res["weight"]))  # type: ignore[arg-type]
    _FORCED_CACHE[key] = data
    return data


def _forced_instances() -> list[ForcedData]:
    return [forced_data(rnd(n, seed)) for n, seed in FORCED_INSTANCES]


FLOAT_INSTANCES = ((60, 4), (100, 5))
"""Larger instances checked in floating point only (HiGHS' LP over all empty triangles,
:func:`formulations.mwt.plain_mwt`): listed in the numbers, not in the certificate."""
_FLOAT_CACHE: dict[tuple[int, int], dict[str, Any]] = {}


def float_check(n: int, seed: int) -> dict[str, Any]:
    """HiGHS' LP optimum (floats) against the skeleton and :func:`formulations.mwt.solve_mwt`."""
    from formulations.mwt import mwt_skeleton, plain_mwt, solve_mwt

    got = _FLOAT_CACHE.get((n, seed))
    if got is not None:
        return got
    A = rnd(n, seed)
    r = plain_mwt(A, lp_only=True)
    s = solve_mwt(A)
    _, _, S = mwt_skeleton(A)
    edges = [tuple(sorted(int(v) for v in e)) for e in S.edges.tolist()]
    fixed_in = {edges[i] for i in np.flatnonzero(S.fixed_in)}
    alive = {edges[i] for i in np.flatnonzero(S.alive)}
    lp_tris = {tuple(sorted(t)) for t in r.get("triangulation") or []}
    mwt_tris = {tuple(sorted(int(v) for v in t)) for t in s["triangulation"]}
    E = _tri_edges(sorted(lp_tris))
    out = {
        "n": n,
        "seed": seed,
        "lp_integral": bool(r["lp_integral"]),
        "lp_is_solver_mwt": lp_tris == mwt_tris,
        "in_weight_1": fixed_in <= E,
        "out_weight_0": all(e in alive for e in E),
        "faces_with_holes": int(s["faces_with_holes"]),
        "columns": int(r["columns"]),
        "guarantee": "float (HiGHS), not certified",
    }
    _FLOAT_CACHE[(n, seed)] = out
    return out


@claim(
    "YY-forced",
    "YY §4 Lemmas 4.1, 4.2",
    "edges proved in (beta, YXY, maximality) get LP weight 1, edges proved out (diamond, independence, LMT) weight 0, in every optimal LP solution",
)
def forced() -> ClaimResult:
    """Skeleton of :func:`formulations.mwt.mwt_skeleton` against the unique certified LP
    optimum (strictly complementary duals, :func:`make_unique`): it is a triangulation, so
    every edge has weight 0 or 1 in every optimal solution."""
    configs: list[dict[str, Any]] = []
    ws: list[dict[str, Any]] = []
    per: list[dict[str, Any]] = []
    ok: list[bool] = []
    for D in _forced_instances():
        sup = _tri_edges(D.T.support)
        fixed_in = {e for es in D.rule_in.values() for e in es}
        good_in = fixed_in <= sup
        good_out = not (set(D.out) & sup)
        holds = D.unique and D.T.integral and good_in and good_out
        ok.append(holds)
        configs.append(config_from(D.A))
        ws.append(
            {
                "lp": D.T.witness(),
                "rule_in": {r: [list(e) for e in es] for r, es in D.rule_in.items()},
                "out": [list(e) for e in D.out],
            }
        )
        per.append(
            {
                "n": D.A.n,
                "unique_optimum": D.unique,
                "integral": D.T.integral,
                "fixed_in": {r: len(es) for r, es in D.rule_in.items()},
                "fixed_out": len(D.out),
                "in_weight_1": good_in,
                "out_weight_0": good_out,
                "lp_value": float(D.T.lp.value) if D.T.lp.value is not None else None,
                "solver_weight": D.solver_weight,
            }
        )
    verdict: Verdict = "holds-on-instances" if all(ok) else "inconclusive"
    numbers: dict[str, Any] = {
        "instances": per,
        "fixed_in": sum(sum(r["fixed_in"].values()) for r in per),
        "fixed_out": sum(p["fixed_out"] for p in per),
        "float_checks": [float_check(n, seed) for n, seed in FLOAT_INSTANCES],
    }
    reason = (
        "exact certificates for n = 20, 30, 40; n = 60, 100 checked in floating point only (numbers: "
        "float_checks): the exact basis re-solution grows with the C(n, 2) rows (n = 60 takes ~30 s, "
        "n = 200 is beyond the catalog's budget)"
    )
    if not all(ok):
        reason = "an LP optimum could not be certified unique and integral on some instance; " + reason
    cert = make_certificate("YY-forced", verdict, configs, {"instances": ws}, numbers)
    return ClaimResult("YY-forced", "", verdict, numbers, [c["name"] for c in configs], cert, reason=reason)


@claim(
    "YY-prop41",
    "YY §4 Prop. 4.1",
    "if the heuristics' edges leave only empty faces, every optimal extreme point of the LP is a triangulation",
)
def prop41() -> ClaimResult:
    """Instances solved by the heuristics (no face with points inside, i.e. the proved
    edges connect all points): the certified LP optimum is unique and a triangulation."""
    configs: list[dict[str, Any]] = []
    ws: list[dict[str, Any]] = []
    per: list[dict[str, Any]] = []
    ok: list[bool] = []
    for D in _forced_instances():
        fixed_in = sorted({e for es in D.rule_in.values() for e in es})
        applicable = D.faces_with_holes == 0
        holds = (not applicable) or (D.unique and D.T.integral)
        ok.append(holds)
        configs.append(config_from(D.A))
        ws.append({"lp": D.T.witness(), "skeleton": [list(e) for e in fixed_in], "applicable": applicable})
        per.append(
            {
                "n": D.A.n,
                "faces_with_holes": D.faces_with_holes,
                "applicable": applicable,
                "unique_optimum": D.unique,
                "triangulation": D.T.integral,
                "skeleton_edges": len(fixed_in),
            }
        )
    n_app = sum(p["applicable"] for p in per)
    verdict: Verdict = ("holds-on-instances" if all(ok) else "refuted") if n_app else "inconclusive"
    numbers: dict[str, Any] = {
        "instances": per,
        "applicable": n_app,
        "float_checks": [float_check(n, seed) for n, seed in FLOAT_INSTANCES],
    }
    cert = make_certificate("YY-prop41", verdict, configs, {"instances": ws}, numbers)
    reason = "" if n_app else "no instance was solved by the heuristics"
    return ClaimResult("YY-prop41", "", verdict, numbers, [c["name"] for c in configs], cert, reason=reason)


# ====================================================================== YY-circle
CIRCLE_RADIUS = 5 * 13 * 17 * 29
"""Integer points on the circle of this radius (324 of them) keep the coordinates small."""
CIRCLE_POINTS, CIRCLE_SEEDS = 49, (0, 1, 2, 3)


def circle_center(k: int, seed: int) -> PointConfiguration:
    """The center ``(0, 0)`` (point 0) and ``k`` random integer points of the circle of
    radius :data:`CIRCLE_RADIUS` (no two antipodal, so general position), by angle.

    >>> A = circle_center(6, seed=1)
    >>> A.n, A.points[0], A.in_general_position
    (7, (Fraction(0, 1), Fraction(0, 1)), True)
    """
    import random

    R = CIRCLE_RADIUS
    lat = []
    for x in range(-R, R + 1):
        y = math.isqrt(R * R - x * x)
        if y * y == R * R - x * x:
            lat.append((x, y))
            if y:
                lat.append((x, -y))
    rng = random.Random(seed)
    rng.shuffle(lat)
    chosen: list[tuple[int, int]] = []
    for p in lat:
        if (-p[0], -p[1]) not in chosen:
            chosen.append(p)
        if len(chosen) == k:
            break
    chosen.sort(key=lambda p: math.atan2(p[1], p[0]))
    return PointConfiguration([(0, 0), *chosen], name=f"circle-center:{k}:seed={seed}")


@claim(
    "YY-circle",
    "YY §1, footnote 3",
    "center + random points on a circle: solved by the LP but not by the LMT-skeleton heuristic",
    "exists",
)
def circle() -> ClaimResult:
    """The first seed whose heuristics (:func:`formulations.mwt.solve_mwt`: beta, YXY,
    mutual nearest neighbours, LMT with closure) leave a face with a point inside while the
    certified LP optimum is unique and a triangulation."""
    tried = []
    for seed in CIRCLE_SEEDS:
        A = circle_center(CIRCLE_POINTS, seed)
        D = forced_data(A)
        fails = D.faces_with_holes > 0
        solved = D.unique and D.T.integral
        tried.append({"seed": seed, "heuristics_fail": fails, "lp_solves": solved})
        if fails and solved:
            fixed_in = sorted({e for es in D.rule_in.values() for e in es})
            numbers: dict[str, Any] = {
                "n": A.n,
                "seed": seed,
                "faces_with_holes": D.faces_with_holes,
                "skeleton_edges": len(fixed_in),
                "center_edges_in_skeleton": sum(1 for e in fixed_in if 0 in e),
                "lp_value": float(D.T.lp.value or 0),
                "empty_triangles": len(D.T.tris),
                "mwt_center_degree": sum(1 for e in _tri_edges(D.T.support) if 0 in e),
                "tried": tried,
            }
            witness = {"center": 0, "lp": D.T.witness(), "skeleton": [list(e) for e in fixed_in]}
            cert = make_certificate("YY-circle", "verified", config_from(A), witness, numbers)
            return ClaimResult("YY-circle", "", "verified", numbers, [A.name], cert)
    return ClaimResult(
        "YY-circle",
        "",
        "inconclusive",
        {"tried": tried},
        [],
        {},
        reason=f"no seed in {CIRCLE_SEEDS} gave a heuristic failure solved by the LP",
    )
