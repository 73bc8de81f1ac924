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
# # Rao & Goldberg, Section 4: diameter functions of generalized polygons
#
# Parts bounded by segments and circular arcs (issue 12). Their diameter
# function has pieces `l cos(phi + alpha) + c`, `c` the sum of the radii of
# the arcs touching the jaws, computed exactly by rotating calipers over the
# mixed boundary (`shapediam.geometry`).
#
# 1. A disc, a Reuleaux triangle and a Reuleaux pentagon of width 2 have one
#    and the same diameter function, the constant 2: what the function cannot
#    tell apart (the analog of Theorem 2's limits).
# 2. A filleted quadrilateral beside its sharp polygon: rounding the corners
#    adds `c` to every piece and bends the kinks, the pieces are marked.

# %%
import math

import numpy as np

from shapediam import Polygon, diameter_function
from shapediam.geometry import (arc_width_bruteforce, disc, filleted_polygon, generalized_diameter_function,
                                reuleaux_polygon)
from shapediam.plotting import COLORS, fast_mode, figure, plan_tree_layout, save_figure, save_json, save_table
from shapediam.shape import determined_by_d, validate_generalized

WIDTH = 2.0
parts = {"disc": disc(WIDTH / 2), "Reuleaux triangle": reuleaux_polygon(3, WIDTH, math.pi / 2),
         "Reuleaux pentagon": reuleaux_polygon(5, WIDTH, math.pi / 2)}
funcs = {k: generalized_diameter_function(g) for k, g in parts.items()}
n_curve = 361 if fast_mode() else 1441
phi = np.linspace(0, 2 * math.pi, n_curve)
summary = {}
for k, g in parts.items():
    d = funcs[k]
    info = determined_by_d(d)
    summary[k] = {"constant_width": info["constant_width"], "perimeter": info["perimeter"], "area": g.area,
                  "max_abs_d_minus_width": float(np.max(np.abs(d(phi) - WIDTH))),
                  "max_abs_exact_minus_bruteforce": float(np.max(np.abs(d(phi) - arc_width_bruteforce(g, phi)))),
                  "valid": validate_generalized(d).valid}
    print(k, summary[k])

# %%
fig, (axp, ax) = figure(1, 2, figsize=(10.5, 3.6), gridspec_kw={"width_ratios": [1.3, 2.2]})
styles = [("-", 3.2, COLORS[0]), ("--", 2.0, COLORS[2]), (":", 2.0, COLORS[4])]
for (k, g), (ls, lw, col), dx in zip(parts.items(), styles, (0.0, 2.4, 4.8)):
    b = g.boundary_points(96)
    b = np.vstack([b, b[:1]]) - g.vertices.mean(axis=0)
    axp.fill(b[:, 0] + dx, b[:, 1], color="0.92", ec=col, lw=1.4, ls=ls)
    axp.text(dx, -1.35, k.replace("Reuleaux ", "Reuleaux\n"), ha="center", va="top", fontsize=7)
axp.set_aspect("equal")
axp.set_xlim(-1.3, 6.1)
axp.set_ylim(-1.9, 1.3)
axp.set_xlabel("x")
axp.set_ylabel("y")
axp.set_title(f"three parts of width {WIDTH:g}")
for (k, d), (ls, lw, col) in zip(funcs.items(), styles):
    ax.plot(np.degrees(phi), d(phi), ls=ls, lw=lw, color=col, label=f"{k}: d(φ), exact")
probe = np.linspace(0, 2 * math.pi, 49)
ax.plot(np.degrees(probe), arc_width_bruteforce(parts["Reuleaux triangle"], probe), "o", ms=3, color="k",
        label="Reuleaux triangle, brute-force widths")
ax.set_ylim(0, 2.6)
ax.set_xlim(0, 360)
ax.set_xticks(range(0, 361, 45))
ax.set_xlabel("jaw orientation φ (degrees)")
ax.set_ylabel("diameter d(φ)")
ax.legend(loc="lower center", fontsize=7, ncol=2)
ax.set_title("one diameter function (the constant width) for all three")
save_figure(fig, "rg_sec4_constant_width")

