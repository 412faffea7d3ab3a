"""The claims of the three papers, stated in full, for ``docs/claims.md``.

:data:`STATEMENTS` holds, per claim id of :data:`proofs.catalog.CLAIM_IDS`, the precise
statement that ``tripoly reproduce`` checks, the instances it is checked on and what the
paper asserts; :data:`CONVENTIONS` the definitions they share.  :mod:`proofs.docs` puts
both into the generated page, so that the documentation stands alone.

Examples
--------
>>> from proofs.catalog import CLAIM_IDS
>>> sorted(STATEMENTS) == sorted(CLAIM_IDS)
True
>>> STATEMENTS["TI-prop3"]["paper"]
'true'
"""

from __future__ import annotations

CONVENTIONS = """\
A *configuration* A is a finite list of distinct points with rational
coordinates spanning R^d. A *triangulation* is a set of d-simplices with vertices in A
whose union is conv(A) and any two of which intersect properly (in a common face, possibly
empty); it need not use every point. A *spanning* (fine) triangulation uses every point.
*General position*: no d+1 points on a hyperplane. Where a statement needs general
position, the instance is in general position. "pentagon+center" means any rational
configuration with the order type of a regular pentagon 1..5 with its center 0, e.g.
`(0,0),(10,0),(3,9),(-8,6),(-8,-6),(3,-9)` with 0 the center.
"""
"""Definitions shared by the statements (configurations, triangulations, general position)."""

EDGE_CONVENTIONS = """\
P_rel = {0 <= x <= 1, x_e + x_f <= 1 for crossing edges}; P_ind = convex hull of the
incidence vectors of non-crossing edge sets; P_max = convex hull of triangulations (as edge
sets); M = number of edges of a spanning triangulation.
"""
"""The polytopes of the Kyoda-Imai-Takeuchi-Tajima claims."""

