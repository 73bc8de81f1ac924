"""Benchmark: the cost of R_2(e) against |Gamma_u| |Gamma_v| (Rao & Goldberg, Section 4).

The paper states that ``R_2(e)`` "can be computed in O(|Gamma_u||Gamma_v|)
time". :func:`shapediam.recognition.resolving.r2_cost` counts the work of the recursion
``R_2 = union over cells A x R(moved pair)``: the cells of the first grasp and
the break points the Lemma 5 merges pass over (``merge_steps``), and the
number of boxes of the result. Over pairs of perturbed regular polygons
with ``n`` (odd) vertices, which keep about ``n`` stable orientations (random
convex polygons have few), one vertex pair per polygon pair, we fit
log-log slopes of merge steps, boxes and wall time against
``|Gamma_u| |Gamma_v|``.

Peer, in the same process: R_2 by sampling, the way one would without the
recursion (:func:`sampled_r2`: the second reading's difference on a
``SAMPLES`` x ``SAMPLES`` grid of the two grasp angles, vectorised), timed on
the same pairs; the ratio is reported (the grid is an approximation, the
boxes are exact).

``python -m paper_repro.bench_resolving [--quick] [--sizes 9,17,...] [--out DIR]`` writes
``paper_repro/results/bench_resolving.{json,md}`` and ``figures/bench_resolving.png``
(time against ``|Gamma_u| |Gamma_v|``, log-log, slopes in the legend).
"""

from __future__ import annotations

import json
import sys
import time

import numpy as np

from paper_repro.benchlib import RESULTS as RESULTS_DIR
from paper_repro.benchlib import bench_cli, loglog_slope, plot_loglog, write_results
from shapediam.recognition.graph import PartLibrary
from shapediam.geometry.polygon import Polygon
from shapediam.recognition.resolving import r2_cost, resolving_set_c

RESULTS = RESULTS_DIR / "bench_resolving.json"
SIZES = (9, 17, 33, 65, 129)
QUICK_SIZES = (9, 17, 33)
REPEATS = 3
SAMPLES = 256  # grid of (first, second) grasp angles for the sampled peer


def perturbed_polygon(rng, n: int) -> Polygon:
    """A regular n-gon with vertex radii and angles jittered within its convexity margin."""
    ang = 2 * np.pi * (np.arange(n) + 0.2 * rng.uniform(-1, 1, n)) / n
    rad = 1 + (0.5 / n**2) * rng.uniform(-1, 1, n)
    return Polygon(np.column_stack([rad * np.cos(ang), rad * np.sin(ang)]))


def sampled_r2(lib: PartLibrary, u: int, v: int, threshold: float, samples: int = SAMPLES) -> np.ndarray:
    """R_2 of the pair ``(u, v)`` on a grid of grasp angles, boolean ``(samples, samples)``.

    Entry ``[i, j]``: after a first grasp at ``x_i`` and a second at ``x_j``
    (cell midpoints of ``[0, pi)``) the two second readings differ by more
    than ``threshold`` -- the definition of R_2(e) evaluated point by point
    (two :meth:`PartLibrary.migrate_table` calls), what one computes without
    the recursion.
    """
    xs = (np.arange(samples) + 0.5) * np.pi / samples
    after = lib.migrate_table([u, v], xs)  # (2, samples): stable orientations after the first grasp
    second = lib.migrate_table(after.ravel(), xs)  # (2 samples, samples)
    d = lib.diameters
    return np.abs(d[second[:samples]] - d[second[samples:]]) > threshold


def boxes_on_grid(boxes, samples: int = SAMPLES) -> np.ndarray:
    """Which points of :func:`sampled_r2`'s grid the exact boxes hold, boolean ``(samples, samples)``."""
    xs = (np.arange(samples) + 0.5) * np.pi / samples
    b = np.asarray(boxes, float).reshape(-1, 4)  # (B, 4): lo_1, hi_1, lo_2, hi_2
    in1 = (xs[:, None] >= b[:, 0]) & (xs[:, None] < b[:, 1])  # (samples, B)
    in2 = (xs[:, None] >= b[:, 2]) & (xs[:, None] < b[:, 3])
    return (in1.astype(np.int32) @ in2.T.astype(np.int32)) > 0


