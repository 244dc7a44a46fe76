"""The coupled constraint-IB time loop: rigid bodies, a deforming eel, forces, shape keeping."""

import numpy as np
import pytest

from ib_solver.config import DEFAULTS, merge
from ib_solver.constraint import solve_constraint
from ib_solver.lagrangian import cross
from ib_solver.simulation import Simulation


def _cfg(**over):
    base = {
        "domain": {"lower": [0.0, 0.0], "upper": [4.0, 2.0], "bc": ["periodic", "periodic"]},
        "resolution": 16.0,
        "fluid": {"rho": 1.0, "mu": 0.01, "U_inf": [0.7, -0.2]},
        "fringe": {"enabled": False},
        "body": {"type": "free_cylinder", "centre": [1.0, 1.0], "diameter": 0.5},
        "time": {"t_end": 0.5, "dt_max": 0.02},
        "analysis": {"t_avg": 0.0},
    }
    cfg = merge(DEFAULTS, base)
    return merge(cfg, over)


def test_free_rigid_body_moves_with_uniform_flow():
    sim = Simulation(_cfg())
    sim.run(progress=False)
    st = sim.ib.states[0]
    U = np.array([0.7, -0.2])
    assert sim.ib.t == pytest.approx(0.5)
    assert np.allclose(st.V, U, atol=1e-12, rtol=0)
    assert np.allclose(st.centre, np.array([1.0, 1.0]) + U * sim.ib.t, atol=1e-12, rtol=0)
    assert abs(st.omega[0]) < 1e-12
    # the flow stays uniform and the body feels no force
    assert max(np.abs(sim.ib.u[0] - 0.7).max(), np.abs(sim.ib.u[1] + 0.2).max()) < 1e-12
    assert np.abs(st.F).max() < 1e-10


def test_fixed_cylinder_feels_drag_and_no_lift():
    cfg = _cfg(body={"type": "cylinder", "centre": [1.5, 1.0], "diameter": 0.5},
               fluid={"U_inf": [1.0, 0.0], "mu": 0.02},
               fringe={"enabled": True, "x0": 3.0, "x1": 4.0, "sigma_max": 5.0},
               time={"t_end": 0.3})
    sim = Simulation(cfg)
    s = sim.run(progress=False)
    st = sim.ib.states[0]
    assert np.array_equal(st.centre, np.array([1.5, 1.0]))
    assert s["Cd"] > 0.5          # drag acts downstream (fluid pushes the body along +x)
    assert abs(s["Cl_mean"]) < 1e-10  # symmetric about the centre line
    # after the correction the velocity at the body points is the body's (zero) velocity
    X = sim.ib.points(sim.bodies[0], st, sim.ib.t)
    Ub = sim.ib.transfer.interpolate(sim.ib.u, X)
    assert np.abs(Ub).max() < 0.35 * 1.0   # IB leaks: not exact, but much below U_inf


def _eel_cfg(**over):
    base = {
        "domain": {"lower": [0.0, 0.0], "upper": [4.0, 2.0], "bc": ["periodic", "periodic"]},
        "resolution": 24.0,
        "fluid": {"rho": 1.0, "mu": 0.785 / 5609.0, "U_inf": [0.0, 0.0]},
        "fringe": {"enabled": False},
        "body": {"type": "eel", "centre": [2.2, 1.0], "gait": "G0", "ramp": True},
        "time": {"t_end": 0.3, "dt_max": 0.01},
        "analysis": {"t_avg": 0.0},
    }
    return merge(merge(DEFAULTS, base), over)


def test_deforming_eel_correction_has_no_net_force_or_torque():
    sim = Simulation(_eel_cfg())
    sim.run(progress=False)
    b, st = sim.bodies[0], sim.ib.states[0]
    t = sim.ib.t
    q, q_t = b.shape(t)
    X = st.centre + q @ st.R.T
    Ustar = sim.ib.transfer.interpolate(sim.ib.u, X) + 0.3 * np.sin(3 * X[:, ::-1])
    res = solve_constraint(X, b.dV, Ustar, q_t @ st.R.T)
    r = X - res.centre
    F = (res.dU * b.dV[:, None]).sum(0)
    T = (cross(r, res.dU) * b.dV).sum()
    scale = np.abs(res.dU).max() * b.dV.sum()
    assert np.abs(F).max() < 1e-14 * scale * 10 and abs(T) < 1e-14 * scale * 10
    assert np.abs(res.U_def).max() > 1e-2  # the deformation is really there


def test_eel_keeps_its_prescribed_shape_and_swims():
    sim = Simulation(_eel_cfg(time={"t_end": 0.6}))
    sim.run(progress=False)
    b, st = sim.bodies[0], sim.ib.states[0]
    X = sim.ib.points(b, st, sim.ib.t)
    q, _ = b.shape(sim.ib.t)
    d_lab = np.linalg.norm(X[:, None] - X[None], axis=-1)
    d_body = np.linalg.norm(q[:, None] - q[None], axis=-1)
    assert np.abs(d_lab - d_body).max() < 1e-12
    # centre of mass of the points is the integrated centre
    assert np.allclose((X * b.dV[:, None]).sum(0) / b.dV.sum(), st.centre, atol=1e-12)
    # the body has started to move head first (toward -x in the head frame)
    assert sim.history.arrays()["b0_V"][-1][0] < 0.0


def test_projection_option_makes_velocity_divergence_free():
    sim = Simulation(_cfg(body={"type": "cylinder", "centre": [1.5, 1.0], "diameter": 0.5},
                          ib={"projection": True}, time={"t_end": 0.1}))
    sim.run(progress=False)
    assert np.abs(sim.fluid.divergence(sim.ib.u)).max() < 1e-10
    sim2 = Simulation(_cfg(body={"type": "cylinder", "centre": [1.5, 1.0], "diameter": 0.5},
                           time={"t_end": 0.1}))
    sim2.run(progress=False)
    assert np.abs(sim2.fluid.divergence(sim2.ib.u)).max() > 1e-3
