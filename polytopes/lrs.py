"""lrslib as a second exact enumeration backend: reverse search next to cdd's double description.

:class:`~polytopes.polytope.Polytope` enumerates with cddlib by default.  A polytope made with
:meth:`Polytope.with_backend("lrs") <polytopes.polytope.Polytope.with_backend>` (or
:func:`with_backend`) sends its two enumeration problems to David Avis's ``lrs`` program
[Avis]_ instead: the vertices, rays and lines of an H-polytope, and the facets and implicit
equations of a V-polytope.  The removal of redundant rows of a given H-representation
(:attr:`~Polytope.facets` of an H-polytope, an LP task) and of redundant points of a given
V-representation stay with cddlib's exact LP on either backend, so both backends feed the
same canonicalization and give identical tuples.

Exactness
    ``lrs`` (lrslib 7.1, "hybrid arithmetic") starts in 64-bit integers with overflow
    checks, restarts in 128-bit and then in GMP arithmetic when an overflow is possible, and
    writes every number as an exact integer or ``p/q``.  The output is parsed straight into
    :class:`~fractions.Fraction` (no floats anywhere); on a restart lrs rewrites its output
    file, which is why tripoly always gives it an output file and reads only the last
    ``begin ... end`` block.

lrs's conventions (as for cdd)
    H rows ``b -a1 ... -ad`` mean ``b - a.x >= 0``, equations are listed on a
    ``linearity k i1 .. ik`` line (1-based); V rows are ``1 v`` for a vertex, ``0 r`` for a
    ray, and the output ``linearity`` rows are lines (V output) or equations (H output).  lrs
    writes ``*****`` for the unknown row count, prints vertices with leading 1 (a leading
    entry other than 0 or 1 is divided out all the same), scales rays and facets to
    integers, and ends an infeasible H-input with ``No feasible solution``.  Unlike cdd it
    lists the apex of a cone as a vertex.

Errors
    A missing binary, a failing run or unreadable output raise
    :class:`~geometry.errors.SolverFailed`; a run longer than ``timeout`` seconds is killed
    and raises :class:`EnumerationTimeout` (a :class:`SolverFailed`).

When to use which backend: see ``docs/performance.md`` (sections on vertex enumeration and
on cdd, lrs and Normaliz) and :func:`choose_backend`, which implements the measured rule
behind ``backend="auto"`` (Normaliz, :mod:`polytopes.normaliz`, for all but small inputs).

References
----------
.. [Avis] D. Avis, lrs: a revised implementation of the reverse search vertex enumeration
   algorithm, in Polytopes -- Combinatorics and Computation, DMV Seminar 29, Birkhauser
   2000, 177-198; lrslib 7.1 user guide.

Examples
--------
>>> from polytopes import Polytope
>>> sq = Polytope.from_v("xy", [(0, 0), (1, 0), (0, 1), ("1/2", "1")]).with_backend("lrs")
>>> sq.backend, len(sq.facets)
('lrs', 4)
>>> parse_lrs("V-representation\\nbegin\\n***** 3 rational\\n 1 1/2 0\\n 0 1 1\\nend\\n").rows
((Fraction(1, 1), Fraction(1, 2), Fraction(0, 1)), (Fraction(0, 1), Fraction(1, 1), Fraction(1, 1)))
"""

from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

from geometry.errors import EnumerationTimeout, InvalidConfiguration, SolverFailed

if TYPE_CHECKING:
    from polytopes.polytope import Polytope

Backend = Literal["cdd", "lrs", "normaliz", "auto"]
#: The enumeration backends a :class:`~polytopes.polytope.Polytope` accepts.
BACKENDS: tuple[str, ...] = ("cdd", "lrs", "normaliz", "auto")
#: The lrs program; the environment variable ``TRIPOLY_LRS`` overrides it.
LRS_PROGRAM = "lrs"

__all__ = [
    "BACKENDS",
    "EnumerationTimeout",
    "LrsOutput",
    "choose_backend",
    "enumerate_h",
    "enumerate_v",
    "lrs_available",
    "lrs_text",
    "parse_lrs",
    "run_lrs",
    "with_backend",
]


