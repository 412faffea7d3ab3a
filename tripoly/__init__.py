"""tripoly: exact polyhedral analysis of integer-programming formulations of triangulations.

The packages: :mod:`geometry` (exact point configurations, hulls, simplices),
:mod:`polytopes` (exact polytopes over cddlib's GMP arithmetic), :mod:`formulations`
(the integer-programming formulations of the papers), :mod:`proofs` (claim checks and
certificates) and :mod:`tripoly` itself (errors, file formats in :mod:`tripoly.io`, the
``tripoly`` command line in :mod:`tripoly.cli`, progress bars).
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__: str = version("tripoly")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0+unknown"

__all__ = ["__version__"]
