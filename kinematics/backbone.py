"""Unit-speed backbone r(s, t) from a curvature law (Bhalla et al. 2013, §3.3.2).

.. math::

    \\theta(s,t) = \\int_0^s \\kappa\\,ds', \\quad
    x = \\int_0^s \\cos\\theta\\,ds', \\quad y = \\int_0^s \\sin\\theta\\,ds',

    \\theta_t = \\int_0^s \\kappa_t\\,ds', \\quad
    x_t = -\\int_0^s \\sin\\theta\\,\\theta_t\\,ds', \\quad
    y_t = \\int_0^s \\cos\\theta\\,\\theta_t\\,ds'.

Velocities are the analytic time derivatives of the integrals (κ_t includes
the ramp's derivative), never differences of positions in time.

Discretisation
--------------
The integrals are evaluated on a uniform *fine* grid of ``n_fine`` intervals
(``n_fine`` even) with SciPy's cumulative Simpson rule
(:func:`scipy.integrate.cumulative_simpson`), fourth order in ``L/n_fine``
(asserted in ``tests/kinematics/test_backbone.py``); all times are done at
once (arrays ``(n_t, n_fine + 1)``). Values at arbitrary ``s`` are obtained by
cubic Hermite interpolation using the exact s-derivatives
(``x_s = cos θ``, ``y_s = sin θ``, ``θ_s = κ``, ``θ_ts = κ_t``,
``x_ts = -sin θ θ_t``, ``y_ts = cos θ θ_t``), also fourth order. With the
default ``n_fine = 1024`` and the gaits of the paper the error in positions is
below 1e-9 L (measured against an adaptive ODE reference in the tests).

Frame: head-anchored. ``r(0, t) = 0`` and ``θ(0, t) = 0`` (head tangent along
+x); the body lies roughly along +x and swims head first, towards −x. Other
frames: :mod:`kinematics.frames`.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from scipy.integrate import cumulative_simpson
from scipy.interpolate import CubicHermiteSpline

from undulate_shared.validation import ParameterError, require_int

DEFAULT_N_FINE = 1024
_FIELDS = ("x", "y", "theta", "x_t", "y_t", "theta_t")


@dataclass(frozen=True)
class MidlineState:
    """Backbone positions, tangent angle and their time derivatives.

    Attributes
    ----------
    s : (n_s,) arclength from the head (m).
    t : float, or (n_t,) times (s).
    x, y : (n_s,) or (n_t, n_s) positions (m).
    theta : tangent angle from +x (rad), counter-clockwise positive.
    x_t, y_t : velocities at fixed s (m/s).
    theta_t : angular velocity of the tangent (rad/s).
    frame : name of the frame the state is expressed in.
    """

    s: np.ndarray
    t: float | np.ndarray
    x: np.ndarray
    y: np.ndarray
    theta: np.ndarray
    x_t: np.ndarray
    y_t: np.ndarray
    theta_t: np.ndarray
    frame: str = "head"

    def with_fields(self, **kw) -> MidlineState:
        """Copy with some fields replaced."""
        return replace(self, **kw)

    def at(self, k: int) -> MidlineState:
        """The state at the k-th time of a series."""
        t = np.atleast_1d(self.t)
        return replace(self, t=float(t[k]), **{n: getattr(self, n)[k] for n in _FIELDS})


def quadrature_weights(s: np.ndarray) -> np.ndarray:
    """Weights ``q`` with ``sum(q * g) ≈ ∫ g ds`` over the samples ``s``.

    Composite Simpson if ``s`` is uniform with an even number (≥ 2) of
    intervals, the trapezoid rule otherwise. Shape ``(n_s,)``, metres.
    """
    s = np.asarray(s, dtype=float)
    n = s.size - 1
    if n < 1:
        return np.ones(1)
    ds = np.diff(s)
    if n % 2 == 0 and np.allclose(ds, ds[0], rtol=1e-10, atol=0.0):
        q = np.empty(n + 1)
        q[0] = q[-1] = 1.0
        q[1:-1:2] = 4.0
        q[2:-1:2] = 2.0
        return q * ds[0] / 3.0
    q = np.zeros(n + 1)
    q[:-1] += 0.5 * ds
    q[1:] += 0.5 * ds
    return q


def integrate_fine(law, t, n_fine: int = DEFAULT_N_FINE) -> MidlineState:
    """Backbone on the uniform fine grid ``s = linspace(0, L, n_fine + 1)``.

    Parameters
    ----------
    law : object with ``L`` and vectorised ``kappa(s, t)``, ``kappa_t(s, t)``.
    t : (n_t,) times (s) (a scalar gives arrays of shape ``(1, n_fine + 1)``).
    n_fine : even number of intervals, ≥ 2.

    Returns
    -------
    MidlineState with arrays of shape ``(n_t, n_fine + 1)`` (head frame).
    """
    n_fine = require_int("n_fine", n_fine, 2)
    if n_fine % 2:
        raise ParameterError(f"n_fine must be even, got {n_fine}")
    t = np.atleast_1d(np.asarray(t, dtype=float))
    s = np.linspace(0.0, law.L, n_fine + 1)
    h = s[1] - s[0]
    S, T = s[None, :], t[:, None]
    # The integrands are stacked so that each cumulative_simpson call does several
    # (row by row, the same arithmetic: bit-identical to one call per field; with the
    # stacked resampling the backbone at one time costs about half, see
    # benchmarks/bench_backbone.py).
    kap = np.empty((2, t.size, s.size))
    kap[0] = law.kappa(S, T)
    kap[1] = law.kappa_t(S, T)
    theta, theta_t = cumulative_simpson(kap, dx=h, axis=-1, initial=0.0)
    c, sn = np.cos(theta), np.sin(theta)
    x, y, x_t, y_t = cumulative_simpson(np.stack([c, sn, -sn * theta_t, c * theta_t]),
                                        dx=h, axis=-1, initial=0.0)
    if not np.all(np.isfinite(x)) or not np.all(np.isfinite(y_t)):
        bad = np.argwhere(~np.isfinite(x + y_t))[0]
        raise FloatingPointError(f"non-finite backbone at t={t[bad[0]]:g}, s={s[bad[1]]:g}")
    return MidlineState(s, t, x, y, theta, x_t, y_t, theta_t, "head")


def resample(fine: MidlineState, law, s) -> MidlineState:
    """Interpolate a fine-grid state to the arclengths ``s`` (cubic Hermite).

    The exact s-derivatives of every field are used, so the interpolation is
    fourth order in the fine spacing. ``s`` must lie in ``[0, L]``.
    """
    s = np.asarray(s, dtype=float)
    if s.ndim != 1 or s.size < 1:
        raise ParameterError("s must be a non-empty 1-D array")
    if np.any(np.diff(s) < 0):
        raise ParameterError("s must be sorted")
    if s[0] < -1e-12 * law.L or s[-1] > law.L * (1 + 1e-12):
        raise ParameterError(f"s must lie in [0, L={law.L}]")
    sf = fine.s
    T = np.atleast_1d(fine.t)[:, None]
    kap = np.broadcast_to(law.kappa(sf[None, :], T), fine.x.shape)
    kap_t = np.broadcast_to(law.kappa_t(sf[None, :], T), fine.x.shape)
    c, sn = np.cos(fine.theta), np.sin(fine.theta)
    # the exact s-derivatives of the fields, in the order of _FIELDS
    derivs = np.stack([c, sn, kap, -sn * fine.theta_t, c * fine.theta_t, kap_t])
    values = np.stack([getattr(fine, name) for name in _FIELDS])
    out = CubicHermiteSpline(sf, values, derivs, axis=-1)(s)   # one spline for all fields
    return MidlineState(s, fine.t, frame=fine.frame, **dict(zip(_FIELDS, out, strict=True)))


def _check_s(s, L):
    s = np.asarray(s, dtype=float)
    if s.ndim != 1 or s.size < 2:
        raise ParameterError("s must be a 1-D array with at least 2 points")
    if np.any(np.diff(s) <= 0):
        raise ParameterError("s must be strictly increasing")
    if abs(s[0]) > 1e-12 * L or abs(s[-1] - L) > 1e-9 * L:
        raise ParameterError(f"s must run from 0 to L={L}, got [{s[0]}, {s[-1]}]")
    return s


def midline(law, s, t: float, n_fine: int = DEFAULT_N_FINE) -> MidlineState:
    """Head-frame backbone at one time.

    Parameters
    ----------
    law : :class:`kinematics.curvature_law.CurvatureLaw` (or any object with
        ``L``, ``kappa``, ``kappa_t``).
    s : (n_s,) sorted arclengths with ``s[0] = 0`` and ``s[-1] = L`` (m).
    t : time (s).
    n_fine : intervals of the internal quadrature grid.

    Returns
    -------
    MidlineState with ``x, y, theta, x_t, y_t, theta_t`` of shape ``(n_s,)``.
    """
    s = _check_s(s, law.L)
    fine = integrate_fine(law, np.array([float(t)]), n_fine)
    st = resample(fine, law, s)
    return st.at(0)


def backbone(law, s, t, frame: str = "head", weights=None, n_fine: int = DEFAULT_N_FINE,
             n_psi: int = 256) -> MidlineState:
    """Backbone at many times, in a chosen frame.

    Parameters
    ----------
    law : curvature law.
    s : (n_s,) sorted arclengths from 0 to L (m).
    t : (n_t,) increasing times (s).
    frame : ``"head"``, ``"com"`` or ``"momentum-free"`` (see
        :mod:`kinematics.frames`).
    weights : (n_s,) point masses for the frame (default: quadrature weights
        of ``s``, i.e. uniform line density).
    n_psi : samples per period of the rigid rotation rate ω(t) in the
        momentum-free frame; ψ = ∫ω dt by cumulative Simpson on that uniform
        grid, then cubic Hermite interpolation (ψ' = ω) to ``t``: fourth order
        in ``1/(n_psi f)`` (checked in the tests through ``r_t`` against
        centred differences of ``r``).

    Returns
    -------
    MidlineState with arrays of shape ``(n_t, n_s)``.
    """
    from kinematics.frames import FRAMES, rotation_rate, to_frame
    from undulate_shared.validation import require_choice

    require_choice("frame", frame, FRAMES)
    n_psi = require_int("n_psi", n_psi, 8)
    s = _check_s(s, law.L)
    t = np.atleast_1d(np.asarray(t, dtype=float))
    if t.size > 1 and np.any(np.diff(t) <= 0):
        raise ParameterError("t must be strictly increasing")
    state = resample(integrate_fine(law, t, n_fine), law, s)
    if frame != "momentum-free":
        return to_frame(state, frame, weights)
    psi = None
    if t.size > 1:
        n_dense = 2 * int(np.ceil(0.5 * n_psi * law.f * (t[-1] - t[0]))) + 1
        td = np.linspace(t[0], t[-1], max(n_dense, 3))
        omega = np.concatenate([
            rotation_rate(resample(integrate_fine(law, td[i:i + 64], n_fine), law, s), weights)
            for i in range(0, td.size, 64)
        ])
        from scipy.integrate import cumulative_simpson

        psi_d = cumulative_simpson(omega, x=td, initial=0.0)
        psi = CubicHermiteSpline(td, psi_d, omega)(t)
    return to_frame(state, frame, weights, psi=psi)
