"""``shapediam plan`` and ``verify`` on parts with a partial plateau (a circular sector; planning/plateaus.py)."""

import json
import math

import pytest

from tests import shapes
from tests.cliutil import run

TH = math.radians(50)
SECTOR = {"vertices": [[0, 0], [1, 0], [math.cos(TH), math.sin(TH)]], "bulges": [0, math.tan(TH / 4), 0]}
_TRI = [[0, 0], [1.2, 0], [0.4, 1.0]]


def _filleted_triangle():
    from shapediam.geometry import filleted_polygon
    from shapediam.geometry.polygon import Polygon

    return filleted_polygon(Polygon(_TRI), 0.1).to_dict("tri")


SETS = {
    "sector, square, filleted triangle": lambda: [{"name": "sector", **SECTOR},
                                                  {"name": "square", "vertices": shapes.UNIT_SQUARE},
                                                  {"name": "tri", **_filleted_triangle()}],
    "disc, sector": lambda: [{"name": "disc", **shapes.DISC}, {"name": "sector", **SECTOR}],
}


@pytest.mark.parametrize("which", sorted(SETS))
@pytest.mark.parametrize("planner", ["optimal", "suboptimal", "paper-optimal"])
def test_plan_and_verify_parts_with_a_partial_plateau(which, planner, tmp_path, capsys):
    parts = tmp_path / "parts.json"
    parts.write_text(json.dumps({"parts": SETS[which]()}))
    out = tmp_path / "plan.json"
    code, _, err = run(["plan", str(parts), "--eps", "0.01", "--planner", planner, "-o", str(out)], capsys)
    assert code == 0, err
    plan = json.loads(out.read_text())
    assert plan["planner"] == planner and plan["plateaus"]["mode"] == ("optimal" if planner == "optimal" else "greedy")
    assert plan["length"] >= 1 and "unresolved" not in plan
    code, text, err = run(["verify", str(parts), str(out)], capsys)
    rep = json.loads(text)
    assert code == 0 and rep["correct"], (err, rep.get("failures"))


def test_orient_refuses_a_constant_width_part_in_one_line(tmp_path, capsys):
    parts = tmp_path / "parts.json"
    parts.write_text(json.dumps({"parts": SETS["disc, sector"]()}))
    code, out, err = run(["plan", str(parts), "--eps", "0.01", "--orient"], capsys)
    assert code == 2 and out == "" and "'disc'" in err and "constant width" in err and err.count("\n") == 1


def test_a_greedy_plan_that_leaves_parts_together_warns_on_stderr(tmp_path, capsys, monkeypatch):
    # The greedy rule may end a branch without telling its parts apart (extras["unresolved"]); such a plan is
    # written (it is what the rule gives) but must not pass for a recognising plan without a word.
    import shapediam.cli.cmd_plan as cmd_plan
    from shapediam.recognition.planning import plateaus

    def short_greedy(parts, eps, planner, **kw):
        return plateaus.plan(parts, eps, mode="greedy", max_grasps=0)

    monkeypatch.setattr(cmd_plan, "plan_parts", short_greedy)
    parts = tmp_path / "parts.json"
    parts.write_text(json.dumps({"parts": SETS["sector, square, filleted triangle"]()}))
    code, out, err = run(["plan", str(parts), "--eps", "0.01", "--planner", "suboptimal"], capsys)
    plan = json.loads(out)
    assert code == 0 and plan["unresolved"]
    assert err.count("\n") == 1 and "warning" in err and "without telling these parts apart" in err
    assert plan["warnings"] and "shapediam verify" in plan["warnings"][0]
