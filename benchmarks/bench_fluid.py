"""Benchmark of the fluid half of ib_solver: one Navier–Stokes step vs one FFT Poisson solve.

What it shows
-------------
For a fully periodic 2-D grid (default 1024 x 512) and 3-D grid (default 128^3, 2.1 M cells):

* the time of one :meth:`INSSolver.advance` (AB2/CN step, Koren advection, exact Fourier
  Stokes solve) and of one :meth:`FFTPoisson.solve` on the same grid, measured alternately in
  the same process after a warm-up that compiles the kernels, in rounds whose order
  alternates ABBA (``timing.order``); the ratio of the best times
  and the median of the per-round ratios are printed (issue target: <= ~6);
* throughput in Mcell-steps/s;
* peak memory: ``tracemalloc`` peak of NumPy allocations during one 3-D step, and the
  process high-water mark ``ru_maxrss`` (target: a 2 M-cell 3-D run fits in 2 GiB);
* the serial vs Numba-parallel advection kernels (same kernels, ``parallel=True`` build,
  threading layer ``workqueue``), ratio printed;
* for reference, one step on a non-periodic 2-D channel (walls in y) with the multigrid path.

The immersed body itself (interpolation, spreading, constraint) is benchmarked by the
IB-coupling part; this measures the fluid step alone.

Run: ``python benchmarks/bench_fluid.py [--quick] [--json]``; about 1-2 minutes on 2 cores
(``--quick``: small grids, seconds).
"""

from __future__ import annotations

import os

os.environ.setdefault("NUMBA_THREADING_LAYER", "workqueue")

import argparse  # noqa: E402
import resource  # noqa: E402
import sys  # noqa: E402
import tracemalloc  # noqa: E402

import numpy as np  # noqa: E402
import timing  # noqa: E402
from timing import best_time  # noqa: E402

from ib_solver.fluid.advection import advection_term  # noqa: E402
from ib_solver.fluid.navier_stokes import INSSolver  # noqa: E402
from ib_solver.fluid.poisson_fft import FFTPoisson  # noqa: E402
from ib_solver.mesh import uniform_level  # noqa: E402
from undulate_shared.cli import emit  # noqa: E402


def interleaved(fa, fb, repeat):
    """Time ``fa`` and ``fb`` in ``repeat`` rounds, the order ABBA… (``timing.order``);
    returns (min a, min b, median of a/b per round)."""
    t = timing.interleaved({"a": fa, "b": fb}, repeat, warmup=0)
    return float(t["a"].min()), float(t["b"].min()), float(np.median(t["a"] / t["b"]))


def random_solenoidal(grid, solver, seed=0):
    """Set the solver's velocity to the projection of a random field."""
    rng = np.random.default_rng(seed)
    solver.set_velocity([rng.standard_normal(grid.face_shape(d)) for d in range(grid.dim)])
    solver.project()


def bench_periodic(n, repeat, workers=2):
    dim = len(n)
    g = uniform_level(n, (0.0,) * dim, tuple(m / n[0] for m in n), ("periodic",) * dim)
    s = INSSolver(g, 1000.0, 1e-3, advection="koren", workers=workers)
    P = FFTPoisson(g, workers=workers)
    random_solenoidal(g, s)
    f = np.random.default_rng(1).standard_normal(n)
    dt = 0.5 * s.stable_dt()
    s.advance(dt)  # warm-up / compile
    P.solve(f)
    t_step, t_poisson, ratio_pairs = interleaved(lambda: s.advance(dt),
                                                 lambda: P.solve(f), repeat)
    # serial vs parallel advection kernels
    up = s.velocity.patch(0)
    out = [np.empty(g.face_shape(d)) for d in range(dim)]
    advection_term(up, "koren", g.dx, out=out, parallel=True)
    t_adv_par, t_adv_ser, _ = interleaved(
        lambda: advection_term(up, "koren", g.dx, out=out, parallel=True),
        lambda: advection_term(up, "koren", g.dx, out=out), repeat)
    cells = int(np.prod(n))
    res = {
        "grid": list(n),
        "cells": cells,
        "t_poisson_s": t_poisson,
        "t_step_s": t_step,
        "step_over_poisson": t_step / t_poisson,
        "step_over_poisson_median_of_pairs": ratio_pairs,
        "mcell_steps_per_s": cells / t_step / 1e6,
        "t_advection_serial_s": t_adv_ser,
        "t_advection_parallel_s": t_adv_par,
        "parallel_over_serial": t_adv_par / t_adv_ser,
    }
    if dim == 3:
        tracemalloc.start()
        s.advance(dt)
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
        res["tracemalloc_peak_step_MiB"] = peak / 2**20
    return res


