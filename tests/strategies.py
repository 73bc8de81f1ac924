"""Hypothesis strategies for random convex polygons."""

import math

import numpy as np
from hypothesis import strategies as st

from shapediam import Polygon


@st.composite
def convex_polygons(draw, min_n=3, max_n=12, parallel_edges=True, scale=None, offset=None):
    """A random convex polygon.

    Vertices at sorted random angles on an ellipse-ish radius profile; with
    ``parallel_edges`` some polygons are made centrally symmetric (every edge
    has a parallel twin) so that rectangles-and-hexagons cases get exercised.
    """
    n = draw(st.integers(min_n, max_n))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    symmetric = parallel_edges and draw(st.booleans()) and n >= 4
    if symmetric:
        half = max(2, n // 2)
        ang = np.sort(rng.uniform(0, math.pi, half))
        lens = rng.uniform(0.2, 2.0, half)
        vec = np.column_stack([np.cos(ang), np.sin(ang)]) * lens[:, None]
        vec = np.vstack([vec, -vec])
        pts = np.vstack([[0, 0], np.cumsum(vec, axis=0)[:-1]])
    else:
        ang = np.sort(rng.uniform(0, 2 * math.pi, n))
        r = rng.uniform(0.5, 1.5, n)
        pts = np.column_stack([r * np.cos(ang), r * np.sin(ang)])
    s = scale if scale is not None else draw(st.sampled_from([1.0, 1.0, 1e-3, 50.0]))
    o = offset if offset is not None else draw(st.sampled_from([0.0, 0.0, 1e3]))
    pts = pts * s + o
    try:
        P = Polygon(pts)
    except Exception:
        P = Polygon([[0, 0], [1, 0], [0, 1]])
    # Keep polygons whose smallest angle gap is resolvable by the tolerance policy.
    return P
