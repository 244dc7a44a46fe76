"""Bad input stops the workflow when it starts, naming the config key (issue 29).

Every ib_solver setting the workflow config reaches is merged onto its case and checked by the
solver's own validation (comparison.solver_runs, called by workflow/rules/common.smk); the
averaging window and the step count are part of that validation (ib_solver.run.config).
"""

import copy
import math
import re
from pathlib import Path

import pytest
import yaml

from comparison.solver_runs import check_workflow_config, ib_rule_cases
from ib_solver.run.config import DEFAULTS, apply_overrides, merge, step_estimate, validate
from tests.snakemake_run import run_snakemake
from undulate_shared.validation import ParameterError

REPO = Path(__file__).resolve().parents[1]
SCHEMA = REPO / "workflow" / "schemas" / "config.schema.yaml"


def _merged(base: dict, over: dict) -> dict:
    """Snakemake's deep update of a config by a further ``--configfile``."""
    out = copy.deepcopy(base)
    for k, v in over.items():
        out[k] = _merged(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def _config(*names):
    cfg = {}
    for n in ("config.yaml", *names):
        cfg = _merged(cfg, yaml.safe_load((REPO / "config" / n).read_text()))
    return cfg


@pytest.mark.parametrize("names", [(), ("smoke.yaml",), ("paper.yaml",), ("paper3d.yaml",),
                                   ("paper.yaml", "gglobal_long.yaml")])
def test_shipped_configs_pass_the_checks(names):
    assert check_workflow_config(_config(*names)) > 10


def test_eel_resolution_names_the_key_once():
    cfg = _config()
    cfg["ib_solver"]["eel"] = {"resolution": 0.3}
    with pytest.raises(ParameterError) as err:
        check_workflow_config(cfg)
    msg = str(err.value)
    assert msg.startswith("ib_solver.eel.resolution: resolution = 0.3")
    assert "2 cells along axis 0" in msg and "resolution >= 0.5" in msg
    assert len(msg.splitlines()) == 1                 # one problem, said once
    assert "in 4 runs" in msg                         # the four ib_solver eel rules


def test_comparison_override_is_named():
    cfg = _config("smoke.yaml")
    cfg["comparison"]["resolved"]["overrides"] = {"fluid.cfl": 1.5}
    with pytest.raises(ParameterError, match=r"^comparison\.resolved\.overrides\.fluid\.cfl: "
                                             r"fluid\.cfl must be in \(0, 1\]"):
        check_workflow_config(cfg)
    cfg = _config("smoke.yaml")
    cfg["comparison"]["resolved_3d"]["overrides"] = {"amr": {"tag_buffr": 2}}
    with pytest.raises(ParameterError, match=r"^comparison\.resolved_3d\.overrides\.amr\."
                                             r"tag_buffr: unknown key"):
        check_workflow_config(cfg)


def test_case_override_and_common_are_named():
    cfg = _config("smoke.yaml")
    cfg["ib_solver"]["cases"]["cylinder-re40"] = {"fluid": {"mu": -1.0}}
    with pytest.raises(ParameterError, match=r"^ib_solver\.cases\.cylinder-re40\.fluid\.mu: "
                                             r".*case cylinder-re40\)$"):
        check_workflow_config(cfg)
    cfg = _config()
    cfg["ib_solver"]["common"] = {"fluid": {"workers": 0}}
    with pytest.raises(ParameterError, match=r"^ib_solver\.common\.fluid\.workers: "):
        check_workflow_config(cfg)


def test_a_case_no_rule_runs_is_refused():
    cfg = _config()
    cfg["ib_solver"]["cases"]["eel2d-frame"] = {"resolution": 32}
    with pytest.raises(ParameterError, match=r"ib_solver\.cases\.eel2d-frame: no ib_solver "
                                             r"rule runs case 'eel2d-frame'.*comparison\.resolved"
                                             r"\.overrides"):
        check_workflow_config(cfg)


# ---------------------------------------------------------------- averaging window
def _cylinder(**over):
    from ib_solver.run.cases import get_case

    return apply_overrides(merge(DEFAULTS, get_case("cylinder-re20")), over)


def test_t_avg_after_the_run_is_refused():
    with pytest.raises(ParameterError, match=r"analysis\.t_avg = 30 s is not before "
                                             r"time\.t_end = 1 s"):
        validate(_cylinder(**{"time.t_end": 1.0}))
    with pytest.raises(ParameterError, match="analysis.t_avg"):
        validate(_cylinder(**{"analysis.t_avg": 40.0}))          # equal to t_end: empty window
    validate(_cylinder(**{"analysis.t_avg": 39.0}))
    # a swimmer's speeds are its last period's: t_avg is not used and not checked
    from ib_solver.run.cases import get_case

    validate(apply_overrides(merge(DEFAULTS, get_case("eel2d")), {"time.t_end": 1.0}))


def test_t_avg_in_the_workflow_names_both_keys():
    cfg = _config("smoke.yaml")
    del cfg["ib_solver"]["common"]["analysis"]
    with pytest.raises(ParameterError) as err:
        check_workflow_config(cfg)
    first = str(err.value).splitlines()[0]
    assert first.startswith("ib_solver.common.time.t_end: analysis.t_avg = 30 s is not before "
                            "time.t_end = 1 s"), first


def test_summary_states_its_averaging_window():
    from ib_solver.run.summaries import rigid_body_summary, swimmer_summary

    class Body:
        length = 1.0

    t = [0.0, 0.5, 1.0, 1.5, 2.0]
    import numpy as np

    F = np.array([[1.0, 0.0]] * 5)
    cfg = {"fluid": {"rho": 1.0}, "analysis": {"U_ref": 1.0, "t_avg": 0.7}}
    s = rigid_body_summary(np.array(t), F, F * 0, cfg, Body(), 2, lambda: 0.0)
    assert s["averaging_window"] == [1.0, 2.0]               # the samples at t >= 0.7
    sw = swimmer_summary(np.array(t), -F, 1.0, 1.0, 2)
    assert sw["averaging_window"] == [1.0, 2.0]              # the last full period


# ---------------------------------------------------------------- absurd step counts
def _eel(**over):
    from ib_solver.run.cases import get_case

    return apply_overrides(merge(DEFAULTS, get_case("eel2d")), over)


def test_step_estimate_is_the_viscous_limit_for_a_tiny_density():
    # dt <= rho h^2 / (2 dim mu) = 1e-9 (1/64)^2 / (4 * 0.785/5609), t_end = 10 s
    dt = 1e-9 * (1 / 64) ** 2 / (4 * 0.785 / 5609)
    steps, why = step_estimate(validate(_eel(**{"time.max_steps": None, "fluid.rho": 1e-9})))
    assert steps == math.ceil(10.0 / dt) and "viscous" in why
    assert steps == pytest.approx(2.29e10, rel=2e-3)
    # the shipped eel: the 0.01 s cap, 1000 steps
    assert step_estimate(validate(_eel())) == (1000, "time.dt_max")


def test_step_estimate_is_a_lower_bound_of_a_real_run():
    from ib_solver.run.simulation import Simulation

    cfg = _cylinder(**{"resolution": 2, "time.t_end": 0.5, "analysis.t_avg": 0.25,
                       "fluid.workers": 1})
    steps, _ = step_estimate(validate(cfg))
    sim = Simulation(cfg)
    sim.run(progress=False)
    assert 0 < steps <= sim.ib.step_index
    assert sim.ib.step_index < 3 * steps                   # and not far below it here


def test_absurd_step_count_is_refused_unless_forced():
    with pytest.raises(ParameterError, match=r"at most 4\.36e-10 s \(the viscous limit .*"
                                             r"fluid\.rho = 1e-09.*needs at least 2\.29e\+10 "
                                             r"steps, more than time\.max_steps = 1000000"):
        validate(_eel(**{"fluid.rho": 1e-9}))
    validate(_eel(**{"fluid.rho": 1e-9, "time.max_steps": None}))      # forced
    validate(_eel(**{"fluid.rho": 1e-9, "time.max_steps": 10**11}))
    with pytest.raises(ParameterError, match="time.max_steps"):
        validate(_eel(**{"time.max_steps": 999}))                     # 1000 needed


def test_absurd_step_count_in_the_workflow_names_the_density():
    cfg = _config()
    cfg["ib_solver"]["eel"]["fluid"] = {"rho": 1e-9}
    with pytest.raises(ParameterError, match=r"^ib_solver\.eel\.fluid\.rho.*needs at least "):
        check_workflow_config(cfg)


# ---------------------------------------------------------------- the schema and the solver
def test_schema_case_list_is_the_solvers():
    from ib_solver.run.cases import CASES

    enum = yaml.safe_load(SCHEMA.read_text())["properties"]["ib_solver"]["properties"][
        "cases"]["propertyNames"]["enum"]
    assert sorted(enum) == sorted(CASES)
    assert set(ib_rule_cases()) <= set(CASES)


# every block of $defs/overrides (time.max_steps among them) has DEFAULTS' keys:
# tests/test_config_schema.py


def test_dry_run_stops_on_the_bad_key_and_runs_the_listed_cases(tmp_path):
    """One dry run of the smoke study with a bad eel resolution: the message, and (from a good
    dry run) the ib_solver rules' cases are those the check validates."""
    bad = _merged(yaml.safe_load((REPO / "config" / "smoke.yaml").read_text()),
                  {"ib_solver": {"eel": {"resolution": 0.3}}})
    (tmp_path / "bad.yaml").write_text(yaml.safe_dump(bad))
    res = run_snakemake(["-n", "--configfile", str(tmp_path / "bad.yaml")], tmp_path)
    out = res.stdout + res.stderr
    assert res.returncode != 0
    assert "ib_solver.eel.resolution: resolution = 0.3 cells per metre" in out
    assert "Traceback" not in out
    good = run_snakemake(["-n", "all", "--configfile", str(REPO / "config" / "smoke.yaml")],
                         tmp_path)
    assert good.returncode == 0, good.stderr[-3000:]
    cases = set(re.findall(r"results/ib_solver/([\w-]+)/summary\.json", good.stdout))
    assert cases == set(ib_rule_cases())
