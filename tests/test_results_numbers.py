"""The committed benchmark and experiment results back what the claims table says.

Benchmarks time things and cannot run in the test suite; their results files
(``paper_repro/results/``, written by ``make bench``) can be read. Each test
here checks, for one row of the table (RG-bench-exact (with issue 10's peers), RG-bench-minimal,
RG-neg-exp, RG-bench-graph, RG-Thm6, RG-bench-opt, RG-4-logq, CP-Thm2-time,
CP-Thm2-size, CP-NP, CP-7-vc, CP-bench), that the file's summary is what its
own rows give (recomputed here) and that the claims that are not timings hold
in it: every answer correct, every plan verified, the ratios to the optimum.
Timings are only checked against the regime the row states.
"""

import json
import math
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "paper_repro" / "results"


def _load(name):
    path = RESULTS / f"{name}.json"
    if not path.exists():
        pytest.fail(f"{path} missing: run make bench")
    return json.loads(path.read_text(encoding="utf-8"))


def _slope(x, y):
    return float(np.polyfit(np.log(np.asarray(x, float)), np.log(np.asarray(y, float)), 1)[0])


def test_bench_diameter_exact_is_accurate_and_near_linear():
    d = _load("bench_diameter")
    rows, s = d["rows"], d["summary"]
    assert [r["n"] for r in rows] == [10**k for k in range(2, 7)]
    assert max(r["samples_vs_exact_max_rel"] for r in rows) <= 4 * np.finfo(float).eps
    # Sampling overestimates the minimum width and misses stable orientations; exact pieces do not.
    assert all(r["min_width_rel_err"] >= 0 for r in rows)
    assert all(r["sampled local minima"] <= r["m (exact minima)"] for r in rows)
    big = [r for r in rows if r["n"] >= 10**5]
    assert s["exact_loglog_slope_n>=1e5"] == pytest.approx(_slope([r["n"] for r in big], [r["t_exact_s"] for r in big]))
    assert 0.8 <= s["exact_loglog_slope_n>=1e5"] <= 1.3  # O(n) after the hull


def test_bench_diameter_issue10_peers():
    # RG-bench-exact, issue 10: Polygon + diameter_function against the numpy calipers loop, Polygon against qhull
    d = _load("bench_diameter")
    rows, s = d["rows"], d["summary"]
    mid = [r for r in rows if r["n"] >= 10**3]
    big = [r for r in rows if r["n"] >= 10**5]
    assert s["max_polygon+diameter_function_over_numpy_n>=1e3"] == max(r["polygon+diameter_function/numpy"] for r in mid)
    assert s["max_polygon_shuffled_over_qhull_n>=1e5"] == max(r["polygon_shuffled/qhull"] for r in big)
    assert s["max_polygon_disk_over_qhull_n>=1e5"] == max(r["polygon_disk/qhull"] for r in big)
    assert all(r["polygon+diameter_function/numpy"] == pytest.approx(r["t_polygon+diameter_function_s"]
                                                                     / r["t_numpy_calipers_s"]) for r in rows)
    assert s["target_within_2x_of_numpy_met"] and s["max_polygon+diameter_function_over_numpy_n>=1e3"] <= 2
    assert s["target_hull_within_1.5x_of_qhull_met"]
    assert max(s["max_polygon_shuffled_over_qhull_n>=1e5"], s["max_polygon_disk_over_qhull_n>=1e5"]) <= 1.5
    # The peers compute the same minimum width (to rounding); points in a disk keep a few hundred hull vertices.
    eps = np.finfo(float).eps
    assert all(r["numpy_min_width_rel_err"] <= 4 * eps and r["shapely_min_width_rel_err"] <= 4 * eps for r in rows)
    assert all(r["numpy_max_width_rel_err"] <= 4 * eps and r["shapely_points_min_width_rel_err"] <= 4 * eps for r in rows)
    assert all(10 <= r["disk_hull_vertices"] < 1000 for r in rows)


def test_bench_minimal_answers_are_correct_and_mitm_decides_n_40():
    d = _load("bench_minimal")
    rows, s = d["rows"], d["summary"]
    decided = [r for r in rows if r["status"] == "decided"]
    assert decided and all(r["correct"] for r in decided) and s["all_answers_correct"]
    assert all(r["certified"] for r in decided if r["instance"] == "yes")
    hard = [r for r in decided if r["family"] == "near 2^n"]
    for method, largest in (("brute", 30), ("mitm", 40), ("milp", 20), ("horowitz_sahni", 40), ("bitset_dp", 20)):
        assert max(r["n"] for r in hard if r["method"] == method) == s[f"largest_n_decided_{method}"] == largest
    assert s["n40_target_under_1s_met"]


