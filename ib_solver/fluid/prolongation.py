"""Filling newly refined patches from the next coarser level (regridding).

* :func:`prolong_faces` -- face-centred data (velocity, advection history).  On each coarse
  face the fine faces take the coarse value plus minmod-limited tangential slopes (their mean
  is the coarse value, so synchronising them gives the coarse value back); between the two
  coarse faces of a coarse cell the fine faces are interpolated linearly along the normal.
  With ``divergence_preserving`` the interior fine faces of every coarse cell are then
  corrected by a local discrete projection -- ``u -= G phi`` on the faces inside the cell,
  ``L_N phi = D u_fine - D u_coarse`` with the Neumann Laplacian of the ``r^dim`` fine cells
  (the same small matrix for every coarse cell, its pseudo-inverse computed once) -- so that
  every fine cell has exactly the divergence of its coarse cell (zero for a discretely
  divergence-free coarse field), as IBAMR's divergence-preserving refinement of side data.
  Second order where the slopes are not limited.
* :func:`prolong_cells` -- cell data (pressure): the coarse value plus minmod-limited slopes
  (conservative).

The coarse level must be ghost-filled (one layer of coarse data around each new fine patch:
the proper nesting of the new hierarchy guarantees it).
"""

from __future__ import annotations

import functools
import itertools

import numpy as np

from ib_solver.fields.coarse_fine import gather_box
from ib_solver.mesh import Box


def _minmod(a, b):
    return np.where(a * b > 0.0, np.sign(a) * np.minimum(np.abs(a), np.abs(b)), 0.0)


def _offsets(r: int) -> np.ndarray:
    """Fine cell centres in a coarse cell, in coarse cell widths from its centre."""
    return (np.arange(r) + 0.5) / r - 0.5


def _repeat(values: np.ndarray, axes, r: int) -> np.ndarray:
    for a in axes:
        values = np.repeat(values, r, axis=a)
    return values


def _reconstruct(v: np.ndarray, slopes: dict, r: int) -> np.ndarray:
    """``v`` (coarse values) refined ``r`` times along the axes of ``slopes`` (axis -> slope
    array of ``v``'s shape): ``v + sum_b s_b * offset_b`` at the fine sub-positions."""
    axes = sorted(slopes)
    out = _repeat(v, axes, r)
    for b in axes:
        shape = [1] * v.ndim
        shape[b] = v.shape[b] * r
        out = out + _repeat(slopes[b], axes, r) * np.tile(_offsets(r), v.shape[b]).reshape(shape)
    return out


def _slopes(c: np.ndarray, axes, inner) -> dict:
    """Minmod slopes along ``axes`` of the array ``c`` at its entries ``inner`` (one more
    entry on both sides along each of ``axes``)."""
    v = c[inner]
    out = {}
    for b in axes:
        lo, hi = list(inner), list(inner)
        lo[b], hi[b] = slice(0, -2), slice(2, None)
        out[b] = _minmod(c[tuple(hi)] - v, v - c[tuple(lo)])
    return out


def prolong_cells(coarse, fine_box: Box, r: int) -> np.ndarray:
    """Cell values on the fine cells ``fine_box`` (aligned with coarse cells) from the
    ghost-filled coarse CellField ``coarse``: piecewise linear, minmod-limited slopes."""
    cbox = fine_box.coarsen(r)
    dim = cbox.dim
    c = gather_box(coarse, cbox.grow(1))
    inner = tuple(slice(1, -1) for _ in range(dim))
    return _reconstruct(c[inner], _slopes(c, range(dim), inner), r)


def prolong_faces(coarse_comp, fine_box: Box, r: int) -> np.ndarray:
    """Values of the face component of ``coarse_comp`` (ghost-filled) on the faces of the
    fine cells ``fine_box`` (both end faces along its axis; aligned with coarse cells):
    tangential minmod reconstruction on the coarse faces, linear along the normal (the
    module docstring, before the local projection of :func:`prolong_velocity`)."""
    d = coarse_comp.d
    cbox = fine_box.coarsen(r)
    dim = cbox.dim
    tang = [a for a in range(dim) if a != d]
    grow = tuple(0 if a == d else 1 for a in range(dim))
    c = gather_box(coarse_comp, cbox.faces(d).grow(grow))
    inner = tuple(slice(None) if a == d else slice(1, -1) for a in range(dim))
    on = _reconstruct(c[inner], _slopes(c, tang, inner), r)
    nd = cbox.shape[d]
    j = np.arange(nd * r + 1)
    J = j // r
    shape = [1] * dim
    shape[d] = j.size
    t = ((j % r) / r).reshape(shape)
    return (1.0 - t) * np.take(on, J, axis=d) + t * np.take(on, np.minimum(J + 1, nd), axis=d)


