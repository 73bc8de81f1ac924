"""The notebook runner and ``shapediam reproduce``."""

import json

import pytest

from shapediam import repro
from shapediam.cli import main
from shapediam.errors import ShapediamError

HEADER = "# %%\nfrom shapediam.plotting import figure, save_figure, fast_mode\n"


def _write(tmp_path, name, body):
    nb = tmp_path / "nbs" / name
    nb.parent.mkdir(exist_ok=True)
    nb.write_text(HEADER + body)
    return nb


def test_reproduce_lists_what_it_wrote(tmp_path, monkeypatch, capsys):
    nb = _write(tmp_path, "ok.py", "fig, ax = figure()\nax.plot([0, 1], [0, 1 if fast_mode() else 2])\nsave_figure(fig, 'ok_line')\n")
    monkeypatch.setattr(repro, "find_notebooks", lambda directory=None: [nb])
    out_dir = tmp_path / "out"
    code = main(["reproduce", "--out", str(out_dir), "--fast"])
    cap = capsys.readouterr()
    assert code == 0
    payload = json.loads(cap.out)
    assert payload["files"] == [str((out_dir / "ok_line.png").resolve())]
    assert (out_dir / "ok_line.png").stat().st_size > 0
    assert "[1/1] ok.py" in cap.err


def test_failing_notebook_is_a_clear_error(tmp_path, monkeypatch, capsys):
    nb = _write(tmp_path, "bad.py", "raise ValueError('boom in cell')\n")
    monkeypatch.setattr(repro, "find_notebooks", lambda directory=None: [nb])
    with pytest.raises(ShapediamError, match="bad.py"):
        repro.run_notebook(nb, tmp_path / "o")
    assert main(["reproduce", "--out", str(tmp_path / "o2")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1].startswith("shapediam reproduce: error:") and "boom" in err[-1]
