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
io          the package's only file writer/reader (HDF5, VTKHDF, CSV, figures, YAML).
cli         ``python -m reduced_model run|modes|power``.
modal, passive, sweeps   analyses (Eqs. 25-54, Figs. 4-9, 12).
"""
