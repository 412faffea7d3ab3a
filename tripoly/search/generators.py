"""The search's random configuration families, re-exported from :mod:`geometry.generators`."""

from __future__ import annotations

from geometry.generators import GENERATORS, Generator, generate, trial_seed

__all__ = ["GENERATORS", "Generator", "generate", "trial_seed"]
