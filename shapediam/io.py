"""Reading and writing shapediam's files (``docs/formats.md``), atomically.

Parts files, plan files, diameter-function files and segment files are JSON.
Readers raise :class:`~shapediam.errors.FileFormatError` naming what is wrong;
they read at most a bounded number of bytes (:func:`max_input_size`, 64 MiB
by default) and ``"-"`` is standard input. Writers never leave a half-written
file or a temporary behind (a temporary file in the same folder, then a
rename), write through devices and FIFOs instead of replacing them, and keep
a replaced file's mode; ``"-"`` is standard output.
"""

from __future__ import annotations

import contextlib
import contextvars
import json
import os
import re
import signal
import stat
import sys
import tempfile
import threading
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from shapediam.errors import FileFormatError, GeometryError, InvalidInputError, OutputError

if TYPE_CHECKING:  # imported where used, so that the CLI's parser (and --help) needs no numpy
    from shapediam.geometry.polygon import Polygon

__all__ = ["Part", "ArcPart", "read_json", "read_parts", "parts_to_json", "write_json_atomic", "write_bytes_atomic", "dumps",
           "read_input_bytes", "write_stdout", "parse_size", "max_input_size", "input_size_limit",
           "DEFAULT_MAX_INPUT_SIZE", "MAX_INPUT_SIZE_ENV", "STDIO", "stderr_line"]


@dataclass(frozen=True)
class Part:
    """A named part: the polygon and whether its hull replaced the input."""

    name: str
    polygon: Polygon

    @property
    def hull_used(self) -> bool:
        return self.polygon.hull_used


@dataclass(frozen=True)
class ArcPart:
    """A named generalized part as read (``docs/formats.md``, "Generalized parts").

    ``vertices`` in file order and one ``bulges`` entry per edge, checked for
    shape and finiteness only; :class:`shapediam.geometry.GeneralizedPolygon`
    checks convexity (the reader does not import it).
    """

    name: str
    vertices: tuple
    bulges: tuple

    @property
    def hull_used(self) -> bool:
        return False


# ---------------------------------------------------------------- reading, bounded

#: The file name that means standard input (as an input) or standard output (as ``-o``).
STDIO = "-"
#: Inputs larger than this many bytes are refused (64 MiB: the largest shapediam file in practice is a few MiB).
DEFAULT_MAX_INPUT_SIZE = 64 * 2**20
#: Environment variable overriding the default limit (same syntax as ``--max-input-size``).
MAX_INPUT_SIZE_ENV = "SHAPEDIAM_MAX_INPUT_SIZE"

_READ_CHUNK = 2**20
_limit_override: contextvars.ContextVar[int | None] = contextvars.ContextVar("shapediam_max_input_size", default=None)
_SIZE_RE = re.compile(r"\s*(\d+(?:\.\d*)?|\.\d+)\s*(?:([kmgt])(i?b)?|(b))?\s*", re.IGNORECASE)
_UNIT_POWER = {"k": 1, "m": 2, "g": 3, "t": 4}


def parse_size(text) -> int:
    """A byte count from ``"65536"``, ``"10M"``, ``"1.5GiB"`` or ``"10MB"``.

    ``K``, ``M``, ``G``, ``T`` and ``KiB`` ... ``TiB`` are powers of 1024;
    ``KB`` ... ``TB`` are powers of 1000 (the GNU coreutils convention); a
    bare number or ``B`` is bytes. The result is at least 1.

    Raises
    ------
    InvalidInputError
        Not a size, or smaller than one byte.
    """
    if isinstance(text, int) and not isinstance(text, bool):
        value = text
    else:
        m = _SIZE_RE.fullmatch(str(text))
        if m is None:
            raise InvalidInputError(f"{text!r} is not a size (examples: 65536, 10M, 1.5G, 100MB)")
        number, unit, suffix = m.group(1), m.group(2), m.group(3)
        base = 1000 if suffix and suffix.lower() == "b" else 1024
        value = int(float(number) * base ** _UNIT_POWER[unit.lower()]) if unit else int(float(number))
    if value < 1:
        raise InvalidInputError(f"a size must be at least 1 byte, got {text!r}")
    return value


