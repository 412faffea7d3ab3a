"""Build the notebooks of ``notebooks/`` from the Python cells below, execute them, save them.

Usage::

    .venv/bin/python tools/make_notebooks.py            # build and execute all seven
    .venv/bin/python tools/make_notebooks.py 01 07      # only these (name prefixes)
    .venv/bin/python tools/make_notebooks.py --no-execute

Each notebook is a list of cells (``md(...)`` / ``code(...)``) in :data:`NOTEBOOKS`, using
tripoly's public API only.  Execution uses nbclient with a kernel running *this* interpreter
(:func:`kernel_manager`), in a scratch directory, so nothing is written into the repository
besides the ``.ipynb`` files.  Outputs are kept small: figures as PNG at 70 dpi, and the
per-cell execution timestamps are stripped (:func:`clean`) so that regenerating gives small
diffs.  ``tests/test_notebooks.py`` executes the committed notebooks and checks that their
code cells are the ones written here.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import nbformat

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOK_DIR = ROOT / "notebooks"
TIMEOUT = 600
"""Seconds allowed per cell."""

SETUP = """\
%matplotlib inline
import matplotlib
matplotlib.rcParams["figure.dpi"] = 70  # small PNGs in the saved notebook"""


def md(text: str) -> tuple[str, str]:
    """A markdown cell."""
    return ("markdown", text.strip("\n"))


def code(text: str) -> tuple[str, str]:
    """A code cell."""
    return ("code", text.strip("\n"))


# =============================================================================== notebooks
NB01 = [
    md("""
# Pentagon + center: 16 triangulations and a half-integral vertex of P2

Tajima-Imai (TI) §2.5: the vertices 1..5 of a regular pentagon and its center 0 have 20
triangles and 16 triangulations.  The relaxation $P_2$ of Formulation 2 (cocircuit form)
has one more vertex than the triangulations: the point $x$ with $x_t = 1/2$ on
{123, 234, 345, 145, 125, 013, 024, 035, 014, 025}.  The odd-cycle cut
$x_{123}+x_{234}+x_{345}+x_{145}+x_{125} \\le 2$ cuts it off; the convex polygon cut
$\\sum_t x_t \\le M = 5$ does not.  Everything below is exact (rationals, cddlib GMP).
"""),
    code(SETUP),
    code("""
from fractions import Fraction
from geometry import count_triangulations, triangulations
from geometry.named import pentagon_center
from geometry.simplices import simplices
from polytopes.builders import P2
from polytopes.cuts import generate, separate
from polytopes.edge import triangle_graph
from tripoly.plotting import (plot_configuration, plot_cut, plot_fractional,
                              plot_intersection_graph, plot_support, plot_triangulations)

A = pentagon_center()
print(A.name, [tuple(map(str, p)) for p in A.points])
plot_configuration(A, hull=True)
"""),
    md("## The 16 triangulations\n\n11 use the center (5 triangles each), 5 do not (3 triangles)."),
    code("""
Ts = sorted(triangulations(A), key=lambda T: (-len(T), T.sorted_simplices()))
print(len(simplices(A, 2)), "triangles,", len(Ts), "triangulations,",
      count_triangulations(A, fine=True), "of them spanning")
assert (len(simplices(A, 2)), len(Ts), count_triangulations(A, fine=True)) == (20, 16, 11)
plot_triangulations(A, Ts, ncols=8, size=1.5,
                    titles=[f"{len(T)} triangles" for T in Ts])
"""),
    md("""
## P2 has 17 vertices

The 16 triangulations (their incidence vectors are exactly the integral vertices) and one
fractional vertex, the half point of TI §2.5.
"""),
    code("""
P = P2(A)
print(f"P2: dimension {P.dimension}, {len(P.vertices)} vertices, "
      f"{len(P.integral_vertices)} integral")
assert set(P.integral_vertices) == {T.incidence_vector(P.labels) for T in Ts}
(v,) = P.fractional_vertices
half = {t: val for t, val in P.point_dict(v).items() if val}
print("x = 1/2 on", " ".join("".join(map(str, t)) for t in sorted(half)))
TI = ["123", "234", "345", "145", "125", "013", "024", "035", "014", "025"]
assert {"".join(map(str, t)) for t in half} == set(TI) and set(half.values()) == {Fraction(1, 2)}
plot_fractional(A, half, title="the half point of TI §2.5")
"""),
    md("Its support, one triangle per panel: every point of the pentagon is covered twice."),
    code("plot_support(A, half, ncols=10, size=1.3)"),
    md("""
## The odd-cycle cut cuts it off

In the intersection graph of the triangles, the five half triangles without vertex 0 form a
5-cycle (red), so at most 2 of them fit in a triangulation.
"""),
    code("""
G = triangle_graph(A)
ears = [t for t in sorted(half) if 0 not in t]
cycle = list(G.graph.subgraph(ears).edges)
assert len(cycle) == 5 and all(d == 2 for _, d in G.graph.subgraph(ears).degree)
plot_intersection_graph(G, nodes=half, weights=half, highlight=ears, highlight_edges=cycle,
                        layout="circular", title="triangles with x = 1/2")
"""),
    code("""
odd = next(c for c in generate("triangle-odd-cycle", G) if {t for t, _ in c.terms} == set(ears))
print(odd.name, "  lhs =", odd.lhs(half), "  rhs =", odd.rhs)
assert odd.lhs(half) == Fraction(5, 2) > odd.rhs == 2
plot_cut(A, odd, x=half, title="odd-cycle cut")
"""),
    md("""
## The convex polygon cuts do not

TI Definition 1 with $V$ = all six points: the 20 triangles sum to at most
$M = 2|V| - 2 - b = 5$; the half point meets it with equality.  No convex polygon cut of
this configuration is violated, while separation finds 32 violated odd cycles.
"""),
    code("""
polygon_cuts = list(generate("triangle-convex-polygon", G))
whole = next(c for c in polygon_cuts if len(c.terms) == 20)
print(len(polygon_cuts), "convex polygon cuts; the largest:", whole.name,
      " lhs =", whole.lhs(half), " rhs =", whole.rhs)
assert whole.lhs(half) == whole.rhs == 5
assert max(c.violation(half) for c in polygon_cuts) <= 0
violated = separate(["triangle-odd-cycle", "triangle-convex-polygon"], G, half)
print("violated by the half point:", {f: sum(c.family == f for c in violated)
                                      for f in ("triangle-odd-cycle", "triangle-convex-polygon")})
plot_cut(A, whole, x=half, title="convex polygon cut, V = all points")
"""),
    md("Adding the one odd-cycle cut to $P_2$ leaves exactly the 16 triangulations."),
    code("""
Q = P.intersect([odd.constraint])
print(len(Q.vertices), "vertices, integral:", Q.is_integral().integral)
assert len(Q.vertices) == 16 and Q.is_integral().integral
"""),
]

