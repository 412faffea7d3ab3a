"""The Kyoda-Imai-Takeuchi-Tajima claims of ``shared/CLAIMS.md`` (ids ``KITT-*``).

Every check settles its claim with the main code -- :mod:`polytopes.edge` (edge graph,
``P_rel``, ``P_ind``, ``P_max``), :mod:`polytopes.cuts` (clique, odd-cycle and convex
polygon cuts, Prop. 2 faces), :mod:`polytopes.polytope` (exact vertices, ranks, LPs),
:mod:`formulations.model` / :mod:`formulations.certify` (HiGHS with exact basis
re-solution) and :mod:`formulations.mwt` -- and returns a certificate that
:mod:`proofs.verify_kitt` re-checks through :mod:`proofs.exact` alone.

Conventions: edge coordinates are the non-hull pairs ``(i, j)``, ``i < j``, in
lexicographic order (hull edges cross nothing and are in every triangulation), so
``M = 3n - 3 - 2h``.  Random instances are seeded integer points in ``[0, 1000)^2`` in
general position.

References
----------
.. [KITT] Y. Kyoda, K. Imai, F. Takeuchi, A. Tajima, A branch-and-cut approach for minimum
   weight triangulation, ISAAC 1997, LNCS 1350, 384-393.
"""

from __future__ import annotations

import random
from collections.abc import Sequence
from fractions import Fraction
from typing import Any

import numpy as np

from geometry.configuration import PointConfiguration
from geometry.named import convex_polygon, random_planar
from polytopes.cuts import convex_polygon_cuts, convex_polygon_face, prop2_facet_criterion
from polytopes.edge import EdgeGraph, P_ind, edge_graph, independent_sets
from polytopes.polytope import exact_rank as _exact_rank
from proofs.catalog import claim
from proofs.certificate import config_from, make_certificate, q
from proofs.result import ClaimResult, Verdict

BOUND = 1000
"""Coordinate range of the random instances."""


def rnd(n: int, seed: int = 0) -> PointConfiguration:
    """Seeded random planar instance in ``[0, BOUND)^2``, no three points collinear."""
    return random_planar(n, seed=seed, bound=BOUND)


def exact_rank(rows: Sequence[Sequence[int]] | Sequence[Sequence[Fraction]]) -> int:
    """:func:`polytopes.polytope.exact_rank` on integer or rational rows."""
    return _exact_rank([[Fraction(v) for v in r] for r in rows])


def _holds(flags: Sequence[bool]) -> Verdict:
    return "holds-on-instances" if all(flags) else "refuted"


def _masks_to_vectors(masks: Sequence[int], N: int) -> list[tuple[int, ...]]:
    return [tuple(m >> j & 1 for j in range(N)) for m in masks]


def _maximal(G: EdgeGraph, masks: Sequence[int]) -> list[int]:
    """The inclusion-maximal independent sets among ``masks`` (all independent sets)."""
    adj = [sum(1 << j for j in nb) for nb in G.adjacency]
    N = len(G.labels)
    return [m for m in masks if all(m >> j & 1 or adj[j] & m for j in range(N))]


# ====================================================================== KITT-pmax-face
PMAX_INSTANCES = ((5, 0), (6, 0), (6, 1), (7, 0), (7, 1), (8, 0), (8, 1))


@claim("KITT-pmax-face", "KITT §5", "sum x <= M is valid for P_ind and P_ind ∩ {sum x = M} = P_max")
def pmax_face() -> ClaimResult:
    """Enumerate ``P_ind``'s vertices (the independent sets, :func:`polytopes.edge.
    independent_sets`); the face of ``sum x <= M`` is the hull of the sets with ``M``
    edges; compare with the maximal sets and with ``P_max`` (and, for n <= 6, with
    :meth:`Polytope.face` on ``P_ind``)."""
    from geometry.enumeration import count_triangulations
    from polytopes.edge import P_max

    configs, ws, per, ok = [], [], [], []
    for n, seed in PMAX_INSTANCES:
        A = rnd(n, seed)
        G = edge_graph(A)
        N = len(G.labels)
        S = independent_sets(G)
        sizes = [m.bit_count() for m in S]
        top = [m for m in S if m.bit_count() == G.M]
        maximal = _maximal(G, S)
        pmax = set(P_max(A).vertices)
        face = {tuple(Fraction(b) for b in v) for v in _masks_to_vectors(top, N)}
        n_tri = count_triangulations(A, fine=True)
        holds = (
            max(sizes) <= G.M
            and face == pmax
            and all(m.bit_count() == G.M for m in maximal)
            and len(top) == n_tri
        )
        if n <= 6:
            F = P_ind(A).face(G.sum_constraint(equality=False))
            holds = holds and F.valid and set(F.vertices) == pmax
        ok.append(holds)
        configs.append(config_from(A))
        ws.append(
            {
                "n_edges": N,
                "n_crossing_pairs": G.graph.number_of_edges(),
                "M": G.M,
                "n_independent_sets": len(S),
                "n_maximum": len(top),
                "n_maximal": len(maximal),
            }
        )
        per.append(
            {
                "n": n,
                "seed": seed,
                "edges": N,
                "M": G.M,
                "independent_sets": len(S),
                "maximum": len(top),
                "maximal": len(maximal),
                "triangulations": n_tri,
                "holds": holds,
            }
        )
    verdict = _holds(ok)
    numbers: dict[str, Any] = {
        "instances": per,
        "independent_sets": sum(p["independent_sets"] for p in per),
        "triangulations": sum(p["triangulations"] for p in per),
    }
    cert = make_certificate("KITT-pmax-face", verdict, configs, {"instances": ws}, numbers)
    return ClaimResult("KITT-pmax-face", "", verdict, numbers, [c["name"] for c in configs], cert)


