"""Valid diameter functions: Theorem 1 of Rao & Goldberg (Section 1.2), checked.

A user gives a piecewise sinusoid ``f(phi) = l_j cos(phi + alpha_j)`` on
``[start_j, end_j)`` (a :class:`~shapediam.geometry.functions.PiecewiseSinusoid`, read from a
diameter-function file by :func:`~shapediam.geometry.functions.parse_function`; both are
re-exported here). Is it the diameter function of some polygon, and which?

Theorem 1 of [1]_ as printed says: exactly when (1) ``f`` is a "good piecewise
sinusoidal function" (gpsf: continuous, positive, ``Z >= 4`` transitions on
S^1), (2) ``f`` has period pi, and (3) every local minimum is a transition and
no local maximum is. :func:`printed_conditions` checks these, each by name.

They are necessary but **not sufficient**. Write ``f(phi) = u . n(phi)`` on a
piece, ``n(phi) = (-sin phi, cos phi)`` and ``u`` the piece's antipodal vector.
For a polygon, ``d + d'' = sum_j t_j delta(phi - phi_j)`` with ``t_j > 0``
the edge lengths at orientation ``phi_j`` (Lemma 2 of [1]_ is this identity on
one piece: its ``t`` is the jump of ``d'``). So the slope of a diameter
function jumps *up* at every transition. Condition (3) only forces this at
minima (automatic) and at maxima (forbidden there); at a kink, where ``f``
keeps rising or keeps falling, a downward slope jump passes every printed
condition. :func:`downward_kink_counterexample` is such a function; no polygon
has it.

Corrected statement (what :func:`validate_diameter_function` checks)
--------------------------------------------------------------------
A piecewise sinusoid ``f`` on S^1 is the diameter function of a convex polygon
if and only if it is continuous, has period pi, is positive, and its slope
jumps up at every transition, ``c_j = f'(phi_j+) - f'(phi_j-) > 0``.

*Proof.* Necessity: above (``c_j = t(phi_j) > 0``). Sufficiency: let ``Q`` be
the centrally symmetric polygon whose edges are ``c_j / 2`` in direction
``phi_j`` and ``c_j / 2`` in direction ``phi_j + pi`` (sorted by direction it
is convex and closes). Its ``t`` is ``c``, so ``g = f - d_Q`` satisfies
``g + g'' = 0`` on S^1, i.e. ``g = A cos + B sin``, which changes sign under
``phi -> phi + pi``; with period pi, ``g = 0``. Positivity then implies at
least two transitions in ``[0, pi)`` (one gives a segment's width, zero at the
transition; none gives ``f = 0``), minima at transitions (a positive sinusoid
has no interior minimum) and no maximum at a transition (its slope would jump
down). So the corrected conditions imply the printed ones.

Construction
------------
:func:`printed_construction` is the proof outline's construction as we read
it: from a maximum, a chain of edges at the transitions up to the maximum pi
later, with lengths from Lemma 2's formula (halved: the reflected half
contributes the other half of ``t``), then its point reflection. For a valid
function it returns ``Q``; for the counterexample an edge length is negative
and the chain is not a convex polygon. :func:`polygon_from_slope_jumps` builds
``Q`` from the jumps, the corrected construction. ``span="adjacent-maxima"``
reads the outline literally (the edges between *adjacent* maxima only): that
closes up but covers every transition only when there is one maximum in
``[0, pi)``.

References
----------
.. [1] A. S. Rao and K. Y. Goldberg, "Shape from Diameter: Recognizing
   Polygonal Parts with a Parallel-Jaw Gripper", 1993.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from shapediam.errors import InvalidDiameterFunctionError, InvalidInputError
from shapediam.geometry.diameter import DiameterFunction, diameter_function
# The function type and its file format live in shapediam.geometry.functions; they are
# re-exported here (the same objects), where they were defined before.
from shapediam.geometry.functions import (
    PiecewiseSinusoid,
    _as_function,
    _fmt,
    _ro,
    function_records,
    parse_function,
    read_function,
)
from shapediam.geometry.polygon import Polygon
from shapediam.tolerance import ANGLE_TOL, mod_2pi, mod_pi

__all__ = [
    "PiecewiseSinusoid",
    "function_records",
    "parse_function",
    "read_function",
    "PrintedConditions",
    "printed_conditions",
    "Validity",
    "validate_diameter_function",
    "is_valid_diameter_function",
    "polygon_with_diameter_function",
    "polygon_from_slope_jumps",
    "function_from_slope_jumps",
    "PrintedConstruction",
    "printed_construction",
    "FunctionComparison",
    "compare_functions",
    "downward_kink_counterexample",
]

PI = math.pi
TWO_PI = 2 * math.pi


# -- Theorem 1 as printed ---------------------------------------------------------------------
@dataclass(frozen=True)
class PrintedConditions:
    """Theorem 1's conditions as printed in [1]_, each evaluated.

    Attributes
    ----------
    continuous, positive, enough_transitions : bool
        The gpsf definition: continuous on S^1, values in R_+, ``Z >= 4``.
    period_pi, minima_on_transitions, no_maximum_on_transition : bool
        Conditions 2 and 3 (``MIN(f) ⊆ Phi(f)``, ``MAX(f) ∩ Phi(f) = ∅``).
    reasons : tuple of str
        One sentence per failed condition.
    """

    continuous: bool
    positive: bool
    enough_transitions: bool
    period_pi: bool
    minima_on_transitions: bool
    no_maximum_on_transition: bool
    reasons: tuple = field(default_factory=tuple)

    @property
    def gpsf(self) -> bool:
        """The "good piecewise sinusoidal function" part: continuous, positive, ``Z >= 4`` on S^1."""
        return self.continuous and self.positive and self.enough_transitions

    @property
    def holds(self) -> bool:
        """All of Theorem 1's printed conditions hold."""
        return self.gpsf and self.period_pi and self.minima_on_transitions and self.no_maximum_on_transition

    def as_dict(self) -> dict:
        """Each condition by name and the reasons (the ``printed_conditions`` field of ``shapediam validate``)."""
        return {"holds": self.holds, "gpsf": self.gpsf, "continuous": self.continuous, "positive": self.positive,
                "at_least_four_transitions": self.enough_transitions, "period_pi": self.period_pi,
                "minima_on_transitions": self.minima_on_transitions,
                "no_maximum_on_transition": self.no_maximum_on_transition, "reasons": list(self.reasons)}


