"""The compiled Radau IIA integrator (reduced_model._radau) against the Python reference.

Kernels to round-off: the banded LU, the half-size (Schur complement) Newton solve, the
Fourier form of the actuations, the right-hand side and Jacobian wrappers.  The whole
integrator to its tolerance: against SciPy's Radau on the same equations
(``simulate(method="Radau")``, the reference the project used before).
"""

import numpy as np
import pytest

from kinematics.gaits import NAMED_GAITS, resolve
from reduced_model import _radau as R
from reduced_model.actuation import CurvatureLawActuation, NoActuation, TravellingWave
from reduced_model.flow import ExternalFlow
from reduced_model.params import TABLE1, TABLE2
from reduced_model.simulate import (
    ChainODE,
    ConstrainedODE,
    compiled_tables,
    simulate,
    straight_state,
)
from reduced_model.sweeps import FourierCurvature
from undulate_shared.validation import ParameterError


def _banded(n, kl, rng, dtype=float):
    a = rng.normal(size=(n, n))
    if dtype is complex:
        a = a + 1j * rng.normal(size=(n, n))
    i, j = np.indices((n, n))
    a[np.abs(i - j) > kl] = 0.0
    return a


@pytest.mark.parametrize("dtype", [float, complex])
@pytest.mark.parametrize("n, kl", [(30, 5), (12, 11), (7, 6)])
def test_band_lu_solves_like_dense(n, kl, dtype):
    rng = np.random.default_rng(n + kl)
    a = _banded(n, kl, rng, dtype)
    b = rng.normal(size=n).astype(dtype)
    lu = a.copy()
    piv = np.zeros(n, np.int64)
    assert R.band_lu(lu, kl, kl, piv)
    x = b.copy()
    R.band_solve(lu, kl, kl, piv, x)
    np.testing.assert_allclose(x, np.linalg.solve(a, b), rtol=1e-10, atol=1e-12)


def _chain_state(p, periods=1.3):
    run = simulate(p, periods=periods, samples_per_period=8, rtol=1e-5)
    return run.state(-1).reshape(-1), run.t[-1]


@pytest.mark.parametrize("sigma", [3e3, 2.0e4 + 7.0e3j])
def test_reduced_newton_solve_matches_dense(sigma):
    p = TABLE1.replace(N=9)
    y, t = _chain_state(p)
    J = ChainODE(p).jac(t, y).toarray()
    tab = compiled_tables(p, "pm", TravellingWave())
    pos, vel, kl = tab[1], tab[2], tab[3]
    dtype = complex if isinstance(sigma, complex) else float
    S = np.zeros((pos.size, pos.size), dtype)
    R.form_reduced(J, sigma, pos, vel, kl, S)
    piv = np.zeros(pos.size, np.int64)
    assert R.band_lu(S, kl, kl, piv)
    rng = np.random.default_rng(3)
    r = rng.normal(size=y.size).astype(dtype)
    d = r.copy()
    R.solve_reduced(S, kl, piv, sigma, J, pos, vel, d, np.zeros(pos.size, dtype))
    np.testing.assert_allclose(d, np.linalg.solve(sigma * np.eye(y.size) - J, r), rtol=1e-9,
                               atol=1e-13 * np.abs(r).max())


@pytest.mark.parametrize("act", [TravellingWave(), TravellingWave(ramp=False),
                                 TravellingWave(B=0.01), NoActuation(),
                                 FourierCurvature(np.array([[0.1, 2 - 1j, 0.3j]] * 9))])
def test_fourier_actuation_matches_python(act):
    p = TABLE1.replace(N=10, f=3.0)
    kc, ks, ramp = R.fourier_tables(act, p)
    out = np.zeros(p.N - 1)
    for t in (0.0, 0.05, 0.21, 0.4, 1.7):
        R.kappa_fourier(t, kc, ks, p.f, ramp, out)
        ref = act.kappa(p, t)
        np.testing.assert_allclose(out, ref, rtol=1e-12, atol=1e-12 * np.abs(ref).max() + 1e-300)


def test_actuations_without_fourier_form_use_scipy():
    p = TABLE1.replace(N=8)
    assert R.fourier_tables(TravellingWave(exact=True), p) is None
    assert compiled_tables(p, "pm", TravellingWave(exact=True)) is None
    with pytest.raises(ParameterError):
        simulate(p, actuation=TravellingWave(exact=True), periods=1, method="compiled")


# G2 and Gglobal exist only after an optimisation: an in-bounds stand-in of its results
# (one of them at the bounds, where the smoke optimisations end)
_OPT = {"named_gaits": {
    "G2": {"params": {"K0": 0.0, "K1": 0.0, "K2": 2 * np.pi, "K3": 0.0, "tau_tail": 1.4}},
    "Gglobal": {"params": {"K0": 3.1, "K1": 0.7, "K2": 4.9, "K3": 6.0, "tau_tail": 1.66}}}}


@pytest.mark.parametrize("name", NAMED_GAITS)
@pytest.mark.parametrize("ramp", [True, False])
def test_curvature_law_is_one_harmonic_with_the_tanh_start(name, ramp):
    """Eq. 55 at the joints is exactly a one-harmonic Fourier table times tanh(pi f t)."""
    gait = resolve(name, results=_OPT)
    act = CurvatureLawActuation(gait, ramp=ramp)
    p = TABLE1.replace(N=40, L=0.8, f=1.7)
    kc, ks, ramp_kind = R.fourier_tables(act, p)
    assert kc.shape == ks.shape == (p.N - 1, 2)
    assert ramp_kind == (R.RAMP_TANH if ramp else R.RAMP_NONE)
    out = np.zeros(p.N - 1)
    for t in (0.0, 0.013, 0.1, 0.37, 0.5, 1.3, 7.77):
        R.kappa_fourier(t, kc, ks, p.f, ramp_kind, out)
        ref = act.kappa(p, t)
        np.testing.assert_allclose(out, ref, rtol=0, atol=1e-13 * np.abs(ref).max() + 1e-300)
        if ramp and t == 0.0:
            assert not np.any(out)


