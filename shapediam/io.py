"""Reading and writing the files of spec.md, atomically.

Parts files, plan files, diameter-function files and segment files are JSON.
Readers raise :class:`~shapediam.errors.FileFormatError` naming what is wrong;
writers never leave a half-written file (write to a temporary file in the
same folder, then rename).
"""

from __future__ import annotations

import json
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path

from .errors import FileFormatError, GeometryError, OutputError
from .polygon import Polygon

__all__ = ["Part", "read_json", "read_parts", "parts_to_json", "write_json_atomic", "write_bytes_atomic", "dumps"]


@dataclass(frozen=True)
class Part:
    """A named part: the polygon and whether its hull replaced the input."""

    name: str
    polygon: Polygon

    @property
    def hull_used(self) -> bool:
        return self.polygon.hull_used


def read_json(path, what: str = "file"):
    """Parse a JSON file, turning every failure into FileFormatError."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise FileFormatError(f"{what} {str(p)!r} does not exist") from None
    except IsADirectoryError:
        raise FileFormatError(f"{what} {str(p)!r} is a directory") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise FileFormatError(f"cannot read {what} {str(p)!r}: {exc}") from None
    try:
        return json.loads(text, parse_constant=_reject_constant)
    except json.JSONDecodeError as exc:
        raise FileFormatError(f"{what} {str(p)!r} is not valid JSON: {exc.msg} at line {exc.lineno} column {exc.colno}") from None
    except RecursionError:
        # json's parser recurses once per nesting level; no shapediam file nests deeper than a few levels.
        raise FileFormatError(f"{what} {str(p)!r} is nested too deeply to be a shapediam file") from None
    except ValueError as exc:
        raise FileFormatError(f"{what} {str(p)!r}: {exc}") from None


def _reject_constant(name):
    raise ValueError(f"{name} is not a number shapediam accepts")


def parse_parts(data, source: str = "parts file") -> list[Part]:
    """Validate the ``{"parts": [{"name", "vertices"}, ...]}`` structure."""
    if not isinstance(data, dict) or "parts" not in data:
        raise FileFormatError(f"{source}: expected an object with a 'parts' list")
    items = data["parts"]
    if not isinstance(items, list) or not items:
        raise FileFormatError(f"{source}: 'parts' must be a non-empty list")
    parts, seen = [], set()
    for i, item in enumerate(items):
        if not isinstance(item, dict):
            raise FileFormatError(f"{source}: part {i} is not an object")
        name = item.get("name")
        if not isinstance(name, str) or not name.strip():
            raise FileFormatError(f"{source}: part {i} needs a non-empty string 'name'")
        if name in seen:
            raise FileFormatError(f"{source}: part name {name!r} appears twice")
        seen.add(name)
        verts = item.get("vertices")
        if not isinstance(verts, list) or not all(
            isinstance(v, list) and len(v) == 2 and all(_is_number(c) for c in v) for v in verts
        ):
            raise FileFormatError(f"{source}: part {name!r}: 'vertices' must be a list of [x, y] numbers")
        try:
            parts.append(Part(name, Polygon(verts)))
        except GeometryError as exc:
            raise type(exc)(f"{source}: part {name!r}: {exc}") from None
    return parts


def _is_number(x) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def read_parts(path) -> list[Part]:
    """Read a parts file (spec.md) into named polygons."""
    return parse_parts(read_json(path, "parts file"), f"parts file {str(path)!r}")


def parts_to_json(parts) -> dict:
    """The parts-file structure for ``(name, polygon)`` pairs or Parts."""
    out = []
    for p in parts:
        name, poly = (p.name, p.polygon) if isinstance(p, Part) else p
        out.append({"name": name, "vertices": poly.to_list() if isinstance(poly, Polygon) else poly})
    return {"parts": out}


def dumps(obj, indent: int | None = 2) -> str:
    """JSON text with no NaN or infinity (``null`` must be used instead)."""
    return json.dumps(obj, indent=indent, allow_nan=False)


def _current_umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


_UMASK = _current_umask()


def write_bytes_atomic(path, data: bytes, make_parents: bool = False) -> None:
    """Write ``data`` to ``path`` through a temporary file and a rename.

    The folder must exist unless ``make_parents`` (the figure writers use
    it); a user's ``-o`` into a missing folder is an error, not a new folder.

    Raises
    ------
    OutputError
        The folder is missing, the path is a folder, or the OS refuses.
    """
    p = Path(path)
    if make_parents:
        p.parent.mkdir(parents=True, exist_ok=True)
    elif not p.parent.is_dir():
        raise OutputError(f"cannot write {str(p)!r}: folder {str(p.parent)!r} does not exist")
    if p.is_dir():
        raise OutputError(f"cannot write {str(p)!r}: it is a folder")
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", suffix=".tmp", dir=p.parent)
    except OSError as exc:
        raise OutputError(f"cannot write {str(p)!r}: {exc.strerror or exc}") from None
    try:
        # mkstemp makes the file 0600; give it the mode a plain open() would.
        os.fchmod(fd, 0o666 & ~_UMASK)
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, p)
    except BaseException as exc:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        if isinstance(exc, OSError):
            raise OutputError(f"cannot write {str(p)!r}: {exc.strerror or exc}") from None
        raise


def write_json_atomic(path, obj, indent: int | None = 2, make_parents: bool = False) -> None:
    """Serialise first, then write atomically: an error leaves no file behind."""
    text = dumps(obj, indent=indent) + "\n"
    write_bytes_atomic(path, text.encode("utf-8"), make_parents=make_parents)
