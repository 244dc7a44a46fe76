"""profiles/slurm: the settings read from the environment and checked against the cluster.

Slurm's commands are stand-ins on PATH (shell scripts printing what a cluster prints), so
these run anywhere; `.ci/run` runs the profile on a real one-node cluster.
"""

import os
import stat
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from tests.snakemake_run import REPO, run_snakemake

PROFILE = REPO / "profiles" / "slurm" / "config.yaml"
ENV_KEYS = ("UNDULATE_SLURM_PARTITION", "UNDULATE_SLURM_ACCOUNT", "UNDULATE_SLURM_STATUS",
            "UNDULATE_SLURM_RESOURCES", "UNDULATE_SLURM_POLL")


def _fake_slurm(tmp_path, partitions="debug* up\nlong up\n", storage="accounting_storage/none",
                min_job_age="300 sec"):
    """A bin folder with sinfo, scontrol and sacct answering like a cluster."""
    b = tmp_path / "bin"
    b.mkdir(parents=True)
    scripts = {
        "sinfo": f"printf '{partitions}'",
        "scontrol": (f"printf 'AccountingStorageType   = {storage}\\n"
                     f"MinJobAge               = {min_job_age}\\n'"),
        "sacct": "exit 1",
    }
    for name, body in scripts.items():
        p = b / name
        p.write_text(f"#!/bin/sh\n{body}\n")
        p.chmod(p.stat().st_mode | stat.S_IXUSR)
    return b


def _profile(env=None, path=None):
    """The profile as Snakemake reads it (yte), in a child process with ``env``."""
    code = textwrap.dedent(f"""
        import json, yte
        with open({str(PROFILE)!r}) as f:
            print(json.dumps(yte.process_yaml(f, require_use_yte=True)))
    """)
    e = {k: v for k, v in os.environ.items() if k not in ENV_KEYS}
    if path is not None:
        e["PATH"] = f"{path}{os.pathsep}{e['PATH']}"
    e.update(env or {})
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=e)


def _ok(res):
    import json

    assert res.returncode == 0, res.stderr
    return json.loads(res.stdout)


def test_defaults_on_a_cluster_without_accounting(tmp_path):
    p = _ok(_profile(path=_fake_slurm(tmp_path)))
    assert p["executor"] == "slurm"
    assert p["default-resources"]["slurm_partition"] == "'debug'"   # the one marked *
    assert p["slurm-status-command"] == "squeue"
    assert p["slurm-no-account"] is True
    assert "slurm_account" not in p["default-resources"]
    assert p["slurm-init-seconds-before-status-checks"] == 40
    assert p["set-resources"]["cmp_resolved"] == {"runtime": 2880, "mem_mb": 16000}
    # threads (cpus_per_task) come from the rules' fluid.workers, not from here
    assert not any("cpus_per_task" in r for r in p["set-resources"].values())


def test_accounting_chooses_sacct_and_the_account_is_passed(tmp_path):
    b = _fake_slurm(tmp_path, storage="accounting_storage/slurmdbd")
    p = _ok(_profile({"UNDULATE_SLURM_ACCOUNT": "12345", "UNDULATE_SLURM_PARTITION": "long"},
                     path=b))
    assert p["slurm-status-command"] == "sacct"
    assert "slurm-no-account" not in p
    assert p["default-resources"]["slurm_account"] == "'12345'"      # stays a string
    assert p["default-resources"]["slurm_partition"] == "'long'"
    p = _ok(_profile({"UNDULATE_SLURM_STATUS": "squeue"}, path=b))
    assert p["slurm-status-command"] == "squeue"


@pytest.mark.parametrize("env, partitions, message", [
    ({"UNDULATE_SLURM_PARTITION": "normal"}, "debug* up\n",
     "UNDULATE_SLURM_PARTITION=normal is not a partition of this cluster (sinfo lists: debug*)"),
    ({}, "a up\nb up\n", "no default partition; set UNDULATE_SLURM_PARTITION to one of: a, b"),
    ({"UNDULATE_SLURM_PARTITION": "b"}, "a* up\nb down\n", "partition b is down"),
    ({"UNDULATE_SLURM_STATUS": "qstat"}, "a* up\n", "use auto, sacct or squeue"),
])
def test_a_wrong_setting_stops_with_a_message(tmp_path, env, partitions, message):
    res = _profile(env, path=_fake_slurm(tmp_path, partitions=partitions))
    assert res.returncode == 1
    assert message in res.stderr
    assert "Traceback" not in res.stderr


