"""Running the solver: configuration, shipped cases, the run loop, outputs, summaries,
checkpoints, grid sequencing and file I/O.

``config`` (defaults, overrides, validation), ``cases`` (shipped cases and their references),
``build`` (hierarchy, fluid, bodies and integrator from a configuration), ``simulation``
(:class:`Simulation`, the run loop), ``history`` (recorded time series), ``outputs`` (field
frames and the output schedule), ``summaries`` (drag, lift, Strouhal number, recirculation,
swimming speeds), ``checkpoint`` (resumable state, per level and patch), ``sequencing`` (a
run started from another resolution's state), ``timestep_study`` (runs that differ in the
time step only: their changes and observed orders) and ``io`` (the only module that opens
files).
"""
