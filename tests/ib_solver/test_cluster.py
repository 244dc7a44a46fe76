"""Patch generation: Berger–Rigoutsos clustering, tag buffering and proper nesting."""

import itertools

import numpy as np
import pytest
from scipy import ndimage

from ib_solver.mesh import Box
from ib_solver.mesh.cluster import buffer_tags, cluster, nested_boxes, nesting_region
from undulate_shared.validation import ParameterError


# ---------------------------------------------------------------------------- helpers
def _coverage(boxes, box):
    """How many of ``boxes`` hold each cell of ``box`` (an int array over ``box``)."""
    count = np.zeros(box.shape, dtype=int)
    for b in boxes:
        assert box.contains(b) and not b.empty, b
        count[b.slices(box.lo)] += 1
    return count


def _fitted_size(half, min_size):
    """Cells of the box the clustering makes of the tags ``half`` (one side of a cut): their
    bounding box, widened to ``min_size`` (at most the half's thickness)."""
    if not half.any():
        return 0
    size = 1
    for a in range(half.ndim):
        hit = np.flatnonzero(half.any(axis=tuple(b for b in range(half.ndim) if b != a)))
        size *= max(hit[-1] - hit[0] + 1, min(min_size[a], half.shape[a]))
    return size


def _a_cut_is_not_worth_it(sub, min_size, combine):
    """True when some cut allowed by ``min_size`` leaves halves whose boxes hold at least
    ``combine`` times the cells of the box of tags ``sub`` (so the combine rule may undo
    it)."""
    for a in range(sub.ndim):
        m = min_size[a]
        for c in range(m, sub.shape[a] - m + 1):
            lower, upper = np.split(sub, [c], axis=a)
            total = _fitted_size(lower, min_size) + _fitted_size(upper, min_size)
            if total >= combine * sub.size:
                return True
    return False


def _check_clustering(tags, box, boxes, efficiency, combine, min_size):
    """The properties every clustering must have (module docstring of mesh.cluster)."""
    dim = box.dim
    min_size = (min_size,) * dim if isinstance(min_size, int) else tuple(min_size)
    count = _coverage(boxes, box)
    assert count.max() <= 1, "boxes overlap"
    assert np.all(count[tags] == 1), "a tagged cell is not covered"
    for b in boxes:
        sub = tags[b.slices(box.lo)]
        assert sub.any(), f"{b} holds no tag"
        assert all(b.shape[a] >= min(min_size[a], box.shape[a]) for a in range(dim)), b
        if np.count_nonzero(sub) >= efficiency * b.size:
            continue
        # below the tolerance: only if no cut is allowed, or the combine rule undid one
        cuttable = any(b.shape[a] >= 2 * min_size[a] for a in range(dim))
        assert not cuttable or _a_cut_is_not_worth_it(sub, min_size, combine), b


def _blobs(shape, seed, threshold):
    """Smooth random blobs: Gaussian-filtered white noise above ``threshold`` standard
    deviations."""
    noise = np.random.default_rng(seed).standard_normal(shape)
    field = ndimage.gaussian_filter(noise, sigma=2.0, mode="wrap")
    return field > threshold * field.std()


# ---------------------------------------------------------------------------- (a) random
PARAMS = [(0.6, 0.8, 1), (0.7, 0.8, 2), (0.9, 1.0, (3, 2, 2)), (0.5, 0.5, 4), (0.8, 0.9, 1)]


@pytest.mark.parametrize("efficiency, combine, min_size", PARAMS)
@pytest.mark.parametrize("shape, lo", [((48, 40), (5, -3)), ((20, 16, 12), (0, 7, 2))])
@pytest.mark.parametrize("kind", ["noise", "blobs"])
def test_random_tags_are_clustered_into_disjoint_efficient_boxes(kind, shape, lo, efficiency,
                                                                  combine, min_size):
    dim = len(shape)
    if isinstance(min_size, tuple):
        min_size = min_size[:dim]
    box = Box.from_shape(shape, lo=lo)
    for seed in range(3):
        if kind == "noise":
            tags = np.random.default_rng(seed).random(shape) < 0.08
        else:
            tags = _blobs(shape, seed, 1.0)
        boxes = cluster(tags, box, efficiency, combine, min_size)
        _check_clustering(tags, box, boxes, efficiency, combine, min_size)
        assert len(boxes) > 1 or combine < 0.8   # 0.5 may keep one box: halves save little


