"""``shapediam validate FUNC``: Theorem 1 of Rao & Goldberg, corrected, on a user function.

Prints ``valid``, the ``reasons`` it is not, and for a valid function
``vertices``, a polygon having it; beside them the transitions and slope
jumps, Theorem 1's conditions as printed (``printed_conditions``) and the
realised polygon's largest deviation from the input (``max_error``, relative
to the largest amplitude). The answer is data: exit 0 whether valid or not;
exit 2 for a malformed file. FUNC may be what ``shapediam diameter`` prints:
a list of per-part records gives a list of answers (each with the part's
``name``; a record whose pieces are unusable gets ``error`` instead, exit 1),
one record or ``{"pieces": ...}`` gives one answer (``docs/formats.md``).
"""

from __future__ import annotations

from ..errors import ShapediamError
from ..io import _describe, read_json
from ._batch import failed_exit
from ._common import add_output_option, emit


def register(sub) -> None:
    p = sub.add_parser("validate", help="is a piecewise sinusoid a diameter function? (Theorem 1)")
    p.add_argument("function", metavar="FUNC",
                   help='function file: {"pieces": [{"start", "end", "l", "alpha"}, ...]} covering [0, pi) '
                        "or [0, 2 pi), or what 'shapediam diameter' prints (a list of such records)")
    p.add_argument("--quiet", "-q", action="store_true",
                   help="accepted like the other subcommands' --quiet; no effect (validate prints no progress)")
    add_output_option(p)
    p.set_defaults(func=run)


def run(args) -> int:
    from ..validity import function_records  # numpy: imported when used, not for --help

    source = _describe(args.function, "function file")
    records, many = function_records(read_json(args.function, "function file"), source)
    if not many:
        emit(_result(records[0], source), args)
        return 0
    out = []
    for i, rec in enumerate(records):
        name = rec.get("name")
        where = f"{source}: record {i}" + (f" ({name!r})" if name is not None else "")
        try:
            res = _result(rec, where)
        except ShapediamError as exc:
            # One malformed record must not hide the others' answers.
            res = {"error": " ".join(str(exc).split())}
        out.append(res if name is None else {"name": name, **res})
    emit(out, args)
    return failed_exit("validate", out, noun="record")


def _result(record: dict, source: str) -> dict:
    from ..validity import parse_function, validate_diameter_function

    return validate_diameter_function(parse_function(record, source)).as_dict()
