"""Coarse–fine transfers of cell-centred data between two levels of a hierarchy.

* :class:`CellCoarseFine` fills the ghosts of a fine level's patches that no fine patch owns
  (the second stage of the ghost fill, :mod:`ib_solver.fields.ghosts`) by quadratic
  interpolation, and averages fine data down onto the coarse cells the fine level covers.

Interpolation (Martin & Colella 2000, J. Comput. Phys. 163:271, Sec. 3; the "quadratic
coarse–fine interpolation" of IBAMR's cell-centred solvers): for a ghost cell ``k`` layers
outside a fine patch side, first the coarse values of the coarse cells just outside that
side are interpolated to the ghost's tangential position by a (tensor-product) quadratic
through the coarse cell and its two tangential neighbours; then a quadratic in the normal
direction through that value (at the coarse cell centre, ``r/2`` fine cells outside the
interface), the first two fine cells inside (``1/2`` and ``3/2``) is evaluated at the ghost
(``k - 1/2`` outside).  The ghost value is third-order accurate, so a second-order operator
using it has an O(h) truncation error on the interface only, and its solution stays second
order.  Coarse values are read from the coarse level's padded, ghost-filled arrays (covered
coarse cells hold the fine data averaged down), so the coarse level must be filled first and
the fine level must be properly nested (one coarse cell of the coarse level's own data around
it).  Sides on a physical boundary are left to the physical rules.

Averaging down: a covered coarse cell takes the mean of the ``r^dim`` fine cells in it
(conservative restriction).
"""

from __future__ import annotations

import itertools

import numpy as np

from ib_solver.fields.ghosts import data_box
from ib_solver.mesh import Box
from kinematics.validation import ParameterError


def refinement_ratio(fine, coarse) -> int:
    """The integer ratio of two levels' spacings (>= 2)."""
    r, m = divmod(fine.ratio, coarse.ratio)
    if m or r < 2:
        raise ParameterError(f"levels {coarse.number} and {fine.number}: the refinement ratio "
                             f"must be an integer >= 2, got {fine.ratio}/{coarse.ratio}")
    return r


def gather_box(field, box: Box) -> np.ndarray:
    """The values of a padded field on the cells of ``box`` (global indices of its level),
    from any patch's padded array (owned entries or ghosts); raises if a cell is in none."""
    out = np.empty(box.shape)
    seen = np.zeros(box.shape, dtype=bool)
    for arr, origin in zip(field.arrays, field.origins, strict=True):
        pad = Box(tuple(origin), tuple(o + m - 1 for o, m in zip(origin, arr.shape, strict=True)))
        inter = pad.intersection(box)
        if inter.empty:
            continue
        out[inter.slices(box.lo)] = arr[inter.slices(origin)]
        seen[inter.slices(box.lo)] = True
    if not seen.all():
        raise ParameterError(f"coarse data missing around the fine level (cells of {box} are in "
                             "no coarse patch or its ghosts): the fine level is not properly "
                             "nested")
    return out


def _normal_weights(r: int, k: int) -> tuple[float, float, float]:
    """Lagrange weights of (coarse at -r/2, fine at 1/2, fine at 3/2) at -(k - 1/2)."""
    xc, x1, x2, x = -0.5 * r, 0.5, 1.5, -(k - 0.5)
    return ((x - x1) * (x - x2) / ((xc - x1) * (xc - x2)),
            (x - xc) * (x - x2) / ((x1 - xc) * (x1 - x2)),
            (x - xc) * (x - x1) / ((x2 - xc) * (x2 - x1)))


def _tangential(values: np.ndarray, axis: int, j: np.ndarray, r: int, start: int) -> np.ndarray:
    """Quadratic interpolation along ``axis`` of coarse ``values`` (entry 0 = coarse index
    ``start``) to the fine cell centres ``j`` (fine indices)."""
    J = np.floor_divide(j, r)
    t = ((j - J * r) + 0.5) / r - 0.5
    shape = [1] * values.ndim
    shape[axis] = j.size
    wm, w0, wp = (0.5 * t * (t - 1.0)).reshape(shape), (1.0 - t * t).reshape(shape), \
        (0.5 * t * (t + 1.0)).reshape(shape)
    i = J - start
    return (wm * np.take(values, i - 1, axis=axis) + w0 * np.take(values, i, axis=axis)
            + wp * np.take(values, i + 1, axis=axis))


