"""Piecewise sinusoids on S^1 (shapediam.geometry.functions): the function type and its file.

Whether such a function is a polygon's diameter function (Theorem 1) is tested in
``tests/shape/test_validity.py``; here, that the type represents a function
exactly: a polygon's diameter function read into it gives the polygon's widths,
its transitions and slope jumps (Lemma 2: ``t``), the same function in either
form and after merging, and malformed input is an error that names the fault.
"""

import math
import pickle

import numpy as np
import pytest
from hypothesis import example, given
from hypothesis import strategies as st

from shapediam import FileFormatError, InvalidInputError, Polygon, diameter_function, width_bruteforce
from shapediam.geometry.functions import PiecewiseSinusoid, function_records, parse_function, read_function
from shapediam.tolerance import ANGLE_TOL, REL_TOL
from tests import shapes
from tests.strategies import convex_polygons

PI = math.pi


def pieces_of(P):
    return diameter_function(P).to_dict()["pieces"]


@given(convex_polygons())
def test_a_polygons_function_gives_its_widths_and_transitions(P):
    d = diameter_function(P)
    f = PiecewiseSinusoid.from_diameter_function(d)
    assert f.form == "pi" and f.Z == 2 * d.Z
    x = np.random.default_rng(0).uniform(-2 * PI, 4 * PI, 2000)
    assert np.max(np.abs(f(x) - width_bruteforce(P.vertices, x))) <= 10 * REL_TOL * P.size
    # Lemma 2: the slope of d jumps up by t(phi), the edge length at phi, at each transition.
    phi, jumps = f.transitions_mod_pi()
    np.testing.assert_allclose(phi, d.transitions, rtol=0, atol=ANGLE_TOL)
    np.testing.assert_allclose(jumps, d.perimeters, rtol=0, atol=10 * REL_TOL * P.size)
    # continuous: no value jumps, and the infimum is the smallest width at a transition
    assert np.all(np.abs(f.value_jumps) <= f.tol)
    assert f.minimum[0] == pytest.approx(float(np.min(d(d.transitions))), abs=10 * REL_TOL * P.size)


# A triangle whose transition 2.0853... has its copy 5.2269... reduce mod pi to just below
# it: to_diameter_function took the piece before it there, before it looked up by index.
TRIANGLE = [[-0.9211396128545944, -1.0711583145172316], [0.49950487665816107, 0.13151302771744056],
            [-0.16285020026259664, 1.3031341195147845]]


@given(convex_polygons())
@example(Polygon(TRIANGLE))
def test_the_forms_and_the_round_trips_agree(P):
    f = parse_function({"pieces": pieces_of(P)})
    s1 = parse_function({"pieces": f.pieces(2 * PI)})
    back = PiecewiseSinusoid.from_diameter_function(f.to_diameter_function())
    x = np.linspace(0, 2 * PI, 1001)
    for g in (s1, back, parse_function({"pieces": f.pieces()})):
        assert g.Z == f.Z
        np.testing.assert_allclose(g.breakpoints, f.breakpoints, rtol=0, atol=ANGLE_TOL)
        assert np.max(np.abs(g(x) - f(x))) <= 10 * REL_TOL * P.size
    assert s1.form == "2pi" and back.form == "pi"


@given(convex_polygons(), st.floats(0.1, 0.9))
def test_a_breakpoint_without_change_is_merged_away(P, frac):
    pieces = pieces_of(P)
    j = int(np.argmax([p["end"] - p["start"] for p in pieces]))
    p = pieces[j]
    cut = p["start"] + frac * (p["end"] - p["start"])
    split = [{**p, "end": cut}, {**p, "start": cut}]
    f = parse_function({"pieces": pieces})
    g = parse_function({"pieces": (pieces[:j] + split + pieces[j + 1:])[::-1]})  # row order does not matter
    assert np.array_equal(g.breakpoints, f.breakpoints) and np.array_equal(g.vectors, f.vectors)
    assert np.all(g.is_transition)


def test_rectangle_extrema():
    # width 1 at phi = 0, 2 at pi/2 (transitions, minima); the diagonal sqrt(5) inside each piece
    f = PiecewiseSinusoid.from_diameter_function(diameter_function(Polygon(shapes.RECTANGLE)))
    np.testing.assert_allclose(f.transitions, [0, PI / 2, PI, 3 * PI / 2], atol=ANGLE_TOL)
    np.testing.assert_allclose(f.minima, f.transitions, atol=ANGLE_TOL)
    np.testing.assert_allclose(f(f.maxima), [math.sqrt(5)] * 4)
    assert len(f.minima_off_transitions) == 0 and len(f.maxima_on_transitions) == 0
    assert f.minimum_text() == "d(0) = 1" and repr(f) == "PiecewiseSinusoid(Z=4, form='pi')"