NB02 = [
    md("""
# P0, P1 and P2 side by side

Tajima-Imai §2.4.1 compares the LP relaxations of its three formulations:
$P_0$ (stable set of d-simplices + volume), $P_1$ (the projection of $P_1'$, all
i-simplices with lattice rows) and $P_2$ (cocircuit form).

* **Prop. 2** $P_0 = P_1$;
* **Prop. 3** $P_2 \\subseteq P_0$, strictly once $n \\ge d+3$;
* **Lemma 1** $d+3$ points have two triangulations sharing no d-simplex, and a d-simplex
  used by neither.

$P_0$ has far too many vertices to enumerate (1,969 for a convex pentagon), so containment is
settled by exact LPs over the H-descriptions, with a witness point when it fails.
"""),
    code(SETUP),
    code("""
import ast
import itertools
from geometry import PointConfiguration, triangulations
from geometry.named import convex_polygon, pentagon_center, random_3d, random_uniform
from geometry.simplices import simplices
from formulations import formulation0, formulation1, formulation2
from polytopes.builders import P0, P1prime, P2
from polytopes.compare import contains_by_lp, p0_lifts_into_p1prime, p1_within_p0
from tripoly.plotting import plot_cut, plot_tetrahedralization, plot_triangulations

pentagon = PointConfiguration([[0, 0], [4, 0], [5, 3], [2, 5], [-1, 3]], name="integer pentagon")
configs = [convex_polygon(4), pentagon, pentagon_center(),
           random_uniform(7, 2, seed=3), random_3d(5, seed=1), random_3d(6, seed=1)]
print(f"{'configuration':22} n d | {'F0 vars/rows':>12} | {'F1 vars/rows':>12} | {'F2 vars/rows':>12}")
for A in configs:
    sizes = [f"{S.n_variables}/{S.n_rows}" for S in (formulation0(A), formulation1(A), formulation2(A))]
    print(f"{A.name:22} {A.n} {A.d} | {sizes[0]:>12} | {sizes[1]:>12} | {sizes[2]:>12}")
"""),
    md("""
## Prop. 3: $P_2 \\subseteq P_0$, and equality only for $n = d + 2$

Each row of $P_0$ is maximized over $P_2$ (and conversely) by an exact LP.
"""),
    code("""
witnesses = {}
for A in configs:
    p0, p2 = P0(A), P2(A)
    inside, back = contains_by_lp(p0, p2), contains_by_lp(p2, p0)
    witnesses[A.name] = (p0, back)
    verdict = "P0 = P2" if back.contained else f"P0 ⊄ P2 (violates {back.violated.name})"
    print(f"{A.name:22} n - d = {A.n - A.d}:  P2 ⊆ P0 {inside.contained} ({inside.n_lps} LPs);  {verdict}")
    assert inside.contained and back.contained == (A.n < A.d + 3)
"""),
    md("""
A point of $P_0$ outside $P_2$ for a convex pentagon: it satisfies every intersection row
and the volume row, but not the cocircuit equation of the hull edge drawn in green: the
triangles on it sum to 3/2 instead of 1.
"""),
    code("""
A = pentagon
p0, back = witnesses[A.name]
x = {t: v for t, v in p0.point_dict(back.witness).items() if v}
edge = ast.literal_eval(back.violated.name.split(" ", 1)[1])  # the row is named "cocircuit (i, j)"
print("x =", {"".join(map(str, t)): str(v) for t, v in x.items()})
print("violated:", back.violated.name, " lhs =", back.value, " rhs =", back.violated.rhs)
plot_cut(A, [edge], x=x, title=f"a point of P0 outside P2: cocircuit {edge}")
"""),
    md("""
## Prop. 2: $P_0 = P_1$

Both inclusions are proved combinatorially on each instance (the max-lift maps $P_0$ into
$P_1'$; every row of Formulation 0 is derived from rows of Formulation 1), and
$P_1 \\subseteq P_0$ is re-checked by exact LPs over $P_1'$ for the small ones.
"""),
    code("""
for A in configs:
    a, b = p0_lifts_into_p1prime(A), p1_within_p0(A)
    lp = contains_by_lp(P0(A), P1prime(A)).contained if A.n <= 5 else "-"
    print(f"{A.name:22} P0 ⊆ P1: {a.holds} ({a.n_checked} rows)   P1 ⊆ P0: {b.holds} "
          f"({b.n_checked} rows)   by LP: {lp}")
    assert a.holds and b.holds and lp in (True, "-")
"""),
    md("""
## Lemma 1: two triangulations with no common d-simplex

For $d + 3$ points in general position, in $d = 2, 3, 4$.
"""),
    code("""
pairs = {}
for A in [random_uniform(5, 2, seed=2), random_3d(6, seed=2), random_uniform(7, 4, seed=2)]:
    Ts = list(triangulations(A))
    S, T = next((S, T) for S, T in itertools.combinations(Ts, 2) if not S.simplices & T.simplices)
    neither = [s for s in simplices(A, A.d) if s not in S.simplices | T.simplices]
    pairs[A.d] = (A, S, T)
    print(f"d = {A.d}: {len(Ts)} triangulations; disjoint pair of sizes {len(S)}, {len(T)}; "
          f"{len(neither)} d-simplices in neither, e.g. {neither[0]}")
    assert neither
A, S, T = pairs[2]
plot_triangulations(A, [S, T], titles=["S", "T (no triangle of S)"], size=2.6)
"""),
    code("""
from matplotlib.figure import Figure
A, S, T = pairs[3]
fig = Figure(figsize=(8, 4), layout="constrained")
for k, (name, U) in enumerate([("S", S), ("T", T)]):
    plot_tetrahedralization(A, U, explode=0.35, ax=fig.add_subplot(1, 2, k + 1, projection="3d"),
                            title=f"{name}: {len(U)} tetrahedra")
fig
"""),
]

