"""The MAC projection on a composite (multi-level) grid.

Face-centred velocity lives on every level's patches (:class:`~ib_solver.fields.data.FaceField`
per level).  On the composite grid

* a coarse face that a finer level covers -- inside the fine region or on the coarse–fine
  interface -- carries the mean of the ``r^(dim-1)`` fine faces on it (*synchronisation*,
  :func:`synchronise`: the conservative restriction of face data, IBAMR's coarsening of
  face data after each step);
* the composite divergence ``D^c u`` of a valid cell is the level's MAC divergence of the
  synchronised faces, so the flux out of the fine region is the flux into the coarse one;
* the composite gradient ``G^c phi`` is each level's MAC gradient of ``phi`` with its
  coarse–fine ghosts (:class:`~ib_solver.fields.coarse_fine.CellCoarseFine`), synchronised.

``D^c G^c`` is then exactly the composite operator of :mod:`ib_solver.fluid.composite`
(its refluxing is this synchronisation), so :meth:`CompositeProjection.project` --
``L^c phi = D^c u``, ``u <- u - G^c phi`` -- leaves ``D^c u`` zero to the solver's tolerance,
and a second projection changes nothing to that tolerance.
"""

from __future__ import annotations

import itertools

import numpy as np
from scipy import sparse

from ib_solver.fields import CellField
from ib_solver.fields.coarse_fine import refinement_ratio
from ib_solver.fields.ghosts import data_box
from ib_solver.fields.rowmaps import RowMap
from ib_solver.fluid.composite import CompositeSolver
from ib_solver.fluid.measures import patch_divergence
from ib_solver.fluid.operators import as3d, ghost_offsets, gradient_kernel


def synchronise(fine, coarse) -> None:
    """Set every coarse face covered by the fine level (FaceFields of two consecutive
    levels) to the mean of the fine faces on it; then refill the coarse ghosts."""
    for d in range(fine.level.dim):
        synchronise_component(fine[d], coarse[d])
        coarse[d].fill_ghosts()


def synchronise_component(fcomp, ccomp) -> None:
    """:func:`synchronise` for one face component (``PatchArrays`` of the same component on
    two consecutive levels), without the ghost fill."""
    plans = fcomp.__dict__.setdefault("_sync_plans", {})   # kept with the fine data
    key = (id(ccomp.level), ccomp.ghosts)
    plan = plans.get(key)
    if plan is None or plan[0] is not ccomp.level:
        plan = plans[key] = (ccomp.level, _sync_map(fcomp, ccomp, _sync_plan(fcomp, ccomp)))
    plan[1].set(ccomp.buffer, fcomp.buffer)


def _sync_map(fcomp, ccomp, plan) -> RowMap:
    """:func:`_sync_plan` as one row map from the fine buffer to the coarse one."""
    rows, cols = [], []
    for k, sl, shape, _axes, writes in plan:
        arr = fcomp.arrays[k]
        fidx = (fcomp.offsets[k] + np.arange(arr.size).reshape(arr.shape))[sl]
        dim = fidx.ndim
        perm = [2 * a for a in range(dim)] + [2 * a + 1 for a in range(dim)]
        cshape = tuple(shape[2 * a] for a in range(dim))
        blocks = fidx.reshape(shape).transpose(perm).reshape(cshape + (-1,))
        for ck, dst, src in writes:
            carr = ccomp.arrays[ck]
            cidx = (ccomp.offsets[ck] + np.arange(carr.size).reshape(carr.shape))[dst]
            rows.append(cidx.ravel())
            cols.append(blocks[src].reshape(cidx.size, -1))
    if not rows:
        return RowMap(np.zeros(0, dtype=np.int64), sparse.csr_matrix((0, fcomp.buffer.size)))
    rows, cols = np.concatenate(rows), np.concatenate(cols)
    nb = cols.shape[1]
    A = sparse.csr_matrix((np.full(cols.size, 1.0 / nb), (np.repeat(np.arange(rows.size), nb),
                                                          cols.ravel())),
                          shape=(rows.size, fcomp.buffer.size))
    return RowMap(rows, A)


