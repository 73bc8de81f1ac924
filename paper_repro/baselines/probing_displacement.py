"""Baseline: ``shapediam/probing/displacement.py`` as it was before the issue-10 optimisation (commit 4e6bd7c).

The pre-optimisation code, kept unchanged (only its imports made absolute) so that
``paper_repro/bench_probing.py`` can time it side by side with the package and report
ratios. Not part of the package; nothing else imports it.

Original docstring:

The probing function and displacement space of Canny & Paulos [1]_.

A probe is a point ``p`` on an edge of the part (at the assumed pose ``O_i``)
and a unit direction of travel ``l``; ``n`` is the outward unit normal of the
probed edge. For a small displacement ``o = (o_x, o_y, o_theta)`` of the part,
rotation taken about its centroid ``c`` (Section 4.3), the linearised probing
function (eq. 1) is::

    P_k(o) = n_k . (o_x, o_y) + (q_k_perp . n_k) o_theta,   q_k = p_k - c,

with ``(x, y)_perp = (-y, x)``. Each probe gives the pair of half-spaces of
eqs. 12-13, ``|P_k(o)| <= 2 eps``; their intersection is the displacement
polytope ``S`` (Section 5), its farthest point from the origin is
``Gamma(S)`` and the quality of eq. 11 is ``Gamma(S) / (2 eps)``.

Distances in displacement space weight the angle by the part's radius ``r``
about the centroid (Section 4.1), so the computations use the scaled
coordinates ``u = (o_x, o_y, r o_theta)``, where the half-space normals are
the rows ``a_k = (n_x, n_y, (q_k_perp . n_k) / r)`` (:attr:`ProbeSet.rows`).

References
----------
.. [1] J. Canny and E. Paulos, "Optimal Probing Strategies", IJRR 20(8),
   2001, pp. 694-704.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from shapediam.errors import InvalidInputError, SolverError
from shapediam.tolerance import REL_TOL
from shapediam.probing._common import SOLVER_TOL, readonly, require_positive, symmetric_halfspaces

__all__ = [
    "ProbeSet",
    "Farthest",
    "probing_function",
    "probe_halfspaces",
    "farthest_point",
    "farthest_point_bruteforce",
    "displacement_polytope",
    "DisplacementPolytope",
    "quality_ratio",
    "require_eps",
    "weighted_norm",
]


_readonly = readonly


def require_eps(eps) -> float:
    """``eps`` as a float, or :class:`InvalidInputError` unless finite and > 0."""
    return require_positive("eps", eps)


def _perp(v: np.ndarray) -> np.ndarray:
    return np.stack([-v[..., 1], v[..., 0]], axis=-1)


@dataclass(frozen=True, eq=False)
class ProbeSet:
    """An immutable set of ``k`` point probes on a part (Section 4.2 of [1]_).

    Parameters
    ----------
    points : (k, 2) float
        Where each probe meets the part at the assumed pose.
    directions : (k, 2) float
        Unit direction of travel of each probe.
    normals : (k, 2) float
        Outward unit normal of the probed edge (``normals . directions < 0``).
    edges : (k, 2, 2) float
        The probed edge's two endpoints.
    edge_index : (k,) int
        Index of the probed edge in the polygon (``-1`` if not from a polygon).
    centroid : (2,) float
        Origin of the pose (the part's centre of mass, Section 4.3).
    radius : float
        Weight of the angle (the part's radius about ``centroid``, Section 4.1).
    groups : (k,) int, optional
        Probes with the same label are chosen all or none (a scanning beam,
        Fig. 3). Default: every probe its own group.
    """

    points: np.ndarray
    directions: np.ndarray
    normals: np.ndarray
    edges: np.ndarray
    edge_index: np.ndarray
    centroid: np.ndarray
    radius: float
    groups: np.ndarray | None = None

    def __post_init__(self):
        k = len(np.asarray(self.points))
        obj = object.__setattr__
        obj(self, "points", _readonly(np.reshape(self.points, (k, 2))))
        obj(self, "directions", _readonly(np.reshape(self.directions, (k, 2))))
        obj(self, "normals", _readonly(np.reshape(self.normals, (k, 2))))
        obj(self, "edges", _readonly(np.reshape(self.edges, (k, 2, 2))))
        ei = np.array(self.edge_index, dtype=int).reshape(k)
        ei.setflags(write=False)
        obj(self, "edge_index", ei)
        obj(self, "centroid", _readonly(np.reshape(self.centroid, (2,))))
        r = float(self.radius)
        if not (math.isfinite(r) and r > 0):
            raise InvalidInputError(f"radius must be positive, got {self.radius!r}")
        obj(self, "radius", r)
        g = np.arange(k) if self.groups is None else np.array(self.groups, dtype=int).reshape(k)
        g.setflags(write=False)
        obj(self, "groups", g)
        for name in ("points", "directions", "normals", "edges", "centroid"):
            if not np.all(np.isfinite(getattr(self, name))):
                raise InvalidInputError(f"probe {name} must be finite")

    @classmethod
    def from_arrays(cls, points, normals, centroid, radius, directions=None, edges=None, edge_index=None,
                    groups=None) -> "ProbeSet":
        """Probes travelling along ``-normals`` unless ``directions`` is given."""
        pts = np.asarray(points, float).reshape(-1, 2)
        nrm = np.asarray(normals, float).reshape(-1, 2)
        nrm = nrm / np.linalg.norm(nrm, axis=1, keepdims=True)
        d = -nrm if directions is None else np.asarray(directions, float).reshape(-1, 2)
        e = np.stack([pts, pts], axis=1) if edges is None else edges
        ei = -np.ones(len(pts), int) if edge_index is None else edge_index
        return cls(pts, d, nrm, e, ei, centroid, radius, groups)

    def __len__(self) -> int:
        return len(self.points)

    @cached_property
    def torques(self) -> np.ndarray:
        """``q_k_perp . n_k`` with ``q_k = p_k - centroid``, ``(k,)`` float (eq. 1)."""
        q = self.points - self.centroid
        return _readonly(np.einsum("ij,ij->i", _perp(q), self.normals))

    @cached_property
    def rows(self) -> np.ndarray:
        """Half-space normals in the radius-weighted coordinates, ``(k, 3)`` float."""
        return _readonly(np.column_stack([self.normals, self.torques / self.radius]))

    @cached_property
    def linear_map(self) -> np.ndarray:
        """The matrix of eq. 1 on unweighted ``(o_x, o_y, o_theta)``, ``(k, 3)`` float."""
        return _readonly(np.column_stack([self.normals, self.torques]))

    def subset(self, index) -> "ProbeSet":
        """The probes ``index`` (an int array or boolean mask), as a new set."""
        i = np.asarray(index)
        if i.dtype == bool:
            i = np.flatnonzero(i)
        i = i.astype(int)
        return ProbeSet(self.points[i], self.directions[i], self.normals[i], self.edges[i], self.edge_index[i],
                        self.centroid, self.radius, self.groups[i])

    def to_records(self) -> list[dict]:
        """The spec's probe records: ``point``, unit ``direction``, ``edge`` endpoints."""
        return [{"point": (self.points[k] + 0.0).tolist(), "direction": (self.directions[k] + 0.0).tolist(),
                 "edge": (self.edges[k] + 0.0).tolist(), "edge_index": int(self.edge_index[k])}
                for k in range(len(self))]


def weighted_norm(o, radius: float) -> np.ndarray:
    """``sqrt(o_x^2 + o_y^2 + (r o_theta)^2)`` of displacements ``o`` ``(..., 3)``."""
    o = np.asarray(o, float)
    return np.sqrt(o[..., 0] ** 2 + o[..., 1] ** 2 + (radius * o[..., 2]) ** 2)


def probing_function(probes: ProbeSet, o) -> np.ndarray:
    """The linearised probing function of eq. 1 of [1]_.

    Parameters
    ----------
    probes : ProbeSet
    o : (3,) or (m, 3) float
        Displacements ``(o_x, o_y, o_theta)`` of the part (rotation about the
        centroid, radians).

    Returns
    -------
    (k,) or (m, k) float
        ``P_k(o) = Delta p_k . n_k`` with ``Delta p_k = (o_x, o_y) + q_k_perp o_theta``.
    """
    return np.asarray(o, float) @ probes.linear_map.T


def probe_halfspaces(probes: ProbeSet, eps: float) -> np.ndarray:
    """The 2k half-spaces of eqs. 12-13 in weighted coordinates.

    Returns
    -------
    (2k, 4) float
        Rows ``[a, -2 eps]`` then ``[-a, -2 eps]`` meaning ``a . u - 2 eps <= 0``
        and ``-a . u - 2 eps <= 0`` (scipy's ``HalfspaceIntersection`` layout).
    """
    return symmetric_halfspaces(probes.rows, 2 * require_eps(eps))


@dataclass(frozen=True)
class Farthest:
    """The farthest point of ``{u : |rows u| <= bound}``.

    Attributes
    ----------
    gamma : float
        ``Gamma(S)``, ``inf`` when ``S`` is unbounded.
    point : (3,) float or None
        A farthest point (a vertex of ``S``), weighted coordinates.
    free_direction : (3,) float or None
        For unbounded ``S``: a unit direction along which ``S`` is a full line.
    rank : int
        Rank of the rows (3 iff bounded).
    """

    gamma: float
    point: np.ndarray | None
    free_direction: np.ndarray | None
    rank: int

    @property
    def bounded(self) -> bool:
        return self.free_direction is None


def _rank_and_null(rows: np.ndarray) -> tuple[int, np.ndarray | None]:
    if len(rows) == 0:
        return 0, _readonly([1.0, 0.0, 0.0])
    if len(rows) < 3:
        rows = np.vstack([rows, np.zeros((3 - len(rows), 3))])
    # Thin SVD: the full U of a (k, 3) matrix would be k x k.
    _, s_full, vt = np.linalg.svd(rows, full_matrices=False)
    rank = int(np.count_nonzero(s_full > REL_TOL * max(s_full[0], np.finfo(float).tiny)))
    if rank < 3:
        return rank, _readonly(vt[-1] / np.linalg.norm(vt[-1]))
    return 3, None


def farthest_point(rows, bound: float, method: str = "dual") -> Farthest:
    """``Gamma`` of the centrally symmetric polytope ``{u : |rows u| <= bound}``.

    ``method="dual"`` takes the facet of ``conv(+-rows / bound)`` nearest the
    origin (Section 6 of [1]_: ``Gamma(S) = 1 / inradius(S^D)``);
    ``method="vertex"`` enumerates the vertices of ``S`` (qhull half-space
    intersection) and takes the largest norm (Section 5); ``method="brute"``
    solves every triple of constraints (exact combinatorics, O(k^3)).
    Unbounded polytopes (rank < 3) are detected before qhull is called and
    returned with their free direction.

    Parameters
    ----------
    rows : (k, 3) float
    bound : float
        ``2 eps`` for the displacement polytope.
    """
    rows = np.asarray(rows, float).reshape(-1, 3)
    rank, null = _rank_and_null(rows)
    if rank < 3:
        return Farthest(math.inf, None, null, rank)
    if bound != 1.0:
        # S scales linearly with the bound: solve for bound 1 (qhull's and the dual's numbers of
        # size ~1 whatever eps is) and scale the farthest point back.
        f = farthest_point(rows, 1.0, method)
        gamma = f.gamma * bound
        if not math.isfinite(gamma):
            raise InvalidInputError(f"Gamma(S) = {f.gamma:.6g} * {bound:.6g} is larger than the largest float")
        return Farthest(gamma, None if f.point is None else _readonly(f.point * bound), None, 3)
    if method == "brute":
        return farthest_point_bruteforce(rows, bound)
    from scipy.spatial import ConvexHull, HalfspaceIntersection, QhullError

    try:
        if method == "dual":
            pts = np.vstack([rows, -rows]) / bound
            hull = ConvexHull(pts)
            off = -hull.equations[:, 3]
            j = int(np.argmin(off))
            rho = float(off[j])
            if rho <= 0:
                raise SolverError("dual hull does not contain the origin")
            return Farthest(1.0 / rho, _readonly(hull.equations[j, :3] / rho), None, 3)
        if method == "vertex":
            hi = HalfspaceIntersection(symmetric_halfspaces(rows, bound), np.zeros(3))
            v = hi.intersections
            nv = np.linalg.norm(v, axis=1)
            j = int(np.argmax(nv))
            return Farthest(float(nv[j]), _readonly(v[j]), None, 3)
    except QhullError as exc:
        if len(rows) <= 60:
            return farthest_point_bruteforce(rows, bound)
        raise SolverError(f"qhull failed on the displacement polytope: {str(exc).splitlines()[0]}") from None
    raise InvalidInputError(f"unknown method {method!r} (dual, vertex, brute)")


def farthest_point_bruteforce(rows, bound: float) -> Farthest:
    """Vertex enumeration by solving every triple of active constraints.

    Every vertex of ``S`` makes three linearly independent constraints tight
    with some signs; a candidate is kept when it satisfies all constraints
    (relative slack :data:`~shapediam.tolerance.REL_TOL`). ``O(k^3)``: small
    sets only, used to check the qhull paths.
    """
    rows = np.asarray(rows, float).reshape(-1, 3)
    rank, null = _rank_and_null(rows)
    if rank < 3:
        return Farthest(math.inf, None, null, rank)
    best, arg = -1.0, None
    signs = np.array(list(itertools.product([-1.0, 1.0], repeat=3)))
    for i, j, k in itertools.combinations(range(len(rows)), 3):
        m = rows[[i, j, k]]
        if abs(np.linalg.det(m)) <= REL_TOL * np.prod(np.linalg.norm(m, axis=1)):
            continue
        cand = np.linalg.solve(m, (signs * bound).T).T  # (8, 3)
        ok = np.all(np.abs(cand @ rows.T) <= bound * (1 + SOLVER_TOL), axis=1)
        if np.any(ok):
            nv = np.linalg.norm(cand[ok], axis=1)
            t = int(np.argmax(nv))
            if nv[t] > best:
                best, arg = float(nv[t]), cand[ok][t]
    return Farthest(best, None if arg is None else _readonly(arg), None, 3)


@dataclass(frozen=True, eq=False)
class DisplacementPolytope:
    """``S`` of Section 5 of [1]_ for a probe set and sensor error ``eps``.

    Attributes
    ----------
    probes : ProbeSet
    eps : float
    farthest : Farthest
        ``Gamma(S)`` and where it is attained (weighted coordinates).
    """

    probes: ProbeSet
    eps: float
    farthest: Farthest

    @property
    def bounded(self) -> bool:
        return self.farthest.bounded

    @property
    def gamma(self) -> float:
        """``Gamma(S)``: the spec's probe quality (``inf`` when unbounded)."""
        return self.farthest.gamma

    @property
    def quality_ratio(self) -> float:
        """``Q`` of eq. 11: ``max ||o|| / ||P(o)||_inf = Gamma(S) / (2 eps)``."""
        return self.gamma / (2 * self.eps)

    @property
    def free_direction(self) -> np.ndarray | None:
        """Unit displacement ``(o_x, o_y, o_theta)`` the probes cannot see (unbounded ``S``)."""
        f = self.farthest.free_direction
        if f is None:
            return None
        o = np.array([f[0], f[1], f[2] / self.probes.radius])
        return o / np.linalg.norm(o)

    @property
    def worst_displacement(self) -> np.ndarray | None:
        """The displacement ``(o_x, o_y, o_theta)`` at ``Gamma(S)``."""
        u = self.farthest.point
        if u is None:
            return None
        return np.array([u[0], u[1], u[2] / self.probes.radius])

    @cached_property
    def vertices(self) -> np.ndarray:
        """Vertices of ``S`` in weighted coordinates, ``(v, 3)`` float (bounded only)."""
        if not self.bounded:
            raise InvalidInputError("S is unbounded: it has no vertex set")
        from scipy.spatial import HalfspaceIntersection

        hi = HalfspaceIntersection(probe_halfspaces(self.probes, self.eps), np.zeros(3))
        v = hi.intersections
        # qhull repeats a vertex once per facet through it; keep one copy.
        key = np.round(v / (self.gamma * REL_TOL), 0)
        _, first = np.unique(key, axis=0, return_index=True)
        return _readonly(v[np.sort(first)])

    def contains(self, o) -> np.ndarray:
        """Whether displacements ``o`` ``(..., 3)`` (unweighted) satisfy eqs. 12-13."""
        p = probing_function(self.probes, o)
        return np.all(np.abs(p) <= 2 * self.eps * (1 + REL_TOL), axis=-1)

    def reason(self) -> str | None:
        """Why ``S`` is unbounded, in one sentence (``None`` when bounded)."""
        if self.bounded:
            return None
        f = self.free_direction
        return (f"the probes leave the displacement (o_x, o_y, o_theta) = ({f[0]:.6g}, {f[1]:.6g}, {f[2]:.6g}) "
                f"undetected (rank {self.farthest.rank} < 3): the polytope S is unbounded")


def displacement_polytope(probes: ProbeSet, eps: float, method: str = "dual") -> DisplacementPolytope:
    """Build ``S`` (eqs. 12-13 of [1]_) and its farthest point ``Gamma(S)``."""
    from shapediam.checks import instance

    instance("probes", probes, ProbeSet)
    e = require_eps(eps)
    return DisplacementPolytope(probes, e, farthest_point(probes.rows, 2 * e, method=method))


def quality_ratio(probes: ProbeSet, eps: float = 1.0) -> float:
    """``Q`` of eq. 11 of [1]_, independent of ``eps`` (Section 5, last paragraph)."""
    return displacement_polytope(probes, eps).quality_ratio


@dataclass(frozen=True)
class TranslationalPolygon:
    """``S`` restricted to translations (``o_theta = 0``), the setting of Fig. 6 of [1]_.

    Attributes
    ----------
    vertices : (v, 2) float or None
        Counter-clockwise vertices (``None`` when unbounded).
    gamma : float
        Farthest vertex norm (``inf`` when unbounded).
    area : float
    """

    vertices: np.ndarray | None
    gamma: float
    area: float


def translational_polygon(probes: ProbeSet, eps: float) -> TranslationalPolygon:
    """``{(o_x, o_y) : |n_k . (o_x, o_y)| <= 2 eps}``: the displacement polygon without rotation."""
    b = 2 * require_eps(eps)
    n = probes.normals
    if len(n) == 0 or np.linalg.matrix_rank(n, tol=REL_TOL) < 2:
        return TranslationalPolygon(None, math.inf, math.inf)
    from scipy.spatial import ConvexHull, HalfspaceIntersection

    v = HalfspaceIntersection(symmetric_halfspaces(n, b), np.zeros(2)).intersections
    hull = ConvexHull(v)
    v = v[hull.vertices]
    return TranslationalPolygon(_readonly(v), float(np.max(np.linalg.norm(v, axis=1))), float(hull.volume))


__all__ += ["TranslationalPolygon", "translational_polygon"]


def edge_displacement_region(positions, eps: float, weight: float) -> np.ndarray | None:
    """Displacements of one edge left by probes at ``positions`` along it (Fig. 4 of [1]_).

    The edge moves by ``delta`` along its normal and turns by ``theta`` about
    its midpoint; a probe at arc position ``s`` (from the midpoint) reads
    ``delta + s theta``. Returns the vertices ``(v, 2)`` of
    ``{(delta, weight * theta) : |delta + s theta| <= 2 eps}`` in
    counter-clockwise order, or ``None`` when it is unbounded (all probes at one
    position).
    """
    s = np.asarray(positions, float).reshape(-1)
    b = 2 * require_eps(eps)
    rows = np.column_stack([np.ones(len(s)), s / weight])
    if np.ptp(s) <= REL_TOL * weight:
        return None
    from scipy.spatial import ConvexHull, HalfspaceIntersection

    v = HalfspaceIntersection(symmetric_halfspaces(rows, b), np.zeros(2)).intersections
    return _readonly(v[ConvexHull(v).vertices])


__all__ += ["edge_displacement_region"]