# %%
QUAD = [[0, 0], [4, 0], [3.2, 2.2], [0.6, 1.6]]
RADIUS = 0.35
sharp = Polygon(QUAD)
rounded = filleted_polygon(sharp, RADIUS)
d0, d1 = diameter_function(sharp), generalized_diameter_function(rounded)
print(d1, "c per piece:", np.round(d1.c, 12), "perimeter", rounded.perimeter, "integral", d1.integral())

fig, (axp, ax) = figure(1, 2, figsize=(10.5, 3.8), gridspec_kw={"width_ratios": [1.2, 2.2]})
v = np.vstack([sharp.vertices, sharp.vertices[:1]])
axp.plot(v[:, 0], v[:, 1], color=COLORS[4], lw=1.2, ls="--", label="sharp polygon")
b = rounded.boundary_points(48)
b = np.vstack([b, b[:1]])
axp.fill(b[:, 0], b[:, 1], color="0.9", ec="k", lw=1.3, label=f"filleted, r = {RADIUS:g}")
axp.set_aspect("equal")
axp.set_xlim(-0.6, 4.6)
axp.set_ylim(-0.6, 2.8)
axp.set_xlabel("x")
axp.set_ylabel("y")
axp.legend(loc="upper right", fontsize=7)
axp.set_title("the part and its sharp polygon")
ax.plot(np.degrees(phi), d0(phi), color=COLORS[4], lw=1.2, ls="--", label="sharp polygon: l cos(φ + α)")
ax.plot(np.degrees(phi), d1(phi), color="k", lw=1.4, label="filleted: l cos(φ + α) + c")
shade = False
for shift in (0.0, math.pi):
    for j, (s, e) in enumerate(zip(d1.transitions, d1.ends)):
        if j % 2 == 0:
            ax.axvspan(math.degrees(s + shift), math.degrees(e + shift), color="0.93", zorder=0,
                       label=None if shade else "pieces of the filleted d (alternate shading)")
            shade = True
        mid = (s + e) / 2 + shift
        if shift == 0.0:
            ax.text(math.degrees(mid), 0.25, f"{j}", ha="center", fontsize=7, color="0.35")
    ax.plot(np.degrees(d1.minima + shift), d1(d1.minima), "o", color=COLORS[0], ms=5,
            label="filleted minima" if shift == 0 else None, zorder=3)
    ax.plot(np.degrees(d1.maxima + shift), d1(d1.maxima), "^", color=COLORS[2], ms=5,
            label="filleted maxima" if shift == 0 else None, zorder=3)
ax.set_xlim(0, 360)
ax.set_ylim(0, 5.2)
ax.set_xticks(range(0, 361, 45))
ax.set_xlabel("jaw orientation φ (degrees)")
ax.set_ylabel("diameter d(φ)")
ax.legend(loc="upper center", ncol=3, fontsize=7, bbox_to_anchor=(0.5, -0.2))
ax.set_title(f"filleted: {d1.Z} pieces per period, c = {2 * RADIUS:g} on each (numbered)")
save_figure(fig, "rg_sec4_filleted")

# %%
rows = [{"j": j, "start (deg)": round(math.degrees(s), 6), "end (deg)": round(math.degrees(e), 6), "l": float(l),
         "alpha (rad)": float(a), "c": float(c)} for j, (s, e, l, a, c) in enumerate(d1.pieces)]
save_table(rows, "rg_sec4_filleted_pieces")
summary["filleted"] = {"pieces": int(d1.Z), "c": [float(x) for x in d1.c], "perimeter": rounded.perimeter,
                       "integral": d1.integral(), "minima": [float(x) for x in d1.minima],
                       "sharp_minima": [float(x) for x in d0.minima],
                       "max_abs_exact_minus_bruteforce": float(np.max(np.abs(d1(phi) - arc_width_bruteforce(rounded,
                                                                                                             phi))))}
