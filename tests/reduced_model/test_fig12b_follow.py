"""Fig. 12(b): a body stiff enough to follow a prescribed curvature moves as the body the
curvature was observed on (issue 28).

The reference is a run of the travelling wave of Eq. 11 on a flexible body (E = 1e5 Pa,
the optimum of Fig. 12a); its joint curvatures are fitted in time
(:func:`~reduced_model.sweeps.fit_observed_curvature`) and prescribed to a body 100 times
stiffer (:class:`~reduced_model.sweeps.FourierCurvature`).  The shapes are compared here
from the link angles alone (joint curvatures, and a midline rebuilt from the angles in the
frame of the mean angle), not with the code under test; ``follow_difference`` is checked
against that.

Tolerances (measured, Table 1 body, N = 16 and N = 40, E = 1e7 Pa against 1e5 Pa):
joint curvature max difference 0.31 % of max|kappa| (tolerance 1 %), midline lateral
difference 0.06 % of L (tolerance 0.2 %), speed 0.32 % (tolerance 1 %).  The same
curvature on the flexible body (E = 1e5 Pa) is the negative control: it changes the
curvature by 32 % and the speed by 22 %.
"""

import numpy as np
import pytest

from reduced_model import sweeps
from reduced_model.actuation import TravellingWave
from reduced_model.params import TABLE1

SETTINGS = {"periods": 6, "samples_per_period": 40, "rtol": 1e-6, "n_snap": 2,
            "max_periods": 30, "tol": 1e-3, "method": "periodic"}
KAPPA_TOL = 0.01   # max |kappa - kappa_ref| / max |kappa_ref|
LATERAL_TOL = 2e-3  # max lateral midline difference / L
SPEED_TOL = 0.01   # relative


def _run(p, actuation, settings):
    return sweeps.run_point(p, actuation, **settings)[-1]


def _last_period_angles(res):
    """(n_s, N) link angles over the last period; its start must be a whole period."""
    sl = res.last_period()
    assert abs(res.t[sl][0] * res.params.f - round(res.t[sl][0] * res.params.f)) < 1e-9
    return res.phi[sl][:-1]


def _midline_lateral(phi, p):
    """Lateral coordinate (m) of the link centres rebuilt from the angles alone, in the
    frame of the mass-weighted mean angle, centre of mass at 0 (uniform links)."""
    th = phi - phi.mean(axis=1, keepdims=True)
    ends = np.concatenate([np.zeros((phi.shape[0], 1)), np.cumsum(p.h * np.sin(th), axis=1)],
                          axis=1)
    centres = 0.5 * (ends[:, 1:] + ends[:, :-1])
    return centres - centres.mean(axis=1, keepdims=True)


def _compare(res, ref):
    pa, pb = _last_period_angles(ref), _last_period_angles(res)
    ka, kb = np.diff(pa, axis=1) / ref.params.h, np.diff(pb, axis=1) / res.params.h
    ya, yb = _midline_lateral(pa, ref.params), _midline_lateral(pb, res.params)
    return {"kappa": np.abs(kb - ka).max() / np.abs(ka).max(),
            "lateral": np.abs(yb - ya).max() / ref.params.L,
            "speed": abs(res.U_over_Uw() - ref.U_over_Uw()) / abs(ref.U_over_Uw())}


def _check(p, n_harmonics, settings):
    ref = _run(p.replace(E=1e5), TravellingWave(), settings)
    act = sweeps.FourierCurvature(sweeps.fit_observed_curvature(ref, n_harmonics))
    stiff = _run(p.replace(E=1e7), act, settings)
    d = _compare(stiff, ref)
    assert d["kappa"] <= KAPPA_TOL, d
    assert d["lateral"] <= LATERAL_TOL, d
    assert d["speed"] <= SPEED_TOL, d
    # the helper the figure uses measures the same differences
    f = sweeps.follow_difference(stiff, ref)
    np.testing.assert_allclose(f["kappa_max_rel"], d["kappa"], rtol=1e-9)
    np.testing.assert_allclose(f["speed_rel"], d["speed"], rtol=1e-9)
    assert f["lateral_max_over_L"] <= LATERAL_TOL
    # negative control: the flexible body does not follow the same curvature
    flex = _run(p.replace(E=1e5), act, settings)
    dn = _compare(flex, ref)
    assert dn["kappa"] > 10 * KAPPA_TOL and dn["speed"] > 10 * SPEED_TOL, dn
    return d, dn


def test_stiff_body_follows_the_observed_curvature():
    """N = 16, three periodic solves (about 4 s of CPU)."""
    _check(TABLE1.replace(N=16), 5, SETTINGS)


@pytest.mark.slow
def test_stiff_body_follows_the_observed_curvature_fig12_settings():
    """The Fig. 12 settings (N = 40, 50 samples per period, 5 harmonics): about 30 s of CPU."""
    _check(TABLE1.replace(N=40, B=0.025), 5, {**SETTINGS, "samples_per_period": 50})


def test_follow_difference_is_phase_aligned_and_refuses_other_bodies():
    """A run compared with itself shifted by whole samples differs by nothing."""
    from dataclasses import replace

    from undulate_shared.validation import ParameterError

    p = TABLE1.replace(N=6)
    n_s = 20
    t = np.arange(2 * n_s + 1) / (p.f * n_s)
    s = p.h * np.arange(p.N)
    phi = 0.3 * np.sin(2 * np.pi * (s[None, :] / p.L - p.f * t[:, None]))
    z = np.zeros_like(phi)

    class Run:
        def __init__(self, t, phi, params):
            self.t, self.phi, self.params = t, phi, params
            self.x, self.y = np.cumsum(np.cos(phi), 1) * p.h, np.cumsum(np.sin(phi), 1) * p.h
            self.u = self.v = self.omega = z
            self.samples_per_period = n_s

        def last_period(self):
            return slice(self.t.size - n_s - 1, self.t.size)

        def U_over_Uw(self):
            return 0.4

    a = Run(t, phi, p)
    b = Run(t[:-3], phi[:-3], p)  # the same motion; its last period starts 3 samples earlier
    d = sweeps.follow_difference(b, a)
    assert d["kappa_max_rel"] < 1e-12 and d["lateral_max_over_L"] < 1e-12
    assert d["angle_max_rad"] < 1e-12 and d["speed_rel"] == 0.0
    late = Run(t[:-3], phi[3:], p)  # the motion 3 samples ahead of its clock: differs
    assert sweeps.follow_difference(late, a)["kappa_max_rel"] > 0.1
    with pytest.raises(ParameterError, match="share N"):
        sweeps.follow_difference(Run(t, phi, replace(p, f=3.0)), a)
