"""``shapediam diameter`` and ``shapediam validate`` on generalized parts (issue 12; docs/formats.md)."""

import json
import math
import re
from pathlib import Path

import numpy as np
import pytest

from shapediam.geometry import GeneralizedPolygon, generalized_diameter_function
from shapediam.io import ArcPart, parse_parts, parts_to_json
from shapediam.schemas import check
from tests import shapes
from tests.cliutil import run

DOC = Path(__file__).resolve().parents[2] / "docs" / "formats.md"


@pytest.fixture
def arcs_file(tmp_path):
    f = tmp_path / "arcs.json"
    f.write_text(json.dumps({"parts": [{"name": k, **v} for k, v in sorted(shapes.CURVED.items())]
                            + [{"name": "square", "vertices": shapes.UNIT_SQUARE}]}))
    return f


def test_diameter_prints_generalized_records_and_values(arcs_file, capsys):
    code, out, err = run(["diameter", str(arcs_file), "--at", "0", "0.7853981633974483"], capsys)
    assert code == 0 and err == ""
    recs = {r["name"]: r for r in json.loads(out)}
    for name in ("disc", "reuleaux_triangle", "reuleaux_pentagon"):
        assert recs[name]["values"] == pytest.approx([2.0, 2.0]) and len(recs[name]["plateaus"]) == 1
        assert all(p["l"] == 0 and p["c"] == pytest.approx(2.0) for p in recs[name]["pieces"])
        assert recs[name]["perimeter"] == pytest.approx(2 * math.pi)
    fs = recs["filleted_square"]
    assert fs["values"] == pytest.approx([2.0, 1 + math.sqrt(2)]) and fs["plateaus"] == []
    assert fs["minima"] == pytest.approx([0, math.pi / 2]) and fs["perimeters"] == pytest.approx([2, 2])
    # A part without bulges prints what it always printed: no 'plateaus', no 'c'.
    assert "plateaus" not in recs["square"] and "c" not in recs["square"]["pieces"][0]
    check("arc_function", list(recs.values()), "output")


def test_old_parts_files_print_byte_for_byte_the_same(tmp_path, capsys):
    from shapediam.cli.cmd_diameter import diameter_record
    from shapediam.io import read_parts

    f = tmp_path / "p.json"
    f.write_text(json.dumps({"parts": [{"name": "q", "vertices": shapes.QUADRILATERAL},
                                       {"name": "h", "vertices": shapes.HOUSE}]}))
    code, out, _ = run(["diameter", str(f), "--at", "0.3"], capsys)
    # What the command printed before generalized parts: the polygon record of each part.
    old = [diameter_record(p, [0.3]) for p in read_parts(f)]
    assert code == 0 and out == json.dumps(old, indent=2, allow_nan=False) + "\n"


def test_validate_answers_a_generalized_diameter_output(arcs_file, tmp_path, capsys):
    dfile = tmp_path / "d.json"
    assert run(["diameter", str(arcs_file), "-o", str(dfile)], capsys)[0] == 0
    code, out, err = run(["validate", str(dfile)], capsys)
    assert code == 0 and err == ""
    answers = json.loads(out)
    assert [a["name"] for a in answers] == ["disc", "filleted_square", "reuleaux_pentagon", "reuleaux_triangle",
                                           "square"]
    for a in answers:
        assert a["valid"] and a["form"] == "generalized" and a["max_error"] <= 1e-12
        g = GeneralizedPolygon(a["vertices"], a["bulges"])  # the built part reads back
        assert g.perimeter > 0


def test_validate_explains_an_invalid_generalized_function(tmp_path, capsys):
    f = tmp_path / "f.json"
    f.write_text(json.dumps({"pieces": [{"start": 0, "end": 1, "l": 0, "alpha": 0, "c": 1},
                                        {"start": 1, "end": math.pi, "l": 0, "alpha": 0, "c": 1.5}]}))
    code, out, _ = run(["validate", str(f)], capsys)
    ans = json.loads(out)
    assert code == 0 and ans["valid"] is False and any("not continuous" in r for r in ans["reasons"])
    f.write_text(json.dumps({"pieces": [{"start": 0, "end": math.pi, "l": 0, "alpha": 0, "c": 1, "k": 2}]}))
    code, _, err = run(["validate", str(f)], capsys)
    assert code == 2 and "unknown key 'k'" in err and err.count("\n") == 1


@pytest.mark.parametrize("part, needle", [
    ({"vertices": [[0, 0], [1, 0], [1, 1]], "bulges": [0, 0.2]}, "one number per edge: 3 vertices but 2 bulges"),
    ({"vertices": [[0, 0], [1, 0], [1, 1]], "bulges": [0, -0.2, 0]}, "inward arc"),
    ({"vertices": [[0, 0], [1, 0], [1, 1], [0.9, 0.2]], "bulges": [0, 0, 0, 0]}, "reflex turn"),
    ({"vertices": [[0, 0], [2, 0]], "bulges": [3, 3]}, "not convex"),
    ({"vertices": [[0, 0], [1, 0], [1, 1]], "bulges": [0, "x", 0]}, "bulges"),
])
def test_bad_generalized_parts_exit_2_with_one_line(part, needle, tmp_path, capsys):
    f = tmp_path / "bad.json"
    f.write_text(json.dumps({"parts": [{"name": "bad", **part}]}))
    code, out, err = run(["diameter", str(f)], capsys)
    assert code == 2 and out == "" and needle in err and err.count("\n") == 1 and "'bad'" in err


