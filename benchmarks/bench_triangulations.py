"""Benchmark: counting and listing all / fine triangulations, tripoly against TOPCOM.

Run ``.venv/bin/python benchmarks/bench_triangulations.py [--repeat K] [--only NAME]
[--big] [--topcom-timeout S]``.  Every measurement runs in a fresh process (so every
in-memory cache of tripoly is cold; numba's compiled kernels come from its disk cache,
as in any second run), timed inside the process for tripoly and as the wall time of the
subprocess for TOPCOM (start-up included); CPU times too (``time.process_time`` around
the call for tripoly, user + system time from GNU time for TOPCOM), which are what to
compare on a loaded machine.  What the numbers include: TOPCOM's are whole processes
(its fixed cost, measured on a single triangle, is printed first: a few ms); tripoly's
"cpu" is the call alone (configuration built, interpreter and imports done), its
"process cpu" the whole process (Python start, numpy/numba imports: about 0.3-1 s that a
long-lived session pays once).  The ratio compares tripoly's call with TOPCOM's process.
The peak memory of each process (maximum resident set size, from GNU time) is recorded
next to the times.  Best of ``K`` runs for the times, largest peak.

- counting: ``count_triangulations(A)`` vs ``topcom-points2nalltriangs``, and the fine
  variants vs ``topcom-points2nallfinetriangs``;
- listing: ``list(triangulations(A))`` (``Triangulation`` objects) vs
  ``topcom-points2alltriangs`` (which prints every triangulation).

The numbers must agree.  The script prints the ratio tripoly / TOPCOM per row (goal:
<= 1 for counting, <= 3 for listing) and the load average before and after: the
machine may be shared.  ``--big`` adds the fine triangulations of the 6x6, 6x7 and 7x7
grids (tripoly only; TOPCOM would list 10^14 and more triangulations one by one).
"""

from __future__ import annotations

import argparse
import json
import os
import random
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

from topcom import available, homogeneous  # noqa: E402  (tests/topcom.py)

from geometry.configuration import PointConfiguration  # noqa: E402
from geometry.named import by_name  # noqa: E402


def _random_planar() -> PointConfiguration:
    rng = random.Random(1)
    return PointConfiguration([[rng.randint(0, 1000), rng.randint(0, 1000)] for _ in range(12)])


def _random_spatial() -> PointConfiguration:
    rng = random.Random(1)
    return PointConfiguration([[rng.randint(0, 1000) for _ in range(3)] for _ in range(10)])


def _named(spec: str) -> Callable[[], PointConfiguration]:
    return lambda: by_name(spec)


# name -> (builder, tasks); tasks among "all", "fine", "list"
CONFIGURATIONS: dict[str, tuple[Callable[[], PointConfiguration], tuple[str, ...]]] = {
    "12 random planar points": (_random_planar, ("all", "fine", "list")),
    "3x4 grid": (_named("grid:3x4"), ("all", "fine", "list")),
    "10 random points in R^3": (_random_spatial, ("all", "fine", "list")),
    "3x2x2 grid (R^3)": (_named("grid:3x2x2"), ("all", "list")),
    "4x4 grid": (_named("grid:4x4"), ("all", "fine")),
    "Δ2×Δ2": (_named("simplex-product:2:2"), ("all", "list")),
    "Δ3×Δ2": (_named("simplex-product:3:2"), ("all",)),
    "Δ4×Δ2": (_named("simplex-product:4:2"), ("all",)),
    "Δ3×Δ3": (_named("simplex-product:3:3"), ("all",)),
    "4-cube": (_named("cube:4"), ("all",)),
}
BIG: dict[str, tuple[Callable[[], PointConfiguration], tuple[str, ...]]] = {
    "6x6 grid": (_named("grid:6x6"), ("fine",)),
    "6x7 grid": (_named("grid:6x7"), ("fine",)),
    "7x7 grid": (_named("grid:7x7"), ("fine",)),
}
PROGRAMS = {
    "all": "topcom-points2nalltriangs",
    "fine": "topcom-points2nallfinetriangs",
    "list": "topcom-points2alltriangs",
}


