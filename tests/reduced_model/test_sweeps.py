"""Sweeps (Figs. 9, 12): observed-curvature fit, body-frame shapes, sweep plumbing, targets."""

from dataclasses import dataclass

import numpy as np
import pytest

from reduced_model import modal, sweeps
from reduced_model.params import TABLE1
from undulate_shared.validation import ParameterError


@dataclass
class _FakeRun:
    """The parts of a ChainResult that the fit and the shapes use."""

    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    phi: np.ndarray
    params: object
    samples_per_period: int

    def last_period(self):
        n = self.samples_per_period
        return slice(self.t.size - n - 1, self.t.size)


def _fake_from_kappa(p, coeffs, periods=2.3, n_s=40):
    t = np.arange(int(round(periods * n_s)) + 1) / (p.f * n_s)
    n = np.arange(coeffs.shape[1])
    kap = np.real(np.exp(2j * np.pi * np.outer(t, n) * p.f) @ coeffs.T)  # (n_t, N-1)
    phi = np.concatenate([np.full((t.size, 1), 0.3), 0.3 + np.cumsum(kap * p.h, axis=1)], axis=1)
    z = np.zeros_like(phi)
    return _FakeRun(t=t, x=z, y=z, phi=phi, params=p, samples_per_period=n_s)


def test_fourier_fit_recovers_known_curvature():
    p = TABLE1.replace(N=7)
    rng = np.random.default_rng(3)
    c = rng.normal(size=(6, 4)) + 1j * rng.normal(size=(6, 4))
    c[:, 0] = c[:, 0].real
    run = _fake_from_kappa(p, c)  # the last period does not start at t = 0
    fit = sweeps.fit_observed_curvature(run, n_harmonics=3)
    np.testing.assert_allclose(fit, c, atol=1e-12)
    act = sweeps.FourierCurvature(fit, ramp=False)
    t = 0.123
    expect = np.real(c @ np.exp(2j * np.pi * np.arange(4) * p.f * t))
    np.testing.assert_allclose(act.kappa(p, t), expect, atol=1e-12)
    ramped = sweeps.FourierCurvature(fit)
    np.testing.assert_allclose(ramped.kappa(p, 0.0), 0.0)


def test_stiff_body_shows_its_preferred_curvature():
    """A very stiff PM chain follows the travelling wave: the fit returns Eq. 11's curvature."""
    from reduced_model.simulate import simulate

    p = TABLE1.replace(N=10, E=1e8)
    run = simulate(p, model="pm", periods=3, samples_per_period=32)
    fit = sweeps.fit_observed_curvature(run, n_harmonics=3)
    kh = modal.travelling_wave_kappa_hat(p)
    assert np.abs(fit[:, 1] / kh - 1).max() < 2e-3
    assert np.abs(fit[:, [0, 2, 3]]).max() < 1e-3 * np.abs(kh).max()


def test_body_frame_shapes_of_a_rotated_straight_chain():
    p = TABLE1.replace(N=5)
    n_s = 8
    t = np.arange(2 * n_s + 1) / (p.f * n_s)
    th = 0.7
    s = (np.arange(5) + 0.5) * p.h
    x = np.tile(1.0 + np.cos(th) * s, (t.size, 1))
    y = np.tile(-2.0 + np.sin(th) * s, (t.size, 1))
    run = _FakeRun(t=t, x=x, y=y, phi=np.full_like(x, th), params=p, samples_per_period=n_s)
    shapes = sweeps.body_frame_shapes(run, n_snap=4)
    assert shapes.shape == (4, 5, 2)
    np.testing.assert_allclose(shapes[..., 1], 0.0, atol=1e-14)
    np.testing.assert_allclose(shapes[0, :, 0], s - s.mean(), atol=1e-14)


def test_sweep_serial_equals_parallel_and_reports_alpha():
    p = TABLE1.replace(N=20)
    kw = {"periods": 2, "samples_per_period": 10, "n_snap": 2}
    a = sweeps.frequency_sweep(p, [2.0, 6.0], workers=1, **kw)
    b = sweeps.frequency_sweep(p, [2.0, 6.0], workers=2, **kw)
    np.testing.assert_allclose(a.U_over_Uw, b.U_over_Uw, rtol=1e-12)
    np.testing.assert_allclose(a.alpha, b.alpha, rtol=1e-12)
    np.testing.assert_allclose(a.alpha_hat, -a.alpha / (p.L * a.values))
    assert a.shapes.shape == (2, 2, 20, 2)
    assert a.i_peak in (0, 1)


def test_bad_sweep_parameters_are_refused_by_name():
    p = TABLE1.replace(N=4)
    with pytest.raises(ParameterError, match="periods"):
        sweeps.frequency_sweep(p, [2.0], periods=1)
    with pytest.raises(ParameterError, match="f must be"):
        sweeps.frequency_sweep(p, [2.0, -1.0], periods=2)
    with pytest.raises(ParameterError, match="workers"):
        sweeps.stiffness_sweep(p, [1e5], periods=2, workers=0)
    with pytest.raises(ParameterError, match="n_harmonics"):
        sweeps.fit_observed_curvature(_fake_from_kappa(p, np.ones((3, 2))), n_harmonics=50)
    with pytest.raises(ParameterError, match="coeffs"):
        sweeps.FourierCurvature(np.ones(3))


