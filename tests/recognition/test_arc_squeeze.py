"""Squeezing and recognising generalized parts (issue 12, item 4): Gamma with plateaus, constant width, planning."""

import json
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from shapediam.cli import main
from shapediam.errors import GeometryError, InvalidTypeError, ShapediamError
from shapediam.geometry import (GeneralizedPolygon, arc_width_bruteforce, disc, filleted_polygon,
                                generalized_diameter_function, reuleaux_polygon)
from shapediam.recognition.graph import PartLibrary
from shapediam.io import ArcPart, Part
from shapediam.recognition.planning import plan_parts
from shapediam.recognition.arc_squeeze import (ArcTransferFunction, PlateauError, arc_d_equivalent, as_parts, execute_plan,
                                               plateau_mechanics)
from shapediam.recognition.simulate import monte_carlo, squeeze
from shapediam.recognition.squeeze import TransferFunction, transfer_function
from shapediam.tolerance import length_tol, orientations_close
from shapediam.recognition.verify import verify_plan
from tests import shapes
from tests.strategies_arcs import arc_polygons, filleted_polygons, reuleaux_polygons

PI = math.pi
T15 = math.tan(math.pi / 12)
# A vertex at the origin under an arc of radius 1 about it over normals 60..120 degrees, the vertex's own normal
# cone narrower (255..285): d is 1 on a 30 degree plateau and rises on both sides (a valley).
_S3 = math.sqrt(3) / 2
VALLEY = GeneralizedPolygon([[0, 0], [0.5, 0.134], [0.5, _S3], [-0.5, _S3], [-0.5, 0.134]], [0, 0, T15, 0, 0])
# A 50 degree circular sector: the apex against its arc is the widest squeeze (a ridge).
_TH = math.radians(50)
SECTOR = GeneralizedPolygon([[0, 0], [1, 0], [math.cos(_TH), math.sin(_TH)]], [0, math.tan(_TH / 4), 0])


def _far_from(points, phi, gap):
    return np.all(np.abs(np.remainder(np.asarray(points) - phi + PI / 2, PI) - PI / 2) >= gap)


@settings(max_examples=30, deadline=None)
@given(st.one_of(filleted_polygons(), arc_polygons()), st.lists(st.floats(0, PI), min_size=3, max_size=3))
def test_gamma_steps_match_the_brute_force_squeeze(g, phis):
    tf = transfer_function(g)
    assert isinstance(tf, ArcTransferFunction)
    d = tf.d
    ends = np.concatenate([d.maxima, [r["start"] for r in tf.mechanics], [r["end"] for r in tf.mechanics]])
    for phi in phis:
        if not _far_from(ends, phi, 1e-5):  # at a step boundary the descent direction is a rounding question
            continue
        assert orientations_close(squeeze(g, phi), tf(phi), 1e-7)
        z = tf(phi)
        assert abs(tf.sigma(phi) - arc_width_bruteforce(g, [z])[0]) <= length_tol(g.size)
    if tf.kind == "steps":
        # Each resting orientation is a local minimum of the exact support width.
        h = 1e-4
        for z, dz in zip(tf.fixed_points, tf.step_diameters):
            w = arc_width_bruteforce(g, [z - h, z, z + h])
            assert w[0] > w[1] - length_tol(g.size) and w[2] > w[1] - length_tol(g.size)
            assert abs(w[1] - dz) <= length_tol(g.size)


@settings(max_examples=20, deadline=None)
@given(reuleaux_polygons(), st.lists(st.floats(-10, 10), min_size=3, max_size=3))
def test_constant_width_parts_never_turn_and_always_read_their_width(g, phis):
    tf = transfer_function(g)
    d = generalized_diameter_function(g)
    width = float(d(0.0))
    assert tf.kind == "constant" and tf.mechanics[0]["kind"] == "constant" and len(d.minima) == 0
    assert tf.n_steps == 1 and abs(tf.step_diameters[0] - width) <= length_tol(width)
    for phi in phis:
        assert orientations_close(tf(phi), phi, 1e-12)  # the identity
        assert tf.sigma(phi) == tf.step_diameters[0]
        assert orientations_close(squeeze(g, phi), phi, 1e-12)
        assert abs(arc_width_bruteforce(g, [phi])[0] - width) <= length_tol(width)
    with pytest.raises(ValueError):  # the bare polygon class still asks for minima: the dispatch handles them
        TransferFunction(d)


