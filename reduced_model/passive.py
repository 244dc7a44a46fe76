"""Passive swimming (Bhalla et al. 2013, section 3.1, Eqs. 25-45).

Three problems, all leading order in the link angle:

1. **A forced rigid link** (Eqs. 25-33).  A link of mass ``m``, inertia ``I``, drag
   coefficients ``b_perp``, ``b_par`` (Lighthill, Eq. 9 with the link length) and rotational
   damping ``b_phi`` feels ``F_y = F0 cos(Omega t)`` and ``tau = tau0 cos(Omega t + vartheta)``:

       m x'' = -b_par x' + Delta_b v phi                       (25)
       I phi'' = -b_phi phi' + tau0 cos(Omega t + vartheta)     (26)
       m y'' = -b_perp v + F0 cos(Omega t)                      (27)

   The paper's Eqs. (26), (28)-(31) write ``theta`` for ``vartheta`` and ``b_3`` for
   ``b_phi``; we derived the steady responses again (see :func:`steady_coefficients`):
   ``phi = -a cos(Omega t + vartheta) + b sin(Omega t + vartheta)`` with
   ``a = tau0 I Omega^2 / D``, ``b = tau0 b_phi Omega / D``, ``D = I^2 Omega^4 + b_phi^2 Omega^2``;
   ``v = c cos(Omega t) + d sin(Omega t)`` with ``c = F0 b_perp / E``, ``d = F0 m Omega / E``,
   ``E = b_perp^2 + m^2 Omega^2``.  Their product averages to Eq. (33) exactly as printed,
   ``H = (Delta_b/b_par) [(bd - ac)/2 cos vartheta + (bc + ad)/2 sin vartheta]``, which vanishes
   at ``vartheta = theta_2 - theta_1`` (``theta_1 = atan(b/a)``, ``theta_2 = atan(c/d)``) and
   at that plus pi.

2. **A rigid link in the travelling transverse flow** of Eq. (34) (Eqs. 35-41):

       m x'' = -b_par u + Delta_b v phi - Delta_b Vavg phi     (38)
       I phi'' = -b_phi phi' + tau_f                           (39)
       m y'' = -b_perp v + b_perp Vavg                          (40)

   with ``Vavg`` and ``tau_f`` the straight-link forms of Eqs. (36)-(37)
   (:class:`reduced_model.flow.ExternalFlow`), evaluated at the moving ``x``.

3. **The 40-link flexible body in that flow** (Eqs. 42-45) is the leading-order chain of
   ``reduced_model.simulate`` with the flow hook; see :func:`flexible_body_in_flow`.
   *Our choice*: Eq. (44) as printed drops the muscle moments ``M_i - M_{i-1}`` altogether;
   we keep the passive part of Eq. (6) (``kappa = 0``, the body's ``E`` and ``delta``), since
   the text says the flow terms are *added* to Eqs. (18)-(20).  With ``E = delta = 0`` the
   chain has no bending stiffness and the leading-order run leaves its range of validity
   (we measured link angles above 100 rad within 10 flow periods).

Sign conventions: ``x`` along the link axis at rest, ``y`` transverse, ``phi``
counter-clockwise from +x; the swimming speed ``U`` is the mean of ``x'`` (m/s) in the
positive-x sense.

Our choices (the paper is silent): ``Omega = 1 rad/s`` for Fig. 4, ``b_phi = b_perp L^2/12``
(a uniform transverse drag density on a rotating rod, as the issue prescribes), the
Lighthill wavelength ``lambda = L`` in ``q = 0.09 lambda``, body density 1000 kg/m^3,
``I = m (L^2/12 + a^2/4)`` (as ``ChainParams``), start from rest.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from undulate_shared.validation import (
    ParameterError,
    require_int,
    require_nonnegative,
    require_positive,
    require_range,
)

from .flow import ExternalFlow

__all__ = [
    "RigidLink",
    "analytic_speed",
    "flexible_body_in_flow",
    "flow_link_prediction",
    "simulate_forced_link",
    "simulate_link_in_flow",
    "steady_coefficients",
    "zero_speed_phase",
]


@dataclass(frozen=True)
class RigidLink:
    """A single rigid cylindrical link with linear (Lighthill) drag.

    Attributes
    ----------
    L : length (m). radius : radius a (m). rho_body : density (kg/m^3).
    mu : fluid viscosity (Pa s). wavelength : lambda in Lighthill's q = 0.09 lambda (m);
        ``None`` means L. b_phi : rotational damping (N m s); ``None`` means b_perp L^2/12.
    """

    L: float = 0.2
    radius: float = 0.01
    rho_body: float = 1000.0
    mu: float = 1e-3
    wavelength: float | None = None
    b_phi: float | None = None

    def __post_init__(self) -> None:
        for name in ("L", "radius", "rho_body", "mu"):
            object.__setattr__(self, name, require_positive(name, getattr(self, name)))
        if self.wavelength is not None:
            object.__setattr__(self, "wavelength", require_positive("wavelength", self.wavelength))
        if self.b_phi is not None:
            object.__setattr__(self, "b_phi", require_nonnegative("b_phi", self.b_phi))
        lam = self.L if self.wavelength is None else self.wavelength
        if 2 * 0.09 * lam / self.radius <= 1.0:
            raise ParameterError("wavelength too short for Lighthill's drag: need 2 q / radius > 1")

    @property
    def m(self) -> float:
        """Mass rho pi a^2 L (kg)."""
        return self.rho_body * math.pi * self.radius**2 * self.L

    @property
    def I(self) -> float:  # noqa: E743
        """Rotational inertia m (L^2/12 + a^2/4) (kg m^2)."""
        return self.m * (self.L**2 / 12.0 + self.radius**2 / 4.0)

    @property
    def b_perp(self) -> float:
        """Normal drag coefficient of Eq. (9) (N s/m)."""
        q = 0.09 * (self.L if self.wavelength is None else self.wavelength)
        return self.L * 4 * math.pi * self.mu / (math.log(2 * q / self.radius) + 0.5)

    @property
    def b_par(self) -> float:
        """Tangential drag coefficient of Eq. (9) (N s/m)."""
        q = 0.09 * (self.L if self.wavelength is None else self.wavelength)
        return self.L * 2 * math.pi * self.mu / math.log(2 * q / self.radius)

    @property
    def delta_b(self) -> float:
        """b_perp - b_par (N s/m)."""
        return self.b_perp - self.b_par

    @property
    def bphi(self) -> float:
        """Rotational damping used (N m s)."""
        return self.b_perp * self.L**2 / 12.0 if self.b_phi is None else self.b_phi

    def describe(self) -> dict:
        return {"L": self.L, "radius": self.radius, "m": self.m, "I": self.I,
                "b_perp": self.b_perp, "b_par": self.b_par, "b_phi": self.bphi,
                "units": {"m": "kg", "I": "kg m^2", "b_perp": "N s/m", "b_par": "N s/m",
                          "b_phi": "N m s"}}


def _check_forcing(F0: float, tau0: float, Omega: float) -> tuple[float, float, float]:
    return (require_nonnegative("F0", F0), require_nonnegative("tau0", tau0),
            require_positive("Omega", Omega))


def steady_coefficients(link: RigidLink, F0: float, tau0: float, Omega: float):
    """The positive coefficients ``a, b, c, d`` of Eqs. (28) and (30), derived anew.

    ``phi = -a cos(Omega t + vartheta) + b sin(Omega t + vartheta)`` (rad),
    ``v = c cos(Omega t) + d sin(Omega t)`` (m/s).
    """
    F0, tau0, Omega = _check_forcing(F0, tau0, Omega)
    m, inertia, bphi, bp = link.m, link.I, link.bphi, link.b_perp
    den_phi = inertia**2 * Omega**4 + bphi**2 * Omega**2
    a = tau0 * inertia * Omega**2 / den_phi
    b = tau0 * bphi * Omega / den_phi
    den_v = bp**2 + m**2 * Omega**2
    c = F0 * bp / den_v
    d = F0 * m * Omega / den_v
    return a, b, c, d


def analytic_speed(link: RigidLink, F0: float, tau0: float, Omega: float, vartheta) -> np.ndarray:
    """Eq. (33): steady swimming speed ``H(vartheta)`` (m/s), any shape of ``vartheta`` (rad)."""
    a, b, c, d = steady_coefficients(link, F0, tau0, Omega)
    th = np.asarray(vartheta, dtype=float)
    return link.delta_b / link.b_par * ((b * d - a * c) / 2 * np.cos(th) + (b * c + a * d) / 2 * np.sin(th))


def zero_speed_phase(link: RigidLink, F0: float, tau0: float, Omega: float) -> float:
    """``theta_2 - theta_1`` (rad) with ``theta_1 = atan(b/a)``, ``theta_2 = atan(c/d)``."""
    a, b, c, d = steady_coefficients(link, F0, tau0, Omega)
    return math.atan(c / d) - math.atan(b / a)


@dataclass(frozen=True)
class LinkRun:
    """Time series of a rigid-link simulation (SI units).

    Attributes
    ----------
    t : (n_t,) s.  x, y, phi : (n_t,) m, m, rad.  u, v, omega : (n_t,) m/s, m/s, rad/s.
    period : forcing period (s).  U : mean x-velocity over the last period (m/s).
    extra : dict of further per-sample series (e.g. ``Vavg``).
    """

    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    phi: np.ndarray
    u: np.ndarray
    v: np.ndarray
    omega: np.ndarray
    period: float
    U: float
    extra: dict


def _last_period_mean(t: np.ndarray, f: np.ndarray, period: float) -> float:
    """Trapezoidal mean of f over the last ``period`` seconds of the (uniformly sampled) run."""
    sel = t >= t[-1] - period * (1 + 1e-9)
    return float(np.trapezoid(f[sel], t[sel]) / (t[sel][-1] - t[sel][0]))


def _integrate(rhs, y0, t_end, n_out, rtol, atol):
    t_eval = np.linspace(0.0, t_end, n_out)
    sol = solve_ivp(rhs, (0.0, t_end), y0, method="DOP853", t_eval=t_eval, rtol=rtol, atol=atol)
    if not sol.success or not np.all(np.isfinite(sol.y)):
        raise RuntimeError(f"rigid-link integration failed at t = {sol.t[-1]:.4g} s: {sol.message}")
    return sol.t, sol.y


def simulate_forced_link(link: RigidLink, F0: float, tau0: float, Omega: float, vartheta: float,
                         periods: int = 160, samples_per_period: int = 64,
                         rtol: float = 1e-10) -> LinkRun:
    """Integrate Eqs. (25)-(27) from rest.

    Parameters
    ----------
    link : RigidLink
    F0 : force amplitude (N). tau0 : torque amplitude (N m). Omega : forcing rate (rad/s).
    vartheta : phase of the torque relative to the force (rad).
    periods : number of forcing periods (>= 2); the transients decay like
        ``exp(-t b_par/m)``, so choose ``periods * 2 pi / Omega`` several times ``m / b_par``.
    samples_per_period : output samples per period (>= 8).

    Returns
    -------
    LinkRun ; ``U`` is the mean of ``u`` over the last period.
    """
    F0, tau0, Omega = _check_forcing(F0, tau0, Omega)
    vartheta = require_range("vartheta", vartheta, -10 * math.pi, 10 * math.pi)
    periods = require_int("periods", periods, 2, 100000)
    samples_per_period = require_int("samples_per_period", samples_per_period, 8, 100000)
    m, inertia, bphi, bp, bq, db = link.m, link.I, link.bphi, link.b_perp, link.b_par, link.delta_b

    def rhs(t, s):
        x, u, y, v, phi, om = s
        return [u, (-bq * u + db * v * phi) / m,
                v, (-bp * v + F0 * math.cos(Omega * t)) / m,
                om, (-bphi * om + tau0 * math.cos(Omega * t + vartheta)) / inertia]

    period = 2 * math.pi / Omega
    scale_v = max(F0 / (m * Omega), 1e-30)
    scale_phi = max(tau0 / (inertia * Omega**2), 1e-30)
    atol = rtol * np.array([scale_v / Omega, scale_v * 1e-2, scale_v / Omega, scale_v,
                            scale_phi, scale_phi * Omega]) * 1e-2
    t, s = _integrate(rhs, np.zeros(6), periods * period, periods * samples_per_period + 1, rtol, atol)
    x, u, y, v, phi, om = s
    return LinkRun(t=t, x=x, y=y, phi=phi, u=u, v=v, omega=om, period=period,
                   U=_last_period_mean(t, u, period), extra={})


def simulate_link_in_flow(link: RigidLink, flow: ExternalFlow, periods: int = 160,
                          samples_per_period: int = 64, rtol: float = 1e-10,
                          x0: float = 0.0, average_periods: int | None = None) -> LinkRun:
    """Integrate Eqs. (38)-(40) for a rigid link in the flow of Eq. (34) from rest at ``x0``.

    ``Vavg`` and ``tau_f`` (Eqs. 36-37) are evaluated at the current centre ``x(t)``.
    ``U`` and ``extra["U_eq41"]`` (Eq. 41 with the run's averages of ``v phi`` and
    ``Vavg phi``) are averages over the last ``average_periods`` periods (default: the last
    half of the run).  The rotation of a free link is neutral, so its mean angle creeps
    slowly (a second-order coupling through the x-dependence of the flow) and the run is
    never exactly periodic: over a window of n periods the two differ by
    ``m (u_end - u_start) / (n T b_par)``, which a longer window shrinks as 1/n.
    ``extra`` also holds ``Vavg`` (m/s) and ``tauf`` (N m) at the samples and
    ``inertia_term`` (m/s), that difference.
    """
    if not isinstance(flow, ExternalFlow):
        raise ParameterError(f"flow must be an ExternalFlow, got {type(flow).__name__}")
    periods = require_int("periods", periods, 2, 100000)
    if average_periods is None:
        average_periods = max(1, periods // 2)
    average_periods = require_int("average_periods", average_periods, 1, periods)
    samples_per_period = require_int("samples_per_period", samples_per_period, 8, 100000)
    m, inertia, bphi, bp, bq, db = link.m, link.I, link.bphi, link.b_perp, link.b_par, link.delta_b
    h = link.L
    bp_arr = np.array([bp])

    def terms(x, t):
        vavg, _, tauf, _ = flow.link_terms(np.array([x]), t, h, bp_arr)
        return float(vavg[0]), float(tauf[0])

    def rhs(t, s):
        x, u, y, v, phi, om = s
        vavg, tauf = terms(x, t)
        return [u, (-bq * u + db * v * phi - db * vavg * phi) / m,
                v, (-bp * v + bp * vavg) / m,
                om, (-bphi * om + tauf) / inertia]

    period = 1.0 / flow.f
    vs = max(flow.A_f, 1e-30)
    atol = rtol * np.array([vs * period, vs * 1e-2, vs * period, vs, 1e-3, 1e-3 / period]) * 1e-2
    y0 = np.array([x0, 0, 0, 0, 0, 0], dtype=float)
    t, s = _integrate(rhs, y0, periods * period, periods * samples_per_period + 1, rtol, atol)
    x, u, y, v, phi, om = s
    vt = np.array([terms(xi, ti) for xi, ti in zip(x, t, strict=True)])
    vavg, tauf = vt[:, 0], vt[:, 1]
    win = average_periods * period
    u_41 = db / bq * (_last_period_mean(t, v * phi, win) - _last_period_mean(t, vavg * phi, win))
    i0 = int(np.searchsorted(t, t[-1] - win * (1 + 1e-9)))
    inertia_term = m * (u[-1] - u[i0]) / (win * bq)
    return LinkRun(t=t, x=x, y=y, phi=phi, u=u, v=v, omega=om, period=period,
                   U=_last_period_mean(t, u, win),
                   extra={"Vavg": vavg, "tauf": tauf, "U_eq41": u_41,
                          "inertia_term": inertia_term})


def flow_link_prediction(link: RigidLink, flow: ExternalFlow) -> float:
    """Eq. (41) with the analytic steady responses of Eqs. (39)-(40) at a fixed centre (m/s).

    With ``theta = k x - 2 pi f t`` frozen in x, ``Vavg = A_f S sin(theta)`` and
    ``tau_f = b_perp A_f Q cos(theta)`` (``S``, ``Q`` the Eq. 36/37 factors); as phasors of
    ``e^{i Omega t}``: ``V = i A_f S``, ``T = b_perp A_f Q``, ``v = b_perp V/(b_perp + i m Omega)``,
    ``phi = T / (-I Omega^2 + i b_phi Omega)``, and
    ``U = (Delta_b/b_par) Re((v - V) conj(phi)) / 2``.  Exact for the linear responses; the
    simulation differs by the slow drift of x (a Doppler shift of order U k / Omega).
    """
    if not isinstance(flow, ExternalFlow):
        raise ParameterError(f"flow must be an ExternalFlow, got {type(flow).__name__}")
    om = flow.omega
    s_fac = flow.sinc_factor(link.L)
    q_fac = flow.moment_factor(link.L)
    vhat_f = 1j * flow.A_f * s_fac
    that = link.b_perp * flow.A_f * q_fac
    vhat = link.b_perp * vhat_f / (link.b_perp + 1j * link.m * om)
    phihat = that / (-link.I * om**2 + 1j * link.bphi * om)
    return float(link.delta_b / link.b_par * 0.5 * np.real((vhat - vhat_f) * np.conj(phihat)))


@dataclass
class FlexibleFlowRun:
    """The flexible chain in the external flow (Eqs. 42-45).

    Attributes
    ----------
    result : the :class:`reduced_model.simulate.ChainResult` (leading-order model).
    U : mean COM x-velocity over the last flow period (m/s, +x).
    U_eq45 : Eq. (45) from the run's last-period averages of ``v_i phi_i`` and
        ``Vavg_i phi_i`` (m/s).
    inertia_term : ``sum_i m_i (u_i(end) - u_i(start)) / (T sum_i b_par,i)`` over that
        period (m/s); ``U_eq45 - inertia_term`` equals ``U`` up to quadrature.
    """

    result: object
    U: float
    U_eq45: float
    inertia_term: float


def flexible_body_in_flow(params, flow: ExternalFlow, periods: float = 10,
                          samples_per_period: int = 64, rtol: float = 1e-6,
                          progress: bool = False) -> FlexibleFlowRun:
    """Passive flexible chain in the flow of Eq. (34): leading-order Eqs. (42)-(44), Eq. (45).

    Parameters
    ----------
    params : ChainParams with ``drag="lighthill"``; its ``f`` is replaced by ``flow.f`` (the
        run is sampled in flow periods) and no muscle acts (``NoActuation``).
    flow : ExternalFlow.
    periods : run length in flow periods (> 1).
    """
    from .actuation import NoActuation
    from .simulate import simulate

    if not isinstance(flow, ExternalFlow):
        raise ParameterError(f"flow must be an ExternalFlow, got {type(flow).__name__}")
    require_range("periods", periods, 1.0, None, lo_open=True)
    p = params.replace(f=flow.f)
    res = simulate(p, model="leading-order", actuation=NoActuation(), periods=periods,
                   external_flow=flow, samples_per_period=samples_per_period, rtol=rtol,
                   progress=progress)
    sl = res.last_period()
    t = res.t[sl]
    bp, bq = p.lighthill_coefficients()
    db = bp - bq
    per = t[-1] - t[0]

    def pmean(a):
        return np.trapezoid(a[sl], t, axis=0) / per

    vphi = pmean(res.v * res.phi)
    vfphi = pmean(res.flow_vavg() * res.phi)
    u_45 = float(np.sum(db * (vphi - vfphi)) / np.sum(bq))
    du = res.u[sl][-1] - res.u[sl][0]
    inertia = float(np.sum(p.m * du) / (per * np.sum(bq)))
    return FlexibleFlowRun(result=res, U=res.steady_speed(), U_eq45=u_45, inertia_term=inertia)
