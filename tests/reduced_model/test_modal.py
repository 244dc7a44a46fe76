"""Modal analysis of the linear chain (Eqs. 49-54) and the free-free beam projection (Fig. 8)."""

import numpy as np
import pytest

from reduced_model import modal
from reduced_model.params import TABLE2, ChainParams
from undulate_shared.validation import ParameterError


def _loop_rhs(p, b_perp, y, phi, v, w, kappa):
    """Eqs. (18)-(19) with Eq. (6), written link by link straight from the paper (1-based there)."""
    n, h, K = p.N, p.h, p.K
    ej, dl = p.EJ, p.delta_arr
    F = [K * (y[j + 1] - y[j] - h / 2 * phi[j + 1] - h / 2 * phi[j]) for j in range(n - 1)]
    Mj = [ej[j] * ((phi[j + 1] - phi[j]) / h - kappa[j]) + dl[j] * (w[j + 1] - w[j]) / h
          for j in range(n - 1)]
    dv, dw = np.zeros(n), np.zeros(n)
    for i in range(n):
        Fi = F[i] if i < n - 1 else 0.0
        Fim = F[i - 1] if i > 0 else 0.0
        Mi = Mj[i] if i < n - 1 else 0.0
        Mim = Mj[i - 1] if i > 0 else 0.0
        dv[i] = (-b_perp[i] * v[i] + Fi - Fim) / p.m[i]
        dw[i] = (Mi - Mim + (Fi + Fim) * h / 2) / p.I[i]
    return np.concatenate([v, w, dv, dw])


def _fd_operator(p, b_perp):
    """Jacobian of the loop RHS by central differences (exact for a linear RHS up to roundoff)."""
    n = p.N
    z = np.zeros(4 * n)
    kap = np.zeros(n - 1)
    cols = []
    for k in range(4 * n):
        e = np.zeros(4 * n)
        e[k] = 1e-3
        plus = _loop_rhs(p, b_perp, *np.split(z + e, 4), kap)
        minus = _loop_rhs(p, b_perp, *np.split(z - e, 4), kap)
        cols.append((plus - minus) / 2e-3)
    return np.column_stack(cols)


@pytest.mark.parametrize("n", [2, 3])
def test_tiny_system_eigenvalues_match_independent_assembly(n):
    p = TABLE2.replace(N=n, K=50.0, delta=1e-10)
    b = p.lighthill_coefficients()[0]
    a_fd = _fd_operator(p, b)
    res = modal.modal_analysis(p)
    np.testing.assert_allclose(res.A, a_fd, rtol=1e-7, atol=1e-7 * np.abs(a_fd).max())
    ref = np.linalg.eigvals(a_fd)
    ours = res.eigenvalues
    # match each reference eigenvalue to the nearest of ours
    scale = np.abs(ref).max()
    for lam in ref:
        assert np.min(np.abs(ours - lam)) < 1e-8 * scale
    assert np.sum(np.abs(ref) < 1e-9 * scale) == 2  # the two rigid zeros


def test_n2_bending_mode_by_hand():
    """N=2, no drag, no damping: the bending mode of two links joined by EJ/h, by hand.

    Mode phi_0 = theta, phi_1 = -theta, y_0 = y_1 = 0: the joint gap
    y_1 - y_0 - (h/2)(phi_1 + phi_0) stays zero, so the joint force vanishes and each link
    turns about its own centre: KE = I thetadot^2, PE = (1/2)(EJ/h)(2 theta)^2, hence
    omega^2 = 2 EJ / (h I), whatever K.
    """
    p = TABLE2.replace(N=2, delta=0.0, mu=0.0)
    res = modal.modal_analysis(p)
    expect = np.sqrt(2 * p.EJ[0] / (p.h * p.I[0]))
    assert res.n_underdamped >= 1
    assert abs(res.omega[0] / expect - 1) < 1e-6


def test_rigid_basis_is_the_null_space_of_the_stiffness():
    p = TABLE2.replace(N=7)
    _, _, kmat = modal.assemble_matrices(p)
    r = modal.rigid_body_basis(p)
    assert np.abs(kmat @ r).max() < 1e-12 * np.abs(kmat).max()
    # and nothing else is: the rank of K is 2N - 2
    assert np.linalg.matrix_rank(kmat, tol=1e-10 * np.abs(kmat).max()) == 2 * p.N - 2


def test_mode_counts_add_up_and_eigenpairs_are_exact():
    res = modal.modal_analysis(TABLE2)
    n = TABLE2.N
    lam = res.eigenvalues
    assert lam.shape == (4 * n,)
    n_complex = int(np.sum(np.abs(lam.imag) > 0))
    n_real = int(np.sum(lam.imag == 0))
    assert n_complex == 2 * res.n_underdamped
    assert n_real == res.n_real
    assert 2 * res.n_underdamped + res.n_real == 4 * n
    assert res.n_underdamped + res.n_overdamped + res.n_rigid == 2 * n
    assert res.n_rigid == 2 and np.sum(lam == 0) == 2
    # conjugate pairs sit next to each other
    iu = res.underdamped_index
    np.testing.assert_allclose(lam[iu + 1], np.conj(lam[iu]), rtol=1e-12)
    assert np.all(np.diff(res.omega) >= 0)
    # every column is an eigenvector of A
    resid = res.A @ res.eigenvectors - res.eigenvectors * lam
    assert np.abs(resid).max() < 1e-9 * np.abs(res.A).max()
    # damped system: every nonzero eigenvalue decays
    assert np.all(lam[lam != 0].real < 0)
    d = res.to_dict()
    for key in ("n_underdamped", "n_overdamped", "n_rigid", "omega", "freq_hz", "eigenvalues"):
        assert key in d
    np.testing.assert_allclose(np.array(d["freq_hz"]) * 2 * np.pi, d["omega"])


