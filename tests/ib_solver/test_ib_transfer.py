"""Interpolation J and spreading S: adjointness <J u, U>_L = <u, S U>_E and exactness."""

import numpy as np
import pytest

from ib_solver.ib.transfer import Transfer
from ib_solver.mesh import uniform_level

from .helpers import plain_field


def _grid(n, L, bc, patches=None):
    return uniform_level(tuple(n), (0.0,) * len(n), tuple(L), tuple(bc), patches=patches)


CASES = [
    ((16, 12), (4.0, 3.0), ("periodic", "periodic")),
    ((16, 12), (4.0, 3.0), ("periodic", "wall")),
    ((10, 8, 6), (2.5, 2.0, 1.5), ("periodic", "periodic", "periodic")),
    ((10, 8, 6), (2.5, 2.0, 1.5), ("wall", "periodic", "slip")),
]


@pytest.mark.parametrize("n,L,bc", CASES)
@pytest.mark.parametrize("kernel", ["IB_4", "IB_3"])
def test_adjoint(n, L, bc, kernel):
    rng = np.random.default_rng(1)
    g = _grid(n, L, bc)
    T = Transfer(g, kernel)
    dim = len(n)
    npts = 57
    # Points everywhere, including next to bounded ends (stencils cut there) and
    # outside [0, L) along periodic axes (unwrapped coordinates).
    X = rng.uniform(-0.5, 1.2, size=(npts, dim)) * np.asarray(L)
    for a in range(dim):
        if bc[a] != "periodic":
            X[:, a] = rng.uniform(0.0, L[a], npts)
    dV = rng.uniform(0.5, 1.5, npts) * g.dx**dim
    u = [rng.standard_normal(g.face_shape(d)) for d in range(dim)]
    U = rng.standard_normal((npts, dim))
    Ju = T.interpolate(plain_field(g, u), X)
    SU = T.spread(U, X, dV).gather()
    lhs = float((Ju * U * dV[:, None]).sum())
    rhs = g.dx**dim * sum(float((u[d] * SU[d]).sum()) for d in range(dim))
    assert abs(lhs - rhs) <= 1e-13 * (abs(lhs) + abs(rhs) + 1.0)
    assert abs(lhs) > 1e-6  # the test is not vacuous


@pytest.mark.parametrize("kernel", ["IB_4", "IB_3"])
def test_linear_field_interpolated_exactly(kernel):
    g = _grid((16, 16), (4.0, 4.0), ("wall", "wall"))
    T = Transfer(g, kernel)
    u = []
    for d in range(2):
        o = g.face_origin(d)
        xs = [o[a] + g.dx * np.arange(g.face_shape(d)[a]) for a in range(2)]
        gx, gy = np.meshgrid(*xs, indexing="ij")
        u.append(1.0 + 2.0 * gx - 3.0 * gy if d == 0 else -0.5 + gx + gy)
    X = np.random.default_rng(2).uniform(1.0, 3.0, size=(40, 2))
    U = T.interpolate(plain_field(g, u), X)
    assert np.allclose(U[:, 0], 1.0 + 2.0 * X[:, 0] - 3.0 * X[:, 1], atol=1e-13)
    assert np.allclose(U[:, 1], -0.5 + X[:, 0] + X[:, 1], atol=1e-13)


def test_spread_conserves_total_force_periodic():
    g = _grid((12, 10, 8), (3.0, 2.5, 2.0), ("periodic",) * 3)
    T = Transfer(g, "IB_4")
    rng = np.random.default_rng(3)
    X = rng.uniform(0, 2, size=(20, 3))
    dV = np.full(20, g.dx**3)
    F = rng.standard_normal((20, 3))
    f = T.spread(F, X, dV).gather()
    for d in range(3):
        assert abs(f[d].sum() * g.dx**3 - (F[:, d] * dV).sum()) < 1e-12


@pytest.mark.parametrize("n,L,bc", CASES)
@pytest.mark.parametrize("kernel", ["IB_4", "IB_3"])
def test_patches_interpolate_and_spread_as_one_patch(n, L, bc, kernel):
    """On a level cut into patches (points on every cut and on periodic images):
    interpolation is bit for bit that of one patch, spreading equal to round-off (what lands
    on a neighbour's copy is added to its owner afterwards), and still adjoint."""
    rng = np.random.default_rng(6)
    dim = len(n)
    one, cut = _grid(n, L, bc), _grid(n, L, bc, patches=(3, 2, 2)[:dim])
    X = rng.uniform(-0.5, 1.2, size=(80, dim)) * np.asarray(L)
    for a in range(dim):
        if bc[a] != "periodic":
            X[:, a] = rng.uniform(0.0, L[a], 80)
    dV = np.full(80, one.dx**dim)
    u = [rng.standard_normal(one.face_shape(d)) for d in range(dim)]
    U = rng.standard_normal((80, dim))
    J1 = Transfer(one, kernel).interpolate(plain_field(one, u), X)
    Jc = Transfer(cut, kernel).interpolate(plain_field(cut, u), X)
    assert np.array_equal(J1, Jc)
    S1 = Transfer(one, kernel).spread(U, X, dV).gather()
    Sc = Transfer(cut, kernel).spread(U, X, dV).gather()
    for a, b in zip(S1, Sc, strict=True):
        np.testing.assert_allclose(b, a, rtol=0, atol=1e-13 * np.abs(a).max())
    lhs = float((Jc * U * dV[:, None]).sum())
    rhs = cut.dx**dim * sum(float((u[d] * Sc[d]).sum()) for d in range(dim))
    assert abs(lhs - rhs) <= 1e-13 * (abs(lhs) + abs(rhs) + 1.0)
