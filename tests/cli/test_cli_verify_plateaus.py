"""``shapediam verify`` on parts with a partial plateau (a circular sector): exact set-valued verification."""

import json
import math

from shapediam.cli import main
from shapediam.geometry import GeneralizedPolygon
from shapediam.recognition.plan import GraspNode, Leaf, Plan, write_plan
from tests import shapes

W = math.sin(math.radians(50))  # the sector's resting width off its plateau (which reads 1, as the square does)


def _files(tmp_path, x):
    parts = tmp_path / "parts.json"
    parts.write_text(json.dumps({"parts": [{"name": "sector", **shapes.CIRCULAR_SECTOR},
                                           {"name": "square", "vertices": shapes.UNIT_SQUARE}]}))
    second = GraspNode(x, ((W, Leaf(("sector",))), (1.0, Leaf(("square",)))))
    plan = tmp_path / f"plan_{x}.json"
    write_plan(plan, Plan(0.01, "hand", ("sector", "square"), GraspNode(0.0, ((W, Leaf(("sector",))), (1.0, second)))))
    return parts, plan


def test_verify_accepts_a_partial_plateau(tmp_path, capsys):
    GeneralizedPolygon(**shapes.CIRCULAR_SECTOR)  # the record is a valid part
    parts, plan = _files(tmp_path, math.pi / 2)
    assert main(["verify", str(parts), str(plan)]) == 0
    out, err = capsys.readouterr()
    rep = json.loads(out)
    assert rep["correct"] and err == "" and rep["max_grasps"] == 2
    assert abs(rep["rotation_margin"] - math.radians(25)) < 1e-12
    assert abs(rep["rotation_tolerance"] - math.radians(40)) < 2e-6
    # A second grasp that leaves part of the plateau on the plateau reads 1 there: the square's leaf, exit 1.
    parts, plan = _files(tmp_path, 0.2)
    assert main(["verify", str(parts), str(plan), "--no-tolerances"]) == 1
    rep = json.loads(capsys.readouterr()[0])
    assert not rep["correct"] and rep["failures"][0]["part"] == "sector"
    assert rep["failures"][0]["trace"][-1]["phi_interval"][1] - rep["failures"][0]["trace"][-1]["phi_interval"][0] > 0.5