def test_euler_bernoulli_roots():
    roots = modal.euler_bernoulli_roots(4)
    np.testing.assert_allclose(np.cos(roots) * np.cosh(roots), 1.0, atol=1e-9)
    np.testing.assert_allclose(roots[:2], [4.7300407, 7.8532046], atol=1e-6)
    # asymptotically (n + 1/2) pi
    assert abs(roots[3] - 4.5 * np.pi) < 1e-4


def test_frequencies_approach_free_free_beam():
    """N -> large, delta -> 0, drag -> 0: the chain's lowest two frequencies -> Euler-Bernoulli."""
    errs = []
    ns = (4, 8, 16)
    for n in ns:
        p = ChainParams(N=n, L=0.2, radius=5e-4, E=1e6, delta=0.0, mu=0.0, drag="lighthill", K=1e6)
        res = modal.modal_analysis(p)
        eb = modal.euler_bernoulli_frequencies(p, 2)
        errs.append(np.abs(res.omega[:2] / eb - 1.0))
        assert res.n_overdamped == 0 and res.n_underdamped == 2 * n - 2
    errs = np.array(errs)
    assert np.all(np.diff(errs, axis=0) < 0)
    assert np.all(errs[-1] < 0.01)
    order2 = np.log(errs[-2, 1] / errs[-1, 1]) / np.log(ns[-1] / ns[-2])
    assert order2 > 2.0


def _linear_rhs_time(p, kappa_hat, omega_f, t, y):
    kap = (kappa_hat * np.exp(1j * omega_f * t)).real
    b = p.lighthill_coefficients()[0]
    return _loop_rhs(p, b, *np.split(y, 4), kap)


def test_forced_response_solves_the_ode_and_weights_reconstruct_it():
    p = TABLE2.replace(N=6)
    res = modal.modal_analysis(p)
    om = 2 * np.pi * p.f
    kh = modal.travelling_wave_kappa_hat(p)
    yh = modal.forced_response(res, om, kh)
    # Y(t) = Re(yh e^{i om t}) satisfies dY/dt = RHS(Y, t) of the independent loop form
    for t in (0.0, 0.013, 0.031):
        y = (yh * np.exp(1j * om * t)).real
        dy = (1j * om * yh * np.exp(1j * om * t)).real
        rhs = _linear_rhs_time(p, kh, om, t, y)
        np.testing.assert_allclose(dy, rhs, rtol=1e-8, atol=1e-8 * np.abs(rhs).max())
    weights, contrib = modal.mode_weights(res, yh)
    np.testing.assert_allclose(contrib.sum(axis=1), yh, rtol=1e-9, atol=1e-12 * np.abs(yh).max())
    assert weights.shape == (res.n_underdamped,)
    assert weights[0] == weights.max()  # the lowest mode dominates at 20 Hz


def test_kappa_hat_is_the_curvature_of_the_wave():
    p = TABLE2
    kh = modal.travelling_wave_kappa_hat(p)
    s = (np.arange(p.N - 1) + 1) * p.h
    t = 0.0137
    y0 = lambda x: p.B * np.cos(2 * np.pi * x / p.L - 2 * np.pi * p.f * t)  # noqa: E731
    d = 1e-5 * p.L
    fd = (y0(s + d) - 2 * y0(s) + y0(s - d)) / d**2
    np.testing.assert_allclose((kh * np.exp(2j * np.pi * p.f * t)).real, fd, rtol=1e-5,
                               atol=1e-6 * np.abs(fd).max())


def test_beam_projection_recovers_known_coefficients():
    L = 0.2
    s = (np.arange(40) + 0.5) * L / 40
    basis = modal.beam_mode_shapes(s, L, 5)
    true = np.array([[1e-3, -2e-3, 3e-3, 1e-4, 0, 5e-5, 0]])
    coeffs, resid = modal.project_on_beam_modes(s, true @ basis.T, L, 5)
    np.testing.assert_allclose(coeffs, true, atol=1e-12)
    assert resid[0] < 1e-12


def test_bad_parameters_are_refused_by_name():
    with pytest.raises(ParameterError, match="b_perp"):
        modal.modal_analysis(TABLE2, b_perp=-1.0)
    res = modal.modal_analysis(TABLE2.replace(N=4))
    with pytest.raises(ParameterError, match="omega_f"):
        modal.forced_response(res, -1.0, np.zeros(3))
    with pytest.raises(ParameterError, match="kappa_hat"):
        modal.forced_response(res, 1.0, np.zeros(5))
    with pytest.raises(ParameterError, match="n_modes"):
        modal.euler_bernoulli_roots(0)
    with pytest.raises(ParameterError, match="params"):
        modal.modal_analysis({"N": 3})


def test_forced_response_agrees_with_the_banded_frequency_solver():
    """Our state-space response against reduced_model.frequency's banded (y, phi) solve."""
    from reduced_model.frequency import periodic_response

    p = TABLE2.replace(N=12)
    res = modal.modal_analysis(p)
    yh = modal.forced_response(res, 2 * np.pi * p.f, modal.travelling_wave_kappa_hat(p))
    other = periodic_response(p)
    k = list(other.harmonics).index(1)
    np.testing.assert_allclose(yh[: p.N], other.y_hat[k], rtol=1e-8, atol=1e-10 * np.abs(yh[: p.N]).max())
    np.testing.assert_allclose(yh[p.N: 2 * p.N], other.phi_hat[k], rtol=1e-8,
                               atol=1e-10 * np.abs(yh[p.N: 2 * p.N]).max())
