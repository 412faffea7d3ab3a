# %% [markdown]
# # The ellipse of KITT Fig. 4
#
# Kyoda et al. §3.1: eight points on an ellipse of axis ratio 3/4 for which the minimum weight
# LP over $P_{rel} \cap \{\sum x = M\}$ with clique, odd-cycle and convex polygon cuts
# has a fractional optimum -- in the paper $x_{14} = x_{58} = 2/3$ and $1/3$ on the other
# nonzero diagonals.  The figure is missing from the text, so the instance is found again by a
# search over rational points of the ellipse (`proofs.claims_kitt_lp.ellipse_search`); the stored
# instance is certified by the claim check KITT-ellipse: the LP optimum is re-solved exactly
# (duals as exact combinations of the square-root edge lengths) and compared with the weights
# of all 132 triangulations.

# %%
# %matplotlib inline
import matplotlib
matplotlib.rcParams["figure.dpi"] = 70  # small PNGs in the saved notebook

# %%
import math
from fractions import Fraction
from geometry.named import ellipse_points
from proofs import claims_kitt_lp
from proofs.verifier import verify
from tripoly.plotting import plot_configuration, plot_fractional

ratio = claims_kitt_lp.ELLIPSE_RATIO
A = ellipse_points(list(claims_kitt_lp.ELLIPSE_T), ratio, name="ellipse:8:KITT-fig4")
print("t =", [str(t) for t in claims_kitt_lp.ELLIPSE_T], " (point = ((1-t²)/(1+t²), 3/4·2t/(1+t²)))")
print("points:", [tuple(map(str, p)) for p in A.points])
fig = plot_configuration(A, hull=True)
ax = fig.axes[0]
th = [2 * math.pi * k / 200 for k in range(201)]
ax.plot([math.cos(a) for a in th], [float(ratio) * math.sin(a) for a in th], color="0.8", lw=0.8, zorder=0)
fig

# %% [markdown]
# ## The certified fractional optimum

# %%
result = claims_kitt_lp.ellipse()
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

# %% [markdown]
# As in the paper, two diagonals carry 2/3 and the others 1/3 (here $x_{02} = x_{35} = 2/3$
# in tripoly's 0-based numbering); the hull edges, not coordinates of the LP, are 1.  No cut
# of the three families is violated, and the LP value lies strictly below the weight of every
# triangulation, so the cuts cannot close the gap on this instance.
