"""Planning Algorithm OPT_GRASP of Rao & Goldberg, Section 3.5.2, as printed.

The printed dynamic programme works bottom-up over every sub-clique ``T`` of
each maximal clique of the graph of stable diameters (3.4): ``h(T)`` starts
at ``|T|``; every good partition ``T_1 + ... + T_l`` of ``T`` (a row of the
Fig. 11 table of Lemma 8 restricted to ``T``, with its generator ``x``) with
``1 + max_r h(T_r) < h(T)`` replaces the node's grasp by ``x`` and its
children by the trees of the blocks ``T_r``. The blocks are sets of the
*original* vertices, grouped by the diameters they would show after ``x``; the
subtree of ``T_r`` was planned for those vertices at their original
orientations ``phi_v``. On-line, though, the part has moved to
``Gamma_v(phi_v + x)`` when that subtree is executed (the vertex migration the
paper itself performs in SUBOPTIMAL's step 4.1), so a subtree of depth >= 1
below the first split may rotate by an angle chosen for the wrong
orientations. This module keeps that as printed; ``paper_repro`` and
``notebooks/rg_optgrasp_soundness.py`` measure the consequences with the
verifier, and :mod:`shapediam.recognition.planning.optimal` is the corrected planner.

Reading of the printed text, where it is silent or inconsistent:

* Leaves (``h = 0``) are the cliques the text of 3.5.2 calls leaves: all
  vertices of one part, or every edge between different parts with an empty
  ``R(e)``. The pseudo-code's step 1 alone (``h(T) <- |T|`` with no such test)
  would make a homogeneous 3-clique cost 3 and break the paper's own example
  of 3.5.3; ``leaf_rule="pseudocode"`` runs it that way.
* "Do the needful" for 2-cliques: a leaf as above, else one grasp from
  ``R(e)`` (the table row's generator).
* The root is the first grasp (any angle, 0); its branches are the maximal
  cliques, as the on-line strategy hashes the first reading onto a clique
  (the paper assumes components are cliques, footnote 11). Branch diameters
  are placed (:func:`~shapediam.recognition.planning.hypotheses.branch_labels`) so that
  under the nearest-diameter rule a reading goes to a clique or block it is
  consistent with whenever one exists -- the "straightforward" on-line part
  the paper does not describe, done as well as the tree allows.
* ``factor`` sets the graph's join threshold ``factor * eps``: 1 is the
  paper's ``G_eps``; 2 matches the package's reading model (readings within
  eps, so diameters ``2 eps`` apart are confusable). Blocks are the threshold
  groups of the table rows (graph.py).

Two further effects of eps show up in the soundness study: a table row is
cut into threshold groups over the whole maximal clique, so restricted to a
sub-clique it may keep two vertices together that the sub-clique alone
splits (Lemma 8's second statement holds for exact equality only), leaving a
multi-part leaf; and the generator ``x`` of a row may lie on a step boundary
(Lemma 8 allows interval end points, footnotes 15-16), giving a plan that is
right only for an exact rotation.

Cost: ``O(2^q)`` sub-cliques per maximal clique of size ``q``, each scanning
the clique's table rows -- the ``O(n^4 2^q)`` of the paper's equation (1).

References
----------
.. [1] A. S. Rao and K. Y. Goldberg, "Shape from Diameter: Recognizing
   Polygonal Parts with a Parallel-Jaw Gripper", 1993, Section 3.5.2, Lemma 8.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from shapediam.budget import as_budget
from shapediam.errors import InvalidInputError
from shapediam.recognition.graph import StableDiameterGraph
from shapediam.recognition.plan import GraspNode, Leaf, Plan, sigma_equivalent_records
from shapediam.recognition.planning.hypotheses import branch_labels, normalize_parts
from shapediam.tolerance import length_tol
from shapediam.recognition.planning.optimal import PlanningTimeout

__all__ = ["plan", "opt_grasp", "OptGraspResult", "LEAF_RULES", "verify_static"]

MAX_CLIQUE = 26
"""Largest clique OPT_GRASP takes: its table has 2^q sub-cliques (beyond, InvalidInputError up front)."""

LEAF_RULES = ("text", "pseudocode")


@dataclass
class OptGraspResult:
    """The printed DP's outputs: the plan, the graph, ``h`` of each maximal clique, counts."""

    plan: Plan
    graph: StableDiameterGraph
    heights: dict
    subcliques: int
    rows: int


def _branches(groups, nodes, eps: float, tol: float):
    """Nearest-diameter branches sending every reading of group a to ``nodes[a]``.

    ``groups`` are diameter arrays sorted by (min, max); the boundary between
    consecutive groups lies where a reading within eps can only come from
    their common members (see :func:`~shapediam.recognition.planning.hypotheses.branch_labels`).
    """
    e = eps + tol
    valleys = []
    for a, b in zip(groups[:-1], groups[1:]):
        only_a = np.setdiff1d(a, b)
        only_b = np.setdiff1d(b, a)
        lo = float(np.max(only_a) if only_a.size else np.max(a)) + e
        hi = float(np.min(only_b) if only_b.size else np.min(b)) - e
        valleys.append((lo, hi))
    return tuple((float(lab), nodes[w]) for lab, w in branch_labels(groups, valleys))


