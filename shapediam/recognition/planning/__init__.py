"""Grasp planners for recognising a part from a known set (Rao & Goldberg, 3.5).

Each planner is a function ``plan(parts, eps, **options) -> Plan`` in its own
module; ``PLANNERS`` maps the names ``shapediam plan --planner`` accepts to
them, imported on first use. Every planner takes ``time_limit=`` (seconds)
and ``budget=`` (:class:`shapediam.budget.Budget`).

:func:`plan_parts` is what ``shapediam plan`` runs: the default planner is
``optimal`` (fewest grasps in the worst case). Its search is exponential in
the worst case, so it gets ``search_time_limit`` seconds (default
:data:`OPTIMAL_SEARCH_LIMIT`, and at most half of an overall ``time_limit``);
when it runs past them, or its tables are predicted to pass the memory limit
(:mod:`shapediam.budget`), the plan is made by SUBOPTIMAL instead, and the
plan says so: ``planner`` is ``"suboptimal"`` and ``extras["fallback"]`` is
``{"from": "optimal", "reason": "time limit 10 s"}`` (or the predicted
memory and the limit).

The fallback is bounded too: it runs within the request's ``time_limit``
when one is given, and otherwise within ``fallback_time_limit`` seconds
(default :data:`FALLBACK_TIME_LIMIT`), past which
:class:`~shapediam.errors.TimeLimitError` names the "suboptimal fallback time
limit" (``fallback_time_limit=None`` lets it run unbounded).

Parts with a partial plateau (a circular sector) have no finite stable
orientations: each registered planner routes them to
:mod:`shapediam.recognition.planning.plateaus` (``optimal`` in its optimal
mode, the others greedily; ``extras["plateaus"]`` says so), so the time
share and the fallback above apply to them unchanged.

Whenever some part is generalized (bulges), the plan :func:`plan_parts`
returns carries ``extras["d_equivalent"]`` whatever planner made it
(:func:`d_equivalent_records`): the pairs of parts with one diameter function
up to a shift (a disc and a Reuleaux triangle of its width), which no sensor
reading at any ``eps`` tells apart (Rao & Goldberg, 3.2).
"""

from __future__ import annotations

import dataclasses
import importlib
import math
from collections.abc import Sequence

from shapediam.errors import InvalidInputError

__all__ = ["PLANNERS", "get_planner", "plan_parts", "d_equivalent_records", "DEFAULT_PLANNER", "OPTIMAL_SEARCH_LIMIT",
           "FALLBACK_TIME_LIMIT"]

DEFAULT_PLANNER = "optimal"
OPTIMAL_SEARCH_LIMIT = 10.0
"""Seconds the optimal search may run before :func:`plan_parts` falls back to SUBOPTIMAL."""
FALLBACK_TIME_LIMIT = 300.0
"""Seconds the SUBOPTIMAL fallback may run when the request has no time limit of its own."""

PLANNERS = {
    "suboptimal": "shapediam.recognition.planning.suboptimal:plan",
    "optimal": "shapediam.recognition.planning.optimal:plan",
    "paper-optimal": "shapediam.recognition.planning.opt_grasp:plan",
}


def get_planner(name: str):
    """The planner function registered under ``name``."""
    try:
        target = PLANNERS[name]
    except KeyError:
        raise InvalidInputError(f"unknown planner {name!r}; choose from {sorted(PLANNERS)}") from None
    mod, func = target.split(":")
    try:
        return getattr(importlib.import_module(mod), func)
    except ModuleNotFoundError as exc:
        if exc.name == mod:
            raise InvalidInputError(f"planner {name!r} is not implemented yet") from None
        raise


def d_equivalent_records(parts) -> list[dict] | None:
    """The d-equivalent pairs of a parts set with a generalized part, as the plateau planner writes them.

    Two parts are d-equivalent when ``d_b(phi) = d_a(phi + t)`` for all
    ``phi`` (Rao & Goldberg, 3.2; for arcs
    :func:`~shapediam.recognition.arc_squeeze.arc_d_equivalent`): every
    reading of one is a reading of the other, so no grasp sequence at any
    ``eps`` separates them. Each part is paired with the first earlier part
    heading its class (the rule of
    :class:`shapediam.recognition.planning.plateaus.AtomSpace`, so both give one
    list), with the first shift found.

    Parameters
    ----------
    parts : sequence of Part or (name, polygon) pairs

    Returns
    -------
    list of dict or None
        ``[{"parts": [a, b], "shift": t}, ...]`` (``t`` in ``[0, pi)``);
        None when no part is a :class:`~shapediam.geometry.GeneralizedPolygon`
        (polygon plans are unchanged).
    """
    import numpy as np

    from shapediam.geometry import GeneralizedPolygon, generalized_diameter_function
    from shapediam.recognition.arc_squeeze import arc_d_equivalent
    from shapediam.recognition.graph import as_library

    names, polys = as_library(parts)
    if not any(isinstance(P, GeneralizedPolygon) for P in polys):
        return None
    ds = [generalized_diameter_function(P if isinstance(P, GeneralizedPolygon)
                                        else GeneralizedPolygon(P.vertices, np.zeros(len(P.vertices))))
          for P in polys]
    head, out = list(range(len(ds))), []
    for b in range(len(ds)):
        for a in range(b):
            if head[a] != a:
                continue
            t = arc_d_equivalent(ds[a], ds[b])
            if t:
                head[b] = a
                out.append({"parts": [names[a], names[b]], "shift": float(t[0])})
                break
    return out