def test_bench_minimal_issue10_targets():
    # RG-bench-minimal, issue 10: the default method against the bitset DP and Horowitz-Sahni
    d = _load("bench_minimal")
    rows, s = d["rows"], d["summary"]

    def worst(family, method, n):
        return max(r["seconds"] for r in rows if r["family"] == family and r["method"] == method and r["n"] == n)

    small = sorted({r["n"] for r in rows if r["family"] == "small"})
    assert small == [10, 20, 30, 40, 44]
    # Small integers: auto runs the DP, finds the DP's answer, and certifies it.
    auto = [r for r in rows if r["family"] == "small" and r["method"] == "auto"]
    assert all(r["ran"] == "dp" and r["correct"] and r["certified"] for r in auto)
    ratios = {n: worst("small", "auto", n) / worst("small", "bitset_dp", n) for n in small}
    assert s["small_auto_over_bitset_dp_max"] == pytest.approx(max(ratios.values()))
    assert all(s[f"small_auto_over_bitset_dp_n{n}"] == pytest.approx(v) for n, v in ratios.items())
    start = s["python_startup_seconds"]
    assert s["target_small_within_2x_of_dp_plus_startup_met"] == all(
        worst("small", "auto", n) <= 2 * worst("small", "bitset_dp", n) + start for n in small)
    assert s["target_small_within_2x_of_dp_plus_startup_met"]
    assert s["small_auto_within_2x_of_dp_without_startup_from_n"] == min(
        n for n in small if all(ratios[m] <= 2 for m in small if m >= n))
    # Numbers near 2^40 (density one): auto against Horowitz-Sahni, worst of yes and no; n = 60 decided.
    auto40 = max(r["seconds"] for r in rows if r["family"] == "density 1" and r["n"] == 40
                 and r["method"].startswith("auto"))
    assert s["density1_n40_auto_over_horowitz_sahni"] == pytest.approx(auto40 / worst("density 1", "horowitz_sahni", 40))
    assert s["target_n40_within_1.2x_of_horowitz_sahni_met"] and s["density1_n40_auto_over_horowitz_sahni"] <= 1.2
    assert s["target_n60_density_one_decided_met"] and s["density1_n60_method"] == "schroeppel-shamir"


def test_negative_experiment_counts():
    path = ROOT / "figures" / "rg_negative_results_experiment.json"
    rows = json.loads(path.read_text(encoding="utf-8"))
    assert all(r["count_within_bound"] for r in rows)
    rnd = [r for r in rows if r["family"].startswith("random n=")]
    # Random polygons: no parallel edges, the part and its point reflection are the minimal polygons.
    assert rnd and all(r["with_parallel_edges"] == 0 and r["minimal_exists"] == 1 and r["max_count"] == 2
                       and r["twin"] == 0 for r in rnd)
    assert max(r["max_count"] for r in rows) == 6
    assert all(r["samples"] == 200 for r in rows)


def test_bench_graph_rows_and_slopes():
    d = _load("bench_graph")
    rows, s = d["rows"], d["summary"]
    for regime in ("sparse", "dense"):
        rs = [r for r in rows if r["regime"] == regime]
        assert s[f"{regime}_graph_slope_vs_n"] == pytest.approx(_slope([r["n"] for r in rs], [r["graph_s"] for r in rs]))
        # Theorem 6's O(N + n^3) is an upper bound: the construction follows the edges, well below n^3.
        assert s[f"{regime}_graph_slope_vs_n"] < 3
        assert s[f"{regime}_package_all_verified"] and s[f"{regime}_paper_within_qprime"]
    assert (s["sparse_paper_verified"], s["dense_paper_verified"]) == ("2/5", "0/3")


def test_scaling_thm6_more_sizes():
    d = _load("scaling_thm6")
    rows, s = d["rows"], d["summary"]
    for regime, at_least in (("sparse", 10), ("dense", 8)):
        rs = [r for r in rows if r["regime"] == regime]
        assert len(rs) == s[f"{regime}_sizes"] >= at_least
        assert s[f"{regime}_slope_time_vs_n"] == pytest.approx(_slope([r["n"] for r in rs], [r["graph_s"] for r in rs]))
        assert s[f"{regime}_slope_time_vs_n"] < 3


