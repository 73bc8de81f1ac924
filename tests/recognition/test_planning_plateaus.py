"""Plans over atom sets for parts with partial plateaus (issue 12, item 4; planning/plateaus.py)."""

import math
from functools import lru_cache

import numpy as np
import pytest

from paper_repro import exp_plateaus as exp
from paper_repro.exp_plateaus import random_set, sector
from shapediam.errors import InvalidInputError, ShapediamError, TimeLimitError
from shapediam.geometry import disc, filleted_polygon, reuleaux_polygon
from shapediam.geometry.polygon import Polygon
from shapediam.io import Part
from shapediam.recognition import intervals as iv
from shapediam.recognition.arc_squeeze import PlateauError
from shapediam.recognition.graph import PartLibrary
from shapediam.recognition.plan import Leaf, plan_from_json
from shapediam.recognition.planning import plan_parts
from shapediam.recognition.planning import opt_grasp, optimal, suboptimal
from shapediam.recognition.planning.plateaus import AtomSpace, plan
from shapediam.recognition.verify import verify_plan
from shapediam.tolerance import BOUNDARY_MARGIN

PI = math.pi
EPS = 0.01
_run_many = exp.simulated_runs  # every part from random orientations through a plan: (name, leaf reached)
EPS_RANDOM = exp.EPS  # readings of random sets collide often enough that plans need up to 4 grasps


def _leaves(node):
    if isinstance(node, Leaf):
        yield node
    else:
        for _, child in node.branches:
            yield from _leaves(child)


@lru_cache(maxsize=None)
def plans(seed):
    parts = list(random_set(seed))
    return (parts, plan(parts, EPS_RANDOM, mode="greedy", time_limit=60),
            plan(parts, EPS_RANDOM, mode="optimal", time_limit=60))


@pytest.mark.parametrize("seed", range(20))
def test_random_sets_with_a_sector_are_recognised_and_optimal_is_never_longer(seed):
    parts, greedy, best = plans(seed)
    assert best.length <= greedy.length
    for p in (greedy, best):
        assert "unresolved" not in p.extras
        shared = {tuple(r["parts"]) for r in p.extras["sigma_equivalent"]}
        for leaf in _leaves(p.root):  # several parts at a leaf only when no reading ever tells them apart
            assert all((a, b) in shared for i, a in enumerate(leaf.parts) for b in leaf.parts[i + 1:]), leaf
        for name, reached in _run_many(parts, p, seed):
            assert name in reached, (name, reached)
        assert plan_from_json(p.to_json()).length == p.length  # a plan file like any other


def test_the_search_beats_the_greedy_rule_on_some_random_set():
    lengths = [(plans(seed)[1].length, plans(seed)[2].length) for seed in range(20)]
    assert max(o for _, o in lengths) >= 3 and any(o < g for g, o in lengths)


@pytest.mark.parametrize("seed", range(0, 20, 4))
def test_random_plans_pass_the_exact_verifier(seed):
    parts, greedy, best = plans(seed)
    for p in (greedy, best):
        assert verify_plan(parts, p).correct


# -- optimality against a naive exhaustive search ---------------------------------------------------------------
def _exhaustive(sp, key, depth):
    """Fewest grasps (<= depth) solving ``key``: every cell middle, every reading followed (no memo, no bounds).

    Every reading ``r`` continues with exactly the atoms whose diameter is within ``eps + tol`` of it (evaluated
    at every end point of the reading intervals and between them), the most any strategy can know.
    """
    if sp.solved(key):
        return 0
    if depth == 0:
        return None
    atoms = sp.atoms(key)
    b = np.unique(np.remainder(iv.boundaries_for(sp.tfs, atoms), PI))
    cells = [(0.0, PI)] if len(b) == 0 else [(b[i], b[i + 1] if i + 1 < len(b) else b[0] + PI) for i in range(len(b))]
    best = None
    for a, e in cells:
        if e - a <= 2 * BOUNDARY_MARGIN:
            continue
        out = iv.grasp(sp.tfs, atoms, float(np.remainder((a + e) / 2, PI)))
        worst = 0
        for group in _consistent(np.array([r for _, r in out]), sp.eps + sp.tol):
            child = sp.canonical([out[i][0] for i in group])
            if child == key:
                worst = None
                break
            c = _exhaustive(sp, child, depth - 1)
            if c is None:
                worst = None
                break
            worst = max(worst, c)
        if worst is not None and (best is None or worst + 1 < best):
            best = worst + 1
    return best


def _consistent(d, e):
    ev = np.unique(np.concatenate([d - e, d + e]))
    probes = np.concatenate([ev, (ev[1:] + ev[:-1]) / 2])
    return {tuple(np.flatnonzero(np.abs(d - r) <= e)) for r in probes} - {()}


TINY = {
    "two sectors and a disc of their radius": [Part("s50", sector(50)), Part("s60", sector(60)), Part("disc", disc(0.5))],
    "sector, square, filleted triangle": [Part("s", sector(50)), Part("sq", Polygon([[0, 0], [1, 0], [1, 1], [0, 1]])),
                                          Part("t", filleted_polygon(Polygon([[0, 0], [1.2, 0], [0.4, 1.0]]), 0.1))],
    "random 40 (3 grasps)": list(random_set(40)),
}


