"""Shared machinery of the benchmarks under ``paper_repro/``.

Every benchmark compares against a baseline run in the same process, reports
how cost grows with input size (a log-log slope), and writes its results to
``paper_repro/results/<name>.json`` and ``.md`` for the claims table to cite.
Timed numbers never appear in tests.

``SHAPEDIAM_RESULTS_DIR`` and ``SHAPEDIAM_BENCH_FIGURES_DIR`` (or each
script's ``--out DIR``) send the results and plots elsewhere, so a trial run
at small sizes leaves the committed results alone.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import sys
import time
from pathlib import Path

import numpy as np

RESULTS = Path(__file__).resolve().parent / "results"
FIGURES = Path(__file__).resolve().parent.parent / "figures"

__all__ = ["RESULTS", "FIGURES", "best_time", "loglog_slope", "write_results", "machine", "plot_loglog",
           "experiment_cli", "bench_cli", "parse_sizes", "OneLineParser", "set_output_dir"]


def best_time(fn, *args, repeat: int = 3, min_time: float = 0.0, **kwargs) -> tuple[float, object]:
    """Best wall time of ``repeat`` calls (seconds) and the last result."""
    best, out = float("inf"), None
    for _ in range(max(1, repeat)):
        t0 = time.perf_counter()
        out = fn(*args, **kwargs)
        dt = time.perf_counter() - t0
        best = min(best, dt)
        if dt > 5.0:  # long calls: one timing is informative enough
            break
    return best, out


def loglog_slope(sizes, times) -> float:
    """Least-squares slope of log(time) against log(size); NaN with fewer than two sizes."""
    x, y = np.log(np.asarray(sizes, float)), np.log(np.asarray(times, float))
    if len(np.unique(x)) < 2:
        return float("nan")
    return float(np.polyfit(x, y, 1)[0])


def machine() -> dict:
    import numpy
    import scipy

    return {"python": platform.python_version(), "numpy": numpy.__version__, "scipy": scipy.__version__,
            "machine": platform.machine(), "processor": platform.processor() or "unknown"}


def _fmt(v):
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v)


def write_results(name: str, rows: list[dict], summary: dict, notes: str = "") -> Path:
    """Write ``results/<name>.json`` (rows, summary, machine) and a Markdown table."""
    out = Path(os.environ.get("SHAPEDIAM_RESULTS_DIR") or RESULTS)
    out.mkdir(parents=True, exist_ok=True)
    payload = {"benchmark": name, "summary": summary, "rows": rows, "machine": machine()}
    (out / f"{name}.json").write_text(json.dumps(payload, indent=2) + "\n", encoding="utf-8")
    cols = list(rows[0].keys()) if rows else []
    lines = [f"# {name}", "", notes.strip(), "", "| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    lines += ["| " + " | ".join(_fmt(r.get(c, "")) for c in cols) + " |" for r in rows]
    lines += ["", "Summary:", ""] + [f"- {k}: {_fmt(v)}" for k, v in summary.items()]
    (out / f"{name}.md").write_text("\n".join(lines) + "\n", encoding="utf-8")
    return out / f"{name}.json"


def _figures_dir() -> Path:
    return Path(os.environ.get("SHAPEDIAM_BENCH_FIGURES_DIR") or FIGURES)


def plot_loglog(name: str, series: dict, xlabel: str, title: str = "", ylabel: str = "seconds") -> Path | None:
    """Time against size on log-log axes, one line per method, the fitted slope in the legend.

    Parameters
    ----------
    name : str
        The figure is ``figures/<name>.png`` (saved by
        :func:`shapediam.plotting.save_figure`: fixed metadata, byte-stable).
    series : dict
        ``label -> (sizes, times)``; pairs whose time is None, not finite or
        not positive are left out, and so is a series with no point left.
    """
    from shapediam import plotting

    pts = {}
    for label, (xs, ys) in series.items():
        keep = [(float(x), float(y)) for x, y in zip(xs, ys)
                if y is not None and isinstance(y, (int, float)) and math.isfinite(y) and y > 0]
        if keep:
            pts[label] = keep
    if not pts:
        return None
    fig, ax = plotting.figure(figsize=(5.2, 3.8))
    markers = "osD^v<>ph*"
    for j, (label, p) in enumerate(pts.items()):
        x, y = zip(*p)
        text = f"{label} (slope {loglog_slope(x, y):.2f})" if len(p) >= 2 else f"{label} (one point)"
        ax.loglog(x, y, marker=markers[j % len(markers)], markersize=4, label=text)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if title:
        ax.set_title(title)
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0))  # outside: the lines stay readable
    old = os.environ.get("SHAPEDIAM_FIGURES_DIR")
    os.environ["SHAPEDIAM_FIGURES_DIR"] = str(_figures_dir())
    try:
        return plotting.save_figure(fig, name)
    finally:
        if old is None:
            os.environ.pop("SHAPEDIAM_FIGURES_DIR", None)
        else:
            os.environ["SHAPEDIAM_FIGURES_DIR"] = old


class OneLineParser(argparse.ArgumentParser):
    def error(self, message):  # one line on stderr, exit 2 (no usage block)
        print(f"{self.prog}: error: {message}", file=sys.stderr)
        raise SystemExit(2)


def parse_sizes(text: str) -> list[int]:
    """``--sizes 100,1000,1e4``: positive integers (``1e4`` allowed)."""
    try:
        sizes = [int(float(t)) for t in text.split(",") if t.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected comma-separated sizes, got {text!r}") from None
    if not sizes or min(sizes) < 1:
        raise argparse.ArgumentTypeError(f"expected positive sizes, got {text!r}")
    return sizes


def set_output_dir(out) -> None:
    if out:
        os.environ["SHAPEDIAM_RESULTS_DIR"] = str(Path(out) / "results")
        os.environ["SHAPEDIAM_BENCH_FIGURES_DIR"] = str(Path(out) / "figures")


def bench_cli(module: str, main, argv=None, sizes_help: str = "") -> int:
    """``python -m paper_repro.<module> [--quick] [--sizes N,N,...] [--out DIR]``."""
    ap = OneLineParser(prog=f"python -m paper_repro.{module}")
    ap.add_argument("--quick", action="store_true", help="small sizes (minutes)")
    ap.add_argument("--sizes", type=parse_sizes, default=None, help=sizes_help or "comma-separated sizes")
    ap.add_argument("--out", default=None, help="write results/ and figures/ under DIR instead")
    a = ap.parse_args(sys.argv[1:] if argv is None else argv)
    set_output_dir(a.out)
    print(main(quick=a.quick, sizes=a.sizes))
    return 0


def experiment_cli(module: str, main, argv=None, count_help: str = "trials") -> int:
    """``python -m paper_repro.<module> [--quick] [--sets N] [--workers N|auto] [--scheduler ADDRESS] [--out DIR]``.

    Errors (a bad option, an unreachable scheduler) exit 2 with one line on stderr.
    """
    from shapediam.errors import ShapediamError
    from shapediam.parallel import parse_workers

    def count(text):
        try:
            v = int(float(text))
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a positive integer, got {text!r}") from None
        if v < 1:
            raise argparse.ArgumentTypeError(f"expected a positive integer, got {text!r}")
        return v

    def workers(text):
        try:
            return parse_workers(text)
        except ShapediamError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None

    ap = OneLineParser(prog=f"python -m paper_repro.{module}")
    ap.add_argument("--quick", action="store_true", help="the small run")
    ap.add_argument("--sets", type=count, default=None, help=count_help)
    ap.add_argument("--workers", type=workers, default=None,
                    help="local processes (default: auto, the machine's cores)")
    ap.add_argument("--scheduler", default=None, help="Dask scheduler address, e.g. tcp://host:8786")
    ap.add_argument("--out", default=None, help="write results/ under DIR instead")
    a = ap.parse_args(sys.argv[1:] if argv is None else argv)
    set_output_dir(a.out)
    try:
        print(main(quick=a.quick, n_sets=a.sets, workers=a.workers, scheduler=a.scheduler))
    except ShapediamError as exc:
        print(f"{ap.prog}: error: {exc}", file=sys.stderr)
        return 2
    return 0
