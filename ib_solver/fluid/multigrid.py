"""Geometric multigrid for ``(alpha - beta L) u = f`` on a box with one halo layer.

The unknowns live on a logically rectangular box; along each axis they are either

* **cell-centred** (``"cell"``): ``m`` cell values, boundary half-way between the last unknown
  and the halo.  Halo rules: ``"periodic"`` (wrap), ``"dirichlet"`` (``u = 0`` at the face:
  halo ``= -`` adjacent value), ``"neumann"`` (zero normal derivative: halo ``=`` adjacent);
* **node-centred** (``"node"``): ``n - 1`` interior node values of an axis with ``n`` intervals,
  the boundary nodes (halo) held at 0 (``"dirichlet"`` only).  This is the layout of the
  normal velocity component along a non-periodic axis.

Only homogeneous boundary conditions are solved; callers fold inhomogeneous boundary values
into the right-hand side (defect correction with their own boundary-aware operator, see
:mod:`ib_solver.fluid.bounded`).  The operator is the standard second-order ``2 dim + 1``-point
stencil with isotropic spacing ``h``, rediscretised on every level (spacing ``2h``, ``4h``...).

Cycle (our choices): V(2,2) with red–black Gauss–Seidel smoothing; restriction by averaging
(cell axes, 2 children) or full weighting ``(1/4, 1/2, 1/4)`` (node axes); prolongation linear
(cell axes: weights 3/4, 1/4 using the boundary-consistent halo; node axes: injection at
coincident nodes, mean of the two neighbours in between).  All axes are coarsened together
(isotropic spacing stays isotropic) while every axis can be halved and keeps at least 2
unknowns; the coarsest level is solved directly (eigen-decomposition of its Laplacian, computed once, so
:meth:`Multigrid.set_coefficients` is free; the null mode of the singular all-Neumann/periodic
Poisson problem is dropped) when it has at most 1024 unknowns, otherwise by conjugate
gradients to a relative residual of 1e-12 (slower: choose ``n = c 2^k`` with a small ``c``).  A singular problem (``alpha == 0`` and no Dirichlet side) is made
solvable by removing the mean of ``f``; the zero-mean solution is returned.

References: Trottenberg, Oosterlee & Schüller, *Multigrid* (2001), ch. 2 and 5 (cell-centred
transfers); Briggs, Henson & McCormick, *A Multigrid Tutorial* (2000).
"""

from __future__ import annotations

import numba
import numpy as np

from undulate_shared.validation import ParameterError, require_nonnegative, require_positive

PERIODIC, DIRICHLET, NEUMANN, NODE = 0, 1, 2, 3
_KIND = {"periodic": PERIODIC, "dirichlet": DIRICHLET, "neumann": NEUMANN}


# ---------------------------------------------------------------------------- kernels
@numba.njit(cache=True)
def fill_halo(u, lo, hi, first):
    """Fill the 1-cell halo of the padded 3-D view ``u`` in place.

    ``lo[a]``, ``hi[a]`` per axis of the view: PERIODIC (0), DIRICHLET (1, cell),
    NEUMANN (2), NODE (3, halo = 0).  Axes below ``first`` are inactive (2-D: ``first = 1``,
    the view is ``(1, mx + 2, my + 2)``).
    """
    n0, n1, n2 = u.shape
    for a in range(first, 3):
        if a == 0:
            m = n0
        elif a == 1:
            m = n1
        else:
            m = n2
        for s in range(2):
            kind = lo[a] if s == 0 else hi[a]
            g = 0 if s == 0 else m - 1          # halo index
            adj = 1 if s == 0 else m - 2        # adjacent unknown
            src = m - 2 if s == 0 else 1        # periodic source
            if kind == PERIODIC:
                idx, sgn = src, 1.0
            elif kind == DIRICHLET:
                idx, sgn = adj, -1.0
            elif kind == NEUMANN:
                idx, sgn = adj, 1.0
            else:
                idx, sgn = adj, 0.0
            if a == 0:
                for j in range(n1):
                    for k in range(n2):
                        u[g, j, k] = sgn * u[idx, j, k]
            elif a == 1:
                for i in range(n0):
                    for k in range(n2):
                        u[i, g, k] = sgn * u[i, idx, k]
            else:
                for i in range(n0):
                    for j in range(n1):
                        u[i, j, g] = sgn * u[i, j, idx]


