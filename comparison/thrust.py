"""Where a resolved eel makes thrust and drag, and how fast it swims against its body wave.

From the Lagrangian points series of a resolved run (``points.vtkhdf``: positions, the
body's velocity at its points and the constraint force density, per frame; see
:meth:`ib_solver.run.simulation.Simulation.point_data`):

Force per unit length
---------------------
Sign conventions (those of :mod:`ib_solver.ib.integrator`): ``f_c = rho dU/dt`` (N/m^3)
is the force per unit volume that the rigidity constraint applies to the fluid (the body
treated as fluid); the momentum balance of the body's material in a cross-section ``k``
(arclength ``s_k``, the points of that section, spacing ``ds``) gives the force per unit
length that the *fluid exerts on the body*::

    q(s_k, t) = [ rho sum_l dV_l dU_l/dt  -  sum_l f_c,l dV_l ] / ds          (N/m; 2D: N/m^2,
                                                                               per unit span)

("inertia minus constraint", the section-wise form of the integrator's
``F_h = rho vol dV/dt - rho sum dU dV / dt``).  Its mean over a window ``[t0, t1]`` is

    <q>(s_k) = rho sum_l dV_l (U_l(t1) - U_l(t0)) / ((t1 - t0) ds)  -  <sum_l f_c,l dV_l> / ds

(the inertia term exactly, from the point velocities at the window's ends; the
constraint term by the trapezoid rule over the frames).  The axial component is
``q_a = <q> . e`` with ``e`` the unit vector of the window's mean velocity of the centre of
mass (the swimming direction): ``q_a > 0`` pushes the body forward (thrust), ``q_a < 0``
holds it back (drag).  Integrated over the body it is the window's mean net axial force,
``sum_k q_a ds = rho vol (V_c(t1) - V_c(t0)) . e / (t1 - t0)`` (the constraint term sums to
zero at every step for a free body), which is zero for periodic self-propelled swimming:
:func:`axial_force_distribution` reports it and the thrust and drag parts, ``T = sum
max(q_a, 0) ds`` and ``D = sum min(q_a, 0) ds``.

The section split is the constraint method's: ``f_c`` also carries the stresses the fluid
transmits across the body's own cross-sections (the body region is fluid), which cancel in
the sum but not section by section, so ``q`` is the force on each slice of the body-fluid
continuum, not the surface traction alone; this is the decomposition of Bale et al. (2014,
Sci. Rep. 4:7329, "Separability of drag and thrust in undulatory animals and machines"),
who used the same constraint formulation.  The body's lattice (:func:`kinematics.body.lattice`)
has a whole number of points across each section, so the per-length force jumps where that
number changes (a dip before and a jump after, at the same arclengths for every gait): those
are the discretised body's, not the flow's.

Slip ratio
----------
The midline is the dV-weighted centroid of each cross-section's points, in the lab frame;
:func:`kinematics.wave.wave_speed` measures the backward speed of its lateral-displacement
crossings relative to the body along the swimming axis, ``V``, and the slip ratio
``U / V``; :func:`slip_row` puts it beside the curvature wave's ``L f / tau_tail``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from undulate_shared.catalogue import Catalogue
from undulate_shared.validation import ParameterError, require_positive


@dataclass(frozen=True)
class Sections:
    """The body's cross-sections: ``s`` (n_sec,) arclength (m), ``index`` (n_pts,) the
    section of each point, ``ds`` the section spacing (m), ``dV`` (n_pts,) point volumes
    (m^dim)."""

    s: np.ndarray
    index: np.ndarray
    ds: float
    dV: np.ndarray

    def sum(self, a: np.ndarray) -> np.ndarray:
        """Per-section sums of ``a`` (n_t, n_pts[, k]) -> (n_t, n_sec[, k])."""
        a = np.asarray(a, float)
        out = np.zeros(a.shape[:1] + (self.s.size,) + a.shape[2:])
        np.add.at(out, (slice(None), self.index), a)
        return out

    def midline(self, X: np.ndarray) -> np.ndarray:
        """dV-weighted centroid of each section's points, (n_t, n_sec, d)."""
        w = self.sum(np.broadcast_to(self.dV, X.shape[:2]))
        return self.sum(X * self.dV[None, :, None]) / w[..., None]


