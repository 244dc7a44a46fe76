"""Helmholtz solves for face-centred (MAC) data on a composite grid: the viscous solves.

For one velocity component ``d``, ``(alpha - beta L^c) u = f`` on the *valid faces* of the
hierarchy:

* on a fine level, every face a patch holds (``lo..hi+1`` along ``d``, its end faces on the
  coarse–fine interface included) except those that are copies of another patch's owned
  faces (:mod:`ib_solver.fields.ghosts`);
* on a coarser level, the same, minus every face the next finer level covers (inside it or
  on its boundary): those carry the mean of the fine faces on them (synchronisation,
  :func:`~ib_solver.fluid.composite_mac.synchronise_component`).

``L^c`` is each level's five/seven-point Laplacian on its padded patch arrays, the ghosts
filled by, in order: synchronisation (finest level down), then for each level (coarsest
first) the coarse–fine interpolation of :class:`~ib_solver.fields.coarse_fine.FaceCoarseFine`
and the same-level copies.  A coarse valid face next to the fine region thus sees the
synchronised faces, a fine face at the interface the interpolated ghosts.  The operator is not
conservative across the interface (there is no flux to reflux for a face unknown).  The
coarse–fine ghosts are third-order accurate, but a synchronised face is the *mean* of the
``r^(dim-1)`` fine faces on it, which differs from the value at its centre by
``(r^2 - 1) h_f^2 / 24`` times the second derivatives across it: read by the coarse
five/seven-point stencil next to the fine level as a point value, that is an ``O(1)``
truncation error on one layer of coarse faces, and the solution error there is first order
once it dominates the second-order error elsewhere (measured on a periodic box, the
manufactured solution of ``tests/ib_solver/test_composite_ns.py``, ratio 2: maximum-norm
orders 1.91, 1.90, 0.96 from 16 to 128 coarse cells; ratio 4: 1.90, 1.78, 0.69).  With
``point_values`` (:class:`CompositeFaceHelmholtz`, :func:`fill_composite_face`) the covered
faces are turned into point values after the synchronisation -- ``u - c sum_b delta_b^2 u``
across the component, :func:`~ib_solver.fields.face_restriction.covered_point_values` --
before the coarse stencils and the next level's coarse–fine ghosts read them, and the
operator is second order (2.01, 2.00, 2.00 and 2.01, 1.99, 1.99 there; walls:
``tests/ib_solver/test_composite_bounded.py``).  The projection is not affected: it
synchronises again (means) before it takes the composite divergence.  On by default since 2026-12-21; the adaptive runs of
VALIDATION.md made before used the means (on the G1 eel at 128 cells per L to t = 1/f the
switch changes the velocity by 3e-6 relative, for 1.6 % more CPU).

Solver: restarted GMRES (``scipy.sparse.linalg.gmres``; the operator is not symmetric at the
interfaces) with a point-Jacobi preconditioner.  For the Crank–Nicolson viscous step
``alpha = rho/dt``, ``beta = mu/2``, the operator is ``alpha (I - (beta/alpha) L)``, whose
spectrum on the finest level lies in ``[1, 1 + 2 dim * mu dt / (rho h^2)]``: with the viscous
limit of :meth:`ib_solver.fluid.navier_stokes.INSSolver.stable_dt` (``mu dt/(rho h^2) <=
1/(2 dim)``) its condition number is at most 2, and Jacobi-GMRES converges in a few
iterations, which a multigrid V-cycle would not improve; without that limit the iterations
grow with ``mu dt / (rho h^2)`` (reported in ``last_info``).

Bounded domains (walls, slip walls, inflow-outflow; the semantics of
:mod:`ib_solver.fluid.bounded`): along its own non-periodic axis the component's boundary
faces (index 0 and ``n`` of each level) are prescribed, not unknowns; the physical ghosts of
the operator are the homogeneous rules of
:class:`~ib_solver.fields.boundary.HomogeneousVelocityBC` (wall: zero face, ghosts odd;
tangential ghost ``-mirror`` at a wall or the inflow, ``+mirror`` at a slip wall, the last
interior value at the outflow), applied after the same-level copies of every fill, the
coarse–fine ghosts of a fine patch touching the boundary included (their coarse values beyond
the boundary are the coarse level's own physical ghosts).  Inhomogeneous boundary values
(inflow, the convective outflow face) enter by defect correction
(:meth:`CompositeFaceHelmholtz.correct`): the residual of a guess that carries them, computed
with the full rules of :class:`~ib_solver.fields.boundary.VelocityBC`, then a homogeneous solve
for the correction, as the uniform solver does.
"""

from __future__ import annotations

import itertools

import numpy as np

