# %% [markdown]
# # The edge polytopes of Kyoda-Imai-Takeuchi-Tajima
#
# The edge formulation (KITT §2, §5): one coordinate per diagonal, $x_e + x_f \le 1$ for
# crossing diagonals ($P_{rel}$), strengthened by clique, odd-cycle and convex polygon cuts.
# $P_{ind}$ is the hull of the non-crossing edge sets.  KITT §3.1: for the convex hexagon the
# basic cuts leave fractional vertices but the convex polygon cuts give $P_{ind}$ (45
# vertices); for the heptagon even all three families leave fractional vertices.  §5 Prop. 2
# and Cor. 3 say which convex polygon faces are facets of $P_{ind}$.

# %%
# %matplotlib inline
import matplotlib
matplotlib.rcParams["figure.dpi"] = 70  # small PNGs in the saved notebook

# %%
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

# %% [markdown]
# ## Hexagon: basic cuts are not enough, convex polygon cuts are

# %%
basic = P_rel(H, cuts=["clique", "odd-cycle"])
full = P_rel(H, cuts=["clique", "odd-cycle", "convex-polygon"])
print(f"clique + odd-cycle: {len(basic.vertices)} vertices, {len(basic.fractional_vertices)} fractional")
print(f"+ convex polygon:   {len(full.vertices)} vertices, integral {full.is_integral().integral}, "
      f"equal to P_ind {full.equals(P_ind(H))}")
assert len(full.vertices) == 45 and full.is_integral().integral and full.equals(P_ind(H))
x = {e: v for e, v in basic.point_dict(basic.fractional_vertices[0]).items() if v}
plot_fractional(H, x, hull=True, title="a fractional vertex of P_rel + clique + odd-cycle")

# %% [markdown]
# ## Heptagon: still fractional
#
# Enumerating all vertices of the heptagon's polytope takes long, so vertices are found by exact
# LPs with random objectives; each optimum is checked to be a vertex (its tight constraints have
# rank 14, the number of diagonals).

# %%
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

# %% [markdown]
# ## Facets: KITT Prop. 2 and Cor. 3
#
# For a convex $k$-gon inside the point set, $\sum_{e \in E_k} x_e \le k - 3$ over its
# diagonals is a face of $P_{ind}$; Prop. 2: a facet iff no edge outside $E_k$ crosses every
# triangulation of the $k$-gon.  Below, on the convex 7-gon, the exact face of $P_{ind}$ (its
# dimension from the tight vertices) against Prop. 2's criterion and against "the $k$ points
# are consecutive" (Cor. 3 as stated in `docs/claims.md`, claim KITT-cor3).  The criterion and the
# exact computation agree everywhere; the facets are not only the consecutive polygons: a
# quadrilateral is a facet unless two opposite sides of it both skip a point of the 7-gon
# (then an edge joining two skipped points crosses both diagonals, as drawn in red).

# %%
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

# %%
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
