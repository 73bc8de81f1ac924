"""Set-valued squeezing of orientation intervals (shapediam.recognition.intervals), against the brute-force squeeze."""

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from shapediam.errors import InvalidInputError, InvalidTypeError
from shapediam.geometry import GeneralizedPolygon, arc_width_bruteforce, disc, reuleaux_polygon
from shapediam.geometry.polygon import Polygon
from shapediam.recognition.arc_squeeze import squeeze as brute_squeeze
from shapediam.recognition.intervals import (Atom, boundaries_for, first_grasp, grasp, pieces, sigma_equivalent,
                                             sigma_gap, squeeze_interval)
from shapediam.recognition.squeeze import TransferFunction, transfer_function
from shapediam.tolerance import length_tol
from tests import shapes
from tests.strategies import convex_polygons

PI = math.pi
SECTOR = GeneralizedPolygon(**shapes.CIRCULAR_SECTOR)
# The brute-force squeeze locates a stop by golden section and bisection to ANGLE_TOL, on a width flat to the
# length tolerance: its resting orientations agree with Gamma's to about 1e-7 (test_arc_squeeze's bound).
SIM_TOL = 1e-7
# Samples this close to a piece start are a rounding question for the simulator's descent direction.
SIM_GAP = 1e-5


@st.composite
def filleted_sectors(draw):
    angle = draw(st.floats(math.radians(30), math.radians(150)))
    radius = draw(st.sampled_from([1.0, 0.01, 40.0]))
    share = draw(st.floats(0.02, 0.25))
    assume(angle - 2 * math.atan2(share, math.sqrt((1 - share) ** 2 - share ** 2)) > 0.2)  # some big arc left
    turn = draw(st.floats(0, 2 * PI))
    return GeneralizedPolygon(**shapes.filleted_sector(angle, radius, share * radius, turn, (3.0 * radius, -radius)))


@st.composite
def cut_discs(draw):
    """A disc with 1-3 chords cut off: arcs about one centre on both sides give partial plateaus."""
    k = draw(st.integers(1, 3))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    while True:
        a = np.sort(rng.uniform(0, 2 * PI, 2 * k))
        arcs = np.append(a[2::2], a[0] + 2 * PI) - a[1::2]  # arc i from a[2i + 1] to a[2i + 2]
        chords = a[1::2] - a[0::2]
        if np.all(arcs > 0.2) and np.all((chords > 0.2) & (chords < 2.5)):
            break
    V = np.column_stack([np.cos(a), np.sin(a)])
    b = np.zeros(2 * k)
    b[1::2] = np.tan(arcs / 4)
    return GeneralizedPolygon(V, b)


VALLEY = GeneralizedPolygon(**shapes.PLATEAU_VALLEY)


def _plateau_parts():  # drops on both sides (sectors, cut discs) and walls on both (the valley)
    return st.one_of(st.just(SECTOR), st.just(VALLEY), filleted_sectors(), cut_discs())


def _starts(tf):
    pc = pieces(tf)
    return np.zeros(0) if pc is None else pc[0]


def _inside(images, phi, tol):
    return [r for lo, hi, r in images if Atom(0, lo, hi).contains(phi, tol)]


def _samples(lo, hi, starts, n, rng):
    x = np.concatenate([np.linspace(lo, hi, n), rng.uniform(lo, hi, n)])
    gap = np.abs(np.remainder(x[:, None] - starts[None, :] + PI / 2, PI) - PI / 2).min(axis=1) if len(starts) else \
        np.full(len(x), np.inf)
    return x[gap >= SIM_GAP]


def test_sector_pieces_and_images_by_hand():
    tf = transfer_function(SECTOR)
    assert tf.kind == "plateaus"
    (r,) = tf.mechanics
    s, e = r["start"], r["end"]  # normals 90..140 degrees: the apex against the arc, width 1
    assert abs(s - PI / 2) < 1e-12 and abs(e - (PI / 2 + math.radians(50))) < 1e-12
    img = squeeze_interval(tf, s + 0.1, s + 0.2)
    assert img == [(s + 0.1, s + 0.2, r["d"])]  # inside the plateau: the identity
    img = squeeze_interval(tf, e - 0.1, e + 0.1)  # across the drop at its end: part stays, part falls to 0
    assert [(lo, hi) for lo, hi, _ in img] == [(0.0, 0.0), (e - 0.1, e)]
    fg = first_grasp([tf])
    pts = sorted(a.lo for a, _ in fg if a.is_point)
    assert np.allclose(pts, sorted(np.remainder(tf.d.minima, PI)), atol=1e-12)
    assert [(a.lo, a.hi) for a, _ in fg if not a.is_point] == [(s, e)]


