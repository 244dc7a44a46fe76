"""One gait's resolved run of the gait-ranking study, on until it swims periodically.

The 2D self-propelled eel (``ib_solver`` case ``eel2d-amr``, the resolution's hierarchy from
:data:`comparison.ranking_config.AMR_LADDER`) runs through its command line
(:func:`resolved_command`; ``--restart`` resumes a stopped run from its checkpoint, a finished
one is never rerun) to ``ranking.t_end`` and then on, a few periods at a time from its own
end state, until it settles or reaches ``ranking.max_t_end`` (:func:`run_resolved_gait`).

Resolved speed (:func:`resolved_speed`): ``U_over_Uw`` of the run's summary, the mean speed
over its last full period in units of ``L f``; ``settled`` when the last two periods' means
differ by at most ``settle_tol`` (relative); ``U_extrap`` the geometric extrapolation of the
per-period means (``U_n + d_n r / (1 - r)``, ``r = d_n / d_{n-1}``, for ``0 < r < 0.95``;
else ``U_n``) -- a check that the ranking does not hinge on the unsettled tail.  A run shorter
than one period (the tests) gives the mean of ``-V_x / (L f)`` over its diagnostics.
"""

from __future__ import annotations

import logging
import subprocess
import sys
from pathlib import Path

import numpy as np

from undulate_shared import files
from undulate_shared.validation import ParameterError

from . import ranking_io
from .gait_design import gait_cli_value
from .ranking_config import RankingSettings
from .ranking_io import dumps

log = logging.getLogger("comparison")


def _time_arg(t: float) -> str:
    """A time as the command line gives it: ``%g`` when that is exact, else ``repr``."""
    t = float(t)
    return f"{t:g}" if float(f"{t:g}") == t else repr(t)


def resolved_command(gait_name: str, gait, resolution: int, rs: RankingSettings,
                     results_json, outdir, python: str = "python",
                     t_end: float | None = None) -> list[str]:
    """The ``ib_solver`` command line of one resolved run (stdout is its JSON summary), to
    ``t_end`` (default ``rs.t_end``; a later time continues the run: :func:`run_resolved_gait`).
    The run keeps its end state (``output.final_state``), from which it may go on."""
    levels, ratios, thr = rs.amr(resolution)
    lst = lambda v: "[" + ",".join(f"{x:g}" if isinstance(x, int) else repr(x) for x in v) + "]"  # noqa: E731
    return [python, "-m", "ib_solver", "run", "--case", "eel2d-amr",
            "--set", f"body.gait={gait_cli_value(gait_name, gait)}",
            "--set", f"body.gait_results={results_json}",
            "--set", f"resolution={int(resolution)}",
            "--set", f"amr.levels={levels}", "--set", f"amr.ratios={lst(ratios)}",
            "--set", f"amr.vorticity_thresholds={lst(thr)}",
            "--set", f"time.t_end={_time_arg(rs.t_end if t_end is None else t_end)}",
            "--set", f"output.checkpoint_interval={rs.checkpoint_interval:g}",
            "--set", "output.final_state=true",
            "--out", str(outdir), "--restart", "--json"]


# ---------------------------------------------------------------- running on until settled
#: The progress record of a resolved run, in its folder (:func:`run_resolved_gait`).
PROGRESS_FILE = "settling.json"

#: The ``--set`` keys of :func:`resolved_command` that do not change the run's numbers
#: (run control: where it stops and how often it checkpoints).
_RUN_CONTROL_SETS = ("time.t_end", "output.checkpoint_interval", "output.final_state")


def period() -> float:
    """The tail-beat period ``1/f`` (s) of the study's runs (case ``eel2d-amr``)."""
    from ib_solver.run.cases import get_case

    return 1.0 / float(get_case("eel2d-amr")["body"]["tail_beat_frequency"])


def run_identity(cmd: list[str], gait) -> dict:
    """What makes a resolved run's numbers: its command line less the interpreter, the output
    folder and the run-control settings (:data:`_RUN_CONTROL_SETS`), and the gait's five
    parameters (a named gait read from the optimisation results has the same command line
    whatever they are)."""
    args, i = [], 1
    while i < len(cmd):
        if (cmd[i] == "--set" and cmd[i + 1].split("=", 1)[0] in _RUN_CONTROL_SETS) or (
                cmd[i] == "--out"):        # the folder: the same run wherever it is
            i += 2
            continue
        args.append(cmd[i])
        i += 1
    return {"args": args, "gait": [float(x) for x in gait.params]}


