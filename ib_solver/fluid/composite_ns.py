"""Incompressible Navier–Stokes on a composite (multi-level) grid: one time step for all levels.

The equations and the time discretisation are those of
:mod:`ib_solver.fluid.navier_stokes` (AB2 advection, Crank–Nicolson viscosity, pressure at
the half step), solved on the valid faces and cells of a fixed hierarchy with the
pressure-increment projection of Brown, Cortez & Minion (2001):

1. the explicit right-hand side ``r = rho u^n/dt + (mu/2) L u^n - rho N^{n+1/2} + f
   - G p^{n-1/2}`` on every face of every level's patches, from the velocity with its
   coarse–fine ghosts (:mod:`ib_solver.fields.coarse_fine`) and the pressure with its
   own (:class:`~ib_solver.fields.coarse_fine.CellCoarseFine`);
2. per component the composite Helmholtz solve ``(rho/dt - (mu/2) L^c) u* = r``
   (:class:`~ib_solver.fluid.composite_face.CompositeFaceHelmholtz`);
3. the composite MAC projection (:class:`~ib_solver.fluid.composite_mac.CompositeProjection`):
   ``L^c phi' = D^c u*``, ``u^{n+1} = u* - G^c phi'``, coarse faces under finer levels
   synchronised;
4. ``p^{n+1/2} = p^{n-1/2} + (rho/dt) phi' - (mu/2) L^c phi'`` (zero mean over the valid
   cells), averaged down onto covered cells.

On a periodic domain this equals the exact coupled Fourier solve of the uniform solver
(the Helmholtz operator commutes with ``D`` and ``G`` there), so a hierarchy whose finest
level covers the domain reproduces :class:`~ib_solver.fluid.navier_stokes.INSSolver` to the
solvers' tolerance.  The time step is one for all levels (no subcycling): the finest level's
CFL number and viscous limit set it (:meth:`CompositeINSSolver.stable_dt`).

Bounded domains (walls, slip walls, inflow-outflow) have the boundary semantics of the
uniform solver (:mod:`ib_solver.fluid.bounded`): the velocity along its own non-periodic axis
holds the boundary faces, prescribed (walls, slip walls: 0; inflow: ``Domain.inflow_values``
at each level's resolution; outflow: the explicit first-order convective update
``u_b - dt U (u_b - u_{b-1}) / h`` with each level's own ``h``, then synchronised); the
ghosts beyond a side follow :class:`~ib_solver.fields.boundary.VelocityBC` on every level,
patches touching the boundary included, and the coarse–fine interpolation next to a side
reads the coarse level's physical ghosts.  Step 2 is then a defect correction
(:meth:`~ib_solver.fluid.composite_face.CompositeFaceHelmholtz.correct`: the residual of
``u^n`` with the boundary values of ``t^{n+1}``, a homogeneous solve for the correction), the
projection has zero-Neumann sides for ``phi'`` at walls and the inflow and ``phi' = 0`` at
the outflow (so the outflow faces are corrected and ``D^c u^{n+1} = 0``), and the pressure's
mean is removed only when no side fixes it (no outflow).  A hierarchy whose finest level
covers a bounded domain reproduces the uniform solver's multigrid path
(:class:`~ib_solver.fluid.bounded.BoundedStokes`) to the solvers' tolerance.

What is not done here (yet): refluxing of the advective momentum fluxes across coarse–fine
interfaces (the advection term is evaluated per level from the synchronised, ghost-filled
velocity, so total momentum is conserved only to the truncation error at the interfaces).
"""

from __future__ import annotations

import numpy as np

from ib_solver.fields import CellField, FaceField, G, VelocityBC
from ib_solver.fields.coarse_fine import FaceCoarseFine
from ib_solver.fields.ghosts import data_box
from ib_solver.fluid.advection import advection_term
from ib_solver.fluid.bounded import pressure_bcs
from ib_solver.fluid.composite_face import CompositeFaceHelmholtz, fill_composite_face
from ib_solver.fluid.composite_mac import CompositeProjection
from ib_solver.fluid.measures import Curl
from ib_solver.fluid.navier_stokes import fluid_parameters
from ib_solver.fluid.operators import as3d, ghost_offsets, gradient_kernel, momentum_rhs_kernel
from ib_solver.fluid.timestep import SimulationBlowUp, ab2_weights, convective_dt, viscous_dt
from ib_solver.mesh import Hierarchy
from undulate_shared.validation import (
    ParameterError,
    require_positive,
    require_range,
)

