"""Squeezing generalized parts: Gamma with plateaus, constant width, the simulator.

The gripper model is that of :mod:`shapediam.recognition.squeeze` (Rao & Goldberg,
Sections 3.1.1-3.2): a frictionless quasi-static squeeze turns the part
towards a local minimum of the jaw distance ``d`` and stops where ``d`` stops
falling. For a part bounded by segments and arcs (Section 4) ``d`` may have a
*plateau*: both jaws on arcs about one centre, ``d`` constant. There the jaws
exert no torque, so

* ``Gamma`` is the identity on a plateau, and every orientation of it is
  stable (a continuum, not an isolated minimum);
* an orientation outside turns downhill and stops at the first isolated
  minimum or at the end of a plateau it descends into (a *wall* side);
* a plateau end whose outer side falls away (a *drop* side) bounds a step,
  like a maximum of ``d``. A plateau with two walls is a *valley*, with two
  drops a *ridge*, with one of each a *shelf* (:func:`plateau_mechanics`).

A curve of constant width is one plateau: it never turns and every reading is
its width. For recognition its orientation is unobservable, so one
representative stable orientation (0, step ``[0, pi)``) describes it exactly:
the graph, the planners and the verifier, which see a part only through its
readings and steps, treat it exactly; only the orientation a leaf reports is
the representative. Parts with a plateau that is not the whole circle come to
rest in a continuum of orientations: the finite-state attributes (steps,
stable orientations) refuse them (:class:`PlateauError`); the graph, the
planners and the verifier take them through orientation sets instead
(:mod:`shapediam.recognition.intervals`,
:mod:`shapediam.recognition.planning.plateaus`), as do the transfer function
and the simulator here.

Plateau ends belong to the plateau (``Gamma(s) = s``): a convention on a
measure-zero set, as the left-closed steps of :mod:`shapediam.recognition.squeeze` are.
"""

from __future__ import annotations

import math

import numpy as np

from shapediam.errors import InvalidInputError, InvalidTypeError
from shapediam.geometry import GeneralizedDiameterFunction, GeneralizedPolygon, arc_width_bruteforce, generalized_diameter_function
from shapediam.recognition.squeeze import TransferFunction
from shapediam.tolerance import ANGLE_TOL, length_tol

__all__ = ["ArcTransferFunction", "PlateauError", "arc_transfer_function", "plateau_mechanics", "arc_d_equivalent",
           "squeeze", "execute_plan", "as_parts"]

PI = math.pi


class PlateauError(InvalidInputError):
    """A part whose diameter function has a plateau short of the whole circle, asked for finitely many states."""


def _ro(a):
    a = np.array(a, dtype=float)
    a.setflags(write=False)
    return a


def _flat_runs(d: GeneralizedDiameterFunction) -> list[tuple[int, int]]:
    """Maximal cyclic runs ``(first, last)`` of flat pieces (``l = 0``), in piece order."""
    flat = d.l == 0
    if not flat.any() or flat.all():
        return []
    Z = d.Z
    j0 = int(np.flatnonzero(~flat)[0])  # start on a sloped piece so no run is cut by the wrap
    runs, cur = [], None
    for k in range(1, Z + 1):
        j = (j0 + k) % Z
        if flat[j]:
            cur = (j, j) if cur is None else (cur[0], j)
        elif cur is not None:
            runs.append(cur)
            cur = None
    return runs


def _rises_outward(d: GeneralizedDiameterFunction, j: int, x: float, outward: int) -> bool:
    """Does sloped piece ``j`` of ``d`` rise when leaving a plateau at ``x`` in direction ``outward`` (+-1)?

    First order by the slope ``-l sin(x + alpha)``; where it vanishes (to the
    length tolerance), second order by ``d'' = -l cos(x + alpha)``.
    """
    ph = x + d.alpha[j]
    slope = -d.l[j] * math.sin(ph)
    if abs(slope) > length_tol(d.scale):
        return outward * slope > 0
    return -d.l[j] * math.cos(ph) > 0


