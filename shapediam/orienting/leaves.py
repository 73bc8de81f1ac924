"""Recognise, then orient: the orientations a part can have at each leaf of a grasp plan.

A grasp plan (``docs/formats.md``, "Plan file") meets the part at an unknown
orientation, then rotates, squeezes and reads; at a leaf the part is
identified and lies at one of the stable orientations consistent with the
readings. This module walks a plan tree exactly (:class:`ExactSqueeze`) with
the verifier's reading model -- a reading is the diameter at the part's
stable orientation within ``eps``, the branch is the nearest diameter, a
grasp within ``ANGLE_TOL`` of a step boundary may go to either step -- and
collects, per leaf (numbered depth first, as the plan file lists them) and
per part, the orientations the part can have there. From such a set
:func:`shapediam.orienting.squeeze_plans.orient_from` plans the shortest
squeeze sequence to one orientation: shorter than orienting from scratch,
since the set is a subset of the stable orientations.

Generalized parts (issue 12): a part without plateaus is walked as a
polygon; a part with a *partial* plateau (a circular sector) rests, squeezed
on its plateau, at a continuum of orientations, so its set at a leaf is a
finite union of closed intervals (:func:`leaf_intervals`, the verifier's set
walk of :mod:`shapediam.recognition.intervals`), and Goldberg's backward
chaining on steps and identity pieces
(:func:`shapediam.orienting.plateaus.plateau_plan`, what ``shapediam orient``
runs for such parts) orients it from that set; :func:`check_orient` checks
every sequence exactly. A curve of constant width cannot be oriented by
squeezing at all (:class:`~shapediam.orienting.squeeze_plans.NotOrientableError`,
naming the part).

Nodes are read by duck typing (``branches``/``grasp`` or ``parts``), so the
module imports nothing above it in the package at import time (the set walk
and the checks import :mod:`shapediam.recognition` modules when called).
"""

from __future__ import annotations

import math
from fractions import Fraction

from shapediam.tolerance import ANGLE_TOL
from shapediam.orienting.verify import ExactSqueeze

__all__ = ["leaf_orientations", "leaf_intervals", "iter_leaves", "orient_leaves", "with_orient", "has_orient",
           "check_orient"]

PI = math.pi


def _kind(tf) -> str:
    """``"steps"`` (a polygon, or an arc part without plateaus), ``"plateaus"`` or ``"constant"``."""
    return getattr(tf, "kind", "steps")


def iter_leaves(node):
    """Leaves depth first, branch order, repeats included (the plan file's order)."""
    if not hasattr(node, "branches"):
        yield node
        return
    for _, child in node.branches:
        yield from iter_leaves(child)


def _leaf_numbers(root) -> dict:
    """Depth-first index of each leaf position, keyed by the path of branch indices."""
    out = {}

    def go(node, path):
        if not hasattr(node, "branches"):
            out[path] = len(out)
            return
        for i, (_, child) in enumerate(node.branches):
            go(child, path + (i,))

    go(root, ())
    return out


def _branches(node, diameter: float, eps: float) -> list[int]:
    # The verifier's rule (shapediam.recognition.verify.reading_branches): the nearest branch diameter, the
    # first of equal ones; branch v owns the closed cell between the midpoints to its neighbours.
    first: dict[float, int] = {}
    for i, (v, _) in enumerate(node.branches):
        first.setdefault(float(v), i)
    uniq = sorted(first)
    lo, hi = diameter - eps, diameter + eps
    out = []
    for k, v in enumerate(uniq):
        left = -math.inf if k == 0 else (uniq[k - 1] + v) / 2
        right = math.inf if k == len(uniq) - 1 else (v + uniq[k + 1]) / 2
        if hi >= left and lo <= right:
            out.append(first[v])
    return sorted(out)