from ib_solver.fields.boundary import HomogeneousVelocityBC
from ib_solver.fields.coarse_fine import FaceCoarseFine, refinement_ratio
from ib_solver.fields.data import PatchArrays
from ib_solver.fields.face_restriction import covered_point_values, synchronise_component
from ib_solver.fields.ghosts import data_box
from ib_solver.fluid.composite import flux_divergence_kernel, gmres_solve
from ib_solver.fluid.operators import as3d, ghost_offsets
from ib_solver.mesh import Box
from undulate_shared.validation import require_nonnegative, require_positive


def valid_face_masks(hierarchy, d: int) -> list[list[np.ndarray]]:
    """Per level and patch, a boolean array over the patch's faces of component ``d`` (its
    data box): True on the faces that are unknowns of the composite grid (module doc; on a
    non-periodic axis ``d`` the boundary faces are prescribed, not unknowns)."""
    levels = hierarchy.levels
    out = []
    bounded = not hierarchy.domain.periodic[d]
    for l, lev in enumerate(levels):
        probe = PatchArrays(lev, d, 0)
        ms = []
        for p in lev.patches:
            m = np.ones(data_box(p, d).shape, dtype=bool)
            if bounded:
                sl = [slice(None)] * lev.dim
                if p.box.lo[d] == 0:
                    sl[d] = 0
                    m[tuple(sl)] = False
                if p.box.hi[d] == lev.n[d] - 1:
                    sl[d] = -1
                    m[tuple(sl)] = False
            ms.append(m)
        for (dp, _dst, _sp, _src), (dbox, _) in zip(probe.schedule.ops, probe.schedule.boxes,
                                                     strict=True):
            fb = data_box(lev.patches[dp], d)
            inter = fb.intersection(dbox)
            if not inter.empty:
                ms[dp][inter.slices(fb.lo)] = False
        if l + 1 < len(levels):
            fine = levels[l + 1]
            r = refinement_ratio(fine, lev)
            per = [(-m, 0, m) if m else (0,) for m in lev.period]
            for fp in fine.patches:
                cov = fp.box.coarsen(r).faces(d)
                for s in itertools.product(*per):
                    img = cov.shift(s)
                    for k, p in enumerate(lev.patches):
                        fb = data_box(p, d)
                        inter = fb.intersection(img)
                        if not inter.empty:
                            ms[k][inter.slices(fb.lo)] = False
        out.append(ms)
    return out


def face_volumes(hierarchy, masks, d: int) -> np.ndarray:
    """The control volume [m^dim] of every valid face of component ``d`` (in the order of
    :meth:`CompositeFaceHelmholtz.to_vector`; ``masks`` from :func:`valid_face_masks`), such
    that the volumes tile the domain.

    A face's volume is ``h^dim`` of its level, except a fine face on a coarse–fine interface
    normal to ``d`` (its outer cell not on its own level), whose volume reaches half a coarse
    cell outward: ``h^dim (1 + r)/2``, ``r`` the ratio to the next coarser level.  The coarse
    face under it carries the mean of the fine faces and is not valid, and the next coarse
    face's volume ends half a coarse cell from the interface, so nothing is counted twice or
    left out: a uniform flow ``U`` has momentum ``rho U |domain|`` exactly.  Along a
    non-periodic axis ``d`` the boundary faces are not valid faces (prescribed), so the
    volumes leave out the half cells next to those sides (they carry zero normal velocity
    at walls and slip walls).
    """
    levels = hierarchy.levels
    out = []
    for l, lev in enumerate(levels):
        r = refinement_ratio(lev, levels[l - 1]) if l > 0 else 1
        per = [(-m, 0, m) if m else (0,) for m in lev.period]
        for k, p in enumerate(lev.patches):
            w = np.full(data_box(p, d).shape, lev.cell_volume)
            if l > 0:
                for upper in (False, True):
                    lo, hi = list(p.box.lo), list(p.box.hi)
                    lo[d] = hi[d] = p.box.hi[d] + 1 if upper else p.box.lo[d] - 1
                    plane = Box(tuple(lo), tuple(hi))
                    own = np.zeros(plane.shape, dtype=bool)
                    for q in lev.patches:
                        for s in itertools.product(*per):
                            inter = q.box.shift(s).intersection(plane)
                            if not inter.empty:
                                own[inter.slices(plane.lo)] = True
                    sl = [slice(None)] * lev.dim
                    sl[d] = slice(-1, None) if upper else slice(0, 1)
                    w[tuple(sl)][~own] *= 0.5 * (1 + r)
            out.append(w[masks[l][k]])
    return np.concatenate(out)


