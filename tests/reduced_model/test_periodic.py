"""Periodic-orbit solver of the PM chain (reduced_model.periodic) against the marching code.

Sweep points (Table 1 body, N = 40, B = 2.5 cm, travelling wave; config/config.yaml
reduced_model.fig9 / fig12): Fig. 9 at f = 10 Hz (near its peak), Fig. 12 at
E = 10^4.2 Pa (the fourth of logspace(1e3, 1e7, 11)) at f = 2 Hz, and Fig. 9 at 40 Hz,
which the 40-period march flags as not settled.  Every expected value comes from
``sweeps.settle`` / ``simulate`` (marching, the compiled integrator, itself checked
against SciPy's Radau in test_radau.py), never from the periodic solver.  40 Hz is
compared with (a) a march from the solved state, period after period (fast), and (b) a
300-period march from rest, its last period's speed and rotation against the orbit's
within the march's own settling error (slow).
"""

import numpy as np
import pytest

from reduced_model import _kernels as kern
from reduced_model import sweeps
from reduced_model.actuation import NoActuation, TravellingWave
from reduced_model.params import TABLE1
from reduced_model.periodic import (
    PeriodicSettings,
    _Shooter,
    gauge_reduce,
    periodic_orbit,
)
from reduced_model.simulate import simulate, straight_state
from undulate_shared.validation import ParameterError

BASE = TABLE1.replace(N=40, B=0.025)


def _march(p, tol):
    """Marched reference: speed of the last period, its x and |d| forms, the settling error.

    The settling error is the geometric tail of the last per-period changes,
    ``c_last r / (1 - r)`` with ``r`` the ratio of the last two changes (at most 0.95).
    """
    pieces, _, _, ok = sweeps.settle(p, TravellingWave(), 6, 50, 1e-6, 40, tol)
    us = np.concatenate([sweeps._period_speeds(r) for r in pieces])
    d = np.abs(np.diff(us))
    r = min(d[-1] / d[-2], 0.95)
    res = pieces[-1]
    sl = res.last_period()
    w = p.m / p.m.sum()
    heading = float(res.phi[sl.start] @ w)
    dx = res.com_x[sl][-1] - res.com_x[sl][0]
    dy = res.com_y[sl][-1] - res.com_y[sl][0]
    return {"U": res.U_over_Uw(), "Umag": float(np.hypot(dx, dy) * p.f / p.U_w),
            "heading": heading, "err": float(d[-1] * r / (1 - r)), "settled": ok}


def _check_against_march(pr, ref):
    assert pr.converged
    assert pr.residual <= PeriodicSettings().tol
    # the march's lab-frame x speed (its own start-up heading) and the frame-free speed
    bound = max(1e-4 * abs(ref["U"]), 2.0 * ref["err"])
    assert abs(pr.U_over_Uw_x(ref["heading"]) - ref["U"]) <= bound
    assert abs(pr.U_over_Uw - ref["Umag"]) <= bound
    assert abs(pr.rotation) < 1e-5  # symmetric straight-line gait


def test_fig9_point_10hz_matches_march():
    p = BASE.replace(f=10.0)
    ref = _march(p, 1e-4)
    pr = periodic_orbit(p, TravellingWave(), PeriodicSettings(floquet=False))
    _check_against_march(pr, ref)


@pytest.mark.slow
def test_fig12_point_matches_march_and_is_stable():
    """About 15 s (the march reference settles to 1e-5 in ~40 periods at 2 Hz)."""
    p = BASE.replace(E=10 ** 4.2)
    ref = _march(p, 1e-5)
    pr = periodic_orbit(p, TravellingWave(), PeriodicSettings(floquet_reuse_residual=0.0))
    _check_against_march(pr, ref)
    assert pr.floquet_exact
    assert pr.multipliers.size == 6 * p.N - 3
    # a stable gait: the march from rest converges to it
    assert 0.0 < pr.max_multiplier < 1.0