def prolong_velocity(coarse, fine_box: Box, r: int, h_fine: float,
                     divergence_preserving: bool = True) -> list[np.ndarray]:
    """Every component of a face field (a ghost-filled coarse FaceField) on the faces of the
    fine cells ``fine_box``; with ``divergence_preserving`` every fine cell gets the
    divergence of its coarse cell (module docstring)."""
    u = [prolong_faces(coarse[d], fine_box, r) for d in range(fine_box.dim)]
    if divergence_preserving:
        match_coarse_divergence(u, coarse, fine_box, r, h_fine)
    return u


def match_coarse_divergence(u, coarse, fine_box: Box, r: int, h_fine: float,
                            cells=None) -> None:
    """Correct, in place, the faces inside each coarse cell of the fine face arrays ``u``
    (one per component, over the faces of ``fine_box``) so that every fine cell has the
    divergence of its coarse cell in the ghost-filled coarse FaceField ``coarse``; the faces
    on coarse faces are kept.  ``cells`` (optional): a mask over the coarse cells of
    ``fine_box`` -- only those are corrected.  The correction is ``u -= G phi`` with the
    local Neumann problem of the module docstring; it is exact (to round-off) when the fine
    faces on each coarse face sum to ``r^(dim-1)`` times the coarse face value."""
    dim = fine_box.dim
    cbox = fine_box.coarsen(r)
    hc = r * h_fine
    cdiv = np.zeros(cbox.shape)
    for d in range(dim):
        cdiv += np.diff(gather_box(coarse[d], cbox.faces(d)), axis=d) / hc
    fdiv = np.zeros(fine_box.shape)
    for d in range(dim):
        fdiv += np.diff(u[d], axis=d) / h_fine
    res = fdiv - _repeat(cdiv, range(dim), r)
    if cells is not None:
        res *= _repeat(np.asarray(cells, dtype=float), range(dim), r)
    shape = []
    for m in cbox.shape:
        shape += [m, r]
    perm = [2 * a for a in range(dim)] + [2 * a + 1 for a in range(dim)]
    blocks = res.reshape(shape).transpose(perm).reshape(-1, r**dim)
    phi = (blocks @ _neumann_pinv(r, dim, h_fine).T).reshape(tuple(cbox.shape) + (r,) * dim)
    phi = phi.transpose(np.argsort(perm)).reshape(fine_box.shape)
    # u_d -= (phi[m + 1] - phi[m]) / h on the faces inside each coarse cell
    for d in range(dim):
        g = np.diff(phi, axis=d) / h_fine          # at fine faces 1 .. n_d - 1
        inside = np.nonzero(np.arange(1, fine_box.shape[d]) % r)[0]
        sl = [slice(None)] * dim
        sl[d] = inside + 1
        gsl = [slice(None)] * dim
        gsl[d] = inside
        u[d][tuple(sl)] -= g[tuple(gsl)]


@functools.lru_cache(maxsize=16)
def _neumann_pinv(r: int, dim: int, h: float) -> np.ndarray:
    """Pseudo-inverse of ``-D G`` restricted to the faces inside an ``r^dim`` block of fine
    cells (the Neumann Laplacian of the block, sign so that ``D (u - G phi) = D u - L phi``
    with ``L phi = D G phi``): the matrix ``A`` with ``D G phi = A phi``."""
    n = r**dim
    A = np.zeros((n, n))
    cells = list(itertools.product(range(r), repeat=dim))
    index = {c: i for i, c in enumerate(cells)}
    for c in cells:
        i = index[c]
        for a in range(dim):
            for s in (-1, 1):
                nb = list(c)
                nb[a] += s
                if 0 <= nb[a] < r:
                    j = index[tuple(nb)]
                    A[i, j] += 1.0 / h**2
                    A[i, i] -= 1.0 / h**2
    return np.linalg.pinv(A)
