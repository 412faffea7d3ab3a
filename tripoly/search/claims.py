"""Claims the search can test: predicates on one configuration.

A claim is a function ``f(A) -> bool | None | Outcome`` on a
:class:`~geometry.PointConfiguration` ``A``:

- ``True``: the statement holds on ``A``;
- ``False``: ``A`` is a counterexample;
- ``None``: ``A`` is outside the claim's scope (or undecided) -- the trial is recorded as
  ``skipped``, never as a counterexample;
- an :class:`Outcome` can also carry numbers (``info``) and a certificate, with
  ``holds`` one of ``True``, ``False``, ``None``.

Anything else (a number, a string, an :class:`Outcome` whose ``holds`` is not a bool or
None) is a bug in the predicate: :class:`ClaimError` is raised and the trial is recorded as
``error`` with the message.  ``numpy.bool_`` counts as a bool.

Add a claim with :func:`register` from Python, or name it on the command line:
``tripoly search path/to/file.py:function`` (a file, relative to the working directory) or
``tripoly search module:function`` (a module importable from the working directory or
``sys.path``)::

    # myconj.py
    def few_triangulations(A):
        from geometry.enumeration import count_triangulations
        if not A.in_general_position:
            return None  # out of scope: skipped
        return count_triangulations(A) < 100

    $ tripoly search myconj.py:few_triangulations --points 7 --trials 20

The built-in claims (:mod:`tripoly.search.builtin`) carry the id of the paper's claim they
test (see ``docs/claims.md``) and the properties they assume (``assumes``, names of
:data:`geometry.generators.PROPERTIES`, e.g. ``general-position``).

Examples
--------
>>> from geometry.configuration import PointConfiguration
>>> c = SearchClaim("five", lambda A: None if A.n < 4 else A.n != 5)
>>> c.evaluate(PointConfiguration([[0, 0], [1, 0], [0, 1]])).holds is None
True
>>> c.evaluate(PointConfiguration([[0, 0], [3, 0], [0, 3], [1, 1], [3, 3]])).holds
False
>>> SearchClaim("bad", lambda A: 7).evaluate(PointConfiguration([[0, 0], [1, 0], [0, 1]]))
Traceback (most recent call last):
...
tripoly.search.claims.ClaimError: the claim 'bad' returned int 7; a claim returns True, False, None (skipped) or an Outcome
"""

from __future__ import annotations

import importlib
import importlib.util
import os
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from geometry.errors import InvalidConfiguration, TripolyError


class ClaimError(TripolyError):
    """A claim returned something that is neither a verdict nor ``None`` (a bug in it)."""


@dataclass
class Outcome:
    """The result of a claim on one configuration.

    Attributes
    ----------
    holds : bool or None
        ``True`` holds, ``False`` counterexample, ``None`` skipped (outside the scope or
        undecided; say why in ``info["skipped"]`` or ``info["undecided"]``).
    info : dict
        JSON-able numbers about the configuration.
    certificate : dict, optional
        For a counterexample: a certificate that :func:`proofs.verifier.verify` re-checks.
    """

    holds: bool | None
    info: dict[str, Any] = field(default_factory=dict)
    certificate: dict[str, Any] | None = None


def _as_verdict(value: Any) -> bool | str | None:
    """``True``/``False``/``None``, or a string describing what is wrong with ``value``."""
    if value is None or isinstance(value, bool):
        return value  # type: ignore[no-any-return]
    if type(value).__module__ == "numpy" and type(value).__name__ in ("bool_", "bool"):  # numpy.bool_
        return bool(value)
    text = repr(value)
    return f"{type(value).__name__} {text if len(text) <= 40 else text[:39] + '…'}"


@dataclass(frozen=True)
class SearchClaim:
    """A named predicate on configurations.

    Attributes
    ----------
    name : str
    fn : callable
        ``fn(A) -> bool | None | Outcome`` (see the module docstring).
    claim_id : str, optional
        The id of the paper's claim (``docs/claims.md``).
    assumes : tuple of str
        Properties (:data:`geometry.generators.PROPERTIES`) the claim is stated for; a
        configuration without one of them is skipped, and shrinking never leaves them.
    description : str
    extra_points : int
        Shrinking stops at ``d + 1 + extra_points`` points.
    """

    name: str
    fn: Callable[[Any], Any]
    claim_id: str | None = None
    assumes: tuple[str, ...] = ()
    description: str = ""
    extra_points: int = 1

    @property
    def general_position(self) -> bool:
        """Whether the claim assumes general position."""
        return "general-position" in self.assumes

    def evaluate(self, A: Any, check_assumptions: bool = True) -> Outcome:
        """Evaluate on ``A``: out of scope → ``holds=None`` with the reason in ``info``.

        Parameters
        ----------
        A : PointConfiguration
        check_assumptions : bool
            Skip configurations without a property of :attr:`assumes` (default).  The
            shrinker of ``--allow-degenerate`` passes ``False``.

        Raises
        ------
        ClaimError
            When the predicate returns something other than a bool, ``None`` or an
            :class:`Outcome` with such a ``holds``.
        """
        from geometry.generators import scope_violations

        if not A.is_full_dimensional:
            return Outcome(None, {"skipped": "lower-dimensional"})
        if check_assumptions:
            missing = scope_violations(A, self.assumes)
            if missing:
                return Outcome(None, {"skipped": "not in " + ", ".join(m.replace("-", " ") for m in missing)})
        try:
            r = self.fn(A)
        except InvalidConfiguration as e:  # outside what the claim's code handles
            return Outcome(None, {"skipped": str(e)})
        out = r if isinstance(r, Outcome) else Outcome(None)
        verdict = _as_verdict(r.holds if isinstance(r, Outcome) else r)
        if isinstance(verdict, str):
            what = "an Outcome whose holds is " if isinstance(r, Outcome) else ""
            raise ClaimError(
                f"the claim {self.name!r} returned {what}{verdict}; a claim returns True, False, "
                "None (skipped) or an Outcome"
            )
        if verdict is None and not isinstance(r, Outcome):
            return Outcome(None, {"skipped": f"the claim {self.name!r} returned None (outside its scope)"})
        if verdict is None and not ({"skipped", "undecided"} & set(out.info)):
            out = Outcome(None, {**out.info, "skipped": "the claim returned holds=None"}, out.certificate)
        return Outcome(verdict, out.info, out.certificate if verdict is False else None)

    def min_points(self, d: int) -> int:
        """Smallest configurations worth shrinking to."""
        return d + 1 + self.extra_points


