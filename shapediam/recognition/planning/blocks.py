"""Blocks of equivalent hypotheses, and the pair analysis run on them.

The separation depth of two hypotheses (Rao & Goldberg 3.2 extended to grasp
sequences: the fewest grasps after which their readings cannot be confused)
is a shortest path in the graph of hypothesis pairs, one edge per grasp-angle
cell. Computed densely that is an ``(n, n, G)`` table: for a regular 1000-gon
in a part set, 1500 hypotheses and 1500 cells, tens of gigabytes. But the
readings of such a part coincide in every orientation, and every grasp
permutes its orientations: its hypotheses are interchangeable. This module
finds that structure in any part set -- the coarsest partition of
hypotheses that the grasp dynamics respects (:func:`hypothesis_blocks`,
partition refinement to the coarsest bisimulation) -- and runs the pair
analysis on blocks (:func:`pair_analysis`), with equal cell columns merged
and the gathers done in chunks. The result is the dense iteration's, entry
for entry (``tests/recognition/test_optimal.py`` compares them).
"""

from __future__ import annotations

import numpy as np

__all__ = ["row_ids", "hypothesis_blocks", "pair_analysis", "pair_bytes", "CHUNK", "UNREACHABLE",
           "one_grasp_table", "one_grasp_bytes", "unresolvable_in_one"]

UNREACHABLE = np.iinfo(np.int32).max // 2
CHUNK = 1 << 22  # entries per gather of the pair analysis: a few tens of MB at a time
ONE_GRASP_MAX_BYTES = 32 << 20  # the one-grasp table is a shortcut: never worth more than this


def row_ids(M) -> np.ndarray:
    """``(n,)`` int: equal rows of ``M`` (``(n, w)`` integers) get equal ids, in ``0 .. k-1``.

    Rows are hashed to one 64-bit number (a fixed odd multiplier per column,
    wrapping arithmetic), so the cost is one pass over ``M`` instead of the
    lexicographic sort of ``np.unique(axis=0)``; the ids are then checked
    against the rows themselves, and a hash collision falls back to the sort.
    """
    M = np.ascontiguousarray(M).astype(np.uint64, copy=False)
    w = M.shape[1]
    with np.errstate(over="ignore"):
        coef = (np.arange(1, w + 1, dtype=np.uint64) * np.uint64(0x9E3779B97F4A7C15)) | np.uint64(1)
        h = (M * coef).sum(axis=1, dtype=np.uint64) ^ (M * (coef * coef)).sum(axis=1, dtype=np.uint64) >> np.uint64(7)
    _, first, ids = np.unique(h, return_index=True, return_inverse=True)
    ids = np.asarray(ids).reshape(-1)
    if not np.array_equal(M, M[first[ids]]):  # pragma: no cover - a 64-bit collision
        _, ids = np.unique(M, axis=0, return_inverse=True)
        ids = np.asarray(ids).reshape(-1)
    return ids


def hypothesis_blocks(space) -> np.ndarray:
    """``(n,)`` int: the coarsest partition of hypotheses that every grasp respects.

    Two hypotheses share a block when they belong to one part, are
    confusable with exactly the same hypotheses, and for every grasp-angle
    cell move into one block (partition refinement to the coarsest
    bisimulation of the grasp dynamics). Hypotheses of a block have equal
    separation depths to every other hypothesis, so the pair analysis runs
    on blocks: the n stable orientations of a regular n-gon, say, whose
    readings always coincide, form one block.
    """
    ids = row_ids(np.column_stack([space.part, np.packbits(space.confusable_now, axis=1)]))
    nb = int(ids.max()) + 1
    if nb == space.n:
        return ids
    table = space.move_table
    budget = getattr(space, "budget", None)
    while True:
        if budget is not None:
            budget.tick(nb, space.n, "planning (optimal: blocks of equivalent hypotheses)")
        new = row_ids(np.column_stack([ids, ids[table]]))
        nn = int(new.max()) + 1
        ids = new
        if nn == nb or nn == space.n:
            return ids
        nb = nn


