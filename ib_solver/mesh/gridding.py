"""Building the levels of an adaptive hierarchy from tagged cells (index space only).

:func:`make_levels` takes, for every level ``l`` that may get a finer level, a mask of the
tagged cells of level ``l`` (the caller tags: Lagrangian points, vorticity) and returns the
levels of a properly nested hierarchy whose level ``l + 1`` covers every tagged cell of level
``l``:

1. the tags of each level are grown by ``tag_buffer`` cells of that level
   (:func:`~ib_solver.mesh.cluster.buffer_tags`);
2. levels are clustered **finest first**: the boxes ``C_l`` of level ``l`` (whose refinement
   is level ``l + 1``) come from :func:`~ib_solver.mesh.cluster.cluster` of level ``l``'s
   tags together with the cells of level ``l`` under level ``l + 2`` grown by the nesting
   buffer (and one cell more), so that level ``l + 2`` is properly nested in level ``l + 1``
   by construction -- a tag that would sit too close to a coarser level's edge makes that
   coarser level larger instead of being dropped;
3. the nesting is checked (:func:`~ib_solver.mesh.cluster.nested_boxes`).

Level 0 is the whole domain.  A level whose tags are empty ends the hierarchy there.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ib_solver.mesh.cluster import buffer_tags, cluster, nested_boxes
from ib_solver.mesh.hierarchy import Level
from undulate_shared.validation import ParameterError, require_int, require_range


@dataclass(frozen=True)
class GriddingParameters:
    """How tagged cells become patches.

    Attributes
    ----------
    ratios : tuple of int
        Refinement ratio from level ``l`` to ``l + 1`` (2 or 4 each); ``len(ratios) + 1``
        levels at most.
    tag_buffer : int
        Cells (of the tagged level) added around every tag, >= 0.
    nesting_buffer : int
        Least distance, in cells of level ``l``, from level ``l + 1``'s boxes (coarsened) to
        the edge of level ``l``'s boxes, >= 1.
    efficiency, combine : float
        Berger–Rigoutsos tolerances (IBAMR's eel inputs: 0.6 and 0.8).
    min_size, max_size : int
        Least and greatest patch length per axis, in cells of the patch's own level (the
        minimum is a multiple of the ratio so that a fine box is whole coarse cells).
    """

    ratios: tuple[int, ...]
    tag_buffer: int = 2
    nesting_buffer: int = 1
    efficiency: float = 0.6
    combine: float = 0.8
    min_size: int = 8
    max_size: int = 512

    def __post_init__(self):
        for k, r in enumerate(self.ratios):
            if int(r) not in (2, 4):
                raise ParameterError(f"amr.ratios[{k}] must be 2 or 4, got {r!r}")
        require_int("amr.tag_buffer", self.tag_buffer, 0, 64)
        require_int("amr.nesting_buffer", self.nesting_buffer, 1, 16)
        require_range("amr.efficiency", self.efficiency, 0.0, 1.0, lo_open=True)
        require_range("amr.combine", self.combine, 0.0, 1.0, lo_open=True)
        require_int("amr.min_patch", self.min_size, 1, None)
        require_int("amr.max_patch", self.max_size, 2 * self.min_size - 1, None)


def make_levels(domain, params: GriddingParameters, tags, previous=None) -> list[Level]:
    """The levels (level 0 first) of a properly nested hierarchy on ``domain``.

    ``tags[l]`` (``l = 0 .. len(params.ratios) - 1``): boolean mask over level ``l``'s whole
    index box (``domain.n`` times the total ratio of level ``l``), True on the cells of level
    ``l`` that level ``l + 1`` must cover; or None for none.  A level ``l >= 1`` exists only
    if some tag of level ``l - 1`` is set.  Tags may lie anywhere: the coarser levels are made
    large enough to hold the finer ones.  ``previous`` (optional, the levels of the current
    hierarchy): a level whose boxes did not change is returned as the same object (so what is
    kept with it, e.g. its copy schedules, is reused).
    """
    ratios = tuple(int(r) for r in params.ratios)
    nmax = len(ratios)
    if len(tags) != nmax:
        raise ParameterError(f"tags: one mask per refinable level ({nmax}), got {len(tags)}")
    total = [1]
    for r in ratios:
        total.append(total[-1] * r)
    shapes = [tuple(m * t for m in domain.n) for t in total]
    periodic = domain.periodic
    buffered = []
    for l in range(nmax):
        t = tags[l]
        if t is None:
            buffered.append(None)
            continue
        t = np.asarray(t, dtype=bool)
        if t.shape != shapes[l]:
            raise ParameterError(f"tags[{l}] must have level {l}'s shape {shapes[l]}, got "
                                 f"{t.shape}")
        buffered.append(buffer_tags(t, params.tag_buffer, periodic) if t.any() else None)
    # the deepest level that gets tags, respecting that level l needs tags on level l - 1
    depth = 0
    while depth < nmax and buffered[depth] is not None:
        depth += 1
    boxes = [None] * (depth + 1)   # boxes[l + 1]: level l + 1's boxes (its own index space)
    finer_region = None            # mask over level l + 1: level l + 2 coarsened, grown
    for l in range(depth - 1, -1, -1):
        t = buffered[l].copy()
        if finer_region is not None:
            r = ratios[l]
            t |= _coarsen_mask(finer_region, r)
        mn = max(1, -(-params.min_size // ratios[l]))
        mx = max(2 * mn - 1, params.max_size // ratios[l])
        cboxes = cluster(t, Level(domain, ratio=total[l]).index_box, params.efficiency,
                         params.combine, mn, mx)
        boxes[l + 1] = [b.refine(ratios[l]) for b in cboxes]
        # what level l must hold around level l + 1 (in level l's cells): its boxes grown
        region = np.zeros(shapes[l], dtype=bool)
        for b in cboxes:
            region[b.slices((0,) * domain.dim)] = True
        finer_region = buffer_tags(region, params.nesting_buffer + 1, periodic)
    previous = list(previous or [])
    levels = [previous[0] if previous else Level(domain)]
    for l in range(1, depth + 1):
        if l < len(previous) and list(previous[l].boxes) == list(boxes[l]):
            levels.append(previous[l])
        else:
            levels.append(Level(domain, boxes[l], ratio=total[l], number=l))
    for l in range(1, len(levels)):
        ok = nested_boxes(levels[l].boxes, levels[l - 1].boxes, ratios[l - 1],
                          params.nesting_buffer, levels[l - 1].index_box, periodic)
        if l > 1 and not all(ok):   # level 1 in level 0 (the whole domain) always nests
            raise ParameterError(f"gridding: level {l} is not properly nested in level "
                                 f"{l - 1} (an internal error)")
    return levels


def _coarsen_mask(mask: np.ndarray, r: int) -> np.ndarray:
    """A mask over the coarse cells: True where any of the ``r^dim`` fine cells is."""
    shape = []
    for m in mask.shape:
        shape += [m // r, r]
    return mask.reshape(shape).any(axis=tuple(range(1, 2 * mask.ndim, 2)))
