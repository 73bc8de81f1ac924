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
  contains the pair. It is computed on blocks of interchangeable hypotheses
  (:mod:`shapediam.recognition.planning.blocks`), so parts with many vertices and
  coinciding readings (a regular 1000-gon) cost what their structure costs.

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

from shapediam.errors import InvalidInputError
from shapediam.io import Part
from shapediam.geometry.polygon import Polygon
from shapediam.recognition.squeeze import transfer_function
from shapediam.tolerance import BOUNDARY_MARGIN, length_tol
from shapediam.recognition.planning.blocks import (UNREACHABLE, hypothesis_blocks, one_grasp_bytes, pair_analysis,
                                                   pair_bytes, row_ids)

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
LEAF_RULES = ("separable", "spec")


def _ro(a, dtype=None):
    a = np.array(a, dtype=dtype)
    a.setflags(write=False)
    return a


def normalize_parts(parts) -> list[Part]:
    """Accept ``Part`` objects, ``(name, polygon)`` pairs, polygons or vertex lists.

    Unnamed parts are called ``P1``, ``P2``, ...; names must be unique.
    """
    from shapediam.checks import sequence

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
        from shapediam.checks import positive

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
        """Peak bytes of the planner's tables, predicted from the sizes before they are built.

        ``24 n^2`` for the ``(n, n)`` pair tables (readings, depths, one-grasp
        separations, the pairs that must be told apart). When some two parts
        can be told apart at all (:attr:`_dynamic`), the largest of: building
        :attr:`move_table` (the ``(n, G)`` int64 table plus, for the part with
        most hypotheses ``n_k``, three ``(n_k, G)`` temporaries); refining the
        blocks of equivalent hypotheses (about five ``(n, G)`` arrays, skipped
        when every hypothesis is its own block from the start); and the pair
        analysis on ``B0`` blocks (:func:`.blocks.pair_bytes`, in chunks), ``B0`` the
        blocks before refinement (refinement only splits, so the blocks it
        ends with need at least this much; the exact size is reserved again
        once known); plus the search's one-grasp bitsets (:func:`.blocks.one_grasp_bytes`,
        capped). The dense ``(n, n, G)`` table of all pairs and cells is never built."""
        n = self.n
        pairs = 24 * n * n
        if not self._dynamic:
            return pairs
        G = len(self._cell_bounds)
        nk = int(np.bincount(self.part).max()) if n else 0
        table = 8 * G * n
        b0 = self._initial_blocks
        refine = table + 40 * G * n if b0 < n else 0
        return max(table + 24 * G * nk, refine, table + pairs + pair_bytes(b0, G)) + one_grasp_bytes(self)

    @cached_property
    def _initial_blocks(self) -> int:
        """Blocks before refinement: distinct (part, confusable set) pairs."""
        return int(row_ids(np.column_stack([self.part, np.packbits(self.confusable_now, axis=1)])).max()) + 1

    def reserve(self, budget) -> None:
        """Refuse, through ``budget.reserve``, tables beyond the memory limit (before allocating)."""
        budget.reserve(self.predicted_bytes(),
                       f"the optimal planner's tables ({self.n} hypotheses, {len(self._cell_bounds)} "
                       f"grasp-angle cells, at least {self._initial_blocks} blocks of equivalent hypotheses)")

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

    def candidate_effects(self, hyps):
        """Every distinct effect a grasp can have on ``hyps``, as arrays.

        Parameters
        ----------
        hyps : (k,) int
            Hypothesis indices.

        Returns
        -------
        xs : (R,) float
            A safe angle per effect (middle of its widest run of cells).
        widths : (R,) float
            Width of that run (radians).
        moved : (R, k) int
            Row r: the hypothesis each input moves to under effect r; rows in
            lexicographic order (the order of :meth:`candidates`).
        """
        hyps = np.asarray(hyps, np.int64)
        starts, widths, table = self._cells
        sub = table[hyps]  # (k, G)
        G = sub.shape[1]
        # runs of consecutive cells with the same effect (cyclically)
        change = np.empty(G, bool)
        change[1:] = np.any(sub[:, 1:] != sub[:, :-1], axis=0)
        change[0] = bool(np.any(sub[:, 0] != sub[:, -1]))
        if not np.any(change):
            if PI > 2 * BOUNDARY_MARGIN:
                return np.array([0.5 * PI]), np.array([PI]), sub[:, :1].T.copy()
            return np.empty(0), np.empty(0), np.empty((0, len(hyps)), np.int64)
        first = int(np.argmax(change))
        order = (np.arange(G) + first) % G
        ch = change[order]
        run_id = np.cumsum(ch) - 1
        n_runs = int(run_id[-1]) + 1
        run_w = np.bincount(run_id, weights=widths[order], minlength=n_runs)
        run_first = order[np.searchsorted(run_id, np.arange(n_runs))]
        cols = sub[:, run_first].T  # (n_runs, k)
        # distinct effects by hashing, then only those few sorted lexicographically
        ids = row_ids(cols)
        first = np.zeros(int(ids.max()) + 1, np.int64)
        first[ids[::-1]] = np.arange(n_runs)[::-1]
        reps = cols[first]
        lex = np.lexsort(reps.T[::-1])
        rank = np.empty_like(lex)
        rank[lex] = np.arange(len(lex))
        uniq, inv = reps[lex], rank[ids]
        # widest run of each effect: the first among equals, as a stable sort gives
        srt = np.lexsort((np.arange(n_runs), -run_w, inv))
        head = np.ones(n_runs, bool)
        head[1:] = inv[srt][1:] != inv[srt][:-1]
        best = srt[head]  # one run per effect, effects in order
        w = run_w[best]
        ok = w > 2 * BOUNDARY_MARGIN
        xs = np.remainder(starts[run_first[best]] + 0.5 * w, PI)
        return xs[ok], w[ok], uniq[ok]

    def candidates(self, hyps) -> list[GraspCandidate]:
        """Every distinct effect a grasp can have on ``hyps``, with a safe angle.

        Parameters
        ----------
        hyps : (k,) int
            Hypothesis indices.
        """
        xs, ws, moved = self.candidate_effects(hyps)
        return [GraspCandidate(float(x), float(w), m.copy()) for x, w, m in zip(xs, ws, moved)]

    # -- readings -----------------------------------------------------------
    def outcomes(self, hyps):
        """Split hypotheses by the reading their current diameters give.

        Returns ``(windows, valleys)`` as :func:`reading_windows`, where each
        window is a sorted tuple of distinct hypothesis indices.
        """
        hyps = np.asarray(hyps, np.int64)
        win, val = reading_windows(self.diameter[hyps], self.eps, self.tol)
        return [tuple(sorted(set(hyps[w].tolist()))) for w in win], val

    @cached_property
    def _reading_index(self):
        """Global tables that make :func:`reading_windows` of any subset cheap.

        With ``U`` the sorted distinct diameters, a subset's windows depend only
        on which entries of ``U`` it holds: ``gt[h]`` is the last entry at most
        ``d_h + tol`` (a hypothesis's class is the last merged-class head at or
        before it), ``g2[j]`` the last entry within ``2 (eps + tol)`` above
        ``U[j]`` (the end of a window starting there), and ``prefix[p]`` the
        bitmask of the hypotheses with ``gt < p`` (a window is a range of gt).
        """
        d = self.diameter
        e = float(self.eps) + float(self.tol)
        U = np.unique(d)
        urank = np.searchsorted(U, d)
        gt = np.searchsorted(U, d + self.tol, side="right") - 1
        g2 = np.searchsorted(U, U + 2 * e, side="right") - 1
        order = np.argsort(gt, kind="stable")
        prefix = [0] * (len(U) + 1)
        acc, i = 0, 0
        for p in range(len(U) + 1):
            while i < self.n and gt[order[i]] < p:
                acc |= 1 << int(order[i])
                i += 1
            prefix[p] = acc
        return U, urank, gt, g2, prefix, e

    def mask(self, hyps) -> int:
        """The bitmask (bit h set for each hypothesis h) of a set of hypotheses."""
        row = np.zeros(self.n, bool)
        row[np.asarray(hyps, np.int64)] = True
        return int.from_bytes(np.packbits(row, bitorder="little").tobytes(), "little")

    def members(self, mask: int) -> np.ndarray:
        """``(k,)`` int: the sorted hypotheses of a bitmask (inverse of :meth:`mask`)."""
        nb = (self.n + 7) // 8
        bits = np.unpackbits(np.frombuffer(mask.to_bytes(nb, "little"), np.uint8), bitorder="little")
        return np.flatnonzero(bits[: self.n])

    def outcome_masks(self, moved, valleys: bool = True):
        """:meth:`outcomes` of many hypothesis sets at once, windows as bitmasks.

        Parameters
        ----------
        moved : (R, k) int
            Row r lists (with repeats allowed) the hypotheses of set r.

        valleys : bool
            Also return the valleys (``False``: windows only).

        Returns
        -------
        list of (windows, valleys)
            Per row, exactly :func:`reading_windows` of the set's diameters
            (same windows, same valley floats), each window the bitmask of
            its hypotheses; with ``valleys=False`` only the windows.
        """
        moved = np.asarray(moved, np.int64)
        R = moved.shape[0]
        U, urank, gt, g2, prefix, e = self._reading_index
        m = len(U)
        rows = np.arange(R)[:, None]
        pres = np.zeros((R, m), bool)
        pres[rows, urank[moved]] = True
        hyp = np.zeros((R, self.n), bool)
        hyp[rows, moved] = True
        packed = np.packbits(hyp, axis=1, bitorder="little")
        ar = np.arange(m)
        # previous present entry of each entry (-1: none), for the merge of values within tol
        lastp = np.maximum.accumulate(np.where(pres, ar, -1), axis=1)
        prevp = np.full((R, m), -1)
        prevp[:, 1:] = lastp[:, :-1]
        if self.tol > 0:
            keep = pres & ((prevp < 0) | (U[None, :] - U[np.maximum(prevp, 0)] > self.tol))
        else:
            keep = pres
        lastk = np.maximum.accumulate(np.where(keep, ar, -1), axis=1)
        J = lastk[:, g2]  # (R, m): window end (a kept entry) of a window starting at each kept entry
        prevk = np.full((R, m), -1)
        prevk[:, 1:] = lastk[:, :-1]
        Jprev = np.where(prevk >= 0, np.take_along_axis(J, np.maximum(prevk, 0), axis=1), -1)
        start = keep & ((prevk < 0) | (Jprev < J))
        # next kept entry after each entry (m: none), for a window's end in gt terms
        nextk = np.minimum.accumulate(np.where(keep, ar, m)[:, ::-1], axis=1)[:, ::-1]
        nxt = np.full((R, m + 1), m)
        nxt[:, :-1] = nextk
        # every window of every row at once (row-major: rows in order, windows by diameter)
        wr, st = np.nonzero(start)
        js = J[wr, st]
        ends = nxt[wr, js + 1]
        nb = packed.shape[1]
        buf = packed.tobytes()
        masks = [int.from_bytes(buf[r * nb:(r + 1) * nb], "little") for r in range(R)]
        wm = [masks[r] & (prefix[hi] ^ prefix[lo]) for r, lo, hi in zip(wr.tolist(), st.tolist(), ends.tolist())]
        offs = np.concatenate([[0], np.cumsum(np.bincount(wr, minlength=R))]).tolist()
        if not valleys:
            return [wm[o:o2] for o, o2 in zip(offs[:-1], offs[1:])]
        # the valley between windows t and t + 1 of one row (across rows: unused, indices clipped)
        vlo = (U[np.clip(prevk[wr[1:], st[1:]], 0, m - 1)] + e).tolist()
        vhi = (U[np.minimum(nxt[wr[:-1], js[:-1] + 1], m - 1)] - e).tolist()
        vals = list(zip(vlo, vhi))
        return [(wm[o:o2], vals[o:o2 - 1]) for o, o2 in zip(offs[:-1], offs[1:])]

    def labels(self, windows, valleys):
        """Branch diameters for ``windows`` (see :func:`branch_labels`)."""
        return branch_labels([self.diameter[list(w)] for w in windows], valleys)

    # -- separability -------------------------------------------------------
    @cached_property
    def confusable_now(self) -> np.ndarray:
        """``(n, n)`` bool: ``|d_a - d_b| > 2 (eps + tol)`` -- one reading tells a and b apart.

        (Named for what the search needs: True means *not* confusable.)
        """
        d = self.diameter
        m = np.abs(d[:, None] - d[None, :]) > 2 * (self.eps + self.tol)
        m.setflags(write=False)
        return m

    @cached_property
    def _dynamic(self) -> bool:
        """False when every two parts have all stable diameters mutually confusable.

        Then no grasp sequence separates anything (every move stays among
        confusable pairs) and the separation analysis needs no move table.
        """
        c = self.confusable_now
        diff = self.part[:, None] != self.part[None, :]
        return bool(np.any(c & diff))

    def _blocks(self) -> np.ndarray:
        """``(n,)`` int: blocks of equivalent hypotheses (:func:`.blocks.hypothesis_blocks`)."""
        return hypothesis_blocks(self)

    @cached_property
    def _pair_analysis(self):
        """``(depth, one)`` on blocks, expanded to hypotheses (:func:`.blocks.pair_analysis`)."""
        return pair_analysis(self)

    @cached_property
    def separation_depth(self) -> np.ndarray:
        """``(n, n)`` int: fewest grasps after which hypotheses a, b (of
        different parts) give readings no eps-error can confuse;
        ``UNREACHABLE`` for inseparable pairs, 0 on same-part pairs.

        A pair is separated by a grasp if its moved diameters differ by more
        than ``2 eps``, otherwise it becomes the moved pair: the depth is 1 plus
        the shortest path, over grasp-angle cells, to a pair one grasp
        separates. Computed on the blocks of :meth:`_blocks` (exact: block
        members have equal depths), one pair of blocks per row, not as the
        ``(n, n, G)`` table of all pairs and cells.
        """
        dist = self._pair_analysis[0]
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
        one = self._pair_analysis[1]
        k = len(self.names)
        ia, ib = np.nonzero(~self.confusable_now & ~one & (self.part[:, None] != self.part[None, :]))
        out = np.zeros((k, k), bool)
        out[self.part[ia], self.part[ib]] = True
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