def _discontinuities(f: PiecewiseSinusoid):
    """(continuity reasons, period reasons) from value jumps at breakpoints."""
    cont, per = [], []
    seen = []
    for b, jmp in zip(f.breakpoints, f.value_jumps):
        if abs(jmp) <= f.tol:
            continue
        lv = float(f(b) - jmp)
        if f.form == "pi" and (abs(b) <= ANGLE_TOL or abs(b - PI) <= ANGLE_TOL):
            if not per:
                per.append(f"not period pi: d(pi-) = {_fmt(lv)} but d(0) = {_fmt(float(f(b)))}")
            continue
        key = float(mod_pi(b)) if f.form == "pi" else float(b)
        if any(abs(key - k) <= ANGLE_TOL for k in seen):
            continue
        seen.append(key)
        cont.append(f"not continuous at phi = {_fmt(key)}: jumps from {_fmt(lv)} to {_fmt(float(f(b)))}")
    return cont, per


def _period_failure(f: PiecewiseSinusoid):
    """First interval where ``f(phi + pi) != f(phi)`` (S^1 input), else None."""
    if f.form == "pi":
        return None
    cuts = np.unique(np.concatenate([f.breakpoints, mod_2pi(f.breakpoints + PI), [0.0, PI]]))
    ends = np.append(cuts[1:], TWO_PI)
    for s, e in zip(cuts, ends):
        if e - s <= 2 * ANGLE_TOL:
            continue
        x = 0.5 * (s + e)
        diff = f.vectors[f.piece_index(x)] + f.vectors[f.piece_index(x + PI)]
        if math.hypot(*diff) > f.tol:
            # Report where the difference (one sinusoid diff . n) is largest on
            # [s, e): at its peak if inside, else at an end (not the midpoint,
            # where it may vanish).
            peak = float(np.remainder(math.atan2(diff[1], diff[0]) - PI / 2 - s, PI)) + s
            cand = [c for c in (s, peak, e - ANGLE_TOL) if s <= c < e]
            x = max(cand, key=lambda c: abs(float(f(c + PI) - f(c))))
            return (f"not period pi: d(phi + pi) - d(phi) = {_fmt(float(f(x + PI) - f(x)))} "
                    f"at phi = {_fmt(x)}")
    return None


