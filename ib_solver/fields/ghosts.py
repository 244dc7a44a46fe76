"""The ghost fill: one schedule every operator relies on.

Filling the ghosts of a field on a level runs, in this order,

1. **same-level copies** (:class:`CopySchedule`): every entry of a padded patch array that
   the patch does not own (its ghosts, and the face it holds at ``hi[d] + 1``) and that is
   an owned entry of some patch of the level -- directly or through a periodic image --
   is copied from it;
2. (for the adaptive grid, a later addition) coarse-fine interpolation where no patch of
   the level owns the entry;
3. **physical boundary conditions** (:mod:`ib_solver.fields.boundary`) beyond non-periodic
   sides.

Kernels then read padded arrays only: no periodic wrap and no boundary codes inside them.
The schedule is computed once per level and location from box intersections
(:class:`~ib_solver.mesh.box.Box`); periodic images are the owned boxes shifted by whole
periods.

Spreading from Lagrangian points adds into padded arrays, ghosts included; the reverse of
the copies (:meth:`CopySchedule.accumulate`) adds what landed on a copy into its owner.
"""

from __future__ import annotations

import itertools

import numpy as np

from ib_solver.mesh.box import Box


def _flat(offset: int, pad: Box, box: Box) -> np.ndarray:
    """Buffer indices (C order over ``box``) of the entries ``box`` of the padded ``pad``."""
    idx = [np.arange(lo - o, hi - o + 1) for lo, hi, o in zip(box.lo, box.hi, pad.lo,
                                                               strict=True)]
    return offset + np.ravel_multi_index(np.meshgrid(*idx, indexing="ij"), pad.shape).ravel()


def data_box(patch, d) -> Box:
    """The entries a patch holds for location ``d`` (``None``: its cells; an axis: the faces
    of that component, both end faces included)."""
    return patch.box if d is None else patch.box.faces(d)


def _shifts(level):
    per = [(-m, 0, m) if m else (0,) for m in level.period]
    return [s for s in itertools.product(*per)]


class CopySchedule:
    """Same-level copies into the non-owned entries of every patch (periodic images included).

    Parameters
    ----------
    level : Level
    d : int or None
        Location: ``None`` for cell data, else the face component.
    ghosts : int
        Ghost layers of the padded arrays.

    Attributes
    ----------
    ops : list of (int, tuple of slice, int, tuple of slice)
        ``(destination patch, its slices, source patch, its slices)`` per copy.
    boxes : list of (Box, Box)
        The destination and source entries of each copy, in global indices (the source's
        own, not its periodic image).
    """

    def __init__(self, level, d, ghosts: int):
        self.level, self.d, self.ghosts = level, d, ghosts
        shifts = _shifts(level)
        zero = (0,) * level.dim
        ops, boxes = [], []
        for p in level.patches:
            pad = data_box(p, d).grow(ghosts)
            for q in level.patches:
                own = level.owned_box(q, d)
                q_origin = data_box(q, d).grow(ghosts).lo
                for s in shifts:
                    if q is p and s == zero:
                        continue
                    inter = pad.intersection(own.shift(s))
                    if inter.empty:
                        continue
                    src = inter.shift(tuple(-v for v in s))
                    ops.append((p.number, inter.slices(pad.lo), q.number, src.slices(q_origin)))
                    boxes.append((inter, src))
        self.ops = ops
        self.boxes = boxes
        # the same copies as one gather on the level buffer (see fields.data.PatchArrays)
        pads = [data_box(p, d).grow(ghosts) for p in level.patches]
        offsets = [0]
        for b in pads:
            offsets.append(offsets[-1] + b.size)
        dst, src = [], []
        for (dp, _, sp, _), (dbox, sbox) in zip(ops, boxes, strict=True):
            dst.append(_flat(offsets[dp], pads[dp], dbox))
            src.append(_flat(offsets[sp], pads[sp], sbox))
        self.dst = np.concatenate(dst) if dst else np.zeros(0, dtype=np.int64)
        self.src = np.concatenate(src) if src else np.zeros(0, dtype=np.int64)

    def fill_buffer(self, buffer) -> None:
        """Every copy at once, on the level buffer of a field laid out as
        :class:`~ib_solver.fields.data.PatchArrays`."""
        if self.dst.size:
            buffer[self.dst] = buffer[self.src]

    def fill(self, arrays, changed=None) -> None:
        """Copy owned values into the non-owned entries; ``arrays[k]`` is patch ``k``'s.

        ``changed`` (optional): per patch, a list of boxes (global indices) outside which its
        owned values are known not to have changed since the last fill; only the copies from
        those boxes are made again.
        """
        for (dp, dst, sp, src), (_, sbox) in zip(self.ops, self.boxes, strict=True):
            if changed is None or any(not sbox.intersection(b).empty for b in changed[sp]):
                arrays[dp][dst] = arrays[sp][src]

    def save(self, arrays, touched=None):
        """The current values of the copies (what :meth:`accumulate` subtracts): every copy,
        or with ``touched`` (per patch a box of global indices that may be added to, or None
        for none) only those that meet it."""
        picked = [i for i, (dp, _, _, _) in enumerate(self.ops)
                  if touched is None or (touched[dp] is not None
                                         and not self.boxes[i][0].intersection(touched[dp]).empty)]
        return picked, [arrays[self.ops[i][0]][self.ops[i][1]].copy() for i in picked]

    def accumulate(self, arrays, saved) -> list[list]:
        """Add to each owned entry what was added to its copies since :meth:`save`; returns,
        per patch, the boxes of owned entries that received something (for :meth:`fill`)."""
        picked, values = saved
        got = [[] for _ in range(len(self.level.patches))]
        for i, old in zip(picked, values, strict=True):
            dp, dst, sp, src = self.ops[i]
            arrays[sp][src] += arrays[dp][dst] - old
            got[sp].append(self.boxes[i][1])
        return got
