"""Theorem 1 of Rao & Goldberg (Section 1.2): valid diameter functions.

Both directions are tested adversarially: every polygon's d is accepted (and
realised by the constructed polygon), functions broken in each of the printed
ways are rejected by name, and a function that passes every printed condition
but is no polygon's diameter function (a downward slope jump at a kink) shows
that the printed conditions are not sufficient.
"""

import math

import numpy as np
import pytest
import sympy as sp
from hypothesis import assume, given
from hypothesis import strategies as st

from shapediam import Polygon, diameter_function, width_bruteforce
from shapediam.tolerance import REL_TOL, length_tol
from shapediam.shape.validity import (
    PiecewiseSinusoid,
    compare_functions,
    downward_kink_counterexample,
    function_from_slope_jumps,
    parse_function,
    polygon_from_slope_jumps,
    printed_conditions,
    printed_construction,
    validate_diameter_function,
)
from tests import shapes
from tests.strategies import convex_polygons

PI = math.pi


def pieces_of(P):
    return diameter_function(P).to_dict()["pieces"]


def rows(pieces):
    return [dict(p) for p in pieces]


def sinusoid_through(x1, y1, x2, y2):
    """(l, alpha) of the unique l cos(phi + alpha) through two points (|x2 - x1| < pi)."""
    A = np.array([[-math.sin(x1), math.cos(x1)], [-math.sin(x2), math.cos(x2)]])
    u = np.linalg.solve(A, [y1, y2])
    return math.hypot(*u), math.atan2(u[0], u[1])


def split_piece(pieces, j, cuts, new):
    """Replace piece j by sub-pieces at ``cuts`` with the (l, alpha) pairs ``new``."""
    p = pieces[j]
    bounds = [p["start"], *cuts, p["end"]]
    sub = [{"start": a, "end": b, "l": l, "alpha": al} for a, b, (l, al) in zip(bounds[:-1], bounds[1:], new)]
    return pieces[:j] + sub + pieces[j + 1:]


def s1_pieces(pieces):
    """The paper's S^1 form: the [0, pi) pieces and their copies on [pi, 2 pi)."""
    out = rows(pieces)
    out += [{"start": p["start"] + PI, "end": p["end"] + PI, "l": p["l"], "alpha": p["alpha"] + PI} for p in pieces]
    return out


# -- the "only if" direction: every polygon's d is accepted ------------------------------------
@given(convex_polygons())
def test_theorem1_accepts_every_polygons_diameter_function(P):
    d = diameter_function(P)
    f = parse_function({"pieces": d.to_dict()["pieces"]})
    pc = printed_conditions(f)
    assert pc.holds, pc.reasons
    v = validate_diameter_function(f)
    assert v.valid, v.reasons
    # Transitions and slope jumps are the polygon's Phi and t (Lemma 2).
    assert len(v.transitions) == d.Z
    assert np.allclose(v.transitions, d.transitions, atol=1e-9)
    assert np.all(np.abs(v.slope_jumps - d.perimeters) <= 1e-7 * P.size)
    assert np.all(v.slope_jumps > 0)


@given(convex_polygons())
def test_constructed_polygon_has_the_input_function(P):
    d = diameter_function(P)
    v = validate_diameter_function(d.to_dict())
    Q = v.polygon
    # Independent check: brute-force widths of Q's vertices at 4096 angles.
    phi = np.linspace(0, PI, 4096, endpoint=False)
    assert np.max(np.abs(width_bruteforce(Q.vertices, phi) - d(phi))) <= length_tol(P.size)
    cmp = compare_functions(d, diameter_function(Q))
    assert cmp.equal and cmp.same_transitions
    assert cmp.max_error <= REL_TOL
    assert math.isclose(Q.perimeter, P.perimeter, rel_tol=1e-9)  # Cauchy: same d, same perimeter


@given(convex_polygons())
def test_printed_construction_realises_every_polygons_function(P):
    f = parse_function({"pieces": pieces_of(P)})
    pc = printed_construction(f)
    assert pc.is_convex_polygon and np.all(pc.half_lengths > 0)
    assert compare_functions(f, diameter_function(pc.polygon)).equal


@given(convex_polygons())
def test_s1_form_is_accepted(P):
    f = parse_function({"pieces": s1_pieces(pieces_of(P))})
    assert f.form == "2pi"
    assert printed_conditions(f).holds
    assert validate_diameter_function(f).valid


