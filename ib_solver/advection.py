"""Conservative upwind-biased advection of momentum on the MAC grid.

The advection term of component ``d`` is the flux divergence

    N_d = sum_j  (F_j[P] - F_j[P - e_j]) / h,      F_j = a_j * q_j,

evaluated at the face location ``P`` of ``u_d`` (our choice: the conservative form
``div(u u)``, which equals ``(u . grad) u`` for a divergence-free field).  ``F_j[P]`` sits
on the upper side of the control volume of ``u_d[P]`` along ``j``:

* the *advecting* velocity ``a_j`` is the 2-point average of ``u_j`` onto that point
  (``j == d``: the cell centre between ``u_d[P]`` and ``u_d[P + e_d]``; ``j != d``: the cell
  edge between ``u_j[P + e_j - e_d]`` and ``u_j[P + e_j]``);
* the *advected* value ``q_j`` is reconstructed from the four ``u_d`` values
  ``P - e_j .. P + 2 e_j`` on the upwind side of ``a_j``.

Reconstructions (``scheme``):

``"centered"`` (0)
    ``q = (q0 + q1) / 2``; second order, non-dissipative (reference only: it develops
    grid-scale oscillations at high Reynolds number).
``"upwind3"`` (1)
    the kappa = 1/3 upwind-biased interpolation ``q = (-q_{-1} + 5 q_0 + 2 q_1) / 6``
    (van Leer 1985 kappa-scheme), third order for the face value.
``"koren"`` (2, default)
    the same kappa = 1/3 interpolation limited with the Koren (1993) limiter
    ``psi(r) = max(0, min(2r, (1 + 2r)/3, 2))``: third order where the field is smooth and
    monotone, TVD (no new extrema for forward-Euler steps with CFL <= 1/2 in 1-D), locally
    first order at extrema.

Because the advecting velocity is a second-order 2-point average, the *flux divergence* is
second-order accurate overall for all three schemes on smooth fields; the upwind-biased
reconstructions add third-order (fourth-derivative) dissipation that damps grid-scale modes,
which is what keeps Re ~ 5600 runs free of grid-scale oscillation.

Inputs are velocity components padded with ``G = 2`` ghost layers (see
:mod:`ib_solver.operators`), the ghosts filled by :mod:`ib_solver.boundary`.
"""

from __future__ import annotations

import numba
import numpy as np

from ib_solver.operators import G, as3d, ghost_offsets

SCHEMES = {"centered": 0, "upwind3": 1, "koren": 2}


@numba.njit(cache=True, inline="always")
def reconstruct(qm, q0, qp, qpp, a, scheme):
    """Face value between ``q0`` and ``qp`` for advecting velocity ``a`` (see module doc)."""
    if scheme == 0:
        return 0.5 * (q0 + qp)
    if a >= 0.0:
        c, d1, d2 = q0, q0 - qm, qp - q0
    else:
        c, d1, d2 = qp, qp - qpp, q0 - qp
    if scheme == 1:
        return c + d1 / 6.0 + d2 / 3.0
    # Koren-limited kappa = 1/3: c + 0.5 psi(r) d1 with r = d2 / d1
    if d1 * d2 <= 0.0:
        return c
    s = abs(d1)
    t = abs(d2)
    if t < s:
        s = t
    t = abs(d1 + 2.0 * d2) / 6.0
    if t < s:
        s = t
    return c + s if d1 > 0.0 else c - s


@numba.njit(cache=True)
def advection_kernel(q, u0, u1, u2, d, out, h, scheme, dim, g, gz):
    """Advection term ``N_d`` of the padded component ``q = u_d`` (see module docstring).

    Parameters
    ----------
    q : ndarray, 3-D, padded
        The advected component ``u_d`` (the same array as ``u0/u1/u2[d]``) [m/s].
    u0, u1, u2 : ndarray, 3-D, padded
        The advecting velocity components (``u2`` unused when ``dim == 2``) [m/s].
    d : int
        Component index.
    out : ndarray, 3-D, unpadded (interior shape of ``q``)
        ``N_d`` [m/s^2], overwritten.
    h : float
        Grid spacing [m].
    scheme : int
        0 centered, 1 upwind3, 2 koren.
    dim, g, gz : int
        Dimension and ghost offsets (``gz = 0`` in 2-D).
    """
    nx, ny, nz = out.shape
    inv = 1.0 / h
    ed0 = 1 if d == 0 else 0
    ed1 = 1 if d == 1 else 0
    ed2 = 1 if d == 2 else 0
    for i in range(nx):
        I = i + g
        for j in range(ny):
            J = j + g
            for k in range(nz):
                K = k + gz
                acc = 0.0
                for ax in range(dim):
                    e0 = 1 if ax == 0 else 0
                    e1 = 1 if ax == 1 else 0
                    e2 = 1 if ax == 2 else 0
                    if ax == 0:
                        uj = u0
                    elif ax == 1:
                        uj = u1
                    else:
                        uj = u2
                    # upper flux at P and at P - e_ax
                    for s in range(2):
                        Ii = I - s * e0
                        Jj = J - s * e1
                        Kk = K - s * e2
                        qm = q[Ii - e0, Jj - e1, Kk - e2]
                        q0 = q[Ii, Jj, Kk]
                        qp = q[Ii + e0, Jj + e1, Kk + e2]
                        qpp = q[Ii + 2 * e0, Jj + 2 * e1, Kk + 2 * e2]
                        if ax == d:
                            a = 0.5 * (q0 + qp)
                        else:
                            a = 0.5 * (uj[Ii + e0 - ed0, Jj + e1 - ed1, Kk + e2 - ed2]
                                       + uj[Ii + e0, Jj + e1, Kk + e2])
                        f = a * reconstruct(qm, q0, qp, qpp, a, scheme)
                        if s == 0:
                            acc += f
                        else:
                            acc -= f
                out[i, j, k] = acc * inv


def advection_term(u_padded, scheme: str = "koren", h: float = 1.0, out=None):
    """Advection terms ``N_d`` for all components of a padded velocity field.

    Parameters
    ----------
    u_padded : list of ndarray
        Velocity components with ``G`` ghost layers filled [m/s].
    scheme : str
        Key of :data:`SCHEMES`.
    h : float
        Grid spacing [m].
    out : list of ndarray, optional
        Unpadded output buffers (interior shapes).

    Returns
    -------
    list of ndarray
        ``N_d`` [m/s^2], unpadded.
    """
    dim = len(u_padded)
    g, gz = ghost_offsets(dim)
    sc = SCHEMES[scheme]
    if out is None:
        out = [np.empty(tuple(m - 2 * G for m in a.shape)) for a in u_padded]
    v = [as3d(a) for a in u_padded]
    if dim == 2:
        v.append(v[0])
    for d in range(dim):
        advection_kernel(v[d], v[0], v[1], v[2], d, as3d(out[d]), h, sc, dim, g, gz)
    return out
