"""Exact diameter functions against the sampled approach (2048 angles).

Researchers today usually sample the width of a part at evenly spaced
angles (spatstat's habit: 2048 of them over a half-turn) and read stable
orientations and the minimum width off the samples. shapediam computes the
diameter function exactly (Rao & Goldberg, Section 1.2: piecewise
sinusoidal, one piece per antipodal vertex pair) by rotating calipers, in
O(n) after the hull. For random strictly convex polygons with n = 10^2 ...
10^6 vertices this benchmark reports, in one process:

* the time of the exact method (diameter function + its minima and maxima)
  and of the sampled one (widths at 2048 angles in [0, pi), each O(n)), and
  their ratio;
* the sampled method's error in the minimum width and in the location of the
  global minimum, and how many of the exact stable orientations (minima) it
  sees as local minima of its samples;
* the log-log slope of the exact method's time against n (linear: ~1);
* the time to build the Polygon (the hull) from the vertices in order (O(n)
  check) and from the same points shuffled (qhull).

The peers a user would reach for, in the same process: a plain vectorised
numpy rotating-calipers loop (:func:`calipers_numpy`, 20 lines: the minimum
and maximum width only, no diameter function), shapely's
``minimum_width`` (GEOS's minimum diameter; its ``oriented_envelope`` is the
minimum-*area* rectangle, a different quantity) on the ordered polygon and
on the shuffled points, and ``scipy.spatial.ConvexHull`` (qhull) on the
shuffled points and on n points uniform in a disk (general position, most of
them interior: the hull a point cloud usually has). Log-log plots: ``figures/bench_diameter.png`` (ordered
vertices) and ``figures/bench_diameter_hull.png`` (unordered points).

``python -m paper_repro.bench_diameter [--quick] [--sizes 100,1000,...] [--out DIR]``.
"""

from __future__ import annotations

import math
import sys

import numpy as np

from paper_repro.benchlib import bench_cli, best_time, loglog_slope, plot_loglog, write_results
from shapediam import Polygon, diameter_function, width_bruteforce

N_ANGLES = 2048


def smooth_convex_polygon(n: int, seed: int) -> np.ndarray:
    """``(n, 2)`` vertices, in order, of a random strictly convex polygon.

    The support points, at jittered normal directions ``theta_i``, of the
    convex curve with support function ``h = 1 + sum a_k cos(k theta) +
    b_k sin(k theta)`` over even ``k`` (odd harmonics do not change widths);
    ``h + h'' > 0`` keeps the curve strictly convex, so every point is a
    vertex and no two edges are parallel.
    """
    rng = np.random.default_rng(seed)
    theta = 2 * math.pi * (np.arange(n) + rng.uniform(-0.3, 0.3, n)) / n
    ks = np.array([2, 4, 6])
    coef = rng.uniform(-1, 1, (3, 2))
    coef *= 0.8 / np.sum((ks**2 - 1)[:, None] * np.abs(coef))
    h = 1 + np.sum(coef[:, :1] * np.cos(ks[:, None] * theta) + coef[:, 1:] * np.sin(ks[:, None] * theta), axis=0)
    dh = np.sum(-ks[:, None] * coef[:, :1] * np.sin(ks[:, None] * theta)
                + ks[:, None] * coef[:, 1:] * np.cos(ks[:, None] * theta), axis=0)
    c, s = np.cos(theta), np.sin(theta)
    return np.column_stack([h * c - dh * s, h * s + dh * c])


def exact_method(P: Polygon):
    d = diameter_function(P)
    return d, float(d.minima_values.min()), d.maxima


