"""Inverse real FFT with and without ``overwrite_x`` (scipy.fft.irfftn), same process.

The periodic Stokes solve transforms its velocity (and, on demand, pressure)
back with ``irfftn``; this times both variants on the grids of the solver
benchmarks (2D 1024 x 512 and 2048 x 1024, 3D 128^3 and 256 x 128 x 128) with 1
and 2 threads.  The ``overwrite_x`` variant needs a fresh input each call: the
copy is timed as a variant of its own and its median subtracted.  The three (copy,
plain, copy + overwrite) are timed interleaved in rounds, the order rotated from round to
round (``timing.interleaved``).  Prints the medians and the ratio.

    python benchmarks/bench_irfftn.py [--json]          # about 15 s
"""

import argparse

import numpy as np
import scipy.fft
from timing import interleaved, medians

from undulate_shared.cli import emit


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    a = ap.parse_args(argv)
    rows, lines = [], []
    for shape, r in (((1024, 512), 31), ((2048, 1024), 11), ((128, 128, 128), 9),
                     ((256, 128, 128), 5)):
        A = scipy.fft.rfftn(np.random.default_rng(0).standard_normal(shape))
        for w in (1, 2):
            med = medians(interleaved({
                "copy": lambda A=A: A.copy(),
                "plain": lambda A=A, w=w, s=shape: scipy.fft.irfftn(A, s=s, workers=w),
                "over": lambda A=A, w=w, s=shape: scipy.fft.irfftn(A.copy(), s=s, workers=w,
                                                                   overwrite_x=True)}, r))
            copy, plain = 1e3 * med["copy"], 1e3 * med["plain"]
            over = 1e3 * med["over"] - copy
            rows.append({"shape": list(shape), "workers": w, "irfftn_ms": plain,
                         "irfftn_overwrite_ms": over, "overwrite_over_plain": over / plain})
            lines.append(f"{'x'.join(map(str, shape)):>12} workers {w}: irfftn {plain:7.2f} ms, "
                         f"overwrite_x {over:7.2f} ms (ratio {over / plain:.2f})")
    emit({"rows": rows}, a.json, text="\n".join(lines))


if __name__ == "__main__":
    main()