def test_bench_optimal_plans():
    d = _load("bench_optimal")
    rows, s = d["rows"], d["summary"]
    assert s["all_optimal_plans_verified"] and all(r["optimal_verified"] for r in rows if "len_optimal" in r)
    assert all("len_optimal" in r for r in rows) and rows[-1]["q"] == 96 and rows[-1]["t_optimal"] < 60
    both = [r for r in rows if isinstance(r.get("len_exhaustive"), int)]
    assert both and all(r["len_optimal"] == r["len_exhaustive"] for r in both) and s["optimal_equals_exhaustive"]
    assert (s["largest_q_optimal"], s["largest_q_printed_dp"], s["largest_q_exhaustive"]) == (96, 16, 20)
    # RG-bench-opt: against the planner before issue 10, same process, same instances, identical plans
    base = [r for r in rows if "t_baseline" in r]
    assert [r["q"] for r in base] == [48, 56, 64] and s["baseline_plans_identical"]
    assert all(r["baseline_same_plan"] for r in base if "baseline_same_plan" in r)
    r64 = base[-1].get("ratio_baseline/opt", base[-1].get("ratio_baseline/opt_at_least"))
    assert r64 >= 5 and s["target_5x_at_q64"] and s["target_q96_within_60s"]
    run = [r for r in rows if isinstance(r.get("printed_dp_verified"), bool)]
    assert (len(run), sum(not r["printed_dp_verified"] for r in run)) == (13, 8)
    assert s["target_q20_under_10s"] and s["target_10x_at_q16"]


def test_bench_optimal_memory_and_many_vertices():
    # RG-bench-opt: memory against the states the search keeps, and parts with many vertices
    d = _load("bench_optimal")
    rows, s = d["rows"], d["summary"]
    big = [r for r in rows if r.get("states_kept", 0) >= 500]
    assert len(big) == s["memory_rows_in_slope"] == 8
    assert s["memory_loglog_slope_vs_states"] == pytest.approx(
        _slope([r["states_kept"] for r in big], [r["mem_optimal_MiB"] for r in big]))
    assert s["memory_loglog_slope_vs_states"] < 1.0
    gons = s["many_vertex"]
    assert [g["vertices"] for g in gons[:5]] == [100, 200, 400, 700, 1000] and gons[5]["hypotheses"] > 1500
    assert s["many_vertex_all_verified"] and all(g["optimal_verified"] for g in gons)
    assert all(g["blocks"] == 1 for g in gons[:5])  # a regular n-gon's orientations are one block
    assert s["many_vertex_max_MiB"] == max(g["mem_optimal_MiB"] for g in gons) < 1024
    assert gons[5]["len_optimal"] == 2 and gons[5]["predicted_MiB"] < 1024


def test_sec4_fits_and_verified_plans():
    d = _load("exp_sec4")
    s = d["summary"]
    assert s["libraries"] == s["suboptimal_verified"] == s["optimal_verified"] == 64 and s["sub_len_le_q"]
    fit = s["fit_sub_mean"]
    assert fit["points"] == 64
    # Over this range neither log q' nor q' fits clearly better (R^2 0.71 against 0.69): the row says "partly".
    assert abs(fit["log2q"]["r2"] - fit["q"]["r2"]) < 0.1
    assert round(fit["log2q"]["slope"], 2) == 0.61 and round(fit["q"]["slope"], 3) == 0.080


def test_bench_probing_counts_and_targets():
    d = _load("bench_probing")
    rows, s = d["rows"], d["summary"]
    with_opt = [r for r in rows if r["ref"] == "opt"]
    assert len(with_opt) == s["instances_with_optimum"] == 87  # the MILP runs under a time limit: 87 of 96 finished
    assert max(r["bg_ratio"] for r in with_opt) == s["max_bg_over_opt"] == 1.25
    assert max(r["greedy_ratio"] for r in with_opt) == s["max_greedy_over_opt"] == pytest.approx(4 / 3)
    assert s["bg_within_2x_of_opt_everywhere"] and s["greedy_within_2x_of_opt_everywhere"]
    assert s["largest_n"] == 10000 and s["largest_under_10s"]
    assert max(r["q_bg"] for r in rows) <= 1.1 * (1 + 1e-9) and s["max_quality_ratio_bg"] <= 1.1
    big = [r for r in rows if r["n"] >= 64]
    assert s["slope_bg_total"] == pytest.approx(_slope([r["n"] for r in big], [r["t_setup"] + r["t_bg"] for r in big]))
    # NP-hardness is not measurable; the exact MILP does not finish on every instance it is given.
    assert s["milp_attempts_unfinished"] > 0 and s["largest_n_with_optimum"] == 512
    # The unpaired BG needs more rounds and time than the paired one (CP-7-vc).
    ratios = [r["t_bg_unpaired"] / r["t_bg"] for r in rows]
    assert float(np.median(ratios)) > 1