class _CliqueDP:
    """The DP over all sub-cliques of one maximal clique, on bitmasks."""

    def __init__(self, g: StableDiameterGraph, clique, leaf_rule: str, deadline, leaf_orientations: bool = False,
                 budget=None):
        self.g = g
        self.budget = budget
        self.leaf_orientations = leaf_orientations
        self.verts = sorted(clique)
        q = len(self.verts)
        if q > MAX_CLIQUE:
            raise InvalidInputError(f"OPT_GRASP enumerates 2^q sub-cliques; q = {q} is out of reach")
        if budget is not None:
            # h (int64) and the size buckets (a Python int, 8-byte pointer each) per sub-clique
            budget.reserve(((1 << q) * (8 + 8 + 32)), f"OPT_GRASP's table of 2^{q} sub-cliques")
        self.q = q
        lib = g.library
        self.part = np.array([lib.vertices[v].part_index for v in self.verts])
        table = g.good_partitions(self.verts)
        self.rows = [r for r in table.rows if sorted(r["set"]) == self.verts]
        L = max([max(r["labels"].values()) + 1 for r in self.rows] or [1])
        masks = np.zeros((len(self.rows), L), np.int64)
        for ri, r in enumerate(self.rows):
            for k, v in enumerate(self.verts):
                masks[ri, r["labels"][v]] |= 1 << k
        self.masks = masks
        # vertices each vertex can be told apart from by one grasp (R(e) non-empty, other part)
        self.resolvable = np.zeros(q, np.int64)
        for a in range(q):
            for b in range(q):
                if self.part[a] != self.part[b] and g.resolving_set(self.verts[a], self.verts[b]):
                    self.resolvable[a] |= 1 << b
        self.leaf_rule = leaf_rule
        self.deadline = deadline
        self.tol = length_tol(lib.scale)
        self.h = np.full(1 << q, -1, np.int64)
        self.choice = {}

    def is_leaf(self, T: int) -> bool:
        idx = [k for k in range(self.q) if T >> k & 1]
        if len(idx) == 1:
            return True
        if len({int(self.part[k]) for k in idx}) == 1:
            return self.leaf_rule == "text" or len(idx) <= 2
        if len(idx) == 2 or self.leaf_rule == "text":
            return all(int(self.resolvable[k]) & T == 0 for k in idx)
        return False

    def run(self) -> int:
        q = self.q
        by_size = [[] for _ in range(q + 1)]
        for T in range(1, 1 << q):
            by_size[bin(T).count("1")].append(T)
        masks = self.masks
        h = self.h
        for i in range(1, q + 1):
            if self.deadline is not None and time.perf_counter() > self.deadline:
                raise PlanningTimeout("OPT_GRASP: time limit exceeded")
            for j, T in enumerate(by_size[i]):
                if self.budget is not None and j & 0xFF == 0:
                    self.budget.tick(i, q, "planning (OPT_GRASP, sub-clique size)")
                if self.is_leaf(T):
                    h[T] = 0
                    continue
                w = i  # step 1
                B = masks & T
                nz = B != 0
                good = np.count_nonzero(nz, axis=1) >= 2  # step 2: good for T
                best = None
                if np.any(good):
                    vals = np.where(nz, h[B], -1).max(axis=1)
                    cand = np.where(good, 1 + vals, np.iinfo(np.int64).max)
                    r = int(np.argmin(cand))  # the first row achieving the minimum
                    if cand[r] < w:  # step 2.3
                        w = int(cand[r])
                        best = r
                h[T] = w
                if best is not None:
                    self.choice[T] = best
        return int(h[(1 << q) - 1])

    def node(self, T: int, memo: dict):
        if T in memo:
            return memo[T]
        lib = self.g.library
        vs = [self.verts[k] for k in range(self.q) if T >> k & 1]
        r = self.choice.get(T)
        if r is None:
            names = sorted({lib.vertices[v].part for v in vs}, key=lib.names.index)
            # the DP labels a leaf with its clique's original vertices; after the
            # grasps the part is elsewhere, so those orientations are only
            # written on request (``leaf_orientations=True``)
            ori = tuple((lib.vertices[v].part, float(lib.vertices[v].phi)) for v in vs) if self.leaf_orientations else None
            node = Leaf(tuple(names), ori)
        else:
            row = self.rows[r]
            x = float(row["x"])
            blocks = []
            for m in self.masks[r]:
                sub = int(m) & T
                if not sub:
                    continue
                members = [self.verts[k] for k in range(self.q) if sub >> k & 1]
                moved = lib.migrate_table(members, [x])[:, 0]  # step 2.3.2: the diameters after x
                blocks.append((np.sort(lib.diameters[moved]), self.node(sub, memo)))
            blocks.sort(key=lambda b: (b[0][0], b[0][-1]))
            node = GraspNode(x, _branches([b[0] for b in blocks], [b[1] for b in blocks], self.g.eps, self.tol))
        memo[T] = node
        return node


