"""Snakemake script of rule `cmp_resolved`: comparison.pipeline.resolved_target."""

import logging

from comparison.pipeline import resolved_target

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, force=True,
                    format="%(asctime)s %(levelname)s %(message)s")
resolved_target(snakemake.params.cmp, snakemake.params.kin, snakemake.params.ib,
                snakemake.wildcards.gait, int(snakemake.wildcards.res), snakemake.input.results,
                snakemake.params.outdir, snakemake.params.source_dir)