def leaf_orientations(tfs: dict, root, eps: float) -> dict:
    """Orientations each part can have at each leaf it reaches.

    Parameters
    ----------
    tfs : dict
        Part name -> TransferFunction.
    root : GraspNode or Leaf
    eps : float
        The sensor error bound of the readings.

    Returns
    -------
    dict
        ``(leaf number, part) -> set of float`` for each part named by the
        leaf and reaching it (a root leaf: the stable orientations after one
        blind squeeze are not known, so the set is None).
    """
    numbers = _leaf_numbers(root)
    out: dict = {}
    tie = Fraction(ANGLE_TOL)
    for name, tf in tfs.items():
        ex = ExactSqueeze(tf)
        dz = {Fraction(float(z)): float(d) for z, d in zip(tf.fixed_points, tf.step_diameters)}
        if not hasattr(root, "branches"):
            if name in root.parts:
                out[(0, name)] = None
            continue
        seen = set()

        def walk(node, path, S):
            if not hasattr(node, "branches"):
                if name in node.parts:
                    out.setdefault((numbers[path], name), set()).update(float(s) for s in S)
                return
            groups: dict[int, set] = {}
            for s in S:
                for i in _branches(node, dz[s], eps):
                    groups.setdefault(i, set()).add(s)
            for i, G in sorted(groups.items()):
                child = node.branches[i][1]
                if hasattr(child, "branches"):
                    X = Fraction(float(child.grasp))
                    nxt = set()
                    for s in G:
                        nxt |= ex.touched(s + X, tie)[0]
                    G = nxt
                key = (path + (i,), frozenset(G))
                if key in seen:
                    continue
                seen.add(key)
                walk(child, path + (i,), G)

        # The first grasp meets the part anywhere: it is at one of its fixed points after it.
        walk(root, (), set(ex.z))
    return out


def leaf_intervals(tfs: dict, root, eps: float) -> dict:
    """Orientation sets each part with a partial plateau can have at each leaf it reaches.

    The walk of :func:`shapediam.recognition.verify._plateau_walk` (the
    verifier's, so the two agree): the first squeeze sends the unknown
    orientation to every piece's image (a resting point, or the closed
    plateau itself), each later grasp rotates the set and squeezes it
    (:func:`shapediam.recognition.intervals.grasp`, pieces within
    ``ANGLE_TOL`` of an end met on both sides), each image reads one diameter,
    branched on as :func:`leaf_orientations` does.

    Parameters
    ----------
    tfs : dict
        Part name -> ArcTransferFunction (any kind but ``"constant"``).
    root : GraspNode or Leaf
    eps : float

    Returns
    -------
    dict
        ``(leaf number, part) -> list of (lo, hi)``, sorted closed intervals
        (``lo`` in ``[0, pi)``, ``hi`` may pass pi; a point is ``(x, x)``);
        None at a root leaf (no squeeze made).
    """
    import numpy as np

    from shapediam.recognition.intervals import Atom, grasp, pieces

    numbers = _leaf_numbers(root)
    out: dict = {}
    for name, tf in tfs.items():
        if not hasattr(root, "branches"):
            if name in root.parts:
                out[(0, name)] = None
            continue
        seen: set = set()

        def after(node, path, atom, D):
            for i in _branches(node, D, eps):
                child, here = node.branches[i][1], path + (i,)
                key = (here, atom.lo, atom.hi)
                if key in seen:
                    continue
                seen.add(key)
                if not hasattr(child, "branches"):
                    if name in child.parts:
                        out.setdefault((numbers[here], name), set()).add((atom.lo, atom.hi))
                    continue
                for a2, D2 in grasp([tf], [atom], float(child.grasp)):
                    after(child, here, a2, D2)

        s, flat, z, r = pieces(tf)
        e = np.append(s[1:], s[0] + PI)
        for a, b, f, zz, rr in zip(s, e, flat, z, r):
            after(root, (), Atom(0, float(a), float(b)) if f else Atom(0, float(zz), float(zz)), float(rr))
    return {k: None if v is None else sorted(v) for k, v in out.items()}


def _orientable(tfs: dict) -> None:
    """Refuse a curve of constant width, naming it: no squeeze plan orients it (Gamma is the identity)."""
    from shapediam.orienting.squeeze_plans import NotOrientableError

    for name, tf in tfs.items():
        if _kind(tf) == "constant":
            raise NotOrientableError(f"part {name!r} cannot be oriented: it has constant width, so squeezed it "
                                     "rests at any of a continuum of orientations (its diameter function is one "
                                     "plateau, a squeeze never turns it); no squeeze plan orients it")