def opt_grasp(parts, eps: float, *, factor: float = 1.0, leaf_rule: str = "text",
              time_limit: float | None = None, leaf_orientations: bool = False, budget=None) -> OptGraspResult:
    """Run the printed OPT_GRASP; see the module docstring for the reading used.

    Parameters
    ----------
    parts : list of Part (or (name, polygon) pairs)
    eps : float
        Sensor error bound (> 0).
    factor : float
        Graph threshold ``factor * eps`` (1: the paper's G_eps).
    leaf_rule : {"text", "pseudocode"}
    time_limit : float, optional
        Seconds; :class:`~shapediam.recognition.planning.optimal.PlanningTimeout` when exceeded.
    budget : shapediam.budget.Budget, optional
        Shared deadline, progress and memory limit (the ``2^q`` table of each
        clique is refused beyond the memory limit before it is allocated).
    leaf_orientations : bool
        Write each leaf's vertices as its final orientations, as the DP's tree
        labels them (they are the orientations before the plan's grasps, so a
        verifier that checks final orientations will reject them).
    """
    if leaf_rule not in LEAF_RULES:
        raise InvalidInputError(f"leaf_rule must be one of {LEAF_RULES}, got {leaf_rule!r}")
    parts = normalize_parts(parts)
    g = StableDiameterGraph(parts, eps, factor=factor)
    deadline = None if time_limit is None else time.perf_counter() + float(time_limit)
    b = as_budget(budget)
    lib = g.library
    groups, nodes, heights = [], [], {}
    subcliques = rows = 0
    cliques = sorted(g.maximal_cliques, key=lambda c: (float(np.min(lib.diameters[list(c)])),
                                                      float(np.max(lib.diameters[list(c)])), min(c)))
    for C in cliques:
        dp = _CliqueDP(g, C, leaf_rule, deadline, leaf_orientations, budget=b)
        hC = dp.run()
        subcliques += (1 << dp.q) - 1
        rows += len(dp.rows)
        heights[tuple(sorted(C))] = hC
        groups.append(np.sort(lib.diameters[sorted(C)]))
        nodes.append(dp.node((1 << dp.q) - 1, {}))
    # the on-line strategy hashes the first reading onto its maximal clique
    root = GraspNode(0.0, _branches(groups, nodes, g.eps, length_tol(lib.scale)))
    extras = {"factor": float(factor), "leaf_rule": leaf_rule,
              "clique_heights": [[list(k), v] for k, v in heights.items()],
              "sigma_equivalent": sigma_equivalent_records(
                  ((lib.vertices[u].part, lib.vertices[u].phi, lib.vertices[v].part, lib.vertices[v].phi)
                   for u, v in g.sigma_equivalent_pairs()), lib.names, g.join_threshold)}
    p = Plan(float(eps), "paper-optimal", lib.names, root, extras)
    return OptGraspResult(p, g, heights, subcliques, rows)


def plan(parts, eps: float, **options) -> Plan:
    """The plan OPT_GRASP prints (``shapediam plan --planner paper-optimal``)."""
    from shapediam.recognition.planning.plateaus import routed  # partial plateaus: atom sets, greedy (issue 12)

    if (out := routed(parts, eps, "paper-optimal", options)) is not None:
        return out
    return opt_grasp(parts, eps, **options).plan


def verify_static(parts, plan: Plan, eps: float | None = None, factor: float = 2.0) -> list[dict]:
    """Check a plan in the model the printed DP implicitly assumes: no migration.

    Each hypothesis is an original vertex ``(P_v, phi_v)``; every grasp ``x``
    of the plan is evaluated at ``Gamma_v(phi_v + x)`` *without* moving the
    vertex, i.e. as if the part returned to ``phi_v`` after each squeeze. A
    plan that passes here but fails :func:`shapediam.recognition.verify.verify_plan` fails
    only because parts move (the migration the DP ignores). Readings are
    within ``eps`` of the diameter and every nearest-diameter branch they can
    select is followed, as in the verifier.

    Returns
    -------
    list of dict
        One ``{"part", "phi", "path", "reached"}`` per failure (empty: correct).
    """
    from shapediam.recognition.graph import PartLibrary
    from shapediam.recognition.verify import reading_branches

    eps = plan.eps if eps is None else float(eps)
    lib = parts if isinstance(parts, PartLibrary) else PartLibrary(normalize_parts(parts))
    fails = []

    def walk(node, v, path, first):
        if isinstance(node, Leaf):
            if lib.vertices[v].part not in node.parts:
                fails.append({"part": lib.vertices[v].part, "phi": lib.vertices[v].phi, "path": path,
                              "reached": list(node.parts)})
            return
        w = v if first else int(lib.migrate(v, node.grasp))
        for i in reading_branches(node, float(lib.diameters[w]), eps):
            walk(node.branches[i][1], v, path + [float(node.branches[i][0])], False)

    if isinstance(plan.root, Leaf):
        for v in range(lib.n):
            walk(plan.root, v, [], True)
    else:
        for v in range(lib.n):
            walk(plan.root, v, [], True)
    return fails
