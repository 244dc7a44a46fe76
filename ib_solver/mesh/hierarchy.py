"""Patches, levels and the patch hierarchy on a :class:`~ib_solver.mesh.domain.Domain`.

* A :class:`Patch` is a box of cells of one level.
* A :class:`Level` is a set of disjoint patches at one spacing ``h = domain.dx / ratio``;
  level 0 covers the whole domain.  The level also knows the *owned* entries of each
  patch: every cell is owned by the patch that contains it, and face ``i`` along ``d`` by
  the patch that contains cell ``i`` (its lower face), except the face on a bounded upper
  side, owned by the patch touching it.  The face a patch holds at ``hi[d] + 1`` inside the
  domain, and every entry of a periodic image, is a copy of an owned entry
  (:mod:`ib_solver.fields.ghosts` keeps the copies equal).
* A :class:`Hierarchy` is the list of levels, coarsest first.  The uniform solver is the
  hierarchy of one level (:meth:`Hierarchy.uniform`), which may hold several patches.

The *owned layout* of a level (its :meth:`Level.face_shape`, :meth:`Level.cell_shape`) is the
array of its unique values when the level covers the domain: ``n`` faces along a periodic
axis (the face at ``upper`` is the face at ``lower``) and ``n + 1`` along a bounded one.  The
level solvers (:mod:`ib_solver.fluid.poisson_fft`, :mod:`ib_solver.fluid.bounded`) and the
output files use it; patch data and every operator kernel use padded patch arrays.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ib_solver.mesh.box import Box, BoxList
from ib_solver.mesh.domain import Domain
from undulate_shared.validation import ParameterError, require_int


@dataclass(frozen=True)
class Patch:
    """A box of cells of one level; ``number`` is its index in the level."""

    box: Box
    number: int


class Level:
    """Disjoint patches at spacing ``domain.dx / ratio``.

    Parameters
    ----------
    domain : Domain
    boxes : sequence of Box, optional
        The patches' cell boxes in this level's index space (default: one patch covering
        the domain).  Level 0 must cover the domain.
    ratio : int
        Refinement of this level relative to level 0 (1 for level 0).
    number : int
        Index of the level in its hierarchy.
    """

    def __init__(self, domain: Domain, boxes=None, ratio: int = 1, number: int = 0):
        if not isinstance(domain, Domain):
            raise ParameterError(f"domain must be a Domain, got {type(domain).__name__}")
        self.domain = domain
        self.ratio = require_int("ratio", ratio, 1, None)
        self.number = require_int("number", number, 0, None)
        self.n = tuple(m * self.ratio for m in domain.n)
        self.index_box = Box.from_shape(self.n)
        boxes = BoxList(tuple(boxes)) if boxes is not None else BoxList((self.index_box,))
        for k, b in enumerate(boxes):
            if b.dim != domain.dim or b.empty or not self.index_box.contains(b):
                raise ParameterError(f"patch {k} ({b}) must be a non-empty box inside the "
                                     f"level's cells {self.index_box}")
        if not boxes.disjoint():
            raise ParameterError("the patches of a level must not overlap")
        if self.number == 0 and not boxes.covers(self.index_box):
            raise ParameterError("level 0 must cover the domain")
        self.boxes = boxes
        self.patches = [Patch(b, k) for k, b in enumerate(boxes)]

    # ------------------------------------------------------------------ geometry
    @property
    def dim(self) -> int:
        """Number of space dimensions."""
        return self.domain.dim

    @property
    def dx(self) -> float:
        """Spacing [m] of this level."""
        return self.domain.dx / self.ratio

    @property
    def cell_volume(self) -> float:
        """Cell volume ``dx**dim`` [m^dim]."""
        return self.dx**self.dim

    @property
    def periodic(self) -> tuple[bool, ...]:
        """Per axis, whether the domain is periodic."""
        return self.domain.periodic

    @property
    def all_periodic(self) -> bool:
        """True when every axis is periodic."""
        return self.domain.all_periodic

    @property
    def bc(self) -> tuple[str, ...]:
        """The domain's boundary kind per axis."""
        return self.domain.bc

    @property
    def period(self) -> tuple[int, ...]:
        """Cells of this level per periodic axis (0 on a bounded axis)."""
        return tuple(m if p else 0 for m, p in zip(self.n, self.periodic, strict=True))

    @property
    def lower(self) -> tuple[float, ...]:
        return self.domain.lower

    @property
    def upper(self) -> tuple[float, ...]:
        return self.domain.upper

    @cached_property
    def covers_domain(self) -> bool:
        """True when the patches hold every cell of the domain at this spacing (the boxes
        do not change, so this is computed once)."""
        return self.boxes.covers(self.index_box)

    @property
    def cells(self) -> int:
        """Number of cells of this level."""
        return self.boxes.size

    def face_origin(self, d: int) -> tuple[float, ...]:
        """Physical coordinates [m] of face index ``0`` of component ``d``."""
        self._check_axis(d, "d")
        h = self.dx
        return tuple(self.domain.lower[a] + (0.0 if a == d else 0.5 * h)
                     for a in range(self.dim))

    def cell_origin(self) -> tuple[float, ...]:
        """Physical coordinates [m] of the centre of cell index ``0``."""
        return tuple(lo + 0.5 * self.dx for lo in self.domain.lower)

    # ------------------------------------------------------------------ owned layout
    def face_shape(self, d: int) -> tuple[int, ...]:
        """Shape of the owned layout of component ``d`` (boundary faces included)."""
        self._check_axis(d, "d")
        return tuple(self.n[a] + (1 if (a == d and not self.periodic[a]) else 0)
                     for a in range(self.dim))

    def cell_shape(self) -> tuple[int, ...]:
        """Shape of the owned layout of cell data: the level's cells per axis."""
        return self.n

    def owned_box(self, patch: Patch, d: int | None) -> Box:
        """The entries of ``patch`` it owns: its cells (``d is None``) or the faces of
        component ``d`` (lower faces of its cells, and the upper boundary face on a bounded
        axis when the patch touches it)."""
        if d is None:
            return patch.box
        hi = list(patch.box.hi)
        if not self.periodic[d] and hi[d] == self.n[d] - 1:
            hi[d] += 1
        return Box(patch.box.lo, tuple(hi))

    def face_coords(self, d: int, axis: int) -> np.ndarray:
        """Coordinates [m] along ``axis`` of the owned layout of component ``d``."""
        self._check_axis(axis, "axis")
        m = self.face_shape(d)[axis]
        return self.face_origin(d)[axis] + np.arange(m) * self.dx

    def cell_centres(self, axis: int) -> np.ndarray:
        """Cell-centre coordinates [m] along ``axis``, shape ``(n[axis],)``."""
        self._check_axis(axis, "axis")
        return self.domain.lower[axis] + (np.arange(self.n[axis]) + 0.5) * self.dx

    def face_mesh(self, d: int) -> tuple[np.ndarray, ...]:
        """Coordinate arrays (``indexing="ij"``) of the owned layout of component ``d``."""
        return np.meshgrid(*[self.face_coords(d, a) for a in range(self.dim)], indexing="ij")

    def cell_mesh(self) -> tuple[np.ndarray, ...]:
        """Coordinate arrays (``indexing="ij"``) of the cell centres [m]."""
        return np.meshgrid(*[self.cell_centres(a) for a in range(self.dim)], indexing="ij")

    def zeros_velocity(self) -> list[np.ndarray]:
        """A zero velocity in the owned layout: list of ``dim`` face arrays."""
        return [np.zeros(self.face_shape(d)) for d in range(self.dim)]

    def zeros_cell(self) -> np.ndarray:
        """A zero cell array in the owned layout."""
        return np.zeros(self.n)

    def _check_axis(self, a, name):
        if not isinstance(a, int | np.integer) or not 0 <= a < self.dim:
            raise ParameterError(f"{name} must be an axis index in [0, {self.dim - 1}], got {a!r}")


