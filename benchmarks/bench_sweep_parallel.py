"""Serial against process-parallel sweep points (reduced_model.sweeps), same process.

Runs the same four Fig. 9 points (Table 1 body, PM, Taylor drag, 3 periods) with
``workers=1`` and ``workers=2`` (interleaved twice, the machine is shared) and prints
the wall times and the ratio serial/parallel.  About 1-2 minutes on 2 cores.

    python benchmarks/bench_sweep_parallel.py
"""

import time

import numpy as np

from reduced_model import sweeps
from reduced_model.params import TABLE1


def main() -> None:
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
    print(f"serial   (workers=1): {ser:7.2f} s  (runs: {', '.join(f'{t:.2f}' for t in times[1])})")
    print(f"parallel (workers=2): {par:7.2f} s  (runs: {', '.join(f'{t:.2f}' for t in times[2])})")
    print(f"ratio serial/parallel: {ser / par:.2f}")


if __name__ == "__main__":
    main()
