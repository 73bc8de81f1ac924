"""``shapediam validate FUNC``: Theorem 1 of Rao & Goldberg, corrected, on a user function.

Prints ``valid``, the ``reasons`` it is not, and for a valid function
``vertices``, a polygon having it; beside them the transitions and slope
jumps, Theorem 1's conditions as printed (``printed_conditions``) and the
realised polygon's largest deviation from the input (``max_error``, relative
to the largest amplitude). The answer is data: exit 0 whether valid or not;
exit 2 for a malformed file.
"""

from __future__ import annotations

from ..validity import read_function, validate_diameter_function
from ._common import add_output_option, emit


def register(sub) -> None:
    p = sub.add_parser("validate", help="is a piecewise sinusoid a diameter function? (Theorem 1)")
    p.add_argument("function", metavar="FUNC",
                   help='function file {"pieces": [{"start", "end", "l", "alpha"}, ...]} covering [0, pi) or [0, 2 pi)')
    add_output_option(p)
    p.set_defaults(func=run)


def run(args) -> int:
    f = read_function(args.function)
    emit(validate_diameter_function(f).as_dict(), args)
    return 0
