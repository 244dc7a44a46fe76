"""Starting a run from another resolution's state (grid sequencing, ``--init-from``)."""

import json

import numpy as np
import pytest

from ib_solver.__main__ import main
from ib_solver.fields import PatchArrays
from ib_solver.fields.layout import join_patches
from ib_solver.mesh import uniform_level
from ib_solver.run import checkpoint, io
from ib_solver.run.sequencing import linear_resample
from ib_solver.run.simulation import Simulation
from undulate_shared.validation import ParameterError

from .helpers import small_eel_config


def _grid(n):
    return uniform_level((2 * n, n), (0.0, 0.0), (2.0, 1.0), ("periodic", "periodic"))


def periodic_linear(a, src, d, dst):
    """Component ``d`` of the owned-layout array ``a`` on level ``src``, resampled onto
    ``dst`` by :func:`linear_resample` from a ghost-filled copy."""
    f = PatchArrays(src, d, 1)
    f.scatter(a)
    return linear_resample(f, src.face_origin(d), src.dx, dst.face_origin(d), dst.dx,
                           dst.face_shape(d))


def _flat(tree, prefix=""):
    """A nested checkpoint group as ``{path: value}``."""
    out = {}
    items = enumerate(tree) if isinstance(tree, list) else tree.items()
    for k, v in items:
        if isinstance(v, dict | list):
            out.update(_flat(v, f"{prefix}{k}/"))
        else:
            out[f"{prefix}{k}"] = v
    return out


def _smooth(x, y):
    return np.sin(np.pi * x + 0.3) * np.cos(2 * np.pi * y) + 0.5 * np.cos(3 * np.pi * x)


def _face_values(g, d):
    X, Y = np.meshgrid(*[g.face_coords(d, a) for a in range(2)], indexing="ij")
    return _smooth(X, Y)


def test_periodic_linear_maps_a_grid_onto_itself_exactly():
    g = _grid(12)
    a = np.random.default_rng(0).standard_normal(g.face_shape(1))
    b = periodic_linear(a, g, 1, g)
    assert np.array_equal(a, b)


@pytest.mark.parametrize("ratio", [2, 4 / 3, 0.5])
def test_periodic_linear_is_second_order_on_staggered_grids(ratio):
    errs = []
    for n in (12, 24, 48, 96):
        src, dst = _grid(n), _grid(round(n * ratio))
        e = 0.0
        for d in range(2):
            out = periodic_linear(_face_values(src, d), src, d, dst)
            e = max(e, float(np.abs(out - _face_values(dst, d)).max()))
        errs.append(e)
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all(orders[1:] > 1.9) and orders[-1] > 1.95, (errs, orders)   # tends to 2


_eel_cfg = small_eel_config


@pytest.fixture(scope="module")
def cut_run(tmp_path_factory):
    """A G1 run at 24 cells per L stopped after its first checkpoint (t = 0.1)."""
    out = tmp_path_factory.mktemp("cut")
    sim = Simulation(_eel_cfg(), outdir=out)
    assert sim.run(progress=False, max_steps=15) is None
    assert (out / "checkpoint.h5").exists()
    return out / "checkpoint.h5"


def test_init_from_the_same_resolution_continues_like_a_restart(cut_run, tmp_path):
    import shutil

    shutil.copytree(cut_run.parent, tmp_path / "resumed")
    resumed = Simulation(_eel_cfg(), outdir=tmp_path / "resumed", restart=True)
    seq = Simulation(_eel_cfg(), outdir=tmp_path / "seq", init_from=cut_run)
    assert seq.ib.t == resumed.ib.t and seq.ib.step_index == 0
    resumed.run(progress=False)
    s = seq.run(progress=False)
    for d in range(2):
        assert np.array_equal(seq.velocity()[d], resumed.velocity()[d])
    for k in ("W", "S", "a"):
        assert np.array_equal(getattr(seq.ib, k), getattr(resumed.ib, k))
    for k in ("centre", "V", "angle", "omega", "F"):
        assert np.array_equal(getattr(seq.ib.states[0], k), getattr(resumed.ib.states[0], k))
    assert s["init_from"]["t"] == pytest.approx(0.1, abs=0.02)
    assert s["init_from"]["resolution"] == 24.0
    assert seq.history.arrays()["t"][0] == s["init_from"]["t"]   # its own history only
    assert s["U_over_Uw_periods"] == [] and s["first_period"] is None   # no full period


