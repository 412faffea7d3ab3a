"""The ``tripoly formulation`` and ``tripoly mwt`` commands.

``tripoly formulation {0,1,2,edge} CONFIG [--fine] [--json] [--write FILE.lp|.mps]``
prints the size of a formulation (``variables``, ``equations``, ``inequalities``) and can
write it for other solvers (HiGHS ``writeModel``; the objective is the weight, the
variables binary).

``tripoly mwt CONFIG [--objective ...] [--formulation 0|1|2|edge] [--lp-only] [--json]``
solves for an optimal triangulation (:func:`formulations.solve.solve`) and reports the
objective value, the triangulation (sorted simplices in lexicographic order), whether it
is proven optimal and how (``guarantee``), the LP relaxation and statistics.  Large
planar weight problems (``n > 40``, formulation unspecified or 2) go to the at-scale
solver :func:`formulations.mwt.solve_mwt` (skeleton heuristics, dynamic programming, LP
on the remaining faces) when it is installed.

The LP value is labelled by ``lp_source``: ``"solved"`` (an LP was solved; ``lp`` gives
its formulation, size and certificate level) or ``"implied"`` (no LP was solved;
``lp_theorem`` names the theorem, e.g. Yousefi-Young Prop. 4.1 when the skeleton and the
dynamic program decide everything).  ``--lp-only`` solves the relaxation and reports only
it (no triangulation).  The text output summarizes (``--limit``); ``--json`` is one line
with everything; ``seconds`` is the measured wall time of the solve, ``read_seconds`` that
of reading the input.

Examples
--------
>>> import argparse
>>> p = argparse.ArgumentParser(); sub = p.add_subparsers(dest="command")
>>> register(sub)
>>> a = p.parse_args(["mwt", "convex:6", "--objective", "cardinality", "--json"])
>>> a.objective, a.formulation, a.json
('cardinality', None, True)
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import sys
import time
from collections.abc import Sequence
from typing import Any, overload

import numpy as np

from formulations.objectives import OBJECTIVES
from geometry.errors import InvalidConfiguration

#: Planar weight instances with more points than this go to formulations.mwt.solve_mwt.
AT_SCALE_N = 40


def _positive_float(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        v = float("nan")
    if not (v > 0 and v != float("inf")):
        raise argparse.ArgumentTypeError(f"must be a positive number of seconds, got {text!r}")
    return v


def _positive_int(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        v = 0
    if v < 1:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {text!r}")
    return v


def register(subparsers: Any) -> None:
    """Add ``formulation`` and ``mwt`` to the ``tripoly`` command line."""
    from tripoly.cli import add_config_argument, add_limit_argument

    p = subparsers.add_parser(
        "formulation",
        help="size of a formulation (TI §2, KITT edge formulation); write it as .lp/.mps",
        description="Build Formulation 0, 1 or 2 of Tajima-Imai, or the edge formulation of "
        "Kyoda et al., and print its size.",
    )
    p.add_argument("which", choices=("0", "1", "2", "edge"), help="the formulation")
    add_config_argument(p)
    p.add_argument("--fine", action="store_true", help="spanning triangulations: empty simplices only")
    p.add_argument("--json", action="store_true", help="one line of JSON")
    p.add_argument(
        "--write", metavar="FILE", help="write the 0/1 program (weight objective) as FILE.lp or FILE.mps"
    )
    from tripoly.timelimit import add_max_seconds_argument

    add_max_seconds_argument(p)
    p.set_defaults(func=run_formulation)

    m = subparsers.add_parser(
        "mwt",
        help="optimal triangulation for a TI §3 objective (minimum weight by default)",
        description="Solve for an optimal (spanning) triangulation by LP/IP with HiGHS, with "
        "an exact or certified optimality proof.",
    )
    add_config_argument(m)
    m.add_argument("--objective", choices=OBJECTIVES, default="weight", help="default: weight")
    m.add_argument("--formulation", choices=("0", "1", "2", "edge"), default=None, help="default: 2")
    m.add_argument("--lp-only", action="store_true", help="solve the LP relaxation only")
    m.add_argument("--all", dest="fine", action="store_false", help="allow non-spanning triangulations")
    m.add_argument(
        "--angle", choices=("plane", "dihedral", "solid"), default=None, help="angle of --objective min-angle"
    )
    m.add_argument(
        "--time-limit",
        type=_positive_float,
        default=None,
        metavar="SECONDS",
        help="stop after this many seconds: exit code 3 when no proven optimum was reached",
    )
    m.add_argument(
        "--threads",
        type=_positive_int,
        default=None,
        help="threads (>= 1): HiGHS' threads, and at scale those of the parallel kernels (default: all cores)",
    )
    m.add_argument(
        "--no-scale", action="store_true", help="never route to formulations.mwt (the at-scale solver)"
    )
    m.add_argument(
        "--lmt",
        choices=("advanced", "edge"),
        default="advanced",
        help="at scale: 'advanced' (default) adds the triangle-level LMT rule after "
        "Yousefi-Young's edge-level rules (fewer faces with holes); 'edge': their rules only",
    )
    m.add_argument("--json", action="store_true", help="one line of JSON")
    add_limit_argument(m)
    m.set_defaults(func=run_mwt, fine=True)


def _at_scale_available() -> bool:
    try:
        return importlib.util.find_spec("formulations.mwt") is not None
    except ModuleNotFoundError:
        return False


def run_formulation(args: argparse.Namespace) -> int:
    """Handler of ``tripoly formulation``."""
    import time

    from formulations.model import write_model
    from formulations.solve import build_model, model_cost
    from tripoly.cli import config_from_args, print_json
    from tripoly.commands._limits import bounded

    A = config_from_args(args)
    fine = bool(args.fine) or args.which == "edge"
    t0 = time.perf_counter()

    def work() -> tuple[Any, dict[str, int], str | None]:
        model = build_model(A, args.which, fine)
        written = None
        if args.write:
            cost = model_cost(A, model, args.which, "weight")
            written = str(write_model(model, args.write, cost=cost.values, integer=True))
        return model.name, model.sizes(), written

    name, sizes, written = bounded(work, getattr(args, "max_seconds", None), f"formulation {args.which}")
    out: dict[str, Any] = {
        "formulation": args.which,
        "fine": fine,
        "variables": sizes["variables"],
        "equations": sizes["equations"],
        "inequalities": sizes["inequalities"],
        "nonzeros": sizes["nonzeros"],
        "name": name,
        "seconds": round(time.perf_counter() - t0, 3),
    }
    if written is not None:
        out["written"] = written
    if args.json:
        print_json(out)
    else:
        print(
            f"{name}: {out['variables']} variables, {out['equations']} equations, {out['inequalities']} inequalities, "
            f"{out['nonzeros']} nonzeros ({out['seconds']:g} s)"
        )
        if args.write:
            print(f"written to {out['written']}")
    return 0


def _json_safe(obj: Any) -> Any:
    from fractions import Fraction

    if isinstance(obj, dict):
        return {str(k): _json_safe(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_json_safe(v) for v in obj]
    if isinstance(obj, Fraction):
        return float(obj)
    if hasattr(obj, "item") and not isinstance(obj, str):
        try:
            return obj.item()
        except (TypeError, ValueError):
            return str(obj)
    if isinstance(obj, int | float | str | bool) or obj is None:
        return obj
    return str(obj)


def run_mwt(args: argparse.Namespace) -> int:
    """Handler of ``tripoly mwt``."""
    from tripoly.cli import UsageError, config_from_args, progress_for

    if args.limit < 0:
        raise UsageError(f"--limit must be >= 0, not {args.limit}")
    if args.formulation == "edge" and args.objective != "weight":
        raise UsageError("--formulation edge supports --objective weight only")
    if args.angle is not None and args.objective != "min-angle":
        raise UsageError("--angle goes with --objective min-angle")
    at_scale = (
        not args.no_scale
        and args.objective == "weight"
        and args.fine
        and args.formulation in (None, "2")
        and args.time_limit is None
        and _at_scale_available()
    )
    if at_scale:
        import formulations.mwt  # noqa: F401  (numba, scipy: not counted as reading)
    t_read = time.perf_counter()
    A: Any = _fast_points(args) if at_scale or str(args.config).endswith(".npy") else None
    if A is not None and (not at_scale or A.shape[0] <= AT_SCALE_N):
        from geometry.configuration import PointConfiguration

        A = PointConfiguration(A.tolist())
    if A is None:
        A = config_from_args(args)
    read_seconds = time.perf_counter() - t_read
    bar = progress_for(args, desc="mwt")
    route = isinstance(A, np.ndarray) or (at_scale and A.d == 2 and A.n > AT_SCALE_N)
    t_solve = time.perf_counter()
    with bar:
        if route:
            from formulations.mwt import solve_mwt

            bar.set_description("mwt (at scale)")
            out = solve_mwt(
                A,
                objective="weight",
                formulation=None,
                lp_only=args.lp_only,
                progress=lambda s: bar.set_postfix_str(s),
                triangles="array",
                threads=args.threads,
                lmt=args.lmt,
            )
            out = dict(out)
            out.setdefault("solver", "formulations.mwt.solve_mwt")
            # nothing is left to finish after the output: python -m tripoly may end the
            # process without the interpreter's shutdown (tripoly.cli.main, exit_fast)
            args.exit_fast = True
        else:
            from formulations.solve import solve

            bar.set_postfix_str("solving")
            res = solve(
                A,
                formulation=args.formulation or 2,
                objective=args.objective,
                fine=args.fine,
                lp_only=args.lp_only,
                time_limit=args.time_limit,
                threads=args.threads,
                angle=args.angle,
            )
            out = res.to_json()
            out["solver"] = "formulations.solve.solve"
            _label_general_lp(out, args.lp_only)
    out["seconds"] = round(time.perf_counter() - t_solve, 4)
    out["read_seconds"] = round(read_seconds, 4)
    tri = out.pop("triangulation", None)
    out = _json_safe(out)
    # a time limit that ended the run before a proven optimum: exit code 3 (as polytope --max-seconds)
    code = 3 if args.time_limit is not None and not args.lp_only and not out.get("optimal") else 0
    if code:
        print(
            f"tripoly: time limit of {args.time_limit:g} s reached before a proven optimum", file=sys.stderr
        )
    if args.json:
        _print_json_streamed(out, tri)
        return code
    out["triangulation"] = tri
    _print_mwt(out, args.limit)
    return code


def _fast_points(args: argparse.Namespace) -> np.ndarray | None:
    """The points of an integer point file as an int64 array
    (:func:`formulations.mwt.points_io.read_integer_points`), or ``None`` (then the exact
    general reader runs: rationals, names, TOPCOM, ``--from``/``--floats``)."""
    import os

    from formulations.mwt.points_io import read_integer_points

    spec = str(args.config)
    if getattr(args, "input_format", None) or getattr(args, "floats", False) or not os.path.isfile(spec):
        if spec.endswith(".npy") and not os.path.isfile(spec):
            raise InvalidConfiguration(f"{spec}: no such file")
        return None
    got = read_integer_points(spec)
    if got is None:
        if spec.endswith(".npy"):
            raise InvalidConfiguration(f"{spec}: the .npy array holds non-integral coordinates")
        return None
    return got[0]


def _print_json_streamed(out: dict[str, Any], tri: Any) -> None:
    """One line of JSON, the triangulation (an array of millions of rows) written in chunks."""
    from formulations.mwt.points_io import write_triangles
    from tripoly.cli import print_json

    if tri is None or isinstance(tri, list):
        out["triangulation"] = tri
        print_json(out)
        return
    head = json.dumps(out)
    sys.stdout.write(head[:-1] + (', "triangulation": [' if len(out) else '"triangulation": ['))
    write_triangles(sys.stdout, tri)
    sys.stdout.write("]}\n")


def _label_general_lp(out: dict[str, Any], lp_only: bool) -> None:
    """``lp_source`` and ``lp`` for :func:`formulations.solve.solve`'s answer; with
    ``--lp-only`` only the relaxation is reported."""
    st = out.get("statistics") or {}
    if out.get("lp_value") is not None:
        out["lp_source"] = "solved"
        out["lp"] = {
            "formulation": f"formulation {out.get('formulation')}",
            "columns": st.get("columns"),
            "rows": st.get("rows"),
            "certificate": out.get("lp_guarantee"),
        }
    else:
        out["lp_source"] = "none"
    if lp_only:
        out.update(
            mode="lp-relaxation", weight=None, weight_exact=None, value=None, triangulation=None, optimal=None
        )
        out["guarantee"] = (
            f"LP relaxation only (no triangulation is reported); LP value: {out.get('lp_guarantee')}"
        )


class _Lines(Sequence[str]):
    """The simplices as text lines, formatted only when printed (millions of them)."""

    def __init__(self, items: Any) -> None:
        self.items = items

    def __len__(self) -> int:
        return len(self.items)

    @overload
    def __getitem__(self, i: int) -> str: ...
    @overload
    def __getitem__(self, i: slice) -> list[str]: ...
    def __getitem__(self, i: int | slice) -> str | list[str]:
        if isinstance(i, slice):
            return [json.dumps(t) for t in np.asarray(self.items[i]).tolist()]
        return json.dumps(np.asarray(self.items[i]).tolist())


def _print_mwt(out: dict[str, Any], limit: int) -> None:
    """The text summary of ``tripoly mwt`` (at most ``limit`` simplices listed)."""
    from tripoly.cli import print_items

    value = out.get("weight", out.get("value"))
    if out.get("mode") == "lp-relaxation":
        print(f"objective: {out.get('objective')}  LP relaxation only (no triangulation)")
    else:
        print(f"objective: {out.get('objective')}  value: {value}")
        level = out.get("guarantee_level")
        print(f"optimal: {out.get('optimal')}" + (f" ({level})" if level else ""))
    print(f"guarantee: {out.get('guarantee')}")
    lp = out.get("lp") or {}
    src = out.get("lp_source")
    line = f"LP relaxation: {out.get('lp_value')}  integral: {out.get('lp_integral')}"
    if out.get("lp_value_bounds"):
        lo, hi = out["lp_value_bounds"]
        line += f"  in [{lo!r}, {hi!r}]"
    print(line)
    if src == "implied":
        print(f"  implied, no LP solved: {out.get('lp_theorem')}")
    elif src == "solved":
        print(
            f"  solved: {lp.get('formulation')}; {lp.get('columns')} columns, {lp.get('rows')} rows, "
            f"certificate {lp.get('certificate')}"
        )
    elif src is not None:
        print(f"  {src}: {out.get('lp_note', '')}".rstrip(": "))
    if "candidate_edges" in out:
        print(
            f"n = {out.get('n')}: {out['candidate_edges']} candidate edges, {out.get('fixed_in_total')} fixed "
            f"in, {out.get('undetermined_edges')} undetermined; faces: {out.get('faces_simple')} simple, "
            f"{out.get('faces_with_holes')} with holes"
        )
    tri = out.get("triangulation")
    if tri is not None:
        print(f"triangulation ({len(tri)} simplices):")
        print_items(_Lines(tri), limit, "simplices")
    print(f"seconds: {out.get('seconds')} (reading {out.get('read_seconds')})")
