"""Time per sweep point: periodic-orbit solve against marching to the settling tolerance.

For each point (Table 1 body, N = 40, B = 2.5 cm, travelling wave; the Fig. 9 / Fig. 12
settings of config/config.yaml: 6 periods, then 4 at a time up to ``--max-periods``
until the per-period U/(L f) changes by less than ``--tol``, 50 samples per period,
rtol 1e-6), in one process, ``--rounds`` times each, the order rotated from round to round
and from point to point (``timing.rotated_runs``; the fastest round (CPU) of each is
reported):

* ``base_march``: the baseline's ``sweeps.settle`` (commit ``--baseline``, default HEAD:
  SciPy's Radau period by period), what the sweeps did before;
* ``march``: the candidate's ``sweeps.settle`` (the compiled Radau IIA integrator);
* ``periodic``: the candidate's ``sweeps.run_point(method="periodic")`` -- the orbit
  (warm-up, Picard, chord Newton, Floquet multipliers) plus the one recorded period the
  sweeps march from it, i.e. the whole cost of a sweep point;
* ``base_periodic`` (``--with-base-periodic``): the baseline's ``periodic_orbit``.

Prints the CPU and wall times, U/(L f) of each, the relative difference of the march's
lab-frame speed from the orbit's (:meth:`PeriodicResult.U_over_Uw_x` at the march's
heading) against the march's own settling error (geometric tail of its last per-period
changes), and the ratios.  Points: ``--points f=10 f=40 E=15848.9`` (``f=`` a Fig. 9
frequency at E = 0.7 MPa, ``E=`` a Fig. 12 modulus at f = 2 Hz).

    python benchmarks/bench_reduced_periodic.py [--points f=10 E=1e5 ...] [--rounds 1]
        [--baseline REV | --skip-baseline] [--with-base-periodic] [--json]

Smallest: ``--points f=10 --max-periods 10`` (about a minute with the baseline).
"""

import argparse
import os
import sys
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402
from timing import rotated_runs  # noqa: E402

from reduced_model import sweeps  # noqa: E402
from reduced_model.actuation import TravellingWave  # noqa: E402
from reduced_model.params import TABLE1  # noqa: E402
from undulate_shared.cli import emit  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_reduced_figures import load_baseline  # noqa: E402

DEFAULT_POINTS = ["f=1", "f=10", "f=40", "f=60", "E=1e3", "E=15848.93", "E=1e5", "E=1e7"]


def _params(mod, spec: str):
    key, _, val = spec.partition("=")
    if key not in ("f", "E") or not val:
        raise SystemExit(f"--points entries must be f=<Hz> or E=<Pa>, got {spec!r}")
    return mod.TABLE1.replace(N=40, B=0.025, **{key: float(val)})


def _clock(fn):
    c0, w0 = time.process_time(), time.perf_counter()
    out = fn()
    return out, time.process_time() - c0, time.perf_counter() - w0


def _march_summary(sw, pieces, total, ok, p):
    us = np.concatenate([sw._period_speeds(r) for r in pieces])
    d = np.abs(np.diff(us))
    r = min(d[-1] / d[-2], 0.99) if d.size > 1 and d[-2] > 0 else 0.99
    res = pieces[-1]
    sl = res.last_period()
    heading = float(res.phi[sl.start] @ (p.m / p.m.sum()))
    return {"U": res.U_over_Uw(), "periods": float(total), "settled": bool(ok),
            "settling_error": float(d[-1] * r / (1 - r)), "heading": heading}