# ====================================================================== KITT-thm1
THM1_INSTANCES = ((7, 0), (8, 0), (8, 1), (9, 0), (9, 1))


@claim("KITT-thm1", "KITT §3.1 Thm. 1", "convex polygon cuts are valid for every triangulation")
def thm1() -> ClaimResult:
    """Every nontrivial convex polygon cut (:func:`polytopes.cuts.convex_polygon_cuts`)
    against every triangulation (the independent sets with ``M`` edges)."""
    configs, ws, per, ok = [], [], [], []
    for n, seed in THM1_INSTANCES:
        A = rnd(n, seed)
        G = edge_graph(A)
        tris = independent_sets(G, G.M)
        cuts = list(convex_polygon_cuts(G))
        violated = tight = 0
        for c in cuts:
            sup = sum(1 << G.index[lab] for lab, _ in c.terms)
            best = max((t & sup).bit_count() for t in tris)
            violated += best > c.rhs
            tight += best == c.rhs
        ok.append(violated == 0)
        configs.append(config_from(A))
        ws.append({"cuts": [[list(c.support), int(c.rhs)] for c in cuts], "n_triangulations": len(tris)})
        per.append(
            {
                "n": n,
                "seed": seed,
                "cuts": len(cuts),
                "triangulations": len(tris),
                "violated": violated,
                "tight": tight,
                "interior_point_cuts": sum(1 for c in cuts if len(c.terms) and _has_interior(G, c.support)),
            }
        )
    verdict = _holds(ok)
    numbers: dict[str, Any] = {
        "cuts": sum(p["cuts"] for p in per),
        "violated": sum(p["violated"] for p in per),
        "tight": sum(p["tight"] for p in per),
        "instances": per,
    }
    cert = make_certificate("KITT-thm1", verdict, configs, {"instances": ws}, numbers)
    return ClaimResult("KITT-thm1", "", verdict, numbers, [c["name"] for c in configs], cert)


def _has_interior(G: EdgeGraph, polygon: Sequence[int]) -> bool:
    from polytopes.cuts import convex_regions

    for R in convex_regions(G.A, len(polygon), len(polygon), polygon):
        if set(R.polygon) == set(polygon):
            return bool(R.interior)
    return False


# ====================================================================== KITT-prop2 / cor3
def _faces(
    A: PointConfiguration, polygons: Sequence[Sequence[int]], rng: random.Random
) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """Decide every polygon face of ``P_ind`` and compare with
    :func:`polytopes.cuts.prop2_facet_criterion`; witnesses for the verifier.

    The tight vertices of the face ``x(E_m) = m - 3`` are the independent sets with
    ``m - 3`` diagonals.  A facet is proved by ``N = dim P_ind`` affinely independent
    tight sets (:func:`_independent_points`, exact rank); a non-facet by an edge ``e``
    that no tight set contains (then the face lies in ``{x_e = 0}`` as well).  When the
    criterion and the face disagree, the exact rank of all tight sets decides.
    """
    G = edge_graph(A)
    N = len(G.labels)
    S = independent_sets(G)
    items, rows = [], []
    for poly in polygons:
        cut = convex_polygon_face(G, poly)
        dm = sum(1 << G.index[lab] for lab, _ in cut.terms)
        rhs = int(cut.rhs)
        tight = [m for m in S if (m & dm).bit_count() == rhs]
        crit, blocker = prop2_facet_criterion(G, poly)
        item: dict[str, Any] = {"polygon": list(cut.support)}
        pts = _independent_points(tight, N, rng) if crit else []
        if crit and len(pts) == N:
            facet, dim = True, N - 1
            item["points"] = pts
        elif not crit and blocker is not None and not any(m >> G.index[blocker] & 1 for m in tight):
            facet, dim = False, None
            item["edge"] = list(blocker)
        else:  # disagreement: the exact dimension of the face
            vecs = _masks_to_vectors(tight, N)
            dim = exact_rank([[a - b for a, b in zip(v, vecs[0], strict=True)] for v in vecs[1:]])
            facet = dim == N - 1
            if facet:
                item["points"] = _independent_points(tight, N, rng, exact=True)
            else:
                item["edge"] = list(blocker) if blocker is not None else None
        item["facet"] = facet
        items.append(item)
        rows.append(
            {
                "polygon": list(cut.support),
                "k": len(poly),
                "facet": facet,
                "criterion": crit,
                "agree": crit == facet,
                **({"face_dimension": dim} if dim is not None else {}),
            }
        )
    return items, rows


