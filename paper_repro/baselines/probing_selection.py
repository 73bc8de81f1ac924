"""Baseline: ``shapediam/probing/selection.py`` as it was before the issue-10 optimisation (commit 4e6bd7c).

The pre-optimisation code, kept unchanged (only its imports made absolute) so that
``paper_repro/bench_probing.py`` can time it side by side with the package and report
ratios. Not part of the package; nothing else imports it. Only the code up to
``greedy_deepest_cut`` is kept (the MILP, LP bound and subset searches after it are not timed here).

Original docstring:

Choosing few probes: hitting sets in the dual (Section 7 and Theorem 2 of [1]_).

A subset ``P'`` of the candidate probes has ``Gamma(S') <= G`` exactly when
``S'^D`` contains the ball of radius ``1 / G`` about the origin (Section 6),
i.e. when for every unit direction ``w`` some chosen probe has
``|a_k . w| >= rho = 2 eps / G``. Each direction ``w`` is a *range* (the
probes cutting deep enough along ``w``) and a feasible subset is a hitting
set of all ranges. The ranges form a continuum; every method here works with
the exact verifier: when ``Gamma(S') > G`` the farthest point ``u*`` of
``S'`` gives the violated range ``w = u* / |u*|`` (all chosen probes have
``|a_k . w| <= 2 eps / |u*| < rho``), and an unbounded ``S'`` gives its free
direction. Every returned set is re-checked with the exact ``Gamma``.

Methods
-------
* :func:`bronnimann_goodrich` -- iterative reweighting with epsilon-nets [2]_:
  draw a weighted sample of the guessed size ``c`` (the net is a random
  sample, not Matousek's deterministic construction), verify it exactly, and
  double the weights of the violated range -- on every failure, where [2]_
  doubles only light ranges and treats a heavy one as a failed net; grow
  ``c`` after ``4 c ln(n / c) + 4`` failed rounds; finally drop redundant
  probes.
  Ranges are on probes (both half-spaces of a probe together) unless
  ``paired=False``, which treats the 2k half-spaces as unrelated elements
  as in the original algorithm (Section 7's remark).
  Because the nets are random samples of size ``c`` rather than epsilon-nets
  of size ``O(c log c)`` built from the range space's VC dimension, [2]_'s
  ``O(1)``-approximation guarantee (which Theorem 2 of [1]_ relies on) is
  NOT inherited: the counts are measured against the exact MILP instead
  (``paper_repro/results/bench_probing.md``).
* :func:`exact_milp_unpaired` -- the exact optimum with the half-spaces as
  unrelated elements, the yardstick of Section 7's pairing remark.
* :func:`greedy_deepest_cut` -- baseline: repeatedly add the probe cutting
  deepest along the current worst direction.
* :func:`exact_milp` -- minimum hitting set by a MILP (cvxpy + HiGHS) over a
  growing finite set of ranges (constraint generation); when its optimum is
  feasible for the exact verifier it is the true optimum, since dropping
  ranges only relaxes the problem.
* :func:`lp_lower_bound` -- the LP relaxation over any finite set of ranges,
  a lower bound on the optimum count.

Groups (``ProbeSet.groups``) make probes all-or-none: a scanning beam's entry
and exit probes (Fig. 3); counts are then numbers of groups.

.. [1] J. Canny and E. Paulos, "Optimal Probing Strategies", IJRR 20(8), 2001.
.. [2] H. Bronnimann and M. Goodrich, "Almost optimal set covers in finite
   VC-dimension", SoCG 1994.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace

import numpy as np

from shapediam.checks import rng as _checked_rng

from shapediam.budget import as_budget
from shapediam.errors import InvalidInputError, SolverError
from shapediam.tolerance import REL_TOL
from shapediam.probing._common import SOLVER_TOL, quiet_stdout, readonly, symmetric_halfspaces
from paper_repro.baselines.probing_displacement import ProbeSet, farthest_point, require_eps

__all__ = [
    "CoverProblem",
    "Selection",
    "bronnimann_goodrich",
    "greedy_deepest_cut",
    "sphere_directions",
]

# "Gamma(S') <= target" and range membership are decided with the policy's
# REL_TOL only (spec: the returned quality is at most the requested one). A
# looser membership slack would let a set that misses the target by less than
# the slack keep "hitting" the very range that certifies its failure, and
# constraint generation would never cut it off.
FEAS_TOL = REL_TOL


def within_target(gamma: float, target: float) -> bool:
    """``gamma <= target`` up to the tolerance policy's relative REL_TOL."""
    from shapediam.checks import real

    gamma = real("gamma", gamma, allow_inf=True)
    target = real("target", target, allow_inf=True)
    return bool(math.isfinite(gamma) and gamma <= target * (1 + REL_TOL))


