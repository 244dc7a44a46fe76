"""The ``reduced_model:`` section of ``config/config.yaml`` as validated settings.

One frozen dataclass per target block (``reduced_model.fig2`` ... ``reduced_model.fig12``);
every key is optional (the defaults below), and an unknown key or an out-of-range value raises
:class:`undulate_shared.validation.ParameterError` naming ``reduced_model.<block>.<key>``.
The ranges are those of the workflow's schema (``workflow/schemas/config.schema.yaml``; a test
keeps the two in step).  :meth:`as_dict` gives the mapping the targets compute from and record
in their HDF5 files (lists as lists, values as given).

* chain-model targets (:mod:`reduced_model.targets`): :class:`Fig2Settings`,
  :class:`Fig3Settings`, :class:`Table3Settings`;
* analyses (:mod:`reduced_model.analyses`): :class:`Fig4Settings` ... :class:`Fig9Settings`,
  :class:`Fig12Settings`.

:data:`SETTINGS` maps each block name to its class; :func:`block` reads one block,
:func:`read_section` the whole section.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Any, ClassVar

from undulate_shared.validation import (
    ParameterError,
    reject_unknown_keys,
    require_choice,
    require_int,
    require_nonnegative,
    require_positive,
    require_range,
)

from .params import PRESETS
from .sweeps import METHODS

#: ``lighthill_length`` of :class:`reduced_model.params.ChainParams` (Fig. 6).
LIGHTHILL_LENGTHS = ("body", "link")


@dataclass(frozen=True)
class _Block:
    """What every block shares: reading its mapping and giving it back."""

    NAME: ClassVar[str] = ""

    @classmethod
    def from_dict(cls, d: dict[str, Any] | None):
        """The block from its config mapping (``None``: every default); unknown keys are
        errors naming the block, the key and the allowed keys."""
        d = dict(d or {})
        reject_unknown_keys(f"reduced_model.{cls.NAME}", d, [f.name for f in fields(cls)])
        return cls(**d)

    def as_dict(self) -> dict[str, Any]:
        """Every key with its value (tuples as lists), in the order of the fields."""
        out = {}
        for f in fields(self):
            v = getattr(self, f.name)
            out[f.name] = list(v) if isinstance(v, tuple) else v
        return out

    # ---- checks shared by the blocks (the message names reduced_model.<block>.<key>)
    def _key(self, key: str) -> str:
        return f"reduced_model.{self.NAME}.{key}"

    def _values(self, key: str) -> None:
        """A non-empty list of positive numbers, kept as a tuple."""
        v = getattr(self, key)
        if isinstance(v, str | bytes) or not isinstance(v, list | tuple) or not v:
            raise ParameterError(f"{self._key(key)} must be a non-empty list of numbers, got {v!r}")
        for i, x in enumerate(v):
            require_positive(f"{self._key(key)}[{i}]", x)
        object.__setattr__(self, key, tuple(v))

    def _bool(self, key: str) -> None:
        if not isinstance(getattr(self, key), bool):
            raise ParameterError(f"{self._key(key)} must be true or false, "
                                 f"got {getattr(self, key)!r}")

    def _preset(self) -> None:
        require_choice(self._key("preset"), self.preset, tuple(PRESETS))

    def _chain_run(self, samples_min: int = 4) -> None:
        """``periods`` >= 2, ``samples_per_period``, ``rtol`` in (0, 0.1)."""
        require_range(self._key("periods"), self.periods, 2.0, None)
        require_int(self._key("samples_per_period"), self.samples_per_period, samples_min)
        require_range(self._key("rtol"), self.rtol, 0.0, 0.1, lo_open=True, hi_open=True)

    def _sweep(self) -> None:
        """The settling and the workers of a sweep (Figs. 9, 12)."""
        self._chain_run()
        require_range(self._key("max_periods"), self.max_periods, 2.0, None)
        require_positive(self._key("tol"), self.tol)
        require_int(self._key("workers"), self.workers, 1, 64)
        require_choice(self._key("method"), self.method, METHODS)


# ---------------------------------------------------------------- chain-model targets
@dataclass(frozen=True)
class Fig2Settings(_Block):
    """Fig. 2: Table 1 body, Taylor drag, PM against constrained, per travelling-wave
    amplitude B (m); ``steady``: also the PM steady speed as a periodic orbit."""

    NAME: ClassVar[str] = "fig2"
    N: int = 40
    amplitudes: tuple = (0.025, 0.035)
    periods: float = 8
    samples_per_period: int = 100
    rtol: float = 1e-6
    vtk_every: int = 2
    steady: bool = True

    def __post_init__(self):
        require_int(self._key("N"), self.N, 2)
        self._values("amplitudes")
        self._chain_run()
        require_int(self._key("vtk_every"), self.vtk_every, 1)
        self._bool("steady")


@dataclass(frozen=True)
class Fig3Settings(_Block):
    """Fig. 3: Table 2 body, Lighthill drag; constrained, PM and leading order; B in m."""

    NAME: ClassVar[str] = "fig3"
    N: int = 40
    B: float = 0.00123
    periods: float = 5
    samples_per_period: int = 100
    rtol: float = 1e-6
    vtk_every: int = 2

    def __post_init__(self):
        require_int(self._key("N"), self.N, 2)
        require_positive(self._key("B"), self.B)
        self._chain_run()
        require_int(self._key("vtk_every"), self.vtk_every, 1)


@dataclass(frozen=True)
class Table3Settings(_Block):
    """Table 3: the PM power budget (W) for each Young's modulus E (Pa); B in m.
    ``method``: the steady cycle from the periodic orbit (falling back to marching
    ``periods``, flagged) or ``periods`` marched from rest."""

    NAME: ClassVar[str] = "table3"
    N: int = 40
    B: float = 0.025
    E: tuple = (0.5e4, 0.7e4, 0.2e5, 0.4e5, 0.9e5, 0.2e6)
    periods: float = 20
    samples_per_period: int = 200
    rtol: float = 1e-6
    method: str = "periodic"

    def __post_init__(self):
        require_int(self._key("N"), self.N, 2)
        require_positive(self._key("B"), self.B)
        self._values("E")
        self._chain_run()
        require_choice(self._key("method"), self.method, METHODS)


# ---------------------------------------------------------------- analyses
@dataclass(frozen=True)
class Fig4Settings(_Block):
    """Fig. 4: a rigid link under F0 cos(Omega t) and tau0 cos(Omega t + theta). SI units."""

    NAME: ClassVar[str] = "fig4"
    L: float = 0.2
    radius: float = 0.01
    F0: float = 0.01
    tau0: float = 1e-5
    Omega: float = 1.0
    n_theta: int = 13
    periods: int = 160
    samples_per_period: int = 32

    def __post_init__(self):
        require_positive(self._key("L"), self.L)
        require_positive(self._key("radius"), self.radius)
        require_nonnegative(self._key("F0"), self.F0)
        require_nonnegative(self._key("tau0"), self.tau0)
        require_positive(self._key("Omega"), self.Omega)
        require_int(self._key("n_theta"), self.n_theta, 2, 1000)
        require_int(self._key("periods"), self.periods, 2)
        require_int(self._key("samples_per_period"), self.samples_per_period, 8)


@dataclass(frozen=True)
class Fig5Settings(_Block):
    """Fig. 5: a rigid link in the travelling transverse flow of Eq. 34."""

    NAME: ClassVar[str] = "fig5"
    L: float = 0.2
    radius: float = 0.01
    A_f: float = 0.1
    f: float = 1 / (2 * math.pi)
    wavelength_over_L: float = 10.0
    periods: int = 160
    samples_per_period: int = 64

    def __post_init__(self):
        require_positive(self._key("L"), self.L)
        require_positive(self._key("radius"), self.radius)
        require_nonnegative(self._key("A_f"), self.A_f)
        require_positive(self._key("f"), self.f)
        require_positive(self._key("wavelength_over_L"), self.wavelength_over_L)
        require_int(self._key("periods"), self.periods, 2)
        require_int(self._key("samples_per_period"), self.samples_per_period, 8)


@dataclass(frozen=True)
class Fig6Settings(_Block):
    """Fig. 6: the passive 40-link body in the flow; ``E``/``delta`` None: the preset's."""

    NAME: ClassVar[str] = "fig6"
    preset: str = "table1"
    N: int = 40
    E: float | None = None
    delta: float | None = None
    lighthill_length: str = "body"
    A_f: float = 0.1
    f: float = 1 / (2 * math.pi)
    wavelength_over_L: float = 0.5
    periods: float = 10
    samples_per_period: int = 64
    rtol: float = 1e-6
    n_snapshots: int = 8

    def __post_init__(self):
        self._preset()
        require_int(self._key("N"), self.N, 2)
        for k in ("E", "delta"):
            if getattr(self, k) is not None:
                require_nonnegative(self._key(k), getattr(self, k))
        require_choice(self._key("lighthill_length"), self.lighthill_length, LIGHTHILL_LENGTHS)
        require_nonnegative(self._key("A_f"), self.A_f)
        require_positive(self._key("f"), self.f)
        require_positive(self._key("wavelength_over_L"), self.wavelength_over_L)
        require_range(self._key("periods"), self.periods, 1.0, None, lo_open=True)
        require_int(self._key("samples_per_period"), self.samples_per_period, 4)
        require_range(self._key("rtol"), self.rtol, 0.0, 0.1, lo_open=True, hi_open=True)
        require_int(self._key("n_snapshots"), self.n_snapshots, 1, 100)


