"""Reading and writing point configurations: JSON, plain text and TOPCOM's homogeneous format.

Three file formats are understood, each read exactly (no float ever enters a coordinate):

``json``
    ``{"name": "pentagon-center", "points": [[0, 0], ["1/2", "0.25"], ...]}``.  Coordinates
    are JSON integers or strings (``"p/q"``, integer or exact decimal strings).  JSON
    floats such as ``0.5`` are refused, because the JSON reader has already rounded them to
    binary; with ``allow_floats=True`` (CLI ``--floats``) they are converted to the exact
    value of that binary float by :meth:`PointConfiguration.from_floats`.  A bare top-level
    list ``[[x, y], ...]`` in a ``.json`` file is read as the list of points.
``text``
    One point per line, coordinates separated by whitespace and/or commas; ``#`` starts a
    comment, blank lines are ignored, and a comment line ``# name: NAME`` names the
    configuration.  Coordinates are integers, ``p/q`` or exact decimals.
``topcom``
    TOPCOM's homogeneous point matrix ``[[x, y, 1], [x, y, 1], ...]`` (integers or ``p/q``).
    The last coordinate of each row is the homogenizing one: a row ending in ``h > 0`` is
    dehomogenized exactly to ``(x/h, y/h)``; ``h = 0`` (a point at infinity) and ``h < 0``
    (for TOPCOM a vector on the other side: the triangulations would differ) are refused.
    Whatever follows the matrix in a TOPCOM file (a symmetry list ``[[...]]`` or a seed
    triangulation ``{...}``) is ignored.

The format is taken from the file extension (``.json``; ``.topcom``; ``.txt``, ``.dat``,
``.pts`` for text) and from the content: text whose first significant character is ``{`` is
JSON and ``[`` is TOPCOM (TOPCOM's own example files use ``.dat``).  ``-`` reads standard
input.  :func:`load_configuration` also accepts a *name spec* such as ``pentagon-center``,
``convex:7`` or ``grid:3x3`` for the built-in configurations of :mod:`geometry.named`.

Every problem raises :class:`~geometry.errors.InvalidConfiguration` with a one-line message
that names the source, the line (text and TOPCOM files) and the offending point.

Examples
--------
>>> A = parse_configuration("# name: triangle\\n0 0\\n1, 0\\n0 1/2\\n")
>>> A.name, A.points[2]
('triangle', (Fraction(0, 1), Fraction(1, 2)))
>>> print(format_configuration(A, "topcom"), end="")
[[0,0,1],[1,0,1],[0,1/2,1]]
>>> parse_configuration(format_configuration(A, "json")) == A
True
>>> parse_configuration("0 0\\n1 x\\n", source="pts.txt")
Traceback (most recent call last):
...
geometry.errors.InvalidConfiguration: pts.txt, line 2: point 1, coordinate 1: 'x' is not a number
"""

from __future__ import annotations

import json
import math
import os
import re
import sys
from collections.abc import Sequence
from fractions import Fraction
from pathlib import Path
from typing import IO, Any, Literal

from geometry.configuration import MAX_COORDINATE_DIGITS, PointConfiguration, format_fraction, to_fraction
from geometry.errors import InvalidConfiguration

Format = Literal["json", "text", "topcom"]

FORMATS: tuple[Format, ...] = ("json", "text", "topcom")
"""The format names accepted by ``fmt`` arguments and the CLI."""

EXTENSIONS: dict[str, Format] = {
    ".json": "json",
    ".txt": "text",
    ".dat": "text",
    ".pts": "text",
    ".topcom": "topcom",
}
"""File extension -> format (content sniffing may override the text extensions)."""

_NAME_SPEC = re.compile(r"^[A-Za-z][A-Za-z0-9_+-]*(:[A-Za-z0-9_.,:=+/-]*)?$")


# ---------------------------------------------------------------------------- helpers
def _one_line(message: str) -> str:
    return " ".join(message.split("\n"))