def next_target(t_reached: float | None, summary: dict | None,
                rs: RankingSettings) -> tuple[float | None, str]:
    """The end time of a resolved run's next segment, and why: ``(t, "t_end")`` to reach
    ``rs.t_end`` (a first run, or a raised ``t_end``), ``(t, "extend")`` to go on by
    ``rs.extend_periods`` periods, not past :attr:`RankingSettings.t_max`; ``(None, why)`` to
    stop, ``why`` being ``"settled"`` (:func:`resolved_speed` with ``rs.settle_tol``),
    ``"max_t_end"`` (the run reached ``t_max`` unsettled) or ``"t_end"`` (no extension
    configured: ``t_max = t_end``).  ``t_reached``: the nominal end of the last segment (None:
    none yet); ``summary``: its solver summary."""
    if t_reached is None:
        return rs.t_end, "t_end"
    eps = 1e-9 * max(1.0, rs.t_max)
    if t_reached < rs.t_end - eps:
        return rs.t_end, "t_end"
    if resolved_speed(summary or {}, rs.settle_tol)["settled"]:
        return None, "settled"
    if t_reached >= rs.t_max - eps:
        return None, "max_t_end" if rs.t_max > rs.t_end else "t_end"
    return min(t_reached + rs.extend_periods * period(), rs.t_max), "extend"


def run_solver(cmd: list[str], outdir, log_path, cwd=None) -> int:
    """Run one segment's ``ib_solver`` command: stdout (its JSON summary) to
    ``<outdir>.stdout.json``, stderr appended to ``log_path`` after the command line."""
    with open(str(outdir).rstrip("/") + ".stdout.json", "w") as fo, open(log_path, "a") as fe:
        fe.write(" ".join(cmd) + "\n")
        fe.flush()
        return subprocess.run(cmd, stdout=fo, stderr=fe, cwd=cwd).returncode


def _command_record(cmd: list[str]) -> dict:
    """The recorded configuration (:func:`ib_solver.run.config.record`) the solver would
    build from ``cmd`` (its ``--case`` and ``--set`` arguments), without running it."""
    from ib_solver.run.cases import get_case
    from ib_solver.run.config import DEFAULTS, apply_set, merge, record, validate

    cfg = merge(DEFAULTS, get_case(cmd[cmd.index("--case") + 1]))
    for i, a in enumerate(cmd):
        if a == "--set":
            cfg = apply_set(cfg, cmd[i + 1])
    return record(validate(cfg))


def _adopt_finished_run(outdir: Path, cmd: list[str], results_json, note) -> dict | None:
    """The summary of a run this folder holds from before :data:`PROGRESS_FILE` (written by
    a fixed-``t_end`` run that kept no end state): its ``diagnostics.h5``, when that records
    the configuration ``cmd`` makes -- but for the path of the optimisation results, which
    may have moved with the results folder -- and is newer than ``results_json`` (a named
    gait read from it is recorded by name only); else None."""
    import json as _json

    from ib_solver.run.config import recorded
    from ib_solver.run.io import read_diagnostics, read_history

    diag = outdir / "diagnostics.h5"
    try:
        if Path(results_json).stat().st_mtime > diag.stat().st_mtime:
            note(f"{diag} is older than {results_json}: not reused")
            return None
        _, rec = read_history(diag)
        old, new = recorded(_json.dumps(rec)), _command_record(cmd)
        moved = old["body"].pop("gait_results", None) != new["body"].pop("gait_results", None)
        if old != new:
            note(f"{diag} records another configuration: not reused")
            return None
        fs = outdir / "final_state.h5"
        if moved and fs.exists():     # the solver would refuse to resume it
            fs.unlink()
            note(f"{fs}: recorded with another path of the optimisation results, removed")
        return read_diagnostics(diag)[1]
    except (OSError, ValueError, KeyError, ParameterError) as e:
        note(f"{diag} not reused ({e})")
        return None


def _save_progress(outdir: Path, prog: dict) -> None:
    files.write_text(outdir / PROGRESS_FILE, dumps(prog))


def _discard_state(outdir: Path) -> list[str]:
    gone = []
    for name in ("checkpoint.h5", "final_state.h5", PROGRESS_FILE):
        f = outdir / name
        if f.exists():
            f.unlink()
            gone.append(name)
    return gone


