"""Helpers shared by the subcommands: options, output, number parsing."""

from __future__ import annotations

import argparse
import math
import sys

from ..errors import InvalidInputError
from ..io import dumps, write_json_atomic

__all__ = ["add_output_option", "emit", "positive_float", "finite_float", "nonneg_int", "positive_int"]


def add_output_option(p: argparse.ArgumentParser) -> None:
    p.add_argument("-o", "--output", metavar="FILE", help="write the JSON to FILE (atomically) instead of stdout")


def emit(obj, args) -> None:
    """Print JSON to stdout, or write it atomically to ``args.output``."""
    out = getattr(args, "output", None)
    if out:
        write_json_atomic(out, obj)
    else:
        sys.stdout.write(dumps(obj) + "\n")


def finite_float(text: str) -> float:
    try:
        x = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not math.isfinite(x):
        raise argparse.ArgumentTypeError(f"{text!r} is not a finite number")
    return x


def positive_float(text: str) -> float:
    x = finite_float(text)
    if x <= 0:
        raise argparse.ArgumentTypeError(f"must be > 0, got {text}")
    return x


def _int_at_least(text: str, low: int) -> int:
    try:
        x = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if x < low:
        raise argparse.ArgumentTypeError(f"must be >= {low}, got {text}")
    return x


def nonneg_int(text: str) -> int:
    return _int_at_least(text, 0)


def positive_int(text: str) -> int:
    return _int_at_least(text, 1)


def require_positive(name: str, value: float) -> float:
    """Library-side check with the error class the CLI turns into exit 2."""
    if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
        raise InvalidInputError(f"{name} must be a positive finite number, got {value!r}")
    return float(value)
