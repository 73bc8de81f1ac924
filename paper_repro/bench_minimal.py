"""Benchmark: minimal-polygon search on Lemma 4 instances (Rao & Goldberg, 2.1).

Hard MPFS instances: EQUALSET_PARTITION instances with numbers near ``2^n``
(:func:`shapediam.shape.reductions.hard_equalset_instance`, a yes instance with a
planted half and a no instance certified by a mod-3 argument), reduced by
Lemma 4 to ``n`` segments ``(1, a_i)``. Each method of
:func:`shapediam.shape.minimal.closing_signs` decides each instance once, under a
time cap; a method that would plainly exceed the cap (predicted from its
growth at the previous size, or needing more memory than the machine has) is
not started. Every answer is checked against the known one and every yes
certificate is mapped back to an equal-set partition.

The peers a user would write for EQUALSET_PARTITION itself (``n`` numbers,
is there a half of ``n/2`` of them summing to half the total?), run on the
same numbers in the same process: a bitset dynamic programme
(:func:`bitset_dp`: one Python big integer of reachable sums per
cardinality, ``O(n^2 sum / 64)`` word operations, run while its bitsets fit
in ``DP_MAX_BYTES``) and a plain Horowitz-Sahni meet in the middle
(:func:`horowitz_sahni`: sorted subset sums of each half per cardinality,
matched by ``searchsorted``). Besides the hard instances (numbers near
``2^n``) a second family has small integers (distinct, uniform in ``[1, 4n]``), where
the DP is the method to beat. Plot: ``figures/bench_minimal.png``.

``python -m paper_repro.bench_minimal [--quick] [--sizes 10,20,...] [--out DIR]``; the full run adds
the density-1 rows (n = 60, :func:`density_one`), and ``--density-one-only [--out DIR]`` reruns just
those and merges them into the existing results.
"""

from __future__ import annotations

import json
import math
import os
import sys
import time
from pathlib import Path

import numpy as np

from paper_repro.benchlib import (RESULTS, OneLineParser, bench_cli, best_time, loglog_slope, plot_loglog, set_output_dir,
                                  write_results)
from shapediam.shape.minimal import SolverTimeout, closing_signs
from shapediam.shape.reductions import (equalset_certificate_from_mpfs, equalset_to_mpfs, hard_equalset_instance,
                                  is_equi_partition)
from shapediam.shape.segments import arrange

METHODS = ("brute", "mitm", "milp")
PEERS = ("bitset_dp", "horowitz_sahni")
CAP = 60.0
DP_MAX_BYTES = 2**30  # all the cardinality bitsets together
HS_MAX_SUMS = 2**24  # subset sums per half (int64 arrays, 128 MiB each)
DENSITY_ONE_SIZES = (40, 60)  # numbers near 2^n: density n / log2(max) = n / (n + 1)
DENSITY_ONE_CAP = 1800.0  # seconds per instance for the density-1 rows
DENSITY_ONE_NOTE = """Family `density 1` (n = 40 and 60, the same near-2^n yes and no instances, density n/(n+1)): the
package's default `auto` (meet in the middle at n = 40; Schroeppel-Shamir at n = 60, where meet in the middle
would need 2^30 sums per half), and at n = 40 Schroeppel-Shamir itself and Horowitz-Sahni beside it; one run
each (best of 3 under 1 s) under an 1800 s limit (seconds: wall clock; the summary's cpu_seconds: the process's CPU time, the shared machine gives it
a fraction of a core); the peers' rows give the memory they would need instead of a time."""


def bitset_dp(a) -> bool:
    """EQUALSET_PARTITION by a bitset DP: is there a half of ``len(a) / 2`` numbers with half the sum?

    ``reach[c]`` has bit ``s`` set when some ``c`` of the numbers seen so far
    sum to ``s``; each number shifts every cardinality's bitset once.
    """
    a = [int(x) for x in a]
    n, total = len(a), sum(a)
    # no parity shortcut: the benchmark times the search itself
    h, target = n // 2, total // 2
    mask = (1 << (target + 1)) - 1  # sums above the target never come back down
    reach = [1] + [0] * h
    for x in a:
        for c in range(h, 0, -1):
            if reach[c - 1]:
                reach[c] |= (reach[c - 1] << x) & mask
    return n % 2 == 0 and total % 2 == 0 and bool((reach[h] >> target) & 1)


