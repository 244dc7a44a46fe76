"""Checkpoint/restart bit for bit, outputs read back with VTK, the CLI and refused configurations."""

import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

from ib_solver.fluid.timestep import SimulationBlowUp
from ib_solver.run.config import merge, validate
from ib_solver.run.io import read_diagnostics
from ib_solver.run.simulation import Simulation
from undulate_shared.validation import ParameterError

from .helpers import lab_eel_config

_eel_cfg = lab_eel_config


def test_checkpoint_restart_is_bit_for_bit(tmp_path):
    full = Simulation(_eel_cfg(), outdir=tmp_path / "full")
    full.run(progress=False)
    killed = Simulation(_eel_cfg(), outdir=tmp_path / "cut")
    assert killed.run(progress=False, max_steps=27) is None  # "killed" after 27 steps
    assert (tmp_path / "cut" / "checkpoint.h5").exists()
    assert not (tmp_path / "cut" / "diagnostics.h5").exists()   # nothing looks complete
    assert not (tmp_path / "cut" / "fields.vtkhdf").exists()
    resumed = Simulation(_eel_cfg(), outdir=tmp_path / "cut", restart=True)
    assert 0 < resumed.ib.step_index < 27                      # it really restarted mid-run
    resumed.run(progress=False)
    assert resumed.ib.step_index == full.ib.step_index
    for d in range(2):
        assert np.array_equal(resumed.velocity()[d], full.velocity()[d])
    assert np.array_equal(resumed.fluid.pressure, full.fluid.pressure)
    for k in ("centre", "V", "R", "omega", "F", "T"):
        assert np.array_equal(getattr(resumed.ib.states[0], k), getattr(full.ib.states[0], k))
    s_full, _ = read_diagnostics(tmp_path / "full" / "diagnostics.h5")
    s_cut, _ = read_diagnostics(tmp_path / "cut" / "diagnostics.h5")
    assert s_full.keys() == s_cut.keys()
    for k in s_full:
        assert np.array_equal(s_full[k], s_cut[k]), k
    # the restarted field series equals the uninterrupted one, read back with VTK
    a = _read_image(tmp_path / "full" / "fields.vtkhdf")
    b = _read_image(tmp_path / "cut" / "fields.vtkhdf")
    assert len(a) == len(b) == 5
    for x, y in zip(a, b, strict=True):
        assert np.array_equal(x, y)
    assert not (tmp_path / "cut" / "checkpoint.h5").exists()


def test_restart_refuses_a_checkpoint_of_another_configuration(tmp_path):
    killed = Simulation(_eel_cfg(), outdir=tmp_path / "cut")
    assert killed.run(progress=False, max_steps=27) is None
    with pytest.raises(ValueError, match="different configuration"):
        Simulation(_eel_cfg(body={"gait": "G0"}), outdir=tmp_path / "cut", restart=True)
    # t_end is run control, not physics: a longer run may continue the same checkpoint
    longer = Simulation(_eel_cfg(time={"t_end": 0.5}), outdir=tmp_path / "cut", restart=True)
    assert 0 < longer.ib.step_index < 27


@pytest.mark.parametrize("ckpt", [0.05, 0.0])
def test_a_resumed_run_may_change_its_fft_threads_and_checkpoint_interval(tmp_path, ckpt):
    """fluid.workers and output.checkpoint_interval are run control: a run killed with 2 FFT
    threads resumes with 1 (and another checkpoint interval, or none) and ends bit for bit
    where the uninterrupted 2-thread run does."""
    full = Simulation(_eel_cfg(fluid={"workers": 2}), outdir=tmp_path / "full")
    full.run(progress=False)
    killed = Simulation(_eel_cfg(fluid={"workers": 2}), outdir=tmp_path / "cut")
    assert killed.run(progress=False, max_steps=27) is None
    resumed = Simulation(_eel_cfg(fluid={"workers": 1}, output={"checkpoint_interval": ckpt}),
                         outdir=tmp_path / "cut", restart=True)
    assert 0 < resumed.ib.step_index < 27 and resumed.fluid.workers == 1
    t0 = resumed.ib.t
    assert resumed.next_ckpt == (math.inf if ckpt == 0 else pytest.approx(
        (math.floor(t0 / ckpt) + 1) * ckpt))
    resumed.run(progress=False)
    assert resumed.ib.step_index == full.ib.step_index
    for d in range(2):
        assert np.array_equal(resumed.velocity()[d], full.velocity()[d])
    assert np.array_equal(resumed.ib.states[0].V, full.ib.states[0].V)
    s_full, _ = read_diagnostics(tmp_path / "full" / "diagnostics.h5")
    s_cut, _ = read_diagnostics(tmp_path / "cut" / "diagnostics.h5")
    for k in s_full:
        assert np.array_equal(s_full[k], s_cut[k]), k


