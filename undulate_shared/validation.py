"""Validation helpers for the frozen parameter dataclasses of every package.

Every parameter object in ``undulate`` checks its fields on construction and
raises :class:`ParameterError` naming the field and the allowed range, so that
bad input stops a run before any computation starts.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from typing import Any


class ParameterError(ValueError):
    """A parameter is outside its allowed range or of the wrong kind."""


def require_finite(name: str, value: float) -> float:
    """Return ``float(value)`` or raise if it is not a finite real number."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} must be a real number, got {value!r}") from None
    if not math.isfinite(v):
        raise ParameterError(f"{name} must be finite, got {value!r}")
    return v


def require_range(
    name: str,
    value: float,
    lo: float | None = None,
    hi: float | None = None,
    *,
    lo_open: bool = False,
    hi_open: bool = False,
) -> float:
    """Check ``lo <= value <= hi`` (or the open variants) and return the value.

    The message names the parameter and the allowed interval, e.g.
    ``"E must be in (0, inf), got -1.0"``.
    """
    v = require_finite(name, value)
    bad = (
        (lo is not None and (v < lo or (lo_open and v == lo)))
        or (hi is not None and (v > hi or (hi_open and v == hi)))
    )
    if bad:
        left = "(" if (lo_open or lo is None) else "["
        right = ")" if (hi_open or hi is None) else "]"
        lo_s = "-inf" if lo is None else f"{lo:g}"
        hi_s = "inf" if hi is None else f"{hi:g}"
        raise ParameterError(f"{name} must be in {left}{lo_s}, {hi_s}{right}, got {value!r}")
    return v


def require_positive(name: str, value: float) -> float:
    """Check ``value > 0``."""
    return require_range(name, value, 0.0, None, lo_open=True)


def require_nonnegative(name: str, value: float) -> float:
    """Check ``value >= 0``."""
    return require_range(name, value, 0.0, None)


def require_int(name: str, value: Any, lo: int | None = None, hi: int | None = None) -> int:
    """Check that ``value`` is an integer in ``[lo, hi]`` and return it."""
    if isinstance(value, bool) or not isinstance(value, int | float) or int(value) != value:
        raise ParameterError(f"{name} must be an integer, got {value!r}")
    iv = int(value)
    if (lo is not None and iv < lo) or (hi is not None and iv > hi):
        lo_s = "-inf" if lo is None else str(lo)
        hi_s = "inf" if hi is None else str(hi)
        raise ParameterError(f"{name} must be an integer in [{lo_s}, {hi_s}], got {value!r}")
    return iv


def require_choice(name: str, value: Any, choices: Iterable[Any]) -> Any:
    """Check that ``value`` is one of ``choices``."""
    choices = tuple(choices)
    if value not in choices:
        raise ParameterError(
            f"{name} must be one of {', '.join(repr(c) for c in choices)}; got {value!r}"
        )
    return value


def reject_unknown_keys(where: str, given: Mapping[str, Any], allowed: Iterable[str]) -> None:
    """Raise if ``given`` has keys that are not in ``allowed``."""
    allowed = set(allowed)
    unknown = sorted(set(given) - allowed)
    if unknown:
        raise ParameterError(
            f"unknown key(s) for {where}: {', '.join(unknown)}; "
            f"allowed: {', '.join(sorted(allowed))}"
        )


def parse_assignment(text: str) -> tuple[str, Any]:
    """Parse a ``--set name=value`` override; the value is read as YAML."""
    import yaml

    if "=" not in text:
        raise ParameterError(f"--set expects name=value, got {text!r}")
    key, raw = text.split("=", 1)
    key = key.strip()
    if not key:
        raise ParameterError(f"--set expects name=value, got {text!r}")
    return key, yaml.safe_load(raw)
