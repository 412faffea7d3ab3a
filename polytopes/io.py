"""Reading and writing polytopes: cdd ``.ine``/``.ext``, polymake JSON, CPLEX LP and MPS.

Formats
-------
cdd (exact, read and written)
    cddlib's text format as read by ``scdd_gmp`` [Fukuda]_: ``H-representation`` (or
    ``V-representation``), an optional ``linearity k i1 ... ik`` line (1-based row numbers),
    ``begin``, ``m n rational``, m rows, ``end``.  H rows are ``b -a1 ... -ad`` meaning
    ``b - a.x >= 0`` (``= 0`` on linearity rows); V rows are ``1 v`` for points, ``0 r`` for
    rays and ``0 l`` on linearity rows for lines.  tripoly stores its coordinate labels and
    constraint names in comment lines ``* tripoly-labels <json>`` and ``* tripoly-names <json>``
    before the header (cddlib skips lines starting with ``*``); without them the labels are
    ``0 .. d-1``.
polymake JSON (exact, read and written; checked against polymake 4.6)
    A JSON object ``{"_ns": {"polymake": ["https://polymake.org", "4.0"]},
    "_type": "polytope::Polytope<Rational>", ...}`` with either ``INEQUALITIES`` and
    ``EQUATIONS`` (rows ``[b, -a1, ..., -ad]`` as for cdd) or ``POINTS`` (rows ``[1, v]`` and
    ``[0, r]``) and ``INPUT_LINEALITY`` (rows ``[0, l]``): polymake's homogenized
    convention.  Entries are strings ``"p/q"`` (integers as ``"p"``), as polymake writes
    rationals.  ``COORDINATE_LABELS`` is ``["inhomog_var", str(label), ...]`` (polymake's
    convention: the homogenizing coordinate first) and ``INEQUALITY_LABELS`` the names of
    the ``INEQUALITIES`` rows ("" for unnamed ones); the exact labels and all constraint
    names also go under the tripoly key ``"_tripoly": {"schema": "tripoly.polytope/1",
    "labels": [...], "names": {"row": "name"}}`` (labels as JSON: tuples become lists).
    polymake reads these files with ``load_data("p.json")`` (tests/test_polymake.py).  Note
    that polymake *rewrites* a loaded file when it exits: it adds the properties it computed,
    drops unknown keys such as ``_tripoly``, may append the row ``1 >= 0`` to
    ``INEQUALITIES`` and writes sparse rows as ``{"index": "value", ...}`` with a final
    ``{"cols": n}``.  The reader accepts such files: it takes the input side
    (``INEQUALITIES``/``EQUATIONS``, else ``POINTS``/``INPUT_LINEALITY``, else the computed
    ``FACETS``/``AFFINE_HULL`` or ``VERTICES``/``LINEALITY_SPACE``), expands sparse rows, and
    without ``_tripoly`` recovers int and tuple labels from ``COORDINATE_LABELS`` (a string
    label that looks like an int or tuple then comes back as one) and names from
    ``INEQUALITY_LABELS``.
CPLEX LP (written, decimal)
    LP files cannot hold rationals: integers are written exactly, other rationals as
    decimals with ``digits`` significant digits, and the file says so in a comment.
MPS (written, binary64)
    Through HiGHS (``Highs.passModel`` then ``writeModel``); coefficients are doubles.

The exact formats round-trip: ``from_cdd(to_ine(P))`` has the same constraints as P.

Irredundant files and ``trusted``
    :func:`write_polytope` (``tripoly polytope --write FILE``) writes the canonical
    irredundant description: ``.ine`` the implicit equations as linearities and one row per
    facet, ``.ext`` the vertices, rays and lines, polymake JSON ``FACETS``/``AFFINE_HULL``
    (and ``VERTICES``/``LINEALITY_SPACE``), which polymake defines as irredundant.  The cdd
    files say so in a comment line ``* tripoly-irredundant``.  Reading with
    ``trusted=True`` (:func:`read_polytope`, :func:`from_cdd`, :func:`from_polymake_json`)
    then skips cddlib's redundancy removal (an LP per row or point: minutes for the 1,459
    vertices of P2 of the 3x3 grid); a file without that claim is read as usual.  A
    trusted claim is not checked: use it for files tripoly or polymake wrote.

Examples
--------
>>> from polytopes.polytope import Polytope
>>> sq = Polytope.from_v("xy", [(0, 0), (1, 0), (0, 1), ("1/2", "1")])
>>> text = to_ext(sq)
>>> print(text.splitlines()[2])
V-representation
>>> from_cdd(text).labels, from_cdd(text).equals(sq)
(('x', 'y'), True)
"""

