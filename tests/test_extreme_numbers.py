"""Extreme but finite numbers: coordinates and amplitudes near 1e308 and 1e-308, option values.

Every command either answers correctly (the same answer as the part at unit
size, lengths scaled) with JSON that holds only finite numbers, or refuses
with exit 2 and one line naming the value out of range.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from shapediam.diameter import diameter_function
from shapediam.errors import GeometryError, InvalidInputError
from shapediam.family import PolygonFamily, is_family_member
from shapediam.polygon import Polygon
from shapediam.validity import validate_diameter_function
from tests.cliutil import run

HEX = np.array([[1.0, 0.0], [0.5, 0.866], [-0.5, 0.866], [-1.0, 0.0], [-0.5, -0.866], [0.5, -0.866]])
PENT = Polygon.regular(5).vertices


def _finite_json(text: str):
    """Parse strictly: Infinity / NaN in the output are a failure."""
    def bad(name):
        raise AssertionError(f"non-finite number {name} in the output")

    return json.loads(text, parse_constant=bad)


def _parts_file(tmp_path, pts, name="p"):
    f = tmp_path / f"{name}.json"
    f.write_text(json.dumps({"parts": [{"name": name, "vertices": np.asarray(pts).tolist()}]}))
    return str(f)


# -- API --------------------------------------------------------------------------------------
@pytest.mark.parametrize("scale", [1e-300, 1e-308, 1e300, 5e307])
def test_family_members_at_extreme_scales(scale):
    # The bounding-box LPs used HiGHS's absolute tolerances: at 1e-300 the box was empty
    # ("high - low < 0"), at 1e300 the LP failed (None); the half-perimeter overflowed at 5e307.
    d = diameter_function(Polygon(PENT * scale))
    members = PolygonFamily.from_diameter(d).sample(3, seed=0)
    assert len(members) == 3
    assert all(is_family_member(Q, d) for Q in members)
    assert all(np.all(np.isfinite(Q.vertices)) for Q in members)


@pytest.mark.parametrize("scale", [1e-300, 2**-1020, 1e-310, 1e300, 2.0**1020])
def test_valid_function_scaled_stays_valid(scale):
    # A valid function with amplitudes scaled by 1e-300 (or into the subnormals) is still valid,
    # and its polygon is the unit answer scaled.
    base = validate_diameter_function(diameter_function(Polygon(HEX)))
    pieces = [{"start": float(s), "end": float(e), "l": float(l) * scale, "alpha": float(a)}
              for s, e, l, a in diameter_function(Polygon(HEX)).pieces]
    v = validate_diameter_function({"pieces": pieces})
    assert v.valid, v.reasons
    assert np.all(np.isfinite(v.polygon.vertices))
    assert np.allclose(v.polygon.vertices / scale, base.polygon.vertices, rtol=1e-6, atol=1e-6)
    assert np.allclose(np.asarray(v.slope_jumps) / scale, base.slope_jumps, rtol=1e-6)
    json.dumps(v.as_dict(), allow_nan=False)


def test_subnormal_amplitudes_are_refused_not_misjudged():
    pieces = [{"start": float(s), "end": float(e), "l": float(l) * 1e-320, "alpha": float(a)}
              for s, e, l, a in diameter_function(Polygon(HEX)).pieces]
    with pytest.raises(InvalidInputError, match="subnormal"):
        validate_diameter_function({"pieces": pieces})


def test_overflowing_perimeter_is_an_error_naming_it():
    P = Polygon([[0, 0], [1e308, 0], [1e308, 1e308], [0, 1e308]])
    with pytest.raises(GeometryError, match="perimeter"):
        P.perimeter
    with pytest.raises(GeometryError, match="perimeter"):
        diameter_function(P).to_dict()


def test_diagonal_beyond_float_range_is_refused():
    with pytest.raises(GeometryError, match="diagonal"):
        Polygon([[-8e307, -8e307], [8e307, -8e307], [0, 8e307]])


def test_subnormal_part_is_refused():
    with pytest.raises(GeometryError, match="subnormal"):
        Polygon([[0, 0], [4e-323, 0], [2e-323, 4e-323]])


def test_probe_quality_scales_with_eps_without_overflow():
    from shapediam.probing.displacement import displacement_polytope
    from shapediam.probing.placement import initial_probes

    probes = initial_probes(Polygon(HEX), 0.05).probes
    g1 = displacement_polytope(probes, 1.0).gamma
    for eps in (1e-280, 1e280):
        g = displacement_polytope(probes, eps).gamma
        assert math.isfinite(g) and math.isclose(g / eps, g1, rel_tol=1e-9)


# -- the command ------------------------------------------------------------------------------
# 2e307: the pentagon's perimeter (5.9 * scale) is still a float; at 5e307 it is not (see below).
@pytest.mark.parametrize("scale", [1e-300, 1e-308, 1e300, 2e307])
@pytest.mark.parametrize("cmd", ["diameter", "family", "plan", "probe"])
def test_commands_answer_with_finite_json(tmp_path, capsys, cmd, scale):
    f = _parts_file(tmp_path, PENT * scale)
    args = {"diameter": ["diameter", f, "--at", "0", "1"],
            "family": ["family", f, "-k", "2"],
            "plan": ["plan", f, "--eps", "0.1", "-q"],
            "probe": ["probe", f, "--sigma", "0.01", "--eps", "0.1", "-q"]}[cmd]
    if cmd == "probe" and scale < 1:
        args[3] = f"{max(scale, 1e-290):.3g}"  # a sigma the part can hold probes for (options stay in range)
    code, out, err = run(args, capsys)
    assert code == 0, err
    rec = _finite_json(out)
    if cmd == "diameter":
        # Same transitions as the unit pentagon; amplitudes scaled.
        unit = diameter_function(Polygon(PENT))
        assert np.allclose(rec[0]["transitions"], unit.transitions, atol=1e-9)
        assert np.allclose(np.array(rec[0]["values"]) / scale, unit([0.0, 1.0]), rtol=1e-9)


def test_validate_command_at_extreme_amplitudes(tmp_path, capsys):
    d = diameter_function(Polygon(HEX))
    for scale in (1e-300, 1e-308, 1e300):
        f = tmp_path / "f.json"
        f.write_text(json.dumps({"pieces": [{"start": float(s), "end": float(e), "l": float(l) * scale,
                                             "alpha": float(a)} for s, e, l, a in d.pieces]}))
        code, out, err = run(["validate", str(f)], capsys)
        assert code == 0, err
        assert _finite_json(out)["valid"] is True


def test_overflowing_perimeter_exits_2_in_one_line(tmp_path, capsys):
    f = _parts_file(tmp_path, [[0, 0], [1e308, 0], [1e308, 1e308], [0, 1e308]])
    code, out, err = run(["diameter", f], capsys)
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and "perimeter" in err


@pytest.mark.parametrize("args", [
    ["plan", "{f}", "--eps", "1e308"],
    ["plan", "{f}", "--eps", "5e-324"],
    ["probe", "{f}", "--sigma", "1e308", "--eps", "0.1"],
    ["probe", "{f}", "--sigma", "0.1", "--eps", "5e-324"],
    ["probe", "{f}", "--sigma", "0.1", "--eps", "0.1", "--seed", "-1"],
    ["probe", "{f}", "--sigma", "0.1", "--eps", "0.1", "--slack", "1e308"],
    ["family", "{f}", "-k", "2", "--seed", "-1"],
    ["verify", "{f}", "{f}", "--eps", "1e308"],
    ["minimal", "{f}", "--timeout", "5e-324"],
])
def test_absurd_option_values_are_one_line(tmp_path, capsys, args):
    f = _parts_file(tmp_path, PENT)
    code, out, err = run([a.format(f=f) for a in args], capsys)
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1, err
    assert "Traceback" not in err and "Warning" not in err


def test_minimal_near_1e308_is_the_unit_answer_scaled():
    # The square's edge-length sums t overflow near 1e308: the search reported "segment 0 has a
    # non-finite coordinate". At 2^1022 the hexagon's perimeter overflows too.
    from shapediam.minimal import minimal_polygons

    square = Polygon([[0, 0], [1e308, 0], [1e308, 1e308], [0, 1e308]])
    assert minimal_polygons(square).exists is False  # as for the unit square: all edges parallel in pairs
    s = 2.0 ** 1022
    unit = minimal_polygons(Polygon(HEX))
    big = minimal_polygons(Polygon(HEX * s))
    assert big.exists and big.exists == unit.exists and len(big.polygons) == len(unit.polygons)
    for q, u in zip(big.polygons, unit.polygons):
        assert np.all(np.isfinite(q.vertices))
        assert np.array_equal(q.vertices / s, u.vertices)  # powers of two: the scaling is exact
