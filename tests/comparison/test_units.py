"""Config validation, the matched chain body, period means and the per-gait table."""

import math

import numpy as np
import pytest

from comparison import io as comparison_io
from comparison import reduced, resolved, tables
from comparison.config import ComparisonConfig
from kinematics.body import ibamr_eel_halfwidth
from kinematics.gaits import GAITS
from undulate_shared.validation import ParameterError


def test_config_rejects_unknown_keys_and_bad_values_by_name():
    with pytest.raises(ParameterError, match="resolutionz"):
        ComparisonConfig.from_dict({"resolved": {"resolutionz": [8]}})
    with pytest.raises(ParameterError, match="resolutions"):
        ComparisonConfig.from_dict({"resolved": {"resolutions": [64, 32]}})
    with pytest.raises(ParameterError, match="field_interval"):
        ComparisonConfig.from_dict({"resolved": {"snapshot_time": 5.0, "field_interval": 0.3}})
    with pytest.raises(ParameterError, match="comparison.gaits"):
        ComparisonConfig.from_dict({"gaits": ["G9"]}).gait_names({})
    cc = ComparisonConfig.from_dict({"gaits": ["G0", "Gx"]})
    assert cc.gait_names({"extra_gaits": {"Gx": [1, 1, 1, 1, 1.5]}}) == ["G0", "Gx"]


def test_eel_chain_matches_the_eel_mass_fluid_and_stiffness():
    st = ComparisonConfig().reduced
    p = reduced.eel_chain(st)
    rho, mu = reduced.eel_fluid()
    assert (p.rho_f, p.mu, p.L, p.f, p.drag) == (1.0, pytest.approx(0.785 / 5609), 1.0, 1.0,
                                                   "taylor")
    s = (np.arange(p.N) + 0.5) / p.N
    a = np.maximum(ibamr_eel_halfwidth(s, 1.0), st.min_radius)
    np.testing.assert_allclose(p.a, a)
    # total mass = the 2D eel's (per unit span), rho * sum(2 a h)
    assert p.m.sum() == pytest.approx(rho * np.sum(2 * a) * p.h, rel=1e-12)
    np.testing.assert_allclose(p.EJ, st.EJ, rtol=1e-12)


def test_period_mean_of_sampled_periodic_signals():
    t = np.linspace(0.0, 3.0, 3001)
    assert resolved.period_mean(t, np.sin(2 * np.pi * t) + 0.3, 1.0) == pytest.approx(0.3,
                                                                                      abs=1e-6)
    # a start between samples is interpolated: mean of t over [2.05, 3.05]
    t2 = np.linspace(0.0, 3.05, 62)
    assert resolved.period_mean(t2, t2, 1.0) == pytest.approx(2.55, rel=1e-12)
    assert resolved.per_period_means(t, 2 * t, 1.0) == pytest.approx([1.0, 3.0, 5.0])
    # period ends between samples are interpolated; a run started mid-way (from another
    # run's state) begins with its first whole period
    t3 = np.linspace(0.55, 3.07, 37)
    assert resolved.per_period_means(t3, t3, 1.0) == pytest.approx([1.5, 2.5], rel=1e-12)
    assert resolved.first_full_period(t3, 1.0) == 2 and resolved.first_full_period(t, 1.0) == 1
    # a sequenced run from the first step after t = 7 T (T = 0.5): periods 9 and 10
    t4 = np.concatenate([[3.5 + 2e-4], np.linspace(3.6, 5.0, 15)])
    assert resolved.first_full_period(t4, 0.5) == 9
    assert resolved.first_full_period(np.concatenate([[3.5], t4[1:]]), 0.5) == 8   # at 7 T
    assert len(resolved.per_period_means(t4, t4, 0.5)) == 2
    assert resolved.first_full_period(t[:11], 1.0) is None
    # shorter than a period: the whole run
    assert resolved.period_mean(t[:11], t[:11], 1.0) == pytest.approx(0.005)


def test_velocity_series_is_head_first_positive():
    s = {"t": np.array([0.0, 1.0]), "b0_V": np.array([[-0.2, 0.1], [-0.4, -0.1]])}
    v = resolved.velocity_series(s, L=2.0, f=0.5)
    np.testing.assert_allclose(v["U"], [0.2, 0.4])
    np.testing.assert_allclose(v["V"], [0.1, -0.1])
    np.testing.assert_allclose(v["tf"], [0.0, 0.5])


