"""Strict, bounded parsing of untrusted input: certificates and configuration files.

A certificate is written by someone the reader does not trust.  Everything in it is parsed
here, with limits that make hostile input fail fast with a one-line
:class:`~geometry.errors.MalformedCertificate` (exit 2) instead of hanging or crashing:

* :func:`load_json` -- at most :data:`MAX_BYTES` bytes, nesting depth :data:`MAX_DEPTH`
  (checked by a scan *before* the JSON parser recurses), lists of at most
  :data:`MAX_LIST` items, strings of at most :data:`MAX_STRING` characters, integers of at
  most :data:`MAX_DIGITS` digits, no ``NaN``/``Infinity``, floats only finite and short;
* :func:`rational` -- exactly the integer and ``"p/q"`` forms (lowest terms, ``q > 1``,
  at most :data:`MAX_DIGITS` digits each); no exponent, no decimal point, no spaces,
  no underscores, no non-ASCII digits;
* :func:`index`, :func:`label`, :func:`label_text` -- point indices range-checked
  ``0 <= i < n`` (no negative wrap-around) and labels canonical: strictly increasing (so
  sorted, without repeats) and of the size their dimension requires;
* :func:`decimal` -- the documented decimal forms of configuration files (``"0.25"``)
  with the same digit limits and no exponent notation.

Every function names the field (``where``) in its message.

Examples
--------
>>> rational("-3/4", "x")
Fraction(-3, 4)
>>> rational("1e100000", "x")
Traceback (most recent call last):
...
geometry.errors.MalformedCertificate: x: '1e100000' is not an integer or a rational 'p/q' in lowest terms
>>> label([0, 2, 5], 6, "simplex", size=3)
(0, 2, 5)
>>> index(-5, 6, "T2")
Traceback (most recent call last):
...
geometry.errors.MalformedCertificate: T2: point index -5 is out of range 0..5
>>> load_json("[" * 100_000 + "]" * 100_000, "f")
Traceback (most recent call last):
...
geometry.errors.MalformedCertificate: f: JSON nested deeper than 64 levels
"""

from __future__ import annotations

import itertools
import json
import math
import re
from collections.abc import Callable
from fractions import Fraction
from typing import Any, TypeVar

from geometry.errors import MalformedCertificate

MAX_BYTES = 64 * 1024 * 1024
"""Largest certificate file (the catalog's largest is about 3.5 MB)."""
MAX_DEPTH = 64
"""Deepest nesting of JSON arrays and objects (the catalog's certificates use 12)."""
MAX_LIST = 1_000_000
"""Longest JSON array or object."""
MAX_STRING = 100_000
"""Longest JSON string."""
MAX_DIGITS = 1000
"""Most decimal digits of one integer, numerator or denominator."""
MAX_FLOAT_CHARS = 40
"""Longest float literal (floats are informational: only ``numbers`` may hold them)."""

E = TypeVar("E", bound=Exception)
_RATIONAL = re.compile(r"(-?)(0|[1-9][0-9]*)(?:/([1-9][0-9]*))?")
_DECIMAL = re.compile(r"([-+]?)([0-9]*)(?:\.([0-9]*))?")
_STRINGS = re.compile(r'"(?:[^"\\]|\\.)*"', re.DOTALL)


def _fail(where: str, msg: str, error: type[Exception] = MalformedCertificate) -> Exception:
    return error(f"{where}: {msg}" if where else msg)


# ---------------------------------------------------------------------- JSON
def check_depth(
    text: str, where: str = "", limit: int = MAX_DEPTH, error: type[Exception] = MalformedCertificate
) -> None:
    """Refuse ``text`` if its arrays/objects nest deeper than ``limit`` (strings skipped);
    linear time, no recursion."""
    if text.count("[") + text.count("{") <= limit:
        return
    depth = 0
    for m in re.finditer(r"[\[\]{}]", _STRINGS.sub('""', text)):
        c = m.group()
        if c in "[{":
            depth += 1
            if depth > limit:
                raise _fail(where, f"JSON nested deeper than {limit} levels", error)
        elif c in "]}":
            depth -= 1


def _int_hook(where: str, error: type[Exception]) -> Callable[[str], int]:
    def parse(s: str) -> int:
        if len(s.lstrip("-")) > MAX_DIGITS:
            raise _fail(where, f"an integer with {len(s.lstrip('-'))} digits (at most {MAX_DIGITS})", error)
        return int(s)

    return parse


def _float_hook(where: str, error: type[Exception]) -> Callable[[str], float]:
    def parse(s: str) -> float:
        if len(s) > MAX_FLOAT_CHARS:
            raise _fail(where, f"a float literal of {len(s)} characters (at most {MAX_FLOAT_CHARS})", error)
        x = float(s)
        if not math.isfinite(x):
            raise _fail(where, f"the float {s} overflows", error)
        return x

    return parse


