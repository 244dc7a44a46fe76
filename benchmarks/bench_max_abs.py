"""``max |u|`` per step: ``np.abs(u).max()`` (baseline) vs ``ib_solver.fluid.operators.max_abs``.

Both on the same 129 x 128 x 128 face array in this process, interleaved in blocks of 15
calls whose order alternates ABBA (``timing.order``), medians of the blocks; prints
both medians and the ratio (the CFL limit and the blow-up check take it once per
velocity component and step).

    python benchmarks/bench_max_abs.py [--json]
"""

import argparse

import numpy as np
from timing import median_time, order

from ib_solver.fluid.operators import max_abs
from undulate_shared.cli import emit


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    a = ap.parse_args(argv)
    u = np.random.default_rng(0).standard_normal((129, 128, 128))
    assert max_abs(u) == float(np.abs(u).max())
    tb, tc = [], []
    blocks = {"base": (tb, lambda: float(np.abs(u).max())), "cand": (tc, lambda: max_abs(u))}
    for k in range(6):  # blocks of 15 calls, the order ABBA… (timing.order)
        for name in order(blocks, k):
            store, fn = blocks[name]
            store.append(median_time(fn, 15))
    base, cand = float(np.median(tb)), float(np.median(tc))
    emit({"shape": list(u.shape), "numpy_abs_max_s": base, "max_abs_s": cand, "ratio": base / cand},
         a.json, text=f"np.abs(u).max() {base * 1e3:.2f} ms, max_abs {cand * 1e3:.2f} ms, "
                      f"ratio {base / cand:.2f} ({'x'.join(map(str, u.shape))})")


if __name__ == "__main__":
    main()