def sphere_directions(m: int) -> np.ndarray:
    """``m`` unit vectors on the upper half sphere (Fibonacci lattice), ``(m, 3)`` float.

    Half a sphere suffices: the ranges of ``w`` and ``-w`` coincide.
    """
    from shapediam.checks import integer

    m = integer("m", m, low=1, high=10**7)
    i = np.arange(m) + 0.5
    z = i / m
    phi = i * math.pi * (3 - math.sqrt(5))
    s = np.sqrt(1 - z * z)
    return np.column_stack([s * np.cos(phi), s * np.sin(phi), z])


class CoverProblem:
    """The hitting-set view of "``Gamma(S') <= target``" for a candidate probe set.

    Parameters
    ----------
    probes : ProbeSet
        The candidates (with their ``groups``).
    eps : float
    target : float
        Required ``Gamma``; must be at least ``Gamma`` of the whole set.
    """

    def __init__(self, probes: ProbeSet, eps: float, target: float):
        self.probes = probes
        self.eps = require_eps(eps)
        self.bound = 2 * self.eps
        self.rows = probes.rows
        labels, inv = np.unique(probes.groups, return_inverse=True)
        self.labels = labels
        self.group_of = inv
        self.n_groups = len(labels)
        self.singletons = self.n_groups == len(probes)
        order = np.argsort(inv, kind="stable")
        self._order = order
        self._starts = np.flatnonzero(np.r_[True, np.diff(inv[order]) != 0])
        self.members = np.split(order, self._starts[1:])
        self.full = farthest_point(self.rows, self.bound)
        if not (target > 0):
            raise InvalidInputError(f"target quality must be positive, got {target!r}")
        if not self.full.bounded:
            raise InvalidInputError("the candidate probes leave S unbounded: no subset can reach a finite quality")
        if not within_target(self.full.gamma, target):
            raise InvalidInputError(f"no subset reaches quality {target:.6g}: all candidates together give "
                                    f"{self.full.gamma:.6g}")
        self.target = float(target)
        self.rho = self.bound / self.target
        self.verifications = 0

    def probe_index(self, groups) -> np.ndarray:
        g = np.asarray(groups, int).reshape(-1)
        if self.singletons:
            return np.sort(self._order[g]) if len(g) else g
        return np.sort(np.concatenate([self.members[i] for i in g])) if len(g) else g

    def gamma(self, groups):
        """Exact ``Gamma`` (and the Farthest record) of the chosen groups."""
        self.verifications += 1
        return farthest_point(self.rows[self.probe_index(groups)], self.bound)

    def verify(self, groups, all_vertices: bool = False):
        """``(ok, Farthest, violated directions)`` for the chosen groups."""
        f = self.gamma(groups)
        if not f.bounded:
            return False, f, [f.free_direction]
        if within_target(f.gamma, self.target):
            return True, f, []
        dirs = [f.point / np.linalg.norm(f.point)]
        if all_vertices:
            from scipy.spatial import HalfspaceIntersection, QhullError

            idx = self.probe_index(groups)
            a = self.rows[idx]
            try:
                v = HalfspaceIntersection(symmetric_halfspaces(a, self.bound), np.zeros(3)).intersections
                nv = np.linalg.norm(v, axis=1)
                far = v[nv > self.target * (1 + FEAS_TOL)]
                dirs += list(far / np.linalg.norm(far, axis=1, keepdims=True))
            except QhullError:
                pass
        return False, f, dirs

    def scores(self, w) -> np.ndarray:
        """Per group, ``max_k |a_k . w|`` over its probes, ``(G,)`` float."""
        return self.group_max(np.abs(self.rows @ np.asarray(w, float)))

    def group_max(self, s) -> np.ndarray:
        """Per-group maximum of a per-probe score ``(k,)``."""
        if self.singletons:
            out = np.empty(self.n_groups)
            out[self.group_of] = s
            return out
        return np.maximum.reduceat(s[self._order], self._starts)

    def in_range(self, w) -> np.ndarray:
        """Groups hitting the range of direction ``w`` (boolean ``(G,)``)."""
        return self.scores(w) >= self.rho * (1 - REL_TOL)

    def cover_matrix(self, directions):
        """Sparse incidence ``(m, G)`` of ranges (rows) and groups."""
        from scipy import sparse

        d = np.asarray(directions, float).reshape(-1, 3)
        rows, cols = [], []
        for i, w in enumerate(d):
            c = np.flatnonzero(self.in_range(w))
            rows.append(np.full(len(c), i)), cols.append(c)
        r = np.concatenate(rows) if rows else np.zeros(0, int)
        c = np.concatenate(cols) if cols else np.zeros(0, int)
        return sparse.csr_matrix((np.ones(len(r)), (r, c)), shape=(len(d), self.n_groups))

    def rank_lower_bound(self) -> int:
        """Fewest groups that can span displacement space (3 for single probes)."""
        if self.singletons:
            return 3
        sizes = sorted((np.linalg.matrix_rank(self.rows[m]) for m in self.members), reverse=True)
        tot, c = 0, 0
        for s in sizes:
            tot += s
            c += 1
            if tot >= 3:
                return c
        return c

    def prune(self, groups, weights=None) -> list[int]:
        """Drop chosen groups one at a time (lightest first) while the set stays feasible."""
        g = list(groups)
        order = sorted(g, key=lambda x: (weights[x] if weights is not None else 0.0, x))
        for x in order:
            trial = [y for y in g if y != x]
            if trial and self.verify(trial)[0]:
                g = trial
        return sorted(g)


