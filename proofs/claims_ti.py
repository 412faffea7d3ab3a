"""The Tajima-Imai claims (ids ``TI-*``, stated in ``docs/claims.md``), checked with the main code.

Every check settles its claim with :mod:`geometry`, :mod:`formulations` and
:mod:`polytopes` and returns a :class:`~proofs.result.ClaimResult` whose certificate the
functions of :mod:`proofs.verify_ti` (and :mod:`proofs.verify_ti_experiments` for TI §4)
re-check through :mod:`proofs.exact` alone.  The instances are seeded, so every run checks
the same configurations.  The computational claims of TI §4 (tables, integral weights,
figures) are in :mod:`proofs.claims_ti_experiments`; the per-instance witness builders
shared with ``tripoly check`` are in :mod:`proofs.instance`.

References
----------
.. [TI] A. Tajima, H. Imai, Optimality and integer programming formulations of
   triangulations in general dimension, RIMS Kokyuroku 1068 (1998) 110-120.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from fractions import Fraction
from typing import Any

from formulations.formulation0 import d_simplices
from formulations.formulation2 import formulation2
from geometry.configuration import PointConfiguration, Simplex
from geometry.named import pentagon_center, random_uniform
from polytopes.polytope import exact_rank, exact_rref
from proofs.catalog import claim
from proofs.certificate import config_from, make_certificate, q, vector_to
from proofs.instance import _row_key, conj1_witness, prop2_witness, prop3_witness
from proofs.result import ClaimResult, Verdict

BOUND = 1000
"""Coordinate range of the random instances (small integers keep the verifier fast)."""


def rnd(n: int, d: int, seed: int = 1) -> PointConfiguration:
    """The seeded random instance ``n`` points in ``[0, BOUND)^d``, general position."""
    return random_uniform(n, d, seed=seed, bound=BOUND)


def _holds(flags: Sequence[bool]) -> Verdict:
    return "holds-on-instances" if all(flags) else "refuted"


# ---------------------------------------------------------------------- TI-prop1
PROP1_INSTANCES = ((7, 2), (6, 3), (7, 4))


@claim(
    "TI-prop1",
    "TI §2.2.1 Prop. 1",
    "d-simplices intersect improperly iff a k-face and a (d-k)-face intersect",
)
def prop1() -> ClaimResult:
    """Circuit criterion (:func:`geometry.intersection.intersect_properly`) against the
    face-pair test (:func:`geometry.intersection.prop1_improper`) on every pair."""
    from geometry.intersection import intersect_properly, prop1_improper

    configs, witnesses, per, agree = [], [], [], []
    for n, d in PROP1_INSTANCES:
        A = rnd(n, d)
        S = d_simplices(A)
        improper = disagree = pairs = 0
        for s, t in itertools.combinations(S, 2):
            pairs += 1
            a = not intersect_properly(A, s, t)
            b = prop1_improper(A, s, t)
            improper += a
            disagree += a != b
        agree.append(disagree == 0)
        configs.append(config_from(A))
        witnesses.append({"n_dsimplices": len(S), "n_pairs": pairs, "n_improper": improper})
        per.append({"n": n, "d": d, "pairs": pairs, "improper": improper, "disagreements": disagree})
    verdict = _holds(agree)
    numbers: dict[str, Any] = {
        "pairs": sum(p["pairs"] for p in per),
        "disagreements": sum(p["disagreements"] for p in per),
        "instances": per,
    }
    cert = make_certificate("TI-prop1", verdict, configs, {"instances": witnesses}, numbers)
    return ClaimResult("TI-prop1", "", verdict, numbers, [c["name"] for c in configs], cert)


# ---------------------------------------------------------------------- TI-prop2
@claim("TI-prop2", "TI §2.4.1 Prop. 2", "P0 = P1 (projection of P1')")
def prop2() -> ClaimResult:
    """Both inclusions by the combinatorial proofs of :func:`proofs.instance.prop2_witness`."""
    insts = [pentagon_center(), rnd(6, 2), rnd(7, 2, seed=2), rnd(6, 3)]
    configs, ws, per = [], [], []
    for A in insts:
        w, nums = prop2_witness(A)
        configs.append(config_from(A))
        ws.append(w)
        per.append(nums)
    verdict = _holds([p["holds"] for p in per])
    numbers: dict[str, Any] = {
        "p0_rows": sum(p["p0_rows"] for p in per),
        "p1_rows": sum(p["p1_rows"] for p in per),
        "instances": per,
    }
    cert = make_certificate("TI-prop2", verdict, configs, {"instances": ws}, numbers)
    return ClaimResult("TI-prop2", "", verdict, numbers, [A.name for A in insts], cert)


# ---------------------------------------------------------------------- TI-prop3
PROP3_INSTANCES = ((4, 2), (5, 2), (6, 2), (5, 3), (6, 3), (7, 3))


@claim("TI-prop3", "TI §2.4.1 Prop. 3", "P2 ⊆ P0, strictly when n >= d+3")
def prop3() -> ClaimResult:
    """Exact LPs with dual certificates (:func:`proofs.instance.prop3_witness`)."""
    configs, ws, per, ok = [], [], [], []
    names = []
    for n, d in PROP3_INSTANCES:
        A = rnd(n, d)
        w, nums = prop3_witness(A)
        configs.append(config_from(A))
        ws.append(w)
        per.append({k: v for k, v in nums.items() if k != "lps"})
        names.append(A.name)
        ok.append(nums["p2_in_p0"] and (not nums["p0_in_p2"] if n >= d + 3 else True))
    verdict = _holds(ok)
    small = {
        f"n={p['n']},d={p['d']}": ("P2 = P0" if p["p0_in_p2"] else "P2 != P0")
        for p in per
        if p["n"] == p["d"] + 2
    }
    numbers: dict[str, Any] = {
        "n_eq_d_plus_2": small,
        "strict_for_n_ge_d_plus_3": all(not p["p0_in_p2"] for p in per if p["n"] >= p["d"] + 3),
        "instances": per,
    }
    cert = make_certificate("TI-prop3", verdict, configs, {"instances": ws}, numbers)
    reason = "n = d+2: " + ", ".join(f"{k}: {v}" for k, v in small.items())
    return ClaimResult("TI-prop3", "", verdict, numbers, names, cert, reason=reason)


# ---------------------------------------------------------------------- TI-lemma1
@claim(
    "TI-lemma1",
    "TI §2.4.1 Lemma 1",
    "d+3 points: two triangulations sharing no d-simplex, and a third simplex",
)
def lemma1() -> ClaimResult:
    """All triangulations by :func:`geometry.enumeration.triangulations`; the first
    disjoint pair and the first d-simplex in neither."""
    from geometry.enumeration import triangulations

    configs, ws, per, ok = [], [], [], []
    for d in (2, 3, 4):
        A = rnd(d + 3, d)
        Ts = [frozenset(T) for T in triangulations(A)]
        S = d_simplices(A)
        pair = next(((a, b) for a, b in itertools.combinations(Ts, 2) if not a & b), None)
        third = next((s for s in S if pair and s not in pair[0] | pair[1]), None)
        ok.append(pair is not None and third is not None)
        configs.append(config_from(A))
        entry: dict[str, Any] = {"n_triangulations": len(Ts)}
        if pair and third:
            entry.update(
                {"T1": sorted(map(list, pair[0])), "T2": sorted(map(list, pair[1])), "third": list(third)}
            )
        ws.append(entry)
        n_pairs = sum(1 for a, b in itertools.combinations(Ts, 2) if not a & b)
        per.append(
            {
                "d": d,
                "n": d + 3,
                "triangulations": len(Ts),
                "disjoint_pairs": n_pairs,
                "sizes": [len(pair[0]), len(pair[1])] if pair else None,
            }
        )
    verdict = _holds(ok)
    numbers: dict[str, Any] = {"instances": per}
    cert = (
        make_certificate("TI-lemma1", verdict, configs, {"instances": ws}, numbers)
        if verdict != "refuted"
        else {}
    )
    return ClaimResult("TI-lemma1", "", verdict, numbers, [c["name"] for c in configs], cert)


# ---------------------------------------------------------------------- TI-pentagon
HALF_SUPPORT = (
    (1, 2, 3),
    (2, 3, 4),
    (3, 4, 5),
    (1, 4, 5),
    (1, 2, 5),
    (0, 1, 3),
    (0, 2, 4),
    (0, 3, 5),
    (0, 1, 4),
    (0, 2, 5),
)
ODD_CYCLE = ((1, 2, 3), (2, 3, 4), (3, 4, 5), (1, 4, 5), (1, 2, 5))


@claim(
    "TI-pentagon",
    "TI §2.5",
    "pentagon+center: 20 triangles, 16 triangulations; the half point is in P2; odd-cycle cut cuts it off, convex polygon cut does not",
    paper="as stated",
)
def pentagon() -> ClaimResult:
    """P2's vertices by cddlib, the cuts from :mod:`polytopes.cuts` on the triangle graph."""
    from geometry.enumeration import count_triangulations
    from polytopes.builders import P2
    from polytopes.cuts import odd_cycle_cuts, triangle_convex_polygon_cuts
    from polytopes.edge import triangle_graph

    A = pentagon_center()
    S = d_simplices(A)
    nt, nf = count_triangulations(A), count_triangulations(A, fine=True)
    P = P2(A)
    half = {s: Fraction(1, 2) for s in HALF_SUPPORT}
    vec = tuple(half.get(s, Fraction(0)) for s in P.labels)  # type: ignore[call-overload]
    in_p2 = P.contains(vec)
    is_vertex = vec in P.vertices
    G = triangle_graph(A)
    cyc = next((c for c in odd_cycle_cuts(G) if set(c.support) == set(ODD_CYCLE)), None)
    full = next((c for c in triangle_convex_polygon_cuts(G) if len(c.support) == 5), None)
    odd_lhs = sum((half.get(s, Fraction(0)) for s in ODD_CYCLE), Fraction(0))
    cp_lhs = sum(half.values(), Fraction(0))
    M = full.constraint.rhs if full else None
    ok = (
        len(S) == 20
        and nt == 16
        and in_p2
        and cyc is not None
        and odd_lhs > cyc.constraint.rhs
        and M is not None
        and cp_lhs <= M
    )
    numbers: dict[str, Any] = {
        "triangles": len(S),
        "triangulations": nt,
        "fine_triangulations": nf,
        "p2_vertices": len(P.vertices),
        "p2_integral_vertices": len(P.integral_vertices),
        "half_point_in_p2": in_p2,
        "half_point_is_vertex": is_vertex,
        "odd_cycle_lhs": q(odd_lhs),
        "odd_cycle_rhs": q(cyc.constraint.rhs) if cyc else None,
        "convex_polygon_lhs": q(cp_lhs),
        "convex_polygon_M": q(M) if M is not None else None,
    }
    witness = {
        "n_triangles": len(S),
        "n_triangulations": nt,
        "n_fine_triangulations": nf,
        "half_point": vector_to(half),  # type: ignore[arg-type]
        "is_vertex": is_vertex,
        "odd_cycle_cut": {
            "support": [list(s) for s in (cyc.support if cyc else ODD_CYCLE)],
            "rhs": q(cyc.constraint.rhs) if cyc else "2",
        },
        "convex_polygon_cut": {"V": list(range(A.n)), "rhs": int(M) if M is not None else 5},
    }
    verdict: Verdict = "verified" if ok else "refuted"
    cert = make_certificate("TI-pentagon", verdict, config_from(A), witness, numbers)
    return ClaimResult("TI-pentagon", "", verdict, numbers, [A.name], cert)