def test_bench_probing_scaling_issue10():
    # CP-bench, issue 10: selection at 1e4 ... 1e6 edges against the pre-issue-10 code (paper_repro/baselines)
    d = _load("bench_probing_scaling")
    rows, s = d["rows"], d["summary"]
    assert [r["n_asked"] for r in rows] == [10**4, 10**5, 10**6] and [r["n"] for r in rows] == s["scaling_sizes"]
    before = [r for r in rows if r["t_total_before"] is not None]
    assert [r["n_asked"] for r in before] == [10**4, 10**5]
    # The same probes and the same Gamma as the code it replaced, on every size both ran.
    assert all(r["same_selection"] for r in before) and s["scaling_same_selection_as_before"]
    for r in rows:
        steps = r["t_placement"] + r["t_gamma"] + r["t_cover_problem"] + r["t_bg"]
        assert steps == pytest.approx(r["t_total"], rel=1e-9)
    assert all(r["speedup"] == pytest.approx(r["t_total_before"] / r["t_total"]) for r in before)
    assert s["scaling_speedup_n1e5"] == rows[1]["speedup"] and s["scaling_seconds_n1e6"] == rows[2]["t_total"]
    assert s["scaling_slope_total"] == pytest.approx(_slope([r["n"] for r in rows], [r["t_total"] for r in rows]))
    assert s["target_3x_faster_at_1e5_met"] == (s["scaling_speedup_n1e5"] >= 3)
    assert s["target_1e6_within_60s_met"] == (s["scaling_seconds_n1e6"] <= 60)
    main = _load("bench_probing")["summary"]
    assert all(main[k] == v for k, v in s.items())


def test_bench_resolving_work_and_grid_peer():
    # RG-4-R2: R_2's work against |Gamma_u| |Gamma_v|, and the sampled grid beside the exact boxes
    d = _load("bench_resolving")
    rows, s = d["rows"], d["summary"]
    prod = [r["product"] for r in rows]
    assert [r["merge_steps"] for r in rows[::3]] == [342, 1190, 4422, 17030, 66822]
    for key in ("merge_steps", "boxes", "seconds"):
        assert s[f"slope_{key}_vs_gamma_product"] == pytest.approx(_slope(prod, [r[key] for r in rows]))
        assert d["slopes_vs_gamma_product"][key] == s[f"slope_{key}_vs_gamma_product"]
    assert 0.95 < s["slope_merge_steps_vs_gamma_product"] < 1.05
    assert s["slope_sampled_seconds_vs_gamma_product"] == pytest.approx(_slope(prod, [r["sampled_seconds"] for r in rows]))
    # The grid agrees with the exact boxes at every one of its points, on every pair.
    assert s["min_grid_agreement"] == min(r["grid_agreement"] for r in rows) == 1.0
    assert all(r["sampled/exact"] == pytest.approx(r["sampled_seconds"] / r["seconds"]) for r in rows)


def test_scaling_thm2_where_the_bound_is_probed():
    d = _load("scaling_thm2")
    rows, s = d["rows"], d["summary"]
    ns = [r["n"] for r in rows]
    assert min(ns) >= 1000 and max(ns) >= 60000 and len(ns) >= 7
    assert s["slope_total"] == pytest.approx(_slope(ns, [r["t_total"] for r in rows]))
    # Beyond the fixed overhead the time grows at least linearly and within n log^2 n's slope.
    assert 0.8 <= s["slope_total_n>=8000"] <= s["slope_n_log2n_reference"] + 0.2
    assert all(r["bg"] <= 8 for r in rows) and math.isfinite(s["slope_bg"])