class Hierarchy:
    """Levels coarsest first; level 0 covers the domain.

    Parameters
    ----------
    domain : Domain
    levels : sequence of Level
    """

    def __init__(self, domain: Domain, levels):
        self.domain = domain
        self.levels = list(levels)
        if not self.levels or not self.levels[0].covers_domain:
            raise ParameterError("a hierarchy needs a level 0 that covers the domain")
        for k, lev in enumerate(self.levels):
            if lev.domain is not domain or lev.number != k:
                raise ParameterError(f"level {k} must be level number {k} of this domain")

    @classmethod
    def uniform(cls, domain: Domain, patches=None) -> Hierarchy:
        """One level covering ``domain``, cut into ``patches[a]`` patches along each axis
        (default one patch)."""
        box = domain.index_box
        boxes = [box] if patches is None else box.split(patches)
        return cls(domain, [Level(domain, boxes)])

    @property
    def finest(self) -> Level:
        return self.levels[-1]

    @property
    def coarsest(self) -> Level:
        return self.levels[0]

    @property
    def n_levels(self) -> int:
        return len(self.levels)

    def cells_per_level(self) -> list[int]:
        """Cells of each level, coarsest first (cells covered by finer levels included)."""
        return [lev.cells for lev in self.levels]

    def patches_per_level(self) -> list[int]:
        """Patches of each level, coarsest first."""
        return [len(lev.patches) for lev in self.levels]