def test_target_writes_data_and_refuses_unknown_keys(tmp_path):
    from reduced_model.analyses import run_target
    from reduced_model.io import read_analysis_h5 as read_h5

    out = {k: str(tmp_path / f"fig7.{k}") for k in ("png", "pdf", "h5")}
    summary = run_target("fig7", {"N": 6}, out["png"], out["pdf"], out["h5"])
    back = read_h5(out["h5"])
    assert back["summary"]["n_underdamped"] == summary["n_underdamped"]
    assert back["modal"]["omega"].shape == (summary["n_underdamped"],)
    assert (tmp_path / "fig7.png").stat().st_size > 0 and (tmp_path / "fig7.pdf").stat().st_size > 0
    assert not list(tmp_path.glob("*.part"))
    with pytest.raises(ParameterError, match="n_wieghts"):
        run_target("fig7", {"n_wieghts": 3}, out["png"], out["pdf"], out["h5"])
    with pytest.raises(ParameterError, match="preset"):
        run_target("fig7", {"preset": "table9"}, out["png"], out["pdf"], out["h5"])


def test_continuing_from_the_last_state_equals_one_long_run():
    """run_point's restart (unramped actuation from the last state) changes nothing."""
    from reduced_model.actuation import TravellingWave
    from reduced_model.simulate import simulate

    p = TABLE1.replace(N=10)
    long = simulate(p, model="pm", periods=3, samples_per_period=10, rtol=1e-5)
    first = simulate(p, model="pm", periods=1, samples_per_period=10, rtol=1e-5)
    rest = simulate(p, model="pm", actuation=TravellingWave(ramp=False), periods=2,
                    samples_per_period=10, rtol=1e-5, initial=first.state(-1))
    # a wrong restart phase would move phi by O(B k) ~ 0.8 rad
    np.testing.assert_allclose(rest.x, long.x[10:], atol=1e-4 * p.L)
    np.testing.assert_allclose(rest.phi, long.phi[10:], atol=1e-3)
    # from rest the 2nd period is far from steady: run_point must continue (chunks of 4)
    out = sweeps.run_point(p, TravellingWave(), 2, 10, 1e-5, 2, max_periods=6, tol=1e-3)
    assert out[4] == 6
    last = out[-1]
    us = -np.diff(last.com_x[::10]) * p.f / p.U_w
    assert out[5] == pytest.approx(abs(us[-1] - us[-2]))
    assert out[0] == pytest.approx(us[-1])


def test_settle_continues_a_fractional_march_at_the_forcings_phase():
    """settle's continuation after a non-integer number of periods (2.5 here) goes on at the
    forcing's phase there (its clock starts at 0.5/f): it equals one run of 6.5 periods from
    rest. Restarting the clock at 0 (right only after whole periods) shifts the forcing by half
    a period and moves phi by up to 2.4 rad here (it did, before the fix)."""
    from reduced_model.actuation import TravellingWave
    from reduced_model.simulate import simulate

    p = TABLE1.replace(N=10)
    long = simulate(p, model="pm", periods=6.5, samples_per_period=10, rtol=1e-5)
    # tol 0: never settled, so the march is continued by one chunk of 4 periods
    pieces, total, _, ok = sweeps.settle(p, TravellingWave(), 2.5, 10, 1e-5, max_periods=6.5,
                                         tol=0.0)
    assert (len(pieces), total, ok) == (2, 6.5, False)
    first, rest = pieces
    np.testing.assert_allclose(rest.x, long.x[25:], atol=1e-4 * p.L)
    np.testing.assert_allclose(rest.phi, long.phi[25:], atol=1e-3)
    np.testing.assert_allclose(first.t, long.t[:26], rtol=1e-12)
    np.testing.assert_allclose(rest.t, long.t[25:] - 2.0 / p.f, rtol=1e-12)  # whole periods off


@pytest.mark.slow
def test_sweep_points_reach_the_steady_speed():
    """The default sweep settings (6 periods, continued to a 1e-3 per-period change) against
    30 periods (Table 1, PM), for the slowest-settling points we found."""
    from reduced_model.actuation import TravellingWave
    from reduced_model.simulate import simulate

    for change in ({"f": 1.0}, {"f": 35.0}, {"E": 1e4}):
        p = TABLE1.replace(**change)
        u = sweeps.run_point(p, TravellingWave(), 6, 50, 1e-6, 2, max_periods=30, tol=1e-3)[0]
        ref = simulate(p, model="pm", periods=30, samples_per_period=50).U_over_Uw()
        assert abs(u - ref) < 0.01 * abs(ref)
