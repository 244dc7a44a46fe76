"""Snakemake script of rule `cmp_eel3d`: comparison.pipeline.resolved3d_target."""

import logging

from comparison.pipeline import resolved3d_target

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, force=True,
                    format="%(asctime)s %(levelname)s %(message)s")
# the settings come from the config; params.run is only what Snakemake compares
cfg = snakemake.config
resolved3d_target(cfg.get("comparison") or {}, cfg["kinematics"], cfg.get("ib_solver") or {},
                  snakemake.wildcards.gait, int(snakemake.wildcards.res), snakemake.input.results,
                  snakemake.params.outdir)
