"""Instance-level checks of the Tajima-Imai claims: ``tripoly check CLAIM CONFIG``.

Each check settles one claim on the user's configuration with tripoly's main code path
(:mod:`formulations`, :mod:`polytopes`, :mod:`geometry`) and returns a
:class:`~proofs.result.ClaimResult` whose certificate :mod:`proofs.verify_ti` re-checks
from the points alone.  The per-instance witness builders here are shared with the
catalog (:mod:`proofs.claims_ti`).

========================  ===========================================================
``p0-equals-p1``          TI Prop. 2 (``P0 = P1``): max-lift pairs and Prop. 1 face pairs
``p2-in-p0``              TI Prop. 3: Farkas multipliers for ``P2 ⊆ P0``; a point of
                          ``P0`` outside ``P2`` (``n >= d+3``) or ``P0 ⊆ P2`` (``n = d+2``)
``convex-polygon-cut``    TI Conj. 1: ``max sum_{t ⊆ V} x_t`` over ``P2`` for every
                          admissible ``V``, with exact dual multipliers
``integral-with-cuts``    whether a polytope (``--polytope``) with cut families
                          (``--cuts``) is integral; a fractional vertex otherwise
``facet``                 whether an inequality (``--inequality``) defines a facet
========================  ===========================================================

Certificates key the rows of a system by strings: ``"co:i,j"`` the cocircuit equation of
the (d-1)-simplex ``{i, j}`` (boundary rows with right-hand side +1, interior rows scaled
so that the lexicographically first simplex has coefficient +1), ``"vol"`` the volume
equation, ``"pair:s|t"`` the row ``x_s + x_t <= 1`` of Formulation 0, ``"up:s"`` the bound
``x_s <= 1``.  A *bound certificate* for ``c.x <= b`` is a list ``[[key, y], ...]`` with
``y >= 0`` on inequalities such that ``sum y_k a_k >= c`` coordinatewise and
``sum y_k b_k <= b``; as every variable is nonnegative this proves the bound (Farkas).

References
----------
.. [TI] Tajima-Imai 1998, §2.2.1 (Prop. 1), §2.4.1 (Props. 2, 3), §2.5 (Def. 1, Conj. 1).

Examples
--------
>>> from geometry.named import pentagon_center
>>> w, nums = prop2_witness(pentagon_center())
>>> nums["p0_rows"] == len(w["face_pairs"]), nums["holds"]
(True, True)
"""

from __future__ import annotations

import argparse
import ast
import json
from collections.abc import Callable, Hashable, Sequence
from fractions import Fraction
from itertools import combinations
from typing import Any

from formulations.formulation0 import formulation0
from formulations.formulation1 import formulation1
from formulations.formulation2 import formulation2
from formulations.system import LinearSystem, Row
from geometry.configuration import PointConfiguration, Simplex
from geometry.errors import InvalidConfiguration, SolverFailed
from polytopes.polytope import LPResult, Polytope, exact_rref
from proofs.certificate import config_from, make_certificate, q, vector_to
from proofs.result import ClaimResult, Verdict

Multipliers = list[list[Any]]


# ---------------------------------------------------------------------- row keys
def simplex_str(s: Sequence[int]) -> str:
    """``(0, 2, 5)`` → ``"0,2,5"``."""
    return ",".join(str(i) for i in s)


def co_key(e: Sequence[int]) -> str:
    """Key of the cocircuit equation of the (d-1)-simplex ``e``."""
    return "co:" + simplex_str(e)


def pair_key(s: Sequence[int], t: Sequence[int]) -> str:
    """Key of the Formulation 0 row ``x_s + x_t <= 1`` (``s < t``)."""
    a, b = sorted((tuple(s), tuple(t)))
    return f"pair:{simplex_str(a)}|{simplex_str(b)}"


def up_key(s: Sequence[int]) -> str:
    """Key of the bound ``x_s <= 1``."""
    return "up:" + simplex_str(s)