@given(convex_polygons(), st.floats(0.1, 0.9))
def test_breakpoint_without_change_is_not_a_transition(P, frac):
    pieces = pieces_of(P)
    j = int(np.argmax([p["end"] - p["start"] for p in pieces]))
    p = pieces[j]
    cut = p["start"] + frac * (p["end"] - p["start"])
    edited = split_piece(pieces, j, [cut], [(p["l"], p["alpha"])] * 2)
    f = parse_function({"pieces": edited[::-1]})  # order of rows does not matter either
    assert f.Z == 2 * diameter_function(P).Z
    assert validate_diameter_function(f).valid


# -- the "if" direction, adversarially: each printed condition broken ----------------------------
@given(convex_polygons(), st.floats(0.2, 0.8), st.sampled_from([0.9, 1.05]))
def test_rejects_discontinuous(P, frac, factor):
    pieces = pieces_of(P)
    j = int(np.argmax([p["end"] - p["start"] for p in pieces]))
    p = pieces[j]
    cut = p["start"] + frac * (p["end"] - p["start"])
    edited = split_piece(pieces, j, [cut], [(p["l"], p["alpha"]), (p["l"] * factor, p["alpha"])])
    pc = printed_conditions({"pieces": edited})
    assert not pc.continuous and not pc.holds
    assert any(r.startswith("not continuous at phi = " + f"{cut:.6g}") for r in pc.reasons), pc.reasons
    v = validate_diameter_function({"pieces": edited})
    assert not v.valid and any("not continuous" in r for r in v.reasons)


@given(convex_polygons(), st.floats(0.2, PI - 0.2), st.booleans(), st.floats(0.05, 0.3))
def test_rejects_not_period_pi(P, theta, flip, size):
    """d + a . n(phi): continuous, same transitions and jumps, but d(phi + pi) = d(phi) fails."""
    d = diameter_function(P)
    theta += PI * flip  # a . n(0) != 0, so the [0, pi) restriction jumps across pi -> 0
    a = size * d.minima_values.min() * np.array([math.cos(theta), math.sin(theta)])
    s1 = parse_function({"pieces": s1_pieces(d.to_dict()["pieces"])})
    f = PiecewiseSinusoid(s1.breakpoints, s1.vectors + a)
    pc = printed_conditions(f)
    assert pc.continuous and pc.positive and pc.enough_transitions
    assert not pc.period_pi and not pc.holds
    assert any(r.startswith("not period pi") for r in pc.reasons)
    v = validate_diameter_function(f)
    assert not v.valid and any(r.startswith("not period pi") for r in v.reasons)
    # In spec's [0, pi) form the same edit is a jump across pi -> 0.
    g = parse_function({"pieces": f.pieces(top=PI)})
    pg = printed_conditions(g)
    assert not pg.period_pi and pg.continuous
    assert [r for r in pg.reasons if r.startswith("not period pi: d(pi-)")]


@given(convex_polygons(min_n=3, max_n=3, parallel_edges=False))
def test_rejects_fewer_than_four_transitions_s1(P):
    """A triangle's support function about its centroid: continuous, positive, Z = 3 on S^1."""
    V = P.vertices - P.centroid
    n = len(V)
    # n(phi) = (-sin phi, cos phi) is edge i's outward normal when phi = theta_i + pi,
    # so vertex i+1 supports phi in [theta_i + pi, theta_{i+1} + pi).
    theta = np.remainder(P.edge_directions + PI, 2 * PI)
    order = np.argsort(theta)
    b = theta[order]
    u = V[(order + 1) % n]
    f = PiecewiseSinusoid(b, u)
    phi = np.linspace(0, 2 * PI, 3001)
    support = np.max(V @ np.stack([-np.sin(phi), np.cos(phi)]), axis=0)
    assert np.allclose(f(phi), support, atol=1e-12 * P.size)
    pc = printed_conditions(f)
    assert f.Z == 3 and pc.continuous and pc.positive
    assert not pc.enough_transitions and not pc.holds
    assert any(r.startswith("fewer than four transitions on S^1 (Z = 3") for r in pc.reasons)
    assert not validate_diameter_function(f).valid


