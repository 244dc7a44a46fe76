"""Navier–Stokes solver on periodic grids: Taylor–Green decay (order in space and time),
discrete divergence, projection, restart state and diagnostics."""

import numpy as np
import pytest

from ib_solver.fluid.navier_stokes import INSSolver
from ib_solver.fluid.operators import curl_cell_reference
from ib_solver.mesh import uniform_level
from undulate_shared.validation import ParameterError

from .helpers import advance, project, stable_dt

L = 2.0 * np.pi


def tg2d(g, t, nu):
    X, Y = g.face_mesh(0)
    X1, Y1 = g.face_mesh(1)
    f = np.exp(-2.0 * nu * t)
    return [np.sin(X) * np.cos(Y) * f, -np.cos(X1) * np.sin(Y1) * f]


def tg3d(g, t, nu):
    """3-D Taylor–Green field (exact only at t = 0; used for kinematics and time order)."""
    X, Y, Z = g.face_mesh(0)
    X1, Y1, Z1 = g.face_mesh(1)
    f = np.exp(-3.0 * nu * t)
    return [np.sin(X) * np.cos(Y) * np.cos(Z) * f,
            -np.cos(X1) * np.sin(Y1) * np.cos(Z1) * f,
            np.zeros(g.face_shape(2))]


def abc3d(g, t, nu, A=1.0, B=0.7, C=0.5):
    """Arnold–Beltrami–Childress flow: curl u = u, an exact NS solution decaying as e^{-nu t}."""
    f = np.exp(-nu * t)
    X, Y, Z = g.face_mesh(0)
    u = (A * np.sin(Z) + C * np.cos(Y)) * f
    X, Y, Z = g.face_mesh(1)
    v = (B * np.sin(X) + A * np.cos(Z)) * f
    X, Y, Z = g.face_mesh(2)
    w = (C * np.sin(Y) + B * np.cos(X)) * f
    return [u, v, w]


def run_exact(n, dim, scheme, nu, T, cfl, umax=1.0):
    """Run the exact solution (2-D Taylor–Green / 3-D ABC) to T; dt = T / ceil(T/(cfl h/umax))."""
    g = uniform_level((n,) * dim, (0.0,) * dim, (L,) * dim, ("periodic",) * dim)
    exact = tg2d if dim == 2 else abc3d
    s = INSSolver(g, 1.0, nu, advection=scheme)
    u = exact(g, 0.0, nu)
    p = g.zeros_cell()
    nst = int(np.ceil(T / (cfl * g.dx / umax)))
    dt = T / nst
    for _ in range(nst):
        u, p = advance(s, u, p, dt)
    ue = exact(g, T, nu)
    err = max(float(np.max(np.abs(u[d] - ue[d]))) for d in range(dim))
    return err, float(np.max(np.abs(s.divergence(u)))), u


@pytest.mark.parametrize("scheme, nu", [("centered", 0.05), ("upwind3", 1.0), ("koren", 1.0)])
def test_taylor_green_2d_second_order_space_time(scheme, nu):
    """dt proportional to h (CFL 0.3): max error vs the exact decaying vortex is O(h^2)."""
    e = [run_exact(n, 2, scheme, nu, 1.0, 0.3)[0] for n in (32, 64)]
    order = np.log2(e[0] / e[1])
    assert e[1] < 1e-3
    assert order > 1.9, (e, order)


def test_upwind_dissipation_is_third_order_2d():
    """The upwind3 solution differs from the centred one by O(h^3) (its dissipation), so at
    small viscosity its error tends to the centred O(h^2) error; pre-asymptotically the two
    partly cancel, which is why the upwind TG test above uses nu = 1."""
    d = []
    for n in (32, 64):
        a = run_exact(n, 2, "upwind3", 0.05, 0.5, 0.3)[2]
        b = run_exact(n, 2, "centered", 0.05, 0.5, 0.3)[2]
        d.append(max(float(np.max(np.abs(a[k] - b[k]))) for k in range(2)))
    assert np.log2(d[0] / d[1]) > 2.8, d


def test_abc_flow_3d_second_order_space_time():
    res = [run_exact(n, 3, "centered", 0.1, 0.5, 0.3, umax=2.2) for n in (16, 32)]
    e = [r[0] for r in res]
    order = np.log2(e[0] / e[1])
    assert order > 1.9, (e, order)
    assert res[1][1] < 1e-11  # divergence-free to round-off