@pytest.mark.parametrize("g, kind, left, right", [(VALLEY, "valley", "wall", "wall"), (SECTOR, "ridge", "drop", "drop")])
def test_plateau_mechanics_and_identity(g, kind, left, right):
    tf = transfer_function(g)
    (r,) = tf.mechanics
    assert (r["kind"], r["left"], r["right"]) == (kind, left, right) and tf.kind == "plateaus"
    h = 1e-3
    w = arc_width_bruteforce(g, [r["start"] - h, r["end"] + h])
    # A wall rises leaving the plateau, a drop falls, by the exact support width.
    assert (w[0] > r["d"]) == (left == "wall") and (w[1] > r["d"]) == (right == "wall")
    inside = np.linspace(r["start"], r["end"], 9)[1:-1]
    assert np.allclose(tf(inside), np.remainder(inside, PI), rtol=0, atol=1e-15)
    assert np.all(tf.sigma(inside) == r["d"])
    for phi in np.linspace(0.013, PI - 0.013, 41):
        if _far_from(np.concatenate([tf.d.maxima, [r["start"], r["end"]]]), phi, 1e-5):
            assert orientations_close(squeeze(g, phi), tf(phi), 1e-7)
    stable = tf.stable()
    assert stable["plateaus"].shape == (1, 2)
    if kind == "valley":  # the steps beside a valley squeeze into its ends
        assert orientations_close(tf(r["start"] - 0.05), r["start"], 1e-12)
        assert orientations_close(tf(r["end"] + 0.05), r["end"], 1e-12)


def test_a_partial_plateau_has_no_finite_states_and_the_planners_say_so():
    with pytest.raises(PlateauError, match="continuum of orientations"):
        transfer_function(SECTOR).fixed_points
    # The graph takes the plateau as a vertex (graph_plateaus) but has no migration for it; the planners plan
    # over atom sets (planning.plateaus, tests/recognition/test_planning_plateaus.py).
    lib = PartLibrary([("sector", SECTOR), ("disc", disc(1))])
    with pytest.raises(PlateauError):
        lib.resolving_set(0, lib.n - 1, 0.02)
    p = plan_parts([Part("sector", SECTOR), Part("disc", disc(1))], 0.01, "suboptimal")
    assert p.extras["plateaus"]["mode"] == "greedy"


@settings(max_examples=15, deadline=None)
@given(reuleaux_polygons(), st.floats(0, 2 * PI))
def test_disc_and_reuleaux_polygons_are_d_equivalent(g, turn):
    w = float(generalized_diameter_function(g)(0.0))
    assert arc_d_equivalent(disc(w / 2, (3.0, -1.0)), g) == [0.0]
    assert arc_d_equivalent(disc(w / 2 * 1.01), g) == []


@settings(max_examples=20, deadline=None)
@given(filleted_polygons(), st.floats(0.1, PI - 0.1))
def test_d_equivalence_finds_the_rotation_and_nothing_else(g, a):
    R = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
    rot = GeneralizedPolygon(g.vertices @ R.T, g.bulges)
    shifts = arc_d_equivalent(g, rot)  # d_rot(phi) = d(phi - a)
    assert shifts and any(orientations_close(t, -a, 1e-9) for t in shifts)
    dg, dr = generalized_diameter_function(g), generalized_diameter_function(rot)
    grid = np.linspace(0, PI, 97)
    for t in shifts:
        assert np.max(np.abs(dr(grid) - dg(grid + t))) <= length_tol(g.size) * 10
    bigger = GeneralizedPolygon(g.vertices * 1.001, g.bulges)
    assert arc_d_equivalent(g, bigger) == []


@pytest.mark.parametrize("planner", ["optimal", "suboptimal", "paper-optimal"])
def test_d_equivalent_parts_share_a_leaf_and_are_reported(planner):
    parts = [Part("disc", disc(1)), Part("reuleaux", reuleaux_polygon(3, 2.0, 0.3)),
             Part("pentagon", reuleaux_polygon(5, 2.0)),
             Part("rect", filleted_polygon([[0, 0], [3, 0], [3, 2], [0, 2]], 0.4))]
    plan = plan_parts(parts, 0.02, planner)
    rep = verify_plan(parts, plan)
    assert rep.correct
    out = plan.to_json()
    reported = {frozenset(r["parts"]) for r in out["sigma_equivalent"]}
    assert {frozenset(("disc", "reuleaux")), frozenset(("disc", "pentagon"))} <= reported
    # Never separated: every leaf holding one of the three constant-width parts holds all three.
    def leaves(n):
        return [n["leaf"]] if "leaf" in n else [x for b in n["branches"] for x in leaves(b["node"])]
    for leaf in leaves(out["root"]):
        assert set(leaf) & {"disc", "reuleaux", "pentagon"} in (set(), {"disc", "reuleaux", "pentagon"})
    assert ("disc", "pentagon", "reuleaux") in rep.shared_leaves


