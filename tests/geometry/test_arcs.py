"""Generalized polygons (issue 12): the part, its support function and its exact diameter function."""

import math
import re

import numpy as np
import pytest
from hypothesis import given

from shapediam import Polygon, diameter_function
from shapediam.errors import DegenerateGeometryError, GeometryError, InvalidInputError, ShapediamError
from shapediam.geometry import (GeneralizedPolygon, arc_width_bruteforce, disc, filleted_polygon,
                                generalized_diameter_function, reuleaux_polygon)
from shapediam.recognition.squeeze import TransferFunction
from shapediam.tolerance import length_tol
from tests import shapes
from tests.strategies_arcs import generalized_polygons

GRID = np.linspace(0, 2 * math.pi, 4096, endpoint=False)


def _part(rec):
    return GeneralizedPolygon(rec["vertices"], rec["bulges"])


@pytest.mark.parametrize("name", sorted(shapes.CURVED))
def test_exact_pieces_match_the_brute_force_support_function(name):
    g = _part(shapes.CURVED[name])
    d = generalized_diameter_function(g)
    assert np.max(np.abs(d(GRID) - arc_width_bruteforce(g, GRID))) <= length_tol(g.size)
    assert np.max(np.abs(g.width(GRID) - arc_width_bruteforce(g, GRID))) <= length_tol(g.size)


@pytest.mark.parametrize("name, width", [("disc", 2.0), ("reuleaux_triangle", 2.0), ("reuleaux_pentagon", 2.0)])
def test_curves_of_constant_width_have_one_plateau_and_barbier_perimeter(name, width):
    g = _part(shapes.CURVED[name])
    d = generalized_diameter_function(g)
    assert np.all(d.l == 0) and np.allclose(d.c, width, rtol=1e-12)
    assert d.plateaus.shape == (1, 3) and d.plateaus[0, 1] - d.plateaus[0, 0] == pytest.approx(math.pi)
    assert len(d.minima) == len(d.maxima) == 0
    assert d.integral() == pytest.approx(math.pi * width, rel=1e-12) == g.perimeter


def test_filleted_square_pieces_are_the_opposite_corner_arcs():
    g = _part(shapes.FILLETED_SQUARE)
    d = generalized_diameter_function(g)
    assert d.transitions.tolist() == pytest.approx([0.0, math.pi / 2])
    # Between the sides both jaws sit on corner arcs of radius 1/2 whose centres are sqrt(2) apart.
    assert d.c.tolist() == pytest.approx([1.0, 1.0]) and d.l.tolist() == pytest.approx([math.sqrt(2)] * 2)
    assert d.slope_jumps.tolist() == pytest.approx([2.0, 2.0])  # two parallel sides of length 1
    assert d.minima.tolist() == pytest.approx([0.0, math.pi / 2]) and d.minima_values.tolist() == pytest.approx([2, 2])
    assert d.maxima.tolist() == pytest.approx([math.pi / 4, 3 * math.pi / 4])
    assert d.maxima_values.tolist() == pytest.approx([1 + math.sqrt(2)] * 2)
    assert g.perimeter == pytest.approx(4 + math.pi) and d.integral() == pytest.approx(4 + math.pi)
    assert g.area == pytest.approx(4 - (1 - math.pi / 4))


@pytest.mark.parametrize("name", sorted(shapes.ALL))
def test_zero_bulges_give_the_polygon_diameter_function(name):
    P = Polygon(shapes.ALL[name])
    d0, d1 = diameter_function(P), generalized_diameter_function(GeneralizedPolygon(P.vertices))
    assert np.array_equal(d0.transitions, d1.transitions) or np.allclose(d0.transitions, d1.transitions, atol=1e-15)
    assert np.allclose(d0.l, d1.l, rtol=1e-15) and np.allclose(d0.alpha, d1.alpha, atol=1e-15)
    assert np.all(d1.c == 0)
    assert np.allclose(d0.perimeters, d1.slope_jumps, rtol=1e-12, atol=length_tol(P.size))
    assert np.allclose(d0.minima, d1.minima) and np.allclose(d0.maxima, d1.maxima)


def test_a_lens_has_its_minimum_inside_a_piece():
    g = GeneralizedPolygon([[0, 0], [2, 0]], [0.3, 0.3])
    d = generalized_diameter_function(g)
    assert d.minima.tolist() == pytest.approx([0.0], abs=1e-12)
    assert not np.any(np.isclose(d.transitions, 0.0))  # a trough, not a transition
    sagitta = (2 / 2) * 0.3  # chord 2: sagitta = (chord / 2) * b, per arc
    assert d(0.0) == pytest.approx(2 * sagitta, rel=1e-12)


