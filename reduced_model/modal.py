"""Modal analysis of the linear transverse/rotational chain (Bhalla et al. 2013, Eqs. 49-54).

Discretisation and conventions
------------------------------
Links ``i = 0 .. N-1`` (0-based; the paper counts from 1) have centres at
arclength ``s_i = (i + 1/2) h`` from the head and joints ``j = 0 .. N-2`` at
``s = (j + 1) h``; joint ``j`` joins links ``j`` and ``j+1``.  The linear
(leading-order) transverse and rotational equations, Eqs. (18)-(19) with the
muscle moment of Eq. (6) and the linear Lighthill drag ``-b_perp v_i``, are

    m_i  v_i'     = -b_perp,i v_i + F_i - F_{i-1}                          (19)
    I_i omega_i'  = M_i - M_{i-1} + (h/2) (F_i + F_{i-1})                  (18)
    F_j = K (y_{j+1} - y_j - h/2 phi_{j+1} - h/2 phi_j)                    (5, linearised)
    M_j = EJ_j ((phi_{j+1} - phi_j)/h - kappa_j) + delta_j (omega_{j+1} - omega_j)/h   (6)

with free ends (``F_{-1} = F_{N-1} = M_{-1} = M_{N-1} = 0``).  In positions
``q = (y_0..y_{N-1}, phi_0..phi_{N-1})`` this is

    [M] q'' + [C] q' + [K] q = F(t),

with ``[M] = diag(m, I)`` (Eq. 51), ``[K] = K_pen G^T G + blockdiag(0, D^T diag(EJ/h) D)``
(``G = [D, -h S]``, ``D`` the joint difference, ``S`` the joint average) and
``[C] = blockdiag(diag(b_perp), D^T diag(delta/h) D)``.  The forcing is
Eq. (52): zero transverse force and torques ``T_i - T_{i-1}`` with
``T_j = -EJ_j kappa_j``.

*Our choice* (documented): the paper writes Eq. (49) in the velocities
``X = (V, w)`` after differentiating once, with its ``[C]``, ``[K]`` on the
right-hand side (so they are the negatives of ours).  We write the same system
in the positions; the first-order operator ``A = [[0, I], [-M^-1 K, -M^-1 C]]``
(Eq. 53) is the same matrix, so the eigenvalues, which are what matter, are
identical.  Our state is ``Y = (y, phi, v, omega)`` of length ``4N``.

The drag is always the linear Lighthill drag of Eq. (9) (``params.lighthill_coefficients()``)
whatever ``params.drag`` says, since Taylor's law (Eq. 7) has no linearisation at rest;
only the normal coefficient enters.  The rotational damping comes from ``delta`` only
(Eq. 18 has no drag moment).

Rigid-body modes are handled explicitly: ``[K]`` has the two-dimensional null space of
rigid translation ``(1, 0)`` and rigid rotation ``(s_i - L/2, 1)``; the states
``(r, 0)`` span an invariant subspace of ``A`` with eigenvalue exactly 0.  We deflate it
with an orthogonal change of basis and compute the other ``4N - 2`` eigenvalues from the
quotient operator, which stays accurate even when the drag vanishes (where the zero
eigenvalue of ``A`` is defective).  Each rigid mode also owns a second, real eigenvalue
(the drag decay of the rigid velocity, ``0`` without drag), so the modes add up as

    4N = 2 n_underdamped + n_real,   n_real = 2 (n_overdamped + n_rigid),
    2N = n_underdamped + n_overdamped + n_rigid.

The free-free Euler-Bernoulli beam modes (Fig. 8) are
``W_n(s) = cosh(beta s) + cos(beta s) - sigma_n (sinh(beta s) + sin(beta s))`` with
``cos(beta L) cosh(beta L) = 1`` solved numerically (4.7300, 7.8532, ...), and the
two rigid modes ``1`` and ``s - L/2``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.linalg as sla
from scipy.optimize import brentq

from undulate_shared.validation import ParameterError, require_int, require_positive

from .params import ChainParams

__all__ = [
    "ModalResult",
    "assemble_matrices",
    "beam_mode_shapes",
    "body_frame_deflection",
    "euler_bernoulli_roots",
    "euler_bernoulli_frequencies",
    "first_order_operator",
    "forced_response",
    "modal_analysis",
    "mode_weights",
    "project_on_beam_modes",
    "rigid_body_basis",
    "travelling_wave_kappa_hat",
]

#: Relative size of |Im(lambda)| / |lambda| below which an eigenvalue counts as real.
REAL_TOL = 1e-9
#: Eigenvalues of the deflated operator below ``ZERO_TOL * sqrt(||A||_1)`` (1/s) count as zero.
ZERO_TOL = 1e-8


def _difference_ops(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Joint difference ``D`` and joint average ``S``, both of shape (N-1, N)."""
    d = np.zeros((n - 1, n))
    s = np.zeros((n - 1, n))
    j = np.arange(n - 1)
    d[j, j], d[j, j + 1] = -1.0, 1.0
    s[j, j], s[j, j + 1] = 0.5, 0.5
    return d, s


