"""The 3D self-propelled eel on the adaptive grid (``eel3d-amr``, coarse): the constraint
conserves momentum, the projected correction leaves the composite velocity divergence-free,
and a run resumes bit for bit across regrids."""

import numpy as np

from ib_solver.ib.constraint import solve_constraint
from ib_solver.run.cases import get_case
from ib_solver.run.config import DEFAULTS, apply_overrides, merge
from ib_solver.run.simulation import Simulation


def _cfg(**over):
    """``eel3d-amr`` at finest L/16 (two levels, ratio 4: coarsest L/4, 32 x 16 x 4)."""
    base = {"resolution": 16.0, "amr.levels": 2, "amr.ratios": [4],
            "amr.vorticity_thresholds": [2.0], "time.t_end": 0.1}
    return apply_overrides(merge(DEFAULTS, get_case("eel3d-amr")), {**base, **over})


def test_the_3d_adaptive_eel_correction_carries_no_net_force_or_torque():
    """At the end of a short adaptive run the constraint solve for a perturbed interpolated
    velocity: the correction has no net force or torque, and the deformation velocity it
    imposes has no net momentum or angular momentum (momentum-free, all six rigid degrees
    of freedom free)."""
    sim = Simulation(_cfg(**{"time.t_end": 0.05}))
    sim.run(progress=False)
    assert sim.hierarchy.n_levels == 2
    b, st = sim.bodies[0], sim.ib.states[0]
    q, q_t = b.shape(sim.ib.t)
    X = st.centre + q @ st.R.T
    U_def = q_t @ st.R.T
    Ustar = sim.ib.transfer.interpolate(sim.fluid.velocity, X) + 0.3 * np.sin(3 * X[:, ::-1])
    res = solve_constraint(X, b.dV, Ustar, U_def)
    r = X - res.centre
    dV = b.dV[:, None]
    scale = np.abs(res.dU).max() * b.dV.sum()
    assert np.abs((res.dU * dV).sum(0)).max() < 1e-13 * scale
    assert np.abs((np.cross(r, res.dU) * dV).sum(0)).max() < 1e-13 * scale
    sd = np.abs(res.U_def).max() * b.dV.sum()
    assert np.abs(res.U_def).max() > 1e-3           # the deformation is really there
    assert np.abs((res.U_def * dV).sum(0)).max() < 1e-13 * sd
    assert np.abs((np.cross(r, res.U_def) * dV).sum(0)).max() < 1e-13 * sd


def test_the_projected_correction_leaves_the_3d_composite_velocity_divergence_free():
    """With ``ib.projection`` the corrected velocity is projected on the composite grid:
    its composite divergence is at the solver tolerance; without, it is not."""
    short = {"time.t_end": 0.04}
    with_p = Simulation(_cfg(**short, **{"ib.projection": True})).run(progress=False)
    without = Simulation(_cfg(**short)).run(progress=False)
    assert with_p["max_divergence"] < 1e-9
    assert without["max_divergence"] > 1e-3


def test_the_3d_adaptive_eel_resumes_bit_for_bit_across_regrids(tmp_path):
    """A 3D adaptive run stopped after new hierarchies were built resumes from its checkpoint
    and ends exactly where the uninterrupted run ends."""
    # a low vorticity threshold, so that the refined region grows and the patches change
    over = {"time.t_end": 0.2, "output.checkpoint_interval": 0.1,
            "amr.reuse_tolerance": None, "amr.regrid_interval": 0.1,
            "amr.vorticity_thresholds": [0.05]}
    full = Simulation(_cfg(**over), outdir=tmp_path / "full")
    s_full = full.run(progress=False)
    assert full.adaptive.regrids >= 2
    cut = Simulation(_cfg(**over), outdir=tmp_path / "cut")
    cut.run(progress=False, max_steps=s_full["steps"] // 2 + 3)
    assert (tmp_path / "cut" / "checkpoint.h5").exists()
    resumed = Simulation(_cfg(**over), outdir=tmp_path / "cut", restart=True)
    assert 0.0 < resumed.ib.t < 0.2 and 1 <= resumed.adaptive.regrids < full.adaptive.regrids
    s_res = resumed.run(progress=False)
    assert s_res["steps"] == s_full["steps"] and s_res["regrids"] == s_full["regrids"]
    for a, b in zip(full.fluid.velocities, resumed.fluid.velocities, strict=True):
        for d in range(3):
            for x, y in zip(a[d].arrays, b[d].arrays, strict=True):
                np.testing.assert_array_equal(x, y)
    np.testing.assert_array_equal(full.ib.states[0].centre, resumed.ib.states[0].centre)
    np.testing.assert_array_equal(s_res["velocity_final"], s_full["velocity_final"])
