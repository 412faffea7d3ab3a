# %% [markdown]
# # Minimum weight triangulation experiments (TI §4)
#
# Tables 2 and 3 of Tajima-Imai: the size of Formulation 2 for the spanning MWT of uniform
# random points ($\binom{n}{d}$ rows, one column per empty d-simplex) and the solve times;
# Figs. 5-7: in $R^3$, the Delaunay triangulation against the minimum weight, minimum
# cardinality and min-max aspect ratio triangulations.  Everything comes from
# `formulations.experiments`; $n$ is kept small so that the notebook stays fast (the paper goes
# to $n = 320$ in 2D and $n = 50$ in 3D, and uses 10 sets of 10, 20 and 30 points for the
# figures).

# %%
# %matplotlib inline
import matplotlib
matplotlib.rcParams["figure.dpi"] = 70  # small PNGs in the saved notebook

# %% [markdown]
# ## Tables 2 and 3: size and time
#
# One random set per size (`experiments.table_rows`): Formulation 2 over the empty simplices,
# solved by HiGHS with a certified bound.  "IP" is the time to the integer optimum (the LP
# relaxation, plus branch and bound when it is fractional); "others" is the rest (empty
# simplices, model, costs, certificate, exact check).  The paper's times are from an IBM
# RS/6000 990 in 1998.

# %%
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


# %%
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

# %% [markdown]
# ## Figs. 5-7: Delaunay against the optimal triangulations in $R^3$
#
# D = Delaunay, W = minimum weight (total triangle area), C = minimum cardinality, AR = minimum
# maximum aspect ratio.  The paper's experiment -- 10 random sets of 10, 20 and 30 points in
# the unit cube -- takes about 6 minutes: `benchmarks/bench_figures.py` runs it
# (`experiments.figures_data`) and writes `docs/figures_data.json`, which is plotted here
# (without that file, three sets of 8 to 14 points are solved on the spot).  Each entry
# carries its guarantee: one 30-point minimum cardinality is HiGHS' word only (see
# `docs/performance.md`).

# %%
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

# %%
print("  n  sets  D more tetrahedra than C  D heavier than W  D worse aspect ratio than AR")
for n, s in data["summary"].items():
    print(f"{n:>3} {s['instances']:5} {s['D_more_tetrahedra_than_C']:25} {s['D_heavier_than_W']:17} "
          f"{s['D_worse_aspect_ratio_than_AR']:29}")

# %% [markdown]
# Reproducibility: the first point set solved again here gives the saved optima (the optimal
# value of each objective; an optimal triangulation need not be unique, so for C only the
# cardinality and for AR only the maximum aspect ratio are compared).

# %%
first = data["instances"][0]
again = experiments.figure_instance(first["n"], first["seed"])
close = lambda a, b: abs(a - b) <= 1e-9 * abs(b)  # noqa: E731
assert again["D"]["cardinality"] == first["D"]["cardinality"] and close(again["D"]["weight"], first["D"]["weight"])
assert close(again["W"]["weight"], first["W"]["weight"])
assert again["C"]["cardinality"] == first["C"]["cardinality"]
assert close(again["AR"]["max_aspect_ratio"], first["AR"]["max_aspect_ratio"])
for k, q in (("D", "weight"), ("W", "weight"), ("C", "cardinality"), ("AR", "max_aspect_ratio")):
    print(k, q, again[k][q], again[k].get("guarantee", "Delaunay, checked exactly"))

# %% [markdown]
# As in the paper: the Delaunay triangulation tends to have more tetrahedra than the minimum
# cardinality one and is far from minimum weight; its maximum aspect ratio is often larger
# than the optimum (a flat tetrahedron on the hull can force a huge ratio on every
# triangulation, hence the log scale and the medians in Fig. 7).
