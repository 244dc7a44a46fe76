"""Passive swimming (Eqs. 25-45): analytic steady speeds against direct integration."""

import math

import numpy as np
import pytest

from reduced_model import passive
from reduced_model.flow import ExternalFlow
from undulate_shared.validation import ParameterError

F0, TAU0, OMEGA = 10e-3, 10e-6, 1.0


@pytest.fixture(scope="module")
def link():
    return passive.RigidLink(L=0.2, radius=0.01)


def test_steady_responses_solve_eqs_26_27(link):
    """The coefficients a, b, c, d make Eqs. (28), (30) exact periodic solutions."""
    a, b, c, d = passive.steady_coefficients(link, F0, TAU0, OMEGA)
    assert min(a, b, c, d) > 0
    th = 0.7
    t = np.linspace(0, 7, 50)
    x = OMEGA * t + th
    phi = -a * np.cos(x) + b * np.sin(x)
    dphi = OMEGA * (a * np.sin(x) + b * np.cos(x))
    ddphi = OMEGA**2 * (a * np.cos(x) - b * np.sin(x))
    np.testing.assert_allclose(link.I * ddphi + link.bphi * dphi, TAU0 * np.cos(x),
                               atol=1e-12 * TAU0)
    v = c * np.cos(OMEGA * t) + d * np.sin(OMEGA * t)
    dv = OMEGA * (-c * np.sin(OMEGA * t) + d * np.cos(OMEGA * t))
    np.testing.assert_allclose(link.m * dv + link.b_perp * v, F0 * np.cos(OMEGA * t),
                               atol=1e-12 * F0)
    assert np.max(np.abs(phi)) > 0


@pytest.mark.parametrize("vartheta", [-2.5, -1.0, 0.4, 1.3, 2.8])
def test_eq33_matches_direct_integration(link, vartheta):
    run = passive.simulate_forced_link(link, F0, TAU0, OMEGA, vartheta, periods=160,
                                       samples_per_period=32)
    expect = passive.analytic_speed(link, F0, TAU0, OMEGA, vartheta)
    assert abs(expect) > 1e-5  # not a trivially small case
    assert abs(run.U - expect) < 1e-5 * abs(expect) + 1e-12


def test_zero_speed_at_theta2_minus_theta1(link):
    th0 = passive.zero_speed_phase(link, F0, TAU0, OMEGA)
    h_scale = np.max(np.abs(passive.analytic_speed(link, F0, TAU0, OMEGA, np.linspace(-np.pi, np.pi, 181))))
    assert abs(passive.analytic_speed(link, F0, TAU0, OMEGA, th0)) < 1e-12 * h_scale
    assert abs(passive.analytic_speed(link, F0, TAU0, OMEGA, th0 + np.pi)) < 1e-12 * h_scale
    # the simulated link indeed does not swim there (relative to the peak speed)
    run = passive.simulate_forced_link(link, F0, TAU0, OMEGA, th0, periods=160, samples_per_period=32)
    assert abs(run.U) < 1e-5 * h_scale
    # and the speed changes sign across it
    eps = 0.05
    assert (passive.analytic_speed(link, F0, TAU0, OMEGA, th0 - eps)
            * passive.analytic_speed(link, F0, TAU0, OMEGA, th0 + eps)) < 0


def test_link_in_flow_eq41(link):
    flow = ExternalFlow(A_f=0.1, f=1 / (2 * math.pi), wavelength=10 * link.L)
    run = passive.simulate_link_in_flow(link, flow, periods=160, samples_per_period=64)
    pred = passive.flow_link_prediction(link, flow)
    assert abs(pred) > 0
    # analytic steady responses + Eq. 41 against the simulated mean speed
    assert abs(run.U - pred) < 2e-3 * abs(pred)
    # Eq. 41 from the run's own averages closes the axial budget with the inertia term
    closed = run.extra["U_eq41"] - run.extra["inertia_term"]
    assert abs(closed - run.U) < 5e-4 * abs(run.U)  # trapezoid quadrature of the products


def test_flexible_body_in_flow_eq45_budget():
    """Eq. 45 from the run's averages, plus the axial inertia term, gives the simulated speed."""
    from reduced_model.params import TABLE1

    flow = ExternalFlow(A_f=0.1, f=1 / (2 * math.pi), wavelength=0.1)
    run = passive.flexible_body_in_flow(TABLE1.replace(N=10, drag="lighthill"), flow, periods=3,
                                        samples_per_period=128)
    assert run.U > 0  # the body drifts along with the flow wave (+x)
    assert abs(run.U_eq45 - run.inertia_term - run.U) < 5e-4 * abs(run.U)
    assert run.result.params.f == flow.f


def test_flow_terms_match_quadrature(link):
    """Eq. 36 and 37 closed forms (flow module) against direct quadrature over the link."""
    flow = ExternalFlow(A_f=0.1, f=0.3, wavelength=0.37)
    xc, t, h = 0.037, 0.4, link.L
    s = np.linspace(-h / 2, h / 2, 20001)
    vy = flow.velocity(xc + s, t)
    vavg, _, tauf, _ = flow.link_terms(np.array([xc]), t, h, np.array([link.b_perp]))
    np.testing.assert_allclose(vavg[0], np.trapezoid(vy, s) / h, rtol=1e-7)
    np.testing.assert_allclose(tauf[0], np.trapezoid(link.b_perp * vy * s, s) / h, rtol=1e-6)


def test_bad_parameters_are_refused_by_name(link):
    with pytest.raises(ParameterError, match="radius"):
        passive.RigidLink(radius=-1)
    with pytest.raises(ParameterError, match="Omega"):
        passive.analytic_speed(link, F0, TAU0, 0.0, 0.1)
    with pytest.raises(ParameterError, match="F0"):
        passive.simulate_forced_link(link, -1.0, TAU0, OMEGA, 0.1)
    with pytest.raises(ParameterError, match="periods"):
        passive.simulate_forced_link(link, F0, TAU0, OMEGA, 0.1, periods=1)
    with pytest.raises(ParameterError, match="flow"):
        passive.simulate_link_in_flow(link, None)
