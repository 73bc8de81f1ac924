"""Minimal polygons (Rao & Goldberg 2.1): three methods, checked certificates, Theorem 4."""


import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from shapediam import Polygon, diameter_function
from shapediam.errors import InvalidInputError, SolverError
from shapediam.minimal import (METHODS, _finish, are_congruent, closing_signs, is_minimal_polygon,
                               minimal_from_segments, minimal_polygons, minkowski_twins, problem_from_diameter,
                               problem_from_polygon, theorem4_pair)
from shapediam.reconstruction import pieces_agree
from shapediam.segments import Segments, closes, is_convex_arrangement
from tests.strategies import convex_polygons


def _random_vectors(rng, n, lo=-4, hi=4):
    out = []
    while len(out) < n:
        v = tuple(int(c) for c in rng.integers(lo, hi + 1, 2))
        if v != (0, 0):
            out.append(v)
    return out


def test_three_methods_agree_on_hundreds_of_integer_instances():
    rng = np.random.default_rng(20)
    yes = no = 0
    for _ in range(300):
        n = int(rng.integers(2, 10))
        seg = Segments(_random_vectors(rng, n, -2, 2))
        res = [closing_signs(seg, m, all_solutions=True) for m in METHODS]
        sols = [set(r.solutions) for r in res]
        assert sols[0] == sols[1] == sols[2]
        for s in sols[0]:
            assert closes(seg, s) and tuple(-x for x in s) in sols[0]
        # a closing choice never survives one flip: at most 2^(n-1) of them
        assert len(sols[0]) <= 2 ** (n - 1)
        one = [closing_signs(seg, m) for m in METHODS]
        assert len({r.exists for r in one}) == 1 and one[0].exists == bool(sols[0])
        assert all(r.certified for r in one[:2])
        yes += bool(sols[0])
        no += not sols[0]
    assert yes > 50 and no > 50


@given(convex_polygons(min_n=3, max_n=9, parallel_edges=False))
def test_a_polygon_without_parallel_edges_is_found_among_its_minimal_polygons(P):
    assume(P.n_parallel_pairs == 0)
    d = diameter_function(P)
    results = [minimal_polygons(P, all_solutions=True, method=m) for m in METHODS]
    counts = {len(r.polygons) for r in results}
    assert len(counts) == 1
    for r in results:
        assert r.exists
        assert any(are_congruent(P, Q) and abs(Q.area - P.area) <= 1e-9 * P.size**2 for Q in r.polygons)
        for Q in r.polygons:
            assert is_minimal_polygon(Q, d) and pieces_agree(Q, d)
            assert Q.n == d.m + d.k  # Lemma 1 with p = 0


@given(convex_polygons(min_n=4, max_n=10))
def test_methods_agree_on_float_diameter_functions(P):
    d = diameter_function(P)
    seg = problem_from_diameter(d)
    sols = [set(closing_signs(seg, m, all_solutions=True).solutions) for m in METHODS]
    assert sols[0] == sols[1] == sols[2]


def test_integer_polygons_are_solved_exactly():
    P = Polygon([[0, 0], [4, 0], [6, 1], [3, 4], [0, 6], [-1, 3]])
    seg = problem_from_polygon(P)
    assert seg.exact and all(isinstance(c, int) for v in seg.vectors for c in v)


def test_exact_integers_reject_what_floats_would_accept():
    # 2^60 and 2^60 + 1 are one float: in floats (1, 0) ... would close
    big = 2**60
    seg = Segments([(big, 0), (big + 1, 0), (0, 1), (0, 1)])
    for m in METHODS:
        r = closing_signs(seg, m)
        assert not r.exists, m
        if m == "milp":  # HiGHS proposed float-closing choices: each was checked and cut off
            assert r.rejected >= 1
    fl = Segments([(float(big), 0.5), (float(big + 1), 0.5), (0.0, 1.0), (0.0, 1.0)])
    assert closing_signs(fl, "brute").exists  # the float problem cannot tell them apart


