"""The coupled constraint-IB time loop: rigid bodies, a deforming eel, forces, shape keeping."""

import numpy as np
import pytest

from ib_solver.ib.constraint import solve_constraint
from ib_solver.ib.lagrangian import cross
from ib_solver.run.config import DEFAULTS, merge
from ib_solver.run.simulation import Simulation
from undulate_shared.validation import ParameterError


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
    u = sim.velocity()
    assert max(np.abs(u[0] - 0.7).max(), np.abs(u[1] + 0.2).max()) < 1e-12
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
    Ub = sim.ib.transfer.interpolate(sim.fluid.velocity, X)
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
    Ustar = sim.ib.transfer.interpolate(sim.fluid.velocity, X) + 0.3 * np.sin(3 * X[:, ::-1])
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
    assert np.abs(sim.fluid.divergence()).max() < 1e-10
    sim2 = Simulation(_cfg(body={"type": "cylinder", "centre": [1.5, 1.0], "diameter": 0.5},
                           time={"t_end": 0.1}))
    sim2.run(progress=False)
    assert np.abs(sim2.fluid.divergence()).max() > 1e-3


def _cfg3d(body, U=(0.3, -0.2, 0.1), t_end=0.2):
    return merge(DEFAULTS, {
        "dim": 3,
        "domain": {"lower": [0.0, 0.0, 0.0], "upper": [2.0, 1.0, 1.0],
                   "bc": ["periodic"] * 3},
        "resolution": 12.0,
        "fluid": {"rho": 1.0, "mu": 0.01, "U_inf": list(U)},
        "fringe": {"enabled": False},
        "body": body,
        "time": {"t_end": t_end, "dt_max": 0.02},
        "analysis": {"t_avg": 0.0},
    })


def test_3d_free_eel_is_carried_by_uniform_flow_and_keeps_shape():
    """3D body, all six rigid DOFs free: in a uniform stream it translates with it.

    The eel deforms, so it is not exactly carried (it swims), but its shape is kept exactly,
    and with the ramp at t << 1/f the deformation is tiny, so V ~ U.
    """
    cfg = _cfg3d({"type": "eel", "centre": [1.0, 0.5, 0.5], "length": 0.6}, t_end=0.1)
    sim = Simulation(cfg)
    sim.run(progress=False)
    b, st = sim.bodies[0], sim.ib.states[0]
    assert st.R.shape == (3, 3) and np.allclose(st.R @ st.R.T, np.eye(3), atol=1e-12)
    assert np.allclose(st.V, [0.3, -0.2, 0.1], atol=2e-2)
    X = sim.ib.points(b, st, sim.ib.t)
    q, _ = b.shape(sim.ib.t)
    i = np.arange(0, X.shape[0], 7)
    dl = np.linalg.norm(X[i, None] - X[None, i], axis=-1)
    db = np.linalg.norm(q[i, None] - q[None, i], axis=-1)
    assert np.abs(dl - db).max() < 1e-12


def test_3d_fixed_sphere_feels_drag_along_the_flow():
    cfg = _cfg3d({"type": "sphere", "centre": [0.7, 0.5, 0.5], "diameter": 0.4},
                 U=(1.0, 0.0, 0.0), t_end=0.1)
    cfg = merge(cfg, {"fringe": {"enabled": True, "x0": 1.5, "x1": 2.0, "sigma_max": 5.0}})
    sim = Simulation(cfg)
    s = sim.run(progress=False)
    F = sim.ib.states[0].F
    assert s["Cd"] > 0.5 and abs(F[1]) < 1e-8 * abs(F[0]) and abs(F[2]) < 1e-8 * abs(F[0])


def test_eel_points_move_with_the_velocity_given_to_the_fluid():
    """(X^{n+1} - X^n)/dt = midpoint rigid motion + momentum-free deformation, to O(dt^2).

    This fails (O(1) error) if the spin of the body-frame deformation that the constraint
    removes from the velocity is not removed from the positions as well.
    """
    from ib_solver.ib.lagrangian import omega_cross

    errs = []
    for dt in (4e-3, 2e-3):
        sim = Simulation(_eel_cfg(time={"t_end": 0.4}))
        sim.run(progress=False)
        ib, b = sim.ib, sim.bodies[0]
        V0, W0 = ib.states[0].V.copy(), ib.states[0].omega.copy()
        X0 = ib.points(b, ib.states[0], ib.t)
        ib.step(dt)
        X1 = ib.points(b, ib.states[0], ib.t)
        X, res = ib.last_constraint[0]
        U = (0.5 * (V0 + res.V) + omega_cross(0.5 * (W0 + res.omega), X - res.centre)
             + res.U_def)
        errs.append(np.abs((X1 - X0) / dt - U).max() / np.abs(U).max())
    assert errs[1] < 1e-4
    assert errs[0] / errs[1] > 3.0   # second order in dt


