"""Snakemake script of rule `fig11`: comparison.pipeline.fig11_target."""

import logging

from comparison.pipeline import fig11_target

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, force=True,
                    format="%(asctime)s %(levelname)s %(message)s")
p = snakemake.params
fig11_target(p.cfg, {g: f"{p.cmp_dir}/eel/{g}/n{p.res}" for g in p.gaits},
             snakemake.output.png, snakemake.output.pdf)
