"""Run configuration of ``python -m ib_solver``: defaults, overrides and validation.

A configuration is a nested mapping (YAML) with the sections below; every key
is checked (unknown keys, types and ranges) before anything is computed, and
an error names the dotted key (e.g. ``fluid.mu``) and its allowed range.
Units are SI throughout.

``dim``
    2 or 3.
``domain``
    ``lower``, ``upper`` (m, one entry per axis), ``bc`` (per axis: ``periodic``,
    ``wall``, ``slip``, ``inflow-outflow`` on x only), ``inflow`` (mean inflow speed,
    m/s), ``inflow_profile`` (``uniform`` or ``parabolic``).
``resolution``
    Cells per metre, ``1/h``; the grid has ``round((upper - lower) * resolution)``
    cells per axis (isotropic spacing required).
``fluid``
    ``rho`` (kg/m^3), ``mu`` (Pa s, >= 0), ``advection`` (fluid solver's scheme
    name), ``cfl`` (0, 1], ``U_inf`` (m/s per axis: the initial uniform velocity
    and the fringe's target), ``perturbation`` (m/s: amplitude ``A`` of the
    divergence-free initial cross-flow ``u_y += A sin(2 pi (x - x_lo) / L_x)``
    that breaks the mirror symmetry so that vortex shedding starts early), ``workers``
    (threads for the FFT transforms, 1-64; set 1 when runs share the cores),
    ``viscous_number`` (> 0, or null: the viscous time-step limit
    ``dt <= viscous_number rho h^2 / (2 dim mu)``; Crank–Nicolson is stable without it, and
    at the default 1 it damps the grid-scale mode completely instead of letting it alternate
    in sign -- see :mod:`ib_solver.fluid.timestep`; null drops the limit).
``mesh``
    ``patches`` (null, or patches per axis of the single level: the domain's cells cut into
    that many nearly equal boxes; the answer does not depend on it beyond round-off, see
    :mod:`ib_solver.mesh.hierarchy`).
``amr``
    The adaptive grid (:mod:`ib_solver.ib.adaptive`): ``levels`` (1 = the uniform solver, the
    default; up to 5), ``ratios`` (refinement ratio of each level to the one below, 2 or 4,
    ``levels - 1`` entries; null: 4 each), ``regrid_interval`` (the CFL number accumulated
    between regrids, > 0; IBAMR uses 0.3-0.5), ``tag_buffer`` (cells of a level added around
    every tag, >= 0), ``nesting_buffer`` (>= 1), ``vorticity_thresholds`` (null, or 1/s per
    refinable level: cells with ``|omega|`` above it are refined), ``tag_bodies`` (bool: refine
    around the bodies' Lagrangian points, default true), ``efficiency`` and
    ``combine`` (Berger–Rigoutsos tolerances, in (0, 1]), ``min_patch`` and ``max_patch``
    (patch length per axis, in cells of the patch's level), ``regrid_projection`` (bool),
    ``reuse_tolerance`` (null, the default: every regrid takes the new patches, as IBAMR; the
    shipped adaptive cases use 0.25; a number >= 0:
    a regrid keeps the current hierarchy while it still holds every tag grown by
    ``reuse_buffer`` cells, 0 ... ``tag_buffer``, and every point's stencil with
    ``regrid_interval + 1`` finest cells to spare, and has at most ``1 + reuse_tolerance``
    times the new one's cells; see :mod:`ib_solver.ib.adaptive`),
    ``tol`` (relative residual of the composite solves), ``point_values`` (bool, default
    true: the coarse viscous stencils next to a finer level read point values of the
    faces it covers instead of the means of the fine faces, second order in the maximum
    norm there; false is the scheme of the adaptive runs before 2026-12-21, first order
    there; see :mod:`ib_solver.fluid.composite_face`).  With ``levels > 1``,
    ``resolution`` is that of the finest level and the coarsest has ``1 / prod(ratios)`` of
    it; any ``domain.bc`` (walls, slip walls and the inflow-outflow channel as on the
    uniform grid, fine patches may touch them).
``ib``
    ``kernel`` (``IB_4``, ``IB_3``), ``projection`` (bool: the optional projection),
    ``deformation_velocity_time`` (``midpoint``: the eel's deformation velocity imposed on
    ``u^{n+1}`` is taken at ``t^{n+1/2}``, where its points are placed, the default; ``end``: at
    ``t^{n+1}``, as IBAMR's ``ConstraintIBMethod``, with the same half-step points; see
    :class:`ib_solver.ib.integrator.IBIntegrator`).
``fringe``
    ``enabled``, ``x0``, ``x1`` (m), ``sigma_max`` (1/s).
``frame``
    ``enabled`` (bool: solve in a frame that translates along x with body 0, for
    self-propelled or free bodies in a periodic box, see
    :class:`ib_solver.ib.frame.FollowingFrame`), ``tau`` (s, > 0: the frame
    controller's time scale, about a tail-beat period).  Recorded centres and
    velocities are lab-frame; fields, points and the kinetic energy are in the moving
    frame (vorticity and enstrophy are the same in both).
``body``
    ``type`` (``cylinder``, ``sphere``, ``oscillating_cylinder``, ``free_cylinder``,
    ``eel``, ``none``), ``centre`` (m), ``diameter`` (m), ``amplitude`` (m),
    ``frequency`` (Hz), and for the eel ``gait`` (a named gait of :mod:`kinematics.gaits`:
    ``G0``, ``G1``, ``G2``, ``Gglobal``; or five numbers ``[K0, K1, K2, K3, tau_tail]`` of the
    curvature law, curvatures in 1/L), ``gait_results`` (optimiser JSON for the optimised
    gaits G2/Gglobal), ``length`` (m),
    ``tail_beat_frequency`` (Hz), ``ramp`` (bool), ``profile``, ``kinematics`` (``curvature``:
    the curvature law of ``gait``, the default; ``carling``: the prescribed midline of
    Carling, Williams & Bowtell 1998 as in IBAMR's eel2d example, made inextensible;
    ``carling-graph``: the same displacement on fixed axial positions, IBAMR's example as it
    ships; ``gait`` is then unused; see :mod:`kinematics.carling`; 2D only).
``time``
    ``t_end`` (s), ``dt_max`` (s), ``cfl_hard`` (hard CFL limit: the run stops above it),
    ``max_steps`` (an integer >= 1, default 1 000 000, or null for no limit: a run whose step
    count is sure to exceed it is refused before it starts, with the count named -- see
    :func:`step_estimate`; raise it, or set it null, to force such a run).
``output``
    ``field_interval``, ``points_interval``, ``checkpoint_interval`` (s; 0 = none),
    ``points_dense_interval`` and ``points_dense_from`` (s: from that time on, points frames
    also at ``points_dense_from + k points_dense_interval``, e.g. a fine sampling of the
    last period for period means; 0 = none),
    ``field_diag_every`` (steps), ``final_state`` (bool: keep the state at ``t_end`` as
    ``final_state.h5``, a checkpoint another run can start from with ``--init-from``; renamed
    ``checkpoint.h5``, it also continues the same run, history and all, to a later
    ``time.t_end`` with ``--restart`` -- for a run without field output, whose finished file
    is not reopened; :func:`comparison.ranking_runs.run_resolved_gait` does so),
    ``state_times`` (s, ascending, inside ``(0, t_end)``: keep the state at the first step at
    or after each as ``state_t<time>.h5``, named by :func:`state_file`, there when the run
    finishes; the steps are not changed to land on them; times before the run's start are
    skipped).
``analysis``
    ``U_ref`` (m/s), ``t_avg`` (s; the force coefficients of a fixed or driven body are averaged
    over ``t_avg <= t <= t_end``, and ``t_avg`` must lie before ``time.t_end``; the window used
    is the summary's ``averaging_window``.  A swimmer's speeds are the last full period's,
    and ``t_avg`` is unused).
"""

