"""Exact diameter functions of generalized polygons (Rao & Goldberg, Section 4).

With both jaws on features ``a`` (at normal ``nu = phi + pi/2``) and ``b`` (at
``nu + pi``) of a :class:`~shapediam.geometry.arcs.GeneralizedPolygon`, the
support identity ``h(u) = <p_k, u> + r_k`` gives

    ``d(phi) = <p_a - p_b, u(phi)> + r_a + r_b = l cos(phi + alpha) + c``,

with ``l = |p_a - p_b|``, ``alpha = atan2(q_x, q_y)`` as for polygons
(Section 1.2 of [1]_) and ``c`` the sum of the radii of the arcs touching the
jaws. ``l = 0`` (both jaws on arcs about one centre) is a *plateau*: ``d`` is
flat there. Transitions are the orientations where a jaw passes from one
feature to the next; :func:`generalized_diameter_function` merges the two
jaws' sorted runs of feature starts (rotating calipers) in O(n).

On every piece ``d + d'' = c``, and at a transition ``d'`` jumps by the total
length of the segments of that orientation: the measure of Theorem 1's analog
(:mod:`shapediam.shape.generalized`).

References
----------
.. [1] A. S. Rao and K. Y. Goldberg, "Shape from Diameter", 1993.
"""

from __future__ import annotations

import math
from functools import cached_property

import numpy as np

from shapediam.errors import InvalidInputError, InvalidTypeError
from shapediam.tolerance import ANGLE_TOL, length_tol, mod_2pi
from shapediam.geometry.arcs import GeneralizedPolygon

__all__ = ["GeneralizedDiameterFunction", "generalized_diameter_function", "arc_width_bruteforce"]

PI = math.pi
TWO_PI = 2 * PI


def _ro(a, dtype=float) -> np.ndarray:
    a = np.array(a, dtype=dtype)
    a.setflags(write=False)
    return a