def test_rejects_fewer_than_four_transitions_pi_form():
    """One transition in [0, pi): a segment's width, |sin(phi - 0.7)|; Z = 2 on S^1 and d(0.7) = 0."""
    f = function_from_slope_jumps([0.7], [2.0])
    pc = printed_conditions(f)
    assert f.Z == 2 and pc.continuous and pc.period_pi
    assert not pc.enough_transitions and not pc.positive
    v = validate_diameter_function(f)
    assert not v.valid and any("fewer than two transitions" in r for r in v.reasons)
    # One sinusoid on [0, pi): its period-pi extension jumps at 0, the two transitions 0 and pi.
    g = parse_function({"pieces": [{"start": 0, "end": PI, "l": 1.0, "alpha": 0.3}]})
    assert g.Z == 2 and not printed_conditions(g).period_pi and not validate_diameter_function(g).valid
    # One sinusoid on S^1: no transition at all, not positive, not period pi.
    h = parse_function({"pieces": [{"start": 0, "end": 2 * PI, "l": 1.0, "alpha": 0.3}]})
    ph = printed_conditions(h)
    assert h.Z == 0 and not ph.enough_transitions and not ph.positive and not ph.period_pi
    assert not validate_diameter_function(h).valid


@given(convex_polygons(), st.floats(0.3, 0.7))
def test_rejects_minimum_off_the_transitions(P, depth):
    """Three new pieces inside the longest one: a dip whose trough is inside a piece."""
    pieces = pieces_of(P)
    j = int(np.argmax([p["end"] - p["start"] for p in pieces]))
    p = pieces[j]
    s, e = p["start"], p["end"]
    w = e - s
    m1, m2, c = s + w / 4, s + 3 * w / 4, s + w / 2
    size = P.size
    dip = (depth * size, PI - c)  # -depth*size*cos(phi - c): trough at c
    ys = -depth * size * math.cos(m1 - c)
    left = sinusoid_through(s, p["l"] * math.cos(s + p["alpha"]), m1, ys)
    right = sinusoid_through(m2, ys, e, p["l"] * math.cos(e + p["alpha"]))
    edited = split_piece(pieces, j, [m1, m2], [left, dip, right])
    f = parse_function({"pieces": edited})
    pc = printed_conditions(f)
    assert pc.continuous and pc.period_pi
    assert not pc.minima_on_transitions and not pc.holds
    assert any(r.startswith(f"a minimum off the transitions at phi = {c:.6g}") for r in pc.reasons), pc.reasons
    assert not pc.positive  # a positive sinusoid has no interior minimum
    assert not validate_diameter_function(f).valid


@given(convex_polygons(), st.floats(0.02, 0.2))
def test_rejects_maximum_on_a_transition(P, drop):
    """Cut a piece at its crest and make d fall faster after it: a maximum on a transition."""
    d = diameter_function(P)
    pieces = pieces_of(P)
    crest = float(d.maxima[0])
    j = next(i for i, p in enumerate(pieces) if p["start"] < crest < p["end"])
    p = pieces[j]
    e = p["end"]
    m = 0.5 * (crest + e)
    val = lambda x: p["l"] * math.cos(x + p["alpha"])  # noqa: E731
    vm = val(m) * (1 - drop)
    edited = split_piece(pieces, j, [crest, m], [(p["l"], p["alpha"]), sinusoid_through(crest, val(crest), m, vm),
                                                 sinusoid_through(m, vm, e, val(e))])
    f = parse_function({"pieces": edited})
    pc = printed_conditions(f)
    assert pc.continuous and pc.period_pi and pc.positive and pc.minima_on_transitions
    assert not pc.no_maximum_on_transition and not pc.holds
    assert any(r.startswith(f"a maximum on a transition at phi = {crest:.6g}") for r in pc.reasons), pc.reasons
    v = validate_diameter_function(f)
    assert not v.valid
    assert any(f"at the transition phi = {crest:.6g} (a maximum)" in r for r in v.reasons), v.reasons


# -- the printed conditions are not sufficient ------------------------------------------------------
def test_counterexample_passes_every_printed_condition():
    f = downward_kink_counterexample(0.25)
    pc = printed_conditions(f)
    assert pc.holds and pc.reasons == ()
    assert f.Z == 6
    assert np.allclose(np.sort(np.remainder(f.minima, PI)), [0, 0, PI / 2, PI / 2], atol=1e-12)
    assert len(f.maxima_on_transitions) == 0
    # and it is what it claims to be: |sin| + |cos| - |sin(phi - pi/8)| / 4
    phi = np.linspace(0, 2 * PI, 5000)
    assert np.allclose(f(phi), np.abs(np.sin(phi)) + np.abs(np.cos(phi)) - 0.25 * np.abs(np.sin(phi - PI / 8)),
                       atol=1e-14)


