"""Experiment: exact sigma-equivalent pairs and Section 4's conjecture on R_c(e).

Rao & Goldberg (Section 4, "Identifying sigma-equivalent parts") ask whether
sigma-equivalent parts that are not d-equivalent can be told apart, define
``R_2(e), R_3(e), ...`` and conjecture a constant c with ``R_c(e)`` non-empty.

This script builds exact pairs from two constructions of
:mod:`shapediam.recognition.sigma_pairs` (integer vertices, every check in rational
arithmetic), writes them to ``paper_repro/data/sigma_equivalent_pairs.json``,
and measures, exactly, the least c with ``R_c`` non-empty at every witnessing
pair, over the families with a growing number of inner generator directions.
It also records the two kinds of pairs no plan separates: d-equivalent ones
(a triangle and its centrally symmetric hexagon) and sigma-equivalent ones
with a constant sensor function (a square and a rhombus of the same height),
which are *not* d-equivalent.

``python -m paper_repro.exp_sigma_pairs [--check] [--quick] [--workers N | --scheduler
ADDRESS] [--out DIR]`` writes the data file and
``paper_repro/results/exp_sigma_pairs.json``; ``--check`` compares the
committed data file with what the code builds and exits 1 if they differ.
The exact checks of the pairs and of the sweep's part pairs are independent
trials, run through :func:`shapediam.parallel.run_trials` (in this process,
on local processes or on a Dask cluster) with the same bytes written in
every mode; ``--quick`` sweeps up to 2 inner directions instead of 3, and
``--out DIR`` writes ``DIR/data`` and ``DIR/results`` instead.
"""

from __future__ import annotations

import argparse
import itertools
import json
import os
import sys
from fractions import Fraction as F
from pathlib import Path

from shapediam.recognition.sigma_pairs import (
    asymmetric_twin,
    common_integer_scale,
    exact_d_equivalent,
    exact_gamma_equivalent_at,
    exact_sensor,
    exact_separation_depths,
    exact_sigma_witnesses,
    plateau_zonogon,
    rotate_rational,
)

HERE = Path(__file__).resolve().parent
DATA = HERE / "data" / "sigma_equivalent_pairs.json"
RESULTS = HERE / "results" / "exp_sigma_pairs.json"

#: Plateau families: (t_right, t_left, H, W) and the inner direction sets used.
FAMILIES = {
    "plateau-a": (F(1, 2), F(2), F(1), F(2, 3)),
    "plateau-b": (F(1, 2), F(3, 4), F(1), F(3, 2)),
}
INNER = {
    "plateau-a": [(), (F(2, 3),), (F(1),), (F(4, 3),), (F(3, 2),), (F(2, 3), F(1)), (F(1), F(3, 2)),
                  (F(2, 3), F(1), F(4, 3))],
    "plateau-b": [(), (F(2, 3),)],
}
#: Candidate inner directions for the complexity sweep of the conjecture.
SWEEP_INNER = (F(2, 3), F(4, 5), F(1), F(5, 4), F(3, 2))
#: eps is this fraction of the gap between the two stable-diameter levels.
EPS_FRACTION = 8


def _name(fam, inner, tag=""):
    s = ",".join(f"{t.numerator}/{t.denominator}" for t in inner) or "none"
    return f"{fam}[{s}]{tag}"


def _witness(SA, SB):
    """The witnessing pair at the two H steps (the value occurring once)."""
    for i, j in exact_sigma_witnesses(SA, SB):
        if SA.values.count(SA.values[i]) == 1:
            return i, j
    raise AssertionError("no witness at the distinguished step")


def _record(construction, name_a, pa, name_b, pb):
    A, B = common_integer_scale(pa, pb)
    SA, SB = exact_sensor(A), exact_sensor(B)
    i, j = _witness(SA, SB)
    levels = sorted(set(SA.diameters()))
    gap = min(b - a for a, b in zip(levels, levels[1:]))
    return {"parts": [{"name": name_a, "vertices": [list(p) for p in A]},
                      {"name": name_b, "vertices": [list(p) for p in B]}],
            "witnesses": [SA.stable_angles()[i], SB.stable_angles()[j]],
            "eps": gap / EPS_FRACTION,
            "construction": construction}


