"""Benchmark: α evaluated with all time samples at once vs one time at a time.

Baseline: a loop over the n_t times, each integrating the backbone on the
fine grid (``integrate_fine`` with one time). Candidate: one call with all
n_t times (arrays ``(n_t, n_s + 1)``), as ``kinematics.alpha`` does. Both in
this process, timed interleaved in rounds (the order rotated from round to round,
``timing.interleaved``); prints both medians, the ratio and the two α (equal to
round-off).

    python benchmarks/bench_alpha_vectorised.py [--reps 1.0] [--json]       # ~10 s
"""

import argparse

import numpy as np
from timing import interleaved, medians

from kinematics.alpha import alpha_from_state, period_times
from kinematics.backbone import MidlineState, integrate_fine, quadrature_weights
from kinematics.curvature_law import CurvatureLaw
from kinematics.gaits import GAITS
from undulate_shared.cli import emit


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


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reps", type=float, default=1.0,
                    help="scale of the number of rounds (200 and 40 at 1; > 0)")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    a = ap.parse_args(argv)
    if not a.reps > 0:
        ap.error(f"--reps must be > 0 (got {a.reps})")
    law = CurvatureLaw(GAITS["G0"])
    rows, lines = [], []
    for n_s, n_t, reps in ((128, 32, 200), (512, 64, 40)):
        reps = max(1, round(a.reps * reps))
        med = medians(interleaved({"loop": lambda n_s=n_s, n_t=n_t: alpha_loop(law, n_s, n_t),
                                   "vec": lambda n_s=n_s, n_t=n_t: alpha_vec(law, n_s, n_t)},
                                  reps))
        tb, tc = med["loop"], med["vec"]
        ab, ac = alpha_loop(law, n_s, n_t), alpha_vec(law, n_s, n_t)
        rows.append({"n_s": n_s, "n_t": n_t, "rounds": reps, "loop_s": tb, "vectorised_s": tc, "ratio": tb / tc,
                     "alpha_loop": ab, "alpha_vectorised": ac})
        lines.append(f"n_s={n_s:4d} n_t={n_t:3d}: loop {tb * 1e3:7.3f} ms, vectorised "
                     f"{tc * 1e3:7.3f} ms, ratio {tb / tc:5.1f}x, alpha {ab:.12f} vs {ac:.12f}")
    emit({"rows": rows}, a.json, text="\n".join(lines))


if __name__ == "__main__":
    main()
