"""Interpolation ``J`` and spreading ``S`` between the staggered grid and Lagrangian points.

Discretisation (Peskin 2002, eqs. 6.1-6.2; Bhalla et al. 2013 JCP 250:446,
eqs. 14-15).  Each velocity component ``u[d]`` lives on its own face grid, the
array entry ``[i, j(, k)]`` at ``face_origin(d) + h * (i, j(, k))``.  For a
Lagrangian point ``X_l`` with volume ``dV_l``::

    (J u)_l   = sum_i u_i  phi_h(x_i - X_l)                     (interpolation)
    (S U)_i   = sum_l U_l  phi_h(x_i - X_l) dV_l / h^dim         (spreading)

with ``phi_h(x) = prod_a phi(x_a / h)`` the tensor-product kernel of
:mod:`ib_solver.kernels` (dimensionless, partition of unity).  ``S`` is then
exactly the adjoint of ``J`` under the inner products
``<u, v>_E = h^dim sum_i u_i v_i`` (all entries of a face array) and
``<U, V>_L = sum_l U_l V_l dV_l``: ``<J u, U>_L = <u, S U>_E``.

Axes: a periodic axis wraps stencil indices modulo the array length (points
may carry unwrapped coordinates); on a bounded axis stencil indices outside
the array are dropped in both ``J`` and ``S`` (so adjointness still holds;
configurations keep bodies a kernel width away from walls, see
:mod:`ib_solver.config`).  Spreading *adds* into ``out``.
"""

from __future__ import annotations

import numba
import numpy as np

from ib_solver.kernels import KERNEL_WIDTH, kernel_id, weights_1d


@numba.njit(cache=True)
def interpolate_2d(f, ox, oy, h, per_x, per_y, kind, width, X, out):
    """Interpolate the 2D face array ``f`` (shape (mx, my)) to points ``X`` (n, 2) into ``out`` (n,)."""
    mx, my = f.shape
    wx = np.empty(width)
    wy = np.empty(width)
    for p in range(X.shape[0]):
        ix0 = weights_1d(kind, width, (X[p, 0] - ox) / h, wx)
        iy0 = weights_1d(kind, width, (X[p, 1] - oy) / h, wy)
        acc = 0.0
        for a in range(width):
            i = ix0 + a
            if per_x:
                i = i % mx
            elif i < 0 or i >= mx:
                continue
            for b in range(width):
                j = iy0 + b
                if per_y:
                    j = j % my
                elif j < 0 or j >= my:
                    continue
                acc += f[i, j] * wx[a] * wy[b]
        out[p] = acc
    return out


@numba.njit(cache=True)
def spread_2d(F, dV, X, ox, oy, h, per_x, per_y, kind, width, out):
    """Add ``S F`` (values ``F`` (n,) at points ``X`` (n, 2), volumes ``dV`` (n,)) into ``out`` (mx, my)."""
    mx, my = out.shape
    wx = np.empty(width)
    wy = np.empty(width)
    inv = 1.0 / (h * h)
    for p in range(X.shape[0]):
        ix0 = weights_1d(kind, width, (X[p, 0] - ox) / h, wx)
        iy0 = weights_1d(kind, width, (X[p, 1] - oy) / h, wy)
        c = F[p] * dV[p] * inv
        for a in range(width):
            i = ix0 + a
            if per_x:
                i = i % mx
            elif i < 0 or i >= mx:
                continue
            for b in range(width):
                j = iy0 + b
                if per_y:
                    j = j % my
                elif j < 0 or j >= my:
                    continue
                out[i, j] += c * wx[a] * wy[b]
    return out


@numba.njit(cache=True)
def interpolate_3d(f, ox, oy, oz, h, per_x, per_y, per_z, kind, width, X, out):
    """Interpolate the 3D face array ``f`` (mx, my, mz) to points ``X`` (n, 3) into ``out`` (n,)."""
    mx, my, mz = f.shape
    wx = np.empty(width)
    wy = np.empty(width)
    wz = np.empty(width)
    for p in range(X.shape[0]):
        ix0 = weights_1d(kind, width, (X[p, 0] - ox) / h, wx)
        iy0 = weights_1d(kind, width, (X[p, 1] - oy) / h, wy)
        iz0 = weights_1d(kind, width, (X[p, 2] - oz) / h, wz)
        acc = 0.0
        for a in range(width):
            i = ix0 + a
            if per_x:
                i = i % mx
            elif i < 0 or i >= mx:
                continue
            for b in range(width):
                j = iy0 + b
                if per_y:
                    j = j % my
                elif j < 0 or j >= my:
                    continue
                wab = wx[a] * wy[b]
                for c in range(width):
                    k = iz0 + c
                    if per_z:
                        k = k % mz
                    elif k < 0 or k >= mz:
                        continue
                    acc += f[i, j, k] * wab * wz[c]
        out[p] = acc
    return out


