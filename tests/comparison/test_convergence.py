"""Observed order and Richardson extrapolation on manufactured sequences."""

import numpy as np
import pytest

from comparison import convergence


@pytest.mark.parametrize("p", [1.0, 2.0, 3.0])
@pytest.mark.parametrize("res", [(32, 64, 128), (32, 48, 64), (20, 50, 60)])
def test_observed_order_of_f_plus_c_h_to_the_p(p, res):
    h = 1.0 / np.array(res, float)
    f = 0.4 + 3.0 * h**p
    assert convergence.observed_order(h, f) == pytest.approx(p, rel=1e-8)
    st = convergence.study(res, f, tolerance=0.05)
    assert st["order"] == pytest.approx(p, rel=1e-8)
    assert st["extrapolated"] == pytest.approx(0.4, rel=1e-8)
    assert not st["oscillatory"]
    rel = abs(f[-1] - f[-2]) / f[-1]
    assert st["rel_change"] == pytest.approx(rel)
    # error of the finest grid: at most first order is trusted, and the larger of the
    # errors implied by the last two changes is taken
    q = min(p, 1.0)
    r21, r32 = res[-1] / res[-2], res[-2] / res[-3]
    e21 = rel / (r21**q - 1.0)
    e32 = abs(f[-2] - f[-3]) / f[-1] / (r32**q - 1.0) / r21**q
    err = max(e21, e32)
    assert st["error_estimate"] == pytest.approx(err)
    # faster than first order: the earlier, larger change governs (the estimate is cautious)
    assert (e32 > e21) == (p > 1.0)
    assert st["converged"] == (err <= 0.05)
    if p == 1.0:  # exact for a first-order sequence
        assert st["error_estimate"] == pytest.approx(abs(f[-1] - 0.4) / f[-1], rel=1e-8)


def test_a_small_change_at_first_order_is_not_convergence():
    """Change 4.7 % from 128 to 192 cells at first order: the finest grid is 9.3 % off."""
    res = np.array([96.0, 128.0, 192.0])
    f = 1.0 - 0.128 * (128.0 / res)  # f* = 1, first order
    st = convergence.study(res, f, tolerance=0.05)
    assert st["rel_change"] < 0.05
    assert st["error_estimate"] == pytest.approx(abs(f[-1] - 1.0) / f[-1], rel=1e-8)
    assert st["error_estimate"] > 0.05 and not st["converged"]


def test_oscillatory_sequence_is_flagged_and_order_uses_three_finest():
    st = convergence.study([16, 32, 64, 128], [9.0, 1.0, 0.5, 0.55], tolerance=0.2)
    assert st["oscillatory"]
    assert st["values"] == [9.0, 1.0, 0.5, 0.55]
    # the last change alone would pass (|0.55 - 0.5| / 0.55 = 0.09 <= 0.2), the one before
    # does not: grid 64 was 0.5 off at first order, so grid 128 is 0.25 / 0.55 off
    assert st["error_estimate"] == pytest.approx(0.25 / 0.55)
    # with four grids the test is the least-squares uncertainty of the fit to all of them
    assert st["criterion"] == "least-squares uncertainty"
    assert st["converged"] == (st["uncertainty"] <= 0.2)
    assert not st["converged"]
    # a smaller earlier change: the last one governs, at the observed order log2(0.08 / 0.05)
    st = convergence.study([16, 32, 64, 128], [9.0, 0.58, 0.5, 0.55], tolerance=0.2)
    q = np.log2(0.08 / 0.05)
    assert st["order"] == pytest.approx(q)
    assert st["error_estimate"] == pytest.approx(0.05 / (2**q - 1) / 0.55)
    assert st["error_estimate"] < 0.2
    # ... which the fit to all four grids (9 -> 0.58 -> 0.5 -> 0.55 is no power law) does not trust
    assert st["uncertainty"] > 0.2 and not st["converged"]


def test_a_spuriously_small_last_change_is_caught_by_the_one_before():
    """The resolved Gglobal eel at 64 / 96 / 128 cells per L (U/(Lf)): the 96 -> 128 change
    (2.2 %) alone implies 6.6 %; the 64 -> 96 change implies 25.8 % (the 192 grid's
    7.1 % change later showed the larger one to be the realistic one)."""
    res, f = [64, 96, 128], [0.3369, 0.4087, 0.4179]
    st = convergence.study(res, f, tolerance=0.05)
    e21 = (0.4179 - 0.4087) / 0.4179 / (128 / 96 - 1)
    e32 = (0.4087 - 0.3369) / 0.4179 / (96 / 64 - 1) / (128 / 96)
    assert e21 == pytest.approx(0.066, abs=5e-4) and e32 == pytest.approx(0.258, abs=5e-4)
    assert st["error_estimate"] == pytest.approx(e32)
    assert not convergence.study(res, f, tolerance=0.10)["converged"]


def test_two_grids_have_no_order():
    st = convergence.study([32, 64], [1.0, 1.1], tolerance=0.01)
    assert np.isnan(st["order"]) and not st["converged"]
    # first order assumed: the finest grid is off by the change / (r - 1)
    assert st["error_estimate"] == pytest.approx(0.1 / 1.1)


