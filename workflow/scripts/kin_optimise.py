"""Snakemake script of rule `optimise`: kinematics.pipeline.optimise_target."""

import logging

from kinematics.pipeline import optimise_target

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, force=True,
                    format="%(asctime)s %(levelname)s %(message)s")
optimise_target(snakemake.params.cfg, snakemake.output.json, snakemake.output.h5)