@settings(max_examples=14, deadline=None)
@given(_plateau_parts(), st.floats(0, PI), st.sampled_from([0.0, 1e-3, 0.3, 1.2, 2.9]), st.integers(0, 2**16))
def test_every_sampled_orientation_lands_in_the_image_with_its_reading(g, lo, width, seed):
    tf = transfer_function(g)
    assert tf.kind == "plateaus"
    img = squeeze_interval(tf, lo, lo + width)
    tol = length_tol(g.size)
    for lo2, hi2, r in img:
        assert 0 <= lo2 < PI and lo2 <= hi2 < lo2 + PI
    for phi in _samples(lo, lo + width, _starts(tf), 6, np.random.default_rng(seed)):
        z = brute_squeeze(g, float(phi))
        readings = _inside(img, z, SIM_TOL)
        assert readings, (phi, z, img)
        w = float(arc_width_bruteforce(g, [z])[0])
        assert any(abs(r - w) <= 10 * tol for r in readings)


@settings(max_examples=25, deadline=None)
@given(_plateau_parts(), st.floats(0, PI), st.floats(0, 3.5))
def test_the_image_is_exactly_what_gamma_reaches(g, lo, width):
    # No extra atoms: each image point is Gamma at some orientation of [lo, hi] (a piece start inside counts), each
    # plateau atom is covered by the identity on a dense grid of the interval.
    tf = transfer_function(g)
    hi = lo + width
    img = squeeze_interval(tf, lo, hi, tie=0.0)
    s = _starts(tf)
    inner = np.concatenate([s + m * PI for m in (-1, 0, 1, 2)])
    n = 1500
    grid = np.concatenate([np.linspace(lo, min(hi, lo + PI), n + 1), inner[(inner >= lo) & (inner <= hi)]])
    reached = np.remainder(tf(grid), PI)
    step = (min(hi, lo + PI) - lo) / n + 1e-12
    covered = np.zeros(len(grid), bool)
    for lo2, hi2, r in img:
        a = Atom(0, lo2, hi2)
        hit = (np.remainder(reached - a.lo + 1e-12, PI) - 1e-12 <= a.width + 1e-12) | (a.width >= PI)
        assert hit.any()
        covered |= hit
        if not a.is_point:  # the grid's images fill it to the grid spacing
            inside = np.sort(np.remainder(reached[hit] - a.lo, PI))
            assert inside[0] <= step and inside[-1] >= a.width - step
            assert np.max(np.diff(inside), initial=0.0) <= step * 1.01
        assert np.all(np.abs(tf.sigma(grid[hit]) - r) <= length_tol(g.size))
    assert covered.all()  # and everything reached is in the image


@settings(max_examples=40, deadline=None)
@given(convex_polygons(min_n=3, max_n=9), st.floats(0, PI), st.floats(0, 2.0))
def test_polygons_give_what_their_transfer_function_gives(P, lo, width):
    tf = transfer_function(P)
    assert type(tf) is TransferFunction
    assert squeeze_interval(tf, lo, lo, tie=0.0) == [(float(tf(lo)), float(tf(lo)), float(tf.sigma(lo)))]
    img = squeeze_interval(tf, lo, lo + width, tie=0.0)
    assert all(a == b for a, b, _ in img)  # no plateau: points only
    b = tf.boundaries
    met = {int(tf.step_index(lo))} | {int(i) for i in range(len(b)) if np.remainder(b[i] - lo, PI) <= width}
    if width >= PI:
        met = set(range(len(b)))
    want = sorted({(float(tf.fixed_points[i]), float(tf.step_diameters[i])) for i in met})
    assert [(x, r) for x, _, r in img] == want
    # The same polygon as a generalized part without arcs: the same images.
    g = GeneralizedPolygon(P.vertices)
    img2 = squeeze_interval(transfer_function(g), lo, lo + width, tie=0.0)
    if np.all(np.abs(np.remainder(b[:, None] - np.array([lo, lo + width])[None, :] + PI / 2, PI) - PI / 2) > 1e-9):
        assert len(img2) == len(img)
        assert np.allclose([x for x, _, _ in img2], [x for x, _, _ in img], atol=1e-9)
        assert np.allclose([r for _, _, r in img2], [r for _, _, r in img], rtol=0, atol=length_tol(P.size) * 10)