def _fail(source: str, message: str, line: int | None = None) -> InvalidConfiguration:
    where = source if line is None else f"{source}, line {line}"
    return InvalidConfiguration(_one_line(f"{where}: {message}"))


def _fmt_point(p: Sequence[Fraction]) -> str:
    return "(" + ", ".join(format_fraction(x) for x in p) + ")"


def _build(
    rows: Sequence[Sequence[Any]],
    lines: Sequence[int | None],
    name: str,
    source: str,
    min_points: int,
) -> PointConfiguration:
    """Convert raw coordinate rows to a configuration, reporting lines in every message."""
    if not rows:
        raise _fail(source, "no points (empty input)")
    conv: list[tuple[Fraction, ...]] = []
    seen: dict[tuple[Fraction, ...], int] = {}
    d = len(rows[0])
    for i, (row, ln) in enumerate(zip(rows, lines, strict=True)):
        if len(row) == 0:
            raise _fail(source, f"point {i} has no coordinates", ln)
        if len(row) != d:
            first = "" if lines[0] is None else f" (line {lines[0]})"
            raise _fail(
                source,
                f"ragged rows: point {i} has {len(row)} coordinates, point 0{first} has {d}",
                ln,
            )
        try:
            p = tuple(to_fraction(x, f"point {i}, coordinate {j}") for j, x in enumerate(row))
        except InvalidConfiguration as e:
            raise _fail(source, str(e), ln) from None
        if p in seen:
            k = seen[p]
            other = "" if lines[k] is None else f" (line {lines[k]})"
            raise _fail(source, f"duplicate point {_fmt_point(p)}: point {i} equals point {k}{other}", ln)
        seen[p] = i
        conv.append(p)
    if len(conv) < min_points:
        raise _fail(source, f"too few points: {len(conv)} given, at least {min_points} needed")
    return PointConfiguration(conv, name=name)


# ---------------------------------------------------------------------------- detection
def _first_significant_char(text: str) -> str:
    for line in text.splitlines():
        s = line.split("#", 1)[0].strip()
        if s:
            return s[0]
    return ""


def detect_format(text: str, path: str | os.PathLike[str] | None = None) -> Format:
    """The format of ``text``, from the extension of ``path`` and from the content.

    ``.json`` and ``.topcom`` decide by themselves; otherwise a leading ``{`` means JSON, a
    leading ``[`` means TOPCOM and anything else plain text.

    Examples
    --------
    >>> detect_format('{"points": []}'), detect_format("[[0,0,1]]"), detect_format("0 0")
    ('json', 'topcom', 'text')
    >>> detect_format("[[0, 0], [1, 0]]", "points.json")
    'json'
    """
    ext = Path(path).suffix.lower() if path is not None else ""
    by_ext = EXTENSIONS.get(ext)
    if by_ext in ("json", "topcom"):
        return by_ext
    c = _first_significant_char(text)
    if c == "{":
        return "json"
    if c == "[":
        return "topcom"
    return "text"


# ---------------------------------------------------------------------------- JSON
class _JSONFloat(str):
    """A JSON float literal kept as its text, so it can be refused or converted exactly."""


class _JSONConstant(str):
    """``NaN``, ``Infinity`` or ``-Infinity`` in (non-standard) JSON."""


def _json_int(s: str) -> int:
    """A JSON integer literal, refused beyond :data:`MAX_COORDINATE_DIGITS` digits (before
    Python's own limit turns it into a bare ValueError)."""
    if len(s.lstrip("-")) > MAX_COORDINATE_DIGITS:
        raise InvalidConfiguration(
            f"an integer with {len(s.lstrip('-'))} digits refused (at most {MAX_COORDINATE_DIGITS})"
        )
    return int(s)