def _layer(idx, a, i):
    """``idx`` with axis ``a`` replaced by the single layer ``i`` (kept as a length-1 axis)."""
    s = list(idx)
    s[a] = slice(i, i + 1)
    return tuple(s)


class CellCoarseFine:
    """Coarse–fine interpolation and averaging down of cell data between two levels.

    Parameters
    ----------
    fine, coarse : Level
        Consecutive levels of a hierarchy (``fine.ratio`` an integer multiple >= 2 of
        ``coarse.ratio``); every fine box aligned with coarse cells.
    """

    def __init__(self, fine, coarse):
        self.fine, self.coarse = fine, coarse
        self.r = r = refinement_ratio(fine, coarse)
        for p in fine.patches:
            if p.box.refine(1) != p.box.coarsen(r).refine(r):
                raise ParameterError(f"fine patch {p.box} is not aligned with the coarse cells "
                                     f"(ratio {r})")
        self.sides = []   # (patch number, axis, upper) of the sides inside the domain
        for p in fine.patches:
            for a in range(fine.dim):
                for upper in (False, True):
                    edge = p.box.hi[a] == fine.n[a] - 1 if upper else p.box.lo[a] == 0
                    if edge and not fine.periodic[a]:
                        continue
                    self.sides.append((p.number, a, upper))

    def interpolate(self, fine_field, coarse_field) -> None:
        """Fill the fine ghosts beyond every side inside the domain from ``coarse_field``
        (ghost-filled, covered cells averaged down) and the fine interior values.  Ghosts that
        another fine patch owns are overwritten afterwards by the same-level copies."""
        r, g, dim = self.r, fine_field.ghosts, self.fine.dim
        for k, a, upper in self.sides:
            box = self.fine.patches[k].box
            arr, origin = fine_field.arrays[k], fine_field.origins[k]
            cbox = box.coarsen(r)
            # the coarse cells just outside the side, one more on each tangential side
            lo = [cbox.lo[b] - 1 for b in range(dim)]
            hi = [cbox.hi[b] + 1 for b in range(dim)]
            lo[a] = hi[a] = cbox.hi[a] + 1 if upper else cbox.lo[a] - 1
            slab = Box(tuple(lo), tuple(hi))
            v = gather_box(coarse_field, slab)
            for b in range(dim):
                if b != a:
                    j = np.arange(box.lo[b], box.hi[b] + 1)
                    v = _tangential(v, b, j, r, slab.lo[b])
            # v: shape 1 along a, the patch's cells along the others
            first = box.hi[a] if upper else box.lo[a]
            step = -1 if upper else 1
            idx = [slice(box.lo[b] - origin[b], box.hi[b] - origin[b] + 1) for b in range(dim)]
            f1 = arr[_layer(idx, a, first - origin[a])]
            f2 = arr[_layer(idx, a, first + step - origin[a])]
            for kk in range(1, g + 1):
                wc, w1, w2 = _normal_weights(r, kk)
                arr[_layer(idx, a, first - step * kk - origin[a])] = wc * v + w1 * f1 + w2 * f2

    def average_down(self, fine_field, coarse_field) -> None:
        """Set every coarse cell the fine level covers to the mean of its fine cells."""
        r, dim = self.r, self.fine.dim
        for p, farr, forig in zip(self.fine.patches, fine_field.arrays, fine_field.origins,
                                  strict=True):
            vals = farr[p.box.slices(forig)]
            cbox = p.box.coarsen(r)
            mean = vals.reshape(tuple(itertools.chain.from_iterable(
                (m, r) for m in cbox.shape))).mean(axis=tuple(range(1, 2 * dim, 2)))
            for carr, corig, cp in zip(coarse_field.arrays, coarse_field.origins,
                                       self.coarse.patches, strict=True):
                inter = data_box(cp, None).intersection(cbox)
                if not inter.empty:
                    carr[inter.slices(corig)] = mean[inter.slices(cbox.lo)]
