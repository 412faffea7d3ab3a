"""Fast exact readers of planar integer point files for the at-scale MWT solver.

:mod:`tripoly.io` reads every coordinate as a :class:`fractions.Fraction`, which is exact
but costs about 26 s and gigabytes at 10^6 points.  The readers here take the common case
-- integer coordinates -- straight into an ``(n, 2)`` ``int64`` array, without Python
numbers per coordinate, and stay exact:

* ``.npy``: an integer array, or a float array whose entries are all integers below
  ``2^53`` in absolute value (exactly representable, so nothing is rounded);
* JSON ``{"name": ..., "points": [[x, y], ...]}`` or a bare list, and text files (one
  ``x y`` or ``x, y`` per line, ``#`` comment lines), when every coordinate is a plain
  integer literal of at most 18 digits.  This is checked on the text itself (a regular
  expression over the whole points array) before numpy parses it, so no float, string,
  ``p/q`` or oversized integer can slip through.

Anything else (rationals, decimals, floats, names, TOPCOM files) returns ``None`` from
:func:`read_integer_points`, and the caller uses the exact general reader, which handles
rationals exactly (or refuses them with its own message).

Examples
--------
>>> import os, tempfile
>>> d = tempfile.mkdtemp()
>>> with open(os.path.join(d, "p.json"), "w") as fh:
...     _ = fh.write('{"name": "sq", "points": [[0, 0], [4, 0], [4, -3], [0, 3]]}')
>>> P, name = read_integer_points(os.path.join(d, "p.json"))
>>> P.tolist(), P.dtype.name, name
([[0, 0], [4, 0], [4, -3], [0, 3]], 'int64', 'sq')
>>> with open(os.path.join(d, "q.json"), "w") as fh:
...     _ = fh.write('{"points": [[0, 0], ["1/2", 0], [0, 1]]}')
>>> read_integer_points(os.path.join(d, "q.json")) is None  # a rational: the exact reader
True
"""

from __future__ import annotations

import json
import os
import re

import numpy as np

from geometry.errors import InvalidConfiguration

__all__ = ["read_integer_points", "write_triangles"]

_DIGITS = "0123456789"
_STRUCTURE = str.maketrans("", "", _DIGITS + "- \t\r\n")
_TRANS = str.maketrans("[],", "   ")
_NAME_COMMENT = re.compile(r"^\s*#\s*name\s*:\s*(.*?)\s*$", re.IGNORECASE | re.MULTILINE)


def _integers(text: str, count: int) -> np.ndarray | None:
    """The ``count`` integers of ``text`` (only integer literals, at most 18 digits, and the
    separators ``[ ] , whitespace``; the caller checked the character set), or ``None``."""
    try:
        b = np.frombuffer(text.encode("ascii"), dtype=np.uint8)
    except UnicodeEncodeError:
        return None
    digit = (b >= 48) & (b <= 57)
    minus = b == 45
    # a sign is followed by a digit and not preceded by one
    if minus[-1:].any() or (minus[:-1] & ~digit[1:]).any() or (digit[:-1] & minus[1:]).any():
        return None
    # digit runs of at most 18 (int64 holds them exactly)
    pad = np.zeros(b.size + 2, dtype=bool)
    pad[1:-1] = digit
    starts = np.flatnonzero(pad[1:] & ~pad[:-1])
    ends = np.flatnonzero(~pad[1:] & pad[:-1])
    if (ends - starts).max(initial=0) > 18:
        return None
    a = np.fromstring(text.translate(_TRANS), dtype=np.int64, sep=" ")  # validated: exact
    return a if a.size == count else None


def _pairs(body: str) -> np.ndarray | None:
    """``[[x, y], ...]`` of integer literals as an ``(n, 2)`` array, else ``None``."""
    shape = body.translate(_STRUCTURE)
    n = shape.count("[") - 1
    if n < 1 or shape != "[" + "[,],".join([""] * n) + "[,]]":
        return None
    a = _integers(body, 2 * n)
    return None if a is None else a.reshape(n, 2)


def _check(P: np.ndarray, source: str) -> np.ndarray:
    if P.ndim != 2 or P.shape[1] != 2:
        raise InvalidConfiguration(
            f"{source}: expected an (n, 2) array of planar points, got shape {P.shape}"
        )
    if P.shape[0] < 3:
        raise InvalidConfiguration(f"{source}: at least 3 points are needed, got {P.shape[0]}")
    return P


