"""What a run writes while it steps: the field frames and the output schedule.

* :func:`field_writer`: the VTKHDF ImageData series of a level (:class:`ib_solver.run.vtkhdf.FieldSeriesWriter`),
  at the cell centres of the level's owned layout;
* :func:`field_frame`: one frame -- the velocity averaged to cell centres, the vorticity and
  the pressure -- from the fluid solver;
* :func:`next_multiple`: the output and checkpoint schedule of a run started from a state or
  resumed from a checkpoint.
"""

from __future__ import annotations

import math

import numpy as np

from ib_solver.fluid.measures import cell_velocity
from ib_solver.run import vtkhdf


def next_multiple(t0: float, dt: float, after: bool) -> float:
    """The first multiple of ``dt`` at or after ``t0`` (strictly after it if ``after``), to
    round-off."""
    k = math.ceil(t0 / dt - 1e-9)
    if after and k * dt <= t0 + 1e-12:
        k += 1
    return k * dt


def field_writer(path, level, resume_steps=None) -> vtkhdf.FieldSeriesWriter:
    """The field series of ``level`` (velocity, vorticity, pressure at its cell centres)."""
    h = level.dx
    origin = [level.lower[a] + 0.5 * h for a in range(level.dim)]
    return vtkhdf.FieldSeriesWriter(path, origin, [h] * level.dim, level.n,
                                {"velocity": level.dim,
                                 "vorticity": 1 if level.dim == 2 else 3, "pressure": 1},
                                resume_steps=resume_steps)


def field_frame(fluid) -> dict:
    """One frame of :func:`field_writer`'s series from the fluid's current state."""
    w = fluid.vorticity()
    w = np.stack(w, axis=-1) if isinstance(w, tuple | list) else w
    return {"velocity": cell_velocity(fluid.velocity), "vorticity": w,
            "pressure": fluid.pressure}
