"""Summary diagnostics against signals with known answers."""

import numpy as np
import pytest

from ib_solver.run.history import interval_mean
from ib_solver.run.summaries import (
    force_coefficients,
    mean_velocity,
    morison_fit,
    oscillation_amplitude,
    recirculation_length,
    strouhal,
)


def test_strouhal_of_a_sinusoid_on_a_nonuniform_time_grid():
    rng = np.random.default_rng(0)
    t = np.sort(rng.uniform(0, 60, 3000))
    f = 0.183
    cl = 0.4 * np.sin(2 * np.pi * f * t + 0.3) + 0.05
    assert strouhal(t, cl, D=2.0, U=1.5) == pytest.approx(f * 2.0 / 1.5, rel=2e-3)


def test_recirculation_length_of_a_linear_profile():
    x = np.linspace(0, 10, 201)
    ux = np.where(x < 3.0, 0.0, np.clip(0.4 * (x - 5.5), -1, 1))  # zero crossing at 5.5
    assert recirculation_length(x, ux, x_rear=3.0, D=1.0) == pytest.approx(2.5, abs=1e-12)
    assert recirculation_length(x, np.abs(ux) + 0.1, x_rear=3.0, D=1.0) == 0.0


def test_mean_velocity_over_the_last_period():
    t = np.linspace(0, 5, 5001)
    V = np.stack([-0.3 + 0.1 * np.sin(2 * np.pi * t), 0.2 * np.cos(2 * np.pi * t)], 1)
    m = mean_velocity(t, V, 1.0)
    # trapezoidal rule on a whole period of a sampled sinusoid: exact to round-off
    assert m[0] == pytest.approx(-0.3, rel=1e-12)
    assert abs(m[1]) < 1e-12
    assert np.all(np.isnan(mean_velocity(t[:500], V[:500], 1.0)))


def test_interval_mean_is_exact_for_piecewise_linear_data_and_second_order():
    rng = np.random.default_rng(1)
    t = np.sort(np.concatenate([[0.0, 3.0], rng.uniform(0, 3, 40)]))
    a = 2.0 - 0.5 * t
    # interval ends between samples are interpolated: a linear signal's mean is exact
    assert interval_mean(t, a, 0.37, 2.71) == pytest.approx(2.0 - 0.25 * (0.37 + 2.71),
                                                              rel=1e-13)
    two = interval_mean(t, np.stack([a, 3 * a], 1), 0.37, 2.71)
    np.testing.assert_allclose(two, np.array([1.0, 3.0]) * (2.0 - 0.25 * (0.37 + 2.71)), rtol=1e-13)
    # mean of exp over [0.3, 1.7] on non-uniform samples: error falls as dt^2
    exact = (np.exp(1.7) - np.exp(0.3)) / 1.4
    errs = []
    for n in (50, 100, 200, 400):
        u = np.linspace(0, 1, n + 1)
        tt = 2.0 * (u + 0.2 * u * (1 - u))     # smooth stretching, t in [0, 2]
        errs.append(abs(interval_mean(tt, np.exp(tt), 0.3, 1.7) - exact))
    order = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all(np.abs(order - 2.0) < 0.15), order
    with pytest.raises(ValueError, match="interval"):
        interval_mean(t, a, -0.1, 1.0)
    with pytest.raises(ValueError, match="interval"):
        interval_mean(t, a, 1.0, 1.0)


def test_force_coefficients():
    F = np.array([[3.0, -1.0]])
    assert np.allclose(force_coefficients(F, 2.0, 1.5, 0.5, 2), F / (0.5 * 2 * 2.25 * 0.5))
    assert np.allclose(force_coefficients(F, 1.0, 1.0, 2.0, 3), F / (0.5 * np.pi))


def test_morison_fit_recovers_coefficients():
    t = np.linspace(0, 20, 4001)
    V = -np.cos(2 * np.pi * 0.2 * t)
    a = np.gradient(V, t)
    F = -(np.pi / 4) * 1.4 * a - 0.5 * 2.1 * V * np.abs(V)
    fit = morison_fit(t, V, F, rho=1.0, D=1.0)
    assert fit["Ci_morison"] == pytest.approx(1.4, rel=1e-6)
    assert fit["Cd_morison"] == pytest.approx(2.1, rel=1e-6)


def test_oscillation_amplitude_cycles_and_outlier():
    """Cycle-mean half peak-to-peak: exact for a sinusoid, one spike moves it by spike/(2 n)."""
    t = np.linspace(0.0, 30.0, 3001)
    c = 0.1 + 0.7 * np.sin(2 * np.pi * 0.2 * t + 0.3)
    amp, n = oscillation_amplitude(t, c)
    assert n == 5
    assert amp == pytest.approx(0.7, rel=1e-3)
    spiked = c.copy()
    mid = slice(1000, 2000)
    spiked[1000 + np.argmax(c[mid])] += 0.4   # one outlying sample on a crest mid-window
    amp_s, n_s = oscillation_amplitude(t, spiked)
    assert n_s == n
    assert amp_s == pytest.approx(0.7 + 0.2 / n, rel=1e-3)
    assert 0.5 * (spiked.max() - spiked.min()) == pytest.approx(0.9, rel=1e-3)
    # jitter at the crossings does not split cycles
    rng = np.random.default_rng(1)
    noisy = c + 0.02 * rng.standard_normal(t.size)
    assert oscillation_amplitude(t, noisy)[1] == n
    # less than one cycle: the window's half peak-to-peak, 0 cycles
    amp1, n1 = oscillation_amplitude(t[:400], c[:400])
    assert n1 == 0 and amp1 == pytest.approx(0.5 * (c[:400].max() - c[:400].min()))


def test_oscillation_amplitude_steady_signal_counts_no_cycles():
    """Round-off around a steady value (a symmetric steady wake's lift) is not shedding."""
    t = np.linspace(0.0, 30.0, 3001)
    steady = 1e-15 * np.random.default_rng(2).standard_normal(t.size)
    amp, n = oscillation_amplitude(t, steady)
    assert n == 0 and amp == pytest.approx(0.5 * (steady.max() - steady.min()))
    # a real oscillation just above the floor still counts its cycles
    assert oscillation_amplitude(t, 1e-9 * np.sin(2 * np.pi * 0.2 * t + 0.3))[1] == 5
