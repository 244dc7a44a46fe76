"""Settings of the comparison study (the ``comparison:`` section of the config).

Every key is validated on construction; an unknown key or an out-of-range
value raises :class:`undulate_shared.validation.ParameterError` naming it.
Units are SI (the eel has ``L = 1 m``, ``f = 1 Hz``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from kinematics.frames import FRAMES
from kinematics.gaits import names as _gait_names
from undulate_shared.validation import (
    ParameterError,
    reject_unknown_keys,
    require_choice,
    require_int,
    require_nonnegative,
    require_positive,
    require_range,
)


@dataclass(frozen=True)
class ResolvedSettings:
    """Immersed-body runs (2D self-propelled eel, :mod:`ib_solver` case ``eel2d``).

    Attributes
    ----------
    resolutions : cells per metre (= per body length, L = 1 m) of the
        convergence study, >= 1 values, ascending; the finest is the one compared.
    t_end : simulated time (s); >= ``snapshot_time``.
    snapshot_time : time of the vorticity snapshot (s), the paper's ``5/f``.
    field_interval : time between field frames (s); must divide ``snapshot_time``.
    tolerance : grid-convergence tolerance on the finest grid's relative
        error of the mean swimming speed: its least-squares uncertainty with
        four or more grids, else the error implied by the two finest changes
        (:func:`comparison.convergence.study`).
    overrides : further :mod:`ib_solver` overrides (nested or dotted keys).
    box : ``lab`` -- the shipped ``eel2d[-<gait>]`` cases (periodic 8L x 4L, lab
        frame, the paper's domain); ``frame`` -- ``eel2d-frame`` (periodic 5L x 2L
        that follows the eel, a quarter of the cells; see ``VALIDATION.md``).
    sequence_from : grid sequencing -- ``None`` (every run starts from rest at t = 0),
        or one of ``resolutions`` below the finest: every finer run starts from that
        run's state at ``sequence_time`` (:mod:`ib_solver.run.sequencing`) and pays only for
        the time after it. Its speeds are those of its own grid after the switch;
        ``VALIDATION.md`` measured that the third period after a 2 : 1 switch is within
        0.3 % of an uninterrupted run, so leave three periods or more.
    sequence_time : the time of that state (s), in ``(0, t_end)``; the source run keeps
        its state at the first step at or after it (``output.state_times``).
    settle_tol : a run swims periodically (``settled`` in ``convergence.csv``) when the
        mean speed of its last full period differs from the one before by at most this,
        relative (default 0.01); ``converged`` needs every run of the gait's study settled.
        A run with fewer than two full periods is not settled.
    checkpoint_interval : simulated time (s) between checkpoints of each run (0 = none).
        A job that is stopped resumes from its folder's ``checkpoint.h5`` when it is run
        again, with the same steps as an uninterrupted run (``ib_solver``'s restart).
    points_interval : time (s) between the body-point frames over the last
        ``points_window`` of each run (``ib_solver``'s ``output.points_dense_interval``;
        0.02/f by default, 50 a period), for the period means of the thrust distribution and
        the body wave (:mod:`comparison.thrust`); the rest of the run has them every
        ``field_interval``.
    points_window : the simulated time (s) at the end of each run with those frames (one
        period by default; more costs memory and file size: ~90 bytes a point a frame).

    The figures and the wake snapshot (at ``snapshot_time``) come from
    :attr:`figure_resolution`, the finest run that starts from rest; the speeds
    compared and the convergence study use every resolution.
    """

    resolutions: tuple = (64, 96, 128)
    t_end: float = 6.0
    snapshot_time: float = 5.0
    field_interval: float = 1.0
    tolerance: float = 0.05
    overrides: dict = field(default_factory=dict)
    box: str = "lab"
    sequence_from: int | None = None
    sequence_time: float = 7.0
    checkpoint_interval: float = 0.5
    settle_tol: float = 0.01
    points_interval: float = 0.02
    points_window: float = 1.0

    def __post_init__(self):
        require_choice("comparison.resolved.box", self.box, ("lab", "frame"))
        res = tuple(require_int(f"comparison.resolved.resolutions[{i}]", r, 4, None)
                    for i, r in enumerate(self.resolutions))
        if not res or list(res) != sorted(set(res)):
            raise ParameterError("comparison.resolved.resolutions must be a non-empty strictly "
                                 f"ascending list of integers >= 4, got {list(self.resolutions)}")
        object.__setattr__(self, "resolutions", res)
        t_end = require_positive("comparison.resolved.t_end", self.t_end)
        require_range("comparison.resolved.snapshot_time", self.snapshot_time, 0.0, t_end)
        fi = require_positive("comparison.resolved.field_interval", self.field_interval)
        k = self.snapshot_time / fi
        if abs(k - round(k)) > 1e-9:
            raise ParameterError("comparison.resolved.field_interval must divide snapshot_time="
                                 f"{self.snapshot_time}, got {fi}")
        require_positive("comparison.resolved.tolerance", self.tolerance)
        require_nonnegative("comparison.resolved.checkpoint_interval", self.checkpoint_interval)
        require_positive("comparison.resolved.points_interval", self.points_interval)
        require_range("comparison.resolved.points_window", self.points_window, 0.0, None,
                      lo_open=True)
        require_range("comparison.resolved.settle_tol", self.settle_tol, 0.0, 1.0,
                      lo_open=True, hi_open=True)
        if not isinstance(self.overrides, dict):
            raise ParameterError("comparison.resolved.overrides must be a mapping")
        if self.sequence_from is not None:
            src = require_int("comparison.resolved.sequence_from", self.sequence_from, 4, None)
            if src not in res[:-1]:
                raise ParameterError("comparison.resolved.sequence_from must be one of the "
                                     f"resolutions below the finest, {list(res[:-1])}, got {src}")
            object.__setattr__(self, "sequence_from", src)
            object.__setattr__(self, "sequence_time", require_range(
                "comparison.resolved.sequence_time", self.sequence_time, 0.0, t_end,
                lo_open=True, hi_open=True))

    @property
    def finest(self) -> int:
        return self.resolutions[-1]

    @property
    def sequenced(self) -> tuple:
        """The resolutions that start from the ``sequence_from`` run's state."""
        if self.sequence_from is None:
            return ()
        return tuple(r for r in self.resolutions if r > self.sequence_from)

    @property
    def figure_resolution(self) -> int:
        """The finest resolution run from rest (the figures' and the snapshot's)."""
        return self.finest if self.sequence_from is None else self.sequence_from


#: The 3D ladder of :class:`Resolved3DSettings`: finest cells per L -> ``(amr.levels,
#: amr.ratios, amr.vorticity_thresholds)`` of the ``eel3d-amr`` case, every rung with the
#: paper's coarsest level ``L/4`` (32 x 16 x 4 cubic cells) and its tagging ``|omega| > 2 f``
#: (1/s, f = 1 Hz) on every level but the finest.  128 is the paper's hierarchy (ratios 4, 4,
#: 2); 8 (one ratio-2 level) is for the smoke study.
RUNGS_3D = {
    8: (2, (2,), (2.0,)),
    16: (2, (4,), (2.0,)),
    32: (3, (4, 2), (2.0, 2.0)),
    64: (3, (4, 4), (2.0, 2.0)),
    128: (4, (4, 4, 2), (2.0, 2.0, 2.0)),
}


@dataclass(frozen=True)
class Resolved3DSettings:
    """Immersed-body runs of the 3D self-propelled eel (:mod:`ib_solver` case ``eel3d-amr``,
    or the uniform ``eel3d``), one per gait and rung of the ladder.

    Attributes
    ----------
    enabled : run them (and list them in the tables, Figs. 10 and 11 in 3D).
    gaits : the gaits run in 3D (named gaits or ``kinematics.extra_gaits``; checked by
        :meth:`ComparisonConfig.gait_names_3d`), distinct.
    resolutions : the finest cells per L of each run, strictly ascending, each a rung of
        :data:`RUNGS_3D` (8, 16, 32, 64, 128); the finest gives the figures.
    adaptive : true: ``eel3d-amr`` with the rung's levels, ratios and thresholds (coarsest
        ``L/4``); false: the uniform ``eel3d`` at that resolution (smoke checks only: the
        uniform grid costs ``32 N^3`` cells).
    t_end : simulated time (s); >= ``snapshot_time``.
    field_interval : time between field (and body point) frames (s), 1/f by default; must
        divide ``snapshot_time``.
    snapshot_time : time of Fig. 11's isosurfaces (s), the paper's ``5/f``.
    checkpoint_interval : simulated time (s) between checkpoints (0 = none), a quarter period
        by default: a job stopped by a wall-clock limit resumes from its folder's
        ``checkpoint.h5`` when it is run again, with the steps of an uninterrupted run.
    threshold : the isosurface ``|omega| / f`` of Fig. 11 in 3D (the paper's 4).
    spacing : spacing (m) of the uniform box that Fig. 11 resamples the hierarchy onto;
        None: the finest level's.
    overrides : further :mod:`ib_solver` overrides of every 3D run (nested or dotted keys).

    The convergence tolerance and the settling test are those of ``comparison.resolved``
    (``tolerance``, ``settle_tol``).
    """

    enabled: bool = True
    gaits: tuple = ("G0",)
    resolutions: tuple = (32,)
    adaptive: bool = True
    t_end: float = 6.0
    field_interval: float = 1.0
    snapshot_time: float = 5.0
    checkpoint_interval: float = 0.25
    threshold: float = 4.0
    spacing: float | None = None
    overrides: dict = field(default_factory=dict)

    def __post_init__(self):
        p = "comparison.resolved_3d."
        for k in ("enabled", "adaptive"):
            if not isinstance(getattr(self, k), bool):
                raise ParameterError(f"{p}{k} must be true or false, got {getattr(self, k)!r}")
        if isinstance(self.gaits, str) or not isinstance(self.gaits, list | tuple):
            raise ParameterError(f"{p}gaits must be a list of gait names, got {self.gaits!r}")
        g = tuple(str(x) for x in self.gaits)
        if not g or len(set(g)) != len(g) or not all(g):
            raise ParameterError(f"{p}gaits must be distinct gait names, got {list(self.gaits)}")
        object.__setattr__(self, "gaits", g)
        if isinstance(self.resolutions, str | int | float) or not self.resolutions:
            raise ParameterError(f"{p}resolutions must be a non-empty list of rungs, got "
                                 f"{self.resolutions!r}")
        rungs = ", ".join(str(r) for r in RUNGS_3D)
        res = []
        for i, r in enumerate(self.resolutions):
            if isinstance(r, bool) or not isinstance(r, int | float) or r not in RUNGS_3D:
                raise ParameterError(f"{p}resolutions[{i}] must be one of the 3D rungs {rungs} "
                                     f"(finest cells per L, coarsest L/4), got {r!r}")
            res.append(int(r))
        if res != sorted(set(res)):
            raise ParameterError(f"{p}resolutions must be strictly ascending, got {res}")
        object.__setattr__(self, "resolutions", tuple(res))
        t_end = require_positive(p + "t_end", self.t_end)
        require_range(p + "snapshot_time", self.snapshot_time, 0.0, t_end)
        fi = require_positive(p + "field_interval", self.field_interval)
        k = self.snapshot_time / fi
        if abs(k - round(k)) > 1e-9:
            raise ParameterError(f"{p}field_interval must divide snapshot_time="
                                 f"{self.snapshot_time}, got {fi}")
        require_nonnegative(p + "checkpoint_interval", self.checkpoint_interval)
        require_positive(p + "threshold", self.threshold)
        if self.spacing is not None:
            require_positive(p + "spacing", self.spacing)
        if not isinstance(self.overrides, dict):
            raise ParameterError(f"{p}overrides must be a mapping")

    @property
    def finest(self) -> int:
        """The finest rung: Figs. 10 and 11 in 3D."""
        return self.resolutions[-1]

    @staticmethod
    def rung(resolution: int) -> tuple:
        """``(levels, ratios, vorticity_thresholds)`` of a rung (:data:`RUNGS_3D`)."""
        return RUNGS_3D[int(resolution)]


@dataclass(frozen=True)
class ReducedSettings:
    """The chain-link model matched to the eel (see :mod:`comparison.reduced`).

    Attributes
    ----------
    model : :func:`reduced_model.simulate.simulate` model (``pm`` or ``constrained``).
    N : links.
    EJ : uniform bending stiffness (N m^2); large so the body follows kappa.
    damping_time : ``delta_i = EJ * damping_time`` (s).
    K : joint penalty stiffness (N/m) of the PM model.
    drag : ``taylor`` (Eqs. 7-8, the paper's law for 100 < Re < 1e5; default) or
        ``lighthill`` (Eq. 9, linear).
    C_N : Taylor's normal drag coefficient (Eq. 7).
    min_radius : floor of the link radius, in units of L (the eel's tail tip has w = 0).
    periods : simulated periods from rest (>= 2) before the settling test.
    max_periods : the run continues 4 periods at a time up to this many until the
        per-period speed changes by less than ``tol * max(|U/(L f)|, 1e-3)``.
    tol : that relative settling tolerance.
    samples_per_period : output samples per period.
    rtol : integrator tolerance.
    max_kappa_error : largest accepted rms(kappa - kappa_target)/rms(kappa_target)
        over the last period (the body must follow kappa).
    periodic : also solve for the chain's periodic swimming state
        (:func:`reduced_model.periodic.periodic_orbit`, PM model only) from the end of the
        march and take ``U_mean`` from it (:func:`comparison.reduced.run_reduced`); the
        march still gives the time series of Fig. 10, and is the fallback (flagged) when
        the orbit does not converge or is unstable.  On by default: with the Floquet
        multipliers from an Arnoldi iteration on the accurate one-period map (the
        variational monodromy's were unreliable for this stiff chain) the four gaits of the
        default block converge and are stable (largest |mu| G0 0.922, G1 0.901, G2 0.879,
        Gglobal 0.829; the march's approach ratios 0.911, 0.899, 0.878, 0.828), their speeds
        differ from the march's last period by the march's settling error (0.4-0.9 %), at
        2.3 times the march's CPU (8.8 -> 20.4 CPU-s for the four).
    """

    model: str = "pm"
    N: int = 40
    EJ: float = 10.0
    damping_time: float = 0.01
    K: float = 1.0e5
    drag: str = "taylor"
    C_N: float = 1.0
    min_radius: float = 0.004
    periods: float = 6.0
    max_periods: float = 100.0
    tol: float = 1.0e-3
    samples_per_period: int = 50
    rtol: float = 1.0e-6
    max_kappa_error: float = 0.15
    periodic: bool = True

    def __post_init__(self):
        p = "comparison.reduced."
        require_choice(p + "model", self.model, ("pm", "constrained"))
        require_int(p + "N", self.N, 4, None)
        require_positive(p + "EJ", self.EJ)
        require_nonnegative(p + "damping_time", self.damping_time)
        require_positive(p + "K", self.K)
        require_choice(p + "drag", self.drag, ("taylor", "lighthill"))
        require_positive(p + "C_N", self.C_N)
        require_range(p + "min_radius", self.min_radius, 0.0, 0.5, lo_open=True)
        require_range(p + "periods", self.periods, 2.0, None)
        require_range(p + "max_periods", self.max_periods, self.periods, None)
        require_positive(p + "tol", self.tol)
        require_int(p + "samples_per_period", self.samples_per_period, 8, None)
        require_range(p + "rtol", self.rtol, 0.0, 0.1, lo_open=True, hi_open=True)
        require_positive(p + "max_kappa_error", self.max_kappa_error)
        if not isinstance(self.periodic, bool):
            raise ParameterError(f"{p}periodic must be true or false, got {self.periodic!r}")


@dataclass(frozen=True)
class WakeSettings:
    """Vortex detection at the snapshot (see :mod:`comparison.wake`).

    Attributes
    ----------
    threshold : |omega| level in units of f (the paper's Fig. 11 uses 4).
    min_cells : smallest vortex region (cells).
    exclusion : body exclusion distance in units of L (attached boundary layer).
    """

    threshold: float = 4.0
    min_cells: int = 4
    exclusion: float = 0.05

    def __post_init__(self):
        require_positive("comparison.wake.threshold", self.threshold)
        require_int("comparison.wake.min_cells", self.min_cells, 1, None)
        require_nonnegative("comparison.wake.exclusion", self.exclusion)


@dataclass(frozen=True)
class ComparisonConfig:
    """The whole ``comparison`` section.

    Attributes
    ----------
    gaits : gait names compared (``G0``, ``G1``, ``G2``, ``Gglobal`` or a name
        of ``kinematics.extra_gaits``); ``None`` means all of them.
    rank_frame : frame of the alpha used for the ranking (the optimiser's by default).
    """

    gaits: tuple | None = None
    rank_frame: str = "head"
    resolved: ResolvedSettings = field(default_factory=ResolvedSettings)
    resolved_3d: Resolved3DSettings = field(default_factory=Resolved3DSettings)
    reduced: ReducedSettings = field(default_factory=ReducedSettings)
    wake: WakeSettings = field(default_factory=WakeSettings)

    def __post_init__(self):
        require_choice("comparison.rank_frame", self.rank_frame, FRAMES)
        if self.gaits is not None:
            g = tuple(str(x) for x in self.gaits)
            if not g or len(set(g)) != len(g):
                raise ParameterError(f"comparison.gaits must be distinct names, got {self.gaits}")
            object.__setattr__(self, "gaits", g)

    @classmethod
    def from_dict(cls, d: dict[str, Any] | None) -> ComparisonConfig:
        d = dict(d or {})
        subs = {"resolved": ResolvedSettings, "resolved_3d": Resolved3DSettings,
                "reduced": ReducedSettings, "wake": WakeSettings}
        reject_unknown_keys("comparison", d, ["gaits", "rank_frame", *subs])
        kw: dict[str, Any] = {}
        for k, c in subs.items():
            sub = dict(d.pop(k, None) or {})
            names = [f for f in c.__dataclass_fields__]
            reject_unknown_keys(f"comparison.{k}", sub, names)
            for key in ("resolutions", "gaits"):
                if isinstance(sub.get(key), list):
                    sub[key] = tuple(sub[key])
            kw[k] = c(**sub)
        return cls(**d, **kw)

    def gait_names(self, kin_cfg: dict) -> list[str]:
        """The compared gaits, checked against the gait registry and the kinematics
        section's extra gaits (:func:`kinematics.gaits.names`)."""
        known = _gait_names(kin_cfg.get("extra_gaits"))
        if self.gaits is None:
            return known
        for g in self.gaits:
            require_choice("comparison.gaits[]", g, known)
        return list(self.gaits)

    def gait_names_3d(self, kin_cfg: dict) -> list[str]:
        """The gaits of the 3D runs (``resolved_3d.gaits``), checked as :meth:`gait_names`."""
        known = _gait_names(kin_cfg.get("extra_gaits"))
        for g in self.resolved_3d.gaits:
            require_choice("comparison.resolved_3d.gaits[]", g, known)
        return list(self.resolved_3d.gaits)


def gait_names(cfg: dict) -> list[str]:
    """Compared gait names from a whole config mapping (used by the rules)."""
    return ComparisonConfig.from_dict(cfg.get("comparison")).gait_names(cfg.get("kinematics", {}))


def is_finite_number(x) -> bool:
    try:
        return math.isfinite(float(x))
    except (TypeError, ValueError):
        return False