@pytest.mark.slow
def test_fig9_point_40hz_is_a_circling_orbit_of_the_march():
    """40 Hz: the stable gait turns by ~0.064 rad per period (the straight-swimming orbit
    is unstable, the solver escapes it); marching from the solved state (the independent
    code) repeats it period after period.  15-60 s (the escape march and a careful solve)."""
    p = BASE.replace(f=40.0)
    pr = periodic_orbit(p, TravellingWave())
    assert pr.converged and pr.residual <= PeriodicSettings().tol
    assert pr.stable and pr.escaped
    run = simulate(p, actuation=TravellingWave(ramp=False), periods=3, samples_per_period=50,
                   rtol=1e-7, initial=pr.state0)
    n = run.samples_per_period
    w = p.m / p.m.sum()
    X, Y, th = run.com_x[::n], run.com_y[::n], run.phi[::n] @ w
    U = np.hypot(np.diff(X), np.diff(Y)) * p.f / p.U_w
    np.testing.assert_allclose(U, pr.U_over_Uw, rtol=1e-4)
    np.testing.assert_allclose(np.diff(th), pr.rotation, rtol=1e-3)
    assert pr.rotation > 0.05


def test_lighthill_drag_point_matches_march():
    """10-link chain, Lighthill drag, 4 Hz: the march from rest settles slowly (the speed
    approaches its limit by a factor ~0.957 per period); its geometric (Aitken) limit and a
    march from the solved state both give the orbit's speed."""
    p = TABLE1.replace(N=10, drag="lighthill", f=4.0)
    pr = periodic_orbit(p, TravellingWave())
    assert pr.converged and pr.residual <= PeriodicSettings().tol
    # the slow settling mode of the march is the orbit's leading multiplier
    assert abs(pr.max_multiplier) == pytest.approx(0.957, abs=0.01)
    run = simulate(p, actuation=TravellingWave(ramp=False), periods=3, samples_per_period=16,
                   rtol=1e-8, initial=pr.state0)
    X, Y = run.com_x[::16], run.com_y[::16]
    np.testing.assert_allclose(np.hypot(np.diff(X), np.diff(Y)) * p.f / p.U_w, pr.U_over_Uw,
                               rtol=1e-5)
    pieces, _, _, _ = sweeps.settle(p, TravellingWave(), 40, 16, 1e-7)
    us = sweeps._period_speeds(pieces[-1])
    d1, d2 = us[-1] - us[-2], us[-2] - us[-3]
    r = d1 / d2
    limit = us[-1] + d1 * r / (1 - r)
    assert limit == pytest.approx(pr.U_over_Uw, rel=2e-3)
    assert abs(us[-1] - pr.U_over_Uw) > 10 * abs(limit - pr.U_over_Uw)  # far from settled


def test_impossible_case_is_flagged_and_falls_back_to_marching():
    p = TABLE1.replace(N=10, f=4.0)
    st = PeriodicSettings(warmup_periods=1, maxiter=1, tol=1e-9)
    pr = periodic_orbit(p, TravellingWave(), st)
    assert not pr.converged and pr.residual > st.tol and pr.iterations == 1
    pieces, total, change, ok = sweeps.settle(p, TravellingWave(), 2, 16, 1e-5, 2, 1e-3,
                                              method="periodic", periodic=st)
    marched = sweeps.settle(p, TravellingWave(), 2, 16, 1e-5, 2, 1e-3)
    assert pieces[-1].stats["periodic_fallback"] is True
    assert not pieces[-1].stats["periodic"].converged
    assert pieces[-1].U_over_Uw() == pytest.approx(marched[0][-1].U_over_Uw(), rel=1e-12)
    assert change == marched[2] and ok == marched[3]
    info = sweeps._periodic_info(pieces[-1])
    assert info["fallback"] and not info["converged"]


