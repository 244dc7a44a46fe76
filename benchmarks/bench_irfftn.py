"""Inverse real FFT with and without ``overwrite_x`` (scipy.fft.irfftn), same process.

The periodic Stokes solve transforms its velocity (and, on demand, pressure)
back with ``irfftn``; this times both variants on the grids of the solver
benchmarks (2D 1024 x 512 and 2048 x 1024, 3D 128^3 and 256 x 128 x 128) with 1
and 2 threads.  The ``overwrite_x`` variant needs a fresh input each call: the
copy is timed separately and subtracted.  Prints the medians and the ratio.

    python benchmarks/bench_irfftn.py [--json]
"""

import argparse

import numpy as np
import scipy.fft
from timing import median_time

from kinematics.cli_output import emit


def _median_ms(fn, repeats):
    return 1e3 * median_time(fn, repeats)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    a = ap.parse_args(argv)
    rows, lines = [], []
    for shape, r in (((1024, 512), 31), ((2048, 1024), 11), ((128, 128, 128), 9),
                     ((256, 128, 128), 5)):
        A = scipy.fft.rfftn(np.random.default_rng(0).standard_normal(shape))
        for w in (1, 2):
            copy = _median_ms(lambda A=A: A.copy(), r)
            plain = _median_ms(lambda A=A, w=w, s=shape: scipy.fft.irfftn(A, s=s, workers=w), r)
            over = _median_ms(lambda A=A, w=w, s=shape: scipy.fft.irfftn(A.copy(), s=s, workers=w,
                                                                 overwrite_x=True), r) - copy
            rows.append({"shape": list(shape), "workers": w, "irfftn_ms": plain,
                         "irfftn_overwrite_ms": over, "overwrite_over_plain": over / plain})
            lines.append(f"{'x'.join(map(str, shape)):>12} workers {w}: irfftn {plain:7.2f} ms, "
                         f"overwrite_x {over:7.2f} ms (ratio {over / plain:.2f})")
    emit({"rows": rows}, a.json, text="\n".join(lines))


if __name__ == "__main__":
    main()
