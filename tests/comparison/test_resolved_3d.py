"""The 3D eel of the comparison: its settings, the rungs' hierarchies, the run key, the
resampling of a patch hierarchy onto a box (against analytic fields), the 3D tables,
Fig. 10 in 3D from synthetic runs and the off-screen rendering of Fig. 11 in 3D."""

import json

import h5py
import numpy as np
import pytest

from comparison import io as cio
from comparison import pipeline, plots, render3d, resample, resolved, tables
from comparison.config import RUNGS_3D, ComparisonConfig
from undulate_shared.validation import ParameterError


def _r3(**kw):
    return ComparisonConfig.from_dict({"resolved_3d": kw}).resolved_3d


# ---------------------------------------------------------------- settings and the rungs


def test_settings_refuse_bad_rungs_gaits_and_keys_by_name():
    with pytest.raises(ParameterError, match=r"comparison\.resolved_3d\.resolutions\[1\] must be "
                       r"one of the 3D rungs 8, 16, 32, 64, 128.*got 48"):
        _r3(resolutions=[32, 48])
    with pytest.raises(ParameterError, match=r"resolutions must be strictly ascending"):
        _r3(resolutions=[64, 32])
    with pytest.raises(ParameterError, match=r"unknown key\(s\) for comparison\.resolved_3d: "
                       r"resolution;"):
        _r3(resolution=16)                         # the old single-resolution key
    with pytest.raises(ParameterError, match=r"comparison\.resolved_3d\.gaits\[\] must be one "
                       r"of 'G0', 'G1', 'G2', 'Gglobal'; got 'G7'"):
        ComparisonConfig.from_dict({"resolved_3d": {"gaits": ["G0", "G7"]}}).gait_names_3d({})
    with pytest.raises(ParameterError, match=r"comparison\.resolved_3d\.gaits must be distinct"):
        _r3(gaits=["G0", "G0"])
    with pytest.raises(ParameterError, match=r"comparison\.resolved_3d\.field_interval must "
                       r"divide snapshot_time"):
        _r3(field_interval=0.3)
    with pytest.raises(ParameterError, match=r"comparison\.resolved_3d\.snapshot_time"):
        _r3(t_end=4.0)                             # before the default snapshot at 5 s
    with pytest.raises(ParameterError, match=r"comparison\.resolved_3d\.adaptive must be true or "
                       r"false"):
        _r3(adaptive="yes")
    with pytest.raises(ParameterError, match=r"comparison\.resolved_3d\.spacing"):
        _r3(spacing=-0.01)
    cc = ComparisonConfig.from_dict({"resolved_3d": {"gaits": ["G1", "Gx"]}})
    assert cc.gait_names_3d({"extra_gaits": {"Gx": [1, 1, 1, 1, 1.5]}}) == ["G1", "Gx"]
    r3 = _r3()
    assert (r3.gaits, r3.resolutions, r3.adaptive, r3.field_interval, r3.snapshot_time,
            r3.checkpoint_interval, r3.finest) == (("G0",), (32,), True, 1.0, 5.0, 0.25, 32)


@pytest.mark.parametrize("res", sorted(RUNGS_3D))
def test_every_rung_keeps_the_coarsest_level_at_a_quarter_body_length(res):
    """The rung's overrides on the shipped eel3d-amr case, as ib_solver validates them:
    coarsest L/4 (32 x 16 x 4 cells), finest L/res, |omega| > 2f tagged."""
    from ib_solver.run.build import build_domain
    from ib_solver.run.cases import get_case
    from ib_solver.run.config import DEFAULTS, apply_overrides, merge, validate

    over = resolved.overrides_3d({"common": {"fluid": {"workers": 1}}}, _r3(resolutions=[res]),
                                 "G1", res)
    cfg = merge(DEFAULTS, get_case("eel3d-amr"))
    for part in ("common", "case"):
        cfg = apply_overrides(cfg, over[part])
    cfg = validate(cfg)
    dx0 = build_domain(cfg).dx
    assert dx0 == pytest.approx(0.25)
    assert dx0 / np.prod(cfg["_ratios"]) == pytest.approx(1.0 / res)
    assert cfg["amr"]["vorticity_thresholds"] == [2.0] * (cfg["amr"]["levels"] - 1)
    assert cfg["body"]["gait"] == "G1" and cfg["time"]["t_end"] == 6.0
    assert cfg["output"]["checkpoint_interval"] == 0.25