def bench_channel(n, repeat):
    g = uniform_level(n, (0.0, 0.0), (n[0] / n[1], 1.0), ("periodic", "wall"))
    s = INSSolver(g, 1.0, 1e-3)
    u = g.zeros_velocity()
    X, Y = g.face_mesh(0)
    u[0][...] = np.sin(np.pi * Y) * (1 + 0.1 * np.cos(2 * np.pi * X))
    s.set_velocity(u)
    s.project()
    dt = 0.5 * s.stable_dt()

    def step():
        s.advance(dt)

    step()
    t = best_time(step, repeat)
    return {"grid": list(n), "t_step_s": t, "mcell_steps_per_s": int(np.prod(n)) / t / 1e6,
            "last_mg_cycles": dict(s.stokes.last_info)}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="small grids (seconds)")
    ap.add_argument("--repeat", type=int, default=9)
    ap.add_argument("--workers", type=int, default=2, help="scipy.fft threads (both sides)")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args(argv)
    n2, n3, nc = ((256, 128), (48, 48, 48), (128, 64)) if a.quick else \
        ((1024, 512), (128, 128, 128), (512, 256))
    r2 = bench_periodic(n2, a.repeat, a.workers)
    r3 = bench_periodic(n3, max(3, a.repeat // 2), a.workers)
    rc = bench_channel(nc, max(3, a.repeat // 2))
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0  # KiB on Linux
    result = {"periodic_2d": r2, "periodic_3d": r3, "channel_2d_multigrid": rc,
              "ru_maxrss_MiB": rss, "numba_threading_layer": os.environ["NUMBA_THREADING_LAYER"],
              "fft_workers": a.workers, "load_average": os.getloadavg()}
    lines = [f"scipy.fft workers {a.workers}; load average {os.getloadavg()[0]:.1f}"]
    for name, r in (("2-D periodic", r2), ("3-D periodic", r3)):
        lines.append(
            f"{name} {r['grid']}: step {r['t_step_s'] * 1e3:.1f} ms, FFT Poisson "
            f"{r['t_poisson_s'] * 1e3:.1f} ms (best of runs), ratio step/Poisson = "
            f"{r['step_over_poisson']:.2f} (median over pairs "
            f"{r['step_over_poisson_median_of_pairs']:.2f})"
            f", {r['mcell_steps_per_s']:.2f} Mcell-steps/s; advection serial "
            f"{r['t_advection_serial_s'] * 1e3:.1f} ms vs parallel "
            f"{r['t_advection_parallel_s'] * 1e3:.1f} ms (parallel/serial = "
            f"{r['parallel_over_serial']:.2f})")
    lines.append(f"3-D step tracemalloc peak: {r3['tracemalloc_peak_step_MiB']:.0f} MiB; "
                 f"process ru_maxrss: {rss:.0f} MiB")
    lines.append(f"2-D channel (multigrid) {rc['grid']}: step {rc['t_step_s'] * 1e3:.1f} ms, "
                 f"{rc['mcell_steps_per_s']:.2f} Mcell-steps/s, cycles {rc['last_mg_cycles']}")
    emit(result, a.json, text="\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