def test_efficiency_one_gives_full_boxes():
    """With tolerance 1 and no size limit every box is full of tags."""
    tags = _blobs((40, 32), 7, 0.5)
    box = Box.from_shape(tags.shape)
    boxes = cluster(tags, box, efficiency=1.0, combine=1.0)
    assert np.array_equal(_coverage(boxes, box) == 1, tags)


# ---------------------------------------------------------------------------- (b), (c)
@pytest.mark.parametrize("dim", [2, 3])
def test_two_separated_blobs_give_two_boxes(dim):
    shape = (24, 20, 16)[:dim]
    box = Box.from_shape(shape, lo=(3,) * dim)
    tags = np.zeros(shape, dtype=bool)
    a = Box((2, 3, 1)[:dim], (6, 7, 4)[:dim])
    b = Box((14, 12, 9)[:dim], (20, 18, 14)[:dim])
    for blob in (a, b):
        tags[blob.slices((0,) * dim)] = True
    tags[a.lo] = False   # not quite full: still efficient
    boxes = cluster(tags, box)
    assert sorted(boxes, key=lambda q: q.lo) == [a.shift(box.lo), b.shift(box.lo)]


def test_full_box_gives_itself_and_no_tags_give_nothing():
    for box in (Box((2, -1), (9, 4)), Box((0, 0, 0), (3, 4, 5))):
        assert cluster(np.ones(box.shape, dtype=bool), box) == [box]
        assert cluster(np.zeros(box.shape, dtype=bool), box) == []


@pytest.mark.parametrize("flip", [(), (0,), (1,), (0, 1)])
def test_l_shape_is_cut_into_two_boxes_making_the_l(flip):
    tags = np.zeros((8, 8), dtype=bool)
    tags[:3, :] = True
    tags[:, :3] = True
    tags = np.flip(tags, axis=flip) if flip else tags
    box = Box((10, 20), (17, 27))
    boxes = cluster(tags, box, efficiency=0.9)
    assert len(boxes) == 2
    assert np.array_equal(_coverage(boxes, box), tags.astype(int))


def test_a_hole_is_cut_before_a_stronger_inflection():
    """Signature along x ``[2, 2, 0, 2, 2, 2, 9, 9, 9, 9, 9, 9]``: the step at x = 6 is the
    strongest inflection (|7 - (-7)| = 14, the hole's only 6), yet the hole is cut first
    (c = 3, nearest the middle), so no box straddles it; cutting at the step would accept
    x = 0..5 as one box (10 tags in 12 cells)."""
    tags = np.zeros((12, 9), dtype=bool)
    tags[[0, 1, 3, 4, 5], 0:2] = True
    tags[6:, :] = True
    boxes = cluster(tags, Box.from_shape(tags.shape), efficiency=0.8)
    assert boxes == [Box((0, 0), (1, 1)), Box((3, 0), (5, 1)), Box((6, 0), (11, 8))]


def test_holes_are_tried_along_the_longest_axis_first():
    """Four 5 x 2 blocks in a 12 x 6 box, holes along both axes.  Cutting x first (the longer
    axis) leaves halves of efficiency 20/30 < 0.8, cut again: four boxes.  Cutting y first
    would leave halves of 20/24 >= 0.8, accepted across the x hole: two boxes."""
    tags = np.zeros((12, 6), dtype=bool)
    for x in (slice(0, 5), slice(7, 12)):
        for y in (slice(0, 2), slice(4, 6)):
            tags[x, y] = True
    boxes = cluster(tags, Box.from_shape(tags.shape), efficiency=0.8)
    assert len(boxes) == 4 and all(b.shape == (5, 2) for b in boxes)
    boxes = cluster(tags.T.copy(), Box.from_shape(tags.T.shape), efficiency=0.8)
    assert len(boxes) == 4 and all(b.shape == (2, 5) for b in boxes)


# ---------------------------------------------------------------------------- (d) combine
def test_combine_one_keeps_the_parent_when_the_halves_are_not_smaller():
    """A frame: every half of every allowed cut spans its half, so no cut saves a cell."""
    tags = np.zeros((8, 8), dtype=bool)
    tags[[0, -1], :] = True
    tags[:, [0, -1]] = True
    box = Box.from_shape(tags.shape)
    assert cluster(tags, box, efficiency=0.6, combine=1.0, min_size=4) == [box]


