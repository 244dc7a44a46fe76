"""Checkpoint format: per level and patch, a format version, the old layout read exactly."""

import json
import shutil
from pathlib import Path

import h5py
import numpy as np
import pytest

from ib_solver.fluid.navier_stokes import INSSolver
from ib_solver.mesh import uniform_level
from ib_solver.run import checkpoint, io
from ib_solver.run.config import DEFAULTS, merge
from ib_solver.run.simulation import Simulation
from undulate_shared.validation import ParameterError

DATA = Path(__file__).parent / "data"


def _legacy_config():
    """The run of ``data/legacy_checkpoint.h5``: its recorded configuration plus the run
    control of ``data/make_legacy_checkpoint.py`` (t_end 0.3 s, a checkpoint every 0.1 s)."""
    tree = io.read_checkpoint(DATA / "legacy_checkpoint.h5")
    cfg = merge(DEFAULTS, json.loads(tree["config_json"]))
    cfg["time"]["t_end"] = 0.3
    cfg["output"]["checkpoint_interval"] = 0.1
    return cfg


def test_a_format_1_checkpoint_resumes_where_an_uninterrupted_run_ends(tmp_path, capsys):
    """The checkpoint written by the uniform-grid code (dcd3033, ``data/``) is read as one
    patch: resumed, the run ends bit for bit where this code's uninterrupted run ends (which
    reproduces that code's numbers, see VALIDATION.md)."""
    cfg = _legacy_config()
    tree = io.read_checkpoint(DATA / "legacy_checkpoint.h5")
    assert "format_version" not in tree and "u0" in tree["integrator"]   # really format 1
    out = tmp_path / "resumed"
    out.mkdir()
    shutil.copy(DATA / "legacy_checkpoint.h5", out / "checkpoint.h5")
    resumed = Simulation(cfg, outdir=out, restart=True)
    assert "format-1 checkpoint" in capsys.readouterr().err
    assert resumed.ib.step_index == 10 and resumed.ib.t == pytest.approx(0.1)
    resumed.run(progress=False)
    full = Simulation(cfg)
    full.run(progress=False)
    assert resumed.ib.step_index == full.ib.step_index
    for a, b in zip(resumed.velocity(), full.velocity(), strict=True):
        assert np.array_equal(a, b)
    assert np.array_equal(resumed.fluid.pressure, full.fluid.pressure)
    for k in ("centre", "V", "angle", "omega", "F", "T"):
        assert np.array_equal(getattr(resumed.ib.states[0], k), getattr(full.ib.states[0], k))
    assert np.array_equal(resumed.ib.W, full.ib.W)


def test_checkpoints_carry_their_format_and_a_newer_one_is_refused(tmp_path):
    cfg = _legacy_config()
    out = tmp_path / "r"
    assert Simulation(cfg, outdir=out).run(progress=False, max_steps=12) is None
    tree = io.read_checkpoint(out / "checkpoint.h5")
    assert tree["format_version"] == checkpoint.FORMAT_VERSION == 2
    patches = tree["integrator"]["fluid"]["levels"][0]["patches"]
    assert len(patches) == 1 and set(patches[0]) >= {"lo", "hi", "u0", "u1", "p", "n_prev_0"}
    with h5py.File(out / "checkpoint.h5", "r+") as f:
        del f["format_version"]
        f["format_version"] = 3
    with pytest.raises(ParameterError, match="format-3 checkpoint, newer than"):
        Simulation(cfg, outdir=out, restart=True)


@pytest.mark.parametrize("bc", [("periodic", "periodic"), ("inflow-outflow", "wall")])
def test_a_fluid_state_does_not_depend_on_the_cut_into_patches(bc):
    """A state written by a level cut into 3 x 2 patches loads into one patch (and back)
    with every value, and the next steps of both are the same to round-off."""
    kw = {"inflow": 0.5} if bc[0] == "inflow-outflow" else {}
    cut = uniform_level((24, 12), (0.0, 0.0), (2.0, 1.0), bc, patches=(3, 2), **kw)
    one = uniform_level((24, 12), (0.0, 0.0), (2.0, 1.0), bc, **kw)
    a, b = INSSolver(cut, 1.0, 0.01, workers=1), INSSolver(one, 1.0, 0.01, workers=1)
    rng = np.random.default_rng(5)
    a.set_velocity([rng.standard_normal(one.face_shape(d)) for d in range(2)])
    a.project()
    for _ in range(2):
        a.advance(0.01)
    state = a.state_dict()
    assert len(state["levels"][0]["patches"]) == 6
    b.load_state_dict(state)
    for x, y in zip(a.velocity_arrays(), b.velocity_arrays(), strict=True):
        assert np.array_equal(x, y)
    assert np.array_equal(a.pressure, b.pressure)
    for _ in range(3):
        a.advance(0.01)
        b.advance(0.01)
    for x, y in zip(a.velocity_arrays(), b.velocity_arrays(), strict=True):
        np.testing.assert_allclose(x, y, rtol=0, atol=1e-13 * np.abs(y).max())
    c = INSSolver(cut, 1.0, 0.01, workers=1).load_state_dict(b.state_dict())
    assert np.array_equal(c.pressure, b.pressure)
    with pytest.raises(ParameterError, match="do not cover"):
        del state["levels"][0]["patches"][3]
        INSSolver(one, 1.0, 0.01).load_state_dict(state)
