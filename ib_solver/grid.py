"""Uniform staggered (MAC) Cartesian grid in 2D or 3D.

Conventions
-----------
* Index order is ``[x, y, (z)]``, arrays are float64 in C order.
* Cell ``i`` along axis ``a`` spans ``[lower[a] + i*dx, lower[a] + (i+1)*dx]``; the cell
  centre is at ``lower[a] + (i+1/2)*dx``. Pressure and other scalars live at cell centres,
  shape ``n``.
* Velocity component ``u[d]`` lives on the faces normal to axis ``d`` (MAC staggering):
  entry ``i`` along axis ``d`` is the *lower* face of cell ``i``, at ``lower[d] + i*dx``;
  along the other axes it is cell-centred.  Along a periodic axis ``d`` the array has ``n[d]``
  entries (the face at ``upper[d]`` is the face at ``lower[d]``); along a non-periodic axis it
  has ``n[d] + 1`` entries, the two boundary faces included.
* The discrete divergence at cell ``i`` is ``(u[i+1] - u[i]) / dx`` and the gradient of a cell
  scalar at face ``i`` is ``(p[i] - p[i-1]) / dx`` (Harlow & Welch 1965 MAC scheme).

Boundary kinds per axis (``Grid.bc``)
-------------------------------------
``"periodic"``
    both ends periodic.
``"wall"``
    no-slip, no-penetration walls at both ends (velocity zero).
``"slip"``
    free-slip walls at both ends: zero normal velocity, zero tangential stress.
``"inflow-outflow"``
    x only: inflow ``u = (U(y, z), 0, 0)`` at ``lower[0]`` with mean speed
    ``Grid.inflow``, uniform or parabolic (``Grid.inflow_profile``), and a convective
    outflow at ``upper[0]``.

Spacing must be isotropic (one ``dx`` on all axes), which keeps the Lagrangian marker spacing of
the immersed-boundary method and the regularised delta kernels simple.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from kinematics.validation import ParameterError, require_choice, require_finite, require_int

BC_KINDS = ("periodic", "wall", "slip", "inflow-outflow")
INFLOW_PROFILES = ("uniform", "parabolic")


@dataclass(frozen=True)
class Grid:
    """A uniform MAC grid on the box ``[lower, upper]``.

    Parameters
    ----------
    n : tuple of int
        Cells per axis, 2 or 3 entries, each >= 4.
    lower, upper : tuple of float
        Box corners [m]; ``upper > lower`` on every axis.
    bc : tuple of str
        Boundary kind per axis, see module docstring.  ``"inflow-outflow"`` only on axis 0.
    inflow : float
        Mean inflow speed [m/s] at ``lower[0]`` when ``bc[0] == "inflow-outflow"``; must be 0
        otherwise.
    inflow_profile : str
        ``"uniform"`` or ``"parabolic"``: ``U = inflow * prod_a 6 eta_a (1 - eta_a)`` over the
        transverse axes, ``eta_a = (x_a - lower[a]) / (upper[a] - lower[a])`` (zero on both
        sides, mean ``inflow``; the channel profile of Schäfer & Turek 1996 in 2D).
    """

    n: tuple[int, ...]
    lower: tuple[float, ...]
    upper: tuple[float, ...]
    bc: tuple[str, ...]
    inflow: float = 0.0
    inflow_profile: str = "uniform"

    def __post_init__(self):
        try:
            n = tuple(self.n)
        except TypeError:
            raise ParameterError(f"n must be a tuple of 2 or 3 integers, got {self.n!r}") from None
        if len(n) not in (2, 3):
            raise ParameterError(f"n must have 2 or 3 entries (dimension), got {self.n!r}")
        n = tuple(require_int(f"n[{a}]", v, 4, None) for a, v in enumerate(n))
        dim = len(n)
        for name in ("lower", "upper", "bc"):
            val = getattr(self, name)
            if isinstance(val, str) or len(tuple(val)) != dim:
                raise ParameterError(f"{name} must have {dim} entries like n, got {val!r}")
        lower = tuple(require_finite(f"lower[{a}]", v) for a, v in enumerate(self.lower))
        upper = tuple(require_finite(f"upper[{a}]", v) for a, v in enumerate(self.upper))
        for a in range(dim):
            if not upper[a] > lower[a]:
                raise ParameterError(
                    f"upper[{a}] must be > lower[{a}] = {lower[a]!r}, got {upper[a]!r}")
        bc = tuple(require_choice(f"bc[{a}]", b, BC_KINDS) for a, b in enumerate(self.bc))
        for a in range(1, dim):
            if bc[a] == "inflow-outflow":
                raise ParameterError(
                    f"bc[{a}] = 'inflow-outflow' is allowed on axis 0 (x) only; "
                    f"use one of 'periodic', 'wall', 'slip'")
        inflow = require_finite("inflow", self.inflow)
        if bc[0] != "inflow-outflow" and inflow != 0.0:
            raise ParameterError(
                f"inflow must be 0 unless bc[0] == 'inflow-outflow', got {self.inflow!r}")
        h = [(upper[a] - lower[a]) / n[a] for a in range(dim)]
        for a in range(1, dim):
            if abs(h[a] - h[0]) > 1e-12 * h[0]:
                raise ParameterError(
                    f"grid spacing must be isotropic: dx along axis {a} is {h[a]!r} but "
                    f"along axis 0 is {h[0]!r} (relative tolerance 1e-12); adjust n, lower or "
                    f"upper")
        object.__setattr__(self, "n", n)
        object.__setattr__(self, "lower", lower)
        object.__setattr__(self, "upper", upper)
        object.__setattr__(self, "bc", bc)
        require_choice("inflow_profile", self.inflow_profile, INFLOW_PROFILES)
        object.__setattr__(self, "inflow", inflow)

    # ------------------------------------------------------------------ properties
    @property
    def dim(self) -> int:
        """Number of space dimensions (2 or 3)."""
        return len(self.n)

    @property
    def dx(self) -> float:
        """Grid spacing [m] (same on every axis)."""
        return (self.upper[0] - self.lower[0]) / self.n[0]

    @property
    def cell_volume(self) -> float:
        """Cell volume ``dx**dim`` [m^dim]."""
        return self.dx**self.dim

    @property
    def periodic(self) -> tuple[bool, ...]:
        """Per axis, whether it is periodic."""
        return tuple(b == "periodic" for b in self.bc)

    @property
    def all_periodic(self) -> bool:
        """True when every axis is periodic (FFT path)."""
        return all(self.periodic)

    @property
    def inflow_peak(self) -> float:
        """Largest inflow speed [m/s] (``inflow`` times 1.5 per transverse axis if parabolic)."""
        if self.inflow_profile == "uniform":
            return self.inflow
        return self.inflow * 1.5 ** (self.dim - 1)

    def inflow_values(self, g: int = 0):
        """Normal velocity on the inflow faces (``x = lower[0]``) [m/s].

        A float for a uniform profile; otherwise an array over the transverse cell
        centres, with ``g`` ghost layers on each side (shape ``n[a] + 2 g`` per transverse
        axis), matching a face slab of the (padded) x-velocity.
        """
        if self.inflow_profile == "uniform":
            return self.inflow
        prof = np.ones(())
        for a in range(1, self.dim):
            eta = (np.arange(-g, self.n[a] + g) + 0.5) / self.n[a]
            prof = np.multiply.outer(prof, 6.0 * eta * (1.0 - eta))
        return self.inflow * prof

    # ------------------------------------------------------------------ layout
    def face_shape(self, d: int) -> tuple[int, ...]:
        """Shape of the velocity component ``d`` array (boundary faces included)."""
        self._check_axis(d, "d")
        return tuple(
            self.n[a] + (1 if (a == d and self.bc[a] != "periodic") else 0)
            for a in range(self.dim)
        )

    def face_origin(self, d: int) -> tuple[float, ...]:
        """Physical coordinates [m] of entry ``[0, 0, (0)]`` of component ``d``."""
        self._check_axis(d, "d")
        h = self.dx
        return tuple(self.lower[a] + (0.0 if a == d else 0.5 * h) for a in range(self.dim))

    def cell_origin(self) -> tuple[float, ...]:
        """Physical coordinates [m] of the centre of cell ``[0, 0, (0)]``."""
        return tuple(lo + 0.5 * self.dx for lo in self.lower)

    def cell_centres(self, axis: int) -> np.ndarray:
        """Cell-centre coordinates [m] along ``axis``, shape ``(n[axis],)``."""
        self._check_axis(axis, "axis")
        return self.lower[axis] + (np.arange(self.n[axis]) + 0.5) * self.dx

    def face_coords(self, d: int, axis: int) -> np.ndarray:
        """Coordinates [m] along ``axis`` of the entries of component ``d``.

        Shape ``(face_shape(d)[axis],)``.
        """
        self._check_axis(d, "d")
        self._check_axis(axis, "axis")
        m = self.face_shape(d)[axis]
        return self.face_origin(d)[axis] + np.arange(m) * self.dx

    def zeros_velocity(self) -> list[np.ndarray]:
        """A zero velocity field: list of ``dim`` face arrays."""
        return [np.zeros(self.face_shape(d)) for d in range(self.dim)]

    def zeros_cell(self) -> np.ndarray:
        """A zero cell-centred array, shape ``n``."""
        return np.zeros(self.n)

    def face_mesh(self, d: int) -> tuple[np.ndarray, ...]:
        """Coordinate arrays (``indexing="ij"``) of the component-``d`` positions [m]."""
        return np.meshgrid(*[self.face_coords(d, a) for a in range(self.dim)], indexing="ij")

    def cell_mesh(self) -> tuple[np.ndarray, ...]:
        """Coordinate arrays (``indexing="ij"``) of the cell centres [m]."""
        return np.meshgrid(*[self.cell_centres(a) for a in range(self.dim)], indexing="ij")

    def _check_axis(self, a, name):
        if not isinstance(a, int | np.integer) or not 0 <= a < self.dim:
            raise ParameterError(f"{name} must be an axis index in [0, {self.dim - 1}], got {a!r}")
