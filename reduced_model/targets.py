"""The chain-model artefacts of the paper: Fig. 2, Fig. 3 and Table 3.

Each ``make_*`` function takes the target's config block (``reduced_model:
fig2|fig3|table3`` of ``config/config.yaml``; omitted keys take the defaults of
:mod:`reduced_model.config`), runs the study, draws the figure and writes the outputs through
:mod:`reduced_model.io`. Speeds in the figures are the COM velocities over
the wave speed L f, the forward one positive head-first (``U = -u_com``),
against t f.

* Fig. 2: Table 1 body, Taylor drag, travelling wave B = 2.5 and 3.5 cm;
  PM (solid) and constrained (dashed).
* Fig. 3: Table 2 body, Lighthill ("leading-order") drag in all three models:
  constrained (solid), PM (circles), leading order (dashed).
* Table 3: PM, Table 1 body, B = 2.5 cm, Taylor drag; the six cycle-averaged
  power terms of Eqs. 46-48 for each Young's modulus.
"""

from __future__ import annotations

import logging
import time
from typing import Any

import numpy as np

from undulate_shared.validation import ParameterError

from . import io
from .actuation import TravellingWave
from .config import block
from .params import TABLE1, TABLE2
from .power import TERMS, power_budget
from .simulate import simulate

log = logging.getLogger(__name__)

def _cfg(name: str, cfg: dict[str, Any] | None) -> dict[str, Any]:
    """Block ``name`` (``fig2``, ``fig3``, ``table3``) read by its settings class
    (:mod:`reduced_model.config`: defaults, checks, unknown keys named), as a mapping."""
    return block(name, cfg)


def _speeds(res) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    uw = res.params.U_w
    return res.t * res.params.f, -res.com_u / uw, res.com_v / uw


def _run(params, model, c, progress=True):
    t0 = time.perf_counter()
    res = simulate(params, model, actuation=TravellingWave(), periods=c["periods"],
                   samples_per_period=int(c["samples_per_period"]), rtol=float(c["rtol"]),
                   progress=progress)
    log.info("%s N=%d B=%.4g E=%.4g drag=%s: U/(Lf) = %.5f (%.1f s)", model, params.N, params.B,
             float(np.mean(params.E_arr)), params.drag, res.U_over_Uw(), time.perf_counter() - t0)
    return res


# ------------------------------------------------------------------ Fig. 2
def fig2_data(cfg: dict[str, Any] | None = None):
    """Runs of Fig. 2: {"B=0.025/pm": ChainResult, "B=0.025/constrained": ..., ...}."""
    c = _cfg("fig2", cfg)
    runs = {}
    for B in c["amplitudes"]:
        p = TABLE1.replace(N=int(c["N"]), B=float(B))
        for model in ("pm", "constrained"):
            runs[f"B={B:g}/{model}"] = _run(p, model, c)
    return c, runs


def plot_fig2(c, runs):
    import matplotlib.pyplot as plt

    amps = c["amplitudes"]
    fig, axes = plt.subplots(1, len(amps), figsize=(5.2 * len(amps), 4.0), sharey=True, squeeze=False)
    for ax, B, tag in zip(axes[0], amps, "abcdefgh", strict=False):
        # PM: wide pale solid lines; constrained: thin dark dashed lines drawn on top
        for model, ls, lw, cu, cv in (("pm", "-", 2.6, "0.6", "lightsteelblue"),
                                      ("constrained", "--", 1.0, "k", "tab:blue")):
            tf, U, V = _speeds(runs[f"B={B:g}/{model}"])
            lab = "PM" if model == "pm" else "constrained [28]"
            ax.plot(tf, U, ls, color=cu, lw=lw, label=f"U/U$_w$ {lab}")
            ax.plot(tf, V, ls, color=cv, lw=lw, label=f"V/U$_w$ {lab}")
        ax.set_title(f"({tag}) B = {100 * B:g} cm")
        ax.set_xlabel("t f")
        ax.axhline(0, color="0.8", lw=0.5)
    axes[0, 0].set_ylabel("COM velocity / U$_w$")
    # one figure-level legend below the panels: it covers no curve of any panel
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.tight_layout(rect=(0, 0.09, 1, 1))
    fig.legend(handles, labels, loc="lower center", ncol=4, fontsize=9, frameon=False)
    return fig


def fig2_steady(c) -> dict[str, dict[str, Any]]:
    """Steady PM speeds of Fig. 2's bodies from the periodic orbit (``steady``)."""
    from .periodic import periodic_orbit

    out = {}
    for B in c["amplitudes"]:
        p = TABLE1.replace(N=int(c["N"]), B=float(B))
        pr = periodic_orbit(p, TravellingWave())
        info = pr.summary()
        info["multipliers"] = np.asarray(pr.multipliers[:8])
        out[f"B={B:g}/pm"] = info
        log.info("B=%.4g PM periodic orbit: U/(Lf) = %.6f (converged %s, residual %.2g, "
                 "|mu|max %.4f)", B, pr.U_over_Uw, pr.converged, pr.residual, pr.max_multiplier)
    return out


