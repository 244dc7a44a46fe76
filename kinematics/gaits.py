"""The gait registry: the one list of gait names that every package asks.

Named gaits (Bhalla et al. 2013, §3.3.2), in their canonical order:

``G0``
    Kern & Koumoutsakos's reference gait (fixed parameters).
``G1``
    Kern & Koumoutsakos's optimum (fixed parameters).
``G2``
    our local optimum of α from ``G0``; exists only after an optimisation.
``Gglobal``
    the best maximum of the global search; exists only after an optimisation.

The optimised gaits are read from the results of :func:`kinematics.optimise.run`
(the ``named_gaits`` of an ``optimise.json``, as a path or an already loaded dict).
Without results, :func:`recorded_gait` gives shipped values of both, with their
provenance (:data:`RECORDED_OPTIMA`): what ``python -m kinematics alpha --gait G2`` uses
when no ``--results`` is given.  The library functions below never fall back to them
silently: a pipeline that needs an optimised gait passes its own results.

User gaits are the config's ``kinematics.extra_gaits`` (``name: [K0, K1, K2, K3,
tau_tail]``); they come after the named gaits and may not reuse a named gait's name.

The workflow schema (``workflow/schemas/config.schema.yaml``) cannot ask this module
and writes the named gaits out as an enum; a test checks that the two agree.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from typing import NamedTuple

from kinematics.curvature_law import PARAM_NAMES, Gait
from undulate_shared.validation import ParameterError

#: Gaits with fixed parameters: K&K's reference (``G0``) and optimum (``G1``).
GAITS: dict[str, Gait] = {
    "G0": Gait(1.29, 0.52, 5.43, 4.28, 1.52),
    "G1": Gait(1.51, 0.48, 5.74, 2.73, 1.44),
}
#: Name of the local optimum of α from ``G0`` (:func:`kinematics.optimise.local_optimise`).
LOCAL_OPTIMUM = "G2"
#: Name of the best maximum of the global search (:func:`kinematics.optimise.global_search`).
GLOBAL_OPTIMUM = "Gglobal"
#: Gaits that exist only after an optimisation (read from its results JSON).
OPTIMISED_GAITS = (LOCAL_OPTIMUM, GLOBAL_OPTIMUM)
#: Every named gait, in the canonical order.
NAMED_GAITS = (*GAITS, *OPTIMISED_GAITS)


class RecordedGait(NamedTuple):
    """Shipped values of an optimised gait and where they come from."""

    gait: Gait
    source: str


#: Shipped values of the optimised gaits (:func:`recorded_gait`).  ``G2``: as the paper states
#: it (Bhalla et al. 2013, Sec. 3.3.2), ``(0, 0, 2 pi, 0, 1.4)``, which is also this project's
#: local optimum from G0 (alpha = 0.405219 L f in the head frame, K_i on the bound 0 or 2 pi
#: and tau_tail on its lower bound 1.4).  ``Gglobal``: the best maximum of the default
#: study's global search (config/config.yaml, de_maxiter 60, seed 20130611; its
#: optimise.json of 2026-12-20), ``(2 pi, 2 pi, 0, 0, 1.4)``, alpha = 0.790681 L f in the
#: head frame.  An optimisation's own results are read with :func:`optimised_gait`.
RECORDED_OPTIMA: dict[str, RecordedGait] = {
    LOCAL_OPTIMUM: RecordedGait(
        Gait(0.0, 0.0, 2.0 * math.pi, 0.0, 1.4),
        "Bhalla et al. 2013, Sec. 3.3.2 (the paper's G2); the default study's local optimum "
        "from G0 (alpha 0.405219 L f, head frame)"),
    GLOBAL_OPTIMUM: RecordedGait(
        Gait(2.0 * math.pi, 2.0 * math.pi, 0.0, 0.0, 1.4),
        "the default study's global search (config/config.yaml: de_maxiter 60, seed "
        "20130611), best maximum alpha 0.790681 L f, head frame"),
}

_EXTRA = "kinematics.extra_gaits"


def _extra_names(extra: Iterable | None) -> list[str]:
    """The names of ``extra`` (a mapping or an iterable of names), checked."""
    out: list[str] = []
    for name in extra or ():
        if not isinstance(name, str) or not name:
            raise ParameterError(f"{_EXTRA}: gait names must be non-empty strings, got {name!r}")
        if name in NAMED_GAITS:
            raise ParameterError(f"{_EXTRA}: {name!r} is a reserved gait name (the named gaits "
                                 f"are {', '.join(NAMED_GAITS)})")
        if name in out:
            raise ParameterError(f"{_EXTRA}: gait {name!r} is given twice")
        out.append(name)
    return out


def names(extra: Iterable | None = None) -> list[str]:
    """Every gait name: the named gaits in canonical order, then the extra gaits.

    Parameters
    ----------
    extra : mapping or iterable of str, optional
        The user gaits (``kinematics.extra_gaits``, a ``name -> parameters`` mapping,
        or just their names), in their order. Only the names are checked here.

    Returns
    -------
    list of str
        ``["G0", "G1", "G2", "Gglobal", *extra]``.

    Raises
    ------
    ParameterError
        If an extra name is a named gait's, repeated, or not a non-empty string.
    """
    return [*NAMED_GAITS, *_extra_names(extra)]


def is_named(name) -> bool:
    """True if ``name`` is one of the named gaits (``G0``, ``G1``, ``G2``, ``Gglobal``)."""
    return isinstance(name, str) and name in NAMED_GAITS


def needs_optimisation(name: str, extra: Iterable | None = None) -> bool:
    """Whether gait ``name`` exists only after an optimisation (``G2``, ``Gglobal``).

    Parameters
    ----------
    name : str
        A named gait or one of ``extra``.
    extra : mapping or iterable of str, optional
        The user gaits, as for :func:`names`; they never need an optimisation.

    Returns
    -------
    bool

    Raises
    ------
    ParameterError
        If ``name`` is not one of :func:`names` ``(extra)``.
    """
    known = names(extra)
    if not isinstance(name, str) or name not in known:
        raise ParameterError(f"gait must be one of {', '.join(known)}; got {name!r}")
    return name in OPTIMISED_GAITS


def user_gaits(extra_mapping: Mapping | None) -> dict[str, Gait]:
    """The user gaits of the config, validated.

    Parameters
    ----------
    extra_mapping : mapping or None
        ``kinematics.extra_gaits``: name -> five numbers ``[K0, K1, K2, K3, tau_tail]``,
        a mapping of those five parameter names, or a :class:`Gait`. None is none.

    Returns
    -------
    dict of str to Gait
        In the order given.

    Raises
    ------
    ParameterError
        If it is not a mapping, a name is reserved (a named gait's) or repeated, or a
        gait's parameters are invalid (the message names ``kinematics.extra_gaits`` and
        the gait).
    """
    if extra_mapping is None:
        return {}
    if not isinstance(extra_mapping, Mapping):
        raise ParameterError(f"{_EXTRA} must be a mapping name: [K0, K1, K2, K3, tau_tail], "
                             f"got {type(extra_mapping).__name__}")
    out = {}
    for name in _extra_names(extra_mapping):
        try:
            out[name] = _from_params(extra_mapping[name])
        except ParameterError as e:
            raise ParameterError(f"{_EXTRA}[{name!r}]: {e}") from None
    return out


def optimised_gait(name: str, results) -> Gait:
    """An optimised gait (``G2`` or ``Gglobal``) from an optimisation's results.

    Parameters
    ----------
    name : {"G2", "Gglobal"}
    results : path or dict
        An ``optimise.json`` (or ``.h5``) written by :mod:`kinematics.io`, or an already
        loaded results dict (with ``named_gaits``).

    Returns
    -------
    Gait

    Raises
    ------
    ParameterError
        If ``name`` is not an optimised gait, ``results`` is None, or the results do not
        hold the gait (a local-only optimisation has no ``Gglobal``).
    """
    if name not in OPTIMISED_GAITS:
        raise ParameterError(f"gait must be one of {', '.join(OPTIMISED_GAITS)} (the optimised "
                             f"gaits); got {name!r}")
    if results is None:
        raise ParameterError(f"gait {name!r} comes from an optimisation: pass "
                             "results=<optimise.json> (or take the shipped values, "
                             "recorded_gait)")
    if not isinstance(results, Mapping):
        from kinematics.io import read_optimise_results

        results = read_optimise_results(results)
    named = results.get("named_gaits", {})
    if name not in named:
        raise ParameterError(f"gait {name!r} not in the optimisation results (results has "
                             f"{', '.join(named) or 'no named gaits'})")
    return Gait.from_params(named[name]["params"])


def recorded_gait(name: str) -> RecordedGait:
    """The shipped values of an optimised gait (``G2`` or ``Gglobal``) and their source
    (:data:`RECORDED_OPTIMA`), for use without an optimisation's results.

    Raises
    ------
    ParameterError
        If ``name`` is not an optimised gait.
    """
    if name not in RECORDED_OPTIMA:
        raise ParameterError(f"gait must be one of {', '.join(RECORDED_OPTIMA)} (the optimised "
                             f"gaits with recorded values); got {name!r}")
    return RECORDED_OPTIMA[name]


def get_gait(name: str, results=None) -> Gait:
    """A named gait.

    Parameters
    ----------
    name : {"G0", "G1", "G2", "Gglobal"}
    results : path or dict, optional
        The optimisation results ``G2`` and ``Gglobal`` are read from
        (:func:`optimised_gait`); not needed for ``G0`` and ``G1``.

    Returns
    -------
    Gait

    Raises
    ------
    ParameterError
        If ``name`` is not a named gait, or it needs ``results`` that are missing or
        do not hold it.
    """
    if isinstance(name, str) and name in GAITS:
        return GAITS[name]
    if isinstance(name, str) and name in OPTIMISED_GAITS:
        return optimised_gait(name, results)
    raise ParameterError(f"gait must be one of {', '.join(NAMED_GAITS)}; got {name!r}")


def _from_params(params) -> Gait:
    if isinstance(params, Gait):
        return params
    if isinstance(params, Mapping):
        return Gait.from_params(dict(params))
    if isinstance(params, str | bytes) or not isinstance(params, Iterable):
        raise ParameterError("a gait's parameters must be five numbers "
                             f"({' '.join(PARAM_NAMES)}) or a mapping of them, got {params!r}")
    return Gait.from_params(params)


def resolve(gait, results=None, extra: Mapping | None = None) -> Gait:
    """The :class:`Gait` that ``gait`` stands for.

    Parameters
    ----------
    gait : str, Gait, sequence of 5 numbers or mapping
        A gait name (named, or one of ``extra``), a :class:`Gait`, five numbers
        ``(K0, K1, K2, K3, tau_tail)``, or a mapping of those five parameter names.
    results : path or dict, optional
        Optimisation results, needed for ``G2`` and ``Gglobal`` (:func:`optimised_gait`).
    extra : mapping, optional
        The user gaits (``kinematics.extra_gaits``, as for :func:`user_gaits`).

    Returns
    -------
    Gait

    Raises
    ------
    ParameterError
        For an unknown name (the message lists the known ones), an optimised gait
        without ``results``, or invalid parameters (named by the parameter).
    """
    if isinstance(gait, str):
        if gait in NAMED_GAITS:
            return get_gait(gait, results)
        users = user_gaits(extra)
        if gait in users:
            return users[gait]
        raise ParameterError(f"gait must be one of {', '.join(names(users))} or five numbers "
                             f"({' '.join(PARAM_NAMES)}); got {gait!r}")
    return _from_params(gait)


def resolve_all(results=None, extra: Mapping | None = None) -> dict[str, Gait]:
    """Every gait of :func:`names` ``(extra)``, resolved, in that order.

    Parameters
    ----------
    results : path or dict
        Optimisation results providing ``G2`` and ``Gglobal``.
    extra : mapping, optional
        The user gaits (``kinematics.extra_gaits``).

    Returns
    -------
    dict of str to Gait
    """
    out = {n: get_gait(n, results) for n in NAMED_GAITS}
    out.update(user_gaits(extra))
    return out