NB03 = [
    md("""
# The edge polytopes of Kyoda-Imai-Takeuchi-Tajima

The edge formulation (KITT §2, §5): one coordinate per diagonal, $x_e + x_f \\le 1$ for
crossing diagonals ($P_{rel}$), strengthened by clique, odd-cycle and convex polygon cuts.
$P_{ind}$ is the hull of the non-crossing edge sets.  KITT §3.1: for the convex hexagon the
basic cuts leave fractional vertices but the convex polygon cuts give $P_{ind}$ (45
vertices); for the heptagon even all three families leave fractional vertices.  §5 Prop. 2
and Cor. 3 say which convex polygon faces are facets of $P_{ind}$.
"""),
    code(SETUP),
    code("""
import itertools
from collections import Counter
from matplotlib.figure import Figure
from geometry.named import convex_polygon
from polytopes import exact_rank
from polytopes.cuts import convex_polygon_face, prop2_facet_criterion
from polytopes.edge import P_ind, P_rel, edge_graph
from tripoly.plotting import plot_cut, plot_fractional, plot_intersection_graph

H = convex_polygon(6)
G = edge_graph(H)
print(G)
plot_intersection_graph(G, layout="geometric", title="crossing diagonals of the hexagon")
"""),
    md("## Hexagon: basic cuts are not enough, convex polygon cuts are"),
    code("""
basic = P_rel(H, cuts=["clique", "odd-cycle"])
full = P_rel(H, cuts=["clique", "odd-cycle", "convex-polygon"])
print(f"clique + odd-cycle: {len(basic.vertices)} vertices, {len(basic.fractional_vertices)} fractional")
print(f"+ convex polygon:   {len(full.vertices)} vertices, integral {full.is_integral().integral}, "
      f"equal to P_ind {full.equals(P_ind(H))}")
assert len(full.vertices) == 45 and full.is_integral().integral and full.equals(P_ind(H))
x = {e: v for e, v in basic.point_dict(basic.fractional_vertices[0]).items() if v}
plot_fractional(H, x, hull=True, title="a fractional vertex of P_rel + clique + odd-cycle")
"""),
    md("""
## Heptagon: still fractional

Enumerating all vertices of the heptagon's polytope takes long, so vertices are found by exact
LPs with random objectives; each optimum is checked to be a vertex (its tight constraints have
rank 14, the number of diagonals).
"""),
    code("""
import random
S = convex_polygon(7)
Q = P_rel(S, cuts=["clique", "odd-cycle", "convex-polygon"])
print(len(Q.labels), "diagonals,", len(Q.constraints), "constraints")
rng = random.Random(1)
found = []
for _ in range(300):
    r = Q.optimize({e: rng.randint(0, 9) for e in Q.labels}, "max")
    if any(v.denominator != 1 for v in r.vertex) and r.vertex not in found:
        found.append(r.vertex)
for v in found:
    tight = [c.coeffs for c in Q.constraints if c.value(v) == c.rhs]
    assert exact_rank(tight) == len(Q.labels)  # a vertex
print(len(found), "fractional vertices found; values:",
      sorted({str(val) for v in found for val in v if val.denominator != 1}))
assert found
fig = Figure(figsize=(9, 3.2), layout="constrained")
for k, v in enumerate(found[:3]):
    plot_fractional(S, {e: val for e, val in Q.point_dict(v).items() if val}, hull=True,
                    ax=fig.add_subplot(1, 3, k + 1), title=f"fractional vertex {k + 1}")
fig
"""),
    md("""
## Facets: KITT Prop. 2 and Cor. 3

For a convex $k$-gon inside the point set, $\\sum_{e \\in E_k} x_e \\le k - 3$ over its
diagonals is a face of $P_{ind}$; Prop. 2: a facet iff no edge outside $E_k$ crosses every
triangulation of the $k$-gon.  Below, on the convex 7-gon, the exact face of $P_{ind}$ (its
dimension from the tight vertices) against Prop. 2's criterion and against "the $k$ points
are consecutive" (Cor. 3 as stated in `docs/claims.md`, claim KITT-cor3).  The criterion and the
exact computation agree everywhere; the facets are not only the consecutive polygons: a
quadrilateral is a facet unless two opposite sides of it both skip a point of the 7-gon
(then an edge joining two skipped points crosses both diagonals, as drawn in red).
"""),
    code("""
Pi = P_ind(S)
GS = edge_graph(S)
print(f"P_ind of the 7-gon: {len(Pi.vertices)} vertices, dimension {Pi.dimension}")
def consecutive(sub, n=7):
    return any(set(sub) == {(s + i) % n for i in range(len(sub))} for s in range(n))
rows = []
for k in range(4, 8):
    for sub in itertools.combinations(range(7), k):
        face = Pi.face(convex_polygon_face(GS, sub).constraint)
        crit, witness = prop2_facet_criterion(GS, sub)
        rows.append((k, sub, face.is_facet, crit, consecutive(sub), witness))
print(" k  subsets  facets  Prop.2 agrees  consecutive")
for k in range(4, 8):
    R = [r for r in rows if r[0] == k]
    print(f"{k:2} {len(R):8} {sum(r[2] for r in R):7} {sum(r[2] == r[3] for r in R):14} "
          f"{sum(r[4] for r in R):12}")
assert all(r[2] == r[3] for r in rows)  # Prop. 2's criterion = exact facet test
print("facets that are not consecutive:", [r[1] for r in rows if r[2] and not r[4]][:4], "...")
"""),
    code("""
fig = Figure(figsize=(9, 3.4), layout="constrained")
picks = [next(r for r in rows if r[0] == 4 and r[4]), next(r for r in rows if r[0] == 4 and r[2] and not r[4]),
         next(r for r in rows if r[0] == 4 and not r[2])]
for k, (size, sub, facet, _, consec, witness) in enumerate(picks):
    ax = fig.add_subplot(1, 3, k + 1)
    plot_cut(S, convex_polygon_face(GS, sub), ax=ax, hull=True,
             title=f"{sub}: {'facet' if facet else 'not a facet'}")
    if witness is not None:
        (a, b) = witness
        ax.plot(*zip(*[[float(c) for c in S.points[i]] for i in (a, b)]), color="red", lw=2.5,
                label=f"{a}{b} crosses every triangulation")
        ax.legend(fontsize=7, loc="lower center")
fig
"""),
]