rows

# %% [markdown]
# ## The analogs of Theorems 1-3 on random parts
#
# Random filleted convex polygons (fillet radius a random share of the largest
# that fits) and Reuleaux polygons: the exact pieces against brute-force
# widths, the Theorem 1 analog on each part's function (necessity) and on the
# part it builds (sufficiency), the same function with its widest piece's density
# lowered to -1 % of the size while staying continuous (refused), and two
# members `t = -0.5, 0.5` of the Theorem 3 analog's family (same `d`, other
# areas).

# %%
from shapediam.errors import InvalidInputError
from shapediam.shape import ArcSinusoid, generalized_family

rng = np.random.default_rng(12)
n_parts = 40 if fast_mode() else 400
grid = np.linspace(0, math.pi, 1024, endpoint=False)
stats = {"parts": 0, "max_rel_err_vs_bruteforce": 0.0, "valid": 0, "rebuilt_max_rel_err": 0.0,
         "lowered_density_refused": 0, "family_max_rel_err": 0.0, "family_area_differs": 0,
         "integral_minus_perimeter_max_rel": 0.0}
for i in range(n_parts):
    if i % 4 == 3:
        g = reuleaux_polygon(int(rng.choice([3, 5, 7, 9])), float(rng.uniform(0.5, 3)), float(rng.uniform(0, 6.3)))
    else:
        k = int(rng.integers(3, 10))
        ang = np.sort(rng.uniform(0, 2 * math.pi, k))
        P = Polygon(np.column_stack([np.cos(ang), np.sin(ang)]) * rng.uniform(0.5, 1.5, (k, 1)))
        r = float(rng.uniform(0.02, 0.5))
        while True:
            try:
                g = filleted_polygon(P, r)
                break
            except InvalidInputError:
                r /= 2
    d = generalized_diameter_function(g)
    size = g.size
    stats["parts"] += 1
    stats["max_rel_err_vs_bruteforce"] = max(stats["max_rel_err_vs_bruteforce"],
                                             float(np.max(np.abs(d(grid) - arc_width_bruteforce(g, grid)))) / size)
    stats["integral_minus_perimeter_max_rel"] = max(stats["integral_minus_perimeter_max_rel"],
                                                    abs(d.integral() - g.perimeter) / g.perimeter)
    v = validate_generalized(d)
    stats["valid"] += int(v.valid)
    stats["rebuilt_max_rel_err"] = max(stats["rebuilt_max_rel_err"], v.max_error)
    f = ArcSinusoid.from_function(d)
    j = int(np.argmax(f.ends - f.breakpoints))  # the widest piece
    s0, e0 = f.breakpoints[j], f.ends[j]
    drop = f.c[j] + 0.01 * size  # to a density of -1 % of the size, f kept continuous
    du = np.linalg.solve([[-math.sin(s0), math.cos(s0)], [-math.sin(e0), math.cos(e0)]], [drop, drop])
    u, c = f.vectors.copy(), f.c.copy()
    u[j] += du
    c[j] -= drop
    bad = validate_generalized(ArcSinusoid(f.breakpoints, u, c, f.period))
    stats["lowered_density_refused"] += int(not bad.valid and any("negative density" in x for x in bad.reasons))
    areas = []
    for t in (-0.5, 0.5):
        q = generalized_family(d, t)
        stats["family_max_rel_err"] = max(stats["family_max_rel_err"],
                                          float(np.max(np.abs(generalized_diameter_function(q)(grid) - d(grid)))) / size)
        areas.append(q.area)
    stats["family_area_differs"] += int(min(abs(a - v.part.area) for a in areas) > 1e-9 * size**2)
print(stats)
summary["random"] = stats
save_json(summary, "rg_sec4_generalized")