def test_abc_flow_3d_upwind_converges():
    res = [run_exact(n, 3, "upwind3", 0.1, 0.5, 0.3, umax=2.2) for n in (16, 32)]
    e = [r[0] for r in res]
    assert e[1] < 2e-4 and np.log2(e[0] / e[1]) > 1.9, e


@pytest.mark.parametrize("dim", [2, 3])
def test_time_order_fixed_grid(dim):
    """Fixed grid, dt halved: successive differences shrink by 4 (AB2/CN second order)."""
    n = 32 if dim == 2 else 12
    g = uniform_level((n,) * dim, (0.0,) * dim, (L,) * dim, ("periodic",) * dim)
    T, nu = 0.8, 0.05
    res = []
    for dt in (0.1, 0.05, 0.025, 0.0125):
        s = INSSolver(g, 1.0, nu, advection="upwind3")
        u = tg2d(g, 0, nu) if dim == 2 else tg3d(g, 0, nu)
        # a shear perturbation makes the flow genuinely unsteady and nonlinear
        u[0] = u[0] + 0.3 * np.sin(g.face_mesh(0)[1])
        u[1] = u[1] + 0.2 * np.sin(g.face_mesh(1)[0])
        p = g.zeros_cell()
        for _ in range(int(round(T / dt))):
            u, p = advance(s, u, p, dt)
        res.append(u)
    diffs = [max(float(np.max(np.abs(res[i][d] - res[i + 1][d]))) for d in range(dim))
             for i in range(3)]
    order = np.log2(diffs[1] / diffs[2])
    assert order > 1.85, (diffs, order)


def test_projection_divergence_free_and_idempotent():
    rng = np.random.default_rng(1)
    for dim in (2, 3):
        n = (16, 8, 8)[:dim] if dim == 3 else (16, 8)
        g = uniform_level(n, (0.0,) * dim, tuple(m * 0.1 for m in n), ("periodic",) * dim)
        s = INSSolver(g, 1000.0, 1e-3)
        u = [rng.standard_normal(g.face_shape(d)) for d in range(dim)]
        assert np.max(np.abs(s.divergence(u))) > 1.0
        w, phi = project(s, u)
        assert np.max(np.abs(s.divergence(w))) < 1e-10
        w2, _ = project(s, w)
        assert max(np.max(np.abs(w2[d] - w[d])) for d in range(dim)) < 1e-12
        # u - w is a discrete gradient of phi
        gx = (phi - np.roll(phi, 1, axis=0)) / g.dx
        assert np.max(np.abs(u[0] - w[0] - gx)) < 1e-10


def test_restart_bit_for_bit():
    g = uniform_level((16, 16), (0.0, 0.0), (L, L), ("periodic", "periodic"))
    u = tg2d(g, 0.0, 0.01)
    u[0] = u[0] + 0.2 * np.cos(g.face_mesh(0)[1])
    p = g.zeros_cell()
    a = INSSolver(g, 1.0, 0.01)
    for _ in range(3):
        u, p = advance(a, u, p, 0.05)
    state = a.state_dict()
    ua, pa = u, p
    for _ in range(3):
        ua, pa = advance(a, ua, pa, 0.04)
    b = INSSolver(g, 1.0, 0.01).from_state_dict(state)
    ub, pb = u, p
    for _ in range(3):
        ub, pb = advance(b, ub, pb, 0.04)
    assert all(np.array_equal(ua[d], ub[d]) for d in range(2))
    assert np.array_equal(pa, pb)
    # without the history the result differs (the state matters)
    c = INSSolver(g, 1.0, 0.01)
    uc, pc = advance(c, u, p, 0.04)
    assert not np.array_equal(uc[0], advance(INSSolver(g, 1.0, 0.01).from_state_dict(state),
                                             u, p, 0.04)[0][0])


def test_diagnostics_taylor_green():
    nu = 0.0
    n = 64
    g = uniform_level((n, n), (0.0, 0.0), (L, L), ("periodic", "periodic"))
    s = INSSolver(g, 2.0, nu)
    u = tg2d(g, 0.0, nu)
    # exact: KE = rho/2 * int(sin^2 cos^2 + cos^2 sin^2) = rho/2 * 2 * pi^2 = 2 pi^2 (rho = 2)
    assert s.kinetic_energy(u) == pytest.approx(2.0 * np.pi**2, rel=1e-12)
    w = s.vorticity(u)
    Xc, Yc = g.cell_mesh()
    wex = 2.0 * np.sin(Xc) * np.sin(Yc)  # dv/dx - du/dy
    assert np.max(np.abs(w - wex)) < 3.0 * (g.dx**2)
    # enstrophy 1/2 int w^2 = 1/2 * 4 * pi^2 = 2 pi^2
    assert s.enstrophy(u) == pytest.approx(2.0 * np.pi**2, rel=1e-2)
    assert stable_dt(s, u) == pytest.approx(0.3 * g.dx / 2.0, rel=3e-3)


