"""Cost of one full 2D periodic constraint-IB step with an eel vs one FFT Poisson solve.

Usage: ``python benchmarks/bench_ib_step.py [NX NY]`` (default 1024 512, the
issue's size; domain 8L x 4L, eel L = 1 with gait G0 at t ~ 2 periods).  Both
are timed in the same process (median of repeats, after a warm-up that
compiles the Numba kernels) and the ratio is printed, together with the split
of the IB step into its fluid solve and its Lagrangian part (interpolation,
constraint, spreading, body kinematics).
"""

from __future__ import annotations

import sys
import time

import numpy as np

from ib_solver.config import DEFAULTS, merge
from ib_solver.poisson_fft import FFTPoisson
from ib_solver.simulation import Simulation


def _median_time(fn, repeats):
    ts = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return float(np.median(ts))


def main(nx=1024, ny=512, repeats=11):
    res = nx / 8.0
    cfg = merge(DEFAULTS, {
        "domain": {"lower": [0.0, 0.0], "upper": [8.0, 8.0 * ny / nx],
                   "bc": ["periodic", "periodic"]},
        "resolution": res,
        "fluid": {"rho": 1.0, "mu": 0.785 / 5609.0, "U_inf": [0.0, 0.0]},
        "fringe": {"enabled": False},
        "body": {"type": "eel", "centre": [5.0, 4.0 * ny / nx], "gait": "G0"},
        "time": {"t_end": 100.0, "dt_max": 1e-3},
    })
    sim = Simulation(cfg)
    ib = sim.ib
    ib.t = 2.0  # a developed gait (the ramp is saturated)
    rng = np.random.default_rng(0)
    ib.u = [0.05 * rng.standard_normal(sim.grid.face_shape(d)) for d in range(2)]
    ib.u, _ = sim.fluid.project(ib.u)
    dt = 2e-4
    ib.step(dt)  # warm-up (Numba compilation, AB2 history)
    fft = FFTPoisson(sim.grid, workers=2)
    f = rng.standard_normal(sim.grid.n)
    f -= f.mean()
    fft.solve_poisson(f)

    # Interleaved (Poisson, IB step, fluid-only advance) so that a changing load on a
    # shared machine affects all three alike; medians over the repeats.
    tp, ts, tf = [], [], []
    for _ in range(repeats):
        tp.append(_median_time(lambda: fft.solve_poisson(f), 1))
        ts.append(_median_time(lambda: ib.step(dt), 1))
        u, p = ib.u, ib.p
        tf.append(_median_time(lambda u=u, p=p: sim.fluid.advance(u, p, dt), 1))
    t_poisson, t_step, t_fluid = (float(np.median(x)) for x in (tp, ts, tf))
    n_pts = sim.bodies[0].n_points
    print(f"grid {nx}x{ny}, eel with {n_pts} Lagrangian points")
    print(f"FFT Poisson solve        : {t_poisson * 1e3:8.2f} ms")
    print(f"fluid advance only       : {t_fluid * 1e3:8.2f} ms")
    print(f"full IB step (with eel)  : {t_step * 1e3:8.2f} ms")
    print(f"Lagrangian part (approx.): {(t_step - t_fluid) * 1e3:8.2f} ms")
    print(f"ratio IB step / Poisson  : {t_step / t_poisson:8.2f}")
    print(f"ratio fluid / Poisson    : {t_fluid / t_poisson:8.2f}")


if __name__ == "__main__":
    args = [int(a) for a in sys.argv[1:3]]
    main(*args)
