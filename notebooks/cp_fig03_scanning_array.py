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
# # Canny & Paulos, Fig. 3: a scanning array, beams chosen all or none
#
# A fixed row of parallel beams; as the part passes, each beam is broken at
# the front edge and restored at the back edge, two readings on one beam line
# (Section 7: the points of one beam are labelled so that the hitting set takes
# all or none of them). Candidate beams whose sigma-strip crosses a vertex are
# dropped. The chosen beams (Bronnimann-Goodrich with pairing by beam, checked
# against the exact MILP) keep the quality within 10% of all beams.
#
# The last cell compares, on single probes of elongated random parts, the
# paired optimum (MILP over probes) with the unpaired optimum (MILP over the 2k
# half-spaces as unrelated elements) and with BG run both ways. Section 7's
# factor 2 is about optimal sizes: c paired probes are 2c feasible
# half-spaces, so the unpaired optimum is at most 2c half-spaces.

# %%
import numpy as np

from shapediam import Polygon
from shapediam.plotting import fast_mode, figure, save_figure, save_json, save_table
from shapediam.probing import CoverProblem, bronnimann_goodrich, displacement_polytope, exact_milp, scanning_array
from shapediam.probing.selection import exact_milp_unpaired, greedy_deepest_cut

part = Polygon([[0, 0], [4, 0], [5, 1.5], [3.5, 3.2], [1, 3], [-0.5, 1.5]]).rotated(0.2)
sigma, eps, direction = 0.01, 1e-3, 0.0
n_beams = 12 if fast_mode() else 24
probes, dropped = scanning_array(part, sigma, direction, n_beams)
S = displacement_polytope(probes, eps)
prob = CoverProblem(probes, eps, 1.1 * S.gamma)
bg = bronnimann_goodrich(prob, seed=0)
gr = greedy_deepest_cut(prob)
milp, _ = exact_milp(prob, time_limit=30)
print("beams kept", len(np.unique(probes.groups)), "dropped", len(dropped))
for s in (bg, gr, milp):
    print(s.method, "beams", s.count, "readings", len(s.indices), "Gamma ratio", s.gamma / S.gamma, s.optimal)

# %%
fig, ax = figure(figsize=(7, 4.6))
v = np.vstack([part.vertices, part.vertices[:1]])
ax.fill(v[:, 0], v[:, 1], color="0.9", ec="k")
lo, hi = part.vertices[:, 0].min() - 0.8, part.vertices[:, 0].max() + 0.8
for g in np.unique(probes.groups):
    m = probes.groups == g
    y = probes.points[m][0, 1]
    on = g in set(bg.groups.tolist())
    ax.plot([lo, hi], [y, y], color="C0" if on else "0.6", lw=1.6 if on else 0.6, ls="-" if on else "--")
    ax.plot(probes.points[m][:, 0], probes.points[m][:, 1], "o", color="C0" if on else "0.6", ms=4 if on else 2)
for d in dropped:
    ax.plot([lo, hi], [d["offset"], d["offset"]], color="C1", lw=0.6, ls=":")
ax.set_aspect("equal")
ax.set_title(f"{bg.count} of {len(np.unique(probes.groups))} beams (BG; MILP optimum {milp.count}), "
             f"Gamma ratio {bg.gamma / S.gamma:.3f}; dotted: dropped")
ax.set_xlabel("x (the part moves along x past the beams)")
ax.set_ylabel("y (beam offset)")
save_figure(fig, "cp_fig03_scanning_array")
save_json({"beams": int(len(np.unique(probes.groups))), "dropped": len(dropped),
           "bg_beams": bg.count, "greedy_beams": gr.count, "milp_beams": milp.count, "milp_optimal": milp.optimal,
           "bg_gamma_ratio": bg.gamma / S.gamma, "all_or_none": bool(len(bg.indices) == 2 * bg.count)},
          "cp_fig03_scanning_array")

# %%
import math  # noqa: E402

from shapediam.probing import initial_probes  # noqa: E402

cmp_rows = []
for n in ((16, 32) if fast_mode() else (16, 32, 64)):
    for seed in range(1 if fast_mode() else 4):
        rng = np.random.default_rng(seed)
        t = np.sort(rng.uniform(0, 2 * math.pi, n))
        P = Polygon(np.column_stack([4 * np.cos(t), np.sin(t)]))
        cand = initial_probes(P, 0.05 * float(np.median(P.edge_lengths))).probes
        e = 1e-3
        pb = CoverProblem(cand, e, 1.1 * displacement_polytope(cand, e).gamma)
        paired = bronnimann_goodrich(pb, seed=seed)
        unpaired = bronnimann_goodrich(pb, seed=seed, paired=False)
        opt, _ = exact_milp(pb, time_limit=60)
        uopt = exact_milp_unpaired(pb, time_limit=60)
        cmp_rows.append({"n": n, "seed": seed, "optimum": opt.count, "optimum_proven": opt.optimal,
                         "unpaired_optimum_halfspaces": uopt.info.get("halfspaces"),
                         "unpaired_optimum_probes": uopt.count, "unpaired_optimum_proven": uopt.optimal,
                         "paired": paired.count, "unpaired_probes": unpaired.count,
                         "unpaired_halfspaces": unpaired.info["halfspaces"],
                         "unpaired_optimum/(2 x optimum)": uopt.info.get("halfspaces", 0) / (2 * opt.count),
                         "unpaired/optimum": unpaired.count / opt.count})
fig, ax = figure(figsize=(7, 3.2))
x = np.arange(len(cmp_rows))
ax.bar(x - 0.27, [2 * r["optimum"] for r in cmp_rows], 0.27, label="2 x paired optimum")
ax.bar(x, [r["unpaired_optimum_halfspaces"] for r in cmp_rows], 0.27, label="unpaired optimum")
ax.bar(x + 0.27, [r["unpaired_halfspaces"] for r in cmp_rows], 0.27, label="BG, unpaired")
ax.set_xticks(x, [f"n={r['n']}/{r['seed']}" for r in cmp_rows], rotation=45, fontsize=7)
ax.set_xlabel("part (edges n / seed)")
ax.set_ylabel("half-spaces")
ax.set_ylim(0, 17)
ax.legend(fontsize=7, ncol=3, loc="upper left")
ax.set_title("pairing a probe's two half-spaces (ellipse parts, slack 0.1)")
save_figure(fig, "cp_fig03_pairing")
save_table(cmp_rows, "cp_fig03_pairing")