def plateau_mechanics(d: GeneralizedDiameterFunction) -> list[dict]:
    """Each plateau of ``d`` with what a squeeze does beside it.

    Parameters
    ----------
    d : GeneralizedDiameterFunction

    Returns
    -------
    list of dict
        ``start``, ``end`` (``end`` may pass pi), ``d``, ``left`` and ``right``
        (``"wall"``: ``d`` rises leaving the plateau that way, so the
        neighbouring step squeezes into the plateau's end; ``"drop"``: it
        falls, the end bounds a step) and ``kind`` (``"valley"``, ``"ridge"``,
        ``"shelf"``, or ``"constant"`` for a curve of constant width).
    """
    if not isinstance(d, GeneralizedDiameterFunction):
        raise InvalidTypeError(f"d must be a GeneralizedDiameterFunction, got {type(d).__name__}")
    if len(d.plateaus) and bool(np.all(d.l == 0)):
        s, e, v = d.plateaus[0]
        return [{"start": float(s), "end": float(e), "d": float(v), "left": None, "right": None, "kind": "constant"}]
    out = []
    for first, last in _flat_runs(d):
        jl, jr = (first - 1) % d.Z, (last + 1) % d.Z
        s = float(d.transitions[first])
        e = float(d.ends[last]) + (PI if last < first else 0.0)
        left = "wall" if _rises_outward(d, jl, float(d.ends[jl]), -1) else "drop"
        right = "wall" if _rises_outward(d, jr, float(d.transitions[jr]), +1) else "drop"
        kind = {("wall", "wall"): "valley", ("drop", "drop"): "ridge"}.get((left, right), "shelf")
        out.append({"start": s, "end": e, "d": float(d.c[first]), "left": left, "right": right, "kind": kind})
    out.sort(key=lambda r: r["start"])
    return out


def _intervals(d: GeneralizedDiameterFunction, mech: list[dict]):
    """Gamma as left-closed intervals of ``[0, pi)``: starts, is-plateau, target, reading (each ``(k,)``).

    Step boundaries are the isolated maxima and the plateau ends; each step
    between them squeezes to its one isolated minimum, or to the end of a
    plateau it walls (it descends into it).
    """
    marks = [(float(b) % PI, "max", None) for b in d.maxima]
    for r in mech:
        marks.append((r["start"] % PI, "start", r))
        marks.append((r["end"] % PI, "end", r))
    marks.sort(key=lambda m: (m[0], m[1] != "end"))  # an end before a start at one angle: the run is closed first
    minima = np.asarray(d.minima, float)
    rows = []  # (start, is plateau, resting orientation, reading)
    for k, (a, kind, r) in enumerate(marks):
        b = marks[(k + 1) % len(marks)][0] + (PI if k + 1 == len(marks) else 0.0)
        if kind == "start":
            rows.append((a, True, math.nan, r["d"]))
            continue
        if b - a <= ANGLE_TOL and kind == "end":
            continue  # a plateau ends where the next begins: no step between them
        ahead = np.remainder(minima - a, PI)
        cands = list(minima[(ahead > 0) & (ahead < b - a)])
        if kind == "end" and r["right"] == "wall":
            cands.append(r["end"] % PI)
        nxt = marks[(k + 1) % len(marks)]
        if nxt[1] == "start" and nxt[2]["left"] == "wall":
            cands.append(nxt[2]["start"] % PI)
        if len(cands) != 1:
            raise InvalidInputError(f"the step of Gamma from {a:.17g} holds {len(cands)} resting orientations, not "
                                    "one: the critical points of d do not alternate")
        z = float(cands[0])
        rows.append((a, False, z, float(d(z))))
    starts, flat, target, value = zip(*rows)
    order = np.argsort(starts, kind="stable")
    return tuple(_ro(np.asarray(x, float)[order]) for x in (starts, flat, target, value))