def test_restart_resumes_a_checkpoint_from_before_a_key_was_added(tmp_path):
    """A checkpoint whose recorded configuration lacks a key added since (here
    ``ib.deformation_velocity_time``) was written by code that behaved as the key's default: it
    resumes a run at the default and is refused by a run at another value."""
    from ib_solver.run import io

    killed = Simulation(_eel_cfg(), outdir=tmp_path / "cut")
    assert killed.run(progress=False, max_steps=27) is None
    ck = tmp_path / "cut" / "checkpoint.h5"
    tree = io.read_checkpoint(ck)
    old = json.loads(tree["config_json"])
    del old["ib"]["deformation_velocity_time"]
    tree["config_json"] = json.dumps(old, sort_keys=True)
    io.write_checkpoint(ck, tree)
    with pytest.raises(ValueError, match="different configuration"):
        Simulation(_eel_cfg(ib={"deformation_velocity_time": "end"}), outdir=tmp_path / "cut",
                   restart=True)
    resumed = Simulation(_eel_cfg(), outdir=tmp_path / "cut", restart=True)
    assert 0 < resumed.ib.step_index < 27
    # a key this version does not know is refused, naming it
    old["ib"]["no_such_key"] = 1
    tree["config_json"] = json.dumps(old, sort_keys=True)
    io.write_checkpoint(ck, tree)
    with pytest.raises(ValueError, match="no_such_key"):
        Simulation(_eel_cfg(), outdir=tmp_path / "cut", restart=True)


def _read_image(path):
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy

    r = vtk.vtkHDFReader()
    r.SetFileName(str(path))
    r.UpdateInformation()
    n = r.GetNumberOfSteps()
    out = []
    for k in range(n):
        r.SetStep(k)
        r.Update()
        img = r.GetOutput()
        out.append(vtk_to_numpy(img.GetPointData().GetArray("pressure")).copy())
    return out


def test_outputs_read_back_with_vtk(tmp_path):
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy

    sim = Simulation(_eel_cfg(time={"t_end": 0.2}), outdir=tmp_path)
    sim.run(progress=False)
    r = vtk.vtkHDFReader()
    r.SetFileName(str(tmp_path / "fields.vtkhdf"))
    r.UpdateInformation()
    assert r.GetNumberOfSteps() == 3
    r.SetStep(2)
    r.Update()
    img = r.GetOutput()
    assert img.GetDimensions()[:2] == (64, 32)
    vel = vtk_to_numpy(img.GetPointData().GetArray("velocity"))
    ref = sim.cell_velocity()  # last frame is the final state
    assert np.allclose(vel[:, 0], ref[..., 0].T.ravel())
    p = vtk.vtkHDFReader()
    p.SetFileName(str(tmp_path / "points.vtkhdf"))
    p.UpdateInformation()
    assert p.GetNumberOfSteps() == len(sim.points_t)
    p.SetStep(p.GetNumberOfSteps() - 1)
    p.Update()
    pts = vtk_to_numpy(p.GetOutput().GetPoints().GetData())
    X = sim.ib.points(sim.bodies[0], sim.ib.states[0], sim.ib.t)
    assert np.allclose(pts[:, :2], X)
    assert p.GetOutput().GetNumberOfCells() == X.shape[0]   # one vertex per point


def test_blow_up_stops_with_when_and_where_and_leaves_nothing_complete(tmp_path):
    cfg = _eel_cfg(time={"t_end": 0.4, "cfl_hard": 0.02})
    sim = Simulation(cfg, outdir=tmp_path)
    with pytest.raises(SimulationBlowUp, match=r"step \d+, t = .* at x = \("):
        sim.run(progress=False)
    assert not (tmp_path / "fields.vtkhdf").exists()
    assert not (tmp_path / "diagnostics.h5").exists()
    assert (tmp_path / "fields.vtkhdf.part").exists()


