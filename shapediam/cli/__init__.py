"""The ``shapediam`` command (spec.md, "The shapediam command").

Each subcommand lives in its own module ``shapediam.cli.cmd_<name>`` with
``register(subparsers)``; this module only dispatches and turns every
:class:`~shapediam.errors.ShapediamError` (and bad options) into exit status 2
with one line on standard error.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from ..errors import ShapediamError

__all__ = ["main", "COMMANDS"]

# Order is the order of spec.md's table.
COMMANDS = ["diameter", "validate", "family", "minimal", "plan", "verify", "probe", "reproduce"]


class UsageError(Exception):
    pass


class _Parser(argparse.ArgumentParser):
    """argparse that reports bad options in one line, without usage text."""

    def error(self, message):  # noqa: D401 - argparse API
        raise UsageError(f"{self.prog}: {message}")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="shapediam", description="Shape from diameter and optimal probing, executable.")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for name in COMMANDS:
        try:
            mod = importlib.import_module(f"shapediam.cli.cmd_{name}")
        except ModuleNotFoundError as exc:
            if exc.name != f"shapediam.cli.cmd_{name}":
                raise
            p = sub.add_parser(name, help="(not implemented yet)")
            p.add_argument("rest", nargs=argparse.REMAINDER)
            p.set_defaults(func=_not_implemented(name))
            continue
        mod.register(sub)
    return parser


def _not_implemented(name):
    def run(args):
        raise ShapediamError(f"'{name}' is not implemented yet")

    return run


def main(argv=None) -> int:
    prog = "shapediam"
    try:
        args = build_parser().parse_args(argv)
        prog = f"shapediam {args.command}"
        code = args.func(args)
        return 0 if code is None else int(code)
    except UsageError as exc:
        print(f"{exc}", file=sys.stderr)
        return 2
    except ShapediamError as exc:
        print(f"{prog}: error: {_one_line(exc)}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        return 0
    except KeyboardInterrupt:
        print("shapediam: interrupted", file=sys.stderr)
        return 130


def _one_line(exc) -> str:
    return " ".join(str(exc).split()) or type(exc).__name__


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