def _points(S) -> tuple | None:
    """The set as orientations when every interval is one (to ANGLE_TOL), else None."""
    if all(hi - lo <= ANGLE_TOL for lo, hi in S):
        return tuple(sorted({float(lo) for lo, _ in S}))
    return None


def orient_leaves(tfs: dict, plan, budget=None) -> list[dict]:
    """The squeeze sequence of every part at every leaf, depth first (what :func:`with_orient` attaches).

    Parameters
    ----------
    tfs : dict
        Part name -> TransferFunction (a generalized part's ArcTransferFunction too).
    plan : Plan

    Returns
    -------
    list of dict
        One ``{"leaf": i, "parts": [...], "sequences": [...]}`` per leaf (depth
        first); a sequence is ``{"part", "from", "rotations", "final",
        "period", "squeezes", "scratch_squeezes"}``: the rotation before each
        squeeze, from the orientations ``from`` the part can have at the leaf
        (a root leaf, where no squeeze was made: one blind squeeze first, its
        rotation 0). A part with a partial plateau whose set there is not
        finitely many points has ``from`` None and ``intervals`` (its closed
        intervals, ``[[lo, hi], ...]``), the set its sequence starts from.

    Raises
    ------
    NotOrientableError
        A part of constant width (named in the message).
    """
    from shapediam.orienting.plateaus import piece_model, plateau_plan
    from shapediam.orienting.squeeze_plans import orient_from, orienting_plan, squeeze_model

    _orientable(tfs)
    plain = {n: tf for n, tf in tfs.items() if _kind(tf) != "plateaus"}
    flat = {n: tf for n, tf in tfs.items() if _kind(tf) == "plateaus"}
    reach = leaf_orientations(plain, plan.root, plan.eps)
    reach.update(leaf_intervals(flat, plan.root, plan.eps))
    models = {n: squeeze_model(tf) for n, tf in plain.items()}
    models.update((n, piece_model(tf)) for n, tf in flat.items())
    scratch = {n: orienting_plan(models[n] if n in plain else tfs[n], budget) for n in tfs}
    out = []
    for i, leaf in enumerate(iter_leaves(plan.root)):
        seqs = []
        for name in leaf.parts:
            if (i, name) not in reach:
                continue
            S = reach[(i, name)]
            if budget is not None:
                budget.tick(i + 1, None, "orienting the leaves")
            if S is None:
                p = scratch[name]
                rot, frm, final, period = [0.0] + list(p.rotations), None, p.final, p.period
            elif name in flat:
                # Goldberg's chaining on the leaf's own intervals (plateau_plan takes unions of closed intervals):
                # never longer than from scratch, since the set lies in what a blind squeeze leaves.
                rot, final, _ = plateau_plan(models[name], [(float(lo), float(hi)) for lo, hi in S])
                frm, period = _points(S), models[name].period
                frm = None if frm is None else list(frm)
            else:
                p = orient_from(models[name], sorted(S), budget)
                rot, frm, final, period = list(p.rotations), sorted(S), p.final, p.period
            seq = {"part": name, "from": frm, "rotations": [float(x) for x in rot], "final": final,
                   "period": period, "squeezes": len(rot), "scratch_squeezes": scratch[name].squeezes}
            if name in flat and S is not None and frm is None:
                seq["intervals"] = [[float(lo), float(hi)] for lo, hi in S]
            seqs.append(seq)
        out.append({"leaf": i, "parts": list(leaf.parts), "sequences": seqs})
    return out


def with_orient(tfs: dict, plan, budget=None):
    """``plan`` with each leaf's ``orient`` sequences attached (``shapediam plan --orient``).

    Parameters
    ----------
    tfs : dict
        Part name -> TransferFunction.
    plan : Plan

    Returns
    -------
    Plan
        The same tree, every leaf reached by a part carrying one
        :class:`shapediam.recognition.plan.LeafOrient` per such part (a leaf appearing
        at several positions gets the sequences of each position); a root
        leaf's sequence has no ``start`` (its first squeeze is blind).
    """
    from dataclasses import replace

    from shapediam.recognition.plan import GraspNode, Leaf, LeafOrient

    entries = orient_leaves(tfs, plan, budget)
    intern: dict = {}
    count = [0]

    def build(node):
        if not hasattr(node, "branches"):
            ent = entries[count[0]]
            count[0] += 1
            seqs = tuple(LeafOrient(q["part"], tuple(q["rotations"]), q["final"], q["period"], q["squeezes"],
                                    None if q["from"] is None else tuple(q["from"]), q["scratch_squeezes"])
                         for q in ent["sequences"])
            new = Leaf(node.parts, node.orientations, seqs)
        else:
            new = GraspNode(node.grasp, tuple((d, build(c)) for d, c in node.branches))
        return intern.setdefault(new, new)

    return replace(plan, root=build(plan.root))