@pytest.mark.parametrize("over,key", [
    ({"fluid": {"mu": -1.0}}, "fluid.mu"),
    ({"body": {"centre": [0.1, 1.0]}}, "body.centre"),
    ({"body": {"centre": [9.0, 1.0]}}, "body.centre"),
    ({"resolution": 2.0}, "ib.kernel"),
    ({"ib": {"kernel": "IB_9"}}, "ib.kernel"),
    ({"time": {"t_end": -1}}, "time.t_end"),
    ({"fluid": {"workers": 0}}, "fluid.workers"),
])
def test_bad_config_refused_naming_the_key(over, key):
    cfg = merge(_eel_cfg(), over) if "body" not in over else merge(
        _eel_cfg(body={"type": "cylinder", "diameter": 0.5}), over)
    with pytest.raises(ParameterError, match=key.replace(".", r"\.")):
        Simulation(cfg)


def test_unknown_key_refused():
    with pytest.raises(ParameterError, match="viscosity"):
        validate({"fluid": {"viscosity": 1.0}})


def _cli(*args):
    env = dict(os.environ, NUMBA_THREADING_LAYER="workqueue")
    return subprocess.run([sys.executable, "-m", "ib_solver", *args], capture_output=True,
                          text=True, env=env, timeout=300)


def test_cli_json_summary_fixed_body():
    p = _cli("run", "--case", "cylinder-re40", "--set", "resolution=4", "--set",
             "time.t_end=2", "--set", "analysis.t_avg=1", "--json")
    assert p.returncode == 0, p.stderr
    lines = [ln for ln in p.stdout.splitlines() if ln.strip()]
    assert len(lines) == 1
    s = json.loads(lines[0])
    assert {"Cd", "Cl_amplitude", "recirculation_length"} <= s.keys()
    assert s["grid"] == [256, 128] and s["Cd"] > 0


def test_cli_json_summary_swimmer_and_refusal(tmp_path):
    cfg = tmp_path / "eel.yaml"
    cfg.write_text(
        "domain: {lower: [0, 0], upper: [4, 2], bc: [periodic, periodic]}\n"
        "resolution: 16\nfluid: {mu: 0.00014, U_inf: [0, 0]}\nfringe: {enabled: false}\n"
        "body: {type: eel, centre: [2.2, 1.0]}\ntime: {t_end: 1.2, dt_max: 0.01}\n")
    p = _cli("run", "--config", str(cfg), "--out", str(tmp_path / "run"), "--json")
    assert p.returncode == 0, p.stderr
    s = json.loads(p.stdout)
    assert np.isfinite(s["U_over_Uw"]) and s["U_over_Uw"] > 0
    # the axial speed -mean V_x is the comparison's U: the same quadrature of the
    # diagnostics series written to disk
    from comparison.resolved import period_mean
    from ib_solver.run.io import read_diagnostics
    series, _ = read_diagnostics(tmp_path / "run" / "diagnostics.h5")
    t, V = series["t"], series["b0_V"]
    axial = period_mean(t, -V[:, 0], 1.0)   # f = 1, L = 1
    assert s["U_axial_over_Uw"] == pytest.approx(axial, rel=1e-12)
    lateral = period_mean(t, V[:, 1], 1.0)
    np.testing.assert_allclose(s["V_mean_last_period"], [-axial, lateral], rtol=1e-12)
    assert 0 < s["U_axial_over_Uw"] <= s["U_over_Uw"]
    assert len(s["U_axial_over_Uw_periods"]) == len(s["U_over_Uw_periods"]) == 1
    from comparison.resolved import per_period_means
    assert s["U_axial_over_Uw_periods"] == pytest.approx(per_period_means(t, -V[:, 0], 1.0),
                                                         rel=1e-12)
    assert "first_period" not in s               # a run from rest: periods from 1
    bad = _cli("run", "--config", str(cfg), "--set", "fluid.mu=-0.1", "--json")
    assert bad.returncode == 2
    assert "fluid.mu" in json.loads(bad.stdout)["error"]


def test_a_recorded_configuration_without_a_later_key_means_the_old_behaviour():
    """``amr.point_values`` became true by default after checkpoints without it were written
    (with the means of the fine faces): such a record reads as ``point_values: false``, so
    it resumes only under the scheme it was run with, and the refusal names the key."""
    from ib_solver.run.checkpoint import config_differences
    from ib_solver.run.config import DEFAULTS, merge, record, recorded, validate

    cfg = validate(merge(DEFAULTS, {"amr": {"levels": 2, "ratios": [2],
                                            "vorticity_thresholds": [1.0]}}))
    assert cfg["amr"]["point_values"] is True
    old = record(cfg)
    del old["amr"]["point_values"]
    back = recorded(json.dumps(old))
    assert back["amr"]["point_values"] is False
    assert config_differences(back, record(cfg)) == ["amr.point_values: False != True"]
    assert recorded(json.dumps(record(cfg))) == record(cfg)
