"""The command's output and input guarantees: -o never destroys, '-' is stdio, inputs are bounded, signals.

Everything runs in ``tmp_path``; FIFOs stand in for devices and a closed or
broken standard output is made in a subprocess. No real device is touched.
"""

import errno
import io
import json
import os
import signal
import stat
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from shapediam import Polygon, diameter_function
from shapediam.io import MAX_INPUT_SIZE_ENV, parts_to_json
from tests import shapes
from tests.cliutil import run

SEGMENTS = {"vectors": [[3, 0], [1, 0], [2, 0], [2, 0], [0, 1], [0, 1]]}


def one_line(err: str) -> str:
    assert err.endswith("\n") and err.count("\n") == 1, f"expected one line on stderr, got {err!r}"
    assert "Traceback" not in err
    return err


@pytest.fixture(scope="module")
def sources(tmp_path_factory):
    """The bytes of a parts file, a function file, a segments file and a plan (made once, by the command)."""
    folder = tmp_path_factory.mktemp("sources")
    parts = json.dumps(parts_to_json([("tri", Polygon(shapes.EQUILATERAL)), ("house", Polygon(shapes.HOUSE))]))
    (folder / "parts.json").write_text(parts)
    from shapediam.cli import main

    assert main(["plan", str(folder / "parts.json"), "--eps", "1e-3", "-o", str(folder / "plan.json")]) == 0
    return {"parts": parts.encode(), "plan": (folder / "plan.json").read_bytes(),
            "func": json.dumps({"pieces": diameter_function(Polygon(shapes.HOUSE)).to_dict()["pieces"]}).encode(),
            "segs": json.dumps(SEGMENTS).encode()}


@pytest.fixture
def files(tmp_path, sources):
    """Those inputs as files in this test's folder, each a real input of its command."""
    out = {}
    for key, data in sources.items():
        out[key] = tmp_path / f"{key}.json"
        out[key].write_bytes(data)
    return out


def commands(f):
    """Each subcommand with file inputs, as (argument list, the input files it names)."""
    return {
        "diameter": (["diameter", f["parts"]], [f["parts"]]),
        "validate": (["validate", f["func"]], [f["func"]]),
        "family": (["family", f["parts"], "--count", "2"], [f["parts"]]),
        "minimal": (["minimal", f["parts"]], [f["parts"]]),
        "minimal-segments": (["minimal", "--segments", f["segs"]], [f["segs"]]),
        "plan": (["plan", f["parts"], "--eps", "1e-3"], [f["parts"]]),
        "verify": (["verify", f["parts"], f["plan"], "--no-tolerances"], [f["parts"], f["plan"]]),
        "probe": (["probe", f["parts"], "--sigma", "0.02", "--eps", "0.001", "--count", "3"], [f["parts"]]),
        "orient": (["orient", f["parts"]], [f["parts"]]),
    }


COMMANDS = ["diameter", "validate", "family", "minimal", "minimal-segments", "plan", "verify", "probe", "orient"]


def test_orient_prints_one_record_per_part_in_its_schema_and_its_exit_codes(files, tmp_path, capsys):
    from jsonschema import Draft202012Validator

    from shapediam.schemas import load_schema

    out = tmp_path / "o.json"
    code, stdout, err = run(["orient", str(files["parts"]), "-o", str(out)], capsys)
    assert code == 0 and stdout == "" and err == ""
    data = json.loads(out.read_text())
    Draft202012Validator(load_schema("orient")).validate(data)
    assert [r["name"] for r in data] == ["tri", "house"] and all(r["correct"] for r in data)
    assert data[0]["symmetry"] == 3 and data[0]["squeezes"] == 1  # the equilateral triangle: one squeeze
    # Bad input: exit 2, one line, nothing written.
    bad = tmp_path / "bad.json"
    bad.write_text('{"parts": [{"name": "a"}]}')
    code, stdout, err = run(["orient", str(bad), "-o", str(tmp_path / "x.json")], capsys)
    assert code == 2 and stdout == "" and "shapediam orient" in one_line(err)
    assert not (tmp_path / "x.json").exists()


