"""The analysis targets fig4 ... fig9, fig12 of Bhalla et al. (2013): compute, plot, write.

Each ``figN(cfg)`` reads its config block with the block's settings class
(:mod:`reduced_model.config`: defaults; unknown keys and bad values are errors naming the
key), computes with :mod:`reduced_model.passive`, :mod:`reduced_model.modal`
or :mod:`reduced_model.sweeps`, and returns ``(data, fig)``: a nested dict for the HDF5
file and a matplotlib figure laid out like the paper's.  :func:`run_target` is the one
call a Snakemake script makes (``workflow/scripts/rm_analysis.py``); it writes through
:mod:`reduced_model.io` (:func:`~reduced_model.io.write_analysis_h5`,
:func:`~reduced_model.io.save_figure`).  Units are SI unless a key says otherwise.
"""

from __future__ import annotations

import logging
import math
import time
from typing import Any

import numpy as np

from undulate_shared.validation import ParameterError, require_int

from . import modal, passive, sweeps
from .config import block
from .flow import ExternalFlow
from .params import PRESETS, ChainParams

log = logging.getLogger("reduced_model.analyses")


def _cfg(name: str, cfg: dict[str, Any] | None) -> dict[str, Any]:
    """Block ``name`` read by its settings class (:mod:`reduced_model.config`: defaults,
    checks, unknown keys named), as a mapping."""
    return block(name, cfg)


def _preset(value: str, overrides: dict[str, Any]) -> ChainParams:
    """The preset ``value`` (checked by the block's settings) with ``overrides``."""
    return PRESETS[value].replace(**{k: v for k, v in overrides.items() if v is not None})


def _plt():
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt


# ----------------------------------------------------------------------------- Fig. 4
def fig4(cfg=None):
    """Rigid link under a force and a phase-shifted torque: Eq. (33) against integration."""
    c = _cfg("fig4", cfg)
    n_theta = int(c["n_theta"])
    link = passive.RigidLink(L=c["L"], radius=c["radius"])
    F0, tau0, Om = c["F0"], c["tau0"], c["Omega"]
    th_line = np.linspace(-math.pi, math.pi, 361)
    h_line = passive.analytic_speed(link, F0, tau0, Om, th_line)
    th_pts = np.linspace(-math.pi, math.pi, n_theta, endpoint=False) + math.pi / n_theta
    u_num = np.array([passive.simulate_forced_link(link, F0, tau0, Om, th, periods=c["periods"],
                                                   samples_per_period=c["samples_per_period"]).U
                      for th in th_pts])
    u_ana = passive.analytic_speed(link, F0, tau0, Om, th_pts)
    th0 = passive.zero_speed_phase(link, F0, tau0, Om)
    scale = np.max(np.abs(h_line))
    err = np.abs(u_num - u_ana)
    summary = {"max_abs_error": float(err.max()), "max_rel_error_vs_peak": float(err.max() / scale),
               "max_rel_error": float(np.max(err / np.maximum(np.abs(u_ana), 1e-30))),
               "theta_zero": th0, "H_at_theta_zero": float(passive.analytic_speed(link, F0, tau0, Om, th0))}
    log.info("fig4: %s", summary)
    plt = _plt()
    fig, ax = plt.subplots(figsize=(5, 3.6))
    ax.plot(th_line, h_line * 1e3, "-", color="k", label="analytical (Eq. 33)")
    ax.plot(th_pts, u_num * 1e3, "o", color="C3", label="numerical (Eqs. 25-27)")
    ax.axhline(0, color="0.7", lw=0.5)
    ax.set_xlabel(r"phase difference $\vartheta$ (rad)")
    ax.set_ylabel(r"$U_{\rm swim}$ (mm/s)")
    ax.legend(frameon=False, fontsize=8)
    data = {"link": link.describe(),
            "forcing": {"F0": F0, "tau0": tau0, "Omega": Om,
                        "units": {"F0": "N", "tau0": "N m", "Omega": "rad/s"}},
            "curve": {"theta": th_line, "U": h_line, "units": {"theta": "rad", "U": "m/s"}},
            "points": {"theta": th_pts, "U_numerical": u_num, "U_analytic": u_ana,
                       "units": {"theta": "rad", "U_numerical": "m/s", "U_analytic": "m/s"}},
            "summary": summary}
    return data, fig


