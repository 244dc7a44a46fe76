"""A run of the immersed-body solver: build from a configuration, step, record, write.

:class:`Simulation` owns the :class:`~ib_solver.integrator.IBIntegrator`, the
diagnostics, the output writers and the checkpoints (the solver itself knows
nothing of files).  The time step is
``dt = min(fluid.stable_dt(u), cfl * h / max|U_body|, dt_max)``, except that
the run lands on ``t_end`` without a short final step (the remaining time is
divided into ``ceil(remaining / dt)`` equal steps, see :meth:`Simulation.choose_dt`); a
function of the state only, so restarts are exact.

Outputs in ``outdir`` (each written as ``*.part`` and renamed when the run
completes, so a run that blows up or is killed leaves nothing that looks
complete): ``fields.vtkhdf`` (velocity, vorticity, pressure at cell centres),
``points.vtkhdf`` (Lagrangian points and their velocities), ``diagnostics.h5``
(time series and the summary), ``summary.json``, and ``checkpoint.h5``
(the last checkpoint; removed when the run completes).
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np

from ib_solver import checkpoint, io
from ib_solver.bodies import EelBody, OscillatingCylinder, check_inside, cylinder, free_cylinder
from ib_solver.bodies import sphere as make_sphere
from ib_solver.config import record, state_file, validate
from ib_solver.diagnostics import (
    History,
    force_coefficients,
    mean_velocity,
    oscillation_amplitude,
    period_velocities,
    recirculation_length,
    strouhal,
)
from ib_solver.grid import Grid
from ib_solver.integrator import FollowingFrame, Fringe, IBIntegrator
from ib_solver.kernels import KERNEL_WIDTH
from ib_solver.navier_stokes import INSSolver
from ib_solver.operators import max_abs


def build_grid(cfg: dict) -> Grid:
    """The MAC grid of a validated configuration."""
    dom = cfg["domain"]
    return Grid(n=tuple(cfg["_n"]), lower=tuple(map(float, dom["lower"])),
                upper=tuple(map(float, dom["upper"])), bc=tuple(dom["bc"]),
                inflow=float(dom["inflow"]), inflow_profile=dom["inflow_profile"])


def build_body(cfg: dict, h: float):
    """The body described by ``cfg['body']`` on a lattice of spacing ``h`` (or None)."""
    b = cfg["body"]
    c = [float(x) for x in b["centre"]]
    kind = b["type"]
    if kind == "none":
        return None
    if kind == "cylinder":
        return cylinder(c, b["diameter"], h)
    if kind == "sphere":
        return make_sphere(c, b["diameter"], h)
    if kind == "free_cylinder":
        return free_cylinder(c, b["diameter"], h)
    if kind == "oscillating_cylinder":
        return OscillatingCylinder(c, b["diameter"], h, b["amplitude"], b["frequency"])
    from kinematics.curvature_law import CurvatureLaw, Gait, get_gait

    if isinstance(b["gait"], list | tuple):
        gait = Gait.from_params(b["gait"])
    else:
        gait = get_gait(b["gait"], results=b["gait_results"])
    law = CurvatureLaw(gait, L=b["length"], f=b["tail_beat_frequency"], ramp=b["ramp"])
    return EelBody(law, h, cfg["dim"], c, profile=b["profile"])


def _next_multiple(t0: float, dt: float, after: bool) -> float:
    """The first multiple of ``dt`` at or after ``t0`` (strictly after it if ``after``), to
    round-off."""
    k = math.ceil(t0 / dt - 1e-9)
    if after and k * dt <= t0 + 1e-12:
        k += 1
    return k * dt


class Simulation:
    """One configured run.

    Parameters
    ----------
    config : nested mapping (validated here; see :mod:`ib_solver.config`).
    outdir : output folder, or None for no files at all (tests).
    restart : resume from ``outdir/checkpoint.h5`` if it exists.
    init_from : a checkpoint (or final state) of the same run at another resolution to
        start from (:mod:`ib_solver.regrid`); ignored when resuming from ``outdir``'s own
        checkpoint.
    """

    def __init__(self, config: dict, outdir=None, restart: bool = False, init_from=None):
        self.cfg = cfg = validate(config)
        self.dim = cfg["dim"]
        fl = cfg["fluid"]
        self.grid = build_grid(cfg)
        self.fluid = INSSolver(self.grid, fl["rho"], fl["mu"], advection=fl["advection"],
                               cfl=fl["cfl"], workers=fl["workers"])
        body = build_body(cfg, self.grid.dx)
        self.bodies = [] if body is None else [body]
        for b in self.bodies:
            check_inside(b, self.grid, KERNEL_WIDTH[cfg["ib"]["kernel"]])
        fr = cfg["fringe"]
        fringe = (Fringe(float(fr["x0"]), float(fr["x1"]), float(fr["sigma_max"]),
                         tuple(map(float, fl["U_inf"]))) if fr["enabled"] else None)
        fm = cfg["frame"]
        frame = (FollowingFrame(target=float(cfg["body"]["centre"][0]), tau=float(fm["tau"]))
                 if fm["enabled"] else None)
        self.ib = IBIntegrator(self.fluid, self.grid, self.bodies, fl["rho"],
                               kernel=cfg["ib"]["kernel"], projection=cfg["ib"]["projection"],
                               fringe=fringe, cfl_hard=cfg["time"]["cfl_hard"], frame=frame,
                               deformation_velocity_time=cfg["ib"]["deformation_velocity_time"])
        U = fl["U_inf"]
        u0 = [np.full(self.grid.face_shape(d), float(U[d])) for d in range(self.dim)]
        A = float(fl["perturbation"])
        if A > 0:
            # u_y depends on x only: discretely divergence-free.
            o, L = self.grid.face_origin(1), self.grid.upper[0] - self.grid.lower[0]
            x = o[0] + self.grid.dx * np.arange(u0[1].shape[0]) - self.grid.lower[0]
            u0[1] += (A * np.sin(2 * np.pi * x / L)).reshape((-1,) + (1,) * (self.dim - 1))
        self.ib.initialize(u0)
        self.init_from = None
        self.history = History()
        self.field_history = History()
        self.points_t: list[float] = []
        self.points_X: list[np.ndarray] = []
        out = cfg["output"]
        self.next_field = 0.0 if out["field_interval"] > 0 else math.inf
        self.next_points = 0.0 if out["points_interval"] > 0 else math.inf
        self.next_ckpt = out["checkpoint_interval"] if out["checkpoint_interval"] > 0 else math.inf
        self.outdir = None if outdir is None else Path(outdir)
        self.fields = None
        n_frames = None
        if self.outdir is not None:
            self.outdir.mkdir(parents=True, exist_ok=True)
            ck = self.outdir / "checkpoint.h5"
            if restart and ck.exists():
                n_frames = checkpoint.restore(self, ck)
                init_from = None
                # output.checkpoint_interval is run control: a resumed run may change it
                dt_ck = float(out["checkpoint_interval"])
                self.next_ckpt = (_next_multiple(self.ib.t, dt_ck, after=True) if dt_ck > 0
                                  else math.inf)
        if init_from is not None:
            self._init_from(init_from)
        # states still to keep: those after the start (a state due at or before a resumed
        # checkpoint's time was written before that checkpoint, in the same step)
        self.pending_states = [float(x) for x in out["state_times"] if x > self.ib.t + 1e-12]
        # a resumed run cannot remake a state due between its start (0, or the --init-from
        # state's time) and its checkpoint: refuse before stepping if that state is gone
        start = float(self.init_from["t"]) if self.init_from else 0.0
        for x in out["state_times"]:
            if self.outdir is not None and start < x <= self.ib.t + 1e-12 and not (
                    self._unfinished_state(x).exists()):
                raise RuntimeError(f"the state at t = {x} ({self._unfinished_state(x).name}) "
                                   f"is missing from {self.outdir}, and the checkpoint is past "
                                   "it: it was removed while the run was stopped; remove "
                                   "checkpoint.h5 to run again from the start")
        if self.outdir is not None:
            if out["field_interval"] > 0:
                h = self.grid.dx
                origin = [self.grid.lower[a] + 0.5 * h for a in range(self.dim)]
                self.fields = io.FieldSeriesWriter(
                    self.outdir / "fields.vtkhdf", origin, [h] * self.dim, self.grid.n,
                    {"velocity": self.dim, "vorticity": 1 if self.dim == 2 else 3,
                     "pressure": 1}, resume_steps=n_frames)

    def _init_from(self, path) -> None:
        from ib_solver import regrid

        self.init_from = regrid.load_into(self, path)
        t0, out = self.ib.t, self.cfg["output"]
        # the output schedule continues from t0: frames from t0 on, checkpoints after it
        for name, key, after in (("next_field", "field_interval", False),
                                 ("next_points", "points_interval", False),
                                 ("next_ckpt", "checkpoint_interval", True)):
            dt = float(out[key])
            if dt > 0:
                setattr(self, name, _next_multiple(t0, dt, after))

    def config_for_record(self) -> dict:
        """The validated configuration minus the run-control keys
        (:data:`ib_solver.config.RUN_CONTROL_KEYS`), compared on restart
        (:func:`ib_solver.config.record`)."""
        return record(self.cfg)

    # ------------------------------------------------------------------ stepping
    def choose_dt(self) -> float:
        ib, tm = self.ib, self.cfg["time"]
        dt = min(ib.stable_dt(), float(tm["dt_max"]))
        h, cfl = self.grid.dx, float(self.cfg["fluid"]["cfl"])
        for b, st in zip(self.bodies, ib.states, strict=True):
            q, q_t = b.shape(ib.t)
            rmax = float(np.sqrt((q**2).sum(axis=1)).max())
            umax = (float(np.abs(q_t).max()) + float(np.linalg.norm(st.V))
                    + float(np.linalg.norm(st.omega)) * rmax)
            if umax > 0:
                dt = min(dt, cfl * h / umax)
        # Land on t_end in equal steps: the constraint force -rho sum dU dV / dt
        # also removes the slip the previous correction left at the points (IB
        # leakage, made during the previous step), so a step shorter than the one
        # before gives a spurious force spike (Cd 3-14 instead of ~1.8 in the
        # Re 40 cylinder; a split into two steps of >= dt/2 still raised the
        # Re 200 lift by 30 % in the final step and with it the half peak-to-peak
        # Cl_amplitude by 15 %).  Dividing the remainder into n = ceil(rem/dt)
        # equal steps shortens a step by at most 1/n; n then falls by one a step and
        # the steps stay equal, unless the stable dt changes by more than ~1/n in a
        # step (median 0.01 %, 99th percentile 0.1 % a step in the Re 200 D/24 run).
        rem = float(tm["t_end"]) - ib.t
        n = max(1, math.ceil(rem / dt - 1e-9))
        return rem / n

    def record(self) -> None:
        """Append the bodies' diagnostics, and every ``output.field_diag_every`` steps the
        field diagnostics (:meth:`field_diagnostics`), to the histories.

        Centres and velocities are lab-frame; with a following frame its velocity
        ``frame_W`` and origin ``frame_S`` are recorded too."""
        ib = self.ib
        rec = {"t": ib.t}
        for i, st in enumerate(ib.states):
            centre, V = ib.lab_state(i)
            rec.update({f"b{i}_centre": centre, f"b{i}_V": V, f"b{i}_angle": st.angle,
                        f"b{i}_omega": st.omega, f"b{i}_F": st.F, f"b{i}_T": st.T})
        if ib.frame is not None:
            rec.update(frame_W=ib.W, frame_S=ib.S)
        self.history.append(**rec)
        if ib.step_index % int(self.cfg["output"]["field_diag_every"]) == 0:
            self.field_history.append(t=ib.t, **self.field_diagnostics())

    def field_diagnostics(self) -> dict:
        """``div_max`` [1/s], ``kinetic_energy`` and ``enstrophy`` of the current velocity
        (after the constraint correction: see :mod:`ib_solver.diagnostics` for why
        ``div_max`` is O(1) unless ``ib.projection`` is on)."""
        f, u = self.fluid, self.ib.u
        return {"div_max": max_abs(f.divergence(u)),
                "kinetic_energy": f.kinetic_energy(u), "enstrophy": f.enstrophy(u)}

    def cell_velocity(self) -> np.ndarray:
        """Velocity averaged to cell centres, shape (*n, dim)."""
        out = []
        for d, c in enumerate(self.ib.u):
            if self.grid.bc[d] == "periodic":
                out.append(0.5 * (c + np.roll(c, -1, axis=d)))
            else:
                sl0 = [slice(None)] * self.dim
                sl1 = [slice(None)] * self.dim
                sl0[d], sl1[d] = slice(0, -1), slice(1, None)
                out.append(0.5 * (c[tuple(sl0)] + c[tuple(sl1)]))
        return np.stack(out, axis=-1)

    def _outputs(self, force: bool = False) -> None:
        ib, out = self.ib, self.cfg["output"]
        if self.fields is not None and (ib.t >= self.next_field - 1e-12 or force):
            w = self.fluid.vorticity(ib.u)
            w = np.stack(w, axis=-1) if isinstance(w, tuple | list) else w
            self.fields.append(ib.t, {"velocity": self.cell_velocity(), "vorticity": w,
                                      "pressure": ib.p})
            while self.next_field <= ib.t + 1e-12:
                self.next_field += out["field_interval"]
        if ib.t >= self.next_points - 1e-12 and self.bodies:
            self.points_t.append(ib.t)
            self.points_X.append(np.concatenate(
                [ib.points(b, st, ib.t) for b, st in zip(self.bodies, ib.states, strict=True)]))
            while self.next_points <= ib.t + 1e-12:
                self.next_points += out["points_interval"]

    def run(self, progress: bool = True, max_steps: int | None = None) -> dict | None:
        """Step to ``time.t_end``; return the summary (None if stopped by ``max_steps``).

        ``max_steps`` stops the loop early without finishing any output (it
        stands for a killed run in the restart tests).
        """
        from tqdm import tqdm

        t_end = float(self.cfg["time"]["t_end"])
        bar = tqdm(total=t_end, initial=self.ib.t, unit="s(sim)", disable=None if progress
                   else True, file=sys.stderr, bar_format="{l_bar}{bar}| {n:.3g}/{total:.3g} "
                   "[{elapsed}<{remaining}]")
        if self.ib.step_index == 0 and not self.history.data:
            self.record()
            self._outputs()
        steps = 0
        try:
            while self.ib.t < t_end * (1 - 1e-12):
                if max_steps is not None and steps >= max_steps:
                    if self.fields is not None:
                        self.fields.close(complete=False)
                        self.fields = None
                    return None
                t0 = self.ib.t
                self.ib.step(self.choose_dt())
                steps += 1
                self.record()
                self._outputs()
                bar.update(self.ib.t - t0)
                self._keep_states()
                if self.outdir is not None and self.ib.t >= self.next_ckpt - 1e-12:
                    while self.next_ckpt <= self.ib.t + 1e-12:
                        self.next_ckpt += self.cfg["output"]["checkpoint_interval"]
                    if self.fields is not None:
                        self.fields.f.flush()
                    checkpoint.save(self, self.outdir / "checkpoint.h5")
        except BaseException:
            if self.fields is not None:
                self.fields.close(complete=False)
                self.fields = None
            raise
        finally:
            bar.close()
        summary = self.summary()
        self._finish(summary)
        return summary

    def _unfinished_state(self, time: float) -> Path:
        return self.outdir / f"unfinished_{state_file(time)}"

    def _keep_states(self) -> None:
        """Save the state for each ``output.state_times`` entry now reached.

        It is written as ``unfinished_state_t<time>.h5`` and renamed to
        ``state_t<time>.h5`` when the run finishes, like the other outputs: a workflow
        manager that removes a killed job's declared outputs then leaves it, and the
        resumed run, which starts past that time, still delivers it."""
        if self.outdir is None:
            self.pending_states.clear()
            return
        while self.pending_states and self.ib.t >= self.pending_states[0] - 1e-12:
            checkpoint.save(self, self._unfinished_state(self.pending_states.pop(0)))

    def _finish(self, summary: dict) -> None:
        if self.outdir is None:
            return
        if self.fields is not None:
            self.fields.close(complete=True)
            self.fields = None
        if self.points_X:
            pX = np.array(self.points_X)
            io.write_points(self.outdir / "points.vtkhdf", self.points_t, pX)
        series = {k: v for k, v in self.history.arrays().items()}
        series.update({f"field_{k}": v for k, v in self.field_history.arrays().items()})
        io.write_diagnostics(self.outdir / "diagnostics.h5", series, summary,
                             self.config_for_record())
        io.write_json(self.outdir / "summary.json", summary)
        if self.cfg["output"]["final_state"]:
            checkpoint.save(self, self.outdir / "final_state.h5")
        for time in self.cfg["output"]["state_times"]:
            kept = self._unfinished_state(time)
            if kept.exists():
                kept.replace(self.outdir / state_file(time))
        ck = self.outdir / "checkpoint.h5"
        if ck.exists():
            ck.unlink()

    # ------------------------------------------------------------------ summary
    def summary(self) -> dict:
        """Run summary (see :mod:`ib_solver.diagnostics`)."""
        cfg = self.cfg
        H = self.history.arrays()
        FH = self.field_history.arrays()
        t = H["t"]
        s = {"case": cfg["case"], "t_end": float(self.ib.t), "steps": int(self.ib.step_index),
             "grid": list(self.grid.n), "h": self.grid.dx, "resolution": cfg["resolution"],
             "kernel": cfg["ib"]["kernel"]}
        if FH:
            s["div_max_final"] = float(FH["div_max"][-1])
            s["kinetic_energy_final"] = float(FH["kinetic_energy"][-1])
            s["enstrophy_final"] = float(FH["enstrophy"][-1])
        if not self.bodies:
            return s
        b = self.bodies[0]
        rho, U = float(cfg["fluid"]["rho"]), float(cfg["analysis"]["U_ref"])
        s["n_points"] = b.n_points
        s["centre_final"] = H["b0_centre"][-1]
        s["velocity_final"] = H["b0_V"][-1]
        if b.kind == "eel":
            f = float(cfg["body"]["tail_beat_frequency"])
            L = float(cfg["body"]["length"])
            d = np.zeros(self.dim)
            d[0] = -1.0                          # the eel starts along +x, head toward -x
            Vm = mean_velocity(t, H["b0_V"], 1.0 / f)
            s["U_over_Uw"] = float(np.linalg.norm(Vm)) / (L * f)
            s["U_axial_over_Uw"] = float(Vm @ d) / (L * f)
            # per-period means: steady periodic swimming when they stop changing
            rows = period_velocities(t, H["b0_V"], 1.0 / f)
            s["U_over_Uw_periods"] = [r["speed"] / (L * f) for r in rows]
            s["U_axial_over_Uw_periods"] = [float(np.dot(r["V"], d)) / (L * f) for r in rows]
            if self.init_from is not None:
                s["init_from"] = self.init_from
                # the period U_over_Uw_periods[0] is (1-based); a run started from
                # another's state skips the period it starts in
                s["first_period"] = rows[0]["period"] if rows else None
            s["V_mean_last_period"] = Vm
            s["angle_final"] = float(H["b0_angle"][-1])
            return s
        m = t >= float(cfg["analysis"]["t_avg"])
        C = force_coefficients(H["b0_F"], rho, U, b.length, self.dim)
        if m.sum() < 2:
            m = t >= t[len(t) // 2]
        cd = C[m, 0]
        s["Cd"] = float(cd.mean())
        if self.dim == 2:
            cl = C[m, 1]
            s["Cl_amplitude"], s["Cl_cycles"] = oscillation_amplitude(t[m], cl)
            s["Cl_mean"] = float(cl.mean())
            unsteady = s["Cl_amplitude"] > 1e-2
            if isinstance(b, OscillatingCylinder):
                s.update(morison_fit(t[m], H["b0_V"][m, 0], H["b0_F"][m, 0], rho, b.length))
                return s
            if unsteady:
                s["St"] = strouhal(t[m], cl, b.length, U)
            else:
                s["recirculation_length"] = self.recirculation_length()
        return s

    def recirculation_length(self) -> float:
        """``L_r / D`` behind the first body from the centre-line u_x (linear in y)."""
        b, st = self.bodies[0], self.ib.states[0]
        g = self.grid
        o = g.face_origin(0)
        ux = self.ib.u[0]
        yc = float(st.centre[1])
        jf = (yc - o[1]) / g.dx
        j0 = int(math.floor(jf))
        w = jf - j0
        line = (1 - w) * ux[:, j0 % ux.shape[1]] + w * ux[:, (j0 + 1) % ux.shape[1]]
        x = o[0] + g.dx * np.arange(ux.shape[0])
        return recirculation_length(x, line, float(st.centre[0]) + 0.5 * b.length, b.length)


def morison_fit(t, V, F, rho, D) -> dict:
    """Least-squares Morison coefficients of the in-line force on a body moving with ``V(t)``.

    ``F = -(rho pi D^2 / 4) C_i dV/dt - (rho D / 2) C_d V |V|`` (per unit span).
    """
    a = np.gradient(V, t)
    A = np.stack([-(rho * math.pi * D * D / 4) * a, -(0.5 * rho * D) * V * np.abs(V)], axis=1)
    coef, *_ = np.linalg.lstsq(A, F, rcond=None)
    return {"Ci_morison": float(coef[0]), "Cd_morison": float(coef[1])}


def _apply_overrides(cfg: dict, over: dict) -> dict:
    from ib_solver.config import apply_set, merge

    nested = {k: v for k, v in over.items() if "." not in k}
    cfg = merge(cfg, nested)
    for k, v in over.items():
        if "." in k:
            cfg = apply_set(cfg, f"{k}={json.dumps(v)}")
    return cfg


def run_case(case: str, overrides: dict, outdir, gait_results=None, progress=True,
             init_from=None) -> dict:
    """Run shipped case ``case`` with ``overrides`` (``{"common": {...}, "case": {...}}``).

    Overrides are nested mappings or dotted keys (``"time.t_end": 5``).  Field
    and point output default to 20 frames over the run; the run resumes from
    ``outdir/checkpoint.h5`` if a previous attempt left one, else starts from
    ``init_from`` (a state of the same run at another resolution) if given.
    """
    from ib_solver.cases import get_case
    from ib_solver.config import DEFAULTS, merge

    cfg = merge(DEFAULTS, get_case(case))
    for part_ in ("common", "case"):
        cfg = _apply_overrides(cfg, dict((overrides or {}).get(part_, {}) or {}))
    if gait_results is not None:
        cfg["body"]["gait_results"] = str(gait_results)
    t_end = float(cfg["time"]["t_end"])
    for k in ("field_interval", "points_interval"):
        if not cfg["output"][k]:
            cfg["output"][k] = t_end / 20.0
    sim = Simulation(cfg, outdir=outdir, restart=True, init_from=init_from)
    summary = sim.run(progress=progress)
    return summary
