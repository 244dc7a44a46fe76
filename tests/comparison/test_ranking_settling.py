"""The gait-ranking study's resolved runs go on until they settle (``ranking.extend_periods``,
``ranking.max_t_end``): the control logic against a stand-in solver (settled at once, after
k extensions, never; killed mid-extension and resumed; called again with other settings),
the settings' messages, and the real solver on a 16-cells-per-L grid (extension from the end
state, a kill mid-extension, a finished run of the same configuration reused)."""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest

from comparison import ranking_runs as rr
from comparison.ranking_config import RankingSettings
from undulate_shared.validation import ParameterError


# ------------------------------------------------------------------ a stand-in solver
class FakeSolver:
    """Stands for ``python -m ib_solver run ... --out OUT --restart --json`` as the driver
    uses it: resumes from ``OUT/checkpoint.h5`` (here a JSON file with the time) or starts
    from rest, steps to ``time.t_end`` writing a checkpoint every
    ``output.checkpoint_interval``, and at the end writes ``summary.json`` and
    ``final_state.h5`` and removes the checkpoint.  The mean speed of full period ``n``
    (f = 1) is ``speeds(n)``.  ``kill_at``: stop (exit -9, as a killed process) after the
    checkpoint at that time.  Records each call's start and end time and the time stepped."""

    def __init__(self, speeds, kill_at=None):
        self.speeds, self.kill_at = speeds, kill_at
        self.calls: list[tuple[float, float]] = []
        self.stepped = 0.0

    def __call__(self, cmd, outdir, log_path, cwd):
        sets = dict(cmd[i + 1].split("=", 1) for i, a in enumerate(cmd) if a == "--set")
        assert "--restart" in cmd and sets["output.final_state"] == "true"
        t_end, dck = float(sets["time.t_end"]), float(sets["output.checkpoint_interval"])
        out = Path(outdir)
        ck = out / "checkpoint.h5"
        t = json.loads(ck.read_text())["t"] if ck.exists() else 0.0
        self.calls.append((t, t_end))
        while t < t_end - 1e-12:
            t1 = min(t_end, (math.floor(t / dck + 1e-9) + 1) * dck)
            self.stepped += t1 - t
            t = t1
            if t < t_end - 1e-12:
                ck.write_text(json.dumps({"t": t}))
                if self.kill_at is not None and t >= self.kill_at - 1e-12:
                    self.kill_at = None
                    return -9
        per = [self.speeds(n) for n in range(1, int(math.floor(t + 1e-9)) + 1)]
        (out / "summary.json").write_text(json.dumps(
            {"t_end": t, "U_over_Uw": per[-1] if per else None, "U_over_Uw_periods": per}))
        (out / "final_state.h5").write_text(json.dumps({"t": t}))
        ck.unlink(missing_ok=True)
        return 0


def _opt(tmp_path):
    """An optimisation results file (written once: a newer one stops a run's reuse)."""
    p = tmp_path / "optimise.json"
    if not p.exists():
        tmp_path.mkdir(parents=True, exist_ok=True)
        p.write_text(json.dumps({"named_gaits": {}, "global": {"local_maxima": []}}))
    return p


def _cfg(**ranking):
    base = {"n_sample": 0, "local_maxima": [], "gaits": ["G0"], "resolution": 16,
            "fine_resolution": 32, "checkpoint_interval": 0.5}
    return {"ranking": {**base, **ranking}}


def _run(tmp_path, cfg, runner, name="G0"):
    d = tmp_path / "resolved" / name / "n16"
    return rr.run_resolved_gait(cfg, name, 16, str(_opt(tmp_path)), d, d / "summary.json",
                                 tmp_path / "run.log", runner=runner), d


def _ramp(m):
    """Speeds growing to ``m / 10`` at period ``m`` and constant after: settled once two
    full periods past ``m - 1`` are in (``floor(t) >= m + 1``)."""
    return lambda n: min(n, m) / 10.0


