"""Moving the state of a composite-grid solver onto a new hierarchy (regridding).

:func:`regrid_solver` builds a :class:`~ib_solver.fluid.composite_ns.CompositeINSSolver` on
the new hierarchy and fills it level by level, coarsest first:

* level 0 (the whole domain, never changed) is copied (with ``point_values`` the old
  velocity's covered faces are synchronised back to the means of the fine faces first);
* on a finer level, every entry is first prolonged from the new coarser level
  (:mod:`ib_solver.fluid.prolongation`: the velocity divergence-preserving, the advection
  history piecewise linear, the pressure piecewise linear), then overwritten wherever the old
  hierarchy had the same level (the old fine data are kept as they were);
* the velocity is synchronised onto the coarser levels (conservative restriction; where the
  fine data came from the coarse level it gives the coarse values back) and its ghosts
  refilled; the pressure is averaged down;
* optionally a regrid projection (:class:`~ib_solver.fluid.composite_mac.CompositeProjection`)
  removes the divergence made where old fine data meet prolonged data.

On a bounded domain the ghosts beyond the sides are the physical rules of every level (the
prolongation next to a wall reads them) and the boundary faces are prolonged like the others,
then reset by those rules.  Walls, slip walls and a uniform inflow keep the field
divergence-free without the projection; a non-uniform (parabolic) inflow does not: each
level samples the profile at its own faces, and the mean of the fine inflow faces on a
coarse one differs from the coarse value by ``O(h^2)``, so a level appearing or vanishing at
the inflow changes the flux through it -- the regrid projection (the default) removes that.

The time-step history (``dt_prev``, the step count) carries over, so the AB2 step after a
regrid is the one it would have been.
"""

from __future__ import annotations

import numpy as np

from ib_solver.fields import FaceField
from ib_solver.fields.coarse_fine import refinement_ratio
from ib_solver.fields.ghosts import data_box
from ib_solver.fluid.composite_ns import CompositeINSSolver
from ib_solver.fluid.prolongation import match_coarse_divergence, prolong_cells, prolong_faces


def _copy_overlap(dst_arrays, dst_origins, dst_boxes, src_arrays, src_origins, src_boxes):
    """Copy ``src`` values into ``dst`` wherever their boxes (global indices) overlap."""
    for da, do, db in zip(dst_arrays, dst_origins, dst_boxes, strict=True):
        for sa, so, sb in zip(src_arrays, src_origins, src_boxes, strict=True):
            inter = db.intersection(sb)
            if not inter.empty:
                da[inter.slices(do)] = sa[inter.slices(so)]


def _fill_level(fields, cf, l) -> None:
    """Fill level ``l``'s ghosts (copies, coarse–fine from level ``l - 1``, copies)."""
    f = fields[l]
    f.fill_ghosts()
    if l > 0:
        cf.interpolate(f, fields[l - 1])
        f.fill_ghosts()


