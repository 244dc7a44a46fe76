"""Validation runs of the immersed-body solver with grid-convergence tables.

Usage::

    python benchmarks/bench_ib_validation.py CASE RES [RES ...] [--set k=v ...] [--out FILE]

Runs the shipped case ``CASE`` (see ``python -m ib_solver cases``) at each
resolution (cells per unit length), prints one line per run with the summary
numbers and the reference values, and appends the rows as JSON lines to
``--out``.  Expensive: minutes to hours on 2 cores depending on the case.
"""

from __future__ import annotations

import argparse
import json
import time

from ib_solver.cases import compare, get_case
from ib_solver.config import DEFAULTS, apply_set, merge
from ib_solver.simulation import Simulation


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("case")
    ap.add_argument("res", nargs="+", type=float)
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    for r in a.res:
        cfg = merge(DEFAULTS, get_case(a.case))
        cfg = apply_set(cfg, f"resolution={r}")
        for s in a.set:
            cfg = apply_set(cfg, s)
        t0 = time.perf_counter()
        s = Simulation(cfg).run(progress=False)
        wall = time.perf_counter() - t0
        keys = [k for k in ("Cd", "Cl_amplitude", "St", "recirculation_length", "Cd_morison",
                            "Ci_morison", "U_over_Uw", "U_over_Uw_periods", "Cl_mean") if k in s]
        row = {"case": a.case, "resolution": r, "grid": s["grid"], "steps": s["steps"],
               "wall_s": wall, **{k: s[k] for k in keys}, "sets": a.set}
        cmp = compare({"case": a.case, **s})
        row["rel_err"] = {c["quantity"]: c["rel_error"] for c in cmp if c["reference"] is not None}
        row["band_err"] = {c["quantity"]: c["band_error"] for c in cmp if c["reference"] is not None}
        print(json.dumps(row), flush=True)
        if a.out:
            with open(a.out, "a") as fh:
                fh.write(json.dumps(row) + "\n")


if __name__ == "__main__":
    main()
