r"""Vertex and facet enumeration up to symmetry: the adjacency decomposition.

For a polytope ``P = {x : a_i.x <= b_i, e_k.x = c_k}`` and a group ``G`` of coordinate
permutations mapping the system onto itself (:mod:`polytopes.symmetry`), the vertices of P
fall into G-orbits.  The adjacency decomposition [BDS]_ §4 lists one representative per
orbit:

1. remove redundant rows, one exact LP per row orbit (a row implied by the rows outside its
   orbit is implied for the whole orbit, which then goes at once);
2. find a first vertex by exact LP (HiGHS, certified exactly, or cddlib);
3. for every new orbit representative ``v``: the edges of P at ``v`` are the extreme rays of
   the tangent cone ``C = {d : a_i.d <= 0 (i tight at v), e_k.d = 0}``.  They are the vertices
   of the slice ``Q = C ∩ {f.d = 1}`` with ``f = -sum of the tight a_i`` (positive on C minus
   0, and fixed by the stabilizer of v).  Q is enumerated by the *inner engine* (cdd, lrs,
   Normaliz or any callable), or -- when many rows are tight (a degenerate vertex) -- by the
   same decomposition applied recursively to Q with Q's own symmetry group;
4. each ray ``d`` is followed exactly to the next vertex ``v + t d``,
   ``t = min (b_i - a_i.v)/(a_i.d)`` over the rows with ``a_i.d > 0``; the neighbour is
   brought to its canonical form (the lexicographic minimum of its orbit) and, if new, is
   queued.

The graph of a polytope is connected, and the neighbours of ``g v`` are the images under g
of those of v, so every orbit is found.  Everything is exact: integer arithmetic on rows
scaled to coprime integers and on vertices scaled by their common denominator; floats only
pre-select the candidate rows of a ray step, whose minimum is then taken exactly.

Facets are found by duality (:func:`facet_orbits_from_points`): the facets of ``conv(V)``
are the vertices of its polar about the centroid, taken inside the affine hull.

References
----------
.. [BDS] D. Bremner, M. Dutour Sikiric, A. Schuermann, Polyhedral representation conversion
   up to symmetries, CRM Proceedings 48 (2009), 45-71, §4 (adjacency decomposition), §5
   (recursive and incidence decomposition).

Examples
--------
>>> from polytopes import Constraint
>>> labels = ("x", "y", "z")
>>> cube = [Constraint.from_dict(labels, {v: 1}, 1) for v in labels]
>>> cube += [Constraint.from_dict(labels, {v: 1}, 0, sense=">=") for v in labels]
>>> R = vertex_orbits(cube, 3)
>>> R.group.order, R.n_total, [(o.size, o.integral) for o in R.orbits]
(6, 8, [(1, True), (3, True), (3, True), (1, True)])
"""

from __future__ import annotations

import heapq
import math
import random
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from functools import partial
from typing import Any

from geometry.errors import InvalidConfiguration, SolverFailed
from polytopes.constraint import Constraint, Vector, _primitive, exact_rank, exact_rref, exact_solve
from polytopes.symmetry import SymmetryGroup, h_symmetry_group, v_symmetry_group

__all__ = [
    "RECURSE_EXCESS",
    "Engine",
    "Orbit",
    "OrbitResult",
    "OrbitTimeout",
    "facet_orbits_from_points",
    "get_engine",
    "vertex_orbits",
]

#: An inner engine: ``engine(constraints, n)`` returns the vertices of a bounded H-polytope.
Engine = Callable[[Sequence[Constraint], int], list[Vector]]

#: Recurse on a tangent cone when more than ``dim + RECURSE_EXCESS`` rows are tight.  Above
#: :data:`AUTO_NORMALIZ_EXCESS`, so with engine ``"auto"`` and Normaliz installed those cones
#: go to Normaliz: on the heptagon cut polytope a threshold of 12 cost 57 s of CPU (85
#: recursions, 8,171 subproblems) against 14 s without recursion.
RECURSE_EXCESS = 40

#: Engine ``"auto"``: tangent cones with more than ``dim + AUTO_NORMALIZ_EXCESS`` tight rows go
#: to Normaliz (measured on the heptagon cut polytopes, docs/performance.md).
AUTO_NORMALIZ_EXCESS = 30

_ZERO = Fraction(0)


class OrbitTimeout(SolverFailed):
    """The enumeration reached ``max_seconds``; a checkpoint keeps what was done."""


# --------------------------------------------------------------------------- engines
def _cdd_engine(constraints: Sequence[Constraint], n: int) -> list[Vector]:
    import cdd
    import cdd.gmp

    from polytopes.polytope import _generators, _h_rows

    rows, lin = _h_rows(constraints, n)
    mat = cdd.gmp.matrix_from_array(rows, lin_set=lin, rep_type=cdd.RepType.INEQUALITY)
    gen = cdd.gmp.copy_generators(cdd.gmp.polyhedron_from_matrix(mat))
    pts, rays, lines = _generators(gen.array, gen.lin_set)
    if rays or lines:
        raise SolverFailed("the inner engine met an unbounded subproblem")
    return pts


