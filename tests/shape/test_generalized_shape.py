"""The analogs of Theorems 1-3 for generalized polygons (issue 12, items 2 and 3)."""

import math

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings

from shapediam.errors import InvalidDiameterFunctionError, InvalidInputError, UniqueFamilyError
from shapediam.geometry import GeneralizedPolygon, disc, generalized_diameter_function, reuleaux_polygon
from shapediam.shape import (ArcSinusoid, determined_by_d, generalized_family, parse_generalized_function,
                             part_with_diameter_function, validate_generalized)
from shapediam.tolerance import length_tol
from shapediam.shape.validity import downward_kink_counterexample
from tests import shapes
from tests.strategies_arcs import filleted_polygons, generalized_polygons, reuleaux_polygons

GRID = np.linspace(0, math.pi, 2048, endpoint=False)


def _part(rec):
    return GeneralizedPolygon(rec["vertices"], rec["bulges"])


def _pieces(f: ArcSinusoid):
    l = np.hypot(f.vectors[:, 0], f.vectors[:, 1])
    alpha = np.arctan2(f.vectors[:, 0], f.vectors[:, 1])
    return f.breakpoints, f.ends, l, alpha, f.c


@pytest.mark.parametrize("name", sorted(shapes.CURVED))
def test_every_canonical_curved_part_has_a_valid_function_and_a_part_is_built(name):
    d = generalized_diameter_function(_part(shapes.CURVED[name]))
    v = validate_generalized(d)
    assert v.valid and v.reasons == () and v.max_error <= 1e-12
    assert np.allclose(generalized_diameter_function(v.part)(GRID), d(GRID), atol=length_tol(d.scale))
    # The built part is centrally symmetric about its vertex mean m: h(u) - h(-u) = 2 m . u.
    nu = GRID + math.pi / 2
    m = v.part.vertices.mean(axis=0)
    odd = v.part.support(nu) - v.part.support(nu + math.pi) - 2 * (m[0] * np.cos(nu) + m[1] * np.sin(nu))
    assert np.allclose(odd, 0, atol=1e-12)


@settings(max_examples=25)
@given(generalized_polygons())
def test_sufficiency_and_necessity_over_random_parts(g):
    d = generalized_diameter_function(g)
    v = validate_generalized(d)  # necessity: a part's d passes
    assert v.valid, v.reasons
    part = v.part  # sufficiency: and the part built from it has it
    assert np.max(np.abs(generalized_diameter_function(part)(GRID) - d(GRID))) <= length_tol(d.scale)


def test_negative_density_is_refused():
    # Lower the density of one piece of a polygon's function by eps and keep f continuous:
    # u' = u + du with du . n(s) = du . n(e) = eps.
    d = generalized_diameter_function(GeneralizedPolygon(shapes.REGULAR_HEXAGON))
    f = ArcSinusoid.from_function(d)
    s, e = f.breakpoints[1], f.ends[1]
    eps = 0.01
    N = np.array([[-math.sin(s), math.cos(s)], [-math.sin(e), math.cos(e)]])
    du = np.linalg.solve(N, [eps, eps])
    u = f.vectors.copy()
    u[1] += du
    c = f.c.copy()
    c[1] -= eps
    g = ArcSinusoid(f.breakpoints, u, c, f.period)
    assert np.all(np.abs(g.value_jumps) <= g.tol)
    v = validate_generalized(g)
    assert not v.valid and any("negative density" in r for r in v.reasons)
    with pytest.raises(InvalidDiameterFunctionError) as info:
        part_with_diameter_function(g)
    assert info.value.reasons == list(v.reasons)