def test_uniform_runs_have_no_hierarchy_and_the_run_key_ignores_run_control():
    over = resolved.overrides_3d(None, _r3(adaptive=False, resolutions=[8]), "G0", 8)
    assert not any(k.startswith("amr.") for k in over["case"])
    assert resolved.case_name_3d(_r3(adaptive=False)) == "eel3d"
    ib = {"common": {"fluid": {"workers": 1, "cfl": 0.2}}}
    key = resolved.run_key_3d(_r3(), ib, {}, "G0", 32)
    same = [resolved.run_key_3d(_r3(checkpoint_interval=0.5, threshold=2.0, spacing=0.01,
                                    snapshot_time=4.0, resolutions=[32, 64], gaits=["G0", "G1"]),
                                ib, {}, "G0", 32),
            resolved.run_key_3d(_r3(), {"common": {"fluid": {"workers": 2, "cfl": 0.2}}}, {},
                                "G0", 32)]
    assert all(k == key for k in same)
    assert key["ib_solver"] == {"fluid.cfl": 0.2}
    for other in (resolved.run_key_3d(_r3(t_end=8.0), ib, {}, "G0", 32),
                  resolved.run_key_3d(_r3(adaptive=False), ib, {}, "G0", 32),
                  resolved.run_key_3d(_r3(), ib, {}, "G1", 32),
                  resolved.run_key_3d(_r3(overrides={"fluid.cfl": 0.1}), ib, {}, "G0", 32)):
        assert other != key
    extra = resolved.run_key_3d(_r3(), ib, {"extra_gaits": {"Gx": [1, 1, 1, 1, 1.5]}}, "Gx", 32)
    assert extra["gait_params"] == [1, 1, 1, 1, 1.5]


def test_cost_estimate_follows_the_measured_runs():
    est = resolved.estimate_resources_3d
    # measured: L/32 G0 to t = 6/f ~2 CPU-min; with the margin of 3 the request is minutes
    assert 10 <= est(32, 6.0)["runtime"] <= 30
    assert 60 <= est(64, 8.0)["runtime"] <= 6 * 60        # ~0.5 CPU-s a step, ~2900 steps
    big = est(128, 8.0)       # within the profile's 48 h and 32 GB for cmp_eel3d
    assert 8 * 60 <= big["runtime"] <= 48 * 60 and 4000 < big["mem_mb"] < 32000
    assert est(64, 8.0)["runtime"] > est(64, 4.0)["runtime"]
    assert est(8, 1.0)["mem_mb"] < est(32, 1.0)["mem_mb"] < est(128, 1.0)["mem_mb"]


def test_a_stopped_3d_run_resumes_from_its_checkpoint(tmp_path, monkeypatch):
    """The smallest adaptive rung (L/8 over L/4) for a few steps: a run stopped after a
    checkpoint leaves checkpoint.h5 and no summary; the same call again resumes from it and
    ends where an uninterrupted run ends, bit for bit, its field series too."""
    from ib_solver.run.simulation import Simulation
    from kinematics.gaits import GAITS

    st = _r3(resolutions=[8], t_end=0.04, snapshot_time=0.04, field_interval=0.02,
             checkpoint_interval=0.01)
    full = resolved.run_resolved_3d("G1", GAITS["G1"], 8, st, None, tmp_path / "full",
                                    progress=False)
    assert full["levels"] == 2 and full["finest_h"] == 1 / 8
    run = Simulation.run
    monkeypatch.setattr(Simulation, "run", lambda self, progress=True: run(self, progress,
                                                                           max_steps=2))
    assert resolved.run_resolved_3d("G1", GAITS["G1"], 8, st, None, tmp_path / "cut",
                                    progress=False) is None
    assert (tmp_path / "cut" / "checkpoint.h5").exists()
    assert not (tmp_path / "cut" / "summary.json").exists()
    monkeypatch.setattr(Simulation, "run", run)
    again = resolved.run_resolved_3d("G1", GAITS["G1"], 8, st, None, tmp_path / "cut",
                                     progress=False)
    assert not (tmp_path / "cut" / "checkpoint.h5").exists()
    assert again["steps"] == full["steps"] > 2
    a, _ = cio.read_diagnostics(tmp_path / "full" / "diagnostics.h5")
    b, _ = cio.read_diagnostics(tmp_path / "cut" / "diagnostics.h5")
    assert all(np.array_equal(a[k], b[k]) for k in a)
    fa, fb = (cio.read_hierarchy_frame(tmp_path / d / "fields.vtkhdf", ["vorticity"], 0.04,
                                       0.01) for d in ("full", "cut"))
    assert fa["time"] == fb["time"] and len(fa["levels"]) == 2
    for la, lb in zip(fa["levels"], fb["levels"], strict=True):
        for pa, pb in zip(la["patches"], lb["patches"], strict=True):
            assert np.array_equal(pa["vorticity"], pb["vorticity"])
    for t in (0.0, fa["time"]):       # the body points of frames before and after the stop
        assert np.array_equal(cio.read_points_frame(tmp_path / "full" / "points.vtkhdf", t),
                              cio.read_points_frame(tmp_path / "cut" / "points.vtkhdf", t))