def _constant_hook(where: str, error: type[Exception]) -> Callable[[str], Any]:
    def parse(s: str) -> Any:
        raise _fail(where, f"{s} is not a number", error)

    return parse


def load_json(text: str | bytes, where: str = "", error: type[Exception] = MalformedCertificate) -> Any:
    """Parse untrusted JSON within the limits of this module (``error`` is raised, with a
    one-line message, for anything outside them)."""
    if len(text) > MAX_BYTES:
        raise _fail(where, f"{len(text)} bytes, more than the limit of {MAX_BYTES}", error)
    if isinstance(text, bytes):
        try:
            text = text.decode("utf-8")
        except UnicodeDecodeError as e:
            raise _fail(where, f"not UTF-8 text (byte {e.start})", error) from None
    check_depth(text, where, MAX_DEPTH, error)
    try:
        data = json.loads(
            text,
            parse_int=_int_hook(where, error),
            parse_float=_float_hook(where, error),
            parse_constant=_constant_hook(where, error),
        )
    except json.JSONDecodeError as e:
        raise _fail(where, f"not JSON ({e.msg} at line {e.lineno} column {e.colno})", error) from None
    except RecursionError:  # pragma: no cover - the depth scan comes first
        raise _fail(where, "JSON nested too deeply", error) from None
    check_sizes(data, where, error)
    return data


def check_sizes(data: Any, where: str = "", error: type[Exception] = MalformedCertificate) -> None:
    """Refuse lists/objects longer than :data:`MAX_LIST` and strings longer than
    :data:`MAX_STRING` anywhere in ``data`` (iteratively; depth is bounded by the parser)."""
    stack = [data]
    while stack:
        v = stack.pop()
        if isinstance(v, dict | list):
            if len(v) > MAX_LIST:
                raise _fail(
                    where, f"a JSON {type(v).__name__} of {len(v)} entries (at most {MAX_LIST})", error
                )
            stack.extend(v.values() if isinstance(v, dict) else v)
            if isinstance(v, dict):
                stack.extend(v.keys())
        elif isinstance(v, str) and len(v) > MAX_STRING:
            raise _fail(where, f"a string of {len(v)} characters (at most {MAX_STRING})", error)


# ---------------------------------------------------------------------- numbers
def rational(s: Any, where: str) -> Fraction:
    """A rational in the certificate form: a JSON integer, or a string ``"p"`` / ``"p/q"``
    with ``q > 1`` and ``gcd(p, q) = 1``, at most :data:`MAX_DIGITS` digits each."""
    if isinstance(s, bool) or not isinstance(s, str | int):
        raise MalformedCertificate(f"{where}: expected a rational string 'p/q', got {_short(s)}")
    if isinstance(s, int):
        if s.bit_length() > 3.33 * MAX_DIGITS:
            raise MalformedCertificate(f"{where}: an integer with more than {MAX_DIGITS} digits")
        return Fraction(s)
    m = _RATIONAL.fullmatch(s) if len(s) <= 2 * MAX_DIGITS + 2 else None
    if m is None or (m.group(1) and m.group(2) == "0" and not m.group(3)):
        raise MalformedCertificate(
            f"{where}: {_short(s)} is not an integer or a rational 'p/q' in lowest terms"
        )
    sign, p, q = m.groups()
    if len(p) > MAX_DIGITS or (q is not None and len(q) > MAX_DIGITS):
        raise MalformedCertificate(f"{where}: a number with more than {MAX_DIGITS} digits")
    num, den = int(p), int(q) if q else 1
    if q is not None and (den == 1 or math.gcd(num, den) != 1):
        raise MalformedCertificate(f"{where}: {_short(s)} is not in lowest terms 'p/q' with q > 1")
    return Fraction(-num if sign else num, den)


def decimal(s: str, where: str, error: type[Exception] = MalformedCertificate) -> Fraction:
    """A configuration coordinate: an integer, ``"p/q"`` or a plain decimal ``"-0.25"``
    (no exponent), at most :data:`MAX_DIGITS` digits per part.

    >>> decimal("0.25", "x"), decimal("-3/6", "x")
    (Fraction(1, 4), Fraction(-1, 2))
    """
    s = s.strip()
    if "/" in s:
        p, _, q = s.partition("/")
        num, den = decimal(p, where, error), decimal(q, where, error)
        if num.denominator != 1 or den.denominator != 1 or den == 0:
            raise _fail(where, f"{_short(s)} is not a rational p/q with integers p and q != 0", error)
        return num / den
    m = _DECIMAL.fullmatch(s)
    if m is None or not (m.group(2) or m.group(3)):
        raise _fail(
            where, f"{_short(s)} is not a number (integers, 'p/q' or decimals like 0.25; no exponents)", error
        )
    sign, whole, frac = m.group(1), m.group(2), m.group(3) or ""
    if len(whole) + len(frac) > MAX_DIGITS:
        raise _fail(where, f"a number with more than {MAX_DIGITS} digits", error)
    x = Fraction(int(whole + frac or "0"), 10 ** len(frac))
    return -x if sign == "-" else x


