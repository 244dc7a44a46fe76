"""Resolved runs of the 2D (and a coarse 3D) self-propelled eel through :mod:`ib_solver`.

A run is :func:`ib_solver.run.simulation.run_case` of the shipped case
``eel2d[-<gait>]`` (IBAMR eel2d body, L = 1, rho = 1, mu = 0.785/5609,
periodic 8L x 4L, tanh ramp) -- or, with ``comparison.resolved.box: frame``,
of ``eel2d-frame`` (the same eel in a periodic 5L x 2L box that follows it)
with the gait set by ``body.gait`` -- with the resolution, end time and field
interval of the comparison on top of the ``ib_solver`` section's common and
eel overrides. Nothing of the solver is duplicated here.

Gaits that :mod:`ib_solver` does not know by name (not named gaits of
:mod:`kinematics.gaits`: the ``extra_gaits`` of the kinematics section) are passed to it as their five parameters
(``body.gait = [K0, K1, K2, K3, tau_tail]``).

Velocity convention: the eel starts along +x and swims toward -x, so the
axial velocity is ``U = -V_x/(L f)`` (positive head-first) and the lateral
``V = V_y/(L f)``, both of the body's centre of mass, in the lab frame
(the paper's Fig. 10).
"""

from __future__ import annotations

import logging
import math
from pathlib import Path

import numpy as np

from ib_solver.run.history import full_periods, interval_mean
from kinematics.curvature_law import Gait
from kinematics.gaits import is_named

from .config import Resolved3DSettings, ResolvedSettings

log = logging.getLogger("comparison")


def case_name(gait: str) -> str:
    """The :mod:`ib_solver` case of a named gait (``eel2d`` for G0)."""
    from ib_solver.run.cases import eel_case_name

    return eel_case_name(gait)


def overrides(ib_cfg: dict | None, settings: ResolvedSettings, resolution: int) -> dict:
    """``run_case`` overrides: the ib_solver section's common+eel ones, then ours."""
    from ib_solver.run.config import layer_overrides

    ib_cfg = ib_cfg or {}
    common = layer_overrides(ib_cfg.get("common"), ib_cfg.get("eel"))
    case = {"resolution": int(resolution), "time.t_end": float(settings.t_end),
            "output.field_interval": float(settings.field_interval),
            "output.points_interval": float(settings.field_interval),
            "output.checkpoint_interval": float(settings.checkpoint_interval)}
    if settings.sequence_from is not None and int(resolution) == settings.sequence_from:
        case["output.state_times"] = [float(settings.sequence_time)]
    case.update(settings.overrides)
    return {"common": common, "case": case}


# ib_solver keys that the comparison sets for every run (:func:`overrides`), and the
# run-control keys that leave a run's results as they are: neither is part of what makes
# one run differ from another. Not ib_solver.run.config.RUN_CONTROL_KEYS: its time.t_end and
# output.state_times do change a comparison run when given in comparison.resolved.overrides
_SET_BY_COMPARISON = ("resolution", "time.t_end", "output.field_interval",
                      "output.points_interval", "output.checkpoint_interval",
                      "output.state_times")
_RUN_CONTROL = ("fluid.workers", "output.checkpoint_interval", "output.final_state")


def _dotted(d: dict, prefix: str = "") -> dict:
    """A mapping of overrides flattened to dotted keys (``{"fluid.cfl": 0.3}``), each with
    the value the solver ends with: nested keys first, then dotted ones on top, as
    ``ib_solver.run.simulation`` applies them."""
    d = d or {}
    out = {}
    for k, v in sorted(d.items(), key=lambda kv: "." in kv[0]):
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            out.update(_dotted(v, key + "."))
        else:
            out[key] = v
    return out


