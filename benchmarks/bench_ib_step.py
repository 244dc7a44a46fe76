"""Cost of one full periodic constraint-IB step with an eel vs one FFT Poisson solve, and
against the same step of another commit (the uniform-grid solver before the patch hierarchy).

Usage::

    python benchmarks/bench_ib_step.py [--nx 1024 --ny 512] [--dim 3 --n3 128]
        [--repeats 11] [--baseline REV | --no-baseline] [--patches PX PY [PZ]] [--json]

Smallest: ``--nx 64 --ny 32 --repeats 2 --no-baseline`` (seconds once compiled).

``--baseline REV`` (default :data:`BASELINE_REV`, the last commit of the uniform-grid
solver) loads that commit's ``ib_solver`` into this process (``benchmarks/baseline.py``) and
times its step on the same eel and the same initial field, interleaved with this checkout's:
``candidate_over_baseline`` is the ratio of the medians.  ``--patches`` cuts the candidate's
level into that many patches per axis (default one).

2D (default 1024 x 512, the issue's size): domain 8L x 4L, eel L = 1 with gait
G0 at t ~ 2 periods.  3D (``--dim 3``, default 128^3): the same eel in a
2L x 2L x 2L box (64 cells per L).  The IB step, its variants below, the baseline
commit's step, the fluid-only advance and the FFT Poisson solve are timed in the same
process in ``--repeats`` rounds, each once per round in an order rotated from round to
round (``timing.order``: every variant takes every place, so none is always timed first
or always after the same one), after one untimed warm-up round of each (Numba
compilation, FFT plans).  The medians over the rounds and their ratios are printed, with
the ratios of the fastest rounds beside them (``fastest_over_step`` in ``--json``);
printed together with the split of the IB step into its fluid solve and its
Lagrangian part (interpolation, constraint, spreading, body kinematics), the
step that transforms the pressure back every step (the baseline of the
on-demand pressure, :attr:`ib_solver.fluid.navier_stokes.INSSolver.pressure`), the
step with one FFT thread (the baseline of ``--workers``), the
step with the indexed, branching advection kernels kept in
``bench_advection_kernel.py`` (the baseline of the row-wise ones), the
*run-loop step* -- the step plus what :meth:`ib_solver.run.simulation.Simulation.run`
does around it (the time step from the CFL limit, which reuses the step's
``max|u_d|``, baseline recomputing them; the field diagnostics every
``output.field_diag_every`` steps, amortised; baseline the same numbers from the
stored vorticity with NumPy reductions) -- the
throughput in Mcell-steps/s, the ``tracemalloc`` peak of one step and the
process high-water mark ``ru_maxrss``.
"""

from __future__ import annotations

import argparse
import importlib
import os
import resource
import sys
import time
import tracemalloc

import baseline as baseline_loader
import numpy as np
from bench_advection_kernel import baseline_kernels
from timing import order

from ib_solver.fluid.operators import curl_cell_reference
from ib_solver.fluid.poisson_fft import FFTPoisson
from ib_solver.run.config import DEFAULTS, merge
from ib_solver.run.simulation import Simulation
from undulate_shared.cli import emit

#: The last commit of the uniform-grid solver (before the patch hierarchy, issue 24).
BASELINE_REV = "dcd3033"


def _time(fn):
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def _config(dim, n, workers, patches=None):
    """A periodic eel configuration on ``n`` cells (both commits read it)."""
    if dim == 2:
        nx, ny = n
        upper, centre = [8.0, 8.0 * ny / nx], [5.0, 4.0 * ny / nx]
        res = nx / 8.0
    else:
        upper, centre = [2.0, 2.0 * n[1] / n[0], 2.0 * n[2] / n[0]], [1.0, n[1] / n[0], n[2] / n[0]]
        res = n[0] / 2.0
    cfg = {
        "dim": dim,
        "domain": {"lower": [0.0] * dim, "upper": upper, "bc": ["periodic"] * dim},
        "resolution": res,
        "fluid": {"rho": 1.0, "mu": 0.785 / 5609.0, "U_inf": [0.0] * dim, "workers": workers},
        "fringe": {"enabled": False},
        "body": {"type": "eel", "centre": centre, "gait": "G0"},
        "time": {"t_end": 100.0, "dt_max": 1e-3},
    }
    if patches is not None:
        cfg["mesh"] = {"patches": list(patches)}
    return cfg


def _random_field(shapes):
    rng = np.random.default_rng(0)
    return [0.05 * rng.standard_normal(s) for s in shapes]