def test_finest_error_refuses_a_single_grid():
    with pytest.raises(convergence.ParameterError, match="at least two"):
        convergence.finest_error([64], [1.0])


def test_first_order_fit_recovers_an_exact_first_order_sequence():
    res = np.array([128.0, 192.0, 256.0, 384.0])
    f = 0.79 - 13.8 / res
    fit = convergence.first_order_fit(res, f)
    assert fit["limit"] == pytest.approx(0.79, rel=1e-12)
    assert fit["C"] == pytest.approx(13.8, rel=1e-10)
    assert fit["error"] == pytest.approx(13.8 / 384.0 / 0.79, rel=1e-10)
    assert fit["residual"] < 1e-12
    st = convergence.study(res[::-1], f[::-1], tolerance=0.05)  # any order of the grids
    assert st["fit_limit"] == pytest.approx(0.79, rel=1e-12)
    assert st["fit_error"] == pytest.approx(fit["error"])


def test_first_order_fit_sees_noise_and_a_different_order():
    """Irregularities of 0.2 % leave the first-order fit close (the observed order does not);
    a second-order sequence is fitted badly, and the residual says so."""
    res = np.array([128.0, 192.0, 256.0, 384.0])
    exact = 0.79 - 13.8 / res
    noisy = exact + 0.79 * np.array([0.0, 1.5e-3, -2e-3, 1e-3])
    fit = convergence.first_order_fit(res, noisy)
    assert abs(fit["limit"] - 0.79) / 0.79 < 5e-3
    assert 5e-4 < fit["residual"] < 3e-3
    assert abs(convergence.observed_order(1 / res[1:], noisy[1:]) - 1.0) > 0.3
    second = 0.79 - 2000.0 / res**2
    assert convergence.first_order_fit(res, second)["residual"] > max(5e-3, 3 * fit["residual"])


def test_first_order_fit_needs_three_grids_and_positive_resolutions():
    assert np.isnan(convergence.first_order_fit([128, 256], [0.7, 0.75])["limit"])
    with pytest.raises(convergence.ParameterError, match="resolutions"):
        convergence.first_order_fit([0, 128, 256], [0.6, 0.7, 0.75])


@pytest.mark.parametrize("p", [0.7, 1.0, 1.5, 2.5])
@pytest.mark.parametrize("res", [(20, 32, 48, 64), (32, 48, 64, 96, 128), (128, 384, 192, 256)])
def test_power_law_fit_recovers_the_order_and_limit_of_an_exact_sequence(p, res):
    N = np.array(res, float)
    f = 0.4 - 3.0 * N**-p
    fit = convergence.power_law_fit(N, f)
    assert fit["order"] == pytest.approx(p, rel=1e-6)
    assert fit["limit"] == pytest.approx(0.4, rel=1e-7)
    assert fit["error"] == pytest.approx(3.0 * N.max()**-p / 0.4, rel=1e-5)
    assert fit["residual"] < 1e-8
    st = convergence.study(N, f, tolerance=0.05)
    assert st["lsq_order"] == pytest.approx(p, rel=1e-6)
    assert st["lsq_limit"] == pytest.approx(0.4, rel=1e-7)


def test_power_law_fit_needs_four_grids_and_positive_resolutions():
    fit = convergence.power_law_fit([32, 64, 128], [0.3, 0.35, 0.375])
    assert all(np.isnan(v) for v in fit.values())
    st = convergence.study([32, 64, 128], [0.3, 0.35, 0.375], tolerance=0.05)
    assert np.isnan(st["lsq_order"]) and np.isnan(st["lsq_limit"])
    with pytest.raises(convergence.ParameterError, match="resolutions > 0"):
        convergence.power_law_fit([0, 32, 64, 128], [0.1, 0.3, 0.35, 0.375])


def test_power_law_fit_differs_from_the_first_order_fit_when_the_order_is_not_one():
    N = np.array([32, 48, 64, 96, 128], float)
    f = 0.4 - 3.0 * N**-2.0
    first = convergence.first_order_fit(N, f)
    free = convergence.power_law_fit(N, f)
    assert free["order"] == pytest.approx(2.0, rel=1e-6)
    assert abs(first["limit"] - 0.4) > 100 * abs(free["limit"] - 0.4)
    assert first["residual"] > 1e3 * free["residual"]


def test_power_law_fit_is_still_moved_by_irregular_grids():
    """The docstring's example: a first-order sequence with misfits of about 0.2 %."""
    N = np.array([128, 192, 256, 384], float)
    f = 0.79 - 13.8 / N + np.array([0.0015, -0.0010, -0.0015, 0.0012])
    assert convergence.power_law_fit(N, f)["order"] == pytest.approx(0.71, abs=0.01)
    assert convergence.observed_order(1.0 / N, f) == pytest.approx(0.51, abs=0.01)