@dataclass(frozen=True)
class Selection:
    """A chosen subset, re-checked with the exact ``Gamma``.

    Attributes
    ----------
    indices : (k',) int
        Chosen probes (indices into the candidate ProbeSet).
    groups : (c,) int
        Chosen group labels; ``count`` is their number.
    gamma : float
        Exact ``Gamma(S')`` of the chosen probes.
    target : float
    method : str
    feasible : bool
        ``gamma <= target * (1 + REL_TOL)`` (:func:`within_target`, the
        tolerance policy's relative tolerance and nothing looser).
    raw_count : int
        Groups chosen before pruning redundant ones.
    optimal : bool
        Proven minimum (MILP whose optimum passed the exact check); never
        True unless ``feasible``.
    info : dict
        Method-specific counters (iterations, rounds, ranges, ...).
    """

    indices: np.ndarray
    groups: np.ndarray
    gamma: float
    target: float
    method: str
    feasible: bool
    raw_count: int
    optimal: bool = False
    info: dict = field(default_factory=dict)

    @property
    def count(self) -> int:
        return len(self.groups)


def _finish(problem: CoverProblem, groups, method, raw_count, optimal=False, **info) -> Selection:
    g = np.array(sorted(set(int(x) for x in groups)), int)
    f = problem.gamma(g)
    ok = f.bounded and within_target(f.gamma, problem.target)
    return Selection(_ro_int(problem.probe_index(g)), _ro_int(problem.labels[g]), float(f.gamma), problem.target, method, bool(ok),
                     int(raw_count), bool(optimal and ok), dict(info))


def _ro_int(a) -> np.ndarray:
    a = np.array(a, dtype=int)
    a.setflags(write=False)
    return a


def _weighted_sample(rng, logw: np.ndarray, size: int) -> np.ndarray:
    """Weighted sample without replacement (Efraimidis-Spirakis keys), O(G)."""
    size = min(size, len(logw))
    u = rng.random(len(logw))
    keys = np.log(u) * np.exp(-(logw - logw.max()))
    return np.argpartition(-keys, size - 1)[:size]


def bronnimann_goodrich(problem: CoverProblem, seed=0, growth: float = 1.25, paired: bool = True,
                        prune: bool = True, max_total: int | None = None, budget=None) -> Selection:
    """Bronnimann-Goodrich iterative reweighting for the probe hitting set.

    Parameters
    ----------
    problem : CoverProblem
    seed : int or Generator
    growth : float
        Factor by which the guess ``c`` grows after ``4 c ln(G / c) + 4``
        unsuccessful rounds (BG double it; a smaller factor overshoots less).
    paired : bool
        Ranges over probes (True) or over the 2k half-spaces as unrelated
        elements (False, the algorithm as used unmodified in [2]_; the count
        reported in ``info["halfspaces"]`` is then the number of half-spaces).
    prune : bool
        Drop redundant groups of the hitting set found.
    budget : shapediam.budget.Budget, optional
        Deadline and progress (:class:`~shapediam.errors.TimeLimitError` when passed).
    """
    bud = as_budget(budget)
    if not paired:
        return _bg_unpaired(problem, seed, growth, prune, bud)
    rng = _checked_rng("seed", seed)
    G = problem.n_groups
    c = min(problem.rank_lower_bound(), G)
    total = 0
    max_total = max_total or 200 * G + 1000
    while True:
        logw = np.zeros(G)
        rounds = int(math.ceil(4 * c * math.log(max(G / c, 2.0)))) + 4
        for _ in range(rounds):
            total += 1
            bud.tick(total, None, "selecting probes (Bronnimann-Goodrich rounds)")
            net = _weighted_sample(rng, logw, c)
            ok, f, dirs = problem.verify(net)
            if ok:
                raw = len(net)
                chosen = problem.prune(net, logw) if prune else sorted(net)
                return _finish(problem, chosen, "bronnimann-goodrich", raw, rounds=total, final_c=c)
            logw[problem.in_range(dirs[0])] += math.log(2.0)
            if total >= max_total:
                raise SolverError("Bronnimann-Goodrich did not converge")
        if c >= G:
            # Every group together is feasible by construction; reaching here is a verifier fault.
            return _finish(problem, range(G), "bronnimann-goodrich", G, rounds=total, final_c=c)
        c = min(G, max(c + 1, int(math.ceil(c * growth))))


