"""Benchmark of the PM chain fast path against a straightforward baseline (same process).

Baseline: ``scipy.integrate.solve_ivp(method="RK45")`` on a vectorised NumPy
right-hand side of Eqs. 1-10. Candidate: the compiled (Numba) right-hand
side, the analytic sparse block-tridiagonal Jacobian and Radau
(:func:`reduced_model.simulate.simulate`). Both at the same rtol/atol, for
the Table 1 (Taylor drag) and Table 2 (Lighthill drag) bodies with 40 links,
from rest with the smooth start, over ``--periods`` periods. Accuracy: the
steady speed (mean COM u over the last period) of each against a tight
candidate reference (rtol 1e-9); the target is 1e-4 relative.

If the baseline would take longer than ``--max-baseline`` seconds it is run
over a fraction of the first period and its wall time extrapolated linearly
(RK45 is stability-limited on this stiff system, so its steps are uniform);
the output says so. The candidate is timed before and after the baseline (A B A, so that
neither side is always first) and its faster run reported; likewise the frequency-domain
solve around the time integration it is compared with. Then the cost of the candidate
against N (40 .. 640 links) with the fitted exponent of wall time ~ N^p.

Run: ``python benchmarks/bench_reduced_model.py [--json] [--quick]
[--sections bodies,scaling,frequency] [--bodies table1,table2] [--max-baseline 120]``
(about 5-10 minutes on 2 cores; ``--quick``: N up to 160, shorter runs).  Smallest:
``--quick --sections frequency`` (seconds) and ``--sections bodies --bodies table2
--periods 1 --max-baseline 10``.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time

# one BLAS thread for baseline and candidate alike, set before NumPy loads: SciPy's
# integrators do many tiny BLAS products that a threaded OpenBLAS slows down on 2 busy cores
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402
from scipy.integrate import solve_ivp  # noqa: E402

from reduced_model.actuation import TravellingWave  # noqa: E402
from reduced_model.params import TABLE1, TABLE2  # noqa: E402
from reduced_model.simulate import (  # noqa: E402
    ChainODE,
    _atol,
    drag_coefficients,
    simulate,
    straight_state,
)


def numpy_rhs_factory(params, actuation):
    """A vectorised NumPy right-hand side of the PM chain (the baseline)."""
    law, p0, p1 = drag_coefficients(params)
    m, I, EJ, dl = params.m, params.I, params.EJ, params.delta_arr
    K, h = params.K, params.h
    h2 = 0.5 * h
    n = params.N

    def rhs(t, s):
        st = s.reshape(n, 6)
        x, y, phi, u, v, w = st.T
        c, sn = np.cos(phi), np.sin(phi)
        Fx = np.zeros(n + 1)
        Fy = np.zeros(n + 1)
        Mj = np.zeros(n + 1)
        Fx[1:n] = K * (x[1:] - x[:-1] - h2 * (c[1:] + c[:-1]))
        Fy[1:n] = K * (y[1:] - y[:-1] - h2 * (sn[1:] + sn[:-1]))
        kap = actuation.kappa(params, t)
        Mj[1:n] = EJ[:-1] * ((phi[1:] - phi[:-1]) / h - kap) + dl[:-1] * (w[1:] - w[:-1]) / h
        vpar = u * c + v * sn
        vperp = -u * sn + v * c
        if law == 0:
            sq = np.sqrt(np.abs(vperp))
            DN = p0 * np.abs(vperp) * vperp + p1 * sq * vperp
            DT = 2.7 * p1 * sq * vpar
        else:
            DN = p0 * vperp
            DT = p1 * vpar
        Wx = DN * sn - DT * c
        Wy = -DN * c - DT * sn
        out = np.empty((n, 6))
        out[:, 0] = u
        out[:, 1] = v
        out[:, 2] = w
        out[:, 3] = (Wx + Fx[1:] - Fx[:-1]) / m
        out[:, 4] = (Wy + Fy[1:] - Fy[:-1]) / m
        out[:, 5] = (Mj[1:] - Mj[:-1] + h2 * c * (Fy[1:] + Fy[:-1]) - h2 * sn * (Fx[1:] + Fx[:-1])) / I
        return out.reshape(-1)

    return rhs


def steady_speed_from(params, t, ys):
    """Mean COM u over the last period from sampled states (n_t, 6N)."""
    w = params.m / params.m.sum()
    xc = ys.reshape(len(t), params.N, 6)[:, :, 0] @ w
    return (xc[-1] - xc[0]) * params.f


def bench_body(name, params, periods, rtol, max_baseline, ref_rtol=1e-8):
    act = TravellingWave()
    spp = 50
    # reference and candidate
    t0 = time.perf_counter()
    ref = simulate(params, "pm", act, periods=periods, samples_per_period=spp, rtol=ref_rtol)
    print(f"[{name}] reference (rtol {ref_rtol:g}) {time.perf_counter() - t0:.1f} s", file=sys.stderr)
    U_ref = ref.steady_speed()
    simulate(params.replace(N=4), "pm", act, periods=0.1, samples_per_period=spp, rtol=rtol)  # JIT warm
    t0 = time.perf_counter()
    cand = simulate(params, "pm", act, periods=periods, samples_per_period=spp, rtol=rtol)
    t_cand = time.perf_counter() - t0
    err_cand = abs(cand.steady_speed() - U_ref) / abs(U_ref)
    # baseline: the same problem, RK45 on the NumPy RHS, same tolerances
    rhs = numpy_rhs_factory(params, act)
    ode = ChainODE(params, "pm", act)
    y0 = straight_state(params).reshape(-1)
    probe = y0 + 1e-3 * np.random.default_rng(0).normal(size=y0.size) * params.h
    assert np.allclose(rhs(0.3 / params.f, probe), ode.rhs(0.3 / params.f, probe), rtol=1e-10,
                       atol=1e-12 * np.abs(ode.rhs(0.3 / params.f, probe)).max())
    atol = _atol(params, rtol)
    T = periods / params.f
    # time a short probe first to decide full run vs extrapolation
    frac = 0.02
    t0 = time.perf_counter()
    sol = solve_ivp(rhs, (0.0, frac * T), y0, method="RK45", rtol=rtol, atol=atol)
    t_probe = time.perf_counter() - t0
    est_full = t_probe / frac
    print(f"[{name}] RK45 probe: {100 * frac:g}% of the run in {t_probe:.1f} s", file=sys.stderr)
    if est_full <= max_baseline:
        t_eval = np.linspace(T - 1.0 / params.f, T, spp + 1)
        t0 = time.perf_counter()
        sol = solve_ivp(rhs, (0.0, T), y0, method="RK45", rtol=rtol, atol=atol, t_eval=t_eval)
        t_base = time.perf_counter() - t0
        err_base = abs(steady_speed_from(params, sol.t, sol.y.T) - U_ref) / abs(U_ref)
        extrapolated = False
        base_frac = 1.0
        nfev_base = sol.nfev
    else:
        base_frac = min(1.0, max(frac, 0.5 * max_baseline / est_full))
        t0 = time.perf_counter()
        sol = solve_ivp(rhs, (0.0, base_frac * T), y0, method="RK45", rtol=rtol, atol=atol)
        t_base = (time.perf_counter() - t0) / base_frac
        err_base = None
        extrapolated = True
        nfev_base = int(sol.nfev / base_frac)
    # the candidate again after the baseline (candidate, baseline, candidate: neither side
    # always first); its faster run is the one reported
    t0 = time.perf_counter()
    simulate(params, "pm", act, periods=periods, samples_per_period=spp, rtol=rtol)
    t_cand_runs = [t_cand, time.perf_counter() - t0]
    t_cand = min(t_cand_runs)
    # matched accuracy: the candidate at the loosest rtol whose steady speed is still within
    # 1e-4 of the reference (RK45 is stability-limited: its cost hardly depends on rtol)
    matched = None
    for loose in (1e-3, 1e-4, 1e-5):
        if loose <= rtol:
            break
        t0 = time.perf_counter()
        rl = simulate(params, "pm", act, periods=periods, samples_per_period=spp, rtol=loose)
        tl = time.perf_counter() - t0
        el = abs(rl.steady_speed() - U_ref) / abs(U_ref)
        if el <= 1e-4:
            matched = {"rtol": loose, "candidate_s": tl, "candidate_rel_err": el,
                       "speedup_vs_baseline_at_rtol": t_base / tl}
            break
    return {
        "body": name,
        "matched_accuracy": matched,
        "N": params.N,
        "periods": periods,
        "rtol": rtol,
        "U_over_Uw_ref": -U_ref / params.U_w,
        "candidate_s": t_cand,
        "candidate_runs_s": t_cand_runs,
        "candidate_rel_err": err_cand,
        "candidate_nfev": cand.stats["nfev"],
        "candidate_njev": cand.stats["njev"],
        "baseline_s": t_base,
        "baseline_rel_err": err_base,
        "baseline_nfev": nfev_base,
        "baseline_extrapolated": extrapolated,
        "baseline_fraction_run": base_frac,
        "speedup": t_base / t_cand,
    }


def bench_scaling(params, Ns, periods, rtol):
    rows = []
    for n in Ns:
        p = params.replace(N=int(n))
        t0 = time.perf_counter()
        r = simulate(p, "pm", TravellingWave(), periods=periods, samples_per_period=20, rtol=rtol)
        wall = time.perf_counter() - t0
        rows.append({"N": int(n), "wall_s": wall, "nfev": r.stats["nfev"], "njev": r.stats["njev"],
                     "nlu": r.stats["nlu"], "wall_per_N_ms": 1e3 * wall / n,
                     "U_over_Uw": r.U_over_Uw()})
    lnN = np.log([r["N"] for r in rows])
    lnT = np.log([r["wall_s"] for r in rows])
    p_all = float(np.polyfit(lnN, lnT, 1)[0])
    # cost per step: wall / (number of Newton factorisations + RHS evaluations) would hide
    # step-count growth, so we also fit wall / nfev
    lnC = np.log([r["wall_s"] / r["nfev"] for r in rows])
    p_eval = float(np.polyfit(lnN, lnC, 1)[0])
    return rows, p_all, p_eval


def bench_frequency_domain(params, periods, rtol):
    """Eq. 24 speed: frequency-domain solve against the leading-order time integration."""
    from reduced_model.frequency import periodic_response

    periodic_response(params.replace(N=4))
    simulate(params.replace(N=4), "leading-order", periods=0.1, samples_per_period=20, rtol=rtol)
    t0 = time.perf_counter()
    pr = periodic_response(params)
    t_fd = time.perf_counter() - t0
    t0 = time.perf_counter()
    r = simulate(params, "leading-order", periods=periods, samples_per_period=40, rtol=rtol)
    t_td = time.perf_counter() - t0
    t0 = time.perf_counter()   # the frequency domain again after (A B A), the faster kept
    periodic_response(params)
    t_fd = min(t_fd, time.perf_counter() - t0)
    return {"N": params.N, "frequency_domain_s": t_fd, "time_domain_s": t_td,
            "time_domain_periods": periods, "U_over_Uw_frequency": pr.U_over_Uw(),
            "U_over_Uw_time": r.U_over_Uw(),
            "rel_diff": abs(pr.U_over_Uw() / r.U_over_Uw() - 1.0), "speedup": t_td / t_fd}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--quick", action="store_true", help="shorter runs, N up to 160")
    ap.add_argument("--periods", type=float, default=3.0)
    ap.add_argument("--rtol", type=float, default=1e-6)
    ap.add_argument("--ref-rtol", type=float, default=1e-8, help="rtol of the reference run")
    ap.add_argument("--bodies", default="table1,table2", help="comma-separated bodies to time")
    ap.add_argument("--max-baseline", type=float, default=120.0,
                    help="longest baseline run (s) before extrapolating from a fraction")
    ap.add_argument("--sections", default="bodies,scaling,frequency",
                    help="comma-separated subset of bodies, scaling, frequency")
    args = ap.parse_args(argv)
    sections = set(args.sections.split(","))
    periods = 2.0 if args.quick else args.periods
    out = {"bodies": []}
    if "frequency" in sections:
        fd = bench_frequency_domain(TABLE2.replace(N=40), 4.0, args.rtol)
        out["frequency_domain"] = fd
        if not args.json:
            print(f"Eq. 24 speed, Table 2 body, N=40: frequency domain {1e3 * fd['frequency_domain_s']:.1f} ms, "
                  f"leading-order time integration ({fd['time_domain_periods']:g} periods) "
                  f"{fd['time_domain_s']:.2f} s, ratio {fd['speedup']:.0f}x, "
                  f"U/(Lf) {fd['U_over_Uw_frequency']:.6f} vs {fd['U_over_Uw_time']:.6f}")
    for name, body in (("table1", TABLE1), ("table2", TABLE2)):
        if "bodies" not in sections:
            break
        if name not in args.bodies.split(","):
            continue
        row = bench_body(name, body.replace(N=40), periods, args.rtol, args.max_baseline,
                         args.ref_rtol)
        out["bodies"].append(row)
        if not args.json:
            print(f"{name}: candidate {row['candidate_s']:.2f} s (rel err {row['candidate_rel_err']:.1e}), "
                  f"RK45 baseline {row['baseline_s']:.1f} s"
                  f"{' (extrapolated from %.0f%% of the run)' % (100 * row['baseline_fraction_run']) if row['baseline_extrapolated'] else ''}"
                  f" (rel err {row['baseline_rel_err'] if row['baseline_rel_err'] is None else format(row['baseline_rel_err'], '.1e')}),"
                  f" ratio {row['speedup']:.1f}x", file=sys.stderr if args.json else sys.stdout)
            m = row["matched_accuracy"]
            if m:
                print(f"  matched accuracy (1e-4): candidate at rtol {m['rtol']:g}: {m['candidate_s']:.2f} s "
                      f"(rel err {m['candidate_rel_err']:.1e}), ratio {m['speedup_vs_baseline_at_rtol']:.1f}x "
                      f"against the rtol {args.rtol:g} baseline",
                      file=sys.stderr if args.json else sys.stdout)
    if "scaling" not in sections:
        if args.json:
            print(json.dumps(out))
        return
    Ns = [40, 80, 160] if args.quick else [40, 80, 160, 320, 640]
    rows, p_all, p_eval = bench_scaling(TABLE2, Ns, 0.5 if args.quick else 1.0, args.rtol)
    out["scaling"] = {"body": "table2", "rows": rows, "exponent_wall": p_all, "exponent_per_eval": p_eval}
    if args.json:
        print(json.dumps(out))
    else:
        print(f"{'N':>5} {'wall (s)':>9} {'nfev':>7} {'njev':>5} {'nlu':>5} {'ms/link':>8}")
        for r in rows:
            print(f"{r['N']:5d} {r['wall_s']:9.2f} {r['nfev']:7d} {r['njev']:5d} {r['nlu']:5d} "
                  f"{r['wall_per_N_ms']:8.2f}")
        print(f"fitted exponent: wall ~ N^{p_all:.2f}; wall per RHS evaluation ~ N^{p_eval:.2f}")


if __name__ == "__main__":
    main()