NB04 = [
    md("""
# The ellipse of KITT Fig. 4

Kyoda et al. §3.1: eight points on an ellipse of axis ratio 3/4 for which the minimum weight
LP over $P_{rel} \\cap \\{\\sum x = M\\}$ with clique, odd-cycle and convex polygon cuts
has a fractional optimum -- in the paper $x_{14} = x_{58} = 2/3$ and $1/3$ on the other
nonzero diagonals.  The figure is missing from the text, so the instance is found again by a
search over rational points of the ellipse (`proofs.claims_kitt.ellipse_search`); the stored
instance is certified by the claim check KITT-ellipse: the LP optimum is re-solved exactly
(duals as exact combinations of the square-root edge lengths) and compared with the weights
of all 132 triangulations.
"""),
    code(SETUP),
    code("""
import math
from fractions import Fraction
from geometry.named import ellipse_points
from proofs import claims_kitt
from proofs.verifier import verify
from tripoly.plotting import plot_configuration, plot_fractional

ratio = claims_kitt.ELLIPSE_RATIO
A = ellipse_points(list(claims_kitt.ELLIPSE_T), ratio, name="ellipse:8:KITT-fig4")
print("t =", [str(t) for t in claims_kitt.ELLIPSE_T], " (point = ((1-t²)/(1+t²), 3/4·2t/(1+t²)))")
print("points:", [tuple(map(str, p)) for p in A.points])
fig = plot_configuration(A, hull=True)
ax = fig.axes[0]
th = [2 * math.pi * k / 200 for k in range(201)]
ax.plot([math.cos(a) for a in th], [float(ratio) * math.sin(a) for a in th], color="0.8", lw=0.8, zorder=0)
fig
"""),
    md("## The certified fractional optimum"),
    code("""
result = claims_kitt.ellipse()
print(result.verdict, "--", verify(result.certificate))
n = result.numbers
print(f"LP optimum {n['lp_value']:.9f} < lightest triangulation {n['min_triangulation_weight']:.9f} "
      f"(of {n['triangulations']})")
x = {tuple(e): Fraction(v) for e, v in result.certificate["witness"]["lp"]["x"]}
print("nonzero diagonals:", {f"{i}{j}": str(v) for (i, j), v in sorted(x.items())})
assert result.verdict == "verified" and set(x.values()) == {Fraction(1, 3), Fraction(2, 3)}
fig = plot_fractional(A, x, hull=True, title="KITT Fig. 4: the fractional minimum weight optimum")
ax = fig.axes[0]
ax.plot([math.cos(a) for a in th], [float(ratio) * math.sin(a) for a in th], color="0.8", lw=0.8, zorder=0)
fig
"""),
    md("""
As in the paper, two diagonals carry 2/3 and the others 1/3 (here $x_{02} = x_{35} = 2/3$
in tripoly's 0-based numbering); the hull edges, not coordinates of the LP, are 1.  No cut
of the three families is violated, and the LP value lies strictly below the weight of every
triangulation, so the cuts cannot close the gap on this instance.
"""),
]

