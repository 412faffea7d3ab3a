"""``tripoly plot``: draw a configuration, a triangulation or a fractional point to a file.

``tripoly plot CONFIG [--triangulation FILE | --vertex FILE] -o OUT.png|svg|pdf``

- no file: the points (:func:`tripoly.plotting.plot_configuration`);
- ``--triangulation FILE``: a triangulation, planar (:func:`~tripoly.plotting.plot_triangulation`)
  or in R^3 (:func:`~tripoly.plotting.plot_tetrahedralization`).  FILE is JSON: a list of
  simplices ``[[0, 1, 2], ...]``, the output of ``tripoly mwt --json`` (its
  ``"triangulation"``), or of ``tripoly triangulations --json`` (``--index K`` picks the
  K-th, default 1);
- ``--vertex FILE``: a fractional point (:func:`~tripoly.plotting.plot_fractional`).  FILE is
  JSON: ``{"0,1,4": "1/2", ...}`` (keys ``"i,j,k"`` or ``"[i,j,k]"``), a list of pairs
  ``[[[0, 1, 4], "1/2"], ...]`` (the certificates' sparse vectors), a certificate (its
  witness' ``vertex``, ``point`` or ``fractional_vertex``), or the output of ``tripoly
  polytope --json`` (its ``fractional_vertices``, ``--index K``).

Labels are written up to 50 points unless ``--labels`` / ``--no-labels``; point size and
line width shrink with the number of points unless ``--point-size`` / ``--line-width``.

Examples
--------
>>> parse_label("0,1,4"), parse_label("[2, 11, 13]"), parse_label([3, 1, 2])
((0, 1, 4), (2, 11, 13), (1, 2, 3))
>>> parse_vector({"0,1": "1/2", "1,2": 1})
{(0, 1): Fraction(1, 2), (1, 2): Fraction(1, 1)}
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from fractions import Fraction
from pathlib import Path
from typing import Any

from geometry.errors import InvalidConfiguration

FORMATS = ("png", "svg", "pdf")

DESCRIPTION = """\
Draw a configuration (no FILE), a triangulation (--triangulation FILE; planar, or in R^3)
or a fractional point (--vertex FILE) to OUT.png, OUT.svg or OUT.pdf.

--triangulation FILE: JSON, a list of simplices [[0, 1, 2], ...], or the output of
  'tripoly mwt --json' or of 'tripoly triangulations --json' (--index K picks the K-th).
