"""SUBOPTIMAL's precomputed migrations and counted cells give what the direct computations give."""

import math

import numpy as np
import pytest

from shapediam.recognition.graph import PartLibrary, _atom_mids
from shapediam.recognition.planning import migration_index
from shapediam.recognition.planning.cells import (cell_children, cut_labels, cut_split, largest_cell,
                                                  largest_cut_child)
from shapediam.recognition.planning.hypotheses import coinciding_parts, random_polygon
from shapediam.recognition.planning.migration_index import MigrationIndex, mask_of
from shapediam.recognition.planning.suboptimal import suboptimal

PI = math.pi


def _library(k=6, seed=3):
    rng = np.random.default_rng(seed)
    return PartLibrary([(f"P{i}", random_polygon(rng, 6)) for i in range(k)])


def test_index_columns_are_migrate_table():
    lib = _library()
    idx = MigrationIndex(lib)
    assert idx.exact and idx.G.shape == (lib.n, len(idx.U))
    rng = np.random.default_rng(0)
    for _ in range(20):
        ids = np.sort(rng.choice(lib.n, size=int(rng.integers(1, lib.n)), replace=False))
        bps = lib.atoms(ids)
        assert np.array_equal(idx.U[idx.ranks(ids)], bps)
        # atom middles (what the planner evaluates), the starts themselves, 0 and random angles
        xs = np.concatenate([_atom_mids(bps), bps, [0.0], rng.uniform(0, PI, 50)])
        assert np.array_equal(idx.table(ids, xs), lib.migrate_table(ids, xs))
        # a column's mask is the set of its targets
        sub = idx.table(ids, xs[:5])
        assert idx.column_masks(sub) == [mask_of(set(sub[:, j].tolist())) for j in range(5)]
        assert np.array_equal(idx.ids_of(mask_of(ids)), ids)


def test_index_masks_past_64_vertices():
    lib = PartLibrary(coinciding_parts(30, seed=1))
    assert lib.n > 64
    idx = MigrationIndex(lib)
    ids = np.array([0, 63, 64, lib.n - 1])
    assert np.array_equal(idx.ids_of(mask_of(ids)), ids)
    sub = idx.G[np.ix_(ids, [0, 1])]
    assert idx.column_masks(sub) == [mask_of(sub[:, j].tolist()) for j in range(2)]


def test_counted_cells_and_cuts_match_the_full_splits():
    rng = np.random.default_rng(5)
    for t in range(400):
        v = rng.uniform(1, 1.8, int(rng.integers(1, 25)))
        if t % 3 == 0:
            v = np.round(v, 1)  # equal diameters
        if t % 4 == 0 and len(v) > 1:
            v[0] = v[1] + 1e-14  # within the length tolerance: merged labels
        eps = float(rng.choice([0.05, 0.1, 0.3]))
        assert largest_cell(v, eps, 2.0) == max(len(c) for c in cell_children(v, eps, 2.0)[1])
        fit, full = cut_labels(v, eps), cut_split(v, eps)
        assert (fit is None) == (full is None)
        if fit is not None:
            assert fit[0] == full[0]
            assert largest_cut_child(v, eps, fit) == max(len(c) for c in full[1])


@pytest.mark.parametrize("eps, states", [(0.1, 200), (0.15, 200), (0.2, 200), (0.15, 5)])
def test_plans_with_and_without_the_index_are_identical(monkeypatch, eps, states):
    # Look-ahead searches (bounded ones with 5 states), cells and cuts all happen on this library.
    parts = coinciding_parts(7, seed=0)
    a = suboptimal(parts, eps, lookahead_states=states)
    assert a.events["lookahead"] > 0 and a.events["cuts"] > 0 and a.events["cells"] > 0
    assert (a.events.get("lookahead_cut", 0) > 0) == (states == 5)
    monkeypatch.setattr(migration_index, "MAX_ENTRIES", 0)  # every set's table computed on its own
    b = suboptimal(parts, eps, lookahead_states=states)
    assert a.plan.to_json() == b.plan.to_json() and a.events == b.events
