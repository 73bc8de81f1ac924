"""Theorems 1-3 of Rao & Goldberg for generalized polygons (Section 4, "Non-polygonal parts").

Write a function of the piece form as ``f(phi) = u_j . n(phi) + c_j`` on
``[s_j, e_j)``, ``n(phi) = (-sin phi, cos phi)``, ``u_j = l_j (sin alpha_j,
cos alpha_j)`` (so ``u . n = l cos(phi + alpha)``). As a measure on S^1,

    ``f + f'' = sum_j J_j delta(phi - phi_j) + c_j [on piece j]``,

with ``J_j`` the jump of ``f'`` at breakpoint ``phi_j``.

Theorem 1 analog (:func:`validate_generalized`)
-----------------------------------------------
``f`` is the diameter function of a convex generalized polygon if and only if
it is continuous, positive, has period pi, and ``f + f''`` is a non-negative
measure: every slope jump ``J_j >= 0`` and every ``c_j >= 0``. The closure
condition ``int (f + f'') e^{i phi} = 0`` is checked too; integration by parts
shows it holds for every continuous periodic ``f`` of this form, so it is a
certificate of the pieces' arithmetic rather than an extra restriction.

*Proof.* Necessity: ``d(phi) = h(u) + h(-u)`` for the support function ``h``
of the part, ``u = n(phi)``, and ``h + h''`` is the part's radius-of-curvature
measure ``rho`` (a point mass of the segment's length at a segment's normal,
density ``r`` over an arc's normals, nothing at a vertex); so ``d + d'' =
rho(nu) + rho(nu + pi) >= 0`` and ``d`` has period pi. Sufficiency: ``h = f / 2``
has ``h + h'' = (f + f'') / 2 >= 0``, hence is the support function of a convex
body, centrally symmetric, whose width is ``f``. Its curvature measure is
atomic plus piecewise constant, so the body is a generalized polygon: a
segment of length ``J_j / 2`` at normals ``phi_j + pi/2`` and ``phi_j + 3 pi/2``,
an arc of radius ``c_j / 2`` over each piece's normals, vertices where
``c_j = 0`` (:func:`part_with_diameter_function` builds it and checks its
exact diameter function against ``f``).

Theorem 2 analog (:func:`determined_by_d`)
------------------------------------------
``d`` determines ``rho(nu) + rho(nu + pi)``: the orientations of the segments
and the summed length of the segments of one orientation (the slope jumps,
Lemma 2's ``t``), the sums of radii of curvature at opposite normals (``c_j``),
and the perimeter by Cauchy-Barbier, ``int_0^pi d``. It does not determine
``rho`` itself (Theorem 3 analog, :func:`generalized_family`): splitting each
atom of mass ``w`` at a normal as ``w (1 + t k_j) / 2`` there and
``w (1 - t k_j) / 2`` opposite keeps ``d``; the part closes whenever
``sum_j k_j w_j D_j = 0`` (``D_j`` the atom's displacement), a linear condition
with a null space as soon as there are three atoms (an arc may be cut into
three). Curves of constant width are the case ``d = const``: the disc (``t =
0``) and every Reuleaux polygon of one width share it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from shapediam.errors import FileFormatError, InvalidDiameterFunctionError, InvalidInputError, UniqueFamilyError
from shapediam.geometry.arc_diameter import GeneralizedDiameterFunction, generalized_diameter_function
from shapediam.geometry.arcs import GeneralizedPolygon
from shapediam.tolerance import ANGLE_TOL, length_tol

__all__ = ["ArcSinusoid", "GeneralizedValidity", "validate_generalized", "part_with_diameter_function",
           "determined_by_d", "generalized_family", "parse_generalized_function", "function_records"]

PI = math.pi
TWO_PI = 2 * PI
#: Angles at which a constructed part's function is compared with the input (as Theorem 1's certificate).
N_COMPARE = 4096


def _ro(a) -> np.ndarray:
    a = np.array(a, dtype=float)
    a.setflags(write=False)
    return a


def _fmt(x: float) -> str:
    return f"{x:.6g}"


def _n(phi):
    return np.stack([-np.sin(phi), np.cos(phi)], axis=-1)


def _dn(phi):
    return np.stack([-np.cos(phi), -np.sin(phi)], axis=-1)


class ArcSinusoid:
    """A function ``u_j . n(phi) + c_j`` on consecutive pieces covering ``[0, pi)`` or ``[0, 2 pi)``.

    Parameters
    ----------
    breakpoints : (B,) float
        Piece starts, ``breakpoints[0] = 0``, increasing; the last piece ends at ``period``.
    vectors : (B, 2) float
        ``u_j``.
    c : (B,) float
    period : float
        pi or 2 pi: the interval the pieces cover (the function is extended periodically).
    """

    def __init__(self, breakpoints, vectors, c, period: float):
        self.breakpoints = _ro(breakpoints)
        self.vectors = _ro(vectors)
        self.c = _ro(c)
        self.period = float(period)
        self.scale = float(np.max(np.hypot(self.vectors[:, 0], self.vectors[:, 1]) + np.abs(self.c)))
        self.tol = length_tol(self.scale)

    @classmethod
    def from_pieces(cls, starts, ends, l, alpha, c) -> "ArcSinusoid":
        """From rows ``(start, end, l, alpha, c)`` covering ``[0, pi)`` or ``[0, 2 pi)`` without gaps.

        Raises
        ------
        InvalidInputError
            Non-finite numbers, ``l < 0``, a gap, an overlap, an empty piece or a wrong cover.
        """
        from shapediam.checks import array

        s = array("start", starts, ndim=1, min_len=1)
        e, l, a, c = (array(k, v, shape=s.shape) for k, v in (("end", ends), ("l", l), ("alpha", alpha), ("c", c)))
        if np.any(l < 0):
            raise InvalidInputError(f"piece {int(np.flatnonzero(l < 0)[0])}: l must be >= 0")
        if np.any(e - s <= ANGLE_TOL):
            raise InvalidInputError(f"piece {int(np.flatnonzero(e - s <= ANGLE_TOL)[0])} is empty (end <= start)")
        if abs(s[0]) > ANGLE_TOL:
            raise InvalidInputError(f"the first piece must start at 0, not {_fmt(s[0])}")
        gap = np.flatnonzero(np.abs(s[1:] - e[:-1]) > ANGLE_TOL)
        if gap.size:
            i = int(gap[0])
            raise InvalidInputError(f"piece {i + 1} starts at {_fmt(s[i + 1])} but piece {i} ends at {_fmt(e[i])}: "
                                    "pieces must follow each other without gaps or overlaps")
        period = next((p for p in (PI, TWO_PI) if abs(e[-1] - p) <= ANGLE_TOL), None)
        if period is None:
            raise InvalidInputError(f"the pieces must cover [0, pi) or [0, 2 pi); the last ends at {_fmt(e[-1])}")
        u = np.column_stack([l * np.sin(a), l * np.cos(a)])
        return cls(np.concatenate([[0.0], s[1:]]), u, c, period)

    @classmethod
    def from_function(cls, d: GeneralizedDiameterFunction) -> "ArcSinusoid":
        p = d.pieces
        return cls.from_pieces(p[:, 0], p[:, 1], p[:, 2], p[:, 3], p[:, 4])

    @property
    def ends(self) -> np.ndarray:
        return _ro(np.append(self.breakpoints[1:], self.period))

    def piece_index(self, phi) -> np.ndarray:
        x = np.remainder(np.asarray(phi, float), self.period)
        return np.clip(np.searchsorted(self.breakpoints, x, side="right") - 1, 0, len(self.breakpoints) - 1)

    def __call__(self, phi):
        phi = np.asarray(phi, float)
        j = self.piece_index(phi)
        v = np.sum(self.vectors[j] * _n(phi), axis=-1) + self.c[j]
        return v if v.ndim else float(v)

    def _sides(self):
        """Left and right limits of ``f`` and ``f'`` at each breakpoint, ``(B,)`` each."""
        b = self.breakpoints
        prev = np.roll(np.arange(len(b)), 1)
        nb, db = _n(b), _dn(b)
        # The piece before breakpoint 0 is the last one, at the end of the period (n(pi) = -n(0)).
        at = b.copy()
        at[0] += self.period
        na, da = _n(at), _dn(at)
        right = np.sum(self.vectors * nb, axis=1) + self.c
        left = np.sum(self.vectors[prev] * na, axis=1) + self.c[prev]
        dright = np.sum(self.vectors * db, axis=1)
        dleft = np.sum(self.vectors[prev] * da, axis=1)
        return left, right, dleft, dright

    # Cached: _atoms reads one slope jump per piece, and recomputing all of them each time was
    # quadratic in the number of pieces (the arrays are read-only, the attributes set once).
    @cached_property
    def value_jumps(self) -> np.ndarray:
        """``f(phi_j+) - f(phi_j-)``: 0 for a width function, ``(B,)``."""
        left, right, _, _ = self._sides()
        return _ro(right - left)

    @cached_property
    def slope_jumps(self) -> np.ndarray:
        """``f'(phi_j+) - f'(phi_j-)``: the point masses of ``f + f''``, ``(B,)``."""
        _, _, dl, dr = self._sides()
        return _ro(dr - dl)

    def minimum(self) -> tuple[float, float]:
        """``(min f, where)`` over every piece's closure: its ends and its trough (``u . n = -|u|``) if inside."""
        best = (math.inf, 0.0)
        for u, c, lo, hi in zip(self.vectors, self.c, self.breakpoints, self.ends):
            cand = [lo, hi]
            if np.hypot(*u) > 0:
                at = math.atan2(u[0], -u[1])  # n(at) = -u / |u|
                at = lo + (at - lo) % TWO_PI
                if at < hi:
                    cand.append(at)
            for x in cand:
                v = float(u @ np.array([-math.sin(x), math.cos(x)]) + c)
                if v < best[0]:
                    best = (v, float(x))
        return best

    def closure_moment(self) -> complex:
        """``int_{S^1} (f + f'') e^{i phi}``, in closed form from the jumps and the densities (0 when continuous)."""
        b, e = self.breakpoints, self.ends
        reps = 2 if self.period == PI else 1
        total = 0j
        for k in range(reps):
            sign = (-1) ** k  # f has period pi; e^{i (phi + pi)} = -e^{i phi}
            total += sign * np.sum(self.slope_jumps * np.exp(1j * b))
            total += sign * np.sum(self.c * (np.exp(1j * e) - np.exp(1j * b)) / 1j)
        # Value jumps contribute f + f'' a dipole; a valid f has none, so no term here.
        return complex(total)

    def pi_pieces(self):
        """Pieces ``(start, end, u, c)`` on ``[0, pi)`` (the 2 pi form cut at pi), for the construction."""
        out = []
        for s, e, u, c in zip(self.breakpoints, self.ends, self.vectors, self.c):
            if s >= PI - ANGLE_TOL:
                break
            out.append((float(s), float(min(e, PI)), u, float(c)))
        return out