def child(name: str, task: str) -> None:
    """Run one tripoly measurement and print ``{"value", "seconds", "cpu"}`` (JSON)."""
    from geometry.enumeration import count_triangulations, triangulations

    builder, _ = {**CONFIGURATIONS, **BIG}[name]
    A = builder()
    t0, c0 = time.perf_counter(), time.process_time()
    if task == "list":
        value = sum(1 for _ in triangulations(A))
    else:
        value = count_triangulations(A, fine=task == "fine")
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    print(json.dumps({"value": value, "seconds": wall, "cpu": cpu}))


def _popen(cmd: list[str], **kw: object) -> tuple[subprocess.Popen[bytes], Path]:
    """Start ``cmd`` under GNU time (peak RSS in kB, user and system seconds, to a file).

    A process forked from this Python process would report at least this process's own
    size (Linux keeps the pre-``exec`` peak), so the measured program is the grandchild of
    the small ``time`` process; ``time`` reports the peak of its waited-for descendants.
    """
    fd, name = tempfile.mkstemp(suffix=".rss")
    os.close(fd)
    full = ["/usr/bin/time", "-f", "%M %U %S", "-o", name, *cmd]
    return subprocess.Popen(full, **kw), Path(name)  # type: ignore[call-overload]


def _wait(proc: subprocess.Popen[bytes], rss: Path) -> tuple[int, float, float]:
    """Reap ``proc``: ``(exit code, peak RSS in MB, CPU seconds user + system)``."""
    code = proc.wait()
    text = rss.read_text().strip().splitlines()
    rss.unlink()
    fields = text[-1].split() if text else []
    if len(fields) != 3:
        return code, float("nan"), float("nan")
    return code, float(fields[0]) / 1024, float(fields[1]) + float(fields[2])


Run = tuple[int | None, float, float, float]
"""``(value, wall seconds, CPU seconds, peak MB)``; value ``None`` on failure or timeout."""


def run_tripoly(name: str, task: str, timeout: float) -> tuple[Run, float, float]:
    """One tripoly run in a fresh process: the times taken inside it around the call, and
    the wall and CPU time of the whole process (interpreter start, imports and the
    configuration's construction included), the measure comparable to TOPCOM's."""
    cmd = ["timeout", str(timeout), sys.executable, __file__, "--child", name, task]
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    t0 = time.perf_counter()
    proc, rss = _popen(cmd, stdout=subprocess.PIPE, env=env)
    assert proc.stdout is not None
    out = proc.stdout.read()
    code, peak, proc_cpu = _wait(proc, rss)
    proc_wall = time.perf_counter() - t0
    if code != 0:
        return (None, float("inf"), float("inf"), peak), proc_wall, proc_cpu
    result = json.loads(out.decode().strip().splitlines()[-1])
    run = int(result["value"]), float(result["seconds"]), float(result["cpu"]), peak
    return run, proc_wall, proc_cpu


