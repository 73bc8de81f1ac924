"""Warnings: valid results that are almost surely not what the user meant.

Each is a ``warnings`` list in the JSON and one stderr line per warning; the
exit status stays 0, and an ordinary result has an empty list and a silent
stderr.
"""

import json

import pytest

from tests.cliutil import run

SQUARE = [[0, 0], [1, 0], [1, 1], [0, 1]]
RECT = [[0, 0], [1.1, 0], [1.1, 1], [0, 1]]


@pytest.fixture
def two_parts(tmp_path):
    f = tmp_path / "parts.json"
    f.write_text(json.dumps({"parts": [{"name": "sq", "vertices": SQUARE}, {"name": "rect", "vertices": RECT}]}))
    return str(f)


def _warning_lines(err):
    """The warning lines of stderr (progress lines, printed on a slow machine, are not warnings)."""
    return [line for line in err.splitlines() if ": warning: " in line]


def _records(out):
    obj = json.loads(out)
    return obj if isinstance(obj, list) else [obj]


def test_probe_sigma_larger_than_the_part_warns(two_parts, capsys):
    code, out, err = run(["probe", two_parts, "--name", "sq", "--sigma", "5", "--eps", "0.001"], capsys)
    assert code == 0
    (rec,) = _records(out)
    assert rec["count"] == 0
    assert len(rec["warnings"]) == 1 and "0 probes" in rec["warnings"][0] and "--sigma" in rec["warnings"][0]
    assert _warning_lines(err) == [f"shapediam probe: warning: {rec['warnings'][0]}"]


def test_probe_with_probes_has_no_warning(two_parts, capsys):
    code, out, err = run(["probe", two_parts, "--name", "sq", "--sigma", "0.02", "--eps", "0.001"], capsys)
    assert code == 0
    (rec,) = _records(out)
    assert rec["count"] > 0 and rec["warnings"] == []
    assert "warning" not in err


def test_probe_warns_per_part(two_parts, capsys):
    code, out, err = run(["probe", two_parts, "--sigma", "5", "--eps", "0.001"], capsys)
    assert code == 0
    recs = _records(out)
    assert [len(r["warnings"]) for r in recs] == [1, 1]
    assert len(_warning_lines(err)) == 2
    assert all(f"'{r['name']}'" in r["warnings"][0] for r in recs)


@pytest.mark.parametrize("planner", ["suboptimal", "optimal", "paper-optimal"])
def test_plan_that_tells_no_part_apart_warns(two_parts, capsys, planner):
    # At eps 0.5 the square and the 1.1 x 1 rectangle are confusable in every orientation.
    code, out, err = run(["plan", two_parts, "--eps", "0.5", "--planner", planner], capsys)
    assert code == 0
    plan = json.loads(out)
    assert len(plan["warnings"]) == 1 and "tells no part apart" in plan["warnings"][0]
    assert _warning_lines(err) == [f"shapediam plan: warning: {plan['warnings'][0]}"]


@pytest.mark.parametrize("planner", ["suboptimal", "optimal", "paper-optimal"])
def test_plan_that_separates_has_no_warning(two_parts, capsys, planner):
    code, out, err = run(["plan", two_parts, "--eps", "0.01", "--planner", planner], capsys)
    assert code == 0
    assert json.loads(out)["warnings"] == []
    assert "warning" not in err


def test_single_part_plan_is_not_a_warning(tmp_path, capsys):
    f = tmp_path / "one.json"
    f.write_text(json.dumps({"parts": [{"name": "sq", "vertices": SQUARE}]}))
    code, out, err = run(["plan", str(f), "--eps", "0.5"], capsys)
    assert code == 0 and json.loads(out)["warnings"] == [] and "warning" not in err


def test_no_part_apart_warning_does_not_claim_the_parts_are_equivalent(two_parts, tmp_path, capsys):
    # review R2: the warning said "parts in sigma_equivalent differ at no eps", but the optimal planner lists
    # the square and the 1.1 x 1 rectangle there at eps 0.05 (threshold 2 eps), they differ at eps 0.01, and
    # verify rejects the plan; the warning now says that verify fails such a plan.
    plan_file = tmp_path / "plan.json"
    code, _, err = run(["plan", two_parts, "--eps", "0.05", "-o", str(plan_file)], capsys)
    assert code == 0
    (msg,) = json.loads(plan_file.read_text())["warnings"]
    assert "differ at no eps" not in msg and "verify" in msg and "tells no part apart" in msg
    code, out, _ = run(["verify", two_parts, str(plan_file), "--no-tolerances"], capsys)
    assert code == 1 and json.loads(out)["correct"] is False  # what the warning announces
    code, out, _ = run(["plan", two_parts, "--eps", "0.01"], capsys)
    assert code == 0 and json.loads(out)["warnings"] == []  # and a smaller eps tells them apart
