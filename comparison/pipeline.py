"""Entry points of the Snakemake rules of the comparison (one call per script).

``reduced_target`` (one gait), ``resolved_target`` (one gait at one
resolution), ``resolved3d_target``, ``compare_target`` (the tables and the
convergence figure), ``fig10_target``, ``fig11_target`` and
``report_index_target``. Each takes the config sections it needs (mappings)
and paths; files are read and written through :mod:`comparison.io`.
"""

from __future__ import annotations

import logging
import math
from pathlib import Path

import numpy as np

from kinematics.config import KinematicsConfig

from . import io, tables, wake
from .config import ComparisonConfig
from .reduced import run_reduced
from .resolved import (
    first_full_period,
    per_period_means,
    period_mean,
    run_resolved,
    run_resolved_3d,
    start_state,
    velocity_series,
)

log = logging.getLogger("comparison")


def _kin(kin_cfg: dict):
    kc = KinematicsConfig.from_dict(kin_cfg)
    return kc, float(kc.optimise.L), float(kc.optimise.f)


def _gait(kin_cfg: dict, name: str, results_json):
    kc, _, _ = _kin(kin_cfg)
    return kc.gaits_from(results_json)[name]


def reduced_target(cmp_cfg: dict, kin_cfg: dict, gait: str, results_json, out_h5) -> dict:
    """Chain-link run of one gait (HDF5)."""
    cc = ComparisonConfig.from_dict(cmp_cfg)
    _, L, f = _kin(kin_cfg)
    run = run_reduced(_gait(kin_cfg, gait, results_json), cc.reduced, L, f)
    run["gait"] = gait
    io.write_reduced(out_h5, run)
    return run


def resolved_target(cmp_cfg: dict, kin_cfg: dict, ib_cfg: dict, gait: str, resolution: int,
                    results_json, outdir, source_dir=None) -> dict:
    """Resolved 2D run of one gait at one resolution (ib_solver outputs in ``outdir``).

    ``source_dir`` : the ``comparison.resolved.sequence_from`` run's folder; a
    sequenced resolution starts from its state (:func:`comparison.resolved.start_state`).
    """
    cc = ComparisonConfig.from_dict(cmp_cfg)
    init_from = None
    if int(resolution) in cc.resolved.sequenced:
        if source_dir is None:
            raise ValueError(f"resolution {resolution} starts from the comparison.resolved."
                             f"sequence_from={cc.resolved.sequence_from} run: give its folder")
        init_from = start_state(cc.resolved, resolution, source_dir)
        log.info("%s n=%d starts from %s", gait, resolution, init_from)
    g = _gait(kin_cfg, gait, results_json)
    _, L, f = _kin(kin_cfg)
    if abs(L - 1.0) > 1e-12 or abs(f - 1.0) > 1e-12:
        log.warning("kinematics L=%g f=%g differ from the eel case's L = 1, f = 1", L, f)
    summary = run_resolved(gait, g, int(resolution), cc.resolved, ib_cfg, outdir,
                           gait_results=results_json, init_from=init_from)
    log.info("%s n=%d: U_over_Uw %s", gait, resolution, summary.get("U_over_Uw"))
    return summary


def resolved3d_target(cmp_cfg: dict, ib_cfg: dict, outdir) -> dict:
    """The coarse 3D G0 smoke run."""
    cc = ComparisonConfig.from_dict(cmp_cfg)
    return run_resolved_3d(cc.resolved_3d, ib_cfg, outdir)


def resolved_scalars(run_dir, L: float, f: float) -> dict:
    """Speeds of one resolved run from its diagnostics (units of L f)."""
    series, summary = io.read_diagnostics(Path(run_dir) / "diagnostics.h5")
    vs = velocity_series(series, L, f)
    T = 1.0 / f
    U = period_mean(vs["t"], vs["U"], T)
    V = period_mean(vs["t"], vs["V"], T)
    start = summary.get("init_from") or {}
    return {"resolution": int(round(summary["resolution"])), "h": float(summary["h"]),
            "U": U, "V": V, "speed": float(math.hypot(U, V)) if np.isfinite(U) else float("nan"),
            "U_periods": per_period_means(vs["t"], vs["U"], T),
            "first_period": first_full_period(vs["t"], T), "steps": int(summary["steps"]),
            "started_from": (int(round(start["resolution"])) if start else None),
            "start_time": float(start["t"]) if start else 0.0,
            "series": vs}


