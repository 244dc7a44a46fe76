"""Lagrangian point sets: volume lattices, centre of mass, inertia, rigid-body algebra.

A body is a cloud of ``n`` points ``X`` (shape ``(n, dim)``, m) that fill its
volume on a lattice at the grid spacing, each carrying a volume element
``dV`` (shape ``(n,)``, m^dim; area in 2D).  Because the body density equals
the fluid density ``rho`` (Bhalla et al. 2013, Sec. 2), every mass-weighted
sum below is ``rho`` times a volume-weighted sum; the functions return the
volume-weighted quantities and callers multiply by ``rho`` where a physical
momentum or force is reported.

Conventions: 2D angular quantities are scalars (the z component);
``omega x r = (-omega r_y, omega r_x)`` and ``r x U = r_x U_y - r_y U_x``.
In 3D the inertia tensor is ``I = sum (|r|^2 1 - r r^T) dV``; in 2D it is the
polar moment ``I = sum |r|^2 dV``.
"""

from __future__ import annotations

import numpy as np


def centre_of_mass(X: np.ndarray, dV: np.ndarray) -> np.ndarray:
    """Volume-weighted centre ``sum X dV / sum dV``, shape (dim,) (m)."""
    return (X * dV[:, None]).sum(axis=0) / dV.sum()


def cross(r: np.ndarray, U: np.ndarray) -> np.ndarray:
    """Pointwise ``r x U``: shape (n,) in 2D (z component), (n, 3) in 3D."""
    if r.shape[1] == 2:
        return r[:, 0] * U[:, 1] - r[:, 1] * U[:, 0]
    return np.cross(r, U)


def omega_cross(omega, r: np.ndarray) -> np.ndarray:
    """Rigid rotation velocity ``omega x r``, shape (n, dim); ``omega`` scalar (2D) or (3,)."""
    if r.shape[1] == 2:
        w = float(np.asarray(omega).reshape(-1)[0])
        return np.stack([-w * r[:, 1], w * r[:, 0]], axis=1)
    return np.cross(np.asarray(omega, dtype=float), r)


def inertia(r: np.ndarray, dV: np.ndarray):
    """Volume-weighted moment of inertia about the centre (``r = X - X_c``).

    Returns a float (2D polar moment, m^4) or a (3, 3) tensor (3D, m^5).
    """
    if r.shape[1] == 2:
        return float(((r**2).sum(axis=1) * dV).sum())
    rr = (r**2).sum(axis=1)
    eye = np.eye(3)
    return (dV[:, None, None] * (rr[:, None, None] * eye - r[:, :, None] * r[:, None, :])).sum(
        axis=0
    )


def angular_velocity(r: np.ndarray, U: np.ndarray, dV: np.ndarray, inertia_value) -> np.ndarray:
    """``omega = I^{-1} sum r x U dV``: shape (1,) in 2D, (3,) in 3D (rad/s).

    In 3D ``I^{-1}`` is the pseudo-inverse when ``I`` is singular (collinear points).
    """
    L = (cross(r, U) * dV if r.shape[1] == 2 else cross(r, U) * dV[:, None]).sum(axis=0)
    if r.shape[1] == 2:
        return np.array([L / inertia_value])
    # Least squares (minimum norm): a body whose points are collinear (a 3D eel one
    # lattice point thick) has a singular inertia tensor; rotation about its axis is then
    # neither measurable nor needed (our choice), and it is set to zero.
    return np.linalg.lstsq(inertia_value, L, rcond=1e-12)[0]


def rotation_matrix(angle) -> np.ndarray:
    """2D rotation by ``angle`` (rad), shape (2, 2)."""
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s], [s, c]])


def rodrigues(omega_dt: np.ndarray) -> np.ndarray:
    """3D rotation matrix ``exp([omega_dt]_x)`` for a rotation vector (rad), shape (3, 3)."""
    th = float(np.linalg.norm(omega_dt))
    if th == 0.0:
        return np.eye(3)
    k = omega_dt / th
    K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + np.sin(th) * K + (1.0 - np.cos(th)) * (K @ K)


def disc_lattice(centre, radius: float, h: float) -> tuple[np.ndarray, np.ndarray]:
    """Points of the square lattice of spacing ``h`` inside a disc; volumes ``h^2``.

    The lattice is centred on ``centre`` (shape (2,), m), so the point set is
    symmetric and its centre of mass is ``centre``.
    """
    m = int(np.ceil(radius / h)) + 1
    k = np.arange(-m, m + 1) * h
    gx, gy = np.meshgrid(k, k, indexing="ij")
    inside = gx**2 + gy**2 <= radius**2 * (1.0 + 1e-12)
    X = np.stack([gx[inside], gy[inside]], axis=1) + np.asarray(centre, dtype=float)
    return X, np.full(X.shape[0], h * h)


def ball_lattice(centre, radius: float, h: float) -> tuple[np.ndarray, np.ndarray]:
    """Points of the cubic lattice of spacing ``h`` inside a ball; volumes ``h^3``."""
    m = int(np.ceil(radius / h)) + 1
    k = np.arange(-m, m + 1) * h
    gx, gy, gz = np.meshgrid(k, k, k, indexing="ij")
    inside = gx**2 + gy**2 + gz**2 <= radius**2 * (1.0 + 1e-12)
    X = np.stack([gx[inside], gy[inside], gz[inside]], axis=1) + np.asarray(centre, dtype=float)
    return X, np.full(X.shape[0], h**3)
