"""Normaliz as a third exact enumeration backend, next to cdd and lrs.

A polytope made with :meth:`Polytope.with_backend("normaliz")
<polytopes.polytope.Polytope.with_backend>` sends its two enumeration problems to the
``normaliz`` program of Bruns, Ichim, Roemer, Sieg and Soeger [Normaliz]_: the vertices,
rays and lines of an H-polytope, and the facets and implicit equations of a V-polytope.  As
for lrs (:mod:`polytopes.lrs`), the removal of redundant rows of a *given* H-representation
and of redundant points of a given V-representation stays with cddlib's exact LP, so all
backends feed the same canonicalization and give identical tuples.

Why Normaliz
    Normaliz computes a cone's support hyperplanes (dually: extreme rays) by a pyramid
    decomposition of the Fourier-Motzkin / beneath-beyond method with a very fast
    incidence-based adjacency test.  On the degenerate cut polytopes of tripoly it is one to
    two orders of magnitude faster than cdd and lrs (``benchmarks/bench_engines.py``,
    docs/performance.md).

Exactness
    Normaliz 3.9 computes in 64-bit integers with overflow checks and repeats a computation
    in GMP integers when an overflow occurs ("--LongLong" would forbid that; tripoly never
    passes it).  All its input and output are integers: tripoly scales every row to
    coprime integers before writing, and reads the vertices as integer vectors with the
    homogenizing coordinate as the common denominator, straight into
    :class:`~fractions.Fraction` (no floats anywhere).

Normaliz's conventions (inhomogeneous input)
    An H-row ``c1 .. cd e`` under ``inhom_inequalities`` means ``c.x + e >= 0`` (under
    ``inhom_equations``, ``= 0``), so tripoly's cdd row ``[b, -a]`` becomes ``[-a, b]``;
    tripoly always adds the trivial row ``0 .. 0 1`` (``1 >= 0``), without which Normaliz
    3.9.4 answers a system of equations alone wrongly (a point comes back empty).  A
    V-input lists ``vertices`` as ``v1*q .. vd*q q``, ``cone`` (rays) and ``subspace``
    (lines).  tripoly asks for the output files ``.ext`` (vertices with last coordinate
    > 0 and recession rays with last coordinate 0), ``.msp`` (a basis of the maximal
    linear subspace, absent when it is 0) and ``.cst`` (the support hyperplanes and
    equations as ``[c, e]`` rows; it may list the trivial ``0 .. 0 1`` row, i.e.
    ``1 >= 0``, which canonicalization drops).  Normaliz writes each matrix as its row
    count, its column count and the rows, and names the matrices of ``.cst`` after them.

Threads
    Normaliz is parallelized with OpenMP.  tripoly passes ``-x=T`` with ``T = threads``
    (default 1, kind to a shared machine): ``Polytope.with_backend("normaliz", threads=2)``.

Errors
    A missing binary, a failing run or unreadable output raise
    :class:`~geometry.errors.SolverFailed`; a run longer than ``timeout`` seconds is killed
    and raises :class:`polytopes.lrs.EnumerationTimeout` (a :class:`SolverFailed`).

References
----------
.. [Normaliz] W. Bruns, B. Ichim, T. Roemer, R. Sieg, C. Soeger, Normaliz: algorithms for
   rational cones and affine monoids, https://www.normaliz.uni-osnabrueck.de (version 3.9.4,
   Debian package ``normaliz``); W. Bruns, B. Ichim, C. Soeger, The power of pyramid
   decomposition in Normaliz, J. Symbolic Comput. 74 (2016) 513-536.

Examples
--------
>>> print(normaliz_input("H", [[1, -1, 0], [0, 1, 0], ["1/2", 0, -1]], {1}, 2), end="")
amb_space 2
inhom_inequalities 3
-1 0 1
0 -2 1
0 0 1
inhom_equations 1
1 0 0
VerticesOfPolyhedron
MaximalSubspace
>>> parse_matrices("2\\n3\\n1 0 2\\n0 1 1\\ninequalities\\n0\\n3\\nequations\\n")["equations"]
[]
"""

from __future__ import annotations

import math
import os
import shutil
import subprocess
import tempfile
from collections.abc import Sequence
from fractions import Fraction
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

