"""Physics summaries of an immersed-body run, written once against its recorded diagnostics.

Recorded every step per body: centre of mass ``X_c`` (m), its velocity ``V``
(m/s), the body angle (rad, 2D: the integrated rigid rotation), the angular
velocity ``omega`` (rad/s) and the hydrodynamic force ``F_h`` and torque
``T_h`` exerted by the fluid on the body (inertia minus constraint, see
:mod:`ib_solver.ib.integrator`).  Every ``field_every`` steps: the maximum
discrete divergence ``max |D u|`` (1/s), kinetic energy and enstrophy (from
the fluid solver's definitions).

``div_max`` is measured on ``u^{n+1} = u* + S dU``, the velocity after the
constraint correction.  The fluid solve leaves ``u*`` divergence-free to
round-off, but the spread correction ``S dU`` is not discretely solenoidal,
so with the default ``ib.projection = false`` ``div_max`` is O(1) near a
deforming body and does not fall with the grid (eel, G1: median 1.7, 1.7 and
2.4 1/s at 32, 64 and 128 cells per L, while ``max |D u*|`` stays below
1e-13); the next step's fluid solve removes it.  With ``ib.projection =
true`` it is round-off.  See ``VALIDATION.md`` for what the projection does to
the swimming speed.

Coefficients (2D forces are per unit span):

* 2D: ``C_d = F_x / (rho U^2 D / 2)``, ``C_l = F_y / (rho U^2 D / 2)``;
* 3D: ``C_d = F_x / (rho U^2 A / 2)`` with ``A = pi D^2 / 4``.

Summaries: the mean ``C_d`` over ``t >= t_avg`` (``analysis.t_avg``, which the configuration
requires to lie before ``t_end``; the samples' first and last times are the summary's
``averaging_window``, s); ``Cl_amplitude`` the lift
amplitude there, the mean over complete shedding cycles (between up-crossings
of the mean) of each cycle's half peak-to-peak, or the window's half
peak-to-peak when it holds less than one cycle (:func:`oscillation_amplitude`);
``St = f_shed D / U`` with ``f_shed`` the peak of the ``C_l`` periodogram
(refined by parabolic interpolation), reported only when ``Cl_amplitude``
exceeds 1e-2 (unsteady); the recirculation length
``L_r / D`` from the centre-line streamwise velocity behind the body (first
zero crossing of ``u_x`` downstream of the rear stagnation point, linear
interpolation), reported when the flow is steady.  For a swimmer
``U_over_Uw``: the mean swimming speed ``|mean V|`` over the last full period
``[t_end - 1/f, t_end]`` (the swimmer's ``averaging_window``) divided by ``L f``; ``U_axial_over_Uw``: its component
``-mean V_x`` along the initial swimming direction (the eel starts along +x and
swims head first, toward -x), the comparison's ``U``.  The two differ when the
eel drifts off its initial heading (in the frame box, which follows x only, by
0.4 % for G2 at 256 cells per L).  Both are also given per period
(``*_periods``).  An oscillating cylinder gets the least-squares Morison coefficients
(:func:`morison_fit`).  An eel with recorded points also gets the body wave's speed and
the slip ratio ``slip_ratio`` (:func:`wave_summary`, :mod:`kinematics.wave`), and one with the
Carling midline ``U_over_U_tail``, the speed over the tail's peak lateral speed
``2 pi f 0.125 L`` (:mod:`kinematics.carling`).  Every summary also carries the hierarchy (``levels``, ``cells``,
``cells_per_level``, ``patches_per_level``, ``finest_h``) and the composite divergence of
the final velocity ``max_divergence`` (see the note on ``div_max`` above).
"""

from __future__ import annotations

import math

import numpy as np

from ib_solver.ib.bodies import OscillatingCylinder
from ib_solver.run.history import full_periods, interval_mean


def force_coefficients(F: np.ndarray, rho: float, U: float, D: float, dim: int) -> np.ndarray:
    """Force coefficients ``F / (rho U^2 A / 2)``; ``A = D`` (2D) or ``pi D^2/4`` (3D). F: (..., dim)."""
    A = D if dim == 2 else math.pi * D * D / 4.0
    return np.asarray(F) / (0.5 * rho * U * U * A)


