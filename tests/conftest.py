"""Test-session settings (headless plotting, a private Numba cache) and the shared smoke study."""

import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path
from types import SimpleNamespace

import pytest
import yaml

os.environ.setdefault("MPLBACKEND", "Agg")
os.environ.setdefault("NUMBA_CACHE_DIR", os.path.join(tempfile.gettempdir(), "undulate-numba-cache"))
os.environ.setdefault("NUMBA_THREADING_LAYER", "workqueue")

REPO = Path(__file__).resolve().parents[1]
SNAKEMAKE = shutil.which("snakemake") or f"{sys.executable} -m snakemake"


def run_snakemake(args, cwd, timeout=900):
    """Run this repository's Snakefile in ``cwd`` with ``args``; the completed process."""
    env = dict(os.environ)
    env.setdefault("MPLBACKEND", "Agg")
    cmd = SNAKEMAKE.split() + ["-s", str(REPO / "Snakefile"), "-d", str(cwd)] + list(args)
    return subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)


@pytest.fixture(scope="session")
def smoke_study(tmp_path_factory):
    """``snakemake --cores 2 all`` with ``config/smoke.yaml`` in a fresh directory, run once
    for every test that reads its outputs (the workflow and the comparison tests)."""
    d = tmp_path_factory.mktemp("smoke_study")
    res = run_snakemake(["--cores", "2", "all", "--configfile",
                         str(REPO / "config" / "smoke.yaml")], d)
    cfg = yaml.safe_load((REPO / "config" / "smoke.yaml").read_text())
    return SimpleNamespace(dir=d, results=d / cfg["results_dir"], cfg=cfg, run=res)
