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
    assert st["converged"] == (rel <= 0.05)


def test_oscillatory_sequence_is_flagged_and_order_uses_three_finest():
    st = convergence.study([16, 32, 64, 128], [9.0, 1.0, 0.5, 0.55], tolerance=0.2)
    assert st["oscillatory"]
    assert st["converged"]  # |0.55 - 0.5| / 0.55 = 0.09 <= 0.2
    assert st["values"] == [9.0, 1.0, 0.5, 0.55]


def test_two_grids_have_no_order():
    st = convergence.study([32, 64], [1.0, 1.1], tolerance=0.01)
    assert np.isnan(st["order"]) and not st["converged"]
