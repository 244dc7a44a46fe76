"""Snakemake script of rule `compare`: comparison.pipeline.compare_target."""

import logging

from comparison.pipeline import compare_target

logging.basicConfig(filename=snakemake.log[0], level=logging.INFO, force=True,
                    format="%(asctime)s %(levelname)s %(message)s")
p = snakemake.params
reduced = {g: f"{p.cmp_dir}/reduced/{g}.h5" for g in p.gaits}
resolved = {g: {int(r): f"{p.cmp_dir}/eel/{g}/n{r}" for r in p.res} for g in p.gaits}
eel3d = {g: {int(r): f"{p.cmp_dir}/eel3d/{g}/n{r}" for r in p.res_3d} for g in p.gaits_3d}
compare_target(p.cfg, snakemake.input.alpha, snakemake.input.results, reduced, resolved, eel3d,
               dict(snakemake.output.items()))
