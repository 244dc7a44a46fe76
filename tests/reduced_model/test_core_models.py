"""Chain models of reduced_model: exact identities, convergence and conservation.

Bodies are cut to few links so that the whole file runs in well under a minute.
"""

import numpy as np
import pytest

from reduced_model.actuation import NoActuation, TravellingWave
from reduced_model.flow import ExternalFlow
from reduced_model.frequency import periodic_response
from reduced_model.params import TABLE1, TABLE2
from reduced_model.simulate import ChainODE, bent_state, simulate


def _fd_jacobian(ode, t, s, rel=1e-7):
    J = np.zeros((s.size, s.size))
    for j in range(s.size):
        d = rel * max(abs(s[j]), 1e-3)
        e = np.zeros(s.size)
        e[j] = d
        J[:, j] = (ode.rhs(t, s + e) - ode.rhs(t, s - e)) / (2 * d)
    return J


@pytest.mark.parametrize(
    "body, model, flow",
    [
        (TABLE1, "pm", None),
        (TABLE2, "pm", None),
        (TABLE2, "leading-order", None),
        (TABLE2, "pm", ExternalFlow(0.1, 3.0, 0.005)),
        (TABLE2, "leading-order", ExternalFlow(0.1, 3.0, 0.005)),
    ],
)
def test_analytic_jacobian_matches_finite_differences(body, model, flow):
    p = body.replace(N=5)
    ode = ChainODE(p, model, TravellingWave(), flow)
    rng = np.random.default_rng(1)
    s = bent_state(p, 3.0 / p.L).reshape(-1)
    s = s + rng.normal(size=s.size) * np.tile([0.1 * p.h, 0.1 * p.h, 0.3, 0.05, 0.05, 1.0], p.N)
    t = 0.37 / p.f
    J = ode.jac(t, s).toarray()
    Jn = _fd_jacobian(ode, t, s)
    assert np.abs(J - Jn).max() <= 1e-6 * np.abs(Jn).max()
    # the sparse pattern really is block tri-diagonal: nothing outside it
    assert ode.jac(t, s).nnz == ode.sparsity.nnz


def test_leading_order_speed_equals_eq24_and_frequency_domain():
    # N = 20: the axial transient (rate b_par/m ~ N) has decayed to ~1e-7 after 4 periods
    p = TABLE2.replace(N=20)
    r = simulate(p, "leading-order", periods=4, samples_per_period=40, rtol=1e-8)
    # Eq. 24 from the run's own v_i, phi_i equals the simulated mean COM speed
    U_sim, U_24 = r.steady_speed(), r.alpha_eq24()
    assert U_sim < 0  # swims head first, toward -x
    assert abs(U_24 - U_sim) <= 1e-6 * abs(U_sim)
    # the frequency-domain periodic response equals the time-domain steady cycle
    pr = periodic_response(p)
    assert abs(pr.speed() - U_sim) <= 1e-6 * abs(U_sim)
    sl = r.last_period()
    _, phi, v = pr.evaluate(r.t[sl])
    assert np.abs(v - r.v[sl]).max() <= 1e-6 * np.abs(v).max()
    phi_td = r.phi[sl] - r.period_mean(r.phi)  # remove the rigid heading the start left
    assert np.abs(phi - phi_td).max() <= 1e-6 * np.abs(phi).max()


def test_frequency_domain_exact_curvature_has_odd_harmonics_and_matches_time_domain():
    p = TABLE2.replace(N=20, B=0.002)
    act = TravellingWave(exact=True)
    pr = periodic_response(p, act, n_time=32)
    assert set(pr.harmonics.tolist()) <= {1, 3, 5, 7, 9, 11, 13, 15}
    assert 3 in pr.harmonics
    r = simulate(p, "leading-order", actuation=act, periods=4, samples_per_period=32, rtol=1e-7)
    assert abs(pr.speed() - r.steady_speed()) <= 1e-5 * abs(r.steady_speed())


def test_pm_converges_to_constrained_as_K_grows():
    base = TABLE2.replace(N=6)
    Ks = [5e2, 5e3, 5e4]
    ref = simulate(base, "constrained", periods=1.5, samples_per_period=20, rtol=1e-7)
    errs = []
    for K in Ks:
        r = simulate(base.replace(K=K), "pm", periods=1.5, samples_per_period=20, rtol=1e-7)
        errs.append(np.abs(r.y - ref.y).max() / np.abs(ref.y).max())
    errs = np.array(errs)
    assert np.all(np.diff(errs) < 0)
    rate = np.log(errs[-2] / errs[-1]) / np.log(Ks[-1] / Ks[-2])
    assert 0.8 < rate < 1.2  # the penalty error is O(1/K)


