"""Piecewise sinusoids on S^1: the functions a user offers as diameter functions.

A *piecewise sinusoid* is ``f(phi) = l_j cos(phi + alpha_j)`` on ``[b_j, b_{j+1})``,
``l_j > 0``, the form of a polygon's diameter function (Rao & Goldberg [1]_, Section 1.2,
Lemma 2: on one piece ``d(phi) = u . n(phi)`` with ``n(phi) = (-sin phi, cos phi)`` and ``u``
the piece's antipodal vector). Whether such an ``f`` *is* a polygon's diameter function is
Theorem 1 (:mod:`shapediam.shape.validity`); this module is the function itself:

- :class:`PiecewiseSinusoid`: the pieces on S^1 (given on ``[0, pi)`` as ``shapediam diameter``
  prints them, or on ``[0, 2 pi)``, Theorem 1's form), merged where nothing changes, with the
  exact quantities Theorem 1 speaks of: transitions Phi(f) and ``Z``, value and slope jumps at
  them, local minima MIN(f) and maxima MAX(f), the infimum (one-sided limits included).
- :func:`function_records`, :func:`parse_function`, :func:`read_function`: the
  diameter-function file of ``docs/formats.md`` (schema ``shapediam/schemas/function.json``).

It builds on :mod:`shapediam.geometry.diameter` (a :class:`~shapediam.geometry.diameter.DiameterFunction`
converts both ways) and imports nothing from ``shape``.

References
----------
.. [1] A. S. Rao and K. Y. Goldberg, "Shape from Diameter: Recognizing
   Polygonal Parts with a Parallel-Jaw Gripper", 1993.
"""

from __future__ import annotations

import math
from functools import cached_property

import numpy as np

from shapediam.errors import FileFormatError, InvalidDiameterFunctionError, InvalidInputError
from shapediam.geometry.diameter import DiameterFunction
from shapediam.tolerance import ANGLE_TOL, length_tol, mod_2pi, mod_pi

__all__ = ["PiecewiseSinusoid", "function_records", "parse_function", "read_function"]


PI = math.pi
TWO_PI = 2 * math.pi


def _ro(a, dtype=float) -> np.ndarray:
    a = np.array(a, dtype=dtype)
    a.setflags(write=False)
    return a


def _normal(phi):
    """``n(phi) = (-sin phi, cos phi)``: ``f = u . n`` on a piece, ``(..., 2)``."""
    phi = np.asarray(phi, float)
    return np.stack([-np.sin(phi), np.cos(phi)], axis=-1)


def _direction(phi):
    """``e(phi) = (cos phi, sin phi)``: ``f' = -u . e`` on a piece, ``(..., 2)``."""
    phi = np.asarray(phi, float)
    return np.stack([np.cos(phi), np.sin(phi)], axis=-1)


def _vector(l, alpha):
    """Antipodal vector ``u`` of ``l cos(phi + alpha)`` (diameter.py's convention)."""
    return np.column_stack([l * np.sin(alpha), l * np.cos(alpha)])


def _fmt(x: float) -> str:
    return f"{x:.6g}"