_DUMMY = np.zeros((1, 1, 1))


class CompositeINSSolver:
    """Navier–Stokes on the valid cells and faces of a fixed hierarchy (module doc).

    Parameters
    ----------
    hierarchy : Hierarchy
        Level 0 covers the domain (periodic or bounded); finer levels properly nested.
    rho, mu : float
        Density [kg/m^3] (> 0) and dynamic viscosity [Pa s] (>= 0).
    advection, cfl, viscous_number :
        As for :class:`~ib_solver.fluid.navier_stokes.INSSolver`.
    tol : float
        Relative residual of the composite solves.
    point_values : bool
        Coarse stencils read point values of the faces a finer level covers instead of the
        means of the fine faces (:func:`~ib_solver.fluid.composite_face.fill_composite_face`;
        second order in the maximum norm next to the fine level).  Default True (False: the
        scheme of the adaptive runs made before 2026-12-21).

    Attributes
    ----------
    velocities : list of FaceField
        ``u^n`` per level (coarse faces under finer levels synchronised, ghosts filled).
    pressures : list of CellField
        ``p^{n-1/2}`` per level [Pa] (covered cells averaged down).

    The immersed-body integrator (:class:`~ib_solver.ib.integrator.IBIntegrator`) sees the
    finest level through the interface of the uniform solver: :attr:`level`,
    :attr:`velocity` (the finest level's FaceField), :meth:`advance` with a force on that
    level, :meth:`touch` after spreading into it, :meth:`project`, :meth:`stable_dt`,
    :meth:`check_step` and :attr:`version`.
    """

    def __init__(self, hierarchy, rho: float, mu: float, advection: str = "koren",
                 cfl: float = 0.3, viscous_number: float | None = 1.0, tol: float = 1e-11,
                 point_values: bool = True):
        if not isinstance(hierarchy, Hierarchy):
            raise ParameterError(f"hierarchy must be an ib_solver.mesh.Hierarchy, got "
                                 f"{type(hierarchy).__name__}")
        dom = hierarchy.domain
        self.point_values = bool(point_values)
        self.hierarchy = hierarchy
        self.levels = hierarchy.levels
        self.dim = dom.dim
        (self.rho, self.mu, self.advection, self.cfl,
         self.viscous_number) = fluid_parameters(rho, mu, advection, cfl, viscous_number)
        self.tol = require_range("tol", tol, 0.0, 1.0, lo_open=True, hi_open=True)
        self.velocities = [FaceField(lev, G, VelocityBC(dom)) for lev in self.levels]
        plo, phi_hi = pressure_bcs(dom)
        self.projection = CompositeProjection(hierarchy, plo, phi_hi, tol=tol)
        self.cell_solver = self.projection.solver
        self.pressures = [CellField(lev, 1, self.cell_solver.bc) for lev in self.levels]
        self.cf = [None] + [FaceCoarseFine(self.levels[l], self.levels[l - 1])
                            for l in range(1, len(self.levels))]
        self.helmholtz = CompositeFaceHelmholtz(hierarchy, 1.0, 0.0, tol=tol,
                                                point_values=self.point_values)
        self._rhs = [[[np.empty(data_box(p, d).shape) for p in lev.patches]
                      for lev in self.levels] for d in range(self.dim)]
        self._n_now = self._history_arrays()
        self._n_prev = None
        self._dt_prev = 0.0
        self._phi_prev = None
        self.steps = 0
        self.version = 0
        self.last_info = {}

    def _history_arrays(self):
        return [[[np.empty(data_box(p, d).shape) for d in range(self.dim)]
                 for p in lev.patches] for lev in self.levels]

    # ------------------------------------------------------------------ state
    def fill_velocity(self) -> None:
        """Synchronise the velocity (finest level down) and fill every ghost, coarse–fine
        ghosts included."""
        for d in range(self.dim):
            fill_composite_face([u[d] for u in self.velocities], self.cf, self.point_values)

    def set_velocity(self, values) -> None:
        """Set the velocity from a callable ``values(d, x)`` of the face coordinates
        (``x`` a tuple of arrays, one per axis) or from per-level FaceFields; then fill."""
        if callable(values):
            for lev, u in zip(self.levels, self.velocities, strict=True):
                for d, comp in enumerate(u):
                    for k in range(len(lev.patches)):
                        comp.arrays[k][...] = values(d, face_coordinates(lev, comp, k))
        else:
            for u, v in zip(self.velocities, values, strict=True):
                u.assign(v)
        self.fill_velocity()
        self.version += 1

    @property
    def level(self):
        """The finest level (where immersed bodies live)."""
        return self.levels[-1]

    @property
    def velocity(self) -> FaceField:
        """The finest level's velocity (ghosts filled)."""
        return self.velocities[-1]

    def touch(self) -> None:
        """Record a change of the finest level's velocity made in place (spreading; its
        same-level ghosts refilled by the caller): synchronise the coarser levels and refill
        every coarse–fine ghost."""
        self.fill_velocity()
        self.version += 1

    def clear_pressure(self) -> None:
        """Set the pressure to zero on every level."""
        for p in self.pressures:
            for a in p.arrays:
                a[...] = 0.0

    def project(self):
        """Project the composite velocity onto the discretely divergence-free fields
        (:class:`~ib_solver.fluid.composite_mac.CompositeProjection`); returns ``phi`` per
        level [m^2/s]."""
        phi, _ = self.projection.project(self.velocities)
        self.fill_velocity()
        self.version += 1
        return phi

    # ------------------------------------------------------------------ time step
    def speeds(self) -> list[float]:
        """``max |u_d|`` over every level, per component [m/s]."""
        return [max(u[d].max_abs() for u in self.velocities) for d in range(self.dim)]

    def stable_dt(self, speeds=None) -> float:
        """The largest step [s] the finest level's CFL number and viscous limit allow."""
        speeds = self.speeds() if speeds is None else speeds
        h = self.levels[-1].dx
        dt = convective_dt(None, h, self.cfl, self.hierarchy.domain.inflow_peak,
                           speeds=speeds)
        if self.viscous_number is not None:
            dt = min(dt, viscous_dt(self.rho, self.mu, h, self.dim, self.viscous_number))
        if not np.isfinite(dt):
            raise ParameterError("stable_dt: fluid at rest with no viscous limit, no time-step "
                                 "limit")
        return float(dt)

    def advance(self, dt: float, force=None, pressure: bool = True) -> None:
        """Advance every level by one step ``dt`` [s].

        ``force`` (optional): body-force density [N/m^3], a FaceField on the finest level
        (immersed bodies and their forcing live there; coarser levels get none) or a list
        with a FaceField or None per level (the patch data boxes are read).  ``pressure`` is
        accepted for the uniform solver's interface (the pressure is always computed)."""
        dt = require_positive("dt", dt)
        if isinstance(force, FaceField):
            if force.level is not self.levels[-1]:
                raise ParameterError("force: a FaceField must live on the finest level")
            force = [None] * (len(self.levels) - 1) + [force]
        if force is not None and len(force) != len(self.levels):
            raise ParameterError(f"force must hold one FaceField (or None) per level "
                                 f"({len(self.levels)}), got {len(force)}")
        dim, rho, mu = self.dim, self.rho, self.mu
        w_now, w_old = ab2_weights(dt, self._dt_prev, self._n_prev is not None)
        c_now, c_old = -rho * w_now, -rho * w_old
        g0, g = ghost_offsets(dim, G)
        self.cell_solver.fill(self.pressures)
        gp0, gp = ghost_offsets(dim, 1)
        for l, (lev, u) in enumerate(zip(self.levels, self.velocities, strict=True)):
            f_l = None if force is None else force[l]
            for k in range(len(lev.patches)):
                up = u.patch(k)
                n_now = self._n_now[l][k]
                advection_term(up, self.advection, lev.dx, out=n_now)
                for d in range(dim):
                    out = self._rhs[d][l][k]
                    nold = _DUMMY if self._n_prev is None else as3d(self._n_prev[l][k][d])
                    fd = _DUMMY if f_l is None else as3d(f_l[d].interior(k))
                    momentum_rhs_kernel(as3d(up[d]), as3d(out), lev.dx, g0, g, rho / dt,
                                        0.5 * mu, as3d(n_now[d]), c_now, nold, c_old, fd,
                                        f_l is not None)
                    grad = np.empty(out.shape)
                    gradient_kernel(as3d(self.pressures[l].arrays[k]), d + 3 - dim, as3d(grad),
                                    lev.dx, gp0, gp)
                    out -= grad
        self.helmholtz.set_coefficients(rho / dt, 0.5 * mu)
        info = {"helmholtz_iterations": []}
        bounded = not self.hierarchy.domain.all_periodic
        if bounded:
            self._outflow_values(dt)
        for d in range(dim):
            comps = [u[d] for u in self.velocities]
            if bounded:
                # the guess u^n with the boundary values of t^{n+1}, every ghost rule
                fill_composite_face(comps, self.cf, self.point_values)
                self.helmholtz.correct(d, comps, self._rhs[d])
            else:
                views = self.helmholtz.interiors(comps)
                x = self.helmholtz.solve(d, self._rhs[d], x0=views)
                self.helmholtz.from_vector(d, x, views)
            fill_composite_face(comps, self.cf, self.point_values)
            info["helmholtz_iterations"].append(self.helmholtz.last_info["iterations"])
        # warm start: the previous step's increment (it changes slowly from step to step)
        phi, pinfo = self.projection.project(self.velocities, x0=self._phi_prev)
        self._phi_prev = self.cell_solver.to_vector(phi)
        info["projection_iterations"] = pinfo["iterations"]
        self.fill_velocity()
        lphi = self.cell_solver.apply(phi)              # -L^c phi'
        for l, lev in enumerate(self.levels):
            p, q = self.pressures[l], phi[l]
            for k, patch in enumerate(lev.patches):
                sl = patch.box.slices(p.origins[k])
                p.arrays[k][sl] += (rho / dt) * q.arrays[k][patch.box.slices(q.origins[k])] \
                    + 0.5 * mu * lphi[l][k]
        if self.cell_solver.singular:
            self._remove_pressure_mean()
        else:
            self.cell_solver.fill(self.pressures)
        self._check_finite(dt)
        if self._n_prev is None:
            self._n_prev = self._history_arrays()
        self._n_prev, self._n_now = self._n_now, self._n_prev
        self._dt_prev = dt
        self.steps += 1
        self.version += 1
        self.last_info = info

    def _outflow_values(self, dt: float) -> None:
        """Set the outflow faces of every level to ``t^{n+1}``: the explicit first-order
        convective update ``u_b - dt U (u_b - u_{b-1}) / h`` (``U = Domain.inflow``, each
        level's own ``h``; :meth:`~ib_solver.fluid.bounded.BoundedStokes.boundary_values`).
        Walls and the inflow need nothing: their faces are set by the ghost rules."""
        dom = self.hierarchy.domain
        if dom.bc[0] != "inflow-outflow":
            return
        for lev, u in zip(self.levels, self.velocities, strict=True):
            c = max(dom.inflow, 0.0) * dt / lev.dx
            comp = u[0]
            for k, p in enumerate(lev.patches):
                if p.box.hi[0] != lev.n[0] - 1:
                    continue
                v = comp.interior(k)
                v[-1] -= c * (v[-1] - v[-2])

    def _remove_pressure_mean(self) -> None:
        s = self.cell_solver
        v = s.to_vector(self.pressures)
        mean = float(np.dot(v, s.volumes) / s.volumes.sum())
        for p in self.pressures:
            for a in p.arrays:
                a -= mean
        s.fill(self.pressures)

    def _check_finite(self, dt) -> None:
        for l, u in enumerate(self.velocities):
            for d in range(self.dim):
                if not np.isfinite(u[d].max_abs()):
                    raise FloatingPointError(
                        f"composite Navier–Stokes step {self.steps + 1} (dt = {dt:.3e} s) "
                        f"produced a non-finite u[{d}] on level {l}; the run is unstable "
                        "(check dt against stable_dt and the forcing)")

    def check_step(self, dt: float, cfl_hard: float, step: int, t: float) -> list[float]:
        """Stop an unstable run: raise :class:`~ib_solver.fluid.timestep.SimulationBlowUp` if
        a velocity is NaN or ``max|u_d| dt / h`` exceeds ``cfl_hard`` on some level (naming
        the step, the time and the level); otherwise return ``max|u_d|`` over the levels."""
        speeds = [0.0] * self.dim
        for l, (lev, u) in enumerate(zip(self.levels, self.velocities, strict=True)):
            for d in range(self.dim):
                v = u[d].max_abs()
                speeds[d] = max(speeds[d], v)
                if not v * dt / lev.dx <= cfl_hard:
                    what = "NaN velocity" if not np.isfinite(v) else (
                        f"CFL {v * dt / lev.dx:.3g} > {cfl_hard}")
                    raise SimulationBlowUp(f"blow-up at step {step}, t = {t:.6g} s: {what} in "
                                           f"u[{d}] on level {l}")
        return speeds

    # ------------------------------------------------------------------ state
    def state_dict(self) -> dict:
        """Every piece of state the next :meth:`advance` uses (copies), with the hierarchy:
        ``"has_prev"``, ``"dt_prev"``, ``"steps"``, ``"phi_prev"`` (the warm start of the
        projection, empty if none) and ``"levels"``, one mapping per level with ``"ratio"``
        and ``"patches"``: each patch ``"lo"``, ``"hi"`` (its box), ``"u<d>"`` (the velocity
        on all its faces, both end faces included), ``"p"`` and, when ``has_prev``,
        ``"n_prev_<d>"``."""
        levels = []
        for l, lev in enumerate(self.levels):
            patches = []
            for k, p in enumerate(lev.patches):
                piece = {"lo": np.array(p.box.lo), "hi": np.array(p.box.hi)}
                for d in range(self.dim):
                    piece[f"u{d}"] = self.velocities[l][d].interior(k).copy()
                    if self._n_prev is not None:
                        piece[f"n_prev_{d}"] = self._n_prev[l][k][d].copy()
                pf = self.pressures[l]
                piece["p"] = pf.arrays[k][p.box.slices(pf.origins[k])].copy()
                patches.append(piece)
            levels.append({"ratio": lev.ratio, "patches": patches})
        return {"has_prev": int(self._n_prev is not None), "dt_prev": float(self._dt_prev),
                "steps": int(self.steps), "levels": levels,
                "phi_prev": (np.zeros(0) if self._phi_prev is None else self._phi_prev.copy())}

    def load_state_dict(self, state: dict) -> CompositeINSSolver:
        """Restore :meth:`state_dict` output; returns the solver holding it: ``self`` when
        the stored hierarchy is this solver's, else a new solver on the stored hierarchy."""
        from ib_solver.mesh import Box, Level

        dom = self.hierarchy.domain
        stored = []
        for lv in state["levels"]:
            boxes = [Box(tuple(int(v) for v in np.atleast_1d(pc["lo"])),
                         tuple(int(v) for v in np.atleast_1d(pc["hi"]))) for pc in lv["patches"]]
            stored.append((int(np.asarray(lv["ratio"])), boxes))
        same = len(stored) == len(self.levels) and all(
            r == lev.ratio and b == list(lev.boxes)
            for (r, b), lev in zip(stored, self.levels, strict=True))
        target = self
        if not same:
            levels = [Level(dom, b, ratio=r, number=l) for l, (r, b) in enumerate(stored)]
            target = CompositeINSSolver(Hierarchy(dom, levels), self.rho, self.mu,
                                        advection=self.advection, cfl=self.cfl,
                                        viscous_number=self.viscous_number, tol=self.tol,
                                        point_values=self.point_values)
        target._load(state)
        return target

    def _load(self, state: dict) -> None:
        has_prev = bool(int(np.asarray(state["has_prev"])))
        self._n_prev = self._history_arrays() if has_prev else None
        for l, (lev, lv) in enumerate(zip(self.levels, state["levels"], strict=True)):
            for k, (p, pc) in enumerate(zip(lev.patches, lv["patches"], strict=True)):
                for d in range(self.dim):
                    self.velocities[l][d].interior(k)[...] = np.asarray(pc[f"u{d}"])
                    if has_prev:
                        self._n_prev[l][k][d][...] = np.asarray(pc[f"n_prev_{d}"])
                pf = self.pressures[l]
                pf.arrays[k][p.box.slices(pf.origins[k])] = np.asarray(pc["p"])
        self.fill_velocity()
        self.cell_solver.fill(self.pressures)
        phi = np.asarray(state.get("phi_prev", np.zeros(0)), dtype=float)
        self._phi_prev = phi.copy() if phi.size else None
        self._dt_prev = float(np.asarray(state["dt_prev"]))
        self.steps = int(np.asarray(state["steps"]))
        self.version += 1

    # ------------------------------------------------------------------ measures
    def max_divergence(self) -> float:
        """``max |D^c u|`` over the valid cells [1/s].  No side effect: the divergence reads
        synchronised faces (the means of the fine faces), which with :attr:`point_values` are
        not the state's covered faces, so it is taken of a copy (a diagnostic that changed
        them changed the next step: a resumed run then differed from an uninterrupted one)."""
        u = [f.copy() for f in self.velocities] if self.point_values else self.velocities
        return self.projection.max_divergence(u)

    def _valid_faces(self, d: int):
        """Component ``d`` on the valid faces and each face's control volume
        (:func:`~ib_solver.fluid.composite_face.face_volumes`: they tile the domain)."""
        vals = self.helmholtz.to_vector(d, self.helmholtz.interiors(
            [u[d] for u in self.velocities]))
        return vals, self.helmholtz.volumes[d]

    def momentum(self) -> list[float]:
        """``rho sum u_d dV`` over the valid faces, per component [kg m/s], with control
        volumes that tile the domain (a fine face on a coarse–fine interface reaches half a
        coarse cell outward).  Not conserved to round-off across coarse–fine interfaces: the
        face unknowns' fluxes are not refluxed (IBAMR's scheme), so the total drifts at the
        truncation error, second order in the grid spacing
        (``tests/ib_solver/test_composite_ns.py``).  On a bounded domain the prescribed
        boundary faces are left out (:func:`~ib_solver.fluid.composite_face.face_volumes`)."""
        return [float(self.rho * np.dot(*self._valid_faces(d))) for d in range(self.dim)]

    def enstrophy(self) -> float:
        """``(1/2) sum |omega|^2 dV`` over the valid cells [m^dim / s^2] (the vorticity of
        :class:`~ib_solver.fluid.measures.Curl` on each level)."""
        curl = Curl()
        w2 = [[curl.patch_magnitude(u, k)**2 for k in range(len(lev.patches))]
              for lev, u in zip(self.levels, self.velocities, strict=True)]
        return 0.5 * _valid_cell_sum(self, w2)

    def kinetic_energy(self) -> float:
        """``(rho/2) sum u_d^2 dV`` over the valid faces [J]."""
        e = 0.0
        for d in range(self.dim):
            vals, vols = self._valid_faces(d)
            e += float(np.dot(vals * vals, vols))
        return 0.5 * self.rho * e


def _valid_cell_sum(solver, per_patch) -> float:
    """``sum`` over the valid cells of per-level, per-patch cell arrays times the volume."""
    s = 0.0
    for l, lev in enumerate(solver.levels):
        for k in range(len(lev.patches)):
            s += float(per_patch[l][k][solver.cell_solver.masks[l][k]].sum()) * lev.cell_volume
    return s


def face_coordinates(level, comp, k) -> tuple[np.ndarray, ...]:
    """Coordinates [m] of every entry of patch ``k``'s padded array of face component
    ``comp`` (``indexing="ij"`` arrays)."""
    arr, o, h = comp.arrays[k], comp.origins[k], level.dx
    axes = [level.domain.lower[a] + (np.arange(arr.shape[a]) + o[a]
                                     + (0.0 if a == comp.d else 0.5)) * h
            for a in range(level.dim)]
    return tuple(np.meshgrid(*axes, indexing="ij"))