def _as_function(f) -> ArcSinusoid:
    if isinstance(f, ArcSinusoid):
        return f
    if isinstance(f, GeneralizedDiameterFunction):
        return ArcSinusoid.from_function(f)
    if isinstance(f, dict):
        return parse_generalized_function(f)
    raise InvalidInputError(f"expected an ArcSinusoid, a GeneralizedDiameterFunction or a record, got "
                            f"{type(f).__name__}")


def _period_failure(f: ArcSinusoid) -> list[str]:
    """For the 2 pi form: pieces on ``[pi, 2 pi)`` must repeat those on ``[0, pi)`` (``u -> -u``, same ``c``)."""
    if f.period == PI:
        return []
    cuts = np.unique(np.concatenate([f.breakpoints[f.breakpoints < PI], f.breakpoints[f.breakpoints >= PI] - PI,
                                     [PI]]))
    mids = (cuts[:-1] + cuts[1:]) / 2
    j0, j1 = f.piece_index(mids), f.piece_index(mids + PI)
    du = np.hypot(*(f.vectors[j0] + f.vectors[j1]).T)
    dc = np.abs(f.c[j0] - f.c[j1])
    bad = np.flatnonzero((du > f.tol) | (dc > f.tol))
    return [f"not of period pi: f(phi + pi) differs from f(phi) on [{_fmt(cuts[i])}, {_fmt(cuts[i + 1])})"
            for i in bad[:3]]