def max_input_size() -> int:
    """The input size limit in force: :func:`input_size_limit`, else the environment, else the default."""
    limit = _limit_override.get()
    if limit is not None:
        return limit
    env = os.environ.get(MAX_INPUT_SIZE_ENV)
    if env is None or not env.strip():
        return DEFAULT_MAX_INPUT_SIZE
    try:
        return parse_size(env)
    except InvalidInputError as exc:
        raise InvalidInputError(f"environment variable {MAX_INPUT_SIZE_ENV}: {exc}") from None


@contextlib.contextmanager
def input_size_limit(limit):
    """Within the block, inputs read by :func:`read_json` are limited to ``limit`` bytes.

    ``limit`` is an int or a size string (:func:`parse_size`); ``None``
    leaves the limit in force unchanged. The command line's
    ``--max-input-size`` is this.
    """
    token = _limit_override.set(parse_size(limit)) if limit is not None else None
    try:
        yield
    finally:
        if token is not None:
            _limit_override.reset(token)


def _describe(path, what: str) -> str:
    return f"{what} on standard input" if os.fspath(path) == STDIO else f"{what} {os.fspath(path)!r}"


def _too_large(path, what: str, limit: int) -> FileFormatError:
    return FileFormatError(f"{_describe(path, what)} is larger than the input size limit of {_format_size(limit)}; "
                           f"raise it with --max-input-size or {MAX_INPUT_SIZE_ENV} if this is really a shapediam file")


def _format_size(n: int) -> str:
    for power, unit in ((3, "GiB"), (2, "MiB"), (1, "KiB")):
        if n >= 1024**power and n % 1024**power == 0:
            return f"{n // 1024**power} {unit}"
    return f"{n} bytes"


def _read_bounded(stream, limit: int):
    """At most ``limit + 1`` bytes of ``stream``, in chunks; None when it holds more than ``limit``."""
    chunks, total = [], 0
    while True:
        chunk = stream.read(min(_READ_CHUNK, limit + 1 - total))
        if not chunk:
            return b"".join(chunks)
        if isinstance(chunk, str):  # a text stream standing in for stdin (tests, notebooks)
            chunk = chunk.encode("utf-8")
        chunks.append(chunk)
        total += len(chunk)
        if total > limit:
            return None


def read_input_bytes(path, what: str = "file", max_size=None) -> bytes:
    """The bytes of an input file, or of standard input for ``"-"``, refusing more than the limit.

    Never reads more than ``limit + 1`` bytes, so ``/dev/zero`` or an endless
    pipe is refused at once instead of exhausting memory; a regular file whose
    size already exceeds the limit is refused without being read.

    Parameters
    ----------
    path : str or os.PathLike
        The file, or ``"-"`` for standard input.
    what : str
        What the file is, for messages ("parts file", ...).
    max_size : int or str, optional
        Limit in bytes (or a size string, :func:`parse_size`); default
        :func:`max_input_size`.

    Raises
    ------
    FileFormatError
        Missing, a folder, unreadable, or larger than the limit.
    """
    limit = max_input_size() if max_size is None else parse_size(max_size)
    name = os.fspath(path)
    if name == STDIO:
        stream = sys.stdin
        if stream is None:
            raise FileFormatError(f"cannot read {what} from standard input: it is closed")
        try:
            data = _read_bounded(getattr(stream, "buffer", stream), limit)
        except (OSError, ValueError) as exc:
            raise FileFormatError(f"cannot read {what} from standard input: {getattr(exc, 'strerror', None) or exc}") from None
    else:
        try:
            with open(name, "rb") as fh:
                st = os.fstat(fh.fileno())
                if stat.S_ISREG(st.st_mode) and st.st_size > limit:
                    raise _too_large(path, what, limit)
                data = _read_bounded(fh, limit)
        except FileNotFoundError:
            raise FileFormatError(f"{what} {name!r} does not exist") from None
        except IsADirectoryError:
            raise FileFormatError(f"{what} {name!r} is a directory") from None
        except OSError as exc:
            raise FileFormatError(f"cannot read {what} {name!r}: {exc.strerror or exc}") from None
    if data is None:
        raise _too_large(path, what, limit)
    return data


