"""The verifier on parts with a partial plateau (orientation sets: shapediam.recognition.intervals), constant width."""

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from shapediam.geometry import GeneralizedPolygon, disc, filleted_polygon, reuleaux_polygon
from shapediam.io import Part
from shapediam.recognition.arc_squeeze import execute_plan
from shapediam.recognition.plan import GraspNode, Leaf, Plan
from shapediam.recognition.squeeze import transfer_function
from shapediam.recognition.verify import ROTATION_RESOLUTION, verify_plan
from shapediam.tolerance import ANGLE_TOL
from tests import shapes

PI = math.pi
SECTOR = GeneralizedPolygon(**shapes.CIRCULAR_SECTOR)  # 50 degrees, radius 1: plateau [90, 140] degrees, width 1
TRIANGLE = filleted_polygon(shapes.EQUILATERAL, 0.2)  # every stable width: the height less 0.2 (the apex fillet)
PARTS = [Part("sector", SECTOR), Part("square", shapes.UNIT_SQUARE), Part("triangle", TRIANGLE)]
W_SECTOR = math.sin(math.radians(50))  # a jaw on a straight edge, the other at the far end of the arc
PLATEAU = (PI / 2, PI / 2 + math.radians(50))


def _within(phi, interval):  # modulo pi: an initial interval may pass pi
    return (phi - interval[0] + 1e-9) % PI - 1e-9 <= interval[1] - interval[0] + 1e-9


def _plan(x: float, orientations=None) -> Plan:
    # The sector's plateau reads 1, as the square does: a second grasp, rotated by x, must tell them apart.
    second = GraspNode(x, ((W_SECTOR, Leaf(("sector",), orientations)), (1.0, Leaf(("square",)))))
    root = GraspNode(0.0, ((W_SECTOR, Leaf(("sector",))), (1.0, second), (1.532, Leaf(("triangle",)))))
    return Plan(0.01, "hand", ("sector", "square", "triangle"), root)


def test_the_sector_reads_what_the_plan_assumes():
    tf = transfer_function(SECTOR)
    assert tf.kind == "plateaus"
    (r,) = tf.mechanics
    assert (r["start"], r["end"]) == pytest.approx(PLATEAU, abs=1e-12) and r["d"] == pytest.approx(1.0, abs=1e-12)
    assert set(np.round(tf.intervals[3], 12)) == {round(W_SECTOR, 12), 1.0}
    assert np.allclose(transfer_function(TRIANGLE).step_diameters, math.sqrt(3) - 0.2, atol=1e-9)


def test_a_hand_plan_for_a_sector_a_square_and_a_filleted_triangle_verifies():
    rep = verify_plan(PARTS, _plan(PI / 2), tolerances=True)
    assert rep.correct and rep.n_failures == 0 and rep.max_grasps == 2
    # A uniform start lands on the plateau with probability 50/180, and only then is a second grasp needed.
    assert rep.mean_grasps == pytest.approx((1 + 50 / 180 + 2 + 1) / 3, abs=1e-12)
    # The rotated plateau [pi, pi + 50 deg] ends 25 degrees from the step start at 25 degrees; the square's 45.
    assert rep.rotation_margin == pytest.approx(math.radians(25), abs=1e-12)
    # Past 40 degrees of error the plateau's lower end rotates back onto the plateau, which reads 1 (the square).
    assert math.radians(40) - ROTATION_RESOLUTION <= rep.rotation_tolerance <= math.radians(40)
    assert rep.noise_tolerance == pytest.approx((1.0 - W_SECTOR) / 2, rel=1e-5)
    below = verify_plan(PARTS, _plan(PI / 2), rotation_error=math.radians(40) - 1e-4)
    above = verify_plan(PARTS, _plan(PI / 2), rotation_error=math.radians(40) + 1e-4)
    assert below.correct and not above.correct


