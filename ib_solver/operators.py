"""Second-order finite-difference operators on the MAC grid, as Numba kernels.

Every kernel works on 3-D arrays; a 2-D field of shape ``(nx, ny)`` is passed as the view
``(1, nx, ny)`` (see :func:`as3d`), whose axis 0 is inactive (no ghosts, no stencil terms).
Fields that a stencil reads beyond the box are *padded* with ``G = 2`` ghost layers on every
axis of the field (:func:`padded_shape`); interior entry ``i`` sits at padded index ``i + G``.  Filling the
ghosts is the job of :mod:`ib_solver.boundary`.

Staggering (see :mod:`ib_solver.grid`): ``u[d][i]`` is on the lower face of cell ``i`` along
``d``.  Hence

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

G = 2  # ghost layers of padded velocity arrays (enough for the upwind-biased advection stencil)


def as3d(a: np.ndarray) -> np.ndarray:
    """3-D view of a 2-D or 3-D array: a 2-D ``(nx, ny)`` array becomes ``(1, nx, ny)``.

    The singleton axis goes first so that the innermost (contiguous) loop of every kernel
    runs along the longest-stride-1 axis in 2-D as well.
    """
    return a if a.ndim == 3 else a.reshape((1,) + a.shape)


def axis3(a: int, dim: int) -> int:
    """Index in the :func:`as3d` view of axis ``a`` of a ``dim``-dimensional array."""
    return a + 3 - dim


def padded_shape(shape: tuple[int, ...], g: int = G) -> tuple[int, ...]:
    """Shape of ``shape`` with ``g`` ghost layers on each side of every axis."""
    return tuple(m + 2 * g for m in shape)


def interior(a: np.ndarray, g: int = G) -> np.ndarray:
    """View of the interior (non-ghost) part of a padded array."""
    return a[tuple(slice(g, m - g) for m in a.shape)]


def ghost_offsets(dim: int, g: int = G) -> tuple[int, int]:
    """``(g0, g)``: ghost offset of axis 0 of the 3-D view (0 in 2-D) and of axes 1, 2."""
    return (g if dim == 3 else 0), g


@numba.njit(cache=True)
def divergence_kernel(ua, ub, uc, out, h, active0):
    """MAC divergence of an *unpadded* face field into the cell array ``out`` (3-D views).

    ``ua, ub, uc`` are the components along axes 0, 1, 2 of the 3-D view (``ua`` is ignored
    when ``active0`` is False, i.e. in 2-D where the view is ``(1, nx, ny)``).  Along a
    periodic axis the face array has ``n`` entries and ``c + 1 == n`` wraps to 0; along a
    non-periodic axis it has ``n + 1`` entries, boundary faces included.  ``out`` [1/s].
    """
    n0, n1, n2 = out.shape
    m0 = ua.shape[0]
    m1 = ub.shape[1]
    m2 = uc.shape[2]
    inv = 1.0 / h
    for i in range(n0):
        ip = i + 1
        if ip == m0:
            ip = 0
        for j in range(n1):
            jp = j + 1
            if jp == m1:
                jp = 0
            for k in range(n2):
                kp = k + 1
                if kp == m2:
                    kp = 0
                s = (ub[i, jp, k] - ub[i, j, k]) + (uc[i, j, kp] - uc[i, j, k])
                if active0:
                    s += ua[ip, j, k] - ua[i, j, k]
                out[i, j, k] = s * inv


@numba.njit(cache=True)
def gradient_kernel(p, d, out, h, bc_lo, bc_hi):
    """Component along axis ``d`` (of the 3-D view) of the MAC gradient of cell field ``p``.

    Parameters
    ----------
    p : ndarray, 3-D view, shape ``n``
        Cell-centred scalar.
    d : int
        Axis of the component in the 3-D view (see :func:`axis3`).
    out : ndarray, 3-D view
        Face array of that component (``n[d]`` entries along ``d`` if periodic, else
        ``n[d] + 1``), overwritten.
    h : float
        Grid spacing [m].
    bc_lo, bc_hi : int
        Treatment of the boundary faces when axis ``d`` is not periodic: 0 = homogeneous
        Neumann (gradient 0), 1 = homogeneous Dirichlet ``p = 0`` at the face
        (ghost ``= -p``), -1 = periodic (wrap).
    """
    n0, n1, n2 = out.shape
    n = p.shape[d]
    inv = 1.0 / h
    for i in range(n0):
        for j in range(n1):
            for k in range(n2):
                if d == 0:
                    f = i
                elif d == 1:
                    f = j
                else:
                    f = k
                if f == 0 and bc_lo >= 0:
                    if bc_lo == 0:
                        out[i, j, k] = 0.0
                    else:
                        out[i, j, k] = 2.0 * p[i, j, k] * inv
                    continue
                if d == 0:
                    pm = p[i - 1, j, k]
                elif d == 1:
                    pm = p[i, j - 1, k]
                else:
                    pm = p[i, j, k - 1]
                if f == n and bc_hi >= 0:
                    if bc_hi == 0:
                        out[i, j, k] = 0.0
                    else:
                        out[i, j, k] = -2.0 * pm * inv
                    continue
                # interior (or periodic: index -1 wraps as in NumPy)
                out[i, j, k] = (p[i, j, k] - pm) * inv


@numba.njit(cache=True, inline="always")
def _laplacian_sum(q, I, J, K, g0):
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
                out[i, j, k] = _laplacian_sum(q, I, J, K, g0) * inv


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
                s = _laplacian_sum(q, I, J, K, g0)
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


def curl_cell_reference(up, a: int, b: int, n, h: float) -> np.ndarray:
    """Cell-centred MAC curl ``d u_b/d x_a - d u_a/d x_b`` by NumPy slicing of the padded
    velocity ``up`` (list of ``dim`` arrays, ghost width :data:`G`), cell counts ``n``.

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
                idx.append(slice(G - 1 + sa, G + n[ax] + sa))
            elif ax == b:
                idx.append(slice(G - 1 + sb, G + n[ax] + sb))
            else:
                idx.append(slice(G, G + n[ax]))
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


def divergence(u, h: float) -> np.ndarray:
    """MAC divergence [1/s] of an unpadded face field ``u`` (list of 2 or 3 arrays).

    Returns a cell array of shape ``n``.
    """
    dim = len(u)
    n = tuple(u[(a + 1) % dim].shape[a] for a in range(dim))
    out = np.empty(n)
    v = [as3d(a) for a in u]
    if dim == 2:
        v.insert(0, v[0])
    divergence_kernel(v[0], v[1], v[2], as3d(out), h, dim == 3)
    return out
