"""Start a run from the state of the same run at another resolution (grid sequencing).

A self-propelled eel needs several tail-beat periods to reach periodic
swimming, and a fine grid pays for every one of them.  Starting the fine run
from a coarser run's checkpoint at time ``t0`` (``python -m ib_solver run
--init-from CKPT``) pays only for the periods after ``t0``.  What is carried
over:

- the face velocities, the advection history ``N^n`` of the fluid solver's
  Adams-Bashforth step and the pressure, by separable linear interpolation
  in the periodic box (second order; the same grid maps onto itself exactly), read from the
  source level's padded, ghost-filled arrays (:func:`linear_resample`: the periodic wrap is
  the ghost fill's, as everywhere else);
- every body's rigid state (centre, velocity, rotation, force), the following
  frame's velocity, origin and acceleration, the time and the last step
  (none of which depends on the grid).

The interpolated velocity is not made discretely solenoidal here: a
checkpointed velocity is not either (it is taken after the constraint
correction, see :mod:`ib_solver.run.summaries`), and the first step's fluid
solve projects it.  The Lagrangian points are rebuilt at the new spacing from
the body's kinematics.  The diagnostics history starts again at ``t0``, so the
run's per-period speeds are those of the new grid only.

On the adaptive grid (:func:`load_into_adaptive`) the new run adds finer levels to the
source's hierarchy: the two share the coarsest level and the source's refinement ratios
(``amr.ratios`` of the source a leading part of the new run's), so the source's
hierarchy and its per-patch state are restored as they were and a regrid at the start
builds the new finer levels for the bodies' points and the vorticity there, prolonging
the velocity divergence-preservingly and projecting (:mod:`ib_solver.fluid.composite_regrid`,
as any regrid does).  Nothing is interpolated where the source had cells.

Only fully periodic domains are supported, and the two configurations must be
the same apart from the resolution, the output, analysis and run-control settings and the
discretisation's time step (``fluid.cfl``, ``time.dt_max``), advection scheme and time
level of the deformation velocity (:data:`FREE_KEYS`), so a state can be continued with
another step or scheme to measure those errors at a fixed grid.  After a change of
scheme the first step's Adams-Bashforth extrapolation uses the source scheme's ``N^n``
(a one-step inconsistency, like the interpolated ``N^n`` of a change of grid).  How long
the state takes to forget the coarse grid is measured, not assumed: see ``VALIDATION.md``.

"Regridding" in this package means the adaptive grid's (cells refined and coarsened as the
flow changes); this module is grid *sequencing*.
"""

from __future__ import annotations

import copy

import numpy as np

from ib_solver.fields import CellField, PatchArrays
from ib_solver.mesh import Level
from ib_solver.run import io
from undulate_shared.validation import ParameterError

# configuration keys that may differ between the source run and the new one
FREE_KEYS = ("resolution", "output", "analysis", "mesh.patches", "fluid.workers", "fluid.cfl",
             "fluid.viscous_number", "fluid.advection",
             "ib.deformation_velocity_time", "time.dt_max", "time.cfl_hard")
# and on the adaptive grid: the levels added (checked against the source's separately)
AMR_FREE_KEYS = ("amr.levels", "amr.ratios", "amr.vorticity_thresholds")


def _drop(cfg: dict, dotted: str) -> None:
    *head, last = dotted.split(".")
    d = cfg
    for k in head:
        d = d.get(k, {})
    d.pop(last, None)


def _differences(a, b, where: str = "") -> list[str]:
    if isinstance(a, dict) and isinstance(b, dict):
        out = []
        for k in sorted(set(a) | set(b)):
            out += _differences(a.get(k), b.get(k), f"{where}.{k}" if where else k)
        return out
    return [] if a == b else [where]


def linear_resample(src: PatchArrays, src_origin, src_h: float, dst_origin, dst_h: float,
                    dst_shape) -> np.ndarray:
    """Values of the ghost-filled one-patch field ``src`` (owned entry ``i`` at
    ``src_origin + i src_h`` per axis, at least one ghost layer) at ``dst_origin + j dst_h``,
    ``j`` in ``dst_shape``, by separable linear interpolation.  Positions that coincide with
    source entries (to 1e-9 of a cell) take their values exactly; the two source entries
    around a position must lie in the padded array (a level of the same periodic domain)."""
    if len(src.arrays) != 1:
        raise ParameterError("linear_resample reads a field of one patch")
    g = src.ghosts
    out = src.arrays[0]
    for axis, (o_s, o_d, m) in enumerate(zip(src_origin, dst_origin, dst_shape, strict=True)):
        s = (o_d - o_s) / src_h + np.arange(m) * (dst_h / src_h)
        near = np.rint(s)
        s = np.where(np.abs(s - near) < 1e-9, near, s)
        i0 = np.floor(s).astype(np.int64)
        w = s - i0
        if i0.min() + g < 0 or i0.max() + 1 + g >= out.shape[axis]:
            raise ParameterError("linear_resample: destination points outside the source's "
                                 "padded arrays")
        shape = [1] * out.ndim
        shape[axis] = m
        w = w.reshape(shape)
        lo = np.take(out, i0 + g, axis=axis)
        hi = np.take(out, i0 + 1 + g, axis=axis)
        out = (1.0 - w) * lo + w * hi            # exactly lo where w = 0
    return out


