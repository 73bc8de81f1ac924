"""Benchmark: the optimal planner against the printed OPT_GRASP and exhaustive search.

For clique sizes q = 4 ... 20 and beyond (random parts scaled so that their
smallest stable diameters coincide; q is the largest clique of the graph of
stable diameters at threshold 2 eps), in one process:

* wall time of the optimal planner (:mod:`shapediam.recognition.planning.optimal`), of the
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
  its time, plan length and whether the verifier accepts its plan;
* the optimal planner against its own code before issue 10
  (:mod:`paper_repro.baselines.optimal`, capped at ``BASE_CAP`` seconds) for
  q = 48, 56, 64: both in this process, back to back on the same instance,
  their time ratio (``ratio_at_least`` when the baseline hit its cap) and
  whether the two plans are identical;
* the optimal planner's peak memory (peak resident size of a forked child
  that runs the search, less its size before) against the
  hypothesis sets its search keeps, and the log-log slope of one against
  the other;
* parts with many vertices: regular n-gons (n = 100 ... 1000) alone, and a
  set of a regular 1000-gon, a 999-gon and three random pentagons as wide
  (smallest stable diameter 2, confusable with the gons), with the
  optimal planner's time, peak memory and blocks of equivalent hypotheses.

Plot: ``figures/bench_optimal.png`` (time against q, log-log, slopes in the legend).

Run: ``.venv/bin/python -m paper_repro.bench_optimal [--quick] [--sizes 4,8,16,...] [--out DIR]``.
"""

from __future__ import annotations

import math
import os
import pickle
import sys
import time

import numpy as np

from paper_repro.baselines import optimal as baseline_optimal
from paper_repro.benchlib import bench_cli, best_time, loglog_slope, plot_loglog, write_results
from shapediam.recognition.bayes import random_grasping
from shapediam.recognition.graph import StableDiameterGraph
from shapediam.recognition.planning.exhaustive import exhaustive_length
from shapediam.recognition.planning.hypotheses import HypothesisSpace, coinciding_parts
from shapediam.geometry.polygon import Polygon
from shapediam.recognition.planning.opt_grasp import MAX_CLIQUE as OPT_GRASP_MAX_Q, opt_grasp
from shapediam.recognition.planning.optimal import PlanningTimeout
from shapediam.recognition.planning.optimal import plan as optimal_plan
from shapediam.recognition.planning.suboptimal import suboptimal
from shapediam.errors import TimeLimitError
from shapediam.recognition.verify import verify_plan

EPS = 0.02
BASE_CAP = 120.0  # seconds for the pre-issue-10 planner
BASE_QS = (48, 56, 64)  # clique sizes it is timed at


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


def _status_bytes(key: str) -> int:
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith(key + ":"):
                return int(line.split()[1]) * 1024
    raise RuntimeError(f"no {key} in /proc/self/status")


def forked(fn):
    """Run ``fn()`` in a forked child: ``(seconds, peak extra bytes, result)``.

    The child resets its peak resident size (``/proc/self/clear_refs``) and
    reports ``VmHWM`` afterwards less its resident size before ``fn``: what
    ``fn`` allocated at its peak, the interpreter and the part set excluded.
    A :class:`PlanningTimeout` in the child comes back as the result ``None``.
    """
    rfd, wfd = os.pipe()
    pid = os.fork()
    if pid == 0:  # pragma: no cover - the child
        os.close(rfd)
        try:
            with open("/proc/self/clear_refs", "w") as f:
                f.write("5")
            base = _status_bytes("VmRSS")
            t0 = time.perf_counter()
            try:
                out = fn()
            except PlanningTimeout:
                out = None
            dt = time.perf_counter() - t0
            payload = pickle.dumps((dt, _status_bytes("VmHWM") - base, out))
        except BaseException as exc:  # noqa: BLE001 - reported by the parent
            payload = pickle.dumps(("error", repr(exc), None))
        with os.fdopen(wfd, "wb") as w:
            w.write(payload)
        os._exit(0)
    os.close(wfd)
    with os.fdopen(rfd, "rb") as r:
        data = r.read()
    os.waitpid(pid, 0)
    dt, peak, out = pickle.loads(data)
    if dt == "error":
        raise RuntimeError(f"forked run failed: {peak}")
    return dt, max(0, peak), out


def _optimal_run(parts, eps, cap):
    solver = []
    p = optimal_plan(parts, eps, time_limit=cap, space=HypothesisSpace(parts, eps), _solver=solver)
    return p, solver[0].states


