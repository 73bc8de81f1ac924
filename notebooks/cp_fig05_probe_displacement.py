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
# # Canny & Paulos, Fig. 5: a probe before and after a displacement
#
# Left: the part at the assumed pose and displaced by `O = (O_x, O_y, O_theta)`
# (exaggerated), rotation about the centroid. The probe point `p` moves to
# `p'`; eq. 1 keeps only `Delta p . n`, with `Delta p` linearised as
# `(O_x, O_y) + p_perp O_theta`. Middle: the second-order terms eq. 1 drops,
# measured by ray casting on the exactly displaced part, against sigma
# (log-log slope 2). Right: Monte Carlo pose estimates (Chebyshev LP) from
# exact readings with errors `+-eps`, error over `Gamma(S)`.

# %%
import math

import numpy as np

from shapediam import Polygon
from shapediam.plotting import fast_mode, figure, save_figure, save_json
from shapediam.probing import displacement_polytope, initial_probes, monte_carlo, probing_function
from shapediam.probing.placement import displaced_vertices

part = Polygon([[0, 0], [4, 0], [3.2, 2.2], [0.6, 1.6]])
probes = initial_probes(part, 0.02).probes
k = 3
p, n = probes.points[k], probes.normals[k]
O = np.array([0.25, 0.18, 0.1])
c = part.centroid
q = p - c
R = np.array([[math.cos(O[2]), -math.sin(O[2])], [math.sin(O[2]), math.cos(O[2])]])
p_exact = c + R @ q + O[:2]
p_lin = p + O[:2] + O[2] * np.array([-q[1], q[0]])
print("exact Delta p . n =", float((p_exact - p) @ n), " eq. 1:", float(probing_function(probes, O)[k]))

# %%
trials = 25 if fast_mode() else 200
sigmas = np.array([0.04, 0.02, 0.01, 0.005])
eps = 2e-4
# Probes placed for each sigma (their strips must cover that pose error).
so = [monte_carlo(part, initial_probes(part, s).probes, s, eps, trials=trials // 2, seed=1).second_order.max()
      for s in sigmas]
slope = float(np.polyfit(np.log(sigmas), np.log(so), 1)[0])
mc = monte_carlo(part, probes, 0.02, eps, trials=trials, seed=2)
summ = mc.summary()
print("second-order slope", slope, summ)

# %%
fig, (ax, bx, cx) = figure(1, 3, figsize=(13, 4.2))
v0 = np.vstack([part.vertices, part.vertices[:1]])
v1 = displaced_vertices(part, O)
v1 = np.vstack([v1, v1[:1]])
ax.fill(v0[:, 0], v0[:, 1], color="0.9", ec="k", label="assumed pose O_i")
ax.plot(v1[:, 0], v1[:, 1], color="C1", label="displaced by O")
ax.plot(*p, "ko")
ax.annotate("p", p, textcoords="offset points", xytext=(-12, -10))
ax.plot(*p_exact, "o", color="C1")
ax.annotate("p'", p_exact, textcoords="offset points", xytext=(4, 4), color="C1")
ax.plot(*p_lin, "x", color="C2", label="p + (O_x,O_y) + p_perp O_theta")
ax.annotate("", xy=p + 0.6 * n, xytext=p, arrowprops=dict(arrowstyle="->", color="C0"))
ax.annotate("n", p + 0.6 * n, color="C0")
ax.plot(*c, "k+", ms=10)
ax.set_aspect("equal")
ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.12), fontsize=7)
ax.set_title("a probe point before and after O")
bx.loglog(sigmas, so, "o-", label=f"max |exact - eq. 1|, slope {slope:.2f}")
bx.loglog(sigmas, so[0] * (sigmas / sigmas[0]) ** 2, "k--", lw=0.8, label="sigma^2")
bx.set_xlabel("sigma")
# Ticks at the sigmas measured, no minor labels (the default 2x10^-2, 3x10^-2, ... overlap).
from matplotlib.ticker import NullFormatter  # noqa: E402

bx.set_xticks(sigmas, [f"{s_:g}" for s_ in sigmas])
bx.xaxis.set_minor_formatter(NullFormatter())
bx.set_ylabel("second-order term of a reading")
bx.legend(loc="upper left")
cx.hist(mc.errors / mc.gamma, bins=20, alpha=0.6, label="exact readings")
cx.hist(mc.errors_linear / mc.gamma, bins=20, alpha=0.6, label="eq. 1 readings")
cx.axvline(1.0, color="k", lw=1)
cx.axvline(float(np.max(mc.bound_with_second_order) / mc.gamma), color="C1", ls="--", label="1 + delta/eps")
cx.set_xlabel("estimate error / Gamma(S)")
cx.legend(fontsize=7)
cx.set_title(f"sigma = 0.02, eps = {eps:g}, {trials} poses")
save_figure(fig, "cp_fig05_probe_displacement")
save_json({"second_order_slope": slope, "second_order": dict(zip(map(str, sigmas.tolist()), map(float, so))),
           "monte_carlo": summ}, "cp_fig05_probe_displacement")
