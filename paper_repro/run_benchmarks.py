"""Run every ``paper_repro/bench_*.py`` (``make bench``).

Each benchmark module defines ``main(quick: bool = False) -> dict`` and writes
its own results through :func:`paper_repro.benchlib.write_results`.
``python -m paper_repro.run_benchmarks [--quick] [names...]``.
"""

from __future__ import annotations

import importlib
import sys
import time
from pathlib import Path


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    quick = "--quick" in argv
    names = [a for a in argv if not a.startswith("-")]
    here = Path(__file__).resolve().parent
    mods = sorted(p.stem for p in here.glob("bench_*.py"))
    if names:
        mods = [m for m in mods if any(n in m for n in names)]
    for m in mods:
        t0 = time.perf_counter()
        print(f"[bench] {m} ...", flush=True)
        importlib.import_module(f"paper_repro.{m}").main(quick=quick)
        print(f"[bench] {m}: {time.perf_counter() - t0:.1f} s", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
