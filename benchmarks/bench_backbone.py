"""Cost of the eel backbone (``kinematics.backbone.midline``) and of an eel IB step, stacked vs per field.

Usage::

    python benchmarks/bench_backbone.py [--resolution 64] [--repeats 40] [--json]

``midline`` integrates the curvature law with SciPy's cumulative Simpson rule and
resamples it with cubic Hermite splines.  The baseline (kept here, the code before
the change) makes one ``cumulative_simpson`` call per integral and one
``CubicHermiteSpline`` per field (6 + 6); the candidate (the package's code) stacks
them (2 + 1).  Both run in this process on the same gait (G1, tanh ramp), the same
arclengths (the 2D eel's lattice sections at ``--resolution`` cells per L) and the
same times; they are checked to be bit-identical, then timed interleaved in ``--repeats``
rounds, the order rotated from round to round (``timing.interleaved``); the fastest
round of each (robust to other load) and the medians are reported, with their ratios.
The second ratio is one whole IB step of the ``eel2d-frame`` case at that resolution
with the baseline patched into ``kinematics.backbone`` against the package's (each step
evaluates the backbone at two new times; the body caches them), timed the same way.
Smallest: ``--resolution 16 --repeats 3``.
"""

from __future__ import annotations

import argparse
import json
import sys

import numpy as np
from scipy.integrate import cumulative_simpson
from scipy.interpolate import CubicHermiteSpline
from timing import fastest, interleaved, medians

import kinematics.backbone as backbone


def baseline_integrate_fine(law, t, n_fine: int = backbone.DEFAULT_N_FINE):
    """The per-field version (one cumulative Simpson call per integral)."""
    t = np.atleast_1d(np.asarray(t, dtype=float))
    s = np.linspace(0.0, law.L, n_fine + 1)
    h = s[1] - s[0]
    S, T = s[None, :], t[:, None]
    kap = np.broadcast_to(law.kappa(S, T), (t.size, s.size))
    kap_t = np.broadcast_to(law.kappa_t(S, T), (t.size, s.size))
    theta = cumulative_simpson(kap, dx=h, axis=-1, initial=0.0)
    theta_t = cumulative_simpson(kap_t, dx=h, axis=-1, initial=0.0)
    c, sn = np.cos(theta), np.sin(theta)
    x = cumulative_simpson(c, dx=h, axis=-1, initial=0.0)
    y = cumulative_simpson(sn, dx=h, axis=-1, initial=0.0)
    x_t = cumulative_simpson(-sn * theta_t, dx=h, axis=-1, initial=0.0)
    y_t = cumulative_simpson(c * theta_t, dx=h, axis=-1, initial=0.0)
    return backbone.MidlineState(s, t, x, y, theta, x_t, y_t, theta_t, "head")


def baseline_resample(fine, law, s):
    """The per-field version (one cubic Hermite spline per field)."""
    s = np.asarray(s, dtype=float)
    sf = fine.s
    T = np.atleast_1d(fine.t)[:, None]
    kap = np.broadcast_to(law.kappa(sf[None, :], T), fine.x.shape)
    kap_t = np.broadcast_to(law.kappa_t(sf[None, :], T), fine.x.shape)
    c, sn = np.cos(fine.theta), np.sin(fine.theta)
    derivs = {"x": c, "y": sn, "theta": kap, "x_t": -sn * fine.theta_t,
              "y_t": c * fine.theta_t, "theta_t": kap_t}
    out = {name: CubicHermiteSpline(sf, getattr(fine, name), derivs[name], axis=-1)(s)
           for name in backbone._FIELDS}
    return backbone.MidlineState(s, fine.t, frame=fine.frame, **out)


def _eel_sim(resolution: float):
    from ib_solver.run.cases import get_case
    from ib_solver.run.config import DEFAULTS, merge
    from ib_solver.run.simulation import Simulation

    cfg = merge(merge(DEFAULTS, get_case("eel2d-frame")), {
        "resolution": resolution, "body": {"gait": "G1"}, "fluid": {"workers": 1},
        "output": {"field_interval": 0.0, "points_interval": 0.0, "checkpoint_interval": 0.0}})
    sim = Simulation(cfg)
    sim.run(progress=False, max_steps=5)          # compile the Numba kernels
    return sim


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--resolution", type=float, default=64.0, help="cells per L (> 0)")
    ap.add_argument("--repeats", type=int, default=40, help="timed repeats (>= 3)")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    a = ap.parse_args(argv)
    if not a.resolution > 0:
        ap.error(f"--resolution must be > 0, got {a.resolution}")
    if a.repeats < 3:
        ap.error(f"--repeats must be >= 3, got {a.repeats}")

    sim = _eel_sim(a.resolution)
    body = sim.bodies[0]
    s, law = body._s, body.law             # the arclengths and the law the IB step uses
    times = [0.37, 3.0, 7.77]
    for t in times:                                   # bit-identical, or no timing
        old = baseline_resample(baseline_integrate_fine(law, [t]), law, s)
        new = backbone.resample(backbone.integrate_fine(law, [t]), law, s)
        for name in backbone._FIELDS:
            if not np.array_equal(getattr(old, name), getattr(new, name)):
                sys.exit(f"candidate differs from the baseline in {name} at t = {t}")

    clock = iter(np.linspace(3.0, 4.0, 10 * a.repeats))   # a new time for every call
    mid = interleaved({
        "baseline": lambda: baseline_resample(baseline_integrate_fine(law, [next(clock)]), law, s),
        "candidate": lambda: backbone.midline(law, s, next(clock))}, a.repeats)

    def step():
        sim.ib.step(sim.choose_dt())

    def step_base():
        orig = backbone.integrate_fine, backbone.resample
        backbone.integrate_fine, backbone.resample = baseline_integrate_fine, baseline_resample
        try:
            step()
        finally:
            backbone.integrate_fine, backbone.resample = orig

    stp = interleaved({"baseline": step_base, "candidate": step}, a.repeats)
    fm, fs, mm, ms = fastest(mid), fastest(stp), medians(mid), medians(stp)
    base, cand, step_base_s, step_cand = (fm["baseline"], fm["candidate"], fs["baseline"],
                                          fs["candidate"])
    out = {"resolution": a.resolution, "n_s": int(s.size), "bit_identical": True,
           "rounds": a.repeats,
           "midline_baseline_ms": 1e3 * base, "midline_ms": 1e3 * cand,
           "midline_ratio": base / cand, "step_baseline_ms": 1e3 * step_base_s,
           "step_ms": 1e3 * step_cand, "step_ratio": step_base_s / step_cand,
           "midline_ratio_median": mm["baseline"] / mm["candidate"],
           "step_ratio_median": ms["baseline"] / ms["candidate"]}
    if a.json:
        print(json.dumps(out))
    else:
        print(f"backbone at {s.size} arclengths, fastest of {a.repeats} interleaved rounds: "
              f"per field {out['midline_baseline_ms']:.2f} ms, stacked {out['midline_ms']:.2f} "
              f"ms, ratio {out['midline_ratio']:.2f} (medians {out['midline_ratio_median']:.2f};"
              f" bit-identical)")
        print(f"eel2d-frame IB step at {a.resolution:g} cells per L: {out['step_baseline_ms']:.1f} ms "
              f"-> {out['step_ms']:.1f} ms, ratio {out['step_ratio']:.2f} (medians "
              f"{out['step_ratio_median']:.2f})")
    return out


if __name__ == "__main__":
    main()
