"""The Yousefi-Young claims of ``shared/CLAIMS.md`` (ids ``YY-*``), and the exact LP
certificates shared with :mod:`proofs.claims_kitt`.

The LP (1.1)/(1.2) over empty triangles is built by :func:`formulations.formulation2.
formulation2` (``fine=True``; its cocircuit rows are YY's (1.2)), solved by HiGHS
(:mod:`formulations.model`) and certified by :func:`formulations.certify.verify_basis`:
the basis is re-solved exactly, the duals symbolically in the square roots of the edge
lengths, and every reduced cost is signed exactly.  The certificates carry the optimal
point and the row duals as *linear forms in the edge lengths*; :mod:`proofs.verify_yy`
recomputes the rows from the points and checks feasibility, dual signs, complementary
slackness and the signs of all reduced costs (:func:`proofs.verify_kitt.check_lp_optimum`).

Costs follow YY §1: a triangle pays its hull edges fully and its other edges half, so a
triangulation costs its total edge length.

References
----------
.. [YY] A. Yousefi, N. E. Young, On a linear program for minimum-weight triangulation,
   SODA 2012 (full version, arXiv v1).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Hashable, Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np

from formulations.certify import BasisCertificate, verify_basis
from formulations.model import LPModel, LPSolution, from_system, solve_lp
from formulations.objectives import LinearCost, SqrtSum
from formulations.system import LinearSystem, Row
from geometry.configuration import PointConfiguration
from proofs.certificate import q

Sym = tuple[int, ...]
"""A square-root symbol: an edge ``(i, j)`` stands for its length, ``()`` for 1."""


# ====================================================================== exact LP certificates
@dataclass
class CertifiedLP:
    """An LP solved by HiGHS and certified exactly.

    Attributes
    ----------
    basis : BasisCertificate
        :func:`formulations.certify.verify_basis`'s verdict (``basis.optimal``).
    x : dict
        Exact optimal point ``{column: value}`` (nonzeros).
    value : SqrtSum
        The optimum (minimization sign).
    duals : dict
        Row duals ``{row: {symbol: coefficient}}`` (nonzero forms), true (unscaled) rows.
    """

    basis: BasisCertificate
    x: dict[int, Fraction]
    value: SqrtSum | None
    duals: dict[int, dict[Sym, Fraction]]

    @property
    def optimal(self) -> bool:
        """Whether the basis is exactly optimal."""
        return self.basis.optimal

    def witness(self, row_key: Callable[[int], Any], col_key: Callable[[int], Any]) -> dict[str, Any]:
        """The JSON part for :func:`proofs.verify_kitt.check_lp_optimum`."""
        return {
            "x": [[col_key(j), q(v)] for j, v in sorted(self.x.items())],
            "duals": [[row_key(i), form_json(f)] for i, f in sorted(self.duals.items())],
        }


def form_json(form: dict[Sym, Fraction]) -> list[list[Any]]:
    """A linear form in edge lengths as ``[[edge or [], "p/q"], ...]``."""
    return [[list(s), q(c)] for s, c in sorted(form.items()) if c]


def form_value(form: dict[Sym, Fraction], A: PointConfiguration) -> SqrtSum:
    """The exact number a form stands for."""
    return SqrtSum((Fraction(1) if not s else _sq(A, s), c) for s, c in form.items())


def _sq(A: PointConfiguration, e: Sequence[int]) -> Fraction:
    p, r = A.points[e[0]], A.points[e[1]]
    return (p[0] - r[0]) ** 2 + (p[1] - r[1]) ** 2


def edge_cost(A: PointConfiguration, columns: Sequence[Sym], coeffs: Sequence[dict[Sym, Fraction]],
              sense: str = "min") -> tuple[LinearCost, list[Sym]]:
    """A :class:`LinearCost` whose square roots are edge lengths (symbols) and 1.

    ``coeffs[j]`` gives column ``j``'s cost as ``{symbol: coefficient}``; returns the cost
    and the symbol of each radicand."""
    syms: list[Sym] = []
    pos: dict[Sym, int] = {}
    terms: list[dict[int, Fraction]] = []
    for row in coeffs:
        t: dict[int, Fraction] = {}
        for s, c in row.items():
            if s not in pos:
                pos[s] = len(syms)
                syms.append(s)
            t[pos[s]] = t.get(pos[s], Fraction(0)) + Fraction(c)
        terms.append(t)
    rads = tuple(Fraction(1) if not s else _sq(A, s) for s in syms)
    vals = np.array([sum(float(c) * math.sqrt(float(rads[k])) for k, c in t.items()) for t in terms])
    return LinearCost("custom", "min" if sense == "min" else "max", vals, rads, terms), syms


def _dual_forms(model: LPModel, cost: LinearCost, sol: LPSolution, syms: Sequence[Sym]) -> dict[int, dict[Sym, Fraction]]:
    """HiGHS' basis duals as exact forms in the square roots (the computation inside
    :func:`formulations.certify.verify_basis`, redone here because the certificate needs
    the duals themselves): ``A[N, B]^T Y = E_B`` over the nonbasic rows ``N`` and basic
    columns ``B``; the dual of the true row ``i`` is ``row_den[i] * Y[i]``.

    Solved in floating point by a sparse LU, rounded to rationals of small denominators
    and checked exactly (sparse products); if the check fails, solved exactly by flint.
    """
    import scipy.sparse
    import scipy.sparse.linalg

    from formulations.certify import BASIC

    E = model.exact
    cs, rs = sol.col_status, sol.row_status
    assert cs is not None and rs is not None
    B = [j for j in range(E.n_cols) if cs[j] == BASIC]
    N = [i for i in range(E.n_rows) if rs[i] != BASIC]
    k = len(B)
    if not k:
        return {}
    bpos = {j: c for c, j in enumerate(B)}
    rad = sorted({kk for j in B for kk in cost.terms[j]})
    rpos = {kk: t for t, kk in enumerate(rad)}
    ent = [(bpos[j], r, a) for r, i in enumerate(N) for j, a in E.row(i) if j in bpos]
    rhs_ent = [(bpos[j], rpos[kk], c) for j in B for kk, c in cost.terms[j].items()]
    Y: list[list[Fraction]] | None = None
    D = 720720  # lcm(1..16): the duals of these bases have small denominators
    try:
        rows_i = np.array([p for p, _, _ in ent], dtype=np.int64)
        cols_i = np.array([r for _, r, _ in ent], dtype=np.int64)
        vals_i = np.array([a for _, _, a in ent], dtype=np.int64)
        MT = scipy.sparse.csc_matrix((vals_i.astype(float), (rows_i, cols_i)), shape=(k, k))
        Dr = 1
        for _, _, c in rhs_ent:
            Dr = Dr * c.denominator // math.gcd(Dr, c.denominator)
        R = np.zeros((k, len(rad)), dtype=np.int64)
        for p, t, c in rhs_ent:
            R[p, t] = int(c * Dr)
        small = np.abs(vals_i).max(initial=0) < 2**10 and k < 2**12 and np.abs(R).max(initial=0) < 2**20
        if small:
            Yf = scipy.sparse.linalg.splu(MT).solve(R.astype(float)).reshape(k, len(rad))
            Yi = np.rint(Yf * D)
            if np.all(np.abs(Yi) < 2**40):
                Yi = Yi.astype(np.int64)
                MTi = scipy.sparse.csr_matrix((vals_i, (rows_i, cols_i)), shape=(k, k), dtype=np.int64)
                # exact in int64: |sum| < 2^12 * 2^10 * 2^40 < 2^63
                if np.array_equal(MTi @ Yi, R * D):
                    Y = [[Fraction(int(v), D * Dr) for v in row] for row in Yi]
    except (RuntimeError, ValueError):  # singular in floats: fall back to exact
        Y = None
    if Y is None:
        import flint

        MTq = flint.fmpq_mat(k, k)
        for p, r, a in ent:
            MTq[p, r] = a
        Rq = flint.fmpq_mat(k, max(1, len(rad)))
        for p, t, c in rhs_ent:
            Rq[p, t] = flint.fmpq(c.numerator, c.denominator)
        Ys = MTq.solve(Rq)
        Y = [[Fraction(int(Ys[r, t].p), int(Ys[r, t].q)) for t in range(len(rad))] for r in range(k)]
    out: dict[int, dict[Sym, Fraction]] = {}
    for r, i in enumerate(N):
        f = {syms[kk]: Y[r][t] * E.row_den[i] for t, kk in enumerate(rad) if Y[r][t]}
        if f:
            out[i] = f
    return out


def certified_lp(system: LinearSystem, cost: LinearCost, syms: Sequence[Sym], upper_one: bool = True) -> CertifiedLP:
    """Solve ``min cost . x`` over the system with HiGHS and certify the basis exactly."""
    model = from_system(system, upper_one=upper_one)
    sol = solve_lp(model, cost.values)
    if sol.status != "optimal":
        from tripoly.errors import SolverFailed

        raise SolverFailed(f"HiGHS: {sol.status} on {system.name}")
    basis = verify_basis(model, cost, sol)
    duals = _dual_forms(model, cost, sol, syms) if basis.optimal else {}
    return CertifiedLP(basis, dict(basis.x), basis.value, duals)


def system_from_rows(labels: Sequence[Hashable], rows: Sequence[tuple[dict[int, Fraction], str, Fraction]],
                     upper: Fraction | None = Fraction(1), name: str = "") -> LinearSystem:
    """A :class:`LinearSystem` with bounds ``0 <= x <= upper``."""
    return LinearSystem(labels, [Row(c, s, Fraction(b), "") for c, s, b in rows],
                        lower=[Fraction(0)] * len(labels), upper=[upper] * len(labels), name=name)


# ====================================================================== the (1.2) LP
Tri = tuple[int, int, int]
Edge = tuple[int, int]


@dataclass
class TriangleLP:
    """The (1.2) LP of a configuration or region with the YY costs, and its certificate."""

    tris: list[Tri]
    boundary: set[Edge]
    keys: list[list[Any]]
    lp: CertifiedLP
    rows: list[tuple[dict[int, Fraction], str, Fraction]]

    @property
    def support(self) -> list[Tri]:
        """Triangles with positive value at the optimum."""
        return [self.tris[j] for j in sorted(self.lp.x)]

    @property
    def integral(self) -> bool:
        """Whether the optimum is a 0/1 vector."""
        return all(v == 1 for v in self.lp.x.values())

    def witness(self) -> dict[str, Any]:
        """``x`` and ``duals`` for :func:`proofs.verify_yy.check_triangle_lp`."""
        return self.lp.witness(lambda i: self.keys[i], lambda j: list(self.tris[j]))


def hull_edges(A: PointConfiguration) -> set[Edge]:
    """The edges between consecutive hull vertices."""
    from geometry.hull import hull_facets

    return {tuple(sorted(f)) for f in hull_facets(A) if len(f) == 2}  # type: ignore[misc]


def yy_costs(A: PointConfiguration, tris: Sequence[Tri], boundary: set[Edge]) -> tuple[LinearCost, list[Sym]]:
    """YY §1 costs on triangles: boundary edges full length, the others half."""
    half, one = Fraction(1, 2), Fraction(1)
    rows = []
    for t in tris:
        rows.append({e: (one if e in boundary else half) for e in ((t[0], t[1]), (t[0], t[2]), (t[1], t[2]))})
    return edge_cost(A, tris, rows)


def region_rows(A: PointConfiguration, tris: Sequence[Tri], boundary: set[Edge]
                ) -> tuple[list[tuple[dict[int, Fraction], str, Fraction]], list[list[Any]]]:
    """Rows (1.2) over the columns ``tris``: interior edges ``left - right = 0``, boundary
    edges ``sum = 1`` (their triangles lie on the region's side)."""
    acc: dict[Edge, dict[int, Fraction]] = {}
    for j, t in enumerate(tris):
        for a, b, c in ((t[0], t[1], t[2]), (t[0], t[2], t[1]), (t[1], t[2], t[0])):
            acc.setdefault((a, b), {})[j] = Fraction(A.orientation((a, b, c)))
    rows, keys = [], []
    for e in sorted(set(acc) | boundary):
        co = acc.get(e, {})
        if e in boundary:
            rows.append(({j: Fraction(1) for j in co}, "==", Fraction(1)))
        else:
            rows.append((co, "==", Fraction(0)))
        keys.append(["edge", *e])
    return rows, keys


def triangle_lp(A: PointConfiguration, tris: Sequence[Tri] | None = None, boundary: set[Edge] | None = None) -> TriangleLP:
    """Solve and certify the (1.2) LP with YY costs.

    Default: all empty triangles of ``A`` (:func:`geometry.empty.empty_simplices`) with
    the rows of :func:`formulations.formulation2.formulation2` (``fine=True``, cocircuit
    form = YY (1.2)); otherwise the columns ``tris`` of a region with ``boundary``.
    """
    import ast

    if tris is None:
        from formulations.formulation2 import formulation2

        S = formulation2(A, fine=True, form="cocircuit")
        tris = [tuple(t) for t in S.labels]  # type: ignore[misc]
        boundary = hull_edges(A)
        keys = [["edge", *ast.literal_eval(r.name.removeprefix("cocircuit "))] for r in S.rows]
        system = LinearSystem(S.labels, S.rows, lower=S.lower, upper=[None] * len(S.labels), name=S.name)
        rows = [(dict(r.coeffs), r.sense, Fraction(r.rhs)) for r in S.rows]
    else:
        assert boundary is not None
        tris = [tuple(sorted(t)) for t in tris]  # type: ignore[misc]
        rows, keys = region_rows(A, tris, boundary)
        system = system_from_rows(tris, rows, upper=None, name="(1.2) over a region")
    cost, syms = yy_costs(A, tris, boundary)
    lp = certified_lp(system, cost, syms, upper_one=False)
    return TriangleLP(list(tris), set(boundary), keys, lp, rows)


def _reduced_costs(A: PointConfiguration, T: TriangleLP, duals: dict[int, dict[Sym, Fraction]]
                   ) -> list[tuple[int, Fraction]]:
    """Exact sign and a rigorous lower bound of every reduced cost ``c_j - sum_i y_i a_ij``:
    interval evaluation (lengths bracketed by integer square roots, 64 bits) decides
    almost all; the others are summed exactly and signed by :meth:`SqrtSum.sign`."""
    cost, syms = yy_costs(A, T.tris, T.boundary)
    bits = 64
    iv: dict[Sym, tuple[int, int]] = {}

    def sym_iv(s: Sym) -> tuple[int, int]:
        got = iv.get(s)
        if got is None:
            r = Fraction(1) if not s else _sq(A, s)
            a = math.isqrt((r.numerator << (2 * bits)) // r.denominator)
            got = iv[s] = (a, a + 1)
        return got

    def form_iv(f: dict[Sym, Fraction]) -> tuple[Fraction, Fraction]:
        """Rigorous bounds: integer square roots scaled by 2^64, one common denominator."""
        D = 1
        for c in f.values():
            D = D * c.denominator // math.gcd(D, c.denominator)
        lo = hi = 0
        for s, c in f.items():
            a, b = sym_iv(s)
            C = c.numerator * (D // c.denominator)
            if C > 0:
                lo += C * a
                hi += C * b
            else:
                lo += C * b
                hi += C * a
        return Fraction(lo, D << bits), Fraction(hi, D << bits)

    yiv = {i: form_iv(y) for i, y in duals.items()}
    col_dual: dict[int, list[tuple[int, Fraction]]] = {}
    for i in duals:
        for j, a in T.rows[i][0].items():
            col_dual.setdefault(j, []).append((i, a))
    out: list[tuple[int, Fraction]] = []
    for j in range(len(T.tris)):
        c = {syms[k]: v for k, v in cost.terms[j].items()}
        lo, hi = form_iv(c)
        for i, a in col_dual.get(j, ()):
            ylo, yhi = yiv[i]
            lo, hi = (lo - a * yhi, hi - a * ylo) if a > 0 else (lo - a * ylo, hi - a * yhi)
        if lo > 0:
            out.append((1, lo))
            continue
        if hi < 0:
            out.append((-1, lo))
            continue
        acc = dict(c)
        for i, a in col_dual.get(j, ()):
            for sym, v in duals[i].items():
                acc[sym] = acc.get(sym, Fraction(0)) - a * v
        acc = {sym: v for sym, v in acc.items() if v}
        out.append((form_value(acc, A).sign() if acc else 0, lo))
    return out


def make_unique(A: PointConfiguration, T: TriangleLP) -> bool:
    """Try to prove that the certified optimum is the only optimal solution, by making
    the duals strictly complementary; returns whether it succeeded.

    With duals ``y`` and reduced costs ``d``, let ``Z`` be the columns off the support with
    ``d_j = 0`` (exactly).  The optimal face is ``{x >= 0, Ax = b, x_j = 0 off Z ∪ S}``.  A
    second LP, ``min -sum_{j in Z} x_j`` over it (rational costs, certified exactly), has
    optimum 0 iff the face is the single point; its duals ``y'`` then satisfy
    ``y' a_j <= -1`` on ``Z`` and ``= 0`` on the support, and ``y + eps y'`` (``eps`` below
    ``d_j / (y' a_j)`` wherever that is positive, from rigorous intervals) is an optimal dual
    with ``d_j > 0`` off the support.  The duals of ``T`` are replaced by it.  The verifier
    then only checks strict signs and the independence of the support columns.
    """
    d = _reduced_costs(A, T, T.lp.duals)
    S = set(T.lp.x)
    Z = [j for j in range(len(T.tris)) if j not in S and d[j][0] == 0]
    if any(d[j][0] < 0 for j in range(len(T.tris))):
        return False
    if not Z:
        return True
    cols = sorted(S | set(Z))
    pos = {j: k for k, j in enumerate(cols)}
    rows2 = [({pos[j]: a for j, a in co.items() if j in pos}, sense, rhs) for co, sense, rhs in T.rows]
    zset = set(Z)
    cost2, syms2 = edge_cost(A, [T.tris[j] for j in cols], [{(): Fraction(-1)} if j in zset else {} for j in cols])
    lp2 = certified_lp(system_from_rows([T.tris[j] for j in cols], rows2, upper=None), cost2, syms2, upper_one=False)
    if not lp2.optimal or lp2.value is None or lp2.value.sign() != 0:
        return False
    ya: dict[int, Fraction] = {}
    for i, y in lp2.duals.items():
        c = y.get((), Fraction(0))
        for j, a in T.rows[i][0].items():
            ya[j] = ya.get(j, Fraction(0)) + a * c
    eps = Fraction(1)
    for j in range(len(T.tris)):
        if j in zset or j in S or ya.get(j, 0) <= 0:
            continue
        lo = d[j][1]
        if lo <= 0:
            return False
        eps = min(eps, lo / (2 * ya[j]))
    new = {i: dict(y) for i, y in T.lp.duals.items()}
    for i, y in lp2.duals.items():
        c = y.get((), Fraction(0))
        if c:
            f = new.setdefault(i, {})
            f[()] = f.get((), Fraction(0)) + eps * c
            if not f[()]:
                del f[()]
    new = {i: f for i, f in new.items() if f}
    d2 = _reduced_costs(A, T, new)
    if any(d2[j][0] <= 0 for j in range(len(T.tris)) if j not in S) or any(d2[j][0] != 0 for j in S):
        return False  # pragma: no cover - by construction
    T.lp.duals = new
    return True


# ====================================================================== common instances
from proofs.catalog import claim  # noqa: E402
from proofs.certificate import config_from, make_certificate  # noqa: E402
from proofs.result import ClaimResult, Verdict  # noqa: E402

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


def _segments_meet(p: Sequence[Fraction], r: Sequence[Fraction], a: Sequence[Fraction], b: Sequence[Fraction]) -> bool:
    """Whether the closed segments ``pr`` and ``ab`` meet (exact)."""
    o1, o2 = _orient_pt(p, r, a), _orient_pt(p, r, b)
    o3, o4 = _orient_pt(a, b, p), _orient_pt(a, b, r)
    if o1 != o2 and o3 != o4:
        return True

    def on(u: Sequence[Fraction], v: Sequence[Fraction], w: Sequence[Fraction]) -> bool:
        return _orient_pt(u, v, w) == 0 and min(u[0], v[0]) <= w[0] <= max(u[0], v[0]) and min(u[1], v[1]) <= w[1] <= max(u[1], v[1])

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
    tris = [tuple(t) for t in F2.labels]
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
    seps = [[i, k, list(separating(faces[i][0], faces[k][0]))]  # type: ignore[arg-type]
            for i, k in itertools.combinations(range(len(faces)), 2) if faces[i][1] == faces[k][1]]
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
        found = None
        if r.rhs == 1:
            i = index.get(pos)
            if i is not None and not neg:
                found = [i, -1, list(e), 1]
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
    numbers = {"n": A.n, "empty_triangles": m, "rows_1_2": len(F2.rows), "chamber_rows": len(CH.rows),
               "rank": ra0, "faces": n_faces, "samples": len(faces), "same_affine_space": same,
               "all_rows_paired": covered}
    return witness, numbers


def ast_key(name: str) -> tuple[int, int]:
    """The edge of a ``"cocircuit (i, j)"`` row name."""
    import ast

    return tuple(ast.literal_eval(name.removeprefix("cocircuit ")))  # type: ignore[return-value]


@claim("YY-forms", "YY §1 (1.1), (1.2)", "the point-covering LP (1.1) and the edge form (1.2) have the same feasible set")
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
    lab = [tuple(t) for t in S.labels]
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
    """Random points sorted by angle around their centroid: a simple (star-shaped)
    polygon, checked exactly (every turn around the centroid is counter-clockwise and
    less than pi); the seed is advanced until that holds."""
    import math as _m

    from geometry.named import random_planar

    while True:
        A = random_planar(n, seed=seed, bound=BOUND)
        cx = sum(p[0] for p in A.points) / n
        cy = sum(p[1] for p in A.points) / n
        order = sorted(range(n), key=lambda i: _m.atan2(float(A.points[i][1] - cy), float(A.points[i][0] - cx)))
        pts = [A.points[i] for i in order]
        ok = all(_orient_pt((cx, cy), pts[i], pts[(i + 1) % n]) > 0 for i in range(n))
        if ok:
            return PointConfiguration(pts, name=f"star-polygon:{n}:seed={seed}"), list(range(n))
        seed += 1000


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
        if any(len({a, b, u, v}) == 4 and o(a, b, u) * o(a, b, v) < 0 and o(u, v, a) * o(u, v, b) < 0 for u, v in sides):
            continue
        ok.add(tuple(sorted((a, b))))  # type: ignore[arg-type]
    return [t for t in itertools.combinations(sorted(order), 3) if all(e in ok for e in _edges3(t))]


@claim("YY-polygon", "YY §1", "for convex and simple polygons the LP has integral extreme points and its optimum equals the O(n^3) DP")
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
    for k, (n, seed) in enumerate(SIMPLE_INSTANCES):
        A, order = _star_polygon(n, seed)
        tris = polygon_triangles(A, order)
        bnd = {tuple(sorted((order[i], order[(i + 1) % n]))) for i in range(n)}
        T = triangle_lp(A, tris, bnd)  # type: ignore[arg-type]
        # the DP (floats) on the allowed diagonals
        diag = sorted(_tri_edges(tris) - bnd)
        di = np.array([min(a, b) for a, b in diag])
        dj = np.array([max(a, b) for a, b in diag])
        dl = np.array([math.sqrt(float(_sq(A, e))) for e in diag])
        dtri, dcost, _ = triangulate_polygons([np.array(order)], np.zeros(len(diag), dtype=int), di, dj, dl)
        dp_tris = [tuple(sorted(int(v) for v in t)) for t in dtri.tolist()]
        dp_weight = form_value({e: Fraction(1) for e in _tri_edges(dp_tris)}, A)
        lp_ok = T.lp.optimal and T.integral and T.lp.value is not None
        equal = bool(lp_ok and (T.lp.value - dp_weight).sign() == 0)  # type: ignore[operator]
        configs.append(config_from(A))
        ws.append({"kind": "simple", "polygon": order, "lp": T.witness(), "n_triangles": len(tris)})
        simple.append({"n": n, "triangles": len(tris), "lp_integral": lp_ok, "lp_value": float(T.lp.value or 0),
                       "dp_value": float(dp_weight), "equal": equal, "same_triangulation": sorted(T.support) == sorted(dp_tris)})
    ok = all(convex_ok) and all(s["equal"] for s in simple)
    verdict: Verdict = "holds-on-instances" if ok else "refuted"
    numbers: dict[str, Any] = {"convex": convex, "simple": simple,
                               "cost": "convex: any linear cost (DP duality); simple: the lengths (YY §1)"}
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
                if u in dist and _orient_pt(A.points[center], A.points[poly[u % k]], A.points[poly[v % k]]) > 0:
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
    cost, _ = yy_costs(A, [tuple(t) for t in S.labels], hull_edges(A))  # type: ignore[misc]
    sol = solve_mip(model, cost.values)
    mwt_tris = [tuple(int(v) for v in S.labels[j]) for j in range(len(S.labels)) if sol.x[j] > 0.5]
    mwt = form_value({e: Fraction(1) for e in _tri_edges(mwt_tris)}, A)
    star = star_dp_mwt(A)
    lp = T.lp.value
    below = bool(T.lp.optimal and lp is not None and (lp - mwt).sign() < 0)
    verdict: Verdict = "verified" if below else "refuted"
    vals = sorted({q(v) for v in T.lp.x.values()})
    numbers: dict[str, Any] = {
        "lp_value": float(lp) if lp is not None else None, "mwt_weight": float(mwt), "star_dp_weight": star,
        "ratio": float(mwt) / float(lp) if lp else None, "lp_fractional": not T.integral,
        "lp_values": vals, "lp_support": len(T.lp.x), "empty_triangles": len(T.tris),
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


@claim("YY-forced", "YY §4 Lemmas 4.1, 4.2", "edges proved in (beta, YXY, maximality) get LP weight 1, edges proved out (diamond, independence, LMT) weight 0, in every optimal LP solution")
def forced() -> ClaimResult:
    """Skeleton of :func:`formulations.mwt.mwt_skeleton` against the unique certified LP
    optimum (strictly complementary duals, :func:`make_unique`): it is a triangulation, so
    every edge has weight 0 or 1 in every optimal solution."""
    configs, ws, per, ok = [], [], [], []
    for D in _forced_instances():
        sup = _tri_edges(D.T.support)
        fixed_in = {e for es in D.rule_in.values() for e in es}
        good_in = fixed_in <= sup
        good_out = not (set(D.out) & sup)
        holds = D.unique and D.T.integral and good_in and good_out
        ok.append(holds)
        configs.append(config_from(D.A))
        ws.append({"lp": D.T.witness(), "rule_in": {r: [list(e) for e in es] for r, es in D.rule_in.items()},
                   "out": [list(e) for e in D.out]})
        per.append({"n": D.A.n, "unique_optimum": D.unique, "integral": D.T.integral,
                    "fixed_in": {r: len(es) for r, es in D.rule_in.items()}, "fixed_out": len(D.out),
                    "in_weight_1": good_in, "out_weight_0": good_out,
                    "lp_value": float(D.T.lp.value) if D.T.lp.value is not None else None,
                    "solver_weight": D.solver_weight})
    verdict: Verdict = "holds-on-instances" if all(ok) else "inconclusive"
    numbers: dict[str, Any] = {"instances": per, "fixed_in": sum(sum(p["fixed_in"].values()) for p in per),
                               "fixed_out": sum(p["fixed_out"] for p in per)}
    reason = ("exact certificates for n = 20, 30, 40 (the exact LP certificate over all empty triangles is "
              "dense in C(n, 2) rows; n up to 200 is beyond the catalog's time budget)")
    if not all(ok):
        reason = "an LP optimum could not be certified unique and integral on some instance; " + reason
    cert = make_certificate("YY-forced", verdict, configs, {"instances": ws}, numbers)
    return ClaimResult("YY-forced", "", verdict, numbers, [c["name"] for c in configs], cert, reason=reason)


@claim("YY-prop41", "YY §4 Prop. 4.1", "if the heuristics' edges leave only empty faces, every optimal extreme point of the LP is a triangulation")
def prop41() -> ClaimResult:
    """Instances solved by the heuristics (no face with points inside, i.e. the proved
    edges connect all points): the certified LP optimum is unique and a triangulation."""
    configs, ws, per, ok = [], [], [], []
    for D in _forced_instances():
        fixed_in = sorted({e for es in D.rule_in.values() for e in es})
        applicable = D.faces_with_holes == 0
        holds = (not applicable) or (D.unique and D.T.integral)
        ok.append(holds)
        configs.append(config_from(D.A))
        ws.append({"lp": D.T.witness(), "skeleton": [list(e) for e in fixed_in], "applicable": applicable})
        per.append({"n": D.A.n, "faces_with_holes": D.faces_with_holes, "applicable": applicable,
                    "unique_optimum": D.unique, "triangulation": D.T.integral, "skeleton_edges": len(fixed_in)})
    n_app = sum(p["applicable"] for p in per)
    verdict: Verdict = ("holds-on-instances" if all(ok) else "refuted") if n_app else "inconclusive"
    numbers: dict[str, Any] = {"instances": per, "applicable": n_app}
    cert = make_certificate("YY-prop41", verdict, configs, {"instances": ws}, numbers)
    reason = "" if n_app else "no instance was solved by the heuristics"
    return ClaimResult("YY-prop41", "", verdict, numbers, [c["name"] for c in configs], cert, reason=reason)


# ====================================================================== YY-circle
CIRCLE_RADIUS = 5 * 13 * 17 * 29
"""Integer points on the circle of this radius (324 of them) keep the coordinates small."""
CIRCLE_POINTS, CIRCLE_SEEDS = 49, (0, 1, 2, 3)


def circle_center(k: int, seed: int) -> PointConfiguration:
    """The center ``(0, 0)`` (point 0) and ``k`` random integer points of the circle of
    radius :data:`CIRCLE_RADIUS` (no two antipodal, so general position), by angle."""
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


@claim("YY-circle", "YY §1, footnote 3", "center + random points on a circle: solved by the LP but not by the LMT-skeleton heuristic", "exists")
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
            numbers: dict[str, Any] = {"n": A.n, "seed": seed, "faces_with_holes": D.faces_with_holes,
                                       "skeleton_edges": len(fixed_in),
                                       "center_edges_in_skeleton": sum(1 for e in fixed_in if 0 in e),
                                       "lp_value": float(D.T.lp.value or 0), "empty_triangles": len(D.T.tris),
                                       "mwt_center_degree": sum(1 for e in _tri_edges(D.T.support) if 0 in e),
                                       "tried": tried}
            witness = {"center": 0, "lp": D.T.witness(), "skeleton": [list(e) for e in fixed_in]}
            cert = make_certificate("YY-circle", "verified", config_from(A), witness, numbers)
            return ClaimResult("YY-circle", "", "verified", numbers, [A.name], cert)
    return ClaimResult("YY-circle", "", "inconclusive", {"tried": tried}, [], {},
                       reason=f"no seed in {CIRCLE_SEEDS} gave a heuristic failure solved by the LP")
