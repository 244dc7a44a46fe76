"""CPU time of the comparison's reduced runs (``comparison.reduced.run_reduced``), before/after.

Per gait, in one process, with the ``comparison.reduced`` block of ``config/config.yaml``
(or ``--config``):

* baseline (the code before the curvature law ran compiled): the march only
  (``periodic: false``) with SciPy's Radau -- ``reduced_model.simulate.compiled_tables``
  is patched to return None for the curvature law, which is what it did then;
* candidate: the working tree -- the compiled march, then the periodic orbit from its
  last state (``periodic: true``).

Prints CPU seconds (``time.process_time``) and wall seconds per gait, the ratios, the
marched and periodic U/(L f) and their relative difference, the periodic residual and the
largest Floquet |multiplier|.  G2 and Gglobal come from an ``optimise.json``
(``--results``); without one only G0 and G1 run.

    python benchmarks/bench_comparison_reduced.py [--results optimise.json] [--gaits G0 G1]
        [--skip-baseline] [--json]
"""

import argparse
import dataclasses
import os
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import yaml  # noqa: E402

from kinematics.cli_output import emit  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def _timed(fn):
    c0, w0 = time.process_time(), time.perf_counter()
    out = fn()
    return out, time.process_time() - c0, time.perf_counter() - w0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default=str(ROOT / "config" / "config.yaml"))
    ap.add_argument("--results", default=None, help="optimise.json for G2 and Gglobal")
    ap.add_argument("--gaits", nargs="+", default=None)
    ap.add_argument("--skip-baseline", action="store_true")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args(argv)

    import reduced_model.simulate as sim
    from comparison.config import ComparisonConfig
    from comparison.reduced import run_reduced
    from kinematics.gaits import resolve
    from reduced_model.actuation import CurvatureLawActuation

    cfg = yaml.safe_load(Path(a.config).read_text())
    st = ComparisonConfig.from_dict(cfg.get("comparison")).reduced
    names = a.gaits or (["G0", "G1", "G2", "Gglobal"] if a.results else ["G0", "G1"])
    gaits = {n: resolve(n, results=a.results) for n in names}

    orig = sim.compiled_tables

    def scipy_for_the_law(params, model, actuation, external_flow=None):
        if isinstance(actuation, CurvatureLawActuation):
            return None
        return orig(params, model, actuation, external_flow)

    # compile / load the Numba caches outside the timings
    small = dataclasses.replace(st, N=8, periods=2, max_periods=2, samples_per_period=16)
    run_reduced(gaits[names[0]], small, progress=False)

    rows = []
    for n, g in gaits.items():
        row = {"gait": n}
        if not a.skip_baseline:
            sim.compiled_tables = scipy_for_the_law
            try:
                b, cb, wb = _timed(lambda g=g: run_reduced(
                    g, dataclasses.replace(st, periodic=False), progress=False))
            finally:
                sim.compiled_tables = orig
            row.update(base_cpu_s=cb, base_wall_s=wb, base_U=b["U_mean"],
                       base_periods=b["periods_run"])
        c, cc, wc = _timed(lambda g=g: run_reduced(g, dataclasses.replace(st, periodic=True),
                                                   progress=False))
        row.update(cand_cpu_s=cc, cand_wall_s=wc, periodic_cpu_share_wall_s=c.get(
            "periodic_wall_s", float("nan")), periods_marched=c["periods_run"],
            settled=c["settled"], U_march=c["U_mean_march"], U_mean=c["U_mean"],
            U_method=c["U_method"], U_periodic_swim_dir=c.get("U_periodic", float("nan")),
            rel_diff=(c["U_mean"] - c["U_mean_march"]) / abs(c["U_mean_march"]),
            settle_change_rel=c["settle_change"] / abs(c["U_mean_march"]),
            periodic_residual=c.get("periodic_residual", float("nan")),
            periodic_periods=c.get("periodic_periods", -1),
            max_multiplier=c.get("max_multiplier", float("nan")),
            rotation_rad=c.get("periodic_rotation", float("nan")))
        if not a.skip_baseline:
            row["ratio_cpu"] = row["base_cpu_s"] / cc
            row["rel_diff_base_march"] = (c["U_mean_march"] - b["U_mean"]) / abs(b["U_mean"])
        rows.append(row)
        if not a.json:
            print({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in row.items()},
                  flush=True)
    tot = {"cand_cpu_s": sum(r["cand_cpu_s"] for r in rows)}
    if not a.skip_baseline:
        tot["base_cpu_s"] = sum(r["base_cpu_s"] for r in rows)
        tot["ratio_cpu"] = tot["base_cpu_s"] / tot["cand_cpu_s"]
    if a.json:
        emit({"rows": rows, "total": tot}, as_json=True)
    else:
        print("total", tot)


if __name__ == "__main__":
    main()
