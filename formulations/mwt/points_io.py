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
_NAME_COMMENT = re.compile(r"^\s*#\s*name\s*:\s*(.*?)\s*$", re.IGNORECASE | re.MULTILINE)
_NOT_STRUCTURE = (_DIGITS + "- \t\r\n").encode("ascii")
_BTRANS = bytes.maketrans(b"[],", b"   ")
_POW10 = 10 ** np.arange(1, 19, dtype=np.int64)  # 10, ..., 10^18


def _integers(raw: bytes, count: int) -> np.ndarray | None:
    """The ``count`` integers of the ASCII text ``raw`` (integer literals and the separators
    ``[ ] , whitespace``: the caller checked the character set), or ``None`` when a literal has more than 18 digits (int64 holds 18
    exactly) or a sign stands alone.

    Exactness: every literal is ``-?[0-9]+`` (the sign checks below), so numpy parses each
    one into one number.  A literal of ``L <= 18`` digits is parsed exactly, and then its
    value has at most ``L`` digits; a longer one gives some value, of at most 18 digits
    when every value is below ``10^18`` in absolute value (checked).  So the digits of the
    values add up to the digits of the text exactly when no literal has more than 18 (or a
    leading zero); only otherwise are the digit runs measured one by one.
    """
    b = np.frombuffer(raw, dtype=np.uint8)
    digit = (b - np.uint8(48)) < 10
    signs = np.flatnonzero(b == ord("-"))
    if signs.size:  # a sign is followed by a digit and not preceded by one
        if signs[-1] + 1 >= b.size or not digit[signs + 1].all():
            return None
        if signs[0] == 0:
            signs = signs[1:]
        if digit[signs - 1].any():
            return None
    a = np.fromstring(raw.translate(_BTRANS), dtype=np.int64, sep=" ")  # validated: exact
    if a.size != count or not ((a > -(10**18)) & (a < 10**18)).all():
        return None
    if int(np.count_nonzero(digit)) != int(np.searchsorted(_POW10, np.abs(a), side="right").sum()) + a.size:
        # some literal has more digits than its value: leading zeros, or more than 18 digits
        pad = np.zeros(b.size + 2, dtype=bool)
        pad[1:-1] = digit
        starts = np.flatnonzero(pad[1:] & ~pad[:-1])
        ends = np.flatnonzero(~pad[1:] & pad[:-1])
        if (ends - starts).max(initial=0) > 18:
            return None
    return a


def _pairs(body: str) -> np.ndarray | None:
    """``[[x, y], ...]`` of integer literals as an ``(n, 2)`` array, else ``None``."""
    try:
        raw = body.encode("ascii")
    except UnicodeEncodeError:
        return None
    shape = raw.translate(None, _NOT_STRUCTURE)  # what is not a digit, sign or whitespace
    n = (len(shape) - 1) // 4
    if n < 1 or shape != b"[" + b"[,]," * (n - 1) + b"[,]]":
        return None
    a = _integers(raw, 2 * n)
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
    raw = body.replace(",", " ").encode("ascii")  # the checks above: ASCII only
    a = _integers(raw, 2 * len(lines))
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


def _digits(v: np.ndarray) -> np.ndarray:
    """For integers ``0 <= v < 10^8``: the ASCII digits of each, right-aligned in the 8
    bytes of a ``uint64`` (memory order), the unused leading bytes zero."""
    v = np.asarray(v, dtype=np.int64).ravel()
    out = np.zeros((v.size, 8), dtype=np.uint8)
    x = v.copy()
    for j in range(7, -1, -1):
        d = (x % 10).astype(np.uint8) + 48
        out[:, j] = d if j == 7 else np.where(v >= 10 ** (7 - j), d, 0)
        x //= 10
    return out.view(np.uint64).ravel()


def _digit_table(top: int) -> np.ndarray:
    """``_digits(arange(top + 1))``, built in blocks (each index is formatted once, however
    often it occurs; the temporaries stay small)."""
    tab = np.empty(top + 1, dtype=np.uint64)
    block = 1 << 20
    for s in range(0, top + 1, block):
        tab[s : s + block] = _digits(np.arange(s, min(s + block, top + 1)))
    return tab


