"""Planner SUBOPTIMAL (Rao & Goldberg, Section 3.5.1) and its on-line strategy.

Two variants share the code:

``variant="paper"`` -- as printed. The graph ``G_eps`` joins diameters within
  eps; the first reading hashes onto a maximal clique (a connected component,
  as the paper assumes components are cliques), whose branch diameter is the
  clique's mean diameter (delta_C of 3.4). A queue of cliques is emptied: pop
  a clique T, pick an edge with a non-empty R(e) (through Lemma 7: only edges
  at one vertex are tried), an angle x in R(e), migrate every vertex to
  ``Gamma_v(phi_v + x)`` (step 4.1; duplicates merged), append x and the new
  diameter to the vertex's lists A_v, D_v (step 4.2) and split T by the new
  diameters (two vertices stay together when their diameters are within eps).
  Sub-cliques of one vertex, or with every R(e) empty, end as leaves.

``variant="package"`` (default) -- the same algorithm made correct for
  the package's reading model. A reading ``D + noise`` with ``|noise| <= eps`` can
  be within eps of two stable diameters up to ``2 eps`` apart, so the graph
  joins diameters within ``2 eps`` and ``R(e)`` asks for a difference larger
  than ``2 eps``. A node has one branch per distinct diameter; the child of a
  branch holds every hypothesis whose interval ``[d - eps, d + eps]`` meets the
  branch's reading cell (the readings nearest to it), so children may overlap
  and a component need not be a clique (a chain of close diameters is cut into
  small windows by the first reading). The grasp is chosen as in the paper
  (an angle of R(e) for the first pair of different parts with a non-empty
  R(e)) if it splits the set into groups more than 2 eps apart; otherwise any
  atom that does; otherwise any atom whose cells are all smaller than the set;
  otherwise cuts placed between the consistency intervals (:func:`cut_split`);
  otherwise a short look-ahead over grasps that only move the hypotheses
  (sigma-equivalence at one pair of orientations does not survive migration
  in general, footnote 19). Sets that cannot be split end in a leaf naming
  their parts, reported as indistinguishable. It stops as soon as the part is
  known (footnote 13), not the orientation. Subtrees of equal hypothesis
  sets are built once.

Every returned plan can be checked with :func:`shapediam.recognition.verify.verify_plan`.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field

import numpy as np

from shapediam.budget import Budget, as_budget
from shapediam.errors import InvalidInputError
from shapediam.recognition.graph import PartLibrary, StableDiameterGraph, _atom_interval, _atom_mids, distinct_values, group_by_threshold
from shapediam.recognition.plan import GraspNode, Leaf, Plan
from shapediam.tolerance import BOUNDARY_MARGIN, length_tol
from shapediam.recognition.planning import angles
from shapediam.recognition.planning.cells import (cell_children, column_sets, cut_labels, cut_split,  # noqa: F401
                                                  largest_cell, largest_cut_child)
from shapediam.recognition.planning.migration_index import MigrationIndex, mask_of

__all__ = ["plan", "suboptimal", "SuboptimalResult", "run_online", "VARIANTS"]

PI = math.pi
VARIANTS = ("package", "paper")


@dataclass
class SuboptimalResult:
    """Everything SUBOPTIMAL computed: the plan, the graph, and the lists A_v, D_v.

    ``lists[v]`` is ``(A_v, D_v)`` for each original vertex v (paper variant;
    the on-line strategy reads them); ``events`` counts what happened
    (grasps placed, grasps that failed to partition, look-aheads, stuck sets).
    """

    plan: Plan
    graph: StableDiameterGraph
    lists: dict = field(default_factory=dict)
    events: dict = field(default_factory=dict)
    q_prime: int = 0


class _Builder:
    def __init__(self, graph: StableDiameterGraph, variant: str, angle: str, lookahead: int,
                 lookahead_states: int = 200, budget: Budget | None = None):
        self.g = graph
        self.budget = as_budget(budget)
        self.lib: PartLibrary = graph.library
        self.paper = variant == "paper"
        self.angle = angle
        self.lookahead = lookahead
        self.lookahead_states = lookahead_states
        self.thr = graph.join_threshold
        self.lists = {v.id: ([], []) for v in graph.vertices}
        self.events = {"grasps": 0, "no_partition": 0, "fallback_atoms": 0, "cells": 0, "cuts": 0, "lookahead": 0, "stuck": 0}
        self.rot_margin = math.inf
        self.min_separation = math.inf
        self.stuck_sets: list[tuple[str, ...]] = []
        self.memo: dict = {}
        # Look-ahead bookkeeping shared by every set (package variant): the
        # atoms of each visited state, and for each state the largest depth
        # budget from which a search through it found no splitting grasp.
        # Without them every stuck set repeats the same breadth-first search,
        # and libraries with many eps-confusable parts spend minutes there.
        self._state_atoms: dict = {}
        self._dead: dict = {}
        self._cell_memo: dict = {}
        self._cut_memo: dict = {}
        self._largest_memo: dict = {}
        self._length_tol = length_tol(self.lib.scale)  # np.finfo per call was measurable
        self._cut_fit_memo: dict = {}
        self._index: MigrationIndex | None | bool = None  # built on first use; False: not kept

    def _migration_index(self) -> MigrationIndex | None:
        """The library's table of migrations (one per plan), or None when it is too large to keep."""
        if self._index is None:
            self._index = False
            if not self.paper and MigrationIndex.fits(self.lib, self.budget.memory_limit):
                idx = MigrationIndex(self.lib)
                if idx.exact:
                    self._index = idx
        return self._index or None

    # -- the recursion over sets of hypotheses ----------------------------------
    def resolve(self, T: dict[int, list[int]], path: frozenset = frozenset()):
        if not self.paper:
            key = frozenset(T)
            if key not in self.memo:
                self.memo[key] = self._resolve(T, path)
            return self.memo[key]
        return self._resolve(T, path)

    def _resolve(self, T: dict[int, list[int]], path: frozenset):
        self.budget.tick(self.events["grasps"], None, "planning (suboptimal, grasps placed)")
        vs = sorted(T)
        parts = sorted({self.lib.vertices[v].part_index for v in vs})
        done = len(vs) == 1 if self.paper else len(parts) == 1
        if done:
            return self._leaf(vs)
        choice = self._choose(vs, path | {frozenset(vs)})
        if choice is None:
            self.events["stuck"] += 1
            if len(parts) > 1:
                self.stuck_sets.append(tuple(self.lib.names[p] for p in parts))
            return self._leaf(vs)
        x, half_width, how = choice
        self.events["grasps"] += 1
        self.rot_margin = min(self.rot_margin, half_width)
        newT: dict[int, list[int]] = {}
        idx = self._migration_index()
        if idx is None:
            tgt = {v: int(self.lib.migrate(v, x)) for v in vs}
        else:  # x is a usable atom's middle, over 1e-6 from any start: both searches agree
            tgt = dict(zip(vs, idx.table(vs, [x % PI])[:, 0].tolist()))
        for v in vs:
            newT.setdefault(tgt[v], []).extend(T[v])
            for o in T[v]:
                self.lists[o][0].append(float(x))
                self.lists[o][1].append(float(self.lib.diameters[tgt[v]]))
        nv = sorted(newT)
        dnew = self.lib.diameters[nv]
        lab = group_by_threshold(dnew, self.thr)
        if lab.max() > 0:
            srt = np.sort(dnew)
            gaps = np.diff(srt)
            self.min_separation = min(self.min_separation, float(gaps[gaps > self.thr].min()))
        if how == "cuts":
            return self._cut_node(x, nv, dnew, newT, path | {frozenset(vs)})
        if not self.paper:
            return self._cell_node(x, nv, dnew, newT, path | {frozenset(vs)})
        branches = []
        for k in range(int(lab.max()) + 1):
            members = [v for v, l in zip(nv, lab) if l == k]
            sub = {v: newT[v] for v in members}
            child = self.resolve(sub, path | {frozenset(vs)})
            branches.extend(self._labels(members, child))
        return GraspNode(float(x), tuple(branches))

    def _cell_node(self, x, nv, dnew, newT, path):
        labels, children = self._cell_children(np.asarray(nv, int))  # dnew = diameters of nv
        branches = []
        for L, ch in zip(labels, children):
            members = [nv[i] for i in ch]
            branches.append((float(L), self.resolve({v: newT[v] for v in members}, path)))
        return GraspNode(float(x), tuple(branches))

    def _cut_node(self, x, nv, dnew, newT, path):
        labels, children = self._cut_split(np.asarray(nv, int))
        nodes = []
        for ch in children:
            members = [nv[i] for i in ch]
            nodes.append(self.resolve({v: newT[v] for v in members}, path) if members else None)
        # A cell no reading can reach still needs a node: reuse a neighbour's.
        for i in range(len(nodes)):
            if nodes[i] is None:
                nodes[i] = next(n for n in nodes[i:] + nodes[:i][::-1] if n is not None)
        return GraspNode(float(x), tuple((float(L), n) for L, n in zip(labels, nodes)))

    def _leaf(self, vs):
        names = tuple(sorted({self.lib.vertices[v].part for v in vs}, key=self.lib.names.index))
        ori = tuple((self.lib.vertices[v].part, self.lib.vertices[v].phi) for v in vs)
        return Leaf(names, ori)

    def _labels(self, members, child):
        d = self.lib.diameters[members]
        if self.paper:
            return [(float(np.mean(distinct_values(d, self.lib.scale))), child)]
        return [(float(v), child) for v in distinct_values(d, self.lib.scale)]

    # -- choosing the grasp --------------------------------------------------------
    def _atoms(self, vs):
        bps = self.lib.atoms(vs)
        # migrate_table's (k, G) ints and _splits_all's sorted diameters, gaps,
        # masks and minima over them: measured 4.1 (k, G) 8-byte arrays at once
        need = 4 * 8 * len(vs) * max(len(bps), 1)
        if need > self.budget.memory_limit:  # reserve refuses exactly these; most tables are small
            self.budget.reserve(need, f"SUBOPTIMAL's table of grasp outcomes ({len(vs)} orientations x {len(bps)} atoms)")
        mids = _atom_mids(bps)
        idx = self._migration_index()
        tab = self.lib.migrate_table(vs, mids) if idx is None else idx.table(vs, mids)
        return bps, mids, tab

    def _splits_all(self, tab) -> tuple[np.ndarray, np.ndarray]:
        """Per atom (column of ``tab``): does it split the set, and its smallest cut gap."""
        D = np.sort(self.lib.diameters[tab], axis=0)
        G = np.diff(D, axis=0)
        big = G > self.thr
        ok = big.any(axis=0)
        gap = np.where(big, G, np.inf).min(axis=0) if len(G) else np.zeros(tab.shape[1])
        return ok, np.where(ok, gap, 0.0)

    def _splits(self, tab_col) -> tuple[bool, float]:
        d = self.lib.diameters[np.unique(tab_col)]
        srt = np.sort(d)
        gaps = np.diff(srt)
        cut = gaps[gaps > self.thr]
        return (len(cut) > 0, float(cut.min()) if len(cut) else 0.0)

    def _edge(self, vs):
        """First edge at the first vertex with a non-empty R (Lemma 7)."""
        lib = self.lib
        if self.paper:
            v0 = vs[0]
            for w in vs[1:]:
                r = self.g.resolving_set(v0, w)
                if r:
                    return v0, w, r
            return None
        # Package: only pairs of different parts need resolving (footnote 13).
        for i, v0 in enumerate(vs):
            for w in vs[i + 1:]:
                if lib.part_of[w] != lib.part_of[v0]:
                    r = self.g.resolving_set(v0, w)
                    if r:
                        return v0, w, r
        return None

    def _choose(self, vs, path):
        bps, mids, tab = self._atoms(vs)
        edge = self._edge(vs)
        if self.paper:
            return self._choose_paper(vs, bps, mids, tab, edge)
        return self._choose_package(vs, bps, mids, tab, edge, path)

    def _choose_paper(self, vs, bps, mids, tab, edge):
        if edge is None:
            return None
        u, w, R = edge
        iu, iw = vs.index(u), vs.index(w)
        cands = []
        for k, x in enumerate(mids):
            if x in R:
                a, b = _atom_interval(bps, k) if len(bps) else (0.0, PI)
                diff = abs(self.lib.diameters[tab[iu, k]] - self.lib.diameters[tab[iw, k]])
                cands.append(angles.Candidate(a, b, diff, k))
        if self.angle == "sensor":
            c = angles.choose(cands, "sensor")
            if c is None:
                return None
            x, half = c.x, c.width / 2
        else:
            best = angles.middle_of_largest_run(R.runs())
            if best is None:
                return None
            x0, _ = best
            run = max(R.runs(), key=lambda r: (r[1] - r[0], -r[0]))
            x = angles.keep_clear(x0, bps, run)
            half = _distance_to(bps, x)
        col = self.lib.migrate_table(vs, [x])[:, 0]
        if not self._splits(col)[0]:
            # Lemma 6 promises a partition only for exact equality; with an eps
            # threshold a chain of diameters can keep T together.
            self.events["no_partition"] += 1
            return None
        return x, half, "groups"

    def _choose_package(self, vs, bps, mids, tab, edge, path):
        cands_edge, cands_all = [], []
        ok_all, gap_all = self._splits_all(tab)
        for k in np.flatnonzero(ok_all):
            a, b = _atom_interval(bps, k) if len(bps) else (0.0, PI)
            c = angles.Candidate(a, b, float(gap_all[k]), k)
            cands_all.append(c)
            if edge is not None and mids[k] in edge[2]:
                cands_edge.append(c)
        c = angles.choose(cands_edge, self.angle)
        if c is None:
            c = angles.choose(cands_all, self.angle)
            if c is not None:
                self.events["fallback_atoms"] += 1
        if c is not None:
            return c.x, c.width / 2, "groups"
        # No grasp splits the set into groups (a chain of diameters): reading
        # cells around every diameter keep overlapping consistent sets; any
        # grasp whose cells are all smaller than the set makes progress.
        label, sets = column_sets(tab)
        vals_of = [self.lib.diameters[t] for t in sets]
        cells = []
        biggest: dict[int, int] = {}  # per set of targets: its largest cell
        for k in range(len(mids)):
            g = int(label[k])
            if g not in biggest:
                biggest[g] = self._largest_cell(sets[g])
            big = biggest[g]
            if big < len(vals_of[g]):
                a, b = _atom_interval(bps, k) if len(bps) else (0.0, PI)
                cells.append(angles.Candidate(a, b, -big, k))
        c = angles.choose(cells, self.angle)
        if c is not None:
            self.events["cells"] += 1
            return c.x, c.width / 2, "groups"
        # Try cuts placed between the consistency intervals (a non-transitive
        # "confusable" relation, see cut_split).
        cuts = []
        cut_of: dict[int, int | None] = {}  # per set of targets: its cut split's largest child
        for k in range(len(mids)):
            g = int(label[k])
            if g not in cut_of:
                cut_of[g] = self._largest_cut_child(sets[g])
            big, vals = cut_of[g], vals_of[g]
            if big is None or big >= len(vals):
                continue
            a, b = _atom_interval(bps, k) if len(bps) else (0.0, PI)
            cuts.append(angles.Candidate(a, b, -big, k))
        c = angles.choose(cuts, self.angle)
        if c is not None:
            self.events["cuts"] += 1
            return c.x, c.width / 2, "cuts"
        # No grasp splits the set: look for one that moves it somewhere that can.
        first = self._lookahead(vs, path)
        if first is None:
            return None
        self.events["lookahead"] += 1
        return first

    # The cell and cut tests depend only on the set of targets (sorted
    # distinct vertex ids), and the images of overlapping sets recur: each
    # set is tested once per plan.
    def _cell_children(self, ids: np.ndarray):
        key = ids.tobytes()
        out = self._cell_memo.get(key)
        if out is None:
            out = self._cell_memo[key] = cell_children(self.lib.diameters[ids], self.g.eps, self.lib.scale)
        return out

    def _cut_split(self, ids: np.ndarray):
        key = ids.tobytes()
        if key not in self._cut_memo:
            self._cut_memo[key] = cut_split(self.lib.diameters[ids], self.g.eps)
        return self._cut_memo[key]

    # The grasp choice only compares sizes of the largest child: counted
    # without building the children (the same cells, the same cuts).
    def _largest_cell(self, ids: np.ndarray) -> int:
        key = ids.tobytes()
        out = self._largest_memo.get(key)
        if out is None:
            out = self._largest_memo[key] = largest_cell(self.lib.diameters[ids], self.g.eps, self.lib.scale,
                                                         tol=self._length_tol)
        return out

    def _largest_cut_child(self, ids: np.ndarray) -> int | None:
        key = ids.tobytes()
        if key not in self._cut_fit_memo:
            d = self.lib.diameters[ids]
            fit = cut_labels(d, self.g.eps)
            self._cut_fit_memo[key] = None if fit is None else largest_cut_child(d, self.g.eps, fit)
        return self._cut_fit_memo[key]

    def _state(self, S, successors: bool = True):
        """Breakpoints and successors of one look-ahead state (cached).

        Returns ``(bps, succ)``: ``succ`` lists ``(k, next set, splits)`` for
        the usable atoms (clear of every boundary), one per distinct effect:
        a splitting one first if any, else the first atom leading to each
        distinct set of targets (a later atom leading to the same set would
        find it seen). With ``successors=False`` (a state on the search's
        last level, whose successors are never expanded) ``succ`` is None
        unless an atom splits. States are bit masks when the library's
        :class:`MigrationIndex` is kept (:meth:`_state_indexed`), else frozensets.
        """
        idx = self._migration_index()
        if idx is not None:
            return self._state_indexed(idx, S, successors)
        st = self._state_atoms.get(S)
        if st is None or (st[1] is None and successors):
            bps, mids, tab = self._atoms(sorted(S))
            ok_all = self._splits_all(tab)[0]
            width = (np.append(bps[1:], bps[0] + PI) - bps) if len(bps) else np.array([PI])
            usable = np.flatnonzero(width > 2 * BOUNDARY_MARGIN)
            hit = usable[ok_all[usable]]
            # The table itself is not kept: a search only needs where each atom leads.
            if len(hit):
                k = int(hit[0])
                succ = [(k, frozenset(tab[:, k].tolist()), True)]
            elif not successors:
                succ = None
            elif len(usable):
                label, sets = column_sets(tab[:, usable])
                _, first = np.unique(label, return_index=True)
                succ = [(int(usable[j]), frozenset(sets[label[j]].tolist()), False) for j in np.sort(first)]
            else:
                succ = []
            st = (bps, succ)
            self._state_atoms[S] = st
        return st

    def _state_indexed(self, idx: MigrationIndex, S: int, successors: bool):
        # The same answers from the precomputed migrations: S's atoms are the
        # ranks of its vertices' starts, and on a usable atom (wider than
        # 2 BOUNDARY_MARGIN, so its middle is strictly inside) the table at
        # the middle is G's column at the atom's start rank.
        st = self._state_atoms.get(S)
        if st is not None and (st[1] is not None or not successors):
            return st
        # Thousands of small states per plan: direct ufunc and method calls
        # skip numpy's Python-level wrappers (flatnonzero, any).
        ids = np.array(idx.ids_of(S))
        ranks = np.logical_or.reduce(idx.starts[ids], axis=0).nonzero()[0]
        bps = idx.U[ranks]
        need = 4 * 8 * len(ids) * max(len(bps), 1)  # as _atoms predicts it
        if need > self.budget.memory_limit:
            self.budget.reserve(need, f"SUBOPTIMAL's table of grasp outcomes ({len(ids)} orientations x {len(bps)} atoms)")
        width = np.empty_like(bps)  # np.append(bps[1:], bps[0] + PI) - bps
        width[:-1] = bps[1:] - bps[:-1]
        width[-1] = (bps[0] + PI) - bps[-1]
        usable = (width > 2 * BOUNDARY_MARGIN).nonzero()[0]
        cols = ranks[usable]
        rows = ids[:, None]
        sub = idx.G[rows, cols]
        # _splits_all's test on the usable columns: a gap above the threshold.
        D = idx.D[rows, cols]
        D.sort(axis=0)
        hit = np.logical_or.reduce(D[1:] - D[:-1] > self.thr, axis=0).nonzero()[0]
        if len(hit):
            j = int(hit[0])
            succ = [(int(usable[j]), idx.column_masks(sub[:, j:j + 1])[0], True)]
        elif not successors:
            succ = None
        else:
            succ, met = [], set()
            for j, m in enumerate(idx.column_masks(sub)):
                if m not in met:
                    met.add(m)
                    succ.append((int(usable[j]), m, False))
        st = (bps, succ)
        self._state_atoms[S] = st
        return st

    def _lookahead(self, vs, path):
        if self._migration_index() is not None:
            start = mask_of(vs)
            seen = {mask_of(p) for p in path} | {start}
        else:
            start = frozenset(vs)
            seen = set(path) | {start}
        depth_of = {start: 0}
        queue = deque([(start, None, 0)])
        expanded = 0
        complete = True
        while queue:
            S, first, depth = queue.popleft()
            budget = self.lookahead - depth
            if budget > 0 and expanded >= self.lookahead_states:
                # Bounded search: the breadth of depth-3 searches grows like
                # (atoms per set)^3 and is repeated for every stuck set.
                complete = False
                break
            expanded += 1
            self.budget.tick(self.events["grasps"], None, "planning (suboptimal, grasps placed)")
            if budget <= 0 or self._dead.get(S, 0) >= budget:
                continue
            # On the last level only a splitting grasp matters: successors
            # queued there are never expanded, nor recorded as dead.
            bps, succ = self._state(S, successors=budget > 1)
            for k, nxt, splits in succ or ():
                f = first
                if f is None:  # the grasp itself: only the start's atoms are ever placed
                    a, b = _atom_interval(bps, k) if len(bps) else (0.0, PI)
                    cand = angles.Candidate(a, b, 0.0)
                    f = (cand.x, cand.width / 2, "groups")
                if splits:
                    return f
                if nxt in seen:
                    continue
                seen.add(nxt)
                depth_of[nxt] = depth + 1
                queue.append((nxt, f, depth + 1))
        # Nothing within reach splits: remember it for every state searched
        # (each was expanded with its remaining budget, or already known dead).
        if not complete:
            self.events["lookahead_cut"] = self.events.get("lookahead_cut", 0) + 1
            return None
        for S, depth in depth_of.items():
            budget = self.lookahead - depth
            if budget > self._dead.get(S, 0):
                self._dead[S] = budget
        return None