# %% [markdown]
# ## A verified plan recognising three filleted parts
#
# Issue 12, item 4 (`shapediam.recognition`): a filleted part's diameter
# function has no plateau (its arcs have distinct centres), so squeezing it
# behaves as for a polygon: every orientation between two maxima of `d` ends at
# the one minimum between them. Three filleted parts whose stable diameters
# overlap: the optimal planner's plan, checked by the exact verifier and run
# in the squeeze simulator (exact support width of the arcs, random start).

# %%
from shapediam import Part
from shapediam.recognition.plan import Leaf
from shapediam.recognition.planning import plan_parts
from shapediam.recognition.simulate import monte_carlo
from shapediam.recognition.squeeze import transfer_function
from shapediam.recognition.verify import verify_plan

PLAN_EPS = 0.02
filleted = [Part("A", filleted_polygon([[0, 0], [3, 0], [2.6, 1.7], [0.4, 1.3]], 0.25)),
            Part("B", filleted_polygon([[0, 0], [2.8, 0], [2.2, 1.9], [0.2, 1.6]], 0.3)),
            Part("C", filleted_polygon([[0, 0], [3.1, 0], [1.5, 1.8]], 0.2))]
fplan = plan_parts(filleted, PLAN_EPS, "optimal")
frep = verify_plan(filleted, fplan)
fmc = monte_carlo(filleted, fplan, trials=20 if fast_mode() else 100, seed=12)
print("plan length", fplan.length, "verified", frep.correct, "mean grasps", frep.mean_grasps, "simulated", fmc["rate"])


tree = plan_tree_layout(fplan.root)
n_leaves = sum(isinstance(nd, Leaf) for nd, *_ in tree)
pcol = {"A": COLORS[0], "B": COLORS[2], "C": COLORS[4]}
fig, (axp, ax) = figure(1, 2, figsize=(11, 4.6), gridspec_kw={"width_ratios": [1, 2.6]})
for i, part in enumerate(filleted):
    g = part.polygon
    b = g.boundary_points(32)
    b = np.vstack([b, b[:1]]) - g.vertices.mean(axis=0)
    axp.fill(b[:, 0], b[:, 1] - 2.3 * i, color=pcol[part.name], alpha=0.45, ec="k", lw=1.1)
    tf = transfer_function(g)
    axp.text(2.0, -2.3 * i, f"{part.name}: stable d\n" + ", ".join(f"{x:.3f}" for x in tf.step_diameters),
             fontsize=7, va="center")
axp.set_aspect("equal")
axp.set_xlim(-1.8, 4.2)
axp.set_ylim(-5.7, 1.3)
axp.set_axis_off()
axp.set_title("three filleted parts")
for nd, x, depth, kids in tree:
    y = -depth
    for dd, kx in kids:
        ax.plot([x, kx], [y, y - 1], color="0.4", lw=1)
        ax.text((x + kx) / 2, y - 0.55, f"{dd:.3f}", ha="center", va="center", fontsize=7, rotation=90,
                bbox=dict(fc="white", ec="none", pad=0.3))
    if isinstance(nd, Leaf):
        ax.plot([x], [y], "o", color=pcol[nd.parts[0]], ms=8)
        ax.text(x, y - 0.12, "\n".join(nd.parts), ha="center", va="top", fontsize=9, weight="bold",
                color=pcol[nd.parts[0]])
    else:
        ax.plot([x], [y], "s", color="k", ms=8)
        label = "first grasp" if depth == 0 else f"rotate {math.degrees(nd.grasp):.2f}°, grasp"
        ax.text(x + 0.1, y + 0.1, label, ha="left", va="bottom", fontsize=8)
ax.set_xlim(-0.6, n_leaves - 0.4)
ax.set_ylim(-fplan.length - 0.8, 0.6)
ax.set_axis_off()
ax.set_title(f"plan (eps = {PLAN_EPS:g}, readings on the branches): {fplan.length} grasps at most; "
             f"verified: {frep.correct}; simulated: {fmc['rate']:.0%}", fontsize=9)
save_figure(fig, "rg_sec4_plan")

