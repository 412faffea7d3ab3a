"""Independent check of an explicit vertex list of P0 (TI §2.1, formula (1)), every vertex.

The pair-system search (:mod:`polytopes.stable_section`) lists the vertices of P0 of
``pentagon-center`` (10,359,233) and of the affinely regular hexagon (7,850,586); its
:func:`~polytopes.stable_section.vertex_arrays` hands them over as integer arrays
``X`` (N x n) and ``D`` (N): vertex ``k`` is ``X[k] / D[k]``.  This module imports nothing
from ``polytopes/`` or ``formulations/``.  From the point coordinates alone it rebuilds the
system with :mod:`proofs.exact` (the d-simplices, improper pairs by the circuit criterion,
normalized volumes, the hull volume by its own placing triangulation; :func:`p0_rows`),
computes the symmetry group of that system itself (every coordinate permutation mapping
the rows onto themselves, by a plain backtracking search), and checks with compiled numba
kernels over the integer arrays:

1. every point satisfies every row exactly (integer arithmetic, overflow ruled out first);
2. every point is a vertex: its tight rows, the volume equation included, have rank ``n``.
   Coordinates pinned by a tight bound (a tight row with one nonzero entry) are eliminated
   exactly; the rest of the tight rows is row-reduced modulo the prime ``p = 2^31 - 1``.
   A rank modulo ``p`` equal to ``n`` proves full rational rank (a nonzero minor modulo
   ``p`` is a nonzero integer); when it comes out short, the exact rank over Q decides
   (:func:`proofs.exact.rank`);
3. the points are pairwise distinct (each reduced to lowest terms and put into an
   open-addressing hash table; points with equal hashes are compared exactly);
4. the list is closed under the group (every image of every point is looked up in the
   table and compared exactly), and the orbits are counted twice:
   as the points that are the lexicographic minimum of their orbit, and by Burnside's lemma
   (``sum_g fix(g) / |G|``); the two must agree;
5. the integral points listed are exactly the triangulations of the configuration
   (:func:`proofs.exact.all_triangulations`, brute force).

Checks 1-5 show that the list consists of ``N`` distinct vertices, closed under the
symmetries, with the right integral part; so ``N`` is a certified *lower bound* on the
number of vertices, and the orbit counts are exact for the listed set.  They do **not**
show completeness (that P0 has no vertex outside the list).  The search's completeness
argument is a structural lemma (every vertex takes values in ``{0, 1/2, 1, a, 1 - a}`` and
is one labelling of the coordinates; proved in :mod:`proofs.verify_p0_count`) plus the
search visiting every labelling.  With ``complete=True`` (``--complete``) the checker
re-checks the second half with its own code:

6. :func:`proofs.verify_p0_count.count_vertices` counts the labellings that are vertices
   by a different search (a depth-first search over the coordinates' labels, not the
   generator's stable-set / weight-window search); the count must equal ``N``.  Since the
   ``N`` listed points are distinct vertices, equal counts mean the list is all of them.

What remains unchecked by machine is then the lemma itself (a short proof on paper, in
that module's docstring) and the checker's own code; both searches agree with plain
cddlib on the small systems of the tests.

    .venv/bin/python -m proofs.verify_p0_vertices FILE.npz [--complete] [--json]

reads ``points`` (coordinates as strings, shape m x d), ``labels`` (the simplex of each
column, shape n x (d+1)), ``X`` and ``D``, as written by
``benchmarks/bench_simplex_targets.py --save``.

Examples
--------
>>> import numpy as np
>>> pts = [(0, 0), (1, 0), (0, 1), (1, 1)]  # the unit square: P0 is a segment
>>> labels = [(0, 1, 2), (0, 1, 3), (0, 2, 3), (1, 2, 3)]
>>> X = np.array([[1, 0, 0, 1], [0, 1, 1, 0]])
>>> out = verify(pts, labels, X, np.array([1, 1]))
>>> out["n_vertices"], out["group_order"], out["n_orbits"], out["triangulations"]
(2, 8, 1, 2)
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from collections.abc import Sequence
from fractions import Fraction
from typing import Any

import numpy as np
from numba import njit

from proofs import exact

PRIME = 2**31 - 1
"""Products of two residues fit in int64."""

__all__ = ["PRIME", "Failure", "p0_system", "pair_rows", "row_group", "verify"]


class Failure(Exception):
    """The vertex list fails a check."""


# ------------------------------------------------------------------------- the system
def p0_system(
    points: Sequence[Sequence[Any]],
) -> tuple[list[exact.Simp], list[tuple[tuple[int, ...], int, bool]]]:
    """The d-simplices (lexicographic) and the rows of P0 as primitive integer rows
    ``(a, b, equality)`` meaning ``a.x <= b`` (or ``== b``), built by :mod:`proofs.exact`.

    >>> S, rows = p0_system([(0, 0), (1, 0), (0, 1), (1, 1)])
    >>> len(S), len(rows), rows[-1]
    (4, 13, ((1, 1, 1, 1), 2, True))
    """
    P = [tuple(Fraction(x) for x in p) for p in points]
    simps = exact.d_simplices(P)
    out: list[tuple[tuple[int, ...], int, bool]] = []
    for coeffs, sense, rhs in exact.p0_rows(P, simps):
        vals = [coeffs.get(s, Fraction(0)) for s in simps] + [rhs]
        if sense == ">=":
            vals = [-v for v in vals]
        lcm = math.lcm(*(v.denominator for v in vals))
        ints = [int(v * lcm) for v in vals]
        g = math.gcd(*ints)
        if sense == "==" and ints[-1] < 0:
            g = -g
        ints = [v // g for v in ints]
        out.append((tuple(ints[:-1]), ints[-1], sense == "=="))
    return simps, out


def _image(perm: Sequence[int], a: Sequence[int]) -> tuple[int, ...]:
    out = [0] * len(a)
    for j, x in enumerate(a):
        out[perm[j]] = x
    return tuple(out)


def row_group(
    rows: Sequence[tuple[tuple[int, ...], int, bool]], n: int, limit: int = 100_000
) -> list[tuple[int, ...]]:
    """Every permutation ``g`` of the ``n`` coordinates (``x -> y``, ``y[g[j]] = x[j]``)
    that maps the row set onto itself, by backtracking over the images of coordinates
    ``0, 1, ...``: a partial assignment is abandoned when a row supported on the assigned
    coordinates has no image among the rows, or a coordinate would go to one with another
    multiset of (row, coefficient) types.  Raises :class:`Failure` past ``limit`` elements.

    >>> rows = [((1, 0, 0), 1, False), ((0, 1, 0), 1, False), ((0, 0, 1), 1, False), ((1, 1, 0), 1, False)]
    >>> row_group(rows, 3)
    [(0, 1, 2), (1, 0, 2)]
    """
    row_set = {(a, b, e) for a, b, e in rows}
    sig = []
    for j in range(n):
        sig.append(sorted((a[j], b, e, sum(1 for x in a if x)) for a, b, e in rows if a[j]))
    supports = [[j for j, x in enumerate(a) if x] for a, _, _ in rows]
    ending: list[list[int]] = [[] for _ in range(n)]
    for k, sup in enumerate(supports):
        ending[max(sup) if sup else 0].append(k)
    out: list[tuple[int, ...]] = []
    perm = [-1] * n
    used = [False] * n

    def rows_ok(j: int) -> bool:
        for k in ending[j]:
            a, b, e = rows[k]
            img = [0] * n
            for i in supports[k]:
                img[perm[i]] = a[i]
            if (tuple(img), b, e) not in row_set:
                return False
        return True

    def rec(j: int) -> None:
        if j == n:
            out.append(tuple(perm))
            if len(out) > limit:
                raise Failure(f"the symmetry group has more than {limit} elements")
            return
        for t in range(n):
            if not used[t] and sig[t] == sig[j]:
                perm[j], used[t] = t, True
                if rows_ok(j):
                    rec(j + 1)
                perm[j], used[t] = -1, False

    rec(0)
    return out


# ------------------------------------------------------------------------- kernels
@njit(cache=True)
def _inv(a: int, p: int) -> int:  # pragma: no cover - compiled
    r, e, b = 1, p - 2, a % p
    while e:
        if e & 1:
            r = r * b % p
        b = b * b % p
        e >>= 1
    return r


@njit(cache=True)
def _check_points(X, pos, D, indptr, cols, vals, rhs, eq, p, Xn, Dn, status):  # type: ignore[no-untyped-def]  # pragma: no cover - compiled
    """Per point (column ``j`` of ``X`` is coordinate ``pos[j]``): reduce to lowest terms
    into ``Xn, Dn`` (the checker's column order); status 0 vertex (rank n modulo ``p``),
    1 infeasible, 2 tight rank short modulo ``p`` (exact rank needed), 3 ``D <= 0``."""
    N, n = X.shape
    m = len(rhs)
    x = np.empty(n, np.int64)
    v = np.empty(n, np.int64)
    basis = np.zeros((n, n), np.int64)
    have = np.zeros(n, np.bool_)
    pinned = np.zeros(n, np.bool_)
    tight = np.empty(m, np.int64)
    for k in range(N):
        d = np.int64(D[k])
        if d <= 0:
            status[k] = 3
            continue
        g = d
        for j in range(n):
            x[pos[j]] = X[k, j]
        for j in range(n):
            a = abs(x[j])
            while a:
                g, a = a, g % a
        for j in range(n):
            x[j] //= g
            Xn[k, j] = x[j]
        d //= g
        Dn[k] = d
        # feasibility, tight rows, coordinates pinned by a tight one-entry row
        nt = 0
        bad = False
        pinned[:] = False
        for r in range(m):
            s = np.int64(0)
            for q in range(indptr[r], indptr[r + 1]):
                s += vals[q] * x[cols[q]]
            t = rhs[r] * d
            if s > t or (eq[r] and s != t):
                bad = True
                break
            if s == t:
                if indptr[r + 1] - indptr[r] == 1:
                    pinned[cols[indptr[r]]] = True
                else:
                    tight[nt] = r
                    nt += 1
        if bad:
            status[k] = 1
            continue
        rank = 0
        for j in range(n):
            have[j] = False
            if pinned[j]:
                rank += 1
        for i in range(nt):
            if rank == n:
                break
            r = tight[i]
            v[:] = 0
            for q in range(indptr[r], indptr[r + 1]):
                c = cols[q]
                if not pinned[c]:
                    v[c] = vals[q] % p
            for c in range(n):
                if v[c] == 0:
                    continue
                if have[c]:
                    f = v[c]
                    for c2 in range(c, n):
                        v[c2] = (v[c2] - f * basis[c, c2]) % p
                else:
                    f = _inv(v[c], p)
                    for c2 in range(c, n):
                        basis[c, c2] = v[c2] * f % p
                    have[c] = True
                    rank += 1
                    break
        status[k] = 0 if rank == n else 2


@njit(cache=True)
def _hash_row(x, d):  # type: ignore[no-untyped-def]  # pragma: no cover - compiled
    h = np.uint64(0x9E3779B97F4A7C15) ^ np.uint64(d)
    for j in range(len(x)):
        h ^= np.uint64(x[j]) + np.uint64(0x9E3779B97F4A7C15) + (h << np.uint64(6)) + (h >> np.uint64(2))
        h *= np.uint64(0xBF58476D1CE4E5B9)
        h ^= h >> np.uint64(31)
    h ^= h >> np.uint64(33)  # final mix: the table uses the low bits
    h *= np.uint64(0xFF51AFD7ED558CCD)
    return h ^ (h >> np.uint64(33))


@njit(cache=True)
def _hashes(Xn, Dn, out):  # type: ignore[no-untyped-def]  # pragma: no cover - compiled
    for k in range(len(Dn)):
        out[k] = _hash_row(Xn[k], Dn[k])


@njit(cache=True)
def _same(Xn, Dn, i, x, d):  # type: ignore[no-untyped-def]  # pragma: no cover - compiled
    if Dn[i] != d:
        return False
    for j in range(len(x)):  # noqa: SIM110 - a loop numba compiles
        if Xn[i, j] != x[j]:
            return False
    return True


@njit(cache=True)
def _table(Xn, Dn, hs, size):  # type: ignore[no-untyped-def]  # pragma: no cover - compiled
    """Open-addressing hash table of the points (``size`` a power of two > N); returns it
    and ``(i, j)`` for the first point ``j`` equal to an earlier ``i`` (exact comparison
    whenever the hashes agree), or ``(-1, -1)``."""
    table = np.full(size, -1, np.int64)
    mask = np.uint64(size - 1)
    for k in range(len(Dn)):
        pos = np.int64(hs[k] & mask)
        while table[pos] != -1:
            i = table[pos]
            if hs[i] == hs[k] and _same(Xn, Dn, i, Xn[k], Dn[k]):
                return table, i, k
            pos = (pos + 1) & (size - 1)
        table[pos] = k
    return table, -1, -1


@njit(cache=True)
def _find(table, hs, Xn, Dn, y, d, h):  # type: ignore[no-untyped-def]  # pragma: no cover - compiled
    size = len(table)
    pos = np.int64(h & np.uint64(size - 1))
    while table[pos] != -1:
        i = table[pos]
        if hs[i] == h and _same(Xn, Dn, i, y, d):
            return i
        pos = (pos + 1) & (size - 1)
    return -1


@njit(cache=True)
def _orbits(Xn, Dn, hs, table, G):  # type: ignore[no-untyped-def]  # pragma: no cover - compiled
    """Closure under ``G`` and orbit counts.  Returns ``(missing point, missing g, minima,
    integral minima, fixed[g], integral fixed[g])``; ``missing = -1`` when closed."""
    N, n = Xn.shape
    y = np.empty(n, np.int64)
    fix = np.zeros(len(G), np.int64)
    fix_int = np.zeros(len(G), np.int64)
    minima = 0
    minima_int = 0
    for k in range(N):
        d = Dn[k]
        is_min = True
        for gi in range(len(G)):
            g = G[gi]
            for j in range(n):
                y[g[j]] = Xn[k, j]
            if _find(table, hs, Xn, Dn, y, d, _hash_row(y, d)) < 0:
                return k, gi, 0, 0, fix, fix_int
            same = True
            for j in range(n):
                if y[j] != Xn[k, j]:
                    if y[j] < Xn[k, j]:
                        is_min = False
                    same = False
                    break
            if same:
                fix[gi] += 1
                if d == 1:
                    fix_int[gi] += 1
        if is_min:
            minima += 1
            if d == 1:
                minima_int += 1
    return -1, -1, minima, minima_int, fix, fix_int


# ------------------------------------------------------------------------- the check
def pair_rows(
    rows: Sequence[tuple[tuple[int, ...], int, bool]],
) -> tuple[list[tuple[int, int]], list[int], int]:
    """``(edges, weights, volume)`` of the checker's P0 rows: bounds ``-x_s <= 0``,
    ``x_s <= 1``, pairs ``x_s + x_t <= 1`` and one equation with positive coefficients
    (what :mod:`proofs.verify_p0_count` needs); :class:`Failure` otherwise."""
    edges: list[tuple[int, int]] = []
    eqs = []
    for a, b, e in rows:
        sup = [j for j, c in enumerate(a) if c]
        if e:
            eqs.append((a, b))
        elif len(sup) == 1 and (a[sup[0]], b) in ((1, 1), (-1, 0)):
            continue
        elif len(sup) == 2 and a[sup[0]] == a[sup[1]] == b == 1:
            edges.append((sup[0], sup[1]))
        else:
            raise Failure("a row of P0 is not a bound, a pair row or the volume equation")
    if len(eqs) != 1 or any(c <= 0 for c in eqs[0][0]):
        raise Failure("P0 must have one equation with positive coefficients")
    return edges, list(eqs[0][0]), eqs[0][1]


def _show(X: Any, D: Any, k: int) -> str:
    return "(" + ", ".join(exact.fstr(Fraction(int(x), int(D[k]))) for x in X[k]) + ")"


def verify(
    points: Sequence[Sequence[Any]],
    labels: Sequence[Sequence[int]],
    X: Any,
    D: Any,
    claims: dict[str, int] | None = None,
    prime: int = PRIME,
    complete: bool = False,
) -> dict[str, Any]:
    """Run checks 1-5 of the module docstring on the points ``X[k] / D[k]`` of P0 of the
    configuration ``points`` (column ``j`` of ``X`` is the simplex ``labels[j]``).

    ``claims`` (any of ``n_vertices, n_integral_vertices, n_orbits, n_integral_orbits,
    n_fractional_orbits, group_order``) must equal the checked counts.  ``prime`` is the
    modulus of check 2 (at most ``2^31 - 1``; a small one exercises the exact fallback).
    With ``complete``, also check 6: the labelling count of :mod:`proofs.verify_p0_count`
    equals the number of distinct vertices listed, so the list is complete.
    Returns the counts and timings; raises :class:`Failure` at the first failed check.
    """
    if not 2 <= prime <= PRIME:
        raise Failure("the prime must lie in [2, 2^31 - 1]")
    t0 = time.perf_counter()
    simps, rows = p0_system(points)
    n = len(simps)
    where = {s: j for j, s in enumerate(simps)}
    try:
        pos = np.array([where[tuple(int(i) for i in s)] for s in labels], dtype=np.int64)
    except KeyError as exc:
        raise Failure(f"the column {exc} is not a d-simplex of the configuration") from None
    if sorted(pos.tolist()) != list(range(n)):
        raise Failure(f"the columns are not the {n} d-simplices, each once")
    X = np.asarray(X)
    D = np.asarray(D).astype(np.int64)
    if X.ndim != 2 or X.shape[1] != n or D.shape != (X.shape[0],):
        raise Failure(f"X must have shape (N, {n}) and D shape (N,)")
    if X.dtype.kind not in "iu" or (X.dtype.kind == "u" and X.size and int(X.max()) >= 2**62):
        raise Failure("X must be an integer array (entries below 2^62)")
    if X.dtype not in (np.int32, np.int64):
        X = X.astype(np.int64)
    N = len(D)
    # CSR rows; int64 safety: |a.x| + |b d| < 2^62 for every row and point
    indptr, cols, vals = [0], [], []
    for a, _b, _e in rows:
        for j, c in enumerate(a):
            if c:
                cols.append(j)
                vals.append(c)
        indptr.append(len(cols))
    rhs = np.array([b for _, b, _ in rows], dtype=np.int64)
    eqf = np.array([e for _, _, e in rows], dtype=np.bool_)
    xmax = max(abs(int(X.max(initial=0))), abs(int(X.min(initial=0))))
    dmax = int(np.abs(D).max(initial=0))
    amax = max(sum(abs(c) for c in a) for a, _, _ in rows)
    bmax = int(np.abs(rhs).max())
    if amax * xmax + bmax * dmax >= 2**62:
        raise Failure("the numbers are too large for the int64 check")
    Xn = np.empty_like(X)  # lowest terms are no larger: X's dtype suffices
    Dn = np.empty(N, dtype=np.int64)
    status = np.empty(N, dtype=np.int8)
    _check_points(
        X,
        pos,
        D,
        np.array(indptr, dtype=np.int64),
        np.array(cols, dtype=np.int64),
        np.array(vals, dtype=np.int64),
        rhs,
        eqf,
        np.int64(prime),
        Xn,
        Dn,
        status,
    )
    t_points = time.perf_counter() - t0
    for code, what in ((3, "has a denominator <= 0"), (1, "violates a row of P0")):
        bad = np.nonzero(status == code)[0]
        if len(bad):
            k = int(bad[0])
            raise Failure(f"point {k} {_show(Xn, Dn, k) if code == 1 else ''} {what}".replace("  ", " "))
    exact_fallbacks = 0
    for k in np.nonzero(status == 2)[0].tolist():  # short modulo p: decide over Q
        exact_fallbacks += 1
        xk = [Fraction(int(v), int(Dn[k])) for v in Xn[k]]
        tight = [list(a) for a, b, _ in rows if sum(c * v for c, v in zip(a, xk, strict=True)) == b]
        if exact.rank([[Fraction(c) for c in r] for r in tight]) < n:
            raise Failure(f"point {k} {_show(Xn, Dn, k)} is not a vertex (its tight rows have rank < {n})")
    t1 = time.perf_counter()
    hs = np.empty(N, dtype=np.uint64)
    _hashes(Xn, Dn, hs)
    size = 1 << max(4, (2 * N).bit_length())
    table, i, j = _table(Xn, Dn, hs, size)
    if i >= 0:
        raise Failure(f"points {i} and {j} are the same vertex {_show(Xn, Dn, int(i))}")
    group = row_group(rows, n)
    G = np.array(group, dtype=np.int64).reshape(len(group), n)
    miss, gi, minima, minima_int, fix, fix_int = _orbits(Xn, Dn, hs, table, G)
    if miss >= 0:
        raise Failure(
            f"the list is not closed under the symmetries: the image of point {miss} {_show(Xn, Dn, int(miss))} "
            f"under symmetry {gi} is missing"
        )
    order_g = len(group)
    if int(fix.sum()) % order_g or int(fix.sum()) // order_g != minima:
        raise Failure("Burnside's count differs from the count of orbit minima")
    if int(fix_int.sum()) % order_g or int(fix_int.sum()) // order_g != minima_int:
        raise Failure("Burnside's count of integral orbits differs from the count of their minima")
    t2 = time.perf_counter()
    P = [tuple(Fraction(x) for x in p) for p in points]
    tri = {frozenset(simps[j] for j in range(n) if Xn[k, j]) for k in np.nonzero(Dn == 1)[0].tolist()}
    n_int = int((Dn == 1).sum())
    truth = set(exact.all_triangulations(P, simps))
    if tri != truth or n_int != len(truth):
        raise Failure(f"the integral points listed ({n_int}) are not exactly the {len(truth)} triangulations")
    out: dict[str, Any] = {
        "n_vertices": N,
        "n_integral_vertices": n_int,
        "n_orbits": minima,
        "n_integral_orbits": minima_int,
        "n_fractional_orbits": minima - minima_int,
        "group_order": order_g,
        "rows": len(rows),
        "dimension": n,
        "triangulations": len(truth),
        "exact_rank_fallbacks": exact_fallbacks,
        "max_denominator": int(Dn.max(initial=0)),
        "seconds_points": round(t_points, 1),
        "seconds_distinct_orbits": round(t2 - t1, 1),
        "seconds": round(time.perf_counter() - t0, 1),
        "complete": "not re-proved (see the module docstring)",
    }
    if complete:
        from proofs.verify_p0_count import count_vertices

        t3 = time.perf_counter()
        edges, w, V = pair_rows(rows)
        total, integral = count_vertices(n, edges, w, V)
        if (total, integral) != (N, n_int):
            raise Failure(
                f"the labelling count gives {total} vertices ({integral} integral), the list has {N} ({n_int})"
            )
        out["seconds_count"] = round(time.perf_counter() - t3, 1)
        out["seconds"] = round(time.perf_counter() - t0, 1)
        out["complete"] = (
            f"re-proved: the labelling count (proofs/verify_p0_count.py) gives {total} vertices, {integral} integral"
        )
    for key, value in (claims or {}).items():
        if key not in out or out[key] != value:
            raise Failure(f"claimed {key} = {value}, checked {out.get(key)}")
    return out


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m proofs.verify_p0_vertices FILE.npz [--json]``: exit 0 verified, 1 failed."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file", help=".npz with arrays points, labels, X, D")
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--complete", action="store_true", help="also the labelling count (check 6)")
    args = ap.parse_args(argv)
    try:
        with np.load(args.file) as z:
            points = [[Fraction(str(x)) for x in r] for r in z["points"]]
            labels = [tuple(int(i) for i in r) for r in z["labels"]]
            out = verify(points, labels, z["X"], z["D"], complete=args.complete)
    except (OSError, KeyError, ValueError) as exc:
        print(f"error: cannot read {args.file}: {exc}", file=sys.stderr)
        return 2
    except Failure as exc:
        print(json.dumps({"verified": False, "reason": str(exc)}) if args.json else f"FAILED: {exc}")
        return 1
    out["verified"] = True
    print(json.dumps(out) if args.json else "\n".join(f"{k}: {v}" for k, v in out.items()))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
