"""Generalized polygons: convex parts bounded by line segments and circular arcs.

Rao & Goldberg, Section 4 ("Non-polygonal parts"), after Laumond. A part is
its vertices (counter-clockwise) and one *bulge* per edge in the DXF polyline
convention (``docs/formats.md``, "Generalized parts"): ``b_i = tan(theta_i / 4)``
for the edge from vertex ``i`` to vertex ``i + 1``, ``theta_i`` in ``[0, 2 pi)``
the arc's included angle; ``b = 0`` is a segment, ``b = 1`` a half-disc and
``b > 0`` an arc bulging outward (counter-clockwise about its centre).

The boundary is described by its *features* in the order of their outward
normals ``nu``: a vertex supports the part over the normal range of its turn,
an arc of centre ``c`` and radius ``r`` over ``theta_i`` of normals, with
support point ``c + r u``; a segment supports it at one normal only. So the
support function is exactly ``h(u) = <p_k, u> + r_k`` for the feature ``k``
whose range holds ``u`` (``r_k = 0`` at a vertex): the identity every
diameter formula in :mod:`.arc_diameter` rests on.
"""

from __future__ import annotations

import math
from functools import cached_property

import numpy as np

from shapediam.errors import DegenerateGeometryError, GeometryError, InvalidInputError, InvalidTypeError
from shapediam.geometry.polygon import Polygon, as_points
from shapediam.tolerance import ANGLE_TOL, ARC_ROUNDING, length_tol

__all__ = ["GeneralizedPolygon", "generalized_parts", "disc", "reuleaux_polygon", "filleted_polygon"]

PI = math.pi
TWO_PI = 2 * PI


def _ro(a, dtype=float) -> np.ndarray:
    a = np.array(a, dtype=dtype)
    a.setflags(write=False)
    return a


def _wrap_pi(x):
    """To ``(-pi, pi]``."""
    return x - TWO_PI * np.ceil((x - PI) / TWO_PI)


def _bulge_array(bulges) -> np.ndarray:
    """The bulges as a float vector, refusing what the parts file refuses (strings, booleans, complex)."""
    if isinstance(bulges, (str, bytes, dict)) or not hasattr(bulges, "__len__"):
        raise GeometryError("bulges must be a list of numbers, one per edge")
    arr = np.asarray(bulges, dtype=object)
    if arr.ndim != 1:
        raise GeometryError("bulges must be a list of numbers, one per edge")
    for k, x in enumerate(arr):
        # bool is an int and '0.2' converts to float: both are refused, as in a parts file.
        if isinstance(x, (bool, np.bool_)) or not isinstance(x, (int, float, np.integer, np.floating)):
            raise InvalidTypeError(f"bulges[{k}] must be a number, got {x!r}")
    return np.array(arr, dtype=float)


