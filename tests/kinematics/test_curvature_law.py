import math

import numpy as np
import pytest

from kinematics.curvature_law import CurvatureLaw, Gait
from kinematics.gaits import GAITS, get_gait
from undulate_shared.validation import ParameterError


def test_named_gaits_are_the_papers():
    assert GAITS["G0"].params == (1.29, 0.52, 5.43, 4.28, 1.52)
    assert GAITS["G1"].params == (1.51, 0.48, 5.74, 2.73, 1.44)
    assert GAITS["G1"].as_dict()["tau_tail"] == 1.44


@pytest.mark.parametrize(
    "params, name",
    [((1, 1, 1, 1, 1.3), "tau_tail"), ((1, 1, 1, 1, 1.8), "tau_tail"),
     ((1, -0.1, 1, 1, 1.5), "K1"), ((1, 1, 1, 7.0, 1.5), "K3")],
)
def test_bad_parameters_are_refused_by_name(params, name):
    with pytest.raises(ParameterError, match=name):
        Gait(*params)


def test_unknown_gait_and_missing_results():
    with pytest.raises(ParameterError, match="gait"):
        get_gait("G7")
    with pytest.raises(ParameterError, match="results"):
        get_gait("G2")


def test_cubic_passes_through_control_points():
    L = 2.0
    law = CurvatureLaw(GAITS["G0"], L=L)
    s = np.array([0.0, L / 3, 2 * L / 3, L])
    np.testing.assert_allclose(law.amplitude(s), np.array(GAITS["G0"].params[:4]) / L, rtol=1e-13)


def test_kappa_formula_and_ramp():
    g = GAITS["G1"]
    law = CurvatureLaw(g, L=1.0, f=2.0)
    s, t = 0.4, 0.3
    K = law.amplitude(s)
    expected = K * math.sin(2 * math.pi * (2.0 * t - s * g.tau_tail)) * math.tanh(math.pi * 2.0 * t)
    assert law.kappa(s, t) == pytest.approx(expected, rel=1e-14)
    assert law.kappa(s, 0.0) == 0.0
    off = CurvatureLaw(g, L=1.0, f=2.0, ramp=False)
    assert off.kappa(s, t) == pytest.approx(expected / math.tanh(2 * math.pi * t), rel=1e-13)


@pytest.mark.parametrize("ramp", [True, False])
def test_kappa_t_matches_centred_differences(ramp):
    law = CurvatureLaw(GAITS["G0"], L=1.0, f=1.5, ramp=ramp)
    s = np.linspace(0, 1, 11)[:, None]
    t = np.array([0.05, 0.2, 0.7])[None, :]
    errs = []
    for dt in (1e-3, 5e-4):
        fd = (law.kappa(s, t + dt) - law.kappa(s, t - dt)) / (2 * dt)
        errs.append(np.abs(fd - law.kappa_t(s, t)).max())
    assert errs[1] < 1e-5 * np.abs(law.kappa_t(s, t)).max()
    assert math.log2(errs[0] / errs[1]) > 1.8
