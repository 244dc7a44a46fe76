"""Second-order finite-difference operators on the MAC grid, as Numba kernels.

Every kernel works on 3-D arrays; a 2-D field of shape ``(nx, ny)`` is passed as the view
``(nx, ny, 1)`` (see :func:`as3d`) with ``dim = 2`` so that the z terms are skipped.  Fields
that a stencil reads beyond the box are *padded* with ``G = 2`` ghost layers on every active
axis (:func:`padded_shape`); interior entry ``i`` sits at padded index ``i + G``.  Filling the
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

import numba
import numpy as np

G = 2  # ghost layers of padded velocity arrays (enough for the upwind-biased advection stencil)


def as3d(a: np.ndarray) -> np.ndarray:
    """Return a 3-D view of a 2-D or 3-D array (a trailing axis of length 1 for 2-D)."""
    return a if a.ndim == 3 else a.reshape(a.shape + (1,))


def padded_shape(shape: tuple[int, ...], g: int = G) -> tuple[int, ...]:
    """Shape of ``shape`` with ``g`` ghost layers on each side of every axis."""
    return tuple(m + 2 * g for m in shape)


def interior(a: np.ndarray, g: int = G) -> np.ndarray:
    """View of the interior (non-ghost) part of a padded array."""
    return a[tuple(slice(g, m - g) for m in a.shape)]


def ghost_offsets(dim: int, g: int = G) -> tuple[int, int]:
    """``(g, gz)``: ghost offset on x/y and on the (possibly absent) z axis of a 3-D view."""
    return g, (g if dim == 3 else 0)


@numba.njit(cache=True)
def divergence_kernel(u0, u1, u2, out, h, dim):
    """MAC divergence of an *unpadded* face field into cell array ``out``.

    Along a periodic axis the face array has ``n`` entries and ``c + 1 == n`` wraps to 0;
    along a non-periodic axis it has ``n + 1`` entries, boundary faces included.

    Parameters
    ----------
    u0, u1, u2 : ndarray, 3-D
        Face components (``u2`` is ignored when ``dim == 2``) [m/s].
    out : ndarray, 3-D, shape ``n`` (as 3-D)
        Divergence [1/s], overwritten.
    h : float
        Grid spacing [m].
    dim : int
        2 or 3.
    """
    nx, ny, nz = out.shape
    m0 = u0.shape[0]
    m1 = u1.shape[1]
    m2 = u2.shape[2]
    inv = 1.0 / h
    for i in range(nx):
        ip = i + 1
        if ip == m0:
            ip = 0
        for j in range(ny):
            jp = j + 1
            if jp == m1:
                jp = 0
            for k in range(nz):
                s = (u0[ip, j, k] - u0[i, j, k]) + (u1[i, jp, k] - u1[i, j, k])
                if dim == 3:
                    kp = k + 1
                    if kp == m2:
                        kp = 0
                    s += u2[i, j, kp] - u2[i, j, k]
                out[i, j, k] = s * inv


@numba.njit(cache=True)
def gradient_kernel(p, d, out, h, bc_lo, bc_hi):
    """Component ``d`` of the MAC gradient of the cell field ``p`` into the face array ``out``.

    Parameters
    ----------
    p : ndarray, 3-D, shape ``n``
        Cell-centred scalar.
    d : int
        Axis of the component.
    out : ndarray, 3-D
        Face array of component ``d`` (``n[d]`` entries along ``d`` if periodic, else
        ``n[d] + 1``), overwritten.
    h : float
        Grid spacing [m].
    bc_lo, bc_hi : int
        Treatment of the boundary faces when axis ``d`` is not periodic: 0 = homogeneous
        Neumann (gradient 0), 1 = homogeneous Dirichlet ``p = 0`` at the face
        (ghost ``= -p``), -1 = periodic (wrap).
    """
    nx, ny, nz = out.shape
    n = p.shape[d]
    inv = 1.0 / h
    for i in range(nx):
        for j in range(ny):
            for k in range(nz):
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
                if f == n and bc_hi >= 0:
                    if d == 0:
                        pm = p[i - 1, j, k]
                    elif d == 1:
                        pm = p[i, j - 1, k]
                    else:
                        pm = p[i, j, k - 1]
                    if bc_hi == 0:
                        out[i, j, k] = 0.0
                    else:
                        out[i, j, k] = -2.0 * pm * inv
                    continue
                # interior (or periodic: index -1 wraps in Numba/NumPy)
                if d == 0:
                    pm = p[i - 1, j, k]
                elif d == 1:
                    pm = p[i, j - 1, k]
                else:
                    pm = p[i, j, k - 1]
                out[i, j, k] = (p[i, j, k] - pm) * inv


@numba.njit(cache=True)
def laplacian_kernel(q, out, h, dim, g, gz):
    """Five/seven-point Laplacian of the padded field ``q`` on its interior.

    Parameters
    ----------
    q : ndarray, 3-D, padded by ``g`` (``gz`` on axis 2)
    out : ndarray, 3-D, interior shape, overwritten [units of q / m^2].
    """
    nx, ny, nz = out.shape
    inv = 1.0 / (h * h)
    for i in range(nx):
        I = i + g
        for j in range(ny):
            J = j + g
            for k in range(nz):
                K = k + gz
                c = q[I, J, K]
                s = q[I + 1, J, K] + q[I - 1, J, K] + q[I, J + 1, K] + q[I, J - 1, K] - 4.0 * c
                if dim == 3:
                    s += q[I, J, K + 1] + q[I, J, K - 1] - 2.0 * c
                out[i, j, k] = s * inv


@numba.njit(cache=True)
def momentum_rhs_kernel(q, out, h, dim, g, gz, c_u, c_l, n_now, c_now, n_old, c_old,
                        force, has_force):
    """Explicit right-hand side of the momentum equation for one velocity component.

    ``out = c_u * q + c_l * L q + c_now * n_now + c_old * n_old (+ force)``, evaluated on the
    interior of the padded component ``q``; ``n_now``, ``n_old``, ``force`` and ``out`` are
    unpadded with the interior shape.
    """
    nx, ny, nz = out.shape
    inv = 1.0 / (h * h)
    for i in range(nx):
        I = i + g
        for j in range(ny):
            J = j + g
            for k in range(nz):
                K = k + gz
                c = q[I, J, K]
                s = q[I + 1, J, K] + q[I - 1, J, K] + q[I, J + 1, K] + q[I, J - 1, K] - 4.0 * c
                if dim == 3:
                    s += q[I, J, K + 1] + q[I, J, K - 1] - 2.0 * c
                r = c_u * c + c_l * s * inv + c_now * n_now[i, j, k]
                if c_old != 0.0:
                    r += c_old * n_old[i, j, k]
                if has_force:
                    r += force[i, j, k]
                out[i, j, k] = r


def divergence(u, h: float) -> np.ndarray:
    """MAC divergence [1/s] of an unpadded face field ``u`` (list of 2 or 3 arrays).

    Returns a cell array of shape ``n``.
    """
    dim = len(u)
    n = tuple(u[(a + 1) % dim].shape[a] for a in range(dim))
    out = np.empty(n)
    u2 = as3d(u[2]) if dim == 3 else np.zeros((1, 1, 1))
    divergence_kernel(as3d(u[0]), as3d(u[1]), u2, as3d(out), h, dim)
    return out
