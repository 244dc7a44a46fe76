"""The gait-ranking study (issue 27): statistics, the elongated-body thrust, the settings, and
the study end to end on three gaits (a coarse grid, a tenth of a period)."""

from __future__ import annotations

import itertools
import json
import math

import h5py
import numpy as np
import pytest

from comparison import ranking_io
from comparison import ranking_runs as rr
from comparison import ranking_study as rst
from comparison.elongated_body import ElongatedBodySettings, elongated_body, mean_thrust
from comparison.predictors import ChainParams2D, chain_params
from comparison.ranking_config import RankingSettings
from undulate_shared import files
from undulate_shared.validation import ParameterError


# ------------------------------------------------------------------ statistics
def test_kendall_and_spearman_of_a_known_permutation():
    # b swaps ranks (2, 3) and (4, 5) of a: 2 discordant pairs of 10
    a = np.array([1.0, 2.0, 3.0, 4.0, 5.0])
    b = np.array([1.0, 3.0, 2.0, 5.0, 4.0])
    st = rst.predictor_statistics(list("ABCDE"), a, b, RankingSettings(bootstrap=200))
    assert st["kendall_tau"] == pytest.approx(1.0 - 4.0 * 2 / (5 * 4))
    # rho = 1 - 6 sum d^2 / (n (n^2 - 1)), d = (0, 1, 1, 1, 1)
    assert st["spearman_rho"] == pytest.approx(1.0 - 6.0 * 4 / (5 * 24))
    assert sorted(map(sorted, st["wrong_pairs"])) == [["B", "C"], ["D", "E"]]
    assert st["n_wrong_pairs"] == 2 and st["n_pairs"] == 10
    assert st["best_predicted"] == "E" and st["best_resolved"] == "D"
    assert st["best_matches"] is False


def test_bootstrap_interval_contains_the_estimate_and_is_reproducible():
    rng = np.random.default_rng(1)
    x = rng.normal(size=30)
    y = x + 0.7 * rng.normal(size=30)
    tau = rst.ranking.kendall_tau(x, y)
    lo, hi, n = rst.bootstrap_interval(x, y, rst.ranking.kendall_tau, 500, 7)
    assert lo < tau < hi and 0.0 < lo and hi <= 1.0 and n == 500
    assert rst.bootstrap_interval(x, y, rst.ranking.kendall_tau, 500, 7)[:2] == (lo, hi)
    rho = rst.spearman(x, y)
    rlo, rhi, _ = rst.bootstrap_interval(x, y, rst.spearman, 500, 7)
    assert rlo < rho < rhi


def test_gglobal_below_g2_and_goal():
    names = ["G0", "G2", "Gglobal", "S0"]
    U = np.array([0.3, 0.5, 0.2, 0.4])
    good = np.array([3.0, 5.0, 2.0, 4.0])    # the same order: tau 1, Gglobal below G2
    bad = np.array([3.0, 5.0, 6.0, 4.0])     # Gglobal first
    rs = RankingSettings(bootstrap=50)
    s1 = rst.predictor_statistics(names, good, U, rs)
    s2 = rst.predictor_statistics(names, bad, U, rs)
    assert s1["gglobal_below_g2"] is True and s1["goal"] is True and s1["kendall_tau"] == 1.0
    assert s2["gglobal_below_g2"] is False and s2["goal"] is False
    # Gglobal is ordered wrongly against every other gait: 3 pairs
    assert s2["n_wrong_pairs"] == 3 and s2["wrong_count"]["Gglobal"] == 3


def test_leave_one_out_fit():
    x = np.arange(8.0)
    y = 2.0 * x + 1.0
    assert np.allclose(rst.loo_fit(x[:, None], y), y)      # an exact line: LOO is exact
    # one outlier: its LOO prediction is the line of the others, not itself
    y2 = y.copy()
    y2[3] = 100.0
    assert rst.loo_fit(x[:, None], y2)[3] == pytest.approx(7.0)


def test_resolved_speed_settling_and_extrapolation():
    per = [0.1, 0.2, 0.25, 0.275]     # differences halve: limit 0.3
    s = rr.resolved_speed({"U_over_Uw": per[-1], "U_over_Uw_periods": per, "t_end": 4.0}, 0.01)
    assert s["U"] == 0.275 and s["U_extrap"] == pytest.approx(0.3)
    assert s["change"] == pytest.approx(0.025 / 0.275) and s["settled"] is False
    s = rr.resolved_speed({"U_over_Uw": 0.3, "U_over_Uw_periods": [0.299, 0.3]}, 0.01)
    assert s["settled"] is True


