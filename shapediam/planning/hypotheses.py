"""Hypothesis sets: what the gripper may be holding, and how a grasp moves and splits it.

A *hypothesis* is a pair (part, stable orientation): after any squeeze the
jaw orientation ``phi`` (in the part frame) is a fixed point of the part's
transfer function Gamma (Rao & Goldberg, Section 3.1), so the stable
orientations of all parts -- the vertices of the graph of stable diameters
of Section 3.4 -- are the only states a part can be in between grasps.

A grasp with relative angle ``x`` moves hypothesis ``(P, phi)`` to
``(P, Gamma_P(phi + x))`` (docs/formats.md) and the sensor reads its diameter to
within ``eps``. This module makes three things exact and finite:

* **candidate angles.** ``x -> Gamma_P(phi + x)`` changes only where
  ``phi + x`` crosses a step boundary of Gamma_P, so over a set of hypotheses
  the grasp angles fall into finitely many *cells* of the arrangement of the
  points ``boundary - phi`` (mod pi). Every angle inside a cell moves every
  hypothesis the same way; we take the middle of the widest run of cells with
  the same effect, never within ``BOUNDARY_MARGIN`` of a boundary.
* **reading outcomes.** A reading ``r`` is consistent with every hypothesis
  whose diameter is within ``eps`` of it, so diameters up to ``2 eps`` apart
  can be confused. The sets of hypotheses consistent with one reading that are
  maximal under inclusion are the maximal windows of sorted diameters no more
  than ``2 eps`` wide (the maximal cliques of an interval graph of equal-length
  intervals). No strategy, however it uses the reading, can do better than
  continue with one of these windows; :func:`branch_labels` places the
  branch diameters of the plan file's nearest-diameter rule so that each branch
  receives exactly one window.
* **separability.** Two hypotheses of different parts are *inseparable* when
  no grasp sequence ever makes their diameters more than ``2 eps`` apart (the
  multi-grasp form of sigma-equivalence, Section 3.2); :attr:`separation_depth`
  is the fewest grasps that separate each pair, a lower bound for any set that
  contains the pair.

References
----------
.. [1] A. S. Rao and K. Y. Goldberg, "Shape from Diameter: Recognizing
   Polygonal Parts with a Parallel-Jaw Gripper", 1993.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..errors import InvalidInputError
from ..io import Part
from ..polygon import Polygon
from ..squeeze import transfer_function
from ..tolerance import BOUNDARY_MARGIN, length_tol

__all__ = [
    "HypothesisSpace",
    "GraspCandidate",
    "normalize_parts",
    "reading_windows",
    "branch_labels",
    "UNREACHABLE",
    "LEAF_RULES",
    "random_polygon",
    "coinciding_parts",
]

PI = math.pi
UNREACHABLE = np.iinfo(np.int32).max // 2
LEAF_RULES = ("separable", "spec")


def _ro(a, dtype=None):
    a = np.array(a, dtype=dtype)
    a.setflags(write=False)
    return a


def normalize_parts(parts) -> list[Part]:
    """Accept ``Part`` objects, ``(name, polygon)`` pairs, polygons or vertex lists.

    Unnamed parts are called ``P1``, ``P2``, ...; names must be unique.
    """
    from ..checks import sequence

    out = []
    for i, p in enumerate(sequence("parts", parts)):
        if isinstance(p, Part):
            out.append(p)
        elif isinstance(p, Polygon):
            out.append(Part(f"P{i + 1}", p))
        elif isinstance(p, tuple) and len(p) == 2 and isinstance(p[0], str):
            poly = p[1] if isinstance(p[1], Polygon) else Polygon(p[1])
            out.append(Part(p[0], poly))
        else:
            out.append(Part(f"P{i + 1}", Polygon(p)))
    if not out:
        raise InvalidInputError("no parts given")
    names = [p.name for p in out]
    if len(set(names)) != len(names):
        raise InvalidInputError("part names must be unique")
    return out


def reading_windows(diameters, eps: float, tol: float = 0.0):
    """Maximal sets of diameters that one reading can be consistent with.

    Parameters
    ----------
    diameters : (k,) float
        Diameters of the hypotheses (any order, repeats allowed).
    eps : float
        Sensor error bound: a reading is within ``eps`` of the true diameter.
    tol : float
        Added to ``eps`` (closed intervals, floating point): diameters that
        are ``2 eps`` apart up to ``tol`` count as confusable.

    Returns
    -------
    windows : list of (k,) bool arrays
        Membership of each maximal window, in increasing diameter order.
    valleys : list of (lo, hi)
        Open interval of readings between window ``a`` and ``a + 1`` consistent
        only with hypotheses of both (or of neither).
    """
    d = np.asarray(diameters, float)
    e = float(eps) + float(tol)
    u = np.unique(d)
    # merge diameters equal up to tol into one class
    if len(u) > 1 and tol > 0:
        keep = np.concatenate([[True], np.diff(u) > tol])
        u = u[keep]
    cls = np.clip(np.searchsorted(u, d + tol, side="right") - 1, 0, len(u) - 1)
    J = np.searchsorted(u, u + 2 * e, side="right") - 1
    wins = []
    for i in range(len(u)):
        if i == 0 or J[i - 1] < J[i]:
            wins.append((i, int(J[i])))
    windows = [(cls >= i) & (cls <= j) for i, j in wins]
    valleys = []
    for (ia, ja), (ib, jb) in zip(wins[:-1], wins[1:]):
        valleys.append((float(u[ib - 1] + e), float(u[ja + 1] - e)))
    return windows, valleys


def branch_labels(windows_diams, valleys):
    """Branch diameters realising the windows under the nearest-diameter rule.

    Parameters
    ----------
    windows_diams : list of (k_a,) float
        The diameters of each window, in increasing order of windows.
    valleys : list of (lo, hi)
        As from :func:`reading_windows`.

    Returns
    -------
    list of (label, window index)
        Sorted labels; a window may get two labels (both branches then lead to
        the same sub-plan) when one label per window cannot put every
        midpoint between consecutive labels strictly inside its valley.
    """
    L = len(windows_diams)
    pref = [0.5 * (float(np.min(w)) + float(np.max(w))) for w in windows_diams]
    ok = True
    for a, (lo, hi) in enumerate(valleys):
        mid = 0.5 * (pref[a] + pref[a + 1])
        margin = 0.1 * (hi - lo)
        if not (lo + margin < mid < hi - margin):
            ok = False
            break
    if ok:
        return [(pref[a], a) for a in range(L)]
    m = [0.5 * (lo + hi) for lo, hi in valleys]
    out = []
    for a in range(L):
        if a > 0:
            gaps = [m[a - 1] - (m[a - 2] if a > 1 else m[a - 1] - 4 * (valleys[a - 1][1] - valleys[a - 1][0]) - 1.0),
                    (m[a] if a < L - 1 else m[a - 1] + 4 * (valleys[a - 1][1] - valleys[a - 1][0]) + 1.0) - m[a - 1]]
            out.append((m[a - 1] + 0.25 * min(gaps), a))
        if a < L - 1:
            gaps = [m[a] - (m[a - 1] if a > 0 else m[a] - 4 * (valleys[a][1] - valleys[a][0]) - 1.0),
                    (m[a + 1] if a < L - 2 else m[a] + 4 * (valleys[a][1] - valleys[a][0]) + 1.0) - m[a]]
            out.append((m[a] - 0.25 * min(gaps), a))
    out.sort()
    return out


@dataclass(frozen=True)
class GraspCandidate:
    """One class of equivalent grasp angles for a hypothesis set.

    Attributes
    ----------
    x : float
        A safe representative angle in ``[0, pi)`` (middle of the widest run
        of cells with this effect).
    width : float
        Width of that run (radians): the rotation error the choice survives
        is ``width / 2``.
    moved : (k,) int
        New hypothesis index of each input hypothesis.
    """

    x: float
    width: float
    moved: np.ndarray


class HypothesisSpace:
    """All hypotheses (part, stable orientation) of a part set, with their dynamics.

    Parameters
    ----------
    parts : sequence of Part, polygons or vertex lists
    eps : float
        Sensor error bound (> 0).
    leaf_rule : {"separable", "spec"}
        When a set of hypotheses needs no further grasp (:attr:`must_separate`).

    Attributes
    ----------
    names : tuple of str
    part : (n,) int
        Part index of each hypothesis.
    phi : (n,) float
        Its stable orientation (jaw orientation in the part frame), in [0, pi).
    diameter : (n,) float
        ``d(phi)``, the reading it gives (up to eps).
    prior : (n,) float
        Fraction of ``[0, pi)`` whose squeeze ends in it (its step's width / pi):
        the chance a first grasp at a uniformly random orientation yields it.
    tol : float
        Length tolerance (``REL_TOL`` times the largest part size).
    """

    def __init__(self, parts, eps: float, leaf_rule: str = "separable"):
        if leaf_rule not in LEAF_RULES:
            raise InvalidInputError(f"leaf_rule must be one of {LEAF_RULES}, got {leaf_rule!r}")
        self.leaf_rule = leaf_rule
        from ..checks import positive

        eps = positive("eps", eps)
        self.parts = normalize_parts(parts)
        self.eps = eps
        self.names = tuple(p.name for p in self.parts)
        self.transfer = [transfer_function(p.polygon) for p in self.parts]
        part, phi, dia, w, off = [], [], [], [], []
        for k, T in enumerate(self.transfer):
            off.append(len(part))
            for (s, e, z, dz) in T.steps():
                part.append(k)
                phi.append(z)
                dia.append(dz)
                w.append((e - s) / PI)
        self.offset = _ro(off, np.int64)
        self.part = _ro(part, np.int64)
        self.phi = _ro(phi, float)
        self.diameter = _ro(dia, float)
        self.prior = _ro(w, float)
        self.n = len(part)
        self.tol = length_tol(max(p.polygon.size for p in self.parts))

    # -- moves --------------------------------------------------------------
    def move(self, hyps, x: float) -> np.ndarray:
        """Hypothesis indices after a grasp at relative angle ``x``."""
        hyps = np.asarray(hyps, np.int64)
        out = np.empty_like(hyps)
        for k, T in enumerate(self.transfer):
            sel = self.part[hyps] == k
            if np.any(sel):
                out[sel] = T.step_index(self.phi[hyps[sel]] + x) + self.offset[k]
        return out

    @cached_property
    def _cell_bounds(self) -> np.ndarray:
        """``(G,)`` sorted starts of the grasp-angle cells (cheap: no table)."""
        pts = []
        for h in range(self.n):
            T = self.transfer[self.part[h]]
            pts.append(np.remainder(T.boundaries - self.phi[h], PI))
        b = np.unique(np.concatenate(pts))
        # boundaries closer than a hair are one boundary
        keep = np.concatenate([[True], np.diff(b) > 1e-12])
        b = b[keep]
        if len(b) > 1 and b[-1] - b[0] > PI - 1e-12:
            b = b[:-1]
        return b

    def predicted_bytes(self) -> int:
        """Peak bytes of the search's tables, predicted from the sizes.

        The larger of :attr:`move_table` (the ``(n, G)`` int64 table plus, for
        the part with most hypotheses ``n_k``, three ``(n_k, G)`` temporaries)
        and :attr:`separation_depth` (about 17 bytes per pair and cell: the
        ``(n, n, G)`` float differences and their absolute values, then the
        boolean mask with the int64 gather and ``where`` of each iteration),
        both on top of the ``(n, G)`` table. Measured peaks: 0.96-1.02 times
        this for ``n = 17 ... 144`` hypotheses (one to ten parts).
        """
        G = len(self._cell_bounds)
        nk = int(np.bincount(self.part).max()) if self.n else 0
        table = 8 * G * self.n
        return max(table + 24 * G * nk, table + 8 * G * self.n + 17 * G * self.n * self.n)

    def reserve(self, budget) -> None:
        """Refuse, through ``budget.reserve``, tables beyond the memory limit (before allocating)."""
        budget.reserve(self.predicted_bytes(),
                       f"the optimal planner's tables ({self.n} hypotheses, {len(self._cell_bounds)} "
                       f"grasp-angle cells, {self.n} x {self.n} x {len(self._cell_bounds)} pair table)")

    @cached_property
    def _cells(self):
        """Global arrangement of grasp angles over all hypotheses.

        Returns (starts (G,), widths (G,), table (n, G)): cell c is
        ``[starts[c], starts[c] + widths[c])`` (mod pi) and every angle in it
        moves hypothesis h to ``table[h, c]``.
        """
        b = self._cell_bounds
        widths = np.diff(np.append(b, b[0] + PI))
        mids = np.remainder(b + 0.5 * widths, PI)
        table = np.empty((self.n, len(b)), np.int64)
        for k, T in enumerate(self.transfer):
            rows = np.nonzero(self.part == k)[0]
            table[rows] = T.step_index(self.phi[rows][:, None] + mids[None, :]) + self.offset[k]
        return _ro(b, float), _ro(widths, float), _ro(table)

    @property
    def cell_starts(self) -> np.ndarray:
        return self._cells[0]

    @property
    def cell_widths(self) -> np.ndarray:
        return self._cells[1]

    @property
    def move_table(self) -> np.ndarray:
        """``(n, G)`` int: the hypothesis each one moves to, per grasp-angle cell."""
        return self._cells[2]

    def candidates(self, hyps) -> list[GraspCandidate]:
        """Every distinct effect a grasp can have on ``hyps``, with a safe angle.

        Parameters
        ----------
        hyps : (k,) int
            Hypothesis indices.
        """
        hyps = np.asarray(hyps, np.int64)
        starts, widths, table = self._cells
        sub = table[hyps]  # (k, G)
        G = sub.shape[1]
        # runs of consecutive cells with the same effect (cyclically)
        change = np.any(sub != np.roll(sub, 1, axis=1), axis=0)
        if not np.any(change):
            return [GraspCandidate(0.5 * PI, PI, sub[:, 0].copy())] if PI > 2 * BOUNDARY_MARGIN else []
        first = int(np.argmax(change))
        order = (np.arange(G) + first) % G
        ch = change[order]
        run_id = np.cumsum(ch) - 1
        n_runs = int(run_id[-1]) + 1
        run_w = np.bincount(run_id, weights=widths[order], minlength=n_runs)
        run_first = order[np.searchsorted(run_id, np.arange(n_runs))]
        cols = sub[:, run_first].T  # (n_runs, k)
        uniq, inv = np.unique(cols, axis=0, return_inverse=True)
        inv = np.asarray(inv).reshape(-1)
        out = []
        for u in range(len(uniq)):
            rs = np.nonzero(inv == u)[0]
            r = rs[np.argmax(run_w[rs])]
            w = float(run_w[r])
            if w <= 2 * BOUNDARY_MARGIN:
                continue
            x = float(np.remainder(starts[run_first[r]] + 0.5 * w, PI))
            out.append(GraspCandidate(x, w, uniq[u].copy()))
        return out

    # -- readings -----------------------------------------------------------
    def outcomes(self, hyps):
        """Split hypotheses by the reading their current diameters give.

        Returns ``(windows, valleys)`` as :func:`reading_windows`, where each
        window is a sorted tuple of distinct hypothesis indices.
        """
        hyps = np.asarray(hyps, np.int64)
        win, val = reading_windows(self.diameter[hyps], self.eps, self.tol)
        return [tuple(sorted(set(hyps[w].tolist()))) for w in win], val

    def labels(self, windows, valleys):
        """Branch diameters for ``windows`` (see :func:`branch_labels`)."""
        return branch_labels([self.diameter[list(w)] for w in windows], valleys)

    # -- separability -------------------------------------------------------
    @cached_property
    def separation_depth(self) -> np.ndarray:
        """``(n, n)`` int: fewest grasps after which hypotheses a, b (of
        different parts) give readings no eps-error can confuse;
        ``UNREACHABLE`` for inseparable pairs, 0 on same-part pairs.

        Value iteration on the pair graph: a pair is separated by a grasp if
        its moved diameters differ by more than ``2 eps``, otherwise it
        becomes the moved pair.
        """
        table = self.move_table
        n, G = table.shape
        e2 = 2 * (self.eps + self.tol)
        D = self.diameter[table]  # (n, G)
        sep_now = np.abs(D[:, None, :] - D[None, :, :]) > e2  # (n, n, G)
        same = self.part[:, None] == self.part[None, :]
        dist = np.full((n, n), UNREACHABLE, np.int64)
        dist[same] = 0
        one = np.any(sep_now, axis=2) & ~same
        dist[one] = 1
        a_idx = table[:, None, :]
        b_idx = table[None, :, :]
        budget = getattr(self, "budget", None)  # set by the planner using this space
        for it in range(n * n):
            if budget is not None:
                budget.tick(it, None, "planning (optimal: separation depths, iterations)")
            nxt = dist[np.broadcast_to(a_idx, (n, n, G)), np.broadcast_to(b_idx, (n, n, G))]
            nxt = np.where(sep_now, 0, nxt)
            cand = 1 + nxt.min(axis=2)
            cand = np.minimum(cand, UNREACHABLE)
            new = np.where(same, 0, np.minimum(dist, cand))
            if np.array_equal(new, dist):
                break
            dist = new
        dist.setflags(write=False)
        return dist

    @cached_property
    def inseparable(self) -> np.ndarray:
        """``(n, n)`` bool: hypotheses of different parts no grasp sequence separates."""
        m = self.separation_depth >= UNREACHABLE
        m.setflags(write=False)
        return m

    def sigma_equivalent_pairs(self) -> list[tuple[str, str]]:
        """Part-name pairs having some inseparable pair of stable orientations."""
        a, b = np.nonzero(np.triu(self.inseparable))
        pairs = sorted({(self.names[self.part[i]], self.names[self.part[j]]) for i, j in zip(a, b)})
        return [tuple(sorted(p)) for p in pairs]

    @cached_property
    def sigma_equivalent_parts(self) -> np.ndarray:
        """``(k, k)`` bool: parts sigma-equivalent under the reading model (Section 3.2).

        Parts P, Q are when some stable orientations u of P and v of Q have
        confusable diameters (within ``2 eps``) and no single grasp makes them
        differ by more than ``2 eps`` (an empty resolving set R((u, v)) at
        threshold ``2 eps``, 3.4) -- the test a plan's leaves are judged by.
        """
        e2 = 2 * (self.eps + self.tol)
        D = self.diameter[self.move_table]
        k = len(self.names)
        out = np.zeros((k, k), bool)
        budget = getattr(self, "budget", None)
        for a in range(self.n):
            if budget is not None:
                budget.tick(a, self.n, "planning (optimal: sigma-equivalent parts)")
            close = np.abs(self.diameter - self.diameter[a]) <= e2
            never = ~np.any(np.abs(D - D[a][None, :]) > e2, axis=1)
            for b in np.nonzero(close & never & (self.part != self.part[a]))[0]:
                out[self.part[a], self.part[b]] = out[self.part[b], self.part[a]] = True
        out.setflags(write=False)
        return out

    @cached_property
    def must_separate(self) -> np.ndarray:
        """``(n, n)`` bool: hypothesis pairs that may not end in one leaf.

        ``leaf_rule="separable"``: pairs of different parts that some grasp
        sequence separates (a leaf names several parts only when its
        hypotheses cannot be told apart). ``leaf_rule="spec"``: pairs of parts
        that are not sigma-equivalent (the weakest leaves a plan may have).
        """
        diff = self.part[:, None] != self.part[None, :]
        if self.leaf_rule == "spec":
            m = diff & ~self.sigma_equivalent_parts[self.part[:, None], self.part[None, :]]
        else:
            m = diff & ~self.inseparable
        m.setflags(write=False)
        return m

    def is_resolved(self, hyps) -> bool:
        """True when no further grasp is needed (see :attr:`must_separate`)."""
        hyps = np.asarray(hyps, np.int64)
        ps = self.part[hyps]
        if np.all(ps == ps[0]):
            return True
        return not bool(np.any(self.must_separate[np.ix_(hyps, hyps)]))

    def pair_bound(self, hyps) -> int:
        """Largest separation depth among pairs of ``hyps`` that must be separated
        (a lower bound on the grasps still needed; ``UNREACHABLE`` if impossible)."""
        hyps = np.asarray(hyps, np.int64)
        sub = np.where(self.must_separate[np.ix_(hyps, hyps)], self.separation_depth[np.ix_(hyps, hyps)], 0)
        return int(sub.max()) if sub.size else 0

    def part_names(self, hyps) -> tuple[str, ...]:
        ps = sorted(set(int(p) for p in self.part[np.asarray(hyps, np.int64)]))
        return tuple(self.names[p] for p in ps)

    @cached_property
    def max_branches(self) -> int:
        """An upper bound on the branches of any grasp: the distinct stable
        diameters (each window of readings starts at a different one)."""
        u = np.unique(self.diameter)
        return int(1 + np.count_nonzero(np.diff(u) > self.tol))


def random_polygon(rng, n_vertices: int = 5) -> Polygon:
    """A random convex polygon: ``n_vertices`` points at sorted random angles
    on a randomly perturbed circle (the hull is taken, so it may have fewer)."""
    ang = np.sort(rng.uniform(0, 2 * PI, n_vertices))
    r = rng.uniform(0.6, 1.4, n_vertices)
    return Polygon(np.column_stack([r * np.cos(ang), r * np.sin(ang)]))


def coinciding_parts(count: int, seed=0, n_vertices: int = 5, *, which: str = "min",
                     min_stable: int = 2) -> list[Part]:
    """Random parts scaled so that one stable diameter of each equals 1.

    With ``which="min"`` each part's smallest stable diameter is scaled to 1,
    so a first reading of 1 is consistent with all of them: a clique of at
    least ``count`` vertices in the graph of stable diameters (Section 3.4),
    the hard case for recognition. ``which="random"`` scales a randomly chosen
    stable diameter instead. Parts with fewer than ``min_stable`` stable
    orientations are redrawn (one-stable-orientation parts of equal width are
    sigma-equivalent).

    Returns parts named ``R1`` ... ``R<count>``.
    """
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < count:
        P = random_polygon(rng, n_vertices)
        T = transfer_function(P)
        dz = T.step_diameters
        if len(dz) < min_stable:
            continue
        target = float(np.min(dz)) if which == "min" else float(dz[rng.integers(len(dz))])
        out.append(Part(f"R{len(out) + 1}", P.scaled(1.0 / target)))
    return out
