"""Verifier of the integrality-gap records of ``tripoly search gap`` (YY §5, open question).

Claim id ``search:gap``: *the MWT of this configuration is at least* ``ratio_at_least``
*times the optimum of the (1.2) LP over its empty triangles* (Yousefi-Young's LP, the
Dantzig-Hoffman-Hu form, YY costs).  The configuration is a convex polygon with one
interior point, the ``center``.  Witness:

* ``center``: the index of the interior point (:func:`proofs.strict.index`);
* ``lp``: ``x`` and ``duals`` of the (1.2) LP over *all* empty triangles, recomputed
  from the points (:class:`proofs.verify_lp.TriangleLP`) and checked by
  :func:`proofs.verify_lp.check_triangle_lp` (``x`` against every row, exact signs of the
  dual forms and of every reduced cost): its value ``V`` exactly, as a form in the lengths;
* ``mwt``: a triangulation (checked to tile the hull with empty triangles), an upper bound
  ``U`` of the MWT;
* ``ratio_at_least``: a rational ``r``.

The MWT lower bound ``B`` is the star dynamic program of
:func:`proofs.verify_yy.star_lower_bound` (every triangulation is a star of the center
plus convex pockets; rigorous lower ends of the length intervals).  Checked: ``B <= U``
(consistency) and ``B >= r * V_hi`` with ``V_hi`` a rigorous upper bound of ``V`` (64-bit
integer square roots), so ``MWT / LP >= B / V >= r``.  The recomputed ``lp_value``,
``mwt_weight`` and ``ratio_lower`` (``B / V_hi``) are noted and compared with ``numbers``.

References
----------
.. [YY] A. Yousefi, N. E. Young, On a linear program for minimum-weight triangulation,
   SODA 2012, §1 (LP (1.2), Kirsanov's 13-gon + center) and §5 (the gap question).
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any

from proofs.certificate import points_of
from proofs.strict import index, label, rational
from proofs.verifier import note_all, require, verifies
from proofs.verify_lp import Lengths, TriangleLP, check_triangle_lp, edges_of, length_form
from proofs.verify_yy import star_lower_bound


def gap_bounds(P: list[Any], w: dict[str, Any]) -> tuple[tuple[Fraction, Fraction], Fraction, Fraction, int]:
    """Check the ``center``, ``lp`` and ``mwt`` parts of a witness; return the LP value's
    interval, the MWT lower bound ``B``, the upper bound ``U`` and the support size."""
    c = index(w["center"], len(P), "center")
    T = TriangleLP(P)
    require(
        len(T.hull) == len(P) - 1 and c not in T.hull,
        "the points other than the center are not in convex position around it",
    )
    value, support = check_triangle_lp(T, T.empty_triangles(), T.hull_edges, T.hull, w["lp"], False, "lp")
    L = Lengths(P)
    require(isinstance(w["mwt"], list), "mwt: a list of triangles")
    mwt = [label(t, len(P), "mwt", 3) for t in w["mwt"]]
    require(T.is_triangulation_of(mwt, T.hull), "mwt: the triangles given are not a triangulation")
    ub = L.form_interval(length_form(edges_of(mwt)))[1]
    lb = star_lower_bound(T, c, L)
    require(lb <= ub, "inconsistent: the star lower bound exceeds the triangulation's weight")
    return L.form_interval(value), lb, ub, len(support)


@verifies("search:gap", proves="verified")
def verify_gap(cert: dict[str, Any]) -> str:
    """``MWT / LP >= ratio_at_least`` for a convex polygon + center (see the module)."""
    P = points_of(cert["configuration"])
    w = cert["witness"]
    (vlo, vhi), lb, ub, support = gap_bounds(P, w)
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
            "lp_support": support,
            "n": len(P),
        },
    )
    return (
        f"LP = {float(vlo):.12g}, MWT in [{float(lb):.12g}, {float(ub):.12g}]: "
        f"MWT / LP >= {float(low):.9f} >= {r}"
    )