@dataclass(frozen=True)
class GeneralizedValidity:
    """Answer of :func:`validate_generalized`.

    Attributes
    ----------
    valid : bool
    reasons : tuple of str
    transitions, slope_jumps : (Z,) float
        Breakpoints in ``[0, pi)`` and the point masses of ``f + f''`` there.
    densities : (P,) float
        ``c_j``: the density of ``f + f''`` on each piece of ``[0, pi)``.
    closure : float
        ``|int (f + f'') e^{i phi}|`` relative to the scale.
    part : GeneralizedPolygon or None
        The centrally symmetric part with ``f`` (valid only).
    max_error : float or None
        Largest ``|d_part - f|`` at N_COMPARE angles, relative to the scale.
    """

    valid: bool
    reasons: tuple
    transitions: np.ndarray
    slope_jumps: np.ndarray
    densities: np.ndarray
    closure: float
    part: GeneralizedPolygon | None = None
    max_error: float | None = None

    def __bool__(self) -> bool:
        return self.valid

    def as_dict(self) -> dict:
        """The fields ``shapediam validate`` prints for the generalized piece form."""
        out = {"valid": self.valid, "reasons": list(self.reasons), "form": "generalized",
               "transitions": [float(x) for x in self.transitions],
               "slope_jumps": [float(x) for x in self.slope_jumps],
               "densities": [float(x) for x in self.densities], "closure": float(self.closure)}
        if self.valid:
            out["vertices"] = self.part.vertices.tolist()
            out["bulges"] = self.part.bulges.tolist()
            out["max_error"] = float(self.max_error)
        return out


