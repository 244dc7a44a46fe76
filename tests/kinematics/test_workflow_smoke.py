"""End-to-end run of the kinematics Snakemake targets with the smoke config (slow)."""

import csv
import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.slow
def test_smoke_targets(tmp_path):
    p = subprocess.run(
        [sys.executable, "-m", "snakemake", "-s", str(ROOT / "Snakefile"), "-d", str(tmp_path),
         "--cores", "2", "optimise", "alpha_table", "gaits",
         "--configfile", str(ROOT / "config" / "smoke.yaml")],
        capture_output=True, text=True, timeout=900)
    assert p.returncode == 0, p.stderr[-3000:]
    res = tmp_path / "results" / "kinematics"
    opt = json.loads((res / "optimise.json").read_text())
    assert set(opt["named_gaits"]) == {"G2", "Gglobal"}
    rows = list(csv.DictReader(open(res / "alpha_table.csv")))
    gaits = {r["gait"] for r in rows}
    assert {"G0", "G1", "G2", "Gglobal", "Gtest"} <= gaits
    assert len(rows) == 3 * len(gaits)
    for g in gaits:
        for ext in ("_midlines.png", "_midlines.pdf", "_backbone.vtkhdf"):
            assert (res / "gaits" / f"{g}{ext}").stat().st_size > 0
    for rule in ("optimise", "alpha_table", "gaits"):
        assert (tmp_path / "results" / "benchmarks" / f"{rule}.tsv").exists()
        assert (tmp_path / "results" / "logs" / f"{rule}.log").exists()
