"""Patch generation in the index space of one level: tag buffering, Berger–Rigoutsos
clustering of tagged cells into boxes, and the proper-nesting test of a finer level.

Everything here is integer index space (:class:`~ib_solver.mesh.box.Box`, boolean masks over
a box); no coordinates and no field data.  A *mask over a box* ``B`` is a boolean array of
shape ``B.shape`` whose entry ``[0, 0(, 0)]`` is cell ``B.lo``.

Clustering (Berger & Rigoutsos 1991)
------------------------------------
:func:`cluster` follows M. Berger and I. Rigoutsos, "An algorithm for point clustering and
grid generation", IEEE Trans. Systems, Man, and Cybernetics 21 (1991) 1278-1286, with the
*combine efficiency* of SAMRAI/IBAMR:

1. Take the bounding box of the tagged cells of the current piece.  If it is thinner than
   ``min_size`` along an axis, widen it (inside the piece) to ``min_size`` cells.
2. If ``tagged / cells >= efficiency``, accept it.
3. Otherwise cut it in two.  Only cuts leaving both halves at least ``min_size`` cells thick
   are allowed; along an axis shorter than ``2 * min_size`` there is none, and a box with no
   allowed cut on any axis is accepted whatever its efficiency.  The *signature* of axis
   ``a`` is the number of tags in each slice normal to ``a``.  Preference:

   a. a hole: a cut beside a zero of the signature, nearest the middle of the box, trying
      the axes longest first;
   b. an inflection: the largest jump ``|lap[i+1] - lap[i]|`` where the signature's second
      difference ``lap[i] = sig[i-1] - 2 sig[i] + sig[i+1]`` changes sign strictly, the cut
      falling between cells ``i`` and ``i+1``, over all axes;
   c. the middle of the longest axis.

   Ties are broken by the longer axis, then the lower axis index, then the cut nearer the
   middle, then the lower cut.
4. Cluster both halves recursively (each shrunk to its tags' bounding box by step 1).
5. Keep the cut if either half was cut again (returned more than one box), or if the two
   halves' boxes together hold fewer than ``combine`` times the cells of the parent;
   otherwise return the parent alone (it is then below the efficiency tolerance).

Finally boxes longer than ``max_size`` along an axis are split into nearly equal pieces.

Proper nesting
--------------
Level ``l + 1`` (ratio ``r`` per axis) is properly nested in level ``l`` with buffer ``b`` when
every fine box, coarsened by ``r``, lies in the *nesting region*: the level-``l`` cells whose
``(2 b + 1)``-cell square (cube) neighbourhood holds no cell outside the level's boxes.  Cells
beyond a physical (non-periodic) side of the domain are not "outside"; along a periodic axis
the neighbourhood wraps around, so the periodic images of the boxes count as inside.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence

import numpy as np
from scipy import ndimage

from ib_solver.mesh.box import Box
from undulate_shared.validation import ParameterError, require_int, require_range

__all__ = ["buffer_tags", "cluster", "nested_boxes", "nesting_region"]


# ---------------------------------------------------------------------------- validation
def _per_axis(name: str, value, dim: int, lo: int) -> tuple[int, ...]:
    """``value`` (an int, or one int per axis) as ``dim`` integers, each ``>= lo``."""
    if isinstance(value, int | np.integer) and not isinstance(value, bool):
        return (require_int(name, int(value), lo, None),) * dim
    try:
        vals = tuple(value)
    except TypeError:
        raise ParameterError(f"{name} must be an integer >= {lo} or {dim} of them (one per "
                             f"axis), got {value!r}") from None
    if len(vals) != dim:
        raise ParameterError(f"{name} must be an integer >= {lo} or {dim} of them (one per "
                             f"axis), got {value!r}")
    return tuple(require_int(f"{name}[{a}]", int(v) if isinstance(v, np.integer) else v, lo, None)
                 for a, v in enumerate(vals))


def _mask(name: str, tags, shape: tuple[int, ...] | None = None) -> np.ndarray:
    """``tags`` checked to be a boolean array (of ``shape``, when given)."""
    tags = np.asarray(tags)
    if tags.dtype != np.bool_:
        raise ParameterError(f"{name} must be a boolean array, got dtype {tags.dtype}")
    if shape is not None and tags.shape != tuple(shape):
        raise ParameterError(f"{name} must have the shape {tuple(shape)} of its box, got "
                             f"{tags.shape}")
    return tags


def _periodic(periodic, dim: int) -> tuple[bool, ...]:
    """``periodic`` as ``dim`` flags (None: no periodic axis)."""
    if periodic is None:
        return (False,) * dim
    flags = tuple(bool(p) for p in periodic)
    if len(flags) != dim:
        raise ParameterError(f"periodic must have {dim} entries (one per axis), got "
                             f"{periodic!r}")
    return flags


def _boxes(name: str, boxes: Iterable[Box], inside: Box) -> list[Box]:
    """``boxes`` checked to be non-empty boxes of ``inside``'s dimension lying in ``inside``."""
    out = list(boxes)
    for k, b in enumerate(out):
        if (not isinstance(b, Box) or b.dim != inside.dim or b.empty
                or not inside.contains(b)):
            raise ParameterError(f"{name}[{k}] must be a non-empty Box inside {inside}, "
                                 f"got {b!r}")
    return out