def snapshot(run_dir, time: float, tol: float = 1e-6) -> dict:
    """Vorticity frame and body points of a resolved run at ``time``.

    The solver writes a frame at the first step at or after each multiple of
    the field interval, so the frame's time (returned as ``time``) may exceed
    the requested one by up to a time step; ``tol`` (s) bounds the difference.
    """
    run_dir = Path(run_dir)
    fr = io.read_field_frame(run_dir / "fields.vtkhdf", "vorticity", time, tol)
    fr["points"] = io.read_points_frame(run_dir / "points.vtkhdf", fr["time"], 1e-9)
    return fr


def _criterion_error(st: dict) -> float:
    """The relative error a study's convergence test compares with the tolerance
    (:func:`comparison.convergence.criterion_test`): the least-squares uncertainty when
    defined (four or more grids), else the two finest changes' error estimate."""
    unc = st.get("uncertainty", float("nan"))
    return float(unc if np.isfinite(unc) else st.get("error_estimate", float("nan")))


def compare_target(cfg: dict, alpha_csv, results_json, reduced_h5: dict, resolved_dirs: dict,
                   eel3d_dir, out: dict) -> dict:
    """All tables of the comparison and the convergence figure.

    Parameters
    ----------
    cfg : the whole config (sections ``comparison``, ``kinematics``).
    alpha_csv : kinematics ``alpha_table.csv``. results_json : ``optimise.json``.
    reduced_h5 : {gait: path}. resolved_dirs : {gait: {resolution: run dir}}.
    eel3d_dir : run dir of the 3D smoke run, or None.
    out : paths ``csv``, ``convergence_csv``, ``study_csv``, ``wake_csv``,
        ``ranking_csv``, ``claims_csv``, ``h5``, ``json``, ``conv_png``, ``conv_pdf``.
    """
    cc = ComparisonConfig.from_dict(cfg.get("comparison"))
    kc, L, f = _kin(cfg["kinematics"])
    names = cc.gait_names(cfg["kinematics"])
    all_gaits = kc.gaits_from(results_json)
    gaits = {n: all_gaits[n] for n in names}
    alpha = tables.alpha_by_gait(io.read_csv(alpha_csv))
    reduced = {n: io.read_reduced(reduced_h5[n]) for n in names}
    conv_rows, study_rows, finest, studies, wake_rows = [], [], {}, {}, []
    ws = cc.wake
    for n in names:
        runs = [resolved_scalars(d, L, f) for _, d in sorted(resolved_dirs[n].items())]
        rows, st = tables.convergence_rows(n, runs, cc.resolved.tolerance,
                                           cc.resolved.settle_tol)
        if st["unsettled"]:
            log.warning("%s: not periodic at %s cells per L (last two periods differ by more "
                        "than settle_tol = %g, or fewer than two full periods): not converged",
                        n, st["unsettled"], cc.resolved.settle_tol)
        conv_rows += rows
        study_rows.append(st)
        studies[n] = st
        finest[n] = max(runs, key=lambda r: r["resolution"])
        res_fig = cc.resolved.figure_resolution
        snap = snapshot(resolved_dirs[n][res_fig], cc.resolved.snapshot_time,
                        0.1 * cc.resolved.field_interval)
        h = snap["spacing"]
        excl = wake.body_mask(snap["data"].shape, snap["origin"], h, snap["points"],
                              ws.exclusion * L)
        wm = wake.wake_measures(snap["data"], h, ws.threshold * f, ws.min_cells, ~excl)
        wake_rows.append({"gait": n, "resolution": res_fig, "time": snap["time"], **wm})
    for st in study_rows:
        st.update(tables.relative_studies(conv_rows, cc.resolved.tolerance).get(st["gait"], {}))
    rows = tables.gait_rows(gaits, alpha, reduced, finest, studies, cc.rank_frame)
    rank_rows, claims = tables.ranking_rows(rows, cc.rank_frame, conv_rows)
    r3 = []
    if eel3d_dir is not None:
        s3 = io.read_summary(Path(eel3d_dir) / "summary.json")
        r3.append({"gait": "G0", "dim": 3, "resolution": s3.get("resolution"),
                   "grid": s3.get("grid"), "steps": s3.get("steps"), "t_end": s3.get("t_end"),
                   "U_over_Uw": s3.get("U_over_Uw"),
                   "finite": bool(all(np.isfinite(s3.get("velocity_final", [np.nan]))))})
    r3_cols = ["gait", "dim", "resolution", "grid", "steps", "t_end", "U_over_Uw", "finite"]
    io.write_csv(out["csv"], rows, tables.GAIT_COLUMNS)
    io.write_csv(out["convergence_csv"], conv_rows, tables.CONV_COLUMNS)
    io.write_csv(out["study_csv"], study_rows, tables.STUDY_COLUMNS)
    io.write_csv(out["wake_csv"], wake_rows, tables.WAKE_COLUMNS)
    io.write_csv(out["ranking_csv"], rank_rows, tables.RANK_COLUMNS)
    io.write_csv(out["claims_csv"], claims, tables.CLAIM_COLUMNS)
    io.write_tables_h5(out["h5"], {
        "gaits": (rows, tables.GAIT_COLUMNS), "convergence": (conv_rows, tables.CONV_COLUMNS),
        "study": (study_rows, tables.STUDY_COLUMNS), "wake": (wake_rows, tables.WAKE_COLUMNS),
        "ranking": (rank_rows, tables.RANK_COLUMNS), "claims": (claims, tables.CLAIM_COLUMNS),
        "resolved_3d": (r3, r3_cols)}, attrs={"comparison": cfg.get("comparison") or {}})
    result = {"gaits": rows, "convergence": study_rows, "wake": wake_rows, "ranking": rank_rows,
              "claims": claims, "resolved_3d": r3}
    io.write_json(out["json"], result)
    from .plots import convergence_figure

    fig = convergence_figure({st["gait"]: (st["resolutions"], st["values"]) for st in study_rows},
                             cc.resolved.tolerance, {st["gait"]: _criterion_error(st)
                                                     for st in study_rows})
    io.save_figure(fig, out["conv_png"], out["conv_pdf"])
    for r in rows:
        log.info("%s: alpha %.4f U_red %.4f U_res %.4f ratio %.3f", r["gait"],
                 r[tables.FRAME_COLS[cc.rank_frame]], r["U_reduced"], r["U_resolved"], r["ratio"])
    return result


