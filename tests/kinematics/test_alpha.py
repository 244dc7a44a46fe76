import math

import numpy as np
import pytest

from kinematics.alpha import (
    AlphaSettings,
    Evaluator,
    alpha,
    alpha_all_frames,
    min_self_distance,
    spectral_angle,
)
from kinematics.backbone import integrate_fine
from kinematics.curvature_law import Gait
from kinematics.frames import FRAMES
from kinematics.gaits import GAITS
from undulate_shared.validation import ParameterError

from .helpers import ConstantCurvature


def linear_theory_alpha(eps, tau, frame="head", n_s=4001, n_t=64, sign=1.0):
    """Small-amplitude α for K(s) = eps (constant), no ramp, L = f = 1.

    θ is exact (closed form), v = y_t = ∫θ_t ds is linearised (cos θ ≈ 1) and
    the frames are linearised about the straight body (q_x = s - 1/2): in the
    com frame v -> v - mean(v); in the momentum-free frame also
    v -> v - ω q_x with ω = ∫q_x v ds / ∫q_x² ds (the rotation of θ and the
    heading constant drop out at this order because ∫v ds = 0 there). An
    independent calculation, correct to O(eps^4). ``sign=-1`` reverses the wave.
    """
    s = np.linspace(0, 1, n_s)[None, :]
    t = (np.arange(n_t) / n_t)[:, None]
    ph = 2 * np.pi * (t - sign * tau * s)
    th = sign * eps / (2 * np.pi * tau) * (np.cos(ph) - np.cos(2 * np.pi * t))
    th_t = sign * eps / tau * (-np.sin(ph) + np.sin(2 * np.pi * t))
    ds = s[0, 1] - s[0, 0]

    def integral(a):
        return (0.5 * (a[:, 1:] + a[:, :-1]) * ds).sum(1)

    v = np.concatenate([np.zeros((n_t, 1)), np.cumsum(0.5 * (th_t[:, 1:] + th_t[:, :-1]) * ds, 1)], 1)
    if frame in ("com", "momentum-free"):
        v = v - integral(v)[:, None]
    if frame == "momentum-free":
        q = s - 0.5
        v = v - (integral(q * v) / integral(q * q + 0 * v))[:, None] * q
    return -integral(v * th).mean()


class ReversedWave:
    """K(s) = eps, wave running tail to head: κ = eps sin(2π(t + τ s)) (not a Gait)."""

    def __init__(self, eps, tau):
        self.eps, self.tau, self.L, self.f, self.ramp = eps, tau, 1.0, 1.0, False

    def kappa(self, s, t):
        return self.eps * np.sin(2 * np.pi * (t + self.tau * s))

    def kappa_t(self, s, t):
        return 2 * np.pi * self.eps * np.cos(2 * np.pi * (t + self.tau * s))


@pytest.mark.parametrize("frame", FRAMES)
@pytest.mark.parametrize("tau", [1.4, 1.6])
def test_small_amplitude_limit(tau, frame):
    eps = 0.02
    ref = linear_theory_alpha(eps, tau, frame)
    got = alpha(Gait(eps, eps, eps, eps, tau), frame, n_s=256, n_t=32, ramp=False)
    assert ref > 0
    assert got == pytest.approx(ref, rel=2e-5)


def test_sign_convention_reversed_wave_is_negative():
    eps, tau = 0.02, 1.5
    settings = AlphaSettings(n_s=256, n_t=32, t0_periods=0.0, n_contact=256)
    got = alpha_all_frames(ReversedWave(eps, tau), settings)
    for fr in FRAMES:
        ref = linear_theory_alpha(eps, tau, fr, sign=-1.0)
        assert ref < 0 and got[fr] < 0
        assert got[fr] == pytest.approx(ref, rel=2e-5)


def test_alpha_positive_and_ordered_in_every_frame():
    for fr in FRAMES:
        a0, a1 = alpha(GAITS["G0"], fr), alpha(GAITS["G1"], fr)
        assert 0 < a0 < a1, fr


@pytest.mark.parametrize("frame", FRAMES)
def test_alpha_independent_of_resolution(frame):
    g = GAITS["G0"]
    ref = alpha(g, frame, n_s=512, n_t=64)
    assert alpha(g, frame, n_s=128, n_t=32) == pytest.approx(ref, rel=1e-5)
    assert alpha(g, frame, n_s=256, n_t=48) == pytest.approx(ref, rel=1e-6)
    # later period, ramp saturated: same value
    assert alpha(g, frame, n_s=512, n_t=64, t0_periods=7) == pytest.approx(ref, rel=1e-10)
    # ramp off gives the saturated value too
    assert alpha(g, frame, n_s=512, n_t=64, ramp=False) == pytest.approx(ref, rel=1e-10)


