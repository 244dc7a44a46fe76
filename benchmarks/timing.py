"""Timing helpers shared by the benchmark scripts (run as ``python benchmarks/<script>.py``)."""

import time

import numpy as np


def call_times(fn, repeats: int) -> np.ndarray:
    """Wall times [s] of ``repeats`` calls of ``fn``."""
    ts = np.empty(repeats)
    for i in range(repeats):
        t0 = time.perf_counter()
        fn()
        ts[i] = time.perf_counter() - t0
    return ts


def median_time(fn, repeats: int) -> float:
    """Median wall time [s] of ``repeats`` calls."""
    return float(np.median(call_times(fn, repeats)))


def best_time(fn, repeats: int) -> float:
    """Minimum wall time [s] of ``repeats`` calls (robust to other load on a shared machine)."""
    return float(np.min(call_times(fn, repeats)))