_REGISTRY: dict[str, SearchClaim] = {}


def register(
    name: str,
    fn: Callable[[Any], Any],
    claim_id: str | None = None,
    general_position: bool = False,
    description: str = "",
    extra_points: int = 1,
    assumes: Sequence[str] = (),
) -> SearchClaim:
    """Add a claim to the registry (and return it).

    Parameters
    ----------
    name : str
        The name ``tripoly search NAME`` and :class:`~tripoly.search.SearchParams` use.
    fn : callable
        ``fn(A) -> bool | None | Outcome``.
    claim_id : str, optional
        The id of the paper's claim.
    general_position : bool
        Shorthand for ``assumes=("general-position",)``.
    description : str
    extra_points : int
        Shrinking stops at ``d + 1 + extra_points`` points.
    assumes : sequence of str
        Properties of :data:`geometry.generators.PROPERTIES` the claim is stated for.
    """
    from geometry.generators import PROPERTIES

    props = tuple(dict.fromkeys([*assumes, *(["general-position"] if general_position else [])]))
    unknown = [p for p in props if p not in PROPERTIES]
    if unknown:
        raise InvalidConfiguration(
            f"unknown assumption(s) {', '.join(unknown)}; known: {', '.join(PROPERTIES)}"
        )
    c = SearchClaim(name, fn, claim_id, props, description, extra_points)
    _REGISTRY[name] = c
    return c


def _load_builtins() -> None:
    importlib.import_module("tripoly.search.builtin")


def claims() -> dict[str, SearchClaim]:
    """All registered claims."""
    _load_builtins()
    return dict(_REGISTRY)


def load_function(spec: str) -> Callable[[Any], Any]:
    """The function named by ``path/to/file.py:function`` or ``module:function``.

    A file path is relative to the working directory; a module is imported with the
    working directory on ``sys.path`` (as ``python -m`` does), so ``tripoly search
    myconj:pred`` works from the directory that holds ``myconj.py``.  A function loaded
    from a file is pickled by value for Dask workers.

    Raises
    ------
    InvalidConfiguration
        When the file, the module or the function cannot be loaded (one line, with why).
    """
    where, sep, fname = spec.rpartition(":")
    if not sep or not where or not fname:
        raise InvalidConfiguration(
            f"cannot load predicate {spec!r}: use path/to/file.py:function or module:function"
        )
    try:
        if where.endswith(".py") or os.sep in where or "/" in where:
            path = Path(where).expanduser().resolve()
            if not path.is_file():
                raise InvalidConfiguration(f"cannot load predicate {spec!r}: no file {where}")
            modname = "tripoly_user_claim_" + "".join(c if c.isalnum() else "_" for c in str(path))
            mod_spec = importlib.util.spec_from_file_location(modname, path)
            if mod_spec is None or mod_spec.loader is None:
                raise InvalidConfiguration(f"cannot load predicate {spec!r}: {where} is not a Python file")
            module = importlib.util.module_from_spec(mod_spec)
            sys.modules[modname] = module
            try:
                mod_spec.loader.exec_module(module)
            finally:
                # not importable elsewhere: out of sys.modules, pickle refuses the function by
                # reference and Dask falls back to cloudpickle, which sends it by value
                sys.modules.pop(modname, None)
        else:
            cwd = os.getcwd()
            if cwd not in sys.path and "" not in sys.path:
                sys.path.insert(0, cwd)
            module = importlib.import_module(where)
        f = getattr(module, fname)
    except InvalidConfiguration:
        raise
    except AttributeError:
        raise InvalidConfiguration(
            f"cannot load predicate {spec!r}: {where} has no function {fname!r}"
        ) from None
    except Exception as e:  # ImportError, SyntaxError, errors while running the module
        raise InvalidConfiguration(f"cannot load predicate {spec!r}: {type(e).__name__}: {e}") from None
    if not callable(f):
        raise InvalidConfiguration(f"cannot load predicate {spec!r}: {fname} is not a function")
    return f  # type: ignore[no-any-return]


def get_claim(name: str) -> SearchClaim:
    """A claim by name, or ``path/to/file.py:function`` / ``module:function`` for a user's predicate."""
    _load_builtins()
    if name in _REGISTRY:
        return _REGISTRY[name]
    if ":" in name:
        f = load_function(name)
        return register(name, f, description=(getattr(f, "__doc__", None) or "").strip())
    raise InvalidConfiguration(
        f"unknown claim {name!r}; choose one of {', '.join(sorted(_REGISTRY))}, "
        "or give path/to/file.py:function or module:function"
    )
