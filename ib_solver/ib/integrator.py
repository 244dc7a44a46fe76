"""Time loop of the constraint-based immersed body method (IBAMR ``IBHierarchyIntegrator``-like).

The Navier-Stokes solver and the Lagrangian coupling meet through one narrow
interface (IBAMR's split of ``INSHierarchyIntegrator`` and ``IBMethod``): the fluid
(:class:`~ib_solver.fluid.navier_stokes.INSSolver`) owns the velocity, the pressure and the
advection history, and the integrator only calls ``fluid.advance(dt, force)``,
``fluid.project()``, ``fluid.stable_dt(speeds)`` and ``fluid.check_step(...)``, and reads
and corrects ``fluid.velocity`` through :class:`~ib_solver.ib.transfer.Transfer`
(interpolate, spread).  The integrator owns the Lagrangian state: the bodies' centres,
rotations and velocities, the following frame and the time.  One step ``t^n -> t^{n+1}`` follows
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
   (:func:`ib_solver.ib.constraint.solve_constraint`);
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

Fringe forcing (:mod:`ib_solver.fluid.forcing`) relaxes the flow in a band to the free
stream; in a following frame to ``U_inf - W``.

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
(:meth:`IBIntegrator.lab_state`; the frame is :mod:`ib_solver.ib.frame`); the hydrodynamic force uses the lab-frame
acceleration, ``F_h = rho vol (V^{n+1} - V^n + dt a^n) / dt - rho sum dU dV / dt``.
The continuum equations are exactly those of the lab frame for any ``W(t)``;
the discrete ones differ by the advection scheme's lack of Galilean
invariance (truncation-order), which is why a following-frame run is checked
against a lab-frame run of the same swimmer (see ``VALIDATION.md``).
"""

from __future__ import annotations

import numpy as np

from ib_solver.fields import FaceField
from ib_solver.fluid.forcing import Fringe, FringeForce
from ib_solver.ib.bodies import Body
from ib_solver.ib.constraint import solve_constraint
from ib_solver.ib.frame import FollowingFrame, FrameState
from ib_solver.ib.lagrangian import (
    angular_velocity,
    centre_of_mass,
    cross,
    inertia,
    rodrigues,
    rotation_matrix,
)
from ib_solver.ib.state import BodyState
from ib_solver.ib.transfer import Transfer
from undulate_shared.validation import ParameterError, require_choice

DEFORMATION_VELOCITY_TIMES = ("midpoint", "end")


