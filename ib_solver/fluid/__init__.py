"""The incompressible fluid on a level: operators, advection, the level solvers, the step.

``operators`` (divergence, gradient, Laplacian, curl kernels on padded arrays), ``advection``
(limited upwind-biased fluxes), ``measures`` (divergence, vorticity, energy, enstrophy of a
field), ``poisson_fft`` (exact periodic solves), ``multigrid`` and ``bounded`` (the
projection on bounded domains), ``timestep`` (the step limits, AB2 weights), ``forcing``
(fringe), ``navier_stokes`` (:class:`INSSolver`, which owns the velocity, the pressure and
the advection history).  On a composite (adaptive) grid: ``composite`` (cell Poisson and
Helmholtz), ``composite_face`` (the viscous solve), ``composite_mac`` (the projection),
``composite_matrix`` (the operators as sparse matrices), ``composite_ns``
(:class:`~ib_solver.fluid.composite_ns.CompositeINSSolver`), ``prolongation`` and
``composite_regrid`` (moving the state onto a new hierarchy).
"""