def _half_sums(xs):
    """Subset sums of ``xs`` and their cardinalities (``2^len(xs)`` each, int64)."""
    sums, cards = np.zeros(1, np.int64), np.zeros(1, np.int64)
    for x in xs:
        sums = np.concatenate([sums, sums + int(x)])
        cards = np.concatenate([cards, cards + 1])
    return sums, cards


def horowitz_sahni(a) -> bool:
    """EQUALSET_PARTITION by Horowitz and Sahni's meet in the middle (1974).

    Subset sums of each half, grouped by cardinality and sorted; a half of
    ``c`` numbers from the left needs ``n/2 - c`` from the right summing to
    the rest, looked up by binary search.
    """
    a = [int(x) for x in a]
    n, total = len(a), sum(a)
    h, target = n // 2, total // 2
    found = False
    sl, cl = _half_sums(a[: n // 2])
    sr, cr = _half_sums(a[n // 2:])
    for c in range(0, h + 1):
        left, right = sl[cl == c], np.sort(sr[cr == h - c])
        if len(left) == 0 or len(right) == 0:
            continue
        need = target - left
        k = np.searchsorted(right, need)
        if np.any(right[np.minimum(k, len(right) - 1)] == need):
            found = True
            break
    return found and n % 2 == 0 and total % 2 == 0


def hs_bytes(n: int) -> int:
    """Memory of :func:`horowitz_sahni`'s tables: int64 sums and cardinalities of both halves (bytes)."""
    return 2 * 8 * (2 ** (n // 2) + 2 ** (n - n // 2))


def peer_fits(method: str, a) -> str | None:
    """Why ``method`` is not run on ``a`` (memory, int64 range), or None."""
    n, total = len(a), sum(int(x) for x in a)
    if method == "bitset_dp" and (n // 2 + 1) * (total // 2 + 1) / 8 > DP_MAX_BYTES:
        return f"not run (bitsets need {(n // 2 + 1) * (total // 2 + 1) / 8 / 2**30:.3g} GiB)"
    if method == "horowitz_sahni":
        if 2 ** (n - n // 2) > HS_MAX_SUMS:
            return f"not run (2^{n - n // 2} sums per half: tables of {hs_bytes(n) / 2**30:.3g} GiB)"
        if total >= 2**62:
            return "not run (sums beyond int64)"
    return None


def small_instance(n: int, seed: int):
    """``n`` distinct numbers drawn uniformly from ``[1, 4n]`` with an even total.

    Lemma 4 needs distinct numbers; the answer is whatever the DP says.
    """
    rng = np.random.default_rng(seed)
    while True:  # an even total, or the answer is no by parity alone
        a = [int(x) + 1 for x in rng.choice(4 * n, n, replace=False)]
        if sum(a) % 2 == 0:
            return a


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


def _peer_rows(family, n, kind, a, truth, cap, rows, failed):
    """Time the two peers on ``a``; ``truth`` is the known answer (None: the DP's)."""
    for method in PEERS:
        key = (family, method, kind)
        row = {"family": family, "n": n, "instance": kind, "method": method, "seconds": None, "status": "",
               "correct": None, "ratio_brute_over_method": None, "certified": None, "rejected_candidates": None}
        why = peer_fits(method, a) or (f"not run (failed at n = {failed[key]})" if key in failed else None)
        if why:
            row["status"] = why
            rows.append(row)
            continue
        fn = bitset_dp if method == "bitset_dp" else horowitz_sahni
        t0 = time.perf_counter()
        ans = fn(a)
        dt = time.perf_counter() - t0
        if dt < 1.0:
            dt, ans = best_time(fn, a, repeat=3)
        if truth is None:
            truth = ans
        row.update(seconds=dt, status="decided", correct=bool(ans == truth), certified=True)
        if dt > cap:
            failed[key] = n
        rows.append(row)
        print(f"[bench_minimal] {family} n={n} {kind} {method}: {dt:.4g} s, correct={row['correct']}", flush=True)
    return truth


def small_integers(sizes, cap, rows) -> None:
    """The second family: small integers, where a DP over the sums is cheap."""
    failed: dict = {}
    for n in sizes:
        a = small_instance(n, seed=3000 + n)
        truth = _peer_rows("small", n, "(answer: the DP's)", a, None, cap, rows, failed)
        kind = "yes" if truth else "no"
        for r in rows[-len(PEERS):]:
            r["instance"] = kind
        seg = equalset_to_mpfs(a)
        # "auto" is what a user gets by default (it picks the DP here); "mitm" is the method it replaced.
        for method in ("auto", "mitm"):
            row = {"family": "small", "n": n, "instance": kind, "method": method, "seconds": None, "status": "",
                   "correct": None, "ratio_brute_over_method": None, "certified": None, "rejected_candidates": None}
            if (method,) in failed:
                row["status"] = f"not run (failed at n = {failed[(method,)]})"
                rows.append(row)
                continue
            try:
                dt, res = _run(seg, method, cap)
            except SolverTimeout as exc:
                row["status"] = f"undecided: {exc}"
                failed[(method,)] = n
                rows.append(row)
                continue
            ok = res.exists == truth
            if res.exists:
                ok = ok and is_equi_partition(a, equalset_certificate_from_mpfs(a, arrange(seg, res.solutions[0])))
            row.update(seconds=dt, status="decided", correct=bool(ok), certified=res.certified,
                       rejected_candidates=res.rejected, ran=res.method)
            rows.append(row)
            print(f"[bench_minimal] small n={n} {kind} {method} (package, ran {res.method}): {dt:.4g} s, "
                  f"correct={ok}", flush=True)


def _density_one_row(n, kind, a, seg, method, cap):
    row = {"family": "density 1", "n": n, "instance": kind, "method": method, "seconds": None, "status": "",
           "correct": None, "ratio_brute_over_method": None, "certified": None, "rejected_candidates": None}
    t0, c0 = time.perf_counter(), time.process_time()
    try:
        res = closing_signs(seg, method, time_limit=cap)
    except SolverTimeout as exc:
        row["status"] = f"undecided: {exc}"
        return row
    # CPU seconds beside the wall clock: on the shared machine the process gets a fraction of a core
    dt, cpu = time.perf_counter() - t0, time.process_time() - c0
    if dt < 1.0:
        dt, res = best_time(closing_signs, seg, method, time_limit=cap, repeat=3)
        cpu = dt
    ok = res.exists == (kind == "yes")
    if res.exists:
        ok = ok and is_equi_partition(a, equalset_certificate_from_mpfs(a, arrange(seg, res.solutions[0])))
    row.update(method=f"{method}: {res.method}" if method == "auto" else method, seconds=dt, status="decided",
               correct=bool(ok), certified=res.certified, rejected_candidates=res.rejected, ran=res.method,
               cpu_seconds=cpu)
    print(f"[bench_minimal] density 1 n={n} {kind} {method} (ran {res.method}): {dt:.4g} s, correct={ok}", flush=True)
    return row


def density_one(sizes=DENSITY_ONE_SIZES, cap: float = DENSITY_ONE_CAP) -> tuple[list, dict]:
    """Rows and summary entries at density about 1: ``n`` numbers near ``2^n`` (``n / log2 max = n / (n + 1)``).

    The yes and no instances of the main family. The package's default
    (``"auto"``: meet in the middle while its tables fit, Schroeppel-Shamir
    beyond) and Schroeppel-Shamir itself decide them under ``cap`` seconds
    each; Horowitz-Sahni runs beside them where its tables fit (n = 40) and
    its row gives their predicted size where they do not (n = 60).
    """
    rows, summary = [], {}
    for n in sizes:
        worst: dict = {}
        for kind in ("yes", "no"):
            a, _ = hard_equalset_instance(n, kind == "yes", seed=1000 + n)
            seg = equalset_to_mpfs(a)
            ours = ("auto", "schroeppel-shamir") if 2 ** (n - n // 2) <= HS_MAX_SUMS else ("auto",)
            for method in ours:
                row = _density_one_row(n, kind, a, seg, method, cap)
                rows.append(row)
                if row["status"] == "decided":
                    worst[method] = max(worst.get(method, 0.0), row["seconds"])
                    summary[f"density1_n{n}_{kind}_{method}_seconds"] = row["seconds"]
                    summary[f"density1_n{n}_{kind}_{method}_cpu_seconds"] = row["cpu_seconds"]
            before = len(rows)
            _peer_rows("density 1", n, kind, a, kind == "yes", cap, rows, {})
            for r in rows[before:]:
                if r["seconds"] is not None:
                    worst[r["method"]] = max(worst.get(r["method"], 0.0), r["seconds"])
        decided = [r for r in rows if r["n"] == n and r["status"] == "decided" and r["method"].startswith("auto")]
        summary[f"density1_n{n}_decided_yes_and_no"] = len(decided) == 2 and all(r["correct"] for r in decided)
        summary[f"density1_n{n}_method"] = decided[0]["ran"] if decided else None
        summary[f"density1_n{n}_seconds_worst_of_yes_no"] = worst.get("auto") if len(decided) == 2 else None
        summary[f"density1_n{n}_horowitz_sahni_predicted_GiB"] = hs_bytes(n) / 2**30
        if "horowitz_sahni" in worst:
            for method in ours:
                if method in worst:
                    summary[f"density1_n{n}_{method}_over_horowitz_sahni"] = worst[method] / worst["horowitz_sahni"]
    summary["density1_cap_seconds"] = cap
    return rows, summary


def merge_density_one() -> dict:
    """Run only :func:`density_one` and merge it into the existing ``bench_minimal`` results.

    Every other row and summary entry is kept as it was (the full benchmark
    takes longer than this machine's session allows); the plot is left alone.
    """
    src = Path(os.environ.get("SHAPEDIAM_RESULTS_DIR") or RESULTS) / "bench_minimal.json"
    if not src.exists():
        src = RESULTS / "bench_minimal.json"
    old = json.loads(src.read_text(encoding="utf-8"))
    rows = [r for r in old["rows"] if r.get("family") != "density 1"]
    summary = {k: v for k, v in old["summary"].items() if not k.startswith("density1_")}
    new_rows, new_summary = density_one()
    rows += new_rows
    summary.update(new_summary)
    summary["all_answers_correct"] = all(r["correct"] for r in rows if r["status"] == "decided")
    notes = src.with_suffix(".md").read_text(encoding="utf-8").split("\n\n| ")[0].split("\n", 2)[2].strip() \
        if src.with_suffix(".md").exists() else ""
    write_results("bench_minimal", rows, summary, notes if DENSITY_ONE_NOTE in notes else notes + "\n" + DENSITY_ONE_NOTE)
    return summary


TARGETS_NOTE = """Issue 10's targets (summary `target_*`): small integers, the default `auto` within 2x of the bitset
DP's time plus process start-up (`python_startup_seconds`: best of 3 runs of `python -c pass`, the least a
separate DP script pays), and without the start-up from the size given; numbers near 2^40, `auto` within 1.2x of
Horowitz-Sahni (worst of yes/no, density-1 rows); n = 60 decided at density about 1."""


def python_startup(repeat: int = 3) -> float:
    """Best wall time of ``python -c pass`` with this interpreter (seconds)."""
    import subprocess

    best = math.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-c", "pass"], check=True)
        best = min(best, time.perf_counter() - t0)
    return best


def issue10_targets(rows, summary, t) -> dict:
    """Issue 10's rows for ``minimal``: the summary entries, from the rows (``t``: worst of yes/no seconds)."""
    out = {"python_startup_seconds": python_startup()}
    ns = sorted({r["n"] for r in rows if r["family"] == "small"})
    pairs = [(n, t("small", "auto", n), t("small", "bitset_dp", n)) for n in ns]
    pairs = [(n, a, d) for n, a, d in pairs if a and d]
    if pairs:
        out["small_auto_over_bitset_dp_max"] = max(a / d for _, a, d in pairs)
        out["small_auto_minus_bitset_dp_max_seconds"] = max(a - d for _, a, d in pairs)
        out["target_small_within_2x_of_dp_plus_startup_met"] = all(
            a <= 2 * d + out["python_startup_seconds"] for _, a, d in pairs)
        within = [n for n, a, d in pairs if all(a2 <= 2 * d2 for n2, a2, d2 in pairs if n2 >= n)]
        out["small_auto_within_2x_of_dp_without_startup_from_n"] = min(within) if within else None
    r40 = summary.get("density1_n40_auto_over_horowitz_sahni")
    out["target_n40_within_1.2x_of_horowitz_sahni_met"] = None if r40 is None else r40 <= 1.2
    out["target_n60_density_one_decided_met"] = summary.get("density1_n60_decided_yes_and_no")
    return out


def main(quick: bool = False, sizes=None) -> dict:
    if sizes is None:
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
                row = {"family": "near 2^n", "n": n, "instance": kind, "method": method, "seconds": None,
                       "status": "", "correct": None,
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
            _peer_rows("near 2^n", n, kind, a, kind == "yes", cap, rows, failed)
    hard = [r for r in rows if r["family"] == "near 2^n"]
    small_integers([10, 20, 30] if quick else [10, 20, 30, 40, 44], cap, rows)
    summary = {"cap_seconds": cap, "sizes": sizes}
    small = [r for r in rows if r["family"] == "small"]
    for method in METHODS + PEERS:
        decided = [r["n"] for r in hard if r["method"] == method and r["status"] == "decided" and r["correct"]]
        both = [n for n in set(decided) if decided.count(n) == 2]
        summary[f"largest_n_decided_{method}"] = max(both) if both else None
        pts = [(r["n"], r["seconds"]) for r in hard if r["method"] == method and r["status"] == "decided"
               and r["instance"] == "no" and r["seconds"] and r["seconds"] > 1e-4]
        if len(pts) >= 2:
            ns, ts = zip(*pts)
            summary[f"loglog_slope_{method}_no"] = loglog_slope(ns, ts)
            summary[f"growth_per_segment_{method}_no"] = math.exp(
                (math.log(ts[-1]) - math.log(ts[0])) / (ns[-1] - ns[0]))
    at40 = [r for r in hard if r["n"] == 40 and r["status"] == "decided" and r["correct"] and r["method"] in METHODS]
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

    def t(family, method, n):
        ts = [r["seconds"] for r in rows if r["family"] == family and r["method"] == method and r["n"] == n
              and r["status"] == "decided"]
        return max(ts) if len(ts) == sum(1 for r in rows if r["family"] == family and r["method"] == method
                                          and r["n"] == n) and ts else None

    for family, label in (("near 2^n", "hard"), ("small", "small")):
        ns = sorted({r["n"] for r in rows if r["family"] == family})
        ratios = {}
        for n in ns:
            for ours in ("mitm", "auto"):
                for peer in PEERS:
                    tp, tm = t(family, peer, n), t(family, ours, n)
                    if tp and tm:
                        ratios[f"{label}_{ours}_over_{peer}_n{n}"] = tm / tp
        summary.update(ratios)
    series = {}
    for family, label in (("near 2^n", "numbers near 2^n"), ("small", "small integers")):
        for method in ("brute", "mitm", "milp", "auto") + PEERS:
            ns = sorted({r["n"] for r in rows if r["family"] == family and r["method"] == method})
            pts = [(n, t(family, method, n)) for n in ns]
            pts = [(n, v) for n, v in pts if v]
            if pts:
                name = {"mitm": "shapediam mitm", "brute": "shapediam brute", "milp": "shapediam MILP", "auto": "shapediam auto",
                        "bitset_dp": "bitset DP", "horowitz_sahni": "Horowitz-Sahni"}[method]
                series[f"{name}, {label}"] = tuple(zip(*pts))
    plot_loglog("bench_minimal", series, "numbers n", "EQUALSET_PARTITION: worst of yes/no")
    notes = """Minimal-polygon search (MPFS) on Lemma 4 reductions of EQUALSET_PARTITION with numbers near 2^n.
Each method decides each instance once (runs under 1 s: best of 3). `ratio_brute_over_method` is brute force's
time over the method's on the same instance. A method is not started when its previous size's time, grown at
x2 per segment, predicts more than 3x the cap (brute force only), or when meet in the middle would need more
than 2^24 sums per half (memory); the MILP is run under the cap until it first fails. MILP "no" answers are the solver's (not certified);
yes answers are all checked exactly and mapped back to an equal-set partition.
Peers on the same numbers: `bitset_dp` (bitset DP over sums, one big integer per cardinality; not run when
its bitsets need more than 1 GiB) and `horowitz_sahni` (plain meet in the middle, sorted half sums per
cardinality and binary search; not run beyond 2^24 sums per half). Family `small`: n distinct numbers uniform in
[1, 4n]; the DP's answer is the reference, which the other two must match."""
    if not quick:
        d_rows, d_summary = density_one()
        rows += d_rows
        summary.update(d_summary)
        summary["all_answers_correct"] = all(r["correct"] for r in rows if r["status"] == "decided")
    summary.update(issue10_targets(rows, summary, t))
    write_results("bench_minimal", rows, summary, notes + "\n" + DENSITY_ONE_NOTE + "\n" + TARGETS_NOTE)
    return summary


def cli(argv=None) -> int:
    """The benchmark's command line; ``--density-one-only`` reruns just the density-1 rows and merges them."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if "--density-one-only" in argv:
        ap = OneLineParser(prog="python -m paper_repro.bench_minimal --density-one-only")
        ap.add_argument("--density-one-only", action="store_true")
        ap.add_argument("--out", default=None, help="write results/ under DIR instead")
        set_output_dir(ap.parse_args(argv).out)
        print(merge_density_one())
        return 0
    return bench_cli("bench_minimal", main, argv, sizes_help="instance sizes n (even), e.g. 10,20,30")


if __name__ == "__main__":
    sys.exit(cli())
