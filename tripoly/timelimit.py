"""Run work in a forked child process with a wall-clock limit (``--max-seconds``, exit code 3).

Every command that can run long takes ``--max-seconds S`` (:func:`add_max_seconds_argument`)
and runs its work through :func:`run_limited`; on timeout :class:`TimeLimitReached` is raised,
which :func:`tripoly.cli.main` turns into exit code 3 with a one-line message.
"""

from __future__ import annotations

import argparse
from typing import Any

from geometry.errors import EnumerationTimeout

#: Raised when the limit is reached (the class that :func:`run_limited` raises).
TimeLimitReached = EnumerationTimeout


def add_max_seconds_argument(parser: argparse.ArgumentParser) -> None:
    """Add ``--max-seconds S``: stop after S seconds of wall time with exit code 3."""
    parser.add_argument(
        "--max-seconds",
        type=float,
        default=None,
        metavar="S",
        help="stop after S seconds of wall time (exit code 3)",
    )


def _child(work: Any, conn: Any) -> None:  # pragma: no cover - runs in the forked child
    import os

    os.setpgrp()  # lrs started by this child shares its process group and dies with it
    import signal
    import sys

    from geometry.errors import TripolyError

    # SIGTERM (sent first on timeout) unwinds Python code, so lrs's temporary files go away
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))
    try:
        conn.send(("ok", work()))
    except TripolyError as e:
        conn.send(("error", (type(e).__module__, type(e).__qualname__, str(e))))
    except Exception as e:
        conn.send(("error", ("geometry.errors", "SolverFailed", f"{type(e).__name__}: {e}")))
    finally:
        conn.close()


def run_limited(work: Any, seconds: float) -> Any:
    """``work()`` in a forked child process, stopped (with its lrs) after ``seconds``.

    Returns the child's result; re-raises its tripoly errors (same class and message);
    raises :class:`polytopes.lrs.EnumerationTimeout` on timeout.  On timeout the child's
    process group (the child and its lrs) gets SIGTERM, then SIGKILL after one second.

    Examples
    --------
    >>> run_limited(lambda: 6 * 7, 30)
    42
    """
    import importlib
    import multiprocessing as mp
    import os
    import signal

    from geometry.errors import SolverFailed, TripolyError

    ctx = mp.get_context("fork")
    recv, send = ctx.Pipe(duplex=False)
    proc = ctx.Process(target=_child, args=(work, send), daemon=True)
    proc.start()
    send.close()
    answered = False
    try:
        if not recv.poll(seconds):
            raise EnumerationTimeout(f"did not finish in {seconds:g} s", seconds)
        try:
            kind, value = recv.recv()
            answered = True
        except EOFError:
            proc.join()
            raise SolverFailed(f"the enumeration process died (exit code {proc.exitcode})") from None
    finally:
        proc.join(5.0 if answered else 0.0)  # an answered child exits by itself
        for sig in (signal.SIGTERM, signal.SIGKILL):
            if proc.is_alive() and proc.pid is not None:
                try:
                    os.killpg(proc.pid, sig)
                except (ProcessLookupError, PermissionError):
                    proc.terminate() if sig == signal.SIGTERM else proc.kill()
                proc.join(1.0)
        proc.join()
        recv.close()
    if kind == "ok":
        return value
    module, qualname, message = value
    try:
        cls = getattr(importlib.import_module(module), qualname)
        exc = cls(message) if isinstance(cls, type) and issubclass(cls, TripolyError) else None
    except (ImportError, AttributeError, TypeError):
        exc = None
    raise exc if exc is not None else SolverFailed(message)