def test_gait_rows_ratio_and_ranks():
    gaits = {"G0": GAITS["G0"], "G1": GAITS["G1"]}
    alpha = {"G0": {"head": 0.1, "com": 0.2, "momentum-free": 0.3},
             "G1": {"head": 0.2, "com": 0.1, "momentum-free": 0.4}}
    red = {g: {"alpha_run": 0.1, "U_eq24": 0.05, "U_mean": u, "V_mean": 0.0,
               "kappa_error": 0.01} for g, u in (("G0", 0.1), ("G1", 0.3))}
    res = {g: {"U": u, "V": 0.0, "speed": u, "resolution": 64} for g, u in (("G0", 0.4),
                                                                            ("G1", 0.2))}
    st = {g: {"extrapolated": math.nan, "rel_change": 0.01, "error_estimate": 0.02,
              "uncertainty": math.nan, "order": 2.0, "criterion": "two finest changes",
              "converged": True}
          for g in gaits}
    rows = tables.gait_rows(gaits, alpha, red, res, st, "com")
    assert [r["ratio"] for r in rows] == pytest.approx([0.25, 1.5])
    assert [r["rank_alpha"] for r in rows] == [1, 2]  # com frame
    assert [r["rank_reduced"] for r in rows] == [2, 1]
    assert [r["rank_resolved"] for r in rows] == [1, 2]
    rk, claims = tables.ranking_rows(rows, "com")
    by = {(r["score_a"], r["score_b"]): r for r in rk}
    assert by[("alpha_com", "U_resolved")]["kendall_tau"] == pytest.approx(1.0)
    assert by[("alpha_head", "U_resolved")]["kendall_tau"] == pytest.approx(-1.0)
    assert by[("alpha_head", "U_resolved")]["discordant"] == ["G0/G1"]
    c = {r["claim"]: r for r in claims}
    assert c["G1 > G0"]["by_alpha"] is False and c["G1 > G0"]["by_reduced"] is True
    assert c["Gglobal > G2"]["by_resolved"] is None


def test_extra_gait_reaches_the_solver_as_its_five_parameters(monkeypatch, tmp_path):
    import ib_solver.run.simulation as sim
    from comparison.config import ResolvedSettings
    from ib_solver.run.build import build_body
    from ib_solver.run.cases import get_case
    from ib_solver.run.config import DEFAULTS, apply_overrides, merge
    from kinematics.curvature_law import Gait

    g = Gait(1.0, 2.0, 3.0, 4.0, 1.5)
    seen = {}

    def fake_run_case(case, over, outdir, progress=True, **kw):
        cfg = apply_overrides(merge(DEFAULTS, get_case(case)), over["case"])
        seen["body"] = build_body(cfg, 1.0 / 16)
        seen["case"] = cfg["case"]
        seen["frame"] = cfg["frame"]["enabled"]
        seen["upper"] = cfg["domain"]["upper"]
        return {}

    monkeypatch.setattr(sim, "run_case", fake_run_case)
    resolved.run_resolved("Gmine", g, 16, ResolvedSettings(), None, tmp_path, progress=False)
    assert seen["body"].law.gait == g
    assert seen["case"] == "eel2d-Gmine"
    # the following-frame box: the eel2d-frame case with the same gait, named or not
    for name, gait in (("Gmine", g), ("G1", None)):
        resolved.run_resolved(name, gait, 16, ResolvedSettings(box="frame"), None, tmp_path,
                              progress=False)
        assert seen["case"] == f"eel2d-frame-{name}"
        assert seen["frame"] is True and seen["upper"] == [5.0, 2.0]
        want = g if name == "Gmine" else GAITS["G1"]
        assert seen["body"].law.gait == want
    with pytest.raises(ParameterError, match=r"comparison\.resolved\.box"):
        ResolvedSettings(box="moving")


