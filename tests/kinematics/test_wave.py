"""Body-wave speed and slip ratio (kinematics.wave) on midlines whose wave speed is known.

References are analytic, not produced by the code under test:

* a travelling sine ``y = A(x) sin(2 pi (x / lam - f t))`` on a straight axis with a swimming
  drift ``-U t``: zero crossings at ``x = lam (f t + k / 2)``, so ``V_body = lam f`` along the
  axis, ``V_lab = lam f - U``, ``slip = U / (lam f)``;
* a curvature-law backbone (:mod:`kinematics.backbone`) of uniform amplitude ``K`` turned so
  that its tangent angle is the travelling wave ``theta = a cos(2 pi tau (s - c t) / L)``
  (``a = K / (2 pi tau)``, ``c = L f / tau``) and placed at ``R(s - c t)``, with
  ``R(xi) = int_0^xi (cos theta, sin theta)`` (SciPy ``quad``), plus a drift: its
  lateral-displacement crossings run at ``c`` in arclength and at ``J_0(a) c`` along the
  axis relative to the body (the mean of ``cos(a cos .)`` is the Bessel function ``J_0(a)``).
"""

import math

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.special import j0

from kinematics.backbone import backbone
from kinematics.curvature_law import CurvatureLaw, Gait
from kinematics.wave import crossings, lateral_displacement, wave_speed
from undulate_shared.validation import ParameterError


def rotate(x, y, beta, shift=(0.0, 0.0)):
    c, s = math.cos(beta), math.sin(beta)
    return c * x - s * y + shift[0], s * x + c * y + shift[1]


def carling_like(n_points=201, dt=0.01, periods=3, U=0.6, lam=1.0, f=1.0):
    t = np.arange(0, periods / f + 0.5 * dt, dt)
    xb = np.linspace(0.0, 1.0, n_points)
    A = 0.125 * (xb + 0.03125) / 1.03125
    y = A[None, :] * np.sin(2 * np.pi * (xb[None, :] / lam - f * t[:, None]))
    x = xb[None, :] - U * t[:, None]
    return t, x, y


@pytest.mark.parametrize("beta", [0.0, 0.7, -2.5])
def test_travelling_sine_with_drift(beta):
    U, lam, f = 0.6, 1.0, 1.0
    t, x, y = carling_like(U=U, lam=lam, f=f)
    X, Y = rotate(x, y, beta, (3.0, -1.0))
    w = wave_speed(t, X, Y, f)
    assert w.n_periods == 3
    np.testing.assert_allclose(w.U, U, rtol=1e-12)
    # the heading is the body's -x axis, turned by beta
    np.testing.assert_allclose(w.heading, [-math.cos(beta), -math.sin(beta)], atol=1e-12)
    np.testing.assert_allclose(w.V_body, lam * f, rtol=2e-4)
    np.testing.assert_allclose(w.V_lab, lam * f - U, rtol=5e-4)
    np.testing.assert_allclose(w.slip_ratio, U / (lam * f), rtol=2e-4)
    assert abs(w.V_lab - (w.V_body - w.U)) < 1e-12


def test_travelling_sine_error_falls_with_sampling():
    """The error comes from linear interpolation of the crossings (second order in the
    point spacing) and from the track ends lost between samples: it falls with both."""
    errs = []
    for n, dt in [(51, 0.02), (101, 0.01), (201, 0.005)]:
        t, x, y = carling_like(n_points=n, dt=dt, lam=0.8)
        errs.append(abs(wave_speed(t, x, y, 1.0).V_body - 0.8))
    assert errs[2] < errs[1] < errs[0]
    assert errs[2] < 2e-4


def test_lab_frame_wave_speed_needs_no_drift():
    """Without drift (a body held in place) the lab and body speeds agree, slip 0."""
    t, x, y = carling_like(U=0.0)
    w = wave_speed(t, x, y, 1.0)
    assert abs(w.U) < 1e-12 and abs(w.slip_ratio) < 1e-12
    np.testing.assert_allclose(w.V_lab, 1.0, rtol=2e-4)


def _R(xi, a, k):
    """R(xi) = int_0^xi (cos(a cos k u), sin(a cos k u)) du, by adaptive quadrature."""
    cx = quad(lambda u: math.cos(a * math.cos(k * u)), 0.0, xi, epsabs=1e-13, epsrel=1e-13)[0]
    cy = quad(lambda u: math.sin(a * math.cos(k * u)), 0.0, xi, epsabs=1e-13, epsrel=1e-13)[0]
    return cx, cy