def _unique_orientations(angles, form: str) -> list[float]:
    """Angles of S^1 for a reason; for period-pi input, each orientation once in [0, pi)."""
    if form == "2pi":
        return [float(x) for x in angles]
    out: list[float] = []
    for x in np.sort(mod_pi(np.asarray(angles, float))):
        if not out or x - out[-1] > ANGLE_TOL:
            out.append(float(x))
    if len(out) > 1 and out[-1] > PI - ANGLE_TOL + out[0]:
        out.pop()
    return out


def printed_conditions(f) -> PrintedConditions:
    """Evaluate Theorem 1's conditions exactly as printed in [1]_ (Section 1.2).

    Parameters
    ----------
    f : PiecewiseSinusoid, DiameterFunction, dict or list of pieces

    Returns
    -------
    PrintedConditions
        Which conditions hold; ``reasons`` names each failure (not continuous,
        not positive, fewer than four transitions, not period pi, a minimum
        off the transitions, a maximum on one).
    """
    f = _as_function(f)
    reasons = []
    cont, per = _discontinuities(f)
    reasons += cont
    fmin, _ = f.minimum
    positive = fmin > f.tol
    if not positive:
        reasons.append(f"not positive: {f.minimum_text()} (a gpsf maps S^1 to R_+)")
    enough = f.Z >= 4
    if not enough:
        reasons.append(f"fewer than four transitions on S^1 (Z = {f.Z}; a gpsf needs Z >= 4)")
    p = _period_failure(f)
    if p:
        per.append(p)
    reasons += per
    off = f.minima_off_transitions
    for x in _unique_orientations(off, f.form):
        reasons.append(f"a minimum off the transitions at phi = {_fmt(x)} (MIN(f) ⊄ Phi(f))")
    on = f.maxima_on_transitions
    for x in _unique_orientations(on, f.form):
        reasons.append(f"a maximum on a transition at phi = {_fmt(x)} (MAX(f) ∩ Phi(f) ≠ ∅)")
    return PrintedConditions(continuous=not cont, positive=positive, enough_transitions=enough,
                             period_pi=not per, minima_on_transitions=not len(off),
                             no_maximum_on_transition=not len(on), reasons=tuple(reasons))


# -- the corrected theorem ---------------------------------------------------------------------
@dataclass(frozen=True)
class Validity:
    """The package's answer: is ``f`` a diameter function, and of which polygon.

    Attributes
    ----------
    valid : bool
        The corrected Theorem 1 holds and the constructed polygon's exact
        diameter function was checked equal to ``f``.
    reasons : tuple of str
        Why not (empty when valid).
    transitions, slope_jumps : (Z,) float
        Transitions in ``[0, pi)`` and ``f'(phi+) - f'(phi-)`` there (for a
        polygon, ``t(phi)``).
    printed : PrintedConditions
        Theorem 1 as printed, for comparison.
    polygon : Polygon or None
        A polygon whose diameter function is ``f`` (the centrally symmetric one).
    diameter_function : DiameterFunction or None
        The polygon's exact diameter function.
    comparison : FunctionComparison or None
        The check of that function against ``f``.
    """

    valid: bool
    reasons: tuple
    transitions: np.ndarray
    slope_jumps: np.ndarray
    printed: PrintedConditions
    polygon: Polygon | None = None
    diameter_function: DiameterFunction | None = None
    comparison: "FunctionComparison | None" = None

    def __bool__(self) -> bool:
        return self.valid

    def as_dict(self) -> dict:
        """The fields ``shapediam validate`` prints."""
        out = {"valid": self.valid, "reasons": list(self.reasons),
               "transitions": [float(x) for x in self.transitions],
               "slope_jumps": [float(x) for x in self.slope_jumps],
               "printed_conditions": self.printed.as_dict()}
        if self.valid:
            out["vertices"] = self.polygon.to_list()
            out["max_error"] = self.comparison.max_sample_error
        return out