# ----------------------------------------------------------------------------- Fig. 5
def fig5(cfg=None):
    """Trajectory of a rigid link in the travelling transverse flow; Eq. (41) check."""
    c = _cfg("fig5", cfg)
    link = passive.RigidLink(L=c["L"], radius=c["radius"])
    lam = float(c["wavelength_over_L"]) * link.L
    flow = ExternalFlow(A_f=c["A_f"], f=c["f"], wavelength=lam)
    run = passive.simulate_link_in_flow(link, flow, periods=c["periods"],
                                        samples_per_period=c["samples_per_period"])
    pred = passive.flow_link_prediction(link, flow)
    summary = {"U_simulated": run.U, "U_eq41_from_run": run.extra["U_eq41"],
               "inertia_term": float(run.extra["inertia_term"]), "U_eq41_analytic": pred,
               "rel_error_analytic": abs(run.U - pred) / abs(pred) if pred else float("nan"),
               "rel_gap_eq41_run": abs(run.extra["U_eq41"] - run.U) / abs(run.U) if run.U else float("nan")}
    log.info("fig5: %s", summary)
    plt = _plt()
    fig, ax = plt.subplots(figsize=(5, 3.6))
    ax.plot(run.x * 1e3, run.y * 1e3, "-", lw=0.8)
    ax.plot(run.x[0] * 1e3, run.y[0] * 1e3, "ko", ms=3)
    ax.set_xlabel("x of the centre of mass (mm)")
    ax.set_ylabel("y of the centre of mass (mm)")
    ax.ticklabel_format(useOffset=False)
    data = {"link": link.describe(),
            "flow": {"A_f": flow.A_f, "f": flow.f, "wavelength": flow.wavelength,
                     "units": {"A_f": "m/s", "f": "Hz", "wavelength": "m"}},
            "trajectory": {"t": run.t, "x": run.x, "y": run.y, "phi": run.phi, "u": run.u,
                           "units": {"t": "s", "x": "m", "y": "m", "phi": "rad", "u": "m/s"}},
            "summary": summary}
    return data, fig


