"""``shapediam reproduce [--out DIR]``: run every notebook, list what it wrote."""

from __future__ import annotations

from ..repro import reproduce
from ._common import emit


def register(sub) -> None:
    p = sub.add_parser("reproduce", help="regenerate every figure and table from the notebooks")
    p.add_argument("--out", metavar="DIR", default="figures", help="output folder (default: figures)")
    p.add_argument("--fast", action="store_true", help="the test suite's fast mode (smaller sweeps)")
    p.set_defaults(func=run, output=None)


def run(args) -> int:
    done = reproduce(args.out, fast=args.fast)
    emit({"out": args.out, "notebooks": done, "files": [f for d in done for f in d["files"]]}, args)
    return 0