def validate_generalized(f) -> GeneralizedValidity:
    """Decide whether ``f`` is the diameter function of a generalized polygon; build one (Theorem 1 analog).

    Parameters
    ----------
    f : ArcSinusoid, GeneralizedDiameterFunction or a function record

    Returns
    -------
    GeneralizedValidity
        Valid only when the conditions of the module docstring hold *and* the
        constructed part's exact diameter function matches ``f`` at
        N_COMPARE angles within the length tolerance (a certificate).
    """
    f = _as_function(f)
    reasons = []
    vj, sj = f.value_jumps, f.slope_jumps
    for x, v in zip(f.breakpoints, vj):
        if abs(v) > f.tol:
            reasons.append(f"not continuous: f jumps by {_fmt(v)} at phi = {_fmt(x)} (a width function is continuous)")
    reasons += _period_failure(f)
    fmin, at = f.minimum()
    if fmin <= f.tol:
        reasons.append(f"not positive: f({_fmt(at)}) = {_fmt(fmin)}")
    half = f.breakpoints < PI - ANGLE_TOL
    phi, jumps = f.breakpoints[half], sj[half]
    for x, J in zip(phi, jumps):
        if J < -f.tol:
            reasons.append(f"f + f'' has a negative point mass {_fmt(J)} at phi = {_fmt(x)}: the slope jumps down, "
                           "and a convex part's slope jumps up by the length of its segments there")
    dens = f.c[half]
    for s, e, cj in zip(f.breakpoints[half], f.ends[half], dens):
        if cj < -f.tol:
            reasons.append(f"f + f'' has negative density {_fmt(cj)} on [{_fmt(s)}, {_fmt(e)}): radii of curvature "
                           "cannot be negative")
    # The zero function has scale 0 (its moment is 0 too); it is already refused as not positive.
    closure = abs(f.closure_moment()) / f.scale if f.scale > 0 else 0.0
    if not reasons and closure > 8 * ANGLE_TOL * len(f.breakpoints):
        reasons.append(f"the closure moment int (f + f'') e^(i phi) is {_fmt(closure)} (relative), not 0")
    if reasons:
        return GeneralizedValidity(False, tuple(reasons), _ro(phi), _ro(jumps), _ro(dens), closure)
    part = _build(f, None)
    d = generalized_diameter_function(part)
    grid = np.linspace(0, PI, N_COMPARE, endpoint=False)
    err = float(np.max(np.abs(d(grid) - f(grid))))
    if err > f.tol:
        reasons.append(f"the conditions hold but the constructed part's diameter function differs from f by "
                       f"{_fmt(err / f.scale)} (relative)")
        return GeneralizedValidity(False, tuple(reasons), _ro(phi), _ro(jumps), _ro(dens), closure)
    return GeneralizedValidity(True, (), _ro(phi), _ro(jumps), _ro(dens), closure, part, err / f.scale)