@settings(max_examples=30, deadline=None)
@given(_plateau_parts(), st.floats(0, PI), st.floats(0, 1.5), st.floats(0, 1), st.floats(0, 1))
def test_images_are_monotone_and_the_circle_gives_first_grasp(g, lo, width, f1, f2):
    tf = transfer_function(g)
    big = squeeze_interval(tf, lo, lo + width)
    a, b = sorted((lo + f1 * width, lo + f2 * width))
    for lo2, hi2, r in squeeze_interval(tf, a, b):
        # readings agree to rounding: where a resting point meets a plateau, the merged atom keeps the plateau's
        assert any(Atom(0, x, y).contains(lo2, 1e-12) and Atom(0, x, y).contains(hi2, 1e-12)
                   and abs(rr - r) <= length_tol(g.size) for x, y, rr in big)
    whole = [(a_.lo, a_.hi, r) for a_, r in first_grasp([tf])]
    assert whole == squeeze_interval(tf, 0.0, PI) == squeeze_interval(tf, lo, lo + PI + 0.5)
    for lo2, hi2, r in big:  # every image lies in the image of the circle
        assert any(Atom(0, x, y).contains(lo2, 1e-12) and Atom(0, x, y).contains(hi2, 1e-12) for x, y, _ in whole)


@settings(max_examples=20, deadline=None)
@given(_plateau_parts(), st.floats(0, PI), st.floats(0.001, 0.2))
def test_rotation_error_covers_every_error_in_the_window(g, theta, delta):
    tfs = [transfer_function(g), transfer_function(shapes.RECTANGLE)]
    atoms = [a for a, _ in first_grasp(tfs)]
    wide = grasp(tfs, atoms, theta, delta)
    for err in np.linspace(-delta, delta, 7):
        for a, r in grasp(tfs, atoms, theta + err):
            assert any(b.part == a.part and b.contains(a.lo, 1e-12) and b.contains(a.hi, 1e-12)
                       and abs(rr - r) <= length_tol(g.size) for b, rr in wide)


@settings(max_examples=20, deadline=None)
@given(_plateau_parts(), st.integers(0, 2**16))
def test_outcomes_change_only_at_the_boundaries(g, seed):
    tfs = [transfer_function(g), transfer_function(shapes.QUADRILATERAL)]
    atoms = [a for a, _ in first_grasp(tfs)]
    bs = boundaries_for(tfs, atoms)
    assert np.all(np.diff(bs) > 0) and bs[0] >= 0 and bs[-1] < PI
    ends = np.append(bs[1:], bs[0] + PI)
    rng = np.random.default_rng(seed)
    for a, b in zip(bs, ends):
        if b - a < 1e-6:
            continue
        def shape(t):  # what is reached, not where: a point inside a plateau moves with t (the identity)
            return sorted((x.part, x.is_point, r) for x, r in grasp(tfs, atoms, t))
        ref = shape((a + b) / 2)
        for t in rng.uniform(a + 1e-7, b - 1e-7, 3):
            assert shape(float(t)) == ref


def test_a_valley_squeezes_its_neighbours_into_its_ends():
    tf = transfer_function(VALLEY)
    (r,) = tf.mechanics
    assert (r["left"], r["right"]) == ("wall", "wall")
    s, e = r["start"], r["end"]
    img = squeeze_interval(tf, s - 0.1, e + 0.1)  # the walls' steps end on the plateau: one atom, the plateau
    assert [(lo, hi) for lo, hi, _ in img] == [(s, e)]
    assert brute_squeeze(VALLEY, s - 0.05) == pytest.approx(s, abs=SIM_TOL)