def build_pairs() -> list[dict]:
    """Every committed pair, in a fixed order."""
    out = []
    zono = {}
    for fam, (tr, tl, H, W) in FAMILIES.items():
        for inner in INNER[fam]:
            v = plateau_zonogon(tr, tl, inner, H, W)
            assert v is not None, (fam, inner)
            zono[(fam, inner)] = v
    # Construction 1: plateau zonogons differing only inside the W plateau.
    a = INNER["plateau-a"]
    plateau_pairs = [(a[0], a[1]), (a[0], a[3]), (a[1], a[2]), (a[2], a[4]), (a[3], a[5]), (a[1], a[6]),
                     (a[5], a[7])]
    for k, (x, y) in enumerate(plateau_pairs):
        vb = zono[("plateau-a", y)]
        tag = ""
        if k % 2 == 1:  # turn the second part: the witness is then not at 0 in its frame
            vb, tag = rotate_rational(vb, F(1, 3)), "@rot"
        out.append(_record("plateau", _name("plateau-a", x), zono[("plateau-a", x)], _name("plateau-a", y, tag), vb))
    b = INNER["plateau-b"]
    out.append(_record("plateau", _name("plateau-b", b[0]), zono[("plateau-b", b[0])],
                       _name("plateau-b", b[1]), zono[("plateau-b", b[1])]))
    # Construction 2: a polygon without a centre having a plateau zonogon's d,
    # against another plateau zonogon.
    twin_pairs = [(a[2], a[4], (0, 1, 3)), (a[1], a[0], (0, 1, 3)), (a[3], a[1], (0, 2, 3)), (a[5], a[2], (0, 1, 4)),
                  (a[7], a[6], (0, 2, 4))]
    for x, y, which in twin_pairs:
        tw = asymmetric_twin(zono[("plateau-a", x)], which)
        out.append(_record("asymmetric-twin", _name("twin-a", x), tw, _name("plateau-a", y), zono[("plateau-a", y)]))
    return out


def check_pair_exact(rec: dict) -> dict:
    """Exact checks of one record (its integer vertices): what the data file claims.

    Returns the witness indices, whether sigma-equivalent there, d-equivalent
    under some shift, Gamma-equivalent at the witness, and the least c with
    ``R_c`` non-empty at the witness (exact, noise-free).
    """
    A, B = (p["vertices"] for p in rec["parts"])
    SA, SB = exact_sensor(A), exact_sensor(B)
    ang_a, ang_b = SA.stable_angles(), SB.stable_angles()
    i = min(range(len(ang_a)), key=lambda k: abs(ang_a[k] - rec["witnesses"][0]))
    j = min(range(len(ang_b)), key=lambda k: abs(ang_b[k] - rec["witnesses"][1]))
    depth = exact_separation_depths(SA, SB)
    return {"i": i, "j": j, "sigma_equivalent": (i, j) in exact_sigma_witnesses(SA, SB),
            "d_equivalent": exact_d_equivalent(SA, SB),
            "gamma_equivalent": exact_gamma_equivalent_at(SA, SB, i, j),
            "depth": depth.get((i, j)), "steps": (SA.n_steps, SB.n_steps)}


def _sweep_sensors(max_inner: int) -> dict:
    """The exact sensors of the sweep's plateau-a parts with 0..max_inner inner directions, keyed by them."""
    tr, tl, H, W = FAMILIES["plateau-a"]
    sensors = {}
    for k in range(max_inner + 1):
        for inner in itertools.combinations([t for t in SWEEP_INNER if tr < t < tl], k):
            v = plateau_zonogon(tr, tl, inner, H, W)
            if v is None:
                continue
            S = exact_sensor(v)
            if S.n_steps == 3 + k:
                sensors[inner] = S
    return sensors


