"""Field values per patch and the owned layout: splitting and joining them.

A level's state is stored (checkpoints, :meth:`ib_solver.fluid.navier_stokes.INSSolver.state_dict`)
as one piece per patch: the patch's box (``lo``, ``hi``) and the owned entries of each named
array.  :func:`join_patches` puts such pieces back into owned-layout arrays of a level cut
into any patches: a state does not depend on the cut.  Names ``u<d>``, ``n_prev_<d>`` (any
name ending in the axis) are face data of component ``d``; ``p`` is cell data.
"""

from __future__ import annotations

import numpy as np

from ib_solver.mesh import Box, Level, Patch
from undulate_shared.validation import ParameterError


def _location(name: str):
    return None if name == "p" else int(name[-1])


def split_patches(level: Level, arrays: dict) -> list[dict]:
    """Per patch of ``level``: ``lo``, ``hi`` and the owned entries of each owned-layout
    array of ``arrays`` (copies)."""
    dim = level.dim
    out = []
    for patch in level.patches:
        piece = {"lo": np.array(patch.box.lo), "hi": np.array(patch.box.hi)}
        for name, a in arrays.items():
            piece[name] = a[level.owned_box(patch, _location(name)).slices((0,) * dim)].copy()
        out.append(piece)
    return out


def join_patches(level: Level, patches, names) -> dict[str, np.ndarray]:
    """Owned-layout arrays of ``names`` from per-patch pieces (``lo``, ``hi`` and the owned
    entries of each name), as stored by :meth:`INSSolver.state_dict`; the stored patches
    may be cut differently from ``level``'s but must cover it."""
    out = {}
    dim = level.dim
    for name in names:
        d = _location(name)
        shape = level.cell_shape() if d is None else level.face_shape(d)
        a = np.zeros(shape)
        seen = np.zeros(shape, dtype=bool)
        for piece in patches:
            box = Box(tuple(np.asarray(piece["lo"]).tolist()),
                      tuple(np.asarray(piece["hi"]).tolist()))
            own = level.owned_box(Patch(box, 0), d)
            v = np.asarray(piece[name], dtype=float)
            if v.shape != own.shape:
                raise ParameterError(f"state: {name} of patch {box} has shape {v.shape}, "
                                     f"expected {own.shape}")
            a[own.slices((0,) * dim)] = v
            seen[own.slices((0,) * dim)] = True
        if not seen.all():
            raise ParameterError(f"state: the stored patches do not cover the level ({name})")
        out[name] = a
    return out
