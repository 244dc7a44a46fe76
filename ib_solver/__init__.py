"""ib_solver: incompressible flow with immersed bodies by the constraint-based IB method.

The folders are the architecture (IBAMR's split between the Navier-Stokes solver and the
Lagrangian coupling, which meet through one narrow interface):

* ``mesh``   -- index space and geometry: boxes, the domain, patches, levels, the hierarchy;
* ``fields`` -- patch data that knows its staggered location, and the ghost fill;
* ``fluid``  -- operators, advection, the level solvers (FFT, multigrid) and the
  Navier-Stokes step (:class:`~ib_solver.fluid.navier_stokes.INSSolver`, which owns the
  velocity, pressure and advection history);
* ``ib``     -- delta kernels, interpolation/spreading, Lagrangian points, the constraint,
  bodies, the following frame and the coupled step
  (:class:`~ib_solver.ib.integrator.IBIntegrator`, which owns the Lagrangian state);
* ``run``    -- configuration, cases, the run loop, outputs, summaries, checkpoints, grid
  sequencing and I/O (``ib_solver.run.io`` is the only module that opens files).

Command line: ``python -m ib_solver run --case cylinder-re40 --set resolution=24 --json``.
"""