class ArcTransferFunction(TransferFunction):
    """Gamma and sigma of a generalized part (:mod:`.arc_squeeze`).

    Parameters
    ----------
    d : GeneralizedDiameterFunction

    Attributes
    ----------
    kind : str
        ``"steps"`` (no plateau: exactly :class:`~shapediam.recognition.squeeze.TransferFunction`
        on ``d``), ``"constant"`` (constant width: Gamma the identity, one
        representative step ``[0, pi)`` at orientation 0 with sigma the width)
        or ``"plateaus"`` (some plateau short of the circle: Gamma and sigma
        evaluate, the finite-state attributes raise :class:`PlateauError`).
    mechanics : list of dict
        :func:`plateau_mechanics` of ``d``.
    intervals : tuple of four ``(k,)`` arrays
        Left-closed pieces of Gamma over ``[0, pi)``: starts, is-plateau (1.0
        for the identity), resting orientation (nan on a plateau), reading.
    """

    def __init__(self, d: GeneralizedDiameterFunction):
        if not isinstance(d, GeneralizedDiameterFunction):
            raise InvalidTypeError(f"d must be a GeneralizedDiameterFunction, got {type(d).__name__}")
        self.mechanics = plateau_mechanics(d)
        if not self.mechanics:
            self.kind = "steps"
            super().__init__(d)
        elif self.mechanics[0]["kind"] == "constant":
            self.kind = "constant"
            self.d = d
            self._b, self._z, self._dz = _ro([0.0]), _ro([0.0]), _ro([self.mechanics[0]["d"]])
        else:
            self.kind = "plateaus"
            self.d = d
        self.intervals = _intervals(d, self.mechanics) if self.kind == "plateaus" else \
            (self._b, _ro(np.full(len(self._b), float(self.kind == "constant"))),
             _ro(np.where(self.kind == "constant", math.nan, self._z)), self._dz)

    def __getattr__(self, name):
        # Only reached for attributes never set: the steps of a part with a partial plateau.
        if name in ("_b", "_z", "_dz") and self.__dict__.get("kind") == "plateaus":
            self._finite()
        raise AttributeError(name)

    def _finite(self):
        if self.kind == "plateaus":
            s, e = next((r["start"], r["end"]) for r in self.mechanics)
            raise PlateauError(f"the part's diameter function is flat on [{s:.6g}, {e:.6g}] (both jaws on arcs about "
                               "one centre), short of the whole circle: squeezed there the part rests at any of a "
                               "continuum of orientations, so it has no finite set of stable orientations (the "
                               "graph, the planners and the verifier take it as orientation sets; what needs "
                               "finitely many states, such as orienting it, does not)")

    @property
    def boundaries(self) -> np.ndarray:
        self._finite()
        return self._b

    @property
    def fixed_points(self) -> np.ndarray:
        self._finite()
        return self._z

    @property
    def step_diameters(self) -> np.ndarray:
        self._finite()
        return self._dz

    def step_index(self, phi) -> np.ndarray:
        self._finite()
        return super().step_index(phi)

    def _piece(self, phi):
        x = np.remainder(np.asarray(phi, float), PI)
        s = self.intervals[0]
        i = np.searchsorted(s, x, side="right") - 1
        return x, np.where(i < 0, len(s) - 1, i)

    def __call__(self, phi):
        """``Gamma(phi)`` in ``[0, pi)``: the identity on plateaus, vectorised."""
        if self.kind == "steps":
            return super().__call__(phi)
        x, i = self._piece(phi)
        v = np.where(self.intervals[1][i] > 0, x, self.intervals[2][i])
        return v if np.ndim(v) else float(v)

    def sigma(self, phi):
        """``d(Gamma(phi))``; on a plateau the plateau's value."""
        if self.kind == "steps":
            return super().sigma(phi)
        _, i = self._piece(phi)
        v = self.intervals[3][i]
        return v if np.ndim(v) else float(v)

    def stable(self) -> dict:
        """Stable orientations: isolated minima ``(m,)`` and plateau intervals ``(p, 2)`` (ends may pass pi)."""
        return {"minima": _ro(self.d.minima),
                "plateaus": _ro([[r["start"], r["end"]] for r in self.mechanics]).reshape(-1, 2)}

    def __repr__(self) -> str:
        return f"ArcTransferFunction(kind={self.kind!r}, plateaus={len(self.mechanics)})"


def arc_transfer_function(part) -> ArcTransferFunction:
    """Gamma of a :class:`~shapediam.geometry.GeneralizedPolygon` or its diameter function."""
    if isinstance(part, GeneralizedPolygon):
        part = generalized_diameter_function(part)
    return ArcTransferFunction(part)


def _essential(d: GeneralizedDiameterFunction) -> np.ndarray:
    """Transitions where the sinusoid really changes (``l``, ``c`` or the slope), ``(k,)``.

    A Reuleaux polygon's transitions pass from one plateau to an equal one:
    the function does not change there, so they are not compared.
    """
    prev = np.roll(np.arange(d.Z), 1)
    tol = length_tol(d.scale)
    same = (np.abs(d.l - d.l[prev]) <= tol) & (np.abs(d.c - d.c[prev]) <= tol) & (np.abs(d.slope_jumps) <= tol)
    return d.transitions[~same]


