"""Frequency-domain periodic response of the leading-order chain (fast path for Eq. 24).

With the linear Lighthill drag the leading-order transverse and rotational
equations (Eqs. 18-19, joint forces linearised, free ends) are linear with
constant coefficients,

    M z'' + C z' + K z = F(t),   z = (y_0, phi_0, y_1, phi_1, ..., y_{N-1}, phi_{N-1}),

and the preferred curvature enters only the forcing: the muscle moment of
Eq. 6 contributes ``-EJ_j kappa_j`` to the rotational equation of link j and
``+EJ_j kappa_j`` to that of link j+1 (the forcing vector of Eq. 52). We
expand the steady (un-ramped) curvature of one period in harmonics,
``kappa_j(t) = sum_n Re(kh_{j,n} e^{i n w t})`` (FFT of ``n_time`` samples),
and solve for each harmonic the complex banded system
``(-n^2 w^2 M + i n w C + K) zh_n = Fh_n`` (interleaved unknowns: bandwidth 3;
``scipy.linalg.solve_banded``). The mean (n = 0) carries no velocity and is
skipped. Then ``<v_i phi_i> = sum_n Re(i n w yh_{i,n} conj(phih_{i,n})) / 2``
and the swimming speed follows from the axial balance (Eq. 24, general form
``U = sum_i db_i <v_i phi_i> / sum_i b_par,i``). Signs as in
:mod:`reduced_model.simulate` (U signed along +x; head-first is -x).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import solve_banded

from undulate_shared.validation import ParameterError, require_int

from .actuation import TravellingWave
from .params import ChainParams


def _banded(params: ChainParams, w: float) -> np.ndarray:
    """Banded (l = u = 3) complex matrix -w^2 M + i w C + K of the (y, phi) system."""
    n, h, K = params.N, params.h, params.K
    h2 = 0.5 * h
    m, I, EJ, dl = params.m, params.I, params.EJ, params.delta_arr
    bp, _ = params.lighthill_coefficients()
    nn = 2 * n
    ab = np.zeros((7, nn), dtype=complex)

    def add(r, c, val):
        ab[3 + r - c, c] += val

    for i in range(n):
        add(2 * i, 2 * i, -(w**2) * m[i] + 1j * w * bp[i])
        add(2 * i + 1, 2 * i + 1, -(w**2) * I[i])
    for j in range(n - 1):
        ya, pa, yb, pb = 2 * j, 2 * j + 1, 2 * j + 2, 2 * j + 3
        # F_j = K (y_b - y_a - h/2 (phi_b + phi_a)); coefficients of F_j:
        coef = ((yb, K), (ya, -K), (pb, -K * h2), (pa, -K * h2))
        for col, cval in coef:
            # m y_a'' = ... + F_j  ->  row ya gets -F_j on the left
            add(ya, col, -cval)
            # m y_b'' = ... - F_j  ->  row yb gets +F_j
            add(yb, col, cval)
            # I phi'' = ... + h/2 F_j for both links
            add(pa, col, -h2 * cval)
            add(pb, col, -h2 * cval)
        # M_j = (EJ_j + i w delta_j)(phi_b - phi_a)/h - EJ_j kappa_j: +M_j on a, -M_j on b
        g = (EJ[j] + 1j * w * dl[j]) / h
        add(pa, pb, -g)
        add(pa, pa, g)
        add(pb, pb, g)
        add(pb, pa, -g)
    return ab


@dataclass
class PeriodicResponse:
    """Steady periodic response of the leading-order (y, phi) system.

    Attributes
    ----------
    harmonics : (n_h,) harmonic numbers n (frequency n f).
    y_hat, phi_hat : (n_h, N) complex amplitudes (m, rad): ``y(t) = sum Re(y_hat e^{i n w t})``.
    params : the body.
    """

    harmonics: np.ndarray
    y_hat: np.ndarray
    phi_hat: np.ndarray
    params: ChainParams

    @property
    def omega(self) -> np.ndarray:
        """(n_h,) angular frequencies n 2 pi f (rad/s)."""
        return 2 * np.pi * self.params.f * self.harmonics

    @property
    def v_hat(self) -> np.ndarray:
        """(n_h, N) transverse velocity amplitudes (m/s)."""
        return 1j * self.omega[:, None] * self.y_hat

    def mean_v_phi(self) -> np.ndarray:
        """(N,) <v_i phi_i> over a period (m/s)."""
        return 0.5 * np.sum(np.real(self.v_hat * np.conj(self.phi_hat)), axis=0)

    def alpha(self) -> float:
        """sum_i <v_i phi_i> / N (m/s)."""
        return float(np.sum(self.mean_v_phi()) / self.params.N)

    def speed(self) -> float:
        """Eq. 24 steady speed (m/s, signed along +x)."""
        bp, bl = self.params.lighthill_coefficients()
        return float(np.sum((bp - bl) * self.mean_v_phi()) / np.sum(bl))

    def U_over_Uw(self) -> float:
        """Steady forward speed over L f, positive head-first (toward -x)."""
        return -self.speed() / self.params.U_w

    def evaluate(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """y, phi, v at times t: each (n_t, N)."""
        t = np.asarray(t, float)
        e = np.exp(1j * np.outer(t, self.omega))  # (n_t, n_h)
        return (np.real(e @ self.y_hat), np.real(e @ self.phi_hat), np.real(e @ self.v_hat))


def periodic_response(params: ChainParams, actuation=None, n_time: int = 64) -> PeriodicResponse:
    """Solve the leading-order chain's periodic response harmonic by harmonic.

    Parameters
    ----------
    params : body (drag must be ``"lighthill"``).
    actuation : provides ``kappa_steady(params, t)``; ``None`` = travelling wave (params.B).
    n_time : samples of one period used to expand kappa in harmonics
        (harmonics 1 .. n_time/2 - 1 are kept).
    """
    if params.drag != "lighthill":
        raise ParameterError("the frequency-domain solve needs drag='lighthill' (linear drag)")
    n_time = require_int("n_time", n_time, 4, None)
    act = TravellingWave() if actuation is None else actuation
    f = params.f
    ts = np.arange(n_time) / (n_time * f)
    kap = np.array([act.kappa_steady(params, t) for t in ts])  # (n_time, N-1)
    kh = np.fft.rfft(kap, axis=0) * (2.0 / n_time)  # kappa = sum Re(kh_n e^{+i n w t})
    # rfft uses e^{-i...}; x_m = (1/M) sum X_n e^{+2 pi i n m / M}: amplitude 2 X_n / M
    nmax = n_time // 2 - 1
    harmonics = np.arange(1, nmax + 1)
    keep = [nh for nh in harmonics if np.max(np.abs(kh[nh])) > 1e-14 * max(1.0, np.max(np.abs(kh)))]
    n = params.N
    EJ = params.EJ
    yh = np.zeros((len(keep), n), complex)
    ph = np.zeros((len(keep), n), complex)
    for k, nh in enumerate(keep):
        w = 2 * np.pi * f * nh
        ab = _banded(params, w)
        rhs = np.zeros(2 * n, complex)
        # muscle forcing: -EJ_j kappa_j on link j, +EJ_j kappa_j on link j+1 (right-hand side)
        fj = EJ[:-1] * kh[nh]
        rhs[1 : 2 * n - 1 : 2] += -fj
        rhs[3 : 2 * n : 2] += fj
        z = solve_banded((3, 3), ab, rhs)
        yh[k] = z[0::2]
        ph[k] = z[1::2]
    return PeriodicResponse(np.asarray(keep, int), yh, ph, params)
