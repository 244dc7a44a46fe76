"""Run this repository's Snakefile from a test (shared by the workflow and comparison tests)."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
SNAKEMAKE = shutil.which("snakemake") or f"{sys.executable} -m snakemake"


def run_snakemake(args, cwd, timeout=900):
    """Run this repository's Snakefile in ``cwd`` with ``args``; the completed process."""
    env = dict(os.environ)
    env.setdefault("MPLBACKEND", "Agg")
    cmd = SNAKEMAKE.split() + ["-s", str(REPO / "Snakefile"), "-d", str(cwd)] + list(args)
    return subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)
