"""What the viscous time-step limit does: a shipped case run with ``fluid.viscous_number`` at
its default (1) and without it (null), in one process, one after the other.

Usage::

    python studies/viscous_limit.py --case cylinder-re20 --set resolution=32 [--json]

Prints per run the steps, wall time and the case's summary quantities (those compared with
the literature, :data:`ib_solver.run.cases.QUANTITIES`), then the ratio of the wall times and
the relative change of each quantity.  Crank–Nicolson is stable without the limit; at
``viscous_number = 1`` it damps the grid-scale mode completely, beyond it that mode
alternates in sign (:mod:`ib_solver.fluid.timestep`).  The limit binds only where
``rho h^2 / (2 dim mu)`` is below the convective step, i.e. at low Reynolds numbers on fine
grids.  The wall times are of one run each, one after the other: the step counts, not their
ratio, are the measure of cost here (a speed claim needs a benchmark in ``benchmarks/``).
"""

from __future__ import annotations

import argparse
import sys
import time

from ib_solver.run.cases import CASES, QUANTITIES, get_case
from ib_solver.run.config import DEFAULTS, apply_set, merge
from ib_solver.run.simulation import Simulation
from undulate_shared.cli import emit


def run(case: str, sets: list[str], viscous_number) -> dict:
    cfg = merge(DEFAULTS, get_case(case))
    for a in sets:
        cfg = apply_set(cfg, a)
    cfg["fluid"]["viscous_number"] = viscous_number
    sim = Simulation(cfg)
    t0 = time.perf_counter()
    s = sim.run(progress=False)
    wall = time.perf_counter() - t0
    fl, h = sim.cfg["fluid"], sim.grid.dx
    visc = fl["rho"] * h * h / (2 * sim.dim * fl["mu"]) if fl["mu"] > 0 else float("inf")
    return {"viscous_number": viscous_number, "steps": s["steps"], "wall_s": wall,
            "viscous_dt": visc, "mean_dt": s["t_end"] / s["steps"],
            **{q: s[q] for q in QUANTITIES if q in s}}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", required=True, choices=sorted(CASES))
    ap.add_argument("--set", action="append", default=[], metavar="NAME=VALUE")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args(argv)
    with_limit, without = run(a.case, a.set, 1.0), run(a.case, a.set, None)
    change = {q: (without[q] - with_limit[q]) / abs(with_limit[q])
              for q in QUANTITIES if q in with_limit and with_limit[q]}
    out = {"case": a.case, "set": a.set, "with_limit": with_limit, "without_limit": without,
           "wall_ratio_without_over_with": without["wall_s"] / with_limit["wall_s"],
           "steps_ratio_without_over_with": without["steps"] / with_limit["steps"],
           "relative_change": change}
    lines = [f"{a.case} {' '.join(a.set)}: viscous limit dt = {with_limit['viscous_dt']:.4g} s"]
    for name, r in (("viscous_number 1   ", with_limit), ("no viscous limit   ", without)):
        qs = ", ".join(f"{q} {r[q]:.5g}" for q in QUANTITIES if q in r)
        lines.append(f"{name}: {r['steps']} steps (mean dt {r['mean_dt']:.4g} s), "
                     f"{r['wall_s']:.1f} s; {qs}")
    lines.append(f"without / with: steps {out['steps_ratio_without_over_with']:.3f}, wall "
                 f"{out['wall_ratio_without_over_with']:.3f}; change "
                 + ", ".join(f"{q} {v:+.2e}" for q, v in change.items()))
    emit(out, a.json, text="\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