class GeneralizedDiameterFunction:
    """``d(phi) = l_j cos(phi + alpha_j) + c_j`` on ``[transitions[j], transitions[j+1])``, exactly.

    Parameters
    ----------
    transitions : (Z,) float
        Strictly increasing in ``[0, pi)``; the last piece wraps to ``transitions[0] + pi``.
    l, alpha, c : (Z,) float
        ``l >= 0`` (0 on a plateau, where ``alpha`` is 0), ``c >= 0``.
    part : GeneralizedPolygon, optional

    Notes
    -----
    The interface of :class:`shapediam.geometry.diameter.DiameterFunction` that the
    squeeze transfer function reads (``minima``, ``maxima``, ``scale``,
    ``__call__``) is kept, so that :mod:`shapediam.recognition.squeeze` can take this
    function once plateaus are handled there. Critical points are classified
    on crest and trough phases with ANGLE_TOL, as for polygons; unlike a
    polygon's, a generalized piece can hold a minimum (a trough, where
    ``c > l``: a lens squeezed across its thin direction).
    """

    def __init__(self, transitions, l, alpha, c, part: GeneralizedPolygon | None = None):
        from shapediam.checks import array

        phi = array("transitions", transitions, ndim=1, min_len=1)
        l = array("l", l, shape=phi.shape)
        alpha = array("alpha", alpha, shape=phi.shape)
        c = array("c", c, shape=phi.shape)
        if np.any(np.diff(phi) <= 0) or phi[0] < 0 or phi[-1] >= PI:
            raise InvalidInputError("transitions must increase strictly within [0, pi)")
        if np.any(l < 0) or np.any(c < 0):
            raise InvalidInputError("every amplitude l_j and every radius sum c_j must be non-negative")
        if np.any(l + c <= 0):
            raise InvalidInputError("every piece must be positive somewhere (l_j + c_j > 0)")
        if part is not None and not isinstance(part, GeneralizedPolygon):
            raise InvalidTypeError(f"part must be a GeneralizedPolygon or None, got {type(part).__name__}")
        alpha = np.where(l == 0, 0.0, mod_2pi(alpha))
        for name, value in (("_phi", phi), ("_l", l), ("_alpha", alpha), ("_c", c)):
            object.__setattr__(self, name, _ro(value))
        object.__setattr__(self, "part", part)

    def __setattr__(self, name, value):
        raise AttributeError(f"GeneralizedDiameterFunction is immutable: cannot set {name!r}")

    @property
    def transitions(self) -> np.ndarray:
        return self._phi

    @property
    def l(self) -> np.ndarray:
        return self._l

    @property
    def alpha(self) -> np.ndarray:
        return self._alpha

    @property
    def c(self) -> np.ndarray:
        """Sum of the radii of the arcs on the two jaws, per piece, ``(Z,)`` float."""
        return self._c

    @property
    def Z(self) -> int:
        return len(self._phi)

    @cached_property
    def ends(self) -> np.ndarray:
        return _ro(np.append(self._phi[1:], self._phi[0] + PI))

    @cached_property
    def scale(self) -> float:
        """Largest ``l + c``: at least the part's diameter's order, the length scale of tolerances."""
        return float(np.max(self._l + self._c))

    # -- evaluation ------------------------------------------------------------------------
    def piece_index(self, phi) -> np.ndarray:
        x = np.remainder(np.asarray(phi, float), PI)
        j = np.searchsorted(self._phi, x, side="right") - 1
        return np.where(j < 0, self.Z - 1, j)

    def _phase(self, x, j):
        # Piece j's formula holds on [phi_j, phi_j + ...); cos(. + k pi) = (-1)^k cos(.), so angles
        # a whole number k of periods away get k pi added to the phase (as DiameterFunction does).
        return x + self._alpha[j] - PI * np.floor((x - self._phi[j]) / PI)

    def __call__(self, phi):
        """``d(phi)``, vectorised over any finite angles (period pi); ``()`` or ``(k,)`` float."""
        from shapediam.checks import array

        x = array("phi", phi)
        j = self.piece_index(x)
        v = self._l[j] * np.cos(self._phase(x, j)) + self._c[j]
        return v if v.ndim else float(v)

    def derivative(self, phi):
        """``d'(phi)`` (right derivative at transitions)."""
        from shapediam.checks import array

        x = array("phi", phi)
        j = self.piece_index(x)
        v = -self._l[j] * np.sin(self._phase(x, j))
        return v if v.ndim else float(v)

    @cached_property
    def _one_sided(self):
        """Phases and slopes just after (right) and just before (left) each transition."""
        phi, l, a = self._phi, self._l, self._alpha
        prev = np.roll(np.arange(self.Z), 1)
        at = phi.copy()
        at[0] += PI
        x_right = phi + a
        x_left = at + a[prev]
        wrap = lambda x: x - TWO_PI * np.ceil((x - PI) / TWO_PI)  # noqa: E731 - to (-pi, pi]
        return wrap(x_left), wrap(x_right), prev

    @cached_property
    def slope_jumps(self) -> np.ndarray:
        """``d'(phi_j+) - d'(phi_j-)``: the summed length of the segments of orientation ``phi_j``, ``(Z,)``.

        A sum of lengths (Lemma 2's ``t``), so never negative: a value below 0
        by at most ``length_tol(scale)`` is rounding and is 0.
        """
        x_left, x_right, prev = self._one_sided
        J = -self._l * np.sin(x_right) + self._l[prev] * np.sin(x_left)
        return _ro(np.where((J < 0) & (J >= -length_tol(self.scale)), 0.0, J) + 0.0)  # no -0.0

    @cached_property
    def value_jumps(self) -> np.ndarray:
        """``d(phi_j+) - d(phi_j-)``: 0 for a width function (it is continuous), ``(Z,)``."""
        x_left, x_right, prev = self._one_sided
        return _ro(self._l * np.cos(x_right) + self._c - self._l[prev] * np.cos(x_left) - self._c[prev])

    @staticmethod
    def _sign_after(x, l):
        # Sign of d' just after phase x: -sin(x), and at a crest (x ~ 0) falling, at a trough rising.
        s = np.where(np.abs(np.sin(x)) <= ANGLE_TOL, np.where(np.cos(x) > 0, -1, 1), np.sign(-np.sin(x)))
        return np.where(l == 0, 0, s).astype(int)

    @staticmethod
    def _sign_before(x, l):
        s = np.where(np.abs(np.sin(x)) <= ANGLE_TOL, np.where(np.cos(x) > 0, 1, -1), np.sign(-np.sin(x)))
        return np.where(l == 0, 0, s).astype(int)

    @cached_property
    def _transition_kind(self) -> np.ndarray:
        # +1 maximum, -1 minimum, 0 neither (a kink, or the edge of a plateau).
        x_left, x_right, prev = self._one_sided
        before = self._sign_before(x_left, self._l[prev])
        after = self._sign_after(x_right, self._l)
        kind = np.zeros(self.Z, int)
        kind[(before < 0) & (after > 0)] = -1
        kind[(before > 0) & (after < 0)] = 1
        return kind

    @cached_property
    def _interior(self):
        """Crests (phase 0) and troughs (phase pi) strictly inside pieces, ANGLE_TOL from both ends."""
        s, e, l, a = self._phi, self.ends, self._l, self._alpha
        out = {}
        for name, target in (("max", 0.0), ("min", PI)):
            # The crest/trough of piece j at phi = target - alpha (mod 2 pi), moved after its start.
            at = s + np.remainder(target - a - s, TWO_PI)
            inside = (l > 0) & (at > s + ANGLE_TOL) & (at < e - ANGLE_TOL)
            out[name] = np.remainder(at[inside], PI)
        return out

    def _sorted(self, at):
        at = np.where(at >= PI - ANGLE_TOL, 0.0, at)
        return _ro(np.sort(at))

    @cached_property
    def minima(self) -> np.ndarray:
        """Isolated local minima in ``[0, pi)`` (at transitions or troughs), sorted, ``(m,)`` float."""
        return self._sorted(np.concatenate([self._phi[self._transition_kind == -1], self._interior["min"]]))

    @cached_property
    def maxima(self) -> np.ndarray:
        """Isolated local maxima in ``[0, pi)``, sorted, ``(m,)`` float."""
        return self._sorted(np.concatenate([self._phi[self._transition_kind == 1], self._interior["max"]]))

    @cached_property
    def kinks(self) -> np.ndarray:
        """Transitions where the slope jumps but ``d`` has no extremum, ``(k,)`` float.

        A transition between two arcs that meet tangentially (the two half-circles
        of a disc) has no segment of its orientation, so ``d'`` is continuous there:
        it is a transition of the pieces, not a kink of ``d``.
        """
        kink = (self._transition_kind == 0) & (np.abs(self.slope_jumps) > length_tol(self.scale))
        return _ro(self._phi[kink])

    @cached_property
    def minima_values(self) -> np.ndarray:
        return _ro(self(self.minima)) if len(self.minima) else _ro([])

    @cached_property
    def maxima_values(self) -> np.ndarray:
        return _ro(self(self.maxima)) if len(self.maxima) else _ro([])

    @property
    def m(self) -> int:
        return len(self.minima)

    @cached_property
    def plateaus(self) -> np.ndarray:
        """Flat stretches (both jaws on arcs about one centre), adjacent ones merged: rows ``(start, end, d)``.

        ``end`` may pass pi for a plateau through 0; one row ``(phi_0, phi_0 + pi, d)``
        means ``d`` is constant (a curve of constant width), ``(p, 3)`` float.
        """
        flat = self._l == 0
        if not flat.any():
            return _ro(np.empty((0, 3)))
        if flat.all():
            return _ro([[self._phi[0], self._phi[0] + PI, self._c[0]]])
        rows = []
        j0 = int(np.flatnonzero(~flat)[0])  # start the walk on a sloped piece so no plateau is cut
        for k in range(1, self.Z + 1):
            j = (j0 + k) % self.Z
            if not flat[j]:
                continue
            s = self._phi[j] + (PI if j < j0 else 0.0)
            e = self.ends[j] + (PI if j < j0 else 0.0)
            if rows and abs(rows[-1][1] - s) <= ANGLE_TOL and abs(rows[-1][2] - self._c[j]) <= length_tol(self.scale):
                rows[-1][1] = e
            else:
                rows.append([s, e, self._c[j]])
        for r in rows:
            if r[0] >= PI:
                r[0] -= PI
                r[1] -= PI
        rows.sort()
        return _ro(rows)

    # -- the spec's piece list ------------------------------------------------------------------
    @cached_property
    def pieces(self) -> np.ndarray:
        """Pieces covering ``[0, pi)``: rows ``(start, end, l, alpha, c)``, ``(P, 5)`` float."""
        rows = []
        if self._phi[0] > ANGLE_TOL:  # a first transition within ANGLE_TOL of 0 is at 0 (tolerance policy)
            a = 0.0 if self._l[-1] == 0 else mod_2pi(self._alpha[-1] + PI)
            rows.append((0.0, self._phi[0], self._l[-1], a, self._c[-1]))
        for j in range(self.Z):
            end = self._phi[j + 1] if j + 1 < self.Z else PI
            start = self._phi[j] if j or self._phi[0] > ANGLE_TOL else 0.0
            rows.append((start, end, self._l[j], self._alpha[j], self._c[j]))
        return _ro(rows)

    def integral(self) -> float:
        """``int_0^pi d``, in closed form; Cauchy-Barbier: the perimeter of the part."""
        s, e = self._phi, self.ends
        return float(np.sum(2 * self._l * np.cos((s + e) / 2 + self._alpha) * np.sin((e - s) / 2)
                            + self._c * (e - s)))

    def to_dict(self) -> dict:
        """The fields ``shapediam diameter`` prints for a generalized part (``docs/formats.md``)."""
        return {
            "transitions": self._phi.tolist(),
            "perimeters": self.slope_jumps.tolist(),
            "minima": self.minima.tolist(),
            "kinks": self.kinks.tolist(),
            "maxima": self.maxima.tolist(),
            "plateaus": [{"start": float(s), "end": float(e), "d": float(v)} for s, e, v in self.plateaus],
            "pieces": [{"start": float(s), "end": float(e), "l": float(l), "alpha": float(a), "c": float(c)}
                       for s, e, l, a, c in self.pieces],
        }

    def __repr__(self) -> str:
        return f"GeneralizedDiameterFunction(Z={self.Z}, m={self.m}, plateaus={len(self.plateaus)})"


