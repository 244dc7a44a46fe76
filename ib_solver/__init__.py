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

import os as _os

# One BLAS thread: the composite-grid solves make many vector products of 10^4-10^5 entries
# (GMRES); a threaded OpenBLAS on a busy 2-core machine made each one about 600 times slower
# (5.5 ms against 9 us for 46 000 entries, measured with a second run on the other core).  The
# uniform solver's FFTs have their own threads (``fluid.workers``).  Effective when this package
# is imported before NumPy (the command line, the workflow); export OPENBLAS_NUM_THREADS=1
# otherwise.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    _os.environ.setdefault(_var, "1")
del _os, _var
