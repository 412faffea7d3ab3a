"""Small exact linear algebra over the integers and the rationals.

These routines are for the small matrices of geometric predicates (at most a few dozen
rows): fraction-free Gaussian elimination (Bareiss) on Python integers, and Gauss-Jordan
elimination over :class:`fractions.Fraction`.  Large systems (polytope dimensions, facet
checks) use python-flint (``flint.fmpq_mat``) in :mod:`polytopes`.

Examples
--------
>>> det_int([[2, 0], [1, 3]])
6
>>> rank_frac([[1, 2], [2, 4]])
1
>>> nullspace_frac([[1, 1, 1]])
[[Fraction(-1, 1), Fraction(1, 1), Fraction(0, 1)], [Fraction(-1, 1), Fraction(0, 1), Fraction(1, 1)]]
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction


def det_int(rows: Sequence[Sequence[int]]) -> int:
    """Determinant of a square integer matrix by Bareiss' fraction-free elimination.

    Parameters
    ----------
    rows : sequence of sequences of int
        A square matrix.

    Returns
    -------
    int
        The exact determinant.
    """
    m = [list(r) for r in rows]
    n = len(m)
    if n == 0:
        return 1
    if n == 1:
        return int(m[0][0])
    if n == 2:
        return int(m[0][0] * m[1][1] - m[0][1] * m[1][0])
    if n == 3:
        a, b, c = m
        return int(
            a[0] * (b[1] * c[2] - b[2] * c[1])
            - a[1] * (b[0] * c[2] - b[2] * c[0])
            + a[2] * (b[0] * c[1] - b[1] * c[0])
        )
    sign = 1
    prev = 1
    for k in range(n - 1):
        if m[k][k] == 0:
            for i in range(k + 1, n):
                if m[i][k] != 0:
                    m[k], m[i] = m[i], m[k]
                    sign = -sign
                    break
            else:
                return 0
        pivot = m[k][k]
        for i in range(k + 1, n):
            mik = m[i][k]
            row_i = m[i]
            row_k = m[k]
            for j in range(k + 1, n):
                row_i[j] = (row_i[j] * pivot - mik * row_k[j]) // prev
        prev = pivot
    return sign * int(m[n - 1][n - 1])


def _rref(rows: Sequence[Sequence[Fraction | int]]) -> tuple[list[list[Fraction]], list[int]]:
    m = [[Fraction(x) for x in r] for r in rows]
    if not m:
        return m, []
    ncols = len(m[0])
    pivots: list[int] = []
    r = 0
    for c in range(ncols):
        p = next((i for i in range(r, len(m)) if m[i][c] != 0), None)
        if p is None:
            continue
        m[r], m[p] = m[p], m[r]
        pv = m[r][c]
        m[r] = [x / pv for x in m[r]]
        for i in range(len(m)):
            if i != r and m[i][c] != 0:
                f = m[i][c]
                m[i] = [a - f * b for a, b in zip(m[i], m[r], strict=True)]
        pivots.append(c)
        r += 1
        if r == len(m):
            break
    return m, pivots


def rank_frac(rows: Sequence[Sequence[Fraction | int]]) -> int:
    """Exact rank of a rational matrix (Gauss-Jordan over Fraction)."""
    return len(_rref(rows)[1])


def nullspace_frac(
    rows: Sequence[Sequence[Fraction | int]], ncols: int | None = None
) -> list[list[Fraction]]:
    """A basis of the right null space ``{x : A x = 0}`` of a rational matrix.

    Parameters
    ----------
    rows : sequence of rows
        The matrix A (may be empty, then ``ncols`` is required).
    ncols : int, optional
        Number of columns when ``rows`` is empty.

    Returns
    -------
    list of list of Fraction
        Basis vectors, one per free column, in reduced form.
    """
    if not rows:
        n = ncols or 0
        return [[Fraction(int(i == j)) for j in range(n)] for i in range(n)]
    n = len(rows[0])
    m, pivots = _rref(rows)
    free = [c for c in range(n) if c not in pivots]
    basis = []
    for f in free:
        v = [Fraction(0)] * n
        v[f] = Fraction(1)
        for i, p in enumerate(pivots):
            v[p] = -m[i][f]
        basis.append(v)
    return basis


def solve_frac(
    rows: Sequence[Sequence[Fraction | int]], rhs: Sequence[Fraction | int]
) -> list[Fraction] | None:
    """One exact solution of ``A x = b``, or ``None`` when the system is inconsistent."""
    if not rows:
        return []
    n = len(rows[0])
    aug = [[*list(r), b] for r, b in zip(rows, rhs, strict=True)]
    m, pivots = _rref(aug)
    if n in pivots:
        return None
    x = [Fraction(0)] * n
    for i, p in enumerate(pivots):
        x[p] = m[i][n]
    return x
