"""An exact verifier of grasp plans under the semantics of docs/formats.md.

For every part, the first grasp meets the part at any orientation in
``[0, pi)``, so exactly every step of ``Gamma`` that ``phi + x`` can fall in
is enumerated (one initial-orientation interval per step). After each grasp
the true diameter ``D`` is known; a reading is any value in ``[D - eps, D +
eps]`` and the nearest branch is taken, so every branch whose nearest-diameter
region (a closed Voronoi cell on the line of readings; ties are counted for
both sides) meets that interval is followed. Nothing is sampled: a plan
reported correct is correct for every reading and every initial orientation.

Gripper-rotation error: with ``rotation_error = r`` every grasp after the
first may land in any step the window ``phi + x +- r`` meets, and all are
followed (the squeeze resets the orientation to a fixed point, so errors do
not accumulate). :func:`rotation_tolerance` bisects for the largest r a plan
survives; ``rotation_margin`` is the cheaper guarantee "no squeeze changes at
all" (distance to the nearest step boundary).

Grasps on a step boundary: where ``|phi + x - boundary| <= ANGLE_TOL`` the
step hit is decided by float rounding, so both steps are followed and the
plan must be correct either way (``rotation_margin`` is then <= ANGLE_TOL).

Leaf orientations: when a leaf lists ``orientations``, the part's true final
jaw orientation must be among those listed for it (to ANGLE_TOL, mod pi);
a leaf reached without any grasp (one-part plans) has an unknown orientation
and may not list any. docs/formats.md defines a plan's correctness by the names its
leaves reach, so ``correct`` keeps that meaning and wrong orientation claims
are reported apart (``orientations_correct``, ``orientation_failures``);
``shapediam verify`` exits 1 on either.

Generalized parts (Rao & Goldberg, Section 4; :mod:`.arc_squeeze`): a curve
of constant width is one representative step with no boundary, so it adds
nothing to ``rotation_margin`` (with no boundary anywhere the margin is the
full range, pi / 2). A part with a *partial* plateau is accepted too: squeezed
there it does not turn, so its orientation is a set, walked exactly with
:mod:`.intervals` (the first squeeze sends it to every resting point and
plateau, each grasp rotates the set, widened by the rotation error, and
squeezes it; every image reads one diameter, branched on as above). Its
margin is the distance from the rotated set's ends to the nearest piece
start, its mean path length weighs each set by the initial orientations it
holds, and a leaf naming it beside another part needs the two
sigma-equivalent for some pair of stable orientations, continua included
(:func:`.intervals.sigma_equivalent`).
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass, field

import numpy as np

from shapediam.budget import Budget, as_budget
from shapediam.checks import flag, instance, integer, nonnegative, positive
from shapediam.errors import InvalidInputError
from shapediam.recognition.arc_squeeze import PlateauError
from shapediam.recognition.graph import PartLibrary, as_library
from shapediam.recognition.intervals import Atom, grasp, overlaps, pieces, sigma_equivalent
from shapediam.recognition.plan import GraspNode, Leaf, Plan
from shapediam.recognition.squeeze import transfer_function
from shapediam.tolerance import ANGLE_TOL, BOUNDARY_MARGIN, orientations_close

__all__ = ["VerificationReport", "Failure", "verify_plan", "reading_branches", "noise_tolerance", "rotation_tolerance"]

PI = math.pi

# A grasp this close to a step boundary hits a step decided by float
# rounding (ANGLE_TOL is the policy's "same angle"), so both are followed.
BOUNDARY_TIE = ANGLE_TOL
# Resolution of the rotation-tolerance bisection, in radians: planners keep
# grasps BOUNDARY_MARGIN away from boundaries, so finer values say nothing.
ROTATION_RESOLUTION = BOUNDARY_MARGIN
# Relative resolution of the noise-tolerance bisection (a fraction of eps),
# chosen as fine as the rotation one.
NOISE_RESOLUTION = BOUNDARY_MARGIN


@dataclass(frozen=True)
class Failure:
    """One way the plan goes wrong: a part, where it started, what happened.

    ``trace`` lists, per grasp, ``{"grasp", "phi", "diameter", "branch"}``:
    the relative rotation, the orientation after the squeeze, the true
    diameter, and the branch diameter followed. ``reached`` is the leaf's
    part list (or the reason the walk stopped).
    """

    part: str
    initial_interval: tuple[float, float]
    trace: tuple[dict, ...]
    reached: tuple[str, ...]
    reason: str

    def to_json(self) -> dict:
        return {"part": self.part, "initial_interval": [float(self.initial_interval[0]), float(self.initial_interval[1])],
                "readings": [t["diameter"] for t in self.trace], "trace": list(self.trace),
                "reached": list(self.reached), "reason": self.reason}


@dataclass
class VerificationReport:
    """What :func:`verify_plan` found.

    Attributes
    ----------
    correct : bool
    failures : list of Failure (at most ``max_failures`` kept; ``n_failures`` counts all)
    max_grasps : int
        Most grasps on any reachable path (the first included).
    mean_grasps : float
        Mean over parts of the noise-free path length, each part's initial
        steps weighted by their width (a uniformly random initial orientation).
    rotation_margin : float or None
        Smallest distance from a planned grasp to a step boundary: rotation
        errors below it change no squeeze at all (None: no grasp after the first).
    rotation_tolerance : float or None
        Largest gripper-rotation error the plan survives (errors may change a
        squeeze's outcome without harm), with ``tolerances=True``.
    noise_tolerance : float or None
        Largest sensor error bound the plan survives, with ``tolerances=True``.
    shared_leaves : list of tuple of str
        Reachable leaves naming several parts.
    hull_used : list of str
        Parts given as non-convex point sets, whose convex hull was used.
    orientations_correct : bool or None
        Whether every reached leaf that lists ``orientations`` lists the
        part's true final orientation (None: no reached leaf lists any).
    orientation_failures : list of Failure
        The leaves whose orientation claims are wrong (at most ``max_failures``).
    """

    correct: bool
    failures: list = field(default_factory=list)
    n_failures: int = 0
    max_grasps: int = 0
    mean_grasps: float = 0.0
    rotation_margin: float | None = None
    shared_leaves: list = field(default_factory=list)
    n_paths: int = 0
    eps: float = 0.0
    rotation_tolerance: float | None = None
    noise_tolerance: float | None = None
    hull_used: list = field(default_factory=list)
    orientations_correct: bool | None = None
    orientation_failures: list = field(default_factory=list)

    def to_json(self) -> dict:
        return {"correct": self.correct, "max_grasps": self.max_grasps, "mean_grasps": self.mean_grasps,
                "rotation_margin": self.rotation_margin, "rotation_tolerance": self.rotation_tolerance,
                "noise_tolerance": self.noise_tolerance, "eps": self.eps, "paths": self.n_paths,
                "shared_leaves": [list(s) for s in self.shared_leaves], "hull_used": list(self.hull_used),
                "orientations_correct": self.orientations_correct,
                "orientation_failures": [f.to_json() for f in self.orientation_failures],
                "n_failures": self.n_failures, "failures": [f.to_json() for f in self.failures]}


def reading_branches(node: GraspNode, diameter: float, eps: float) -> list[int]:
    """Indices of the branches some reading in ``[D - eps, D + eps]`` selects.

    ``GraspNode.choose`` takes the nearest branch diameter, the first one on
    a tie, so of equal branch diameters only the first is ever chosen. The
    region of branch value ``L`` is the closed cell between the midpoints to
    its neighbours.
    """
    if not isinstance(node, GraspNode):
        instance("node", node, GraspNode)
    return _Cells(node).branches(diameter, eps)


def _partial_plateau(tf) -> bool:
    """A part whose diameter function is flat short of the whole circle: no finite steps."""
    return getattr(tf, "kind", "steps") == "plateaus"


class _PlateauLibrary:
    """What the verifier needs of a :class:`PartLibrary` (names, polygons, transfer, scale), for parts the
    finite-state library refuses (a partial plateau: :class:`~shapediam.recognition.arc_squeeze.PlateauError`)."""

    def __init__(self, parts):
        self.names, self.polygons = as_library(parts)
        self.transfer = tuple(transfer_function(P) for P in self.polygons)
        self.scale = float(max(P.size for P in self.polygons))


def _library(parts):
    try:
        return PartLibrary(parts)
    except PlateauError:
        return _PlateauLibrary(parts)


def _gap(starts, x: float) -> float:
    """Distance from orientation ``x`` to the nearest of ``starts`` modulo pi (``inf`` without any)."""
    if not len(starts):
        return math.inf
    return float(np.min(np.abs(np.remainder(np.asarray(starts) - x + PI / 2, PI) - PI / 2)))


def _plateau_walk(tf, root, rotation_error, eps, walks, visited, at_leaf, fail, margin, regrasped, verdict_only,
                  tick):
    """Walk a plan for one part with a partial plateau, its orientation a set (:mod:`.intervals`).

    The first squeeze sends the unknown orientation to every piece's image
    (a resting point or the plateau itself); each later grasp rotates the
    set and squeezes it (:func:`~shapediam.recognition.intervals.grasp`, the
    rotation error as ``delta``, pieces within ``BOUNDARY_TIE`` of an end met
    on both sides); every image atom reads one diameter, branched on as
    :func:`reading_branches` says. Exact as the step walk is: the sets are the
    exact images, up to measure-zero plateau ends. The margin is the distance
    from the rotated set's ends to the nearest piece start.
    """
    starts, flat, z, r = pieces(tf)
    tfs = [tf]

    def walk(node, atom, trace, interval, depth):
        tick()
        if isinstance(node, Leaf):
            at_leaf(node, atom, trace, interval, depth)
            return
        regrasped[0] = True
        margin[0] = min(margin[0], _gap(starts, atom.lo + node.grasp), _gap(starts, atom.hi + node.grasp))
        for a2, D in grasp(tfs, [atom], node.grasp, rotation_error):
            after(node, a2, D, trace, interval, depth + 1)

    def after(node, atom, D, trace, interval, depth):
        for i in walks.branches(node, D, eps):
            child = node.branches[i][1]
            key = (id(child), atom.lo, atom.hi) if verdict_only else (id(child), atom.lo, atom.hi, depth)
            if key in visited:
                continue
            visited.add(key)
            if verdict_only:
                walk(child, atom, trace, interval, depth)
                continue
            step = {"grasp": float(node.grasp), "phi": atom.lo, "diameter": D, "branch": float(node.branches[i][0])}
            if not atom.is_point:
                step["phi_interval"] = [atom.lo, atom.hi]
            walk(child, atom, trace + [step], interval, depth)

    ends = np.append(starts[1:], starts[0] + PI)
    for a, b, f, zz, rr in zip(starts, ends, flat, z, r):
        lo = float(np.remainder(a - root.grasp, PI))
        after(root, Atom(0, a, b) if f else Atom(0, zz, zz), float(rr), [], (lo, lo + float(b - a)), 1)


def _noise_free_mean(root: GraspNode, tf) -> float:
    """Mean noise-free path length over a uniform initial orientation, for a part with a partial plateau.

    Each set carries the measure of the initial orientations it holds: an
    interval is a translate of initial orientations (the identity on
    plateaus), so its pieces split that measure by overlap length; a point
    passes its whole measure to the one piece it lies in.
    """
    starts, flat, z, r = pieces(tf)
    ends = np.append(starts[1:], starts[0] + PI)
    stack = [(root, (float(a), float(b)) if f else (float(zz), float(zz)), float(b - a), float(rr), 1)
             for a, b, f, zz, rr in zip(starts, ends, flat, z, r)]
    total = 0.0
    while stack:
        node, (lo, hi), w, D, k = stack.pop()
        nxt = node.choose(D)
        if isinstance(nxt, Leaf):
            total += w * k
            continue
        for lo2, hi2, D2, length in overlaps(tf, lo + nxt.grasp, hi + nxt.grasp):
            share = w if hi == lo else w * length / (hi - lo)
            if share > 0:
                stack.append((nxt, (lo2, hi2), share, D2, k + 1))
    return total / PI


class _Failed(Exception):
    """A verdict-only walk met a failure: the plan is not correct."""


class _Cells:
    """The reading cells of one grasp node, for :func:`reading_branches`.

    The distinct branch values ``u_0 < u_1 < ...`` (first index of each),
    and the cell ends ``left_k = (u_{k-1} + u_k) / 2``, ``right_k = (u_k +
    u_{k+1}) / 2`` (``-inf``, ``inf`` at the ends): both are non-decreasing
    (rounding is monotone), so the cells an interval ``[lo, hi]`` meets, those
    with ``left_k <= hi`` and ``right_k >= lo``, are one run found by bisection.
    """

    __slots__ = ("first", "left", "right")

    def __init__(self, node: GraspNode):
        first: dict[float, int] = {}
        for i, b in enumerate(node.branches):
            first.setdefault(b[0], i)
        uniq = sorted(first)
        self.first = [first[v] for v in uniq]
        self.left = [-math.inf] + [(uniq[k - 1] + uniq[k]) / 2 for k in range(1, len(uniq))]
        self.right = [(uniq[k] + uniq[k + 1]) / 2 for k in range(len(uniq) - 1)] + [math.inf]

    def branches(self, diameter: float, eps: float) -> list[int]:
        lo, hi = diameter - eps, diameter + eps
        a = bisect.bisect_left(self.right, lo)
        b = bisect.bisect_right(self.left, hi)
        return sorted(self.first[a:b])


class _Walks:
    """What every walk of one verification (and of its bisections) looks up again.

    Per part: the fixed points, step diameters and step widths of ``Gamma``
    as floats, and for each orientation ``theta`` reached, the step it is in
    and its distance from the step start; per grasp node: its reading cells;
    per (node, diameter, eps): the branches followed. All are computed by the
    same expressions as before, once.
    """

    def __init__(self, lib: PartLibrary):
        self.lib = lib
        # Parts with a partial plateau have no finite steps: walked with atoms (_plateau_walk), None here.
        steps = [None if _partial_plateau(tf) else tf for tf in lib.transfer]
        self.z = [None if tf is None else tf.fixed_points.tolist() for tf in steps]
        self.d = [None if tf is None else tf.step_diameters.tolist() for tf in steps]
        self.w = [None if tf is None else (tf.step_ends - tf.boundaries).tolist() for tf in steps]
        self._step: list[dict] = [{} for _ in lib.transfer]
        self._cells: dict[int, tuple] = {}
        self._branches: dict[tuple, list[int]] = {}

    def step(self, p: int, theta: float) -> tuple[int, float]:
        """Step ``s`` of part ``p`` holding ``theta`` and ``theta - start(s) mod pi``."""
        out = self._step[p].get(theta)
        if out is None:
            tf = self.lib.transfer[p]
            s = int(tf.step_index(theta))
            out = self._step[p][theta] = (s, float(np.remainder(theta - tf.boundaries[s], PI)))
        return out

    def branches(self, node: GraspNode, diameter: float, eps: float) -> list[int]:
        key = (id(node), diameter, eps)
        out = self._branches.get(key)
        if out is None:
            ent = self._cells.get(id(node))
            if ent is None:  # keep the node alive with its cells: ids stay unique
                ent = self._cells[id(node)] = (node, _Cells(node))
            out = self._branches[key] = ent[1].branches(diameter, eps)
        return out

    def window(self, p: int, s: int, off: float, r: float) -> list[int]:
        """Steps of part ``p``'s ``Gamma`` that ``[theta - r, theta + r]`` meets (r < pi).

        ``theta`` is given by its step ``s`` and offset ``off`` from the step
        start (:meth:`step`): walk right until a step starts beyond
        ``theta + r``, then left likewise.
        """
        if r <= 0:
            return [s]
        out = {s}
        w = self.w[p]
        m = len(w)
        k, reach = s, w[s] - off
        while reach <= r and len(out) < m:
            k = (k + 1) % m
            out.add(k)
            reach += w[k]
        k, reach = s, off
        while reach < r and len(out) < m:
            k = (k - 1) % m
            out.add(k)
            reach += w[k]
        return sorted(out)


def verify_plan(parts, plan: Plan, eps: float | None = None, max_failures: int = 50,
                check_shared: bool = True, rotation_error: float = 0.0,
                tolerances: bool = False, time_limit: float | None = None,
                budget: Budget | None = None) -> VerificationReport:
    """Check a plan for every part, initial orientation and reading.

    Parameters
    ----------
    parts : list of Part or (name, polygon) pairs, or a PartLibrary
        Must include every part the plan names; generalized parts (arcs),
        partial plateaus included, are walked as the module docstring says.
    plan : Plan
    eps : float, optional
        Sensor error bound; default the plan's own ``eps``.
    max_failures : int
        How many failures to keep in the report (all are counted).
    rotation_error : float
        Each grasp after the first may turn the gripper by up to this much
        more or less than planned: every step the window ``phi + x +- error``
        meets is followed.
    tolerances : bool
        Also find, by bisection, the largest rotation error and the largest
        sensor error the plan survives (``rotation_tolerance``,
        ``noise_tolerance`` in the report).
    check_shared : bool
        Also fail a leaf naming parts that are not sigma-equivalent under the
        reading model (some pair of their stable orientations with an empty
        resolving set at threshold ``2 eps``): otherwise a single leaf naming
        every part would pass.
    time_limit : float, optional
        Seconds for the whole check, bisections included;
        :class:`~shapediam.errors.TimeLimitError` when passed (no partial report).
    budget : Budget, optional
        Shared deadline and progress (:mod:`shapediam.budget`).

    Returns
    -------
    VerificationReport
    """
    instance("plan", plan, Plan)
    eps = positive("eps", plan.eps if eps is None else eps)
    max_failures = integer("max_failures", max_failures, low=0)
    check_shared = flag("check_shared", check_shared)
    rotation_error = nonnegative("rotation_error", rotation_error)
    tolerances = flag("tolerances", tolerances)
    return _verify(parts, plan, eps, max_failures, check_shared, rotation_error, tolerances, time_limit, budget)


def _verify(parts, plan: Plan, eps: float, max_failures: int, check_shared: bool, rotation_error: float,
            tolerances: bool, time_limit, budget, walks: "_Walks | None" = None,
            verdict_only: bool = False) -> VerificationReport:
    """:func:`verify_plan` on checked arguments.

    ``eps`` may be any positive finite float here, also outside the range
    :func:`shapediam.checks.positive` accepts: without ``check_shared`` it is
    only added to and subtracted from readings (:func:`reading_branches`), so
    :func:`noise_tolerance` probes eps up to the size of a part near 1e308 or
    1e-308.

    ``walks``: the lookups shared by the verifications of one bisection
    (:class:`_Walks` of ``parts``, which must then be a PartLibrary).
    ``verdict_only`` (the bisections' question, with ``max_failures=0``):
    stop at the first failure, and build no traces or path lengths; only
    ``correct`` of the report is meaningful.
    """
    lib = parts if isinstance(parts, (PartLibrary, _PlateauLibrary)) else _library(parts)
    index = {n: i for i, n in enumerate(lib.names)}
    missing = [p for p in plan.parts if p not in index]
    if missing:
        raise InvalidInputError(f"the plan names part(s) not in the parts file: {missing}")
    extra = [n for n in lib.names if n not in plan.parts]
    if extra:
        raise InvalidInputError(f"the parts file has part(s) the plan does not know: {extra}")

    bud = as_budget(budget, time_limit, "verify time limit")
    rep = VerificationReport(correct=True, eps=eps)
    margin = [math.inf]
    regrasped = [False]  # some grasp after the first was made (a margin is then defined)
    shared: set[tuple[str, ...]] = set()
    mean_parts = []

    if walks is None or walks.lib is not lib:
        walks = _Walks(lib)
    for part_no, name in enumerate(plan.parts):
        p = index[name]
        tf = lib.transfer[p]
        zs, ds = walks.z[p], walks.d[p]
        # A curve of constant width has no step boundary (its one step [0, pi) is a representative): no margin.
        bounded = getattr(tf, "kind", "steps") != "constant"

        def fail(interval, trace, reached, reason):
            if verdict_only:
                raise _Failed
            rep.n_failures += 1
            rep.correct = False
            if len(rep.failures) < max_failures:
                rep.failures.append(Failure(name, interval, tuple(trace), tuple(reached), reason))

        def walk(node, phi, trace, interval, depth):
            bud.tick(part_no + 1, len(plan.parts), "verifying the plan (part)")
            if isinstance(node, Leaf):
                at_leaf(node, phi, trace, interval, depth)
                return
            theta = phi + node.grasp
            s, t = walks.step(p, theta)
            regrasped[0] = True
            if bounded:
                margin[0] = min(margin[0], t, walks.w[p][s] - t)
            for s2 in walks.window(p, s, t, max(rotation_error, BOUNDARY_TIE)):
                walk_after(node, s2, trace, interval, depth + 1)

        def at_leaf(node, phi, trace, interval, depth):
            # phi: the final orientation, None (no grasp made) or an Atom (a set of orientations, _plateau_walk)
            rep.n_paths += 1
            rep.max_grasps = max(rep.max_grasps, depth)
            if len(node.parts) > 1:
                shared.add(tuple(sorted(node.parts)))
            if name not in node.parts:
                fail(interval, trace, node.parts, "wrong leaf")
            elif node.orientations is not None:
                listed = [o for p_, o in node.orientations if p_ == name]
                reason = None
                if isinstance(phi, Atom) and phi.width <= ANGLE_TOL:
                    phi = phi.lo
                if phi is None:
                    reason = "leaf lists orientations but no grasp was made: the orientation is unknown"
                elif isinstance(phi, Atom):
                    reason = (f"final orientation of {name!r} is known only to lie in [{phi.lo!r}, {phi.hi!r}] "
                              f"(squeezed on a plateau), not among the leaf's orientations {listed}")
                elif not any(orientations_close(phi, o) for o in listed):
                    reason = f"final orientation {phi!r} of {name!r} is not among the leaf's orientations {listed}"
                if reason is not None:
                    rep.orientations_correct = False
                    if len(rep.orientation_failures) < max_failures:
                        rep.orientation_failures.append(
                            Failure(name, interval, tuple(trace), tuple(node.parts), reason))
                elif rep.orientations_correct is None:
                    rep.orientations_correct = True

        def walk_after(node, s, trace, interval, depth):
            z, D = zs[s], ds[s]
            for i in walks.branches(node, D, eps):
                # Several branch diameters may lead to one subtree (the package
                # planner labels every diameter of a group): the walk from the
                # same subtree and state is the same, so it is done once.
                # A verdict does not depend on the depth: one walk per state.
                key = (id(node.branches[i][1]), s) if verdict_only else (id(node.branches[i][1]), s, depth)
                if key in visited:
                    continue
                visited.add(key)
                if verdict_only:
                    walk(node.branches[i][1], z, trace, interval, depth)
                    continue
                step = {"grasp": float(node.grasp), "phi": z, "diameter": D, "branch": float(node.branches[i][0])}
                walk(node.branches[i][1], z, trace + [step], interval, depth)

        visited: set = set()
        root = plan.root
        if zs is None and not isinstance(root, Leaf):  # a partial plateau: orientations are sets (atoms)
            try:
                _plateau_walk(tf, root, rotation_error, eps, walks, visited, at_leaf, fail, margin, regrasped,
                              verdict_only, lambda: bud.tick(part_no + 1, len(plan.parts), "verifying the plan (part)"))
            except _Failed:
                rep.correct = False
                return rep
            if not verdict_only:
                mean_parts.append(_noise_free_mean(root, tf))
            continue
        if isinstance(root, Leaf):
            try:
                walk(root, None, [], (0.0, PI), 0)
            except _Failed:
                rep.correct = False
                return rep
            mean_parts.append(0.0)
            continue
        x0 = root.grasp
        lengths = []
        for s in range(tf.n_steps):
            a = float(np.remainder(tf.boundaries[s] - x0, PI))
            w = float(tf.step_ends[s] - tf.boundaries[s])
            try:
                walk_after(root, s, [], (a, a + w), 1)
            except _Failed:
                rep.correct = False
                return rep
            if not verdict_only:
                lengths.append((w, _noise_free_length(root, s, tf)))
        mean_parts.append(sum(w * k for w, k in lengths) / PI)

    rep.mean_grasps = float(np.mean(mean_parts))
    # No boundary anywhere (curves of constant width): every error, the full range pi / 2.
    rep.rotation_margin = None if not regrasped[0] else PI / 2 if margin[0] == math.inf else float(margin[0])
    rep.shared_leaves = sorted(shared)
    rep.hull_used = [n for n, P in zip(lib.names, lib.polygons) if P.hull_used]
    if check_shared and shared:
        _check_shared(lib, index, shared, eps, rep, fail_cls=Failure, max_failures=max_failures)
    if tolerances and rep.correct:
        rep.rotation_tolerance = rotation_tolerance(lib, plan, eps=eps, budget=bud)
        rep.noise_tolerance = noise_tolerance(lib, plan, budget=bud)
    return rep


def _largest_passing(ok, lo: float, hi: float, resolution: float, budget: Budget | None = None,
                     what: str = "bisection") -> float:
    """Bisection for the largest value in ``[lo, hi]`` with ``ok`` true.

    ``ok`` must be monotone (true up to some value, false after) and true at
    ``lo``; returns ``hi`` when it holds there, else a value within
    ``resolution`` below the switch.
    """
    if ok(hi):
        return hi
    ratio = (hi - lo) / resolution
    if math.isinf(ratio):  # a range near 1e308 and a small resolution: in logarithms
        ratio = 2.0 ** min(math.log2(hi - lo) - math.log2(resolution), 1023.0)
    steps = max(1, math.ceil(math.log2(max(ratio, 1.0))))
    k = 0
    while hi - lo > resolution:
        k += 1
        if budget is not None:
            budget.tick(k, steps, what)
        mid = (lo + hi) / 2
        if math.isinf(mid):  # lo + hi overflowed (both near 1e308); halving first is exact there
            mid = lo / 2 + hi / 2
        if not lo < mid < hi:  # adjacent floats: a resolution below hi's spacing cannot be met
            break
        if ok(mid):
            lo = mid
        else:
            hi = mid
    return lo


def rotation_tolerance(parts, plan: Plan, eps: float | None = None, rel: float = ROTATION_RESOLUTION,
                       time_limit: float | None = None, budget: Budget | None = None) -> float:
    """Largest gripper-rotation error (radians) under which the plan stays correct.

    Monotone in the error (a wider window only adds steps), so bisection on
    :func:`verify_plan` with ``rotation_error`` finds it to ``rel`` radians;
    ``pi / 2`` when any error is survived. ``time_limit`` / ``budget`` as
    in :func:`verify_plan`.
    """
    instance("plan", plan, Plan)
    rel = positive("rel", rel)
    lib = parts if isinstance(parts, (PartLibrary, _PlateauLibrary)) else _library(parts)
    bud = as_budget(budget, time_limit, "verify time limit")

    walks = _Walks(lib)
    e = None

    def ok(r):
        nonlocal e
        if e is None:  # checked on the first call, as verify_plan checks it
            e = positive("eps", plan.eps if eps is None else eps)
        return _verify(lib, plan, e, 0, False, r, False, None, bud, walks, verdict_only=True).correct

    if not ok(0.0):
        return 0.0
    return _largest_passing(ok, 0.0, PI / 2, rel, bud, "rotation tolerance (bisection step)")


def _noise_free_length(root: GraspNode, s: int, tf) -> int:
    node, k = root, 1
    while True:
        node = node.choose(float(tf.step_diameters[s]))
        if isinstance(node, Leaf):
            return k
        s = int(tf.step_index(float(tf.fixed_points[s]) + node.grasp))
        k += 1


def _check_shared(lib, index, shared, eps, rep, fail_cls, max_failures):
    for leaf in shared:
        for i, a in enumerate(leaf):
            for b in leaf[i + 1:]:
                if not _sigma_equivalent_somewhere(lib, index[a], index[b], 2 * eps):
                    rep.correct = False
                    rep.n_failures += 1
                    if len(rep.failures) < max_failures:
                        rep.failures.append(fail_cls(a, (0.0, PI), (), leaf,
                                                     f"leaf names {a!r} and {b!r}, which are not sigma-equivalent"))


def _sigma_equivalent_somewhere(lib: PartLibrary, pa: int, pb: int, threshold: float) -> bool:
    ta, tb = lib.transfer[pa], lib.transfer[pb]
    if _partial_plateau(ta) or _partial_plateau(tb):  # continua of stable orientations: searched by shift
        return sigma_equivalent(ta, tb, threshold)
    if not isinstance(lib, PartLibrary):  # the two parts alone have finite states: the library's own test
        two = PartLibrary([(lib.names[pa], lib.polygons[pa]), (lib.names[pb], lib.polygons[pb])])
        return _sigma_equivalent_somewhere(two, 0, 1, threshold)
    va = range(lib.offsets[pa], lib.offsets[pa] + lib.transfer[pa].n_steps)
    vb = range(lib.offsets[pb], lib.offsets[pb] + lib.transfer[pb].n_steps)
    return any(not lib.resolving_set(u, v, threshold) for u in va for v in vb
               if abs(lib.diameters[u] - lib.diameters[v]) <= threshold)


def noise_tolerance(parts, plan: Plan, rel: float = NOISE_RESOLUTION, time_limit: float | None = None,
                    budget: Budget | None = None) -> float:
    """Largest sensor error bound under which the plan is still correct.

    Correctness is monotone in eps (a larger bound only adds branches), so
    bisection on :func:`verify_plan` finds it to ``rel`` times the plan's eps;
    returns 0.0 when the plan fails already at ``rel`` times its eps.
    ``time_limit`` / ``budget`` as in :func:`verify_plan`.
    """
    instance("plan", plan, Plan)
    rel = positive("rel", rel)
    lib = parts if isinstance(parts, (PartLibrary, _PlateauLibrary)) else _library(parts)
    bud = as_budget(budget, time_limit, "verify time limit")

    walks = _Walks(lib)

    def ok(e):
        # Probes up to the part's size, which may pass checks.LARGEST (or sit below checks.SMALLEST):
        # _verify takes any positive eps, and plan and rel were checked above.
        return _verify(lib, plan, e, 0, False, 0.0, False, None, bud, walks, verdict_only=True).correct

    eps = positive("the plan's eps", plan.eps)
    tiny = eps * rel
    if not tiny > 0:  # also the bisection's resolution: it must not underflow to 0
        raise InvalidInputError(f"rel * the plan's eps = {tiny!r} underflows: too small to bisect with")
    if not ok(tiny):
        return 0.0
    return _largest_passing(ok, tiny, lib.scale, rel * eps, bud, "noise tolerance (bisection step)")
