"""Benchmark of probe selection (Canny & Paulos, Section 7 and Theorem 2).

Random convex polygons (Valtr's uniform construction) of 8 ... 10,000 edges,
two probes per edge (Section 4.2), target quality ``(1 + slack) Gamma(S)``
of the full initial set. For each selection method: wall time (log-log
slope against n; the paper claims O(n log^2 n)), probe count as a ratio to
the exact optimum (MILP with constraint generation, where it finishes) and
otherwise to the LP lower bound, and quality ratio to the full initial set.
Every chosen set's quality is the exact Gamma recomputed from scratch.

Targets (issue 6): within 2x of the optimal count on every instance where the
optimum is known; 10,000 edges (placement + Gamma of the initial set +
Bronnimann-Goodrich) in under 10 s.

Targets (issue 10), in a scaling section (:func:`scaling`, one Valtr polygon per
size, seed 0, slack 0.01): probe selection (placement + Gamma of the initial set
+ Bronnimann-Goodrich) at 10^5 edges at least 3x faster than the code before
issue 10 (``paper_repro/baselines/probing_*.py``, commit 4e6bd7c, run in the
same process on the same polygon; it must choose the same probes), and 10^6
edges within 60 s. Results: ``paper_repro/results/bench_probing_scaling.*`` (``--scaling-only``
reruns just this section and merges its summary into ``bench_probing``'s).

Plots: ``figures/bench_probing.png`` (worst time per size against n, log-log) and
``figures/bench_probing_scaling.png`` (the scaling section).
``python -m paper_repro.bench_probing [--quick] [--sizes 8,16,...] [--out DIR]``.
"""

from __future__ import annotations

import inspect
import math
import time

import numpy as np

from paper_repro.benchlib import bench_cli, best_time, loglog_slope, plot_loglog, write_results
from shapediam import Polygon
from shapediam.probing.displacement import displacement_polytope
from shapediam.probing.placement import initial_probes
from shapediam.probing.selection import (
    CoverProblem,
    bronnimann_goodrich,
    exact_milp,
    greedy_deepest_cut,
    lp_lower_bound,
)

MILP_MAX_EDGES = 128
MILP_TIME = 60.0
MILP_TIME_LARGE = 15.0


def valtr_polygon(n: int, seed) -> Polygon:
    """A uniformly random convex polygon with ``n`` vertices (Valtr 1995), unit-ish size."""
    rng = np.random.default_rng(seed)

    def chain(m):
        x = np.sort(rng.random(m))
        a, b = [x[0]], [x[0]]
        for v in x[1:-1]:
            (a if rng.random() < 0.5 else b).append(v)
        a.append(x[-1]), b.append(x[-1])
        return np.r_[np.diff(a), -np.diff(b)]

    dx, dy = chain(n), chain(n)
    rng.shuffle(dy)
    v = np.column_stack([dx, dy])
    v = v[np.argsort(np.arctan2(v[:, 1], v[:, 0]))]
    return Polygon(np.cumsum(v, axis=0))


def ellipse_polygon(n: int, seed, aspect: float = 4.0) -> Polygon:
    """Random points on an ellipse of the given aspect ratio (elongated parts need more probes)."""
    rng = np.random.default_rng(seed)
    t = np.sort(rng.uniform(0, 2 * math.pi, n))
    return Polygon(np.column_stack([aspect * np.cos(t), np.sin(t)]))


FAMILIES = {"valtr": valtr_polygon, "ellipse": ellipse_polygon}


