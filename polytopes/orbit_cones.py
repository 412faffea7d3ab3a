r"""Exact integer plumbing of the adjacency decomposition (:mod:`polytopes.orbits`).

A vertex ``v = V/q`` is kept as its denominator ``q`` and integer numerators ``V``; the rows
of the system as coprime integers (:class:`_System`).  This module finds the tight rows and
slacks at a vertex (:func:`_tight`), the extreme rays of its tangent cone (exact inverse
for a simplicial cone, :mod:`polytopes.cone_dd`, cddlib or Normaliz) and follows each ray
exactly to the next vertex (:func:`_step`).  numpy int64 is used wherever the numbers are
bounded well inside int64 (checked before each use); otherwise exact Python integers.

Examples
--------
>>> from polytopes import Constraint
>>> F = Fraction
>>> square = [Constraint((F(1), F(0)), F(1)), Constraint((F(0), F(1)), F(1))]
>>> square += [Constraint((F(-1), F(0)), F(0)), Constraint((F(0), F(-1)), F(0))]
>>> S = _System(square, 2)
>>> tight, slack = _tight(S, 1, (0, 0))
>>> tight, _step(S, 1, (0, 0), slack, _simplicial_rays(S, tight))
([2, 3], [(1, (1, 0)), (1, (0, 1))])
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from fractions import Fraction
from typing import Any

from geometry.errors import InvalidConfiguration, SolverFailed
from polytopes.constraint import Constraint, _primitive, exact_rank

_ZERO = Fraction(0)


def _scaled(v: Sequence[Fraction]) -> tuple[int, tuple[int, ...]]:
    """``v = V / q`` with q the lcm of the denominators: (q, V)."""
    q = math.lcm(*(x.denominator for x in v)) if v else 1
    return q, tuple(x.numerator * (q // x.denominator) for x in v)


class _System:
    """Inequalities ``A x <= b`` (coprime integer rows) and equations, as integer data."""

    def __init__(self, constraints: Sequence[Constraint], n: int) -> None:
        self.n = n
        self.ineq: list[tuple[tuple[int, ...], int]] = []
        self.eq: list[tuple[tuple[int, ...], int]] = []
        seen: set[tuple[int, ...]] = set()
        for c in constraints:
            if len(c.coeffs) != n:
                raise InvalidConfiguration(
                    f"constraint {c.name or c} has {len(c.coeffs)} coefficients, expected {n}"
                )
            p = tuple(int(x) for x in _primitive((*c.coeffs, c.rhs)))
            if not any(p[:-1]):
                if p[-1] < 0 or (c.equality and p[-1] != 0):
                    raise InvalidConfiguration(f"the constraint {c} makes the polytope empty")
                continue
            if c.equality:
                self.eq.append((p[:-1], p[-1]))
            elif p not in seen:
                seen.add(p)
                self.ineq.append((p[:-1], p[-1]))
        self.sparse = [tuple((j, a) for j, a in enumerate(row) if a) for row, _ in self.ineq]
        self._np: Any = None
        self._rhs: Any = None
        self.max_rhs = max((abs(b) for _, b in self.ineq), default=0)

    def constraints(self, keep: Iterable[int] | None = None) -> list[Constraint]:
        idx = range(len(self.ineq)) if keep is None else keep
        out = [Constraint(tuple(map(Fraction, self.ineq[i][0])), Fraction(self.ineq[i][1])) for i in idx]
        out += [Constraint(tuple(map(Fraction, a)), Fraction(b), True) for a, b in self.eq]
        return out

    def matrix(self) -> Any:
        """The inequality matrix as int64 numpy array, or None when entries are too large."""
        if self._np is None:
            import numpy as np

            big = max((abs(a) for row, _ in self.ineq for a in row), default=0)
            self._np = np.array([row for row, _ in self.ineq], dtype=np.int64) if big < 2**20 else False
        return self._np if self._np is not False else None

    def rhs_array(self) -> Any:
        """The right-hand sides as int64 numpy array (used when :attr:`max_rhs` is small)."""
        if self._rhs is None:
            import numpy as np

            self._rhs = np.array([b for _, b in self.ineq], dtype=np.int64)
        return self._rhs


#: numpy int64 is used while every product stays below this bound (checked before each use)
_SAFE = 2**62


def _tight(S: _System, q: int, V: tuple[int, ...]) -> tuple[list[int], list[int]]:
    """Indices of tight rows at ``v = V/q`` and the scaled slacks ``b q - a.V`` of all rows."""
    A = S.matrix()
    if A is not None and len(V) and q < 2**30 and max(map(abs, V)) < 2**30 and S.max_rhs < 2**20:
        import numpy as np

        sl = S.rhs_array() * q - A @ np.array(V, dtype=np.int64)  # |a.V| < n 2^50
        if (sl < 0).any():
            i = int(np.nonzero(sl < 0)[0][0])
            raise SolverFailed(f"point {V}/{q} violates row {i}")
        return np.nonzero(sl == 0)[0].tolist(), sl.tolist()
    tight, slack = [], []
    for i, ((_, b), sp) in enumerate(zip(S.ineq, S.sparse, strict=True)):
        s = b * q - sum(a * V[j] for j, a in sp)
        if s < 0:
            raise SolverFailed(f"point {V}/{q} violates row {i}")
        slack.append(s)
        if s == 0:
            tight.append(i)
    return tight, slack


def _step_exact(q: int, V: tuple[int, ...], s: int, ad: int, D: Sequence[int]) -> tuple[int, tuple[int, ...]]:
    """The point ``V/q + (s / (q ad)) D = (ad V + s D) / (q ad)`` in lowest terms."""
    den = q * ad
    W = [ad * x + s * d for x, d in zip(V, D, strict=True)]
    g = math.gcd(den, *W)
    return den // g, tuple(w // g for w in W)


def _step(
    S: _System, q: int, V: tuple[int, ...], slack: Sequence[int], rays: list[tuple[int, ...]]
) -> list[tuple[int, tuple[int, ...]]]:
    """Follow each integer ray ``D`` from ``v = V/q`` to the next vertex, exactly; returns the
    neighbours as (denominator, numerators).  ``slack`` holds ``q (b - a.v)``, so the step
    along D is ``min slack_i / (q a_i.D)`` over the rows with ``a_i.D > 0``.

    Vectorized: the products ``a_i.D`` for all rows and rays at once (int64), the minimum
    ratio preselected in floats and then *verified exactly* by integer cross-multiplication
    against every row (``s_i ad* >= s* ad_i``); a ray whose float choice fails the check, or
    data too large for int64, goes through exact Python integers."""
    if not rays:
        return []
    import numpy as np

    A = S.matrix()
    dmax = max(abs(x) for D in rays for x in D)
    smax = max(slack) if len(slack) else 0
    vmax = max(map(abs, V)) if V else 0
    if A is None or dmax >= 2**20 or smax >= 2**40 or vmax >= 2**40 or q >= 2**40:
        return [_step_python(S, q, V, slack, D) for D in rays]
    Dm = np.array(rays, dtype=np.int64)
    AD = A @ Dm.T  # m x r, |entries| < n 2^40
    sl = np.array(slack, dtype=np.int64)
    pos = AD > 0
    if not pos.any(axis=0).all():
        raise SolverFailed("unbounded edge: the polyhedron is not a polytope")
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(pos, sl[:, None] / np.where(pos, AD, 1), np.inf)
    best = ratio.argmin(axis=0)  # r
    cols = np.arange(len(rays))
    s_best, ad_best = sl[best], AD[best, cols]
    admax = int(np.abs(AD).max())
    out: list[tuple[int, tuple[int, ...]] | None] = [None] * len(rays)
    if smax * admax < _SAFE:
        # exact check: s_i / ad_i >= s* / ad* for every row with ad_i > 0
        bad = (pos & (sl[:, None] * ad_best[None, :] < s_best[None, :] * AD)).any(axis=0)
    else:
        bad = np.ones(len(rays), dtype=bool)
    if admax * vmax + smax * dmax < _SAFE and q * admax < _SAFE:
        W = ad_best[:, None] * np.array(V, dtype=np.int64)[None, :] + s_best[:, None] * Dm
        den = q * ad_best
        g = np.gcd(np.gcd.reduce(W, axis=1), den)
        Wl, dl = (W // g[:, None]).tolist(), (den // g).tolist()
        for r in np.nonzero(~bad)[0].tolist():
            out[r] = (dl[r], tuple(Wl[r]))
    else:
        for r in np.nonzero(~bad)[0].tolist():
            out[r] = _step_exact(q, V, int(s_best[r]), int(ad_best[r]), rays[r])
    for r in np.nonzero(bad)[0].tolist():
        out[r] = _step_python(S, q, V, slack, rays[r])
    return out  # type: ignore[return-value]


def _step_python(
    S: _System, q: int, V: tuple[int, ...], slack: Sequence[int], D: Sequence[int]
) -> tuple[int, tuple[int, ...]]:
    """One ray of :func:`_step` in exact Python integers (no size limit)."""
    best: tuple[int, int] | None = None  # (s, ad) with the least s / ad
    for i, sp in enumerate(S.sparse):
        ad = sum(a * D[j] for j, a in sp)
        if ad > 0:
            s = int(slack[i])
            if best is None or s * best[1] < best[0] * ad:
                best = (s, ad)
    if best is None:
        raise SolverFailed("unbounded edge: the polyhedron is not a polytope")
    return _step_exact(q, V, best[0], best[1], D)


def _slice(S: _System, tight: list[int]) -> list[Constraint]:
    """The tangent cone at a vertex cut by ``f.d = 1``, ``f = -sum of the tight rows``."""
    f = [0] * S.n
    for i in tight:
        for j, a in S.sparse[i]:
            f[j] -= a
    cone = [Constraint(tuple(map(Fraction, S.ineq[i][0])), _ZERO) for i in tight]
    cone += [Constraint(tuple(map(Fraction, a)), _ZERO, True) for a, _ in S.eq]
    cone.append(Constraint(tuple(map(Fraction, f)), Fraction(1), True))
    return cone


def _primitive_int(v: Sequence[Any]) -> tuple[int, ...]:
    """A rational vector (ints, Fractions or flint fmpq) scaled to coprime integers, read from
    numerators and denominators directly (no Fraction is built)."""
    if v and hasattr(v[0], "q"):  # flint fmpq
        nd = [(int(x.p), int(x.q)) for x in v]
    else:
        nd = [(x.numerator, x.denominator) for x in v]
    q = math.lcm(*(d for _, d in nd)) if nd else 1
    W = [a * (q // d) for a, d in nd] if q != 1 else [a for a, _ in nd]
    g = math.gcd(*W)
    return tuple(w // g for w in W) if g > 1 else tuple(W)


def _simplicial_rays(S: _System, tight: list[int]) -> list[tuple[int, ...]] | None:
    """The rays of a simplicial tangent cone (as many independent tight rows as the
    dimension): the columns of ``-M^{-1}`` for ``M`` = tight rows over the equations, exact
    (python-flint).  None when the rows are dependent."""
    import flint

    n = S.n
    rows = [S.ineq[i][0] for i in tight] + [a for a, _ in S.eq]
    if len(rows) != n:
        return None
    M = flint.fmpz_mat(rows)
    if M.det() == 0:
        return None
    inv = flint.fmpq_mat(M).inv()
    return [_primitive_int([-inv[r, k] for r in range(n)]) for k in range(len(tight))]


def _cdd_cone_rays(S: _System, tight: list[int]) -> list[tuple[int, ...]]:
    """The extreme rays of ``{d : a_i.d <= 0 (i tight), e.d = 0}`` by cddlib (GMP), as
    coprime integer vectors; the apex is dropped."""
    import cdd
    import cdd.gmp

    rows = [[0, *(-a for a in S.ineq[i][0])] for i in tight]
    lin = set(range(len(rows), len(rows) + len(S.eq)))
    rows += [[0, *(-a for a in e)] for e, _ in S.eq]
    mat = cdd.gmp.matrix_from_array(rows, lin_set=lin, rep_type=cdd.RepType.INEQUALITY)
    gen = cdd.gmp.copy_generators(cdd.gmp.polyhedron_from_matrix(mat))
    if gen.lin_set:
        raise SolverFailed("the tangent cone has lines: the point is not a vertex")
    return [_primitive_int(row[1:]) for row in gen.array if row[0] == 0 and any(row[1:])]


def _dimension(S: _System) -> int:
    """The dimension of the polytope: ``n`` minus the rank of its given and implicit
    equations (cddlib's exact LP, :meth:`Polytope.dimension`)."""
    from polytopes.polytope import Polytope

    return Polytope.from_h(tuple(range(S.n)), S.constraints()).dimension


def normaliz_available() -> bool:
    """Whether the Normaliz program is on the PATH (:func:`polytopes.normaliz.normaliz_available`)."""
    from polytopes.normaliz import normaliz_available as available

    return available()


def _normaliz_cone_rays(S: _System, tight: list[int], threads: int = 1) -> list[tuple[int, ...]]:
    """The extreme rays of the tangent cone by Normaliz (exact integers), through the driver
    of :mod:`polytopes.normaliz` (``run_normaliz`` with a homogeneous cone input).

    Normaliz's primal algorithm with pyramid decomposition is much faster than the double
    description of cddlib on the very degenerate cones at the integral vertices of the cut
    polytopes (2,197 rays from 80 rows in R^14: 4.3 s against 27 s of CPU).
    """
    from polytopes.normaliz import run_normaliz

    rows = [[0, *(-a for a in S.ineq[i][0])] for i in tight]
    rows += [[0, *(-a for a in e)] for e, _ in S.eq]
    lin = set(range(len(tight), len(rows)))
    out = run_normaliz("cone", rows, lin, S.n, threads=threads)
    return [_primitive_int(r[:-1]) for r in out["ext"]]


def _is_vertex(S: _System, tight: list[int]) -> bool:
    rows = [tuple(map(Fraction, S.ineq[i][0])) for i in tight] + [tuple(map(Fraction, a)) for a, _ in S.eq]
    return exact_rank(rows) == S.n if rows else S.n == 0