from __future__ import annotations

import json
from collections.abc import Hashable, Mapping, Sequence
from dataclasses import dataclass
from decimal import Decimal, localcontext
from fractions import Fraction
from pathlib import Path
from typing import Any, Literal

from geometry.errors import InvalidConfiguration, SolverFailed
from polytopes.lp import highs_lp
from polytopes.polytope import Constraint, Polytope, Sense, Vector, as_fraction

__all__ = [
    "CddFile",
    "export_format",
    "from_cdd",
    "from_polymake_json",
    "highs_lp",
    "parse_cdd",
    "read_cdd",
    "read_polymake_json",
    "read_polytope",
    "to_ext",
    "to_ine",
    "to_lp",
    "to_polymake_json",
    "write_ext",
    "write_ine",
    "write_lp",
    "write_mps",
    "write_polymake_json",
    "write_polytope",
]

_CHUNK = 200  # comment lines stay far below cddlib's line buffer


# ------------------------------------------------------------------------------ helpers
def _num(x: Fraction) -> str:
    return str(x.numerator) if x.denominator == 1 else f"{x.numerator}/{x.denominator}"


def _encode_label(label: Hashable) -> Any:
    if isinstance(label, bool) or not isinstance(label, int | str | tuple):
        raise InvalidConfiguration(f"label {label!r} cannot be written: use ints, strings or tuples of them")
    return [_encode_label(x) for x in label] if isinstance(label, tuple) else label


def _decode_label(value: Any) -> Hashable:
    return tuple(_decode_label(x) for x in value) if isinstance(value, list) else value


def _h_rows(p: Polytope, facets: bool) -> tuple[list[list[Fraction]], list[int], list[str | None]]:
    cons = p.facets if facets else p.constraints
    rows = [[c.rhs, *(-a for a in c.coeffs)] for c in cons]
    return rows, [i for i, c in enumerate(cons) if c.equality], [c.name for c in cons]


def _v_rows(p: Polytope, computed: bool = False) -> tuple[list[list[Fraction]], list[int]]:
    one, zero = Fraction(1), Fraction(0)
    if p.given == "V" and p._points is not None and not computed:
        pts, rays, lines = p._points, p._rays, p._lines
    else:
        pts, rays, lines = p.vertices, p.rays, p.lines
    if not pts:
        raise InvalidConfiguration("the empty polytope has no V-representation to write")
    rows = [[one, *v] for v in pts] + [[zero, *r] for r in (*rays, *lines)]
    return rows, list(range(len(pts) + len(rays), len(rows)))


# ---------------------------------------------------------------------------------- cdd
def _cdd_text(
    kind: str,
    rows: list[list[Fraction]],
    lin: list[int],
    p: Polytope,
    names: list[str | None],
    irredundant: bool = False,
) -> str:
    out = [f"* tripoly {kind} export, {len(p.labels)} coordinates"]
    meta = {"labels": [_encode_label(lab) for lab in p.labels]}
    named = {str(i): nm for i, nm in enumerate(names) if nm}
    for key, obj in (("labels", meta["labels"]), ("names", named)):
        if obj:
            text = json.dumps(obj, separators=(",", ":"))
            out += [f"* tripoly-{key} {text[k : k + _CHUNK]}" for k in range(0, len(text), _CHUNK)]
    if irredundant:
        out.append("* tripoly-irredundant (canonical: every row is needed)")
    out.append(f"{kind}-representation")
    if lin:
        out.append(f"linearity {len(lin)} " + " ".join(str(i + 1) for i in lin))
    out += ["begin", f" {len(rows)} {len(p.labels) + 1} rational"]
    out += [" " + " ".join(map(_num, r)) for r in rows]
    out.append("end")
    return "\n".join(out) + "\n"