def _point(spec, base, max_periods, tol, with_base_periodic, rounds=1, start=0):
    act = TravellingWave()
    p = _params(sys.modules["reduced_model.params"], spec)
    out = {"point": spec}
    fns = {"march": lambda: _clock(lambda: sweeps.settle(p, act, 6, 50, 1e-6, max_periods,
                                                         tol)),
           "periodic": lambda: _clock(lambda: sweeps.run_point(p, act, 6, 50, 1e-6, 2,
                                                               max_periods, tol,
                                                               method="periodic"))}
    if base is not None:
        bsw = sys.modules["reduced_model_base.sweeps"]
        bp = _params(sys.modules["reduced_model_base.params"], spec)
        bact = sys.modules["reduced_model_base.actuation"].TravellingWave()
        fns["base_march"] = lambda: _clock(lambda: bsw.settle(bp, bact, 6, 50, 1e-6,
                                                              max_periods, tol))
        if with_base_periodic:
            bper = sys.modules["reduced_model_base.periodic"]
            fns["base_periodic"] = lambda: _clock(lambda: bper.periodic_orbit(bp, bact))
    # each variant's fastest round (CPU); the runs are deterministic, so are their results
    runs = {k: min(v, key=lambda x: x[1]) for k, v in rotated_runs(fns, rounds, start).items()}
    if base is not None:
        (pieces, total, _, ok), c, w = runs["base_march"]
        out["base_march"] = {"cpu_s": c, "wall_s": w, **_march_summary(bsw, pieces, total, ok, bp)}
        if with_base_periodic:
            pr, c, w = runs["base_periodic"]
            out["base_periodic"] = {"cpu_s": c, "wall_s": w, "U": pr.U_over_Uw,
                                    "converged": bool(pr.converged)}
    (pieces, total, _, ok), c, w = runs["march"]
    out["march"] = {"cpu_s": c, "wall_s": w, **_march_summary(sweeps, pieces, total, ok, p)}
    pt, c, w = runs["periodic"]
    pr = pt[6].stats["periodic"]
    out["periodic"] = {"cpu_s": c, "wall_s": w, "U": pr.U_over_Uw, "U_recorded": pt[0],
                       "converged": bool(pr.converged), "accepted": not pt[6].stats[
                           "periodic_fallback"], "residual": pr.residual,
                       "iterations": pr.iterations, "n_monodromy": pr.n_monodromy,
                       "periods": pr.periods_equivalent, "var_steps": pr.var_steps,
                       "rotation": pr.rotation, "max_multiplier": pr.max_multiplier,
                       "escaped": bool(pr.escaped)}
    m = out["march"]
    out["rel_diff_march_vs_orbit"] = abs(pr.U_over_Uw_x(m["heading"]) - m["U"]) / abs(m["U"])
    out["march_rel_settling_error"] = m["settling_error"] / abs(m["U"])
    out["cpu_march_over_periodic"] = m["cpu_s"] / c
    if base is not None:
        out["cpu_base_march_over_periodic"] = out["base_march"]["cpu_s"] / c
        out["cpu_base_march_over_march"] = out["base_march"]["cpu_s"] / m["cpu_s"]
    return out


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", nargs="+", default=DEFAULT_POINTS)
    ap.add_argument("--max-periods", type=float, default=40.0)
    ap.add_argument("--tol", type=float, default=1e-3)
    ap.add_argument("--baseline", default="HEAD")
    ap.add_argument("--skip-baseline", action="store_true")
    ap.add_argument("--with-base-periodic", action="store_true")
    ap.add_argument("--rounds", type=int, default=1, help="runs of each variant per point")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    a = ap.parse_args(argv)
    if a.rounds < 1:
        ap.error(f"--rounds must be >= 1 (got {a.rounds})")
    base = None if a.skip_baseline else load_baseline(a.baseline)[0]
    if base is not None:
        for sub in ("sweeps", "params", "actuation", "periodic"):
            __import__(f"reduced_model_base.{sub}")
    # JIT warm-up (compiled kernels are cached on disk; this loads them)
    sweeps.run_point(TABLE1.replace(N=6), TravellingWave(), 2, 8, 1e-5, 2, method="periodic")
    rows, lines = [], []
    for i, spec in enumerate(a.points):
        r = _point(spec, base, a.max_periods, a.tol, a.with_base_periodic, a.rounds, i)
        rows.append(r)
        m, q = r["march"], r["periodic"]
        line = (f"{spec:11s} periodic {q['cpu_s']:6.2f} CPU-s (converged={q['converged']}, "
                f"it={q['iterations']}, monodromies={q['n_monodromy']}, {q['periods']:.0f} periods, "
                f"U/(Lf)={q['U']:.6f}, |mu|max={q['max_multiplier']:.4f}); march {m['cpu_s']:6.2f} "
                f"CPU-s ({m['periods']:.0f} periods, settled={m['settled']}, U/(Lf)={m['U']:.6f}, "
                f"settling error {r['march_rel_settling_error']:.1e}); |march - orbit|/U "
                f"{r['rel_diff_march_vs_orbit']:.1e}; march/periodic {r['cpu_march_over_periodic']:.2f}")
        if base is not None:
            line += (f"; baseline march {r['base_march']['cpu_s']:6.2f} CPU-s, baseline/periodic "
                     f"{r['cpu_base_march_over_periodic']:.2f}, baseline/march "
                     f"{r['cpu_base_march_over_march']:.2f}")
        lines.append(line)
        print(line, file=sys.stderr, flush=True)
    tot = {k: float(np.sum([r[k]["cpu_s"] for r in rows]))
           for k in ("march", "periodic") + (("base_march",) if base is not None else ())}
    lines.append("total CPU-s: " + ", ".join(f"{k} {v:.2f}" for k, v in tot.items()))
    emit({"points": rows, "totals_cpu_s": tot, "max_periods": a.max_periods, "tol": a.tol,
          "rounds": a.rounds},
         a.json, text="\n".join(lines))


if __name__ == "__main__":
    main()
