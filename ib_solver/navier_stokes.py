"""Incompressible Navier–Stokes on the MAC grid at constant density.

Equations (SI units): ``rho (du/dt + div(u u)) = -grad p + mu lap u + f``, ``div u = 0``.

Time stepping (our choice; the paper, Bhalla et al. 2013, uses IBAMR and does not state the
fluid scheme): second-order Adams–Bashforth (AB2, variable step) for the advection term and
Crank–Nicolson for viscosity, pressure at the half step,

    rho (u^{n+1} - u^n)/dt + rho N^{n+1/2} = -G p^{n+1/2} + (mu/2) L (u^{n+1} + u^n) + f,
    D u^{n+1} = 0,
    N^{n+1/2} = (1 + r/2) N^n - (r/2) N^{n-1},   r = dt / dt_prev,

with ``N = div(u u)`` from :mod:`ib_solver.advection`.  The very first step (no history)
uses ``N^{n+1/2} = N^n`` (one first-order step, global accuracy stays second order).  The
body force ``f`` is taken as given by the caller (it should be centred at ``t^{n+1/2}``).

* **Fully periodic grids** solve this coupled Stokes system *exactly* in Fourier space: the
  Helmholtz operator ``H = rho/dt - (mu/2) L`` commutes with ``D`` and ``G``, so
  ``L p = D r`` and ``u^{n+1} = H^{-1}(r - G p)`` with ``r`` the explicit right-hand side.
  This equals the pressure-increment projection (Brown, Cortez & Minion 2001) with its
  pressure update, at the cost of ``dim`` forward and ``dim + 1`` inverse real FFTs.
* **Non-periodic grids** use the pressure-increment projection method of Brown, Cortez &
  Minion (2001): a Helmholtz solve for ``u*`` with ``-G p^{n-1/2}`` on the right-hand side
  and the velocity boundary values, a Poisson solve ``L phi = (rho/dt) D u*`` (homogeneous
  Neumann at walls and inflow, ``phi = 0`` at the outflow), ``u^{n+1} = u* - (dt/rho) G phi``
  and ``p^{n+1/2} = p^{n-1/2} + phi - (mu dt / (2 rho)) L phi``; both solves by the geometric
  multigrid of :mod:`ib_solver.multigrid` (see :mod:`ib_solver.projection`).

Conventions: velocity ``u[d]`` on faces (shape ``grid.face_shape(d)``), pressure ``p`` at
cell centres (shape ``grid.n``), both float64; ``p`` returned by :meth:`INSSolver.advance` is
``p^{n+1/2}`` [Pa].  Its additive constant: zero mean on periodic grids; with walls only it
is the previous pressure plus a zero-mean increment; with an outflow the increments vanish on
the outflow face, so the level is fixed by the start-up steps (a constant offset of order
``h dp/dx`` of the first step remains -- harmless for an incompressible flow, where only
``G p`` enters).  Vorticity is returned at cell centres (average of the edge/corner values
``dv/dx - du/dy`` computed with the MAC differences).

Advection scheme (our choice, see :mod:`ib_solver.advection`): default ``"koren"``, the
kappa = 1/3 upwind-biased reconstruction with the Koren TVD limiter -- bounded, free of
grid-scale oscillation in the Re = 5600 thin-shear-layer test of
``tests/ib_solver/test_fluid_navier_stokes.py``; second order in L1 and first order in the
maximum norm near smooth extrema (where the limiter clips).  ``"upwind3"`` (unlimited,
second order in the maximum norm) is the choice for smooth flows.
"""

from __future__ import annotations

import numpy as np
import scipy.fft