def test_no_short_final_step_force_spike():
    """The run lands on t_end in equal steps (a shorter last step gave a spurious force spike).

    The constraint force -rho sum dU dV / dt also removes the slip left at the
    points by the previous correction, so a step shorter than the one before
    inflates the force of that step by about dt_prev / dt_last.  Here dt_max
    limits the step: 0.302 s is 21 equal steps of 0.302/21 (not 20 of dt_max
    and a remainder, nor 19 and two halves).
    """
    cfg = _cfg(body={"type": "cylinder", "centre": [1.5, 1.0], "diameter": 0.5},
               resolution=8.0, fluid={"U_inf": [1.0, 0.0], "mu": 0.02},
               fringe={"enabled": True, "x0": 3.0, "x1": 4.0, "sigma_max": 5.0},
               time={"t_end": 0.302, "dt_max": 0.015})  # 20 steps of dt_max + 0.002
    sim = Simulation(cfg)
    sim.run(progress=False)
    H = sim.history.arrays()
    t, Fx = H["t"], H["b0_F"][:, 0]
    dt = np.diff(t)
    assert t[-1] == pytest.approx(0.302, abs=1e-12)
    assert len(dt) == 21
    np.testing.assert_allclose(dt, 0.302 / 21, rtol=1e-9)
    assert abs(Fx[-1] - Fx[-2]) < 0.05 * abs(Fx[-2])


def test_lazy_pressure_matches_the_eager_step():
    """The integrator's on-demand pressure (periodic grids) changes no bit of the run."""
    cfg = _cfg(body={"type": "cylinder", "centre": [1.0, 1.0], "diameter": 0.5},
               fluid={"U_inf": [1.0, 0.0], "perturbation": 0.1})
    lazy, eager = Simulation(cfg), Simulation(cfg)
    assert lazy.ib.lazy_pressure
    eager.ib.lazy_pressure = False
    for _ in range(4):
        lazy.ib.step(0.01)
        eager.ib.step(0.01)
        if _ == 1:  # asked for mid-run, then the run goes on
            assert np.array_equal(lazy.fluid.pressure, eager.fluid.pressure)
    for d in range(2):
        assert np.array_equal(lazy.velocity()[d], eager.velocity()[d])
    assert np.abs(eager.fluid.pressure).max() > 0
    assert np.array_equal(lazy.fluid.pressure, eager.fluid.pressure)
    assert np.array_equal(lazy.ib.states[0].F, eager.ib.states[0].F)


def test_stable_dt_reuses_the_checks_speeds_only_for_the_velocity_they_belong_to():
    """After a step the CFL limit uses the blow-up check's max|u_d| (same value as computing
    them again); a velocity assigned afterwards (a restart, a user) is measured afresh."""
    cfg = _cfg(body={"type": "cylinder", "centre": [1.0, 1.0], "diameter": 0.5},
               fluid={"U_inf": [1.0, 0.0], "perturbation": 0.1})
    sim = Simulation(cfg)
    ib = sim.ib
    ib.step(0.01)
    assert ib._speeds is not None and ib._speeds[0] == sim.fluid.version
    assert ib.stable_dt() == sim.fluid.stable_dt()
    # the cached maxima are the ones used: doctor them and the limit follows
    ib._speeds = (sim.fluid.version, tuple(10.0 * v for v in ib._speeds[1]))
    assert ib.stable_dt() < 0.5 * sim.fluid.stable_dt()
    # a new velocity is not mistaken for the checked one
    sim.fluid.set_velocity([3.0 * c for c in sim.velocity()])
    assert ib.stable_dt() == sim.fluid.stable_dt()
    assert ib.stable_dt() < 0.5 * sim.fluid.stable_dt(speeds=[v / 3.0 for v in sim.fluid.speeds()])
    with pytest.raises(ParameterError, match="speeds must have 2 entries"):
        sim.fluid.stable_dt(speeds=(1.0,))


@pytest.mark.parametrize("when", ["midpoint", "end"])
def test_deformation_velocity_time_level(when):
    """The deformation velocity imposed at the half-step points is q_t at t^{n+1/2} ("midpoint",
    the default) or at t^{n+1} ("end", IBAMR's new-time kinematics), rotated by the half-step
    frame and made momentum-free; the two differ."""
    sim = Simulation(_eel_cfg(time={"t_end": 0.6}, ib={"deformation_velocity_time": when}))
    sim.run(progress=False, max_steps=20)
    ib, b = sim.ib, sim.bodies[0]
    st = ib.states[0]
    dt = sim.choose_dt()
    t_half, t_new = ib.t + 0.5 * dt, ib.t + dt
    spin = ib.deformation_spin(b, st.R, ib.t)
    _, _, R_half = ib._placement(b, st, t_half, st.V, st.omega - spin, 0.5 * dt)
    ib.step(dt)
    X, res = ib.last_constraint[0]
    zero = np.zeros_like(X)
    expect = {k: solve_constraint(X, b.dV, zero, b.shape(tk)[1] @ R_half.T).U_def
              for k, tk in (("midpoint", t_half), ("end", t_new))}
    scale = np.abs(expect[when]).max()
    assert np.abs(res.U_def - expect[when]).max() < 1e-12 * scale
    other = "end" if when == "midpoint" else "midpoint"
    assert np.abs(res.U_def - expect[other]).max() > 1e-4 * scale


def test_deformation_velocity_time_is_checked():
    with pytest.raises(ParameterError, match="ib.deformation_velocity_time"):
        Simulation(_eel_cfg(ib={"deformation_velocity_time": "start"}))