class GeneralizedPolygon:
    """A convex part bounded by segments and circular arcs (immutable).

    Parameters
    ----------
    vertices : (n, 2) float
        Counter-clockwise, ``n >= 2``; consecutive vertices distinct.
    bulges : (n,) float, optional
        ``tan(theta_i / 4)`` of edge ``i`` (vertex ``i`` to ``i + 1``, wrapping);
        all zero when omitted (then the part is the polygon itself).

    Raises
    ------
    GeometryError
        Wrong shapes, non-finite numbers, a repeated vertex, an inward arc
        (``b < 0``), an arc too flat to compute (see Notes), a reflex turn at a vertex counting the arcs' end tangents,
        or a boundary that does not turn once (not convex).
    InvalidTypeError
        A bulge that is not a number (a string, a boolean, a complex number),
        refused as in a parts file.
    DegenerateGeometryError
        No interior (for example two vertices joined by two segments).

    Notes
    -----
    A bulge whose arc's sagitta ``|b_i| L_i / 2`` is at most
    ``length_tol(size)`` (``L_i`` the chord, size the vertices' spread or the
    longest chord) is a straight edge within the length tolerance and is
    stored as 0: the width changes by less than the sagitta, and the
    radius ``L_i / (4 b_i)`` of a nearly flat arc would swamp the pieces.
    A slightly larger bulge whose radius ``r`` has ``16 eps r`` above that
    tolerance is refused (GeometryError naming the edge): its widths would
    carry rounding above the tolerance, yet it is not straight within it.

    Convexity is decided on tangent directions with ANGLE_TOL: the boundary's
    tangent must never turn right (a vertex's turn, from the incoming edge's
    end tangent to the outgoing one's start tangent, is in ``[0, pi)``) and
    must turn by exactly ``2 pi`` in all. A convex curve is exactly one whose
    tangent turns monotonically through one full turn.
    """

    def __init__(self, vertices, bulges=None):
        V = as_points(vertices, "vertices")
        n = len(V)
        if n < 2:
            raise GeometryError(f"a generalized part needs at least two vertices, got {n}")
        if bulges is None:
            b = np.zeros(n)
        else:
            b = _bulge_array(bulges)
            if len(b) != n:
                raise GeometryError(f"bulges must hold one number per edge: {n} vertices but {len(b)} bulges")
            if not np.all(np.isfinite(b)):
                i = int(np.flatnonzero(~np.isfinite(b))[0])
                raise GeometryError(f"bulge {i} is not a finite number")
        chord = np.roll(V, -1, axis=0) - V
        L = np.hypot(chord[:, 0], chord[:, 1])
        scale = float(np.max(np.abs(V - V.mean(axis=0)))) if n else 0.0
        if np.any(L <= length_tol(max(scale, float(L.max())))):
            i = int(np.argmin(L))
            raise GeometryError(f"vertices {i} and {(i + 1) % n} coincide: every edge needs two distinct ends")
        # An arc whose sagitta b L / 2 is below the length tolerance is a straight edge within
        # tolerance (CAD exports write such bulges); kept as an arc its radius L / (4 b) would be
        # astronomically large and the pieces l cos + c would cancel catastrophically.
        b = np.where(np.abs(b) * L / 2 <= length_tol(max(scale, float(L.max()))), 0.0, b)
        if np.any(b < 0):
            i = int(np.flatnonzero(b < 0)[0])
            raise GeometryError(f"bulge {i} is {b[i]:g} < 0: an inward arc, so the part is not convex "
                                "(generalized parts must be convex; list vertices counter-clockwise)")
        theta = 4.0 * np.arctan(b)
        with np.errstate(divide="ignore", over="ignore"):  # inf: refused just below
            r = np.where(b > 0, L / (2 * np.sin(theta / 2)), 0.0)
        # Widths from such an arc carry rounding of order r * eps (|centre - vertex| ~ r cancels
        # against r); above the length tolerance the arc can neither be computed nor read as straight.
        if np.any(r * ARC_ROUNDING > length_tol(max(scale, float(L.max())))):
            i = int(np.argmax(r))
            raise GeometryError(f"bulge {i} (edge {i} to {(i + 1) % n}) is {b[i]:g}: an arc so nearly flat (radius "
                                f"{r[i]:.3g}, sagitta {b[i] * L[i] / 2:.3g}) that its width cannot be computed within "
                                "the length tolerance; write 0 for a straight edge")
        psi = np.arctan2(chord[:, 1], chord[:, 0])
        t_start, t_end = psi - theta / 2, psi + theta / 2
        turn = _wrap_pi(t_start - np.roll(t_end, 1))
        if np.any(turn < -ANGLE_TOL):
            i = int(np.argmin(turn))
            raise GeometryError(f"a reflex turn of {math.degrees(-turn[i]):.6g} degrees at vertex {i} "
                                "(counting the arcs' end tangents): the part is not convex")
        if np.any(turn >= PI - ANGLE_TOL):
            i = int(np.argmax(turn))
            raise DegenerateGeometryError(f"the boundary turns back on itself at vertex {i}: the part has no interior "
                                          "(or its vertices are not counter-clockwise)")
        turn = np.maximum(turn, 0.0)
        total = float(theta.sum() + turn.sum())
        if abs(total - TWO_PI) > ANGLE_TOL * max(1, n):
            raise GeometryError(f"the boundary turns {total / TWO_PI:.6g} times instead of once: the part is not "
                                "convex (generalized parts must be convex, vertices counter-clockwise)")
        for name, value in (("_V", V), ("_b", b), ("_theta", theta), ("_chord_len", L), ("_psi", psi),
                            ("_turn", turn)):
            object.__setattr__(self, name, _ro(value))

    def __setattr__(self, name, value):
        raise AttributeError(f"GeneralizedPolygon is immutable: cannot set {name!r}")

    def __delattr__(self, name):
        raise AttributeError(f"GeneralizedPolygon is immutable: cannot delete {name!r}")

    # -- what was given ------------------------------------------------------------------
    @property
    def vertices(self) -> np.ndarray:
        """The vertices, counter-clockwise, ``(n, 2)`` float."""
        return self._V

    @property
    def bulges(self) -> np.ndarray:
        """``tan(theta_i / 4)`` per edge, ``(n,)`` float."""
        return self._b

    @property
    def n(self) -> int:
        return len(self._V)

    @property
    def included_angles(self) -> np.ndarray:
        """``theta_i = 4 atan(b_i)``, ``(n,)`` float (0 for a segment)."""
        return self._theta

    @property
    def turns(self) -> np.ndarray:
        """Turn of the tangent at each vertex, in ``[0, pi)``, ``(n,)`` float."""
        return self._turn

    @cached_property
    def is_arc(self) -> np.ndarray:
        """Which edges are arcs, ``(n,)`` bool."""
        m = self._b > 0
        m.setflags(write=False)
        return m

    @cached_property
    def radii(self) -> np.ndarray:
        """Arc radii ``L_i / (2 sin(theta_i / 2))``, ``inf`` for segments, ``(n,)`` float."""
        with np.errstate(divide="ignore"):
            r = np.where(self.is_arc, self._chord_len / (2 * np.sin(self._theta / 2)), np.inf)
        return _ro(r)

    @cached_property
    def centres(self) -> np.ndarray:
        """Arc centres (NaN rows for segments), ``(n, 2)`` float.

        The centre lies ``L / (2 tan(theta / 2))`` to the left of the chord
        (to its right when ``theta > pi``): a counter-clockwise arc.
        """
        V = self._V
        chord = np.roll(V, -1, axis=0) - V
        left = np.column_stack([-chord[:, 1], chord[:, 0]]) / self._chord_len[:, None]
        with np.errstate(divide="ignore", invalid="ignore"):
            off = np.where(self.is_arc, self._chord_len / (2 * np.tan(self._theta / 2)), np.nan)
        return _ro((V + chord / 2) + left * off[:, None])

    @cached_property
    def edge_lengths(self) -> np.ndarray:
        """Length of each edge along the boundary (arc length for arcs), ``(n,)`` float."""
        r = np.where(self.is_arc, self.radii, 0.0)
        return _ro(np.where(self.is_arc, r * self._theta, self._chord_len))

    @cached_property
    def perimeter(self) -> float:
        return float(self.edge_lengths.sum())

    @cached_property
    def area(self) -> float:
        """Shoelace area of the vertices plus each arc's circular segment ``r^2 (theta - sin theta) / 2``."""
        V = self._V - self._V.mean(axis=0)
        x, y = V[:, 0], V[:, 1]
        poly = 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))
        r, th = self.radii[self.is_arc], self._theta[self.is_arc]
        return poly + float(np.sum(r * r * (th - np.sin(th)) / 2))

    @cached_property
    def size(self) -> float:
        """Largest distance of a boundary point from the vertex centroid: the length scale of tolerances."""
        c = self._V.mean(axis=0)
        far = np.hypot(*(self._V - c).T).max()
        if self.is_arc.any():
            C, r = self.centres[self.is_arc], self.radii[self.is_arc]
            far = max(far, float(np.max(np.hypot(*(C - c).T) + r)))
        return float(far)

    # -- features by outward normal ------------------------------------------------------
    @cached_property
    def features(self):
        """Boundary features in the order of their outward normals.

        Returns
        -------
        starts : (F,) float
            Normal angle where each feature starts supporting the part,
            increasing, ``starts[0]`` in ``[0, 2 pi)``, all below ``starts[0] + 2 pi``.
        widths : (F,) float
            Normal range of each feature (above ANGLE_TOL; they sum to ``2 pi`` up to the dropped ones).
        points : (F, 2) float
            The vertex, or the arc's centre.
        radii : (F,) float
            0 for a vertex, the radius for an arc.
        edge : (F,) int
            Vertex index for a vertex feature, edge index for an arc.
        is_arc : (F,) bool

        Segments have no normal range and are not features: the two vertices
        at their ends meet at the segment's normal.
        """
        n = self.n
        widths = np.empty(2 * n)
        widths[0::2], widths[1::2] = self._turn, self._theta  # vertex i, then edge i
        points = np.empty((2 * n, 2))
        points[0::2] = self._V
        C = self.centres
        points[1::2] = np.where(self.is_arc[:, None], C, 0.0)
        radii = np.zeros(2 * n)
        radii[1::2] = np.where(self.is_arc, self.radii, 0.0)
        index = np.repeat(np.arange(n), 2)
        is_arc = np.zeros(2 * n, bool)
        is_arc[1::2] = True
        # Vertex 0's range starts at the end tangent of edge n-1 (normal = tangent - pi/2).
        nu0 = float(np.remainder(self._psi[-1] + self._theta[-1] / 2 - PI / 2, TWO_PI))
        starts = nu0 + np.concatenate([[0.0], np.cumsum(widths)[:-1]])
        # A feature narrower than ANGLE_TOL (a fillet's tangent joint, turning by rounding error) is
        # left to its neighbours: h changes by at most size * ANGLE_TOL there, and it keeps the last
        # start below starts[0] + 2 pi although the widths' sum misses 2 pi by rounding.
        keep = widths > ANGLE_TOL
        if not keep.all():
            starts, widths, points, radii, index, is_arc = (a[keep] for a in (starts, widths, points, radii, index,
                                                                             is_arc & keep))
        if starts[0] >= TWO_PI:  # vertex 0 was dropped and its neighbour starts past 2 pi by rounding
            starts = starts - TWO_PI
        return tuple(_ro(a, a.dtype) for a in (starts, widths, points, radii, index, is_arc))

    def feature_index(self, nu) -> np.ndarray:
        """Index of the feature supporting the part at outward normal angle ``nu`` (left-closed), ``(k,)`` int."""
        starts = self.features[0]
        x = np.remainder(np.asarray(nu, float) - starts[0], TWO_PI)
        j = np.searchsorted(starts - starts[0], x, side="right") - 1
        return np.clip(j, 0, len(starts) - 1)

    def support(self, nu):
        """Exact support function ``h(u) = <p_k, u> + r_k``, ``u = (cos nu, sin nu)``; ``()`` or ``(k,)`` float."""
        from shapediam.checks import array

        nu = array("nu", nu)
        _, _, P, R, _, _ = self.features
        k = self.feature_index(nu)
        v = P[k, 0] * np.cos(nu) + P[k, 1] * np.sin(nu) + R[k]
        return v if v.ndim else float(v)

    def width(self, phi):
        """``w(phi) = h(u) + h(-u)`` with ``u = (-sin phi, cos phi)``: the jaw distance at orientation ``phi``."""
        from shapediam.checks import array

        phi = array("phi", phi)
        v = self.support(phi + PI / 2) + self.support(phi + 3 * PI / 2)
        return v if np.ndim(v) else float(v)

    # -- derived parts -------------------------------------------------------------------
    def boundary_points(self, per_arc: int = 32) -> np.ndarray:
        """The boundary as a point loop: vertices, and ``per_arc - 1`` interior points per arc, ``(N, 2)`` float.

        The points of an arc are equally spaced in angle, so the loop is the
        inscribed polygon whose chords each span ``theta_i / per_arc``.
        """
        from shapediam.checks import integer

        k = integer("per_arc", per_arc, low=1)
        out = []
        C, R = self.centres, self.radii
        for i in range(self.n):
            out.append(self._V[i][None, :])
            if self.is_arc[i] and k > 1:
                a0 = math.atan2(self._V[i, 1] - C[i, 1], self._V[i, 0] - C[i, 0])
                a = a0 + self._theta[i] * np.arange(1, k) / k
                out.append(C[i] + R[i] * np.column_stack([np.cos(a), np.sin(a)]))
        return np.vstack(out)

    def approximating_polygon(self, per_arc: int) -> Polygon:
        """Each arc replaced by ``per_arc`` equal chords (the benchmark's baseline)."""
        return Polygon(self.boundary_points(per_arc))

    def sharp_polygon(self) -> Polygon:
        """The polygon of the vertices (every arc replaced by its chord)."""
        return Polygon(self._V)

    @property
    def hull_used(self) -> bool:
        """Always ``False``: a generalized part is convex by construction (the planners' ``hull_used``)."""
        return False

    def to_dict(self, name: str) -> dict:
        """The part's record in a parts file: ``{"name", "vertices", "bulges"}``."""
        return {"name": name, "vertices": self._V.tolist(), "bulges": self._b.tolist()}

    def __repr__(self) -> str:
        return f"GeneralizedPolygon(n={self.n}, arcs={int(self.is_arc.sum())})"


