"""Time series recorded during a run, and averaging them over intervals.

:class:`History` appends one record per step (per body: centre, velocity, angle, angular
velocity, force and torque; with a following frame its velocity and origin) or per
``output.field_diag_every`` steps (the field measures).  :func:`interval_mean` averages a
series over ``[t0, t1]`` by the trapezoidal rule on its piecewise-linear interpolant;
:func:`full_periods` lists the whole periods a series spans.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import trapezoid


class History:
    """Append-only time series, kept as lists of floats/arrays until :meth:`arrays`."""

    def __init__(self):
        self.data: dict[str, list] = {}

    def append(self, **values) -> None:
        for k, v in values.items():
            self.data.setdefault(k, []).append(np.array(v, dtype=float))

    def arrays(self) -> dict[str, np.ndarray]:
        return {k: np.array(v) for k, v in self.data.items()}

    def __len__(self):
        return len(next(iter(self.data.values()))) if self.data else 0

    def as_state(self) -> dict[str, np.ndarray]:
        return self.arrays()

    @classmethod
    def from_state(cls, d) -> History:
        h = cls()
        h.data = {k: list(np.array(v)) for k, v in d.items()}
        return h


def interval_mean(t: np.ndarray, a: np.ndarray, t0: float, t1: float) -> np.ndarray | float:
    """Mean of the samples ``a (n,)`` or ``a (n, dim)`` at sorted times ``t (n,)`` over
    ``[t0, t1]``: the trapezoidal rule on the piecewise-linear interpolant, ends that fall
    between samples interpolated, so a linear signal is averaged exactly.

    Raises ``ValueError`` unless ``t[0] <= t0 < t1 <= t[-1]`` (to 1e-9 of the span).
    """
    t = np.asarray(t, dtype=float)
    a = np.asarray(a, dtype=float)
    tol = 1e-9 * max(abs(t1 - t0), 1.0)
    if t.size < 2 or not (t0 < t1 and t0 >= t[0] - tol and t1 <= t[-1] + tol):
        raise ValueError(f"interval [{t0}, {t1}] must lie inside the samples' span "
                         f"[{t[0] if t.size else np.nan}, {t[-1] if t.size else np.nan}]")
    t0, t1 = max(t0, t[0]), min(t1, t[-1])
    a2 = a.reshape(t.size, -1)
    ends = np.array([t0, t1])
    j = np.clip(np.searchsorted(t, ends, side="right") - 1, 0, t.size - 2)
    w = ((ends - t[j]) / (t[j + 1] - t[j]))[:, None]
    a_end = (1.0 - w) * a2[j] + w * a2[j + 1]            # linear interpolation at t0, t1
    inner = (t > t0) & (t < t1)
    tt = np.concatenate([ends[:1], t[inner], ends[1:]])
    aa = np.concatenate([a_end[:1], a2[inner], a_end[1:]])
    mean = trapezoid(aa, tt, axis=0) / (t1 - t0)
    return mean.reshape(a.shape[1:]) if a.ndim > 1 else float(mean[0])


def full_periods(t: np.ndarray, period: float) -> list[tuple[float, float]]:
    """The full periods ``[k T, (k+1) T]`` (``k`` integer) inside the samples' span ``t``."""
    t = np.asarray(t, dtype=float)
    if t.size < 2:
        return []
    k0 = math.ceil(t[0] / period - 1e-9)
    k1 = math.floor(t[-1] / period + 1e-9)
    return [(k * period, (k + 1) * period) for k in range(k0, k1)]
