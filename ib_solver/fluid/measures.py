"""Measures of a MAC velocity on a level: divergence, vorticity, energy, enstrophy.

Each function runs the kernels of :mod:`ib_solver.fluid.operators` patch by patch on the
padded, ghost-filled :class:`~ib_solver.fields.data.FaceField` and writes or sums over the
patches' owned entries, so the result does not depend on how the level is cut into
patches (sums differ by round-off only).  Arrays returned are in the level's owned layout.

* divergence at cell centres, ``(D u)_c`` [1/s];
* vorticity at cell centres: the MAC curl on cell corners (2-D) or edges (3-D), averaged
  over the four around each cell, with the ghost values of the physical boundary rules;
* kinetic energy ``(rho/2) sum_d sum u_d^2 dV`` [J], boundary faces of a bounded axis
  weighted 1/2;
* enstrophy ``(1/2) sum |omega|^2 dV`` [m^dim / s^2] of that vorticity;
* the velocity averaged to cell centres (the output files' ``velocity``).
"""

from __future__ import annotations

import numpy as np

from ib_solver.fluid.operators import (
    as3d,
    axis3,
    cell_average_kernel,
    divergence_kernel,
    edge_curl_kernel,
    ghost_offsets,
)


def patch_divergence(u, k: int, out: np.ndarray) -> None:
    """MAC divergence [1/s] of patch ``k`` of the face field ``u`` into ``out`` (the patch's
    cells; a view is fine).  Reads the faces of the patch's data box only."""
    lev = u.level
    g0, g = ghost_offsets(lev.dim, u.ghosts)
    v = [as3d(a) for a in u.patch(k)]
    if lev.dim == 2:
        v.insert(0, v[0])
    divergence_kernel(v[0], v[1], v[2], as3d(out), lev.dx, g0, g, lev.dim == 3)


def divergence(u, out=None) -> np.ndarray:
    """MAC divergence [1/s] of the ghost-filled face field ``u``, owned cell layout."""
    lev = u.level
    if out is None:
        out = np.empty(lev.cell_shape())
    for k, p in enumerate(lev.patches):
        patch_divergence(u, k, out[p.box.slices((0,) * lev.dim)])
    return out


class Curl:
    """Cell-centred vorticity of a face field, with its edge scratch kept between calls."""

    def __init__(self):
        self._work = None

    def component(self, u, a: int, b: int) -> np.ndarray:
        """``d u_b/d x_a - d u_a/d x_b`` at the cell centres [1/s], owned cell layout."""
        lev = u.level
        out = np.empty(lev.cell_shape())
        for k, p in enumerate(lev.patches):
            self.patch_component(u, k, a, b, out[p.box.slices((0,) * lev.dim)])
        return out

    def patch_component(self, u, k: int, a: int, b: int, out=None) -> np.ndarray:
        """:meth:`component` on the cells of patch ``k`` only (its side ghosts filled)."""
        lev = u.level
        dim = lev.dim
        g0, g = ghost_offsets(dim, u.ghosts)
        A, B = axis3(a, dim), axis3(b, dim)
        p = lev.patches[k]
        if out is None:
            out = np.empty(p.box.shape)
        n3 = (1,) * (3 - dim) + p.box.shape
        shape = list(n3)
        shape[A] += 1
        shape[B] += 1
        size = int(np.prod(shape))
        if self._work is None or self._work.size < size:
            self._work = np.empty(int(np.prod([m + 1 for m in n3])))
        E = self._work[:size].reshape(shape)
        up = u.patch(k)
        edge_curl_kernel(as3d(up[a]), as3d(up[b]), A, B, g0, g, lev.dx, E)
        cell_average_kernel(E, A, B, as3d(out))
        return out

    def patch_magnitude(self, u, k: int) -> np.ndarray:
        """``|omega|`` [1/s] on the cells of patch ``k``."""
        if u.dim == 2:
            return np.abs(self.patch_component(u, k, 0, 1))
        return np.sqrt(sum(self.patch_component(u, k, a, b)**2
                           for a, b in ((1, 2), (2, 0), (0, 1))))

    def vorticity(self, u):
        """``omega_z`` (2-D, owned cell layout) or ``(omega_x, omega_y, omega_z)`` (3-D)."""
        if u.dim == 2:
            return self.component(u, 0, 1)
        return (self.component(u, 1, 2), self.component(u, 2, 0), self.component(u, 0, 1))


def kinetic_energy(u, rho: float) -> float:
    """``(rho/2) sum_d sum u_d^2 dV`` [J] over the owned faces (bounded boundary faces 1/2)."""
    lev = u.level
    dim = lev.dim
    e = 0.0
    for d in range(dim):
        comp = u[d]
        for k in range(len(lev.patches)):
            c = comp.owned(k)
            s = float(np.vdot(c, c))  # no grid-sized temporary (a copy if c is a view)
            if not lev.periodic[d]:
                box = lev.owned_box(lev.patches[k], d)
                ends = 0.0
                for end, face in ((0, box.lo[d]), (-1, box.hi[d])):
                    if face in (0, lev.n[d]):
                        idx = [slice(None)] * dim
                        idx[d] = end
                        ends += float(np.sum(c[tuple(idx)] ** 2))
                s -= 0.5 * ends
            e += s
    return 0.5 * rho * e * lev.cell_volume


def enstrophy(w, level) -> float:
    """``(1/2) sum |omega|^2 dV`` of a vorticity from :meth:`Curl.vorticity`."""
    s = sum(float(np.vdot(c, c)) for c in ([w] if level.dim == 2 else w))
    return 0.5 * s * level.cell_volume


def cell_velocity(u) -> np.ndarray:
    """Velocity averaged to cell centres, owned cell layout with the components last,
    shape ``(*n, dim)`` [m/s]."""
    lev = u.level
    dim = lev.dim
    out = np.empty(lev.cell_shape() + (dim,))
    for d in range(dim):
        comp = u[d]
        for k, p in enumerate(lev.patches):
            c = comp.interior(k)
            lo = [slice(None)] * dim
            hi = [slice(None)] * dim
            lo[d], hi[d] = slice(0, -1), slice(1, None)
            out[p.box.slices((0,) * dim) + (d,)] = 0.5 * (c[tuple(lo)] + c[tuple(hi)])
    return out
