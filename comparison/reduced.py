"""The chain-link model of the eel, actuated by a gait's curvature law (Eq. 55).

The chain body that matches the resolved eel (*our choices*, the paper runs
only the resolved model for the gaits):

* ``L``, ``f`` of the kinematics section (1 m, 1 Hz), ``rho_f`` and ``mu`` of
  the :mod:`ib_solver` case ``eel2d`` (1 kg/m^3, 0.785/5609 Pa s), so the
  Reynolds number ``Re = rho L^2 f / mu = 7145`` (wave speed) is the resolved
  run's; ``N`` links (40, as in Tables 1-2).
* Link radius ``a_i = max(w(s_i), min_radius L)``: the IBAMR eel half-width
  (:func:`kinematics.body.ibamr_eel_halfwidth`) at the link midpoints
  ``s_i = (i + 1/2) L/N``, floored at the tail tip where ``w -> 0``.
* Drag: Taylor's (Eqs. 7-8) -- the paper's law for ``100 < Re < 10^5``
  (the resolved Re is ~7000; Lighthill's Eq. 9 is for ``Re < 100``);
  ``comparison.reduced.drag: lighthill`` switches to Eq. 9.  Either way the
  chain feels only resistive drag: no added mass, so none of the reactive
  thrust that dominates the resolved flow at this Re.
* Mass: neutrally buoyant like the IB eel. The chain's links are 3D
  cylinders (``m_i = rho_body pi a_i^2 h``) while the resolved body is 2D
  (mass ``rho 2 w`` per unit length and span), so ``rho_body`` is chosen
  to give the chain the 2D eel's total mass (per unit span):
  ``rho_body = rho_f sum(2 a_i) / sum(pi a_i^2)``.
* Stiffness: a uniform ``EJ`` (``E_i = EJ / J_i``, ``J_i = pi a_i^4/4``) large
  enough that the body follows kappa -- checked after the run as
  ``rms(kappa - kappa_target) / rms(kappa_target)`` over the last period,
  which must stay below ``max_kappa_error``; damping ``delta_i = EJ t_d``.

Steady speed (``comparison.reduced.periodic``, default on, PM model): after the march,
the relative periodic orbit of the chain (:func:`reduced_model.periodic.periodic_orbit`,
shooting with a chord Newton iteration) is solved from the march's last state, and
``U_mean``/``V_mean`` are its per-period COM displacement in the march's lab frame (the
heading the start-up left, :meth:`PeriodicResult.U_over_Uw_x
<reduced_model.periodic.PeriodicResult.U_over_Uw_x>`), so they are the marched
quantities without the march's settling error; ``U_mean_march``/``V_mean_march`` keep the
marched ones.  An orbit that does not converge or is unstable is not used: the marched
values stay, ``U_method`` is ``"march"`` and ``periodic_fallback`` True (a warning is
logged).  The time series (Fig. 10) and ``alpha_run``, ``U_eq24``, ``kappa_error`` are
always the march's.

Outputs per gait: the COM velocity ``U = -u_com/(L f)`` (positive head-first:
the chain swims toward -x, :mod:`reduced_model.simulate`), ``V = v_com/(L f)``
against ``t f``; the mean speed over the last period
(:meth:`ChainResult.U_over_Uw`); ``alpha_run = -sum<v_i phi_i>/(N L f)`` of
the chain's own motion (Eq. 24's numerator, lab frame); and the Eq. 24
estimate ``U_24 = sum(db_i <v_i phi_i>) / sum(b_par,i)`` with Lighthill's
coefficients (Eq. 9) of the same links -- Taylor's law has no linear
coefficients, so this estimate borrows Lighthill's anisotropy (our choice).
"""

from __future__ import annotations

import dataclasses
import logging

import numpy as np

from kinematics.body import ibamr_eel_halfwidth
from kinematics.curvature_law import Gait
from reduced_model.actuation import CurvatureLawActuation
from reduced_model.params import ChainParams
from reduced_model.periodic import PeriodicSettings, periodic_orbit
from reduced_model.simulate import SimulationError
from reduced_model.sweeps import settle

from .config import ReducedSettings

log = logging.getLogger("comparison")