def test_bench_family_structured_sampling_reaches_1e5_vertices_and_agrees_with_the_svd():
    # RG-bench-family: Theorem 3's family through the 3-sparse null vectors against the dense SVD
    d = _load("bench_family")
    s, rows = d["summary"], d["rows"]
    assert s["largest_n"] >= 100_000 and min(r["n"] for r in rows) <= 100
    assert all(r["members_checked"] and r["no_dense_basis"] for r in rows)
    assert s["all_members_checked"] and s["never_dense"]

    def fit(key):
        pts = [(r["Z"], r[key]) for r in rows if r[key] is not None]
        return _slope(*zip(*pts))

    for key, col in (("slope_structured", "structured_params_s"), ("slope_svd", "svd_s"),
                     ("slope_dense_chain", "dense_chain_s")):
        assert s[key] == pytest.approx(fit(col))
    assert s["slope_structured"] < 1.2 < s["slope_svd"]  # O(Z) sweeps against the (Z, Z) factor
    # the same null space: every 3-sparse vector is its own projection onto the SVD's null space
    errs = [r["null_space_err"] for r in rows if r["null_space_err"] is not None]
    assert errs and max(errs) == s["max_null_space_err"] < 1e-12
    both = [r for r in rows if r["spread_dense"] is not None]
    assert both and s["max_spread_diff"] == pytest.approx(
        max(abs(r["spread_dense"] - r["spread_structured"]) for r in both)) and s["max_spread_diff"] < 0.02
    # independent uniform coordinates have sd 1/sqrt(12); the structured draws are that close
    assert all(abs(r["sd_structured"] - 12 ** -0.5) < 0.02 for r in both)
    assert s["max_mixing_sweeps"] == max(r["mixing_sweeps"] for r in rows) < s["burn_sweeps"]
    assert all(r["ratio_chain"] > 10 for r in both)
    big = max((r for r in rows if r["svd_s"] is not None), key=lambda r: r["Z"])
    assert big["Z"] >= 5000 and big["ratio_svd"] > 1  # the SVD alone is slower than the whole structured draw
    assert all(r["svd_predicted_GiB"] > 3 for r in rows if r["svd_s"] is None)


def test_bench_planners_identical_results_faster_verifier():
    # Issue 10's rows "SUBOPTIMAL at large eps" and "verifying a plan for 30 parts".
    d = _load("bench_planners")
    rows, s = d["rows"], d["summary"]
    sweep = [r for r in rows if r["workload"] == "sweep"]
    issue9 = [r for r in rows if r["workload"] == "issue9"]
    assert len(sweep) >= 3 and all(r["parts"] == 30 and r["eps"] == 0.3 for r in issue9)
    assert s["suboptimal_slope_vs_n"] == pytest.approx(_slope([r["n"] for r in sweep], [r["suboptimal_s"] for r in sweep]))
    assert s["verify_slope_vs_n"] == pytest.approx(_slope([r["n"] for r in sweep], [r["verify_s"] for r in sweep]))
    # The optimisation changed no plan and no verdict wherever the baseline finished.
    assert s["all_plans_identical"] and s["all_reports_identical"]
    finished = [r for r in rows if r["baseline_suboptimal_s"] is not None]
    assert s["plans_compared"] == sum(r["plans_identical"] is True for r in rows) == len(finished) >= len(sweep) - 1
    assert all(r["plans_identical"] is None for r in rows if r["baseline_suboptimal_s"] is None)
    assert s["reports_compared"] == sum(r["reports_identical"] is True for r in rows) \
        == sum(r["baseline_verify_s"] is not None for r in rows) >= len(sweep) - 2
    assert all(r["plan_correct"] for r in rows) and all(len(r["plan_sha256"]) == 64 for r in rows)
    for r in rows:
        if r["verify_ratio"] is not None:
            assert r["verify_ratio"] == pytest.approx(r["baseline_verify_s"] / r["verify_s"])
        if r["suboptimal_ratio"] is not None:
            assert r["suboptimal_ratio"] == pytest.approx(r["baseline_suboptimal_s"] / r["suboptimal_s"])
        assert r["suboptimal_cpu_ratio_at_least"] == pytest.approx(r["baseline_suboptimal_cpu_s"] / r["suboptimal_cpu_s"])
        # a stopped baseline ran for its whole cap
        assert r["baseline_suboptimal_s"] is not None or r["suboptimal_ratio_at_least"] * r["suboptimal_s"] >= s["cap_s"]
    # The verifier's target (at least 5x) at the largest sweep size (and on the 30-part plan when the
    # baseline finished there); SUBOPTIMAL's is reached at one size only (28 parts, claims row).
    assert sweep[-1]["verify_ratio_at_least"] >= 5
    assert all(r["verify_ratio"] >= 5 for r in issue9 if r["verify_ratio"] is not None)
    assert any(r["suboptimal_ratio"] is not None and r["suboptimal_ratio"] >= 5 for r in sweep)