def test_gauge_reduction_removes_rigid_motions():
    p = TABLE1.replace(N=6)
    rng = np.random.default_rng(1)
    y = rng.normal(size=(p.N, 6)) * 0.01
    w = p.m / p.m.sum()
    z, *_ = gauge_reduce(y.reshape(-1), w)
    a, c, s = 0.7, np.cos(0.7), np.sin(0.7)
    g = y.copy()
    g[:, 0], g[:, 1] = c * y[:, 0] - s * y[:, 1] + 0.3, s * y[:, 0] + c * y[:, 1] - 0.2
    g[:, 3], g[:, 4] = c * y[:, 3] - s * y[:, 4], s * y[:, 3] + c * y[:, 4]
    g[:, 2] += a
    zg, X, Y, th = gauge_reduce(g.reshape(-1), w)
    np.testing.assert_allclose(zg, z, atol=1e-14)
    zz = z.reshape(p.N, 6)
    np.testing.assert_allclose([zz[:, 0] @ w, zz[:, 1] @ w, zz[:, 2] @ w], 0.0, atol=1e-15)


@pytest.mark.parametrize("kw", [{"tol": 0.0}, {"tol": 0.5}, {"maxiter": 0}, {"var_steps": 2},
                                {"contraction": 1.0}, {"warmup_periods": 0},
                                {"max_phase": 0.0}, {"max_stall": 0},
                                {"max_var_steps": 10}, {"refine_contraction": 1.0},
                                {"floquet_reuse_residual": 0.5}, {"max_picard": -1},
                                {"escape_periods": -1}, {"conditioning_reference": 1.0},
                                {"floquet_method": "exact"}, {"krylov_vectors": 2},
                                {"krylov_tol": 0.0}, {"krylov_min_modulus": 1.0},
                                {"fd_rtol": 0.0}, {"fd_step": 0.5}, {"refute_residual": 0.0},
                                {"krylov_check": 0.0}])
def test_settings_are_validated(kw):
    with pytest.raises(ParameterError):
        PeriodicSettings(**kw)


def test_sweep_carries_convergence_and_multipliers():
    base = TABLE1.replace(N=8)
    sw = sweeps.frequency_sweep(base, [3.0], periods=2, samples_per_period=16, rtol=1e-5,
                                n_snap=2, method="periodic",
                                periodic=PeriodicSettings(warmup_periods=3))
    assert sw.method == "periodic" and len(sw.periodic) == 1
    info = sw.periodic[0]
    assert info["converged"] and not info["fallback"]
    assert sw.periodic_converged.all() and sw.settled.all()
    assert info["multipliers"].size == 8 and np.isfinite(sw.max_multiplier).all()
    # the recorded period is marched from the orbit, turned to swim along -x
    assert sw.U_over_Uw[0] == pytest.approx(info["U_over_Uw"], rel=1e-4)
    assert sw.last_change[0] <= 1e-4 * abs(sw.U_over_Uw[0])
    with pytest.raises(ParameterError):
        sweeps.frequency_sweep(base, [3.0], method="harmonic")


@pytest.mark.slow
def test_fig9_point_40hz_matches_a_300_period_march():
    """The march from rest settles on the orbit only after hundreds of periods (leading
    multiplier 0.965): after 300 periods its per-period speed |d| f / U_w and rotation
    match the orbit's within the march's own settling error.  20-80 s."""
    p = BASE.replace(f=40.0)
    pr = periodic_orbit(p, TravellingWave())
    run = simulate(p, periods=300, samples_per_period=4, rtol=1e-6)
    w = p.m / p.m.sum()
    X, Y, th = run.com_x[::4], run.com_y[::4], run.phi[::4] @ w
    U = np.hypot(np.diff(X), np.diff(Y)) * p.f / p.U_w
    d = np.abs(np.diff(U))
    r = min(d[-1] / d[-2], 0.99)
    err = d[-1] * r / (1 - r)  # geometric tail of the remaining change
    assert abs(U[-1] - pr.U_over_Uw) <= max(2 * err, 1e-4 * pr.U_over_Uw)
    assert abs(np.diff(th)[-1] - pr.rotation) <= 0.02 * pr.rotation


