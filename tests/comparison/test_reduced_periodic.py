"""Floquet multipliers of the comparison's stiff Taylor-drag chain (issue 30).

The chain of ``comparison.reduced`` (config/config.yaml: K = 1e5 N/m, EJ = 10 N m^2,
damping time 0.01 s, Taylor drag C_N = 1, link radius floored at 0.004 L; here N = 10) has
tail links of 1.2e-4 kg whose penalty springs oscillate at ~1e4-4e4 rad/s.  There the
exponential midpoint rule on the variational equations gives spurious multipliers (7.4 at
40 steps, 35 at 80, 15 at 160; the accurate map has none above 0.93), which made the
orbit look unstable.  The solver now refutes them with the accurate one-period map and
takes the leading multipliers from an Arnoldi iteration on it.  Expected values come from
the march (``sweeps.settle``, as ``run_reduced`` marches) and from marching the perturbed
orbit, never from the periodic solver.  About 6 s.
"""

import numpy as np
import pytest

from comparison.config import ReducedSettings
from comparison.reduced import eel_chain
from kinematics.gaits import get_gait
from reduced_model import sweeps
from reduced_model.actuation import CurvatureLawActuation
from reduced_model.periodic import (
    PeriodicSettings,
    _Shooter,
    gauge_reduce,
    periodic_orbit,
    steady_actuation,
)
from reduced_model.simulate import simulate

# the comparison.reduced block of config/config.yaml, with N = 10
STIFF = ReducedSettings(N=10, EJ=10.0, damping_time=0.01, K=1.0e5, drag="taylor", C_N=1.0,
                        min_radius=0.004, periods=10, max_periods=120, tol=1.0e-3,
                        samples_per_period=50, rtol=1.0e-6)


@pytest.fixture(scope="module")
def stiff_g0():
    """The G0 chain marched as run_reduced marches it, and its orbit from the march's end
    with the comparison's solver settings (comparison.reduced.periodic_speed)."""
    p = eel_chain(STIFF)
    act = CurvatureLawActuation(get_gait("G0"), ramp=True)
    pieces, _, _, ok = sweeps.settle(p, act, STIFF.periods, STIFF.samples_per_period,
                                     STIFF.rtol, STIFF.max_periods, STIFF.tol)
    assert ok
    us = np.concatenate([sweeps._period_speeds(r) for r in pieces])
    st = PeriodicSettings(rtol=STIFF.rtol, tol=max(3e-5, 30 * STIFF.rtol), escape_periods=0)
    pr = periodic_orbit(p, act, st, initial=pieces[-1].state(-1))
    return p, act, pieces, us, pr


def test_variational_multipliers_of_the_stiff_chain_are_spurious(stiff_g0):
    """The old estimate: the exponential midpoint monodromy at the orbit puts a multiplier
    far above 1 at 40 and 80 steps, whose eigenvector the accurate map does not repeat."""
    p, act, _, _, pr = stiff_g0
    sh = _Shooter(p, steady_actuation(act), 1e-6, 40, 1e9)
    z = pr.state0.reshape(-1)
    for n in (40, 80):
        sh.var_steps = n
        per = sh.period(z, dense=True)
        A = sh.Q.T @ sh.reduce_jacobian(per.y_end) @ sh.monodromy(per) @ sh.Q
        lam, Y = np.linalg.eig(A)
        i = int(np.argmax(np.abs(lam)))
        assert abs(lam[i]) > 2.0
        st = PeriodicSettings()
        assert sh.pair_residual(z, lam[i], Y[:, i], st.fd_rtol, st.fd_step) > 0.9


def test_stiff_chain_orbit_is_stable_with_the_marchs_approach_ratio(stiff_g0):
    """With floquet_method="auto" the spurious variational multiplier is refuted and the
    Arnoldi multipliers are below 1; the speed's approach ratio of the march (its
    per-period changes, 0.909) is one of them within 2e-3."""
    _, _, _, us, pr = stiff_g0
    assert pr.converged and pr.refuted and pr.variational_max_multiplier > 1.5
    assert pr.floquet_method == "arnoldi" and pr.stable
    assert 0.9 < pr.max_multiplier < 0.95
    assert pr.ritz_residual <= PeriodicSettings().krylov_tol
    assert pr.floquet_check < 0.01  # the leading Ritz pair, with the full map
    d = np.diff(us)
    ratio = float(np.median(d[-10:] / d[-11:-1]))
    assert np.min(np.abs(np.abs(pr.multipliers[:3]) - ratio)) < 2e-3


def test_stiff_chain_leading_multiplier_is_the_perturbed_marchs(stiff_g0):
    """The leading multiplier (0.929) belongs to a mode that the march from rest hardly
    excites; two marches from the orbit perturbed by +- a smooth random perturbation
    (angles and angular velocities, joints closed) approach each other by it per period."""
    p, act, _, _, pr = stiff_g0
    sh = _Shooter(p, steady_actuation(act), 1e-6, 40, 1e9)
    z = pr.state0.reshape(-1)
    v = sh.Q @ sh.smooth_start(z)
    dv = 1e-3 * sh.norm(z) / sh.norm(v) * v
    runs = [simulate(p, actuation=steady_actuation(act), periods=16, samples_per_period=4,
                     rtol=1e-7, initial=(z + s * dv).reshape(p.N, 6)) for s in (1.0, -1.0)]
    zs = [gauge_reduce(np.stack([r.state(4 * k).reshape(-1) for k in range(17)]), sh.w)[0]
          for r in runs]
    n = np.array([sh.norm(a - b) for a, b in zip(zs[0], zs[1], strict=True)])
    assert n[-1] / n[-2] == pytest.approx(pr.max_multiplier, abs=3e-3)


def test_stiff_chain_orbit_speed_is_the_settled_marchs(stiff_g0):
    """The orbit's speed is the march's plus its remaining settling (geometric tail of the
    per-period changes), well outside the march's last value: the solve does not stop at
    the march's end (the tolerance is tightened by the leading multiplier first)."""
    p, _, pieces, us, pr = stiff_g0
    res = pieces[-1]
    heading = float(res.phi[res.last_period().start] @ (p.m / p.m.sum()))
    U = pr.U_over_Uw_x(heading)
    d = np.diff(us)
    r = d[-1] / d[-2]
    tail = d[-1] * r / (1 - r)
    assert abs(U - (us[-1] + tail)) < 0.05 * abs(tail)
    assert abs(U - us[-1]) > 0.5 * abs(tail)
    assert pr.iterations >= 1 and pr.tol_used < PeriodicSettings().tol
