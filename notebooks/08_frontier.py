# %% [markdown]
# # At the frontier: the facets of $P_{ind}$ and the fractional vertices of the heptagon
#
# KITT §3.1: for the convex 7-gon, $P_{rel}$ with clique, odd-cycle and convex polygon cuts is
# still not integral, and the authors "have not devised practical cutting planes".  The
# missing cuts are the facets of $P_{ind}$ (the hull of the dissections, the stable-set
# polytope of the crossing graph) that no cut family gives.  tripoly lists the facets up to
# the dihedral group (`Polytope.facet_orbits()`, the walk on the polar about 0 of
# `polytopes/facet_orbits.py`) and classifies each orbit (`polytopes.classify`).

# %%
# %matplotlib inline
import matplotlib
matplotlib.rcParams["figure.dpi"] = 70  # small PNGs in the saved notebook

# %%
from collections import Counter
import matplotlib.pyplot as plt
from geometry.named import convex_polygon
from polytopes.classify import classify_facet, edge_context
from polytopes.edge import P_ind, P_rel
from tripoly.plotting import plot_fractional

rows = []
orbits = {}
for n in (5, 6, 7):
    A = convex_polygon(n)
    P = P_ind(A)
    Fo = P.facet_orbits()
    ctx = edge_context(A)
    fam = [(o, classify_facet(o.representative, ctx)) for o in Fo.orbits]
    orbits[n] = (A, P, fam)
    per = Counter()
    for o, f in fam:
        per[f] += o.size
    rows.append((n, len(P.vertices), Fo.group.order, Fo.n_total, len(Fo.orbits), dict(sorted(per.items()))))
print(f"{'n':>2} {'dissections':>11} {'group':>5} {'facets':>6} {'orbits':>6}  per family")
for n, d, g, f, k, per in rows:
    print(f"{n:>2} {d:>11} {g:>5} {f:>6} {k:>6}  {per}")
assert [r[3] for r in rows] == [11, 35, 283] and [r[4] for r in rows] == [3, 8, 34]
assert rows[2][5]["new"] == 176  # the missing cuts of the heptagon

# %% [markdown]
# ## The new facet classes of the heptagon
#
# 176 facets in 19 orbits of $D_7$ come from no known family.  Each is drawn by its orbit
# representative: the diagonals with their coefficients (width and label), the right-hand
# side in the title.

# %%
A7, P7, fam7 = orbits[7]
new = [o for o, f in fam7 if f == "new"]
fig, axes = plt.subplots(4, 5, figsize=(12.5, 10))
for ax, o in zip(axes.flat, new):
    r = o.representative
    x = {e: c for e, c in zip(P7.labels, r.coeffs) if c}
    plot_fractional(A7, x, ax=ax, label_integral=True, hull=True, title=f"<= {r.rhs}, orbit of {o.size}")
for ax in list(axes.flat)[len(new):]:
    ax.axis("off")
fig.tight_layout()
assert len(new) == 19

# %%
print(f"{'size':>4} {'rhs':>3}  coefficients")
for o in new:
    r = o.representative
    terms = " + ".join(f"{c}*x{e}" if c != 1 else f"x{e}" for e, c in zip(P7.labels, r.coeffs) if c)
    print(f"{o.size:>4} {str(r.rhs):>3}  {terms}")

# %% [markdown]
# ## Fractional vertices of the heptagon's cut polytope
#
# The complete list (974 orbits, 13,252 fractional vertices; `Polytope.vertex_orbits()`,
# about two minutes, see docs/polytopes.md) is long; here the orbits of the vertices the
# claim KITT-heptagon finds by exact LPs, each separated by new facets of $P_{ind}$.

# %%
from polytopes.classify import separate_exact
from proofs.claims_kitt import heptagon_fractional_vertices

Q7 = P_rel(A7, ["clique", "odd-cycle", "convex-polygon"])
frac, _, reps = heptagon_fractional_vertices()
facets7 = P7.facet_inequalities
fig, axes = plt.subplots(1, len(reps), figsize=(4.5 * len(reps), 4.5))
for ax, v in zip(list(axes) if len(reps) > 1 else [axes], reps):
    viol = separate_exact(v, facets7, P7.labels, edge_context(A7))
    fams = Counter(x.family for x in viol)
    plot_fractional(A7, Q7.point_dict(v), ax=ax, hull=True, title=f"violates {dict(fams)}")
    assert viol and set(fams) == {"new"}
fig.tight_layout()
print(len(frac), "fractional vertices in", len(reps), "orbits found by LP")