def instance(family: str, n: int, seed: int, slack: float, milp: float) -> dict:
    P = FAMILIES[family](n, seed)
    sigma = 0.05 * float(np.median(P.edge_lengths))
    eps = sigma / 50

    def setup():
        pl = initial_probes(P, sigma)
        S = displacement_polytope(pl.probes, eps)
        return pl, S

    t_setup, (pl, S) = best_time(setup, repeat=2)
    pr = pl.probes
    row = {"family": family, "n": P.n, "seed": seed, "slack": slack, "probes": len(pr), "short_edges": len(pl.short_edges),
           "t_setup": t_setup}
    target = (1 + slack) * S.gamma
    prob = CoverProblem(pr, eps, target)

    def recheck(sel):
        return displacement_polytope(pr.subset(sel.indices), eps).gamma / S.gamma

    t_bg, bg = best_time(lambda: bronnimann_goodrich(prob, seed=seed), repeat=2)
    t_gr, gr = best_time(lambda: greedy_deepest_cut(prob), repeat=2)
    t_un, un = best_time(lambda: bronnimann_goodrich(prob, seed=seed, paired=False), repeat=1)
    # BG's own schedule: double the guess c after each unsuccessful phase.
    t_b2, b2 = best_time(lambda: bronnimann_goodrich(prob, seed=seed, growth=2.0), repeat=1)
    row.update({"t_bg": t_bg, "t_greedy": t_gr, "t_bg_unpaired": t_un,
                "t_bg_doubling": t_b2, "bg": bg.count, "bg_raw": bg.raw_count, "bg_doubling": b2.count,
                "bg_doubling_raw": b2.raw_count, "greedy": gr.count, "greedy_raw": gr.raw_count,
                "unpaired_probes": un.count, "unpaired_halfspaces": un.info.get("halfspaces"),
                "q_bg": recheck(bg), "q_greedy": recheck(gr), "q_unpaired": recheck(un)})
    assert bg.feasible and gr.feasible and un.feasible and b2.feasible
    opt, dirs, t_milp = None, None, math.nan
    milp_lb = 0
    if milp:
        t0 = time.perf_counter()
        m, dirs = exact_milp(prob, time_limit=milp)
        t_milp = time.perf_counter() - t0
        if m.optimal:
            opt = m.count
        else:
            # The MILP optimum over the ranges generated so far still bounds the count from below.
            milp_lb = int(m.info.get("lower_bound", 0))
    t0 = time.perf_counter()
    lp, lb = lp_lower_bound(prob, dirs, n_directions=64)
    lb = max(lb, milp_lb)
    row.update({"t_milp": t_milp, "t_lp": time.perf_counter() - t0, "opt": opt if opt is not None else "",
                "lp": lp, "lb": lb})
    ref = opt if opt is not None else lb
    row.update({"ref": "opt" if opt is not None else "lb", "bg_ratio": bg.count / ref,
                "greedy_ratio": gr.count / ref, "bg_doubling_ratio": b2.count / ref, "unpaired_ratio": un.count / ref})
    return row


SCALING_SIZES = (10**4, 10**5, 10**6)
# The pre-issue-10 code takes about a minute at 10^5 edges and its 3-D qhull grows faster than linearly:
# at 10^6 it would take the better part of an hour of the shared machine, so it stops at 10^5.
BASELINE_MAX_EDGES = 10**5


def _selection_steps(P: Polygon, placement, displacement, selection) -> dict:
    """Placement, Gamma, the cover problem and Bronnimann-Goodrich timed apart, with the modules given."""
    sigma = 0.05 * float(np.median(P.edge_lengths))
    eps = sigma / 50
    t = [time.perf_counter()]
    pl = placement.initial_probes(P, sigma)
    t.append(time.perf_counter())
    S = displacement.displacement_polytope(pl.probes, eps)
    t.append(time.perf_counter())
    prob = selection.CoverProblem(pl.probes, eps, 1.01 * S.gamma)
    t.append(time.perf_counter())
    bg = selection.bronnimann_goodrich(prob, seed=0)
    t.append(time.perf_counter())
    assert bg.feasible
    steps = dict(zip(("placement", "gamma", "cover_problem", "bg"), np.diff(t).tolist()))
    return {"probes": len(pl.probes), "Gamma": float(S.gamma), "indices": tuple(int(i) for i in bg.indices),
            "count": bg.count, "total": t[-1] - t[0], **steps}


