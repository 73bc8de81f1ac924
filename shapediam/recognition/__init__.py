"""Recognising parts by squeezing them (Rao & Goldberg, Sections 3-4).

- :mod:`.squeeze` (the transfer function Gamma), :mod:`.equivalence`, :mod:`.simulate`, :mod:`.graph` (the
  graph of stable diameters; :mod:`.angle_sets`, its sets of grasp angles, :mod:`.good_partitions`,
  Lemma 8's table), :mod:`.planning` (SUBOPTIMAL, OPT_GRASP as printed, the optimal planner,
  exhaustive search), :mod:`.plan` (the plan file), :mod:`.verify`, :mod:`.bayes`, :mod:`.cliques`;
  :mod:`.sigma_pairs` and :mod:`.resolving` (Section 4's open questions); :mod:`.arc_squeeze` (generalized parts).

Imports flow downward only: ``geometry`` and ``shape``, never ``orienting`` or ``cli``.

Generalized parts: Section 3 of Rao & Goldberg models a frictionless parallel-jaw squeeze by the
transfer function ``Gamma`` and the sensor function ``sigma = d o Gamma`` of a
polygon's diameter function, and plans grasp sequences on the graph of
stable diameters. Section 4 asks for the same for parts bounded by segments
and circular arcs (issue 12). :mod:`.arc_squeeze` extends the mechanics:

* a *plateau* of ``d`` (both jaws on arcs about one centre) exerts no torque,
  so ``Gamma`` is the identity there and every orientation of it is stable;
* a curve of constant width (``d`` one plateau) never turns, and every reading
  is its width: one representative stable orientation describes it exactly
  for recognition;
* the squeeze simulator minimises the exact support width of the arcs.

The planners, the verifier and the commands take generalized parts through
small dispatches (:func:`shapediam.recognition.squeeze.transfer_function`,
:func:`shapediam.recognition.graph.as_library`, :mod:`shapediam.recognition.simulate`, ``shapediam
plan`` and ``shapediam verify``); polygons take the old paths unchanged.
"""


# Re-exported lazily (shapediam._lazy): importing one module of the package does not load the others.
from shapediam._lazy import lazy_exports

_LAZY = {"ArcTransferFunction": "arc_squeeze", "PlateauError": "arc_squeeze", "arc_d_equivalent": "arc_squeeze", "arc_transfer_function": "arc_squeeze", "as_parts": "arc_squeeze", "plateau_mechanics": "arc_squeeze"}
__getattr__, __dir__ = lazy_exports(__name__, _LAZY)

# arc_squeeze's ``squeeze`` and ``execute_plan`` are not re-exported: the names are this package's
# module ``squeeze`` and :func:`.simulate.execute_plan`.
__all__ = ["ArcTransferFunction", "PlateauError", "arc_d_equivalent", "arc_transfer_function", "as_parts",
           "plateau_mechanics"]
