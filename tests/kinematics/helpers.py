"""Test helpers: simple curvature laws with known backbones."""

import numpy as np


class ConstantCurvature:
    """κ(s, t) = k0 (1/m) for all s and t: a circular arc of radius 1/k0."""

    def __init__(self, k0, L=1.0):
        self.k0, self.L, self.f, self.ramp = float(k0), float(L), 1.0, False

    def kappa(self, s, t):
        return np.full(np.broadcast(np.asarray(s), np.asarray(t)).shape, self.k0)

    def kappa_t(self, s, t):
        return np.zeros(np.broadcast(np.asarray(s), np.asarray(t)).shape)


class BreathingArc:
    """κ(s, t) = a sin(ω t) (uniform in s): an arc whose radius changes in time."""

    def __init__(self, a=3.0, w=2.0, L=1.0):
        self.a, self.w, self.L, self.f, self.ramp = a, w, L, 1.0, False

    def kappa(self, s, t):
        return np.broadcast_to(self.a * np.sin(self.w * np.asarray(t)),
                               np.broadcast(np.asarray(s), np.asarray(t)).shape).copy()

    def kappa_t(self, s, t):
        return np.broadcast_to(self.a * self.w * np.cos(self.w * np.asarray(t)),
                               np.broadcast(np.asarray(s), np.asarray(t)).shape).copy()
