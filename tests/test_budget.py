"""Bounded work (shapediam.budget): time limits, progress, predicted-memory refusals.

The time-limit tests give inputs that take seconds a limit of 0.05 s and check
the error arrives; the upper bounds on its arrival are generous (a loaded
machine may run several times slower), never tight.
"""

import json
import time

import numpy as np
import pytest

from shapediam.budget import Budget, as_budget, default_memory_limit, format_bytes, parse_size
from shapediam.errors import InvalidInputError, ResourceLimitError, ShapediamError, TimeLimitError
from shapediam.recognition.planning.hypotheses import HypothesisSpace, coinciding_parts, random_polygon
from tests.cliutil import run

TINY = 0.05
# Optimal about 0.3-0.7 s and SUBOPTIMAL 0.2-0.5 s on this set (2 cores, idle to loaded): each well past TINY, so
# the fallback tests do not depend on the machine. (8 coinciding parts stopped being enough once the optimal
# search got fast: on an idle machine it finished inside TINY.)
SLOW_TO_PLAN = (40, 0.02)


def slow_to_plan():
    k, eps = SLOW_TO_PLAN
    return coinciding_parts(k, seed=0), eps
# A generous bound on how late a 0.05 s limit may be noticed on a loaded machine.
LATE = 15.0


def hard_parts(count=30, seed=0):
    """Random hexagons: both planners need far more than a second on 30 of them at eps 0.3."""
    rng = np.random.default_rng(seed)
    return [(f"P{i}", random_polygon(rng, 6)) for i in range(count)]


def regular(m):
    a = np.arange(m) * 2 * np.pi / m
    return np.column_stack([np.cos(a), np.sin(a)])


def regular_at(angles):
    return np.column_stack([np.cos(angles), np.sin(angles)])


def timed(fn):
    t = time.monotonic()
    with pytest.raises(TimeLimitError) as info:
        fn()
    return info.value, time.monotonic() - t


# -- the Budget object ---------------------------------------------------------------------------------
def test_tick_raises_after_the_deadline_naming_the_limit():
    b = Budget(TINY, label="--time-limit")
    b.tick(1, 2, "warming up")  # well before the deadline
    time.sleep(TINY * 2)
    with pytest.raises(TimeLimitError, match=r"--time-limit of 0\.05 s reached while counting") as info:
        b.tick(1, 2, "counting")
    assert isinstance(info.value, ShapediamError) and info.value.limit == TINY


def test_no_limit_never_raises_and_remaining_is_none():
    b = Budget()
    for _ in range(1000):
        b.tick()
    assert b.remaining() is None and not b.expired()


def test_progress_waits_for_the_delay_then_rate_limits():
    lines = []
    b = Budget(progress=lines.append, delay=1000.0)
    for _ in range(100):
        b.tick(1, 2, "x")
    assert lines == []  # a quick call stays silent
    b = Budget(progress=lines.append, delay=0.0, interval=1000.0)
    for k in range(100):
        b.tick(k, 100, "stepping")
    assert lines == ["shapediam: stepping: 0/100 (0 s)"]  # one line, then nothing within the interval


def test_child_takes_the_earlier_deadline_and_reports_through_the_parent():
    lines = []
    parent = Budget(100.0, progress=lines.append, delay=0.0, interval=0.0)
    short = parent.child(TINY, "search limit")
    assert short.deadline < parent.deadline
    short.tick(1, None, "searching")
    assert lines and "searching" in lines[0]
    long = parent.child(1000.0, "long")
    assert long.deadline == parent.deadline and long.label == parent.label
    time.sleep(TINY * 2)
    with pytest.raises(TimeLimitError, match="search limit"):
        short.check("searching")
    parent.check()  # the parent still has time


@pytest.mark.parametrize("bad", [0, -1.0, float("nan"), float("inf"), True, "10"])
def test_bad_time_limits_are_refused(bad):
    with pytest.raises(InvalidInputError):
        Budget(bad)


def test_as_budget_rejects_other_objects():
    with pytest.raises(InvalidInputError):
        as_budget(budget=object())