@dataclass(frozen=True)
class LrsOutput:
    """One lrs answer: ``representation`` of the output ("V" for vertices, "H" for facets),
    its rows as written (d + 1 Fractions each), the 0-based ``linearity`` rows, and
    ``feasible`` (False for "No feasible solution")."""

    representation: Literal["H", "V"]
    rows: tuple[tuple[Fraction, ...], ...]
    linearity: frozenset[int]
    feasible: bool = True


# ------------------------------------------------------------------------- text formats
def _num(x: Any) -> str:
    f = Fraction(x)
    return str(f.numerator) if f.denominator == 1 else f"{f.numerator}/{f.denominator}"


def lrs_text(kind: Literal["H", "V"], rows: Sequence[Sequence[Any]], lin: Sequence[int] | set[int]) -> str:
    """lrs input text for ``rows`` (cdd convention) with the 0-based ``lin`` rows as linearities.

    Examples
    --------
    >>> print(lrs_text("H", [[1, -1, 0], [0, 1, 0]], {0}), end="")
    tripoly
    H-representation
    linearity 1 1
    begin
    2 3 rational
    1 -1 0
    0 1 0
    end
    """
    if not rows:
        raise InvalidConfiguration("lrs needs at least one row")
    width = len(rows[0])
    out = ["tripoly", f"{kind}-representation"]
    if lin:
        out.append(f"linearity {len(lin)} " + " ".join(str(i + 1) for i in sorted(lin)))
    out += ["begin", f"{len(rows)} {width} rational"]
    out += [" ".join(map(_num, r)) for r in rows]
    out.append("end")
    return "\n".join(out) + "\n"


def parse_lrs(text: str) -> LrsOutput:
    """Parse lrs output (the last ``begin ... end`` block) into exact rows.

    Raises
    ------
    SolverFailed
        When there is no complete block or an entry is not an exact number.
    """
    lines = text.splitlines()
    starts = [i for i, ln in enumerate(lines) if ln.strip() == "begin"]
    if not starts:
        raise SolverFailed("lrs output has no 'begin' line")
    k = starts[-1]
    rep: Literal["H", "V"] = "V"
    lin: list[int] = []
    for ln in reversed(lines[:k]):
        s = ln.strip()
        if s.startswith("linearity") and not lin:
            parts = s.split()[1:]
            lin = [int(t) - 1 for t in parts[1 : 1 + int(parts[0])]]
        if s in ("H-representation", "V-representation"):
            rep = "H" if s[0] == "H" else "V"
            break
    try:
        end = next(i for i in range(k + 1, len(lines)) if lines[i].strip() == "end")
    except StopIteration:
        raise SolverFailed("lrs output has no 'end' line (killed or truncated?)") from None
    body = [ln for ln in lines[k + 1 : end] if ln.strip() and not ln.lstrip().startswith("*")]
    head = lines[k + 1].split() if k + 1 < end else []
    if len(head) < 3 or head[2] not in ("rational", "integer"):
        raise SolverFailed(f"lrs output has no 'm n rational' line after 'begin': {head!r}")
    width = int(head[1])
    if body and body[0].split()[:1] == head[:1]:
        body = body[1:]
    rows = []
    try:
        for ln in body:
            row = tuple(Fraction(t) for t in ln.split())
            if len(row) != width:
                raise SolverFailed(f"lrs row {ln.strip()!r} has {len(row)} entries, expected {width}")
            rows.append(row)
    except (ValueError, ZeroDivisionError):
        raise SolverFailed(f"lrs output has a non-rational entry in {ln.strip()!r}") from None
    feasible = not any("No feasible solution" in ln for ln in lines[end:])
    return LrsOutput(rep, tuple(rows), frozenset(lin), feasible)


# --------------------------------------------------------------------------- running lrs
def _program(program: str | None) -> str:
    name = program or os.environ.get("TRIPOLY_LRS") or LRS_PROGRAM
    path = shutil.which(name)
    if path is None:
        raise SolverFailed(
            f"the lrs program {name!r} is not on PATH: install lrslib (Debian package lrslib, "
            "or `make deps`) or use backend='cdd'"
        )
    return path


def lrs_available(program: str | None = None) -> bool:
    """Whether the lrs program can be found."""
    try:
        _program(program)
    except SolverFailed:
        return False
    return True