def fill_composite_face(fields, cf, point_values: bool = False) -> None:
    """Fill one face component on every level of a hierarchy (per-level PatchArrays,
    coarsest first; ``cf[l]`` the :class:`FaceCoarseFine` of level ``l``, ``cf[0]`` unused):
    synchronise (finest level down), then per level, coarsest first, the same-level copies
    (and physical rules), the coarse–fine interpolation (it reads the fine faces next to each
    side) and the copies again (fine ghosts another patch owns).  With ``point_values`` the
    covered faces of each level are then turned from the means of the fine faces into point
    values (:func:`~ib_solver.fields.face_restriction.covered_point_values`) and the ghosts
    refilled, before the next level reads them."""
    for l in range(len(fields) - 1, 0, -1):
        synchronise_component(fields[l], fields[l - 1])
    for l, f in enumerate(fields):
        if l > 0:
            f.fill_ghosts()
            cf[l].interpolate(f, fields[l - 1])
        f.fill_ghosts()
        if point_values and l + 1 < len(fields):
            covered_point_values(f, fields[l + 1].level)
            f.fill_ghosts()


class CompositeFaceHelmholtz:
    """``(alpha - beta L^c) u_d = f`` on the valid faces of component ``d`` (module doc).

    Parameters
    ----------
    hierarchy : Hierarchy
        Level 0 covers the domain; finer levels properly nested and aligned.
    alpha, beta : float
        ``alpha > 0``, ``beta >= 0``.
    tol : float
        Relative residual (2-norm over the valid faces) at which :meth:`solve` stops.
    assemble : bool
        Assemble the operator as sparse matrices (:meth:`assemble`) for fast products.
    point_values : bool
        Let the coarse stencils read point values of the covered faces instead of the means
        of the fine faces (:func:`fill_composite_face`; the module doc).  Default True; False is
        the scheme as it was before 2026-12-21, first order in the maximum norm on the coarse
        faces next to the fine level once the grid is fine enough.
    """

    def __init__(self, hierarchy, alpha: float, beta: float, tol: float = 1e-12,
                 assemble: bool = True, point_values: bool = True):
        dom = hierarchy.domain
        self.hierarchy = hierarchy
        self.levels = hierarchy.levels
        self.dim = dom.dim
        self.tol = tol
        self.point_values = bool(point_values)
        self.cf = [None] + [FaceCoarseFine(self.levels[l], self.levels[l - 1])
                            for l in range(1, len(self.levels))]
        self.masks = [valid_face_masks(hierarchy, d) for d in range(self.dim)]
        self.sizes = [sum(int(m.sum()) for ms in self.masks[d] for m in ms)
                      for d in range(self.dim)]
        #: per component, the control volume of every valid face (:func:`face_volumes`)
        self.volumes = [face_volumes(hierarchy, self.masks[d], d) for d in range(self.dim)]
        # the operator's buffers: homogeneous physical rules (none on a periodic domain)
        bc = None if dom.all_periodic else HomogeneousVelocityBC(dom)
        self._q = [[PatchArrays(lev, d, 1, bc) for lev in self.levels]
                   for d in range(self.dim)]
        self._out = [[[np.empty(data_box(p, d).shape) for p in lev.patches]
                      for lev in self.levels] for d in range(self.dim)]
        self.set_coefficients(alpha, beta)
        self._matrices = [None] * self.dim
        if assemble:
            self.assemble()
        self.last_info = {}

    def set_coefficients(self, alpha: float, beta: float) -> None:
        """Change ``alpha`` (> 0) and ``beta`` (>= 0), e.g. for a new time step."""
        self.alpha = require_positive("alpha", alpha)
        self.beta = require_nonnegative("beta", beta)
        self._diag = []
        for d in range(self.dim):
            parts = [np.full(int(m.sum()), self.alpha + 2 * self.dim * self.beta / lev.dx**2)
                     for lev, ms in zip(self.levels, self.masks[d], strict=True) for m in ms]
            self._diag.append(np.concatenate(parts))

    # ------------------------------------------------------------------ vectors
    def to_vector(self, d: int, values) -> np.ndarray:
        """The valid-face entries of ``values`` (per level and patch, arrays over the data
        boxes of component ``d``), concatenated."""
        return np.concatenate([values[l][k][self.masks[d][l][k]]
                               for l in range(len(self.levels))
                               for k in range(len(self.levels[l].patches))])

    def from_vector(self, d: int, x, values) -> None:
        """Set the valid-face entries of ``values`` (as :meth:`to_vector`) from ``x``."""
        i = 0
        for l in range(len(self.levels)):
            for k in range(len(self.levels[l].patches)):
                m = self.masks[d][l][k]
                n = int(m.sum())
                values[l][k][m] = x[i:i + n]
                i += n

    @staticmethod
    def interiors(fields) -> list[list[np.ndarray]]:
        """Views of the data boxes of per-level PatchArrays of one component."""
        return [[f.interior(k) for k in range(len(f.arrays))] for f in fields]

    # ------------------------------------------------------------------ operator
    def fill(self, fields) -> None:
        """:func:`fill_composite_face` with this solver's coarse–fine interpolators."""
        fill_composite_face(fields, self.cf, self.point_values)

    def apply(self, d: int, fields, out) -> None:
        """``(alpha - beta L) u`` on every face of every patch (ghosts filled)."""
        for l, (lev, f) in enumerate(zip(self.levels, fields, strict=True)):
            g0, g = ghost_offsets(self.dim, f.ghosts)
            for k in range(len(lev.patches)):
                flux_divergence_kernel(as3d(f.arrays[k]), as3d(out[l][k]), self.alpha,
                                       self.beta, lev.dx, g0, g)

    def matvec(self, d: int, x) -> np.ndarray:
        """The operator on a valid-face vector: the assembled matrix when there is one."""
        K = self._matrices[d]
        if K is not None:
            return self.alpha * x + self.beta * (K @ x)
        return self.matvec_free(d, x)

    def assemble(self) -> None:
        """Assemble ``-L^c`` of every component as a sparse matrix
        (:func:`~ib_solver.fluid.composite_matrix.face_operator`), used by :meth:`matvec`."""
        from ib_solver.fluid.composite_matrix import face_operator

        self._matrices = [face_operator(self, d) for d in range(self.dim)]

    def matvec_free(self, d: int, x) -> np.ndarray:
        """The operator by a ghost fill and the level stencils (no assembled matrix)."""
        q = self._q[d]
        self.from_vector(d, x, self.interiors(q))
        self.fill(q)
        self.apply(d, q, self._out[d])
        return self.to_vector(d, self._out[d])

    # ------------------------------------------------------------------ solve
    def solve(self, d: int, rhs, x0=None, tol=None, maxiter: int = 200) -> np.ndarray:
        """Solve for component ``d``; ``rhs`` (and ``x0``, the initial guess) per level and
        patch over the data boxes (valid faces read).  Returns the valid-face vector of the
        solution (write it back with :meth:`from_vector`).  Raises ``RuntimeError`` if the
        relative residual does not reach ``tol``."""
        tol = self.tol if tol is None else tol
        b = self.to_vector(d, rhs)
        bn = float(np.linalg.norm(b))
        if bn == 0.0:
            self.last_info = {"iterations": 0, "rel_residual": 0.0}
            return np.zeros_like(b)
        diag = self._diag[d]
        x, self.last_info = gmres_solve(lambda v: self.matvec(d, v), b, lambda v: v / diag,
                                        None if x0 is None else self.to_vector(d, x0), tol,
                                        40, maxiter, what=f"composite viscous solve (u[{d}])")
        return x

    def correct(self, d: int, fields, rhs, tol=None, maxiter: int = 200) -> None:
        """Solve for component ``d`` by defect correction, in place (module doc).

        ``fields``: per-level PatchArrays of the component holding the guess, its boundary
        values included, ghost-filled with their full physical rules
        (:func:`fill_composite_face`); ``rhs`` per level and patch over the data boxes.  The
        residual ``rhs - (alpha - beta L^c) guess`` of the valid faces is computed with those
        ghosts, the correction solved with the homogeneous rules of the operator, to ``tol``
        relative to ``rhs`` (relative to the residual when ``rhs`` is zero), and added to the
        valid faces of ``fields`` (ghosts not refilled).  Raises ``RuntimeError`` if GMRES
        does not reach the tolerance."""
        tol = self.tol if tol is None else tol
        self.apply(d, fields, self._out[d])
        views = self.interiors(fields)
        b = self.to_vector(d, rhs)
        res = b - self.to_vector(d, self._out[d])
        bn, rn = float(np.linalg.norm(b)), float(np.linalg.norm(res))
        if rn == 0.0:
            self.last_info = {"iterations": 0, "rel_residual": 0.0}
            return
        rel_tol = min(1.0, tol * bn / rn) if bn > 0.0 else tol
        diag = self._diag[d]
        e, info = gmres_solve(lambda v: self.matvec(d, v), res, lambda v: v / diag, None,
                              rel_tol, 40, maxiter, what=f"composite viscous solve (u[{d}])")
        info["rel_residual"] *= rn / bn if bn > 0.0 else 1.0
        self.last_info = info
        self.from_vector(d, self.to_vector(d, views) + e, views)
