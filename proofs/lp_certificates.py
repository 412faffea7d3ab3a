"""Exact LP certificates for the claims: HiGHS' basis re-solved, duals as forms.

An LP is solved by HiGHS (:func:`formulations.model.solve_lp`) and its basis certified by
:func:`formulations.certify.verify_basis` (primal in rationals, duals symbolically in the
square roots of the costs, every reduced cost signed exactly).  For the certificates the
row duals themselves are needed: :func:`_dual_forms` recomputes them as *linear forms in
the edge lengths* (``{(i, j): c}`` for ``c |p_i p_j|``, ``{(): c}`` for ``c``), which
:func:`proofs.verify_lp.check_lp_optimum` re-checks from the points alone.

The (1.2) LP of Yousefi-Young over empty triangles (:func:`triangle_lp`) uses the costs of
YY §1 -- a triangle pays its boundary edges fully and its other edges half, so a
triangulation costs its total length -- and :func:`make_unique` turns an optimal dual into
a strictly complementary one when the optimum is unique, so that uniqueness is certified
too.  Used by :mod:`proofs.claims_kitt` and :mod:`proofs.claims_yy`.

References
----------
.. [YY] A. Yousefi, N. E. Young, On a linear program for minimum-weight triangulation,
   SODA 2012 (full version, arXiv v1), §1 (LP (1.1), (1.2), the cost c(t)).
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
from formulations.system import LinearSystem, Row, Sense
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
    """The exact number a form stands for.

    >>> A = PointConfiguration([[0, 0], [3, 4], [3, 0]])
    >>> form_value({(0, 1): Fraction(1), (1, 2): Fraction(1, 2), (): Fraction(-7)}, A).sign()
    0
    """
    return SqrtSum((Fraction(1) if not s else sq_length(A, s), c) for s, c in form.items())


def sq_length(A: PointConfiguration, e: Sequence[int]) -> Fraction:
    p, r = A.points[e[0]], A.points[e[1]]
    return (p[0] - r[0]) ** 2 + (p[1] - r[1]) ** 2


def edge_cost(
    A: PointConfiguration, columns: Sequence[Sym], coeffs: Sequence[dict[Sym, Fraction]], sense: str = "min"
) -> tuple[LinearCost, list[Sym]]:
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
    rads = tuple(Fraction(1) if not s else sq_length(A, s) for s in syms)
    vals = np.array([sum(float(c) * math.sqrt(float(rads[k])) for k, c in t.items()) for t in terms])
    return LinearCost("custom", "min" if sense == "min" else "max", vals, rads, terms), syms


def _dual_forms(
    model: LPModel, cost: LinearCost, sol: LPSolution, syms: Sequence[Sym]
) -> dict[int, dict[Sym, Fraction]]:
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
                    out_f: dict[int, dict[Sym, Fraction]] = {}
                    den = D * Dr
                    for r, t in zip(*np.nonzero(Yi), strict=True):
                        i = N[int(r)]
                        out_f.setdefault(i, {})[syms[rad[int(t)]]] = Fraction(
                            int(Yi[r, t]) * E.row_den[i], den
                        )
                    return out_f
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


def certified_lp(
    system: LinearSystem, cost: LinearCost, syms: Sequence[Sym], upper_one: bool = True
) -> CertifiedLP:
    """Solve ``min cost . x`` over the system with HiGHS and certify the basis exactly.

    When the exact check rejects HiGHS' basis (a reduced cost of the wrong sign below
    HiGHS' tolerance, as in near-degenerate symmetric instances), HiGHS is rerun with
    feasibility tolerances 1e-10 and 1e-12, then without presolve."""
    from formulations.model import SolverOptions
    from geometry.errors import SolverFailed

    model = from_system(system, upper_one=upper_one)
    tries = (
        None,
        SolverOptions(tolerance=1e-10),
        SolverOptions(tolerance=1e-12),
        SolverOptions(tolerance=1e-12, presolve=False, random_seed=1),
    )
    basis = None
    for opt in tries:
        sol = solve_lp(model, cost.values, opt)
        if sol.status != "optimal":
            raise SolverFailed(f"HiGHS: {sol.status} on {system.name}")
        basis = verify_basis(model, cost, sol)
        if basis.optimal:
            return CertifiedLP(basis, dict(basis.x), basis.value, _dual_forms(model, cost, sol, syms))
    assert basis is not None
    return CertifiedLP(basis, dict(basis.x), basis.value, {})


def _sense(s: str) -> Sense:
    if s not in ("<=", ">=", "=="):
        raise ValueError(f"bad row sense {s!r}")
    return s  # type: ignore[return-value]


def system_from_rows(
    labels: Sequence[Hashable],
    rows: Sequence[tuple[dict[int, Fraction], str, Fraction]],
    upper: Fraction | None = Fraction(1),
    name: str = "",
) -> LinearSystem:
    """A :class:`LinearSystem` with bounds ``0 <= x <= upper``."""
    return LinearSystem(
        labels,
        [Row(c, _sense(s), Fraction(b), "") for c, s, b in rows],
        lower=[Fraction(0)] * len(labels),
        upper=[upper] * len(labels),
        name=name,
    )


# ====================================================================== the (1.2) LP
Tri = tuple[int, ...]
Edge = tuple[int, ...]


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
    rows: list[dict[Sym, Fraction]] = []
    for t in tris:
        rows.append({e: (one if e in boundary else half) for e in ((t[0], t[1]), (t[0], t[2]), (t[1], t[2]))})
    return edge_cost(A, tris, rows)


def region_rows(
    A: PointConfiguration, tris: Sequence[Tri], boundary: set[Edge]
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


def triangle_lp(
    A: PointConfiguration, tris: Sequence[Tri] | None = None, boundary: set[Edge] | None = None
) -> TriangleLP:
    """Solve and certify the (1.2) LP with YY costs.

    Default: all empty triangles of ``A`` (:func:`geometry.empty.empty_simplices`) with
    the rows of :func:`formulations.formulation2.formulation2` (``fine=True``, cocircuit
    form = YY (1.2)); otherwise the columns ``tris`` of a region with ``boundary``.
    """
    import ast

    if tris is None:
        from formulations.formulation2 import formulation2

        S = formulation2(A, fine=True, form="cocircuit")
        tris = [tuple(int(v) for v in t) for t in S.labels]  # type: ignore[attr-defined]
        boundary = hull_edges(A)
        keys = [["edge", *ast.literal_eval(r.name.removeprefix("cocircuit "))] for r in S.rows]
        system = LinearSystem(S.labels, S.rows, lower=S.lower, upper=[None] * len(S.labels), name=S.name)
        rows: list[tuple[dict[int, Fraction], str, Fraction]] = [
            (dict(r.coeffs), str(r.sense), Fraction(r.rhs)) for r in S.rows
        ]
    else:
        assert boundary is not None
        tris = [tuple(sorted(t)) for t in tris]  # type: ignore[misc]
        rows, keys = region_rows(A, tris, boundary)
        system = system_from_rows(tris, rows, upper=None, name="(1.2) over a region")
    cost, syms = yy_costs(A, tris, boundary)
    lp = certified_lp(system, cost, syms, upper_one=False)
    return TriangleLP(list(tris), set(boundary), keys, lp, rows)


def _reduced_costs(
    A: PointConfiguration, T: TriangleLP, duals: dict[int, dict[Sym, Fraction]]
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
            r = Fraction(1) if not s else sq_length(A, s)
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
    cost2, syms2 = edge_cost(
        A, [T.tris[j] for j in cols], [{(): Fraction(-1)} if j in zset else {} for j in cols]
    )
    lp2 = certified_lp(
        system_from_rows([T.tris[j] for j in cols], rows2, upper=None), cost2, syms2, upper_one=False
    )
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
