"""``max |u|`` per step: ``np.abs(u).max()`` (baseline) vs ``ib_solver.fluid.operators.max_abs``.

Both on the same 129 x 128 x 128 face array in this process, interleaved; prints
both medians and the ratio (the CFL limit and the blow-up check take it once per
velocity component and step).

    python benchmarks/bench_max_abs.py [--json]
"""

import argparse

import numpy as np
from timing import median_time

from ib_solver.fluid.operators import max_abs
from kinematics.cli_output import emit


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    a = ap.parse_args(argv)
    u = np.random.default_rng(0).standard_normal((129, 128, 128))
    assert max_abs(u) == float(np.abs(u).max())
    tb, tc = [], []
    for _ in range(5):
        tb.append(median_time(lambda: float(np.abs(u).max()), 15))
        tc.append(median_time(lambda: max_abs(u), 15))
    base, cand = float(np.median(tb)), float(np.median(tc))
    emit({"shape": list(u.shape), "numpy_abs_max_s": base, "max_abs_s": cand, "ratio": base / cand},
         a.json, text=f"np.abs(u).max() {base * 1e3:.2f} ms, max_abs {cand * 1e3:.2f} ms, "
                      f"ratio {base / cand:.2f} ({'x'.join(map(str, u.shape))})")


if __name__ == "__main__":
    main()
