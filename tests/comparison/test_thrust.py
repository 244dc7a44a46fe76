"""The thrust distribution and the slip ratio (comparison.thrust) on synthetic point series
whose means, integrals and wave speeds are known analytically, the sign conventions, and the
rule in the workflow's dry run."""

import math
import re

import numpy as np
import pytest

from comparison import thrust
from undulate_shared.validation import ParameterError

RHO = 1.3
L = 1.0
F = 1.0


def _body(n_sec=40, per_section=3, h=None):
    """Evenly spaced sections at (k + 1/2) h with ``per_section`` points each, dV = h^2."""
    h = L / n_sec if h is None else h
    s_sec = (np.arange(n_sec) + 0.5) * h
    s = np.repeat(s_sec, per_section)
    off = np.tile((np.arange(per_section) - (per_section - 1) / 2) * 0.5 * h, n_sec)
    dV = np.full(s.size, h * h)
    return s, off, dV, h


def _times(periods=1.0, dt=0.02, t_start=3.0):
    n = int(round(periods / F / dt))
    return t_start + dt * np.arange(n + 1)


def test_sections_group_points_by_arclength_and_refuse_uneven_spacing():
    s, _, dV, h = _body(n_sec=10, per_section=4)
    sec = thrust.sections(s[::-1].copy(), dV)                 # any order of the points
    np.testing.assert_allclose(sec.s, (np.arange(10) + 0.5) * h)
    assert sec.ds == pytest.approx(h)
    counts = sec.sum(np.ones((1, s.size)))[0]
    np.testing.assert_array_equal(counts, 4.0)
    bad = s.copy()
    bad[s == s.max()] += 0.3 * h
    with pytest.raises(ParameterError, match="arclength"):
        thrust.sections(bad, dV)


