"""Canonical parts, defined once for every test (shapely's habit).

Each is a plain vertex list; build a Polygon where a test needs one.
"""

import math

SQRT3 = math.sqrt(3.0)

UNIT_SQUARE = [[0, 0], [1, 0], [1, 1], [0, 1]]
RECTANGLE = [[0, 0], [2, 0], [2, 1], [0, 1]]
EQUILATERAL = [[0, 0], [2, 0], [1, SQRT3]]
# Spec.md's example triangle (its apex rounded as in the file).
SPEC_TRIANGLE = [[0, 0], [2, 0], [1, 1.7320508]]
OBTUSE = [[0, 0], [5, 0], [1, 1]]
RIGHT_ISOSCELES = [[0, 0], [1, 0], [0, 1]]
# The house of Section 3.5.3: a unit square with a roof.
HOUSE = [[0, 0], [1, 0], [1, 1], [0.5, 1.5], [0, 1]]
REGULAR_HEXAGON = [[math.cos(k * math.pi / 3), math.sin(k * math.pi / 3)] for k in range(6)]
# A general four-sided part with one kink (Fig. 2 style: no parallel edges).
QUADRILATERAL = [[0, 0], [4, 0], [3.2, 2.2], [0.6, 1.6]]
TRAPEZOID = [[0, 0], [4, 0], [3, 1.5], [1, 1.5]]
PARALLELOGRAM = [[0, 0], [3, 0], [4, 1.5], [1, 1.5]]
FAR_TRIANGLE = [[1e6, 1e6], [1e6 + 1.0, 1e6], [1e6 + 0.3, 1e6 + 0.8]]
TINY_TRIANGLE = [[0, 0], [1e-4, 0], [0.3e-4, 0.8e-4]]
# Small integer polygons for the exact (sympy) checks.
INTEGER_POLYGONS = {
    "triangle": [[0, 0], [4, 0], [1, 3]],
    "obtuse": [[0, 0], [6, 0], [1, 1]],
    "trapezoid": [[0, 0], [4, 0], [3, 2], [1, 2]],
    "pentagon": [[0, 0], [3, 0], [4, 2], [2, 4], [-1, 2]],
    "hexagon": [[0, 0], [2, 0], [3, 1], [2, 3], [0, 3], [-1, 1]],
    "rectangle": [[0, 0], [3, 0], [3, 2], [0, 2]],
}

ALL = {
    "unit_square": UNIT_SQUARE,
    "rectangle": RECTANGLE,
    "equilateral": EQUILATERAL,
    "obtuse": OBTUSE,
    "right_isosceles": RIGHT_ISOSCELES,
    "house": HOUSE,
    "regular_hexagon": REGULAR_HEXAGON,
    "quadrilateral": QUADRILATERAL,
    "trapezoid": TRAPEZOID,
    "parallelogram": PARALLELOGRAM,
    "far_triangle": FAR_TRIANGLE,
    "tiny_triangle": TINY_TRIANGLE,
}

# -- appended for the diameter-function hardening and exact checks (issue 2) --
# Parallel edges in every orientation: a hexagon that is not regular.
IRREGULAR_HEXAGON = [[0, 0], [3, 0], [4, 1], [3.5, 2.5], [0.5, 2.5], [-0.5, 1]]
# Far from the origin and tiny, with parallel edges and an obtuse angle.
FAR_RECTANGLE = [[1e6, 1e6], [1e6 + 2.0, 1e6], [1e6 + 2.0, 1e6 + 1.0], [1e6, 1e6 + 1.0]]
FAR_HEXAGON = [[x + 1e6, y - 1e6] for x, y in IRREGULAR_HEXAGON]
TINY_RECTANGLE = [[0, 0], [2e-4, 0], [2e-4, 1e-4], [0, 1e-4]]
TINY_OBTUSE = [[0, 0], [5e-4, 0], [1e-4, 1e-4]]
# Integer polygons with right angles (kinks whose one-sided slope is zero)
# and with several parallel pairs, for the exact checks.
MORE_INTEGER_POLYGONS = {
    "right_isosceles": [[0, 0], [2, 0], [0, 2]],
    "right_kite": [[0, 0], [3, 0], [3, 1], [0, 3]],
    "octagon": [[1, 0], [3, 0], [4, 1], [4, 3], [3, 4], [1, 4], [0, 3], [0, 1]],
    "parallelogram": [[0, 0], [3, 0], [4, 2], [1, 2]],
    "heptagon": [[0, 0], [4, 0], [6, 1], [7, 3], [5, 5], [2, 5], [-1, 2]],
}
HARD = {
    "irregular_hexagon": IRREGULAR_HEXAGON,
    "far_rectangle": FAR_RECTANGLE,
    "far_hexagon": FAR_HEXAGON,
    "tiny_rectangle": TINY_RECTANGLE,
    "tiny_obtuse": TINY_OBTUSE,
}

