"""Test-session settings (headless plotting, a private Numba cache) and the shared smoke study."""

import os
import tempfile
from types import SimpleNamespace

import pytest
import yaml

os.environ.setdefault("MPLBACKEND", "Agg")
os.environ.setdefault("NUMBA_CACHE_DIR", os.path.join(tempfile.gettempdir(), "undulate-numba-cache"))
os.environ.setdefault("NUMBA_THREADING_LAYER", "workqueue")
# one BLAS thread, as ib_solver sets it when imported first (ib_solver/__init__.py): here
# NumPy is often imported before ib_solver, and a multi-threaded BLAS made the small
# dense products inside GMRES 3-4 times slower on a busy 2-core machine
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

from tests.snakemake_run import REPO, run_snakemake  # noqa: E402


@pytest.fixture(scope="session")
def smoke_study(tmp_path_factory):
    """``snakemake --cores 2 all`` with ``config/smoke.yaml`` in a fresh directory, run once
    for every test that reads its outputs (the workflow and the comparison tests)."""
    d = tmp_path_factory.mktemp("smoke_study")
    res = run_snakemake(["--cores", "2", "all", "--configfile",
                         str(REPO / "config" / "smoke.yaml")], d)
    cfg = yaml.safe_load((REPO / "config" / "smoke.yaml").read_text())
    return SimpleNamespace(dir=d, results=d / cfg["results_dir"], cfg=cfg, run=res)