@numba.njit(cache=True)
def rbgs_sweeps(u, f, alpha, beta, h, lo, hi, first, sweeps):
    """``sweeps`` red–black Gauss–Seidel sweeps on the padded view ``u`` (halo refilled per
    colour); ``f`` is the unpadded view.  ``first = 1`` in 2-D (axis 0 inactive), else 0."""
    n0, n1, n2 = f.shape
    g0 = 1 - first
    dim = 3 - first
    c = beta / (h * h)
    inv = 1.0 / (alpha + 2.0 * dim * c)
    for _ in range(sweeps):
        for color in range(2):
            fill_halo(u, lo, hi, first)
            for i in range(n0):
                I = i + g0
                for j in range(n1):
                    J = j + 1
                    for k in range((i + j + color) % 2, n2, 2):
                        K = k + 1
                        s = u[I, J + 1, K] + u[I, J - 1, K] + u[I, J, K + 1] + u[I, J, K - 1]
                        if g0 > 0:
                            s += u[I + 1, J, K] + u[I - 1, J, K]
                        u[I, J, K] = (f[i, j, k] + c * s) * inv
    fill_halo(u, lo, hi, first)


@numba.njit(cache=True)
def residual(u, f, alpha, beta, h, lo, hi, first, out):
    """``out = f - (alpha u - beta L u)`` on the interior; returns ``sum(out**2)``."""
    fill_halo(u, lo, hi, first)
    n0, n1, n2 = f.shape
    g0 = 1 - first
    dim = 3 - first
    c = beta / (h * h)
    diag = alpha + 2.0 * dim * c
    ss = 0.0
    for i in range(n0):
        I = i + g0
        for j in range(n1):
            J = j + 1
            for k in range(n2):
                K = k + 1
                s = u[I, J + 1, K] + u[I, J - 1, K] + u[I, J, K + 1] + u[I, J, K - 1]
                if g0 > 0:
                    s += u[I + 1, J, K] + u[I - 1, J, K]
                r = f[i, j, k] - (diag * u[I, J, K] - c * s)
                out[i, j, k] = r
                ss += r * r
    return ss


# ---------------------------------------------------------------------------- transfers
@numba.njit(cache=True)
def restrict_kernel(r, out, ri0, rw0, ri1, rw1, ri2, rw2):
    """Tensor-product restriction of the fine residual ``r`` into ``out`` (3-D views).

    ``ri*[t, I]``/``rw*[t, I]``: fine index and weight of tap ``t`` (3 taps) for coarse
    index ``I`` along each axis (see :func:`_restriction_taps`; unused taps have weight 0 and
    a valid index).
    """
    n0, n1, n2 = out.shape
    out[...] = 0.0
    for I in range(n0):
        for J in range(n1):
            for a in range(3):
                for b in range(3):
                    wab = rw0[a, I] * rw1[b, J]
                    if wab == 0.0:
                        continue
                    row = r[ri0[a, I], ri1[b, J]]
                    o = out[I, J]
                    for K in range(n2):
                        o[K] += wab * (rw2[0, K] * row[ri2[0, K]] + rw2[1, K] * row[ri2[1, K]]
                                       + rw2[2, K] * row[ri2[2, K]])


@numba.njit(cache=True)
def prolong_add_kernel(coarse, fine, pi0, pw0, pi1, pw1, pi2, pw2, g0):
    """Add the tensor-product interpolation of the padded coarse correction to the padded
    fine iterate (its interior; ``g0`` = 1 in 3-D, 0 for the inactive axis in 2-D).

    ``pi*[t, f]``/``pw*[t, f]``: padded coarse index and weight of tap ``t`` (2 taps) for
    fine unknown ``f`` along each axis (see :func:`_prolongation_taps`; unused taps have
    weight 0 and a valid index).  The coarse halo must be filled (boundary-consistent ghost
    values).
    """
    n0 = fine.shape[0] - 2 * g0
    n1 = fine.shape[1] - 2
    n2 = fine.shape[2] - 2
    for i in range(n0):
        for j in range(n1):
            for a in range(2):
                ia = pi0[a, i]
                for b in range(2):
                    ib = pi1[b, j]
                    wab = pw0[a, i] * pw1[b, j]
                    if wab == 0.0:
                        continue
                    row = coarse[ia, ib]
                    out = fine[i + g0, j + 1]
                    for k in range(n2):
                        out[k + 1] += wab * (pw2[0, k] * row[pi2[0, k]]
                                             + pw2[1, k] * row[pi2[1, k]])