def run_topcom(A: PointConfiguration, task: str, timeout: float) -> Run:
    """One TOPCOM run: wall time of the subprocess, its CPU time from GNU time."""
    t0 = time.perf_counter()
    proc, rss = _popen(
        ["timeout", str(timeout), PROGRAMS[task]],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
    )
    assert proc.stdin is not None and proc.stdout is not None
    proc.stdin.write(homogeneous(A).encode())
    proc.stdin.close()
    if task == "list":
        lines = 0
        for line in proc.stdout:
            lines += b":=" in line
        value: int | None = lines
    else:
        out = proc.stdout.read()
        digits = [ln.strip() for ln in out.decode().splitlines() if ln.strip().isdigit()]
        value = int(digits[-1]) if digits else None
    code, peak, cpu = _wait(proc, rss)
    seconds = time.perf_counter() - t0
    if code != 0:
        return None, seconds, cpu, peak
    return value, seconds, cpu, peak


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--repeat", type=int, default=3, help="runs per measurement (best is kept)")
    parser.add_argument("--only", action="append", help="run only these configurations (repeatable)")
    parser.add_argument("--big", action="store_true", help="add the 6x6 and 7x7 grids (tripoly only)")
    parser.add_argument("--topcom-timeout", type=float, default=600.0, help="seconds per TOPCOM run")
    parser.add_argument("--timeout", type=float, default=900.0, help="seconds per tripoly run")
    parser.add_argument("--json", help="also write the rows to this file")
    parser.add_argument("--child", nargs=2, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        child(*args.child)
        return
    if not available():
        raise SystemExit("TOPCOM (topcom-points2nalltriangs) is not installed")
    table = {**CONFIGURATIONS, **(BIG if args.big else {})}
    names = [n for n in table if not args.only or n in args.only]
    load0 = os.getloadavg()
    print(f"load average at start: {load0[0]:.2f} {load0[1]:.2f} {load0[2]:.2f}", flush=True)
    start = [run_topcom(by_name("simplex:2"), "all", args.topcom_timeout) for _ in range(args.repeat)]
    print(
        f"TOPCOM's fixed cost (one triangle): {min(r[1] for r in start):.3f} s "
        f"(cpu {min(r[2] for r in start):.3f}), {max(r[3] for r in start):.1f} MB",
        flush=True,
    )
    rows: list[dict[str, object]] = []
    ratios: list[tuple[float, str]] = []
    for name in names:
        builder, tasks = table[name]
        A = builder()
        for task in tasks:
            runs = [run_tripoly(name, task, args.timeout) for _ in range(args.repeat)]
            ours = [r[0] for r in runs]
            n_ours = ours[0][0]
            t_ours, c_ours, m_ours = min(r[1] for r in ours), min(r[2] for r in ours), max(r[3] for r in ours)
            pw_ours, pc_ours = min(r[1] for r in runs), min(r[2] for r in runs)
            theirs = (
                [] if name in BIG else [run_topcom(A, task, args.topcom_timeout) for _ in range(args.repeat)]
            )
            n_theirs = theirs[0][0] if theirs else None
            if n_theirs is not None and n_ours != n_theirs:
                raise SystemExit(f"{name}, {task}: tripoly {n_ours} != TOPCOM {n_theirs}")
            row: dict[str, object] = {
                "configuration": name,
                "task": task,
                "count": n_ours,
                "tripoly_s": t_ours,
                "tripoly_cpu_s": c_ours,
                "tripoly_process_s": pw_ours,
                "tripoly_process_cpu_s": pc_ours,
                "tripoly_MB": m_ours,
            }
            if n_theirs is None:
                other = "TOPCOM not run" if not theirs else f"TOPCOM > {args.topcom_timeout:.0f} s"
                ratio = ""
            else:
                t_theirs, c_theirs = min(r[1] for r in theirs), min(r[2] for r in theirs)
                m_theirs = max(r[3] for r in theirs)
                row.update(topcom_s=t_theirs, topcom_cpu_s=c_theirs, topcom_MB=m_theirs)
                other = f"TOPCOM {t_theirs:8.3f} s (cpu {c_theirs:8.3f}) {m_theirs:7.1f} MB"
                ratio = f"ratio cpu {c_ours / max(c_theirs, 0.01):5.2f} (process {pc_ours / max(c_theirs, 0.01):5.2f})"
                if task != "list":
                    ratios.append((c_ours / max(c_theirs, 0.01), name))
            rows.append(row)
            print(
                f"{name:24s} {task:5s} {n_ours!s:>22s}   tripoly {t_ours:8.3f} s (cpu {c_ours:8.3f}) "
                f"{m_ours:7.1f} MB, process cpu {pc_ours:7.3f}   {other}   {ratio}",
                flush=True,
            )
    load1 = os.getloadavg()
    print(f"load average at end: {load1[0]:.2f} {load1[1]:.2f} {load1[2]:.2f}")
    if ratios:
        worst, where = max(ratios)
        print(f"worst counting CPU ratio tripoly / TOPCOM: {worst:.2f} ({where}, goal <= 1)")
    if args.json:
        Path(args.json).write_text(json.dumps({"load": [load0, load1], "rows": rows}) + "\n")


if __name__ == "__main__":
    main()