def integer(v: Any, where: str, lo: int | None = None, hi: int | None = None) -> int:
    """A JSON integer (not a bool) in ``lo..hi``."""
    if isinstance(v, bool) or not isinstance(v, int):
        raise MalformedCertificate(f"{where}: expected an integer, got {_short(v)}")
    if (lo is not None and v < lo) or (hi is not None and v > hi):
        raise MalformedCertificate(f"{where}: {v} is out of range {lo}..{hi}")
    return v


def count(v: Any, where: str) -> int:
    """A nonnegative JSON integer."""
    return integer(v, where, 0, None)


def flag(v: Any, where: str) -> bool:
    """A JSON boolean."""
    if not isinstance(v, bool):
        raise MalformedCertificate(f"{where}: expected true or false, got {_short(v)}")
    return v


# ---------------------------------------------------------------------- indices and labels
def index(v: Any, n: int, where: str) -> int:
    """A point (or row) index ``0 <= v < n``; negative indices never wrap around."""
    if isinstance(v, bool) or not isinstance(v, int):
        raise MalformedCertificate(f"{where}: a point index is an integer, got {_short(v)}")
    if not 0 <= v < n:
        raise MalformedCertificate(f"{where}: point index {v} is out of range 0..{n - 1}")
    return v


def label(v: Any, n: int | None, where: str, size: int | None = None) -> tuple[int, ...]:
    """A canonical label: a list of point indices in ``0..n-1`` (any ``i >= 0`` when
    ``n`` is None), strictly increasing, of length ``size`` when given."""
    if not isinstance(v, list | tuple):
        raise MalformedCertificate(f"{where}: a label is a list of point indices, got {_short(v)}")
    out = tuple(index(i, n if n is not None else 1 << 62, where) for i in v)
    return _canonical(out, where, size)


def label_text(text: Any, n: int | None, where: str, size: int | None = None) -> tuple[int, ...]:
    """A canonical label written ``"0,2,5"`` (digits and commas only)."""
    if not isinstance(text, str) or not re.fullmatch(r"(0|[1-9][0-9]{0,8})(,(0|[1-9][0-9]{0,8}))*", text):
        raise MalformedCertificate(f"{where}: {_short(text)} is not a label 'i,j,...'")
    out = tuple(int(t) for t in text.split(","))
    if n is not None:
        for i in out:
            index(i, n, where)
    return _canonical(out, where, size)


def indices(v: Any, n: int, where: str, size: int | None = None) -> tuple[int, ...]:
    """Distinct point indices in ``0..n-1`` in a meaningful order (a polygon, a cycle):
    no repeats, ``size`` of them when given."""
    if not isinstance(v, list | tuple):
        raise MalformedCertificate(f"{where}: expected a list of point indices, got {_short(v)}")
    out = tuple(index(i, n, where) for i in v)
    if len(set(out)) != len(out):
        raise MalformedCertificate(f"{where}: {list(out)} repeats a point")
    if size is not None and len(out) != size:
        raise MalformedCertificate(f"{where}: {list(out)} has {len(out)} indices, expected {size}")
    return out


def _canonical(out: tuple[int, ...], where: str, size: int | None) -> tuple[int, ...]:
    if any(a >= b for a, b in itertools.pairwise(out)):
        raise MalformedCertificate(
            f"{where}: label {list(out)} is not strictly increasing (sorted, no repeats)"
        )
    if size is not None and len(out) != size:
        raise MalformedCertificate(f"{where}: label {list(out)} has {len(out)} indices, expected {size}")
    return out


def canonical_list(items: list[Any], where: str) -> list[Any]:
    """``items`` (comparable, e.g. labels) must be strictly increasing: no repeated or
    aliased entries."""
    for a, b in itertools.pairwise(items):
        if not a < b:
            raise MalformedCertificate(
                f"{where}: entries not strictly increasing ({_short(a)} then {_short(b)})"
            )
    return items


def _short(v: Any) -> str:
    r = repr(v)
    return r if len(r) <= 60 else r[:57] + "..."
