"""Cell-centred elliptic solves on a composite (multi-level) grid: ``(alpha - beta L^c) q = f``.

The composite grid is the union of the *valid* cells of every level: the cells of a level's
patches not covered by the next finer level.  The composite Laplacian is conservative
(Martin & Colella 2000; Almgren et al. 1998, J. Comput. Phys. 142:1):

* on each level the face fluxes ``F = (q[i] - q[i-1]) / h`` are taken from the padded,
  ghost-filled arrays -- same-level copies, then the quadratic coarse–fine interpolation of
  :class:`~ib_solver.fields.coarse_fine.CellCoarseFine` (coarse data averaged down first),
  then the physical rules (:class:`~ib_solver.fields.boundary.ScalarBC`);
* on a coarse face of a coarse–fine interface the coarse flux is replaced by the mean of the
  fine fluxes through it (refluxing), so the flux out of the fine region is the flux into the
  coarse one;
* ``(L^c q)_c = sum_a (F[c + e_a] - F[c]) / h`` on the valid cells.

A constant ``q`` gives zero fluxes, and the volume-weighted sum of ``L^c q`` telescopes to the
boundary fluxes: with periodic or zero-Neumann sides and ``alpha = 0`` the problem is
singular, solvable when ``sum f dV = 0``, and its solution is returned with zero volume mean.

:class:`CompositeSolver` solves it by restarted GMRES (``scipy.sparse.linalg.gmres``; the
operator is not symmetric at the interfaces) preconditioned by one multiplicative FAC V-cycle
(McCormick 1989): going down, red–black Gauss–Seidel on each fine level (whole level, the
residual of the finer level averaged onto the cells it covers), its residual averaged onto
the next coarser level; an exact solve on level 0 (Fourier on a periodic domain, the
geometric multigrid of :mod:`ib_solver.fluid.multigrid` otherwise); going up, the coarse
correction interpolated (piecewise constant) and smoothed again.
"""

from __future__ import annotations

import itertools

import numba
import numpy as np
import scipy.sparse.linalg as spla

from ib_solver.fields import CellField, ScalarBC
from ib_solver.fields.coarse_fine import CellCoarseFine, gather_box, gathers
from ib_solver.fluid.multigrid import Multigrid
from ib_solver.fluid.operators import as3d, ghost_offsets, laplacian_sum
from ib_solver.fluid.poisson_fft import FFTPoisson
from ib_solver.mesh import Box
from kinematics.validation import require_nonnegative, require_positive


@numba.njit(cache=True)
def flux_divergence_kernel(q, out, alpha, beta, h, g0, g):
    """``out = alpha q - beta L q`` on the interior of the padded 3-D view ``q``
    (five/seven-point Laplacian; ghost offsets as in :mod:`ib_solver.fluid.operators`)."""
    n0, n1, n2 = out.shape
    inv = beta / (h * h)
    for i in range(n0):
        I = i + g0
        for j in range(n1):
            J = j + g
            for k in range(n2):
                K = k + g
                out[i, j, k] = alpha * q[I, J, K] - inv * laplacian_sum(q, I, J, K, g0)


@numba.njit(cache=True)
def rbgs_colour_kernel(q, f, alpha, beta, h, g0, g, colour, parity):
    """One red–black Gauss–Seidel half-sweep of ``(alpha - beta L) q = f`` on the padded 3-D
    view ``q`` (cells with ``(i + j + k + parity) % 2 == colour``); ghosts are not touched."""
    n0, n1, n2 = f.shape
    c = beta / (h * h)
    dim = 3 if g0 > 0 else 2
    inv = 1.0 / (alpha + 2.0 * dim * c)
    for i in range(n0):
        I = i + g0
        for j in range(n1):
            J = j + g
            for k in range((i + j + colour + parity) % 2, n2, 2):
                K = k + g
                s = q[I, J + 1, K] + q[I, J - 1, K] + q[I, J, K + 1] + q[I, J, K - 1]
                if g0 > 0:
                    s += q[I + 1, J, K] + q[I - 1, J, K]
                q[I, J, K] = (f[i, j, k] + c * s) * inv


def _scalar_kinds(domain, bc_lo, bc_hi):
    lo = ["periodic" if domain.periodic[a] else bc_lo[a] for a in range(domain.dim)]
    hi = ["periodic" if domain.periodic[a] else bc_hi[a] for a in range(domain.dim)]
    return lo, hi


