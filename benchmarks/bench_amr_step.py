"""The adaptive step against the uniform step on the same swimmer and finest spacing, in one
process: cells, seconds per step, seconds per cell-step, regrids, and the share of the
adaptive time spent in the composite solves (projection, viscous solves) and in regridding.

Usage::

    python benchmarks/bench_amr_step.py [--case eel2d-amr] [--uniform eel2d]
        [--resolution 256] [--set body.gait=G1 ...] [--amr-set amr.levels=4 ...]
        [--warmup-time 0.5 | --restart DIR]
        [--steps 20] [--rounds 4] [--reuse-tolerance X | --no-reuse] [--json]

Smallest: ``--resolution 32 --warmup-time 0 --steps 2 --rounds 2``.

The adaptive run starts from rest and steps to ``--warmup-time`` (regridding as it goes, so
its hierarchy holds the start of the wake), or resumes from ``DIR/checkpoint.h5`` (a run of
``--case`` with the same ``--set`` settings; copied, not changed), so that a developed wake is
timed.  The uniform run is the shipped uniform case at the same ``resolution`` (its finest
spacing), timed from its fourth step (its cost per step does not depend on the flow).  Both
simulations are built first; then ``--steps`` further steps of each are timed, regrids
included, in ``--rounds`` blocks, the two runs' blocks interleaved (the order alternating
ABBA from round to round, ``timing.order``), and the seconds per step are the totals over
all blocks.  The shares come from ``--steps`` more adaptive steps under the profiler (not
timed).  ``--reuse-tolerance`` / ``--no-reuse`` replace the case's ``amr.reuse_tolerance``
for the timed steps (see :mod:`ib_solver.ib.adaptive`).  ``--set`` applies to both runs,
``--amr-set`` to the adaptive one only (e.g. a uniform case made adaptive: ``--case
eel2d-frame --uniform eel2d-frame --amr-set amr.levels=4 ...``).
"""

from __future__ import annotations

import argparse
import contextlib
import cProfile
import dataclasses
import io
import json
import pstats
import shutil
import sys
import tempfile
import time
from pathlib import Path

from timing import order

from ib_solver.run.cases import CASES, get_case
from ib_solver.run.config import DEFAULTS, apply_overrides, merge
from ib_solver.run.simulation import Simulation
from undulate_shared.cli import emit

#: functions whose cumulative time is reported as a share of the adaptive step
SHARES = {"projection": "composite_mac.py:project", "viscous": "composite_face.py:solve",
          "regrid": "adaptive.py:regrid", "ib": "integrator.py:step"}


def _config(case: str, resolution: float, sets: dict) -> dict:
    cfg = merge(DEFAULTS, get_case(case))
    return apply_overrides(cfg, {"resolution": resolution, "time.t_end": 1e6,
                                 "time.max_steps": None, **sets})


def _parse_sets(items) -> dict:
    out = {}
    for item in items:
        key, _, value = item.partition("=")
        try:
            out[key] = json.loads(value)
        except json.JSONDecodeError:
            out[key] = value
    return out


def prepare(stack, case: str, resolution: float, sets: dict, warmup: float = 0.0,
            restart=None, reuse="case") -> Simulation:
    """The simulation of ``case``, stepped past its first three steps and to ``warmup`` (or
    resumed from ``restart``); its temporary folder lives as long as ``stack``."""
    cfg = _config(case, resolution, sets)
    if restart is not None:
        tmp = stack.enter_context(tempfile.TemporaryDirectory())
        shutil.copy(Path(restart) / "checkpoint.h5", Path(tmp) / "checkpoint.h5")
        sim = Simulation(cfg, outdir=tmp, restart=True)
    else:
        sim = Simulation(cfg)
    if sim.adaptive is not None and reuse != "case":
        sim.adaptive.params = dataclasses.replace(sim.adaptive.params, reuse_tolerance=reuse)
    sim.run(progress=False, max_steps=3)
    while sim.ib.t < warmup:
        sim.run(progress=False, max_steps=1)
    return sim


def _regrids(sim) -> tuple[int, int]:
    return (sim.adaptive.regrids, sim.adaptive.reused) if sim.adaptive else (0, 0)


