"""The composite Poisson solver's settings on the 3D eel's adaptive grid: the defaults
before 2026-12-20, of 2026-12-20 and since 2026-12-21 in one process, timed over the same
steps, with the ratios.

Usage::

    python benchmarks/bench_composite_poisson.py [--resolution 64] [--warmup-time 0.1]
        [--steps 20] [--rounds 4] [--json]

Smallest: ``--resolution 32 --warmup-time 0 --steps 3 --rounds 3``.

The eel (``eel3d-amr``, gait G0; finest ``L/resolution``, coarsest ``L/4``: ratios 4, 2
at L/32, 4, 4 at L/64, 4, 4, 2 at L/128) steps from rest to ``--warmup-time`` and is
checkpointed; each setting then resumes from that checkpoint (its own simulation, built
under its setting) and is timed over the same ``--steps`` steps (regrids included, so the
factorisations of new hierarchies count), cut into ``--rounds`` blocks; the settings'
blocks are interleaved, the order rotated from round to round (``timing.order``), the
module defaults switched to the setting's for each block (solvers built in a block, at a
regrid, take them):

* ``before``: 2 smoothing sweeps per level and leg, coarse–fine ghosts refreshed before
  every sweep, the operator factorised (SuperLU) up to 40 000 unknowns in 3D (the defaults
  until 2026-12-20);
* ``4 once``: 4 sweeps, the coarse–fine ghosts interpolated once per smoothing, GMRES on
  the assembled matrix in 3D (the defaults of 2026-12-20);
* ``after``: the defaults now (:data:`ib_solver.fluid.composite.SMOOTH` 6 sweeps,
  :data:`~ib_solver.fluid.composite.GHOST_REFRESH` before every sweep,
  :data:`~ib_solver.fluid.composite.DIRECT_LIMIT`: no factorisation in 3D).

Reported per setting: seconds per step (wall and CPU of this process: on a shared machine
the CPU time is the steadier measure), the projection's GMRES iterations in the last step, new
and kept hierarchies; the ratios ``before / after`` and ``4 once / after`` of the time per step.
"""

from __future__ import annotations

import argparse
import contextlib
import shutil
import sys
import tempfile
import time
from pathlib import Path

from timing import order

import ib_solver.fluid.composite as composite
from ib_solver.run import checkpoint
from ib_solver.run.cases import get_case
from ib_solver.run.config import DEFAULTS, apply_overrides, merge
from ib_solver.run.simulation import Simulation
from undulate_shared.cli import emit

SETTINGS = {"before": {"smooth": 2, "direct_limit": {2: 400_000, 3: 40_000},
                       "ghost_refresh": "sweep"},
            "4 once": {"smooth": 4, "direct_limit": {2: 400_000, 3: 0},
                       "ghost_refresh": "once"},
            "after": {"smooth": composite.SMOOTH, "direct_limit": dict(composite.DIRECT_LIMIT),
                      "ghost_refresh": composite.GHOST_REFRESH}}
RATIOS = {32: [4, 2], 64: [4, 4], 128: [4, 4, 2]}


def _config(resolution: float) -> dict:
    ratios = RATIOS[int(resolution)]
    cfg = merge(DEFAULTS, get_case("eel3d-amr"))
    return apply_overrides(cfg, {"resolution": resolution, "amr.levels": len(ratios) + 1,
                                 "amr.ratios": ratios,
                                 "amr.vorticity_thresholds": [2.0] * len(ratios),
                                 "time.t_end": 1e6, "time.max_steps": None, "output.checkpoint_interval": 1e6,
                                 "output.field_interval": 0, "output.points_interval": 0})


@contextlib.contextmanager
def setting(name: str):
    """Within the block, the module defaults of :mod:`ib_solver.fluid.composite` are those of
    :data:`SETTINGS` ``[name]`` (restored on exit)."""
    s = SETTINGS[name]
    saved = composite.SMOOTH, dict(composite.DIRECT_LIMIT), composite.GHOST_REFRESH
    composite.SMOOTH, composite.DIRECT_LIMIT = s["smooth"], dict(s["direct_limit"])
    composite.GHOST_REFRESH = s["ghost_refresh"]
    try:
        yield
    finally:
        composite.SMOOTH, composite.DIRECT_LIMIT, composite.GHOST_REFRESH = saved


