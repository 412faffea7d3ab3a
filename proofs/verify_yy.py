"""Verifier functions for the Yousefi-Young claims (independent exact path), and the
checker of triangle-LP certificates shared with :mod:`proofs.verify_kitt`.

Only :mod:`proofs.exact`, :mod:`proofs.certificate`, :mod:`proofs.verify_kitt` and the
standard library are used.  The LP (1.2) is recomputed from the points: its columns are
the empty triangles (of the configuration, or those inside a region), one row per edge
``(i, j)``, ``i < j``: ``sum_{t left of i->j} x_t - sum_{t right} x_t = 0`` for an interior
edge, ``sum_{t ∋ e} x_t = 1`` for a boundary edge (all its triangles lie on the region's
side); costs ``c(t) = sum_{e ∈ t} c(e)``, ``c(e) = |e|`` on the boundary and ``|e|/2``
inside (YY §1), so a triangulation costs its total length.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterable, Sequence
from fractions import Fraction
from typing import Any

from proofs import exact as X
from proofs.certificate import points_of
from proofs.verifier import require, verifies
from proofs.verify_kitt import (
    Form,
    Lengths,
    LPRow,
    _instances,
    _same,
    add_form,
    check_lp_optimum,
    form_str,
    in_general_position,
    parse_lp,
    rank_mod_p,
)
from tripoly.errors import MalformedCertificate

Tri = tuple[int, int, int]
Edge = tuple[int, int]
_ZERO = Fraction(0)
_ONE = Fraction(1)
_HALF = Fraction(1, 2)


def integer_points(P: Sequence[X.Point]) -> list[tuple[int, int]]:
    """The points scaled by the common denominator (orientations are unchanged)."""
    den = 1
    for p in P:
        for c in p:
            den = den * c.denominator // math.gcd(den, c.denominator)
    return [(int(p[0] * den), int(p[1] * den)) for p in P]


class TriangleLP:
    """Exact data of the (1.2) LP of a planar configuration in general position."""

    def __init__(self, P: Sequence[X.Point], what: str = "the configuration") -> None:
        require(len(P[0]) == 2, f"{what} is not planar")
        require(in_general_position(P), f"{what} has three collinear points (general position is assumed)")
        self.P = P
        self.n = n = len(P)
        Q = integer_points(P)
        self.Q = Q
        self.left: list[list[int]] = [[0] * n for _ in range(n)]
        for i in range(n):
            xi, yi = Q[i]
            for j in range(n):
                if i == j:
                    continue
                dx, dy = Q[j][0] - xi, Q[j][1] - yi
                m = 0
                for k in range(n):
                    if (Q[k][1] - yi) * dx - (Q[k][0] - xi) * dy > 0:
                        m |= 1 << k
                self.left[i][j] = m
        self.hull = X.plane_hull(P)
        h = len(self.hull)
        self.hull_edges = {tuple(sorted((self.hull[t], self.hull[(t + 1) % h]))) for t in range(h)}

    def orient(self, i: int, j: int, k: int) -> int:
        """Orientation of ``(i, j, k)``."""
        return 1 if self.left[i][j] >> k & 1 else -1

    def inside(self, t: Sequence[int]) -> int:
        """Bit mask of the points strictly inside the triangle ``t``."""
        a, b, c = t
        if self.orient(a, b, c) < 0:
            b, c = c, b
        return self.left[a][b] & self.left[b][c] & self.left[c][a]

    def empty_triangles(self) -> list[Tri]:
        """All empty triangles, sorted."""
        return [t for t in itertools.combinations(range(self.n), 3) if not self.inside(t)]

    def rows(self, tris: Sequence[Tri], boundary: set[Edge]) -> dict[Any, LPRow]:
        """The rows (1.2) over the columns ``tris``, keyed ``("edge", i, j)``; a boundary
        edge's triangles must all lie on one side (the region's)."""
        acc: dict[Edge, dict[Tri, Fraction]] = {}
        for t in tris:
            for a, b in itertools.combinations(t, 2):
                c = next(v for v in t if v != a and v != b)
                acc.setdefault((a, b), {})[t] = Fraction(self.orient(a, b, c))
        out: dict[Any, LPRow] = {}
        for e in sorted(set(acc) | boundary):
            co = acc.get(e, {})
            if e in boundary:
                require(len(set(co.values())) <= 1, f"boundary edge {list(e)} has triangles on both sides")
                out[("edge", *e)] = ({t: _ONE for t in co}, "==", _ONE)
            else:
                out[("edge", *e)] = (co, "==", _ZERO)
        return out

    def costs(self, tris: Sequence[Tri], boundary: set[Edge]) -> dict[Any, Form]:
        """YY costs: boundary edges full length, others half."""
        out: dict[Any, Form] = {}
        for t in tris:
            out[t] = {e: (_ONE if e in boundary else _HALF) for e in itertools.combinations(t, 2)}
        return out

    def twice_area(self, t: Sequence[int]) -> int:
        """Twice the area of a triangle, in the scaled integer coordinates."""
        (ax, ay), (bx, by), (cx, cy) = (self.Q[v] for v in t)
        return abs((bx - ax) * (cy - ay) - (by - ay) * (cx - ax))

    def is_triangulation_of(self, tris: Sequence[Tri], polygon: Sequence[int]) -> bool:
        """Empty triangles with pairwise non-crossing edges whose areas add up to the area
        of the simple polygon (counter-clockwise vertex list): they tile it (general
        position: two empty triangles overlap iff an edge of one crosses an edge of the
        other, or they coincide)."""
        if len(set(tris)) != len(tris) or any(self.inside(t) for t in tris):
            return False
        edges = {e for t in tris for e in itertools.combinations(t, 2)}
        for e, f in itertools.combinations(sorted(edges), 2):
            if len(set(e) | set(f)) == 4 and X.segments_cross(self.P, e, f):
                return False
        k = len(polygon)
        area = sum(self.Q[polygon[i]][0] * self.Q[polygon[(i + 1) % k]][1] - self.Q[polygon[(i + 1) % k]][0] * self.Q[polygon[i]][1] for i in range(k))
        return sum(self.twice_area(t) for t in tris) == abs(area)


def _tri_key(v: Any, where: str) -> Tri:
    if not isinstance(v, list) or len(v) != 3:
        raise MalformedCertificate(f"{where}: a triangle is [i, j, k], got {v!r}")
    a, b, c = sorted(int(t) for t in v)
    return (a, b, c)


def _row_key(v: Any, where: str) -> Any:
    if not isinstance(v, list) or len(v) != 3 or v[0] != "edge":
        raise MalformedCertificate(f"{where}: a (1.2) row key is ['edge', i, j], got {v!r}")
    a, b = sorted(int(t) for t in v[1:])
    return ("edge", a, b)


def check_triangle_lp(T: TriangleLP, tris: Sequence[Tri], boundary: set[Edge], polygon: Sequence[int],
                      w: dict[str, Any], unique: bool, where: str) -> tuple[Form, list[Tri]]:
    """Check an optimality certificate of the (1.2) LP over ``tris`` with the YY costs.

    ``w`` holds ``x`` (triangle -> value) and ``duals`` (``["edge", i, j]`` -> form).  The
    point is checked against *every* row (it is then feasible), optimality by
    :func:`proofs.verify_kitt.check_lp_optimum`.  With ``unique``: strictly positive
    reduced costs off the support and support columns of full rank (mod p lower bound) in
    the rows, so the optimum is the only one.  Returns the value (a form) and the support.
    """
    rows = T.rows(tris, boundary)
    x, duals = parse_lp(w, lambda k: _tri_key(k, where), lambda k: _row_key(k, where), where)
    for key, (co, _, rhs) in rows.items():
        lhs = sum((a * x.get(t, _ZERO) for t, a in co.items()), _ZERO)
        require(lhs == rhs, f"{where}: x violates the row of edge {list(key[1:])}")
    L = Lengths(T.P)
    value = check_lp_optimum(L, rows, tris, T.costs(tris, boundary), {}, x, duals, strict=unique, where=where)
    support = sorted(x)
    if unique:
        mat = [[int(co.get(t, 0)) for t in support] for co, _, _ in rows.values() if any(t in co for t in support)]
        require(rank_mod_p(mat) == len(support), f"{where}: the support columns are dependent (optimum not unique)")
    return value, support


# ====================================================================== MWT certificates
def check_mwt(T: TriangleLP, w: dict[str, Any], where: str, unique: bool = True,
              tris: Sequence[Tri] | None = None, boundary: set[Edge] | None = None) -> tuple[Form, list[Tri]]:
    """An optimal integral solution of the (1.2) LP over all empty triangles that is a
    triangulation: an MWT (every triangulation is feasible with cost = its length).
    ``tris``/``boundary`` restrict the columns (default: all empty triangles, hull)."""
    tris = T.empty_triangles() if tris is None else tris
    boundary = T.hull_edges if boundary is None else boundary
    value, support = check_triangle_lp(T, tris, boundary, T.hull, w, unique, where)
    x = {t for t in support}
    vals = {X.parse_rational(v, where) for _, v in w["x"]}
    require(vals == {_ONE}, f"{where}: the LP optimum is not integral")
    require(T.is_triangulation_of(sorted(x), T.hull), f"{where}: the LP optimum is not a triangulation")
    return value, support


def edges_of(tris: Iterable[Tri]) -> set[Edge]:
    """All edges of a set of triangles."""
    return {e for t in tris for e in itertools.combinations(t, 2)}  # type: ignore[misc]


def length_form(edges: Iterable[Edge]) -> Form:
    """The total length of some edges, as a form."""
    return {e: _ONE for e in edges}


# ====================================================================== YY-forms
def _orient_pt(a: Sequence[Fraction], b: Sequence[Fraction], c: Sequence[Fraction]) -> int:
    v = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    return (v > 0) - (v < 0)


def _on_segment(a: Sequence[Fraction], b: Sequence[Fraction], p: Sequence[Fraction]) -> bool:
    return (_orient_pt(a, b, p) == 0 and min(a[0], b[0]) <= p[0] <= max(a[0], b[0])
            and min(a[1], b[1]) <= p[1] <= max(a[1], b[1]))


def _meet(p: Sequence[Fraction], r: Sequence[Fraction], a: Sequence[Fraction], b: Sequence[Fraction]) -> bool:
    """Whether the closed segments ``pr`` and ``ab`` meet."""
    if _orient_pt(p, r, a) * _orient_pt(p, r, b) < 0 and _orient_pt(a, b, p) * _orient_pt(a, b, r) < 0:
        return True
    return _on_segment(p, r, a) or _on_segment(p, r, b) or _on_segment(a, b, p) or _on_segment(a, b, r)


def segment_faces(P: Sequence[X.Point]) -> int:
    """Bounded faces of the arrangement of all segments, by Euler's formula ``F = E - V
    + 1`` (a connected plane graph): ``V`` = points + distinct crossing points, ``E`` = the
    pieces of the segments between consecutive vertices on them."""
    segs = list(itertools.combinations(range(len(P)), 2))
    on: dict[Edge, set[tuple[Fraction, Fraction]]] = {e: set() for e in segs}  # type: ignore[misc]
    for e, f in itertools.combinations(segs, 2):
        if len(set(e) | set(f)) < 4 or not X.segments_cross(P, e, f):
            continue
        a, b, c, d = (P[v] for v in (*e, *f))
        den = (b[0] - a[0]) * (d[1] - c[1]) - (b[1] - a[1]) * (d[0] - c[0])
        t = ((c[0] - a[0]) * (d[1] - c[1]) - (c[1] - a[1]) * (d[0] - c[0])) / den
        pt = (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]))
        on[e].add(pt)  # type: ignore[index]
        on[f].add(pt)  # type: ignore[index]
    V = len(P) + len(set().union(*on.values()))
    E = sum(len(v) + 1 for v in on.values())
    return E - V + 1


@verifies("YY-forms")
def verify_forms(cert: dict[str, Any]) -> str:
    """Witness per instance: ``samples`` (one rational point per face of the segment
    arrangement), ``n_faces``, ``n_empty_triangles``, ``separations`` ``[i, k, edge]`` for
    samples with equal coverage, ``pairs`` ``[i, k, edge, s]``.

    (1.1) has one row per point of ``R`` (the region minus all segments); the row of ``p``
    depends only on its face and says ``sum_{t ∋ p} x_t = 1``.  Checked: every sample lies
    in ``R`` (inside the hull, on no segment); their number is the number of faces
    (Euler) and they lie in distinct faces (distinct coverage, or the segment between two
    of them meets a segment: faces are convex), so the samples' rows are exactly (1.1).
    Each pair says ``row(i) - row(k) = s * L_e`` (``L_e`` the (1.2) row of edge ``e``,
    recomputed), or ``row(i) = L_e`` for a hull edge (``k = -1``).  Every (1.2) row occurs
    in a pair, so (1.1) implies (1.2); every sample is joined by pairs to a hull pair, so
    (1.2) implies each row of (1.1), right-hand sides included.  Same affine space, same
    ``x >= 0``: the feasible sets are equal.
    """
    total = 0
    for k, (P, w) in enumerate(_instances(cert)):
        T = TriangleLP(P, f"instance {k}")
        tris = T.empty_triangles()
        _same(len(tris), w["n_empty_triangles"], f"instance {k}: empty triangles")
        rows = T.rows(tris, T.hull_edges)
        S = [(X.parse_rational(a, "sample"), X.parse_rational(b, "sample")) for a, b in w["samples"]]
        h = len(T.hull)
        segs = list(itertools.combinations(range(len(P)), 2))
        for p in S:
            inside = all(_orient_pt(P[T.hull[t]], P[T.hull[(t + 1) % h]], p) > 0 for t in range(h))
            require(inside, f"instance {k}: sample {[str(c) for c in p]} is not inside the hull")
            require(not any(_on_segment(P[a], P[b], p) for a, b in segs), f"instance {k}: a sample lies on a segment")
        F = segment_faces(P)
        _same(F, w["n_faces"], f"instance {k}: faces of the arrangement")
        require(len(S) == F, f"instance {k}: {len(S)} samples for {F} faces")

        def cover(p: tuple[Fraction, Fraction]) -> frozenset[Tri]:
            out = set()
            for t in tris:
                a, b, c = (P[v] for v in t)
                o = _orient_pt(a, b, c)
                if _orient_pt(a, b, p) == o and _orient_pt(b, c, p) == o and _orient_pt(c, a, p) == o:
                    out.add(t)
            return frozenset(out)

        C = [cover(p) for p in S]
        seps = {(min(int(a), int(b)), max(int(a), int(b))): e for a, b, e in w["separations"]}
        for i, j in itertools.combinations(range(len(S)), 2):
            if C[i] == C[j]:
                e = seps.get((i, j))
                require(e is not None, f"instance {k}: samples {i}, {j} have the same coverage and no separation")
                a, b = (int(v) for v in e)  # type: ignore[union-attr]
                require(_meet(S[i], S[j], P[a], P[b]), f"instance {k}: segment {[a, b]} does not separate samples {i}, {j}")
        paired: set[Any] = set()
        parent = list(range(len(S)))

        def find(u: int) -> int:
            while parent[u] != u:
                parent[u] = parent[parent[u]]
                u = parent[u]
            return u

        roots = set()
        for i, j, e, sgn in w["pairs"]:
            i, j, sgn = int(i), int(j), int(sgn)
            key = ("edge", *sorted(int(v) for v in e))
            require(key in rows, f"instance {k}: {e} is not a (1.2) row")
            co, _, rhs = rows[key]
            if j < 0:
                require(rhs == 1 and C[i] == frozenset(co), f"instance {k}: sample {i}'s row is not the hull row of {e}")
                roots.add(i)
            else:
                diff = {t: _ONE for t in C[i] - C[j]}
                diff.update({t: -_ONE for t in C[j] - C[i]})
                require(rhs == 0 and diff == {t: sgn * c for t, c in co.items()}, f"instance {k}: rows of samples {i}, {j} do not differ by the row of {e}")
                parent[find(i)] = find(j)
            paired.add(key)
        require(paired == set(rows), f"instance {k}: {len(set(rows) - paired)} (1.2) rows are not implied by (1.1)")
        rset = {find(r) for r in roots}
        require(all(find(i) in rset for i in range(len(S))), f"instance {k}: some sample rows are not implied by (1.2)")
        total += F
    return f"(1.1) over {total} faces and (1.2) span the same affine space on {len(cert['configurations'])} instances: equal feasible sets"


def _unused() -> None:  # keep imports referenced for linters until the YY verifiers land
    _ = (points_of, add_form, form_str)