def _read_npy(path: str) -> np.ndarray | None:
    try:
        A = np.load(path, allow_pickle=False)
    except (ValueError, OSError) as e:
        raise InvalidConfiguration(f"{path}: not a readable .npy array ({e})") from None
    if A.dtype.kind in "iu":
        if A.dtype.kind == "u" and A.size and int(A.max()) >= 2**63:
            return None
        return _check(A.astype(np.int64, copy=False), path)
    if A.dtype.kind == "f":
        if not np.isfinite(A).all():
            raise InvalidConfiguration(f"{path}: non-finite coordinates")
        if (np.floor(A) != A).any() or (np.abs(A) >= 2.0**53).any():
            return None  # non-integral floats: the exact reader takes their binary values
        return _check(A.astype(np.int64), path)
    raise InvalidConfiguration(f"{path}: .npy array of dtype {A.dtype} is not a point array")


def _closing(text: str, lb: int) -> int:
    """Index of the ``]`` closing the points array ``[[..], ..]`` opened at ``lb``: the
    first ``]]`` after it (the inner rows hold no brackets), or -1."""
    if lb < 0:
        return -1
    k = text.find("]]", lb)
    if k < 0:
        return -1
    return k + 1


def _read_json(text: str, path: str) -> tuple[np.ndarray, str] | None:
    start = text.find('"points"')
    if start >= 0:
        lb = text.find("[", start)
        rb = _closing(text, lb)
        if lb < 0 or rb < 0:
            return None
        rest = text[:lb] + "null" + text[rb + 1 :]
        try:
            meta = json.loads(rest)
        except json.JSONDecodeError:
            return None
        if not isinstance(meta, dict) or "points" not in meta or meta["points"] is not None:
            return None
        name = meta.get("name") or ""
        if not isinstance(name, str):
            return None
        body = text[lb : rb + 1]
    else:
        body, name = text.strip(), ""
    P = _pairs(body)
    return None if P is None else (_check(P, path), name)


def _read_text(text: str, path: str) -> tuple[np.ndarray, str] | None:
    name = ""
    if "#" in text:
        nm = _NAME_COMMENT.search(text)
        name = nm.group(1) if nm else ""
        lines = [ln for ln in text.splitlines() if not ln.lstrip().startswith("#")]
        text = "\n".join(lines) + "\n"
        if "#" in text:
            return None  # a comment after a coordinate: the general reader
    lines = [ln for ln in text.splitlines() if ln.strip()]
    if not lines:
        return None
    body = "\n".join(lines)
    if body.translate(_STRUCTURE).translate(str.maketrans("", "", ",")):
        return None  # brackets or other characters
    a = _integers(body.replace(",", " "), 2 * len(lines))
    if a is None:
        return None
    # two numbers per line: the count matches, and no line holds three (or one)
    per_line = np.fromiter(
        (len(ln.replace(",", " ").split()) for ln in lines), dtype=np.int64, count=len(lines)
    )
    if (per_line != 2).any():
        return None
    return _check(a.reshape(-1, 2), path), name


def read_integer_points(path: str | os.PathLike[str]) -> tuple[np.ndarray, str] | None:
    """``(P, name)`` with ``P`` an ``(n, 2)`` ``int64`` array, or ``None`` when the file is
    not a plain integer point file (the caller then uses the exact general reader).

    Raises
    ------
    InvalidConfiguration
        For a ``.npy`` file that is not a planar point array.
    """
    p = os.fspath(path)
    ext = os.path.splitext(p)[1].lower()
    if ext == ".npy":
        P = _read_npy(p)
        return None if P is None else (P, os.path.basename(p))
    if ext not in (".json", ".txt", ".dat", ".pts"):
        return None
    try:
        with open(p, encoding="utf-8") as fh:
            text = fh.read()
    except (OSError, UnicodeDecodeError):
        return None  # the general reader reports it
    head = text.lstrip()[:1]
    if ext == ".json" or head == "{":
        return _read_json(text, p)
    if head == "[":
        return None  # TOPCOM
    return _read_text(text, p)


def write_triangles(fh, tri: np.ndarray, chunk: int = 1 << 16, sep: str = ", ") -> None:  # type: ignore[no-untyped-def]
    """Write the rows of ``tri`` as ``[i, j, k]`` separated by ``sep``, in chunks (the
    triangulation of 10^6 points is never held as Python lists).

    >>> import io; f = io.StringIO(); write_triangles(f, np.array([[0, 1, 2], [1, 2, 3]])); f.getvalue()
    '[0, 1, 2], [1, 2, 3]'
    """
    t = np.asarray(tri).reshape(-1, 3)
    for s in range(0, t.shape[0], chunk):
        block = t[s : s + chunk]
        parts = [f"[{a}, {b}, {c}]" for a, b, c in block.tolist()]
        if s:
            fh.write(sep)
        fh.write(sep.join(parts))