# ------------------------------------------------------------------ the control logic
@pytest.mark.parametrize("m, k", [(2, 0), (4, 1), (7, 2), (9, 3)])
def test_settles_after_k_extensions(tmp_path, m, k):
    """t_end 4, 2 periods at a time: settled at t = 4 + 2 k, k = ceil((m + 1 - 4) / 2)."""
    assert k == max(0, math.ceil((m + 1 - 4) / 2))
    fake = FakeSolver(_ramp(m))
    s, d = _run(tmp_path, _cfg(t_end=4.0, extend_periods=2, max_t_end=40.0), fake)
    t = 4.0 + 2 * k
    assert s["settled"] is True and s["extensions"] == k and s["t_reached"] == t
    assert s["settling"]["stopped"] == "settled"
    assert s["settling"]["segments"] == [4.0 + 2 * i for i in range(k + 1)]
    # each extension continues the last one's end state: no restart from rest, no step twice
    assert fake.calls == [(0.0, 4.0)] + [(4.0 + 2 * i, 6.0 + 2 * i) for i in range(k)]
    assert fake.stepped == pytest.approx(t)
    on_disk = json.loads((d / "summary.json").read_text())
    assert on_disk["extensions"] == k and on_disk["U_over_Uw"] == pytest.approx(m / 10.0)
    assert rr.resolved_speed(on_disk, 0.01)["settled"] is True
    lines = (tmp_path / "run.log").read_text().splitlines()
    assert sum("extension" in ln and "not settled" in ln for ln in lines) == k
    assert not (d / "checkpoint.h5").exists() and (d / "final_state.h5").exists()


def test_never_settles_stops_at_max_t_end(tmp_path):
    fake = FakeSolver(lambda n: n / 10.0)       # 10 % and more a period, forever
    s, _ = _run(tmp_path, _cfg(t_end=4.0, extend_periods=4, max_t_end=10.0), fake)
    assert s["settled"] is False and s["t_reached"] == 10.0 and s["extensions"] == 2
    assert s["settling"]["stopped"] == "max_t_end"
    assert fake.calls == [(0.0, 4.0), (4.0, 8.0), (8.0, 10.0)]   # the last one cut at 10
    log = (tmp_path / "run.log").read_text()
    assert "extension 1, 4 period(s) to t = 8 s (max_t_end 10 s)" in log
    assert "extension 2, 4 period(s) to t = 10 s" in log
    assert "0.3, 0.4 L f differ by 25 % > settle_tol 1 %" in log    # relative to the last


def test_without_max_t_end_no_extension(tmp_path):
    fake = FakeSolver(lambda n: n / 10.0)
    s, _ = _run(tmp_path, _cfg(t_end=4.0), fake)
    assert fake.calls == [(0.0, 4.0)] and s["extensions"] == 0 and s["settled"] is False
    assert s["settling"]["stopped"] == "t_end" and s["settling"]["max_t_end"] == 4.0
    # a run shorter than a period is never "settled" and is not extended either
    fake = FakeSolver(lambda n: 0.3)
    s, _ = _run(tmp_path / "short", _cfg(t_end=0.5, checkpoint_interval=0.25), fake)
    assert fake.calls == [(0.0, 0.5)] and s["U_over_Uw_periods"] == []


@pytest.mark.parametrize("kill_at", [4.5, 5.5, 6.5])
def test_killed_mid_extension_resumes_to_the_same_answer(tmp_path, kill_at):
    cfg = _cfg(t_end=4.0, extend_periods=2, max_t_end=40.0)
    ref = FakeSolver(_ramp(7))
    s_ref, _ = _run(tmp_path / "ref", cfg, ref)
    killed = FakeSolver(_ramp(7), kill_at=kill_at)
    with pytest.raises(RuntimeError, match="exit -9"):
        _run(tmp_path / "cut", cfg, killed)
    d = tmp_path / "cut" / "resolved" / "G0" / "n16"
    assert not (d / "summary.json").exists()       # nothing looks finished
    prog = json.loads((d / rr.PROGRESS_FILE).read_text())
    assert prog["segments"][-1]["done"] is False
    resumed = FakeSolver(_ramp(7))
    s, _ = _run(tmp_path / "cut", cfg, resumed)
    assert resumed.calls[0] == (kill_at, math.ceil(kill_at / 2 + 1e-9) * 2.0)  # from the checkpoint
    assert killed.stepped + resumed.stepped == pytest.approx(ref.stepped)        # nothing redone
    assert s == s_ref


def test_killed_after_the_solver_finished_resumes(tmp_path):
    """Killed between the solver's exit and the progress record: the segment's end state is
    resumed (zero steps) and gives the same summary."""
    cfg = _cfg(t_end=4.0, extend_periods=2, max_t_end=40.0)
    s_ref, _ = _run(tmp_path / "ref", cfg, FakeSolver(_ramp(5)))
    inner = FakeSolver(_ramp(5))

    def runner(cmd, outdir, log_path, cwd):
        rc = inner(cmd, outdir, log_path, cwd)
        if len(inner.calls) == 2:          # the first extension finished, then the kill
            raise KeyboardInterrupt
        return rc

    with pytest.raises(KeyboardInterrupt):
        _run(tmp_path / "cut", cfg, runner)
    again = FakeSolver(_ramp(5))
    s, _ = _run(tmp_path / "cut", cfg, again)
    assert again.calls[0] == (6.0, 6.0) and again.stepped == 0.0
    assert s == s_ref


