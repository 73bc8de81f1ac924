"""The notebook runner and ``shapediam reproduce``."""

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import shapediam
from shapediam import repro
from shapediam.cli import main
from shapediam.errors import ShapediamError

HEADER = "# %%\nfrom shapediam.plotting import figure, save_figure, fast_mode\n"


def _write(tmp_path, name, body):
    nb = tmp_path / "nbs" / name
    nb.parent.mkdir(exist_ok=True)
    nb.write_text(HEADER + body)
    return nb


def test_reproduce_lists_what_it_wrote(tmp_path, monkeypatch, capfd):
    nb = _write(tmp_path, "ok.py", "fig, ax = figure()\nax.plot([0, 1], [0, 1 if fast_mode() else 2])\nsave_figure(fig, 'ok_line')\n")
    monkeypatch.setattr(repro, "find_notebooks", lambda directory=None: [nb])
    out_dir = tmp_path / "out"
    code = main(["reproduce", "--out", str(out_dir), "--fast"])
    cap = capfd.readouterr()  # file-descriptor level: the kernel's own stderr too
    assert code == 0
    payload = json.loads(cap.out)
    assert payload["files"] == [str((out_dir / "ok_line.png").resolve())]
    assert (out_dir / "ok_line.png").stat().st_size > 0
    # only the progress lines: the kernel starts encrypted, without ipykernel's
    # "running over TCP without encryption" warning
    assert cap.err.strip().splitlines() == ["[1/1] ok.py ...", cap.err.strip().splitlines()[-1]]
    assert cap.err.strip().splitlines()[-1].startswith("[1/1] ok.py: ")