def assemble_matrices(
    params: ChainParams, b_perp: np.ndarray | float | None = None
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Mass, damping and stiffness matrices of the linear chain in positions.

    Parameters
    ----------
    params : ChainParams
    b_perp : float or (N,) array, optional
        Normal drag coefficient per link (N s/m).  Default: Lighthill's Eq. (9)
        from ``params.lighthill_coefficients()``.

    Returns
    -------
    M, C, K : ndarray, each (2N, 2N)
        In kg (kg m^2), N s/m (N m s) and N/m (N m) for the y (phi) rows, ordered
        ``(y_0..y_{N-1}, phi_0..phi_{N-1})``; ``M q'' + C q' + K q = F``.
    """
    n, h = params.N, params.h
    if b_perp is None:
        b_perp = params.lighthill_coefficients()[0]
    b = np.broadcast_to(np.asarray(b_perp, dtype=float), (n,))
    if np.any(~np.isfinite(b)) or np.any(b < 0):
        raise ParameterError("b_perp must be finite and in [0, inf) for every link")
    d, s = _difference_ops(n)
    g = np.hstack([d, -h * s])  # joint gaps: g = D y - h S phi
    kmat = params.K * g.T @ g
    ej = params.EJ[: n - 1]
    dl = params.delta_arr[: n - 1]
    kmat[n:, n:] += d.T @ np.diag(ej / h) @ d
    cmat = np.zeros((2 * n, 2 * n))
    cmat[:n, :n] = np.diag(b)
    cmat[n:, n:] = d.T @ np.diag(dl / h) @ d
    mmat = np.diag(np.concatenate([params.m, params.I]))
    return mmat, cmat, kmat


def first_order_operator(mmat: np.ndarray, cmat: np.ndarray, kmat: np.ndarray) -> np.ndarray:
    """``A = [[0, I], [-M^-1 K, -M^-1 C]]`` of Eq. (53), shape (4N, 4N) (1/s, 1/s^2)."""
    n2 = mmat.shape[0]
    minv = np.diag(1.0 / np.diag(mmat))
    a = np.zeros((2 * n2, 2 * n2))
    a[:n2, n2:] = np.eye(n2)
    a[n2:, :n2] = -minv @ kmat
    a[n2:, n2:] = -minv @ cmat
    return a


def rigid_body_basis(params: ChainParams) -> np.ndarray:
    """Rigid translation and rotation in positions, shape (2N, 2) (columns not normalised)."""
    n, h = params.N, params.h
    sc = (np.arange(n) + 0.5) * h - 0.5 * params.L
    r = np.zeros((2 * n, 2))
    r[:n, 0] = 1.0
    r[:n, 1] = sc
    r[n:, 1] = 1.0
    return r


@dataclass(frozen=True)
class ModalResult:
    """Eigen-decomposition of the linear chain operator ``A`` (Eq. 53).

    Attributes
    ----------
    params : ChainParams
    A : (4N, 4N) first-order operator.
    eigenvalues : (4N,) complex, 1/s.  Order: the ``n_rigid`` exact zeros first, then
        the underdamped pairs by ascending ``|Im|`` (each as ``+i``, ``-i``), then the
        real eigenvalues by descending value (slowest decay first).
    eigenvectors : (4N, 4N) complex, column ``k`` belongs to ``eigenvalues[k]``, each of
        unit 2-norm; state order ``(y, phi, v, omega)``.
    n_rigid, n_underdamped, n_overdamped, n_real : mode counts (see module docstring).
    """

    params: ChainParams
    A: np.ndarray = field(repr=False)
    eigenvalues: np.ndarray = field(repr=False)
    eigenvectors: np.ndarray = field(repr=False)
    n_rigid: int
    n_underdamped: int
    n_overdamped: int
    n_real: int

    @property
    def underdamped_index(self) -> np.ndarray:
        """Columns of the ``+Im`` member of each underdamped pair, ascending frequency, (n_u,)."""
        return self.n_rigid + 2 * np.arange(self.n_underdamped)

    @property
    def omega(self) -> np.ndarray:
        """Damped natural frequencies ``|Im lambda|`` of the underdamped modes (rad/s), ascending."""
        return np.abs(self.eigenvalues[self.underdamped_index].imag)

    @property
    def omega_undamped(self) -> np.ndarray:
        """``|lambda|`` of the underdamped modes (rad/s): the undamped natural frequency of each pair."""
        return np.abs(self.eigenvalues[self.underdamped_index])

    @property
    def damping_ratio(self) -> np.ndarray:
        """``-Re(lambda)/|lambda|`` of the underdamped modes (dimensionless)."""
        lam = self.eigenvalues[self.underdamped_index]
        return -lam.real / np.abs(lam)

    @property
    def freq_hz(self) -> np.ndarray:
        """``omega / (2 pi)`` (Hz)."""
        return self.omega / (2 * np.pi)

    def mode_shape(self, k: int) -> np.ndarray:
        """Transverse displacement of underdamped mode ``k`` (0 = lowest) at the link centres.

        The complex eigenvector is turned so that its largest y entry is real and positive
        and scaled to a maximum of 1; the real part is returned, shape (N,), dimensionless.
        """
        k = require_int("k", k, 0, self.n_underdamped - 1)
        w = self.eigenvectors[: self.params.N, self.underdamped_index[k]]
        w = w / w[np.argmax(np.abs(w))]
        return w.real

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary (frequencies in rad/s and Hz, eigenvalues as real/imag lists)."""
        return {
            "N": self.params.N,
            "n_rigid": self.n_rigid,
            "n_underdamped": self.n_underdamped,
            "n_overdamped": self.n_overdamped,
            "n_real_eigenvalues": self.n_real,
            "omega": self.omega.tolist(),
            "freq_hz": self.freq_hz.tolist(),
            "omega_undamped": self.omega_undamped.tolist(),
            "damping_ratio": self.damping_ratio.tolist(),
            "eigenvalues": {
                "real": self.eigenvalues.real.tolist(),
                "imag": self.eigenvalues.imag.tolist(),
            },
            "units": {"omega": "rad/s", "freq_hz": "Hz", "eigenvalues": "1/s"},
        }


def modal_analysis(params: ChainParams, b_perp: np.ndarray | float | None = None) -> ModalResult:
    """Eigenvalues and eigenvectors of the unforced linear chain (Eqs. 49-54).

    Parameters
    ----------
    params : ChainParams
    b_perp : float or (N,) array, optional
        Normal drag per link (N s/m); default Lighthill's Eq. (9).

    Returns
    -------
    ModalResult
    """
    if not isinstance(params, ChainParams):
        raise ParameterError(f"params must be a ChainParams, got {type(params).__name__}")
    mmat, cmat, kmat = assemble_matrices(params, b_perp)
    a = first_order_operator(mmat, cmat, kmat)
    n4 = a.shape[0]
    r = rigid_body_basis(params)
    s_basis = np.vstack([r, np.zeros_like(r)])  # states (r, 0): A s = 0 exactly
    q, _ = np.linalg.qr(np.hstack([s_basis, np.eye(n4)]))  # q[:, :2] spans S
    q = q[:, :n4]
    s_orth, t = q[:, :2], q[:, 2:]
    a_q = t.T @ a @ t
    lam_q, z = sla.eig(a_q)
    # rigid velocities without drag give (semisimple) zeros of A_q; roundoff leaves them at
    # ~1e-10 1/s.  Treat |lambda| < ZERO_TOL sqrt(||A||_1) as exactly zero (real).
    zero_tol = ZERO_TOL * np.sqrt(np.linalg.norm(a, 1))
    lam_q = np.where(np.abs(lam_q) < zero_tol, 0.0, lam_q)
    coupling = s_orth.T @ a @ t  # (2, 4N-2)
    # full eigenvectors w = S alpha + T z with alpha = (S^T A T z) / lambda (lambda != 0)
    safe = np.where(lam_q != 0.0, lam_q, np.inf)
    alpha = (coupling @ z) / safe
    w_q = s_orth @ alpha + t @ z
    w_q /= np.linalg.norm(w_q, axis=0)

    is_complex = np.abs(lam_q.imag) > REAL_TOL * np.abs(lam_q)
    lam_q = np.where(is_complex, lam_q, lam_q.real + 0j)
    pos = np.flatnonzero(is_complex & (lam_q.imag > 0))
    neg = np.flatnonzero(is_complex & (lam_q.imag < 0))
    if pos.size != neg.size:
        raise RuntimeError("eigenvalues of a real operator did not come in conjugate pairs")
    pos = pos[np.argsort(lam_q[pos].imag)]
    neg = np.array([neg[np.argmin(np.abs(lam_q[neg] - np.conj(lam_q[p])))] for p in pos], dtype=int)
    real = np.flatnonzero(~is_complex)
    real = real[np.argsort(-lam_q[real].real)]
    order = np.concatenate([np.ravel(np.column_stack([pos, neg])), real]).astype(int)

    s_norm = s_orth  # exact rigid eigenvectors (orthonormal)
    eigenvalues = np.concatenate([np.zeros(2, complex), lam_q[order]])
    eigenvectors = np.hstack([s_norm.astype(complex), w_q[:, order]])
    n_pairs = pos.size
    n_real = 2 + real.size
    n_rigid = 2
    n_over = n_real // 2 - n_rigid
    return ModalResult(params=params, A=a, eigenvalues=eigenvalues, eigenvectors=eigenvectors,
                       n_rigid=n_rigid, n_underdamped=int(n_pairs), n_overdamped=int(n_over),
                       n_real=int(n_real))


# ----------------------------------------------------------------- forced response (Fig. 7b)
def travelling_wave_kappa_hat(params: ChainParams) -> np.ndarray:
    """Complex joint curvature amplitude of the linearised Eq. (11) wave, shape (N-1,) (1/m).

    ``y0 = B cos(2 pi s/L - 2 pi f t)`` gives ``kappa_j(t) = d^2 y0/ds^2 = Re(kappa_hat_j e^{i 2 pi f t})``
    with ``kappa_hat_j = -B (2 pi/L)^2 exp(-i 2 pi s_j/L)`` at the joints ``s_j = (j+1) h``
    (small-amplitude curvature; *our* linearisation for the linear modal problem).
    """
    k = 2 * np.pi / params.L
    sj = (np.arange(params.N - 1) + 1.0) * params.h
    return -params.B * k**2 * np.exp(-1j * k * sj)


def forcing_vector(params: ChainParams, kappa_hat: np.ndarray) -> np.ndarray:
    """Complex state forcing ``B_hat = (0, M^-1 F_hat)`` of Eqs. (52)-(53), shape (4N,).

    ``F_hat`` has zero transverse rows and torques ``T_i - T_{i-1}`` with ``T_j = -EJ_j kappa_j``.
    """
    n = params.N
    kappa_hat = np.asarray(kappa_hat, dtype=complex)
    if kappa_hat.shape != (n - 1,):
        raise ParameterError(f"kappa_hat must have shape ({n - 1},), got {kappa_hat.shape}")
    tj = -params.EJ[: n - 1] * kappa_hat
    torque = np.zeros(n, complex)
    torque[:-1] += tj
    torque[1:] -= tj
    out = np.zeros(4 * n, complex)
    out[3 * n:] = torque / params.I
    return out


def forced_response(modal: ModalResult, omega_f: float, kappa_hat: np.ndarray) -> np.ndarray:
    """Periodic response ``Y(t) = Re(Y_hat e^{i omega_f t})`` to harmonic muscle forcing.

    Solves ``(i omega_f I - A) Y_hat = B_hat`` exactly (the system is linear).

    Parameters
    ----------
    modal : ModalResult
    omega_f : float, forcing angular frequency (rad/s), > 0.
    kappa_hat : (N-1,) complex joint curvature amplitudes (1/m).

    Returns
    -------
    Y_hat : (4N,) complex, state order ``(y, phi, v, omega)``.
    """
    omega_f = require_positive("omega_f", omega_f)
    b = forcing_vector(modal.params, kappa_hat)
    n4 = modal.A.shape[0]
    return np.linalg.solve(1j * omega_f * np.eye(n4) - modal.A, b)


def mode_weights(modal: ModalResult, y_hat: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Project a periodic response on the eigenvectors of ``A`` (Fig. 7b).

    ``Y_hat = sum_k c_k w_k``.  The real response is ``Re(Y_hat e^{i w t})``; the part of it
    that a conjugate pair (``w_k``, ``conj(w_k)``) carries is ``Re(p_k e^{i w t})`` with
    ``p_k = c_k w_k + c_k' conj(w_k)``.  The *weight* of a mode is the amplitude of its
    transverse displacement: the root-mean-square over the links of ``|p_k[:N]|`` (m).

    Returns
    -------
    under : (n_underdamped,) float
        Weights (m) of the underdamped modes, ascending frequency.
    contributions : (4N, n_groups) complex
        Column ``g`` is ``p_g``; the groups are the rigid modes (one column holding both),
        the underdamped pairs, then the real eigenvalues one by one, so that
        ``contributions.sum(axis=1) == Y_hat``.
    """
    c = np.linalg.solve(modal.eigenvectors, y_hat)
    parts = modal.eigenvectors * c  # (4N, 4N)
    nr, nu = modal.n_rigid, modal.n_underdamped
    cols = [parts[:, :nr].sum(axis=1)]
    for k in range(nu):
        i0 = nr + 2 * k
        cols.append(parts[:, i0] + parts[:, i0 + 1])
    for i in range(nr + 2 * nu, parts.shape[1]):
        cols.append(parts[:, i])
    contrib = np.column_stack(cols)
    n = modal.params.N
    under = np.sqrt(np.mean(np.abs(contrib[:n, 1:1 + nu]) ** 2, axis=0))
    return under, contrib


# ----------------------------------------------------------- Euler-Bernoulli beam (Fig. 8)
def euler_bernoulli_roots(n_modes: int) -> np.ndarray:
    """First ``n_modes`` positive roots of ``cos(x) cosh(x) = 1`` (free-free beam), (n_modes,)."""
    n_modes = require_int("n_modes", n_modes, 1, 200)
    out = np.empty(n_modes)
    for n in range(1, n_modes + 1):
        lo, hi = (n + 0.25) * np.pi, (n + 0.75) * np.pi
        out[n - 1] = brentq(lambda x: np.cos(x) - 1.0 / np.cosh(x), lo, hi, xtol=1e-14)
    return out


def euler_bernoulli_frequencies(params: ChainParams, n_modes: int) -> np.ndarray:
    """Undamped free-free natural frequencies ``(beta_n L)^2 sqrt(EJ/(rho A L^4))`` (rad/s).

    Uses link 0's radius and E (a uniform body is assumed), ``rho A = rho_body pi a^2``.
    """
    bl = euler_bernoulli_roots(n_modes)
    a = params.a[0]
    ej = params.EJ[0]
    rho_a = params.rho_body * np.pi * a**2
    return bl**2 * np.sqrt(ej / (rho_a * params.L**4))


def beam_mode_shapes(s: np.ndarray, length: float, n_modes: int, rigid: bool = True) -> np.ndarray:
    """Free-free Euler-Bernoulli mode shapes at arclengths ``s`` (m), shape (len(s), n).

    With ``rigid=True`` the first two columns are the rigid modes ``1`` and
    ``(s - L/2)/(L/2)``; then ``n_modes`` elastic modes
    ``[cosh(bs) + cos(bs) - sigma (sinh(bs) + sin(bs))] / 2``,
    ``sigma = (cosh bL - cos bL)/(sinh bL - sin bL)``.  Every column has its largest
    magnitude, 1, at the ends (dimensionless), so a coefficient is the end deflection (m).
    """
    s = np.asarray(s, dtype=float)
    bl = euler_bernoulli_roots(n_modes)
    cols = []
    if rigid:
        cols += [np.ones_like(s), (s - 0.5 * length) / (0.5 * length)]
    for x in bl:
        b = x / length
        sigma = (np.cosh(x) - np.cos(x)) / (np.sinh(x) - np.sin(x))
        cols.append(0.5 * (np.cosh(b * s) + np.cos(b * s) - sigma * (np.sinh(b * s) + np.sin(b * s))))
    return np.column_stack(cols)


def body_frame_deflection(result, periods: float = 1.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Lateral deflection of a simulated chain in its body frame (for Fig. 8).

    The link centres minus the COM are rotated by minus the mass-weighted mean link angle;
    the lateral coordinate is the deflection ``w_i(t)`` at arclength ``s_i = (i + 1/2) h``.

    Parameters
    ----------
    result : ChainResult.  periods : how many final periods to keep (> 0).

    Returns
    -------
    t : (n_t,) s.  s : (N,) m.  w : (n_t, N) m.
    """
    periods = require_positive("periods", periods)
    p = result.params
    n_keep = int(round(periods * result.samples_per_period)) + 1
    if n_keep > result.t.size:
        raise ParameterError(f"periods must be at most the run length, got {periods!r}")
    sl = slice(result.t.size - n_keep, result.t.size)
    wts = p.m / p.m.sum()
    x, y, phi = result.x[sl], result.y[sl], result.phi[sl]
    xc = x - (x @ wts)[:, None]
    yc = y - (y @ wts)[:, None]
    th = (phi @ wts)[:, None]
    w = -np.sin(th) * xc + np.cos(th) * yc
    s = (np.arange(p.N) + 0.5) * p.h
    return result.t[sl], s, w


def project_on_beam_modes(
    s: np.ndarray, w: np.ndarray, length: float, n_modes: int
) -> tuple[np.ndarray, np.ndarray]:
    """Least-squares coefficients of lateral deflections on the free-free beam basis.

    Parameters
    ----------
    s : (N,) arclength of the sample points (m).
    w : (n_t, N) lateral deflection in the body frame (m).
    length : body length (m).
    n_modes : number of elastic modes in the basis (the two rigid modes are always included
        so that a residual translation/rotation of the body frame does not leak into the
        elastic weights; *our choice*).

    Returns
    -------
    coeffs : (n_t, n_modes + 2) coefficients (m) of :func:`beam_mode_shapes` (end
        deflections); columns 0-1 are the rigid modes.
    residual : (n_t,) RMS misfit (m).
    """
    n_modes = require_int("n_modes", n_modes, 1, len(s) - 2)
    basis = beam_mode_shapes(s, length, n_modes, rigid=True)
    coeffs, *_ = np.linalg.lstsq(basis, np.asarray(w, float).T, rcond=None)
    resid = np.sqrt(np.mean((basis @ coeffs - np.asarray(w, float).T) ** 2, axis=0))
    return coeffs.T, resid
