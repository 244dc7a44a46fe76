"""Interpolation ``J`` and spreading ``S`` between the staggered grid and Lagrangian points.

Discretisation (Peskin 2002, eqs. 6.1-6.2; Bhalla et al. 2013 JCP 250:446,
eqs. 14-15).  Each velocity component ``u[d]`` lives on its own face grid, face index
``[i, j(, k)]`` at ``level.face_origin(d) + h * (i, j(, k))``.  For a Lagrangian point
``X_l`` with volume ``dV_l``::

    (J u)_l   = sum_i u_i  phi_h(x_i - X_l)                     (interpolation)
    (S U)_i   = sum_l U_l  phi_h(x_i - X_l) dV_l / h^dim         (spreading)

with ``phi_h(x) = prod_a phi(x_a / h)`` the tensor-product kernel of
:mod:`ib_solver.ib.kernels` (dimensionless, partition of unity).  ``S`` is then exactly
the adjoint of ``J`` under the inner products ``<u, v>_E = h^dim sum_i u_i v_i`` (the owned
faces) and ``<U, V>_L = sum_l U_l V_l dV_l``: ``<J u, U>_L = <u, S U>_E``.

On patches: each point belongs to the patch that owns its cell (its periodic image inside
the domain along periodic axes: points may carry unwrapped coordinates; the image is an
integer shift of the stencil, so the kernel weights are those of the unwrapped point).  Its
whole stencil lies in that patch's padded arrays (``G = 2`` ghost layers suffice for
``IB_4`` and ``IB_3``; the kernels check it).  Interpolation reads ghost-filled arrays.
Spreading adds into the padded arrays, ghosts and shared faces included, and the reverse of
the ghost copies (:meth:`ib_solver.fields.ghosts.CopySchedule.accumulate`) adds what landed
on a copy into its owner; the ghosts are then filled again.  Along a bounded axis stencil
entries outside the domain's faces are dropped in both ``J`` and ``S`` (so adjointness still
holds; configurations keep bodies a kernel width away from walls, see
:func:`ib_solver.ib.bodies.check_inside`).  Spreading *adds* into the field.
"""

from __future__ import annotations

import numba
import numpy as np

from ib_solver.fields import FaceField, G
from ib_solver.ib.kernels import KERNEL_WIDTH, kernel_id, weights_1d
from ib_solver.mesh import Box
from undulate_shared.validation import ParameterError

_BIG = 1 << 60  # "no bound": the valid index range of a periodic axis


class RegridNeeded(RuntimeError):
    """A Lagrangian point's stencil left the finest level of an adaptive grid."""


