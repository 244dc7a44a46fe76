"""Thin Snakemake script for the reduced-model analysis targets (fig4 ... fig9, fig12).

Reads the rule name, its config block and outputs from ``snakemake``, sends logging to
the rule's log file and calls ``reduced_model.analyses.run_target``.
"""

import logging

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO,
                    format="%(asctime)s %(name)s %(levelname)s: %(message)s")

from reduced_model.analyses import run_target  # noqa: E402

summary = run_target(snakemake.rule, snakemake.params.cfg, snakemake.output.png,
                     snakemake.output.pdf, snakemake.output.h5)
logging.getLogger("rm_analysis").info("summary: %s", summary)