_P = (1 << 61) - 1


def _independent_points(tight: Sequence[int], N: int, rng: random.Random, exact: bool = False) -> list[int]:
    """Up to ``N`` affinely independent tight sets: greedy over a shuffled order with an
    echelon basis mod a prime (fast), the final choice re-checked by an exact rank; with
    ``exact`` the greedy uses exact ranks."""
    if not tight:
        return []
    order = list(tight)
    rng.shuffle(order)
    base = [order[0] >> j & 1 for j in range(N)]
    chosen = [order[0]]
    basis: dict[int, list[int]] = {}
    diffs: list[list[int]] = []
    for m in order[1:]:
        v = [(m >> j & 1) - base[j] for j in range(N)]
        if exact:
            if exact_rank([*diffs, v]) > len(diffs):
                diffs.append(v)
                chosen.append(m)
        else:
            w = [a % _P for a in v]
            for p, row in basis.items():
                if w[p]:
                    f = w[p]
                    w = [(a - f * b) % _P for a, b in zip(w, row, strict=True)]
            piv = next((j for j in range(N) if w[j]), None)
            if piv is None:
                continue
            inv = pow(w[piv], _P - 2, _P)
            w = [a * inv % _P for a in w]
            for p, row in basis.items():
                if row[piv]:
                    f = row[piv]
                    basis[p] = [(a - f * b) % _P for a, b in zip(row, w, strict=True)]
            basis[piv] = w
            diffs.append(v)
            chosen.append(m)
        if len(chosen) == N:
            break
    if len(chosen) == N and exact_rank(diffs) != N - 1:  # pragma: no cover - mod p rank <= exact rank
        return []
    return chosen


def _consecutive(polygon: Sequence[int], n: int) -> bool:
    pos = sorted(polygon)
    gaps = [(pos[(t + 1) % len(pos)] - pos[t]) % n or n for t in range(len(pos))]
    return sum(1 for g in gaps if g > 1) <= 1


def _adjacent_gaps(polygon: Sequence[int], n: int) -> bool:
    """The corrected criterion for a convex n-gon (from Prop. 2): the points outside the
    k-gon lie in the gaps of at most two sides, and two such sides share a vertex."""
    pos = sorted(polygon)
    k = len(pos)
    sides = [t for t in range(k) if ((pos[(t + 1) % k] - pos[t]) % n or n) > 1]
    return len(sides) <= 1 or (len(sides) == 2 and (sides[1] - sides[0]) % k in (1, k - 1))


PROP2_INSTANCES = ((7, 0), (7, 1), (8, 0))


@claim(
    "KITT-prop2",
    "KITT §5 Prop. 2",
    "the convex m-gon face is a facet iff no outside edge crosses every triangulation",
)
def prop2() -> ClaimResult:
    """Every convex sub-polygon (k >= 4) of random 7- and 8-point sets."""
    from polytopes.cuts import convex_regions

    rng = random.Random(2)
    configs, ws, per = [], [], []
    agree: list[bool] = []
    facets = others = 0
    for n, seed in PROP2_INSTANCES:
        A = rnd(n, seed)
        polys = [R.polygon for R in convex_regions(A, 4)]
        items, rows = _faces(A, polys, rng)
        agree.extend(r["agree"] for r in rows)
        f = sum(r["facet"] for r in rows)
        facets += f
        others += len(rows) - f
        configs.append(config_from(A))
        ws.append({"edges": [list(e) for e in edge_graph(A).labels], "polygons": items})
        per.append(
            {
                "n": n,
                "seed": seed,
                "polygons": len(rows),
                "facets": f,
                "non_facets": len(rows) - f,
                "disagreements": sum(not r["agree"] for r in rows),
            }
        )
    both = facets > 0 and others > 0
    verdict: Verdict = (
        "holds-on-instances" if all(agree) and both else ("refuted" if not all(agree) else "inconclusive")
    )
    numbers: dict[str, Any] = {
        "polygons": facets + others,
        "facets": facets,
        "non_facets": others,
        "disagreements": sum(not a for a in agree),
        "instances": per,
    }
    cert = make_certificate("KITT-prop2", verdict, configs, {"instances": ws}, numbers)
    reason = "" if both else "only one outcome of Prop. 2 occurred on the instances"
    return ClaimResult("KITT-prop2", "", verdict, numbers, [c["name"] for c in configs], cert, reason=reason)