# ------------------------------------------------------------------ elongated-body theory
def test_mean_thrust_small_amplitude_travelling_wave():
    # y = A sin(k x - w t) at the tail, the body along +x swimming to -x at U: Lighthill
    # (1960) <T> = m/2 <y_t^2 - U^2 y_x^2> = m A^2 (w^2 - U^2 k^2) / 4
    A, k, w, m, U = 1e-4, 2 * np.pi / 0.7, 2 * np.pi, 1.3, 0.4
    t = np.arange(256) / 256.0
    ph = k * 1.0 - w * t
    theta = np.arctan(A * k * np.cos(ph))
    yt = -A * w * np.cos(ph)
    T = mean_thrust(theta, np.zeros_like(t), yt, U, m)
    assert T == pytest.approx(m * A**2 * (w**2 - U**2 * k**2) / 4.0, rel=1e-5)


def test_mean_thrust_exact_cases():
    t = np.arange(128) / 128.0
    # a tail that slides along its own tangent has no normal velocity: no thrust, any angle
    theta = 1.0 * np.sin(2 * np.pi * t)
    U, V = 0.3, 0.8
    xt = U - V * np.cos(theta)
    yt = -V * np.sin(theta)
    assert abs(mean_thrust(theta, xt, yt, U, 2.0)) < 1e-14
    # a pure heave of any amplitude, tail aligned with the axis: <T> = m <y_t^2> / 2 = m V^2/4
    yt = 3.0 * np.cos(2 * np.pi * t)
    assert mean_thrust(np.zeros_like(t), np.zeros_like(t), yt, 0.7, 2.0) == pytest.approx(
        2.0 * 9.0 / 4.0, rel=1e-12)


def test_elongated_body_of_a_gait_is_consistent():
    from kinematics.curvature_law import CurvatureLaw
    from kinematics.gaits import GAITS

    st = ElongatedBodySettings(n_s=128, n_t=32)
    e = elongated_body(CurvatureLaw(GAITS["G0"]), st)
    assert e["T0"] > 0 and 0 < e["U_ebt"] < e["U0"]
    # U0 does not depend on the added mass; U_ebt grows with it
    e2 = elongated_body(CurvatureLaw(GAITS["G0"]),
                        ElongatedBodySettings(n_s=128, n_t=32, tail_mass=2 * e["tail_mass"]))
    assert e2["U0"] == pytest.approx(e["U0"], rel=1e-8)
    assert e2["U_ebt"] > e["U_ebt"]


def test_2d_mass_chain():
    from comparison.config import ReducedSettings

    s = ReducedSettings(N=10)
    p = chain_params(s, "taylor2d")
    assert isinstance(p, ChainParams2D)
    assert np.allclose(p.m, 2.0 * p.rho_f * p.a * p.h)
    # the cylinder chain carries the same total mass, distributed as a^2
    q = chain_params(s, "taylor")
    assert q.m.sum() == pytest.approx(p.m.sum(), rel=1e-12)
    assert not np.allclose(q.m, p.m)
    assert isinstance(p.replace(K=2.0), ChainParams2D)


# ------------------------------------------------------------------ settings and commands
def test_settings_name_bad_keys():
    with pytest.raises(ParameterError, match="ranking.*bogus"):
        RankingSettings.from_dict({"bogus": 1})
    with pytest.raises(ParameterError, match="ranking.elongated_body.*nope"):
        RankingSettings.from_dict({"elongated_body": {"nope": 1}})
    with pytest.raises(ParameterError, match="ranking.fine_gaits"):
        RankingSettings.from_dict({"fine_gaits": ["G0"]})
    with pytest.raises(ParameterError, match="ranking.resolution"):
        RankingSettings.from_dict({"resolution": 48})
    with pytest.raises(ParameterError, match="ranking.chain_variants"):
        RankingSettings.from_dict({"chain_variants": ["stokes"]})