--vertex FILE: JSON, {"0,1,4": "1/2", ...}, a list of pairs [[[0, 1, 4], "1/2"], ...], a
  certificate (its witness' vertex or point), or the output of 'tripoly polytope --json'
  (its fractional vertices, --index K).

Point indices are written up to 50 points (--labels / --no-labels to choose); point size
and line width shrink with the number of points unless --point-size / --line-width.
Exit codes: 0 written; 2 bad input (file, option, index); 3 --max-seconds reached."""


def register(sub: Any) -> None:
    """Add ``tripoly plot``."""
    from tripoly.cli import add_config_argument
    from tripoly.timelimit import add_max_seconds_argument

    p = sub.add_parser(
        "plot",
        help="draw a configuration, a triangulation or a fractional point to PNG/SVG/PDF",
        description=DESCRIPTION,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    add_config_argument(p)
    what = p.add_mutually_exclusive_group()
    what.add_argument("--triangulation", metavar="FILE", help="JSON simplices to draw ('-' for stdin)")
    what.add_argument("--vertex", metavar="FILE", help="JSON fractional point to draw ('-' for stdin)")
    p.add_argument(
        "--index", type=int, default=1, metavar="K", help="the K-th of several in FILE (1-based, default 1)"
    )
    p.add_argument(
        "-o", "--output", required=True, metavar="OUT", help="the figure: OUT.png, OUT.svg or OUT.pdf"
    )
    lab = p.add_mutually_exclusive_group()
    lab.add_argument(
        "--labels", dest="labels", action="store_const", const=True, default=None,
        help="write the point indices (default: only up to 50 points)",
    )  # fmt: skip
    lab.add_argument("--no-labels", dest="labels", action="store_const", const=False, help="no point indices")
    p.add_argument(
        "--point-size", type=float, default=None, metavar="S", help="marker area in pt^2 (default: automatic)"
    )
    p.add_argument(
        "--line-width", type=float, default=None, metavar="W", help="line width in pt (default: automatic)"
    )
    p.add_argument(
        "--size",
        type=float,
        default=None,
        metavar="INCHES",
        help="figure size (default 4.5, more for many points)",
    )
    p.add_argument("--dpi", type=int, default=150, help="resolution of PNG output (default 150)")
    p.add_argument("--title", default=None, help="figure title (default: the configuration's name)")
    p.add_argument("--hull", action="store_true", help="draw the boundary of the convex hull (planar)")
    p.add_argument("--json", action="store_true", help="print what was written as one line of JSON")
    add_max_seconds_argument(p)
    p.set_defaults(func=run)


def parse_label(raw: Any) -> tuple[int, ...]:
    """A coordinate label ``"0,1,4"``, ``"[0,1,4]"``, ``"(0, 1, 4)"`` or ``[0, 1, 4]`` as a sorted tuple."""
    try:
        if isinstance(raw, str):
            text = raw.strip().lstrip("x").strip("[]() ")
            items = [int(v) for v in text.replace(" ", "").split(",") if v != ""]
        else:
            items = [int(v) for v in raw]
    except (TypeError, ValueError):
        raise InvalidConfiguration(f'bad coordinate label {raw!r}: use point indices like "0,1,4"') from None
    if not items:
        raise InvalidConfiguration(f"empty coordinate label {raw!r}")
    return tuple(sorted(items))


def _number(raw: Any, where: str) -> Fraction:
    if isinstance(raw, bool):
        raise InvalidConfiguration(f"{where}: {raw!r} is not a number")
    try:
        return Fraction(str(raw)) if not isinstance(raw, int | Fraction) else Fraction(raw)
    except (TypeError, ValueError, ZeroDivisionError):
        raise InvalidConfiguration(f"{where}: {raw!r} is not a number") from None


def parse_vector(data: Any) -> dict[tuple[int, ...], Fraction]:
    """``{label: value}`` from a JSON object or a list of ``[label, value]`` pairs (values exact)."""
    if isinstance(data, dict):
        pairs = list(data.items())
    elif isinstance(data, list) and all(isinstance(e, list) and len(e) == 2 for e in data):
        pairs = [(e[0], e[1]) for e in data]
    else:
        raise InvalidConfiguration('a point is {"0,1,4": "1/2", ...} or [[[0, 1, 4], "1/2"], ...]')
    out: dict[tuple[int, ...], Fraction] = {}
    for k, v in pairs:
        lab = parse_label(k)
        out[lab] = out.get(lab, Fraction(0)) + _number(v, f"x{list(lab)}")
    return out


def _read_json(path: str, what: str) -> Any:
    try:
        text = sys.stdin.read() if path == "-" else Path(path).read_text()
    except OSError as e:
        raise InvalidConfiguration(f"{what} {path}: {e.strerror or e}") from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as e:
        raise InvalidConfiguration(f"{what} {path}: not JSON ({e.msg}, line {e.lineno})") from None


def _pick(items: list[Any], index: int, what: str) -> Any:
    if not items:
        raise InvalidConfiguration(f"the file holds no {what}")
    if not 1 <= index <= len(items):
        raise InvalidConfiguration(f"--index {index}: the file holds {len(items)} {what} (1..{len(items)})")
    return items[index - 1]


def read_triangulation(path: str, index: int = 1) -> list[tuple[int, ...]]:
    """The simplices of a triangulation file (see the module docstring)."""
    data = _read_json(path, "triangulation")
    if isinstance(data, dict):
        if isinstance(data.get("triangulations"), list):
            data = _pick(data["triangulations"], index, "triangulations")
        else:
            for key in ("triangulation", "simplices", "triangles"):
                if isinstance(data.get(key), list):
                    data = data[key]
                    break
            else:
                raise InvalidConfiguration(
                    f"triangulation {path}: no 'triangulation', 'triangulations' or 'simplices' in the JSON object"
                )
    if not isinstance(data, list) or not all(isinstance(s, list) for s in data):
        raise InvalidConfiguration(f"triangulation {path}: expected a list of simplices [[0, 1, 2], ...]")
    return [parse_label(s) for s in data]


def read_vertex(path: str, index: int = 1) -> dict[tuple[int, ...], Fraction]:
    """The point of a vertex file (see the module docstring)."""
    data = _read_json(path, "vertex")
    if isinstance(data, dict) and isinstance(data.get("witness"), dict):  # a certificate
        w = data["witness"]
        key = next((k for k in ("vertex", "point", "fractional_vertex") if k in w), None)
        if key is None:
            raise InvalidConfiguration(f"vertex {path}: the certificate's witness holds no vertex or point")
        data = w[key]
    elif (
        isinstance(data, dict) and "fractional_vertices" in data and "coordinates" in data
    ):  # polytope --json
        v = _pick(data["fractional_vertices"], index, "fractional vertices")
        labels = data["coordinates"]
        if len(v) != len(labels):
            raise InvalidConfiguration(f"vertex {path}: {len(v)} values for {len(labels)} coordinates")
        data = [[lab, x] for lab, x in zip(labels, v, strict=True)]
    return {lab: x for lab, x in parse_vector(data).items() if x != 0}


def run(args: argparse.Namespace) -> int:
    """Handler of ``tripoly plot``."""
    from tripoly.cli import config_from_args, print_json
    from tripoly.commands._limits import bounded

    out = Path(args.output)
    fmt = out.suffix.lower().lstrip(".")
    if fmt not in FORMATS:
        raise InvalidConfiguration(f"-o {args.output}: the figure must end in .png, .svg or .pdf")
    if not out.parent.is_dir():
        raise InvalidConfiguration(f"-o {args.output}: no directory {out.parent}")
    for name, v in (
        ("--point-size", args.point_size),
        ("--line-width", args.line_width),
        ("--size", args.size),
    ):
        if v is not None and not v >= 0:
            raise InvalidConfiguration(f"{name} must be >= 0, not {v:g}")
    A = config_from_args(args)
    tri = read_triangulation(args.triangulation, args.index) if args.triangulation else None
    vertex = read_vertex(args.vertex, args.index) if args.vertex else None
    t0 = time.perf_counter()

    def work() -> dict[str, Any]:
        return draw(A, out, fmt, args, tri, vertex)

    info = bounded(work, args.max_seconds, "tripoly plot")
    info["seconds"] = round(time.perf_counter() - t0, 3)
    if args.json:
        print_json(info)
    else:
        if info["kind"] == "triangulation":
            what = f"{info['simplices']} simplices"
        elif info["kind"] == "vertex":
            what = f"a point with {info['support']} nonzero coordinates"
        else:
            what = "the points"
        hint = "" if info["labels"] or args.labels is False else " (labels off above 50 points: --labels)"
        print(f"wrote {out}: {what} on {A.n} points{hint}")
    return 0


def draw(
    A: Any,
    out: Path,
    fmt: str,
    args: argparse.Namespace,
    tri: list[tuple[int, ...]] | None,
    vertex: dict[tuple[int, ...], Fraction] | None,
) -> dict[str, Any]:
    """Draw and save; returns the JSON report."""
    from tripoly import plotting

    labels, point_size, line_width = plotting.auto_style(A.n, args.labels, args.point_size, args.line_width)
    size = args.size if args.size is not None else (4.5 if A.n <= 200 else 8.0)
    style = {"labels": labels, "point_size": point_size, "line_width": line_width, "title": args.title}
    from matplotlib.figure import Figure

    fig = Figure(figsize=(size, size), layout="constrained")
    info: dict[str, Any] = {"written": str(out), "format": fmt, "points": A.n, "labels": labels,
                            "point_size": round(point_size, 3), "line_width": round(line_width, 3)}  # fmt: skip
    if tri is not None:
        info.update(kind="triangulation", simplices=len(tri))
        if A.d == 3:
            ax3 = fig.add_subplot(projection="3d")
            plotting.plot_tetrahedralization(A, tri, ax=ax3, **style)
        else:
            plotting.plot_triangulation(A, tri, ax=fig.add_subplot(), **style)
            if args.hull:
                _hull(fig, A, line_width)
    elif vertex is not None:
        info.update(kind="vertex", support=len(vertex))
        plotting.plot_fractional(A, vertex, ax=fig.add_subplot(), hull=args.hull, **style)
    else:
        info.update(kind="configuration")
        plotting.plot_configuration(A, ax=fig.add_subplot(), hull=args.hull, **style)
    try:
        fig.savefig(out, format=fmt, dpi=args.dpi)
    except OSError as e:
        raise InvalidConfiguration(f"-o {out}: {e.strerror or e}") from None
    return info


def _hull(fig: Any, A: Any, line_width: float) -> None:
    import numpy as np

    from tripoly.plotting._base import _draw_hull

    xy = np.array([[float(c) for c in p] for p in A.points], dtype=float)
    _draw_hull(fig.axes[0], A, xy, line_width)