def eel_fluid() -> tuple[float, float]:
    """(rho, mu) of the resolved eel case (kg/m^3, Pa s)."""
    from ib_solver.run.cases import get_case

    fl = get_case("eel2d")["fluid"]
    return float(fl["rho"]), float(fl["mu"])


def eel_chain(settings: ReducedSettings, L: float = 1.0, f: float = 1.0) -> ChainParams:
    """The chain-link body matched to the 2D IBAMR eel (see the module docstring)."""
    rho, mu = eel_fluid()
    n = settings.N
    s = (np.arange(n) + 0.5) * L / n
    a = np.maximum(ibamr_eel_halfwidth(s, L), settings.min_radius * L)
    rho_body = rho * np.sum(2.0 * a) / np.sum(np.pi * a**2)
    J = np.pi * a**4 / 4.0
    E = settings.EJ / J
    delta = settings.EJ * settings.damping_time
    return ChainParams(N=n, L=L, radius=a, E=E, delta=delta, K=settings.K, rho_body=rho_body,
                       rho_f=rho, mu=mu, f=f, drag=settings.drag, C_N=settings.C_N)


def kappa_error(result, actuation) -> float:
    """rms(kappa - kappa_target)/rms(kappa_target) over the last period (joints, Eq. 6)."""
    p = result.params
    sl = result.last_period()
    kap = np.diff(result.phi[sl], axis=1) / p.h
    target = np.array([actuation.kappa(p, t) for t in result.t[sl]])
    return float(np.sqrt(np.mean((kap - target) ** 2) / np.mean(target**2)))


def run_reduced(gait: Gait, settings: ReducedSettings, L: float = 1.0, f: float = 1.0,
                progress: bool = True, params: ChainParams | None = None) -> dict:
    """Simulate the matched chain with ``gait``; time series and scalars.

    ``params`` is the chain (default :func:`eel_chain` of ``settings``); another chain, for
    example one with the 2D body's mass (:mod:`comparison.predictors`), is run with the same
    settling, periodic-orbit and curvature checks.

    Returns
    -------
    dict with arrays ``t`` (s), ``tf`` (t f), ``U``, ``V`` (COM velocities over
    L f, (n_t,), from rest to the end of the run), and scalars ``U_mean``
    (last-period mean of U), ``V_mean``, ``alpha_run``, ``U_eq24``,
    ``kappa_error`` (all of the last period), ``periods_run``, ``settle_change``
    (last per-period change of U/(L f)), ``settled``, ``wall_s``.  The run goes
    on past ``settings.periods`` until the speed settles
    (:func:`reduced_model.sweeps.settle` with ``settings.tol``,
    ``settings.max_periods``): with Taylor drag the chain takes tens of periods
    to reach its swimming speed.  With ``settings.periodic`` (module docstring)
    ``U_mean``, ``V_mean`` come from the periodic orbit when it converged and is
    stable; always recorded: ``U_method`` (``"periodic"`` or ``"march"``),
    ``U_mean_march``, ``V_mean_march``, ``periodic_fallback`` (an attempted orbit
    was rejected) and, when an orbit was attempted, ``periodic_converged``,
    ``periodic_residual`` (relative periodicity residual), ``periodic_iterations``,
    ``periodic_periods`` (one-period maps integrated), ``max_multiplier`` (largest
    Floquet |multiplier|), ``floquet_multipliers`` (the 8 largest, complex),
    ``U_periodic`` (speed along the swimming direction, ``|d| f / U_w``),
    ``periodic_rotation`` (heading change per period, rad), ``periodic_wall_s``.

    Raises
    ------
    SimulationError : when the body does not follow kappa within ``max_kappa_error``.
    """
    params = eel_chain(settings, L, f) if params is None else params
    act = CurvatureLawActuation(gait, ramp=True)
    pieces, total, change, settled = settle(
        params, act, settings.periods, settings.samples_per_period, settings.rtol,
        settings.max_periods, settings.tol, model=settings.model, progress=progress)
    res = pieces[-1]
    if not settled:
        log.warning("gait %s: chain speed not settled after %g periods (last per-period "
                    "change %.3g L f); raise comparison.reduced.max_periods", gait.params,
                    total, change)
    # one time series over all pieces (a piece starts at its predecessor's last state; its
    # clock is the forcing's, whole periods removed: settle)
    t_all, u_all, v_all, t0 = [], [], [], 0.0
    for k, pc in enumerate(pieces):
        sl = slice(0 if k == 0 else 1, None)
        t_all.append(pc.t[sl] - pc.t[0] + t0)
        u_all.append(pc.com_u[sl])
        v_all.append(pc.com_v[sl])
        t0 += pc.t[-1] - pc.t[0]
    t_all, u_all, v_all = (np.concatenate(x) for x in (t_all, u_all, v_all))
    err = kappa_error(res, res.actuation)
    if not err <= settings.max_kappa_error:
        raise SimulationError(
            f"the chain does not follow kappa: rms error {err:.3g} > comparison.reduced."
            f"max_kappa_error = {settings.max_kappa_error} (raise comparison.reduced.EJ)")
    Uw = params.U_w
    light = params.replace(drag="lighthill")
    U24 = dataclasses.replace(res, params=light).alpha_eq24()
    U_march = float(res.U_over_Uw())
    V_march = float(res.steady_lateral_speed() / Uw)
    out = {
        "t": t_all, "tf": t_all * f, "U": -u_all / Uw, "V": v_all / Uw,
        "periods_run": float(total), "settle_change": float(change), "settled": settled,
        "U_mean": U_march, "V_mean": V_march, "U_mean_march": U_march,
        "V_mean_march": V_march, "U_method": "march", "periodic_fallback": False,
        "alpha_run": float(-res.alpha() / Uw), "U_eq24": float(-U24 / Uw),
        "kappa_error": err,
        "wall_s": float(sum(pc.stats.get("wall_s", np.nan) for pc in pieces)),
        "rho_body": float(params.rho_body), "EJ": float(settings.EJ), "N": int(params.N),
    }
    if settings.periodic and settings.model == "pm":
        out.update(periodic_speed(params, act, settings, pieces, gait))
    return out


