"""Objective α of Bhalla et al. (2013), Eq. 24 and §3.3.2, and self-contact.

.. math::  \\alpha = -\\frac{1}{L f}\\,\\Bigl\\langle \\frac{1}{N}\\sum_i v_i\\,\\phi_i \\Bigr\\rangle

* ``v_i = ∂y/∂t`` at fixed s and ``φ_i = θ`` (tangent angle) of body point i,
  in the chosen frame (:mod:`kinematics.frames`).
* Body mean: the continuum limit ``(1/M)∫ m(s) v φ ds`` with composite Simpson
  on ``n_s`` uniform intervals (uniform mass by default), or, with
  ``n_body = N``, the plain mean over the N link midpoints ``s_i = (i - ½) L/N``
  (the chain of Eq. 22, equal link masses).
* Time mean ``⟨·⟩``: ``n_t`` uniform samples over one period
  ``[t0, t0 + 1/f)`` (the trapezoid rule for a periodic integrand, spectrally
  accurate); ``t0 = t0_periods/f`` with default 5 periods when the ramp is on
  (``tanh(5π) = 1 - 3e-14``, saturated), 0 when it is off.
* Sign (*our convention*): in our frames the body lies along +x with the head
  at the −x end and the wave (Eq. 55) travels head to tail, so head-first
  swimming is towards −x, where Eq. 24 gives ``U_swim ∝ Σ⟨v φ⟩ < 0``. We report
  ``α = -Σ⟨v φ⟩/N`` so that α > 0 for head-first swimming; it is then the
  paper's α (which is positive for G0, G1, G2).
* Units: α is dimensionless in units of ``L f`` (we divide by ``L f``).
* Mass of the frames (``AlphaSettings.mass``): uniform along s by default, or
  the line density of an eel body (2D area or 3D cross-section per length);
  the body mean of Eq. 24 stays the plain mean over s.
* In the momentum-free frame the rigid rotation angle ψ(t) is the spectral
  (FFT) integral of the periodic rotation rate ω(t) over the period (its mean
  part, if any, integrated exactly as a linear term).

Self-contact: the body is infeasible when two parts of the backbone that are
more than ``gap`` apart in arclength come closer than ``clearance`` (both in
units of L) at any sampled time of the period; ``min_self_distance`` returns
that minimum distance (units of L) on ``n_contact + 1`` backbone points.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from kinematics.backbone import MidlineState, integrate_fine, quadrature_weights, resample
from kinematics.curvature_law import CurvatureLaw, Gait
from kinematics.frames import FRAMES, rotation_rate, to_frame
from undulate_shared.validation import (
    ParameterError,
    require_choice,
    require_int,
    require_nonnegative,
    require_positive,
    require_range,
)

MASS_MODELS = ("uniform", "ibamr2d", "ibamr3d", "kk2d", "kk3d")


def mass_density(s, L, mass: str):
    """Relative line density of the mass model at ``s`` (dimensionless scale)."""
    require_choice("mass", mass, MASS_MODELS)
    if mass == "uniform":
        return np.ones_like(np.asarray(s, float))
    from kinematics.body import line_density

    return line_density(s, L, mass[:-2], int(mass[-2]))


@dataclass(frozen=True)
class AlphaSettings:
    """Discretisation of α and of the self-contact test.

    Attributes
    ----------
    n_s : even number of uniform arclength intervals of the quadrature (≥ 8).
    n_t : time samples per period (≥ 4).
    n_body : None for the continuum mean, or N link midpoints (≥ 2).
    t0_periods : start of the averaging period in periods (≥ 0); None means
        5 with the ramp on, 0 with it off.
    gap : arclength separation (units of L) beyond which parts count as
        non-adjacent, in (0, 1).
    clearance : minimum allowed distance (units of L) between non-adjacent
        parts, ≥ 0.
    n_contact : even number of backbone intervals used for the contact test.
    mass : mass distribution along s that defines the com and momentum-free
        frames: ``"uniform"`` (default), or the line density of an eel body,
        ``"ibamr2d"``, ``"ibamr3d"``, ``"kk2d"``, ``"kk3d"`` (2 w(s) or π w b).
        The body mean of Eq. 24 itself stays the plain mean over s (links).
    """

    n_s: int = 128
    n_t: int = 32
    n_body: int | None = None
    t0_periods: float | None = None
    gap: float = 0.15
    clearance: float = 0.08
    n_contact: int = 64
    mass: str = "uniform"

    def __post_init__(self):
        n_s = require_int("n_s", self.n_s, 8)
        if n_s % 2:
            raise ParameterError(f"n_s must be even, got {n_s}")
        require_int("n_t", self.n_t, 4)
        if self.n_body is not None:
            require_int("n_body", self.n_body, 2)
        if self.t0_periods is not None:
            require_nonnegative("t0_periods", self.t0_periods)
        require_range("gap", self.gap, 0.0, 1.0, lo_open=True, hi_open=True)
        require_nonnegative("clearance", self.clearance)
        require_choice("mass", self.mass, MASS_MODELS)
        nc = require_int("n_contact", self.n_contact, 4)
        if nc % 2 or n_s % nc:
            raise ParameterError(f"n_contact must be even and divide n_s={n_s}, got {nc}")

    def t0(self, ramp: bool) -> float:
        if self.t0_periods is not None:
            return float(self.t0_periods)
        return 5.0 if ramp else 0.0


def as_law(law_or_gait, L=1.0, f=1.0, ramp=True) -> CurvatureLaw:
    """A :class:`CurvatureLaw` from a law, a :class:`Gait` or five parameters."""
    if isinstance(law_or_gait, CurvatureLaw):
        return law_or_gait
    if isinstance(law_or_gait, Gait):
        return CurvatureLaw(law_or_gait, L, f, ramp)
    return CurvatureLaw(Gait.from_params(law_or_gait), L, f, ramp)


def period_times(law: CurvatureLaw, n_t: int, t0_periods: float) -> np.ndarray:
    """``n_t`` uniform times over ``[t0, t0 + 1/f)`` (s)."""
    return (t0_periods + np.arange(n_t) / n_t) / law.f


def spectral_angle(omega: np.ndarray, period: float) -> np.ndarray:
    """ψ(t) = ∫ω dt (up to a constant) for uniform periodic samples of ω, (n_t,)."""
    n = omega.size
    mean = omega.mean()
    Wh = np.fft.rfft(omega - mean)
    k = np.fft.rfftfreq(n, d=period / n) * 2 * np.pi
    Ph = np.zeros_like(Wh)
    Ph[1:] = Wh[1:] / (1j * k[1:])
    if n % 2 == 0:
        Ph[-1] = 0.0  # Nyquist mode: its integral is not representable
    return np.fft.irfft(Ph, n) + mean * np.arange(n) * period / n


def _state(law, settings: AlphaSettings):
    t = period_times(law, settings.n_t, settings.t0(law.ramp))
    fine = integrate_fine(law, t, settings.n_s)
    return t, fine


def _body_state(law, fine: MidlineState, n_body, mass="uniform"):
    """State on the body points, weights of the body mean and masses of the frames."""
    if n_body is None:
        q = quadrature_weights(fine.s)
        return fine, q, q * mass_density(fine.s, law.L, mass)
    s_mid = (np.arange(n_body) + 0.5) * (law.L / n_body)
    return resample(fine, law, s_mid), np.ones(n_body), mass_density(s_mid, law.L, mass)


def _framed(law, state: MidlineState, masses, frame: str):
    if frame != "momentum-free":
        return to_frame(state, frame, masses)
    psi = spectral_angle(rotation_rate(state, masses), 1.0 / law.f)
    return to_frame(state, "momentum-free", masses, psi=psi)


def alpha_from_state(state: MidlineState, weights, L: float, f: float) -> float:
    """α (units L f) of a framed state ``(n_t, n_s)`` sampled uniformly over one period."""
    m = np.asarray(weights, float)
    body_mean = (state.y_t * state.theta * m).sum(-1) / m.sum()
    return float(-body_mean.mean() / (L * f))


def alpha(law_or_gait, frame: str = "head", n_s: int = 128, n_t: int = 32,
          n_body: int | None = None, t0_periods: float | None = None,
          L: float = 1.0, f: float = 1.0, ramp: bool = True) -> float:
    """α of a gait or law in a frame (units of L f; positive for head-first swimming).

    Parameters
    ----------
    law_or_gait : :class:`CurvatureLaw`, :class:`Gait` or 5 parameters
        (``L``, ``f``, ``ramp`` apply unless a law is given).
    frame : ``"head"``, ``"com"`` or ``"momentum-free"``.
    n_s, n_t, n_body, t0_periods : see :class:`AlphaSettings`.
    """
    require_choice("frame", frame, FRAMES)
    settings = AlphaSettings(n_s=n_s, n_t=n_t, n_body=n_body, t0_periods=t0_periods, n_contact=n_s)
    law = as_law(law_or_gait, L, f, ramp)
    return alpha_all_frames(law, settings, frames=(frame,))[frame]


def alpha_all_frames(law: CurvatureLaw, settings: AlphaSettings | None = None,
                     frames=FRAMES) -> dict[str, float]:
    """α in several frames from one backbone evaluation, ``{frame: α}``."""
    settings = settings or AlphaSettings()
    for fr in frames:
        require_choice("frame", fr, FRAMES)
    _, fine = _state(law, settings)
    body, w, m = _body_state(law, fine, settings.n_body, settings.mass)
    return {fr: alpha_from_state(_framed(law, body, m, fr), w, law.L, law.f) for fr in frames}


def min_self_distance(fine: MidlineState, L: float, gap: float, n_contact: int) -> float:
    """Minimum distance (units of L) between backbone points more than ``gap·L`` apart in s.

    Uses every ``(n_fine/n_contact)``-th point of the fine state, all times.
    """
    n_fine = fine.s.size - 1
    step = n_fine // n_contact
    x = fine.x[:, ::step] / L
    y = fine.y[:, ::step] / L
    s = fine.s[::step] / L
    far = np.abs(s[:, None] - s[None, :]) > gap * (1 + 1e-12)
    iu = np.nonzero(np.triu(far))
    d2 = (x[:, iu[0]] - x[:, iu[1]]) ** 2 + (y[:, iu[0]] - y[:, iu[1]]) ** 2
    return float(np.sqrt(d2.min()))


class Evaluator:
    """α (head or another frame) and the self-contact margin of parameter vectors.

    The backbone of the last evaluated parameters is cached, so an optimiser
    asking for the objective and the constraint at the same point pays once.
    """

    def __init__(self, settings: AlphaSettings, frame: str = "head", L: float = 1.0,
                 f: float = 1.0, ramp: bool = True):
        require_choice("frame", frame, FRAMES)
        self.settings, self.frame = settings, frame
        self.L, self.f, self.ramp = require_positive("L", L), require_positive("f", f), bool(ramp)
        self._key = None
        self._val = None
        self.n_evals = 0

    def _eval(self, p):
        key = tuple(float(v) for v in p)
        if key != self._key:
            law = CurvatureLaw(Gait(*key), self.L, self.f, self.ramp)
            _, fine = _state(law, self.settings)
            body, w, m = _body_state(law, fine, self.settings.n_body, self.settings.mass)
            a = alpha_from_state(_framed(law, body, m, self.frame), w, self.L, self.f)
            d = min_self_distance(fine, self.L, self.settings.gap, self.settings.n_contact)
            if not (math.isfinite(a) and math.isfinite(d)):
                raise FloatingPointError(f"non-finite alpha/contact at params {key}")
            self._key, self._val = key, (a, d)
            self.n_evals += 1
        return self._val

    def alpha(self, p) -> float:
        return self._eval(p)[0]

    def min_distance(self, p) -> float:
        return self._eval(p)[1]

    def margin(self, p) -> float:
        """``min_distance - clearance`` (≥ 0 means feasible), units of L."""
        return self._eval(p)[1] - self.settings.clearance

    def feasible(self, p, tol: float = 1e-9) -> bool:
        return self.margin(p) >= -tol
