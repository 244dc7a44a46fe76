"""The following frame: exact for uniform flow, consistent with the lab frame, restartable."""

import numpy as np
import pytest

from ib_solver.run.config import DEFAULTS, merge
from ib_solver.run.simulation import Simulation
from undulate_shared.validation import ParameterError


def _free_cfg(**over):
    base = {
        "domain": {"lower": [0.0, 0.0], "upper": [4.0, 2.0], "bc": ["periodic", "periodic"]},
        "resolution": 16.0,
        "fluid": {"rho": 1.0, "mu": 0.01, "U_inf": [0.7, -0.2]},
        "fringe": {"enabled": True, "x0": 3.0, "x1": 4.0, "sigma_max": 5.0},
        "frame": {"enabled": True, "tau": 0.1},
        "body": {"type": "free_cylinder", "centre": [1.0, 1.0], "diameter": 0.5},
        "time": {"t_end": 1.0, "dt_max": 0.02},
        "analysis": {"t_avg": 0.0},
    }
    return merge(merge(DEFAULTS, base), over)


def test_free_body_carried_by_uniform_flow_is_exact_in_the_following_frame():
    # Lab frame: the fluid and the neutrally buoyant cylinder move at U; the fringe's
    # target is U.  The frame accelerates to follow the body (W -> U_x), so in it the
    # fluid must stay uniform at U - W (fringe target shifted, fictitious force applied
    # everywhere) and the lab-frame record must be the lab-frame motion exactly.
    sim = Simulation(_free_cfg())
    sim.run(progress=False)
    U = np.array([0.7, -0.2])
    H = sim.history.arrays()
    t = H["t"]
    assert np.abs(H["b0_V"] - U).max() < 1e-12
    assert np.abs(H["b0_centre"] - (np.array([1.0, 1.0]) + t[:, None] * U)).max() < 1e-12
    assert np.abs(H["b0_F"]).max() < 1e-10
    ib = sim.ib
    # the frame caught up with the body along x only, and the body sits at the target
    assert abs(ib.W[0] - 0.7) < 5e-3 and ib.W[1] == 0.0
    assert abs(ib.states[0].centre[0] - 1.0) < 5e-3
    u = sim.velocity()
    for d in range(2):
        assert np.abs(u[d] - (U[d] - ib.W[d])).max() < 1e-12
    assert np.allclose(H["frame_S"][-1, 0] + ib.states[0].centre[0], H["b0_centre"][-1, 0],
                       atol=1e-14)


def test_frame_velocity_follows_the_controllers_exact_response_at_first_order():
    # e'' + 2 e'/tau + e/tau^2 = 0, e(0) = 0, e'(0) = U  =>  W = U (1 - (1 - t/tau) exp(-t/tau));
    # the controller is explicit (a^n acts over the next step): first order in dt
    err = []
    for dt in (0.005, 0.00125):
        sim = Simulation(_free_cfg(time={"t_end": 1.0, "dt_max": dt}))
        sim.run(progress=False)
        H = sim.history.arrays()
        t, tau = H["t"], 0.1
        exact = 0.7 * (1 - (1 - t / tau) * np.exp(-t / tau))
        err.append(np.abs(H["frame_W"][:, 0] - exact).max())
    assert err[1] < 0.03 * 0.7
    assert np.log(err[0] / err[1]) / np.log(4.0) > 0.9


def _eel_cfg(frame: bool, **over):
    base = {
        "domain": {"lower": [0.0, 0.0], "upper": [5.0, 2.0], "bc": ["periodic", "periodic"]},
        "resolution": 24.0,
        "fluid": {"rho": 1.0, "mu": 0.785 / 5609.0, "U_inf": [0.0, 0.0]},
        "fringe": {"enabled": False},
        "body": {"type": "eel", "centre": [3.0, 1.0], "gait": "G1", "ramp": True},
        "time": {"t_end": 2.0, "dt_max": 0.01},
        "analysis": {"t_avg": 0.0},
    }
    if frame:
        base["body"]["centre"] = [1.5, 1.0]
        base["frame"] = {"enabled": True, "tau": 1.0}
        base["fringe"] = {"enabled": True, "x0": 4.0, "x1": 5.0, "sigma_max": 10.0}
    return merge(merge(DEFAULTS, base), over)


def test_self_propelled_eel_swims_alike_in_the_lab_and_the_following_frame():
    lab = Simulation(_eel_cfg(False))
    lab.run(progress=False)
    fr = Simulation(_eel_cfg(True))
    fr.run(progress=False)
    Hl, Hf = lab.history.arrays(), fr.history.arrays()
    # second period's mean lab-frame velocity (the eel swims toward -x)
    def mean_v(H):
        m = H["t"] >= 1.0
        w = np.gradient(H["t"][m])
        return (H["b0_V"][m] * w[:, None]).sum(0) / w.sum()
    vl, vf = mean_v(Hl), mean_v(Hf)
    assert vl[0] < -0.05 and vf[0] < -0.05
    # same swimmer, same grid: the frames differ by the discretisation's lack of
    # Galilean invariance and the fringe (measured 1-3 % at 64 cells per L)
    assert abs(vf[0] / vl[0] - 1) < 0.05
    # the frame followed: the body stayed within 0.1 L of its target, W ~ V
    assert np.abs(Hf["b0_centre"][:, 0] - Hf["frame_S"][:, 0] - 1.5).max() < 0.1
    assert Hf["frame_W"][-1, 0] == pytest.approx(Hf["b0_V"][-1, 0], abs=0.05)


def test_following_frame_restart_is_bit_for_bit(tmp_path):
    over = {"time": {"t_end": 0.3}, "output": {"checkpoint_interval": 0.1}}
    full = Simulation(_eel_cfg(True, **over), outdir=tmp_path / "full")
    full.run(progress=False)
    cut = Simulation(_eel_cfg(True, **over), outdir=tmp_path / "cut")
    assert cut.run(progress=False, max_steps=25) is None
    resumed = Simulation(_eel_cfg(True, **over), outdir=tmp_path / "cut", restart=True)
    assert 0 < resumed.ib.step_index < 25
    assert np.any(resumed.ib.a != 0.0)                 # the frame was moving when cut
    resumed.run(progress=False)
    for k in ("W", "S", "a"):
        assert np.array_equal(getattr(resumed.ib, k), getattr(full.ib, k))
    for d in range(2):
        assert np.array_equal(resumed.velocity()[d], full.velocity()[d])
    for k in ("centre", "V", "F"):
        assert np.array_equal(getattr(resumed.ib.states[0], k), getattr(full.ib.states[0], k))


@pytest.mark.parametrize("over,key", [
    ({"body": {"type": "cylinder", "diameter": 0.5}}, "frame.enabled"),
    ({"domain": {"bc": ["periodic", "wall"]}}, "frame.enabled"),
    ({"frame": {"tau": 0.0}}, "frame.tau"),
    ({"frame": {"enabled": "yes"}}, "frame.enabled"),
])
def test_bad_frame_config_refused_naming_the_key(over, key):
    with pytest.raises(ParameterError, match=key.replace(".", r"\.")):
        Simulation(merge(_free_cfg(), over))
