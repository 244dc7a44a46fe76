"""Constraint algebra: zero net force and torque of the correction for a deforming free body."""

import numpy as np
import pytest

from ib_solver.ib.constraint import solve_constraint
from ib_solver.ib.lagrangian import cross, omega_cross


def _body(dim, n=300, seed=0):
    rng = np.random.default_rng(seed)
    # An elongated, off-origin, non-uniformly weighted point cloud (a "deforming eel" stand-in).
    X = rng.standard_normal((n, dim)) * np.array([1.0, 0.2, 0.1][:dim]) + np.array([3.0, -1.0, 0.5][:dim])
    dV = rng.uniform(0.2, 1.0, n) * 1e-3
    return rng, X, dV


@pytest.mark.parametrize("dim", [2, 3])
def test_net_force_and_torque_vanish_all_dofs_free(dim):
    rng, X, dV = _body(dim)
    U_star = rng.standard_normal(X.shape)
    # Deformation with large net momentum and rotation, which must be removed.
    U_def = rng.standard_normal(X.shape) + 5.0
    res = solve_constraint(X, dV, U_star, U_def)
    r = X - res.centre
    F = (res.dU * dV[:, None]).sum(axis=0)
    T = (cross(r, res.dU) * (dV if dim == 2 else dV[:, None])).sum(axis=0)
    scale = float(np.abs(res.dU).max() * dV.sum())
    assert np.all(np.abs(F) < 1e-14 * scale * 10)
    assert np.all(np.abs(T) < 1e-14 * scale * 10)
    # The deformation velocity carries no momentum after removal.
    assert np.all(np.abs((res.U_def * dV[:, None]).sum(axis=0)) < 1e-13 * scale)
    Lk = (cross(r, res.U_def) * (dV if dim == 2 else dV[:, None])).sum(axis=0)
    assert np.all(np.abs(Lk) < 1e-13 * scale)
    # And the residual is not trivially zero: the correction is O(1).
    assert np.abs(res.dU).max() > 0.1


@pytest.mark.parametrize("dim", [2, 3])
def test_rigid_velocity_field_is_reproduced(dim):
    rng, X, dV = _body(dim, seed=1)
    V = rng.standard_normal(dim)
    W = rng.standard_normal(1 if dim == 2 else 3)
    xc = (X * dV[:, None]).sum(0) / dV.sum()
    U_star = V + omega_cross(W, X - xc)
    res = solve_constraint(X, dV, U_star)
    assert np.allclose(res.V, V, atol=1e-13)
    assert np.allclose(res.omega, W, atol=1e-12)
    assert np.abs(res.dU).max() < 1e-12


def test_locked_dofs_take_prescribed_values():
    rng, X, dV = _body(2, seed=2)
    U_star = rng.standard_normal(X.shape)
    res = solve_constraint(X, dV, U_star, free_translation=[False, True], free_rotation=[False],
                           V_prescribed=[0.7, 99.0], omega_prescribed=[0.25])
    assert res.V[0] == 0.7
    assert res.V[1] == pytest.approx((U_star[:, 1] * dV).sum() / dV.sum())
    assert res.omega[0] == 0.25
