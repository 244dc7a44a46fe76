"""Power budget closure, parameter validation and the command line."""

import json
import subprocess
import sys

import numpy as np
import pytest

from reduced_model.flow import ExternalFlow
from reduced_model.params import TABLE1, TABLE2, ChainParams
from reduced_model.power import TERMS, power_budget
from reduced_model.simulate import simulate
from undulate_shared.validation import ParameterError


@pytest.mark.parametrize("model", ["pm", "leading-order"])
def test_power_budget_closes_over_a_steady_cycle(model):
    p = TABLE2.replace(N=20)
    r = simulate(p, model, periods=3, samples_per_period=32, rtol=1e-7)
    pb = power_budget(r)
    assert set(TERMS) <= set(pb)
    assert pb["P_m"] > 0 and pb["P_d_y"] < 0 and pb["P_d_x"] < 0  # muscles in, drag out
    # stated tolerance: each pair cancels to 1e-4 of the muscle power
    tol = 1e-4 * pb["P_m"]
    assert abs(pb["P_m"] + pb["P_e_omega"]) < tol
    assert abs(pb["P_d_y"] + pb["P_e_y"]) < tol
    assert abs(pb["P_d_x"] + pb["P_e_x"]) < tol
    if model == "pm":  # the PM springs store no energy over a cycle: they pass it on
        assert abs(pb["P_e_omega"] + pb["P_e_y"] + pb["P_e_x"]) < 1e-3 * pb["P_m"]


def test_power_series_is_the_kinetic_energy_rate():
    # not averaged: sum of the terms of Eq. 47 equals d/dt (sum m v^2 / 2) at every sample
    from reduced_model.power import power_series

    p = TABLE1.replace(N=8)
    r = simulate(p, "pm", periods=0.5, samples_per_period=400, rtol=1e-9)
    ser = power_series(r)
    ke_y = 0.5 * (p.m * r.v**2).sum(axis=1)
    rate = np.gradient(ke_y, r.t)
    rhs = ser["P_d_y"] + ser["P_e_y"]
    inner = slice(5, -5)
    assert np.abs(rate[inner] - rhs[inner]).max() < 1e-3 * np.abs(rhs).max()


@pytest.mark.parametrize(
    "kwargs, name",
    [({"N": 1}, "N"), ({"E": -1.0}, "E"), ({"drag": "stokes"}, "drag"), ({"radius": -0.01}, "radius")],
)
def test_bad_parameters_are_refused_by_name(kwargs, name):
    with pytest.raises(ParameterError, match=name):
        ChainParams(**kwargs)


def test_bad_model_and_incompatible_options_are_refused():
    with pytest.raises(ParameterError, match="model"):
        simulate(TABLE2.replace(N=4), "rigid", periods=1)
    with pytest.raises(ParameterError, match="lighthill"):
        simulate(TABLE1.replace(N=4), "leading-order", periods=1)
    with pytest.raises(ParameterError, match="lighthill"):
        simulate(TABLE1.replace(N=4), "pm", periods=1, external_flow=ExternalFlow(0.1, 1, 1))
    with pytest.raises(ParameterError, match="A_f"):
        ExternalFlow(-0.1, 1.0, 1.0)
    with pytest.raises(ParameterError, match="rtol"):
        simulate(TABLE2.replace(N=4), "pm", periods=1, rtol=0.5)


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "reduced_model", *args], capture_output=True,
                          text=True, timeout=600)


def test_cli_run_json_prints_one_object_with_U_over_Uw(tmp_path):
    out = tmp_path / "run.h5"
    proc = _cli("run", "--body", "table2", "--set", "N=6", "--periods", "1.5",
                "--samples-per-period", "20", "--json", "--out", str(out))
    assert proc.returncode == 0, proc.stderr
    lines = [ln for ln in proc.stdout.splitlines() if ln.strip()]
    assert len(lines) == 1
    d = json.loads(lines[0])
    assert d["U_axial_over_Uw"] > 0  # head first
    assert d["params"]["N"] == 6 and d["params"]["drag"] == "lighthill"
    assert out.exists()


def test_cli_refuses_unknown_key_and_bad_value_naming_it():
    proc = _cli("run", "--set", "stiffness=3", "--json")
    assert proc.returncode != 0 and "stiffness" in json.loads(proc.stdout)["error"]
    proc = _cli("run", "--set", "E=-5", "--json")
    assert proc.returncode != 0 and "E must be" in json.loads(proc.stdout)["error"]


def test_actuations_sample_the_kinematics_laws_at_the_joints():
    from kinematics.curvature_law import CurvatureLaw
    from kinematics.gaits import GAITS
    from reduced_model.actuation import CurvatureLawActuation, NoActuation, TravellingWave

    p = TABLE1.replace(N=10)
    s = p.h * np.arange(1, p.N)  # joint j at s = (j+1) h
    t = 0.3 / p.f
    law = CurvatureLaw(GAITS["G1"], L=p.L, f=p.f, ramp=False)
    act = CurvatureLawActuation("G1", ramp=False)
    assert np.allclose(act.kappa(p, t), law.kappa(s, t), rtol=1e-13, atol=0)
    assert np.allclose(CurvatureLawActuation(GAITS["G1"].params, ramp=False).kappa(p, t), law.kappa(s, t))
    k = 2 * np.pi / p.L  # y0'' of Eq. 11 by hand
    assert np.allclose(TravellingWave(ramp=False).kappa(p, t),
                       -p.B * k**2 * np.cos(k * s - 2 * np.pi * p.f * t), rtol=1e-13)
    # the smooth start: zero at t = 0, full after one period
    assert np.all(TravellingWave().kappa(p, 0.0) == 0)
    assert np.allclose(TravellingWave().kappa(p, 1.0 / p.f + t), TravellingWave(ramp=False).kappa(p, t))
    assert np.all(NoActuation().kappa(p, t) == 0)