def _with_d_equivalent(plan, parts):
    """``plan`` with ``extras["d_equivalent"]`` for generalized parts, unless its planner wrote it."""
    if "d_equivalent" in plan.extras or not isinstance(parts, Sequence):
        return plan
    recs = d_equivalent_records(parts)
    if recs is None:
        return plan
    return dataclasses.replace(plan, extras=dict(plan.extras, d_equivalent=recs))


def plan_parts(parts, eps: float, planner: str = DEFAULT_PLANNER, *, time_limit: float | None = None,
               search_time_limit: float | None = OPTIMAL_SEARCH_LIMIT, fallback: bool = True,
               fallback_time_limit: float | None = FALLBACK_TIME_LIMIT, budget=None, **options):
    """Plan with ``planner``; an optimal search past its time falls back to SUBOPTIMAL.

    Parameters
    ----------
    parts : sequence of Part
    eps : float
        Sensor error bound (> 0).
    planner : str
        A name of :data:`PLANNERS` (default ``"optimal"``).
    time_limit : float, optional
        Seconds for the whole request, fallback included;
        :class:`~shapediam.errors.TimeLimitError` when passed.
    search_time_limit : float, optional
        Seconds the optimal search may take before the fallback (``None``:
        only ``time_limit`` bounds it). With ``time_limit`` it gets at most
        half of it, so the fallback has time too.
    fallback : bool
        ``False``: an optimal search past ``search_time_limit`` raises
        :class:`~shapediam.errors.TimeLimitError` instead.
    fallback_time_limit : float, optional
        Seconds the fallback may take when neither ``time_limit`` nor
        ``budget`` sets a deadline (default :data:`FALLBACK_TIME_LIMIT`;
        ``None``: unbounded); past them,
        :class:`~shapediam.errors.TimeLimitError`.
    budget : shapediam.budget.Budget, optional
        Shared deadline, progress and memory limit.
    **options
        Passed to the planner (not to the fallback, which uses its defaults).

    Returns
    -------
    Plan
        After a fallback, ``planner == "suboptimal"`` and
        ``extras["fallback"] == {"from": "optimal", "reason": "time limit S s"}``;
        with a generalized part, ``extras["d_equivalent"]``
        (:func:`d_equivalent_records`) whatever the planner.
    """
    return _with_d_equivalent(_plan(parts, eps, planner, time_limit, search_time_limit, fallback,
                                    fallback_time_limit, budget, options), parts)


def _plan(parts, eps, planner, time_limit, search_time_limit, fallback, fallback_time_limit, budget, options):
    from shapediam.budget import as_budget, format_bytes, format_seconds
    from shapediam.errors import ResourceLimitError, TimeLimitError

    for name, val in (("search_time_limit", search_time_limit), ("fallback_time_limit", fallback_time_limit)):
        if val is not None and (isinstance(val, bool) or not isinstance(val, (int, float))
                                or not (math.isfinite(val) and val > 0)):
            raise InvalidInputError(f"{name} must be a positive number of seconds, got {val!r}")
    from shapediam.checks import flag

    fallback = flag("fallback", fallback)
    b = as_budget(budget, time_limit, "time limit")
    func = get_planner(planner)
    if planner != "optimal":
        return func(parts, eps, budget=b, **options)
    share = search_time_limit
    left = b.remaining()
    if left is not None and fallback:
        share = left / 2 if share is None else min(share, left / 2)
    b.check("planning")
    search = b.child(share, "optimal search time limit") if share is not None else b
    try:
        return func(parts, eps, budget=search, **options)
    except TimeLimitError:
        b.check("planning (optimal search)")  # the overall limit, when it is the one passed
        if not fallback or share is None:
            raise
        reason = f"time limit {format_seconds(share)}"
    except ResourceLimitError as exc:
        # SUBOPTIMAL's tables grow like n G, not the optimal search's n^2 G
        if not fallback:
            raise
        reason = (f"predicted memory {format_bytes(exc.predicted)} above the limit "
                  f"{format_bytes(exc.limit)}")
    if b.progress is not None:
        b.progress(f"shapediam: optimal planner stopped ({reason}); planning with suboptimal instead")
    # Without a deadline of the request's own, the fallback gets its own.
    rest = b.child(fallback_time_limit, "suboptimal fallback time limit") \
        if b.remaining() is None and fallback_time_limit is not None else b
    out = get_planner("suboptimal")(parts, eps, budget=rest)
    extras = dict(out.extras, fallback={"from": "optimal", "reason": reason})
    return dataclasses.replace(out, planner="suboptimal", extras=extras)