from __future__ import annotations

import copy
import json
import math
from typing import Any

from ib_solver.ib.integrator import DEFORMATION_VELOCITY_TIMES
from ib_solver.ib.kernels import KERNEL_WIDTH
from undulate_shared.validation import (
    ParameterError,
    parse_assignment,
    reject_unknown_keys,
    require_choice,
    require_finite,
    require_int,
    require_nonnegative,
    require_positive,
    require_range,
)

# run-control keys: not part of the configuration a checkpoint records (a run may change them
# on resume). fluid.workers (FFT threads) does not change a bit of the result: scipy.fft splits
# whole 1-D transforms among its threads (tested).
RUN_CONTROL_KEYS = (("time", "t_end"), ("time", "max_steps"), ("output", "final_state"),
                    ("output", "state_times"),
                    ("output", "checkpoint_interval"), ("fluid", "workers"))

BODY_TYPES = ("cylinder", "sphere", "oscillating_cylinder", "free_cylinder", "eel", "none")

DEFAULTS: dict[str, Any] = {
    "case": "custom",
    "dim": 2,
    "domain": {"lower": [0.0, 0.0], "upper": [24.0, 12.0], "bc": ["periodic", "periodic"],
               "inflow": 0.0, "inflow_profile": "uniform"},
    "resolution": 8.0,
    "fluid": {"rho": 1.0, "mu": 0.025, "advection": "koren", "cfl": 0.3, "U_inf": [1.0, 0.0],
              "perturbation": 0.0, "workers": 2, "viscous_number": 1.0},
    "mesh": {"patches": None},
    "amr": {"levels": 1, "ratios": None, "regrid_interval": 0.5, "tag_buffer": 2,
            "nesting_buffer": 1, "vorticity_thresholds": None, "efficiency": 0.6,
            "combine": 0.8, "min_patch": 8, "max_patch": 512, "regrid_projection": True,
            "tol": 1e-10, "tag_bodies": True, "reuse_tolerance": None, "reuse_buffer": 1,
            "point_values": True},
    "ib": {"kernel": "IB_4", "projection": False, "deformation_velocity_time": "midpoint"},
    "fringe": {"enabled": True, "x0": 20.0, "x1": 24.0, "sigma_max": 5.0},
    "frame": {"enabled": False, "tau": 1.0},
    "body": {"type": "cylinder", "centre": [6.0, 6.0], "diameter": 1.0, "amplitude": 0.0,
             "frequency": 1.0, "gait": "G0", "gait_results": None, "length": 1.0,
             "tail_beat_frequency": 1.0, "ramp": True, "profile": "ibamr",
             "kinematics": "curvature"},
    "time": {"t_end": 10.0, "dt_max": 0.05, "cfl_hard": 1.0, "max_steps": 1_000_000},
    "output": {"field_interval": 0.0, "points_interval": 0.0, "checkpoint_interval": 0.0,
               "points_dense_interval": 0.0, "points_dense_from": 0.0,
               "field_diag_every": 10, "final_state": False,
               "state_times": []},
    "analysis": {"U_ref": 1.0, "t_avg": 5.0},
}


