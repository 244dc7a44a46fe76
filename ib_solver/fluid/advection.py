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

Inputs are one patch's velocity components padded with ``G = 2`` ghost layers
(:mod:`ib_solver.fields.data`), the ghosts filled by :mod:`ib_solver.fields.ghosts`; the
output may be any region of the patch's faces that starts at its first cell (its owned faces
in a level-wide array, say).
"""

from __future__ import annotations

import numba
import numpy as np

from ib_solver.fields.data import G
from ib_solver.fluid.operators import as3d, ghost_offsets

SCHEMES = {"centered": 0, "upwind3": 1, "koren": 2}


@numba.njit(cache=True, inline="always")
def reconstruct(qm, q0, qp, qpp, a, scheme):
    """Face value between ``q0`` and ``qp`` for advecting velocity ``a`` (see module doc).

    Written with selects instead of early returns so that the row loops below vectorise
    (``benchmarks/bench_advection_kernel.py``); the arithmetic is that of the branching form.
    """
    if scheme == 0:
        return 0.5 * (q0 + qp)
    pos = a >= 0.0
    c = q0 if pos else qp
    d1 = (q0 - qm) if pos else (qp - qpp)
    d2 = (qp - q0) if pos else (q0 - qp)
    if scheme == 1:
        return c + d1 / 6.0 + d2 / 3.0
    # Koren-limited kappa = 1/3: c + 0.5 psi(r) d1 with r = d2 / d1, i.e.
    # c + sign(d1) min(|d1|, |d2|, |d1 + 2 d2| / 6) where d1 d2 > 0, else c.
    s = min(abs(d1), abs(d2))
    s = min(s, abs(d1 + 2.0 * d2) / 6.0)
    s = s if d1 * d2 > 0.0 else 0.0
    return c + (s if d1 > 0.0 else -s)


@numba.njit(cache=True, inline="always")
def _flux_row_same(rm, r0, rp, rpp, f, scheme):
    """One row of fluxes of ``u_d`` along its own axis (``a`` from ``q`` itself)."""
    for k in range(f.size):
        q0 = r0[k]
        qp = rp[k]
        a = 0.5 * (q0 + qp)
        f[k] = a * reconstruct(rm[k], q0, qp, rpp[k], a, scheme)


@numba.njit(cache=True, inline="always")
def _flux_row_cross(rm, r0, rp, rpp, ua, ub, f, scheme):
    """One row of fluxes of ``u_d`` along another axis (``a`` averaged from ``ua``, ``ub``)."""
    for k in range(f.size):
        a = 0.5 * (ua[k] + ub[k])
        f[k] = a * reconstruct(rm[k], r0[k], rp[k], rpp[k], a, scheme)


def _face_flux_py(q, uj, F, ax, d, scheme, g0, g):
    """Fluxes ``F_ax`` of ``u_d`` on the upper faces of its control volumes along ``ax``.

    ``F`` (3-D view) has the interior shape of ``q`` plus one entry along ``ax``; entry ``P'``
    holds the flux on the upper face of ``P = P' - e_ax`` (so the first entry is the face
    below the interior).  Loops run over rows ``(i, j)`` with ``prange`` (serial when compiled
    without ``parallel=True``); each entry is written once, so the threaded build is race-free.

    Parameters
    ----------
    q : ndarray, 3-D view, padded
        The advected component ``u_d`` [m/s].
    uj : ndarray, 3-D view, padded
        The advecting component ``u_ax`` (the same array as ``q`` when ``ax == d``) [m/s].
    F : ndarray, 3-D view
        Output fluxes [m^2/s^2].
    ax, d : int
        Flux axis and component axis in the 3-D view.
    scheme : int
        0 centered, 1 upwind3, 2 koren.
    g0, g : int
        Ghost offsets of axis 0 (0 in 2-D) and of axes 1, 2.
    """
    n0, n1, n2 = F.shape
    e0 = 1 if ax == 0 else 0
    e1 = 1 if ax == 1 else 0
    e2 = 1 if ax == 2 else 0
    d0 = 1 if d == 0 else 0
    d1 = 1 if d == 1 else 0
    d2 = 1 if d == 2 else 0
    K = g - e2
    for ij in numba.prange(n0 * n1):
        i = ij // n1
        j = ij - i * n1
        I = i + g0 - e0
        J = j + g - e1
        # contiguous rows along the last axis: element k of each row is the stencil
        # value for F[i, j, k] (unit stride, no index arithmetic in the inner loop)
        f = F[i, j, :]
        rm = q[I - e0, J - e1, K - e2:K - e2 + n2]
        r0 = q[I, J, K:K + n2]
        rp = q[I + e0, J + e1, K + e2:K + e2 + n2]
        rpp = q[I + 2 * e0, J + 2 * e1, K + 2 * e2:K + 2 * e2 + n2]
        if ax == d:
            _flux_row_same(rm, r0, rp, rpp, f, scheme)
        else:
            ua = uj[I + e0 - d0, J + e1 - d1, K + e2 - d2:K + e2 - d2 + n2]
            ub = uj[I + e0, J + e1, K + e2:K + e2 + n2]
            _flux_row_cross(rm, r0, rp, rpp, ua, ub, f, scheme)


def _add_flux_difference_py(F, out, ax, inv_h, assign):
    """``out[P] (+)= (F[P'+e_ax] - F[P']) / h`` with ``F`` from :func:`face_flux` (3-D views);
    ``assign`` overwrites instead of adding (first axis)."""
    n0, n1, n2 = out.shape
    e0 = 1 if ax == 0 else 0
    e1 = 1 if ax == 1 else 0
    e2 = 1 if ax == 2 else 0
    for ij in numba.prange(n0 * n1):
        i = ij // n1
        j = ij - i * n1
        o = out[i, j, :]
        fu = F[i + e0, j + e1, e2:e2 + n2]
        fl = F[i, j, :n2]
        if assign:
            for k in range(n2):
                o[k] = (fu[k] - fl[k]) * inv_h
        else:
            for k in range(n2):
                o[k] += (fu[k] - fl[k]) * inv_h


face_flux = numba.njit(cache=True)(_face_flux_py)
add_flux_difference = numba.njit(cache=True)(_add_flux_difference_py)
# Threaded builds of the same kernels (benchmarked against the serial ones in
# benchmarks/bench_fluid.py; on the 2-core development machine they were not faster).
face_flux_parallel = numba.njit(cache=True, parallel=True)(_face_flux_py)
add_flux_difference_parallel = numba.njit(cache=True, parallel=True)(_add_flux_difference_py)


def advection_term(u_padded, scheme: str = "koren", h: float = 1.0, out=None,
                   parallel: bool = False, work=None):
    """Advection terms ``N_d`` for all components of a padded velocity field.

    Parameters
    ----------
    u_padded : list of ndarray
        One patch's velocity components with ``G`` ghost layers filled [m/s].
    scheme : str
        Key of :data:`SCHEMES`.
    h : float
        Grid spacing [m].
    out : list of ndarray, optional
        Output arrays (views allowed), entry 0 at the patch's first cell (default: the
        patch's data box, both end faces included).
    parallel : bool
        Use the threaded kernel builds.
    work : ndarray, optional
        1-D float64 scratch of at least ``prod(interior shape + 1)`` entries for the fluxes.

    Returns
    -------
    list of ndarray
        ``N_d`` [m/s^2], unpadded.
    """
    dim = len(u_padded)
    g0, g = ghost_offsets(dim, G)
    sc = SCHEMES[scheme]
    if out is None:
        out = [np.empty(tuple(m - 2 * G for m in a.shape)) for a in u_padded]
    v = [as3d(a) for a in u_padded]
    off = 3 - dim
    flux = face_flux_parallel if parallel else face_flux
    diff = add_flux_difference_parallel if parallel else add_flux_difference
    need = max(int(np.prod([m + 1 for m in o.shape])) for o in out)
    if work is None or work.size < need:
        work = np.empty(need)
    for d in range(dim):
        o = as3d(out[d])
        for ax in range(dim):
            shp = list(o.shape)
            shp[ax + off] += 1
            F = work[: int(np.prod(shp))].reshape(shp)
            flux(v[d], v[ax], F, ax + off, d + off, sc, g0, g)
            diff(F, o, ax + off, 1.0 / h, ax == 0)
    return out
