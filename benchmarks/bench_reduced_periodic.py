"""Periodic-orbit solve against marching per sweep point (reduced_model.periodic, issue 30).

For each point (Table 1 body, N = 40, B = 2.5 cm, travelling wave; the Fig. 9 / Fig. 12
settings of config/config.yaml: 6 periods, then 4 at a time up to ``--max-periods``
until the per-period U/(L f) changes by less than ``--tol``, 50 samples per period,
rtol 1e-6), in one process:

* ``march``: :func:`reduced_model.sweeps.settle` (the sweeps' default);
* ``periodic``: :func:`reduced_model.periodic.periodic_orbit` with the default settings
  (with the Floquet multipliers of the converged orbit);
* ``periodic_no_floquet``: the same without the final monodromy (``floquet=False``).

Prints wall times, U/(L f) of each, their relative difference (the march's lab-frame x
speed against :meth:`PeriodicResult.U_over_Uw_x` at the march's heading) and the ratio
march / periodic.  Points: ``--points f=10 f=40 E=15848.9`` (``f=`` Fig. 9 frequency
at E = 0.7 MPa, ``E=`` Fig. 12 modulus at f = 2 Hz).

    python benchmarks/bench_reduced_periodic.py [--points f=10 E=1e5 ...] [--json]
"""

import argparse
import time

import numpy as np

from kinematics.cli_output import emit
from reduced_model import sweeps
from reduced_model.actuation import TravellingWave
from reduced_model.params import TABLE1
from reduced_model.periodic import PeriodicSettings, periodic_orbit

DEFAULT_POINTS = ["f=10", "f=40", "E=1e3", "E=15848.93", "E=1e7"]


def _params(spec: str):
    key, _, val = spec.partition("=")
    if key not in ("f", "E") or not val:
        raise SystemExit(f"--points entries must be f=<Hz> or E=<Pa>, got {spec!r}")
    return TABLE1.replace(N=40, B=0.025, **{key: float(val)})


def _point(p, max_periods, tol):
    out = {"f_hz": p.f, "E_pa": p.E}
    t0 = time.perf_counter()
    pieces, total, change, ok = sweeps.settle(p, TravellingWave(), 6, 50, 1e-6, max_periods, tol)
    out["march_s"] = time.perf_counter() - t0
    res = pieces[-1]
    sl = res.last_period()
    heading = float(res.phi[sl.start] @ (p.m / p.m.sum()))
    out.update(march_U=res.U_over_Uw(), march_periods=total, march_settled=bool(ok),
               march_last_change=change)
    for name, st in (("periodic", PeriodicSettings()),
                     ("periodic_no_floquet", PeriodicSettings(floquet=False))):
        t0 = time.perf_counter()
        pr = periodic_orbit(p, TravellingWave(), st)
        wall = time.perf_counter() - t0
        out[f"{name}_s"] = wall
        out[f"{name}_converged"] = bool(pr.converged)
        out[f"{name}_residual"] = pr.residual
        out[f"{name}_iterations"] = pr.iterations
        out[f"{name}_U"] = pr.U_over_Uw
        out[f"{name}_U_x"] = pr.U_over_Uw_x(heading)
        out[f"{name}_rotation_rad"] = pr.rotation
        out[f"{name}_max_multiplier"] = pr.max_multiplier
        out[f"march_over_{name}"] = out["march_s"] / wall
    out["rel_diff_x"] = abs(out["periodic_U_x"] - out["march_U"]) / abs(out["march_U"])
    return out


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", nargs="+", default=DEFAULT_POINTS)
    ap.add_argument("--max-periods", type=float, default=40.0)
    ap.add_argument("--tol", type=float, default=1e-3)
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    a = ap.parse_args(argv)
    params = [_params(s) for s in a.points]
    # JIT warm-up (compiled kernels are cached on disk; this loads them)
    periodic_orbit(TABLE1.replace(N=6), TravellingWave(), PeriodicSettings(warmup_periods=1,
                                                                            maxiter=1))
    rows = [_point(p, a.max_periods, a.tol) for p in params]
    lines = []
    for r in rows:
        lines.append(
            f"f={r['f_hz']:g} Hz E={r['E_pa']:.4g} Pa: march {r['march_s']:6.2f} s "
            f"({r['march_periods']:g} periods, settled={r['march_settled']}, U/(Lf)={r['march_U']:.6f}); "
            f"periodic {r['periodic_s']:6.2f} s (converged={r['periodic_converged']}, "
            f"it={r['periodic_iterations']}, res={r['periodic_residual']:.2e}, "
            f"U/(Lf)={r['periodic_U']:.6f}, x-speed {r['periodic_U_x']:.6f}, "
            f"rel diff {r['rel_diff_x']:.2e}, rotation {r['periodic_rotation_rad']:.2e} rad/period, "
            f"|mu|max {r['periodic_max_multiplier']:.4f}); without Floquet "
            f"{r['periodic_no_floquet_s']:6.2f} s; ratio march/periodic "
            f"{r['march_over_periodic']:.2f} (no Floquet {r['march_over_periodic_no_floquet']:.2f})")
    tot = {k: float(np.sum([r[k] for r in rows]))
           for k in ("march_s", "periodic_s", "periodic_no_floquet_s")}
    lines.append(f"total: march {tot['march_s']:.2f} s, periodic {tot['periodic_s']:.2f} s, "
                 f"periodic without Floquet {tot['periodic_no_floquet_s']:.2f} s")
    emit({"points": rows, "totals_s": tot, "max_periods": a.max_periods, "tol": a.tol},
         a.json, text="\n".join(lines))


if __name__ == "__main__":
    main()