@dataclass(frozen=True)
class Fig7Settings(_Block):
    """Fig. 7: modal analysis of the linear chain (``n_shapes`` is also bounded by the
    underdamped modes the analysis finds)."""

    NAME: ClassVar[str] = "fig7"
    preset: str = "table2"
    N: int = 40
    n_shapes: int = 3
    n_weights: int = 15

    def __post_init__(self):
        self._preset()
        require_int(self._key("N"), self.N, 2)
        require_int(self._key("n_shapes"), self.n_shapes, 1)
        require_int(self._key("n_weights"), self.n_weights, 1, 10000)


@dataclass(frozen=True)
class Fig8Settings(_Block):
    """Fig. 8: free-free beam modes of the PM deformation (``n_modes`` <= N - 2)."""

    NAME: ClassVar[str] = "fig8"
    preset: str = "table1"
    N: int = 40
    periods: float = 6
    samples_per_period: int = 50
    rtol: float = 1e-6
    n_modes: int = 8

    def __post_init__(self):
        self._preset()
        n = require_int(self._key("N"), self.N, 4)
        self._chain_run()
        require_int(self._key("n_modes"), self.n_modes, 1, n - 2)


@dataclass(frozen=True)
class Fig9Settings(_Block):
    """Fig. 9: U/(L f) against the forcing frequency (Hz), settled per point."""

    NAME: ClassVar[str] = "fig9"
    preset: str = "table1"
    N: int = 40
    B: float = 0.025
    freqs: tuple = (1, 2, 4, 6, 8, 10, 12, 15, 20, 25, 30, 35, 40, 50, 60)
    periods: float = 6
    max_periods: float = 30
    tol: float = 1e-3
    samples_per_period: int = 50
    rtol: float = 1e-6
    workers: int = 1
    n_insets: int = 4
    method: str = "periodic"

    def __post_init__(self):
        self._preset()
        require_int(self._key("N"), self.N, 2)
        require_positive(self._key("B"), self.B)
        self._values("freqs")
        self._sweep()
        require_int(self._key("n_insets"), self.n_insets, 0, 12)


