"""Snakemake script of target `fig3`: reduced_model.targets.make_fig3 (thin)."""

import logging
import os

# one BLAS thread before NumPy loads (see reduced_model/__init__.py)
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import matplotlib  # noqa: E402

matplotlib.use("Agg")

from reduced_model.targets import make_fig3  # noqa: E402

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, force=True,
                    format="%(asctime)s %(name)s %(message)s")
out = snakemake.output
summary = make_fig3(snakemake.params.cfg, png=out.png, pdf=out.pdf, h5=out.h5, vtk=out.vtk)
logging.getLogger("rm_fig3").info("U/(Lf): %s", summary)
