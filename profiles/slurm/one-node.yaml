# UNDULATE_SLURM_RESOURCES for the smoke study on one small node (scripts/slurm-local, CI):
# every job fits one CPU and 1 GB (the smoke study's largest job stays under 300 MB
# resident) and has a 10-minute time limit (its longest job takes 15 s).
all: {runtime: 10, mem_mb: 1000}