NB05 = [
    md("""
# Minimum weight triangulation experiments (TI §4)

Tables 2 and 3 of Tajima-Imai: the size of Formulation 2 for the spanning MWT of uniform
random points ($\\binom{n}{d}$ rows, one column per empty d-simplex) and the solve times;
Figs. 5-7: in $R^3$, the Delaunay triangulation against the minimum weight, minimum
cardinality and min-max aspect ratio triangulations.  Everything comes from
`formulations.experiments`; $n$ is kept small so that the notebook stays fast (the paper goes
to $n = 320$ in 2D and $n = 50$ in 3D, and uses 10 sets of 10, 20 and 30 points for the
figures).
"""),
    code(SETUP),
    md("""
## Tables 2 and 3: size and time

One random set per size (`experiments.table_rows`): Formulation 2 over the empty simplices,
solved by HiGHS with a certified bound.  "IP" is the time to the integer optimum (the LP
relaxation, plus branch and bound when it is fractional); "others" is the rest (empty
simplices, model, costs, certificate, exact check).  The paper's times are from an IBM
RS/6000 990 in 1998.
"""),
    code("""
from matplotlib.figure import Figure
from formulations import experiments
from tripoly.plotting import plot_experiment, plot_table

rows = experiments.table_rows(ns2=(10, 20, 30, 40, 80), ns3=(10, 20), seed=0)
table2 = [r for r in rows if r["d"] == 2]
table3 = [r for r in rows if r["d"] == 3]
assert all(r["rows"] == r["rows_paper"] for r in rows)  # C(n, d) rows, as in the paper
print(" d    n   rows  columns (paper)  LP integral  guarantee        IP s  others s")
for r in rows:
    print(f"{r['d']:2} {r['n']:4} {r['rows']:6} {r['columns']:8} ({r['columns_paper']:6})"
          f"  {str(r['lp_integral']):>11}  {r['guarantee']:15} {r['ip_seconds']:5.2f} {r['other_seconds']:8.2f}")
"""),
    code("""
def paper(table):  # the whole paper table, n -> (rows, columns, IP s, others s)
    return [{"n": n, "rows": r, "columns": c, "ip_seconds": ip, "other_seconds": o}
            for n, (r, c, ip, o) in table.items()]

fig = Figure(figsize=(10, 7), layout="constrained")
for k, (table, ref, what) in enumerate([(table2, experiments.TABLE2, "Table 2 (2D)"),
                                        (table3, experiments.TABLE3, "Table 3 (3D)")]):
    plot_table(table, "n", ["rows", "columns"], paper=paper(ref), ax=fig.add_subplot(2, 2, k + 1),
               title=f"{what}: size of Formulation 2")
    plot_table(table, "n", ["ip_seconds", "other_seconds"], paper=paper(ref),
               ax=fig.add_subplot(2, 2, k + 3), title=f"{what}: seconds")
fig
"""),
    md("""
## Figs. 5-7: Delaunay against the optimal triangulations in $R^3$

D = Delaunay, W = minimum weight (total triangle area), C = minimum cardinality, AR = minimum
maximum aspect ratio.  The paper's experiment -- 10 random sets of 10, 20 and 30 points in
the unit cube -- takes about 6 minutes: `benchmarks/bench_figures.py` runs it
(`experiments.figures_data`) and writes `docs/figures_data.json`, which is plotted here
(without that file, three sets of 8 to 14 points are solved on the spot).  Each entry
carries its guarantee: one 30-point minimum cardinality is HiGHS' word only (see
`docs/performance.md`).
"""),
    code("""
import json
from pathlib import Path

import formulations

saved = Path(formulations.__file__).resolve().parent.parent / "docs" / "figures_data.json"
if saved.exists():
    data = json.loads(saved.read_text())
else:
    data = experiments.figures_data(sizes=(8, 10, 12, 14), seeds=range(3))
unproven = [(r["n"], r["seed"], k) for r in data["instances"] for k in ("W", "C", "AR") if not r[k]["optimal"]]
print(len(data["instances"]), "point sets; not proven optimal:", unproven)
fig = Figure(figsize=(12, 3.8), layout="constrained")
for k, q in enumerate(["cardinality", "weight", "max_aspect_ratio"]):
    ar = q == "max_aspect_ratio"  # slivers: log scale, medians
    plot_experiment(data, q, ax=fig.add_subplot(1, 3, k + 1), logy=ar, center="median" if ar else "mean",
                    title=f"Fig. {5 + k}: {q.replace('_', ' ')}")
fig
"""),
    code("""
print("  n  sets  D more tetrahedra than C  D heavier than W  D worse aspect ratio than AR")
for n, s in data["summary"].items():
    print(f"{n:>3} {s['instances']:5} {s['D_more_tetrahedra_than_C']:25} {s['D_heavier_than_W']:17} "
          f"{s['D_worse_aspect_ratio_than_AR']:29}")
"""),
    md("""
Reproducibility: the first point set solved again here gives the saved optima (the optimal
value of each objective; an optimal triangulation need not be unique, so for C only the
cardinality and for AR only the maximum aspect ratio are compared).
"""),
    code("""
first = data["instances"][0]
again = experiments.figure_instance(first["n"], first["seed"])
close = lambda a, b: abs(a - b) <= 1e-9 * abs(b)  # noqa: E731
assert again["D"]["cardinality"] == first["D"]["cardinality"] and close(again["D"]["weight"], first["D"]["weight"])
assert close(again["W"]["weight"], first["W"]["weight"])
assert again["C"]["cardinality"] == first["C"]["cardinality"]
assert close(again["AR"]["max_aspect_ratio"], first["AR"]["max_aspect_ratio"])
for k, q in (("D", "weight"), ("W", "weight"), ("C", "cardinality"), ("AR", "max_aspect_ratio")):
    print(k, q, again[k][q], again[k].get("guarantee", "Delaunay, checked exactly"))
"""),
    md("""
As in the paper: the Delaunay triangulation tends to have more tetrahedra than the minimum
cardinality one and is far from minimum weight; its maximum aspect ratio is often larger
than the optimum (a flat tetrahedron on the hull can force a huge ratio on every
triangulation, hence the log scale and the medians in Fig. 7).
"""),
]

