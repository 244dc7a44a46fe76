"""Validation runs of the immersed-body solver with grid-convergence tables.

Usage::

    python studies/ib_validation.py CASE RES [RES ...] [--set k=v ...] [--out FILE]
        [--workdir DIR] [--json]

Runs the shipped case ``CASE`` (see ``python -m ib_solver cases``) at each
resolution (cells per unit length), prints one line per run with the summary
numbers and their distance from the reference band, and appends the rows as
JSON lines to ``--out`` as each run ends.  With ``--json`` it prints one JSON
object ``{"case", "rows": [...]}`` at the end instead.  Expensive: minutes to
hours on 2 cores depending on the case.  With ``--workdir`` each run writes its
files to ``DIR/<case>-<res>`` and resumes from the checkpoint it finds there
(set ``output.checkpoint_interval`` to make one), or reuses the summary of a
finished run of the same configuration, so an interrupted study is continued by
running the same command again.  For example, the eel's
grid-convergence study in the following frame (``VALIDATION.md``)::

    python studies/ib_validation.py eel2d-frame 128 192 256 384 \
        --set body.gait=G1 --set fluid.workers=1 --set output.checkpoint_interval=1 \
        --workdir runs/G1 --out runs/G1.jsonl
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

from ib_solver.run.cases import CASES, compare, get_case
from ib_solver.run.config import DEFAULTS, apply_set, merge
from ib_solver.run.simulation import Simulation
from undulate_shared.cli import emit
from undulate_shared.validation import ParameterError


def _finished(outdir, cfg):
    """The summary of a finished run of exactly ``cfg`` in ``outdir``, else None."""
    if outdir is None or not (outdir / "summary.json").exists():
        return None
    try:
        same = json.loads((outdir / "config.json").read_text()) == json.loads(
            json.dumps(cfg, sort_keys=True))
    except (OSError, ValueError):
        return None
    return json.loads((outdir / "summary.json").read_text()) if same else None


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("case", choices=sorted(CASES))
    ap.add_argument("res", nargs="+", type=float, help="cells per unit length, > 0")
    ap.add_argument("--set", action="append", default=[], help="override, name=value")
    ap.add_argument("--out", default=None, help="append each run's row here (JSON lines)")
    ap.add_argument("--workdir", default=None,
                    help="write each run to DIR/<case>-<res> and resume from its checkpoint")
    ap.add_argument("--json", action="store_true", help="print one JSON object at the end")
    a = ap.parse_args()
    if min(a.res) <= 0:
        ap.error(f"res must be > 0 (got {min(a.res)})")
    # every configuration is validated before the first (long) run starts
    cfgs = []
    for r in a.res:
        cfg = merge(DEFAULTS, get_case(a.case))
        cfg = apply_set(cfg, f"resolution={r}")
        for s in a.set:
            cfg = apply_set(cfg, s)
        try:
            Simulation(cfg)  # raises on a bad configuration
        except ParameterError as e:
            ap.error(str(e))
        cfgs.append((r, cfg))
    rows = []
    for r, cfg in cfgs:
        t0 = time.perf_counter()
        outdir = None if a.workdir is None else Path(a.workdir) / f"{a.case}-{r:g}"
        s = _finished(outdir, cfg)
        reused = s is not None
        if not reused:
            if outdir is not None:
                outdir.mkdir(parents=True, exist_ok=True)
                (outdir / "config.json").write_text(json.dumps(cfg, sort_keys=True))
            s = Simulation(cfg, outdir=outdir, restart=outdir is not None).run(progress=False)
        wall = time.perf_counter() - t0
        keys = [k for k in ("Cd", "Cl_amplitude", "St", "recirculation_length", "Cd_morison",
                            "Ci_morison", "U_over_Uw", "U_over_Uw_periods", "Cl_mean") if k in s]
        row = {"case": a.case, "resolution": r, "grid": s["grid"], "steps": s["steps"],
               "wall_s": wall, "reused": reused, **{k: s[k] for k in keys}, "sets": a.set}
        cmp = compare({"case": a.case, **s})
        row["rel_err"] = {c["quantity"]: c["rel_error"] for c in cmp if c["reference"] is not None}
        row["band_err"] = {c["quantity"]: c["band_error"] for c in cmp if c["reference"] is not None}
        rows.append(row)
        if not a.json:
            vals = ", ".join(f"{k} {row[k]:.4g}" for k in keys if isinstance(row[k], float))
            errs = ", ".join(f"{k} {100 * v:+.1f} %" for k, v in row["band_err"].items()
                             if isinstance(v, float))
            print(f"{a.case} at {r:g} cells/unit {row['grid']}: {vals}; vs band: {errs}; "
                  f"{row['steps']} steps, " + ("reused" if reused else f"{wall:.0f} s"), flush=True)
        if a.out:
            with open(a.out, "a") as fh:
                fh.write(json.dumps(row) + "\n")
    if a.json:
        emit({"case": a.case, "rows": rows}, True)


if __name__ == "__main__":
    main()