# ---------------------------------------------------------------- -o never destroys an input


@pytest.mark.parametrize("how", ["same-path", "symlink", "hard-link"])
@pytest.mark.parametrize("cmd", COMMANDS)
def test_output_onto_an_input_is_refused_before_any_work(files, tmp_path, capsys, cmd, how):
    argv, inputs = commands(files)[cmd]
    for victim in inputs:
        before = victim.read_bytes()
        if how == "same-path":
            out = victim
        else:
            out = tmp_path / f"alias-{how}-{victim.name}"
            out.unlink(missing_ok=True)
            out.symlink_to(victim) if how == "symlink" else os.link(victim, out)
        code, stdout, err = run([*map(str, argv), "-o", str(out)], capsys)
        assert code == 2 and stdout == ""
        assert "would destroy the input" in one_line(err)
        assert victim.read_bytes() == before
        assert [p.name for p in tmp_path.iterdir() if p.name.endswith(".tmp")] == []


def test_output_beside_an_input_is_fine(files, tmp_path, capsys):
    out = tmp_path / "d.json"
    code, _, err = run(["diameter", str(files["parts"]), "-o", str(out)], capsys)
    assert code == 0 and err == ""
    assert [r["name"] for r in json.loads(out.read_text())] == ["tri", "house"]


def test_output_onto_a_fifo_is_written_through(files, tmp_path, capsys):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    got = {}

    def reader():
        with open(fifo, "rb") as fh:
            got["data"] = fh.read()

    t = threading.Thread(target=reader, daemon=True)
    t.start()
    code, _, err = run(["diameter", str(files["parts"]), "-o", str(fifo)], capsys)
    t.join(timeout=30)
    assert code == 0 and err == ""
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)
    assert [r["name"] for r in json.loads(got["data"])] == ["tri", "house"]


def test_output_through_a_symlink_replaces_the_target_and_keeps_mode(files, tmp_path, capsys):
    target = tmp_path / "real.json"
    target.write_text("old")
    target.chmod(0o640)
    link = tmp_path / "link.json"
    link.symlink_to(target)
    code, _, err = run(["diameter", str(files["parts"]), "-o", str(link)], capsys)
    assert code == 0 and err == ""
    assert link.is_symlink() and stat.S_IMODE(target.stat().st_mode) == 0o640
    assert len(json.loads(target.read_text())) == 2


def test_too_long_output_name_is_one_line(files, tmp_path, capsys):
    limit = os.pathconf(tmp_path, "PC_NAME_MAX")
    code, _, err = run(["diameter", str(files["parts"]), "-o", str(tmp_path / ("x" * (limit + 1)))], capsys)
    assert code == 2 and "bytes long, more than the" in one_line(err)


# ---------------------------------------------------------------- '-' is standard input / output


def feed_stdin(monkeypatch, path):
    monkeypatch.setattr("sys.stdin", io.TextIOWrapper(io.BytesIO(path.read_bytes()), encoding="utf-8"))


@pytest.mark.parametrize("cmd, position", [("diameter", 1), ("validate", 1), ("minimal-segments", 2),
                                           ("verify", 1), ("verify", 2), ("probe", 1), ("orient", 1)])
def test_dash_reads_standard_input(files, capsys, monkeypatch, cmd, position):
    argv = list(map(str, commands(files)[cmd][0]))
    code, expected, err = run(argv, capsys)
    assert code == 0, err
    feed_stdin(monkeypatch, Path(argv[position]))
    argv[position] = "-"
    code, out, err = run(argv, capsys)
    assert code == 0 and err == ""
    assert json.loads(out) == json.loads(expected)


def test_two_dash_inputs_are_refused(files, capsys, monkeypatch):
    feed_stdin(monkeypatch, files["parts"])
    code, out, err = run(["verify", "-", "-"], capsys)
    assert code == 2 and out == ""
    assert "only one input can come from standard input" in one_line(err)


def test_dash_output_is_standard_output(files, tmp_path, capsys):
    code, out, err = run(["diameter", str(files["parts"]), "-o", "-"], capsys)
    assert code == 0 and err == ""
    assert len(json.loads(out)) == 2
    assert not (tmp_path / "-").exists()


