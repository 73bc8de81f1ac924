"""Benchmark: SUBOPTIMAL and the exact verifier at large eps, against their pre-optimisation code.

Issue 10's rows "SUBOPTIMAL at large eps" and "verifying a plan for 30 parts".
Two workloads, each run by the package and by the baseline
(:mod:`paper_repro.baselines`: ``shapediam/recognition/planning/suboptimal.py``,
``shapediam/recognition/verify.py`` and ``shapediam/recognition/graph.py`` as they were before the
optimisation) in one process:

* ``sweep``: ``bench_graph.random_library(k, dense=True)`` (parts scaled so
  their smallest stable diameter is 1), k = 8 ... 32, at eps = 0.1: most
  stable diameters are confusable, so SUBOPTIMAL's cells, cuts and
  look-ahead searches do most of the work;
* ``issue9``: 30 random hexagons (``tests/test_budget.hard_parts``' recipe:
  ``hypotheses.random_polygon(rng, 6)``, seed 0) at eps = 0.3, planned with
  SUBOPTIMAL and verified as ``shapediam verify`` does (with the rotation
  and noise tolerance bisections).

For each: the planning time of both (wall and CPU), whether the two plans are identical
(their JSON, compared through :func:`plan_fingerprint`), the verification time of both (``tolerances=True``) and whether
the two reports are identical; ratios baseline / package and log-log slopes of
time against the number of stable orientations n. A baseline call past
``CAP`` seconds is stopped (its own time limit) and its ratio is then a lower
bound (``>=``); the package's plan is then verified by the baseline only if
that finished.

Plot: ``figures/bench_planners.png`` (times against n, log-log, slopes in the legend).

Run: ``.venv/bin/python -m paper_repro.bench_planners [--quick] [--sizes 8,16,24] [--out DIR]``.
"""

from __future__ import annotations

import hashlib
import json
import time

import numpy as np

from paper_repro.baselines import graph as base_graph
from paper_repro.baselines import suboptimal as base_suboptimal
from paper_repro.baselines import verify as base_verify
from paper_repro.bench_graph import random_library
from paper_repro.benchlib import bench_cli, loglog_slope, plot_loglog, write_results
from shapediam.errors import TimeLimitError
from shapediam.recognition.graph import PartLibrary
from shapediam.recognition.plan import GraspNode
from shapediam.recognition.planning.hypotheses import random_polygon
from shapediam.recognition.planning.suboptimal import suboptimal
from shapediam.recognition.verify import verify_plan

CAP = 120.0
"""Seconds after which a baseline call is stopped (its ratio is then a lower bound)."""
SWEEP_EPS = 0.1
ISSUE9_EPS = 0.3


def issue9_parts(count: int = 30, seed: int = 0):
    """Issue 9's 30 random hexagons (the recipe of ``tests/test_budget.hard_parts``)."""
    rng = np.random.default_rng(seed)
    return [(f"P{i}", random_polygon(rng, 6)) for i in range(count)]


def _timed(fn, *args, **kwargs):
    """``(wall seconds, this process's CPU seconds, result or None when stopped)``."""
    t0, c0 = time.perf_counter(), time.process_time()
    try:
        out = fn(*args, **kwargs)
    except TimeLimitError:
        out = None
    return time.perf_counter() - t0, time.process_time() - c0, out


def _same(a, b) -> bool:
    return json.dumps(a, sort_keys=True) == json.dumps(b, sort_keys=True)


def plan_fingerprint(plan) -> str:
    """SHA-256 of a plan's JSON as a Merkle tree: equal exactly when the JSON files are equal.

    SUBOPTIMAL builds each subtree of equal hypotheses once and shares it, so
    from 24 parts on the written JSON (every path spelled out) runs to
    gigabytes; each node here is hashed once, its children by their hashes.
    The rest of the file (eps, parts, extras, the length) is hashed as JSON.
    """
    memo: dict[int, tuple[str, int]] = {}

    def walk(node) -> tuple[str, int]:  # (hash, depth)
        got = memo.get(id(node))
        if got is None:
            if isinstance(node, GraspNode):
                kids = [(float(dv), walk(n)) for dv, n in node.branches]
                d = {"grasp": float(node.grasp), "branches": [[dv, h] for dv, (h, _) in kids]}
                dep = 1 + max((k for _, (_, k) in kids), default=0)
            else:
                d, dep = node.to_json(), 0
            got = memo[id(node)] = (hashlib.sha256(json.dumps(d, sort_keys=True).encode()).hexdigest(), dep)
        return got

    root_hash, length = walk(plan.root)
    head = {"eps": float(plan.eps), "planner": plan.planner, "parts": list(plan.parts), "root": root_hash,
            "length": length}
    for k, v in plan.extras.items():
        head.setdefault(k, v)
    return hashlib.sha256(json.dumps(head, sort_keys=True).encode()).hexdigest()