def to_ine(p: Polytope, *, facets: bool = False) -> str:
    """The H-representation as cdd ``.ine`` text (:attr:`~Polytope.constraints`, or the
    canonical facets with ``facets=True``)."""
    rows, lin, names = _h_rows(p, facets)
    irredundant = facets
    if not rows:  # cdd cannot read 0 rows: write 0 <= 1
        rows = [[Fraction(1)] + [Fraction(0)] * len(p.labels)]
        names = [None]
        irredundant = False
    return _cdd_text("H", rows, lin, p, names, irredundant)


def to_ext(p: Polytope, *, vertices: bool = False) -> str:
    """The V-representation as cdd ``.ext`` text: the given generators, else (and with
    ``vertices=True`` always) the computed vertices, rays and lines, marked irredundant."""
    rows, lin = _v_rows(p, computed=vertices)
    irredundant = vertices or p.given == "H"
    return _cdd_text("V", rows, lin, p, [], irredundant)


def write_ine(p: Polytope, path: str | Path, *, facets: bool = False) -> Path:
    """Write :func:`to_ine` to ``path``."""
    path = Path(path)
    path.write_text(to_ine(p, facets=facets))
    return path


def write_ext(p: Polytope, path: str | Path) -> Path:
    """Write :func:`to_ext` to ``path``."""
    path = Path(path)
    path.write_text(to_ext(p))
    return path


@dataclass(frozen=True)
class CddFile:
    """The content of a cdd file: ``columns`` = d + 1, the rows as written, the 0-based
    linearity rows, and tripoly's metadata (labels, constraint names) if present."""

    representation: Literal["H", "V"]
    columns: int
    rows: tuple[Vector, ...]
    linearity: frozenset[int]
    labels: tuple[Hashable, ...] | None
    names: Mapping[int, str]
    irredundant: bool = False


def parse_cdd(text: str) -> CddFile:
    """Parse cdd ``.ine``/``.ext`` text, including the files ``scdd_gmp`` writes.

    Raises
    ------
    InvalidConfiguration
        For a malformed file or a floating-point (``real``) one.
    """
    rep: Literal["H", "V"] | None = None
    lin: list[int] = []
    chunks: dict[str, list[str]] = {"labels": [], "names": []}
    irredundant = False
    lines = text.splitlines()
    k = 0
    while k < len(lines) and lines[k].strip() != "begin":
        line = lines[k].strip()
        k += 1
        if line.startswith("* tripoly-"):
            key, _, payload = line[len("* tripoly-") :].partition(" ")
            irredundant = irredundant or key == "irredundant"
            if key in chunks:
                chunks[key].append(payload)
        elif line.startswith("*") or not line:
            continue
        elif line.startswith("H-representation"):
            rep = "H"
        elif line.startswith("V-representation"):
            rep = "V"
        elif line.startswith("linearity"):
            parts = line.split()[1:]
            lin = [int(t) - 1 for t in parts[1 : 1 + int(parts[0])]]
    if k == len(lines):
        raise InvalidConfiguration("cdd file has no 'begin' line")
    body: list[str] = []
    for line in lines[k + 1 :]:
        if line.strip() == "end":
            break
        if not line.lstrip().startswith("*"):
            body += line.split()
    else:
        raise InvalidConfiguration("cdd file has no 'end' line")
    if len(body) < 3:
        raise InvalidConfiguration("cdd file lacks the 'm n type' line after 'begin'")
    m, n, kind = int(body[0]), int(body[1]), body[2]
    if kind not in ("rational", "integer"):
        raise InvalidConfiguration(f"cdd number type {kind!r}: tripoly reads only exact files")
    memo: dict[str, Fraction] = {}  # files repeat few distinct numbers: parse each once
    entries = []
    for t in body[3:]:
        x = memo.get(t)
        if x is None:
            x = memo[t] = as_fraction(t, "cdd entry")
        entries.append(x)
    if len(entries) != m * n:
        raise InvalidConfiguration(f"cdd file declares {m}x{n} but has {len(entries)} entries")
    rows = tuple(tuple(entries[i * n : (i + 1) * n]) for i in range(m))
    labels = None
    if chunks["labels"]:
        labels = tuple(_decode_label(x) for x in json.loads("".join(chunks["labels"])))
        if len(labels) != n - 1:
            raise InvalidConfiguration(f"{len(labels)} tripoly labels for {n - 1} columns")
    names = {int(i): v for i, v in json.loads("".join(chunks["names"]) or "{}").items()}
    return CddFile(rep or "H", n, rows, frozenset(lin), labels, names, irredundant)


