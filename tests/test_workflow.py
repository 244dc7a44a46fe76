"""The Snakemake workflow: config validation, dry runs, and the smoke study end to end."""

import copy
import re
from pathlib import Path

import pytest
import yaml

from tests.snakemake_run import run_snakemake as _snakemake

REPO = Path(__file__).resolve().parents[1]
SCHEMA = REPO / "workflow" / "schemas" / "config.schema.yaml"
# Dry runs through profiles/slurm need the Slurm executor plugin, an extra (.ci/slurm installs
# it and runs them with `pytest -m slurm`); without it they are skipped.
NEEDS_SLURM = "needs snakemake-executor-plugin-slurm: pip install -e '.[slurm]'"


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


def _dry_run_jobs(out: str) -> dict[str, list[dict[str, set[str]]]]:
    """The jobs a dry run lists: ``{rule: [{"input": files, "output": files}, ...]}``."""
    jobs: dict[str, list[dict[str, set[str]]]] = {}
    for block in re.split(r"\n(?=(?:local)?rule \w+:)", out):
        head = re.match(r"(?:local)?rule (\w+):", block)
        if head is None:
            continue
        files = {}
        for key in ("input", "output"):
            line = re.search(rf"^\s+{key}: (.*)$", block, re.M)
            files[key] = set(line.group(1).split(", ")) if line else set()
        jobs.setdefault(head.group(1), []).append(files)
    return jobs


@pytest.mark.parametrize("name", ["config.yaml", "smoke.yaml"])
def test_dry_run_lists_every_registered_target(tmp_path, name):
    """`snakemake -n all` lists a job for every target the rules files register (``TARGETS``
    in the Snakefile, whose files are the inputs of rule `all`: taken from the dry run's own
    `all` job, not from a list kept here), with every output of each of those rules; and every
    rule that builds without wildcards (``--list-target-rules``) is registered, except the ones
    the config switches off (ranking.enabled, comparison.resolved_3d.enabled, read as the rules
    files read them). Fails when a new figure or table rule is not added to ``TARGETS``, when a
    registered target drops out of `all`, or when a target's job lists only part of its
    outputs; says nothing about what the jobs compute (the smoke study's test does)."""
    from comparison.config import ComparisonConfig
    from comparison.ranking_study import settings_from

    cfg = _merged(_config(), _config(name))
    args = ["--configfile", str(REPO / "config" / name)]
    res = _snakemake(["-n", "--cores", "2", "all", *args], tmp_path)
    assert res.returncode == 0, res.stderr[-3000:]
    jobs = _dry_run_jobs(res.stdout + res.stderr)
    assert len(jobs.get("all", [])) == 1, sorted(jobs)
    wanted = jobs["all"][0]["input"]                  # every registered target's files
    made_by = {f: rule for rule, js in jobs.items() if rule != "all"
               for j in js for f in j["output"]}
    assert wanted and wanted <= set(made_by), sorted(wanted - set(made_by))[:10]
    registered = {made_by[f] for f in wanted}
    for rule in registered:                           # TARGETS[name] = rules.<name>.output
        (job,) = jobs[rule]
        assert job["output"] <= wanted, (rule, sorted(job["output"] - wanted))
    listed = _snakemake(["--list-target-rules", *args], tmp_path)
    assert listed.returncode == 0, listed.stderr[-3000:]
    target_rules = set(listed.stdout.split()) - {"all"}
    off = set()
    if not settings_from(cfg).enabled:
        off |= {"ranking_study"}
    if not ComparisonConfig.from_dict(cfg.get("comparison")).resolved_3d.enabled:
        off |= {"fig10_3d", "fig11_3d", "wake_3d"}
    assert registered == target_rules - off, (sorted(target_rules - off - registered),
                                              sorted(registered - target_rules))


@pytest.mark.slurm
def test_slurm_profile_dry_run(tmp_path):
    pytest.importorskip("snakemake_executor_plugin_slurm", reason=NEEDS_SLURM)
    res = _snakemake(["-n", "--profile", str(REPO / "profiles" / "slurm"), "all",
                      "--configfile", str(REPO / "config" / "smoke.yaml")], tmp_path)
    assert res.returncode == 0, res.stderr[-3000:]


@pytest.mark.slurm
def test_paper_config_dry_run_sequences_the_fine_grids(tmp_path):
    """config/paper.yaml: 384-768 start from the 256 run's state at t = 7 (one source job per
    gait, which also keeps that state); Figs. 10-11 read the 256 runs."""
    pytest.importorskip("snakemake_executor_plugin_slurm", reason=NEEDS_SLURM)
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


def _rows(path: Path) -> list[dict[str, str]]:
    import csv

    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def _finite(rows, *columns):
    """Every row's ``columns`` are finite numbers (a failure names the first that is not)."""
    import math

    for row in rows:
        for c in columns:
            v = row.get(c)
            assert v not in (None, "") and math.isfinite(float(v)), (c, v, row.get("gait"))


def _check_output_file(path: Path) -> None:
    """One written file opens as its kind says and is not empty: a PNG with its signature and
    a header of at least 300 x 150 pixels in at least 10 kB (the smoke study's smallest figure
    is 18 kB; an empty axes frame is a few kB), a PDF from ``%PDF`` to ``%%EOF`` in at least
    5 kB, HDF5 (.h5, .vtkhdf) that h5py opens with at least one dataset, a CSV with a header
    and a row, JSON that loads."""
    import json
    import struct

    import h5py

    kind = path.suffix
    if kind == ".png":
        data = path.read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR", path
        width, height = struct.unpack(">II", data[16:24])
        assert width >= 300 and height >= 150 and len(data) >= 10_000, (path, width, height,
                                                                       len(data))
    elif kind == ".pdf":
        data = path.read_bytes()
        assert data.startswith(b"%PDF") and b"%%EOF" in data[-1024:], path
        assert len(data) >= 5_000, (path, len(data))
    elif kind in (".h5", ".vtkhdf"):
        datasets = []
        with h5py.File(path, "r") as fh:
            fh.visititems(lambda name, obj: datasets.append(name)
                          if isinstance(obj, h5py.Dataset) else None)
        assert datasets, path
    elif kind == ".csv":
        rows = _rows(path)
        assert rows and all(rows[0].keys()), path
    elif kind == ".json":
        json.loads(path.read_text())


