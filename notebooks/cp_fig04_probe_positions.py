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
# # Canny & Paulos, Fig. 4: probes at the edge ends, moved inward, coincident
#
# One edge of length 2 probed twice with error `eps` (drawn exaggerated).
# Top: every position of the edge consistent with both readings (shaded);
# bottom: the same set in displacement space `(delta, r theta)`, `delta` the
# normal offset and `theta` the turn about the midpoint. Moving the probes
# inward enlarges the region; coincident probes leave the turn free
# (unbounded). The last cell tests 4.2's claim that the end probes contain
# the optimal placement against a grid of positions on every edge.

# %%
import numpy as np
from matplotlib.patches import Circle

from shapediam import Polygon
from shapediam.plotting import fast_mode, figure, save_figure, save_json, save_table
from shapediam.probing.displacement import edge_displacement_region
from shapediam.probing.placement import grid_probes, initial_probes
from shapediam.probing.selection import best_subset_exhaustive

half, eps = 1.0, 0.06
cases = {"(a) at the ends": [-0.95, 0.95], "(b) moved inward": [-0.45, 0.45], "(c) coincident": [0.0, 0.0]}
regions = {k: edge_displacement_region(s, eps, half) for k, s in cases.items()}
gam = {k: (None if r is None else float(np.max(np.linalg.norm(r, axis=1)))) for k, r in regions.items()}
print(gam)

# %%
fig, axes = figure(2, 3, figsize=(11, 5.6))
x = np.linspace(-half, half, 201)
for j, (k, s) in enumerate(cases.items()):
    ax, bx = axes[0, j], axes[1, j]
    r = regions[k]
    if r is None:
        ax.axhspan(-1, 1, color="C0", alpha=0.2)
        bx.axvspan(-2 * eps, 2 * eps, color="C0", alpha=0.3)
        bx.set_title("unbounded in r theta")
    else:
        # Height of the consistent edge positions at x: the support of the region in direction (1, x / r).
        h = np.max(r[:, 0][None, :] + np.outer(x / half, r[:, 1]), axis=1)
        ax.fill_between(x, -h, h, color="C0", alpha=0.25)
        rr = np.vstack([r, r[:1]])
        bx.fill(rr[:, 0], rr[:, 1], color="C0", alpha=0.3, ec="C0")
        bx.set_title(f"Gamma = {gam[k]:.3g}")
    ax.plot([-half, half], [0, 0], "k", lw=2)
    for p in s:
        ax.add_patch(Circle((p, 0), eps, fill=False, ls="--", color="k"))
        ax.plot(p, 0, "ko", ms=4)
    ax.set_ylim(-0.6, 0.6)
    ax.set_aspect("equal")
    ax.set_title(k)
    ax.set_xlabel("position along the edge")
    if j == 0:  # one label per row: the panels share their axes and a label per panel overlaps the next
        ax.set_ylabel("normal offset")
    bx.set_xlim(-0.5, 0.5)
    bx.set_ylim(-0.9, 0.9)
    bx.set_aspect("equal")
    bx.set_xlabel("delta (normal offset)")
    if j == 0:
        bx.set_ylabel("r theta")
save_figure(fig, "cp_fig04_probe_positions")

# %%
per_edge = 4 if fast_mode() else 6
rows = []
tests = {"triangle": Polygon([[0, 0], [2, 0], [1, 1.7320508]]),
         "quadrilateral": Polygon([[0, 0], [4, 0], [3.2, 2.2], [0.6, 1.6]])}
for name, P in tests.items():
    ends = initial_probes(P, 0.02).probes
    grid = grid_probes(P, 0.02, per_edge)
    for k in ((3, 4) if fast_mode() else (3, 4, 5)):
        e = best_subset_exhaustive(ends, 1e-3, k).gamma
        g = best_subset_exhaustive(grid, 1e-3, k).gamma
        rows.append({"part": name, "k": k, "gamma_best_end_probes": e, "gamma_best_grid": g,
                     "end_probes_optimal": bool(e <= g * (1 + 1e-9))})
save_table(rows, "cp_fig04_end_probes_vs_grid")
save_json({"gamma": gam, "grid": rows}, "cp_fig04_probe_positions")
rows

# %% [markdown]
# Where 4.2's claim fails: the best five probes of an equilateral triangle
# over a grid of positions (6 per edge) against the best five of its six end
# probes.

# %%
T = Polygon([[0, 0], [2, 0], [1, 1.7320508]])
ends_T = initial_probes(T, 0.02).probes
grid_T = grid_probes(T, 0.02, 6)
best_e = best_subset_exhaustive(ends_T, 1e-3, 5)
best_g = best_subset_exhaustive(grid_T, 1e-3, 5)
fig, axes = figure(1, 2, figsize=(8, 3.6))
for ax, pr, sel, title in ((axes[0], ends_T, best_e, "best 5 of the end probes"),
                           (axes[1], grid_T, best_g, "best 5 over the grid")):
    v = np.vstack([T.vertices, T.vertices[:1]])
    ax.fill(v[:, 0], v[:, 1], color="0.9", ec="k")
    ax.plot(pr.points[:, 0], pr.points[:, 1], ".", color="0.6", ms=4)
    ch = pr.points[sel.indices]
    ax.plot(ch[:, 0], ch[:, 1], "o", color="C0", ms=6)
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_title(f"{title}\nGamma = {sel.gamma:.4g}")
save_figure(fig, "cp_fig04_best5_triangle")
