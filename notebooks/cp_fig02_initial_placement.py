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
# # Canny & Paulos, Fig. 2: the initial probe placement
#
# Two probes per edge, each as near an endpoint as the sigma-strip allows
# (Section 4.2). The band drawn around each probe's path is the strip of
# half-width `w`; with the 2-norm pose metric of 4.1 a pose error sigma can
# move a point of the part by `sqrt(2) sigma`, so `w = sqrt(2) sigma` (the
# paper's strip of half-width sigma is drawn dashed). One edge is too short to
# hold a probe and is reported (red). Middle: probes approaching at 30 degrees
# to the inward normal need `w / cos(beta)` of clearance (4.3). Right: why
# the printed half-width sigma is not enough -- a square displaced by a pose
# error of 2-norm sigma (translation and radius-weighted rotation of
# `sigma / sqrt 2` each, exact rigid motion): the probe placed with the
# paper's strip meets the neighbouring edge, the one placed with
# `sqrt(2) sigma` still meets its own.

# %%
import math

import numpy as np

from shapediam import Polygon
from shapediam.plotting import figure, save_figure, save_json
from shapediam.probing import displacement_polytope, initial_probes
from shapediam.probing.placement import displaced_vertices, exact_readings, strip_clearance

part = Polygon([[0, 0], [4, 0], [5, 1.5], [5.1, 1.72], [3.5, 3.2], [1, 3], [-0.5, 1.5]])
sigma = 0.1
placements = {"normal approach": initial_probes(part, sigma), "30 degree approach": initial_probes(part, sigma, approach=math.radians(30))}
for k, pl in placements.items():
    print(k, len(pl.probes), "probes; short edges:", [s.to_dict() for s in pl.short_edges])


# %%
def draw(ax, pl, title):
    v = np.vstack([part.vertices, part.vertices[:1]])
    ax.fill(v[:, 0], v[:, 1], color="0.9", ec="k", lw=1)
    for s in pl.short_edges:
        a, b = part.vertices[s.index], part.vertices[(s.index + 1) % part.n]
        ax.plot([a[0], b[0]], [a[1], b[1]], color="C1", lw=3, label="too short for a probe")
    pr = pl.probes
    w = pl.halfwidth
    for p, l in zip(pr.points, pr.directions):
        lp = np.array([-l[1], l[0]])
        start = p - 0.9 * l
        band = np.array([start + w * lp, p + w * lp, p - w * lp, start - w * lp])
        ax.fill(band[:, 0], band[:, 1], color="C0", alpha=0.18, lw=0)
        for sgn in (1, -1):
            q = np.array([start + sgn * sigma * lp, p + sgn * sigma * lp])
            ax.plot(q[:, 0], q[:, 1], color="C0", lw=0.6, ls="--")
        ax.annotate("", xy=p, xytext=start, arrowprops=dict(arrowstyle="->", color="C0", lw=1))
    ax.plot(pr.points[:, 0], pr.points[:, 1], "o", color="C0", ms=3, label=f"{len(pr)} probes")
    S = displacement_polytope(pr, 1.0)
    ax.set_title(f"{title}: Q = Gamma/2eps = {S.quality_ratio:.3g}")
    ax.set_aspect("equal")
    ax.legend(loc="upper left", fontsize=7)


square = Polygon([[-1, -1], [1, -1], [1, 1], [-1, 1]])
sq_sigma = 0.1
a = sq_sigma / math.sqrt(2)
pose = np.array([-a, -a, -a / square.radius])
paper_pr = initial_probes(square, sq_sigma, strip="paper").probes
exact_pr = initial_probes(square, sq_sigma).probes
_, hit_paper = exact_readings(square, paper_pr, pose)
_, hit_exact = exact_readings(square, exact_pr, pose)
k = 1  # the probe of the bottom edge next to the vertex (1, -1)
print("paper strip: probe meets edge", hit_paper[k], "of", paper_pr.edge_index[k],
      "; sqrt(2) sigma strip: meets", hit_exact[k], "; misses in this pose:",
      int((hit_paper != paper_pr.edge_index).sum()), "vs", int((hit_exact != exact_pr.edge_index).sum()))

fig, axes = figure(1, 3, figsize=(15, 4.6), gridspec_kw={"width_ratios": [1.25, 1.25, 0.8]})
for ax, (k_, pl) in zip(axes, placements.items()):
    draw(ax, pl, k_)
cx = axes[2]
v0 = np.vstack([square.vertices, square.vertices[:1]])
v1 = displaced_vertices(square, pose)
v1 = np.vstack([v1, v1[:1]])
cx.fill(v0[:, 0], v0[:, 1], color="0.9", ec="k", label="assumed pose")
cx.plot(v1[:, 0], v1[:, 1], color="C1", label="actual pose (2-norm error sigma)")
for pr, col, lab, hit in ((paper_pr, "C3", "strip sigma (paper)", hit_paper), (exact_pr, "C0", "strip sqrt(2) sigma", hit_exact)):
    p = pr.points[k]
    cx.plot([p[0], p[0]], [-1.4, -0.75], color=col, lw=1.2, label=f"{lab}: meets edge {hit[k]}")
    cx.plot(*p, "o", color=col, ms=4)
cx.set_xlim(0.6, 1.25)
cx.set_ylim(-1.35, -0.7)
cx.set_aspect("equal")
cx.legend(loc="lower right", fontsize=6)
cx.set_title("corner of a square, sigma = 0.1")
save_figure(fig, "cp_fig02_initial_placement")

# %%
save_json({k: {"probes": len(pl.probes), "halfwidth": pl.halfwidth,
               "min_clearance": float(strip_clearance(pl.probes).min()),
               "short_edges": [s.to_dict() for s in pl.short_edges],
               "quality_ratio": displacement_polytope(pl.probes, 1.0).quality_ratio}
           for k, pl in placements.items()} | {"square_paper_strip_misses": int((hit_paper != paper_pr.edge_index).sum()),
                                               "square_exact_strip_misses": int((hit_exact != exact_pr.edge_index).sum())},
          "cp_fig02_initial_placement")
