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
from scipy import sparse

from ib_solver.fields.ghosts import data_box
from ib_solver.fields.rowmaps import RowMap
from ib_solver.mesh import Box
from undulate_shared.validation import ParameterError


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
    for k, src, dst in gathers(field, box):
        out[dst] = field.arrays[k][src]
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
        op = self._plans.get(key)
        if op is None:
            plans = [self._plan(side, fine_field, coarse_field) for side in self.sides]
            ghosts, Mc, Mf = _as_matrices(plans, fine_field, coarse_field)
            op = self._plans[key] = RowMap(ghosts, Mc, Mf)
        op.set(fine_field.buffer, coarse_field.buffer, fine_field.buffer)

    def interpolate_by_plan(self, fine_field, coarse_field) -> None:
        """:meth:`interpolate` side by side with NumPy (the reference the matrices of
        :meth:`interpolate` are checked against in the tests)."""
        plans = [self._plan(side, fine_field, coarse_field) for side in self.sides]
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


def _as_matrices(plans, fine_field, coarse_field):
    """The side plans as one linear map: the fine buffer indices of every ghost they fill and
    the sparse matrices ``Mc``, ``Mf`` with ``ghosts = Mc @ coarse.buffer + Mf @ fine.buffer``."""
    rows_c, cols_c, vals_c, rows_f, cols_f, vals_f, ghosts = [], [], [], [], [], [], []
    n = 0
    for sp in plans:
        # the coarse buffer index of every slab entry
        slab_idx = np.empty(sp.shape, dtype=np.int64)
        for ck, csl, vsl in sp.gathers:
            arr = coarse_field.arrays[ck]
            slab_idx[vsl] = coarse_field.offsets[ck] + np.arange(arr.size).reshape(arr.shape)[csl]
        # the tangential interpolation: per fine position, the products of the per-axis
        # node weights (a tensor product over the slab's axes; the normal axis has length 1)
        tang = {axis: (index, w) for axis, index, w in sp.tangential}
        dims = len(sp.shape)
        node_idx = np.zeros((1, 1), dtype=np.int64)   # (fine positions so far, nodes)
        node_w = np.ones((1, 1))
        for b in range(dims):
            if b in tang:
                index, w = tang[b]
                ib = np.stack([ik.ravel() for ik in index], axis=1)     # (m_b, nodes_b)
                wb = np.stack([wk.ravel() for wk in w], axis=1)
            else:
                ib = np.zeros((1, 1), dtype=np.int64)
                wb = np.ones((1, 1))
            node_idx = (node_idx[:, None, :, None] * sp.shape[b]
                        + ib[None, :, None, :]).reshape(node_idx.shape[0] * ib.shape[0], -1)
            node_w = (node_w[:, None, :, None] * wb[None, :, None, :]).reshape(
                node_w.shape[0] * wb.shape[0], -1)
        T_row = np.repeat(np.arange(node_idx.shape[0]), node_idx.shape[1])
        T_col = node_idx.ravel()
        T_val = node_w.ravel()
        arr = fine_field.arrays[sp.patch]
        base = fine_field.offsets[sp.patch] + np.arange(arr.size).reshape(arr.shape)
        f1, f2 = base[sp.f1].ravel(), base[sp.f2].ravel()
        for dst, wc, w1, w2 in sp.layers:
            g = base[dst].ravel()
            rows_c.append(T_row + n)
            cols_c.append(slab_idx.ravel()[T_col])
            vals_c.append(wc * T_val)
            r = np.arange(g.size) + n
            rows_f += [r, r]
            cols_f += [f1, f2]
            vals_f += [np.full(g.size, w1), np.full(g.size, w2)]
            ghosts.append(g)
            n += g.size
    if not ghosts:
        empty = np.zeros(0, dtype=np.int64)
        return (empty, sparse.csr_matrix((0, coarse_field.buffer.size)),
                sparse.csr_matrix((0, fine_field.buffer.size)))
    cat = np.concatenate
    Mc = sparse.csr_matrix((cat(vals_c), (cat(rows_c), cat(cols_c))),
                           shape=(n, coarse_field.buffer.size))
    Mf = sparse.csr_matrix((cat(vals_f), (cat(rows_f), cat(cols_f))),
                           shape=(n, fine_field.buffer.size))
    return cat(ghosts), Mc, Mf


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
        key = ("average", fine_field.ghosts, coarse_field.ghosts)
        op = self._plans.get(key)
        if op is None:
            op = self._plans[key] = RowMap(*self._average_matrix(fine_field, coarse_field))
        op.set(coarse_field.buffer, fine_field.buffer)

    def _average_matrix(self, fine_field, coarse_field):
        r, dim = self.r, self.fine.dim
        rows, cols = [], []
        perm = [2 * a for a in range(dim)] + [2 * a + 1 for a in range(dim)]
        for k, p in enumerate(self.fine.patches):
            farr = fine_field.arrays[k]
            fidx = (fine_field.offsets[k] + np.arange(farr.size).reshape(farr.shape))[
                p.box.slices(fine_field.origins[k])]
            cbox = p.box.coarsen(r)
            shape = tuple(itertools.chain.from_iterable((m, r) for m in cbox.shape))
            blocks = fidx.reshape(shape).transpose(perm).reshape(cbox.shape + (r**dim,))
            for ck, cp in enumerate(self.coarse.patches):
                inter = data_box(cp, None).intersection(cbox)
                if inter.empty:
                    continue
                carr = coarse_field.arrays[ck]
                cidx = (coarse_field.offsets[ck] + np.arange(carr.size).reshape(carr.shape))[
                    inter.slices(coarse_field.origins[ck])].ravel()
                rows.append(cidx)
                cols.append(blocks[inter.slices(cbox.lo)].reshape(-1, r**dim))
        if not rows:
            return np.zeros(0, dtype=np.int64), sparse.csr_matrix((0, fine_field.buffer.size))
        rows = np.concatenate(rows)
        cols = np.concatenate(cols)
        n = rows.size
        A = sparse.csr_matrix((np.full(cols.size, 1.0 / r**dim),
                               (np.repeat(np.arange(n), r**dim), cols.ravel())),
                              shape=(n, fine_field.buffer.size))
        return rows, A