def baseline_row(parts, cap: float) -> dict:
    """The package and the pre-issue-10 planner, back to back in this process, on one instance."""
    t_new, p_new = best_time(lambda: optimal_plan(parts, EPS, space=HypothesisSpace(parts, EPS)), repeat=1)
    t0 = time.perf_counter()
    try:
        p_old = baseline_optimal.plan(parts, EPS, space=baseline_optimal.HypothesisSpace(parts, EPS), time_limit=cap)
    except TimeLimitError:
        p_old = None
    t_old = time.perf_counter() - t0
    out = {"t_optimal_inproc": t_new}
    if p_old is None:
        out.update({"t_baseline": f">{cap:g}", "ratio_baseline/opt_at_least": cap / t_new})
    else:
        out.update({"t_baseline": t_old, "ratio_baseline/opt": t_old / t_new,
                    "baseline_same_plan": p_old.to_json() == p_new.to_json()})
    return out


def regular_polygon(n: int, r: float = 1.0) -> Polygon:
    a = 2 * math.pi * np.arange(n) / n
    return Polygon(np.column_stack([r * np.cos(a), r * np.sin(a)]))


def many_vertex_rows(quick: bool, cap: float) -> list[dict]:
    """Regular n-gons alone, and a 1000-gon with a 999-gon and three random pentagons of the same width."""
    # random pentagons whose smallest stable diameter is 2, the gons' width: confusable with them
    smalls = [(p.name, p.polygon.scaled(2.0)) for p in coinciding_parts(3, seed=5)]
    cases = [(f"regular {n}-gon", [(f"g{n}", regular_polygon(n))]) for n in ((100, 200) if quick else
                                                                          (100, 200, 400, 700, 1000))]
    big = (200, 199) if quick else (1000, 999)
    cases.append((f"{big[0]}-gon + {big[1]}-gon + 3 pentagons",
                  [(f"g{big[0]}", regular_polygon(big[0])), (f"g{big[1]}", regular_polygon(big[1]))] + smalls))
    rows = []
    for label, parts in cases:
        sp = HypothesisSpace(parts, EPS)
        row = {"case": label, "vertices": sum(len(p.vertices) for _, p in parts),
               "hypotheses": sp.n, "cells": len(sp._cell_bounds), "predicted_MiB": sp.predicted_bytes() / 2**20}
        t, mem, res = forked(lambda: _optimal_run(parts, EPS, cap))
        row["t_optimal"] = t if res is not None else f">{cap:g}"
        row["mem_optimal_MiB"] = mem / 2**20
        if res is not None:
            p, states = res
            row["len_optimal"] = p.length
            row["states_kept"] = states
            row["blocks"] = int(sp._blocks().max()) + 1 if sp._dynamic else len(parts)
            row["sigma_equivalent_pairs"] = len(p.extras["sigma_equivalent"])
            row["optimal_verified"] = verify_plan(parts, p).correct
        rows.append(row)
        print(row, flush=True)
    return rows


