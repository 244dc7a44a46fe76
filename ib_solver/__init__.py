"""ib_solver: incompressible flow with immersed bodies by the constraint-based IB method.

Layout (one module per concept; IBAMR's split between the Navier-Stokes solver
and the Lagrangian coupling, which meet only in :mod:`ib_solver.integrator`):

Fluid: ``grid`` (MAC grid), ``operators``, ``advection``, ``poisson_fft``,
``multigrid``, ``boundary``, ``navier_stokes`` (``INSSolver``), ``timestep``.

Immersed bodies: ``kernels`` (IB_4, IB_3 delta kernels), ``transfer``
(interpolation/spreading), ``lagrangian`` (point sets, centre, inertia),
``constraint`` (rigid projection and momentum-free deformation),
``bodies``, ``integrator`` (the coupled step), ``diagnostics``,
``simulation`` (a configured run), ``checkpoint``, ``config``, ``cases``,
``io`` (the only module that opens files) and ``__main__`` (the CLI:
``python -m ib_solver run --case cylinder-re40 --set resolution=24 --json``).
"""
