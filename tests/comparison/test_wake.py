"""Wake measures against analytic vortex fields (Lamb-Oseen / Gaussian, sinusoidal)."""

import math

import numpy as np
import pytest

from comparison import wake
from undulate_shared.validation import ParameterError


def _grid(n, half):
    h = 2 * half / n
    x = -half + h * (np.arange(n) + 0.5)
    X, Y = np.meshgrid(x, x, indexing="ij")
    return X, Y, h


def _gauss(X, Y, x0, y0, gamma, rc):
    return gamma / (math.pi * rc**2) * np.exp(-((X - x0) ** 2 + (Y - y0) ** 2) / rc**2)


def test_circulation_and_enstrophy_of_a_lamb_oseen_vortex():
    X, Y, h = _grid(400, 1.0)
    gamma, rc = 0.7, 0.1
    w = _gauss(X, Y, 0.0, 0.0, gamma, rc)
    assert wake.circulation(w, h) == pytest.approx(gamma, rel=1e-10)
    # 1/2 int omega^2 = Gamma^2 / (4 pi rc^2)
    assert wake.enstrophy(w, h) == pytest.approx(gamma**2 / (4 * math.pi * rc**2), rel=1e-8)


@pytest.mark.parametrize("frac", [0.05, 0.2, 0.5])
def test_thresholded_circulation_of_a_gaussian_vortex(frac):
    X, Y, h = _grid(800, 0.5)
    gamma, rc = 1.3, 0.08
    w = _gauss(X, Y, 0.0, 0.0, gamma, rc)
    w0 = gamma / (math.pi * rc**2)
    v = wake.shed_vortices(w, h, threshold=frac * w0)
    assert len(v) == 1
    # inside the level omega_t the circulation is Gamma (1 - omega_t / omega_0)
    assert v[0]["gamma"] == pytest.approx(gamma * (1 - frac), rel=5e-3)
    assert v[0]["area"] == pytest.approx(math.pi * rc**2 * math.log(1 / frac), rel=2e-2)


def test_a_vortex_pair_gives_two_vortices_of_opposite_sign():
    X, Y, h = _grid(400, 1.0)
    w = _gauss(X, Y, -0.4, 0.0, 1.0, 0.1) + _gauss(X, Y, 0.4, 0.0, -0.6, 0.1)
    m = wake.wake_measures(w, h, threshold=1.0)
    assert m["n_vortices"] == 2
    thr_pos = 1.0 / (math.pi * 0.01)
    assert m["gamma_pos"] == pytest.approx(1.0 * (1 - 1.0 / thr_pos), rel=1e-2)
    assert m["gamma_neg"] == pytest.approx(-0.6 * (1 - 1.0 / (0.6 * thr_pos)), rel=1e-2)
    assert m["gamma_abs_max"] == pytest.approx(m["gamma_pos"])


def test_enstrophy_of_a_sinusoidal_field_and_its_mask():
    n = 64
    h = 2 * math.pi / n
    x = h * (np.arange(n) + 0.5)
    X, Y = np.meshgrid(x, x, indexing="ij")
    w = np.sin(X) * np.sin(Y)
    # 1/2 int_0^{2pi} int_0^{2pi} sin^2 x sin^2 y = pi^2 / 2 (midpoint rule exact)
    assert wake.enstrophy(w, h) == pytest.approx(math.pi**2 / 2, rel=1e-12)
    left = X < math.pi
    assert wake.enstrophy(w, h, left) == pytest.approx(math.pi**2 / 4, rel=1e-12)


def test_body_mask_excludes_cells_near_points():
    m = wake.body_mask((10, 10), (0.05, 0.05), 0.1, np.array([[0.5, 0.5, 0.0]]), 0.08)
    assert m.sum() == 4  # the four cells whose centres are 0.05*sqrt(2) away
    assert m[5, 5] and m[4, 4] and not m[6, 6]


def test_bad_threshold_is_refused_with_its_name():
    with pytest.raises(ParameterError, match="threshold"):
        wake.shed_vortices(np.zeros((4, 4)), 0.1, threshold=0.0)
