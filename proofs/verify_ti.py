"""Verifier functions for the Tajima-Imai claims (independent exact code path).

Only :mod:`proofs.exact` and :mod:`proofs.certificate` are used here.
"""

from __future__ import annotations

import itertools
from fractions import Fraction
from typing import Any

from proofs import exact as X
from proofs.certificate import points_of, simplex_key, vector_from
from proofs.verifier import require, verifies


def check_odd_cycle_cut(P: list[X.Point], support: list[X.Simp], rhs: Fraction) -> None:
    """The support is an odd cycle of pairwise consecutive improperly intersecting
    d-simplices and ``rhs = (len - 1) / 2``: then the cut is valid for every triangulation
    (a triangulation is a stable set of the intersection graph)."""
    k = len(support)
    require(k % 2 == 1 and k >= 3, f"odd-cycle cut support has even length {k}")
    require(len(set(support)) == k, "odd-cycle cut support repeats a simplex")
    require(rhs == Fraction(k - 1, 2), f"odd-cycle cut of length {k} must have rhs {(k - 1) // 2}, got {rhs}")
    for a, b in zip(support, support[1:] + support[:1], strict=True):
        require(not X.properly_intersect(P, a, b), f"{list(a)} and {list(b)} do not intersect improperly: not a cycle of the intersection graph")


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


@verifies("TI-pentagon")
def verify_pentagon(cert: dict[str, Any]) -> str:
    """Witness: ``n_triangles``, ``n_triangulations``, ``n_fine_triangulations``,
    ``half_point`` (sparse vector), ``odd_cycle_cut`` {support, rhs},
    ``convex_polygon_cut`` {V, rhs}.  Everything is recomputed."""
    P = points_of(cert["configuration"])
    w = cert["witness"]
    S = X.d_simplices(P)
    require(len(S) == w["n_triangles"], f"the configuration has {len(S)} triangles, the certificate says {w['n_triangles']}")
    T = X.all_triangulations(P, S)
    require(len(T) == w["n_triangulations"], f"{len(T)} triangulations, the certificate says {w['n_triangulations']}")
    E = [s for s in S if X.is_empty(P, s)]
    TF = X.all_triangulations(P, E)
    require(len(TF) == w["n_fine_triangulations"], f"{len(TF)} fine triangulations, the certificate says {w['n_fine_triangulations']}")
    x = vector_from(w["half_point"], "half_point")
    rows = X.p2_rows(P, S)
    bad = [r for r in rows if not X.satisfied(r, x)]
    require(not bad, f"the half point violates {len(bad)} rows of Formulation 2")
    vertex = X.is_vertex(rows, x, S)
    require(vertex == w["is_vertex"], f"vertex check gives {vertex}, the certificate says {w['is_vertex']}")
    cut = w["odd_cycle_cut"]
    support = [simplex_key(s) for s in cut["support"]]
    rhs = X.parse_rational(cut["rhs"], "odd_cycle_cut.rhs")
    check_odd_cycle_cut(P, support, rhs)
    lhs = sum((x.get(s, Fraction(0)) for s in support), Fraction(0))
    require(lhs > rhs, f"the odd-cycle cut is not violated: {lhs} <= {rhs}")
    cp = w["convex_polygon_cut"]
    V = sorted(int(i) for i in cp["V"])
    M = convex_polygon_cut_rhs(P, V)
    require(M == int(cp["rhs"]), f"convex polygon cut rhs should be {M}")
    lhs2 = sum((v for s, v in x.items() if set(s) <= set(V)), Fraction(0))
    require(lhs2 <= M, f"the convex polygon cut is violated: {lhs2} > {M}")
    return (
        f"{len(S)} triangles, {len(T)} triangulations ({len(TF)} fine); half point in P2"
        f"{' and a vertex' if vertex else ''}; odd-cycle cut {lhs} > {rhs}; convex polygon cut {lhs2} <= {M}"
    )
