"""Incompressible Navier–Stokes on the MAC grid at constant density.

Equations (SI units): ``rho (du/dt + div(u u)) = -grad p + mu lap u + f``, ``div u = 0``.

Time stepping (our choice; the paper, Bhalla et al. 2013, uses IBAMR and does not state the
fluid scheme): second-order Adams–Bashforth (AB2, variable step) for the advection term and
Crank–Nicolson for viscosity, pressure at the half step,

    rho (u^{n+1} - u^n)/dt + rho N^{n+1/2} = -G p^{n+1/2} + (mu/2) L (u^{n+1} + u^n) + f,
    D u^{n+1} = 0,
    N^{n+1/2} = (1 + r/2) N^n - (r/2) N^{n-1},   r = dt / dt_prev,

with ``N = div(u u)`` from :mod:`ib_solver.fluid.advection`.  The very first step (no history)
uses ``N^{n+1/2} = N^n`` (one first-order step, global accuracy stays second order).  The
body force ``f`` is taken as given by the caller (it should be centred at ``t^{n+1/2}``).

* **Fully periodic domains** solve this coupled Stokes system *exactly* in Fourier space: the
  Helmholtz operator ``H = rho/dt - (mu/2) L`` commutes with ``D`` and ``G``, so
  ``L p = D r`` and ``u^{n+1} = H^{-1}(r - G p)`` with ``r`` the explicit right-hand side.
  This equals the pressure-increment projection (Brown, Cortez & Minion 2001) with its
  pressure update, at the cost of ``dim`` forward and ``dim + 1`` inverse real FFTs.
* **Non-periodic domains** use the pressure-increment projection method of Brown, Cortez &
  Minion (2001): a Helmholtz solve for ``u*`` with ``-G p^{n-1/2}`` on the right-hand side
  and the velocity boundary values, a Poisson solve ``L phi = (rho/dt) D u*`` (homogeneous
  Neumann at walls and inflow, ``phi = 0`` at the outflow), ``u^{n+1} = u* - (dt/rho) G phi``
  and ``p^{n+1/2} = p^{n-1/2} + phi - (mu dt / (2 rho)) L phi``; both solves by the geometric
  multigrid of :mod:`ib_solver.fluid.multigrid` (see :mod:`ib_solver.fluid.bounded`).

State: the solver owns the velocity (a :class:`~ib_solver.fields.data.FaceField` on its
level, ghost-filled after every change), the pressure ``p^{n+1/2}`` [Pa] of the last step and
the advection history ``N^n`` (owned-layout arrays, see :mod:`ib_solver.mesh.hierarchy`).
The explicit right-hand side is evaluated patch by patch from the padded velocity; the
implicit solve is a level solve on the owned layout (Fourier on a periodic domain, multigrid
on a bounded one) whose result is scattered back to the patches.

The pressure's additive constant: zero mean on periodic grids; with walls only it
is the previous pressure plus a zero-mean increment; with an outflow the increments vanish on
the outflow face, so the level is fixed by the start-up steps (a constant offset of order
``h dp/dx`` of the first step remains -- harmless for an incompressible flow, where only
``G p`` enters).  Vorticity, energy and divergence: :mod:`ib_solver.fluid.measures`.

Time step (:meth:`INSSolver.stable_dt`, :mod:`ib_solver.fluid.timestep`): the convective CFL
limit, and a viscous limit ``dt <= viscous_number rho h^2 / (2 dim mu)`` that Crank–Nicolson
does not need for stability: it is a setting (``fluid.viscous_number``), 1 by default (the
grid-scale mode damped, not sign-alternating), ``None`` to drop it.

Advection scheme (our choice, see :mod:`ib_solver.fluid.advection`): default ``"koren"``, the
kappa = 1/3 upwind-biased reconstruction with the Koren TVD limiter -- bounded, free of
grid-scale oscillation in the Re = 5600 thin-shear-layer test of
``tests/ib_solver/test_fluid_navier_stokes.py``; second order in L1 and first order in the
maximum norm near smooth extrema (where the limiter clips).  ``"upwind3"`` (unlimited,
second order in the maximum norm) is the choice for smooth flows.
"""