# ---------------------------------------------------------------- bounded input


@pytest.mark.parametrize("cmd", COMMANDS)
def test_every_subcommand_takes_max_input_size(files, capsys, cmd):
    argv = list(map(str, commands(files)[cmd][0]))
    code, _, err = run([*argv, "--max-input-size", "16"], capsys)
    assert code == 2 and "larger than the input size limit of 16 bytes" in one_line(err)
    code, _, err = run(["--max-input-size", "16", *argv], capsys)
    assert code == 2 and "limit of 16 bytes" in one_line(err)


def test_max_input_size_precedence(files, capsys, monkeypatch):
    parts = str(files["parts"])
    assert run(["--max-input-size", "16", "diameter", parts, "--max-input-size", "1M"], capsys)[0] == 0
    monkeypatch.setenv(MAX_INPUT_SIZE_ENV, "16")
    code, _, err = run(["diameter", parts], capsys)
    assert code == 2 and "limit of 16 bytes" in one_line(err)
    assert run(["--max-input-size", "10K", "diameter", parts], capsys)[0] == 0
    monkeypatch.setenv(MAX_INPUT_SIZE_ENV, "many")
    code, _, err = run(["diameter", parts], capsys)
    assert code == 2 and MAX_INPUT_SIZE_ENV in one_line(err)


@pytest.mark.parametrize("bad", ["0", "-5", "ten", "5X"])
def test_bad_max_input_size_is_one_line(files, capsys, bad):
    code, _, err = run(["diameter", str(files["parts"]), f"--max-input-size={bad}"], capsys)
    assert code == 2 and "argument --max-input-size:" in one_line(err)


def test_endless_fifo_input_is_refused(tmp_path, capsys):
    fifo = tmp_path / "endless"
    os.mkfifo(fifo)

    def feed():
        try:
            with open(fifo, "wb") as fh:
                for _ in range(400):  # bounded, so that a reader reading everything still ends
                    fh.write(b" " * 65536)
        except BrokenPipeError:
            pass

    t = threading.Thread(target=feed, daemon=True)
    t.start()
    code, _, err = run(["diameter", str(fifo), "--max-input-size", "1M"], capsys)
    t.join(timeout=30)
    assert code == 2 and "larger than the input size limit of 1 MiB" in one_line(err)


def test_non_utf8_input_is_one_line(tmp_path, capsys):
    f = tmp_path / "p.json"
    f.write_bytes(b'{"parts": [{"name": "\xff", "vertices": [[0, 0], [1, 0], [0, 1]]}]}')
    code, _, err = run(["diameter", str(f)], capsys)
    assert code == 2 and "is not UTF-8 text" in one_line(err)


# ---------------------------------------------------------------- standard output that fails


def test_full_stdout_is_exit_2_and_one_line(files, capsys, monkeypatch):
    class Full(io.StringIO):
        def flush(self):
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr("sys.stdout", Full())
    code, _, err = run(["diameter", str(files["parts"])], capsys)
    assert code == 2 and "No space left on device" in one_line(err)


def shapediam(*args, **kw):
    return subprocess.run([sys.executable, "-m", "shapediam", *map(str, args)], stderr=subprocess.PIPE,
                          text=True, timeout=120, **kw)


def test_closed_stdout_is_exit_2_and_one_line(files):
    cmd = ["sh", "-c", 'exec "$@" >&-', "sh", sys.executable, "-m", "shapediam", "diameter", str(files["parts"])]
    r = subprocess.run(cmd, stderr=subprocess.PIPE, text=True, timeout=120)
    assert r.returncode == 2
    assert "standard output: it is closed" in one_line(r.stderr)