def test_chain_drag_law_is_selectable_and_checked():
    from comparison.config import ReducedSettings
    from comparison.reduced import eel_chain
    from undulate_shared.validation import ParameterError

    assert eel_chain(ReducedSettings()).drag == "taylor"
    assert eel_chain(ReducedSettings(drag="lighthill")).drag == "lighthill"
    with pytest.raises(ParameterError, match="comparison.reduced.drag"):
        ReducedSettings(drag="stokes")


def _conv(table):
    return [{"gait": g, "resolution": k, "U_resolved": u} for g, us in table.items()
            for k, u in us.items()]


def test_relative_speed_study_converges_when_the_error_is_common():
    # speeds off by the same factor (1 - 4/k) on every grid: the ratios are exact
    conv = _conv({"G0": {32: 0.4 * (1 - 4 / 32), 64: 0.4 * (1 - 4 / 64)},
                  "G2": {32: 0.6 * (1 - 4 / 32), 64: 0.6 * (1 - 4 / 64)}})
    rel = tables.relative_studies(conv, 0.01)
    assert rel["G2"]["relative_to"] == "G0"
    assert rel["G2"]["relative_values"] == pytest.approx([1.5, 1.5])
    assert rel["G2"]["relative_converged"] is True
    conv = _conv({"G0": {32: 0.3, 64: 0.4}, "G2": {32: 0.6, 64: 0.6}})
    assert tables.relative_studies(conv, 0.01)["G2"]["relative_converged"] is False


def test_relative_study_of_four_grids_uses_the_least_squares_uncertainty():
    """Speeds whose ratio to G0 is exactly 1.3 - 2/N: the uncertainty is 1.25 times the
    finest ratio's true error (2/128 of 1.3 - 2/128)."""
    N = (32, 48, 64, 128)
    u0 = {n: 0.6 - 5.0 / n for n in N}
    conv = _conv({"G0": u0, "G2": {n: u0[n] * (1.3 - 2.0 / n) for n in N}})
    rel = tables.relative_studies(conv, 0.05)["G2"]
    assert rel["relative_criterion"] == "least-squares uncertainty"
    true_error = (2.0 / 128) / (1.3 - 2.0 / 128)
    assert rel["relative_uncertainty"] == pytest.approx(1.25 * true_error, rel=1e-6)
    assert rel["relative_converged"] is True
    assert tables.relative_studies(conv, 0.01)["G2"]["relative_converged"] is False


def test_claim_on_every_grid():
    conv = _conv({"G2": {32: 0.5, 64: 0.6}, "G1": {32: 0.4, 64: 0.65}})
    rows = [{"gait": g, "alpha_head": a, "alpha_com": a, "alpha_momentum_free": a,
             "alpha_chain_run": a, "U_reduced": a, "U_resolved": u}
            for g, a, u in (("G1", 0.1, 0.65), ("G2", 0.2, 0.6))]
    _, claims = tables.ranking_rows(rows, "head", conv)
    c = {r["claim"]: r for r in claims}
    assert c["G2 > G1"]["by_resolved"] is False
    assert c["G2 > G1"]["by_resolved_every_grid"] is False
    assert c["G1 > G0"]["by_resolved_every_grid"] is None
    conv = _conv({"G2": {32: 0.5, 64: 0.7}, "G1": {32: 0.4, 64: 0.65}})
    _, claims = tables.ranking_rows(rows, "head", conv)
    assert {r["claim"]: r for r in claims}["G2 > G1"]["by_resolved_every_grid"] is True


