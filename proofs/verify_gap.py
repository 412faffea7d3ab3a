"""Verifier of the integrality-gap records of ``tripoly search gap`` (YY §5, open question).

Claim id ``search:gap``: *the MWT of this configuration is at least* ``ratio_at_least``
*times the optimum of the (1.2) LP over its empty triangles* (Yousefi-Young's LP, the
Dantzig-Hoffman-Hu form, YY costs).  Any planar configuration in general position, with
any number of interior points.  Witness:

* ``lp``: ``x`` and ``duals`` of the (1.2) LP over *all* empty triangles, recomputed
  from the points (:class:`proofs.verify_lp.TriangleLP`) and checked by
  :func:`proofs.verify_lp.check_triangle_lp` (``x`` against every row, exact signs of the
  dual forms and of every reduced cost): its value ``V`` exactly, as a form in the lengths;
* ``mwt``: a triangulation (checked to tile the hull with empty triangles), an upper bound
  ``U`` of the MWT;
* the MWT lower bound ``B``, one of

  - ``center`` (a convex polygon with one interior point, its index): the star dynamic
    program of :func:`proofs.verify_yy.star_lower_bound` (every triangulation is a star of
    the center plus convex pockets; rigorous lower ends of the length intervals);
  - ``tree`` (any configuration): a branch-and-bound tree over edges
    (:func:`tree_lower_bound`): an inner node ``{"edge": [i, j], "with": ..., "without":
    ...}`` splits the triangulations into those containing the segment ``ij`` and the
    others; a leaf ``{"penalty": M, "duals": [[["edge", a, b], y], ...]}`` bounds its class
    by weak duality of the (1.2) LP with ``0 <= x <= 1`` over all empty triangles, where
    the triangles no triangulation of the class uses (an edge crossing an edge that is
    in, or an edge that is out) cost ``M >= 0`` more: ``y.b + sum_t min(0, c_t - y.A_t)``
    with the lower ends of rigorous length intervals.  ``B`` is the least leaf bound;

* ``ratio_at_least``: a rational ``r``.

Checked: ``B <= U`` (consistency) and ``B >= r * V_hi`` with ``V_hi`` a rigorous upper
bound of ``V`` (64-bit integer square roots), so ``MWT / LP >= B / V >= r``.  The
recomputed ``lp_value``, ``mwt_weight``, ``ratio_lower`` (``B / V_hi``), ``lp_support``,
``n``, ``interior_points`` and, for a tree, ``tree_leaves`` are noted and compared with
``numbers``.

References
----------
.. [YY] A. Yousefi, N. E. Young, On a linear program for minimum-weight triangulation,
   SODA 2012, §1 (LP (1.2), Kirsanov's 13-gon + center) and §5 (the gap question).
"""

from __future__ import annotations

import itertools
import math
from fractions import Fraction
from typing import Any

from geometry.errors import MalformedCertificate
from proofs.certificate import points_of
from proofs.strict import index, label, rational
from proofs.verifier import note_all, require, verifies
from proofs.verify_lp import Lengths, Tri, TriangleLP, check_triangle_lp, edges_of, length_form
from proofs.verify_yy import star_lower_bound

MAX_TREE_NODES = 200_000
"""Largest branch-and-bound tree accepted (a bound on the verifier's work)."""