def _distance_to(bps, x) -> float:
    if len(bps) == 0:
        return PI / 2
    d = np.abs(np.remainder(np.asarray(bps) - x + PI / 2, PI) - PI / 2)
    return float(d.min())


def suboptimal(parts, eps: float, *, variant: str = "package", angle: str = "sensor",
               first_grasp: float = 0.0, lookahead: int = 3,
               lookahead_states: int = 200, time_limit: float | None = None,
               budget: Budget | None = None) -> SuboptimalResult:
    """Run planner SUBOPTIMAL of [1]_, 3.5.1; see the module docstring.

    Parameters
    ----------
    parts : list of Part or (name, polygon) pairs, or a PartLibrary
    eps : float
        Sensor error bound (> 0).
    variant : {"package", "paper"}
    angle : {"sensor", "rotation"}
        How the angle inside the chosen interval is picked (footnotes 12, 14).
    first_grasp : float
        The first grasp's angle (any: it meets the part at a random orientation).
    lookahead : int
        Package variant: how many non-splitting grasps to search through when
        no single grasp splits a set.
    lookahead_states : int
        Package variant: at most this many sets are expanded by one
        look-ahead search (a set it cannot split within that bound ends in a
        leaf naming its parts, as a set no search can split does).
    time_limit : float, optional
        Seconds; :class:`~shapediam.errors.TimeLimitError` when passed.
    budget : Budget, optional
        Shared deadline, progress and memory limit (:mod:`shapediam.budget`);
        the table of grasp outcomes of each set is predicted from its size
        and refused beyond the memory limit
        (:class:`~shapediam.errors.ResourceLimitError`).

    Returns
    -------
    SuboptimalResult
    """
    if variant not in VARIANTS:
        raise InvalidInputError(f"variant must be one of {VARIANTS}, got {variant!r}")
    if angle not in angles.MODES:
        raise InvalidInputError(f"angle must be one of {angles.MODES}, got {angle!r}")
    for name, val in (("lookahead", lookahead), ("lookahead_states", lookahead_states)):
        if isinstance(val, bool) or not isinstance(val, (int, np.integer)) or val < 0:
            raise InvalidInputError(f"{name} must be a non-negative integer, got {val!r}")
    factor = 1.0 if variant == "paper" else 2.0
    g = StableDiameterGraph(parts, eps, factor=factor)
    b = _Builder(g, variant, angle, int(lookahead), int(lookahead_states),
                 budget=as_budget(budget, time_limit, "suboptimal planner time limit"))
    lib = g.library
    q_prime = max(len(c) for c in g.components)
    if variant == "paper":
        branches = []
        for comp in g.components:
            members = sorted(comp)
            child = b.resolve({v: [v] for v in members})
            branches.extend(b._labels(members, child))
        branches.sort(key=lambda bc: bc[0])
        root = GraspNode(float(first_grasp), tuple(branches))
    else:
        # The first grasp meets every stable orientation; each reading cell
        # keeps the vertices consistent with it.
        vs = [v.id for v in g.vertices]
        root = b._cell_node(float(first_grasp), vs, lib.diameters[vs], {v: [v] for v in vs}, frozenset())
        q_prime = max(len(ch) for ch in cell_children(lib.diameters[vs], eps, lib.scale)[1])
    if len(lib.names) == 1:
        # Nothing to tell apart: the plan is a root leaf of length 0 (the plan's
        # length counts grasps needed, and the only part needs none).
        root = Leaf(lib.names)
    sig, confusable = sigma_equivalence_report(g, b.budget)
    extras = {
        "variant": variant,
        "angle": angle,
        "threshold": g.threshold,
        "q_prime": q_prime,
        "n_vertices": g.n,
        "sigma_equivalent": sig,
        "eps_confusable": confusable,
        "indistinguishable": [list(s) for s in sorted(set(b.stuck_sets))],
        "margins": {"rotation": None if b.rot_margin == math.inf else b.rot_margin,
                    "min_separation": None if b.min_separation == math.inf else b.min_separation},
        "events": dict(b.events),
    }
    p = Plan(float(eps), "suboptimal" if variant == "package" else "suboptimal-paper", lib.names, root, extras)
    return SuboptimalResult(p, g, b.lists, dict(b.events), q_prime)


