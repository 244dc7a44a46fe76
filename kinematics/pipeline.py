"""Entry points of the Snakemake targets ``optimise``, ``alpha_table`` and ``gaits``.

Each takes the ``kinematics`` config section (a mapping) and output paths,
does the work through the library and writes through :mod:`kinematics.io`.
"""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np

from kinematics import io
from kinematics.backbone import backbone
from kinematics.config import KinematicsConfig
from kinematics.curvature_law import CurvatureLaw
from kinematics.optimise import run
from kinematics.tables import alpha_table

log = logging.getLogger("kinematics")


def optimise_target(cfg: dict, json_out, h5_out) -> dict:
    """Local (G2) and global (Gglobal) optimisation; writes JSON and HDF5."""
    kc = KinematicsConfig.from_dict(cfg)
    log.info("optimise settings: %s", kc.optimise)
    res = run(kc.optimise, do_global=True)
    log.info("G2 = %s alpha = %.6f", res["named_gaits"]["G2"]["params"], res["named_gaits"]["G2"]["alpha"])
    for m in res["global"]["local_maxima"]:
        log.info("local maximum alpha = %.6f params = %s hits = %d", m["alpha"], m["params"], m["n_hits"])
    io.write_optimise_results(res, json_out, h5_out)
    return res


def alpha_table_target(cfg: dict, results_json, csv_out, h5_out) -> list[dict]:
    """α of G0, G1, G2, Gglobal and the extra gaits in every frame; CSV and HDF5."""
    kc = KinematicsConfig.from_dict(cfg)
    o, t = kc.optimise, kc.table
    rows = alpha_table(kc.gaits_from(results_json), o.L, o.f, o.ramp, t.n_s, t.n_t, t.n_chain,
                       o.alpha.mass)
    for r in rows:
        log.info("%s %s alpha = %.6f (chain %.6f)", r["gait"], r["frame"], r["alpha"], r["alpha_chain"])
    io.write_alpha_table(rows, csv_out, h5_out)
    return rows


def gait_outputs(cfg: dict, results_json, out_dir) -> dict[str, dict[str, Path]]:
    """Paths of the gaits target's outputs, ``{gait: {png, pdf, vtkhdf}}``."""
    kc = KinematicsConfig.from_dict(cfg)
    out_dir = Path(out_dir)
    return {n: {"png": out_dir / f"{n}_midlines.png", "pdf": out_dir / f"{n}_midlines.pdf",
                "vtkhdf": out_dir / f"{n}_backbone.vtkhdf"} for n in kc.gait_names()}


def gaits_target(cfg: dict, results_json, out_dir) -> dict[str, dict[str, Path]]:
    """Midline figure (PNG + PDF) and VTKHDF backbone series of every named gait."""
    import matplotlib.pyplot as plt

    from kinematics.plots import midline_figure

    kc = KinematicsConfig.from_dict(cfg)
    o, g = kc.optimise, kc.gaits
    paths = gait_outputs(cfg, results_json, out_dir)
    for name, gait in kc.gaits_from(results_json).items():
        law = CurvatureLaw(gait, o.L, o.f, o.ramp)
        fig = midline_figure(law, name, g.frames, g.n_lines)
        io.save_figure(fig, paths[name]["png"], paths[name]["pdf"])
        plt.close(fig)
        s = np.linspace(0.0, o.L, g.vtk_n_s)
        t = np.linspace(0.0, g.vtk_periods / o.f, g.vtk_n_t)
        st = backbone(law, s, t, frame=g.vtk_frame)
        io.write_backbone_vtkhdf(paths[name]["vtkhdf"], st, kappa=law.kappa(s[None, :], t[:, None]))
        log.info("wrote %s", paths[name])
    return paths