def test_beyond_float_bulges_are_a_format_error(tmp_path, capsys):
    f = tmp_path / "big.json"
    f.write_text('{"parts": [{"name": "b", "vertices": [[0, 0], [1, 0], [1, 1]], "bulges": [0, 1e400, 0]}]}')
    code, _, err = run(["diameter", str(f)], capsys)
    assert code == 2 and "beyond the float range" in err


def test_polygon_commands_still_refuse_arcs(arcs_file, capsys):
    # 'plan' and 'verify' read bulges since G8 (tests/recognition/test_arc_squeeze.py); 'minimal' is polygons only.
    code, _, err = run(["minimal", str(arcs_file)], capsys)
    assert code == 2 and "not supported" in err and "shapediam diameter" in err


def test_parts_round_trip_through_parts_to_json():
    data = {"parts": [{"name": "r", **shapes.REULEAUX_TRIANGLE}]}
    parts = parse_parts(data, "x", bulges=True)
    assert isinstance(parts[0], ArcPart) and parse_parts(parts_to_json(parts), "x", bulges=True) == parts


def _doc_blocks():
    text = DOC.read_text(encoding="utf-8")
    section = text[text.index("### Generalized parts"):]
    section = section[:section.index("\n### ", 5)]
    return [json.loads(b) for b in re.findall(r"```json\n(.*?)```", section, re.S)]


def test_the_documented_generalized_examples_read_and_agree(capsys, tmp_path):
    parts_doc, output_doc = _doc_blocks()[:2]
    parts = parse_parts(parts_doc, "doc", bulges=True)
    f = tmp_path / "p.json"
    f.write_text(json.dumps(parts_doc))
    code, out, _ = run(["diameter", str(f), "--at", "0"], capsys)
    real = json.loads(out)
    assert real[0] == output_doc[0]  # the documented record is what the command prints
    assert code == 0 and set(output_doc[0]) == set(real[0])
    assert set(output_doc[0]["pieces"][0]) == set(real[0]["pieces"][0])
    for rec, p in zip(real, parts):
        d = generalized_diameter_function(GeneralizedPolygon(p.vertices, p.bulges))
        assert np.allclose([q["c"] for q in rec["pieces"]], d.pieces[:, 4])


# -- review of issue 12: nearly flat arcs, the zero function, the refusal message ------------------
def _tiny(tmp_path, b):
    f = tmp_path / "tiny.json"
    f.write_text(json.dumps({"parts": [{"name": "t", "vertices": [[0, 0], [1, 0], [0.5, 0.866]], "bulges": [0, b, 0]},
                                       {"name": "square", "vertices": shapes.UNIT_SQUARE}]}))
    return str(f)


@pytest.mark.parametrize("b", [1e-12, 1e-320])
def test_diameter_plan_verify_read_a_cad_bulge_below_tolerance_as_a_straight_edge(tmp_path, capsys, b):
    f = _tiny(tmp_path, b)
    code, out, err = run(["diameter", f], capsys)
    assert code == 0 and err == ""
    rec = json.loads(out)[0]
    assert rec["perimeters"] == pytest.approx([1.0, 0.99997799975799, 0.99997799975799])
    plan = tmp_path / "plan.json"
    code, _, err = run(["plan", f, "--eps", "0.05", "-o", str(plan)], capsys)
    assert code == 0 and "Warning" not in err
    code, out, err = run(["verify", f, str(plan), "--no-tolerances"], capsys)
    assert code == 0 and "Warning" not in err


def test_a_bulge_too_flat_to_compute_is_one_line_naming_the_part_and_edge(tmp_path, capsys):
    code, _, err = run(["diameter", _tiny(tmp_path, 1e-8)], capsys)
    assert code == 2 and len(err.strip().splitlines()) == 1
    assert "part 't'" in err and "bulge 1 (edge 1 to 2)" in err and "write 0" in err


def test_validate_the_zero_function_is_invalid_not_positive_not_a_crash(tmp_path, capsys):
    f = tmp_path / "z.json"
    f.write_text(json.dumps({"pieces": [{"start": 0, "end": math.pi, "l": 0, "alpha": 0, "c": 0}]}))
    code, out, err = run(["validate", str(f)], capsys)
    rec = json.loads(out)
    assert code == 0 and err == "" and rec["valid"] is False and rec["closure"] == 0.0
    assert any(r.startswith("not positive") for r in rec["reasons"])


@pytest.mark.parametrize("cmd", [["minimal"], ["family", "-k", "2"]])
def test_the_refusal_of_arcs_lists_every_command_that_reads_them(arcs_file, capsys, cmd):
    code, _, err = run([*cmd, str(arcs_file)], capsys)
    assert code == 2 and "not supported" in err
    for c in ("diameter", "'plan'", "'verify'", "'orient'"):
        assert c in err
