"""Claims the search can test: predicates on one configuration.

A claim is a function ``f(A) -> bool | Outcome``: ``True`` when the statement holds on the
configuration ``A``, ``False`` for a counterexample; an :class:`Outcome` can also carry
numbers and a certificate, or ``holds=None`` when ``A`` is outside the claim's scope (e.g.
not in general position).  Add one with :func:`register` (or ``tripoly search
module:function`` on the command line)::

    from tripoly.search import register
    register("few-triangulations", lambda A: count_triangulations(A) < 100)

The built-in claims are tied to the ids of ``shared/CLAIMS.md`` where one exists.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from geometry.errors import InvalidConfiguration


@dataclass
class Outcome:
    """The result of a claim on one configuration."""

    holds: bool | None
    info: dict[str, Any] = field(default_factory=dict)
    certificate: dict[str, Any] | None = None


@dataclass(frozen=True)
class SearchClaim:
    """A named predicate on configurations."""

    name: str
    fn: Callable[[Any], bool | Outcome]
    claim_id: str | None = None
    general_position: bool = False
    description: str = ""
    extra_points: int = 1

    def evaluate(self, A: Any) -> Outcome:
        """Evaluate on ``A`` (out of scope → ``holds=None``)."""
        if not A.is_full_dimensional:
            return Outcome(None, {"skipped": "lower-dimensional"})
        if self.general_position and not A.in_general_position:
            return Outcome(None, {"skipped": "not in general position"})
        try:
            r = self.fn(A)
        except InvalidConfiguration as e:  # the configuration is outside what the claim's code handles
            return Outcome(None, {"skipped": str(e)})
        if isinstance(r, Outcome):
            return r
        return Outcome(bool(r))

    def min_points(self, d: int) -> int:
        """Smallest configurations worth shrinking to."""
        return d + 1 + self.extra_points


_REGISTRY: dict[str, SearchClaim] = {}


def register(
    name: str,
    fn: Callable[[Any], bool | Outcome],
    claim_id: str | None = None,
    general_position: bool = False,
    description: str = "",
    extra_points: int = 1,
) -> SearchClaim:
    """Add a claim to the registry (and return it)."""
    c = SearchClaim(name, fn, claim_id, general_position, description, extra_points)
    _REGISTRY[name] = c
    return c


def _load_builtins() -> None:
    importlib.import_module("tripoly.search.builtin")


def claims() -> dict[str, SearchClaim]:
    """All registered claims."""
    _load_builtins()
    return dict(_REGISTRY)


def get_claim(name: str) -> SearchClaim:
    """A claim by name, or ``module:function`` for a user's predicate."""
    _load_builtins()
    if name in _REGISTRY:
        return _REGISTRY[name]
    if ":" in name:
        mod, _, fn = name.partition(":")
        try:
            f = getattr(importlib.import_module(mod), fn)
        except (ImportError, AttributeError) as e:
            raise InvalidConfiguration(f"cannot load predicate {name!r}: {e}") from None
        return register(name, f)
    raise InvalidConfiguration(
        f"unknown claim {name!r}; choose one of {', '.join(sorted(_REGISTRY))} or give module:function"
    )
