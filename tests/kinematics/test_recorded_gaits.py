"""`python -m kinematics alpha --gait G2` works without an optimisation (issue 29): G2 as the
paper states it, Gglobal the default study's recorded optimum, an optimisation's results
still taking precedence when given."""

import json
import math
import subprocess
import sys

import pytest

from kinematics import gaits
from kinematics.curvature_law import Gait
from undulate_shared.validation import ParameterError


def _cli(*args):
    p = subprocess.run([sys.executable, "-m", "kinematics", *args], capture_output=True,
                       text=True, timeout=300)
    return p, (json.loads(p.stdout) if "--json" in args and p.stdout.strip() else None)


def test_recorded_values_are_the_papers_and_the_studys():
    # Bhalla et al. 2013, Sec. 3.3.2: G2 = (0, 0, 2 pi, 0, 1.4); Gglobal recorded from the
    # default study's optimise.json: (2 pi, 2 pi, 0, 0, 1.4)
    two_pi = 2 * math.pi
    assert gaits.recorded_gait("G2").gait.params == pytest.approx((0, 0, two_pi, 0, 1.4))
    assert gaits.recorded_gait("Gglobal").gait.params == pytest.approx((two_pi, two_pi, 0, 0,
                                                                        1.4))
    assert "Bhalla" in gaits.recorded_gait("G2").source
    with pytest.raises(ParameterError, match="optimised gaits"):
        gaits.recorded_gait("G0")
    # the library never falls back silently: a pipeline passes its own results
    with pytest.raises(ParameterError, match="recorded_gait"):
        gaits.get_gait("G2")


def test_cli_alpha_g2_out_of_the_box():
    p, d = _cli("alpha", "--gait", "G2", "--n-s", "128", "--n-t", "32", "--json")
    assert p.returncode == 0, p.stderr
    assert d["gait"] == "G2" and d["source"].startswith("recorded: Bhalla et al. 2013")
    assert [d["params"][k] for k in ("K0", "K1", "K2", "K3", "tau_tail")] == pytest.approx(
        [0, 0, 2 * math.pi, 0, 1.4])
    # the same alpha as the five numbers given by hand, and as the default study's optimiser
    # found at these settings (optimise.json: alpha 0.4052191780 L f, head frame)
    q, e = _cli("alpha", "--params", "0", "0", str(2 * math.pi), "0", "1.4", "--n-s", "128",
                "--n-t", "32", "--json")
    assert q.returncode == 0 and e["alpha"] == pytest.approx(d["alpha"], rel=1e-12)
    assert d["alpha"] == pytest.approx(0.4052191780, rel=1e-6)


def test_cli_alpha_reads_results_when_given(tmp_path):
    res = {"frame": "head", "named_gaits": {"G2": {"params": dict(zip(
        ("K0", "K1", "K2", "K3", "tau_tail"), (1.0, 2.0, 3.0, 4.0, 1.5), strict=True)),
        "alpha": 0.0}}}
    (tmp_path / "optimise.json").write_text(json.dumps(res))
    p, d = _cli("alpha", "--gait", "G2", "--results", str(tmp_path / "optimise.json"),
                "--n-s", "64", "--n-t", "16", "--json")
    assert p.returncode == 0, p.stderr
    assert d["params"] == Gait(1.0, 2.0, 3.0, 4.0, 1.5).as_dict()
    assert d["source"] == f"results {tmp_path / 'optimise.json'}"
    p, d = _cli("alpha", "--gait", "Gglobal", "--results", str(tmp_path / "optimise.json"),
                "--json")
    assert p.returncode != 0 and "'Gglobal' not in the optimisation results" in d["error"]