def time_interleaved(sims: dict, steps: int, rounds: int) -> dict:
    """Step every simulation of ``sims`` (name -> Simulation) ``steps`` times in ``rounds``
    blocks, the blocks of the runs interleaved (:func:`timing.order`).  Returns name ->
    {"wall_s": total, "s_per_step_rounds": [per block]}, with the regrids of the timed steps."""
    blocks = [steps // rounds + (k < steps % rounds) for k in range(rounds)]
    out = {name: {"wall_s": 0.0, "s_per_step_rounds": [], "regrids0": _regrids(sim)}
           for name, sim in sims.items()}
    for k, nb in enumerate(blocks):
        for name in order(sims, k):
            t0 = time.perf_counter()
            sims[name].run(progress=False, max_steps=nb)
            wall = time.perf_counter() - t0
            out[name]["wall_s"] += wall
            out[name]["s_per_step_rounds"].append(wall / nb)
    return out


def shares(sim, steps: int) -> dict:
    """Shares of :data:`SHARES` in ``steps`` more steps of ``sim`` under the profiler (the
    profiler slows them: not timed)."""
    prof = cProfile.Profile()
    t1 = time.perf_counter()
    prof.enable()
    sim.run(progress=False, max_steps=steps)
    prof.disable()
    prof_wall = time.perf_counter() - t1
    st = pstats.Stats(prof, stream=io.StringIO())
    out = {}
    for name, key in SHARES.items():
        tot = sum(v[3] for k, v in st.stats.items() if f"{k[0].split('/')[-1]}:{k[2]}" == key)
        out[f"share_{name}"] = tot / prof_wall
    return out


def summary(case: str, resolution: float, sim, steps: int, timed: dict) -> dict:
    cells = sim.hierarchy.cells_per_level()
    wall = timed["wall_s"]
    out = {"case": case, "resolution": resolution, "t": sim.ib.t, "steps": steps,
           "cells_per_level": cells, "cells": sum(cells), "s_per_step": wall / steps,
           "s_per_cell_step": wall / steps / sum(cells),
           "s_per_step_rounds": timed["s_per_step_rounds"]}
    if sim.adaptive is not None:
        r0 = timed["regrids0"]
        out["new_hierarchies"] = timed["regrids1"][0] - r0[0]
        out["hierarchies_reused"] = timed["regrids1"][1] - r0[1]
        out["reuse_tolerance"] = sim.adaptive.params.reuse_tolerance
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", default="eel2d-amr", choices=sorted(CASES))
    ap.add_argument("--uniform", default="eel2d", choices=sorted(CASES))
    ap.add_argument("--resolution", type=float, default=256.0)
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                    help="a setting of both runs (JSON value), as for python -m ib_solver run")
    ap.add_argument("--amr-set", action="append", default=[], metavar="NAME=VALUE",
                    help="a setting of the adaptive run only (after --set)")
    start = ap.add_mutually_exclusive_group()
    start.add_argument("--warmup-time", type=float, default=0.5)
    start.add_argument("--restart", default=None, metavar="DIR",
                       help="resume the adaptive run from DIR/checkpoint.h5")
    ap.add_argument("--steps", type=int, default=20)
    ap.add_argument("--rounds", type=int, default=4,
                    help="blocks the timed steps of each run are cut into, interleaved")
    reuse = ap.add_mutually_exclusive_group()
    reuse.add_argument("--reuse-tolerance", type=float, default=None)
    reuse.add_argument("--no-reuse", action="store_true")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args(argv)
    if a.steps < 1:
        ap.error(f"--steps must be >= 1, got {a.steps}")
    if not 1 <= a.rounds <= a.steps:
        ap.error(f"--rounds must be in [1, --steps], got {a.rounds}")
    sets = _parse_sets(a.set)
    amr_sets = {**sets, **_parse_sets(a.amr_set)}
    tol = None if a.no_reuse else (a.reuse_tolerance if a.reuse_tolerance is not None
                                   else "case")
    with contextlib.ExitStack() as stack:
        sims = {"adaptive": prepare(stack, a.case, a.resolution, amr_sets,
                                    warmup=0.0 if a.restart else a.warmup_time,
                                    restart=a.restart, reuse=tol),
                "uniform": prepare(stack, a.uniform, a.resolution, sets)}
        timed = time_interleaved(sims, a.steps, a.rounds)
        for name, sim in sims.items():
            timed[name]["regrids1"] = _regrids(sim)
        prof = shares(sims["adaptive"], a.steps)
        amr = {**summary(a.case, a.resolution, sims["adaptive"], a.steps, timed["adaptive"]),
               **prof}
        uni = summary(a.uniform, a.resolution, sims["uniform"], a.steps, timed["uniform"])
    out = {"adaptive": amr, "uniform": uni, "rounds": a.rounds,
           "step_ratio_uniform_over_adaptive": uni["s_per_step"] / amr["s_per_step"],
           "cell_step_ratio_adaptive_over_uniform": amr["s_per_cell_step"]
           / uni["s_per_cell_step"]}
    lines = []
    for name, r in (("adaptive", amr), ("uniform ", uni)):
        lines.append(f"{name} {r['case']} at {r['resolution']:g} per m, t = {r['t']:.3f}: "
                     f"{r['cells']} cells {r['cells_per_level']}, {r['s_per_step']:.4f} s/step, "
                     f"{r['s_per_cell_step'] * 1e9:.0f} ns per cell-step")
    lines.append(f"adaptive: {amr['new_hierarchies']} new hierarchies, "
                 f"{amr['hierarchies_reused']} kept (reuse tolerance {amr['reuse_tolerance']})")
    lines.append("adaptive step shares: " + ", ".join(
        f"{k} {amr['share_' + k]:.0%}" for k in SHARES))
    lines.append(f"uniform / adaptive time per step: "
                 f"{out['step_ratio_uniform_over_adaptive']:.2f}; adaptive / uniform per "
                 f"cell-step: {out['cell_step_ratio_adaptive_over_uniform']:.2f}")
    emit(out, a.json, "\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