def _start_progress(outdir: Path, ident: dict, cmd: list[str], results_json, note) -> dict:
    """The run's progress record: this folder's if it is this run's; else a fresh one (the
    state of another run -- gait, grid or solver settings changed -- removed), or one made of
    a finished fixed-``t_end`` run of the same configuration (:func:`_adopt_finished_run`)."""
    fresh = {"identity": ident, "segments": [], "summary": None}
    path = outdir / PROGRESS_FILE
    if path.exists():
        prog = ranking_io.read_json(path)
        if prog.get("identity") == ident:
            return prog
        gone = _discard_state(outdir)
        note(f"{outdir} held the state of another run (gait, grid or solver settings "
             f"changed): removed {', '.join(gone)}; running from rest")
        return fresh
    if not (outdir / "checkpoint.h5").exists() and (outdir / "diagnostics.h5").exists():
        s = _adopt_finished_run(outdir, cmd, results_json, note)
        if s is not None:
            note(f"reusing the finished run to t = {float(s['t_end']):g} s in {outdir}")
            return {**fresh, "segments": [{"t_end": float(s["t_end"]), "reason": "adopted",
                                           "done": True}], "summary": s}
    fs = outdir / "final_state.h5"
    if fs.exists():          # the end state of a run this folder has no record of
        fs.unlink()
        note(f"{fs}: an end state of no recorded run, removed")
    return fresh


def _extension_line(t: float, summary: dict, k: int, target: float, why: str,
                    rs: RankingSettings) -> str:
    """The log's line on one extension."""
    if why == "t_end":
        return f"settling: t = {t:g} s, continuing to t_end = {target:g} s"
    per = [x for x in (summary.get("U_over_Uw_periods") or []) if x is not None]
    if len(per) >= 2:
        ch = resolved_speed(summary, rs.settle_tol)["change"]
        what = (f"the last two periods' speeds {per[-2]:.5g}, {per[-1]:.5g} L f differ by "
                f"{100 * ch:.3g} % > settle_tol {100 * rs.settle_tol:.3g} %")
    else:
        what = f"{len(per)} full period(s), fewer than the two the settling test needs"
    return (f"settling: t = {t:g} s, not settled ({what}): extension {k}, "
            f"{rs.extend_periods} period(s) to t = {target:g} s (max_t_end {rs.t_max:g} s)")


