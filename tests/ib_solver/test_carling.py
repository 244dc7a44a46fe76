"""The Carling midline (kinematics.carling), the eel body built on it, the body.kinematics
key and the eel2d-carling case.

References are independent of the code under test: the lateral displacement is written out
again here from Carling, Williams & Bowtell (1998) / IBAMR's eel2d ``body_shape_equation``,
the axial position is integrated by SciPy's adaptive ``quad`` from ``ds^2 = dx^2 + dy^2``,
and rates are checked against centred differences in time.
"""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from ib_solver.ib.bodies import EelBody
from ib_solver.run.cases import get_case
from ib_solver.run.config import DEFAULTS, apply_overrides, merge, validate
from kinematics.body import lattice
from kinematics.carling import CarlingKinematics
from kinematics.curvature_law import CurvatureLaw
from kinematics.gaits import GAITS
from undulate_shared.validation import ParameterError


def Y_ref(s, t, L=1.0, f=1.0):
    """0.125 L ((s/L + 0.03125)/1.03125) sin(2 pi (s/L - f t))."""
    return 0.125 * L * ((s / L + 0.03125) / 1.03125) * np.sin(2 * np.pi * (s / L - f * t))


def Ys_ref(s, t, L=1.0, f=1.0):
    ph = 2 * np.pi * (s / L - f * t)
    return 0.125 / 1.03125 * (np.sin(ph) + (s / L + 0.03125) * 2 * np.pi * np.cos(ph))


@pytest.mark.parametrize("t", [0.0, 0.37, 1.81])
def test_inextensible_midline_against_quadrature(t):
    L, f = 1.3, 0.8
    kin = CarlingKinematics(L=L, f=f)
    s = np.linspace(0.0, L, 27)
    m = kin.midline(s, t)
    np.testing.assert_allclose(m.y, Y_ref(s, t, L, f), atol=1e-14)
    x_ref = [quad(lambda u: math.sqrt(1 - Ys_ref(u, t, L, f) ** 2), 0.0, sk,
                  epsabs=1e-13, epsrel=1e-13)[0] for sk in s]
    np.testing.assert_allclose(m.x, x_ref, atol=1e-10 * L)
    np.testing.assert_allclose(np.sin(m.theta), Ys_ref(s, t, L, f), atol=1e-13)


def test_inextensible_midline_keeps_its_length():
    """Unit speed |r_s| = 1 to the quadrature's error: cubic Hermite interpolation between the
    nodes of the fine grid, fourth order in L / n_fine (1.4e-8 at the default 1024)."""
    s = np.linspace(0.0, 1.0, 4001)
    h = s[1] - s[0]

    def d(a):      # fourth-order centred differences in s (error ~1e-12 here)
        return (a[:-4] - 8 * a[1:-3] + 8 * a[3:-1] - a[4:]) / (12 * h)

    for t in (0.1, 0.6):
        errs = []
        for n_fine in (1024, 2048):
            m = CarlingKinematics(n_fine=n_fine).midline(s, t)
            errs.append(np.abs(np.hypot(d(m.x), d(m.y)) - 1.0).max())
        assert errs[0] < 3e-8 and errs[1] < errs[0] / 8          # fourth order
        assert abs(np.hypot(np.diff(m.x), np.diff(m.y)).sum() - 1.0) < 1e-6  # chord sum
        # the axial extent shrinks as the body bends
        assert m.x[-1] < 0.96


def test_tail_amplitude_and_peak_speed():
    # y and y_t are exact at any n_fine (only x and x_t are integrated): a coarse one is quick
    kin = CarlingKinematics(n_fine=64)
    t = np.linspace(0.0, 1.0, 2001)
    states = [kin.midline(np.array([0.0, 1.0]), tk) for tk in t]
    tail = np.array([m.y[-1] for m in states])
    vel = np.array([m.y_t[-1] for m in states])
    assert abs(tail.max() - 0.125) < 1e-6 and abs(tail.min() + 0.125) < 1e-6
    assert abs(np.abs(vel).max() - 0.785398) < 1e-5
    assert kin.tail_speed == pytest.approx(2 * math.pi * 0.125)