# --------------------------------------------------------------- least-squares uncertainty
@pytest.mark.parametrize("res", [(32, 48, 64, 96), (128, 192, 256, 384, 512), (256, 64, 128, 96)])
def test_uncertainty_of_an_exact_first_order_sequence_is_the_error_times_1_25(res):
    N = np.array(res, float)
    f = 0.79 - 13.8 / N
    true_error = 13.8 / N.max() / (0.79 - 13.8 / N.max())    # relative to the finest value
    u = convergence.grid_uncertainty(N, f)
    assert u["order"] == pytest.approx(1.0, rel=1e-6) and u["fit_order"] == u["order"]
    assert u["limit"] == pytest.approx(0.79, rel=1e-7)
    assert u["sigma"] < 1e-8 and u["safety_factor"] == 1.25
    assert u["error"] == pytest.approx(true_error, rel=1e-6)
    assert u["uncertainty"] == pytest.approx(1.25 * true_error, rel=1e-6)
    st = convergence.study(N, f, tolerance=0.05)
    assert st["criterion"] == "least-squares uncertainty"
    assert st["uncertainty"] == pytest.approx(u["uncertainty"])
    assert st["uncertainty_safety_factor"] == 1.25
    assert st["converged"] == (u["uncertainty"] <= 0.05)


def test_an_order_faster_than_the_method_is_not_trusted():
    """A second-order sequence: the free fit finds p = 2, which a first-order method does not
    trust, so the first-order fit gives the error, with a safety factor of 3 -- an upper bound
    of the true error.  With ``expected_order = 2`` (Eça & Hoekstra's band 0.5 <= p < 2.1) the
    free fit is used: 1.25 times the true error."""
    N = np.array([32, 48, 64, 96, 128], float)
    f = 0.4 - 300.0 / N**2
    true_error = 300.0 / 128.0**2 / f[-1]
    u = convergence.grid_uncertainty(N, f)
    assert u["order"] == pytest.approx(2.0, rel=1e-6)
    assert u["fit_order"] == 1.0 and u["safety_factor"] == 3.0
    assert u["uncertainty"] > true_error
    u2 = convergence.grid_uncertainty(N, f, expected_order=2.0)
    assert u2["fit_order"] == pytest.approx(2.0, rel=1e-6) and u2["safety_factor"] == 1.25
    assert u2["uncertainty"] == pytest.approx(1.25 * true_error, rel=1e-5)


def test_a_very_slow_order_gets_the_first_order_fit_and_a_factor_3():
    N = np.array([32, 48, 64, 96, 128], float)
    f = 1.0 - 0.5 * N**-0.3
    u = convergence.grid_uncertainty(N, f)
    assert u["order"] == pytest.approx(0.3, rel=1e-5)
    assert u["fit_order"] == 1.0 and u["safety_factor"] == 3.0


def test_scatter_larger_than_the_data_range_inflates_the_uncertainty():
    """No trend, only scatter: sigma >= Delta, so U = 3 sigma / Delta (eps + sigma + ...)."""
    N = np.array([64, 96, 128, 192, 256], float)
    f = np.array([1.0, 1.01, 0.99, 1.012, 0.991])
    u = convergence.grid_uncertainty(N, f)
    assert u["sigma"] >= u["data_range"] == pytest.approx(0.022 / 4 / 0.991)
    assert u["safety_factor"] == 3.0
    assert u["uncertainty"] >= 3.0 * u["sigma"] / u["data_range"] * (u["error"] + u["sigma"])


def test_uncertainty_needs_four_grids_and_then_study_uses_the_two_finest_changes():
    u = convergence.grid_uncertainty([32, 64, 128], [0.3, 0.35, 0.375])
    assert all(np.isnan(u[k]) for k in ("uncertainty", "error", "order", "sigma"))
    st = convergence.study([32, 64, 128], [0.3, 0.35, 0.375], tolerance=0.2)
    assert st["criterion"] == "two finest changes" and np.isnan(st["uncertainty"])
    assert st["converged"] == (st["error_estimate"] <= 0.2)
    assert convergence.grid_uncertainty([32, 48, 64, 96], [0.5] * 4)["uncertainty"] == 0.0
    with pytest.raises(convergence.ParameterError, match="expected_order"):
        convergence.grid_uncertainty([32, 48, 64, 96], [0.1, 0.2, 0.3, 0.4], expected_order=0)


def test_uncertainty_is_stable_where_the_three_grid_estimate_is_not():
    """G0's measured speeds at 128-512 cells per L (VALIDATION.md): a 0.3 % change of the
    finest value moves the three-grid estimate by a factor of hundreds (its observed order
    collapses), the least-squares uncertainty by less than two points."""
    N = [128, 192, 256, 384, 512]
    f = np.array([0.5024, 0.5414, 0.5579, 0.5759, 0.5869])
    unc, est = [], []
    for d in (-0.003, 0.0, 0.003):
        g = f.copy()
        g[-1] *= 1.0 + d
        st = convergence.study(N, g, tolerance=0.05)
        unc.append(st["uncertainty"])
        est.append(st["error_estimate"])
    assert max(est) / min(est) > 100
    assert max(unc) - min(unc) < 0.02 and max(unc) / min(unc) < 1.5