def scaling(sizes=SCALING_SIZES) -> tuple[list[dict], dict]:
    """Issue 10's rows: probe selection at 10^4 ... 10^6 edges, the package against its pre-issue-10 code.

    Both run on the same polygon in this process, one after the other (best
    of two below 10^5 edges, one run above); the old code up to
    :data:`BASELINE_MAX_EDGES`. Each step is timed apart so that the row
    shows where the time goes.
    """
    import shapediam.probing.displacement as new_d
    import shapediam.probing.placement as new_p
    import shapediam.probing.selection as new_s
    from paper_repro.baselines import probing_displacement as old_d
    from paper_repro.baselines import probing_placement as old_p
    from paper_repro.baselines import probing_selection as old_s

    rows, at = [], {}
    for n in sizes:
        P = valtr_polygon(n, 0)  # P.n may fall a little short of n: Valtr's edge vectors can be parallel
        reps = 2 if n < 10**5 else 1
        new = min((_selection_steps(P, new_p, new_d, new_s) for _ in range(reps)), key=lambda r: r["total"])
        row = {"n_asked": n, "n": P.n, "probes": new["probes"], "count": new["count"], "t_total": new["total"],
               **{f"t_{k}": new[k] for k in ("placement", "gamma", "cover_problem", "bg")}}
        if n <= BASELINE_MAX_EDGES:
            old = min((_selection_steps(P, old_p, old_d, old_s) for _ in range(reps)), key=lambda r: r["total"])
            row.update({"t_total_before": old["total"],
                        **{f"t_{k}_before": old[k] for k in ("placement", "gamma", "cover_problem", "bg")},
                        "speedup": old["total"] / new["total"],
                        "same_selection": old["indices"] == new["indices"] and old["Gamma"] == new["Gamma"]})
        else:
            row.update({"t_total_before": None, "t_placement_before": None, "t_gamma_before": None,
                        "t_cover_problem_before": None, "t_bg_before": None, "speedup": None,
                        "same_selection": None})
        rows.append(row)
        at[n] = row
        print(f"  scaling n={P.n}: {row['t_total']:.3g}s (placement {row['t_placement']:.3g}, Gamma "
              f"{row['t_gamma']:.3g}, cover {row['t_cover_problem']:.3g}, BG {row['t_bg']:.3g}); before: "
              f"{row['t_total_before']}, same selection {row['same_selection']}", flush=True)
    ns = [r["n"] for r in rows]
    summary = {
        "scaling_sizes": ns,
        "scaling_slope_total": loglog_slope(ns, [r["t_total"] for r in rows]),
        "scaling_same_selection_as_before": all(r["same_selection"] for r in rows if r["same_selection"] is not None),
        "scaling_speedup_n1e5": at[10**5]["speedup"] if 10**5 in at else None,
        "scaling_seconds_n1e6": at[10**6]["t_total"] if 10**6 in at else None,
    }
    summary["target_3x_faster_at_1e5_met"] = (summary["scaling_speedup_n1e5"] >= 3
                                             if summary["scaling_speedup_n1e5"] is not None else None)
    summary["target_1e6_within_60s_met"] = (summary["scaling_seconds_n1e6"] <= 60
                                           if summary["scaling_seconds_n1e6"] is not None else None)
    old = [r for r in rows if r["t_total_before"] is not None]
    plot_loglog("bench_probing_scaling", {
        "shapediam (placement + Gamma + BG)": (ns, [r["t_total"] for r in rows]),
        "shapediam Gamma of the initial set": (ns, [r["t_gamma"] for r in rows]),
        "shapediam Bronnimann-Goodrich": (ns, [r["t_bg"] for r in rows]),
        "before issue 10 (placement + Gamma + BG)": ([r["n"] for r in old], [r["t_total_before"] for r in old]),
    }, "edges n", "Probe selection, package vs its pre-issue-10 code")
    notes = (inspect.cleandoc(scaling.__doc__) + "\n\nValtr polygon, seed 0, sigma = 0.05 x median edge, eps = "
             "sigma / 50, target 1.01 Gamma(S), BG seed 0. `t_*_before`: the same steps with "
             "`paper_repro/baselines/probing_{placement,displacement,selection}.py` (commit 4e6bd7c, only the imports "
             "made absolute; the Polygon is the package's); `same_selection`: the same probes chosen and the same "
             "Gamma. Wall seconds on the shared 2-core machine: compare the ratio `speedup`.")
    write_results("bench_probing_scaling", rows, summary, notes)
    return rows, summary


