"""Settings of the gait-ranking study (issue 27): the ``ranking:`` section of the config.

Every key is validated on construction; an unknown key or an out-of-range value raises
:class:`undulate_shared.validation.ParameterError` naming it.  Units are SI (``L = 1 m``,
``f = 1 Hz``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any

from kinematics.alpha import MASS_MODELS
from undulate_shared.validation import (
    ParameterError,
    reject_unknown_keys,
    require_choice,
    require_int,
    require_nonnegative,
    require_positive,
    require_range,
)

from .elongated_body import ElongatedBodySettings
from .predictors import CHAIN_VARIANTS

#: Resolution (finest cells per L) -> ``(amr.levels, amr.ratios, amr.vorticity_thresholds)``
#: of the ``eel2d-amr`` runs, the coarsest level always ``L/4`` (32 x 16 over 8 L x 4 L).
#: 64 and 128 are the study's grids; 16 and 32 are for tests.
AMR_LADDER = {
    16: (2, (4,), (0.5,)),
    32: (3, (4, 2), (0.5, 1.0)),
    64: (3, (4, 4), (0.5, 1.0)),
    128: (4, (4, 4, 2), (0.5, 1.0, 2.0)),
    256: (4, (4, 4, 4), (0.5, 1.0, 2.0)),
}


@dataclass(frozen=True)
class RankingSettings:
    """The gait-ranking study.

    Attributes
    ----------
    enabled : add the study's target ``ranking_study`` to rule ``all`` (false by default:
        37 resolved runs are hours; ``config/ranking.yaml`` turns it on).
    n_sample : Sobol gaits ``S<i>`` (:func:`comparison.gait_design.sobol_gaits`), >= 0.
    seed : the Sobol scrambling seed.
    local_maxima : 1-based indices of the global search's local maxima run as ``Gmax<k>``
        (``global.local_maxima`` of ``optimise.json``; 1 is Gglobal, 2 is G2 there).
    gaits : the study's gaits, a subset (in order) of all of them (named, ``Gmax<k>``,
        ``kinematics.extra_gaits``, ``S<i>``); None: all.
    resolution : cells per L of every gait's resolved run (a key of :data:`AMR_LADDER`).
    fine_resolution : cells per L of the grid-to-grid check; fine_gaits : its gaits
        (at least 2 for a rank correlation; the issue asks for >= 8 spanning the speeds).
    t_end : simulated time (s) of the resolved runs; checkpoint_interval : s between
        checkpoints (a stopped run resumes from it: ``--restart``).
    settle_tol : a run swims periodically when its last two periods' mean speeds differ by
        at most this, relative.
    extend_periods : periods (of ``1/f``) a resolved run that has not settled at ``t_end``
        goes on by at a time, from its own end state (an integer >= 1); max_t_end : the
        longest (s, ``>= t_end``) such a run may go; None: ``t_end`` (no extension).  See
        :func:`comparison.ranking_runs.run_resolved_gait`.
    bootstrap : resamples of the bootstrap intervals; bootstrap_seed : their seed;
        confidence : the interval's level.
    alpha_mass : the mass model of the com and momentum-free frames of α.
    strouhal : the ``St*`` of ``U_strouhal``.
    chain_variants : the chain models run per gait (:data:`CHAIN_VARIANTS`).
    chain : overrides of ``comparison.reduced`` for the study's chains (default: the march
        only, ``periodic: false``).
    elongated_body : :class:`~comparison.elongated_body.ElongatedBodySettings` keys.
    fit_features : predictors combined by the fitted predictor ``fit_loo`` (least squares
        of the resolved speed on them, judged by leave-one-out cross-validation); [] none.
    """

    enabled: bool = False
    n_sample: int = 32
    seed: int = 20261221
    local_maxima: tuple = (3,)
    gaits: tuple | None = None
    resolution: int = 64
    fine_resolution: int = 128
    fine_gaits: tuple = ()
    t_end: float = 12.0
    checkpoint_interval: float = 0.5
    settle_tol: float = 0.01
    extend_periods: int = 4
    max_t_end: float | None = None
    bootstrap: int = 2000
    bootstrap_seed: int = 20261222
    confidence: float = 0.95
    alpha_mass: str = "ibamr2d"
    strouhal: float = 0.3
    chain_variants: tuple = CHAIN_VARIANTS
    chain: dict = field(default_factory=lambda: {"periodic": False})
    elongated_body: ElongatedBodySettings = field(default_factory=ElongatedBodySettings)
    fit_features: tuple = ("alpha_mf", "tail_amplitude", "U_ebt")

    def __post_init__(self):
        p = "ranking."
        if not isinstance(self.enabled, bool):
            raise ParameterError(f"{p}enabled must be true or false, got {self.enabled!r}")
        require_int(p + "n_sample", self.n_sample, 0)
        require_int(p + "seed", self.seed, 0)
        object.__setattr__(self, "local_maxima", tuple(
            require_int(f"{p}local_maxima[{i}]", k, 1) for i, k in enumerate(self.local_maxima)))
        if self.gaits is not None:
            g = tuple(str(x) for x in self.gaits)
            if not g or len(set(g)) != len(g):
                raise ParameterError(f"{p}gaits must be distinct names, got {self.gaits}")
            object.__setattr__(self, "gaits", g)
        ladder = ", ".join(str(r) for r in AMR_LADDER)
        for k in ("resolution", "fine_resolution"):
            v = getattr(self, k)
            if isinstance(v, bool) or v not in AMR_LADDER:
                raise ParameterError(f"{p}{k} must be one of {ladder} (cells per L), got {v!r}")
        if self.fine_resolution <= self.resolution:
            raise ParameterError(f"{p}fine_resolution must exceed resolution={self.resolution}, "
                                 f"got {self.fine_resolution}")
        fg = tuple(str(x) for x in self.fine_gaits)
        if len(set(fg)) != len(fg) or len(fg) == 1:
            raise ParameterError(f"{p}fine_gaits must be empty or >= 2 distinct names, got {fg}")
        object.__setattr__(self, "fine_gaits", fg)
        require_positive(p + "t_end", self.t_end)
        require_nonnegative(p + "checkpoint_interval", self.checkpoint_interval)
        require_range(p + "settle_tol", self.settle_tol, 0.0, 1.0, lo_open=True, hi_open=True)
        object.__setattr__(self, "extend_periods",
                           require_int(p + "extend_periods", self.extend_periods, 1))
        if self.max_t_end is not None:
            m = self.max_t_end
            if isinstance(m, bool) or not isinstance(m, int | float) or not (
                    math.isfinite(m) and m >= self.t_end):
                raise ParameterError(f"{p}max_t_end must be null (no extension) or a time (s) "
                                     f">= t_end = {self.t_end:g} and finite, got {m!r}")
            object.__setattr__(self, "max_t_end", float(m))
        require_int(p + "bootstrap", self.bootstrap, 10)
        require_int(p + "bootstrap_seed", self.bootstrap_seed, 0)
        require_range(p + "confidence", self.confidence, 0.5, 1.0, hi_open=True)
        require_choice(p + "alpha_mass", self.alpha_mass, MASS_MODELS)
        require_positive(p + "strouhal", self.strouhal)
        cv = tuple(str(v) for v in self.chain_variants)
        for v in cv:
            require_choice(p + "chain_variants[]", v, CHAIN_VARIANTS)
        object.__setattr__(self, "chain_variants", cv)
        if not isinstance(self.chain, dict):
            raise ParameterError(f"{p}chain must be a mapping of comparison.reduced keys")
        object.__setattr__(self, "fit_features", tuple(str(x) for x in self.fit_features))

    @classmethod
    def from_dict(cls, d: dict[str, Any] | None) -> RankingSettings:
        d = dict(d or {})
        names = [f for f in cls.__dataclass_fields__]
        reject_unknown_keys("ranking", d, names)
        eb = dict(d.pop("elongated_body", None) or {})
        reject_unknown_keys("ranking.elongated_body", eb,
                            list(ElongatedBodySettings.__dataclass_fields__))
        for k in ("local_maxima", "gaits", "fine_gaits", "chain_variants", "fit_features"):
            if isinstance(d.get(k), list):
                d[k] = tuple(d[k])
        return cls(**d, elongated_body=ElongatedBodySettings(**eb))

    @property
    def t_max(self) -> float:
        """The longest a resolved run may go (s): :attr:`max_t_end`, or :attr:`t_end`."""
        return self.t_end if self.max_t_end is None else self.max_t_end

    def settling_key(self) -> list:
        """What of the settling rule a resolved run depends on (in rule ``rank_resolved``'s
        ``params.run``): ``[]`` without extension (max_t_end None or t_end), else
        ``[settle_tol, extend_periods, max_t_end]``."""
        if self.t_max <= self.t_end:
            return []
        return [self.settle_tol, self.extend_periods, self.t_max]

    @staticmethod
    def amr(resolution: int) -> tuple:
        """``(levels, ratios, vorticity_thresholds)`` of a resolution (:data:`AMR_LADDER`)."""
        return AMR_LADDER[int(resolution)]

    def reduced(self, cmp_reduced=None):
        """The study's chain settings: ``comparison.reduced`` with :attr:`chain` on top.

        ``cmp_reduced``: the comparison's :class:`~comparison.config.ReducedSettings`, or its
        config mapping (read by :class:`~comparison.config.ComparisonConfig`); None: defaults.
        """
        from .config import ComparisonConfig, ReducedSettings

        if not isinstance(cmp_reduced, ReducedSettings):
            cmp_reduced = ComparisonConfig.from_dict({"reduced": cmp_reduced}).reduced
        reject_unknown_keys("ranking.chain", self.chain, list(ReducedSettings.__dataclass_fields__))
        return replace(cmp_reduced, **self.chain)