class PiecewiseSinusoid:
    """A piecewise sinusoid on S^1 = ``[0, 2 pi)``, pieces merged, exactly.

    Piece ``j`` is ``f(phi) = u_j . n(phi) = l_j cos(phi + alpha_j)`` on
    ``[b_j, b_{j+1})``, the last wrapping to ``b_0 + 2 pi``. Adjacent pieces
    with the same sinusoid (value and slope agreeing at the breakpoint within
    :func:`shapediam.tolerance.length_tol` of the largest ``l``) are merged:
    a breakpoint where the parameters do not change is not a transition.

    Use :meth:`from_pieces` (spec's ``[0, pi)`` pieces or the paper's S^1
    form) or :func:`parse_function`.

    Parameters
    ----------
    breakpoints : (N,) float
        Strictly increasing in ``[0, 2 pi)``.
    vectors : (N, 2) float
        ``u_j``; ``l_j = |u_j|``, ``alpha_j = atan2(u_x, u_y)``.
    form : {"pi", "2pi"}
        Whether the user gave one period ``[0, pi)`` (then ``f`` on S^1 is its
        period-pi extension and a jump at 0 means "not period pi") or S^1.
    scale : float, optional
        Length scale of the tolerances (default: the largest ``l``).
    """

    def __init__(self, breakpoints, vectors, form: str = "2pi", scale: float | None = None):
        b = np.asarray(breakpoints, float)
        u = np.asarray(vectors, float).reshape(-1, 2)
        if b.ndim != 1 or len(b) != len(u) or len(b) < 1:
            raise InvalidInputError("breakpoints and vectors must have one length >= 1")
        if np.any(np.diff(b) <= 0) or b[0] < 0 or b[-1] >= TWO_PI:
            raise InvalidInputError("breakpoints must increase strictly within [0, 2 pi)")
        if form not in ("pi", "2pi"):
            raise InvalidInputError(f"form must be 'pi' or '2pi', got {form!r}")
        self.form = form
        self.scale = float(scale) if scale is not None else float(np.max(np.hypot(u[:, 0], u[:, 1])))
        self.tol = length_tol(self.scale)
        b, u = self._merge(b, u)
        self._b = _ro(b)
        self._u = _ro(u)

    # -- construction --------------------------------------------------------------
    def _merge(self, b, u):
        """Drop breakpoints at which neither value nor slope changes (one pass, O(N))."""
        du = u - np.roll(u, 1, axis=0)
        same = (np.abs(np.einsum("ij,ij->i", du, _normal(b))) <= self.tol) & (
            np.abs(np.einsum("ij,ij->i", du, _direction(b))) <= self.tol)
        if np.all(same):
            # One sinusoid all round: keep a single breakpoint (not a transition).
            return b[:1], u[:1]
        # Piece i-1 continues through a dropped b_i; for i = 0 the wrapping
        # piece takes over [0, b_1).
        return b[~same], u[~same]

    @classmethod
    def from_pieces(cls, starts, ends, l, alpha, scale: float | None = None) -> "PiecewiseSinusoid":
        """From rows ``(start, end, l, alpha)`` covering ``[0, pi)`` or ``[0, 2 pi)``.

        Rows are sorted by start; consecutive rows must meet within
        ``ANGLE_TOL``. A cover of ``[0, pi)`` is extended to S^1 by period pi
        (``f(phi + pi) = f(phi)``: vector ``-u``).

        Raises
        ------
        InvalidInputError
            Non-finite numbers, ``l <= 0``, empty pieces, gaps, overlaps, or a
            cover of neither ``[0, pi)`` nor ``[0, 2 pi)``.
        """
        s, e, l, a = (np.asarray(x, float).ravel() for x in (starts, ends, l, alpha))
        if not (len(s) == len(e) == len(l) == len(a)) or len(s) == 0:
            raise InvalidInputError("a function needs at least one piece, each with start, end, l and alpha")
        for name, arr in (("start", s), ("end", e), ("l", l), ("alpha", a)):
            if not np.all(np.isfinite(arr)):
                i = int(np.flatnonzero(~np.isfinite(arr))[0])
                raise InvalidInputError(f"piece {i}: '{name}' is not a finite number ({arr[i]})")
        bad = np.flatnonzero(l <= 0)
        if len(bad):
            i = int(bad[0])
            raise InvalidInputError(
                f"piece {i}: amplitude l = {l[i]} must be > 0 (each piece is d = l cos(phi + alpha) with l > 0)")
        order = np.argsort(s, kind="stable")
        s, e, l, a = s[order], e[order], l[order], a[order]
        empty = np.flatnonzero(e <= s)
        if len(empty):
            i = int(empty[0])
            raise InvalidInputError(f"piece [{s[i]}, {e[i]}) is empty: start must be < end")
        if abs(s[0]) > ANGLE_TOL:
            raise InvalidInputError(f"the pieces must start at 0, the first starts at {s[0]}")
        for i in range(len(s) - 1):
            gap = s[i + 1] - e[i]
            if gap > ANGLE_TOL:
                raise InvalidInputError(f"gap between pieces: [{s[i]}, {e[i]}) then [{s[i + 1]}, {e[i + 1]})")
            if gap < -ANGLE_TOL:
                raise InvalidInputError(f"overlapping pieces: [{s[i]}, {e[i]}) and [{s[i + 1]}, {e[i + 1]})")
        if abs(e[-1] - PI) <= ANGLE_TOL:
            form = "pi"
        elif abs(e[-1] - TWO_PI) <= ANGLE_TOL:
            form = "2pi"
        else:
            raise InvalidInputError(f"the pieces must cover [0, pi) or [0, 2 pi); they end at {e[-1]}")
        # A piece shorter than ANGLE_TOL cannot be resolved (the tolerance
        # policy calls orientations that close equal): the next piece takes
        # its place, which moves d by at most l * ANGLE_TOL <= the length tolerance.
        long = (e - s) > ANGLE_TOL
        starts_ = s.copy()
        pending = None
        for i in range(len(s)):
            if not long[i]:
                pending = s[i] if pending is None else pending
            elif pending is not None:
                starts_[i], pending = pending, None
        starts_, l, a = starts_[long], l[long], a[long]
        starts_[0] = 0.0
        u = _vector(l, a)
        if form == "pi":
            starts_ = np.concatenate([starts_, starts_ + PI])
            u = np.vstack([u, -u])
        return cls(starts_, u, form=form, scale=scale if scale is not None else float(l.max()))

    @classmethod
    def from_diameter_function(cls, d: DiameterFunction) -> "PiecewiseSinusoid":
        """The S^1 form of a :class:`~shapediam.geometry.diameter.DiameterFunction`."""
        p = d.pieces
        return cls.from_pieces(p[:, 0], p[:, 1], p[:, 2], p[:, 3])

    # -- the pieces ------------------------------------------------------------------------
    @property
    def breakpoints(self) -> np.ndarray:
        """Starts of the merged pieces in ``[0, 2 pi)``, ``(N,)`` float."""
        return self._b

    @property
    def vectors(self) -> np.ndarray:
        """``u_j``, ``(N, 2)`` float."""
        return self._u

    @cached_property
    def l(self) -> np.ndarray:
        """Amplitudes ``l_j = |u_j|`` of the merged pieces, ``(N,)`` float."""
        return _ro(np.hypot(self._u[:, 0], self._u[:, 1]))

    @cached_property
    def alpha(self) -> np.ndarray:
        """Phases ``alpha_j`` in ``[0, 2 pi)`` of the merged pieces, ``(N,)`` float."""
        return _ro(mod_2pi(np.arctan2(self._u[:, 0], self._u[:, 1])))

    @cached_property
    def ends(self) -> np.ndarray:
        """End of each merged piece; the last is ``breakpoints[0] + 2 pi``, ``(N,)`` float."""
        return _ro(np.append(self._b[1:], self._b[0] + TWO_PI))

    @cached_property
    def value_jumps(self) -> np.ndarray:
        """``f(b_j+) - f(b_j-)`` at each breakpoint, ``(N,)`` float."""
        du = self._u - np.roll(self._u, 1, axis=0)
        return _ro(np.einsum("ij,ij->i", du, _normal(self._b)))

    @cached_property
    def slope_jumps(self) -> np.ndarray:
        """``f'(b_j+) - f'(b_j-)`` at each breakpoint, ``(N,)`` float."""
        du = self._u - np.roll(self._u, 1, axis=0)
        return _ro(-np.einsum("ij,ij->i", du, _direction(self._b)))

    @cached_property
    def is_transition(self) -> np.ndarray:
        """Breakpoints where the sinusoid changes (all but a lone kept one)."""
        m = (np.abs(self.value_jumps) > self.tol) | (np.abs(self.slope_jumps) > self.tol)
        m.setflags(write=False)
        return m

    @cached_property
    def transitions(self) -> np.ndarray:
        """Phi(f) on S^1, ``(Z,)`` float."""
        return _ro(self._b[self.is_transition])

    @property
    def Z(self) -> int:
        """The paper's size of f: the number of transitions on S^1."""
        return int(self.is_transition.sum())

    def piece_index(self, phi) -> np.ndarray:
        """Index of the merged piece containing each angle (left-closed, any real angles), int array."""
        x = mod_2pi(np.asarray(phi, float))
        j = np.searchsorted(self._b, x, side="right") - 1
        return np.where(j < 0, len(self._b) - 1, j)

    def __call__(self, phi):
        """``f(phi)``, vectorised, any real angles."""
        x = np.asarray(phi, float)
        v = np.einsum("...j,...j->...", self._u[self.piece_index(x)], _normal(x))
        return v if v.ndim else float(v)

    def derivative(self, phi):
        """``f'(phi)`` (right derivative at breakpoints)."""
        x = np.asarray(phi, float)
        v = -np.einsum("...j,...j->...", self._u[self.piece_index(x)], _direction(x))
        return v if v.ndim else float(v)

    def left_limits(self):
        """``f(b_j-)`` and ``f'(b_j-)`` at each breakpoint."""
        prev = np.roll(self._u, 1, axis=0)
        return (np.einsum("ij,ij->i", prev, _normal(self._b)),
                -np.einsum("ij,ij->i", prev, _direction(self._b)))

    def right_limits(self):
        """``f(b_j+)`` and ``f'(b_j+)`` at each breakpoint."""
        return (np.einsum("ij,ij->i", self._u, _normal(self._b)),
                -np.einsum("ij,ij->i", self._u, _direction(self._b)))

    # -- extrema -------------------------------------------------------------------------
    def _crests_troughs(self):
        """Interior crests (maxima) and troughs (minima) of every piece."""
        u = self._u
        # n(theta) is parallel to u at the crest, to -u at the trough.
        crest = mod_2pi(np.arctan2(u[:, 1], u[:, 0]) - PI / 2)
        trough = mod_2pi(crest + PI)
        out = []
        for at in (crest, trough):
            off = mod_2pi(at - self._b)  # distance past the piece's start
            inside = (off > ANGLE_TOL) & (off < (self.ends - self._b) - ANGLE_TOL)
            out.append(np.sort(mod_2pi(at[inside])))
        return out

    @cached_property
    def _breakpoint_kind(self) -> np.ndarray:
        """+1 local minimum, -1 local maximum, 0 neither, at each breakpoint.

        A side's behaviour comes from the value jump, else the one-sided slope,
        else the curvature ``f'' = -f`` (a zero slope on a positive piece is a
        crest: lower on that side).
        """
        lv, ls = self.left_limits()
        rv, rs = self.right_limits()
        tol = self.tol

        def side(jump, slope_sign, value):
            s = np.where(np.abs(slope_sign) > tol, np.sign(slope_sign), np.sign(-value))
            return np.where(np.abs(jump) > tol, np.sign(jump), s)

        # f(b) is the right limit (left-closed pieces).
        left = side(lv - rv, -ls, lv)  # sign of f(b - eps) - f(b)
        right = side(np.zeros_like(rv), rs, rv)  # sign of f(b + eps) - f(b)
        kind = np.zeros(len(self._b), int)
        kind[(left > 0) & (right > 0)] = 1
        kind[(left < 0) & (right < 0)] = -1
        kind[~self.is_transition] = 0
        return kind

    @cached_property
    def minima(self) -> np.ndarray:
        """MIN(f) on S^1, sorted, ``(.,)`` float."""
        _, troughs = self._crests_troughs()
        return _ro(np.sort(np.concatenate([troughs, self._b[self._breakpoint_kind == 1]])))

    @cached_property
    def maxima(self) -> np.ndarray:
        """MAX(f) on S^1, sorted, ``(.,)`` float."""
        crests, _ = self._crests_troughs()
        return _ro(np.sort(np.concatenate([crests, self._b[self._breakpoint_kind == -1]])))

    @cached_property
    def minima_off_transitions(self) -> np.ndarray:
        """Local minima inside pieces (troughs), on S^1: Theorem 1 (3) as printed forbids them."""
        return _ro(self._crests_troughs()[1])

    @cached_property
    def maxima_on_transitions(self) -> np.ndarray:
        """Local maxima at transitions, on S^1: Theorem 1 (3) as printed forbids them."""
        return _ro(self._b[self._breakpoint_kind == -1])

    @cached_property
    def minimum(self) -> tuple[float, float]:
        """``(inf f, where)`` over S^1, exactly: one-sided limits at breakpoints and troughs.

        Where the infimum is a left limit ``f(b-)`` at a breakpoint, ``where``
        is ``b``; :meth:`minimum_text` says which side.
        """
        val, at, _ = self._minimum_full
        return val, at

    @cached_property
    def _minimum_full(self) -> tuple[float, float, str]:
        troughs = self._crests_troughs()[1]
        at = np.concatenate([self._b, self._b, troughs])
        vals = np.concatenate([self.right_limits()[0], self.left_limits()[0], np.atleast_1d(self(troughs))])
        side = np.array([""] * len(self._b) + ["-"] * len(self._b) + [""] * len(troughs))
        i = int(np.argmin(vals))
        return float(vals[i]), float(at[i]), str(side[i])

    def minimum_text(self) -> str:
        """``"d(x) = v"`` for the infimum, ``"d(x-) = v"`` when it is approached from the left.

        For the ``[0, pi)`` form ``x`` is reduced mod pi and a left limit at 0
        is written at pi (the end of the period it closes), for S^1 input at 2 pi.
        """
        val, at, side = self._minimum_full
        top = PI if self.form == "pi" else TWO_PI
        x = float(np.remainder(at, top))
        if side == "-" and x <= ANGLE_TOL:
            where = "pi-" if self.form == "pi" else "2pi-"
        else:
            where = _fmt(x) + side
        return f"d({where}) = {_fmt(val)}"

    # -- views -----------------------------------------------------------------------------
    def transition_indices_mod_pi(self) -> np.ndarray:
        """Indices (into breakpoints) of one copy of each transition modulo pi, sorted mod pi."""
        idx = np.flatnonzero(self.is_transition)
        phi = mod_pi(self._b[idx])
        order = np.argsort(phi, kind="stable")
        idx, phi = idx[order], phi[order]
        keep = np.ones(len(phi), bool)
        keep[1:] = np.diff(phi) > ANGLE_TOL
        if len(phi) > 1 and phi[-1] > PI - ANGLE_TOL + phi[0]:
            keep[-1] = False
        return idx[keep]

    def transitions_mod_pi(self) -> tuple[np.ndarray, np.ndarray]:
        """Transitions reduced to ``[0, pi)`` and their slope jumps (first occurrence)."""
        idx = self.transition_indices_mod_pi()
        return _ro(mod_pi(self._b[idx])), _ro(self.slope_jumps[idx])

    def pieces(self, top: float | None = None) -> list[dict]:
        """Spec rows ``{"start", "end", "l", "alpha"}`` covering ``[0, top)``.

        ``top`` defaults to pi for the ``[0, pi)`` form and 2 pi for S^1 input.
        """
        if top is None:
            top = PI if self.form == "pi" else TWO_PI
        cuts = np.unique(np.concatenate([[0.0], self._b[self._b < top]]))
        rows = []
        for k, s in enumerate(cuts):
            e = cuts[k + 1] if k + 1 < len(cuts) else top
            j = int(self.piece_index(s))
            rows.append({"start": float(s), "end": float(e), "l": float(self.l[j]), "alpha": float(self.alpha[j])})
        return rows

    def to_diameter_function(self) -> DiameterFunction:
        """This function in the cyclic ``[0, pi)`` form of :mod:`shapediam.geometry.diameter`.

        Piece ``j`` of the result starts at the ``j``-th transition mod pi; for period-pi
        ``f`` it is ``f`` there (the vector of a copy at ``phi + pi`` is ``-u``).
        """
        idx = self.transition_indices_mod_pi()
        phi, jumps = mod_pi(self._b[idx]), self.slope_jumps[idx]
        if len(phi) == 0:
            raise InvalidDiameterFunctionError("a function without transitions is no diameter function")
        # The piece is the one starting at the kept breakpoint b, not the one found again at
        # phi = b - k pi: that can round to just below a breakpoint, onto the piece before it.
        k = np.rint((self._b[idx] - phi) / PI)
        u = np.where((k % 2 == 1)[:, None], -self._u[idx], self._u[idx])
        return DiameterFunction(phi, np.hypot(u[:, 0], u[:, 1]), np.arctan2(u[:, 0], u[:, 1]), perimeters=jumps)

    def __repr__(self) -> str:
        return f"PiecewiseSinusoid(Z={self.Z}, form={self.form!r})"