@dataclass(frozen=True)
class Fig12Settings(_Block):
    """Fig. 12: U/(L f) and alpha against E (Pa), ``n_E`` log-spaced in [E_min, E_max]."""

    NAME: ClassVar[str] = "fig12"
    preset: str = "table1"
    N: int = 40
    B: float = 0.025
    E_min: float = 1e3
    E_max: float = 1e7
    n_E: int = 11
    periods: float = 6
    max_periods: float = 30
    tol: float = 1e-3
    samples_per_period: int = 50
    rtol: float = 1e-6
    workers: int = 1
    n_harmonics: int = 5
    method: str = "periodic"

    def __post_init__(self):
        self._preset()
        require_int(self._key("N"), self.N, 2)
        require_positive(self._key("B"), self.B)
        e_min = require_positive(self._key("E_min"), self.E_min)
        require_range(self._key("E_max"), self.E_max, e_min, None, lo_open=True)
        require_int(self._key("n_E"), self.n_E, 2, 1000)
        self._sweep()
        require_int(self._key("n_harmonics"), self.n_harmonics, 1,
                    self.samples_per_period // 2 - 1)


#: Block name -> its settings class (the keys of the ``reduced_model`` section).
SETTINGS: dict[str, type[_Block]] = {c.NAME: c for c in (
    Fig2Settings, Fig3Settings, Table3Settings, Fig4Settings, Fig5Settings, Fig6Settings,
    Fig7Settings, Fig8Settings, Fig9Settings, Fig12Settings)}


def block(name: str, cfg: dict[str, Any] | None) -> dict[str, Any]:
    """Block ``name`` of the ``reduced_model`` section read and checked, as the mapping the
    target computes from (:meth:`_Block.as_dict`)."""
    reject_unknown_keys("reduced_model", {name: cfg}, SETTINGS)
    return SETTINGS[name].from_dict(cfg).as_dict()


def read_section(d: dict[str, Any] | None) -> dict[str, _Block]:
    """The whole ``reduced_model`` section read and checked: block name -> its settings
    (the blocks it leaves out are not listed; their targets take every default)."""
    d = dict(d or {})
    reject_unknown_keys("reduced_model", d, SETTINGS)
    return {name: SETTINGS[name].from_dict(blk) for name, blk in d.items()}