def has_orient(root) -> bool:
    """Whether any leaf of the tree carries ``orient`` sequences."""
    return any(getattr(leaf, "orient", None) is not None for leaf in iter_leaves(root))


def _exact_from(tf, rotations, final: float, period: float, intervals) -> bool:
    """Do the rotations, run exactly (rationals) from every orientation in ``intervals``, end at ``final`` mod ``period``?

    :func:`shapediam.orienting.plateaus.verify_plateaus` on a start set that
    is a union of closed intervals (it takes points only): left-closed
    pieces, the same exact squeeze and end test.
    """
    from fractions import Fraction as F

    from shapediam.orienting.plateaus import _ExactPieces, _one_point, piece_model

    model = piece_model(tf)
    ex = _ExactPieces(tf)
    S = {(F(float(lo)), F(float(hi))) for lo, hi in intervals}
    for x in rotations:
        S = ex.squeeze(S, F(float(x)), F(0), False)
    return _one_point(S, final, period, model.q, ex.P)


def check_orient(parts, plan) -> dict:
    """Check a plan's leaf ``orient`` sequences for polygons and generalized parts (``shapediam verify``).

    Parts without a partial plateau are checked by
    :func:`shapediam.orienting.verify.check_plan_orient` (unchanged); a part
    with one is walked as sets (:func:`leaf_intervals`, recomputed from the
    plan, not read from the file) and its sequence at each leaf it reaches is
    run exactly from that whole set (:func:`_exact_from`; a root leaf: one
    blind squeeze, then the rest, by
    :func:`~shapediam.orienting.plateaus.verify_plateaus`).

    Parameters
    ----------
    parts : list of Part or (name, polygon) pairs
    plan : Plan

    Returns
    -------
    dict
        ``{"orient_correct": bool, "orient_failures": [str, ...]}``.
    """
    from shapediam.errors import InvalidInputError
    from shapediam.orienting.plateaus import piece_model, verify_plateaus
    from shapediam.orienting.verify import check_plan_orient
    from shapediam.recognition.squeeze import transfer_function

    if not has_orient(plan.root):
        raise InvalidInputError("the plan's leaves have no 'orient' sequences (write it with 'shapediam plan --orient')")
    named = [(getattr(p, "name", None) or p[0], getattr(p, "polygon", None) or p[1]) for p in parts]
    tfs = {n: transfer_function(P) for n, P in named}
    plain = [(n, P) for n, P in named if _kind(tfs[n]) != "plateaus"]
    flat = {n: tf for n, tf in tfs.items() if _kind(tf) == "plateaus"}
    out = check_plan_orient(plain, plan) if plain else {"orient_correct": True, "orient_failures": []}
    if not flat:
        return out
    listed = {(i, q.part): q for i, leaf in enumerate(iter_leaves(plan.root)) for q in leaf.orient or ()}
    failures = list(out["orient_failures"])
    for (leaf, name), S in sorted(leaf_intervals(flat, plan.root, plan.eps).items()):
        seq = listed.get((leaf, name))
        if seq is None:
            failures.append(f"leaf {leaf}: no orient sequence for part {name!r}")
            continue
        tf = flat[name]
        if S is None:  # a root leaf: the first squeeze is blind (its rotation is moot)
            ok = verify_plateaus(tf, list(seq.rotations)[1:], seq.final, seq.period, piece_model(tf).q,
                                 tolerance=False)[0]
        else:
            ok = _exact_from(tf, seq.rotations, seq.final, seq.period, S)
        if not ok:
            failures.append(f"leaf {leaf}: part {name!r} does not end at {seq.final!r} mod {seq.period!r} from "
                            f"its orientations there ({len(S) if S else 'every'} interval(s))")
    return {"orient_correct": not failures, "orient_failures": failures}