# ---------------------------------------------------------------------- TI-conj1
def conj1_instances() -> list[PointConfiguration]:
    """pentagon+center, random 6-, 7-, 8-point sets, and the search: seeded draws of the
    search generators (uniform integer points; a center with points on a circle)."""
    from geometry.generators import generate, trial_seed

    out = [pentagon_center(), rnd(6, 2), rnd(7, 2), rnd(8, 2)]
    for gen in ("uniform", "circle-center"):
        for i in range(2):
            A = generate(gen, 7, 2, trial_seed(1998, i))
            out.append(PointConfiguration(A.points, name=f"search:{gen}:7:trial={i}:seed=1998"))
    return out


@claim(
    "TI-conj1",
    "TI §2.5 Conj. 1",
    "every convex polygon cut is valid for P2 (all triangles and empty triangles)",
    paper="conjecture",
)
def conj1() -> ClaimResult:
    """Exact LP maxima of every convex polygon cut over P2 and fine P2
    (:func:`proofs.instance.conj1_witness`)."""
    configs, ws, per = [], [], []
    for A in conj1_instances():
        for fine in (False, True):
            w, nums = conj1_witness(A, fine)
            configs.append(config_from(A))
            ws.append(w)
            per.append({"name": A.name, **nums})
    violated = [p for p in per if p["violated"]]
    excess = max(Fraction(p["max_excess"]) for p in per if p["max_excess"] is not None)
    verdict: Verdict = "refuted" if violated else "holds-on-instances"
    numbers: dict[str, Any] = {
        "configurations": len(per) // 2,
        "cuts_checked": sum(p["sets"] for p in per),
        "max_excess": q(excess),
        "violations": len(violated),
        "instances": per,
    }
    cert = make_certificate("TI-conj1", verdict, configs, {"instances": ws}, numbers)
    return ClaimResult(
        "TI-conj1", "", verdict, numbers, sorted({p["name"] for p in per}), cert, paper="conjecture"
    )