def test_a_cut_is_kept_when_a_half_was_cut_again():
    """Halves x = 0..1 (tags at two far corners) and x = 2..9 (full): their boxes fill the
    parent, but the first half is cut again, so the cut stays (combine does not apply)."""
    tags = np.zeros((10, 8), dtype=bool)
    tags[0, 0] = tags[1, 7] = True
    tags[2:, :] = True
    box = Box.from_shape(tags.shape)
    assert cluster(tags, box, efficiency=0.9) == [Box((0, 0), (0, 0)), Box((1, 7), (1, 7)),
                                                  Box((2, 0), (9, 7))]


def test_combine_undoes_a_cut_saving_too_little():
    """Two hooks whose halves' boxes hold 90 of the parent's 100 cells: kept with combine
    1 (90 < 100), undone with combine 0.8 (90 >= 80)."""
    tags = np.zeros((10, 10), dtype=bool)
    tags[0, :] = True
    tags[0:5, [0, 9]] = True
    tags[9, 1:9] = True
    tags[5:10, [1, 8]] = True
    box = Box.from_shape(tags.shape)
    assert cluster(tags, box, combine=1.0, min_size=5) == [Box((0, 0), (4, 9)),
                                                          Box((5, 1), (9, 8))]
    assert cluster(tags, box, combine=0.8, min_size=5) == [box]


def test_min_size_widens_small_boxes_inside_the_box():
    tags = np.zeros((12, 10), dtype=bool)
    tags[0, 0] = tags[11, 9] = tags[6, 5] = True
    box = Box.from_shape(tags.shape)
    boxes = cluster(tags, box, min_size=3)
    _check_clustering(tags, box, boxes, 0.6, 0.8, 3)
    assert all(b.shape == (3, 3) for b in boxes) and len(boxes) == 3
    # a box thinner than min_size keeps its own thickness
    thin = Box((0, 0), (11, 1))
    boxes = cluster(tags[:, :2], thin, min_size=3)
    assert boxes and all(b.shape[1] == 2 for b in boxes)


# ---------------------------------------------------------------------------- (e) max_size
def test_max_size_splits_into_nearly_equal_pieces():
    box = Box((1, 2), (20, 10))   # 20 x 9
    boxes = cluster(np.ones(box.shape, dtype=bool), box, max_size=8)
    assert len(boxes) == 6 and _coverage(boxes, box).min() == 1
    assert sorted({b.shape for b in boxes}) == [(6, 4), (6, 5), (7, 4), (7, 5)]


@pytest.mark.parametrize("shape", [(60, 44), (24, 20, 18)])
def test_max_size_with_min_size_on_random_blobs(shape):
    dim = len(shape)
    box = Box.from_shape(shape)
    tags = _blobs(shape, 3, 0.3)
    max_size, min_size = (9, 7, 5)[:dim], (3, 2, 3)[:dim]
    plain = cluster(tags, box, min_size=min_size)
    boxes = cluster(tags, box, min_size=min_size, max_size=max_size)
    assert any(any(m > s for m, s in zip(b.shape, max_size, strict=True)) for b in plain)
    count = _coverage(boxes, box)
    assert count.max() == 1 and np.all(count[tags] == 1)
    assert np.array_equal(count, _coverage(plain, box))   # the same cells, only split
    for b in boxes:
        assert all(lo <= m <= hi for lo, m, hi in zip(min_size, b.shape, max_size,
                                                      strict=True)), b


# ---------------------------------------------------------------------------- (f) checks
BOX = Box((0, 0), (7, 5))
TAGS = np.ones(BOX.shape, dtype=bool)


@pytest.mark.parametrize("kwargs, match", [
    ({"efficiency": 0.0}, r"efficiency must be in \(0, 1\]"),
    ({"efficiency": 1.5}, r"efficiency must be in \(0, 1\]"),
    ({"combine": 0.0}, r"combine must be in \(0, 1\]"),
    ({"combine": 2}, r"combine must be in \(0, 1\]"),
    ({"min_size": 0}, r"min_size must be an integer in \[1, inf\]"),
    ({"min_size": 2.5}, r"min_size must be an integer"),
    ({"min_size": (2, 0)}, r"min_size\[1\] must be an integer in \[1, inf\]"),
    ({"min_size": (2, 2, 2)}, r"min_size must be an integer >= 1 or 2 of them"),
    ({"max_size": -4}, r"max_size must be an integer in \[1, inf\]"),
    ({"max_size": (8, 4), "min_size": 3}, r"max_size\[1\] must be >= 2 \* min_size\[1\] - 1"),
])
def test_bad_parameters_are_named(kwargs, match):
    with pytest.raises(ParameterError, match=match):
        cluster(TAGS, BOX, **kwargs)