def _row_key(system: LinearSystem, row: Row) -> tuple[str, int] | None:
    """``(key, sign)`` with ``canonical row = sign * row``, or None for rows without a key."""
    name = row.name
    if name == "volume":
        return "vol", 1
    if name.startswith("cocircuit "):
        e = ast.literal_eval(name[len("cocircuit ") :])
        if row.rhs != 0:
            return co_key(e), 1 if row.rhs > 0 else -1
        first = min(row.coeffs, key=lambda j: system.labels[j])  # type: ignore[arg-type, return-value]
        return co_key(e), 1 if row.coeffs[first] > 0 else -1
    if name.startswith("intersect "):
        s, t = (system.labels[j] for j in row.coeffs)
        return pair_key(s, t), 1  # type: ignore[arg-type]
    return None


def dual_multipliers(system: LinearSystem, res: LPResult) -> Multipliers:
    """The LP dual of ``res`` (an optimum over ``system.to_polytope()``) as a bound
    certificate on the keyed rows; multipliers of the lower bounds ``x >= 0`` are dropped
    (they are the slack of ``sum y a >= c``)."""
    if res.status != "optimal" or res.duals is None:
        raise SolverFailed(f"no exact dual certificate ({res.status}, {res.note or res.guarantee})")
    rows = [*system.rows, *system.bound_rows()]
    out: dict[str, Fraction] = {}
    for row, y in zip(rows, res.duals, strict=True):
        if y == 0:
            continue
        if row.name.startswith("lower bound"):
            continue
        if row.name.startswith("upper bound"):
            (j,) = row.coeffs
            key, sign = up_key(system.labels[j]), 1  # type: ignore[arg-type]
        else:
            got = _row_key(system, row)
            if got is None:
                raise SolverFailed(f"row {row.name!r} has no certificate key")
            key, sign = got
        out[key] = out.get(key, Fraction(0)) + sign * y
    return [[k, q(v)] for k, v in sorted(out.items()) if v != 0]


def _optimize(P: Polytope, objective: dict[Hashable, Fraction], sense: str) -> LPResult:
    res = P.optimize(objective, sense, method="highs")  # type: ignore[arg-type]
    if res.status != "optimal":
        raise SolverFailed(f"LP {sense} over {P.origin} is {res.status}")
    return res


def _sparse(labels: Sequence[Hashable], vec: Sequence[Fraction]) -> list[list[Any]]:
    return vector_to({lab: v for lab, v in zip(labels, vec, strict=True)})  # type: ignore[misc]


# ---------------------------------------------------------------------- TI Prop. 2
def prop2_witness(A: PointConfiguration) -> tuple[dict[str, Any], dict[str, Any]]:
    """The combinatorial proof of ``P0 = P1`` on ``A`` (TI Prop. 2), general position.

    ``P0 ⊆ P1``: for every row ``x_i + x_j <= 1`` of Formulation 1 every pair of
    d-simplices ``s ⊇ i``, ``t ⊇ j`` is a row of Formulation 0
    (:func:`polytopes.compare.p0_lifts_into_p1prime`), so the max-lift maps ``P0`` into
    ``P1'``.  ``P1 ⊆ P0``: every row ``x_s + x_t <= 1`` of Formulation 0 has a face pair
    ``F ⊆ s``, ``G ⊆ t`` (dimensions summing to d) whose row is in Formulation 1 (TI Prop. 1),
    and ``x_s <= x_F``, ``x_t <= x_G`` by lattice rows.  Returns ``(witness, numbers)``.
    """
    from polytopes.compare import p0_lifts_into_p1prime, p1_within_p0

    A.require_general_position("the face-pair proof of TI Prop. 2")
    F0, F1 = formulation0(A), formulation1(A)
    lift, within = p0_lifts_into_p1prime(A), p1_within_p0(A)
    rows1: set[frozenset[Simplex]] = set()
    for r in F1.rows:
        if r.name.startswith("intersect"):
            rows1.add(frozenset(F1.labels[j] for j in r.coeffs))  # type: ignore[misc]
    d = A.d
    face_pairs: list[list[list[int]]] = []
    missing = 0
    for r in F0.rows:
        if not r.name.startswith("intersect"):
            continue
        s, t = (F0.labels[j] for j in r.coeffs)
        found = _face_pair(s, t, d, rows1)  # type: ignore[arg-type]
        if found is None:
            missing += 1
            continue
        face_pairs.append([list(s), list(t), list(found[0]), list(found[1])])  # type: ignore[call-overload]
    n1 = len(rows1)
    holds = lift.holds and within.holds and missing == 0
    witness = {
        "n_dsimplices": F0.n_variables,
        "n_p0_rows": F0.n_rows - 1,
        "n_p1_rows": n1,
        "face_pairs": face_pairs,
    }
    numbers = {
        "d": d,
        "n": A.n,
        "dsimplices": F0.n_variables,
        "p0_rows": F0.n_rows - 1,
        "p1_rows": n1,
        "p1prime_variables": F1.n_variables,
        "holds": holds,
    }
    return witness, numbers


