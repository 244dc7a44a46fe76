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

:class:`CompositeSolver` solves it, when small enough, directly: the operator
assembled as a sparse matrix (:mod:`ib_solver.fluid.composite_matrix`) and factorised once
(SuperLU); otherwise by restarted GMRES (``scipy.sparse.linalg.gmres``; the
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
from scipy import sparse

from ib_solver.fields import CellField, ScalarBC
from ib_solver.fields.coarse_fine import CellCoarseFine, gathers
from ib_solver.fields.rowmaps import RowMap
from ib_solver.fluid.multigrid import Multigrid
from ib_solver.fluid.operators import as3d, ghost_offsets, laplacian_sum
from ib_solver.fluid.poisson_fft import FFTPoisson
from ib_solver.mesh import Box
from undulate_shared.validation import require_nonnegative, require_positive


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


def gmres_solve(matvec, b, precondition, x0=None, tol=1e-10, restart=30, maxiter=200,
                project=None, what="composite solve"):
    """Restarted GMRES (``scipy.sparse.linalg.gmres``) to the *true* relative residual
    ``|b - A x| / |b| <= tol`` (GMRES stops on its own estimate: up to four restarts of it).

    ``matvec``, ``precondition``: callables on vectors; ``project`` (optional) is applied to
    every iterate (e.g. removing a null-space component).  Returns ``x`` and
    ``{"iterations", "rel_residual"}``; raises ``RuntimeError`` naming ``what`` if the
    tolerance is not reached.
    """
    n = b.size
    A = spla.LinearOperator((n, n), matvec=matvec, dtype=float)
    M = spla.LinearOperator((n, n), matvec=precondition, dtype=float)
    bn = float(np.linalg.norm(b))
    count = [0]

    def cb(_):
        count[0] += 1

    x = np.zeros(n) if x0 is None else np.asarray(x0, dtype=float)
    rel = np.inf
    for _ in range(4):
        x, _info = spla.gmres(A, b, x0=x, M=M, rtol=tol, atol=0.0, restart=restart,
                              maxiter=maxiter, callback=cb, callback_type="pr_norm")
        if project is not None:
            x = project(x)
        rel = float(np.linalg.norm(b - matvec(x))) / bn
        if rel <= tol:
            break
    info = {"iterations": count[0], "rel_residual": rel}
    if rel > tol:
        raise RuntimeError(f"{what} did not converge: relative residual {rel:.2e} > {tol:.1e} "
                           f"after {count[0]} GMRES iterations")
    return x, info


def _gather_index(field, plan, shape) -> np.ndarray:
    """Buffer indices of the entries a :func:`~ib_solver.fields.coarse_fine.gathers` plan
    copies (an array of ``shape``)."""
    out = np.empty(shape, dtype=np.int64)
    for k, src, dst in plan:
        arr = field.arrays[k]
        out[dst] = field.offsets[k] + np.arange(arr.size).reshape(arr.shape)[src]
    return out


def _scalar_kinds(domain, bc_lo, bc_hi):
    lo = ["periodic" if domain.periodic[a] else bc_lo[a] for a in range(domain.dim)]
    hi = ["periodic" if domain.periodic[a] else bc_hi[a] for a in range(domain.dim)]
    return lo, hi


#: the default smoothing sweeps of the FAC V-cycle, per level and leg
SMOOTH = 6
#: the default refresh of the coarse–fine ghosts during a level's smoothing ("once", "sweep")
GHOST_REFRESH = "sweep"
#: the default unknowns up to which a problem is factorised, per dimension
DIRECT_LIMIT = {2: 400_000, 3: 0}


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
    smooth : int, optional
        Red–black Gauss–Seidel sweeps before and after the coarse correction, per level.
        Default :data:`SMOOTH` (6).  Measured on the 3D eel's projection at L/64 (79 160
        cells, ratios 4, 4, the previous step's solution as first guess, GMRES to 1e-10): 11
        iterations with 4 sweeps and the ghosts interpolated once, 10, 9, 8, 7 with 4, 5, 6, 8
        sweeps and the ghosts refreshed every sweep; CPU per solve 1.03 s (4, once), 0.71 s
        (6, every sweep), 0.72 s (8).  With ratio 4 the smoother has to reach the waves
        between two and four fine cells long, which the coarse level cannot represent, and
        the ghosts that follow the fine cells next to the interface help it there.
    ghost_refresh : {"once", "sweep"}, optional
        When a level's smoothing interpolates its coarse–fine ghosts (:meth:`_smooth_level`):
        before every sweep (default :data:`GHOST_REFRESH`), or before its first sweep only.
    direct_limit : int, optional
        The operator is assembled as a sparse matrix
        (:mod:`ib_solver.fluid.composite_matrix`; on a bounded domain with its physical
        rules); up to this many unknowns (default
        :data:`DIRECT_LIMIT`: 400 000 in 2D, 0 in 3D) it is factorised once (SuperLU) and
        every solve is direct, above it GMRES uses the assembled matrix.  0: GMRES in every
        case.  In 3D the fill-in makes the factorisation cost more than it saves (1.4 s for
        the 23 000 cells of the 3D eel at L/32, whose hierarchy changes every few regrids
        early on; ``benchmarks/bench_composite_poisson.py``).
    assemble : bool
        Assemble the operator (GMRES multiplies by the matrix, faster
        than the ghost fills and stencils of :meth:`matvec`); False keeps GMRES matrix-free.
    """

    def __init__(self, hierarchy, bc_lo=None, bc_hi=None, alpha: float = 0.0,
                 beta: float = 1.0, tol: float = 1e-10, smooth: int | None = None,
                 direct_limit: int | None = None, assemble: bool = True,
                 ghost_refresh: str | None = None):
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
        self.smooth = SMOOTH if smooth is None else smooth
        self.ghost_refresh = GHOST_REFRESH if ghost_refresh is None else ghost_refresh
        if self.ghost_refresh not in ("once", "sweep"):
            raise ValueError(f"ghost_refresh must be 'once' or 'sweep', got {ghost_refresh!r}")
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
        self._index = {}
        self._matrix = None          # the assembled operator
        self._lu = None
        self.assemble = bool(assemble)
        #: unknowns up to which a problem is solved directly (sparse LU)
        self.direct_limit = (DIRECT_LIMIT[self.dim] if direct_limit is None
                             else direct_limit)
        self._prolong = [None] * len(self.levels)
        self.last_info = {}

    # ------------------------------------------------------------------ vectors
    def _valid_index(self, fields):
        """Per level, the buffer indices of the valid cells of fields laid out as ``fields``
        (in the order of :meth:`to_vector`), and where each level starts in the vector."""
        key = tuple(f.ghosts for f in fields)
        got = self._index.get(key)
        if got is None:
            idx, starts = [], [0]
            for l, f in enumerate(fields):
                parts = []
                for k, p in enumerate(self.levels[l].patches):
                    base = f.offsets[k] + np.arange(f.arrays[k].size).reshape(f.arrays[k].shape)
                    parts.append(base[p.box.slices(f.origins[k])][self.masks[l][k]])
                idx.append(np.concatenate(parts))
                starts.append(starts[-1] + idx[-1].size)
            got = self._index[key] = (idx, starts)
        return got

    def to_vector(self, fields) -> np.ndarray:
        """The valid-cell values of per-level cell fields, concatenated."""
        idx, _ = self._valid_index(fields)
        return np.concatenate([f.buffer[i] for f, i in zip(fields, idx, strict=True)])

    def from_vector(self, x, fields) -> None:
        """Set the valid cells of per-level cell fields from ``x``."""
        idx, starts = self._valid_index(fields)
        for l, f in enumerate(fields):
            f.buffer[idx[l]] = x[starts[l]:starts[l + 1]]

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
        bufs, out = [], []
        for lev in self.levels:
            offsets = [0]
            for p in lev.patches:
                offsets.append(offsets[-1] + p.box.size)
            buf = np.empty(offsets[-1])
            bufs.append(buf)
            out.append([buf[o:o + p.box.size].reshape(p.box.shape)
                        for o, p in zip(offsets, lev.patches, strict=False)])
        for l in range(len(self.levels)):
            self.level_apply(l, fields[l], out[l])
        for l in range(1, len(self.levels)):
            key = (l, fields[l].ghosts, fields[l - 1].ghosts)
            R = self._reflux_plans.get(key)
            if R is None:
                R = self._reflux_plans[key] = RowMap(
                    None, *self._reflux_matrices(l, fields[l], fields[l - 1]))
            R.add(bufs[l - 1], fields[l].buffer, fields[l - 1].buffer)
        return out

    def _reflux_matrices(self, l, fine, coarse):
        """:meth:`_reflux` as two sparse matrices ``(Rf, Rc)``: the change of the coarse
        result buffer (cells of level ``l - 1``'s patches in patch order) is
        ``Rf @ fine.buffer + Rc @ coarse.buffer``."""
        hf, hc = self.levels[l].dx, self.levels[l - 1].dx
        beta = self.beta
        lev = self.levels[l - 1]
        out_off = [0]
        for p in lev.patches:
            out_off.append(out_off[-1] + p.box.size)
        rf, cf_, vf, rc, cc, vc = [], [], [], [], [], []
        for k, sl_in, sl_out, shape, _sign, g_out, g_in, vshape, adds in (
                self._reflux_plan(l, side, fine, coarse) for side in self.cf[l].sides):
            arr = fine.arrays[k]
            base = fine.offsets[k] + np.arange(arr.size).reshape(arr.shape)
            dim = len(vshape)
            perm = [2 * b for b in range(dim)] + [2 * b + 1 for b in range(dim)]
            blk_in = base[sl_in].reshape(shape).transpose(perm).reshape(int(np.prod(vshape)), -1)
            blk_out = base[sl_out].reshape(shape).transpose(perm).reshape(
                int(np.prod(vshape)), -1)
            nb = blk_in.shape[1]
            qo = _gather_index(coarse, g_out, vshape).ravel()
            qi = _gather_index(coarse, g_in, vshape).ravel()
            cells = np.arange(int(np.prod(vshape))).reshape(vshape)
            for ok, osl, vsl in adds:
                tgt = (out_off[ok] + np.arange(lev.patches[ok].box.size).reshape(
                    lev.patches[ok].box.shape)[osl]).ravel()
                src = cells[vsl].ravel()
                w = beta / (hc * hf * nb)
                rf += [np.repeat(tgt, nb), np.repeat(tgt, nb)]
                cf_ += [blk_in[src].ravel(), blk_out[src].ravel()]
                vf += [np.full(tgt.size * nb, -w), np.full(tgt.size * nb, w)]
                rc += [tgt, tgt]
                cc += [qi[src], qo[src]]
                vc += [np.full(tgt.size, beta / hc**2), np.full(tgt.size, -beta / hc**2)]
        n = out_off[-1]
        cat = np.concatenate
        if not rf:
            return (sparse.csr_matrix((n, fine.buffer.size)),
                    sparse.csr_matrix((n, coarse.buffer.size)))
        return (sparse.csr_matrix((cat(vf), (cat(rf), cat(cf_))), shape=(n, fine.buffer.size)),
                sparse.csr_matrix((cat(vc), (cat(rc), cat(cc))), shape=(n, coarse.buffer.size)))

    def _reflux_plan(self, l, side, fine, coarse):
        """The slices and copies the refluxing of one side needs (:meth:`_reflux_matrices`):
        on a coarse face of a coarse–fine interface the coarse flux is replaced by the mean of
        the fine fluxes through it, in the coarse cell outside."""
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
        with ``e``'s coarse–fine ghosts from level ``l - 1``: interpolated before the first
        sweep and kept through the sweeps (``ghost_refresh`` "once"), or refreshed before
        every sweep ("sweep"; the ghosts also depend on the fine cells next to the
        interface); either way a fixed linear map, so a valid preconditioner."""
        lev = self.levels[l]
        g0, g = ghost_offsets(self.dim, e.ghosts)
        every = self.ghost_refresh == "sweep"
        for sweep in range(sweeps):
            for colour in (0, 1):
                if l > 0 and colour == 0 and (every or sweep == 0):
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

    def _assembled(self):
        """The operator as a sparse matrix (:mod:`ib_solver.fluid.composite_matrix`), built on
        first use; None when ``assemble`` is off (matrix-free)."""
        if self._matrix is None and self.assemble:
            from ib_solver.fluid.composite_matrix import cell_operator

            self._matrix = cell_operator(self)
        return self._matrix

    def _direct_solver(self):
        """The sparse LU factors of the assembled operator (bordered by the volume
        constraint when singular), built on first use; None when the operator is not
        assembled or too large for a direct solve (``direct_limit``)."""
        if self._lu is None and self.size <= self.direct_limit and self._assembled() is not None:
            A = self._matrix
            if self.singular:
                # the solution is fixed up to a constant: pin the first unknown (a cell of
                # the coarsest level) to zero -- its equation follows from the others for a
                # compatible right-hand side -- and remove the volume mean afterwards
                A = A.tocsr(copy=True)
                A.data[A.indptr[0]:A.indptr[1]] = 0.0
                A = A + sparse.csr_matrix(([1.0], ([0], [0])), shape=A.shape)
                A.eliminate_zeros()
            self._lu = spla.splu(sparse.csc_matrix(A), permc_spec="MMD_AT_PLUS_A")
        return self._lu

    def _direct_solve(self, b) -> np.ndarray:
        if self.singular:
            b = b.copy()
            b[0] = 0.0
            x = self._lu.solve(b)
            return x - np.dot(x, self.volumes) / self.volumes.sum()
        return self._lu.solve(b)

    def _prolong_add(self, l) -> None:
        """Add the coarse correction, piecewise constant, to every cell of level ``l``."""
        e, ec = self._e[l], self._e[l - 1]
        if self._prolong[l] is None:
            self._prolong[l] = self._prolong_map(l, e, ec)
        self._prolong[l].add(e.buffer, ec.buffer)

    def _prolong_map(self, l, e, ec) -> RowMap:
        r = self.cf[l].r
        rows, cols = [], []
        for k, p in enumerate(self.levels[l].patches):
            fidx = (e.offsets[k] + np.arange(e.arrays[k].size).reshape(e.arrays[k].shape))[
                p.box.slices(e.origins[k])]
            cbox = p.box.coarsen(r)
            cidx = _gather_index(ec, gathers(ec, cbox), cbox.shape)
            for ax in range(self.dim):
                cidx = np.repeat(cidx, r, axis=ax)
            rows.append(fidx.ravel())
            cols.append(cidx.ravel())
        rows, cols = np.concatenate(rows), np.concatenate(cols)
        P = sparse.csr_matrix((np.ones(rows.size), (np.arange(rows.size), cols)),
                              shape=(rows.size, ec.buffer.size))
        return RowMap(rows, P)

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
        if self._direct_solver() is not None:
            x = self._direct_solve(b)
            rel = float(np.linalg.norm(b - self._matrix @ x)) / bn
            self.last_info = {"iterations": 0, "rel_residual": rel, "direct": True}
            if rel > max(tol, 1e-9):
                raise RuntimeError(f"composite direct solve: relative residual {rel:.2e}")
            self.from_vector(x, q)
            self.fill(q)
            return q, self.last_info
        A = self._assembled()
        matvec = self.matvec if A is None else A.dot
        project = ((lambda v: v - np.dot(v, self.volumes) / self.volumes.sum())
                   if self.singular else None)
        x, self.last_info = gmres_solve(matvec, b, self.precondition, x0, tol, 30, maxiter,
                                        project)
        self.from_vector(x, q)
        self.fill(q)
        return q, self.last_info