from ib_solver.advection import SCHEMES, advection_term
from ib_solver.boundary import pad_velocity
from ib_solver.grid import Grid
from ib_solver.operators import (
    as3d,
    axis3,
    cell_average_kernel,
    divergence,
    edge_curl_kernel,
    ghost_offsets,
    momentum_rhs_kernel,
)
from ib_solver.poisson_fft import FourierSymbols
from ib_solver.projection import BoundedStokes
from ib_solver.timestep import ab2_weights, convective_dt, viscous_dt
from kinematics.validation import (
    ParameterError,
    require_choice,
    require_int,
    require_nonnegative,
    require_positive,
    require_range,
)

_DUMMY = np.zeros((1, 1, 1))


class INSSolver:
    """Incompressible Navier–Stokes solver on a :class:`~ib_solver.grid.Grid`.

    Parameters
    ----------
    grid : Grid
    rho : float
        Density [kg/m^3], > 0.
    mu : float
        Dynamic viscosity [Pa s], >= 0.
    advection : str
        ``"koren"`` (default, limited third-order upwind-biased), ``"upwind3"`` or
        ``"centered"``; see :mod:`ib_solver.advection`.
    cfl : float
        Convective CFL number used by :meth:`stable_dt`, in (0, 1]; default 0.3.
    viscous_number : float
        Viscous limit of :meth:`stable_dt`: ``dt <= viscous_number * rho h^2 / (2 dim mu)``
        (the explicit-diffusion limit; at ``viscous_number = 1`` Crank–Nicolson damps the
        grid-scale mode completely, beyond it that mode oscillates in sign).  In (0, inf).
    workers : int
        Threads for scipy.fft.
    mg_tol : float
        Relative residual tolerance of the multigrid solves (non-periodic grids).
    parallel : bool
        Use the Numba-threaded advection kernels (default False: on the 2-core development
        machine they were slower, see ``benchmarks/bench_fluid.py``; set
        ``NUMBA_THREADING_LAYER=workqueue``).
    """

    def __init__(self, grid: Grid, rho: float, mu: float, advection: str = "koren",
                 cfl: float = 0.3, viscous_number: float = 1.0, workers: int = 2,
                 mg_tol: float = 1e-10, parallel: bool = False):
        if not isinstance(grid, Grid):
            raise ParameterError(f"grid must be an ib_solver.grid.Grid, got {type(grid).__name__}")
        self.grid = grid
        self.rho = require_positive("rho", rho)
        self.mu = require_nonnegative("mu", mu)
        self.advection = require_choice("advection", advection, tuple(SCHEMES))
        self.cfl = require_range("cfl", cfl, 0.0, 1.0, lo_open=True)
        self.viscous_number = require_positive("viscous_number", viscous_number)
        self.workers = require_int("workers", workers, 1, None)
        self.mg_tol = require_range("mg_tol", mg_tol, 0.0, 1.0, lo_open=True, hi_open=True)
        self.parallel = bool(parallel)
        self.dim = grid.dim
        self.h = grid.dx
        self._up = None  # padded velocity buffers
        self._rhs = None  # explicit right-hand-side buffers
        self._spectral_finite = False
        self._ph_last = None  # Fourier pressure not yet transformed back (pressure=False)
        self._work = np.empty(max(int(np.prod([m + 1 for m in grid.face_shape(d)]))
                                  for d in range(self.dim)))  # advection flux scratch
        self._n_now = [np.empty(grid.face_shape(d)) for d in range(self.dim)]
        self._curl_work = None  # edge-curl scratch of vorticity() (and so enstrophy())
        self._n_prev = None
        self._dt_prev = 0.0
        self.steps = 0
        if grid.all_periodic:
            self._sym = FourierSymbols(grid)
        else:
            self._mg = BoundedStokes(grid, tol=self.mg_tol)

    # ------------------------------------------------------------------ state
    def state_dict(self) -> dict:
        """Every piece of solver state the next :meth:`advance` uses (copies).

        A flat dict of float64 arrays and scalars (HDF5-friendly), always with the same keys:

        ``"has_prev"`` (int 0/1)
            whether an advection history exists (0 before the first step);
        ``"n_prev_<d>"`` (array, shape ``grid.face_shape(d)``)
            the advection term ``N^n`` of the last step [m/s^2] (zeros if ``has_prev == 0``);
        ``"dt_prev"`` (float)
            the last time step [s];
        ``"steps"`` (int)
            steps taken.
        """
        out = {"has_prev": int(self._n_prev is not None), "dt_prev": float(self._dt_prev),
               "steps": int(self.steps)}
        for d in range(self.dim):
            out[f"n_prev_{d}"] = (np.zeros(self.grid.face_shape(d)) if self._n_prev is None
                                  else self._n_prev[d].copy())
        return out

    def from_state_dict(self, state: dict) -> INSSolver:
        """Restore the state written by :meth:`state_dict` in place; returns ``self``."""
        if int(np.asarray(state["has_prev"])):
            self._n_prev = []
            for d in range(self.dim):
                a = np.array(state[f"n_prev_{d}"], dtype=float, order="C", copy=True)
                if a.shape != self.grid.face_shape(d):
                    raise ParameterError(
                        f"state n_prev_{d} must have shape {self.grid.face_shape(d)}, "
                        f"got {a.shape}")
                self._n_prev.append(a)
        else:
            self._n_prev = None
        self._dt_prev = float(np.asarray(state["dt_prev"]))
        self.steps = int(np.asarray(state["steps"]))
        return self

    load_state_dict = from_state_dict

    # ------------------------------------------------------------------ helpers
    def _check_velocity(self, u, name="u"):
        if len(u) != self.dim:
            raise ParameterError(f"{name} must have {self.dim} components, got {len(u)}")
        for d in range(self.dim):
            if u[d].shape != self.grid.face_shape(d):
                raise ParameterError(
                    f"{name}[{d}] must have shape {self.grid.face_shape(d)}, got {u[d].shape}")

    def _pad(self, u):
        self._up = pad_velocity(self.grid, u, self._up)
        return self._up

    # ------------------------------------------------------------------ time step
    def stable_dt(self, u, speeds=None) -> float:
        """Largest time step [s] allowed by the CFL number and the viscous limit.

        ``dt = min(cfl * h / sum_d max|u_d|, viscous_number * rho h^2 / (2 dim mu))``;
        ``speeds``, if given, are the ``max|u_d|`` already known (not recomputed).
        """
        self._check_velocity(u)
        dt = min(convective_dt(u, self.h, self.cfl, self.grid.inflow_peak, speeds=speeds),
                 viscous_dt(self.rho, self.mu, self.h, self.dim, self.viscous_number))
        if not np.isfinite(dt):
            raise ParameterError("stable_dt: fluid at rest and inviscid, no time-step limit")
        return float(dt)

    def advance(self, u, p, dt: float, force=None, pressure: bool = True):
        """Advance the velocity by one step ``dt`` [s].

        Parameters
        ----------
        u : sequence of ndarray
            Velocity at ``t^n`` [m/s], component ``d`` of shape ``grid.face_shape(d)``.
        p : ndarray, shape ``grid.n``
            Pressure ``p^{n-1/2}`` [Pa] (used by the non-periodic projection; the periodic
            coupled solve does not need it).
        dt : float
            Time step [s], > 0.
        force : sequence of ndarray or None
            Body-force density on the faces [N/m^3], same layout as ``u``.
        pressure : bool
            False: on a periodic grid skip the inverse transform of the pressure
            (one of the step's ``2 dim + 1``) and return ``None``; :meth:`last_pressure`
            gives it afterwards, bit-identical.  Non-periodic grids always compute it.

        Returns
        -------
        u_new : list of ndarray
            Velocity at ``t^{n+1}``, discretely divergence-free.
        p_new : ndarray or None
            Pressure ``p^{n+1/2}`` [Pa].
        """
        dt = require_positive("dt", dt)
        self._check_velocity(u)
        if force is not None:
            self._check_velocity(force, "force")
        if p is not None and np.shape(p) != self.grid.n:
            raise ParameterError(f"p must have shape {self.grid.n}, got {np.shape(p)}")
        dim, rho, mu, h = self.dim, self.rho, self.mu, self.h
        up = self._pad(u)
        advection_term(up, self.advection, h, out=self._n_now, parallel=self.parallel,
                       work=self._work)
        w_now, w_old = ab2_weights(dt, self._dt_prev, self._n_prev is not None)
        c_now, c_old = -rho * w_now, -rho * w_old
        g0, g = ghost_offsets(dim)
        if self._rhs is None:
            self._rhs = [np.empty(self.grid.face_shape(d)) for d in range(dim)]
        rhs = self._rhs
        for d in range(dim):
            out = rhs[d]
            nold = _DUMMY if self._n_prev is None else as3d(self._n_prev[d])
            fd = _DUMMY if force is None else as3d(np.ascontiguousarray(force[d], dtype=float))
            momentum_rhs_kernel(as3d(up[d]), as3d(out), h, g0, g, rho / dt, 0.5 * mu,
                                as3d(self._n_now[d]), c_now, nold, c_old, fd,
                                force is not None)
        if self.grid.all_periodic:
            u_new, p_new = self._solve_periodic(rhs, dt, pressure)
        else:
            u_new, p_new = self._mg.solve_step(rhs, p, u, dt, rho, mu)
        if not (self.grid.all_periodic and self._spectral_finite):
            self._check_finite(u_new, p_new, dt)
        # rotate history buffers
        if self._n_prev is None:
            self._n_prev = [np.empty_like(a) for a in self._n_now]
        self._n_prev, self._n_now = self._n_now, self._n_prev
        self._dt_prev = dt
        self.steps += 1
        return u_new, p_new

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
                origin = self.grid.cell_origin() if d is None else self.grid.face_origin(d)
                x = tuple(round(o + i * self.h, 12) for o, i in zip(origin, idx, strict=True))
                raise FloatingPointError(
                    f"Navier–Stokes step {self.steps + 1} (dt = {dt:.3e} s) produced a "
                    f"non-finite {name} at index {idx}, x = {x} m; the run is unstable "
                    f"(check dt against stable_dt, the CFL number and the forcing)")
        raise FloatingPointError(  # pragma: no cover - overflow of the sum only
            f"Navier–Stokes step {self.steps + 1}: velocity sum overflowed")

    def last_pressure(self):
        """Pressure ``p^{n+1/2}`` [Pa] of the last periodic step run with ``pressure=False``."""
        if self._ph_last is None:
            raise RuntimeError("last_pressure: no periodic step with pressure=False was run")
        ph, self._ph_last = self._ph_last, None
        return scipy.fft.irfftn(ph, s=self._sym.shape, workers=self.workers)

    def _solve_periodic(self, rhs, dt, pressure=True):
        sym = self._sym
        w = self.workers
        rh = [scipy.fft.rfftn(r, workers=w) for r in rhs]
        ph = sym.solve_stokes(rh, self.rho / dt, 0.5 * self.mu)
        # the zero modes are sums over all points: finite iff every value is (NaN/inf spread)
        self._spectral_finite = bool(np.isfinite(ph.flat[0])
                                     and all(np.isfinite(r.flat[0]) for r in rh))
        # no overwrite_x: on this machine it made irfftn slower (1.06-1.39x in 7 of the 8
        # cases of benchmarks/bench_irfftn.py)
        u_new = [scipy.fft.irfftn(r, s=sym.shape, workers=w) for r in rh]
        if not pressure:
            self._ph_last = ph
            return u_new, None
        self._ph_last = None
        p_new = scipy.fft.irfftn(ph, s=sym.shape, workers=w)
        return u_new, p_new

    # ------------------------------------------------------------------ projection
    def project(self, u):
        """Project ``u`` onto discretely divergence-free fields.

        Solves ``L phi = D u`` (zero mean on periodic grids; homogeneous Neumann at walls
        and inflow, ``phi = 0`` at the outflow) and returns ``(u - G phi, phi)``; ``phi`` has
        units [m^2/s] (multiply by ``rho/dt`` for a pressure).  Boundary velocities of ``u``
        are kept on walls/inflow.
        """
        self._check_velocity(u)
        if self.grid.all_periodic:
            sym = self._sym
            w = self.workers
            uh = [scipy.fft.rfftn(a, workers=w) for a in u]
            ph = sym.solve_stokes(uh, 1.0, 0.0)
            out = [scipy.fft.irfftn(r, s=sym.shape, workers=w) for r in uh]
            return out, scipy.fft.irfftn(ph, s=sym.shape, workers=w)
        out, phi, _ = self._mg.project(u)
        return out, phi

    # ------------------------------------------------------------------ diagnostics
    def divergence(self, u) -> np.ndarray:
        """MAC divergence [1/s] at cell centres, shape ``grid.n``."""
        self._check_velocity(u)
        return divergence(u, self.h)

    def _curl_cell(self, up, a, b):
        """Cell-centred ``d u_b/d x_a - d u_a/d x_b`` from the padded 3-D views ``up``."""
        dim = self.dim
        g0, g = ghost_offsets(dim)
        n3 = (1,) * (3 - dim) + tuple(self.grid.n)
        A, B = axis3(a, dim), axis3(b, dim)
        shape = list(n3)
        shape[A] += 1
        shape[B] += 1
        size = int(np.prod(shape))
        if self._curl_work is None or self._curl_work.size < size:
            self._curl_work = np.empty(int(np.prod([m + 1 for m in n3])))
        E = self._curl_work[:size].reshape(shape)
        edge_curl_kernel(up[a], up[b], A, B, g0, g, self.h, E)
        out = np.empty(n3)
        cell_average_kernel(E, A, B, out)
        return out.reshape(self.grid.n)

    def vorticity(self, u):
        """Vorticity [1/s] at cell centres.

        Returns ``omega_z`` (shape ``grid.n``) in 2-D and ``(omega_x, omega_y, omega_z)`` in
        3-D: the MAC curl on cell corners (2-D) or edges (3-D), with wall ghost values from
        :mod:`ib_solver.boundary`, averaged to the cell centres.
        """
        self._check_velocity(u)
        up = [as3d(c) for c in self._pad(u)]  # the advection's buffer: re-padded every step
        if self.dim == 2:
            return self._curl_cell(up, 0, 1)
        return (self._curl_cell(up, 1, 2), self._curl_cell(up, 2, 0), self._curl_cell(up, 0, 1))

    def kinetic_energy(self, u) -> float:
        """Kinetic energy ``(rho/2) sum_d sum u_d^2 dV`` [J] (boundary faces weighted 1/2)."""
        self._check_velocity(u)
        e = 0.0
        for d in range(self.dim):
            c = np.ascontiguousarray(u[d], dtype=float)
            s = float(np.vdot(c, c))  # no grid-sized temporary
            if self.grid.bc[d] != "periodic":
                idx0 = [slice(None)] * self.dim
                idx1 = [slice(None)] * self.dim
                idx0[d], idx1[d] = 0, -1
                s -= 0.5 * (float(np.sum(u[d][tuple(idx0)] ** 2))
                            + float(np.sum(u[d][tuple(idx1)] ** 2)))
            e += s
        return 0.5 * self.rho * e * self.grid.cell_volume

    def enstrophy(self, u) -> float:
        """Enstrophy ``(1/2) sum |omega|^2 dV`` [m^dim / s^2] of :meth:`vorticity`."""
        w = self.vorticity(u)
        s = sum(float(np.vdot(c, c)) for c in ([w] if self.dim == 2 else w))
        return 0.5 * s * self.grid.cell_volume