@settings(max_examples=6, deadline=None)
@given(st.lists(filleted_polygons(max_n=6), min_size=3, max_size=5), st.sampled_from(["optimal", "suboptimal"]))
def test_plans_for_filleted_parts_verify(gs, planner):
    parts = [Part(f"F{i}", g) for i, g in enumerate(gs)]
    plan = plan_parts(parts, 1e-3, planner)
    rep = verify_plan(parts, plan, tolerances=False)
    assert rep.correct and rep.n_failures == 0
    res = monte_carlo(parts, plan, trials=3, seed=1)
    for p in parts:  # the simulator (exact arc widths, random start) reaches a leaf naming the part
        assert res["per_part"][p.name] == 1.0


def test_a_wrong_plan_fails_verification():
    parts = [Part("A", filleted_polygon([[0, 0], [3, 0], [3, 2], [0, 2]], 0.3)),
             Part("B", filleted_polygon([[0, 0], [3, 0], [1, 2]], 0.3))]
    plan = plan_parts(parts, 0.01, "suboptimal")
    swapped = plan_parts(parts[::-1], 0.01, "suboptimal")
    other = [Part("A", parts[1].polygon), Part("B", parts[0].polygon)]
    assert verify_plan(parts, plan).correct and not verify_plan(other, plan).correct
    assert verify_plan(parts[::-1], swapped).correct


def test_execute_plan_on_a_generalized_part_follows_the_exact_width():
    parts = [Part("disc", disc(1)), Part("rect", filleted_polygon([[0, 0], [3, 0], [3, 2], [0, 2]], 0.4))]
    plan = plan_parts(parts, 0.02, "suboptimal")
    leaf, trace = execute_plan(parts[1].polygon, plan, rng=3)
    assert leaf == ("rect",) and all(abs(t["reading"] - arc_width_bruteforce(parts[1].polygon, [t["phi"]])[0])
                                     <= 0.02 for t in trace)


def test_bad_input():
    with pytest.raises(InvalidTypeError):
        transfer_function(None)
    with pytest.raises(InvalidTypeError):
        ArcTransferFunction("d")
    from shapediam.recognition.arc_squeeze import squeeze as arc_squeeze

    with pytest.raises(InvalidTypeError):
        arc_squeeze([[0, 0], [1, 0], [0, 1]], 0.0)
    with pytest.raises(InvalidTypeError):
        arc_d_equivalent(disc(1), "x")
    with pytest.raises(InvalidTypeError):
        plateau_mechanics(None)
    with pytest.raises(ShapediamError):
        squeeze(disc(1), math.nan)
    with pytest.raises(GeometryError, match="'bad'"):
        as_parts([ArcPart("bad", ((0, 0), (1, 0), (1, 1)), (0, -0.2, 0))])
    # Polygons take the old path: the exact class, not the generalized one.
    assert type(transfer_function(shapes.RECTANGLE)) is TransferFunction


def _run(argv, capsys):
    code = main(argv)
    out, err = capsys.readouterr()
    return code, out, err


def test_cli_plan_and_verify_read_bulges(tmp_path, capsys):
    f = tmp_path / "parts.json"
    f.write_text(json.dumps({"parts": [{"name": "disc", **shapes.DISC}, {"name": "reuleaux", **shapes.REULEAUX_TRIANGLE},
                                       {"name": "square", **shapes.FILLETED_SQUARE},
                                       {"name": "rect", "vertices": shapes.RECTANGLE}]}))
    plan = tmp_path / "plan.json"
    code, _, err = _run(["plan", str(f), "--eps", "0.01", "-o", str(plan)], capsys)
    assert code == 0, err
    out = json.loads(plan.read_text())
    assert {"disc", "reuleaux", "square"} <= {p for r in out["sigma_equivalent"] for p in r["parts"]}
    code, text, err = _run(["verify", str(f), str(plan), "--no-tolerances"], capsys)
    rep = json.loads(text)
    assert code == 0 and rep["correct"] and ["disc", "reuleaux", "square"] in rep["shared_leaves"]
    # A sector's partial plateau: planned over atom sets (tests/cli/test_cli_plan_plateaus.py).
    f.write_text(json.dumps({"parts": [{"name": "sector", **SECTOR.to_dict("sector")}, {"name": "disc", **shapes.DISC}]}))
    code, _, err = _run(["plan", str(f), "--eps", "0.01"], capsys)
    assert code == 0, err
