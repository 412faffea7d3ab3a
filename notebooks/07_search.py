# %% [markdown]
# # Counterexample search: is P2 integral?
#
# The half point of pentagon+center (notebook 01) shows that $P_2$ can have fractional
# vertices.  How common are they?  `tripoly.search` draws random configurations, evaluates a
# claim on each ("P2 over all triangles has only integral vertices"), shrinks every
# counterexample (simpler coordinates, fewer points) and stores everything in SQLite, so a
# search can be stopped and resumed.  Here: 40 trials of 6 uniform random points, in-process.

# %%
# %matplotlib inline
import matplotlib
matplotlib.rcParams["figure.dpi"] = 70  # small PNGs in the saved notebook

# %%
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

# %% [markdown]
# ## Reading the store

# %%
with Store(store) as st:
    print(st.summary(params.run_key()))
    found = st.counterexamples(params.run_key())
best = found[0]
print(f"smallest: trial {best['trial']}, {best['n']} points, shrunk to {best['shrunk_n']}")
print("drawn:  ", best["points"])
print("shrunk: ", best["shrunk_points"])

# %%
from matplotlib.figure import Figure
original = PointConfiguration(best["points"], name=f"trial {best['trial']}: as drawn")
shrunk = PointConfiguration(best["shrunk_points"], name="after shrinking")
fig = Figure(figsize=(8, 4), layout="constrained")
plot_configuration(original, ax=fig.add_subplot(1, 2, 1), hull=True)
plot_configuration(shrunk, ax=fig.add_subplot(1, 2, 2), hull=True)
fig

# %% [markdown]
# ## The fractional vertex
#
# The certificate stores the vertex; the independent verifier (`proofs.verifier`) re-checks
# from the coordinates that it satisfies Formulation 2, is a vertex and is fractional, and the
# polytope is rebuilt to see it among $P_2$'s vertices.

# %%
cert = best["certificate"]
print(verify(cert))
x = {tuple(t): Fraction(v) for t, v in cert["witness"]["vertex"]}
P = P2(shrunk)
assert tuple(x.get(t, 0) for t in P.labels) in P.fractional_vertices
print(f"P2 of the shrunk configuration: {len(P.vertices)} vertices, {len(P.fractional_vertices)} fractional")
plot_fractional(shrunk, x, title="fractional vertex of P2")

# %%
plot_support(shrunk, x, ncols=10, size=1.3)