def pair_analysis(space):
    """Separation depths and one-grasp separations, on blocks, expanded to hypotheses.

    Returns ``(depth, one)``: ``(n, n)`` int and bool (see
    :attr:`HypothesisSpace.separation_depth`; ``one[a, b]``: some single grasp makes the
    moved diameters of a and b differ by more than ``2 eps``).
    """
    n = space.n
    same = space.part[:, None] == space.part[None, :]
    if not space._dynamic:
        depth = np.where(same, 0, UNREACHABLE).astype(np.int64)
        return depth, np.zeros((n, n), bool)
    ids = hypothesis_blocks(space)
    B = int(ids.max()) + 1
    reps = np.zeros(B, np.int64)
    reps[ids[::-1]] = np.arange(n)[::-1]  # first hypothesis of each block
    Q = np.unique(ids[space.move_table[reps]], axis=1)  # (B, G'): equal cell columns once
    G = Q.shape[1]
    conf = space.confusable_now[np.ix_(reps, reps)]
    qsame = same[np.ix_(reps, reps)]
    budget = getattr(space, "budget", None)
    if budget is not None:
        budget.reserve(pair_bytes(B, G), f"the optimal planner's pair tables ({B} blocks of "
                       f"hypotheses, {G} distinct grasp effects)")
    step = max(1, CHUNK // max(1, B * G))
    one = np.zeros((B, B), bool)
    for a0 in range(0, B, step):
        if budget is not None:
            budget.tick(a0, B, "planning (optimal: one-grasp separations)")
        one[a0:a0 + step] = np.any(conf[Q[a0:a0 + step, None, :], Q[None, :, :]], axis=2)
    one &= ~qsame
    dist = np.full((B, B), UNREACHABLE, np.int64)
    dist[qsame] = 0
    dist[one] = 1
    # the rest are separated, if ever, only by moving: shortest path to a one-grasp pair
    pa, pb = np.nonzero(dist == UNREACHABLE)
    step = max(1, CHUNK // max(1, G))
    for it in range(B * B):
        if budget is not None:
            budget.tick(it, None, "planning (optimal: separation depths, iterations)")
        if len(pa) == 0:
            break
        cand = np.empty(len(pa), np.int64)
        for i0 in range(0, len(pa), step):
            sl = slice(i0, i0 + step)
            cand[sl] = 1 + dist[Q[pa[sl]], Q[pb[sl]]].min(axis=1)
        cand = np.minimum(cand, UNREACHABLE)
        better = cand < dist[pa, pb]
        if not better.any():
            break
        dist[pa[better], pb[better]] = cand[better]
        pa, pb = pa[~better], pb[~better]
    ix = np.ix_(ids, ids)
    return dist[ix], one[ix]


def pair_bytes(B: int, G: int) -> int:
    """Peak bytes of the pair analysis on ``B`` blocks and ``G`` cells: the
    ``(B, B)`` tables and one chunk of gathers (at most ``CHUNK`` entries)."""
    return 40 * B * B + 17 * min(B * B * G, CHUNK + B * G)


def one_grasp_bytes(space) -> int:
    """Bytes of :func:`one_grasp_table` (0 when it is not built): ``n^2 ceil(G / 8)``
    plus one chunk of 64 cells as bools while it is built."""
    n, G = space.n, len(space._cell_bounds)
    size = n * n * ((G + 7) // 8)
    if size > ONE_GRASP_MAX_BYTES or not space._dynamic or not _windows_are_pairwise(space):
        return 0
    return size + n * n * 64


def _windows_are_pairwise(space) -> bool:
    """True when whether two hypotheses share a reading window does not depend on the rest of the set.

    :func:`~.hypotheses.reading_windows` merges diameters within ``tol`` of the previous
    one present, so in general the classes depend on the whole set. Not when the
    distinct diameters fall into clusters (consecutive gaps at most ``tol``) each
    at most ``tol`` wide, every hypothesis's class (``gt`` of
    :attr:`HypothesisSpace._reading_index`) is the last entry of its cluster, and
    every cluster's window end ``g2`` is one cluster's last entry, the same for all
    its entries: then any present entry of a cluster stands for it, and two
    hypotheses of diameter ranks ``i <= j`` share a window iff ``j <= g2[i]``.
    """
    U, urank, gt, g2, prefix, e = space._reading_index
    new = np.concatenate([[True], np.diff(U) > space.tol])
    cid = np.cumsum(new) - 1
    first = np.flatnonzero(new)
    last = np.append(first[1:] - 1, len(U) - 1)
    if np.any(U[last] - U[first] > space.tol) or not np.array_equal(gt, last[cid[urank]]):
        return False
    return bool(np.array_equal(g2[first], g2[last]) and np.array_equal(g2[first], last[cid[g2[first]]]))


def one_grasp_table(space):
    """``(n, n, ceil(G / 8))`` uint8 bitsets, or None: bit ``c`` of ``[a, b]`` is set when after
    a grasp in cell ``c`` hypotheses a and b still have to be told apart and share a reading window.

    A state ``S`` is resolved by a grasp in cell ``c`` (every reading window of the moved set
    is a leaf, :attr:`HypothesisSpace.must_separate`) iff no pair of ``S`` has bit ``c`` set.
    That is exact when sharing a window is a property of the pair (:func:`_windows_are_pairwise`:
    windows being maximal runs of sorted diameters at most ``2 (eps + tol)`` wide, two moved
    hypotheses with diameter ranks ``i <= j`` then share one iff ``j <= g2[i]``, the last rank
    within ``2 (eps + tol)`` above ``i`` -- the comparison the windows are built from). None when that fails, when
    nothing is ever separated, or beyond ``ONE_GRASP_MAX_BYTES``. Padding bits past ``G`` are set.
    """
    if not one_grasp_bytes(space):
        return None
    U, urank, gt, g2, prefix, e = space._reading_index
    lo = np.minimum(urank[:, None], urank[None, :])
    hi = np.maximum(urank[:, None], urank[None, :])
    bad = space.must_separate & (hi <= g2[lo])  # (n, n): the moved pair keeps the state unresolved
    T = space.move_table
    n, G = T.shape
    nb = (G + 7) // 8
    out = np.empty((n, n, nb), np.uint8)
    for c0 in range(0, G, 64):
        Tc = T[:, c0:c0 + 64]
        out[:, :, c0 // 8:(c0 + Tc.shape[1] + 7) // 8] = np.packbits(bad[Tc[:, None, :], Tc[None, :, :]], axis=2,
                                                                    bitorder="little")
    if G % 8:
        out[:, :, -1] |= np.uint8((0xFF << (G % 8)) & 0xFF)
    return out


def unresolvable_in_one(space, table, hyps) -> bool:
    """True when no single grasp resolves ``hyps`` (``(k,)`` int), by ``table`` of
    :func:`one_grasp_table`: every cell has a pair of ``hyps`` that shares a window and must be
    told apart. (False: some cell may resolve it; the grasps' runs and margins decide.)"""
    ms = space.must_separate[np.ix_(hyps, hyps)]
    ia, ib = np.nonzero(np.triu(ms))
    if len(ia) == 0:
        return False
    acc = np.bitwise_or.reduce(table[hyps[ia], hyps[ib]], axis=0)
    return bool(np.all(acc == 0xFF))