# %% [markdown]
# Random checks of the mechanics: Gamma of random filleted parts against the
# brute-force squeeze simulator (descent of the exact support width), Reuleaux
# polygons and discs never turning, and plans for random sets of 3-5 filleted
# parts, each verified exactly.

# %%
from shapediam.recognition import arc_d_equivalent
from shapediam.recognition.simulate import squeeze


def random_filleted(rng):
    k = int(rng.integers(3, 8))
    ang = np.sort(rng.uniform(0, 2 * math.pi, k))
    P = Polygon(np.column_stack([np.cos(ang), np.sin(ang)]) * rng.uniform(0.5, 1.5, (k, 1)))
    r = float(rng.uniform(0.02, 0.4))
    while True:
        try:
            return filleted_polygon(P, r)
        except InvalidInputError:
            r /= 2


rng = np.random.default_rng(8)
mech = {"gamma_parts": 0, "gamma_orientations": 0, "gamma_max_abs_diff": 0.0, "constant_parts": 0,
        "constant_max_turn": 0.0, "d_equivalent_to_disc": 0, "plan_sets": 0, "plans_verified": 0,
        "plan_max_grasps": 0}
for i in range(10 if fast_mode() else 60):
    g = random_filleted(rng)
    tf = transfer_function(g)
    mech["gamma_parts"] += 1
    for phi in rng.uniform(0, math.pi, 5):
        if np.min(np.abs(np.remainder(tf.d.maxima - phi + math.pi / 2, math.pi) - math.pi / 2)) < 1e-5:
            continue  # at a maximum the direction of turning is a rounding question
        diff = abs(np.remainder(squeeze(g, phi) - tf(phi) + math.pi / 2, math.pi) - math.pi / 2)
        mech["gamma_orientations"] += 1
        mech["gamma_max_abs_diff"] = max(mech["gamma_max_abs_diff"], float(diff))
for i in range(10 if fast_mode() else 40):
    w = float(rng.uniform(0.5, 3))
    g = reuleaux_polygon(int(rng.choice([3, 5, 7, 9])), w, float(rng.uniform(0, 6.3)))
    mech["constant_parts"] += 1
    mech["d_equivalent_to_disc"] += int(arc_d_equivalent(disc(w / 2), g) == [0.0])
    for phi in rng.uniform(0, math.pi, 3):
        mech["constant_max_turn"] = max(mech["constant_max_turn"], abs(squeeze(g, phi) - phi))
for i in range(4 if fast_mode() else 20):
    ps = [Part(f"F{j}", random_filleted(rng)) for j in range(int(rng.integers(3, 6)))]
    pl = plan_parts(ps, 1e-3, "optimal")
    rp = verify_plan(ps, pl, tolerances=False)
    mech["plan_sets"] += 1
    mech["plans_verified"] += int(rp.correct)
    mech["plan_max_grasps"] = max(mech["plan_max_grasps"], rp.max_grasps)
print(mech)
save_json({"plan": fplan.to_json(), "verified": frep.correct, "failures": frep.n_failures,
           "max_grasps": frep.max_grasps, "mean_grasps": frep.mean_grasps,
           "rotation_tolerance": frep.rotation_tolerance, "noise_tolerance": frep.noise_tolerance,
           "simulated_rate": fmc["rate"], "simulated_trials": fmc["trials"], "random": mech}, "rg_sec4_plan")

# %% [markdown]
# ## A plan for a part with a partial plateau
#
# A circular sector's diameter function is flat while the apex faces the arc
# (both jaws on arcs about one centre): squeezed there it does not turn, so
# after a grasp its orientation is known only up to an interval. The planners
# then search over sets of *atoms* (part, orientation interval)
# (`shapediam.recognition.planning.plateaus`); here the optimal one for a 50°
# sector, a unit square and a filleted triangle, checked by the exact
# verifier (orientation sets, `shapediam.recognition.intervals`) and by the
# brute-force squeeze simulator from random orientations.

# %%
from shapediam.geometry import GeneralizedPolygon
from shapediam.recognition.arc_squeeze import execute_plan

