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
# # Canny & Paulos, Fig. 6: the triangle without rotation
#
# Three probes on a triangle, rotation ignored: each probe gives a pair of
# parallel half-planes `|n_k . (o_x, o_y)| <= 2 eps` in displacement space and
# `S` is their intersection (a hexagon). Removing probe `p_2` leaves a larger
# parallelogram: more translational freedom and a farther `Gamma(S)`.

# %%
import numpy as np

from shapediam import Polygon
from shapediam.plotting import figure, save_figure, save_json, save_table
from shapediam.probing.displacement import translational_polygon
from shapediam.probing.placement import probes_on_edges

tri = Polygon([[0, 0], [3, 0], [1.2, 2.2]])
eps = 0.05
probes = probes_on_edges(tri, [0, 1, 2], [0.5, 0.4, 0.6])
S3 = translational_polygon(probes, eps)
S2 = translational_polygon(probes.subset([0, 2]), eps)
rows = [{"probes": "p1, p2, p3", "vertices": len(S3.vertices), "area": S3.area, "gamma": S3.gamma},
        {"probes": "p1, p3 (p2 removed)", "vertices": len(S2.vertices), "area": S2.area, "gamma": S2.gamma}]
rows

# %%
fig, (ax, bx) = figure(1, 2, figsize=(10, 4.3))
v = np.vstack([tri.vertices, tri.vertices[:1]])
ax.fill(v[:, 0], v[:, 1], color="0.9", ec="k")
for i, (p, l) in enumerate(zip(probes.points, probes.directions)):
    ax.annotate("", xy=p, xytext=p - 0.6 * l, arrowprops=dict(arrowstyle="->", color="C0"))
    ax.annotate(f"p{i + 1}", p - 0.7 * l, color="C0")
ax.set_aspect("equal")
ax.set_ylim(-0.9, 2.4)
ax.set_title("probes in real space")
# Opaque fills, the smaller S on top: where they overlap the colour is S3's, so every colour drawn is one
# of the legend's (translucent fills would blend into a third colour the legend does not show).
for S, col, edge, lab in ((S2, "#fdd0a2", "C1", "p2 removed"), (S3, "#9ecae1", "C0", "three probes")):
    w = np.vstack([S.vertices, S.vertices[:1]])
    bx.fill(w[:, 0], w[:, 1], fc=col, alpha=1.0, ec=edge, lw=1.2, label=f"{lab}: area {S.area:.3g}, Gamma {S.gamma:.3g}")
    far = S.vertices[np.argmax(np.linalg.norm(S.vertices, axis=1))]
    bx.plot(*far, "o", color=edge, zorder=3)
t = np.linspace(-0.4, 0.4, 2)
for k, n in enumerate(probes.normals):
    for sgn in (1, -1):
        # The boundary lines n . o = +-2 eps.
        d = np.array([-n[1], n[0]])
        base = sgn * 2 * eps * n
        bx.plot(base[0] + t * d[0], base[1] + t * d[1], color="0.5", lw=0.6, ls="--" if k == 1 else "-")
bx.set_xlim(-0.3, 0.3)
bx.set_ylim(-0.25, 0.25)
bx.set_aspect("equal")
bx.set_xlabel("o_x")
bx.set_ylabel("o_y")
bx.legend(loc="lower left", fontsize=7)
bx.set_title("displacement space D (o_theta = 0)")
save_figure(fig, "cp_fig06_triangle_no_rotation")
save_table(rows, "cp_fig06_triangle_no_rotation")
save_json(rows, "cp_fig06_triangle_no_rotation")
