"""The Snakemake workflow: config validation, dry runs, and the smoke study end to end."""

import copy
import re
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


def _merged(base: dict, over: dict) -> dict:
    """Snakemake's deep update of a config by a further ``--configfile``."""
    out = copy.deepcopy(base)
    for k, v in over.items():
        out[k] = _merged(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


@pytest.mark.parametrize("name", ["config.yaml", "smoke.yaml"])
def test_shipped_configs_are_valid(name):
    _validate(_config(name))


def test_paper_config_is_valid_over_the_default():
    _validate(_merged(_config(), _config("paper.yaml")))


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


def test_paper_config_dry_run_sequences_the_fine_grids(tmp_path):
    """config/paper.yaml: 384-768 start from the 256 run's state at t = 7 (one source job per
    gait, which also keeps that state); Figs. 10-11 read the 256 runs."""
    pytest.importorskip("snakemake_executor_plugin_slurm")
    res = _snakemake(["-n", "--profile", str(REPO / "profiles" / "slurm"), "all",
                      "--configfile", str(REPO / "config" / "paper.yaml")], tmp_path)
    assert res.returncode == 0, res.stderr[-3000:]
    out = res.stdout + res.stderr
    gaits = ("G0", "G1", "G2", "Gglobal")
    for g in gaits:
        assert f"eel/{g}/n256/state_t7.h5" in out
    blocks = re.split(r"\n(?=rule \w+:)", out)                      # one per job
    jobs = [b for b in blocks if b.startswith("rule cmp_resolved")]
    src = [b for b in jobs if "rule cmp_resolved_source:" in b]
    assert len(src) == 4 and all("n256/summary.json" in b for b in src)
    n_fine = 0
    for b in jobs:
        if "rule cmp_resolved:" in b and any(f"/n{r}/summary.json" in b for r in (384, 512, 768)):
            assert "n256/state_t7.h5" in b.split("output:")[0]       # an input
            n_fine += 1
    assert n_fine == 12
    fig = [b for b in blocks if b.startswith("rule fig10:")]
    assert fig and "n256/diagnostics.h5" in fig[0] and "n768" not in fig[0]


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
    from ib_solver.run.config import DEFAULTS

    props = yaml.safe_load(SCHEMA.read_text())["properties"]["ib_solver"]["$defs"][
        "overrides"]["properties"]
    for k, v in DEFAULTS.items():
        assert k in props, k
        if isinstance(v, dict):
            assert set(v) <= set(props[k]["properties"]), (k, set(v) - set(props[k]["properties"]))


def _gait_enums(node, path=""):
    """Every ``gait: {enum: [...]}`` of the schema, by its path."""
    found = {}
    if isinstance(node, dict):
        for k, v in node.items():
            if k == "gait" and isinstance(v, dict) and "enum" in v:
                found[f"{path}/{k}"] = v["enum"]
            found.update(_gait_enums(v, f"{path}/{k}"))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            found.update(_gait_enums(v, f"{path}/{i}"))
    return found


def test_schema_gait_enum_is_the_gait_registry():
    # The schema cannot ask kinematics.gaits, so it writes the named gaits out; they must
    # not drift apart.
    from kinematics.gaits import names

    enums = _gait_enums(yaml.safe_load(SCHEMA.read_text()))
    assert enums, "no gait enum in the schema"
    for where, enum in enums.items():
        assert enum == names(), where


def test_gglobal_long_config_runs_every_grid_from_rest(tmp_path):
    """config/gglobal_long.yaml over paper.yaml: Gglobal only, every grid from rest to
    t = 40/f (no grid sequencing), in its own results folder."""
    pytest.importorskip("snakemake_executor_plugin_slurm")
    over = _merged(_merged(_config(), _config("paper.yaml")), _config("gglobal_long.yaml"))
    _validate(over)
    res = _snakemake(["-n", "--profile", str(REPO / "profiles" / "slurm"), "compare",
                      "--configfile", str(REPO / "config" / "paper.yaml"),
                      str(REPO / "config" / "gglobal_long.yaml")], tmp_path)
    assert res.returncode == 0, res.stderr[-3000:]
    out = res.stdout + res.stderr
    assert "state_t7" not in out and "rule cmp_resolved_source:" not in out
    blocks = re.split(r"\n(?=rule \w+:)", out)
    runs = sorted(int(m) for b in blocks if b.startswith("rule cmp_resolved:")
                  for m in re.findall(r"gglobal_long/comparison/eel/Gglobal/n(\d+)/summary\.json",
                                      b.split("output:")[1].split("\n")[0]))
    assert runs == over["comparison"]["resolved"]["resolutions"] == [128, 192, 256, 384, 512, 768]
    assert "eel/G0/" not in out and "eel/G2/" not in out