def measure(sizes=SIZES, repeats: int = REPEATS, seed: int = 0) -> dict:
    """Work and time of R_2 per size; slopes against ``|Gamma_u| |Gamma_v|`` (log-log).

    ``seconds`` is :func:`r2_cost` (the exact boxes and the work counts);
    ``sampled_seconds`` is :func:`sampled_r2` on the same pair, and
    ``grid_agreement`` the fraction of its grid points on which it and the
    exact boxes agree.
    """
    rng = np.random.default_rng(seed)
    rows = []
    for n in sizes:
        for _ in range(repeats):
            lib = PartLibrary([("a", perturbed_polygon(rng, n)), ("b", perturbed_polygon(rng, n))])
            u, v = 0, lib.offsets[1]
            t0 = time.perf_counter()
            c = r2_cost(lib, u, v, 0.0)
            c["seconds"] = time.perf_counter() - t0
            c["n"] = n
            c["product"] = c["gamma_u"] * c["gamma_v"]
            t0 = time.perf_counter()
            grid = sampled_r2(lib, u, v, 0.0)
            c["sampled_seconds"] = time.perf_counter() - t0
            c["sampled/exact"] = c["sampled_seconds"] / c["seconds"]
            c["grid_agreement"] = float(np.mean(grid == boxes_on_grid(resolving_set_c(lib, u, v, 2, 0.0))))
            rows.append(c)
    x = np.log([r["product"] for r in rows])
    slopes = {k: float(np.polyfit(x, np.log([max(r[k], 1e-12) for r in rows]), 1)[0])
              for k in ("merge_steps", "boxes", "seconds")}
    return {"rows": rows, "slopes_vs_gamma_product": slopes}


def main(quick: bool = False, sizes=None) -> dict:
    res = measure(QUICK_SIZES if quick else (tuple(sizes) if sizes else SIZES))
    rows = res["rows"]
    products = [r["product"] for r in rows]
    summary = {f"slope_{k}_vs_gamma_product": v for k, v in res["slopes_vs_gamma_product"].items()}
    summary["slope_sampled_seconds_vs_gamma_product"] = loglog_slope(products, [r["sampled_seconds"] for r in rows])
    summary["min_grid_agreement"] = min(r["grid_agreement"] for r in rows)
    largest = [r for r in rows if r["n"] == max(r_["n"] for r_ in rows)]
    summary["sampled_over_exact_at_largest_n"] = float(np.median([r["sampled/exact"] for r in largest]))
    plot_loglog("bench_resolving", {
        "exact R_2 boxes (r2_cost)": (products, [r["seconds"] for r in rows]),
        f"R_2 sampled on a {SAMPLES}x{SAMPLES} grid": (products, [r["sampled_seconds"] for r in rows]),
    }, "|Gamma_u| |Gamma_v|", "R_2(e): exact recursion vs grid sampling")
    notes = __doc__.split("``python -m")[0].strip() + (
        f"\n\n{REPEATS} polygon pairs per size (seed 0), threshold 0. Wall seconds, one run each on the shared "
        "2-core machine. `grid_agreement`: the fraction of the sampled grid's points on which it equals the "
        "exact boxes (points near a box edge can fall either way).")
    path = write_results("bench_resolving", rows, summary, notes)
    # Readers of the earlier file read the slopes at the top level: kept there too.
    payload = json.loads(path.read_text(encoding="utf-8"))
    payload["slopes_vs_gamma_product"] = res["slopes_vs_gamma_product"]
    path.write_text(json.dumps(payload, indent=2) + "\n", encoding="utf-8")
    return summary


if __name__ == "__main__":
    sys.exit(bench_cli("bench_resolving", main, sizes_help="polygon vertex counts (odd), e.g. 9,17,33"))