def test_curvature_law_runs_compiled_and_matches_scipy():
    """simulate(method="auto") takes the compiled path for the curvature law and agrees
    with SciPy's Radau (method="Radau") to the integrator tolerance."""
    p = TABLE1.replace(N=10, f=2.0)
    act = CurvatureLawActuation("G1")
    kw = {"periods": 2, "samples_per_period": 20, "rtol": 1e-7, "actuation": act}
    a = simulate(p, "pm", **kw)
    b = simulate(p, "pm", method="Radau", **kw)
    assert "nsteps" in a.stats and "nsteps" not in b.stats
    ua, ub = _com_speeds(a), _com_speeds(b)
    np.testing.assert_allclose(ua, ub, rtol=2e-5, atol=1e-6 * np.abs(ub).max())
    for name in ("x", "phi", "u", "omega"):
        va, vb = getattr(a, name), getattr(b, name)
        np.testing.assert_allclose(va, vb, atol=2e-5 * np.abs(vb).max())


@pytest.mark.parametrize("model, with_flow", [("pm", False), ("leading-order", False),
                                              ("constrained", False), ("pm", True),
                                              ("leading-order", True), ("constrained", True)])
def test_rhs_and_jacobian_wrappers_match_python(model, with_flow):
    p = (TABLE2.replace(N=7, drag="lighthill") if model == "leading-order"
         else TABLE1.replace(N=7, drag="lighthill" if with_flow else "taylor"))
    act = TravellingWave()
    flow = ExternalFlow(A_f=0.05, f=1.3, wavelength=0.7 * p.L) if with_flow else None
    tab = compiled_tables(p, model, act, flow)
    kind, pos, vel, kl, code, law, m, I, EJ, dl, K, h, p0, p1, kc, ks, f, ramp, fl = tab
    t = 0.37 / p.f
    kap = np.zeros(p.N - 1)
    fbuf = np.zeros((4, p.N))
    if model == "constrained":
        ode = ConstrainedODE(p, act, flow)
        y = ode.q_from_links(p, straight_state(p))
        y[2:p.N + 2] = 0.1 * np.sin(np.arange(p.N))
        y[p.N + 2:] = 0.3 * np.cos(np.arange(p.N + 2))
    else:
        ode = ChainODE(p, model, act, flow)
        y, _ = _chain_state(p)
    out = np.zeros(y.size)
    R.model_rhs(kind, t, y, code, law, m, I, EJ, dl, K, h, p0, p1, kc, ks, f, ramp, kap, fl,
                fbuf, out)
    ref = ode.rhs(t, y)
    np.testing.assert_allclose(out, ref, rtol=1e-11, atol=1e-11 * np.abs(ref).max())
    if model == "constrained":
        return
    J = np.zeros((y.size, y.size))
    R.model_jac(kind, t, y, code, law, m, I, EJ, dl, K, h, p0, p1, kc, ks, f, ramp, kap, fl,
                fbuf, np.zeros((p.N, 6, 3, 6)), out, np.ones(y.size), np.zeros(y.size), J)
    Jref = ode.jac(t, y).toarray()
    np.testing.assert_allclose(J, Jref, rtol=1e-11, atol=1e-11 * np.abs(Jref).max())


def _com_speeds(run):
    n = run.samples_per_period
    return -np.diff(run.com_x[::n]) * run.params.f / run.params.U_w


FLOW = ExternalFlow(A_f=0.1, f=0.5, wavelength=0.1)


@pytest.mark.parametrize("model, p, flow, act", [
    ("pm", TABLE1.replace(N=12, f=5.0), None, TravellingWave()),
    ("pm", TABLE1.replace(N=10, drag="lighthill", f=4.0), None, TravellingWave()),
    ("leading-order", TABLE2.replace(N=10, drag="lighthill"), None, TravellingWave()),
    ("constrained", TABLE1.replace(N=8), None, TravellingWave()),
    ("pm", TABLE1.replace(N=10, drag="lighthill", f=0.5), FLOW, NoActuation()),
    ("constrained", TABLE1.replace(N=6, drag="lighthill", f=0.5), FLOW, NoActuation()),
])
def test_compiled_integration_matches_scipy_radau(model, p, flow, act):
    kw = {"periods": 2, "samples_per_period": 20, "rtol": 1e-7, "external_flow": flow,
          "actuation": act}
    a = simulate(p, model, **kw)  # "auto": compiled
    b = simulate(p, model, method="Radau", **kw)
    assert "nsteps" in a.stats and "nsteps" not in b.stats
    ua, ub = _com_speeds(a), _com_speeds(b)
    # speeds in units of U_w = L f; a passive body in the flow barely moves (~5e-9)
    np.testing.assert_allclose(ua, ub, rtol=2e-5, atol=max(1e-6 * np.abs(ub).max(), 1e-8))
    for name in ("x", "phi", "u", "omega"):
        va, vb = getattr(a, name), getattr(b, name)
        np.testing.assert_allclose(va, vb, atol=2e-5 * np.abs(vb).max())