# ---------------------------------------------------------------- resampling


def _linear(x, y, z):
    return 1.0 + 2.0 * x - 3.0 * y + 0.5 * z


def _centres(origin, h, lo, hi):
    return [origin[a] + h * (np.arange(lo[a], hi[a] + 1) + 0.5) for a in range(3)]


def _patch(origin, h, lo, hi, fn):
    X, Y, Z = np.meshgrid(*_centres(origin, h, lo, hi), indexing="ij")
    vel = np.stack([fn(X, Y, Z), -fn(X, Y, Z), 2 * X + 0 * Y], axis=-1)
    return (tuple(lo), tuple(hi), {"q": fn(X, Y, Z), "velocity": vel})


ORIGIN = (0.5, -1.0, 0.0)
FINE = [((4, 2, 2), (9, 5, 5)), ((10, 2, 2), (11, 3, 3))]   # level-1 boxes (ratio 2)


def _two_level_file(path, fn_coarse, fn_fine):
    """A two-level OverlappingAMR series (AMRSeriesWriter): level 0 8 x 4 x 4 cells of 0.25 m,
    level 1 (ratio 2) the two boxes ``FINE``; two steps, the second at t = 1."""
    from ib_solver.run.vtkhdf import AMRSeriesWriter

    w = AMRSeriesWriter(path, ORIGIN, 0.25, [2], {"q": 1, "velocity": 3}, 3)
    for t in (0.0, 1.0):
        w.append(t, [[_patch(ORIGIN, 0.25, (0, 0, 0), (7, 3, 3), fn_coarse)],
                     [_patch(ORIGIN, 0.125, lo, hi, fn_fine) for lo, hi in FINE]])
    w.close()
    return path


def test_reading_a_hierarchy_gives_back_the_patches_written(tmp_path):
    path = _two_level_file(tmp_path / "amr.vtkhdf", _linear, lambda x, y, z: _linear(x, y, z)
                           + 10.0)
    fr = cio.read_hierarchy_frame(path, ["q", "velocity"], 1.0)
    assert fr["time"] == 1.0 and np.allclose(fr["origin"], ORIGIN)
    assert [lev["spacing"] for lev in fr["levels"]] == [0.25, 0.125]
    for p, (lo, hi) in zip(fr["levels"][1]["patches"], FINE, strict=True):
        want = _patch(ORIGIN, 0.125, lo, hi, lambda x, y, z: _linear(x, y, z) + 10.0)[2]
        assert tuple(p["lo"]) == lo and tuple(p["hi"]) == hi
        np.testing.assert_array_equal(p["q"], want["q"])
        np.testing.assert_array_equal(p["velocity"], want["velocity"])
    with pytest.raises(ValueError, match="no frame at t = 0.5"):
        cio.read_hierarchy_frame(path, ["q"], 0.5)