def _face_pair(
    s: Simplex, t: Simplex, d: int, rows1: set[frozenset[Simplex]]
) -> tuple[Simplex, Simplex] | None:
    for k in range(d + 1):
        for F in combinations(s, k + 1):
            for G in combinations(t, d - k + 1):
                if frozenset((F, G)) in rows1:
                    return F, G
    return None


# ---------------------------------------------------------------------- TI Prop. 3
def prop3_witness(A: PointConfiguration) -> tuple[dict[str, Any], dict[str, Any]]:
    """Exact LP certificates for ``P2 ⊆ P0`` and the comparison the other way (TI Prop. 3).

    For every row of Formulation 0 (``x_s + x_t <= 1``, ``x_s <= 1``, the volume equation)
    the LP optimum over ``P2`` and its dual multipliers on the cocircuit rows.  For
    ``n >= d+3`` a vertex of ``P0`` violating a cocircuit equation (found by
    :func:`polytopes.compare.contains_by_lp`); for ``n = d+2`` the LP certificates of
    ``P0 ⊆ P2`` when it holds.
    """
    from polytopes.compare import contains_by_lp

    A.require_general_position("TI Prop. 3 certificates")
    F0, F2 = formulation0(A), formulation2(A)
    P0p, P2p = F0.to_polytope(), F2.to_polytope()
    labels = F0.labels
    derive: dict[str, Multipliers] = {}
    worst = Fraction(-1)
    for r in F0.rows:
        obj = {labels[j]: c for j, c in r.coeffs.items()}
        if r.name == "volume":
            for sense in ("max", "min"):
                res = _optimize(P2p, obj, sense)
                if res.value != r.rhs:
                    raise SolverFailed(f"the volume equation does not hold on P2 ({sense} = {res.value})")
                derive[f"vol:{sense}"] = dual_multipliers(F2, res)
            continue
        res = _optimize(P2p, obj, "max")
        assert res.value is not None
        worst = max(worst, res.value - r.rhs)
        key = _row_key(F0, r)
        assert key is not None
        derive[key[0]] = dual_multipliers(F2, res)
    for s in labels:
        res = _optimize(P2p, {s: Fraction(1)}, "max")
        assert res.value is not None
        worst = max(worst, res.value - 1)
        derive[up_key(s)] = dual_multipliers(F2, res)  # type: ignore[arg-type]
    contained = worst <= 0
    witness: dict[str, Any] = {
        "n_dsimplices": len(labels),
        "n_p0_pairs": F0.n_rows - 1,
        "p2_implies_p0": derive,
    }
    back = contains_by_lp(P2p, P0p)
    numbers: dict[str, Any] = {
        "d": A.d,
        "n": A.n,
        "dsimplices": len(labels),
        "p0_pairs": F0.n_rows - 1,
        "p2_in_p0": contained,
        "p0_in_p2": back.contained,
        "lps": len(derive) + back.n_lps,
    }
    if not back.contained:
        assert back.witness is not None and back.violated is not None
        idx = P2p.constraints.index(back.violated)
        row = [*F2.rows, *F2.bound_rows()][idx]
        key = _row_key(F2, row)
        witness["outside"] = {
            "point": _sparse(labels, back.witness),
            "violates": key[0] if key else row.name,
        }
        numbers["outside_point_fractional"] = any(v.denominator != 1 for v in back.witness)
    else:
        inverse: dict[str, Multipliers] = {}
        for r in F2.rows:
            key = _row_key(F2, r)
            assert key is not None
            obj = {labels[j]: key[1] * c for j, c in r.coeffs.items()}
            for sense in ("max", "min"):
                inverse[f"{key[0]}:{sense}"] = dual_multipliers(F0, _optimize(P0p, obj, sense))
        witness["p0_implies_p2"] = inverse
    return witness, numbers


