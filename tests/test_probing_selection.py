"""Choosing few probes (Canny & Paulos Section 7, Theorem 2)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings

from shapediam import Polygon
from shapediam.errors import InvalidInputError
from shapediam.probing.displacement import displacement_polytope
from shapediam.probing.placement import grid_probes, initial_probes, scanning_array
from shapediam.probing.selection import (
    CoverProblem,
    best_subset_exhaustive,
    best_subset_of_size,
    bronnimann_goodrich,
    exact_milp,
    exhaustive_minimum,
    greedy_deepest_cut,
    lp_lower_bound,
    select_probes,
)
from tests import shapes
from tests.strategies import convex_polygons

EPS = 1e-3


def problem_for(P, slack=0.1, sigma_frac=0.01):
    pr = initial_probes(P, sigma_frac * P.size).probes
    S = displacement_polytope(pr, EPS)
    return pr, CoverProblem(pr, EPS, (1 + slack) * S.gamma), S.gamma


def recheck(pr, sel):
    return displacement_polytope(pr.subset(sel.indices), EPS).gamma


@given(convex_polygons(min_n=4, max_n=8, parallel_edges=False))
@settings(max_examples=12)
def test_every_method_is_feasible_and_within_2x_of_milp(P):
    pr, prob, g0 = problem_for(P, slack=0.02)
    milp, dirs = exact_milp(prob, time_limit=30)
    assert milp.optimal
    lp, lb = lp_lower_bound(prob, dirs)
    assert lb <= milp.count
    for sel in (bronnimann_goodrich(prob, seed=1), greedy_deepest_cut(prob),
                bronnimann_goodrich(prob, seed=1, paired=False)):
        assert sel.feasible
        g = recheck(pr, sel)
        assert g == pytest.approx(sel.gamma, rel=1e-12) and g <= 1.02 * g0 * (1 + 1e-6)
        assert milp.count <= sel.count <= 2 * milp.count


def test_milp_is_the_true_minimum():
    P = Polygon(shapes.QUADRILATERAL)
    pr, prob, g0 = problem_for(P, slack=0.01, sigma_frac=0.02)
    milp, _ = exact_milp(prob)
    ex = exhaustive_minimum(pr, EPS, prob.target)
    assert milp.optimal and milp.count == ex.count


def test_target_below_full_set_is_refused():
    pr, prob, g0 = problem_for(Polygon(shapes.HOUSE))
    with pytest.raises(InvalidInputError):
        CoverProblem(pr, EPS, 0.99 * g0)


def test_selection_does_not_depend_on_eps():
    """Section 5: the optimisation is independent of eps, a pure scale."""
    P = Polygon(shapes.HOUSE)
    pr = initial_probes(P, 0.02).probes
    a = select_probes(pr, EPS, 1.05 * displacement_polytope(pr, EPS).gamma, seed=2)
    b = select_probes(pr, 3 * EPS, 1.05 * displacement_polytope(pr, 3 * EPS).gamma, seed=2)
    assert np.array_equal(a.indices, b.indices)
    assert b.gamma == pytest.approx(3 * a.gamma)


def test_scanning_array_all_or_none():
    P = Polygon(shapes.HOUSE)
    pr, _ = scanning_array(P, 0.005, 0.3, 10)
    g0 = displacement_polytope(pr, EPS).gamma
    prob = CoverProblem(pr, EPS, 1.1 * g0)
    for sel in (bronnimann_goodrich(prob), greedy_deepest_cut(prob), exact_milp(prob)[0]):
        assert sel.feasible
        chosen = set(sel.indices.tolist())
        for g in sel.groups:
            assert set(np.flatnonzero(pr.groups == g).tolist()) <= chosen
        assert len(sel.indices) == 2 * sel.count


def test_best_of_size_against_exhaustive():
    P = Polygon(shapes.QUADRILATERAL)
    pr = initial_probes(P, 0.05).probes
    for k in (3, 4, 5):
        ex = best_subset_exhaustive(pr, EPS, k)
        found = best_subset_of_size(pr, EPS, k)
        assert found.count == k
        assert found.gamma >= ex.gamma * (1 - 1e-9)
        assert found.gamma <= 1.1 * ex.gamma


def test_end_probes_do_not_contain_the_best_k_placement_on_a_quadrilateral():
    """Differs from 4.2: for a fixed number of probes, interior positions can beat every end-probe subset.

    (With all end probes present interior probes are redundant -- see
    test_probing_displacement.py::test_interior_probes_are_redundant -- but the
    best k-subset need not consist of end probes.)
    """
    P = Polygon(shapes.QUADRILATERAL)
    ends = initial_probes(P, 0.02).probes
    grid = grid_probes(P, 0.02, 4)
    e = best_subset_exhaustive(ends, EPS, 3).gamma
    g = best_subset_exhaustive(grid, EPS, 3).gamma
    assert g < e * (1 - 1e-3), (e, g)
    # The triangle: the best 5 probes use a mid-edge probe and beat every 5 of the 6 end probes by 12%.
    T = Polygon(shapes.EQUILATERAL)
    e5 = best_subset_exhaustive(initial_probes(T, 0.02).probes, EPS, 5)
    g5 = best_subset_exhaustive(grid_probes(T, 0.02, 6), EPS, 5)
    assert g5.gamma < 0.9 * e5.gamma


@given(convex_polygons(min_n=3, max_n=5))
@settings(max_examples=10)
def test_milp_equals_exhaustive_minimum(P):
    pr = initial_probes(P, 0.01 * P.size).probes
    S = displacement_polytope(pr, EPS)
    if not S.bounded:
        return
    prob = CoverProblem(pr, EPS, 1.01 * S.gamma)
    milp, _ = exact_milp(prob)
    assert milp.optimal and milp.count == exhaustive_minimum(pr, EPS, prob.target).count