# ---------------------------------------------------------------------------- clustering
def cluster(tags: np.ndarray, box: Box, efficiency: float = 0.6, combine: float = 0.8,
            min_size=1, max_size=None) -> list[Box]:
    """Disjoint boxes covering every tagged cell (Berger–Rigoutsos; see the module docstring).

    Parameters
    ----------
    tags : ndarray of bool, shape ``box.shape``
        Tagged cells; entry ``[0, 0(, 0)]`` is cell ``box.lo``.
    box : Box
        The cells the tags live on (2D or 3D); every returned box lies in it.
    efficiency : float in (0, 1]
        A box holding at least this fraction of tagged cells is accepted uncut.
    combine : float in (0, 1]
        A cut whose halves were not cut again is undone unless the two halves' boxes hold
        fewer than ``combine`` times the parent's cells (IBAMR's default 0.8).
    min_size : int or sequence of int
        Least thickness of a box per axis, >= 1 (reduced to ``box.shape[a]`` where the box is
        thinner).  Boxes are widened to it and never cut into thinner pieces.
    max_size : int or sequence of int, optional
        Greatest length of a box per axis; longer boxes are split afterwards into nearly
        equal pieces.  Must be at least ``2 * min_size - 1`` so that no piece is thinner
        than ``min_size``.

    Returns
    -------
    list of Box
        Disjoint boxes inside ``box`` whose union holds every tagged cell (empty if no cell
        is tagged), in the order of the recursion (the lower half first).
    """
    if not isinstance(box, Box) or box.empty:
        raise ParameterError(f"box must be a non-empty Box, got {box!r}")
    tags = _mask("tags", tags, box.shape)
    efficiency = require_range("efficiency", efficiency, 0.0, 1.0, lo_open=True)
    combine = require_range("combine", combine, 0.0, 1.0, lo_open=True)
    min_size = _per_axis("min_size", min_size, box.dim, 1)
    if max_size is not None:
        max_size = _per_axis("max_size", max_size, box.dim, 1)
        for a in range(box.dim):
            if max_size[a] < 2 * min_size[a] - 1:
                raise ParameterError(
                    f"max_size[{a}] must be >= 2 * min_size[{a}] - 1 = {2 * min_size[a] - 1} "
                    f"(so that split pieces keep min_size), got {max_size[a]}")
    out = _cluster_piece(tags, box.lo, box, efficiency, combine, min_size)
    if max_size is not None:
        out = [p for b in out for p in _split_long(b, max_size)]
    return out


def _cluster_piece(tags: np.ndarray, origin: tuple[int, ...], piece: Box, efficiency: float,
                   combine: float, min_size: tuple[int, ...]) -> list[Box]:
    """Steps 1-5 of the module docstring on the cells of ``piece`` (``tags`` is the whole
    mask, whose entry 0 is cell ``origin``)."""
    bb = _bounding_box(tags[piece.slices(origin)], piece.lo)
    if bb is None:
        return []
    bb = _widen(bb, piece, min_size)
    sub = tags[bb.slices(origin)]
    if np.count_nonzero(sub) >= efficiency * bb.size:
        return [bb]
    cut = _choose_cut(sub, min_size)
    if cut is None:
        return [bb]
    lower, upper = _halves(bb, *cut)
    kids = [_cluster_piece(tags, origin, h, efficiency, combine, min_size)
            for h in (lower, upper)]
    boxes = kids[0] + kids[1]
    if len(kids[0]) > 1 or len(kids[1]) > 1:
        return boxes
    if sum(b.size for b in boxes) < combine * bb.size:
        return boxes
    return [bb]