def test_transfer_function_reads_the_generalized_interface():
    # What shapediam.recognition.squeeze needs of a diameter function: minima, maxima, scale and evaluation.
    g = filleted_polygon(shapes.QUADRILATERAL, 0.3)
    d = generalized_diameter_function(g)
    T = TransferFunction(d)
    assert T.n_steps == len(d.minima) == len(d.maxima) == 3
    assert np.allclose(T.step_diameters, d(T.fixed_points))
    assert set(np.round(T.fixed_points, 12)) == set(np.round(d.minima, 12))


@given(generalized_polygons())
def test_properties_over_random_generalized_parts(g):
    d = generalized_diameter_function(g)
    tol = length_tol(g.size)
    assert np.max(np.abs(d(GRID) - arc_width_bruteforce(g, GRID))) <= tol
    assert d.integral() == pytest.approx(g.perimeter, rel=1e-9)  # Cauchy-Barbier
    assert np.all(d.c >= 0) and np.all(d.slope_jumps >= -tol) and np.all(np.abs(d.value_jumps) <= tol)
    # The slope jumps are the summed lengths of the segments of each orientation.
    seg = ~g.is_arc
    orient = np.remainder(np.arctan2(*(np.roll(g.vertices, -1, axis=0) - g.vertices)[:, ::-1].T), math.pi)
    for x, J in zip(d.transitions, d.slope_jumps):
        near = seg & (np.abs(np.remainder(orient - x + math.pi / 2, math.pi) - math.pi / 2) <= 1e-9)
        assert J == pytest.approx(float(g.edge_lengths[near].sum()), abs=1e-8 * g.size)
    h = 1e-6
    for x in d.minima:
        assert d(x) <= min(d(x - h), d(x + h)) + tol
    for x in d.maxima:
        assert d(x) >= max(d(x - h), d(x + h)) - tol


@pytest.mark.parametrize("vertices, bulges, error, needle", [
    ([[0, 0], [1, 0], [1, 1]], [0, -0.2, 0], GeometryError, "inward arc"),
    ([[0, 0], [1, 0], [1, 1], [0.9, 0.2]], None, GeometryError, "reflex turn"),
    ([[0, 0], [1, 0], [0, 1]], [0, 0], GeometryError, "one number per edge"),
    ([[0, 0], [1, 0], [0, 1]], [0, float("nan"), 0], GeometryError, "not a finite"),
    ([[0, 0], [1, 0], [1, 0], [0, 1]], [0, 0, 0, 0], GeometryError, "coincide"),
    ([[0, 0], [1, 0]], [0, 0], DegenerateGeometryError, "no interior"),
    ([[0, 0]], [1], GeometryError, "at least two"),
    # Arcs so large that the boundary turns more than once.
    ([[0, 0], [1, 0], [0, 1]], [3, 3, 3], GeometryError, "not convex"),
    ([[0, 0], [0, 1], [1, 0]], None, GeometryError, "not convex"),  # clockwise
])
def test_non_convex_or_malformed_parts_are_clear_errors(vertices, bulges, error, needle):
    with pytest.raises(error) as info:
        GeneralizedPolygon(vertices, bulges)
    assert needle in str(info.value) and isinstance(info.value, ShapediamError)


def test_large_bulges_are_allowed_when_convex():
    # b > 1: an arc of more than half a circle; with its partner it is still a disc.
    g = GeneralizedPolygon([[0, 0], [1, 0]], [2.0, 0.5])
    d = generalized_diameter_function(g)
    assert np.allclose(d(GRID), 2 * g.radii[0], rtol=1e-12) and np.allclose(g.radii, 0.625)


def test_constructors_check_their_arguments():
    with pytest.raises(InvalidInputError):
        reuleaux_polygon(4)
    with pytest.raises(InvalidInputError):
        disc(-1)
    with pytest.raises(InvalidInputError, match="too large"):
        filleted_polygon(shapes.UNIT_SQUARE, 0.6)
    assert filleted_polygon(shapes.UNIT_SQUARE, 0.5).n == 4  # sides used up: four quarter circles, a disc
    assert np.allclose(generalized_diameter_function(filleted_polygon(shapes.UNIT_SQUARE, 0.5))(GRID), 1.0)


def test_parts_are_immutable_and_approximations_converge():
    g = reuleaux_polygon(3, 2.0)
    with pytest.raises(AttributeError):
        g.foo = 1
    with pytest.raises(ValueError):
        g.vertices[0, 0] = 5.0
    d = generalized_diameter_function(g)
    errs = [np.max(np.abs(diameter_function(g.approximating_polygon(k))(GRID) - d(GRID))) for k in (8, 16, 32)]
    assert errs[0] > errs[1] > errs[2] and errs[1] / errs[2] == pytest.approx(4, rel=0.2)  # O(k^-2)


