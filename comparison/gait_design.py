"""The gaits of the ranking study (issue 27): named gaits, the other maxima of α, and a
space-filling sample of the curvature-law box.

The sample is a scrambled Sobol sequence (:class:`scipy.stats.qmc.Sobol`, fixed seed) over
``K0..K3 in [0, 2π]`` (units of 1/L) and ``tau_tail in [1.4, 1.73]`` (the bounds of
:mod:`kinematics.curvature_law`), drawn in blocks of powers of two; a point whose body
touches itself (the optimiser's self-contact test, :meth:`kinematics.alpha.Evaluator.feasible`:
parts farther apart than ``gap L`` in arclength stay ``clearance L`` apart at every time of
the evaluated period) is rejected, and drawing goes on until ``n_sample`` feasible points
are found. The same seed and settings give the same gaits on every machine.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.stats import qmc

from kinematics.alpha import AlphaSettings, Evaluator
from kinematics.curvature_law import K_BOUNDS, PARAM_NAMES, TAU_BOUNDS, Gait
from undulate_shared.validation import ParameterError, require_int

#: Lower and upper corners of the curvature-law box, in the order of ``PARAM_NAMES``.
BOX_LOWER = np.array([K_BOUNDS[0]] * 4 + [TAU_BOUNDS[0]])
BOX_UPPER = np.array([K_BOUNDS[1]] * 4 + [TAU_BOUNDS[1]])


@dataclass(frozen=True)
class SampledGait:
    """One drawn gait: its name (``S<index of the Sobol point>``), parameters, feasibility."""

    name: str
    params: tuple[float, float, float, float, float]
    index: int
    min_distance: float


def sobol_gaits(n_sample: int, seed: int, settings: AlphaSettings | None = None,
                max_draws: int = 4096) -> tuple[list[SampledGait], int]:
    """The first ``n_sample`` non-self-intersecting gaits of a scrambled Sobol sequence.

    Parameters
    ----------
    n_sample : number of feasible gaits wanted, >= 1.
    seed : seed of the scrambling (an int >= 0).
    settings : the self-contact test's settings (``gap``, ``clearance``, ``n_contact``,
        quadrature); default :class:`~kinematics.alpha.AlphaSettings` ().
    max_draws : give up (ParameterError) after this many Sobol points.

    Returns
    -------
    (gaits, n_drawn) : the feasible gaits in Sobol order, named ``S<index>`` with the
        index of the point in the sequence (so rejected points leave gaps), and the
        number of points drawn to find them.
    """
    n_sample = require_int("n_sample", n_sample, 1)
    seed = require_int("seed", seed, 0)
    settings = settings or AlphaSettings()
    ev = Evaluator(settings)
    sampler = qmc.Sobol(d=len(PARAM_NAMES), scramble=True, seed=seed)
    out: list[SampledGait] = []
    drawn = 0
    while len(out) < n_sample:
        block = max(2, 1 << int(np.ceil(np.log2(max(2, n_sample - len(out))))))
        if drawn + block > max_draws:
            raise ParameterError(f"ranking design: only {len(out)} of n_sample = {n_sample} "
                                 f"feasible gaits in {drawn} Sobol points (max_draws = {max_draws})")
        pts = qmc.scale(sampler.random(block), BOX_LOWER, BOX_UPPER)
        for k, p in enumerate(pts):
            p = tuple(float(v) for v in np.clip(p, BOX_LOWER, BOX_UPPER))
            if ev.feasible(p) and len(out) < n_sample:
                out.append(SampledGait(f"S{drawn + k}", p, drawn + k, ev.min_distance(p)))
        drawn += block
    return out, drawn


def local_maximum(results, index: int) -> Gait:
    """The ``index``-th (1-based) local maximum of α of the global search, as a :class:`Gait`.

    ``results`` is an ``optimise.json`` (path) or its loaded dict; the maxima are its
    ``global.local_maxima`` in the order the search lists them (best first).
    """
    index = require_int("ranking.local_maxima[]", index, 1)
    if not isinstance(results, dict):
        from kinematics.io import read_optimise_results

        results = read_optimise_results(results)
    maxima = (results.get("global") or {}).get("local_maxima") or []
    if index > len(maxima):
        raise ParameterError(f"ranking.local_maxima: index {index} must be in [1, {len(maxima)}] "
                             "(the global search's local maxima)")
    return Gait.from_params(maxima[index - 1]["params"])


def study_gaits(results, n_sample: int, seed: int, local_maxima=(), extra=None,
                settings: AlphaSettings | None = None) -> dict[str, Gait]:
    """Every gait of the ranking study, name -> :class:`Gait`, in the study's order.

    The named gaits (``G0, G1, G2, Gglobal``), the local maxima ``Gmax<k>`` of the global
    search for ``k`` in ``local_maxima`` (1-based, :func:`local_maximum`), the config's
    extra gaits ``extra`` (``kinematics.extra_gaits``), then the ``n_sample`` Sobol gaits
    ``S<i>`` of :func:`sobol_gaits` (``n_sample = 0``: none).
    """
    from kinematics.gaits import resolve_all

    out = dict(resolve_all(results, extra))
    for k in local_maxima:
        out[f"Gmax{int(k)}"] = local_maximum(results, k)
    n_sample = require_int("ranking.n_sample", n_sample, 0)
    if n_sample:
        for g in sobol_gaits(n_sample, seed, settings)[0]:
            out[g.name] = Gait.from_params(g.params)
    return out


def study_gait_names(n_sample: int, seed: int, local_maxima=(), extra=None,
                     settings: AlphaSettings | None = None) -> list[str]:
    """The names of :func:`study_gaits` without reading the optimisation results."""
    from kinematics.gaits import names

    n_sample = require_int("ranking.n_sample", n_sample, 0)
    sob = [g.name for g in sobol_gaits(n_sample, seed, settings)[0]] if n_sample else []
    return [*names(extra), *[f"Gmax{int(k)}" for k in local_maxima], *sob]


def gait_cli_value(name: str, gait: Gait) -> str:
    """The ``body.gait=`` value of :mod:`ib_solver` for a study gait: its name for the
    named gaits (``G0, G1, G2, Gglobal``), else ``[K0,K1,K2,K3,tau_tail]`` with each
    number as Python's ``repr`` of the float (the shortest exact form)."""
    from kinematics.gaits import NAMED_GAITS

    if name in NAMED_GAITS:
        return name
    return "[" + ",".join(repr(float(v)) for v in gait.params) + "]"