from __future__ import annotations

import numpy as np

from ib_solver.fields import FaceField, G, VelocityBC
from ib_solver.fields.layout import join_patches, split_patches
from ib_solver.fluid import measures
from ib_solver.fluid.advection import SCHEMES, advection_term
from ib_solver.fluid.bounded import BoundedStokes
from ib_solver.fluid.operators import as3d, ghost_offsets, momentum_rhs_kernel, where_max_abs
from ib_solver.fluid.poisson_fft import PeriodicStokes
from ib_solver.fluid.timestep import SimulationBlowUp, ab2_weights, convective_dt, viscous_dt
from ib_solver.mesh import Hierarchy, Level
from undulate_shared.validation import (
    ParameterError,
    require_choice,
    require_int,
    require_nonnegative,
    require_positive,
    require_range,
)

_DUMMY = np.zeros((1, 1, 1))


def fluid_parameters(rho, mu, advection, cfl, viscous_number):
    """The checked ``(rho, mu, advection, cfl, viscous_number)`` of a Navier–Stokes solver
    (:class:`INSSolver` and the composite-grid one): ``rho > 0``, ``mu >= 0``, a scheme of
    :mod:`ib_solver.fluid.advection`, ``cfl`` in (0, 1], ``viscous_number > 0`` or None."""
    return (require_positive("rho", rho), require_nonnegative("mu", mu),
            require_choice("advection", advection, tuple(SCHEMES)),
            require_range("cfl", cfl, 0.0, 1.0, lo_open=True),
            None if viscous_number is None else require_positive("viscous_number",
                                                                 viscous_number))