def layer_overrides(under: dict | None, over: dict | None) -> dict:
    """Two layers of overrides as one: ``over`` on top of ``under``, nested mappings merged
    key by key (``{"fluid": {"workers": 2}}`` under ``{"fluid": {"cfl": 0.2}}`` keeps both),
    dotted keys kept as they are. Nothing is validated here; :func:`merge` does that."""
    out = copy.deepcopy(dict(under or {}))
    for k, v in (over or {}).items():
        if isinstance(v, dict) and isinstance(out.get(k), dict):
            out[k] = layer_overrides(out[k], v)
        else:
            out[k] = copy.deepcopy(v)
    return out


def merge(base: dict, over: dict, where: str = "") -> dict:
    """Deep-merge ``over`` into a copy of ``base``; unknown keys are refused (named)."""
    out = copy.deepcopy(base)
    reject_unknown_keys(where or "config", over, base.keys())
    for k, v in over.items():
        name = f"{where}.{k}" if where else k
        if isinstance(base[k], dict):
            if not isinstance(v, dict):
                raise ParameterError(f"{name} must be a mapping, got {v!r}")
            out[k] = merge(base[k], v, name)
        else:
            out[k] = copy.deepcopy(v)
    return out


def state_file(time: float) -> str:
    """File name of the state kept at ``time`` (``output.state_times``): ``state_t7.h5``,
    ``state_t7.25.h5``."""
    return f"state_t{float(time):g}.h5"


def record(cfg: dict) -> dict:
    """The configuration as checkpoints and diagnostics record it: a JSON-clean copy of the
    validated ``cfg`` without the run-control keys (:data:`RUN_CONTROL_KEYS`)."""
    c = json.loads(json.dumps({k: v for k, v in cfg.items() if not k.startswith("_")}))
    for section, key in RUN_CONTROL_KEYS:
        c[section].pop(key, None)
    return c