def _from_rows(
    rep: str,
    rows: Sequence[Sequence[Fraction]],
    lin: frozenset[int] | set[int],
    labels: Sequence[Hashable],
    names: Mapping[int, str],
    trusted: bool = False,
) -> Polytope:
    if rep == "H":
        cons = [
            Constraint(tuple(-a for a in r[1:]), r[0], i in lin, names.get(i)) for i, r in enumerate(rows)
        ]
        return Polytope.from_h(labels, cons, trusted=trusted)
    pts, rays, lines = [], [], []
    for i, r in enumerate(rows):
        if i in lin:
            lines.append(r[1:])
        elif r[0] == 0:
            rays.append(r[1:])
        else:
            pts.append(tuple(r[1:]) if r[0] == 1 else tuple(x / r[0] for x in r[1:]))
    return Polytope.from_v(labels, pts, rays, lines, trusted=trusted)


def from_cdd(text: str, labels: Sequence[Hashable] | None = None, *, trusted: bool = False) -> Polytope:
    """A polytope from cdd text; ``labels`` overrides the labels stored in the file.

    With ``trusted=True`` a file marked ``* tripoly-irredundant`` is taken as irredundant
    (no redundancy removal, see the module docstring); other files are read as usual.

    Examples
    --------
    >>> from polytopes.polytope import Polytope
    >>> sq = Polytope.from_v("xy", [(0, 0), (1, 0), (0, 1), (1, 1), ("1/2", "1/2")])
    >>> Q = from_cdd(to_ext(sq, vertices=True), trusted=True)
    >>> len(Q.vertices), Q.equals(sq)
    (4, True)
    """
    f = parse_cdd(text)
    labs = tuple(labels) if labels is not None else f.labels or tuple(range(f.columns - 1))
    if len(labs) != f.columns - 1:
        raise InvalidConfiguration(f"{len(labs)} labels for a cdd file with {f.columns - 1} coordinates")
    return _from_rows(f.representation, f.rows, f.linearity, labs, f.names, trusted and f.irredundant)


def read_cdd(
    path: str | Path, labels: Sequence[Hashable] | None = None, *, trusted: bool = False
) -> Polytope:
    """Read a ``.ine`` or ``.ext`` file (see :func:`from_cdd`)."""
    return from_cdd(Path(path).read_text(), labels, trusted=trusted)


