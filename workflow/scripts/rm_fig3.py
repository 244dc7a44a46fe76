"""Snakemake script of target `fig3`: reduced_model.targets.make_fig3 (thin)."""

import logging

import matplotlib

matplotlib.use("Agg")

from reduced_model.targets import make_fig3  # noqa: E402

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, force=True,
                    format="%(asctime)s %(name)s %(message)s")
out = snakemake.output
summary = make_fig3(snakemake.params.cfg, png=out.png, pdf=out.pdf, h5=out.h5, vtk=out.vtk)
logging.getLogger("rm_fig3").info("U/(Lf): %s", summary)