# ---------------------------------------------------------------------- TI-affine
AFFINE_INSTANCES = ((5, 2), (6, 2), (7, 2), (8, 2), (5, 3), (6, 3), (7, 3))


def affine_instance(A: PointConfiguration) -> tuple[dict[str, Any], dict[str, Any]]:
    """Rank of the cocircuit equations vs. the dimension of the affine hull of all
    triangulations, and an affine basis of triangulations."""
    from geometry.enumeration import triangulations

    S = d_simplices(A)
    F2 = formulation2(A)
    eqs = [[r.coeffs.get(j, Fraction(0)) for j in range(len(S))] for r in F2.rows]
    rank = exact_rank(eqs)
    Ts = list(triangulations(A))
    vecs = [[Fraction(v) for v in T.incidence_vector(S)] for T in Ts]
    satisfied = all(not F2.check_point(v) for v in vecs)
    diffs = [[a - b for a, b in zip(v, vecs[0], strict=True)] for v in vecs[1:]]
    dim = exact_rank(diffs)
    _, piv = exact_rref([list(col) for col in zip(*diffs, strict=True)]) if diffs else ([], [])
    basis = [Ts[0], *(Ts[k + 1] for k in piv)]
    witness = {
        "n_dsimplices": len(S),
        "n_triangulations": len(Ts),
        "rank_equations": rank,
        "dim_aff": dim,
        "basis": [T.sorted_simplices() for T in basis],
    }
    numbers = {
        "n": A.n,
        "d": A.d,
        "variables": len(S),
        "triangulations": len(Ts),
        "rank": rank,
        "dim_aff": dim,
        "codim_matches": len(S) - rank == dim,
        "all_satisfy": satisfied,
    }
    return witness, numbers


