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

import numpy as np

from ib_solver.fields import CellField
from ib_solver.fields.face_restriction import synchronise_component
from ib_solver.fields.ghosts import data_box
from ib_solver.fluid.composite import CompositeSolver
from ib_solver.fluid.measures import patch_divergence
from ib_solver.fluid.operators import as3d, ghost_offsets, gradient_kernel


def synchronise(fine, coarse) -> None:
    """Set every coarse face covered by the fine level (FaceFields of two consecutive
    levels) to the mean of the fine faces on it; then refill the coarse ghosts."""
    for d in range(fine.level.dim):
        synchronise_component(fine[d], coarse[d])
        coarse[d].fill_ghosts()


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