def test_composite_sample_reproduces_a_linear_field_and_takes_the_finest_level(tmp_path):
    # a linear field is reproduced exactly on both levels, up to the patches' edges
    path = _two_level_file(tmp_path / "lin.vtkhdf", _linear, _linear)
    fr = cio.read_hierarchy_frame(path, ["q", "velocity"], 0.0)
    axes = [np.linspace(ORIGIN[0] + 0.01, ORIGIN[0] + 1.99, 23),
            np.linspace(ORIGIN[1] + 0.01, ORIGIN[1] + 0.99, 11), np.linspace(0.01, 0.99, 9)]
    s = resample.composite_sample(fr, axes, ["q", "velocity"])
    X, Y, Z = np.meshgrid(*axes, indexing="ij")
    np.testing.assert_allclose(s["q"], _linear(X, Y, Z), rtol=0, atol=1e-12)
    np.testing.assert_allclose(s["velocity"][..., 2], 2 * X, rtol=0, atol=1e-12)
    # the level of each sample: the fine boxes' regions, nothing else
    inside = np.zeros(X.shape, bool)
    for lo, hi in FINE:
        a = [ORIGIN[k] + 0.125 * np.array([lo[k], hi[k] + 1]) for k in range(3)]
        inside |= ((X >= a[0][0]) & (X < a[0][1]) & (Y >= a[1][0]) & (Y < a[1][1])
                   & (Z >= a[2][0]) & (Z < a[2][1]))
    assert inside.any() and (~inside).any()
    np.testing.assert_array_equal(s["level"], np.where(inside, 1, 0))
    # finer data win where they exist: a fine level offset by 10 shows exactly there
    fr2 = cio.read_hierarchy_frame(_two_level_file(tmp_path / "off.vtkhdf", _linear,
                                                   lambda x, y, z: _linear(x, y, z) + 10.0),
                                   ["q"], 0.0)
    s2 = resample.composite_sample(fr2, axes, ["q"])
    np.testing.assert_allclose(s2["q"] - _linear(X, Y, Z), np.where(inside, 10.0, 0.0),
                               atol=1e-12)
    # outside the domain: NaN, level -1
    out = resample.composite_sample(fr, [np.array([ORIGIN[0] - 0.1]), axes[1], axes[2]], ["q"])
    assert np.all(np.isnan(out["q"])) and np.all(out["level"] == -1)


def test_composite_sample_converges_on_a_smooth_field(tmp_path):
    """A smooth non-linear field: the trilinear samples are second order in the spacing."""
    def smooth(x, y, z):
        return np.sin(2 * x) * np.cos(3 * y) + z**2

    errs = []
    for h0 in (0.25, 0.125):
        from ib_solver.run.vtkhdf import AMRSeriesWriter

        n = [int(round(2 / h0)), int(round(1 / h0)), int(round(1 / h0))]
        path = tmp_path / f"s{h0}.vtkhdf"
        w = AMRSeriesWriter(path, ORIGIN, h0, [2], {"q": 1, "velocity": 3}, 3)
        w.append(0.0, [[_patch(ORIGIN, h0, (0, 0, 0), tuple(m - 1 for m in n), smooth)]])
        w.close()
        fr = cio.read_hierarchy_frame(path, ["q"], 0.0)
        axes = [np.linspace(ORIGIN[0] + 0.2, ORIGIN[0] + 1.8, 17),
                np.linspace(ORIGIN[1] + 0.2, ORIGIN[1] + 0.8, 7), np.linspace(0.2, 0.8, 7)]
        s = resample.composite_sample(fr, axes, ["q"])
        errs.append(np.max(np.abs(s["q"] - smooth(*np.meshgrid(*axes, indexing="ij")))))
    assert errs[1] < errs[0] / 3.0           # ~4 for second order


def test_uniform_series_reads_as_one_level(tmp_path):
    from ib_solver.run.vtkhdf import FieldSeriesWriter

    h, n = 0.25, (8, 4, 4)
    centre0 = [ORIGIN[a] + h / 2 for a in range(3)]
    w = FieldSeriesWriter(tmp_path / "u.vtkhdf", centre0, [h] * 3, n, {"q": 1, "velocity": 3})
    p = _patch(ORIGIN, h, (0, 0, 0), tuple(m - 1 for m in n), _linear)
    w.append(2.0, p[2])
    w.close()
    fr = cio.read_hierarchy_frame(tmp_path / "u.vtkhdf", ["q", "velocity"], 2.0)
    assert len(fr["levels"]) == 1 and np.allclose(fr["origin"], ORIGIN)
    np.testing.assert_array_equal(fr["levels"][0]["patches"][0]["velocity"], p[2]["velocity"])
    axes = resample.sample_box(fr, "q", 1e9)          # nothing reaches the level: the domain
    assert [a.size for a in axes] == list(n)
    s = resample.composite_sample(fr, axes, ["q"])
    np.testing.assert_allclose(s["q"], p[2]["q"], atol=1e-12)


