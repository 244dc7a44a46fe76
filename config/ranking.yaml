# The full gait-ranking study (issue 27): 37 gaits at 64 cells per L and a subset at 128.
#   snakemake --cores 2 ranking_study --configfile config/ranking.yaml
# Measured on this machine (2 cores shared): ~1-5 wall-min per gait at 64 (t = 10/f; an
# unsettled run's extensions to at most 40/f cost up to 3.3 times its 12/f); the
# chain-model predictors ~7 CPU-s per gait (three chains), the kinematic ones < 0.5 CPU-s.
ranking:
  enabled: true
  n_sample: 32
  local_maxima: [3]
  resolution: 64
  fine_resolution: 128
  # a run not settled at t_end (12/f; 20 of the 46 runs of the 12/f study were not, at
  # settle_tol 1 %) goes on from its end state 4 periods at a time, to 40/f at most
  extend_periods: 4
  max_t_end: 40.0
  # >= 8 gaits on both grids: the named gaits, Gmax3 and the first four Sobol points (a
  # Sobol sequence's prefix is itself space-filling), fixed before the 64 runs were in; their
  # 64-cell speeds span 0.014-0.56 L f of the study's 0.001-0.56
  fine_gaits: [G0, G1, G2, Gglobal, Gmax3, S0, S1, S2, S3]