def _parse_json(
    text: str, name: str | None, source: str, allow_floats: bool, min_points: int
) -> PointConfiguration:
    try:
        data = json.loads(text, parse_float=_JSONFloat, parse_constant=_JSONConstant, parse_int=_json_int)
    except json.JSONDecodeError as e:
        raise _fail(source, f"malformed JSON: {e.msg} at line {e.lineno}, column {e.colno}") from None
    except RecursionError:
        raise _fail(source, "malformed JSON: nested too deeply") from None
    except InvalidConfiguration as e:
        raise _fail(source, str(e)) from None
    if isinstance(data, list):
        points, file_name = data, None
    elif isinstance(data, dict):
        if "points" not in data:
            keys = ", ".join(repr(k) for k in data) or "none"
            raise _fail(
                source,
                f'missing "points": expected {{"name": ..., "points": [[x, y], ...]}}, found keys {keys}',
            )
        points, file_name = data["points"], data.get("name")
        if file_name is not None and not isinstance(file_name, str):
            raise _fail(source, f'"name" must be a string, got {file_name!r}')
    else:
        raise _fail(
            source,
            f'expected a JSON object {{"points": [...]}}, got {type(data).__name__} {data!r}',
        )
    if not isinstance(points, list):
        raise _fail(source, f'"points" must be a list of coordinate rows, got {points!r}')
    rows: list[list[Any]] = []
    has_float = False
    for i, row in enumerate(points):
        if not isinstance(row, list):
            raise _fail(source, f"point {i}: {row!r} is not a list of coordinates")
        for j, x in enumerate(row):
            if isinstance(x, _JSONConstant):
                raise _fail(source, f"point {i}, coordinate {j}: {x!s} is not a finite number")
            if isinstance(x, _JSONFloat):
                if not allow_floats:
                    raise _fail(
                        source,
                        f"point {i}, coordinate {j}: JSON float {x!s} refused (floats are "
                        f'inexact); write it as a string such as "{x!s}" or "p/q", or pass '
                        "--floats (allow_floats=True) to take the exact binary value",
                    )
                has_float = True
        rows.append(list(row))
    final_name = name if name is not None else (file_name or "")
    if has_float:
        # check shape and non-float entries first, with the usual messages
        _check_shape(rows, source)
        float_rows: list[list[Any]] = []
        for i, row in enumerate(rows):
            out = []
            for j, x in enumerate(row):
                if isinstance(x, _JSONFloat):
                    v = float(x)
                    if not math.isfinite(v):  # e.g. 1e400 overflows to inf
                        raise _fail(source, f"point {i}, coordinate {j}: {x!s} is not a finite double")
                    out.append(Fraction(v))
                else:
                    try:
                        out.append(to_fraction(x, f"point {i}, coordinate {j}"))
                    except InvalidConfiguration as e:
                        raise _fail(source, str(e)) from None
            float_rows.append(out)
        rows = float_rows
    return _build(rows, [None] * len(rows), final_name, source, min_points)


def _check_shape(rows: Sequence[Sequence[Any]], source: str) -> None:
    if not rows:
        raise _fail(source, "no points (empty input)")
    d = len(rows[0])
    for i, row in enumerate(rows):
        if len(row) != d:
            raise _fail(source, f"ragged rows: point {i} has {len(row)} coordinates, point 0 has {d}")


# ---------------------------------------------------------------------------- text
_SPLIT = re.compile(r"\s*,\s*|\s+")
_NAME_COMMENT = re.compile(r"^\s*#\s*name\s*:\s*(.*?)\s*$", re.IGNORECASE)


def _parse_text(text: str, name: str | None, source: str, min_points: int) -> PointConfiguration:
    rows: list[list[str]] = []
    lines: list[int | None] = []
    file_name = ""
    for ln, raw in enumerate(text.splitlines(), start=1):
        m = _NAME_COMMENT.match(raw)
        if m and not rows and not file_name:
            file_name = m.group(1)
            continue
        s = raw.split("#", 1)[0].strip()
        if not s:
            continue
        tokens = _SPLIT.split(s)
        if "" in tokens:
            raise _fail(source, f"point {len(rows)}: empty coordinate (stray comma) in {s!r}", ln)
        rows.append(tokens)
        lines.append(ln)
    if not rows:
        what = "empty file" if not text.strip() else "only comments and blank lines"
        raise _fail(source, f"no points ({what})")
    return _build(rows, lines, name if name is not None else file_name, source, min_points)


