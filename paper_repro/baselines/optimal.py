"""Baseline: the optimal planner as it was before the issue-10 optimisation (commit c2f1852).

``shapediam/planning/optimal.py`` and the ``HypothesisSpace`` class of
``shapediam/planning/hypotheses.py`` at that commit (the parent of af2392e, the first
issue-10 speed-up of the planner), kept unchanged -- only the imports made absolute, and
the module-level helpers of ``hypotheses.py`` that are still identical today (``_ro``,
``normalize_parts``, ``reading_windows``, ``branch_labels``, ``GraspCandidate``)
imported from the package -- so that ``paper_repro/bench_optimal.py`` can time it beside
the package on the same instances and report ratios. Sets of hypotheses are sorted
tuples, each grasp effect is evaluated one at a time, and every candidate grasp of
every state reached is expanded. Not part of the package; nothing else imports it.

Original docstring of ``optimal.py``:
A truly optimal grasp plan: fewest grasps in the worst case, over all grasp sequences.

Rao & Goldberg (Section 3.3) ask for the grasp plan of shortest grasp length
``max_i X_i``. Their dynamic programme OPT_GRASP (3.5.2, see
:mod:`shapediam.planning.opt_grasp`) recurses on sub-cliques of the graph of
stable diameters, i.e. on sets of *original* stable orientations. But a grasp
moves every hypothesis (part, orientation) to a new stable orientation, so
the honest sub-problem after a grasp is the set of *moved* hypotheses
consistent with the reading -- not a sub-clique -- and a grasp that splits
nothing can still move hypotheses to where a later grasp splits better.

This planner searches over exactly those sub-problems
(:class:`~shapediam.planning.hypotheses.HypothesisSpace`):

* a state is a set of hypotheses; it is a leaf when one part remains (or
  only parts no grasp sequence can separate, which then share the leaf);
* from a state, every distinct grasp effect is tried (finitely many cells of
  the arrangement of step boundaries); each reading window is a child state;
* ``cost(S) = 1 + min_x max_child cost(child)`` by iterative deepening, with
  memoisation on hypothesis sets and three lower bounds: 1 for any unresolved
  state, the fewest grasps separating the hardest pair it contains, and the
  information bound ``ceil(log_b p)`` for ``p`` parts and at most ``b``
  branches per grasp; a grasp with a child containing the whole state is
  never useful (cost is monotone under inclusion).

The first grasp meets the part at an unknown orientation (docs/formats.md), so the
root's children are the reading windows of all stable orientations; the
returned plan's length counts that grasp. Every subtree is itself optimal for
its state. Readings follow the package's model (within ``eps``, nearest-diameter
branch), so diameters up to ``2 eps`` apart are treated as confusable.

"Optimal" is among plans with rotation slack: grasp cells narrower than
``2 * BOUNDARY_MARGIN`` are skipped and chosen angles stay ``BOUNDARY_MARGIN``
clear of every step boundary (a plan relying on an exact boundary rotation can
be shorter on paper, and fails under any rotation error; the verifier rejects
it). :mod:`shapediam.planning.exhaustive` applies the same restriction, so it
is an independent yardstick for the search, not for this choice.

References
----------
.. [1] A. S. Rao and K. Y. Goldberg, "Shape from Diameter: Recognizing
   Polygonal Parts with a Parallel-Jaw Gripper", 1993, Sections 3.3, 3.5.2.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from shapediam.budget import Budget, as_budget
from shapediam.errors import InvalidInputError, ShapediamError, TimeLimitError
from shapediam.recognition.plan import GraspNode, Leaf, Plan, sigma_equivalent_records
from shapediam.recognition.planning.hypotheses import (GraspCandidate, _ro, branch_labels, normalize_parts,
                                                       reading_windows)
from shapediam.recognition.squeeze import transfer_function
from shapediam.tolerance import BOUNDARY_MARGIN, length_tol

__all__ = ["plan", "OptimalSolver", "PlanningTimeout", "HypothesisSpace", "LEAF_RULES"]

PI = math.pi
UNREACHABLE = np.iinfo(np.int32).max // 2
_SPACE_LEAF_RULES = ("separable", "spec")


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
        if leaf_rule not in _SPACE_LEAF_RULES:
            raise InvalidInputError(f"leaf_rule must be one of {_SPACE_LEAF_RULES}, got {leaf_rule!r}")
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


# The leaf rules plan() takes, by the names plans report, with HypothesisSpace's name for each.
# "spec" is the deprecated old name of "sigma-equivalent" (still accepted; plans say "sigma-equivalent").
LEAF_RULES = {"separable": "separable", "sigma-equivalent": "spec"}
_DEPRECATED_LEAF_RULES = {"spec": "sigma-equivalent"}


class PlanningTimeout(TimeLimitError):
    """The search exceeded its ``time_limit`` (a :class:`~shapediam.errors.TimeLimitError`)."""


@dataclass
class _Choice:
    x: float
    width: float
    children: tuple
    valleys: list


class OptimalSolver:
    """Memoised iterative-deepening search over hypothesis sets.

    Parameters
    ----------
    space : HypothesisSpace
    max_grasps : int, optional
        Give up (``None`` costs) beyond this many grasps after a state.
    deadline : float, optional
        ``time.perf_counter()`` value after which :class:`PlanningTimeout` is raised.
    budget : Budget, optional
        Time limit and progress (:mod:`shapediam.budget`); its
        :class:`~shapediam.errors.TimeLimitError` passes through.
    require_split : bool
        Only consider grasps whose reading can split the state (an ablation:
        the printed DP never uses a grasp that splits nothing).
    """

    def __init__(self, space: HypothesisSpace, max_grasps: int | None = None, deadline: float | None = None,
                 require_split: bool = False, budget: Budget | None = None):
        self.space = space
        self.budget = budget
        self.require_split = bool(require_split)
        self.max_grasps = int(max_grasps) if max_grasps is not None else max(space.n, 2)
        self.deadline = deadline
        self.exact: dict[tuple, tuple[int, _Choice | None]] = {}
        self.lb: dict[tuple, int] = {}
        self._exp: dict[tuple, list[_Choice]] = {}
        self.expanded = 0
        self.tried = 0
        B = max(2, space.max_branches)
        self._logB = math.log(B)

    # -- bounds ------------------------------------------------------------
    def lower_bound(self, key: tuple) -> int:
        if key in self.exact:
            return self.exact[key][0]
        b = self.lb.get(key)
        if b is not None:
            return b
        sp = self.space
        if sp.is_resolved(key):
            self.exact[key] = (0, None)
            return 0
        hyps = np.asarray(key)
        b = max(1, sp.pair_bound(hyps))
        cross = sp.part[hyps][:, None] != sp.part[hyps][None, :]
        if np.array_equal(sp.must_separate[np.ix_(hyps, hyps)], cross):
            p = len(set(sp.part[hyps].tolist()))
            b = max(b, math.ceil(math.log(p) / self._logB - 1e-12))
        self.lb[key] = b
        return b

    # -- expansion -----------------------------------------------------------
    def expansions(self, key: tuple) -> list[_Choice]:
        """Every distinct, possibly useful grasp from state ``key``."""
        got = self._exp.get(key)
        if got is not None:
            return got
        sp = self.space
        self.expanded += 1
        skey = set(key)
        seen = set()
        out = []
        for c in sp.candidates(key):
            moved = np.unique(c.moved)
            windows, valleys = sp.outcomes(moved)
            children = tuple(windows)
            if any(skey.issubset(w) for w in children):
                continue  # no progress: the child is at least as hard as the state
            if self.require_split and len(children) == 1:
                continue
            sig = frozenset(children)
            if sig in seen:
                continue
            seen.add(sig)
            out.append(_Choice(c.x, c.width, children, valleys))
        self._exp[key] = out
        return out

    # -- search ------------------------------------------------------------
    def solve(self, key: tuple, budget: int) -> int | None:
        """The optimal cost of ``key`` if it is at most ``budget``, else None."""
        if key in self.exact:
            c = self.exact[key][0]
            return c if c <= budget else None
        k = self.lower_bound(key)
        if key in self.exact:
            return 0 if budget >= 0 else None
        budget = min(budget, self.max_grasps)
        while k <= budget:
            if self._try(key, k):
                return k
            k += 1
            self.lb[key] = k
        return None

    def _try(self, key: tuple, k: int) -> bool:
        if self.deadline is not None and time.perf_counter() > self.deadline:
            raise PlanningTimeout("optimal planner: time limit exceeded")
        if self.budget is not None:
            self.budget.tick(self.expanded, None, "planning (optimal search, states expanded)")
        opts = []
        for ch in self.expansions(key):
            lbs = [self.lower_bound(c) for c in ch.children]
            worst = max(lbs)
            if worst > k - 1:
                continue
            opts.append((worst, max(len(c) for c in ch.children), len(ch.children) and -ch.width, ch))
        opts.sort(key=lambda t: t[:3])
        for _, _, _, ch in opts:
            self.tried += 1
            ok = True
            for c in sorted(ch.children, key=len, reverse=True):
                if self.solve(c, k - 1) is None:
                    ok = False
                    break
            if ok:
                self.exact[key] = (k, ch)
                return True
        return False

    # -- output ------------------------------------------------------------
    def node(self, key: tuple, _memo=None):
        """The plan subtree of a solved state."""
        memo = {} if _memo is None else _memo
        if key in memo:
            return memo[key]
        sp = self.space
        cost, ch = self.exact[key]
        if ch is None:
            node = Leaf(sp.part_names(key), tuple((sp.names[sp.part[h]], float(sp.phi[h])) for h in key))
        else:
            labels = sp.labels(ch.children, ch.valleys)
            node = GraspNode(float(ch.x), tuple((float(lab), self.node(ch.children[w], memo)) for lab, w in labels))
        memo[key] = node
        return node


    def state_tree(self, key: tuple) -> dict:
        """The solved subtree as nested dicts carrying each node's hypothesis set.

        ``{"hypotheses": [ids], "grasp": x or None, "branches": [{"diameter", "node"}]}``;
        the ids index the :class:`HypothesisSpace` (its vertices of the graph of
        stable diameters).
        """
        sp = self.space
        cost, ch = self.exact[key]
        out = {"hypotheses": list(key), "cost": cost, "grasp": None, "branches": []}
        if ch is not None:
            out["grasp"] = float(ch.x)
            out["branches"] = [{"diameter": float(lab), "node": self.state_tree(ch.children[w])}
                               for lab, w in sp.labels(ch.children, ch.valleys)]
        return out


def _root(space: HypothesisSpace, solver: OptimalSolver):
    if space.is_resolved(np.arange(space.n)):
        # one part (or only inseparable ones): nothing to measure
        return Leaf(space.part_names(np.arange(space.n))), 0, []
    windows, valleys = space.outcomes(np.arange(space.n))
    costs = []
    for w in windows:
        c = solver.solve(w, solver.max_grasps)
        if c is None:
            raise ShapediamError(f"no plan of at most {solver.max_grasps + 1} grasps recognises these parts "
                                 f"(parts {', '.join(space.part_names(w))} stay confusable)")
        costs.append(c)
    memo = {}
    labels = space.labels(windows, valleys)
    root = GraspNode(0.0, tuple((float(lab), solver.node(windows[w], memo)) for lab, w in labels))
    return root, 1 + max(costs), windows


def plan(parts, eps, *, max_grasps: int | None = None, time_limit: float | None = None,
         space: HypothesisSpace | None = None, planner_name: str = "optimal",
         require_split: bool = False, leaf_rule: str = "separable", budget: Budget | None = None) -> Plan:
    """The shortest grasp plan (worst case, first grasp included) for ``parts``.

    Parameters
    ----------
    parts : sequence of Part (or polygons / vertex lists)
    eps : float
        Sensor error bound; readings are within ``eps`` of the true diameter.
    max_grasps : int, optional
        Largest number of grasps after the first to search (default: the
        number of stable orientations ``n``, the paper's bound of 3.3).
    time_limit : float, optional
        Seconds; :class:`PlanningTimeout` (a :class:`~shapediam.errors.TimeLimitError`)
        when exceeded.
    budget : Budget, optional
        Time limit, progress and memory limit shared with the caller
        (:mod:`shapediam.budget`); ``time_limit`` then shortens it. The table of
        grasp outcomes is predicted from the sizes first and refused with
        :class:`~shapediam.errors.ResourceLimitError` beyond the memory limit.
    require_split : bool
        Ablation: forbid grasps that split nothing (then the plan may be longer).
    leaf_rule : {"separable", "sigma-equivalent"}
        ``"separable"`` (default): a leaf names several parts only when no
        grasp sequence can tell its hypotheses apart. ``"sigma-equivalent"``
        (``"spec"``, its deprecated old name, is accepted too): stop as soon
        as the parts left are pairwise sigma-equivalent (some pair of their
        stable orientations no single grasp separates), the weakest leaf
        a plan file and the verifier accept -- and the leaf rule of the printed
        OPT_GRASP, so the two are compared on equal terms.

    Returns
    -------
    Plan
        ``extras`` holds ``sigma_equivalent`` (pairs of part names sharing a
        leaf because no grasp separates them) and search statistics.

    Notes
    -----
    Optimal over every strategy that may branch on the reading arbitrarily
    (not only on nearest diameters): each child is a maximal set of
    hypotheses one reading is consistent with, which any strategy must
    continue from. ``tests/test_optimal.py`` checks lengths against
    :mod:`shapediam.planning.exhaustive`.
    """
    if space is None:
        name = _DEPRECATED_LEAF_RULES.get(leaf_rule, leaf_rule) if isinstance(leaf_rule, str) else leaf_rule
        if name not in LEAF_RULES:
            raise InvalidInputError(f"leaf_rule must be one of {tuple(LEAF_RULES)}, got {leaf_rule!r}")
    b = as_budget(budget, time_limit, "optimal planner time limit")
    sp = space if space is not None else HypothesisSpace(parts, eps, leaf_rule=LEAF_RULES[name])
    sp.reserve(b)
    sp.budget = b  # the space's own long loops (separation depths) tick it too
    solver = OptimalSolver(sp, max_grasps=max_grasps, require_split=require_split, budget=b)
    try:
        root, length, _ = _root(sp, solver)
    except TimeLimitError as exc:
        if isinstance(exc, PlanningTimeout):
            raise
        raise PlanningTimeout(str(exc), exc.limit, exc.what) from None
    finally:
        sp.budget = None
    # Inseparable hypotheses: no grasp sequence puts their diameters more than 2 eps apart.
    ia, ib = np.nonzero(np.triu(sp.inseparable))
    sigma = sigma_equivalent_records(((sp.names[sp.part[i]], sp.phi[i], sp.names[sp.part[j]], sp.phi[j])
                                      for i, j in zip(ia, ib)), sp.names, 2 * sp.eps)
    rule = next(k for k, v in LEAF_RULES.items() if v == sp.leaf_rule)  # the public name, not "spec"
    extras = {"sigma_equivalent": sigma, "leaf_rule": rule,
              "states_expanded": solver.expanded, "grasps_tried": solver.tried}
    out = Plan(sp.eps, planner_name, sp.names, root, extras)
    assert out.length == length
    return out


def optimal_length(parts, eps, **options) -> int:
    """Length of the optimal plan (grasps in the worst case, first included)."""
    return plan(parts, eps, **options).length


def plan_with_states(parts, eps, **options) -> tuple[Plan, dict, HypothesisSpace]:
    """The optimal plan, and the same tree with each node's hypothesis set.

    The root of the returned dict is the first grasp (all stable orientations
    possible after it); see :meth:`OptimalSolver.state_tree`.
    """
    sp = HypothesisSpace(parts, eps)
    p = plan(parts, eps, space=sp, **options)
    solver = OptimalSolver(sp, max_grasps=options.get("max_grasps"),
                           budget=as_budget(options.get("budget"), options.get("time_limit")))
    windows, valleys = sp.outcomes(np.arange(sp.n))
    for w in windows:
        solver.solve(w, solver.max_grasps)
    tree = {"hypotheses": list(range(sp.n)), "grasp": 0.0, "cost": p.length,
            "branches": [{"diameter": float(lab), "node": solver.state_tree(windows[w])}
                         for lab, w in sp.labels(windows, valleys)]}
    return p, tree, sp