def test_init_from_a_coarser_grid_interpolates_the_state(cut_run, tmp_path):
    fine = Simulation(_eel_cfg(resolution=36.0, output={"final_state": True}),
                      outdir=tmp_path / "fine", init_from=cut_run)
    state = checkpoint.integrator_state(io.read_checkpoint(cut_run))
    g24 = uniform_level((120, 48), (0.0, 0.0), (5.0, 2.0), ("periodic", "periodic"))
    src = join_patches(g24, state["fluid"]["levels"][0]["patches"], ["u0", "u1"])
    for d in range(2):
        want = periodic_linear(src[f"u{d}"], g24, d, fine.grid)
        assert np.array_equal(fine.velocity()[d], want)
    # the interpolated flow carries the coarse run's momentum (to the interpolation error)
    for d in range(2):
        m24 = float(src[f"u{d}"].sum()) * g24.dx**2
        m36 = float(fine.velocity()[d].sum()) * fine.grid.dx**2
        assert abs(m36 - m24) < 1e-3 * float(np.abs(src[f"u{d}"]).sum()) * g24.dx**2
    np.testing.assert_array_equal(fine.ib.states[0].V, state["bodies"][0]["V"])
    s = fine.run(progress=False)
    assert np.all(np.isfinite(fine.velocity()[0]))
    assert s["init_from"]["resolution"] == 24.0
    assert (tmp_path / "fine" / "final_state.h5").exists()
    assert not (tmp_path / "fine" / "checkpoint.h5").exists()


@pytest.mark.parametrize("over,key", [
    ({"body": {"gait": "G0"}}, "body.gait"),
    ({"fluid": {"mu": 1e-3}}, "fluid.mu"),
    ({"time": {"t_end": 0.05}}, "time.t_end"),
])
def test_init_from_refuses_another_configuration_naming_it(cut_run, over, key):
    with pytest.raises(ParameterError, match=key.replace(".", r"\.")):
        Simulation(_eel_cfg(**over), init_from=cut_run)


def test_init_from_may_change_the_time_step_and_the_advection_scheme(cut_run, tmp_path):
    """Numerical settings may differ from the source run's (a time-step or scheme study
    at a fixed grid); the state is continued and the step is the smaller one."""
    cfg = _eel_cfg(fluid={"advection": "upwind3", "cfl": 0.1},
                   ib={"deformation_velocity_time": "end"})
    sim = Simulation(cfg, outdir=tmp_path / "dt", init_from=cut_run)
    assert sim.init_from["resolution"] == 24.0
    dt_src = Simulation(_eel_cfg(), init_from=cut_run).choose_dt()
    assert sim.choose_dt() < dt_src
    assert sim.run(progress=False, max_steps=3) is None
    assert np.isfinite(sim.history.arrays()["b0_V"]).all()


def test_init_from_needs_a_periodic_domain(cut_run):
    cfg = _eel_cfg(domain={"bc": ["periodic", "wall"]}, frame={"enabled": False},
                   fringe={"enabled": False})
    with pytest.raises(ParameterError, match=r"domain\.bc"):
        Simulation(cfg, init_from=cut_run)


def test_final_state_is_kept_only_when_asked(tmp_path):
    cfg = _eel_cfg(time={"t_end": 0.02})
    Simulation(cfg, outdir=tmp_path / "a").run(progress=False)
    assert not (tmp_path / "a" / "final_state.h5").exists()
    with pytest.raises(ParameterError, match=r"output\.final_state"):
        Simulation(_eel_cfg(output={"final_state": "yes"}))


def test_cli_init_from_reports_the_source(cut_run, tmp_path, capsys):
    import yaml

    (tmp_path / "case.yaml").write_text(yaml.safe_dump(_eel_cfg()))
    code = main(["run", "--config", str(tmp_path / "case.yaml"), "--set", "resolution=30",
                 "--set", "time.t_end=0.15", "--init-from", str(cut_run), "--json"])
    out = json.loads(capsys.readouterr().out)
    assert code == 0, out
    assert out["init_from"]["resolution"] == 24.0 and out["resolution"] == 30.0
    assert out["grid"] == [150, 60]
    code = main(["run", "--case", "eel2d-frame", "--set", "resolution=24",
                 "--init-from", str(cut_run), "--json"])
    out = json.loads(capsys.readouterr().out)
    # the shipped case is not the test's configuration: refused, naming what differs
    assert code == 2 and "differs in" in out["error"] and "init_from" in out["error"]


