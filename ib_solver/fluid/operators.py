"""Second-order finite-difference operators on the MAC grid, as Numba kernels.

Every kernel works on 3-D arrays; a 2-D field of shape ``(nx, ny)`` is passed as the view
``(1, nx, ny)`` (see :func:`as3d`), whose axis 0 is inactive (no ghosts, no stencil terms).
Kernels read *padded* patch arrays (:mod:`ib_solver.fields.data`): ``g`` ghost layers on
every axis, filled beforehand by the ghost fill (:mod:`ib_solver.fields.ghosts`).  They know
nothing of periodicity or boundary conditions: output entry ``i`` (relative to the patch's
first cell) reads padded entries ``i + g + offset``.

Staggering (see :mod:`ib_solver.mesh.domain`): ``u[d][i]`` is on the lower face of cell ``i``
along ``d``.  Hence

* divergence, faces -> cells: ``(D u)_c = sum_d (u_d[c + e_d] - u_d[c]) / h``;
* gradient, cells -> faces: ``(G p)_f = (p[f] - p[f - e_d]) / h``;
* Laplacian, same location: ``(L q)_P = sum_a (q[P+e_a] - 2 q[P] + q[P-e_a]) / h**2``,

so that ``D G = L`` on cell-centred fields (the MAC identity that makes the projection exact).
All three are second-order accurate (Harlow & Welch 1965).
"""

from __future__ import annotations

import math

import numba
import numpy as np


def as3d(a: np.ndarray) -> np.ndarray:
    """3-D view of a 2-D or 3-D array: a 2-D ``(nx, ny)`` array becomes ``(1, nx, ny)``.

    The singleton axis goes first so that the innermost (contiguous) loop of every kernel
    runs along the longest-stride-1 axis in 2-D as well.
    """
    return a if a.ndim == 3 else a.reshape((1,) + a.shape)


def axis3(a: int, dim: int) -> int:
    """Index in the :func:`as3d` view of axis ``a`` of a ``dim``-dimensional array."""
    return a + 3 - dim


def ghost_offsets(dim: int, g: int) -> tuple[int, int]:
    """``(g0, g)``: ghost offset of axis 0 of the 3-D view (0 in 2-D) and of axes 1, 2."""
    return (g if dim == 3 else 0), g


@numba.njit(cache=True)
def divergence_kernel(ua, ub, uc, out, h, g0, g, active0):
    """MAC divergence of a padded face field into the cell array ``out`` (3-D views).

    ``ua, ub, uc`` are the padded components along axes 0, 1, 2 of the 3-D view (``ua`` is
    ignored when ``active0`` is False, i.e. in 2-D where the view is ``(1, nx, ny)``); cell
    ``i`` of ``out`` reads faces ``i`` and ``i + 1`` at padded index ``i + g`` (``+ g0`` on
    axis 0).  ``out`` [1/s].
    """
    n0, n1, n2 = out.shape
    inv = 1.0 / h
    for i in range(n0):
        I = i + g0
        for j in range(n1):
            J = j + g
            for k in range(n2):
                K = k + g
                s = (ub[I, J + 1, K] - ub[I, J, K]) + (uc[I, J, K + 1] - uc[I, J, K])
                if active0:
                    s += ua[I + 1, J, K] - ua[I, J, K]
                out[i, j, k] = s * inv


@numba.njit(cache=True)
def gradient_kernel(p, d, out, h, g0, g):
    """Component along axis ``d`` (of the 3-D view) of the MAC gradient of a padded cell field.

    Face ``f`` of ``out`` is ``(p[f] - p[f - e_d]) / h`` with ``p`` read at padded index
    ``f + g`` (``+ g0`` on axis 0): the boundary rules are in ``p``'s ghosts (a zero-Neumann
    ghost gives a zero boundary gradient, a zero-Dirichlet one ``2 p / h``).
    """
    n0, n1, n2 = out.shape
    inv = 1.0 / h
    e0 = 1 if d == 0 else 0
    e1 = 1 if d == 1 else 0
    e2 = 1 if d == 2 else 0
    for i in range(n0):
        I = i + g0
        for j in range(n1):
            J = j + g
            for k in range(n2):
                K = k + g
                out[i, j, k] = (p[I, J, K] - p[I - e0, J - e1, K - e2]) * inv


@numba.njit(cache=True, inline="always")
def laplacian_sum(q, I, J, K, g0):
    """Unscaled five/seven-point Laplacian of ``q`` at padded index (I, J, K); axis 0 only if g0 > 0."""
    c = q[I, J, K]
    s = q[I, J + 1, K] + q[I, J - 1, K] + q[I, J, K + 1] + q[I, J, K - 1] - 4.0 * c
    if g0 > 0:
        s += q[I + 1, J, K] + q[I - 1, J, K] - 2.0 * c
    return s


@numba.njit(cache=True)
def laplacian_kernel(q, out, h, g0, g):
    """Five/seven-point Laplacian of the padded 3-D view ``q`` on its interior.

    ``g0`` is the ghost offset of axis 0 (0 means the axis is inactive, 2-D), ``g`` that of
    axes 1 and 2.  ``out`` has the interior shape [units of q / m^2].
    """
    n0, n1, n2 = out.shape
    inv = 1.0 / (h * h)
    for i in range(n0):
        I = i + g0
        for j in range(n1):
            J = j + g
            for k in range(n2):
                K = k + g
                out[i, j, k] = laplacian_sum(q, I, J, K, g0) * inv


