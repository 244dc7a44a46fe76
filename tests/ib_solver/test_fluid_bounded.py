"""Non-periodic boundaries (walls, slip walls, inflow/outflow) with the multigrid projection."""

import numpy as np
import pytest

from ib_solver.fluid.navier_stokes import INSSolver
from ib_solver.mesh import uniform_level

from .helpers import advance, project, stable_dt


def poiseuille_error(ny, dim, steps=250, dt=0.02):
    """Body-force-driven flow between walls y = 0, 1, periodic x (and z): steady
    u = f y (1 - y) / (2 mu)."""
    h = 1.0 / ny
    n = (4, ny) if dim == 2 else (4, ny, 4)
    g = uniform_level(n, (0.0,) * dim, (4 * h, 1.0) + ((4 * h,) if dim == 3 else ()),
             ("periodic", "wall") + (("periodic",) if dim == 3 else ()))
    mu, fx = 1.0, 8.0
    s = INSSolver(g, 1.0, mu)
    u = g.zeros_velocity()
    p = g.zeros_cell()
    f = g.zeros_velocity()
    f[0][...] = fx
    for _ in range(steps):
        u, p = advance(s, u, p, dt, force=f)
    y = g.face_coords(0, 1)
    ex = fx / (2 * mu) * y * (1 - y)
    ex = ex[None, :, None] if dim == 3 else ex[None, :]
    others = max(float(np.max(np.abs(u[d]))) for d in range(1, dim))
    return float(np.max(np.abs(u[0] - ex))), others, float(np.max(np.abs(s.divergence(u))))


@pytest.mark.parametrize("dim", [2, 3])
def test_channel_converges_to_poiseuille_second_order(dim):
    res = [poiseuille_error(ny, dim) for ny in (8, 16)]
    e = [r[0] for r in res]
    assert abs(np.log2(e[0] / e[1]) - 2.0) < 0.05, e
    assert e[1] < 5e-3
    assert all(r[1] < 1e-10 and r[2] < 1e-10 for r in res)


def test_uniform_inflow_outflow_with_slip_walls_is_steady():
    g = uniform_level((32, 8), (0.0, 0.0), (4.0, 1.0), ("inflow-outflow", "slip"), inflow=1.5)
    s = INSSolver(g, 1.0, 0.01)
    u = g.zeros_velocity()
    u[0][...] = 1.5
    p = g.zeros_cell()
    for _ in range(20):
        u, p = advance(s, u, p, stable_dt(s, u))
    assert np.max(np.abs(u[0] - 1.5)) < 1e-10
    assert np.max(np.abs(u[1])) < 1e-10
    assert np.max(np.abs(p)) < 1e-8


def test_impulsive_inflow_3d_mass_conserving():
    """Start from rest with inflow U through x, slip y, wall z: the projection sets the flux."""
    g = uniform_level((16, 8, 8), (0.0,) * 3, (2.0, 1.0, 1.0), ("inflow-outflow", "slip", "wall"),
             inflow=1.0)
    s = INSSolver(g, 1.0, 0.05)
    u = g.zeros_velocity()
    p = g.zeros_cell()
    for _ in range(5):
        u, p = advance(s, u, p, 0.02)
    assert np.max(np.abs(s.divergence(u))) < 1e-9
    flux = u[0].sum(axis=(1, 2)) * g.dx**2  # volume flux through every x-face plane
    np.testing.assert_allclose(flux, 1.0, rtol=1e-9)
    assert np.max(np.abs(u[2][:, :, [0, -1]])) == 0.0  # no penetration at the z walls


def test_projection_bounded_divergence_free_keeps_wall_flux():
    rng = np.random.default_rng(7)
    g = uniform_level((16, 12), (0.0, 0.0), (4.0 / 3.0, 1.0), ("periodic", "wall"))
    s = INSSolver(g, 1.0, 0.1)
    u = [rng.standard_normal(g.face_shape(d)) for d in range(2)]
    u[1][:, [0, -1]] = 0.0
    w, phi = project(s, u)
    assert np.max(np.abs(s.divergence(w))) < 1e-9 * np.max(np.abs(s.divergence(u)))
    assert np.array_equal(w[1][:, [0, -1]], u[1][:, [0, -1]])
    w2, _ = project(s, w)
    assert max(np.max(np.abs(w2[d] - w[d])) for d in range(2)) < 1e-9


def test_wall_bounded_time_order():
    """Start-up of a forced channel flow plus a decaying perturbation: dt halved on a fixed
    grid, successive differences shrink by ~4 (second order of the projection scheme)."""
    g = uniform_level((16, 16), (0.0, 0.0), (1.0, 1.0), ("periodic", "wall"))
    res = []
    for dt in (0.02, 0.01, 0.005):
        s = INSSolver(g, 1.0, 0.05)
        X, Y = g.face_mesh(0)
        u = g.zeros_velocity()
        u[0][...] = np.sin(np.pi * Y) * (1 + 0.5 * np.cos(2 * np.pi * X))
        u, _ = project(s, u)
        p = g.zeros_cell()
        f = g.zeros_velocity()
        f[0][...] = 1.0
        for _ in range(int(round(0.4 / dt))):
            u, p = advance(s, u, p, dt, force=f)
        res.append(u)
    d = [max(float(np.max(np.abs(res[i][k] - res[i + 1][k]))) for k in range(2))
         for i in range(2)]
    assert np.log2(d[0] / d[1]) > 1.8, d