def recorded(config_json: str) -> dict:
    """A recorded configuration (``config_json`` of a checkpoint) brought to the current keys.

    Keys added to :data:`DEFAULTS` after the checkpoint was written take the value that
    reproduces the behaviour of the code that wrote it: their default, or for a key whose
    default differs from that behaviour its entry in :data:`ABSENT_MEANS`; so such a
    checkpoint still resumes as it was run.  Raises :class:`ParameterError` for keys this
    version does not know.
    """
    raw = json.loads(config_json)
    for (section, key), value in ABSENT_MEANS.items():
        if isinstance(raw.get(section), dict) and key not in raw[section]:
            raw[section][key] = copy.deepcopy(value)
    return record(merge(DEFAULTS, raw))


#: What a key added later with a default that changes the behaviour means when a recorded
#: configuration lacks it (the code before the key behaved so): ``amr.point_values`` appeared
#: with the default false (2026-12-21) and became true the same day.
ABSENT_MEANS = {("amr", "point_values"): False}


def apply_set(cfg: dict, assignment: str) -> dict:
    """Apply one ``--set dotted.name=value`` override (value parsed as YAML)."""
    key, value = parse_assignment(assignment)
    return _apply_dotted(cfg, key, value)


def _apply_dotted(cfg: dict, key: str, value) -> dict:
    """``cfg`` with the value of the dotted ``key`` replaced (the value as given)."""
    parts = key.split(".")
    over: dict = {}
    node = over
    for p in parts[:-1]:
        node[p] = {}
        node = node[p]
    node[parts[-1]] = value
    return merge(cfg, over)


def apply_overrides(cfg: dict, over: dict) -> dict:
    """``cfg`` with the overrides ``over`` (nested mappings, or dotted keys such as
    ``"time.t_end": 5``, values as JSON) applied: nested first, then the dotted ones."""
    nested = {k: v for k, v in over.items() if "." not in k}
    cfg = merge(cfg, nested)
    for k, v in over.items():
        if "." in k:
            # the value as given (a round trip through YAML would read 1e-09 as a string)
            cfg = _apply_dotted(cfg, k, copy.deepcopy(v))
    return cfg


def _vec(name, v, dim, finite=True):
    if not isinstance(v, list | tuple) or len(v) != dim:
        raise ParameterError(f"{name} must be a list of {dim} numbers, got {v!r}")
    return [require_finite(f"{name}[{i}]", x) for i, x in enumerate(v)]