def calipers_numpy(V: np.ndarray) -> tuple[float, float]:
    """Minimum and maximum width of a convex polygon by vectorised rotating calipers.

    ``V`` is ``(n, 2)``, counter-clockwise, no repeated or collinear vertex.
    Edge ``i`` has direction angle ``a_i`` (increasing over one turn); the
    vertex farthest from its line starts the first edge turned by at least
    ``a_i + pi``, found for every edge at once by ``searchsorted``.
    """
    n = len(V)
    E = np.roll(V, -1, axis=0) - V
    a = np.unwrap(np.arctan2(E[:, 1], E[:, 0]))
    a = a - a[0]
    j = np.searchsorted(np.concatenate([a, a + 2 * math.pi]), a + math.pi) % n
    D = V[j] - V
    L = np.hypot(E[:, 0], E[:, 1])
    w = (E[:, 0] * D[:, 1] - E[:, 1] * D[:, 0]) / L
    D2 = V[j] - np.roll(V, -1, axis=0)
    far = np.maximum(np.hypot(D[:, 0], D[:, 1]), np.hypot(D2[:, 0], D2[:, 1]))
    return float(w.min()), float(far.max())


def shapely_min_width(geom) -> float:
    """What a shapely user writes: the length of GEOS's minimum-width segment."""
    import shapely

    return float(shapely.minimum_width(geom).length)


def sampled_method(P: Polygon, angles: np.ndarray):
    w = width_bruteforce(P.vertices, angles)
    return w


def disk_points(n: int, seed: int) -> np.ndarray:
    """``(n, 2)`` points uniform in the unit disk: most are interior, the hull has O(n^(1/3)) vertices."""
    rng = np.random.default_rng(seed)
    r, t = np.sqrt(rng.random(n)), rng.uniform(0, 2 * math.pi, n)
    return np.column_stack([r * np.cos(t), r * np.sin(t)])


def interleaved(fns, repeat: int):
    """Best wall time of each of ``fns`` over ``repeat`` rounds, the calls alternating.

    On a shared machine the load drifts between one method's repeats and the
    next's; alternating the calls lets every method see the same load, so the
    ratio of the best times is what one run can say. Returns the best times
    and each function's last result.
    """
    import time

    best, out = [math.inf] * len(fns), [None] * len(fns)
    for _ in range(max(1, repeat)):
        for k, fn in enumerate(fns):
            t0 = time.perf_counter()
            out[k] = fn()
            best[k] = min(best[k], time.perf_counter() - t0)
    return best, out


def _cyc(a, b):
    diff = abs(a - b) % math.pi
    return min(diff, math.pi - diff)