def test_sample_box_bounds_the_body_and_the_strong_cells(tmp_path):
    fr = cio.read_hierarchy_frame(_two_level_file(tmp_path / "b.vtkhdf", _linear, _linear),
                                  ["q"], 0.0)
    pts = np.array([[1.0, -0.6, 0.5], [1.2, -0.5, 0.5]])
    axes = resample.sample_box(fr, "q", 1e9, pts, pad=0.1)     # the body only
    h = 0.125                                                   # the finest level's
    assert np.allclose(np.diff(axes[0]), h)
    assert axes[0][0] <= 0.9 + h and axes[0][-1] >= 1.3 - h
    assert axes[1][0] <= -0.7 + h and axes[1][-1] >= -0.4 - h
    # centres of the finest lattice, anchored at the domain's corner
    assert np.allclose((axes[0] - ORIGIN[0]) / h - 0.5, np.round((axes[0] - ORIGIN[0]) / h - 0.5))
    big = resample.sample_box(fr, "q", 4.5, pts, pad=0.0, spacing=0.05)   # q >= 4.5: large x
    assert big[0][-1] > 2.0 and np.allclose(np.diff(big[0]), 0.05)


# ---------------------------------------------------------------- tables and Fig. 10 (3D)


def _fake_run(d, res, U, t_end=3.0, gait="G0"):
    """A run folder with diagnostics (COM velocity -U(1 + 0.1 sin 2 pi t) along x) and a
    summary, as ib_solver writes them."""
    from ib_solver.run.io import write_diagnostics

    t = np.linspace(0.0, t_end, 301)
    V = np.stack([-U * (1 + 0.1 * np.sin(2 * np.pi * t)), 0.02 * np.cos(2 * np.pi * t),
                  0 * t], axis=1)
    summ = {"resolution": res, "h": 1.0 / res, "steps": 300, "levels": 3,
            "cells": 1000 * res, "cells_per_level": [2048, 10 * res, 20 * res],
            "grid": [8 * res, 4 * res, res], "t_end": t_end, "U_over_Uw": U,
            "velocity_final": list(V[-1])}
    d.mkdir(parents=True)
    write_diagnostics(d / "diagnostics.h5", {"t": t, "b0_V": V}, summ, {"case": "eel3d-amr"})
    (d / "summary.json").write_text(json.dumps(summ))
    return d


def test_3d_tables_use_the_2d_study_measures(tmp_path):
    dirs = {g: {r: _fake_run(tmp_path / g / f"n{r}", r, u) for r, u in us.items()}
            for g, us in {"G0": {32: 0.30, 64: 0.36}, "G1": {32: 0.40, 64: 0.33}}.items()}
    cc = ComparisonConfig.from_dict({"resolved_3d": {"gaits": ["G0", "G1"],
                                                     "resolutions": [32, 64]}})
    s3 = pipeline.study_3d(cc, dirs, 1.0, 1.0)
    conv = {(r["gait"], r["resolution"]): r for r in s3["conv"]}
    assert conv[("G0", 64)]["U_resolved"] == pytest.approx(0.36, rel=1e-6)
    assert conv[("G0", 64)]["settled"] and len(conv[("G0", 64)]["U_periods"]) == 3
    assert conv[("G0", 32)]["levels"] == 3 and conv[("G0", 32)]["cells"] == 32000
    st = {s["gait"]: s for s in s3["study"]}
    # the error estimate from the two finest rungs: first order, r = 2
    assert st["G0"]["error_estimate"] == pytest.approx(abs(0.36 - 0.30) / 0.36, rel=1e-5)
    assert st["G1"]["relative_to"] == "G0"
    rank = tables.rung_ranking_rows(s3["conv"], {"G0": {"head": 0.1}, "G1": {"head": 0.2}},
                                    "head", {"G0": 0.4, "G1": 0.5})
    assert [r["resolution"] for r in rank] == [32, 64]
    assert rank[0]["order_resolved"] == ["G1", "G0"] and rank[0]["same_order_alpha"]
    assert rank[1]["order_resolved"] == ["G0", "G1"] and rank[1]["discordant_2d"] == ["G0/G1"]
    assert rank[1]["kendall_tau_alpha"] == pytest.approx(-1.0)
    assert [r["resolution"] for r in s3["runs"]] == [32, 64, 32, 64] and s3["runs"][0]["finite"]


