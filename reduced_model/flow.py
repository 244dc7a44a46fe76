"""External transverse flow for passive swimming (Bhalla et al. 2013, Eqs. 34-37).

The flow has no axial component and a travelling transverse velocity
(Eq. 34) ``V_y(x, t) = A_f sin(2 pi x / lambda_f - 2 pi f t)``.

Per link (COM at ``x_i``, length h) we use the *second*, straight-link forms
of Eqs. 36 and 37 (integration over ``x_i +- h/2``), which integrate in closed
form with ``k = 2 pi / lambda_f``, ``w = 2 pi f``, ``theta = k x_i - w t``:

* Eq. 36: ``Vavg_i = A_f sinc(k h / 2) sin(theta)``,
  ``sinc(z) = sin(z) / z``;
* Eq. 37: ``tauf_i = b_perp,i A_f cos(theta) * 2 (sin(k h/2)/k^2 - h cos(k h/2)/(2 k)) / h``
  (N m), with b_perp,i the Lighthill coefficient of the link (Eq. 9 with the
  ``lighthill_length`` switch).

``Vavg`` enters the drag through the relative velocity (Eq. 35) and
``tauf`` is added to the rotational equation of every link. The moment of
Eq. 37 is written for the linear Lighthill drag, so the flow hook requires
``drag="lighthill"`` (our choice; the paper uses it only there).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from undulate_shared.validation import require_finite, require_nonnegative, require_positive


@dataclass(frozen=True)
class ExternalFlow:
    """Travelling transverse flow of Eq. 34.

    Attributes
    ----------
    A_f : amplitude of the transverse velocity (m/s), >= 0.
    f : frequency (Hz), > 0.
    wavelength : lambda_f (m), > 0.
    """

    A_f: float
    f: float
    wavelength: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "A_f", require_nonnegative("A_f", require_finite("A_f", self.A_f)))
        object.__setattr__(self, "f", require_positive("f", self.f))
        object.__setattr__(self, "wavelength", require_positive("wavelength", self.wavelength))

    @property
    def k(self) -> float:
        """Wavenumber 2 pi / lambda_f (1/m)."""
        return 2.0 * math.pi / self.wavelength

    @property
    def omega(self) -> float:
        """Angular frequency 2 pi f (rad/s)."""
        return 2.0 * math.pi * self.f

    def velocity(self, x: np.ndarray, t: float) -> np.ndarray:
        """V_y(x, t) of Eq. 34 (m/s), any shape."""
        return self.A_f * np.sin(self.k * np.asarray(x) - self.omega * t)

    def sinc_factor(self, h: float) -> float:
        """Eq. 36 factor sin(kh/2)/(kh/2) (dimensionless)."""
        z = 0.5 * self.k * h
        return math.sin(z) / z

    def moment_factor(self, h: float) -> float:
        """Eq. 37 factor (1/h) int_{-h/2}^{h/2} xi sin(k xi) d xi (m)."""
        k = self.k
        z = 0.5 * k * h
        return 2.0 * (math.sin(z) / k**2 - 0.5 * h * math.cos(z) / k) / h

    def link_terms(self, x: np.ndarray, t: float, h: float, b_perp: np.ndarray):
        """Per-link flow terms at time t.

        Parameters
        ----------
        x : (N,) link COM x positions (m).
        t : time (s). h : link length (m).
        b_perp : (N,) transverse drag coefficients of the links (N s/m).

        Returns
        -------
        Vavg, dVavg_dx, tauf, dtauf_dx : (N,) arrays (m/s, 1/s, N m, N).
        """
        theta = self.k * np.asarray(x) - self.omega * t
        sc = self.sinc_factor(h)
        mf = self.moment_factor(h)
        Vavg = self.A_f * sc * np.sin(theta)
        dV = self.A_f * sc * self.k * np.cos(theta)
        tauf = b_perp * self.A_f * mf * np.cos(theta)
        dtau = -b_perp * self.A_f * mf * self.k * np.sin(theta)
        return Vavg, dV, tauf, dtau
