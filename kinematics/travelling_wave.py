"""Travelling-wave preferred shape of the chain-link model (Bhalla et al. 2013, Eq. 11).

.. math::  y_0(x, t) = B\\cos\\Bigl(\\frac{2\\pi x}{L} - 2\\pi f t\\Bigr)

The wave runs towards +x (head at x = 0, tail at x = L) at speed ``L f``.
The *exact* curvature of the graph is
:math:`\\kappa = y_0''/(1 + y_0'^2)^{3/2}` (signed, counter-clockwise positive,
primes are ∂/∂x); the *small-amplitude* curvature is :math:`y_0''`.

The paper says only that "the preferred curvature is computed from this
preferred shape". Our choice for the chain of N links of length ``h = L/N``:
the preferred curvature κ_i of joint i (i = 1..N−1, between links i and i+1)
is the curvature of Eq. 11 at ``x_i = i h``, i.e. the joints are placed at
their rest (straight-body) abscissae.
"""

from __future__ import annotations

import math

import numpy as np

from undulate_shared.validation import require_int, require_nonnegative, require_positive


def _check(B, L, f):
    return require_nonnegative("B", B), require_positive("L", L), require_positive("f", f)


def preferred_shape(x, t, B, L, f):
    """y₀(x, t) of Eq. 11 (m); ``x`` (m) and ``t`` (s) broadcast."""
    B, L, f = _check(B, L, f)
    return B * np.cos(2 * math.pi * np.asarray(x, float) / L - 2 * math.pi * f * np.asarray(t, float))


def preferred_curvature(x, t, B, L, f, exact=False):
    """Curvature of the preferred shape at abscissae ``x`` (1/m).

    Parameters
    ----------
    x : array (m), broadcast with ``t`` (s).
    B : amplitude (m), ≥ 0.   L : body length (m).   f : frequency (Hz).
    exact : the exact curvature ``y''/(1+y'^2)^{3/2}`` if True, else ``y''``.
    """
    B, L, f = _check(B, L, f)
    k = 2 * math.pi / L
    ph = k * np.asarray(x, float) - 2 * math.pi * f * np.asarray(t, float)
    ypp = -B * k * k * np.cos(ph)
    if not exact:
        return ypp
    yp = -B * k * np.sin(ph)
    return ypp / (1.0 + yp * yp) ** 1.5


def preferred_curvature_t(x, t, B, L, f, exact=False):
    """∂κ/∂t of :func:`preferred_curvature` (1/(m s))."""
    B, L, f = _check(B, L, f)
    k, w = 2 * math.pi / L, 2 * math.pi * f
    ph = k * np.asarray(x, float) - w * np.asarray(t, float)
    ypp_t = -B * k * k * w * np.sin(ph)
    if not exact:
        return ypp_t
    yp = -B * k * np.sin(ph)
    yp_t = B * k * w * np.cos(ph)
    ypp = -B * k * k * np.cos(ph)
    g = 1.0 + yp * yp
    return ypp_t / g**1.5 - 3.0 * ypp * yp * yp_t / g**2.5


def joint_abscissae(N: int, L: float) -> np.ndarray:
    """Rest abscissae ``x_i = i L/N`` of the N−1 internal joints, shape ``(N-1,)`` (m)."""
    N = require_int("N", N, 2)
    L = require_positive("L", L)
    return np.arange(1, N) * (L / N)


def joint_curvature(N: int, t, B, L, f, exact=False) -> np.ndarray:
    """Preferred curvature κ_i of the N−1 joints of an N-link chain (1/m).

    ``t`` scalar gives shape ``(N-1,)``; ``t`` of shape ``(n_t,)`` gives
    ``(n_t, N-1)``.
    """
    x = joint_abscissae(N, L)
    t = np.asarray(t, float)
    return preferred_curvature(x, t[..., None] if t.ndim else t, B, L, f, exact)