def _source(sim, path, free) -> tuple:
    """The checkpoint tree at ``path``, its validated configuration (run control back at
    the defaults, ``time.t_end`` the new run's), its integrator state and time; refused
    (naming ``init_from``) if the configurations differ in more than ``free`` or the state
    is not before the new run's ``time.t_end``."""
    from ib_solver.run.checkpoint import integrator_state
    from ib_solver.run.config import DEFAULTS, merge, recorded, validate

    tree = io.read_checkpoint(path)
    try:
        stored = recorded(tree["config_json"])
    except ParameterError as e:
        raise ParameterError(f"init_from {path}: the source run's configuration has {e}") from e
    a, b = copy.deepcopy(stored), sim.config_for_record()
    for k in free:
        _drop(a, k)
        _drop(b, k)
    diff = _differences(a, b)
    if diff:
        raise ParameterError(f"init_from {path}: the source run's configuration differs in "
                             f"{', '.join(diff)} (only {', '.join(free)} may differ)")
    src_cfg = merge(DEFAULTS, stored)      # the run-control keys back, at their defaults
    src_cfg["time"]["t_end"] = float(sim.cfg["time"]["t_end"])
    src_cfg = validate(src_cfg)
    state = integrator_state(tree, path)
    t0 = float(state["t"])
    t_end = float(sim.cfg["time"]["t_end"])
    if not t0 < t_end:
        raise ParameterError(f"init_from {path}: the source state is at t = {t0:g} s, "
                             f"not before time.t_end = {t_end:g} s")
    return tree, src_cfg, state, t0


def load_into_adaptive(sim, path) -> dict:
    """Set the adaptive ``sim``'s state from the checkpoint at ``path``: an adaptive run of
    the same configuration with fewer levels (module docstring).

    Returns ``{"path", "t", "resolution"}`` of the source.  Raises ``ParameterError``
    (naming ``init_from``) when the configurations differ in more than :data:`FREE_KEYS`
    and :data:`AMR_FREE_KEYS`, the source is uniform, its levels are not the new run's
    coarsest ones (the same coarsest cells, its ratios leading the new ratios, fewer
    levels), or it is not before ``time.t_end``.
    """
    _, src_cfg, state, t0 = _source(sim, path, FREE_KEYS + AMR_FREE_KEYS)
    cfg = sim.cfg
    src_r, new_r = list(src_cfg["_ratios"]), list(cfg["_ratios"])
    src_levels = int(src_cfg["amr"]["levels"])
    if src_levels < 2:
        raise ParameterError(f"init_from {path}: the source run is on a uniform grid "
                             "(amr.levels 1); an adaptive run starts from an adaptive state")
    src_coarse = float(src_cfg["resolution"]) / float(np.prod(src_r))
    new_coarse = float(cfg["resolution"]) / float(np.prod(new_r))
    if not (src_levels < int(cfg["amr"]["levels"]) and new_r[:len(src_r)] == src_r
            and abs(src_coarse - new_coarse) <= 1e-9 * new_coarse):
        raise ParameterError(
            f"init_from {path}: the source's levels must be the new run's coarsest ones: "
            f"the same coarsest level (source {src_coarse:g}, new {new_coarse:g} cells per "
            f"m), amr.ratios {src_r} leading the new {new_r}, and fewer levels (source "
            f"{src_levels}, new {cfg['amr']['levels']})")
    ib = sim.ib
    ib.load_lagrangian_state(state, step=0)
    ib.replace_fluid(ib.fluid.load_state_dict(state["fluid"]))
    sim.adaptive.accumulated = 0.0
    sim.adaptive.regrid(ib)
    return {"path": str(path), "t": t0, "resolution": float(src_cfg["resolution"])}


def load_into(sim, path) -> dict:
    """Set ``sim``'s integrator state from the checkpoint at ``path`` (another resolution).

    Returns ``{"path", "t", "resolution"}`` of the source.  Raises ``ParameterError``
    (naming ``init_from``) when the domain is not periodic, the configurations differ
    in more than :data:`FREE_KEYS`, or the source is not before ``time.t_end``.
    """
    from ib_solver.fields.layout import join_patches
    from ib_solver.run.build import build_domain

    grid = sim.grid
    if not grid.all_periodic:
        raise ParameterError(f"init_from needs a periodic domain (domain.bc all 'periodic'), "
                             f"got {list(grid.bc)!r}")
    tree, src_cfg, state, t0 = _source(sim, path, FREE_KEYS)
    src = Level(build_domain(src_cfg))
    fl = state["fluid"]
    has_prev = int(np.asarray(fl.get("has_prev", 0)))
    dim = grid.dim
    names = [f"u{d}" for d in range(dim)] + ["p"]
    if has_prev:
        names += [f"n_prev_{d}" for d in range(dim)]
    arrays = join_patches(src, fl["levels"][0]["patches"], names)
    new = {}
    for name in names:
        d = None if name == "p" else int(name[-1])
        field = CellField(src, 1) if d is None else PatchArrays(src, d, 1)
        field.scatter(arrays[name])
        if d is None:
            new[name] = linear_resample(field, src.cell_origin(), src.dx, grid.cell_origin(),
                                        grid.dx, grid.n)
        else:
            new[name] = linear_resample(field, src.face_origin(d), src.dx, grid.face_origin(d),
                                        grid.dx, grid.face_shape(d))
    sim.ib.load_lagrangian_state(state, step=0)
    sim.fluid.set_state([new[f"u{d}"] for d in range(dim)], new["p"],
                        [new[f"n_prev_{d}"] for d in range(dim)] if has_prev else None,
                        float(np.asarray(fl.get("dt_prev", 0.0))),
                        int(np.asarray(fl.get("steps", 0))))
    return {"path": str(path), "t": t0, "resolution": float(src_cfg["resolution"])}