def _bg_unpaired(problem: CoverProblem, seed, growth, prune, bud) -> Selection:
    """BG on the 2k half-space points ``+-a_k`` with one-sided ranges ``s a_k . w >= rho``."""
    from scipy.spatial import ConvexHull, QhullError

    if not problem.singletons:
        raise InvalidInputError("the unpaired variant works on single probes, not groups")
    rng = _checked_rng("seed", seed)
    a = problem.rows
    k = len(a)
    pts = np.vstack([a, -a])  # element j < k: +a_j, else -a_{j-k}
    rho = problem.rho

    def verify(sel):
        d = pts[sel] / problem.bound
        _, sv, vt = np.linalg.svd(np.vstack([d, np.zeros((3, 3))]), full_matrices=False)
        if len(d) < 3 or sv[min(2, len(sv) - 1)] <= REL_TOL * sv[0]:
            return False, vt[-1]
        if len(d) == 3:
            # Three independent half-spaces leave the cone d_j . w < 0 free.
            return False, np.linalg.solve(d, -np.ones(3))
        try:
            h = ConvexHull(d)
        except QhullError:
            return False, vt[-1]
        off = -h.equations[:, 3]
        j = int(np.argmin(off))
        # off <= 0: the origin is outside conv(d), the facet normal is a free direction.
        if off[j] > 0 and within_target(1 / off[j], problem.target):
            return True, None
        return False, h.equations[j, :3]

    c = 4
    total = 0
    while True:
        logw = np.zeros(2 * k)
        rounds = int(math.ceil(4 * c * math.log(max(2 * k / c, 2.0)))) + 4
        for _ in range(rounds):
            total += 1
            bud.tick(total, None, "selecting probes (Bronnimann-Goodrich rounds)")
            net = _weighted_sample(rng, logw, c)
            ok, w = verify(net)
            if ok:
                sel = list(net)
                if prune:
                    for x in sorted(sel, key=lambda x: (logw[x], x)):
                        trial = [y for y in sel if y != x]
                        if len(trial) >= 4 and verify(np.array(trial))[0]:
                            sel = trial
                probes = sorted(set(int(j % k) for j in sel))
                return _finish(problem, problem.group_of[probes], "bronnimann-goodrich-unpaired", len(net),
                               rounds=total, halfspaces=len(sel), final_c=c)
            if w is not None:
                logw[pts @ w >= rho * (1 - REL_TOL)] += math.log(2.0)
        if c >= 2 * k:
            return _finish(problem, range(problem.n_groups), "bronnimann-goodrich-unpaired", 2 * k, rounds=total,
                           halfspaces=2 * k, final_c=c)
        c = min(2 * k, max(c + 1, int(math.ceil(c * growth))))


def greedy_deepest_cut(problem: CoverProblem, prune: bool = True, limit: int | None = None,
                       budget=None) -> Selection:
    """Baseline: add the probe (group) cutting deepest along the worst direction.

    While ``S'`` is unbounded the score of a group is the largest norm of a
    member row projected on the free subspace; once bounded it is
    ``max |a_k . w|`` for ``w`` towards ``Gamma(S')``. Stops when feasible (or
    after ``limit`` groups). ``budget``: deadline and progress.
    """
    bud = as_budget(budget)
    chosen: list[int] = []
    taken = np.zeros(problem.n_groups, bool)
    while True:
        bud.tick(len(chosen), problem.n_groups, "selecting probes (greedy)")
        f = problem.gamma(chosen)
        if f.bounded and within_target(f.gamma, problem.target):
            break
        if limit is not None and len(chosen) >= limit:
            break
        if not f.bounded:
            a = problem.rows[problem.probe_index(chosen)]
            if len(a):
                _, s, vt = np.linalg.svd(np.vstack([a, np.zeros((3, 3))]), full_matrices=False)
                r = int(np.count_nonzero(s > REL_TOL * s[0]))
                null = vt[r:]
            else:
                null = np.eye(3)
            sc = problem.group_max(np.linalg.norm(problem.rows @ null.T, axis=1))
        else:
            sc = problem.scores(f.point / np.linalg.norm(f.point))
        sc = np.where(taken, -np.inf, sc)
        j = int(np.argmax(sc))
        if taken[j]:
            break
        taken[j] = True
        chosen.append(j)
    raw = len(chosen)
    if prune and limit is None:
        chosen = problem.prune(chosen, {g: -i for i, g in enumerate(chosen)})
    return _finish(problem, chosen, "greedy", raw)