def sections(arclength: np.ndarray, dV: np.ndarray, tol: float = 1e-9) -> Sections:
    """Group the points by their arclength (equal ``s`` is one section; the sections must be
    evenly spaced, as :func:`kinematics.body.lattice` makes them).

    Raises
    ------
    ParameterError (``arclength``) when they are not.
    """
    s = np.asarray(arclength, float)
    dV = np.asarray(dV, float)
    if s.ndim != 1 or s.shape != dV.shape or s.size < 2:
        raise ParameterError(f"arclength and dV must be (n_pts,) arrays of the same size, "
                             f"got {s.shape} and {dV.shape}")
    scale = max(float(np.ptp(s)), 1e-300)
    key = np.round(s / (tol * scale)).astype(np.int64)
    _, first, index = np.unique(key, return_index=True, return_inverse=True)
    sec = s[first]
    if sec.size < 2:
        raise ParameterError("arclength: the points form a single cross-section")
    gaps = np.diff(sec)
    ds = float(gaps.mean())
    if np.abs(gaps - ds).max() > 1e-6 * ds:
        raise ParameterError(f"arclength: the sections are not evenly spaced (spacings "
                             f"{gaps.min():.6g} to {gaps.max():.6g} m)")
    return Sections(s=sec, index=index.ravel(), ds=ds, dV=dV)


def window(t: np.ndarray, period: float, tol: float) -> tuple[int, int]:
    """Frames ``(i0, i1)`` of the last full period: ``i1`` the last frame, ``i0`` the frame
    nearest ``t[i1] - period``, which must be within ``tol`` (s) of it.

    Raises
    ------
    ParameterError (``points``) when the series does not reach back a period.
    """
    t = np.asarray(t, float)
    period = require_positive("period", period)
    i1 = t.size - 1
    i0 = int(np.argmin(np.abs(t - (t[i1] - period))))
    if i1 - i0 < 2 or abs(t[i0] - (t[i1] - period)) > tol:
        raise ParameterError(f"points: no frame within {tol:.3g} s of t = {t[i1] - period:.6g} "
                             f"s (one period before the last frame, {t[i1]:.6g} s; nearest "
                             f"{t[i0]:.6g} s): write the points more often over the last period")
    return i0, i1


def _trapezoid_mean(t: np.ndarray, a: np.ndarray) -> np.ndarray:
    dt = np.diff(t)
    return (0.5 * (a[1:] + a[:-1]) * dt.reshape((-1,) + (1,) * (a.ndim - 1))).sum(0) / (
        t[-1] - t[0])


def axial_force_distribution(t, velocity, force_density, sec: Sections, rho: float,
                             period: float, tol: float) -> dict:
    """The period-mean force per unit length of the fluid on the body along ``s`` (module
    docstring).

    Parameters
    ----------
    t : (n_t,) frame times (s).
    velocity : (n_t, n_pts, d) lab-frame body velocity at the points (m/s).
    force_density : (n_t, n_pts, d) constraint force density on the fluid (N/m^3).
    sec : :class:`Sections` of the points.
    rho : fluid (= body) density (kg/m^3).
    period : averaging window (s), ending at the last frame.
    tol : how far (s) the window's first frame may be from its nominal time.

    Returns
    -------
    dict: ``s`` (n_sec,) m; ``q`` (n_sec, d) mean force per unit length on the body, and its
    parts ``q_inertia`` and ``q_constraint`` (``q = q_inertia - q_constraint``); ``q_axial``
    (n_sec,); ``direction`` ``e`` (d,); ``U_c`` (d,) the mean centre velocity (m/s);
    ``t0``, ``t1`` (s); ``net`` (``sum q_axial ds``), ``net_momentum`` (``rho vol
    (V_c(t1) - V_c(t0)) . e / (t1 - t0)``), ``thrust`` and ``drag`` (per unit span in 2D);
    ``centre_of_thrust`` (the q_axial-weighted mean ``s`` of the thrust part, m).
    """
    t = np.asarray(t, float)
    U = np.asarray(velocity, float)
    fc = np.asarray(force_density, float)
    if U.shape != fc.shape or U.shape[:2] != (t.size, sec.index.size):
        raise ParameterError(f"velocity and force_density must have shape (n_t={t.size}, "
                             f"n_pts={sec.index.size}, d), got {U.shape} and {fc.shape}")
    rho = require_positive("rho", rho)
    i0, i1 = window(t, period, tol)
    tw = t[i0:i1 + 1]
    T = float(tw[-1] - tw[0])
    dV = sec.dV
    vol = float(dV.sum())
    Vc = (U * dV[None, :, None]).sum(1) / vol                       # (n_t, d)
    U_c = _trapezoid_mean(tw, Vc[i0:i1 + 1])
    speed = float(np.linalg.norm(U_c))
    if speed == 0.0:
        raise ParameterError("velocity: the centre of mass does not move over the window")
    e = U_c / speed
    momentum = sec.sum(U[[i0, i1]] * dV[None, :, None])              # (2, n_sec, d)
    q_in = rho * (momentum[1] - momentum[0]) / (T * sec.ds)
    Fc = sec.sum(fc[i0:i1 + 1] * dV[None, :, None])                  # (n_w, n_sec, d)
    q_c = _trapezoid_mean(tw, Fc) / sec.ds
    q = q_in - q_c
    qa = q @ e
    thrust = float(np.clip(qa, 0.0, None).sum() * sec.ds)
    drag = float(np.clip(qa, None, 0.0).sum() * sec.ds)
    pos = np.clip(qa, 0.0, None)
    return {"s": sec.s, "q": q, "q_inertia": q_in, "q_constraint": q_c, "q_axial": qa,
            "direction": e, "U_c": U_c, "t0": float(tw[0]), "t1": float(tw[-1]),
            "net": float(qa.sum() * sec.ds),
            "net_momentum": float(rho * vol * (Vc[i1] - Vc[i0]) @ e / T),
            "thrust": thrust, "drag": drag,
            "centre_of_thrust": float((pos * sec.s).sum() / pos.sum()) if pos.sum() > 0
            else float("nan")}


