"""The gait-ranking study (issue 27): which cheap predictor orders gaits as the resolved flow does.

Data flow (one job per box, :mod:`workflow/rules/ranking.smk`):

1. per gait, the resolved 2D self-propelled eel, run on until it swims periodically
   (:mod:`comparison.ranking_runs`: :func:`~comparison.ranking_runs.run_resolved_gait`, its
   speed :func:`~comparison.ranking_runs.resolved_speed`);
2. per gait, the predictors (:func:`predictor_target`: :mod:`comparison.predictors`, cached
   as JSON with their CPU cost);
3. the study (:func:`study`): the table gait x predictor, the statistics and the
   grid-to-grid check.

Statistics (:func:`statistics`): Spearman's ρ and Kendall's τ-b of each predictor against the
resolved speeds, each with a percentile bootstrap interval (gaits resampled with replacement,
``bootstrap`` resamples, fixed seed; resamples where either column is constant are dropped);
whether the predictor's best gait is the resolved best; whether it puts Gglobal below G2; the
pairs it orders wrongly.  The fitted predictor ``fit_loo`` (least squares of the resolved speed
on ``fit_features`` and a constant) is judged only by leave-one-out cross-validation: each
gait's value is the prediction of the fit to the other gaits.
"""

from __future__ import annotations

import itertools
import logging
from pathlib import Path

import numpy as np
from scipy import stats

from undulate_shared import files
from undulate_shared.validation import ParameterError

from . import io, ranking
from .gait_design import study_gait_names, study_gaits
from .ranking_config import RankingSettings
from .ranking_io import dumps
from .ranking_runs import resolved_speed

log = logging.getLogger("comparison")

#: Predictors of the table: name -> (units, description).
PREDICTORS = {
    "alpha_head": ("L f", "alpha of Eq. 24, head frame"),
    "alpha_com": ("L f", "alpha of Eq. 24, centre-of-mass frame (2D eel mass)"),
    "alpha_mf": ("L f", "alpha of Eq. 24, momentum-free frame (2D eel mass)"),
    "eq24_mf": ("L f", "Eq. 24 speed, Lighthill coefficients of the 40 links, momentum-free "
                       "kinematics"),
    "U_chain_taylor": ("L f", "chain-link model speed, Taylor drag, cylinder links (2D total mass)"),
    "U24_chain_taylor": ("L f", "Eq. 24 from the Taylor chain's own motion"),
    "U_chain_lighthill": ("L f", "chain-link model speed, Lighthill drag"),
    "U24_chain_lighthill": ("L f", "Eq. 24 from the Lighthill chain's own motion"),
    "U_chain_taylor2d": ("L f", "chain-link model speed, Taylor drag, 2D mass distribution"),
    "U24_chain_taylor2d": ("L f", "Eq. 24 from the 2D-mass Taylor chain's own motion"),
    "U0_ebt": ("L f", "elongated-body theory with recoil: zero-thrust speed"),
    "U_ebt": ("L f", "elongated-body theory with recoil: reactive thrust = Taylor axial drag"),
    "tail_amplitude": ("L", "half peak-to-peak tail excursion, momentum-free frame"),
    "tail_speed": ("L f", "rms lateral tail velocity, momentum-free frame"),
    "U_strouhal": ("L f", "2 A f / St* (St* = ranking.strouhal)"),
    "wave_speed": ("L f", "backward body-wave speed relative to the body"),
    "fit_loo": ("L f", "least squares on ranking.fit_features, leave-one-out predictions"),
}


# ---------------------------------------------------------------- gaits and resolved runs
def settings_from(cfg: dict) -> RankingSettings:
    """The ``ranking`` section of a whole config."""
    return RankingSettings.from_dict(cfg.get("ranking"))


def gait_names(cfg: dict) -> list[str]:
    """The study's gait names (no optimisation results needed), checked."""
    rs = settings_from(cfg)
    extra = (cfg.get("kinematics") or {}).get("extra_gaits")
    allg = study_gait_names(rs.n_sample, rs.seed, rs.local_maxima, extra)
    if rs.gaits is None:
        return allg
    for g in rs.gaits:
        if g not in allg:
            raise ParameterError(f"ranking.gaits[]: {g!r} is not a study gait ({', '.join(allg)})")
    return list(rs.gaits)