def test_counterexample_is_rejected_by_the_corrected_check():
    v = validate_diameter_function(downward_kink_counterexample(0.25))
    assert not v.valid and v.polygon is None
    assert v.reasons == ("the slope jumps down by 0.5 at the transition phi = 0.392699 (a kink, not a maximum); "
                         "a polygon's d jumps up by t(phi) > 0 at every transition (Lemma 2), so no polygon has it",)
    assert np.allclose(v.slope_jumps, [2, -0.5, 2], atol=1e-14)


def test_counterexample_exactly_in_sympy():
    """f = |sin| + |cos| - |sin(phi - pi/8)|/4, piece by piece, exactly."""
    x = sp.symbols("phi", real=True)
    q = sp.Rational(1, 4)
    # On (0, pi/8): sin>0, cos>0, sin(phi - pi/8)<0; (pi/8, pi/2): all >0; (pi/2, pi): cos<0.
    f0 = sp.sin(x) + sp.cos(x) + q * sp.sin(x - sp.pi / 8)
    f1 = sp.sin(x) + sp.cos(x) - q * sp.sin(x - sp.pi / 8)
    f2 = sp.sin(x) - sp.cos(x) - q * sp.sin(x - sp.pi / 8)
    a, b = sp.pi / 8, sp.pi / 2
    # continuous at the transitions, and period pi: f2(pi) = f0(0)
    assert sp.simplify(f0.subs(x, a) - f1.subs(x, a)) == 0
    assert sp.simplify(f1.subs(x, b) - f2.subs(x, b)) == 0
    assert sp.simplify(f2.subs(x, sp.pi) - f0.subs(x, 0)) == 0
    s0, s1, s2 = (sp.diff(g, x) for g in (f0, f1, f2))
    jump = sp.nsimplify(sp.simplify(s1.subs(x, a) - s0.subs(x, a)))
    assert jump == -sp.Rational(1, 2)  # t(pi/8) would be -1/2 < 0: no polygon (Lemma 2)
    # pi/8 is a kink: d rises on both sides (slopes sqrt(2) sin(pi/8) +- 1/4 > 0)
    assert sp.N(s0.subs(x, a)) > 0 and sp.N(s1.subs(x, a)) > 0
    # minima at 0 and pi/2 (slope - then +), jumps +2 there
    assert sp.N(s2.subs(x, sp.pi)) < 0 < sp.N(s0.subs(x, 0))
    assert sp.N(s1.subs(x, b)) < 0 < sp.N(s2.subs(x, b))
    assert sp.simplify(s0.subs(x, 0) - s2.subs(x, sp.pi)) == 2
    assert sp.simplify(s2.subs(x, b) - s1.subs(x, b)) == 2
    # positive: a sinusoid's minimum on an interval is at an end unless it dips below 0
    ends = [f0.subs(x, 0), f0.subs(x, a), f1.subs(x, b), f2.subs(x, sp.pi)]
    assert min(sp.N(v) for v in ends) > 0.7
    # exactly one crest per piece on (pi/8, pi/2) and (pi/2, pi): maxima off Phi
    assert sp.N(s1.subs(x, a)) > 0 > sp.N(s1.subs(x, b))
    assert sp.N(s2.subs(x, b)) > 0 > sp.N(s2.subs(x, sp.pi))


@given(convex_polygons())
def test_every_polygon_slope_jump_is_its_positive_t(P):
    """Why the counterexample has no polygon: for every polygon, slope jump = t > 0 (Lemma 2)."""
    d = diameter_function(P)
    assert np.all(d.perimeters > 0)
    assert np.all(np.abs(d.slope_jumps - d.perimeters) <= 1e-7 * P.size)


def test_printed_construction_fails_on_the_counterexample():
    f = downward_kink_counterexample(0.25)
    pc = printed_construction(f)
    assert np.allclose(np.sort(pc.half_lengths), [-0.25, 1, 1], atol=1e-12)
    assert not pc.is_convex_polygon
    cmp = compare_functions(f, diameter_function(pc.polygon))
    assert not cmp.equal and cmp.max_sample_error > 0.1
    # Taking the lengths' absolute values (a convex polygon) is wrong too.
    Q = polygon_from_slope_jumps(pc.orientations % PI, 2 * np.abs(pc.half_lengths))
    assert compare_functions(f, diameter_function(Q)).max_sample_error > 0.1