# The 8-link G0 chain of the smoke settings from rest (16 samples a period, rtol 1e-4): its
# per-period change of U/(L f) is 2.96e-4 after 2 periods (|U| < 1e-3, so the test is
# tol * 1e-3) and 5.93e-4 after 6 (|U| = 0.00237): tol 0.27 lies between the two tests
# (0.296 and 0.251, 8 % either side); it keeps changing by ~1e-4 a period up to 30 periods.
@pytest.mark.parametrize("tol, max_periods, periods_run, settled", [
    (1.0, 14, 2, True),       # settled after the first march: not continued
    (0.27, 14, 6, True),      # not settled after 2 periods: continued by one chunk, settled
    (1e-3, 14, 14, False),    # never settled: continued until one more chunk would pass 14
])
def test_reduced_run_continues_until_the_speed_settles(tol, max_periods, periods_run, settled):
    """Both ways out of settle's march, and not continuing an already settled one: the
    periods run, the flag, the last change against the test, one clock over the pieces."""
    from comparison.config import ReducedSettings

    st = ReducedSettings(N=8, periods=2, max_periods=max_periods, tol=tol,
                         samples_per_period=16, rtol=1e-4, max_kappa_error=10.0)
    r = reduced.run_reduced(GAITS["G0"], st, progress=False)
    assert (r["periods_run"], r["settled"]) == (periods_run, settled)
    test = tol * max(abs(r["U_mean_march"]), 1e-3)   # (U_mean: the periodic orbit's)
    assert (r["settle_change"] <= test) is settled
    if not settled:           # stopped because another chunk would pass max_periods
        assert r["periods_run"] + 4 > max_periods
    n = periods_run * 16 + 1
    assert r["t"].shape == r["U"].shape == (n,)
    np.testing.assert_allclose(np.diff(r["t"]), 1 / 16, rtol=1e-9)   # one clock, no gaps
    assert r["t"][0] == 0.0 and r["t"][-1] == pytest.approx(periods_run)
    # the last period's mean of the series (trapezoidal, 16 intervals) is the march's speed
    mean = np.trapezoid(r["U"][-17:], r["tf"][-17:])
    assert mean == pytest.approx(r["U_mean_march"], rel=0.05)


def test_reduced_settings_refuse_max_periods_below_periods():
    from comparison.config import ReducedSettings

    with pytest.raises(ParameterError, match="comparison.reduced.max_periods"):
        ReducedSettings(periods=10, max_periods=5)


@pytest.mark.parametrize("over,match", [
    ({"sequence_from": 100}, r"sequence_from must be one of the resolutions below the finest, "
                             r"\[64, 96\], got 100"),
    ({"sequence_from": 128}, r"sequence_from must be one of"),
    ({"sequence_from": 96, "sequence_time": 10.0}, r"sequence_time must be in \(0, 10\)"),
    ({"sequence_from": 96, "sequence_time": 0.0}, r"sequence_time must be in \(0, 10\)"),
])
def test_grid_sequencing_settings_are_checked_by_name(over, match):
    from comparison.config import ResolvedSettings

    with pytest.raises(ParameterError, match=match):
        ResolvedSettings(resolutions=(64, 96, 128), t_end=10.0, **over)


def test_grid_sequencing_sets_the_source_state_and_the_starts():
    """The source keeps its state at sequence_time; only the finer runs start from it; the
    figures come from the source, the speeds from every grid."""
    from comparison.config import ResolvedSettings
    from ib_solver.run.config import state_file

    plain = ResolvedSettings(resolutions=(64, 96, 128), t_end=10.0)
    assert plain.sequenced == () and plain.figure_resolution == 128
    st = ResolvedSettings(resolutions=(128, 256, 384, 512), t_end=10.0, sequence_from=256,
                          sequence_time=7.0)
    assert st.sequenced == (384, 512) and st.figure_resolution == 256 and st.finest == 512
    for res in st.resolutions:
        case = resolved.overrides(None, st, res)["case"]
        assert case.get("output.state_times") == ([7.0] if res == 256 else None)
        start = resolved.start_state(st, res, "runs/n256")
        assert start == (None if res <= 256 else
                         __import__("pathlib").Path("runs/n256") / state_file(7.0))
    assert state_file(7.0) == "state_t7.h5" and state_file(7.25) == "state_t7.25.h5"
    # a sequenced run pays for t_end - sequence_time only; the frame box for 10 L^2
    full = resolved.estimate_resources(512, 10.0)
    assert resolved.estimate_resources(512, 3.0)["runtime"] == pytest.approx(
        0.3 * full["runtime"], rel=0.01)
    assert resolved.estimate_resources(512, 10.0, area=10.0)["runtime"] == pytest.approx(
        full["runtime"] * 10 / 32, rel=0.01)
    assert resolved.box_area(ResolvedSettings()) == 32.0                  # 8 L x 4 L
    assert resolved.box_area(ResolvedSettings(box="frame")) == 10.0       # 5 L x 2 L