def test_sizes_and_the_memory_limit(monkeypatch):
    assert parse_size("8G") == 8 * 1024**3 and parse_size("512M") == 512 * 1024**2 and parse_size("100") == 100
    assert parse_size("1.5KiB") == 1536
    with pytest.raises(InvalidInputError):
        parse_size("lots")
    monkeypatch.setenv("SHAPEDIAM_MEMORY_LIMIT", "3M")
    assert default_memory_limit() == 3 * 1024**2
    assert format_bytes(11.6 * 1024**3) == "11.6 GiB"


def test_reserve_refuses_with_the_predicted_size_and_the_limit():
    b = Budget(memory_limit="1M")
    b.reserve(1024, "a small table")
    with pytest.raises(ResourceLimitError, match=r"needs? about 2\.0 MiB, above the memory limit of 1\.0 MiB") as e:
        b.reserve(2 * 1024**2, "a big table")
    assert e.value.predicted == 2 * 1024**2 and e.value.limit == 1024**2


# -- planners ---------------------------------------------------------------------------------------
def test_optimal_planner_honours_a_tiny_time_limit():
    from shapediam.recognition.planning import optimal

    err, took = timed(lambda: optimal.plan(hard_parts(), 0.3, time_limit=TINY))
    assert isinstance(err, optimal.PlanningTimeout) and took < LATE


def test_suboptimal_planner_honours_a_tiny_time_limit():
    from shapediam.recognition.planning import suboptimal

    _, took = timed(lambda: suboptimal.plan(hard_parts(), 0.3, time_limit=TINY))
    assert took < LATE


def test_paper_optimal_and_exhaustive_take_a_budget():
    from shapediam.recognition.planning import exhaustive, opt_grasp

    b = Budget(TINY)
    time.sleep(TINY * 2)  # already expired: the first tick raises
    with pytest.raises(TimeLimitError):
        opt_grasp.plan(coinciding_parts(6, seed=0), 0.05, budget=b)
    with pytest.raises(TimeLimitError):
        exhaustive.exhaustive_length(coinciding_parts(6, seed=0), 0.05, budget=b)


def test_optimal_search_past_its_share_falls_back_to_suboptimal_and_says_so():
    from shapediam.recognition.planning import plan_parts
    from shapediam.recognition.verify import verify_plan

    parts, eps = slow_to_plan()
    p = plan_parts(parts, eps, search_time_limit=TINY)
    assert p.planner == "suboptimal"
    assert p.extras["fallback"] == {"from": "optimal", "reason": "time limit 0.05 s"}
    out = p.to_json()
    assert out["planner"] == "suboptimal" and out["fallback"]["from"] == "optimal"
    assert verify_plan(parts, p).correct
    with pytest.raises(TimeLimitError, match="optimal search time limit"):
        plan_parts(parts, eps, search_time_limit=TINY, fallback=False)


def test_default_planner_is_optimal_without_fallback_when_it_finishes():
    from shapediam.recognition.planning import DEFAULT_PLANNER, plan_parts

    p = plan_parts(coinciding_parts(4, seed=0), 0.05)
    assert DEFAULT_PLANNER == "optimal" and p.planner == "optimal" and "fallback" not in p.extras


def test_optimal_tables_are_refused_before_allocating_with_the_predicted_size():
    from shapediam.recognition.planning import optimal

    rng = np.random.default_rng(0)
    # random 1000-gons (inscribed in a circle): about 500 stable orientations each; at eps 1e-4 grasps
    # can tell them apart, so the pair analysis is needed, and it is far beyond this machine
    parts = [(f"big{k}", regular_at(np.sort(rng.uniform(0, 2 * np.pi, 1000)))) for k in range(2)]
    sp = HypothesisSpace(parts, 1e-4)
    pred = sp.predicted_bytes()
    assert pred > 16 * 1024**3
    with pytest.raises(ResourceLimitError, match=r"optimal planner's tables .* would need about .* GiB"):
        optimal.plan(None, 1e-4, space=sp, budget=Budget(memory_limit="8G"))