def fine_gait_names(cfg: dict) -> list[str]:
    """The gaits of the fine grid, checked against the study's."""
    rs = settings_from(cfg)
    names = gait_names(cfg)
    for g in rs.fine_gaits:
        if g not in names:
            raise ParameterError(f"ranking.fine_gaits[]: {g!r} is not a study gait")
    return list(rs.fine_gaits)


def gaits_of(cfg: dict, results_json) -> dict:
    """name -> Gait of the study (reads the optimisation results)."""
    rs = settings_from(cfg)
    extra = (cfg.get("kinematics") or {}).get("extra_gaits")
    allg = study_gaits(results_json, rs.n_sample, rs.seed, rs.local_maxima, extra)
    return {n: allg[n] for n in gait_names(cfg)}


# ---------------------------------------------------------------- predictors per gait
def predictor_target(cfg: dict, gait_name: str, results_json) -> dict:
    """Every predictor of one gait, with CPU cost (s) per predictor (JSON-ready)."""
    from kinematics.alpha import AlphaSettings
    from kinematics.config import KinematicsConfig

    from .config import ComparisonConfig
    from .predictors import chain_predictors, kinematic_predictors

    rs = settings_from(cfg)
    opt = KinematicsConfig.from_dict(cfg.get("kinematics")).optimise   # L, f and alpha
    L, f = float(opt.L), float(opt.f)
    gait = gaits_of(cfg, results_json)[gait_name]
    red = rs.reduced(ComparisonConfig.from_dict(cfg.get("comparison")).reduced)
    # alpha's quadrature from the kinematics section, its frames' mass the study's
    a_st = AlphaSettings(n_s=int(opt.alpha.n_s), n_t=int(opt.alpha.n_t),
                         n_contact=int(opt.alpha.n_contact), mass=rs.alpha_mass)
    vals, cost = kinematic_predictors(gait, L, f, a_st, rs.elongated_body, rs.strouhal,
                                      red.N, red.min_radius)
    cv, cc, info = chain_predictors(gait, red, rs.chain_variants, L, f)
    vals.update(cv)
    cost.update(cc)
    return {"gait": gait_name, "params": list(gait.params), "values": vals, "cost_s": cost,
            "chain": info}


# ---------------------------------------------------------------- statistics
def spearman(a, b) -> float:
    """Spearman's ρ (NaN pairs dropped; NaN with < 3 left or a constant column)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    ok = np.isfinite(a) & np.isfinite(b)
    if ok.sum() < 3 or np.ptp(a[ok]) == 0 or np.ptp(b[ok]) == 0:
        return float("nan")
    return float(stats.spearmanr(a[ok], b[ok]).statistic)


def bootstrap_interval(a, b, stat, n: int, seed: int, confidence: float = 0.95):
    """Percentile bootstrap interval of ``stat(a, b)`` over gaits resampled with replacement.

    Returns ``(lo, hi, n_used)``; resamples where ``stat`` is NaN (a constant column) are
    dropped.
    """
    a, b = np.asarray(a, float), np.asarray(b, float)
    ok = np.isfinite(a) & np.isfinite(b)
    a, b = a[ok], b[ok]
    if a.size < 3:
        return float("nan"), float("nan"), 0
    rng = np.random.default_rng(seed)
    idx = rng.integers(0, a.size, size=(n, a.size))
    vals = np.array([stat(a[i], b[i]) for i in idx])
    vals = vals[np.isfinite(vals)]
    if not vals.size:
        return float("nan"), float("nan"), 0
    q = 0.5 * (1.0 - confidence)
    return float(np.quantile(vals, q)), float(np.quantile(vals, 1.0 - q)), int(vals.size)


def loo_fit(X: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Leave-one-out predictions of least squares ``y ~ [1, X]`` (rows with NaN: NaN)."""
    X = np.atleast_2d(np.asarray(X, float))
    y = np.asarray(y, float)
    ok = np.isfinite(y) & np.all(np.isfinite(X), axis=1)
    out = np.full(y.size, np.nan)
    A = np.column_stack([np.ones(y.size), X])
    idx = np.nonzero(ok)[0]
    if idx.size < A.shape[1] + 2:
        return out
    for i in idx:
        tr = idx[idx != i]
        coef, *_ = np.linalg.lstsq(A[tr], y[tr], rcond=None)
        out[i] = A[i] @ coef
    return out


