"""Exact vectorized integer predicates for the planar MWT pipeline.

Every verdict of :mod:`formulations.mwt` that excludes or fixes an edge rests on the
functions here.  They take integer coordinate arrays (the translated, scaled
:attr:`~geometry.configuration.PointConfiguration.int_array`) and index arrays, form the
coordinate *differences* in ``int64`` (exact: the spread of the coordinates is checked to
be below ``2^62``) and then multiply in ``int64`` only where the magnitudes of the
differences prove that no product overflows; otherwise the same formula runs on numpy
``object`` arrays of Python integers.  So the results are exact for every input, and fast
for the usual case, in which *local* differences (between nearby points) are small even
when the coordinates are large.

Examples
--------
>>> P = np.array([[0, 0], [4, 0], [0, 4], [1, 1], [2, 2]])
>>> orient(P, np.array([0, 0]), np.array([1, 1]), np.array([2, 3])).tolist()
[1, 1]
>>> orient(P, np.array([0]), np.array([3]), np.array([4])).tolist()
[0]
>>> sqdist(P, np.array([0]), np.array([4])).tolist()
[8]
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from geometry.configuration import PointConfiguration
from geometry.errors import InvalidConfiguration

__all__ = [
    "cross",
    "dot",
    "exact_points",
    "fits",
    "orient",
    "reduced_array",
    "reduced_points",
    "scaled_less",
    "sqdist",
]

_I64 = np.int64


def exact_points(A: PointConfiguration) -> np.ndarray:
    """The integer coordinates of a planar configuration as an ``(n, 2)`` int64 array.

    The coordinates are :attr:`PointConfiguration.integer_points` (scaled to a common
    denominator and translated to be ``>= 0``); their spread must be below ``2^53`` so
    that they are also exact as floats (the KD-tree and the float filters run on them).

    Raises
    ------
    InvalidConfiguration
        If the configuration is not planar or the spread is ``>= 2^53``.
    """
    if A.d != 2:
        raise InvalidConfiguration(f"the MWT solver is planar: got points in R^{A.d}")
    if A.max_abs_coordinate >= 2**53:
        raise InvalidConfiguration(
            "coordinates too large for the planar MWT pipeline: the scaled integer coordinates "
            f"span {A.max_abs_coordinate.bit_length()} bits (at most 53 are supported); "
            "use a coarser common denominator"
        )
    return np.asarray(A.integer_points, dtype=_I64).reshape(A.n, 2)


def reduced_points(A: PointConfiguration) -> tuple[np.ndarray, int]:
    """:func:`exact_points` divided by ``g``, the gcd of all translated integer coordinates.

    A uniform scaling changes neither the orientations nor the order of the weights of the
    triangulations, so the MWT of the reduced points is the MWT of ``A`` and its weight is
    ``g / A.scale`` times theirs, exactly.  This makes e.g. integer points scaled by
    ``10^30`` as fast as the unscaled ones.  Returns ``(P, g)``.

    Raises
    ------
    InvalidConfiguration
        If the configuration is not planar or the reduced spread is ``>= 2^53``.

    Examples
    --------
    >>> P, g = reduced_points(PointConfiguration([[0, 0], [3 * 10**30, 0], [0, 6 * 10**30]]))
    >>> P.tolist(), g == 3 * 10**30
    ([[0, 0], [1, 0], [0, 2]], True)
    """
    if A.d != 2:
        raise InvalidConfiguration(f"the MWT solver is planar: got points in R^{A.d}")
    g = math.gcd(*(x for p in A.integer_points for x in p)) or 1
    if A.max_abs_coordinate // g >= 2**53:
        raise InvalidConfiguration(
            "coordinates too large for the planar MWT pipeline: the scaled integer coordinates "
            f"span {(A.max_abs_coordinate // g).bit_length()} bits (at most 53 are supported); "
            "use a coarser common denominator"
        )
    return np.asarray([x // g for p in A.integer_points for x in p], dtype=_I64).reshape(A.n, 2), g


def reduced_array(X: np.ndarray) -> tuple[np.ndarray, int]:
    """:func:`formulations.mwt.exact.reduced_points` for an ``(n, 2)`` integer array: the
    points translated to be ``>= 0`` and divided by the gcd ``g`` of all coordinates,
    ``(P, g)`` (exact, in ``int64``; no Python number per coordinate).

    Raises
    ------
    InvalidConfiguration
        Not an ``(n >= 3, 2)`` integer array, two equal points, or a reduced spread
        ``>= 2^53`` (the message says "too large", as :func:`reduced_points`).

    >>> P, g = reduced_array(np.array([[-6, 3], [0, 9], [6, -3]]))
    >>> P.tolist(), g
    ([[0, 1], [1, 2], [2, 0]], 6)
    """
    X = np.asarray(X)
    if X.ndim != 2 or X.shape[1] != 2 or X.dtype.kind not in "iu":
        raise InvalidConfiguration(
            f"expected an (n, 2) integer array of planar points, got {X.dtype} {X.shape}"
        )
    if X.shape[0] < 3:
        raise InvalidConfiguration(f"at least 3 points are needed, got {X.shape[0]}")
    lo = [int(v) for v in X.min(axis=0)]
    spread = max(int(X[:, k].max()) - lo[k] for k in range(2))
    if spread >= 2**62:
        raise InvalidConfiguration(f"coordinates too large for the planar MWT pipeline: spread {spread}")
    P = X.astype(np.int64) - np.array(lo, dtype=np.int64)
    g = int(np.gcd.reduce(P.ravel())) or 1
    if g > 1:
        P //= g
    if spread // g >= 2**53:
        raise InvalidConfiguration(
            "coordinates too large for the planar MWT pipeline: the reduced integer coordinates "
            f"span {(spread // g).bit_length()} bits (at most 53 are supported)"
        )
    _reject_duplicates(P, X, spread // g)
    return P, g


def _reject_duplicates(P: np.ndarray, X: np.ndarray, spread: int) -> None:
    """Raise :class:`InvalidConfiguration` naming the first two equal points of ``P``
    (``X`` the caller's array, for the message).  One sort of the int64 keys
    ``x (spread + 1) + y`` when they fit (5x faster than ``np.lexsort`` at 10^6 points),
    a lexicographic sort otherwise."""
    if spread < 2**31:
        key = P[:, 0] * (spread + 1) + P[:, 1]
        s = np.sort(key)
        if not (s[1:] == s[:-1]).any():
            return
        o = np.argsort(key, kind="stable")
    else:
        o = np.lexsort((P[:, 1], P[:, 0]))
    same = (P[o[1:]] == P[o[:-1]]).all(axis=1)
    if same.any():
        k = int(np.flatnonzero(same)[0])
        a, b = sorted((int(o[k]), int(o[k + 1])))
        raise InvalidConfiguration(f"points {a} and {b} are equal: {X[a].tolist()}")


def fits(bits: int, *arrays: np.ndarray) -> bool:
    """Whether every entry of ``arrays`` has absolute value below ``2^bits``."""
    return all(not (a.size and int(np.abs(a).max()) >= 2**bits) for a in arrays)


def _obj(*arrays: np.ndarray) -> list[np.ndarray]:
    return [a.astype(object) for a in arrays]


def cross(ux: np.ndarray, uy: np.ndarray, vx: np.ndarray, vy: np.ndarray) -> np.ndarray:
    """Exact ``ux*vy - uy*vx`` (int64 when ``|entries| < 2^31``, else Python ints)."""
    if not fits(31, ux, uy, vx, vy):
        ux, uy, vx, vy = _obj(ux, uy, vx, vy)
    return ux * vy - uy * vx


def dot(ux: np.ndarray, uy: np.ndarray, vx: np.ndarray, vy: np.ndarray) -> np.ndarray:
    """Exact ``ux*vx + uy*vy`` (int64 when ``|entries| < 2^31``, else Python ints)."""
    if not fits(31, ux, uy, vx, vy):
        ux, uy, vx, vy = _obj(ux, uy, vx, vy)
    return ux * vx + uy * vy


def small_span(P: np.ndarray) -> bool:
    """Whether all coordinate differences of ``P`` are below ``2^31`` (int64 products safe)."""
    return bool(P.dtype == np.int64 and P.size and int(P.max()) - int(P.min()) < 2**31)


def orient(P: np.ndarray, a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Orientation signs (int8 ``+1`` counter-clockwise, ``-1``, ``0`` collinear) of ``(a, b, c)``."""
    ux = P[b, 0] - P[a, 0]
    uy = P[b, 1] - P[a, 1]
    vx = P[c, 0] - P[a, 0]
    vy = P[c, 1] - P[a, 1]
    if small_span(P):  # |differences| < 2^31: the int64 products cannot overflow
        return np.sign(ux * vy - uy * vx).astype(np.int8)
    return np.sign(cross(ux, uy, vx, vy)).astype(np.int8)


def sqdist(P: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Exact squared distances ``|P[a] - P[b]|^2`` (int64 or Python ints)."""
    dx = P[b, 0] - P[a, 0]
    dy = P[b, 1] - P[a, 1]
    if small_span(P):
        return dx * dx + dy * dy
    return dot(dx, dy, dx, dy)


def scaled_less(x: np.ndarray, kx: int, y: np.ndarray, ky: int, strict: bool = True) -> np.ndarray:
    """Exact ``kx * x < ky * y`` (or ``<=``) for integer arrays and small integer factors.

    ``x`` and ``y`` may be int64 or object arrays; the products are formed in int64 only
    when they provably fit.
    """
    bound = 62 - max(int(kx).bit_length(), int(ky).bit_length())
    X: Any = x
    Y: Any = y
    if X.dtype == object or Y.dtype == object or not fits(bound, X, Y):
        X = X.astype(object)
        Y = Y.astype(object)
    lhs = X * kx
    rhs = Y * ky
    return np.asarray(lhs < rhs if strict else lhs <= rhs, dtype=bool)