def test_downward_slope_jump_and_discontinuity_and_period_are_refused():
    cx = downward_kink_counterexample()
    pieces = cx.pieces() if callable(getattr(cx, "pieces", None)) else cx
    rows = np.array([[p["start"], p["end"], p["l"], p["alpha"]] for p in pieces])
    f = ArcSinusoid.from_pieces(*rows.T, np.zeros(len(rows)))
    v = validate_generalized(f)
    assert not v.valid and any("negative point mass" in r for r in v.reasons)
    # A jump: a constant piece beside another constant.
    f = ArcSinusoid.from_pieces([0, 1], [1, math.pi], [0, 0], [0, 0], [1.0, 1.5])
    assert any("not continuous" in r for r in validate_generalized(f).reasons)
    # The 2 pi form of a support function that is not a width: a disc off centre has h = 1 + u . p.
    p = np.array([0.3, 0.1])
    u = np.array([[p[1], -p[0]]] * 1)  # h(nu) with nu = phi + pi/2: u . n(phi) = p . (cos nu, sin nu)
    f = ArcSinusoid(np.array([0.0]), u, np.array([1.0]), 2 * math.pi)
    v = validate_generalized(f)
    assert not v.valid and any("period pi" in r for r in v.reasons)
    f = ArcSinusoid.from_pieces([0], [math.pi], [1.0], [0.0], [0.0])  # cos phi: reaches 0
    assert any("not positive" in r for r in validate_generalized(f).reasons)


def test_the_measure_and_closure_exactly_on_the_filleted_square():
    # Exact pieces (sympy): on (0, pi/2) the jaws touch the arcs about (1/2, 3/2) and (3/2, 1/2),
    # on (pi/2, pi) those about (1/2, 1/2) and (3/2, 3/2); every radius is 1/2.
    phi = sp.symbols("phi", real=True)
    n = sp.Matrix([-sp.sin(phi), sp.cos(phi)])
    half = sp.Rational(1, 2)
    centres = [(sp.Matrix([half, 3 * half]), sp.Matrix([3 * half, half])),
               (sp.Matrix([half, half]), sp.Matrix([3 * half, 3 * half]))]
    exact = [((a - b).dot(n) + 2 * half) for a, b in centres]
    for e in exact:
        assert sp.simplify(e + sp.diff(e, phi, 2) - 1) == 0  # d + d'' = c = r_a + r_b
    jump = sp.diff(exact[1], phi).subs(phi, sp.pi / 2) - sp.diff(exact[0], phi).subs(phi, sp.pi / 2)
    assert jump == 2  # two sides of length 1 at orientation pi/2
    assert sp.simplify(exact[0].subs(phi, sp.pi / 2) - exact[1].subs(phi, sp.pi / 2)) == 0  # continuous
    # Closure over S^1: density c = 1 on each quarter, point mass 2 at each multiple of pi/2.
    full = sum(sp.integrate(sp.exp(sp.I * phi), (phi, a, a + sp.pi / 2)) for a in (0, sp.pi / 2, sp.pi, 3 * sp.pi / 2))
    full += sum(2 * sp.exp(sp.I * a) for a in (0, sp.pi / 2, sp.pi, 3 * sp.pi / 2))
    assert sp.simplify(full) == 0
    # The library's floats agree with the exact pieces and jumps.
    d = generalized_diameter_function(_part(shapes.FILLETED_SQUARE))
    for x in (0.3, 1.1, 2.0, 2.9):
        j = 0 if x < math.pi / 2 else 1
        assert d(x) == pytest.approx(float(exact[j].subs(phi, x)), rel=1e-14)
    assert d.slope_jumps.tolist() == pytest.approx([2.0, float(jump)], rel=1e-14)
    assert abs(ArcSinusoid.from_function(d).closure_moment()) <= 1e-14


def test_what_d_determines_on_the_filleted_square():
    info = determined_by_d(generalized_diameter_function(_part(shapes.FILLETED_SQUARE)))
    assert info["segment_orientations"] == pytest.approx([0.0, math.pi / 2])
    assert info["segment_lengths"] == pytest.approx([2.0, 2.0])
    assert [r[2] for r in info["radius_sums"]] == pytest.approx([1.0, 1.0])
    assert info["perimeter"] == pytest.approx(4 + math.pi) and info["constant_width"] is None


