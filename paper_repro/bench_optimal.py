"""Benchmark: the optimal planner against the printed OPT_GRASP and exhaustive search.

For clique sizes q = 4 ... 20 and beyond (random parts scaled so that their
smallest stable diameters coincide; q is the largest clique of the graph of
stable diameters at threshold 2 eps), in one process:

* wall time of the optimal planner (:mod:`shapediam.planning.optimal`), of the
  printed dynamic programme OPT_GRASP (3.5.2, its O(n^4 2^q) enumeration of
  sub-cliques) and of exhaustive search over all plans of bounded depth,
  each capped at ``CAP`` seconds; their ratios;
* plan lengths: optimal, OPT_GRASP's (and whether the verifier accepts it),
  exhaustive search's, the lower bounds (information bound ``ceil(log_b k)``
  and the hardest pair's separation depth), and the mean grasps of random
  grasping with a Bayesian estimator (Gaussian noise, sigma = eps / 3);
* the largest q each method solves within the cap, and the log2-time slope
  against q (2^q growth has slope 1);
* the other printed planner, SUBOPTIMAL as printed (3.5.1, ``variant="paper"``):
  its time, plan length and whether the verifier accepts its plan.

Plot: ``figures/bench_optimal.png`` (time against q, log-log, slopes in the legend).

Run: ``.venv/bin/python -m paper_repro.bench_optimal [--quick] [--sizes 4,8,16,...] [--out DIR]``.
"""

from __future__ import annotations

import math
import sys
import time

import numpy as np

from paper_repro.benchlib import bench_cli, best_time, plot_loglog, write_results
from shapediam.bayes import random_grasping
from shapediam.graph import StableDiameterGraph
from shapediam.planning.exhaustive import exhaustive_length
from shapediam.planning.hypotheses import HypothesisSpace, coinciding_parts
from shapediam.planning.opt_grasp import opt_grasp
from shapediam.planning.optimal import PlanningTimeout
from shapediam.planning.optimal import plan as optimal_plan
from shapediam.planning.suboptimal import suboptimal
from shapediam.verify import verify_plan

EPS = 0.02


