"""Snakemake script of rule `rank_predictors`: comparison.ranking_study.predictor_target."""

import logging

from comparison.ranking_io import dumps
from comparison.ranking_study import predictor_target
from undulate_shared import files

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, force=True,
                    format="%(asctime)s %(levelname)s %(message)s")
files.write_text(snakemake.output.json,
                 dumps(predictor_target(snakemake.config, snakemake.wildcards.gait,
                                        snakemake.input.results)))
