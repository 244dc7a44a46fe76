"""Compiled (Numba) implicit Runge-Kutta integrator of the chain models (issue 30).

The three-stage Radau IIA collocation method (order 5, L-stable; Hairer & Wanner,
*Solving ODEs II*, IV.8) with

* the simplified Newton iteration in the eigenbasis of the Butcher matrix (one real and
  one complex linear system of size n per iteration, Hairer & Wanner's transformation),
* their error estimate (the embedded order-3 formula filtered by the real system, and its
  second filtering after a rejected step) and step-size control (the predictive
  Gustafsson controller, the step kept when the proposed change is within [1, 1.2] so
  that the LU factors are reused),
* the Jacobian re-evaluated only when the Newton iteration is slow or fails,
* the collocation polynomial as the dense output (the samples ``t_eval``) and as the
  first guess of the next step's stages,

written for the right-hand sides of :mod:`reduced_model._kernels`: ``kind`` 0 the PM or
leading-order chain (analytic block-tridiagonal Jacobian, banded LU with partial pivoting,
bandwidth 11), ``kind`` 1 the constrained chain (forward-difference dense Jacobian, dense
LU).  The preferred curvature is a Fourier series in time,
``kappa_j(t) = r(t) sum_n (kc[j, n] cos(2 pi n f t) + ks[j, n] sin(2 pi n f t))``, with the
start-up ``r`` = 1 (``ramp`` 0), the C2 ramp of
:func:`~reduced_model.actuation.smooth_ramp` over the first period (1) or
``tanh(pi f t)`` (2).

The equations are those of the kernels unchanged; only the time integrator differs from
SciPy's ``Radau`` (the same method, our implementation, no Python per step).  Measured
against SciPy in ``tests/reduced_model/test_radau.py`` and ``benchmarks/bench_reduced_periodic.py``.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from . import _kernels as kern

# ---------------------------------------------------------------- method coefficients
_S6 = math.sqrt(6.0)
C = np.array([(4.0 - _S6) / 10.0, (4.0 + _S6) / 10.0, 1.0])
A = np.array([[(88.0 - 7.0 * _S6) / 360.0, (296.0 - 169.0 * _S6) / 1800.0, (-2.0 + 3.0 * _S6) / 225.0],
              [(296.0 + 169.0 * _S6) / 1800.0, (88.0 + 7.0 * _S6) / 360.0, (-2.0 - 3.0 * _S6) / 225.0],
              [(16.0 - _S6) / 36.0, (16.0 + _S6) / 36.0, 1.0 / 9.0]])


def _transformation():
    """T, T^-1 and the shifts (real gamma, complex alpha + i beta) of A^-1 in block form."""
    ev, vec = np.linalg.eig(np.linalg.inv(A))
    ir = int(np.argmin(np.abs(ev.imag)))
    ic = int(np.argmax(ev.imag))
    T = np.column_stack([vec[:, ir].real, vec[:, ic].real, vec[:, ic].imag])
    TI = np.linalg.inv(T)
    lam = TI @ np.linalg.inv(A) @ T  # [[g, 0, 0], [0, a, p], [0, q, a]] with p = -q
    return T, TI, float(lam[0, 0]), complex(lam[1, 1], lam[2, 1])


T, TI, MU_REAL, MU_COMPLEX = _transformation()
# error estimate: (MU_REAL/h - J)^-1 (f(y_n) + sum_i E_i Z_i / h)  (Hairer & Wanner IV.8)
E = np.array([-13.0 - 7.0 * _S6, -13.0 + 7.0 * _S6, -1.0]) / 3.0
# collocation polynomial Z(x) = sum_k q_k x^k (k = 1..3) through Z(c_i) = Z_i
VINV = np.linalg.inv(np.column_stack([C, C**2, C**3]))

NEWTON_MAXITER = 6
MIN_FACTOR = 0.2
MAX_FACTOR = 10.0

RAMP_NONE, RAMP_SMOOTH, RAMP_TANH = 0, 1, 2
KIND_CHAIN, KIND_CONSTRAINED = 0, 1

# status codes of radau_run
OK, FAILED_STEP, NONFINITE, TOO_MANY_STEPS = 0, 1, 2, 3


# ---------------------------------------------------------------- linear algebra
@numba.njit(cache=True)
def band_lu(a, kl, ku, piv):
    """In-place LU with partial pivoting of a dense-stored band matrix (kl, ku bands).

    The multipliers of step k stay in column k of the rows below (row swaps of step k
    touch columns >= k only), as LAPACK's ``gbtrf`` orders them.  Returns False if a
    pivot is exactly zero.
    """
    n = a.shape[0]
    for k in range(n):
        imax = min(n - 1, k + kl)
        p = k
        amax = abs(a[k, k])
        for i in range(k + 1, imax + 1):
            v = abs(a[i, k])
            if v > amax:
                amax = v
                p = i
        piv[k] = p
        if amax == 0.0:
            return False
        jmax = min(n - 1, k + kl + ku)
        if p != k:
            for j in range(k, jmax + 1):
                tmp = a[k, j]
                a[k, j] = a[p, j]
                a[p, j] = tmp
        inv = 1.0 / a[k, k]
        for i in range(k + 1, imax + 1):
            lik = a[i, k] * inv
            a[i, k] = lik
            if lik != 0.0:
                for j in range(k + 1, jmax + 1):
                    a[i, j] -= lik * a[k, j]
    return True


@numba.njit(cache=True)
def band_solve(a, kl, ku, piv, b):
    """Solve in place with the factors of :func:`band_lu` (b: (n,))."""
    n = a.shape[0]
    for k in range(n):
        p = piv[k]
        if p != k:
            tmp = b[k]
            b[k] = b[p]
            b[p] = tmp
        bk = b[k]
        if bk != 0.0:
            for i in range(k + 1, min(n - 1, k + kl) + 1):
                b[i] -= a[i, k] * bk
    for k in range(n - 1, -1, -1):
        s = b[k]
        for j in range(k + 1, min(n - 1, k + kl + ku) + 1):
            s -= a[k, j] * b[j]
        b[k] = s / a[k, k]


@numba.njit(cache=True)
def form_reduced(J, sigma, pos, vel, kl, S):
    """Schur complement ``sigma I - J_vv - J_vx / sigma`` (m, m) of ``sigma I - J``.

    The models are second order: the rows of the positions are ``dx_k/dt = v_k`` (the
    Jacobian rows ``pos`` are the unit vectors on ``vel``), so eliminating the position
    increments ``dx = (r_x + dv) / sigma`` leaves this half-size system for ``dv``.  Its
    band (``kl`` = ``ku``) is filled, the fill-in band of the LU zeroed.
    """
    m = pos.size
    for a in range(m):
        lo = max(0, a - kl)
        hi = min(m - 1, a + 2 * kl)
        for b in range(lo, hi + 1):
            S[a, b] = 0.0
        va = vel[a]
        for b in range(lo, min(m - 1, a + kl) + 1):
            S[a, b] = -J[va, vel[b]] - J[va, pos[b]] / sigma
        S[a, a] += sigma
    return S


@numba.njit(cache=True)
def solve_reduced(S, kl, piv, sigma, J, pos, vel, r, rv):
    """Solve ``(sigma I - J) d = r`` in place (r: (n,)) with the LU of :func:`form_reduced`."""
    m = pos.size
    for a in range(m):
        va = vel[a]
        acc = r[pos[a]] * 0.0
        for b in range(max(0, a - kl), min(m - 1, a + kl) + 1):
            acc += J[va, pos[b]] * r[pos[b]]
        rv[a] = r[va] + acc / sigma
    band_solve(S, kl, kl, piv, rv)
    for a in range(m):
        r[pos[a]] = (r[pos[a]] + rv[a]) / sigma
        r[vel[a]] = rv[a]


# ---------------------------------------------------------------- the models
@numba.njit(cache=True)
def kappa_fourier(t, kc, ks, f, ramp, out):
    """Preferred curvature (N-1,) at t from its Fourier tables (module docstring)."""
    nj, nh = kc.shape
    if ramp == RAMP_SMOOTH:
        x = min(max(f * t, 0.0), 1.0)
        r = x**3 * (10.0 - 15.0 * x + 6.0 * x * x)
    elif ramp == RAMP_TANH:
        r = math.tanh(math.pi * f * t)
    else:
        r = 1.0
    for j in range(nj):
        out[j] = kc[j, 0]
    for n in range(1, nh):
        wt = 2.0 * math.pi * n * f * t
        cn = math.cos(wt)
        sn = math.sin(wt)
        for j in range(nj):
            out[j] += kc[j, n] * cn + ks[j, n] * sn
    if r != 1.0:
        for j in range(nj):
            out[j] *= r
    return out


@numba.njit(cache=True)
def flow_terms(t, y, p0, flow, Va, dV, tf, dtf):
    """Eqs. 36-37 per link from the COM x positions: the link-averaged transverse flow
    ``Va``, the flow moment ``tf`` and their x-derivatives (``flow`` = (A_f, k, omega,
    sinc factor, moment factor), as :meth:`~reduced_model.flow.ExternalFlow.link_terms`)."""
    fA, fk, fw, fs, fm = flow[0], flow[1], flow[2], flow[3], flow[4]
    for i in range(p0.size):
        th = fk * y[6 * i] - fw * t
        sn = math.sin(th)
        cs = math.cos(th)
        Va[i] = fA * fs * sn
        dV[i] = fA * fs * fk * cs
        tf[i] = p0[i] * fA * fm * cs
        dtf[i] = -p0[i] * fA * fm * fk * sn


@numba.njit(cache=True)
def model_rhs(kind, t, y, code, law, m, I, EJ, delta, K, h, p0, p1, kc, ks, f, ramp, kap,
              flow, fbuf, out):
    """Right-hand side of the chain (kind 0) or the constrained chain (kind 1).

    ``flow``: (A_f, k, omega, sinc factor, moment factor) of the external flow (A_f = 0:
    none); ``fbuf`` (4, N) work space (zeros without a flow).
    """
    kappa_fourier(t, kc, ks, f, ramp, kap)
    if kind == KIND_CHAIN:
        if flow[0] != 0.0:
            flow_terms(t, y, p0, flow, fbuf[0], fbuf[1], fbuf[2], fbuf[3])
        kern.chain_rhs(y, code, law, m, I, EJ, delta, K, h, p0, p1, kap, fbuf[0], fbuf[2], out)
    else:
        kern.constrained_rhs(y, law, m, I, EJ, delta, h, p0, p1, kap, flow[0], flow[1],
                             flow[2], t, flow[3], flow[4], out)
    return out


@numba.njit(cache=True)
def model_jac(kind, t, y, code, law, m, I, EJ, delta, K, h, p0, p1, kc, ks, f, ramp, kap,
              flow, fbuf, jb, f0, scale, work, jac):
    """Dense Jacobian (n, n): analytic blocks (kind 0) or forward differences (kind 1).

    ``f0`` is the right-hand side at (t, y) (kind 1), ``scale`` the per-component scale
    of the differences (the tolerances' ``atol / rtol``).
    """
    n = y.size
    if kind == KIND_CHAIN:
        kappa_fourier(t, kc, ks, f, ramp, kap)
        if flow[0] != 0.0:
            flow_terms(t, y, p0, flow, fbuf[0], fbuf[1], fbuf[2], fbuf[3])
        kern.chain_jac(y, code, law, m, I, EJ, delta, K, h, p0, p1, kap, fbuf[0], fbuf[2],
                       fbuf[1], fbuf[3], jb)
        jac[:, :] = 0.0
        nl = m.shape[0]
        for i in range(nl):
            for r in range(6):
                for d in range(3):
                    j = i + d - 1
                    if j < 0 or j >= nl:
                        continue
                    for c in range(6):
                        jac[6 * i + r, 6 * j + c] = jb[i, r, d, c]
        return jac
    yp = y.copy()
    for j in range(n):
        dj = 1.4901161193847656e-08 * max(abs(y[j]), scale[j])
        yp[j] = y[j] + dj
        dj = yp[j] - y[j]
        model_rhs(kind, t, yp, code, law, m, I, EJ, delta, K, h, p0, p1, kc, ks, f, ramp, kap,
                  flow, fbuf, work)
        for i in range(n):
            jac[i, j] = (work[i] - f0[i]) / dj
        yp[j] = y[j]
    return jac


@numba.njit(cache=True)
def _rms(v, scale):
    s = 0.0
    for i in range(v.size):
        x = v[i] / scale[i]
        s += x * x
    return math.sqrt(s / v.size)


# ---------------------------------------------------------------- the integrator
@numba.njit(cache=True)
def radau_run(kind, t_eval, y0, rtol, atol, h_first, max_steps, pos, vel, kl,
              code, law, m, I, EJ, delta, K, h, p0, p1, kc, ks, f, ramp, flow,
              Cn, T, TI, mu_real, mu_complex, E, VINV, out, stats):
    """Integrate from ``t_eval[0]`` to ``t_eval[-1]`` writing the state at each ``t_eval``.

    ``out`` (n_eval, n) receives the samples (row 0 = y0); ``stats`` (int64[6]) receives
    (nfev, njev, nlu, accepted steps, rejected steps, Newton failures).  Returns a status
    code (0 ok, 1 step size underflow / singular matrix, 2 non-finite state, 3 more than
    ``max_steps`` steps).
    """
    n = y0.size
    nl = m.shape[0]
    t0 = t_eval[0]
    t_end = t_eval[-1]
    kap = np.zeros(kc.shape[0])
    fbuf = np.zeros((4, nl))
    jb = np.zeros((nl, 6, 3, 6))
    work = np.zeros(n)
    y = y0.copy()
    for i in range(n):
        out[0, i] = y0[i]
    k_eval = 1
    fcur = np.zeros(n)
    model_rhs(kind, t0, y, code, law, m, I, EJ, delta, K, h, p0, p1, kc, ks, f, ramp, kap,
              flow, fbuf, fcur)
    stats[0] += 1
    jscale = atol / rtol
    J = np.zeros((n, n))
    model_jac(kind, t0, y, code, law, m, I, EJ, delta, K, h, p0, p1, kc, ks, f, ramp, kap,
              flow, fbuf, jb, fcur, jscale, work, J)
    stats[1] += 1
    jac_current = True
    nr = pos.size
    LR = np.zeros((nr, nr))
    LC = np.zeros((nr, nr), dtype=np.complex128)
    pivr = np.zeros(nr, dtype=np.int64)
    pivc = np.zeros(nr, dtype=np.int64)
    rvr = np.zeros(nr)
    rvc = np.zeros(nr, dtype=np.complex128)
    lu_h = -1.0
    Z = np.zeros((3, n))
    W = np.zeros((3, n))
    F = np.zeros((3, n))
    ys = np.zeros(n)
    dwr = np.zeros(n)
    dwc = np.zeros(n, dtype=np.complex128)
    err = np.zeros(n)
    scale = np.zeros(n)
    ynew = np.zeros(n)
    Q = np.zeros((3, n))
    Qold = np.zeros((3, n))
    have_poly = False
    t_old = 0.0
    h_old_poly = 1.0
    y_old = np.zeros(n)
    newton_tol = max(10.0 * 2.220446049250313e-16 / rtol, min(0.03, math.sqrt(rtol)))
    span = t_end - t0
    # first step (Hairer & Wanner's starting-step heuristic with the order-3 estimate)
    if h_first > 0.0:
        hh = h_first
    else:
        for i in range(n):
            scale[i] = atol[i] + abs(y[i]) * rtol
        d0 = _rms(y, scale)
        d1 = _rms(fcur, scale)
        h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
        h0 = min(h0, span)
        for i in range(n):
            ys[i] = y[i] + h0 * fcur[i]
        model_rhs(kind, t0 + h0, ys, code, law, m, I, EJ, delta, K, h, p0, p1, kc, ks, f, ramp,
                  kap, flow, fbuf, work)
        stats[0] += 1
        for i in range(n):
            err[i] = work[i] - fcur[i]
        d2 = _rms(err, scale) / h0
        if d1 <= 1e-15 and d2 <= 1e-15:
            h1 = max(1e-6, h0 * 1e-3)
        else:
            h1 = (0.01 / max(d1, d2)) ** 0.25
        hh = min(100.0 * h0, h1, span)
    t = t0
    err_old = -1.0
    h_prev = -1.0
    rejected = False
    nsteps = 0
    while t < t_end:
        if nsteps >= max_steps:
            return TOO_MANY_STEPS
        if hh < 1e-14 * max(1.0, abs(t)):
            return FAILED_STEP
        last = False
        if t + hh >= t_end or t + 1.0001 * hh >= t_end:
            hh = t_end - t
            last = True
        # LU factors of the reduced (mu/h I - J), real and complex
        if hh != lu_h:
            form_reduced(J, mu_real / hh, pos, vel, kl, LR)
            form_reduced(J, mu_complex / hh, pos, vel, kl, LC)
            ok1 = band_lu(LR, kl, kl, pivr)
            ok2 = band_lu(LC, kl, kl, pivc)
            stats[2] += 2
            if not (ok1 and ok2):
                return FAILED_STEP
            lu_h = hh
        # first guess of the stages: the previous step's collocation polynomial
        if have_poly:
            for s in range(3):
                x = (t + Cn[s] * hh - t_old) / h_old_poly
                for i in range(n):
                    Z[s, i] = y_old[i] + x * (Qold[0, i] + x * (Qold[1, i] + x * Qold[2, i])) - y[i]
        else:
            Z[:, :] = 0.0
        for s in range(3):
            for i in range(n):
                W[s, i] = TI[s, 0] * Z[0, i] + TI[s, 1] * Z[1, i] + TI[s, 2] * Z[2, i]
        for i in range(n):
            scale[i] = atol[i] + abs(y[i]) * rtol
        converged = False
        dw_old = -1.0
        rate = 1.0
        n_iter = 0
        for k in range(NEWTON_MAXITER):
            n_iter = k + 1
            finite = True
            for s in range(3):
                for i in range(n):
                    ys[i] = y[i] + Z[s, i]
                model_rhs(kind, t + Cn[s] * hh, ys, code, law, m, I, EJ, delta, K, h, p0, p1, kc,
                          ks, f, ramp, kap, flow, fbuf, work)
                for i in range(n):
                    F[s, i] = work[i]
                    if not math.isfinite(work[i]):
                        finite = False
            stats[0] += 3
            if not finite:
                break
            for i in range(n):
                g0 = TI[0, 0] * F[0, i] + TI[0, 1] * F[1, i] + TI[0, 2] * F[2, i]
                g1 = TI[1, 0] * F[0, i] + TI[1, 1] * F[1, i] + TI[1, 2] * F[2, i]
                g2 = TI[2, 0] * F[0, i] + TI[2, 1] * F[1, i] + TI[2, 2] * F[2, i]
                dwr[i] = g0 - (mu_real / hh) * W[0, i]
                dwc[i] = complex(g1, g2) - (mu_complex / hh) * complex(W[1, i], W[2, i])
            solve_reduced(LR, kl, pivr, mu_real / hh, J, pos, vel, dwr, rvr)
            solve_reduced(LC, kl, pivc, mu_complex / hh, J, pos, vel, dwc, rvc)
            ssum = 0.0
            for i in range(n):
                a = dwr[i] / scale[i]
                b = dwc[i].real / scale[i]
                c = dwc[i].imag / scale[i]
                ssum += a * a + b * b + c * c
            dw = math.sqrt(ssum / (3 * n))
            if dw_old > 0.0:
                rate = dw / dw_old
            else:
                rate = -1.0
            if rate >= 1.0 or (rate > 0.0 and
                               rate ** (NEWTON_MAXITER - k) / (1.0 - rate) * dw > newton_tol):
                break
            for i in range(n):
                W[0, i] += dwr[i]
                W[1, i] += dwc[i].real
                W[2, i] += dwc[i].imag
            for s in range(3):
                for i in range(n):
                    Z[s, i] = T[s, 0] * W[0, i] + T[s, 1] * W[1, i] + T[s, 2] * W[2, i]
            if dw == 0.0 or (rate > 0.0 and rate / (1.0 - rate) * dw < newton_tol):
                converged = True
                break
            dw_old = dw
        if not converged:
            stats[5] += 1
            if not jac_current:
                model_jac(kind, t, y, code, law, m, I, EJ, delta, K, h, p0, p1, kc, ks, f, ramp,
                          kap, flow, fbuf, jb, fcur, jscale, work, J)
                stats[1] += 1
                jac_current = True
                lu_h = -1.0
                continue
            hh *= 0.5
            rejected = True
            continue
        # error estimate
        for i in range(n):
            ynew[i] = y[i] + Z[2, i]
            scale[i] = atol[i] + max(abs(y[i]), abs(ynew[i])) * rtol
            err[i] = fcur[i] + (E[0] * Z[0, i] + E[1] * Z[1, i] + E[2] * Z[2, i]) / hh
        solve_reduced(LR, kl, pivr, mu_real / hh, J, pos, vel, err, rvr)
        en = _rms(err, scale)
        if rejected and en > 1.0:
            for i in range(n):
                ys[i] = y[i] + err[i]
            model_rhs(kind, t, ys, code, law, m, I, EJ, delta, K, h, p0, p1, kc, ks, f, ramp,
                      kap, flow, fbuf, work)
            stats[0] += 1
            for i in range(n):
                err[i] = work[i] + (E[0] * Z[0, i] + E[1] * Z[1, i] + E[2] * Z[2, i]) / hh
            solve_reduced(LR, kl, pivr, mu_real / hh, J, pos, vel, err, rvr)
            en = _rms(err, scale)
        safety = 0.9 * (2 * NEWTON_MAXITER + 1) / (2 * NEWTON_MAXITER + n_iter)
        if not math.isfinite(en):
            hh *= 0.25
            rejected = True
            stats[4] += 1
            continue
        if en > 1.0:
            fac = max(MIN_FACTOR, safety * en ** -0.25)
            hh *= fac
            rejected = True
            stats[4] += 1
            continue
        # accepted
        nsteps += 1
        stats[3] += 1
        if err_old > 0.0 and h_prev > 0.0 and en > 0.0:
            mult = hh / h_prev * (err_old / en) ** 0.25
        else:
            mult = 1.0
        if en == 0.0:
            fac = MAX_FACTOR
        else:
            fac = min(1.0, mult) * safety * en ** -0.25
        fac = min(MAX_FACTOR, fac)
        if rejected:
            fac = min(1.0, fac)
        # dense output
        for s in range(3):
            for i in range(n):
                Q[s, i] = VINV[s, 0] * Z[0, i] + VINV[s, 1] * Z[1, i] + VINV[s, 2] * Z[2, i]
        t_new = t_end if last else t + hh
        while k_eval < t_eval.size and t_eval[k_eval] <= t_new:
            if k_eval == t_eval.size - 1 and last:
                for i in range(n):
                    out[k_eval, i] = ynew[i]
            else:
                x = (t_eval[k_eval] - t) / hh
                for i in range(n):
                    out[k_eval, i] = y[i] + x * (Q[0, i] + x * (Q[1, i] + x * Q[2, i]))
            k_eval += 1
        for i in range(n):
            if not math.isfinite(ynew[i]):
                return NONFINITE
        have_poly = True
        t_old = t
        h_old_poly = hh
        for i in range(n):
            y_old[i] = y[i]
            y[i] = ynew[i]
            for s in range(3):
                Qold[s, i] = Q[s, i]
        t = t_new
        model_rhs(kind, t, y, code, law, m, I, EJ, delta, K, h, p0, p1, kc, ks, f, ramp, kap,
                  flow, fbuf, fcur)
        stats[0] += 1
        err_old = en
        h_prev = hh
        rejected = False
        if n_iter > 2 and rate > 1e-3:
            model_jac(kind, t, y, code, law, m, I, EJ, delta, K, h, p0, p1, kc, ks, f, ramp, kap,
                      flow, fbuf, jb, fcur, jscale, work, J)
            stats[1] += 1
            jac_current = True
            lu_h = -1.0
        else:
            jac_current = False
        if not (1.0 <= fac <= 1.2) or lu_h < 0.0:
            hh *= fac
    return OK


def fourier_tables(actuation, params):
    """(kc, ks, ramp) of an actuation for :func:`kappa_fourier`, or None if it has none.

    Represented exactly: the travelling wave of Eq. 11 (``exact=False``:
    ``-B k^2 cos(k s_j - 2 pi f t)``), :class:`~reduced_model.sweeps.FourierCurvature`,
    no actuation, and the curvature law of Eq. 55
    (:class:`~reduced_model.actuation.CurvatureLawActuation`): one harmonic per joint,
    ``K(s_j) sin(2 pi f t - phi_j) = K(s_j) (cos(phi_j) sin(2 pi f t) - sin(phi_j)
    cos(2 pi f t))`` with ``phi_j = 2 pi s_j tau_tail / L``, times its ``tanh(pi f t)``
    start (ramp kind 2).  Not represented: the exact curvature of the travelling wave.
    """
    from .actuation import CurvatureLawActuation, NoActuation, TravellingWave, _law, _wave_trig

    nj = params.N - 1
    if isinstance(actuation, TravellingWave):
        if actuation.exact:
            return None
        c, s = _wave_trig(params.N, params.L)
        k = 2.0 * np.pi / params.L
        amp = -actuation.amplitude(params) * k * k
        kc = np.zeros((nj, 2))
        ks = np.zeros((nj, 2))
        kc[:, 1] = amp * c
        ks[:, 1] = amp * s
        return kc, ks, RAMP_SMOOTH if actuation.ramp else RAMP_NONE
    if isinstance(actuation, NoActuation):
        return np.zeros((nj, 1)), np.zeros((nj, 1)), RAMP_NONE
    if isinstance(actuation, CurvatureLawActuation):
        law = _law(actuation.gait, params.L, params.f, False)
        s = params.h * np.arange(1, params.N)  # the joints (actuation.joint_arclength)
        amp = law.amplitude(s)
        ph = 2.0 * np.pi * s * law.gait.tau_tail / law.L
        kc = np.zeros((nj, 2))
        ks = np.zeros((nj, 2))
        kc[:, 1] = -amp * np.sin(ph)
        ks[:, 1] = amp * np.cos(ph)
        return kc, ks, RAMP_TANH if actuation.ramp else RAMP_NONE
    coeffs = getattr(actuation, "coeffs", None)
    if type(actuation).__name__ == "FourierCurvature" and coeffs is not None:
        c = np.asarray(coeffs, complex)
        if c.shape[0] != nj:
            return None
        return (np.ascontiguousarray(c.real), np.ascontiguousarray(-c.imag),
                RAMP_SMOOTH if actuation.ramp else RAMP_NONE)
    return None
