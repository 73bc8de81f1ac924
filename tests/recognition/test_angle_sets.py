"""Sets of grasp angles on [0, pi): IntervalSet and the cyclic atoms of break points (Rao & Goldberg 3.4-3.5)."""

import math
import pickle

import numpy as np
from hypothesis import given, strategies as st

from shapediam.recognition.angle_sets import IntervalSet, atom_interval, atom_mids, split_wrap

PI = math.pi


@given(st.lists(st.tuples(st.floats(0, PI), st.floats(0, PI)), max_size=6),
       st.lists(st.tuples(st.floats(0, PI), st.floats(0, PI)), max_size=6))
def test_interval_set_operations_match_pointwise_logic(a, b):
    A = IntervalSet([(min(p), max(p)) for p in a])
    B = IntervalSet([(min(p), max(p)) for p in b])
    xs = np.linspace(0, PI, 301, endpoint=False) + 1e-4
    for x in xs:
        assert (x in (A | B)) == ((x in A) or (x in B))
        assert (x in (A & B)) == ((x in A) and (x in B))
        assert (x in A.complement()) == (x not in A)
    assert math.isclose(A.measure + A.complement().measure, PI)


def test_interval_set_is_half_open_and_cyclic_runs_join_at_zero():
    S = IntervalSet([(0.0, 0.5), (2.0, PI)])
    assert 0.0 in S and 0.5 not in S and 2.0 in S
    assert S.runs() == [(2.0, PI + 0.5)]


def test_atoms_cover_the_circle_once_and_the_last_wraps_through_pi():
    bps = np.array([0.9, 1.5, 2.8])
    atoms = [atom_interval(bps, k) for k in range(len(bps))]
    assert atoms == [(0.9, 1.5), (1.5, 2.8), (2.8, 0.9 + PI)]
    assert IntervalSet(split_wrap(atoms)) == IntervalSet.full()
    assert split_wrap([atoms[-1]]) == [(2.8, PI), (0.0, atoms[-1][1] - PI)]
    mids = atom_mids(bps)
    assert all(m in IntervalSet(split_wrap([ab])) for m, ab in zip(mids, atoms))
    # The last atom's middle, 3.42, is past pi and comes back to 0.28 (exact: Sterbenz, both near pi).
    assert mids[-1] == (2.8 + (0.9 + PI)) / 2 - PI
    assert atom_mids(np.zeros(0)).tolist() == [PI / 2]  # no break point: one atom, the whole circle


def test_repr_and_pickles_from_before_the_move_are_unchanged():
    # IntervalSet lived in shapediam.recognition.graph: a pickle naming that module still loads (re-export).
    S = IntervalSet([(0.5, 1.0), (2.0, 3.0)])
    assert repr(S) == "IntervalSet([0.5, 1), [2, 3))"
    new = pickle.dumps(S, protocol=2)  # protocol 2 names the class as text: "c<module>\n<name>\n"
    old = new.replace(b"shapediam.recognition.angle_sets\n", b"shapediam.recognition.graph\n")
    assert old != new and pickle.loads(old) == S and type(pickle.loads(old)) is IntervalSet
