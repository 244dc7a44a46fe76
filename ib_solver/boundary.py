"""Ghost-cell filling for padded MAC velocity fields, one rule per boundary kind.

A padded component has ``G`` ghost layers on each side of every axis (see
:mod:`ib_solver.operators`).  Along a non-periodic axis ``a`` the normal component ``u_a``
includes the two boundary faces (padded indices ``G`` and ``G + n``); tangential components
are cell-centred along ``a``, so the boundary lies half-way between padded ``G - 1`` and
``G``.  Rules (our choices, all second order at the boundary):

=================  ====================================  =====================================
kind / end         normal component ``u_a``              tangential components
=================  ====================================  =====================================
periodic           wrap                                  wrap
wall (both ends)   face = 0, ghosts odd about the face   ghost = -mirror (no slip, u = 0)
slip (both ends)   face = 0, ghosts odd about the face   ghost = +mirror (zero shear stress)
inflow (x lower)   face = U, ghosts ``2U - mirror``      ghost = -mirror (tangential u = 0)
outflow (x upper)  ghosts = boundary face value          ghost = last interior value
=================  ====================================  =====================================

The outflow boundary-face value itself is an unknown of the solver (convective / zero-gradient
outflow, see :mod:`ib_solver.navier_stokes`); this module only extends it into the ghosts.
Axes are filled one after the other over the full padded extent, so edge and corner ghosts are
consistent.
"""

from __future__ import annotations

import numba
import numpy as np

from ib_solver.grid import Grid
from ib_solver.operators import G, as3d


def _sl(ndim, axis, s):
    idx = [slice(None)] * ndim
    idx[axis] = s
    return tuple(idx)


def fill_axis(a: np.ndarray, axis: int, kind: str, normal: bool, inflow=0.0,
              g: int = G) -> None:
    """Fill the ghosts of padded component ``a`` along ``axis`` in place.

    Parameters
    ----------
    a : ndarray
        Padded component.
    axis : int
        Axis whose ghosts are filled.
    kind : str
        Boundary kind of that axis (``Grid.bc[axis]``).
    normal : bool
        Whether ``a`` is the component normal to ``axis``.
    inflow : float or ndarray
        Inflow speed [m/s] (``"inflow-outflow"`` only): a number, or the values over one
        padded face slab (:meth:`Grid.inflow_values` with ``g`` ghosts).
    g : int
        Ghost layers.
    """
    nd = a.ndim
    m = a.shape[axis] - 2 * g  # interior entries (n, or n + 1 for a non-periodic normal comp.)
    if kind == "periodic":
        a[_sl(nd, axis, slice(0, g))] = a[_sl(nd, axis, slice(m, m + g))]
        a[_sl(nd, axis, slice(m + g, m + 2 * g))] = a[_sl(nd, axis, slice(g, 2 * g))]
        return
    lo, hi = g, g + m - 1  # first and last interior index
    if normal:
        if kind in ("wall", "slip"):
            a[_sl(nd, axis, lo)] = 0.0
            a[_sl(nd, axis, hi)] = 0.0
            for s in range(1, g + 1):
                a[_sl(nd, axis, lo - s)] = -a[_sl(nd, axis, lo + s)]
                a[_sl(nd, axis, hi + s)] = -a[_sl(nd, axis, hi - s)]
        elif kind == "inflow-outflow":
            a[_sl(nd, axis, lo)] = inflow
            for s in range(1, g + 1):
                a[_sl(nd, axis, lo - s)] = 2.0 * inflow - a[_sl(nd, axis, lo + s)]
                a[_sl(nd, axis, hi + s)] = a[_sl(nd, axis, hi)]
        else:  # pragma: no cover - Grid validates kinds
            raise ValueError(kind)
        return
    sign_lo = {"wall": -1.0, "slip": 1.0, "inflow-outflow": -1.0}[kind]
    for s in range(1, g + 1):
        a[_sl(nd, axis, lo - s)] = sign_lo * a[_sl(nd, axis, lo + s - 1)]
        if kind == "inflow-outflow":
            a[_sl(nd, axis, hi + s)] = a[_sl(nd, axis, hi)]
        else:
            a[_sl(nd, axis, hi + s)] = sign_lo * a[_sl(nd, axis, hi - s + 1)]


def fill_velocity_ghosts(grid: Grid, up: list[np.ndarray], g: int = G) -> None:
    """Fill all ghosts of the padded velocity ``up`` (list of ``dim`` arrays) in place."""
    for d, a in enumerate(up):
        for axis in range(grid.dim):
            inflow = grid.inflow_values(g) if (d == 0 and axis == 0) else 0.0
            fill_axis(a, axis, grid.bc[axis], normal=(axis == d), inflow=inflow, g=g)


@numba.njit(cache=True)
def pad_periodic_kernel(src, dst, g0, g):
    """Copy the 3-D view ``src`` into the padded ``dst`` with periodic wrap (one pass).

    ``g0`` is the ghost width of axis 0 (0 for the inactive axis of a 2-D view), ``g`` that of
    axes 1 and 2.
    """
    n0, n1, n2 = src.shape
    m0, m1, m2 = dst.shape
    for I in range(m0):
        i = (I - g0) % n0
        for J in range(m1):
            j = (J - g) % n1
            for K in range(g):
                dst[I, J, K] = src[i, j, (K - g) % n2]
            for K in range(g, g + n2):
                dst[I, J, K] = src[i, j, K - g]
            for K in range(g + n2, m2):
                dst[I, J, K] = src[i, j, (K - g) % n2]


def pad_velocity(grid: Grid, u, out=None, g: int = G) -> list[np.ndarray]:
    """Copy the unpadded velocity ``u`` into padded buffers and fill their ghosts.

    Parameters
    ----------
    grid : Grid
    u : sequence of ndarray
        Components with shapes ``grid.face_shape(d)`` [m/s].
    out : list of ndarray, optional
        Padded buffers to reuse.
    """
    if out is None:
        out = [np.zeros(tuple(m + 2 * g for m in grid.face_shape(d))) for d in range(grid.dim)]
    if grid.all_periodic:
        g0 = g if grid.dim == 3 else 0
        for d in range(grid.dim):
            pad_periodic_kernel(as3d(np.ascontiguousarray(u[d], dtype=float)), as3d(out[d]),
                                g0, g)
        return out
    for d in range(grid.dim):
        out[d][tuple(slice(g, g + m) for m in grid.face_shape(d))] = u[d]
    fill_velocity_ghosts(grid, out, g)
    return out
