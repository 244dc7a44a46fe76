"""Snakemake script of rule `report_index`: comparison.pipeline.report_index_target."""

import logging

from comparison.pipeline import report_index_target

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, force=True,
                    format="%(asctime)s %(levelname)s %(message)s")
report_index_target(list(snakemake.input), list(snakemake.output))