@given(convex_polygons(), st.floats(0.1, 0.9), st.floats(0.05, 0.45))
def test_downward_kinks_pass_the_printed_conditions_but_are_invalid(P, frac, rel):
    """A family of counterexamples: any polygon's d plus a small downward jump inside a rising piece."""
    d = diameter_function(P)
    pieces = pieces_of(P)
    j = int(np.argmax([p["end"] - p["start"] for p in pieces]))
    p = pieces[j]
    psi = p["start"] + frac * (p["end"] - p["start"])
    slope = abs(float(d.derivative(psi)))
    assume(slope > 1e-3 * P.size)
    t = np.append(d.transitions, psi)
    c = np.append(d.perimeters, -2 * rel * min(slope, float(d.minima_values.min())))
    f = function_from_slope_jumps(t, c)
    pc = printed_conditions(f)
    assume(pc.holds)  # the perturbation must not move a crest onto a transition
    v = validate_diameter_function(f)
    assert not v.valid
    assert any(f"phi = {psi:.6g} (a kink, not a maximum)" in r for r in v.reasons), v.reasons


# -- the corrected theorem --------------------------------------------------------------------------
signed_jumps = st.lists(st.tuples(st.floats(0.02, 1.0), st.floats(0.01, 2.0), st.booleans()), min_size=2, max_size=8)


@given(signed_jumps, st.floats(0, PI))
def test_corrected_check_is_sound_and_implies_printed(items, offset):
    """Random functions with signed slope jumps: valid exactly when every jump is positive."""
    gaps = np.array([g for g, _, _ in items])
    phis = np.remainder(offset + np.cumsum(gaps) / gaps.sum() * PI, PI)
    c = np.array([m if pos else -m for _, m, pos in items])
    f = function_from_slope_jumps(phis, c)
    v = validate_diameter_function(f)
    if v.valid:
        # valid means: d of the returned polygon is f, and the printed conditions hold
        assert np.all(c > 0)
        assert compare_functions(f, diameter_function(v.polygon)).equal
        assert v.printed.holds
    assert v.valid == bool(np.all(c > 0))


def test_literal_adjacent_maxima_reading_needs_one_maximum():
    """The outline read literally builds the edges between adjacent maxima only."""
    obtuse = diameter_function(Polygon(shapes.OBTUSE))
    assert len(obtuse.maxima) == 1
    lit = printed_construction(obtuse.to_dict(), span="adjacent-maxima")
    assert compare_functions(obtuse, diameter_function(lit.polygon)).equal
    house = diameter_function(Polygon(shapes.HOUSE))
    assert len(house.maxima) == 2
    lit = printed_construction(house.to_dict(), span="adjacent-maxima")
    assert len(lit.orientations) < house.Z
    assert not compare_functions(house, diameter_function(lit.polygon)).equal
    assert compare_functions(house, diameter_function(printed_construction(house.to_dict()).polygon)).equal


@pytest.mark.parametrize("name", sorted(shapes.ALL))
def test_canonical_shapes_round_trip(name):
    P = Polygon(shapes.ALL[name])
    v = validate_diameter_function(diameter_function(P))
    assert v.valid and v.comparison.max_sample_error <= REL_TOL
    # The construction is (P + (-P)) / 2, so by Brunn-Minkowski its area is at least P's,
    # with equality exactly for centrally symmetric P.
    symmetric = name in ("unit_square", "rectangle", "regular_hexagon", "parallelogram")
    assert v.polygon.area >= P.area * (1 - 1e-12)
    assert math.isclose(v.polygon.area, P.area, rel_tol=1e-9) == symmetric


def test_jumps_near_the_length_tolerance_are_still_realised():
    """A jump of a few length tolerances: its half-edges would vanish in the hull, so it goes on one side."""
    f = function_from_slope_jumps([0.0, 1.0, 2.0, 2.5], [1.0, 1.0, 4e-9, 0.7])
    assert f.Z == 8
    v = validate_diameter_function(f)
    assert v.valid, v.reasons
    assert v.polygon.n == 7  # three edge pairs and one single edge
    assert compare_functions(f, diameter_function(v.polygon)).max_error <= REL_TOL


def test_large_polygon_round_trip():
    rng = np.random.default_rng(7)
    a = np.sort(rng.uniform(0, 2 * PI, 20000))
    P = Polygon(np.column_stack([3 * np.cos(a), np.sin(a)]) + [1e3, 0])
    v = validate_diameter_function(diameter_function(P))
    assert v.valid and v.comparison.max_error <= REL_TOL


