"""The optimal planner's shortcuts (one-grasp table, bitmask bounds) change nothing but the time."""

import math

import numpy as np
import pytest

from shapediam import Part, Polygon
from shapediam.recognition.planning import blocks, optimal
from shapediam.recognition.planning.hypotheses import HypothesisSpace, coinciding_parts, reading_windows


def regular_polygon(n, r=1.0):
    a = 2 * math.pi * np.arange(n) / n
    return Polygon(np.column_stack([r * np.cos(a), r * np.sin(a)]))


def _resolved(sp, hyps):
    hyps = np.unique(hyps)
    return sp.is_resolved(hyps)


def _resolving_cells_by_windows(sp, hyps):
    """Per cell: every reading window of the moved set is a leaf (computed with reading_windows)."""
    out = []
    for c in range(sp.move_table.shape[1]):
        moved = np.unique(sp.move_table[hyps, c])
        wins, _ = reading_windows(sp.diameter[moved], sp.eps, sp.tol)
        out.append(all(_resolved(sp, moved[w]) for w in wins))
    return np.array(out)


@pytest.mark.parametrize("seed", range(3))
def test_one_grasp_table_agrees_with_the_reading_windows_in_every_cell(seed):
    rng = np.random.default_rng(seed)
    # exact ties (coinciding parts' smallest diameters) and gons whose orientations read alike
    parts = coinciding_parts(4, seed=400 + seed) + [Part("g9", regular_polygon(9)), Part("g7", regular_polygon(7, 1.5))]
    for eps in (0.005, 0.02, 0.08):
        sp = HypothesisSpace(parts, eps)
        table = blocks.one_grasp_table(sp)
        assert table is not None and table.shape == (sp.n, sp.n, (sp.move_table.shape[1] + 7) // 8)
        G = sp.move_table.shape[1]
        for size in (2, 5, 12):
            for _ in range(3):
                hyps = np.sort(rng.choice(sp.n, size=min(size, sp.n), replace=False))
                ms = np.triu(sp.must_separate[np.ix_(hyps, hyps)])
                ia, ib = np.nonzero(ms)
                bits = np.unpackbits(np.bitwise_or.reduce(table[hyps[ia], hyps[ib]], axis=0) if len(ia) else
                                     np.zeros(table.shape[2], np.uint8), bitorder="little")[:G]
                ok = _resolving_cells_by_windows(sp, hyps)
                assert np.array_equal(bits == 0, ok), (eps, hyps)
                assert blocks.unresolvable_in_one(sp, table, hyps) == (len(ia) > 0 and not ok.any())


def test_no_table_where_window_sharing_depends_on_the_whole_set():
    # three diameters 0.6 tol apart: present together they merge into one class, without the middle
    # one the outer two are 1.2 tol apart and stay two -- a pair's window is not its own property
    sp = HypothesisSpace(coinciding_parts(3, seed=1), 0.02)
    assert blocks._windows_are_pairwise(sp)
    d = np.array(sp.diameter, float)
    d[:3] = d[0] + np.array([0.0, 0.6, 1.2]) * sp.tol
    sp.diameter = d
    sp.__dict__.pop("_reading_index", None)
    assert not blocks._windows_are_pairwise(sp)
    assert blocks.one_grasp_bytes(sp) == 0 and blocks.one_grasp_table(sp) is None


def test_the_table_is_counted_in_the_prediction_and_capped():
    sp = HypothesisSpace(coinciding_parts(10, seed=3), 0.02)
    size = sp.n * sp.n * ((len(sp._cell_bounds) + 7) // 8)
    assert blocks.one_grasp_bytes(sp) == size + 64 * sp.n * sp.n
    assert sp.predicted_bytes() >= blocks.one_grasp_bytes(sp)
    assert size <= blocks.ONE_GRASP_MAX_BYTES


def _plan(parts, eps, **kw):
    solver = []
    p = optimal.plan(parts, eps, space=HypothesisSpace(parts, eps, leaf_rule=kw.pop("rule", "separable")),
                     _solver=solver, **kw)
    return p, solver[0]


used = []  # states the shortcut settled, per seed


@pytest.mark.parametrize("seed", range(6))
def test_plans_and_statistics_are_those_of_the_full_expansion(seed, monkeypatch):
    parts = coinciding_parts(6 + 2 * (seed % 3), seed=500 + seed)
    eps = (0.02, 0.05)[seed % 2]
    rule = ("separable", "spec")[seed // 3]
    fast, sf = _plan(parts, eps, rule=rule)
    monkeypatch.setattr(optimal, "one_grasp_table", lambda space: None)  # every state expanded in full
    full, sl = _plan(parts, eps, rule=rule)
    assert fast.to_json() == full.to_json()  # the plan, and states_expanded / grasps_tried in its extras
    assert not sl._none_in_one
    used.append(len(sf._none_in_one))
    assert sf._none_in_one.isdisjoint(k for k, ch in sl._exp.items() if any(
        all(sl.bound[c] == 0 for c in o.children) for o in ch))  # shown unresolvable: no one-grasp leaf choice
    assert sf.states <= sl.states
    if seed == 5:
        assert sum(used) > 0  # the shortcut was exercised

@pytest.mark.parametrize("seed", range(3))
def test_bitmask_bounds_are_the_pair_and_information_bounds(seed):
    rng = np.random.default_rng(seed)
    parts = coinciding_parts(8, seed=600 + seed)
    sp = HypothesisSpace(parts, 0.02)
    s = optimal.OptimalSolver(sp)
    B = max(2, sp.max_branches)
    cross = sp.part[:, None] != sp.part[None, :]
    for size in (1, 2, 3, 6, 12, sp.n):
        for _ in range(5):
            hyps = np.sort(rng.choice(sp.n, size=min(size, sp.n), replace=False))
            key = sp.mask(hyps)
            b = s.lower_bound(key)
            if sp.is_resolved(hyps):
                assert b == 0 and s.exact[key] == (0, None)
                continue
            ref = max(1, sp.pair_bound(hyps))
            sub = np.ix_(hyps, hyps)
            if np.array_equal(sp.must_separate[sub], cross[sub]):
                ref = max(ref, math.ceil(math.log(len(set(sp.part[hyps].tolist()))) / math.log(B) - 1e-12))
            assert b == ref
