"""Snakemake script of rule `cmp_reduced`: comparison.pipeline.reduced_target."""

import logging

from comparison.pipeline import reduced_target

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, force=True,
                    format="%(asctime)s %(levelname)s %(message)s")
reduced_target(snakemake.params.cmp, snakemake.params.kin, snakemake.wildcards.gait,
               snakemake.input.results, snakemake.output.h5)
