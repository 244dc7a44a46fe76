import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from kinematics.backbone import backbone, integrate_fine, midline, quadrature_weights
from kinematics.curvature_law import CurvatureLaw
from kinematics.gaits import GAITS
from undulate_shared.validation import ParameterError

from .helpers import ConstantCurvature

G0 = CurvatureLaw(GAITS["G0"])


def ode_reference(law, t, s_eval):
    """Independent reference: the backbone ODEs in s integrated by DOP853 at rtol 1e-12."""

    def rhs(s, y):
        th, x, yy, tht, xt, yt = y
        k = float(law.kappa(s, t))
        kt = float(law.kappa_t(s, t))
        return [k, math.cos(th), math.sin(th), kt, -math.sin(th) * tht, math.cos(th) * tht]

    sol = solve_ivp(rhs, (0, law.L), [0.0] * 6, method="DOP853", t_eval=s_eval,
                    rtol=1e-12, atol=1e-13)
    return sol.y


def test_constant_curvature_is_a_circular_arc():
    k0 = 4.0
    law = ConstantCurvature(k0)
    s = np.linspace(0, 1, 33)
    m = midline(law, s, 0.0)
    np.testing.assert_allclose(m.x, np.sin(k0 * s) / k0, atol=1e-12)
    np.testing.assert_allclose(m.y, (1 - np.cos(k0 * s)) / k0, atol=1e-12)
    radius = np.hypot(m.x, m.y - 1 / k0)
    np.testing.assert_allclose(radius, 1 / k0, atol=1e-12)
    np.testing.assert_allclose(m.theta, k0 * s, atol=1e-12)
    assert np.abs(m.x_t).max() == 0 and np.abs(m.theta_t).max() == 0


def test_unit_speed():
    fine = integrate_fine(G0, np.array([5.3, 5.8]), 1024)
    h = fine.s[1] - fine.s[0]
    # fourth-order centred differences of the positions
    def d(a):
        return (a[:, :-4] - 8 * a[:, 1:-3] + 8 * a[:, 3:-1] - a[:, 4:]) / (12 * h)
    speed = np.hypot(d(fine.x), d(fine.y))
    assert np.abs(speed - 1).max() < 1e-8


def test_curvature_recovered_from_positions():
    t = 5.37
    s = np.linspace(0, 1, 2001)
    m = midline(G0, s, t)
    xs, ys = np.gradient(m.x, s, edge_order=2), np.gradient(m.y, s, edge_order=2)
    xss, yss = np.gradient(xs, s, edge_order=2), np.gradient(ys, s, edge_order=2)
    k = (xs * yss - ys * xss) / (xs**2 + ys**2) ** 1.5
    inner = slice(5, -5)
    err = np.abs(k[inner] - G0.kappa(s[inner], t)).max()
    assert err < 1e-4 * np.abs(G0.kappa(s, t)).max()


def test_backbone_convergence_order_against_ode_reference():
    t = 5.21
    s_eval = np.linspace(0, 1, 9)
    ref = ode_reference(G0, t, s_eval)
    errs = []
    ns = (16, 32, 64, 128)
    for n in ns:
        m = midline(G0, s_eval, t, n_fine=n)
        got = np.array([m.theta, m.x, m.y, m.theta_t, m.x_t, m.y_t])
        errs.append(np.abs(got - ref).max())
    order = math.log2(errs[-2] / errs[-1])
    assert order > 3.5, (errs, order)
    # the documented accuracy of the default grid
    m = midline(G0, s_eval, t)
    assert np.abs(np.array([m.x, m.y]) - ref[1:3]).max() < 1e-9


def test_velocities_match_centred_time_differences_second_order():
    s = np.linspace(0, 1, 41)
    t = 2.3
    m = midline(G0, s, t)
    errs = []
    for dt in (4e-3, 2e-3):
        a, b = midline(G0, s, t + dt), midline(G0, s, t - dt)
        e = max(np.abs((a.x - b.x) / (2 * dt) - m.x_t).max(),
                np.abs((a.y - b.y) / (2 * dt) - m.y_t).max(),
                np.abs((a.theta - b.theta) / (2 * dt) - m.theta_t).max())
        errs.append(e)
    assert errs[-1] < 1e-3
    assert 1.8 < math.log2(errs[0] / errs[1]) < 2.2


def test_velocities_include_the_ramp_derivative():
    s = np.linspace(0, 1, 21)
    t, dt = 0.1, 1e-5  # the ramp is far from saturated
    m = midline(G0, s, t)
    a, b = midline(G0, s, t + dt), midline(G0, s, t - dt)
    np.testing.assert_allclose(m.y_t, (a.y - b.y) / (2 * dt), atol=1e-7)


def test_arbitrary_s_grid_and_head_frame():
    s = np.sort(np.concatenate([[0.0, 1.0], np.random.default_rng(1).uniform(0, 1, 30)]))
    m = midline(G0, s, 5.5)
    ref = ode_reference(G0, 5.5, s)
    np.testing.assert_allclose(m.x, ref[1], atol=1e-9)
    np.testing.assert_allclose(m.y_t, ref[5], atol=1e-8)
    assert m.x[0] == 0 and m.y[0] == 0 and m.theta[0] == 0


def test_backbone_series_equals_midlines():
    s = np.linspace(0, 1, 11)
    t = np.array([5.0, 5.25, 5.5])
    b = backbone(G0, s, t)
    for k, tk in enumerate(t):
        np.testing.assert_allclose(b.y[k], midline(G0, s, tk).y, atol=1e-13)


def test_bad_grids_are_refused():
    with pytest.raises(ParameterError, match="s must"):
        midline(G0, np.array([0.0, 0.7, 0.5, 1.0]), 0.0)
    with pytest.raises(ParameterError, match="s must"):
        midline(G0, np.linspace(0, 0.9, 5), 0.0)
    with pytest.raises(ParameterError, match="n_fine"):
        integrate_fine(G0, [0.0], 33)
    with pytest.raises(ParameterError, match="frame"):
        backbone(G0, np.linspace(0, 1, 5), [0.0, 1.0], frame="lab")


def test_quadrature_weights_integrate_exactly():
    s = np.linspace(0, 2, 9)
    assert quadrature_weights(s) @ s**3 == pytest.approx(4.0, rel=1e-14)  # Simpson: exact cubic
    s2 = np.array([0.0, 0.3, 1.0])
    assert quadrature_weights(s2) @ s2 == pytest.approx(0.5, rel=1e-14)  # trapezoid: exact linear