def sigma_equivalence_report(g: StableDiameterGraph, budget: Budget | None = None) -> tuple[list[dict], list[dict]]:
    """Part pairs no single grasp tells apart from some pair of orientations.

    Returns ``(sigma_equivalent, eps_confusable)``, each a list with one entry
    per pair of parts: ``{"parts": [a, b], "witnesses": [[phi_a, phi_b], ...],
    "threshold": t}`` where every witness has an empty resolving set R(e) at
    threshold ``t`` (3.4 of [1]_). ``sigma_equivalent`` uses the tolerance
    policy's length tolerance (truly sigma-equivalent at those orientations);
    ``eps_confusable`` holds the remaining witnesses at the graph's threshold
    (diameters after every single grasp within it, so readings may not tell
    them apart), for pairs and orientations not already listed as equivalent.

    Both thresholds' resolving sets are merged in batches
    (:meth:`~shapediam.recognition.graph.PartLibrary.resolving_sets_of`), which tick
    ``budget`` and are refused up front beyond its memory limit
    (:class:`~shapediam.errors.ResourceLimitError`): a regular 1000-gon has
    every pair of its stable orientations in one clique.
    """
    lib = g.library
    exact_thr = length_tol(lib.scale)
    exact: dict[tuple[int, int], list] = {}
    loose: dict[tuple[int, int], list] = {}
    pairs = []
    for u, v in g.sigma_equivalent_pairs(budget):
        a, c = g.vertices[u], g.vertices[v]
        pairs.append((a, c) if a.part_index <= c.part_index else (c, a))
    strict = lib.resolving_sets_of([(a.id, c.id) for a, c in pairs], exact_thr, budget)
    for (a, c), r in zip(pairs, strict):
        target = exact if not r else loose
        target.setdefault((a.part_index, c.part_index), []).append([float(a.phi), float(c.phi)])

    def rows(d, thr):
        return [{"parts": [lib.names[k[0]], lib.names[k[1]]], "witnesses": sorted(w), "threshold": float(thr)}
                for k, w in sorted(d.items())]

    return rows(exact, exact_thr), rows(loose, g.join_threshold)


