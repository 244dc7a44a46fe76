# The 3D self-propelled eel on the paper's adaptive hierarchy, for a cluster (SLURM):
#   snakemake -n --profile profiles/slurm compare fig10_3d fig11_3d --configfile config/paper3d.yaml
# (check with -n first; targets before --configfile). Merged over config/config.yaml: the 2D
# lines of Fig. 10 in 3D are then the default 2D study's finest grid (128 cells per L); merge it
# after config/paper.yaml (--configfile config/paper.yaml config/paper3d.yaml) for the paper
# study's 256.
#
# Bhalla et al. (2013): 8L x 4L x L, four levels, coarsest 32 x 16 x 8, ratios 4, 4, 2,
# |omega| > 2f tagged, CFL 0.1. Ours (ib_solver case eel3d-amr): cubic cells, so the coarsest
# is 32 x 16 x 4 (L/4) and the finest L/128 in every direction (the paper's is L/256 in z);
# the rungs 32 and 64 keep the coarsest L/4 with fewer levels (comparison.config.RUNGS_3D):
#   32: levels 3, ratios [4, 2]   64: 3, [4, 4]   128: 4, [4, 4, 2]   (thresholds 2f)
# Time step: CFL 0.3, as in 2D (fluid.cfl 0.1 in `overrides` triples the cost).
#
# Cost, measured on a 2-core machine with one thread for G0 (comparison.resolved.
# estimate_resources_3d models it and gives each rule's request, with a margin of 3):
#   L/32: ~27 000 cells, ~160 steps a period, ~0.1-0.2 CPU-s a step: ~3 CPU-min a gait
#   L/64: 80 000 cells at t = 0.3/f, 200 000 at 2/f, 313 000 at 8/f (the refined wake grows),
#         ~345 steps a period, ~1 CPU-s a step: 45 CPU-min and 1.5 GB for G0 to t = 8/f
#   L/128: 180 000 cells at t = 0.07/f, ~2 s a step; ~2 million cells once the wake is
#         refined (the L/64 run's refined volume): ~15 CPU-h and ~8 GB a gait (model)
# So ~65 CPU-h for the 12 runs, the four L/128 ones nearly all of it. Every run checkpoints
# every quarter period: a job stopped by its time limit resumes from its checkpoint.h5 when
# the command is given again. The profile's set-resources (profiles/slurm: 48 h, 32 GB for
# cmp_eel3d) take precedence over the rule's estimate; UNDULATE_SLURM_RESOURCES can change
# them. ib_solver.common.fluid.workers (a config slice) gives each job more FFT threads.
comparison:
  resolved_3d:
    enabled: true
    gaits: [G0, G1, G2, Gglobal]
    resolutions: [32, 64, 128]
    adaptive: true
    t_end: 8.0
    field_interval: 1.0          # Fig. 11 at 5/f and every period
    snapshot_time: 5.0
    checkpoint_interval: 0.25
    threshold: 4.0