def generalized_diameter_function(part) -> GeneralizedDiameterFunction:
    """The exact diameter function of a generalized polygon.

    Rotating calipers over the mixed boundary: the features' normal ranges
    are sorted around the circle, so the jaw at ``nu = phi + pi/2`` and the
    jaw at ``nu + pi`` meet their feature starts in two sorted runs; one
    stable merge of the runs (linear for two runs) gives the transitions, and
    a running maximum over each run gives both jaws' features after every
    transition. Implements the piece form ``l cos(phi + alpha) + c`` of
    Section 4 of [1]_ (the polygon case, all ``c = 0``, is Section 1.2).

    Parameters
    ----------
    part : GeneralizedPolygon

    Returns
    -------
    GeneralizedDiameterFunction
    """
    if not isinstance(part, GeneralizedPolygon):
        raise InvalidTypeError(f"part must be a GeneralizedPolygon, got {type(part).__name__}")
    starts, widths, P, R, _, _ = part.features
    F = len(starts)
    # Jaw orientation at which each feature starts touching the top jaw (nu = phi + pi/2) ...
    top = np.remainder(starts - PI / 2, TWO_PI)
    is_top = top < PI
    x = np.where(is_top, top, top - PI)  # ... or the bottom jaw (nu = phi + 3 pi/2); both mod pi
    # Within tol below pi is at 0 (as mod_pi); half a period later the other jaw meets that feature.
    near_pi = x >= PI - ANGLE_TOL
    x = np.where(near_pi, x - PI, x)
    is_top = is_top ^ near_pi
    order = np.argsort(x, kind="stable")  # two rotated sorted runs: a merge
    xs = x[order]
    new = np.empty(F, bool)
    new[0] = True
    new[1:] = np.diff(xs) > ANGLE_TOL
    gid = np.cumsum(new) - 1
    last = np.append(np.flatnonzero(new)[1:] - 1, F - 1)
    pos = np.arange(F)
    # The feature on each jaw just before 0 is the one whose range holds the jaw's normal at phi = 0-.
    top0, bot0 = (int(part.feature_index(nu)) for nu in (PI / 2, 3 * PI / 2))
    run_top = np.maximum.accumulate(np.where(is_top[order], pos, -1))
    run_bot = np.maximum.accumulate(np.where(~is_top[order], pos, -1))
    a = np.where(run_top[last] >= 0, order[np.maximum(run_top[last], 0)], -1)
    b = np.where(run_bot[last] >= 0, order[np.maximum(run_bot[last], 0)], -1)
    # Before a jaw's first event of the period it is still on the feature it started the period on.
    a = np.where(a < 0, top0, a)
    b = np.where(b < 0, bot0, b)
    transitions = np.maximum(xs[new], 0.0) + 0.0
    q = P[a] - P[b]
    l = np.hypot(q[:, 0], q[:, 1])
    c = R[a] + R[b]
    # Both jaws on arcs about one centre: exactly flat (the centres coincide up to rounding).
    l = np.where(l <= length_tol(part.size), 0.0, l)
    alpha = np.where(l > 0, np.arctan2(q[:, 0], q[:, 1]), 0.0)
    if len(transitions) > 1 and np.any(np.diff(transitions) <= 0):  # pragma: no cover - groups are > tol apart
        raise InvalidInputError("transitions did not increase")
    return GeneralizedDiameterFunction(transitions, l, alpha, c, part)


