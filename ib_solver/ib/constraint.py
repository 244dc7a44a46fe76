"""Rigidity-constraint algebra of the constraint-based immersed body method.

Following IBAMR's ``ConstraintIBMethod`` (Shirgaonkar, MacIver & Patankar
2009, JCP 228:2366, Sec. 3; Bhalla, Bale, Griffith & Patankar 2013, JCP
250:446, Sec. 3.2, eqs. 29-35): given the velocity ``U*`` interpolated from
the unconstrained fluid solution at the body's midpoint positions ``X``,

1. centre ``X_c = sum X dV / sum dV`` and ``r = X - X_c``; inertia ``I``
   (:mod:`ib_solver.ib.lagrangian`);
2. the rigid translational and rotational velocities carried by the fluid,
   ``V = sum U* dV / sum dV`` and ``omega = I^{-1} sum r x U* dV``
   (conservation of linear and angular momentum; the body density equals the
   fluid density, so ``rho`` cancels);
3. every locked degree of freedom takes its prescribed value instead (our
   choice for mixed locking in 3D, as in IBAMR: the free components keep their
   momentum-derived value, not a re-solved constrained one);
4. the prescribed deformation velocity ``U_k`` is made momentum-free:
   ``U_k <- U_k - sum U_k dV / sum dV`` and then
   ``U_k <- U_k - (I^{-1} sum r x U_k dV) x r`` (eqs. 33-34, with the current
   centre and inertia);
5. target velocity ``U_b = V + omega x r + U_k`` and the correction
   ``dU = U_b - U*``, which the integrator spreads to the grid
   (``u^{n+1} = u* + S[dU]``).

With every rigid DOF free, ``sum dU dV = 0`` and ``sum r x dU dV = 0`` exactly
(up to round-off): the constraint exerts no net force or torque.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ib_solver.ib.lagrangian import angular_velocity, centre_of_mass, inertia, omega_cross


@dataclass(frozen=True)
class ConstraintResult:
    """Output of :func:`solve_constraint`.

    Attributes
    ----------
    V : (dim,) rigid translational velocity used in the target (m/s).
    omega : (1,) in 2D or (3,) in 3D, rigid angular velocity (rad/s).
    U_b : (n, dim) target body velocity (m/s).
    dU : (n, dim) correction ``U_b - U*`` (m/s).
    U_def : (n, dim) momentum-free deformation velocity (m/s).
    centre : (dim,) centre of mass (m).
    inertia : float (2D) or (3, 3) (3D), volume-weighted inertia (m^(dim+2)).
    """

    V: np.ndarray
    omega: np.ndarray
    U_b: np.ndarray
    dU: np.ndarray
    U_def: np.ndarray
    centre: np.ndarray
    inertia: object


def remove_rigid_momentum(r: np.ndarray, U: np.ndarray, dV: np.ndarray, I) -> np.ndarray:
    """Return ``U`` minus its mean and minus the rigid rotation with its angular momentum."""
    U = U - (U * dV[:, None]).sum(axis=0) / dV.sum()
    w = angular_velocity(r, U, dV, I)
    return U - omega_cross(w, r)


def solve_constraint(
    X: np.ndarray,
    dV: np.ndarray,
    U_star: np.ndarray,
    U_def: np.ndarray | None = None,
    free_translation=None,
    free_rotation=None,
    V_prescribed=None,
    omega_prescribed=None,
) -> ConstraintResult:
    """Rigid projection of ``U*`` plus the momentum-free deformation velocity.

    Parameters
    ----------
    X : (n, dim) point positions at the midpoint ``t^{n+1/2}`` (m).
    dV : (n,) point volumes (m^dim).
    U_star : (n, dim) interpolated unconstrained velocity (m/s).
    U_def : (n, dim) prescribed deformation velocity in the lab frame (m/s), or None.
    free_translation : (dim,) bools, True where the translational DOF is free
        (default all free).
    free_rotation : (1,) (2D) or (3,) (3D) bools, True where free (default all free).
    V_prescribed, omega_prescribed : values of the locked DOFs (m/s, rad/s).
    """
    n, dim = X.shape
    nrot = 1 if dim == 2 else 3
    ft = np.ones(dim, bool) if free_translation is None else np.asarray(free_translation, bool)
    fr = np.ones(nrot, bool) if free_rotation is None else np.asarray(free_rotation, bool)
    Vp = np.zeros(dim) if V_prescribed is None else np.asarray(V_prescribed, float)
    Wp = np.zeros(nrot) if omega_prescribed is None else np.asarray(omega_prescribed, float)

    xc = centre_of_mass(X, dV)
    r = X - xc
    I = inertia(r, dV)
    V = (U_star * dV[:, None]).sum(axis=0) / dV.sum()
    W = angular_velocity(r, U_star, dV, I)
    V = np.where(ft, V, Vp)
    W = np.where(fr, W, Wp)
    if U_def is None:
        Uk = np.zeros_like(U_star)
    else:
        Uk = remove_rigid_momentum(r, np.asarray(U_def, float), dV, I)
    U_b = V[None, :] + omega_cross(W, r) + Uk
    return ConstraintResult(V=V, omega=W, U_b=U_b, dU=U_b - U_star, U_def=Uk, centre=xc,
                            inertia=I)
