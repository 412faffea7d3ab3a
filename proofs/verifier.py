"""The independent verifier: ``tripoly verify CERT.json``.

Each claim id has one verifier function, registered with :func:`verifies`, that takes the
certificate dict and either returns a one-line summary of what it confirmed or raises
:class:`~geometry.errors.CertificateRejected` with the reason (a structurally bad file
raises :class:`~geometry.errors.MalformedCertificate`).  Verifier functions use only
:mod:`proofs.exact` and :mod:`proofs.certificate` -- never the code that produced the
certificate -- and recompute from the configuration everything they use.

Exit codes of the command: 0 valid, 1 rejected, 2 malformed.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from typing import Any

from geometry.errors import CertificateRejected, MalformedCertificate

Verifier = Callable[[dict[str, Any]], str]
_VERIFIERS: dict[str, Verifier] = {}
_MODULES = (
    "proofs.verify_ti",
    "proofs.verify_checks",
    "proofs.verify_ti_experiments",
    "proofs.verify_kitt",
    "proofs.verify_kitt_lp",
    "proofs.verify_yy",
    "proofs.verify_search",
    "proofs.verify_regularity",
)


def verifies(claim: str) -> Callable[[Verifier], Verifier]:
    """Register the verifier function of a claim id."""

    def deco(f: Verifier) -> Verifier:
        _VERIFIERS[claim] = f
        return f

    return deco


def _load() -> None:
    for m in _MODULES:
        try:
            importlib.import_module(m)
        except ModuleNotFoundError as e:
            if e.name != m:
                raise


def registered() -> list[str]:
    """Claim ids that have a verifier."""
    _load()
    return sorted(_VERIFIERS)


def verify(cert: dict[str, Any]) -> str:
    """Verify a certificate; return a summary or raise CertificateRejected."""
    _load()
    claim = cert.get("claim")
    if not isinstance(claim, str):
        raise MalformedCertificate("certificate has no claim id")
    f = _VERIFIERS.get(claim)
    if f is None:
        raise MalformedCertificate(f"no verifier for claim {claim!r}")
    from proofs.certificate import FORMAT

    if cert.get("format") != FORMAT:
        raise MalformedCertificate(f"unknown certificate format {cert.get('format')!r} (expected {FORMAT!r})")
    verdict = cert.get("verdict")
    if verdict not in ("verified", "refuted", "holds-on-instances", "inconclusive"):
        raise MalformedCertificate(f"{claim}: unknown verdict {verdict!r}")
    if verdict == "inconclusive":
        raise CertificateRejected(f"{claim}: an inconclusive result certifies nothing")
    try:
        return f(cert)
    except (CertificateRejected, MalformedCertificate):
        raise
    except (ValueError, TypeError, KeyError, IndexError, ZeroDivisionError, AttributeError) as e:
        # a field of the wrong type or shape (e.g. "abc" where a rational is expected)
        raise MalformedCertificate(f"{claim}: malformed field ({type(e).__name__}: {e})") from None


def require(cond: bool, reason: str) -> None:
    """Reject the certificate with ``reason`` unless ``cond`` holds."""
    if not cond:
        raise CertificateRejected(reason)