def test_bench_arcs_results_are_what_the_claims_row_says():
    import json
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    res = json.loads((root / "paper_repro" / "results" / "bench_arcs.json").read_text(encoding="utf-8"))
    s = res["summary"]
    row = next(line for line in (root / "paper_repro" / "claims" / "60-rg-generalized.md").read_text(
        encoding="utf-8").splitlines() if line.startswith("| RG-4-arcs-bench"))
    # The sagitta argument: error ~ k^-2.
    assert -2.1 < s["filleted_12gon_error_slope"] < -1.9 and -2.1 < s["reuleaux_pentagon_error_slope"] < -1.9
    for key in ("filleted_12gon_error_slope", "reuleaux_pentagon_error_slope"):
        assert f"{s[key]:.2f}".replace("-", "−") in row
    assert f"{s['largest_n_approx16_over_exact']:.1f}x" in row
    big = [r for r in res["rows"] if "n" in r]
    assert [r["n"] for r in big] == [100, 1000, 10000, 100000]
    # The errors shrink with k on both parts, and are what the approximation's own diameter function gives.
    for part in ("filleted 12-gon", "Reuleaux pentagon"):
        errs = [r["max_rel_error"] for r in res["rows"] if r["part"] == part]
        assert all(a > b for a, b in zip(errs, errs[1:]))


def test_bench_arcs_sweep_runs_on_a_small_case():
    from paper_repro.bench_arcs import _k_sweep

    rows = _k_sweep("disc", disc(1.0), np.linspace(0, math.pi, 256, endpoint=False), [4, 8])
    assert rows[0]["max_rel_error"] > rows[1]["max_rel_error"] > 0
    # Two half circles of 8 chords each: a regular 16-gon, whose width falls to 2 cos(pi / 16).
    assert rows[1]["max_rel_error"] == pytest.approx(2 * (1 - math.cos(math.pi / 16)), rel=1e-6)


# -- review of issue 12: nearly flat arcs, bulge types, partial perimeters --------------------------
TRI = [[0, 0], [1, 0], [0.5, 0.866]]


@pytest.mark.parametrize("b", [1e-10, 1e-12, 1e-320, -1e-15])
def test_a_bulge_whose_sagitta_is_below_the_length_tolerance_is_a_straight_edge(b):
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no overflow warnings from the radius or the centre
        g = GeneralizedPolygon(TRI, [0, b, 0])
        d = generalized_diameter_function(g)
    assert list(g.bulges) == [0, 0, 0] and not g.is_arc.any()
    sharp = diameter_function(Polygon(TRI))
    assert np.max(np.abs(d(GRID) - sharp(GRID))) <= length_tol(g.size)


@pytest.mark.parametrize("b", [2.5e-9, 1e-8])
def test_a_bulge_too_flat_to_compute_but_not_straight_is_refused_naming_the_edge(b):
    with pytest.raises(GeometryError, match=r"bulge 1 \(edge 1 to 2\) .* nearly flat .* write 0"):
        GeneralizedPolygon(TRI, [0, b, 0])


def test_a_small_but_computable_bulge_stays_an_arc_within_tolerance_of_brute_force():
    g = GeneralizedPolygon(TRI, [0, 1e-5, 0])
    d = generalized_diameter_function(g)
    assert g.is_arc[1]
    assert np.max(np.abs(d(GRID) - arc_width_bruteforce(g, GRID))) <= length_tol(1.0)


@pytest.mark.parametrize("bad, shown", [("a", "'a'"), (1j, "1j"), ("0.2", "'0.2'"), (True, "True"),
                                        (None, "None")])
def test_bulges_that_are_not_numbers_are_refused_as_in_a_parts_file(bad, shown):
    from shapediam.errors import InvalidTypeError

    with pytest.raises(InvalidTypeError, match=r"bulges\[0\] must be a number, got " + re.escape(shown)):
        GeneralizedPolygon(TRI, [bad, 0, 0])
    assert issubclass(InvalidTypeError, ShapediamError)


@pytest.mark.parametrize("deg", [60, 130, 140, 155])
def test_partial_perimeters_of_a_sector_are_never_negative(deg):
    # These sectors' slope jumps came out as -8.9e-16 etc. by rounding: a sum of lengths is >= 0.
    a = math.radians(deg)
    g = GeneralizedPolygon([[0, 0], [1, 0], [math.cos(a), math.sin(a)]], [0, math.tan(a / 4), 0])
    d = generalized_diameter_function(g)
    assert np.all(d.slope_jumps >= 0) and all(p >= 0 for p in d.to_dict()["perimeters"])
    # The segments' lengths (two radii, both 1) are still reported exactly where they are.
    assert sum(d.slope_jumps) == pytest.approx(2.0)