def main(quick: bool = False, sizes=None):
    cap = 5.0 if quick else 60.0
    qs = list(range(4, 11)) if quick else list(range(4, 21)) + [24, 28, 32, 40, 48, 56, 64, 72, 80, 88, 96]
    if sizes is not None:
        qs = sorted(sizes)
    rows = []
    dp_alive = exh_alive = opt_alive = True
    for q in qs:
        try:
            parts, g = clique_set(q)
        except RuntimeError:  # no random set with exactly this clique: nothing to time
            continue
        sp = HypothesisSpace(parts, EPS)
        row = {"q": q, "parts": len(parts), "n": g.n}
        # optimal planner
        if not opt_alive:
            break
        # time (best of 3 in process for small q) and peak memory (a forked child)
        t_opt, mem, res = forked(lambda: _optimal_run(parts, EPS, cap))
        if res is None:
            row["t_optimal"] = f">{cap:g}"
            rows.append(row)
            break
        p, states = res
        if q <= 12:
            t_opt = min(t_opt, best_time(lambda: optimal_plan(parts, EPS, space=HypothesisSpace(parts, EPS)))[0])
        row["t_optimal"] = t_opt
        row["len_optimal"] = p.length
        rep = verify_plan(parts, p)
        row["optimal_verified"] = rep.correct
        row["mean_optimal"] = rep.mean_grasps
        row["states_kept"] = states
        row["mem_optimal_MiB"] = mem / 2**20
        opt_alive = t_opt < cap
        if q in BASE_QS and not quick:
            row.update(baseline_row(parts, BASE_CAP))
        # printed DP
        if dp_alive and q > OPT_GRASP_MAX_Q:
            dp_alive = False  # the printed DP refuses up front: its 2^q sub-clique table is out of reach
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
    # small searches measure the interpreter's own pages touched after the fork (a few MiB), not the search
    big = [r for r in rows if r.get("states_kept", 0) >= 500]
    mem_slope = loglog_slope([r["states_kept"] for r in big], [r["mem_optimal_MiB"] for r in big]) if len(big) >= 3 \
        else None
    gons = many_vertex_rows(quick, cap)
    summary = {
        "eps": EPS,
        "cap_seconds": cap,
        "largest_q_optimal": largest("t_optimal"),
        "largest_q_printed_dp": largest("t_printed_dp"),
        "largest_q_exhaustive": largest("t_exhaustive"),
        "t_optimal_q20": by_q.get(20, {}).get("t_optimal"),
        "t_optimal_q64": by_q.get(64, {}).get("t_optimal"),
        "t_optimal_q96": by_q.get(96, {}).get("t_optimal"),
        "baseline": "paper_repro/baselines/optimal.py (the planner at c2f1852, before issue 10)",
        "baseline_cap_seconds": BASE_CAP,
        **{f"ratio_baseline/opt_q{q}" + ("_at_least" if "ratio_baseline/opt_at_least" in by_q.get(q, {}) else ""):
           by_q.get(q, {}).get("ratio_baseline/opt", by_q.get(q, {}).get("ratio_baseline/opt_at_least"))
           for q in BASE_QS},
        "baseline_plans_identical": all(r["baseline_same_plan"] for r in rows if "baseline_same_plan" in r),
        "memory_loglog_slope_vs_states": mem_slope,
        "memory_rows_in_slope": len(big),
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
                                  "printed SUBOPTIMAL (3.5.1)": series("t_printed_suboptimal"),
                                  "optimal before issue 10": series("t_baseline")},
                "largest clique q", f"Planners on q-cliques, eps = {EPS} (cap {cap:g} s)")
    t20 = summary["t_optimal_q20"]
    r16 = summary["ratio_dp/opt_q16"]
    summary["target_q20_under_10s"] = None if t20 is None else bool(t20 < 10)
    summary["target_10x_at_q16"] = None if r16 is None else bool(r16 >= 10)
    r64 = by_q.get(64, {})
    r64 = r64.get("ratio_baseline/opt", r64.get("ratio_baseline/opt_at_least"))
    summary["target_5x_at_q64"] = None if r64 is None else bool(r64 >= 5)
    t96 = summary["t_optimal_q96"]
    summary["target_q96_within_60s"] = bool(isinstance(t96, float) and t96 < 60)
    notes = (f"Random parts with coinciding smallest stable diameters, eps = {EPS}; q = largest clique at "
             f"threshold 2 eps. Times in seconds (wall, one process, cap {cap:g} s; '>cap' = not finished). "
             "len_* are plan lengths (grasps, first included); *_verified = accepted by shapediam.recognition.verify. "
             "info_bound = ceil(log_b k), pair_bound = 1 + the hardest pair's separation depth (lower bounds). "
             "random_* = random grasping with a Bayesian estimator, Gaussian noise sigma = eps/3, stop at 99% posterior. "
             "*_printed_suboptimal = SUBOPTIMAL as printed (variant paper), its plan checked by the same verifier. "
             f"t_baseline = the optimal planner before issue 10 (paper_repro/baselines/optimal.py, cap {BASE_CAP:g} s), "
             "run right after the package's planner (t_optimal_inproc) in this process on the same instance; "
             "ratio_baseline/opt_at_least when it hit its cap; baseline_same_plan = the two plans' JSON are equal.")
    summary["many_vertex"] = gons
    summary["many_vertex_max_seconds"] = max((r["t_optimal"] for r in gons if isinstance(r["t_optimal"], float)),
                                             default=None)
    summary["many_vertex_max_MiB"] = max(r["mem_optimal_MiB"] for r in gons)
    summary["many_vertex_all_verified"] = all(r.get("optimal_verified") is True for r in gons)
    cols = ["case", "vertices", "hypotheses", "cells", "blocks", "predicted_MiB", "t_optimal", "mem_optimal_MiB",
            "len_optimal", "sigma_equivalent_pairs", "optimal_verified"]
    table = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    table += ["| " + " | ".join(f"{r[c]:.4g}" if isinstance(r.get(c), float) else str(r.get(c, "")) for c in cols)
              + " |" for r in gons]
    notes += ("\n\nmem_optimal_MiB = peak memory of the optimal planner (VmHWM of a forked child, reset before the "
              "search, less its resident size then); states_kept = hypothesis sets its search stores. Parts with many vertices "
              f"(eps = {EPS}; blocks = classes of equivalent hypotheses the pair analysis runs on):\n\n"
              + "\n".join(table))
    write_results("bench_optimal", rows, summary, notes)
    return summary


if __name__ == "__main__":
    sys.exit(bench_cli("bench_optimal", main, sizes_help="clique sizes q, e.g. 4,8,16"))
