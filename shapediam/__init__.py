"""shapediam: Rao & Goldberg's "Shape from Diameter" (1993) and Canny &
Paulos's "Optimal Probing Strategies" (2001), executable and checked.

The top level re-exports the objects most scripts need; algorithm modules are
named by the concept of the papers they implement and imported on their own
(they pull in networkx or cvxpy only when used):

- ``shapediam.geometry``: parts (``polygon``, generalized parts in ``arcs``) and
  their exact diameter functions (``diameter``, ``arc_diameter``; ``exact`` in sympy);
  ``functions``: piecewise sinusoids given as candidate diameter functions.
- ``shapediam.shape``: what d determines: ``validity`` (Theorem 1),
  ``reconstruction`` (Lemmas 1-2, Theorem 2, Appendix A), ``family`` (Theorem 3),
  ``minimal``, ``segments``, ``reductions`` (Section 2.1), ``generalized`` (Section 4).
- ``shapediam.recognition``: ``squeeze``, ``equivalence``, ``simulate``, ``graph``,
  ``planning``, ``plan``, ``verify``, ``bayes`` (Section 3: recognising parts).
- ``shapediam.orienting``: sensorless squeeze plans (Goldberg 1993).
- ``shapediam.probing`` (Canny & Paulos: probe placement, displacement
  polytope, duality, probe selection, pose estimation).

The earlier flat module paths (``shapediam.polygon``, ``shapediam.planning``, ...)
still import, as the same module objects (:mod:`shapediam._moved`).
"""

# Old module paths (``shapediam.polygon``, ``shapediam.planning``) resolve to the
# modules' new homes in the subpackages.
from shapediam import _moved

_moved.install()

# PEP 562: the names below are imported on first use (``from shapediam import
# Polygon``, ``shapediam.Polygon``), so that ``import shapediam`` -- and with it
# ``shapediam --help`` -- loads neither numpy nor the algorithm modules.
_LAZY = {
    "DiameterFunction": "geometry.diameter", "diameter_function": "geometry.diameter", "width_bruteforce": "geometry.diameter",
    "DegenerateGeometryError": "errors", "FileFormatError": "errors", "GeometryError": "errors",
    "InvalidDiameterFunctionError": "errors", "InvalidInputError": "errors", "ShapediamError": "errors",
    "SigmaEquivalentError": "errors", "SolverError": "errors", "UniqueFamilyError": "errors",
    "Part": "io", "read_parts": "io",
    "GraspNode": "recognition.plan", "Leaf": "recognition.plan", "Plan": "recognition.plan", "read_plan": "recognition.plan", "write_plan": "recognition.plan",
    "Polygon": "geometry.polygon", "convex_hull": "geometry.polygon",
    "diameter_from_phi_t": "shape.reconstruction", "lemma1_counts": "shape.reconstruction",
    "phi_t_from_diameter": "shape.reconstruction", "same_diameter_function": "shape.reconstruction",
    "TransferFunction": "recognition.squeeze", "transfer_function": "recognition.squeeze",
    "printed_conditions": "shape.validity", "validate_diameter_function": "shape.validity",
}


def __getattr__(name: str):
    """Import a re-exported name's module on first access and cache the name here."""
    if name == "__version__":  # importlib.metadata alone costs more than the rest of `shapediam --help`
        globals()[name] = value = _version()
        return value
    import importlib

    module = _LAZY.get(name)
    if module is None:
        # A submodule (``shapediam.probing``, or an old path such as ``shapediam.diameter``).
        if not name.startswith("_"):
            try:
                return importlib.import_module(f".{name}", __name__)
            except ModuleNotFoundError as exc:
                if exc.name != f"{__name__}.{name}":
                    raise
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{module}", __name__), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(_LAZY) | {"__version__"})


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