def test_fig10_3d_draws_the_2d_run_thin_and_writes_described_data(tmp_path):
    d3 = {"G0": _fake_run(tmp_path / "3d" / "G0", 64, 0.3),
          "G2": _fake_run(tmp_path / "3d" / "G2", 64, 0.5)}
    d2 = {"G2": _fake_run(tmp_path / "2d" / "G2", 128, 0.6, t_end=5.0)}
    cfg = {"kinematics": {}, "comparison": {"gaits": ["G2"], "resolved": {
        "resolutions": [128]}, "resolved_3d": {"gaits": ["G0", "G2"], "resolutions": [64]}}}
    out = {k: tmp_path / f"fig10_3d.{k}" for k in ("png", "pdf", "h5")}
    pipeline.fig10_3d_target(cfg, d3, d2, out["png"], out["pdf"], out["h5"])
    assert out["png"].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with h5py.File(out["h5"], "r") as f:
        assert set(f) == {"resolved_3d_G0", "resolved_3d_G2", "resolved_2d_G2"}
        for g in f.values():
            for ds in g.values():
                assert ds.attrs["units"] == "1" and ds.attrs["description"]
        np.testing.assert_allclose(f["resolved_3d_G2/U"][()][0], 0.5)
        assert f.attrs["resolution_3d"] == 64 and f.attrs["resolution_2d"] == 128
    s = {"tf": np.linspace(0, 3, 50), "U": np.full(50, 0.3), "V": np.zeros(50)}
    fig = plots.fig10_3d({"G0": s, "G2": s}, {"G2": {**s, "tf": np.linspace(0, 5, 50)}},
                         "3D eel (adaptive, finest L/64, coarsest L/4)", "2D eel (128 cells per L)")
    ax = fig.axes[0]
    widths = sorted({ln.get_linewidth() for ln in ax.get_lines()})
    assert widths == [0.7, 1.8]                               # 2D thin, 3D thick
    assert ax.get_xlim()[1] == pytest.approx(3.0)             # the 3D runs' span
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert labels == ["G0", "G2", "3D eel (adaptive, finest L/64, coarsest L/4)",
                      "2D eel (128 cells per L)"]


# ---------------------------------------------------------------- Fig. 11 (3D) rendering


def test_a_failed_test_render_is_a_clear_error(monkeypatch):
    monkeypatch.setattr(render3d, "_STATUS", None)
    monkeypatch.setattr(render3d, "_probe", lambda extra, timeout: (
        False, "a test render was killed by signal 11 (the OpenGL driver crashed)"))
    with pytest.raises(RuntimeError, match=r"does not work on this machine \(.*signal 11.*\)\. "
                       r"It needs VTK with an off-screen OpenGL context"):
        render3d.require_offscreen()


def test_rendering_an_analytic_vortex_ring_gives_a_picture():
    ok, why = render3d.offscreen_status()
    if not ok:
        pytest.skip(f"no off-screen rendering here: {why}")
    h = 0.05
    axes = [np.arange(-1, 1, h) + h / 2, np.arange(-0.6, 0.6, h) + h / 2,
            np.arange(-0.6, 0.6, h) + h / 2]
    X, Y, Z = np.meshgrid(*axes, indexing="ij")
    ring = 8.0 * np.exp(-((np.hypot(Y, Z) - 0.35) ** 2 + X**2) / 0.02)   # |omega|/f, a ring
    surf = render3d.isosurface(axes, ring, Y, 4.0)
    assert surf.n_points > 100
    assert np.all(np.abs(surf["colour"]) <= 0.6)
    assert render3d.isosurface(axes, ring, Y, 20.0).n_points == 0
    pts = np.array([[-0.5, 0.0, 0.0], [-0.4, 0.0, 0.0], [-0.3, 0.0, 0.0]])
    bounds = (-1, 1, -0.6, 0.6, -0.6, 0.6)
    img = render3d.render_panel(surf, pts, bounds, 0.5, window_size=(240, 160))
    assert img.shape == (160, 240, 3)
    white = np.all(img > 245, axis=-1)
    assert 0.02 < 1 - white.mean() < 0.9                    # something drawn, not all of it
    red, blue = img[..., 0].astype(int) - img[..., 2], img[..., 2].astype(int) - img[..., 0]
    assert (red > 60).any() and (blue > 60).any()            # both signs of the colouring
    fig = plots.fig11_3d({"G0": {"image": img, "time": 5.0004},
                          "G1": {"image": img, "time": 5.0, "empty": True}}, 4.0, 0.5,
                         "transverse velocity v / (L f)")
    titles = [a.get_title() for a in fig.axes if a.get_title()]
    assert titles == ["G0: t f = 5.00", "G1: t f = 5.00 (no |ω|/f ≥ 4)"]
    assert "|ω|/f = 4" in fig._suptitle.get_text()