def main(quick: bool = False, sizes=None) -> dict:
    import shapely
    from scipy.spatial import ConvexHull

    if sizes is None:
        sizes = [10**2, 10**3, 10**4] if quick else [10**2, 10**3, 10**4, 10**5, 10**6]
    angles = np.arange(N_ANGLES) * (math.pi / N_ANGLES)
    rows = []
    for i, n in enumerate(sizes):
        pts = smooth_convex_polygon(n, seed=100 + i)
        rep = 5 if n <= 10**4 else (2 if n <= 10**5 else 1)
        t_poly, P = best_time(Polygon, pts, repeat=rep)
        shuffled = pts[np.random.default_rng(i).permutation(n)]
        # The issue-10 ratios (package against its peer) come from alternating calls, many at small n.
        pair_rep = 30 if n <= 10**4 else (7 if n <= 10**5 else 3)
        (t_poly_shuffled, t_qhull), (P2, hull) = interleaved([lambda: Polygon(shuffled), lambda: ConvexHull(shuffled)],
                                                             repeat=rep)
        assert P.n == n and not P.hull_used and P2.n == n and np.array_equal(P2.vertices, P.vertices)
        t_exact, (d, dmin, _) = best_time(exact_method, P, repeat=max(rep, 3))
        t_samp, w = best_time(sampled_method, P, angles, repeat=1 if n >= 10**5 else 3)
        # peers on the same points
        (t_pd, t_np), (_, (np_min, np_max)) = interleaved([lambda: diameter_function(Polygon(pts)),
                                                           lambda: calipers_numpy(P.vertices)], repeat=pair_rep)
        t_shp, shp_min = best_time(lambda: shapely_min_width(shapely.Polygon(pts)), repeat=rep)
        t_shp_pts, shp_min_pts = best_time(lambda: shapely_min_width(shapely.MultiPoint(shuffled)), repeat=rep)
        assert len(hull.vertices) == n
        # Points in general position, most of them interior (the hull's star-peel path).
        disk = disk_points(n, seed=300 + i)
        (t_poly_disk, t_qhull_disk), (P3, hull3) = interleaved([lambda: Polygon(disk), lambda: ConvexHull(disk)],
                                                               repeat=pair_rep)
        assert P3.hull_used and P3.n == len(hull3.vertices)
        # Error of the sampled approach against the exact function.
        phi_star = float(d.minima[int(np.argmin(d.minima_values))])
        j = int(np.argmin(w))
        prev, nxt = np.roll(w, 1), np.roll(w, -1)
        samp_min_idx = np.flatnonzero((w < prev) & (w <= nxt))
        # An exact minimum is "seen" when a sampled local minimum lies within one step.
        step = math.pi / N_ANGLES
        seen = sum(any(_cyc(angles[k], m) <= step for k in samp_min_idx) for m in d.minima)
        # The samples themselves are exact widths (the error is the grid's only).
        check = float(np.max(np.abs(w - d(angles))) / P.size)
        rows.append({
            "n": n,
            "Z": d.Z,
            "m (exact minima)": d.m,
            "t_polygon_ordered_s": t_poly,
            "t_polygon_shuffled_s": t_poly_shuffled,
            "t_exact_s": t_exact,
            "t_sampled_s": t_samp,
            "sampled/exact": t_samp / t_exact,
            "min_width_rel_err": (float(w[j]) - dmin) / dmin,
            "argmin_err_rad": _cyc(float(angles[j]), phi_star),
            "sampled local minima": int(len(samp_min_idx)),
            "exact minima within a step of a sampled min": int(seen),
            "samples_vs_exact_max_rel": check,
            "t_polygon+diameter_function_s": t_pd,
            "t_numpy_calipers_s": t_np,
            "polygon+diameter_function/numpy": t_pd / t_np,
            "numpy_min_width_rel_err": abs(np_min - dmin) / dmin,
            "numpy_max_width_rel_err": abs(np_max - float(d.maxima_values.max())) / float(d.maxima_values.max()),
            "t_shapely_min_width_s": t_shp,
            "shapely_min_width_rel_err": abs(shp_min - dmin) / dmin,
            "t_shapely_min_width_points_s": t_shp_pts,
            "shapely_points_min_width_rel_err": abs(shp_min_pts - dmin) / dmin,
            "t_scipy_convexhull_s": t_qhull,
            "polygon_shuffled/qhull": t_poly_shuffled / t_qhull,
            "disk_hull_vertices": P3.n,
            "t_polygon_disk_s": t_poly_disk,
            "t_scipy_convexhull_disk_s": t_qhull_disk,
            "polygon_disk/qhull": t_poly_disk / t_qhull_disk,
        })
        print(f"[bench_diameter] n={n}: exact {t_exact:.4g}s, sampled {t_samp:.4g}s, ratio {t_samp / t_exact:.1f}, "
              f"min-width err {rows[-1]['min_width_rel_err']:.2e}, argmin err {rows[-1]['argmin_err_rad']:.2e} rad, "
              f"minima {seen}/{d.m} seen", flush=True)
    ns = [r["n"] for r in rows]
    te = [r["t_exact_s"] for r in rows]
    big = [k for k, r in enumerate(rows) if r["n"] >= 10**4]
    huge = [k for k, r in enumerate(rows) if r["n"] >= 10**5]
    summary = {
        "quick": quick,
        "angles_sampled": N_ANGLES,
        "exact_loglog_slope_all": loglog_slope(ns, te),
        "exact_loglog_slope_n>=1e4": loglog_slope([ns[k] for k in big], [te[k] for k in big]) if len(big) >= 2 else float("nan"),
        # n = 10^4 still fits in cache: above it, memory-bound time per vertex is flat.
        "exact_loglog_slope_n>=1e5": loglog_slope([ns[k] for k in huge], [te[k] for k in huge]) if len(huge) >= 2 else float("nan"),
        "sampled_loglog_slope": loglog_slope(ns, [r["t_sampled_s"] for r in rows]),
        "polygon_ordered_loglog_slope_n>=1e4": loglog_slope([ns[k] for k in big], [rows[k]["t_polygon_ordered_s"] for k in big]) if len(big) >= 2 else float("nan"),
        "ratio_at_largest_n": rows[-1]["sampled/exact"],
        "max_min_width_rel_err": max(r["min_width_rel_err"] for r in rows),
        "max_argmin_err_rad": max(r["argmin_err_rad"] for r in rows),
        "max_samples_vs_exact_rel": max(r["samples_vs_exact_max_rel"] for r in rows),
        "max_polygon+diameter_function_over_numpy": max(r["polygon+diameter_function/numpy"] for r in rows),
        "max_polygon_shuffled_over_qhull": max(r["polygon_shuffled/qhull"] for r in rows),
        # Issue 10's targets: within 2x of the numpy loop for n >= 1e3, within 1.5x of qhull for n >= 1e5.
        "max_polygon+diameter_function_over_numpy_n>=1e3":
            max((r["polygon+diameter_function/numpy"] for r in rows if r["n"] >= 10**3), default=float("nan")),
        "max_polygon_shuffled_over_qhull_n>=1e5":
            max((r["polygon_shuffled/qhull"] for r in rows if r["n"] >= 10**5), default=float("nan")),
        "max_polygon_disk_over_qhull_n>=1e5":
            max((r["polygon_disk/qhull"] for r in rows if r["n"] >= 10**5), default=float("nan")),
        "target_within_2x_of_numpy_met": all(r["polygon+diameter_function/numpy"] <= 2 for r in rows
                                             if r["n"] >= 10**3),
        "target_hull_within_1.5x_of_qhull_met": all(max(r["polygon_shuffled/qhull"], r["polygon_disk/qhull"]) <= 1.5
                                                    for r in rows if r["n"] >= 10**5),
        "max_numpy_min_width_rel_err": max(r["numpy_min_width_rel_err"] for r in rows),
        "max_shapely_min_width_rel_err": max(r["shapely_min_width_rel_err"] for r in rows),
    }
    plot_loglog("bench_diameter", {
        "shapediam Polygon + diameter_function": (ns, [r["t_polygon+diameter_function_s"] for r in rows]),
        "shapediam diameter_function (Polygon built)": (ns, te),
        "numpy rotating calipers (min/max width)": (ns, [r["t_numpy_calipers_s"] for r in rows]),
        "shapely minimum_width (Polygon)": (ns, [r["t_shapely_min_width_s"] for r in rows]),
        f"{N_ANGLES}-angle sampling": (ns, [r["t_sampled_s"] for r in rows]),
    }, "vertices n (in order)", "Width of a convex polygon: exact function vs peers")
    plot_loglog("bench_diameter_hull", {
        "shapediam Polygon (shuffled points)": (ns, [r["t_polygon_shuffled_s"] for r in rows]),
        "scipy.spatial.ConvexHull": (ns, [r["t_scipy_convexhull_s"] for r in rows]),
        "shapely minimum_width (MultiPoint)": (ns, [r["t_shapely_min_width_points_s"] for r in rows]),
        "shapediam Polygon (ordered)": (ns, [r["t_polygon_ordered_s"] for r in rows]),
        "shapediam Polygon (uniform in a disk)": (ns, [r["t_polygon_disk_s"] for r in rows]),
        "scipy.spatial.ConvexHull (uniform in a disk)": (ns, [r["t_scipy_convexhull_disk_s"] for r in rows]),
    }, "points n", "Convex hull of unordered points")
    notes = __doc__.split("``python -m")[0].strip() + (
        "\n\nPeers: numpy calipers = `calipers_numpy` (min and max width only); shapely = "
        "`shapely.minimum_width(geometry).length` on `shapely.Polygon(vertices)` and on "
        "`shapely.MultiPoint(shuffled)`; "
        "qhull = `scipy.spatial.ConvexHull(shuffled)`, and on n points uniform in the unit disk (`*_disk_*`: "
        "general position, most points interior). *_rel_err against the exact minimum / maximum width. "
        "The issue-10 ratios `polygon+diameter_function/numpy`, `polygon_shuffled/qhull` and `polygon_disk/qhull` "
        "take the best of alternating calls (30 rounds up to n = 10^4, 7 at 10^5, 3 at 10^6; the hulls: as many "
        "as the Polygon rows), so that both sides see the same load."
        "\n\nTimes are best-of-k wall seconds on a shared 2-core machine; compare the in-process ratio. "
        "`t_exact_s` excludes building the Polygon (the hull), which is timed separately. "
        "`samples_vs_exact_max_rel` checks that both methods compute the same function at the sampled angles.")
    write_results("bench_diameter", rows, summary, notes)
    summary["appendix_a"] = appendix_a_accuracy(quick if sizes is None else max(sizes) < 10**5)
    return summary


