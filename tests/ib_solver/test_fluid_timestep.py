"""Time-step limits and variable-step AB2 weights."""

import numpy as np
import pytest

from ib_solver.fluid.timestep import ab2_weights, convective_dt, viscous_dt


@pytest.mark.parametrize("dt, dt_prev", [(0.1, 0.1), (0.05, 0.2), (0.3, 0.1)])
def test_ab2_weights_extrapolate_linear_data_to_half_step(dt, dt_prev):
    a, b = 2.0, -3.0  # N(t) = a + b t, exact at t + dt/2 for any step ratio
    t = 1.0
    w0, w1 = ab2_weights(dt, dt_prev, True)
    assert w0 * (a + b * t) + w1 * (a + b * (t - dt_prev)) == pytest.approx(a + b * (t + dt / 2))
    assert ab2_weights(dt, dt_prev, False) == (1.0, 0.0)


def test_limits():
    u = [np.array([[1.0, -2.0]]), np.array([[0.5, 0.25]])]
    assert convective_dt(u, 0.1, 0.3) == pytest.approx(0.3 * 0.1 / 2.5)
    assert convective_dt([np.zeros(3)], 0.1, 0.3) == np.inf
    assert convective_dt([np.zeros(3)], 0.1, 0.3, extra_speed=2.0) == pytest.approx(0.015)
    assert viscous_dt(1000.0, 1e-3, 0.01, 3, 1.0) == pytest.approx(1000.0 * 1e-4 / 6e-3)
    assert viscous_dt(1.0, 0.0, 0.1, 2, 1.0) == np.inf


def test_max_abs_one_pass_matches_numpy_and_finds_the_first_nan():
    from ib_solver.fluid.operators import max_abs, where_max_abs

    a = np.random.default_rng(3).standard_normal((17, 9, 5))
    assert max_abs(a) == np.abs(a).max()
    assert where_max_abs(a) == np.unravel_index(int(np.argmax(np.abs(a))), a.shape)
    assert max_abs(np.zeros((4, 4))) == 0.0
    for bad in (np.nan, -np.inf):
        b = a.copy()
        b[3, 2, 1] = bad
        assert max_abs(b) == np.inf
    b[5, 0, 0] = np.nan
    assert where_max_abs(b) == (3, 2, 1)  # the first non-finite value, not the largest
    # non-contiguous views are read as their values
    assert max_abs(a[:, ::2]) == np.abs(a[:, ::2]).max()
