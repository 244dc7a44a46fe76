"""Curvature law of the Kern & Koumoutsakos (2006) eel (Bhalla et al. 2013, Eq. 55).

.. math::

    \\kappa(s, t) = K(s)\\,\\sin\\bigl(2\\pi[f t - \\tau(s)]\\bigr)\\,\\tanh(\\pi f t),

with :math:`K(s)` the cubic polynomial through :math:`(0, K_0)`,
:math:`(L/3, K_1)`, :math:`(2L/3, K_2)`, :math:`(L, K_3)` and
:math:`\\tau(s) = s\\,\\tau_{tail}/L`. The gait parameters :math:`K_i` are given in
units of :math:`1/L` (so :math:`K(s)` in 1/m is ``K_i / L``) and
:math:`\\tau_{tail}` is dimensionless (the number of wavelengths on the body).

Conventions
-----------
* ``s`` is arclength from the head (``s = 0``) to the tail (``s = L``), metres.
* Curvature is signed: positive means the tangent turns counter-clockwise as
  ``s`` increases (:math:`\\kappa = \\partial\\theta/\\partial s`).
* The phase :math:`f t - s\\tau_{tail}/L` is constant on ``s = L (f t - c)/
  \\tau_{tail}``, so the wave runs from head to tail at speed
  :math:`L f/\\tau_{tail}` and the swimmer moves head first.
* The ramp :math:`\\tanh(\\pi f t)` (switch off with ``ramp=False``) starts the
  body straight at ``t = 0``; :meth:`CurvatureLaw.kappa_t` includes its
  derivative :math:`\\pi f\\,\\mathrm{sech}^2(\\pi f t)`.

The named gaits (§3.3.2: ``G0``, ``G1`` and the optimised ``G2``, ``Gglobal``) and
the config's extra gaits are in the registry :mod:`kinematics.gaits`.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from undulate_shared.validation import ParameterError, require_positive, require_range

#: Bounds of the search (Bhalla et al. 2013 §3.3.2, after Kern & Koumoutsakos 2006).
K_BOUNDS = (0.0, 2.0 * math.pi)
TAU_BOUNDS = (1.4, 1.73)
PARAM_NAMES = ("K0", "K1", "K2", "K3", "tau_tail")


@dataclass(frozen=True)
class Gait:
    """The five control parameters of Eq. (55).

    Attributes
    ----------
    K0, K1, K2, K3 : float
        Curvature amplitude at ``s = 0, L/3, 2L/3, L`` in units of ``1/L``
        (dimensionless), each in ``[0, 2π]``.
    tau_tail : float
        Phase lag of the tail in periods (dimensionless), in ``[1.4, 1.73]``.
    """

    K0: float
    K1: float
    K2: float
    K3: float
    tau_tail: float

    def __post_init__(self) -> None:
        for name in PARAM_NAMES[:4]:
            object.__setattr__(self, name, require_range(name, getattr(self, name), *K_BOUNDS))
        object.__setattr__(self, "tau_tail", require_range("tau_tail", self.tau_tail, *TAU_BOUNDS))

    @property
    def params(self) -> tuple[float, float, float, float, float]:
        """``(K0, K1, K2, K3, tau_tail)``."""
        return (self.K0, self.K1, self.K2, self.K3, self.tau_tail)

    def as_dict(self) -> dict[str, float]:
        """``{"K0": ..., ..., "tau_tail": ...}``."""
        return asdict(self)

    @classmethod
    def from_params(cls, params) -> Gait:
        """Build from a sequence of five numbers or a mapping with the five names."""
        if isinstance(params, dict):
            missing = [n for n in PARAM_NAMES if n not in params]
            if missing:
                raise ParameterError(f"gait parameters missing: {', '.join(missing)}")
            return cls(*(params[n] for n in PARAM_NAMES))
        vals = list(params)
        if len(vals) != 5:
            raise ParameterError(f"a gait needs 5 parameters (K0 K1 K2 K3 tau_tail), got {len(vals)}")
        return cls(*vals)


# The named gaits (G0, G1 and the optimised G2, Gglobal) live in :mod:`kinematics.gaits`.


def cubic_coefficients(K: np.ndarray | tuple, L: float) -> np.ndarray:
    """Monomial coefficients ``c`` of the cubic through ``(jL/3, K_j/L)``, j = 0..3.

    Returns ``c`` (4,) such that ``K(s) = c0 + c1 s + c2 s^2 + c3 s^3`` in 1/m.
    """
    nodes = np.array([0.0, 1.0, 2.0, 3.0]) * (L / 3.0)
    V = np.vander(nodes, 4, increasing=True)
    return np.linalg.solve(V, np.asarray(K, dtype=float) / L)


class CurvatureLaw:
    """Curvature κ(s, t) of Eq. (55) and its time derivative.

    Parameters
    ----------
    gait : :class:`Gait`.
    L : body length (m), > 0.
    f : wave frequency (Hz), > 0.
    ramp : multiply by ``tanh(π f t)`` (Eq. 55) or not.
    """

    def __init__(self, gait: Gait, L: float = 1.0, f: float = 1.0, ramp: bool = True):
        if not isinstance(gait, Gait):
            raise ParameterError(f"gait must be a Gait, got {type(gait).__name__}")
        self.gait = gait
        self.L = require_positive("L", L)
        self.f = require_positive("f", f)
        self.ramp = bool(ramp)
        self._c = cubic_coefficients(gait.params[:4], self.L)

    def __repr__(self) -> str:
        return f"CurvatureLaw({self.gait!r}, L={self.L}, f={self.f}, ramp={self.ramp})"

    def amplitude(self, s):
        """K(s) in 1/m (cubic through the four control values)."""
        s = np.asarray(s, dtype=float)
        c = self._c
        return c[0] + s * (c[1] + s * (c[2] + s * c[3]))

    def _ramp(self, t):
        if not self.ramp:
            return np.ones_like(t), np.zeros_like(t)
        th = np.tanh(math.pi * self.f * t)
        return th, math.pi * self.f * (1.0 - th * th)

    def _phase(self, s, t):
        return 2.0 * math.pi * (self.f * t - s * self.gait.tau_tail / self.L)

    def kappa(self, s, t):
        """κ(s, t) in 1/m; ``s`` (m) and ``t`` (s) broadcast together."""
        s = np.asarray(s, dtype=float)
        t = np.asarray(t, dtype=float)
        r, _ = self._ramp(t)
        return self.amplitude(s) * np.sin(self._phase(s, t)) * r

    def kappa_t(self, s, t):
        """∂κ/∂t in 1/(m s), including the ramp's derivative."""
        s = np.asarray(s, dtype=float)
        t = np.asarray(t, dtype=float)
        r, dr = self._ramp(t)
        ph = self._phase(s, t)
        w = 2.0 * math.pi * self.f
        return self.amplitude(s) * (w * np.cos(ph) * r + np.sin(ph) * dr)