@settings(max_examples=15)
@given(filleted_polygons(), reuleaux_polygons())
def test_theorem3_analog_a_free_parameter_keeps_d(g, r):
    for part in (g, r):
        d = generalized_diameter_function(part)
        areas = []
        for t in (-0.6, 0.0, 0.45):
            q = generalized_family(d, t)
            assert np.max(np.abs(generalized_diameter_function(q)(GRID) - d(GRID))) <= length_tol(d.scale)
            info_q, info_d = determined_by_d(generalized_diameter_function(q)), determined_by_d(d)
            assert info_q["perimeter"] == pytest.approx(info_d["perimeter"], rel=1e-9)
            areas.append(q.area)
        # Different parts: the symmetric one (t = 0) has the largest area (Brunn-Minkowski).
        assert areas[1] > max(areas[0], areas[2]) + 1e-9 * d.scale ** 2


def test_constant_width_disc_and_reuleaux_polygons_share_one_function():
    fs = [generalized_diameter_function(p) for p in (disc(1.0), reuleaux_polygon(3, 2.0), reuleaux_polygon(5, 2.0),
                                                     reuleaux_polygon(7, 2.0, 0.4))]
    for f in fs:
        assert np.allclose(f(GRID), 2.0, rtol=1e-13)
        assert determined_by_d(f)["constant_width"] == pytest.approx(2.0)
        assert determined_by_d(f)["perimeter"] == pytest.approx(2 * math.pi)
    areas = [f.part.area for f in fs]
    assert areas[1] < areas[2] < areas[3] < areas[0] == pytest.approx(math.pi)  # Blaschke-Lebesgue order
    # And the family of the constant function holds non-disc parts of the same width.
    q = generalized_family(fs[0], 0.5)
    assert q.area < math.pi - 1e-6 and np.allclose(generalized_diameter_function(q)(GRID), 2.0, rtol=1e-12)


def test_a_parallelogram_function_has_no_free_parameter():
    d = generalized_diameter_function(GeneralizedPolygon(shapes.PARALLELOGRAM))
    with pytest.raises(UniqueFamilyError):
        generalized_family(d, 0.3)
    with pytest.raises(InvalidInputError):
        generalized_family(d, 1.0)


def test_piece_records_parse_with_c_and_report_their_errors():
    f = parse_generalized_function({"pieces": [{"start": 0, "end": math.pi, "l": 0, "alpha": 0, "c": 2}]})
    assert validate_generalized(f).valid
    g = parse_generalized_function({"pieces": [{"start": 0, "end": math.pi, "l": 1, "alpha": 0}]})
    assert np.all(g.c == 0)
    with pytest.raises(InvalidInputError, match="cover"):
        parse_generalized_function({"pieces": [{"start": 0, "end": 3, "l": 0, "alpha": 0, "c": 2}]}, "x")
    with pytest.raises(InvalidInputError, match="gaps"):
        parse_generalized_function({"pieces": [{"start": 0, "end": 1, "l": 0, "alpha": 0, "c": 2},
                                               {"start": 1.5, "end": math.pi, "l": 0, "alpha": 0, "c": 2}]})


def test_the_zero_function_is_not_positive_rather_than_a_division_by_zero():
    f = ArcSinusoid.from_pieces([0.0], [math.pi], [0.0], [0.0], [0.0])
    v = validate_generalized(f)
    assert not v.valid and v.closure == 0.0 and v.part is None
    assert [r for r in v.reasons if r.startswith("not positive: f(0) = 0")]
    with pytest.raises(InvalidDiameterFunctionError, match="not positive"):
        part_with_diameter_function(f)


def test_slope_jumps_are_computed_once_and_read_only():
    # _atoms reads one jump per piece: recomputing every jump each time made validate quadratic.
    f = ArcSinusoid.from_function(generalized_diameter_function(_part(shapes.CURVED["filleted_square"])))
    assert f.slope_jumps is f.slope_jumps and f.value_jumps is f.value_jumps
    assert not f.slope_jumps.flags.writeable
