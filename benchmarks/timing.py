"""Timing helpers shared by the benchmark scripts (run as ``python benchmarks/<script>.py``).

:func:`interleaved` times several variants in rounds, the order rotated from round to round,
so that warm-up, the state one call leaves for the next and a changing load on a shared
machine fall on every variant alike; :func:`rotated_runs` calls whole runs that take their
own clocks in that order (:func:`order`).
"""

import os
import time

# One BLAS thread, as ib_solver sets it when it is imported before NumPy: the benchmarks
# import this module (and so NumPy) first, and a threaded OpenBLAS made the composite
# solves' GMRES three times slower on a busy 2-core machine (bench_amr_step on the eel,
# 2026-12-21: 0.0876 against 0.0294 s a step) -- timings made so measured BLAS contention.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import numpy as np  # noqa: E402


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


def order(names, k: int) -> list:
    """The order of ``names`` in round ``k``: rotated by ``k`` places, and reversed in every
    other cycle of ``len(names)`` rounds, so that each variant takes each place, and follows
    each other variant, equally often over ``2 len(names)`` rounds (ABBA for two)."""
    names = list(names)
    n = len(names)
    s = k % n
    out = names[s:] + names[:s]
    return out[::-1] if (k // n) % 2 else out


def interleaved(fns: dict, rounds: int, warmup: int = 1) -> dict:
    """Wall times [s] of the callables ``fns`` (name -> callable), each called once per round
    in the order :func:`order` gives, after ``warmup`` untimed rounds (Numba compilation,
    caches, plans).

    Returns
    -------
    dict
        name -> ndarray ``(rounds,)`` of wall times [s], in round order.
    """
    names = list(fns)
    for k in range(warmup):
        for name in order(names, k):
            fns[name]()
    times = {name: np.empty(rounds) for name in names}
    for k in range(rounds):
        for name in order(names, k):
            t0 = time.perf_counter()
            fns[name]()
            times[name][k] = time.perf_counter() - t0
    return times


def rotated_runs(fns: dict, rounds: int = 1, start: int = 0) -> dict:
    """The return values of ``rounds`` calls of each of the callables ``fns`` (name ->
    callable), round ``k`` in the order ``order(names, start + k)``: for whole runs that
    take their own clocks (CPU seconds) and need no warm-up of their own.  A benchmark that
    times several items (figures, points, gaits) passes the item's index as ``start``, so
    that the order rotates from item to item even with one round.

    Returns
    -------
    dict
        name -> list of the ``rounds`` return values, in round order.
    """
    names = list(fns)
    out = {name: [] for name in names}
    for k in range(rounds):
        for name in order(names, start + k):
            out[name].append(fns[name]())
    return out


def medians(times: dict) -> dict:
    """name -> median [s] of :func:`interleaved`'s times."""
    return {k: float(np.median(v)) for k, v in times.items()}


def fastest(times: dict) -> dict:
    """name -> fastest round [s] of :func:`interleaved`'s times."""
    return {k: float(np.min(v)) for k, v in times.items()}