def _sweep_jobs(max_inner: int) -> list[tuple]:
    """``(k, sensor_a, sensor_b)`` for every pair the sweep measures, in its order (k, then pair)."""
    sensors = _sweep_sensors(max_inner)
    jobs = []
    for k in range(max_inner + 1):
        ks = [x for x in sensors if len(x) == k]
        for x, y in itertools.combinations(ks + [z for z in sensors if len(z) == k + 1], 2):
            if len(x) == k:
                jobs.append((k, sensors[x], sensors[y]))
    return jobs


def _sweep_pair(SA, SB) -> tuple[list[int], int]:
    """One pair of the sweep: the depths c at its separable witnesses, and how many witnesses are inseparable."""
    dep = exact_separation_depths(SA, SB)
    cs, insep = [], 0
    for w in exact_sigma_witnesses(SA, SB):
        if w in dep:
            cs.append(dep[w])
        else:
            insep += 1
    return cs, insep


def _sweep_rows(max_inner: int, jobs, results) -> list[dict]:
    rows = []
    for k in range(max_inner + 1):
        mine = [res for (kk, _, _), res in zip(jobs, results) if kk == k]
        cs = [c for res in mine for c in res[0]]
        insep = sum(res[1] for res in mine)
        rows.append({"inner_directions": k, "stable_orientations": 3 + k, "pairs": len(mine),
                     "witness_pairs": len(cs) + insep, "inseparable": insep,
                     "max_c": max(cs) if cs else None, "min_c": min(cs) if cs else None})
    return rows


def conjecture_sweep(max_inner: int = 3, workers: int | None = 1, scheduler=None) -> list[dict]:
    """Least c over every witnessing pair, for plateau pairs of growing complexity.

    For k = 0..max_inner inner directions on each side, all feasible inner
    sets from :data:`SWEEP_INNER` (family plateau-a's anchors) are built and
    every pair of them with the same k or k + 1 is measured exactly. Each
    pair is a trial of :func:`shapediam.parallel.run_trials` (``workers``
    local processes or a Dask ``scheduler``); the rows do not depend on which.
    """
    from shapediam.parallel import run_trials

    jobs = _sweep_jobs(max_inner)
    return _sweep_rows(max_inner, jobs, run_trials(_trial, [("sweep", a, b) for _, a, b in jobs],
                                                   workers=workers, scheduler=scheduler))


def _trial(job):
    """One independent exact computation: ``("check", record)`` or ``("sweep", sensor_a, sensor_b)``."""
    if job[0] == "check":
        return check_pair_exact(job[1])
    return _sweep_pair(job[1], job[2])


def counterexamples() -> dict:
    """Pairs no plan separates: d-equivalent, and sigma-equivalent with constant sigma."""
    tri = [(0, 0), (4, 0), (1, 3)]
    hexagon = [(a[0] - b[0], a[1] - b[1]) for a in tri for b in tri if a != b]
    from shapediam.geometry.polygon import convex_hull

    hexagon = [tuple(F(int(c)) / 2 for c in p) for p in convex_hull(hexagon).tolist()]
    square = [(0, 0), (5, 0), (5, 5), (0, 5)]
    rhombus = [(0, 0), (F(25, 4), 0), (10, 5), (F(15, 4), 5)]  # sides 25/4, height 5 both ways
    out = {}
    for name, (p, q) in {"triangle-hexagon": (tri, hexagon), "square-rhombus": (square, rhombus)}.items():
        SA, SB = exact_sensor(p), exact_sensor(q)
        wit = exact_sigma_witnesses(SA, SB)
        dep = exact_separation_depths(SA, SB)
        out[name] = {"parts": [[list(map(str, v)) for v in p], [list(map(str, v)) for v in q]],
                     "sigma_witnesses": len(wit), "d_equivalent": exact_d_equivalent(SA, SB),
                     "separable_witnesses": sum(1 for w in wit if w in dep)}
    return out


