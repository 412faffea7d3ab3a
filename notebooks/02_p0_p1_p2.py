# %% [markdown]
# # P0, P1 and P2 side by side
#
# Tajima-Imai §2.4.1 compares the LP relaxations of its three formulations:
# $P_0$ (stable set of d-simplices + volume), $P_1$ (the projection of $P_1'$, all
# i-simplices with lattice rows) and $P_2$ (cocircuit form).
#
# * **Prop. 2** $P_0 = P_1$;
# * **Prop. 3** $P_2 \subseteq P_0$, strictly once $n \ge d+3$;
# * **Lemma 1** $d+3$ points have two triangulations sharing no d-simplex, and a d-simplex
#   used by neither.
#
# $P_0$ has far too many vertices to enumerate (1,969 for a convex pentagon), so containment is
# settled by exact LPs over the H-descriptions, with a witness point when it fails.

# %%
# %matplotlib inline
import matplotlib
matplotlib.rcParams["figure.dpi"] = 70  # small PNGs in the saved notebook

# %%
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

# %% [markdown]
# ## Prop. 3: $P_2 \subseteq P_0$, and equality only for $n = d + 2$
#
# Each row of $P_0$ is maximized over $P_2$ (and conversely) by an exact LP.

# %%
witnesses = {}
for A in configs:
    p0, p2 = P0(A), P2(A)
    inside, back = contains_by_lp(p0, p2), contains_by_lp(p2, p0)
    witnesses[A.name] = (p0, back)
    verdict = "P0 = P2" if back.contained else f"P0 ⊄ P2 (violates {back.violated.name})"
    print(f"{A.name:22} n - d = {A.n - A.d}:  P2 ⊆ P0 {inside.contained} ({inside.n_lps} LPs);  {verdict}")
    assert inside.contained and back.contained == (A.n < A.d + 3)

# %% [markdown]
# A point of $P_0$ outside $P_2$ for a convex pentagon: it satisfies every intersection row
# and the volume row, but not the cocircuit equation of the hull edge drawn in green: the
# triangles on it sum to 3/2 instead of 1.

# %%
A = pentagon
p0, back = witnesses[A.name]
x = {t: v for t, v in p0.point_dict(back.witness).items() if v}
edge = ast.literal_eval(back.violated.name.split(" ", 1)[1])  # the row is named "cocircuit (i, j)"
print("x =", {"".join(map(str, t)): str(v) for t, v in x.items()})
print("violated:", back.violated.name, " lhs =", back.value, " rhs =", back.violated.rhs)
plot_cut(A, [edge], x=x, title=f"a point of P0 outside P2: cocircuit {edge}")

# %% [markdown]
# ## Prop. 2: $P_0 = P_1$
#
# Both inclusions are proved combinatorially on each instance (the max-lift maps $P_0$ into
# $P_1'$; every row of Formulation 0 is derived from rows of Formulation 1), and
# $P_1 \subseteq P_0$ is re-checked by exact LPs over $P_1'$ for the small ones.

# %%
for A in configs:
    a, b = p0_lifts_into_p1prime(A), p1_within_p0(A)
    lp = contains_by_lp(P0(A), P1prime(A)).contained if A.n <= 5 else "-"
    print(f"{A.name:22} P0 ⊆ P1: {a.holds} ({a.n_checked} rows)   P1 ⊆ P0: {b.holds} "
          f"({b.n_checked} rows)   by LP: {lp}")
    assert a.holds and b.holds and lp in (True, "-")

# %% [markdown]
# ## Lemma 1: two triangulations with no common d-simplex
#
# For $d + 3$ points in general position, in $d = 2, 3, 4$.

# %%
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

# %%
from matplotlib.figure import Figure
A, S, T = pairs[3]
fig = Figure(figsize=(8, 4), layout="constrained")
for k, (name, U) in enumerate([("S", S), ("T", T)]):
    plot_tetrahedralization(A, U, explode=0.35, ax=fig.add_subplot(1, 2, k + 1, projection="3d"),
                            title=f"{name}: {len(U)} tetrahedra")
fig