def test_a_wrong_plan_fails_with_the_plateau_in_its_trace():
    rep = verify_plan(PARTS, _plan(0.2))  # the rotated plateau still meets the plateau: it reads 1, like the square
    assert not rep.correct and rep.n_failures == 1
    (f,) = rep.failures
    assert f.part == "sector" and f.reached == ("square",) and f.reason == "wrong leaf"
    assert f.initial_interval == pytest.approx(PLATEAU, abs=1e-12)
    assert [t["grasp"] for t in f.trace] == [0.0, 0.2]
    assert f.trace[1]["phi_interval"] == pytest.approx([PI / 2 + 0.2, PLATEAU[1]], abs=1e-12)
    assert f.to_json()["readings"] == [1.0, 1.0]


@pytest.mark.parametrize("x, ok", [(PI / 2, True), (0.2, False), (1.2, True), (2.6, False)])
def test_the_verdict_agrees_with_the_brute_force_simulator(x, ok):
    plan = _plan(x)
    rep = verify_plan(PARTS, plan)
    assert rep.correct == ok
    rng = np.random.default_rng(7)
    wrong = []
    for phi0 in rng.uniform(0, PI, 40):
        leaf, _ = execute_plan(SECTOR, plan, phi0=float(phi0), rng=int(rng.integers(1 << 30)))
        if leaf != ("sector",):
            wrong.append(float(phi0))
    assert bool(wrong) != ok
    # Every simulated failure starts in an initial interval the verifier reports.
    for phi0 in wrong:
        assert any(_within(phi0, f.initial_interval) for f in rep.failures)
    for P in PARTS[1:]:  # the polygon-like parts never fail
        for seed in range(5):
            g = P.polygon if isinstance(P.polygon, GeneralizedPolygon) else GeneralizedPolygon(P.polygon)
            assert execute_plan(g, plan, rng=seed)[0] == (P.name,)


def test_rotation_errors_the_verifier_allows_the_simulator_survives():
    plan = _plan(PI / 2)
    tol = verify_plan(PARTS, plan, tolerances=True).rotation_tolerance
    for seed in range(12):
        leaf, _ = execute_plan(SECTOR, plan, rotation_error=0.95 * tol, rng=seed)
        assert leaf == ("sector",)


def test_leaf_orientations_of_a_set_are_wrong_unless_it_is_one_point():
    tf = transfer_function(SECTOR)
    # After the second grasp the sector rests at 0 or at 50 degrees (points): listing both is right.
    good = verify_plan(PARTS, _plan(PI / 2, (("sector", 0.0), ("sector", math.radians(50)))))
    assert good.correct and good.orientations_correct is True
    part = verify_plan(PARTS, _plan(PI / 2, (("sector", 0.0),)))
    assert part.orientations_correct is False
    assert {round(f.trace[-1]["phi"], 9) for f in part.orientation_failures} == {round(math.radians(50), 9)}
    # A leaf reached on the plateau itself knows the orientation only up to an interval.
    root = GraspNode(0.0, ((W_SECTOR, Leaf(("sector",))),
                           (1.0, Leaf(("sector", "square"), (("sector", PI / 2), ("square", 0.0)))),
                           (1.532, Leaf(("triangle",)))))
    rep = verify_plan(PARTS, Plan(0.01, "hand", ("sector", "square", "triangle"), root), check_shared=False)
    assert rep.correct and rep.orientations_correct is False
    assert any("known only to lie in" in f.reason for f in rep.orientation_failures)
    assert tf.kind == "plateaus"


def test_shared_leaves_with_a_plateau_part_need_sigma_equivalence():
    turned = GeneralizedPolygon(SECTOR.vertices @ np.array([[0.6, 0.8], [-0.8, 0.6]]) + 5.0, SECTOR.bulges)
    parts = [Part("sector", SECTOR), Part("turned", turned), Part("triangle", TRIANGLE)]
    root = GraspNode(0.0, ((W_SECTOR, Leaf(("sector", "turned"))), (1.0, Leaf(("sector", "turned"))),
                           (1.532, Leaf(("triangle",)))))
    rep = verify_plan(parts, Plan(0.01, "hand", ("sector", "turned", "triangle"), root))
    assert rep.correct and rep.shared_leaves == [("sector", "turned")]
    root = GraspNode(0.0, ((W_SECTOR, Leaf(("sector", "square"))), (1.0, Leaf(("sector", "square"))),
                           (1.532, Leaf(("triangle",)))))
    rep = verify_plan(PARTS, Plan(0.01, "hand", ("sector", "square", "triangle"), root))
    assert not rep.correct and "not sigma-equivalent" in rep.failures[-1].reason


