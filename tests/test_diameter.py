"""Exact diameter functions against brute-force widths and known shapes."""

import math

import numpy as np
import pytest
from hypothesis import given

from shapediam import Polygon, diameter_function, width_bruteforce
from shapediam.tolerance import REL_TOL
from tests import shapes
from tests.strategies import convex_polygons

ANGLES = np.linspace(-2 * math.pi, 2 * math.pi, 4001)


@pytest.mark.parametrize("name", sorted(shapes.ALL))
def test_exact_pieces_match_bruteforce(name):
    P = Polygon(shapes.ALL[name])
    d = diameter_function(P)
    err = np.max(np.abs(d(ANGLES) - width_bruteforce(P.vertices, ANGLES)))
    assert err <= 10 * REL_TOL * P.size


@given(convex_polygons())
def test_pieces_match_bruteforce_random(P):
    d = diameter_function(P)
    x = np.random.default_rng(0).uniform(0, 2 * math.pi, 3000)
    assert np.max(np.abs(d(x) - width_bruteforce(P.vertices, x))) <= 10 * REL_TOL * P.size


def test_rectangle_minima_and_maxima():
    d = diameter_function(Polygon(shapes.RECTANGLE))
    np.testing.assert_allclose(d.transitions, [0, math.pi / 2], atol=1e-12)
    np.testing.assert_allclose(d.minima, [0, math.pi / 2], atol=1e-12)
    assert d.k == 0
    np.testing.assert_allclose(d.perimeters, [4, 2])
    np.testing.assert_allclose(d(np.array([0, math.pi / 2])), [1, 2])
    np.testing.assert_allclose(d.maxima_values, [math.sqrt(5)] * 2)


def test_obtuse_triangle_has_one_minimum_two_kinks():
    d = diameter_function(Polygon(shapes.OBTUSE))
    assert (d.m, d.k) == (1, 2)
    np.testing.assert_allclose(d.minima, [0.0], atol=1e-12)


def test_right_angle_gives_kinks_not_minima():
    d = diameter_function(Polygon(shapes.RIGHT_ISOSCELES))
    assert (d.m, d.k) == (1, 2)
    np.testing.assert_allclose(d.minima, [3 * math.pi / 4])


def test_spec_pieces_cover_period():
    d = diameter_function(Polygon(shapes.QUADRILATERAL))
    p = d.pieces
    assert p[0, 0] == 0.0 and p[-1, 1] == pytest.approx(math.pi)
    np.testing.assert_allclose(p[1:, 0], p[:-1, 1])
    for s, e, l, a in p:
        x = np.linspace(s, e, 7, endpoint=False)
        np.testing.assert_allclose(l * np.cos(x + a), d(x), rtol=1e-12, atol=1e-12)


@given(convex_polygons())
def test_slope_jumps_equal_edge_perimeters(P):
    d = diameter_function(P)
    np.testing.assert_allclose(d.slope_jumps, d.perimeters, atol=1e-8 * P.size)