@claim(
    "KITT-cor3",
    "KITT §5 Cor. 3",
    "in a convex n-gon the k-gon face is a facet iff the k points are consecutive",
)
def cor3() -> ClaimResult:
    """Every k-subset, k = 4..n, of the convex 6-, 7- and 8-gons: facet (exactly, as in
    KITT-prop2) against "consecutive" and against the criterion derived from Prop. 2
    (:func:`_adjacent_gaps`)."""
    import itertools

    rng = random.Random(3)
    configs, ws, per = [], [], []
    mismatches: list[dict[str, Any]] = []
    derived_ok = True
    for n in (6, 7, 8):
        A = convex_polygon(n)
        polys = [S for k in range(4, n + 1) for S in itertools.combinations(range(n), k)]
        items, rows = _faces(A, polys, rng)
        bad = 0
        for r in rows:
            r["consecutive"] = _consecutive(r["polygon"], n)
            derived_ok &= r["agree"] and r["facet"] == _adjacent_gaps(r["polygon"], n)
            if r["facet"] != r["consecutive"]:
                bad += 1
                if len(mismatches) < 12:
                    mismatches.append({"n": n, "polygon": r["polygon"], "facet": r["facet"]})
        configs.append(config_from(A))
        ws.append({"edges": [list(e) for e in edge_graph(A).labels], "polygons": items})
        per.append(
            {
                "n": n,
                "subsets": len(rows),
                "facets": sum(r["facet"] for r in rows),
                "consecutive": sum(r["consecutive"] for r in rows),
                "mismatches": bad,
            }
        )
    n_bad = sum(p["mismatches"] for p in per)
    verdict: Verdict = "refuted" if n_bad else "holds-on-instances"
    numbers: dict[str, Any] = {
        "subsets": sum(p["subsets"] for p in per),
        "facets": sum(p["facets"] for p in per),
        "mismatches": n_bad,
        "first_counterexamples": mismatches,
        "derived_criterion_holds": derived_ok,
        "instances": per,
    }
    cert = make_certificate("KITT-cor3", verdict, configs, {"instances": ws}, numbers)
    reason = (
        ""
        if not n_bad
        else f"{n_bad} non-consecutive k-subsets define facets, e.g. {mismatches[0]['polygon']} of the convex "
        f"{mismatches[0]['n']}-gon; by Prop. 2 the face is a facet iff the outside points lie in the gaps "
        "of at most two sides sharing a vertex (holds on all subsets: "
        f"{derived_ok})"
    )
    return ClaimResult("KITT-cor3", "", verdict, numbers, [c["name"] for c in configs], cert, reason=reason)


# ====================================================================== hexagon / heptagon
def _counts(G: EdgeGraph, polygon: bool) -> dict[str, int]:
    from polytopes.cuts import generate

    c = {
        "crossing": G.graph.number_of_edges(),
        "clique": len(list(generate("clique", G))),
        "odd_cycle": len(list(generate("odd-cycle", G))),
    }
    if polygon:
        c["convex_polygon"] = len(list(generate("convex-polygon", G)))
    return c


@claim(
    "KITT-hexagon",
    "KITT §3.1",
    "hexagon: clique + odd-cycle cuts leave fractional vertices; with convex polygon cuts P_rel = P_ind",
)
def hexagon() -> ClaimResult:
    """Exact vertex enumeration (cdd) of both cut polytopes of the convex hexagon."""
    from polytopes.edge import P_rel

    A = convex_polygon(6)
    G = edge_graph(A)
    basic = P_rel(A, ["clique", "odd-cycle"])
    full = P_rel(A, ["clique", "odd-cycle", "convex-polygon"])
    I1, I2 = basic.is_integral(), full.is_integral()
    pind = P_ind(A)
    equal = full.equals(pind)
    frac = sorted(I1.fractional_vertices)
    values = sorted({x for v in frac for x in v if x.denominator != 1})
    holds = bool(frac) and I2.integral and equal and len(full.vertices) == 45
    verdict: Verdict = "verified" if holds else "refuted"
    witness = {
        "edges": [list(e) for e in G.labels],
        "basic": {
            "counts": _counts(G, False),
            "n_vertices": len(basic.vertices),
            "fractional": [[q(x) for x in v] for v in frac],
        },
        "with_polygon_cuts": {"counts": _counts(G, True), "n_vertices": len(full.vertices)},
    }
    numbers: dict[str, Any] = {
        "basic_vertices": len(basic.vertices),
        "basic_fractional": len(frac),
        "fractional_values": [q(x) for x in values],
        "with_polygon_cuts_vertices": len(full.vertices),
        "with_polygon_cuts_integral": I2.integral,
        "equals_P_ind": equal,
        "P_ind_vertices": len(pind.vertices),
    }
    cert = make_certificate("KITT-hexagon", verdict, config_from(A), witness, numbers)
    return ClaimResult("KITT-hexagon", "", verdict, numbers, [A.name], cert)


