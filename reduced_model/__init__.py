"""Reduced chain-link models of undulatory swimming (Bhalla, Griffith & Patankar 2013).

Modules
-------
params      ChainParams (frozen, validated), presets TABLE1, TABLE2.
actuation   preferred joint curvature: TravellingWave (Eq. 11), CurvatureLawActuation
            (Eq. 55), NoActuation; smooth start.
flow        ExternalFlow: travelling transverse flow (Eqs. 34-37).
_kernels    Numba right-hand sides, analytic block-tridiagonal Jacobians, power terms.
simulate    simulate(params, model="pm"|"leading-order"|"constrained", ...) -> ChainResult.
frequency   periodic response of the linear leading-order chain per harmonic (Eq. 24 fast path).
power       power_budget(result): the six cycle-averaged terms of Eqs. 46-48.
targets     Fig. 2, Fig. 3, Table 3 (computation, figures, outputs).
analyses    Figs. 4-9, 12 (computation, figures, outputs): run_target(name, cfg, ...).
config      the workflow's reduced_model section: one frozen settings class per target block.
io          the package's only file writer/reader (HDF5, VTKHDF, CSV, figures, YAML).
cli         ``python -m reduced_model run|modes|power``.
modal, passive, sweeps   the physics of the analyses (Eqs. 25-54) behind Figs. 4-9, 12.
"""

import os as _os

# One BLAS thread (ours): SciPy's Radau does many tiny (3 x n) BLAS products per step; with a
# threaded OpenBLAS on a busy 2-core machine they cost ~15x more (measured at N = 640:
# 7.5 s vs 0.45 s). Effective only if this package is imported before NumPy (the command
# line, the workflow scripts, the benchmark); export OPENBLAS_NUM_THREADS=1 otherwise.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    _os.environ.setdefault(_var, "1")
del _os, _var
