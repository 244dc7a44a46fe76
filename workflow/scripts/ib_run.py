"""Snakemake script of the ib_* case rules: ib_solver.run.simulation.run_case."""

import logging

from ib_solver.run.simulation import run_case

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, force=True,
                    format="%(asctime)s %(levelname)s %(message)s")
results = snakemake.input.results if snakemake.input.get("results") else None
run_case(snakemake.params.case, snakemake.params.overrides, snakemake.params.outdir,
         gait_results=results)
