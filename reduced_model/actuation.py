"""Muscle actuation of the chain: preferred curvature kappa_i at the joints (Eq. 6).

Joint j (0-based, between links j and j+1) sits at arclength
``s_j = (j + 1) h`` from the head (link 0); for the travelling wave the
straight reference gives ``x_j = s_j``. Positive curvature turns the link
axis counter-clockwise along the body: at rest the chain satisfies
``(phi_{j+1} - phi_j) / h = kappa_j``.

* :class:`TravellingWave`: the preferred shape of Eq. 11,
  ``y0 = B cos(2 pi x / L - 2 pi f t)`` (a wave travelling toward +x, i.e.
  head to tail, so the body swims toward -x). Its curvature is ``y0''``
  (small-amplitude, default) or the exact ``y0'' / (1 + y0'^2)^{3/2}``.
* :class:`CurvatureLawActuation`: the curvature law of Eq. 55 (Kern &
  Koumoutsakos 2006) evaluated at the joints, with K_i in units of 1/L.
* :class:`NoActuation`: kappa = 0 (passive body; with delta and EJ the body
  relaxes to straight).

Smooth start (ours): with ``ramp=True`` the travelling wave is multiplied by
the C2 ramp ``r(tau) = 6 tau^5 - 15 tau^4 + 10 tau^3`` of ``tau = f t`` over
the first period (1 afterwards); an abrupt start excites the stiff spring
modes. The curvature law carries its own ``tanh(pi f t)`` ramp (Eq. 55).
Every actuation provides ``kappa(params, t) -> (N-1,)`` and
``kappa_steady(params, t)`` (the same without the ramp: the periodic forcing
used by the frequency-domain solve).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np

from kinematics.curvature_law import CurvatureLaw
from kinematics.gaits import resolve
from kinematics.travelling_wave import preferred_curvature
from undulate_shared.validation import require_positive

from .params import ChainParams


def smooth_ramp(tau: float | np.ndarray) -> float | np.ndarray:
    """C2 ramp 6 tau^5 - 15 tau^4 + 10 tau^3 on [0, 1], 0 before, 1 after."""
    if np.ndim(tau) == 0:  # scalar fast path (called at every right-hand side evaluation)
        x = min(max(float(tau), 0.0), 1.0)
        return x**3 * (10.0 - 15.0 * x + 6.0 * x * x)
    x = np.clip(tau, 0.0, 1.0)
    return x**3 * (10.0 - 15.0 * x + 6.0 * x**2)


@lru_cache(maxsize=32)
def _wave_trig(N: int, L: float) -> tuple[np.ndarray, np.ndarray]:
    """cos(k s_j), sin(k s_j) at the joints, k = 2 pi / L."""
    s = (L / N) * np.arange(1, N)
    k = 2.0 * np.pi / L
    return np.cos(k * s), np.sin(k * s)


def joint_arclength(params: ChainParams) -> np.ndarray:
    """Arclength of the joints from the head, s_j = (j + 1) h, shape (N-1,) (m)."""
    return params.h * np.arange(1, params.N)


def _travelling_wave_curvature(x, t, B, L, f, exact=False):
    """Curvature of y0 = B cos(2 pi x/L - 2 pi f t) (1/m): y0'' or the exact one."""
    return preferred_curvature(x, t, B, L, f, exact=exact)


@dataclass(frozen=True)
class TravellingWave:
    """Preferred curvature of the travelling wave of Eq. 11.

    Attributes
    ----------
    B : amplitude (m); ``None`` uses ``params.B``.
    exact : exact curvature instead of y0'' (default False).
    ramp : smooth start over the first period (default True).
    """

    B: float | None = None
    exact: bool = False
    ramp: bool = True

    def __post_init__(self) -> None:
        if self.B is not None:
            object.__setattr__(self, "B", require_positive("B", self.B))

    def amplitude(self, params: ChainParams) -> float:
        return params.B if self.B is None else self.B

    def kappa_steady(self, params: ChainParams, t: float) -> np.ndarray:
        """(N-1,) joint curvatures without the ramp (1/m)."""
        if not self.exact:
            # y0'' = -B k^2 cos(k s - w t), expanded so that only two scalars depend on t
            c, s = _wave_trig(params.N, params.L)
            k = 2.0 * np.pi / params.L
            wt = 2.0 * np.pi * params.f * t
            return (-self.amplitude(params) * k * k) * (c * np.cos(wt) + s * np.sin(wt))
        return np.asarray(
            _travelling_wave_curvature(joint_arclength(params), t, self.amplitude(params),
                                       params.L, params.f, exact=self.exact),
            dtype=float,
        )

    def kappa(self, params: ChainParams, t: float) -> np.ndarray:
        """(N-1,) joint curvatures at time t (1/m)."""
        k = self.kappa_steady(params, t)
        return k * smooth_ramp(params.f * t) if self.ramp else k

    def describe(self) -> dict[str, Any]:
        return {"kind": "travelling_wave", "B": self.B, "exact": self.exact, "ramp": self.ramp}


@lru_cache(maxsize=64)
def _law(gait, L, f, ramp):
    """The kinematics package's Eq. 55 law for a gait name, Gait or 5 numbers."""
    return CurvatureLaw(resolve(gait), L=L, f=f, ramp=ramp)


@dataclass(frozen=True)
class CurvatureLawActuation:
    """Preferred curvature from the curvature law of Eq. 55 at the joints.

    Attributes
    ----------
    gait : a gait name (``"G0"``, ``"G1"``; see :mod:`kinematics.gaits`), a
        ``kinematics.curvature_law.Gait``
        or the five numbers (K0, K1, K2, K3, tau_tail).
    ramp : the law's tanh(pi f t) start (default True).
    """

    gait: Any = "G0"
    ramp: bool = True

    def __post_init__(self) -> None:
        if isinstance(self.gait, list):
            object.__setattr__(self, "gait", tuple(self.gait))

    def kappa_steady(self, params: ChainParams, t: float) -> np.ndarray:
        law = _law(self.gait, params.L, params.f, False)
        return np.asarray(law.kappa(joint_arclength(params), t), dtype=float)

    def kappa(self, params: ChainParams, t: float) -> np.ndarray:
        law = _law(self.gait, params.L, params.f, self.ramp)
        return np.asarray(law.kappa(joint_arclength(params), t), dtype=float)

    def describe(self) -> dict[str, Any]:
        g = self.gait if isinstance(self.gait, str) else list(getattr(self.gait, "params", self.gait))
        return {"kind": "curvature_law", "gait": g, "ramp": self.ramp}


@dataclass(frozen=True)
class NoActuation:
    """No muscle activity: kappa = 0 (passive body)."""

    def kappa_steady(self, params: ChainParams, t: float) -> np.ndarray:
        return np.zeros(params.N - 1)

    def kappa(self, params: ChainParams, t: float) -> np.ndarray:
        return np.zeros(params.N - 1)

    def describe(self) -> dict[str, Any]:
        return {"kind": "none"}