class CompositeSolver:
    """``(alpha - beta L^c) q = f`` on the valid cells of a hierarchy (module docstring).

    Parameters
    ----------
    hierarchy : Hierarchy
        Level 0 covers the domain; finer levels properly nested, aligned with coarse cells.
    bc_lo, bc_hi : sequence of str
        Per axis ``"neumann"`` or ``"dirichlet"`` (zero on the side); ignored on periodic
        axes.
    alpha, beta : float
        ``alpha >= 0``, ``beta > 0``.
    tol : float
        Relative residual (2-norm over the valid cells) at which :meth:`solve` stops.
    smooth : int
        Red–black Gauss–Seidel sweeps before and after the coarse correction, per level.
    """

    def __init__(self, hierarchy, bc_lo=None, bc_hi=None, alpha: float = 0.0,
                 beta: float = 1.0, tol: float = 1e-10, smooth: int = 2):
        self.hierarchy = hierarchy
        dom = hierarchy.domain
        self.dim = dom.dim
        bc_lo = bc_lo or ["neumann"] * self.dim
        bc_hi = bc_hi or ["neumann"] * self.dim
        self.bc_lo, self.bc_hi = _scalar_kinds(dom, bc_lo, bc_hi)
        self.bc = ScalarBC(dom, self.bc_lo, self.bc_hi)
        self.alpha = require_nonnegative("alpha", alpha)
        self.beta = require_positive("beta", beta)
        self.tol = tol
        self.smooth = smooth
        self.levels = hierarchy.levels
        self.cf = [None] + [CellCoarseFine(self.levels[l], self.levels[l - 1])
                            for l in range(1, len(self.levels))]
        # valid-cell masks per level and patch (True: not covered by the next finer level)
        self.masks = []
        for l, lev in enumerate(self.levels):
            ms = []
            for p in lev.patches:
                m = np.ones(p.box.shape, dtype=bool)
                if l + 1 < len(self.levels):
                    r = self.cf[l + 1].r
                    for fp in self.levels[l + 1].patches:
                        inter = p.box.intersection(fp.box.coarsen(r))
                        if not inter.empty:
                            m[inter.slices(p.box.lo)] = False
                ms.append(m)
            self.masks.append(ms)
        self.size = sum(int(m.sum()) for ms in self.masks for m in ms)
        self.volumes = np.concatenate([np.full(int(m.sum()), lev.cell_volume)
                                       for lev, ms in zip(self.levels, self.masks, strict=True)
                                       for m in ms])
        self.singular = self.alpha == 0.0 and all(k in ("periodic", "neumann")
                                                  for k in self.bc_lo + self.bc_hi)
        self._q = [CellField(lev, 1, self.bc) for lev in self.levels]
        self._r = [CellField(lev, 1) for lev in self.levels]
        self._e = [CellField(lev, 1, self.bc) for lev in self.levels]
        self._rr = [CellField(lev, 1) for lev in self.levels]       # V-cycle scratch
        self._ax = [[np.empty(p.box.shape) for p in lev.patches] for lev in self.levels]
        lev0 = self.levels[0]
        if dom.all_periodic:
            self._bottom = FFTPoisson(lev0, workers=1)
        else:
            self._bottom = Multigrid(lev0.n, lev0.dx, ("cell",) * self.dim, self.bc_lo,
                                     self.bc_hi, self.alpha, self.beta, tol=1e-12,
                                     max_cycles=100)
        self._reflux_plans = {}
        self.last_info = {}

    # ------------------------------------------------------------------ vectors
    def to_vector(self, fields) -> np.ndarray:
        """The valid-cell values of per-level cell fields, concatenated."""
        parts = []
        for l, f in enumerate(fields):
            for k, p in enumerate(self.levels[l].patches):
                parts.append(f.arrays[k][p.box.slices(f.origins[k])][self.masks[l][k]])
        return np.concatenate(parts)

    def from_vector(self, x, fields) -> None:
        """Set the valid cells of per-level cell fields from ``x``."""
        i = 0
        for l, f in enumerate(fields):
            for k, p in enumerate(self.levels[l].patches):
                m = self.masks[l][k]
                n = int(m.sum())
                f.arrays[k][p.box.slices(f.origins[k])][m] = x[i:i + n]
                i += n

    # ------------------------------------------------------------------ operator
    def fill(self, fields, homogeneous_cf: bool = False) -> None:
        """Average down (finest first), then fill every level's ghosts (coarsest first):
        coarse–fine interpolation, same-level copies, physical rules."""
        for l in range(len(self.levels) - 1, 0, -1):
            self.cf[l].average_down(fields[l], fields[l - 1])
        for l, f in enumerate(fields):
            if l > 0:
                self.cf[l].interpolate(f, fields[l - 1])
            f.fill_ghosts()

    def level_apply(self, l, field, out) -> None:
        """``alpha q - beta L q`` on every cell of level ``l``'s patches (ghosts filled),
        without refluxing; ``out`` a list of arrays of the patches' shapes."""
        lev = self.levels[l]
        g0, g = ghost_offsets(self.dim, field.ghosts)
        for k, _p in enumerate(lev.patches):
            flux_divergence_kernel(as3d(field.arrays[k]), as3d(out[k]), self.alpha, self.beta,
                                   lev.dx, g0, g)

    def apply(self, fields) -> list[list[np.ndarray]]:
        """``(alpha - beta L^c) q`` per level and patch (valid cells meaningful)."""
        self.fill(fields)
        out = [[np.empty(p.box.shape) for p in lev.patches] for lev in self.levels]
        for l in range(len(self.levels)):
            self.level_apply(l, fields[l], out[l])
        for l in range(1, len(self.levels)):
            self._reflux(l, fields[l], fields[l - 1], out[l - 1])
        return out

    def _reflux(self, l, fine, coarse, out) -> None:
        """Replace the coarse fluxes through the coarse–fine interface of level ``l`` by the
        mean of the fine fluxes, in the coarse result ``out`` (coarse cells outside)."""
        plans = self._reflux_plans.get(l)
        if plans is None:
            plans = self._reflux_plans[l] = [self._reflux_plan(l, side, fine, coarse)
                                             for side in self.cf[l].sides]
        hf, hc = self.levels[l].dx, self.levels[l - 1].dx
        carrs = coarse.arrays
        for k, sl_in, sl_out, shape, sign, g_out, g_in, vshape, adds in plans:
            arr = fine.arrays[k]
            fmean = ((arr[sl_in] - arr[sl_out]) * (sign / hf)).reshape(shape).mean(
                axis=tuple(range(1, len(shape), 2)))
            qo, qi = np.empty(vshape), np.empty(vshape)
            for ck, csl, vsl in g_out:
                qo[vsl] = carrs[ck][csl]
            for ck, csl, vsl in g_in:
                qi[vsl] = carrs[ck][csl]
            # the coarse flux through the same face, positive along +a: sign (qi - qo) / hc;
            # the outside cell's divergence has this face as its upper (lo side) or lower
            # (hi side) face: out = alpha q - beta div F
            corr = (-self.beta / hc) * (fmean - sign * (qi - qo) / hc) * sign
            for ok, osl, vsl in adds:
                out[ok][osl] += corr[vsl]

    def _reflux_plan(self, l, side, fine, coarse):
        """The slices and copies :meth:`_reflux` needs for one side (computed once)."""
        k, a, upper = side
        cf, dim = self.cf[l], self.dim
        r = cf.r
        p = self.levels[l].patches[k]
        box, o = p.box, fine.origins[k]
        inner = box.hi[a] if upper else box.lo[a]
        outer = inner + 1 if upper else inner - 1
        sl_in = [slice(box.lo[b] - o[b], box.hi[b] - o[b] + 1) for b in range(dim)]
        sl_out = list(sl_in)
        sl_in[a] = slice(inner - o[a], inner - o[a] + 1)
        sl_out[a] = slice(outer - o[a], outer - o[a] + 1)
        cbox = box.coarsen(r)
        shape = []
        for b in range(dim):
            shape += [1, 1] if b == a else [cbox.shape[b], r]
        ci = cbox.hi[a] + 1 if upper else cbox.lo[a] - 1
        cin = cbox.hi[a] if upper else cbox.lo[a]
        lo, hi = list(cbox.lo), list(cbox.hi)
        lo[a] = hi[a] = ci
        outside = Box(tuple(lo), tuple(hi))
        lo[a] = hi[a] = cin
        covered = Box(tuple(lo), tuple(hi))
        sign = -1.0 if upper else 1.0
        # the coarse cells (outside, possibly beyond a periodic side) that receive the change
        lev = self.levels[l - 1]
        per = [(-m, 0, m) if m else (0,) for m in lev.period]
        adds = []
        for s in itertools.product(*per):
            img = outside.shift(s)
            for ck, cp in enumerate(lev.patches):
                inter = cp.box.intersection(img)
                if not inter.empty:
                    adds.append((ck, inter.slices(cp.box.lo),
                                 inter.shift(tuple(-v for v in s)).slices(outside.lo)))
        return (k, tuple(sl_in), tuple(sl_out), tuple(shape), sign, gathers(coarse, outside),
                gathers(coarse, covered), outside.shape, adds)

    def matvec(self, x) -> np.ndarray:
        """The operator on a valid-cell vector."""
        self.from_vector(x, self._q)
        out = self.apply(self._q)
        parts = [out[l][k][self.masks[l][k]] for l in range(len(self.levels))
                 for k in range(len(self.levels[l].patches))]
        return np.concatenate(parts)

    # ------------------------------------------------------------------ preconditioner
    def _smooth_level(self, l, e, f, sweeps) -> None:
        """Red–black Gauss–Seidel on every cell of level ``l`` for ``(alpha - beta L) e = f``
        with ``e``'s coarse–fine ghosts from level ``l - 1`` (kept fixed; the ghosts, which
        also depend on the fine cells next to the interface, are refreshed once per sweep)."""
        lev = self.levels[l]
        g0, g = ghost_offsets(self.dim, e.ghosts)
        for _ in range(sweeps):
            for colour in (0, 1):
                if l > 0 and colour == 0:
                    self.cf[l].interpolate(e, self._e[l - 1])
                e.fill_ghosts()
                for k, p in enumerate(lev.patches):
                    parity = sum(p.box.lo) % 2
                    rbgs_colour_kernel(as3d(e.arrays[k]), as3d(f[k]), self.alpha, self.beta,
                                       lev.dx, g0, g, colour, parity)
        if l > 0:
            self.cf[l].interpolate(e, self._e[l - 1])
        e.fill_ghosts()

    def precondition(self, rvec) -> np.ndarray:
        """One FAC V-cycle for the residual vector ``rvec``; returns the correction."""
        L = len(self.levels)
        # the residual per level on every cell (covered cells: from the finer level, below)
        self.from_vector(rvec, self._r)
        res = [[r.arrays[k][p.box.slices(r.origins[k])] for k, p in enumerate(lev.patches)]
               for lev, r in zip(self.levels, self._r, strict=True)]
        for e in self._e:
            for a in e.arrays:
                a[...] = 0.0
        for l in range(L - 1, 0, -1):
            self._smooth_level(l, self._e[l], res[l], self.smooth)
            # the level's residual, averaged onto the coarse cells it covers
            rr = self._rr[l]
            self.level_apply(l, self._e[l], self._ax[l])
            for k, p in enumerate(self.levels[l].patches):
                rr.arrays[k][p.box.slices(rr.origins[k])] = res[l][k] - self._ax[l][k]
            self.cf[l].average_down(rr, self._r[l - 1])
        # exact solve on level 0 (it covers the domain: one patch array in the owned layout)
        f0 = self._r[0].gather()
        if self.singular:
            f0 -= f0.mean()
        if isinstance(self._bottom, FFTPoisson):
            e0 = self._bottom.solve(f0, self.alpha, self.beta)
        else:
            e0 = self._bottom.solve(f0)[0]
        self._e[0].scatter(e0)
        for l in range(1, L):
            self._prolong_add(l)
            self._smooth_level(l, self._e[l], res[l], self.smooth)
        return self.to_vector(self._e)

    def _prolong_add(self, l) -> None:
        """Add the coarse correction, piecewise constant, to every cell of level ``l``."""
        r = self.cf[l].r
        e, ec = self._e[l], self._e[l - 1]
        for k, p in enumerate(self.levels[l].patches):
            cvals = gather_box(ec, p.box.coarsen(r))
            for ax in range(self.dim):
                cvals = np.repeat(cvals, r, axis=ax)
            e.arrays[k][p.box.slices(e.origins[k])] += cvals

    # ------------------------------------------------------------------ solve
    def solve(self, f_fields, x0=None, tol=None, maxiter=200):
        """Solve for ``q`` given ``f`` (per-level cell fields, valid cells read); returns the
        per-level solution fields (ghosts filled, covered cells averaged down) and
        ``{"iterations", "rel_residual"}``.  Raises ``RuntimeError`` if not converged."""
        tol = self.tol if tol is None else tol
        b = self.to_vector(f_fields)
        if self.singular:
            b = b - np.dot(b, self.volumes) / self.volumes.sum()
        bn = float(np.linalg.norm(b))
        q = [CellField(lev, 1, self.bc) for lev in self.levels]
        if bn == 0.0:
            self.fill(q)
            return q, {"iterations": 0, "rel_residual": 0.0}
        n = self.size
        A = spla.LinearOperator((n, n), matvec=self.matvec)
        M = spla.LinearOperator((n, n), matvec=self.precondition)
        count = [0]

        def cb(_):
            count[0] += 1

        x = np.zeros(n) if x0 is None else np.asarray(x0, dtype=float)
        rel = np.inf
        for _ in range(4):   # GMRES stops on its own residual estimate: check the true one
            x, _info = spla.gmres(A, b, x0=x, M=M, rtol=tol, atol=0.0, restart=30,
                                  maxiter=maxiter, callback=cb, callback_type="pr_norm")
            if self.singular:
                x = x - np.dot(x, self.volumes) / self.volumes.sum()
            rel = float(np.linalg.norm(b - self.matvec(x))) / bn
            if rel <= tol:
                break
        self.last_info = {"iterations": count[0], "rel_residual": rel}
        if rel > tol:
            raise RuntimeError(f"composite solve did not converge: relative residual {rel:.2e} "
                               f"> {tol:.1e} after {count[0]} GMRES iterations")
        self.from_vector(x, q)
        self.fill(q)
        return q, self.last_info