# ---------------------------------------------------------------------- TI Conj. 1
def conj1_witness(A: PointConfiguration, fine: bool) -> tuple[dict[str, Any], dict[str, Any]]:
    """TI Conjecture 1 on ``A``: for every ``V ⊆ A`` with ``A ∩ conv(V) = V``, ``|V| >= 3``,
    the exact maximum of ``sum_{t ⊆ V} x_t`` over ``P2`` (``fine``: over the empty
    triangles), its optimal vertex and dual multipliers, and ``M(V) = 2|V| - 2 - b(V)``.

    The admissible ``V`` are the sets ``A ∩ conv(P)``, ``P`` in strictly convex position
    (:func:`polytopes.cuts.convex_regions`).  ``numbers["max_excess"]`` is the largest
    ``max - M`` (a positive value refutes the conjecture).
    """
    from polytopes.cuts import convex_regions

    if A.d != 2:
        raise InvalidConfiguration(
            f"convex polygon cuts are planar (TI §2.5); the configuration is in R^{A.d}"
        )
    F2 = formulation2(A, fine)
    P2p = F2.to_polytope()
    labels = F2.labels
    entries = []
    excess: Fraction | None = None
    worst_V: list[int] = []
    for R in convex_regions(A):
        V = R.points
        obj = {t: Fraction(1) for t in labels if V.issuperset(t)}  # type: ignore[arg-type]
        M = R.triangle_bound
        if obj:
            res = _optimize(P2p, obj, "max")  # type: ignore[arg-type]
            assert res.value is not None and res.vertex is not None
            value, x, y = res.value, _sparse(labels, res.vertex), dual_multipliers(F2, res)
        else:
            value, x, y = Fraction(0), [], []
        entries.append({"V": sorted(V), "M": M, "value": q(value), "x": x, "y": y})
        if excess is None or value - M > excess:
            excess, worst_V = value - M, sorted(V)
    witness = {"fine": fine, "n_variables": len(labels), "n_sets": len(entries), "sets": entries}
    numbers = {
        "n": A.n,
        "fine": fine,
        "sets": len(entries),
        "max_excess": q(excess) if excess is not None else None,
        "worst_V": worst_V,
        "violated": excess is not None and excess > 0,
    }
    return witness, numbers


# ---------------------------------------------------------------------- checks
def _gp_or_inconclusive(A: PointConfiguration, claim: str, what: str) -> ClaimResult | None:
    if A.in_general_position:
        return None
    w = A.general_position_witness
    return ClaimResult(
        claim,
        "TI",
        "inconclusive",
        reason=f"{what} needs general position; points {list(w) if w else '?'} lie on a hyperplane",
    )


def check_p0_equals_p1(A: PointConfiguration, args: argparse.Namespace | None = None) -> ClaimResult:
    """``tripoly check p0-equals-p1``: TI Prop. 2 on ``A``, with the face-pair certificate."""
    bad = _gp_or_inconclusive(A, "TI-prop2", "the face-pair proof of P0 = P1")
    if bad:
        return bad
    w, nums = prop2_witness(A)
    verdict: Verdict = "holds-on-instances" if nums["holds"] else "refuted"
    cert = make_certificate("TI-prop2", verdict, [config_from(A)], {"instances": [w]}, nums)
    return ClaimResult("TI-prop2", "TI §2.4.1 Prop. 2", verdict, nums, [A.name], cert)


