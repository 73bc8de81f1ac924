"""Reading cells and cuts of SUBOPTIMAL's package variant (Rao & Goldberg, 3.5.1).

When no grasp splits a set of hypotheses into groups more than ``2 eps``
apart (a chain of close diameters), the planner splits it into *overlapping*
sets: a reading ``D + noise`` with ``|noise| <= eps`` is consistent with
every hypothesis whose interval ``[d - eps, d + eps]`` meets the reading's
cell. :func:`cell_children` uses the cells around the distinct diameters,
:func:`cut_split` cells bounded by cuts between the intervals' ends.

The grasp choice only asks how large the largest child would be;
:func:`largest_cell` and :func:`cut_labels` plus :func:`largest_cut_child`
answer that with the same float operations as the full splits, in counts
instead of lists (the full children are built only for the grasp placed).
"""

from __future__ import annotations

import math
from bisect import bisect_left, bisect_right

import numpy as np

from shapediam.recognition.graph import distinct_values
from shapediam.tolerance import length_tol

__all__ = ["column_sets", "cell_children", "largest_cell", "cut_split", "cut_labels", "largest_cut_child"]

# With a single cut any label below it works (two cells, the midpoint of the
# two labels is the cut); this relative offset only keeps the label clear of
# the cut by far more than the length tolerance. Not a tolerance.
_LONE_LABEL_OFFSET = 1e-3


def column_sets(tab: np.ndarray) -> tuple[np.ndarray, list[np.ndarray]]:
    """Columns of ``tab`` grouped by the set of values they hold.

    ``tab`` is ``(r, c)`` non-negative ints (targets of r hypotheses at c
    atoms). Returns ``(label, sets)``: ``label[k]`` names column k's group
    and ``sets[label[k]]`` is ``np.unique(tab[:, k])``. Columns with one set
    of targets lead to one set of diameters, so per-set tests run once.
    """
    srt = np.sort(tab, axis=0)
    dup = np.zeros(srt.shape, bool)
    dup[1:] = srt[1:] == srt[:-1]
    # Repeats pushed to the end: equal sets give equal columns.
    canon = np.sort(np.where(dup, srt.max(initial=0) + 1, srt), axis=0)
    order = np.lexsort(canon[::-1])
    B = canon[:, order]
    new = np.ones(tab.shape[1], bool)
    new[1:] = (B[:, 1:] != B[:, :-1]).any(axis=0)
    label = np.empty(tab.shape[1], int)
    label[order] = np.cumsum(new) - 1
    count = (~dup).sum(axis=0)
    sets = [canon[:count[k], k] for k in order[new]]
    return label, sets


def _cell_bounds(values: np.ndarray, eps: float, scale: float):
    # Labels are distinct_values(values, scale): sorted, a value kept when it
    # is more than the length tolerance above the last kept one. With no
    # near-duplicates (the usual case) that is the sorted values themselves:
    # the same subtractions and comparisons, without the Python loop.
    srt = np.sort(values)
    if len(srt) < 2 or (np.diff(srt) > length_tol(scale)).all():
        labels = srt
    else:
        labels = np.array(distinct_values(values, scale))
    mids = (labels[:-1] + labels[1:]) / 2
    lo = np.searchsorted(mids, values - eps, side="left")
    hi = np.searchsorted(mids, values + eps, side="right")
    return labels, lo, hi


def cell_children(values, eps: float, scale: float):
    """Branch diameters = the distinct values; children = hypotheses each cell admits.

    A reading nearest to label ``L_i`` lies in the closed cell between the
    midpoints to its neighbours; a hypothesis with diameter d can give it when
    ``[d - eps, d + eps]`` meets the cell. Returns ``(labels, children)``,
    ``children[i]`` indexing ``values`` (``values`` is ``(k,)``).
    """
    values = np.asarray(values, float)
    labels, lo, hi = _cell_bounds(values, eps, scale)
    children: list[list[int]] = [[] for _ in labels]
    for i, (a, b) in enumerate(zip(lo.tolist(), hi.tolist())):
        for c in range(a, b + 1):
            children[c].append(i)
    return labels.tolist(), children


def _floats(values) -> list[float]:
    if isinstance(values, np.ndarray):
        return np.asarray(values, float).tolist()
    return [float(v) for v in values]


# The planner asks these two for thousands of small sets per plan: in plain
# Python floats (the same IEEE operations numpy does, bisect for its
# searchsorted), which beats numpy's per-call cost at these sizes.
def _largest_of_ranges(lo: list[int], hi: list[int], cells: int) -> int:
    # Item i lies in cells lo[i] ... hi[i]: a difference array of the counts.
    diff = [0] * (cells + 1)
    for a, b in zip(lo, hi):
        diff[a] += 1
        diff[b + 1] -= 1
    best = run = 0
    for d in diff[:cells]:
        run += d
        if run > best:
            best = run
    return best


def largest_cell(values, eps: float, scale: float, tol: float | None = None) -> int:
    """``max(len(c) for c in cell_children(values, eps, scale)[1])``, by counting.

    ``values`` is ``(k,)``. Hypothesis i lies in the cells ``lo_i ... hi_i``
    (the searches of :func:`cell_children`); a difference array gives every
    cell's size. ``tol``: ``length_tol(scale)``, when the caller has it.
    """
    vals = _floats(values)
    if tol is None:
        tol = length_tol(scale)
    labels: list[float] = []
    for x in sorted(vals):  # distinct_values
        if not labels or x - labels[-1] > tol:
            labels.append(x)
    mids = [(a + b) / 2 for a, b in zip(labels[:-1], labels[1:])]
    lo = [bisect_left(mids, v - eps) for v in vals]
    hi = [bisect_right(mids, v + eps) for v in vals]
    return _largest_of_ranges(lo, hi, len(labels))