def _auto_engine(constraints: Sequence[Constraint], n: int) -> list[Vector]:
    """``"auto"``: cddlib for a polytope handed over whole; for tangent cones, cddlib up to
    ``dim + AUTO_NORMALIZ_EXCESS`` tight rows and Normaliz (when installed) above."""
    return _cdd_engine(constraints, n)


def _backend_engine(backend: str) -> Engine:
    def run(constraints: Sequence[Constraint], n: int) -> list[Vector]:
        from polytopes.polytope import Polytope

        P = Polytope.from_h(tuple(range(n)), constraints).with_backend(backend)
        if P.rays or P.lines:
            raise SolverFailed("the inner engine met an unbounded subproblem")
        return list(P.vertices)

    return run


def get_engine(engine: str | Engine) -> Engine:
    """The inner engine: ``"cdd"`` (cddlib GMP, direct), ``"auto"`` (cddlib, and Normaliz for
    very degenerate tangent cones), ``"lrs"``, any other backend name
    that :meth:`Polytope.with_backend` knows (e.g. ``"normaliz"`` once available), or a
    callable ``engine(constraints, n) -> vertices``."""
    if callable(engine):
        return engine
    if engine == "cdd":
        return _cdd_engine
    if engine == "auto":
        return _auto_engine
    if not isinstance(engine, str):
        raise InvalidConfiguration(f"unknown inner engine {engine!r}")
    from polytopes.polytope import Polytope

    Polytope.from_v((0,), [(0,)]).with_backend(engine)  # fails clearly on an unknown name
    return _backend_engine(engine)


# ------------------------------------------------------------------------ result types
@dataclass(frozen=True)
class Orbit:
    """One orbit: its canonical ``representative`` (lexicographic minimum), its ``size`` and
    whether its vectors are integral."""

    representative: Vector
    size: int
    integral: bool


@dataclass(frozen=True)
class OrbitResult:
    """The orbits of the vertices (or facet normals) under ``group``.

    ``n_total`` is the total number of vectors; :meth:`expand` lists them all.  ``stats``
    counts LPs, subproblems, recursions and removed rows.
    """

    group: SymmetryGroup
    orbits: tuple[Orbit, ...]
    stats: dict[str, Any] = field(default_factory=dict, compare=False)

    @property
    def n_total(self) -> int:
        return sum(o.size for o in self.orbits)

    def expand(self) -> tuple[Vector, ...]:
        """Every vector of every orbit, sorted."""
        out: set[Vector] = set()
        for o in self.orbits:
            out |= self.group.orbit(o.representative)
        return tuple(sorted(out))


# ------------------------------------------------------------------ integer plumbing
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


def _tight(S: _System, q: int, V: tuple[int, ...]) -> tuple[list[int], list[int]]:
    """Indices of tight rows at ``v = V/q`` and the scaled slacks ``b q - a.V`` of all rows."""
    tight, slack = [], []
    for i, ((_, b), sp) in enumerate(zip(S.ineq, S.sparse, strict=True)):
        s = b * q - sum(a * V[j] for j, a in sp)
        if s < 0:
            raise SolverFailed(f"point {V}/{q} violates row {i}")
        slack.append(s)
        if s == 0:
            tight.append(i)
    return tight, slack


