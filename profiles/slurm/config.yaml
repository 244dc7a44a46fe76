# Cluster runs:  snakemake --profile profiles/slurm --configfile config/paper.yaml
# Needs snakemake-executor-plugin-slurm (a runtime dependency of undulate).
# Check first with a dry run:  snakemake -n --profile profiles/slurm --configfile config/paper.yaml
executor: slurm
jobs: 100
latency-wait: 60
rerun-incomplete: true
default-resources:
  slurm_partition: "normal"
  runtime: 30        # minutes
  mem_mb: 2000
  cpus_per_task: 1
# Per-rule resources, sized from the benchmark TSVs of a default run on a
# 2-core laptop (results/benchmarks/*.tsv) with headroom for the paper's
# resolutions (config/paper.yaml): the resolved eels dominate.
set-resources:
  cmp_resolved:        {runtime: 2880, mem_mb: 16000, cpus_per_task: 2}
  cmp_resolved_source: {runtime: 2880, mem_mb: 16000, cpus_per_task: 2}
  cmp_eel3d:           {runtime: 2880, mem_mb: 32000, cpus_per_task: 4}
  ib_eel2d_G0:         {runtime: 720, mem_mb: 8000, cpus_per_task: 2}
  ib_eel2d_G1:         {runtime: 720, mem_mb: 8000, cpus_per_task: 2}
  ib_eel2d_G2:         {runtime: 720, mem_mb: 8000, cpus_per_task: 2}
  ib_eel2d_Gglobal:    {runtime: 720, mem_mb: 8000, cpus_per_task: 2}
  ib_cylinder_re20:    {runtime: 240, mem_mb: 4000, cpus_per_task: 2}
  ib_cylinder_re40:    {runtime: 240, mem_mb: 4000, cpus_per_task: 2}
  ib_cylinder_re100:   {runtime: 480, mem_mb: 4000, cpus_per_task: 2}
  ib_cylinder_re200:   {runtime: 480, mem_mb: 4000, cpus_per_task: 2}
  ib_oscillating_cylinder: {runtime: 240, mem_mb: 4000, cpus_per_task: 2}
  ib_sphere_re100:     {runtime: 1440, mem_mb: 16000, cpus_per_task: 4}
  fig9:                {runtime: 120, mem_mb: 2000}
  fig12:               {runtime: 120, mem_mb: 2000}
  table3:              {runtime: 60, mem_mb: 2000}
  fig2:                {runtime: 60, mem_mb: 2000}
  optimise:            {runtime: 60, mem_mb: 2000}