def test_a_sequenced_resolution_needs_its_source(tmp_path):
    from comparison.pipeline import resolved_target

    cmp = {"resolved": {"resolutions": [8, 12], "t_end": 0.1, "snapshot_time": 0.1,
                        "field_interval": 0.05, "sequence_from": 8, "sequence_time": 0.05}}
    with pytest.raises(ValueError, match="sequence_from=8 run: give its folder"):
        resolved_target(cmp, {}, {}, "G0", 12, None, tmp_path)


def test_a_stopped_resolved_run_resumes_from_its_checkpoint(tmp_path, monkeypatch):
    """comparison.resolved.checkpoint_interval reaches the solver: a run stopped after its
    checkpoint leaves checkpoint.h5 and no summary, and running the same job again resumes
    from it and ends with the same speeds as an uninterrupted run, bit for bit."""
    from comparison.config import ResolvedSettings
    from ib_solver.run.simulation import Simulation

    st = ResolvedSettings(resolutions=(8,), t_end=0.1, snapshot_time=0.1, field_interval=0.05,
                          checkpoint_interval=0.03)
    assert resolved.overrides(None, st, 8)["case"]["output.checkpoint_interval"] == 0.03
    gait = GAITS["G0"]
    full = resolved.run_resolved("G0", gait, 8, st, None, tmp_path / "full", progress=False)

    run = Simulation.run
    monkeypatch.setattr(Simulation, "run", lambda self, progress=True: run(self, progress,
                                                                           max_steps=7))
    assert resolved.run_resolved("G0", gait, 8, st, None, tmp_path / "cut",
                                 progress=False) is None
    assert (tmp_path / "cut" / "checkpoint.h5").exists()
    assert not (tmp_path / "cut" / "summary.json").exists()
    monkeypatch.setattr(Simulation, "run", run)
    again = resolved.run_resolved("G0", gait, 8, st, None, tmp_path / "cut", progress=False)
    assert not (tmp_path / "cut" / "checkpoint.h5").exists()
    assert again["steps"] == full["steps"] > 7
    a, _ = comparison_io.read_diagnostics(tmp_path / "full" / "diagnostics.h5")
    b, _ = comparison_io.read_diagnostics(tmp_path / "cut" / "diagnostics.h5")
    assert a.keys() == b.keys() and len(a["t"]) == full["steps"] + 1
    for k in a:
        assert np.array_equal(a[k], b[k]), k
    assert np.any(a["b0_V"][:, 0] != 0.0)   # the eel has moved


def test_checkpoint_interval_is_checked_by_name():
    from comparison.config import ResolvedSettings

    with pytest.raises(ParameterError, match=r"comparison.resolved.checkpoint_interval must be "
                                             r"in \[0, inf\), got -0.5"):
        ResolvedSettings(checkpoint_interval=-0.5)


def _run(res, U_periods, U=None):
    U = U_periods[-1] if U is None else U
    return {"resolution": res, "h": 1.0 / res, "U": U, "V": 0.0, "speed": U,
            "U_periods": U_periods, "steps": 10}


def test_settle_change_of_the_last_two_periods():
    assert tables.settle_change([0.30, 0.40, 0.50]) == pytest.approx(0.2)
    assert tables.settle_change([0.5, -0.5]) == pytest.approx(2.0)
    for short in ([], [0.4], [0.4, 0.0], [0.4, float("nan")]):
        assert math.isnan(tables.settle_change(short)), short


def test_a_study_with_an_unsettled_run_is_not_converged():
    # speeds exactly 0.6 - 2/N: the grid criterion passes at 5 %
    N = (32, 64, 128)
    good = [_run(n, [0.6 - 2.0 / n, 0.6 - 2.0 / n]) for n in N]
    rows, st = tables.convergence_rows("G", good, 0.05, settle_tol=0.01)
    assert st["grid_converged"] and st["all_settled"] and st["converged"]
    assert [r["settled"] for r in rows] == [True] * 3 and st["unsettled"] == []
    assert all(r["settle_change"] == 0.0 for r in rows)
    # the finest run still gains 2 % in its last period: same speeds, not converged
    u = 0.6 - 2.0 / 128
    rising = good[:2] + [_run(128, [u / 1.02, u])]
    rows, st = tables.convergence_rows("G", rising, 0.05, settle_tol=0.01)
    assert rows[2]["settle_change"] == pytest.approx(1 - 1 / 1.02)
    assert st["grid_converged"] and not st["all_settled"] and not st["converged"]
    assert st["unsettled"] == [128] and st["settle_tol"] == 0.01
    # a looser settling tolerance accepts it; one full period cannot show it
    assert tables.convergence_rows("G", rising, 0.05, settle_tol=0.03)[1]["converged"]
    one = good[:2] + [_run(128, [u])]
    rows, st = tables.convergence_rows("G", one, 0.05)
    assert not rows[2]["settled"] and st["unsettled"] == [128] and not st["converged"]