def read_json(path, what: str = "file", max_size=None):
    """Parse a JSON file (``"-"``: standard input), turning every failure into FileFormatError.

    The input is bounded by :func:`read_input_bytes` and must be UTF-8.
    """
    data = read_input_bytes(path, what, max_size)
    desc = _describe(path, what)
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise FileFormatError(f"{desc} is not UTF-8 text (byte 0x{data[exc.start]:02x} at offset {exc.start}); "
                              "shapediam files are JSON in UTF-8") from None
    try:
        return json.loads(text, parse_constant=_reject_constant, object_pairs_hook=_no_duplicate_keys)
    except json.JSONDecodeError as exc:
        raise FileFormatError(f"{desc} is not valid JSON: {exc.msg} at line {exc.lineno} column {exc.colno}") from None
    except RecursionError:
        # json's parser recurses once per nesting level; no shapediam file nests deeper than a few levels.
        raise FileFormatError(f"{desc} is nested too deeply to be a shapediam file") from None
    except ValueError as exc:
        raise FileFormatError(f"{desc}: {exc}") from None


def _no_duplicate_keys(pairs):
    """A JSON object as a dict; a key given twice is refused (json would silently keep the last one)."""
    obj = dict(pairs)
    if len(obj) != len(pairs):
        seen = set()
        for key, _ in pairs:
            if key in seen:
                raise ValueError(f"key {key!r} appears twice in one object")
            seen.add(key)
    return obj


def _reject_constant(name):
    raise ValueError(f"{name} is not a number shapediam accepts")


def parse_parts(data, source: str = "parts file", bulges: bool = False) -> list[Part]:
    """Check a parsed parts file and build its named polygons.

    The structure is checked against the shipped schema
    (``shapediam/schemas/parts.json``, documented in ``docs/formats.md``):
    missing and unknown keys are errors naming them. Then names must be
    distinct and each vertex list must describe a part.

    Parameters
    ----------
    data : object
        The parsed JSON, ``{"parts": [{"name": str, "vertices": (n, 2) list}, ...]}``.
    source : str
        How messages name the file, e.g. ``"parts file 'x.json'"``.
    bulges : bool
        Accept parts with ``"bulges"`` (arc edges), returned as :class:`ArcPart`;
        otherwise such a part is refused (the polygon commands do not handle arcs).

    Raises
    ------
    FileFormatError
        The structure does not follow the format, or a name repeats, or
        ``bulges`` has the wrong length or a number beyond the float range.
    GeometryError
        A vertex list is no part (too few points, non-finite, degenerate).
    """
    from shapediam.geometry.polygon import Polygon
    from shapediam.schemas import check

    check("parts", data, source)
    parts, seen = [], set()
    for i, item in enumerate(data["parts"]):
        name = item["name"]
        if name in seen:
            raise FileFormatError(f"{source}: part name {name!r} appears twice")
        seen.add(name)
        if "bulges" in item:
            if not bulges:
                # Treating arc edges as straight would silently be wrong.
                raise FileFormatError(f"{source}: part {i} ({name!r}): 'bulges' (arc edges) are not supported "
                                      "by this command; 'shapediam diameter', 'plan', 'verify' and 'orient' read "
                                      "generalized parts")
            parts.append(_arc_part(item, i, name, source))
            continue
        try:
            parts.append(Part(name, Polygon(item["vertices"])))
        except GeometryError as exc:
            raise type(exc)(f"{source}: part {name!r}: {exc}") from None
    return parts


def _arc_part(item: dict, i: int, name: str, source: str) -> ArcPart:
    """The checked numbers of a part with ``bulges``; convexity is the geometry's to check."""
    import math

    where = f"{source}: part {i} ({name!r})"
    v, b = item["vertices"], item["bulges"]
    if len(b) != len(v):
        raise FileFormatError(f"{where}: 'bulges' must hold one number per edge: {len(v)} vertices "
                              f"but {len(b)} bulges")
    if len(v) < 2:
        raise GeometryError(f"{where}: a generalized part needs at least two vertices, got {len(v)}")
    for k, x in enumerate(b):
        if not math.isfinite(x):  # JSON's 1e400 reads as infinity
            raise FileFormatError(f"{where}: bulges[{k}] is beyond the float range")
    for k, (x, y) in enumerate(v):
        if not (math.isfinite(x) and math.isfinite(y)):
            raise GeometryError(f"{where}: vertices[{k}] has a coordinate beyond the float range")
    return ArcPart(name, tuple((float(x), float(y)) for x, y in v), tuple(float(x) for x in b))