def validate_diameter_function(f) -> Validity:
    """Decide whether ``f`` is the diameter function of a polygon; build one.

    Implements the corrected Theorem 1 (module docstring): ``f`` is valid iff
    it is continuous, has period pi, is positive and its slope jumps up at
    every transition. A valid ``f`` is returned with the centrally symmetric
    polygon of :func:`polygon_from_slope_jumps`, whose exact diameter function
    is compared with ``f`` piece by piece and at 4096 angles before ``valid``
    is reported (a certificate, never assumed).

    Parameters
    ----------
    f : PiecewiseSinusoid, DiameterFunction, dict or list of pieces

    Returns
    -------
    Validity
    """
    from shapediam.shape.construction import _tiny_edge_threshold, compare_functions, polygon_from_slope_jumps

    f = _as_function(f)
    f, unit = _unit_scaled(f)
    if unit != 1.0:
        # Decided on f / unit (an exact power of two), where products of amplitudes and the
        # tolerances neither overflow nor underflow; lengths are scaled back before returning.
        v = validate_diameter_function(f)
        note = f" (lengths in units of 2^{math.frexp(unit)[1] - 1})"
        printed = v.printed
        printed = PrintedConditions(**{**{k: getattr(printed, k) for k in (
            "continuous", "positive", "enough_transitions", "period_pi", "minima_on_transitions",
            "no_maximum_on_transition")}, "reasons": tuple(r + note for r in printed.reasons)})
        return Validity(v.valid, tuple(r + note for r in v.reasons), v.transitions, _ro(v.slope_jumps * unit),
                        printed, None if v.polygon is None else v.polygon.scaled(unit),
                        None if v.polygon is None else diameter_function(v.polygon.scaled(unit)), v.comparison)
    printed = printed_conditions(f)
    reasons = []
    cont, per = _discontinuities(f)
    reasons += cont
    p = _period_failure(f)
    reasons += per + ([p] if p else [])
    fmin, _ = f.minimum
    if fmin <= f.tol:
        reasons.append(f"not positive: {f.minimum_text()}")
    # With period pi each transition appears twice on S^1 with the same jump;
    # without it, every transition on S^1 is reported.
    idx = np.flatnonzero(f.is_transition) if p else f.transition_indices_mod_pi()
    phi = f.breakpoints[idx] if p else mod_pi(f.breakpoints[idx])
    jumps = f.slope_jumps[idx]
    if len(phi) < 2:
        reasons.append(f"fewer than two transitions in [0, pi) (four on S^1), got {len(phi)}")
    on_max = set(np.flatnonzero(f._breakpoint_kind == -1).tolist())
    for i, x, c in zip(idx, phi, jumps):
        if abs(f.value_jumps[i]) <= f.tol and c <= f.tol:
            kind = "a maximum" if i in on_max else "a kink, not a maximum"
            reasons.append(
                f"the slope jumps down by {_fmt(-c)} at the transition phi = {_fmt(float(x))} ({kind}); "
                f"a polygon's d jumps up by t(phi) > 0 at every transition (Lemma 2), so no polygon has it")
    if reasons:
        return Validity(False, tuple(reasons), _ro(phi), _ro(jumps), printed)
    try:
        P = polygon_from_slope_jumps(phi, jumps)
    except InvalidDiameterFunctionError:
        # Every edge t(phi) of a polygon with f is either above the
        # resolution of the tolerance policy or can be absorbed into two long
        # non-parallel edges; here neither: such a polygon (e.g. a
        # parallelogram of width ~REL_TOL * size) cannot be represented.
        thr = _tiny_edge_threshold(jumps)
        tiny = [f"t({_fmt(float(x))}) = {_fmt(float(c))}" for x, c in zip(phi, jumps) if 0.5 * c <= thr]
        reasons.append(
            "no polygon with this function can be represented: it would be thinner than the length "
            f"tolerance (REL_TOL of its size); slope jump{'s' if len(tiny) > 1 else ''} {', '.join(tiny)} "
            f"would be edges at or below {_fmt(2 * thr)}, and no two long non-parallel edges can absorb them")
        return Validity(False, tuple(reasons), _ro(phi), _ro(jumps), printed)
    d = diameter_function(P)
    cmp = compare_functions(f, d)
    if not cmp.equal:
        reasons.append(
            "the conditions hold but the constructed polygon's diameter function differs from f by "
            f"{_fmt(cmp.max_sample_error)} (relative): transitions closer than the angle tolerance?")
        return Validity(False, tuple(reasons), _ro(phi), _ro(jumps), printed)
    return Validity(True, (), _ro(phi), _ro(jumps), printed, P, d, cmp)