def test_memory_refusal_of_optimal_falls_back_to_suboptimal():
    from shapediam.recognition.planning import plan_parts

    parts = coinciding_parts(8, seed=0)
    p = plan_parts(parts, 0.05, budget=Budget(memory_limit="200K"))
    assert p.planner == "suboptimal" and "predicted memory" in p.extras["fallback"]["reason"]


@pytest.mark.parametrize("parts, eps", [
    ([("a", regular(40) * [1.0, 0.8]), ("b", regular(30))], 0.01),
    ([("a", regular(90) * [1.0, 0.8]), ("b", regular(60) * [1.0, 0.9]), ("c", regular(31))], 0.003),
])
def test_predicted_planner_memory_tracks_the_measured_peak(parts, eps):
    # The prediction is of the planner's tables; the peak measured by tracemalloc (numpy reports its
    # buffers to it) is those tables plus a fixed overhead of small objects.
    import tracemalloc

    from shapediam.recognition.planning import optimal

    pred = HypothesisSpace(parts, eps).predicted_bytes()
    tracemalloc.start()
    try:
        optimal.plan(None, eps, space=HypothesisSpace(parts, eps))
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak <= pred + 256 * 1024
    assert pred <= 2 * peak


# -- verifier ----------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def slow_to_verify():
    from shapediam.recognition.planning import suboptimal

    parts = coinciding_parts(8, seed=0)
    return parts, suboptimal.plan(parts, 0.05)  # its tolerance bisections take seconds


def test_verify_and_its_bisections_honour_a_tiny_time_limit(slow_to_verify):
    from shapediam.recognition.verify import noise_tolerance, rotation_tolerance, verify_plan

    parts, plan = slow_to_verify
    _, took = timed(lambda: verify_plan(parts, plan, tolerances=True, time_limit=TINY))
    assert took < LATE
    # Each bisection alone now takes 30-60 ms on an idle machine: a limit well below that.
    timed(lambda: rotation_tolerance(parts, plan, time_limit=1e-3))
    timed(lambda: noise_tolerance(parts, plan, time_limit=1e-3))


# -- family -------------------------------------------------------------------------------------------
def test_family_sampling_honours_a_tiny_time_limit():
    from shapediam.shape.family import PolygonFamily

    fam = PolygonFamily.from_polygon(regular(61))  # hit-and-run in 59 dimensions
    _, took = timed(lambda: fam.sample(10000, seed=0, time_limit=TINY))
    assert took < LATE


def test_family_null_basis_is_refused_before_the_svd(monkeypatch):
    from shapediam.shape.family import PolygonFamily

    fam = PolygonFamily.from_polygon(regular(2001))
    assert fam.predicted_basis_bytes() == 16 * fam.Z**2
    with pytest.raises(ResourceLimitError, match=r"null-space basis \(Z = \d+ .* would need about"):
        fam.sample(1, method="hit-and-run", budget=Budget(memory_limit="1M"))
    monkeypatch.setenv("SHAPEDIAM_MEMORY_LIMIT", "1M")
    with pytest.raises(ResourceLimitError):
        fam.null_basis


# -- minimal ---------------------------------------------------------------------------------------------
def test_minimal_big_integer_path_honours_its_time_limit():
    from shapediam.shape.minimal import SolverTimeout, closing_signs
    from shapediam.shape.segments import Segments

    rng = np.random.default_rng(0)
    # beyond int64: the exact Python-int meet in the middle, which ignored the limit
    seg = Segments([(1, 2**70 + int(x)) for x in rng.integers(0, 2**40, 36)])
    err, took = timed(lambda: closing_signs(seg, "mitm", time_limit=TINY))
    assert isinstance(err, SolverTimeout) and took < LATE


def test_minimal_all_solutions_honours_its_time_limit():
    from shapediam.shape.minimal import SolverTimeout, minimal_polygons

    # a regular 48-gon has 256 minimal polygons, checked one by one for seconds
    err, took = timed(lambda: minimal_polygons(regular(48), all_solutions=True, time_limit=TINY))
    assert isinstance(err, SolverTimeout) and took < LATE