def measure(cfg: dict, start: Path, steps: int, rounds: int) -> dict:
    """Every setting resumed from ``start/checkpoint.h5`` and timed over ``steps`` steps in
    ``rounds`` interleaved blocks; name -> its numbers."""
    blocks = [steps // rounds + (k < steps % rounds) for k in range(rounds)]
    with contextlib.ExitStack() as stack:
        sims, acc = {}, {}
        for name in SETTINGS:
            tmp = stack.enter_context(tempfile.TemporaryDirectory())
            shutil.copy(start / "checkpoint.h5", Path(tmp) / "checkpoint.h5")
            with setting(name):
                sims[name] = Simulation(cfg, outdir=tmp, restart=True)
            acc[name] = {"wall": 0.0, "cpu": 0.0, "r0": (sims[name].adaptive.regrids,
                                                         sims[name].adaptive.reused)}
        for k, nb in enumerate(blocks):
            for name in order(SETTINGS, k):
                with setting(name):
                    t0, c0 = time.perf_counter(), time.process_time()
                    sims[name].run(progress=False, max_steps=nb)
                    acc[name]["wall"] += time.perf_counter() - t0
                    acc[name]["cpu"] += time.process_time() - c0
    out = {}
    for name, sim in sims.items():
        r0 = acc[name]["r0"]
        out[name] = {"s_per_step": acc[name]["wall"] / steps,
                     "cpu_s_per_step": acc[name]["cpu"] / steps,
                     "projection_iterations_last": sim.fluid.last_info.get(
                         "projection_iterations", 0),
                     "new_hierarchies": sim.adaptive.regrids - r0[0],
                     "hierarchies_kept": sim.adaptive.reused - r0[1], "t": sim.ib.t,
                     "cells_per_level": sim.hierarchy.cells_per_level()}
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--resolution", type=float, default=64.0, choices=(32.0, 64.0, 128.0))
    ap.add_argument("--warmup-time", type=float, default=0.1)
    ap.add_argument("--steps", type=int, default=20)
    ap.add_argument("--rounds", type=int, default=4,
                    help="blocks the timed steps are cut into, interleaved across the settings")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args(argv)
    if a.steps < 1:
        ap.error(f"--steps must be >= 1, got {a.steps}")
    if not 1 <= a.rounds <= a.steps:
        ap.error(f"--rounds must be in [1, --steps], got {a.rounds}")
    if not 0.0 <= a.warmup_time <= 6.0:
        ap.error(f"--warmup-time must be in [0, 6], got {a.warmup_time}")
    cfg = _config(a.resolution)
    with tempfile.TemporaryDirectory() as tmp:
        sim = Simulation(cfg, outdir=tmp)
        while sim.ib.t < a.warmup_time:
            sim.run(progress=False, max_steps=5)
        checkpoint.save(sim, Path(tmp) / "checkpoint.h5")
        out = {"resolution": a.resolution, "t_start": sim.ib.t, "steps": a.steps,
               "rounds": a.rounds, **measure(cfg, Path(tmp), a.steps, a.rounds)}
    for key in ("s_per_step", "cpu_s_per_step"):
        for name in ("before", "4 once"):
            out[f"ratio_{name.replace(' ', '_')}_over_after_{key}"] = (
                out[name][key] / out["after"][key])
    lines = [f"3D eel, finest L/{a.resolution:g}, {a.steps} steps from t = {out['t_start']:.3f}"]
    for name in SETTINGS:
        r = out[name]
        lines.append(f"{name:8s} {r['s_per_step']:.4f} s/step ({r['cpu_s_per_step']:.4f} CPU-s), "
                     f"{r['projection_iterations_last']}"
                     f" projection iterations in the last step, {r['new_hierarchies']} new / "
                     f"{r['hierarchies_kept']} kept hierarchies, cells {r['cells_per_level']}")
    for key, what in (("s_per_step", "wall"), ("cpu_s_per_step", "CPU")):
        lines.append(f"{what} time per step, before / after: "
                     f"{out[f'ratio_before_over_after_{key}']:.2f}; 4 once / after: "
                     f"{out[f'ratio_4_once_over_after_{key}']:.2f}")
    emit(out, a.json, "\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
