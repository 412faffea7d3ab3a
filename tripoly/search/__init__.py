"""Counterexample search over random configurations (resumable, shrinking, Dask).

Public API: :func:`register` (add a claim), :func:`search` with :class:`SearchParams`,
:class:`Store`, :func:`shrink`, :func:`generate`.  ``SearchParams`` takes the options of
``tripoly search`` under the same names::

    from tripoly.search import SearchParams, register, search

    def few_points(A):
        return None if not A.in_general_position else A.n < 7   # None: skipped

    register("few-points", few_points)
    report = search(SearchParams("few-points", points=7, trials=20, store="runs.sqlite"))
    report.outcomes, report.skipped, report.smallest

A claim returns ``True`` (holds), ``False`` (counterexample), ``None`` (skipped) or an
:class:`Outcome`; see :mod:`tripoly.search.claims` and ``docs/search.md``.
"""

from geometry.generators import generate, trial_seed
from tripoly.search.claims import ClaimError, Outcome, register
from tripoly.search.engine import SearchParams, SearchReport, search
from tripoly.search.shrink import shrink
from tripoly.search.store import Store

__all__ = [
    "ClaimError",
    "Outcome",
    "SearchParams",
    "SearchReport",
    "Store",
    "generate",
    "register",
    "search",
    "shrink",
    "trial_seed",
]