def test_a_wrong_milp_candidate_is_cut_off_and_the_true_one_found():
    big = 2**60
    seg = Segments([(1, big), (1, big + 2), (1, 3), (1, 1)])
    r = closing_signs(seg, "milp")
    assert r.exists and r.rejected >= 1 and closes(seg, r.solutions[0])
    assert r.solutions[0] == (1, -1, 1, -1)


def test_milp_never_says_yes_wrongly_on_numbers_near_2_pow_50():
    # mod 3, no balanced signing closes (all but one element are 1 mod 3), yet
    # the numbers near 2^50 are far beyond the solver's floating tolerances
    rng = np.random.default_rng(3)
    k = 14
    a = [3 * int(x) + 1 for x in rng.integers(2**48, 2**49, k - 1)] + [3 * int(rng.integers(2**48, 2**49)) + 2]
    seg = Segments([(1, x) for x in a])
    try:
        r = closing_signs(seg, "milp", time_limit=60)
    except SolverError:
        return  # gave up after too many wrong candidates: never a wrong "yes"
    assert not r.exists and not r.certified
    assert not closing_signs(seg, "mitm").exists


def test_unchecked_signs_are_never_returned():
    seg = Segments([(1, 0), (0, 1), (1, 1)])
    with pytest.raises(SolverError):
        _finish(seg, [(1, 1, 1)], False, "milp", True)


def test_unknown_method():
    with pytest.raises(InvalidInputError, match="unknown method"):
        closing_signs(Segments([(1, 0)]), "sat")


def test_time_limit_raises_timeout():
    from shapediam.minimal import SolverTimeout

    rng = np.random.default_rng(0)
    seg = Segments([(1, int(x)) for x in rng.integers(2**30, 2**31, 28)])
    with pytest.raises(SolverTimeout):
        closing_signs(seg, "brute", time_limit=0.01)


# -- Theorem 4 -------------------------------------------------------------------------------------------
def test_theorem4_pair_minimal_same_d_not_congruent():
    P, Q = theorem4_pair()
    dP, dQ = diameter_function(P), diameter_function(Q)
    assert P.n_parallel_pairs == 0 and Q.n_parallel_pairs == 0
    assert pieces_agree(dP, dQ)
    assert is_minimal_polygon(Q, dP)
    assert not are_congruent(P, Q)  # no translation or rotation (incl. by pi)
    assert not are_congruent(P, Q.point_reflected())
    r = minimal_polygons(P, all_solutions=True, method="brute")
    assert len(r.polygons) == 4
    assert any(are_congruent(R, Q) for R in r.polygons)


def test_congruence_test_itself():
    P = Polygon([[0, 0], [4, 0], [6, 1], [3, 4], [0, 6], [-1, 3]])
    assert are_congruent(P, P.rotated(0.7).translated([3, -2]))
    assert are_congruent(P, P.point_reflected())
    M = Polygon(P.vertices * np.array([-1.0, 1.0]))
    assert not are_congruent(P, M) and are_congruent(P, M, reflections=True)
    assert not are_congruent(P, P.scaled(1.01))


@given(st.integers(0, 2**31))
def test_minkowski_twins_have_one_diameter_function(seed):
    rng = np.random.default_rng(seed)
    T1 = Polygon(rng.normal(size=(3, 2)))
    T2 = Polygon(rng.normal(size=(3, 2)))
    A, B = minkowski_twins(T1, T2)
    assert pieces_agree(A, B)
    assume(A.n_parallel_pairs == 0)
    assert is_minimal_polygon(B, diameter_function(A))


def test_segments_with_parallel_members_line_up():
    seg = Segments([(3, 0), (1, 0), (2, 0), (2, 0), (0, 1), (0, 1)])
    res, arrs = minimal_from_segments(seg)
    assert res.exists and is_convex_arrangement(seg, arrs[0])
    assert not minimal_from_segments(Segments([(1, 0), (2, 0), (3, 0)]))[0].exists  # all parallel


def test_a_part_without_parallel_edges_answers_at_once_even_when_large():
    P = Polygon.regular(301, phase=0.01)  # Z = 301: no search could enumerate this
    r = minimal_polygons(P)
    assert r.exists and r.result.info.get("shortcut") and is_minimal_polygon(r.polygons[0], diameter_function(P))
    assert are_congruent(r.polygons[0], P)
