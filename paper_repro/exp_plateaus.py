"""Experiment: grasp plans for parts with partial plateaus (Rao & Goldberg, Section 4; claims row RG-4-plans).

Rao & Goldberg's Section 4 asks for grasp plans that recognise generalized
polygonal parts. A part whose diameter function is flat on part of the
circle (a circular sector) rests in a continuum of orientations after a
squeeze there, and :func:`shapediam.recognition.planning.plateaus.plan` plans
over sets of atoms (part, orientation interval). On random sets of 3-4 parts
led by a sector (:func:`random_set`: sectors, discs, filleted and plain
polygons; ``eps`` = :data:`EPS`), both of its modes (``"greedy"``: SUBOPTIMAL's
rule on atom sets; ``"optimal"``: iterative deepening, fewest grasps in the
worst case) are measured for

* the plan's length (grasps in the worst case, the first included) and the
  exact verifier's verdict, most grasps on a reachable path and mean grasps
  (:func:`shapediam.recognition.verify.verify_plan`: every part equally
  likely, a uniform initial orientation, noise-free readings);
* :data:`PER_PART` simulated runs of every part through the plan from random
  initial orientations, with readings off by up to ``eps``
  (:func:`shapediam.recognition.arc_squeeze.execute_plan`, the brute-force
  squeeze), a run succeeding when the leaf reached names the part;
* the time of each mode's planner, in the same process on the same set.

Set ``s`` is drawn from seed ``s`` alone and simulated from seed ``s``, so the
sets are independent trials (:func:`shapediam.parallel.run_trials`: this
process, ``--workers N`` local processes or a Dask ``--scheduler``); the rows
and every summary entry but ``seconds`` (wall times) are byte-identical for
any worker count. The random sets are the ones the tests of
``tests/recognition/test_planning_plateaus.py`` plan for (they import them
from here).

``python -m paper_repro.exp_plateaus [--quick] [--sets N] [--workers N |
--scheduler ADDRESS] [--out DIR]`` writes
``paper_repro/results/exp_plateaus.json/.md`` (default 20 sets, ``--quick`` 6).
"""

from __future__ import annotations

import math
import sys
import time
from functools import lru_cache

import numpy as np

from shapediam.geometry import GeneralizedPolygon, disc, filleted_polygon
from shapediam.geometry.polygon import Polygon
from shapediam.io import Part

__all__ = ["EPS", "PER_PART", "MODES", "sector", "random_filleted", "random_set", "simulated_runs", "run",
           "summarise", "main"]

PI = math.pi
#: Sensor error bound: readings of the random sets collide often enough that plans need up to 4 grasps.
EPS = 0.04
#: Simulated runs per part and plan.
PER_PART = 6
MODES = ("greedy", "optimal")


def sector(deg, r=1.0, turn=0.0, shift=(0.0, 0.0)) -> GeneralizedPolygon:
    """A circular sector of ``deg`` degrees and radius ``r``: d is flat (= r) while the apex faces the arc.

    Its vertices (apex, the two ends of the arc) are turned by ``turn``
    (radians) and moved by ``shift``; the arc's bulge is ``tan(deg / 4)``
    (DXF convention).
    """
    th = math.radians(deg)
    V = np.array([[0, 0], [r, 0], [r * math.cos(th), r * math.sin(th)]])
    c, s = math.cos(turn), math.sin(turn)
    V = V @ np.array([[c, s], [-s, c]]) + np.asarray(shift)
    return GeneralizedPolygon(V, [0, math.tan(th / 4), 0])


