"""Polygon construction: hull, orientation, degeneracy errors."""

import math

import numpy as np
import pytest
from hypothesis import given

from shapediam import DegenerateGeometryError, GeometryError, Polygon
from tests import shapes
from tests.strategies import convex_polygons


def test_square_is_ccw_without_hull():
    P = Polygon(shapes.UNIT_SQUARE)
    assert P.n == 4 and not P.hull_used
    assert P.area == pytest.approx(1.0)
    assert P.perimeter == pytest.approx(4.0)


def test_clockwise_input_is_reordered_not_hulled():
    P = Polygon(shapes.UNIT_SQUARE[::-1])
    assert not P.hull_used and P.area > 0


def test_interior_and_collinear_points_use_hull():
    P = Polygon([[0, 0], [1, 0], [2, 0], [2, 2], [0, 2], [1, 1]])
    assert P.hull_used and P.n == 4
    np.testing.assert_allclose(sorted(map(tuple, P.vertices)), [(0, 0), (0, 2), (2, 0), (2, 2)])


def test_duplicates_are_dropped():
    P = Polygon([[0, 0], [0, 0], [1, 0], [0, 1]])
    assert P.n == 3 and P.hull_used


@pytest.mark.parametrize("pts", [[[0, 0], [1, 1]], [[0, 0], [1, 1], [2, 2]], [[3, 3]] * 5, [[0, 0], [1, 0], [2, 1e-14]]])
def test_degenerate_inputs_raise(pts):
    with pytest.raises(DegenerateGeometryError):
        Polygon(pts)


@pytest.mark.parametrize("pts", [[[0, 0], [1, math.nan], [0, 1]], [[0, 0], [math.inf, 0], [0, 1]], [[0, 0, 0]], "abc", [[0, "x"]]])
def test_bad_coordinates_raise(pts):
    with pytest.raises(GeometryError):
        Polygon(pts)


def test_vertices_are_read_only():
    P = Polygon(shapes.EQUILATERAL)
    with pytest.raises(ValueError):
        P.vertices[0, 0] = 5.0


@given(convex_polygons())
def test_hull_is_strictly_convex_ccw(P):
    e = P.edges
    nxt = np.roll(e, -1, axis=0)
    cross = e[:, 0] * nxt[:, 1] - e[:, 1] * nxt[:, 0]
    assert np.all(cross > 0)
    assert P.area > 0
    assert np.isclose(Polygon(P.vertices).area, P.area)


def test_far_and_tiny_parts_keep_shape():
    far = Polygon(shapes.FAR_TRIANGLE)
    assert far.n == 3
    assert far.area == pytest.approx(0.4, rel=1e-9)
    tiny = Polygon(shapes.TINY_TRIANGLE)
    assert tiny.area == pytest.approx(0.4e-8, rel=1e-9)
