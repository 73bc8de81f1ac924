"""shapediam: Rao & Goldberg's "Shape from Diameter" (1993) and Canny &
Paulos's "Optimal Probing Strategies" (2001), executable and checked.

The top level re-exports the objects most scripts need; algorithm modules are
named by the concept of the papers they implement.
"""

from .diameter import DiameterFunction, diameter_function, width_bruteforce
from .errors import (
    DegenerateGeometryError,
    FileFormatError,
    GeometryError,
    InvalidDiameterFunctionError,
    InvalidInputError,
    ShapediamError,
    SigmaEquivalentError,
    SolverError,
    UniqueFamilyError,
)
from .io import Part, read_parts
from .polygon import Polygon, convex_hull

__version__ = "0.1.0"

__all__ = [
    "Polygon",
    "convex_hull",
    "DiameterFunction",
    "diameter_function",
    "width_bruteforce",
    "Part",
    "read_parts",
    "ShapediamError",
    "InvalidInputError",
    "GeometryError",
    "DegenerateGeometryError",
    "InvalidDiameterFunctionError",
    "FileFormatError",
    "SigmaEquivalentError",
    "SolverError",
    "UniqueFamilyError",
]