def oscillation_amplitude(t: np.ndarray, c: np.ndarray, floor: float = 1e-10) -> tuple[float, int]:
    """Amplitude of an oscillating signal and the number of complete cycles it used.

    The cycles run between successive up-crossings of the signal's
    time-weighted mean (with a hysteresis of a quarter of its r.m.s. value);
    the amplitude is the mean of each cycle's half peak-to-peak (the
    literature's lift amplitude for a periodic wake).  With
    fewer than one complete cycle it is the half peak-to-peak of the whole
    signal (0 cycles).  Averaging over cycles keeps one outlying sample (a
    step where ``dt`` changed, see :meth:`ib_solver.run.simulation.Simulation.choose_dt`)
    from setting the amplitude.

    A signal whose fluctuation r.m.s. is at most ``floor`` (absolute; the
    default suits a force coefficient of order one) is steady: its crossings
    are round-off, so it counts 0 cycles and gets the half peak-to-peak.
    """
    t, c = np.asarray(t, float), np.asarray(c, float)
    if c.size < 3:
        return float(0.5 * (c.max() - c.min())) if c.size else float("nan"), 0
    w = np.gradient(t)
    x = c - np.average(c, weights=w)
    rms = math.sqrt(np.average(x * x, weights=w))
    if rms <= floor:
        return float(0.5 * (c.max() - c.min())), 0
    band = 0.25 * rms
    # up-crossings with hysteresis (jitter near the mean cannot split a cycle): the
    # samples outside +-band, and among them each first one above after one below
    out = np.nonzero(np.abs(x) > band)[0]
    side = np.sign(x[out])
    up = out[1:][(side[:-1] < 0) & (side[1:] > 0)]
    if len(up) < 2:
        return float(0.5 * (c.max() - c.min())), 0
    amps = [0.5 * (c[a:b].max() - c[a:b].min()) for a, b in zip(up[:-1], up[1:], strict=True)]
    return float(np.mean(amps)), len(amps)


def strouhal(t: np.ndarray, cl: np.ndarray, D: float, U: float) -> float:
    """Shedding Strouhal number from the periodogram peak of ``C_l(t)`` (uniformly resampled)."""
    if t.size < 16:
        return float("nan")
    tu = np.linspace(t[0], t[-1], t.size)
    y = np.interp(tu, t, cl)
    y = (y - y.mean()) * np.hanning(y.size)
    nfft = 8 * y.size
    P = np.abs(np.fft.rfft(y, nfft)) ** 2
    f = np.fft.rfftfreq(nfft, tu[1] - tu[0])
    k = int(np.argmax(P[1:])) + 1
    if 1 <= k < P.size - 1:
        a, b, c = np.log(P[k - 1] + 1e-300), np.log(P[k] + 1e-300), np.log(P[k + 1] + 1e-300)
        den = a - 2 * b + c
        dk = 0.5 * (a - c) / den if den != 0 else 0.0
    else:
        dk = 0.0
    return float((f[k] + dk * (f[1] - f[0])) * D / U)


def recirculation_length(x: np.ndarray, ux: np.ndarray, x_rear: float, D: float) -> float:
    """Length of the closed wake ``L_r / D`` from the centre-line velocity ``ux(x)``.

    ``x`` sorted (m); ``x_rear`` the rear of the body (m).  Returns 0 when no
    reversed flow is found behind the body, NaN when it never closes.
    """
    m = x > x_rear
    xs, us = x[m], ux[m]
    neg = np.nonzero(us < 0)[0]
    if neg.size == 0:
        return 0.0
    i = neg[0]
    while i + 1 < us.size and us[i + 1] < 0:
        i += 1
    if i + 1 >= us.size:
        return float("nan")
    xz = xs[i] - us[i] * (xs[i + 1] - xs[i]) / (us[i + 1] - us[i])
    return float((xz - x_rear) / D)


def wake_length(u, centre, D: float) -> float:
    """``L_r / D`` behind a body of size ``D`` at ``centre`` from the velocity FaceField
    ``u``: the streamwise velocity on the line ``y = centre[1]`` (linear in y between the two
    nearest rows, periodic in y), then :func:`recirculation_length` from the body's rear."""
    lev = u.level
    o = lev.face_origin(0)
    ux = u[0].gather()
    jf = (float(centre[1]) - o[1]) / lev.dx
    j0 = int(math.floor(jf))
    w = jf - j0
    line = (1 - w) * ux[:, j0 % ux.shape[1]] + w * ux[:, (j0 + 1) % ux.shape[1]]
    x = o[0] + lev.dx * np.arange(ux.shape[0])
    return recirculation_length(x, line, float(centre[0]) + 0.5 * D, D)


