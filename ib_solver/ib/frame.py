"""The following frame: a frame translating along x that keeps a swimmer in a short box.

The grid translates along x with the velocity ``W(t)`` of a frame that keeps body 0 near
where it started, so that a swimmer needs a box only a few body lengths long instead of one
it crosses.  Everything the integrator holds (the fluid's velocity, body centres and
velocities) is relative to that frame; in it the momentum equation gains the uniform
fictitious force ``-rho dW/dt`` and the fringe relaxes the flow to ``U_inf - W`` (the
lab-frame free stream).  ``dW/dt = a`` is constant over a step (``a^n``, set at the end of the
previous step by the controller of :class:`FollowingFrame`), so ``W^{n+1} = W^n + dt a^n`` and
the frame origin's lab position advances by the same midpoint rule as a body centre,
``S^{n+1} = S^n + dt (W^n + W^{n+1}) / 2`` (:meth:`FrameState.steered`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class FollowingFrame:
    """A frame translating along x that holds body 0's centre near ``target``.

    The frame's acceleration after each step comes from a critically damped
    controller of time scale ``tau`` (s) on body 0's frame-relative x-position
    error ``e = X_c - target`` and velocity ``V`` (our choice)::

        dW/dt = 2 V / tau + e / tau^2

    so that with the body swimming steadily ``e`` and ``V`` decay like
    ``(1 + t/tau) exp(-t/tau)`` and ``W`` settles on the swimming speed; a
    steady lab-frame acceleration ``A`` of the body leaves a lag ``e = A tau^2``.
    Any ``W(t)`` gives the same continuum flow; ``tau`` of about a tail-beat
    period keeps ``W`` from following the within-period oscillation of the
    swimming speed.
    """

    target: float
    tau: float


@dataclass(frozen=True)
class FrameState:
    """The frame's velocity ``W``, its origin's lab position ``S`` and the acceleration ``a``
    of the next step, each (dim,) (m/s, m, m/s^2); all zero without a following frame."""

    W: np.ndarray
    S: np.ndarray
    a: np.ndarray

    @classmethod
    def at_rest(cls, dim: int) -> FrameState:
        return cls(np.zeros(dim), np.zeros(dim), np.zeros(dim))

    def steered(self, dt: float, frame: FollowingFrame | None, body0) -> FrameState:
        """The state after a step ``dt``: ``W`` and ``S`` advanced, and the controller's
        acceleration for the next step from body 0's state (frame-relative)."""
        W_new = self.W + dt * self.a
        S = self.S + 0.5 * dt * (self.W + W_new)
        a = self.a
        if frame is not None:
            e = float(body0.centre[0]) - frame.target
            a = np.zeros(self.W.size)
            a[0] = 2.0 * float(body0.V[0]) / frame.tau + e / frame.tau**2
        return FrameState(W_new, S, a)

    def as_dict(self) -> dict:
        return {"W": self.W.copy(), "S": self.S.copy(), "a": self.a.copy()}

    @classmethod
    def from_dict(cls, d, dim: int) -> FrameState:
        zero = np.zeros(dim)
        return cls(*(np.array(d.get(k, zero), dtype=float) for k in ("W", "S", "a")))