def test_an_infimum_approached_from_the_left_is_a_limit():
    # cos(phi) on [0, pi): d(0) = 1, falling to -1 as phi -> pi from the left.
    f = parse_function({"pieces": [{"start": 0.0, "end": PI, "l": 1.0, "alpha": 0.0}]})
    assert f.minimum_text() == "d(pi-) = -1"
    assert f(0.0) == pytest.approx(1.0) and f(PI - 1e-12) == pytest.approx(-1.0)
    # on S^1 the trough at pi is a value there
    g = parse_function({"pieces": [{"start": 0.0, "end": 2 * PI, "l": 1.0, "alpha": 0.0}]})
    assert g.minimum_text() == "d(3.14159) = -1" and g.Z == 0


# -- malformed input ------------------------------------------------------------------------------
@pytest.mark.parametrize("data, err, needle", [
    ([], FileFormatError, "'pieces'"),
    ({"pieces": []}, FileFormatError, "non-empty"),
    ({"pieces": [1]}, FileFormatError, "piece 0 must be an object"),
    ({"pieces": [{"start": 0, "end": PI, "l": 1}]}, FileFormatError, "'alpha'"),
    ({"pieces": [{"start": 0, "end": PI, "l": "1", "alpha": 0}]}, FileFormatError, "number"),
    ({"pieces": [{"start": 0, "end": PI, "l": True, "alpha": 0}]}, FileFormatError, "number"),
    ({"pieces": [{"start": 0, "end": PI, "l": float("nan"), "alpha": 0}]}, InvalidInputError, "finite"),
    ({"pieces": [{"start": 0, "end": PI, "l": 0.0, "alpha": 0}]}, InvalidInputError, "l > 0"),
    ({"pieces": [{"start": 0, "end": PI, "l": -1.0, "alpha": 0}]}, InvalidInputError, "l > 0"),
    ({"pieces": [{"start": 0, "end": 1, "l": 1, "alpha": 0}, {"start": 1.1, "end": PI, "l": 1, "alpha": 0}]},
     InvalidInputError, "gap"),
    ({"pieces": [{"start": 0, "end": 1.2, "l": 1, "alpha": 0}, {"start": 1.1, "end": PI, "l": 1, "alpha": 0}]},
     InvalidInputError, "overlapping"),
    ({"pieces": [{"start": 0.1, "end": PI, "l": 1, "alpha": 0}]}, InvalidInputError, "start at 0"),
    ({"pieces": [{"start": 0, "end": 2.0, "l": 1, "alpha": 0}]}, InvalidInputError, "cover"),
    ({"pieces": [{"start": 0, "end": 0, "l": 1, "alpha": 0}, {"start": 0, "end": PI, "l": 1, "alpha": 0}]},
     InvalidInputError, "empty"),
])
def test_malformed_functions_raise_clear_errors(data, err, needle):
    with pytest.raises(err, match=needle):
        parse_function(data)


def test_a_list_of_records_is_read_with_function_records(tmp_path):
    one = {"pieces": pieces_of(Polygon(shapes.HOUSE))}
    assert function_records([one, one]) == ([one, one], True) and function_records(one) == ([one], False)
    with pytest.raises(FileFormatError, match="list of 2 function records"):
        parse_function([one, one])
    path = tmp_path / "f.json"
    path.write_text('{"pieces": [{"start": 0, "end": 2.0, "l": 1, "alpha": 0}]}')
    with pytest.raises(InvalidInputError, match="f.json.*cover"):  # the message names the file
        read_function(path)


def test_pickles_of_the_old_module_path_load():
    # Pickles written before the move name shapediam.shape.validity (or the flat shapediam.validity).
    f = parse_function({"pieces": pieces_of(Polygon(shapes.HOUSE))})
    data = pickle.dumps(f, protocol=0)
    assert b"shapediam.geometry.functions\n" in data
    for old in (b"shapediam.shape.validity", b"shapediam.validity"):
        g = pickle.loads(data.replace(b"shapediam.geometry.functions\n", old + b"\n"))
        assert type(g) is PiecewiseSinusoid and repr(g) == repr(f)
        assert np.array_equal(g.breakpoints, f.breakpoints) and np.array_equal(g.vectors, f.vectors)
