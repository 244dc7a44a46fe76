"""Command line: ``python -m ib_solver run (--config case.yaml | --case NAME) [--set k=v ...]``.

``--init-from CKPT`` starts from another resolution's state (:mod:`ib_solver.run.sequencing`).
``--json`` prints exactly one JSON object (the run summary, or ``{"error": ...}``)
on stdout; the progress bar goes to stderr.  ``python -m ib_solver cases``
lists the shipped cases.  ``python -m ib_solver periods FILE`` prints body 0's
mean velocity over each full tail-beat period recorded in a run file (a
checkpoint, a kept state or final state, or ``diagnostics.h5``), to follow a
long run or read a sequenced one.  Exit status 0 on success, 2 on a refused
configuration or file, 3 when the run blew up.
"""

from __future__ import annotations

import argparse
import sys

from undulate_shared.cli import emit, fail
from undulate_shared.validation import ParameterError


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m ib_solver", description=__doc__)
    sub = ap.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="run a case")
    src = r.add_mutually_exclusive_group(required=True)
    src.add_argument("--config", help="YAML case file (sections of ib_solver.run.config)")
    src.add_argument("--case", help="a shipped case name (see `cases`)")
    r.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                   help="override a (dotted) key, e.g. resolution=32 or time.t_end=5")
    r.add_argument("--out", default=None, help="output folder (default: no files)")
    r.add_argument("--restart", action="store_true",
                   help="resume from OUT/checkpoint.h5 when it exists")
    r.add_argument("--init-from", default=None, metavar="CHECKPOINT",
                   help="start from the state of the same run at another resolution "
                        "(a checkpoint.h5 or final_state.h5; periodic domains only; on the "
                        "adaptive grid, a run with fewer levels: the new run adds levels)")
    r.add_argument("--json", action="store_true", help="one JSON object on stdout")
    c = sub.add_parser("cases", help="list shipped cases")
    c.add_argument("--json", action="store_true")
    pr = sub.add_parser("periods", help="per-period mean velocity of body 0 in a run file")
    pr.add_argument("file", help="checkpoint.h5, state_t<time>.h5, final_state.h5 or "
                                 "diagnostics.h5")
    pr.add_argument("--period", type=float, default=None, metavar="T",
                    help="s (default: 1 / body.tail_beat_frequency of the run)")
    pr.add_argument("--json", action="store_true", help="one JSON object on stdout")
    args = ap.parse_args(argv)
    if args.command == "periods":
        return _periods(args)

    from ib_solver.run import io
    from ib_solver.run.cases import CASES, get_case
    from ib_solver.run.config import DEFAULTS, apply_set, merge

    if args.command == "cases":
        emit({"cases": sorted(CASES)}, args.json, text="\n".join(sorted(CASES)))
        return 0
    try:
        over = io.read_yaml(args.config) if args.config else get_case(args.case)
        cfg = merge(DEFAULTS, over)
        for a in args.set:
            cfg = apply_set(cfg, a)
        from ib_solver.fluid.timestep import SimulationBlowUp
        from ib_solver.run.simulation import Simulation

        sim = Simulation(cfg, outdir=args.out, restart=args.restart, init_from=args.init_from)
    except (ParameterError, FileNotFoundError, ValueError) as e:
        return fail(str(e), args.json)
    try:
        summary = sim.run(progress=True)
    except SimulationBlowUp as e:
        return fail(str(e), args.json, code=3)
    emit(summary, args.json)
    return 0


def _periods(args) -> int:
    from ib_solver.run import io
    from ib_solver.run.summaries import period_velocities
    from undulate_shared.validation import require_positive

    try:
        series, cfg = io.read_history(args.file)
        T = args.period
        if T is None:
            T = 1.0 / float(cfg.get("body", {}).get("tail_beat_frequency", 1.0))
        T = require_positive("--period", T)
        if "b0_V" not in series:
            raise ValueError(f"{args.file} records no body")
    except (OSError, ValueError, ParameterError) as e:
        return fail(str(e), args.json)
    t = series["t"]
    rows = period_velocities(t, series["b0_V"], T)
    out = {"file": str(args.file), "resolution": cfg.get("resolution"), "period": T,
           "t_first": float(t[0]), "t_last": float(t[-1]), "steps": int(t.size - 1),
           "periods": rows}
    lines = [f"{args.file}: resolution {cfg.get('resolution')}, t = {t[0]:.4g} to {t[-1]:.4g} "
             f"({t.size - 1} steps), period {T:g} s",
             "period  t0      t1      |mean V| (m/s)  mean V"]
    lines += [f"{r['period']:6d}  {r['t0']:<6.4g}  {r['t1']:<6.4g}  {r['speed']:<14.6f}  "
              + " ".join(f"{v:+.6f}" for v in r["V"]) for r in rows]
    if not rows:
        lines.append("(no full period recorded yet)")
    emit(out, args.json, text="\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