def regrid_solver(old: CompositeINSSolver, hierarchy, divergence_preserving: bool = True,
                  project: bool = True) -> CompositeINSSolver:
    """The state of ``old`` on ``hierarchy`` (same domain; level 0 unchanged); see the
    module docstring.  Returns the new solver (``old`` is left as it was)."""
    new = CompositeINSSolver(hierarchy, old.rho, old.mu, advection=old.advection, cfl=old.cfl,
                             viscous_number=old.viscous_number, tol=old.tol,
                             point_values=old.point_values)
    dim = new.dim
    old_vel = old.velocities
    if old.point_values:
        # the covered faces as the means of the fine faces again (what the divergence and
        # the divergence-preserving prolongation read), on copies: ``old`` is kept as it was
        old_vel = [f.copy() for f in old.velocities]
        old.projection.synchronise(old_vel)
    has_hist = old._n_prev is not None
    # the history as ghost-filled FaceFields per level (scratch, for the prolongation)
    old_hist = _history_fields(old) if has_hist else None
    new_hist = [FaceField(lev, 1) for lev in new.levels] if has_hist else None
    pcf = new.cell_solver.cf
    for l, lev in enumerate(new.levels):
        if l > 0:
            r = refinement_ratio(lev, new.levels[l - 1])
            for k, p in enumerate(lev.patches):
                for d in range(dim):
                    new.velocities[l][d].interior(k)[...] = prolong_faces(
                        new.velocities[l - 1][d], p.box, r)
                    if has_hist:
                        new_hist[l][d].interior(k)[...] = prolong_faces(new_hist[l - 1][d],
                                                                        p.box, r)
                pres = new.pressures[l]
                pres.arrays[k][p.box.slices(pres.origins[k])] = prolong_cells(
                    new.pressures[l - 1], p.box, r)
        if l < old.hierarchy.n_levels:
            olev = old.levels[l]
            for d in range(dim):
                src, dst = old_vel[l][d], new.velocities[l][d]
                _copy_overlap(dst.arrays, dst.origins, [data_box(p, d) for p in lev.patches],
                              src.arrays, src.origins, [data_box(p, d) for p in olev.patches])
                if has_hist:
                    src, dst = old_hist[l][d], new_hist[l][d]
                    _copy_overlap(dst.arrays, dst.origins,
                                  [data_box(p, d) for p in lev.patches], src.arrays,
                                  src.origins, [data_box(p, d) for p in olev.patches])
            src, dst = old.pressures[l], new.pressures[l]
            _copy_overlap(dst.arrays, dst.origins, [p.box for p in lev.patches], src.arrays,
                          src.origins, [p.box for p in olev.patches])
        if l > 0 and divergence_preserving:
            # the new fine cells (not under the old level l) take their coarse cells'
            # divergence, their faces on coarse faces as they now are (old or prolonged)
            old_boxes = (old.levels[l].boxes if l < old.hierarchy.n_levels else [])
            for k, p in enumerate(lev.patches):
                cbox = p.box.coarsen(r)
                fresh = np.ones(cbox.shape, dtype=bool)
                for ob in old_boxes:
                    inter = cbox.intersection(ob.coarsen(r))
                    if not inter.empty:
                        fresh[inter.slices(cbox.lo)] = False
                if fresh.any():
                    u = [new.velocities[l][d].interior(k) for d in range(dim)]
                    match_coarse_divergence(u, new.velocities[l - 1], p.box, r, lev.dx, fresh)
        # ghosts of this level, for the prolongation onto the next
        for d in range(dim):
            _fill_level([u[d] for u in new.velocities], new.cf[l], l)
            if has_hist:
                _fill_level([h[d] for h in new_hist], new.cf[l], l)
        pf = new.pressures
        pf[l].fill_ghosts()
        if l > 0:
            pcf[l].interpolate(pf[l], pf[l - 1])
            pf[l].fill_ghosts()
    new.fill_velocity()
    new.cell_solver.fill(new.pressures)
    if has_hist:
        new._n_prev = [[[new_hist[l][d].interior(k).copy() for d in range(dim)]
                        for k in range(len(lev.patches))] for l, lev in enumerate(new.levels)]
    new._dt_prev = old._dt_prev
    new.steps = old.steps
    new.version = old.version + 1
    if project:
        new.projection.project(new.velocities)
        new.fill_velocity()
    return new


def _history_fields(solver) -> list[FaceField]:
    """The solver's advection history ``N^n`` as ghost-filled FaceFields (one layer)."""
    out = []
    for l, lev in enumerate(solver.levels):
        f = FaceField(lev, 1)
        for k in range(len(lev.patches)):
            for d in range(solver.dim):
                f[d].interior(k)[...] = solver._n_prev[l][k][d]
        out.append(f)
    for d in range(solver.dim):
        for l in range(len(out)):
            _fill_level([f[d] for f in out], solver.cf[l], l)
    return out
