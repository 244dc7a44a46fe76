"""Snakemake script of rule ib_validation: ib_solver.run.cases.validation_table."""

import logging

from ib_solver.run.cases import validation_table

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, force=True,
                    format="%(asctime)s %(levelname)s %(message)s")
validation_table(list(snakemake.input.summaries), snakemake.output.csv, snakemake.output.json)
