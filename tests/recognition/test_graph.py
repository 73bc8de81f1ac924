"""The graph of stable diameters, R(e), Lemmas 5-7 (Rao & Goldberg 3.4-3.5).

Lemma 8 and Corollary 1: test_good_partitions.py; IntervalSet: test_angle_sets.py.
"""

import itertools
import math

import numpy as np
import pytest
from hypothesis import given, strategies as st

from shapediam import Polygon, diameter_function
from shapediam.recognition.equivalence import sigma_equivalent
from shapediam.errors import InvalidInputError
from shapediam.recognition.graph import stable_diameter_graph
from shapediam.tolerance import ANGLE_TOL
from tests import shapes
from tests.strategies import convex_polygons

PI = math.pi


def rect(h):
    return Polygon([[0, 0], [1, 0], [1, h], [0, h]])


@st.composite
def libraries(draw, k_min=2, k_max=4, common=True):
    """Random part sets; with ``common`` every part is scaled so that its
    smallest stable diameter is 1, so the graph has a large clique."""
    k = draw(st.integers(k_min, k_max))
    polys = [draw(convex_polygons(max_n=8, scale=1.0, offset=0.0)) for _ in range(k)]
    if common:
        polys = [P.scaled(1.0 / float(diameter_function(P).minima_values.min())) for P in polys]
    return [(f"p{i}", P) for i, P in enumerate(polys)]


# -- Theorem 6: vertices and edges ------------------------------------------------
@given(libraries(common=False), st.sampled_from([1e-3, 0.05, 0.3]))
def test_graph_has_one_vertex_per_stable_orientation_and_threshold_edges(parts, eps):
    g = stable_diameter_graph(parts, eps)
    assert g.n == sum(diameter_function(P).m for _, P in parts)
    d = [v.diameter for v in g.vertices]
    want = {(i, j) for i, j in itertools.combinations(range(g.n), 2) if abs(d[i] - d[j]) <= eps}
    assert {(min(e), max(e)) for e in g.graph.edges} == want
    assert sum(len(c) for c in g.components) == g.n


@given(libraries(common=False))
def test_footnote11_small_eps_gives_disjoint_cliques(parts):
    g0 = stable_diameter_graph(parts, 1e-12)
    d = np.unique(np.round([v.diameter for v in g0.vertices], 9))
    if len(d) < 2:
        return
    X = float(np.diff(d).min())
    g = stable_diameter_graph(parts, 0.99 * X / g0.n)
    assert g.all_components_cliques


def test_chain_of_diameters_makes_a_component_that_is_not_a_clique():
    parts = [("a", rect(2.0)), ("b", rect(2.0 + 0.8e-2)), ("c", rect(2.0 + 1.6e-2))]
    g = stable_diameter_graph(parts, 1e-2)
    assert not g.all_components_cliques


def test_eps_must_be_positive():
    with pytest.raises(InvalidInputError):
        stable_diameter_graph([("a", rect(2))], 0.0)


# -- Lemma 5: R(e) exactly ----------------------------------------------------------
@given(libraries(), st.sampled_from([1e-6, 0.05]))
def test_resolving_set_matches_pointwise_sensor_functions(parts, eps):
    g = stable_diameter_graph(parts, eps)
    lib = g.library
    xs = np.linspace(0, PI, 720, endpoint=False) + 1e-5
    for u, v in list(g.graph.edges)[:12]:
        R = g.resolving_set(u, v)
        bps = np.concatenate([lib.breakpoints(u), lib.breakpoints(v)])
        su = lib.diameters[lib.migrate(u, xs)]
        sv = lib.diameters[lib.migrate(v, xs)]
        inside = np.abs(su - sv) > g.threshold
        near = np.min(np.abs(np.remainder(xs[:, None] - bps[None, :] + PI / 2, PI) - PI / 2), axis=1) < 1e-7
        for x, want, skip in zip(xs, inside, near):
            if not skip:
                assert (x in R) == bool(want)


@given(libraries(), st.sampled_from([1e-3, 0.05, 0.3]))
def test_batched_resolving_sets_equal_the_per_edge_merge(parts, eps):
    # resolving_sets() (every edge at once) and resolving_set(u, v) (one
    # merge loop per edge) are two implementations of Lemma 5: same intervals.
    g = stable_diameter_graph(parts, eps)
    lib = g.library
    batched = g.resolving_sets()
    pairs = list(batched) + [(u, v) for u in range(lib.n) for v in range(u + 1, lib.n)][:40]
    for (u, v), r in zip(pairs, lib.resolving_sets_of(pairs, g.join_threshold)):
        assert r.to_list() == lib.resolving_set(u, v, g.join_threshold).to_list()
        if (u, v) in batched:
            assert batched[(u, v)].to_list() == r.to_list()


@given(libraries())
def test_resolving_set_has_at_most_steps_u_plus_steps_v_intervals(parts):
    g = stable_diameter_graph(parts, 1e-3)
    for u, v in g.graph.edges:
        k = len(g.library.breakpoints(u)) + len(g.library.breakpoints(v))
        assert len(g.resolving_set(u, v)) <= k