def part_with_diameter_function(f) -> GeneralizedPolygon:
    """The centrally symmetric generalized polygon with diameter function ``f``.

    Raises
    ------
    InvalidDiameterFunctionError
        ``f`` is not one; ``reasons`` says why.
    """
    v = validate_generalized(f)
    if not v.valid:
        raise InvalidDiameterFunctionError("not the diameter function of a generalized polygon: "
                                           + "; ".join(v.reasons), list(v.reasons))
    return v.part


# -- the construction: atoms of the curvature measure -------------------------------------------
def _atoms(f: ArcSinusoid, split: int = 1):
    """The atoms of ``(f + f'') / 1`` on ``[0, pi)``: ``(kind, nu_start, nu_width, weight)``.

    A segment atom (slope jump ``J``) sits at normal ``phi + pi/2`` with width 0;
    an arc atom covers a piece's normals ``[s + pi/2, e + pi/2)`` with density
    ``c``, cut into ``split`` equal sub-arcs.
    """
    out = []
    sj = f.slope_jumps
    for j, (s, e, _, c) in enumerate(f.pi_pieces()):  # pi_pieces are the first pieces, in order
        J = float(sj[j])
        if J > f.tol:
            out.append(("segment", s + PI / 2, 0.0, J))
        if c > f.tol:
            w = (e - s) / split
            out += [("arc", s + PI / 2 + k * w, w, c) for k in range(split)]
    return out


def _displacement(kind, nu, width, weight):
    """Boundary displacement of an atom of unit share: a segment ``weight`` along ``nu + pi/2``; an arc of radius weight."""
    if kind == "segment":
        return weight * np.array([-math.sin(nu), math.cos(nu)])
    return weight * np.array([math.cos(nu + width) - math.cos(nu), math.sin(nu + width) - math.sin(nu)])


def _build(f: ArcSinusoid, delta) -> GeneralizedPolygon:
    """The part whose atom ``i`` takes share ``(1 + delta_i) / 2`` at its normal and ``(1 - delta_i) / 2`` opposite."""
    atoms = _atoms(f, 1 if delta is None else delta[1])
    k = np.zeros(len(atoms)) if delta is None else delta[0]
    elems = []
    for (kind, nu, width, w), di in zip(atoms, k):
        elems.append((nu, kind, width, w * (1 + di) / 2))
        elems.append((nu + PI, kind, width, w * (1 - di) / 2))
    elems.sort(key=lambda t: (t[0], t[1] != "segment"))
    tol = f.tol
    pts, bul, at = [], [], np.zeros(2)
    for nu, kind, width, w in elems:
        if w <= tol:
            continue  # a share of zero: the neighbours meet at a vertex
        pts.append(at.copy())
        bul.append(0.0 if kind == "segment" else math.tan(width / 4))
        at = at + _displacement(kind, nu, width, w)
    return GeneralizedPolygon(np.array(pts), bul)


