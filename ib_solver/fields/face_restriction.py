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
