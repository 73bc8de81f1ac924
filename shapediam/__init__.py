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

# PEP 562: the names below are imported on first use (``from shapediam import
# Polygon``, ``shapediam.Polygon``), so that ``import shapediam`` -- and with it
# ``shapediam --help`` -- loads neither numpy nor the algorithm modules.
_LAZY = {
    "DiameterFunction": "diameter", "diameter_function": "diameter", "width_bruteforce": "diameter",
    "DegenerateGeometryError": "errors", "FileFormatError": "errors", "GeometryError": "errors",
    "InvalidDiameterFunctionError": "errors", "InvalidInputError": "errors", "ShapediamError": "errors",
    "SigmaEquivalentError": "errors", "SolverError": "errors", "UniqueFamilyError": "errors",
    "Part": "io", "read_parts": "io",
    "GraspNode": "plan", "Leaf": "plan", "Plan": "plan", "read_plan": "plan", "write_plan": "plan",
    "Polygon": "polygon", "convex_hull": "polygon",
    "diameter_from_phi_t": "reconstruction", "lemma1_counts": "reconstruction",
    "phi_t_from_diameter": "reconstruction", "same_diameter_function": "reconstruction",
    "TransferFunction": "squeeze", "transfer_function": "squeeze",
    "printed_conditions": "validity", "validate_diameter_function": "validity",
}


def __getattr__(name: str):
    """Import a re-exported name's module on first access and cache the name here."""
    if name == "__version__":  # importlib.metadata alone costs more than the rest of `shapediam --help`
        globals()[name] = value = _version()
        return value
    import importlib

    module = _LAZY.get(name)
    if module is None:
        # A submodule (``shapediam.diameter``), as the eager imports used to make available.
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
