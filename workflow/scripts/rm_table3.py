"""Snakemake script of target `table3`: reduced_model.targets.make_table3 (thin)."""

import logging
import os

# one BLAS thread before NumPy loads (see reduced_model/__init__.py)
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import matplotlib  # noqa: E402

matplotlib.use("Agg")

from reduced_model.targets import make_table3  # noqa: E402

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, force=True,
                    format="%(asctime)s %(name)s %(message)s")
out = snakemake.output
rows = make_table3(snakemake.params.cfg, csv=out.csv, h5=out.h5, png=out.png, pdf=out.pdf)
logging.getLogger("rm_table3").info("rows: %s", rows)