def heptagon_fractional_vertices(tries: int = 30, seed: int = 1) -> tuple[list[tuple[Fraction, ...]], int]:
    """Fractional vertices of the heptagon's cut polytope, found by exact LPs (cdd).

    Full vertex enumeration is slow (thousands of vertices; lrs takes many minutes), so
    vertices are found as LP optima: each objective is the sum of the normals of 14 random
    cut rows with 2+ terms (its optimum tends to be tight on them) plus a small random
    tie-break.  Each fractional optimum is checked to be a vertex (tight constraints of
    full rank) and its images under the dihedral symmetries of the 7-gon (which map the
    cut system to itself) are added after the same check.
    """
    from polytopes.edge import P_rel

    A = convex_polygon(7)
    G = edge_graph(A)
    P = P_rel(A, ["clique", "odd-cycle", "convex-polygon"])
    rng = random.Random(seed)
    N = len(P.labels)
    cons = P.constraints
    big = [c for c in cons if sum(1 for a in c.coeffs if a) >= 2]

    def is_vertex(v: Sequence[Fraction]) -> bool:
        if any(k.value(v) > k.rhs for k in cons):
            return False
        return exact_rank([list(k.coeffs) for k in cons if k.value(v) == k.rhs]) == N

    found: set[tuple[Fraction, ...]] = set()
    for _ in range(tries):
        sub = rng.sample(big, 14)
        c = [sum(k.coeffs[j] for k in sub) * 1000 + rng.randint(0, 10) for j in range(N)]
        v = P.optimize(c, "max", method="cdd").vertex
        if v is None or all(x.denominator == 1 for x in v) or tuple(v) in found or not is_vertex(v):
            continue
        for r in range(7):
            for flip in (False, True):

                def img(i: int, r: int = r, flip: bool = flip) -> int:
                    return ((-i if flip else i) + r) % 7

                w = [Fraction(0)] * N
                for j, (a, b) in enumerate(G.labels):
                    e = tuple(sorted((img(a), img(b))))
                    w[G.index[e]] = v[j]
                if tuple(w) not in found and is_vertex(w):
                    found.add(tuple(w))
    return sorted(found), tries


@claim(
    "KITT-heptagon",
    "KITT §3.1",
    "heptagon: P_rel + clique + odd-cycle + convex polygon cuts still has fractional vertices",
)
def heptagon() -> ClaimResult:
    """Fractional vertices found by exact LPs over the full cut system of the 7-gon."""
    A = convex_polygon(7)
    G = edge_graph(A)
    frac, tries = heptagon_fractional_vertices()
    values = sorted({x for v in frac for x in v if x.denominator != 1})
    verdict: Verdict = "verified" if frac else "inconclusive"
    witness = {
        "edges": [list(e) for e in G.labels],
        "counts": _counts(G, True),
        "fractional": [[q(x) for x in v] for v in frac],
    }
    numbers: dict[str, Any] = {
        "fractional_vertices_found": len(frac),
        "lps": tries,
        "symmetry": "dihedral images of the LP optima added",
        "fractional_values": [q(x) for x in values],
        "example": [[list(G.labels[j]), q(x)] for j, x in enumerate(frac[0]) if x] if frac else [],
    }
    cert = make_certificate("KITT-heptagon", verdict, config_from(A), witness, numbers)
    reason = "" if frac else f"no fractional vertex among {tries} LP optima"
    return ClaimResult("KITT-heptagon", "", verdict, numbers, [A.name], cert, reason=reason)


# ====================================================================== KITT-ellipse
ELLIPSE_RATIO = Fraction(3, 4)
ELLIPSE_T: tuple[Fraction, ...] = (
    Fraction(1, 13),
    Fraction(5, 18),
    Fraction(11, 12),
    Fraction(37, 28),
    Fraction(155, 23),
    Fraction(560, 23),
    Fraction(-25, 19),
    Fraction(-19, 28),
)
"""Parameters ``t`` of the instance found by :func:`ellipse_search` (points
``((1 - t^2)/(1 + t^2), 3/4 * 2t/(1 + t^2))`` counter-clockwise)."""

_FAMILIES = ("clique", "odd-cycle", "convex-polygon")


def edge_lp_rows(
    G: EdgeGraph, families: Sequence[str] = _FAMILIES, cardinality: bool = True
) -> tuple[list[tuple[dict[int, Fraction], str, Fraction]], list[list[Any]]]:
    """Rows of ``P_rel`` (crossing pairs; bounds are column bounds), ``sum x = M`` and the
    cut families (:func:`polytopes.cuts.generate`), with the certificate key of each row."""
    from polytopes.cuts import generate

    rows: list[tuple[dict[int, Fraction], str, Fraction]] = []
    keys: list[list[Any]] = []
    one = Fraction(1)
    for e, f in sorted(tuple(sorted(p)) for p in G.graph.edges()):
        rows.append(({G.index[e]: one, G.index[f]: one}, "<=", one))
        keys.append(["crossing", list(e), list(f)])
    if cardinality:
        rows.append(({j: one for j in range(len(G.labels))}, "==", Fraction(G.M)))
        keys.append(["sum"])
    for fam in families:
        for c in generate(fam, G):
            rows.append(({G.index[lab]: a for lab, a in c.terms}, "<=", c.rhs))
            sup = list(c.support)
            keys.append(
                [
                    {"clique": "clique", "odd-cycle": "odd-cycle", "convex-polygon": "polygon"}[fam],
                    [list(e) for e in sup] if fam != "convex-polygon" else sup,
                ]
            )
    return rows, keys


