"""Quiet HiGHS instances, re-exported from :mod:`polytopes.highs` (the layer that owns them)."""

from __future__ import annotations

from polytopes.highs import new_highs, swallow_banner

__all__ = ["new_highs", "swallow_banner"]
