"""Snakemake script of rule `rank_resolved`: comparison.ranking_runs.run_resolved_gait."""

from comparison.ranking_runs import run_resolved_gait

run_resolved_gait(snakemake.config, snakemake.wildcards.gait, int(snakemake.wildcards.res),
                  snakemake.input.results, snakemake.params.outdir, snakemake.output.summary,
                  snakemake.log[0])
