# %% [markdown]
# # Yousefi-Young: the MWT heuristics and the LP
#
# Yousefi-Young §4: edges proved to be in every minimum weight triangulation (beta-skeleton,
# YXY subgraph, mutual nearest neighbours, maximality) get weight 1 in every optimal solution of
# the LP (1.1) over the empty triangles, and edges proved out (diamond test, independence, LMT)
# weight 0; when the heuristics leave only simple faces, the LP optimum is a triangulation
# (Prop. 4.1).  §1: on the regular 13-gon with its center the LP has an integrality gap just
# above 1 (Kirsanov).

# %%
# %matplotlib inline
import matplotlib
matplotlib.rcParams["figure.dpi"] = 70  # small PNGs in the saved notebook

# %%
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


# %% [markdown]
# ## The LP forces the same edges
#
# LP (1.2) over all empty triangles with the Yousefi-Young costs, solved by HiGHS and then
# certified exactly (`proofs.claims_yy.triangle_lp`: the optimal basis re-solved in rationals,
# the duals as exact combinations of the square-root lengths).  The weight of an edge is the sum
# of $x$ over the triangles on one side of it -- exact rationals.

# %%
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

# %% [markdown]
# ## The 13-gon with its center: the LP optimum is below the MWT

# %%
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

# %% [markdown]
# ## The integrality-gap frontier: the record of `tripoly search gap`
#
# YY §5 ask how large MWT / LP can be.  `tripoly search gap` anneals exact configurations on
# a grid -- the k-gon + center, perturbed, off-center, with an inner m-gon or several interior
# points -- with moves along the LP / MWT sensitivities (see `docs/search.md`, which lists the
# families and sizes searched and the best certified ratio of each); several interior points
# are certified by a checked branch-and-bound tree.  The best instance so far is still the
# 17-gon + center on the grid 1/100000, stored with its certificate in `docs/`.  Here the certificate is only checked (the search is not re-run):
# the independent verifier recomputes the LP from the points, checks its exact duals, the
# triangulation, the star lower bound of the MWT and the ratio's rigorous lower bound.

# %%
import json
from pathlib import Path
from proofs.certificate import points_of, read_certificate
from proofs.verifier import check

import proofs
docs = Path(proofs.__file__).resolve().parent.parent / "docs"  # the notebook runs anywhere
record = json.loads((docs / "gap-record.json").read_text())
cert = read_certificate(docs / "gap-record.cert.json")
assert points_of(cert["configuration"]) == [tuple(Fraction(c) for c in p) for p in record["points"]]
rep = check(cert)
print(rep.verdict, "--", rep.summary)
assert rep.verdict == "verified" and cert["numbers"]["ratio_lower"] > 1.0066
R = PointConfiguration(points_of(cert["configuration"]), name=record["name"])
plot_edge_sets(R, {"MWT": cert["witness"]["mwt"],
                   "LP optimum (x = 1/2)": [t for t, _ in cert["witness"]["lp"]["x"]]},
               labels=False, title=f"17-gon + center: MWT / LP >= {cert['numbers']['ratio_lower']:.6f}")