def test_vorticity_3d_and_stable_dt_viscous():
    n = 16
    g = uniform_level((n,) * 3, (0.0,) * 3, (L,) * 3, ("periodic",) * 3)
    s = INSSolver(g, 1.0, 10.0)
    u = tg3d(g, 0.0, 0.0)
    wx, wy, wz = s.vorticity(u)
    X, Y, Z = g.cell_mesh()
    # curl of TG3D: wx = -cos x sin y sin z, wy = -sin x cos y sin z, wz = 2 sin x sin y cos z
    tol = 3.0 * g.dx**2
    assert np.max(np.abs(wx + np.cos(X) * np.sin(Y) * np.sin(Z))) < tol
    assert np.max(np.abs(wy + np.sin(X) * np.cos(Y) * np.sin(Z))) < tol
    assert np.max(np.abs(wz - 2 * np.sin(X) * np.sin(Y) * np.cos(Z))) < tol
    assert stable_dt(s, u) == pytest.approx(g.dx**2 / 60.0, rel=1e-12)


@pytest.mark.parametrize("kw, name", [({"mu": -1.0}, "mu"), ({"rho": 0.0}, "rho"),
                                      ({"cfl": 1.5}, "cfl"), ({"advection": "weno9"}, "advection"),
                                      ({"viscous_number": 0.0}, "viscous_number")])
def test_solver_rejects_bad_parameters(kw, name):
    g = uniform_level((8, 8), (0.0, 0.0), (1.0, 1.0), ("periodic", "periodic"))
    args = {"rho": 1.0, "mu": 0.1} | kw
    with pytest.raises(ParameterError, match=name):
        INSSolver(g, **args)


def test_advance_rejects_bad_shapes_and_dt():
    g = uniform_level((8, 8), (0.0, 0.0), (1.0, 1.0), ("periodic", "periodic"))
    s = INSSolver(g, 1.0, 0.1)
    u = g.zeros_velocity()
    with pytest.raises(ParameterError, match="dt"):
        advance(s, u, g.zeros_cell(), -1.0)
    with pytest.raises(ParameterError, match=r"u\[1\]"):
        advance(s, [u[0], np.zeros((8, 9))], g.zeros_cell(), 0.1)
    with pytest.raises(ParameterError, match="force"):
        advance(s, u, g.zeros_cell(), 0.1, force=[u[0]])


def test_unstable_step_raises_naming_step_and_location():
    g = uniform_level((16, 16), (0.0, 0.0), (1.0, 1.0), ("periodic", "periodic"))
    s = INSSolver(g, 1.0, 0.0, advection="centered")
    u = g.zeros_velocity()
    u[0][3, 5] = np.inf
    with pytest.raises(FloatingPointError, match=r"step 1 .*non-finite u\["):
        advance(s, u, g.zeros_cell(), 0.01)


