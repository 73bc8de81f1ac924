"""shapediam.io: writers that never destroy what a path is, readers that never read without bound.

Everything happens in ``tmp_path``: FIFOs stand in for devices, the full disk
is a monkeypatched write, endless input is a generator-backed stream or a FIFO
fed by a thread. No real device is opened.
"""

import errno
import io
import json
import os
import stat
import threading

import pytest

import shapediam.io as sio
from shapediam.errors import FileFormatError, InvalidInputError, OutputError
from shapediam.io import (DEFAULT_MAX_INPUT_SIZE, MAX_INPUT_SIZE_ENV, input_size_limit, max_input_size, parse_size,
                          read_input_bytes, read_json, write_bytes_atomic, write_json_atomic)


def leftovers(folder):
    return sorted(p.name for p in folder.iterdir() if p.name.endswith(".tmp"))


class FifoReader(threading.Thread):
    """Reads a FIFO to its end in the background (daemon: a test that fails must not hang)."""

    def __init__(self, path):
        super().__init__(daemon=True)
        self.path, self.data = path, None

    def run(self):
        with open(self.path, "rb") as fh:
            self.data = fh.read()


# ---------------------------------------------------------------- output targets


def test_fifo_is_written_through_not_replaced(tmp_path):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    reader = FifoReader(fifo)
    reader.start()
    write_json_atomic(fifo, {"a": 1})
    reader.join(timeout=30)
    assert not reader.is_alive(), "the reader never saw a writer: the FIFO was replaced"
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)
    assert json.loads(reader.data) == {"a": 1}
    assert leftovers(tmp_path) == []


def test_symlink_is_followed_and_its_target_replaced(tmp_path):
    target = tmp_path / "real.json"
    target.write_text("old")
    link = tmp_path / "link.json"
    link.symlink_to(target.name)
    write_json_atomic(link, {"a": 2})
    assert link.is_symlink() and os.readlink(link) == target.name
    assert json.loads(target.read_text()) == {"a": 2}
    assert leftovers(tmp_path) == []


def test_symlink_to_a_fifo_writes_through(tmp_path):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    link = tmp_path / "out.json"
    link.symlink_to(fifo)
    reader = FifoReader(fifo)
    reader.start()
    write_bytes_atomic(link, b"through\n")
    reader.join(timeout=30)
    assert reader.data == b"through\n"
    assert link.is_symlink() and stat.S_ISFIFO(os.lstat(fifo).st_mode)


def test_dangling_symlink_creates_its_target(tmp_path):
    link = tmp_path / "link.json"
    link.symlink_to("new.json")
    write_json_atomic(link, [1])
    assert link.is_symlink() and json.loads((tmp_path / "new.json").read_text()) == [1]


def test_replacing_a_file_keeps_its_mode(tmp_path):
    target = tmp_path / "out.json"
    target.write_text("old")
    target.chmod(0o640)
    write_json_atomic(target, {"a": 1})
    assert stat.S_IMODE(target.stat().st_mode) == 0o640
    target.chmod(0o604)
    write_json_atomic(target, {"a": 2})
    assert stat.S_IMODE(target.stat().st_mode) == 0o604


@pytest.mark.skipif(not hasattr(os, "geteuid") or os.geteuid() != 0, reason="only root can give a file away")
def test_replacing_a_file_keeps_its_owner_where_allowed(tmp_path):
    target = tmp_path / "out.json"
    target.write_text("old")
    os.chown(target, 12345, 23456)
    write_json_atomic(target, {"a": 1})
    st = target.stat()
    assert (st.st_uid, st.st_gid) == (12345, 23456)