def _edge_lp(
    A: PointConfiguration,
    G: EdgeGraph,
    families: Sequence[str],
    cost_rows: Sequence[dict[Any, Fraction]],
    cardinality: bool = True,
) -> Any:
    from proofs.lp_certificates import certified_lp, edge_cost, system_from_rows

    rows, keys = edge_lp_rows(G, families, cardinality)
    cost, syms = edge_cost(A, G.labels, cost_rows)
    lp = certified_lp(system_from_rows(G.labels, rows, name="edge LP"), cost, syms)
    return lp, keys


def _float_edge_lp(G: EdgeGraph, families: Sequence[str]) -> Any:
    """A HiGHS model of ``P_rel ∩ {sum x = M}`` + cuts whose costs are set per call
    (convex position: the rows depend on the cyclic order only)."""
    from formulations.model import from_system, highs_model
    from proofs.lp_certificates import system_from_rows

    rows, _ = edge_lp_rows(G, families)
    model = from_system(system_from_rows(G.labels, rows))
    return highs_model(model, np.zeros(len(G.labels)))


def ellipse_search(
    budget: int = 200, seed: int = 0, denominator: int = 30, spread: float = 0.3
) -> list[tuple[Fraction, ...]]:
    """Search rational points on the ellipse of axis ratio 3/4 (8 points) whose relaxed
    MWT LP with clique, odd-cycle and convex polygon cuts has a fractional optimum.

    Eccentric angles are perturbed from the regular 8-gon (Gaussian, ``spread``) and
    rounded to ``t = tan(theta/2)`` with ``limit_denominator``; the LP (same rows for
    every 8 points in convex position) is solved by HiGHS in floating point.  Returns the
    parameter tuples of the candidates found (to be certified exactly by
    :func:`ellipse`).
    """
    import math

    from geometry.named import ellipse as ellipse_config

    G = edge_graph(ellipse_config(8))
    h = _float_edge_lp(G, _FAMILIES)
    rng = random.Random(seed)
    N = len(G.labels)
    out = []
    for _ in range(budget):
        base = rng.uniform(0, 2 * math.pi)
        th = sorted((base + 2 * math.pi * k / 8 + rng.gauss(0, spread)) % (2 * math.pi) for k in range(8))
        ts = tuple(Fraction(math.tan(a / 2)).limit_denominator(denominator) for a in th)
        if len(set(ts)) < 8:
            continue
        P = [
            ((1 - float(t) ** 2) / (1 + float(t) ** 2), 0.75 * 2 * float(t) / (1 + float(t) ** 2)) for t in ts
        ]
        cost = np.array([math.dist(P[i], P[j]) for i, j in G.labels])
        h.changeColsCost(N, np.arange(N, dtype=np.int32), cost)
        h.clearSolver()
        h.run()
        x = np.array(h.getSolution().col_value)
        if np.any((x > 1e-6) & (x < 1 - 1e-6)):
            out.append(ts)
    return out


@claim(
    "KITT-ellipse",
    "KITT §3.1 Fig. 4",
    "8 points on an ellipse (axis ratio 3/4) with a fractional optimum of the cut LP",
    "instance exists",
)
def ellipse() -> ClaimResult:
    """The stored instance :data:`ELLIPSE_T`: exact LP optimum (HiGHS basis re-solved,
    duals as forms in the lengths) strictly below every triangulation's weight."""
    from geometry.named import ellipse_points
    from proofs.lp_certificates import form_value

    A = ellipse_points(list(ELLIPSE_T), ELLIPSE_RATIO, name="ellipse:8:KITT-fig4")
    G = edge_graph(A)
    lp, keys = _edge_lp(A, G, _FAMILIES, [{e: Fraction(1)} for e in G.labels])
    x = lp.x
    frac = {G.labels[j]: v for j, v in x.items() if v.denominator != 1}
    tris = independent_sets(G, G.M)
    below = None
    best = None
    if lp.optimal and lp.value is not None:
        weights = [
            form_value({G.labels[j]: Fraction(1) for j in range(len(G.labels)) if m >> j & 1}, A)
            for m in tris
        ]
        best = min(weights, key=lambda w: float(w))
        below = all((lp.value - w).sign() < 0 for w in weights)
    holds = bool(lp.optimal and frac and below)
    verdict: Verdict = "verified" if holds else "inconclusive"
    witness = {
        "t": [q(t) for t in ELLIPSE_T],
        "ratio": q(ELLIPSE_RATIO),
        "edges": [list(e) for e in G.labels],
        "lp": lp.witness(lambda i: keys[i], lambda j: list(G.labels[j])),
        "n_triangulations": len(tris),
    }
    numbers: dict[str, Any] = {
        "lp_value": float(lp.value) if lp.value is not None else None,
        "min_triangulation_weight": float(best) if best is not None else None,
        "optimum": {
            f"x{a + 1},{b + 1}": q(v) for (a, b), v in sorted(((G.labels[j], v) for j, v in x.items()))
        },
        "fractional_values": sorted({q(v) for v in frac.values()}),
        "n_fractional": len(frac),
        "triangulations": len(tris),
        "lp_strictly_below_every_triangulation": below,
        "t": [q(t) for t in ELLIPSE_T],
    }
    cert = make_certificate("KITT-ellipse", verdict, config_from(A), witness, numbers)
    reason = (
        ""
        if holds
        else f"LP certificate: {lp.basis.reason or 'optimum integral or not below the triangulations'}"
    )
    return ClaimResult("KITT-ellipse", "", verdict, numbers, [A.name], cert, reason=reason)