def _restriction_taps(centring, mc):
    """Per coarse unknown: 3 (fine unknown index, weight) taps along one axis."""
    idx = np.zeros((3, mc), dtype=np.int64)
    w = np.zeros((3, mc))
    I = np.arange(mc)
    if centring == "cell":  # average of the two children
        idx[0], idx[1] = 2 * I, 2 * I + 1
        w[0], w[1] = 0.5, 0.5
    elif centring == "node":  # full weighting around the coincident fine node
        idx[0], idx[1], idx[2] = 2 * I, 2 * I + 1, 2 * I + 2
        w[0], w[1], w[2] = 0.25, 0.5, 0.25
    else:  # inactive axis of a 2-D view
        w[0] = 1.0
    return idx, w


def _prolongation_taps(centring, mf):
    """Per fine unknown: 2 (padded coarse index, weight) taps along one axis."""
    idx = np.zeros((2, mf), dtype=np.int64)
    w = np.zeros((2, mf))
    f = np.arange(mf)
    if centring == "cell":  # linear: 3/4 of the parent, 1/4 of the neighbour (halo at ends)
        parent = f // 2 + 1  # padded index of the parent cell
        idx[0] = parent
        idx[1] = np.where(f % 2 == 0, parent - 1, parent + 1)
        w[0], w[1] = 0.75, 0.25
    elif centring == "node":  # padded index == node index; fine node f + 1
        nf = f + 1
        even = nf % 2 == 0
        idx[0] = np.where(even, nf // 2, (nf - 1) // 2)
        idx[1] = np.where(even, 0, (nf + 1) // 2)
        w[0] = np.where(even, 1.0, 0.5)
        w[1] = np.where(even, 0.0, 0.5)
    else:
        w[0] = 1.0
    return idx, w


class _Level:
    def __init__(self, m, h, dim):
        self.m = tuple(m)
        self.h = h
        pshape = tuple(x + 2 for x in m) if dim == 3 else (1, m[0] + 2, m[1] + 2)
        self.u = np.zeros(pshape)
        self.f = np.zeros(self.m3(m, dim))
        self.r = np.zeros(self.m3(m, dim))

    @staticmethod
    def m3(m, dim):
        return tuple(m) if dim == 3 else (1, m[0], m[1])

    def interior(self, a):
        if len(self.m) == 2:
            return a[0, 1:-1, 1:-1]
        return a[1:-1, 1:-1, 1:-1]


class Multigrid:
    """Geometric multigrid solver of ``(alpha - beta L) u = f`` with homogeneous BCs.

    Parameters
    ----------
    shape : tuple of int
        Unknowns per axis (cell axis: ``n`` cells; node axis: ``n - 1`` interior nodes).
    h : float
        Grid spacing [m].
    centring : tuple of str
        ``"cell"`` or ``"node"`` per axis.
    bc_lo, bc_hi : tuple of str
        Per axis ``"periodic"``, ``"dirichlet"`` or ``"neumann"`` (node axes: ``"dirichlet"``).
    alpha : float
        Non-negative shift [units of f / u].
    beta : float
        Positive diffusion coefficient.
    nu1, nu2 : int
        Pre- and post-smoothing sweeps.
    tol : float
        Relative residual (2-norm) at which :meth:`solve` stops.
    max_cycles : int
        Maximum number of V-cycles per solve.
    """

    def __init__(self, shape, h, centring, bc_lo, bc_hi, alpha=0.0, beta=1.0, nu1=2, nu2=2,
                 tol=1e-10, max_cycles=50):
        self.dim = len(shape)
        if self.dim not in (2, 3):
            raise ParameterError(f"shape must have 2 or 3 entries, got {shape!r}")
        self.shape = tuple(int(s) for s in shape)
        self.h = require_positive("h", h)
        self.alpha = require_nonnegative("alpha", alpha)
        self.beta = require_positive("beta", beta)
        self.centring = tuple(centring)
        self.tol = tol
        self.max_cycles = max_cycles
        self.nu1, self.nu2 = nu1, nu2
        lo, hi = [], []
        for a in range(self.dim):
            if self.centring[a] not in ("cell", "node"):
                raise ParameterError(f"centring[{a}] must be 'cell' or 'node'")
            for side, lst, b in (("bc_lo", lo, bc_lo[a]), ("bc_hi", hi, bc_hi[a])):
                if b not in _KIND:
                    raise ParameterError(f"{side}[{a}] must be one of {tuple(_KIND)}, got {b!r}")
                if self.centring[a] == "node":
                    if b != "dirichlet":
                        raise ParameterError(f"{side}[{a}]: node-centred axes need 'dirichlet'")
                    lst.append(NODE)
                else:
                    lst.append(_KIND[b])
            if (lo[a] == PERIODIC) != (hi[a] == PERIODIC):
                raise ParameterError(f"axis {a}: periodic must be on both sides")
        pad = [0] * (3 - self.dim)
        self.first = 3 - self.dim  # first active axis of the 3-D view
        self.lo = np.array(pad + lo, dtype=np.int64)
        self.hi = np.array(pad + hi, dtype=np.int64)
        self._no_dirichlet = all(k in (PERIODIC, NEUMANN) for k in lo + hi)
        self.singular = self.alpha == 0.0 and self._no_dirichlet
        # hierarchy
        self.levels = []
        m, hh = self.shape, self.h
        while True:
            self.levels.append(_Level(m, hh, self.dim))
            nxt = []
            ok = True
            for a in range(self.dim):
                if self.centring[a] == "cell":
                    ok &= m[a] % 2 == 0 and m[a] // 2 >= 2
                    nxt.append(m[a] // 2)
                else:
                    ok &= (m[a] + 1) % 2 == 0 and (m[a] + 1) // 2 - 1 >= 1
                    nxt.append((m[a] + 1) // 2 - 1)
            if not ok or len(self.levels) > 20:
                break
            m, hh = tuple(nxt), 2 * hh
        cen3 = ("inactive",) * (3 - self.dim) + self.centring
        for k in range(len(self.levels) - 1):
            fine, co = self.levels[k], self.levels[k + 1]
            mf = _Level.m3(fine.m, self.dim)
            mc = _Level.m3(co.m, self.dim)
            fine.rtaps = []
            fine.ptaps = []
            for a in range(3):
                fine.rtaps.extend(_restriction_taps(cen3[a], mc[a]))
                fine.ptaps.extend(_prolongation_taps(cen3[a], mf[a]))
        # Coarsest level: eigen-decomposition of its (symmetric) Laplacian, once; any
        # (alpha, beta) is then solved as V diag(1/(alpha - beta lam)) V^T f (zero-mode
        # dropped when singular), so changing the coefficients costs nothing.
        self._bottom_eig = None
        bot = self.levels[-1]
        nb = int(np.prod(bot.m))
        if nb <= 1024:
            A = np.empty((nb, nb))
            e = np.zeros(bot.m)
            zero = np.zeros(_Level.m3(bot.m, self.dim))
            for col in range(nb):
                e.flat[:] = 0.0
                e.flat[col] = 1.0
                bot.u[...] = 0.0
                self._interior(bot, bot.u)[...] = e
                # residual of (0 - 1 L) e with f = 0 is  L e
                residual(bot.u, zero, 0.0, 1.0, bot.h, self.lo, self.hi, self.first, bot.r)
                A[:, col] = bot.r.ravel()
            lam, V = np.linalg.eigh(0.5 * (A + A.T))
            self._bottom_eig = (lam, V)
            bot.u[...] = 0.0

    def set_coefficients(self, alpha: float, beta: float) -> None:
        """Change ``alpha`` and ``beta`` without rebuilding the hierarchy."""
        self.alpha = require_nonnegative("alpha", alpha)
        self.beta = require_positive("beta", beta)
        self.singular = self.alpha == 0.0 and self._no_dirichlet

    def _interior(self, lev, a):
        return lev.interior(a)

    @property
    def n_levels(self) -> int:
        """Number of grid levels in the hierarchy."""
        return len(self.levels)

    def _smooth(self, lev, sweeps):
        rbgs_sweeps(lev.u, lev.f, self.alpha, self.beta, lev.h, self.lo, self.hi, self.first,
                    sweeps)

    def _vcycle(self, k):
        lev = self.levels[k]
        if k == len(self.levels) - 1:
            if self._bottom_eig is not None:
                lam, V = self._bottom_eig
                den = self.alpha - self.beta * lam
                tiny = 1e-12 * (self.alpha + self.beta * float(np.abs(lam).max()))
                ok = np.abs(den) > tiny  # drops the null mode of a singular problem
                inv = np.where(ok, 1.0 / np.where(ok, den, 1.0), 0.0)
                sol = V @ (inv * (V.T @ lev.f.ravel()))
                self._interior(lev, lev.u)[...] = sol.reshape(lev.m)
                fill_halo(lev.u, self.lo, self.hi, self.first)
            else:
                self._bottom_cg(lev)
            return
        self._smooth(lev, self.nu1)
        residual(lev.u, lev.f, self.alpha, self.beta, lev.h, self.lo, self.hi, self.first, lev.r)
        co = self.levels[k + 1]
        restrict_kernel(lev.r, co.f, *lev.rtaps)
        co.u[...] = 0.0
        self._vcycle(k + 1)
        fill_halo(co.u, self.lo, self.hi, self.first)
        prolong_add_kernel(co.u, lev.u, *lev.ptaps, 1 - self.first)
        self._smooth(lev, self.nu2)

    def _bottom_cg(self, lev, rtol=1e-12):
        """Conjugate gradients on a coarsest level too large for the direct solve.

        ``alpha - beta L`` is symmetric positive (semi-)definite; for the singular problem the
        right-hand side has zero sum and the mean of the residual is removed every iteration.
        """
        x = np.zeros(lev.f.shape)
        r = lev.f.copy()
        if self.singular:
            r -= r.mean()
        pv = r.copy()
        rs = float(np.sum(r * r))
        rs0 = rs
        Ap = np.empty_like(r)
        zero = np.zeros_like(r)
        for _ in range(2000):
            if rs <= (rtol * rtol) * rs0 or rs == 0.0:
                break
            lev.u[...] = 0.0
            self._interior(lev, lev.u)[...] = pv if self.dim == 3 else pv[0]
            residual(lev.u, zero, self.alpha, self.beta, lev.h, self.lo, self.hi, self.first,
                     Ap)
            Ap *= -1.0
            a = rs / float(np.sum(pv * Ap))
            x += a * pv
            r -= a * Ap
            if self.singular:
                r -= r.mean()
            rs_new = float(np.sum(r * r))
            pv = r + (rs_new / rs) * pv
            rs = rs_new
        lev.u[...] = 0.0
        self._interior(lev, lev.u)[...] = x if self.dim == 3 else x[0]
        fill_halo(lev.u, self.lo, self.hi, self.first)

    def residual_norm(self) -> float:
        """2-norm of the current fine-level residual."""
        lev = self.levels[0]
        return float(np.sqrt(residual(lev.u, lev.f, self.alpha, self.beta, lev.h, self.lo,
                                      self.hi, self.first, lev.r)))

    def set_problem(self, f, u0=None):
        """Load right-hand side ``f`` (shape ``shape``) and initial guess (default 0)."""
        if tuple(f.shape) != self.shape:
            raise ParameterError(f"f must have shape {self.shape}, got {tuple(f.shape)}")
        lev = self.levels[0]
        fi = lev.f if self.dim == 3 else lev.f[0]
        fi[...] = f
        if self.singular:
            lev.f -= lev.f.mean()
        lev.u[...] = 0.0
        if u0 is not None:
            self._interior(lev, lev.u)[...] = u0

    def cycle(self):
        """One V-cycle on the loaded problem."""
        self._vcycle(0)
        if self.singular:
            lev = self.levels[0]
            self._interior(lev, lev.u)[...] -= self._interior(lev, lev.u).mean()

    def solution(self) -> np.ndarray:
        """Copy of the current fine-level iterate, shape ``shape``."""
        return self._interior(self.levels[0], self.levels[0].u).copy()

    def solve(self, f, u0=None, tol=None):
        """Solve ``(alpha - beta L) u = f``; returns ``(u, info)``.

        ``info = {"cycles": int, "rel_residual": float}``.  Raises ``RuntimeError`` if the
        tolerance is not reached in ``max_cycles`` cycles.
        """
        tol = self.tol if tol is None else tol
        self.set_problem(f, u0)
        lev = self.levels[0]
        fn = float(np.sqrt(np.sum(lev.f**2)))
        if fn == 0.0:
            return np.zeros(self.shape), {"cycles": 0, "rel_residual": 0.0}
        rel = self.residual_norm() / fn
        cycles = 0
        while rel > tol:
            if cycles >= self.max_cycles:
                raise RuntimeError(
                    f"multigrid did not converge: relative residual {rel:.3e} > {tol:.1e} after "
                    f"{cycles} V-cycles (shape {self.shape}, alpha {self.alpha}, beta {self.beta})")
            self.cycle()
            cycles += 1
            rel = self.residual_norm() / fn
        return self.solution(), {"cycles": cycles, "rel_residual": rel}
