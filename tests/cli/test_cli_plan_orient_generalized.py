"""``shapediam plan --orient`` and ``verify`` on generalized parts, and ``d_equivalent`` in every planner's plan.

Issue 12 / 13: a part with a partial plateau (a circular sector) is oriented from the set it can have at each
leaf (points, or intervals squeezed on the plateau), checked exactly by ``verify`` and here by the brute-force
simulator (:func:`shapediam.recognition.arc_squeeze.squeeze`, independent of the transfer function); a disc and
a Reuleaux triangle of its width are d-equivalent whatever the planner or ``eps``.
"""

import json
import math

import numpy as np
import pytest

from shapediam.geometry import GeneralizedPolygon
from shapediam.orienting.leaves import leaf_intervals, orient_leaves
from shapediam.recognition.arc_squeeze import squeeze
from shapediam.recognition.plan import read_plan
from shapediam.recognition.squeeze import transfer_function
from shapediam.tolerance import BOUNDARY_MARGIN
from tests import shapes
from tests.cli.test_cli_plan_plateaus import SETS, SECTOR
from tests.cliutil import run

PLANNERS = ["optimal", "suboptimal", "paper-optimal"]
SIM_TOL = BOUNDARY_MARGIN  # the simulator's stops agree with the exact squeeze function far closer than this


def _sets():
    three = SETS["sector, square, filleted triangle"]()
    return {"sector, square, filleted triangle": three,
            "sector, filleted triangle": [three[0], three[2]],  # the plateau reads 1 alone: an interval leaf
            "sector": [three[0]]}  # a root leaf: blind first squeeze


def _write(tmp_path, parts, name="parts.json"):
    f = tmp_path / name
    f.write_text(json.dumps({"parts": parts}))
    return f


def _leaves(node):
    if "leaf" in node:
        yield node
    else:
        for b in node["branches"]:
            yield from _leaves(b["node"])


def _mod_dist(a, b, T):
    d = (a - b) % T
    return min(d, T - d)


def _simulate(g, rotations, phi):
    for x in rotations:
        phi = squeeze(g, phi + x)
    return phi


def _plan_orient(tmp_path, capsys, parts, planner):
    pf = _write(tmp_path, parts)
    out = tmp_path / f"plan_{planner}.json"
    code, _, err = run(["plan", str(pf), "--eps", "0.01", "--planner", planner, "--orient", "-o", str(out)], capsys)
    assert code == 0, err
    return pf, out


@pytest.mark.parametrize("which", sorted(_sets()))
@pytest.mark.parametrize("planner", PLANNERS)
def test_plan_orient_on_a_sector_verifies_and_simulates_to_one_orientation(which, planner, tmp_path, capsys):
    parts = _sets()[which]
    pf, out = _plan_orient(tmp_path, capsys, parts, planner)
    code, text, err = run(["verify", str(pf), str(out), "--no-tolerances"], capsys)
    rep = json.loads(text)
    assert code == 0 and rep["correct"] and rep["orient_correct"], (err, rep.get("orient_failures"))
    plan_json = json.loads(out.read_text())
    geo = {p["name"]: GeneralizedPolygon(p["vertices"], p.get("bulges", [0] * len(p["vertices"]))) for p in parts}
    # The intervals a sector can have at each leaf, recomputed (the file has no 'from' where they are not points).
    plan = read_plan(out)
    tfs = {n: transfer_function(g) for n, g in geo.items()}
    sets = leaf_intervals({"sector": tfs["sector"]}, plan.root, plan.eps)
    seen_interval = False
    for i, leaf in enumerate(_leaves(plan_json["root"])):
        seqs = leaf["orient"]["sequences"]
        assert sorted(q["part"] for q in seqs) == sorted(set(leaf["leaf"]) & {q["part"] for q in seqs})
        for q in seqs:
            g = geo[q["part"]]
            if "from" in q:
                starts = q["from"]
            elif i == 0 and "grasp" not in plan_json["root"]:  # root leaf: rotations[0] is the blind squeeze
                starts = list(np.linspace(0.0, math.pi, 13, endpoint=False) + 0.01)
            else:
                S = sets[(i, q["part"])]
                assert S is not None and any(hi - lo > 1e-3 for lo, hi in S)
                seen_interval = True
                starts = [lo + f * (hi - lo) for lo, hi in S for f in (0.0, 0.2, 0.5, 0.8, 1.0)]
            assert q["squeezes"] == len(q["rotations"]) and q["squeezes"] <= q["scratch_squeezes"]
            ends = [_simulate(g, q["rotations"], phi) for phi in starts]
            assert max(_mod_dist(e, q["final"], q["period"]) for e in ends) < SIM_TOL, (q, ends)
    if which == "sector, filleted triangle":
        assert seen_interval  # the case the brief is about: a leaf holding part of the plateau