# ------------------------------------------------------------------------------ polymake
def to_polymake_json(
    p: Polytope,
    rep: Literal["given", "H", "V"] = "given",
    *,
    irredundant: bool = False,
    vertices: bool = True,
) -> dict[str, Any]:
    """A polymake JSON object for P (schema in the module docstring).

    With ``irredundant=True`` the canonical :attr:`~Polytope.facets` are written as
    ``FACETS``/``AFFINE_HULL`` and, when ``vertices``, the vertices as
    ``VERTICES``/``LINEALITY_SPACE`` (polymake's irredundant properties) instead of the
    given rows; ``rep`` is then ignored.

    Examples
    --------
    >>> from polytopes.polytope import Constraint, Polytope
    >>> d = to_polymake_json(Polytope.from_h("x", [Constraint((1,), 1, name="top")]))
    >>> d["INEQUALITIES"], d["COORDINATE_LABELS"], d["INEQUALITY_LABELS"]
    ([['1', '-1']], ['inhomog_var', 'x'], ['top'])
    """
    rep = p.given if rep == "given" else rep
    data: dict[str, Any] = {
        "_ns": {"polymake": ["https://polymake.org", "4.0"]},
        "_type": "polytope::Polytope<Rational>",
    }
    names: dict[str, str] = {}
    if irredundant:
        fs = p.facets
        data["FACETS"] = [[_num(c.rhs), *(_num(-x) for x in c.coeffs)] for c in fs if not c.equality]
        data["AFFINE_HULL"] = [[_num(c.rhs), *(_num(-x) for x in c.coeffs)] for c in fs if c.equality]
        ordered = [c for c in fs if not c.equality] + [c for c in fs if c.equality]
        names = {str(k): c.name for k, c in enumerate(ordered) if c.name}
        if vertices and not p.is_empty():
            vrows, vlin = _v_rows(p, computed=True)
            data["VERTICES"] = [[_num(x) for x in r] for i, r in enumerate(vrows) if i not in vlin]
            data["LINEALITY_SPACE"] = [[_num(x) for x in vrows[i]] for i in vlin]
    elif rep == "H":
        rows, lin, nms = _h_rows(p, facets=False)
        lin_set = set(lin)
        data["INEQUALITIES"] = [[_num(x) for x in r] for i, r in enumerate(rows) if i not in lin_set]
        data["EQUATIONS"] = [[_num(x) for x in r] for i, r in enumerate(rows) if i in lin_set]
        order = [i for i in range(len(rows)) if i not in lin_set] + sorted(lin_set)
        names = {str(k): nms[i] for k, i in enumerate(order) if nms[i]}  # type: ignore[misc]
        ineq_names = [nms[i] or "" for i in range(len(rows)) if i not in lin_set]
        if any(ineq_names):
            data["INEQUALITY_LABELS"] = ineq_names
    else:
        vrows, vlin = _v_rows(p)
        data["POINTS"] = [[_num(x) for x in r] for i, r in enumerate(vrows) if i not in vlin]
        data["INPUT_LINEALITY"] = [[_num(x) for x in vrows[i]] for i in vlin]
    data["COORDINATE_LABELS"] = ["inhomog_var", *(str(lab) for lab in p.labels)]
    data["_tripoly"] = {
        "schema": "tripoly.polytope/1",
        "labels": [_encode_label(lab) for lab in p.labels],
        "names": names,
    }
    if irredundant:
        data["_tripoly"]["irredundant"] = True
    return data


def _matrix(value: Any, what: str) -> tuple[list[list[Fraction]], int | None]:
    """Rows of a polymake matrix (dense lists, or sparse ``{"i": "x"}`` rows with a final
    ``{"cols": n}``) and its column count when known."""
    if isinstance(value, dict):
        value = value.get("data", [])
    if not isinstance(value, list):
        raise InvalidConfiguration(f"polymake property {what} is not a matrix")
    cols = None
    for row in value:
        if isinstance(row, dict) and "cols" in row:
            cols = int(row["cols"])
    out: list[list[Fraction]] = []
    for row in value:
        if isinstance(row, dict):
            entries = {k: v for k, v in row.items() if k not in ("cols", "_dim")}
            if not entries and "cols" in row:
                continue
            width = int(row.get("_dim", cols if cols is not None else -1))
            if width < 0:
                raise InvalidConfiguration(f"polymake property {what} has a sparse row without a width")
            dense = [Fraction(0)] * width
            for k, v in entries.items():
                try:
                    dense[int(k)] = as_fraction(v, what)
                except (ValueError, IndexError):
                    raise InvalidConfiguration(f"polymake property {what}: bad sparse entry {k!r}") from None
            out.append(dense)
        elif isinstance(row, list):
            out.append([as_fraction(x, what) for x in row])
        else:
            raise InvalidConfiguration(f"polymake property {what} has a row {row!r}")
    if cols is None and out:
        cols = len(out[0])
    return out, cols


