"""Mutation fuzzing of certificates (issue #15): tamper with a certificate the way an
adversarial reviewer or a careless script would, and ask the independent verifier.

Mutation classes
----------------
``rational``    a rational (string ``"p/q"`` or an integer) in the witness gets another value
``coordinate``  a point of a configuration moves (its sha256 recomputed)
``deletion``    a key or a list element of the witness (or a point) is removed
``index``       a point index (an integer inside a list, or a digit of a label) changes,
                including the negative alias ``i - n``
``verdict``     the stated verdict changes
``numbers``     an entry of ``numbers`` changes
``garbage``     hostile text: deep nesting, exponent notation, huge numbers, wrong types,
                truncation

:func:`outcome` classifies a mutant as ``accepted``, ``rejected`` or ``malformed`` (or
``crash:...`` for any other exception, a bug).  An accepted mutant is acceptable only when
:func:`still_true` proves, by recomputation, that the mutation leaves the stated claim true.
"""

from __future__ import annotations

import copy
import json
import random
import re
from collections.abc import Iterator
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

CLASSES = ("rational", "coordinate", "deletion", "index", "verdict", "numbers", "garbage")
VERDICTS = ("verified", "refuted", "holds-on-instances", "inconclusive")
_RAT = re.compile(r"-?[0-9]+(/[0-9]+)?")
_LABEL = re.compile(r"^([A-Za-z_]*:?)?[0-9]+(,[0-9]+)+(\|[0-9]+(,[0-9]+)*)?$")

Path = tuple[Any, ...]


@dataclass
class Mutant:
    """One tampered certificate: its class, what was done, and the file text."""

    cls: str
    what: str
    text: str
    path: Path = ()
    old: Any = None
    new: Any = None


def _walk(node: Any, path: Path = ()) -> Iterator[tuple[Path, Any]]:
    stack = [(path, node)]
    while stack:
        p, v = stack.pop()
        yield p, v
        if isinstance(v, dict):
            stack.extend(((*p, k), c) for k, c in v.items())
        elif isinstance(v, list):
            stack.extend(((*p, i), c) for i, c in enumerate(v))


def get(node: Any, path: Path) -> Any:
    for k in path:
        node = node[k]
    return node


def _set(node: Any, path: Path, value: Any) -> None:
    get(node, path[:-1])[path[-1]] = value


def _n_points(cert: dict[str, Any], path: Path) -> int:
    """The number of points of the configuration a witness path refers to."""
    if "configurations" in cert:
        confs = cert["configurations"]
        k = (
            path[2]
            if len(path) > 2 and path[:2] == ("witness", "instances") and isinstance(path[2], int)
            else 0
        )
        return len(confs[min(k, len(confs) - 1)]["points"])
    return len(cert["configuration"]["points"])


def _dump(c: dict[str, Any]) -> str:
    return json.dumps(c)


def _redigest(c: dict[str, Any], block_path: Path) -> None:
    from proofs.certificate import config_entry

    block = get(c, block_path)
    _set(c, block_path, config_entry(block["points"], block.get("name", "")))


def _other_rational(v: Any, rng: random.Random) -> Any:
    x = Fraction(v)
    choice = rng.randrange(5)
    y = [x + 1, x - 1, x / 2 if x else Fraction(1, 2), -x if x else Fraction(1), x + Fraction(1, 7)][choice]
    if isinstance(v, int):
        return int(y) if y.denominator == 1 else str(y)
    return str(y.numerator) if y.denominator == 1 else f"{y.numerator}/{y.denominator}"