def _is_number(x) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def read_parts(path, bulges: bool = False) -> list[Part]:
    """Read a parts file (``docs/formats.md``, "Parts file") into named polygons.

    With ``bulges=True`` parts with arc edges are accepted too, as :class:`ArcPart`.
    """
    from shapediam.checks import path as _path

    _path("path", path)
    return parse_parts(read_json(path, "parts file"), _describe(path, "parts file"), bulges=bulges)


def parts_to_json(parts) -> dict:
    """The parts-file structure for ``(name, polygon)`` pairs or Parts."""
    from shapediam.geometry.polygon import Polygon

    out = []
    for p in parts:
        if isinstance(p, ArcPart):
            out.append({"name": p.name, "vertices": [list(xy) for xy in p.vertices], "bulges": list(p.bulges)})
            continue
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
# mkstemp's temporary name is "." + stem + "." + 8 random characters + ".tmp".
_TMP_OVERHEAD = 1 + 1 + 8 + len(".tmp")


def _silence_stdout() -> None:
    """Point the real standard output at the null device so Python's exit flush cannot fail a second time."""
    if sys.stdout is None or sys.stdout is not sys.__stdout__:
        return  # a replaced stream (a test's capture, a notebook) is not ours to redirect
    try:
        null = os.open(os.devnull, os.O_WRONLY)
        try:
            os.dup2(null, sys.stdout.fileno())
        finally:
            os.close(null)
    except (OSError, ValueError, AttributeError):
        pass


def write_stdout(data) -> None:
    """Write ``data`` (str, or bytes) to standard output and flush it, one OutputError for every way that fails.

    A closed standard output (``>&-``), a reader that went away (EPIPE) or a
    full device (ENOSPC) each become :class:`~shapediam.errors.OutputError`;
    standard output is then silenced so the interpreter's exit adds nothing.
    """
    stream = sys.stdout
    if stream is None:
        raise OutputError("cannot write to standard output: it is closed")
    try:
        if isinstance(data, (bytes, bytearray)):
            raw = getattr(stream, "buffer", None)
            if raw is None:
                stream.write(bytes(data).decode("utf-8"))
            else:
                stream.flush()  # text written before stays in front of these bytes
                raw.write(data)
                raw.flush()
        else:
            stream.write(data)
        stream.flush()
    except (OSError, ValueError) as exc:  # ValueError: the stream object itself was closed
        _silence_stdout()
        raise OutputError(f"cannot write to standard output: {getattr(exc, 'strerror', None) or exc}") from None


def _name_max(folder) -> int:
    try:
        return int(os.pathconf(folder, "PC_NAME_MAX"))
    except (OSError, ValueError, AttributeError):
        return 255


def _check_name_length(p: Path, shown: str) -> int:
    """The folder's file-name limit; OutputError when ``p``'s own name is longer."""
    name_max = _name_max(p.parent)
    length = len(os.fsencode(p.name))
    if length > name_max:
        raise OutputError(f"cannot write {shown!r}: the file name is {length} bytes long, "
                          f"more than the {name_max} this file system allows")
    return name_max


def _temp_prefix(name: str, name_max: int) -> str:
    """``"." + name + "."``, with ``name`` cut (on a character boundary) so the temporary name fits."""
    keep = max(0, name_max - _TMP_OVERHEAD)
    stem = os.fsencode(name)[:keep].decode("utf-8", "ignore")
    return f".{stem}."


def _is_dir(folder: Path, shown: str) -> bool:
    """Whether ``folder`` is a folder; a path the OS refuses to look at (ENAMETOOLONG, ELOOP, EACCES) is an OutputError.

    ``Path.is_dir`` lets ENAMETOOLONG through as a bare OSError (a traceback in the command).
    """
    try:
        return stat.S_ISDIR(os.stat(folder).st_mode)
    except (FileNotFoundError, NotADirectoryError):
        return False
    except OSError as exc:
        raise OutputError(f"cannot write {shown!r}: {exc.strerror or exc}") from None


def _write_all(fd: int, data: bytes) -> None:
    view = memoryview(data)
    while view:
        view = view[os.write(fd, view):]