class _Leaves:
    """The data every leaf of a tree needs: columns, rows, cost lower bounds."""

    def __init__(self, T: TriangleLP, tris: list[Tri], L: Lengths) -> None:
        self.T = T
        self.tris = tris
        rows = T.rows(tris, T.hull_edges)
        self.rhs = {k: r[2] for k, r in rows.items()}
        self.col_rows: list[list[tuple[Any, int]]] = [[] for _ in tris]
        pos = {t: j for j, t in enumerate(tris)}
        for k, (co, _, _) in rows.items():
            for t, a in co.items():
                self.col_rows[pos[t]].append((k, int(a)))
        self.cost_lo = [
            sum(
                (
                    (1 if e in T.hull_edges else Fraction(1, 2)) * L.interval(e)[0]
                    for e in itertools.combinations(t, 2)
                ),
                Fraction(0),
            )
            for t in tris
        ]
        self.cost_lo65 = [int(c * (1 << 65)) for c in self.cost_lo]  # exact: lengths are k / 2^64
        self.edge_tris: dict[tuple[int, int], list[int]] = {}
        for j, t in enumerate(tris):
            for e in itertools.combinations(t, 2):
                self.edge_tris.setdefault(e, []).append(j)  # type: ignore[arg-type]
        self._cross: dict[tuple[int, int], int] = {}

    def containing(self, e: tuple[int, int]) -> int:
        """Bit mask of the triangles having the edge ``e``."""
        m = 0
        for j in self.edge_tris.get(e, ()):
            m |= 1 << j
        return m

    def crossing(self, e: tuple[int, int]) -> int:
        """Bit mask of the triangles with an edge crossing the segment ``e``."""
        got = self._cross.get(e)
        if got is None:
            a, b = e
            o = self.T.orient
            crossed = [
                f
                for f in self.edge_tris
                if len({a, b, *f}) == 4
                and o(a, b, f[0]) != o(a, b, f[1])
                and o(f[0], f[1], a) != o(f[0], f[1], b)
            ]
            got = 0
            for f in crossed:
                for j in self.edge_tris[f]:
                    got |= 1 << j
            self._cross[e] = got
        return got

    def bound(self, leaf: dict[str, Any], removed: int, where: str) -> Fraction:
        """The weak-duality bound of a leaf (exact, integer arithmetic on a common scale)."""
        require(set(leaf) == {"penalty", "duals"}, f"{where}: a leaf has exactly 'penalty' and 'duals'")
        M = rational(leaf["penalty"], f"{where}: penalty")
        require(M >= 0, f"{where}: the penalty is negative")
        if not isinstance(leaf["duals"], list):
            raise MalformedCertificate(f"{where}: duals is a list of [row, value] pairs")
        y: dict[Any, Fraction] = {}
        for pair in leaf["duals"]:
            if not isinstance(pair, list) or len(pair) != 2:
                raise MalformedCertificate(f"{where}: a dual is [['edge', i, j], 'p/q']")
            k = pair[0]
            if not isinstance(k, list) or len(k) != 3 or k[0] != "edge":
                raise MalformedCertificate(f"{where}: a dual row is ['edge', i, j], got {k!r}")
            key = ("edge", *label(k[1:], self.T.n, where, 2))
            require(key in self.rhs, f"{where}: {list(key)} is not a row of the LP")
            require(key not in y, f"{where}: the dual of row {list(key)} is given twice")
            y[key] = rational(pair[1], f"{where}: dual")
        den = 1 << 65  # the cost lower bounds are multiples of 2^-65
        for f in (M, *y.values()):
            den = den * f.denominator // math.gcd(den, f.denominator)
        yi = {k: int(v * den) for k, v in y.items()}
        Mi = int(M * den)
        total = sum((yi[k] * int(self.rhs[k]) for k in yi), 0)
        scale = den >> 65
        for j, c in enumerate(self.cost_lo65):
            d = c * scale + (Mi if removed >> j & 1 else 0)
            for k, a in self.col_rows[j]:
                yk = yi.get(k)
                if yk:
                    d -= a * yk
            if d < 0:
                total += d
        return Fraction(total, den)