@claim(
    "TI-affine",
    "TI §2.3.1",
    "the cocircuit equations define the affine hull of the triangulations",
    paper="true (De Loera et al.)",
)
def affine() -> ClaimResult:
    """Exact ranks with python-flint; triangulations by :mod:`geometry.enumeration`."""
    configs, ws, per = [], [], []
    for n, d in AFFINE_INSTANCES:
        A = rnd(n, d)
        w, nums = affine_instance(A)
        configs.append(config_from(A))
        ws.append(w)
        per.append(nums)
    verdict = _holds([p["codim_matches"] and p["all_satisfy"] for p in per])
    numbers: dict[str, Any] = {"instances": per, "triangulations": sum(p["triangulations"] for p in per)}
    cert = make_certificate("TI-affine", verdict, configs, {"instances": ws}, numbers)
    return ClaimResult("TI-affine", "", verdict, numbers, [c["name"] for c in configs], cert)


# ---------------------------------------------------------------------- TI-chambers
def _chamber_representatives(
    A: PointConfiguration, labels: Sequence[Simplex]
) -> dict[frozenset[Simplex], tuple[Fraction, Fraction]]:
    """One interior point (original coordinates) per distinct chamber row, from
    :func:`formulations.chambers.chamber_points`."""
    from formulations.chambers import chamber_points

    P = A.integer_points
    L = A.scale
    mins = [min(int(p[j] * L) for p in A.points) for j in range(2)]
    tris = []
    for t in labels:
        a, b, c = (P[i] for i in t)
        if (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) < 0:
            b, c = c, b
        tris.append((t, ((a, b), (b, c), (c, a))))
    reps: dict[frozenset[Simplex], tuple[Fraction, Fraction]] = {}
    for px, py in chamber_points(A):
        inside = frozenset(
            t
            for t, edges in tris
            if all((v[0] - u[0]) * (py - u[1]) - (v[1] - u[1]) * (px - u[0]) > 0 for u, v in edges)
        )
        reps.setdefault(inside, ((px + mins[0]) / L, (py + mins[1]) / L))
    return reps