# -- probe selection --------------------------------------------------------------------------------------
def test_probe_selection_takes_a_budget():
    from shapediam.probing.displacement import displacement_polytope
    from shapediam.probing.placement import initial_probes
    from shapediam.probing.selection import best_subset_of_size, select_probes

    from shapediam import Polygon

    cand = initial_probes(Polygon(regular(40)), 0.01).probes
    gamma = displacement_polytope(cand, 0.01).gamma
    b = Budget(TINY)
    time.sleep(TINY * 2)
    with pytest.raises(TimeLimitError):
        select_probes(cand, 0.01, gamma * 1.1, budget=b)
    with pytest.raises(TimeLimitError):
        best_subset_of_size(cand, 0.01, 5, budget=b)


# -- the command ------------------------------------------------------------------------------------------
@pytest.fixture
def hard_file(tmp_path):
    f = tmp_path / "hard.json"
    f.write_text(json.dumps({"parts": [{"name": n, "vertices": P.vertices.tolist()} for n, P in hard_parts()]}))
    return f


def _one_line_limit_error(code, out, err, flag="--time-limit"):
    assert code == 2 and out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and flag in lines[0] and "reached" in lines[0], err


def test_cli_plan_time_limit_exit_2_one_line_no_output(hard_file, tmp_path, capsys):
    out_file = tmp_path / "plan.json"
    # (how soon it stops is checked on the API above: reading the file is not part of the limit)
    res = run(["plan", str(hard_file), "--eps", "0.3", "--time-limit", "0.05", "--quiet", "-o", str(out_file)],
              capsys)
    _one_line_limit_error(*res)
    assert not out_file.exists() and list(tmp_path.iterdir()) == [hard_file]  # no partial or temporary file


def test_cli_plan_reports_the_fallback(tmp_path, capsys):
    f = tmp_path / "p.json"
    parts, eps = slow_to_plan()
    f.write_text(json.dumps({"parts": [{"name": p.name, "vertices": p.polygon.vertices.tolist()} for p in parts]}))
    code, out, err = run(["plan", str(f), "--eps", str(eps), "--search-time-limit", "0.05", "-q"], capsys)
    assert code == 0, err
    plan = json.loads(out)
    assert plan["planner"] == "suboptimal" and plan["fallback"] == {"from": "optimal", "reason": "time limit 0.05 s"}
    code, _, err = run(["plan", str(f), "--eps", "0.05", "--planner", "suboptimal", "--search-time-limit", "1"],
                       capsys)
    assert code == 2 and "--search-time-limit applies to --planner optimal only" in err


def test_cli_progress_on_stderr_and_quiet_silences_it(hard_file, capsys):
    # capsys's stderr is no terminal, so without --progress there is none (as in a script or a log)
    code, out, err = run(["plan", str(hard_file), "--eps", "0.3", "--time-limit", "3.5"], capsys)
    assert code == 2 and len(err.strip().splitlines()) == 1, err
    code, out, err = run(["plan", str(hard_file), "--eps", "0.3", "--time-limit", "3.5", "--progress"], capsys)
    lines = err.strip().splitlines()
    assert code == 2 and out == ""
    assert any(line.startswith("shapediam: planning") for line in lines[:-1]), err  # progress after ~2 s
    assert "--time-limit of 3.5 s reached" in lines[-1]
    res = run(["plan", str(hard_file), "--eps", "0.3", "--time-limit", "3.5", "--quiet"], capsys)
    _one_line_limit_error(*res)


def test_cli_verify_time_limit(slow_to_verify, tmp_path, capsys):
    parts, plan = slow_to_verify
    pf, planf = tmp_path / "parts.json", tmp_path / "plan.json"
    pf.write_text(json.dumps({"parts": [{"name": p.name, "vertices": p.polygon.vertices.tolist()} for p in parts]}))
    planf.write_text(json.dumps(plan.to_json()))
    out_file = tmp_path / "rep.json"
    _one_line_limit_error(*run(["verify", str(pf), str(planf), "--time-limit", "0.05", "-q", "-o", str(out_file)],
                               capsys))
    assert not out_file.exists()