def plan(parts, eps: float, **options) -> Plan:
    """``plan(parts, eps, **options) -> Plan``: the planner registry's entry point.

    Options are those of :func:`suboptimal`.
    """
    from shapediam.recognition.planning.plateaus import routed  # partial plateaus: atom sets, greedy (issue 12)

    if (out := routed(parts, eps, "suboptimal", options)) is not None:
        return out
    return suboptimal(parts, eps, **options).plan


def run_online(result: SuboptimalResult, grasp_and_read) -> tuple[list[str], list[int]]:
    """The (on-line) Grasp Strategy SUBOPTIMAL of [1]_, 3.5.1, as printed.

    ``grasp_and_read(x)`` rotates the gripper by ``x``, squeezes and returns
    the reading. The first grasp hashes onto the vertices whose stable
    diameter is within eps of the reading; then, while the candidate set
    shrinks, the next angle is read off the list A_v of any candidate and the
    candidates kept are those whose listed diameter is within eps of the new
    reading. Returns the parts declared and the final candidate vertices.
    """
    g, lists = result.graph, result.lists
    eps = g.eps
    D = grasp_and_read(0.0)
    d = g.library.diameters
    C = [v.id for v in g.vertices if abs(d[v.id] - D) <= eps]
    i = 0
    while C:
        v = C[0]
        A, Dl = lists[v]
        if i >= len(A):
            break
        D = grasp_and_read(A[i])
        nxt = [w for w in C if i < len(lists[w][1]) and abs(lists[w][1][i] - D) <= eps]
        i += 1
        if len(nxt) == len(C):
            C = nxt
            break
        C = nxt
    parts = sorted({g.vertices[v].part for v in C}, key=g.library.names.index)
    return parts, C