def test_unstable_orbit_is_not_accepted_by_the_sweep(monkeypatch):
    """A converged but unstable orbit falls back to marching, flagged."""
    from reduced_model import periodic

    p = TABLE1.replace(N=8, f=3.0)
    real = periodic.periodic_orbit

    def unstable(*a, **k):
        pr = real(*a, **k)
        pr.multipliers = np.concatenate([[1.5 + 0j], pr.multipliers[1:]])
        return pr

    monkeypatch.setattr(periodic, "periodic_orbit", unstable)
    st = PeriodicSettings(warmup_periods=3)
    pieces, *_ = sweeps.settle(p, TravellingWave(), 2, 16, 1e-5, 2, 1e-3, method="periodic",
                               periodic=st)
    info = sweeps._periodic_info(pieces[-1])
    assert info["converged"] and not info["stable"]
    assert info["fallback"] and info["method_used"] == "march"


def test_warm_started_sweep_matches_cold():
    """Warm start from the neighbouring point's orbit and chord matrix: same orbits."""
    base = TABLE1.replace(N=8)
    kw = {"periods": 2, "samples_per_period": 16, "rtol": 1e-6, "n_snap": 2,
          "method": "periodic", "periodic": PeriodicSettings(warmup_periods=3)}
    cold = sweeps.stiffness_sweep(base, [2e5, 3e5], **kw)
    try:
        sweeps.WARM_START = True
        warm = sweeps.stiffness_sweep(base, [2e5, 3e5], **kw)
    finally:
        sweeps.WARM_START = False
    assert warm.periodic[1]["warm_started"] and not cold.periodic[1]["warm_started"]
    assert warm.periodic_converged.all() and cold.periodic_converged.all()
    np.testing.assert_allclose(warm.U_over_Uw, cold.U_over_Uw, rtol=1e-4)


# --------------------------------------------------------------------- Arnoldi Floquet


def _joint_gaps(y, h):
    """(N-1, 4) joint gaps of a (6N,) state: positions and their time derivatives."""
    s = y.reshape(-1, 6)
    t = np.stack([np.cos(s[:, 2]), np.sin(s[:, 2])], axis=1)
    wn = s[:, 5, None] * np.stack([-t[:, 1], t[:, 0]], axis=1)
    g = s[1:, 0:2] - s[:-1, 0:2] - 0.5 * h * (t[1:] + t[:-1])
    gv = s[1:, 3:5] - s[:-1, 3:5] - 0.5 * h * (wn[1:] + wn[:-1])
    return np.concatenate([g, gv], axis=1)


def test_close_joints_is_a_projection_onto_joint_preserving_perturbations():
    """close_joints: image in S, idempotent, keeps the angles and angular velocities, and
    moves the joint gaps only at second order (a constrained, moving, bent chain)."""
    p = TABLE1.replace(N=7)
    sh = _Shooter(p, TravellingWave(ramp=False), 1e-6, 40, 300.0)
    rng = np.random.default_rng(5)
    q = np.zeros(2 * p.N + 4)
    q[2:p.N + 2] = 0.4 * np.sin(np.linspace(0, 3, p.N))
    q[p.N + 2:] = rng.normal(size=p.N + 2) * 0.05
    links = kern.constrained_links(q, p.h, np.zeros((p.N, 6)))
    z = gauge_reduce(links.reshape(-1), sh.w)[0]
    assert np.abs(_joint_gaps(z, p.h)).max() < 1e-15
    x = sh.Q @ rng.normal(size=sh.Q.shape[1])
    c = sh.close_joints(z, x)
    np.testing.assert_allclose(sh.Q @ (sh.Q.T @ c), c, atol=1e-13)  # in S
    np.testing.assert_allclose(sh.close_joints(z, c), c, atol=1e-13)
    np.testing.assert_array_equal(c.reshape(-1, 6)[:, [2, 5]], x.reshape(-1, 6)[:, [2, 5]])
    e = [np.abs(_joint_gaps(z + eps * c, p.h)).max() for eps in (1e-3, 1e-4)]
    assert e[0] / e[1] == pytest.approx(100.0, rel=0.05)
    assert np.abs(_joint_gaps(z + 1e-3 * x, p.h)).max() > 100 * e[0]