NB06 = [
    md("""
# Yousefi-Young: the MWT heuristics and the LP

Yousefi-Young §4: edges proved to be in every minimum weight triangulation (beta-skeleton,
YXY subgraph, mutual nearest neighbours, maximality) get weight 1 in every optimal solution of
the LP (1.1) over the empty triangles, and edges proved out (diamond test, independence, LMT)
weight 0; when the heuristics leave only simple faces, the LP optimum is a triangulation
(Prop. 4.1).  §1: on the regular 13-gon with its center the LP has an integrality gap just
above 1 (Kirsanov).
"""),
    code(SETUP),
    code("""
import math
from fractions import Fraction
from geometry import PointConfiguration
from geometry.named import random_uniform
from formulations.mwt import mwt_skeleton, solve_mwt
from formulations.objectives import linear_cost
from proofs.claims_yy import triangle_lp
from tripoly.plotting import plot_edge_sets, plot_fractional, plot_triangulation

A = random_uniform(40, 2, seed=5)
P, hull, sk = mwt_skeleton(A)
E = [tuple(map(int, e)) for e in sk.edges]
fixed = [e for e, f in zip(E, sk.fixed_in) if f]
undecided = [e for e, a, f in zip(E, sk.alive, sk.fixed_in) if a and not f]
out = [e for e, a in zip(E, sk.alive) if not a]
print(f"{len(E)} candidate edges (after the diamond test): {len(fixed)} in every MWT, "
      f"{len(out)} proved out, {len(undecided)} undecided")
print("in, by rule:", sk.reason_in)
print("out, by rule:", sk.reason_out)
plot_edge_sets(A, {"in every MWT": fixed, "undecided": undecided}, labels=False,
               title="skeleton heuristics on 40 random points")
"""),
    md("""
## The LP forces the same edges

LP (1.2) over all empty triangles with the Yousefi-Young costs, solved by HiGHS and then
certified exactly (`proofs.claims_yy.triangle_lp`: the optimal basis re-solved in rationals,
the duals as exact combinations of the square-root lengths).  The weight of an edge is the sum
of $x$ over the triangles on one side of it -- exact rationals.
"""),
    code("""
def edge_weights(A, tris, x):
    side = {}
    for t, v in zip(tris, x):
        for a, b, c in ((t[0], t[1], t[2]), (t[0], t[2], t[1]), (t[1], t[2], t[0])):
            key = ((a, b), A.orientation((a, b, c)))
            side[key] = side.get(key, 0) + v
    return lambda e: max(side.get((e, 1), 0), side.get((e, -1), 0))

T = triangle_lp(A)
x = [T.lp.x.get(j, Fraction(0)) for j in range(len(T.tris))]
w = edge_weights(A, T.tris, x)
print(f"{len(T.tris)} empty triangles; optimum certified: {T.lp.optimal}, integral: {T.integral}")
print("LP weight of the fixed edges:", sorted({str(w(e)) for e in fixed}),
      "  of the edges proved out:", sorted({str(w(e)) for e in out}))
assert T.lp.optimal and all(w(e) == 1 for e in fixed) and all(w(e) == 0 for e in out)
r = solve_mwt(A)
assert set(fixed) <= {tuple(sorted(p)) for t in r["triangulation"] for p in ((t[0], t[1]), (t[0], t[2]), (t[1], t[2]))}
assert sorted(tuple(sorted(t)) for t in r["triangulation"]) == sorted(T.support)  # Prop. 4.1
print(f"MWT by the heuristics + dynamic programming: {len(r['triangulation'])} triangles, the LP's support")
plot_triangulation(A, r["triangulation"], labels=False, title="the MWT = the LP optimum")
"""),
    md("## The 13-gon with its center: the LP optimum is below the MWT"),
    code("""
pts = [(0.0, 0.0)] + [(math.cos(2 * math.pi * k / 13), math.sin(2 * math.pi * k / 13)) for k in range(13)]
B = PointConfiguration.from_floats(pts, denominator=10**6, name="13-gon + center")
TB = triangle_lp(B)
ip = solve_mwt(B, formulation="plain")  # HiGHS branch and bound over the same columns
mwt_tris = sorted(tuple(sorted(t)) for t in ip["triangulation"])
mwt = linear_cost(B, TB.tris, "weight").total([TB.tris.index(t) for t in mwt_tris])  # exact
print(f"LP optimum {float(TB.lp.value):.9f}  (certified: {TB.lp.optimal}, values {sorted({str(v) for v in TB.lp.x.values()})})")
print(f"MWT weight {float(mwt):.9f}  (exact weight of HiGHS' branch-and-bound optimum)")
print(f"integrality gap {float(mwt) / float(TB.lp.value):.6f}")
assert TB.lp.optimal and (TB.lp.value - mwt).sign() < 0
from matplotlib.figure import Figure
fig = Figure(figsize=(8, 4), layout="constrained")
plot_triangulation(B, mwt_tris, ax=fig.add_subplot(1, 2, 1), title="MWT")
plot_fractional(B, {TB.tris[j]: v for j, v in TB.lp.x.items()}, ax=fig.add_subplot(1, 2, 2),
                title="LP optimum: 1/2 on 26 triangles")
fig
"""),
]