# ----------------------------------------------------------------------------- Fig. 6
def fig6(cfg=None):
    """The passive flexible body in the flow (Eqs. 42-45): snapshots and COM velocity."""
    c = _cfg("fig6", cfg)
    p = _preset(c["preset"], {"N": c["N"], "E": c["E"], "delta": c["delta"], "drag": "lighthill",
                              "lighthill_length": c["lighthill_length"]})
    lam = float(c["wavelength_over_L"]) * p.L
    flow = ExternalFlow(A_f=c["A_f"], f=c["f"], wavelength=lam)
    n_snap = int(c["n_snapshots"])
    run = passive.flexible_body_in_flow(p, flow, periods=c["periods"],
                                        samples_per_period=c["samples_per_period"], rtol=c["rtol"])
    res = run.result
    summary = {"U_simulated": run.U, "U_eq45": run.U_eq45, "inertia_term": run.inertia_term,
               "rel_gap_eq45": abs(run.U_eq45 - run.U) / abs(run.U) if run.U else float("nan"),
               "rel_gap_eq45_with_inertia": abs(run.U_eq45 - run.inertia_term - run.U) / abs(run.U)
               if run.U else float("nan"),
               "max_abs_phi": float(np.abs(res.phi).max()), "wall_s": res.stats.get("wall_s", 0.0)}
    log.info("fig6: %s", summary)
    idx = np.linspace(0, res.t.size - 1, n_snap).round().astype(int)
    plt = _plt()
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 3.8))
    cmap = plt.get_cmap("viridis")
    for k, i in enumerate(idx):
        # the chain as the polyline of its link ends
        xe = np.concatenate([res.x[i] - 0.5 * p.h * np.cos(res.phi[i]),
                             [res.x[i, -1] + 0.5 * p.h * np.cos(res.phi[i, -1])]])
        ye = np.concatenate([res.y[i] - 0.5 * p.h * np.sin(res.phi[i]),
                             [res.y[i, -1] + 0.5 * p.h * np.sin(res.phi[i, -1])]])
        ax1.plot(xe * 100, ye * 100, "-", color=cmap(k / max(1, n_snap - 1)),
                 label=f"t = {res.t[i]:.1f} s")
    ax1.set_xlabel("x (cm)")
    ax1.set_ylabel("y (cm)")
    ax1.set_aspect("equal", adjustable="datalim")
    ax1.legend(frameon=False, fontsize=6, ncol=2)
    ax1.set_title("(a)", loc="left")
    ax2.plot(res.t, res.com_u * 1e3, label="U (axial)")
    ax2.plot(res.t, res.com_v * 1e3, label="V (transverse)", lw=0.8)
    ax2.set_xlabel("t (s)")
    ax2.set_ylabel("COM velocity (mm/s)")
    ax2.legend(frameon=False, fontsize=8)
    ax2.set_title("(b)", loc="left")
    fig.tight_layout()
    data = {"params": {k: (v if not isinstance(v, list) else np.asarray(v))
                       for k, v in p.to_dict().items()},
            "flow": {"A_f": flow.A_f, "f": flow.f, "wavelength": flow.wavelength,
                     "units": {"A_f": "m/s", "f": "Hz", "wavelength": "m"}},
            "run": {"t": res.t, "x": res.x, "y": res.y, "phi": res.phi, "com_u": res.com_u,
                    "com_v": res.com_v, "snapshot_index": idx,
                    "units": {"t": "s", "x": "m", "y": "m", "phi": "rad", "com_u": "m/s",
                              "com_v": "m/s"}},
            "summary": summary}
    return data, fig


# ----------------------------------------------------------------------------- Fig. 7
def fig7(cfg=None):
    """Modal analysis of the Table 2 body: mode shapes (a) and forced-response weights (b)."""
    c = _cfg("fig7", cfg)
    p = _preset(c["preset"], {"N": c["N"]})
    res = modal.modal_analysis(p)
    # bounded by the underdamped modes the analysis finds (the settings check the rest)
    n_shapes = require_int("reduced_model.fig7.n_shapes", c["n_shapes"], 1, res.n_underdamped)
    n_w = min(int(c["n_weights"]), res.n_underdamped)
    om_f = 2 * np.pi * p.f
    yh = modal.forced_response(res, om_f, modal.travelling_wave_kappa_hat(p))
    weights, contrib = modal.mode_weights(res, yh)
    recon = float(np.abs(contrib.sum(axis=1) - yh).max() / np.abs(yh).max())
    s = (np.arange(p.N) + 0.5) * p.h
    shapes = np.array([res.mode_shape(k) for k in range(n_shapes)])
    summary = {"n_underdamped": res.n_underdamped, "n_overdamped": res.n_overdamped,
               "n_rigid": res.n_rigid, "omega_1": float(res.omega[0]),
               "omega_2": float(res.omega[1]) if res.n_underdamped > 1 else float("nan"),
               "freq_hz_1": float(res.freq_hz[0]),
               "freq_hz_2": float(res.freq_hz[1]) if res.n_underdamped > 1 else float("nan"),
               "forcing_hz": p.f, "reconstruction_rel_error": recon,
               # heuristic split: joint-spring (penalty) modes sit near sqrt(K/m)
               "penalty_omega_scale": float(np.sqrt(p.K / p.m.max())),
               "n_underdamped_below_half_penalty_scale":
                   int(np.sum(res.omega < 0.5 * np.sqrt(p.K / p.m.max())))}
    log.info("fig7: %s", summary)
    plt = _plt()
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 3.8))
    marks = ["o", "s", "D", "^", "v"]
    for k in range(n_shapes):
        ax1.plot(s / p.L, shapes[k], "-" + marks[k % len(marks)], ms=3,
                 label=f"mode {k + 1}: {res.freq_hz[k]:.0f} Hz")
    ax1.axhline(0, color="0.7", lw=0.5)
    ax1.set_xlabel("s / L")
    ax1.set_ylabel("transverse displacement (normalised)")
    ax1.legend(frameon=False, fontsize=8)
    ax1.set_title("(a)", loc="left")
    ax2.bar(np.arange(1, n_w + 1), weights[:n_w] / weights.max(), color="C0")
    ax2.set_xlabel("underdamped mode number")
    ax2.set_ylabel("weight (normalised)")
    ax2.set_title("(b)", loc="left")
    fig.tight_layout()
    d = res.to_dict()
    data = {"modal": {"n_underdamped": res.n_underdamped, "n_overdamped": res.n_overdamped,
                      "n_rigid": res.n_rigid, "omega": res.omega, "freq_hz": res.freq_hz,
                      "omega_undamped": res.omega_undamped, "damping_ratio": res.damping_ratio,
                      "eigenvalues_real": np.asarray(d["eigenvalues"]["real"]),
                      "eigenvalues_imag": np.asarray(d["eigenvalues"]["imag"]),
                      "units": {"omega": "rad/s", "freq_hz": "Hz", "omega_undamped": "rad/s",
                                "eigenvalues_real": "1/s", "eigenvalues_imag": "1/s"}},
            "shapes": {"s": s, "shapes": shapes, "units": {"s": "m"}},
            "weights": {"underdamped": weights, "forcing_hz": p.f,
                        "units": {"underdamped": "m"}},
            "summary": summary}
    return data, fig