def test_other_settings_continue_or_rewrite_never_from_rest(tmp_path):
    # unsettled at max_t_end 8; raising it to 12 continues from t = 8
    cfg = _cfg(t_end=4.0, extend_periods=2, max_t_end=8.0)
    s, d = _run(tmp_path, cfg, FakeSolver(_ramp(9)))
    assert s["settled"] is False and s["t_reached"] == 8.0
    more = FakeSolver(_ramp(9))
    s, _ = _run(tmp_path, _cfg(t_end=4.0, extend_periods=2, max_t_end=12.0), more)
    assert more.calls == [(8.0, 10.0)] and s["settled"] is True and s["t_reached"] == 10.0
    assert s["extensions"] == 3 and s["settling"]["segments"] == [4.0, 6.0, 8.0, 10.0]
    # settled: other extension settings, a lowered max_t_end or t_end rewrite the summary only
    for over in ({"extend_periods": 3}, {"max_t_end": 40.0}, {"t_end": 2.0, "max_t_end": 9.0},
                 {"checkpoint_interval": 0.25}):
        none = FakeSolver(_ramp(9))
        s2, _ = _run(tmp_path, _cfg(**{"t_end": 4.0, "extend_periods": 2,
                                       "max_t_end": 12.0, **over}), none)
        assert none.calls == [] and s2["t_reached"] == 10.0 and s2["settled"] is True, over
    # a raised t_end: on to it
    up = FakeSolver(_ramp(9))
    s3, _ = _run(tmp_path, _cfg(t_end=11.0, extend_periods=2, max_t_end=12.0), up)
    assert up.calls == [(10.0, 11.0)] and s3["t_reached"] == 11.0
    assert "continuing to t_end = 11 s" in (tmp_path / "run.log").read_text()


def test_tighter_settle_tol_continues(tmp_path):
    speeds = lambda n: 1.0 - 0.5**n    # noqa: E731   relative change ~ 2^-n
    s, _ = _run(tmp_path, _cfg(t_end=4.0, extend_periods=2, max_t_end=40.0,
                               settle_tol=0.05), FakeSolver(speeds))
    assert s["t_reached"] == 6.0 and s["settled"] is True
    more = FakeSolver(speeds)
    s, _ = _run(tmp_path, _cfg(t_end=4.0, extend_periods=2, max_t_end=40.0,
                               settle_tol=0.005), more)
    assert more.calls[0] == (6.0, 8.0) and s["t_reached"] == 8.0 and s["settled"] is True


def test_another_runs_state_is_removed_and_lost_state_runs_from_rest(tmp_path):
    cfg = _cfg(t_end=4.0, extend_periods=2, max_t_end=6.0)
    s, d = _run(tmp_path, cfg, FakeSolver(_ramp(9)))
    assert s["t_reached"] == 6.0 and s["settled"] is False
    # the record of another run (here: other gait parameters) -> its state removed, from rest
    prog = json.loads((d / rr.PROGRESS_FILE).read_text())
    prog["identity"]["gait"][0] += 1.0
    (d / rr.PROGRESS_FILE).write_text(json.dumps(prog))
    again = FakeSolver(_ramp(9))
    s2, _ = _run(tmp_path, cfg, again)
    assert again.calls == [(0.0, 4.0), (4.0, 6.0)] and s2 == s
    assert "held the state of another run" in (tmp_path / "run.log").read_text()
    # an end state without its record (removed by hand): not resumed, from rest
    (d / rr.PROGRESS_FILE).unlink()
    norec = FakeSolver(_ramp(9))
    assert _run(tmp_path, cfg, norec)[0] == s and norec.calls == [(0.0, 4.0), (4.0, 6.0)]
    assert "an end state of no recorded run, removed" in (tmp_path / "run.log").read_text()
    # more time asked for and the end state removed by hand: from rest, said so
    (d / "final_state.h5").unlink()
    lost = FakeSolver(_ramp(9))
    s3, _ = _run(tmp_path, _cfg(t_end=4.0, extend_periods=2, max_t_end=8.0), lost)
    assert lost.calls == [(0.0, 4.0), (4.0, 6.0), (6.0, 8.0)] and s3["t_reached"] == 8.0
    assert "kept no state to continue from" in (tmp_path / "run.log").read_text()


