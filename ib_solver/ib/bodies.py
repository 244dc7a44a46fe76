"""Immersed bodies: rigid (fixed, prescribed motion, free) and self-propelled deforming.

A body is described in its own frame by a point cloud ``q(t)`` (shape
``(n, dim)``, m) centred on its centre of mass, a deformation velocity
``q_t(t)`` (m/s, the analytic time derivative of ``q``) and constant point
volumes ``dV`` (m^dim).  In the lab frame (IBAMR ``ConstraintIBMethod``
convention, our reading of its shape-preserving position update)::

    X(t) = X_c(t) + R(t) q(t)

with the centre ``X_c`` and rotation ``R`` either prescribed (locked degrees
of freedom) or integrated from the rigid velocities that the constraint
method extracts from the fluid (free degrees of freedom).  ``q`` keeps the
body's shape exactly; the deformation velocity in the lab frame is
``R q_t``, whose net linear and angular momentum the constraint removes.

Degrees of freedom: ``free_translation`` (dim bools) and ``free_rotation``
(1 bool in 2D, 3 in 3D).  Locked ones follow :meth:`Body.prescribed`.

Bodies provided:

* :func:`cylinder` / :func:`sphere` -- rigid, fixed (all DOFs locked, at rest);
* :func:`oscillating_cylinder` -- rigid, locked, ``x_c(t) = x_0 - A sin(2 pi f t)``
  (Dütsch et al. 1998, J. Fluid Mech. 360:249: ``KC = U_max / (f D) = 2 pi A / D``);
* :func:`free_cylinder` -- rigid, every DOF free (density equal to the fluid's);
* :class:`EelBody` -- the self-propelled curvature-law eel of :mod:`kinematics`
  (IBAMR's eel2d/eel3d body), translation and rotation free; with
  :class:`kinematics.carling.CarlingKinematics` the eel of IBAMR's eel2d example (the
  midline of Carling, Williams & Bowtell 1998 on the same body).
"""

from __future__ import annotations

import math

import numpy as np

from ib_solver.ib.lagrangian import ball_lattice, centre_of_mass, disc_lattice
from undulate_shared.validation import ParameterError, require_nonnegative, require_positive


