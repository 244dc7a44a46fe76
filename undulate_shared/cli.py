"""The command-line output convention of every ``python -m <package>`` tool.

With ``--json`` a command prints exactly one JSON object on stdout (and nothing
else there: progress bars and logs go to stderr); without it, readable text.
"""

from __future__ import annotations

import json
import math
import sys
from typing import Any

import numpy as np


def jsonable(obj: Any) -> Any:
    """``obj`` with NumPy arrays, scalars and tuples made JSON-serialisable (recursively).

    Arrays and tuples become lists, NumPy integers and booleans Python ones, floats that are
    not finite ``None`` (JSON has no NaN), dict keys strings; anything else is returned
    as it is.  Every package's JSON writer passes its object through this first.
    """
    if isinstance(obj, dict):
        return {str(k): jsonable(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return jsonable(obj.tolist())
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.floating | float):
        v = float(obj)
        return v if math.isfinite(v) else None
    if isinstance(obj, np.bool_):
        return bool(obj)
    return obj


def emit(result: dict[str, Any], as_json: bool, text: str | None = None) -> None:
    """Print ``result`` as one JSON object (``as_json``) or as readable text."""
    if as_json:
        sys.stdout.write(json.dumps(jsonable(result)) + "\n")
    else:
        if text is None:
            text = "\n".join(f"{k}: {v}" for k, v in result.items())
        sys.stdout.write(text.rstrip("\n") + "\n")


def fail(message: str, as_json: bool, code: int = 2) -> int:
    """Report an error (JSON object with ``error`` on stdout, or text on stderr)."""
    if as_json:
        sys.stdout.write(json.dumps({"error": message}) + "\n")
    sys.stderr.write(f"error: {message}\n")
    return code
