"""Snakemake script of rule `gaits`: kinematics.pipeline.gaits_target."""

import logging

from kinematics.pipeline import gaits_target

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, force=True,
                    format="%(asctime)s %(levelname)s %(message)s")
gaits_target(snakemake.params.cfg, snakemake.input.results, snakemake.params.out_dir)
