# Gglobal's late state, for a cluster: merge after config/paper.yaml,
#   snakemake --profile profiles/slurm compare fig10 fig11 --configfile config/paper.yaml config/gglobal_long.yaml
# (check with -n first; targets before --configfile).
#
# Why: Gglobal's speed is not grid-converged by t = 10/f (VALIDATION.md, "Gglobal at
# 384 and 512 cells per L"). At 384 cells per L from rest it still gains ~1 % a period
# at period 18, and a run started on a finer grid from the 256 state at t = 7/f does
# not reach the fine grid's own state within three periods. So here every grid starts
# from rest (no grid sequencing) and runs 40 periods; `settled` in convergence.csv
# (comparison.resolved.settle_tol) says which grids reached periodic swimming, and
# the study is `converged` only if all did and the grid criterion holds.
#
# Its own results folder, so that it does not replace paper.yaml's Gglobal runs
# (t = 10/f, sequenced): the kinematics and reduced stages are rerun there (minutes).
#
# Cost (comparison.resolved.estimate_resources without margin; measured 0.47-0.66 s a
# step at 768 cells per L on 2 cores): ~120 CPU-h in all, ~80 h of it the 768 run
# (~200 000 steps). The SLURM profile asks 48 h per run: a run stopped by the limit
# resumes from its checkpoint.h5 when the command is given again. Drop 768 from
# `resolutions` to stay within ~40 CPU-h.
results_dir: results/gglobal_long
comparison:
  gaits: [Gglobal]
  resolved:
    sequence_from: null
    t_end: 40.0
    field_interval: 5.0   # Fig. 11's t = 5/f and every 5 periods: 8 field frames, not 80
    # the default 1 % a period would pass the 384 run from rest at period 18 (+0.97 %),
    # still rising after 18 periods; 0.5 % a period still passes the settled 128-256 runs
    # (in their last period run, frame box: 128 +0.32 % and 192 +0.14 % in the 20th,
    # 256 -0.09 % in the 10th)
    settle_tol: 0.005