def write_bytes_atomic(path, data: bytes, make_parents: bool = False) -> None:
    """Write ``data`` to ``path`` without ever destroying what ``path`` is.

    - ``"-"``: standard output (:func:`write_stdout`).
    - A regular file, or a new name: a temporary file in the same folder, then
      a rename, so a failure or an interrupt leaves the old file (or no file)
      and no temporary. An existing file keeps its permission bits and, where
      the OS allows, its owner and group; a new one gets the mode ``open()``
      would give it.
    - A symbolic link is followed: its target is what gets replaced (or
      written through), the link stays a link. A link to one of this
      process's open descriptors (``/dev/stdout``, ``/dev/fd/N``,
      ``/proc/self/fd/N``) is written into that descriptor, never replaced
      or reopened (``-o /dev/stdout >> log`` appends to the log).
    - Anything else (a device such as ``/dev/null``, a FIFO) is opened and
      written through, never replaced.

    The folder must exist unless ``make_parents`` (the figure writers use
    it); a user's ``-o`` into a missing folder is an error, not a new folder.

    Raises
    ------
    OutputError
        The folder is missing, the path is a folder, the name is longer than
        the file system allows, or the OS refuses (ENOSPC, EPIPE, EACCES, ...).
    """
    if os.fspath(path) == STDIO:
        write_stdout(data)
        return
    shown = os.fspath(path)
    p = Path(path)
    if make_parents:
        try:
            p.parent.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise OutputError(f"cannot write {shown!r}: {exc.strerror or exc}") from None
    if _is_dir(p.parent, shown):
        _check_name_length(p, shown)
    try:
        is_link = stat.S_ISLNK(os.lstat(p).st_mode)
    except FileNotFoundError:
        is_link = False
    except OSError as exc:
        raise OutputError(f"cannot write {shown!r}: {exc.strerror or exc}") from None
    if is_link:
        fd_behind = _own_descriptor_behind(p)
        if fd_behind is not None:
            _write_to_descriptor(fd_behind, data, shown)
            return
    target = Path(os.path.realpath(p)) if is_link else p
    try:
        st = os.stat(target)
    except FileNotFoundError:
        st = None
    except OSError as exc:
        raise OutputError(f"cannot write {shown!r}: {exc.strerror or exc}") from None
    if st is not None and stat.S_ISDIR(st.st_mode):
        raise OutputError(f"cannot write {shown!r}: it is a folder")
    if st is not None and not stat.S_ISREG(st.st_mode):
        _write_through(target, data, shown)
        return
    folder = target.parent
    if not _is_dir(folder, shown):
        raise OutputError(f"cannot write {shown!r}: folder {str(folder)!r} does not exist")
    name_max = _check_name_length(target, shown)
    # SIGINT/SIGTERM are deferred from just before the temporary exists until the block that removes it
    # is entered; else a signal landing between mkstemp and ``try`` would leave the temporary behind.
    held = _hold_signals()
    try:
        fd, tmp = tempfile.mkstemp(prefix=_temp_prefix(target.name, name_max), suffix=".tmp", dir=folder)
    except OSError as exc:
        _release_signals(held)
        raise OutputError(f"cannot write {shown!r}: {exc.strerror or exc}") from None
    except BaseException:
        _release_signals(held)
        raise
    try:
        _release_signals(held)  # a signal held back is raised here, inside the cleanup's reach
        if st is not None:
            _copy_owner(fd, st)
        # mkstemp makes the file 0600: keep the replaced file's mode, or give a new one what open() would.
        os.fchmod(fd, stat.S_IMODE(st.st_mode) if st is not None else 0o666 & ~_UMASK)
        _write_all(fd, data)
        os.fsync(fd)
        closing, fd = fd, -1
        os.close(closing)
        os.replace(tmp, target)
    except BaseException as exc:  # KeyboardInterrupt (SIGINT, SIGTERM in the command) included
        if fd >= 0:
            os.close(fd)
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        if isinstance(exc, OSError):
            raise OutputError(f"cannot write {shown!r}: {exc.strerror or exc}") from None
        raise


_HELD_SIGNALS = tuple(getattr(signal, name) for name in ("SIGINT", "SIGTERM") if hasattr(signal, name))


