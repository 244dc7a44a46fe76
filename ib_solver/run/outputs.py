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

from ib_solver.fluid.measures import Curl, cell_velocity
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


def amr_field_writer(path, hierarchy, ratios, resume_steps=None) -> vtkhdf.AMRSeriesWriter:
    """The OverlappingAMR field series of an adaptive run (the fields of :func:`field_writer`
    on every level's patches)."""
    dim = hierarchy.domain.dim
    return vtkhdf.AMRSeriesWriter(path, hierarchy.domain.lower, hierarchy.domain.dx, ratios,
                                  {"velocity": dim, "vorticity": 1 if dim == 2 else 3,
                                   "pressure": 1}, dim, resume_steps=resume_steps)


def amr_field_frame(fluid) -> list:
    """One step of :func:`amr_field_writer`'s series: per level, per patch ``(lo, hi,
    arrays)`` of the cell-centred velocity, vorticity and pressure."""
    curl = Curl()
    dim = fluid.dim
    levels = []
    for lev, u, p in zip(fluid.levels, fluid.velocities, fluid.pressures, strict=True):
        patches = []
        for k, patch in enumerate(lev.patches):
            vel = np.stack([_face_mean(u[d].interior(k), d) for d in range(dim)], axis=-1)
            if dim == 2:
                w = curl.patch_component(u, k, 0, 1)
            else:
                w = np.stack([curl.patch_component(u, k, a, b)
                              for a, b in ((1, 2), (2, 0), (0, 1))], axis=-1)
            pres = p.arrays[k][patch.box.slices(p.origins[k])].copy()
            patches.append((patch.box.lo, patch.box.hi,
                            {"velocity": vel, "vorticity": w, "pressure": pres}))
        levels.append(patches)
    return levels


def _face_mean(c: np.ndarray, d: int) -> np.ndarray:
    lo = [slice(None)] * c.ndim
    hi = [slice(None)] * c.ndim
    lo[d], hi[d] = slice(0, -1), slice(1, None)
    return 0.5 * (c[tuple(lo)] + c[tuple(hi)])


def field_frame(fluid) -> dict:
    """One frame of :func:`field_writer`'s series from the fluid's current state."""
    w = fluid.vorticity()
    w = np.stack(w, axis=-1) if isinstance(w, tuple | list) else w
    return {"velocity": cell_velocity(fluid.velocity), "vorticity": w,
            "pressure": fluid.pressure}
