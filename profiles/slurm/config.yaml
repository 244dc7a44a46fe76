# Cluster runs:  snakemake --profile profiles/slurm --configfile config/paper.yaml
# Needs snakemake-executor-plugin-slurm (a runtime dependency of undulate).
executor: slurm
jobs: 100
latency-wait: 60
rerun-incomplete: true
default-resources:
  slurm_partition: "normal"
  runtime: 60        # minutes
  mem_mb: 4000
  cpus_per_task: 1
