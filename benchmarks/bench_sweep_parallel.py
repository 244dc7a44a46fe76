"""Serial against process-parallel sweep points (reduced_model.sweeps), same process.

Runs the same four Fig. 9 points (Table 1 body, PM, Taylor drag) with ``workers=1`` and
``workers=2`` (interleaved twice, AB BA: the machine is shared) and prints the wall and CPU
times (this process and its children) and the ratio serial/parallel.  ``--method
periodic`` (default): the periodic-orbit solve of each point (the figures' default);
``march``: 3 periods marched.  About 1-2 minutes on 2 cores.  Whether it pays depends on
free cores: under Snakemake with ``--cores 2`` two figure jobs already share them.

    python benchmarks/bench_sweep_parallel.py [--method periodic|march] [--json]
"""

import argparse
import time

import numpy as np
from timing import order

from reduced_model import sweeps
from reduced_model.params import TABLE1
from undulate_shared.cli import emit


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    ap.add_argument("--method", default="periodic", choices=sweeps.METHODS)
    a = ap.parse_args(argv)
    import os

    freqs = [2.0, 4.0, 8.0, 16.0]
    kw = {"periods": 3, "samples_per_period": 50, "n_snap": 2, "method": a.method}
    sweeps.frequency_sweep(TABLE1.replace(N=6), [2.0], periods=2, samples_per_period=8)  # JIT warm-up
    times = {1: [], 2: []}
    cpu = {1: [], 2: []}
    ref = None
    for k in range(2):
        for w in order((1, 2), k):  # serial first, then parallel first
            t0, c0 = time.perf_counter(), os.times()
            res = sweeps.frequency_sweep(TABLE1, freqs, workers=w, **kw)
            c1 = os.times()
            times[w].append(time.perf_counter() - t0)
            cpu[w].append(sum(c1[:4]) - sum(c0[:4]))
            if ref is None:
                ref = res.U_over_Uw
            assert np.allclose(res.U_over_Uw, ref, rtol=1e-12)
    ser, par = min(times[1]), min(times[2])
    text = "\n".join([
        f"method {a.method}",
        f"serial   (workers=1): {ser:7.2f} s  (runs: {', '.join(f'{t:.2f}' for t in times[1])}; "
        f"CPU {', '.join(f'{t:.2f}' for t in cpu[1])} s)",
        f"parallel (workers=2): {par:7.2f} s  (runs: {', '.join(f'{t:.2f}' for t in times[2])}; "
        f"CPU {', '.join(f'{t:.2f}' for t in cpu[2])} s)",
        f"ratio serial/parallel: {ser / par:.2f}"])
    emit({"method": a.method, "frequencies": freqs, "serial_s": ser, "parallel_s": par,
          "serial_runs_s": times[1], "parallel_runs_s": times[2], "serial_cpu_s": cpu[1],
          "parallel_cpu_s": cpu[2], "serial_over_parallel": ser / par}, a.json, text=text)


if __name__ == "__main__":
    main()