def appendix_a_accuracy(quick: bool = False) -> dict:
    """Rebuilding d from (Phi, t): Appendix A's linear system vs the zonogon.

    Both give Theorem 2's unique d; the linear system's condition number grows
    like Z^2 (4/pi^2 Z^2 for evenly spread transitions), so its error does too,
    while the zonogon's d is accurate to rounding. Errors are against the
    original polygon's exact d at 4096 random angles, relative to its size.
    """
    from shapediam.shape.reconstruction import appendix_a_system, diameter_from_phi_t, phi_t_from_diameter

    sizes = [11, 101, 1001] if quick else [11, 101, 1001, 10**4 + 1, 10**5 + 1]
    x = np.random.default_rng(0).uniform(0, math.pi, 4096)
    rows = []
    for i, n in enumerate(sizes):
        P = Polygon(smooth_convex_polygon(n, seed=200 + i))
        d = diameter_function(P)
        phi, t = phi_t_from_diameter(d)
        row = {"Z": len(phi)}
        if len(phi) <= 1001:
            A, _, _ = appendix_a_system(phi, t, sparse=False)
            row["cond(A)"] = float(np.linalg.cond(A))
            row["cond/Z^2"] = row["cond(A)"] / len(phi) ** 2
        else:
            row["cond(A)"] = float("nan")
            row["cond/Z^2"] = float("nan")
        for m in ("appendix_a", "zonogon"):
            tm, dm = best_time(diameter_from_phi_t, phi, t, method=m, repeat=3)
            row[f"t_{m}_s"] = tm
            row[f"err_{m}"] = float(np.max(np.abs(dm(x) - d(x))) / P.size)
        rows.append(row)
        print(f"[bench_diameter] Appendix A, Z={row['Z']}: err {row['err_appendix_a']:.2e} (linear system) vs "
              f"{row['err_zonogon']:.2e} (zonogon)", flush=True)
    summary = {
        "quick": quick,
        "err_growth_loglog_slope": loglog_slope([r["Z"] for r in rows], [r["err_appendix_a"] for r in rows]),
        "max_err_zonogon": max(r["err_zonogon"] for r in rows),
        "time_loglog_slope_appendix_a_Z>=1e3": loglog_slope([r["Z"] for r in rows if r["Z"] >= 1000],
                                                            [r["t_appendix_a_s"] for r in rows if r["Z"] >= 1000])
        if sum(r["Z"] >= 1000 for r in rows) >= 2 else float("nan"),
    }
    import inspect

    write_results("bench_diameter_appendix_a", rows, summary, inspect.cleandoc(appendix_a_accuracy.__doc__))
    return summary


if __name__ == "__main__":
    sys.exit(bench_cli("bench_diameter", main, sizes_help="vertex counts, e.g. 100,1000,1e4"))
