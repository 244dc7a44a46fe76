"""Rankings of gaits and their agreement (the paper's question, §3.3.2).

The paper's claim: the gait with the larger objective α (Eq. 24) swims
faster in the resolved flow, ``alpha(G2) > alpha(G1) > alpha(G0)`` implies
``U(G2) > U(G1) > U(G0)`` (Fig. 10). We rank each column with 1 = largest
(ties share the smallest rank, :func:`scipy.stats.rankdata` ``"min"``) and
measure agreement with Kendall's tau-b (:func:`scipy.stats.kendalltau`):
+1 for identical orderings, -1 for reversed ones, ``1 - 4 d / (n (n-1))``
for ``d`` discordant pairs without ties.
"""

from __future__ import annotations

import itertools

import numpy as np
from scipy import stats

from undulate_shared.validation import ParameterError


def ranks(values) -> np.ndarray:
    """Ranks with 1 = largest value, shape (n,) ints (NaN values get rank 0)."""
    v = np.asarray(values, float)
    out = np.zeros(v.size, int)
    ok = np.isfinite(v)
    if ok.any():
        out[ok] = stats.rankdata(-v[ok], method="min").astype(int)
    return out


def kendall_tau(a, b) -> float:
    """Kendall's tau-b between two score vectors (NaN pairs dropped; NaN if < 2 left)."""
    a = np.asarray(a, float)
    b = np.asarray(b, float)
    if a.shape != b.shape:
        raise ParameterError(f"kendall_tau needs equal shapes, got {a.shape} and {b.shape}")
    ok = np.isfinite(a) & np.isfinite(b)
    if ok.sum() < 2:
        return float("nan")
    if np.ptp(a[ok]) == 0 or np.ptp(b[ok]) == 0:
        return float("nan")
    return float(stats.kendalltau(a[ok], b[ok]).statistic)


def discordant_pairs(names, a, b) -> list[tuple[str, str]]:
    """Pairs ``(x, y)`` ordered one way by ``a`` and the other way by ``b``."""
    out = []
    for i, j in itertools.combinations(range(len(names)), 2):
        s = np.sign(a[i] - a[j]) * np.sign(b[i] - b[j])
        if s < 0:
            out.append((names[i], names[j]))
    return out


def beats(names, values, first: str, second: str) -> bool | None:
    """Whether ``values[first] > values[second]`` (None if either is missing)."""
    names = list(names)
    if first not in names or second not in names:
        return None
    v1, v2 = values[names.index(first)], values[names.index(second)]
    if not (np.isfinite(v1) and np.isfinite(v2)):
        return None
    return bool(v1 > v2)