def cut_labels(values, eps: float):
    """The cuts and branch diameters of :func:`cut_split`, without its children.

    Returns ``(labels, cuts)`` (lists of floats) or None when no cut can be
    realised; ``values`` is ``(k,)``.
    """
    vals = _floats(values)
    ends = sorted({v - eps for v in vals} | {v + eps for v in vals})  # np.unique of both ends
    if len(ends) < 2:
        return None
    cuts, labels = _fit_cuts([(a + b) / 2 for a, b in zip(ends[:-1], ends[1:])])
    if not cuts:
        return None
    return labels, cuts


def _cut_meets(values: np.ndarray, eps: float, cuts) -> np.ndarray:
    # (cells, k): does hypothesis i's interval meet cell j = [c_{j-1}, c_j].
    bounds = np.array([-math.inf] + list(cuts) + [math.inf])
    return ((values + eps)[None, :] >= bounds[:-1, None]) & ((values - eps)[None, :] <= bounds[1:, None])


def cut_split(values, eps: float):
    """Branch diameters whose reading cells split hypotheses that chain together.

    When "confusable" (diameters within 2 eps) is not transitive, groups of a
    partition cannot separate, but overlapping sets can: a reading in the
    cell ``[c_{i-1}, c_i]`` is consistent with every hypothesis whose interval
    ``[d - eps, d + eps]`` meets it. Cuts are tried, left to right, at the
    middle of every gap between consecutive interval ends, kept when some
    branch diameters ``L_0 < c_1 < L_1 < ...`` with ``(L_{i-1} + L_i) / 2 =
    c_i`` realise them (so the nearest-branch rule reproduces the cells).

    Returns
    -------
    (labels, children) or None; ``children[i]`` indexes ``values``.
    """
    values = np.asarray(values, float)
    fit = cut_labels(values, eps)
    if fit is None:
        return None
    labels, cuts = fit
    return labels, [np.flatnonzero(row).tolist() for row in _cut_meets(values, eps, cuts)]


def largest_cut_child(values, eps: float, fit) -> int:
    """Size of the largest child of :func:`cut_split` given its ``cut_labels`` ``fit``.

    Hypothesis i meets the cells ``j`` with ``c_{j-1} <= d_i + eps`` and
    ``d_i - eps <= c_j`` (the comparisons of :func:`cut_split`): the cells
    ``bisect_left(cuts, d_i - eps) ... bisect_right(cuts, d_i + eps)``.
    """
    cuts = fit[1]
    vals = _floats(values)
    lo = [bisect_left(cuts, v - eps) for v in vals]
    hi = [bisect_right(cuts, v + eps) for v in vals]
    return _largest_of_ranges(lo, hi, len(cuts) + 1)


def _fit_cuts(candidates) -> tuple[list[float], list[float] | None]:
    """Cuts accepted left to right, each kept when labels still realise them all.

    Labels ``L_i`` with midpoints exactly at the cuts: ``L_i = s_i L_0 + k_i``
    with alternating ``s_i``; each condition ``c_i < L_i < c_{i+1}`` bounds
    ``L_0``, and any ``L_0`` inside all bounds works. Appending a cut changes
    only the last two bounds, so the bounds of the earlier cuts are kept
    (the same float operations in the same order as recomputing them all,
    so the same labels), and a trial costs one pass over the labels.
    Returns ``(cuts, labels)``; labels is None when no cut was kept.
    """
    # Written out with the builtins' semantics (min(a, b) is b only when
    # b < a, max(a, b) is b only when b > a): this loop runs for every gap
    # of every set the planner tests, and the call overhead dominated it.
    inf = math.inf
    cuts: list[float] = []
    labels = None
    lo_p, hi_p = -inf, inf  # bounds of all cuts but the last
    s_p, k_p = 1.0, 0.0  # s_i, k_i of the last cut
    for c in candidates:
        if cuts:
            s, k = s_p, k_p
            a, b = (cuts[-1] - k) / s, (c - k) / s
            a, b = (b if b < a else a), (b if b > a else a)
            lo = a if a > lo_p else lo_p
            hi = b if b < hi_p else hi_p
        else:
            lo, hi, s, k = -inf, c, 1.0, 0.0
        pre_lo, pre_hi = lo, hi
        s, k = -s, 2 * c - k
        a, b = (c - k) / s, (inf - k) / s
        a, b = (b if b < a else a), (b if b > a else a)
        if a > lo:
            lo = a
        if b < hi:
            hi = b
        if not lo < hi:
            continue
        # Keep L_0 well inside its bounds so each label is clear of its cuts.
        if lo > -inf:  # finite: lo is never +inf or NaN here
            L0 = (lo + hi) / 2
        else:  # only one cut: any label below it, at a sensible distance
            ah = abs(hi)
            L0 = hi - (ah if ah > 1.0 else 1.0) * _LONE_LABEL_OFFSET
        if labels is not None and labels[0] == L0:
            # Same L_0: the same recurrence gives the accepted labels, all checked.
            trial, prev, ok = labels[:], labels[-1], True
        else:
            trial = [L0]
            prev = L0
            ok = True
            for x in cuts:
                nl = 2 * x - prev
                if not prev < x < nl:
                    ok = False
                    break
                trial.append(nl)
                prev = nl
        if ok:
            nl = 2 * c - prev
            ok = prev < c < nl
        if not ok:
            continue
        trial.append(nl)
        cuts.append(c)
        labels = trial
        lo_p, hi_p, s_p, k_p = pre_lo, pre_hi, s, k
    return cuts, labels
