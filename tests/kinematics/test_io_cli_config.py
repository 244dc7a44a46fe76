import copy
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from kinematics.alpha import alpha
from kinematics.backbone import backbone
from kinematics.config import KinematicsConfig
from kinematics.curvature_law import CurvatureLaw
from kinematics.gaits import GAITS, get_gait
from kinematics.io import read_optimise_results, write_backbone_vtkhdf, write_optimise_results
from undulate_shared.validation import ParameterError

ROOT = Path(__file__).resolve().parents[2]
TINY = ["--set", "alpha.n_s=32", "--set", "alpha.n_t=16", "--set", "alpha.n_contact=32",
        "--set", "de_maxiter=2", "--set", "de_popsize=5", "--set", "n_starts=1",
        "--set", "max_population_starts=1", "--set", "maxiter=30"]


def run_cli(*args):
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    p = subprocess.run([sys.executable, "-m", "kinematics", *args], capture_output=True,
                       text=True, env=env, cwd=ROOT, timeout=300)
    return p


def test_vtkhdf_backbone_reads_back(tmp_path):
    vtk = pytest.importorskip("vtk")
    law = CurvatureLaw(GAITS["G0"])
    s = np.linspace(0, 1, 21)
    t = np.linspace(0, 1, 5)
    st = backbone(law, s, t, frame="momentum-free")
    path = write_backbone_vtkhdf(tmp_path / "b.vtkhdf", st)
    r = vtk.vtkHDFReader()
    r.SetFileName(str(path))
    r.UpdateInformation()
    for k in (0, 2, 4):
        r.SetStep(k)
        r.Update()
        out = r.GetOutput()
        pts = np.array([out.GetPoint(i) for i in range(out.GetNumberOfPoints())])
        np.testing.assert_allclose(pts[:, 0], st.x[k], atol=1e-12)
        np.testing.assert_allclose(pts[:, 1], st.y[k], atol=1e-12)
        vel = out.GetPointData().GetArray("velocity")
        assert vel.GetTuple3(20)[1] == pytest.approx(st.y_t[k, 20], abs=1e-12)
        assert out.GetNumberOfCells() == 1


def test_cli_alpha_json():
    p = run_cli("alpha", "--gait", "G0", "--frame", "com", "--json")
    assert p.returncode == 0, p.stderr
    lines = p.stdout.strip().splitlines()
    assert len(lines) == 1
    d = json.loads(lines[0])
    assert {"alpha", "frame", "params", "alpha_by_frame"} <= set(d)
    assert d["frame"] == "com"
    assert d["params"] == GAITS["G0"].as_dict()
    assert d["alpha"] == pytest.approx(alpha(GAITS["G0"], "com", n_s=256, n_t=64), rel=1e-12)


@pytest.mark.parametrize("args, name", [
    (["--params", "1", "1", "1", "1", "2.0"], "tau_tail"),
    (["--params", "1", "-1", "1", "1", "1.5"], "K1"),
    (["--frame", "lab"], "frame"),
])
def test_cli_refuses_bad_parameters(args, name):
    p = run_cli("alpha", *args, "--json")
    assert p.returncode != 0
    d = json.loads(p.stdout.strip())
    assert name in d["error"]


def test_cli_optimise_and_results(tmp_path):
    p = run_cli("optimise", "--global", "--json", "--out", str(tmp_path), *TINY)
    assert p.returncode == 0, p.stderr
    lines = p.stdout.strip().splitlines()
    assert len(lines) == 1
    d = json.loads(lines[0])
    assert {"params", "alpha", "local_maxima"} <= set(d)
    assert all({"params", "alpha"} <= set(m) for m in d["local_maxima"])
    assert d["alpha"] == max(m["alpha"] for m in d["local_maxima"])
    res = read_optimise_results(tmp_path / "optimise.json")
    assert get_gait("Gglobal", tmp_path / "optimise.json").as_dict() == pytest.approx(d["params"])
    assert get_gait("G2", res).as_dict() == pytest.approx(d["G2"]["params"])
    res_h5 = read_optimise_results(tmp_path / "optimise.h5")
    assert res_h5["named_gaits"] == res["named_gaits"]
    q = run_cli("alpha", "--gait", "G2", "--results", str(tmp_path / "optimise.json"), "--json")
    assert q.returncode == 0, q.stderr
    assert json.loads(q.stdout)["params"] == pytest.approx(d["G2"]["params"])


def test_optimise_results_roundtrip(tmp_path):
    fake = {"frame": "head", "local": {"params": GAITS["G1"].as_dict(), "alpha": 0.2},
            "global": None, "named_gaits": {"G2": {"params": GAITS["G1"].as_dict(), "alpha": 0.2}}}
    write_optimise_results(fake, tmp_path / "o.json", tmp_path / "o.h5")
    assert not list(tmp_path.glob("*.part"))
    assert get_gait("G2", tmp_path / "o.h5") == GAITS["G1"]
    with pytest.raises(ParameterError, match="Gglobal"):
        get_gait("Gglobal", tmp_path / "o.json")


def _schema_validate(cfg):
    from snakemake.utils import validate

    validate(cfg, str(ROOT / "workflow" / "schemas" / "config.schema.yaml"))


def test_config_files_validate_and_parse():
    for name in ("config.yaml", "smoke.yaml"):
        cfg = yaml.safe_load((ROOT / "config" / name).read_text())
        _schema_validate(copy.deepcopy(cfg))
        KinematicsConfig.from_dict(cfg["kinematics"])


@pytest.mark.parametrize("path, value, key", [
    (("alpha", "n_t"), -4, "n_t"),
    (("optimise", "n_starts"), -1, "n_starts"),
    (("optimise", "frame"), "lab", "frame"),
    (("alpha_table", "n_chain"), 0, "n_chain"),
])
def test_schema_rejects_bad_values_naming_the_key(path, value, key):
    cfg = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    cfg["kinematics"][path[0]][path[1]] = value
    with pytest.raises(Exception, match=key):
        _schema_validate(cfg)
    with pytest.raises(ParameterError, match=key):
        KinematicsConfig.from_dict(cfg["kinematics"])


def test_schema_rejects_unknown_key():
    cfg = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    cfg["kinematics"]["optimise"]["sead"] = 3
    with pytest.raises(Exception, match="sead"):
        _schema_validate(cfg)
    with pytest.raises(ParameterError, match="sead"):
        KinematicsConfig.from_dict(cfg["kinematics"])
