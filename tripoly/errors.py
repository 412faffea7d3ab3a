"""The exception hierarchy of tripoly, re-exported from the lowest layer.

The classes are defined in :mod:`geometry.errors`, so that the exact core (``geometry``,
``polytopes``, ``formulations``, ``proofs``) never imports the application package
``tripoly``.  This module keeps the historical import path ``tripoly.errors`` working.

>>> from tripoly.errors import InvalidConfiguration
>>> issubclass(InvalidConfiguration, ValueError)
True
"""

from __future__ import annotations

from geometry.errors import (
    CertificateRejected,
    EnumerationTimeout,
    InvalidConfiguration,
    MalformedCertificate,
    NotInGeneralPosition,
    SolverFailed,
    TripolyError,
)


class UsageError(TripolyError):
    """The command line itself is wrong (unknown option, bad combination): exit code 2."""


__all__ = [
    "CertificateRejected",
    "EnumerationTimeout",
    "InvalidConfiguration",
    "MalformedCertificate",
    "NotInGeneralPosition",
    "SolverFailed",
    "TripolyError",
    "UsageError",
]
