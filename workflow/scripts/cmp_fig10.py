"""Snakemake script of rule `fig10`: comparison.pipeline.fig10_target."""

import logging

from comparison.pipeline import fig10_target

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, force=True,
                    format="%(asctime)s %(levelname)s %(message)s")
p = snakemake.params
fig10_target(p.cfg, {g: f"{p.cmp_dir}/reduced/{g}.h5" for g in p.gaits},
             {g: f"{p.cmp_dir}/eel/{g}/n{p.res}" for g in p.gaits},
             snakemake.output.png, snakemake.output.pdf, snakemake.output.h5)
