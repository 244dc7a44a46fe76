"""``python -m comparison ranking``: the gait-ranking study on the runs found (issue 27).

Reads the per-gait files under ``--root`` (:func:`comparison.ranking_study.collect`), prints
the summary (per predictor τ and ρ with bootstrap intervals, best gait, Gglobal below G2,
the count of wrongly ordered pairs; the grid-to-grid check; the cost per predictor) and
with ``--out`` also writes the table, statistics and figures.
"""

from __future__ import annotations

from pathlib import Path

import yaml

from undulate_shared.validation import ParameterError


def _config(paths) -> dict:
    cfg: dict = {}
    for p in paths:
        if not Path(p).exists():
            raise ParameterError(f"--config: no file {p}")
        with open(p) as f:
            d = yaml.safe_load(f) or {}
        for k, v in d.items():
            if isinstance(v, dict) and isinstance(cfg.get(k), dict):
                cfg[k] = {**cfg[k], **v}
            else:
                cfg[k] = v
    return cfg


def ranking_command(args) -> dict:
    """Run the study on ``args.root`` (see the module docstring)."""
    from . import ranking_study as rst

    if not Path(args.root).is_dir():
        raise ParameterError(f"--root: no folder {args.root}")
    cfg = _config(args.config)
    rs = rst.settings_from(cfg)
    names = rst.gait_names(cfg)
    pred, res, fine = rst.collect(args.root, names, rs)
    st = rst.study(names, pred, res, fine, rs)
    if args.out:
        if args.results is None:
            raise ParameterError("--out needs --results <optimise.json> (the midlines figure)")
        o = Path(args.out)
        o.mkdir(parents=True, exist_ok=True)
        rst.write_outputs(st, cfg, args.results, {
            "csv": o / "ranking_table.csv", "h5": o / "ranking_table.h5",
            "stats_csv": o / "ranking_statistics.csv", "json": o / "ranking_study.json",
            "predictors_png": o / "ranking_predictors.png",
            "midlines_png": o / "ranking_midlines.png"})
    out = rst.summary_of(st)
    out["n_predictors_files"] = len(pred)
    return out


def ranking_text(out: dict) -> str:
    """Readable summary."""
    lines = [f"{out['n_resolved']} of {out['n_gaits']} gaits resolved ({out['n_settled']} "
             f"settled); tau(last period, extrapolated) = {out['tau_last_vs_extrap']}"]
    for k, s in sorted(out["predictors"].items(), key=lambda kv: -(kv[1]["kendall_tau"] or -9)):
        lines.append(f"{k:22s} tau {s['kendall_tau']:+.3f} [{s['tau_lo']:+.2f}, "
                     f"{s['tau_hi']:+.2f}]  rho {s['spearman_rho']:+.3f} [{s['rho_lo']:+.2f}, "
                     f"{s['rho_hi']:+.2f}]  best {s['best_predicted']} "
                     f"({'=' if s['best_matches'] else '!='} {s['best_resolved']})  "
                     f"G2>Gglobal {s['gglobal_below_g2']}  wrong {s['n_wrong_pairs']}/"
                     f"{s['n_pairs']}")
    g = out["grid_to_grid"]
    lines.append(f"grid to grid: {g['n']} gaits, tau {g['kendall_tau']}, rho {g['spearman_rho']}")
    return "\n".join(lines)