def composite_wake_length(fluid, centre, D: float) -> float:
    """:func:`wake_length` on a composite grid: the streamwise velocity on ``y = centre[1]``
    from the finest level holding each point of the line."""
    xs, vals, taken = [], [], []
    for lev, u in zip(reversed(fluid.levels), reversed(fluid.velocities), strict=True):
        comp = u[0]
        o = lev.face_origin(0)
        jf = (float(centre[1]) - o[1]) / lev.dx
        j0 = int(math.floor(jf))
        w = jf - j0
        for k, p in enumerate(lev.patches):
            if not (p.box.lo[1] <= j0 and j0 + 1 <= p.box.hi[1]):
                continue
            arr = comp.interior(k)
            a, b = j0 - p.box.lo[1], j0 + 1 - p.box.lo[1]
            line = (1 - w) * arr[:, a] + w * arr[:, b]
            x = o[0] + lev.dx * np.arange(p.box.lo[0], p.box.hi[0] + 2)
            x0, x1 = x[0], x[-1]
            keep = np.array([not any(s0 <= xi <= s1 for s0, s1 in taken) for xi in x])
            xs.append(x[keep])
            vals.append(line[keep])
            taken.append((x0, x1))
    x = np.concatenate(xs)
    line = np.concatenate(vals)
    order = np.argsort(x)
    return recirculation_length(x[order], line[order], float(centre[0]) + 0.5 * D, D)


def period_velocities(t: np.ndarray, V: np.ndarray, period: float) -> list[dict]:
    """Body velocity averaged over each of :func:`full_periods` (by :func:`interval_mean`).

    Rows ``{"period": k + 1, "t0", "t1", "speed": |mean V|, "V": mean V}``, the
    tail beat ``k + 1`` ending at ``t1``; m/s.
    """
    rows = []
    for t0, t1 in full_periods(t, period):
        m = np.atleast_1d(interval_mean(t, V, t0, t1))
        rows.append({"period": int(round(t1 / period)), "t0": t0, "t1": t1,
                     "speed": float(np.linalg.norm(m)), "V": [float(x) for x in m]})
    return rows


def mean_velocity(t: np.ndarray, V: np.ndarray, period: float) -> np.ndarray:
    """Mean velocity ``mean V`` (m/s, (dim,)) over the last full period ``[t_end - period,
    t_end]``; NaN if the run is shorter than a period."""
    if t.size < 2 or t[-1] - t[0] < period * (1 - 1e-9):
        return np.full(V.shape[1], np.nan)
    return interval_mean(t, V, t[-1] - period, t[-1])


def morison_fit(t, V, F, rho, D) -> dict:
    """Least-squares Morison coefficients of the in-line force on a body moving with ``V(t)``.

    ``F = -(rho pi D^2 / 4) C_i dV/dt - (rho D / 2) C_d V |V|`` (per unit span).
    """
    a = np.gradient(V, t)
    A = np.stack([-(rho * math.pi * D * D / 4) * a, -(0.5 * rho * D) * V * np.abs(V)], axis=1)
    coef, *_ = np.linalg.lstsq(A, F, rcond=None)
    return {"Ci_morison": float(coef[0]), "Cd_morison": float(coef[1])}


def swimmer_summary(t, V, length: float, frequency: float, dim: int, init_from=None) -> dict:
    """Swimming speeds of a self-propelled body from its velocity series ``V`` (n, dim):
    ``U_over_Uw``, ``U_axial_over_Uw`` over the last full period and per period (see the
    module docstring), and ``V_mean_last_period`` [m/s].  For a run started from another
    run's state (``init_from``, recorded as given) also ``first_period``: the (1-based)
    period the per-period lists start with (such a run skips the period it starts in)."""
    L, f = float(length), float(frequency)
    d = np.zeros(dim)
    d[0] = -1.0                          # the eel starts along +x, head toward -x
    Vm = mean_velocity(t, V, 1.0 / f)
    rows = period_velocities(t, V, 1.0 / f)
    out = {"averaging_window": ([float(t[-1] - 1.0 / f), float(t[-1])] if np.all(np.isfinite(Vm))
                                else None),     # s: the last full period
           "U_over_Uw": float(np.linalg.norm(Vm)) / (L * f),
            "U_axial_over_Uw": float(Vm @ d) / (L * f),
            # per-period means: steady periodic swimming when they stop changing
            "U_over_Uw_periods": [r["speed"] / (L * f) for r in rows],
            "U_axial_over_Uw_periods": [float(np.dot(r["V"], d)) / (L * f) for r in rows],
            "V_mean_last_period": Vm}
    if init_from is not None:
        out["init_from"] = init_from
        out["first_period"] = rows[0]["period"] if rows else None
    return out