# ---------------------------------------------------------------------------- TOPCOM
_TOKEN = re.compile(r"\s*(?:([\[\],{}])|([^\s,\[\]{}]+))")


def _topcom_tokens(text: str) -> list[tuple[str, int]]:
    """Tokens ``[``, ``]``, ``,`` and atoms, each with its line number (1-based)."""
    out: list[tuple[str, int]] = []
    pos, line = 0, 1
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if m is None:  # only trailing whitespace is left
            break
        line += text.count("\n", pos, m.start(1) if m.group(1) else m.start(2))
        tok = m.group(1) or m.group(2)
        out.append((tok, line))
        line += tok.count("\n")
        pos = m.end()
    return out


def _parse_topcom(text: str, name: str | None, source: str, min_points: int) -> PointConfiguration:
    toks = _topcom_tokens(text)
    if not toks:
        raise _fail(source, "no points (empty file)")
    k = 0

    def expect(tok: str, what: str) -> int:
        nonlocal k
        if k >= len(toks):
            raise _fail(source, f"TOPCOM format: unexpected end of input, expected {what}")
        t, ln = toks[k]
        if t != tok:
            raise _fail(source, f"TOPCOM format: expected {what}, found {t!r}", ln)
        k += 1
        return ln

    expect("[", "'[' opening the point matrix")
    rows: list[list[str]] = []
    lines: list[int | None] = []
    if k < len(toks) and toks[k][0] == "]":
        raise _fail(source, "no points (empty TOPCOM matrix)", toks[k][1])
    while True:
        ln = expect("[", f"'[' opening row {len(rows)}")
        row: list[str] = []
        while True:
            if k >= len(toks):
                raise _fail(source, f"TOPCOM format: row {len(rows)} is not closed by ']'", ln)
            t, tl = toks[k]
            if t in "[]{},":
                raise _fail(source, f"TOPCOM format: expected a number in row {len(rows)}, found {t!r}", tl)
            row.append(t)
            k += 1
            if k < len(toks) and toks[k][0] == ",":
                k += 1
                continue
            expect("]", f"',' or ']' in row {len(rows)}")
            break
        rows.append(row)
        lines.append(ln)
        if k < len(toks) and toks[k][0] == ",":
            k += 1
            continue
        expect("]", "',' or ']' closing the point matrix")
        break
    if k < len(toks) and toks[k][0] not in ("[", "{"):
        raise _fail(
            source,
            f"TOPCOM format: unexpected {toks[k][0]!r} after the point matrix (only a symmetry "
            "list [...] or a triangulation {...} may follow)",
            toks[k][1],
        )
    # dehomogenize: the last entry of each row is the homogenizing coordinate
    points: list[list[Fraction]] = []
    for i, (row, rl) in enumerate(zip(rows, lines, strict=True)):
        if len(row) != len(rows[0]):
            raise _fail(
                source,
                f"ragged rows: point {i} has {len(row)} entries, point 0 (line {lines[0]}) has "
                f"{len(rows[0])}",
                rl,
            )
        if len(row) < 2:
            raise _fail(
                source,
                f"TOPCOM format: point {i} has {len(row)} entry; rows are homogeneous "
                "[x_1, ..., x_d, 1] with d >= 1",
                rl,
            )
        try:
            vals = [to_fraction(x, f"point {i}, coordinate {j}") for j, x in enumerate(row)]
        except InvalidConfiguration as e:
            raise _fail(source, str(e), rl) from None
        h = vals[-1]
        if h == 0:
            raise _fail(
                source,
                f"TOPCOM format: point {i} [{', '.join(row)}] has homogenizing (last) "
                "coordinate 0, a point at infinity; rows must be [x_1, ..., x_d, 1]",
                rl,
            )
        if h < 0:
            raise _fail(
                source,
                f"TOPCOM format: point {i} [{', '.join(row)}] has a negative homogenizing (last) "
                "coordinate: TOPCOM reads that row as a vector on the other side, not as the "
                "point x/h; write [x_1/h, ..., x_d/h, 1] (or negate the row) if the point is meant",
                rl,
            )
        points.append([x / h for x in vals[:-1]])
    return _build(points, lines, name if name is not None else "", source, min_points)