def build(dim, n, workers, patches=None):
    """A periodic eel simulation on ``n`` cells, the gait developed (t = 2)."""
    sim = Simulation(merge(DEFAULTS, _config(dim, n, workers, patches)))
    sim.ib.t = 2.0  # a developed gait (the ramp is saturated)
    sim.fluid.set_velocity(_random_field([sim.grid.face_shape(d) for d in range(dim)]))
    sim.fluid.project()
    return sim


def build_baseline(pkg, dim, n, workers):
    """The same simulation and field with the baseline commit's ``ib_solver`` (``pkg``)."""
    config = importlib.import_module(pkg.__name__ + ".config")
    simulation = importlib.import_module(pkg.__name__ + ".simulation")
    sim = simulation.Simulation(config.merge(config.DEFAULTS, _config(dim, n, workers)))
    ib = sim.ib
    ib.t = 2.0
    ib.u = _random_field([sim.grid.face_shape(d) for d in range(dim)])
    ib.u, _ = sim.fluid.project(ib.u)
    return sim


def field_diagnostics_numpy(sim):
    """Baseline of :meth:`Simulation.field_diagnostics`: the same three numbers with the
    vorticity by NumPy slicing (:func:`ib_solver.fluid.operators.curl_cell_reference`) and NumPy
    reductions (grid-sized temporaries); one patch only."""
    f, u, grid = sim.fluid, sim.velocity(), sim.grid
    up = f.velocity.patch(0)
    pairs = [(0, 1)] if sim.dim == 2 else [(1, 2), (2, 0), (0, 1)]
    w = [curl_cell_reference(up, a, b, grid.n, grid.dx) for a, b in pairs]
    dv = grid.cell_volume
    return {"div_max": float(np.abs(f.divergence()).max()),
            "kinetic_energy": 0.5 * f.rho * sum(float(np.sum(c**2)) for c in u) * dv,
            "enstrophy": 0.5 * sum(float(np.sum(c**2)) for c in w) * dv}