def test_an_interval_leaf_sequence_is_checked_from_the_whole_set(tmp_path, capsys):
    pf, out = _plan_orient(tmp_path, capsys, _sets()["sector, filleted triangle"], "optimal")
    plan = json.loads(out.read_text())
    broken = 0
    for leaf in _leaves(plan["root"]):
        for q in leaf["orient"]["sequences"]:
            if q["part"] == "sector" and "from" not in q and q["rotations"]:
                q["rotations"], q["squeezes"] = [], 0  # leave the interval unsqueezed: not one orientation
                broken += 1
    assert broken
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(plan))
    code, text, _ = run(["verify", str(pf), str(bad), "--no-tolerances"], capsys)
    rep = json.loads(text)
    assert code == 1 and rep["correct"] and not rep["orient_correct"]
    assert len(rep["orient_failures"]) == broken and all("'sector'" in f for f in rep["orient_failures"])


def test_orient_leaves_gives_the_intervals_it_starts_from():
    parts = [(p["name"], GeneralizedPolygon(p["vertices"], p.get("bulges", [0] * len(p["vertices"]))))
             for p in _sets()["sector, filleted triangle"]]
    from shapediam.recognition.planning import plan_parts

    plan = plan_parts(parts, 0.01, "optimal")
    tfs = {n: transfer_function(g) for n, g in parts}
    entries = orient_leaves(tfs, plan)
    with_sets = [q for e in entries for q in e["sequences"] if "intervals" in q]
    assert with_sets and all(q["from"] is None and q["part"] == "sector" for q in with_sets)
    assert all(hi >= lo for q in with_sets for lo, hi in q["intervals"])


def test_orient_refuses_a_constant_width_part_naming_it(tmp_path, capsys):
    pf = _write(tmp_path, [{"name": "square", "vertices": shapes.UNIT_SQUARE}, {"name": "disc", **shapes.DISC}])
    code, out, err = run(["plan", str(pf), "--eps", "0.01", "--orient"], capsys)
    assert code == 2 and out == "" and err.count("\n") == 1 and "'disc'" in err and "constant width" in err
    code, _, _ = run(["plan", str(pf), "--eps", "0.01"], capsys)
    assert code == 0  # recognising it is fine; only orienting it is not


# ---------------------------------------------------------------- d-equivalent parts


def _disc_reuleaux():
    return [{"name": "disc", **shapes.DISC}, {"name": "reuleaux", **shapes.REULEAUX_TRIANGLE}]


@pytest.mark.parametrize("eps", ["0.01", "1e-15"])
@pytest.mark.parametrize("planner", PLANNERS)
def test_every_planner_reports_d_equivalent_parts_and_the_warning_says_so(planner, eps, tmp_path, capsys):
    pf = _write(tmp_path, _disc_reuleaux())
    out = tmp_path / "plan.json"
    code, _, err = run(["plan", str(pf), "--eps", eps, "--planner", planner, "-o", str(out)], capsys)
    assert code == 0
    plan = json.loads(out.read_text())
    (rec,) = plan["d_equivalent"]
    assert rec["parts"] == ["disc", "reuleaux"] and 0.0 <= rec["shift"] < math.pi
    (msg,) = plan["warnings"]
    assert "d-equivalent" in msg and "smaller --eps" not in msg and "any --eps" in msg
    assert err.count("\n") == 1 and "d-equivalent" in err
    code, text, _ = run(["verify", str(pf), str(out), "--no-tolerances"], capsys)
    assert code == 0 and json.loads(text)["correct"]  # what the warning says: verify accepts the shared leaf


def test_d_equivalent_is_the_plateau_planners_list_and_absent_for_polygons():
    from shapediam.recognition.planning import d_equivalent_records, plan_parts

    from shapediam.io import Part

    recs = [Part(p["name"], GeneralizedPolygon(p["vertices"], p["bulges"]))
            for p in _disc_reuleaux() + [{"name": "pentagon", **shapes.REULEAUX_PENTAGON},
                                         {"name": "sector", **SECTOR}]]
    by_plateaus = plan_parts(recs, 0.01, "optimal").extras["d_equivalent"]  # written by planning/plateaus.py
    assert d_equivalent_records(recs) == by_plateaus
    # Without the sector the plan is made by each planner's own code: the same list, via plan_parts.
    for planner in PLANNERS:
        assert plan_parts(recs[:3], 0.01, planner).extras["d_equivalent"] == d_equivalent_records(recs[:3])
    polys = [("square", shapes.UNIT_SQUARE), ("tri", [[0, 0], [1.2, 0], [0.4, 1.0]])]
    assert d_equivalent_records(polys) is None
    assert "d_equivalent" not in plan_parts(polys, 0.01, "optimal").extras


def test_a_smaller_eps_hint_excludes_d_equivalent_pairs(tmp_path, capsys):
    # Disc and Reuleaux triangle (width 2) with a near-square of width about 2: at eps 0.5 nothing is told apart,
    # but only the third part could be told apart at a smaller eps.
    sq = [[0, 0], [2, 0], [2, 2.05], [0, 2.05]]
    pf = _write(tmp_path, _disc_reuleaux() + [{"name": "box", "vertices": sq}])
    code, out, _ = run(["plan", str(pf), "--eps", "0.5", "--planner", "suboptimal"], capsys)
    assert code == 0
    plan = json.loads(out)
    assert all(len(set(leaf["leaf"])) == 3 for leaf in _leaves(plan["root"]))
    (msg,) = plan["warnings"]
    assert "only parts that are not d-equivalent" in msg and [r["parts"] for r in plan["d_equivalent"]] == [
        ["disc", "reuleaux"]]
