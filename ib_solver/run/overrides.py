"""A shipped case with layers of overrides: merged as a run merges them, checked, the key named.

:func:`ib_solver.run.simulation.run_case` runs a shipped case (:mod:`ib_solver.run.cases`) with
overrides in two parts, ``{"common": {...}, "case": {...}}``, each nested mappings or dotted keys
(``"time.t_end": 5``) applied nested first, then dotted, on top of
:data:`ib_solver.run.config.DEFAULTS` and the case.  The overrides a workflow hands it are
themselves built from several places of its configuration (``ib_solver.common``,
``ib_solver.eel``, ``ib_solver.cases.<name>``, the comparison's own settings and its
``overrides``).  :func:`check_run` merges them exactly as :func:`run_case` does, runs the
configuration's own validation (:func:`ib_solver.run.config.validate`: types, ranges, the
averaging window, the step count) without building anything, and when it fails names the
configuration key that set the value: every dotted key the error mentions is looked up in a
*provenance*, the map from each dotted solver key to the configuration key that set it last
(:func:`provenance`).
"""

from __future__ import annotations

import re

from ib_solver.run.config import DEFAULTS, apply_overrides, merge, validate
from undulate_shared.validation import ParameterError


def dotted(over: dict | None, prefix: str = "") -> dict:
    """``over`` flattened to dotted keys with the value each ends with when applied as
    :func:`ib_solver.run.config.apply_overrides` applies it (nested keys first, then dotted)."""
    out: dict = {}
    for k, v in sorted((over or {}).items(), key=lambda kv: "." in kv[0]):
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            out.update(dotted(v, key + "."))
        else:
            out[key] = v
    return out


def provenance(*sources) -> dict[str, str]:
    """The configuration key behind each dotted solver key.

    ``sources``: in the order they are applied, ``(prefix, overrides)`` pairs -- every key of
    ``overrides`` is then named ``<prefix>.<dotted key>`` -- or mappings ``{dotted solver key:
    configuration key}`` given as they are.  A later source wins.
    """
    out: dict[str, str] = {}
    for src in sources:
        if isinstance(src, tuple):
            prefix, over = src
            out.update({k: f"{prefix}.{k}" for k in dotted(over)})
        else:
            out.update(src)
    return out


def merged(case: str, overrides: dict | None) -> dict:
    """The configuration of shipped ``case`` with ``overrides`` (``{"common", "case"}``),
    merged as :func:`ib_solver.run.simulation.run_case` merges it (not validated)."""
    from ib_solver.run.cases import get_case

    cfg = merge(DEFAULTS, get_case(case))
    for part in ("common", "case"):
        cfg = apply_overrides(cfg, dict((overrides or {}).get(part, {}) or {}))
    return cfg


def mentioned(message: str, keys) -> list[str]:
    """The keys of ``keys`` (dotted) that ``message`` names, in the order it names them."""
    at: dict[str, int] = {}
    for k in keys:
        m = re.search(rf"(?<![\w.]){re.escape(k)}(?![\w])", message)
        if m:
            at[k] = m.start()
    return sorted(at, key=at.get)


def check_run(case: str, overrides: dict | None, origin: dict[str, str],
              where: str | None = None) -> dict:
    """Validate the run of ``case`` with ``overrides`` before it starts; return its
    configuration.

    Parameters
    ----------
    case : a shipped case (:data:`ib_solver.run.cases.CASES`).
    overrides : ``{"common": {...}, "case": {...}}`` as :func:`run_case` takes them.
    origin : the provenance of the overrides' keys (:func:`provenance`).
    where : the run, for the message (e.g. ``"case eel2d"``), or None.

    Raises
    ------
    ParameterError
        ``"<configuration key>: <the solver's message> (<where>)"``, with every configuration
        key behind a value the solver's message names; for a value no override set (the case's
        own), the message says so and lists nothing.
    """
    try:
        return validate(merged(case, overrides))
    except ParameterError as exc:
        msg = str(exc)
        keys = mentioned(msg, origin)
        m = re.match(r"unknown key\(s\) for ([\w.]+): ([^;]+);", msg)
        if m:      # an unknown key: the solver names its section ("config" at the top)
            sect = "" if m.group(1) == "config" else m.group(1) + "."
            bad = [sect + name.strip() for name in m.group(2).split(",")]
            keys = [k for k in origin if any(k == b or k.startswith(b + ".") for b in bad)]
        named = ", ".join(dict.fromkeys(origin[k] for k in keys))
        at = f" ({where})" if where else ""
        if named:
            raise ParameterError(f"{named}: {msg}{at}") from None
        raise ParameterError(f"ib_solver case {case}: {msg}{at} (a value of the shipped case "
                             "that no override sets)") from None