# ----------------------------------------------------------------------------- Fig. 8
def fig8(cfg=None):
    """Weights of free-free Euler-Bernoulli modes in the nonlinear high-Re PM deformation."""
    from .simulate import simulate

    c = _cfg("fig8", cfg)
    p = _preset(c["preset"], {"N": c["N"]})
    n_modes = int(c["n_modes"])
    periods = float(c["periods"])
    res = simulate(p, model="pm", periods=periods, samples_per_period=c["samples_per_period"],
                   rtol=c["rtol"])
    t, s, w = modal.body_frame_deflection(res, periods=1.0)
    coeffs, resid = modal.project_on_beam_modes(s, w, p.L, n_modes)
    amp = np.abs(coeffs).max(axis=0)
    elastic = amp[2:]
    summary = {"U_over_Uw": res.U_over_Uw(), "max_residual_m": float(resid.max()),
               "max_deflection_m": float(np.abs(w).max()),
               "dominant_mode": int(np.argmax(elastic)) + 1,
               "share_first_three": float(np.sum(elastic[:3] ** 2) / np.sum(elastic**2))}
    log.info("fig8: %s", summary)
    plt = _plt()
    fig, ax = plt.subplots(figsize=(5, 3.6))
    modes = np.arange(1, n_modes + 1)
    ax.bar(modes, elastic / elastic.max(), color="C0")
    ax.set_xticks(modes)  # mode numbers are integers: one tick per bar, no 0.5 steps
    ax.set_xlabel("Euler-Bernoulli mode number")
    ax.set_ylabel("weight (normalised)")
    data = {"coefficients": {"t": t, "coeffs": coeffs, "residual": resid, "amplitude": amp,
                             "units": {"t": "s", "coeffs": "m", "residual": "m", "amplitude": "m"},
                             "columns": "rigid translation, rigid rotation, elastic modes 1..n"},
            "beam": {"betaL": modal.euler_bernoulli_roots(n_modes), "s": s},
            "deflection": {"w": w, "units": {"w": "m"}},
            "summary": summary}
    return data, fig