@pytest.mark.parametrize("kind", ["inextensible", "graph"])
def test_rates_are_the_time_derivatives(kind):
    kin = CarlingKinematics(ramp=True, midline_kind=kind)
    s = np.linspace(0.0, 1.0, 41)
    t, dt = 0.43, 1e-4
    m, mp, mm = kin.midline(s, t), kin.midline(s, t + dt), kin.midline(s, t - dt)
    for name in ("x", "y", "theta"):
        fd = (getattr(mp, name) - getattr(mm, name)) / (2 * dt)
        np.testing.assert_allclose(getattr(m, name + "_t"), fd, atol=1e-6)


def test_graph_midline_is_ibamrs():
    kin = CarlingKinematics(midline_kind="graph")
    s = np.linspace(0.0, 1.0, 11)
    m = kin.midline(s, 0.3)
    np.testing.assert_array_equal(m.x, s)
    np.testing.assert_allclose(m.y, Y_ref(s, 0.3), atol=1e-15)
    assert np.all(m.theta == 0) and np.all(m.x_t == 0)
    # IBAMR's deformation velocity: -0.785 ((s + 0.03125)/1.03125) cos(2 pi s - 2 pi t)
    np.testing.assert_allclose(
        m.y_t, -2 * np.pi * 0.125 * (s + 0.03125) / 1.03125 * np.cos(2 * np.pi * (s - 0.3)),
        atol=1e-14)


def test_ramp_starts_straight():
    m = CarlingKinematics(ramp=True).midline(np.linspace(0, 1, 5), 0.0)
    assert np.all(m.y == 0)


def test_bad_parameters():
    with pytest.raises(ParameterError, match="^L must"):
        CarlingKinematics(L=-1.0)
    with pytest.raises(ParameterError, match="midline_kind"):
        CarlingKinematics(midline_kind="stretchy")
    with pytest.raises(ParameterError, match="n_fine must be even"):
        CarlingKinematics(n_fine=33)


def test_eel_body_with_carling_midline():
    h = 1.0 / 64
    kin = CarlingKinematics()
    body = EelBody(kin, h, 2, [5.0, 2.0])
    ref = EelBody(CurvatureLaw(GAITS["G0"]), h, 2, [5.0, 2.0])
    assert body.n_points == ref.n_points == lattice(1.0, h, 2).n_pts   # the same body
    for t in (0.0, 0.55):
        q, q_t = body.shape(t)
        w = body.dV / body.dV.sum()
        # centred on the centre of mass, deformation without net linear momentum
        assert np.abs(w @ q).max() < 1e-14 and np.abs(w @ q_t).max() < 1e-14
        dt = 1e-5
        fd = (body.shape(t + dt)[0] - body.shape(t - dt)[0]) / (2 * dt)
        np.testing.assert_allclose(q_t, fd, atol=1e-6)
    # the midline points: one per section, head to tail, on the Carling midline
    idx = body.midline_index
    np.testing.assert_allclose(body.midline_s, body.lattice.sections)
    X, _ = body._head_frame(0.3)
    np.testing.assert_allclose(X[idx, 1], Y_ref(body.midline_s, 0.3), atol=1e-14)


def _cfg(**over):
    cfg = merge(DEFAULTS, get_case("eel2d-carling"))
    return apply_overrides(cfg, over)