# -- reading a function ----------------------------------------------------------------------
def function_records(data, source: str = "function file") -> tuple[list[dict], bool]:
    """The function records of a parsed diameter-function file.

    A file is one record ``{"pieces": [{"start", "end", "l", "alpha"}, ...]}``
    or a non-empty list of them; a record may also carry the other fields
    ``shapediam diameter`` prints for a part (``name``, ``transitions``, ...),
    so that command's output is read as it is (``docs/formats.md``).

    Returns
    -------
    records : list of dict
        The records, in file order.
    many : bool
        Whether the file is a list (then ``shapediam validate`` prints a list).

    Raises
    ------
    FileFormatError
        The structure does not follow ``shapediam/schemas/function.json``
        (missing or unknown keys are named).
    """
    from shapediam.schemas import check

    check("function", data, source)
    return (list(data), True) if isinstance(data, list) else ([data], False)


def parse_function(data, source: str = "function") -> PiecewiseSinusoid:
    """Build the function of one record ``{"pieces": [{"start", "end", "l", "alpha"}, ...]}``.

    The pieces cover ``[0, pi)`` (what ``shapediam diameter`` prints) or
    ``[0, 2 pi)`` (Theorem 1's S^1 form). The other fields of a
    ``shapediam diameter`` record are accepted; any other key is an error.

    Raises
    ------
    FileFormatError
        The structure does not follow the format, or ``data`` is a list of
        records (read those with :func:`function_records`).
    InvalidInputError
        Non-finite numbers, ``l <= 0``, gaps, overlaps, wrong cover.
    """
    records, many = function_records(data, source)
    if many:
        raise FileFormatError(f"{source}: holds a list of {len(records)} function records, not one; "
                              "read it with function_records")
    rows = [[float(p[k]) for k in ("start", "end", "l", "alpha")] for p in records[0]["pieces"]]
    arr = np.array(rows, float)
    try:
        return PiecewiseSinusoid.from_pieces(arr[:, 0], arr[:, 1], arr[:, 2], arr[:, 3])
    except InvalidInputError as exc:
        raise type(exc)(f"{source}: {exc}") from None


def read_function(path) -> PiecewiseSinusoid:
    """Read a diameter-function file holding one record (``docs/formats.md``, "Diameter-function file")."""
    from shapediam.io import read_json

    return parse_function(read_json(path, "function file"), f"function file {str(path)!r}")


def _as_function(f) -> PiecewiseSinusoid:
    """``f`` as a :class:`PiecewiseSinusoid`: itself, a DiameterFunction's S^1 form, or parsed pieces."""
    if isinstance(f, PiecewiseSinusoid):
        return f
    if isinstance(f, DiameterFunction):
        return PiecewiseSinusoid.from_diameter_function(f)
    if isinstance(f, dict):
        return parse_function(f)
    if isinstance(f, list):
        return parse_function({"pieces": f})
    raise InvalidInputError(f"expected a PiecewiseSinusoid, DiameterFunction or pieces, got {type(f).__name__}")
