"""CPU time of the comparison's reduced runs (``comparison.reduced.run_reduced``), before/after.

Per gait, in one process, with the ``comparison.reduced`` block of ``config/config.yaml``
(or ``--config``), ``--rounds`` runs of each of the following, the order rotated from round
to round and from gait to gait (``timing.rotated_runs``), the fastest round (CPU) of each
reported:

* baseline (the code before the curvature law ran compiled): the march only
  (``periodic: false``) with SciPy's Radau -- ``reduced_model.simulate.compiled_tables``
  is patched to return None for the curvature law, which is what it did then;
* march: the working tree's march alone (``periodic: false``, compiled);
* candidate: the working tree -- the compiled march, then the periodic orbit from its
  last state (``periodic: true``); ``--floquet-method variational`` runs the orbit with
  the variational monodromies of before issue 30 instead of the default ``auto``.

Prints CPU seconds (``time.process_time``) and wall seconds per gait, the ratios
(``ratio_cpu``: baseline / candidate; ``periodic_over_march_cpu``: candidate / march, the
whole cost of turning ``periodic`` on), the marched and periodic U/(L f), their relative
difference against the march's settling error (the geometric tail ``c r / (1 - r)`` of its
last per-period change ``c``, ``r`` the ratio of the last two), whether the orbit was
accepted (converged and stable), the periodic residual, the largest Floquet |multiplier|,
how the multipliers were obtained and their check.  G2 and Gglobal come from an
``optimise.json`` (``--results``); without one only G0 and G1 run.

    python benchmarks/bench_comparison_reduced.py [--results optimise.json] [--gaits G0 G1]
        [--skip-baseline] [--floquet-method auto|variational|arnoldi] [--rounds 1]
        [--config FILE] [--json]

Smallest: ``--gaits G0`` with a ``--config`` whose ``comparison.reduced`` block is small,
e.g. ``{N: 8, periods: 2, max_periods: 2, samples_per_period: 16}``.
"""

import argparse
import dataclasses
import functools
import os
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import yaml  # noqa: E402
from timing import rotated_runs  # noqa: E402

from undulate_shared.cli import emit  # noqa: E402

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
    ap.add_argument("--floquet-method", default="auto",
                    choices=("auto", "variational", "arnoldi"))
    ap.add_argument("--rounds", type=int, default=1, help="runs of each variant per gait")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args(argv)
    if a.rounds < 1:
        ap.error(f"--rounds must be >= 1 (got {a.rounds})")

    import numpy as np

    import comparison.reduced as cred
    import reduced_model.simulate as sim
    from comparison.config import ComparisonConfig
    from comparison.reduced import run_reduced
    from reduced_model.periodic import PeriodicSettings

    # periodic_speed builds its own PeriodicSettings: pass the method through
    cred.PeriodicSettings = functools.partial(PeriodicSettings, floquet_method=a.floquet_method)
    real_orbit = cred.periodic_orbit

    def keep_orbit(*args, **kw):  # the PeriodicResult, for its Floquet details
        cred.last_orbit = real_orbit(*args, **kw)
        return cred.last_orbit

    cred.periodic_orbit = keep_orbit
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

    def baseline(g):
        sim.compiled_tables = scipy_for_the_law
        try:
            return _timed(lambda: run_reduced(g, dataclasses.replace(st, periodic=False),
                                              progress=False))
        finally:
            sim.compiled_tables = orig

    def candidate(g):  # the run and the PeriodicResult its orbit left (None if none)
        cred.last_orbit = None
        out, cpu, wall = _timed(lambda: run_reduced(g, dataclasses.replace(st, periodic=True),
                                                    progress=False))
        return (out, cred.last_orbit), cpu, wall

    rows = []
    for i, (n, g) in enumerate(gaits.items()):
        row = {"gait": n}
        fns = {"march": lambda g=g: _timed(lambda: run_reduced(
                   g, dataclasses.replace(st, periodic=False), progress=False)),
               "cand": lambda g=g: candidate(g)}
        if not a.skip_baseline:
            fns["base"] = lambda g=g: baseline(g)
        runs = {k: min(v, key=lambda x: x[1]) for k, v in rotated_runs(fns, a.rounds, i).items()}
        if not a.skip_baseline:
            b, cb, wb = runs["base"]
            row.update(base_cpu_s=cb, base_wall_s=wb, base_U=b["U_mean"],
                       base_periods=b["periods_run"])
        mm, cm, wm = runs["march"]
        (c, pr), cc, wc = runs["cand"]
        # the march's settling error: geometric tail of its per-period speed changes
        n = st.samples_per_period
        u = np.asarray(c["U"][1:], float)
        us = u[: u.size // n * n].reshape(-1, n).mean(axis=1)
        dd = np.diff(us)
        r = dd[-1] / dd[-2]
        tail = float(dd[-1] * r / (1 - r)) if 0 < r < 1 else float("nan")
        row.update(march_cpu_s=cm, march_wall_s=wm, cand_cpu_s=cc, cand_wall_s=wc,
                   periodic_cpu_s=cc - cm, periodic_over_march_cpu=cc / cm,
                   periodic_wall_s=c.get("periodic_wall_s", float("nan")),
                   periods_marched=c["periods_run"],
                   settled=c["settled"], U_march=c["U_mean_march"], U_mean=c["U_mean"],
                   U_method=c["U_method"], accepted=c["U_method"] == "periodic",
                   U_periodic_swim_dir=c.get("U_periodic", float("nan")),
                   rel_diff=(c["U_mean"] - c["U_mean_march"]) / abs(c["U_mean_march"]),
                   march_settling_error_rel=tail / abs(c["U_mean_march"]),
                   march_approach_ratio=float(r),
                   settle_change_rel=c["settle_change"] / abs(c["U_mean_march"]),
                   periodic_converged=c.get("periodic_converged", False),
                   periodic_residual=c.get("periodic_residual", float("nan")),
                   periodic_periods=c.get("periodic_periods", -1),
                   max_multiplier=c.get("max_multiplier", float("nan")),
                   multipliers_abs=[round(float(abs(x)), 5)
                                    for x in c.get("floquet_multipliers", [])[:4]],
                   rotation_rad=c.get("periodic_rotation", float("nan")))
        if pr is not None:
            row.update(floquet_method=pr.floquet_method, refuted=pr.refuted,
                       variational_max_multiplier=pr.variational_max_multiplier,
                       krylov_vectors=pr.krylov_vectors, krylov_periods=pr.krylov_periods,
                       floquet_check=pr.floquet_check, ritz_residual=pr.ritz_residual,
                       n_periods=pr.n_periods, iterations=pr.iterations)
        if not a.skip_baseline:
            row["ratio_cpu"] = row["base_cpu_s"] / cc
            row["rel_diff_base_march"] = (c["U_mean_march"] - b["U_mean"]) / abs(b["U_mean"])
        rows.append(row)
        if not a.json:
            print({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in row.items()},
                  flush=True)
    tot = {"cand_cpu_s": sum(r["cand_cpu_s"] for r in rows),
           "march_cpu_s": sum(r["march_cpu_s"] for r in rows)}
    tot["periodic_over_march_cpu"] = tot["cand_cpu_s"] / tot["march_cpu_s"]
    if not a.skip_baseline:
        tot["base_cpu_s"] = sum(r["base_cpu_s"] for r in rows)
        tot["ratio_cpu"] = tot["base_cpu_s"] / tot["cand_cpu_s"]
    if a.json:
        emit({"rows": rows, "total": tot, "rounds": a.rounds}, as_json=True)
    else:
        print("total", tot)


if __name__ == "__main__":
    main()
