"""The incompressible fluid on a level: operators, advection, the level solvers, the step.

``operators`` (divergence, gradient, Laplacian, curl kernels on padded arrays), ``advection``
(limited upwind-biased fluxes), ``measures`` (divergence, vorticity, energy, enstrophy of a
field), ``poisson_fft`` (exact periodic solves), ``multigrid`` and ``bounded`` (the
projection on bounded domains), ``timestep`` (the step limits, AB2 weights), ``forcing``
(fringe), ``navier_stokes`` (:class:`INSSolver`, which owns the velocity, the pressure and
the advection history).
"""