def random_filleted(rng):
    """A convex 3-5-gon of radius 0.5-0.8, its corners filleted (probability 0.6) or left sharp.

    The fillet radius is a uniform fraction in [0.1, 0.9] of the largest one
    for which the fillets at the two ends of every edge still fit on it.
    """
    n = int(rng.integers(3, 6))
    ang = 2 * PI * (np.arange(n) + rng.uniform(-0.3, 0.3, n)) / n  # well apart: a convex n-gon
    P = Polygon(np.c_[np.cos(ang), np.sin(ang)] * rng.uniform(0.5, 0.8, n)[:, None])
    V = P.vertices
    e = np.roll(V, -1, axis=0) - V
    L = np.hypot(e[:, 0], e[:, 1])
    d = np.arctan2(e[:, 1], e[:, 0])
    t = np.tan(np.remainder(d - np.roll(d, 1), 2 * PI) / 2)
    r_max = float(np.min(L / (t + np.roll(t, -1))))  # the fillets at both ends of an edge fill it
    return filleted_polygon(P, rng.uniform(0.1, 0.9) * r_max) if rng.uniform() < 0.6 else P


@lru_cache(maxsize=None)
def random_set(seed) -> tuple:
    """3-4 parts named ``p0, p1, ...``, the first a sector (a partial plateau), the others sectors, discs,
    filleted or plain polygons, drawn from ``numpy.random.default_rng(seed)`` alone.

    Returns
    -------
    tuple of shapediam.io.Part
        Cached per seed (the parts are not modified by the planners).
    """
    rng = np.random.default_rng(seed)
    parts = [sector(rng.uniform(35, 140), rng.uniform(0.8, 1.2))]
    for _ in range(int(rng.integers(2, 4))):
        k = int(rng.integers(0, 3))
        parts.append(sector(rng.uniform(35, 140), rng.uniform(0.8, 1.2)) if k == 0
                     else disc(rng.uniform(0.4, 0.6)) if k == 1 else random_filleted(rng))
    return tuple(Part(f"p{i}", g) for i, g in enumerate(parts))


def _generalized(P):
    return P if isinstance(P, GeneralizedPolygon) else GeneralizedPolygon(P.vertices, np.zeros(len(P.vertices)))


def simulated_runs(parts, plan, seed, per_part: int = PER_PART) -> list[tuple[str, tuple]]:
    """Every part ``per_part`` times through ``plan`` (the brute-force simulator, readings off by up to eps).

    One stream ``numpy.random.default_rng(seed)`` draws, part after part,
    each run's initial orientation and reading errors.

    Returns
    -------
    list of (str, tuple of str)
        ``(part name, names at the leaf reached)``, ``len(parts) * per_part`` of them.
    """
    from shapediam.recognition.arc_squeeze import execute_plan

    rng = np.random.default_rng(seed)
    out = []
    for part in parts:
        g = _generalized(part.polygon)
        for _ in range(per_part):
            names, _ = execute_plan(g, plan, rng=rng)
            out.append((part.name, names))
    return out


def _one_set(job):
    """One trial: set ``seed``, planned in both modes, verified and simulated; its record and its times."""
    from paper_repro.benchlib import best_time
    from shapediam.recognition.planning.plateaus import plan
    from shapediam.recognition.verify import verify_plan

    seed, eps, per_part = job
    parts = list(random_set(seed))
    rec = {"set": seed, "parts": len(parts)}
    times = {}
    for mode in MODES:
        # best of 3: the first call in a process also pays for imports and caches, whichever mode it is
        times[f"{mode}_plan_s"], p = best_time(plan, parts, eps, mode=mode, time_limit=60, repeat=3)
        t0 = time.perf_counter()
        rep = verify_plan(parts, p)
        times[f"{mode}_verify_s"] = time.perf_counter() - t0
        t0 = time.perf_counter()
        runs = simulated_runs(parts, p, seed, per_part)
        times[f"{mode}_simulate_s"] = time.perf_counter() - t0
        rec.update({f"{mode}_length": p.length, f"{mode}_verified": bool(rep.correct),
                    f"{mode}_max_grasps": rep.max_grasps, f"{mode}_mean_grasps": float(rep.mean_grasps),
                    f"{mode}_unresolved": len(p.extras.get("unresolved", ())),
                    f"{mode}_states": p.extras.get("states_expanded"),
                    f"{mode}_runs": len(runs), f"{mode}_runs_ok": sum(name in reached for name, reached in runs)})
    return rec, times


