"""``shapediam plan PARTS --eps E [--planner NAME] [planner options] [-o PLAN]``.

Planner options are passed only to the planners that accept them; giving one
to another planner, or a value the planner rejects, is exit status 2.

The default planner is ``optimal``. Its search gets ``--search-time-limit``
seconds (default 10, at most half of ``--time-limit``); past them the plan is
made by ``suboptimal`` and says so (``"planner": "suboptimal"``,
``"fallback": {"from": "optimal", "reason": "time limit 10 s"}``).
``--time-limit`` bounds the whole command (exit 2, nothing written).

``--orient`` gives each leaf an ``orient`` object (docs/formats.md, "Plan
file"): the squeeze sequence orienting each part that reaches it
(:mod:`shapediam.orienting.leaves`), generalized parts included (a part with a
partial plateau from the intervals it can have there); a part of constant
width cannot be oriented (exit 2, the part named); without it the output is
unchanged. With generalized parts every planner's plan carries
``d_equivalent`` (:func:`shapediam.recognition.planning.d_equivalent_records`),
and a plan telling no part apart because they are d-equivalent says so.
"""

from __future__ import annotations

from shapediam.errors import InvalidInputError
from shapediam.io import read_parts
from shapediam.recognition.planning import DEFAULT_PLANNER, OPTIMAL_SEARCH_LIMIT, PLANNERS, plan_parts
from shapediam.cli._common import add_budget_options, add_output_option, budget_from_args, emit, positive_float, seconds_value, warn


def register(sub) -> None:
    p = sub.add_parser("plan", help="a grasp plan recognising each part (Rao & Goldberg 3.5)")
    p.add_argument("parts", metavar="PARTS", help="parts file (.json)")
    p.add_argument("--eps", type=positive_float, required=True, help="sensor error bound (> 0)")
    p.add_argument("--planner", default=DEFAULT_PLANNER, choices=sorted(PLANNERS),
                   help=f"planning algorithm (default {DEFAULT_PLANNER}, falling back to suboptimal when its "
                        "search passes --search-time-limit)")
    p.add_argument("--search-time-limit", metavar="SECONDS", type=seconds_value, default=None,
                   help=f"optimal: seconds the search may take before the plan is made by suboptimal instead "
                        f"(default {OPTIMAL_SEARCH_LIMIT:g}, and at most half of --time-limit)")
    p.add_argument("--no-fallback", dest="fallback", action="store_false",
                   help="optimal: exit 2 when the search passes --search-time-limit instead of falling back")
    p.add_argument("--angle", choices=["sensor", "rotation"], default=None,
                   help="suboptimal: pick angles for sensor margin (default) or rotation margin")
    p.add_argument("--variant", choices=["package", "paper"], default=None,
                   help="suboptimal: the package's corrected planner (default) or the paper's as printed")
    p.add_argument("--leaf-rule", default=None, metavar="RULE",
                   help="optimal: separable (default; a leaf only for parts no grasp sequence tells apart) or "
                        "sigma-equivalent (a leaf as soon as the parts left are pairwise sigma-equivalent, the "
                        "printed OPT_GRASP's rule; 'spec' is its deprecated old name); "
                        "paper-optimal: text (default) or pseudocode")
    p.add_argument("--factor", type=positive_float, default=None,
                   help="paper-optimal: graph join threshold as a multiple of eps (default 1, the paper's G_eps)")
    p.add_argument("--orient", action="store_true",
                   help="also give each leaf the shortest squeeze sequence bringing the identified part from "
                        "its possible orientations there to one final orientation (the leaf's 'orient')")
    add_budget_options(p)
    add_output_option(p)
    p.set_defaults(func=run)


# Which planner accepts which option (the planners validate the values).
_OPTIONS = {
    "angle": ("--angle", ("suboptimal",)),
    "variant": ("--variant", ("suboptimal",)),
    "leaf_rule": ("--leaf-rule", ("optimal", "paper-optimal")),
    "factor": ("--factor", ("paper-optimal",)),
}