def run_key(settings: ResolvedSettings, ib_cfg: dict | None, kin_cfg: dict | None, gait: str,
            resolution: int) -> dict:
    """Everything that determines the results of one resolved run, and nothing else.

    The workflow gives this as the run's Snakemake ``params``, so that Snakemake reruns a
    run when one of these changes and not when the rest of the study does. Left out:
    the other resolutions and gaits of the study, ``tolerance``, ``settle_tol`` and
    ``snapshot_time`` (read by ``compare``), the ``reduced`` and ``wake`` sections, the
    solver's other cases, and run control (``fluid.workers``, ``checkpoint_interval``:
    a resumed run with other values ends bit for bit where an uninterrupted one does).
    G2's and Gglobal's parameters come from ``optimise.json``, an input of the rule; an
    extra gait's five parameters are part of the key. ``sequence_time`` enters as the
    start of a sequenced run and as the state a ``sequence_from`` run keeps.
    """
    from ib_solver.run.config import layer_overrides

    res = int(resolution)
    ib = ib_cfg or {}
    solver = _dotted(layer_overrides(ib.get("common"), ib.get("eel")))
    solver = {k: v for k, v in solver.items()
              if k not in _SET_BY_COMPARISON and k not in _RUN_CONTROL}
    key = {"gait": str(gait), "resolution": res, "box": settings.box,
           "t_end": float(settings.t_end), "field_interval": float(settings.field_interval),
           "overrides": dict(sorted((k, v) for k, v in _dotted(settings.overrides).items()
                                    if k not in _RUN_CONTROL)),
           "ib_solver": dict(sorted(solver.items()))}
    extra = ((kin_cfg or {}).get("extra_gaits") or {}).get(gait)
    if extra is not None:
        key["gait_params"] = extra
    if res in settings.sequenced:
        key["start"] = {"resolution": settings.sequence_from,
                        "time": float(settings.sequence_time)}
    if settings.sequence_from is not None and res == settings.sequence_from:
        key["keeps_state_at"] = float(settings.sequence_time)
    return key


def start_state(settings: ResolvedSettings, resolution: int, source_dir) -> Path | None:
    """The state a run at ``resolution`` starts from: ``source_dir`` (the
    ``sequence_from`` run's folder) ``/state_t<sequence_time>.h5`` for a sequenced
    resolution, else None (from rest)."""
    from ib_solver.run.config import state_file

    if int(resolution) not in settings.sequenced:
        return None
    return Path(source_dir) / state_file(settings.sequence_time)


def run_resolved(gait_name: str, gait: Gait, resolution: int, settings: ResolvedSettings,
                 ib_cfg: dict | None, outdir, gait_results=None, progress: bool = True,
                 init_from=None) -> dict:
    """Run the 2D eel with ``gait`` at ``resolution``; returns the ib_solver summary.

    ``init_from`` : the state to start from (:func:`start_state`), or None for rest.
    """
    from ib_solver.run.simulation import run_case

    over = overrides(ib_cfg, settings, resolution)
    if settings.box == "frame":
        over["case"]["case"] = f"eel2d-frame-{gait_name}"
        over["case"]["body.gait"] = (gait_name if is_named(gait_name)
                                     else [float(x) for x in gait.params])
        return run_case("eel2d-frame", over, outdir, gait_results=gait_results,
                        progress=progress, init_from=init_from)
    if is_named(gait_name):
        return run_case(case_name(gait_name), over, outdir, gait_results=gait_results,
                        progress=progress, init_from=init_from)
    over["case"]["case"] = f"eel2d-{gait_name}"
    over["case"]["body.gait"] = [float(x) for x in gait.params]
    return run_case("eel2d", over, outdir, progress=progress, init_from=init_from)


def box_area(settings: ResolvedSettings) -> float:
    """Area (L^2, L = 1 m) of the box the runs use: the shipped case's domain."""
    from ib_solver.run.cases import get_case

    d = get_case("eel2d-frame" if settings.box == "frame" else "eel2d")["domain"]
    return float(np.prod(np.subtract(d["upper"], d["lower"])))


def run_key_3d(settings: Resolved3DSettings, ib_cfg: dict | None) -> dict:
    """What determines the 3D smoke run's results (as :func:`run_key`)."""
    solver = {k: v for k, v in _dotted((ib_cfg or {}).get("common") or {}).items()
              if k not in _SET_BY_COMPARISON and k not in _RUN_CONTROL}
    return {"resolution": int(settings.resolution), "t_end": float(settings.t_end),
            "ib_solver": dict(sorted(solver.items()))}


