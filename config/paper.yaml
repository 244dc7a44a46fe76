# The paper's resolution for a cluster (SLURM):
#   snakemake --profile profiles/slurm --configfile config/paper.yaml
# Merged over config/config.yaml. Bhalla et al. (2013) used 4 AMR levels on
# 8L x 4L x L with a 32 x 16 x 8 coarsest level and refinement ratios 4, 4, 2:
# finest spacing L/128, convective CFL 0.1. Our grids are uniform, so the
# study brackets that spacing: 64, 128, 256 cells per L (2D), CFL 0.1, and
# a uniform 3D G0 run at L/64.
# Measured on one workstation (CFL 0.3, not 0.1): G2's U/(Lf) was 0.693 / 0.728 /
# 0.744 at 128 / 192 / 256 cells per L (observed order 1.1-1.9), so expect the
# 2 % tolerance below not to be met at 256 on a uniform grid.
comparison:
  resolved:
    resolutions: [64, 128, 256]
    t_end: 10.0
    snapshot_time: 5.0
    field_interval: 0.5
    tolerance: 0.02
    overrides: {fluid.cfl: 0.1}
  resolved_3d: {enabled: true, resolution: 64, t_end: 6.0}
  reduced: {N: 40, periods: 10, samples_per_period: 100, rtol: 1.0e-7}