from geometry.errors import EnumerationTimeout, InvalidConfiguration, SolverFailed

if TYPE_CHECKING:
    from polytopes.polytope import Polytope

#: The normaliz program; the environment variable ``TRIPOLY_NORMALIZ`` overrides it.
NORMALIZ_PROGRAM = "normaliz"

__all__ = [
    "NORMALIZ_PROGRAM",
    "enumerate_h",
    "enumerate_v",
    "normaliz_available",
    "normaliz_input",
    "parse_matrices",
    "run_normaliz",
]

Rows = list[list[int]]


# ------------------------------------------------------------------------- text formats
def _integer_row(row: Sequence[Any]) -> list[int]:
    """The positive multiple of ``row`` with coprime integer entries."""
    fr = [Fraction(x) for x in row]
    lcm = math.lcm(*(x.denominator for x in fr)) if fr else 1
    ints = [x.numerator * (lcm // x.denominator) for x in fr]
    g = math.gcd(*ints)
    return [v // g for v in ints] if g > 1 else ints


def _block(name: str, rows: Sequence[Sequence[int]]) -> list[str]:
    return [f"{name} {len(rows)}", *(" ".join(map(str, r)) for r in rows)] if rows else []


def normaliz_input(
    kind: Literal["H", "V", "cone"], rows: Sequence[Sequence[Any]], lin: Sequence[int] | set[int], n: int
) -> str:
    """Normaliz input text for cdd-convention ``rows`` in R^n with the 0-based ``lin`` rows
    as equations (H, cone) or lines (V).

    H rows ``[b, -a]`` (``b - a.x >= 0``) become ``inhom_inequalities`` /
    ``inhom_equations`` rows ``[-a, b]``; V rows ``[1, v]`` become ``vertices`` rows
    ``[q v, q]`` (q the lcm of the denominators), ``[0, r]`` rows ``cone`` or, when in
    ``lin``, ``subspace`` rows.  ``"cone"``: H rows ``[0, -a]`` of a pointed cone
    ``{x : a.x <= 0}``, written homogeneously (``inequalities`` / ``equations`` rows ``-a``,
    no homogenizing coordinate: about 8% less time than the inhomogeneous input on the
    tangent cones of :mod:`polytopes.orbits`), asking for ``ExtremeRays``.  Every row is
    scaled to coprime integers.

    >>> print(normaliz_input("cone", [[0, 1, 0], [0, 0, 1]], (), 2), end="")  # x, y >= 0
    amb_space 2
    inequalities 2
    1 0
    0 1
    ExtremeRays
    """
    lin = set(lin)
    for r in rows:
        if len(r) != n + 1:
            raise InvalidConfiguration(f"a Normaliz row has {len(r)} entries, expected {n + 1}")
    out = [f"amb_space {n}"]
    if kind == "cone":
        if any(Fraction(r[0]) != 0 for r in rows):
            raise InvalidConfiguration("a cone for Normaliz has right-hand sides 0")
        ineqs = [_integer_row(r[1:]) for i, r in enumerate(rows) if i not in lin]
        eqs = [_integer_row(r[1:]) for i, r in enumerate(rows) if i in lin]
        out += _block("inequalities", ineqs) + _block("equations", eqs) + ["ExtremeRays"]
    elif kind == "H":
        ineqs = [_integer_row([*r[1:], r[0]]) for i, r in enumerate(rows) if i not in lin]
        eqs = [_integer_row([*r[1:], r[0]]) for i, r in enumerate(rows) if i in lin]
        # 1 >= 0 makes the homogenizing coordinate nonnegative: without any inequality
        # Normaliz 3.9.4 misreads a system of equations (a point comes back empty)
        ineqs.append([0] * n + [1])
        out += _block("inhom_inequalities", ineqs) + _block("inhom_equations", eqs)
        out += ["VerticesOfPolyhedron", "MaximalSubspace"]  # no facets: ~15% less time
    else:
        verts, cone, sub = [], [], []
        for i, r in enumerate(rows):
            x0 = Fraction(r[0])
            if i in lin:
                sub.append(_integer_row(r[1:]))
            elif x0 == 0:
                cone.append(_integer_row(r[1:]))
            else:
                verts.append(_integer_row([*(Fraction(x) / x0 for x in r[1:]), Fraction(1)]))
        if not verts:
            raise InvalidConfiguration("a V-representation for Normaliz needs a point")
        out += _block("vertices", verts) + _block("cone", cone) + _block("subspace", sub)
        out += ["SupportHyperplanes", "VerticesOfPolyhedron"]
    return "\n".join(out) + "\n"


def parse_matrices(text: str) -> dict[str, Rows]:
    """The matrices of a Normaliz ``.cst``-style file: ``m``, ``n``, m rows of n integers,
    then the matrix's name; returns ``{name: rows}``.  A file without names (``.ext``,
    ``.msp``) gives the key ``""``.

    Raises
    ------
    SolverFailed
        When the text is not such a sequence of matrices.
    """
    tokens = text.split()
    out: dict[str, Rows] = {}
    k = 0
    try:
        while k < len(tokens):
            m, n = int(tokens[k]), int(tokens[k + 1])
            k += 2
            rows = [[int(t) for t in tokens[k + i * n : k + (i + 1) * n]] for i in range(m)]
            if any(len(r) != n for r in rows):
                raise SolverFailed("Normaliz output ends inside a matrix (killed or truncated?)")
            k += m * n
            name = ""
            if k < len(tokens) and not tokens[k].lstrip("-").isdigit():
                name = tokens[k]
                k += 1
            out[name] = rows
    except (ValueError, IndexError):
        raise SolverFailed(
            f"unreadable Normaliz output near token {k}: {' '.join(tokens[k : k + 5])!r}"
        ) from None
    return out


# ----------------------------------------------------------------------- running normaliz
def _program(program: str | None) -> str:
    name = program or os.environ.get("TRIPOLY_NORMALIZ") or NORMALIZ_PROGRAM
    path = shutil.which(name)
    if path is None:
        raise SolverFailed(
            f"the Normaliz program {name!r} is not on PATH: install it (Debian package normaliz, "
            "or `make deps`) or use backend='cdd'"
        )
    return path


def normaliz_available(program: str | None = None) -> bool:
    """Whether the normaliz program can be found."""
    try:
        _program(program)
    except SolverFailed:
        return False
    return True


def run_normaliz(
    kind: Literal["H", "V", "cone"],
    rows: Sequence[Sequence[Any]],
    lin: Sequence[int] | set[int],
    n: int,
    *,
    timeout: float | None = None,
    threads: int = 1,
    program: str | None = None,
) -> dict[str, Rows]:
    """Run Normaliz on cdd-convention rows in R^n and return its matrices.

    Returns
    -------
    dict
        ``"ext"``: the rows of ``.ext`` (``[q v, q]`` vertices, ``[r, 0]`` rays),
        ``"msp"``: a basis of the maximal subspace (``[l, 0]``), and ``"inequalities"``,
        ``"equations"``: the ``[c, e]`` rows of ``.cst``.  For ``kind="cone"`` only
        ``"ext"`` is filled: the extreme rays as ``[r, 0]`` rows.

    Raises
    ------
    EnumerationTimeout
        After ``timeout`` seconds (the process is killed).
    SolverFailed
        When Normaliz is missing, fails or writes unreadable output.
    """
    exe = _program(program)
    if threads < 1:
        raise InvalidConfiguration(f"Normaliz threads must be at least 1, got {threads}")
    with tempfile.TemporaryDirectory(prefix="tripoly-nmz-") as tmp:
        (Path(tmp) / "p.in").write_text(normaliz_input(kind, rows, lin, n))
        env = {**os.environ, "OMP_NUM_THREADS": str(threads)}
        outputs = ["--ext"] if kind == "cone" else ["--ext", "--msp", "--cst"]
        try:
            run = subprocess.run(
                [exe, f"-x={threads}", *outputs, "p"],
                capture_output=True,
                text=True,
                timeout=timeout,
                cwd=tmp,
                env=env,
            )
        except subprocess.TimeoutExpired:
            raise EnumerationTimeout(
                f"Normaliz did not finish in {timeout:g} s", float(timeout or 0)
            ) from None
        except OSError as exc:
            raise SolverFailed(f"could not run Normaliz ({exe}): {exc}") from None
        files = {s: Path(tmp) / f"p.{s}" for s in ("ext", "msp", "cst")}
        need = ("ext",) if kind == "cone" else ("ext", "cst")
        if run.returncode != 0 or not all(files[f].exists() for f in need):
            tail = " ".join((run.stderr or run.stdout).split())[-300:]
            raise SolverFailed(f"Normaliz failed (exit status {run.returncode}): {tail}")
        if kind == "cone":
            rays = parse_matrices(files["ext"].read_text()).get("", [])
            if any(len(r) != n for r in rays):
                raise SolverFailed(f"Normaliz's extreme rays do not have {n} entries")
            return {"ext": [[*r, 0] for r in rays], "msp": [], "inequalities": [], "equations": []}
        cst = parse_matrices(files["cst"].read_text())
        ext = parse_matrices(files["ext"].read_text()).get("", [])
        msp = parse_matrices(files["msp"].read_text()).get("", []) if files["msp"].exists() else []
    width = n + 1
    for name, mat in (("ext", ext), ("msp", msp), *cst.items()):
        if name in ("ext", "msp", "inequalities", "equations") and any(len(r) != width for r in mat):
            raise SolverFailed(f"Normaliz's {name} rows do not have {width} entries")
    return {
        "ext": ext,
        "msp": msp,
        "inequalities": cst.get("inequalities", []),
        "equations": cst.get("equations", []),
    }


def _options(p: Polytope) -> tuple[float | None, int]:
    t = p._cache.get("lrs_timeout")
    return (None if t is None else float(t)), int(p._cache.get("threads", 1))


def enumerate_h(p: Polytope) -> tuple[list[tuple[Fraction, ...]], list[tuple[Fraction, ...]], list[Any]]:
    """Vertices, rays and lines of the H-polytope ``p`` by Normaliz (before canonicalization).

    Examples
    --------
    >>> from polytopes import Constraint, Polytope
    >>> P = Polytope.from_h("xy", [Constraint((-1, 0), 0), Constraint((0, -1), 0)])
    >>> enumerate_h(P)  # doctest: +SKIP
    ([(Fraction(0, 1), Fraction(0, 1))], [(Fraction(1, 0), ...)], [])
    """
    from polytopes.constraint import _primitive

    rows, lin = p.h_matrix_rows()
    timeout, threads = _options(p)
    out = run_normaliz("H", rows, lin, p.ambient_dimension, timeout=timeout, threads=threads)
    pts: list[tuple[Fraction, ...]] = []
    rays: list[tuple[Fraction, ...]] = []
    memo: dict[tuple[int, int], Fraction] = {}  # few distinct entries: build each Fraction once

    def frac(a: int, q: int) -> Fraction:
        got = memo.get((a, q))
        if got is None:
            got = memo[a, q] = Fraction(a, q)
        return got

    for row in out["ext"]:
        q = row[-1]
        if q == 0:
            rays.append(_primitive([Fraction(x) for x in row[:-1]]))
        elif q > 0:
            pts.append(tuple(frac(x, q) for x in row[:-1]))
        else:
            raise SolverFailed(f"Normaliz returned a generator with negative homogenizing coordinate {q}")
    lines = [tuple(Fraction(x) for x in row[:-1]) for row in out["msp"]]
    if not pts:  # empty: Normaliz still reports the recession cone of the empty set
        return [], [], []
    return pts, rays, lines


def enumerate_v(
    rows: Sequence[Sequence[Any]], lin: set[int], n: int, timeout: float | None = None, threads: int = 1
) -> tuple[Sequence[Sequence[Fraction]], set[int]]:
    """The facet rows ``[b, -a]`` (b - a.x >= 0) and the 0-based equation rows of the
    V-rows ``[1, v]`` / ``[0, r]`` (lines in ``lin``) in R^n, by Normaliz."""
    out = run_normaliz("V", rows, lin, n, timeout=timeout, threads=threads)
    array = [[Fraction(x) for x in (r[-1], *r[:-1])] for r in out["inequalities"]]
    first_eq = len(array)
    array += [[Fraction(x) for x in (r[-1], *r[:-1])] for r in out["equations"]]
    return array, set(range(first_eq, len(array)))
