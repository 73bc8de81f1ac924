"""The one tolerance policy of shapediam.

Every floating-point comparison in the package goes through this module, so
that "equal", "parallel" and "on a boundary" mean the same thing everywhere.

Policy
------
* Lengths are compared *relative to the size of the part* (its diameter or a
  caller-supplied ``scale``), never absolutely: a part of size 1e-4 and one
  whose coordinates are near 1e6 get the same relative accuracy.
* Orientations are compared absolutely, in radians, modulo pi where the
  quantity is an orientation of a line.
* Where the papers reason exactly (Lemma 1, Lemma 2, the reductions of
  Section 2.1), the checks use sympy rationals and need no tolerance at all.

Constants
---------
REL_TOL : float
    Relative tolerance on lengths and diameters (1e-9): two lengths a, b of a
    part of size s are equal when ``|a - b| <= REL_TOL * s``.
ANGLE_TOL : float
    Absolute tolerance on angles in radians (1e-9). Edges whose orientations
    differ by less are parallel; a transition closer than this to 0 is at 0.
BOUNDARY_MARGIN : float
    How far (radians) a planner keeps a chosen grasp angle from any step
    boundary of a transfer function (1e-6), so that a rotation error of a hair
    cannot change which step is hit.
"""

from __future__ import annotations

import math

import numpy as np

REL_TOL = 1e-9
ANGLE_TOL = 1e-9
BOUNDARY_MARGIN = 1e-6
ARC_ROUNDING = 16 * np.finfo(float).eps
"""Relative rounding of a width computed through an arc's centre (a few ulps; measured 2-4 eps): an arc
whose radius times this passes the length tolerance is too flat to compute with (``geometry.arcs``)."""

__all__ = [
    "REL_TOL",
    "ANGLE_TOL",
    "BOUNDARY_MARGIN",
    "ARC_ROUNDING",
    "length_tol",
    "lengths_close",
    "angles_close",
    "orientations_close",
    "mod_pi",
    "mod_2pi",
    "canonical_orientation",
]


def length_tol(scale: float) -> float:
    """Absolute tolerance for lengths of a part of size ``scale``."""
    return REL_TOL * max(float(scale), np.finfo(float).tiny)


def lengths_close(a, b, scale: float):
    """``|a - b| <= REL_TOL * scale``, elementwise."""
    return np.abs(np.asarray(a, float) - np.asarray(b, float)) <= length_tol(scale)


def angles_close(a, b, tol: float = ANGLE_TOL):
    """Angles equal modulo 2 pi, elementwise."""
    diff = np.remainder(np.asarray(a, float) - np.asarray(b, float) + math.pi, 2 * math.pi) - math.pi
    return np.abs(diff) <= tol


def orientations_close(a, b, tol: float = ANGLE_TOL):
    """Line orientations equal modulo pi, elementwise."""
    diff = np.remainder(np.asarray(a, float) - np.asarray(b, float) + math.pi / 2, math.pi) - math.pi / 2
    return np.abs(diff) <= tol


def mod_pi(phi):
    """Reduce to ``[0, pi)``; values within ANGLE_TOL of pi become 0."""
    r = np.remainder(np.asarray(phi, float), math.pi)
    r = np.where(r >= math.pi - ANGLE_TOL, 0.0, r)
    return r if r.ndim else float(r)


def mod_2pi(phi):
    """Reduce to ``[0, 2 pi)``; values within ANGLE_TOL of 2 pi become 0."""
    r = np.remainder(np.asarray(phi, float), 2 * math.pi)
    r = np.where(r >= 2 * math.pi - ANGLE_TOL, 0.0, r)
    return r if r.ndim else float(r)


def canonical_orientation(phi) -> float:
    """One orientation in ``[0, pi)`` as a Python float (what files report)."""
    return float(mod_pi(float(phi)))
