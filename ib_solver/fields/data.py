"""Field data on a level: padded patch arrays that know their staggered location.

* :class:`CellField` -- a scalar at cell centres (pressure, divergence);
* :class:`FaceField` -- a vector with component ``d`` on the faces normal to ``d`` (MAC
  velocity, forces), one :class:`PatchArrays` per component.

Each patch of the level holds, per location, one float64 array in C order: its
:func:`~ib_solver.fields.ghosts.data_box` grown by ``ghosts`` layers on every side.  Entry
``0`` of the array is the global index ``origin = data_box.lo - ghosts``, so a kernel working
in global indices shifts by an integer only.  A 2D field keeps 2D arrays; kernels see them
through :func:`ib_solver.fluid.operators.as3d`.

The owned entries of the patches together form the *owned layout* of the level
(:meth:`ib_solver.mesh.hierarchy.Level.face_shape`): :meth:`PatchArrays.gather` copies them
into one array of that shape and :meth:`PatchArrays.scatter` back (the level must cover the
domain).  That layout is what the level solvers and the output files use.
"""

from __future__ import annotations

import math

import numpy as np

from ib_solver.fields.ghosts import CopySchedule, data_box
from undulate_shared.validation import ParameterError

#: Ghost layers of the velocity (enough for the upwind-biased advection stencil and the
#: IB_4 kernel of a point inside the patch).
G = 2


def buffer_offsets(pads) -> list[int]:
    """Start of each padded box's entries in a level buffer (C order, patch order), and the
    total size last."""
    out = [0]
    for b in pads:
        out.append(out[-1] + b.size)
    return out


def _views(buffer, offsets, pads) -> list[np.ndarray]:
    return [buffer[o:o + b.size].reshape(b.shape) for o, b in zip(offsets, pads, strict=False)]


def flat_index(offset: int, shape, origin, box) -> np.ndarray:
    """Buffer indices (C order over ``box``) of the global entries ``box`` of an array of
    ``shape`` whose entry 0 is the global index ``origin`` and which starts at ``offset``."""
    idx = [np.arange(lo - o, hi - o + 1) for lo, hi, o in zip(box.lo, box.hi, origin,
                                                               strict=True)]
    return offset + np.ravel_multi_index(np.meshgrid(*idx, indexing="ij"), shape).ravel()


