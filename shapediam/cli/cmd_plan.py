"""``shapediam plan PARTS --eps E [--planner NAME] [planner options] [-o PLAN]``.

Planner options are passed only to the planners that accept them; giving one
to another planner, or a value the planner rejects, is exit status 2.
"""

from __future__ import annotations

from ..errors import InvalidInputError
from ..io import read_parts
from ..planning import PLANNERS, get_planner
from ._common import add_output_option, emit, positive_float


def register(sub) -> None:
    p = sub.add_parser("plan", help="a grasp plan recognising each part (Rao & Goldberg 3.5)")
    p.add_argument("parts", metavar="PARTS", help="parts file (.json)")
    p.add_argument("--eps", type=positive_float, required=True, help="sensor error bound (> 0)")
    p.add_argument("--planner", default="suboptimal", choices=sorted(PLANNERS),
                   help="planning algorithm (default suboptimal)")
    p.add_argument("--angle", choices=["sensor", "rotation"], default=None,
                   help="suboptimal: pick angles for sensor margin (default) or rotation margin")
    p.add_argument("--variant", choices=["package", "paper"], default=None,
                   help="suboptimal: the package's corrected planner (default) or the paper's as printed")
    p.add_argument("--leaf-rule", default=None, metavar="RULE",
                   help="optimal: separable (default) or spec; paper-optimal: text (default) or pseudocode")
    p.add_argument("--factor", type=positive_float, default=None,
                   help="paper-optimal: graph join threshold as a multiple of eps (default 1, the paper's G_eps)")
    add_output_option(p)
    p.set_defaults(func=run)


# Which planner accepts which option (the planners validate the values).
_OPTIONS = {
    "angle": ("--angle", ("suboptimal",)),
    "variant": ("--variant", ("suboptimal",)),
    "leaf_rule": ("--leaf-rule", ("optimal", "paper-optimal")),
    "factor": ("--factor", ("paper-optimal",)),
}


def run(args) -> int:
    parts = read_parts(args.parts)
    planner = get_planner(args.planner)
    options = {}
    for key, (flag, planners) in _OPTIONS.items():
        val = getattr(args, key, None)
        if val is None:
            continue
        if args.planner not in planners:
            raise InvalidInputError(f"{flag} applies to --planner {' or '.join(planners)} only, not {args.planner!r}")
        options[key] = val
    plan = planner(parts, args.eps, **options)
    out = plan.to_json()
    out.setdefault("sigma_equivalent", [])
    # spec.md: a non-convex part is replaced by its hull, and the output says so.
    out["hull_used"] = [p.name for p in parts if p.hull_used]
    emit(out, args)
    return 0
