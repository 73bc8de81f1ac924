"""Every notebook runs, in fast mode, and writes at least one file."""

import pytest

from shapediam.repro import find_notebooks, run_notebook

NOTEBOOKS = find_notebooks()


@pytest.mark.notebooks
@pytest.mark.parametrize("nb", NOTEBOOKS, ids=[n.stem for n in NOTEBOOKS])
def test_notebook_runs_fast(nb, tmp_path):
    written = run_notebook(nb, tmp_path, fast=True, timeout=600)
    assert written, f"{nb.name} saved nothing"
    for f in written:
        assert f.exists() and f.stat().st_size > 0 and f.parent == tmp_path


def test_there_are_notebooks():
    assert NOTEBOOKS


@pytest.mark.notebooks
def test_figures_are_byte_identical_across_runs(tmp_path):
    nb = next(n for n in NOTEBOOKS if n.stem == "rg_fig02_diameter_function")
    a = run_notebook(nb, tmp_path / "a", fast=True)
    b = run_notebook(nb, tmp_path / "b", fast=True)
    assert [p.name for p in a] == [p.name for p in b]
    for pa, pb in zip(a, b):
        assert pa.read_bytes() == pb.read_bytes(), pa.name