def bench(dim, n, repeats, workers, base_pkg=None, patches=None):
    sim = build(dim, n, workers, patches)
    ib, dt = sim.ib, 2e-4
    ib.step(dt)  # warm-up (Numba compilation, AB2 history)
    base = None
    if base_pkg is not None:
        base = build_baseline(base_pkg, dim, n, workers)
        base.ib.step(dt)
    fft = FFTPoisson(sim.grid, workers=workers)
    f = np.random.default_rng(1).standard_normal(sim.grid.n)
    f -= f.mean()
    fft.solve_poisson(f)
    one_patch = len(sim.grid.patches) == 1   # the NumPy baseline reads one patch
    if one_patch:
        a, b = sim.field_diagnostics(), field_diagnostics_numpy(sim)
        for k in a:  # the kernels sum in another order: equal to round-off
            if not np.isclose(a[k], b[k], rtol=1e-12, atol=0.0):
                raise AssertionError(f"field diagnostics differ from the NumPy baseline: {k} "
                                     f"{a[k]} {b[k]}")

    def eager():  # the baseline of the on-demand pressure: transformed back every step
        ib.lazy_pressure = False
        try:
            ib.step(dt)
        finally:
            ib.lazy_pressure = True

    def indexed():  # the baseline of the row-wise advection kernels
        with baseline_kernels():
            ib.step(dt)

    def one_thread():  # the baseline of the FFT threads: the same step with 1
        sim.fluid.workers = 1
        try:
            ib.step(dt)
        finally:
            sim.fluid.workers = workers

    # Every variant once per round, the order rotated from round to round (timing.order), after
    # a warm-up round of each (Numba compilation of every kernel, FFT plans of both thread
    # counts, the baseline commit's caches): no variant always runs first, or always after
    # the same one.  The fluid-only advance changes the fluid's state; the IB steps go on from
    # it.  Each round ends with what Simulation.run adds to ib.step, below.
    variants = {"poisson": lambda: fft.solve_poisson(f),
                "fluid": lambda: sim.fluid.advance(dt, pressure=False),
                "step": lambda: ib.step(dt), "eager": eager, "indexed": indexed,
                "one_thread": one_thread}
    if base is not None:
        variants["baseline"] = lambda: base.ib.step(dt)
    names = list(variants)
    for name in names:  # the warm-up round
        variants[name]()
    times = {name: [] for name in names}
    tc, tu, td, tn = [], [], [], []
    for k in range(repeats):
        for name in order(names, k):
            times[name].append(_time(variants[name]))
        # what Simulation.run adds to ib.step: the time step (the CFL limit reusing the last
        # step's max|u_d|; its baseline recomputes them) and the field diagnostics every
        # output.field_diag_every steps (the body's shape at this time computed first: both
        # calls find it cached).  The reuse needs the fluid unchanged since the last step.
        if ib._speeds is None or ib._speeds[0] != sim.fluid.version:
            ib.step(dt)
        sim.bodies[0].shape(ib.t)
        speeds = ib._speeds

        def recomputed(speeds=speeds):
            ib._speeds = None
            try:
                sim.choose_dt()
            finally:
                ib._speeds = speeds

        pairs = [(tc, sim.choose_dt), (tu, recomputed), (td, sim.field_diagnostics)]
        if one_patch:
            pairs.append((tn, lambda: field_diagnostics_numpy(sim)))
        for store, fn in (pairs if k % 2 else pairs[::-1]):
            store.append(_time(fn))
    med = {name: float(np.median(v)) for name, v in times.items()}
    best = {name: float(np.min(v)) for name, v in times.items()}
    t_poisson, t_step, t_fluid, t_eager, t_indexed, t_one = (
        med[k] for k in ("poisson", "step", "fluid", "eager", "indexed", "one_thread"))
    t_dt, t_dt_unc, t_diag, t_diag_np = (float(np.median(x)) if x else float("nan")
                                         for x in (tc, tu, td, tn))
    t_base = med.get("baseline")
    every = int(sim.cfg["output"]["field_diag_every"])
    t_run = t_step + t_dt + t_diag / every
    tracemalloc.start()
    ib.step(dt)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    cells = int(np.prod(sim.grid.n))
    out = {
        "dim": dim, "grid": list(sim.grid.n), "cells": cells,
        "patches": sim.hierarchy.patches_per_level()[0],
        "lagrangian_points": int(sim.bodies[0].n_points), "repeats": repeats,
        "order": "rotated per round (timing.order), one warm-up round", "times_s": times,
        "t_poisson_s": t_poisson, "t_fluid_s": t_fluid, "t_step_s": t_step,
        "t_lagrangian_s": t_step - t_fluid,
        "t_step_eager_pressure_s": t_eager, "eager_over_lazy": t_eager / t_step,
        "t_step_indexed_advection_s": t_indexed, "indexed_over_rowwise": t_indexed / t_step,
        "indexed_step_over_poisson": t_indexed / t_poisson,
        "step_over_poisson": t_step / t_poisson, "fluid_over_poisson": t_fluid / t_poisson,
        "t_step_one_fft_thread_s": t_one, "one_thread_over_workers": t_one / t_step,
        "t_choose_dt_s": t_dt, "t_choose_dt_recomputed_s": t_dt_unc,
        "recomputed_over_reused": t_dt_unc / t_dt,
        "t_field_diagnostics_s": t_diag, "field_diag_every": every,
        "t_field_diagnostics_numpy_s": t_diag_np, "numpy_over_kernels": t_diag_np / t_diag,
        "t_run_loop_step_s": t_run, "run_loop_step_over_poisson": t_run / t_poisson,
        "mcell_steps_per_s": cells / t_step / 1e6,
        "tracemalloc_peak_step_MiB": peak / 2**20,
    }
    # the same ratios from the fastest round of each variant
    out["fastest_s"] = best
    out["fastest_over_step"] = {k: v / best["step"] for k, v in best.items()}
    if t_base is not None:
        out.update(t_step_baseline_s=t_base, candidate_over_baseline=t_step / t_base,
                   baseline_step_over_poisson=t_base / t_poisson,
                   candidate_over_baseline_fastest=best["step"] / best["baseline"])
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dim", type=int, choices=(2, 3), default=2)
    ap.add_argument("--nx", type=int, default=1024, help="2D cells in x (y: --ny)")
    ap.add_argument("--ny", type=int, default=512)
    ap.add_argument("--n3", type=int, default=128, help="3D cells per side")
    ap.add_argument("--repeats", type=int, default=11, help="timed rounds")
    ap.add_argument("--workers", type=int, default=2, help="scipy.fft threads (both sides)")
    ap.add_argument("--baseline", default=BASELINE_REV, metavar="REV",
                    help=f"commit whose step is timed beside this one (default {BASELINE_REV})")
    ap.add_argument("--no-baseline", action="store_true", help="time this checkout only")
    ap.add_argument("--patches", type=int, nargs="+", default=None,
                    help="patches per axis of the candidate's level (default 1 each)")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    a = ap.parse_args(argv)
    if a.patches is not None and (len(a.patches) != a.dim or min(a.patches) < 1):
        ap.error(f"--patches needs {a.dim} integers >= 1 (got {a.patches})")
    for name, v, lo in (("--nx", a.nx, 64), ("--ny", a.ny, 32), ("--n3", a.n3, 32),
                        ("--repeats", a.repeats, 1), ("--workers", a.workers, 1)):
        if v < lo:
            ap.error(f"{name} must be >= {lo} (got {v})")
    n = (a.nx, a.ny) if a.dim == 2 else (a.n3,) * 3
    base_pkg = None if a.no_baseline else baseline_loader.load(a.baseline)
    r = bench(a.dim, n, a.repeats, a.workers, base_pkg, a.patches)
    r["baseline_rev"] = None if a.no_baseline else baseline_loader.resolve(a.baseline)
    r["ru_maxrss_MiB"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    r["fft_workers"] = a.workers
    r["load_average"] = os.getloadavg()
    lines = []
    if r.get("t_step_baseline_s") is not None:
        lines.append(f"baseline {r['baseline_rev'][:12]} step : {r['t_step_baseline_s'] * 1e3:8.2f} ms "
                     f"(this / baseline = {r['candidate_over_baseline']:.3f}; baseline / Poisson "
                     f"{r['baseline_step_over_poisson']:.2f})")
    text = "\n".join([
        f"grid {'x'.join(map(str, r['grid']))} in {r['patches']} patch(es), eel with "
        f"{r['lagrangian_points']} Lagrangian points, "
        f"{a.workers} FFT thread(s), load average {r['load_average'][0]:.1f}",
        *lines,
        f"FFT Poisson solve        : {r['t_poisson_s'] * 1e3:8.2f} ms",
        f"fluid advance only       : {r['t_fluid_s'] * 1e3:8.2f} ms",
        f"full IB step (with eel)  : {r['t_step_s'] * 1e3:8.2f} ms",
        f"Lagrangian part (approx.): {r['t_lagrangian_s'] * 1e3:8.2f} ms",
        f"ratio IB step / Poisson  : {r['step_over_poisson']:8.2f}",
        f"run-loop step            : {r['t_run_loop_step_s'] * 1e3:8.2f} ms (+ time step "
        f"{r['t_choose_dt_s'] * 1e3:.2f} ms, + field diagnostics {r['t_field_diagnostics_s'] * 1e3:.1f}"
        f" ms / {r['field_diag_every']}; / Poisson {r['run_loop_step_over_poisson']:.2f})",
        f"time step, max|u| again  : {r['t_choose_dt_recomputed_s'] * 1e3:8.2f} ms "
        f"(recomputed / reused = {r['recomputed_over_reused']:.1f})",
        f"field diagnostics, NumPy : {r['t_field_diagnostics_numpy_s'] * 1e3:8.2f} ms "
        f"(NumPy / kernels = {r['numpy_over_kernels']:.2f})",
        f"step with eager pressure : {r['t_step_eager_pressure_s'] * 1e3:8.2f} ms "
        f"(eager / on-demand = {r['eager_over_lazy']:.2f})",
        f"step, indexed advection  : {r['t_step_indexed_advection_s'] * 1e3:8.2f} ms "
        f"(indexed / row-wise = {r['indexed_over_rowwise']:.2f}; "
        f"/ Poisson {r['indexed_step_over_poisson']:.2f})",
        f"step, 1 FFT thread       : {r['t_step_one_fft_thread_s'] * 1e3:8.2f} ms "
        f"(1 thread / {a.workers} = {r['one_thread_over_workers']:.2f})",
        f"ratio fluid / Poisson    : {r['fluid_over_poisson']:8.2f}",
        "fastest rounds, / step   : " + ", ".join(
            f"{k} {v:.3f}" for k, v in r["fastest_over_step"].items() if k != "step"),
        f"throughput               : {r['mcell_steps_per_s']:8.2f} Mcell-steps/s",
        f"memory                   : step peak (tracemalloc) {r['tracemalloc_peak_step_MiB']:.0f} MiB, "
        f"process ru_maxrss {r['ru_maxrss_MiB']:.0f} MiB",
    ])
    emit(r, a.json, text=text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