@numba.njit(cache=True)
def spread_3d(F, dV, X, ox, oy, oz, h, per_x, per_y, per_z, kind, width, out):
    """Add ``S F`` (values ``F`` (n,) at ``X`` (n, 3), volumes ``dV``) into ``out`` (mx, my, mz)."""
    mx, my, mz = out.shape
    wx = np.empty(width)
    wy = np.empty(width)
    wz = np.empty(width)
    inv = 1.0 / (h * h * h)
    for p in range(X.shape[0]):
        ix0 = weights_1d(kind, width, (X[p, 0] - ox) / h, wx)
        iy0 = weights_1d(kind, width, (X[p, 1] - oy) / h, wy)
        iz0 = weights_1d(kind, width, (X[p, 2] - oz) / h, wz)
        cp = F[p] * dV[p] * inv
        for a in range(width):
            i = ix0 + a
            if per_x:
                i = i % mx
            elif i < 0 or i >= mx:
                continue
            for b in range(width):
                j = iy0 + b
                if per_y:
                    j = j % my
                elif j < 0 or j >= my:
                    continue
                wab = cp * wx[a] * wy[b]
                for c in range(width):
                    k = iz0 + c
                    if per_z:
                        k = k % mz
                    elif k < 0 or k >= mz:
                        continue
                    out[i, j, k] += wab * wz[c]
    return out


class Transfer:
    """Interpolation and spreading for every velocity component of a :class:`~ib_solver.grid.Grid`.

    Parameters
    ----------
    grid : the staggered grid (``dim``, ``dx``, ``bc``, ``face_shape``, ``face_origin``).
    kernel : ``"IB_4"`` (default) or ``"IB_3"``.
    """

    def __init__(self, grid, kernel: str = "IB_4"):
        self.grid = grid
        self.kernel = kernel
        self.kind = kernel_id(kernel)
        self.width = KERNEL_WIDTH[kernel]
        self.periodic = tuple(b == "periodic" for b in grid.bc)
        self.origins = [tuple(float(c) for c in grid.face_origin(d)) for d in range(grid.dim)]

    def interpolate(self, u, X: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """``J u``: velocity (list of dim face arrays) at points ``X`` (n, dim) -> (n, dim)."""
        X = np.ascontiguousarray(X, dtype=np.float64)
        n, dim = X.shape
        if out is None:
            out = np.empty((n, dim))
        col = np.empty(n)
        h = self.grid.dx
        for d in range(dim):
            o = self.origins[d]
            if dim == 2:
                interpolate_2d(u[d], o[0], o[1], h, self.periodic[0], self.periodic[1],
                               self.kind, self.width, X, col)
            else:
                interpolate_3d(u[d], o[0], o[1], o[2], h, *self.periodic,
                               self.kind, self.width, X, col)
            out[:, d] = col
        return out

    def spread(self, F: np.ndarray, X: np.ndarray, dV: np.ndarray, out=None):
        """``S F``: add the spread of point values ``F`` (n, dim) into ``out`` (list of face arrays).

        ``out`` defaults to zero arrays of the grid's face shapes; it is returned.
        """
        X = np.ascontiguousarray(X, dtype=np.float64)
        dV = np.ascontiguousarray(dV, dtype=np.float64)
        dim = X.shape[1]
        if out is None:
            out = [np.zeros(self.grid.face_shape(d)) for d in range(dim)]
        h = self.grid.dx
        for d in range(dim):
            o = self.origins[d]
            Fd = np.ascontiguousarray(F[:, d])
            if dim == 2:
                spread_2d(Fd, dV, X, o[0], o[1], h, self.periodic[0], self.periodic[1],
                          self.kind, self.width, out[d])
            else:
                spread_3d(Fd, dV, X, o[0], o[1], o[2], h, *self.periodic,
                          self.kind, self.width, out[d])
        return out