class PatchArrays:
    """One location's padded arrays on every patch of a level.

    Parameters
    ----------
    level : Level
    d : int or None
        Face component (``None``: cell centres).
    ghosts : int
        Ghost layers.
    bc : object with ``fill(level, patch, d, array, ghosts)``, optional
        Physical boundary rules (:mod:`ib_solver.fields.boundary`); without it the ghosts
        beyond non-periodic sides keep their values.
    """

    def __init__(self, level, d, ghosts: int = G, bc=None):
        self.level, self.d, self.ghosts, self.bc = level, d, int(ghosts), bc
        g = self.ghosts
        cache = level.__dict__.setdefault("_copy_schedules", {})   # one per layout
        if (d, g) not in cache:
            cache[(d, g)] = CopySchedule(level, d, g)
        self.schedule = cache[(d, g)]
        pads = [data_box(p, d).grow(g) for p in level.patches]
        self.origins = [b.lo for b in pads]
        # every patch's array is a C-ordered view into one buffer of the level (its entries
        # in patch order), so that index maps can address the whole level at once
        self.offsets = buffer_offsets(pads)
        self.buffer = np.zeros(self.offsets[-1])
        self.arrays = _views(self.buffer, self.offsets, pads)
        zero = (0,) * level.dim
        self._owned = [level.owned_box(p, d).slices(o)
                       for p, o in zip(level.patches, self.origins, strict=True)]
        self._global = [level.owned_box(p, d).slices(zero) for p in level.patches]
        self._interior = [data_box(p, d).slices(o)
                          for p, o in zip(level.patches, self.origins, strict=True)]

    @property
    def shape(self) -> tuple[int, ...]:
        """Shape of the owned layout of the level."""
        return self.level.cell_shape() if self.d is None else self.level.face_shape(self.d)

    def owned(self, k: int) -> np.ndarray:
        """View of the entries patch ``k`` owns."""
        return self.arrays[k][self._owned[k]]

    def interior(self, k: int) -> np.ndarray:
        """View of patch ``k``'s data box (owned entries and its copy of shared faces)."""
        return self.arrays[k][self._interior[k]]

    def global_slices(self, k: int) -> tuple[slice, ...]:
        """Where patch ``k``'s owned entries sit in the owned layout."""
        return self._global[k]

    def fill_ghosts(self, changed=None) -> None:
        """Same-level copies, then the physical boundary rules (:mod:`ib_solver.fields.ghosts`).

        ``changed``: per patch, boxes (global indices) holding every owned entry changed since
        the last fill (see :meth:`~ib_solver.fields.ghosts.CopySchedule.fill`); default all.
        """
        if changed is None:
            self.schedule.fill_buffer(self.buffer)
        else:
            self.schedule.fill(self.arrays, changed)
        if self.bc is not None and not self.level.all_periodic:
            for p, a in zip(self.level.patches, self.arrays, strict=True):
                self.bc.fill(self.level, p, self.d, a, self.ghosts)

    def gather(self, out=None) -> np.ndarray:
        """The owned entries in the owned layout (a new array unless ``out`` is given)."""
        if out is None:
            out = np.empty(self.shape)
        for k in range(len(self.arrays)):
            out[self._global[k]] = self.arrays[k][self._owned[k]]
        return out

    def scatter(self, values, fill: bool = True) -> None:
        """Set the owned entries from an owned-layout array; then fill the ghosts."""
        values = np.asarray(values, dtype=float)
        if values.shape != self.shape:
            raise ParameterError(f"values must have the owned shape {self.shape}, got "
                                 f"{values.shape}")
        for k in range(len(self.arrays)):
            self.arrays[k][self._owned[k]] = values[self._global[k]]
        if fill:
            self.fill_ghosts()

    def max_abs(self) -> float:
        """``max |value|`` over the owned entries; ``inf`` if any is NaN or inf."""
        v = 0.0
        for k in range(len(self.arrays)):
            o = self.owned(k)
            v = max(v, float(np.max(o)), -float(np.min(o)))
        return v if math.isfinite(v) else math.inf

    def copy(self) -> PatchArrays:
        """A copy sharing the level, schedule and rules."""
        new = object.__new__(PatchArrays)
        new.__dict__.update(self.__dict__)
        new.buffer = self.buffer.copy()
        new.arrays = [new.buffer[o:o + a.size].reshape(a.shape)
                      for o, a in zip(self.offsets, self.arrays, strict=False)]
        return new

    def assign(self, other: PatchArrays) -> None:
        """Copy ``other``'s values (same level and layout) into this field's arrays."""
        self.buffer[...] = other.buffer

    def flat_index(self, k: int, box) -> np.ndarray:
        """Buffer indices of the entries of patch ``k``'s array at the global indices ``box``
        (C order over ``box``)."""
        return flat_index(self.offsets[k], self.arrays[k].shape, self.origins[k], box)


class CellField(PatchArrays):
    """A cell-centred scalar on a level (see :class:`PatchArrays`)."""

    def __init__(self, level, ghosts: int = 1, bc=None):
        super().__init__(level, None, ghosts, bc)


class FaceField:
    """A MAC vector on a level: component ``d`` on the faces normal to axis ``d``.

    Parameters
    ----------
    level : Level
    ghosts : int
        Ghost layers of every component (default :data:`G`).
    bc : physical boundary rules shared by the components (e.g.
        :class:`~ib_solver.fields.boundary.VelocityBC`), optional.
    """

    def __init__(self, level, ghosts: int = G, bc=None):
        self.level = level
        self.ghosts = int(ghosts)
        self.bc = bc
        self.components = [PatchArrays(level, d, ghosts, bc) for d in range(level.dim)]

    @property
    def dim(self) -> int:
        return self.level.dim

    def __getitem__(self, d: int) -> PatchArrays:
        return self.components[d]

    def __len__(self) -> int:
        return len(self.components)

    def __iter__(self):
        return iter(self.components)

    def patch(self, k: int) -> list[np.ndarray]:
        """The padded arrays of patch ``k``, one per component."""
        return [c.arrays[k] for c in self.components]

    def fill_ghosts(self) -> None:
        """Fill the ghosts of every component."""
        for c in self.components:
            c.fill_ghosts()

    def gather(self) -> list[np.ndarray]:
        """Every component in the owned layout (new arrays)."""
        return [c.gather() for c in self.components]

    def scatter(self, values, fill: bool = True) -> None:
        """Set every component from owned-layout arrays (then fill the ghosts)."""
        if len(values) != self.dim:
            raise ParameterError(f"values must have {self.dim} components, got {len(values)}")
        for c, v in zip(self.components, values, strict=True):
            c.scatter(v, fill=fill)

    def max_abs(self) -> list[float]:
        """``max |u_d|`` over the owned entries, per component."""
        return [c.max_abs() for c in self.components]

    def copy(self) -> FaceField:
        new = object.__new__(FaceField)
        new.__dict__.update(self.__dict__)
        new.components = [c.copy() for c in self.components]
        return new

    def assign(self, other: FaceField) -> None:
        for a, b in zip(self.components, other.components, strict=True):
            a.assign(b)