# ----------------------------------------------------------------------------- Figs. 9, 12
def _periodic_data(sw: sweeps.SweepResult) -> dict[str, Any]:
    """Per-point convergence and Floquet multipliers of a periodic sweep (HDF5 group)."""
    n = sw.values.size
    info = sw.periodic if sw.periodic else [{} for _ in range(n)]

    def col(key, default=np.nan, dtype=float):
        return np.array([d.get(key, default) for d in info], dtype=dtype)

    k = max([np.asarray(d.get("multipliers", [])).size for d in info] + [0])
    mult = np.full((n, k), np.nan, complex)
    for i, d in enumerate(info):
        m = np.asarray(d.get("multipliers", []))
        mult[i, :m.size] = m
    used = [d.get("method_used", "march") if d else "march" for d in info]
    return {"method_used": np.array(used, dtype="S8"),
            "periodic_accepted": sw.periodic_converged.astype(np.int8),
            "converged": col("converged", False, np.int8),
            "stable": col("stable", False, np.int8),
            "residual": col("residual"), "iterations": col("iterations", -1, np.int64),
            "n_monodromy": col("n_monodromy", -1, np.int64),
            "n_periods": col("n_periods", -1, np.int64),
            "warmup_periods": col("warmup_periods", -1, np.int64),
            "var_steps": col("var_steps", -1, np.int64),
            "picard_periods": col("picard_periods", -1, np.int64),
            "floquet_exact": col("floquet_exact", False, np.int8),
            "floquet_residual": col("floquet_residual"),
            "tol_used": col("tol_used"), "rtol_used": col("rtol_used"),
            "warm_started": col("warm_started", False, np.int8),
            "escaped": col("escaped", False, np.int8),
            "solve_wall_s": col("wall_s"), "U_over_Uw_orbit": col("U_over_Uw"),
            "rotation_per_period": col("rotation_rad"),
            "max_multiplier": col("max_multiplier"),
            "multipliers_real": mult.real, "multipliers_imag": mult.imag,
            "units": {"rotation_per_period": "rad", "solve_wall_s": "s"}}


def _sweep_data(sw: sweeps.SweepResult, unit: str) -> dict[str, Any]:
    return {"values": sw.values, "U_over_Uw": sw.U_over_Uw, "alpha": sw.alpha,
            "alpha_hat": sw.alpha_hat, "shapes": sw.shapes, "wall_s": sw.wall_s,
            "periods_run": sw.periods_run, "last_change": sw.last_change,
            "settled": sw.settled.astype(np.int8),
            "periodic": _periodic_data(sw),
            "name": sw.name, "meta": {k: v for k, v in sw.meta.items() if k != "actuation"},
            "units": {"values": unit, "U_over_Uw": "1", "alpha": "m/s", "alpha_hat": "1",
                      "shapes": "m", "wall_s": "s"}}


def _sweep_summary(sw: sweeps.SweepResult) -> dict[str, Any]:
    """Convergence counts of a sweep for the log and the summary."""
    if not sw.periodic:
        return {"method": sw.method}
    acc = sw.periodic_converged
    return {"method": sw.method, "n_periodic": int(acc.sum()), "n_fallback": int((~acc).sum()),
            "fallback_values": sw.values[~acc].tolist(),
            "max_residual": float(np.nanmax([d.get("residual", np.nan) for d in sw.periodic])),
            "max_multiplier": float(np.nanmax(sw.max_multiplier))}