def _polymake_label(text: Any) -> Hashable:
    """``str(label)`` back to an int or a tuple of ints/strings when it reads as one."""
    import ast

    if not isinstance(text, str):
        return _decode_label(text)
    try:
        value = ast.literal_eval(text)
    except (ValueError, SyntaxError, MemoryError, RecursionError):
        return text

    def ok(v: Any) -> bool:
        return (
            (isinstance(v, int) and not isinstance(v, bool))
            or isinstance(v, str)
            or (isinstance(v, tuple) and all(ok(x) for x in v))
        )

    return value if ok(value) and not isinstance(value, str) else text


def from_polymake_json(data: Mapping[str, Any], *, trusted: bool = False) -> Polytope:
    """A polytope from :func:`to_polymake_json` output or a polymake JSON file's object.

    The input side is taken: ``INEQUALITIES`` and ``EQUATIONS``, else ``POINTS`` and
    ``INPUT_LINEALITY``, else the computed ``FACETS`` and ``AFFINE_HULL``, else ``VERTICES``
    and ``LINEALITY_SPACE`` (see the module docstring for files polymake rewrote).  With
    ``trusted=True`` the irredundant properties (``FACETS``/``AFFINE_HULL``,
    ``VERTICES``/``LINEALITY_SPACE``) are taken as they are, without redundancy removal;
    when the file has both, both sides are known at once (no enumeration at all).
    """
    extra = data.get("_tripoly", {})
    sides = (
        ("H", "INEQUALITIES", "EQUATIONS"),
        ("V", "POINTS", "INPUT_LINEALITY"),
        ("H", "FACETS", "AFFINE_HULL"),
        ("V", "VERTICES", "LINEALITY_SPACE"),
    )
    rep, main, other = next(
        ((r, a, b) for r, a, b in sides if a in data or (a == "INEQUALITIES" and b in data)), sides[0]
    )
    first, w1 = _matrix(data.get(main, []), main)
    second, w2 = _matrix(data.get(other, []), other)
    width = w1 if w1 is not None else w2
    if "labels" in extra:
        labels: tuple[Hashable, ...] = tuple(_decode_label(x) for x in extra["labels"])
    elif "COORDINATE_LABELS" in data:
        raw = list(data["COORDINATE_LABELS"])
        if raw and raw[0] == "inhomog_var" and (width is None or len(raw) == width):
            raw = raw[1:]
        labels = tuple(_polymake_label(x) for x in raw)
    elif width is not None:
        labels = tuple(range(width - 1))
    else:
        raise InvalidConfiguration("polymake object has no rows and no labels")
    if "names" in extra:
        names = {int(k): v for k, v in extra.get("names", {}).items()}
    else:
        tags = data.get("INEQUALITY_LABELS", []) if main == "INEQUALITIES" else []
        names = {i: t for i, t in enumerate(tags) if isinstance(t, str) and t}
    lin = set(range(len(first), len(first) + len(second)))
    trust = trusted and main in ("FACETS", "VERTICES")
    if rep == "H":
        P = _from_rows("H", first + second, lin, labels, names, trust)
        if trust and "VERTICES" in data:
            verts, _ = _matrix(data["VERTICES"], "VERTICES")
            lins, _ = _matrix(data.get("LINEALITY_SPACE", []), "LINEALITY_SPACE")
            vlin = set(range(len(verts), len(verts) + len(lins)))
            V = _from_rows("V", verts + lins, vlin, labels, {}, True)
            P._cache["vrep"] = V._cache["vrep"]
        return P
    if not first:
        raise InvalidConfiguration(f"polymake object has no {main} rows")
    return _from_rows("V", first + second, lin, labels, {}, trust)


def write_polymake_json(p: Polytope, path: str | Path, rep: Literal["given", "H", "V"] = "given") -> Path:
    """Write :func:`to_polymake_json` to ``path``."""
    path = Path(path)
    path.write_text(json.dumps(to_polymake_json(p, rep), indent=1))
    return path


def read_polymake_json(path: str | Path, *, trusted: bool = False) -> Polytope:
    """Read a JSON file written by :func:`write_polymake_json` (or polymake)."""
    try:
        data = json.loads(Path(path).read_text())
    except json.JSONDecodeError as exc:
        raise InvalidConfiguration(f"{path} is not JSON: {exc}") from None
    if not isinstance(data, dict):
        raise InvalidConfiguration(f"{path} does not hold a polymake object")
    return from_polymake_json(data, trusted=trusted)


