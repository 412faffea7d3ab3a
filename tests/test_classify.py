"""Facet classification and exact separation against complete H-descriptions.

Reference facts: for the convex hexagon, clique, odd-cycle and convex-polygon cuts give
P_ind (KITT §3.1, Table 1), so every facet of P_ind is a known family; for the 7-gon they
do not (KITT §3.1), so P_ind has facets of no known family and each fractional vertex of
the cut polytope violates only such facets.
"""

from __future__ import annotations

from collections import Counter
from fractions import Fraction as F  # noqa: N817

import pytest

from geometry.errors import InvalidConfiguration
from geometry.named import convex_polygon, pentagon_center
from polytopes.builders import universal
from polytopes.classify import (
    FAMILY_ORDER,
    FacetContext,
    canonical_row,
    classify_facet,
    edge_context,
    separate_exact,
    triangle_context,
)
from polytopes.constraint import Constraint
from polytopes.edge import P_ind, P_rel, edge_graph
from polytopes.normaliz import normaliz_available
from polytopes.sampler import sample_vertices


def test_hexagon_every_facet_is_known():
    A = convex_polygon(6)
    P = P_ind(A)
    ctx = edge_context(A, equations=P.equations)
    fams = Counter(classify_facet(f, ctx) for f in P.facet_inequalities)
    assert "new" not in fams and sum(fams.values()) == len(P.facet_inequalities) == 35
    assert set(fams) <= set(FAMILY_ORDER)
    G = edge_graph(A)
    assert fams["bound"] == len(G.labels)  # x_e >= 0 are facets, x_e <= 1 are not


def test_classification_is_invariant_under_scaling_and_equations():
    A = convex_polygon(6)
    ctx = edge_context(A)
    G = edge_graph(A)
    cut = next(c for c in ctx.known if ctx.known[c] == "clique")
    row = Constraint(tuple(3 * x for x in cut[:-1]), 3 * cut[-1])
    assert classify_facet(row, ctx) == "clique"
    # on an affine hull x_e = 0 the clique cut minus that coordinate is the same facet
    e = next(lab for k, lab in enumerate(G.labels) if cut[k])
    eq = G.constraint({e: 1}, 0, sense="==")
    ctx_eq = FacetContext.from_rows(G.labels, [("clique", [row])], [eq])
    shifted = Constraint(
        tuple(a + (5 if lab == e else 0) for a, lab in zip(row.coeffs, G.labels, strict=True)), row.rhs
    )
    assert classify_facet(shifted, ctx_eq) == "clique"
    assert canonical_row(shifted, ctx_eq) == canonical_row(row, ctx_eq)
    assert classify_facet(G.constraint({e: 1}, 0), ctx_eq) == "new"  # constant on the hull


@pytest.mark.skipif(not normaliz_available(), reason="normaliz is not installed")
def test_heptagon_new_facets_separate_the_fractional_vertices():
    A = convex_polygon(7)
    P = P_ind(A).with_backend("normaliz")  # 283 facets (cdd: the same, slower)
    ctx = edge_context(A, equations=P.equations)
    fams = Counter(classify_facet(f, ctx) for f in P.facet_inequalities)
    assert len(P.facet_inequalities) == 283 and fams["new"] > 0
    assert fams["clique"] == 7 and fams["convex-polygon"] == 8
    R = P_rel(A, ["clique", "odd-cycle", "convex-polygon"])
    for v in sample_vertices(R, lps=20, steps=3, seed=2).fractional:
        viol = separate_exact(v.point, P.facets, P.labels, ctx)
        assert viol, "a fractional vertex of the relaxation lies outside P_ind"
        assert {x.family for x in viol} == {"new"}  # every known cut is in R's system
        assert all(x.amount > 0 for x in viol)
        assert [x.amount for x in viol] == sorted((x.amount for x in viol), reverse=True)


def test_separation_of_a_point_inside_and_outside():
    A = convex_polygon(6)
    P = P_ind(A)
    ctx = edge_context(A)
    assert separate_exact(P.vertices[3], P.facets, P.labels, ctx) == []
    half = {lab: F(1, 2) for lab in P.labels}
    viol = separate_exact(half, P.facets, P.labels, ctx)
    assert viol and all(v.family in FAMILY_ORDER for v in viol)
    assert separate_exact(half, P.facets, P.labels)[0].family is None  # no context


def test_triangle_context_universal_polytope():
    A = pentagon_center()
    U = universal(A)
    ctx = triangle_context(A, equations=U.equations)
    fams = Counter(classify_facet(f, ctx) for f in U.facet_inequalities)
    assert sum(fams.values()) == len(U.facet_inequalities) == 16
    assert fams["bound"] >= 1 and "new" not in fams


def test_bad_input():
    A = convex_polygon(6)
    ctx = edge_context(A)
    G = edge_graph(A)
    with pytest.raises(InvalidConfiguration, match="inequalities"):
        classify_facet(G.constraint({G.labels[0]: 1}, 0, sense="=="), ctx)
    with pytest.raises(InvalidConfiguration, match="coefficients"):
        classify_facet(Constraint((F(1),), F(0)), ctx)