@pytest.mark.parametrize("name", sorted(TINY))
def test_optimal_equals_exhaustive_search_on_tiny_sets(name):
    parts = TINY[name]
    eps = EPS_RANDOM if name.startswith("random") else EPS
    best = plan(parts, eps, mode="optimal")
    sp = AtomSpace(parts, eps)
    out = iv.first_grasp(sp.tfs)
    worst = 0
    for group in _consistent(np.array([r for _, r in out]), sp.eps + sp.tol):
        c = _exhaustive(sp, sp.canonical([out[i][0] for i in group]), best.length)
        assert c is not None
        worst = max(worst, c)
    assert best.length == 1 + worst and best.length >= 2  # one grasp never suffices here: the search is used


# -- d-equivalence ------------------------------------------------------------------------------------------------
def test_d_equivalent_parts_are_reported_and_never_separated():
    twin = sector(70, 1.0, turn=0.9, shift=(2.0, -1.0))  # the same sector moved: one diameter function, shifted
    parts = [Part("s", sector(70)), Part("twin", twin), Part("disc", disc(0.5)),
             Part("reuleaux", reuleaux_polygon(3, 1.0)), Part("s50", sector(50))]
    for mode in ("optimal", "greedy"):
        p = plan(parts, EPS, mode=mode)
        pairs = {tuple(r["parts"]) for r in p.extras["sigma_equivalent"]}
        assert {("s", "twin"), ("disc", "reuleaux")} <= pairs
        d_eq = {tuple(r["parts"]): r["shift"] for r in p.extras["d_equivalent"]}
        assert set(d_eq) == {("s", "twin"), ("disc", "reuleaux")}
        for leaf in _leaves(p.root):
            for a, b in (("s", "twin"), ("disc", "reuleaux")):
                assert (a in leaf.parts) == (b in leaf.parts), leaf.parts
        for name, reached in _run_many(parts, p, 7, per_part=4):
            assert name in reached
        rep = verify_plan(parts, p)  # the exact verifier accepts the shared leaves (sigma-equivalent parts)
        assert rep.correct and set(rep.shared_leaves) == {("disc", "reuleaux"), ("s", "twin")}


# -- dispatch, graph, errors --------------------------------------------------------------------------------------
def test_the_registered_planners_route_plateau_parts_here():
    parts = TINY["two sectors and a disc of their radius"]
    for name, mod, mode in (("optimal", optimal, "optimal"), ("suboptimal", suboptimal, "greedy"),
                            ("paper-optimal", opt_grasp, "greedy")):
        for p in (mod.plan(parts, EPS), plan_parts(parts, EPS, name)):
            assert p.planner == name and p.extras["plateaus"]["mode"] == mode and p.length == 2
    p = suboptimal.plan(parts, EPS, variant="paper")
    assert p.extras["plateaus"]["ignored_options"] == ["variant"]
    # Parts without partial plateaus take the old paths.
    old = optimal.plan([Part("sq", Polygon([[0, 0], [1, 0], [1, 1], [0, 1]])), Part("d", disc(0.5))], EPS)
    assert "plateaus" not in old.extras and "states_expanded" in old.extras


def test_the_graph_takes_a_plateau_as_a_vertex_with_its_range():
    lib = PartLibrary([("s", sector(50)), ("disc", disc(0.5))])
    flat = [v for v in lib.vertices if v.span is not None]
    assert len(flat) == 1 and flat[0].diameter == pytest.approx(1.0)
    assert flat[0].span == pytest.approx((PI / 2, PI / 2 + math.radians(50)))
    assert [v.diameter for v in lib.vertices if v.part == "s" and v.span is None] == pytest.approx([math.sin(math.radians(50))] * 2)
    with pytest.raises(PlateauError, match="partial plateau"):
        lib.breakpoints(0)
    # Polygons' vertices are unchanged (no span).
    assert all(v.span is None for v in PartLibrary([("sq", Polygon([[0, 0], [1, 0], [1, 1], [0, 1]]))]).vertices)


def test_errors_are_one_line():
    parts = TINY["two sectors and a disc of their radius"]
    for kwargs, err in (({"mode": "best"}, InvalidInputError), ({"max_grasps": -1}, InvalidInputError),
                        ({"max_grasps": 0}, ShapediamError)):
        with pytest.raises(err) as exc:
            plan(parts, EPS, **kwargs)
        assert "\n" not in str(exc.value)
    with pytest.raises(ShapediamError) as exc:
        plan(parts, -1.0)
    assert "\n" not in str(exc.value)
    with pytest.raises(TimeLimitError):
        plan(list(random_set(58)), 0.04, time_limit=1e-9)


def test_greedy_marks_what_it_cannot_split():
    p = plan(TINY["two sectors and a disc of their radius"], EPS, mode="greedy", max_grasps=0)
    assert p.length == 1 and p.extras["unresolved"] == [("s50", "s60", "disc")]
