"""Counterexample search over random configurations (resumable, shrinking, Dask).

Public API: :func:`register` (add a claim), :func:`search` with :class:`SearchParams`,
:class:`Store`, :func:`shrink`, :func:`generate`.
"""

from geometry.generators import generate, trial_seed
from tripoly.search.claims import Outcome, register
from tripoly.search.engine import SearchParams, search
from tripoly.search.shrink import shrink
from tripoly.search.store import Store

__all__ = ["Outcome", "SearchParams", "Store", "generate", "register", "search", "shrink", "trial_seed"]