def measure(workload: str, parts, eps: float, cap: float) -> dict:
    lib, old_lib = PartLibrary(parts), base_graph.PartLibrary(parts)
    t_new, c_new, res = _timed(suboptimal, lib, eps)
    t_old, c_old, old = _timed(base_suboptimal.suboptimal, old_lib, eps, time_limit=cap)
    plan = res.plan
    tv_new, _, rep = _timed(verify_plan, lib, plan, tolerances=True)
    tv_old, _, old_rep = _timed(base_verify.verify_plan, old_lib, plan, tolerances=True, time_limit=cap)
    row = {"workload": workload, "parts": len(parts), "eps": eps, "n": lib.n,
           "suboptimal_s": t_new, "baseline_suboptimal_s": t_old if old is not None else None,
           "suboptimal_ratio": (t_old / t_new) if old is not None else None,
           "suboptimal_ratio_at_least": t_old / t_new,
           # CPU seconds of this process: on a shared machine less noisy than wall time
           "suboptimal_cpu_s": c_new, "baseline_suboptimal_cpu_s": c_old,
           "suboptimal_cpu_ratio_at_least": c_old / c_new,
           "plans_identical": plan_fingerprint(plan) == plan_fingerprint(old.plan) if old is not None else None,
           "plan_sha256": plan_fingerprint(plan),
           "grasps_placed": res.events["grasps"], "lookahead_searches": res.events["lookahead"],
           "verify_s": tv_new, "baseline_verify_s": tv_old if old_rep is not None else None,
           "verify_ratio": (tv_old / tv_new) if old_rep is not None else None,
           "verify_ratio_at_least": tv_old / tv_new,
           "reports_identical": _same(rep.to_json(), old_rep.to_json()) if old_rep is not None else None,
           "plan_correct": rep.correct, "max_grasps": rep.max_grasps, "paths": rep.n_paths}
    return row


def main(quick: bool = False, sizes=None, cap: float | None = None, issue9: bool = True) -> dict:
    ks = sorted(sizes) if sizes is not None else ([8, 12, 16] if quick else [8, 12, 16, 20, 24, 28, 32])
    cap = (20.0 if quick else CAP) if cap is None else cap
    rows = []
    # Warm-up: lazily imported numpy modules load on the first call, not inside the first timing.
    warm = random_library(4, seed=1, dense=True)
    verify_plan(warm, suboptimal(warm, SWEEP_EPS).plan, tolerances=True)
    base_verify.verify_plan(warm, base_suboptimal.suboptimal(warm, SWEEP_EPS).plan, tolerances=True)
    for k in ks:
        rows.append(measure("sweep", random_library(k, seed=7 * k + 1, dense=True), SWEEP_EPS, cap))
        print({a: (round(b, 3) if isinstance(b, float) else b) for a, b in rows[-1].items()}, flush=True)
    if issue9 and not quick:
        rows.append(measure("issue9", issue9_parts(), ISSUE9_EPS, cap))
        print({a: (round(b, 3) if isinstance(b, float) else b) for a, b in rows[-1].items()}, flush=True)
    sweep = [r for r in rows if r["workload"] == "sweep"]
    ns = [r["n"] for r in sweep]
    summary = {
        "suboptimal_slope_vs_n": loglog_slope(ns, [r["suboptimal_s"] for r in sweep]),
        "verify_slope_vs_n": loglog_slope(ns, [r["verify_s"] for r in sweep]),
        "all_plans_identical": all(r["plans_identical"] is not False for r in rows),
        "plans_compared": sum(r["plans_identical"] is not None for r in rows),
        "all_reports_identical": all(r["reports_identical"] is not False for r in rows),
        "reports_compared": sum(r["reports_identical"] is not None for r in rows),
        "cap_s": cap,
    }
    done = [r for r in sweep if r["baseline_suboptimal_s"] is not None]
    if len(done) >= 2:
        summary["baseline_suboptimal_slope_vs_n"] = loglog_slope([r["n"] for r in done],
                                                                 [r["baseline_suboptimal_s"] for r in done])
    done = [r for r in sweep if r["baseline_verify_s"] is not None]
    if len(done) >= 2:
        summary["baseline_verify_slope_vs_n"] = loglog_slope([r["n"] for r in done], [r["baseline_verify_s"] for r in done])
    for r in rows:
        tag = f"{r['workload']}_{r['parts']}"
        summary[f"{tag}_suboptimal_ratio_at_least"] = r["suboptimal_ratio_at_least"]
        summary[f"{tag}_suboptimal_cpu_ratio_at_least"] = r["suboptimal_cpu_ratio_at_least"]
        summary[f"{tag}_verify_ratio_at_least"] = r["verify_ratio_at_least"]
    series = {
        "SUBOPTIMAL (package)": (ns, [r["suboptimal_s"] for r in sweep]),
        "SUBOPTIMAL (baseline)": (ns, [r["baseline_suboptimal_s"] for r in sweep]),
        "verify, tolerances (package)": (ns, [r["verify_s"] for r in sweep]),
        "verify, tolerances (baseline)": (ns, [r["baseline_verify_s"] for r in sweep]),
    }
    plot_loglog("bench_planners", series, "stable orientations n",
                f"SUBOPTIMAL and the verifier at eps = {SWEEP_EPS} (dense random parts)")
    notes = (
        "Package vs the pre-optimisation code (paper_repro/baselines/), one process. sweep: "
        f"bench_graph.random_library(k, seed=7k+1, dense=True) at eps {SWEEP_EPS}; issue9: 30 random hexagons "
        f"(seed 0) at eps {ISSUE9_EPS}, SUBOPTIMAL then verify with tolerances (as `shapediam verify`). "
        f"Baseline calls stop at {cap:g} s (their time limit): `*_ratio` is then empty and `*_ratio_at_least` "
        "a lower bound. `*_cpu_*`: this process's CPU seconds (less noisy than wall time on the shared machine). "
        "`plans_identical` / `reports_identical`: the JSON of the package's and the baseline's "
        "plan (report) are equal (empty when the baseline was stopped); plans are compared through "
        "`plan_sha256`, the SHA-256 of the plan's JSON as a Merkle tree (from 24 parts the JSON with "
        "every shared subtree spelled out runs to gigabytes)."
    )
    write_results("bench_planners", rows, summary, notes)
    return {"rows": rows, "summary": summary}


if __name__ == "__main__":
    t0 = time.perf_counter()
    bench_cli("bench_planners", lambda quick, sizes: main(quick, sizes)["summary"], sizes_help="part counts, e.g. 8,16,24")
    print(f"total {time.perf_counter() - t0:.1f} s")