def merge_scaling() -> dict:
    """Rerun only :func:`scaling` and merge its summary entries into the existing ``bench_probing`` results.

    The other rows and entries stay as they were; their plot is left alone.
    """
    import json
    import os
    from pathlib import Path

    from paper_repro.benchlib import RESULTS

    src = Path(os.environ.get("SHAPEDIAM_RESULTS_DIR") or RESULTS) / "bench_probing.json"
    if not src.exists():
        src = RESULTS / "bench_probing.json"
    old = json.loads(src.read_text(encoding="utf-8"))
    _, scaled = scaling()
    summary = {k: v for k, v in old["summary"].items() if not k.startswith(("scaling_", "target_"))}
    summary.update(scaled)
    md = src.with_suffix(".md")
    notes = md.read_text(encoding="utf-8").split("\n\n| ")[0].split("\n", 2)[2].strip() if md.exists() else ""
    write_results("bench_probing", old["rows"], summary, notes)
    return summary


def main(quick: bool = False, sizes=None) -> dict:
    sizes_given = sizes is not None
    if sizes is None:
        sizes = [8, 16, 32, 64, 128, 256] if quick else [8, 16, 32, 64, 128, 256, 512, 1024, 2048, 4096, 10000]
    rows = []
    for n in sizes:
        seeds = range(3) if n <= 64 else range(2) if n <= 1024 else range(1)
        for family in FAMILIES:
            for slack in (0.0, 0.01, 0.1):
                for s in seeds:
                    # Every small instance gets the exact MILP; large ones one seed at slack 0.01, shorter.
                    milp = MILP_TIME if n <= MILP_MAX_EDGES else (MILP_TIME_LARGE if s == 0 and slack == 0.01 else 0)
                    r = instance(family, n, s, slack, milp=milp)
                    rows.append(r)
                    print(f"  {family} n={n} seed={s} slack={slack}: bg={r['bg']} greedy={r['greedy']} "
                          f"unpaired={r['unpaired_probes']} opt={r['opt']} lb={r['lb']} t_bg={r['t_bg']:.3g}s "
                          f"t_setup={r['t_setup']:.3g}s", flush=True)
    big = [r for r in rows if r["n"] >= 64] or rows  # --sizes below 64: slopes over what was run
    ns = [r["n"] for r in big]
    with_opt = [r for r in rows if r["ref"] == "opt"]
    largest = max(r["n"] for r in rows)
    t_largest = max(r["t_setup"] + r["t_bg"] for r in rows if r["n"] == largest)
    summary = {
        "slope_bg_total": loglog_slope(ns, [r["t_setup"] + r["t_bg"] for r in big]),
        "slope_bg_selection_only": loglog_slope(ns, [r["t_bg"] for r in big]),
        "slope_greedy_selection_only": loglog_slope(ns, [r["t_greedy"] for r in big]),
        "slope_bg_doubling_selection_only": loglog_slope(ns, [r["t_bg_doubling"] for r in big]),
        "slope_setup": loglog_slope(ns, [r["t_setup"] for r in big]),
        "slope_n_log2n_reference": loglog_slope(ns, [n * math.log(n) ** 2 for n in ns]),
        "instances_with_optimum": len(with_opt),
        "max_bg_over_opt": max((r["bg_ratio"] for r in with_opt), default=None),
        "max_greedy_over_opt": max((r["greedy_ratio"] for r in with_opt), default=None),
        "max_bg_doubling_over_opt": max((r["bg_doubling_ratio"] for r in with_opt), default=None),
        "max_bg_doubling_raw_over_opt": max((r["bg_doubling_raw"] / r["opt"] for r in with_opt), default=None),
        "max_bg_raw_over_opt": max((r["bg_raw"] / r["opt"] for r in with_opt), default=None),
        "max_unpaired_over_opt": max((r["unpaired_ratio"] for r in with_opt), default=None),
        "mean_bg_over_opt": float(np.mean([r["bg_ratio"] for r in with_opt])) if with_opt else None,
        "bg_within_2x_of_opt_everywhere": all(r["bg_ratio"] <= 2 for r in with_opt),
        "greedy_within_2x_of_opt_everywhere": all(r["greedy_ratio"] <= 2 for r in with_opt),
        "max_bg_over_lb_no_opt": max([r["bg_ratio"] for r in rows if r["ref"] == "lb"] or [float("nan")]),
        "max_quality_ratio_bg": max(r["q_bg"] for r in rows),
        "max_quality_ratio_greedy": max(r["q_greedy"] for r in rows),
        "largest_n": largest,
        "largest_total_seconds_bg": t_largest,
        "largest_under_10s": t_largest < 10.0,
        "max_milp_seconds": max(r["t_milp"] for r in rows if not math.isnan(r["t_milp"])),
        "largest_n_with_optimum": max(r["n"] for r in with_opt),
        "milp_attempts_unfinished": sum(1 for r in rows if not math.isnan(r["t_milp"]) and r["ref"] != "opt"),
        "median_milp_over_bg_time": float(np.median([r["t_milp"] / r["t_bg"] for r in with_opt])),
        "max_opt_count": max(r["opt"] for r in with_opt),
        "max_bg_count": max(r["bg"] for r in rows),
        "unpaired_over_paired_max": max(r["unpaired_probes"] / r["bg"] for r in rows),
        "unpaired_halfspaces_over_paired_probes_max": max(r["unpaired_halfspaces"] / r["bg"] for r in rows),
    }
    def worst(key, finite=True):
        ns_ = sorted({r["n"] for r in rows})
        pts = [(n, max(r[key] for r in rows if r["n"] == n and not (finite and math.isnan(r[key])))) for n in ns_
               if any(not math.isnan(r[key]) for r in rows if r["n"] == n)]
        return tuple(zip(*pts)) if pts else ((), ())

    for r in rows:
        r["t_setup+bg"] = r["t_setup"] + r["t_bg"]
    plot_loglog("bench_probing", {"placement + Gamma + Bronnimann-Goodrich": worst("t_setup+bg"),
                                  "placement + Gamma of the initial set": worst("t_setup"),
                                  "Bronnimann-Goodrich (selection)": worst("t_bg"),
                                  "greedy deepest cut (selection)": worst("t_greedy"),
                                  "exact MILP (capped)": worst("t_milp"),
                                  "LP lower bound": worst("t_lp")},
                "edges n", "Probe selection, worst instance per size")
    for r in rows:
        del r["t_setup+bg"]
    notes = __doc__ + (
        "\nColumns: probes = initial probes (2 per edge that holds them); t_setup = placement + Gamma of the "
        "initial set; t_bg / t_greedy / t_bg_unpaired = selection time; bg, greedy = probes chosen (after "
        "pruning; *_raw before); unpaired_* = Bronnimann-Goodrich on the 2k half-spaces as unrelated elements; "
        "q_* = exact Gamma of the chosen set over Gamma of the initial set; opt = MILP optimum (blank: not "
        "computed or not finished: the MILP runs on every instance up to 128 edges for 60 s, and beyond on seed 0 at "
        "slack 0.01 for 15 s); lp, lb = LP relaxation and the integer bound (with the unfinished MILP's bound over "
        "the ranges it generated, when larger); *_ratio = count / (opt or lb).")
    # --quick and --sizes trial runs: the scaling section at small sizes only
    _, scaled = scaling((10**3, 10**4) if quick or sizes_given else SCALING_SIZES)
    summary.update(scaled)
    write_results("bench_probing", rows, summary, notes)
    return summary


def cli(argv=None) -> int:
    """The benchmark's command line; ``--scaling-only [--out DIR]`` reruns just the scaling section and merges it."""
    import sys

    from paper_repro.benchlib import OneLineParser, set_output_dir

    argv = list(sys.argv[1:] if argv is None else argv)
    if "--scaling-only" in argv:
        ap = OneLineParser(prog="python -m paper_repro.bench_probing --scaling-only")
        ap.add_argument("--scaling-only", action="store_true")
        ap.add_argument("--out", default=None, help="write results/ and figures/ under DIR instead")
        set_output_dir(ap.parse_args(argv).out)
        print(merge_scaling())
        return 0
    return bench_cli("bench_probing", main, argv, sizes_help="edge counts, e.g. 8,16,32")


if __name__ == "__main__":
    import sys

    sys.exit(cli())