def test_closed_stderr_keeps_standard_output_pure_json(tmp_path):
    # a batch with a failed part says so on stderr; with stderr closed (2>&-) that line must not land in stdout
    parts = tmp_path / "pg.json"
    parts.write_text(json.dumps(parts_to_json([("tri", Polygon(shapes.EQUILATERAL)),
                                               ("pg", Polygon([[0, 0], [2, 0], [3, 1], [1, 1]]))])))
    cmd = ["sh", "-c", 'exec "$@" 2>&-', "sh", sys.executable, "-m", "shapediam", "family", str(parts),
           "--count", "1", "--quiet"]
    r = subprocess.run(cmd, stdout=subprocess.PIPE, text=True, timeout=120)
    assert r.returncode == 1
    doc = json.loads(r.stdout)  # nothing but the JSON
    assert [s["name"] for s in doc["sources"]] == ["tri", "pg"] and "error" in doc["sources"][1]


def test_full_stderr_keeps_exit_1_of_a_batch(tmp_path, capsys, monkeypatch):
    class Full(io.StringIO):
        def write(self, text):
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    parts = tmp_path / "pg.json"
    parts.write_text(json.dumps(parts_to_json([("tri", Polygon(shapes.EQUILATERAL)),
                                               ("pg", Polygon([[0, 0], [2, 0], [3, 1], [1, 1]]))])))
    monkeypatch.setattr("sys.stderr", Full())
    from shapediam.cli import main

    assert main(["family", str(parts), "--count", "1", "--quiet"]) == 1
    assert [s["name"] for s in json.loads(capsys.readouterr().out)["sources"]] == ["tri", "pg"]


def test_broken_pipe_is_exit_2_and_one_line(files):
    read_end, write_end = os.pipe()
    os.close(read_end)
    try:
        r = shapediam("diameter", files["parts"], stdout=write_end)
    finally:
        os.close(write_end)
    assert r.returncode == 2
    assert "Broken pipe" in one_line(r.stderr)


# ---------------------------------------------------------------- SIGTERM and SIGINT


def catches_sigterm(pid: int) -> bool:
    """True once the process has a handler for SIGTERM (shapediam's main() is running)."""
    with open(f"/proc/{pid}/status") as fh:
        for line in fh:
            if line.startswith("SigCgt:"):
                return bool(int(line.split()[1], 16) & (1 << (signal.SIGTERM - 1)))
    return False


def wait_for(predicate, what, timeout=90.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if predicate():
            return
        time.sleep(0.05)
    pytest.fail(f"timed out waiting for {what}")


# The disk is made slow (fsync sleeps) so that the signal arrives while the temporary file exists.
SLOW_DISK = """
import os, sys, time
os.fsync = lambda fd: time.sleep(120)
from shapediam.cli import main
sys.exit(main(sys.argv[1:]))
"""


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_signal_during_write_removes_the_temporary(files, tmp_path, sig):
    out = tmp_path / "out.json"
    out.write_text("old")
    # A runner started in the background without job control (nohup, `make test &` in a script) ignores SIGINT,
    # and the command rightly keeps an inherited SIG_IGN; give the child the default so the signal reaches it.
    proc = subprocess.Popen([sys.executable, "-c", SLOW_DISK, "diameter", str(files["parts"]), "-o", str(out)],
                            stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True,
                            preexec_fn=lambda: signal.signal(sig, signal.SIG_DFL))
    try:
        wait_for(lambda: any(p.name.endswith(".tmp") for p in tmp_path.iterdir()), "the temporary file")
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 130
    assert "interrupted" in one_line(err)
    assert out.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir() if p.name.endswith(".tmp")] == []


@pytest.mark.skipif(not os.path.exists("/proc/self/status"), reason="needs /proc to see the handler installed")
def test_sigterm_during_a_long_run_is_exit_130(tmp_path):
    import math
    import random

    rng = random.Random(1)
    angles = sorted(rng.uniform(0, 2 * math.pi) for _ in range(40))
    parts = tmp_path / "g40.json"  # --all on 40 edges searches for far longer than this test waits
    parts.write_text(json.dumps({"parts": [{"name": "p", "vertices": [[math.cos(a), 0.7 * math.sin(a)]
                                                                       for a in angles]}]}))
    out = tmp_path / "m.json"
    proc = subprocess.Popen([sys.executable, "-m", "shapediam", "minimal", str(parts), "--all",
                             "-o", str(out)], stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True)
    try:
        wait_for(lambda: proc.poll() is not None or catches_sigterm(proc.pid), "the SIGTERM handler")
        time.sleep(1.0)
        assert proc.poll() is None, "the search ended before the signal; pick a longer command"
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 130
    assert "interrupted (SIGTERM)" in one_line(err)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["g40.json"]


