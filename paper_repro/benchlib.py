"""Shared machinery of the benchmarks under ``paper_repro/``.

Every benchmark compares against a baseline run in the same process, reports
how cost grows with input size (a log-log slope), and writes its results to
``paper_repro/results/<name>.json`` and ``.md`` for the claims table to cite.
Timed numbers never appear in tests.
"""

from __future__ import annotations

import json
import platform
import time
from pathlib import Path

import numpy as np

RESULTS = Path(__file__).resolve().parent / "results"

__all__ = ["RESULTS", "best_time", "loglog_slope", "write_results", "machine"]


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
    """Least-squares slope of log(time) against log(size)."""
    x, y = np.log(np.asarray(sizes, float)), np.log(np.asarray(times, float))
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
    RESULTS.mkdir(parents=True, exist_ok=True)
    payload = {"benchmark": name, "summary": summary, "rows": rows, "machine": machine()}
    (RESULTS / f"{name}.json").write_text(json.dumps(payload, indent=2) + "\n", encoding="utf-8")
    cols = list(rows[0].keys()) if rows else []
    lines = [f"# {name}", "", notes.strip(), "", "| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    lines += ["| " + " | ".join(_fmt(r.get(c, "")) for c in cols) + " |" for r in rows]
    lines += ["", "Summary:", ""] + [f"- {k}: {_fmt(v)}" for k, v in summary.items()]
    (RESULTS / f"{name}.md").write_text("\n".join(lines) + "\n", encoding="utf-8")
    return RESULTS / f"{name}.json"