def test_polygon_with_diameter_function_raises_with_reasons():
    from shapediam import InvalidDiameterFunctionError
    from shapediam.shape.validity import polygon_with_diameter_function

    d = diameter_function(Polygon(shapes.HOUSE))
    assert compare_functions(d, diameter_function(polygon_with_diameter_function(d))).equal
    with pytest.raises(InvalidDiameterFunctionError, match="slope jumps down") as info:
        polygon_with_diameter_function(downward_kink_counterexample())
    assert len(info.value.reasons) == 1


# -- review fixes ------------------------------------------------------------------------------
# A thin parallelogram's function: transitions 0.437 and 2.965, slope jumps 4.85e-9 and 1.29
# (the reviewer's case; its polygon would be ~2.4e-9 wide for a size of 0.65).
THIN_PARALLELOGRAM = [
    {"start": 0.0, "end": 0.43694397267150126, "l": 0.645459932289619, "alpha": -1.3940807894903755},
    {"start": 0.43694397267150126, "end": 2.9648771184507874, "l": 0.645459936258367, "alpha": -1.394080793821406},
    {"start": 2.9648771184507874, "end": 3.141592653589793, "l": 0.645459932289619, "alpha": 1.7475118640994176},
]


def test_too_thin_positive_function_is_invalid_with_a_reason_not_an_error():
    v = validate_diameter_function(THIN_PARALLELOGRAM)
    assert not v.valid and v.polygon is None
    assert len(v.reasons) == 1 and "thinner than the length tolerance" in v.reasons[0]
    assert np.all(v.slope_jumps > 0)  # positive jumps: the function is well formed
    # the same shape 1000 times thicker is realised and certified
    w = validate_diameter_function(function_from_slope_jumps(v.transitions, [1e3 * v.slope_jumps[0], v.slope_jumps[1]]))
    assert w.valid and w.comparison.equal


def test_a_left_limit_is_reported_as_one():
    # d = cos(phi) on [0, pi): d(0) = 1, and it falls to -1 as phi -> pi from the left.
    v = validate_diameter_function([{"start": 0.0, "end": PI, "l": 1.0, "alpha": 0.0}])
    assert "not positive: d(pi-) = -1" in v.reasons
    assert not any("d(0) = -1" in r for r in v.reasons + v.printed.reasons)
    f = parse_function({"pieces": [{"start": 0.0, "end": PI, "l": 1.0, "alpha": 0.0}]})
    assert f(0.0) == pytest.approx(1.0) and f(PI - 1e-12) == pytest.approx(-1.0)
    # on S^1 the trough at pi is a value there, not a limit
    v2 = validate_diameter_function([{"start": 0.0, "end": 2 * PI, "l": 1.0, "alpha": 0.0}])
    assert "not positive: d(3.14159) = -1" in v2.reasons
    # and the period failure is reported where the difference is, not at a zero of it
    per = [r for r in v2.reasons if r.startswith("not period pi")]
    assert per and "= -2 at" in per[0]


def test_construction_names_import_from_validity_in_either_order():
    import subprocess
    import sys

    import shapediam.shape.construction as c
    import shapediam.shape.validity as v

    for name in c.__all__:
        assert getattr(v, name) is getattr(c, name) and name in v.__all__
    for first in ("shapediam.shape.construction", "shapediam.shape.validity"):
        code = (f"import {first}; from shapediam.shape.validity import polygon_from_slope_jumps, compare_functions, "
                "printed_construction; from shapediam.shape.construction import PrintedConstruction")
        subprocess.run([sys.executable, "-c", code], check=True)


def test_tiny_edge_absorbed_by_two_long_edges_at_a_small_angle():
    # The two long edges are 1e-4 rad apart (sin 1e-4: far above ANGLE_TOL, the
    # tolerance policy's "parallel"); the tiny jump's closure shift (~1e-8) fits
    # in them, so the function is realised and certified.
    # 5e-9: above the length tolerance (a real transition, not merged away),
    # below the hull's resolution for a half-edge (so it must be absorbed)
    f = function_from_slope_jumps([0.0, 1e-4, PI / 2], [1.0, 1.0, 5e-9])
    assert f.transitions_mod_pi()[0].shape == (3,)
    v = validate_diameter_function(f)
    assert v.valid and v.comparison.equal
    assert compare_functions(f, diameter_function(v.polygon)).equal