def fig10_target(cfg: dict, reduced_h5: dict, resolved_dirs: dict, png, pdf, h5) -> None:
    """The paper's Fig. 10 (2D resolved vs chain-link) and its data (HDF5), from the runs at
    :attr:`~comparison.config.ResolvedSettings.figure_resolution` (``resolved_dirs``)."""
    cc = ComparisonConfig.from_dict(cfg.get("comparison"))
    _, L, f = _kin(cfg["kinematics"])
    names = cc.gait_names(cfg["kinematics"])
    res = cc.resolved.figure_resolution
    rs, rd = {}, {}
    for n in names:
        series, _ = io.read_diagnostics(Path(resolved_dirs[n]) / "diagnostics.h5")
        rs[n] = velocity_series(series, L, f)
        rd[n] = io.read_reduced(reduced_h5[n])
    from .plots import fig10

    fig = fig10(rs, rd, res)
    io.save_figure(fig, png, pdf)
    tabs = {}
    for n in names:
        tabs[f"resolved_{n}"] = ([{"tf": a, "U": b, "V": c} for a, b, c in
                                  zip(rs[n]["tf"], rs[n]["U"], rs[n]["V"], strict=True)],
                                 ["tf", "U", "V"])
        tabs[f"reduced_{n}"] = ([{"tf": a, "U": b, "V": c} for a, b, c in
                                 zip(rd[n]["tf"], rd[n]["U"], rd[n]["V"], strict=True)],
                                ["tf", "U", "V"])
    io.write_tables_h5(h5, tabs, attrs={"resolution": res})


def fig11_target(cfg: dict, resolved_dirs: dict, png, pdf) -> None:
    """The paper's Fig. 11 in 2D: vorticity at the snapshot time per gait."""
    cc = ComparisonConfig.from_dict(cfg.get("comparison"))
    _, _, f = _kin(cfg["kinematics"])
    names = cc.gait_names(cfg["kinematics"])
    tol = 0.1 * cc.resolved.field_interval
    snaps = {n: snapshot(resolved_dirs[n], cc.resolved.snapshot_time, tol) for n in names}
    from .plots import fig11

    fig = fig11(snaps, f, level=cc.wake.threshold)
    io.save_figure(fig, png, pdf)


def report_index_target(sources: list, destinations: list) -> None:
    """Copy other packages' figures next to ours so the report can caption them."""
    for s, d in zip(sources, destinations, strict=True):
        io.copy_file(s, d)
