# %% [markdown]
# # Pentagon + center: 16 triangulations and a half-integral vertex of P2
#
# Tajima-Imai (TI) §2.5: the vertices 1..5 of a regular pentagon and its center 0 have 20
# triangles and 16 triangulations.  The relaxation $P_2$ of Formulation 2 (cocircuit form)
# has one more vertex than the triangulations: the point $x$ with $x_t = 1/2$ on
# {123, 234, 345, 145, 125, 013, 024, 035, 014, 025}.  The odd-cycle cut
# $x_{123}+x_{234}+x_{345}+x_{145}+x_{125} \le 2$ cuts it off; the convex polygon cut
# $\sum_t x_t \le M = 5$ does not.  Everything below is exact (rationals, cddlib GMP).

# %%
# %matplotlib inline
import matplotlib
matplotlib.rcParams["figure.dpi"] = 70  # small PNGs in the saved notebook

# %%
from fractions import Fraction
from geometry import count_triangulations, triangulations
from geometry.named import pentagon_center
from geometry.simplices import simplices
from polytopes.builders import P2
from polytopes.cuts import generate
from polytopes.separation import separate
from polytopes.edge import triangle_graph
from tripoly.plotting import (plot_configuration, plot_cut, plot_fractional,
                              plot_intersection_graph, plot_support, plot_triangulations)

A = pentagon_center()
print(A.name, [tuple(map(str, p)) for p in A.points])
plot_configuration(A, hull=True)

# %% [markdown]
# ## The 16 triangulations
#
# 11 use the center (5 triangles each), 5 do not (3 triangles).

# %%
Ts = sorted(triangulations(A), key=lambda T: (-len(T), T.sorted_simplices()))
print(len(simplices(A, 2)), "triangles,", len(Ts), "triangulations,",
      count_triangulations(A, fine=True), "of them spanning")
assert (len(simplices(A, 2)), len(Ts), count_triangulations(A, fine=True)) == (20, 16, 11)
plot_triangulations(A, Ts, ncols=8, size=1.5,
                    titles=[f"{len(T)} triangles" for T in Ts])

# %% [markdown]
# ## P2 has 17 vertices
#
# The 16 triangulations (their incidence vectors are exactly the integral vertices) and one
# fractional vertex, the half point of TI §2.5.

# %%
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

# %% [markdown]
# Its support, one triangle per panel: every point of the pentagon is covered twice.

# %%
plot_support(A, half, ncols=10, size=1.3)

# %% [markdown]
# ## The odd-cycle cut cuts it off
#
# In the intersection graph of the triangles, the five half triangles without vertex 0 form a
# 5-cycle (red), so at most 2 of them fit in a triangulation.

# %%
G = triangle_graph(A)
ears = [t for t in sorted(half) if 0 not in t]
cycle = list(G.graph.subgraph(ears).edges)
assert len(cycle) == 5 and all(d == 2 for _, d in G.graph.subgraph(ears).degree)
plot_intersection_graph(G, nodes=half, weights=half, highlight=ears, highlight_edges=cycle,
                        layout="circular", title="triangles with x = 1/2")

# %%
odd = next(c for c in generate("triangle-odd-cycle", G) if {t for t, _ in c.terms} == set(ears))
print(odd.name, "  lhs =", odd.lhs(half), "  rhs =", odd.rhs)
assert odd.lhs(half) == Fraction(5, 2) > odd.rhs == 2
plot_cut(A, odd, x=half, title="odd-cycle cut")

# %% [markdown]
# ## The convex polygon cuts do not
#
# TI Definition 1 with $V$ = all six points: the 20 triangles sum to at most
# $M = 2|V| - 2 - b = 5$; the half point meets it with equality.  No convex polygon cut of
# this configuration is violated, while separation finds 32 violated odd cycles.

# %%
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

# %% [markdown]
# Adding the one odd-cycle cut to $P_2$ leaves exactly the 16 triangulations.

# %%
Q = P.intersect([odd.constraint])
print(len(Q.vertices), "vertices, integral:", Q.is_integral().integral)
assert len(Q.vertices) == 16 and Q.is_integral().integral
