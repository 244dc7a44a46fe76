"""Parameter sweeps of the nonlinear PM chain (Bhalla et al. 2013, Figs. 9 and 12).

* :func:`frequency_sweep` -- wave efficiency ``U/(L f)`` against the forcing frequency
  (Fig. 9; Table 1 body, PM model, Taylor drag, travelling wave of Eq. 11, B = 2.5 cm),
  with the body shapes of the last period kept for the insets.
* :func:`stiffness_sweep` -- ``U/(L f)`` and ``alpha`` against Young's modulus E
  (Fig. 12a with the travelling wave, Fig. 12b with the kinematics observed at the
  optimum of 12a fed back as the preferred curvature, :class:`FourierCurvature`).

Conventions: the chain swims toward -x (the wave runs head to tail, toward +x), so
``U/(L f)`` is :meth:`ChainResult.U_over_Uw` (positive head-first) and we report
``alpha`` *normalised and signed the same way*:
``alpha_hat = -sum_i <v_i phi_i> / (N L f)`` (dimensionless; positive when, by Eq. 24, it
drives head-first swimming).  ``alpha`` in m/s (signed +x, as :meth:`ChainResult.alpha`)
is kept in the data too.  Averages are over the last simulated period.

Observed kinematics (Fig. 12b, *our* reading of "the deformation kinematics at the optimal
condition were noted"): the joint curvatures ``(phi_{j+1} - phi_j)/h`` over the last period
of the optimal run, Fourier-fitted in time with harmonics ``0 .. n_harmonics`` of f, are
the preferred curvature ``kappa_j(t)`` of the new runs (with the smooth start of
:class:`~reduced_model.actuation.TravellingWave`).

What Fig. 12b shows in this model (issue 28; :func:`follow_difference`, Table 1 body,
N = 40, periodic orbits): the stiffest body (1e7 Pa) follows the fitted curvature to
0.24 % and repeats the run it was fitted on (the travelling wave at 1e5 Pa): joint
curvatures within 0.32 % of max|kappa|, body-frame midline within 0.065 % of L,
U/(L f) 0.4168 against 0.4155 (5 harmonics; 0.4163 with 10).  The damping of Eq. 6
acts on the absolute curvature rate, as printed; at 1e7 Pa it is 1e-3 of the stiffness
term at f, so the stiff limit does not depend on it.  The maximum of (b) at 1e5 Pa
(0.506) is not a failure to follow: the flexible body changes the prescribed curvature
again (max|kappa| 35.1 against 29.1 1/m, 32 % different), into kinematics that swim at
0.508 when prescribed in turn to a stiff body.  The paper's plateau needs the kinematics
observed at the optimum of (a) to be the fastest this body can be given; here they are
not, so (b) levels off at the source run's speed above a maximum, as (a) does.

Points run serially by default; ``workers > 1`` splits them into that many contiguous
runs, one per process (measured in ``benchmarks/bench_sweep_parallel.py``).

Steady state (issue 30): ``method="march"`` marches each point from rest until its
per-period speed settles (:func:`settle`).  ``method="periodic"`` (the figures' default,
``reduced_model.analyses``) solves for the relative periodic orbit directly
(:mod:`reduced_model.periodic`: a short march, shooting with a chord Newton iteration on
the monodromy, the translation/rotation gauge removed), falls back to marching for a
point that does not converge or whose orbit is unstable (flagged, never silently
accepted), and the sweep result carries each point's convergence (residual, iterations,
method used), its rotation per period and its Floquet multipliers
(:attr:`SweepResult.periodic`); the averages are then those of one period marched from
the orbit, turned to swim along -x (:func:`settle`).  A point can start from its
neighbour's orbit and chord matrix (``WARM_START``; off: measured on Fig. 9 it took 5-8
Newton iterations against 2-3 from a 6-period march from rest, the frequencies being
far apart).  Measured in ``benchmarks/bench_reduced_periodic.py``.
"""

from __future__ import annotations

from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from undulate_shared.validation import ParameterError, require_int, require_positive

from .actuation import TravellingWave, smooth_ramp
from .params import ChainParams

__all__ = [
    "FourierCurvature",
    "SweepResult",
    "body_frame_shapes",
    "fit_observed_curvature",
    "follow_difference",
    "frequency_sweep",
    "run_point",
    "stiffness_sweep",
]