def tree_lower_bound(T: TriangleLP, tris: list[Tri], L: Lengths, tree: Any) -> tuple[Fraction, int]:
    """The least leaf bound of a branch-and-bound tree (see the module) and its leaf count.

    Every triangulation lies in exactly one leaf's class (an inner node splits on whether
    its segment is an edge); a triangulation of a class uses no penalized triangle, so it
    is a 0/1 point of that leaf's LP with cost its length, at least the leaf's bound."""
    D = _Leaves(T, tris, L)
    best: Fraction | None = None
    leaves = 0
    stack: list[tuple[Any, int, str]] = [(tree, 0, "tree")]
    seen = 0
    while stack:
        node, removed, where = stack.pop()
        seen += 1
        require(seen <= MAX_TREE_NODES, f"the tree has more than {MAX_TREE_NODES} nodes")
        if not isinstance(node, dict):
            raise MalformedCertificate(f"{where}: a tree node is an object")
        if "edge" in node:
            require(
                set(node) == {"edge", "with", "without"}, f"{where}: a node has 'edge', 'with', 'without'"
            )
            e = label(node["edge"], T.n, f"{where}: edge", 2)
            stack.append((node["with"], removed | D.crossing(e), f"{where}.with"))  # type: ignore[arg-type]
            stack.append((node["without"], removed | D.containing(e), f"{where}.without"))  # type: ignore[arg-type]
        else:
            b = D.bound(node, removed, where)
            leaves += 1
            best = b if best is None or b < best else best
    assert best is not None
    return best, leaves


def gap_bounds(
    P: list[Any], w: dict[str, Any]
) -> tuple[tuple[Fraction, Fraction], Fraction, Fraction, dict[str, Any]]:
    """Check the ``lp``, ``mwt`` and ``center`` / ``tree`` parts of a witness; return the
    LP value's interval, the MWT lower bound ``B``, the upper bound ``U`` and the counts
    (``lp_support``, ``n``, ``interior_points``, for a tree ``tree_leaves``)."""
    require(("center" in w) != ("tree" in w), "the witness has exactly one of 'center' and 'tree'")
    T = TriangleLP(P)
    if "center" in w:
        c = index(w["center"], len(P), "center")
        require(
            len(T.hull) == len(P) - 1 and c not in T.hull,
            "the points other than the center are not in convex position around it",
        )
    tris = T.empty_triangles()
    value, support = check_triangle_lp(T, tris, T.hull_edges, T.hull, w["lp"], False, "lp")
    L = Lengths(P)
    require(isinstance(w["mwt"], list), "mwt: a list of triangles")
    mwt = [label(t, len(P), "mwt", 3) for t in w["mwt"]]
    require(T.is_triangulation_of(mwt, T.hull), "mwt: the triangles given are not a triangulation")
    ub = L.form_interval(length_form(edges_of(mwt)))[1]
    counts: dict[str, Any] = {
        "lp_support": len(support),
        "n": len(P),
        "interior_points": len(P) - len(T.hull),
    }
    if "center" in w:
        lb = star_lower_bound(T, c, L)
    else:
        lb, counts["tree_leaves"] = tree_lower_bound(T, tris, L, w["tree"])
    require(lb <= ub, "inconsistent: the MWT lower bound exceeds the triangulation's weight")
    return L.form_interval(value), lb, ub, counts


@verifies("search:gap", proves="verified")
def verify_gap(cert: dict[str, Any]) -> str:
    """``MWT / LP >= ratio_at_least`` for a planar configuration (see the module)."""
    P = points_of(cert["configuration"])
    require(len(P) >= 3 and all(len(p) == 2 for p in P), "a gap record is a planar configuration")
    w = cert["witness"]
    if not isinstance(w, dict):
        raise MalformedCertificate("the witness is an object")
    (vlo, vhi), lb, ub, counts = gap_bounds(P, w)
    r = rational(w["ratio_at_least"], "ratio_at_least")
    require(vhi > 0, "the LP value is not positive")
    low = lb / vhi
    require(low >= r, f"MWT / LP >= {float(low):.9f} only, not >= {float(r):.9f}")
    note_all(
        "",
        {
            "lp_value": float((vlo + vhi) / 2),
            "mwt_weight": float(ub),
            "ratio_lower": float(low),
            **counts,
        },
    )
    return (
        f"LP = {float(vlo):.12g}, MWT in [{float(lb):.12g}, {float(ub):.12g}]: "
        f"MWT / LP >= {float(low):.9f} >= {r}"
    )