def test_resolved_command_is_the_launch_command():
    from kinematics.curvature_law import Gait

    rs = RankingSettings()
    g = Gait(3.6512329241641392, 2.7618280147539602, 6.1894325460464845, 6.059405601765197,
             1.5711162433680146)
    cmd = rr.resolved_command("S5", g, 64, rs, "opt.json", "results/ranking/resolved/S5/n64")
    assert " ".join(cmd) == (
        "python -m ib_solver run --case eel2d-amr --set body.gait=[3.6512329241641392,"
        "2.7618280147539602,6.1894325460464845,6.059405601765197,1.5711162433680146] "
        "--set body.gait_results=opt.json --set resolution=64 --set amr.levels=3 "
        "--set amr.ratios=[4,4] --set amr.vorticity_thresholds=[0.5,1.0] --set time.t_end=12 "
        "--set output.checkpoint_interval=0.5 --set output.final_state=true "
        "--out results/ranking/resolved/S5/n64 --restart --json")
    c128 = " ".join(rr.resolved_command("G0", g, 128, rs, "o", "d"))
    assert ("body.gait=G0" in c128 and "amr.levels=4" in c128 and "amr.ratios=[4,4,2]" in c128
            and "amr.vorticity_thresholds=[0.5,1.0,2.0]" in c128)


# ------------------------------------------------------------------ end to end
def _fake_optimise(path):
    g2 = {"K0": 0.0, "K1": 0.0, "K2": 6.283185307179586, "K3": 0.0, "tau_tail": 1.4}
    gg = {"K0": 6.283185307179586, "K1": 6.283185307179586, "K2": 0.0, "K3": 0.0,
          "tau_tail": 1.4}
    d = {"named_gaits": {"G2": {"params": g2}, "Gglobal": {"params": gg}},
         "global": {"local_maxima": [{"params": gg}, {"params": g2}]}}
    path.write_text(json.dumps(d))
    return path


def _by_hand_tau(a, b):
    """Kendall's tau-a (= tau-b without ties), counting pairs."""
    c = d = 0
    for i, j in itertools.combinations(range(len(a)), 2):
        s = (a[i] - a[j]) * (b[i] - b[j])
        c += s > 0
        d += s < 0
    return (c - d) / (len(a) * (len(a) - 1) / 2)


def test_study_end_to_end(tmp_path, monkeypatch, capsys):
    """Three gaits at 16 cells per L to t = 0.1/f (three ib_solver runs, ~5 CPU-s each)."""
    _study_end_to_end(tmp_path, monkeypatch, capsys, fine=False)


@pytest.mark.slow
def test_study_end_to_end_two_grids(tmp_path, monkeypatch, capsys):
    """As above, and G0, G1 also at 32 cells per L: the grid-to-grid check."""
    _study_end_to_end(tmp_path, monkeypatch, capsys, fine=True)


