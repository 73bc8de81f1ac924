"""``shapediam family PARTS --count K [--seed S]`` (spec.md; Theorem 3 of Rao & Goldberg)."""

from __future__ import annotations

from ..diameter import diameter_function
from ..errors import ShapediamError, UniqueFamilyError
from ..family import PolygonFamily, is_family_member
from ..io import parts_to_json, read_parts
from ._common import add_output_option, emit, nonneg_int, positive_int


def register(sub) -> None:
    p = sub.add_parser("family", help="K distinct convex polygons with each part's diameter function")
    p.add_argument("parts", metavar="PARTS", help="parts file (.json)")
    p.add_argument("--count", "-k", metavar="K", type=positive_int, required=True,
                   help="how many polygons per part")
    p.add_argument("--seed", metavar="S", type=nonneg_int, default=0, help="random seed (default 0)")
    add_output_option(p)
    p.set_defaults(func=run)


def run(args) -> int:
    parts = read_parts(args.parts)
    out = []
    for i, part in enumerate(parts):
        d = diameter_function(part.polygon)
        try:
            fam = PolygonFamily.from_diameter(d)
        except UniqueFamilyError as exc:
            raise UniqueFamilyError(f"part {part.name!r}: {exc}") from None
        members = fam.sample(args.count, seed=[args.seed, i])
        for k, Q in enumerate(members, 1):
            if not is_family_member(Q, d):  # never print an unchecked member
                raise ShapediamError(f"part {part.name!r}: member {k} failed the diameter-function check")
            out.append((f"{part.name}-{k}", Q))
    emit(parts_to_json(out), args)
    return 0