def lab_midline(X: np.ndarray, sec: Sections, frame_S: np.ndarray | None = None) -> np.ndarray:
    """The midline (n_t, n_sec, d) in the lab frame: the sections' centroids plus the
    following frame's origin ``frame_S`` (n_t, d) at each frame, if the run had one."""
    M = sec.midline(np.asarray(X, float))
    if frame_S is not None:
        M = M + np.asarray(frame_S, float)[:, None, :]
    return M


def measure_wave(t, midline, s, frequency: float, periods: int = 1):
    """:func:`kinematics.wave.wave_speed` on the lab-frame midline (head to tail), over the
    last ``periods`` whole periods; the body wave's speed and the slip ratio."""
    from kinematics.wave import wave_speed

    M = np.asarray(midline, float)
    return wave_speed(np.asarray(t, float), M[..., 0], M[..., 1], frequency, periods=periods,
                      s=np.asarray(s, float))


def slip_row(gait: str, wave, U_diag: float, tau_tail: float, L: float, f: float) -> dict:
    """A row of the slip-ratio table: the swimming speed (from the run's diagnostics,
    ``U_diag`` m/s, and the midline's, ``wave.U``) in units of ``L f``; the measured body
    wave ``V`` (relative to the body along the axis), its lab-frame backward speed ``V - U``
    and its speed along the arclength, in ``L f``; the slip ratio ``U / V``; and the
    curvature wave's ``L f / tau_tail`` with ``U tau_tail / (L f)``, the slip ratio that
    assumes it."""
    Lf = L * f
    return {"gait": gait, "U_over_Lf": U_diag / Lf, "U_midline_over_Lf": wave.U / Lf,
            "V_body_over_Lf": wave.V_body / Lf, "V_lab_over_Lf": wave.V_lab / Lf,
            "V_arclength_over_Lf": wave.V_arclength / Lf, "slip_ratio": wave.slip_ratio,
            "curvature_wave_over_Lf": 1.0 / tau_tail,
            "slip_ratio_curvature_wave": U_diag * tau_tail / Lf,
            "window_t0": wave.t0, "window_t1": wave.t1, "n_tracks": wave.n_tracks}


#: Columns of ``slip_ratio.csv`` (:func:`slip_row`) and their units and descriptions
SLIP_COLUMNS = Catalogue("comparison.thrust.SLIP_COLUMNS", {
    "gait": ("1", "gait name"),
    "U_over_Lf": ("1", "mean swimming speed over the window, from the centre of mass's "
                  "lab-frame velocity (diagnostics), in L f"),
    "U_midline_over_Lf": ("1", "the same from the midline's centroid (kinematics.wave)"),
    "V_body_over_Lf": ("1", "backward speed of the midline's lateral-displacement crossings "
                       "relative to the body, along the swimming axis, in L f"),
    "V_lab_over_Lf": ("1", "backward speed of the body wave in the lab frame, V - U, in L f"),
    "V_arclength_over_Lf": ("1", "speed of the crossings along the arclength, in L f"),
    "slip_ratio": ("1", "U / V (measured body wave; < 1 for thrust by undulation, "
                   "elongated-body theory)"),
    "curvature_wave_over_Lf": ("1", "the curvature law's wave speed along the arclength, "
                               "1 / tau_tail, in L f"),
    "slip_ratio_curvature_wave": ("1", "U tau_tail / (L f): the slip ratio against the "
                                  "curvature wave"),
    "window_t0": ("s", "start of the window"),
    "window_t1": ("s", "end of the window"),
    "n_tracks": ("1", "crossing tracks seen in the window"),
})