def check_p2_in_p0(A: PointConfiguration, args: argparse.Namespace | None = None) -> ClaimResult:
    """``tripoly check p2-in-p0``: TI Prop. 3 on ``A`` (LP duals; a point of P0 \\ P2)."""
    bad = _gp_or_inconclusive(A, "TI-prop3", "the cocircuit form of P2")
    if bad:
        return bad
    w, nums = prop3_witness(A)
    strict_expected = A.n >= A.d + 3
    ok = nums["p2_in_p0"] and (not nums["p0_in_p2"] if strict_expected else True)
    verdict: Verdict = "holds-on-instances" if ok else "refuted"
    cert = make_certificate("TI-prop3", verdict, [config_from(A)], {"instances": [w]}, nums)
    reason = "" if strict_expected else f"n = d+2: P0 {'=' if nums['p0_in_p2'] else '!='} P2"
    return ClaimResult("TI-prop3", "TI §2.4.1 Prop. 3", verdict, nums, [A.name], cert, reason=reason)


def check_convex_polygon_cut(A: PointConfiguration, args: argparse.Namespace | None = None) -> ClaimResult:
    """``tripoly check convex-polygon-cut``: TI Conj. 1 on ``A`` (``--fine``: empty triangles)."""
    fine = bool(getattr(args, "fine", False))
    w, nums = conj1_witness(A, fine)
    verdict: Verdict = "refuted" if nums["violated"] else "holds-on-instances"
    cert = make_certificate("TI-conj1", verdict, [config_from(A)], {"instances": [w]}, nums)
    return ClaimResult("TI-conj1", "TI §2.5 Conj. 1", verdict, nums, [A.name], cert, paper="conjecture")


def _parse_cuts(text: str) -> list[str]:
    return [c.strip() for c in (text or "").split(",") if c.strip()]


def check_integral_with_cuts(A: PointConfiguration, args: argparse.Namespace) -> ClaimResult:
    """``tripoly check integral-with-cuts --polytope NAME --cuts F1,F2``: vertex enumeration."""
    return integral_with_cuts(A, args.polytope, _parse_cuts(args.cuts), bool(getattr(args, "fine", False)))


def check_facet(A: PointConfiguration, args: argparse.Namespace) -> ClaimResult:
    """``tripoly check facet --polytope NAME --inequality JSON``."""
    if not args.inequality:
        raise InvalidConfiguration('facet needs --inequality \'{"coeffs": {"0,2": 1}, "rhs": 1}\'')
    try:
        spec = json.loads(args.inequality)
    except json.JSONDecodeError as e:
        raise InvalidConfiguration(f"--inequality is not JSON: {e.msg}") from None
    return facet_check(A, args.polytope, spec, bool(getattr(args, "fine", False)))


# ---------------------------------------------------------------------- cuts and facets
EDGE_POLYTOPES = ("P_rel", "relaxed_mwt", "P_ind", "P_max")
CERTIFIED_BASES = ("P_rel", "relaxed_mwt", "P2", "P0")
"""Polytopes whose rows the verifier rebuilds (a fractional vertex is then certified)."""
MAX_LISTED_VERTICES = 5000