def arc_d_equivalent(A, B) -> list[float]:
    """Shifts ``t`` in ``[0, pi)`` with ``d_B(phi) = d_A(phi + t)`` for all ``phi`` (d-equivalence, 3.2 of [1]_).

    The essential transitions (:func:`_essential`) must coincide under the
    shift, and on every piece of ``B`` the piece of ``A`` it meets has the same
    ``l``, the same ``c`` and the same value and slope at the piece's midpoint
    (which, with ``l`` and ``c``, fixes the phase ``alpha``). Two constant
    functions of one value agree under every shift: ``[0.0]`` is returned.

    Parameters
    ----------
    A, B : GeneralizedPolygon or GeneralizedDiameterFunction

    Returns
    -------
    list of float
    """
    dA, dB = (generalized_diameter_function(X) if isinstance(X, GeneralizedPolygon) else X for X in (A, B))
    for name, x in (("A", dA), ("B", dB)):
        if not isinstance(x, GeneralizedDiameterFunction):
            raise InvalidTypeError(f"{name} must be a GeneralizedPolygon or its diameter function, "
                                   f"got {type(x).__name__}")
    tol = length_tol(max(dA.scale, dB.scale))
    ea, eb = _essential(dA), _essential(dB)
    if len(ea) != len(eb):
        return []
    if not len(ea):
        return [0.0] if abs(float(dA(0.0)) - float(dB(0.0))) <= tol else []
    out = []
    for t in np.remainder(ea - eb[0], PI):
        shifted = np.sort(np.remainder(eb + t, PI))
        gap = np.abs(np.remainder(shifted[:, None] - ea[None, :] + PI / 2, PI) - PI / 2).min(axis=1)
        if np.any(gap > 2 * ANGLE_TOL):
            continue
        mids = eb + np.diff(np.append(eb, eb[0] + PI)) / 2
        ja, jb = dA.piece_index(mids + t), dB.piece_index(mids)
        if (np.all(np.abs(dA.l[ja] - dB.l[jb]) <= tol) and np.all(np.abs(dA.c[ja] - dB.c[jb]) <= tol)
                and np.all(np.abs(dA(mids + t) - dB(mids)) <= tol)
                and np.all(np.abs(dA.derivative(mids + t) - dB.derivative(mids)) <= tol)):
            out.append(float(t))
    return out


# -- the simulator: brute-force descent of the exact support width ------------------------------------
_GOLD = (math.sqrt(5) - 1) / 2


def _golden(w, a: float, b: float) -> float:
    c, e = b - _GOLD * (b - a), a + _GOLD * (b - a)
    wc, we = w(c), w(e)
    while b - a > ANGLE_TOL:
        if wc <= we:
            b, e, we = e, c, wc
            c = b - _GOLD * (b - a)
            wc = w(c)
        else:
            a, c, wc = c, e, we
            e = a + _GOLD * (b - a)
            we = w(e)
    return (a + b) / 2


def _stop(w, near: float, far: float, tiny: float) -> float:
    """Where a descent from ``near`` stops in a bracket ``[near, far]`` (either order) holding the minimum.

    Golden section finds a minimiser ``r``; when ``far`` is as low as ``r`` to
    the length tolerance the bottom is flat (a plateau), and the squeeze
    stops at its end nearest the start: bisection for the first point within
    ``tiny`` of the bottom. A smooth minimum rises by about ``l step^2 / 2``
    (far above ``tiny``) over the bracket, so it keeps ``r``.
    """
    r = _golden(w, min(near, far), max(near, far))
    low = w(r)
    if abs(w(far) - low) > tiny:
        return r
    lo, hi = near, r  # w(lo) above the bottom, w(hi) on it
    while abs(hi - lo) > ANGLE_TOL:
        mid = (lo + hi) / 2
        if w(mid) - low <= tiny:
            hi = mid
        else:
            lo = mid
    return hi