@numba.njit(cache=True)
def locate_points(X, lower, h, n, periodic, boxes, patch, shift):
    """For each point: the patch that owns its cell and the integer shift (a multiple of
    the period per periodic axis) from its unwrapped cell to that cell.

    ``boxes`` (P, dim, 2): the patches' cell boxes (lo, hi).  ``patch`` (n_pts,) and
    ``shift`` (n_pts, dim) are outputs.  Returns the index of the first point outside the
    domain along a bounded axis, or -1.
    """
    npts, dim = X.shape
    cell = np.empty(dim, np.int64)
    for p in range(npts):
        for a in range(dim):
            c = int(np.floor((X[p, a] - lower[a]) / h))
            k = 0
            if periodic[a]:
                k = -(c // n[a]) * n[a]
            elif c < 0 or c >= n[a]:
                return p
            cell[a] = c + k
            shift[p, a] = k
        found = -1
        for q in range(boxes.shape[0]):
            inside = True
            for a in range(dim):
                if cell[a] < boxes[q, a, 0] or cell[a] > boxes[q, a, 1]:
                    inside = False
                    break
            if inside:
                found = q
                break
        if found < 0:
            return p
        patch[p] = found
    return -1


@numba.njit(cache=True)
def first_uncovered_stencil(X, lower, h, reach, shift, patch, boxes, period):
    """The first point whose stencil (its cell grown by ``reach`` cells per axis) is not
    covered by the level's boxes and their periodic images, or -1.

    ``shift`` (n_pts, dim) and ``patch`` (n_pts,): as from :func:`locate_points`; ``boxes``
    (P, dim, 2) cell boxes (disjoint); ``period`` (dim,) cells per periodic axis (0 on a
    bounded axis).  A stencil inside its own patch is covered at once; otherwise the overlap
    volumes with every box image are summed (the images are disjoint)."""
    npts, dim = X.shape
    lo = np.empty(dim, np.int64)
    hi = np.empty(dim, np.int64)
    nimg = 1
    for a in range(dim):
        if period[a] > 0:
            nimg *= 3
    for p in range(npts):
        need = 1
        own = True
        q = patch[p]
        for a in range(dim):
            c = int(np.floor((X[p, a] - lower[a]) / h)) + shift[p, a]
            lo[a] = c - reach
            hi[a] = c + reach
            need *= 2 * reach + 1
            if lo[a] < boxes[q, a, 0] or hi[a] > boxes[q, a, 1]:
                own = False
        if own:
            continue
        got = 0
        for b in range(boxes.shape[0]):
            for m in range(nimg):
                code = m
                vol = 1
                for a in range(dim):
                    off = 0
                    if period[a] > 0:
                        off = (code % 3 - 1) * period[a]
                        code //= 3
                    e = min(hi[a], boxes[b, a, 1] + off) - max(lo[a], boxes[b, a, 0] + off) + 1
                    if e <= 0:
                        vol = 0
                        break
                    vol *= e
                got += vol
        if got < need:
            return p
    return -1


@numba.njit(cache=True)
def interpolate_2d(f, orig, ox, oy, h, valid, kind, width, X, pts, shift, out):
    """Interpolate the padded 2D face array ``f`` (entry 0 at global index ``orig``) to the
    points ``pts`` of ``X`` (n, 2) into ``out`` (n,); ``valid`` (2, 2): the global index
    range per axis outside which entries count as zero.  Returns -1, or the first point
    whose stencil leaves ``f``."""
    mx, my = f.shape
    wx = np.empty(width)
    wy = np.empty(width)
    for p in pts:
        ix0 = weights_1d(kind, width, (X[p, 0] - ox) / h, wx) + shift[p, 0]
        iy0 = weights_1d(kind, width, (X[p, 1] - oy) / h, wy) + shift[p, 1]
        if (ix0 - orig[0] < 0 or ix0 + width - orig[0] > mx or iy0 - orig[1] < 0
                or iy0 + width - orig[1] > my):
            return p
        acc = 0.0
        for a in range(width):
            i = ix0 + a
            if i < valid[0, 0] or i > valid[0, 1]:
                continue
            for b in range(width):
                j = iy0 + b
                if j < valid[1, 0] or j > valid[1, 1]:
                    continue
                acc += f[i - orig[0], j - orig[1]] * wx[a] * wy[b]
        out[p] = acc
    return -1


@numba.njit(cache=True)
def spread_2d(F, dV, X, pts, shift, ox, oy, h, orig, valid, kind, width, out):
    """Add ``S F`` of the points ``pts`` (values ``F`` (n,) at ``X`` (n, 2), volumes ``dV``)
    into the padded 2D face array ``out`` (entry 0 at global index ``orig``).  Returns -1,
    or the first point whose stencil leaves ``out``."""
    mx, my = out.shape
    wx = np.empty(width)
    wy = np.empty(width)
    inv = 1.0 / (h * h)
    for p in pts:
        ix0 = weights_1d(kind, width, (X[p, 0] - ox) / h, wx) + shift[p, 0]
        iy0 = weights_1d(kind, width, (X[p, 1] - oy) / h, wy) + shift[p, 1]
        if (ix0 - orig[0] < 0 or ix0 + width - orig[0] > mx or iy0 - orig[1] < 0
                or iy0 + width - orig[1] > my):
            return p
        c = F[p] * dV[p] * inv
        for a in range(width):
            i = ix0 + a
            if i < valid[0, 0] or i > valid[0, 1]:
                continue
            for b in range(width):
                j = iy0 + b
                if j < valid[1, 0] or j > valid[1, 1]:
                    continue
                out[i - orig[0], j - orig[1]] += c * wx[a] * wy[b]
    return -1


@numba.njit(cache=True)
def interpolate_3d(f, orig, ox, oy, oz, h, valid, kind, width, X, pts, shift, out):
    """3D :func:`interpolate_2d`."""
    mx, my, mz = f.shape
    wx = np.empty(width)
    wy = np.empty(width)
    wz = np.empty(width)
    for p in pts:
        ix0 = weights_1d(kind, width, (X[p, 0] - ox) / h, wx) + shift[p, 0]
        iy0 = weights_1d(kind, width, (X[p, 1] - oy) / h, wy) + shift[p, 1]
        iz0 = weights_1d(kind, width, (X[p, 2] - oz) / h, wz) + shift[p, 2]
        if (ix0 - orig[0] < 0 or ix0 + width - orig[0] > mx or iy0 - orig[1] < 0
                or iy0 + width - orig[1] > my or iz0 - orig[2] < 0
                or iz0 + width - orig[2] > mz):
            return p
        acc = 0.0
        for a in range(width):
            i = ix0 + a
            if i < valid[0, 0] or i > valid[0, 1]:
                continue
            for b in range(width):
                j = iy0 + b
                if j < valid[1, 0] or j > valid[1, 1]:
                    continue
                wab = wx[a] * wy[b]
                for c in range(width):
                    k = iz0 + c
                    if k < valid[2, 0] or k > valid[2, 1]:
                        continue
                    acc += f[i - orig[0], j - orig[1], k - orig[2]] * wab * wz[c]
        out[p] = acc
    return -1


@numba.njit(cache=True)
def spread_3d(F, dV, X, pts, shift, ox, oy, oz, h, orig, valid, kind, width, out):
    """3D :func:`spread_2d`."""
    mx, my, mz = out.shape
    wx = np.empty(width)
    wy = np.empty(width)
    wz = np.empty(width)
    inv = 1.0 / (h * h * h)
    for p in pts:
        ix0 = weights_1d(kind, width, (X[p, 0] - ox) / h, wx) + shift[p, 0]
        iy0 = weights_1d(kind, width, (X[p, 1] - oy) / h, wy) + shift[p, 1]
        iz0 = weights_1d(kind, width, (X[p, 2] - oz) / h, wz) + shift[p, 2]
        if (ix0 - orig[0] < 0 or ix0 + width - orig[0] > mx or iy0 - orig[1] < 0
                or iy0 + width - orig[1] > my or iz0 - orig[2] < 0
                or iz0 + width - orig[2] > mz):
            return p
        cp = F[p] * dV[p] * inv
        for a in range(width):
            i = ix0 + a
            if i < valid[0, 0] or i > valid[0, 1]:
                continue
            for b in range(width):
                j = iy0 + b
                if j < valid[1, 0] or j > valid[1, 1]:
                    continue
                wab = cp * wx[a] * wy[b]
                for c in range(width):
                    k = iz0 + c
                    if k < valid[2, 0] or k > valid[2, 1]:
                        continue
                    out[i - orig[0], j - orig[1], k - orig[2]] += wab * wz[c]
    return -1


class Transfer:
    """Interpolation and spreading for every velocity component of a level's FaceField.

    Parameters
    ----------
    level : Level
        The level the bodies live on (the finest).
    kernel : ``"IB_4"`` (default) or ``"IB_3"``.
    """

    def __init__(self, level, kernel: str = "IB_4"):
        self.level = level
        self.kernel = kernel
        self.kind = kernel_id(kernel)
        self.width = KERNEL_WIDTH[kernel]
        dim = level.dim
        self.origins = [tuple(float(c) for c in level.face_origin(d)) for d in range(dim)]
        self._valid = []
        for d in range(dim):
            v = np.empty((dim, 2), np.int64)
            for a in range(dim):
                if level.periodic[a]:
                    v[a] = (-_BIG, _BIG)
                else:
                    v[a] = (0, level.face_shape(d)[a] - 1)
            self._valid.append(v)
        self._boxes = np.array([[[b.lo[a], b.hi[a]] for a in range(dim)] for b in level.boxes],
                               dtype=np.int64)
        self._lower = np.array(level.lower, dtype=float)
        self._n = np.array(level.n, dtype=np.int64)
        self._periodic = np.array(level.periodic, dtype=np.bool_)
        self._period = np.array(level.period, dtype=np.int64)

    def locate(self, X: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
        """Per patch, the indices of the points it owns and every point's periodic shift."""
        npts = X.shape[0]
        patch = np.empty(npts, np.int64)
        shift = np.empty((npts, X.shape[1]), np.int64)
        bad = locate_points(X, self._lower, self.level.dx, self._n, self._periodic,
                            self._boxes, patch, shift)
        if bad >= 0:
            x = X[bad]
            inside = all(self.level.periodic[a] or self.level.lower[a] <= x[a] < self.level.upper[a]
                         for a in range(X.shape[1]))
            if inside:
                raise RegridNeeded(f"Lagrangian point {bad} at x = {x.tolist()} m is outside "
                                   f"the patches of the finest level (level "
                                   f"{self.level.number}): the adaptive grid did not follow the "
                                   "body (regrid more often or widen amr.tag_buffer)")
            raise ParameterError(f"Lagrangian point {bad} at x = {x.tolist()} m is outside "
                                 f"the domain [{list(self.level.lower)}, "
                                 f"{list(self.level.upper)}] along a bounded axis")
        if not self.level.covers_domain:
            self._check_nested(X, patch, shift)
        if len(self.level.patches) == 1:
            return [(np.arange(npts, dtype=np.int64), shift)]
        return [(np.nonzero(patch == k)[0].astype(np.int64), shift)
                for k in range(len(self.level.patches))]

    def stencils_inside(self, X: np.ndarray, extra: int = 0) -> bool:
        """Whether every point's stencil grown by ``extra`` cells lies in the level's patches
        (and, along bounded axes, the point in the domain)."""
        X = np.ascontiguousarray(X, dtype=np.float64)
        npts = X.shape[0]
        if npts == 0 or self.level.covers_domain:
            return True
        patch = np.empty(npts, np.int64)
        shift = np.empty((npts, X.shape[1]), np.int64)
        if locate_points(X, self._lower, self.level.dx, self._n, self._periodic, self._boxes,
                         patch, shift) >= 0:
            return False
        return first_uncovered_stencil(X, self._lower, self.level.dx,
                                       self.width // 2 + 1 + int(extra), shift, patch,
                                       self._boxes, self._period) < 0

    def _check_nested(self, X, patch, shift) -> None:
        """On a level that does not cover the domain: every point's stencil (its cell grown
        by half the kernel width plus one) must lie in the level's patches, so that neither
        interpolation nor spreading touches coarse–fine ghosts; else :class:`RegridNeeded`."""
        reach = self.width // 2 + 1
        p = first_uncovered_stencil(X, self._lower, self.level.dx, reach, shift, patch,
                                    self._boxes, self._period)
        if p >= 0:
            raise RegridNeeded(f"the IB stencil of Lagrangian point {p} at x = {X[p].tolist()} m "
                               f"leaves the finest level (level {self.level.number}): the "
                               "adaptive grid did not follow the body "
                               "(regrid more often or widen amr.tag_buffer)")

    def _fail(self, p, X):
        raise RuntimeError(f"transfer: the stencil of point {p} at x = {X[p].tolist()} m leaves "
                           f"its patch's padded arrays (kernel {self.kernel}, {G} ghost layers)")

    def interpolate(self, u, X: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """``J u``: the ghost-filled velocity FaceField at points ``X`` (n, dim) -> (n, dim)."""
        X = np.ascontiguousarray(X, dtype=np.float64)
        n, dim = X.shape
        if out is None:
            out = np.empty((n, dim))
        col = np.empty(n)
        h = self.level.dx
        where = self.locate(X)
        for d in range(dim):
            o = self.origins[d]
            comp = u[d]
            for k, (pts, shift) in enumerate(where):
                if pts.size == 0:
                    continue
                orig = np.array(comp.origins[k], dtype=np.int64)
                if dim == 2:
                    bad = interpolate_2d(comp.arrays[k], orig, o[0], o[1], h, self._valid[d],
                                         self.kind, self.width, X, pts, shift, col)
                else:
                    bad = interpolate_3d(comp.arrays[k], orig, o[0], o[1], o[2], h,
                                         self._valid[d], self.kind, self.width, X, pts, shift,
                                         col)
                if bad >= 0:
                    self._fail(bad, X)
            out[:, d] = col
        return out

    def spread(self, F: np.ndarray, X: np.ndarray, dV: np.ndarray, out=None) -> FaceField:
        """``S F``: add the spread of point values ``F`` (n, dim) into the FaceField ``out``
        (its owned entries; ghosts filled again afterwards); returns ``out`` (default a new
        zero field without boundary rules)."""
        if out is None:
            out = FaceField(self.level, G)
        X = np.ascontiguousarray(X, dtype=np.float64)
        dV = np.ascontiguousarray(dV, dtype=np.float64)
        dim = X.shape[1]
        h = self.level.dx
        where = self.locate(X)
        for d in range(dim):
            o = self.origins[d]
            comp = out[d]
            touched = [self._stencil_box(X, pts, shift, d) for pts, shift in where]
            saved = comp.schedule.save(comp.arrays, touched)
            Fd = np.ascontiguousarray(F[:, d])
            for k, (pts, shift) in enumerate(where):
                if pts.size == 0:
                    continue
                orig = np.array(comp.origins[k], dtype=np.int64)
                if dim == 2:
                    bad = spread_2d(Fd, dV, X, pts, shift, o[0], o[1], h, orig,
                                    self._valid[d], self.kind, self.width, comp.arrays[k])
                else:
                    bad = spread_3d(Fd, dV, X, pts, shift, o[0], o[1], o[2], h, orig,
                                    self._valid[d], self.kind, self.width, comp.arrays[k])
                if bad >= 0:
                    self._fail(bad, X)
            got = comp.schedule.accumulate(comp.arrays, saved)
            comp.fill_ghosts([([] if t is None else [t]) + g for t, g in zip(touched, got,
                                                                          strict=True)])
        return out

    def _stencil_box(self, X, pts, shift, d):
        """The global face indices of component ``d`` that the stencils of the points
        ``pts`` cover (a Box), or None when there are none."""
        if pts.size == 0:
            return None
        h = self.level.dx
        o = self.origins[d]
        lo, hi = [], []
        for a in range(X.shape[1]):
            start = np.ceil((X[pts, a] - o[a]) / h - 0.5 * self.width).astype(np.int64)
            start += shift[pts, a]
            lo.append(int(start.min()))
            hi.append(int(start.max()) + self.width - 1)
        return Box(tuple(lo), tuple(hi))