def test_temporary_names_fit_the_name_limit(tmp_path):
    limit = os.pathconf(tmp_path, "PC_NAME_MAX")
    longest = tmp_path / ("a" * (limit - 5) + ".json")
    write_json_atomic(longest, {"a": 1})
    assert json.loads(longest.read_text()) == {"a": 1}
    # multi-byte names are cut on a character boundary
    wide = tmp_path / ("é" * ((limit - 5) // 2) + ".json")
    write_json_atomic(wide, {"b": 2})
    assert json.loads(wide.read_text()) == {"b": 2}
    assert leftovers(tmp_path) == []


def test_a_name_longer_than_the_limit_is_one_clear_error(tmp_path):
    limit = os.pathconf(tmp_path, "PC_NAME_MAX")
    with pytest.raises(OutputError, match=rf"{limit + 1} bytes long, more than the {limit}"):
        write_json_atomic(tmp_path / ("b" * (limit + 1)), {"a": 1})
    assert list(tmp_path.iterdir()) == []


def test_a_path_longer_than_the_limit_is_an_output_error_not_a_traceback(tmp_path):
    # every component fits the name limit, the whole path does not (ENAMETOOLONG from stat, not from the name check)
    path_max = os.pathconf(tmp_path, "PC_PATH_MAX")
    deep = tmp_path.joinpath(*["d"] * (path_max // 2 + 1), "x.json")
    with pytest.raises(OutputError, match="File name too long"):
        write_json_atomic(deep, {"a": 1})
    with pytest.raises(OutputError, match="File name too long"):
        write_json_atomic(deep, {"a": 1}, make_parents=True)
    assert list(tmp_path.iterdir()) == []


def test_full_device_is_an_output_error_and_keeps_the_old_file(tmp_path, monkeypatch):
    target = tmp_path / "out.json"
    target.write_text("old")

    def full(fd, data):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(sio, "_write_all", full)
    with pytest.raises(OutputError, match="No space left on device"):
        write_json_atomic(target, {"a": 1})
    assert target.read_text() == "old"
    assert leftovers(tmp_path) == []


def test_interrupt_mid_write_removes_the_temporary(tmp_path, monkeypatch):
    target = tmp_path / "out.json"
    target.write_text("old")

    def interrupted(fd, data):
        os.write(fd, data[: len(data) // 2])
        raise KeyboardInterrupt

    monkeypatch.setattr(sio, "_write_all", interrupted)
    with pytest.raises(KeyboardInterrupt):
        write_json_atomic(target, {"a": list(range(1000))})
    assert target.read_text() == "old"
    assert leftovers(tmp_path) == []


@pytest.mark.skipif(not os.path.isdir("/proc/self/fd"), reason="needs /proc/self/fd")
@pytest.mark.parametrize("via", ["proc", "symlink-to-proc"])
def test_a_link_to_an_open_descriptor_writes_into_it_never_replacing_its_file(tmp_path, via):
    # -o /dev/stdout with stdout appended to a log (>> log.txt): the log must grow, not be replaced or truncated
    log = tmp_path / "log.txt"
    log.write_text("precious first line\n")
    inode = log.stat().st_ino
    fd = os.open(log, os.O_WRONLY | os.O_APPEND)
    try:
        path = tmp_path / "out" if via == "symlink-to-proc" else f"/proc/self/fd/{fd}"
        if via == "symlink-to-proc":
            path.symlink_to(f"/proc/self/fd/{fd}")
        write_json_atomic(path, {"a": 1}, indent=None)
        write_json_atomic(path, {"b": 2}, indent=None)
    finally:
        os.close(fd)
    assert log.read_text() == 'precious first line\n{"a": 1}\n{"b": 2}\n'
    assert log.stat().st_ino == inode and leftovers(tmp_path) == []


@pytest.mark.skipif(not os.path.isdir("/proc/self/fd"), reason="needs /proc/self/fd")
def test_a_link_to_a_read_only_descriptor_is_an_output_error(tmp_path):
    src = tmp_path / "in.json"
    src.write_text("input")
    fd = os.open(src, os.O_RDONLY)
    try:
        with pytest.raises(OutputError, match="Bad file descriptor"):
            write_json_atomic(f"/proc/self/fd/{fd}", {"a": 1})
    finally:
        os.close(fd)
    assert src.read_text() == "input" and leftovers(tmp_path) == []


class _Term(KeyboardInterrupt):
    pass


def _raise_term(signum, frame):
    raise _Term()


def test_a_signal_right_after_the_temporary_is_made_leaves_no_temporary(tmp_path, monkeypatch):
    # the signal lands between mkstemp creating the temporary and the block that would remove it
    import signal
    import tempfile

    target = tmp_path / "out.json"
    target.write_text("old")
    real_mkstemp = tempfile.mkstemp

    def mkstemp_then_signal(*args, **kwargs):
        made = real_mkstemp(*args, **kwargs)
        os.kill(os.getpid(), signal.SIGTERM)
        return made

    monkeypatch.setattr(tempfile, "mkstemp", mkstemp_then_signal)
    previous = signal.signal(signal.SIGTERM, _raise_term)
    try:
        with pytest.raises(_Term):
            write_json_atomic(target, {"a": 1})
        assert signal.getsignal(signal.SIGTERM) is _raise_term  # the handler was put back before the signal ran
    finally:
        signal.signal(signal.SIGTERM, previous)
    assert target.read_text() == "old"
    assert leftovers(tmp_path) == []


def test_dash_is_standard_output(tmp_path, capsys):
    write_json_atomic("-", {"a": 1})
    assert json.loads(capsys.readouterr().out) == {"a": 1}
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("error", [errno.EPIPE, errno.ENOSPC, errno.EBADF])
def test_stdout_failures_are_output_errors(monkeypatch, error):
    class Broken(io.StringIO):
        def flush(self):
            raise OSError(error, os.strerror(error))

    monkeypatch.setattr(sio, "_silence_stdout", lambda: None)
    monkeypatch.setattr("sys.stdout", Broken())
    with pytest.raises(OutputError, match=os.strerror(error)):
        sio.write_stdout("x\n")
    monkeypatch.setattr("sys.stdout", None)
    with pytest.raises(OutputError, match="closed"):
        sio.write_stdout("x\n")


# ---------------------------------------------------------------- bounded input


class EndlessBytes(io.RawIOBase):
    """A stream that never ends, counting what was asked of it."""

    def __init__(self):
        self.served = 0

    def readable(self):
        return True

    def read(self, n=-1):
        if n is None or n < 0:
            raise AssertionError("an unbounded read() of an endless stream")
        self.served += n
        return b" " * n


class FakeStdin:
    def __init__(self, buffer):
        self.buffer = buffer


def test_endless_standard_input_is_refused_after_limit_plus_one_bytes(monkeypatch):
    endless = EndlessBytes()
    monkeypatch.setattr("sys.stdin", FakeStdin(endless))
    with pytest.raises(FileFormatError, match="larger than the input size limit of 1 KiB"):
        read_json("-", "parts file", max_size=1024)
    assert endless.served == 1025


def test_endless_fifo_is_refused(tmp_path):
    fifo = tmp_path / "endless"
    os.mkfifo(fifo)
    fed = []

    def feed():
        chunk = b"[" * 65536
        try:
            with open(fifo, "wb") as fh:
                for _ in range(800):  # 50 MiB at most, so a reader that reads everything still ends
                    fh.write(chunk)
                    fed.append(len(chunk))
        except BrokenPipeError:
            pass

    writer = threading.Thread(target=feed, daemon=True)
    writer.start()
    with pytest.raises(FileFormatError, match="larger than the input size limit of 100 KiB"):
        read_json(fifo, "parts file", max_size="100K")
    writer.join(timeout=30)
    assert not writer.is_alive()
    assert sum(fed) < 50 * 2**20  # the writer was stopped by the reader going away, not by running out


def test_regular_file_over_the_limit_is_refused_without_reading(tmp_path, monkeypatch):
    f = tmp_path / "big.json"
    f.write_bytes(b"[" + b"0," * 600 + b"0]")

    def no_read(stream, limit):
        raise AssertionError("read a file whose size already exceeds the limit")

    monkeypatch.setattr(sio, "_read_bounded", no_read)
    with pytest.raises(FileFormatError, match="larger than the input size limit of 1000 bytes"):
        read_json(f, max_size=1000)


def test_limit_is_inclusive(tmp_path):
    f = tmp_path / "x.json"
    f.write_bytes(b"[1, 2, 3]")
    assert read_json(f, max_size=9) == [1, 2, 3]
    with pytest.raises(FileFormatError, match="larger"):
        read_json(f, max_size=8)


def test_non_utf8_is_one_clear_error(tmp_path):
    f = tmp_path / "latin1.json"
    f.write_bytes('{"name": "caf\u00e9"}'.encode("latin-1"))
    with pytest.raises(FileFormatError, match=r"not UTF-8 text \(byte 0xe9 at offset 13\)"):
        read_json(f, "parts file")


def test_standard_input_as_text_stream(monkeypatch):
    monkeypatch.setattr("sys.stdin", io.StringIO('{"a": [1]}'))
    assert read_json("-") == {"a": [1]}
    monkeypatch.setattr("sys.stdin", None)
    with pytest.raises(FileFormatError, match="standard input: it is closed"):
        read_input_bytes("-", "plan file")


@pytest.mark.parametrize("text, value", [("65536", 65536), ("10M", 10 * 2**20), ("10m", 10 * 2**20),
                                         ("1.5G", 3 * 2**29), ("2KiB", 2048), ("10MB", 10**7), ("7B", 7),
                                         (" 3 K ", 3072), ("1T", 2**40)])
def test_parse_size(text, value):
    assert parse_size(text) == value


@pytest.mark.parametrize("text", ["", "M", "-1", "0", "0.1", "10X", "1e6", "ten", "nan"])
def test_parse_size_refuses(text):
    with pytest.raises(InvalidInputError):
        parse_size(text)


def test_limit_precedence_default_env_override(monkeypatch, tmp_path):
    monkeypatch.delenv(MAX_INPUT_SIZE_ENV, raising=False)
    assert max_input_size() == DEFAULT_MAX_INPUT_SIZE == 64 * 2**20
    monkeypatch.setenv(MAX_INPUT_SIZE_ENV, "5")
    f = tmp_path / "x.json"
    f.write_bytes(b"[1, 2]")
    with pytest.raises(FileFormatError, match="limit of 5 bytes"):
        read_json(f)
    with input_size_limit("1K"):
        assert max_input_size() == 1024 and read_json(f) == [1, 2]
    assert max_input_size() == 5
    monkeypatch.setenv(MAX_INPUT_SIZE_ENV, "lots")
    with pytest.raises(InvalidInputError, match=MAX_INPUT_SIZE_ENV):
        read_json(f)
