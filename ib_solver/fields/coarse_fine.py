"""Coarse–fine transfers between two levels of a hierarchy: ghosts and averaging down.

* :class:`CoarseFineGhosts` fills the ghosts of a fine level's patches that no fine patch
  owns (the second stage of the ghost fill, :mod:`ib_solver.fields.ghosts`) by quadratic
  interpolation, for cell data (:class:`CellCoarseFine`, which also averages fine cells
  down) and for face data (:class:`FaceCoarseFine`, the MAC velocity).

Cell data (Martin & Colella 2000, J. Comput. Phys. 163:271, Sec. 3; the "quadratic
coarse–fine interpolation" of IBAMR's cell-centred solvers): for a ghost cell ``k`` layers
outside a fine patch side, first the coarse values of the coarse cells just outside that
side are interpolated to the ghost's tangential position by a (tensor-product) quadratic
through the coarse cell and its two tangential neighbours; then a quadratic in the normal
direction through that value (at the coarse cell centre, ``r/2`` fine cells outside the
interface), the first two fine cells inside (``1/2`` and ``3/2``) is evaluated at the ghost
(``k - 1/2`` outside).  The ghost value is third-order accurate, so a second-order operator
using it has an O(h) truncation error on the interface only, and its solution stays second
order.

Face data, component ``d`` (the patch holds the faces ``lo..hi+1`` along ``d``), as IBAMR's
coarse–fine interpolation of side-centred data:

* **tangential sides** (normal ``a != d``): along ``a`` the component is cell-centred, so the
  cell rule above applies, with the coarse values interpolated along ``d`` between coarse
  faces (fine face ``j = J r + m`` lies at ``t = m / r`` of the way from coarse face ``J`` to
  ``J + 1``; quadratic through the nearest coarse face and its two neighbours);
* **normal sides** (``a == d``): the patch's end face lies on the interface and is a fine
  unknown; the ghost ``k`` layers out (at ``-k``) is the quadratic through the coarse face
  one coarse spacing out (``-r``, interpolated tangentially as for cells), the interface
  face (``0``) and the next fine face (``1``).

Every weight set sums to one, so a uniform field is interpolated exactly (free-stream
preservation) and a smooth one to third order.  Only the side ghosts are filled, over the
patch's own extent along the other axes: the five/seven-point Laplacian, the advection
fluxes of :mod:`ib_solver.fluid.advection`, the divergence and the gradient read no corner
ghost.  Coarse values are read from the coarse level's padded, ghost-filled arrays (covered
coarse entries hold the fine data averaged down or synchronised), so the coarse level must
be filled first and the fine level must be properly nested (one coarse cell of the coarse
level's own data around it).  Sides on a physical boundary are left to the physical rules.
The geometry of each side (which coarse entries, which weights) is computed once per pair of
array layouts and kept.

Averaging down: a covered coarse cell takes the mean of the ``r^dim`` fine cells in it
(conservative restriction); for face data see
:func:`ib_solver.fluid.composite_mac.synchronise`.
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


def _lagrange3(nodes, x):
    """Lagrange weights of the three ``nodes`` at ``x``."""
    a, b, c = nodes
    return ((x - b) * (x - c) / ((a - b) * (a - c)), (x - a) * (x - c) / ((b - a) * (b - c)),
            (x - a) * (x - b) / ((c - a) * (c - b)))


def interpolation_weights(j: np.ndarray, r: int, centred: bool):
    """For fine indices ``j`` along an axis: the coarse index ``J`` and the weights on coarse
    ``J - 1, J, J + 1`` (cell-centred axis) or ``J - 1 .. J + 2`` (face-centred axis).

    Cell-centred: the quadratic through the coarse cell ``J`` containing the fine cell and
    its two neighbours.  Face-centred: fine face ``j = J r + m`` lies at ``t = m / r`` from
    coarse face ``J``; the quadratic through the nearest coarse face and its two neighbours
    (through ``J - 1, J, J + 1`` for ``t < 1/2``, ``J, J + 1, J + 2`` for ``t > 1/2``, their
    mean at ``t = 1/2``), which keeps the interpolation mirror-symmetric."""
    J = np.floor_divide(j, r)
    m = j - J * r
    if centred:
        t = (m + 0.5) / r - 0.5
        return J, (0.5 * t * (t - 1.0), 1.0 - t * t, 0.5 * t * (t + 1.0))
    t = m / r
    lo = (0.5 * t * (t - 1.0), 1.0 - t * t, 0.5 * t * (t + 1.0), np.zeros_like(t))
    s = t - 1.0
    hi = (np.zeros_like(t), 0.5 * s * (s - 1.0), 1.0 - s * s, 0.5 * s * (s + 1.0))
    wl = np.where(t < 0.5, 1.0, np.where(t > 0.5, 0.0, 0.5))
    return J, tuple(wl * a + (1.0 - wl) * b for a, b in zip(lo, hi, strict=True))


def _layer(idx, a, i):
    """``idx`` with axis ``a`` replaced by the single layer ``i`` (kept as a length-1 axis)."""
    s = list(idx)
    s[a] = slice(i, i + 1)
    return tuple(s)


class _SidePlan:
    """What filling one side's ghosts needs: where the coarse entries come from, the
    tangential interpolation and the normal weights per ghost layer."""

    __slots__ = ("patch", "shape", "gathers", "tangential", "f1", "f2", "layers")


class CoarseFineGhosts:
    """Coarse–fine ghost interpolation of cell or face data between two levels (module doc).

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
        self._plans = {}

    def interpolate(self, fine_field, coarse_field) -> None:
        """Fill the fine ghosts beyond every side inside the domain from ``coarse_field``
        (the same location on the coarse level, ghost-filled, covered entries averaged down)
        and the fine values inside.  Ghosts that another fine patch owns are overwritten
        afterwards by the same-level copies."""
        if fine_field.d != coarse_field.d:
            raise ParameterError("coarse-fine interpolation needs the same data location on "
                                 f"both levels, got {fine_field.d} and {coarse_field.d}")
        key = (fine_field.d, fine_field.ghosts, coarse_field.ghosts)
        plans = self._plans.get(key)
        if plans is None:
            plans = self._plans[key] = [self._plan(side, fine_field, coarse_field)
                                        for side in self.sides]
        carrs = coarse_field.arrays
        for sp in plans:
            v = np.empty(sp.shape)
            for ck, csl, vsl in sp.gathers:
                v[vsl] = carrs[ck][csl]
            for axis, index, w in sp.tangential:
                out = w[0] * np.take(v, index[0], axis=axis)
                for wk, ik in zip(w[1:], index[1:], strict=True):
                    out += wk * np.take(v, ik, axis=axis)
                v = out
            arr = fine_field.arrays[sp.patch]
            f1, f2 = arr[sp.f1], arr[sp.f2]
            for dst, wc, w1, w2 in sp.layers:
                arr[dst] = wc * v + w1 * f1 + w2 * f2

    def _plan(self, side, fine_field, coarse_field) -> _SidePlan:
        k, a, upper = side
        d, g, dim, r = fine_field.d, fine_field.ghosts, self.fine.dim, self.r
        box = self.fine.patches[k].box
        fb = box if d is None else box.faces(d)
        origin = fine_field.origins[k]
        cbox = box.coarsen(r)
        lo = [cbox.lo[b] - 1 for b in range(dim)]
        hi = [cbox.hi[b] + 1 for b in range(dim)]
        if a != d:
            if d is not None:
                hi[d] += 1                              # faces along d: lo-1 .. hi+2
            lo[a] = hi[a] = cbox.hi[a] + 1 if upper else cbox.lo[a] - 1
        else:
            lo[a] = hi[a] = cbox.hi[a] + 2 if upper else cbox.lo[a] - 1
        slab = Box(tuple(lo), tuple(hi))
        sp = _SidePlan()
        sp.patch = k
        sp.shape = slab.shape
        sp.gathers = gathers(coarse_field, slab)
        sp.tangential = []
        for b in range(dim):
            if b == a:
                continue
            j = np.arange(fb.lo[b], fb.hi[b] + 1)
            J, w = interpolation_weights(j, r, centred=b != d)
            shape = [1] * dim
            shape[b] = j.size
            i = J - slab.lo[b]
            # (a node beyond the slab only ever has weight zero: clipped)
            sp.tangential.append((b, tuple(np.clip(i + o, 0, slab.shape[b] - 1)
                                           for o in range(-1, len(w) - 1)),
                                  tuple(wk.reshape(shape) for wk in w)))
        idx = [slice(fb.lo[b] - origin[b], fb.hi[b] - origin[b] + 1) for b in range(dim)]
        first = fb.hi[a] if upper else fb.lo[a]
        step = -1 if upper else 1
        sp.f1 = _layer(idx, a, first - origin[a])
        sp.f2 = _layer(idx, a, first + step - origin[a])
        sp.layers = []
        for kk in range(1, g + 1):
            if a == d:   # coarse face at -r, interface face at 0, fine face at 1; ghost at -k
                w = _lagrange3((-float(r), 0.0, 1.0), -float(kk))
            else:        # coarse centre at -r/2, fine centres at 1/2, 3/2; ghost at -(k-1/2)
                w = _lagrange3((-0.5 * r, 0.5, 1.5), -(kk - 0.5))
            sp.layers.append((_layer(idx, a, first - step * kk - origin[a]),) + tuple(w))
        return sp