def test_nonlinear_speed_tends_to_leading_order_with_U_proportional_to_B2():
    # same body, start and duration in both models: the gap is the nonlinearity alone
    base = TABLE2.replace(N=8)
    Bs = np.array([0.005, 0.01, 0.02]) * base.L
    U_pm, U_lo = [], []
    for B in Bs:
        p = base.replace(B=float(B))
        kw = dict(periods=2, samples_per_period=10, rtol=1e-7)
        U_pm.append(-simulate(p, "pm", **kw).steady_speed())
        U_lo.append(-simulate(p, "leading-order", **kw).steady_speed())
    U_pm, U_lo = np.array(U_pm), np.array(U_lo)
    assert np.all(U_pm > 0)
    slope = np.log(U_pm[1] / U_pm[0]) / np.log(Bs[1] / Bs[0])
    assert abs(slope - 2.0) < 0.01
    rel = np.abs(U_pm / U_lo - 1.0)
    assert rel[0] < 1e-3 and rel[0] < rel[1] < rel[2]  # the gap closes as B -> 0 ...
    order = np.log(rel[2] / rel[1]) / np.log(2.0)
    assert 1.8 < order < 2.2  # ... as O(B^2)


@pytest.mark.parametrize("model", ["pm", "constrained"])
def test_energy_is_conserved_without_drag_and_damping(model):
    p = TABLE1.replace(N=6, mu=0.0, C_N=0.0, delta=0.0)
    init = bent_state(p, 5.0)
    r = simulate(p, model, actuation=NoActuation(), periods=0.05, samples_per_period=400,
                 initial=init, rtol=1e-8)
    h, K = p.h, p.K
    kin = 0.5 * (p.m * (r.u**2 + r.v**2)).sum(1) + 0.5 * (p.I * r.omega**2).sum(1)
    bend = 0.5 * (p.EJ[:-1] / h * np.diff(r.phi, axis=1) ** 2).sum(1)
    gx = r.x[:, 1:] - r.x[:, :-1] - h / 2 * (np.cos(r.phi[:, 1:]) + np.cos(r.phi[:, :-1]))
    gy = r.y[:, 1:] - r.y[:, :-1] - h / 2 * (np.sin(r.phi[:, 1:]) + np.sin(r.phi[:, :-1]))
    energy = kin + bend + 0.5 * K * (gx**2 + gy**2).sum(1)
    assert kin.max() > 0.5 * energy[0]  # energy really moved between the stores
    assert np.abs(energy - energy[0]).max() <= 1e-6 * energy[0]
    # no external force: the COM does not move, the momentum stays zero
    assert np.abs(r.com_u).max() < 1e-9 and np.abs(r.com_v).max() < 1e-9


def test_leading_order_axial_spring_keeps_the_half_of_eq12():
    # With Eq. 12's 1/2 the leading-order axial spring force differs from the nonlinear one
    # by O(phi^4); Eq. 20 as printed (no 1/2) would leave an O(phi^2) error.
    p = TABLE2.replace(N=6)
    pm = ChainODE(p, "pm", NoActuation())
    lo = ChainODE(p, "leading-order", NoActuation())
    rng = np.random.default_rng(3)
    shape = rng.normal(size=p.N)
    diffs = []
    for eps in (0.02, 0.01):
        s = np.zeros((p.N, 6))
        s[:, 0] = (np.arange(p.N) + 0.5) * p.h
        s[:, 2] = eps * shape  # angles only: joints open, x springs act through cos(phi)
        s = s.reshape(-1)
        a_pm = pm.rhs(0.0, s)[3::6] * p.m  # axial force on each link (N)
        a_lo = lo.rhs(0.0, s)[3::6] * p.m
        diffs.append(np.abs(a_pm - a_lo).max())
        assert np.abs(a_lo).max() > 10 * diffs[-1]  # the source term itself is O(phi^2)
    order = np.log2(diffs[0] / diffs[1])
    assert 3.8 < order < 4.2


def test_chain_motion_vtkhdf_reads_back_in_vtk(tmp_path):
    import vtk

    from reduced_model.io import chain_points, write_chain_vtkhdf

    p = TABLE2.replace(N=5)
    r = simulate(p, "pm", periods=0.5, samples_per_period=8, rtol=1e-6)
    path = write_chain_vtkhdf(tmp_path / "chain.vtkhdf", r)
    reader = vtk.vtkHDFReader()
    reader.SetFileName(str(path))
    reader.UpdateInformation()
    reader.SetStep(3)
    reader.Update()
    out = reader.GetOutput()
    assert out.GetNumberOfPoints() == p.N + 1 and out.GetNumberOfLines() == 1
    pts, _ = chain_points(r)
    got = np.array([out.GetPoint(i)[:2] for i in range(p.N + 1)])
    assert np.allclose(got, pts[3])
    # the joint points are where the two links' ends meet (PM springs nearly closed)
    h2 = 0.5 * p.h
    tail0 = np.array([r.x[3, 0] + h2 * np.cos(r.phi[3, 0]), r.y[3, 0] + h2 * np.sin(r.phi[3, 0])])
    assert np.linalg.norm(got[1] - tail0) < 1e-3 * p.h