def generalized_family(f, t: float, split: int | None = None) -> GeneralizedPolygon:
    """A member of a one-parameter family of generalized polygons with diameter function ``f`` (Theorem 3 analog).

    Parameters
    ----------
    f : ArcSinusoid, GeneralizedDiameterFunction or a function record
        A valid function (:func:`validate_generalized`).
    t : float
        In ``(-1, 1)``; ``t = 0`` is the centrally symmetric part.
    split : int, optional
        Cut every arc atom into this many sub-arcs; default 1, or 3 when
        fewer than three atoms leave no free direction.

    Raises
    ------
    UniqueFamilyError
        The atoms' displacements have no null space (two segment atoms: a parallelogram).
    InvalidInputError
        ``t`` outside ``(-1, 1)``.
    """
    from shapediam.checks import real

    t = real("t", t)
    if not -1 < t < 1:
        raise InvalidInputError(f"t must be in (-1, 1), got {t!r}")
    f = _as_function(f)
    part_with_diameter_function(f)  # refuses an invalid f with its reasons
    for sp in ([split] if split else [1, 3]):
        atoms = _atoms(f, sp)
        M = np.array([_displacement(*a) for a in atoms]).T  # (2, K)
        if M.shape[1] < 3:
            continue
        _, sv, vt = np.linalg.svd(M)
        rank = int(np.sum(sv > f.tol))
        if rank < M.shape[1]:
            k = vt[-1]
            k = k / np.max(np.abs(k))
            k = k * np.sign(k[np.flatnonzero(np.abs(k) > 0.5)[0]])
            return _build(f, (t * k, sp))
    raise UniqueFamilyError("the diameter function has one part only (its curvature measure has two atoms: "
                            "a parallelogram)")


def determined_by_d(f) -> dict:
    """What a diameter function determines of every generalized polygon having it (Theorem 2 analog).

    Returns
    -------
    dict
        ``segment_orientations`` (orientations in ``[0, pi)`` of the segments),
        ``segment_lengths`` (``t``: summed length of the parallel segments there),
        ``radius_sums`` (rows ``(start, end, c)``: radius of curvature at normal
        ``nu`` plus that at ``nu + pi``, for ``phi`` in the range, ``nu = phi + pi/2``),
        ``perimeter`` (Cauchy-Barbier, ``int_0^pi d``) and ``constant_width``
        (the width when ``d`` is constant, else None).
    """
    f = _as_function(f)
    atoms = _atoms(f)
    seg = [(nu - PI / 2, w) for kind, nu, _, w in atoms if kind == "segment"]
    arcs = [(s, e, c) for s, e, _, c in f.pi_pieces() if c > f.tol]
    per = 0.0
    for s, e, u, c in f.pi_pieces():
        # int_s^e u . n = u . (cos e - cos s, sin e - sin s)
        per += float(u[0] * (math.cos(e) - math.cos(s)) + u[1] * (math.sin(e) - math.sin(s))) + c * (e - s)
    flat = all(np.hypot(*u) <= f.tol for u in f.vectors) and np.ptp(f.c) <= f.tol
    return {"segment_orientations": [float(x) for x, _ in seg], "segment_lengths": [float(w) for _, w in seg],
            "radius_sums": [[float(s), float(e), float(c)] for s, e, c in arcs], "perimeter": per,
            "constant_width": float(f.c[0]) if flat else None}


# -- reading the piece form --------------------------------------------------------------------
def function_records(data, source: str = "function file") -> tuple[list[dict], bool]:
    """The records of a parsed generalized function file (``shapediam/schemas/arc_function.json``)."""
    from shapediam.schemas import check

    check("arc_function", data, source)
    return (list(data), True) if isinstance(data, list) else ([data], False)


def parse_generalized_function(data, source: str = "function") -> ArcSinusoid:
    """One record ``{"pieces": [{"start", "end", "l", "alpha", "c"}, ...]}`` (``docs/formats.md``).

    ``c`` may be left out of a piece (0). Raises FileFormatError (structure)
    or InvalidInputError (gaps, ``l < 0``, non-finite) naming ``source``.
    """
    records, many = function_records(data, source)
    if many:
        raise FileFormatError(f"{source}: holds a list of {len(records)} function records, not one")
    rows = np.array([[float(p[k]) for k in ("start", "end", "l", "alpha")] + [float(p.get("c", 0.0))]
                     for p in records[0]["pieces"]])
    try:
        return ArcSinusoid.from_pieces(*rows.T)
    except InvalidInputError as exc:
        raise type(exc)(f"{source}: {exc}") from None