def test_failing_notebook_is_a_clear_error(tmp_path, monkeypatch, capsys):
    nb = _write(tmp_path, "bad.py", "raise ValueError('boom in cell')\n")
    monkeypatch.setattr(repro, "find_notebooks", lambda directory=None: [nb])
    with pytest.raises(ShapediamError, match="bad.py"):
        repro.run_notebook(nb, tmp_path / "o")
    assert main(["reproduce", "--out", str(tmp_path / "o2")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1].startswith("shapediam reproduce: error:") and "boom" in err[-1]


def test_outside_a_checkout_reproduce_needs_one(tmp_path):
    """The package installed without the repository around it (as from a wheel): one line, exit 2."""
    site = tmp_path / "site"
    shutil.copytree(Path(shapediam.__file__).parent, site / "shapediam",
                    ignore=shutil.ignore_patterns("__pycache__"))
    env = {k: v for k, v in os.environ.items() if k != "SHAPEDIAM_FIGURES_DIR"}
    env["PYTHONPATH"] = str(site)
    for argv in (["reproduce"], ["reproduce", "--out", str(tmp_path / "out"), "--fast"]):
        proc = subprocess.run([sys.executable, "-m", "shapediam", *argv], cwd=tmp_path, env=env,
                              capture_output=True, text=True, timeout=120)
        assert proc.returncode == 2, proc.stderr
        assert proc.stdout == ""
        lines = proc.stderr.strip().splitlines()
        assert len(lines) == 1 and "needs a source checkout" in lines[0], proc.stderr
    assert not (tmp_path / "out").exists()
    # the library itself works there, and saves figures below the working directory
    proc = subprocess.run([sys.executable, "-c", "import shapediam.plotting as p; print(p.figures_dir().resolve())"],
                          cwd=tmp_path, env=env, capture_output=True, text=True, timeout=120, check=True)
    assert proc.stdout.strip() == str((tmp_path / "figures").resolve())


def test_figures_go_to_the_checkout_wherever_the_notebook_runs(tmp_path, monkeypatch):
    from shapediam import plotting

    root = repro.checkout_root()
    assert root is not None and (root / "notebooks").is_dir()
    monkeypatch.delenv("SHAPEDIAM_FIGURES_DIR", raising=False)
    monkeypatch.chdir(tmp_path)  # as Jupyter starting the kernel in notebooks/, or anywhere else
    assert plotting.figures_dir() == root / "figures"
    monkeypatch.setenv("SHAPEDIAM_FIGURES_DIR", str(tmp_path / "mine"))
    assert plotting.figures_dir() == tmp_path / "mine"


# Under Jupyter's inline backend a saved figure must stay open to be shown;
# under a display-less backend it is closed. A fresh interpreter per backend,
# since a backend is chosen once per process.
_BACKEND_SCRIPT = """
import matplotlib.pyplot as plt
from shapediam.plotting import figure, save_figure
import matplotlib
fig, ax = figure()
ax.plot([0, 1], [0, 1])
save_figure(fig, "backend_probe")
print(matplotlib.get_backend(), plt.fignum_exists(fig.number))
"""


@pytest.mark.parametrize("backend, kept_open", [
    ("module://matplotlib_inline.backend_inline", True),
    ("pdf", False),
    ("agg", False),
])
def test_plotting_keeps_the_backend_and_shows_saved_figures(tmp_path, backend, kept_open):
    env = dict(os.environ, MPLBACKEND=backend, SHAPEDIAM_FIGURES_DIR=str(tmp_path))
    env.pop("SHAPEDIAM_MANIFEST", None)
    proc = subprocess.run([sys.executable, "-c", _BACKEND_SCRIPT], env=env, cwd=tmp_path,
                          capture_output=True, text=True, timeout=120, check=True)
    used, still_open = proc.stdout.split()
    assert used == backend  # importing shapediam.plotting did not switch it to Agg
    assert still_open == str(kept_open)
    assert (tmp_path / "backend_probe.png").stat().st_size > 0


def test_experiments_import_from_any_directory(tmp_path):
    """Notebooks import paper_repro; Jupyter and jupytext start their kernel in notebooks/, not the checkout."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    proc = subprocess.run([sys.executable, "-c", "import paper_repro.exp_sec4, shapediam.plotting"], cwd=tmp_path,
                          env=env, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr.strip().splitlines()[-1:]


@pytest.mark.notebooks
def test_jupytext_execute_runs_a_notebook_outside_the_checkout(tmp_path):
    """``jupytext --to ipynb --execute`` as a user runs it, from the notebook's own folder."""
    jupytext_cli = Path(sys.executable).with_name("jupytext")
    nb = tmp_path / "nbs" / "probe_nb.py"
    nb.parent.mkdir()
    nb.write_text("# %%\nfrom paper_repro.exp_sec4 import EPS\n" + HEADER.removeprefix("# %%\n")
                  + "fig, ax = figure()\nax.plot([0, 1], [0, EPS])\nsave_figure(fig, 'probe_nb')\n"
                  # a second figure in a later cell: shown too (the first one must not switch interactive mode off)
                  + "# %%\nfig, ax = figure()\nax.plot([0, 1], [EPS, 0])\nsave_figure(fig, 'probe_nb_2')\n")
    env = dict(os.environ, SHAPEDIAM_FIGURES_DIR=str(tmp_path / "figs"), SHAPEDIAM_FAST="1")
    env.pop("PYTHONPATH", None)
    env.pop("MPLBACKEND", None)  # Jupyter's own default, the inline backend
    proc = subprocess.run([str(jupytext_cli), "--to", "ipynb", "--execute", nb.name], cwd=nb.parent, env=env,
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert (nb.parent / "probe_nb.ipynb").is_file()
    assert (tmp_path / "figs" / "probe_nb.png").stat().st_size > 0
    assert not (nb.parent / "figures").exists()  # no stray figures/ beside the notebook
    # every plot is shown inline: the executed notebook holds each as an image output of its cell
    executed = json.loads((nb.parent / "probe_nb.ipynb").read_text())
    shown = [sum("image/png" in o.get("data", {}) for o in c.get("outputs", []))
             for c in executed["cells"] if c["cell_type"] == "code"]
    assert shown == [1, 1], shown
