"""Restriction of face data: coarse faces under a finer level take the mean of the fine faces
on them (the *synchronisation* of the composite MAC grid; IBAMR's conservative coarsening of
side-centred data after each step).

On a coarse face covered by the fine level -- inside it or on its boundary -- the fine faces
lying in it (every ``r``-th fine face along the component's axis, ``r^(dim-1)`` of them) are
averaged, which conserves the flux through the face.  The map is built once per pair of
layouts as a :class:`~ib_solver.fields.rowmaps.RowMap` and kept with the fine data.
"""

from __future__ import annotations

import itertools

import numpy as np
from scipy import sparse

from ib_solver.fields.coarse_fine import refinement_ratio
from ib_solver.fields.ghosts import data_box
from ib_solver.fields.rowmaps import RowMap


def synchronise_component(fcomp, ccomp) -> None:
    """:func:`synchronise` for one face component (``PatchArrays`` of the same component on
    two consecutive levels), without the ghost fill."""
    plans = fcomp.__dict__.setdefault("_sync_plans", {})   # kept with the fine data
    key = (id(ccomp.level), ccomp.ghosts)
    plan = plans.get(key)
    if plan is None or plan[0] is not ccomp.level:
        plan = plans[key] = (ccomp.level, _sync_map(fcomp, ccomp, _sync_plan(fcomp, ccomp)))
    plan[1].set(ccomp.buffer, fcomp.buffer)


def _sync_map(fcomp, ccomp, plan) -> RowMap:
    """:func:`_sync_plan` as one row map from the fine buffer to the coarse one."""
    rows, cols = [], []
    for k, sl, shape, _axes, writes in plan:
        arr = fcomp.arrays[k]
        fidx = (fcomp.offsets[k] + np.arange(arr.size).reshape(arr.shape))[sl]
        dim = fidx.ndim
        perm = [2 * a for a in range(dim)] + [2 * a + 1 for a in range(dim)]
        cshape = tuple(shape[2 * a] for a in range(dim))
        blocks = fidx.reshape(shape).transpose(perm).reshape(cshape + (-1,))
        for ck, dst, src in writes:
            carr = ccomp.arrays[ck]
            cidx = (ccomp.offsets[ck] + np.arange(carr.size).reshape(carr.shape))[dst]
            rows.append(cidx.ravel())
            cols.append(blocks[src].reshape(cidx.size, -1))
    if not rows:
        return RowMap(np.zeros(0, dtype=np.int64), sparse.csr_matrix((0, fcomp.buffer.size)))
    rows, cols = np.concatenate(rows), np.concatenate(cols)
    nb = cols.shape[1]
    A = sparse.csr_matrix((np.full(cols.size, 1.0 / nb), (np.repeat(np.arange(rows.size), nb),
                                                          cols.ravel())),
                          shape=(rows.size, fcomp.buffer.size))
    return RowMap(rows, A)


def _sync_plan(fcomp, ccomp) -> list:
    lf, lc, d = fcomp.level, ccomp.level, fcomp.d
    r = refinement_ratio(lf, lc)
    dim = lf.dim
    per = [(-m, 0, m) if m else (0,) for m in lc.period]
    plan = []
    for k, p in enumerate(lf.patches):
        fb = data_box(p, d)                        # fine faces lo..hi+1 along d
        sl = list(fb.slices(fcomp.origins[k]))
        # the fine faces on coarse faces: every r-th along d, blocks of r across
        sl[d] = slice(sl[d].start, sl[d].stop, r)
        cb = p.box.coarsen(r).faces(d)             # coarse faces covered, both ends
        shape = []
        for a in range(dim):
            shape += [cb.shape[a], 1] if a == d else [cb.shape[a], r]
        writes = []
        for s in itertools.product(*per):
            img = cb.shift(s)
            for ck, cp in enumerate(lc.patches):
                inter = data_box(cp, d).intersection(img)
                if not inter.empty:
                    writes.append((ck, inter.slices(ccomp.origins[ck]),
                                   inter.shift(tuple(-v for v in s)).slices(cb.lo)))
        plan.append((k, tuple(sl), tuple(shape), tuple(2 * a + 1 for a in range(dim)), writes))
    return plan


def covered_point_values(ccomp, fine_level) -> None:
    """Replace, in place, the coarse faces of ``ccomp`` (a ghost-filled face component) that
    ``fine_level`` covers -- the means of the fine faces on them, after
    :func:`synchronise_component` -- by estimates of the point values at their centres:
    ``u - c sum_b delta_b^2 u`` over the axes ``b`` across the component (the coarse second
    differences, ghosts included), ``c = (r^2 - 1) / (24 r^2)``, since the mean of the ``r``
    fine faces across a coarse face along ``b`` is its centre value plus ``(r^2 - 1) h_f^2
    u_bb / 24``.  Without it a coarse stencil reading a synchronised face sees an
    ``O(h^2)`` error divided by ``h^2``: an ``O(1)`` truncation error on the faces next to
    the fine level, which makes the composite viscous operator first order in the maximum
    norm (:mod:`ib_solver.fluid.composite_face`).  The ghosts are not refilled."""
    plans = ccomp.__dict__.setdefault("_point_plans", {})   # kept with the coarse data
    plan = plans.get(id(fine_level))
    if plan is None or plan[0] is not fine_level:
        plan = plans[id(fine_level)] = (fine_level, _point_map(ccomp, fine_level))
    plan[1].set(ccomp.buffer, ccomp.buffer.copy())


def covered_point_matrix(ccomp, fine_level):
    """:func:`covered_point_values` as ``(rows, A)``: ``buffer[rows] = (A @ buffer)`` (for
    the assembled operators, :mod:`ib_solver.fluid.composite_matrix`)."""
    m = _point_map(ccomp, fine_level)
    return m.rows, m.A


def _point_map(ccomp, fine_level) -> RowMap:
    lc, d = ccomp.level, ccomp.d
    r = refinement_ratio(fine_level, lc)
    dim = lc.dim
    c = (r * r - 1) / (24.0 * r * r)
    per = [(-m, 0, m) if m else (0,) for m in lc.period]
    rows, cols, vals = [], [], []
    for k, p in enumerate(lc.patches):
        fb = data_box(p, d)
        covered = np.zeros(fb.shape, dtype=bool)
        for fp in fine_level.patches:
            cov = fp.box.coarsen(r).faces(d)
            for s in itertools.product(*per):
                inter = fb.intersection(cov.shift(s))
                if not inter.empty:
                    covered[inter.slices(fb.lo)] = True
        if not covered.any():
            continue
        arr = ccomp.arrays[k]
        base = ccomp.offsets[k] + np.arange(arr.size).reshape(arr.shape)
        idx = base[ccomp._interior[k]][covered]
        stride = [int(np.prod(arr.shape[b + 1:])) for b in range(dim)]
        across = [b for b in range(dim) if b != d]
        rows.append(idx)
        cols.append(idx)
        vals.append(np.full(idx.size, 1.0 + 2.0 * c * len(across)))
        for b in across:
            for s in (-stride[b], stride[b]):
                rows.append(idx)
                cols.append(idx + s)
                vals.append(np.full(idx.size, -c))
    if not rows:
        return RowMap(np.zeros(0, dtype=np.int64), sparse.csr_matrix((0, ccomp.buffer.size)))
    rows, cols, vals = np.concatenate(rows), np.concatenate(cols), np.concatenate(vals)
    out, inv = np.unique(rows, return_inverse=True)
    A = sparse.csr_matrix((vals, (inv, cols)), shape=(out.size, ccomp.buffer.size))
    return RowMap(out, A)