def _sync_plan(fcomp, ccomp) -> list:
    lf, lc, d = fcomp.level, ccomp.level, fcomp.d
    r = refinement_ratio(lf, lc)
    dim = lf.dim
    per = [(-m, 0, m) if m else (0,) for m in lc.period]
    plan = []
    for k, p in enumerate(lf.patches):
        fb = data_box(p, d)                        # fine faces lo..hi+1 along d
        sl = list(fb.slices(fcomp.origins[k]))
        # the fine faces on coarse faces: every r-th along d, blocks of r across
        sl[d] = slice(sl[d].start, sl[d].stop, r)
        cb = p.box.coarsen(r).faces(d)             # coarse faces covered, both ends
        shape = []
        for a in range(dim):
            shape += [cb.shape[a], 1] if a == d else [cb.shape[a], r]
        writes = []
        for s in itertools.product(*per):
            img = cb.shift(s)
            for ck, cp in enumerate(lc.patches):
                inter = data_box(cp, d).intersection(img)
                if not inter.empty:
                    writes.append((ck, inter.slices(ccomp.origins[ck]),
                                   inter.shift(tuple(-v for v in s)).slices(cb.lo)))
        plan.append((k, tuple(sl), tuple(shape), tuple(2 * a + 1 for a in range(dim)), writes))
    return plan


class CompositeProjection:
    """``u <- u - G^c phi`` with ``L^c phi = D^c u`` on the composite grid of a hierarchy.

    Parameters
    ----------
    hierarchy : Hierarchy
    bc_lo, bc_hi : per axis ``"neumann"`` (walls, inflow) or ``"dirichlet"`` (outflow) for
        ``phi``; ignored on periodic axes.
    tol : float
        Relative residual of the composite solve.
    """

    def __init__(self, hierarchy, bc_lo=None, bc_hi=None, tol: float = 1e-12):
        self.hierarchy = hierarchy
        self.solver = CompositeSolver(hierarchy, bc_lo, bc_hi, alpha=0.0, beta=1.0, tol=tol)
        self.dim = hierarchy.domain.dim

    def synchronise(self, u) -> None:
        """Synchronise the per-level FaceFields ``u`` from the finest level down."""
        for l in range(len(u) - 1, 0, -1):
            synchronise(u[l], u[l - 1])

    def divergence(self, u) -> list[CellField]:
        """``D^c u`` per level (valid cells meaningful); ``u`` is synchronised first."""
        self.synchronise(u)
        out = []
        for lev, f in zip(self.hierarchy.levels, u, strict=True):
            c = CellField(lev, 1)
            for k, p in enumerate(lev.patches):
                patch_divergence(f, k, c.arrays[k][p.box.slices(c.origins[k])])
            out.append(c)
        return out

    def max_divergence(self, u) -> float:
        """``max |D^c u|`` over the valid cells."""
        div = self.divergence(u)
        return float(np.abs(self.solver.to_vector(div)).max())

    def gradient(self, phi, u) -> None:
        """Subtract ``G^c phi`` (``phi`` per-level CellFields, ghost-filled by the composite
        solver) from the per-level FaceFields ``u`` on every face of their patches."""
        for lev, q, f in zip(self.hierarchy.levels, phi, u, strict=True):
            g0q, gq = ghost_offsets(self.dim, q.ghosts)
            for d in range(self.dim):
                comp = f[d]
                for k, p in enumerate(lev.patches):
                    fb = data_box(p, d)
                    grad = np.empty(fb.shape)
                    gradient_kernel(as3d(q.arrays[k]), d + 3 - self.dim, as3d(grad), lev.dx,
                                    g0q, gq)
                    comp.arrays[k][fb.slices(comp.origins[k])] -= grad
        for f in u:
            f.fill_ghosts()

    def project(self, u, x0=None):
        """Project the per-level FaceFields ``u`` in place; returns ``phi`` (per level) and
        the solver's ``{"iterations", "rel_residual"}``.  ``x0``: an initial guess of
        ``phi`` as a valid-cell vector (e.g. the previous step's)."""
        div = self.divergence(u)
        for c in div:           # (0 - 1 L^c) phi = -D^c u
            for a in c.arrays:
                a *= -1.0
        phi, info = self.solver.solve(div, x0=x0)
        self.gradient(phi, u)
        self.synchronise(u)
        return phi, info
