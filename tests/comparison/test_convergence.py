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
    # error bound of the finest grid: at most first order is trusted
    err = rel / ((res[-1] / res[-2]) ** min(p, 1.0) - 1.0)
    assert st["error_estimate"] == pytest.approx(err)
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
    assert st["converged"]  # |0.55 - 0.5| / 0.55 = 0.09 <= 0.2
    assert st["values"] == [9.0, 1.0, 0.5, 0.55]


def test_two_grids_have_no_order():
    st = convergence.study([32, 64], [1.0, 1.1], tolerance=0.01)
    assert np.isnan(st["order"]) and not st["converged"]
