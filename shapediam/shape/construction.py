"""Theorem 1's constructions: polygons from slope jumps, the printed construction, comparisons.

Split from :mod:`shapediam.shape.validity` (which re-exports every public name
here, so ``from shapediam.shape.validity import polygon_from_slope_jumps`` keeps
working). :mod:`shapediam.shape.validity` decides whether a piecewise sinusoid is a
diameter function; this module builds the polygon (the corrected
construction, :func:`polygon_from_slope_jumps`, and the proof outline's, as
printed, :func:`printed_construction`), builds counterexamples from signed
slope jumps, and certifies a construction by comparing two functions exactly
(:func:`compare_functions`). See the module docstring of
:mod:`shapediam.shape.validity` for the corrected statement and its proof.

References
----------
.. [1] A. S. Rao and K. Y. Goldberg, "Shape from Diameter: Recognizing
   Polygonal Parts with a Parallel-Jaw Gripper", 1993.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shapediam.errors import InvalidDiameterFunctionError, InvalidInputError
from shapediam.geometry.polygon import Polygon, is_strictly_convex_ccw
from shapediam.tolerance import ANGLE_TOL, length_tol, mod_2pi, mod_pi
from shapediam.geometry.functions import PiecewiseSinusoid, _as_function, _direction, _normal, _ro

__all__ = [
    "polygon_from_slope_jumps",
    "function_from_slope_jumps",
    "downward_kink_counterexample",
    "PrintedConstruction",
    "printed_construction",
    "FunctionComparison",
    "compare_functions",
]

PI = math.pi
TWO_PI = 2 * math.pi


def _tiny_edge_threshold(jumps) -> float:
    """Half-edges at or below this would be merged away by the hull (8 length tolerances of the half-perimeter)."""
    return 8 * length_tol(0.5 * float(np.sum(jumps)))


def polygon_from_slope_jumps(transitions, jumps) -> Polygon:
    """A polygon with ``t = jumps`` at ``transitions``: the centrally symmetric one.

    Edges ``jumps[j] / 2`` in direction ``transitions[j]`` and again in the
    opposite direction, sorted by direction, centred at the origin. Its
    diameter function is the unique period-pi function with these slope jumps
    (corrected Theorem 1; compare Theorem 2 of [1]_: (Phi, t) fix d).

    A half-edge at or below the resolution of the tolerance policy would be
    dropped by the hull, so such a jump is put whole on one side and the two
    longest non-parallel edge pairs are made slightly unequal to close the
    polygon (Theorem 3 of [1]_: only ``a_j + b_j = t_j`` matters).

    Parameters
    ----------
    transitions : (Z,) float
        Distinct orientations in ``[0, pi)``, ``Z >= 2``.
    jumps : (Z,) float
        Positive.

    Returns
    -------
    Polygon
    """
    phi = np.asarray(transitions, float)
    c = np.asarray(jumps, float)
    if phi.ndim != 1 or phi.shape != c.shape or len(phi) < 2:
        raise InvalidInputError("need at least two transitions and one jump per transition")
    if np.any(c <= 0) or not np.all(np.isfinite(c)):
        raise InvalidDiameterFunctionError("every slope jump must be positive: it is the edge length t(phi)")
    order = np.argsort(mod_pi(phi))
    phi, c = mod_pi(phi)[order], c[order]
    e = _direction(phi)
    # s_j = a_j - b_j: the difference of the two parallel edges' lengths.
    thr = _tiny_edge_threshold(c)
    s = np.where(0.5 * c <= thr, c, 0.0)
    if np.any(s):
        p = int(np.argmax(c))
        q = int(np.argmax(c * np.abs(np.sin(phi - phi[p]))))
        w = (s[:, None] * e).sum(axis=0)
        A = np.column_stack([e[p], e[q]])
        # det A = sin of the angle between the two edges; at or below
        # ANGLE_TOL the tolerance policy calls them parallel and the 2x2
        # system is singular. Above it the solve is exact enough; whether the
        # shifts fit inside the long edges is the test that follows.
        if p == q or abs(np.linalg.det(A)) <= ANGLE_TOL:
            raise InvalidDiameterFunctionError(
                "cannot place the tiny edges: no two long non-parallel edges", ["thinner than the length tolerance"])
        sp_, sq_ = np.linalg.solve(A, -w)
        s[p], s[q] = sp_, sq_
        if abs(sp_) > c[p] - 2 * thr or abs(sq_) > c[q] - 2 * thr:
            raise InvalidDiameterFunctionError(
                "cannot place the tiny edges within the long ones", ["thinner than the length tolerance"])
    a, b = 0.5 * (c + s), 0.5 * (c - s)
    vec = np.vstack([a[:, None] * e, -b[:, None] * e])
    vec = vec[np.concatenate([a, b]) > 0]
    start = -0.5 * (a[:, None] * e).sum(axis=0)
    return Polygon.from_edge_vectors(vec, start=start)


def function_from_slope_jumps(transitions, jumps) -> PiecewiseSinusoid:
    """The unique period-pi piecewise sinusoid with the given (signed) slope jumps.

    ``f(phi) = 1/2 sum_j c_j |sin(phi - phi_j)|`` (the period-pi Green's
    function of ``f + f''``); for positive ``c`` it is the diameter function
    of :func:`polygon_from_slope_jumps`, for signed ``c`` it need not be any
    polygon's. Used to build counterexamples.

    Parameters
    ----------
    transitions : (Z,) float in ``[0, pi)``
    jumps : (Z,) float, any signs

    Returns
    -------
    PiecewiseSinusoid
        In the ``[0, pi)`` form.
    """
    phi = mod_pi(np.asarray(transitions, float))
    c = np.asarray(jumps, float)
    order = np.argsort(phi)
    phi, c = phi[order], c[order]
    cuts = np.unique(np.concatenate([[0.0], phi]))
    ends = np.append(cuts[1:], PI)
    rows = []
    for s, e in zip(cuts, ends):
        mid = 0.5 * (s + e)
        sign = np.sign(np.sin(mid - phi))
        # |sin(phi - phi_j)| = sign * n(phi) . (-e(phi_j)) on this piece
        u = 0.5 * np.sum((c * sign)[:, None] * -_direction(phi), axis=0)
        rows.append((s, e, math.hypot(*u), math.atan2(u[0], u[1])))
    r = np.array(rows)
    return PiecewiseSinusoid.from_pieces(r[:, 0], r[:, 1], r[:, 2], r[:, 3])


def downward_kink_counterexample(eps: float = 0.25) -> PiecewiseSinusoid:
    """A function passing every printed condition of Theorem 1 that no polygon has.

    ``f(phi) = |sin phi| + |cos phi| - eps |sin(phi - pi/8)|``: the unit
    square's diameter function with a slope jump of ``-2 eps`` added at
    ``pi/8``, where ``f`` is rising on both sides (a kink, not a maximum) for
    ``0 < eps < sqrt(2) sin(pi/8)``. Minima at 0 and pi/2 are transitions, the
    maxima lie inside pieces, ``f > 0``, Z = 6 on S^1 -- yet ``t(pi/8)`` would
    have to be ``-2 eps < 0``.
    """
    if not (0 < eps < math.sqrt(2) * math.sin(PI / 8)):
        raise InvalidInputError("eps must lie in (0, sqrt(2) sin(pi/8)) for pi/8 to stay a kink")
    return function_from_slope_jumps([0.0, PI / 8, PI / 2], [2.0, -2 * eps, 2.0])


# -- the proof's construction ------------------------------------------------------------------
@dataclass(frozen=True)
class PrintedConstruction:
    """The outcome of the proof outline's construction (Theorem 1 of [1]_).

    Attributes
    ----------
    start_maximum : float
        The maximum the half-chain starts from (the proof's "0").
    orientations : (y,) float
        The transitions ``phi_1 .. phi_y`` the half-chain's edges are flush with.
    half_lengths : (y,) float
        Signed edge lengths, half of Lemma 2's ``t``; negative means the edge
        runs backwards.
    chain : (2y, 2) float
        The closed chain: the half and its point reflection, centred at 0.
    is_convex_polygon : bool
        Whether the chain is, as built, a strictly convex CCW polygon.
    polygon : Polygon or None
        The hull of the chain (what a user would get by taking it as a part).
    """

    start_maximum: float
    orientations: np.ndarray
    half_lengths: np.ndarray
    chain: np.ndarray
    is_convex_polygon: bool
    polygon: Polygon | None


def _lemma2_t(f: PiecewiseSinusoid, j: int, trans: np.ndarray) -> float:
    """Lemma 2's ``t(phi_1) = (d(phi_2) - L cos(phi_2 + alpha)) / sin(phi_2 - phi_1)``.

    ``L cos(. + alpha)`` is the sinusoid before ``phi_1 = trans[j]``, ``phi_2``
    the next transition.
    """
    p1 = trans[j]
    p2 = trans[(j + 1) % len(trans)]
    gap = mod_2pi(p2 - p1)
    if not (ANGLE_TOL < gap < PI - ANGLE_TOL):
        raise InvalidDiameterFunctionError("Lemma 2 needs the next transition less than pi away")
    p2 = p1 + gap
    u_before = f.vectors[(int(f.piece_index(p1)) - 1) % len(f.breakpoints)]
    return float((f(p2) - u_before @ _normal(p2)) / math.sin(gap))


def printed_construction(f, span: str = "half-turn") -> PrintedConstruction:
    """The construction of Theorem 1's proof outline in [1]_, as printed.

    From a maximum ``M`` of ``f`` (the outline's orientation 0), one edge
    flush with each transition ``phi_i`` after ``M``, of length ``t_i / 2``
    with ``t_i`` from Lemma 2's formula on the sinusoids around ``phi_i``; the
    other half is the point reflection. The outline leaves the lengths'
    normalisation open: with the full ``t_i`` the reflected polygon would have
    ``2 f``, so half is the only reading under which it can work.

    Parameters
    ----------
    f : PiecewiseSinusoid or pieces
    span : {"half-turn", "adjacent-maxima"}
        ``"half-turn"``: the transitions in ``(M, M + pi)`` (the maximum pi
        later, by period pi). ``"adjacent-maxima"``: the outline read
        literally, the transitions up to the next maximum only.

    Returns
    -------
    PrintedConstruction
        Never checked here: see :func:`compare_functions`.
    """
    f = _as_function(f)
    if span not in ("half-turn", "adjacent-maxima"):
        raise InvalidInputError(f"span must be 'half-turn' or 'adjacent-maxima', got {span!r}")
    maxima = f.maxima
    trans = f.transitions
    if len(maxima) == 0 or len(trans) < 2:
        raise InvalidDiameterFunctionError("the construction needs a maximum and at least two transitions")
    M = float(maxima[0])
    if span == "half-turn":
        stop = PI
    else:
        nxt = maxima[maxima > M + ANGLE_TOL]
        stop = float(nxt[0] - M) if len(nxt) else TWO_PI
    off = mod_2pi(trans - M)
    pick = np.flatnonzero((off > ANGLE_TOL) & (off < stop - ANGLE_TOL))
    pick = pick[np.argsort(off[pick])]
    lengths = np.array([0.5 * _lemma2_t(f, int(j), trans) for j in pick])
    orient = trans[pick]
    half = lengths[:, None] * _direction(orient)
    vec = np.vstack([half, -half])
    chain = np.vstack([[0.0, 0.0], np.cumsum(vec, axis=0)[:-1]]) - 0.5 * half.sum(axis=0)
    convex = bool(len(chain) >= 3 and np.all(lengths > 0) and is_strictly_convex_ccw(chain))
    try:
        poly = Polygon(chain)
    except InvalidInputError:
        poly = None
    return PrintedConstruction(M, _ro(orient), _ro(lengths), _ro(chain), convex, poly)


# -- comparing two functions -------------------------------------------------------------------
@dataclass(frozen=True)
class FunctionComparison:
    """How far two piecewise sinusoids are apart, exactly and sampled.

    Attributes
    ----------
    max_error : float
        ``sup |f - g|`` over S^1 relative to ``scale``, computed exactly piece
        by piece on the common refinement of the breakpoints.
    max_sample_error : float
        Largest ``|f - g|`` at evenly spaced angles, relative to ``scale``
        (an independent check of the exact value).
    same_transitions : bool
        Equal transition sets on S^1 within ANGLE_TOL. Informational: the
        orientation of an edge only a few length tolerances long is known to
        float precision only to ~1e-16 * size / length, more than ANGLE_TOL,
        while the functions still agree within the length tolerance.
    scale : float
    """

    max_error: float
    max_sample_error: float
    same_transitions: bool
    scale: float

    @property
    def equal(self) -> bool:
        """Equal within the tolerance policy: ``sup |f - g| <= REL_TOL * scale``."""
        tol = length_tol(1.0)
        return self.max_error <= tol and self.max_sample_error <= tol


def _nearest_gap(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance on S^1 from each angle of ``a`` to the nearest of sorted ``b``."""
    ext = np.concatenate([b[-1:] - TWO_PI, b, b[:1] + TWO_PI])
    i = np.searchsorted(ext, a)
    return np.minimum(np.abs(ext[i] - a), np.abs(a - ext[i - 1]))


def compare_functions(f, g, samples: int = 4096) -> FunctionComparison:
    """Compare two functions (pieces, DiameterFunction or PiecewiseSinusoid).

    On each interval of the common refinement of the breakpoints the
    difference is one sinusoid ``w . n(phi)``, whose largest magnitude is at an
    end or where ``n(phi)`` is parallel to ``w``: that gives the exact sup
    norm. Values at ``samples`` evenly spaced angles of S^1 are compared too.
    """
    from shapediam.checks import integer

    samples = integer("samples", samples, low=2, high=10**7)
    f, g = _as_function(f), _as_function(g)
    scale = max(f.scale, g.scale)
    tf, tg = f.transitions, g.transitions
    same = len(tf) == len(tg) and (len(tf) == 0 or bool(np.all(_nearest_gap(tf, tg) <= ANGLE_TOL)))
    cuts = np.unique(np.concatenate([f.breakpoints, g.breakpoints, [0.0]]))
    ends = np.append(cuts[1:], TWO_PI)
    mids = 0.5 * (cuts + ends)
    w = f.vectors[f.piece_index(mids)] - g.vectors[g.piece_index(mids)]
    # |w . n(phi)| peaks where n(phi) = +-w/|w|, i.e. phi = atan2(w) - pi/2 (mod pi).
    peak = np.arctan2(w[:, 1], w[:, 0]) - PI / 2
    off = np.remainder(peak - cuts, PI)
    inside = off < ends - cuts
    cand = [np.abs(np.einsum("ij,ij->i", w, _normal(cuts))), np.abs(np.einsum("ij,ij->i", w, _normal(ends))),
            np.where(inside, np.hypot(w[:, 0], w[:, 1]), 0.0)]
    sup = float(np.max(cand))
    x = np.linspace(0, TWO_PI, samples, endpoint=False)
    samp = float(np.max(np.abs(f(x) - g(x))))
    return FunctionComparison(sup / scale, samp / scale, same, scale)
