"""``shapediam plan PARTS --eps E [--planner NAME] [-o PLAN]``."""

from __future__ import annotations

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
    add_output_option(p)
    p.set_defaults(func=run)


def run(args) -> int:
    parts = read_parts(args.parts)
    planner = get_planner(args.planner)
    options = {}
    if args.planner == "suboptimal":
        if args.angle:
            options["angle"] = args.angle
        if args.variant:
            options["variant"] = args.variant
    elif args.angle or args.variant:
        from ..errors import InvalidInputError

        raise InvalidInputError("--angle and --variant apply to --planner suboptimal only")
    plan = planner(parts, args.eps, **options)
    out = plan.to_json()
    out.setdefault("sigma_equivalent", [])
    # spec.md: a non-convex part is replaced by its hull, and the output says so.
    out["hull_used"] = [p.name for p in parts if p.hull_used]
    emit(out, args)
    return 0