def _step(
    S: _System, q: int, V: tuple[int, ...], slack: list[int], rays: list[tuple[int, ...]]
) -> list[tuple[int, tuple[int, ...]]]:
    """Follow each integer ray ``D`` from ``v = V/q`` to the next vertex, exactly; returns the
    neighbours as (denominator, numerators).  ``slack`` holds ``q (b - a.v)``, so the step
    along D is ``min slack_i / (q a_i.D)``."""
    out = []
    A = S.matrix()
    bound = max((abs(x) for D in rays for x in D), default=0)
    use_np = A is not None and bound < 2**20 and len(rays) > 0
    if use_np:
        import numpy as np

        AD = A @ np.array(rays, dtype=np.int64).T  # m x r, |entries| < 2^20 * 2^20 * n
        sl = np.array(slack, dtype=np.float64)
    for r, D in enumerate(rays):
        if use_np:
            col = AD[:, r]
            pos = np.nonzero(col > 0)[0]
            if len(pos) == 0:
                raise SolverFailed("unbounded edge: the polyhedron is not a polytope")
            ratio = sl[pos] / col[pos]
            lo = ratio.min()
            cand = [int(i) for i in pos[ratio <= lo * (1 + 1e-9) + 1e-300]]
            best = min(Fraction(slack[i], q * int(AD[i, r])) for i in cand)
        else:
            best_f: Fraction | None = None
            for i, sp in enumerate(S.sparse):
                ad = sum(a * D[j] for j, a in sp)
                if ad > 0:
                    t = Fraction(slack[i], q * ad)
                    if best_f is None or t < best_f:
                        best_f = t
            if best_f is None:
                raise SolverFailed("unbounded edge: the polyhedron is not a polytope")
            best = best_f
        # w = V/q + best * D = (V * best.den + best.num * q * D) / (q * best.den)
        den = q * best.denominator
        W = [x * best.denominator + best.numerator * q * d for x, d in zip(V, D, strict=True)]
        g = math.gcd(den, *W)
        out.append((den // g, tuple(w // g for w in W)))
    return out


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
    """A rational vector (Fractions or flint fmpq) scaled to coprime integers."""
    fr = [Fraction(int(x.p), int(x.q)) if hasattr(x, "q") else Fraction(x) for x in v]
    _, W = _scaled(fr)
    g = math.gcd(*W)
    return tuple(w // g for w in W) if g > 1 else W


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
    """Whether Normaliz's ``normaliz`` program is on the PATH."""
    import shutil

    return shutil.which("normaliz") is not None


def _normaliz_cone_rays(S: _System, tight: list[int]) -> list[tuple[int, ...]]:
    """The extreme rays of the tangent cone by Normaliz (exact integers; ``--ext`` file).

    Normaliz's primal algorithm with pyramid decomposition is much faster than the double
    description of cddlib on the very degenerate cones at the integral vertices of the cut
    polytopes (2,197 rays from 92 rows in R^14: 2.7 s against 20 s of CPU).
    """
    import os
    import subprocess
    import tempfile

    with tempfile.TemporaryDirectory(prefix="tripoly-nmz-") as tmp:
        base = os.path.join(tmp, "cone")
        with open(base + ".in", "w") as fh:
            fh.write(f"amb_space {S.n}\ninequalities {len(tight)}\n")
            for i in tight:
                fh.write(" ".join(str(-a) for a in S.ineq[i][0]) + "\n")
            if S.eq:
                fh.write(f"equations {len(S.eq)}\n")
                for a, _ in S.eq:
                    fh.write(" ".join(map(str, a)) + "\n")
            fh.write("ExtremeRays\n")
        run = subprocess.run(
            ["normaliz", "-x=1", "--ext", base + ".in"], capture_output=True, text=True, check=False
        )
        if run.returncode != 0 or not os.path.exists(base + ".ext"):
            raise SolverFailed(f"normaliz failed on a tangent cone: {run.stderr.strip()[-200:]}")
        with open(base + ".ext") as fh:
            nums = fh.read().split()
    count, width = int(nums[0]), int(nums[1])
    if width != S.n:
        raise SolverFailed(f"normaliz returned rays of length {width}, expected {S.n}")
    vals = [int(x) for x in nums[2:]]
    if len(vals) != count * width:
        raise SolverFailed("normaliz's .ext file is truncated")
    return [_primitive_int(vals[k * width : (k + 1) * width]) for k in range(count)]


def _is_vertex(S: _System, tight: list[int]) -> bool:
    rows = [tuple(map(Fraction, S.ineq[i][0])) for i in tight] + [tuple(map(Fraction, a)) for a, _ in S.eq]
    return exact_rank(rows) == S.n if rows else S.n == 0


def _lp(constraints: Sequence[Constraint], n: int, objective: Sequence[Fraction]) -> Any:
    from polytopes.polytope import Polytope

    return Polytope.from_h(tuple(range(n)), constraints).optimize(tuple(objective), "max", method="auto")


def _first_vertex(S: _System, stats: dict[str, Any]) -> tuple[int, tuple[int, ...]]:
    """A vertex by exact LPs: maximize random objectives, restricting to the optimal face
    until the tight rows have full rank."""
    rng = random.Random(20091)
    cons = S.constraints()
    for _ in range(S.n + 2):
        c = tuple(Fraction(rng.randint(1, 10**6)) for _ in range(S.n))
        res = _lp(cons, S.n, c)
        stats["lps"] = stats.get("lps", 0) + 1
        if res.status == "infeasible":
            raise InvalidConfiguration("the polytope is empty: no vertex")
        if res.status != "optimal":
            raise InvalidConfiguration("the polyhedron is unbounded; orbit enumeration needs a polytope")
        q, V = _scaled(res.vertex)
        tight, _ = _tight(S, q, V)
        if _is_vertex(S, tight):
            return q, V
        value = sum((a * x for a, x in zip(c, res.vertex, strict=True)), _ZERO)
        cons = [*cons, Constraint(c, value, True)]  # stay on the optimal face
    raise SolverFailed("no vertex found by LP (is the polyhedron pointed?)")  # pragma: no cover


def _remove_redundant(S: _System, group: SymmetryGroup, stats: dict[str, Any]) -> list[int]:
    """Row indices kept after removing, orbit by orbit, the row orbits implied by the other
    rows (one exact LP per orbit).  Without a group-invariant row set nothing is removed."""
    index = {(row, b): i for i, (row, b) in enumerate(S.ineq)}
    parent = list(range(len(S.ineq)))

    def find(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for g in group.generators:
        for i, (row, b) in enumerate(S.ineq):
            j = index.get((group.act(g, row), b))
            if j is None:
                return list(range(len(S.ineq)))  # the group does not permute the rows
            a, c = find(i), find(j)
            if a != c:
                parent[max(a, c)] = min(a, c)
    orbits: dict[int, list[int]] = {}
    for i in range(len(S.ineq)):
        orbits.setdefault(find(i), []).append(i)
    alive = set(range(len(S.ineq)))
    for members in sorted(orbits.values(), key=len):
        rest = sorted(alive - set(members))
        if not rest:
            continue
        rep = members[0]
        row, b = S.ineq[rep]
        res = _lp(S.constraints(rest), S.n, tuple(map(Fraction, row)))
        stats["lps"] = stats.get("lps", 0) + 1
        if res.status == "optimal" and res.value <= b:
            alive -= set(members)
            stats["removed_rows"] = stats.get("removed_rows", 0) + len(members)
    return sorted(alive)


# ------------------------------------------------------------------ the decomposition
def _neighbours(
    S: _System,
    q: int,
    V: tuple[int, ...],
    engine: Engine,
    depth: int,
    options: dict[str, Any],
    stats: dict[str, Any],
) -> list[tuple[int, tuple[int, ...]]]:
    """The vertices adjacent to ``v = V/q``: rays of the tangent cone, followed exactly."""
    tight, slack = _tight(S, q, V)
    n = S.n
    dim = n - len(S.eq)
    stats["subproblems"] = stats.get("subproblems", 0) + 1
    rays = _simplicial_rays(S, tight) if len(tight) == dim else None
    if rays is not None:
        stats["simplicial"] = stats.get("simplicial", 0) + 1
        return _step(S, q, V, slack, rays)
    if engine is _auto_engine and len(tight) > dim + AUTO_NORMALIZ_EXCESS and normaliz_available():
        stats["normaliz"] = stats.get("normaliz", 0) + 1
        return _step(S, q, V, slack, _normaliz_cone_rays(S, tight))
    if depth < options["max_depth"] and len(tight) > dim + options["recurse_excess"]:
        stats["recursions"] = stats.get("recursions", 0) + 1
        sub = _decompose(_slice(S, tight), n, None, engine, depth + 1, options, stats)
        verts = list(sub.expand())
    elif engine is _cdd_engine or engine is _auto_engine:
        return _step(S, q, V, slack, _cdd_cone_rays(S, tight))
    else:
        verts = engine(_slice(S, tight), n)
    rays = [_scaled(d)[1] for d in verts]
    rays = [tuple(x // g for x in D) for D in rays if (g := math.gcd(*D))]
    return _step(S, q, V, slack, rays)


def _neighbour_task(
    S: _System, engine: Engine, options: dict[str, Any], qV: tuple[int, tuple[int, ...]]
) -> list[tuple[int, tuple[int, ...]]]:
    """One subproblem, for a parallel ``mapper``: the neighbours of one orbit representative."""
    return _neighbours(S, qV[0], qV[1], engine, 0, options, {})


def _decompose(
    constraints: Sequence[Constraint],
    n: int,
    group: SymmetryGroup | None,
    engine: Engine,
    depth: int,
    options: dict[str, Any],
    stats: dict[str, Any],
) -> OrbitResult:
    S = _System(constraints, n)
    if group is None:
        group = h_symmetry_group(S.constraints(), n)
    if options["reduce"] and depth == 0 and not group.is_trivial():
        keep = _remove_redundant(S, group, stats)
        if len(keep) < len(S.ineq):
            S = _System(S.constraints(keep), n)
    if group.is_trivial() and depth > 0:
        return OrbitResult(
            group, tuple(Orbit(v, 1, all(x.denominator == 1 for x in v)) for v in engine(constraints, n))
        )
    deadline = options.get("deadline")

    def canon(qV: tuple[int, tuple[int, ...]]) -> tuple[int, tuple[int, ...]]:
        return qV[0], tuple(group.canonical(qV[1]))

    top = depth == 0
    store = options.get("store") if top else None
    mapper = options.get("mapper") if top else None
    batch = max(1, int(options.get("batch") or 1)) if mapper is not None else 1
    found: dict[tuple[int, tuple[int, ...]], None] = {}
    pending: list[tuple[int, tuple[int, ...]]] = []
    if store is not None:
        from polytopes.orbit_store import fingerprint

        store.check(fingerprint(S.ineq, S.eq, group.generators))
        got, pending = store.load()
        found = dict.fromkeys(got)
        stats["resumed_orbits"] = len(got)
    if not found:
        first = canon(_first_vertex(S, stats))
        found[first] = None
        pending = [first]
        if store is not None:
            store.add([first], None)
    # least degenerate orbits first: the most degenerate ones (the costly tangent cones) come
    # last, where the Balinski criterion may make them unnecessary
    todo: list[tuple[int, int, tuple[int, ...]]] = []

    def push(key: tuple[int, tuple[int, ...]]) -> None:
        heapq.heappush(todo, (len(_tight(S, key[0], key[1])[0]), key[0], key[1]))

    for key in pending:
        push(key)
    balinski = options.get("balinski", True) and top
    dim = _dimension(S) if balinski else 0
    left = sum(group.orbit_size(V) for _, _, V in todo) if balinski else 0
    progress = options.get("progress") if top else None
    task_options = {k: options[k] for k in ("recurse_excess", "max_depth", "reduce")}
    while todo:
        if deadline is not None and time.monotonic() > deadline:
            raise OrbitTimeout("the orbit enumeration reached its time limit")
        if balinski and left < dim and len(found) > len(todo):
            # Balinski: the graph of a d-polytope stays connected after removing fewer than d
            # vertices U (the unprocessed ones), so a path from a processed vertex to any
            # vertex avoids U, and its first unfound vertex would have been found: nothing is
            # missing and U needs no neighbourhood ([BDS] §4.2)
            stats["skipped_by_balinski"] = len(todo)
            break
        chunk = [heapq.heappop(todo)[1:] for _ in range(min(batch, len(todo)))]
        if balinski:
            left -= sum(group.orbit_size(V) for _, V in chunk)
        if mapper is None:
            results = [_neighbours(S, q, V, engine, depth, options, stats) for q, V in chunk]
        else:
            results = list(mapper(partial(_neighbour_task, S, engine, task_options), chunk))
            stats["subproblems"] = stats.get("subproblems", 0) + len(chunk)
        new = []
        for nbrs in results:
            for w in nbrs:
                c = canon(w)
                if c not in found:
                    found[c] = None
                    push(c)
                    new.append(c)
                    if balinski:
                        left += group.orbit_size(c[1])
        if store is not None:
            store.add(new, chunk)
        if progress is not None:
            progress(len(found) - len(todo), len(found))
    orbits = []
    for q, V in sorted(found, key=lambda k: tuple(Fraction(x, k[0]) for x in k[1])):
        rep = tuple(Fraction(x, q) for x in V)
        orbits.append(Orbit(rep, group.orbit_size(V), q == 1))
    return OrbitResult(group, tuple(orbits), stats)


def _children_cpu() -> float:
    import resource

    ru = resource.getrusage(resource.RUSAGE_CHILDREN)
    return float(ru.ru_utime + ru.ru_stime)


def vertex_orbits(
    constraints: Sequence[Constraint],
    n: int,
    group: SymmetryGroup | None = None,
    engine: str | Engine = "auto",
    recurse_excess: int = RECURSE_EXCESS,
    max_depth: int = 2,
    reduce: bool = True,
    max_seconds: float | None = None,
    progress: Callable[[int, int], None] | None = None,
    store: Any = None,
    mapper: Callable[..., Iterable[Any]] | None = None,
    batch: int = 0,
) -> OrbitResult:
    """The orbits of the vertices of the polytope ``{x : constraints}`` under ``group``.

    Parameters
    ----------
    constraints : the H-system (a bounded, non-empty polyhedron in R^n)
    group : coordinate permutations mapping the polytope onto itself; by default the group
        of the H-system (:func:`polytopes.symmetry.h_symmetry_group`).  A given group is
        trusted (it must map the polytope onto itself).
    engine : the inner engine for the tangent cones, see :func:`get_engine`
    recurse_excess, max_depth : a tangent cone with more than ``dim + recurse_excess`` tight
        rows is decomposed recursively with its own group, down to ``max_depth`` levels
    reduce : remove redundant row orbits first (exact LPs)
    max_seconds : raise :class:`OrbitTimeout` after this many seconds (checked between
        subproblems)
    progress : called as ``progress(done, found)`` after each orbit (or batch)
    store : a :class:`polytopes.orbit_store.OrbitStore` checkpoint: orbits found and done are
        recorded as they come, and a run on a store with orbits resumes from it
    mapper : ``mapper(function, items)`` returning the results in order (e.g. a Dask
        client's map and gather, :mod:`tripoly.orbit_engine`): the neighbourhoods of up to
        ``batch`` orbit representatives are computed by it at a time

    Examples
    --------
    >>> from polytopes import Constraint
    >>> F = Fraction
    >>> tri = [Constraint(tuple(F(-(i == j)) for j in range(3)), F(0)) for i in range(3)]
    >>> tri += [Constraint(tuple(F(j != i) for j in range(3)), F(1)) for i in range(3)]
    >>> R = vertex_orbits(tri, 3)
    >>> [(o.representative, o.size, o.integral) for o in R.orbits]  # doctest: +NORMALIZE_WHITESPACE
    [((Fraction(0, 1), Fraction(0, 1), Fraction(0, 1)), 1, True),
     ((Fraction(0, 1), Fraction(0, 1), Fraction(1, 1)), 3, True),
     ((Fraction(1, 2), Fraction(1, 2), Fraction(1, 2)), 1, False)]
    """
    options = {
        "recurse_excess": recurse_excess,
        "max_depth": max_depth,
        "reduce": reduce,
        "deadline": None if max_seconds is None else time.monotonic() + max_seconds,
        "progress": progress,
        "store": store,
        "mapper": mapper,
        "batch": batch or (16 if mapper is not None else 1),
    }
    stats: dict[str, Any] = {}
    t0, c0, k0 = time.perf_counter(), time.process_time(), _children_cpu()
    res = _decompose(constraints, n, group, get_engine(engine), 0, options, stats)
    stats["seconds"] = round(time.perf_counter() - t0, 3)
    stats["cpu_seconds"] = round(time.process_time() - c0, 3)
    stats["child_cpu_seconds"] = round(_children_cpu() - k0, 3)  # Normaliz / lrs runs
    return res


# ----------------------------------------------------------------------------- facets
def _nullspace(rows: Sequence[Sequence[Fraction]], n: int) -> list[Vector]:
    """A basis of ``{y : r.y = 0 for all rows}``."""
    basis, pivots = exact_rref(list(rows)) if rows else ([], [])
    free = [j for j in range(n) if j not in pivots]
    out = []
    for fj in free:
        y = [_ZERO] * n
        y[fj] = Fraction(1)
        for row, p in zip(basis, pivots, strict=True):
            y[p] = -row[fj]
        out.append(tuple(y))
    return out


def project_normal(a: Sequence[Fraction], equations: Sequence[Sequence[Fraction]]) -> Vector:
    """The orthogonal projection of ``a`` onto ``{d : e.d = 0 for every equation e}``:
    a normal form of an inequality modulo the equations that commutes with every coordinate
    permutation preserving the equations' span."""
    if not equations:
        return tuple(a)
    E = [tuple(e) for e in equations]
    gram = [[sum((x * y for x, y in zip(e, f, strict=True)), _ZERO) for f in E] for e in E]
    rhs = [sum((x * y for x, y in zip(e, a, strict=True)), _ZERO) for e in E]
    lam = exact_solve(gram, rhs)
    if lam is None:  # dependent equations: use an independent subset
        basis, _ = exact_rref(E)
        return project_normal(a, basis)
    return tuple(x - sum((lk * e[j] for lk, e in zip(lam, E, strict=True)), _ZERO) for j, x in enumerate(a))


def facet_orbits_from_points(
    points: Sequence[Sequence[Fraction]],
    group: SymmetryGroup | None = None,
    engine: str | Engine = "auto",
    **options: Any,
) -> tuple[OrbitResult, list[Vector], Vector]:
    """The facet orbits of ``conv(points)`` by the adjacency decomposition of its polar.

    With ``c`` the centroid and ``L`` the linear span of ``points - c``, the polar
    ``{y in L : (p - c).y <= 1}`` has one vertex ``y`` per facet ``y.x <= 1 + y.c``; ``y`` is
    the facet normal projected onto L, so the orbit of a facet is the orbit of ``y``.  Returns
    the orbits of the normals ``y``, the equations of the affine hull (a basis of L's
    orthogonal complement) and ``c``.  ``group`` defaults to the group of the point set.

    Examples
    --------
    >>> F = Fraction
    >>> R, eqs, c = facet_orbits_from_points([(F(0), F(0)), (F(1), F(0)), (F(0), F(1))])
    >>> R.group.order, R.n_total, [o.size for o in R.orbits], eqs
    (2, 3, [2, 1], [])
    """
    pts = list(dict.fromkeys(tuple(Fraction(x) for x in p) for p in points))
    if not pts:
        raise InvalidConfiguration("no points: the empty polytope has no facets")
    n = len(pts[0])
    if group is None:
        group = v_symmetry_group(pts)
    m = len(pts)
    c = tuple(sum((p[j] for p in pts), _ZERO) / m for j in range(n))
    diffs = [tuple(x - y for x, y in zip(p, c, strict=True)) for p in pts]
    span, _ = exact_rref(diffs)
    equations = _nullspace(span, n)
    if not span:
        raise InvalidConfiguration("a single point has no facets")
    rows = [Constraint(d, Fraction(1)) for d in diffs if any(d)]
    rows += [Constraint(e, _ZERO, True) for e in equations]
    res = vertex_orbits(rows, n, group=group, engine=engine, **options)
    return res, equations, c


def facet_constraint(y: Sequence[Fraction], c: Sequence[Fraction]) -> Constraint:
    """The facet ``y.x <= 1 + y.c`` of a polar vertex ``y`` (centroid ``c``), coprime integers."""
    b = 1 + sum((a * x for a, x in zip(y, c, strict=True)), _ZERO)
    p = _primitive((*y, b))
    return Constraint(p[:-1], p[-1])


__all__ += ["facet_constraint", "project_normal"]


# ------------------------------------------------------------------ Polytope level
@dataclass(frozen=True)
class FacetOrbit:
    """One facet orbit: ``representative`` in the canonical form of :attr:`Polytope.facets`
    (its normal, projected onto the affine hull's direction, is the lexicographic minimum of
    the orbit), the orbit ``size`` and the ``name`` of an input row defining it (if any)."""

    representative: Constraint
    size: int
    name: str | None = None


@dataclass(frozen=True)
class FacetOrbitResult:
    """The facet orbits of a polytope; ``equations`` are its implicit equations (canonical)."""

    group: SymmetryGroup
    orbits: tuple[FacetOrbit, ...]
    equations: tuple[Constraint, ...]
    stats: dict[str, Any] = field(default_factory=dict, compare=False)

    @property
    def n_total(self) -> int:
        return sum(o.size for o in self.orbits)

    def expand(self) -> tuple[Constraint, ...]:
        """Every facet inequality, canonical and sorted as in :attr:`Polytope.facets`."""
        from polytopes.polytope import _canonical_h

        n = self.group.degree
        eqs = [(c.coeffs, c.rhs) for c in self.equations]
        ineqs: list[tuple[Vector, Fraction, str | None]] = []
        for o in self.orbits:
            r = o.representative
            for a, b in {(self.group.act(g, r.coeffs), r.rhs) for g in _elements(self.group, r.coeffs)}:
                ineqs.append((a, b, None))
        out = _canonical_h(eqs, ineqs, n)
        if out is None:  # pragma: no cover - the equations are those of a non-empty polytope
            raise SolverFailed("inconsistent equations")
        return tuple(c for c in out if not c.equality)


def _elements(group: SymmetryGroup, x: Sequence[Any]) -> list[tuple[int, ...]]:
    """Group elements whose images of ``x`` cover the orbit (all elements of a small group;
    for a large one, one transversal element per image)."""
    if group._small():
        return list(group.elements())
    x = tuple(x)
    seen = {x: tuple(range(group.degree))}
    todo = [x]
    while todo:
        y = todo.pop()
        for g in group.generators:
            z = group.act(g, y)
            if z not in seen:
                seen[z] = tuple(g[k] for k in seen[y])
                todo.append(z)
    return list(seen.values())


def _affine_normal(
    a: Sequence[Fraction], b: Fraction, equations: Sequence[Constraint]
) -> tuple[Vector, Fraction]:
    """``a.x <= b`` on ``{E x = c}`` rewritten with ``a`` projected orthogonally onto the
    direction space of the equations (a permutation-equivariant normal form), then scaled to
    coprime integers."""
    E = [e.coeffs for e in equations]
    aL = project_normal(a, E)
    # a - aL lies in span(E): a - aL = sum lam_k e_k, so (a - aL).x = sum lam_k c_k on the hull
    diff = [x - y for x, y in zip(a, aL, strict=True)]
    shift = _ZERO
    if any(diff):
        basis, pivots = exact_rref([(*e.coeffs, e.rhs) for e in equations])
        row = [*diff, _ZERO]
        for brow, p in zip(basis, pivots, strict=True):  # express diff in the RREF basis
            if row[p]:
                f = row[p]
                shift += f * brow[-1]
                row = [x - f * y for x, y in zip(row, brow, strict=True)]
    p_ = _primitive((*aL, b - shift))
    return p_[:-1], p_[-1]


def polytope_vertex_orbits(
    P: Any, group: SymmetryGroup | None = None, engine: str | Engine = "auto", **options: Any
) -> OrbitResult:
    """The vertex orbits of a :class:`~polytopes.polytope.Polytope` (see
    :meth:`Polytope.vertex_orbits`): the adjacency decomposition for an H-polytope, the
    split of the known vertices into orbits for a V-polytope."""
    n = P.ambient_dimension
    if P.given == "H":
        if group is None:
            group = h_symmetry_group(P.constraints, n)
        if group.is_trivial() and not options.pop("decompose_trivial", False):
            t0 = time.perf_counter()
            verts = P.vertices if engine in ("cdd", "auto") else get_engine(engine)(P.constraints, n)
            orbits = tuple(Orbit(tuple(v), 1, all(x.denominator == 1 for x in v)) for v in sorted(verts))
            return OrbitResult(group, orbits, {"plain": True, "seconds": round(time.perf_counter() - t0, 3)})
        options.pop("decompose_trivial", None)
        return vertex_orbits(P.constraints, n, group=group, engine=engine, **options)
    if group is None:
        group = v_symmetry_group(P._points, P._rays)
    seen: dict[Vector, int] = {}
    for v in P.vertices:
        c = tuple(group.canonical(v))
        if c not in seen:
            seen[c] = group.orbit_size(c)
    orbits = tuple(Orbit(c, s, all(x.denominator == 1 for x in c)) for c, s in sorted(seen.items()))
    return OrbitResult(group, orbits, {"from": "vertices"})


def polytope_facet_orbits(
    P: Any, group: SymmetryGroup | None = None, engine: str | Engine = "auto", **options: Any
) -> FacetOrbitResult:
    """The facet orbits of a :class:`~polytopes.polytope.Polytope` (see
    :meth:`Polytope.facet_orbits`).

    An H-polytope: its implicit equations by cddlib's exact LP, then one exact redundancy LP
    per row orbit (a row is a facet unless the rows outside its class of equal rows imply
    it).  A V-polytope: the adjacency decomposition of the polar
    (:func:`facet_orbits_from_points`).
    """
    from polytopes.polytope import _canonical_h

    n = P.ambient_dimension
    stats: dict[str, Any] = {}
    t0 = time.perf_counter()
    if P.given == "V":
        if P._rays or P._lines:
            raise InvalidConfiguration("facet orbits need a polytope (no rays or lines)")
        pts = P.vertices if options.pop("vertices_first", False) else P._points
        res, eqs_raw, c = facet_orbits_from_points(pts, group, engine, **options)
        group = res.group
        canon_eqs = (
            _canonical_h(
                [(e, _ZERO + sum((x * y for x, y in zip(e, c, strict=True)), _ZERO)) for e in eqs_raw], [], n
            )
            or ()
        )
        equations = tuple(canon_eqs)
        orbits = []
        for o in res.orbits:
            fc = facet_constraint(o.representative, c)
            rep = _canonical_h([(e.coeffs, e.rhs) for e in equations], [(fc.coeffs, fc.rhs, None)], n)
            orbits.append(FacetOrbit(next(r for r in rep or () if not r.equality), o.size))
        stats.update(res.stats)
        stats["seconds"] = round(time.perf_counter() - t0, 3)
        return FacetOrbitResult(group, tuple(orbits), equations, stats)
    if group is None:
        group = h_symmetry_group(P.constraints, n)
    if P.is_empty():
        raise InvalidConfiguration("the polytope is empty: it has no facets")
    implicit = P.implicit_equations()
    eq_rows = [P.constraints[i] for i in sorted(implicit)]
    eq_cons = [Constraint(c.coeffs, c.rhs, True) for c in eq_rows]
    canon_eqs = _canonical_h([(c.coeffs, c.rhs) for c in eq_cons], [], n) or ()
    equations = tuple(canon_eqs)
    # inequality rows in the equivariant normal form, merged when equal
    forms: dict[tuple[Vector, Fraction], str | None] = {}
    for i, c in enumerate(P.constraints):
        if i in implicit or c.equality:
            continue
        a, b = _affine_normal(c.coeffs, c.rhs, equations)
        if not any(a):
            continue  # 0 <= b with b >= 0 on a non-empty polytope
        if (a, b) not in forms or forms[(a, b)] is None:
            forms[(a, b)] = c.name
    keys = list(forms)
    index = {k: i for i, k in enumerate(keys)}
    done: set[int] = set()
    orbits = []
    for i, (a, b) in enumerate(keys):
        if i in done:
            continue
        orbit = {(y, b) for y in group.orbit(a)}
        members = {index[k] for k in orbit if k in index}
        if len(members) != len(orbit):
            raise InvalidConfiguration("the group does not map the rows onto themselves")
        done |= members
        rest = [Constraint(keys[j][0], keys[j][1]) for j in range(len(keys)) if j != i] + list(equations)
        from polytopes.polytope import Polytope

        lp = Polytope.from_h(P.labels, rest).optimize(a, "max", method="auto")
        stats["lps"] = stats.get("lps", 0) + 1
        if lp.status == "optimal" and lp.value is not None and lp.value <= b:
            continue  # implied by the other rows: not a facet
        rep_a = min(y for y, _ in orbit)
        rep = _canonical_h([(e.coeffs, e.rhs) for e in equations], [(rep_a, b, forms[(a, b)])], n)
        orbits.append(FacetOrbit(next(r for r in rep or () if not r.equality), len(orbit), forms[(a, b)]))
    stats["seconds"] = round(time.perf_counter() - t0, 3)
    orbits.sort(key=lambda o: (tuple(o.representative.coeffs), o.representative.rhs))
    return FacetOrbitResult(group, tuple(orbits), equations, stats)


__all__ += ["FacetOrbit", "FacetOrbitResult", "polytope_facet_orbits", "polytope_vertex_orbits"]