# ====================================================================== KITT-nt
NT_INSTANCES = ((8, 0), (9, 1), (10, 0), (11, 1), (12, 0))


def _max_length_bound(A: PointConfiguration, edges: Sequence[tuple[int, ...]]) -> int:
    """An integer ``U`` with ``U > |e|`` for every edge (so ``U - c_e > 0``)."""
    import math

    from proofs.lp_certificates import sq_length

    return max(math.isqrt(int(sq_length(A, e)) + 1) + 1 for e in edges)


def _mwt_edges(A: PointConfiguration) -> tuple[Any, set[tuple[int, int]]]:
    """The (1.2) LP's certified optimum and the edges of its support (an MWT when the
    optimum is integral: every triangulation is feasible and costs its length)."""
    from proofs.lp_certificates import triangle_lp

    T = triangle_lp(A)
    edges = {e for t in T.support for e in ((t[0], t[1]), (t[0], t[2]), (t[1], t[2]))}
    return T, edges


@claim(
    "KITT-nt",
    "KITT §6",
    "the packing LP max sum (U - c_e) x_e over P_rel has a half-integral optimum agreeing with an optimal integer solution on its integral coordinates",
)
def nt() -> ClaimResult:
    """Packing LP over ``P_rel`` with ``U`` an integer above every length, solved by HiGHS
    and certified exactly; the integer optimum is the MWT (all weights positive, so an
    optimal stable set is maximal, a triangulation, of value ``U M - c(T)``), certified by
    the (1.2) LP; compared with :func:`formulations.mwt.solve_mwt` too."""
    from formulations.mwt import solve_mwt

    configs, ws, per, ok = [], [], [], []
    for n, seed in NT_INSTANCES:
        A = rnd(n, seed)
        G = edge_graph(A)
        U = _max_length_bound(A, G.labels)
        lp, keys = _edge_lp(
            A, G, (), [{e: Fraction(1), (): Fraction(-U)} for e in G.labels], cardinality=False
        )
        x = {G.labels[j]: v for j, v in lp.x.items()}
        half = all(v in (Fraction(1, 2), Fraction(1)) for v in x.values())
        T, mwt = _mwt_edges(A)
        mwt_ok = T.lp.optimal and T.integral
        other = {
            tuple(sorted(e))
            for t in solve_mwt(A)["triangulation"]
            for e in ((t[0], t[1]), (t[0], t[2]), (t[1], t[2]))
        }
        ones = {e for e, v in x.items() if v == 1}
        zeros = {e for e in G.labels if e not in x}
        agree = ones <= mwt and not (zeros & mwt)
        holds = bool(lp.optimal and half and mwt_ok and agree and other == mwt)
        ok.append(holds)
        configs.append(config_from(A))
        ws.append(
            {
                "U": U,
                "edges": [list(e) for e in G.labels],
                "packing": lp.witness(keys.__getitem__, lambda j, G=G: list(G.labels[j])),
                "mwt": T.witness(),
            }
        )
        per.append(
            {
                "n": n,
                "seed": seed,
                "U": U,
                "coordinates": len(G.labels),
                "ones": len(ones),
                "halves": sum(1 for v in x.values() if v == Fraction(1, 2)),
                "zeros": len(zeros),
                "half_integral": half,
                "agree_with_mwt": agree,
                "mwt_unique_lp_integral": mwt_ok,
                "holds": holds,
            }
        )
    verdict = _holds(ok)
    numbers: dict[str, Any] = {
        "instances": per,
        "halves": sum(p["halves"] for p in per),
        "integral_coordinates": sum(p["ones"] + p["zeros"] for p in per),
    }
    cert = make_certificate("KITT-nt", verdict, configs, {"instances": ws}, numbers)
    return ClaimResult("KITT-nt", "", verdict, numbers, [c["name"] for c in configs], cert)