class INSSolver:
    """Incompressible Navier–Stokes solver on one level that covers the domain.

    Parameters
    ----------
    level : Level or Hierarchy
        The level (a hierarchy of one level is taken as its level; an adaptive hierarchy
        is not solved here yet).
    rho : float
        Density [kg/m^3], > 0.
    mu : float
        Dynamic viscosity [Pa s], >= 0.
    advection : str
        ``"koren"`` (default, limited third-order upwind-biased), ``"upwind3"`` or
        ``"centered"``; see :mod:`ib_solver.fluid.advection`.
    cfl : float
        Convective CFL number used by :meth:`stable_dt`, in (0, 1]; default 0.3.
    viscous_number : float or None
        Viscous limit of :meth:`stable_dt`: ``dt <= viscous_number * rho h^2 / (2 dim mu)``
        (the explicit-diffusion limit; at ``viscous_number = 1`` Crank–Nicolson damps the
        grid-scale mode completely, beyond it that mode oscillates in sign).  In (0, inf),
        or None for no viscous limit (Crank–Nicolson is unconditionally stable).
    workers : int
        Threads for scipy.fft.
    mg_tol : float
        Relative residual tolerance of the multigrid solves (non-periodic domains).
    parallel : bool
        Use the Numba-threaded advection kernels (default False: on the 2-core development
        machine they were slower, see ``benchmarks/bench_fluid.py``; set
        ``NUMBA_THREADING_LAYER=workqueue``).

    Attributes
    ----------
    velocity : FaceField
        ``u^n`` between steps (after :meth:`advance`, ``u^{n+1}``), ghosts filled.
    """

    def __init__(self, level, rho: float, mu: float, advection: str = "koren",
                 cfl: float = 0.3, viscous_number: float | None = 1.0, workers: int = 2,
                 mg_tol: float = 1e-10, parallel: bool = False):
        hierarchy = None
        if isinstance(level, Hierarchy):
            if level.n_levels != 1:
                raise ParameterError(f"INSSolver solves a hierarchy of one level, got "
                                     f"{level.n_levels} levels")
            hierarchy, level = level, level.finest
        if not isinstance(level, Level):
            raise ParameterError(f"level must be an ib_solver.mesh.Level, got "
                                 f"{type(level).__name__}")
        if not level.covers_domain:
            raise ParameterError("INSSolver needs a level that covers the domain")
        self.level = level
        #: the hierarchy of the one level
        self.hierarchy = hierarchy if hierarchy is not None else Hierarchy(level.domain, [level])
        (self.rho, self.mu, self.advection, self.cfl,
         self.viscous_number) = fluid_parameters(rho, mu, advection, cfl, viscous_number)
        workers = require_int("workers", workers, 1, None)
        self.mg_tol = require_range("mg_tol", mg_tol, 0.0, 1.0, lo_open=True, hi_open=True)
        self.parallel = bool(parallel)
        self.dim = level.dim
        self.h = level.dx
        self.velocity = FaceField(level, G, VelocityBC(level.domain))
        self._p = level.zeros_cell()      # p^{n-1/2}, owned layout
        self._slices = [[self.velocity[d].global_slices(k) for d in range(self.dim)]
                        for k in range(len(level.patches))]
        self._work = np.empty(max(int(np.prod([m + 1 for m in p.box.faces(d).shape]))
                                  for p in level.patches for d in range(self.dim)))
        self._rhs = [np.empty(level.face_shape(d)) for d in range(self.dim)]
        self._n_now = [np.empty(level.face_shape(d)) for d in range(self.dim)]
        self._n_prev = None
        self._dt_prev = 0.0
        self._curl = measures.Curl()
        self._scratch = None              # FaceField for measures of a given velocity
        self.steps = 0
        #: bumped whenever the solver changes its velocity (callers that change it in place,
        #: e.g. by spreading, call :meth:`touch`): lets a caller reuse :meth:`speeds`
        self.version = 0
        # the level solver: exact Fourier solve (periodic) or multigrid projection (bounded)
        self.stokes = (PeriodicStokes(level, workers) if level.all_periodic
                       else BoundedStokes(level, tol=self.mg_tol))
        self._workers = workers

    @property
    def workers(self) -> int:
        """Threads of the FFTs (run control: may change between steps)."""
        return self._workers

    @workers.setter
    def workers(self, value: int) -> None:
        self._workers = require_int("workers", value, 1, None)
        if isinstance(self.stokes, PeriodicStokes):
            self.stokes.workers = self._workers

    # ------------------------------------------------------------------ velocity, pressure
    def set_velocity(self, u) -> None:
        """Set the velocity from owned-layout arrays (one per component) or a FaceField."""
        self.version += 1
        if isinstance(u, FaceField):
            self.velocity.assign(u)
            self.velocity.fill_ghosts()
            return
        self._check_velocity(u)
        self.velocity.scatter(u)

    def touch(self) -> None:
        """Record that the velocity was changed in place (its ghosts refilled by the caller)."""
        self.version += 1

    def velocity_arrays(self) -> list[np.ndarray]:
        """The velocity in the owned layout (new arrays)."""
        return self.velocity.gather()

    @property
    def pressure(self) -> np.ndarray:
        """Pressure ``p^{n+1/2}`` [Pa] of the last step (owned cell layout; transformed back
        from Fourier space on first use after a periodic step run with ``pressure=False``)."""
        p = self.stokes.pending_pressure()
        if p is not None:
            self._p = p
        return self._p

    def set_pressure(self, p) -> None:
        """Set the pressure (owned cell layout) [Pa]."""
        p = np.array(p, dtype=float)
        if p.shape != self.level.cell_shape():
            raise ParameterError(f"p must have shape {self.level.cell_shape()}, got {p.shape}")
        self.stokes.discard_pressure()
        self._p = p

    def clear_pressure(self) -> None:
        """Set the pressure to zero."""
        self.set_pressure(self.level.zeros_cell())

    # ------------------------------------------------------------------ state
    def state_dict(self) -> dict:
        """Every piece of solver state the next :meth:`advance` uses (copies), per level and
        patch (the owned entries of each patch):

        ``"has_prev"`` (int 0/1), ``"dt_prev"`` (float, s), ``"steps"`` (int) and
        ``"levels"``: one mapping per level with ``"ratio"`` and ``"patches"``, each patch a
        mapping of ``"lo"``, ``"hi"`` (its box), ``"u<d>"`` (velocity, m/s), ``"p"`` (Pa) and,
        when ``has_prev``, ``"n_prev_<d>"`` (the advection term ``N^n``, m/s^2).
        """
        arrays = {f"u{d}": a for d, a in enumerate(self.velocity.gather())}
        arrays["p"] = self.pressure
        if self._n_prev is not None:
            arrays.update({f"n_prev_{d}": a for d, a in enumerate(self._n_prev)})
        return {"has_prev": int(self._n_prev is not None), "dt_prev": float(self._dt_prev),
                "steps": int(self.steps),
                "levels": [{"ratio": self.level.ratio,
                            "patches": split_patches(self.level, arrays)}]}

    def load_state_dict(self, state: dict) -> INSSolver:
        """Restore :meth:`state_dict` output in place (any patch layout of the same level);
        returns ``self``."""
        levels = state["levels"]
        if len(levels) != 1 or int(np.asarray(levels[0]["ratio"])) != self.level.ratio:
            raise ParameterError("state: the stored levels do not match this solver's level")
        has_prev = bool(int(np.asarray(state["has_prev"])))
        names = [f"u{d}" for d in range(self.dim)] + ["p"]
        if has_prev:
            names += [f"n_prev_{d}" for d in range(self.dim)]
        arrays = join_patches(self.level, levels[0]["patches"], names)
        self.set_state([arrays[f"u{d}"] for d in range(self.dim)], arrays["p"],
                       [arrays[f"n_prev_{d}"] for d in range(self.dim)] if has_prev else None,
                       float(np.asarray(state["dt_prev"])), int(np.asarray(state["steps"])))
        return self

    def set_state(self, u, p, n_prev=None, dt_prev: float = 0.0, steps: int = 0) -> None:
        """Set the whole state from owned-layout arrays: the velocity ``u`` [m/s], the
        pressure ``p`` [Pa], the advection history ``n_prev`` (``N^n`` per component [m/s^2],
        or None before the first step), the last step ``dt_prev`` [s] and the step count."""
        self.set_velocity(u)
        self.set_pressure(p)
        if n_prev is not None:
            self._check_velocity(n_prev, "n_prev")
            n_prev = [np.array(a, dtype=float) for a in n_prev]
        self._n_prev = n_prev
        self._dt_prev = float(dt_prev)
        self.steps = int(steps)

    from_state_dict = load_state_dict

    # ------------------------------------------------------------------ helpers
    def _check_velocity(self, u, name="u"):
        if len(u) != self.dim:
            raise ParameterError(f"{name} must have {self.dim} components, got {len(u)}")
        for d in range(self.dim):
            if np.shape(u[d]) != self.level.face_shape(d):
                raise ParameterError(f"{name}[{d}] must have shape {self.level.face_shape(d)}, "
                                     f"got {np.shape(u[d])}")

    def _field(self, u) -> FaceField:
        """``u`` as a ghost-filled FaceField: the solver's own if None."""
        if u is None:
            return self.velocity
        if isinstance(u, FaceField):
            return u
        self._check_velocity(u)
        if self._scratch is None:
            self._scratch = FaceField(self.level, G, VelocityBC(self.level.domain))
        self._scratch.scatter(u)
        return self._scratch

    # ------------------------------------------------------------------ time step
    def speeds(self) -> list[float]:
        """``max |u_d|`` of the velocity per component [m/s] (``inf`` on a NaN)."""
        return self.velocity.max_abs()

    def stable_dt(self, speeds=None) -> float:
        """Largest time step [s] allowed by the CFL number and the viscous limit.

        ``dt = min(cfl * h / sum_d max|u_d|, viscous_number * rho h^2 / (2 dim mu))`` (the
        second only when ``viscous_number`` is set); ``speeds``, if given, are the
        ``max|u_d|`` already known (not recomputed).
        """
        if speeds is None:
            speeds = self.speeds()
        elif len(speeds) != self.dim:
            raise ParameterError(f"speeds must have {self.dim} entries (one per component), "
                                 f"got {len(speeds)}")
        dt = convective_dt(None, self.h, self.cfl, self.level.domain.inflow_peak,
                           speeds=speeds)
        if self.viscous_number is not None:
            dt = min(dt, viscous_dt(self.rho, self.mu, self.h, self.dim, self.viscous_number))
        if not np.isfinite(dt):
            raise ParameterError("stable_dt: fluid at rest with no viscous limit, no time-step "
                                 "limit")
        return float(dt)

    # ------------------------------------------------------------------ step
    def advance(self, dt: float, force=None, pressure: bool = True) -> None:
        """Advance the velocity by one step ``dt`` [s], in place.

        Parameters
        ----------
        dt : float
            Time step [s], > 0.
        force : FaceField, sequence of ndarray or None
            Body-force density [N/m^3]: a FaceField on the solver's level (its owned
            entries are read), or owned-layout arrays, one per component.
        pressure : bool
            False: on a periodic domain leave the pressure in Fourier space until
            :attr:`pressure` is read (one of the step's ``2 dim + 1`` transforms saved when
            it is not); the value is bit-identical.  Non-periodic domains always compute it.
        """
        dt = require_positive("dt", dt)
        if force is not None and not isinstance(force, FaceField):
            self._check_velocity(force, "force")
            force = force_field(self.level, force)
        dim, rho, mu, h = self.dim, self.rho, self.mu, self.h
        w_now, w_old = ab2_weights(dt, self._dt_prev, self._n_prev is not None)
        c_now, c_old = -rho * w_now, -rho * w_old
        g0, g = ghost_offsets(dim, G)
        rhs = self._rhs
        for k in range(len(self.level.patches)):
            sl = self._slices[k]
            up = self.velocity.patch(k)
            n_now = [self._n_now[d][sl[d]] for d in range(dim)]
            advection_term(up, self.advection, h, out=n_now, parallel=self.parallel,
                           work=self._work)
            for d in range(dim):
                nold = _DUMMY if self._n_prev is None else as3d(self._n_prev[d][sl[d]])
                fd = _DUMMY if force is None else as3d(force[d].owned(k))
                momentum_rhs_kernel(as3d(up[d]), as3d(rhs[d][sl[d]]), h, g0, g, rho / dt,
                                    0.5 * mu, as3d(n_now[d]), c_now, nold, c_old, fd,
                                    force is not None)
        needs = self.stokes.needs_previous_state
        u_old = self.velocity.gather() if needs else None
        p_old = self.pressure if needs else None
        u_new, p_new = self.stokes.solve_step(rhs, p_old, u_old, dt, rho, mu, pressure)
        if not (self.stokes.checks_finite and self.stokes.finite):
            self._check_finite(u_new, p_new, dt)
        self.velocity.scatter(u_new)
        self.version += 1
        if p_new is not None:
            self._p = p_new
        # rotate history buffers
        if self._n_prev is None:
            self._n_prev = [np.empty_like(a) for a in self._n_now]
        self._n_prev, self._n_now = self._n_now, self._n_prev
        self._dt_prev = dt
        self.steps += 1

    def _check_finite(self, u_new, p_new, dt):
        """Raise ``FloatingPointError`` naming the step, time step and first bad location."""
        total = sum(float(np.sum(a)) for a in u_new) + (0.0 if p_new is None else float(np.sum(p_new)))
        if np.isfinite(total):
            return
        for name, arr, d in [(f"u[{d}]", u_new[d], d) for d in range(self.dim)] + (
                [] if p_new is None else [("p", p_new, None)]):
            bad = np.argwhere(~np.isfinite(arr))
            if bad.size:
                idx = tuple(int(i) for i in bad[0])
                origin = self.level.cell_origin() if d is None else self.level.face_origin(d)
                x = tuple(round(o + i * self.h, 12) for o, i in zip(origin, idx, strict=True))
                raise FloatingPointError(
                    f"Navier–Stokes step {self.steps + 1} (dt = {dt:.3e} s) produced a "
                    f"non-finite {name} at index {idx}, x = {x} m; the run is unstable "
                    f"(check dt against stable_dt, the CFL number and the forcing)")
        raise FloatingPointError(  # pragma: no cover - overflow of the sum only
            f"Navier–Stokes step {self.steps + 1}: velocity sum overflowed")

    # ------------------------------------------------------------------ projection
    def project(self):
        """Project the velocity onto discretely divergence-free fields, in place.

        Solves ``L phi = D u`` (zero mean on periodic domains; homogeneous Neumann at walls
        and inflow, ``phi = 0`` at the outflow) and sets ``u - G phi``; returns ``phi``
        [m^2/s] (multiply by ``rho/dt`` for a pressure).  Boundary velocities are kept on
        walls/inflow.
        """
        out, phi = self.stokes.project(self.velocity.gather())[:2]
        self.velocity.scatter(out)
        self.version += 1
        return phi

    def check_step(self, dt: float, cfl_hard: float, step: int, t: float) -> list[float]:
        """Stop an unstable run: raise :class:`SimulationBlowUp` if the velocity holds a NaN
        or ``max|u_d| dt / h`` exceeds ``cfl_hard`` for some component (naming step ``step``,
        time ``t`` [s] and the place); otherwise return the ``max|u_d|`` found."""
        h = self.h
        worst, dw = 0.0, 0
        speeds = []
        for d in range(self.dim):
            v = self.velocity[d].max_abs()
            speeds.append(v)
            if v * dt / h > worst:
                worst, dw = v * dt / h, d
            if not np.isfinite(v):
                break
        if not worst <= cfl_hard:
            a = self.velocity[dw].gather()
            idx = where_max_abs(a)
            o = self.level.face_origin(dw)
            x = tuple(round(o[k] + h * idx[k], 6) for k in range(self.dim))
            what = "NaN velocity" if np.isinf(worst) else f"CFL {worst:.3g} > {cfl_hard}"
            raise SimulationBlowUp(f"blow-up at step {step}, t = {t:.6g} s: {what} in u[{dw}] "
                                   f"at x = {x} m")
        return speeds

    # ------------------------------------------------------------------ measures
    def divergence(self, u=None) -> np.ndarray:
        """MAC divergence [1/s] at cell centres of the velocity (or of ``u``: owned-layout
        arrays or a FaceField), owned cell layout."""
        return measures.divergence(self._field(u))

    def max_divergence(self) -> float:
        """``max |D u|`` of the velocity [1/s]."""
        return float(np.abs(self.divergence()).max())

    def vorticity(self, u=None):
        """Vorticity [1/s] at cell centres of the velocity (or of ``u``).

        ``omega_z`` in 2-D and ``(omega_x, omega_y, omega_z)`` in 3-D (owned cell layout):
        the MAC curl on cell corners (2-D) or edges (3-D), with wall ghost values from
        :mod:`ib_solver.fields.boundary`, averaged to the cell centres.
        """
        return self._curl.vorticity(self._field(u))

    def kinetic_energy(self, u=None) -> float:
        """Kinetic energy ``(rho/2) sum_d sum u_d^2 dV`` [J] (boundary faces weighted 1/2)."""
        return measures.kinetic_energy(self._field(u), self.rho)

    def enstrophy(self, u=None) -> float:
        """Enstrophy ``(1/2) sum |omega|^2 dV`` [m^dim / s^2] of :meth:`vorticity`."""
        return measures.enstrophy(self.vorticity(u), self.level)


def force_field(level, force) -> FaceField:
    """Owned-layout force arrays (one per component) as a FaceField without ghosts."""
    f = FaceField(level, 0)
    f.scatter(force, fill=False)
    return f
