"""Moment, partition-of-unity and sum-of-squares conditions of the IB kernels."""

import numpy as np
import pytest

from ib_solver.ib.kernels import KERNEL_WIDTH, evaluate

SHIFTS = np.linspace(0.0, 1.0, 37)


def _stencil(name, s):
    w = KERNEL_WIDTH[name]
    j = np.arange(int(np.ceil(s - 0.5 * w)) - 1, int(np.ceil(s - 0.5 * w)) + w + 1)
    return j, evaluate(name, s - j)


@pytest.mark.parametrize("name", ["IB_4", "IB_3"])
def test_partition_of_unity_and_first_moment(name):
    for s in SHIFTS:
        j, w = _stencil(name, s)
        assert abs(w.sum() - 1.0) < 1e-14
        assert abs(((s - j) * w).sum()) < 1e-14


def test_ib4_even_odd_and_sum_of_squares():
    for s in SHIFTS:
        j, w = _stencil("IB_4", s)
        assert abs(w[j % 2 == 0].sum() - 0.5) < 1e-14
        assert abs(w[j % 2 == 1].sum() - 0.5) < 1e-14
        assert abs((w**2).sum() - 3.0 / 8.0) < 1e-14


def test_ib3_sum_of_squares():
    for s in SHIFTS:
        _, w = _stencil("IB_3", s)
        assert abs((w**2).sum() - 0.5) < 1e-14


@pytest.mark.parametrize("name,radius", [("IB_4", 2.0), ("IB_3", 1.5)])
def test_support_and_values(name, radius):
    r = np.array([radius, radius + 0.3, -radius - 1.0])
    assert np.all(evaluate(name, r) == 0.0)
    # Exact values at r = 0: IB_4 phi(0) = (3 + 1)/8, IB_3 phi(0) = 2/3.
    assert evaluate(name, np.array([0.0]))[0] == pytest.approx(0.5 if name == "IB_4" else 2 / 3)
    # Continuity at the breakpoints.
    for b in (1.0,) if name == "IB_4" else (0.5,):
        lo, hi = evaluate(name, np.array([b - 1e-10, b + 1e-10]))
        assert abs(lo - hi) < 1e-8


def test_unknown_kernel_refused():
    from undulate_shared.validation import ParameterError

    with pytest.raises(ParameterError, match="kernel"):
        evaluate("IB_5", np.zeros(1))