def test_cli_family_and_minimal_time_limits(tmp_path, capsys):
    f = tmp_path / "p.json"
    f.write_text(json.dumps({"parts": [{"name": "g61", "vertices": regular(61).tolist()}]}))
    _one_line_limit_error(*run(["family", str(f), "--count", "10000", "--time-limit", "0.05", "-q"], capsys))
    g = tmp_path / "g48.json"
    g.write_text(json.dumps({"parts": [{"name": "g48", "vertices": regular(48).tolist()}]}))
    _one_line_limit_error(*run(["minimal", str(g), "--all", "--timeout", "0.05", "-q"], capsys), "--timeout")
    _one_line_limit_error(*run(["minimal", str(g), "--all", "--time-limit", "0.05", "-q"], capsys))


def test_cli_time_limit_values_are_checked(hard_file, capsys):
    for bad in ("0", "-1", "nan", "soon"):
        code, out, err = run(["plan", str(hard_file), "--eps", "0.3", "--time-limit", bad], capsys)
        assert code == 2 and out == "" and len(err.strip().splitlines()) == 1


# -- hostile Budget arguments (review R2) ------------------------------------------------------------------
@pytest.mark.parametrize("kwargs", [
    {"memory_limit": float("nan")}, {"memory_limit": -1}, {"memory_limit": 0.0}, {"memory_limit": [1]},
    {"memory_limit": "lots"}, {"progress": 5}, {"progress": "stderr"}, {"delay": float("nan")},
    {"interval": -1.0}, {"delay": "2"},
])
def test_bad_budget_arguments_are_shapediam_errors(kwargs):
    # before: ValueError/TypeError from int(), or accepted (memory_limit=-1 refused every reservation,
    # progress=5 failed with "'int' object is not callable" at the first report)
    with pytest.raises(InvalidInputError):
        Budget(1.0, **kwargs)


@pytest.mark.parametrize("bad", [float("nan"), -1.0, 0, "x", True])
def test_child_and_as_budget_check_their_time_limit(bad):
    # before: Budget(5).child(nan) silently gave no deadline; as_budget(b, "x") raised ValueError
    with pytest.raises(InvalidInputError):
        Budget(5.0).child(bad)
    with pytest.raises(InvalidInputError):
        as_budget(Budget(5.0), time_limit=bad)


def test_reserve_refuses_an_unknown_size_instead_of_granting_it():
    b = Budget(memory_limit="1M")
    with pytest.raises(InvalidInputError):
        b.reserve(float("nan"), "a table")  # NaN > limit is False: it was granted
    with pytest.raises(ResourceLimitError, match="inf"):
        b.reserve(float("inf"), "a table")
    b.reserve(10**6, "a table")  # an int under the limit is still granted
    assert format_bytes(2 * 1024**2) == "2.0 MiB"
    with pytest.raises(InvalidInputError):
        format_bytes("x")


def test_cli_verify_time_limit_covers_reading_the_plan(tmp_path, capsys, monkeypatch):
    """--time-limit bounds the whole command: a plan that takes longer to read than the limit stops at once.

    Before, the budget started after reading, so a 30 MB plan (13 s to parse and schema-check on a loaded
    machine) ran 13 s past a 3 s limit.
    """
    import shapediam.cli.cmd_verify as cmd_verify
    from shapediam.io import read_parts as real_read_parts

    f = tmp_path / "p.json"
    f.write_text(json.dumps({"parts": [{"name": "sq", "vertices": [[0, 0], [1, 0], [1, 1], [0, 1]]},
                                       {"name": "tri", "vertices": [[0, 0], [2, 0], [1, 1.7]]}]}))
    code, _, err = run(["plan", str(f), "--eps", "0.05", "-o", str(tmp_path / "plan.json")], capsys)
    assert code == 0, err

    def slow_read(path, **kw):
        time.sleep(0.3)  # stands for a large file's parse
        return real_read_parts(path, **kw)

    monkeypatch.setattr(cmd_verify, "read_parts", slow_read)
    code, out, err = run(["verify", str(f), str(tmp_path / "plan.json"), "--time-limit", "0.2", "-q"], capsys)
    _one_line_limit_error(code, out, err)
    assert "reading" in err
    code, out, err = run(["verify", str(f), str(tmp_path / "plan.json"), "--time-limit", "60", "-q"], capsys)
    assert code == 0 and json.loads(out)["correct"] is True