def mutants(cert: dict[str, Any], rng: random.Random, per_class: int) -> Iterator[Mutant]:
    """``per_class`` seeded mutants of each class (fewer when the certificate has no target)."""
    w_nodes = list(_walk(cert["witness"], ("witness",)))
    # rational: strings p/q and non-bool integers that are values of a dict key
    rats = [
        (p, v)
        for p, v in w_nodes
        if (isinstance(v, str) and _RAT.fullmatch(v)) or (isinstance(v, int) and not isinstance(v, bool))
    ]
    for p, v in rng.sample(rats, min(per_class, len(rats))):
        c = copy.deepcopy(cert)
        new = _other_rational(v, rng)
        _set(c, p, new)
        yield Mutant("rational", f"{_fmt(p)}: {v!r} -> {new!r}", _dump(c), p, v, new)
    # coordinate
    blocks: list[Path] = (
        [("configurations", k) for k in range(len(cert["configurations"]))]
        if "configurations" in cert
        else [("configuration",)]
    )
    for _ in range(per_class):
        c = copy.deepcopy(cert)
        bp = rng.choice(blocks)
        pts = get(c, bp)["points"]
        i = rng.randrange(len(pts))
        k = rng.randrange(len(pts[i]))
        old = Fraction(pts[i][k])
        mode = rng.randrange(3)
        if mode == 0 and len(pts) > 3:  # near the centroid of three others: the order type changes
            others = rng.sample([j for j in range(len(pts)) if j != i], 3)
            for kk in range(len(pts[i])):
                cen = sum(Fraction(pts[j][kk]) for j in others) / 3 + Fraction(1, 997 * (kk + 1))
                pts[i][kk] = str(cen)
        elif mode == 1:
            pts[i][k] = str(old + Fraction(1, 1009))
        else:
            pts[i][k] = str(old * 2 + 1)
        if len({tuple(Fraction(x) for x in p) for p in pts}) < len(pts):
            continue
        _redigest(c, bp)
        yield Mutant("coordinate", f"{_fmt(bp)} point {i} moved (mode {mode})", _dump(c), bp, None, i)
    # deletion: a witness key or list element, or a point (digest recomputed)
    dels = [(p, v) for p, v in w_nodes if len(p) > 1]
    for p, _v in rng.sample(dels, min(per_class, len(dels))):
        c = copy.deepcopy(cert)
        parent = get(c, p[:-1])
        del parent[p[-1]]
        yield Mutant("deletion", f"delete {_fmt(p)}", _dump(c), p)
    if per_class:
        c = copy.deepcopy(cert)
        bp = rng.choice(blocks)
        pts = get(c, bp)["points"]
        if len(pts) > 1:
            i = rng.randrange(len(pts))
            del pts[i]
            _redigest(c, bp)
            yield Mutant("deletion", f"delete point {i} of {_fmt(bp)}", _dump(c), bp)
    # index: integers inside lists (not lists of rationals' values), digits of labels
    idx = [
        (p, v)
        for p, v in w_nodes
        if isinstance(v, int) and not isinstance(v, bool) and isinstance(p[-1], int) and 0 <= v < 10_000
    ]
    labels = [(p, v) for p, v in w_nodes if isinstance(v, str) and _LABEL.match(v)]
    keyed = [
        (p, k) for p, v in w_nodes if isinstance(v, dict) for k in v if isinstance(k, str) and _LABEL.match(k)
    ]
    pool: list[tuple[str, Path, Any]] = (
        [("int", p, v) for p, v in idx]
        + [("label", p, v) for p, v in labels]
        + [("key", p, k) for p, k in keyed]
    )
    for kind, p, v in rng.sample(pool, min(per_class, len(pool))):
        c = copy.deepcopy(cert)
        n = _n_points(cert, p)
        if kind == "int":
            new = rng.choice([v + 1, v - 1, v - n, n + v])
            _set(c, p, new)
            yield Mutant("index", f"{_fmt(p)}: {v} -> {new}", _dump(c), p, v, new)
        else:
            text = str(v)
            digits = [m for m in re.finditer(r"[0-9]+", text)]
            m = rng.choice(digits)
            j = int(m.group())
            choice = rng.randrange(3)
            if choice == 2 and len(digits) >= 2:  # swap two numbers: a non-canonical label
                a, b = digits[0], digits[1]
                new_text = (
                    text[: a.start()] + b.group() + text[a.end() : b.start()] + a.group() + text[b.end() :]
                )
            else:
                r = str(j + 1) if choice == 0 else str(j - n)
                new_text = text[: m.start()] + r + text[m.end() :]
            if kind == "label":
                _set(c, p, new_text)
            else:
                parent = get(c, p)
                parent[new_text] = parent.pop(v)
            yield Mutant("index", f"{_fmt(p)} label {text!r} -> {new_text!r}", _dump(c), p, text, new_text)
    # verdict
    for v in rng.sample([v for v in VERDICTS if v != cert["verdict"]], min(per_class, 3)):
        c = copy.deepcopy(cert)
        c["verdict"] = v
        yield Mutant(
            "verdict", f"verdict {cert['verdict']} -> {v}", _dump(c), ("verdict",), cert["verdict"], v
        )
    # numbers
    leaves = [
        (p, v) for p, v in _walk(cert.get("numbers", {}), ("numbers",)) if not isinstance(v, dict | list)
    ]
    for p, v in rng.sample(leaves, min(per_class, len(leaves))):
        c = copy.deepcopy(cert)
        if isinstance(v, bool):
            new = not v
        elif isinstance(v, int):
            new = v + 1
        elif isinstance(v, float):
            new = v * 1.5 + 1
        elif isinstance(v, str) and _RAT.fullmatch(v):
            new = _other_rational(v, rng)
        else:
            new = str(v) + "x"
        _set(c, p, new)
        yield Mutant("numbers", f"{_fmt(p)}: {v!r} -> {new!r}", _dump(c), p, v, new)
    # garbage
    yield from _garbage(cert, rng, per_class)