def test_squeue_needs_finished_jobs_kept_longer_than_the_status_checks(tmp_path):
    # the plugin would switch to sacct, which answers nothing without accounting
    res = _profile({"UNDULATE_SLURM_POLL": "60"}, path=_fake_slurm(tmp_path, min_job_age="100"))
    assert res.returncode == 1 and "MinJobAge = 100 s" in res.stderr
    p = _ok(_profile({"UNDULATE_SLURM_POLL": "5"}, path=_fake_slurm(tmp_path / "b", min_job_age="100")))
    assert p["slurm-status-command"] == "squeue"
    assert p["slurm-init-seconds-before-status-checks"] == 5


def test_resources_file_is_merged_rule_by_rule(tmp_path):
    f = tmp_path / "res.yaml"
    f.write_text("all: {mem_mb: 1000}\ndefault: {runtime: 5}\ncmp_resolved: {runtime: 1}\n"
                 "my_rule: {runtime: 7}\n")
    p = _ok(_profile({"UNDULATE_SLURM_RESOURCES": str(f)}, path=_fake_slurm(tmp_path)))
    assert p["default-resources"] == {"runtime": 5, "mem_mb": 1000, "slurm_partition": "'debug'"}
    assert p["set-resources"]["cmp_resolved"] == {"runtime": 1, "mem_mb": 1000}
    assert p["set-resources"]["cmp_eel3d"] == {"runtime": 2880, "mem_mb": 1000}
    assert p["set-resources"]["my_rule"] == {"runtime": 7}
    one = _ok(_profile({"UNDULATE_SLURM_RESOURCES": str(REPO / "profiles/slurm/one-node.yaml")},
                       path=_fake_slurm(tmp_path / "b")))
    assert all(r == {"runtime": 10, "mem_mb": 1000} for r in one["set-resources"].values())
    bad = _profile({"UNDULATE_SLURM_RESOURCES": str(tmp_path / "missing.yaml")},
                   path=_fake_slurm(tmp_path / "c"))
    assert bad.returncode == 1 and "UNDULATE_SLURM_RESOURCES" in bad.stderr


def test_off_a_cluster_the_profile_checks_nothing(tmp_path):
    # PATH without Slurm's commands: a dry run on a laptop
    empty = tmp_path / "empty"
    empty.mkdir()
    code = (f"import json, yte; print(json.dumps(yte.process_yaml(open({str(PROFILE)!r}), "
            "require_use_yte=True)))")
    env = {k: v for k, v in os.environ.items() if k not in ENV_KEYS}
    env["PATH"] = str(empty)
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    import json

    p = json.loads(res.stdout)
    assert "slurm-status-command" not in p and "slurm_partition" not in p["default-resources"]


def test_snakemake_stops_on_an_unknown_partition(tmp_path):
    b = _fake_slurm(tmp_path)
    env_path = f"{b}{os.pathsep}{os.environ['PATH']}"
    old = dict(os.environ)
    try:
        os.environ["PATH"] = env_path
        os.environ["UNDULATE_SLURM_PARTITION"] = "normal"
        res = run_snakemake(["-n", "--profile", str(PROFILE.parent), "all", "--configfile",
                             str(REPO / "config" / "smoke.yaml")], tmp_path, timeout=120)
    finally:
        os.environ.clear()
        os.environ.update(old)
    assert res.returncode != 0
    assert "UNDULATE_SLURM_PARTITION=normal is not a partition of this cluster" in res.stderr


def test_solver_rules_ask_for_their_fft_threads(tmp_path):
    """fluid.workers is each solver job's threads, so Slurm's --cpus-per-task follows it."""
    cfg = tmp_path / "w.yaml"
    cfg.write_text("ib_solver: {common: {fluid: {workers: 3}}}\n")
    res = run_snakemake(["-n", "--cores", "4", "compare", "ib_cylinder_re40", "--configfile",
                         str(REPO / "config" / "smoke.yaml"), str(cfg)], tmp_path)
    assert res.returncode == 0, res.stderr[-2000:]
    out = res.stdout + res.stderr
    blocks = [b for b in out.split("\nrule ") if b.startswith(("cmp_resolved", "cmp_eel3d",
                                                                "ib_cylinder_re40"))]
    assert blocks and all("threads: 3" in b for b in blocks), blocks[:1]
    assert Path(REPO / "scripts" / "slurm-local").stat().st_mode & stat.S_IXUSR