# -- appended for generalized parts (issue 12): segments and circular arcs, DXF bulges --
# Each is {"vertices": ..., "bulges": ...}, a part record without its name.
_T8 = math.tan(math.pi / 8)
DISC = {"vertices": [[1, 0], [-1, 0]], "bulges": [1, 1]}  # radius 1, width 2
REULEAUX_TRIANGLE = {"vertices": [[0, 0], [2, 0], [1, SQRT3]], "bulges": [math.tan(math.pi / 12)] * 3}  # width 2
# Width 2: circumradius 1 / sin(2 pi / 5), each edge an arc of pi / 5 about the opposite vertex.
REULEAUX_PENTAGON = {
    "vertices": [[math.cos(2 * math.pi * k / 5) / math.sin(2 * math.pi / 5),
                  math.sin(2 * math.pi * k / 5) / math.sin(2 * math.pi / 5)] for k in range(5)],
    "bulges": [math.tan(math.pi / 20)] * 5,
}
# A 2 x 2 square with corners of radius 1/2 (quarter circles, bulge tan(pi / 8)).
FILLETED_SQUARE = {
    "vertices": [[0.5, 0], [1.5, 0], [2, 0.5], [2, 1.5], [1.5, 2], [0.5, 2], [0, 1.5], [0, 0.5]],
    "bulges": [0, _T8, 0, _T8, 0, _T8, 0, _T8],
}
CURVED = {"disc": DISC, "reuleaux_triangle": REULEAUX_TRIANGLE, "reuleaux_pentagon": REULEAUX_PENTAGON,
          "filleted_square": FILLETED_SQUARE}

# -- appended for set-valued squeezing of partial plateaus (intervals.py) --
_TH50 = math.radians(50)
# A 50 degree circular sector of radius 1: the apex against its arc is a partial plateau (a ridge of d).
CIRCULAR_SECTOR = {"vertices": [[0, 0], [1, 0], [math.cos(_TH50), math.sin(_TH50)]],
                   "bulges": [0, math.tan(_TH50 / 4), 0]}


def filleted_sector(angle: float, radius: float, fillet: float, turn: float = 0.0, at=(0.0, 0.0)) -> dict:
    """A part record: a circular sector (apex at ``at``), its two arc corners rounded by arcs of radius ``fillet``.

    The fillet circle touching the edge ``y = 0`` and the sector's circle from
    inside has its centre at ``(t, fillet)`` with ``|c| = radius - fillet``;
    the apex against the big arc stays a partial plateau of width ``radius``.
    Needs ``angle`` above twice the fillet's share of the arc, below pi.
    """
    t = math.sqrt((radius - fillet) ** 2 - fillet ** 2)
    a = math.atan2(fillet, t)  # the outward normal where the fillet meets the big arc
    p1, p2 = (t, 0.0), (radius * math.cos(a), radius * math.sin(a))
    mirror = lambda p: (p[0] * math.cos(angle) + p[1] * math.sin(angle),  # noqa: E731 - in the bisector
                        p[0] * math.sin(angle) - p[1] * math.cos(angle))
    c, s = math.cos(turn), math.sin(turn)
    V = [(0.0, 0.0), p1, p2, mirror(p2), mirror(p1)]
    f = math.tan((a + math.pi / 2) / 4)
    return {"vertices": [[c * x - s * y + at[0], s * x + c * y + at[1]] for x, y in V],
            "bulges": [0.0, f, math.tan((angle - 2 * a) / 4), f, 0.0]}


# A vertex at the origin under an arc of radius 1 about it (normals 60..120 degrees), the vertex's own normal cone
# narrower: d is 1 on a 30 degree plateau and rises on both sides (a valley: the steps beside it squeeze into its ends).
PLATEAU_VALLEY = {"vertices": [[0, 0], [0.5, 0.134], [0.5, SQRT3 / 2], [-0.5, SQRT3 / 2], [-0.5, 0.134]],
                  "bulges": [0, 0, math.tan(math.pi / 12), 0, 0]}
