"""Benchmark: α evaluated with all time samples at once vs one time at a time.

Baseline: a loop over the n_t times, each integrating the backbone on the
fine grid (``integrate_fine`` with one time). Candidate: one call with all
n_t times (arrays ``(n_t, n_s + 1)``), as ``kinematics.alpha`` does. Both in
this process; prints both times, the ratio and the two α (equal to round-off).

    python benchmarks/kin_alpha_vectorised.py [--json]       # ~10 s
"""

import argparse
import time

import numpy as np

from kinematics.alpha import alpha_from_state, period_times
from kinematics.backbone import MidlineState, integrate_fine, quadrature_weights
from kinematics.cli_output import emit
from kinematics.curvature_law import CurvatureLaw
from kinematics.gaits import GAITS


def alpha_loop(law, n_s, n_t):
    t = period_times(law, n_t, 5.0)
    parts = [integrate_fine(law, np.array([tk]), n_s) for tk in t]
    st = MidlineState(parts[0].s, t, *(np.concatenate([getattr(p, n) for p in parts]) for n in
                                       ("x", "y", "theta", "x_t", "y_t", "theta_t")))
    return alpha_from_state(st, quadrature_weights(st.s), law.L, law.f)


def alpha_vec(law, n_s, n_t):
    t = period_times(law, n_t, 5.0)
    st = integrate_fine(law, t, n_s)
    return alpha_from_state(st, quadrature_weights(st.s), law.L, law.f)


def bench(fun, law, n_s, n_t, reps):
    fun(law, n_s, n_t)
    t0 = time.perf_counter()
    for _ in range(reps):
        a = fun(law, n_s, n_t)
    return (time.perf_counter() - t0) / reps, a


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    a = ap.parse_args(argv)
    law = CurvatureLaw(GAITS["G0"])
    rows, lines = [], []
    for n_s, n_t, reps in ((128, 32, 200), (512, 64, 40)):
        tb, ab = bench(alpha_loop, law, n_s, n_t, reps)
        tc, ac = bench(alpha_vec, law, n_s, n_t, reps)
        rows.append({"n_s": n_s, "n_t": n_t, "loop_s": tb, "vectorised_s": tc, "ratio": tb / tc,
                     "alpha_loop": ab, "alpha_vectorised": ac})
        lines.append(f"n_s={n_s:4d} n_t={n_t:3d}: loop {tb * 1e3:7.3f} ms, vectorised "
                     f"{tc * 1e3:7.3f} ms, ratio {tb / tc:5.1f}x, alpha {ab:.12f} vs {ac:.12f}")
    emit({"rows": rows}, a.json, text="\n".join(lines))


if __name__ == "__main__":
    main()