def test_constant_width_has_no_boundary_and_never_turns():
    tfs = [transfer_function(disc(1.0)), transfer_function(reuleaux_polygon(5, 2.0))]
    fg = first_grasp(tfs)
    assert [(a.part, a.lo, a.hi) for a, _ in fg] == [(0, 0.0, PI), (1, 0.0, PI)]
    assert [r for _, r in fg] == pytest.approx([2.0, 2.0], rel=1e-12)
    assert len(boundaries_for(tfs, [a for a, _ in fg])) == 0
    assert squeeze_interval(tfs[0], 3.0, 3.5) == [(3.0, 3.5, tfs[0].intervals[3][0])]
    pt = grasp(tfs, [Atom(1, 0.4, 0.4)], 1.0)
    assert [(a.part, a.lo, a.hi) for a, _ in pt] == [(1, 1.4, 1.4)]


def test_atoms_normalise_and_bad_input():
    a = Atom(0, -0.5, 0.2)
    assert (a.lo, a.hi) == (PI - 0.5, PI + 0.2) and a.contains(0.1) and not a.contains(0.3)
    assert (Atom(1, 7.0, 7.0).lo, Atom(1, 2.0, 9.0).hi) == (7.0 - 2 * PI, PI)
    for bad in ((0, 1.0, 0.5), (-1, 0.0, 0.0), (0, math.nan, 1.0), (True, 0.0, 0.0)):
        with pytest.raises(InvalidInputError):
            Atom(*bad)
    tf = transfer_function(SECTOR)
    with pytest.raises(InvalidInputError):
        squeeze_interval(tf, 1.0, 0.0)
    with pytest.raises(InvalidTypeError):
        squeeze_interval("tf", 0.0, 1.0)
    with pytest.raises(InvalidTypeError):
        grasp([tf], [(0, 0.0, 1.0)], 0.2)
    with pytest.raises(InvalidInputError):
        grasp([tf], [Atom(3, 0.0, 1.0)], 0.2)
    with pytest.raises(InvalidInputError):
        grasp([tf], [Atom(0, 0.0, 1.0)], 0.2, delta=-1.0)
    with pytest.raises(InvalidTypeError):
        first_grasp([Polygon(shapes.UNIT_SQUARE)])


@settings(max_examples=40, deadline=None)
@given(convex_polygons(min_n=3, max_n=7), st.floats(0, 2 * PI), st.sampled_from([0.0, 1e-3, 0.05]),
       st.sampled_from([1e-6, 0.02, 0.3]))
def test_set_valued_sigma_equivalence_is_lemma_5_on_polygons(P, turn, grow, threshold):
    from shapediam.recognition.graph import PartLibrary
    from shapediam.recognition.verify import _sigma_equivalent_somewhere

    R = np.array([[math.cos(turn), -math.sin(turn)], [math.sin(turn), math.cos(turn)]])
    Q = Polygon(P.vertices @ R.T * (1 + grow))
    lib = PartLibrary([("P", P), ("Q", Q)])
    assert sigma_equivalent(lib.transfer[0], lib.transfer[1], threshold) == _sigma_equivalent_somewhere(lib, 0, 1,
                                                                                                       threshold)
    if grow == 0.0:
        assert sigma_equivalent(lib.transfer[0], lib.transfer[1], threshold)


def test_set_valued_sigma_equivalence_of_plateau_parts():
    turned = GeneralizedPolygon(SECTOR.vertices @ np.array([[0.6, 0.8], [-0.8, 0.6]]) - 2.0, SECTOR.bulges)
    tfs, tft = transfer_function(SECTOR), transfer_function(turned)
    assert sigma_equivalent(tfs, tft, 1e-9) and sigma_equivalent(tft, tfs, 1e-9)
    bigger = transfer_function(GeneralizedPolygon(SECTOR.vertices * 1.01, SECTOR.bulges))
    assert not sigma_equivalent(tfs, bigger, 1e-3) and sigma_equivalent(tfs, bigger, 0.011)
    assert not sigma_equivalent(tfs, transfer_function(shapes.UNIT_SQUARE), 0.1)
    # On the plateau every shift is realisable: against a disc of the plateau's width sigma differs elsewhere.
    assert not sigma_equivalent(tfs, transfer_function(disc(0.5)), 0.1)
    assert sigma_equivalent(tfs, transfer_function(disc(0.5)), 0.24)
    assert sigma_gap(tfs, tfs, 0.3) > 0.2 and sigma_gap(tfs, tfs, 0.0) == 0.0
