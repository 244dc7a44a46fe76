"""The ``kinematics:`` section of ``config/config.yaml`` as validated settings.

Keys (all optional; defaults are those of the dataclasses):

``L``, ``f``, ``ramp``
    body length (m), frequency (Hz), tanh ramp of Eq. 55 on/off.
``alpha``
    :class:`kinematics.alpha.AlphaSettings` used by the optimiser
    (``n_s``, ``n_t``, ``n_body``, ``t0_periods``, ``gap``, ``clearance``,
    ``n_contact``, ``mass``).
``optimise``
    the other fields of :class:`kinematics.optimise.OptimiseSettings`.
``alpha_table``
    ``n_s``, ``n_t`` (resolution of the reported α) and ``n_chain`` (the
    N-point body mean reported next to the continuum one).
``gaits``
    ``frames`` (frames drawn in the midline figures), ``n_lines`` (midlines
    per period in a figure), ``vtk_frame``, ``vtk_n_s``, ``vtk_n_t``,
    ``vtk_periods`` (backbone series from ``t = 0`` written as VTKHDF).
``extra_gaits``
    ``name: [K0, K1, K2, K3, tau_tail]`` added to the table and the figures.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from kinematics import gaits as _gaits
from kinematics.alpha import AlphaSettings
from kinematics.curvature_law import Gait
from kinematics.frames import FRAMES
from kinematics.optimise import OptimiseSettings
from undulate_shared.validation import (
    ParameterError,
    reject_unknown_keys,
    require_choice,
    require_int,
    require_positive,
)

#: The keys of ``kinematics.optimise``: the fields of :class:`OptimiseSettings` but those the
#: section sets itself (``L``, ``f``, ``ramp`` and the ``alpha`` block).
OPTIMISE_KEYS = tuple(k for k in OptimiseSettings.__dataclass_fields__
                      if k not in ("L", "f", "ramp", "alpha"))


@dataclass(frozen=True)
class TableSettings:
    """Resolution of the α table: ``n_s`` (even), ``n_t`` samples, ``n_chain`` links."""

    n_s: int = 512
    n_t: int = 64
    n_chain: int = 40

    def __post_init__(self):
        AlphaSettings(n_s=self.n_s, n_t=self.n_t, n_contact=self.n_s)
        require_int("n_chain", self.n_chain, 2)


@dataclass(frozen=True)
class GaitOutputSettings:
    """Midline figures and VTKHDF backbones of each gait."""

    frames: tuple = ("head", "momentum-free")
    n_lines: int = 8
    vtk_frame: str = "momentum-free"
    vtk_n_s: int = 101
    vtk_n_t: int = 61
    vtk_periods: float = 3.0

    def __post_init__(self):
        object.__setattr__(self, "frames", tuple(self.frames))
        if not self.frames:
            raise ParameterError("gaits.frames must list at least one frame")
        for fr in self.frames:
            require_choice("gaits.frames", fr, FRAMES)
        require_int("gaits.n_lines", self.n_lines, 1, 64)
        require_choice("gaits.vtk_frame", self.vtk_frame, FRAMES)
        require_int("gaits.vtk_n_s", self.vtk_n_s, 3)
        require_int("gaits.vtk_n_t", self.vtk_n_t, 2)
        require_positive("gaits.vtk_periods", self.vtk_periods)


@dataclass(frozen=True)
class KinematicsConfig:
    """Validated ``kinematics`` config section."""

    optimise: OptimiseSettings = field(default_factory=OptimiseSettings)
    table: TableSettings = field(default_factory=TableSettings)
    gaits: GaitOutputSettings = field(default_factory=GaitOutputSettings)
    extra_gaits: dict = field(default_factory=dict)

    @classmethod
    def from_dict(cls, d: dict | None) -> KinematicsConfig:
        d = dict(d or {})
        reject_unknown_keys("kinematics", d, ("L", "f", "ramp", "alpha", "optimise",
                                              "alpha_table", "gaits", "extra_gaits"))
        opt = dict(d.get("optimise") or {})
        # L, f, ramp and alpha are keys of the section itself, not of its optimise block
        reject_unknown_keys("kinematics.optimise", opt, OPTIMISE_KEYS)
        if isinstance(d.get("alpha"), dict):
            reject_unknown_keys("kinematics.alpha", d["alpha"], AlphaSettings.__dataclass_fields__)
        for k in ("L", "f", "ramp"):
            if k in d:
                opt[k] = d[k]
        if "alpha" in d:
            opt["alpha"] = d["alpha"] or {}
        optimise = OptimiseSettings.from_dict(opt)
        tab = dict(d.get("alpha_table") or {})
        reject_unknown_keys("kinematics.alpha_table", tab, TableSettings.__dataclass_fields__)
        gs = dict(d.get("gaits") or {})
        reject_unknown_keys("kinematics.gaits", gs, GaitOutputSettings.__dataclass_fields__)
        extra = _gaits.user_gaits(d.get("extra_gaits") or {})
        return cls(optimise, TableSettings(**tab), GaitOutputSettings(**gs), extra)

    def gait_names(self) -> list[str]:
        """The named gaits and the extra gaits, in that order (:func:`kinematics.gaits.names`)."""
        return _gaits.names(self.extra_gaits)

    def gaits_from(self, results) -> dict[str, Gait]:
        """Every gait of :meth:`gait_names`, G2/Gglobal from an optimise results dict or path."""
        return _gaits.resolve_all(results, self.extra_gaits)
