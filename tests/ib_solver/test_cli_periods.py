"""Per-period body velocity of a run file (``python -m ib_solver periods``)."""

import json

import h5py
import numpy as np
import pytest

from ib_solver.__main__ import main
from ib_solver.run.history import full_periods, interval_mean
from ib_solver.run.simulation import Simulation
from ib_solver.run.summaries import period_velocities

from .helpers import small_eel_config


def test_period_velocities_of_a_linear_signal_are_exact():
    """V = (a + b t, c) sampled unevenly over [0.3, 3.7]: the full periods are [1, 2] and
    [2, 3] (T = 1), and their means are a + b (k + 1/2), c exactly."""
    t = np.sort(np.concatenate([[0.3, 3.7], np.random.default_rng(1).uniform(0.3, 3.7, 200)]))
    V = np.stack([0.5 + 0.25 * t, np.full_like(t, -0.1)], axis=1)
    assert full_periods(t, 1.0) == [(1.0, 2.0), (2.0, 3.0)]
    rows = period_velocities(t, V, 1.0)
    assert [r["period"] for r in rows] == [2, 3]
    for r, k in zip(rows, (1, 2), strict=True):
        np.testing.assert_allclose(r["V"], [0.5 + 0.25 * (k + 0.5), -0.1], rtol=1e-13)
        assert r["speed"] == pytest.approx(np.hypot(*r["V"]), rel=1e-13)
    assert full_periods(t, 0.5) == [(k * 0.5, (k + 1) * 0.5) for k in range(1, 7)]
    assert period_velocities(t[:1], V[:1], 1.0) == []


@pytest.fixture(scope="module")
def eel_run(tmp_path_factory):
    """A short G1 eel run (24 cells per L) killed after its checkpoint at t = 0.1, and the
    same run finished, with its diagnostics."""
    cfg = small_eel_config()
    d = tmp_path_factory.mktemp("periods")
    assert Simulation(cfg, outdir=d / "cut").run(progress=False, max_steps=15) is None
    Simulation(cfg, outdir=d / "full").run(progress=False)
    return d


def test_cli_reads_checkpoints_and_diagnostics_alike(eel_run, capsys):
    assert main(["periods", str(eel_run / "full" / "diagnostics.h5"), "--period", "0.1",
                 "--json"]) == 0
    full = json.loads(capsys.readouterr().out)
    with h5py.File(eel_run / "full" / "diagnostics.h5", "r") as f:
        t, V = f["series/t"][()], f["series/b0_V"][()]
    assert [r["period"] for r in full["periods"]] == [1, 2, 3]
    for r in full["periods"]:
        np.testing.assert_allclose(r["V"], interval_mean(t, V, r["t0"], r["t1"]), rtol=1e-12)
    assert full["resolution"] == 24.0 and full["t_last"] == pytest.approx(0.3)
    # the killed run's checkpoint holds the same history up to t = 0.1: the same first period
    assert main(["periods", str(eel_run / "cut" / "checkpoint.h5"), "--period", "0.1",
                 "--json"]) == 0
    cut = json.loads(capsys.readouterr().out)
    assert [r["period"] for r in cut["periods"]] == [1]
    np.testing.assert_allclose(cut["periods"][0]["V"], full["periods"][0]["V"], rtol=1e-12)
    # the default period is the body's tail beat, 1 s: no full period in 0.3 s
    assert main(["periods", str(eel_run / "full" / "diagnostics.h5")]) == 0
    text = capsys.readouterr().out
    assert "period 1 s" in text and "no full period recorded yet" in text


def test_cli_refuses_other_files_and_bad_periods(eel_run, tmp_path, capsys):
    other = tmp_path / "other.h5"
    with h5py.File(other, "w") as f:
        f["x"] = 1.0
    assert main(["periods", str(other), "--json"]) == 2
    assert "neither a checkpoint nor a diagnostics file" in json.loads(capsys.readouterr().out)["error"]
    assert main(["periods", str(eel_run / "full" / "diagnostics.h5"), "--period", "0",
                 "--json"]) == 2
    assert "--period must be in (0, inf)" in json.loads(capsys.readouterr().out)["error"]