def test_exp_plateaus_counts_and_claims_row():
    # RG-4-plans: plans over atom sets for random sets led by a sector (paper_repro/exp_plateaus.py)
    d = _load("exp_plateaus")
    rows, s = d["rows"], d["summary"]
    assert [r["set"] for r in rows] == list(range(s["sets"])) and s["parts"] == sum(r["parts"] for r in rows)
    assert all(3 <= r["parts"] <= 4 for r in rows)
    modes = ("greedy", "optimal")
    for m in modes:
        assert all(r[f"{m}_runs"] == s["per_part"] * r["parts"] for r in rows)
        assert s[f"{m}_runs"] == sum(r[f"{m}_runs"] for r in rows) and s[f"{m}_runs_ok"] == sum(r[f"{m}_runs_ok"] for r in rows)
        assert s[f"{m}_max_length"] == max(r[f"{m}_length"] for r in rows)
        assert s[f"{m}_mean_length"] == pytest.approx(np.mean([r[f"{m}_length"] for r in rows]))
        assert s[f"{m}_mean_grasps"] == pytest.approx(np.mean([r[f"{m}_mean_grasps"] for r in rows]))
        # every plan verified, resolved, and every simulated run reached its part
        assert s[f"{m}_verified"] == s["sets"] and all(r[f"{m}_verified"] for r in rows)
        assert s[f"{m}_unresolved_sets"] == 0 and s[f"{m}_runs_ok"] == s[f"{m}_runs"]
        # the verifier's paths are the plan's: none longer than its length, the mean between 1 and it
        assert all(1 <= r[f"{m}_mean_grasps"] <= r[f"{m}_max_grasps"] <= r[f"{m}_length"] for r in rows)
    assert s["runs"] == s["greedy_runs"] + s["optimal_runs"] and s["runs_ok"] == s["runs"]
    assert all(r["optimal_length"] <= r["greedy_length"] for r in rows) and s["optimal_longer"] == 0
    assert s["optimal_shorter"] == sum(r["optimal_length"] < r["greedy_length"] for r in rows) > 0
    assert s["optimal_mean_grasps_higher"] == sum(r["optimal_mean_grasps"] > r["greedy_mean_grasps"] for r in rows)
    t = s["seconds"]
    assert t["optimal_over_greedy_plan"] == pytest.approx(t["optimal_plan_s"] / t["greedy_plan_s"])
    # the claims row states what the file holds
    row = next(line for line in (ROOT / "paper_repro" / "claims" / "60-rg-generalized.md").read_text(
        encoding="utf-8").splitlines() if line.startswith("| RG-4-plans "))
    n = s["sets"]
    for text in (f"{n}/{n} random sets of 3-4 parts led by a sector", f"{s['parts']} parts; eps {s['eps']:g}",
                 f"{s['runs_ok']}/{s['runs']} simulated runs ({s['per_part']} per part and plan",
                 f"greedy at most {s['greedy_max_length']} grasps, mean {s['greedy_mean_length']:.2f}, "
                 f"optimal at most {s['optimal_max_length']}, mean {s['optimal_mean_length']:.2f}, "
                 f"shorter on {s['optimal_shorter']}/{n}, never longer",
                 f"{s['greedy_mean_grasps']:.3f} greedy, {s['optimal_mean_grasps']:.3f} optimal",
                 f"on {s['optimal_mean_grasps_higher']}/{n} set", f"optimal/greedy {t['optimal_over_greedy_plan']:.2f} summed",
                 f"median {t['optimal_over_greedy_plan_median_per_set']:.2f} per set",
                 "`paper_repro/results/exp_plateaus.json`", "`python -m paper_repro.exp_plateaus"):
        assert text in row, text


def test_exp_plateaus_file_is_what_the_code_gives():
    # the committed records are the experiment's own on a few sets (set 4: greedy 4 grasps, optimal 3)
    from paper_repro import exp_plateaus as exp

    rows = _load("exp_plateaus")["rows"]
    keys = [f"{m}_{k}" for m in exp.MODES for k in ("length", "verified", "max_grasps", "mean_grasps", "unresolved",
                                                    "states")]
    for seed in (0, 4):
        rec, _ = exp._one_set((seed, exp.EPS, 1))
        assert {k: rec[k] for k in keys} == {k: rows[seed][k] for k in keys}
        assert rec["greedy_runs_ok"] == rec["greedy_runs"] == rec["parts"]
    assert (rows[4]["greedy_length"], rows[4]["optimal_length"]) == (4, 3)
