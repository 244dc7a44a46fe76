"""Time loop of the constraint-based immersed body method (IBAMR ``IBHierarchyIntegrator``-like).

The Navier-Stokes solver and the Lagrangian coupling meet through one narrow
interface: the fluid object's ``advance(u, p, dt, force) -> (u, p)``,
``stable_dt(u, speeds=None)`` and ``project(u)``.  One step ``t^n -> t^{n+1}`` follows
IBAMR's ``ConstraintIBMethod`` (Bhalla, Bale, Griffith & Patankar 2013, JCP
250:446, Sec. 3.2; Shirgaonkar, MacIver & Patankar 2009, JCP 228:2366):

1. predicted midpoint placement of each body: free DOFs by a half Euler step
   ``X_c^{n+1/2} = X_c^n + dt/2 V^n``, ``theta^{n+1/2} = theta^n + dt/2 omega^n``
   (3D: ``R^{n+1/2} = exp(dt/2 [omega^n]_x) R^n``), locked DOFs at their
   prescribed values at ``t^{n+1/2}``; points ``X^{n+1/2} = X_c + R q(t^{n+1/2})``;
2. the fluid, with the body treated as fluid, ``u* = NS(u^n, p^n, dt, f_ext)``
   (``f_ext`` is the optional fringe forcing, below);
3. ``U* = J[X^{n+1/2}] u*``;
4. rigid velocities from the momentum of ``U*`` (free DOFs) or prescribed
   (locked DOFs); the deformation velocity ``R q_t`` with its net linear and
   angular momentum removed; target ``U_b`` and ``dU = U_b - U*``
   (:func:`ib_solver.constraint.solve_constraint`);
5. ``u^{n+1} = u* + S[X^{n+1/2}] dU``;
6. optionally ``u^{n+1} <- P u^{n+1}`` (discrete divergence-free projection);
7. positions by the midpoint rule on the rigid motion,
   ``X_c^{n+1} = X_c^n + dt (V^n + V^{n+1}) / 2`` and for the body frame's
   angle ``theta^{n+1} = theta^n + dt ((omega^n + omega^{n+1})/2 - omega_k^{n+1/2})``
   (in 3D ``R^{n+1} = exp(dt [...]_x) R^n``), where ``omega_k`` is the spin of
   the body-frame deformation that step 4 removed (:meth:`IBIntegrator.deformation_spin`;
   zero for rigid bodies), and ``X^{n+1} = X_c^{n+1} + R^{n+1} q(t^{n+1})``:
   the body keeps its prescribed shape exactly and its points move with the
   velocity given to the fluid.

The step is part of the discretisation, not only a truncation error (measured,
``VALIDATION.md``, "The time step at a fixed grid"): step 5 imposes ``U_b`` in
one explicit correction, and ``J S`` is not the identity, so part of ``dU``
stays unimposed (``(I - J S) dU``) and is corrected again in the next step,
together with what the next fluid solve's projection removes from ``S dU``.
The constraint is thus relaxed toward ``U_b`` by a fixed number of corrections
per step, i.e. at a rate that grows as ``1/dt``; at a fixed grid a smaller step
leaves less slip at the body (rms ``|J u^{n+1} - U_b|`` falls about as
``dt^0.6`` for the oscillating cylinder) and changes the forces without a
definite order.  IBAMR's ``ConstraintIBMethod`` has the same single correction.

Hydrodynamic force and torque on a body (our sign convention: force exerted
by the fluid on the body).  The constraint force density applied to the
fluid-body continuum is ``f_c = rho dU / dt`` per unit volume; the body's
momentum balance ``rho d/dt int u_b dV = F_h + F_c`` gives::

    F_h = rho vol (V^{n+1} - V^n) / dt - rho sum_l dU_l dV_l / dt
    T_h = rho (I^{n+1} omega^{n+1} - I^n omega^n) / dt - rho sum_l r_l x dU_l dV_l / dt

("inertia minus constraint"; the momentum-free deformation carries no net
momentum).  For a fixed body ``F_h = -F_c``.

Fringe forcing (our choice for uniform flow past a body in a periodic box,
Nordström, Nordin & Henningson 1999, SIAM J. Sci. Comput. 20:1365): in a
band ``x in [x_0, x_1]`` the force density ``rho sigma(x) (U_inf - u)`` with
``sigma = sigma_max sin^2(pi (x - x_0) / (x_1 - x_0))`` relaxes the wake back
to the free stream before it re-enters the box.  It is evaluated from
``u^n`` (explicit).

Following frame (optional, our choice for self-propelled swimmers; see
:class:`FollowingFrame`): the grid translates along x with the velocity
``W(t)`` of a frame that keeps body 0 near where it started, so that a
swimmer needs a box only a few body lengths long instead of one it crosses.
Everything the integrator holds (``u``, body centres and velocities) is
relative to that frame; in it the momentum equation gains the uniform
fictitious force ``-rho dW/dt`` and the fringe relaxes the flow to
``U_inf - W`` (the lab-frame free stream).  ``dW/dt = a`` is constant over a
step (``a^n``, set at the end of the previous step by the controller below),
so ``W^{n+1} = W^n + dt a^n`` and the frame origin's lab position advances by
the same midpoint rule as a body centre, ``S^{n+1} = S^n + dt (W^n + W^{n+1}) / 2``.
Lab-frame centres and velocities are ``X_c + S`` and ``V + W``
(:meth:`IBIntegrator.lab_state`); the hydrodynamic force uses the lab-frame
acceleration, ``F_h = rho vol (V^{n+1} - V^n + dt a^n) / dt - rho sum dU dV / dt``.
The continuum equations are exactly those of the lab frame for any ``W(t)``;
the discrete ones differ by the advection scheme's lack of Galilean
invariance (truncation-order), which is why a following-frame run is checked
against a lab-frame run of the same swimmer (see ``VALIDATION.md``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ib_solver.bodies import Body
from ib_solver.config import DEFORMATION_VELOCITY_TIMES
from ib_solver.constraint import solve_constraint
from ib_solver.lagrangian import (
    angular_velocity,
    centre_of_mass,
    cross,
    inertia,
    rodrigues,
    rotation_matrix,
)
from ib_solver.operators import max_abs, where_max_abs
from ib_solver.transfer import Transfer
from kinematics.validation import ParameterError, require_choice


class SimulationBlowUp(RuntimeError):
    """The run became unstable (NaN or CFL above the hard limit); the message says when/where."""


@dataclass
class BodyState:
    """Mutable state of one body between steps (all lab frame, SI).

    centre : (dim,) m; V : (dim,) m/s; angle : rad (2D rotation angle);
    R : (dim, dim) rotation matrix; omega : (1,) or (3,) rad/s;
    F : (dim,) hydrodynamic force (N, per unit span in 2D); T : (1,) or (3,) torque (N m).
    """

    centre: np.ndarray
    V: np.ndarray
    angle: float
    R: np.ndarray
    omega: np.ndarray
    F: np.ndarray
    T: np.ndarray

    def as_dict(self) -> dict:
        return {k: np.array(getattr(self, k), dtype=float) for k in
                ("centre", "V", "angle", "R", "omega", "F", "T")}

    @classmethod
    def from_dict(cls, d) -> BodyState:
        return cls(centre=np.array(d["centre"]), V=np.array(d["V"]), angle=float(d["angle"]),
                   R=np.array(d["R"]), omega=np.array(d["omega"]), F=np.array(d["F"]),
                   T=np.array(d["T"]))


@dataclass(frozen=True)
class Fringe:
    """Fringe (sponge) band relaxing the flow to the free stream ``U_inf``.

    x0, x1 : band limits along x (m); sigma_max : peak relaxation rate (1/s);
    U_inf : (dim,) free-stream velocity (m/s).
    """

    x0: float
    x1: float
    sigma_max: float
    U_inf: tuple


@dataclass(frozen=True)
class FollowingFrame:
    """A frame translating along x that holds body 0's centre near ``target``.

    The frame's acceleration after each step comes from a critically damped
    controller of time scale ``tau`` (s) on body 0's frame-relative x-position
    error ``e = X_c - target`` and velocity ``V`` (our choice)::

        dW/dt = 2 V / tau + e / tau^2

    so that with the body swimming steadily ``e`` and ``V`` decay like
    ``(1 + t/tau) exp(-t/tau)`` and ``W`` settles on the swimming speed; a
    steady lab-frame acceleration ``A`` of the body leaves a lag ``e = A tau^2``.
    Any ``W(t)`` gives the same continuum flow; ``tau`` of about a tail-beat
    period keeps ``W`` from following the within-period oscillation of the
    swimming speed.
    """

    target: float
    tau: float


class IBIntegrator:
    """Couple a Navier-Stokes solver with immersed bodies by the constraint method.

    Parameters
    ----------
    fluid : solver with ``advance``, ``stable_dt``, ``project`` (e.g. ``INSSolver``).
    grid : its :class:`~ib_solver.grid.Grid`.
    bodies : list of :class:`~ib_solver.bodies.Body`.
    rho : fluid (and body) density (kg/m^dim).
    kernel : delta kernel name.
    projection : apply the optional divergence-free projection after the correction.
    fringe : optional :class:`Fringe`.
    frame : optional :class:`FollowingFrame` (body 0 must be free to translate along x).
    cfl_hard : hard CFL limit; above it (or on a NaN) the step raises :class:`SimulationBlowUp`.
    deformation_velocity_time : ``"midpoint"`` (default): the deformation velocity imposed in
        step 4 is ``R q_t(t^{n+1/2})``, at the time of the points ``X^{n+1/2}``; ``"end"``:
        ``R q_t(t^{n+1})`` at the same points, the time level of ``u^{n+1}``, as IBAMR's
        ``ConstraintIBMethod::calculateKinematicsVelocity`` (which evaluates the kinematics at
        the new time).  The two differ by O(dt): by at most 0.1 % in G2's speed at 64 cells
        per L (``VALIDATION.md``).  The position update (step 7) is the same for both.
    """

    def __init__(self, fluid, grid, bodies: list[Body], rho: float, kernel: str = "IB_4",
                 projection: bool = False, fringe: Fringe | None = None, cfl_hard: float = 1.0,
                 frame: FollowingFrame | None = None,
                 deformation_velocity_time: str = "midpoint"):
        self.deformation_velocity_time = require_choice(
            "deformation_velocity_time", deformation_velocity_time, DEFORMATION_VELOCITY_TIMES)
        self.fluid = fluid
        self.grid = grid
        self.bodies = list(bodies)
        self.rho = float(rho)
        self.transfer = Transfer(grid, kernel)
        self.projection = bool(projection)
        self.fringe = fringe
        self.cfl_hard = float(cfl_hard)
        if frame is not None:
            if not self.bodies or not self.bodies[0].free_translation[0]:
                kind = self.bodies[0].name if self.bodies else "no body"
                raise ParameterError("frame.enabled: a following frame needs body 0 free to "
                                     f"translate along x (a self-propelled or free body), got "
                                     f"{kind!r}")
            if not grid.all_periodic:
                raise ParameterError("frame.enabled: a following frame needs domain.bc periodic "
                                     f"on every axis (walls and inflow are lab-frame "
                                     f"conditions), got {list(grid.bc)!r}")
        self.frame = frame
        # frame velocity W, its lab position S and the acceleration a for the next step
        self.W = np.zeros(grid.dim)
        self.S = np.zeros(grid.dim)
        self.a = np.zeros(grid.dim)
        self._sigma = self._fringe_rates() if fringe is not None else None
        self.t = 0.0
        self.step_index = 0
        self.u = None
        self._p = None
        # (u, max|u_d| per component) found by the last step's blow-up check: the
        # next stable_dt reuses them while self.u is still that list
        self._speeds = None
        # periodic fluids skip the pressure's inverse transform until it is asked for
        self._lazy_p = bool(getattr(fluid, "grid", None) is not None and fluid.grid.all_periodic
                            and hasattr(fluid, "last_pressure"))
        self.states: list[BodyState] = []

    @property
    def p(self):
        """Pressure ``p^{n-1/2}`` (Pa), transformed back from Fourier space on first use."""
        if self._p is None and self._lazy_p and self.step_index > 0:
            self._p = self.fluid.last_pressure()
        return self._p

    @p.setter
    def p(self, value):
        self._p = value

    # ------------------------------------------------------------------ set-up
    def _fringe_rates(self):
        fr = self.fringe
        out = []
        for d in range(self.grid.dim):
            o = self.grid.face_origin(d)
            mx = self.grid.face_shape(d)[0]
            x = o[0] + self.grid.dx * np.arange(mx)
            xi = (x - fr.x0) / (fr.x1 - fr.x0)
            s = np.where((xi >= 0) & (xi <= 1), fr.sigma_max * np.sin(np.pi * xi) ** 2, 0.0)
            out.append(s.reshape((mx,) + (1,) * (self.grid.dim - 1)))
        return out

    def initialize(self, u0, t0: float = 0.0) -> None:
        """Set the initial velocity ``u0`` (list of face arrays), zero pressure, and body states.

        Free DOFs start with the rigid motion carried by ``u0`` at the body's
        points (so a neutrally buoyant body starts with the flow); locked DOFs
        with their prescribed values.
        """
        self.u = [np.array(c, dtype=float) for c in u0]
        self.p = np.zeros(self.grid.n)
        self.t = float(t0)
        self.step_index = 0
        self.W, self.S, self.a = (np.zeros(self.grid.dim) for _ in range(3))
        self.states = []
        for b in self.bodies:
            c, v, ang, w = b.prescribed(self.t)
            R = rotation_matrix(ang) if b.dim == 2 else np.eye(3)
            st = BodyState(centre=c, V=v, angle=ang, R=R, omega=w, F=np.zeros(b.dim),
                           T=np.zeros(1 if b.dim == 2 else 3))
            X = self.points(b, st, self.t)
            U = self.transfer.interpolate(self.u, X)
            res = solve_constraint(X, b.dV, U, None, b.free_translation, b.free_rotation, v, w)
            st.V = np.where(b.free_translation, res.V, v)
            st.omega = np.where(b.free_rotation, res.omega, w)
            self.states.append(st)

    # ------------------------------------------------------------------ kinematics
    @staticmethod
    def points(body: Body, st: BodyState, t: float) -> np.ndarray:
        """Lab-frame points ``X_c + R q(t)``, shape (n, dim)."""
        q, _ = body.shape(t)
        return st.centre + q @ st.R.T

    def _placement(self, body: Body, st: BodyState, t_new: float, V_mid, W_mid, dt: float):
        """Centre, angle, R for time ``t_new`` from state ``st`` and rates ``V_mid, W_mid``."""
        c_p, _, ang_p, _ = body.prescribed(t_new)
        centre = np.where(body.free_translation, st.centre + dt * V_mid, c_p)
        if body.dim == 2:
            angle = st.angle + dt * float(W_mid[0]) if body.free_rotation[0] else float(ang_p)
            R = rotation_matrix(angle)
        else:
            angle = 0.0
            Wm = np.where(body.free_rotation, W_mid, 0.0)
            R = rodrigues(dt * Wm) @ st.R if body.free_rotation.any() else np.eye(3)
        return centre, angle, R

    @staticmethod
    def deformation_spin(body: Body, R: np.ndarray, t: float) -> np.ndarray:
        """Angular velocity ``omega_k`` carried by the body-frame deformation, lab frame.

        ``omega_k = I^{-1} sum r x (R q_t) dV`` with ``r = R q``: the rotation
        of the body frame's own shape that the constraint removes from the
        deformation velocity.  The frame is counter-rotated by it (step 7 uses
        ``omega - omega_k``) so that the points move exactly with the velocity
        given to the fluid, ``V + omega x r + U_k`` (our consistency choice).
        Zero for rigid bodies.
        """
        nrot = 1 if body.dim == 2 else 3
        if body.kind != "eel":
            return np.zeros(nrot)
        q, q_t = body.shape(t)
        r, U = q @ R.T, q_t @ R.T
        return angular_velocity(r, U, body.dV, inertia(r, body.dV))

    # ------------------------------------------------------------------ step
    def external_force(self, u):
        """Fringe and frame force densities (list of face arrays, N/m^3) from ``u``, or None.

        The fringe relaxes ``u`` to ``U_inf - W``; a following frame adds ``-rho a``.
        """
        f = None
        if self._sigma is not None:
            U = np.asarray(self.fringe.U_inf, float) - self.W
            f = [self.rho * self._sigma[d] * (U[d] - u[d]) for d in range(self.grid.dim)]
        if self.frame is not None and np.any(self.a != 0.0):
            if f is None:
                f = [np.zeros_like(c) for c in u]
            for d in range(self.grid.dim):
                if self.a[d] != 0.0:
                    f[d] -= self.rho * self.a[d]
        return f

    def lab_state(self, i: int = 0) -> tuple[np.ndarray, np.ndarray]:
        """Body ``i``'s lab-frame centre (m) and velocity (m/s): ``X_c + S``, ``V + W``."""
        st = self.states[i]
        return st.centre + self.S, st.V + self.W

    def _steer(self, dt: float) -> None:
        """Advance the frame by the step just taken and set its next acceleration."""
        W_new = self.W + dt * self.a
        self.S = self.S + 0.5 * dt * (self.W + W_new)
        self.W = W_new
        if self.frame is not None:
            st, fr = self.states[0], self.frame
            e = float(st.centre[0]) - fr.target
            self.a = np.zeros(self.grid.dim)
            self.a[0] = 2.0 * float(st.V[0]) / fr.tau + e / fr.tau**2

    def stable_dt(self) -> float:
        """The fluid solver's stable time step for the current velocity (s).

        The component maxima ``max|u_d|`` found by the last step's blow-up check are
        reused while ``self.u`` is still the list that step produced (assigning a new
        list, as a restart does, makes them be recomputed); the result is the same.
        """
        sp = self._speeds
        speeds = sp[1] if sp is not None and sp[0] is self.u else None
        return float(self.fluid.stable_dt(self.u, speeds=speeds))

    def step(self, dt: float) -> None:
        """Advance the coupled system by ``dt`` (s)."""
        t_half = self.t + 0.5 * dt
        t_new = self.t + dt
        mids = []
        at_end = self.deformation_velocity_time == "end"
        for b, st in zip(self.bodies, self.states, strict=True):
            spin = self.deformation_spin(b, st.R, self.t)
            c, ang, R = self._placement(b, st, t_half, st.V, st.omega - spin, 0.5 * dt)
            q, q_t = b.shape(t_half)
            if at_end:
                q_t = b.shape(t_new)[1]
            mids.append((c + q @ R.T, q_t @ R.T, R))
        force = self.external_force(self.u)
        if self._lazy_p:  # the periodic solve does not read p
            u_star, p_new = self.fluid.advance(self.u, None, dt, force=force, pressure=False)
        else:
            u_star, p_new = self.fluid.advance(self.u, self.p, dt, force=force)
        # u* is read by every body's interpolation: spread into a copy when there are several
        u_new = [np.array(c) for c in u_star] if len(self.bodies) > 1 else list(u_star)
        results = []
        for b, (X, Udef, _) in zip(self.bodies, mids, strict=True):
            U_star = self.transfer.interpolate(u_star, X)
            _, v_p, _, w_p = b.prescribed(t_half)
            has_def = b.kind == "eel"
            res = solve_constraint(X, b.dV, U_star, Udef if has_def else None,
                                   b.free_translation, b.free_rotation, v_p, w_p)
            self.transfer.spread(res.dU, X, b.dV, out=u_new)
            results.append((X, res))
        self.last_constraint = results  # [(X^{n+1/2}, ConstraintResult)] per body
        if self.projection:
            u_new, _ = self.fluid.project(u_new)
        # Positions (midpoint rule on the rigid motion) and forces.
        for b, st, (X, res), mid in zip(self.bodies, self.states, results, mids, strict=True):
            R_half = mid[2]
            _, v_p1, _, w_p1 = b.prescribed(t_new)
            V_new = np.where(b.free_translation, res.V, v_p1)
            W_new = np.where(b.free_rotation, res.omega, w_p1)
            vol = b.dV.sum()
            r = X - res.centre
            Fc = (res.dU * b.dV[:, None]).sum(axis=0)
            if b.dim == 2:
                Tc = np.array([(cross(r, res.dU) * b.dV).sum()])
            else:
                Tc = (cross(r, res.dU) * b.dV[:, None]).sum(axis=0)
            spin = self.deformation_spin(b, R_half, t_half)
            c, ang, R = self._placement(b, st, t_new, 0.5 * (st.V + V_new),
                                        0.5 * (st.omega + W_new) - spin, dt)
            I_old = self._inertia(b, st)
            st_new = BodyState(centre=c, V=V_new, angle=ang, R=R, omega=W_new,
                               F=np.zeros(b.dim), T=np.zeros_like(W_new))
            I_new = self._inertia(b, st_new, t_new)
            L_old = I_old * st.omega if b.dim == 2 else I_old @ st.omega
            L_new = I_new * W_new if b.dim == 2 else I_new @ W_new
            st_new.F = self.rho * (vol * (V_new - st.V + dt * self.a) - Fc) / dt
            st_new.T = self.rho * ((L_new - L_old) - Tc) / dt
            st.__dict__.update(st_new.__dict__)
        self.u, self.p = u_new, p_new
        self.t = t_new
        self.step_index += 1
        self._steer(dt)
        self._check(dt)

    def _inertia(self, b: Body, st: BodyState, t: float | None = None):
        X = self.points(b, st, self.t if t is None else t)
        return inertia(X - centre_of_mass(X, b.dV), b.dV)

    def _check(self, dt: float) -> None:
        h = self.grid.dx
        worst, d = 0.0, 0
        speeds = []
        self._speeds = None
        for k, c in enumerate(self.u):
            v = max_abs(c)
            speeds.append(v)
            if v * dt / h > worst:
                worst, d = v * dt / h, k
            if not math.isfinite(v):
                break
        if not worst <= self.cfl_hard:
            idx = where_max_abs(self.u[d])
            o = self.grid.face_origin(d)
            x = tuple(round(o[a] + h * idx[a], 6) for a in range(self.grid.dim))
            raise SimulationBlowUp(
                f"blow-up at step {self.step_index}, t = {self.t:.6g} s: "
                f"{'NaN velocity' if math.isinf(worst) else f'CFL {worst:.3g} > {self.cfl_hard}'}"
                f" in u[{d}] at x = {x} m")
        self._speeds = (self.u, tuple(speeds))

    # ------------------------------------------------------------------ state
    def state_dict(self) -> dict:
        """Everything the next step uses (for a bit-for-bit restart)."""
        d = {"t": self.t, "step": self.step_index, "p": self.p,
             "frame_W": self.W, "frame_S": self.S, "frame_a": self.a}
        for k, c in enumerate(self.u):
            d[f"u{k}"] = c
        for i, st in enumerate(self.states):
            for k, v in st.as_dict().items():
                d[f"body{i}/{k}"] = v
        fs = self.fluid.state_dict() if hasattr(self.fluid, "state_dict") else {}
        for k, v in (fs or {}).items():
            d[f"fluid/{k}"] = v
        return d

    def load_state_dict(self, d: dict) -> None:
        """Restore :meth:`state_dict` output exactly."""
        self.t = float(d["t"])
        self.step_index = int(d["step"])
        self.p = np.array(d["p"])
        zero = np.zeros(self.grid.dim)
        self.W, self.S, self.a = (np.array(d.get(f"frame_{k}", zero), dtype=float)
                                  for k in ("W", "S", "a"))
        self.u = [np.array(d[f"u{k}"]) for k in range(self.grid.dim)]
        self.states = []
        for i in range(len(self.bodies)):
            sub = {k.split("/", 1)[1]: v for k, v in d.items() if k.startswith(f"body{i}/")}
            self.states.append(BodyState.from_dict(sub))
        fs = {k.split("/", 1)[1]: v for k, v in d.items() if k.startswith("fluid/")}
        if fs and hasattr(self.fluid, "from_state_dict"):
            self.fluid.from_state_dict(fs)
