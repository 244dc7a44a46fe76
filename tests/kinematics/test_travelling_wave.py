import math

import numpy as np
import pytest

from kinematics.travelling_wave import (
    joint_abscissae,
    joint_curvature,
    preferred_curvature,
    preferred_curvature_t,
    preferred_shape,
)
from undulate_shared.validation import ParameterError

B, L, f = 0.02, 0.2, 2.0


def test_small_amplitude_is_second_derivative():
    x = np.linspace(0.01, 0.19, 13)
    t = 0.13
    h = 1e-4
    ypp = (preferred_shape(x + h, t, B, L, f) - 2 * preferred_shape(x, t, B, L, f)
           + preferred_shape(x - h, t, B, L, f)) / h**2
    np.testing.assert_allclose(preferred_curvature(x, t, B, L, f), ypp, rtol=1e-5, atol=1e-6)


def test_exact_curvature_of_the_graph():
    x = np.linspace(0.0, L, 7)
    t = 0.31
    h = 1e-5
    y = lambda xx: preferred_shape(xx, t, B, L, f)  # noqa: E731
    yp = (y(x + h) - y(x - h)) / (2 * h)
    ypp = (y(x + h) - 2 * y(x) + y(x - h)) / h**2
    exact = ypp / (1 + yp**2) ** 1.5
    np.testing.assert_allclose(preferred_curvature(x, t, B, L, f, exact=True), exact, rtol=1e-4, atol=1e-4)
    # a large amplitude makes the two differ
    big = preferred_curvature(x + 0.01, t, 0.05, L, f, exact=True)
    small = preferred_curvature(x + 0.01, t, 0.05, L, f)
    assert np.abs(big - small).max() > 0.1 * np.abs(small).max()


@pytest.mark.parametrize("exact", [False, True])
def test_time_derivative(exact):
    x, t, dt = np.linspace(0, L, 9), 0.2, 1e-6
    fd = (preferred_curvature(x, t + dt, B, L, f, exact) - preferred_curvature(x, t - dt, B, L, f, exact)) / (2 * dt)
    np.testing.assert_allclose(preferred_curvature_t(x, t, B, L, f, exact), fd, rtol=1e-6, atol=1e-6)


def test_wave_travels_towards_plus_x():
    x = np.linspace(0, L, 2001)
    c0 = x[np.argmax(preferred_shape(x, 0.0, B, L, f))]
    c1 = x[np.argmax(preferred_shape(x, 0.05, B, L, f))]
    assert c1 - c0 == pytest.approx(L * f * 0.05, abs=2e-4)


def test_joint_sampling():
    N = 40
    xj = joint_abscissae(N, L)
    assert xj.shape == (N - 1,) and xj[0] == pytest.approx(L / N) and xj[-1] == pytest.approx(L - L / N)
    k = joint_curvature(N, np.array([0.0, 0.1]), B, L, f)
    assert k.shape == (2, N - 1)
    np.testing.assert_allclose(k[1], -B * (2 * math.pi / L) ** 2 * np.cos(2 * math.pi * xj / L - 2 * math.pi * f * 0.1), atol=1e-12)
    with pytest.raises(ParameterError, match="B"):
        preferred_curvature(xj, 0.0, -1.0, L, f)