def generalized_parts(parts) -> list[tuple[str, GeneralizedPolygon]]:
    """Named generalized parts from :func:`shapediam.io.read_parts` records (``bulges=True``).

    A :class:`shapediam.io.Part` (no bulges) becomes the generalized polygon
    of its polygon's vertices, all bulges 0; an ``ArcPart`` is checked here
    (convexity), with the part's name in the message.

    Raises
    ------
    GeometryError
        A part that is not a convex generalized polygon.
    """
    out = []
    for p in parts:
        if getattr(p, "bulges", None) is None:
            out.append((p.name, GeneralizedPolygon(p.polygon.vertices)))
            continue
        try:
            out.append((p.name, GeneralizedPolygon(p.vertices, p.bulges)))
        except GeometryError as exc:
            raise type(exc)(f"part {p.name!r}: {exc}") from None
    return out


# -- canonical curved parts ---------------------------------------------------------------
def disc(radius: float = 1.0, centre=(0.0, 0.0)) -> GeneralizedPolygon:
    """A disc: two vertices, two half-circle arcs (bulges ``[1, 1]``)."""
    from shapediam.checks import positive

    r = positive("radius", radius)
    cx, cy = (float(c) for c in centre)
    return GeneralizedPolygon([[cx + r, cy], [cx - r, cy]], [1.0, 1.0])


