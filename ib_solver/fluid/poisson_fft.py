"""Fast-transform solvers for a periodic level (scipy.fft, real transforms).

On a fully periodic level covering the domain the second-order operators of
:mod:`ib_solver.fluid.operators`
are diagonal in the discrete Fourier basis.  With ``theta_a = 2 pi m_a / n_a``:

* Laplacian (any staggering): ``lambda = sum_a (2 cos theta_a - 2) / h**2 <= 0``;
* divergence (faces -> cells), axis ``a``: ``(exp(i theta_a) - 1) / h``;
* gradient (cells -> faces), axis ``a``: ``(1 - exp(-i theta_a)) / h``,

and their product is ``lambda`` exactly.  :class:`FFTPoisson` solves the Helmholtz problem
``(alpha - beta L) q = f`` (``alpha >= 0``, ``beta > 0``; ``alpha = 0``: Poisson, whose
zero-mean solution is returned) in ``O(N log N)``; :class:`PeriodicStokes` is the level
solver of the Navier–Stokes step on a periodic domain (the coupled Stokes system solved
exactly, mode by mode).  Transforms use ``scipy.fft.rfftn`` with ``workers`` threads over
the whole array.
"""

from __future__ import annotations

import numba
import numpy as np
import scipy.fft

from ib_solver.mesh import Level
from undulate_shared.validation import ParameterError, require_nonnegative, require_positive


@numba.njit(cache=True)
def stokes_fourier_kernel(r0, r1, r2, ph, dv0, dv1, dv2, gr0, gr1, gr2, l0, l1, l2,
                          alpha, beta, active0):
    """Solve the periodic Stokes/projection system mode by mode, in place.

    For every mode of the half spectrum (3-D view, axis 0 inactive in 2-D when ``active0``
    is False): ``lambda = l0 + l1 + l2``; ``phi = (sum_a div_a r_a) / lambda`` (0 for
    ``lambda == 0``); ``r_a <- (r_a - grad_a phi) / (alpha - beta lambda)``; ``ph <- phi``.

    Parameters
    ----------
    r0, r1, r2 : complex ndarray, 3-D view of the half spectrum
        Transformed right-hand sides per axis of the view (``r0`` ignored if not
        ``active0``); overwritten by the transformed solution.
    ph : complex ndarray
        Transformed pressure (potential), overwritten.
    dv*, gr*, l* : 1-D arrays
        Per-axis divergence, gradient and Laplacian symbols (see :class:`FourierSymbols`).
    alpha, beta : float
        Helmholtz coefficients (``alpha = 1, beta = 0``: pure projection).
    """
    n0, n1, n2 = ph.shape
    for i in range(n0):
        for j in range(n1):
            for k in range(n2):
                lam = l0[i] + l1[j] + l2[k]
                dv = dv1[j] * r1[i, j, k] + dv2[k] * r2[i, j, k]
                if active0:
                    dv += dv0[i] * r0[i, j, k]
                il = 1.0 / lam if lam != 0.0 else 0.0  # real reciprocals: cheap multiplies
                p = dv * il
                hinv = 1.0 / (alpha - beta * lam)
                r1[i, j, k] = (r1[i, j, k] - gr1[j] * p) * hinv
                r2[i, j, k] = (r2[i, j, k] - gr2[k] * p) * hinv
                if active0:
                    r0[i, j, k] = (r0[i, j, k] - gr0[i] * p) * hinv
                ph[i, j, k] = p