def test_a_sequenced_run_restarts_bit_for_bit_and_remembers_its_source(cut_run, tmp_path):
    cfg = _eel_cfg(resolution=30.0)
    full = Simulation(cfg, outdir=tmp_path / "full", init_from=cut_run)
    s_full = full.run(progress=False)
    cut = Simulation(cfg, outdir=tmp_path / "cut", init_from=cut_run)
    assert cut.next_ckpt == pytest.approx(0.2)          # the schedule continues after t0
    assert cut.run(progress=False, max_steps=12) is None
    assert (tmp_path / "cut" / "checkpoint.h5").exists()
    resumed = Simulation(cfg, outdir=tmp_path / "cut", restart=True, init_from=cut_run)
    assert resumed.ib.t > 0.2 - 1e-9                     # from its own checkpoint, not the source
    s = resumed.run(progress=False)
    for d in range(2):
        assert np.array_equal(resumed.velocity()[d], full.velocity()[d])
    assert s["init_from"] == s_full["init_from"]


def test_state_times_keep_states_without_changing_the_run(tmp_path):
    """``output.state_times`` keeps the state at the first step at or after each time, as a
    file another run starts from; the steps are those of a run that keeps none."""
    plain = Simulation(_eel_cfg(), outdir=tmp_path / "plain")
    plain.run(progress=False)
    kept = Simulation(_eel_cfg(output={"state_times": [0.05, 0.17]}), outdir=tmp_path / "kept")
    kept.run(progress=False)
    for d in range(2):
        assert np.array_equal(kept.velocity()[d], plain.velocity()[d])
    t = plain.history.arrays()["t"]
    for want, name in ((0.05, "state_t0.05.h5"), (0.17, "state_t0.17.h5")):
        tree = io.read_checkpoint(tmp_path / "kept" / name)
        got = float(checkpoint.integrator_state(tree)["t"])
        assert got == t[np.searchsorted(t, want - 1e-12)]           # the first step at or after
        assert want - 1e-12 <= got < want + 0.011
    # a state is a start for a run at another resolution
    fine = Simulation(_eel_cfg(resolution=30.0), init_from=tmp_path / "kept" / "state_t0.17.h5")
    assert fine.init_from["t"] == pytest.approx(got) and fine.init_from["resolution"] == 24.0


def test_state_times_survive_a_restart(tmp_path):
    """A run killed after its first checkpoint (t = 0.1) has kept the early state under its
    unfinished name only, which a workflow manager clearing a failed job's declared outputs
    leaves alone; resumed, it writes the later state and delivers both when it finishes."""
    cfg = _eel_cfg(output={"state_times": [0.05, 0.2]})
    out = tmp_path / "r"
    assert Simulation(cfg, outdir=out).run(progress=False, max_steps=15) is None
    early, late = out / "state_t0.05.h5", out / "state_t0.2.h5"
    assert not early.exists() and not late.exists()
    unfinished = out / "unfinished_state_t0.05.h5"
    assert unfinished.exists()
    stamp = unfinished.stat().st_mtime_ns
    resumed = Simulation(cfg, outdir=out, restart=True)
    assert resumed.pending_states == [0.2]
    resumed.run(progress=False)
    assert late.exists() and early.stat().st_mtime_ns == stamp       # moved, not rewritten
    assert not list(out.glob("unfinished_*"))
    # the same run uninterrupted keeps the same states, bit for bit
    ref = tmp_path / "ref"
    Simulation(cfg, outdir=ref).run(progress=False)
    for name in ("state_t0.05.h5", "state_t0.2.h5"):
        a = _flat(checkpoint.integrator_state(io.read_checkpoint(out / name)))
        b = _flat(checkpoint.integrator_state(io.read_checkpoint(ref / name)))
        assert a.keys() == b.keys()
        for k in a:
            assert np.array_equal(np.asarray(a[k]), np.asarray(b[k])), k


def test_a_state_removed_while_the_run_was_stopped_is_an_error(tmp_path):
    cfg = _eel_cfg(output={"state_times": [0.05]})
    out = tmp_path / "r"
    assert Simulation(cfg, outdir=out).run(progress=False, max_steps=15) is None
    (out / "unfinished_state_t0.05.h5").unlink()
    with pytest.raises(RuntimeError, match=r"state at t = 0\.05 .* is missing"):
        Simulation(cfg, outdir=out, restart=True)       # refused before any step


@pytest.mark.parametrize("times,match", [
    (0.5, r"output\.state_times must be a list"),
    ([0.1, 0.3], r"output\.state_times\[1\] must be in \(0, 0\.3\)"),
    ([0.0], r"output\.state_times\[0\] must be in \(0, 0\.3\)"),
    ([0.2, 0.1], r"output\.state_times must be strictly ascending"),
])
def test_state_times_are_checked(times, match):
    with pytest.raises(ParameterError, match=match):
        Simulation(_eel_cfg(output={"state_times": times}))