@dataclass(frozen=True)
class FourierCurvature:
    """Preferred curvature given by its Fourier series in time.

    ``kappa_j(t) = Re(sum_n c[j, n] exp(i 2 pi n f t))`` with ``f = params.f``, times the
    smooth start ``r(f t)`` of :func:`~reduced_model.actuation.smooth_ramp` if ``ramp``.

    Attributes
    ----------
    coeffs : (N-1, n_harmonics + 1) complex (1/m); column 0 is the mean, columns n >= 1
        are twice the one-sided FFT amplitude.
    ramp : smooth start over the first period.
    """

    coeffs: np.ndarray
    ramp: bool = True

    def __post_init__(self) -> None:
        c = np.asarray(self.coeffs, dtype=complex)
        if c.ndim != 2 or c.shape[1] < 1 or not np.all(np.isfinite(c)):
            raise ParameterError("coeffs must be a finite (N-1, n_harmonics+1) array")
        c.setflags(write=False)
        object.__setattr__(self, "coeffs", c)

    def kappa_steady(self, params: ChainParams, t: float) -> np.ndarray:
        """(N-1,) joint curvatures without the ramp (1/m)."""
        if self.coeffs.shape[0] != params.N - 1:
            raise ParameterError(
                f"coeffs has {self.coeffs.shape[0]} joints, the chain has {params.N - 1}")
        n = np.arange(self.coeffs.shape[1])
        return np.real(self.coeffs @ np.exp(2j * np.pi * n * params.f * t))

    def kappa(self, params: ChainParams, t: float) -> np.ndarray:
        """(N-1,) joint curvatures at time t (1/m)."""
        k = self.kappa_steady(params, t)
        return k * smooth_ramp(params.f * t) if self.ramp else k

    def describe(self) -> dict[str, Any]:
        return {"kind": "fourier_curvature", "n_harmonics": self.coeffs.shape[1] - 1,
                "ramp": self.ramp}