# ====================================================================== KITT-prop4
PROP4_INSTANCES = ((10, 1), (12, 0), (14, 0))
"""Small enough for HiGHS' branch and bound on the packing IP (n = 20 takes seconds to minutes)."""
PROP4_FACTORS = (Fraction(9, 10), Fraction(101, 100), Fraction(6, 5), Fraction(3, 2))
"""``U = factor * L`` with ``L`` the longest edge of an MWT (:func:`formulations.mwt.
solve_mwt`), rounded up to a multiple of 1/64; only ``U < max c`` is used.  For factors
above 1, ``U > L >= U_l``; whenever the packing problem returns a triangulation ``T``,
``U_l <= max |e| (e in T) < U``, so the hypothesis of Prop. 4 holds."""


def _packing_ip(A: PointConfiguration, U: Fraction) -> set[tuple[int, ...]] | None:
    """The packing IP ``max sum (U - c_e) x_e`` over non-crossing edge sets (HiGHS MIP,
    ``mip_rel_gap = 0``) on the edges shorter than ``U`` (the others have weight <= 0 and
    are 0 in some optimum); hull edges included.  Returns the chosen edges."""
    import math

    from formulations.model import from_system, solve_mip
    from polytopes.edge import edge_graph as eg
    from proofs.lp_certificates import sq_length, system_from_rows

    G = eg(A, hull_edges=True)
    keep = [e for e in G.labels if sq_length(A, e) < U * U]
    pos = {e: k for k, e in enumerate(keep)}
    one = Fraction(1)
    rows = [({pos[e]: one, pos[f]: one}, "<=", one) for e, f in G.graph.edges() if e in pos and f in pos]
    model = from_system(system_from_rows(keep, rows))
    cost = np.array([math.sqrt(float(sq_length(A, e))) - float(U) for e in keep])
    sol = solve_mip(model, cost)
    if sol.status != "optimal":
        return None
    return {tuple(keep[j]) for j in range(len(keep)) if sol.x[j] > 0.5}  # type: ignore[misc]


@claim(
    "KITT-prop4",
    "KITT §6 Prop. 4",
    "a triangulation returned by the packing problem with U_l < U < max c is the MWT among triangulations with edges shorter than U",
)
def prop4() -> ClaimResult:
    """For ``U = factor * L`` (:data:`PROP4_FACTORS`): the packing IP (HiGHS); when it returns a triangulation
    (``3n - 3 - h`` edges), the (1.2) LP over the empty triangles with all edges shorter
    than ``U`` is solved and certified exactly, and its optimum must be that triangulation."""
    import math

    from proofs.lp_certificates import hull_edges, sq_length, triangle_lp

    configs, ws, per = [], [], []
    ok: list[bool] = []
    applicable = 0
    for n, seed in PROP4_INSTANCES:
        A = rnd(n, seed)
        from geometry.empty import empty_simplices

        pairs = [(i, j) for i in range(n) for j in range(i + 1, n)]
        from formulations.mwt import solve_mwt

        L = max(
            math.sqrt(float(sq_length(A, tuple(sorted(e)))))
            for t in solve_mwt(A)["triangulation"]
            for e in ((t[0], t[1]), (t[0], t[2]), (t[1], t[2]))
        )
        cmax = max(math.sqrt(float(sq_length(A, e))) for e in pairs)
        H = hull_edges(A)
        M = 3 * n - 3 - len(H)
        tris_all = empty_simplices(A)
        cases = []
        for fac in PROP4_FACTORS:
            U = Fraction(math.ceil(float(fac) * L * 64) + 1, 64)
            if not cmax > U:
                continue
            S = _packing_ip(A, U)
            is_tri = S is not None and len(S) == M
            case: dict[str, Any] = {"U": q(U), "packing_edges": len(S or ()), "triangulation": is_tri}
            if is_tri:
                applicable += 1
                tris = [
                    t
                    for t in tris_all
                    if all(sq_length(A, e) < U * U for e in ((t[0], t[1]), (t[0], t[2]), (t[1], t[2])))
                ]
                T = triangle_lp(A, tris, H)
                got = {e for t in T.support for e in ((t[0], t[1]), (t[0], t[2]), (t[1], t[2]))}
                same = T.lp.optimal and T.integral and got == S
                ok.append(same)
                case.update(
                    restricted_triangles=len(tris),
                    restricted_mwt_equal=same,
                    weight=float(T.lp.value) if T.lp.value is not None else None,
                    lp=T.witness(),
                    packing=[list(e) for e in sorted(S or ())],
                )
            cases.append(case)
        configs.append(config_from(A))
        ws.append({"cases": cases})
        per.append(
            {
                "n": n,
                "seed": seed,
                "cases": [{k: v for k, v in c.items() if k not in ("lp", "packing")} for c in cases],
            }
        )
    verdict: Verdict = ("holds-on-instances" if all(ok) else "refuted") if applicable else "inconclusive"
    numbers: dict[str, Any] = {"applicable_cases": applicable, "instances": per}
    cert = make_certificate("KITT-prop4", verdict, configs, {"instances": ws}, numbers)
    reason = "" if applicable else "the packing problem never returned a triangulation for the chosen U"
    return ClaimResult("KITT-prop4", "", verdict, numbers, [c["name"] for c in configs], cert, reason=reason)