def test_settle_tol_is_checked_by_name():
    from comparison.config import ResolvedSettings

    for bad in (0.0, 1.0, -0.1):
        with pytest.raises(ParameterError, match=r"comparison.resolved.settle_tol must be in "
                                                 r"\(0, 1\)"):
            ResolvedSettings(settle_tol=bad)


def test_run_key_holds_what_changes_a_run_and_nothing_else():
    from comparison.config import ResolvedSettings

    base = dict(resolutions=(128, 256, 512), t_end=10.0, field_interval=0.5, box="frame",
                sequence_from=256, sequence_time=7.0)
    ib = {"common": {"fluid": {"workers": 1, "cfl": 0.3}}, "eel": {"resolution": 64},
          "cases": {"cylinder-re20": {"resolution": 16}}}
    kin = {"extra_gaits": {"Gx": [1, 2, 3, 4, 1.5]}}

    def key(g="G1", res=512, ib_cfg=ib, kin_cfg=kin, **over):
        return resolved.run_key(ResolvedSettings(**{**base, **over}), ib_cfg, kin_cfg, g, res)

    k = key()
    # the rest of the study and run control leave a run alone
    assert key(resolutions=(256, 512)) == k
    assert key(resolutions=(128, 192, 256, 384, 512, 768)) == k
    assert key(tolerance=0.01, settle_tol=0.001, snapshot_time=2.0, checkpoint_interval=0.1) == k
    assert key(ib_cfg={"common": {"fluid": {"workers": 2, "cfl": 0.3}},
                       "eel": {"resolution": 256, "time": {"t_end": 3.0}}}) == k
    assert key(ib_cfg={"common": {"fluid.cfl": 0.3, "fluid.workers": 2}}) == k  # dotted keys
    assert key(kin_cfg={}) == k                      # a named gait: the extra ones don't matter
    assert key(overrides={"fluid.workers": 2}) == k
    # what changes a run's results changes its key
    assert key(t_end=12.0) != k
    assert key(field_interval=0.25) != k
    assert key(box="lab") != k
    assert key(overrides={"fluid.cfl": 0.1}) != k
    assert key(ib_cfg={"common": {"fluid": {"cfl": 0.2}}}) != k
    assert key(sequence_time=6.0) != k and k["start"] == {"resolution": 256, "time": 7.0}
    assert key(sequence_from=128) != k
    assert key(res=768) != k and key(g="G2") != k
    # the source run keeps its state at sequence_time; a run below it starts from rest
    src = key(res=256)
    assert src["keeps_state_at"] == 7.0 and "start" not in src
    assert key(res=256, sequence_time=6.0) != src
    low = key(res=128)
    assert "start" not in low and "keeps_state_at" not in low
    assert key(res=128, sequence_time=6.0) == low
    # an extra gait's parameters are part of its key
    kx = key(g="Gx")
    assert kx["gait_params"] == [1, 2, 3, 4, 1.5]
    assert key(g="Gx", kin_cfg={"extra_gaits": {"Gx": [1, 2, 3, 4, 1.6]}}) != kx