def test_arnoldi_multipliers_of_a_chain_at_rest_are_exact():
    """Straight chain at rest, no actuation, Lighthill drag: an equilibrium of a linear
    time-invariant linearisation, so its multipliers are exp(lambda T) for the eigenvalues
    lambda of the analytic Jacobian.  The Arnoldi iteration's leading three are those of
    the joint-closed eigenvectors to 1e-5; the penalty-spring modes (larger here, 0.988)
    are left out by design."""
    p = TABLE1.replace(N=6, f=4.0, drag="lighthill")
    sh = _Shooter(p, NoActuation(), 1e-6, 40, 300.0)
    z = gauge_reduce(straight_state(p).reshape(-1), sh.w)[0]
    J = sh.ode.jac(0.0, z).toarray()
    lam, X = np.linalg.eig(J)
    real = np.abs(lam.imag) < 1e-9
    closed = np.array([r and sh.norm(sh.close_joints(z, X[:, i].real) - X[:, i].real)
                       < 1e-6 * sh.norm(X[:, i].real) for i, r in enumerate(real)])
    mu = np.exp(lam / p.f)
    gauge = np.abs(lam) < 1e-8
    exact = np.sort(np.abs(mu[closed & ~gauge]))[::-1]
    st = PeriodicSettings()
    _, _, kr = sh.arnoldi(z, st)
    assert kr.projected and kr.check_residual < st.krylov_check
    np.testing.assert_allclose(np.abs(kr.values[:3]), exact[:3], rtol=1e-5)
    assert np.max(np.abs(mu[~gauge])) > np.abs(kr.values[0]) + 0.005  # the spring modes


def test_arnoldi_agrees_with_the_variational_monodromy_where_that_is_reliable():
    """10-link Lighthill chain at 4 Hz (spring modes strongly damped; see
    test_lighthill_drag_point_matches_march): the Arnoldi leading multiplier is the march's
    approach ratio (0.957) and the variational one's with 320 steps within 1e-3 (40 steps:
    0.9607), and both methods find the same orbit."""
    p = TABLE1.replace(N=10, drag="lighthill", f=4.0)
    var = periodic_orbit(p, TravellingWave(), PeriodicSettings(
        floquet_reuse_residual=0.0, var_steps=320, max_var_steps=320))
    arn = periodic_orbit(p, TravellingWave(), PeriodicSettings(floquet_method="arnoldi",
                                                                floquet_reuse_residual=0.0))
    assert var.floquet_method == "variational" and var.multipliers.size == 6 * p.N - 3
    assert arn.floquet_method == "arnoldi" and arn.converged and arn.floquet_exact
    assert arn.max_multiplier == pytest.approx(var.max_multiplier, abs=1e-3)
    pieces, _, _, _ = sweeps.settle(p, TravellingWave(), 40, 16, 1e-7)
    us = sweeps._period_speeds(pieces[-1])
    assert arn.max_multiplier == pytest.approx((us[-1] - us[-2]) / (us[-2] - us[-3]), abs=1e-3)
    assert arn.U_over_Uw == pytest.approx(var.U_over_Uw, rel=1e-4)
    assert 3 <= arn.krylov_vectors <= PeriodicSettings().krylov_vectors
    assert arn.ritz_residual <= PeriodicSettings().krylov_tol and arn.floquet_check < 0.01
    assert arn.krylov_periods >= 2 * arn.krylov_vectors
    s = arn.summary()
    assert s["floquet_method"] == "arnoldi" and s["krylov_vectors"] == arn.krylov_vectors
    assert np.isnan(s["variational_max_multiplier"]) and not s["refuted"]