def run(n_sets: int = 20, eps: float = EPS, per_part: int = PER_PART, workers: int | None = 1, scheduler=None):
    """Sets ``0 .. n_sets - 1`` through both modes.

    Returns
    -------
    records : list of dict
        One per set, in set order (the same for any ``workers`` or ``scheduler``).
    times : list of dict
        Per set, seconds of each mode's planning, verification and simulation.
    """
    from shapediam.parallel import run_trials

    out = run_trials(_one_set, [(s, eps, per_part) for s in range(n_sets)], workers=workers, scheduler=scheduler)
    return [r for r, _ in out], [t for _, t in out]


def summarise(records) -> dict:
    """Counts and means over the sets (no timings): what the claims row RG-4-plans states."""
    out = {"eps": EPS, "sets": len(records), "parts": sum(r["parts"] for r in records), "per_part": PER_PART}
    for m in MODES:
        out[f"{m}_verified"] = sum(r[f"{m}_verified"] for r in records)
        out[f"{m}_unresolved_sets"] = sum(r[f"{m}_unresolved"] > 0 for r in records)
        out[f"{m}_max_length"] = max(r[f"{m}_length"] for r in records)
        out[f"{m}_mean_length"] = float(np.mean([r[f"{m}_length"] for r in records]))
        out[f"{m}_mean_grasps"] = float(np.mean([r[f"{m}_mean_grasps"] for r in records]))
        out[f"{m}_runs"] = sum(r[f"{m}_runs"] for r in records)
        out[f"{m}_runs_ok"] = sum(r[f"{m}_runs_ok"] for r in records)
    out["runs"] = sum(out[f"{m}_runs"] for m in MODES)
    out["runs_ok"] = sum(out[f"{m}_runs_ok"] for m in MODES)
    out["optimal_shorter"] = sum(r["optimal_length"] < r["greedy_length"] for r in records)
    out["optimal_longer"] = sum(r["optimal_length"] > r["greedy_length"] for r in records)
    # fewest grasps in the worst case need not be fewest on average
    out["optimal_mean_grasps_higher"] = sum(r["optimal_mean_grasps"] > r["greedy_mean_grasps"] for r in records)
    return out


def _seconds(times) -> dict:
    s = {k: float(sum(t[k] for t in times)) for k in times[0]}
    s["optimal_over_greedy_plan"] = s["optimal_plan_s"] / s["greedy_plan_s"]
    s["optimal_over_greedy_plan_median_per_set"] = float(np.median([t["optimal_plan_s"] / t["greedy_plan_s"]
                                                                    for t in times]))
    return s


def main(quick: bool = False, n_sets: int | None = None, workers: int | None = 1, scheduler=None) -> dict:
    """Run the sets (``n_sets``, default 20, ``quick`` 6) and write the results files; returns the summary."""
    from paper_repro.benchlib import write_results

    n = n_sets if n_sets is not None else (6 if quick else 20)
    records, times = run(n, workers=workers, scheduler=scheduler)
    summary = summarise(records)
    # wall times (the only entry that differs between runs): totals over the sets, each trial timed in its process
    summary["seconds"] = _seconds(times)
    write_results("exp_plateaus", records, summary,
                  f"Plans over atom sets (planning.plateaus) for {n} random sets of 3-4 parts led by a sector, "
                  f"eps = {EPS}; *_length worst-case grasps, *_max_grasps and *_mean_grasps from the exact verifier, "
                  f"*_runs_ok of *_runs simulated runs ({PER_PART} per part, brute-force squeeze) reach the part.")
    return summary


def cli(argv=None) -> int:
    from paper_repro.benchlib import experiment_cli

    return experiment_cli("exp_plateaus", main, argv, count_help="random part sets (default 20, --quick 6)")


if __name__ == "__main__":
    from paper_repro import exp_plateaus  # trials pickle by module name, not __main__

    sys.exit(exp_plateaus.cli())
