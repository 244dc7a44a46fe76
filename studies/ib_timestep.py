"""Time-step study of the immersed-body solver at a fixed grid.

Usage::

    python studies/ib_timestep.py CASE DT_MAX [DT_MAX ...] [--set k=v ...] [--json]

Runs the shipped case ``CASE`` (see ``python -m ib_solver cases``) once for each
``time.dt_max`` (s), everything else equal, and prints the case's summary
numbers (Morison coefficients, drag, swimming speed, ...), the mean step each
run took (the CFL step where it is shorter than ``dt_max``), and between
successive runs the change of each number and of the final velocity field (rms
and max over the faces, lab frame), with the observed order: the ``p`` of an
error ``C dt^p`` that fits two successive changes
(:func:`ib_solver.run.timestep_study.observed_order`, where the run loop and the differences
live too).
List the steps from the largest down; a step above the CFL step gives the same
run as the default.  With
``--json`` it prints one JSON object ``{"case", "rows", "differences"}``.

This measures what a step at a fixed grid does to the results, which a grid
study with the step tied to the grid (CFL) cannot separate from the grid.  For
example (``VALIDATION.md``, "The time step at a fixed grid")::

    python studies/ib_timestep.py oscillating-cylinder 1 0.0095 0.00475 0.002375 \
        --set fluid.workers=1
"""

from __future__ import annotations

import argparse
import itertools
import time

import numpy as np

from ib_solver.run.cases import CASES, get_case
from ib_solver.run.config import DEFAULTS, apply_set, merge
from ib_solver.run.simulation import Simulation
from ib_solver.run.timestep_study import KEYS, differences, run_measuring_slip
from undulate_shared.cli import emit
from undulate_shared.validation import ParameterError


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("case", choices=sorted(CASES))
    ap.add_argument("dt_max", nargs="+", type=float, help="time.dt_max values (s), > 0")
    ap.add_argument("--set", action="append", default=[], help="override, name=value")
    ap.add_argument("--json", action="store_true", help="print one JSON object at the end")
    a = ap.parse_args()
    if min(a.dt_max) <= 0:
        ap.error(f"dt_max must be > 0 (got {min(a.dt_max)})")
    if any(x <= y for x, y in itertools.pairwise(a.dt_max)):
        ap.error(f"dt_max must be listed from the largest down, got {a.dt_max}")
    cfgs = []
    for dt in a.dt_max:
        cfg = merge(DEFAULTS, get_case(a.case))
        for s in a.set:
            cfg = apply_set(cfg, s)
        cfg = apply_set(cfg, f"time.dt_max={dt!r}")
        try:
            Simulation(cfg)  # raises on a bad configuration, before any run starts
        except ParameterError as e:
            ap.error(str(e))
        cfgs.append((dt, cfg))
    rows, fields = [], []
    for dt, cfg in cfgs:
        t0 = time.perf_counter()
        sim = Simulation(cfg)
        slip = run_measuring_slip(sim)
        s = sim.summary()
        wall = time.perf_counter() - t0
        t_end = float(cfg["time"]["t_end"])
        row = {"dt_max": dt, "steps": s["steps"], "dt_mean": t_end / s["steps"], "wall_s": wall,
               "slip_rms": slip,
               **{k: s[k] for k in KEYS if isinstance(s.get(k), float)}}
        rows.append(row)
        fields.append([np.asarray(c) + w for c, w in zip(sim.velocity(), sim.ib.W, strict=True)])
        if not a.json:
            vals = ", ".join(f"{k} {row[k]:.5g}" for k in KEYS if k in row)
            print(f"{a.case} dt_max {dt:g}: {row['steps']} steps (mean dt {row['dt_mean']:.4g}), "
                  f"{vals}, {wall:.0f} s", flush=True)
    diffs = differences(rows, fields)
    if a.json:
        emit({"case": a.case, "sets": a.set, "rows": rows, "differences": diffs}, True)
        return
    for d in diffs:
        vals = ", ".join(f"{k} {v:.3g}" for k, v in d.items() if isinstance(v, float)
                         and k not in ("from_dt", "to_dt"))
        orders = d.get("order", {})
        ords = ", ".join(f"{k} {v:.2f}" for k, v in orders.items() if v is not None)
        print(f"change {d['from_dt']:.4g} -> {d['to_dt']:.4g}: {vals}"
              + (f"; observed order {ords}" if ords else ""))


if __name__ == "__main__":
    main()
