"""The :class:`Triangulation` value: a set of d-simplices of a point configuration.

A *triangulation* of a full-dimensional configuration ``A`` is a set of d-simplices with
vertices in ``A`` whose union is ``conv(A)`` and any two of which intersect properly (in a
common face, possibly empty); it need not use every point (De Loera-Rambau-Santos,
*Triangulations*, 2010, Ch. 2; Tajima-Imai §1).  It is *fine* (spanning) when every point
is a vertex.  A :class:`Triangulation` is immutable and canonical: the simplices are
sorted tuples in a ``frozenset``; two triangulations of equal configurations with the
same simplices are equal.  Construction checks only the indices; :meth:`Triangulation.check`
decides validity exactly and says what is wrong.

Examples
--------
>>> from geometry.configuration import PointConfiguration
>>> sq = PointConfiguration([[0, 0], [2, 0], [2, 2], [0, 2], [1, 1]])
>>> T = Triangulation(sq, [[0, 1, 4], [1, 2, 4], [2, 3, 4], [0, 3, 4]])
>>> T.is_valid(), T.is_fine(), len(T)
(True, True, 4)
>>> T.sorted_simplices()
[[0, 1, 4], [0, 3, 4], [1, 2, 4], [2, 3, 4]]
>>> sorted(T.interior_faces())
[(0, 4), (1, 4), (2, 4), (3, 4)]
>>> bad = Triangulation(sq, [[0, 1, 2], [0, 1, 3]])
>>> bad.check().reason
'simplices (0, 1, 2) and (0, 1, 3) intersect improperly: circuit Z+ = {0, 2}, Z- = {1, 3}'
>>> Triangulation(sq, [[0, 1, 7]])
Traceback (most recent call last):
...
geometry.errors.InvalidConfiguration: simplex (0, 1, 7): 7 is not a point index in 0..4
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np

from geometry.configuration import PointConfiguration, Simplex, format_fraction
from geometry.errors import InvalidConfiguration
from geometry.hull import hull_volume, is_boundary_face, placing_triangulation
from geometry.intersection import improper_pairs, improper_witness
from geometry.predicates import orientations

__all__ = ["CheckReport", "Triangulation"]


@dataclass(frozen=True)
class CheckReport:
    """The verdict of :meth:`Triangulation.check`.

    Attributes
    ----------
    valid : bool
    reason : str
        ``"ok"`` or what is wrong, naming the offending simplex or pair.
    offending : tuple of Simplex
        The simplices at fault (empty when valid or when the fault is global).
    """

    valid: bool
    reason: str
    offending: tuple[Simplex, ...] = ()

    def __bool__(self) -> bool:
        return self.valid


def _normalize(A: PointConfiguration, simplices: Iterable[Iterable[int]]) -> frozenset[Simplex]:
    if isinstance(simplices, str | bytes):
        raise InvalidConfiguration("simplices must be a collection of index lists, not a string")
    try:
        rows = list(simplices)
    except TypeError:
        raise InvalidConfiguration(
            f"simplices must be a collection of index lists, got {simplices!r}"
        ) from None
    out = set()
    for s in rows:
        if isinstance(s, str | bytes):
            raise InvalidConfiguration(f"simplex {s!r} is not a list of point indices")
        try:
            raw = tuple(s)
        except TypeError:
            raise InvalidConfiguration(f"simplex {s!r} is not a list of point indices") from None
        for i in raw:
            if isinstance(i, bool) or not isinstance(i, int | np.integer) or not 0 <= int(i) < A.n:
                raise InvalidConfiguration(f"simplex {raw}: {i!r} is not a point index in 0..{A.n - 1}")
        t = tuple(sorted(int(i) for i in raw))
        if len(set(t)) != len(t):
            raise InvalidConfiguration(f"simplex {raw}: repeated vertex")
        if len(t) != A.d + 1:
            raise InvalidConfiguration(
                f"simplex {raw}: a d-simplex in R^{A.d} has d+1 = {A.d + 1} vertices, not {len(t)}"
            )
        out.add(t)
    return frozenset(out)


@dataclass(frozen=True, slots=True)
class Triangulation:
    """A set of d-simplices of a configuration, claimed to triangulate ``conv(A)``.

    Parameters
    ----------
    configuration : PointConfiguration
    simplices : iterable of iterables of int
        Each simplex as ``d+1`` distinct point indices (any order; stored sorted).

    Raises
    ------
    InvalidConfiguration
        For an index out of range, a repeated vertex or a wrong number of vertices.
        Geometric validity is not checked here; see :meth:`check`.
    """

    configuration: PointConfiguration
    simplices: frozenset[Simplex]

    def __init__(self, configuration: PointConfiguration, simplices: Iterable[Iterable[int]]) -> None:
        if not isinstance(configuration, PointConfiguration):
            raise InvalidConfiguration(
                f"configuration must be a PointConfiguration, got {type(configuration).__name__}"
            )
        object.__setattr__(self, "configuration", configuration)
        object.__setattr__(self, "simplices", _normalize(configuration, simplices))

    @classmethod
    def _trusted(cls, configuration: PointConfiguration, simplices: frozenset[Simplex]) -> Triangulation:
        """Build without validation (for enumerators that produce sorted tuples)."""
        T = object.__new__(cls)
        object.__setattr__(T, "configuration", configuration)
        object.__setattr__(T, "simplices", simplices)
        return T

    @classmethod
    def from_simplices(
        cls, configuration: PointConfiguration, simplices: Iterable[Iterable[int]]
    ) -> Triangulation:
        """Same as the constructor (validates the indices)."""
        return cls(configuration, simplices)

    @classmethod
    def placing(cls, configuration: PointConfiguration, order: Sequence[int] | None = None) -> Triangulation:
        """The placing triangulation (:func:`geometry.hull.placing_triangulation`)."""
        order_t = None if order is None else tuple(int(i) for i in order)
        return cls._trusted(configuration, frozenset(placing_triangulation(configuration, order_t)))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Triangulation):
            return NotImplemented
        return self.simplices == other.simplices and self.configuration == other.configuration

    def __hash__(self) -> int:
        return hash(self.simplices)

    # ------------------------------------------------------------------ container protocol
    def __len__(self) -> int:
        return len(self.simplices)

    def __iter__(self) -> Iterator[Simplex]:
        return iter(sorted(self.simplices))

    def __contains__(self, simplex: object) -> bool:
        if not isinstance(simplex, Iterable):
            return False
        return tuple(sorted(simplex)) in self.simplices

    def __repr__(self) -> str:
        return f"Triangulation({self.sorted_simplices()})"

    # ------------------------------------------------------------------ combinatorics
    @property
    def used_points(self) -> frozenset[int]:
        """The points that are vertices of some simplex."""
        return frozenset(itertools.chain.from_iterable(self.simplices))

    def is_fine(self) -> bool:
        """Whether every point of the configuration is a vertex (a spanning triangulation)."""
        return len(self.used_points) == self.configuration.n

    def faces(self, k: int) -> frozenset[Simplex]:
        """All k-faces (``k+1``-subsets of simplices) as sorted tuples, ``0 <= k <= d``."""
        d = self.configuration.d
        if isinstance(k, bool) or not isinstance(k, int) or not 0 <= k <= d:
            raise InvalidConfiguration(f"k-faces exist for 0 <= k <= d = {d}, not k = {k!r}")
        return frozenset(f for s in self.simplices for f in itertools.combinations(s, k + 1))

    def edges(self) -> frozenset[Simplex]:
        """The 1-faces."""
        return self.faces(1)

    def interior_faces(self, k: int | None = None) -> frozenset[Simplex]:
        """The k-faces (default ``k = d-1``) not contained in the boundary of ``conv(A)``."""
        k = self.configuration.d - 1 if k is None else k
        A = self.configuration
        return frozenset(f for f in self.faces(k) if not is_boundary_face(A, f))

    def boundary_faces(self, k: int | None = None) -> frozenset[Simplex]:
        """The k-faces (default ``k = d-1``) lying in a facet of ``conv(A)``."""
        k = self.configuration.d - 1 if k is None else k
        A = self.configuration
        return frozenset(f for f in self.faces(k) if is_boundary_face(A, f))

    def sorted_simplices(self) -> list[list[int]]:
        """The simplices as a sorted list of sorted lists (the JSON form)."""
        return [list(s) for s in sorted(self.simplices)]

    def incidence_vector(self, labels: Sequence[Iterable[int]]) -> tuple[int, ...]:
        """The 0/1 vector over ``labels``: 1 for each label that is a face of the triangulation.

        ``labels`` are simplices of any dimension ``0..d`` (e.g. the d-simplex columns of
        Formulation 2, or the faces of every dimension of Formulation 1, Tajima-Imai §2.2).
        """
        d = self.configuration.d
        by_size: dict[int, frozenset[Simplex]] = {}
        out = []
        for lab in labels:
            t = tuple(sorted(int(i) for i in lab))
            if not 1 <= len(t) <= d + 1:
                raise InvalidConfiguration(f"label {tuple(lab)} is not a simplex of R^{d}")
            if len(t) not in by_size:
                by_size[len(t)] = self.simplices if len(t) == d + 1 else self.faces(len(t) - 1)
            out.append(int(t in by_size[len(t)]))
        return tuple(out)

    def volumes(self) -> dict[Simplex, Fraction]:
        """Normalized volume of each simplex."""
        A = self.configuration
        return {s: A.normalized_volume(s) for s in self.simplices}

    # ------------------------------------------------------------------ validity
    def check(self) -> CheckReport:
        """Decide exactly whether this is a triangulation of ``conv(A)``.

        Checks, in order: the configuration is full-dimensional; there is a simplex; every
        simplex is full-dimensional (``d+1`` affinely independent points); every pair
        intersects properly (circuit criterion, :mod:`geometry.intersection`); the
        normalized volumes sum to ``hull_volume(A)``.  Pairwise proper intersection makes
        the interiors disjoint, so the volume condition says that the union is
        ``conv(A)``.

        Returns
        -------
        CheckReport
            ``valid`` and a ``reason`` naming the first offending simplex or pair.
        """
        A = self.configuration
        if A.n < A.d + 1 or not A.is_full_dimensional:
            return CheckReport(False, f"the configuration spans dimension {A.affine_dimension} < d = {A.d}")
        if not self.simplices:
            return CheckReport(False, "no simplices")
        S = sorted(self.simplices)
        chi = orientations(A, np.array(S, dtype=np.intp))
        for s, c in zip(S, chi.tolist(), strict=True):
            if c == 0:
                pts = ", ".join(f"{i} {A.point_string(i)}" for i in s)
                return CheckReport(
                    False, f"simplex {s} is degenerate: points {pts} are affinely dependent", (s,)
                )
        bad = improper_pairs(A, S)
        if bad:
            i, j = bad[0]
            w = improper_witness(A, S[i], S[j])
            assert w is not None
            return CheckReport(
                False,
                f"simplices {S[i]} and {S[j]} intersect improperly: circuit Z+ = {_fmt(w.plus)}, "
                f"Z- = {_fmt(w.minus)}",
                (S[i], S[j]),
            )
        total = sum((A.normalized_volume(s) for s in S), Fraction(0))
        hull = hull_volume(A)
        if total != hull:
            return CheckReport(
                False,
                f"the normalized volumes sum to {format_fraction(total)} but conv(A) has "
                f"normalized volume {format_fraction(hull)}: the simplices do not cover conv(A)",
            )
        return CheckReport(True, "ok")

    def is_valid(self) -> bool:
        """``self.check().valid``."""
        return self.check().valid

    def to_json_dict(self) -> dict[str, Any]:
        """``{"simplices": sorted_simplices()}``."""
        return {"simplices": self.sorted_simplices()}


def _fmt(s: frozenset[int]) -> str:
    return "{" + ", ".join(str(i) for i in sorted(s)) + "}"