def make_fig2(cfg, png, pdf, h5, vtk=None) -> dict[str, float]:
    """Fig. 2: compute, draw, write PNG, PDF, HDF5 (and the PM chain motion as VTKHDF).

    With ``steady`` (default) the PM steady speed of each amplitude is also solved for as
    a periodic orbit (:func:`reduced_model.periodic.periodic_orbit`): the figure shows the
    start-up from rest over ``periods`` periods, the orbit is where it is heading.
    """
    c, runs = fig2_data(cfg)
    summary = {k: r.U_over_Uw() for k, r in runs.items()}
    steady = fig2_steady(c) if c["steady"] else {}
    for k, info in steady.items():
        summary[f"{k} periodic orbit"] = info["U_over_Uw"] if info["converged"] else float("nan")
    fig = plot_fig2(c, runs)
    io.save_figure(fig, png, pdf)
    tables, table_attrs = {}, {}
    for k, info in steady.items():
        tag = k.replace("/", "_")
        for part in ("real", "imag"):
            tables[f"periodic_{tag}_multipliers_{part}"] = getattr(info["multipliers"], part)
            table_attrs[f"periodic_{tag}_multipliers_{part}"] = (
                "1", f"{part} part of the Floquet multipliers of the {k} periodic orbit")
    io.write_results_h5(h5, {k.replace("/", "_"): r for k, r in runs.items()},
                        attrs={"figure": "Fig. 2", "config": c, "U_over_Uw": summary,
                               "periodic": {k: {kk: vv for kk, vv in v.items()
                                                if kk != "multipliers"}
                                            for k, v in steady.items()}},
                        tables=tables, table_attrs=table_attrs)
    if vtk:
        io.write_chain_vtkhdf(vtk, runs[f"B={c['amplitudes'][0]:g}/pm"], every=c["vtk_every"])
    return summary


# ------------------------------------------------------------------ Fig. 3
def fig3_data(cfg: dict[str, Any] | None = None):
    c = _cfg("fig3", cfg)
    p = TABLE2.replace(N=int(c["N"]), B=float(c["B"]), drag="lighthill")
    runs = {m: _run(p, m, c) for m in ("constrained", "pm", "leading-order")}
    return c, runs


