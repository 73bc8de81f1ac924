"""Table 1's duality and Theorem 1 (push-pull grasps) of Canny & Paulos, Section 6."""

import math

import numpy as np
import pytest
from hypothesis import given, settings

from shapediam import Polygon
from shapediam.probing.displacement import displacement_polytope
from shapediam.probing.dual import (
    dual_plane_distance,
    dual_point_of_plane,
    dual_points,
    dual_polytope,
    gamma_by_duality,
    gamma_by_grasp,
    gamma_direct,
    grasp_quality,
    grasp_quality_bruteforce,
    push_pull_wrenches,
    resisted_wrench,
)
from shapediam.probing.placement import initial_probes
from tests import shapes
from tests.strategies import convex_polygons

EPS = 1e-3


def test_point_plane_distances_are_reciprocal():
    r = np.array([0.3, -1.2, 2.0])
    assert dual_plane_distance(r) == pytest.approx(1 / np.linalg.norm(r))
    assert np.allclose(dual_point_of_plane(r, 2.0), r / 2)


def test_dual_points_are_normals_and_torques_over_2eps():
    """Bound(h_k)^D = (n_x, n_y, p_perp . n) / (2 eps): the paper's (n_x, n_y, p_perp) is this at 2 eps = 1."""
    P = Polygon(shapes.QUADRILATERAL)
    pr = initial_probes(P, 0.05).probes
    d = dual_points(pr, EPS)
    q = pr.points - pr.centroid
    tau = q[:, 0] * pr.normals[:, 1] - q[:, 1] * pr.normals[:, 0]
    expect = np.column_stack([pr.normals, tau / pr.radius]) / (2 * EPS)
    assert np.allclose(d[: len(pr)], expect) and np.allclose(d[len(pr):], -expect)
    # Each dual point is on the dual side of its bounding plane: the plane a.u = 2 eps.
    assert np.allclose(d[: len(pr)] * (2 * EPS), pr.rows)


@given(convex_polygons(max_n=9))
@settings(max_examples=30)
def test_gamma_is_one_over_dual_inradius(P):
    pr = initial_probes(P, 0.01 * P.size).probes
    if not displacement_polytope(pr, EPS).bounded:
        assert dual_polytope(pr, EPS).inradius == 0.0
        return
    direct = gamma_direct(pr, EPS)
    assert gamma_by_duality(pr, EPS) == pytest.approx(direct, rel=1e-8)
    # Theorem 1: the same number is 2 eps over the push-pull grasp quality of fingers at the probe points.
    assert gamma_by_grasp(pr, EPS) == pytest.approx(direct, rel=1e-8)


def test_grasp_quality_two_ways_and_finger_force_lp():
    P = Polygon(shapes.TRAPEZOID)
    pr = initial_probes(P, 0.05).probes
    W = push_pull_wrenches(pr)
    g = grasp_quality(W)
    gb, facet = grasp_quality_bruteforce(W)
    assert gb == pytest.approx(g, rel=1e-9)
    S = displacement_polytope(pr, EPS)
    # The weakest wrench direction is the direction of the adversary's displacement Gamma(S).
    u = S.farthest.point
    assert abs(facet @ u / np.linalg.norm(u)) == pytest.approx(1.0, abs=1e-7)
    assert resisted_wrench(W, u) == pytest.approx(g, rel=1e-6)
    assert 2 * EPS / resisted_wrench(W, u) == pytest.approx(S.gamma, rel=1e-6)
    for d in np.random.default_rng(0).normal(size=(10, 3)):
        assert resisted_wrench(W, d) >= g * (1 - 1e-6)


def test_best_probe_placement_is_best_grasp():
    """Theorem 1: over candidate 4-probe placements the ranking by Gamma is the reverse ranking by grasp quality."""
    P = Polygon(shapes.QUADRILATERAL)
    pr = initial_probes(P, 0.05).probes
    rng = np.random.default_rng(5)
    gam, gq = [], []
    for _ in range(30):
        sub = pr.subset(np.sort(rng.choice(len(pr), 4, replace=False)))
        gam.append(displacement_polytope(sub, EPS).gamma)
        gq.append(grasp_quality(push_pull_wrenches(sub)))
    gam, gq = np.array(gam), np.array(gq)
    fin = np.isfinite(gam)
    assert np.allclose(gam[fin] * gq[fin], 2 * EPS, rtol=1e-8)
    assert np.all(gq[~fin] < 1e-9)
    assert np.argmin(gam) == np.argmax(gq)


def test_unbounded_has_zero_grasp_quality():
    pr = initial_probes(Polygon([[0, 0], [10, 0], [10, 0.05], [0, 0.05]]), 0.05).probes
    assert grasp_quality(push_pull_wrenches(pr)) == 0.0
    assert gamma_by_grasp(pr, EPS) == math.inf and dual_polytope(pr, EPS).gamma == math.inf
