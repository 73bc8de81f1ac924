"""The trial executor: the same results in this process, on local processes and on Dask."""

from __future__ import annotations

import json
import socket
import time

import numpy as np
import pytest

from shapediam.errors import InvalidInputError, ShapediamError
from shapediam.parallel import ClusterError, parse_workers, run_trials, trial_seeds


def _draw(scale, ss):
    """A trial with randomness: its stream comes from its own seed only."""
    rng = np.random.default_rng(ss)
    return {"scale": scale, "values": (scale * rng.standard_normal(5)).tolist(), "pid_free": True}


def _square(x):
    return x * x


def _fail_on_three(x):
    if x == 3:
        raise ValueError("trial 3 failed")
    return x


ARGS = [0.5 * k for k in range(13)]


def _bytes(results) -> bytes:
    # what an experiment writes: JSON (pickle's memo would depend on object identity)
    return json.dumps(results, sort_keys=True).encode()


def _closed_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_in_process_results_in_order_and_seeded_by_index():
    out = run_trials(_draw, ARGS, workers=1, seed=42)
    assert [r["scale"] for r in out] == ARGS
    # trial i's stream is child i of SeedSequence(42), whatever the number of trials
    ss = np.random.SeedSequence(42).spawn(len(ARGS))
    assert out[7]["values"] == (ARGS[7] * np.random.default_rng(ss[7]).standard_normal(5)).tolist()
    assert run_trials(_draw, ARGS[:8], workers=1, seed=42) == out[:8]
    assert run_trials(_draw, ARGS, workers=1, seed=43) != out


def test_local_processes_byte_identical_to_in_process():
    one = run_trials(_draw, ARGS, workers=1, seed=7)
    two = run_trials(_draw, ARGS, workers=2, seed=7)
    two_fine = run_trials(_draw, ARGS, workers=2, seed=7, chunksize=1)
    assert _bytes(two) == _bytes(one)
    assert _bytes(two_fine) == _bytes(one)
    assert run_trials(_square, range(10), workers=2) == [k * k for k in range(10)]


def test_default_workers_is_the_machine_and_empty_input():
    assert run_trials(_square, range(5)) == [0, 1, 4, 9, 16]
    assert run_trials(_square, [], workers=2) == []


def test_trial_errors_propagate():
    with pytest.raises(ValueError, match="trial 3 failed"):
        run_trials(_fail_on_three, range(6), workers=2)


@pytest.mark.parametrize("bad", [0, -1, 1.5, "2", True])
def test_bad_worker_counts(bad):
    with pytest.raises(InvalidInputError):
        run_trials(_square, range(3), workers=bad)


def test_parse_workers():
    assert parse_workers("3") == 3
    assert parse_workers("auto") is None
    for bad in ("0", "x", "-2"):
        with pytest.raises(InvalidInputError):
            parse_workers(bad)


def test_trial_seeds_are_spawned_children():
    a, b = trial_seeds(5, 3), np.random.SeedSequence(5).spawn(3)
    assert [s.generate_state(2).tolist() for s in a] == [s.generate_state(2).tolist() for s in b]


def test_dask_in_process_cluster_byte_identical():
    distributed = pytest.importorskip("distributed")
    one = run_trials(_draw, ARGS, workers=1, seed=7)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False, protocol="tcp://",
                                  host="127.0.0.1", dashboard_address=None) as cluster:
        by_address = run_trials(_draw, ARGS, scheduler=cluster.scheduler_address, seed=7)
        with distributed.Client(cluster, set_as_default=False) as client:
            by_client = run_trials(_draw, ARGS, scheduler=client, seed=7)
            with pytest.raises(ValueError, match="trial 3 failed"):
                run_trials(_fail_on_three, range(6), scheduler=client)
    assert _bytes(by_address) == _bytes(one)
    assert _bytes(by_client) == _bytes(one)


def test_unreachable_scheduler_is_a_clear_error_within_seconds():
    pytest.importorskip("distributed")
    address = f"tcp://127.0.0.1:{_closed_port()}"
    t0 = time.perf_counter()
    with pytest.raises(ClusterError, match="cannot reach the Dask scheduler") as info:
        run_trials(_square, range(3), scheduler=address)
    # distributed is already imported: a refused connection is reported at
    # once, not after the client's connect timeout (5 s) and its close (10 s)
    assert time.perf_counter() - t0 < 4.0
    assert isinstance(info.value, ShapediamError)
    assert address in str(info.value)
    with pytest.raises(ClusterError, match="not a Dask scheduler address"):
        run_trials(_square, range(3), scheduler="nonsense://nowhere")


