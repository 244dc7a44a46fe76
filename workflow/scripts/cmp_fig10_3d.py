"""Snakemake script of rule `fig10_3d`: comparison.pipeline.fig10_3d_target."""

import logging

from comparison.pipeline import fig10_3d_target

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, force=True,
                    format="%(asctime)s %(levelname)s %(message)s")
p = snakemake.params
fig10_3d_target(p.cfg, {g: f"{p.cmp_dir}/eel3d/{g}/n{p.res_3d}" for g in p.gaits_3d},
                {g: f"{p.cmp_dir}/eel/{g}/n{p.res_2d}" for g in p.gaits_2d},
                snakemake.output.png, snakemake.output.pdf, snakemake.output.h5)