_th = math.radians(50)
plateau_parts = [Part("sector", GeneralizedPolygon([[0, 0], [1, 0], [math.cos(_th), math.sin(_th)]],
                                                  [0, math.tan(_th / 4), 0])),
                 Part("square", Polygon([[0, 0], [1, 0], [1, 1], [0, 1]])),
                 Part("triangle", filleted_polygon([[0, 0], [1.2, 0], [0.4, 1.0]], 0.1))]
splan = plan_parts(plateau_parts, 0.01, "optimal")
srep = verify_plan(plateau_parts, splan)
srng = np.random.default_rng(41)
sruns = 20 if fast_mode() else 100
shits = 0
for part in plateau_parts:
    g = part.polygon if isinstance(part.polygon, GeneralizedPolygon) else \
        GeneralizedPolygon(part.polygon.vertices, np.zeros(len(part.polygon.vertices)))
    for _ in range(sruns):
        shits += execute_plan(g, splan, rng=srng)[0] == (part.name,)
srate = shits / (sruns * len(plateau_parts))
print("plan length", splan.length, "verified", srep.correct, "mean grasps", srep.mean_grasps, "simulated", srate)

stree = plan_tree_layout(splan.root)
s_leaves = sum(isinstance(nd, Leaf) for nd, *_ in stree)
scol = {"sector": COLORS[0], "square": COLORS[2], "triangle": COLORS[4]}
fig, (axp, ax) = figure(1, 2, figsize=(11, 4.6), gridspec_kw={"width_ratios": [1, 2.6]})
for i, part in enumerate(plateau_parts):
    g = part.polygon
    b = g.boundary_points(32) if isinstance(g, GeneralizedPolygon) else g.vertices
    b = np.vstack([b, b[:1]]) - np.asarray(g.vertices).mean(axis=0)
    axp.fill(b[:, 0], b[:, 1] - 1.6 * i, color=scol[part.name], alpha=0.45, ec="k", lw=1.1)
    stab = transfer_function(g).stable() if isinstance(g, GeneralizedPolygon) else None
    note = (f"plateau d = 1 on\n[{math.degrees(stab['plateaus'][0][0]):.0f}°, "
            f"{math.degrees(stab['plateaus'][0][1]):.0f}°]") if stab is not None and len(stab["plateaus"]) else ""
    axp.text(0.9, -1.6 * i, f"{part.name}\n{note}", fontsize=7, va="center")
axp.set_aspect("equal")
axp.set_xlim(-0.9, 2.2)
axp.set_ylim(-4.0, 0.9)
axp.set_axis_off()
axp.set_title("a sector (partial plateau) and two parts")
for nd, x, depth, kids in stree:
    y = -depth
    for dd, kx in kids:
        ax.plot([x, kx], [y, y - 1], color="0.4", lw=1)
        ax.text((x + kx) / 2, y - 0.55, f"{dd:.3f}", ha="center", va="center", fontsize=7, rotation=90,
                bbox=dict(fc="white", ec="none", pad=0.3))
    if isinstance(nd, Leaf):
        ax.plot([x], [y], "o", color=scol[nd.parts[0]], ms=8)
        ax.text(x, y - 0.12, "\n".join(nd.parts), ha="center", va="top", fontsize=9, weight="bold",
                color=scol[nd.parts[0]])
    else:
        ax.plot([x], [y], "s", color="k", ms=8)
        label = "first grasp" if depth == 0 else f"rotate {math.degrees(nd.grasp):.2f}°, grasp"
        ax.text(x + 0.1, y + 0.1, label, ha="left", va="bottom", fontsize=8)
ax.set_xlim(-0.6, s_leaves - 0.4)
ax.set_ylim(-splan.length - 0.8, 0.6)
ax.set_axis_off()
ax.set_title(f"plan over orientation sets (eps = 0.01): {splan.length} grasps at most; "
             f"verified: {srep.correct}; simulated: {srate:.0%}", fontsize=9)
save_figure(fig, "rg_sec4_plateau_plan")
