"""The physical domain: extent, periodicity and per-side boundary conditions.

A :class:`Domain` is geometry and physics only.  Its index space is the cell box of the
coarsest level (``n`` cells per axis, isotropic spacing ``dx``); levels and patches on it are
:mod:`ib_solver.mesh.hierarchy`, and data on them :mod:`ib_solver.fields`.

Conventions
-----------
* Index order is ``[x, y, (z)]``.  Cell ``i`` of a level of spacing ``h`` along axis ``a``
  spans ``[lower[a] + i h, lower[a] + (i + 1) h]``; scalars (pressure) live at cell centres.
* Velocity component ``u[d]`` lives on the faces normal to axis ``d`` (MAC staggering): face
  ``i`` along ``d`` is the *lower* face of cell ``i``, at ``lower[d] + i h``; along the other
  axes it is cell-centred.
* The discrete divergence at cell ``i`` is ``(u[i+1] - u[i]) / h`` and the gradient of a cell
  scalar at face ``i`` is ``(p[i] - p[i-1]) / h`` (Harlow & Welch 1965 MAC scheme).

Boundary kinds per axis (``Domain.bc``) and per side (:meth:`Domain.side`)
--------------------------------------------------------------------------
``"periodic"``
    both ends periodic (sides ``"periodic"``).
``"wall"``
    no-slip, no-penetration walls at both ends (velocity zero; sides ``"wall"``).
``"slip"``
    free-slip walls at both ends: zero normal velocity, zero tangential stress.
``"inflow-outflow"``
    x only: inflow ``u = (U(y, z), 0, 0)`` at ``lower[0]`` (side ``"inflow"``) with mean
    speed ``Domain.inflow``, uniform or parabolic (``Domain.inflow_profile``), and a
    convective outflow at ``upper[0]`` (side ``"outflow"``).

Spacing must be isotropic (one ``dx`` on all axes), which keeps the Lagrangian marker spacing of
the immersed-boundary method and the regularised delta kernels simple.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ib_solver.mesh.box import Box
from undulate_shared.validation import ParameterError, require_choice, require_finite, require_int

BC_KINDS = ("periodic", "wall", "slip", "inflow-outflow")
INFLOW_PROFILES = ("uniform", "parabolic")


@dataclass(frozen=True)
class Domain:
    """The physical box ``[lower, upper]``, its boundary conditions and its coarsest cells.

    Parameters
    ----------
    n : tuple of int
        Cells per axis of the coarsest level (level 0), 2 or 3 entries, each >= 4.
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
        """Spacing [m] of the coarsest level (the same on every axis)."""
        return (self.upper[0] - self.lower[0]) / self.n[0]

    @property
    def periodic(self) -> tuple[bool, ...]:
        """Per axis, whether it is periodic."""
        return tuple(b == "periodic" for b in self.bc)

    @property
    def all_periodic(self) -> bool:
        """True when every axis is periodic."""
        return all(self.periodic)

    @property
    def index_box(self) -> Box:
        """The cells of the coarsest level, ``0 <= i < n``."""
        return Box.from_shape(self.n)

    @property
    def period(self) -> tuple[int, ...]:
        """Cells of the coarsest level per periodic axis (0 on a bounded axis)."""
        return tuple(m if p else 0 for m, p in zip(self.n, self.periodic, strict=True))

    def side(self, axis: int, upper: bool) -> str:
        """Boundary kind of one side: ``"periodic"``, ``"wall"``, ``"slip"``, ``"inflow"``
        (the lower x side of ``"inflow-outflow"``) or ``"outflow"`` (its upper side)."""
        kind = self.bc[axis]
        if kind == "inflow-outflow":
            return "outflow" if upper else "inflow"
        return kind

    @property
    def inflow_peak(self) -> float:
        """Largest inflow speed [m/s] (``inflow`` times 1.5 per transverse axis if parabolic)."""
        if self.inflow_profile == "uniform":
            return self.inflow
        return self.inflow * 1.5 ** (self.dim - 1)

    def inflow_values(self, n=None, start=None, count=None):
        """Normal velocity on inflow faces (``x = lower[0]``) [m/s].

        A float for a uniform profile; otherwise an array over transverse cell centres: on a
        level with ``n`` cells per axis (default the coarsest), the cells ``start[a]`` to
        ``start[a] + count[a] - 1`` of each transverse axis ``a >= 1`` (defaults: the whole
        side; ``start`` may be negative to cover ghost cells).  ``start[0]``, ``count[0]``
        are ignored.
        """
        if self.inflow_profile == "uniform":
            return self.inflow
        n = self.n if n is None else tuple(n)
        start = (0,) * self.dim if start is None else tuple(start)
        count = n if count is None else tuple(count)
        prof = np.ones(())
        for a in range(1, self.dim):
            eta = (np.arange(start[a], start[a] + count[a]) + 0.5) / n[a]
            prof = np.multiply.outer(prof, 6.0 * eta * (1.0 - eta))
        return self.inflow * prof