def test_chain_mean_converges_to_continuum():
    g = GAITS["G1"]
    cont = alpha(g, "head", n_s=512, n_t=32)
    errs = [abs(alpha(g, "head", n_s=512, n_t=32, n_body=n) - cont) for n in (20, 40, 80)]
    assert errs[2] < 1e-4 * cont
    assert math.log2(errs[1] / errs[2]) > 1.8  # midpoint rule: second order


def test_alpha_scales_with_L_f():
    g = GAITS["G0"]
    assert alpha(g, "com", L=0.2, f=3.0) == pytest.approx(alpha(g, "com"), rel=1e-10)


def test_spectral_angle_exact_for_trig():
    n, T = 32, 2.0
    t = np.arange(n) * T / n
    w = 2 * np.pi / T
    psi = spectral_angle(np.cos(3 * w * t) + 0.5, T)
    expected = np.sin(3 * w * t) / (3 * w) + 0.5 * t
    np.testing.assert_allclose(psi - psi[0], expected - expected[0], atol=1e-13)


def test_self_distance_of_closed_circle_and_straight_body():
    circle = integrate_fine(ConstantCurvature(2 * np.pi), np.array([0.0]), 128)
    assert min_self_distance(circle, 1.0, 0.15, 64) < 1e-6
    straight = integrate_fine(ConstantCurvature(0.0), np.array([0.0]), 128)
    d = min_self_distance(straight, 1.0, 0.15, 64)
    assert d == pytest.approx(0.15625, rel=1e-12)  # smallest grid separation above the gap


def test_evaluator_flags_infeasible():
    ev = Evaluator(AlphaSettings(clearance=0.2))
    assert not ev.feasible(GAITS["G0"].params)
    ev2 = Evaluator(AlphaSettings())
    assert ev2.feasible(GAITS["G0"].params)


def test_bad_alpha_settings():
    with pytest.raises(ParameterError, match="frame"):
        alpha(GAITS["G0"], "tail")
    with pytest.raises(ParameterError, match="n_t"):
        AlphaSettings(n_t=-3)
    with pytest.raises(ParameterError, match="n_s"):
        AlphaSettings(n_s=33)


def test_mass_weighted_frames():
    from kinematics.backbone import integrate_fine, quadrature_weights
    from kinematics.body import line_density
    from kinematics.curvature_law import CurvatureLaw
    from kinematics.frames import momenta, to_frame

    law = CurvatureLaw(GAITS["G1"])
    a = alpha_all_frames(law, AlphaSettings(mass="ibamr2d"))
    a_uniform = alpha_all_frames(law, AlphaSettings())
    assert a["head"] == a_uniform["head"]  # the head frame does not depend on the mass
    assert abs(a["com"] / a_uniform["com"] - 1) > 1e-3
    # independent evaluation of the com frame with the eel's masses
    t = 5.0 + np.arange(32) / 32
    fine = integrate_fine(law, t, 128)
    q = quadrature_weights(fine.s)
    m = q * line_density(fine.s, 1.0, "ibamr", 2)
    com = to_frame(fine, "com", m)
    assert np.abs(momenta(com, m)[0]).max() < 1e-15
    expected = -((com.y_t * com.theta * q).sum(1) / q.sum()).mean()
    assert a["com"] == pytest.approx(expected, rel=1e-12)
    with pytest.raises(ParameterError, match="mass"):
        AlphaSettings(mass="tuna")


@pytest.mark.parametrize("name", ["G0", "G1"])
def test_momentum_free_alpha_is_head_tail_symmetric(name):
    """Reversing K (K0..K3 -> K3..K0) gives the body-reversed, time-reversed motion
    (up to a phase shift). The momentum-free frame knows no head, and reversing both
    s and t keeps v φ, so α there must not change; the head frame has no such symmetry."""
    p = GAITS[name].params
    rev = Gait(p[3], p[2], p[1], p[0], p[4])
    a = alpha(GAITS[name], "momentum-free", n_s=256, n_t=32)
    b = alpha(rev, "momentum-free", n_s=256, n_t=32)
    assert b == pytest.approx(a, rel=1e-9)
    assert abs(alpha(rev, "head") / alpha(GAITS[name], "head") - 1) > 0.5