class IBIntegrator:
    """Couple a Navier-Stokes solver with immersed bodies by the constraint method.

    Parameters
    ----------
    fluid : :class:`~ib_solver.fluid.navier_stokes.INSSolver`
        Owns the velocity; its level is where the bodies live.
    bodies : list of :class:`~ib_solver.ib.bodies.Body`.
    kernel : delta kernel name.
    projection : apply the optional divergence-free projection after the correction.
    fringe : optional :class:`~ib_solver.fluid.forcing.Fringe`.
    frame : optional :class:`~ib_solver.ib.frame.FollowingFrame` (body 0 must be free to
        translate along x).
    cfl_hard : hard CFL limit; above it (or on a NaN) the step raises
        :class:`~ib_solver.fluid.timestep.SimulationBlowUp`.
    deformation_velocity_time : ``"midpoint"`` (default): the deformation velocity imposed in
        step 4 is ``R q_t(t^{n+1/2})``, at the time of the points ``X^{n+1/2}``; ``"end"``:
        ``R q_t(t^{n+1})`` at the same points, the time level of ``u^{n+1}``, as IBAMR's
        ``ConstraintIBMethod::calculateKinematicsVelocity`` (which evaluates the kinematics at
        the new time).  The two differ by O(dt): by at most 0.1 % in G2's speed at 64 cells
        per L (``VALIDATION.md``).  The position update (step 7) is the same for both.
    """

    def __init__(self, fluid, bodies: list[Body], kernel: str = "IB_4",
                 projection: bool = False, fringe: Fringe | None = None, cfl_hard: float = 1.0,
                 frame: FollowingFrame | None = None,
                 deformation_velocity_time: str = "midpoint"):
        self.deformation_velocity_time = require_choice(
            "deformation_velocity_time", deformation_velocity_time, DEFORMATION_VELOCITY_TIMES)
        self.fluid = fluid
        self.level = fluid.level
        self.dim = self.level.dim
        self.bodies = list(bodies)
        self.rho = float(fluid.rho)
        self.transfer = Transfer(self.level, kernel)
        self.projection = bool(projection)
        self.fringe = fringe
        self.cfl_hard = float(cfl_hard)
        if frame is not None:
            if not self.bodies or not self.bodies[0].free_translation[0]:
                kind = self.bodies[0].name if self.bodies else "no body"
                raise ParameterError("frame.enabled: a following frame needs body 0 free to "
                                     f"translate along x (a self-propelled or free body), got "
                                     f"{kind!r}")
            if not self.level.all_periodic:
                raise ParameterError("frame.enabled: a following frame needs domain.bc periodic "
                                     f"on every axis (walls and inflow are lab-frame "
                                     f"conditions), got {list(self.level.bc)!r}")
        self.frame = frame
        self.frame_state = FrameState.at_rest(self.dim)
        self._fringe = self._fringe_forces()
        self.t = 0.0
        self.step_index = 0
        # (fluid.version, max|u_d| per component) found by the last step's blow-up check: the
        # next stable_dt reuses them while the fluid's velocity has not changed since
        self._speeds = None
        #: leave a periodic step's pressure in Fourier space until it is read (bit-identical;
        #: False transforms it back every step, the baseline of ``benchmarks/bench_ib_step.py``)
        self.lazy_pressure = True
        self.states: list[BodyState] = []

    def replace_fluid(self, fluid) -> None:
        """Continue with ``fluid`` (the same flow on another grid, e.g. after a regrid): the
        transfer and the fringe move to its levels."""
        self.fluid = fluid
        self.level = fluid.level
        self.transfer = Transfer(self.level, self.transfer.kernel)
        self._fringe = self._fringe_forces()
        self._speeds = None

    def _fringe_forces(self):
        """The fringe's forcing on the fluid's level (a list per level on a composite grid),
        or None."""
        if self.fringe is None:
            return None
        levels = getattr(self.fluid, "levels", None)
        if levels is None:
            return FringeForce(self.level, self.fringe, self.rho)
        return [FringeForce(lev, self.fringe, self.rho) for lev in levels]

    # frame velocity W, its lab position S and the acceleration a of the next step
    @property
    def W(self) -> np.ndarray:
        return self.frame_state.W

    @property
    def S(self) -> np.ndarray:
        return self.frame_state.S

    @property
    def a(self) -> np.ndarray:
        return self.frame_state.a

    # ------------------------------------------------------------------ set-up
    def initialize(self, u0, t0: float = 0.0) -> None:
        """Set the initial velocity ``u0`` (owned-layout face arrays), zero pressure, and the
        body states.

        Free DOFs start with the rigid motion carried by ``u0`` at the body's
        points (so a neutrally buoyant body starts with the flow); locked DOFs
        with their prescribed values.
        """
        self.fluid.set_velocity(u0)
        self.fluid.clear_pressure()
        self.t = float(t0)
        self.step_index = 0
        self.frame_state = FrameState.at_rest(self.dim)
        self.states = []
        for b in self.bodies:
            c, v, ang, w = b.prescribed(self.t)
            R = rotation_matrix(ang) if b.dim == 2 else np.eye(3)
            st = BodyState(centre=c, V=v, angle=ang, R=R, omega=w, F=np.zeros(b.dim),
                           T=np.zeros(1 if b.dim == 2 else 3))
            X = self.points(b, st, self.t)
            U = self.transfer.interpolate(self.fluid.velocity, X)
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
    def external_force(self):
        """Fringe and frame force densities (a FaceField without ghosts, N/m^3) from the
        fluid's current velocity, or None.

        The fringe relaxes ``u`` to ``U_inf - W``; a following frame adds ``-rho a``.
        """
        fs = self.frame_state
        if isinstance(self._fringe, list) or (self._fringe is None and hasattr(self.fluid,
                                                                              "velocities")):
            return self._composite_external_force()
        f = None
        if self._fringe is not None:
            U = np.asarray(self.fringe.U_inf, float) - fs.W
            f = self._fringe.force(self.fluid.velocity, U)
        if self.frame is not None and np.any(fs.a != 0.0):
            if f is None:
                f = FaceField(self.level, 0)
            for d in range(self.dim):
                if fs.a[d] != 0.0:
                    for a in f[d].arrays:
                        a -= self.rho * fs.a[d]
        return f

    def _composite_external_force(self):
        """:meth:`external_force` on every level of a composite grid (a list, or None)."""
        fs = self.frame_state
        accel = self.frame is not None and np.any(fs.a != 0.0)
        if self._fringe is None and not accel:
            return None
        out = []
        U = None if self.fringe is None else np.asarray(self.fringe.U_inf, float) - fs.W
        for l, (lev, u) in enumerate(zip(self.fluid.levels, self.fluid.velocities,
                                         strict=True)):
            f = (self._fringe[l].force(u, U) if self._fringe is not None
                 else FaceField(lev, 0))
            if accel:
                for d in range(self.dim):
                    if fs.a[d] != 0.0:
                        for a in f[d].arrays:
                            a -= self.rho * fs.a[d]
            out.append(f)
        return out

    def lab_state(self, i: int = 0) -> tuple[np.ndarray, np.ndarray]:
        """Body ``i``'s lab-frame centre (m) and velocity (m/s): ``X_c + S``, ``V + W``."""
        st = self.states[i]
        return st.centre + self.frame_state.S, st.V + self.frame_state.W

    def stable_dt(self) -> float:
        """The fluid solver's stable time step for the current velocity (s).

        The component maxima ``max|u_d|`` found by the last step's blow-up check are reused
        while the fluid's velocity is unchanged since (``fluid.version``); the result is the
        same as recomputing them.
        """
        sp = self._speeds
        speeds = sp[1] if sp is not None and sp[0] == self.fluid.version else None
        return float(self.fluid.stable_dt(speeds=speeds))

    def body_dt(self, cfl: float) -> float:
        """``cfl * h / max|U_body|`` over the bodies' points (s; inf when they are at rest):
        the deformation, translation and rotation speeds of every body."""
        dt = np.inf
        h = self.level.dx
        for b, st in zip(self.bodies, self.states, strict=True):
            q, q_t = b.shape(self.t)
            rmax = float(np.sqrt((q**2).sum(axis=1)).max())
            umax = (float(np.abs(q_t).max()) + float(np.linalg.norm(st.V))
                    + float(np.linalg.norm(st.omega)) * rmax)
            if umax > 0:
                dt = min(dt, cfl * h / umax)
        return dt

    def step(self, dt: float) -> None:
        """Advance the coupled system by ``dt`` (s)."""
        fluid = self.fluid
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
        force = self.external_force()
        # u*: the body treated as fluid
        fluid.advance(dt, force=force, pressure=not self.lazy_pressure)
        u_star = fluid.velocity
        # u* is read by every body's interpolation: spread into it only after the last one
        # reads it when there are several bodies (corrections of all bodies added at the end)
        several = len(self.bodies) > 1
        target = u_star.copy() if several else u_star
        results = []
        for b, (X, Udef, _) in zip(self.bodies, mids, strict=True):
            U_star = self.transfer.interpolate(u_star, X)
            _, v_p, _, w_p = b.prescribed(t_half)
            has_def = b.kind == "eel"
            res = solve_constraint(X, b.dV, U_star, Udef if has_def else None,
                                   b.free_translation, b.free_rotation, v_p, w_p)
            self.transfer.spread(res.dU, X, b.dV, out=target)
            results.append((X, res))
        if several:
            u_star.assign(target)
        fluid.touch()
        self.last_constraint = results  # [(X^{n+1/2}, ConstraintResult)] per body
        if self.projection:
            fluid.project()
        fs = self.frame_state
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
            st_new.F = self.rho * (vol * (V_new - st.V + dt * fs.a) - Fc) / dt
            st_new.T = self.rho * ((L_new - L_old) - Tc) / dt
            st.__dict__.update(st_new.__dict__)
        self.t = t_new
        self.step_index += 1
        self.frame_state = fs.steered(dt, self.frame, self.states[0] if self.states else None)
        speeds = fluid.check_step(dt, self.cfl_hard, self.step_index, self.t)
        self._speeds = (fluid.version, tuple(speeds))

    def _inertia(self, b: Body, st: BodyState, t: float | None = None):
        X = self.points(b, st, self.t if t is None else t)
        return inertia(X - centre_of_mass(X, b.dV), b.dV)

    # ------------------------------------------------------------------ state
    def state_dict(self) -> dict:
        """Everything the next step uses (for a bit-for-bit restart): the time, the step,
        the frame, every body's state and the fluid's (per level and patch)."""
        return {"t": self.t, "step": self.step_index, "frame": self.frame_state.as_dict(),
                "bodies": [st.as_dict() for st in self.states],
                "fluid": self.fluid.state_dict()}

    def load_state_dict(self, d: dict) -> None:
        """Restore :meth:`state_dict` output exactly."""
        self.load_lagrangian_state(d)
        fluid = self.fluid.load_state_dict(d["fluid"])
        if fluid is not self.fluid:          # an adaptive grid at another hierarchy
            self.replace_fluid(fluid)
        self._speeds = None

    def load_lagrangian_state(self, d: dict, step: int | None = None) -> None:
        """Restore only the time, the step (``step`` if given), the frame and the bodies of
        :meth:`state_dict` output (a state of the same run on another grid)."""
        self.t = float(d["t"])
        self.step_index = int(d["step"]) if step is None else int(step)
        self.frame_state = FrameState.from_dict(d["frame"], self.dim)
        if len(d["bodies"]) != len(self.bodies):
            raise ParameterError(f"state: {len(d['bodies'])} bodies stored, the run has "
                                 f"{len(self.bodies)}")
        self.states = [BodyState.from_dict(b) for b in d["bodies"]]
        self._speeds = None