# -- 3.4: sigma-equivalence from R(e) = empty ------------------------------------------
@given(convex_polygons(max_n=8, scale=1.0, offset=0.0), st.floats(0.1, 3.0), libraries(k_max=2))
def test_empty_resolving_set_iff_sigma_equivalent_at_the_orientations(P, a, others):
    parts = [("P", P), ("Prot", P.rotated(a))] + others
    g = stable_diameter_graph(parts, 1e-6)
    pairs = set(g.sigma_equivalent_pairs())
    assert pairs, "a part and its rotated copy are sigma-equivalent"
    for u, v in g.graph.edges:
        U, V = g.vertices[u], g.vertices[v]
        if U.part_index == V.part_index:
            continue
        w = sigma_equivalent(parts[U.part_index][1], parts[V.part_index][1], tol=g.threshold)
        at = any(abs(U.phi - x) < 1e-9 and abs(V.phi - y) < 1e-9 for x, y in w)
        assert ((min(u, v), max(u, v)) in pairs) == at


# -- Lemmas 6 and 7 ------------------------------------------------------------------
def _cliques_of_three(g):
    for C in g.maximal_cliques:
        for t in itertools.combinations(sorted(C), 3):
            yield t


@given(libraries(k_min=3, k_max=4))
def test_lemma6_exact_equality(parts):
    # With exact comparisons (threshold at the tolerance level) x in R(a, b)
    # implies x in R(a, c) or x in R(b, c).
    g = stable_diameter_graph(parts, 1e-9)
    for a, b, c in _cliques_of_three(g):
        R = g.resolving_set(a, b)
        assert (R & (g.resolving_set(a, c) | g.resolving_set(b, c)).complement()).measure <= ANGLE_TOL


@given(libraries(k_min=3, k_max=4))
def test_lemma7_exact_equality(parts):
    g = stable_diameter_graph(parts, 1e-9)
    for C in g.maximal_cliques:
        C = sorted(C)
        for v in C:
            if all(not g.resolving_set(v, w) for w in C if w != v):
                assert all(not g.resolving_set(a, b) for a, b in itertools.combinations(C, 2))


def test_lemmas_6_and_7_fail_with_the_eps_inequality():
    # Three scaled copies of one rectangle (so identical transfer functions),
    # scales 1, 1 + 0.45 eps, 1 + 0.9 eps: their short sides are within eps
    # (a clique); after the grasp x = 90 degrees the long sides of a and b
    # are 1.8 eps apart but c is within eps of both. So x is in R(a, b) and
    # in neither R(a, c) nor R(b, c) (Lemma 6 fails), and every edge at c has
    # an empty resolving set while (a, b) does not (Lemma 7 fails).
    eps = 1e-2
    parts = [("a", rect(2.0)), ("b", rect(2.0).scaled(1 + 0.9 * eps)), ("c", rect(2.0).scaled(1 + 0.45 * eps))]
    g = stable_diameter_graph(parts, eps)
    a, b, c = (next(v.id for v in g.vertices if v.part == n and v.diameter < 1.5) for n in "abc")
    assert g.is_clique([a, b, c])
    assert PI / 2 in g.resolving_set(a, b)
    assert not g.resolving_set(a, c) and not g.resolving_set(b, c)


def test_fig12_graph_of_stable_diameters():
    tri = Polygon(shapes.EQUILATERAL).scaled(1 / math.sqrt(3))  # altitude 1 = house's d1
    sq = Polygon(shapes.UNIT_SQUARE).scaled(1.5)  # side 1.5 = house's d2
    g = stable_diameter_graph([("triangle", tri), ("house", Polygon(shapes.HOUSE)), ("square", sq)], 1e-3)
    assert g.n == 7
    assert sorted(len(c) for c in g.maximal_cliques) == [3, 4]
    assert g.all_components_cliques
    # R(e) is empty inside the triangle's and the square's own vertices, and
    # contains 90 degrees for every edge between parts.
    for u, v in g.graph.edges:
        U, V = g.vertices[u], g.vertices[v]
        if U.part == V.part:
            assert not g.resolving_set(u, v)
        else:
            assert PI / 2 in g.resolving_set(u, v)


def test_moved_names_are_still_the_graph_modules_own():
    # angle_sets and good_partitions were split out of this module: old imports get the same objects.
    from shapediam.recognition import angle_sets, good_partitions, graph

    for mod, names in [(angle_sets, ["IntervalSet"]), (good_partitions, ["GoodPartitionTable", "group_by_threshold"])]:
        for name in names:
            assert getattr(graph, name) is getattr(mod, name) and name in graph.__all__
    assert (graph._atom_mids, graph._atom_interval, graph._split_wrap) == (
        angle_sets.atom_mids, angle_sets.atom_interval, angle_sets.split_wrap)
    g = stable_diameter_graph([("a", rect(2.0)), ("b", rect(3.0))], 1e-6)
    assert type(g.good_partitions()) is good_partitions.GoodPartitionTable
    assert type(g.resolving_set(0, 2)) is angle_sets.IntervalSet