NB07 = [
    md("""
# Counterexample search: is P2 integral?

The half point of pentagon+center (notebook 01) shows that $P_2$ can have fractional
vertices.  How common are they?  `tripoly.search` draws random configurations, evaluates a
claim on each ("P2 over all triangles has only integral vertices"), shrinks every
counterexample (simpler coordinates, fewer points) and stores everything in SQLite, so a
search can be stopped and resumed.  Here: 40 trials of 6 uniform random points, in-process.
"""),
    code(SETUP),
    code("""
import tempfile
from fractions import Fraction
from pathlib import Path
from geometry.configuration import PointConfiguration
from polytopes.builders import P2
from proofs.verifier import verify
from tripoly.search import SearchParams, Store, search
from tripoly.plotting import plot_configuration, plot_fractional, plot_support

store = Path(tempfile.mkdtemp()) / "search.sqlite"
params = SearchParams("p2-integral", 6, 2, "uniform", seed=1)
report = search(params, 40, str(store), workers=1, progress=False)
print(f"{report.trials} trials, {report.counterexamples} counterexamples, outcomes {report.outcomes}")
again = search(params, 40, str(store), workers=1, progress=False)
print("re-running the same search:", again.new_trials, "new trials (resumed from the store)")
assert again.new_trials == 0 and report.counterexamples > 0
"""),
    md("## Reading the store"),
    code("""
with Store(store) as st:
    print(st.summary(params.run_key()))
    found = st.counterexamples(params.run_key())
best = found[0]
print(f"smallest: trial {best['trial']}, {best['n']} points, shrunk to {best['shrunk_n']}")
print("drawn:  ", best["points"])
print("shrunk: ", best["shrunk_points"])
"""),
    code("""
from matplotlib.figure import Figure
original = PointConfiguration(best["points"], name=f"trial {best['trial']}: as drawn")
shrunk = PointConfiguration(best["shrunk_points"], name="after shrinking")
fig = Figure(figsize=(8, 4), layout="constrained")
plot_configuration(original, ax=fig.add_subplot(1, 2, 1), hull=True)
plot_configuration(shrunk, ax=fig.add_subplot(1, 2, 2), hull=True)
fig
"""),
    md("""
## The fractional vertex

The certificate stores the vertex; the independent verifier (`proofs.verifier`) re-checks
from the coordinates that it satisfies Formulation 2, is a vertex and is fractional, and the
polytope is rebuilt to see it among $P_2$'s vertices.
"""),
    code("""
cert = best["certificate"]
print(verify(cert))
x = {tuple(t): Fraction(v) for t, v in cert["witness"]["vertex"]}
P = P2(shrunk)
assert tuple(x.get(t, 0) for t in P.labels) in P.fractional_vertices
print(f"P2 of the shrunk configuration: {len(P.vertices)} vertices, {len(P.fractional_vertices)} fractional")
plot_fractional(shrunk, x, title="fractional vertex of P2")
"""),
    code("plot_support(shrunk, x, ncols=10, size=1.3)"),
]

NOTEBOOKS: dict[str, list[tuple[str, str]]] = {
    "01_pentagon_center": NB01,
    "02_p0_p1_p2": NB02,
    "03_edge_polytopes": NB03,
    "04_ellipse": NB04,
    "05_mwt_experiments": NB05,
    "06_yousefi_young": NB06,
    "07_search": NB07,
}