def fit_observed_curvature(result, n_harmonics: int = 5) -> np.ndarray:
    """Fourier coefficients of the joint curvatures over the last period of a run.

    Parameters
    ----------
    result : ChainResult (its last period is sampled uniformly, ``samples_per_period``).
    n_harmonics : highest harmonic kept (>= 1, < samples_per_period / 2).

    Returns
    -------
    coeffs : (N-1, n_harmonics + 1) complex (1/m), for :class:`FourierCurvature`.
    """
    sl = result.last_period()
    n_s = result.samples_per_period
    n_harmonics = require_int("n_harmonics", n_harmonics, 1, n_s // 2 - 1)
    h = result.params.h
    kap = (np.diff(result.phi[sl][:-1], axis=1) / h)  # (n_s, N-1), one period, periodic
    # sample k of the last period is at t = t0 + k/(f n_s); shift the phase to absolute time
    t0 = result.t[sl][0]
    spec = np.fft.rfft(kap, axis=0) / n_s  # (n_s//2+1, N-1)
    c = np.empty((kap.shape[1], n_harmonics + 1), complex)
    c[:, 0] = spec[0].real
    n = np.arange(1, n_harmonics + 1)
    phase = np.exp(-2j * np.pi * n * result.params.f * t0)
    c[:, 1:] = (2 * spec[1:n_harmonics + 1].T) * phase
    return c


def body_frame_shapes(result, n_snap: int = 8) -> np.ndarray:
    """Body shapes at ``n_snap`` instants of the last period, in the body frame.

    Link centres minus the COM, rotated by minus the mass-weighted mean link angle.

    Returns
    -------
    shapes : (n_snap, N, 2) (m): columns (axial, lateral).
    """
    n_snap = require_int("n_snap", n_snap, 1, result.samples_per_period)
    sl = result.last_period()
    idx = np.arange(sl.start, sl.stop - 1)[:: max(1, result.samples_per_period // n_snap)][:n_snap]
    w = result.params.m / result.params.m.sum()
    out = np.empty((idx.size, result.params.N, 2))
    for k, i in enumerate(idx):
        xc = result.x[i] - result.x[i] @ w
        yc = result.y[i] - result.y[i] @ w
        th = result.phi[i] @ w
        c, s = np.cos(th), np.sin(th)
        out[k, :, 0] = c * xc + s * yc
        out[k, :, 1] = -s * xc + c * yc
    return out


def follow_difference(result, reference) -> dict[str, float]:
    """How closely a run repeats the kinematics of a reference run over one period.

    Compares the last periods of the two runs sample by sample, after shifting
    ``result``'s period by whole samples to the phase of ``reference``'s (both runs need
    the same ``f``, ``N``, ``L`` and ``samples_per_period``; the actuations are periodic in
    absolute time, e.g. a :class:`FourierCurvature` fitted from ``reference`` by
    :func:`fit_observed_curvature`).  Used for Fig. 12(b): does a stiff body actuated
    with the observed curvature move as the body it was observed on?

    Returns
    -------
    dict with ``kappa_max_rel`` and ``kappa_rms_rel`` (joint curvature
    ``(phi_{j+1} - phi_j)/h``: max and rms of the difference over ``max|kappa_ref|`` and
    the rms of ``kappa_ref``), ``angle_max_rad`` (link angles relative to the
    mass-weighted mean angle), ``lateral_max_over_L`` and ``lateral_rms_over_L`` (the
    lateral coordinate of :func:`body_frame_shapes` at every sample, over L),
    ``U_over_Uw``, ``U_over_Uw_ref`` and ``speed_rel`` (relative speed difference).
    """
    p, q = result.params, reference.params
    n_s = result.samples_per_period
    if (p.N, p.L, p.f, n_s) != (q.N, q.L, q.f, reference.samples_per_period):
        raise ParameterError("result and reference must share N, L, f and samples_per_period")
    shift = (reference.t[reference.last_period()][0] - result.t[result.last_period()][0]) * p.f
    k = int(round(shift * n_s)) % n_s
    if abs(shift * n_s - round(shift * n_s)) > 1e-6:
        raise ParameterError("the two last periods start at phases that differ by a "
                             "fraction of a sample")
    w = p.m / p.m.sum()

    def one(res, roll):
        phi = np.roll(res.phi[res.last_period()][:-1], -roll, axis=0)
        kap = np.diff(phi, axis=1) / res.params.h
        rel = phi - (phi @ w)[:, None]
        lat = np.roll(body_frame_shapes(res, n_s)[..., 1], -roll, axis=0)
        return kap, rel, lat

    ka, ra, la = one(reference, 0)
    kb, rb, lb = one(result, k)
    u, u_ref = float(result.U_over_Uw()), float(reference.U_over_Uw())
    return {"kappa_max_rel": float(np.abs(kb - ka).max() / np.abs(ka).max()),
            "kappa_rms_rel": float(np.sqrt(np.mean((kb - ka) ** 2) / np.mean(ka**2))),
            "angle_max_rad": float(np.abs(rb - ra).max()),
            "lateral_max_over_L": float(np.abs(lb - la).max() / p.L),
            "lateral_rms_over_L": float(np.sqrt(np.mean((lb - la) ** 2)) / p.L),
            "U_over_Uw": u, "U_over_Uw_ref": u_ref,
            "speed_rel": float(abs(u - u_ref) / abs(u_ref))}


@dataclass
class SweepResult:
    """One sweep of the PM chain.

    Attributes
    ----------
    name : the swept field (``"f"`` or ``"E"``). values : (n,) its values (Hz or Pa).
    U_over_Uw : (n,) U/(L f), positive head-first.  alpha : (n,) sum<v phi>/N (m/s, +x).
    alpha_hat : (n,) ``-alpha / (L f)`` (dimensionless).
    shapes : (n, n_snap, N, 2) last-period body shapes in the body frame (m).
    wall_s : (n,) wall time of each point (s).
    periods_run : (n,) periods simulated per point.
    last_change : (n,) |change of the per-period U/(L f)| over the last period (marching), or
        for a converged periodic solve |U/(L f) of the verification period - the orbit's|.
    meta : settings.
    method : ``"march"`` or ``"periodic"`` (:func:`settle`).
    periodic : (n,) per-point :meth:`PeriodicResult.summary
        <reduced_model.periodic.PeriodicResult.summary>` dicts (``converged``,
        ``residual``, ``iterations``, ``wall_s``, ``U_over_Uw``, ``rotation_rad``,
        ``max_multiplier``, ...) plus ``fallback`` (marched instead) and ``multipliers``
        (the 8 largest Floquet multipliers); empty for ``method="march"``.
    """

    name: str
    values: np.ndarray
    U_over_Uw: np.ndarray
    alpha: np.ndarray
    alpha_hat: np.ndarray
    shapes: np.ndarray
    wall_s: np.ndarray
    periods_run: np.ndarray
    last_change: np.ndarray
    meta: dict = field(default_factory=dict)
    method: str = "march"
    periodic: list = field(default_factory=list)

    @property
    def periodic_converged(self) -> np.ndarray:
        """(n,) bool: the point is a converged periodic orbit (False: marched)."""
        if not self.periodic:
            return np.zeros(self.values.size, bool)
        return np.array([bool(d.get("converged")) and not d.get("fallback")
                         for d in self.periodic])

    @property
    def settled(self) -> np.ndarray:
        """(n,) bool: the last per-period change met the tolerance of the sweep, or the
        periodic solve converged (no fallback)."""
        tol = self.meta.get("tol", 1e-3)
        ok = self.last_change <= tol * np.maximum(np.abs(self.U_over_Uw), 1e-3)
        return ok | self.periodic_converged

    @property
    def max_multiplier(self) -> np.ndarray:
        """(n,) largest |Floquet multiplier| per point (NaN without a periodic solve)."""
        if not self.periodic:
            return np.full(self.values.size, np.nan)
        return np.array([float(d.get("max_multiplier", np.nan)) for d in self.periodic])

    @property
    def i_peak(self) -> int:
        """Index of the largest U/(L f)."""
        return int(np.argmax(self.U_over_Uw))

    @property
    def peak(self) -> tuple[float, float]:
        """(value, U/(L f)) at the peak."""
        i = self.i_peak
        return float(self.values[i]), float(self.U_over_Uw[i])


def _period_speeds(res) -> np.ndarray:
    """U/(L f) of every full period of a run (head-first positive)."""
    n = res.samples_per_period
    xc = res.com_x[::n]
    return -np.diff(xc) * res.params.f / res.params.U_w


METHODS = ("march", "periodic")


def settle(params: ChainParams, actuation, periods: float, samples_per_period: int,
           rtol: float, max_periods: float | None = None, tol: float = 1e-3, chunk: int = 4,
           model: str = "pm", progress: bool = False, method: str = "march",
           periodic=None, warm=None):
    """Simulate from rest until the per-period speed settles, or solve for the periodic state.

    ``method="periodic"`` (PM model only): :func:`~reduced_model.periodic.periodic_orbit`
    with the settings ``periodic`` (a :class:`~reduced_model.periodic.PeriodicSettings`,
    ``None``: defaults).  If it converges, the returned run is one period marched from the
    orbit's state, rotated so that the swimmer advances along -x (the convention of
    :meth:`ChainResult.U_over_Uw`; a march from rest keeps the heading its start-up left,
    e.g. 4 deg at 10 Hz, and measures cos(4 deg) of the forward speed), with
    ``samples_per_period`` samples at ``rtol``; its ``stats["periodic"]`` holds the
    :class:`~reduced_model.periodic.PeriodicResult`; the "periods run" are the solve's cost
    in periods (:attr:`PeriodicResult.periods_equivalent` plus the recorded one; the
    monodromies not counted) and the "last change" is
    ``|U/(L f)|`` of that period minus the orbit's.  If the solve does not converge the
    point is *not* accepted: a warning is logged, the point is marched as below
    (``method="march"``), and the last piece carries the failed attempt in
    ``stats["periodic"]`` with ``stats["periodic_fallback"] = True``.  An orbit that
    converged but is unstable (:attr:`PeriodicResult.stable
    <reduced_model.periodic.PeriodicResult.stable>` False, after the solver's own retry)
    is not the state a march reaches and falls back the same way.  ``warm``: optional
    :attr:`PeriodicResult <reduced_model.periodic.PeriodicResult>` of a neighbouring
    point (same N) whose orbit (velocities scaled by the frequency ratio) and chord
    matrix start the solve; if that solve fails it is repeated from rest before falling
    back.

    Runs ``periods`` periods from rest (with the actuation's smooth start), then, while the
    per-period U/(L f) of the last two periods differ by more than
    ``tol * max(|U/(L f)|, 1e-3)`` and fewer than ``max_periods`` periods have run, continues
    ``chunk`` periods at a time from the last state, at the phase of the forcing it was
    reached at (the actuation without its ramp, which is periodic: a piece's clock starts
    at the time reached less its whole periods, 0 after a whole number of periods, half a
    period after ``periods = 6.5``). ``max_periods=None`` means ``periods`` (no continuation).

    Returns
    -------
    (results, periods run, last per-period change, settled): ``results`` is the list of
    :class:`~reduced_model.simulate.ChainResult` pieces in order (piece ``k >= 1`` starts
    ``periods + chunk (k - 1)`` periods after the first, at its predecessor's last state;
    its clock is that time less whole periods, so ``t - t[0]`` is the time since its start);
    ``settled`` is whether the last change met the tolerance.
    """
    import dataclasses

    from undulate_shared.validation import require_choice

    from .simulate import simulate

    require_choice("method", method, METHODS)
    if method == "periodic":
        if model != "pm":
            raise ParameterError(f"method='periodic' needs model='pm', got {model!r}")
        pr, out = _settle_periodic(params, actuation, samples_per_period, rtol, periodic, warm)
        if out is not None:
            return out
        pieces, total, change, ok = settle(params, actuation, periods, samples_per_period,
                                           rtol, max_periods, tol, chunk, model, progress)
        pieces[-1].stats["periodic"] = pr
        pieces[-1].stats["periodic_fallback"] = True
        return pieces, total + pr.periods_equivalent, change, ok

    res = simulate(params, model=model, actuation=actuation, periods=periods,
                   samples_per_period=samples_per_period, rtol=rtol, progress=progress)
    pieces = [res]
    total = float(periods)
    max_periods = total if max_periods is None else float(max_periods)
    steady_act = (dataclasses.replace(actuation, ramp=False)
                  if dataclasses.is_dataclass(actuation) and hasattr(actuation, "ramp") else actuation)
    us = _period_speeds(res)
    change = float(abs(us[-1] - us[-2])) if us.size > 1 else float("inf")
    def unsettled():
        return change > tol * max(abs(us[-1]), 1e-3)

    while unsettled() and total + chunk <= max_periods:
        # the forcing's phase at the last state: whole samples past the last whole period
        # (0 after whole periods, so such a continuation is the restart at t = 0 it always was)
        k = int(round(res.t[-1] * params.f * samples_per_period)) % samples_per_period
        res = simulate(params, model=model, actuation=steady_act, periods=chunk,
                       samples_per_period=samples_per_period, rtol=rtol, initial=res.state(-1),
                       progress=progress, t0=k / (params.f * samples_per_period))
        pieces.append(res)
        total += chunk
        prev = us[-1]
        us = _period_speeds(res)
        change = float(abs(us[-1] - (us[-2] if us.size > 1 else prev)))
    return pieces, total, change, not unsettled()


def _warm_guess(warm, params: ChainParams):
    """(initial state, chord matrix) for a solve started from a neighbouring orbit."""
    if warm is None or not getattr(warm, "converged", False) or warm.params.N != params.N:
        return None, None
    st = warm.state0.copy()
    st[:, 3:] *= params.f / warm.params.f  # same shape, velocities ~ f
    return st, warm.newton


def _settle_periodic(params, actuation, samples_per_period, rtol, settings, warm=None):
    """The periodic branch of :func:`settle`: ``(PeriodicResult, settle's 4-tuple or None)``."""
    import logging

    from .periodic import periodic_orbit, steady_actuation
    from .simulate import simulate

    initial, newton = _warm_guess(warm, params)
    pr = periodic_orbit(params, actuation, settings, initial=initial, newton=newton)
    if initial is not None and not (pr.converged and pr.stable):
        # the neighbour's orbit was a poor start: solve again from rest
        cost = pr
        pr = periodic_orbit(params, actuation, settings)
        pr.wall_s += cost.wall_s
        pr.n_periods += cost.n_periods
        pr.n_monodromy += cost.n_monodromy
        pr.krylov_periods += cost.krylov_periods
        pr.iterations += cost.iterations
        pr.history = cost.history + pr.history
    pr.warm_started = initial is not None
    if not pr.converged or not pr.stable:
        logging.getLogger(__name__).warning(
            "periodic solve not accepted (converged=%s, residual %.3g after %d iterations, "
            "|mu|max %.4g) at f = %g Hz, E = %g Pa; falling back to marching",
            pr.converged, pr.residual, pr.iterations, pr.max_multiplier, params.f, params.E)
        return pr, None
    # rotate the orbit about the COM so that the swimmer advances along -x
    d = pr.displacement
    psi = float(np.pi - np.arctan2(d[1], d[0]))  # R(psi) d = (-|d|, 0)
    c, s_ = np.cos(psi), np.sin(psi)
    st = pr.state0.copy()
    for a, b in ((0, 1), (3, 4)):
        pa, pb = st[:, a].copy(), st[:, b].copy()
        st[:, a], st[:, b] = c * pa - s_ * pb, s_ * pa + c * pb
    st[:, 2] += psi
    res = simulate(params, model="pm", actuation=steady_actuation(actuation), periods=1,
                   samples_per_period=samples_per_period, rtol=rtol, initial=st)
    res.stats["periodic"] = pr
    res.stats["periodic_fallback"] = False
    change = float(abs(res.U_over_Uw() - pr.U_over_Uw))
    return pr, ([res], pr.periods_equivalent + 1.0, change, True)


def run_point(params: ChainParams, actuation, periods: float, samples_per_period: int,
              rtol: float, n_snap: int, max_periods: float | None = None, tol: float = 1e-3,
              chunk: int = 4, method: str = "march", periodic=None, warm=None):
    """Simulate one PM point until its per-period speed settles, or solve for its periodic
    state (``method="periodic"``, with the marching fallback; :func:`settle`).

    The averages are those of the last period.

    Returns
    -------
    (U/(Lf), alpha (m/s), shapes, wall s, periods run, last per-period change, result);
    ``result.stats["periodic"]`` is the periodic solve (``method="periodic"``).
    ``warm``: a neighbouring point's periodic solve to start from (:func:`settle`).
    """
    import time

    t0 = time.perf_counter()
    pieces, total, change, _ = settle(params, actuation, periods, samples_per_period, rtol,
                                      max_periods, tol, chunk, method=method,
                                      periodic=periodic, warm=warm)
    res = pieces[-1]
    return (res.U_over_Uw(), res.alpha(), body_frame_shapes(res, n_snap),
            time.perf_counter() - t0, total, change, res)


def _periodic_info(res, n_multipliers: int = 8) -> dict:
    """Summary of the periodic solve of a run (empty without one)."""
    pr = res.stats.get("periodic")
    if pr is None:
        return {}
    info = pr.summary()
    info["fallback"] = bool(res.stats.get("periodic_fallback", False))
    info["method_used"] = "march" if info["fallback"] else "periodic"
    info["warm_started"] = bool(getattr(pr, "warm_started", False))
    info["multipliers"] = np.asarray(pr.multipliers[:n_multipliers])
    return info


WARM_START = False  # measured: see _chain_worker


def _chain_worker(jobs, progress: bool = False, desc: str = "sweep"):
    """Points in order; with ``method="periodic"`` each starts from the previous point's
    converged orbit and chord matrix (a warm start, :func:`settle`)."""
    from tqdm import tqdm

    outs, warm = [], None
    for job in tqdm(jobs, disable=(not progress) or None, desc=desc, leave=False):
        out = run_point(*job, warm=warm)
        pr = out[6].stats.get("periodic")
        if WARM_START and pr is not None and pr.converged and pr.stable:
            warm = pr
        outs.append(out[:6] + (_periodic_info(out[6]),))
    return outs


def _sweep(name, base: ChainParams, values, actuation, periods, samples_per_period, rtol,
           n_snap, workers, progress, max_periods=None, tol=1e-3, method="march",
           periodic=None) -> SweepResult:
    from undulate_shared.validation import require_choice

    require_choice("method", method, METHODS)
    values = np.asarray(values, dtype=float)
    if values.ndim != 1 or values.size < 1:
        raise ParameterError(f"{name} values must be a non-empty 1-D list")
    require_positive("periods", periods)
    if periods < 2:
        raise ParameterError(f"periods must be in [2, inf), got {periods!r}")
    workers = require_int("workers", workers, 1, 64)
    if max_periods is not None and max_periods < periods:
        raise ParameterError(f"max_periods must be >= periods ({periods!r}), got {max_periods!r}")
    tol = require_positive("tol", tol)
    params = [base.replace(**{name: float(v)}) for v in values]  # validates every value first
    jobs = [(p, actuation, periods, samples_per_period, rtol, n_snap, max_periods, tol, 4,
             method, periodic) for p in params]
    # contiguous runs of points per worker, so that each point can start from its
    # neighbour's periodic orbit (method="periodic")
    bounds = np.linspace(0, len(jobs), min(workers, len(jobs)) + 1).round().astype(int)
    chains = [jobs[a:b] for a, b in zip(bounds[:-1], bounds[1:], strict=True) if b > a]
    if len(chains) == 1:
        outs = _chain_worker(jobs, progress, f"sweep {name}")
    else:
        with ProcessPoolExecutor(max_workers=len(chains)) as ex:
            outs = [o for chain in ex.map(_chain_worker, chains) for o in chain]
    u = np.array([o[0] for o in outs])
    al = np.array([o[1] for o in outs])
    uw = np.array([p.U_w for p in params])
    if not (np.all(np.isfinite(u)) and np.all(np.isfinite(al))):
        bad = values[~(np.isfinite(u) & np.isfinite(al))]
        raise RuntimeError(f"sweep over {name}: non-finite result at {name} = {bad.tolist()}")
    return SweepResult(name=name, values=values, U_over_Uw=u, alpha=al, alpha_hat=-al / uw,
                       shapes=np.stack([o[2] for o in outs]), wall_s=np.array([o[3] for o in outs]),
                       periods_run=np.array([o[4] for o in outs]),
                       last_change=np.array([o[5] for o in outs]),
                       meta={"periods": periods, "max_periods": max_periods, "tol": tol,
                             "samples_per_period": samples_per_period,
                             "rtol": rtol, "workers": workers, "method": method,
                             "actuation": getattr(actuation, "describe", lambda: {})()},
                       method=method,
                       periodic=[o[6] for o in outs] if method == "periodic" else [])


def frequency_sweep(base: ChainParams, freqs, periods: float = 6, samples_per_period: int = 50,
                    rtol: float = 1e-6, n_snap: int = 8, workers: int = 1,
                    progress: bool = False, max_periods: float | None = None,
                    tol: float = 1e-3, method: str = "march", periodic=None) -> SweepResult:
    """U/(L f) against the forcing frequency f (Fig. 9), travelling wave of amplitude ``base.B``.

    Parameters
    ----------
    base : body (Table 1 for the paper); ``f`` is replaced by each value of ``freqs`` (Hz).
    periods : simulated periods per point (>= 2); the average is over the last one.
    max_periods, tol : continue each point up to ``max_periods`` periods until its
        per-period speed changes by less than ``tol`` (relative), see :func:`run_point`.
    method, periodic : ``"periodic"`` solves for each point's periodic state instead
        (:func:`settle`; ``periodic`` a :class:`~reduced_model.periodic.PeriodicSettings`).
    """
    return _sweep("f", base, freqs, TravellingWave(), periods, samples_per_period, rtol,
                  n_snap, workers, progress, max_periods, tol, method, periodic)


def stiffness_sweep(base: ChainParams, E_values, actuation=None, periods: float = 6,
                    samples_per_period: int = 50, rtol: float = 1e-6, n_snap: int = 8,
                    workers: int = 1, progress: bool = False, max_periods: float | None = None,
                    tol: float = 1e-3, method: str = "march", periodic=None) -> SweepResult:
    """U/(L f) and alpha against Young's modulus E (Pa) (Fig. 12).

    ``actuation`` defaults to the travelling wave (Fig. 12a); pass a
    :class:`FourierCurvature` of the observed optimal kinematics for Fig. 12b.
    ``method``, ``periodic``: as :func:`frequency_sweep`.
    """
    act = TravellingWave() if actuation is None else actuation
    return _sweep("E", base, E_values, act, periods, samples_per_period, rtol, n_snap,
                  workers, progress, max_periods, tol, method, periodic)
