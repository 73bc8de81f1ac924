"""Exceptions raised by shapediam.

Every error the library raises on bad input is a :class:`ShapediamError`, so a
script can catch one class; the command line turns each into exit status 2 and
one line on standard error.
"""

from __future__ import annotations

__all__ = [
    "ShapediamError",
    "InvalidInputError",
    "InvalidTypeError",
    "GeometryError",
    "DegenerateGeometryError",
    "InvalidDiameterFunctionError",
    "FileFormatError",
    "SigmaEquivalentError",
    "SolverError",
    "UniqueFamilyError",
    "OutputError",
    "TimeLimitError",
    "ResourceLimitError",
]


class ShapediamError(Exception):
    """Base class of every error shapediam raises on purpose."""


class InvalidInputError(ShapediamError, ValueError):
    """A parameter is out of its domain (eps <= 0, a negative count, ...)."""


class InvalidTypeError(InvalidInputError, TypeError):
    """An argument of the wrong kind (a string for a count, None for a polygon, ...).

    Also a ``TypeError``, so code that catches the builtin keeps working.
    """


class GeometryError(InvalidInputError):
    """Coordinates that cannot describe a part (non-finite, wrong shape)."""


class DegenerateGeometryError(GeometryError):
    """Fewer than three non-collinear points: the hull has no interior."""


class InvalidDiameterFunctionError(InvalidInputError):
    """A piecewise sinusoid that is not the diameter function of any polygon.

    ``reasons`` lists every failed condition, each a short sentence.
    """

    def __init__(self, message: str, reasons: list[str] | None = None):
        super().__init__(message)
        self.reasons = list(reasons or [])


class FileFormatError(ShapediamError, ValueError):
    """A parts, plan, function or segments file that does not follow its format (docs/formats.md)."""


class SigmaEquivalentError(ShapediamError):
    """Parts that no grasp sequence can tell apart (Rao & Goldberg, 3.2)."""

    def __init__(self, message: str, pairs=None):
        super().__init__(message)
        self.pairs = list(pairs or [])


class SolverError(ShapediamError):
    """An optimisation back end failed or returned an uncheckable answer."""


class UniqueFamilyError(ShapediamError):
    """The diameter function has exactly one polygon (a parallelogram's)."""


class OutputError(ShapediamError):
    """An output file that cannot be written (missing folder, permissions)."""


class TimeLimitError(ShapediamError):
    """Work that passed the time limit it was given (``time_limit=`` or a budget).

    ``limit`` is the limit in seconds, ``what`` what was running.
    """

    def __init__(self, message: str, limit: float | None = None, what: str | None = None):
        super().__init__(message)
        self.limit = limit
        self.what = what


class ResourceLimitError(ShapediamError):
    """A request whose predicted memory exceeds the limit, refused before allocating.

    ``predicted`` and ``limit`` are in bytes.
    """

    def __init__(self, message: str, predicted: float | None = None, limit: int | None = None):
        super().__init__(message)
        self.predicted = predicted
        self.limit = limit
