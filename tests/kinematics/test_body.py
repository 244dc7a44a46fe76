import math

import numpy as np
import pytest
from scipy.integrate import quad

from kinematics.backbone import midline
from kinematics.body import (
    ibamr_eel_halfheight,
    ibamr_eel_halfwidth,
    kk_eel_halfwidth,
    lattice,
    place,
)
from kinematics.curvature_law import CurvatureLaw
from kinematics.gaits import GAITS
from undulate_shared.validation import ParameterError

from .helpers import BreathingArc, ConstantCurvature


def test_profile_values():
    L = 2.0
    assert ibamr_eel_halfwidth(0.04 * L, L) == pytest.approx(0.04 * L)
    assert ibamr_eel_halfwidth(0.5 * L, L) == pytest.approx(0.04 * L * 0.5 / 0.96)
    assert ibamr_eel_halfwidth(L, L) == pytest.approx(0.0)
    assert ibamr_eel_halfheight(0.51 * L, L) == pytest.approx(0.08 * L)
    assert kk_eel_halfwidth(0.95 * L, L) == pytest.approx(0.01 * L)
    assert kk_eel_halfwidth(0.04 * L, L) == pytest.approx(0.04 * L)
    # quadratic mid-body: half way between s_b and s_t
    assert kk_eel_halfwidth(0.495 * L, L) == pytest.approx(0.04 * L - 0.03 * L * 0.25)
    assert ibamr_eel_halfwidth(-0.1, L) == 0 and kk_eel_halfwidth(1.1 * L, L) == 0


def _area(profile, L):
    w = ibamr_eel_halfwidth if profile == "ibamr" else kk_eel_halfwidth
    return quad(lambda s: 2 * w(s, L), 0, L, points=[0.04 * L, 0.95 * L], limit=200)[0]


def _volume(profile, L):
    w = ibamr_eel_halfwidth if profile == "ibamr" else kk_eel_halfwidth
    return quad(lambda s: math.pi * w(s, L) * ibamr_eel_halfheight(s, L), 0, L,
                points=[0.04 * L, 0.95 * L], limit=200)[0]


@pytest.mark.parametrize("profile", ["ibamr", "kk"])
def test_lattice_area_converges_2d(profile):
    exact = _area(profile, 1.0)
    errs = [abs(lattice(1.0, h, 2, profile).n_pts * h**2 - exact) / exact
            for h in (0.008, 0.004, 0.002, 0.001)]
    assert errs[-1] < 0.02
    assert errs[-1] < errs[0] / 3


@pytest.mark.parametrize("profile", ["ibamr", "kk"])
def test_lattice_volume_converges_3d(profile):
    exact = _volume(profile, 1.0)
    errs = []
    for h in (0.01, 0.005, 0.0025):
        lat = lattice(1.0, h, 3, profile)
        assert lat.volume_element == pytest.approx(h**3)
        errs.append(abs(lat.n_pts * lat.volume_element - exact) / exact)
    assert errs[-1] < 0.02
    assert errs[-1] < errs[0] / 2


def test_lattice_points_inside_body():
    lat = lattice(1.0, 0.005, 3, "ibamr")
    w = ibamr_eel_halfwidth(lat.s, 1.0)
    b = ibamr_eel_halfheight(lat.s, 1.0)
    n, z = lat.offset[:, 0], lat.offset[:, 1]
    ok = (w == 0) | (b == 0) | ((n / np.maximum(w, 1e-300)) ** 2 + (z / np.maximum(b, 1e-300)) ** 2 <= 1 + 1e-9)
    assert ok.all()
    assert np.allclose(np.diff(lat.sections), 0.005)


def test_place_on_a_circular_arc():
    k0 = 3.0
    lat = lattice(1.0, 0.01, 2)
    st = midline(ConstantCurvature(k0), np.concatenate([[0], lat.sections, [1]]), 0.0)
    from kinematics.backbone import MidlineState

    sec = MidlineState(lat.sections, 0.0, *(getattr(st, n)[1:-1] for n in
                       ("x", "y", "theta", "x_t", "y_t", "theta_t")))
    X, V = place(lat, sec)
    r = np.hypot(X[:, 0], X[:, 1] - 1 / k0)
    np.testing.assert_allclose(r, 1 / k0 - lat.offset[:, 0], atol=1e-12)
    assert np.abs(V).max() == 0


def test_place_velocities_are_time_derivatives():
    law = BreathingArc()
    lat = lattice(1.0, 0.02, 3)
    s = np.concatenate([[0.0], lat.sections, [1.0]])

    def pv(t):
        m = midline(law, s, t)
        return place(lat, m)

    t, dt = 0.4, 1e-4
    X, V = pv(t)
    Xp, _ = pv(t + dt)
    Xm, _ = pv(t - dt)
    assert X.shape == (lat.n_pts, 3)
    np.testing.assert_allclose(V, (Xp - Xm) / (2 * dt), atol=1e-5)


def test_place_with_swimming_gait_interpolates():
    law = CurvatureLaw(GAITS["G0"])
    lat = lattice(1.0, 0.02, 2)
    fine = midline(law, np.linspace(0, 1, 2001), 5.3)
    coarse_ok = midline(law, np.concatenate([[0], lat.sections, [1]]), 5.3)
    X1, V1 = place(lat, fine)
    from kinematics.backbone import MidlineState

    sec = MidlineState(lat.sections, 5.3, *(getattr(coarse_ok, n)[1:-1] for n in
                       ("x", "y", "theta", "x_t", "y_t", "theta_t")))
    X2, V2 = place(lat, sec)
    assert np.abs(X1 - X2).max() < 1e-6 and np.abs(V1 - V2).max() < 1e-4


def test_lattice_bad_input():
    with pytest.raises(ParameterError, match="h"):
        lattice(1.0, -0.1, 2)
    with pytest.raises(ParameterError, match="dim"):
        lattice(1.0, 0.1, 4)
    with pytest.raises(ParameterError, match="profile"):
        lattice(1.0, 0.1, 2, "tuna")