# -- SUBOPTIMAL's fallback and its resolving sets (issue 9 residuals) --------------------------------
def test_fallback_without_a_request_limit_gets_its_own_limit():
    from shapediam.recognition.planning import FALLBACK_TIME_LIMIT, OPTIMAL_SEARCH_LIMIT, plan_parts

    assert FALLBACK_TIME_LIMIT > OPTIMAL_SEARCH_LIMIT
    parts, eps = slow_to_plan()
    err, took = timed(lambda: plan_parts(parts, eps, search_time_limit=TINY, fallback_time_limit=TINY))
    assert isinstance(err, TimeLimitError) and "suboptimal fallback time limit" in str(err) and took < LATE
    with pytest.raises(InvalidInputError, match="fallback_time_limit"):
        plan_parts(parts, 0.05, fallback_time_limit=0)


def test_fallback_within_a_request_limit_uses_the_rest_of_it():
    from shapediam.recognition.planning import plan_parts

    parts, eps = slow_to_plan()
    # the request's deadline, not fallback_time_limit, bounds the fallback
    p = plan_parts(parts, eps, time_limit=600.0, search_time_limit=TINY, fallback_time_limit=TINY)
    assert p.planner == "suboptimal" and p.extras["fallback"]["from"] == "optimal"


def test_resolving_sets_in_chunks_are_the_same_and_take_a_budget():
    from shapediam.recognition.graph import PartLibrary, StableDiameterGraph

    lib = PartLibrary(hard_parts(8))
    g = StableDiameterGraph(lib, 0.3, factor=2.0)
    pairs = sorted((min(u, v), max(u, v)) for u, v in g.graph.edges)
    whole = lib.resolving_sets_of(pairs, g.join_threshold)
    assert len(pairs) > 10 and any(whole) and not all(whole)
    assert lib.resolving_sets_of(pairs, g.join_threshold, chunk=7) == whole
    assert [lib.resolving_set(u, v, g.join_threshold) for u, v in pairs] == whole
    with pytest.raises(ResourceLimitError, match=r"resolving sets of \d+ vertex pairs .* would need about"):
        lib.resolving_sets_of(pairs, g.join_threshold, Budget(memory_limit="1K"))
    b = Budget(TINY)
    time.sleep(TINY * 2)  # expired: the first chunk's tick raises
    with pytest.raises(TimeLimitError, match="resolving sets"):
        lib.resolving_sets_of(pairs, g.join_threshold, b)


def test_sigma_equivalence_report_ticks_and_predicts_its_memory():
    from shapediam.recognition.graph import StableDiameterGraph
    from shapediam.recognition.planning.suboptimal import sigma_equivalence_report

    # a regular 200-gon and a copy turned slightly: every pair of their orientations is confusable
    a = np.arange(200) * 2 * np.pi / 200
    parts = [("r", regular(200)), ("t", regular_at(a + 1e-3))]
    g = StableDiameterGraph(parts, 0.01, factor=2.0)
    with pytest.raises(ResourceLimitError, match="resolving sets of"):
        sigma_equivalence_report(g, Budget(memory_limit="64K"))
    b = Budget(TINY)
    time.sleep(TINY * 2)
    with pytest.raises(TimeLimitError):
        sigma_equivalence_report(g, b)
    sig, loose = sigma_equivalence_report(g, Budget(60.0))
    assert sig and sig[0]["parts"] == ["r", "t"]