def test_bad_tags_and_box_are_named():
    with pytest.raises(ParameterError, match=r"tags must have the shape \(8, 6\)"):
        cluster(np.ones((6, 8), dtype=bool), BOX)
    with pytest.raises(ParameterError, match="tags must be a boolean array"):
        cluster(np.ones(BOX.shape), BOX)
    with pytest.raises(ParameterError, match="box must be a non-empty Box"):
        cluster(np.ones((0, 6), dtype=bool), Box((0, 0), (-1, 5)))
    with pytest.raises(ParameterError, match=r"width must be an integer in \[0, inf\]"):
        buffer_tags(TAGS, -1)
    with pytest.raises(ParameterError, match="periodic must have 2 entries"):
        buffer_tags(TAGS, 1, periodic=(True,))


# ---------------------------------------------------------------------------- (g) buffer
def _buffer_reference(tags, width, periodic):
    """Brute force: a cell is tagged when any cell within ``width`` per axis is (with
    wrap-around along periodic axes, nothing beyond the other edges)."""
    out = np.zeros_like(tags)
    n = tags.shape
    for off in itertools.product(*[range(-w, w + 1) for w in width]):
        for idx in np.argwhere(tags):
            j = idx + np.array(off)
            ok = True
            for a in range(tags.ndim):
                if periodic[a]:
                    j[a] %= n[a]
                elif not 0 <= j[a] < n[a]:
                    ok = False
            if ok:
                out[tuple(j)] = True
    return out


def test_buffer_tags_2d_square_clipped_and_wrapped():
    tags = np.zeros((8, 6), dtype=bool)
    tags[4, 3] = True
    grown = buffer_tags(tags, 2)
    assert np.array_equal(np.argwhere(grown).min(0), [2, 1])
    assert np.array_equal(np.argwhere(grown).max(0), [6, 5]) and grown.sum() == 25
    corner = np.zeros((8, 6), dtype=bool)
    corner[0, 5] = True
    assert buffer_tags(corner, 1).sum() == 4                       # clipped at the edges
    wrapped = buffer_tags(corner, 1, periodic=(True, False))
    assert wrapped.sum() == 6 and wrapped[7, 4] and wrapped[1, 5] and not wrapped[0, 0]
    assert buffer_tags(corner, 1, periodic=(True, True)).sum() == 9
    assert np.array_equal(buffer_tags(corner, 0), corner)
    assert buffer_tags(corner, (0, 2)).sum() == 3                  # per-axis width


@pytest.mark.parametrize("shape, width, periodic", [
    ((9, 7), 1, (False, False)), ((9, 7), (2, 1), (True, False)), ((9, 7), 3, (True, True)),
    ((7, 6, 5), 1, (False, True, False)), ((7, 6, 5), (1, 2, 3), (True, False, True)),
])
def test_buffer_tags_matches_brute_force(shape, width, periodic):
    tags = np.random.default_rng(len(shape)).random(shape) < 0.05
    width_t = (width,) * len(shape) if isinstance(width, int) else width
    assert np.array_equal(buffer_tags(tags, width, periodic),
                          _buffer_reference(tags, width_t, periodic))


# ---------------------------------------------------------------------------- (h) nesting
DOMAIN = Box((0, 0), (15, 15))


def test_nesting_region_is_the_union_shrunk_by_the_buffer():
    coarse = [Box((4, 4), (11, 11))]
    region = nesting_region(coarse, 1, DOMAIN, (False, False))
    expect = np.zeros(DOMAIN.shape, dtype=bool)
    expect[5:11, 5:11] = True
    assert np.array_equal(region, expect)
    two = [Box((4, 4), (7, 11)), Box((8, 4), (11, 11))]       # the same union in two boxes
    assert np.array_equal(nesting_region(two, 1, DOMAIN), expect)
    assert np.array_equal(nesting_region(coarse, 0, DOMAIN), np.pad(np.ones((8, 8), bool), 4))


