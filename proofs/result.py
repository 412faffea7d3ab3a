"""The result of checking one claim: verdict, numbers, timings and a certificate.

A claim check never returns a bare boolean: it returns a :class:`ClaimResult` carrying the
verdict, the instances it was checked on, the numbers that matter, and a certificate (a
JSON-able dict) that :mod:`proofs.verifier` re-checks from scratch.

Verdicts
--------
``verified``
    An existential or instance-level statement was proved exactly.
``refuted``
    A counterexample was found (the certificate holds it).
``holds-on-instances``
    A universal statement was checked exactly on the finitely many instances listed.
``inconclusive``
    Nothing could be settled; ``reason`` says why.

Examples
--------
>>> r = ClaimResult("TI-pentagon", "TI §2.5", "verified", numbers={"triangles": 20})
>>> r.to_json()["verdict"]
'verified'
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Literal

Verdict = Literal["verified", "refuted", "holds-on-instances", "inconclusive"]
VERDICTS: tuple[str, ...] = ("verified", "refuted", "holds-on-instances", "inconclusive")


@dataclass
class ClaimResult:
    """Outcome of one claim check.

    Attributes
    ----------
    claim : str
        The claim id (e.g. ``"TI-prop2"``; see ``docs/claims.md``).
    source : str
        Paper and section.
    verdict : str
        One of :data:`VERDICTS`.
    numbers : dict
        The key numbers (counts, values, ranks, ratios), JSON-able.
    instances : list of str
        Names of the instances checked.
    certificate : dict
        The JSON certificate (see :mod:`proofs.certificate`).
    seconds : float
        Wall time of the check.
    reason : str
        Why the verdict is ``inconclusive`` (or a remark).
    paper : str
        What the paper asserts.
    """

    claim: str
    source: str
    verdict: Verdict
    numbers: dict[str, Any] = field(default_factory=dict)
    instances: list[str] = field(default_factory=list)
    certificate: dict[str, Any] = field(default_factory=dict)
    seconds: float = 0.0
    reason: str = ""
    paper: str = ""

    def __post_init__(self) -> None:
        if self.verdict not in VERDICTS:
            raise ValueError(f"unknown verdict {self.verdict!r}; expected one of {VERDICTS}")

    def to_json(self) -> dict[str, Any]:
        """A JSON-able summary (the certificate is written separately)."""
        return {
            "claim": self.claim,
            "source": self.source,
            "verdict": self.verdict,
            "numbers": self.numbers,
            "instances": self.instances,
            "seconds": round(self.seconds, 3),
            "reason": self.reason,
            "paper": self.paper,
        }

    def key_numbers(self, limit: int = 80) -> str:
        """The numbers as a short ``k=v`` string for the table."""
        parts = []
        for k, v in self.numbers.items():
            if isinstance(v, list | dict) and len(str(v)) > 30:
                continue
            parts.append(f"{k}={v}")
        s = ", ".join(parts)
        return s if len(s) <= limit else s[: limit - 1] + "…"