@pytest.mark.slow
def test_developing_channel_reaches_poiseuille():
    """Uniform inflow between no-slip walls develops into Poiseuille flow (u_max = 1.5 U) and
    the pressure gradient -12 mu U / H^2 (slow: ~3000 steps)."""
    mu, U = 0.05, 1.0
    g = uniform_level((64, 16), (0.0, 0.0), (4.0, 1.0), ("inflow-outflow", "wall"), inflow=U)
    s = INSSolver(g, 1.0, mu)
    u = g.zeros_velocity()
    u[0][...] = U
    p = g.zeros_cell()
    for _ in range(3000):
        u, p = advance(s, u, p, stable_dt(s, u))
    y = g.face_coords(0, 1)
    ex = 6 * U * y * (1 - y)
    assert np.max(np.abs(u[0][-1] - ex)) < 0.01
    dpdx = np.polyfit(g.cell_centres(0)[40:60], p[40:60, 8], 1)[0]
    assert dpdx == pytest.approx(-12 * mu * U, rel=0.02)


def test_restart_bit_for_bit_bounded():
    g = uniform_level((16, 8), (0.0, 0.0), (2.0, 1.0), ("inflow-outflow", "wall"), inflow=1.0)
    u = g.zeros_velocity()
    u[0][...] = 1.0
    p = g.zeros_cell()
    a = INSSolver(g, 1.0, 0.02)
    for _ in range(3):
        u, p = advance(a, u, p, 0.03)
    state = {k: (v.copy() if isinstance(v, np.ndarray) else v) for k, v in a.state_dict().items()}
    ua, pa = u, p
    for _ in range(3):
        ua, pa = advance(a, ua, pa, 0.025)
    b = INSSolver(g, 1.0, 0.02).from_state_dict(state)
    ub, pb = u, p
    for _ in range(3):
        ub, pb = advance(b, ub, pb, 0.025)
    assert all(np.array_equal(ua[d], ub[d]) for d in range(2))
    assert np.array_equal(pa, pb)


def slip_channel_error(ny):
    """Slip walls y = 0, 1, periodic x, force f = cos(pi y): steady u = cos(pi y)/(mu pi^2)."""
    h = 1.0 / ny
    g = uniform_level((4, ny), (0.0, 0.0), (4 * h, 1.0), ("periodic", "slip"))
    mu = 1.0
    s = INSSolver(g, 1.0, mu)
    u = g.zeros_velocity()
    p = g.zeros_cell()
    f = g.zeros_velocity()
    y = g.face_coords(0, 1)
    f[0][...] = np.cos(np.pi * y)[None, :]
    for _ in range(250):
        u, p = advance(s, u, p, 0.02, force=f)
    return float(np.max(np.abs(u[0] - np.cos(np.pi * y)[None, :] / (mu * np.pi**2))))


def test_slip_channel_second_order():
    e = [slip_channel_error(ny) for ny in (8, 16)]
    assert abs(np.log2(e[0] / e[1]) - 2.0) < 0.1, e


def test_parabolic_inflow_profile_has_the_mean_speed_and_zero_wall_values():
    g = uniform_level((8, 16), (0.0, -1.0), (1.0, 1.0), ("inflow-outflow", "wall"), inflow=0.2,
             inflow_profile="parabolic")
    u = g.domain.inflow_values()
    y = g.cell_centres(1)
    np.testing.assert_allclose(u, 0.2 * 6 * ((y + 1) / 2) * (1 - (y + 1) / 2), rtol=1e-14)
    assert g.domain.inflow_peak == pytest.approx(0.3)
    assert g.domain.inflow_values(g.n, start=(0, -3), count=(8, 16 + 6)).shape == (16 + 6,)
    g3 = uniform_level((8, 8, 4), (0.0,) * 3, (1.0, 1.0, 0.5), ("inflow-outflow", "wall", "wall"),
              inflow=1.0, inflow_profile="parabolic")
    v = g3.domain.inflow_values()
    assert v.shape == (8, 4) and g3.domain.inflow_peak == pytest.approx(2.25)
    # pointwise values at the cell centres: their mean is the midpoint rule, 1 + h^2/2 per axis
    assert v.mean() == pytest.approx((1 + 1 / 128) * (1 + 1 / 32), rel=1e-14)


@pytest.mark.parametrize("ny", [8, 16])
def test_parabolic_inflow_between_walls_stays_poiseuille(ny):
    """Started from the parabolic inflow profile everywhere, the channel stays in Poiseuille
    flow: outflow flux = inflow flux, u within O(h^2) of the profile, dp/dx = -12 mu U / H^2."""
    mu, U = 0.05, 1.0
    g = uniform_level((4 * ny, ny), (0.0, 0.0), (4.0, 1.0), ("inflow-outflow", "wall"), inflow=U,
             inflow_profile="parabolic")
    s = INSSolver(g, 1.0, mu)
    u = g.zeros_velocity()
    u[0][...] = g.domain.inflow_values()[None, :]
    p = g.zeros_cell()
    for _ in range(200):
        u, p = advance(s, u, p, 0.5 * stable_dt(s, u))
    h = g.dx
    assert u[0][-1].sum() * h == pytest.approx(u[0][0].sum() * h, rel=1e-10)
    y = g.face_coords(0, 1)
    err = np.max(np.abs(u[0] - 6 * U * y * (1 - y)))
    assert err < 2.0 * h * h, err
    assert np.max(np.abs(u[1])) < 2.0 * h * h
    mid = slice(ny, 3 * ny)
    dpdx = np.polyfit(g.cell_centres(0)[mid], p[mid, ny // 2], 1)[0]
    assert dpdx == pytest.approx(-12 * mu * U, rel=4.0 * h * h)