# ---------------------------------------------------------------- review of issue 9: -o and '-', options


@pytest.mark.parametrize("cmd", COMMANDS)
def test_output_onto_the_file_behind_standard_input_is_refused(files, cmd):
    # `shapediam family - --count 3 -o parts.json < parts.json` destroyed parts.json
    argv, inputs = commands(files)[cmd]
    victim = inputs[0]
    before = victim.read_bytes()
    argv = ["-" if a == victim else a for a in argv]
    with open(victim, "rb") as stdin:
        r = shapediam(*argv, "-o", victim, stdin=stdin, stdout=subprocess.PIPE)
    assert r.returncode == 2 and r.stdout == ""
    assert "would destroy the input" in one_line(r.stderr) and "standard input" in r.stderr
    assert victim.read_bytes() == before


def test_output_with_piped_standard_input_is_fine(files, tmp_path):
    out = tmp_path / "d.json"
    r = shapediam("diameter", "-", "-o", out, input=files["parts"].read_text(), stdout=subprocess.PIPE)
    assert r.returncode == 0 and r.stderr == ""
    assert [rec["name"] for rec in json.loads(out.read_text())] == ["tri", "house"]


@pytest.mark.parametrize("cmd", COMMANDS)
def test_empty_output_name_is_exit_2(files, tmp_path, capsys, monkeypatch, cmd):
    # `-o "$OUT"` with OUT unset printed to standard output with exit 0
    monkeypatch.chdir(tmp_path)
    argv, _ = commands(files)[cmd]
    code, out, err = run([*map(str, argv), "-o", ""], capsys)
    assert code == 2 and out == ""
    assert "empty file name" in one_line(err) and err.startswith(f"shapediam {argv[0]}: error: ")


@pytest.mark.parametrize("cmd", COMMANDS)
def test_unknown_option_names_the_subcommand(files, capsys, cmd):
    argv, _ = commands(files)[cmd]
    code, out, err = run([*map(str, argv), "--no-such-option"], capsys)
    assert code == 2 and out == ""
    assert one_line(err) == f"shapediam {argv[0]}: unrecognized arguments: --no-such-option\n"


@pytest.mark.parametrize("cmd", COMMANDS)
@pytest.mark.parametrize("flag", ["-q", "--quiet"])
def test_every_file_command_takes_quiet(files, capsys, cmd, flag):
    argv = list(map(str, commands(files)[cmd][0]))
    code, expected, err = run(argv, capsys)
    assert code == 0, err
    code, out, err = run([*argv, flag], capsys)
    assert code == 0 and err == ""
    assert json.loads(out) == json.loads(expected)


def test_leaf_rule_sigma_equivalent_and_its_deprecated_name_spec(files, capsys):
    base = ["plan", str(files["parts"]), "--eps", "1e-3", "--planner", "optimal", "--leaf-rule"]
    plans = {}
    for rule in ("sigma-equivalent", "spec"):
        code, out, err = run([*base, rule], capsys)
        assert code == 0, err
        plans[rule] = json.loads(out)
    assert plans["spec"] == plans["sigma-equivalent"] and plans["spec"]["leaf_rule"] == "sigma-equivalent"
    code, out, err = run([*base, "separable"], capsys)
    assert code == 0 and json.loads(out)["leaf_rule"] == "separable"
    code, out, err = run([*base, "bogus"], capsys)
    assert code == 2 and out == "" and "'separable', 'sigma-equivalent'" in one_line(err)


def test_validity_messages_do_not_say_spec(tmp_path, capsys):
    f = tmp_path / "f.json"
    f.write_text(json.dumps({"pieces": [{"start": 0, "end": 3.141592653589793, "l": -1, "alpha": 0}]}))
    code, out, err = run(["validate", str(f)], capsys)
    assert code == 2 and "amplitude l = -1" in one_line(err) and "spec" not in err