def test_case_and_kinematics_key():
    cfg = validate(_cfg())
    b = cfg["body"]
    assert b["kinematics"] == "carling" and b["ramp"] is False
    assert cfg["fluid"]["mu"] == pytest.approx(0.785 / 5609)
    assert cfg["resolution"] == 256 and cfg["amr"]["levels"] == 4
    assert cfg["_n"] == [32, 16]                         # coarsest L/4 over 8 L x 4 L
    with pytest.raises(ParameterError, match="body.kinematics"):
        validate(_cfg(**{"body.kinematics": "sine"}))
    c3 = merge(DEFAULTS, get_case("eel3d"))
    c3["body"]["kinematics"] = "carling"
    with pytest.raises(ParameterError, match="body.kinematics.*dim = 2"):
        validate(c3)
    # the default body keeps the curvature law
    assert validate(merge(DEFAULTS, get_case("eel2d")))["body"]["kinematics"] == "curvature"


@pytest.mark.slow
def test_carling_eel_swims_forward_steadily():
    """Finest L/32 (coarsest L/8, one ratio 4), 4 periods: it swims head first, its speed
    settles (the last two periods within 5 %) and its slip ratio is below 1 (~3 CPU-min)."""
    from ib_solver.run.simulation import Simulation

    cfg = _cfg(**{"resolution": 32, "amr.levels": 2, "amr.ratios": [4],
                  "amr.vorticity_thresholds": [0.5], "time.t_end": 4.0,
                  "output.points_interval": 0.02, "fluid.workers": 1})
    s = Simulation(cfg).run(progress=False)
    u = s["U_axial_over_Uw_periods"]
    assert len(u) == 4 and all(x > 0.05 for x in u[1:])
    assert abs(u[-1] - u[-2]) < 0.05 * u[-1]
    assert 0.0 < s["slip_ratio"] < 1.0
    assert s["U_over_U_tail"] == pytest.approx(u[-1] / (2 * math.pi * 0.125), rel=1e-12)


def test_wave_speed_of_the_prescribed_midline():
    """Without recoil the crossings of Y(s, t) run at exactly lambda f = L f in arclength
    (kinematics.wave on the kinematics itself, drifting at 0.4 L f)."""
    from kinematics.wave import wave_speed

    kin = CarlingKinematics()
    s = (np.arange(128) + 0.5) / 128
    t = np.arange(0.0, 2.0 + 1e-9, 0.02)
    states = [kin.midline(s, tk) for tk in t]
    x = np.array([m.x for m in states]) - 0.4 * t[:, None]
    y = np.array([m.y for m in states])
    w = wave_speed(t, x, y, 1.0, s=s)
    assert abs(w.V_arclength - 1.0) < 2e-4
    assert abs(w.U - 0.4) < 1e-12
    # along the axis the wave is slower by the body's mean axial extent over its length
    extent = np.mean([m.x[-1] - m.x[0] for m in states]) / (s[-1] - s[0])
    assert abs(w.V_body - extent) < 0.02


def test_wave_summary_of_drifting_body_points():
    """The summary's slip ratio from a body's lattice points: the prescribed midline (no
    recoil) drifting at 0.3 L f toward -x, frames lagging their nominal times as the run's do."""
    from ib_solver.run.summaries import wave_summary

    body = EelBody(CarlingKinematics(), 1.0 / 32, 2, [5.0, 2.0])
    lag = 0.004 * np.random.default_rng(1).random(150)
    lag[0] = 0.0                                   # the first frame at t = 0, the last at t_end
    t = np.append(np.arange(0.0, 3.0, 0.02) + lag, 3.0)
    pts = np.array([body._head_frame(tk)[0] - [0.3 * tk, 0.0] for tk in t])
    out = wave_summary(t, pts, body, 1.0, 1.0)
    assert abs(out["wave_speed_arclength_over_Lf"] - 1.0) < 2e-3
    # (the midline points' centroid oscillates; its value at the window's start is linearly
    # interpolated between frames 0.02 s apart)
    assert abs(out["wave_U_over_Lf"] - 0.3) < 1e-4
    assert out["slip_ratio"] == pytest.approx(out["wave_U_over_Lf"] / out["wave_speed_over_Lf"],
                                              rel=1e-12)
    assert len(out["slip_ratio_periods"]) == 3
    assert all(abs(x - out["slip_ratio"]) < 0.01 for x in out["slip_ratio_periods"])