NOTEBOOK = """# %%
import time

from shapediam.plotting import figure, save_figure

time.sleep({sleep})
fig, ax = figure()
ax.plot([0, 1, 2], [0, {k}, 1])
save_figure(fig, "par_{k}")
"""


def test_reproduce_in_parallel_same_files_and_progress(tmp_path):
    import io
    import re

    from shapediam import repro

    books = []
    for k, sleep in enumerate((3, 0)):  # the first finishes last when run at once
        nb = tmp_path / "nbs" / f"nb{k}.py"
        nb.parent.mkdir(exist_ok=True)
        nb.write_text(NOTEBOOK.format(sleep=sleep, k=k))
        books.append(nb)
    logs, outs = [], []
    for workers in (1, 2):
        out, log = tmp_path / f"out{workers}", io.StringIO()
        done = repro.reproduce(out, fast=True, notebooks=books, progress=log, workers=workers)
        assert [d["notebook"] for d in done] == ["nb0.py", "nb1.py"]
        logs.append(re.sub(r"\d+\.\d s", "T s", log.getvalue()))
        outs.append({p.name: p.read_bytes() for p in sorted(out.iterdir())})
    assert sorted(outs[0]) == ["par_0.png", "par_1.png"]
    assert outs[1] == outs[0]
    assert logs[1] == logs[0]
    assert logs[0].splitlines() == ["[1/2] nb0.py ...", "[1/2] nb0.py: T s, wrote 1 file(s)",
                                    "[2/2] nb1.py ...", "[2/2] nb1.py: T s, wrote 1 file(s)"]


def test_reproduce_main_rejects_bad_workers(capsys):
    from shapediam import repro

    assert repro.main(["--workers", "0", "--out", "unused"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--workers" in err[0]


def test_soundness_experiment_same_records_on_two_processes():
    from paper_repro import exp_optgrasp_soundness as exp

    serial, small1 = exp.run(6, workers=1)
    pooled, small2 = exp.run(6, workers=2)
    assert _bytes(pooled) == _bytes(serial)
    assert (small1 is None) == (small2 is None)
    if small1 is not None:
        assert small1["size"] == small2["size"] and small1["plan"].to_json() == small2["plan"].to_json()


def test_experiment_command_unreachable_scheduler_one_line(capsys):
    pytest.importorskip("distributed")
    from paper_repro import exp_sec4

    assert exp_sec4.cli(["--quick", "--scheduler", f"tcp://127.0.0.1:{_closed_port()}"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "cannot reach the Dask scheduler" in err[0]
    with pytest.raises(SystemExit) as info:
        exp_sec4.cli(["--workers", "0"])
    assert info.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--workers" in err[0]


def test_sigma_pairs_experiment_same_bytes_on_two_processes():
    from paper_repro import exp_sigma_pairs as exp

    pairs = exp.build_pairs()[:4]
    serial = exp.summarise(pairs, max_inner=1, workers=1)
    pooled = exp.summarise(pairs, max_inner=1, workers=2)
    assert _bytes(pooled) == _bytes(serial)
    # the same entries as the committed full run (13 pairs, sweep up to 3 inner directions); row k also
    # pairs parts with k + 1 inner directions, so only row 0 is complete at max_inner = 1
    saved = json.loads(exp.RESULTS.read_text())
    assert serial["checks"] == saved["checks"][:4] and serial["sweep"][:1] == saved["sweep"][:1]
    assert serial["never_separated"] == saved["never_separated"]


def test_sigma_pairs_command_errors_are_one_line_and_write_nothing(tmp_path, monkeypatch, capsys):
    pytest.importorskip("distributed")
    from paper_repro import exp_sigma_pairs as exp

    monkeypatch.setenv("SHAPEDIAM_RESULTS_DIR", str(tmp_path / "unused"))  # restored after --out sets it
    out = tmp_path / "out"
    assert exp.main(["--out", str(out), "--scheduler", f"tcp://127.0.0.1:{_closed_port()}"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "cannot reach the Dask scheduler" in err[0]
    assert not out.exists()
    with pytest.raises(SystemExit) as info:
        exp.main(["--workers", "0"])
    assert info.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--workers" in err[0]


def test_plateaus_experiment_same_records_on_two_processes():
    from paper_repro import exp_plateaus as exp

    serial, _ = exp.run(3, per_part=1, workers=1)
    pooled, times = exp.run(3, per_part=1, workers=2)
    assert _bytes(pooled) == _bytes(serial) and len(times) == 3
    assert [r["set"] for r in serial] == [0, 1, 2]
