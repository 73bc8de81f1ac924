"""Baseline: ``shapediam/probing/placement.py`` as it was before the issue-10 optimisation (commit 4e6bd7c).

The pre-optimisation code, kept unchanged (only its imports made absolute) so that
``paper_repro/bench_probing.py`` can time it side by side with the package and report
ratios. Not part of the package; nothing else imports it.

Original docstring:

Initial probe placement with the sigma-strip test (Section 4.2 of [1]_).

Two probes per edge, each as near an endpoint as the sigma-strip allows. The
strip is the band of half-width ``w`` about the probe's path, parallel to its
direction of travel ``l``: every line of the band must meet the probed edge
first. For a convex part and an edge facing the probe (``n . l < 0``), the
lines that meet the edge first are exactly those crossing the edge's
projection onto ``l_perp``; the probe at arc length ``s`` from an endpoint
therefore needs ``s * |t . l_perp| >= w``, i.e. ``s >= w / cos(beta)`` for an
approach at angle ``beta`` to the inward normal (4.3: the angle changes the
clearance, not the information).

The half-width: a pose error ``||(d_x, d_y, r theta)||_m <= sigma`` moves a
point of the part by at most ``|d| + r |theta|`` (exactly, since
``|R(theta) q - q| <= r |theta|``). Section 4.1 says this is at most sigma;
that holds for ``m = 1`` only. For the 2-norm it is ``sqrt(2) sigma`` and
for the max-norm ``(1 + sqrt(2)) sigma``. ``strip="exact"`` (default) uses
the true bound, ``strip="paper"`` the half-width sigma of 4.2 as printed.

.. [1] J. Canny and E. Paulos, "Optimal Probing Strategies", IJRR 20(8), 2001.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from shapediam.errors import InvalidInputError
from shapediam.geometry.polygon import Polygon
from shapediam.tolerance import BOUNDARY_MARGIN, REL_TOL, length_tol
from shapediam.probing._common import require_positive
from paper_repro.baselines.probing_displacement import ProbeSet

__all__ = [
    "Placement",
    "ShortEdge",
    "strip_halfwidth",
    "initial_probes",
    "probes_on_edges",
    "scanning_array",
    "is_valid_placement",
    "strip_clearance",
    "ray_cast",
    "displaced_vertices",
    "exact_readings",
]

# Probes must face their edge strictly: |beta| below this (radians) from the inward
# normal. The margin is 1e3 x BOUNDARY_MARGIN (1e-3 rad): nearer tangency the strip
# clearance w / cos(beta) exceeds 1000 w and the edge is hit at a graze.
MAX_APPROACH = math.pi / 2 - 1e3 * BOUNDARY_MARGIN


def require_sigma(sigma) -> float:
    """``sigma`` as a float, or :class:`InvalidInputError` unless finite and > 0."""
    return require_positive("sigma", sigma)


def strip_halfwidth(sigma: float, norm="2", strip: str = "exact") -> float:
    """Largest displacement of a point of the part for a pose error ``sigma``.

    Parameters
    ----------
    sigma : float
        Bound on ``||(d_x, d_y, r theta)||_m`` (Section 4.1).
    norm : {"1", "2", "inf"}
        The m-norm of 4.1.
    strip : {"exact", "paper"}
        ``"paper"`` returns sigma itself (Section 4.2 as printed).
    """
    s = require_sigma(sigma)
    if strip == "paper":
        return s
    if strip != "exact":
        raise InvalidInputError(f"strip must be 'exact' or 'paper', got {strip!r}")
    factor = {"1": 1.0, "2": math.sqrt(2.0), "inf": 1.0 + math.sqrt(2.0)}.get(str(norm))
    if factor is None:
        raise InvalidInputError(f"norm must be 1, 2 or inf, got {norm!r}")
    return factor * s


@dataclass(frozen=True)
class ShortEdge:
    """An edge whose sigma-strip cannot fit: ``length < needed``."""

    index: int
    length: float
    needed: float

    def to_dict(self) -> dict:
        return {"edge_index": self.index, "length": self.length, "needed": self.needed}


@dataclass(frozen=True, eq=False)
class Placement:
    """The initial probes of a part and the edges too short to hold one."""

    polygon: Polygon
    probes: ProbeSet
    sigma: float
    halfwidth: float
    short_edges: tuple = field(default_factory=tuple)


def _outward_normals(poly: Polygon) -> np.ndarray:
    t = poly.edges / poly.edge_lengths[:, None]
    return np.column_stack([t[:, 1], -t[:, 0]])


def _rotate(v: np.ndarray, beta) -> np.ndarray:
    c, s = np.cos(beta), np.sin(beta)
    return np.column_stack([c * v[:, 0] - s * v[:, 1], s * v[:, 0] + c * v[:, 1]])


def probes_on_edges(polygon: Polygon, edge_index, fractions, approach=0.0) -> ProbeSet:
    """Probes at given fractions ``(0..1)`` along given edges (no strip test)."""
    ei = np.asarray(edge_index, int).reshape(-1)
    f = np.asarray(fractions, float).reshape(-1)
    n = _outward_normals(polygon)[ei]
    beta = np.broadcast_to(np.asarray(approach, float), ei.shape)
    v0 = polygon.vertices[ei]
    v1 = polygon.vertices[(ei + 1) % polygon.n]
    pts = v0 + f[:, None] * (v1 - v0)
    d = _rotate(-n, beta)
    return ProbeSet(pts, d, n, np.stack([v0, v1], axis=1), ei, polygon.centroid, polygon.radius)


def initial_probes(polygon: Polygon, sigma: float, approach=0.0, norm="2", strip: str = "exact") -> Placement:
    """Two probes per edge, each as near an endpoint as the sigma-strip allows.

    Implements the initial placement of Section 4.2 of [1]_. On an edge of
    length ``L`` approached at angle ``beta`` the probes sit at arc length
    ``w / cos(beta)`` from each end (``w`` = :func:`strip_halfwidth`); when the
    two positions coincide one probe is placed; edges with
    ``L < 2 w / cos(beta)`` are reported in ``short_edges``.

    Parameters
    ----------
    polygon : Polygon
    sigma : float
        Initial pose uncertainty (> 0).
    approach : float or (n,) float
        Angle ``beta`` of each edge's probe directions to the inward normal.
    norm, strip
        See :func:`strip_halfwidth`.
    """
    from shapediam.checks import instance

    instance("polygon", polygon, Polygon)
    w = strip_halfwidth(sigma, norm, strip)
    n_e = polygon.n
    beta = np.broadcast_to(np.asarray(approach, float), (n_e,))
    if not np.all(np.isfinite(beta)) or np.any(np.abs(beta) >= MAX_APPROACH):
        raise InvalidInputError("approach angles must be finite and below pi/2 in magnitude")
    L = polygon.edge_lengths
    need = w / np.cos(beta)
    tol = length_tol(polygon.size)
    ei, fr, shorts = [], [], []
    for i in range(n_e):
        if L[i] < 2 * need[i] - tol:
            shorts.append(ShortEdge(i, float(L[i]), float(2 * need[i])))
            continue
        a = min(need[i] / L[i], 0.5)
        if 1 - 2 * a <= REL_TOL:
            ei.append(i)
            fr.append(0.5)
        else:
            ei += [i, i]
            fr += [a, 1 - a]
    probes = probes_on_edges(polygon, np.array(ei, int), np.array(fr), beta[np.array(ei, int)] if ei else 0.0)
    return Placement(polygon, probes, float(sigma), w, tuple(shorts))


def strip_clearance(probes: ProbeSet) -> np.ndarray:
    """Half-width of the largest strip about each probe's path that meets only its edge.

    The distance, across the direction of travel, from the probe's path to the
    nearer end of its edge's projection; ``(k,)`` float (negative if the path
    misses the edge, 0 if the probe does not face the edge).
    """
    l = probes.directions
    lp = np.column_stack([-l[:, 1], l[:, 0]])
    a = np.einsum("ij,ij->i", probes.edges[:, 0] - probes.points, lp)
    b = np.einsum("ij,ij->i", probes.edges[:, 1] - probes.points, lp)
    facing = np.einsum("ij,ij->i", probes.normals, l) < 0
    return np.where(facing, np.minimum(np.maximum(a, b), -np.minimum(a, b)), 0.0)


def is_valid_placement(probes: ProbeSet, halfwidth: float, scale: float) -> bool:
    """Every probe's strip of half-width ``halfwidth`` meets only its edge (4.2)."""
    return bool(np.all(strip_clearance(probes) >= halfwidth - length_tol(scale)))


