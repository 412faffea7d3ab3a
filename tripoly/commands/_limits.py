"""``--max-seconds`` for the command handlers: :func:`bounded` runs their work under it.

Examples
--------
>>> bounded(lambda: 6 * 7, None, "nothing")
42
>>> bounded(lambda: 6 * 7, 30, "a product")
42
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TypeVar

T = TypeVar("T")


def bounded(work: Callable[[], T], seconds: float | None, what: str, hint: str = "") -> T:
    """``work()``, in a child process stopped after ``seconds`` (``None``: no limit, in-process).

    Raises
    ------
    tripoly.timelimit.TimeLimitReached
        On timeout, with the message ``"<what> did not finish in S s (--max-seconds)[; hint]"``;
        :func:`tripoly.cli.main` prints it as one line and exits with code 3.
    tripoly.errors.UsageError
        For ``seconds <= 0``.
    """
    if seconds is None:
        return work()
    from tripoly.errors import UsageError
    from tripoly.timelimit import TimeLimitReached, run_limited

    if not seconds > 0:
        raise UsageError(f"--max-seconds must be positive, not {seconds:g}")
    try:
        return run_limited(work, seconds)  # type: ignore[no-any-return]
    except TimeLimitReached:
        tail = f"; {hint}" if hint else ""
        raise TimeLimitReached(
            f"{what} did not finish in {seconds:g} s (--max-seconds){tail}", seconds
        ) from None
