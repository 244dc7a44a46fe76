"""Pressure-increment projection on a bounded (not fully periodic) MAC box, solved by multigrid.

One step (Brown, Cortez & Minion 2001, J. Comput. Phys. 168, "method II" pressure update):

1. Helmholtz, per component ``d``:
   ``(rho/dt - (mu/2) L) u*_d = r_d - G_d p^{n-1/2}`` with ``r_d`` the explicit right-hand side
   of :mod:`ib_solver.fluid.navier_stokes` and the velocity boundary values at ``t^{n+1}``;
2. Poisson: ``L phi = (rho/dt) D u*`` with homogeneous Neumann conditions at walls, slip walls
   and the inflow, ``phi = 0`` on the outflow face, periodic where periodic;
3. ``u^{n+1} = u* - (dt/rho) G phi`` (boundary faces included, so the outflow flux is
   corrected and ``D u^{n+1} = 0`` to the multigrid tolerance);
4. ``p^{n+1/2} = p^{n-1/2} + phi - (mu dt / (2 rho)) L phi = p^{n-1/2} + phi - (mu/2) D u*``.

Velocity unknowns per component and axis (see :mod:`ib_solver.fluid.multigrid`): along its own
non-periodic axis a component is node-centred with the boundary faces prescribed (walls and
slip walls: 0; inflow: ``Domain.inflow``; outflow: the convective condition
``du/dt + U du/dx = 0`` with ``U = Grid.inflow``, first-order upwind in space, explicit —
our choice); tangentially it is cell-centred with Dirichlet (wall, inflow: tangential velocity
0) or Neumann (slip wall, outflow: zero gradient) conditions.  Inhomogeneous boundary values
enter through defect correction: the residual of the guess ``u^n`` (boundary values at
``t^{n+1}``) is computed with the ghost rules of :mod:`ib_solver.fields.boundary`, and
multigrid solves for the correction with homogeneous conditions.

This is a *level solver*: it works on the owned layout of a level that covers the domain
(:mod:`ib_solver.mesh.hierarchy`), whatever the level's patches; its operators run on one
padded patch covering the domain, ghost-filled by :mod:`ib_solver.fields` (the pressure with
the zero-Neumann / zero-Dirichlet rules of the potential).
"""

from __future__ import annotations

import numpy as np

from ib_solver.fields import CellField, FaceField, G, ScalarBC, VelocityBC
from ib_solver.fluid.multigrid import Multigrid
from ib_solver.fluid.operators import (
    as3d,
    axis3,
    divergence_kernel,
    ghost_offsets,
    gradient_kernel,
    laplacian_kernel,
)
from ib_solver.mesh import Domain, Level


def _velocity_bcs(grid: Domain, d: int):
    cen, lo, hi = [], [], []
    for a, kind in enumerate(grid.bc):
        if kind == "periodic":
            cen.append("cell")
            lo.append("periodic")
            hi.append("periodic")
        elif a == d:
            cen.append("node")
            lo.append("dirichlet")
            hi.append("dirichlet")
        else:
            cen.append("cell")
            if kind == "wall":
                lo.append("dirichlet")
                hi.append("dirichlet")
            elif kind == "slip":
                lo.append("neumann")
                hi.append("neumann")
            else:  # inflow-outflow along x, tangential component
                lo.append("dirichlet")
                hi.append("neumann")
    return tuple(cen), tuple(lo), tuple(hi)


def pressure_bcs(grid: Domain):
    """The sides of the pressure increment per axis, ``(lo, hi)``: periodic, zero Neumann
    (walls, slip walls, the inflow) or zero Dirichlet (the outflow)."""
    lo, hi = [], []
    for kind in grid.bc:
        if kind == "periodic":
            lo.append("periodic")
            hi.append("periodic")
        elif kind == "inflow-outflow":
            lo.append("neumann")
            hi.append("dirichlet")
        else:
            lo.append("neumann")
            hi.append("neumann")
    return tuple(lo), tuple(hi)