# Amplitudes whose largest is in [2^-500, 2^500] are validated as given (bitwise the
# historical results); outside, on the function divided by a power of two near it.
_UNIT_RANGE = (math.ldexp(1.0, -500), math.ldexp(1.0, 500))


def _unit_scaled(f: PiecewiseSinusoid) -> tuple[PiecewiseSinusoid, float]:
    """``(f / s, s)`` with ``s`` a power of two near ``f``'s largest amplitude (``s = 1`` for ordinary sizes)."""
    top = float(np.max(np.hypot(f.vectors[:, 0] / 2, f.vectors[:, 1] / 2))) * 2
    if _UNIT_RANGE[0] <= top <= _UNIT_RANGE[1]:
        return f, 1.0
    from shapediam.geometry.polygon import _SMALLEST_SPAN

    if top < _SMALLEST_SPAN:
        raise InvalidInputError(f"amplitudes out of range: the largest is {top:.6g}, a subnormal float with fewer "
                                f"than 32 significant bits (from {_SMALLEST_SPAN:.3g} they are accepted)")
    s = math.ldexp(1.0, math.frexp(top)[1] - 1)
    return PiecewiseSinusoid(f.breakpoints, f.vectors / s, form=f.form, scale=f.scale / s), s


def is_valid_diameter_function(f) -> bool:
    """``validate_diameter_function(f).valid``."""
    return validate_diameter_function(f).valid


def polygon_with_diameter_function(f) -> Polygon:
    """A polygon whose diameter function is ``f`` (corrected Theorem 1).

    Raises
    ------
    InvalidDiameterFunctionError
        When no polygon has ``f``; ``reasons`` lists why.
    """
    v = validate_diameter_function(f)
    if not v.valid:
        raise InvalidDiameterFunctionError("not a diameter function: " + "; ".join(v.reasons), list(v.reasons))
    return v.polygon


# -- Theorem 1's constructions live in shapediam.shape.construction ----------------------------------
_FROM_CONSTRUCTION = frozenset({
    "polygon_from_slope_jumps", "function_from_slope_jumps", "downward_kink_counterexample",
    "PrintedConstruction", "printed_construction", "FunctionComparison", "compare_functions",
    "_tiny_edge_threshold"})


def __getattr__(name):
    # Lazy (PEP 562): shapediam.shape.construction imports this module, so a
    # module-level import here would be circular for whichever is imported first.
    if name in _FROM_CONSTRUCTION:
        from shapediam.shape import construction

        return getattr(construction, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
