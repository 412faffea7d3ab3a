"""Run the TOPCOM binaries (Debian package ``topcom``, programs ``topcom-*``) for cross-checks.

The configuration is passed on stdin in homogeneous coordinates, ``[[x, y, 1], ...]``,
using :attr:`PointConfiguration.integer_points` (scaled and translated integer
coordinates: every count here is affinely invariant).  Tests that need TOPCOM use
:data:`requires_topcom` and are skipped cleanly when it is not installed.
"""

from __future__ import annotations

import shutil
import subprocess
import time

import pytest

from geometry.configuration import PointConfiguration

PROGRAMS = (
    "topcom-points2nalltriangs",
    "topcom-points2nallfinetriangs",
    "topcom-points2alltriangs",
    "topcom-points2ncircuits",
    "topcom-points2ncocircuits",
)


def available(program: str = "topcom-points2nalltriangs") -> bool:
    """Whether a TOPCOM program is on the PATH."""
    return shutil.which(program) is not None


requires_topcom = pytest.mark.skipif(not available(), reason="TOPCOM (topcom-*) is not installed")


def homogeneous(A: PointConfiguration) -> str:
    """The configuration as TOPCOM reads it: ``[[x_1,...,x_d,1],...]``."""
    rows = ("[" + ",".join(str(x) for x in (*p, 1)) + "]" for p in A.integer_points)
    return "[" + ",".join(rows) + "]\n"


def run(program: str, A: PointConfiguration, timeout: float = 600.0) -> tuple[str, float]:
    """Run ``program`` on ``A``; returns ``(stdout, wall seconds)``."""
    if not available(program):
        pytest.skip(f"{program} is not installed")
    t0 = time.perf_counter()
    proc = subprocess.run(
        [program],
        input=homogeneous(A),
        capture_output=True,
        text=True,
        timeout=timeout,
        check=False,
    )
    elapsed = time.perf_counter() - t0
    if proc.returncode != 0:
        raise RuntimeError(f"{program} failed with code {proc.returncode}: {proc.stderr[-500:]}")
    return proc.stdout, elapsed


def count(program: str, A: PointConfiguration, timeout: float = 600.0) -> int:
    """The number printed by a counting program (``points2n...``): the last integer line."""
    out, _ = run(program, A, timeout)
    lines = [ln.strip() for ln in out.splitlines() if ln.strip().isdigit()]
    if not lines:
        raise RuntimeError(f"{program} printed no count: {out[-500:]!r}")
    return int(lines[-1])


def n_triangulations(A: PointConfiguration, fine: bool = False) -> int:
    """TOPCOM's number of all (or all fine) triangulations."""
    return count("topcom-points2nallfinetriangs" if fine else "topcom-points2nalltriangs", A)