class FourierSymbols:
    """Broadcastable Fourier symbols of the MAC operators on a periodic grid.

    Attributes
    ----------
    lam : ndarray
        Laplacian symbol on the rfft half-spectrum, shape ``n[:-1] + (n[-1]//2 + 1,)``
        [1/m^2].
    div : list of ndarray
        Per-axis divergence symbols (broadcastable) [1/m].
    grad : list of ndarray
        Per-axis gradient symbols (broadcastable) [1/m].
    """

    def __init__(self, grid: Level):
        if not grid.all_periodic:
            raise ParameterError(f"Fourier solvers need bc periodic on every axis, got {grid.bc}")
        h = grid.dx
        dim = grid.dim
        self.shape = tuple(grid.n)
        self.hshape = self.shape[:-1] + (self.shape[-1] // 2 + 1,)
        self.div = []
        self.grad = []
        self.div1d, self.grad1d, self.lam1d = [], [], []
        lam = np.zeros(self.hshape)
        for a in range(dim):
            m = self.hshape[a]
            if a == dim - 1:
                k = np.arange(m)
            else:
                k = np.fft.fftfreq(self.shape[a]) * self.shape[a]
            theta = 2.0 * np.pi * k / self.shape[a]
            bshape = [1] * dim
            bshape[a] = m
            e = np.exp(1j * theta).reshape(bshape)
            self.div.append((e - 1.0) / h)
            self.grad.append((1.0 - np.conj(e)) / h)
            lam = lam + ((2.0 * np.cos(theta) - 2.0) / h**2).reshape(bshape)
            self.div1d.append(np.ascontiguousarray(self.div[-1].ravel()))
            self.grad1d.append(np.ascontiguousarray(self.grad[-1].ravel()))
            self.lam1d.append((2.0 * np.cos(theta) - 2.0) / h**2)
        self.lam = lam
        if dim == 2:  # inactive leading axis of the 3-D view
            z = np.zeros(1, dtype=complex)
            self.div1d.insert(0, z)
            self.grad1d.insert(0, z)
            self.lam1d.insert(0, np.zeros(1))

    def solve_stokes(self, rh, alpha, beta):
        """Apply :func:`stokes_fourier_kernel` to the list ``rh`` of transformed components
        (modified in place); returns the transformed potential."""
        dim = len(rh)
        v = [a if a.ndim == 3 else a.reshape((1,) + a.shape) for a in rh]
        if dim == 2:
            v.insert(0, v[0])
        ph = np.empty(v[1].shape, dtype=complex)
        stokes_fourier_kernel(v[0], v[1], v[2], ph, *self.div1d, *self.grad1d, *self.lam1d,
                              float(alpha), float(beta), dim == 3)
        return ph.reshape(rh[0].shape)


class FFTPoisson:
    """Periodic Helmholtz/Poisson solver ``(alpha - beta L) q = f``.

    Parameters
    ----------
    grid : Level
        A level of a fully periodic domain (its owned layout, ``grid.n`` per axis, is solved
        for, whatever its patches).  Any array of shape ``grid.n`` can be solved for (cell-
        or face-centred: on a periodic level the Laplacian symbol is the same).
    workers : int
        Threads for scipy.fft.
    """

    def __init__(self, grid: Level, workers: int = 2):
        self.grid = grid
        self.sym = FourierSymbols(grid)
        self.workers = int(workers)

    def solve(self, f: np.ndarray, alpha: float = 0.0, beta: float = 1.0) -> np.ndarray:
        """Return ``q`` with ``(alpha - beta L) q = f``.

        Parameters
        ----------
        f : ndarray, shape ``grid.n``
            Right-hand side.  For ``alpha == 0`` its mean is removed (solvability) and the
            zero-mean solution returned.
        alpha : float
            Non-negative shift (e.g. ``rho / dt``).
        beta : float
            Positive diffusion coefficient (``beta = -1`` is not allowed; use ``L q = f`` as
            ``alpha = 0, beta = 1`` with ``-f``).
        """
        alpha = require_nonnegative("alpha", alpha)
        beta = require_positive("beta", beta)
        if f.shape != self.sym.shape:
            raise ParameterError(f"f must have shape {self.sym.shape}, got {f.shape}")
        fh = scipy.fft.rfftn(f, workers=self.workers)
        den = alpha - beta * self.sym.lam
        if alpha == 0.0:
            den.flat[0] = 1.0
            fh.flat[0] = 0.0
        fh /= den
        return scipy.fft.irfftn(fh, s=self.sym.shape, workers=self.workers)

    def solve_poisson(self, f: np.ndarray) -> np.ndarray:
        """Return the zero-mean ``q`` with ``L q = f`` (mean of ``f`` removed)."""
        return -self.solve(f, 0.0, 1.0)


class PeriodicStokes:
    """The level solver of :class:`~ib_solver.fluid.navier_stokes.INSSolver` on a fully
    periodic level: the coupled Stokes system of one step solved exactly in Fourier space
    (``dim`` forward and ``dim + 1`` inverse real transforms, the last one -- the pressure's
    -- only when asked for).

    Parameters
    ----------
    level : Level
        A level of a fully periodic domain (its owned layout is solved for).
    workers : int
        Threads for scipy.fft (:attr:`workers` may be changed between steps).
    """

    #: whether :meth:`solve_step` knows the result is finite (the spectral zero modes are
    #: sums over all points, finite iff every value is)
    checks_finite = True
    #: the coupled solve needs neither ``u^n`` nor ``p^{n-1/2}`` (only the right-hand side)
    needs_previous_state = False

    def __init__(self, level: Level, workers: int = 2):
        self.sym = FourierSymbols(level)
        self.workers = int(workers)
        self._ph = None
        self.finite = False

    def solve_step(self, rhs, p, u_old, dt, rho, mu, pressure: bool = True):
        """``u^{n+1}`` and ``p^{n+1/2}`` from the explicit right-hand side ``rhs`` (owned
        layout); ``p`` and ``u_old`` are not needed.  With ``pressure=False`` the pressure is
        left in Fourier space (None returned; :meth:`pending_pressure` gives it, bit-identical)."""
        sym, w = self.sym, self.workers
        rh = [scipy.fft.rfftn(r, workers=w) for r in rhs]
        ph = sym.solve_stokes(rh, rho / dt, 0.5 * mu)
        self.finite = bool(np.isfinite(ph.flat[0]) and all(np.isfinite(r.flat[0]) for r in rh))
        # no overwrite_x: on this machine it made irfftn slower (1.06-1.39x in 7 of the 8
        # cases of benchmarks/bench_irfftn.py)
        u_new = [scipy.fft.irfftn(r, s=sym.shape, workers=w) for r in rh]
        if not pressure:
            self._ph = ph
            return u_new, None
        self._ph = None
        return u_new, scipy.fft.irfftn(ph, s=sym.shape, workers=w)

    def pending_pressure(self):
        """The pressure of the last step run with ``pressure=False`` (None if there is none
        pending); transformed back once."""
        if self._ph is None:
            return None
        ph, self._ph = self._ph, None
        return scipy.fft.irfftn(ph, s=self.sym.shape, workers=self.workers)

    def discard_pressure(self) -> None:
        """Forget a pending pressure (the pressure was set from outside)."""
        self._ph = None

    def project(self, u):
        """``(u - G phi, phi)`` with ``L phi = D u`` (zero mean)."""
        sym, w = self.sym, self.workers
        uh = [scipy.fft.rfftn(a, workers=w) for a in u]
        ph = sym.solve_stokes(uh, 1.0, 0.0)
        out = [scipy.fft.irfftn(r, s=sym.shape, workers=w) for r in uh]
        return out, scipy.fft.irfftn(ph, s=sym.shape, workers=w)
