# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---


# %% [markdown]
# # Experiment: how often do minimal polygons and minimal twins occur?
#
# For random polygons (vertices at random angles and radii) and random lattice
# polygons (hull of 12 points of the grid {0..N}^2): does a minimal polygon
# with the same diameter function exist, how many are there up to
# translation (a polygon and its point reflection both counted; the paper's
# bound is 2^(|Phi|-1)), and how often is there a non-congruent minimal twin
# (Theorem 4)? Lattice problems are solved in exact integer arithmetic.
#
# The plain random rows are a control, not a finding: real random vertices
# never give parallel edges, so the part is its own minimal polygon and
# (generically) only it and its point reflection close. The "parallel Z" rows
# draw a uniform member of the family of a random `(Phi, t)` with `Z`
# orientations, so every part has `Z` parallel pairs: for real random `t` a
# signed closure `sum eps_j t_j u_j = 0` is a coincidence of measure zero for
# every `Z >= 3` (even `Z = 3` needs `t` to obey the law of sines of a
# triangle), so no minimal polygon exists, which is what the table shows.
# Lattice parts are where the question is non-trivial.
# The sampling and analysis live in `paper_repro/exp_negative.py`.

# %%
import numpy as np

from paper_repro.exp_negative import run
from shapediam.plotting import COLORS, fast_mode, figure, save_figure, save_json, save_table

out = run(quick=fast_mode())
rows = out["rows"]
table = [{k: v for k, v in r.items() if k != "count_histogram"} for r in rows]
save_table(table, "rg_negative_results_experiment")
save_json(rows, "rg_negative_results_experiment")

# %%
fig, axes = figure(1, 3, figsize=(14, 3.8))
labels = [r["family"] for r in rows]
x = np.arange(len(rows))
ax = axes[0]
ax.bar(x - 0.2, [r["minimal_exists"] for r in rows], 0.4, label="a minimal polygon exists", color=COLORS[0])
ax.bar(x + 0.2, [r["with_parallel_edges"] for r in rows], 0.4, label="the part has parallel edges",
       color=COLORS[4])
ax.set_xticks(x, labels, rotation=45, ha="right")
ax.set_ylim(0, 1.35)
ax.legend(loc="upper left")
ax.set_title("fraction of parts")
ax = axes[1]
ax.bar(x, [r["twin"] for r in rows], 0.5, color=COLORS[1])
ax.set_xticks(x, labels, rotation=45, ha="right")
ax.set_title("fraction with a non-congruent twin")
ax = axes[2]
counts = sorted({int(k) for r in rows for k in r["count_histogram"]})
bottom = np.zeros(len(rows))
for i, c in enumerate(counts):
    h = np.array([r["count_histogram"].get(str(c), 0) / r["samples"] for r in rows])
    ax.bar(x, h, 0.6, bottom=bottom, label=f"{c} minimal", color=COLORS[i % len(COLORS)])
    bottom += h
ax.set_xticks(x, labels, rotation=45, ha="right")
ax.set_ylim(0, 1.3)
ax.legend(loc="upper center", ncol=2, fontsize=7)
ax.set_title("minimal polygons per part (distribution)")
save_figure(fig, "rg_negative_results_experiment")
table

# %% [markdown]
# ## Theorem 5 in floating point
#
# Lemma 4's segments (1, a_i) with a_i near 2^n are almost parallel: their
# orientations differ by about |a_i - a_j| / a_i^2. Theorem 5's reduction to a
# diameter function is exact in the paper; with floats and ANGLE_TOL it can
# only be carried out for small numbers. When it can, the float MPFD answer
# equals the exact MPFS one.

# %%
from paper_repro.exp_negative import theorem5_in_floats

t5 = theorem5_in_floats(per=4 if fast_mode() else 10)
save_table(t5, "rg_theorem5_in_floats")
t5