# ---------------------------------------------------------------------------- public API
def parse_configuration(
    text: str,
    fmt: Format | None = None,
    *,
    name: str | None = None,
    allow_floats: bool = False,
    source: str = "<string>",
    min_points: int = 1,
) -> PointConfiguration:
    """Parse a configuration from a string.

    Parameters
    ----------
    text : str
        The content of a JSON, text or TOPCOM file.
    fmt : {"json", "text", "topcom"}, optional
        The format; detected with :func:`detect_format` when omitted.
    name : str, optional
        Overrides the name stored in the content.
    allow_floats : bool
        Accept JSON floats, converted to their exact binary value.
    source : str
        Names the input in error messages.
    min_points : int
        Refuse configurations with fewer points.

    Raises
    ------
    InvalidConfiguration
        With a one-line message naming the source, line and point at fault.
    """
    if fmt is None:
        fmt = detect_format(text, source if source not in ("<string>", "<stdin>") else None)
    if fmt == "json":
        return _parse_json(text, name, source, allow_floats, min_points)
    if fmt == "text":
        return _parse_text(text, name, source, min_points)
    if fmt == "topcom":
        return _parse_topcom(text, name, source, min_points)
    raise InvalidConfiguration(f"unknown format {fmt!r}; use one of {', '.join(FORMATS)}")


def _read_text(path: str) -> str:
    try:
        with open(path, encoding="utf-8-sig") as f:  # tolerate a byte-order mark
            return f.read()
    except FileNotFoundError:
        raise InvalidConfiguration(f"{path}: no such file") from None
    except IsADirectoryError:
        raise InvalidConfiguration(f"{path}: cannot read, it is a directory") from None
    except PermissionError:
        raise InvalidConfiguration(f"{path}: cannot read, permission denied") from None
    except UnicodeDecodeError as e:
        raise InvalidConfiguration(
            f"{path}: cannot read, not a UTF-8 text file (byte {e.object[e.start]:#04x} at offset {e.start})"
        ) from None
    except OSError as e:
        raise InvalidConfiguration(f"{path}: cannot read: {e.strerror or e}") from None


def read_configuration(
    path: str | os.PathLike[str],
    fmt: Format | None = None,
    *,
    name: str | None = None,
    allow_floats: bool = False,
    min_points: int = 1,
    stdin: IO[str] | None = None,
) -> PointConfiguration:
    """Read a configuration from a file, or from standard input when ``path`` is ``"-"``.

    Without a stored name the configuration is named after the file (its stem).  See
    :func:`parse_configuration` for the parameters.
    """
    p = os.fspath(path)
    if p == "-":
        stream = stdin if stdin is not None else sys.stdin
        try:
            text = stream.read()
        except UnicodeDecodeError:
            raise InvalidConfiguration("<stdin>: cannot read, not UTF-8 text") from None
        A = parse_configuration(
            text,
            fmt,
            name=name,
            allow_floats=allow_floats,
            source="<stdin>",
            min_points=min_points,
        )
        return A
    text = _read_text(p)
    A = parse_configuration(text, fmt, name=name, allow_floats=allow_floats, source=p, min_points=min_points)
    if not A.name:
        A = A.with_name(Path(p).stem)
    return A