def _bounding_box(mask: np.ndarray, origin: tuple[int, ...]) -> Box | None:
    """The smallest box holding the true entries of ``mask`` (entry 0 is cell ``origin``),
    or None when there is none."""
    if not mask.any():
        return None
    lo, hi = [], []
    for a in range(mask.ndim):
        hit = np.flatnonzero(mask.any(axis=tuple(b for b in range(mask.ndim) if b != a)))
        lo.append(origin[a] + int(hit[0]))
        hi.append(origin[a] + int(hit[-1]))
    return Box(tuple(lo), tuple(hi))


def _widen(bb: Box, piece: Box, min_size: tuple[int, ...]) -> Box:
    """``bb`` widened, about its centre and inside ``piece``, to at least
    ``min(min_size[a], piece.shape[a])`` cells per axis."""
    lo, hi = list(bb.lo), list(bb.hi)
    for a in range(bb.dim):
        m = min(min_size[a], piece.shape[a])
        width = bb.shape[a]
        if width < m:
            start = min(max(bb.lo[a] - (m - width) // 2, piece.lo[a]), piece.hi[a] - m + 1)
            lo[a], hi[a] = start, start + m - 1
    return Box(tuple(lo), tuple(hi))


def _choose_cut(sub: np.ndarray, min_size: tuple[int, ...]) -> tuple[int, int] | None:
    """The cut ``(axis, c)`` of the box whose tags are ``sub``: the lower half takes the
    first ``c`` cells along ``axis``.  None when no axis is at least ``2 * min_size`` long."""
    shape = sub.shape
    axes = sorted((a for a in range(sub.ndim) if shape[a] >= 2 * min_size[a]),
                  key=lambda a: -shape[a])            # longest first; stable: lower index
    if not axes:
        return None
    sigs = {a: _signature(sub, a) for a in axes}
    for a in axes:
        c = _hole_cut(sigs[a], min_size[a])
        if c is not None:
            return a, c
    best = None
    for a in axes:
        found = _inflection_cut(sigs[a], min_size[a])
        if found is not None and (best is None or found[0] > best[0]):
            best = (found[0], a, found[1])
    if best is not None:
        return best[1], best[2]
    return axes[0], shape[axes[0]] // 2


def _signature(sub: np.ndarray, axis: int) -> np.ndarray:
    """Tags per slice normal to ``axis``, shape ``(sub.shape[axis],)``."""
    return sub.sum(axis=tuple(b for b in range(sub.ndim) if b != axis), dtype=np.int64)


def _allowed_cuts(length: int, m: int) -> np.ndarray:
    """Cut positions ``c`` leaving at least ``m`` cells on both sides."""
    return np.arange(m, length - m + 1)


def _nearest_middle(cuts: np.ndarray, length: int) -> int:
    """The cut of ``cuts`` nearest ``length / 2`` (the lower on a tie)."""
    return int(cuts[np.argmin(np.abs(2 * cuts - length))])


def _hole_cut(sig: np.ndarray, m: int) -> int | None:
    """The allowed cut beside a zero of the signature nearest the middle, or None."""
    cuts = _allowed_cuts(len(sig), m)
    holes = cuts[(sig[cuts - 1] == 0) | (sig[cuts] == 0)]
    return _nearest_middle(holes, len(sig)) if holes.size else None


def _inflection_cut(sig: np.ndarray, m: int) -> tuple[int, int] | None:
    """``(strength, c)`` of the strongest allowed inflection of the signature, or None.

    ``lap[j]`` is the second difference at cell ``j + 1``; a strict sign change between
    ``lap[j]`` and ``lap[j + 1]`` puts a cut ``c = j + 2`` (between cells ``j + 1`` and
    ``j + 2``) of strength ``|lap[j + 1] - lap[j]|``.
    """
    lap = sig[:-2] - 2 * sig[1:-1] + sig[2:]
    j = np.flatnonzero(lap[:-1] * lap[1:] < 0)
    cuts = j + 2
    keep = (cuts >= m) & (cuts <= len(sig) - m)
    if not keep.any():
        return None
    cuts, strength = cuts[keep], np.abs(lap[j + 1] - lap[j])[keep]
    strongest = cuts[strength == strength.max()]
    return int(strength.max()), _nearest_middle(strongest, len(sig))


def _halves(bb: Box, axis: int, c: int) -> tuple[Box, Box]:
    """``bb`` cut into its first ``c`` cells along ``axis`` and the rest."""
    hi, lo = list(bb.hi), list(bb.lo)
    hi[axis] = bb.lo[axis] + c - 1
    lo[axis] = bb.lo[axis] + c
    return Box(bb.lo, tuple(hi)), Box(tuple(lo), bb.hi)


def _split_long(b: Box, max_size: tuple[int, ...]) -> list[Box]:
    """``b`` split into the fewest nearly equal pieces no longer than ``max_size``."""
    parts = tuple(math.ceil(m / s) for m, s in zip(b.shape, max_size, strict=True))
    return b.split(parts) if any(p > 1 for p in parts) else [b]


# ---------------------------------------------------------------------------- buffering
def buffer_tags(tags: np.ndarray, width, periodic: Sequence[bool] | None = None) -> np.ndarray:
    """The tags grown by ``width`` cells in every direction (a square/cube neighbourhood).

    Parameters
    ----------
    tags : ndarray of bool, shape ``(n0, n1[, n2])``
        Tagged cells.
    width : int or sequence of int
        Cells to grow by, per axis or for all axes, >= 0.
    periodic : sequence of bool, optional
        Per axis, whether the array wraps around (default: no axis); along the other axes
        the growth is clipped at the array's edges.

    Returns
    -------
    ndarray of bool, same shape
        True where a tagged cell lies within ``width[a]`` cells along every axis ``a``.
    """
    tags = _mask("tags", tags)
    width = _per_axis("width", width, tags.ndim, 0)
    periodic = _periodic(periodic, tags.ndim)
    if not any(width):
        return tags.copy()
    return ndimage.maximum_filter(tags, size=tuple(2 * w + 1 for w in width),
                                  mode=["wrap" if p else "constant" for p in periodic], cval=0)


# ---------------------------------------------------------------------------- nesting
def nesting_region(coarse_boxes: Iterable[Box], buffer, domain_box: Box,
                   periodic: Sequence[bool] | None = None) -> np.ndarray:
    """The cells of level ``l`` at least ``buffer`` cells inside the union of its boxes.

    Parameters
    ----------
    coarse_boxes : iterable of Box
        The boxes of level ``l``, inside ``domain_box``.
    buffer : int or sequence of int
        Least distance in level-``l`` cells (per axis or for all), >= 0, from any cell not
        in the boxes; cells beyond a physical side of the domain are not such cells.
    domain_box : Box
        The cells of the whole domain at level ``l``'s resolution.
    periodic : sequence of bool, optional
        Per axis, whether the domain is periodic (default: no axis).

    Returns
    -------
    ndarray of bool, shape ``domain_box.shape``
        Mask over ``domain_box``: True on the nesting region (a subset of the boxes' union;
        the union itself when ``buffer`` is 0).
    """
    inside = np.zeros(domain_box.shape, dtype=bool)
    for b in _boxes("coarse_boxes", coarse_boxes, domain_box):
        inside[b.slices(domain_box.lo)] = True
    return ~buffer_tags(~inside, buffer, _periodic(periodic, domain_box.dim))


def nested_boxes(fine_boxes: Iterable[Box], coarse_boxes: Iterable[Box], ratio, buffer,
                 domain_box: Box, periodic: Sequence[bool] | None = None) -> list[bool]:
    """Per fine box, whether it is properly nested in level ``l`` (see the module docstring).

    Parameters
    ----------
    fine_boxes : iterable of Box
        Boxes of level ``l + 1`` in its own index space, inside ``domain_box.refine(ratio)``.
    coarse_boxes, buffer, domain_box, periodic
        Level ``l`` and the nesting buffer, as in :func:`nesting_region`.
    ratio : int or sequence of int
        Refinement from level ``l`` to ``l + 1``, per axis or for all (>= 2; 2 or 4 in
        practice).

    Returns
    -------
    list of bool
        ``True`` where the fine box, coarsened by ``ratio``, lies in the nesting region.
    """
    ratio = _per_axis("ratio", ratio, domain_box.dim, 2)
    fine = _boxes("fine_boxes", fine_boxes, domain_box.refine(ratio))
    region = nesting_region(coarse_boxes, buffer, domain_box, periodic)
    return [bool(region[b.coarsen(ratio).slices(domain_box.lo)].all()) for b in fine]
