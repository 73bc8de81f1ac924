"""Grasp planners for recognising a part from a known set (Rao & Goldberg, 3.5).

Each planner is a function ``plan(parts, eps, **options) -> Plan`` in its own
module; ``PLANNERS`` maps the names ``shapediam plan --planner`` accepts to
them, imported on first use.
"""

from __future__ import annotations

import importlib

from ..errors import InvalidInputError

__all__ = ["PLANNERS", "get_planner"]

PLANNERS = {
    "suboptimal": "shapediam.planning.suboptimal:plan",
    "optimal": "shapediam.planning.optimal:plan",
    "paper-optimal": "shapediam.planning.opt_grasp:plan",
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
