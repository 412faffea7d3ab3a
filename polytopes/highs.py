"""HiGHS without its banner on stdout.

highspy prints a two-line banner to the process's stdout the first time a ``Highs`` object
is constructed, which would corrupt ``--json`` output.  :func:`swallow_banner` constructs
one instance with file descriptor 1 pointed at ``/dev/null``; later instances print
nothing.  :func:`new_highs` returns a quiet instance (``output_flag`` off).
"""

from __future__ import annotations

import os
import sys
from typing import Any

_done = False


def swallow_banner() -> None:
    """Construct (and drop) one ``Highs`` with stdout redirected; idempotent."""
    global _done
    if _done:
        return
    try:
        import highspy
    except ImportError:  # pragma: no cover - highspy is a dependency
        return
    sys.stdout.flush()
    saved = os.dup(1)
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 1)
        highspy.Highs()
    finally:
        os.dup2(saved, 1)
        os.close(saved)
        os.close(devnull)
    _done = True


def new_highs() -> Any:
    """A ``highspy.Highs`` with the banner swallowed and ``output_flag`` off."""
    import highspy

    swallow_banner()
    h = highspy.Highs()
    h.setOptionValue("output_flag", False)
    return h