def plot_fig3(c, runs):
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5.6, 4.0))
    styles = {"constrained": dict(ls="-", marker=None, label="nonlinear, constrained [28]"),
              "pm": dict(ls="none", marker="o", label="nonlinear PM"),
              "leading-order": dict(ls="--", marker=None, label="leading-order PM")}
    for model, st in styles.items():
        tf, U, V = _speeds(runs[model])
        every = max(1, len(tf) // 60) if st["marker"] else 1
        kw = dict(ls=st["ls"], marker=st["marker"], markevery=every, mfc="none", ms=4)
        ax.plot(tf, U, color="k", label=f"U/U$_w$ {st['label']}", **kw)
        ax.plot(tf, V, color="tab:blue", label=f"V/U$_w$ {st['label']}", **kw)
    ax.set_xlabel("t f")
    ax.set_ylabel("COM velocity / U$_w$")
    ax.axhline(0, color="0.8", lw=0.5)
    ax.legend(fontsize=7)
    fig.tight_layout()
    return fig


def make_fig3(cfg, png, pdf, h5, vtk=None) -> dict[str, float]:
    """Fig. 3: the three models on the Table 2 body with Lighthill drag."""
    from .frequency import periodic_response

    c, runs = fig3_data(cfg)
    summary = {k: r.U_over_Uw() for k, r in runs.items()}
    summary["leading-order eq24 (own v, phi)"] = -runs["leading-order"].alpha_eq24() / runs["pm"].params.U_w
    summary["leading-order frequency domain"] = periodic_response(runs["pm"].params).U_over_Uw()
    fig = plot_fig3(c, runs)
    io.save_figure(fig, png, pdf)
    io.write_results_h5(h5, {k.replace("-", "_"): r for k, r in runs.items()},
                        attrs={"figure": "Fig. 3", "config": c, "U_over_Uw": summary})
    if vtk:
        io.write_chain_vtkhdf(vtk, runs["pm"], every=c["vtk_every"])
    return summary


# ------------------------------------------------------------------ Table 3
def _steady_pm(p, c):
    """The steady cycle of the PM chain: one period marched from its periodic orbit
    (``method="periodic"``, :func:`reduced_model.sweeps.settle`, falling back to marching
    ``periods`` periods from rest, flagged) or ``periods`` periods from rest (``"march"``).

    Returns (ChainResult whose last period is the steady cycle, info dict).
    """
    from .sweeps import METHODS, _periodic_info, settle

    method = c.get("method", "march")
    if method not in METHODS:
        raise ParameterError(f"method must be one of {METHODS}, got {method!r}")
    t0 = time.perf_counter()
    if method == "march":
        res = _run(p, "pm", c)
        return res, {"method_used": "march"}
    pieces, total, change, ok = settle(p, TravellingWave(), c["periods"],
                                       int(c["samples_per_period"]), float(c["rtol"]),
                                       method="periodic")
    res = pieces[-1]
    info = _periodic_info(res)
    info["periods_run"] = float(total)
    log.info("pm periodic N=%d B=%.4g E=%.4g: U/(Lf) = %.6f (%s, residual %.2g, %d iterations, "
             "|mu|max %.4f, %.1f s)", p.N, p.B, float(np.mean(p.E_arr)), res.U_over_Uw(),
             info["method_used"], info["residual"], info["iterations"], info["max_multiplier"],
             time.perf_counter() - t0)
    return res, info


PERIODIC_COLUMNS = ("E", "periodic_accepted", "residual", "iterations", "n_monodromy",
                    "n_periods", "max_multiplier", "U_over_Uw_orbit", "rotation_rad")


def _periodic_row(E, info):
    if info.get("method_used") == "march" and "residual" not in info:
        return [E, 0.0] + [np.nan] * (len(PERIODIC_COLUMNS) - 2)
    return [E, float(info["method_used"] == "periodic"), info["residual"], info["iterations"],
            info["n_monodromy"], info["n_periods"], info["max_multiplier"], info["U_over_Uw"],
            info["rotation_rad"]]


def table3_data(cfg: dict[str, Any] | None = None):
    c = _cfg("table3", cfg)
    rows = []
    for E in c["E"]:
        p = TABLE1.replace(N=int(c["N"]), B=float(c["B"]), E=float(E))
        res, info = _steady_pm(p, c)
        pb = power_budget(res)
        pb["U_over_Uw"] = res.U_over_Uw()
        pb["E"] = float(E)
        pb["periodic"] = info
        rows.append(pb)
    return c, rows


TABLE3_COLUMNS = ("E",) + TERMS + ("U_over_Uw", "dKE_omega", "dKE_y", "dKE_x")


def plot_table3(rows):
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(9.0, 0.45 * (len(rows) + 2)))
    ax.axis("off")
    head = ["E (N/m$^2$)", "P$_m$", "P$_{e,\\omega}$", "P$_{d,y}$", "P$_{e,y}$", "P$_{d,x}$",
            "P$_{e,x}$"]
    cells = [[f"{r['E']:.1e}"] + [f"{r[k]:.3e}" for k in TERMS] for r in rows]
    tab = ax.table(cellText=cells, colLabels=head, loc="center", cellLoc="center")
    tab.auto_set_font_size(False)
    tab.set_fontsize(8)
    tab.scale(1.0, 1.3)
    ax.set_title("Power (W) over a steady cycle, PM, Table 1 body, B = 2.5 cm", fontsize=9)
    return fig


def make_table3(cfg, csv, h5, png=None, pdf=None) -> list[dict[str, float]]:
    """Table 3: CSV + HDF5 (+ rendered PNG/PDF) of the power budget against E."""
    c, rows = table3_data(cfg)
    io.write_csv(csv, TABLE3_COLUMNS, [[r[k] for k in TABLE3_COLUMNS] for r in rows])
    arr = np.array([[r[k] for k in TABLE3_COLUMNS] for r in rows])
    per = np.array([_periodic_row(r["E"], r["periodic"]) for r in rows], float)
    mult = [np.asarray(r["periodic"].get("multipliers", np.zeros(0))) for r in rows]
    k = max([m.size for m in mult] + [1])
    mu = np.full((len(rows), k), np.nan, complex)
    for i, m in enumerate(mult):
        mu[i, :m.size] = m
    io.write_results_h5(h5, {}, attrs={"table": "Table 3", "config": c,
                                       "columns": list(TABLE3_COLUMNS), "units": "E in Pa, powers in W",
                                       "periodic_columns": list(PERIODIC_COLUMNS),
                                       "method_used": [r["periodic"].get("method_used", "march")
                                                       for r in rows]},
                        tables={"table3": arr, "periodic": per, "multipliers_real": mu.real,
                                "multipliers_imag": mu.imag},
                        table_attrs={
                            "table3": ("E: Pa; powers: W; U_over_Uw: 1", "Table 3, one row per E, "
                                       "columns as the file's 'columns' attribute"),
                            "periodic": ("1 (E: Pa, rotation_rad: rad)", "the periodic orbit of "
                                         "each row, columns as 'periodic_columns'"),
                            "multipliers_real": ("1", "real part of each row's Floquet "
                                                 "multipliers (NaN padded)"),
                            "multipliers_imag": ("1", "imaginary part of each row's Floquet "
                                                 "multipliers (NaN padded)")})
    if png or pdf:
        io.save_figure(plot_table3(rows), png, pdf)
    return rows