def test_next_target():
    rs = RankingSettings(t_end=4.0, extend_periods=2, max_t_end=9.0)
    moving = {"U_over_Uw": 0.4, "U_over_Uw_periods": [0.3, 0.4]}
    still = {"U_over_Uw": 0.4, "U_over_Uw_periods": [0.4, 0.4]}
    assert rr.next_target(None, None, rs) == (4.0, "t_end")
    assert rr.next_target(3.0, still, rs) == (4.0, "t_end")        # t_end raised since
    assert rr.next_target(4.0, moving, rs) == (6.0, "extend")
    assert rr.next_target(8.0, moving, rs) == (9.0, "extend")      # not past max_t_end
    assert rr.next_target(9.0, moving, rs) == (None, "max_t_end")
    assert rr.next_target(6.0, still, rs) == (None, "settled")
    assert rr.next_target(4.0, moving, RankingSettings(t_end=4.0)) == (None, "t_end")
    assert RankingSettings(t_end=4.0).settling_key() == []
    assert RankingSettings(t_end=4.0, max_t_end=4).settling_key() == []
    assert rs.settling_key() == [0.01, 2, 9.0]


# ------------------------------------------------------------------ the settings
@pytest.mark.parametrize("over, match", [
    ({"extend_periods": 0}, r"ranking\.extend_periods must be an integer in \[1, inf\], got 0"),
    ({"extend_periods": 1.5}, r"ranking\.extend_periods must be an integer, got 1.5"),
    ({"extend_periods": True}, r"ranking\.extend_periods must be an integer"),
    ({"max_t_end": 8.0}, r"ranking\.max_t_end must be null \(no extension\) or a time \(s\) "
                         r">= t_end = 12 and finite, got 8.0"),
    ({"t_end": 4.0, "max_t_end": "long"}, r"ranking\.max_t_end .* >= t_end = 4 .*'long'"),
    ({"max_t_end": float("inf")}, r"ranking\.max_t_end .*finite, got inf"),
    ({"max_t_end": True}, r"ranking\.max_t_end"),
])
def test_settling_settings_are_checked(over, match):
    with pytest.raises(ParameterError, match=match):
        RankingSettings.from_dict(over)


def test_settling_settings_accepted():
    rs = RankingSettings.from_dict({"t_end": 12, "extend_periods": 4, "max_t_end": 40})
    assert rs.max_t_end == 40.0 and isinstance(rs.max_t_end, float) and rs.t_max == 40.0
    assert RankingSettings.from_dict({"extend_periods": 3.0}).extend_periods == 3
    assert RankingSettings().t_max == RankingSettings().t_end          # default: no extension
    assert RankingSettings(t_end=12.0, max_t_end=12.0).t_max == 12.0


def test_the_command_of_an_extension():
    from kinematics.gaits import GAITS

    rs = RankingSettings(t_end=12.0, max_t_end=40.0)
    cmd = rr.resolved_command("G0", GAITS["G0"], 64, rs, "o.json", "d", t_end=16.0)
    assert "time.t_end=16" in cmd and "output.final_state=true" in cmd and "--restart" in cmd
    odd = rr.resolved_command("G0", GAITS["G0"], 64, rs, "o.json", "d", t_end=12.1234567)
    assert "time.t_end=12.1234567" in odd       # exact, not %g's 6 digits
    # the identity leaves out where it stops, how it checkpoints and the folder
    a = rr.run_identity(cmd, GAITS["G0"])
    b = rr.run_identity(rr.resolved_command("G0", GAITS["G0"], 64, RankingSettings(
        checkpoint_interval=0.1), "o.json", "elsewhere"), GAITS["G0"])
    assert a == b
    assert a != rr.run_identity(rr.resolved_command("G0", GAITS["G0"], 128, rs, "o.json",
                                                      "d"), GAITS["G0"])