def validate(cfg: dict) -> dict:
    """Check every value of a merged configuration; return it (raises :class:`ParameterError`).

    Geometric checks that need the grid (body inside the domain, kernel
    narrower than the grid) are made here too.
    """
    cfg = merge(DEFAULTS, {k: v for k, v in cfg.items() if not k.startswith("_")})
    dim = require_int("dim", cfg["dim"], 2, 3)
    dom = cfg["domain"]
    lower = _vec("domain.lower", dom["lower"], dim)
    upper = _vec("domain.upper", dom["upper"], dim)
    if not isinstance(dom["bc"], list | tuple) or len(dom["bc"]) != dim:
        raise ParameterError(f"domain.bc must be a list of {dim} boundary kinds, got {dom['bc']!r}")
    for a in range(dim):
        require_choice(f"domain.bc[{a}]", dom["bc"][a], ("periodic", "wall", "slip",
                                                         "inflow-outflow"))
        if upper[a] <= lower[a]:
            raise ParameterError(f"domain.upper[{a}] must be > domain.lower[{a}] = {lower[a]}, "
                                 f"got {upper[a]}")
    require_finite("domain.inflow", dom["inflow"])
    require_choice("domain.inflow_profile", dom["inflow_profile"], ("uniform", "parabolic"))
    res = require_positive("resolution", cfg["resolution"])
    n = [round((upper[a] - lower[a]) * res) for a in range(dim)]
    for a in range(dim):
        if n[a] < 4:
            raise ParameterError(
                f"resolution = {res:g} cells per metre gives {n[a]} cells along axis {a} "
                f"(domain {upper[a] - lower[a]:g} m); at least 4 are needed, so resolution >= "
                f"{4 / (upper[a] - lower[a]):g}")
        h = (upper[a] - lower[a]) / n[a]
        if abs(h * res - 1.0) > 1e-9:
            raise ParameterError(
                f"resolution must give a whole number of cells on every axis: "
                f"(upper-lower)[{a}] * resolution = {(upper[a] - lower[a]) * res}")
    n_finest = n
    n = _validate_amr(cfg, n, dim)
    fl = cfg["fluid"]
    require_positive("fluid.rho", fl["rho"])
    require_nonnegative("fluid.mu", fl["mu"])
    require_range("fluid.cfl", fl["cfl"], 0.0, 1.0, lo_open=True)
    if not isinstance(fl["advection"], str):
        raise ParameterError(f"fluid.advection must be a scheme name, got {fl['advection']!r}")
    _vec("fluid.U_inf", fl["U_inf"], dim)
    require_nonnegative("fluid.perturbation", fl["perturbation"])
    require_int("fluid.workers", fl["workers"], 1, 64)
    if fl["viscous_number"] is not None:
        require_positive("fluid.viscous_number", fl["viscous_number"])
    pt = cfg["mesh"]["patches"]
    if pt is not None:
        if not isinstance(pt, list | tuple) or len(pt) != dim:
            raise ParameterError(f"mesh.patches must be null or a list of {dim} integers, got "
                                 f"{pt!r}")
        cfg["mesh"]["patches"] = [require_int(f"mesh.patches[{a}]", pt[a], 1, n[a])
                                  for a in range(dim)]
    ib = cfg["ib"]
    require_choice("ib.kernel", ib["kernel"], KERNEL_WIDTH)
    if not isinstance(ib["projection"], bool):
        raise ParameterError(f"ib.projection must be true or false, got {ib['projection']!r}")
    require_choice("ib.deformation_velocity_time", ib["deformation_velocity_time"],
                   DEFORMATION_VELOCITY_TIMES)
    w = KERNEL_WIDTH[ib["kernel"]]
    for a in range(dim):
        if n_finest[a] < 2 * w:
            raise ParameterError(
                f"ib.kernel: {ib['kernel']} is {w} cells wide, too wide for {n[a]} cells along "
                f"axis {a} (need at least {2 * w}); raise resolution or pick a narrower kernel")
    fr = cfg["fringe"]
    if not isinstance(fr["enabled"], bool):
        raise ParameterError(f"fringe.enabled must be true or false, got {fr['enabled']!r}")
    if fr["enabled"]:
        x0 = require_range("fringe.x0", fr["x0"], lower[0], upper[0])
        require_range("fringe.x1", fr["x1"], x0, upper[0], lo_open=True)
        require_positive("fringe.sigma_max", fr["sigma_max"])
    b = cfg["body"]
    require_choice("body.type", b["type"], BODY_TYPES)
    if b["type"] == "sphere" and dim != 3:
        raise ParameterError("body.type: 'sphere' needs dim = 3")
    if b["type"] in ("cylinder", "oscillating_cylinder", "free_cylinder") and dim != 2:
        raise ParameterError(f"body.type: {b['type']!r} needs dim = 2")
    _vec("body.centre", b["centre"], dim)
    require_positive("body.diameter", b["diameter"])
    require_nonnegative("body.amplitude", b["amplitude"])
    require_positive("body.frequency", b["frequency"])
    require_positive("body.length", b["length"])
    require_positive("body.tail_beat_frequency", b["tail_beat_frequency"])
    if isinstance(b["gait"], list | tuple):
        from kinematics.curvature_law import Gait

        if len(b["gait"]) != 5:
            raise ParameterError("body.gait must be a gait name or five numbers "
                                 f"[K0, K1, K2, K3, tau_tail], got {b['gait']!r}")
        b["gait"] = [require_finite(f"body.gait[{i}]", x) for i, x in enumerate(b["gait"])]
        Gait.from_params(b["gait"])          # its own range checks, named
    else:
        from kinematics.gaits import NAMED_GAITS

        require_choice("body.gait", b["gait"], NAMED_GAITS)
    require_choice("body.profile", b["profile"], ("ibamr", "kk"))
    from kinematics.carling import BODY_KINEMATICS

    require_choice("body.kinematics", b["kinematics"], ("curvature", *BODY_KINEMATICS))
    if b["kinematics"] != "curvature" and b["type"] == "eel" and dim != 2:
        raise ParameterError(f"body.kinematics: {b['kinematics']!r} (a 2D midline) needs "
                             f"dim = 2, got {dim}")
    if not isinstance(b["ramp"], bool):
        raise ParameterError(f"body.ramp must be true or false, got {b['ramp']!r}")
    fm = cfg["frame"]
    if not isinstance(fm["enabled"], bool):
        raise ParameterError(f"frame.enabled must be true or false, got {fm['enabled']!r}")
    require_positive("frame.tau", fm["tau"])
    # what the frame needs of the body and the domain is checked where both are built
    # (IBIntegrator), before the first step
    tm = cfg["time"]
    require_positive("time.t_end", tm["t_end"])
    require_positive("time.dt_max", tm["dt_max"])
    require_range("time.cfl_hard", tm["cfl_hard"], 0.0, 2.0, lo_open=True)
    out = cfg["output"]
    for k in ("field_interval", "points_interval", "checkpoint_interval",
              "points_dense_interval", "points_dense_from"):
        require_nonnegative(f"output.{k}", out[k])
    require_int("output.field_diag_every", out["field_diag_every"], 1, None)
    if not isinstance(out["final_state"], bool):
        raise ParameterError(f"output.final_state must be true or false, got {out['final_state']!r}")
    st = out["state_times"]
    if not isinstance(st, list | tuple):
        raise ParameterError(f"output.state_times must be a list of times (s), got {st!r}")
    st = [require_range(f"output.state_times[{i}]", x, 0.0, float(tm["t_end"]), lo_open=True,
                        hi_open=True) for i, x in enumerate(st)]
    if st != sorted(set(st)):
        raise ParameterError(f"output.state_times must be strictly ascending, got {st}")
    out["state_times"] = st
    an = cfg["analysis"]
    require_positive("analysis.U_ref", an["U_ref"])
    require_nonnegative("analysis.t_avg", an["t_avg"])
    if b["type"] in AVERAGED_BODIES and float(an["t_avg"]) >= float(tm["t_end"]):
        raise ParameterError(
            f"analysis.t_avg = {float(an['t_avg']):g} s is not before time.t_end = "
            f"{float(tm['t_end']):g} s: "
            f"the force coefficients of the {b['type']} are averaged over [t_avg, t_end]; set "
            "analysis.t_avg below time.t_end (after the start-up transient)")
    if tm["max_steps"] is not None:
        limit = require_int("time.max_steps", tm["max_steps"], 1, None)
        steps, why = step_estimate(cfg)
        if steps > limit:
            raise ParameterError(
                f"the time step is at most {float(tm['t_end']) / steps:.3g} s ({why}): the run "
                f"to time.t_end = {float(tm['t_end']):g} s needs at least {steps:.3g} steps, more "
                f"than time.max_steps = {limit}; check the setting, or raise time.max_steps "
                "(null: no limit) to run it anyway")
    cfg["_n"] = n
    return cfg