def _row_bytes(t: np.ndarray, tab: np.ndarray | None, sep: bytes) -> bytes:
    """The rows of the ``(m, 3)`` index array ``t`` as ASCII ``[i, j, k]`` each followed by
    ``sep``: each row is laid out in a fixed-width ``uint8`` template of 8 digit slots per
    number (from the table ``tab`` of :func:`_digit_table`, or :func:`_digits` of the
    entries without one), and the zero bytes (the unused slots) are dropped with one mask."""
    m = t.shape[0]
    W = 30 + len(sep)  # "[" 8 ", " 8 ", " 8 "]" sep
    buf = np.empty((m, W), dtype=np.uint8)
    g = (_digits(t) if tab is None else tab[t]).view(np.uint8).reshape(m, 3, 8)
    buf[:, 0] = ord("[")
    for c in range(3):
        lo = 1 + 10 * c
        buf[:, lo : lo + 8] = g[:, c]
        if c < 2:
            buf[:, lo + 8] = ord(",")
            buf[:, lo + 9] = ord(" ")
    buf[:, 29] = ord("]")
    buf[:, 30:] = np.frombuffer(sep, dtype=np.uint8)
    f = buf.ravel()
    return f[f != 0].tobytes()


def _ascii_text_stream(fh, sep: str) -> bool:  # type: ignore[no-untyped-def]
    """Whether bytes written to ``fh.buffer`` read as the same text: an ASCII-compatible
    encoding, and no newline to translate."""
    probe = "[], 0123456789" + sep
    try:
        return "\n" not in sep and probe.encode(getattr(fh, "encoding", None) or "ascii") == probe.encode()
    except (LookupError, UnicodeError):
        return False


def write_triangles(fh, tri: np.ndarray, chunk: int = 1 << 16, sep: str = ", ") -> None:  # type: ignore[no-untyped-def]
    """Write the rows of ``tri`` as ``[i, j, k]`` separated by ``sep``, in chunks (the
    triangulation of 10^6 points is never held as Python lists or strings).

    The text is exactly ``sep.join(f"[{a}, {b}, {c}]" for a, b, c in tri.tolist())``.
    Point indices (integers in ``[0, 10^8)``) are formatted without Python numbers by
    :func:`_row_bytes` (about 10x faster) and written as bytes to ``fh.buffer``, after
    flushing ``fh``, when ``fh`` has one (``sys.stdout``), else as text; anything else is
    formatted by Python.

    >>> import io; f = io.StringIO(); write_triangles(f, np.array([[0, 1, 2], [1, 2, 3]])); f.getvalue()
    '[0, 1, 2], [1, 2, 3]'
    >>> f = io.StringIO(); write_triangles(f, np.array([[0, 9, 10], [99, 100, 12345]]), chunk=1); f.getvalue()
    '[0, 9, 10], [99, 100, 12345]'
    """
    t = np.asarray(tri).reshape(-1, 3)
    if not t.size:
        return
    top = int(t.max())
    if t.dtype.kind not in "iu" or int(t.min()) < 0 or top >= 10**8 or "\0" in sep or not sep.isascii():
        for s in range(0, t.shape[0], chunk):
            block = t[s : s + chunk]
            parts = [f"[{a}, {b}, {c}]" for a, b, c in block.tolist()]
            if s:
                fh.write(sep)
            fh.write(sep.join(parts))
        return
    # a table of all values when the indices are dense (a triangulation: about 6 uses each)
    tab = _digit_table(top) if top < 2 * t.size else None
    raw = getattr(fh, "buffer", None)
    if raw is not None and not _ascii_text_stream(fh, sep):
        raw = None
    if raw is not None:
        fh.flush()  # the text written before goes first
    bsep = sep.encode("ascii")
    for s in range(0, t.shape[0], chunk):
        b = _row_bytes(t[s : s + chunk], tab, bsep)
        if s + chunk >= t.shape[0] and bsep:
            b = b[: -len(bsep)]  # no separator after the last row
        if raw is not None:
            raw.write(b)
        else:
            fh.write(b.decode("ascii"))
