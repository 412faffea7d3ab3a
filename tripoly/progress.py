"""A tiny progress-bar helper: a tqdm bar on an interactive terminal, silence elsewhere.

Long computations (enumerations, facet checks, searches) take a ``progress`` argument and
call ``update`` / ``set_postfix`` on it; the command line decides whether anything is
shown.  :func:`progress_bar` returns a :class:`tqdm.tqdm` bar (written to stderr) when
stderr is a terminal and the bar is not disabled, and otherwise a :class:`NoProgress`
object with the same interface that does nothing but count.  Output meant for machines
(``--json``) passes ``enabled=False``.

Examples
--------
>>> with progress_bar(total=3, desc="simplices", enabled=False) as bar:
...     for _ in range(3):
...         bar.update()
...     bar.set_postfix(found=2)
>>> bar.n
3
"""

from __future__ import annotations

import sys
from typing import Any, Protocol, runtime_checkable


@runtime_checkable
class Progress(Protocol):
    """What a progress argument offers (both :class:`tqdm.tqdm` and :class:`NoProgress`)."""

    def update(self, n: int = 1) -> Any: ...

    def set_postfix(self, *args: Any, **kwargs: Any) -> Any: ...

    def set_postfix_str(self, s: str = ..., refresh: bool = ...) -> Any: ...

    def set_description(self, desc: str = ..., refresh: bool = ...) -> Any: ...

    def close(self) -> Any: ...

    def __enter__(self) -> Any: ...

    def __exit__(self, *exc: Any) -> Any: ...


class NoProgress:
    """A silent stand-in for a tqdm bar: counts updates, prints nothing.

    Attributes
    ----------
    n : int
        The sum of all updates.
    total : int or None
        The announced total.
    """

    def __init__(self, total: int | None = None, desc: str = "") -> None:
        self.n = 0
        self.total = total
        self.desc = desc
        self.postfix: dict[str, Any] = {}
        self.postfix_str = ""

    def update(self, n: int = 1) -> None:
        """Count ``n`` more steps."""
        self.n += n

    def set_postfix(self, *args: Any, **kwargs: Any) -> None:
        """Remember the postfix (nothing is shown)."""
        if args and isinstance(args[0], dict):
            self.postfix.update(args[0])
        self.postfix.update(kwargs)

    def set_postfix_str(self, s: str = "", refresh: bool = True) -> None:
        """Remember the postfix string (nothing is shown)."""
        self.postfix_str = s

    def set_description(self, desc: str = "", refresh: bool = True) -> None:
        """Remember the description (nothing is shown)."""
        self.desc = desc

    def write(self, s: str) -> None:
        """Ignored (tqdm's ``write`` would print above the bar)."""

    def refresh(self) -> None:
        """Nothing to refresh."""

    def close(self) -> None:
        """Nothing to close."""

    def __enter__(self) -> NoProgress:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()


def progress_enabled(enabled: bool | None = None) -> bool:
    """Whether a bar would be shown: ``enabled`` if given, else whether stderr is a TTY."""
    if enabled is not None:
        return enabled
    try:
        return sys.stderr.isatty()
    except (AttributeError, ValueError):  # replaced or closed stderr
        return False


def progress_bar(
    total: int | None = None, desc: str = "", enabled: bool | None = None, **kwargs: Any
) -> Progress:
    """A tqdm bar on stderr, or a :class:`NoProgress` when disabled or not on a terminal.

    Parameters
    ----------
    total : int, optional
        Number of steps, if known.
    desc : str
        Label shown before the bar.
    enabled : bool, optional
        ``False`` never shows a bar (use it under ``--json``), ``True`` always does,
        ``None`` (default) shows one only when stderr is a terminal.
    **kwargs
        Passed to :class:`tqdm.tqdm` (e.g. ``unit="simplex"``).

    Returns
    -------
    tqdm.tqdm or NoProgress
        Both offer ``update``, ``set_postfix``, ``set_postfix_str``, ``set_description``,
        ``close`` and the context-manager protocol.
    """
    if not progress_enabled(enabled):
        return NoProgress(total=total, desc=desc)
    from tqdm import tqdm

    kwargs.setdefault("leave", False)
    kwargs.setdefault("dynamic_ncols", True)
    return tqdm(total=total, desc=desc, file=sys.stderr, **kwargs)