def looks_like_name(spec: str) -> bool:
    """Whether ``spec`` has the shape of a name spec (``pentagon-center``, ``grid:3x3``).

    Examples
    --------
    >>> looks_like_name("convex:7"), looks_like_name("grid:3x3"), looks_like_name("a.json")
    (True, True, False)
    """
    return bool(_NAME_SPEC.match(spec)) and Path(spec).suffix.lower() not in EXTENSIONS


def load_configuration(
    spec: str | os.PathLike[str],
    fmt: Format | None = None,
    *,
    allow_floats: bool = False,
    min_points: int = 1,
    stdin: IO[str] | None = None,
) -> PointConfiguration:
    """A configuration from a file, ``"-"`` (stdin) or a name spec of :mod:`geometry.named`.

    An existing file always wins; an argument that is not a file but looks like a name
    (:func:`looks_like_name`) is passed to ``geometry.named.by_name``.

    Raises
    ------
    InvalidConfiguration
        If the file is missing or bad, or the name is unknown.
    """
    s = os.fspath(spec)
    if s == "-" or os.path.exists(s) or not looks_like_name(s):
        return read_configuration(s, fmt, allow_floats=allow_floats, min_points=min_points, stdin=stdin)
    try:
        from geometry.named import by_name
    except ImportError:
        raise InvalidConfiguration(
            f"{s}: no such file (and named configurations are not available)"
        ) from None
    try:
        A = by_name(s)
    except (KeyError, ValueError) as e:  # InvalidConfiguration is a ValueError
        msg = e.args[0] if e.args else e
        raise InvalidConfiguration(
            _one_line(f"{s}: no such file, and not a valid configuration name: {msg}")
        ) from None
    if A.n < min_points:
        raise InvalidConfiguration(f"{s}: too few points: {A.n} given, at least {min_points} needed")
    return A


def format_configuration(A: PointConfiguration, fmt: Format = "json") -> str:
    """The configuration as the content of a file of format ``fmt`` (ends with a newline).

    Coordinates are written exactly: ``"p/q"`` strings in JSON, ``p/q`` in text and TOPCOM
    (TOPCOM reads rationals).  Reading the result back gives an equal configuration (and
    the same name, except in TOPCOM, which has no place for one).
    """
    if fmt == "json":
        rows = ",\n".join("    " + json.dumps(r) for r in A.to_strings())
        return f'{{\n  "name": {json.dumps(A.name)},\n  "points": [\n{rows}\n  ]\n}}\n'
    if fmt == "text":
        head = [f"# name: {A.name}"] if A.name else []
        head.append(f"# {A.n} points in R^{A.d}, one per line")
        body = [" ".join(format_fraction(x) for x in p) for p in A.points]
        return "\n".join(head + body) + "\n"
    if fmt == "topcom":
        hom = ("[" + ",".join([*(format_fraction(x) for x in p), "1"]) + "]" for p in A.points)
        return "[" + ",".join(hom) + "]\n"
    raise InvalidConfiguration(f"unknown format {fmt!r}; use one of {', '.join(FORMATS)}")


def write_configuration(
    A: PointConfiguration,
    path: str | os.PathLike[str],
    fmt: Format | None = None,
    *,
    stdout: IO[str] | None = None,
) -> None:
    """Write ``A`` to ``path`` (``"-"``: standard output); ``fmt`` defaults from the extension."""
    p = os.fspath(path)
    if fmt is None:
        fmt = EXTENSIONS.get(Path(p).suffix.lower(), "json") if p != "-" else "json"
    text = format_configuration(A, fmt)
    if p == "-":
        (stdout if stdout is not None else sys.stdout).write(text)
        return
    try:
        with open(p, "w", encoding="utf-8") as f:
            f.write(text)
    except OSError as e:
        raise InvalidConfiguration(f"{p}: cannot write: {e.strerror or e}") from None