def run_resolved_3d(settings: Resolved3DSettings, ib_cfg: dict | None, outdir,
                    progress: bool = True) -> dict:
    """The coarse uniform-grid 3D G0 run (``eel3d``), a smoke check of the 3D path."""
    from ib_solver.run.simulation import run_case

    common = dict((ib_cfg or {}).get("common", {}) or {})
    case = {"resolution": int(settings.resolution), "time.t_end": float(settings.t_end),
            "output.field_interval": float(settings.t_end),
            "output.points_interval": float(settings.t_end)}
    return run_case("eel3d", {"common": common, "case": case}, outdir, progress=progress)


def velocity_series(series: dict, L: float, f: float) -> dict:
    """``t``, ``tf``, ``U = -V_x/(L f)``, ``V = V_y/(L f)`` from a diagnostics series."""
    t = np.asarray(series["t"], float)
    Vb = np.asarray(series["b0_V"], float)
    return {"t": t, "tf": t * f, "U": -Vb[:, 0] / (L * f), "V": Vb[:, 1] / (L * f)}


def period_mean(t: np.ndarray, a: np.ndarray, period: float) -> float:
    """Mean of samples ``a(t)`` over the last period, by
    :func:`ib_solver.run.summaries.interval_mean` (trapezoidal, the period's start
    interpolated).

    A run shorter than one period (the smoke study) is averaged over its whole
    length (our choice); NaN with fewer than two samples.
    """
    t = np.asarray(t, float)
    if t.size < 2:
        return float("nan")
    period = min(period, t[-1] - t[0])
    return float(interval_mean(t, a, t[-1] - period, t[-1]))


def per_period_means(t: np.ndarray, a: np.ndarray, period: float) -> list[float]:
    """Means of ``a`` over each full period ``[k T, (k+1) T]`` inside the run (as
    :func:`period_mean`)."""
    return [float(interval_mean(t, a, t0, t1)) for t0, t1 in full_periods(t, period)]


def first_full_period(t: np.ndarray, period: float) -> int | None:
    """The number ``k + 1`` of the first full period ``[k T, (k+1) T]`` inside the run
    (the one :func:`per_period_means` starts with); None if there is none.

    A run from rest starts with period 1.  A run started from another run's state
    at the first step at or after ``t_s = 7 T`` starts with period 8 if that step
    lands on 7 T, and otherwise with period 9 (period 8 is not full and is skipped).
    """
    p = full_periods(t, period)
    return int(round(p[0][0] / period)) + 1 if p else None


def estimate_resources(resolution: int, t_end: float, cfl: float = 0.3, dim: int = 2,
                       margin: float = 3.0, area: float = 32.0) -> dict:
    """Rough cluster request of one eel run: ``{"runtime": min, "mem_mb": MB}``.

    From the measured cost on this project's 2-core machine (about 1.4e-7 s per
    cell and step for the 2D eel at 1024 x 512 cells, ~0.07 s per step) with
    ``steps ~ 11.5 t_end resolution 0.3 / cfl``: the body's CFL limit, set by the
    tail's deformation speed, measured as 5.2 (G0), 6.4 (G1), 8.6 (G2) and 11.3
    (Gglobal) steps per second and cell per L at CFL 0.3 and 512 cells per L.
    ``t_end`` is the simulated time (less the start time of a sequenced run) and
    ``area`` the box in units of L^2 (8L x 4L = 32; the following frame's
    5L x 2L = 10), times L in 3D.
    """
    cells = area * resolution**2 * (resolution if dim == 3 else 1)
    steps = 11.5 * t_end * resolution * 0.3 / cfl
    runtime_min = margin * 1.4e-7 * cells * steps / 60.0
    mem_mb = 1000.0 + margin * cells * 8 * 40 / 1e6  # ~40 arrays of doubles per cell
    return {"runtime": int(max(10, math.ceil(runtime_min))), "mem_mb": int(math.ceil(mem_mb))}
