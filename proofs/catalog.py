"""The claim catalog: one check per claim id.

The claims are stated in full in :mod:`proofs.statements` and ``docs/claims.md``.

Each check is a function ``() -> ClaimResult`` registered with :func:`claim`, in the
modules :mod:`proofs.claims_ti`, :mod:`proofs.claims_kitt` and :mod:`proofs.claims_yy`.
Checks use tripoly's main code path (geometry, polytopes, formulations); their
certificates are re-checked by :mod:`proofs.verifier` through an independent path.
"""

from __future__ import annotations

import importlib
import time
from collections.abc import Callable
from dataclasses import dataclass

from proofs.result import ClaimResult

CLAIM_IDS: tuple[str, ...] = (
    "TI-prop1", "TI-prop2", "TI-prop3", "TI-lemma1", "TI-pentagon", "TI-conj1", "TI-affine",
    "TI-chambers", "TI-integral-weights", "TI-tables", "TI-figures",
    "KITT-pmax-face", "KITT-thm1", "KITT-prop2", "KITT-cor3", "KITT-hexagon", "KITT-heptagon",
    "KITT-pind-facets",
    "KITT-ellipse", "KITT-nt", "KITT-prop4",
    "YY-forms", "YY-polygon", "YY-forced", "YY-prop41", "YY-kirsanov", "YY-circle",
)  # fmt: skip


@dataclass(frozen=True)
class ClaimSpec:
    """A registered claim check."""

    id: str
    source: str
    statement: str
    paper: str
    check: Callable[[], ClaimResult]


_CLAIMS: dict[str, ClaimSpec] = {}
_MODULES = (
    "proofs.claims_ti",
    "proofs.claims_ti_experiments",
    "proofs.claims_kitt",
    "proofs.claims_kitt_lp",
    "proofs.claims_pind",
    "proofs.claims_yy",
)


def claim(
    id: str, source: str, statement: str, paper: str = "true"
) -> Callable[[Callable[[], ClaimResult]], Callable[[], ClaimResult]]:
    """Register a claim check (decorator)."""
    if id not in CLAIM_IDS:
        raise ValueError(f"unknown claim id {id!r}")

    def deco(f: Callable[[], ClaimResult]) -> Callable[[], ClaimResult]:
        _CLAIMS[id] = ClaimSpec(id, source, statement, paper, f)
        return f

    return deco


def load() -> dict[str, ClaimSpec]:
    """Import the claim modules and return the registry."""
    for m in _MODULES:
        try:
            importlib.import_module(m)
        except ModuleNotFoundError as e:
            if e.name != m:
                raise
    return _CLAIMS


def run(id: str) -> ClaimResult:
    """Run one claim check, timing it; a missing check is ``inconclusive``."""
    specs = load()
    spec = specs.get(id)
    t0 = time.perf_counter()
    if spec is None:
        return ClaimResult(id, "", "inconclusive", reason="no check implemented yet")
    result = spec.check()
    result.seconds = time.perf_counter() - t0
    result.source = result.source or spec.source
    result.paper = result.paper or spec.paper
    return result
