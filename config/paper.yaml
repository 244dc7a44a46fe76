# The convergence study at the paper's resolution and beyond, for a cluster (SLURM):
#   snakemake --profile profiles/slurm all --configfile config/paper.yaml
# Merged over config/config.yaml. Bhalla et al. (2013) used 4 AMR levels on
# 8L x 4L x L with a 32 x 16 x 8 coarsest level and refinement ratios 4, 4, 2:
# finest spacing L/128, convective CFL 0.1. Our grids are uniform. The 2D study
# below starts at that spacing and goes to L/768, which is what a 5 % tolerance
# needs (VALIDATION.md, "The convergence criterion"): at 512 cells per L the
# least-squares uncertainties of G0-G2 were 5.1-6.4 %.
#
# Grid sequencing: 384, 512 and 768 start from the 256 run's state at t = 7/f and
# run three periods on their own grid (the third period after a 2 : 1 switch was
# within 0.3 % of an uninterrupted run). Figs. 10-11 and the wake come from the
# 256 run, the finest that starts from rest.
#
# Box: the following frame (5L x 2L), the box of VALIDATION.md's 384/512 runs, a
# tenth of the cells of the paper's 8L x 4L at no cost to G0-G2 (frame vs lab:
# -1.0 to -1.5 % at 128-256 cells per L); `box: lab` gives the paper's domain.
# Gglobal's speed depends on the box and is not converged on any grid measured;
# config/gglobal_long.yaml, merged after this file, runs it from rest to t = 40/f.
#
# Time step: CFL 0.3, as measured. The step is part of the discretisation at a
# fixed grid (VALIDATION.md, "The time step at a fixed grid"); the paper's
# CFL 0.1 is `overrides: {fluid.cfl: 0.1}` and triples the cost.
#
# Cost: comparison.resolved.estimate_resources (with Gglobal's step count, the
# largest, and no margin) gives up to 6 h for each 768 run on one core and ~40 CPU-h
# for the whole study. Measured here: 1.1-1.3 GB resident for a 768 run, and
# 1 h 35 min for G0 at 768 alone on 2 cores with ib_solver.common.fluid.workers: 2.
comparison:
  resolved:
    resolutions: [128, 192, 256, 384, 512, 768]
    sequence_from: 256
    sequence_time: 7.0
    t_end: 10.0
    snapshot_time: 5.0
    field_interval: 0.5
    tolerance: 0.05
    overrides: {}
    box: frame
    checkpoint_interval: 0.25  # a 768 run is hours: lose at most a quarter period of it
  # the 3D eel: config/paper3d.yaml (merged after this file or after config/config.yaml)
  reduced: {N: 40, periods: 10, samples_per_period: 100, rtol: 1.0e-7}