def scanning_array(polygon: Polygon, sigma: float, direction: float, n_beams: int, norm="2",
                   strip: str = "exact") -> tuple[ProbeSet, list[dict]]:
    """Probes of a fixed array of parallel beams (Fig. 3 of [1]_).

    The part passes a row of ``n_beams`` beams, evenly spread across its
    width, moving relative to them along angle ``direction``. Each beam's path
    enters the part through one edge (a probe travelling along ``l``) and
    leaves through another (a probe travelling along ``-l``, the moment the
    beam is restored); the two share the beam's group label, so selection
    takes both or neither. Beams whose entry or exit fails the sigma-strip
    test are dropped and reported.

    Returns
    -------
    probes : ProbeSet
        With ``groups`` = beam index.
    dropped : list of dict
        ``{"beam", "offset", "reason"}`` per dropped beam.
    """
    w = strip_halfwidth(sigma, norm, strip)
    if n_beams < 1:
        raise InvalidInputError(f"n_beams must be >= 1, got {n_beams}")
    l = np.array([math.cos(direction), math.sin(direction)])
    lp = np.array([-l[1], l[0]])
    V = polygon.vertices
    s = V @ lp
    lo, hi = s.min(), s.max()
    offsets = lo + (hi - lo) * (np.arange(n_beams) + 0.5) / n_beams
    nrm = _outward_normals(polygon)
    pts, dirs, ns, es, eis, grp, dropped = [], [], [], [], [], [], []
    far = 2 * polygon.size
    for b, off in enumerate(offsets):
        base = off * lp + (float(polygon.centroid @ l) - far) * l
        hit_in = ray_cast(V, base, l)
        hit_out = ray_cast(V, base + 2 * far * l, -l)
        if hit_in is None or hit_out is None:
            dropped.append({"beam": b, "offset": float(off), "reason": "misses the part"})
            continue
        cand = [(base + hit_in[0] * l, l, hit_in[1]), (base + 2 * far * l - hit_out[0] * l, -l, hit_out[1])]
        ok = True
        for p, d, e in cand:
            ps = ProbeSet(p[None], d[None], nrm[e][None], np.stack([V[e], V[(e + 1) % len(V)]])[None], [e],
                          polygon.centroid, polygon.radius)
            if strip_clearance(ps)[0] < w - length_tol(polygon.size):
                ok = False
        if not ok:
            dropped.append({"beam": b, "offset": float(off), "reason": "sigma-strip crosses a vertex"})
            continue
        for p, d, e in cand:
            pts.append(p)
            dirs.append(d)
            ns.append(nrm[e])
            eis.append(e)
            grp.append(b)
            es.append([V[e], V[(e + 1) % len(V)]])
    if not pts:
        return ProbeSet(np.zeros((0, 2)), np.zeros((0, 2)), np.zeros((0, 2)), np.zeros((0, 2, 2)), [],
                        polygon.centroid, polygon.radius, []), dropped
    return ProbeSet(np.array(pts), np.array(dirs), np.array(ns), np.array(es), eis, polygon.centroid,
                    polygon.radius, grp), dropped


