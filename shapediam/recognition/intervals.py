"""Set-valued squeezing: where a squeeze sends an interval of orientations, exactly.

Rao & Goldberg (Sections 3.1.1-3.2) model a squeeze by the transfer function
``Gamma``, a step function of the jaw orientation; a plan then tracks one
stable orientation per part. Their Section 4 notes that non-polygonal parts
may have flat regions in the diameter function. A part squeezed inside a
*partial* plateau (both jaws on arcs about one centre over directions short
of the circle, e.g. a circular sector) does not turn
(:mod:`shapediam.recognition.arc_squeeze`), so after such a squeeze its
orientation is known only up to an interval. This module tracks those sets.

An :class:`Atom` is one part with an orientation interval ``[lo, hi]`` modulo
pi (a point when ``lo == hi``). One squeeze maps an interval through the
left-closed pieces of ``Gamma`` (``ArcTransferFunction.intervals``, or the
steps of a polygon's :class:`~shapediam.recognition.squeeze.TransferFunction`):
every step piece the interval meets contributes its resting orientation (a
point), every plateau piece contributes the overlap itself (``Gamma`` is the
identity there), each with its reading ``sigma``. The image is a finite union
of atoms, and it is exact up to the tolerance policy: a closed overlap
contains the right end of a left-closed plateau piece (a set of measure
zero), and, as :mod:`shapediam.recognition.verify` does for its steps, an
interval within ``tie`` (``ANGLE_TOL``) of a piece boundary also meets the
piece on the boundary's other side, since float rounding decides it.

A curve of constant width has no boundary at all: ``Gamma`` is the identity
everywhere and its one representative step start at 0
(:class:`~shapediam.recognition.arc_squeeze.ArcTransferFunction`) is not a
boundary here.

Not :mod:`shapediam.recognition.angle_sets`: its ``IntervalSet`` is a set of
grasp angles (a resolving set ``R(e)`` of the graph of stable diameters),
half-open intervals with no part, which nothing squeezes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shapediam.errors import InvalidInputError, InvalidTypeError
from shapediam.recognition.arc_squeeze import ArcTransferFunction
from shapediam.recognition.squeeze import TransferFunction
from shapediam.tolerance import ANGLE_TOL, length_tol

__all__ = ["Atom", "squeeze_interval", "grasp", "first_grasp", "boundaries_for", "pieces", "overlaps", "sigma_gap",
           "sigma_equivalent"]

PI = math.pi


def _angle(name: str, x) -> float:
    if isinstance(x, bool) or not isinstance(x, (int, float, np.integer, np.floating)):
        raise InvalidTypeError(f"{name} must be a real number, got {type(x).__name__}")
    x = float(x)
    if not math.isfinite(x):
        raise InvalidInputError(f"{name} must be finite, got {x!r}")
    return x


def _normalise(lo: float, hi: float) -> tuple[float, float]:
    """``[lo, hi]`` shifted by a multiple of pi so that ``0 <= lo < pi``; ``(0, pi)`` for the whole circle."""
    if hi - lo >= PI:
        return 0.0, PI
    k = math.floor(lo / PI)
    lo2, hi2 = lo - k * PI, hi - k * PI
    if lo2 >= PI:  # rounding of lo - k pi just below a multiple of pi
        lo2, hi2 = lo2 - PI, hi2 - PI
    if lo2 < 0.0:
        lo2, hi2 = lo2 + PI, hi2 + PI
        if lo2 >= PI:  # a hair below 0 rounds up to pi: that is 0
            lo2, hi2 = 0.0, hi2 - lo2
    return lo2, max(hi2, lo2)


@dataclass(frozen=True)
class Atom:
    """One part with its orientation known to lie in ``[lo, hi]`` modulo pi.

    Normalised on construction: ``0 <= lo < pi`` and ``lo <= hi < lo + pi``
    (``hi`` passes pi when the interval wraps), or ``(0, pi)`` for the whole
    circle. ``lo == hi`` is a single orientation.
    """

    part: int
    lo: float
    hi: float

    def __post_init__(self):
        if isinstance(self.part, bool) or not isinstance(self.part, (int, np.integer)) or self.part < 0:
            raise InvalidInputError(f"an atom's part must be a non-negative index, got {self.part!r}")
        lo, hi = _angle("lo", self.lo), _angle("hi", self.hi)
        if hi < lo:
            raise InvalidInputError(f"an atom needs lo <= hi, got [{lo!r}, {hi!r}]")
        lo, hi = _normalise(lo, hi)
        object.__setattr__(self, "part", int(self.part))
        object.__setattr__(self, "lo", lo)
        object.__setattr__(self, "hi", hi)

    @property
    def width(self) -> float:
        return self.hi - self.lo

    @property
    def is_point(self) -> bool:
        return self.hi == self.lo

    def contains(self, phi: float, tol: float = ANGLE_TOL) -> bool:
        """Whether orientation ``phi`` (mod pi) lies in ``[lo - tol, hi + tol]``."""
        x = (float(phi) - self.lo + tol) % PI - tol
        return x <= self.width + tol or self.width >= PI


def pieces(tf) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None:
    """The left-closed pieces of ``Gamma`` over ``[0, pi)``: starts, is-plateau, target, reading (each ``(k,)``).

    ``None`` for a curve of constant width (no boundary: the identity).
    A polygon's :class:`~shapediam.recognition.squeeze.TransferFunction` gives
    its steps (none a plateau).
    """
    if isinstance(tf, ArcTransferFunction):
        if tf.kind == "constant":
            return None
        s, flat, z, r = tf.intervals
        return np.asarray(s, float), np.asarray(flat) > 0, np.asarray(z, float), np.asarray(r, float)
    if isinstance(tf, TransferFunction):
        b = np.asarray(tf.boundaries, float)
        return b, np.zeros(len(b), bool), np.asarray(tf.fixed_points, float), np.asarray(tf.step_diameters, float)
    raise InvalidTypeError(f"tf must be a TransferFunction or ArcTransferFunction, got {type(tf).__name__}")


def _constant_width(tf) -> float:
    return float(tf.intervals[3][0])


def _merge(items: list[tuple[float, float, float]], scale: float) -> list[tuple[float, float, float]]:
    """Union of normalised ``(lo, hi, reading)`` that overlap (to ANGLE_TOL) with equal readings, sorted by lo.

    Equal readings means within the length tolerance of the part: where
    intervals overlap they are one physical orientation, so their readings
    differ by rounding only. The wider interval's reading is kept.
    """
    tol = length_tol(scale)
    items = sorted(items)
    out: list[list[float]] = []
    for lo, hi, r in items:
        if out and lo <= out[-1][1] + ANGLE_TOL and abs(r - out[-1][2]) <= tol:
            cur = out[-1]
            if hi - lo > cur[1] - cur[0]:
                cur[2] = r
            cur[1] = max(cur[1], hi)
        else:
            out.append([lo, hi, r])
    # An interval passing pi may swallow the first ones (they lie one turn on).
    while len(out) > 1 and out[0][0] + PI <= out[-1][1] + ANGLE_TOL and abs(out[0][2] - out[-1][2]) <= tol:
        first = out.pop(0)
        if first[1] - first[0] > out[-1][1] - out[-1][0]:
            out[-1][2] = first[2]
        out[-1][1] = max(out[-1][1], first[1] + PI)
    res = []
    for lo, hi, r in out:
        lo, hi = _normalise(lo, hi)
        res.append((lo, hi, r))
    return sorted(res)


def squeeze_interval(tf, lo: float, hi: float, tie: float = ANGLE_TOL) -> list[tuple[float, float, float]]:
    """Image of the orientations ``[lo, hi]`` under one squeeze: ``(lo', hi', reading)`` per atom.

    Parameters
    ----------
    tf : TransferFunction or ArcTransferFunction
        Any kind: ``"steps"``, ``"constant"`` or ``"plateaus"``.
    lo, hi : float
        ``lo <= hi``; an interval of pi or more is the whole circle.
    tie : float
        A piece boundary within ``tie`` of the interval counts on both sides
        (the tolerance policy's ``ANGLE_TOL``; 0 gives the exact left-closed
        pieces).

    Returns
    -------
    list of (float, float, float)
        Sorted by ``lo'``, overlapping atoms of one reading merged, each
        normalised as :class:`Atom` is: a step piece met gives its resting
        orientation (``lo' == hi'``) and reading, a plateau piece met gives the
        overlap with ``[lo, hi]`` (the identity) and the plateau's reading.
    """
    lo, hi = _angle("lo", lo), _angle("hi", hi)
    if hi < lo:
        raise InvalidInputError(f"squeeze_interval needs lo <= hi, got [{lo!r}, {hi!r}]")
    tie = _angle("tie", tie)
    if tie < 0:
        raise InvalidInputError(f"tie must be >= 0, got {tie!r}")
    pc = pieces(tf)
    lo, hi = _normalise(lo, hi)
    if pc is None:  # constant width: the identity, one reading
        return [(lo, hi, _constant_width(tf))]
    s, flat, z, r = pc
    e = np.append(s[1:], s[0] + PI)
    scale = float(tf.d.scale)
    if hi - lo >= PI:  # every piece, once, in full
        items = [(a, b, rr) if f else (zz, zz, rr) for a, b, f, zz, rr in zip(s, e, flat, z, r)]
        return _merge([(*_normalise(float(a), float(b)), float(rr)) for a, b, rr in items], scale)
    items = []
    for m in (-1, 0, 1):  # [lo, hi] lies in [0, 2 pi): one turn either side covers it
        for a, b, f, zz, rr in zip(s + m * PI, e + m * PI, flat, z, r):
            if not (a <= hi + tie and b > lo - tie):
                continue
            if f:
                lo2, hi2 = min(max(lo, a), b), max(min(hi, b), a)
            else:
                lo2 = hi2 = float(zz)
            items.append((*_normalise(float(lo2), float(hi2)), float(rr)))
    return _merge(items, scale)


def _check_tfs(tfs) -> list:
    tfs = list(tfs)
    for t in tfs:
        pieces(t)  # type check
    return tfs


def grasp(tfs, atoms, theta: float, delta: float = 0.0) -> list[tuple[Atom, float]]:
    """Rotate every atom by ``theta`` (+- ``delta``) and squeeze: the image atoms with their readings.

    Parameters
    ----------
    tfs : sequence of TransferFunction or ArcTransferFunction
        One per part; ``Atom.part`` indexes it.
    atoms : iterable of Atom
    theta : float
        Relative gripper rotation.
    delta : float
        Rotation error bound: the image covers every error in
        ``[-delta, delta]`` (each atom widened to ``[lo + theta - delta, hi +
        theta + delta]``).

    Returns
    -------
    list of (Atom, float)
        Per part, the merged images (:func:`squeeze_interval`), sorted by part
        then ``lo``.
    """
    tfs = _check_tfs(tfs)
    theta, delta = _angle("theta", theta), _angle("delta", delta)
    if delta < 0:
        raise InvalidInputError(f"delta must be >= 0, got {delta!r}")
    by_part: dict[int, list] = {}
    for a in atoms:
        if not isinstance(a, Atom):
            raise InvalidTypeError(f"atoms must be Atoms, got {type(a).__name__}")
        if a.part >= len(tfs):
            raise InvalidInputError(f"atom of part {a.part}, but only {len(tfs)} transfer functions")
        by_part.setdefault(a.part, []).extend(
            squeeze_interval(tfs[a.part], a.lo + theta - delta, a.hi + theta + delta))
    out = []
    for p in sorted(by_part):
        for lo, hi, r in _merge(by_part[p], float(tfs[p].d.scale)):
            out.append((Atom(p, lo, hi), r))
    return out


def first_grasp(tfs) -> list[tuple[Atom, float]]:
    """The first squeeze from an unknown orientation: every resting point and every plateau, per part."""
    tfs = _check_tfs(tfs)
    return [(Atom(p, lo, hi), r) for p, tf in enumerate(tfs) for lo, hi, r in squeeze_interval(tf, 0.0, PI)]


def boundaries_for(tfs, atoms, delta: float = 0.0) -> np.ndarray:
    """Rotations ``theta`` in ``[0, pi)`` where :func:`grasp`'s outcome structure changes, sorted, ``(m,)``.

    An end of a rotated (and ``delta``-widened) atom crosses a piece start
    ``s`` of its part's ``Gamma``: ``theta = s - lo + delta`` or ``theta = s -
    hi - delta`` modulo pi. Between consecutive values every atom meets the
    same pieces, so the midpoints are the candidate rotations. A curve of
    constant width contributes nothing (no boundary).
    """
    tfs = _check_tfs(tfs)
    delta = _angle("delta", delta)
    vals = []
    for a in atoms:
        if not isinstance(a, Atom):
            raise InvalidTypeError(f"atoms must be Atoms, got {type(a).__name__}")
        pc = pieces(tfs[a.part])
        if pc is None:
            continue
        s = pc[0]
        vals.append(s - a.lo + delta)
        vals.append(s - a.hi - delta)
    if not vals:
        return np.zeros(0)
    out = np.unique(np.remainder(np.concatenate(vals), PI))
    return out[out < PI]


def overlaps(tf, lo: float, hi: float) -> list[tuple[float, float, float, float]]:
    """The exact left-closed pieces ``[lo, hi]`` meets (no tie), one row each: ``(lo', hi', reading, length)``.

    ``length`` is the measure of ``[lo, hi]`` in the piece (0 for a point
    ``lo == hi``, which meets exactly one piece); images as in
    :func:`squeeze_interval`, not merged. For the measure-weighted
    (noise-free) walks of :mod:`shapediam.recognition.verify`.
    """
    lo, hi = _normalise(_angle("lo", lo), _angle("hi", hi))
    pc = pieces(tf)
    if pc is None:
        return [(lo, hi, _constant_width(tf), hi - lo)]
    s, flat, z, r = pc
    e = np.append(s[1:], s[0] + PI)
    out = []
    for m in (-1, 0, 1):
        for a, b, f, zz, rr in zip(s + m * PI, e + m * PI, flat, z, r):
            if lo == hi:
                if not a <= lo < b:
                    continue
            elif not (a < hi and b > lo):
                continue
            lo2, hi2 = max(lo, a), min(hi, b)
            img = _normalise(float(lo2), float(hi2)) if f else (float(zz), float(zz))
            out.append((*img, float(rr), float(hi2 - lo2)))
    return out


def _stable_sets(tf) -> list[tuple[float, float]]:
    pc = pieces(tf)
    if pc is None:
        return [(0.0, PI)]
    s, flat, z, _ = pc
    e = np.append(s[1:], s[0] + PI)
    return [(float(a), float(b)) if f else (float(zz), float(zz)) for a, b, f, zz in zip(s, e, flat, z)]


def _sigma_steps(tf) -> tuple[np.ndarray, np.ndarray]:
    pc = pieces(tf)
    if pc is None:
        return np.zeros(1), np.array([_constant_width(tf)])
    return pc[0], pc[3]


def _sigma_at(starts, readings, y):
    i = np.searchsorted(starts, np.remainder(y, PI), side="right") - 1
    return readings[np.where(i < 0, len(starts) - 1, i)]


def sigma_gap(tfa, tfb, t: float) -> float:
    """``max_y |sigma_a(y + t) - sigma_b(y)|`` over ``[0, pi)``, breakpoints within ANGLE_TOL counted as one.

    Lemma 5 of Rao & Goldberg with the shift ``t = phi_a - phi_b`` of two
    stable orientations: their resolving set at threshold ``c`` is empty
    exactly when this is ``<= c``.
    """
    sa, ra = _sigma_steps(tfa)
    sb, rb = _sigma_steps(tfb)
    br = np.unique(np.concatenate([np.remainder(sa - t, PI), sb]))
    ends = np.append(br[1:], br[0] + PI)
    keep = ends - br > ANGLE_TOL
    if not keep.any():
        keep[:] = True
    mid = ((br + ends) / 2)[keep]
    return float(np.max(np.abs(_sigma_at(sa, ra, mid + t) - _sigma_at(sb, rb, mid))))


def sigma_equivalent(tfa, tfb, threshold: float) -> bool:
    """Whether some stable orientations of two parts have an empty resolving set at ``threshold``.

    Stable orientations are continua on plateaus, so the pairs are searched
    by their shift ``t = phi_a - phi_b``: :func:`sigma_gap` is piecewise
    constant in ``t``, changing only where breakpoints of the two sigma
    functions align (``t = s_a - s_b``), and the realisable shifts ``S_a -
    S_b`` form intervals whose ends are differences of resting orientations
    and plateau ends. Testing every alignment and every end, and the
    midpoints between consecutive ones, decides it exactly.
    """
    Sa, Sb = _stable_sets(tfa), _stable_sets(tfb)
    diffs = [(a0 - b1, a1 - b0) for a0, a1 in Sa for b0, b1 in Sb]
    sa, sb = _sigma_steps(tfa)[0], _sigma_steps(tfb)[0]
    cand = np.concatenate([(sa[:, None] - sb[None, :]).ravel(), [x for ab in diffs for x in ab]])
    cand = np.unique(np.remainder(cand, PI))
    cand = np.concatenate([cand, (cand + np.append(cand[1:], cand[0] + PI)) / 2])
    for t in cand:
        if any(((t - lo + ANGLE_TOL) % PI) - ANGLE_TOL <= hi - lo + ANGLE_TOL or hi - lo >= PI for lo, hi in diffs) \
                and sigma_gap(tfa, tfb, float(t)) <= threshold:
            return True
    return False