def summarise(pairs: list[dict], max_inner: int = 3, workers: int | None = 1, scheduler=None) -> dict:
    """The results file's content: the exact checks of ``pairs``, the sweep up to ``max_inner``, the counterexamples.

    The pairs' checks and the sweep's pairs run as one batch of trials
    (:func:`shapediam.parallel.run_trials`, results in trial order), so the
    summary is the same in this process, on ``workers`` local processes and
    on a Dask ``scheduler``.
    """
    from shapediam.parallel import run_trials

    sweep = _sweep_jobs(max_inner)
    results = run_trials(_trial, [("check", r) for r in pairs] + [("sweep", a, b) for _, a, b in sweep],
                         workers=workers, scheduler=scheduler)
    checks = results[:len(pairs)]
    return {"pairs": len(pairs),
            "constructions": sorted({r["construction"] for r in pairs}),
            "checks": [{"name": " / ".join(p["name"] for p in r["parts"]), **c, "steps": list(c["steps"])}
                       for r, c in zip(pairs, checks)],
            "sweep": _sweep_rows(max_inner, sweep, results[len(pairs):]),
            "never_separated": counterexamples()}


def _outputs() -> tuple[Path, Path]:
    """The data and results files: the committed ones, or under ``--out DIR`` (``SHAPEDIAM_RESULTS_DIR``)."""
    out = os.environ.get("SHAPEDIAM_RESULTS_DIR")
    if not out:
        return DATA, RESULTS
    out = Path(out)
    return out.parent / "data" / DATA.name, out / RESULTS.name


def main(argv=None) -> int:
    """``python -m paper_repro.exp_sigma_pairs``: 0, 1 (``--check`` found a difference) or 2 (bad option, cluster)."""
    from paper_repro.benchlib import OneLineParser, set_output_dir
    from shapediam.errors import ShapediamError
    from shapediam.parallel import parse_workers

    def workers(text):
        try:
            return parse_workers(text)
        except ShapediamError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None

    ap = OneLineParser(prog="python -m paper_repro.exp_sigma_pairs")
    ap.add_argument("--check", action="store_true", help="compare the committed data file with the construction")
    ap.add_argument("--quick", action="store_true", help="sweep up to 2 inner directions (default 3)")
    ap.add_argument("--workers", type=workers, default=None,
                    help="local processes (default: auto, the machine's cores)")
    ap.add_argument("--scheduler", default=None, help="Dask scheduler address, e.g. tcp://host:8786")
    ap.add_argument("--out", default=None, help="write data/ and results/ under DIR instead")
    a = ap.parse_args(sys.argv[1:] if argv is None else argv)
    set_output_dir(a.out)
    data, results = _outputs()
    pairs = build_pairs()
    doc = {"pairs": pairs}
    text = json.dumps(doc, indent=1) + "\n"
    if a.check:
        same = data.exists() and json.loads(data.read_text()) == doc
        print("data file matches" if same else "data file differs from the construction")
        return 0 if same else 1
    try:
        summary = summarise(pairs, max_inner=2 if a.quick else 3, workers=a.workers, scheduler=a.scheduler)
    except ShapediamError as exc:
        print(f"{ap.prog}: error: {exc}", file=sys.stderr)
        return 2
    data.parent.mkdir(parents=True, exist_ok=True)
    data.write_text(text)
    results.parent.mkdir(parents=True, exist_ok=True)
    results.write_text(json.dumps(summary, indent=1) + "\n")
    print(json.dumps({"pairs": len(pairs), "max_c": max(c["depth"] for c in summary["checks"]),
                      "sweep": summary["sweep"], "never_separated": summary["never_separated"]}, indent=1))
    return 0


if __name__ == "__main__":
    from paper_repro import exp_sigma_pairs  # trials pickle by module name, not __main__

    raise SystemExit(exp_sigma_pairs.main())