def test_common_and_eel_solver_overrides_are_layered_key_by_key():
    """``ib_solver.common`` under ``ib_solver.eel``: a nested section in both keeps the keys
    of each (eel's win), in the run's overrides and in its run_key."""
    from comparison.config import ResolvedSettings
    from ib_solver.run.config import layer_overrides

    ib = {"common": {"fluid": {"workers": 2, "cfl": 0.3}, "ib": {"kernel": "IB_4"}},
          "eel": {"fluid": {"cfl": 0.2}}}
    assert layer_overrides(ib["common"], ib["eel"]) == {
        "fluid": {"workers": 2, "cfl": 0.2}, "ib": {"kernel": "IB_4"}}
    assert ib["common"]["fluid"]["cfl"] == 0.3          # the layers are not changed
    over = resolved.overrides(ib, ResolvedSettings(), 64)
    assert over["common"]["fluid"] == {"workers": 2, "cfl": 0.2}
    key = resolved.run_key(ResolvedSettings(), ib, {}, "G0", 64)
    assert key["ib_solver"] == {"fluid.cfl": 0.2, "ib.kernel": "IB_4"}
    # a dotted key is applied after the nested ones: it is the value the run gets
    mixed = {"common": {"fluid.cfl": 0.25}, "eel": {"fluid": {"cfl": 0.2}}}
    assert resolved.run_key(ResolvedSettings(), mixed, {}, "G0", 64)["ib_solver"] == {
        "fluid.cfl": 0.25}
    from ib_solver.run.cases import get_case
    from ib_solver.run.config import DEFAULTS, apply_overrides, merge

    for cfg_in, cfl in ((ib, 0.2), (mixed, 0.25)):
        run = apply_overrides(merge(DEFAULTS, get_case("eel2d")),
                              resolved.overrides(cfg_in, ResolvedSettings(), 64)["common"])
        assert run["fluid"]["cfl"] == cfl


def test_run_key_does_not_depend_on_the_order_of_keys():
    from comparison.config import ResolvedSettings

    a = resolved.run_key(ResolvedSettings(overrides={"fluid.cfl": 0.2, "time.dt_max": 1e-3}),
                         {"common": {"ib": {"kernel": "IB_4"}, "fluid": {"cfl": 0.3}}}, {},
                         "G0", 64)
    b = resolved.run_key(ResolvedSettings(overrides={"time.dt_max": 1e-3, "fluid.cfl": 0.2}),
                         {"common": {"fluid": {"cfl": 0.3}, "ib": {"kernel": "IB_4"}}}, {},
                         "G0", 64)
    assert repr(a) == repr(b)


def test_run_key_keeps_an_end_time_given_in_the_overrides():
    """``comparison.resolved.overrides`` are applied after the comparison's own keys, so a
    ``time.t_end`` there is the run's end time and belongs in its key."""
    from comparison.config import ResolvedSettings

    a = resolved.run_key(ResolvedSettings(overrides={"time.t_end": 3.0}), None, {}, "G0", 64)
    b = resolved.run_key(ResolvedSettings(overrides={"time.t_end": 4.0}), None, {}, "G0", 64)
    assert a != b
    assert resolved.overrides(None, ResolvedSettings(overrides={"time.t_end": 3.0}),
                              64)["case"]["time.t_end"] == 3.0


def test_reduced_run_records_the_periodic_orbit_or_its_fallback():
    """comparison.reduced.periodic: U_mean from the orbit (agreeing with the march to its
    settling error) or, flagged, from the march; the series stays the march's."""
    from comparison.config import ReducedSettings

    kw = dict(N=8, periods=4, max_periods=40, tol=1e-3, samples_per_period=16, rtol=1e-6,
              max_kappa_error=10.0)
    r = reduced.run_reduced(GAITS["G0"], ReducedSettings(**kw, periodic=True), progress=False)
    m = reduced.run_reduced(GAITS["G0"], ReducedSettings(**kw, periodic=False), progress=False)
    assert m["U_method"] == "march" and "periodic_residual" not in m
    np.testing.assert_array_equal(r["U"], m["U"])
    assert r["U_mean_march"] == m["U_mean"]
    assert np.isfinite(r["periodic_residual"]) and np.isfinite(r["max_multiplier"])
    if r["U_method"] == "periodic":
        assert not r["periodic_fallback"] and r["periodic_converged"]
        assert r["U_mean"] == pytest.approx(r["U_mean_march"],
                                            abs=20 * r["settle_change"] + 1e-9)
    else:
        assert r["periodic_fallback"] and r["U_mean"] == r["U_mean_march"]