def _hold_signals():
    """Defer SIGINT and SIGTERM while the temporary is being made; what :func:`_release_signals` needs, or None.

    Only signals with a Python handler (Ctrl-C's KeyboardInterrupt, the command's SIGTERM handler) are
    deferred: their handler is swapped for one that only records the signal. Blocking the signal at the
    OS level would not do: another thread (numpy's BLAS threads) takes a process-directed signal and the
    Python handler still runs in the main thread at once.
    """
    if threading.current_thread() is not threading.main_thread():
        return None
    pending: list[int] = []
    saved = {}
    try:
        for signum in _HELD_SIGNALS:
            handler = signal.getsignal(signum)
            if callable(handler):
                saved[signum] = handler
                signal.signal(signum, lambda n, frame: pending.append(n))
    except (OSError, ValueError):
        _release_signals((saved, pending))
        return None
    return saved, pending


def _release_signals(held) -> None:
    """Put the handlers back; a signal that came meanwhile is raised again now, so its handler runs here."""
    if held is None:
        return
    saved, pending = held
    for signum, handler in saved.items():
        signal.signal(signum, handler)
    for signum in dict.fromkeys(pending):
        signal.raise_signal(signum)


def _copy_owner(fd: int, st: os.stat_result) -> None:
    """Give the temporary file the replaced file's owner and group, as far as we are allowed."""
    for uid, gid in ((st.st_uid, st.st_gid), (-1, st.st_gid)):
        try:
            os.fchown(fd, uid, gid)
            return
        except OSError:
            continue


_FD_FOLDER = re.compile(r"/proc/(\d+)(?:/task/\d+)?/fd")


def _own_descriptor_behind(p: Path) -> int | None:
    """The descriptor N when the symbolic links of ``p`` lead to this process's ``/proc/PID/fd/N``, else None.

    ``/dev/stdout``, ``/dev/stderr`` and ``/dev/fd/N`` are such links. Their final link names the file
    the descriptor has open (``>> log.txt``: log.txt): replacing that file, or reopening it (offset 0,
    no append), would destroy it, so the output is written into the open descriptor, as a shell does.
    """
    current = os.fspath(p)
    for _ in range(40):  # the kernel's own limit on link chains
        try:
            if not stat.S_ISLNK(os.lstat(current).st_mode):
                return None
            folder = os.path.realpath(os.path.dirname(current) or ".")
            link = os.readlink(current)
        except OSError:
            return None
        m = _FD_FOLDER.fullmatch(folder)
        name = os.path.basename(current)
        if m and int(m.group(1)) == os.getpid() and name.isdigit():
            return int(name)
        current = os.path.join(os.path.dirname(current), link)
    return None


def _write_to_descriptor(fd: int, data: bytes, shown: str) -> None:
    """Write into an already open descriptor of this process (after what Python buffered for it)."""
    for stream in (sys.stdout, sys.stderr):
        try:
            if stream is not None and stream.fileno() == fd:
                stream.flush()
        except (OSError, ValueError, AttributeError):
            pass
    try:
        _write_all(fd, data)
    except OSError as exc:
        if fd == 1:
            _silence_stdout()
        raise OutputError(f"cannot write {shown!r}: {exc.strerror or exc}") from None


def _write_through(target, data: bytes, shown: str) -> None:
    """Open a device or FIFO for writing and write into it; nothing is created or replaced."""
    try:
        fd = os.open(target, os.O_WRONLY | getattr(os, "O_CLOEXEC", 0))
    except OSError as exc:
        raise OutputError(f"cannot write {shown!r}: {exc.strerror or exc}") from None
    try:
        _write_all(fd, data)
    except OSError as exc:
        raise OutputError(f"cannot write {shown!r}: {exc.strerror or exc}") from None
    finally:
        os.close(fd)


def write_json_atomic(path, obj, indent: int | None = 2, make_parents: bool = False) -> None:
    """Serialise first, then write atomically: an error leaves no file behind."""
    text = dumps(obj, indent=indent) + "\n"
    write_bytes_atomic(path, text.encode("utf-8"), make_parents=make_parents)


def stderr_line(line: str) -> None:
    """Write one line to standard error, or nothing when there is none to write to.

    Never ``print(file=sys.stderr)`` bare: with stderr closed (``2>&-``)
    ``sys.stderr`` is None and print() would put the line into the JSON on
    standard output; a full stderr (``2>/dev/full``) must change neither the
    output nor the exit status. Used by the warnings, the progress lines and
    the batch summary alike.
    """
    stream = sys.stderr
    if stream is None:
        return
    try:
        stream.write(line + "\n")
        stream.flush()
    except (OSError, ValueError):  # full, or closed under us
        pass
