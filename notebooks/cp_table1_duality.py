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
# # Canny & Paulos, Table 1 and Theorem 1: a worked example of the duality
#
# The six initial probes of a triangle. Table 1 maps each bounding plane
# `a . u = 2 eps` of `S` (weighted coordinates `u = (o_x, o_y, r o_theta)`) to
# the dual point `a / (2 eps)`; `S^D` is their convex hull. The table lists the
# probes, their half-space normals and dual points; the summary compares
# `Gamma(S)` by vertex enumeration, by duality `1 / inradius(S^D)`, by the
# push-pull grasp quality (Theorem 1: `2 eps / Q_grasp`), by an independent
# brute-force facet enumeration, and by the finger-force LP along the worst
# direction. The printed dual point `(n_x, n_y, p_perp)` (with `eps = 1`) is
# the computed one times `2 eps`: with `eps = 1` the bounding planes sit at 2,
# not 1, so the printed points are twice too far out (column `dual/printed`
# = 1 / (2 eps)).

# %%
import numpy as np
from scipy.spatial import ConvexHull

from shapediam import Polygon
from shapediam.plotting import figure, save_figure, save_json, save_table
from shapediam.probing import displacement_polytope, initial_probes
from shapediam.probing.dual import (
    dual_points,
    dual_polytope,
    grasp_quality,
    grasp_quality_bruteforce,
    push_pull_wrenches,
    resisted_wrench,
)
from shapediam.probing.displacement import farthest_point

tri = Polygon([[0, 0], [4, 0], [1, 3]])
eps, sigma = 0.01, 0.1
pr = initial_probes(tri, sigma).probes
D = dual_points(pr, eps)
rows = []
for k in range(len(pr)):
    rows.append({"probe": k + 1, "edge": int(pr.edge_index[k]), "p_x": pr.points[k, 0], "p_y": pr.points[k, 1],
                 "n_x": pr.normals[k, 0], "n_y": pr.normals[k, 1], "p_perp.n": pr.torques[k],
                 "dual_x": D[k, 0], "dual_y": D[k, 1], "dual_rtheta": D[k, 2],
                 # Section 6 as printed (eps set to 1): (n_x, n_y, p_perp . n), here weighted by 1/r.
                 "printed_x": pr.normals[k, 0], "printed_y": pr.normals[k, 1],
                 "printed_rtheta": pr.torques[k] / pr.radius,
                 "dual/printed": float(np.linalg.norm(D[k]) / np.linalg.norm(pr.rows[k]))})
save_table(rows, "cp_table1_dual_points")
rows

# %%
S = displacement_polytope(pr, eps)
SD = dual_polytope(pr, eps)
W = push_pull_wrenches(pr)
G = grasp_quality(W)
Gb, facet = grasp_quality_bruteforce(W)
summary = {
    "centroid": tri.centroid.tolist(), "radius": tri.radius, "eps": eps,
    "gamma_vertex_enumeration": farthest_point(pr.rows, 2 * eps, "vertex").gamma,
    "gamma_brute_force_vertices": farthest_point(pr.rows, 2 * eps, "brute").gamma,
    "inradius_SD": SD.inradius, "one_over_inradius": SD.gamma,
    "grasp_quality_qhull": G, "grasp_quality_brute_facets": Gb, "two_eps_over_grasp_quality": 2 * eps / G,
    "finger_lp_along_gamma_direction": resisted_wrench(W, S.farthest.point),
    "worst_displacement_(ox,oy,otheta)": S.worst_displacement.tolist(),
    "quality_Q_eq11": S.quality_ratio,
}
save_table([{"quantity": k, "value": v if not isinstance(v, list) else str(np.round(v, 6).tolist())}
            for k, v in summary.items()], "cp_table1_summary")
save_json({"probes": rows, "summary": summary}, "cp_table1_duality")
summary

# %%
fig, (ax, bx) = figure(1, 2, figsize=(9, 4.3), subplot_kw={"projection": "3d"})
V = S.vertices

for axis, pts, title in ((ax, V, f"S: Gamma = {S.gamma:.4g}"), (bx, D, f"S^D: 1/inradius = {SD.gamma:.4g}")):
    h = ConvexHull(pts)
    for s in h.simplices:
        tri_pts = pts[np.r_[s, s[0]]]
        axis.plot(tri_pts[:, 0], tri_pts[:, 1], tri_pts[:, 2], color="0.5", lw=0.5)
    axis.scatter(pts[:, 0], pts[:, 1], pts[:, 2], s=6, color="C0")
    axis.set_title(title)
    axis.set_xlabel("x")
    axis.set_ylabel("y")
    axis.set_zlabel("r theta")
u = S.farthest.point
ax.scatter([u[0], -u[0]], [u[1], -u[1]], [u[2], -u[2]], color="C1", s=30)
f = SD.nearest_facet * SD.inradius
bx.scatter([f[0]], [f[1]], [f[2]], color="C1", s=30)
save_figure(fig, "cp_table1_duality")
