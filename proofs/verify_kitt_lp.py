"""Verifier functions of the KITT optimization claims (``KITT-ellipse``, ``KITT-nt``,
``KITT-prop4``), on the independent exact path.

Only :mod:`proofs.exact`, :mod:`proofs.certificate`, :mod:`proofs.verify_lp`,
:mod:`proofs.verify_kitt` and the standard library are used; imported (and so registered)
by :mod:`proofs.verifier`.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from fractions import Fraction
from typing import Any

from geometry.errors import MalformedCertificate
from proofs import exact as X  # noqa: N812 (the checker module, as in verify_search)
from proofs.certificate import points_of
from proofs.strict import flag, indices, label
from proofs.verifier import note_all, require, verifies
from proofs.verify_kitt import (
    Edge,
    Plane,
    _instances,
    _same,
    bits,
    convex_polygon_cut,
    convex_position_subsets,
    independent_sets,
    maximal_cliques,
    odd_cycle_ok,
)
from proofs.verify_lp import Lengths, LPRow, add_form, check_lp_optimum, form_str, parse_lp

_ZERO = Fraction(0)
_ONE = Fraction(1)


# ====================================================================== KITT-ellipse
def _edge_key(v: Any, where: str) -> Edge:
    if not isinstance(v, list) or len(v) != 2:
        raise MalformedCertificate(f"{where}: an edge is a pair [i, j], got {v!r}")
    a, b = label(v, None, where, 2)
    return (a, b)


def edge_lp_row(G: Plane, key: Any, where: str) -> tuple[tuple[Any, ...], LPRow]:
    """Regenerate one row of the edge LP from its key and check it is a valid member of
    its family: ``["crossing", e, f]`` (e, f cross: ``x_e + x_f <= 1``), ``["sum"]``
    (``sum x = M``), ``["clique", edges]`` (pairwise crossing: ``x(K) <= 1``),
    ``["odd-cycle", edges]`` (consecutive ones cross, odd length: ``x(C) <= (|C|-1)/2``),
    ``["polygon", points]`` (convex position: KITT Thm. 1's cut, :func:`convex_polygon_cut`)."""
    if not isinstance(key, list) or not key or not isinstance(key[0], str):
        raise MalformedCertificate(f"{where}: bad row key {key!r}")
    kind = key[0]
    if kind == "sum":
        return ("sum",), ({e: _ONE for e in G.edges}, "==", Fraction(G.M))
    if kind == "crossing":
        e, f = _edge_key(key[1], where), _edge_key(key[2], where)
        m = G.mask([e, f], where)
        require(not G.is_independent(m), f"{where}: {list(e)} and {list(f)} do not cross")
        return ("crossing", e, f), ({e: _ONE, f: _ONE}, "<=", _ONE)
    if kind in ("clique", "odd-cycle"):
        es = [_edge_key(v, where) for v in key[1]]
        G.mask(es, where)
        require(len(set(es)) == len(es) >= 3, f"{where}: a {kind} needs >= 3 distinct edges")
        if kind == "clique":
            ok = all(X.segments_cross(G.P, a, b) for a, b in itertools.combinations(es, 2))
            require(ok, f"{where}: the clique's edges do not pairwise cross")
            rhs = _ONE
        else:
            require(len(es) % 2 == 1, f"{where}: the cycle has even length")
            ok = all(X.segments_cross(G.P, a, b) for a, b in zip(es, es[1:] + es[:1], strict=True))
            require(ok, f"{where}: consecutive edges of the cycle do not cross")
            rhs = Fraction((len(es) - 1) // 2)
        return (kind, tuple(sorted(es))), ({e: _ONE for e in es}, "<=", rhs)
    if kind == "polygon":
        poly = list(indices(key[1], len(G.P), where))
        sub = [G.P[i] for i in poly]
        h = X.plane_hull(sub)
        require(len(h) == len(poly) >= 3, f"{where}: {poly} is not in convex position")
        order = [poly[i] for i in h]
        sup, m, _ = convex_polygon_cut(G, order)
        return ("polygon", tuple(sorted(poly))), ({e: _ONE for e in G.edges_of(sup)}, "<=", Fraction(m))
    raise MalformedCertificate(f"{where}: unknown row kind {kind!r}")


def check_cut_polytope(
    G: Plane, xv: dict[Edge, Fraction], families: Sequence[str], cardinality: bool, where: str
) -> None:
    """``x`` lies in ``P_rel`` (+ ``sum x = M``) with every inequality of the families:
    all maximal cliques (Bron-Kerbosch), every odd cycle (exact separation,
    :func:`odd_cycle_ok`), every convex polygon cut (all subsets in convex position)."""
    x = [xv.get(e, _ZERO) for e in G.edges]
    require(all(0 <= v <= 1 for v in x), f"{where}: x is not in [0, 1]")
    for a in range(G.N):
        for b in bits(G.cross[a]):
            require(
                x[a] + x[b] <= 1, f"{where}: crossing pair {list(G.edges[a])}, {list(G.edges[b])} violated"
            )
    if cardinality:
        require(sum(x, _ZERO) == G.M, f"{where}: sum x != M = {G.M}")
    if "clique" in families:
        for c in maximal_cliques(G.cross, (1 << G.N) - 1):
            require(sum((x[j] for j in bits(c)), _ZERO) <= 1, f"{where}: a clique inequality is violated")
    if "odd-cycle" in families:
        require(odd_cycle_ok(G.cross, x), f"{where}: an odd-cycle inequality is violated")
    if "convex-polygon" in families:
        for poly in convex_position_subsets(G.P, 3):
            sup, m, _ = convex_polygon_cut(G, poly)
            require(
                sum((x[j] for j in bits(sup)), _ZERO) <= m,
                f"{where}: the convex polygon cut of {list(poly)} is violated",
            )


def check_cut_lp_below_triangulations(
    P: Sequence[X.Point], w: dict[str, Any]
) -> tuple[dict[Any, Fraction], list[str], int, Lengths]:
    """The common core of the cut-LP certificates (``KITT-ellipse``, the search's
    ``edge-cuts-integral``).  Witness: ``edges``, ``lp`` {``x``, ``duals``},
    ``n_triangulations``.

    ``x`` lies in ``P_rel ∩ {sum x = M}`` with every clique, odd-cycle and convex polygon
    cut (:func:`check_cut_polytope`); every dual row is a valid member of its family
    (:func:`edge_lp_row`) and the duals prove ``x`` optimal for the lengths
    (:func:`check_lp_optimum`); ``x`` is fractional; its value is strictly below the weight
    of every triangulation (the recomputed non-crossing sets of ``M`` edges), exactly.
    Returns ``(value form, fractional values, number of triangulations, lengths)``.
    """
    G = Plane(P)
    G.check_edges(w["edges"])
    rows: dict[Any, LPRow] = {}

    def row(k: Any) -> Any:
        key, r = edge_lp_row(G, k, "dual row")
        rows[key] = r
        return key

    x, duals = parse_lp(w["lp"], lambda k: _edge_key(k, "x"), row, "lp")
    check_cut_polytope(G, x, ("clique", "odd-cycle", "convex-polygon"), True, "optimum")
    L = Lengths(P)
    cost = {e: {e: _ONE} for e in G.edges}
    value = check_lp_optimum(L, rows, G.edges, cost, {e: _ONE for e in G.edges}, x, duals, where="cut LP")
    frac = sorted(str(v) for v in set(x.values()) if v.denominator != 1)
    require(bool(frac), "the optimum is integral")
    tris = independent_sets(G.cross, (1 << G.N) - 1, G.M)
    _same(len(tris), w["n_triangulations"], "triangulations")
    for T in tris:
        d = dict(value)
        for e in G.edges_of(T):
            add_form(d, {e: _ONE}, -_ONE)
        require(L.sign(d) < 0, f"the LP value is not below the weight of the triangulation {G.edges_of(T)}")
    return value, frac, len(tris), L


@verifies("KITT-ellipse", proves="verified")
def verify_ellipse(cert: dict[str, Any]) -> str:
    """Witness: ``ratio``, ``edges``, ``lp`` {``x``, ``duals``}, ``n_triangulations``.

    Checks: the 8 points lie on ``x^2 + (y/ratio)^2 = 1`` in convex position; ``x`` is in
    the polytope ``P_rel ∩ {sum x = M}`` with all clique, odd-cycle and convex polygon
    cuts (:func:`check_cut_polytope`); every dual row is a valid member of its family
    (:func:`edge_lp_row`) and the duals prove ``x`` optimal for the lengths
    (:func:`check_lp_optimum`); ``x`` is fractional; its value is strictly below the weight
    of every triangulation (the recomputed non-crossing sets of ``M`` diagonals), exactly.
    """
    P = points_of(cert["configuration"])
    w = cert["witness"]
    ratio = X.parse_rational(w["ratio"], "ratio")
    require(
        ratio == Fraction(3, 4), f"KITT Fig. 4's ellipse has the axis ratio 3/4, the certificate says {ratio}"
    )
    require(
        all(p[0] ** 2 + (p[1] / ratio) ** 2 == 1 for p in P),
        f"the points are not on the ellipse of axis ratio {ratio}",
    )
    ts = w["t"]
    require(isinstance(ts, list) and len(ts) == len(P), "one parameter t per point")
    for k, (t_text, p) in enumerate(zip(ts, P, strict=True)):
        t = X.parse_rational(t_text, f"t {k}")
        want = ((1 - t * t) / (1 + t * t), ratio * 2 * t / (1 + t * t))
        require(p == want, f"point {k} is not the point of parameter t = {t} on the ellipse")
    require(len(X.plane_hull(P)) == len(P) == 8, "not 8 points in convex position")
    value, frac, n_tris, L = check_cut_lp_below_triangulations(P, w)
    return (
        f"fractional optimum (values {', '.join(frac)}) of the cut LP, value {form_str(value, L)}, strictly below "
        f"all {n_tris} triangulations; optimality by exact duals"
    )


# ====================================================================== KITT-nt / KITT-prop4
@verifies("KITT-nt", proves="holds-on-instances")
def verify_nt(cert: dict[str, Any]) -> str:
    """Witness per instance: ``U``, ``edges``, ``packing`` {``x``, ``duals``} (duals on
    crossing rows), ``mwt`` (a (1.2) LP certificate, :func:`proofs.verify_yy.check_mwt`).

    Checks: ``U`` exceeds every coordinate's length; ``x`` is in ``P_rel`` and optimal for
    ``max sum (U - |e|) x_e`` (:func:`check_lp_optimum` on ``min sum (|e| - U) x_e``); ``x``
    is half-integral; the (1.2) certificate proves a triangulation ``T`` is an MWT.  All
    weights ``U - |e|`` are positive, so an optimal stable set is maximal -- a
    triangulation, of value ``U M - |T|`` -- hence ``T``'s coordinates form an optimal
    integer solution; it must contain every edge with ``x_e = 1`` and none with ``x_e = 0``.
    """
    from proofs.verify_lp import TriangleLP, check_mwt, edges_of

    halves = 0
    for k, (P, w) in enumerate(_instances(cert)):
        G = Plane(P, f"instance {k}")
        G.check_edges(w["edges"], f"instance {k}")
        U = X.parse_rational(w["U"], "U")
        require(
            U > 0 and all(X.sq_dist(P, *e) < U * U for e in G.edges),
            f"instance {k}: U is not above every length",
        )
        rows: dict[Any, LPRow] = {}

        def row(key: Any, G: Plane = G, rows: dict[Any, LPRow] = rows) -> Any:
            kk, r = edge_lp_row(G, key, "packing dual")
            require(kk[0] == "crossing", "the packing LP has crossing rows only")
            rows[kk] = r
            return kk

        x, duals = parse_lp(w["packing"], lambda e: _edge_key(e, "x"), row, f"instance {k} packing")
        check_cut_polytope(G, x, (), False, f"instance {k} packing")
        cost = {e: {e: _ONE, (): -U} for e in G.edges}
        check_lp_optimum(
            Lengths(P),
            rows,
            G.edges,
            cost,
            {e: _ONE for e in G.edges},
            x,
            duals,
            where=f"instance {k} packing",
        )
        require(
            all(v in (Fraction(1, 2), _ONE) for v in x.values()),
            f"instance {k}: the packing optimum is not half-integral",
        )
        halves += sum(1 for v in x.values() if v == Fraction(1, 2))
        T = TriangleLP(P, f"instance {k}")
        _, support = check_mwt(T, w["mwt"], f"instance {k} MWT", unique=False)
        mwt = edges_of(support)
        for e in G.edges:
            v = x.get(e, _ZERO)
            require(
                not (v == 1 and e not in mwt) and not (v == 0 and e in mwt),
                f"instance {k}: x_{list(e)} = {v} disagrees with the MWT",
            )
    return f"half-integral packing optima ({halves} halves) agree with an MWT on their integral coordinates, {len(cert['configurations'])} instances"


@verifies("KITT-prop4", proves="holds-on-instances")
def verify_prop4(cert: dict[str, Any]) -> str:
    """Witness per instance: ``cases`` {``U``, ``triangulation``, and when true ``packing``
    (the edges the packing problem returned) and ``lp`` (a (1.2) certificate over the empty
    triangles whose edges are all shorter than ``U``)}.

    For each applicable case: the packing edges are a triangulation (``3n - 3 - h``
    pairwise non-crossing edges, all shorter than ``U``), and the restricted LP's optimum
    -- optimal over all fractional triangulations with such triangles, hence over the
    triangulations using only edges shorter than ``U`` -- is a triangulation with exactly
    these edges.  (That the packing IP returned them is the hypothesis; it is not
    re-solved.)
    """
    from proofs.verify_lp import TriangleLP, check_mwt, edges_of

    n_ok = 0
    for k, (P, w) in enumerate(_instances(cert)):
        T: TriangleLP | None = None
        for j, c in enumerate(w["cases"]):
            if not flag(c["triangulation"], "triangulation"):
                continue
            U = X.parse_rational(c["U"], "U")
            T = T or TriangleLP(P, f"instance {k}")
            S = {_edge_key(e, "packing") for e in c["packing"]}
            n = len(P)
            require(len(S) == 3 * n - 3 - len(T.hull), f"instance {k}: the packing edges are not 3n - 3 - h")
            require(
                all(X.sq_dist(P, *e) < U * U for e in S),
                f"instance {k}: a packing edge is not shorter than U",
            )
            require(
                all(
                    not X.segments_cross(P, a, b)
                    for a, b in itertools.combinations(sorted(S), 2)
                    if len(set(a) | set(b)) == 4
                ),
                f"instance {k}: the packing edges cross",
            )
            short = [
                t
                for t in T.empty_triangles()
                if all(X.sq_dist(P, *e) < U * U for e in itertools.combinations(t, 2))
            ]
            _, support = check_mwt(T, c["lp"], f"instance {k}, U = {c['U']}", unique=False, tris=short)
            require(
                edges_of(support) == S,
                f"instance {k}: the restricted MWT differs from the packing triangulation",
            )
            note_all(
                f"instances.{k}.cases.{j}",
                {"packing_edges": len(S), "restricted_triangles": len(short), "restricted_mwt_equal": True},
            )
            n_ok += 1
    require(n_ok > 0, "no case where the packing problem returned a triangulation")
    return f"{n_ok} packing triangulations are the MWT among triangulations with edges shorter than U"