#: body types whose summary averages forces over ``[analysis.t_avg, time.t_end]``
AVERAGED_BODIES = ("cylinder", "sphere", "oscillating_cylinder", "free_cylinder")


def step_estimate(cfg: dict) -> tuple[int, str]:
    """A lower bound of the number of steps of a run, and the limit that sets it.

    The step (see :mod:`ib_solver.run.simulation`) is at most ``time.dt_max``, the viscous limit
    ``viscous_number rho h^2 / (2 dim mu)`` and the convective limit ``cfl h / U`` with ``h``
    the finest spacing ``1 / resolution`` and ``U`` the speed known before the run (the sum of
    ``|fluid.U_inf|``, the inflow's peak, an oscillating body's ``2 pi f A``: speeds the flow
    keeps, held by the fringe or the inflow, or the body's own); a swimmer's deformation and
    the wakes only make the step smaller.  So the run takes about ``ceil(t_end / dt)`` steps
    or more.  ``cfg`` is a merged configuration (its values checked).
    """
    tm, fl, dom, b = cfg["time"], cfg["fluid"], cfg["domain"], cfg["body"]
    dim = int(cfg["dim"])
    h = 1.0 / float(cfg["resolution"])
    limits = {"time.dt_max": float(tm["dt_max"])}
    if fl["viscous_number"] is not None and float(fl["mu"]) > 0:
        limits["the viscous limit viscous_number rho h^2 / (2 dim mu) with fluid.rho = "
               f"{float(fl['rho']):g}, fluid.mu = {float(fl['mu']):g}, h = {h:.3g} m"] = (
            float(fl["viscous_number"]) * float(fl["rho"]) * h * h / (2 * dim * float(fl["mu"])))
    inflow = float(dom["inflow"]) * (1.5 ** (dim - 1) if dom["inflow_profile"] == "parabolic"
                                     else 1.0)
    speed = max(sum(abs(float(u)) for u in fl["U_inf"]), abs(inflow))
    if b["type"] == "oscillating_cylinder":
        speed = max(speed, 2.0 * math.pi * float(b["frequency"]) * float(b["amplitude"]))
    if speed > 0:
        limits[f"the CFL limit fluid.cfl h / U with U = {speed:g} m/s"] = (
            float(fl["cfl"]) * h / speed)
    why, dt = min(limits.items(), key=lambda kv: kv[1])
    return max(1, math.ceil(float(tm["t_end"]) / dt - 1e-9)), why