def run_lrs(
    kind: Literal["H", "V"],
    rows: Sequence[Sequence[Any]],
    lin: Sequence[int] | set[int] = (),
    *,
    timeout: float | None = None,
    program: str | None = None,
) -> LrsOutput:
    """Run lrs on the rows (cdd convention) and return its parsed answer.

    Parameters
    ----------
    kind : "H" or "V"
        The input representation; the answer is the other one.
    rows, lin
        The rows ``[b, -a]`` (H) or ``[1, v]`` / ``[0, r]`` (V) and the 0-based linearity rows.
    timeout : float, optional
        Seconds before lrs is killed (:class:`EnumerationTimeout`).
    program : str, optional
        The lrs executable (default ``$TRIPOLY_LRS`` or ``lrs``).
    """
    exe = _program(program)
    with tempfile.TemporaryDirectory(prefix="tripoly-lrs-") as tmp:
        src, dst = Path(tmp) / "in.txt", Path(tmp) / "out.txt"
        src.write_text(lrs_text(kind, rows, lin))
        try:
            run = subprocess.run(
                [exe, str(src), str(dst)], capture_output=True, text=True, timeout=timeout, cwd=tmp
            )
        except subprocess.TimeoutExpired:
            raise EnumerationTimeout(f"lrs did not finish in {timeout:g} s", float(timeout or 0)) from None
        except OSError as exc:
            raise SolverFailed(f"could not run lrs ({exe}): {exc}") from None
        text = dst.read_text() if dst.exists() else ""
    if run.returncode != 0 or "begin" not in text:
        tail = " ".join((run.stderr or run.stdout or text).split())[-300:]
        raise SolverFailed(f"lrs failed (exit status {run.returncode}): {tail}")
    out = parse_lrs(text)
    expected = "V" if kind == "H" else "H"
    if out.representation != expected:
        raise SolverFailed(f"lrs answered a {out.representation}-representation to a {kind} input")
    return out


def _timeout(p: Polytope) -> float | None:
    t = p._cache.get("lrs_timeout")
    return None if t is None else float(t)


def enumerate_h(p: Polytope) -> tuple[list[tuple[Fraction, ...]], list[tuple[Fraction, ...]], list[Any]]:
    """Vertices, rays and lines of the H-polytope ``p`` by lrs (before canonicalization).

    Examples
    --------
    >>> from polytopes import Constraint, Polytope
    >>> P = Polytope.from_h("xy", [Constraint((-1, 0), 0), Constraint((0, -1), 0)])
    >>> enumerate_h(P)
    ([(Fraction(0, 1), Fraction(0, 1))], [(Fraction(1, 1), Fraction(0, 1)), (Fraction(0, 1), Fraction(1, 1))], [])
    """
    from polytopes.constraint import _primitive

    rows, lin = p.h_matrix_rows()
    out = run_lrs("H", rows, lin, timeout=_timeout(p))
    pts: list[tuple[Fraction, ...]] = []
    rays: list[tuple[Fraction, ...]] = []
    lines: list[Any] = []
    if not out.feasible:
        return pts, rays, lines
    for i, row in enumerate(out.rows):
        if i in out.linearity:
            lines.append(row[1:])
        elif row[0] == 0:
            rays.append(_primitive(row[1:]))
        else:
            pts.append(row[1:] if row[0] == 1 else tuple(x / row[0] for x in row[1:]))
    return pts, rays, lines


def enumerate_v(
    rows: Sequence[Sequence[Any]], lin: set[int], timeout: float | None = None
) -> tuple[Sequence[Sequence[Fraction]], set[int]]:
    """The facet rows ``[b, -a]`` (b - a.x >= 0) and the 0-based equation rows of the
    V-rows ``[1, v]`` / ``[0, r]`` (lines in ``lin``), by lrs."""
    out = run_lrs("V", rows, lin, timeout=timeout)
    return list(out.rows), set(out.linearity)


# ---------------------------------------------------------------------- backend choice
#: ``backend="auto"`` picks Normaliz (when installed) for H-polytopes with at least this
#: many rows ...
AUTO_NORMALIZ_MIN_ROWS = 36
#: ... and for V-polytopes with at least this many points (benchmarks/bench_engines.py).
AUTO_NORMALIZ_MIN_POINTS = 100
#: Otherwise lrs only for H-polytopes with at most this many coordinates ...
AUTO_MAX_COORDINATES = 16
#: ... and between these many rows ...
AUTO_MIN_ROWS = 30
#: ... and at most this many rows per coordinate (docs/performance.md, bench_lrs.py).
AUTO_MAX_ROWS_PER_COORDINATE = 5