class Body:
    """A rigid body with a fixed shape; base class of every immersed body.

    Parameters
    ----------
    name : label used in diagnostics.
    q : (n, dim) point positions in the body frame, relative to the centre of mass (m).
    dV : (n,) point volumes (m^dim).
    centre : (dim,) initial centre of mass in the lab frame (m).
    free_translation, free_rotation : bools per DOF (True: free).
    angle : initial rotation angle (rad, 2D) of the body frame.
    length : characteristic length used for coefficients (diameter or body length, m).
    """

    kind = "rigid"

    def __init__(self, name, q, dV, centre, free_translation, free_rotation, angle=0.0,
                 length=1.0):
        q = np.asarray(q, dtype=float)
        self.name = name
        self.dim = q.shape[1]
        self.dV = np.asarray(dV, dtype=float)
        self._q = q - centre_of_mass(q, self.dV)
        self.centre0 = np.asarray(centre, dtype=float)
        self.angle0 = float(angle)
        self.free_translation = np.asarray(free_translation, dtype=bool)
        self.free_rotation = np.asarray(free_rotation, dtype=bool)
        self.length = float(length)

    @property
    def n_points(self) -> int:
        """Number of Lagrangian points."""
        return self.dV.size

    def shape(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Body-frame positions ``q`` (n, dim) and deformation velocity ``q_t`` (n, dim) at ``t``."""
        return self._q, np.zeros_like(self._q)

    def prescribed(self, t: float):
        """Prescribed ``(centre (dim,), velocity (dim,), angle, omega (1 or 3,))`` at ``t``."""
        nrot = 1 if self.dim == 2 else 3
        return self.centre0.copy(), np.zeros(self.dim), self.angle0, np.zeros(nrot)

    def extent(self, t: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper corners (dim,) of the body's points at ``t`` in the lab frame (m)."""
        q, _ = self.shape(t)
        c, _, _, _ = self.prescribed(t)
        X = c + q
        return X.min(axis=0), X.max(axis=0)


def cylinder(centre, diameter: float, h: float, name: str = "cylinder") -> Body:
    """Fixed rigid circular cylinder (2D disc) of ``diameter`` (m), lattice spacing ``h`` (m)."""
    require_positive("body.diameter", diameter)
    q, dV = disc_lattice((0.0, 0.0), 0.5 * diameter, h)
    return Body(name, q, dV, centre, [False, False], [False], length=diameter)


def sphere(centre, diameter: float, h: float, name: str = "sphere") -> Body:
    """Fixed rigid sphere of ``diameter`` (m) on a cubic lattice of spacing ``h`` (m)."""
    require_positive("body.diameter", diameter)
    q, dV = ball_lattice((0.0, 0.0, 0.0), 0.5 * diameter, h)
    return Body(name, q, dV, centre, [False] * 3, [False] * 3, length=diameter)


def free_cylinder(centre, diameter: float, h: float, name: str = "free_cylinder") -> Body:
    """Free rigid cylinder: every DOF free, body density equal to the fluid density."""
    require_positive("body.diameter", diameter)
    q, dV = disc_lattice((0.0, 0.0), 0.5 * diameter, h)
    return Body(name, q, dV, centre, [True, True], [True], length=diameter)


class OscillatingCylinder(Body):
    """Rigid cylinder in prescribed in-line oscillation ``x_c = x_0 - A sin(2 pi f t)``.

    Parameters
    ----------
    amplitude : A (m). frequency : f (Hz).
    """

    def __init__(self, centre, diameter, h, amplitude, frequency, name="oscillating_cylinder"):
        require_positive("body.diameter", diameter)
        self.amplitude = require_nonnegative("body.amplitude", amplitude)
        self.frequency = require_positive("body.frequency", frequency)
        q, dV = disc_lattice((0.0, 0.0), 0.5 * diameter, h)
        super().__init__(name, q, dV, centre, [False, False], [False], length=diameter)

    def prescribed(self, t):
        w = 2.0 * math.pi * self.frequency
        c = self.centre0.copy()
        c[0] -= self.amplitude * math.sin(w * t)
        v = np.array([-self.amplitude * w * math.cos(w * t), 0.0])
        return c, v, 0.0, np.zeros(1)

    def extent(self, t=0.0):
        lo, hi = super().extent(0.0)
        return lo - np.array([self.amplitude, 0.0]), hi + np.array([self.amplitude, 0.0])


def oscillating_cylinder(centre, diameter, h, amplitude, frequency):
    """Factory for :class:`OscillatingCylinder`."""
    return OscillatingCylinder(centre, diameter, h, amplitude, frequency)


class EelBody(Body):
    """Self-propelled eel (IBAMR eel2d/eel3d body), translation and rotation free.

    The backbone comes from :func:`kinematics.backbone.midline` (a curvature law; head-anchored
    frame, body along +x, swimming toward -x), or from the law's own ``midline(s, t)`` for a
    prescribed midline (:class:`kinematics.carling.CarlingKinematics`, same orientation),
    and the volume-filling lattice
    from :func:`kinematics.body.lattice`/:func:`kinematics.body.place`.  In the
    body frame ``q(t) = X_head(t) - X_c(t)`` and ``q_t = V_head - V_c`` (the
    centre's velocity removed; the constraint removes the rest of the rigid
    momentum).

    Parameters
    ----------
    law : :class:`kinematics.curvature_law.CurvatureLaw` (carries ``L``, ``f`` and the ramp), or
        :class:`kinematics.carling.CarlingKinematics` (``L``, ``f``, ``midline(s, t)``).
    h : lattice spacing (m), the grid spacing.
    dim : 2 or 3.
    centre : (dim,) initial centre of mass (m).
    profile : body profile name passed to :func:`kinematics.body.lattice`.
    n_s : unused (the midline is evaluated at the lattice sections and the two ends).
    """

    kind = "eel"

    def __init__(self, law, h, dim, centre, profile="ibamr", n_s=401, name="eel"):
        from kinematics.body import lattice

        self.law = law
        self.lattice = lattice(law.L, h, dim, profile=profile)
        self.n_s = int(n_s)
        self._s = np.concatenate([[0.0], self.lattice.sections, [law.L]])
        self._cache: dict[float, tuple[np.ndarray, np.ndarray]] = {}
        dV = np.broadcast_to(np.asarray(self.lattice.volume_element, float),
                             (len(self.lattice.s),)).copy()
        self.dV = dV
        self.dim = dim
        q0, _ = self._head_frame(0.0)
        super().__init__(name, q0, dV, centre, [True] * dim, [True] * (1 if dim == 2 else 3),
                         length=law.L)

    def _head_frame(self, t):
        from kinematics.backbone import midline
        from kinematics.body import place

        if hasattr(self.law, "midline"):       # a prescribed midline (Carling)
            state = self.law.midline(self._s, t)
        else:                                  # a curvature law: the backbone
            state = midline(self.law, self._s, t)
        X, V = place(self.lattice, state)
        return np.asarray(X, float), np.asarray(V, float)

    @property
    def midline_index(self) -> np.ndarray:
        """Indices of the points on the midline (normal offset 0), ordered head to tail:
        one per lattice section, at arclength :attr:`midline_s`."""
        on = np.all(self.lattice.offset == 0.0, axis=1)
        idx = np.nonzero(on)[0]
        return idx[np.argsort(self.lattice.s[idx], kind="stable")]

    @property
    def midline_s(self) -> np.ndarray:
        """Arclength (m) of the points :attr:`midline_index`."""
        return self.lattice.s[self.midline_index]

    def shape(self, t):
        t = float(t)
        if t not in self._cache:
            X, V = self._head_frame(t)
            w = self.dV[:, None] / self.dV.sum()
            if len(self._cache) > 8:
                self._cache.clear()
            self._cache[t] = (X - (X * w).sum(axis=0), V - (V * w).sum(axis=0))
        return self._cache[t]

    def extent(self, t=0.0):
        """Bounds of the body-frame shape over one period (sampled at 9 phases), at ``centre0``."""
        f = float(getattr(self.law, "f", 1.0))
        qs = [self._head_frame(tk)[0] for tk in np.linspace(t, t + 1.0 / f, 9)]
        w = self.dV[:, None] / self.dV.sum()
        lo = np.min([(q - (q * w).sum(0)).min(0) for q in qs], axis=0)
        hi = np.max([(q - (q * w).sum(0)).max(0) for q in qs], axis=0)
        return self.centre0 + lo, self.centre0 + hi


def check_inside(body: Body, grid, kernel_width: int) -> None:
    """Refuse a body whose kernel support leaves a non-periodic domain (or the domain at all).

    Raises
    ------
    ParameterError naming ``body.centre``.
    """
    lo, hi = body.extent(0.0)
    h = grid.dx
    margin = 0.5 * kernel_width * h + h
    for a in range(grid.dim):
        L = grid.upper[a] - grid.lower[a]
        if hi[a] - lo[a] + 2 * margin > L:
            raise ParameterError(
                f"body.centre: the body ({hi[a] - lo[a]:.4g} m) plus the kernel support does not "
                f"fit in the domain along axis {a} (length {L:.4g} m)")
        if lo[a] - margin < grid.lower[a] or hi[a] + margin > grid.upper[a]:
            raise ParameterError(
                f"body.centre: the body spans [{lo[a]:.4g}, {hi[a]:.4g}] m along axis {a}, "
                f"outside the domain [{grid.lower[a]:.4g}, {grid.upper[a]:.4g}] m "
                f"(with a kernel margin of {margin:.3g} m)")