# ------------------------------------------------------------------ the real solver
def _killing_runner(after: float):
    """Runs the solver, and kills it (SIGKILL) once it has written a checkpoint past
    ``after`` -- only in a segment that starts from a checkpoint (an extension)."""
    import h5py

    def t_of(path):
        try:
            with h5py.File(path, "r") as f:
                return float(f["integrator"]["t"][()])
        except (OSError, KeyError):
            return -1.0

    def runner(cmd, outdir, log_path, cwd):
        ck = Path(outdir) / "checkpoint.h5"
        if not ck.exists():
            return rr.run_solver(cmd, outdir, log_path, cwd)
        with open(log_path, "a") as fe:
            p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=fe, cwd=cwd)
            while p.poll() is None:
                if ck.exists() and t_of(ck) > after:
                    os.kill(p.pid, signal.SIGKILL)
                    p.wait()
                    break
                time.sleep(0.02)
        return p.returncode

    return runner


def test_real_runs_extend_resume_and_reuse(tmp_path, monkeypatch):
    """G0 at 16 cells per L (dt = dt_max = 0.01/f throughout, ~1 CPU-s a period): to
    t_end = 2, not settled (0.026, 0.046 L f); one period on, settled at 3 (0.0463, 0.0468);
    killed in that extension after its checkpoint at 2.5, resumed, the same numbers; a
    finished run without its progress record reused (and continued from its end state), or
    not, for another gait.  ~10 CPU-s."""
    import h5py

    from ib_solver.run.io import read_diagnostics

    monkeypatch.chdir(tmp_path)
    cfg = _cfg(t_end=2.0, extend_periods=1, max_t_end=6.0, settle_tol=0.02)
    s, d = _run(tmp_path / "a", cfg, None)
    assert s["settled"] is True and s["extensions"] == 1 and s["t_reached"] == pytest.approx(3.0)
    assert s["steps"] == 300 and len(s["U_over_Uw_periods"]) == 3   # one run of 3 periods
    series, _ = read_diagnostics(d / "diagnostics.h5")
    assert series["t"][0] == 0.0 and series["t"].size == 301
    # killed mid-extension: resumed from its checkpoint at t = 2.5
    with pytest.raises(RuntimeError, match="exit -9"):
        _run(tmp_path / "b", cfg, _killing_runner(2.4))
    db = tmp_path / "b" / "resolved" / "G0" / "n16"
    assert not (db / "summary.json").exists() and not (db / "final_state.h5").exists()
    with h5py.File(db / "checkpoint.h5", "r") as f:          # it stopped mid-extension
        assert float(f["integrator"]["t"][()]) == pytest.approx(2.5)
    s_b, _ = _run(tmp_path / "b", cfg, None)
    assert s_b == s
    series_b, _ = read_diagnostics(db / "diagnostics.h5")
    for k in series:
        assert np.array_equal(series[k], series_b[k]), k

    # a finished run without its record (diagnostics.h5 and end state): reused, and
    # continued from its end state when a tighter settle_tol asks for more
    for f in (rr.PROGRESS_FILE, "summary.json"):
        (d / f).unlink()
    s_c, _ = _run(tmp_path / "a", _cfg(t_end=2.0, extend_periods=1, max_t_end=4.0,
                                       settle_tol=0.001), None)
    assert s_c["settling"]["reused"] is True and s_c["extensions"] == 1
    assert s_c["t_reached"] == pytest.approx(4.0) and s_c["steps"] == 400
    assert s_c["U_over_Uw_periods"][:3] == s["U_over_Uw_periods"]
    assert s_c["settled"] is False       # 2.8 % from period 3 to 4

    def no_solver(*a):
        raise AssertionError("the solver must not run")

    # a finished run from before the progress record (its diagnostics.h5 only): reused
    for f in (rr.PROGRESS_FILE, "final_state.h5", "summary.json"):
        (d / f).unlink()
    s_d, _ = _run(tmp_path / "a", _cfg(t_end=3.0, extend_periods=1, max_t_end=6.0,
                                       settle_tol=0.05), no_solver)
    assert s_d["settled"] is True and s_d["U_over_Uw"] == s_c["U_over_Uw"]
    assert s_d["settling"]["reused"] is True and s_d["extensions"] == 0
    # ... but not as another gait's run (another configuration): that one runs from rest
    for f in (rr.PROGRESS_FILE, "final_state.h5", "summary.json"):
        (d / f).unlink(missing_ok=True)
    calls = []

    def record(cmd, outdir, log_path, cwd):
        calls.append((Path(outdir) / "checkpoint.h5").exists())
        return 1

    with pytest.raises(RuntimeError):
        rr.run_resolved_gait(cfg, "G1", 16, str(tmp_path / "a" / "optimise.json"), d,
                              d / "summary.json", tmp_path / "g1.log", runner=record)
    assert calls == [False] and "records another configuration" in (
        tmp_path / "g1.log").read_text()