def arc_width_bruteforce(part, phi) -> np.ndarray:
    """Width at orientations ``phi`` from every vertex and every arc, without the feature order.

    ``h(u) = max(max_i <v_i, u>, max over arcs whose normal range holds u of
    <c, u> + r)``; O(n) per angle, the independent reference for
    :func:`generalized_diameter_function`.

    Parameters
    ----------
    part : GeneralizedPolygon
    phi : (k,) float

    Returns
    -------
    (k,) float
    """
    from shapediam.checks import array

    phi = np.atleast_1d(array("phi", phi))
    V = part.vertices
    arcs = np.flatnonzero(part.is_arc)
    C, R = part.centres[arcs], part.radii[arcs]
    # Arc i's normals run from the start tangent - pi/2 over theta_i.
    chord = np.roll(V, -1, axis=0) - V
    psi = np.arctan2(chord[:, 1], chord[:, 0])
    nu_start = (psi - part.included_angles / 2 - PI / 2)[arcs]
    theta = part.included_angles[arcs]
    out = np.zeros(len(phi))
    for sign in (1.0, -1.0):
        nu = phi + sign * PI / 2
        u = np.column_stack([np.cos(nu), np.sin(nu)])
        h = (u @ V.T).max(axis=1)
        if len(arcs):
            inside = np.remainder(nu[:, None] - nu_start[None, :], TWO_PI) <= theta[None, :]
            val = u @ C.T + R[None, :]
            h = np.maximum(h, np.where(inside, val, -np.inf).max(axis=1))
        out += h
    return out