# --------------------------------------------------------------------- by file extension
#: ``write_polytope`` / ``read_polytope`` formats by file extension.
EXPORT_FORMATS = {".ine": "ine", ".ext": "ext", ".json": "json", ".lp": "lp"}


def export_format(path: str | Path) -> str:
    """The format of ``path`` by its extension: ``"ine"``, ``"ext"``, ``"json"`` or ``"lp"``.

    Examples
    --------
    >>> export_format("p2.ext"), export_format("P.JSON")
    ('ext', 'json')
    >>> export_format("p.txt")
    Traceback (most recent call last):
    ...
    geometry.errors.InvalidConfiguration: cannot tell the format of 'p.txt': use .ine, .ext, .json or .lp
    """
    fmt = EXPORT_FORMATS.get(Path(path).suffix.lower())
    if fmt is None:
        raise InvalidConfiguration(f"cannot tell the format of {str(path)!r}: use .ine, .ext, .json or .lp")
    return fmt


def write_polytope(p: Polytope, path: str | Path, *, vertices: bool = True) -> Path:
    """Write the irredundant description of P in the format of ``path``'s extension.

    ``.ine``: the canonical facets and equations (:func:`to_ine` with ``facets=True``);
    ``.ext``: the vertices, rays and lines (:func:`to_ext` with ``vertices=True``);
    ``.json``: polymake ``FACETS``/``AFFINE_HULL`` and, when ``vertices``,
    ``VERTICES``/``LINEALITY_SPACE``; ``.lp``: CPLEX LP of the canonical facets with a
    zero objective (decimal where not integral, see :func:`to_lp`).  The exact files are
    marked irredundant, for :func:`read_polytope` with ``trusted=True``.

    Raises
    ------
    InvalidConfiguration
        For an unknown extension, an empty polytope written as ``.ext``, or a file that
        cannot be written.
    """
    fmt = export_format(path)
    path = Path(path)
    if fmt == "ine":
        text = to_ine(p, facets=True)
    elif fmt == "ext":
        text = to_ext(p, vertices=True)
    elif fmt == "json":
        text = json.dumps(to_polymake_json(p, irredundant=True, vertices=vertices), separators=(",", ":"))
    else:
        text = to_lp(Polytope.from_h(p.labels, p.facets), [0] * len(p.labels))
    try:
        path.write_text(text)
    except OSError as exc:
        raise InvalidConfiguration(f"cannot write {path}: {exc.strerror or exc}") from None
    return path


def read_polytope(
    path: str | Path, *, trusted: bool = False, labels: Sequence[Hashable] | None = None
) -> Polytope:
    """Read a ``.ine``, ``.ext`` or polymake ``.json`` file by its extension.

    ``trusted=True`` skips the redundancy removal when the file says it is irredundant
    (see the module docstring); ``labels`` overrides a cdd file's labels.

    Raises
    ------
    InvalidConfiguration
        For an unknown extension (``.lp`` is written, not read), a missing or malformed file.
    """
    fmt = export_format(path)
    if fmt == "lp":
        raise InvalidConfiguration("LP files are written, not read: use .ine, .ext or .json")
    try:
        if fmt == "json":
            return read_polymake_json(path, trusted=trusted)
        return read_cdd(path, labels, trusted=trusted)
    except OSError as exc:
        raise InvalidConfiguration(f"cannot read {path}: {exc.strerror or exc}") from None


# ------------------------------------------------------------------------- solver formats
def _decimal(x: Fraction, digits: int) -> str:
    if x.denominator == 1:
        return str(x.numerator)
    with localcontext() as ctx:
        ctx.prec = digits
        return str(Decimal(x.numerator) / Decimal(x.denominator))


def _objective(p: Polytope, objective: Mapping[Hashable, object] | Sequence[object]) -> Vector:
    from polytopes.polytope import _vector

    return _vector(objective, p.labels, "objective")