def clique_set(q: int, eps: float = EPS, max_tries: int = 400):
    """A random part set whose largest clique (threshold 2 eps) has exactly q vertices.

    Sets with a pair of parts no grasp sequence separates are skipped, so that
    exhaustive search (whose leaves name one part) can be compared.
    """
    for seed in range(max_tries):
        for k in range(q, max(1, q // 2), -1):
            parts = coinciding_parts(k, seed=1000 * q + seed)
            g = StableDiameterGraph(parts, eps, factor=2.0)
            qq = max(len(c) for c in g.maximal_cliques)
            if qq == q and not HypothesisSpace(parts, eps).inseparable.any():
                return parts, g
            if qq < q:
                break
    raise RuntimeError(f"no part set with a {q}-clique found")


def timed(fn, cap):
    t0 = time.perf_counter()
    try:
        out = fn()
    except PlanningTimeout:
        return None, time.perf_counter() - t0
    return out, time.perf_counter() - t0


def main(quick: bool = False, sizes=None):
    cap = 5.0 if quick else 60.0
    qs = list(range(4, 11)) if quick else list(range(4, 21)) + [24, 28, 32, 40, 48, 56, 64]
    if sizes is not None:
        qs = sorted(sizes)
    rows = []
    dp_alive = exh_alive = opt_alive = True
    for q in qs:
        parts, g = clique_set(q)
        sp = HypothesisSpace(parts, EPS)
        row = {"q": q, "parts": len(parts), "n": g.n}
        # optimal planner
        if not opt_alive:
            break
        try:
            t_opt, p = best_time(lambda: optimal_plan(parts, EPS, time_limit=cap, space=HypothesisSpace(parts, EPS)),
                                 repeat=1 if q > 12 else 3)
        except PlanningTimeout:
            row["t_optimal"] = f">{cap:g}"
            rows.append(row)
            break
        if True:
            row["t_optimal"] = t_opt
            row["len_optimal"] = p.length
            rep = verify_plan(parts, p)
            row["optimal_verified"] = rep.correct
            row["mean_optimal"] = rep.mean_grasps
            opt_alive = t_opt < cap
        # printed DP
        if dp_alive:
            r, t_dp = timed(lambda: opt_grasp(parts, EPS, factor=2.0, time_limit=cap), cap)
            if r is None:
                row["t_printed_dp"] = f">{cap:g}"
                dp_alive = False
            else:
                row["t_printed_dp"] = t_dp
                row["len_printed_dp"] = r.plan.length
                row["printed_dp_verified"] = verify_plan(parts, r.plan).correct
                row["subcliques"] = r.subcliques
                row["ratio_dp/opt"] = t_dp / row["t_optimal"]
        # exhaustive search
        if exh_alive:
            L, t_ex = timed(lambda: exhaustive_length(parts, EPS, max_grasps=row["len_optimal"], time_limit=cap), cap)
            if L is None and t_ex >= cap:
                row["t_exhaustive"] = f">{cap:g}"
                exh_alive = False
            else:
                row["t_exhaustive"] = t_ex
                row["len_exhaustive"] = L
                row["ratio_exh/opt"] = t_ex / row["t_optimal"]
        # the other printed planner (fast: no cap needed)
        t_sub, sr = best_time(lambda: suboptimal(parts, EPS, variant="paper"), repeat=1 if q > 12 else 3)
        row["t_printed_suboptimal"] = t_sub
        row["len_printed_suboptimal"] = sr.plan.length
        row["printed_suboptimal_verified"] = verify_plan(parts, sr.plan).correct
        # bounds and the random-grasping baseline
        B = max(2, sp.max_branches)
        row["info_bound"] = math.ceil(math.log(len(parts)) / math.log(B) - 1e-12) if len(parts) > 1 else 0
        row["pair_bound"] = 1 + sp.pair_bound(np.arange(sp.n))
        rg = random_grasping(parts, EPS / 3, trials=100 if quick else 300, seed=q, space=sp)
        row["random_mean"] = rg.mean_grasps
        row["random_p90"] = rg.quantile(0.9)
        row["random_success"] = rg.success_rate
        rows.append(row)
        print(row, flush=True)

    def largest(key):
        ok = [r["q"] for r in rows if isinstance(r.get(key), float) and r[key] < cap]
        return max(ok) if ok else None

    def slope2(key):
        pts = [(r["q"], r[key]) for r in rows if isinstance(r.get(key), float) and r[key] > 0.05]
        if len(pts) < 3:
            return None
        x, y = np.array(pts).T
        return float(np.polyfit(x, np.log2(y), 1)[0])

    by_q = {r["q"]: r for r in rows}
    summary = {
        "eps": EPS,
        "cap_seconds": cap,
        "largest_q_optimal": largest("t_optimal"),
        "largest_q_printed_dp": largest("t_printed_dp"),
        "largest_q_exhaustive": largest("t_exhaustive"),
        "t_optimal_q20": by_q.get(20, {}).get("t_optimal"),
        "ratio_dp/opt_q16": by_q.get(16, {}).get("ratio_dp/opt"),
        "printed_dp_log2_time_slope_per_q": slope2("t_printed_dp"),
        "optimal_equals_exhaustive": all(r["len_exhaustive"] == r["len_optimal"] for r in rows if "len_exhaustive" in r),
        "all_optimal_plans_verified": all(r.get("optimal_verified", True) for r in rows),
        "printed_dp_plans_rejected": sum(1 for r in rows if r.get("printed_dp_verified") is False),
        "printed_dp_plans_run": sum(1 for r in rows if "printed_dp_verified" in r),
        "printed_suboptimal_plans_rejected": sum(1 for r in rows if r.get("printed_suboptimal_verified") is False),
        "printed_suboptimal_plans_run": sum(1 for r in rows if "printed_suboptimal_verified" in r),
    }

    def series(key):
        pts = [(r["q"], r[key]) for r in rows if isinstance(r.get(key), float)]
        return tuple(zip(*pts)) if pts else ((), ())

    plot_loglog("bench_optimal", {"optimal planner": series("t_optimal"),
                                  "printed OPT_GRASP (3.5.2)": series("t_printed_dp"),
                                  "exhaustive search": series("t_exhaustive"),
                                  "printed SUBOPTIMAL (3.5.1)": series("t_printed_suboptimal")},
                "largest clique q", f"Planners on q-cliques, eps = {EPS} (cap {cap:g} s)")
    t20 = summary["t_optimal_q20"]
    r16 = summary["ratio_dp/opt_q16"]
    summary["target_q20_under_10s"] = None if t20 is None else bool(t20 < 10)
    summary["target_10x_at_q16"] = None if r16 is None else bool(r16 >= 10)
    notes = (f"Random parts with coinciding smallest stable diameters, eps = {EPS}; q = largest clique at "
             f"threshold 2 eps. Times in seconds (wall, one process, cap {cap:g} s; '>cap' = not finished). "
             "len_* are plan lengths (grasps, first included); *_verified = accepted by shapediam.verify. "
             "info_bound = ceil(log_b k), pair_bound = 1 + the hardest pair's separation depth (lower bounds). "
             "random_* = random grasping with a Bayesian estimator, Gaussian noise sigma = eps/3, stop at 99% posterior. "
             "*_printed_suboptimal = SUBOPTIMAL as printed (variant paper), its plan checked by the same verifier.")
    write_results("bench_optimal", rows, summary, notes)
    return summary


if __name__ == "__main__":
    sys.exit(bench_cli("bench_optimal", main, sizes_help="clique sizes q, e.g. 4,8,16"))