def test_constant_width_parts_have_no_step_boundary_so_the_margin_is_the_full_range():
    parts = [Part("disc", disc(1.0)), Part("reuleaux", reuleaux_polygon(3, 2.0))]
    root = GraspNode(0.0, ((2.0, GraspNode(0.1, ((2.0, Leaf(("disc", "reuleaux"))),))),))
    rep = verify_plan(parts, Plan(0.01, "hand", ("disc", "reuleaux"), root), tolerances=True)
    assert rep.correct and rep.rotation_margin == PI / 2 and rep.rotation_tolerance == PI / 2
    # Beside a part with boundaries the margin is that part's alone (no made-up boundary at 0 for the disc).
    rect = filleted_polygon([[0, 0], [3, 0], [3, 2], [0, 2]], 0.4)
    tf = transfer_function(rect)
    x = 0.1
    z = [float(v) for v in tf.fixed_points]
    want = min(min(abs((zz + x - b + PI / 2) % PI - PI / 2) for b in tf.boundaries) for zz in z)
    branches = tuple((float(d), Leaf(("disc", "rect"))) for d in sorted({2.0, *map(float, tf.step_diameters)}))
    root = GraspNode(0.0, tuple((d, GraspNode(x, branches)) for d, _ in branches))
    rep = verify_plan([Part("disc", disc(1.0)), Part("rect", rect)], Plan(0.01, "hand", ("disc", "rect"), root),
                      check_shared=False)
    assert rep.rotation_margin == pytest.approx(want, abs=1e-12) and want > x + ANGLE_TOL


@settings(max_examples=8, deadline=None)
@given(st.floats(math.radians(35), math.radians(140)), st.floats(0.02, 0.2), st.floats(0, PI), st.integers(0, 2**16))
def test_random_filleted_sector_plans_agree_with_the_simulator(angle, share, x, seed):
    # A filleted sector of radius 1 against a unit square: the plateau reads 1 as the square does, so a second
    # grasp at a random x must separate them; the verdict must match the brute-force squeeze.
    assume(angle - 2 * math.atan2(share, math.sqrt((1 - share) ** 2 - share ** 2)) > 0.2)
    g = GeneralizedPolygon(**shapes.filleted_sector(angle, 1.0, share, turn=seed % 7))
    tf = transfer_function(g)
    assume(tf.kind == "plateaus")
    reads = sorted({float(v) for v in tf.intervals[3]})
    off = [v for v in reads if abs(v - 1.0) > 0.05]
    assume(len(off) == len(reads) - 1)  # only the plateau reads like the square
    second = GraspNode(x, tuple((v, Leaf(("sector",))) for v in off) + ((1.0, Leaf(("square",))),))
    root = GraspNode(0.0, tuple((v, Leaf(("sector",))) for v in off) + ((1.0, second),))
    plan = Plan(0.01, "hand", ("sector", "square"), root)
    parts = [Part("sector", g), Part("square", shapes.UNIT_SQUARE)]
    rep = verify_plan(parts, plan)
    rng = np.random.default_rng(seed)
    for phi0 in rng.uniform(0, PI, 12):
        leaf, _ = execute_plan(g, plan, phi0=float(phi0), rng=seed)
        if leaf != ("sector",):
            assert not rep.correct
            assert any(_within(phi0, f.initial_interval) for f in rep.failures)
    if rep.correct:
        assert rep.rotation_tolerance is None and rep.rotation_margin > 0
