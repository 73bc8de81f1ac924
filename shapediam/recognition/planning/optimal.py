"""A truly optimal grasp plan: fewest grasps in the worst case, over all grasp sequences.

Rao & Goldberg (Section 3.3) ask for the grasp plan of shortest grasp length
``max_i X_i``. Their dynamic programme OPT_GRASP (3.5.2, see
:mod:`shapediam.recognition.planning.opt_grasp`) recurses on sub-cliques of the graph of
stable diameters, i.e. on sets of *original* stable orientations. But a grasp
moves every hypothesis (part, orientation) to a new stable orientation, so
the honest sub-problem after a grasp is the set of *moved* hypotheses
consistent with the reading -- not a sub-clique -- and a grasp that splits
nothing can still move hypotheses to where a later grasp splits better.

This planner searches over exactly those sub-problems
(:class:`~shapediam.recognition.planning.hypotheses.HypothesisSpace`):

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

States are bitmasks of hypotheses (one Python integer each: hashing,
inclusion and sizes are single operations). A state's grasps are evaluated
together: :meth:`HypothesisSpace.candidate_effects` gives every distinct
effect as one ``(R, k)`` array, :meth:`HypothesisSpace.outcome_masks` the
reading windows of all R moved sets at once, and the lower bounds of new
children are integer ANDs of the state with bitmask rows of the pairs of
each separation depth (:meth:`OptimalSolver._bounds`). Most states are first
tried with one grasp left and most of those fail; a table of one bit per pair
and grasp cell (:func:`.blocks.one_grasp_table`) shows that failure -- every
cell leaves a pair that must be told apart in one reading window -- without
expanding the state (:meth:`OptimalSolver._unresolvable_in_one`). The search
visits the same states in the same order as a set-at-a-time implementation,
so its plans (and its statistics) are the same.

The first grasp meets the part at an unknown orientation (docs/formats.md), so the
root's children are the reading windows of all stable orientations; the
returned plan's length counts that grasp. Every subtree is itself optimal for
its state. Readings follow the package's model (within ``eps``, nearest-diameter
branch), so diameters up to ``2 eps`` apart are treated as confusable.

"Optimal" is among plans with rotation slack: grasp cells narrower than
``2 * BOUNDARY_MARGIN`` are skipped and chosen angles stay ``BOUNDARY_MARGIN``
clear of every step boundary (a plan relying on an exact boundary rotation can
be shorter on paper, and fails under any rotation error; the verifier rejects
it). :mod:`shapediam.recognition.planning.exhaustive` applies the same restriction, so it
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

import numpy as np

from shapediam.budget import Budget, as_budget
from shapediam.errors import InvalidInputError, ShapediamError, TimeLimitError
from shapediam.recognition.plan import GraspNode, Leaf, Plan, sigma_equivalent_records
from shapediam.recognition.planning.blocks import one_grasp_table, unresolvable_in_one
from shapediam.recognition.planning.hypotheses import HypothesisSpace

__all__ = ["plan", "OptimalSolver", "PlanningTimeout", "optimal_length", "plan_with_states", "LEAF_RULES"]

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
    children: tuple  # bitmasks of the reading windows, in increasing diameter order
    largest: int  # hypotheses in the largest child

    def valleys(self, space: HypothesisSpace) -> list:
        """The valleys between the windows (a function of the moved set, their union)."""
        union = 0
        for c in self.children:
            union |= c
        return space.outcome_masks(space.members(union)[None, :])[0][1]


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
        # States are bitmasks of hypotheses (bit h for hypothesis h): hashing, inclusion
        # and sizes are single integer operations, and each distinct set is stored once.
        self.exact: dict[int, tuple[int, _Choice | None]] = {}
        self._exp: dict[int, list[_Choice]] = {}
        self._intern: dict[int, int] = {}
        self.expanded = 0
        self.tried = 0
        B = max(2, space.max_branches)
        self._logB = math.log(B)
        # Pairs that must be told apart, by separation depth (the pair bound), and the
        # cross pairs that need not be (then the information bound does not apply).
        # Each as one bitmask row per hypothesis: a state holds such a pair iff some member's row meets it.
        W = np.where(space.must_separate, space.separation_depth, 0)
        self._levels = [(int(t), _bit_rows(W >= t)) for t in np.unique(W[W > 0])[::-1]]  # deepest first
        cross = space.part[:, None] != space.part[None, :]
        self._loose = _bit_rows(cross & ~space.must_separate)
        self._part = space.part.tolist()
        self.bound: dict[int, int] = {}  # best known lower bound, or the cost once solved
        self._one = None  # (table,) of blocks.one_grasp_table once built
        self._none_in_one: set[int] = set()  # states no single grasp resolves, shown without expanding them

    # -- bounds ------------------------------------------------------------
    def lower_bound(self, key: int) -> int:
        b = self.bound.get(key)
        if b is None:
            self._bounds([key])
            b = self.bound[key]
        return b

    def _bounds(self, keys: list[int]) -> None:
        """Lower bounds of new states (sets resolved states' cost 0).

        A state holds a pair of separation depth at least ``t`` that must be
        told apart iff one of its members' rows of ``A_t`` (as a bitmask)
        meets the state: one integer AND per member and depth. (Small integer
        operations, where a matrix product per batch of states would wait for
        a multithreaded BLAS on a shared machine.)
        """
        part = self._part
        for key in keys:
            hs = _bits(key)
            pair = next((t for t, rows in self._levels if any(rows[h] & key for h in hs)), 0)
            if pair == 0:  # resolved: one part, or nothing left that must be told apart
                self.exact[key] = (0, None)
                self.bound[key] = 0
                continue
            b = max(1, pair)
            if not any(self._loose[h] & key for h in hs):  # no cross pair that need not be told apart
                b = max(b, math.ceil(math.log(len({part[h] for h in hs})) / self._logB - 1e-12))
            self.bound[key] = b

    # -- expansion -----------------------------------------------------------
    def expansions(self, key: int) -> list[_Choice]:
        """Every distinct, possibly useful grasp from state ``key`` (a bitmask of hypotheses)."""
        got = self._exp.get(key)
        if got is not None:
            return got
        sp = self.space
        self.expanded += key not in self._none_in_one  # counted once, however the state was first looked at
        xs, widths, moved = sp.candidate_effects(sp.members(key))
        seen = set()
        out = []
        intern = self._intern.setdefault
        for x, w, windows in zip(xs.tolist(), widths.tolist(), sp.outcome_masks(moved, valleys=False)):
            if key in {c & key for c in windows}:
                continue  # no progress: a child holds the whole state, so is at least as hard
            children = tuple(map(intern, windows, windows))
            if self.require_split and len(children) == 1:
                continue
            sig = frozenset(children)
            if sig in seen:
                continue
            seen.add(sig)
            out.append(_Choice(x, w, children, max(map(int.bit_count, children))))
        new = list(dict.fromkeys(c for ch in out for c in ch.children if c not in self.bound))
        if new:
            self._bounds(new)
        self._exp[key] = out
        return out

    # -- search ------------------------------------------------------------
    def solve(self, key: int, budget: int) -> int | None:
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
            self.bound[key] = k
        return None

    def _try(self, key: int, k: int) -> bool:
        if self.deadline is not None and time.perf_counter() > self.deadline:
            raise PlanningTimeout("optimal planner: time limit exceeded")
        if self.budget is not None:
            self.budget.tick(self.expanded, None, "planning (optimal search, states expanded)")
        if k == 1 and key not in self._exp and self._unresolvable_in_one(key):
            return False  # what the expansion would find (no grasp has only leaves), without building it
        opts = []
        bound = self.bound
        get = bound.__getitem__
        for ch in self.expansions(key):  # every child's bound is known once expanded
            worst = max(map(get, ch.children))
            if worst > k - 1:
                continue
            opts.append((worst, ch.largest, len(ch.children) and -ch.width, ch))
        opts.sort(key=lambda t: t[:3])
        for _, _, _, ch in opts:
            self.tried += 1
            ok = True
            for c in sorted(ch.children, key=int.bit_count, reverse=True):
                if self.solve(c, k - 1) is None:
                    ok = False
                    break
            if ok:
                self.exact[key] = (k, ch)
                self.bound[key] = k
                return True
        return False

    def _unresolvable_in_one(self, key: int) -> bool:
        """No single grasp resolves state ``key`` (:func:`.blocks.unresolvable_in_one`).

        Most states the search meets are first tried with one grasp left, and most fail: there
        the outcome of every candidate grasp (its windows, its children's bounds) is not needed,
        only that each cell leaves some pair that must be told apart in one window.
        """
        if self._one is None:
            self._one = (one_grasp_table(self.space),)
        table = self._one[0]
        if table is None or not unresolvable_in_one(self.space, table, self.space.members(key)):
            return False
        self.expanded += 1
        self._none_in_one.add(key)
        return True

    @property
    def states(self) -> int:
        """Hypothesis sets the search keeps (memoised costs, bounds or expansions)."""
        return len(self._intern)

    # -- output ------------------------------------------------------------
    def node(self, key: int, _memo=None):
        """The plan subtree of a solved state."""
        memo = {} if _memo is None else _memo
        if key in memo:
            return memo[key]
        sp = self.space
        cost, ch = self.exact[key]
        hyps = sp.members(key)
        if ch is None:
            node = Leaf(sp.part_names(hyps), tuple((sp.names[sp.part[h]], float(sp.phi[h])) for h in hyps))
        else:
            labels = sp.labels([sp.members(c) for c in ch.children], ch.valleys(sp))
            node = GraspNode(float(ch.x), tuple((float(lab), self.node(ch.children[w], memo)) for lab, w in labels))
        memo[key] = node
        return node

    def state_tree(self, key: int) -> dict:
        """The solved subtree as nested dicts carrying each node's hypothesis set.

        ``{"hypotheses": [ids], "grasp": x or None, "branches": [{"diameter", "node"}]}``;
        the ids index the :class:`HypothesisSpace` (its vertices of the graph of
        stable diameters).
        """
        sp = self.space
        cost, ch = self.exact[key]
        out = {"hypotheses": sp.members(key).tolist(), "cost": cost, "grasp": None, "branches": []}
        if ch is not None:
            out["grasp"] = float(ch.x)
            out["branches"] = [{"diameter": float(lab), "node": self.state_tree(ch.children[w])}
                               for lab, w in sp.labels([sp.members(c) for c in ch.children], ch.valleys(sp))]
        return out


def _bit_rows(M) -> list[int]:
    """The rows of an ``(n, n)`` bool matrix as bitmasks (bit j of row i: ``M[i, j]``)."""
    packed = np.packbits(np.asarray(M, bool), axis=1, bitorder="little")
    nb, buf = packed.shape[1], packed.tobytes()
    return [int.from_bytes(buf[i * nb:(i + 1) * nb], "little") for i in range(len(packed))]


def _bits(key: int) -> list[int]:
    """The set bits of ``key``, lowest first."""
    out = []
    while key:
        low = key & -key
        out.append(low.bit_length() - 1)
        key ^= low
    return out


def _root(space: HypothesisSpace, solver: OptimalSolver):
    if space.is_resolved(np.arange(space.n)):
        # one part (or only inseparable ones): nothing to measure
        return Leaf(space.part_names(np.arange(space.n))), 0, []
    windows, valleys = space.outcomes(np.arange(space.n))
    windows = [space.mask(w) for w in windows]
    costs = []
    for w in windows:
        c = solver.solve(w, solver.max_grasps)
        if c is None:
            raise ShapediamError(f"no plan of at most {solver.max_grasps + 1} grasps recognises these parts "
                                 f"(parts {', '.join(space.part_names(space.members(w)))} stay confusable)")
        costs.append(c)
    memo = {}
    labels = space.labels([space.members(w) for w in windows], valleys)
    root = GraspNode(0.0, tuple((float(lab), solver.node(windows[w], memo)) for lab, w in labels))
    return root, 1 + max(costs), windows


def plan(parts, eps, *, max_grasps: int | None = None, time_limit: float | None = None,
         space: HypothesisSpace | None = None, planner_name: str = "optimal",
         require_split: bool = False, leaf_rule: str = "separable", budget: Budget | None = None,
         _solver: list | None = None) -> Plan:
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
    continue from. ``tests/recognition/test_optimal.py`` checks lengths against
    :mod:`shapediam.recognition.planning.exhaustive`.
    """
    from shapediam.recognition.planning.plateaus import routed  # partial plateaus: atom sets (issue 12)

    if space is None and (out := routed(parts, eps, "optimal", dict(
            max_grasps=max_grasps, time_limit=time_limit, budget=budget, require_split=require_split or None,
            leaf_rule=None if leaf_rule == "separable" else leaf_rule))) is not None:
        return out
    if space is None:
        name = _DEPRECATED_LEAF_RULES.get(leaf_rule, leaf_rule) if isinstance(leaf_rule, str) else leaf_rule
        if name not in LEAF_RULES:
            raise InvalidInputError(f"leaf_rule must be one of {tuple(LEAF_RULES)}, got {leaf_rule!r}")
    b = as_budget(budget, time_limit, "optimal planner time limit")
    sp = space if space is not None else HypothesisSpace(parts, eps, leaf_rule=LEAF_RULES[name])
    sp.reserve(b)
    sp.budget = b  # the space's own long loops (separation depths) tick it too
    try:
        solver = OptimalSolver(sp, max_grasps=max_grasps, require_split=require_split, budget=b)
        root, length, _ = _root(sp, solver)
    except TimeLimitError as exc:
        if isinstance(exc, PlanningTimeout):
            raise
        raise PlanningTimeout(str(exc), exc.limit, exc.what) from None
    finally:
        sp.budget = None
    # Inseparable hypotheses: no grasp sequence puts their diameters more than 2 eps apart.
    ia, ib = np.nonzero(np.triu(sp.inseparable))
    hname, hphi = [sp.names[k] for k in sp.part.tolist()], sp.phi.tolist()  # plain lists: one pass per pair
    sigma = sigma_equivalent_records(((hname[i], hphi[i], hname[j], hphi[j]) for i, j in zip(ia.tolist(), ib.tolist())),
                                     sp.names, 2 * sp.eps)
    rule = next(k for k, v in LEAF_RULES.items() if v == sp.leaf_rule)  # the public name, not "spec"
    extras = {"sigma_equivalent": sigma, "leaf_rule": rule,
              "states_expanded": solver.expanded, "grasps_tried": solver.tried}
    out = Plan(sp.eps, planner_name, sp.names, root, extras)
    assert out.length == length
    if _solver is not None:
        _solver.append(solver)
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
    masks = [sp.mask(w) for w in windows]
    for w in masks:
        solver.solve(w, solver.max_grasps)
    tree = {"hypotheses": list(range(sp.n)), "grasp": 0.0, "cost": p.length,
            "branches": [{"diameter": float(lab), "node": solver.state_tree(masks[w])}
                         for lab, w in sp.labels(windows, valleys)]}
    return p, tree, sp