def _polytope_with_cuts(
    A: PointConfiguration, name: str, cuts: Sequence[str], fine: bool
) -> tuple[Polytope, list[Any], str]:
    """The polytope ``name`` of ``A`` cut by every cut of the families; ``(P, cuts, kind)``."""
    from polytopes import builders, edge
    from polytopes import cuts as cutlib

    if name in EDGE_POLYTOPES:
        G: Any = edge.edge_graph(A, fine=True)
        fams = list(cuts)
        kind = "edge"
    elif name in builders.NAMES:
        if A.d != 2 and cuts:
            raise InvalidConfiguration(
                "the cut families live on planar triangles; the configuration is not planar"
            )
        G = edge.triangle_graph(A, fine=fine) if A.d == 2 else None
        fams = [f if f.startswith("triangle-") else f"triangle-{f}" for f in cuts]
        kind = "triangle"
    else:
        raise InvalidConfiguration(
            f"unknown polytope {name!r}; choose from {', '.join((*EDGE_POLYTOPES, *builders.NAMES))}"
        )
    bad = [f for f in fams if f not in cutlib.FAMILIES]
    if bad:
        raise InvalidConfiguration(
            f"unknown cut famil{'ies' if len(bad) > 1 else 'y'} {', '.join(bad)}; choose from {', '.join(cutlib.EDGE_FAMILIES)}"
        )
    made = [c for f in fams for c in cutlib.generate(f, G)]
    base = edge.build(name, A) if kind == "edge" else builders.build(name, A, fine=fine)
    P = base.intersect([c.constraint for c in made], origin=f"{name}+cuts") if made else base
    return P, made, kind


def _cut_json(c: Any) -> dict[str, Any]:
    return {
        "family": c.family,
        "support": [list(s) if isinstance(s, tuple) else s for s in c.support],
        "coeffs": [[list(lab), q(a)] for lab, a in c.terms],
        "rhs": q(c.constraint.rhs),
    }


def integral_with_cuts(
    A: PointConfiguration, name: str, cuts: Sequence[str], fine: bool = False
) -> ClaimResult:
    """Whether the polytope ``name`` of ``A`` with all cuts of the families ``cuts`` is
    integral (exact vertex enumeration by cddlib).

    Edge polytopes (``P_rel``, ``relaxed_mwt``, ``P_ind``, ``P_max``) take the edge families
    of :mod:`polytopes.cuts` on spanning edges; the triangle polytopes (``P2``, ``P0``, ...)
    take the triangle families (``clique`` means ``triangle-clique``).  The certificate
    lists the cuts; for ``P_rel``, ``relaxed_mwt``, ``P2`` and ``P0`` the verifier rebuilds
    the base rows, re-checks each cut by its family's rule, and confirms a fractional
    vertex exactly; an integral answer lists the vertices (each re-checked; that the list
    is complete is cddlib's vertex enumeration, which the verifier does not redo).
    """
    P, made, kind = _polytope_with_cuts(A, name, cuts, fine)
    r = P.is_integral()
    nv = len(r.fractional_vertices) + len(r.integral_vertices)
    numbers: dict[str, Any] = {
        "polytope": name,
        "cuts": {f: sum(1 for c in made if c.family == f) for f in sorted({c.family for c in made})},
        "vertices": nv,
        "fractional_vertices": len(r.fractional_vertices),
        "integral": r.integral,
    }
    verdict: Verdict = "verified" if r.integral else "refuted"
    witness: dict[str, Any] = {
        "polytope": name,
        "kind": kind,
        "fine": fine,
        "labels": [list(lab) for lab in P.labels],  # type: ignore[call-overload]
        "cuts": [_cut_json(c) for c in made],
    }
    if r.fractional_vertices:
        v = min(r.fractional_vertices, key=lambda u: sum(x.denominator for x in u))
        witness["fractional_vertex"] = _sparse(P.labels, v)
        numbers["example"] = {str(lab): q(x) for lab, x in zip(P.labels, v, strict=True) if x}
    else:  # the verifier enumerates the vertices again and compares the count
        witness["n_vertices"] = nv
    if not r.fractional_vertices and nv <= MAX_LISTED_VERTICES:
        witness["vertices"] = [_sparse(P.labels, v) for v in r.integral_vertices]
    reason = (
        "" if name in CERTIFIED_BASES else f"the verifier does not rebuild the rows of {name}: no certificate"
    )
    cert = (
        make_certificate("check:integral-with-cuts", verdict, config_from(A), witness, numbers)
        if not reason
        else {}
    )
    return ClaimResult(
        "check:integral-with-cuts", "TI §2.5 / KITT §3.1", verdict, numbers, [A.name], cert, reason=reason
    )