def _combinations(basis: list[list[Fraction]], targets: list[list[Fraction]]) -> list[list[Fraction] | None]:
    """For each target row, coefficients ``y`` with ``sum y_k basis_k = target`` (None if
    the target is not in the span), by one exact rref of ``[basis^T | targets^T]``."""
    m = len(basis)
    cols = len(basis[0])
    M = [[basis[k][j] for k in range(m)] + [t[j] for t in targets] for j in range(cols)]
    R, piv = exact_rref(M)
    bad = {p - m for p in piv if p >= m}
    out: list[list[Fraction] | None] = []
    for ti in range(len(targets)):
        if ti in bad:
            out.append(None)
            continue
        y = [Fraction(0)] * m
        for r, p in enumerate(piv):
            if p < m:
                y[p] = R[r][m + ti]
        out.append(y)
    return out


def chambers_instance(A: PointConfiguration) -> tuple[dict[str, Any], dict[str, Any]]:
    """The chamber rows and the cocircuit rows span the same affine equations: each row
    of one system as an exact linear combination of the other's."""
    from formulations.chambers import p2_chambers

    C = p2_chambers(A)
    F2 = formulation2(A)
    labels = F2.labels
    N = len(labels)
    reps = _chamber_representatives(A, labels)  # type: ignore[arg-type]
    co_keys, co_rows = [], []
    for r in F2.rows:
        key = _row_key(F2, r)
        assert key is not None
        co_keys.append(key[0])
        co_rows.append([key[1] * r.coeffs.get(j, Fraction(0)) for j in range(N)] + [key[1] * r.rhs])
    ch_sets: list[frozenset[Simplex]] = [frozenset(labels[j] for j in r.coeffs) for r in C.rows]  # type: ignore[misc]
    ch_rows = [
        [Fraction(1) if labels[j] in s else Fraction(0) for j in range(N)] + [Fraction(1)] for s in ch_sets
    ]
    forward = _combinations(co_rows, ch_rows)
    backward = _combinations(ch_rows, co_rows)
    equal = all(y is not None for y in forward) and all(z is not None for z in backward)
    witness = {
        "n_chambers": len(ch_sets),
        "chambers": [[q(c) for c in reps[s]] for s in ch_sets],
        "chamber_from_cocircuits": [
            [[k, q(v)] for k, v in zip(co_keys, y, strict=True) if v] if y else None for y in forward
        ],
        "cocircuit_from_chambers": {
            k: ([[i, q(v)] for i, v in enumerate(z) if v] if z else None)
            for k, z in zip(co_keys, backward, strict=True)
        },
    }
    numbers = {
        "n": A.n,
        "chambers": len(ch_sets),
        "cocircuit_rows": len(co_rows),
        "rank": exact_rank([r[:N] for r in co_rows]),
        "equal": equal and len(reps) == len(ch_sets),
    }
    return witness, numbers


@claim("TI-chambers", "TI §2.3", "the chamber form and the cocircuit form give the same P2")
def chambers() -> ClaimResult:
    """Row spaces compared exactly (python-flint rref); chambers by the slab sweep of
    :mod:`formulations.chambers`."""
    insts = [pentagon_center(), rnd(5, 2), rnd(6, 2), rnd(7, 2), rnd(8, 2)]
    configs, ws, per = [], [], []
    for A in insts:
        w, nums = chambers_instance(A)
        configs.append(config_from(A))
        ws.append(w)
        per.append(nums)
    verdict = _holds([p["equal"] for p in per])
    numbers: dict[str, Any] = {"chambers": [p["chambers"] for p in per], "instances": per}
    cert = make_certificate("TI-chambers", verdict, configs, {"instances": ws}, numbers)
    return ClaimResult("TI-chambers", "", verdict, numbers, [A.name for A in insts], cert)
