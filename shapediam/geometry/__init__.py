"""Geometry of parts (Rao & Goldberg, Sections 1-2 and 4).

- :mod:`.polygon`: convex polygons (hulls, orientations, the length scale).
- :mod:`.diameter`: their exact diameter functions, piece by piece (O(n) rotating calipers).
- :mod:`.exact`: the same quantities in exact (sympy) arithmetic.
- :mod:`.functions`: piecewise sinusoids on S^1, the functions Theorem 1 asks about
  (``shapediam.shape.validity`` decides which are diameter functions), and their file format.
- :mod:`.arcs`, :mod:`.arc_diameter`: generalized polygons (segments and circular arcs, Laumond;
  Section 4, "Non-polygonal parts"), the DXF bulge convention of ``docs/formats.md``, their exact
  support and diameter functions.

Nothing here imports from ``shape``, ``recognition``, ``orienting``, ``probing`` or ``cli``:
they build on this package.
"""


# Re-exported lazily (shapediam._lazy): importing one module of the package does not load the others.
from shapediam._lazy import lazy_exports

_LAZY = {"GeneralizedPolygon": "arcs", "generalized_parts": "arcs", "reuleaux_polygon": "arcs", "filleted_polygon": "arcs", "disc": "arcs", "GeneralizedDiameterFunction": "arc_diameter", "generalized_diameter_function": "arc_diameter", "arc_width_bruteforce": "arc_diameter"}
__getattr__, __dir__ = lazy_exports(__name__, _LAZY)

__all__ = ["GeneralizedPolygon", "generalized_parts", "reuleaux_polygon", "filleted_polygon", "disc",
           "GeneralizedDiameterFunction", "generalized_diameter_function", "arc_width_bruteforce"]
