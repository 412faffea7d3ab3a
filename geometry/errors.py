"""The exception hierarchy of tripoly (the lowest layer; :mod:`tripoly.errors` re-exports it).

Every error raised on purpose by tripoly derives from :class:`TripolyError`, so callers can
catch tripoly's errors selectively.  Messages name the offending point, simplex or
constraint.

- :class:`InvalidConfiguration` (also a :class:`ValueError`): bad input data -- ragged rows,
  non-numbers, NaN, duplicate points, too few points, lower-dimensional configurations where
  full dimension is needed, malformed files.
- :class:`NotInGeneralPosition`: a formulation or predicate needs general position; carries
  the witness of degeneracy.
- :class:`CertificateRejected`: an independent check of a certificate failed.
- :class:`MalformedCertificate`: a certificate file is not of the documented form.
- :class:`SolverFailed`: a numerical solver (HiGHS, cdd) did not return a usable answer.
"""

from __future__ import annotations


class TripolyError(Exception):
    """Base class of all errors raised deliberately by tripoly."""


class InvalidConfiguration(TripolyError, ValueError):
    """The input (points, file, option) is not acceptable; the message says why."""


class NotInGeneralPosition(InvalidConfiguration):
    """General position is required but the configuration is degenerate.

    Parameters
    ----------
    message : str
        What is degenerate.
    witness : tuple of int, optional
        Indices of d+1 points lying on a common hyperplane.
    """

    def __init__(self, message: str, witness: tuple[int, ...] | None = None) -> None:
        super().__init__(message)
        self.witness = witness


class CertificateRejected(TripolyError):
    """A certificate was read correctly but does not prove what it claims."""


class MalformedCertificate(TripolyError, ValueError):
    """A certificate file is not of the documented form."""


class SolverFailed(TripolyError):
    """A solver (HiGHS, cdd) failed, or returned an answer the exact check refuses."""


class EnumerationTimeout(SolverFailed):
    """An enumeration (lrs, Normaliz) was stopped after its time limit; ``seconds`` is the limit."""

    def __init__(self, message: str, seconds: float) -> None:
        super().__init__(message)
        self.seconds = seconds
