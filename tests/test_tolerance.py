"""The tolerance policy's helpers."""

import math

import numpy as np

from shapediam import tolerance as tol


def test_mod_pi_maps_near_pi_to_zero():
    assert tol.mod_pi(math.pi) == 0.0
    assert tol.mod_pi(math.pi - tol.ANGLE_TOL / 2) == 0.0
    assert tol.mod_pi(-0.5) == math.pi - 0.5
    np.testing.assert_allclose(tol.mod_pi(np.array([3 * math.pi + 0.25, -math.pi])), [0.25, 0.0], atol=1e-12)


def test_orientation_and_angle_closeness():
    assert tol.orientations_close(0.0, math.pi)
    assert not tol.angles_close(0.0, math.pi)
    assert tol.angles_close(1e-12, 2 * math.pi)


def test_length_tolerance_is_relative():
    assert tol.lengths_close(1e6, 1e6 + 1e-4, scale=1e6)
    assert not tol.lengths_close(1e-4, 1.1e-4, scale=1e-4)
