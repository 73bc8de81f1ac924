"""``shapediam diameter PARTS [--at PHI ...]``."""

from __future__ import annotations

from ..io import read_parts
from ._common import add_output_option, angle_float, emit


def register(sub) -> None:
    p = sub.add_parser("diameter", help="exact diameter function of each part")
    p.add_argument("parts", metavar="PARTS", help="parts file (.json)")
    p.add_argument("--at", metavar="PHI", type=angle_float, nargs="+", action="extend", default=None,
                   help="also evaluate d at these angles (radians)")
    p.add_argument("--quiet", "-q", action="store_true",
                   help="accepted like the other subcommands' --quiet; no effect (diameter prints no progress)")
    add_output_option(p)
    p.set_defaults(func=run)


def diameter_record(part, at=None) -> dict:
    from ..diameter import diameter_function  # numpy: imported when used, not for --help

    d = diameter_function(part.polygon)
    rec = {"name": part.name, "perimeter": part.polygon.perimeter}
    rec.update(d.to_dict())
    rec["hull_used"] = part.hull_used
    if at is not None:
        rec["values"] = [float(v) for v in d(at)]
    return rec


def run(args) -> int:
    parts = read_parts(args.parts)
    emit([diameter_record(p, args.at) for p in parts], args)
    return 0