def predictor_statistics(names, pred, U, rs: RankingSettings, seed_offset: int = 0) -> dict:
    """The statistics of one predictor column against the resolved speeds (module doc)."""
    names = list(names)
    pred, U = np.asarray(pred, float), np.asarray(U, float)
    ok = np.isfinite(pred) & np.isfinite(U)
    tau = ranking.kendall_tau(pred, U)
    rho = spearman(pred, U)
    seed = rs.bootstrap_seed + seed_offset
    t_lo, t_hi, nt = bootstrap_interval(pred, U, ranking.kendall_tau, rs.bootstrap, seed,
                                        rs.confidence)
    r_lo, r_hi, _ = bootstrap_interval(pred, U, spearman, rs.bootstrap, seed, rs.confidence)
    nm = [n for n, k in zip(names, ok, strict=True) if k]
    pv, uv = pred[ok], U[ok]
    best_pred = nm[int(np.argmax(pv))] if pv.size else None
    best_res = nm[int(np.argmax(uv))] if uv.size else None
    wrong = ranking.discordant_pairs(nm, pv, uv)
    counts: dict[str, int] = {}
    for x, y in wrong:
        counts[x] = counts.get(x, 0) + 1
        counts[y] = counts.get(y, 0) + 1
    gg = ranking.beats(nm, pv, "G2", "Gglobal")
    # are the mistakes near-ties of the resolved speeds? median |dU| / mean U of the pairs
    ui = dict(zip(nm, uv, strict=True))
    gap = lambda a, b: abs(ui[a] - ui[b]) / (0.5 * (ui[a] + ui[b]))  # noqa: E731
    all_gaps = [gap(a, b) for a, b in itertools.combinations(nm, 2)]
    return {"n": int(ok.sum()), "kendall_tau": tau, "tau_lo": t_lo, "tau_hi": t_hi,
            "spearman_rho": rho, "rho_lo": r_lo, "rho_hi": r_hi, "bootstrap_used": nt,
            "best_predicted": best_pred, "best_resolved": best_res,
            "best_matches": (best_pred == best_res) if best_pred else None,
            "gglobal_below_g2": gg, "n_wrong_pairs": len(wrong),
            "n_pairs": int(ok.sum() * (ok.sum() - 1) // 2), "wrong_pairs": wrong,
            "wrong_count": dict(sorted(counts.items(), key=lambda kv: -kv[1])),
            "wrong_gap_median": float(np.median([gap(a, b) for a, b in wrong])) if wrong
            else float("nan"),
            "all_gap_median": float(np.median(all_gaps)) if all_gaps else float("nan"),
            "goal": bool(np.isfinite(tau) and tau >= 0.8 and gg is True)}


def grid_to_grid(names, U_coarse, U_fine) -> dict:
    """Rank agreement of two grids on the gaits both have."""
    a, b = np.asarray(U_coarse, float), np.asarray(U_fine, float)
    ok = np.isfinite(a) & np.isfinite(b)
    nm = [n for n, k in zip(names, ok, strict=True) if k]
    return {"gaits": nm, "n": int(ok.sum()), "kendall_tau": ranking.kendall_tau(a, b),
            "spearman_rho": spearman(a, b),
            "wrong_pairs": ranking.discordant_pairs(nm, a[ok], b[ok])}


# ---------------------------------------------------------------- the study
def table(names, predictors: dict, resolved: dict, fine: dict, rs: RankingSettings) -> list[dict]:
    """Rows gait x (resolved speeds, predictors); ``fit_loo`` added (LOO predictions)."""
    rows = []
    for n in names:
        p = predictors.get(n, {})
        r = resolved.get(n) or {}
        fr = fine.get(n) or {}
        row = {"gait": n, **{f"param_{k}": v for k, v in zip(
            ("K0", "K1", "K2", "K3", "tau_tail"), p.get("params", [np.nan] * 5), strict=True)},
               "U_resolved": r.get("U", np.nan), "U_resolved_extrap": r.get("U_extrap", np.nan),
               "resolved_settled": r.get("settled", False),
               "resolved_change": r.get("change", np.nan),
               "resolved_t_end": r.get("t_end", np.nan),
               "U_fine": fr.get("U", np.nan), "fine_settled": fr.get("settled", False)}
        vals = p.get("values", {})
        for k in PREDICTORS:
            if k != "fit_loo":
                v = vals.get(k)
                row[k] = float("nan") if v is None else float(v)   # JSON null: NaN
        row["slip_resolved"] = row["U_resolved"] / row["wave_speed"]
        row["strouhal_resolved"] = 2.0 * row["tail_amplitude"] / row["U_resolved"]
        rows.append(row)
    y = np.array([r["U_resolved"] for r in rows], float)
    if rs.fit_features:
        X = np.array([[r[k] for k in rs.fit_features] for r in rows], float)
        fit = loo_fit(X, y)
    else:
        fit = np.full(len(rows), np.nan)
    for r, v in zip(rows, fit, strict=True):
        r["fit_loo"] = float(v)
    return rows


def study(names, predictors: dict, resolved: dict, fine: dict, rs: RankingSettings,
          target: str = "U_resolved") -> dict:
    """The table and every statistic (JSON-ready)."""
    rows = table(names, predictors, resolved, fine, rs)
    U = np.array([r[target] for r in rows], float)
    nm = [r["gait"] for r in rows]
    per = {}
    for k, name in enumerate(PREDICTORS):
        col = np.array([r[name] for r in rows], float)
        if not np.isfinite(col).any():
            continue
        per[name] = predictor_statistics(nm, col, U, rs, seed_offset=k)
        per[name]["tau_vs_extrap"] = ranking.kendall_tau(
            col, [r["U_resolved_extrap"] for r in rows])
    g2g = grid_to_grid(nm, U, [r["U_fine"] for r in rows])
    cost = {}
    for name in PREDICTORS:
        c = [predictors[g]["cost_s"].get(name) for g in nm
             if g in predictors and predictors[g]["cost_s"].get(name) is not None]
        if c:
            cost[name] = {"mean_cpu_s": float(np.mean(c)), "max_cpu_s": float(np.max(c))}
    ok = np.isfinite(U)
    return {"n_gaits": len(nm), "n_resolved": int(ok.sum()),
            "resolved_gaits": [g for g, k in zip(nm, ok, strict=True) if k],
            "n_settled": int(sum(r["resolved_settled"] for r in rows)),
            "tau_last_vs_extrap": ranking.kendall_tau(U, [r["U_resolved_extrap"] for r in rows]),
            "target": target, "predictors": per, "grid_to_grid": g2g, "cost": cost,
            "goal_met_by": [k for k, v in per.items() if v["goal"]], "rows": rows,
            "settings": {"bootstrap": rs.bootstrap, "bootstrap_seed": rs.bootstrap_seed,
                         "confidence": rs.confidence, "cv": "leave-one-out",
                         "fit_features": list(rs.fit_features),
                         "resolution": rs.resolution, "fine_resolution": rs.fine_resolution}}


def collect(root, names, rs: RankingSettings) -> tuple[dict, dict, dict]:
    """Predictors and resolved speeds found under ``root`` (the ``ranking`` results folder):
    ``predictors/<gait>.json``, ``resolved/<gait>/n<res>/summary.json``; missing ones skipped."""
    from . import ranking_io

    root = Path(root)
    pred, res, fine = {}, {}, {}
    for n in names:
        pp = root / "predictors" / f"{n}.json"
        if pp.exists():
            pred[n] = ranking_io.read_json(pp)
        for r, dst in ((rs.resolution, res), (rs.fine_resolution, fine)):
            d = root / "resolved" / n / f"n{r}"
            sp = d / "summary.json"
            if sp.exists() and sp.stat().st_size > 0:
                dg = d / "diagnostics.h5"
                dst[n] = resolved_speed(ranking_io.read_json(sp), rs.settle_tol,
                                        dg if dg.exists() else None)
    return pred, res, fine


def summary_of(st: dict) -> dict:
    """The study without its rows and pair lists (what the command line prints)."""
    per = {k: {kk: vv for kk, vv in v.items() if kk != "wrong_pairs"}
           for k, v in st["predictors"].items()}
    g2g = {k: v for k, v in st["grid_to_grid"].items()}
    return {k: v for k, v in st.items() if k not in ("rows", "predictors", "grid_to_grid")} | {
        "predictors": per, "grid_to_grid": g2g}


def write_outputs(st: dict, cfg: dict, results_json, out: dict) -> None:
    """Write the study's files: ``out`` has keys ``csv``, ``h5``, ``stats_csv``, ``json``,
    ``predictors_png``, ``midlines_png`` (each optional)."""
    from kinematics.curvature_law import CurvatureLaw

    from . import ranking_io, ranking_plots

    rs = settings_from(cfg)
    cols = {k: v for k, v in PREDICTORS.items()}
    cols.update({
        "U_resolved": ("L f", f"resolved speed, last full period, {rs.resolution} cells per L"),
        "U_resolved_extrap": ("L f", "geometric extrapolation of the per-period speeds"),
        "resolved_settled": ("1", f"last two periods within settle_tol = {rs.settle_tol}"),
        "resolved_change": ("1", "relative change of the last two periods' speeds"),
        "resolved_t_end": ("1/f", "time the resolved run reached (t_end, or later: extended "
                                  "until settled or max_t_end)"),
        "U_fine": ("L f", f"resolved speed at {rs.fine_resolution} cells per L"),
        "fine_settled": ("1", "the fine run's settling test"),
        "slip_resolved": ("1", "resolved speed over wave_speed (slip ratio)"),
        "strouhal_resolved": ("1", "2 tail_amplitude f / resolved speed"),
        **{f"param_{k}": ("1/L" if k.startswith("K") else "1", f"curvature-law {k}")
           for k in ("K0", "K1", "K2", "K3", "tau_tail")}})
    if "csv" in out:
        ranking_io.write_table(st["rows"], out["csv"], out["h5"], cols)
    if "stats_csv" in out:
        ranking_io.write_statistics_csv(st["predictors"], out["stats_csv"])
    if "json" in out:
        files.write_text(out["json"], dumps(st))
    if "predictors_png" in out:
        import matplotlib.pyplot as plt

        fig = ranking_plots.predictors_figure(st, {k: f"{k} [{v[0]}]" for k, v in
                                                   PREDICTORS.items()})
        io.save_figure(fig, out["predictors_png"], dpi=110)
        plt.close(fig)
    if "midlines_png" in out:
        import matplotlib.pyplot as plt

        gaits = gaits_of(cfg, results_json)
        mids = {g: ranking_plots.midline_arrays(CurvatureLaw(gaits[g]), mass=rs.alpha_mass)
                for g in st["resolved_gaits"]}
        fig = ranking_plots.midlines_figure(st["rows"], mids)
        io.save_figure(fig, out["midlines_png"], dpi=110)
        plt.close(fig)


def study_target(cfg: dict, results_json, root, out: dict) -> dict:
    """The study from the per-gait files under ``root`` (:func:`collect`), written to ``out``."""
    rs = settings_from(cfg)
    names = gait_names(cfg)
    pred, res, fine = collect(root, names, rs)
    st = study(names, pred, res, fine, rs)
    write_outputs(st, cfg, results_json, out)
    return st