def fig9(cfg=None):
    """Wave efficiency U/(L f) against the forcing frequency, body shapes as insets."""
    c = _cfg("fig9", cfg)
    p = _preset(c["preset"], {"N": c["N"], "B": c["B"]})
    n_ins = int(c["n_insets"])
    method = c["method"]
    sw = sweeps.frequency_sweep(p, c["freqs"], periods=c["periods"],
                                samples_per_period=c["samples_per_period"], rtol=c["rtol"],
                                workers=c["workers"], max_periods=c["max_periods"], tol=c["tol"],
                                method=method)
    fpk, upk = sw.peak
    summary = {"peak_f_hz": fpk, "peak_U_over_Uw": upk, "total_wall_s": float(sw.wall_s.sum()),
               "max_periods_run": float(sw.periods_run.max()),
               "unsettled_f_hz": sw.values[~sw.settled].tolist(), **_sweep_summary(sw)}
    if not np.all(sw.settled):
        log.warning("fig9: speed not settled within max_periods at f = %s Hz",
                    sw.values[~sw.settled].tolist())
    log.info("fig9: %s", summary)
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6, 4.2))
    ax.plot(sw.values, sw.U_over_Uw, "-o", ms=4)
    ax.set_xlabel("forcing frequency f (Hz)")
    ax.set_ylabel(r"$U/U_{\rm w}$")
    ax.set_ylim(bottom=min(0.0, sw.U_over_Uw.min() * 1.1), top=max(sw.U_over_Uw.max() * 1.6, 1e-3))
    n_ins = min(n_ins, sw.values.size)
    if n_ins:
        pick = np.unique(np.linspace(0, sw.values.size - 1, n_ins).round().astype(int))
        for k, i in enumerate(pick):
            ins = ax.inset_axes([0.02 + k * 0.245, 0.70, 0.22, 0.27])
            for snap in sw.shapes[i][:: max(1, sw.shapes.shape[1] // 4)]:
                ins.plot(snap[:, 0] / p.L, snap[:, 1] / p.L, lw=0.8)
            ins.set_title(f"{sw.values[i]:g} Hz", fontsize=7)
            ins.set_xticks([])
            ins.set_yticks([])
            ins.set_aspect("equal", adjustable="datalim")
    data = {"sweep": _sweep_data(sw, "Hz"), "summary": summary}
    return data, fig


def fig12(cfg=None):
    """U/(L f) and alpha against E: travelling wave (a), observed optimal kinematics (b)."""
    from .actuation import TravellingWave

    c = _cfg("fig12", cfg)
    p = _preset(c["preset"], {"N": c["N"], "B": c["B"]})
    e_min, e_max = float(c["E_min"]), float(c["E_max"])
    n_e = int(c["n_E"])
    n_h = int(c["n_harmonics"])
    E = np.logspace(math.log10(e_min), math.log10(e_max), n_e)
    method = c["method"]
    kw = {"periods": c["periods"], "samples_per_period": c["samples_per_period"],
          "rtol": c["rtol"], "workers": c["workers"], "max_periods": c["max_periods"],
          "tol": c["tol"], "method": method}
    sa = sweeps.stiffness_sweep(p, E, **kw)
    e_opt = sa.peak[0]
    opt = sweeps.run_point(p.replace(E=e_opt), TravellingWave(), c["periods"],
                           c["samples_per_period"], c["rtol"], 2, c["max_periods"], c["tol"],
                           method=method)[-1]
    coeffs = sweeps.fit_observed_curvature(opt, n_h)
    act = sweeps.FourierCurvature(coeffs)
    sb = sweeps.stiffness_sweep(p, E, actuation=act, **kw)
    # does the body actuated with the observed curvature move as the optimum of (a)?
    # (the stiffest point should; the peak of (b) is a different, faster gait)
    follow = {}
    for tag, e in (("b_at_E_max", float(E[-1])), ("b_at_E_opt", e_opt)):
        rb = sweeps.run_point(p.replace(E=e), act, c["periods"], c["samples_per_period"],
                              c["rtol"], 2, c["max_periods"], c["tol"], method=method)[-1]
        follow[tag] = {"E": e, **sweeps.follow_difference(rb, opt),
                       "units": {"E": "Pa", "angle_max_rad": "rad", "kappa_max_rel": "1",
                                 "kappa_rms_rel": "1", "lateral_max_over_L": "1",
                                 "lateral_rms_over_L": "1", "U_over_Uw": "1",
                                 "U_over_Uw_ref": "1", "speed_rel": "1"}}
    summary = {"a_peak_E": e_opt, "a_peak_U_over_Uw": sa.peak[1],
               "a_alpha_hat_at_peak": float(sa.alpha_hat[sa.i_peak]),
               "a_U_over_Uw_at_Emax": float(sa.U_over_Uw[-1]),
               "b_peak_E": sb.peak[0], "b_peak_U_over_Uw": sb.peak[1],
               "b_U_over_Uw_at_Emax": float(sb.U_over_Uw[-1]),
               "source_U_over_Uw": float(opt.U_over_Uw()),
               "follow": {k: {kk: vv for kk, vv in v.items() if kk != "units"}
                          for k, v in follow.items()},
               "total_wall_s": float(sa.wall_s.sum() + sb.wall_s.sum()),
               "unsettled_E_a": sa.values[~sa.settled].tolist(),
               "unsettled_E_b": sb.values[~sb.settled].tolist(),
               "a_periodic": _sweep_summary(sa), "b_periodic": _sweep_summary(sb)}
    log.info("fig12: %s", summary)
    plt = _plt()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for ax, sw, lab in ((axes[0], sa, "(a) travelling-wave $\\kappa_i$"),
                        (axes[1], sb, "(b) $\\kappa_i$ = kinematics observed at the optimum of (a)")):
        (hu,) = ax.semilogx(sw.values, sw.U_over_Uw, "-s", color="C0", ms=4,
                            label=r"$U/U_{\rm w}$, left axis (filled squares, solid line)")
        ax.set_xlabel("Young's modulus E (Pa)")
        ax.set_ylabel(r"$U/U_{\rm w}$", color="C0")
        tw = ax.twinx()
        (ha,) = tw.semilogx(sw.values, sw.alpha_hat, "--s", color="C3", ms=4, mfc="none",
                            label=r"$\alpha/(Lf)$, right axis (open squares, dashed line)")
        tw.set_ylabel(r"$\alpha/(Lf) = -\sum\langle v_i\phi_i\rangle/(N L f)$", color="C3")
        ax.set_title(lab, loc="left", fontsize=9)
    # (b): the speed of the run the curvature was taken from, which a body stiff enough
    # to follow that curvature repeats (labelled in place: the legend is for the markers)
    u_src = float(opt.U_over_Uw())
    axes[1].axhline(u_src, color="0.45", ls=":", lw=1.0)
    axes[1].text(sb.values[0], u_src * 0.985, f"optimum of (a): {u_src:.3f}", va="top",
                 ha="left", fontsize=8, color="0.3")
    # filled vs open markers encode the quantity (swimming speed vs alpha), not a run status
    fig.tight_layout(rect=(0, 0.08, 1, 1))
    fig.legend([hu, ha], [hu.get_label(), ha.get_label()], loc="lower center", ncol=2,
               fontsize=9, frameon=False)
    data = {"a": _sweep_data(sa, "Pa"), "b": _sweep_data(sb, "Pa"),
            "observed_kappa": {"E_opt": e_opt, "coeffs_real": coeffs.real, "coeffs_imag": coeffs.imag,
                               "units": {"E_opt": "Pa", "coeffs_real": "1/m", "coeffs_imag": "1/m"}},
            "follow": follow,
            "summary": summary}
    return data, fig


TARGETS = {"fig4": fig4, "fig5": fig5, "fig6": fig6, "fig7": fig7, "fig8": fig8, "fig9": fig9,
           "fig12": fig12}


def run_target(name: str, cfg: dict[str, Any] | None, png: str, pdf: str, h5: str) -> dict[str, Any]:
    """Compute target ``name`` with config block ``cfg`` and write its PNG, PDF and HDF5.

    Returns the target's summary dict.
    """
    from .io import save_figure, write_analysis_h5

    if name not in TARGETS:
        raise ParameterError(f"target must be one of {', '.join(TARGETS)}; got {name!r}")
    t0 = time.perf_counter()
    data, fig = TARGETS[name](cfg)
    wall = time.perf_counter() - t0
    data.setdefault("summary", {})["wall_s_total"] = wall
    write_analysis_h5(h5, data, attrs={"target": name, "config": dict(cfg or {}),
                                       "source": "Bhalla, Griffith & Patankar (2013)"})
    save_figure(fig, png, pdf, close=True)
    log.info("%s done in %.1f s", name, wall)
    return data["summary"]
