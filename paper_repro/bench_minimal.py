"""Benchmark: minimal-polygon search on Lemma 4 instances (Rao & Goldberg, 2.1).

Hard MPFS instances: EQUALSET_PARTITION instances with numbers near ``2^n``
(:func:`shapediam.reductions.hard_equalset_instance`, a yes instance with a
planted half and a no instance certified by a mod-3 argument), reduced by
Lemma 4 to ``n`` segments ``(1, a_i)``. Each method of
:func:`shapediam.minimal.closing_signs` decides each instance once, under a
time cap; a method that would plainly exceed the cap (predicted from its
growth at the previous size, or needing more memory than the machine has) is
not started. Every answer is checked against the known one and every yes
certificate is mapped back to an equal-set partition.

``python -m paper_repro.bench_minimal [--quick]``
"""

from __future__ import annotations

import math
import sys
import time

from paper_repro.benchlib import best_time, loglog_slope, write_results
from shapediam.minimal import SolverTimeout, closing_signs
from shapediam.reductions import (equalset_certificate_from_mpfs, equalset_to_mpfs, hard_equalset_instance,
                                  is_equi_partition)
from shapediam.segments import arrange

METHODS = ("brute", "mitm", "milp")
CAP = 60.0


def _run(seg, method, cap):
    t0 = time.perf_counter()
    if cap <= 5.0:
        dt, res = best_time(closing_signs, seg, method, time_limit=cap, repeat=3)
    else:
        res = closing_signs(seg, method, time_limit=cap)
        dt = time.perf_counter() - t0
        if dt < 1.0:
            dt, res = best_time(closing_signs, seg, method, time_limit=cap, repeat=3)
    return dt, res


def main(quick: bool = False) -> dict:
    sizes = [10, 20] if quick else [10, 20, 30, 40, 60]
    cap = 5.0 if quick else CAP
    # warm up: the first MILP call pays cvxpy's import and HiGHS's start-up
    closing_signs(equalset_to_mpfs(hard_equalset_instance(6, True, seed=0)[0]), "milp")
    rows = []
    last: dict = {}  # (method, kind) -> (n, seconds) of the last decided size
    failed: dict = {}  # (method, kind) -> n where it first failed
    for n in sizes:
        for kind in ("yes", "no"):
            a, S = hard_equalset_instance(n, kind == "yes", seed=1000 + n)
            seg = equalset_to_mpfs(a)
            brute_time = None
            for method in METHODS:
                key = (method, kind)
                row = {"n": n, "instance": kind, "method": method, "seconds": None, "status": "", "correct": None,
                       "ratio_brute_over_method": None, "certified": None, "rejected_candidates": None}
                if key in failed:
                    row["status"] = f"not run (failed at n = {failed[key]})"
                    rows.append(row)
                    continue
                if key in last and method == "brute":  # the others run under the cap / memory guard
                    n0, t0 = last[key]
                    rate = 2.0  # brute force doubles per segment
                    predicted = t0 * rate ** (n - n0)
                    if predicted > 3 * cap:
                        row["status"] = f"not run (predicted {predicted:.3g} s from n = {n0})"
                        failed[key] = n
                        rows.append(row)
                        continue
                try:
                    dt, res = _run(seg, method, cap)
                except SolverTimeout as exc:
                    row["status"] = f"undecided: {exc}"
                    failed[key] = n
                    rows.append(row)
                    print(f"[bench_minimal] n={n} {kind} {method}: {row['status']}", flush=True)
                    continue
                ok = res.exists == (kind == "yes")
                if res.exists:
                    cert = equalset_certificate_from_mpfs(a, arrange(seg, res.solutions[0]))
                    ok = ok and is_equi_partition(a, cert)
                row.update(seconds=dt, status="decided", correct=bool(ok), certified=res.certified,
                           rejected_candidates=res.rejected)
                if method == "brute":
                    brute_time = dt
                if brute_time is not None and dt > 0:
                    row["ratio_brute_over_method"] = brute_time / dt
                last[key] = (n, max(dt, 1e-6))
                rows.append(row)
                print(f"[bench_minimal] n={n} {kind} {method}: {dt:.4g} s, correct={ok}", flush=True)
    summary = {"cap_seconds": cap, "sizes": sizes}
    for method in METHODS:
        decided = [r["n"] for r in rows if r["method"] == method and r["status"] == "decided" and r["correct"]]
        both = [n for n in set(decided) if decided.count(n) == 2]
        summary[f"largest_n_decided_{method}"] = max(both) if both else None
        pts = [(r["n"], r["seconds"]) for r in rows if r["method"] == method and r["status"] == "decided"
               and r["instance"] == "no" and r["seconds"] and r["seconds"] > 1e-4]
        if len(pts) >= 2:
            ns, ts = zip(*pts)
            summary[f"loglog_slope_{method}_no"] = loglog_slope(ns, ts)
            summary[f"growth_per_segment_{method}_no"] = math.exp(
                (math.log(ts[-1]) - math.log(ts[0])) / (ns[-1] - ns[0]))
    at40 = [r for r in rows if r["n"] == 40 and r["status"] == "decided" and r["correct"]]
    if at40:
        best = {}
        for r in at40:
            best.setdefault(r["method"], 0.0)
            best[r["method"]] = max(best[r["method"]], r["seconds"])
        m = min(best, key=best.get)
        summary["n40_best_method"] = m
        summary["n40_best_seconds_worst_of_yes_no"] = best[m]
        summary["n40_target_under_1s_met"] = best[m] < 1.0
    summary["all_answers_correct"] = all(r["correct"] for r in rows if r["status"] == "decided")
    notes = """Minimal-polygon search (MPFS) on Lemma 4 reductions of EQUALSET_PARTITION with numbers near 2^n.
Each method decides each instance once (runs under 1 s: best of 3). `ratio_brute_over_method` is brute force's
time over the method's on the same instance. A method is not started when its previous size's time, grown at
x2 per segment, predicts more than 3x the cap (brute force only), or when meet in the middle would need more
than 2^24 sums per half (memory); the MILP is run under the cap until it first fails. MILP "no" answers are the solver's (not certified);
yes answers are all checked exactly and mapped back to an equal-set partition."""
    write_results("bench_minimal", rows, summary, notes)
    return summary


if __name__ == "__main__":
    print(main(quick="--quick" in sys.argv[1:]))