def _validate_amr(cfg: dict, n: list[int], dim: int) -> list[int]:
    """Check the ``amr`` block; return the coarsest level's cells (``n`` is the finest's)."""
    am = cfg["amr"]
    levels = require_int("amr.levels", am["levels"], 1, 5)
    ratios = am["ratios"]
    if ratios is None:
        ratios = [4] * (levels - 1)
    if not isinstance(ratios, list | tuple) or len(ratios) != levels - 1:
        raise ParameterError(f"amr.ratios must be null or a list of amr.levels - 1 = "
                             f"{levels - 1} ratios, got {ratios!r}")
    ratios = [require_int(f"amr.ratios[{k}]", r, 2, 4) for k, r in enumerate(ratios)]
    for k, r in enumerate(ratios):
        if r == 3:
            raise ParameterError(f"amr.ratios[{k}] must be 2 or 4, got 3")
    cfg["_ratios"] = ratios          # the ratios in use (null given: 4 each)
    require_positive("amr.regrid_interval", am["regrid_interval"])
    require_int("amr.tag_buffer", am["tag_buffer"], 0, 64)
    if am["reuse_tolerance"] is not None:
        require_nonnegative("amr.reuse_tolerance", am["reuse_tolerance"])
    require_int("amr.reuse_buffer", am["reuse_buffer"], 0, am["tag_buffer"])
    require_int("amr.nesting_buffer", am["nesting_buffer"], 1, 16)
    require_range("amr.efficiency", am["efficiency"], 0.0, 1.0, lo_open=True)
    require_range("amr.combine", am["combine"], 0.0, 1.0, lo_open=True)
    mn = require_int("amr.min_patch", am["min_patch"], 1, None)
    require_int("amr.max_patch", am["max_patch"], 2 * mn - 1, None)
    for key in ("regrid_projection", "tag_bodies", "point_values"):
        if not isinstance(am[key], bool):
            raise ParameterError(f"amr.{key} must be true or false, got {am[key]!r}")
    require_range("amr.tol", am["tol"], 0.0, 1e-4, lo_open=True)
    th = am["vorticity_thresholds"]
    if th is not None:
        if not isinstance(th, list | tuple) or len(th) != levels - 1:
            raise ParameterError(f"amr.vorticity_thresholds must be null or a list of "
                                 f"amr.levels - 1 = {levels - 1} values (1/s), got {th!r}")
        am["vorticity_thresholds"] = [require_nonnegative(f"amr.vorticity_thresholds[{k}]", v)
                                      for k, v in enumerate(th)]
    if levels == 1:
        return n
    total = 1
    for r in ratios:
        total *= r
    for a in range(dim):
        if n[a] % total:
            raise ParameterError(f"resolution: the finest level's {n[a]} cells along axis {a} "
                                 f"must be a multiple of prod(amr.ratios) = {total}")
    if cfg["mesh"]["patches"] is not None:
        raise ParameterError("mesh.patches sets the patches of a uniform grid; with amr.levels "
                             "> 1 the patches come from the clustering (set it to null)")
    coarse = [m // total for m in n]
    for a in range(dim):
        require_int(f"the coarsest level's cells along axis {a}", coarse[a], 4, None)
    return coarse