def reuleaux_polygon(k: int = 3, width: float = 1.0, phase: float = 0.0) -> GeneralizedPolygon:
    """The Reuleaux polygon of ``k`` (odd) vertices and constant width ``width``.

    Each edge is an arc about the opposite vertex, radius ``width``, included
    angle ``pi / k``: bulge ``tan(pi / (4 k))`` (``tan(pi / 12)`` for the triangle).
    """
    from shapediam.checks import integer, positive

    k = integer("k", k, low=3)
    if k % 2 == 0:
        raise InvalidInputError(f"a Reuleaux polygon has an odd number of vertices, got {k}")
    w = positive("width", width)
    R = w / (2 * math.sin(PI * (k - 1) / (2 * k)))
    a = phase + TWO_PI * np.arange(k) / k
    return GeneralizedPolygon(R * np.column_stack([np.cos(a), np.sin(a)]), np.full(k, math.tan(PI / (4 * k))))


def filleted_polygon(vertices, radius: float) -> GeneralizedPolygon:
    """A convex polygon with every corner rounded by a tangent arc of ``radius``.

    At a corner of exterior angle ``tau`` the arc replaces ``radius * tan(tau / 2)``
    of both edges; its included angle is ``tau`` (bulge ``tan(tau / 4)``). An
    edge used up entirely leaves two arcs meeting tangentially.

    Raises
    ------
    InvalidInputError
        The radius is too large: two fillets would overlap on an edge.
    """
    from shapediam.checks import nonnegative

    r = nonnegative("radius", radius)
    P = vertices if isinstance(vertices, Polygon) else Polygon(vertices)
    V, n = P.vertices, P.n
    e = np.roll(V, -1, axis=0) - V
    L = np.hypot(e[:, 0], e[:, 1])
    u = e / L[:, None]
    tau = np.remainder(np.arctan2(e[:, 1], e[:, 0]) - np.roll(np.arctan2(e[:, 1], e[:, 0]), 1), TWO_PI)
    cut = r * np.tan(tau / 2)  # at vertex i, along both edges
    left = L - cut - np.roll(cut, -1)
    tol = length_tol(P.size)
    if np.any(left < -tol):
        raise InvalidInputError(f"fillet radius {r:g} is too large: the fillets overlap on edge {int(np.argmin(left))}")
    pts, bul = [], []
    for i in range(n):
        if cut[i] > tol:
            pts.append(V[i] - u[i - 1] * cut[i])
            bul.append(math.tan(tau[i] / 4))
            pts.append(V[i] + u[i] * cut[i])
        else:
            pts.append(V[i])
        bul.append(0.0)
        if left[i] <= tol:  # the straight part is used up: drop the point that starts it
            pts.pop()
            bul.pop()
    return GeneralizedPolygon(pts, bul)
