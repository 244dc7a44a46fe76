"""Snakemake script of rule `alpha_table`: kinematics.pipeline.alpha_table_target."""

import logging

from kinematics.pipeline import alpha_table_target

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, force=True,
                    format="%(asctime)s %(levelname)s %(message)s")
alpha_table_target(snakemake.params.cfg, snakemake.input.results, snakemake.output.csv,
                   snakemake.output.h5)