def test_fine_box_near_the_coarse_edge_is_not_nested():
    coarse = [Box((4, 4), (11, 11))]
    fine = [Box((10, 10), (21, 21)),    # coarsens to (5, 5)-(10, 10): one cell inside
            Box((8, 8), (15, 15)),      # to (4, 4)-(7, 7): touches the edge
            Box((10, 10), (22, 21)),    # to (5, 5)-(11, 10)
            Box((9, 10), (21, 21))]     # lo 9 coarsens to 4: the partly covered cell counts
    assert nested_boxes(fine, coarse, 2, 1, DOMAIN) == [True, False, False, False]
    assert nested_boxes(fine, coarse, 2, 0, DOMAIN) == [True, True, True, True]
    assert nested_boxes([Box((8, 8), (15, 15))], coarse, 2, 0, DOMAIN, (True, True)) == [True]
    assert nested_boxes([Box((20, 20), (43, 43))], coarse, 4, 1, DOMAIN) == [True]
    assert nested_boxes([Box((20, 20), (44, 43))], coarse, 4, 1, DOMAIN) == [False]


def test_no_buffer_is_needed_at_a_physical_boundary():
    coarse = [Box((0, 0), (7, 7))]
    fine = [Box((0, 0), (5, 5)), Box((0, 6), (5, 13))]   # coarse (0, 0)-(2, 2), (0, 3)-(2, 6)
    assert nested_boxes(fine, coarse, 2, 1, DOMAIN, (False, False)) == [True, True]
    # periodic: the cells beyond the lower sides are the level's outside at the upper sides
    assert nested_boxes(fine, coarse, 2, 1, DOMAIN, (True, False)) == [False, False]
    assert nested_boxes(fine, coarse, 2, 1, DOMAIN, (False, True)) == [False, True]


def test_a_coarse_level_spanning_a_periodic_axis_nests_anything_along_it():
    fine = [Box((0, 12), (31, 19)), Box((30, 10), (31, 21)), Box((0, 10), (1, 21))]
    spanning = [Box((0, 4), (15, 11))]
    short = [Box((0, 4), (14, 11))]
    assert nested_boxes(fine, spanning, 2, 1, DOMAIN, (True, False)) == [True, True, True]
    assert nested_boxes(fine, short, 2, 1, DOMAIN, (True, False)) == [False, False, False]
    # split into pieces across the periodic seam: the same union, the same answer
    pieces = [Box((0, 4), (3, 11)), Box((4, 4), (15, 11))]
    assert nested_boxes(fine, pieces, 2, 1, DOMAIN, (True, False)) == [True, True, True]


def test_nesting_in_3d_with_ratio_per_axis():
    domain = Box((0, 0, 0), (11, 9, 7))
    coarse = [Box((2, 2, 0), (9, 7, 7))]             # spans z, which is a wall
    ratio = (4, 4, 2)
    inside = Box((12, 12, 0), (27, 27, 15))          # coarse (3, 3, 0)-(6, 6, 7)
    near = Box((8, 12, 0), (27, 27, 15))             # coarse x from 2: the edge
    assert nested_boxes([inside, near], coarse, ratio, 1, domain) == [True, False]
    assert nested_boxes([inside], coarse, ratio, (1, 1, 1), domain, (False, False, True)) == [
        True]
    assert nested_boxes([near], coarse, ratio, (0, 1, 1), domain) == [True]


def test_nesting_checks_its_boxes():
    with pytest.raises(ParameterError, match=r"fine_boxes\[0\] must be a non-empty Box inside"):
        nested_boxes([Box((0, 0), (32, 3))], [DOMAIN], 2, 1, DOMAIN)
    with pytest.raises(ParameterError, match=r"fine_boxes\[1\] must be a non-empty Box"):
        nested_boxes([Box((0, 0), (3, 3)), Box((5, 0), (4, 3))], [DOMAIN], 2, 1, DOMAIN)
    with pytest.raises(ParameterError, match=r"coarse_boxes\[1\] must be a non-empty Box inside"):
        nesting_region([DOMAIN, Box((-1, 0), (3, 3))], 1, DOMAIN)
    with pytest.raises(ParameterError, match=r"ratio must be an integer in \[2, inf\]"):
        nested_boxes([Box((0, 0), (3, 3))], [DOMAIN], 1, 1, DOMAIN)
