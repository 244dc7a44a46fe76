"""The time-step study at a fixed grid (:mod:`ib_solver.run.timestep_study`, driven by
``studies/ib_timestep.py``): its observed orders, its run loop against :meth:`Simulation.run`,
and the slip it measures."""

import math

import numpy as np
import pytest

import ib_solver.run.timestep_study as study
from ib_solver.run.cases import get_case
from ib_solver.run.config import DEFAULTS, apply_set, merge
from ib_solver.run.simulation import Simulation


@pytest.mark.parametrize("p", [0.5, 1.0, 2.0])
def test_observed_order_of_a_power_law(p):
    """Values U0 + C dt^p on halved steps give the order p back, for numbers and fields."""
    dts = [0.04, 0.02, 0.01, 0.005]
    rows = [{"dt_mean": dt, "Ci_morison": 1.5 + 3.0 * dt**p} for dt in dts]
    base = np.linspace(0.0, 1.0, 12).reshape(3, 4)
    fields = [[base + 0.7 * dt**p, -base] for dt in dts]
    diffs = study.differences(rows, fields)
    assert [d["from_dt"] for d in diffs] == dts[:-1]
    assert "order" not in diffs[0]
    for d in diffs[1:]:
        assert d["order"]["Ci_morison"] == pytest.approx(p, abs=1e-9)
        assert d["order"]["u_max"] == pytest.approx(p, abs=1e-9)
        assert d["order"]["u_rms"] == pytest.approx(p, abs=1e-9)


@pytest.mark.parametrize("p", [-0.5, 0.3, 1.0, 2.5])
def test_observed_order_with_unequal_step_ratios(p):
    """The default step is rarely a power of two of the capped ones: the order still comes back."""
    dts = [0.0123, 0.0095, 0.00475, 0.0011]
    rows = [{"dt_mean": dt, "Cd": 2.0 - 0.8 * dt**p} for dt in dts]
    f = [np.zeros((2, 2))]
    diffs = study.differences(rows, [f] * len(dts))
    for d in diffs[1:]:
        assert d["order"]["Cd"] == pytest.approx(p, abs=1e-8)


def test_no_order_when_none_fits():
    assert study.observed_order(1.0, 0.0, 0.04, 0.02, 0.01) is None
    assert study.observed_order(1.0, 1.0, 0.04, 0.04, 0.01) is None


def test_numbers_zero_by_symmetry_are_skipped():
    rows = [{"dt_mean": 0.02, "Cl_mean": 1e-16}, {"dt_mean": 0.01, "Cl_mean": -3e-16}]
    f = [np.zeros((2, 2))]
    (d,) = study.differences(rows, [f, f])
    assert "Cl_mean" not in d


def _small_cylinder(dt_max):
    cfg = merge(DEFAULTS, get_case("oscillating-cylinder"))
    for s in ("domain.upper=[8.0, 8.0]", "body.centre=[4.0, 4.0]", "resolution=8",
              "time.t_end=0.6", "analysis.t_avg=0.3", "fluid.workers=1", f"time.dt_max={dt_max}"):
        cfg = apply_set(cfg, s)
    return cfg


def test_run_loop_is_the_simulation_run():
    """The study's stepping gives the same summary as ``Simulation.run``."""
    cfg = _small_cylinder(0.02)
    a = Simulation(cfg).run(progress=False)
    sim = Simulation(cfg)
    slip = study.run_measuring_slip(sim)
    b = sim.summary()
    assert math.isfinite(slip) and slip > 0
    assert b["steps"] == a["steps"]
    for k in ("Cd", "Cd_morison", "Ci_morison", "kinetic_energy_final"):
        assert b[k] == a[k], k


def test_slip_after_the_correction_falls_with_the_step():
    """The one correction a step leaves part of the prescribed velocity unimposed; smaller steps at
    a fixed grid leave less (VALIDATION.md, the time step at a fixed grid)."""
    slips = [study.run_measuring_slip(Simulation(_small_cylinder(dt))) for dt in (0.04, 0.02, 0.01)]
    assert slips[0] > slips[1] > slips[2] > 0