def wave_summary(points_t, points_X, body, frequency: float, length: float) -> dict:
    """The body wave's speed and the slip ratio of an eel from its recorded points (2D).

    The midline points (:attr:`ib_solver.ib.bodies.EelBody.midline_index`, lab frame) of the
    points frames go to :func:`kinematics.wave.wave_speed` over the last full period
    (``[t_end - 1/f, t_end]``, as ``U_over_Uw``) and over each earlier full period.  Keys:
    ``slip_ratio`` (``U / V`` with ``V`` the wave's backward speed relative to the body along
    the swimming axis, Gray/Lighthill/Videler), ``wave_speed_over_Lf`` (``V / (L f)``),
    ``wave_speed_lab_over_Lf`` (``(V - U) / (L f)``, the wave's backward speed in the lab),
    ``wave_speed_arclength_over_Lf`` (along the arclength), ``wave_U_over_Lf`` (the swimming
    speed along the mean heading from the points, the ``U`` of the ratio),
    ``slip_ratio_periods`` (per full period, oldest first; None where a period has too few
    crossings) and ``wave_error`` (why there is no measure, if so).  Nothing for a 3D body or
    one without a midline; points must be sampled often enough that a crossing moves less
    than a tenth of the body per frame (``output.points_interval`` 0.02/f is plenty).
    """
    from kinematics.wave import wave_speed
    from undulate_shared.validation import ParameterError

    if body.dim != 2 or not hasattr(body, "midline_index") or len(points_t) < 3:
        return {}
    L, f = float(length), float(frequency)
    idx, s = body.midline_index, body.midline_s
    t = np.asarray(points_t, float)
    X = np.asarray(points_X)[:, idx, :]
    out: dict = {}
    try:
        w = wave_speed(t, X[..., 0], X[..., 1], f, periods=1, s=s)
    except ParameterError as e:
        return {"slip_ratio": None, "wave_error": str(e)}
    out.update(slip_ratio=w.slip_ratio, wave_speed_over_Lf=w.V_body / (L * f),
               wave_speed_lab_over_Lf=w.V_lab / (L * f),
               wave_speed_arclength_over_Lf=w.V_arclength / (L * f),
               wave_U_over_Lf=w.U / (L * f))
    per = []
    T = 1.0 / f
    n = int(np.floor((t[-1] - t[0]) / T + 1e-9))
    for k in range(n - 1, -1, -1):
        # up to the first frame at or after the period's end (frames lag their nominal times
        # by up to a step), so that the samples span the period
        end = t[min(int(np.searchsorted(t, t[-1] - k * T - 1e-9 * T)), t.size - 1)]
        m = t <= end + 1e-12 * T
        try:
            per.append(wave_speed(t[m], X[m, :, 0], X[m, :, 1], f, periods=1, s=s).slip_ratio)
        except ParameterError:
            per.append(None)
    out["slip_ratio_periods"] = per
    return out


def eel_wave_summary(points_t, points_X, body, cfg: dict, summary: dict) -> dict:
    """:func:`wave_summary` of an eel run, and ``U_over_U_tail`` (``U_axial`` over the peak
    lateral tail speed) when the body has the Carling midline."""
    b = cfg["body"]
    out = wave_summary(points_t, points_X, body, b["tail_beat_frequency"], b["length"])
    tail = getattr(getattr(body, "law", None), "tail_speed", None)
    if tail is not None and summary.get("U_axial_over_Uw") is not None:
        L, f = float(b["length"]), float(b["tail_beat_frequency"])
        out["U_over_U_tail"] = summary["U_axial_over_Uw"] * L * f / tail
        out["U_over_U_tail_periods"] = [u * L * f / tail
                                        for u in summary.get("U_axial_over_Uw_periods", [])]
    return out


def rigid_body_summary(t, F, V, cfg: dict, body, dim: int, recirculation) -> dict:
    """Force coefficients of a fixed or moving rigid body over ``t >= analysis.t_avg``:
    ``Cd``; in 2D ``Cl_amplitude``, ``Cl_cycles``, ``Cl_mean``, and ``St`` (unsteady) or the
    recirculation length (steady; ``recirculation()`` computes it from the final field), or
    for an oscillating cylinder the Morison fit."""
    rho, U = float(cfg["fluid"]["rho"]), float(cfg["analysis"]["U_ref"])
    s = {}
    m = t >= float(cfg["analysis"]["t_avg"])
    C = force_coefficients(F, rho, U, body.length, dim)
    if m.sum() < 2:                     # t_avg within the last step: the second half
        m = t >= t[len(t) // 2]
    s["averaging_window"] = [float(t[m][0]), float(t[m][-1])]   # s, the samples averaged
    s["Cd"] = float(C[m, 0].mean())
    if dim == 2:
        cl = C[m, 1]
        s["Cl_amplitude"], s["Cl_cycles"] = oscillation_amplitude(t[m], cl)
        s["Cl_mean"] = float(cl.mean())
        if isinstance(body, OscillatingCylinder):
            s.update(morison_fit(t[m], V[m, 0], F[m, 0], rho, body.length))
            return s
        if s["Cl_amplitude"] > 1e-2:
            s["St"] = strouhal(t[m], cl, body.length, U)
        else:
            s["recirculation_length"] = recirculation()
    return s