REQUIRES: dict[str, tuple[str, ...]] = {
    "04_ellipse": ("proofs.claims_kitt",),
    "06_yousefi_young": ("proofs.claims_yy",),
    "05_mwt_experiments": ("formulations.experiments",),
}
"""Modules written by other engineers that a notebook waits on (its test skips until then)."""


# =============================================================================== machinery
def build(name: str) -> nbformat.NotebookNode:
    """The unexecuted notebook ``name`` (a key of :data:`NOTEBOOKS`)."""
    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    nb.metadata["language_info"] = {"name": "python"}
    for kind, text in NOTEBOOKS[name]:
        cell = nbformat.v4.new_markdown_cell(text) if kind == "markdown" else nbformat.v4.new_code_cell(text)
        cell.pop("id", None)
        nb.cells.append(cell)
    nb.nbformat, nb.nbformat_minor = 4, 4  # no cell ids: stable diffs
    return nb


def kernel_manager() -> Any:
    """A kernel manager whose kernel runs this interpreter (``sys.executable``).

    The ``python3`` kernelspec is used when it launches ``python`` (which jupyter_client
    replaces by ``sys.executable``) or this very interpreter; otherwise a private
    kernelspec in a temporary directory points at ``sys.executable``.
    """
    from jupyter_client.kernelspec import KernelSpecManager, NoSuchKernel
    from jupyter_client.manager import KernelManager

    names = {"python", f"python{sys.version_info[0]}", f"python{sys.version_info[0]}.{sys.version_info[1]}"}
    try:
        argv0 = KernelSpecManager().get_kernel_spec("python3").argv[0]
        ok = argv0 in names or Path(argv0).resolve() == Path(sys.executable).resolve()
    except NoSuchKernel:
        ok = False
    if ok:
        return KernelManager(kernel_name="python3")
    kdir = Path(tempfile.mkdtemp(prefix="tripoly-kernels-"))
    spec = kdir / "python3"
    spec.mkdir()
    (spec / "kernel.json").write_text(json.dumps({
        "argv": [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
        "display_name": "Python 3 (tripoly)", "language": "python",
    }))  # fmt: skip
    return KernelManager(
        kernel_name="python3", kernel_spec_manager=KernelSpecManager(kernel_dirs=[str(kdir)])
    )


def execute(nb: nbformat.NotebookNode, cwd: str | Path, timeout: int = TIMEOUT) -> nbformat.NotebookNode:
    """Run every cell in a kernel started in ``cwd``; raises on the first failing cell."""
    from nbclient import NotebookClient

    client = NotebookClient(
        nb, timeout=timeout, kernel_name="python3", km=kernel_manager(),
        resources={"metadata": {"path": str(cwd)}}, allow_errors=False,
    )  # fmt: skip
    client.execute()
    return nb


def shrink_png(data: str, colors: int = 128) -> str:
    """A base64 PNG re-encoded with a ``colors``-entry palette (about a third of the bytes;
    the figures are flat colours, so nothing visible is lost)."""
    import base64
    import io

    from PIL import Image

    img = Image.open(io.BytesIO(base64.b64decode(data))).convert("RGB")
    out = io.BytesIO()
    img.quantize(colors).save(out, format="PNG", optimize=True)
    small = base64.b64encode(out.getvalue()).decode("ascii")
    return small if len(small) < len(data) else data


def clean(nb: nbformat.NotebookNode) -> nbformat.NotebookNode:
    """Strip execution timestamps and kernel noise (stderr warnings), shrink the PNGs."""
    for k in ("widgets", "papermill"):
        nb.metadata.pop(k, None)
    for cell in nb.cells:
        cell.metadata.pop("execution", None)
        if cell.cell_type != "code":
            continue
        cell.outputs = [
            o for o in cell.outputs if not (o.output_type == "stream" and o.get("name") == "stderr")
        ]
        for o in cell.outputs:
            if "image/png" in o.get("data", {}):
                o["data"]["image/png"] = shrink_png(o["data"]["image/png"])
    return nb


def make(name: str, run: bool = True) -> tuple[Path, float]:
    """Build (and execute) one notebook into ``notebooks/NAME.ipynb``; returns (path, seconds)."""
    nb = build(name)
    t0 = time.perf_counter()
    if run:
        with tempfile.TemporaryDirectory(prefix="tripoly-nb-") as cwd:
            execute(nb, cwd)
    seconds = time.perf_counter() - t0
    path = NOTEBOOK_DIR / f"{name}.ipynb"
    NOTEBOOK_DIR.mkdir(exist_ok=True)
    nbformat.write(clean(nb), str(path))
    return path, seconds


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("names", nargs="*", help="notebook name prefixes (default: all)")
    parser.add_argument("--no-execute", action="store_true", help="write the cells without outputs")
    args = parser.parse_args(argv)
    chosen = [n for n in NOTEBOOKS if not args.names or any(n.startswith(p) for p in args.names)]
    if not chosen:
        parser.error(f"no notebook matches {args.names}; names: {', '.join(NOTEBOOKS)}")
    for name in chosen:
        path, seconds = make(name, run=not args.no_execute)
        size = path.stat().st_size
        print(f"{path.relative_to(ROOT)}: {seconds:.1f} s, {size / 1024:.0f} KiB")
    return 0


if __name__ == "__main__":
    sys.exit(main())