class BoundedStokes:
    """Helmholtz + projection solves of one time step on a non-periodic domain.

    Parameters
    ----------
    level : Level
        The level solved on (it must cover the domain; at least one axis non-periodic).
    tol : float
        Relative residual tolerance of every multigrid solve.
    """

    #: the step's result is checked for NaN by the caller (no spectral shortcut)
    checks_finite = False
    finite = False
    #: the increment scheme needs ``u^n`` (boundary values, guess) and ``p^{n-1/2}``
    needs_previous_state = True

    def __init__(self, level: Level, tol: float = 1e-10):
        dom = level.domain
        self.domain = dom
        # one patch covering the domain at the level's spacing: the owned layout itself
        self.grid = Level(dom, ratio=level.ratio)
        grid = self.grid
        self.tol = tol
        self.dim = grid.dim
        self.h = grid.dx
        self._vel_mg = [None] * self.dim
        self._vel_coef = [None] * self.dim
        plo, phi_hi = pressure_bcs(dom)
        self._plo, self._phi_hi = plo, phi_hi
        self.p_mg = Multigrid(grid.n, self.h, ("cell",) * self.dim, plo, phi_hi, 0.0, 1.0,
                              tol=tol, max_cycles=100)
        self._u = FaceField(grid, G, VelocityBC(dom))
        self._p = CellField(grid, 1, ScalarBC(dom, plo, phi_hi))
        self._unk = []
        for d in range(self.dim):
            sl = []
            for a in range(self.dim):
                m = grid.face_shape(d)[a]
                sl.append(slice(1, m - 1) if (a == d and grid.bc[a] != "periodic")
                          else slice(0, m))
            self._unk.append(tuple(sl))
        self.last_info = {}

    # ------------------------------------------------------------------ pieces
    def _velocity_mg(self, d, alpha, beta):
        if self._vel_mg[d] is None:
            cen, lo, hi = _velocity_bcs(self.grid, d)
            shape = tuple(s.stop - s.start for s in self._unk[d])
            self._vel_mg[d] = Multigrid(shape, self.h, cen, lo, hi, alpha, beta, tol=self.tol,
                                        max_cycles=100)
        elif self._vel_coef[d] != (alpha, beta):
            self._vel_mg[d].set_coefficients(alpha, beta)
        self._vel_coef[d] = (alpha, beta)
        return self._vel_mg[d]

    def gradient(self, p, d, out=None, fill: bool = True):
        """MAC gradient component ``d`` of cell field ``p`` (owned layout) with the pressure
        boundary rules (zero Neumann at walls and the inflow, zero Dirichlet at the outflow)
        in its ghosts; ``fill=False`` reuses the ``p`` of the last call."""
        if out is None:
            out = np.empty(self.grid.face_shape(d))
        if fill:
            self._p.scatter(p)
        g0, g = ghost_offsets(self.dim, self._p.ghosts)
        gradient_kernel(as3d(self._p.arrays[0]), axis3(d, self.dim), as3d(out), self.h, g0, g)
        return out

    def divergence(self, u) -> np.ndarray:
        """MAC divergence [1/s] of the owned-layout face field ``u`` (velocity ghost rules)."""
        self._u.scatter(u)
        out = np.empty(self.grid.n)
        v = [as3d(a) for a in self._u.patch(0)]
        if self.dim == 2:
            v.insert(0, v[0])
        g0, g = ghost_offsets(self.dim, self._u.ghosts)
        divergence_kernel(v[0], v[1], v[2], as3d(out), self.h, g0, g, self.dim == 3)
        return out

    def boundary_values(self, u_old, dt):
        """Velocity at ``t^{n+1}`` on the prescribed boundary faces, written into a copy.

        Walls and slip walls: normal velocity 0; inflow face: ``Domain.inflow_values()``; outflow face:
        explicit first-order convective update ``u_b - dt U (u_b - u_{b-1}) / h``.
        """
        g = self.domain
        u = [np.array(a, copy=True) for a in u_old]
        for a, kind in enumerate(g.bc):
            if kind == "periodic":
                continue
            lo = [slice(None)] * self.dim
            hi = [slice(None)] * self.dim
            lo[a], hi[a] = 0, -1
            if kind in ("wall", "slip"):
                u[a][tuple(lo)] = 0.0
                u[a][tuple(hi)] = 0.0
            else:
                u[a][tuple(lo)] = g.inflow_values(self.grid.n)
                hm = [slice(None)] * self.dim
                hm[a] = -2
                c = max(g.inflow, 0.0) * dt / self.h
                u[a][tuple(hi)] = u_old[a][tuple(hi)] - c * (u_old[a][tuple(hi)]
                                                              - u_old[a][tuple(hm)])
        return u

    def helmholtz(self, b, u_guess, alpha, beta):
        """Solve ``(alpha - beta L) u = b`` on the unknown faces of every component.

        ``u_guess`` carries the boundary values (kept); returns the new face arrays.
        """
        dim = self.dim
        self._u.scatter(u_guess)
        up = self._u.patch(0)
        g0, g = ghost_offsets(dim, self._u.ghosts)
        out = []
        cycles = []
        for d in range(dim):
            lap = np.empty(self.grid.face_shape(d))
            laplacian_kernel(as3d(up[d]), as3d(lap), self.h, g0, g)
            ud = np.array(u_guess[d], copy=True)
            sl = self._unk[d]
            if beta == 0.0:
                ud[sl] = b[d][sl] / alpha
                out.append(ud)
                continue
            r = b[d][sl] - (alpha * ud[sl] - beta * lap[sl])
            mg = self._velocity_mg(d, alpha, beta)
            # tolerance relative to the right-hand side, not to the (small) defect
            rn = float(np.sqrt(np.sum(r * r)))
            bn = float(np.sqrt(np.sum(b[d][sl] ** 2)))
            tol = min(1.0, self.tol * bn / rn) if rn > 0.0 else 1.0
            e, info = mg.solve(r, tol=tol)
            ud[sl] += e
            cycles.append(info["cycles"])
            out.append(ud)
        self.last_info["helmholtz_cycles"] = cycles
        return out

    def project(self, u, scale=1.0):
        """``L phi = scale * D u``; returns ``(u - G phi / scale, phi, D u)``."""
        div = self.divergence(u)
        phi, info = self.p_mg.solve(-scale * div)
        self.last_info["poisson_cycles"] = info["cycles"]
        out = []
        for d in range(self.dim):
            gd = self.gradient(phi, d, fill=(d == 0))
            out.append(u[d] - gd / scale)
        return out, phi, div

    # ------------------------------------------------------------------ step
    def pending_pressure(self):
        """None: the pressure is always computed by :meth:`solve_step`."""
        return None

    def discard_pressure(self) -> None:
        """Nothing to forget (see :meth:`pending_pressure`)."""

    def solve_step(self, rhs, p, u_old, dt, rho, mu, pressure: bool = True):
        """One projection step; see the module docstring.  Returns ``(u_new, p_new)``
        (``pressure`` is ignored: the increment scheme always needs the pressure)."""
        b = []
        pp = np.zeros(self.grid.n) if p is None else p
        for d in range(self.dim):
            b.append(rhs[d] - self.gradient(pp, d, fill=(d == 0)))
        guess = self.boundary_values(u_old, dt)
        ustar = self.helmholtz(b, guess, rho / dt, 0.5 * mu)
        u_new, phi, div = self.project(ustar, rho / dt)
        p_new = pp + phi - 0.5 * mu * div
        return u_new, p_new