def to_lp(
    p: Polytope,
    objective: Mapping[Hashable, object] | Sequence[object],
    sense: Sense = "max",
    *,
    digits: int = 20,
) -> str:
    """CPLEX-LP text for ``sense objective.x`` over :attr:`~Polytope.constraints`.

    Variables are ``x0 .. x{d-1}`` (free), rows ``c0 ..``; comments map them to labels and
    constraint names.  Non-integer rationals are rounded to ``digits`` significant digits.

    Examples
    --------
    >>> from polytopes.polytope import Polytope, Constraint
    >>> p = Polytope.from_h("ab", [Constraint((1, 1), 1), Constraint((-1, 0), 0)])
    >>> print(to_lp(p, {"a": 1, "b": "1/3"}).split("Maximize")[1].strip())
    obj: x0 + 0.33333333333333333333 x1
    Subject To
     c0: x0 + x1 <= 1
     c1: - x0 <= 0
    Bounds
     x0 free
     x1 free
    End
    """
    c = _objective(p, objective)

    def expr(coeffs: Sequence[Fraction]) -> str:
        terms = []
        for j, a in enumerate(coeffs):
            if a:
                mag = "" if abs(a) == 1 else _decimal(abs(a), digits) + " "
                terms.append(f"{'-' if a < 0 else '+'} {mag}x{j}")
        text = " ".join(terms) or "0 x0"
        text = text[2:] if text.startswith("+ ") else text
        out, line = [], ""
        for tok in text.split(" "):  # LP lines must stay short: wrap between tokens
            if len(line) > 200 and tok in "+-":
                out.append(line)
                line = "  "
            line += tok if not line or line.endswith(" ") else " " + tok
        return "\n".join([*out, line])

    exact = all(x.denominator == 1 for x in c) and all(
        a.denominator == 1 for con in p.constraints for a in (*con.coeffs, con.rhs)
    )
    head = [f"\\ tripoly export: variables x0..x{len(c) - 1} are the coordinates labelled:"]
    head += [f"\\   x{j} = {lab!r}" for j, lab in enumerate(p.labels)]
    head += [f"\\   c{i} = {con.name}" for i, con in enumerate(p.constraints) if con.name]
    head.append(
        "\\ all coefficients are integers, written exactly"
        if exact
        else f"\\ LP format has no rationals: non-integers rounded to {digits} significant digits"
    )
    body = [("Maximize" if sense == "max" else "Minimize"), " obj: " + expr(c), "Subject To"]
    for i, con in enumerate(p.constraints):
        op = "=" if con.equality else "<="
        body.append(f" c{i}: {expr(con.coeffs)} {op} {_decimal(con.rhs, digits)}")
    body += ["Bounds", *(f" x{j} free" for j in range(len(c))), "End"]
    return "\n".join(head + body) + "\n"


def write_lp(
    p: Polytope,
    objective: Mapping[Hashable, object] | Sequence[object],
    path: str | Path,
    sense: Sense = "max",
    *,
    digits: int = 20,
) -> Path:
    """Write :func:`to_lp` to ``path``."""
    path = Path(path)
    path.write_text(to_lp(p, objective, sense, digits=digits))
    return path


def write_mps(
    p: Polytope,
    objective: Mapping[Hashable, object] | Sequence[object],
    path: str | Path,
    sense: Sense = "max",
) -> Path:
    """Write the LP as MPS through HiGHS; columns ``x<j>``, rows ``c<i>``, doubles."""
    import highspy

    lp, row_src, _, _ = highs_lp(p.constraints, _objective(p, objective), sense, bounds=False)
    lp.col_names_ = [f"x{j}" for j in range(len(p.labels))]
    lp.row_names_ = [f"c{i}" for i in row_src]
    h = highspy.Highs()
    h.setOptionValue("output_flag", False)
    path = Path(path)
    if h.passModel(lp) == highspy.HighsStatus.kError or (
        h.writeModel(str(path)) == highspy.HighsStatus.kError
    ):
        raise SolverFailed(f"HiGHS could not write the model to {path}")
    return path
