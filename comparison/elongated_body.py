"""Lighthill's large-amplitude elongated-body theory (LAEBT) of a gait, with recoil.

Lighthill (1971, *Proc. R. Soc. B* 179, 125-138): the fluid's momentum per unit length near
a slender body is ``m w n``, ``w = r_t . n`` the body's velocity normal to itself, ``m`` the
added (virtual) mass per unit length of the cross-section; the momentum shed at the trailing
edge gives the reactive force on the body

.. math::  \\mathbf F = -\\frac{d}{dt}\\int_0^L m w \\mathbf n\\,ds
           - \\Bigl[m w u \\mathbf n - \\tfrac12 m w^2 \\boldsymbol\\tau\\Bigr]_{\\rm tail},

with ``tau`` the unit tangent pointing from the tail to the head and ``u = r_t . tau``.  Over a
period of periodic swimming the time derivative averages out, so the mean thrust along the
swimming direction ``e`` is ``T = -< [m w u n - m w^2 tau / 2]_tail > . e``.  For a small
lateral displacement ``h`` it reduces to Lighthill's (1960) ``T = m/2 <h_t^2 - U^2 h_x^2>``
at the tail (checked in the tests).

Conventions and choices (*ours*):

* Kinematics: the curvature law's midline in the **momentum-free frame** with the 2D eel's
  mass (line density ``2 rho w(s)``, :mod:`kinematics.frames`): the rigid translation and
  rotation that keep the body's linear and angular momentum zero -- the *recoil* of a free
  body (the added mass's share of the recoil is neglected).  Its velocities are the
  time derivatives of its positions in an inertial frame whose origin is the centre of mass.
* Swimming: head first towards ``-x`` (``e = -x``) at speed ``U``; the fluid far away is at
  rest, so a body point moves at ``r_t - U x``.  ``tau = -(cos theta, sin theta)`` at
  ``s = L`` (``s`` runs head to tail), ``n = (-sin theta, cos theta)`` (its sign cancels).
* Added mass at the tail: ``m = rho pi b^2`` with ``b`` the 3D eel's half-height at the
  tail (:func:`kinematics.body.ibamr_eel_halfheight` at ``s = L``, ``0.022 L``): the 2D
  eel's own tail has zero width (so zero thrust), and a 2D body has no cross-flow of its
  own.  The zero-thrust speed ``U0`` does not depend on ``m``.
* Resistive drag for the speed balance: Taylor's law (Eqs. 7-8 of Bhalla et al. 2013, per
  unit length, radius ``w(s)`` floored at ``min_radius L``) on the lab velocities of the
  recoiling body, its mean component along ``e`` integrated over ``s``.

Outputs (:func:`elongated_body`): ``U0`` the zero-thrust speed (``T(U0) = 0``, the
reactive slip limit), ``U_ebt`` the speed where reactive thrust balances the resistive
axial force, ``T0`` the mean thrust at ``U = 0`` -- all in units of ``L f`` (thrust in
``rho L^3 f^2``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.integrate import trapezoid
from scipy.optimize import brentq

from kinematics.alpha import mass_density, period_times, spectral_angle
from kinematics.backbone import MidlineState, integrate_fine, quadrature_weights
from kinematics.body import ibamr_eel_halfheight, ibamr_eel_halfwidth
from kinematics.curvature_law import CurvatureLaw
from kinematics.frames import rotation_rate, to_frame
from undulate_shared.validation import ParameterError, require_int, require_positive, require_range


@dataclass(frozen=True)
class ElongatedBodySettings:
    """Discretisation and body of :func:`elongated_body`.

    Attributes
    ----------
    n_s : even number of arclength intervals of the midline (>= 8).
    n_t : time samples over the period (>= 8).
    t0_periods : start of the sampled period (periods; 5: the ramp is saturated).
    mass : mass model of the recoil (momentum-free frame), one of
        :data:`kinematics.alpha.MASS_MODELS` (``ibamr2d``: the 2D eel).
    tail_mass : added mass per unit length at the tail over ``rho L^2``; None: ``pi b^2``
        with ``b`` the 3D eel's tail half-height (module docstring).
    C_N : Taylor's normal drag coefficient. min_radius : radius floor (units of L).
    """

    n_s: int = 256
    n_t: int = 64
    t0_periods: float = 5.0
    mass: str = "ibamr2d"
    tail_mass: float | None = None
    C_N: float = 1.0
    min_radius: float = 0.004

    def __post_init__(self):
        p = "ranking.elongated_body."
        n_s = require_int(p + "n_s", self.n_s, 8)
        if n_s % 2:
            raise ParameterError(f"{p}n_s must be even, got {n_s}")
        require_int(p + "n_t", self.n_t, 8)
        require_range(p + "t0_periods", self.t0_periods, 0.0, None)
        from kinematics.alpha import MASS_MODELS
        from undulate_shared.validation import require_choice

        require_choice(p + "mass", self.mass, MASS_MODELS)
        if self.tail_mass is not None:
            require_positive(p + "tail_mass", self.tail_mass)
        require_positive(p + "C_N", self.C_N)
        require_range(p + "min_radius", self.min_radius, 0.0, 0.5, lo_open=True)


def recoil_state(law: CurvatureLaw, n_s: int, n_t: int, t0_periods: float,
                 mass: str = "ibamr2d") -> MidlineState:
    """The midline over one period in the momentum-free frame (the recoil), ``(n_t, n_s+1)``.

    ψ(t) is the spectral integral of the rotation rate (as :mod:`kinematics.alpha` does).
    """
    t = period_times(law, n_t, t0_periods)
    fine = integrate_fine(law, t, n_s)
    m = quadrature_weights(fine.s) * mass_density(fine.s, law.L, mass)
    psi = spectral_angle(rotation_rate(fine, m), 1.0 / law.f)
    return to_frame(fine, "momentum-free", m, psi=psi)


def mean_thrust(theta, x_t, y_t, U: float, m: float) -> float:
    """Lighthill's mean reactive thrust towards ``-x`` from the tail's motion.

    Parameters
    ----------
    theta : (n_t,) tangent angle at the tail (rad; the tangent ``(cos, sin)`` points head to
        tail). x_t, y_t : (n_t,) tail velocity in the frame of the mean motion (m/s), sampled
        uniformly over one period.
    U : swimming speed towards ``-x`` (m/s). m : added mass per unit length at the tail.

    Returns
    -------
    ``-< m w u n_x - m w^2 tau_x / 2 >`` projected on ``-x`` (N per unit span or length).
    """
    theta = np.asarray(theta, float)
    vx = np.asarray(x_t, float) - U
    vy = np.asarray(y_t, float)
    tx, ty = -np.cos(theta), -np.sin(theta)   # tail -> head
    nx, ny = -np.sin(theta), np.cos(theta)
    u = vx * tx + vy * ty
    w = vx * nx + vy * ny
    Fx = -np.mean(m * w * u * nx - 0.5 * m * w * w * tx)
    return float(-Fx)


def taylor_axial_force(state: MidlineState, U: float, rho: float, mu: float, radius,
                       C_N: float) -> float:
    """Mean resistive force towards ``-x`` on the body (Taylor, Eqs. 7-8), per unit span.

    ``state`` : the recoil state ``(n_t, n_s)``; ``radius`` : (n_s,) local radius (m).
    Positive is thrust (a resistive body can push itself forward), negative is drag.
    """
    a = np.asarray(radius, float)
    vx = state.x_t - U
    vy = state.y_t
    c, s_ = np.cos(state.theta), np.sin(state.theta)
    vpar = vx * c + vy * s_
    vperp = -vx * s_ + vy * c
    root = np.sqrt(8.0 * rho * a * mu * np.abs(vperp))
    DN = a * rho * C_N * np.abs(vperp) * vperp + root * vperp
    DT = 2.7 * root * vpar
    Wx = -DN * (-s_) - DT * c
    per_t = trapezoid(-Wx, state.s, axis=-1)
    return float(per_t.mean())


def elongated_body(law: CurvatureLaw, settings: ElongatedBodySettings | None = None,
                   rho: float | None = None, mu: float | None = None) -> dict:
    """LAEBT predictors of one gait (module docstring), speeds in units of ``L f``.

    Returns
    -------
    dict with ``U0`` (zero-thrust speed, searched up to ``1000 L f``; NaN without thrust at
    rest), ``U_ebt`` (thrust = resistive axial force; NaN when no balance in ``(0, 2 U0]``), ``T0`` (mean thrust at rest over ``rho L^3 f^2``),
    ``tail_mass`` (``m / (rho L^2)``).
    """
    st = settings or ElongatedBodySettings()
    if rho is None or mu is None:
        from .reduced import eel_fluid

        rho, mu = eel_fluid()
    L, f = law.L, law.f
    state = recoil_state(law, st.n_s, st.n_t, st.t0_periods, st.mass)
    mt = st.tail_mass if st.tail_mass is not None else np.pi * (
        float(ibamr_eel_halfheight(L, L)) / L) ** 2
    m = rho * L**2 * mt
    th, xt, yt = state.theta[:, -1], state.x_t[:, -1], state.y_t[:, -1]

    def thrust(U):
        return mean_thrust(th, xt, yt, U, m)

    T0 = thrust(0.0)
    Uw = L * f
    hi = 4.0 * Uw
    while T0 > 0 and thrust(hi) >= 0 and hi < 1e3 * Uw:   # a tail that heaves but barely tilts
        hi *= 4.0
    U0 = brentq(thrust, 0.0, hi, xtol=1e-10 * Uw) if T0 > 0 > thrust(hi) else float("nan")
    radius = np.maximum(ibamr_eel_halfwidth(state.s, L), st.min_radius * L)

    def net(U):
        return thrust(U) + taylor_axial_force(state, U, rho, mu, radius, st.C_N)

    U_ebt = float("nan")
    if np.isfinite(U0):
        lo, up = 0.0, 2.0 * U0
        if net(lo) > 0 > net(up):
            U_ebt = brentq(net, lo, up, xtol=1e-10 * Uw)
    return {"U0": float(U0 / Uw), "U_ebt": float(U_ebt / Uw),
            "T0": float(T0 / (rho * L**3 * f**2)), "tail_mass": float(mt)}