def _label(text: str) -> Simplex:
    try:
        return tuple(sorted(int(v) for v in str(text).replace("(", "").replace(")", "").split(",")))
    except ValueError:
        raise InvalidConfiguration(f'bad coordinate label {text!r}: use point indices like "0,2"') from None


def facet_check(A: PointConfiguration, name: str, spec: Any, fine: bool = False) -> ClaimResult:
    """Whether ``spec = {"coeffs": {"i,j": a, ...}, "rhs": b}`` (meaning ``a.x <= b``) is
    valid for the polytope ``name`` and defines a facet (:meth:`Polytope.face`).

    For ``P_ind`` (full-dimensional: it holds 0 and every unit vector) the certificate is
    ``dim P_ind = #edges`` affinely independent tight independent sets (a facet), the
    affine rank of all tight independent sets (a smaller face), or a violating
    independent set; the verifier re-derives validity by its own search.
    """
    from polytopes import Constraint

    if (
        not isinstance(spec, dict)
        or "coeffs" not in spec
        or "rhs" not in spec
        or not isinstance(spec["coeffs"], dict)
    ):
        raise InvalidConfiguration('the inequality must be {"coeffs": {"i,j": a, ...}, "rhs": b}')
    P, _, _ = _polytope_with_cuts(A, name, (), fine)
    coeffs = {_label(k): Fraction(str(v)) for k, v in spec["coeffs"].items()}
    unknown = [k for k in coeffs if k not in set(P.labels)]
    if unknown:
        raise InvalidConfiguration(
            f"{', '.join(map(str, unknown))} {'is' if len(unknown) == 1 else 'are'} not coordinates of {name}"
        )
    rhs = Fraction(str(spec["rhs"]))
    face = P.face(Constraint.from_dict(P.labels, coeffs, rhs))  # type: ignore[arg-type]
    numbers: dict[str, Any] = {
        "polytope": name,
        "valid": face.valid,
        "max": q(face.max_value) if face.max_value is not None else None,
        "face_dimension": face.dimension,
        "polytope_dimension": P.dimension,
        "facet": face.is_facet,
    }
    verdict: Verdict = "verified" if face.valid and face.is_facet else "refuted"
    cert: dict[str, Any] = {}
    reason = ""
    if name == "P_ind":
        labels = list(P.labels)
        witness: dict[str, Any] = {
            "coeffs": [[list(k), q(v)] for k, v in sorted(coeffs.items())],
            "rhs": q(rhs),
            "n_coordinates": len(labels),
            "valid": face.valid,
            "facet": face.is_facet,
        }
        if not face.valid:
            witness["violated_by"] = [list(labels[j]) for j, x in enumerate(face.violated_by[0]) if x]  # type: ignore[call-overload]
        else:
            witness["face_dimension"] = face.dimension
            tight = face.vertices
            if face.is_facet:
                base = tight[0]
                diffs = [[x - y for x, y in zip(v, base, strict=True)] for v in tight[1:]]
                _, piv = exact_rref([list(c) for c in zip(*diffs, strict=True)]) if diffs else ([], [])
                tight = (base, *(tight[k + 1] for k in piv))
            witness["tight_sets"] = [[list(labels[j]) for j, x in enumerate(v) if x] for v in tight]  # type: ignore[call-overload]
        cert = make_certificate("check:facet", verdict, config_from(A), witness, numbers)
    else:
        reason = f"certificates are made for P_ind only; {name}'s face was computed by cddlib"
    return ClaimResult("check:facet", "KITT §5", verdict, numbers, [A.name], cert, reason=reason)


INSTANCE_CHECKS: dict[str, Callable[[PointConfiguration, argparse.Namespace], ClaimResult]] = {
    "p0-equals-p1": check_p0_equals_p1,
    "p2-in-p0": check_p2_in_p0,
    "integral-with-cuts": check_integral_with_cuts,
    "convex-polygon-cut": check_convex_polygon_cut,
    "facet": check_facet,
}
