"""``shapediam verify PARTS PLAN``: exact check of a plan (exit 1 when wrong).

By default the report also gives ``rotation_tolerance`` (the largest
gripper-rotation error the plan survives) and ``noise_tolerance`` (the
largest sensor error bound), each found by bisection on the exact verifier;
``--no-tolerances`` skips them (they are then null).

A plan whose leaves carry ``orient`` (``shapediam plan --orient``) also gets
``orient_correct`` and ``orient_failures``: every leaf's squeeze sequence,
run exactly from every orientation the part can have there, ends at its
``final`` (:func:`shapediam.orienting.leaves.check_orient`: for a part with
a partial plateau, from the whole interval set it can have there).

Parts may carry bulges (arcs), also with a partial plateau (a circular
sector): their orientations are then tracked as sets, exactly
(:mod:`shapediam.recognition.intervals`), instead of exit 2.
"""

from __future__ import annotations

from shapediam.io import read_parts
from shapediam.recognition.plan import read_plan
from shapediam.cli._common import add_budget_options, add_output_option, budget_from_args, emit, positive_float


def register(sub) -> None:
    p = sub.add_parser("verify", help="check a plan for every part, orientation and reading")
    p.add_argument("parts", metavar="PARTS", help="parts file (.json)")
    p.add_argument("plan", metavar="PLAN", help="plan file (.json), as written by 'shapediam plan'")
    p.add_argument("--eps", type=positive_float, default=None, help="sensor error bound (default: the plan's eps)")
    p.add_argument("--no-tolerances", dest="tolerances", action="store_false",
                   help="skip the bisections for rotation_tolerance and noise_tolerance (reported as null)")
    add_budget_options(p)
    add_output_option(p)
    p.set_defaults(func=run)


def run(args) -> int:
    from shapediam.recognition.verify import verify_plan  # networkx: imported only when a plan is verified

    # The limit covers reading too: a 30 MB plan takes seconds to check against its schema and parse.
    budget = budget_from_args(args)
    from shapediam.recognition import as_parts  # parts with bulges (arcs, issue 12); polygons as before

    parts = as_parts(read_parts(args.parts, bulges=True))
    plan = read_plan(args.plan)
    budget.check("reading the parts and the plan")
    rep = verify_plan(parts, plan, eps=args.eps, tolerances=args.tolerances, budget=budget)
    out = rep.to_json()
    orient_ok = True
    from shapediam.orienting.leaves import has_orient

    if has_orient(plan.root):  # written by 'shapediam plan --orient'; other plans report as before
        from shapediam.orienting.leaves import check_orient  # polygons as before; partial plateaus as sets

        out.update(check_orient(parts, plan))
        orient_ok = out["orient_correct"]
    emit(out, args)
    return 0 if rep.correct and rep.orientations_correct is not False and orient_ok else 1
