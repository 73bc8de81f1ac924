"""shapediam: Rao & Goldberg's "Shape from Diameter" (1993) and Canny &
Paulos's "Optimal Probing Strategies" (2001), executable and checked.

The top level re-exports the objects most scripts need; algorithm modules are
named by the concept of the papers they implement and imported on their own
(they pull in networkx or cvxpy only when used):

- ``shapediam.polygon``, ``shapediam.diameter``: parts and exact diameter functions.
- ``shapediam.validity`` (Theorem 1), ``shapediam.reconstruction`` (Lemmas 1-2,
  Theorem 2, Appendix A), ``shapediam.exact`` (the same in sympy).
- ``shapediam.family`` (Theorem 3), ``shapediam.minimal``, ``shapediam.segments``,
  ``shapediam.reductions`` (Section 2.1: Theorems 4-5, Lemmas 3-4).
- ``shapediam.squeeze``, ``shapediam.equivalence``, ``shapediam.simulate``,
  ``shapediam.graph``, ``shapediam.planning``, ``shapediam.verify``,
  ``shapediam.bayes`` (Section 3: recognising parts).
- ``shapediam.probing`` (Canny & Paulos: probe placement, displacement
  polytope, duality, probe selection, pose estimation).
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
from .plan import GraspNode, Leaf, Plan, read_plan, write_plan
from .polygon import Polygon, convex_hull
from .reconstruction import diameter_from_phi_t, lemma1_counts, phi_t_from_diameter, same_diameter_function
from .squeeze import TransferFunction, transfer_function
from .validity import printed_conditions, validate_diameter_function



def _version() -> str:
    """The installed distribution's version; a bare source tree reads pyproject.toml."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("shapediam")
    except PackageNotFoundError:
        pass
    # Running from a checkout that was never installed (PYTHONPATH=.): the
    # version is written once, in pyproject.toml.
    import tomllib
    from pathlib import Path

    try:
        with open(Path(__file__).resolve().parent.parent / "pyproject.toml", "rb") as fh:
            return tomllib.load(fh)["project"]["version"]
    except (OSError, KeyError, tomllib.TOMLDecodeError):
        return "0+unknown"


__version__ = _version()

__all__ = [
    "Polygon",
    "convex_hull",
    "DiameterFunction",
    "diameter_function",
    "width_bruteforce",
    "Part",
    "read_parts",
    "Plan",
    "GraspNode",
    "Leaf",
    "read_plan",
    "write_plan",
    "TransferFunction",
    "transfer_function",
    "lemma1_counts",
    "phi_t_from_diameter",
    "diameter_from_phi_t",
    "same_diameter_function",
    "printed_conditions",
    "validate_diameter_function",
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