def gathers(field, box: Box) -> list:
    """``(patch, its array slices, slices of box)`` copies that fill ``box`` (global indices)
    from the patches' data boxes first, then from their ghosts; raises if a cell is in none."""
    seen = np.zeros(box.shape, dtype=bool)
    out = []
    for use_pad in (False, True):
        for k, (arr, origin) in enumerate(zip(field.arrays, field.origins, strict=True)):
            g = field.ghosts
            inner = Box(tuple(o + g for o in origin),
                        tuple(o + m - 1 - g for o, m in zip(origin, arr.shape, strict=True)))
            src = inner.grow(g) if use_pad else inner
            inter = src.intersection(box)
            if inter.empty or seen[inter.slices(box.lo)].all():
                continue
            out.append((k, inter.slices(origin), inter.slices(box.lo)))
            seen[inter.slices(box.lo)] = True
    if not seen.all():
        raise ParameterError(f"coarse data missing around the fine level (entries of {box} are "
                             "in no coarse patch or its ghosts): the fine level is not properly "
                             "nested")
    return out


class FaceCoarseFine(CoarseFineGhosts):
    """Coarse–fine ghosts of face data (the velocity): :class:`CoarseFineGhosts` for a
    face component."""


class CellCoarseFine(CoarseFineGhosts):
    """Coarse–fine interpolation and averaging down of cell data between two levels.

    Parameters
    ----------
    fine, coarse : Level
        Consecutive levels of a hierarchy (``fine.ratio`` an integer multiple >= 2 of
        ``coarse.ratio``); every fine box aligned with coarse cells.
    """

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
