"""Snakemake script of rule `cmp_eel3d`: comparison.pipeline.resolved3d_target."""

import logging

from comparison.pipeline import resolved3d_target

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, force=True,
                    format="%(asctime)s %(levelname)s %(message)s")
resolved3d_target(snakemake.params.cmp, snakemake.params.ib, snakemake.params.outdir)
