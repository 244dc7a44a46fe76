"""Prescribed-midline kinematics of Carling, Williams & Bowtell (1998), IBAMR's eel2d example.

The midline's lateral displacement (Carling, Williams & Bowtell 1998, J. Exp. Biol.
201:3143; the ``body_shape_equation`` of IBAMR's ``examples/ConstraintIB/eel2d/input2d``)
is a travelling wave of wavelength ``lambda = L`` whose amplitude grows linearly to
``a L = 0.125 L`` at the tail:

.. math::

    Y(s, t) = a L \\,\\frac{s/L + c}{1 + c}\\, \\sin\\bigl(2\\pi (s/\\lambda - f t)\\bigr)
    \\, r(t), \\qquad a = 0.125, \\; c = 0.03125,

with ``r(t) = tanh(pi f t)`` if ``ramp`` else 1 (IBAMR's example has no ramp: the body starts
bent, in fluid at rest). The peak lateral speed of the tail is ``2 pi f a L`` (0.785 m/s for
``L = 1``, ``f = 1``: IBAMR's ``0.785``, so its ``Re = 5609`` is based on that speed). IBAMR
writes the phase as ``2 pi X_0 - (0.785/0.125) T``, i.e. ``f = 0.99949`` Hz; we use ``f``
exactly (the case's ``f = 1``).

Two midlines are offered (``MIDLINES``):

``"inextensible"`` (the ``carling`` kinematics)
    ``Y`` is the lateral displacement of the material point at *arclength* ``s``, and the
    axial position follows from ``ds^2 = dx^2 + dy^2``:
    ``x(s, t) = int_0^s sqrt(1 - Y_s^2) ds'``, ``y = Y``; tangent angle
    ``theta = asin(Y_s)``; velocities ``y_t = Y_t``,
    ``x_t = -int_0^s Y_s Y_st / sqrt(1 - Y_s^2) ds'``, ``theta_t = Y_st / sqrt(1 - Y_s^2)``
    (all analytic derivatives). The body keeps its length exactly and its tail's lateral
    amplitude is exactly ``a L``; its axial extent shrinks slightly as it bends (needs
    ``|Y_s| < 1``: about 0.8 at the tail for these constants, checked).
``"graph"`` (the ``carling-graph`` kinematics: IBAMR's example as it ships)
    ``x = s``, ``y = Y(s, t)``, ``theta = 0``: every section keeps its axial position and
    moves only laterally (cross-sections stay along the lab ``y`` axis). The midline
    stretches as it bends (its length is ``int sqrt(1 + Y_s^2) ds``, about 1.12 L at the
    largest), which IBAMR's ``IBEELKinematics`` does as well (its ``setShape`` puts the
    points of section ``s`` at ``(s, Y + j h)``).

Discretisation (inextensible): the two integrals are taken on a uniform fine grid of
``n_fine`` intervals with SciPy's cumulative Simpson rule (fourth order) and resampled to the
requested ``s`` by cubic Hermite interpolation with the exact s-derivatives ``x_s`` and
``x_ts`` (fourth order, as :mod:`kinematics.backbone`); ``y``, ``theta`` and their rates are
evaluated exactly at ``s``.

Frame: head at ``x = 0``, body along +x, swimming head first toward -x (as
:mod:`kinematics.backbone`); the head is not pinned laterally (``y(0, t) = Y(0, t)``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import cumulative_simpson
from scipy.interpolate import CubicHermiteSpline

from kinematics.backbone import MidlineState
from undulate_shared.validation import ParameterError, require_choice, require_int, require_positive

MIDLINES = ("inextensible", "graph")
#: The ``body.kinematics`` names of the run configuration that mean a Carling midline, and
#: the midline each stands for (``curvature``, the other value, is the curvature law).
BODY_KINEMATICS = {"carling": "inextensible", "carling-graph": "graph"}
#: Carling, Williams & Bowtell (1998) / IBAMR eel2d constants: tail amplitude (in L), the
#: amplitude's head offset, the wavelength (in L).
TAIL_AMPLITUDE = 0.125
HEAD_OFFSET = 0.03125
WAVELENGTH = 1.0


@dataclass(frozen=True)
class CarlingKinematics:
    """The Carling midline (module docstring).

    Attributes
    ----------
    L : body length (m).   f : tail-beat frequency (Hz).
    ramp : multiply the displacement by ``tanh(pi f t)``.
    midline_kind : ``"inextensible"`` or ``"graph"``.
    n_fine : even number of intervals of the internal quadrature grid (inextensible).
    """

    L: float = 1.0
    f: float = 1.0
    ramp: bool = False
    midline_kind: str = "inextensible"
    n_fine: int = 1024

    def __post_init__(self):
        object.__setattr__(self, "L", require_positive("L", self.L))
        object.__setattr__(self, "f", require_positive("f", self.f))
        if not isinstance(self.ramp, bool):
            raise ParameterError(f"ramp must be true or false, got {self.ramp!r}")
        require_choice("midline_kind", self.midline_kind, MIDLINES)
        n = require_int("n_fine", self.n_fine, 2)
        if n % 2:
            raise ParameterError(f"n_fine must be even, got {n}")
        s = np.linspace(0.0, self.L, 4097)
        slope = max(np.abs(self.lateral(s, t)[1]).max() for t in np.linspace(0, 1 / self.f, 65))
        if self.midline_kind == "inextensible" and slope >= 1.0:
            raise ParameterError(f"the Carling midline's slope |Y_s| reaches {slope:.3g} >= 1: "
                                 "it cannot be made inextensible")

    @property
    def tail_speed(self) -> float:
        """Peak lateral speed of the tail ``2 pi f a L`` (m/s)."""
        return 2.0 * math.pi * self.f * TAIL_AMPLITUDE * self.L

    def _ramp(self, t):
        if not self.ramp:
            return np.ones_like(t), np.zeros_like(t)
        th = np.tanh(math.pi * self.f * t)
        return th, math.pi * self.f * (1.0 - th * th)

    def lateral(self, s, t):
        """``Y, Y_s, Y_t, Y_st`` (m, 1, m/s, 1/s) at arclengths ``s`` (m) and times ``t`` (s),
        broadcast together."""
        s = np.asarray(s, dtype=float)
        t = np.asarray(t, dtype=float)
        L, c = self.L, HEAD_OFFSET
        amp = TAIL_AMPLITUDE * L * (s / L + c) / (1.0 + c)
        amp_s = TAIL_AMPLITUDE / (1.0 + c)
        k = 2.0 * math.pi / (WAVELENGTH * L)
        w = 2.0 * math.pi * self.f
        ph = k * s - w * t
        sn, cs = np.sin(ph), np.cos(ph)
        r, dr = self._ramp(t)
        Y = amp * sn * r
        Ys = (amp_s * sn + amp * k * cs) * r
        Yt = amp * (-w * cs * r + sn * dr)
        Yst = amp_s * (-w * cs * r + sn * dr) + amp * k * (w * sn * r + cs * dr)
        return Y, Ys, Yt, Yst

    def midline(self, s, t: float) -> MidlineState:
        """The midline at one time (arrays of shape ``(n_s,)``), frame ``"carling"``.

        Parameters
        ----------
        s : (n_s,) sorted arclengths in ``[0, L]`` (m).   t : time (s).
        """
        s = np.asarray(s, dtype=float)
        if s.ndim != 1 or s.size < 1 or np.any(np.diff(s) < 0):
            raise ParameterError("s must be a sorted non-empty 1-D array")
        if s[0] < -1e-12 * self.L or s[-1] > self.L * (1 + 1e-12):
            raise ParameterError(f"s must lie in [0, L={self.L}]")
        t = float(t)
        Y, Ys, Yt, Yst = self.lateral(s, t)
        if self.midline_kind == "graph":
            z = np.zeros_like(s)
            return MidlineState(s, t, s.copy(), Y, z, z.copy(), Yt, z.copy(), "carling")
        sf = np.linspace(0.0, self.L, self.n_fine + 1)
        _, Ysf, _, Ystf = self.lateral(sf, t)
        cf = np.sqrt(1.0 - Ysf * Ysf)
        dxt = -Ysf * Ystf / cf
        xf, xtf = cumulative_simpson(np.stack([cf, dxt]), dx=sf[1] - sf[0], axis=-1,
                                     initial=0.0)
        x, x_t = CubicHermiteSpline(sf, np.stack([xf, xtf]), np.stack([cf, dxt]), axis=-1)(s)
        c = np.sqrt(1.0 - Ys * Ys)
        return MidlineState(s, t, x, Y, np.arcsin(Ys), x_t, Yt, Yst / c, "carling")