STATEMENTS: dict[str, dict[str, str]] = {
    "TI-prop1": {
        "statement": "In general position, two d-simplices intersect improperly iff they have a k-face and a j-face, k + j = d, that intersect.",
        "instances": "every d-simplex pair of random configurations, d = 2, 3, 4",
        "paper": "true",
    },
    "TI-prop2": {
        "statement": "P0 = P1, where P1 is the projection of P1' onto the d-simplex coordinates.",
        "instances": "pentagon+center; random 6- and 7-point planar; random 6-point in R^3",
        "paper": "true",
    },
    "TI-prop3": {
        "statement": "P2 ⊆ P0 always, and P2 ≠ P0 when n ≥ d+3 (give a point of P0 outside P2). For n = d+2 report whether they are equal.",
        "instances": "d = 2: n = 4, 5, 6; d = 3: n = 5, 6, 7",
        "paper": "true",
    },
    "TI-lemma1": {
        "statement": "d+3 points in general position in R^d have two triangulations sharing no d-simplex, and a d-simplex inside conv(A) used by neither.",
        "instances": "d = 2, 3, 4 random",
        "paper": "true",
    },
    "TI-pentagon": {
        "statement": "pentagon+center has 20 triangles and 16 triangulations. The vector with x = 1/2 on {123},{234},{345},{145},{125},{013},{024},{035},{014},{025} and 0 elsewhere satisfies Formulation 2 (is in P2; report whether it is a vertex). The odd-cycle cut x123+x234+x345+x145+x125 <= 2 cuts it off; the convex polygon cut (sum of all triangles <= M = 5) does not.",
        "instances": "pentagon+center",
        "paper": "as stated",
    },
    "TI-conj1": {
        "statement": "Every convex polygon cut is valid for P2: for V ⊆ A with A ∩ conv(V) = V, M = number of triangles of a spanning triangulation of V, sum of x_t over triangles t with vertices in V is <= M for all x in P2. Check both P2 over all triangles and P2 over empty triangles; a violation is a counterexample to the conjecture.",
        "instances": "every V of pentagon+center and of random 6-8 point configurations; then the search",
        "paper": "conjecture",
    },
    "TI-affine": {
        "statement": "The cocircuit equations define the affine hull of the incidence vectors of all triangulations (compare ranks exactly).",
        "instances": "random planar n = 5..8; random R^3 n = 5..7",
        "paper": "true (De Loera et al.)",
    },
    "TI-chambers": {
        "statement": "The chamber set-partitioning form and the cocircuit form give the same polytope P2.",
        "instances": "planar configurations, n <= 8",
        "paper": "true",
    },
    "TI-integral-weights": {
        "statement": "For minimum weight the LP relaxation of Formulation 2 (spanning) has integral optima on uniform random points; fractional optima appear for the unweighted (cardinality) objective.",
        "instances": "2D n = 10..320, 3D n = 10..30",
        "paper": "as stated",
    },
    "TI-tables": {
        "statement": "Formulation 2 for the spanning MWT has C(n,d) rows and one column per empty d-simplex; column counts for uniform points are close to Tables 2 and 3.",
        "instances": "2D n = 10..320, 3D n = 10..50",
        "paper": "tables",
    },
    "TI-figures": {
        "statement": "In R^3, Delaunay triangulations have more tetrahedra than minimum-cardinality ones, weight far from minimum weight, and larger max aspect ratio than the min-max-aspect-ratio triangulation.",
        "instances": "10 random sets of 10, 20, 30 points in the unit cube",
        "paper": "figures",
    },
    "KITT-pmax-face": {
        "statement": "sum x_e <= M is valid for P_ind and P_ind ∩ {sum x = M} = P_max.",
        "instances": "random planar n <= 8",
        "paper": "true",
    },
    "KITT-thm1": {
        "statement": "Convex polygon cut: for a convex polygon P ⊆ S with interior points I = S ∩ int conv(P), V = P ∪ I, the sum of x over edges with both ends in V and not on CH(V) is <= m = (max edges of a triangulation of V) − |CH(V)|, for every triangulation.",
        "instances": "random planar n <= 9",
        "paper": "true",
    },
    "KITT-prop2": {
        "statement": "For a convex m-gon in S with diagonal set E_m, sum over E_m of x <= m − 3 defines a face of P_ind; it is a facet iff no edge outside E_m crosses every triangulation of the m-gon.",
        "instances": "random planar n = 7, 8: every convex sub-polygon, both outcomes seen",
        "paper": "true",
    },
    "KITT-cor3": {
        "statement": "S a convex n-gon: the convex k-gon face is a facet iff its k points are consecutive.",
        "instances": "n = 6, 7, 8, all k-subsets, k = 4..n",
        "paper": "true",
    },
    "KITT-hexagon": {
        "statement": "Convex hexagon, diagonals only: P_rel with clique cuts and odd-cycle cuts still has fractional vertices; adding the convex polygon cuts gives an integral polytope equal to P_ind.",
        "instances": "convex 6-gon",
        "paper": "true",
    },
    "KITT-heptagon": {
        "statement": "Convex 7-gon: P_rel with clique, odd-cycle and all convex polygon cuts still has fractional vertices. Report them: the complete list of its vertices, one representative per orbit of the dihedral group (exact coordinates, orbit size, integral or not). The verifier regenerates the system from the points and checks each representative is a vertex (feasible, tight rows of rank 14), the orbit sizes, that the orbits are distinct, that the integral vertices are exactly the dissections, and completeness: along every edge at a listed vertex on which sum x increases the next vertex is listed (the vertex 0 is the unique minimum of sum x, so every vertex is reached by such edges).",
        "instances": "convex 7-gon",
        "paper": "true",
    },
    "KITT-pind-facets": {
        "statement": "Convex n-gon, diagonals only, n = 6, 7, 8: the facets of P_ind (the convex hull of the dissections, the stable-set polytope of the crossing graph) fall into the listed dihedral orbits, each classified as bound, crossing, clique, odd-cycle, convex-polygon or new (no cut family of KITT gives it: the missing cuts). Each listed row is valid on every dissection and has N affinely independent tight dissections; orbit sizes, disjointness, totals and families are recomputed by the verifier for every n. Completeness: the orbits come from the walk on the polar about 0 (the graph of its vertices and bounded edges is connected); for n = 6 the verifier re-proves it by double description; for n = 7 it rests on the claim's check that the expansion equals cddlib's facet list; for n = 8 (stored enumeration, docs/pind_facets8.cert.json, 290 s) it rests on the enumeration: the walk reached every neighbour of every expanded orbit, and the two D8-invariant orbits left unexpanded (the clique of the long diagonals, sum x <= 5) lose nothing by the vertex-figure rule of polytopes/facet_reserve.py, whose exact safety condition the claim re-checks on the final lists.",
        "instances": "convex 6-gon, 7-gon (enumerated) and 8-gon (stored enumeration)",
        "paper": "open",
    },
    "KITT-ellipse": {
        "statement": "Eight points on an ellipse of axis ratio 3/4 exist for which the min-weight LP over P_rel ∩ {sum x = M} with clique, odd-cycle and convex polygon cuts has a fractional optimum; the paper's has x14 = x58 = 2/3 and 1/3 on the other nonzero diagonals. Find such a rational instance (rational points on the ellipse) and report its optimum exactly.",
        "instances": "search",
        "paper": "instance exists",
    },
    "KITT-nt": {
        "statement": "Nemhauser-Trotter: the LP of the vertex-packing form max sum (U − c_e) x_e over P_rel has a half-integral optimum, and its integral coordinates agree with some optimal integer solution.",
        "instances": "random planar n <= 12",
        "paper": "true",
    },
    "KITT-prop4": {
        "statement": "If the packing problem with U_l < U < max c returns a triangulation, it is the MWT among triangulations using only edges shorter than U.",
        "instances": "random planar n <= 30",
        "paper": "true",
    },
    "YY-forms": {
        "statement": "The point-covering LP (1.1) over empty triangles and the edge form (1.2) have the same feasible set.",
        "instances": "planar n <= 8",
        "paper": "true",
    },
    "YY-polygon": {
        "statement": "For a convex (and any simple) polygon the LP has only integral extreme points and its optimum equals the O(n^3) dynamic program.",
        "instances": "convex n-gons n <= 12 (vertex check), simple polygons (optimum check) n <= 40",
        "paper": "true",
    },
    "YY-forced": {
        "statement": "Edges proved in every MWT by the β-skeleton (β = 1.17682), the YXY subgraph, or maximality get weight 1 in every optimal LP solution; edges proved out by the diamond test (angle π/4.6), independence, or the LMT condition get weight 0.",
        "instances": "random uniform planar n = 20..200",
        "paper": "true",
    },
    "YY-prop41": {
        "statement": "If the heuristics' edges leave only empty faces, every optimal extreme point of the LP is a triangulation.",
        "instances": "random uniform planar n = 20..200",
        "paper": "true",
    },
    "YY-kirsanov": {
        "statement": "The regular 13-gon with its center (rational approximation) has LP optimum strictly below the MWT weight: integrality gap just above 1. Report both values and the ratio.",
        "instances": "13-gon + center",
        "paper": "true",
    },
    "YY-circle": {
        "statement": "A center point with random points on a circle: instances solved by the LP (integral) but not by the LMT-skeleton heuristic.",
        "instances": "center + 49 random points on a circle",
        "paper": "exists",
    },
}
"""Per claim id: ``statement``, ``instances`` and ``paper`` (what the paper says)."""