def _study_end_to_end(tmp_path, monkeypatch, capsys, fine: bool):
    from ib_solver.run.io import read_diagnostics
    from kinematics.alpha import alpha
    from kinematics.gaits import GAITS

    monkeypatch.chdir(tmp_path)
    opt = _fake_optimise(tmp_path / "optimise.json")
    cfg = {
        "kinematics": {"L": 1.0, "f": 1.0, "alpha": {"n_s": 32, "n_t": 16, "n_contact": 32}},
        "comparison": {"reduced": {"N": 8, "periods": 2, "max_periods": 2,
                                   "samples_per_period": 16, "rtol": 1e-4,
                                   "max_kappa_error": 10.0}},
        "ranking": {"enabled": True, "n_sample": 1, "local_maxima": [],
                    "gaits": ["G0", "G1", "S0"], "resolution": 16, "fine_resolution": 32,
                    "fine_gaits": ["G0", "G1"] if fine else [], "t_end": 0.1, "checkpoint_interval": 0.05,
                    "bootstrap": 50, "chain_variants": ["taylor", "lighthill"],
                    "elongated_body": {"n_s": 64, "n_t": 16}, "fit_features": []},
    }
    root = tmp_path / "results" / "ranking"
    names = rst.gait_names(cfg)
    assert names == ["G0", "G1", "S0"]

    for g in names:
        for res in [16] + ([32] if fine and g in ("G0", "G1") else []):
            d = root / "resolved" / g / f"n{res}"
            rr.run_resolved_gait(cfg, g, res, str(opt), d, d / "summary.json",
                                  tmp_path / f"{g}{res}.log")
        files.write_text(root / "predictors" / f"{g}.json",
                         ranking_io.dumps(rst.predictor_target(cfg, g, str(opt))))
    out = {"csv": tmp_path / "t.csv", "h5": tmp_path / "t.h5", "stats_csv": tmp_path / "s.csv",
           "json": tmp_path / "s.json", "predictors_png": tmp_path / "p.png",
           "midlines_png": tmp_path / "m.png"}
    st = rst.study_target(cfg, str(opt), root, out)
    rows = {r["gait"]: r for r in st["rows"]}
    # the resolved speed: the run's mean head-first speed, a tenth of a period
    for g in names:
        series, _ = read_diagnostics(root / "resolved" / g / "n16" / "diagnostics.h5")
        t, u = np.asarray(series["t"]), -np.asarray(series["b0_V"])[:, 0]
        mean = np.sum(0.5 * (u[1:] + u[:-1]) * np.diff(t)) / (t[-1] - t[0])
        assert rows[g]["U_resolved"] == pytest.approx(mean, rel=1e-12)
        assert rows[g]["resolved_settled"] is False
    # alpha recomputed directly
    assert rows["G0"]["alpha_head"] == pytest.approx(alpha(GAITS["G0"], "head", 32, 16), rel=1e-12)
    assert rows["G1"]["alpha_head"] == pytest.approx(alpha(GAITS["G1"], "head", 32, 16), rel=1e-12)
    # tau and rho by hand on the table's own columns
    a = [rows[g]["alpha_head"] for g in names]
    U = [rows[g]["U_resolved"] for g in names]
    s = st["predictors"]["alpha_head"]
    assert s["kendall_tau"] == pytest.approx(_by_hand_tau(a, U))
    ra, rU = np.argsort(np.argsort(a)), np.argsort(np.argsort(U))
    assert s["spearman_rho"] == pytest.approx(1 - 6 * np.sum((ra - rU) ** 2) / (3 * 8))
    if fine:   # grid to grid on two gaits: +1 or -1 by the sign of the speed differences
        f = [rows[g]["U_fine"] for g in ("G0", "G1")]
        c = [rows[g]["U_resolved"] for g in ("G0", "G1")]
        assert st["grid_to_grid"]["kendall_tau"] == math.copysign(
            1.0, (f[0] - f[1]) * (c[0] - c[1]))
        assert st["grid_to_grid"]["n"] == 2
    else:
        assert st["grid_to_grid"]["n"] == 0
    # the files: the table's HDF5 carries units and descriptions; the CSV has every gait
    with h5py.File(out["h5"]) as h:
        assert h["alpha_head"].attrs["units"] == "L f"
        assert "Eq. 24" in h["alpha_head"].attrs["description"]
        assert np.allclose(h["U_resolved"][()], U)
    assert out["csv"].read_text().count("\n") == 4
    assert out["predictors_png"].stat().st_size > 0 and out["midlines_png"].stat().st_size > 0
    assert json.loads(out["json"].read_text())["n_gaits"] == 3
    # the command line prints the same statistics as one JSON object
    import yaml

    from comparison.cli import main

    (tmp_path / "c.yaml").write_text(yaml.safe_dump(cfg))
    capsys.readouterr()
    assert main(["ranking", "--root", str(root), "--config", str(tmp_path / "c.yaml"),
                 "--json"]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed["predictors"]["alpha_head"]["kendall_tau"] == pytest.approx(s["kendall_tau"])
    assert printed["n_resolved"] == 3 and "rows" not in printed


def test_shipped_ranking_configs_are_valid():
    """config/config.yaml's ranking block (off) and config/ranking.yaml over it (the study)
    pass the schema and the typed settings."""
    import copy
    from pathlib import Path

    import yaml
    from snakemake.utils import validate

    repo = Path(__file__).resolve().parents[2]
    base = yaml.safe_load((repo / "config" / "config.yaml").read_text())
    over = yaml.safe_load((repo / "config" / "ranking.yaml").read_text())
    full = copy.deepcopy(base)
    full["ranking"] = {**base["ranking"], **over["ranking"]}
    schema = str(repo / "workflow" / "schemas" / "config.schema.yaml")
    for cfg in (base, full):
        validate(copy.deepcopy(cfg), schema)
    assert RankingSettings.from_dict(base["ranking"]).enabled is False
    assert RankingSettings.from_dict(base["ranking"]).settling_key() == []   # no extension
    rs = RankingSettings.from_dict(full["ranking"])
    assert rs.enabled and len(rs.fine_gaits) >= 8
    assert rs.extend_periods == 4 and rs.t_max == 40.0 > rs.t_end      # on until settled
    names = rst.gait_names(full)
    assert len(names) == 37 and names[:5] == ["G0", "G1", "G2", "Gglobal", "Gmax3"]
    assert set(rst.fine_gait_names(full)) <= set(names)