@numba.njit(cache=True)
def momentum_rhs_kernel(q, out, h, g0, g, c_u, c_l, n_now, c_now, n_old, c_old,
                        force, has_force):
    """Explicit right-hand side of the momentum equation for one velocity component.

    ``out = c_u * q + c_l * L q + c_now * n_now + c_old * n_old (+ force)``, evaluated on the
    interior of the padded 3-D view ``q`` (ghost offsets ``g0``, ``g`` as in
    :func:`laplacian_kernel`); ``n_now``, ``n_old``, ``force`` and ``out`` are unpadded.
    """
    n0, n1, n2 = out.shape
    inv = 1.0 / (h * h)
    for i in range(n0):
        I = i + g0
        for j in range(n1):
            J = j + g
            for k in range(n2):
                K = k + g
                c = q[I, J, K]
                s = laplacian_sum(q, I, J, K, g0)
                r = c_u * c + c_l * s * inv + c_now * n_now[i, j, k]
                if c_old != 0.0:
                    r += c_old * n_old[i, j, k]
                if has_force:
                    r += force[i, j, k]
                out[i, j, k] = r


@numba.njit(cache=True)
def edge_curl_kernel(ua, ub, a, b, g0, g, h, E):
    """MAC curl ``d u_b/d x_a - d u_a/d x_b`` on the edges (3-D) or corners (2-D) around
    the cells, from the padded 3-D views ``ua``, ``ub`` of components ``a``, ``b`` (axes
    of the view; ghost offsets ``g0``, ``g`` as in :func:`laplacian_kernel`).

    ``E[i, j, k]`` is the curl at the padded point ``(i + g0, j + g, k + g)``; ``E`` has
    one more entry than the cell grid along ``a`` and ``b`` [1/s].
    """
    a0, a1, a2 = int(a == 0), int(a == 1), int(a == 2)
    b0, b1, b2 = int(b == 0), int(b == 1), int(b == 2)
    m0, m1, m2 = E.shape
    for i in range(m0):
        I = i + g0
        for j in range(m1):
            J = j + g
            for k in range(m2):
                K = k + g
                E[i, j, k] = (((ub[I, J, K] - ub[I - a0, J - a1, K - a2]) - ua[I, J, K])
                              + ua[I - b0, J - b1, K - b2]) / h


@numba.njit(cache=True)
def cell_average_kernel(E, a, b, out):
    """Mean of the four values of :func:`edge_curl_kernel`'s ``E`` around each cell
    (along ``a``, then along ``b``) into the cell array ``out``."""
    a0, a1, a2 = int(a == 0), int(a == 1), int(a == 2)
    b0, b1, b2 = int(b == 0), int(b == 1), int(b == 2)
    n0, n1, n2 = out.shape
    for i in range(n0):
        for j in range(n1):
            for k in range(n2):
                out[i, j, k] = 0.5 * (0.5 * (E[i, j, k] + E[i + a0, j + a1, k + a2])
                                      + 0.5 * (E[i + b0, j + b1, k + b2]
                                               + E[i + a0 + b0, j + a1 + b1, k + a2 + b2]))


def curl_cell_reference(up, a: int, b: int, n, h: float, g: int = 2) -> np.ndarray:
    """Cell-centred MAC curl ``d u_b/d x_a - d u_a/d x_b`` by NumPy slicing of the padded
    velocity ``up`` (list of ``dim`` arrays, ghost width ``g``, first interior entry the
    first cell), cell counts ``n``.

    The reference that :func:`edge_curl_kernel` + :func:`cell_average_kernel` are tested
    against (bit for bit) and the baseline of ``benchmarks/bench_ib_step.py``: edge values
    ``((u_b[i] - u_b[i - e_a]) - u_a[i]) + u_a[i - e_b]`` over ``h``, then the mean of the
    four around each cell, along ``a`` and then ``b``.  Builds grid-sized temporaries.
    """
    dim = len(n)

    def sl(comp, sa, sb):
        idx = []
        for ax in range(dim):
            if ax == a:
                idx.append(slice(g - 1 + sa, g + n[ax] + sa))
            elif ax == b:
                idx.append(slice(g - 1 + sb, g + n[ax] + sb))
            else:
                idx.append(slice(g, g + n[ax]))
        return up[comp][tuple(idx)]

    w = (sl(b, 1, 1) - sl(b, 0, 1) - sl(a, 1, 1) + sl(a, 1, 0)) / h
    lo = [slice(None)] * dim
    hi = [slice(None)] * dim
    lo[a], hi[a] = slice(0, -1), slice(1, None)
    w = 0.5 * (w[tuple(lo)] + w[tuple(hi)])
    lo = [slice(None)] * dim
    hi = [slice(None)] * dim
    lo[b], hi[b] = slice(0, -1), slice(1, None)
    return 0.5 * (w[tuple(lo)] + w[tuple(hi)])


def max_abs(a: np.ndarray) -> float:
    """``max |a|`` as ``max(max a, -min a)``; ``inf`` if any value is NaN or inf.

    Two SIMD reductions without a grid-sized temporary, for the per-step CFL
    limit and blow-up check (``benchmarks/bench_max_abs.py`` compares it with
    ``np.abs(a).max()``); :func:`where_max_abs` finds the place.  NumPy's
    ``max``/``min`` propagate NaN, so a NaN anywhere gives ``inf``.
    """
    v = max(float(np.max(a)), -float(np.min(a)))
    return v if math.isfinite(v) else math.inf


def where_max_abs(a: np.ndarray) -> tuple[int, ...]:
    """Index of the first NaN/inf in ``a``, or else of its largest ``|a|``."""
    nonfinite = ~np.isfinite(a)
    k = int(np.argmax(nonfinite)) if nonfinite.any() else int(np.argmax(np.abs(a)))
    return tuple(int(i) for i in np.unravel_index(k, a.shape))
