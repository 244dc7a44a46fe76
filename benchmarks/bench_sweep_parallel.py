"""Serial against process-parallel sweep points (reduced_model.sweeps), same process.

Runs the same four Fig. 9 points (Table 1 body, PM, Taylor drag, 3 periods) with
``workers=1`` and ``workers=2`` (interleaved twice, the machine is shared) and prints
the wall times and the ratio serial/parallel.  About 1-2 minutes on 2 cores.

    python benchmarks/bench_sweep_parallel.py [--json]
"""

import argparse
import time

import numpy as np

from kinematics.cli_output import emit
from reduced_model import sweeps
from reduced_model.params import TABLE1


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    a = ap.parse_args(argv)
    freqs = [2.0, 4.0, 8.0, 16.0]
    kw = {"periods": 3, "samples_per_period": 50, "n_snap": 2}
    sweeps.frequency_sweep(TABLE1.replace(N=6), [2.0], periods=2, samples_per_period=8)  # JIT warm-up
    times = {1: [], 2: []}
    ref = None
    for _ in range(2):
        for w in (1, 2):
            t0 = time.perf_counter()
            res = sweeps.frequency_sweep(TABLE1, freqs, workers=w, **kw)
            times[w].append(time.perf_counter() - t0)
            if ref is None:
                ref = res.U_over_Uw
            assert np.allclose(res.U_over_Uw, ref, rtol=1e-12)
    ser, par = min(times[1]), min(times[2])
    text = "\n".join([
        f"serial   (workers=1): {ser:7.2f} s  (runs: {', '.join(f'{t:.2f}' for t in times[1])})",
        f"parallel (workers=2): {par:7.2f} s  (runs: {', '.join(f'{t:.2f}' for t in times[2])})",
        f"ratio serial/parallel: {ser / par:.2f}"])
    emit({"frequencies": freqs, "serial_s": ser, "parallel_s": par, "serial_runs_s": times[1],
          "parallel_runs_s": times[2], "serial_over_parallel": ser / par}, a.json, text=text)


if __name__ == "__main__":
    main()