def choose_backend(p: Polytope) -> Literal["cdd", "lrs", "normaliz"]:
    """The backend ``"auto"`` picks for ``p``: the measured rule of docs/performance.md.

    1. Normaliz, when installed, for an H-polytope with at least 36 rows or a V-polytope
       with at least 100 points.  In ``benchmarks/bench_engines.py`` it took 0.06-0.3x
       cdd's time on every H-system with a thousand vertices or more (P_rel of the
       heptagon 0.06x, P2 of the 3x3 grid 0.19x, the stable-set relaxation 0.09x, the
       cross-polytope 0.28x) and finished the heptagon with clique and odd-cycle cuts
       (20,366 vertices), where cdd and lrs did not in 150 s; below that size its process
       start (~0.1-0.2 s) makes it a tie or slower (P2 of pentagon-center, 35 rows: 1.9x).
    2. Otherwise lrs, when installed, for an H-polytope with m rows in R^n, ``n <= 16``
       and ``30 <= m <= 5 n`` (bench_lrs.py: lrs 0.5-0.7x cdd there, and far slower on
       highly degenerate systems).
    3. cdd otherwise.

    Examples
    --------
    >>> from polytopes import Polytope
    >>> choose_backend(Polytope.from_v("xy", [(0, 0), (1, 0), (0, 1)]))
    'cdd'
    """
    from polytopes.normaliz import normaliz_available

    if p.given == "V":
        n_points = len(p._points or ())
        return "normaliz" if n_points >= AUTO_NORMALIZ_MIN_POINTS and normaliz_available() else "cdd"
    m, n = len(p.constraints), p.ambient_dimension
    if m >= AUTO_NORMALIZ_MIN_ROWS and normaliz_available():
        return "normaliz"
    if not lrs_available():
        return "cdd"
    if n <= AUTO_MAX_COORDINATES and AUTO_MIN_ROWS <= m <= AUTO_MAX_ROWS_PER_COORDINATE * n:
        return "lrs"
    return "cdd"


def with_backend(
    p: Polytope, backend: str, timeout: float | None = None, threads: int | None = None
) -> Polytope:
    """A fresh copy of ``p`` (same data, empty cache) that enumerates with ``backend``.

    ``"auto"`` is resolved now by :func:`choose_backend`, so :attr:`Polytope.backend` always
    names the engine that runs.  ``timeout`` (seconds) limits each lrs or Normaliz run;
    ``threads`` (default 1) is the number of threads Normaliz may use
    (:mod:`polytopes.normaliz`; cdd and lrs are single-threaded).  Derived polytopes
    (:meth:`~Polytope.intersect`, :meth:`~Polytope.project`) use cdd again.
    """
    if backend not in BACKENDS:
        raise InvalidConfiguration(
            f"unknown enumeration backend {backend!r}; choose from {', '.join(BACKENDS)}"
        )
    given = {"constraints": p._h} if p._h is not None else {"points": p._points, "rays": p._rays}
    q = type(p)(p.labels, **given, lines=p._lines, origin=p.origin)  # type: ignore[arg-type]
    chosen = choose_backend(p) if backend == "auto" else backend
    if chosen == "lrs":
        _program(None)  # fail now, clearly, when lrs is missing
    if chosen == "normaliz":
        from polytopes.normaliz import _program as _nmz_program

        _nmz_program(None)
    if threads is not None:
        if isinstance(threads, bool) or not isinstance(threads, int) or threads < 1:
            raise InvalidConfiguration(f"threads must be a positive integer, got {threads!r}")
        q._cache["threads"] = threads
    q._cache["backend"] = chosen
    if p._cache.get("trusted"):  # the caller's irredundancy claim travels with the data
        q._cache.update({k: p._cache[k] for k in ("trusted", "facets", "vrep") if k in p._cache})
    if timeout is not None:
        q._cache["lrs_timeout"] = timeout
    return q