def test_a_constraint_force_pushing_the_fluid_backward_is_thrust_on_the_body():
    """The eel swims toward -x. A constraint force on the fluid along +x (backward) over the
    rear half, and along -x over the front half, of amplitude a (1 + b sin 2 pi f t) per unit
    volume: the period mean per unit length is a A(s) (the sine averages out exactly on the
    trapezoid rule over a sampled period), thrust on the rear half, drag on the front;
    thrust = a A L / 2, drag = -a A L / 2, net 0 (A = section area per unit length)."""
    s, off, dV, h = _body()
    t = _times()
    n_t, n = t.size, s.size
    a, b = 2.5, 0.7
    phi = np.where(s > L / 2, 1.0, -1.0)
    fc = np.zeros((n_t, n, 2))
    fc[..., 0] = a * phi[None, :] * (1 + b * np.sin(2 * np.pi * F * t))[:, None]
    U = np.zeros((n_t, n, 2))
    U[..., 0] = -0.6                                          # swimming toward -x
    U[..., 1] = 0.2 * np.sin(2 * np.pi * (F * t[:, None] - s[None, :]))   # periodic, lateral
    sec = thrust.sections(s, dV)
    d = thrust.axial_force_distribution(t, U, fc, sec, RHO, 1.0 / F, 1e-9)
    A = 3 * h * h / h                                         # area per unit length
    np.testing.assert_allclose(d["direction"], [-1.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(d["q_axial"], a * A * np.where(sec.s > L / 2, 1.0, -1.0),
                               rtol=1e-12)
    np.testing.assert_allclose(d["q_inertia"], 0.0, atol=1e-12)   # periodic velocity
    assert d["thrust"] == pytest.approx(a * A * L / 2, rel=1e-12)
    assert d["drag"] == pytest.approx(-a * A * L / 2, rel=1e-12)
    assert abs(d["net"]) < 1e-12 and abs(d["net_momentum"]) < 1e-12
    assert d["centre_of_thrust"] == pytest.approx(0.75 * L, rel=1e-12)


def test_the_integral_is_the_mean_net_force_of_an_accelerating_body():
    """No constraint force, the body accelerating forward at a constant rate g: the fluid's
    mean force per unit length is rho A g (forward), its integral rho vol g, equal to the
    momentum change over the period."""
    s, off, dV, h = _body()
    t = _times(dt=0.01)
    g = 0.3
    U = np.zeros((t.size, s.size, 2))
    U[..., 0] = -(0.4 + g * (t - t[0]))[:, None]
    fc = np.zeros_like(U)
    sec = thrust.sections(s, dV)
    d = thrust.axial_force_distribution(t, U, fc, sec, RHO, 1.0, 1e-9)
    vol = dV.sum()
    np.testing.assert_allclose(d["q_axial"], RHO * 3 * h * g, rtol=1e-10)
    assert d["net"] == pytest.approx(RHO * vol * g, rel=1e-10)
    assert d["net_momentum"] == pytest.approx(RHO * vol * g, rel=1e-10)
    assert d["drag"] == 0.0


def test_the_window_needs_a_frame_a_period_before_the_last():
    t = np.array([0.0, 0.5, 0.9, 1.2, 1.6])
    with pytest.raises(ParameterError, match="points"):
        thrust.window(t, 1.0, 0.01)
    assert thrust.window(np.linspace(0, 2, 101), 1.0, 1e-9) == (50, 100)


def test_the_slip_ratio_of_a_travelling_wave_on_the_lab_frame_midline():
    """Points on sections of a midline y = A(x) sin(2 pi (x / lam - f t)) drifting with
    x = s - U t (the points of a section spread along the normal, so the section centroid is
    the midline): V_body = lam f along the axis, slip = U / (lam f), V_lab = lam f - U."""
    s, off, dV, h = _body(n_sec=100, per_section=3)
    t = _times(periods=2.0, dt=0.01)
    U, lam = 0.55, 0.8
    A = 0.1 * (s + 0.1)
    x = s[None, :] - U * t[:, None]
    y = A[None, :] * np.sin(2 * np.pi * (s[None, :] / lam - F * t[:, None])) + off[None, :]
    X = np.stack([x, y], axis=-1)
    sec = thrust.sections(s, dV)
    M = thrust.lab_midline(X, sec)
    w = thrust.measure_wave(t, M, sec.s, F, periods=1)
    assert w.V_body == pytest.approx(lam * F, rel=2e-3)
    assert w.slip_ratio == pytest.approx(U / (lam * F), rel=2e-3)
    assert w.V_lab == pytest.approx(lam * F - U, rel=5e-3)
    row = thrust.slip_row("Gx", w, U, 1.6, L, F)
    assert row["curvature_wave_over_Lf"] == pytest.approx(1 / 1.6)
    assert row["slip_ratio_curvature_wave"] == pytest.approx(U * 1.6)
    assert set(row) == set(thrust.SLIP_COLUMNS)


def test_a_following_frame_origin_is_added_to_the_midline():
    s, off, dV, h = _body(n_sec=5, per_section=2)
    X = np.zeros((3, s.size, 2))
    X[..., 0] = s
    S = np.array([[0.0, 0.0], [-0.1, 0.0], [-0.2, 0.05]])
    M = thrust.lab_midline(X, thrust.sections(s, dV), S)
    np.testing.assert_allclose(M[:, :, 0], (np.arange(5) + 0.5)[None, :] * h + S[:, :1])
    np.testing.assert_allclose(M[:, :, 1], S[:, 1:2] + 0.0 * M[:, :, 1])


def test_bad_input_is_refused_naming_it():
    s, off, dV, h = _body(n_sec=5)
    sec = thrust.sections(s, dV)
    t = _times()
    U = np.zeros((t.size, s.size, 2))
    with pytest.raises(ParameterError, match="velocity"):
        thrust.axial_force_distribution(t, U[:, :3], U[:, :3], sec, RHO, 1.0, 1e-9)
    with pytest.raises(ParameterError, match="centre of mass"):
        thrust.axial_force_distribution(t, U, U, sec, RHO, 1.0, 1e-9)
    with pytest.raises(ParameterError, match="rho"):
        thrust.axial_force_distribution(t, U + 1.0, U, sec, -1.0, 1.0, 1e-9)
    assert math.isfinite(sec.ds)


def test_the_thrust_rule_is_in_the_dry_run(tmp_path):
    """``snakemake -n thrust`` plans the rule on the comparison's finest runs."""
    from tests.snakemake_run import REPO, run_snakemake

    res = run_snakemake(["-n", "thrust", "--configfile", str(REPO / "config" / "smoke.yaml")],
                        tmp_path)
    assert res.returncode == 0, res.stderr[-3000:]
    out = res.stdout + res.stderr
    assert re.search(r"^rule thrust:", out, re.M) or re.search(r"\bthrust\s+1\b", out)
    assert "cmp_resolved" in out


def test_the_comparison_runs_write_dense_points_over_their_last_window():
    from comparison import resolved
    from comparison.config import ResolvedSettings

    st = ResolvedSettings(t_end=6.0, points_interval=0.02, points_window=1.0)
    case = resolved.overrides(None, st, 64)["case"]
    assert case["output.points_dense_interval"] == 0.02
    # one interval before the window, so that a frame lies at or before its start
    assert case["output.points_dense_from"] == pytest.approx(6.0 - 1.0 - 0.02)
    key = resolved.run_key(st, None, {}, "G0", 64)
    other = resolved.run_key(ResolvedSettings(t_end=6.0, points_interval=0.05), None, {},
                             "G0", 64)
    assert key != other                                    # the points file differs: rerun
    with pytest.raises(ParameterError, match=r"comparison\.resolved\.points_interval"):
        ResolvedSettings(points_interval=0.0)
    with pytest.raises(ParameterError, match=r"comparison\.resolved\.points_window"):
        ResolvedSettings(points_window=-1.0)
