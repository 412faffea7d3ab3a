"""The optimization claims of Kyoda-Imai-Takeuchi-Tajima: the unsolved ellipse of §3.1
(Fig. 4) and the maximization / Nemhauser-Trotter view of §6 (ids ``KITT-ellipse``,
``KITT-nt``, ``KITT-prop4``).

The LPs are solved by HiGHS and certified exactly by :mod:`proofs.lp_certificates`
(duals as forms in the edge lengths); the MWTs are certified by the (1.2) LP of
Yousefi-Young.  Registered in the catalog when :mod:`proofs.catalog` loads its claim
modules; the verifiers are in :mod:`proofs.verify_kitt_lp`.

References
----------
.. [KITT] Y. Kyoda, K. Imai, F. Takeuchi, A. Tajima, A branch-and-cut approach for minimum
   weight triangulation, ISAAC 1997, LNCS 1350, 384-393, §3.1 and §6.
"""

from __future__ import annotations

import random
from collections.abc import Sequence
from fractions import Fraction
from typing import Any

import numpy as np

from geometry.configuration import PointConfiguration
from polytopes.edge import EdgeGraph, edge_graph, independent_sets
from proofs.catalog import claim
from proofs.certificate import config_from, make_certificate, q
from proofs.claims_kitt import _holds, rnd
from proofs.result import ClaimResult, Verdict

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
        "lp_value_exact": str(lp.value) if lp.value is not None else None,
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
        # the witness holds what the verifier checks; the counts are numbers
        ws.append(
            {
                "cases": [
                    {k: v for k, v in c.items() if k in ("U", "triangulation", "lp", "packing")}
                    if c["triangulation"]
                    else {"triangulation": False}  # its U is only a number
                    for c in cases
                ]
            }
        )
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