def ray_cast(vertices, origin, direction):
    """First hit of the ray ``origin + t direction`` (t >= 0) with a polygon's boundary.

    Returns ``(t, edge_index)`` or ``None``. Exact segment intersection over
    every edge (vectorised, O(n)).
    """
    V = np.asarray(vertices, float)
    W = np.roll(V, -1, axis=0)
    e = W - V
    d = np.asarray(direction, float)
    o = np.asarray(origin, float)
    den = d[0] * e[:, 1] - d[1] * e[:, 0]
    w = V - o
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (w[:, 0] * e[:, 1] - w[:, 1] * e[:, 0]) / den
        u = (w[:, 0] * d[1] - w[:, 1] * d[0]) / den
    ok = (np.abs(den) > 0) & (t >= 0) & (u >= -REL_TOL) & (u <= 1 + REL_TOL)
    if not np.any(ok):
        return None
    t = np.where(ok, t, np.inf)
    j = int(np.argmin(t))
    return float(t[j]), j


def displaced_vertices(polygon: Polygon, o) -> np.ndarray:
    """Vertices after the rigid displacement ``o = (o_x, o_y, o_theta)`` about the centroid (exact)."""
    ox, oy, th = (float(x) for x in o)
    c, s = math.cos(th), math.sin(th)
    q = polygon.vertices - polygon.centroid
    return polygon.centroid + np.column_stack([c * q[:, 0] - s * q[:, 1], s * q[:, 0] + c * q[:, 1]]) + [ox, oy]


def exact_readings(polygon: Polygon, probes: ProbeSet, o) -> tuple[np.ndarray, np.ndarray]:
    """Probe readings on the exactly displaced part, by ray casting.

    Each probe starts outside the part on its path, ``T = 2 size`` before
    ``p``, and travels along ``l`` until it meets the displaced part. The
    reading is reported in the units of eq. 1: the travel beyond ``p`` times
    ``n . l``, which equals ``P_k(o)`` to first order.

    Returns
    -------
    readings : (k,) float
    hit_edges : (k,) int
        The edge each probe met (``-1``: missed the part).
    """
    Vd = displaced_vertices(polygon, o)
    T = 2 * polygon.size
    out = np.empty(len(probes))
    hit = np.empty(len(probes), int)
    for k in range(len(probes)):
        l = probes.directions[k]
        r = ray_cast(Vd, probes.points[k] - T * l, l)
        if r is None:
            out[k], hit[k] = math.nan, -1
            continue
        out[k] = (r[0] - T) * float(probes.normals[k] @ l)
        hit[k] = r[1]
    return out, hit


def grid_probes(polygon: Polygon, sigma: float, per_edge: int, norm="2") -> ProbeSet:
    """``per_edge`` probes evenly spread over the strip-valid stretch of every edge.

    The candidates for testing 4.2's claim that the end probes contain the
    optimal placement (a discretised continuum of placements).
    """
    w = strip_halfwidth(sigma, norm)
    L = polygon.edge_lengths
    ei, fr = [], []
    for i in range(polygon.n):
        if L[i] < 2 * w:
            continue
        a = w / L[i]
        for t in np.linspace(a, 1 - a, per_edge):
            ei.append(i)
            fr.append(t)
    return probes_on_edges(polygon, np.array(ei, int), np.array(fr))


__all__ += ["grid_probes"]