def _garbage(cert: dict[str, Any], rng: random.Random, k: int) -> Iterator[Mutant]:
    text = _dump(cert)
    nodes = [(p, v) for p, v in _walk(cert) if p]
    junk: list[Any] = [
        "1e100000",
        "1E5",
        "abc",
        None,
        {},
        [],
        -1,
        True,
        "1/0",
        "0x10",
        " 1",
        "1_000",
        "٣",
        float("nan"),
        10**5000,
        "9" * 5000,
        "1/" + "7" * 5000,
        [[[[[[[[[[[]]]]]]]]]]],
    ]
    fixed = [
        ("deep nesting", "[" * 100_000 + "]" * 100_000),
        (
            "deep nesting in the witness",
            text.replace('"witness": {', '"witness": {"deep": ' + "[" * 100_000 + "]" * 100_000 + ", ", 1),
        ),
        ("exponent coordinate", _coord(cert, "1e100000")),
        ("huge integer coordinate", _coord(cert, int("9" * 4000))),
        ("truncated", text[: max(1, len(text) // 2)]),
        ("not an object", "[1, 2, 3]"),
        ("NaN", text.replace('"witness": {', '"witness": {"x": NaN, ', 1)),
        ("float exponent", text.replace('"witness": {', '"witness": {"x": 1e999999, ', 1)),
    ]
    for what, t in rng.sample(fixed, min(k, len(fixed))):
        yield Mutant("garbage", what, t)
    for _ in range(k):
        p, _v = rng.choice(nodes)
        c = copy.deepcopy(cert)
        j = rng.choice(junk)
        _set(c, p, j)
        try:
            t = json.dumps(c)
        except ValueError:
            continue
        yield Mutant("garbage", f"{_fmt(p)} := {str(j)[:20]!r}", t, p, None, j)


def _coord(cert: dict[str, Any], value: Any) -> str:
    c = copy.deepcopy(cert)
    block = c["configurations"][0] if "configurations" in c else c["configuration"]
    block["points"][0][0] = value
    return _dump(c)


def _fmt(p: Path) -> str:
    return ".".join(str(k) for k in p)


def outcome(text: str, seconds: int = 30) -> tuple[str, Any]:
    """``(kind, report)``: ``accepted`` (with the verifier's report), ``rejected``,
    ``malformed``, ``timeout`` or ``crash:<exception>``."""
    import signal

    from geometry.errors import CertificateRejected, MalformedCertificate

    def alarm(*_: Any) -> None:
        raise TimeoutError

    old = signal.signal(signal.SIGALRM, alarm)
    signal.alarm(seconds)
    try:
        try:
            from proofs.certificate import parse_certificate
            from proofs.verifier import check

            report: Any = check(parse_certificate(text, "mutant"))
        except ImportError:  # the code before issue #15
            from proofs.verifier import verify

            report = verify(json.loads(text))
        return "accepted", report
    except CertificateRejected as e:
        return "rejected", str(e)
    except MalformedCertificate as e:
        return "malformed", str(e)
    except TimeoutError:
        return "timeout", None
    except BaseException as e:
        return f"crash:{type(e).__name__}", str(e)[:200]
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


def chirotope_of(cert: dict[str, Any], block: Path) -> list[int]:
    """The order type of a configuration block, by the main code path (geometry)."""
    from geometry.configuration import PointConfiguration

    A = PointConfiguration(get(cert, block)["points"])
    from itertools import combinations

    return [A.orientation(s) for s in combinations(range(len(A)), A.d + 1)]


METRIC = (
    "YY-",
    "KITT-ellipse",
    "KITT-nt",
    "KITT-prop4",
    "TI-figures",
    "TI-integral-weights",
    "search:lp",
    "search:heuristics",
    "search:edge",
)
"""Claims whose statements involve lengths or weights: the order type does not decide them,
so a moved point must be rejected."""
PROOF_PARTS = {"duals", "y"}
"""Witness parts that are proofs of a statement fixed elsewhere in the witness (LP duals,
Farkas multipliers): changing them changes the proof, never the statement."""


def _line_signs(pts: list[tuple[Fraction, ...]], p: tuple[Fraction, ...]) -> list[int]:
    """The side of ``p`` of every line through two points (planar)."""
    from itertools import combinations

    out = []
    for (ax, ay), (bx, by) in combinations(pts, 2):
        v = (bx - ax) * (p[1] - ay) - (by - ay) * (p[0] - ax)
        out.append((v > 0) - (v < 0))
    return out


def still_true(m: Mutant, report: Any, original: dict[str, Any]) -> str | None:
    """Why an *accepted* mutant leaves the stated claim true, recomputed; None if it does not.

    * a ``numbers`` entry (changed or replaced by garbage) that the verifier reports as
      unchecked: numbers are informational and the report says this one was not vouched for;
    * a rational rewritten to an equal value;
    * a moved point that keeps the order type (recomputed with :mod:`geometry`) -- the
      verifier re-derived every count and row from the new coordinates, and a claim about
      the order type holds for every realization of it.
    """
    if m.cls == "numbers" or (m.cls == "garbage" and m.path[:1] == ("numbers",)):
        parts = [str(k) for k in m.path[1:]]
        unchecked = set(getattr(report, "numbers_unchecked", []))
        prefixes = {".".join(parts[:k]) for k in range(1, len(parts) + 1)}
        return "an unchecked number" if prefixes & unchecked else None
    if m.cls in ("rational", "deletion", "index") and set(m.path) & PROOF_PARTS:
        # only the proof changed (another dual solution / Farkas combination that the
        # verifier's exact check accepted); the statement -- configuration, primal point,
        # verdict -- is the original's, which the original certificate proved
        return "the original statement with another valid dual proof"
    if (
        m.cls == "rational"
        and m.path[:2] == ("witness", "instances")
        and m.path[3:4] in (("chambers",), ("samples",))
    ):
        # TI-chambers / YY-forms: one interior point per chamber (face); a moved point in the
        # same cell of the arrangement of all lines through two points is in the same one
        i, k = m.path[2], m.path[4]
        pts = [tuple(Fraction(x) for x in p) for p in original["configurations"][i]["points"]]
        old = tuple(Fraction(x) for x in get(original, m.path[:5]))
        new = tuple(Fraction(x) for x in get(json.loads(m.text), m.path[:5]))
        if _line_signs(pts, old) == _line_signs(pts, new) and 0 not in _line_signs(pts, new):
            return f"chamber point {k} stays in its cell of the line arrangement"
        return None
    if m.cls == "rational" and m.old is not None:
        return "the same value" if Fraction(m.old) == Fraction(m.new) else None
    if m.cls == "coordinate" and not original["claim"].startswith(METRIC):
        mutant = json.loads(m.text)
        if chirotope_of(mutant, m.path) == chirotope_of(original, m.path):
            return "the same order type"
        return None
    return None