def run_resolved_gait(cfg: dict, gait_name: str, resolution: int, results_json, outdir,
                      summary_path, log_path, cwd=None, runner=None) -> dict:
    """One gait's resolved run, on until it swims periodically (or ``ranking.max_t_end``).

    The run goes to ``ranking.t_end`` (:func:`resolved_command`); then, while its last two
    periods' speeds differ by more than ``settle_tol`` (:func:`resolved_speed`) and it is
    short of ``max_t_end``, it goes on by ``extend_periods`` periods at a time
    (:func:`next_target`).  Each extension is the same run continued: the solver keeps the
    state at each segment's end (``final_state.h5``), which becomes ``checkpoint.h5`` and is
    resumed with the later ``time.t_end`` (a run-control setting, not compared on restart),
    the history included -- never a restart from rest.  The log gets one line per extension.

    The folder's :data:`PROGRESS_FILE` records the run's identity (:func:`run_identity`),
    each segment's end time and whether it finished, and the last finished segment's solver
    summary.  A run stopped mid-segment (killed) resumes that segment, to the same end time,
    from its last checkpoint, and ends as an uninterrupted one would.  Called again with
    other stopping settings (``t_end``, ``settle_tol``, ``extend_periods``, ``max_t_end``) it
    continues from where it stopped if they ask for more, and otherwise only rewrites the
    summary: a run never goes back (a lowered ``t_end`` or ``max_t_end`` keeps the longer
    run).  A folder holding another run's state (its identity differs) is cleared first; one
    holding a finished run of the same configuration from before this record (its
    ``diagnostics.h5``, no end state kept) is reused when that run needs no more time.

    ``summary_path`` (``outdir/summary.json``) is written last: the solver's summary at the
    time reached, plus ``settled``, ``t_reached``, ``extensions`` and ``settling`` (the rule,
    the last change and the segments' end times).  ``runner(cmd, outdir, log_path, cwd)``
    runs one segment's command and returns its exit status (default :func:`run_solver`); a
    non-zero status, or no solver summary, raises.  Returns the summary written.
    """
    from kinematics.gaits import NAMED_GAITS, get_gait

    from .ranking_study import gaits_of, settings_from

    rs = settings_from(cfg)
    if gait_name in NAMED_GAITS:
        gait = get_gait(gait_name, results_json)
    else:
        gait = gaits_of(cfg, results_json)[gait_name]
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    runner = run_solver if runner is None else runner

    def command(t_end):
        return resolved_command(gait_name, gait, resolution, rs, results_json, outdir,
                                python=sys.executable, t_end=t_end)

    def note(line):
        with open(log_path, "a") as fe:
            fe.write(line + "\n")
        log.info("%s n%d: %s", gait_name, resolution, line)

    ident = run_identity(command(rs.t_end), gait)
    prog = _start_progress(outdir, ident, command(rs.t_end), results_json, note)
    ck, fs, solver_summary = outdir / "checkpoint.h5", outdir / "final_state.h5", \
        outdir / "summary.json"
    while True:
        seg = prog["segments"][-1] if prog["segments"] else None
        if seg is None or seg["done"]:
            t_now = None if seg is None else float(seg["t_end"])
            target, why = next_target(t_now, prog["summary"], rs)
            if target is None:
                break
            if seg is not None and not (ck.exists() or fs.exists()):
                note(f"settling: t = {t_now:g} s needs more time and {outdir} kept no state "
                     "to continue from: running again from rest")
                prog = {"identity": ident, "segments": [], "summary": None}
                continue
            if seg is not None:
                k = sum(g["reason"] == "extend" for g in prog["segments"]) + (why == "extend")
                note(_extension_line(t_now, prog["summary"], k, target, why, rs))
            seg = {"t_end": float(target), "reason": why, "done": False}
            prog["segments"].append(seg)
            _save_progress(outdir, prog)
        elif len(prog["segments"]) > 1 and not (ck.exists() or fs.exists()):
            # a continuation stopped mid-way whose state is gone (removed by hand)
            note(f"settling: {outdir} lost the state the run to t = {seg['t_end']:g} s "
                 "continues: running again from rest")
            prog = {"identity": ident, "segments": [], "summary": None}
            continue
        # the segment starts (or resumes) from the checkpoint, else the last segment's end
        # state; the previous segment's summary must not look like this one's
        if not ck.exists() and fs.exists():
            fs.replace(ck)
        solver_summary.unlink(missing_ok=True)
        rc = runner(command(seg["t_end"]), outdir, log_path, cwd)
        if rc != 0 or not solver_summary.exists():
            raise RuntimeError(f"ib_solver failed for {gait_name} at {resolution} (exit "
                               f"{rc}); see {log_path}")
        s = ranking_io.read_json(solver_summary)
        if abs(float(s["t_end"]) - seg["t_end"]) > 1e-6 * max(1.0, seg["t_end"]):
            raise RuntimeError(f"the run of {gait_name} at {resolution} ended at t = "
                               f"{s['t_end']}, not at t = {seg['t_end']:g}; see {log_path}")
        prog["summary"] = s
        seg["done"] = True
        _save_progress(outdir, prog)
        solver_summary.unlink()
    _save_progress(outdir, prog)           # (a reused run's record is new)
    out = dict(prog["summary"])
    sp = resolved_speed(out, rs.settle_tol)
    segs = prog["segments"]
    n_ext = sum(g["reason"] == "extend" for g in segs)
    out.update(settled=sp["settled"], t_reached=float(out["t_end"]), extensions=n_ext,
               settling={"settle_tol": rs.settle_tol, "change": sp["change"],
                         "t_end": rs.t_end, "extend_periods": rs.extend_periods,
                         "max_t_end": rs.t_max, "stopped": why,
                         "segments": [g["t_end"] for g in segs],
                         "reused": any(g["reason"] == "adopted" for g in segs)})
    files.write_text(summary_path, dumps(out))
    note(f"settling: {'settled' if sp['settled'] else 'not settled'} at t = "
         f"{out['t_reached']:g} s after {n_ext} extension(s) (stopped: {why}; last change "
         f"{sp['change']:.3g})")
    return out


def resolved_speed(summary: dict, settle_tol: float, diagnostics=None) -> dict:
    """The resolved speed of one run (module docstring), units of ``L f``."""
    per = [float(x) for x in (summary.get("U_over_Uw_periods") or []) if x is not None]
    U = summary.get("U_over_Uw")
    out = {"periods": len(per), "t_end": float(summary.get("t_end", float("nan")))}
    if U is None or not per:
        if diagnostics is None:
            out.update(U=float("nan"), U_extrap=float("nan"), settled=False, change=float("nan"))
            return out
        from .io import read_diagnostics
        from .resolved import velocity_series

        series, _ = read_diagnostics(diagnostics)
        vs = velocity_series(series, 1.0, 1.0)
        Um = float(np.trapezoid(vs["U"], vs["t"]) / (vs["t"][-1] - vs["t"][0]))
        out.update(U=Um, U_extrap=Um, settled=False, change=float("nan"))
        return out
    U = float(U)
    change = abs(per[-1] - per[-2]) / abs(per[-1]) if len(per) >= 2 else float("nan")
    ext = U
    if len(per) >= 3:
        d1, d0 = per[-1] - per[-2], per[-2] - per[-3]
        r = d1 / d0 if d0 != 0 else float("nan")
        if 0.0 < r < 0.95:
            ext = per[-1] + d1 * r / (1.0 - r)
    out.update(U=U, U_extrap=float(ext), change=float(change),
               settled=bool(np.isfinite(change) and change <= settle_tol))
    return out
