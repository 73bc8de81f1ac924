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
# # Rao & Goldberg, Fig. 2: the diameter function of a four-sided part
#
# The exact pieces `l_j cos(phi + alpha_j)` of a quadrilateral with no parallel
# edges, over one period `[0, pi)`, with its minima (stable orientations),
# kinks and maxima marked, and the part drawn beside it.

# %%
import math

import numpy as np

from shapediam import Polygon, diameter_function
from shapediam.plotting import figure, save_figure

part = Polygon([[0, 0], [4, 0], [3.2, 2.2], [0.6, 1.6]])
d = diameter_function(part)
print(d, "transitions (deg):", np.degrees(d.transitions).round(2))

# %%
fig, (ax, axp) = figure(1, 2, figsize=(9, 3.4), gridspec_kw={"width_ratios": [2.2, 1]})
phi = np.linspace(0, math.pi, 1441)
ax.plot(np.degrees(phi), d(phi), color="k", label="d(φ)")
for s, e, l, a in d.pieces:
    ax.axvline(math.degrees(s), color="0.85", lw=0.8, zorder=0)
ax.plot(np.degrees(d.minima), d(d.minima), "o", color="C0", label="minima (stable)")
ax.plot(np.degrees(d.kinks), d(d.kinks), "s", color="C1", label="kinks")
ax.plot(np.degrees(d.maxima), d(d.maxima), "^", color="C2", label="maxima")
ax.set_xlabel("jaw orientation φ (degrees)")
ax.set_ylabel("diameter")
ax.set_xlim(0, 180)
ax.legend(loc="lower right")
ax.set_title(f"m = {d.m} minima, k = {d.k} kinks, {len(d.maxima)} maxima")
v = np.vstack([part.vertices, part.vertices[:1]])
axp.fill(v[:, 0], v[:, 1], color="0.85", ec="k")
axp.set_aspect("equal")
axp.set_title("the part")
save_figure(fig, "rg_fig02_diameter_function")
