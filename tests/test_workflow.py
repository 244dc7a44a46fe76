"""The Snakemake workflow: config validation, dry runs, and the smoke study end to end."""

import copy
from pathlib import Path

import pytest
import yaml

from tests.snakemake_run import run_snakemake as _snakemake

REPO = Path(__file__).resolve().parents[1]
SCHEMA = REPO / "workflow" / "schemas" / "config.schema.yaml"


def _config(name="config.yaml"):
    return yaml.safe_load((REPO / "config" / name).read_text())


def _validate(cfg):
    from snakemake.utils import validate

    validate(copy.deepcopy(cfg), str(SCHEMA))


@pytest.mark.parametrize("name", ["config.yaml", "smoke.yaml"])
def test_shipped_configs_are_valid(name):
    _validate(_config(name))


def test_schema_rejects_wrong_type_naming_the_key():
    cfg = _config()
    cfg["results_dir"] = 5
    with pytest.raises(Exception, match="results_dir"):
        _validate(cfg)


def test_schema_rejects_unknown_section():
    cfg = _config()
    cfg["kinemtics"] = {}
    with pytest.raises(Exception, match="kinemtics"):
        _validate(cfg)


def test_bad_config_stops_the_run_with_the_key(tmp_path):
    bad = _config("smoke.yaml")
    bad["results_dir"] = ["not", "a", "string"]
    (tmp_path / "bad.yaml").write_text(yaml.safe_dump(bad))
    res = _snakemake(["-n", "--configfile", str(tmp_path / "bad.yaml")], tmp_path)
    assert res.returncode != 0
    assert "results_dir" in res.stderr + res.stdout


def test_dry_run_lists_every_registered_target(tmp_path):
    res = _snakemake(["-n", "--cores", "2", "all", "--configfile", str(REPO / "config" / "config.yaml")], tmp_path)
    assert res.returncode == 0, res.stderr[-3000:]


def test_slurm_profile_dry_run(tmp_path):
    pytest.importorskip("snakemake_executor_plugin_slurm")
    res = _snakemake(["-n", "--profile", str(REPO / "profiles" / "slurm"), "all",
                      "--configfile", str(REPO / "config" / "smoke.yaml")], tmp_path)
    assert res.returncode == 0, res.stderr[-3000:]


def test_smoke_study_end_to_end(smoke_study):
    """`config/smoke.yaml` builds every target through Snakemake in a fresh directory."""
    res = smoke_study.run
    assert res.returncode == 0, (res.stdout[-2000:], res.stderr[-4000:])
    listed = _snakemake(["--list-target-rules"], smoke_study.dir)
    targets = [t.strip() for t in listed.stdout.split() if t.strip() and t.strip() != "all"]
    results = smoke_study.results
    # every rule wrote its log and benchmark
    for name in targets:
        assert (results / "logs" / f"{name}.log").exists(), name
        assert (results / "benchmarks" / f"{name}.tsv").exists(), name


def test_schema_knows_every_key_of_the_solver_configuration():
    # ib_solver overrides in the workflow config are validated by the schema first: a
    # key the solver accepts but the schema lacks would be refused there.
    from ib_solver.config import DEFAULTS

    props = yaml.safe_load(SCHEMA.read_text())["properties"]["ib_solver"]["$defs"][
        "overrides"]["properties"]
    for k, v in DEFAULTS.items():
        assert k in props, k
        if isinstance(v, dict):
            assert set(v) <= set(props[k]["properties"]), (k, set(v) - set(props[k]["properties"]))