def test_curvature_law_backbone():
    K, tau, L, f = 5.0, 1.5, 1.0, 1.0
    U = 0.45
    law = CurvatureLaw(Gait(K, K, K, K, tau), L=L, f=f, ramp=False)
    s = np.linspace(0.0, L, 161)
    t = np.arange(0.0, 2.0 + 1e-9, 0.01)
    st = backbone(law, s, t, frame="head")
    a, k, c = K / (2 * math.pi * tau), 2 * math.pi * tau / L, L * f / tau
    # turn each head-frame backbone by the head's travelling tangent angle a cos(2 pi f t) and
    # put its head at R(-c t): the body is then R(s - c t)
    th0 = a * np.cos(2 * math.pi * f * t)
    x = np.cos(th0)[:, None] * st.x - np.sin(th0)[:, None] * st.y
    y = np.sin(th0)[:, None] * st.x + np.cos(th0)[:, None] * st.y
    head = np.array([_R(-c * tk, a, k) for tk in t])
    x += head[:, 0:1]
    y += head[:, 1:2]
    # check of the construction at one sample against the quadrature
    np.testing.assert_allclose([x[37, 100], y[37, 100]], _R(s[100] - c * t[37], a, k),
                               atol=1e-8)
    # R(s - c t) slides along its own stationary shape toward -x at J_0(a) c (a snake in a
    # tube, slip 1); a drift of J_0(a) c - U toward +x leaves the swimming speed U
    x += (j0(a) * c - U) * t[:, None]
    w = wave_speed(t, x, y, f, s=s)
    np.testing.assert_allclose(w.V_arclength, c, rtol=1e-3)
    np.testing.assert_allclose(w.V_body, j0(a) * c, rtol=1e-3)
    np.testing.assert_allclose(w.U, U, rtol=1e-9)
    np.testing.assert_allclose(w.slip_ratio, U / (j0(a) * c), rtol=1e-3)
    # the arclength from the samples' chords gives the same within the chord error
    w2 = wave_speed(t, x, y, f)
    np.testing.assert_allclose(w2.V_arclength, c, rtol=2e-3)


def test_lateral_displacement_of_the_sine():
    t, x, y = carling_like(U=0.3)
    tw, xi, eta, ax = lateral_displacement(t, x, y, 1.0, periods=2)
    assert tw[0] == pytest.approx(1.0) and tw[-1] == pytest.approx(3.0)
    mask = t >= 1.0 - 1e-12
    # heading -x (tail to head), normal to its left -y; the axis moves with the drift
    np.testing.assert_allclose(ax["heading"], [-1.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(ax["normal"], [0.0, -1.0], atol=1e-12)
    np.testing.assert_allclose(eta, -y[mask], atol=1e-12)
    xb = np.linspace(0.0, 1.0, x.shape[1])
    np.testing.assert_allclose(xi, np.broadcast_to(0.5 - xb, xi.shape), atol=1e-12)


def test_crossings_of_one_sample():
    s = np.linspace(0, 1, 11)
    eta = np.sin(2 * np.pi * s + 0.1)
    xc, sc, sense = crossings(s, eta, s)
    exp = np.array([0.5 - 0.1 / (2 * np.pi), 1.0 - 0.1 / (2 * np.pi)])
    np.testing.assert_allclose(sc, exp, atol=2e-3)
    assert list(sense) == [-1, 1]


def test_too_few_crossings_is_an_error():
    t = np.linspace(0, 2, 101)
    xb = np.linspace(0, 1, 50)
    x = np.broadcast_to(xb, (t.size, xb.size)) - 0.5 * t[:, None]
    # a standing C-shaped bend: the lateral displacement keeps one sign along the body
    y = 0.05 * np.sin(2 * np.pi * t)[:, None] * (xb[None, :] - 0.5) ** 2
    with pytest.raises(ParameterError, match="too few zero crossings"):
        wave_speed(t, x, y, 1.0)


@pytest.mark.parametrize("kw, match", [
    ({"frequency": -1.0}, "frequency"),
    ({"frequency": 0.1}, "less than one period"),
    ({"periods": 5}, "periods"),
    ({"body_range": (0.5, 0.2)}, "body_range"),
    ({"s": np.linspace(0, 1, 3)}, "^s must"),
])
def test_bad_input(kw, match):
    t, x, y = carling_like()
    args = {"frequency": 1.0, **kw}
    with pytest.raises(ParameterError, match=match):
        wave_speed(t, x, y, **args)


def test_bad_shapes():
    t, x, y = carling_like()
    with pytest.raises(ParameterError, match="shape"):
        wave_speed(t, x[:, :-1], y, 1.0)
    with pytest.raises(ParameterError, match="increasing"):
        wave_speed(t[::-1], x, y, 1.0)
