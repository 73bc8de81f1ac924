"""Grasp plans for parts whose diameter function has a partial plateau (Rao & Goldberg, Section 4).

Squeezed inside a plateau (both jaws on arcs about one centre, ``d``
constant) a generalized part does not turn
(:mod:`shapediam.recognition.arc_squeeze`), so after a grasp its orientation
is known only up to an interval. The finite hypothesis sets of
:mod:`shapediam.recognition.planning.hypotheses` do not exist then; this
planner's states are sets of *atoms* ``(part, orientation interval)``
(:mod:`shapediam.recognition.intervals`; a point interval is a stable
orientation of Section 3.1, a wider one part of a plateau):

* a grasp is a relative rotation ``theta``; it maps every atom through
  ``Gamma`` (:func:`~shapediam.recognition.intervals.grasp`), and the
  outcome structure changes only at finitely many rotations
  (:func:`~shapediam.recognition.intervals.boundaries_for`), so the
  candidates are the middles of the cells between them -- the largest
  rotation margin within a cell, as :mod:`.angles` chooses; cells narrower
  than ``2 * BOUNDARY_MARGIN`` are skipped;
* the readings branch as the package's reading model does
  (:func:`~shapediam.recognition.planning.hypotheses.reading_windows`:
  diameters up to ``2 (eps + tol)`` apart are confusable, each maximal
  window is a child, :func:`~.hypotheses.branch_labels` places the branch
  diameters);
* a state is solved when its atoms belong to one part, or to parts that are
  d-equivalent (:func:`~shapediam.recognition.arc_squeeze.arc_d_equivalent`:
  one diameter function up to a shift, so no sensor reading ever tells them
  apart), or to parts every reading of which is within ``2 (eps + tol)`` of
  every reading of the other (:meth:`AtomSpace.inseparable`); such parts
  share the leaf and are reported in ``sigma_equivalent``, as the other
  planners report theirs.

Two modes. ``"greedy"``: at every state the grasp whose largest child holds
the fewest parts (then the fewest atoms), then the most branches --
SUBOPTIMAL's rule of 3.5.1 on atom sets; a branch that finds nothing new to
do, or passes ``max_grasps``, ends in a leaf listed in
``extras["unresolved"]``. ``"optimal"``: ``cost(S) = 1 + min_theta
max_child cost(child)`` by iterative deepening with memoisation on canonical
states (atoms of one part merged where they overlap), the fewest grasps in
the worst case among the candidate rotations (the first, blind grasp
included). The greedy subtree of each first-grasp outcome, when it resolves,
bounds the search (only shorter plans are sought, and it is kept when there
is none), so optimal is never longer than greedy; the states are not finite
(plateau intervals shift continuously with ``theta``), so the time limit is
what ends a hard search.

References
----------
.. [1] A. S. Rao and K. Y. Goldberg, "Shape from Diameter: Recognizing
   Polygonal Parts with a Parallel-Jaw Gripper", 1993, Sections 3.3, 3.5, 4.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from shapediam.budget import as_budget
from shapediam.errors import InvalidInputError, ShapediamError
from shapediam.recognition.plan import GraspNode, Leaf, Plan, sigma_equivalent_records
from shapediam.recognition.planning.hypotheses import branch_labels, reading_windows
from shapediam.tolerance import ANGLE_TOL, BOUNDARY_MARGIN, length_tol

__all__ = ["plan", "has_plateaus", "plateau_part", "routed", "AtomSpace", "MODES", "MODE_OF"]

PI = math.pi
MODES = ("optimal", "greedy")


MODE_OF = {"optimal": "optimal", "suboptimal": "greedy", "paper-optimal": "greedy"}
"""The mode each registered planner runs this planner in when its parts have a partial plateau."""


def plateau_part(parts) -> str | None:
    """The name (or index) of the first part whose transfer function has a partial plateau (kind ``"plateaus"``).

    Cheap for polygons: a transfer function is built only for
    :class:`~shapediam.geometry.GeneralizedPolygon` parts. Inputs the
    planners reject, and iterators that are not sequences, are left to them
    (None).
    """
    from shapediam.geometry import GeneralizedPolygon
    from shapediam.io import Part
    from shapediam.recognition.squeeze import transfer_function

    if isinstance(parts, (str, bytes)) or not isinstance(parts, Sequence):
        return None  # an iterator is not consumed here: the planner it was given to reads it
    for i, p in enumerate(parts):
        name, g = (p.name, p.polygon) if isinstance(p, Part) else (p[0], p[1]) if isinstance(p, tuple) and len(p) == 2 \
            else (f"P{i + 1}", p)
        if isinstance(g, GeneralizedPolygon) and getattr(transfer_function(g), "kind", "") == "plateaus":
            return name
    return None


def has_plateaus(parts) -> bool:
    """Does any part have a partial plateau (:func:`plateau_part`)?"""
    return plateau_part(parts) is not None


def routed(parts, eps, planner: str, options: dict) -> Plan | None:
    """The plan a registered planner returns for parts with a partial plateau, or None for any other parts.

    Called first thing by the ``plan()`` of :mod:`.optimal`, :mod:`.suboptimal`
    and :mod:`.opt_grasp`: their finite states do not exist for such parts,
    so this planner runs in :data:`MODE_OF` ``[planner]`` with the request's
    ``time_limit``, ``budget`` and (optimal) ``max_grasps``. The plan keeps the
    requested ``planner`` name; ``extras["plateaus"]`` says which mode ran,
    why, and which of the planner's own options did not apply.
    """
    who = plateau_part(parts)
    if who is None:
        return None
    mode = MODE_OF[planner]
    own = {k: options[k] for k in ("time_limit", "budget") if options.get(k) is not None}
    if mode == "optimal" and options.get("max_grasps") is not None:
        own["max_grasps"] = options["max_grasps"]
    unused = sorted(k for k, v in options.items() if k not in own and k not in ("max_grasps", "time_limit", "budget")
                    and v is not None)
    note = {"mode": mode, "reason": f"part {who!r} has a partial plateau: its orientation after a squeeze is known "
                                    "only up to an interval, so states are atom sets"}
    if unused:
        note["ignored_options"] = unused
    return plan(parts, eps, mode=mode, planner_name=planner, extras={"plateaus": note}, **own)


def _generalized(P):
    from shapediam.geometry import GeneralizedPolygon, generalized_diameter_function

    if not isinstance(P, GeneralizedPolygon):
        P = GeneralizedPolygon(P.vertices, np.zeros(len(P.vertices)))
    return generalized_diameter_function(P)


class AtomSpace:
    """The parts, their transfer functions and the atom-set dynamics of one planning request.

    Parameters
    ----------
    parts : sequence of Part or (name, polygon) pairs
        Polygons and :class:`~shapediam.geometry.GeneralizedPolygon` parts.
    eps : float
        Sensor error bound (> 0).

    Attributes
    ----------
    names : tuple of str
    tfs : list of TransferFunction
    cls : (p,) int
        d-equivalence class of each part (equal classes: one diameter
        function up to a shift, :func:`~shapediam.recognition.arc_squeeze.arc_d_equivalent`).
    shifts : dict
        ``(a, b) -> t`` for d-equivalent parts ``a < b`` (indices):
        ``d_b(phi) = d_a(phi + t)``.
    tol : float
        Length tolerance of the largest part.
    """

    def __init__(self, parts, eps: float):
        from shapediam.checks import positive
        from shapediam.recognition import intervals as iv
        from shapediam.recognition.arc_squeeze import arc_d_equivalent
        from shapediam.recognition.graph import as_library
        from shapediam.recognition.squeeze import transfer_function

        self.eps = positive("eps", eps)
        self.names, self.polygons = as_library(parts)
        self.iv = iv
        self.tfs = [transfer_function(P) for P in self.polygons]
        self.tol = length_tol(max(P.size for P in self.polygons))
        p = len(self.names)
        ds = [_generalized(P) for P in self.polygons]
        cls, self.shifts = list(range(p)), {}
        for b in range(p):
            for a in range(b):
                if cls[a] != a:
                    continue
                t = arc_d_equivalent(ds[a], ds[b])
                if t:
                    cls[b] = cls[a]
                    self.shifts[(a, b)] = float(t[0])
                    break
        self.cls = tuple(cls)
        # Every squeeze ends on a piece of Gamma, so a part's readings are its pieces' readings, whatever the state.
        self.readings = []
        for tf in self.tfs:
            pc = iv.pieces(tf)
            self.readings.append(np.unique(np.asarray(tf.intervals[3] if pc is None else pc[3], float)))
        self._insep: dict[tuple[int, int], bool] = {}
        self._candidates: dict[tuple, list] = {}  # shared by the searches of one request
        self.expanded = 0

    # -- atoms and states ---------------------------------------------------
    @staticmethod
    def canonical(atoms) -> tuple:
        """The atoms with those of one part merged where they overlap (to ANGLE_TOL), sorted: a state key.

        ``(part, lo, hi)`` triples as :class:`~shapediam.recognition.intervals.Atom`
        normalises them (``0 <= lo < pi``, ``lo <= hi < lo + pi``, or ``(0,
        pi)`` for the whole circle). Merging whatever the readings: where two
        atoms of one part overlap they are one set of physical orientations.
        """
        by = {}
        for a in atoms:
            by.setdefault(a.part, []).append((a.lo, a.hi))
        out = []
        for k in sorted(by):
            merged = []
            for lo, hi in sorted(by[k]):
                if merged and lo <= merged[-1][1] + ANGLE_TOL:
                    merged[-1] = (merged[-1][0], max(merged[-1][1], hi))
                else:
                    merged.append((lo, hi))
            # the last interval may pass pi and reach the first ones (one turn on)
            while len(merged) > 1 and merged[0][0] + PI <= merged[-1][1] + ANGLE_TOL:
                lo0, hi0 = merged.pop(0)
                merged[-1] = (merged[-1][0], max(merged[-1][1], hi0 + PI))
            if merged and merged[-1][1] - merged[-1][0] >= PI - ANGLE_TOL:
                merged = [(0.0, PI)]
            out.extend((k, float(lo), float(hi)) for lo, hi in merged)
        return tuple(out)

    def atoms(self, key: tuple) -> list:
        """The :class:`~shapediam.recognition.intervals.Atom` objects of a state key."""
        return [self.iv.Atom(k, lo, hi) for k, lo, hi in key]

    def parts_of(self, key: tuple) -> list[int]:
        return sorted({k for k, _, _ in key})

    def inseparable(self, a: int, b: int) -> bool:
        """Can no grasp sequence ever tell parts ``a`` and ``b`` apart by a reading?

        Every squeeze ends on a piece of ``Gamma``, so the readings of a part
        are its pieces' readings whatever the state. When each of ``a``'s is
        within ``2 (eps + tol)`` of each of ``b``'s, some reading is consistent
        with both after every grasp: in the worst case they are never split
        (the multi-grasp sigma-equivalence of 3.2; sufficient, and exact for
        the readings alone).
        """
        got = self._insep.get((a, b))
        if got is None:
            ra, rb = self.readings[a], self.readings[b]
            got = a == b or self.cls[a] == self.cls[b] or \
                float(np.max(np.abs(ra[:, None] - rb[None, :]))) <= 2 * (self.eps + self.tol)
            self._insep[(a, b)] = self._insep[(b, a)] = got
        return got

    def solved(self, key: tuple) -> bool:
        """No two parts left that some plan must tell apart (one part, d-equivalent or :meth:`inseparable` ones)."""
        ks = sorted({k for k, _, _ in key})
        return all(self.inseparable(a, b) for i, a in enumerate(ks) for b in ks[i + 1:])

    # -- grasps -------------------------------------------------------------
    def _children(self, outcomes):
        """Reading windows of ``[(Atom, reading)]``: ``(children keys, labels)`` in increasing diameter order."""
        r = np.array([float(x) for _, x in outcomes])
        wins, valleys = reading_windows(r, self.eps, self.tol)
        keys = [self.canonical([outcomes[i][0] for i in np.flatnonzero(w)]) for w in wins]
        return keys, branch_labels([r[w] for w in wins], valleys)

    def first(self):
        """The blind first grasp: children and labels of every reading it can give."""
        return self._children(self.iv.first_grasp(self.tfs))

    def candidates(self, key: tuple):
        """Every useful grasp from a state: ``[(theta, width, children, labels)]``, widest cell first per effect.

        Cells of the arrangement of :func:`~shapediam.recognition.intervals.boundaries_for`
        narrower than ``2 * BOUNDARY_MARGIN`` are skipped; a grasp with a
        child equal to the state itself is dropped (it can only be as hard).
        """
        got = self._candidates.get(key)
        if got is not None:
            return got
        self.expanded += 1
        atoms = self.atoms(key)
        b = np.unique(np.remainder(np.asarray(self.iv.boundaries_for(self.tfs, atoms), float), PI))
        if len(b) == 0:
            cells = [(0.0, PI)]  # nothing changes with the rotation: one cell
        else:
            cells = [(float(b[i]), float(b[i + 1]) if i + 1 < len(b) else float(b[0] + PI)) for i in range(len(b))]
        cells = [c for c in cells if c[1] - c[0] > 2 * BOUNDARY_MARGIN]
        cells.sort(key=lambda c: (-(c[1] - c[0]), c[0]))
        out, seen = [], set()
        for a, e in cells:
            theta = float(np.remainder((a + e) / 2, PI))
            children, labels = self._children(self.iv.grasp(self.tfs, atoms, theta))
            if key in children:
                continue
            sig = frozenset(children)
            if sig in seen:
                continue
            seen.add(sig)
            out.append((theta, e - a, children, labels))
        self._candidates[key] = out
        return out


class _Search:
    """Iterative deepening (``"optimal"``) or the greedy rule over atom states, building plan nodes."""

    def __init__(self, space: AtomSpace, budget, max_grasps: int):
        self.sp = space
        self.budget = budget
        self.max_grasps = max_grasps
        self.exact: dict[tuple, tuple] = {}  # key -> (cost, (theta, children, labels) or None)
        self.failed: dict[tuple, int] = {}  # key -> largest budget known to be too small
        self.leaves: list[tuple] = []

    def expansions(self, key):
        self.budget.tick(self.sp.expanded, None, "planning (plateau atoms, states expanded)")
        return self.sp.candidates(key)

    def lower_bound(self, key) -> int:
        return 0 if self.sp.solved(key) else 1

    def solve(self, key, k: int) -> int | None:
        """Optimal cost of ``key`` if at most ``k``, else None (memoised)."""
        if self.sp.solved(key):
            self.exact.setdefault(key, (0, None))
            return 0
        if key in self.exact:
            c = self.exact[key][0]
            return c if c <= k else None
        c = max(self.lower_bound(key), self.failed.get(key, -1) + 1)
        while c <= min(k, self.max_grasps):
            if self._try(key, c):
                return c
            self.failed[key] = c
            c += 1
        return None

    def _try(self, key, c: int) -> bool:
        opts = sorted(self.expansions(key), key=lambda o: (max(len(ch) for ch in o[2]), -len(o[2]), -o[1]))
        for theta, width, children, labels in opts:
            if all(self.solve(ch, c - 1) is not None for ch in sorted(children, key=len, reverse=True)):
                self.exact[key] = (c, (theta, children, labels))
                return True
        return False

    def greedy(self, key, path: frozenset) -> int:
        """Cost of the greedy subtree of ``key`` (recorded in :attr:`exact`); ``path``: states above it."""
        if key in self.exact:
            return self.exact[key][0]
        if self.sp.solved(key) or len(path) >= self.max_grasps:
            self.exact[key] = (0, None)
            if not self.sp.solved(key):
                self.leaves.append(key)
            return 0
        cls = self.sp.cls

        def score(o):
            worst = max(o[2], key=lambda ch: (len({cls[k] for k, _, _ in ch}), len(ch)))
            return (len({cls[k] for k, _, _ in worst}), len(worst), -len(o[2]), -o[1])

        opts = [o for o in self.expansions(key) if not any(ch in path for ch in o[2])]
        if not opts:  # nothing moves this state anywhere new: its parts share a leaf, reported unresolved
            self.exact[key] = (0, None)
            self.leaves.append(key)
            return 0
        theta, _, children, labels = min(opts, key=score)
        sub = path | {key}
        cost = 1 + max(self.greedy(ch, sub) for ch in children)
        self.exact[key] = (cost, (theta, children, labels))
        return cost

    def clean(self, key) -> bool:
        """Does the recorded subtree of ``key`` end only in solved leaves?"""
        cost, ch = self.exact[key]
        if ch is None:
            return self.sp.solved(key)
        return all(self.clean(c) for c in ch[1])

    def node(self, key, memo):
        if key in memo:
            return memo[key]
        cost, ch = self.exact[key]
        sp = self.sp
        if ch is None:
            points = all(hi - lo <= ANGLE_TOL for _, lo, hi in key)
            ori = tuple((sp.names[k], float(lo)) for k, lo, _ in key) if points else None
            n = Leaf(tuple(sp.names[k] for k in sp.parts_of(key)), ori)
        else:
            theta, children, labels = ch
            n = GraspNode(float(theta), tuple((float(lab), self.node(children[w], memo)) for lab, w in labels))
        memo[key] = n
        return n


def plan(parts, eps: float, *, mode: str = "optimal", max_grasps: int | None = None, time_limit: float | None = None,
         budget=None, planner_name: str | None = None, extras: dict | None = None) -> Plan:
    """A grasp plan over atom sets for parts with partial plateaus (and any other polygons or arc parts).

    Parameters
    ----------
    parts : sequence of Part or (name, polygon) pairs
    eps : float
        Sensor error bound (> 0).
    mode : {"optimal", "greedy"}
        Iterative deepening for the fewest grasps in the worst case, or the
        greedy rule (module docstring).
    max_grasps : int, optional
        Grasps after the first the search may use (default: twice the
        atoms of the first grasp's outcomes, at least 4); ``"optimal"``
        raises :class:`~shapediam.errors.ShapediamError` beyond it, the
        greedy rule ends the branch in a leaf naming the parts left
        (``extras["unresolved"]``).
    time_limit : float, optional
        Seconds (:class:`~shapediam.errors.TimeLimitError` past them).
    budget : shapediam.budget.Budget, optional
    planner_name : str, optional
        The plan's ``planner`` (default ``"plateaus-" + mode``).
    extras : dict, optional
        Added to the plan's extras (the dispatching planner says why it ran).

    Returns
    -------
    Plan
        ``length`` counts the first grasp; ``extras`` holds ``mode``,
        ``sigma_equivalent`` (d-equivalent parts, which share leaves),
        ``d_equivalent`` (pairs and shifts), ``states_expanded``.
    """
    if mode not in MODES:
        raise InvalidInputError(f"mode must be one of {MODES}, got {mode!r}")
    b = as_budget(budget, time_limit, f"plateau planner ({mode}) time limit")
    sp = AtomSpace(parts, eps)
    extras = dict(extras or {})
    everything = tuple((k, 0.0, PI) for k in range(len(sp.names)))
    if sp.solved(everything):
        root = Leaf(sp.names)  # one part, or only parts no reading tells apart: nothing to measure
        unresolved, expanded = [], 0
    else:
        children, labels = sp.first()
        if max_grasps is None:
            max_grasps = max(4, 2 * sum(len(ch) for ch in children))
        elif isinstance(max_grasps, bool) or not isinstance(max_grasps, int) or max_grasps < 0:
            raise InvalidInputError(f"max_grasps must be a non-negative integer, got {max_grasps!r}")
        greedy = _Search(sp, b, max_grasps)
        best = _Search(sp, b, max_grasps) if mode == "optimal" else None
        memos, nodes = {}, []
        for ch in children:
            used = greedy
            cost = greedy.greedy(ch, frozenset())
            if best is not None:
                # A greedy subtree that resolves its state bounds the search: only shorter plans are sought.
                clean = greedy.clean(ch)
                if best.solve(ch, cost - 1 if clean else max_grasps) is not None:
                    used = best
                elif not clean:
                    left = ", ".join(sp.names[k] for k in sp.parts_of(ch))
                    raise ShapediamError(f"no plan of at most {max_grasps + 1} grasps recognises these parts "
                                         f"(parts {left} stay confusable)")
            nodes.append(used.node(ch, memos.setdefault(id(used), {})))
        root = GraspNode(0.0, tuple((float(lab), nodes[w]) for lab, w in labels))
        unresolved = [key for key in greedy.leaves if best is None]
        expanded = sp.expanded
    # Pairs sharing leaves by rule: d-equivalent (witness: the shift against orientation 0) or never read apart
    # (witness: a resting orientation or plateau start of each).
    rest = {}
    for a in sp.iv.first_grasp(sp.tfs):
        rest.setdefault(a[0].part, a[0].lo)
    witnesses = [(sp.names[a], t, sp.names[c], 0.0) for (a, c), t in sp.shifts.items()]
    witnesses += [(sp.names[a], rest[a], sp.names[c], rest[c]) for c in range(len(sp.names)) for a in range(c)
                  if sp.cls[a] != sp.cls[c] and sp.inseparable(a, c)]
    extras.update(mode=mode, sigma_equivalent=sigma_equivalent_records(witnesses, sp.names, 2 * sp.eps),
                  d_equivalent=[{"parts": [sp.names[a], sp.names[c]], "shift": t} for (a, c), t in sp.shifts.items()],
                  states_expanded=expanded)
    if unresolved:
        extras["unresolved"] = sorted({tuple(sp.names[k] for k in sp.parts_of(key)) for key in unresolved})
    return Plan(sp.eps, planner_name or f"plateaus-{mode}", sp.names, root, extras)
