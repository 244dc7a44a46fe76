"""The adaptive step against the uniform step on the same swimmer and finest spacing, in one
process: cells, seconds per step, seconds per cell-step, and the share of the adaptive step
spent in the composite solves (projection, viscous solves) and in regridding.

Usage::

    python benchmarks/bench_amr_step.py [--case eel2d-amr] [--uniform eel2d]
        [--resolution 256] [--warmup-time 0.5] [--steps 20] [--json]

Both runs start from rest and step to ``--warmup-time`` (the adaptive one regrids as it goes,
so its hierarchy holds the start of the wake), then ``--steps`` further steps are timed.  The
uniform run is the shipped uniform case at the same ``resolution`` (its finest spacing).
"""

from __future__ import annotations

import argparse
import cProfile
import io
import pstats
import sys
import time

from ib_solver.run.cases import CASES, get_case
from ib_solver.run.config import DEFAULTS, apply_overrides, merge
from ib_solver.run.simulation import Simulation
from kinematics.cli_output import emit

#: functions whose cumulative time is reported as a share of the adaptive step
SHARES = {"projection": "composite_mac.py:project", "viscous": "composite_face.py:solve",
          "regrid": "adaptive.py:regrid", "ib": "integrator.py:step"}


def _sim(case: str, resolution: float, t_end: float) -> Simulation:
    cfg = merge(DEFAULTS, get_case(case))
    cfg = apply_overrides(cfg, {"resolution": resolution, "time.t_end": t_end})
    return Simulation(cfg)


def measure(case: str, resolution: float, warmup: float, steps: int, profile: bool) -> dict:
    sim = _sim(case, resolution, 1e6)
    while sim.ib.t < warmup:
        sim.run(progress=False, max_steps=1)
    prof = cProfile.Profile() if profile else None
    t0 = time.perf_counter()
    if prof is not None:
        prof.enable()
    sim.run(progress=False, max_steps=steps)
    if prof is not None:
        prof.disable()
    wall = time.perf_counter() - t0
    cells = sim.hierarchy.cells_per_level()
    out = {"case": case, "resolution": resolution, "t": sim.ib.t, "steps": steps,
           "cells_per_level": cells, "cells": sum(cells), "s_per_step": wall / steps,
           "s_per_cell_step": wall / steps / sum(cells)}
    if prof is not None:
        s = io.StringIO()
        st = pstats.Stats(prof, stream=s)
        for name, key in SHARES.items():
            tot = sum(v[3] for k, v in st.stats.items() if f"{k[0].split('/')[-1]}:{k[2]}"
                      == key)
            out[f"share_{name}"] = tot / wall
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", default="eel2d-amr", choices=sorted(CASES))
    ap.add_argument("--uniform", default="eel2d", choices=sorted(CASES))
    ap.add_argument("--resolution", type=float, default=256.0)
    ap.add_argument("--warmup-time", type=float, default=0.5)
    ap.add_argument("--steps", type=int, default=20)
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args(argv)
    amr = measure(a.case, a.resolution, a.warmup_time, a.steps, profile=True)
    uni = measure(a.uniform, a.resolution, a.warmup_time, a.steps, profile=False)
    out = {"adaptive": amr, "uniform": uni,
           "step_ratio_uniform_over_adaptive": uni["s_per_step"] / amr["s_per_step"],
           "cell_step_ratio_adaptive_over_uniform": amr["s_per_cell_step"]
           / uni["s_per_cell_step"]}
    lines = []
    for name, r in (("adaptive", amr), ("uniform ", uni)):
        lines.append(f"{name} {r['case']} at {r['resolution']:g} per m, t = {r['t']:.3f}: "
                     f"{r['cells']} cells {r['cells_per_level']}, {r['s_per_step']:.4f} s/step, "
                     f"{r['s_per_cell_step'] * 1e9:.0f} ns per cell-step")
    lines.append("adaptive step shares: " + ", ".join(
        f"{k} {amr['share_' + k]:.0%}" for k in SHARES))
    lines.append(f"uniform / adaptive time per step: "
                 f"{out['step_ratio_uniform_over_adaptive']:.2f}; adaptive / uniform per "
                 f"cell-step: {out['cell_step_ratio_adaptive_over_uniform']:.2f}")
    emit(out, a.json, "\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