def periodic_speed(params: ChainParams, act, settings: ReducedSettings, pieces, gait) -> dict:
    """The periodic-orbit entries of :func:`run_reduced` (its docstring).

    The solve starts from the march's last state when that state is at phase 0 of the
    actuation (the march ended after a whole number of periods), from
    :class:`~reduced_model.periodic.PeriodicSettings`' warm-up march otherwise; its
    tolerance is ``max(3e-5, 30 rtol)`` (above the noise of the one-period map) and the
    one-period map runs at ``settings.rtol``.
    """
    res = pieces[-1]
    periods_end = float(res.t[-1]) * params.f    # the forcing's clock at the march's end
    at_phase0 = abs(periods_end - round(periods_end)) <= 1e-9 * max(1.0, periods_end)
    # escape_periods=0: the solve starts from the end of a march that settled already, so
    # the solver's own longer march from rest for an unstable orbit would repeat it
    st = PeriodicSettings(rtol=settings.rtol, tol=max(3e-5, 30.0 * settings.rtol),
                          escape_periods=0)
    pr = periodic_orbit(params, act, st, initial=res.state(-1) if at_phase0 else None)
    # the march's frame: mean heading at the start of its last period
    k0 = res.last_period().start
    w = params.m / params.m.sum()
    heading = float(res.phi[k0] @ w)
    c, s_ = np.cos(heading), np.sin(heading)
    dy = s_ * pr.displacement[0] + c * pr.displacement[1]
    info = {"periodic_converged": bool(pr.converged), "periodic_residual": float(pr.residual),
            "periodic_iterations": int(pr.iterations), "periodic_periods": int(pr.n_periods),
            "max_multiplier": float(pr.max_multiplier),
            "floquet_multipliers": np.asarray(pr.multipliers[:8], complex),
            "U_periodic": float(pr.U_over_Uw), "periodic_rotation": float(pr.rotation),
            "periodic_wall_s": float(pr.wall_s)}
    if pr.converged and pr.stable:
        info.update(U_mean=pr.U_over_Uw_x(heading), V_mean=float(dy * params.f / params.U_w),
                    U_method="periodic", periodic_fallback=False)
    else:
        log.warning("gait %s: periodic orbit not used (converged=%s, residual %.3g, "
                    "|mu|max %.4g); U_mean from the march", getattr(gait, "params", gait),
                    pr.converged, pr.residual, pr.max_multiplier)
        info.update(U_method="march", periodic_fallback=True)
    return info