def _check_smoke_outputs(results: Path, cfg: dict) -> None:
    """The contents of the smoke study (``cfg``: config/smoke.yaml) in ``results``."""
    from kinematics.gaits import names

    files = [p for p in sorted(results.rglob("*"))
             if p.is_file() and p.parts[len(results.parts)] not in ("logs", "benchmarks")]
    kinds = {p.suffix for p in files}
    assert {".png", ".pdf", ".h5", ".vtkhdf", ".csv", ".json"} <= kinds, kinds
    for p in files:
        _check_output_file(p)
    # the comparison table: one row per configured gait, in order, with finite speeds at the
    # finest grid; the 3D speed for the 3D gaits; ranks 1..n
    cmp = cfg["comparison"]
    gaits, res = cmp["gaits"], cmp["resolved"]["resolutions"]
    rows = _rows(results / "comparison" / "comparison.csv")
    assert [r["gait"] for r in rows] == gaits
    _finite(rows, "U_reduced", "U_eq24_reduced", "U_resolved", "speed_resolved", "alpha_head",
            "alpha_com", "alpha_momentum_free", "kappa_error")
    assert {int(r["resolution"]) for r in rows} == {max(res)}
    for col in ("rank_alpha", "rank_reduced", "rank_resolved"):
        assert sorted(int(r[col]) for r in rows) == list(range(1, len(gaits) + 1)), col
    rows_3d = [r for r in rows if r["gait"] in cmp["resolved_3d"]["gaits"]]
    assert rows_3d and {int(r["resolution_3d"]) for r in rows_3d} == {
        max(cmp["resolved_3d"]["resolutions"])}
    _finite(rows_3d, "U_resolved_3d")
    conv = _rows(results / "comparison" / "convergence.csv")
    assert sorted((r["gait"], int(r["resolution"])) for r in conv) == sorted(
        (g, n) for g in gaits for n in res)
    _finite(conv, "U_resolved", "speed_resolved")
    # the gait-ranking table: one row per ranked gait, resolved and chain speeds finite
    ranked = _rows(results / "ranking" / "ranking_table.csv")
    assert [r["gait"] for r in ranked] == cfg["ranking"]["gaits"]
    _finite(ranked, "U_resolved", "U_chain_taylor", "alpha_head")
    # kinematics: alpha of every gait in three frames
    alpha = _rows(results / "kinematics" / "alpha_table.csv")
    every = names(cfg["kinematics"].get("extra_gaits"))
    assert sorted(r["gait"] for r in alpha) == sorted(every * 3)
    _finite(alpha, "alpha", "alpha_chain")
    # reduced model: Table 3 has a row per Young's modulus
    table3 = _rows(results / "reduced_model" / "table3.csv")
    assert [float(r["E"]) for r in table3] == cfg["reduced_model"]["table3"]["E"]
    _finite(table3, "U_over_Uw", "P_m")
    # ib_solver: every case run that has literature values is tabulated, with finite values
    # (the smoke eels run a tenth of a period: no speed to tabulate)
    from ib_solver.run.cases import REFERENCE

    cases = {p.parent.name for p in (results / "ib_solver").glob("*/summary.json")}
    valid = _rows(results / "ib_solver" / "validation.csv")
    assert {r["case"] for r in valid} == cases & set(REFERENCE) == set(REFERENCE)
    _finite(valid, "value")


def test_smoke_study_end_to_end(smoke_study):
    """`config/smoke.yaml` builds every target through Snakemake in a fresh directory; every
    target rule wrote its log and benchmark; and what the study wrote is what it should be
    (:func:`_check_smoke_outputs`: the tables' rows are the configured gaits, cases and moduli
    with finite numbers, every figure is a PNG or PDF of plausible size, every HDF5 file
    opens). Reads files only (about a second): the run is the shared ``smoke_study``'s. It
    cannot tell a right number from a wrong finite one (the packages' own tests do)."""
    res = smoke_study.run
    assert res.returncode == 0, (res.stdout[-2000:], res.stderr[-4000:])
    listed = _snakemake(["--list-target-rules"], smoke_study.dir)
    targets = [t.strip() for t in listed.stdout.split() if t.strip() and t.strip() != "all"]
    results = smoke_study.results
    # every rule wrote its log and benchmark
    for name in targets:
        assert (results / "logs" / f"{name}.log").exists(), name
        assert (results / "benchmarks" / f"{name}.tsv").exists(), name
    _check_smoke_outputs(results, smoke_study.cfg)


# The schema's solver overrides ($defs/overrides) and ib_solver.run.config.DEFAULTS have the same
# keys, types and defaults: tests/test_config_schema.py (with every other block's reader).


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


@pytest.mark.slurm
def test_gglobal_long_config_runs_every_grid_from_rest(tmp_path):
    """config/gglobal_long.yaml over paper.yaml: Gglobal only, every grid from rest to
    t = 40/f (no grid sequencing), in its own results folder."""
    pytest.importorskip("snakemake_executor_plugin_slurm", reason=NEEDS_SLURM)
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