def shear_layer_run(scheme, n=64, steps=150):
    """Thin double shear layer (Minion & Brown 1997, rho = 80, delta = 0.05) at
    Re = U L / nu = 5600 on a coarse grid: the classic test for spurious grid-scale vortices."""
    g = uniform_level((n, n), (0.0, 0.0), (1.0, 1.0), ("periodic", "periodic"))
    s = INSSolver(g, 1.0, 1.0 / 5600.0, advection=scheme)
    X, Y = g.face_mesh(0)
    u0 = np.where(Y <= 0.5, np.tanh(80 * (Y - 0.25)), np.tanh(80 * (0.75 - Y)))
    X1, _ = g.face_mesh(1)
    u, _ = project(s, [u0, 0.05 * np.sin(2 * np.pi * X1)])
    p = g.zeros_cell()
    ke0 = s.kinetic_energy(u)
    ke_max = ke0
    for _ in range(steps):
        u, p = advance(s, u, p, stable_dt(s, u))
        ke_max = max(ke_max, s.kinetic_energy(u))
    # grid-scale (odd-even) content of the vorticity: energy in the top quarter of wavenumbers
    w = s.vorticity(u)
    W = np.abs(np.fft.rfft2(w)) ** 2
    k = np.abs(np.fft.fftfreq(n) * n)[:, None]
    kk = np.maximum(k, np.arange(W.shape[1])[None, :])
    frac = float(W[kk >= 3 * n // 8].sum() / W.sum())
    return ke0, ke_max, frac


def test_high_reynolds_shear_layer_no_energy_growth_no_grid_scale_noise():
    ke0, ke_max, frac = shear_layer_run("koren")
    assert ke_max <= ke0 * (1 + 1e-12)  # dissipative: kinetic energy never grows
    assert frac < 1e-3
    # the non-dissipative centred scheme fails the grid-scale criterion (test discriminates)
    assert shear_layer_run("centered")[2] > 5 * frac


def test_pressure_on_demand_is_bit_identical():
    """``pressure=False`` skips the pressure transform; reading ``pressure`` gives the same
    array, and reading it again the same again."""
    g = uniform_level((32, 24), (0.0, 0.0), (L, 0.75 * L), ("periodic", "periodic"))
    a, b = INSSolver(g, 1.0, 0.02), INSSolver(g, 1.0, 0.02)
    u = tg2d(g, 0.0, 0.02)
    ua, pa = [c.copy() for c in u], g.zeros_cell()
    ub = [c.copy() for c in u]
    for _ in range(3):
        ua, pa = advance(a, ua, pa, 0.03)
        ub, pb = advance(b, ub, None, 0.03, pressure=False)
        assert pb is None
    for d in range(2):
        assert np.array_equal(ua[d], ub[d])
    assert np.abs(pa).max() > 0
    assert np.array_equal(pa, b.pressure)
    assert np.array_equal(pa, b.pressure)  # transformed once, kept


@pytest.mark.parametrize("dim, bc", [(2, ["periodic", "periodic"]), (3, ["periodic"] * 3),
                                     (2, ["inflow-outflow", "wall"]),
                                     (3, ["periodic", "wall", "slip"])])
def test_vorticity_kernels_match_a_numpy_transcription_and_enstrophy_sums_them(dim, bc):
    """vorticity() (Numba kernels) bit-for-bit against NumPy slicing of the padded field
    (operators.curl_cell_reference)
    (wall ghosts included); enstrophy() = 1/2 sum |w|^2 dV; kinetic_energy() against
    np.sum with the boundary faces weighted 1/2."""
    from .helpers import padded

    rng = np.random.default_rng(3)
    n = (16, 12) if dim == 2 else (10, 8, 6)
    kw = {"inflow": 0.7} if bc[0] == "inflow-outflow" else {}
    g = uniform_level(n, [0.0] * dim, [m / 8.0 for m in n], bc, **kw)
    s = INSSolver(g, 1.3, 0.01)
    u = [rng.standard_normal(g.face_shape(d)) for d in range(dim)]
    for d in range(dim):  # prescribed boundary faces at their values (the ghost fill's)
        if bc[d] != "periodic":
            idx = [slice(None)] * dim
            idx[d] = 0
            u[d][tuple(idx)] = 0.7 if bc[d] == "inflow-outflow" else 0.0
            if bc[d] != "inflow-outflow":
                idx[d] = -1
                u[d][tuple(idx)] = 0.0
    up = padded(g, u)
    pairs = [(0, 1)] if dim == 2 else [(1, 2), (2, 0), (0, 1)]
    ref = [curl_cell_reference(up, a, b, n, g.dx) for a, b in pairs]
    w = s.vorticity(u)
    w = [w] if dim == 2 else list(w)
    for c, r in zip(w, ref, strict=True):
        assert c.shape == tuple(n)
        assert np.array_equal(c, r)
    ens = 0.5 * sum(float(np.sum(c**2)) for c in ref) * g.cell_volume
    assert s.enstrophy(u) == pytest.approx(ens, rel=1e-13)
    e = 0.0
    for d in range(dim):
        wgt = np.ones(g.face_shape(d))
        if bc[d] != "periodic":
            idx = [slice(None)] * dim
            idx[d] = 0
            wgt[tuple(idx)] = 0.5
            idx[d] = -1
            wgt[tuple(idx)] = 0.5
        e += float(np.sum(wgt * u[d] ** 2))
    assert s.kinetic_energy(u) == pytest.approx(0.5 * 1.3 * e * g.cell_volume, rel=1e-13)