def _leaves(node: dict):
    """The part lists of a plan tree's leaves (JSON form), depth first."""
    if "leaf" in node:
        yield node["leaf"]
    else:
        for branch in node["branches"]:
            yield from _leaves(branch["node"])


def _d_classes(names: list, pairs: list) -> int:
    """How many d-equivalence classes the plan's ``d_equivalent`` pairs leave of the parts."""
    head = {n: n for n in names}

    def find(n):
        while head[n] != n:
            n = head[n]
        return n

    for rec in pairs:
        a, b = (find(n) for n in rec["parts"])
        head[b] = a
    return len({find(n) for n in names})


def run(args) -> int:
    budget = budget_from_args(args)  # --time-limit covers the whole command, reading included
    from shapediam.recognition import as_parts  # parts with bulges (arcs, issue 12); polygons as before

    parts = as_parts(read_parts(args.parts, bulges=True))
    budget.check("reading the parts")
    options = {}
    for key, (flag, planners) in _OPTIONS.items():
        val = getattr(args, key, None)
        if val is None:
            continue
        if args.planner not in planners:
            raise InvalidInputError(f"{flag} applies to --planner {' or '.join(planners)} only, not {args.planner!r}")
        options[key] = val
    if args.planner != "optimal" and (args.search_time_limit is not None or not args.fallback):
        flag = "--search-time-limit" if args.search_time_limit is not None else "--no-fallback"
        raise InvalidInputError(f"{flag} applies to --planner optimal only, not {args.planner!r}")
    search = OPTIMAL_SEARCH_LIMIT if args.search_time_limit is None else args.search_time_limit
    plan = plan_parts(parts, args.eps, args.planner, search_time_limit=search, fallback=args.fallback,
                      budget=budget, **options)
    if args.orient:
        from shapediam.orienting.leaves import with_orient
        from shapediam.recognition.squeeze import transfer_function

        plan = with_orient({p.name: transfer_function(p.polygon) for p in parts}, plan, budget)
    out = plan.to_json()
    out.setdefault("sigma_equivalent", [])
    # A non-convex part is replaced by its hull, and the output says so.
    out["hull_used"] = [p.name for p in parts if p.hull_used]
    out.setdefault("warnings", [])
    if len(parts) > 1 and all(len(set(leaf)) == len(parts) for leaf in _leaves(out["root"])):
        classes = _d_classes([p.name for p in parts], out.get("d_equivalent") or [])
        if classes == 1:
            # One diameter function up to a shift: every reading of one is a reading of the other, whatever eps.
            warn(out, f"the plan tells no part apart: every leaf names all {len(parts)} parts; they are "
                      "d-equivalent (one diameter function up to a shift; d_equivalent lists the pairs), so no "
                      "grasp sequence at any --eps tells them apart ('shapediam verify' accepts such a leaf: "
                      "d-equivalent parts are truly sigma-equivalent)", "plan")
        else:
            # Not "they differ at no eps": planners list eps-confusable pairs in sigma_equivalent too (at
            # threshold 2 eps), and 'shapediam verify' rejects a leaf of parts that are not truly sigma-equivalent.
            tail = ("a smaller --eps may tell apart only parts that are not d-equivalent (d_equivalent lists the "
                    "pairs no eps separates)" if classes < len(parts) else "a smaller --eps may tell them apart")
            warn(out, f"the plan tells no part apart: every leaf names all {len(parts)} parts; at --eps {args.eps:g} "
                      "no grasp sequence separates them (sigma_equivalent lists the pairs and the threshold each was "
                      "compared at); 'shapediam verify' fails such a plan unless the parts are truly "
                      f"sigma-equivalent, and {tail}", "plan")
    if out.get("unresolved"):
        groups = "; ".join(", ".join(g) for g in out["unresolved"])
        warn(out, f"the greedy rule (parts with partial plateaus) ended {len(out['unresolved'])} branch(es) without "
                  f"telling these parts apart: {groups}; 'shapediam verify' fails such a plan: try --planner optimal "
                  "(iterative deepening) or a smaller --eps", "plan")
    emit(out, args)
    return 0