def squeeze(part: GeneralizedPolygon, phi: float, step: float | None = None, chunk: int = 64) -> float:
    """Final jaw orientation (mod pi) of a quasi-static frictionless squeeze of a generalized part.

    Walks downhill on the exact support width
    (:func:`~shapediam.geometry.arc_width_bruteforce`, no feature order) by
    ``step`` radians, ``chunk`` steps per evaluation, then locates the stop
    (:func:`_stop`); an orientation where the width is flat to the length
    tolerance a walking step away on both sides (a plateau) does not turn.
    Independent of :class:`ArcTransferFunction`: its check.

    Parameters
    ----------
    part : GeneralizedPolygon
    phi : float
    step : float, optional
        Walking step; default :data:`shapediam.recognition.simulate.WALK_STEP`.

    Returns
    -------
    float in ``[0, pi)``
    """
    from shapediam.checks import positive, real
    from shapediam.recognition.simulate import _FALL_FRACTION, _PROBE, WALK_STEP

    if not isinstance(part, GeneralizedPolygon):
        raise InvalidTypeError(f"part must be a GeneralizedPolygon, got {type(part).__name__}")
    phi = real("phi", phi)
    step = WALK_STEP if step is None else positive("step", step)
    ws = lambda x: arc_width_bruteforce(part, np.atleast_1d(np.asarray(x, float)))  # noqa: E731
    w = lambda x: float(ws(x)[0])  # noqa: E731
    tiny = _FALL_FRACTION * length_tol(part.size)
    w0 = w(phi)
    for probe in (_PROBE, step):
        wp, wm = ws([phi + probe, phi - probe])
        if wp < w0 - tiny and not (wm < w0 - tiny and wm < wp):
            direction = 1.0
            break
        if wm < w0 - tiny:
            direction = -1.0
            break
    else:
        if abs(wp - w0) <= tiny and abs(wm - w0) <= tiny:
            return float(np.remainder(phi, PI))  # flat on both sides: no torque
        return float(np.remainder(_golden(w, phi - _PROBE, phi + _PROBE), PI))
    cur, k0 = w0, 0
    while k0 * step < 2 * PI:
        ks = np.arange(k0 + 1, k0 + chunk + 1)
        seq = np.concatenate([[cur], ws(phi + direction * step * ks)])
        rise = np.flatnonzero(seq[1:] >= seq[:-1] - tiny)
        if len(rise):  # stopped falling: the stop lies within the last two steps
            k = k0 + int(rise[0]) + 1
            near = phi + direction * step * max(k - 2, 0)
            return float(np.remainder(_stop(w, near, phi + direction * step * k, tiny), PI))
        cur, k0 = float(seq[-1]), k0 + chunk
    raise RuntimeError("squeeze did not settle")  # pragma: no cover - d has period pi


def execute_plan(part: GeneralizedPolygon, plan, *, eps: float | None = None, rotation_error: float = 0.0,
                 rng=None, phi0: float | None = None):
    """:func:`shapediam.recognition.simulate.execute_plan` for a generalized part: same draws, exact arc widths."""
    from shapediam.checks import instance, nonnegative, real, seed
    from shapediam.recognition.plan import GraspNode, Leaf, Plan

    instance("plan", plan, Plan)
    rng = np.random.default_rng(seed("rng", rng))
    eps = plan.eps if eps is None else nonnegative("eps", eps)
    rotation_error = nonnegative("rotation_error", rotation_error)
    phi = float(rng.uniform(0, PI)) if phi0 is None else real("phi0", phi0)
    node, trace, first = plan.root, [], True
    while isinstance(node, GraspNode):
        err = 0.0 if first else float(rng.uniform(-rotation_error, rotation_error))
        phi = squeeze(part, phi + (0.0 if first else node.grasp) + err)
        reading = float(arc_width_bruteforce(part, [phi])[0]) + float(rng.uniform(-eps, eps))
        trace.append({"grasp": float(node.grasp), "phi": phi, "reading": reading})
        node = node.choose(reading)
        first = False
    if not isinstance(node, Leaf):
        raise InvalidInputError(f"plan node is neither a grasp nor a leaf: {node!r}")
    return node.parts, trace


def as_parts(records) -> list:
    """Parts for the planners and the verifier from :func:`shapediam.io.read_parts` (``bulges=True``).

    A polygon record is returned as it is; a part with bulges becomes a
    :class:`shapediam.io.Part` holding its
    :class:`~shapediam.geometry.GeneralizedPolygon` (convexity checked here,
    the part's name in the message).
    """
    from shapediam.io import ArcPart, Part
    from shapediam.geometry import generalized_parts

    out = []
    for p in records:
        if isinstance(p, ArcPart):
            (name, g), = generalized_parts([p])
            out.append(Part(name, g))
        else:
            out.append(p)
    return out
